/* SPDX-License-Identifier: MIT */
/* test_motion_quality.c - the motion-quality metrics (tools/motion_quality.c) on a
 * hand-built skeleton: foot contact and slide, the lowest point, the still-input step, the
 * centre of mass from the segment table, and the support-polygon distance. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "core/base/err.h"
#include "motion_quality.h"

#define DT (1.0 / 60.0)

struct node_def {
	const char *name;
	int parent, end;
	float off[3];
};

/* A standing character: floor at y = 0 under the toe tips, ankles 0.07 m up, balls 0.02 m
 * up and 0.13 m ahead of the ankles, toe tips 0.06 m further. */
static const struct node_def nodes[] = {
	{ "Hips", -1, 0, { 0.0f, 0.95f, 0.0f } },           /* 0 */
	{ "Spine", 0, 0, { 0.0f, 0.12f, 0.0f } },           /* 1 */
	{ "Neck", 1, 0, { 0.0f, 0.40f, 0.0f } },            /* 2 */
	{ "Head", 2, 0, { 0.0f, 0.10f, 0.0f } },            /* 3 */
	{ "LeftArm", 1, 0, { -0.19f, 0.35f, 0.0f } },       /* 4 */
	{ "LeftForeArm", 4, 0, { 0.0f, -0.29f, 0.0f } },    /* 5 */
	{ "LeftHand", 5, 0, { 0.0f, -0.25f, 0.0f } },       /* 6 */
	{ "LeftHandMiddle2", 6, 0, { 0.0f, -0.10f, 0.0f } }, /* 7 */
	{ "RightArm", 1, 0, { 0.19f, 0.35f, 0.0f } },       /* 8 */
	{ "RightForeArm", 8, 0, { 0.0f, -0.29f, 0.0f } },   /* 9 */
	{ "RightHand", 9, 0, { 0.0f, -0.25f, 0.0f } },      /* 10 */
	{ "RightHandMiddle2", 10, 0, { 0.0f, -0.10f, 0.0f } }, /* 11 */
	{ "LeftUpLeg", 0, 0, { -0.09f, -0.07f, 0.0f } },    /* 12 */
	{ "LeftLeg", 12, 0, { 0.0f, -0.42f, 0.0f } },       /* 13 */
	{ "LeftFoot", 13, 0, { 0.0f, -0.39f, 0.0f } },      /* 14 */
	{ "LeftToeBase", 14, 0, { 0.0f, -0.05f, 0.13f } },  /* 15 */
	{ "LeftToeBase_End", 15, 1, { 0.0f, -0.02f, 0.06f } }, /* 16 */
	{ "RightUpLeg", 0, 0, { 0.09f, -0.07f, 0.0f } },    /* 17 */
	{ "RightLeg", 17, 0, { 0.0f, -0.42f, 0.0f } },      /* 18 */
	{ "RightFoot", 18, 0, { 0.0f, -0.39f, 0.0f } },     /* 19 */
	{ "RightToeBase", 19, 0, { 0.0f, -0.05f, 0.13f } }, /* 20 */
	{ "RightToeBase_End", 20, 1, { 0.0f, -0.02f, 0.06f } }, /* 21 */
};
#define NN ((int)(sizeof(nodes) / sizeof(nodes[0])))
enum { HEAD = 3, L_ARM = 4, L_HAND = 6, L_MID = 7, R_ARM = 8, L_FOOT = 14, L_BALL = 15,
	L_TOE = 16, R_FOOT = 19, R_BALL = 20, R_TOE = 21 };

/* The skeleton, leaving out the node named skip (and renumbering its children). */
static void
make_skel(struct skel *sk, const char *skip)
{
	int map[NN], n = 0;

	assert_int_equal(skel_alloc(sk, NN), GP_OK);
	for (int i = 0; i < NN; i++) {
		if (skip != NULL && strcmp(nodes[i].name, skip) == 0) {
			map[i] = -1;
			continue;
		}
		map[i] = n;
		sk->parent[n] = nodes[i].parent >= 0 ? map[nodes[i].parent] : -1;
		sk->is_end[n] = (unsigned char)nodes[i].end;
		strcpy(sk->name[n], nodes[i].name);
		memcpy(sk->offset[n], nodes[i].off, sizeof(vec3));
		n++;
	}
	sk->n = n;
}

struct rig {
	struct skel sk;
	struct mq_body b;
	struct mq_acc a;
	struct ctl_pose pose;
	struct ctl_view view;
	struct glove_sample g[2];
	const struct glove_sample *gp[2];
	double t;
};

static void
rig_init(struct rig *r)
{
	struct gp_error err;

	memset(r, 0, sizeof(*r));
	make_skel(&r->sk, NULL);
	assert_int_equal(mq_body_init(&r->b, &r->sk, &err), GP_OK);
	r->pose.n = r->sk.n;
	skel_rest_positions(&r->sk, r->pose.wpos);
	r->view.family = CTL_POSITION;
	for (int h = 0; h < 2; h++) {
		r->g[h].side = h;
		r->g[h].flags = GLOVE_TRACKED;
		r->gp[h] = &r->g[h];
	}
	mq_begin(&r->a);
}

/* One frame: the glove samples get a new time stamp, nothing else. */
static void
step(struct rig *r)
{
	r->t += DT;
	r->g[0].t = r->g[1].t = r->t;
	mq_frame(&r->a, &r->b, r->t, DT, r->gp, &r->pose, &r->view);
}

