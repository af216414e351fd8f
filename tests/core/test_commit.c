/* SPDX-License-Identifier: MIT */
/* test_commit.c - motion.cancel_mode = commit (ctl.c clip_commit, next_plant): one-shot
 * clips stay cancellable until their commit point, found from the clip's own feet, and a
 * walk stops gracefully at a foot plant with the feet together. */
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <stdint.h>
#include <string.h>
#include <cmocka.h>

#include "core/step/ctl_modes.h"
#include "rig.h"

static void
commit_mode(struct gp_config *c)
{
	c->cancel_mode = CFG_CANCEL_COMMIT;
}

static void
time_mode(struct gp_config *c)
{
	c->cancel_mode = CFG_CANCEL_TIME;
}

/* Hold still n frames, then snap both hands back home in one frame ("moving back counts
 * at any speed"), and run until the clip is over; returns whether it was cancelled. */
static int
snap_back_after(struct rig *r, int n, float home[2][3])
{
	int backward = 0;

	run(r, n);
	memcpy(r->g[0].pos, home[0], sizeof(home[0]));
	memcpy(r->g[1].pos, home[1], sizeof(home[1]));
	for (int i = 0; i < 600 && r->v.family == CTL_MOTION; i++) {
		run(r, 1);
		backward |= r->v.playback == PLAY_BACKWARD;
	}
	assert_int_not_equal(r->v.family, CTL_MOTION);
	return backward;
}

/* The commit points the default clips give: a step commits when its weight is on the
 * leading foot (after 0.4 s, which the paper's 0.3 s window would not reach), the jump
 * at take-off (after its crouch), the duck, whose feet never leave the floor, for the
 * first half of its length (behaviour.md §4.3, revised 2026-12-25). */
static void
test_commit_points(void **state)
{
	static const struct { float d[3]; const char *name; double lo, hi; } c[] = {
		{ { 1.0f, 0.0f, 0.0f }, "step_right", 0.45, 0.9 },
		{ { -1.0f, 0.0f, 0.0f }, "step_left", 0.45, 0.9 },
		{ { 0.0f, 0.0f, -1.0f }, "step_back", 0.45, 0.9 },
		{ { 0.0f, 1.0f, 0.0f }, "jump", 0.45, 0.9 },
		{ { 0.0f, -1.0f, 0.0f }, "duck", 0.5, 1.0 },
	};

	(void)state;
	for (size_t i = 0; i < sizeof(c) / sizeof(c[0]); i++) {
		struct rig *r = rig_new(commit_mode);
		double left;

		run(r, 5);
		engage(r, c[i].d[0], c[i].d[1], c[i].d[2]);
		push_to_clip(r, c[i].d[0], c[i].d[1], c[i].d[2]);
		assert_string_equal(r->v.motion_name, c[i].name);
		left = r->v.cancel_left + r->v.motion_time;
		if (!(left > c[i].lo && left < c[i].hi))
			fail_msg("%s: commit point %.3f s, expected %.2f..%.2f", c[i].name, left,
			    c[i].lo, c[i].hi);
		rig_free(r);
	}
}

/* The same gesture, hands snapped back 0.35 s after the trigger: the paper's window has
 * closed and the step is taken; with commit points it is cancelled and the character
 * stands where it stood. */
static void
test_step_cancel_late(void **state)
{
	(void)state;
	for (int mode = 0; mode < 2; mode++) {
		struct rig *r = rig_new(mode ? commit_mode : time_mode);
		float home[2][3];
		int cancelled;

		run(r, 5);
		memcpy(home[0], r->g[0].pos, sizeof(home[0]));
		memcpy(home[1], r->g[1].pos, sizeof(home[1]));
		engage(r, 1.0f, 0.0f, 0.0f);
		push_to_clip(r, 1.0f, 0.0f, 0.0f);
		assert_string_equal(r->v.motion_name, "step_right");
		cancelled = snap_back_after(r, 21, home);
		assert_int_equal(cancelled, mode);
		run(r, 90);
		if (mode)
			assert_true(fabsf(r->v.root[0]) < 0.02f);
		else
			assert_true(r->v.root[0] > 0.25f);
		rig_free(r);
	}
}

/* Past the commit point even commit mode plays the clip out. */
static void
test_step_after_commit(void **state)
{
	struct rig *r = rig_new(commit_mode);
	float home[2][3];

	(void)state;
	run(r, 5);
	memcpy(home[0], r->g[0].pos, sizeof(home[0]));
	memcpy(home[1], r->g[1].pos, sizeof(home[1]));
	engage(r, 1.0f, 0.0f, 0.0f);
	push_to_clip(r, 1.0f, 0.0f, 0.0f);
	assert_int_equal(snap_back_after(r, 48, home), 0);
	run(r, 90);
	assert_true(r->v.root[0] > 0.25f);
	rig_free(r);
}

