/* SPDX-License-Identifier: MIT */
/* ctl_int.h - the control core's model and state layout, shared by ctl.c (the step),
 * ctl_pose.c (postures, clips, IK, fingers), ctl_view.c (names and reasons) and tests. */
#ifndef GP_CTL_INT_H
#define GP_CTL_INT_H

#include <stdint.h>

#include "core/base/bigmem.h"
#include "core/model/clip.h"
#include "core/step/ctl.h"
#include "core/step/ctl_modes.h"
#include "core/model/ik.h"
#include "core/step/map.h"

enum ctl_posture { POSTURE_NEUTRAL, POSTURE_BEND_FRONT, POSTURE_BEND_BACK,
	POSTURE_TILT_RIGHT, POSTURE_TILT_LEFT, POSTURE_COUNT };
_Static_assert(POSTURE_COUNT == CFG_POSTURES, "one posture.*.at key per key posture");

struct ctl_model {
	struct gp_config cfg;
	struct skel skel;
	int n;                               /* nodes */
	int hips;                            /* root node */
	int limb[LIMB_COUNT][3];             /* start, mid, end */
	float leg_len[2];                    /* thigh + shin, metres */
	float ankle_h;                       /* rest height of the ankle above the floor */
	float pelvis_h;                      /* rest height of the pelvis */
	vec3 rest_lpos[CTL_MAX_NODES];       /* local translations at rest (offsets) */
	versor posture[POSTURE_COUNT][CTL_MAX_NODES]; /* local rotations, heading removed */
	vec3 posture_q[POSTURE_COUNT];       /* associated waist positions, body frame */
	/* The nodes some key posture turns differently from neutral (the root always):
	 * only these are blended, the rest are copied from neutral. */
	int nvar;
	int var[CTL_MAX_NODES];
	versor pvar[POSTURE_COUNT][CTL_MAX_NODES];
	float pvar_packed[16 * POSTURE_COUNT * (CTL_MAX_NODES / 4)]; /* pvar, blend_pack'd */
	vec3 rest_waist;                     /* centre of range.waist */
	int finger[2][5][3];                 /* node per hand, finger, segment; -1 absent */
	vec3 finger_axis[2][5][3];           /* local curl axis per joint */
	struct ik_two_bone ik[LIMB_COUNT];   /* jobs initialised on the rest pose */
	uint64_t below_end[LIMB_COUNT];      /* bit i: node i hangs below the limb's end */
	vec3 pole_bs[LIMB_COUNT];            /* default poles, body frame */
	float fold_db[LIMB_COUNT];           /* start-end distance where the fold limit's aim
	                                      * zone begins (ctl_pose.c, FOLD_AIM); 0 none */
	struct clip clip[CFG_MAX_MOTIONS];
	int nclips;
	char warning[GP_ERR_MSG_MAX + 48];   /* the first clip's load warning, or "" */
	/* the body (ctl_body.c) */
	int head, neck;                      /* Head and Neck nodes, -1 absent */
	int ball[2], toe[2];                 /* per leg: ToeBase and its End Site, -1 absent */
	vec3 ball_off[2];                    /* ball - ankle, rest pose (flat foot, heading 0) */
	float ball_h;                        /* rest height of the balls: a planted ball */
	vec3 hip_off[2];                     /* hip - pelvis at rest, body frame */
	float stance_h;                      /* pelvis height of the natural stance */
	vec3 com_up[POSTURE_COUNT];          /* upper body's centre of mass - pelvis per key
	                                      * posture, body frame (heading removed) */
	float balance;                       /* body.balance x m_upper / (m_upper + m_legs / 2) */
	float com_gain;                      /* how far the whole body's centre of mass moves
	                                      * per metre of pelvis (legs half with it) */
	int spine;                           /* Spine node, -1 absent: the trunk turns there */
	vec3 toe_off[2];                     /* toe tip - ankle, rest pose (ball_off if none) */
	/* per arm, in the hand's local frame: the forearm's axis (twist), the knuckle line
	 * (flexion and extension turn about it) and the palm normal (sideways bend) */
	vec3 wrist_ax[2][3];
	/* where the model itself lives: one huge page rather than hundreds of fresh small
	 * ones to fault in */
	struct gp_arena arena;
};

/* What a limb follows this frame: the base pose, a hand, a planted foot, or (legs in a
 * clip) the foot where the clip itself puts it. */
enum ctl_lsrc { LSRC_POSE, LSRC_HAND, LSRC_PLANT, LSRC_CLIP };