static void
move(struct rig *r, int from, int to, float dx, float dy, float dz)
{
	for (int j = from; j <= to; j++) {
		r->pose.wpos[j][0] += dx;
		r->pose.wpos[j][1] += dy;
		r->pose.wpos[j][2] += dz;
	}
}

static void
test_body(void **state)
{
	struct rig r;
	struct skel sk;
	struct mq_body b;
	struct gp_error err;

	(void)state;
	rig_init(&r);
	assert_int_equal(r.b.foot[0][MQ_ANKLE], L_FOOT);
	assert_int_equal(r.b.foot[0][MQ_BALL], L_BALL);
	assert_int_equal(r.b.foot[0][MQ_TOE], L_TOE);
	assert_int_equal(r.b.foot[1][MQ_TOE], R_TOE);
	assert_float_equal(r.b.rest_h[0][MQ_ANKLE], 0.07, 1e-6);
	assert_float_equal(r.b.rest_h[1][MQ_BALL], 0.02, 1e-6);
	assert_float_equal(r.b.rest_h[1][MQ_TOE], 0.0, 1e-6);
	assert_int_equal(r.b.nseg, 14);
	assert_int_equal(r.b.joint[L_TOE], 0);
	assert_int_equal(r.b.joint[L_BALL], 1);
	/* feet are required */
	make_skel(&sk, "RightToeBase");
	assert_int_equal(mq_body_init(&b, &sk, &err), GP_ENOENT);
	assert_non_null(strstr(err.msg, "RightToeBase"));
	skel_free(&sk);
	/* the centre of mass is optional */
	make_skel(&sk, "Neck");
	assert_int_equal(mq_body_init(&b, &sk, &err), GP_OK);
	assert_int_equal(b.nseg, 0);
	assert_string_equal(b.com_missing, "Neck");
	skel_free(&sk);
	/* no End Site under the ball: no toe tip */
	make_skel(&sk, "LeftToeBase_End");
	assert_int_equal(mq_body_init(&b, &sk, &err), GP_OK);
	assert_int_equal(b.foot[0][MQ_TOE], -1);
	assert_true(b.foot[1][MQ_TOE] >= 0);
	skel_free(&sk);
	skel_free(&r.sk);
}

/* The published fractions, checked through what moving single joints does to the COM. */
static void
test_com(void **state)
{
	struct rig r;
	double c0[3], c[3];

	(void)state;
	rig_init(&r);
	mq_com(&r.b, &r.pose, c0);
	assert_float_equal(c0[0], 0.0, 1e-9);
	/* everything stands at z = 0 but the feet (0.0145 each), centred between ankle and
	 * ball at z = 0.065 */
	assert_float_equal(c0[2], 2 * 0.0145 * 0.065, 1e-7);
	assert_true(c0[1] > 0.85 && c0[1] < 1.05);
	/* a translation of the body moves its COM by the same */
	move(&r, 0, NN - 1, 0.3f, -0.2f, 0.5f);
	mq_com(&r.b, &r.pose, c);
	assert_float_equal(c[0] - c0[0], 0.3, 1e-6);
	assert_float_equal(c[1] - c0[1], -0.2, 1e-6);
	assert_float_equal(c[2] - c0[2], 0.5, 1e-6);
	/* hand and its finger 1 m forward: the hand (0.006) all the way, the forearm (0.016)
	 * at 0.430 of its length from the elbow */
	skel_rest_positions(&r.sk, r.pose.wpos);
	move(&r, L_HAND, L_MID, 0.0f, 0.0f, 1.0f);
	mq_com(&r.b, &r.pose, c);
	assert_float_equal(c[2] - c0[2], 0.006 + 0.016 * 0.430, 1e-6);
	/* the head alone: head and neck (0.081) have their centre at the head */
	skel_rest_positions(&r.sk, r.pose.wpos);
	move(&r, HEAD, HEAD, 1.0f, 0.0f, 0.0f);
	mq_com(&r.b, &r.pose, c);
	assert_float_equal(c[0], 0.081, 1e-6);
	/* both shoulders: the trunk (0.497) halfway, each upper arm (0.028) at 1 - 0.436 */
	skel_rest_positions(&r.sk, r.pose.wpos);
	move(&r, L_ARM, L_ARM, 0.0f, 0.0f, 1.0f);
	move(&r, R_ARM, R_ARM, 0.0f, 0.0f, 1.0f);
	mq_com(&r.b, &r.pose, c);
	assert_float_equal(c[2] - c0[2], 0.497 * 0.5 + 2 * 0.028 * (1.0 - 0.436), 1e-6);
	/* one shoulder: half the trunk's share */
	skel_rest_positions(&r.sk, r.pose.wpos);
	move(&r, R_ARM, R_ARM, 0.0f, 0.0f, 1.0f);
	mq_com(&r.b, &r.pose, c);
	assert_float_equal(c[2] - c0[2], 0.497 * 0.25 + 0.028 * (1.0 - 0.436), 1e-6);
	skel_free(&r.sk);
}

