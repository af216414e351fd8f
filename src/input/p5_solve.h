/* SPDX-License-Identifier: MIT */
/* p5_solve.h - P5 LED angles -> hand pose: per-LED triangulation from the tower's two
 * heads, outlier rejection by the factory LED geometry, and a least-squares rigid fit
 * (Horn's quaternion method) to the feature-12 LED model.  Pure; docs/p5-protocol.md §3.
 *
 * Tower frame T (right-handed, metres): origin midway between the heads, x to the user's
 * right, y up, z from the tower toward the user.  User frame (docs/design.md §1, left-handed):
 * x right, y up, z forward = toward the tower, so user = (x, y, -z) of T. */
#ifndef GP_P5_SOLVE_H
#define GP_P5_SOLVE_H

#include <cglm/cglm.h>

#include "input/p5_decode.h"

#define P5_DEG2RAD 0.017453292519943295
#define P5_INCH 0.0254
#define P5_LOWER_TILT_DEG 17.0   /* nominal tilt of the lower head (up), glove type 0 */
#define P5_UPPER_TILT_DEG -10.0  /* nominal tilt of the upper head (down) */
#define P5_DEFAULT_SEP_M 0.20066 /* 7.9 in, used until feature 6 is read */
#define P5_OUTLIER_REL 0.20f     /* libp5glove's pairwise distance tolerance */

/* Which pair of feature-6 bytes belongs to which head is unconfirmed (docs/p5-protocol.md §1). */
enum p5_head_order {
	P5_HEADS_LOWER_FIRST = 0,  /* libp5glove: bytes 1,2 lower head; 3,4 upper head */
	P5_HEADS_UPPER_FIRST = 1   /* Kenner / Fischman reading: bytes 1,2 upper head */
};

/* Per-unit calibration, from feature reports 6 and 12. */
struct p5_calib {
	float sep;            /* head separation, m */
	float tilt_lower;     /* radians: lower head's vertical offset incl. correction */
	float tilt_upper;     /* radians: upper head's vertical offset incl. correction */
	float hcorr;          /* radians: horizontal correction of the upper head */
	vec3 model[P5_LEDS];  /* LED positions in the glove frame, m (feature 12, x negated) */
	int have_model;       /* feature 12 was read (else model holds the reference unit) */
	int glove_type;       /* feature 12 byte 1, -1 unknown */
};

/* Nominal calibration: no corrections, 7.9 in, and the LED model of the reference unit
 * captured in docs/p5-protocol.md's appendix (have_model = 0 says it is not this glove's). */
void p5_calib_default(struct p5_calib *c);
void p5_calib_apply_f6(struct p5_calib *c, const struct p5_feature6 *f6, int head_order);
void p5_calib_apply_f12(struct p5_calib *c, const struct p5_feature12 *f12);

/* One LED from its raw (unwrapped) values into the tower frame.  Returns 0, or GP_ERANGE
 * when the two vertical rays do not meet in front of the tower (tan v1 <= tan v2). */
int p5_triangulate(const struct p5_calib *c, int v2, int v1, int h, vec3 out_t);

/* Mark LEDs whose distances to the others disagree with the model (relative error above
 * max_rel) for most of the other LEDs as rejected: keep[i] = 0.  Iterates, worst first,
 * while at least two LEDs are left.  Of two LEDs that disagree, the second (dimmer) is
 * dropped.  Returns the number kept. */
int p5_reject_outliers(const struct p5_calib *c, const int *led, vec3 *p, int n,
    float max_rel, int *keep);

/* Least-squares rigid fit p_i ~ R m_i + t (Horn 1987).  q rotates model to measured.
 * Returns 0, or GP_ERANGE when n < 3 or the points are (nearly) collinear, so that
 * rotation about their line is unobservable. */
int p5_fit_rigid(vec3 *m, vec3 *p, int n, versor q, vec3 t, float *rms);

/* What one report's LEDs give. */
struct p5_pose {
	int nseen;        /* LEDs in the report */
	int nused;        /* after outlier rejection and triangulation failures */
	int have_pos, have_ori;
	vec3 pos_t;       /* glove origin, tower frame */
	versor q_t;       /* glove frame -> tower frame */
	vec3 pos;         /* glove origin, user frame, m */
	versor q;         /* orientation in the user frame */
	float ypr[3];     /* radians, from q (see p5_ypr_from_quat) */
	float rms;        /* fit residual, m (0 without a fit) */
	vec3 led_t[P5_SLOTS];  /* triangulated LEDs per slot, tower frame */
	int led_ok[P5_SLOTS];  /* slot used in the solve */
};

/* Solve one report.  raw[s] = unwrapped (v2, v1, h) of slot s, led[s] = LED number or -1.
 * With 1-2 LEDs the position uses q_hold (the last good orientation, or identity when
 * NULL) and have_ori = 0. */
void p5_solve(const struct p5_calib *c, const int led[P5_SLOTS], int raw[P5_SLOTS][3],
    const versor q_hold, float max_rel, struct p5_pose *out);

/* Yaw about y, pitch about x, roll about z, applied in that order:
 * R = Ry(yaw) Rx(pitch) Rz(roll), column vectors, angles in radians. */
void p5_ypr_from_quat(const versor q, float ypr[3]);
/* The inverse is map_quat_from_ypr (src/core/step/map.h). */

#endif
