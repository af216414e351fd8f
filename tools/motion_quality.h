/* SPDX-License-Identifier: MIT */
/* motion_quality.h - motion-quality metrics over a replayed sequence of poses (issue 12,
 * `make motion-report`): planted-foot slide, lowest foot point, joint step while the input
 * is still, and how often the centre of mass stands near the support polygon.
 *
 * Definitions (heights are y in the control frame, the floor is y = 0, "horizontal" is the
 * x-z plane; rest heights are taken from the skeleton's bind pose, measured above its lowest
 * foot point, so they do not depend on where the BVH puts its root):
 *
 * Low point.  A foot point (ankle *Foot, ball *ToeBase, toe tip) at most MQ_PLANT_DH above
 *   its own rest height.
 * Planted foot.  A foot whose ball or ankle (heel) is low becomes planted on a frame where
 *   that point (the ball when it is low) moves horizontally slower than MQ_PLANT_V (first
 *   frame of a replay: speed 0), and stays planted, at any speed, until the first frame
 *   neither is low.  Speed only decides the start, so a foot that slides fast along the
 *   floor is still measured.
 * Slide.  The ball is the tracked point (a foot rolling on its ball or heel moves its ankle
 *   while the contact stays put).  A planted foot is anchored at its ball's horizontal
 *   position on the first frame its ball is low and no hand drives its leg
 *   (ctl_view.driven: a foot the user moves is being placed; it is anchored again where
 *   the hand lets it go, or where the ball comes down again).  The slide of an anchored
 *   interval is the largest horizontal distance of the ball from its anchor; the metric is
 *   the largest over every interval of both feet.
 * Lowest foot point.  The smallest y over both feet's ankle (*Foot), ball (*ToeBase) and
 *   toe tip (the End Site under the ball, when the skeleton has one), over every frame.
 * Still step.  On a frame whose input is still -- each glove's sample equals the previous
 *   frame's in everything but its time stamp, or that glove is absent on both frames --
 *   and where no clip plays (control=motion moves the body by design), the largest
 *   |p_t - p_{t-1}| over the joints (End Sites left out).  The first frame has no step.
 * Centre of mass.  Segment masses and centres after Winter's anthropometric table
 *   (core/model/winter.h).  The support polygon is the convex hull of the floor projections of
 *   the planted feet's low points (ankle for the heel, ball, toe tip).  A frame counts as
 *   "near" when the horizontal distance from the centre of mass to that polygon is at most
 *   MQ_COM_NEAR (0 inside; a bone-line foot has no width, which the tolerance stands for).
 *   Frames with no planted foot (airborne, a foot lifted with the other off the floor)
 *   are excluded and counted.
 * Waist centre of mass.  The same distance over the frames of waist control alone
 *   (control=waist, issue 27 item 1): the share within MQ_COM_NEAR and the largest.
 * Flight.  A frame of a cyclic clip (the walk) on which no foot point of either foot is
 *   low; the longest run of such frames, in seconds (a walk has none).
 *
 * All arithmetic is deterministic; nothing here allocates or prints. */
#ifndef GP_MOTION_QUALITY_H
#define GP_MOTION_QUALITY_H

#include "core/step/ctl.h"
#include "core/step/glove.h"
#include "core/model/skel.h"

#define MQ_PLANT_DH 0.02 /* m above a point's rest height: it touches the floor */
#define MQ_PLANT_V 0.30  /* m/s: a low foot slower than this becomes planted */
#define MQ_COM_NEAR 0.05 /* m: centre of mass this close to the support polygon */
#define MQ_SEG_MAX 16

/* Foot points, in the order of mq_body.foot[side][]. */
enum mq_point { MQ_ANKLE, MQ_BALL, MQ_TOE, MQ_POINTS };

struct mq_seg {
	int prox[2], dist[2]; /* joint indices; a pair is averaged (the same twice: one joint) */
	double mass;          /* fraction of the body's mass */
	double at;            /* centre of mass, fraction of the way from prox to dist */
};

/* What the metrics need from a skeleton, resolved once. */
struct mq_body {
	int n;                               /* nodes */
	int foot[2][MQ_POINTS];              /* [0 left, 1 right][point]; toe -1 when absent */
	double rest_h[2][MQ_POINTS];         /* rest heights above the lowest foot point */
	unsigned char joint[CTL_MAX_NODES];  /* 1 for a joint, 0 for an End Site */
	int nseg;                            /* 0: no centre of mass (joints missing) */
	struct mq_seg seg[MQ_SEG_MAX];
	char com_missing[SKEL_NAME_MAX];     /* the first joint the mass table did not find */
};

