/* SPDX-License-Identifier: MIT */
/* test_ctl.c - the control step (src/core/step/ctl.c) end to end: synthetic glove samples fed
 * through ctl_step at 60 Hz with the project's character, postures and clips (data/),
 * checking the view (what headless output prints) and the pose. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "core/format/config.h"
#include "core/step/ctl.h"
#include "core/model/skel.h"

#include "rig.h"

/* A view's reason, formatted on demand (rig_reason); four buffers in turn, so one
 * assertion can compare two. */
static const char *
reason(const struct ctl_view *v, int which)
{
	static char buf[4][RIG_REASON_MAX];
	static int k;

	k = (k + 1) % 4;
	return rig_reason(v, which, buf[k], sizeof(buf[k]));
}

/* ---------------------------------------------------------------------------------- */

static void
test_rest(void **state)
{
	struct rig *r = rig_new(NULL);

	(void)state;
	run(r, 2);
	expect_modes(r, CTL_POSITION, HAND_LEG, HAND_LEG);
	assert_int_equal(r->v.active_leg, -1);
	assert_string_equal(r->v.motion_name, "none");
	assert_int_equal(r->v.playback, PLAY_NONE);
	assert_float_equal(r->v.waist[0], 0.0f, 1e-4);
	assert_float_equal(r->v.waist[1], 0.7f, 1e-4);
	assert_float_equal(r->v.waist[2], 0.0f, 1e-4);
	assert_int_equal(r->pose.n, ctl_model_skel(r->m)->n);
	assert_true(r->v.root[1] > 0.8f && r->v.root[1] < 1.1f);
	/* feet on the floor, under the hips */
	for (int s = 0; s < 2; s++) {
		int f = joint(r, s ? "RightFoot" : "LeftFoot");

		assert_true(r->pose.wpos[f][1] >= 0.0f && r->pose.wpos[f][1] < 0.15f);
		assert_true(s ? r->pose.wpos[f][0] > 0.0f : r->pose.wpos[f][0] < 0.0f);
	}
	assert_true(strncmp(reason(&r->v, 0), "position: ", 10) == 0);
	assert_true(strncmp(reason(&r->v, 1), "leg: ", 5) == 0);
	rig_free(r);
}

static void
test_hand_modes_both_ways(void **state)
{
	struct rig *r = rig_new(NULL);

	(void)state;
	run(r, 1);
	fingers(r, 1, 0.0f, 0.9f);
	run(r, 1);
	expect_modes(r, CTL_POSITION, HAND_LEG, HAND_ARM);
	assert_true(strstr(reason(&r->v, 2), "index bent") != NULL);
	fingers(r, 1, 0.9f, 0.9f); /* thumb wins over index */
	run(r, 1);
	expect_modes(r, CTL_POSITION, HAND_LEG, HAND_SYNC);
	fingers(r, 1, 0.0f, 0.9f);
	run(r, 1);
	expect_modes(r, CTL_POSITION, HAND_LEG, HAND_ARM);
	fingers(r, 1, 0.0f, 0.0f);
	run(r, 1);
	expect_modes(r, CTL_POSITION, HAND_LEG, HAND_LEG);
	fingers(r, 0, 0.9f, 0.0f);
	run(r, 1);
	expect_modes(r, CTL_POSITION, HAND_SYNC, HAND_LEG);
	fingers(r, 0, 0.0f, 0.0f);
	run(r, 1);
	expect_modes(r, CTL_POSITION, HAND_LEG, HAND_LEG);
	rig_free(r);
}

static void
test_finger_hysteresis(void **state)
{
	struct rig *r = rig_new(NULL);

	(void)state;
	fingers(r, 0, 0.0f, 0.55f); /* below bend_on: still straight */
	run(r, 1);
	expect_modes(r, CTL_POSITION, HAND_LEG, HAND_LEG);
	fingers(r, 0, 0.0f, 0.65f);
	run(r, 1);
	expect_modes(r, CTL_POSITION, HAND_ARM, HAND_LEG);
	assert_int_equal(r->v.bent[0][FINGER_INDEX], 1);
	fingers(r, 0, 0.0f, 0.45f); /* above bend_off: still bent */
	run(r, 1);
	expect_modes(r, CTL_POSITION, HAND_ARM, HAND_LEG);
	fingers(r, 0, 0.0f, 0.35f);
	run(r, 1);
	expect_modes(r, CTL_POSITION, HAND_LEG, HAND_LEG);
	assert_int_equal(r->v.bent[0][FINGER_INDEX], 0);
	rig_free(r);
}

static void
toggle_cfg(struct gp_config *c)
{
	c->finger_switch = CFG_SWITCH_TOGGLE;
}

static void
test_toggle_switching(void **state)
{
	struct rig *r = rig_new(toggle_cfg);

	(void)state;
	fingers(r, 1, 0.0f, 0.9f);
	run(r, 1);
	fingers(r, 1, 0.0f, 0.0f);
	run(r, 3);
	expect_modes(r, CTL_POSITION, HAND_LEG, HAND_ARM);
	fingers(r, 1, 0.0f, 0.9f);
	run(r, 1);
	fingers(r, 1, 0.0f, 0.0f);
	run(r, 3);
	expect_modes(r, CTL_POSITION, HAND_LEG, HAND_LEG);
	rig_free(r);
}

static void
test_arm_follows_hand(void **state)
{
	struct rig *r = rig_new(NULL);
	int hand = joint(r, "RightHand");

	(void)state;
	fingers(r, 1, 0.0f, 0.9f);
	run(r, 1);
	move(r, 2, 0.0f, 0.3f, 0.0f, 20); /* raise the right hand */
	run(r, 30);                       /* past the ease */
	assert_true(r->v.driven[LIMB_RIGHT_ARM]);
	assert_false(r->v.driven[LIMB_LEFT_ARM]);
	assert_true(dist(r->pose.wpos[hand], r->v.target[LIMB_RIGHT_ARM]) < 0.02f);
	assert_true(r->pose.wpos[hand][1] > 1.0f);
	rig_free(r);
}

static void
no_elbow_limits(struct gp_config *c)
{
	c->elbow_min = 0.0f;
	c->swivel_speed = 1e6f;
}

static void
no_fold_limit(struct gp_config *c)
{
	c->elbow_min = 0.0f;
}

/* The right hand swept slowly (5 mm a frame) sideways past its shoulder at glove height
 * y and depth z, in arm mode: the largest move of the shoulder, elbow and hand in a
 * frame, and the least elbow angle (degrees). */
