/* SPDX-License-Identifier: MIT */
/* test_ctl_gesture.c - the gesture rows' detector (src/core/step/ctl_gesture.c), driven
 * directly with hand modes and velocities, without a character. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "core/step/ctl_int.h"

#define DT (1.0f / 60.0f)

static struct ctl_model *m;
static struct ctl_state *s;
static int punch_r, punch_l, kick_r, kick_l;

static int
row(const char *name)
{
	for (int i = 0; i < m->cfg.nmotions; i++)
		if (strcmp(m->cfg.motion[i].name, name) == 0)
			return i;
	fail_msg("no row %s", name);
	return -1;
}

/* The built-in table; both gloves tracked and still in `mode`, every row armed. */
static int
setup(void **state)
{
	(void)state;
	m = calloc(1, sizeof(*m));
	s = calloc(1, sizeof(*s));
	assert_non_null(m);
	assert_non_null(s);
	config_defaults(&m->cfg);
	punch_r = row("punch_right");
	punch_l = row("punch_left");
	kick_r = row("kick_right");
	kick_l = row("kick_left");
	for (int i = 0; i < m->cfg.nmotions; i++)
		s->armed[i] = !(ctl_motion_margin(&m->cfg.motion[i], m->rest_waist) > 0.0f);
	for (int h = 0; h < 2; h++) {
		s->tracked[h] = 1;
		s->mode[h] = HAND_LEG;
	}
	return 0;
}

static int
teardown(void **state)
{
	(void)state;
	free(m);
	free(s);
	return 0;
}

static void
hand(int h, int mode, float vx, float vy, float vz)
{
	s->mode[h] = mode;
	s->vel[h].v[0] = vx;
	s->vel[h].v[1] = vy;
	s->vel[h].v[2] = vz;
}

/* Frames until a row fires (at most n), or -1; *which gets the row. */
static int
frames_to_fire(int n, int allowed, int *which)
{
	for (int f = 1; f <= n; f++) {
		int r = ctl_gesture_step(m, s, DT, allowed);

		if (r >= 0) {
			*which = r;
			return f;
		}
	}
	*which = -1;
	return -1;
}

/* Which hand drives which limb, and the speed along the row's direction. */
static void
test_speed(void **state)
{
	struct cfg_motion side = m->cfg.motion[kick_l];

	(void)state;
	/* the waist never satisfies a gesture row, so every one starts armed */
	assert_true(ctl_motion_margin(&m->cfg.motion[punch_r], (float[3]){ 0, 0, 9 }) < 0.0f);
	assert_int_equal(s->armed[punch_r], 1);
	hand(1, HAND_ARM, 0.1f, 0.0f, 2.0f);
	assert_float_equal(ctl_gesture_speed(s, &m->cfg.motion[punch_r]), 2.0, 1e-6);
	assert_float_equal(ctl_gesture_speed(s, &m->cfg.motion[kick_r]), -1.0, 1e-6);
	assert_float_equal(ctl_gesture_speed(s, &m->cfg.motion[punch_l]), -1.0, 1e-6);
	hand(1, HAND_LEG, 0.0f, 0.0f, 2.0f);
	assert_float_equal(ctl_gesture_speed(s, &m->cfg.motion[kick_r]), 2.0, 1e-6);
	assert_float_equal(ctl_gesture_speed(s, &m->cfg.motion[punch_r]), -1.0, 1e-6);
	/* backwards is a negative speed forward */
	hand(1, HAND_LEG, 0.0f, 0.0f, -2.0f);
	assert_float_equal(ctl_gesture_speed(s, &m->cfg.motion[kick_r]), -2.0, 1e-6);
	/* sync: the right hand drives its arm and the left leg, sideways mirrored */
	hand(1, HAND_SYNC, 1.0f, 0.0f, 2.0f);
	assert_float_equal(ctl_gesture_speed(s, &m->cfg.motion[punch_r]), 2.0, 1e-6);
	assert_float_equal(ctl_gesture_speed(s, &m->cfg.motion[kick_l]), 2.0, 1e-6);
	side.axis = 0;
	side.sign = 1;  /* left_foot right */
	hand(0, HAND_ARM, 0.0f, 0.0f, 0.0f);
	assert_float_equal(ctl_gesture_speed(s, &side), -1.0, 1e-6);
	/* the left hand in leg mode drives the left leg too: the faster hand counts */
	hand(0, HAND_LEG, 0.5f, 0.0f, 3.0f);
	assert_float_equal(ctl_gesture_speed(s, &side), 0.5, 1e-6);
	assert_float_equal(ctl_gesture_speed(s, &m->cfg.motion[kick_l]), 3.0, 1e-6);
	/* a lost hand drives nothing */
	s->tracked[0] = s->tracked[1] = 0;
	assert_float_equal(ctl_gesture_speed(s, &m->cfg.motion[punch_r]), -1.0, 1e-6);
}

/* A thrust fires after motion.gesture_time (three frames at 60 Hz), once; a slower one
 * never does; the row re-arms when the hand has slowed to half the speed. */