static void
test_hull(void **state)
{
	double sq[5][2] = { { 1, 1 }, { 0, 0 }, { 0.5, 0.5 }, { 1, 0 }, { 0, 1 } };
	double line[4][2] = { { 0, 1 }, { 0, 0 }, { 0, 0.5 }, { 0, 0 } };
	double one[1][2] = { { 2, 3 } };
	double tri[3][2] = { { 0, 0 }, { 4, 0 }, { 0, 3 } };

	(void)state;
	assert_float_equal(mq_hull_distance(sq, 5, (double[2]){ 0.5, 0.25 }), 0.0, 1e-12);
	assert_float_equal(mq_hull_distance(sq, 5, (double[2]){ 1.0, 0.5 }), 0.0, 1e-12);
	assert_float_equal(mq_hull_distance(sq, 5, (double[2]){ 2.0, 0.5 }), 1.0, 1e-12);
	assert_float_equal(mq_hull_distance(sq, 5, (double[2]){ -0.5, 0.5 }), 0.5, 1e-12);
	assert_float_equal(mq_hull_distance(sq, 5, (double[2]){ 2.0, 2.0 }), sqrt(2.0), 1e-12);
	assert_float_equal(mq_hull_distance(sq, 5, (double[2]){ 0.5, -0.1 }), 0.1, 1e-12);
	/* collinear points and duplicates: a segment */
	assert_float_equal(mq_hull_distance(line, 4, (double[2]){ 1.0, 0.5 }), 1.0, 1e-12);
	assert_float_equal(mq_hull_distance(line, 4, (double[2]){ 0.0, 3.0 }), 2.0, 1e-12);
	assert_float_equal(mq_hull_distance(line, 4, (double[2]){ 0.0, 0.25 }), 0.0, 1e-12);
	assert_float_equal(mq_hull_distance(one, 1, (double[2]){ 5.0, 7.0 }), 5.0, 1e-12);
	/* outside the hypotenuse of a 3-4-5 triangle: the distance to that edge */
	assert_float_equal(mq_hull_distance(tri, 3, (double[2]){ 4.0, 3.0 }), 12.0 / 5.0, 1e-12);
	assert_float_equal(mq_hull_distance(tri, 3, (double[2]){ 1.0, 1.0 }), 0.0, 1e-12);
}

static void
test_same_sample(void **state)
{
	struct glove_sample a, b;

	(void)state;
	memset(&a, 0, sizeof(a));
	a.pos[1] = 0.05f;
	a.bend[2] = 0.5f;
	b = a;
	b.t = 3.0;
	assert_true(mq_same_sample(&a, &b));
	b.bend[2] = 0.51f;
	assert_false(mq_same_sample(&a, &b));
	b = a;
	b.flags = GLOVE_POS_LOST;
	assert_false(mq_same_sample(&a, &b));
	b = a;
	b.ypr[0] = 0.1f;
	assert_false(mq_same_sample(&a, &b));
}

/* A planted foot sliding 5 mm a frame for 10 frames slides 5 cm, however fast it goes;
 * lifted, moved and put down again, it is anchored anew. */
static void
test_slide(void **state)
{
	struct rig r;

	(void)state;
	rig_init(&r);
	step(&r);
	step(&r);
	assert_true(r.a.planted[0] && r.a.planted[1]);
	assert_float_equal(r.a.st.slide.v, 0.0, 1e-12);
	for (int i = 0; i < 10; i++) {
		move(&r, L_FOOT, L_TOE, 0.003f, 0.0f, 0.004f); /* 0.3 m/s, above MQ_PLANT_V */
		step(&r);
	}
	assert_float_equal(r.a.st.slide.v, 0.05, 1e-6);
	assert_int_equal(r.a.st.slide.joint, L_BALL);
	assert_float_equal(r.a.st.slide.t, 12 * DT, 1e-9);
	/* lift (ball 0.025 m above its rest height), carry 0.2 m, put it down */
	move(&r, L_FOOT, L_TOE, 0.0f, 0.025f, 0.0f);
	step(&r);
	assert_false(r.a.planted[0]);
	move(&r, L_FOOT, L_TOE, 0.2f, 0.0f, 0.0f);
	step(&r);
	move(&r, L_FOOT, L_TOE, 0.0f, -0.025f, 0.0f);
	step(&r);
	/* it came down at 0 m/s horizontally: planted here; a 3 cm slide does not beat 5 cm */
	assert_true(r.a.planted[0]);
	move(&r, L_FOOT, L_TOE, 0.0f, 0.0f, 0.03f);
	step(&r);
	assert_float_equal(r.a.st.slide.v, 0.05, 1e-6);
	move(&r, L_FOOT, L_TOE, 0.0f, 0.0f, 0.03f);
	step(&r);
	assert_float_equal(r.a.st.slide.v, 0.06, 1e-6);
	skel_free(&r.sk);
}

/* A low foot that arrives fast is planted only where it slows down; a driven foot is
 * placed, not sliding, and is anchored where the hand lets it go. */
static void
test_plant_start(void **state)
{
	struct rig r;

	(void)state;
	rig_init(&r);
	move(&r, R_FOOT, R_TOE, 0.0f, 0.05f, 0.0f);
	step(&r);
	assert_false(r.a.planted[1]);
	move(&r, R_FOOT, R_TOE, 0.0f, -0.05f, 0.0f);
	for (int i = 0; i < 3; i++) {
		move(&r, R_FOOT, R_TOE, 0.02f, 0.0f, 0.0f); /* 1.2 m/s along the floor */
		step(&r);
		assert_false(r.a.planted[1]);
	}
	move(&r, R_FOOT, R_TOE, 0.002f, 0.0f, 0.0f); /* 0.12 m/s: planted */
	step(&r);
	assert_true(r.a.planted[1]);
	move(&r, R_FOOT, R_TOE, 0.01f, 0.0f, 0.0f);
	step(&r);
	assert_float_equal(r.a.st.slide.v, 0.01, 1e-6);
	assert_int_equal(r.a.st.slide.joint, R_BALL);
	/* driven: 0.2 m along the floor do not count; released, a 1.5 cm slide does */
	r.view.driven[LIMB_RIGHT_LEG] = 1;
	for (int i = 0; i < 4; i++) {
		move(&r, R_FOOT, R_TOE, 0.05f, 0.0f, 0.0f);
		step(&r);
	}
	assert_float_equal(r.a.st.slide.v, 0.01, 1e-6);
	assert_true(r.a.planted[1]); /* still on the floor: still support */
	r.view.driven[LIMB_RIGHT_LEG] = 0;
	step(&r);
	move(&r, R_FOOT, R_TOE, 0.0f, 0.0f, -0.015f);
	step(&r);
	assert_float_equal(r.a.st.slide.v, 0.015, 1e-6);
	skel_free(&r.sk);
}