static void
sweep_past_shoulder(void (*tweak)(struct gp_config *), float y, float z, float *jump,
    float *least)
{
	struct rig *r = rig_new(tweak);
	int j[3] = { joint(r, "RightArm"), joint(r, "RightForeArm"), joint(r, "RightHand") };
	float prev[3][3];

	*jump = 0.0f;
	*least = 180.0f;
	fingers(r, 1, 0.0f, 0.9f);
	r->g[1].pos[0] = -0.1f;
	r->g[1].pos[1] = y;
	r->g[1].pos[2] = z;
	run(r, 60);
	for (int k = 0; k < 3; k++)
		memcpy(prev[k], r->pose.wpos[j[k]], sizeof(prev[k]));
	for (int i = 0; i < 40; i++) {
		vec3 a, b;
		float ang;

		r->g[1].pos[0] += 0.005f;
		run(r, 1);
		for (int k = 0; k < 3; k++) {
			float d = dist(r->pose.wpos[j[k]], prev[k]);

			*jump = d > *jump ? d : *jump;
			memcpy(prev[k], r->pose.wpos[j[k]], sizeof(prev[k]));
		}
		glm_vec3_sub(r->pose.wpos[j[0]], r->pose.wpos[j[1]], a);
		glm_vec3_sub(r->pose.wpos[j[2]], r->pose.wpos[j[1]], b);
		ang = glm_vec3_angle(a, b) * (180.0f / 3.14159265f);
		*least = ang < *least ? ang : *least;
	}
	assert_int_equal(r->v.hand[1], HAND_ARM);
	rig_free(r);
}

/* ik.elbow_min: a hand swept right by the shoulder (3 cm behind and in front of it)
 * keeps the elbow above its least angle and moves no arm joint 3 cm in a frame; without
 * the limit the elbow folds flat and the arm swings across with the target's direction. */
static void
test_elbow_fold_limit(void **state)
{
	float jump, least;

	(void)state;
	for (int k = 0; k < 2; k++) {
		float z = k == 0 ? -0.685f : -0.66f;

		sweep_past_shoulder(NULL, 0.19f, z, &jump, &least);
		assert_true(least > 29.5f);
		assert_true(jump < 0.03f);
		sweep_past_shoulder(no_fold_limit, 0.19f, z, &jump, &least);
		assert_true(least < 15.0f);
		assert_true(jump > 0.06f);
	}
}

/* ik.swivel_speed: a hand swept below and behind the shoulder, where the default pole
 * (down and back) lies along the shoulder-hand line and its side flips: with the fold
 * limit off (the swivel's work alone) the elbow swings round instead of flipping across
 * (what is left, about 4 cm a frame, is the elbow folded to 15 degrees turning with the
 * hand); with both limits, as by default, no arm joint moves 3 cm in a frame. */
static void
test_elbow_swivel(void **state)
{
	float jump, least, flip;

	(void)state;
	sweep_past_shoulder(no_elbow_limits, 0.18f, -0.70f, &flip, &least);
	assert_true(flip > 0.15f);
	sweep_past_shoulder(no_fold_limit, 0.18f, -0.70f, &jump, &least);
	assert_true(jump < 0.25f * flip);
	sweep_past_shoulder(NULL, 0.18f, -0.70f, &jump, &least);
	assert_true(jump < 0.03f);
	assert_true(least > 29.5f);
}

static void
test_one_leg_rule(void **state)
{
	struct rig *r = rig_new(NULL);
	int lf = joint(r, "LeftFoot"), rf = joint(r, "RightFoot");
	float l0[3], r0[3];

	(void)state;
	run(r, 5);
	assert_int_equal(r->v.active_leg, -1);
	memcpy(l0, r->pose.wpos[lf], sizeof(l0));
	memcpy(r0, r->pose.wpos[rf], sizeof(r0));
	/* the right hand moves, the left rests: the right leg follows, the left is planted */
	move(r, 2, 0.0f, 0.25f, 0.03f, 20);
	assert_int_equal(r->v.active_leg, 1);
	run(r, 20);
	assert_true(r->pose.wpos[rf][1] > r0[1] + 0.05f);
	assert_true(dist(r->pose.wpos[lf], l0) < 0.005f);
	/* a small movement of the left hand does not take over */
	move(r, 1, 0.0f, 0.03f, 0.0f, 5);
	assert_int_equal(r->v.active_leg, 1);
	/* a larger one does; the right foot then stays where it is */
	move(r, 1, -0.4f, 0.3f, 0.0f, 15);
	assert_int_equal(r->v.active_leg, 0);
	run(r, 40);
	assert_true(r->pose.wpos[lf][1] > l0[1] + 0.03f);
	/* the released right foot went down to the floor, never below */
	if (!(fabsf(r->pose.wpos[rf][1] - r0[1]) < 0.01f))
		fail_msg("right foot at %.3f, rest %.3f", r->pose.wpos[rf][1], r0[1]);
	rig_free(r);
}

static void
test_sync_mirrors_opposite_leg(void **state)
{
	struct rig *r = rig_new(NULL);
	int rf = joint(r, "RightFoot"), lh = joint(r, "LeftHand");
	float f0, h0;

	(void)state;
	run(r, 2);
	f0 = r->pose.wpos[rf][0];
	h0 = r->pose.wpos[lh][0];
	fingers(r, 0, 0.9f, 0.0f);
	fingers(r, 1, 0.0f, 0.9f); /* the right hand drives its arm, no leg */
	run(r, 1);
	expect_modes(r, CTL_POSITION, HAND_SYNC, HAND_ARM);
	/* the left hand moves outward (-x): left arm out to -x, right leg out to +x */
	move(r, 1, -0.4f, 0.1f, 0.0f, 20);
	run(r, 20);
	assert_int_equal(r->v.active_leg, 1);
	assert_true(r->v.driven[LIMB_LEFT_ARM] && r->v.driven[LIMB_RIGHT_LEG]);
	assert_true(r->pose.wpos[lh][0] < h0 - 0.05f);
	assert_true(r->pose.wpos[rf][0] > f0 + 0.05f);
	rig_free(r);
}

static void
follow_cfg(struct gp_config *c)
{
	c->wrist = CFG_WRIST_FOLLOW;
}

/* ik.wrist: zero keeps the driven wrist's joint angles at zero; follow turns the hand
 * with the glove. */
