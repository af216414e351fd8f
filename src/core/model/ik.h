/* SPDX-License-Identifier: MIT */
/* ik.h - analytic two-bone IK (arms and legs) as a job on a pose's world transforms: a
 * hinge at the mid joint that bends one way only, a pole for the swivel, softened reach. */
#ifndef GP_IK_H
#define GP_IK_H

#include <cglm/cglm.h>

#include "core/model/skel.h"

/* What to do with the end joint's (wrist's) local rotation. */
enum ik_wrist {
	IK_WRIST_KEEP,   /* leave lrot[end] as the pose has it */
	IK_WRIST_ZERO,   /* lrot[end] = identity (the paper's default) */
	IK_WRIST_WORLD   /* set the end joint's world rotation to wrist_ws (ik.wrist = follow) */
};

/* One limb's solve.  Fill with ik_two_bone_init, then set target (and pole) per frame. */
struct ik_two_bone {
	int start, mid, end;   /* node indices: start is an ancestor of mid, mid of end;
	                        * joints between them keep their local rotations */
	vec3 target;           /* world: where the end joint should be */
	vec3 pole;             /* world: the direction the mid joint is pushed toward, away
	                        * from the start->target line; or a point when pole_is_point */
	int pole_is_point;     /* 1: pole is a world point (the mid joint points at it) */
	vec3 pole_fallback;    /* world direction used when the pole is (nearly) parallel to
	                        * the start->target line; when that is parallel too, the
	                        * limb keeps its current swivel */
	vec3 mid_axis;         /* unit hinge axis in the mid joint's local frame; a positive
	                        * rotation about it bends the limb (closes the mid angle) */
	float soften;          /* [0, 1]: softening starts at soften * (l1 + l2); 1 = none */
	float min_cos;         /* [-1, 1]: cosine of the least angle at the mid joint (the
	                        * elbow's or knee's fold limit, 180 degrees being straight);
	                        * 1 = none.  A target nearer than the folded limb reaches is
	                        * met by a limb that stops folding there, eased in over the
	                        * last IK_FOLD_SOFT of that reach (no kink, no snap) */
	float weight;          /* [0, 1]: 0 leaves start and mid as they are, 1 applies the
	                        * full correction (the wrist rule applies at any weight) */
	int wrist;             /* enum ik_wrist */
	versor wrist_ws;       /* world rotation of the end joint for IK_WRIST_WORLD */
	int sub_end;           /* set by ik_two_bone_init: one past start's sub-tree when it
	                        * is the run of nodes right after start (depth-first order,
	                        * as in every BVH file), so the solve's FK walks just that
	                        * run; 0: found node by node (any parent-before-child order) */
	int pole_dir_set;      /* 1: pole_dir_ws is ik_pole_dir(job, wpos[start], u) for
	                        * this target (u the unit start->target direction), worked
	                        * out by the caller, and the solve takes it as it is.  0 (as
	                        * ik_two_bone_init sets): the solve works it out */
	vec3 pole_dir_ws;
	int start_pos_fk;      /* 1: wpos[start] is qmath_fk's from its parent (the caller
	                        * ran that FK, as ctl does), which the solve does not move:
	                        * the solve's FK gives start its new rotation only.  0 (as
	                        * ik_two_bone_init sets): start's whole transform again */
};

/* Per-solve output. */
struct ik_result {
	int reached;           /* 1 when the end joint lies on the target: the start-target
	                        * distance d is between the folded reach (|l1 - l2| for bones
	                        * across the hinge) and soften * the straight reach (l1 + l2),
	                        * and weight = 1.  0 when softening acted, the target was too
	                        * close or too far, or weight < 1 */
	float reach;           /* d / straight reach, 0 for a zero-length chain */
};

/* Kinds of limb for the defaults of ik_two_bone_init. */
enum ik_limb_kind { IK_ARM, IK_LEG };

/* The soft zone of the fold limit, a fraction of the reach at the least angle. */
#define IK_FOLD_SOFT 0.25f