static void
test_lowest(void **state)
{
	struct rig r;

	(void)state;
	rig_init(&r);
	step(&r);
	assert_float_equal(r.a.st.lowest.v, 0.0, 1e-6); /* the toe tips rest on the floor */
	r.pose.wpos[R_TOE][1] = -0.065f;
	step(&r);
	r.pose.wpos[R_TOE][1] = 0.0f;
	r.pose.wpos[L_FOOT][1] = -0.03f;
	step(&r);
	assert_float_equal(r.a.st.lowest.v, -0.065, 1e-6);
	assert_int_equal(r.a.st.lowest.joint, R_TOE);
	assert_float_equal(r.a.st.lowest.t, 2 * DT, 1e-9);
	/* a point elsewhere in the body does not count */
	r.pose.wpos[L_HAND][1] = -0.5f;
	step(&r);
	assert_float_equal(r.a.st.lowest.v, -0.065, 1e-6);
	skel_free(&r.sk);
}

static void
test_still_step(void **state)
{
	struct rig r;

	(void)state;
	rig_init(&r);
	step(&r);
	assert_int_equal(r.a.st.still, 0); /* the first frame has no step */
	move(&r, HEAD, HEAD, 0.004f, 0.0f, 0.003f);
	step(&r);
	assert_int_equal(r.a.st.still, 1);
	assert_float_equal(r.a.st.step.v, 0.005, 1e-6);
	assert_int_equal(r.a.st.step.joint, HEAD);
	/* a new sample: the step is the input's doing */
	r.g[1].pos[0] += 0.01f;
	move(&r, HEAD, HEAD, 0.1f, 0.0f, 0.0f);
	step(&r);
	assert_int_equal(r.a.st.still, 1);
	/* a clip plays: left out */
	r.view.family = CTL_MOTION;
	move(&r, HEAD, HEAD, 0.1f, 0.0f, 0.0f);
	step(&r);
	assert_int_equal(r.a.st.still, 1);
	r.view.family = CTL_WAIST;
	/* End Sites are not joints */
	move(&r, L_TOE, L_TOE, 0.0f, 0.0f, 0.02f);
	step(&r);
	assert_int_equal(r.a.st.still, 2);
	assert_float_equal(r.a.st.step.v, 0.005, 1e-6);
	move(&r, L_HAND, L_HAND, 0.0f, 0.0f, 0.007f);
	step(&r);
	assert_float_equal(r.a.st.step.v, 0.007, 1e-6);
	assert_int_equal(r.a.st.step.joint, L_HAND);
	/* a glove that disappears is a change; one absent on both frames is not */
	r.gp[0] = NULL;
	move(&r, L_HAND, L_HAND, 0.0f, 0.0f, 0.05f);
	step(&r);
	assert_int_equal(r.a.st.still, 3);
	assert_float_equal(r.a.st.step.v, 0.007, 1e-6);
	step(&r);
	assert_int_equal(r.a.st.still, 4);
	skel_free(&r.sk);
}

/* COM over the feet, then 10 cm outside their polygon, then no foot down. */
static void
test_support(void **state)
{
	struct rig r;

	(void)state;
	rig_init(&r);
	step(&r);
	assert_int_equal(r.a.st.planted_frames, 1);
	assert_int_equal(r.a.st.com_near, 1);
	/* the whole body above the feet 0.10 + 0.19 m forward: the toes are at z 0.19 */
	move(&r, 0, 13, 0.0f, 0.0f, 0.29f);
	move(&r, 17, 18, 0.0f, 0.0f, 0.29f);
	step(&r);
	assert_int_equal(r.a.st.planted_frames, 2);
	assert_int_equal(r.a.st.com_near, 1);
	/* about 3 cm outside: near */
	move(&r, 0, 13, 0.0f, 0.0f, -0.06f);
	move(&r, 17, 18, 0.0f, 0.0f, -0.06f);
	step(&r);
	assert_int_equal(r.a.st.com_near, 2);
	skel_rest_positions(&r.sk, r.pose.wpos);
	/* one foot lifted: the support is the other foot's line, 9 cm from the middle */
	move(&r, L_FOOT, L_TOE, 0.0f, 0.1f, 0.0f);
	step(&r);
	assert_int_equal(r.a.st.planted_frames, 4);
	assert_int_equal(r.a.st.com_near, 2);
	/* the heel raised on the planted foot: ball and toe remain */
	move(&r, R_FOOT, R_FOOT, 0.0f, 0.05f, 0.0f);
	move(&r, 0, 13, 0.09f, 0.0f, 0.16f);
	move(&r, 17, 18, 0.09f, 0.0f, 0.16f);
	step(&r);
	assert_int_equal(r.a.st.com_near, 3);
	move(&r, 0, 13, 0.0f, 0.0f, -0.16f);
	move(&r, 17, 18, 0.0f, 0.0f, -0.16f);
	step(&r); /* COM over the raised heel: 0.13 m behind the ball, not near */
	assert_int_equal(r.a.st.com_near, 3);
	/* airborne */
	move(&r, 0, NN - 1, 0.0f, 0.3f, 0.0f);
	step(&r);
	assert_int_equal(r.a.st.planted_frames, 6);
	assert_int_equal(r.a.st.com_excluded, 1);
	/* down on the left heel alone, toes up, the right foot lifted: the heel is the support,
	 * and the ball, off the floor, is not anchored */
	skel_rest_positions(&r.sk, r.pose.wpos);
	move(&r, L_BALL, L_TOE, 0.0f, 0.05f, 0.0f);
	move(&r, R_FOOT, R_TOE, 0.0f, 0.1f, 0.0f);
	step(&r);
	assert_true(r.a.planted[0]);
	assert_false(r.a.planted[1]);
	assert_false(r.a.anchored[0]);
	assert_int_equal(r.a.st.com_near, 3); /* 9 cm beside the heel */
	move(&r, 0, 13, -0.06f, 0.0f, 0.0f);
	move(&r, 17, 18, -0.06f, 0.0f, 0.0f);
	step(&r);
	assert_int_equal(r.a.st.planted_frames, 8);
	assert_int_equal(r.a.st.com_near, 4);
	skel_free(&r.sk);
}