/* A jump whose hands come back during its crouch never leaves the ground. */
static void
test_jump_cancel_before_takeoff(void **state)
{
	struct rig *r = rig_new(commit_mode);
	float home[2][3], y_rest;
	int j = 0;

	(void)state;
	run(r, 5);
	y_rest = r->v.root[1];
	memcpy(home[0], r->g[0].pos, sizeof(home[0]));
	memcpy(home[1], r->g[1].pos, sizeof(home[1]));
	engage(r, 0.0f, 1.0f, 0.0f);
	push_to_clip(r, 0.0f, 1.0f, 0.0f);
	assert_string_equal(r->v.motion_name, "jump");
	run(r, 20);
	memcpy(r->g[0].pos, home[0], sizeof(home[0]));
	memcpy(r->g[1].pos, home[1], sizeof(home[1]));
	for (; j < 600 && r->v.family == CTL_MOTION; j++) {
		run(r, 1);
		assert_true(r->v.root[1] < y_rest + 0.08f);
	}
	assert_int_equal(r->v.family, CTL_POSITION);
	rig_free(r);
}

/* A jump cancelled late in its crouch, when the pelvis moves fastest up, the hands
 * brought home over 0.1 s: the reversal eases (motion.reverse_time), the trunk's and the
 * legs' vertical velocities never flip sign between two frames, and the pelvis's changes
 * by far less than the instant reversal's 2 x 1.9 m/s.  (The arms are left out: the clip
 * itself swings them through a turn within a frame at the bottom of its crouch.) */
static void
test_jump_reversal_eases(void **state)
{
	static const char *const names[] = { "Hips", "Spine", "Neck", "Head", "LeftUpLeg",
		"LeftLeg", "LeftFoot", "LeftToeBase", "RightUpLeg", "RightLeg", "RightFoot",
		"RightToeBase" };
	enum { NJ = sizeof(names) / sizeof(names[0]) };
	struct rig *r = rig_new(commit_mode);
	float home[2][3], step[2][3], prev[NJ], v0[NJ], dv_max = 0.0f, dv_t = 0.0f;
	int jn[NJ], f = 0, have = 0, flips = 0, back = 0;

	(void)state;
	for (int k = 0; k < NJ; k++)
		jn[k] = joint(r, names[k]);
	run(r, 5);
	memcpy(home[0], r->g[0].pos, sizeof(home[0]));
	memcpy(home[1], r->g[1].pos, sizeof(home[1]));
	engage(r, 0.0f, 1.0f, 0.0f);
	push_to_clip(r, 0.0f, 1.0f, 0.0f);
	assert_string_equal(r->v.motion_name, "jump");
	while (r->v.cancel_left > 7.5 * DT)
		run(r, 1);
	for (int h = 0; h < 2; h++)
		for (int a = 0; a < 3; a++)
			step[h][a] = (home[h][a] - r->g[h].pos[a]) / 6.0f;
	for (; f < 600 && r->v.family == CTL_MOTION; f++) {
		if (f < 6)
			for (int h = 0; h < 2; h++)
				for (int a = 0; a < 3; a++)
					r->g[h].pos[a] += step[h][a];
		for (int k = 0; k < NJ; k++)
			prev[k] = r->pose.wpos[jn[k]][1];
		run(r, 1);
		back |= r->v.playback == PLAY_BACKWARD;
		for (int k = 0; k < NJ; k++) {
			float v = (r->pose.wpos[jn[k]][1] - prev[k]) / (float)DT;

			/* a sign flip between two frames, both faster than 0.3 m/s */
			if (have && ((v0[k] > 0.3f && v < -0.3f) || (v0[k] < -0.3f && v > 0.3f)))
				flips++;
			if (have && k == 0 && fabsf(v - v0[k]) > dv_max) {
				dv_max = fabsf(v - v0[k]);
				dv_t = r->v.motion_time;
			}
			v0[k] = v;
		}
		have = 1;
	}
	assert_int_equal(r->v.family, CTL_POSITION);
	assert_true(back);
	assert_int_equal(flips, 0);
	if (!(dv_max < 0.8f))
		fail_msg("pelvis velocity changes by %.2f m/s in a frame at %.3f s", dv_max, dv_t);
	rig_free(r);
}

/* The duck, whose feet never leave the floor, can be cancelled (behaviour.md §4.3,
 * revised 2026-12-25): hands back up 0.4 s into it, it plays backward and the character
 * stands where it stood; in time mode the paper's 0.1 s window has closed by then. */