static void
test_wrist_zero_and_follow(void **state)
{
	struct rig *a = rig_new(NULL), *b = rig_new(follow_cfg);
	int hand = joint(a, "RightHand");
	versor id = {0.0f, 0.0f, 0.0f, 1.0f};

	(void)state;
	for (int k = 0; k < 2; k++) {
		struct rig *r = k ? b : a;

		fingers(r, 1, 0.0f, 0.9f);
		r->g[1].ypr[0] = 1.2f; /* yaw, radians */
		run(r, 20);
		expect_modes(r, CTL_POSITION, HAND_LEG, HAND_ARM);
	}
	assert_memory_equal(a->pose.lrot[hand], id, sizeof(id));
	/* the same arm target, a hand turned about 69 degrees */
	assert_true(dist(a->pose.wpos[hand], b->pose.wpos[hand]) < 1e-3f);
	assert_true(fabsf(glm_quat_dot(a->pose.wrot[hand], b->pose.wrot[hand])) < 0.9f);
	rig_free(a);
	rig_free(b);
}

static void
test_same_leg_sync_and_leg(void **state)
{
	struct rig *r = rig_new(NULL);

	(void)state;
	fingers(r, 0, 0.9f, 0.0f); /* left sync drives the right leg; right leg mode too */
	run(r, 2);
	expect_modes(r, CTL_POSITION, HAND_SYNC, HAND_LEG);
	assert_int_equal(r->v.active_leg, 1);
	rig_free(r);
}

static void
test_feet_never_below_floor(void **state)
{
	struct rig *r = rig_new(NULL);
	int rf = joint(r, "RightFoot");
	float y0;

	(void)state;
	run(r, 2);
	y0 = r->pose.wpos[rf][1];
	move(r, 2, 0.0f, 0.3f, 0.0f, 20); /* lift the right foot */
	assert_int_equal(r->v.active_leg, 1);
	move(r, 2, 0.0f, -0.5f, 0.0f, 60); /* then far below the workspace */
	run(r, 20);
	assert_int_equal(r->v.active_leg, 1);
	assert_true(r->v.clamped[1] & 2);
	assert_true(r->pose.wpos[rf][1] >= y0 - 1e-3f);
	rig_free(r);
}

static void
test_absent_and_lost_glove(void **state)
{
	struct rig *r = rig_new(NULL);

	(void)state;
	r->present[0] = 0;
	run(r, 3);
	expect_modes(r, CTL_POSITION, HAND_NONE, HAND_LEG);
	assert_true(strstr(reason(&r->v, 1), "absent") != NULL);
	assert_int_equal(r->v.active_leg, 1);
	r->present[0] = 1;
	r->g[1].flags = GLOVE_POS_LOST;
	run(r, 3);
	expect_modes(r, CTL_POSITION, HAND_LEG, HAND_NONE);
	assert_true(strstr(reason(&r->v, 2), "lost") != NULL);
	/* no waist control with a lost glove, however the other moves */
	move(r, 3, 0.3f, 0.0f, 0.0f, 30);
	assert_int_equal(r->v.family, CTL_POSITION);
	rig_free(r);
}

static void
test_waist_engage_and_release(void **state)
{
	struct rig *r = rig_new(NULL);

	(void)state;
	run(r, 2);
	/* moving together too slowly does not engage */
	move(r, 3, 0.05f, 0.0f, 0.0f, 30);
	assert_int_equal(r->v.family, CTL_POSITION);
	/* in different directions neither */
	for (int i = 0; i < 30; i++) {
		r->g[0].pos[0] -= 0.3f * (float)DT;
		r->g[1].pos[0] += 0.3f * (float)DT;
		run(r, 1);
	}
	assert_int_equal(r->v.family, CTL_POSITION);
	for (int i = 0; i < 30; i++) {
		r->g[0].pos[0] += 0.3f * (float)DT;
		r->g[1].pos[0] -= 0.3f * (float)DT;
		run(r, 1);
	}
	run(r, 10);
	/* together: engages after waist.engage_time (6 frames at 60 Hz, +1 for velocity) */
	move(r, 3, 0.0f, 0.0f, 0.3f, 5);
	assert_int_equal(r->v.family, CTL_POSITION);
	assert_true(r->v.engage_progress > 0.5f);
	move(r, 3, 0.0f, 0.0f, 0.3f, 3);
	expect_modes(r, CTL_WAIST, HAND_NONE, HAND_NONE);
	assert_true(strstr(reason(&r->v, 0), "waist: hands moving together") != NULL);
	/* two still hands never release */
	run(r, 120);
	expect_modes(r, CTL_WAIST, HAND_NONE, HAND_NONE);
	/* one hand moving alone releases after release_hold */
	move(r, 2, 0.3f, 0.0f, 0.0f, 12);
	expect_modes(r, CTL_POSITION, HAND_LEG, HAND_LEG);
	rig_free(r);
}

static void
test_waist_release_apart_eases_to_neutral(void **state)
{
	struct rig *r = rig_new(NULL);
	struct rig *ref = rig_new(NULL);
	int spine = joint(r, "Spine");

	(void)state;
	run(r, 2);
	run(ref, 2);
	engage(r, 0.0f, 0.0f, 1.0f);
	move(r, 3, 0.0f, 0.0f, 0.3f, 20); /* lean forward, short of the walk threshold */
	run(r, 20);
	assert_int_equal(r->v.family, CTL_WAIST);
	assert_true(r->v.waist[2] > 0.1f && r->v.waist[2] < 0.3f);
	/* the posture leans: the spine's rotation differs from neutral */
	assert_true(fabsf(r->pose.lrot[spine][3] - ref->pose.lrot[spine][3]) > 1e-3f ||
	    fabsf(r->pose.lrot[spine][0] - ref->pose.lrot[spine][0]) > 1e-3f);
	/* hands apart: release */
	for (int i = 0; i < 12 && r->v.family == CTL_WAIST; i++) {
		r->g[0].pos[0] -= 0.3f * (float)DT;
		r->g[1].pos[0] += 0.3f * (float)DT;
		run(r, 1);
	}
	assert_int_equal(r->v.family, CTL_POSITION);
	assert_true(r->v.waist_amount > 0.5f);
	run(r, 19); /* release_time 0.3 s */
	assert_float_equal(r->v.waist_amount, 0.0f, 1e-6);
	for (int q = 0; q < 4; q++)
		assert_float_equal(r->pose.lrot[spine][q], ref->pose.lrot[spine][q], 1e-5);
	rig_free(ref);
	rig_free(r);
}