struct ctl_limb_st {
	int src;        /* enum ctl_lsrc */
	int hand;       /* LSRC_HAND: the glove that drives it (0 L, 1 R) */
	float ramp;     /* 0..1: progress of the ease from `from` since src changed */
	float dur;      /* s: length of that ease (body.ease_speed), 0 until the first frame */
	vec3 from;      /* effector world position when src changed */
	vec3 eff;       /* effector world position at the end of the last frame */
	vec3 plant;     /* legs: where the foot stays when no hand drives it (world) */
	vec3 swivel;    /* unit: where the mid joint pointed across the start-end line at
	                 * the end of the last frame (world); 0 when the limb was straight */
	versor end_rot; /* the end joint's world rotation at the end of the last frame */
	versor from_rot;/* end_rot when src changed (0 0 0 0 before any frame); for a foot
	                 * leaving a clip, the clip's world foot rotation then */
	int rot_ease;   /* legs: the foot's rotation eases from from_rot, the clip's, over
	                 * the ramp after leaving a clip */
	int from_src;   /* what the limb followed before src changed */
	int fresh;      /* legs: no hand has taken the leg since position control resumed */
	int rel_on;     /* legs: the hand's foot target is offset by rel */
	vec3 rel;       /* where the foot stood less where the hand mapped, at take-over;
	                 * the hand's moves toward the foot use it up */
	vec3 rel_map;   /* where the hand mapped last frame */
	/* legs a hand drives: a foot on the floor stays where it stands or steps */
	vec3 stand;     /* where the foot stands (world; y unused) */
	vec3 step_from; /* where the step being taken started */
	vec3 step_at;   /* where the stepping foot is (x, z) */
	vec3 step_to;   /* where it lands, fixed as it comes down (step_land) */
	int step_land;
	float step_u;   /* 0..1 through that step; < 0 standing */
	float step_dur; /* s the step takes */
	float step_h;   /* m its arc rises */
	vec3 hand_want; /* this frame's target (ctl_leg_takeover): mapped, offset, kept
	                 * clear of the other foot, then stepped */
	versor pose_from[3]; /* arms going back to the pose: start, mid and end's local
	                 * rotations when src changed, blended toward the pose's */
	float shift;    /* m: the lift the weight shift answers, which falls no faster than
	                 * body.weight_shift in SHIFT_BACK s after the foot comes down */
};

/* Gesture rows (ctl_gesture.c). */
struct ctl_gesture {
	float held[CFG_MAX_MOTIONS];         /* s each row's speed has stayed over its own */
	float speed;                         /* m/s of the gesture that started the clip */
};

struct ctl_state {
	double t;
	int family;                          /* enum ctl_family */
	/* gloves */
	int present[2], tracked[2];
	float norm[2][3];                    /* last tracked normalised position */
	int clamped[2];
	float bend[2][5];
	int bent[2][5];
	float ypr[2][3];
	struct ctl_latch latch[2];
	int mode[2];                         /* the fingers' mode (enum ctl_hand) */
	struct ctl_vel vel[2];
	struct ctl_pair pair;
	/* position control */
	struct ctl_legpick legs;
	int active_leg;
	struct map_body body;
	struct ctl_limb_st limb[LIMB_COUNT];
	/* waist control */
	struct ctl_waistdet wd;
	float waist[3];                      /* waist control point, body frame */
	float wamt;                          /* 0..1 influence of the waist posture */
	int fading;                          /* easing back to neutral after a release */
	vec3 wfrozen;                        /* waist point the fade eases from */
	int together;                        /* hands moved together last frame */
	float apart_for;                     /* s since they last moved together */
	vec3 run_start;                      /* waist point where the current run began */
	/* motion control */
	int armed[CFG_MAX_MOTIONS];          /* gesture rows: ctl_gesture_step keeps them */
	struct ctl_gesture gest;
	int motion;                          /* row, -1 none */
	struct ctl_play play;
	struct clip_cursor cur;
	vec3 gesture_start;
	int left_start;                      /* the waist point has been farther than
	                                      * motion.cancel_radius from gesture_start since
	                                      * the clip began: only then can it come back */
	versor entry_off[CTL_MAX_NODES];     /* that pose relative to the clip's first frame,
	                                      * per node (entry = off * clip(0)); it fades
	                                      * over entry_fade (inertialization) */
	versor entry_elbow[2];               /* the elbows' local rotations on screen as the
	                                     * clip began: they blend from these to the
	                                     * clip's directly, not by an offset */
	float entry_fade;                    /* s of clip time the offset takes to fade */
	vec3 entry_root_off;                 /* the pelvis's x/z from the clip's (the clip is
	                                      * re-based under the feet, not the pelvis) */
	float hold_t;                        /* s: until then the pelvis height is held where
	                                      * the clip started (the clip moves toward it) */
	float hold_y;                        /* the pelvis height when the clip started */
	float hold_off;                      /* height offset left at hold_t, fading after */
	int stopping;                        /* motion.cancel_mode = commit: a cyclic clip is
	                                      * headed for its next foot plant (play.stop) */
	int stop_foot;                       /* the leg that plants there, -1 none */
	float turn;                          /* radians/s steering turned this frame */
	float heading;                       /* during a clip: where it goes (its basis's
	                                      * yaw, radians, wrapped), kept as it turns */
	float lean_on;                       /* 0..1: the lean layer's ease (off while a hand
	                                      * drives an arm over the clip) */
	float entry_foot_dy[2];              /* the ankles' heights and rotations (world) less */
	versor entry_foot_rot[2];            /* the clip's first frame's: they fade with the
	                                      * entry too, so a clip entered on the toes rolls
	                                      * the feet down instead of flattening them in
	                                      * the air */
	vec3 clip_foot[2];                   /* the clip's own ankles this frame (world) */
	versor clip_foot_rot[2];             /* and their world rotations */
	vec3 entry_waist;
	float entry_wamt;
	int last_motion, last_end;           /* for the reasons: 1 done, 2 cancelled */
	double end_t;                        /* when the last clip ended */
	/* the pose of the last frame (for the clip blend in) */
	versor prev_rot[CTL_MAX_NODES];
	vec3 prev_root;
	/* finger curl cache */
	float fbend[2][5];
	versor fq[2][5][3];
};