static void
test_merge(void **state)
{
	struct mq_stats a, b, t;

	(void)state;
	memset(&a, 0, sizeof(a));
	memset(&t, 0, sizeof(t));
	a.frames = 10;
	a.slide = (struct mq_worst){ 0.02, 1.0, 5, 0 };
	a.lowest = (struct mq_worst){ -0.01, 2.0, 6, 0 };
	a.step = (struct mq_worst){ 0.004, 3.0, 7, 0 };
	a.still = 4;
	a.planted_frames = 9;
	a.com_near = 6;
	a.com_excluded = 1;
	b = a;
	b.slide.v = 0.3;
	b.lowest.v = 0.005;
	b.still = 0;
	b.step.v = 0.9;
	mq_merge(&t, &a, 3);
	mq_merge(&t, &b, 8);
	assert_int_equal(t.frames, 20);
	assert_float_equal(t.slide.v, 0.3, 1e-12);
	assert_int_equal(t.slide.tag, 8);
	assert_float_equal(t.lowest.v, -0.01, 1e-12);
	assert_int_equal(t.lowest.tag, 3);
	/* b measured no still frame: its step does not count */
	assert_float_equal(t.step.v, 0.004, 1e-12);
	assert_int_equal(t.step.tag, 3);
	assert_int_equal(t.still, 4);
	assert_int_equal(t.planted_frames, 18);
	assert_int_equal(t.com_near, 12);
	assert_int_equal(t.com_excluded, 2);
}

/* --- limb metrics --------------------------------------------------------------------- */

struct lrig {
	struct rig r;
	struct mq_limb_body lb;
	struct mq_limb_acc la;
};

static void
lrig_init(struct lrig *q)
{
	struct gp_error err;

	rig_init(&q->r);
	for (int i = 0; i < NN; i++)
		glm_quat_identity(q->r.pose.wrot[i]);
	assert_int_equal(mq_limb_init(&q->lb, &q->r.sk, &err), GP_OK);
	mq_limb_begin(&q->la);
}

static void
lstep(struct lrig *q)
{
	struct rig *r = &q->r;

	r->t += DT;
	r->g[0].t = r->g[1].t = r->t;
	mq_limb_frame(&q->la, &r->b, &q->lb, r->t, r->gp, &r->pose, &r->view);
}

static void
test_limb_init(void **state)
{
	struct lrig q;
	struct skel sk;
	struct mq_limb_body lb;
	struct gp_error err;

	(void)state;
	lrig_init(&q);
	assert_int_equal(q.lb.chain[LIMB_LEFT_ARM][0], L_ARM);
	assert_int_equal(q.lb.chain[LIMB_LEFT_ARM][2], L_HAND);
	assert_int_equal(q.lb.chain[LIMB_RIGHT_LEG][2], R_FOOT);
	/* the hand is a body joint, the finger below it and the End Sites are not */
	assert_int_equal(q.lb.body[L_HAND], 1);
	assert_int_equal(q.lb.body[L_MID], 0);
	assert_int_equal(q.lb.body[L_TOE], 0);
	assert_int_equal(q.lb.body[L_BALL], 1);
	make_skel(&sk, "RightForeArm");
	assert_int_equal(mq_limb_init(&lb, &sk, &err), GP_ENOENT);
	assert_non_null(strstr(err.msg, "RightForeArm"));
	skel_free(&sk);
	skel_free(&q.r.sk);
}