static void
test_waist_pelvis_follows_feet_planted(void **state)
{
	struct rig *r = rig_new(NULL);
	int lf = joint(r, "LeftFoot"), rf = joint(r, "RightFoot"), lb = joint(r, "LeftToeBase");
	float l0[3], r0[3], b0[3], y0;

	(void)state;
	run(r, 2);
	memcpy(l0, r->pose.wpos[lf], sizeof(l0));
	memcpy(b0, r->pose.wpos[lb], sizeof(b0));
	memcpy(r0, r->pose.wpos[rf], sizeof(r0));
	y0 = r->v.root[1];
	engage(r, 0.0f, -1.0f, 0.0f);
	move(r, 3, 0.0f, -0.3f, 0.0f, 12); /* down, short of the duck threshold */
	run(r, 20);
	assert_int_equal(r->v.family, CTL_WAIST);
	/* the pelvis went down by the waist point's displacement */
	assert_float_equal(r->v.root[1] - y0, r->v.waist[1] - 0.7f, 0.02f);
	assert_true(r->v.root[1] < y0 - 0.1f);
	assert_true(dist(r->pose.wpos[lf], l0) < 0.01f);
	assert_true(dist(r->pose.wpos[rf], r0) < 0.01f);
	/* and never stretches the legs: up, the body rises onto the toes (heels up, balls
	 * where they were) as far as the legs and the heel lift allow */
	move(r, 3, 0.0f, 0.6f, 0.0f, 12);
	run(r, 5);
	assert_int_equal(r->v.family, CTL_WAIST);
	assert_true(r->v.root[1] > y0 + 0.03f);
	assert_true(r->v.root[1] < y0 + 0.15f);
	assert_true(r->pose.wpos[lf][1] > l0[1] + 0.02f);
	assert_true(dist(r->pose.wpos[lb], b0) < 0.01f);
	for (int g = 0; g < 2; g++) {
		int hip = joint(r, g ? "RightUpLeg" : "LeftUpLeg");
		int ank = g ? rf : lf;

		assert_true(dist(r->pose.wpos[hip], r->pose.wpos[ank]) < 0.81f);
	}
	rig_free(r);
}

/* Table 1, one row at a time: the waist point crosses the condition during waist control,
 * the clip plays forward, moves the character, and position control resumes. */
struct row_case {
	const char *name;
	float dir[3];
	int axis;
	float sign;  /* expected root displacement along axis at the end, or 0 */
};

static void
play_row(const struct row_case *c)
{
	struct rig *r = rig_new(NULL);
	float root0[3], peak = 0.0f;
	int frames = 0;

	run(r, 2);
	memcpy(root0, r->v.root, sizeof(root0));
	engage(r, c->dir[0], c->dir[1], c->dir[2]);
	for (int i = 0; i < 60 && r->v.family != CTL_MOTION; i++)
		move(r, 3, 0.3f * c->dir[0], 0.3f * c->dir[1], 0.3f * c->dir[2], 1);
	if (r->v.family != CTL_MOTION)
		fail_msg("%s: no trigger, waist %.2f %.2f %.2f (%s)", c->name, r->v.waist[0],
		    r->v.waist[1], r->v.waist[2], reason(&r->v, 0));
	assert_string_equal(r->v.motion_name, c->name);
	assert_int_equal(r->v.playback, PLAY_FORWARD);
	expect_modes(r, CTL_MOTION, HAND_NONE, HAND_NONE);
	/* hands back to the centre, slowly, after the cancellation window */
	run(r, 25);
	while (r->v.family == CTL_MOTION && frames < 600) {
		float d = r->v.root[c->axis] - root0[c->axis];

		assert_int_equal(r->v.playback, PLAY_FORWARD);
		if (fabsf(d) > fabsf(peak))
			peak = d;
		run(r, 1);
		frames++;
	}
	assert_int_equal(r->v.family, CTL_POSITION);
	assert_string_equal(r->v.motion_name, "none");
	if (c->sign != 0.0f) {
		float d = r->v.root[c->axis] - root0[c->axis];

		if (!(d * c->sign > 0.1f))
			fail_msg("%s: root moved %.3f along axis %d", c->name, d, c->axis);
	} else {
		/* jump and duck: up or down during the clip, back at rest height after */
		if (!(peak * (c->dir[1] > 0 ? 1.0f : -1.0f) > 0.08f))
			fail_msg("%s: peak %.3f", c->name, peak);
		assert_float_equal(r->v.root[1], root0[1], 0.03f);
	}
	rig_free(r);
}

static void
test_table1_rows(void **state)
{
	static const struct row_case rows[] = {
		{"step_right", {1, 0, 0}, 0, 1.0f},
		{"step_left", {-1, 0, 0}, 0, -1.0f},
		{"step_back", {0, 0, -1}, 2, -1.0f},
		{"jump", {0, 1, 0}, 1, 0.0f},
		{"duck", {0, -1, 0}, 1, 0.0f},
	};

	(void)state;
	for (size_t i = 0; i < sizeof(rows) / sizeof(rows[0]); i++)
		play_row(&rows[i]);
}

/* Gesture rows through the whole step: in arm mode a fast forward thrust punches with
 * that arm (the reason names the gesture), in leg mode it kicks with that leg; a thrust
 * slower than the trigger speed keeps ordinary control. */
static void
thrust(struct rig *r, int h, float index, float speed, const char *want)
{
	int frames = (int)(0.2f / speed * 60.0f + 0.5f), i;
	float z0 = r->g[h].pos[2];

	fingers(r, 0, 0.0f, index);
	fingers(r, 1, 0.0f, index);
	run(r, 30);
	expect_modes(r, CTL_POSITION, index > 0.5f ? HAND_ARM : HAND_LEG,
	    index > 0.5f ? HAND_ARM : HAND_LEG);
	for (i = 0; i < frames && r->v.family == CTL_POSITION; i++)
		move(r, 1 << h, 0.0f, 0.0f, speed, 1);
	if (want == NULL) {
		/* the limb follows the hand forward instead */
		int limb = (index > 0.5f ? LIMB_LEFT_ARM : LIMB_LEFT_LEG) + h;

		run(r, 30);
		assert_int_equal(r->v.family, CTL_POSITION);
		assert_true(r->v.driven[limb]);
		assert_true(r->v.target[limb][2] > r->v.root[2] + 0.25f);
	} else {
		assert_int_equal(r->v.family, CTL_MOTION);
		assert_string_equal(r->v.motion_name, want);
		assert_true(strstr(reason(&r->v, 0), "forward") != NULL);
		assert_true(strstr(reason(&r->v, 0), "> 1.50 m/s") != NULL);
		/* fired within motion.gesture_time of crossing 1.5 m/s */
		assert_true(i <= 4);
		while (r->v.family == CTL_MOTION)
			run(r, 1);
	}
	/* back to the centre; the character stands where it stood */
	while (r->g[h].pos[2] > z0 + 1e-4f)
		move(r, 1 << h, 0.0f, 0.0f, -fminf(0.5f, (r->g[h].pos[2] - z0) * 60.0f), 1);
	run(r, 30);
	assert_int_equal(r->v.family, CTL_POSITION);
	assert_true(fabsf(r->v.root[2]) < 0.02f);
}