/* ctl.c: how high each foot is off the floor in clip `motion` at clip time t (its ankle's
 * or its ball's height above their rest heights, whichever is lower), with the ankles
 * and the pelvis (world, through cur's basis). */
void ctl_clip_feet(const struct ctl_model *m, const struct clip_cursor *cur, int motion,
    double t, float lift[2], vec3 ankle[2], vec3 pelvis);

/* ctl_pose.c */
int ctl_model_setup(struct ctl_model *m, struct gp_error *err);
/* After the postures are loaded: find the nodes they vary. */
void ctl_model_postures_done(struct ctl_model *m);

void ctl_pose_position(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p);
void ctl_pose_waist(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p,
    const float waist[3], float amount);
/* The ball of leg g's foot (world) for its ankle's world position and rotation; the ankle
 * itself when the character has no ToeBase. */
void ctl_foot_ball(const struct ctl_model *m, int g, const vec3 ankle, const versor rot,
    vec3 out);
/* A foot (leg g, ankle world position and rotation) turned by w of rotation off about its
 * ball, the way a heel rises: out gets the ankle (may alias ankle), rot is turned in
 * place.  The clip's entry rolls the feet from the pose on screen with it. */
void ctl_foot_roll(const struct ctl_model *m, int g, const versor off, float w, vec3 ankle,
    versor rot, vec3 out);
/* dt: the frame's time step, for the lean layer's ease. */
void ctl_pose_clip(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p,
    float dt);
/* The facing of a clip's root rotation (world): its yaw less the clip's frame-0 yaw. */
void ctl_clip_facing(const struct ctl_model *m, int motion, versor root_ws, versor out);
void ctl_pose_fingers(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p);
/* Solve the four limbs for the sources in s->limb[] (hand targets mapped through body),
 * easing each from where it was when its source changed; fills v->target/reached/driven. */
/* Forward kinematics of every node except those below the end of a limb the IK is about
 * to solve (its solve recomputes them). */
void ctl_pose_fk(const struct ctl_model *m, const struct ctl_state *s, struct ctl_pose *p);
void ctl_pose_limbs(const struct ctl_model *m, struct ctl_state *s, struct ctl_pose *p,
    const struct map_body *body, float dt, struct ctl_view *v);
/* Set a limb's source; a change restarts its ease from where the limb is. */
void ctl_limb_source(struct ctl_state *s, int limb, int src, int hand);
/* Targets of the hand's own arm, and of leg `leg` driven by `hand` (x mirrored when the
 * hand drives the opposite leg), world, through body. */
void ctl_hand_target(const struct ctl_model *m, const struct ctl_state *s, int hand,
    const struct map_body *body, vec3 out);
void ctl_foot_target(const struct ctl_model *m, const struct ctl_state *s, int hand,
    int leg, const struct map_body *body, vec3 out);
