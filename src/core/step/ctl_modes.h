/* SPDX-License-Identifier: MIT */
/* ctl_modes.h - the small pure state machines inside the control step (docs/design.md §4):
 * finger hysteresis, hand modes, the one-leg rule, waist engage/release, motion triggers
 * and clip playback.  Private to src/core and its tests; each is a plain struct plus a
 * function that advances it by one frame, so tests can drive them without a character. */
#ifndef GP_CTL_MODES_H
#define GP_CTL_MODES_H

#include "core/format/config.h"
#include "core/step/glove.h"

/* A finger counts as bent above `on` and as straight again below `off` (off < on); between
 * the two it keeps its previous state. */
static inline int
ctl_finger_bent(int was_bent, float bend, float on, float off)
{
	/* NaN compares false both ways, so a garbage bend keeps the previous state (inline:
	 * ten calls a frame) */
	if (bend > on)
		return 1;
	if (bend < off)
		return 0;
	return was_bent;
}

/* Hand mode latch.  hold: the mode follows the fingers as they are (thumb bent -> sync,
 * else index bent -> arm, else leg).  toggle: each time a finger becomes bent it flips its
 * latch (thumb flips sync, index flips arm) and releasing it changes nothing; sync still
 * wins over arm. */
struct ctl_latch {
	int prev_thumb, prev_index; /* finger states seen last frame */
	int sync, arm;              /* toggle latches */
};
void ctl_latch_reset(struct ctl_latch *l);
/* Returns enum ctl_hand (HAND_LEG, HAND_ARM or HAND_SYNC). */
int ctl_latch_mode(struct ctl_latch *l, const int bent[FINGER_COUNT], int finger_switch);

/* The leg a hand in mode `mode` drives: its own (leg), the opposite one (sync), or -1. */
int ctl_hand_leg(int hand, int mode);

/* One leg at a time.  Each hand that would drive a leg is a candidate; its displacement is
 * the distance of its foot target from an anchor that is set where the hand entered the
 * mode and then trails the target with time constant `window` (a high-pass of the target:
 * how far the hand moved recently).  The active hand changes only when the other candidate
 * leads by more than `hyst` metres; with two candidates for different legs and none active
 * yet, neither leg follows until one leads by `hyst`.  Two candidates for the same leg
 * (one hand in leg mode, the other in sync mode) make that leg follow at once, the hand on
 * its own side first. */
struct ctl_legpick {
	int active;              /* hand driving its leg: -1 none, 0 L, 1 R */
	int leg[2];              /* leg each hand drove last frame, -1 none */
	float anchor[2][3];
	float disp[2];           /* metres */
	int k_ok;                /* 1: k is the trailing factor for k_dt and k_window */
	float k_dt, k_window, k; /* the last frame's (every frame has the same, mostly) */
};
void ctl_legpick_reset(struct ctl_legpick *p);
/* leg[i]: the leg hand i would drive (-1 none); target[i]: its foot target, metres.
 * Returns the active leg (-1 none, 0 L, 1 R). */
int ctl_legpick_step(struct ctl_legpick *p, const int leg[2], float target[2][3],
    float dt, float window, float hyst);

/* Hand velocity from timestamped samples (by their own timestamps, so replay rate and
 * sample rate need not match).  The velocity is the least-squares slope of the newest n
 * samples, n >= 2 chosen as small as the hand's measured tremor allows: the smallest n
 * whose slope noise (noise / sqrt(sum (t_i - mean t)^2)) is at most glove.velocity_noise,
 * within glove.velocity_window seconds and CTL_VEL_HIST samples.  Noiseless input
 * measures no tremor and gets n = 2, the difference of the last two samples; a P5 that
 * jitters by a few millimetres gets about 0.15 s, so its velocity no longer turns by tens
 * of degrees from frame to frame.  A hand that has brought no new sample for more than
 * glove.still_time seconds counts as still. */
#define CTL_VEL_HIST 32
#define CTL_VEL_RES (CTL_VEL_HIST - 2)
struct ctl_vel {
	int have;        /* tracked samples in the history, 0 .. CTL_VEL_HIST */
	int head;        /* index of the newest */
	double t[CTL_VEL_HIST];      /* their timestamps */
	float pos[CTL_VEL_HIST][3];  /* their positions, raw user frame */
	/* squared chord residuals of the inner samples (see vel_noise in ctl_modes.c): in
	 * arrival order (a ring) and sorted, so the median costs one insert and one removal */
	int nres, res_head;
	float res[CTL_VEL_RES], res_sorted[CTL_VEL_RES];
	int res_nan;     /* a NaN residual has entered since the reset: the sorted array is
	                  * kept by linear search from then on */
	double t_new;    /* frame time when the latest new sample arrived */
	float noise;     /* m: per-axis position noise of the recent samples */
	int span;        /* samples the latest velocity was fitted over */
	float v[3];      /* m/s, raw user frame */
};
void ctl_vel_reset(struct ctl_vel *v);
/* Feed the glove's latest sample at frame time `now`; tracked = its position is valid.
 * c gives glove.still_time, glove.velocity_window and glove.velocity_noise.  A lost hand
 * has zero velocity and forgets its samples. */
