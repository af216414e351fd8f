/* SPDX-License-Identifier: MIT */
/* test_body.c - how the body moves (docs/design.md §4.1-4.3, src/core/step/ctl_body.c): the
 * stance, the pelvis following the waist point over planted feet, still hands giving a
 * still body, clips that start from the pose on screen and leave the feet where they
 * stand, feet above the floor, weight shift, the gap between the legs, the wrist's range,
 * and degenerate input. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "motion_quality.h"
#include "rig.h"

#define FLOOR_TOL 0.005f
#define DEG (3.14159265f / 180.0f)

static const char *const foot_points[] = {
	"LeftFoot", "LeftToeBase", "RightFoot", "RightToeBase"
};

/* The lowest y of the ankles, balls and toe tips (the End Sites below the balls). */
static float
lowest_foot(const struct rig *r)
{
	const struct skel *sk = ctl_model_skel(r->m);
	float low = 1e9f;

	for (int i = 0; i < 4; i++) {
		int j = joint(r, foot_points[i]);

		if (r->pose.wpos[j][1] < low)
			low = r->pose.wpos[j][1];
		for (int c = j + 1; c < sk->n; c++)
			if (sk->parent[c] == j && r->pose.wpos[c][1] < low)
				low = r->pose.wpos[c][1];
	}
	return low;
}

static void
copy_pose(const struct rig *r, float out[][3])
{
	for (int i = 0; i < r->pose.n; i++)
		memcpy(out[i], r->pose.wpos[i], sizeof(out[i]));
}

static float
largest_move(const struct rig *r, float prev[][3])
{
	float worst = 0.0f;

	for (int i = 0; i < r->pose.n; i++) {
		float d = dist(r->pose.wpos[i], prev[i]);

		if (d > worst)
			worst = d;
	}
	return worst;
}

static int
finite_pose(const struct rig *r)
{
	for (int i = 0; i < r->pose.n; i++)
		for (int a = 0; a < 3; a++)
			if (!isfinite(r->pose.wpos[i][a]))
				return 0;
	return 1;
}

/* The knee bends forward: it lies ahead of the hip-ankle line (in the body's forward
 * direction, +z at heading 0). */
static float
knee_ahead(const struct rig *r, int side)
{
	int h = joint(r, side ? "RightUpLeg" : "LeftUpLeg");
	int k = joint(r, side ? "RightLeg" : "LeftLeg");
	int a = joint(r, side ? "RightFoot" : "LeftFoot");
	float t, hz = r->pose.wpos[h][2], az = r->pose.wpos[a][2];
	float hy = r->pose.wpos[h][1], ay = r->pose.wpos[a][1], ky = r->pose.wpos[k][1];

	t = fabsf(hy - ay) > 1e-6f ? (hy - ky) / (hy - ay) : 0.5f;
	return r->pose.wpos[k][2] - (hz + t * (az - hz));
}

/* At rest the knees are slightly flexed and forward; the pelvis stands lower than the
 * straight-legged skeleton's 0.95 m. */
static void
test_stance(void **state)
{
	struct rig *r = rig_new(NULL);

	(void)state;
	run(r, 5);
	assert_true(r->v.root[1] < 0.945f && r->v.root[1] > 0.90f);
	for (int s = 0; s < 2; s++)
		assert_true(knee_ahead(r, s) > 0.03f);
	assert_true(lowest_foot(r) > -FLOOR_TOL);
	rig_free(r);
}

/* Waist control: the pelvis follows the waist point by at least a third of its
 * displacement sideways, forward and back, goes down into a squat and up onto the toes;
 * the balls of the feet stay where they were; hands held still give a body held still. */