static void
test_duck_cancel(void **state)
{
	(void)state;
	for (int mode = 0; mode < 2; mode++) {
		struct rig *r = rig_new(mode ? commit_mode : time_mode);
		float home[2][3], y0;
		int cancelled;

		run(r, 5);
		y0 = r->v.root[1];
		memcpy(home[0], r->g[0].pos, sizeof(home[0]));
		memcpy(home[1], r->g[1].pos, sizeof(home[1]));
		engage(r, 0.0f, -1.0f, 0.0f);
		push_to_clip(r, 0.0f, -1.0f, 0.0f);
		assert_string_equal(r->v.motion_name, "duck");
		cancelled = snap_back_after(r, 24, home);
		assert_int_equal(cancelled, mode);
		run(r, 60);
		assert_true(fabsf(r->v.root[1] - y0) < 0.02f);
		rig_free(r);
	}
}

/* Hands coming back while walking: the walk never plays backward, ends at the next foot
 * plant (within a cycle), and the feet end side by side at the rest stance's width. */
static void
test_walk_graceful_stop(void **state)
{
	struct rig *r = rig_new(commit_mode);
	float home[2][3];
	int frames = 0, l, rt;

	(void)state;
	run(r, 5);
	memcpy(home[0], r->g[0].pos, sizeof(home[0]));
	memcpy(home[1], r->g[1].pos, sizeof(home[1]));
	l = joint(r, "LeftFoot");
	rt = joint(r, "RightFoot");
	engage(r, 0.0f, 0.0f, 1.0f);
	push_to_clip(r, 0.0f, 0.0f, 1.0f);
	assert_string_equal(r->v.motion_name, "walk");
	run(r, 150);
	memcpy(r->g[0].pos, home[0], sizeof(home[0]));
	memcpy(r->g[1].pos, home[1], sizeof(home[1]));
	for (; frames < 600 && r->v.family == CTL_MOTION; frames++) {
		run(r, 1);
		assert_int_not_equal(r->v.playback, PLAY_BACKWARD);
	}
	assert_int_equal(r->v.family, CTL_POSITION);
	/* the next plant that leaves a blend time: at most half a cycle and a blend away */
	assert_true(frames <= 45);
	run(r, 90);
	{
		const float *a = r->pose.wpos[l], *b = r->pose.wpos[rt];
		float dx = a[0] - b[0], dz = a[2] - b[2], side = sqrtf(dx * dx + dz * dz);

		assert_true(side > 0.15f && side < 0.21f);
		assert_true(fabsf(a[1] - b[1]) < 0.005f);
	}
	assert_true(r->v.root[2] > 1.0f);
	rig_free(r);
}

/* ctl_play's window and stop point (the parts the step uses). */
static void
test_play_window_stop(void **state)
{
	struct cfg_motion m;
	struct ctl_play p;
	double dt = 1.0 / 60;
	int ev;

	(void)state;
	memset(&m, 0, sizeof(m));
	m.cancel = 0.1f;
	ctl_play_start(&p, 1.0);
	p.window = 0.5;
	for (int i = 0; i < 24; i++)
		assert_int_equal(ctl_play_step(&p, &m, dt, 1, 0, 0.2), PLAY_EV_NONE);
	assert_true(ctl_play_cancel_left(&p, &m) > 0.09);
	assert_int_equal(ctl_play_step(&p, &m, dt, 1, 1, 0.2), PLAY_EV_CANCEL);
	/* window 0: never cancellable */
	ctl_play_start(&p, 1.0);
	p.window = 0.0;
	assert_true(ctl_play_cancel_left(&p, &m) == 0.0);
	assert_int_equal(ctl_play_step(&p, &m, dt, 1, 1, 0.2), PLAY_EV_NONE);
	/* a stop point ends the clip there, condition or not */
	m.cyclic = 1;
	ctl_play_start(&p, 1.0);
	p.stop = 0.45;
	for (ev = 0; ev == PLAY_EV_NONE;)
		ev = ctl_play_step(&p, &m, dt, 1, 0, 0.2);
	assert_int_equal(ev, PLAY_EV_DONE);
	assert_true(p.time == 0.45);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_commit_points),
		cmocka_unit_test(test_step_cancel_late),
		cmocka_unit_test(test_step_after_commit),
		cmocka_unit_test(test_jump_cancel_before_takeoff),
		cmocka_unit_test(test_jump_reversal_eases),
		cmocka_unit_test(test_duck_cancel),
		cmocka_unit_test(test_walk_graceful_stop),
		cmocka_unit_test(test_play_window_stop),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