static void
test_gesture_rows(void **state)
{
	struct rig *r = rig_new(NULL);

	(void)state;
	run(r, 2);
	thrust(r, 1, 0.9f, 2.0f, "punch_right");
	thrust(r, 0, 0.9f, 2.0f, "punch_left");
	thrust(r, 1, 0.9f, 1.2f, NULL);
	thrust(r, 1, 0.0f, 2.0f, "kick_right");
	thrust(r, 0, 0.0f, 2.0f, "kick_left");
	thrust(r, 0, 0.0f, 1.2f, NULL);
	rig_free(r);
}

/* A punch or a kick thrown with the other arm raised (index bent, its hand up 0.1 m and
 * out): the clip starts from the pose on screen, so that arm turns into the clip's guard
 * without a jump, as the clip's blend ends too (the velocity of its joints changes by
 * less than 6 cm a frame; it was 0.3 to 0.5 m).  Its elbow stays inside ik.elbow_min
 * (30 degrees): it turns from its rotation on screen straight to the clip's guard (an
 * offset composed with the guard's fold took it to about 12 degrees). */
static void
test_gesture_raised_arm(void **state)
{
	(void)state;
	for (int k = 0; k < 2; k++) {
		struct rig *r = rig_new(NULL);
		int j[3] = { joint(r, "LeftArm"), joint(r, "LeftForeArm"), joint(r, "LeftHand") };
		float prev[3][3], v0[3][3] = {{0}}, pop = 0.0f, least = 180.0f;
		int played = 0;

		fingers(r, 0, 0.0f, 0.9f);
		fingers(r, 1, 0.0f, k == 0 ? 0.9f : 0.0f);
		run(r, 10);
		move(r, 1, -0.15f, 0.5f, 0.1f, 12);     /* the left hand up and out */
		run(r, 40);
		for (int q = 0; q < 3; q++)
			memcpy(prev[q], r->pose.wpos[j[q]], sizeof(prev[q]));
		for (int i = 0; i < 100; i++) {
			vec3 a, b;

			if (i < 6)
				move(r, 2, 0.0f, 0.0f, 2.0f, 1);  /* the right hand thrusts */
			else
				run(r, 1);
			played |= r->v.family == CTL_MOTION;
			for (int q = 0; q < 3; q++) {
				float v[3], dv = 0.0f;

				for (int c = 0; c < 3; c++) {
					v[c] = r->pose.wpos[j[q]][c] - prev[q][c];
					dv += (v[c] - v0[q][c]) * (v[c] - v0[q][c]);
				}
				if (i > 0)
					pop = fmaxf(pop, sqrtf(dv));
				memcpy(v0[q], v, sizeof(v));
				memcpy(prev[q], r->pose.wpos[j[q]], sizeof(prev[q]));
			}
			glm_vec3_sub(r->pose.wpos[j[0]], r->pose.wpos[j[1]], a);
			glm_vec3_sub(r->pose.wpos[j[2]], r->pose.wpos[j[1]], b);
			least = fminf(least, glm_vec3_angle(a, b) * (180.0f / 3.14159265f));
		}
		assert_true(played);
		if (!(pop < 0.06f))
			fail_msg("%s: the raised arm's velocity changed %.3f m a frame, elbow %.1f",
			    k == 0 ? "punch" : "kick", (double)pop, (double)least);
		if (!(least >= 30.0f - 0.5f))
			fail_msg("%s: the raised arm's elbow folded to %.1f degrees",
			    k == 0 ? "punch" : "kick", (double)least);
		rig_free(r);
	}
}

/* Push the waist point past x > 0.3 for step_right and stop. */
static void
trigger_step_right(struct rig *r)
{
	run(r, 2);
	engage(r, 1.0f, 0.0f, 0.0f);
	for (int i = 0; i < 60 && r->v.family != CTL_MOTION; i++)
		move(r, 3, 0.3f, 0.0f, 0.0f, 1);
	assert_int_equal(r->v.family, CTL_MOTION);
	assert_string_equal(r->v.motion_name, "step_right");
}

/* The paper's Table 1 windows (motion.cancel_mode = time): the default is the commit
 * point (behaviour.md §4.3, revised 2026-12-25), so these tests set time explicitly. */
static void
time_mode(struct gp_config *c)
{
	c->cancel_mode = CFG_CANCEL_TIME;
}

static void
test_cancel_inside_window(void **state)
{
	struct rig *r = rig_new(time_mode);
	float root0[3];
	int back = 0;

	(void)state;
	run(r, 1);
	memcpy(root0, r->v.root, sizeof(root0));
	trigger_step_right(r);
	assert_true(r->v.cancel_left > 0.2);
	/* hands straight back to where the gesture started, within 0.1 s */
	move(r, 3, -1.2f, 0.0f, 0.0f, 8);
	for (int i = 0; i < 60 && r->v.family == CTL_MOTION; i++) {
		back |= r->v.playback == PLAY_BACKWARD;
		if (r->v.playback == PLAY_BACKWARD)
			assert_true(r->v.motion_time < 0.3);
		run(r, 1);
	}
	assert_true(back);
	assert_int_equal(r->v.family, CTL_POSITION);
	assert_true(strstr(reason(&r->v, 0), "cancelled") != NULL);
	run(r, 30);
	/* where it was before the clip */
	assert_true(dist(r->v.root, root0) < 0.03f);
	rig_free(r);
}

/* Waist control engaging close to a threshold: the hands crept right below the engage
 * speed, paused, then pushed on.  The waist point crosses x > 0.3 as waist control
 * engages, less than motion.cancel_radius from where the push began, and the step must
 * play, not start and cancel at once; moving back after having been away still cancels. */
static void
test_no_cancel_before_leaving(void **state)
{
	struct rig *r = rig_new(time_mode);
	int seen_back = 0;

	(void)state;
	run(r, 2);
	/* 0.05 m/s, half the engage speed, to a waist x of about 0.25 */
	for (int i = 0; i < 400 && r->v.waist[0] < 0.25f; i++)
		move(r, 3, 0.05f, 0.0f, 0.0f, 1);
	expect_modes(r, CTL_POSITION, HAND_LEG, HAND_LEG);
	run(r, 20);
	for (int i = 0; i < 30 && r->v.family != CTL_MOTION; i++)
		move(r, 3, 0.3f, 0.0f, 0.0f, 1);
	assert_int_equal(r->v.family, CTL_MOTION);
	assert_string_equal(r->v.motion_name, "step_right");
	assert_true(r->v.waist[0] - 0.25f < 0.1f); /* still near where the push began */
	/* hold the hands still: the step plays on, forward, to its end */
	for (int i = 0; i < 600 && r->v.family == CTL_MOTION; i++) {
		seen_back |= r->v.playback == PLAY_BACKWARD;
		run(r, 1);
	}
	assert_false(seen_back);
	assert_true(strstr(reason(&r->v, 0), "cancelled") == NULL);
	rig_free(r);
}