static void
test_pelvis_follows_waist(void **state)
{
	static const float dir[][3] = {
		{1, 0, 0}, {-1, 0, 0}, {0, 0, 1}, {0, 0, -1}, {0, -1, 0}, {0, 1, 0}
	};

	(void)state;
	for (size_t d = 0; d < sizeof(dir) / sizeof(dir[0]); d++) {
		struct rig *r = rig_new(NULL);
		float root0[3], ball0[2][3], prev[CTL_MAX_NODES][3], worst = 0.0f;
		int lb = joint(r, "LeftToeBase"), rb = joint(r, "RightToeBase");
		float speed = dir[d][1] != 0.0f ? 0.35f : 0.3f;

		run(r, 5);
		memcpy(root0, r->v.root, sizeof(root0));
		memcpy(ball0[0], r->pose.wpos[lb], sizeof(ball0[0]));
		memcpy(ball0[1], r->pose.wpos[rb], sizeof(ball0[1]));
		engage(r, dir[d][0], dir[d][1], dir[d][2]);
		/* on to about 0.25 m of waist displacement, short of every threshold */
		while (fabsf(r->v.waist[0]) + fabsf(r->v.waist[1] - 0.7f) +
		    fabsf(r->v.waist[2]) < 0.25f)
			move(r, 3, speed * dir[d][0], speed * dir[d][1], speed * dir[d][2], 1);
		run(r, 30);
		assert_int_equal(r->v.family, CTL_WAIST);
		for (int a = 0; a < 3; a += 2) {
			float w = r->v.waist[a] - (a == 1 ? 0.7f : 0.0f);

			if (fabsf(w) > 0.1f)
				assert_true((r->v.root[a] - root0[a]) / w >= 1.0f / 3.0f);
		}
		if (dir[d][1] < 0.0f)
			assert_true(r->v.root[1] < root0[1] - 0.2f);
		if (dir[d][1] > 0.0f) {
			int la = joint(r, "LeftFoot");

			assert_true(r->v.root[1] > root0[1] + 0.03f);
			assert_true(r->pose.wpos[la][1] > 0.09f);
		}
		assert_true(dist(r->pose.wpos[lb], ball0[0]) < 0.01f);
		assert_true(dist(r->pose.wpos[rb], ball0[1]) < 0.01f);
		assert_true(lowest_foot(r) > -FLOOR_TOL);
		for (int s = 0; s < 2; s++)
			assert_true(knee_ahead(r, s) > 0.0f);
		/* still hands: nothing moves */
		copy_pose(r, prev);
		for (int i = 0; i < 60; i++) {
			run(r, 1);
			if (largest_move(r, prev) > worst)
				worst = largest_move(r, prev);
			copy_pose(r, prev);
		}
		assert_true(worst <= 0.005f);
		rig_free(r);
	}
}

/* Waist control keeps its balance (issue 27): at waist positions over the whole range
 * inside the Table 1 thresholds (the key postures' among them), held still, the whole
 * body's centre of mass (Winter's segments, core/motion_quality.c) stays within 5 cm of
 * the support polygon of the feet's low points, the measure of `make motion-report`;
 * and standing up, the pelvis still goes at least a third of the waist point's way (in a
 * squat the trunk's lean takes the hips back). */
static void
test_com_over_feet(void **state)
{
	/* waist displacement from the rest point (x, y, z), m */
	static const float at[][3] = {
		{0.28f, 0, 0}, {-0.28f, 0, 0}, {0, 0, 0.28f}, {0, 0, -0.28f},
		{0.2f, 0, 0.2f}, {-0.2f, 0, -0.2f}, {0.2f, 0, -0.2f}, {0, -0.22f, -0.28f},
		{0, -0.22f, 0.28f}, {0.18f, 0, 0}, {0, 0, 0.18f}, {0, 0, -0.18f},
	};

	(void)state;
	for (size_t k = 0; k < sizeof(at) / sizeof(at[0]); k++) {
		struct rig *r = rig_new(NULL);
		struct mq_body b;
		struct gp_error err;
		double pts[6][2], com[3], d;
		float len = sqrtf(at[k][0] * at[k][0] + at[k][1] * at[k][1] + at[k][2] * at[k][2]);
		float u[3] = {at[k][0] / len, at[k][1] / len, at[k][2] / len}, w = 0.0f;
		int n = 0;

		assert_int_equal(mq_body_init(&b, ctl_model_skel(r->m), &err), GP_OK);
		assert_true(b.nseg > 0);
		run(r, 5);
		engage(r, u[0], u[1], u[2]);
		for (int i = 0; i < 400 && w < len; i++) {
			move(r, 3, 0.3f * u[0], 0.3f * u[1], 0.3f * u[2], 1);
			w = u[0] * r->v.waist[0] + u[1] * (r->v.waist[1] - 0.7f) +
			    u[2] * r->v.waist[2];
		}
		run(r, 30);
		assert_int_equal(r->v.family, CTL_WAIST);
		for (int s = 0; s < 2; s++)
			for (int p = 0; p < MQ_POINTS; p++) {
				int j = b.foot[s][p];

				if (j >= 0 && r->pose.wpos[j][1] <= b.rest_h[s][p] + MQ_PLANT_DH) {
					pts[n][0] = r->pose.wpos[j][0];
					pts[n][1] = r->pose.wpos[j][2];
					n++;
				}
			}
		assert_true(n >= 2);
		mq_com(&b, &r->pose, com);
		d = mq_hull_distance(pts, n, (double[2]){ com[0], com[2] });
		if (!(d <= MQ_COM_NEAR))
			fail_msg("waist %+.2f %+.2f %+.2f: centre of mass %.3f m outside the feet",
			    at[k][0], at[k][1], at[k][2], d);
		for (int a = 0; a < 3; a += 2)
			if (at[k][1] == 0.0f && fabsf(r->v.waist[a]) > 0.1f &&
			    !(r->v.root[a] / r->v.waist[a] >= 1.0f / 3.0f))
				fail_msg("waist %+.2f %+.2f %+.2f: pelvis %.3f of %.3f on axis %d",
				    at[k][0], at[k][1], at[k][2], r->v.root[a], r->v.waist[a], a);
		rig_free(r);
	}
}