/* A worst value and where it was: frame time, joint (or -1), and a tag mq_merge sets. */
struct mq_worst {
	double v, t;
	int joint, tag;
};

struct mq_stats {
	long frames;
	struct mq_worst slide;   /* m, max; v = 0 when no foot was ever planted */
	struct mq_worst lowest;  /* m, min */
	struct mq_worst step;    /* m, max over still frames */
	long still;              /* frames whose step was measured */
	long planted_frames;     /* frames with at least one planted foot (COM measured) */
	long com_near;           /* of those, COM within MQ_COM_NEAR of the support polygon */
	long com_excluded;       /* frames with no planted foot */
	/* waist control alone (control=waist): the centre of mass against the support */
	long waist_frames;       /* control=waist frames with a planted foot */
	long waist_near;         /* of those, COM within MQ_COM_NEAR of the support polygon */
	struct mq_worst waist_com; /* m, max distance outside the polygon; joint -1 */
	/* flight in walks: both feet off the floor (no foot point low) during a cyclic clip */
	long walk_frames;        /* frames of a cyclic clip */
	long flight_frames;      /* of those, with no foot point low */
	struct mq_worst flight;  /* s, the longest flight (t: where it ended); joint -1 */
};

/* The running state over one replay. */
struct mq_acc {
	struct mq_stats st;
	int planted[2];
	int anchored[2];         /* planted and not driven: the slide is measured */
	double anchor[2][2];     /* x, z of the ball where it was anchored */
	vec3 prev[CTL_MAX_NODES];
	int have_prev;
	struct glove_sample glove[2];
	int have_glove[2];
	double air;              /* s of the flight going on in a cyclic clip */
};

/* Resolve the feet (Left/RightFoot, Left/RightToeBase: required, GP_ENOENT naming the
 * missing joint) and the mass table (optional: nseg = 0 and com_missing set when the
 * skeleton lacks one of its joints).  sk->n must be at most CTL_MAX_NODES. */
int mq_body_init(struct mq_body *b, const struct skel *sk, struct gp_error *err);

void mq_begin(struct mq_acc *a);
/* One frame: its time and dt, the samples fed to it (NULL: absent), the pose and view the
 * core gave. */
void mq_frame(struct mq_acc *a, const struct mq_body *b, double t, double dt,
    const struct glove_sample *const glove[2], const struct ctl_pose *pose,
    const struct ctl_view *view);
/* Fold s into *total (which starts zeroed), tagging the worst values taken with tag. */
void mq_merge(struct mq_stats *total, const struct mq_stats *s, int tag);
/* The waist centre-of-mass and walk-flight part of mq_merge. */
void mq_merge_body(struct mq_stats *total, const struct mq_stats *s, int tag);

/* Gait figures of a walk (issue 27 item 10), from world joint positions frame by frame,
 * the same way for a replay and for motion capture.  A foot is on the floor on a frame
 * where its ankle or its ball is within MQ_PLANT_DH of that point's lowest over the
 * sequence and moves at most MQ_GAIT_SLOW along the floor (to or from a neighbouring
 * frame: a foot lands at speed and leaves from still; the swinging foot passes at two to
 * three times the walking speed, however low); a heel strike is the first frame of a run
 * on the floor, a swing a run off it.
 *   knee_min      least knee flexion (180 - the hip-knee-ankle angle) over each foot's
 *                 time on the floor, the mean of every such run that starts and ends in
 *                 the sequence, degrees
 *   double_pct    share of the frames between the first and the last heel strike with
 *                 both feet on the floor, per cent
 *   toe_clear     lowest toe tip (the End Site under the ball, else the ball) above its
 *                 own lowest in the middle third of each whole swing, mean, m
 *   stride_legs   twice the mean step (the distance along the walk between the two ankles
 *                 at each heel strike) over the leg length (hip-knee + knee-ankle, frame 0)
 *   cadence       steps per minute: 60 over the mean time between consecutive heel strikes
 * Joints: <Side>UpLeg, <Side>Leg, <Side>Foot, <Side>ToeBase, or UpperLeg_<S>,
 * LowerLeg_<S>, Foot_<S>, Toes_<S> (S L or R). */
#define MQ_GAIT_SLOW 1.0 /* m/s */
struct mq_gait {
	int strikes, stances, swings;  /* what the figures are means over */
	double knee_min, double_pct, toe_clear, stride_legs, cadence;
};
/* w[f * sk->n + j] world positions of n frames dt apart.  0, or GP_ENOENT naming a joint
 * that is missing, or GP_ELIMIT when the walk has fewer than two heel strikes. */