static void
test_cancel_after_window(void **state)
{
	struct rig *r = rig_new(time_mode);
	float root0[3];

	(void)state;
	run(r, 1);
	memcpy(root0, r->v.root, sizeof(root0));
	trigger_step_right(r);
	run(r, 20); /* 0.33 s: past the 0.3 s window */
	assert_true(r->v.cancel_left == 0.0);
	move(r, 3, -1.2f, 0.0f, 0.0f, 8);
	for (int i = 0; i < 600 && r->v.family == CTL_MOTION; i++) {
		assert_int_equal(r->v.playback, PLAY_FORWARD);
		run(r, 1);
	}
	assert_int_equal(r->v.family, CTL_POSITION);
	assert_true(r->v.root[0] > root0[0] + 0.1f);
	rig_free(r);
}

static void
test_rearm_after_return(void **state)
{
	struct rig *r = rig_new(NULL);

	(void)state;
	trigger_step_right(r);
	/* keep the hands out to the right: the step plays once, no re-trigger */
	for (int i = 0; i < 600 && r->v.family == CTL_MOTION; i++)
		run(r, 1);
	assert_int_equal(r->v.family, CTL_POSITION);
	engage(r, 0.0f, 0.0f, 1.0f); /* a small forward nudge, waist x still > 0.3 */
	run(r, 30);
	assert_int_equal(r->v.family, CTL_WAIST);
	/* back inside the threshold and out again: triggers again */
	for (int i = 0; i < 60 && r->v.waist[0] > 0.2f; i++)
		move(r, 3, -0.3f, 0.0f, -0.05f, 1);
	assert_int_equal(r->v.family, CTL_WAIST);
	for (int i = 0; i < 60 && r->v.family != CTL_MOTION; i++)
		move(r, 3, 0.3f, 0.0f, 0.0f, 1);
	assert_string_equal(r->v.motion_name, "step_right");
	rig_free(r);
}

static void
start_walk(struct rig *r)
{
	run(r, 2);
	engage(r, 0.0f, 0.0f, 1.0f);
	for (int i = 0; i < 60 && r->v.family != CTL_MOTION; i++)
		move(r, 3, 0.0f, 0.0f, 0.3f, 1);
	assert_int_equal(r->v.family, CTL_MOTION);
	assert_string_equal(r->v.motion_name, "walk");
}

static void
test_walk_repeats_without_pop(void **state)
{
	struct rig *r = rig_new(NULL);
	struct ctl_pose prev;
	int n = 0, cycles = 0;
	float z0;

	(void)state;
	start_walk(r);
	run(r, 20);
	z0 = r->v.root[2];
	prev = r->pose;
	while (r->v.cycle < 3 && n < 1200) {
		int c = r->v.cycle;

		run(r, 1);
		n++;
		cycles += r->v.cycle != c;
		assert_int_equal(r->v.family, CTL_MOTION);
		assert_int_equal(r->v.playback, PLAY_FORWARD);
		/* no pop: every joint moves less than 12 cm a frame (7 m/s; a swinging toe
		 * peaks near 5 m/s), also across a cycle boundary, and the pelvis moves on
		 * at walking speed */
		assert_true(dist(r->pose.wpos[0], prev.wpos[0]) < 0.04f);
		for (int j = 0; j < r->pose.n; j++)
			if (dist(r->pose.wpos[j], prev.wpos[j]) > 0.12f)
				fail_msg("t=%.3f cycle %d: joint %d jumped %.3f m", r->v.t,
				    r->v.cycle, j, dist(r->pose.wpos[j], prev.wpos[j]));
		prev = r->pose;
	}
	assert_int_equal(cycles, 3);
	assert_true(r->v.root[2] > z0 + 0.5f);
	/* hands back: the walk finishes its cycle and position control resumes */
	move(r, 3, 0.0f, 0.0f, -0.6f, 20);
	for (int i = 0; i < 600 && r->v.family == CTL_MOTION; i++)
		run(r, 1);
	assert_int_equal(r->v.family, CTL_POSITION);
	rig_free(r);
}

static void
test_arm_over_walk(void **state)
{
	struct rig *r = rig_new(NULL);
	int hand = joint(r, "RightHand");

	(void)state;
	start_walk(r);
	run(r, 10);
	fingers(r, 1, 0.0f, 0.9f);
	move(r, 2, 0.0f, 0.4f, 0.0f, 15); /* a raised, waving hand */
	run(r, 20);
	expect_modes(r, CTL_MOTION, HAND_NONE, HAND_ARM);
	assert_string_equal(r->v.motion_name, "walk");
	assert_true(r->v.driven[LIMB_RIGHT_ARM]);
	assert_true(dist(r->pose.wpos[hand], r->v.target[LIMB_RIGHT_ARM]) < 0.03f);
	assert_true(r->pose.wpos[hand][1] > r->v.root[1] + 0.2f);
	fingers(r, 1, 0.0f, 0.0f);
	run(r, 1);
	expect_modes(r, CTL_MOTION, HAND_NONE, HAND_NONE);
	rig_free(r);
}

static void
test_no_arm_over_step(void **state)
{
	struct rig *r = rig_new(NULL);

	(void)state;
	trigger_step_right(r);
	fingers(r, 1, 0.0f, 0.9f);
	run(r, 3);
	expect_modes(r, CTL_MOTION, HAND_NONE, HAND_NONE);
	rig_free(r);
}

static void
test_fingers_curl(void **state)
{
	struct rig *r = rig_new(NULL);
	int tip = joint(r, "RightHandIndex3"), hand = joint(r, "RightHand");
	float d0, d1;

	(void)state;
	run(r, 2);
	d0 = dist(r->pose.wpos[tip], r->pose.wpos[hand]);
	r->g[1].bend[FINGER_MIDDLE] = 1.0f;
	r->g[1].bend[FINGER_INDEX] = 1.0f;
	run(r, 1);
	d1 = dist(r->pose.wpos[tip], r->pose.wpos[hand]);
	assert_true(d1 < d0 - 0.005f);
	/* in waist control too */
	engage(r, 0.0f, 0.0f, 1.0f);
	r->g[1].bend[FINGER_INDEX] = 0.0f;
	run(r, 1);
	assert_true(dist(r->pose.wpos[tip], r->pose.wpos[hand]) > d1 + 0.003f);
	rig_free(r);
}