/* Balance: bending forward takes the hips back relative to where the waist point alone
 * would put them, and a tilt to the right takes them left of it. */
static void
no_balance(struct gp_config *c)
{
	c->balance = 0.0f;
}

static void
test_balance(void **state)
{
	static const float dir[][3] = { {0, 0, 1}, {1, 0, 0} };

	(void)state;
	for (int d = 0; d < 2; d++) {
		struct rig *r[2] = { rig_new(NULL), rig_new(no_balance) };
		int a = d == 0 ? 2 : 0;

		for (int i = 0; i < 2; i++) {
			run(r[i], 5);
			engage(r[i], dir[d][0], dir[d][1], dir[d][2]);
			move(r[i], 3, 0.3f * dir[d][0], 0.0f, 0.3f * dir[d][2], 15);
			run(r[i], 30);
			assert_int_equal(r[i]->v.family, CTL_WAIST);
		}
		assert_float_equal(r[0]->v.waist[a], r[1]->v.waist[a], 1e-5);
		assert_true(r[0]->v.root[a] < r[1]->v.root[a] - 0.02f);
		rig_free(r[0]);
		rig_free(r[1]);
	}
}

/* A duck entered from a squat stays down: the pelvis never rises more than 3 cm above
 * the squat it started from before the clip's own rise. */
static void
test_duck_from_squat(void **state)
{
	struct rig *r = rig_new(NULL);
	float y0, high = 0.0f, low = 1e9f;

	(void)state;
	run(r, 5);
	engage(r, 0.0f, -1.0f, 0.0f);
	while (r->v.waist[1] > 0.36f)
		move(r, 3, 0.0f, -0.3f, 0.0f, 1);
	run(r, 30);
	assert_int_equal(r->v.family, CTL_WAIST);
	y0 = r->v.root[1];
	push_to_clip(r, 0.0f, -1.0f, 0.0f);
	assert_string_equal(r->v.motion_name, "duck");
	/* through the clip's way down and its hold, until it stands back up */
	while (r->v.family == CTL_MOTION && r->v.motion_time < 0.8) {
		if (r->v.root[1] > high)
			high = r->v.root[1];
		if (r->v.root[1] < low)
			low = r->v.root[1];
		assert_true(lowest_foot(r) > -FLOOR_TOL);
		run(r, 1);
	}
	assert_true(high < y0 + 0.03f);
	assert_true(low < y0 + 0.01f);
	rig_free(r);
}

/* A step from a lean does not snap upright: the head moves at most 3 cm a frame while the
 * clip starts, and the body ends standing upright. */
static void
test_step_from_lean(void **state)
{
	struct rig *r = rig_new(NULL);
	int head = joint(r, "Head");
	float prev[3], worst = 0.0f;

	(void)state;
	run(r, 5);
	engage(r, 1.0f, 0.0f, 0.0f);
	while (r->v.waist[0] < 0.25f)
		move(r, 3, 0.3f, 0.0f, 0.0f, 1);
	run(r, 30);
	push_to_clip(r, 0.15f, 0.0f, 0.0f);
	for (int i = 0; i < 40; i++) {
		memcpy(prev, r->pose.wpos[head], sizeof(prev));
		run(r, 1);
		if (dist(r->pose.wpos[head], prev) > worst)
			worst = dist(r->pose.wpos[head], prev);
	}
	if (worst > 0.03f)
		fail_msg("the head moved %.3f m in one frame", (double)worst);
	rig_free(r);
}

/* A clip leaves the feet where it puts them: from the clip's last frames on, through the
 * blend out and position control after it, no planted foot slides more than 2 cm; the
 * step ends with the feet hip width apart one step to the right. */
static void
test_feet_stay_after_clip(void **state)
{
	struct rig *r = rig_new(NULL);
	int lb = joint(r, "LeftToeBase"), rb = joint(r, "RightToeBase");
	float l0[3], r0[3];

	(void)state;
	run(r, 5);
	engage(r, 1.0f, 0.0f, 0.0f);
	push_to_clip(r, 1.0f, 0.0f, 0.0f);
	assert_string_equal(r->v.motion_name, "step_right");
	/* the hands go home slowly, after the cancellation window */
	run(r, 30);
	while (r->v.family == CTL_MOTION && r->v.motion_time < r->v.motion_length - 0.25)
		run(r, 1);
	memcpy(l0, r->pose.wpos[lb], sizeof(l0));
	memcpy(r0, r->pose.wpos[rb], sizeof(r0));
	for (int i = 0; i < 90; i++) {
		run(r, 1);
		assert_true(dist(r->pose.wpos[lb], l0) < 0.02f);
		assert_true(dist(r->pose.wpos[rb], r0) < 0.02f);
	}
	assert_int_equal(r->v.family, CTL_POSITION);
	assert_true(r->pose.wpos[lb][0] > 0.1f);
	assert_true(fabsf(r->pose.wpos[rb][0] - r->pose.wpos[lb][0] - 0.18f) < 0.03f);
	assert_true(lowest_foot(r) > -FLOOR_TOL);
	rig_free(r);
}