/* Defaults for a limb: soften 0.97, min_cos 1 (no fold limit), weight 1, wrist IK_WRIST_KEEP, sub_end, target = the current
 * end position, pole = the docs/design.md default in the body frame given by heading_rot
 * (IK_LEG: knee forward (0, 0, 1); IK_ARM: elbow down and back (0, -1, -1)/sqrt 2),
 * pole_fallback = forward (leg) or down (arm), and mid_axis derived from the given pose
 * (normally the rest pose: identity rotations and skel_rest_positions) so that bending
 * moves the mid joint toward the pole: k_ws = normalise(pole x (end - mid)), expressed in
 * the mid joint's frame.  A straight limb along the pole (or a zero-length bone) falls
 * back to pole x (mid - start), then to the mid joint's local x.
 * Returns 0, or GP_EINVAL when the indices are out of range or not a chain. */
int ik_two_bone_init(struct ik_two_bone *job, const struct skel *s, int start, int mid,
    int end, int kind, versor *wrot, vec3 *wpos, const versor heading_rot);

/* Arrays of vec3/versor are not const-qualified (ISO C cannot convert vec3 * to
 * const vec3 *); the comments say which ones are read only. */

/* 0 when the job is usable on s: indices form an ancestor chain, mid_axis is unit
 * (|len - 1| < 1e-3), soften and weight in [0, 1], min_cos in [-1, 1], sub_end 0 or as init sets it; else
 * GP_EINVAL. */
int ik_two_bone_validate(const struct ik_two_bone *job, const struct skel *s);

/* Solve: read the world transforms wrot/wpos (valid for the whole pose), multiply
 * local corrections onto lrot[start] and lrot[mid], apply the wrist rule to lrot[end],
 * then recompute world transforms of start's sub-tree only (lpos is read, not changed).
 * Never produces NaN: zero-length bones or a target at the start joint leave the
 * affected rotation unchanged; a target beyond reach extends the limb straight toward
 * it (softened by `soften`).  out may be NULL.  Allocates nothing.  The job is not
 * validated here (call ik_two_bone_validate once at setup). */
void ik_two_bone_run(const struct ik_two_bone *job, const struct skel *s, versor *lrot,
    vec3 *lpos, versor *wrot, vec3 *wpos, struct ik_result *out);

/* ik_two_bone_run with the plain-C solve only (no SSE2 registers): the same bits, for
 * tests. */
void ik_two_bone_run_ref(const struct ik_two_bone *job, const struct skel *s, versor *lrot,
    vec3 *lpos, versor *wrot, vec3 *wpos, struct ik_result *out);

/* The softening curve on its own (distance d from the start joint, chain length len,
 * ratio soften): the reach the solver aims for.  See ik.c for the curve. */
float ik_soften(float d, float len, float soften);
/* The direction (across the unit start->target line u, start joint at s) the job pushes
 * the mid joint toward: its pole, with pole_fallback faded in as the pole nears the
 * line.  Not normalised.  0 when there is none. */
int ik_pole_dir(const struct ik_two_bone *job, const vec3 s, const vec3 u, vec3 out);
/* ik_pole_dir's usual case alone, which never reads pole_fallback: 1 with ik_pole_dir's
 * out when the pole is not near the line, 0 (out unspecified) when ik_pole_dir would
 * fade pole_fallback in. */
int ik_pole_dir_alone(const struct ik_two_bone *job, const vec3 s, const vec3 u, vec3 out);
/* The fold limit's curve on its own: the reach aimed for at distance d when the limb
 * folded to its least angle reaches lo (d itself from (1 + IK_FOLD_SOFT) lo on). */
float ik_fold_reach(float d, float lo);

/* World transforms of the sub-tree rooted at `root` from local ones (nodes outside it are
 * read, not written; lrot/lpos are read only).  Used by the solver; exported for the control core and benches. */
void ik_subtree_fk(const struct skel *s, int root, versor *lrot, vec3 *lpos,
    versor *wrot, vec3 *wpos);

/* FK of a whole pose that is about to be solved by every one of jobs[0..njobs): world
 * transforms of all nodes except those inside a job's sub-tree and off its chain (the
 * fingers below a wrist, the toes below an ankle), which running the job recomputes.
 * Saves FK work when the caller runs all the jobs afterwards (weight 0 is fine: it still
 * recomputes the sub-tree); otherwise use skel_fk. */
void ik_pose_fk(const struct skel *s, const struct ik_two_bone *jobs, int njobs,
    versor *lrot, vec3 *lpos, versor *wrot, vec3 *wpos);

#endif