/* --- the control model's keys change what the step does ---------------------------- */

static void
no_curl(struct gp_config *c)
{
	c->finger_curl_deg = 0.0f;
}

static void
strong_curl(struct gp_config *c)
{
	c->finger_curl_deg = 120.0f;
}

/* fingers.curl: 0 leaves a bent finger straight; more curls it further. */
static void
test_key_fingers_curl(void **state)
{
	struct rig *r[3] = { rig_new(NULL), rig_new(no_curl), rig_new(strong_curl) };
	float d0 = 0.0f, d[3];

	(void)state;
	for (int i = 0; i < 3; i++) {
		int tip = joint(r[i], "RightHandMiddle3"), hand = joint(r[i], "RightHand");

		run(r[i], 2);
		if (i == 0)
			d0 = dist(r[i]->pose.wpos[tip], r[i]->pose.wpos[hand]);
		r[i]->g[1].bend[FINGER_MIDDLE] = 0.5f;
		run(r[i], 1);
		d[i] = dist(r[i]->pose.wpos[tip], r[i]->pose.wpos[hand]);
		rig_free(r[i]);
	}
	assert_float_equal(d[1], d0, 1e-5);
	assert_true(d[0] < d0 - 0.003f);
	assert_true(d[2] < d[0] - 0.003f);
}

static void
high_squat(struct gp_config *c)
{
	c->min_pelvis = 0.9f;
}

/* waist.min_pelvis: the pelvis stops at that fraction of its straight-legged height (the
 * character's 0.95 m; the stance stands a little lower, knees flexed). */
static void
test_key_min_pelvis(void **state)
{
	struct rig *r[2] = { rig_new(NULL), rig_new(high_squat) };
	float y0[2], y1[2];

	(void)state;
	for (int i = 0; i < 2; i++) {
		run(r[i], 2);
		y0[i] = r[i]->v.root[1];
		engage(r[i], 0.0f, -1.0f, 0.0f);
		move(r[i], 3, 0.0f, -0.3f, 0.0f, 20); /* down, short of the duck threshold */
		run(r[i], 20);
		assert_int_equal(r[i]->v.family, CTL_WAIST);
		assert_true(r[i]->v.waist[1] < 0.5f);
		y1[i] = r[i]->v.root[1];
		rig_free(r[i]);
	}
	assert_true(y1[0] < 0.85f * y0[0]);
	assert_true(y0[1] < 0.95f);
	assert_float_equal(y1[1], 0.9f * 0.95f, 1e-3);
}

static void
short_legs(struct gp_config *c)
{
	c->leg_reach = 0.5f;
}

/* waist.leg_reach: legs that may stretch to only half their length hold the pelvis down
 * within that reach of the feet, and the waist point's push down changes little (the
 * legs have no slack left); by default it goes down with the waist point. */
static void
test_key_leg_reach(void **state)
{
	struct rig *r[2] = { rig_new(NULL), rig_new(short_legs) };
	float y0[2], y1[2];

	(void)state;
	for (int i = 0; i < 2; i++) {
		run(r[i], 2);
		y0[i] = r[i]->v.root[1];
		engage(r[i], 0.0f, -1.0f, 0.0f);
		move(r[i], 3, 0.0f, -0.3f, 0.0f, 12); /* down, short of the duck threshold */
		run(r[i], 20);
		assert_int_equal(r[i]->v.family, CTL_WAIST);
		assert_true(r[i]->v.waist[1] < 0.6f);
		y1[i] = r[i]->v.root[1];
		rig_free(r[i]);
	}
	assert_true(y1[0] < y0[0] - 0.1f);
	/* (the squat's trunk lean still moves the hips a little) */
	assert_float_equal(y1[1], y0[1], 0.03);
}

static void
near_front(struct gp_config *c)
{
	c->posture_at[1][0] = 0.0f;
	c->posture_at[1][1] = 0.7f;
	c->posture_at[1][2] = 0.12f;
	c->posture_set |= 1u << 1;
}

static float
quat_angle(const float *a, const float *b)
{
	float d = fabsf(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]);

	return 2.0f * acosf(d > 1.0f ? 1.0f : d);
}

/* posture.bend_front.at: a q_i nearer the waist point gives that posture more weight. */
static void
test_key_posture_at(void **state)
{
	struct rig *ref = rig_new(NULL);
	struct rig *r[2] = { rig_new(NULL), rig_new(near_front) };
	int spine = joint(ref, "Spine");
	float a[2];

	(void)state;
	run(ref, 2);
	for (int i = 0; i < 2; i++) {
		run(r[i], 2);
		engage(r[i], 0.0f, 0.0f, 1.0f);
		move(r[i], 3, 0.0f, 0.0f, 0.3f, 10);
		run(r[i], 20);
		assert_int_equal(r[i]->v.family, CTL_WAIST);
		assert_true(r[i]->v.waist[2] > 0.08f && r[i]->v.waist[2] < 0.3f);
		a[i] = quat_angle(r[i]->pose.lrot[spine], ref->pose.lrot[spine]);
		rig_free(r[i]);
	}
	rig_free(ref);
	assert_true(a[0] > 0.01f);
	assert_true(a[1] > a[0] * 1.5f);
}

static void
slow_still(struct gp_config *c)
{
	c->still_time = 0.5;
}

/* glove.still_time: a hand that stops sending samples keeps its last speed this long. */
static void
test_key_still_time(void **state)
{
	struct rig *r[2] = { rig_new(NULL), rig_new(slow_still) };
	float speed[2];

	(void)state;
	for (int i = 0; i < 2; i++) {
		const struct glove_sample *g[2] = { &r[i]->g[0], &r[i]->g[1] };

		run(r[i], 2);
		move(r[i], 2, 0.2f, 0.0f, 0.0f, 5);
		assert_float_equal(r[i]->v.speed[1], 0.2f, 0.01f);
		/* 12 frames (0.2 s) with no new sample: the same sample again */
		for (int k = 0; k < 12; k++) {
			r[i]->g[0].t = r[i]->t += DT;
			ctl_step(r[i]->m, r[i]->s, g, DT, &r[i]->pose, &r[i]->v);
		}
		speed[i] = r[i]->v.speed[1];
		rig_free(r[i]);
	}
	assert_float_equal(speed[0], 0.0f, 0.0f);
	assert_float_equal(speed[1], 0.2f, 0.01f);
}