/* Leg control: a foot lifted high puts the pelvis over the support foot (3 cm or more);
 * a foot driven across the other at the same depth stops beside it. */
static void
test_weight_shift_and_gap(void **state)
{
	struct rig *r = rig_new(NULL);
	int lf = joint(r, "LeftFoot"), rf = joint(r, "RightFoot");
	float x0;

	(void)state;
	run(r, 5);
	x0 = r->v.root[0];
	move(r, 2, 0.0f, 0.2f, 0.0f, 36);    /* the right hand up: the right foot lifts */
	run(r, 30);
	assert_int_equal(r->v.active_leg, 1);
	assert_true(r->pose.wpos[rf][1] > 0.15f);
	assert_true(r->v.root[0] < x0 - 0.03f);
	move(r, 2, 0.0f, -0.2f, 0.0f, 36);   /* down again */
	run(r, 30);
	move(r, 2, -0.25f, 0.0f, 0.0f, 48);  /* across, at the same depth */
	run(r, 30);
	assert_int_equal(r->v.active_leg, 1);
	assert_true(dist(r->pose.wpos[lf], r->pose.wpos[rf]) >= 0.059f);
	assert_true(r->pose.wpos[rf][0] > r->pose.wpos[lf][0]);
	rig_free(r);
}

/* A limb that starts to follow a hand eases in: no jump on mode entry. */
static void
test_ease_in(void **state)
{
	struct rig *r = rig_new(NULL);
	int rh = joint(r, "RightHand");
	float prev[3], worst = 0.0f;

	(void)state;
	run(r, 5);
	r->g[1].pos[1] += 0.18f;              /* the hand is high already */
	run(r, 20);
	memcpy(prev, r->pose.wpos[rh], sizeof(prev));
	fingers(r, 1, 0.0f, 1.0f);            /* index bent: the arm takes the hand */
	for (int i = 0; i < 60; i++) {
		run(r, 1);
		if (dist(r->pose.wpos[rh], prev) > worst)
			worst = dist(r->pose.wpos[rh], prev);
		memcpy(prev, r->pose.wpos[rh], sizeof(prev));
	}
	assert_int_equal(r->v.hand[1], HAND_ARM);
	/* the ease peaks at 1.5 x body.ease_speed, 2.5 cm a frame; this target lies at the
	 * shoulder, inside the elbow's fold limit (ik.elbow_min), so the hand's last few
	 * frames bend around to the front of the shoulder at up to 3.5 cm: a curve, not a
	 * snap */
	assert_true(worst < 0.038f);
	rig_free(r);
}

static void
no_margin(struct gp_config *c)
{
	c->hold_margin = 0.0f;
}

/* motion.hold_margin: hands drifting 3 cm back and forth while walking do not stop the
 * walk (without the margin they do); bringing them home does. */
static void
test_walk_hysteresis(void **state)
{
	struct rig *r[2] = { rig_new(NULL), rig_new(no_margin) };
	int walked[2] = {0, 0};

	(void)state;
	for (int i = 0; i < 2; i++) {
		run(r[i], 5);
		engage(r[i], 0.0f, 0.0f, 1.0f);
		push_to_clip(r[i], 0.0f, 0.0f, 1.0f);
		assert_string_equal(r[i]->v.motion_name, "walk");
		while (r[i]->v.waist[2] < 0.34f)
			move(r[i], 3, 0.0f, 0.0f, 0.2f, 1);
		for (int k = 0; k < 8; k++) {
			move(r[i], 3, 0.0f, 0.0f, -0.12f, 15);   /* 3 cm back */
			move(r[i], 3, 0.0f, 0.0f, 0.12f, 15);    /* and forward */
			walked[i] += r[i]->v.family == CTL_MOTION;
		}
	}
	assert_int_equal(walked[0], 8);
	assert_true(walked[1] < 8);
	/* home: the walk ends within a cycle and a blend */
	while (r[0]->v.waist[2] > 0.0f)
		move(r[0], 3, 0.0f, 0.0f, -0.3f, 1);
	run(r[0], 90);
	assert_int_equal(r[0]->v.family, CTL_POSITION);
	rig_free(r[0]);
	rig_free(r[1]);
}

/* Steering: a walk with the hands leaning right turns right (clockwise seen from above,
 * +z toward +x) and keeps turning; ten minutes of circling stay finite and on the floor. */
