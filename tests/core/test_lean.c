/* SPDX-License-Identifier: MIT */
/* test_lean.c - the lean layer over clips (ctl_pose.c clip_lean, motion.lean): a waist
 * lean while a clip plays lays the matching key posture on it, the feet and the pelvis
 * stay the clip's, still hands lay nothing, and an arm driven over the clip eases it out. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "rig.h"

static void
no_lean(struct gp_config *c)
{
	c->clip_lean = 0.0f;
}

/* Two rigs, with and without the layer, through the same walk; then `lean` frames of
 * hands pushing on at 0.3 m/s along (dx, 0, dz). */
static void
walk_pair(struct rig *r[2], float dx, float dz, int lean)
{
	for (int i = 0; i < 2; i++) {
		run(r[i], 5);
		engage(r[i], 0.0f, 0.0f, 1.0f);
		push_to_clip(r[i], 0.0f, 0.0f, 1.0f);
		assert_string_equal(r[i]->v.motion_name, "walk");
		run(r[i], 40);
		move(r[i], 3, 0.3f * dx, 0.0f, 0.3f * dz, lean);
		run(r[i], 30);
	}
}

/* Leaning on forward: the head goes ahead of the plain walk's, the pelvis and both ankles
 * stay exactly where the walk has them. */
static void
test_walk_leans_forward(void **state)
{
	struct rig *r[2] = { rig_new(NULL), rig_new(no_lean) };
	int head, hips, ank[2];

	(void)state;
	walk_pair(r, 0.0f, 1.0f, 25);
	head = joint(r[0], "Head");
	hips = joint(r[0], "Hips");
	ank[0] = joint(r[0], "LeftFoot");
	ank[1] = joint(r[0], "RightFoot");
	{
		float a = r[0]->pose.wpos[head][2] - r[0]->pose.wpos[hips][2];
		float b = r[1]->pose.wpos[head][2] - r[1]->pose.wpos[hips][2];

		if (!(a > b + 0.04f))
			fail_msg("head %.3f m ahead of the pelvis with the layer, %.3f without", a, b);
	}
	assert_true(dist(r[0]->pose.wpos[hips], r[1]->pose.wpos[hips]) < 1e-6f);
	for (int g = 0; g < 2; g++)
		assert_true(dist(r[0]->pose.wpos[ank[g]], r[1]->pose.wpos[ank[g]]) < 1e-3f);
	rig_free(r[0]);
	rig_free(r[1]);
}

/* Hands still since the trigger: the clip plays exactly as without the layer. */
static void
test_still_hands_lay_nothing(void **state)
{
	struct rig *r[2] = { rig_new(NULL), rig_new(no_lean) };

	(void)state;
	walk_pair(r, 0.0f, 0.0f, 25);
	for (int k = 0; k < 90; k++) {
		run(r[0], 1);
		run(r[1], 1);
		assert_memory_equal(r[0]->pose.wpos, r[1]->pose.wpos,
		    sizeof(r[0]->pose.wpos[0]) * (size_t)r[0]->pose.n);
	}
	rig_free(r[0]);
	rig_free(r[1]);
}

/* Coming back along the clip's own axis is not a lean (it stops the walk): pulling the
 * hands back 2.5 cm (the waist point 5 cm), still past the hold margin, leaves the walk as recorded. */
static void
test_back_along_axis_is_not_lean(void **state)
{
	struct rig *r[2] = { rig_new(NULL), rig_new(no_lean) };
	int head;

	(void)state;
	walk_pair(r, 0.0f, -1.0f, 5);
	head = joint(r[0], "Head");
	assert_int_equal(r[0]->v.family, CTL_MOTION);
	assert_true(dist(r[0]->pose.wpos[head], r[1]->pose.wpos[head]) < 1e-6f);
	rig_free(r[0]);
	rig_free(r[1]);
}

/* A hand that starts driving its arm over a leaning walk eases the layer out over
 * blend_time: no frame moves the head more than a walking frame does. */
static void
test_arm_eases_layer_out(void **state)
{
	struct rig *r = rig_new(NULL);
	int head;
	float prev[3], worst = 0.0f;

	(void)state;
	run(r, 5);
	engage(r, 0.0f, 0.0f, 1.0f);
	push_to_clip(r, 0.0f, 0.0f, 1.0f);
	run(r, 40);
	move(r, 3, 0.2f, 0.0f, 0.3f, 25);
	head = joint(r, "Head");
	memcpy(prev, r->pose.wpos[head], sizeof(prev));
	fingers(r, 1, 0.0f, 1.0f);
	for (int k = 0; k < 30; k++) {
		float d;

		run(r, 1);
		d = dist(r->pose.wpos[head], prev);
		if (d > worst)
			worst = d;
		memcpy(prev, r->pose.wpos[head], sizeof(prev));
	}
	assert_int_equal(r->v.family, CTL_MOTION);
	/* the walk itself moves the head about 1.1 m/s / 60 = 18 mm a frame */
	if (!(worst < 0.03f))
		fail_msg("head moved %.3f m in one frame", worst);
	rig_free(r);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_walk_leans_forward),
		cmocka_unit_test(test_still_hands_lay_nothing),
		cmocka_unit_test(test_back_along_axis_is_not_lean),
		cmocka_unit_test(test_arm_eases_layer_out),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