/* After the sources are set each frame (plan_limbs): a leg a hand takes over for the
 * first time since waist control or a clip gave control back follows that hand relative
 * to where the foot stood (docs/design.md 4.1, no jumps on mode entry); the hand's moves
 * toward the foot's own place take the offset up (the foot waits for the hand), so the
 * mapping is absolute again once the hand has come to the foot.  It also sets the leg's
 * stepped target (hand_want): a foot the hand moves along the floor stands until the
 * target is 2 cm away, then steps there on an arc.  ft: the leg's ctl_foot_target for
 * the hand that drives it, when the caller has it this frame (plan_limbs), else NULL. */
void ctl_leg_takeover(const struct ctl_model *m, struct ctl_state *s, int l, float dt,
    const float *ft);
/* Where leg l's ankle is headed this frame before the limbs advance: a hand's eased foot
 * target, or the plant. */
void ctl_limb_target(const struct ctl_model *m, const struct ctl_state *s,
    const struct map_body *body, int l, vec3 out);
/* World positions and rotations of both ankles in a local pose (each leg's chain only). */
void ctl_pose_ankles(const struct ctl_model *m, versor *lrot, vec3 *lpos, vec3 pos[2],
    versor rot[2]);
/* A clip's own pose at the cursor (neutral under it), before entry offsets and blends. */
void ctl_clip_pure(const struct ctl_model *m, const struct clip_cursor *cur, int motion,
    versor *lrot, vec3 *lpos);

/* ctl_body.c */
/* After the limbs are found (rest pose world transforms): feet, stance, balance, wrist
 * axes.  ctl_body_postures after the key postures are loaded: their centres of mass. */
void ctl_body_setup(struct ctl_model *m, vec3 *wpos, versor *wrot);
void ctl_body_postures(struct ctl_model *m);
/* The pelvis (world) over the feet: foot[g] the ankles (world), planted[g] whether leg g
 * stands on its foot; d_bs the waist displacement the pelvis follows (body frame, already
 * scaled by the posture's amount), com_bs the upper body's centre of mass relative to the
 * pelvis (body frame); lifted the leg a hand lifts (-1 none) by `lift` metres.  With both
 * feet planted the whole body's centre of mass is kept near their support polygon
 * (body.com_margin); what the pelvis may not take of the waist displacement the trunk
 * does, turning toward the feet: *trunk (NULL: not wanted) gets that turn, identity when
 * none is needed. */
void ctl_body_pelvis(const struct ctl_model *m, const struct map_body *body,
    const versor hips_rot, vec3 foot[2], const int planted[2], const vec3 d_bs,
    const vec3 com_bs, int lifted, float lift, vec3 out, versor trunk);
/* Turn the upper body by trunk (a world rotation about the Spine joint, from
 * ctl_body_pelvis) in a local pose whose root rotation is lrot[m->hips]. */
void ctl_body_trunk(const struct ctl_model *m, versor *lrot, const versor trunk);
/* A planted ankle that the hip cannot reach rolls onto the ball: the smallest heel lift
 * (at most body.heel_lift) that brings it within reach of hip; the rolled ankle goes to
 * ankle, the angle (radians, about the lateral axis) is returned. */
float ctl_body_heel(const struct ctl_model *m, int g, const vec3 hip, const vec3 ankle0,
    const versor heading, float reach, vec3 ankle);
/* A swing ankle target moved to keep body.foot_gap beside the other ankle. */
void ctl_body_gap(const struct ctl_model *m, const struct map_body *body, int leg,
    const vec3 other, vec3 want);
/* The hand's rotation (lrot[end]) limited to the wrist's range, its twist moved to the
 * forearm (lrot[mid]). */
void ctl_body_wrist(const struct ctl_model *m, int arm, versor *lrot, int mid, int end);

/* ctl_gesture.c */
/* The speed (m/s) of the hand driving a gesture row's limb, along the row's direction
 * (negative when it moves the other way); -1 when no tracked hand drives that limb in
 * its fingers' mode: an arm in arm or sync mode, a leg in leg mode or (the opposite
 * leg, sideways mirrored) sync mode.  When both hands drive one leg, the faster. */
float ctl_gesture_speed(const struct ctl_state *s, const struct cfg_motion *row);
/* One frame of every gesture row: a row is armed while its speed is below half its
 * threshold and fires once it has been above the threshold for motion.gesture_time,
 * while allowed (position control) and the hands are not moving together.  Returns the
 * row to play (the largest margin; ties in table order) and disarms every row the same
 * thrust satisfies, or -1. */
int ctl_gesture_step(const struct ctl_model *m, struct ctl_state *s, float dt, int allowed);

/* ctl_view.c */
void ctl_view_fill(const struct ctl_model *m, const struct ctl_state *s,
    const struct ctl_pose *p, struct ctl_view *v);

#endif