static void
test_walk_steering(void **state)
{
	struct rig *r = rig_new(NULL);
	float p0[3], p1[3];
	double turned = 0.0;

	(void)state;
	run(r, 5);
	engage(r, 0.0f, 0.0f, 1.0f);
	push_to_clip(r, 0.0f, 0.0f, 1.0f);
	while (r->v.waist[2] < 0.34f)
		move(r, 3, 0.0f, 0.0f, 0.2f, 1);
	move(r, 3, 0.2f, 0.0f, 0.0f, 27);    /* lean right: waist x about 0.2 */
	assert_true(r->v.waist[0] > 0.15f);
	memcpy(p0, r->v.root, sizeof(p0));
	run(r, 60);
	memcpy(p1, r->v.root, sizeof(p1));
	/* moving on, and bending right: the second second's direction is right of the
	 * first's */
	{
		float a0 = atan2f(p1[0] - p0[0], p1[2] - p0[2]), a1;

		run(r, 60);
		a1 = atan2f(r->v.root[0] - p1[0], r->v.root[2] - p1[2]);
		turned = a1 - a0;
		if (turned < -GLM_PI)
			turned += 2.0 * GLM_PI;
		assert_true(turned > 0.3);
	}
	for (int i = 0; i < 36000 && r->v.family == CTL_MOTION; i += 600) {
		run(r, 600);
		assert_true(finite_pose(r));
		assert_true(lowest_foot(r) > -FLOOR_TOL);
		/* the heading stays wrapped, however many turns */
		assert_true(r->v.heading > -3.1416f && r->v.heading <= 3.1416f);
		assert_true(r->v.turn > 0.0f);
	}
	assert_int_equal(r->v.family, CTL_MOTION);
	/* circling, not wandering off: within a few metres of where it began */
	assert_true(fabsf(r->v.root[0]) < 6.0f && fabsf(r->v.root[2]) < 6.0f);
	rig_free(r);
}

static void
wrist_follow(struct gp_config *c)
{
	c->wrist = CFG_WRIST_FOLLOW;
}