static void
test_fire_once(void **state)
{
	int which;

	(void)state;
	hand(1, HAND_ARM, 0.0f, 0.0f, 1.45f);
	assert_int_equal(frames_to_fire(120, 1, &which), -1);
	hand(1, HAND_ARM, 0.0f, 0.0f, 2.0f);
	assert_int_equal(frames_to_fire(10, 1, &which), 3);
	assert_int_equal(which, punch_r);
	assert_float_equal(s->gest.speed, 2.0, 1e-6);
	assert_int_equal(s->armed[punch_r], 0);
	/* held out, or slowing but above half: nothing more */
	assert_int_equal(frames_to_fire(60, 1, &which), -1);
	hand(1, HAND_ARM, 0.0f, 0.0f, 0.8f);
	assert_int_equal(frames_to_fire(5, 1, &which), -1);
	assert_int_equal(s->armed[punch_r], 0);
	/* slowed to below 0.75 m/s: armed; the next thrust fires again */
	hand(1, HAND_ARM, 0.0f, 0.0f, 0.7f);
	assert_int_equal(frames_to_fire(1, 1, &which), -1);
	assert_int_equal(s->armed[punch_r], 1);
	hand(1, HAND_ARM, 0.0f, 0.0f, 1.6f);
	assert_int_equal(frames_to_fire(10, 1, &which), 3);
	assert_int_equal(which, punch_r);
	/* a speed broken by one slow frame starts its time again */
	hand(1, HAND_ARM, 0.0f, 0.0f, 0.0f);
	frames_to_fire(1, 1, &which);
	hand(1, HAND_ARM, 0.0f, 0.0f, 2.0f);
	assert_int_equal(frames_to_fire(2, 1, &which), -1);
	hand(1, HAND_ARM, 0.0f, 0.0f, 1.0f);
	assert_int_equal(frames_to_fire(1, 1, &which), -1);
	hand(1, HAND_ARM, 0.0f, 0.0f, 2.0f);
	assert_int_equal(frames_to_fire(10, 1, &which), 3);
}

/* Only in position control (allowed) and never while both hands move together; a thrust
 * under way when it becomes allowed counts from then. */
static void
test_not_allowed(void **state)
{
	int which;

	(void)state;
	hand(0, HAND_LEG, 0.0f, 0.0f, 2.0f);
	assert_int_equal(frames_to_fire(30, 0, &which), -1);
	s->together = 1;
	assert_int_equal(frames_to_fire(30, 1, &which), -1);
	s->together = 0;
	assert_int_equal(frames_to_fire(10, 1, &which), 3);
	assert_int_equal(which, kick_l);
	/* the other rows stay armed */
	assert_int_equal(s->armed[kick_r], 1);
	assert_int_equal(s->armed[punch_l], 1);
}

/* Several rows at once: the largest margin wins; a tie goes to table order; one thrust
 * spends every row it satisfied. */
static void
test_choice(void **state)
{
	int which;

	(void)state;
	hand(1, HAND_SYNC, 0.0f, 0.0f, 2.0f);
	assert_int_equal(frames_to_fire(10, 1, &which), 3);
	assert_int_equal(which, punch_r);  /* listed before kick_left */
	assert_int_equal(s->armed[punch_r], 0);
	assert_int_equal(s->armed[kick_l], 0);
	hand(1, HAND_SYNC, 0.0f, 0.0f, 0.0f);
	frames_to_fire(1, 1, &which);
	m->cfg.motion[kick_l].value = 1.2f;  /* now the kick is further above its speed */
	hand(1, HAND_SYNC, 0.0f, 0.0f, 2.0f);
	assert_int_equal(frames_to_fire(10, 1, &which), 3);
	assert_int_equal(which, kick_l);
	/* two hands, two punches: the faster one */
	hand(0, HAND_ARM, 0.0f, 0.0f, 0.0f);
	hand(1, HAND_ARM, 0.0f, 0.0f, 0.0f);
	frames_to_fire(1, 1, &which);
	hand(0, HAND_ARM, 0.0f, 0.0f, 2.5f);
	hand(1, HAND_ARM, 0.0f, 0.0f, 2.0f);
	assert_int_equal(frames_to_fire(10, 1, &which), 3);
	assert_int_equal(which, punch_l);
	assert_int_equal(s->armed[punch_r], 0);
}

/* Other directions: a row for an upward thrust of the left hand ignores a forward one. */
static void
test_direction(void **state)
{
	struct cfg_motion *up = &m->cfg.motion[punch_l];
	int which;

	(void)state;
	up->axis = 1;
	up->sign = 1;
	hand(0, HAND_ARM, 0.0f, 0.0f, 3.0f);
	assert_int_equal(frames_to_fire(30, 1, &which), -1);
	hand(0, HAND_ARM, 0.0f, -3.0f, 0.0f);
	assert_int_equal(frames_to_fire(30, 1, &which), -1);
	hand(0, HAND_ARM, 0.0f, 3.0f, 0.0f);
	assert_int_equal(frames_to_fire(10, 1, &which), 3);
	assert_int_equal(which, punch_l);
	/* motion.gesture_time = 0: the first fast frame */
	hand(0, HAND_ARM, 0.0f, 0.0f, 0.0f);
	frames_to_fire(1, 1, &which);
	m->cfg.gesture_time = 0.0f;
	hand(0, HAND_ARM, 0.0f, 3.0f, 0.0f);
	assert_int_equal(frames_to_fire(10, 1, &which), 1);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test_setup_teardown(test_speed, setup, teardown),
		cmocka_unit_test_setup_teardown(test_fire_once, setup, teardown),
		cmocka_unit_test_setup_teardown(test_not_allowed, setup, teardown),
		cmocka_unit_test_setup_teardown(test_choice, setup, teardown),
		cmocka_unit_test_setup_teardown(test_direction, setup, teardown),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