static void
test_limb_angles(void **state)
{
	struct lrig q;
	float a[3] = { 0, 1, 0 }, m[3] = { 0, 0, 0 }, e[3] = { 1, 0, 0 };

	(void)state;
	assert_float_equal(mq_mid_angle(a, m, e), 90.0, 1e-9);
	e[0] = 0.0f;
	e[1] = -2.0f;
	assert_float_equal(mq_mid_angle(a, m, e), 180.0, 1e-9);
	assert_float_equal(mq_mid_angle(a, m, m), 180.0, 1e-9);
	lrig_init(&q);
	lstep(&q);
	assert_float_equal(q.la.st.elbow.v, 180.0, 1e-3);
	/* the right forearm folded up 150 degrees: the elbow angle is 30 */
	q.r.pose.wpos[10][0] = q.r.pose.wpos[9][0] + 0.25f * sinf(150.0f * 3.14159265f / 180);
	q.r.pose.wpos[10][1] = q.r.pose.wpos[9][1] - 0.25f * cosf(150.0f * 3.14159265f / 180);
	lstep(&q);
	assert_float_equal(q.la.st.elbow.v, 30.0, 1e-3);
	assert_int_equal(q.la.st.elbow.joint, 9);
	assert_float_equal(q.la.st.knee.v, 180.0, 1e-3);
	skel_free(&q.r.sk);
}

/* Jump: measured while the gloves move slowly and no clip plays; pop: a sudden change of
 * a joint's velocity, clips included. */
static void
test_limb_jump(void **state)
{
	struct lrig q;

	(void)state;
	lrig_init(&q);
	lstep(&q);
	assert_int_equal(q.la.st.slow, 0); /* the first frame has no step */
	for (int i = 0; i < 5; i++) { /* the hand 5 mm a frame, the arm with it */
		q.r.g[1].pos[0] += 0.005f;
		move(&q.r, 8, 11, 0.005f, 0.0f, 0.0f);
		lstep(&q);
	}
	assert_int_equal(q.la.st.slow, 5);
	assert_float_equal(q.la.st.jump.v, 0.005, 1e-6);
	assert_float_equal(q.la.st.pop.v, 0.0, 1e-6);
	/* the elbow flips 10 cm while the hand creeps on */
	q.r.g[1].pos[0] += 0.005f;
	move(&q.r, 9, 9, 0.0f, 0.1f, 0.0f);
	lstep(&q);
	assert_float_equal(q.la.st.jump.v, 0.1, 1e-6);
	assert_int_equal(q.la.st.jump.joint, 9);
	assert_float_equal(q.la.st.pop.v, sqrt(0.1 * 0.1 + 0.005 * 0.005), 1e-5); /* it was moving 5 mm in x */
	/* a fast hand (1 cm a frame) is not slow: its moves are not jumps */
	q.r.g[1].pos[0] += 0.01f;
	move(&q.r, 10, 10, 0.3f, 0.0f, 0.0f);
	lstep(&q);
	assert_int_equal(q.la.st.slow, 6);
	assert_float_equal(q.la.st.jump.v, 0.1, 1e-6);
	assert_float_equal(q.la.st.pop.v, 0.3, 1e-5);
	assert_int_equal(q.la.st.pop.joint, 10);
	/* neither is a clip's, nor a finger's curl (its pop counts neither) */
	q.r.view.family = CTL_MOTION;
	move(&q.r, 4, 4, 0.2f, 0.0f, 0.0f);
	move(&q.r, 7, 7, 0.0f, 0.0f, 0.9f);
	lstep(&q);
	assert_int_equal(q.la.st.slow, 6);
	assert_float_equal(q.la.st.jump.v, 0.1, 1e-6);
	assert_int_equal(q.la.st.pop.joint, 10);
	/* a glove that is lost does not count against a slow frame */
	q.r.view.family = CTL_POSITION;
	q.r.g[0].flags = GLOVE_POS_LOST;
	q.r.g[0].pos[1] += 1.0f;
	lstep(&q);
	assert_int_equal(q.la.st.slow, 7);
	skel_free(&q.r.sk);
}

static void
test_limb_turn(void **state)
{
	struct lrig q;
	versor t;

	(void)state;
	lrig_init(&q);
	lstep(&q);
	/* no switch yet: a turning hand is not measured */
	glm_quatv(q.r.pose.wrot[10], 0.5f, (vec3){ 1.0f, 0.0f, 0.0f });
	lstep(&q);
	assert_int_equal(q.la.st.switch_frames, 0);
	assert_int_equal(q.la.st.turn.joint, -1);
	/* the right hand switches to arm: its hand turns 20 degrees more the next frame */
	q.r.view.hand[1] = HAND_ARM;
	lstep(&q);
	glm_quatv(t, 20.0f * 3.14159265f / 180.0f, (vec3){ 0.0f, 1.0f, 0.0f });
	glm_quat_mul(t, q.r.pose.wrot[10], q.r.pose.wrot[10]);
	lstep(&q);
	assert_int_equal(q.la.st.switch_frames, 2);
	assert_float_equal(q.la.st.turn.v, 20.0, 1e-2);
	assert_int_equal(q.la.st.turn.joint, 10);
	/* a glove that jumps turns the hand by design: not measured */
	q.r.g[1].pos[1] += 0.05f;
	glm_quatv(t, 1.5f, (vec3){ 0.0f, 0.0f, 1.0f });
	glm_quat_mul(t, q.r.pose.wrot[10], q.r.pose.wrot[10]);
	lstep(&q);
	assert_float_equal(q.la.st.turn.v, 20.0, 1e-2);
	/* past the window nothing more is measured */
	for (int i = 0; i < 40; i++)
		lstep(&q);
	glm_quatv(q.r.pose.wrot[19], 1.0f, (vec3){ 1.0f, 0.0f, 0.0f });
	lstep(&q);
	assert_float_equal(q.la.st.turn.v, 20.0, 1e-2);
	assert_true(q.la.st.switch_frames < 35);
	/* a leg taken over by a hand is a switch too */
	q.r.view.driven[LIMB_LEFT_LEG] = 1;
	lstep(&q);
	glm_quatv(q.r.pose.wrot[14], 0.8f, (vec3){ 1.0f, 0.0f, 0.0f });
	lstep(&q);
	assert_float_equal(q.la.st.turn.v, 0.8 * 180.0 / 3.14159265358979, 1e-2);
	assert_int_equal(q.la.st.turn.joint, L_FOOT);
	skel_free(&q.r.sk);
}