static float
angle_deg(const float *a, const float *b, const float *c, const float *d)
{
	float u[3], v[3], nu, nv, dot;

	for (int i = 0; i < 3; i++) {
		u[i] = b[i] - a[i];
		v[i] = d[i] - c[i];
	}
	nu = sqrtf(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
	nv = sqrtf(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
	dot = (u[0] * v[0] + u[1] * v[1] + u[2] * v[2]) / (nu * nv);
	dot = dot > 1.0f ? 1.0f : dot < -1.0f ? -1.0f : dot;
	return acosf(dot) * 57.2957795f;
}

/* ik.wrist = follow: whatever the glove's orientation, the hand bends at most about 80
 * degrees against the forearm; a moderate turn is followed. */
static void
test_wrist_range(void **state)
{
	struct rig *r = rig_new(wrist_follow);
	int fa = joint(r, "RightForeArm"), hd = joint(r, "RightHand");
	int mid = joint(r, "RightHandMiddle1");
	int idx = joint(r, "RightHandIndex1"), pin = joint(r, "RightHandPinky1");
	float worst = 0.0f, bent, h0[3], m0[3];

	(void)state;
	fingers(r, 1, 0.0f, 1.0f);
	run(r, 30);
	for (int y = -180; y <= 180; y += 30)
		for (int p = -90; p <= 90; p += 30)
			for (int q = -180; q <= 180; q += 45) {
				float a;

				r->g[1].ypr[0] = (float)y * DEG;
				r->g[1].ypr[1] = (float)p * DEG;
				r->g[1].ypr[2] = (float)q * DEG;
				run(r, 1);
				assert_true(finite_pose(r));
				a = angle_deg(r->pose.wpos[fa], r->pose.wpos[hd], r->pose.wpos[hd],
				    r->pose.wpos[mid]);
				if (a > worst)
					worst = a;
			}
	assert_true(worst <= 80.0f);
	/* a moderate turn is followed: 30 degrees of yaw turns the hand (its knuckle line,
	 * index to little finger) by more than 20 degrees, twist included */
	memset(r->g[1].ypr, 0, sizeof(r->g[1].ypr));
	run(r, 1);
	memcpy(h0, r->pose.wpos[idx], sizeof(h0));
	memcpy(m0, r->pose.wpos[pin], sizeof(m0));
	r->g[1].ypr[0] = 30.0f * DEG;
	run(r, 1);
	bent = angle_deg(h0, m0, r->pose.wpos[idx], r->pose.wpos[pin]);
	if (!(bent > 20.0f))
		fail_msg("a 30 degree yaw turned the hand by %.1f degrees", (double)bent);
	rig_free(r);
}

static void
foot_follow(struct gp_config *c)
{
	c->foot = CFG_WRIST_FOLLOW;
}

/* The angle (degrees) a foot is turned from flat, about the lateral axis: + toes down. */
static float
foot_pitch(const struct rig *r, int side)
{
	const float *a = r->pose.wpos[joint(r, side ? "RightFoot" : "LeftFoot")];
	const float *b = r->pose.wpos[joint(r, side ? "RightToeBase" : "LeftToeBase")];
	float flat = atan2f(0.05f, 0.13f);  /* the rest foot's ball sits 5 cm under the ankle */

	return (atan2f(a[1] - b[1], b[2] - a[2]) - flat) / DEG;
}

/* ik.foot = follow: a lifted foot takes the glove's pitch within the ankle's range
 * (20 degrees up, 50 down); by default it stays flat; a planted foot stays flat. */
static void
test_foot_follow(void **state)
{
	struct rig *r[2] = { rig_new(NULL), rig_new(foot_follow) };

	(void)state;
	for (int i = 0; i < 2; i++) {
		run(r[i], 5);
		move(r[i], 2, 0.0f, 0.2f, 0.0f, 30);  /* the right foot up */
		r[i]->g[1].ypr[1] = 30.0f * DEG;
		run(r[i], 30);
		assert_int_equal(r[i]->v.active_leg, 1);
	}
	assert_float_equal(foot_pitch(r[0], 1), 0.0f, 2.0f);
	assert_float_equal(foot_pitch(r[1], 1), 30.0f, 2.0f);
	assert_float_equal(foot_pitch(r[1], 0), 0.0f, 2.0f);
	r[1]->g[1].ypr[1] = 80.0f * DEG;
	run(r[1], 5);
	assert_float_equal(foot_pitch(r[1], 1), 50.0f, 2.0f);
	r[1]->g[1].ypr[1] = -80.0f * DEG;
	run(r[1], 5);
	assert_float_equal(foot_pitch(r[1], 1), -20.0f, 2.0f);
	assert_true(lowest_foot(r[1]) > -FLOOR_TOL);
	rig_free(r[0]);
	rig_free(r[1]);
}

/* The largest turn (degrees) of joint j between two frames over n frames. */
static float
worst_turn(struct rig *r, int j, int n)
{
	float worst = 0.0f;

	for (int i = 0; i < n; i++) {
		versor q;
		float d;

		glm_quat_copy(r->pose.wrot[j], q);
		run(r, 1);
		d = fabsf(glm_vec4_dot(q, r->pose.wrot[j]));
		d = 2.0f * acosf(d > 1.0f ? 1.0f : d) / DEG;
		worst = d > worst ? d : worst;
	}
	return worst;
}

/* ik.wrist = follow and ik.foot = follow ease in and out with the limb when a mode
 * switch hands it to a glove or takes it away: the hand turns by tens of degrees
 * between the glove's orientation and the pose's, over the ease, never in one frame. */
static void
test_follow_switch_ease(void **state)
{
	struct rig *r = rig_new(wrist_follow), *f = rig_new(foot_follow);
	int hd = joint(r, "RightHand"), ft = joint(f, "RightFoot");
	float in, out;

	(void)state;
	r->g[1].ypr[0] = 40.0f * DEG;
	r->g[1].ypr[1] = -40.0f * DEG;
	r->g[1].ypr[2] = 30.0f * DEG;
	run(r, 30);
	fingers(r, 1, 0.0f, 1.0f);             /* leg -> arm: the hand takes the glove's */
	in = worst_turn(r, hd, 30);
	assert_int_equal(r->v.hand[1], HAND_ARM);
	fingers(r, 1, 0.0f, 0.0f);             /* arm -> leg: back to the pose's */
	out = worst_turn(r, hd, 30);
	assert_int_equal(r->v.hand[1], HAND_LEG);
	if (!(in < 10.0f && out < 10.0f))
		fail_msg("the hand turned %.1f and %.1f degrees in a frame", (double)in,
		    (double)out);
	/* the foot: pitched 30 degrees while planted, then the hand lifts it (the leg
	 * becomes active) and puts it down again */
	run(f, 5);
	f->g[1].ypr[1] = 30.0f * DEG;
	run(f, 10);
	move(f, 2, 0.0f, 0.2f, 0.0f, 30);
	in = worst_turn(f, ft, 1);
	in = fmaxf(in, worst_turn(f, ft, 20));
	assert_int_equal(f->v.active_leg, 1);
	assert_float_equal(foot_pitch(f, 1), 30.0f, 2.0f);
	move(f, 2, 0.0f, -0.2f, 0.0f, 30);
	f->g[1].ypr[1] = 30.0f * DEG;
	fingers(f, 1, 0.0f, 1.0f);             /* the leg let go: the foot flattens */
	out = worst_turn(f, ft, 30);
	assert_float_equal(foot_pitch(f, 1), 0.0f, 2.0f);
	assert_true(lowest_foot(f) > -FLOOR_TOL);
	if (!(in < 6.0f && out < 6.0f))
		fail_msg("the foot turned %.1f and %.1f degrees in a frame", (double)in,
		    (double)out);
	rig_free(r);
	rig_free(f);
}

/* A foot its hand lets go (leg -> arm with the foot up) comes down with the weight shift
 * easing back, not the pelvis jumping 9 cm across in one frame: the shift follows the
 * foot's last 10 cm (body.weight_shift), which the 0.2 s ease covers in a few frames,
 * so about 3 cm a frame at most. */
static void
test_let_go_weight(void **state)
{
	struct rig *r = rig_new(NULL);
	int hips = joint(r, "Hips");
	float worst = 0.0f, prev[3];

	(void)state;
	run(r, 5);
	move(r, 2, 0.0f, 0.5f, 0.0f, 20);      /* the right foot up 0.17 m */
	run(r, 20);
	assert_int_equal(r->v.active_leg, 1);
	assert_true(r->pose.wpos[hips][0] < -0.05f); /* over the left foot */
	memcpy(prev, r->pose.wpos[hips], sizeof(prev));
	fingers(r, 1, 0.0f, 1.0f);             /* index bent: the hand takes the arm */
	for (int i = 0; i < 40; i++) {
		run(r, 1);
		worst = fmaxf(worst, dist(prev, r->pose.wpos[hips]));
		memcpy(prev, r->pose.wpos[hips], sizeof(prev));
	}
	assert_true(fabsf(r->pose.wpos[hips][0]) < 0.02f); /* back between the feet */
	if (!(worst < 0.035f))
		fail_msg("the pelvis moved %.3f m in a frame", (double)worst);
	rig_free(r);
}

/* ik.foot = follow, a foot held on its toes (the glove pitched 30 degrees, its target on
 * the floor, the ankle raised only by the pitch) bears weight: the pelvis stands between
 * the feet, and stays there as the hand lets the leg go and the foot comes down flat
 * (it jumped 9 cm onto the other foot in one frame, the raised ankle counted as a lift). */
static void
test_let_go_on_toes(void **state)
{
	struct rig *r = rig_new(foot_follow);
	int hips = joint(r, "Hips"), rf = joint(r, "RightFoot");
	float worst = 0.0f, prev[3], x0;

	(void)state;
	run(r, 5);
	move(r, 2, 0.0f, 0.3f, 0.0f, 20);      /* the right foot up */
	r->g[1].ypr[1] = 30.0f * DEG;          /* toes down */
	run(r, 30);
	move(r, 2, 0.0f, -0.3f, 0.0f, 20);     /* down onto its toes */
	run(r, 30);
	assert_int_equal(r->v.active_leg, 1);
	assert_true(r->pose.wpos[rf][1] > 0.1f); /* the ankle raised by the pitch */
	x0 = r->pose.wpos[hips][0];
	assert_true(fabsf(x0) < 0.02f);
	memcpy(prev, r->pose.wpos[hips], sizeof(prev));
	fingers(r, 1, 0.0f, 1.0f);             /* index bent: the hand takes the arm */
	for (int i = 0; i < 40; i++) {
		run(r, 1);
		worst = fmaxf(worst, dist(prev, r->pose.wpos[hips]));
		memcpy(prev, r->pose.wpos[hips], sizeof(prev));
	}
	assert_true(fabsf(r->pose.wpos[rf][1] - 0.07f) < 0.01f); /* down flat */
	if (!(worst < 0.01f))
		fail_msg("the pelvis moved %.3f m in a frame", (double)worst);
	rig_free(r);
}

/* After waist control (both hands moved off centre together, then the left one alone
 * releases it), a 3 cm nudge of the right hand moves its foot by the hand's own mapping
 * of 3 cm (about 5 cm), not to where the hand's absolute position maps (0.27 m away). */
static void
test_resume_relative(void **state)
{
	struct rig *r = rig_new(NULL);
	int rf = joint(r, "RightFoot"), lf = joint(r, "LeftFoot");
	float f0[3], l0[3], most = 0.0f;

	(void)state;
	run(r, 5);
	engage(r, 1.0f, 0.0f, 0.5f);
	move(r, 3, 0.3f, 0.0f, 0.15f, 20);     /* on together */
	for (int i = 0; i < 60 && r->v.family == CTL_WAIST; i++)
		move(r, 1, -0.3f, 0.0f, 0.0f, 1);  /* the left hand alone: release */
	assert_int_equal(r->v.family, CTL_POSITION);
	run(r, 60);
	memcpy(f0, r->pose.wpos[rf], sizeof(f0));
	memcpy(l0, r->pose.wpos[lf], sizeof(l0));
	move(r, 2, 0.1f, 0.0f, 0.0f, 18);      /* the right hand 3 cm to the right */
	for (int i = 0; i < 60; i++) {
		run(r, 1);
		most = fmaxf(most, dist(f0, r->pose.wpos[rf]));
	}
	assert_int_equal(r->v.active_leg, 1);
	if (!(most > 0.02f && most < 0.06f))
		fail_msg("a 3 cm nudge moved the foot %.3f m", (double)most);
	assert_true(dist(l0, r->pose.wpos[lf]) < 0.01f);
	rig_free(r);
}

/* Leg mode, the hand moved forward and sideways at its rest height: the foot either
 * stays within 2 cm of where it stands on the floor or lifts (its ball more than 2 cm up)
 * to move; it still gets where the hand takes it.  The same for a foot that sync's
 * marching puts down. */
static void
test_no_skate(void **state)
{
	struct rig *r = rig_new(NULL);
	int ball = joint(r, "RightToeBase");
	float rest_y, anchor[3], skate = 0.0f, start[3];
	int low = 0;

	(void)state;
	run(r, 5);
	rest_y = r->pose.wpos[ball][1];
	memcpy(start, r->pose.wpos[ball], sizeof(start));
	for (int k = 0; k < 4; k++) {
		float v[4][2] = { { 0.0f, 0.3f }, { 0.3f, 0.0f }, { 0.0f, -0.3f }, { -0.2f, 0.0f } };

		for (int i = 0; i < 40; i++) {
			const float *b = r->pose.wpos[ball];

			move(r, 2, v[k][0], 0.0f, v[k][1], 1);
			if (b[1] <= rest_y + 0.02f) {
				float d;

				if (!low)
					memcpy(anchor, b, sizeof(anchor));
				low = 1;
				d = hypotf(b[0] - anchor[0], b[2] - anchor[2]);
				skate = fmaxf(skate, d);
			} else {
				low = 0;
			}
		}
	}
	assert_int_equal(r->v.active_leg, 1);
	if (!(skate <= 0.0201f))
		fail_msg("the ball slid %.3f m along the floor", (double)skate);
	/* it went: 0.2 m forward and 0.2 m out, then back 0.2 m and in 0.13 m */
	assert_true(r->pose.wpos[ball][0] - start[0] > 0.08f);
	assert_true(fabsf(r->pose.wpos[ball][2] - start[2]) < 0.05f);
	rig_free(r);
}

static void
long_legs(struct gp_config *c)
{
	c->knee_flex = 60.0f * 3.14159265f / 180.0f;
	c->heel_lift = 60.0f * 3.14159265f / 180.0f;
}

static void
no_flex(struct gp_config *c)
{
	c->knee_flex = 0.0f;
	c->heel_lift = 0.0f;
	c->leg_reach = 0.3f;
}

/* Bad input: hands far outside the workspace, tracking lost mid-squat, extreme stance
 * settings: never NaN, never a knee bending backwards, never a foot under the floor. */
static void
test_degenerate(void **state)
{
	void (*tweak[])(struct gp_config *) = { NULL, long_legs, no_flex };

	(void)state;
	for (size_t k = 0; k < sizeof(tweak) / sizeof(tweak[0]); k++) {
		struct rig *r = rig_new(tweak[k]);

		run(r, 5);
		engage(r, 0.0f, -1.0f, 0.0f);
		move(r, 3, 0.0f, -0.3f, 0.0f, 20);
		r->g[0].flags = GLOVE_POS_LOST;
		r->g[1].flags = GLOVE_POS_LOST;
		run(r, 30);
		assert_true(finite_pose(r));
		assert_true(lowest_foot(r) > -FLOOR_TOL);
		r->g[0].flags = GLOVE_TRACKED;
		r->g[1].flags = GLOVE_TRACKED;
		for (int i = 0; i < 6; i++) {
			float far = i % 2 ? 40.0f : -40.0f;

			for (int h = 0; h < 2; h++) {
				r->g[h].pos[i / 2] = far;
				fingers(r, h, i == 4 ? 1.0f : 0.0f, i == 2 ? 1.0f : 0.0f);
			}
			run(r, 40);
			assert_true(finite_pose(r));
			assert_true(lowest_foot(r) > -FLOOR_TOL);
			for (int s = 0; s < 2; s++)
				assert_true(knee_ahead(r, s) > -0.005f);
		}
		rig_free(r);
	}
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_stance),
		cmocka_unit_test(test_pelvis_follows_waist),
		cmocka_unit_test(test_balance),
		cmocka_unit_test(test_com_over_feet),
		cmocka_unit_test(test_duck_from_squat),
		cmocka_unit_test(test_step_from_lean),
		cmocka_unit_test(test_feet_stay_after_clip),
		cmocka_unit_test(test_weight_shift_and_gap),
		cmocka_unit_test(test_ease_in),
		cmocka_unit_test(test_walk_hysteresis),
		cmocka_unit_test(test_walk_steering),
		cmocka_unit_test(test_wrist_range),
		cmocka_unit_test(test_foot_follow),
		cmocka_unit_test(test_follow_switch_ease),
		cmocka_unit_test(test_let_go_weight),
		cmocka_unit_test(test_let_go_on_toes),
		cmocka_unit_test(test_resume_relative),
		cmocka_unit_test(test_no_skate),
		cmocka_unit_test(test_degenerate),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