static void
test_deterministic(void **state)
{
	struct rig *a = rig_new(NULL), *b = rig_new(NULL);

	(void)state;
	for (int k = 0; k < 2; k++) {
		struct rig *r = k ? b : a;

		start_walk(r);
		fingers(r, 1, 0.0f, 0.9f);
		move(r, 2, 0.1f, 0.2f, 0.0f, 40);
	}
	assert_memory_equal(a->pose.wpos, b->pose.wpos, sizeof(a->pose.wpos[0]) *
	    (size_t)a->pose.n);
	assert_memory_equal(a->pose.lrot, b->pose.lrot, sizeof(a->pose.lrot[0]) *
	    (size_t)a->pose.n);
	assert_string_equal(reason(&a->v, 0), reason(&b->v, 0));
	rig_free(a);
	rig_free(b);
}

/* A new calibration: every key `glovepup calibrate` writes. */
static void
tweak_calibration(struct gp_config *c)
{
	for (int h = 0; h < 2; h++) {
		for (int a = 0; a < 3; a++) {
			c->workspace[h].min[a] = 0.8f * c->workspace[h].min[a] + 0.02f;
			c->workspace[h].max[a] = 0.9f * c->workspace[h].max[a] + 0.02f;
			c->range_hand[h].max[a] += 0.05f;
			c->range_foot[h].min[a] -= 0.03f;
		}
		for (int f = 0; f < 5; f++) {
			c->finger_min[h][f] = 0.1f;
			c->finger_max[h][f] = 0.7f;
		}
	}
	c->range_waist.min[0] -= 0.1f;
	c->range_waist.max[0] += 0.2f; /* moves the rest waist point */
	c->range_waist.max[2] += 0.1f;
}

/* The same hands, fingers and gestures on two rigs, frame by frame: equal poses.
 * Returns a bit per control family the rigs went through. */
static unsigned
expect_same_steps(struct rig *a, struct rig *b)
{
	unsigned seen = 0;

	static const float vel[][3] = { {0, 0, 0}, {0.3f, 0, 0}, {0, 0, 0.3f},
		{-0.3f, 0.1f, 0}, {0, 0, 0} };

	memcpy(a->g, b->g, sizeof(a->g));
	for (int k = 0; k < 5; k++) {
		for (int i = 0; i < 40; i++) {
			if (i == 20) {
				fingers(a, k & 1, 0.3f + 0.1f * (float)k, 0.6f);
				fingers(b, k & 1, 0.3f + 0.1f * (float)k, 0.6f);
			}
			move(a, 3, vel[k][0], vel[k][1], vel[k][2], 1);
			move(b, 3, vel[k][0], vel[k][1], vel[k][2], 1);
			assert_int_equal(a->v.family, b->v.family);
			seen |= 1u << a->v.family;
			assert_memory_equal(a->v.waist, b->v.waist, sizeof(a->v.waist));
			assert_memory_equal(a->v.norm, b->v.norm, sizeof(a->v.norm));
			assert_memory_equal(a->v.bend, b->v.bend, sizeof(a->v.bend));
			assert_memory_equal(a->pose.wpos, b->pose.wpos,
			    (size_t)a->pose.n * sizeof(a->pose.wpos[0]));
		}
	}
	return seen;
}

/* The TUI's `K`: a model recalibrated in place steps exactly as one loaded with the new
 * calibration, and keeps every other key. */
static void
test_recalibrate(void **state)
{
	struct rig *a = rig_new(NULL), *b = rig_new(tweak_calibration);
	struct gp_config cal = b->cfg;
	float speed = a->cfg.engage_speed;

	(void)state;
	cal.engage_speed = 2.0f * speed; /* not a calibration key: stays as loaded */
	ctl_model_recalibrate(a->m, &cal);
	assert_memory_equal(ctl_model_config(a->m)->workspace, cal.workspace,
	    sizeof(cal.workspace));
	assert_float_equal(ctl_model_config(a->m)->engage_speed, speed, 0.0);
	ctl_state_reset(a->m, a->s);
	/* the gestures went through waist control into a clip */
	assert_int_equal(expect_same_steps(a, b),
	    1u << CTL_POSITION | 1u << CTL_WAIST | 1u << CTL_MOTION);
	rig_free(a);
	rig_free(b);
}

static void
test_load_errors(void **state)
{
	struct gp_config c;
	struct ctl_model *m = (struct ctl_model *)1;
	struct gp_error err;

	(void)state;
	config_defaults(&c);
	assert_int_not_equal(ctl_model_load(&m, &c, "/nonexistent", &err), GP_OK);
	assert_null(m);
	assert_true(strstr(err.file, "character.bvh") != NULL);
	snprintf(c.motion[2].clip, sizeof(c.motion[2].clip), "motions/nope.bvh");
	assert_int_not_equal(ctl_model_load(&m, &c, "data", &err), GP_OK);
	assert_null(m);
	assert_string_equal(err.key, "motion.step_back.clip");
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_rest),
		cmocka_unit_test(test_hand_modes_both_ways),
		cmocka_unit_test(test_finger_hysteresis),
		cmocka_unit_test(test_toggle_switching),
		cmocka_unit_test(test_arm_follows_hand),
		cmocka_unit_test(test_elbow_fold_limit),
		cmocka_unit_test(test_elbow_swivel),
		cmocka_unit_test(test_one_leg_rule),
		cmocka_unit_test(test_sync_mirrors_opposite_leg),
		cmocka_unit_test(test_feet_never_below_floor),
		cmocka_unit_test(test_wrist_zero_and_follow),
		cmocka_unit_test(test_same_leg_sync_and_leg),
		cmocka_unit_test(test_absent_and_lost_glove),
		cmocka_unit_test(test_waist_engage_and_release),
		cmocka_unit_test(test_waist_release_apart_eases_to_neutral),
		cmocka_unit_test(test_waist_pelvis_follows_feet_planted),
		cmocka_unit_test(test_table1_rows),
		cmocka_unit_test(test_gesture_rows),
		cmocka_unit_test(test_gesture_raised_arm),
		cmocka_unit_test(test_cancel_inside_window),
		cmocka_unit_test(test_cancel_after_window),
		cmocka_unit_test(test_no_cancel_before_leaving),
		cmocka_unit_test(test_rearm_after_return),
		cmocka_unit_test(test_walk_repeats_without_pop),
		cmocka_unit_test(test_arm_over_walk),
		cmocka_unit_test(test_no_arm_over_step),
		cmocka_unit_test(test_fingers_curl),
		cmocka_unit_test(test_key_fingers_curl),
		cmocka_unit_test(test_key_min_pelvis),
		cmocka_unit_test(test_key_leg_reach),
		cmocka_unit_test(test_key_posture_at),
		cmocka_unit_test(test_key_still_time),
		cmocka_unit_test(test_deterministic),
		cmocka_unit_test(test_recalibrate),
		cmocka_unit_test(test_load_errors),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