/* Skate: a ball on the floor that moves along it, whatever drives it; a lifted foot sets
 * down anew. */
static void
test_limb_skate(void **state)
{
	struct lrig q;

	(void)state;
	lrig_init(&q);
	lstep(&q);
	for (int i = 0; i < 10; i++) { /* dragged flat 1 cm a frame, driven by a hand */
		q.r.view.driven[LIMB_RIGHT_LEG] = 1;
		move(&q.r, 17, 21, 0.0f, 0.0f, 0.01f);
		lstep(&q);
	}
	assert_float_equal(q.la.st.skate.v, 0.10, 1e-5);
	assert_int_equal(q.la.st.skate.joint, R_BALL);
	/* lifted 5 cm, carried 0.3 m, set down: no skate */
	move(&q.r, 17, 21, 0.0f, 0.05f, 0.0f);
	lstep(&q);
	move(&q.r, 17, 21, 0.3f, 0.0f, 0.0f);
	lstep(&q);
	move(&q.r, 17, 21, 0.0f, -0.05f, 0.0f);
	lstep(&q);
	move(&q.r, 17, 21, 0.0f, 0.0f, 0.005f);
	lstep(&q);
	assert_float_equal(q.la.st.skate.v, 0.10, 1e-5);
	/* a step that lands ahead and slides back 4 cm */
	move(&q.r, 12, 16, 0.0f, 0.0f, -0.04f);
	lstep(&q);
	assert_float_equal(q.la.st.skate.v, 0.10, 1e-5);
	move(&q.r, 12, 16, 0.0f, 0.0f, -0.08f);
	lstep(&q);
	assert_float_equal(q.la.st.skate.v, 0.12, 1e-5);
	assert_int_equal(q.la.st.skate.joint, L_BALL);
	skel_free(&q.r.sk);
}

static void
test_limb_merge(void **state)
{
	struct mq_limb_stats a, b, tot;

	(void)state;
	memset(&a, 0, sizeof(a));
	memset(&tot, 0, sizeof(tot));
	a.frames = 10;
	a.slow = 4;
	a.jump = (struct mq_worst){ 0.02, 1.0, 3, 0 };
	a.pop = (struct mq_worst){ 0.1, 1.0, 3, 0 };
	a.elbow = (struct mq_worst){ 40.0, 2.0, 9, 0 };
	a.knee = (struct mq_worst){ 90.0, 2.0, 18, 0 };
	a.turn = (struct mq_worst){ 0.0, 0.0, -1, 0 };
	a.skate = (struct mq_worst){ 0.01, 3.0, 20, 0 };
	b = a;
	b.jump.v = 0.05;
	b.elbow.v = 30.0;
	b.knee.v = 120.0;
	b.turn = (struct mq_worst){ 12.0, 4.0, 10, 0 };
	mq_limb_merge(&tot, &a, 0);
	mq_limb_merge(&tot, &b, 1);
	assert_int_equal(tot.frames, 20);
	assert_int_equal(tot.slow, 8);
	assert_float_equal(tot.jump.v, 0.05, 0);
	assert_int_equal(tot.jump.tag, 1);
	assert_float_equal(tot.elbow.v, 30.0, 0);
	assert_int_equal(tot.elbow.tag, 1);
	assert_float_equal(tot.knee.v, 90.0, 0);
	assert_int_equal(tot.knee.tag, 0);
	assert_float_equal(tot.turn.v, 12.0, 0);
	assert_int_equal(tot.turn.tag, 1);
	assert_int_equal(tot.pop.tag, 0);
}

/* --- gait figures --------------------------------------------------------------------- */

#define GAIT_N 200        /* frames at 60 Hz: a 1 s cycle, the left half a cycle behind */
#define GAIT_STRIDE 1.2f  /* m per cycle */
#define GAIT_LIFT 0.05f   /* m every foot point rises at mid-swing */
#define GAIT_KNEE 14.0f   /* knee flexion on the floor, degrees (40 in the air) */

/* Put the knee so the hip-knee-ankle angle is 180 - flex, bent forward. */
static void
gait_knee(const float *hip, const float *ank, float flex, float *knee)
{
	vec3 d, fwd = { 0.0f, 0.0f, 1.0f }, side, perp;
	float len;

	glm_vec3_sub((float *)ank, (float *)hip, d);
	len = glm_vec3_norm(d);
	glm_vec3_cross(d, fwd, side);
	glm_vec3_cross(side, d, perp);
	glm_vec3_normalize(perp);
	glm_vec3_lerp((float *)hip, (float *)ank, 0.5f, knee);
	glm_vec3_muladds(perp, 0.5f * len * tanf(glm_rad(0.5f * flex)), knee);
}

/* A synthetic walk: each foot on the floor 60% of the cycle (still, ankle 0.07 m, ball
 * 0.02, toe tip 0), then 24 frames of swing at a constant 3 m/s, every point raised by
 * lift sin(pi s) sampled mid-frame; hips 0.88 m up, going 1.2 m/s. */