int mq_gait(const struct skel *sk, const vec3 *w, int n, double dt, struct mq_gait *out,
    struct gp_error *err);

/* The centre of mass of a pose (b->nseg > 0). */
void mq_com(const struct mq_body *b, const struct ctl_pose *pose, double out[3]);
/* Distance from p to the convex hull of n points (x, z pairs), 0 inside or on it; one point
 * or collinear points give the distance to that point or segment.  Reorders pts.  n >= 1. */
double mq_hull_distance(double (*pts)[2], int n, const double p[2]);
/* Do two samples say the same, time stamps aside? */
int mq_same_sample(const struct glove_sample *a, const struct glove_sample *b);

/* --- limb metrics (issue 27) -----------------------------------------------------------
 * Kept apart from the foot and balance metrics above, with their own accumulator.
 *
 * Slow frame.  Every glove with a tracked sample moves its raw position at most
 *   MQ_SLOW_HAND since the previous frame (a glove that is absent or untracked on either
 *   frame does not count against it), and no clip plays (control=motion moves the body by
 *   design).  The first frame is not slow.
 * Jump.  On slow frames, the largest |p_t - p_{t-1}| over the body's joints: End Sites and
 *   the fingers (every node below *Hand, which the glove's bends curl as fast as they
 *   change) left out.
 * Pop.  On every frame, clips included, the largest change of a body joint's per-frame
 *   move, |p_t - 2 p_{t-1} + p_{t-2}|: a joint that suddenly moves (or stops) where it
 *   moved smoothly before.
 * Elbow, knee.  The smallest angle at the mid joint of each arm (*Arm, *ForeArm, *Hand) and
 *   leg (*UpLeg, *Leg, *Foot), in degrees: 180 is straight, a human elbow folds to about 35.
 * Switch turn.  The largest per-frame rotation, in degrees, of a hand (*Hand) or a foot
 *   (*Foot) on slow frames within MQ_SWITCH_WINDOW s after a mode switch (a hand's mode,
 *   the control family, active_leg or a limb's being driven by a hand changed): what the
 *   switch itself turns, not a glove that jumps.
 * Skate.  A foot whose ball is low (MQ_PLANT_DH) is anchored at the ball's horizontal
 *   position on the first such frame; skate is the largest horizontal distance of the ball
 *   from that anchor while it stays low, whatever moves the foot (a hand, a clip): a foot
 *   on the floor either stays put or lifts to move. */
#define MQ_SLOW_HAND 0.006     /* m per frame */
#define MQ_SWITCH_WINDOW 0.5   /* s after a mode switch */

struct mq_limb_body {
	int chain[LIMB_COUNT][3];            /* start, mid, end per enum ctl_limb */
	unsigned char body[CTL_MAX_NODES];   /* 1 for a joint neither an End Site nor a finger */
};

struct mq_limb_stats {
	long frames;
	long slow;                           /* frames whose jump was measured */
	struct mq_worst jump;                /* m, max over slow frames */
	struct mq_worst pop;                 /* m, max */
	struct mq_worst elbow, knee;         /* degrees, min */
	long switch_frames;                  /* frames measured for the switch turn */
	struct mq_worst turn;                /* degrees, max */
	struct mq_worst skate;               /* m, max */
};

struct mq_limb_acc {
	struct mq_limb_stats st;
	vec3 prev[CTL_MAX_NODES], prev2[CTL_MAX_NODES];
	versor prev_rot[LIMB_COUNT];
	int frames_seen;                     /* 0, 1, 2 (or more) frames kept */
	float hand_pos[2][3];
	int hand_ok[2];                      /* hand_pos holds a tracked sample */
	int prev_mode[2], prev_family, prev_leg, prev_driven[LIMB_COUNT];
	double switch_t;                     /* time of the last mode switch, or -inf */
	int anchored[2];
	double anchor[2][2];
};

/* Resolve the limbs' joints (GP_ENOENT naming the first missing one). */
int mq_limb_init(struct mq_limb_body *lb, const struct skel *sk, struct gp_error *err);
void mq_limb_begin(struct mq_limb_acc *a);
/* One frame, as mq_frame (b for the foot points and which nodes are joints). */
void mq_limb_frame(struct mq_limb_acc *a, const struct mq_body *b,
    const struct mq_limb_body *lb, double t, const struct glove_sample *const glove[2],
    const struct ctl_pose *pose, const struct ctl_view *view);
void mq_limb_merge(struct mq_limb_stats *total, const struct mq_limb_stats *s, int tag);
/* The angle in degrees at m between a - m and e - m (180 when either is zero). */
double mq_mid_angle(const float a[3], const float m[3], const float e[3]);

#endif