void ctl_vel_update(struct ctl_vel *v, const struct gp_config *c, const float pos[3],
    double sample_t, int tracked, double now);
/* The plain reference of ctl_vel_update (two passes, linear searches): the same bits in
 * every field, for tests. */
void ctl_vel_update_ref(struct ctl_vel *v, const struct gp_config *c, const float pos[3],
    double sample_t, int tracked, double now);

/* The measure waist control uses: speeds (m/s) of both hands and the angle (radians)
 * between their velocities (pi when either is zero). */
struct ctl_pair {
	float speed[2];
	float angle;
};
void ctl_pair_measure(const float v0[3], const float v1[3], struct ctl_pair *out);

/* Waist engage/release (docs/design.md §4.2, glovepup.conf(5) "Waist control").
 * Engage: both speeds >= engage_speed and angle <= engage_angle, held engage_time.
 * Release: "apart" (both speeds >= release_still_speed and > 0, angle > release_angle) or
 * "alone" (one speed >= engage_speed while the other < release_still_speed), held
 * release_hold.  Two still hands satisfy neither, so they never release. */
enum ctl_waist_ev { WAIST_NONE, WAIST_ENGAGE, WAIST_RELEASE };
struct ctl_waistdet {
	int engaged;
	float engage_timer;   /* s the engage condition has held */
	float release_timer;  /* s the release condition has held */
	int release_why;      /* 0 none, 1 apart, 2 alone */
};
void ctl_waistdet_reset(struct ctl_waistdet *w);
int ctl_waist_together(const struct gp_config *c, const struct ctl_pair *p);
int ctl_waist_apart(const struct gp_config *c, const struct ctl_pair *p);
/* Advance; `valid` = both gloves tracked (otherwise the timers reset and nothing changes).
 * Returns enum ctl_waist_ev for this frame. */
int ctl_waistdet_step(struct ctl_waistdet *w, const struct gp_config *c,
    const struct ctl_pair *p, int valid, float dt);

/* Motion table conditions.  Margin > 0 when the condition holds: how far past its
 * threshold the waist point is (metres). */
float ctl_motion_margin(const struct cfg_motion *m, const float waist[3]);
/* Re-arming: a row is armed once the waist point is inside its threshold (condition
 * false); triggering disarms it.  Update armed[] for every row, then return the armed
 * row whose condition holds with the largest margin (ties: table order), or -1. */
int ctl_motion_trigger(const struct gp_config *c, int armed[CFG_MAX_MOTIONS],
    const float waist[3], int allowed);

/* Clip playback clock.  Forward from 0 to length; during the first `cancel` seconds,
 * `near_start` (the waist point back within cancel_radius of where the gesture started)
 * reverses it (backward to 0, then done, cancelled); afterwards it plays to the end.  A
 * cyclic clip whose condition still holds at the end wraps into the next cycle. */
enum ctl_play_ev { PLAY_EV_NONE, PLAY_EV_CANCEL, PLAY_EV_WRAP, PLAY_EV_DONE,
	PLAY_EV_CANCELLED };
struct ctl_play {
	int dir;          /* enum ctl_playback */
	double time;      /* s into the current cycle */
	double length;    /* s */
	int cycle;        /* completed cycles */
	int cancelled;    /* playing backward after a cancellation */
	int ending;       /* a cyclic clip will not wrap again */
	double window;    /* s: cancellable before this clip time; < 0: the row's cancel */
	double stop;      /* s: the clip ends here (a walk's graceful stop); < 0: none */
	double rate;      /* playback speed, +1 forward; eases to -1 after a cancellation */
	double turn;      /* s the rate takes from +1 to -1 (motion.reverse_time); 0: at once */
};
void ctl_play_start(struct ctl_play *p, double length);
/* Advance by dt.  cond: the clip's condition holds now; blend: the blend-out time (a cyclic
 * clip decides whether it ends when it enters its last `blend` seconds). */
int ctl_play_step(struct ctl_play *p, const struct cfg_motion *m, double dt, int cond,
    int near_start, double blend);
/* Seconds left in the cancellation window (0 when closed or backward). */
double ctl_play_cancel_left(const struct ctl_play *p, const struct cfg_motion *m);

#endif