static void
gait_walk(vec3 *w, float lift)
{
	static const int ank[2] = { L_FOOT, R_FOOT }, ball[2] = { L_BALL, R_BALL };
	static const int toe[2] = { L_TOE, R_TOE }, hip[2] = { 12, 17 }, knee[2] = { 13, 18 };

	memset(w, 0, (size_t)GAIT_N * NN * sizeof(vec3));
	for (int f = 0; f < GAIT_N; f++)
		for (int s = 0; s < 2; s++) {
			vec3 *p = w + (size_t)f * NN;
			int g = f - (s == 0 ? 30 : 0), k = (g + 600) / 60 - 10, u = (g + 600) % 60;
			float z = GAIT_STRIDE * (float)k + (s == 0 ? 0.5f * GAIT_STRIDE : 0.0f), y = 0.0f;
			float x = s == 0 ? -0.09f : 0.09f;

			if (u >= 36) {
				float sw = ((float)(u - 36) + 0.5f) / 24.0f;

				z += GAIT_STRIDE * sw;
				y = lift * sinf((float)GLM_PI * sw);
			}
			glm_vec3_copy((vec3){ x, 0.07f + y, z }, p[ank[s]]);
			glm_vec3_copy((vec3){ x, 0.02f + y, z + 0.13f }, p[ball[s]]);
			glm_vec3_copy((vec3){ x, y, z + 0.19f }, p[toe[s]]);
			glm_vec3_copy((vec3){ x, 0.88f, GAIT_STRIDE * (float)f / 60.0f }, p[hip[s]]);
			gait_knee(p[hip[s]], p[ank[s]], u < 36 ? GAIT_KNEE : 40.0f, p[knee[s]]);
		}
}

static void
test_gait(void **state)
{
	static vec3 w[GAIT_N * NN];
	struct skel sk;
	struct mq_gait g;
	struct gp_error err;
	double leg = 0.0;

	(void)state;
	make_skel(&sk, NULL);
	gait_walk(w, GAIT_LIFT);
	for (int s = 0; s < 2; s++) {
		int h = s ? 17 : 12;

		leg += 0.5 * (glm_vec3_distance(w[h], w[h + 1]) + glm_vec3_distance(w[h + 1], w[h + 2]));
	}
	assert_int_equal(mq_gait(&sk, (const vec3 *)w, GAIT_N, DT, &g, &err), GP_OK);
	/* strikes: left 30, 90, 150, right 60, 120, 180; whole stances and swings only */
	assert_int_equal(g.strikes, 6);
	assert_int_equal(g.stances, 5);
	assert_int_equal(g.swings, 6);
	assert_float_equal(g.cadence, 120.0, 1e-6);
	assert_float_equal(g.knee_min, GAIT_KNEE, 0.01);
	/* both feet down 6 frames after each strike: 30 of the 150 between the strikes */
	assert_float_equal(g.double_pct, 20.0, 1e-9);
	/* the middle third of a swing: its frames 8 to 16, lowest at the last */
	assert_float_equal(g.toe_clear, GAIT_LIFT * sin(GLM_PI * 16.5 / 24.0), 1e-6);
	assert_float_equal(g.stride_legs, 2.0 * 0.5 * GAIT_STRIDE / leg, 1e-4);
	/* a foot that skims the floor but moves fast is in the air: the same walk with no
	 * lift has the same strikes and double support, and no toe clearance */
	gait_walk(w, 0.0f);
	assert_int_equal(mq_gait(&sk, (const vec3 *)w, GAIT_N, DT, &g, &err), GP_OK);
	assert_int_equal(g.strikes, 6);
	assert_float_equal(g.double_pct, 20.0, 1e-9);
	assert_float_equal(g.toe_clear, 0.0, 1e-9);
	skel_free(&sk);
}

static void
test_gait_errors(void **state)
{
	static vec3 w[GAIT_N * NN];
	struct skel sk;
	struct mq_gait g;
	struct gp_error err;

	(void)state;
	gait_walk(w, GAIT_LIFT);
	make_skel(&sk, "RightLeg");
	assert_int_equal(mq_gait(&sk, (const vec3 *)w, GAIT_N, DT, &g, &err), GP_ENOENT);
	assert_non_null(strstr(err.msg, "RightLeg"));
	skel_free(&sk);
	make_skel(&sk, NULL);
	/* 25 frames: one heel strike at most */
	assert_int_equal(mq_gait(&sk, (const vec3 *)w + 20 * NN, 25, DT, &g, &err), GP_ELIMIT);
	assert_int_equal(mq_gait(&sk, (const vec3 *)w, 2, DT, &g, &err), GP_ELIMIT);
	skel_free(&sk);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_body),
		cmocka_unit_test(test_com),
		cmocka_unit_test(test_hull),
		cmocka_unit_test(test_same_sample),
		cmocka_unit_test(test_slide),
		cmocka_unit_test(test_plant_start),
		cmocka_unit_test(test_lowest),
		cmocka_unit_test(test_still_step),
		cmocka_unit_test(test_support),
		cmocka_unit_test(test_merge),
		cmocka_unit_test(test_limb_init),
		cmocka_unit_test(test_limb_angles),
		cmocka_unit_test(test_limb_jump),
		cmocka_unit_test(test_limb_turn),
		cmocka_unit_test(test_limb_skate),
		cmocka_unit_test(test_limb_merge),
		cmocka_unit_test(test_gait),
		cmocka_unit_test(test_gait_errors),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
