/* SPDX-License-Identifier: MIT */
/* test_virtual.c - the keyboard/mouse glove (src/input/virtual.c): start at the workspace
 * centres, speed-limited movement toward key targets, selection, fingers, limits, the
 * thrust (fast enough for the default gesture rows) and the orientation keys. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "input/virtual.h"

static struct glove_sample last[2];
static int emitted;

static void
grab(void *ctx, const struct glove_sample *s, const char *raw)
{
	(void)ctx, (void)raw;
	last[s->side] = *s;
	emitted++;
}

static void
cfg_boxes(struct gp_config *c)
{
	memset(c, 0, sizeof *c);
	for (int i = 0; i < 2; i++)
		for (int k = 0; k < 3; k++) {
			c->workspace[i].min[k] = (i ? 0.0f : -0.4f) + (k == 1 ? 0.8f : 0.0f);
			c->workspace[i].max[k] = c->workspace[i].min[k] + 0.4f;
		}
}

static void
test_centre_and_move(void **state)
{
	struct gp_config c;
	struct virtual_glove *v;
	struct glove_source *src;

	(void)state;
	cfg_boxes(&c);
	v = virtual_new(&c);
	assert_non_null(v);
	src = virtual_source(v);
	assert_string_equal(src->kind, "virtual");
	emitted = 0;
	assert_int_equal(src->poll(src, 0.0, grab, NULL), 2);
	assert_true(fabsf(last[0].pos[0] + 0.2f) < 1e-6f);  /* left workspace centre */
	assert_true(fabsf(last[1].pos[1] - 1.0f) < 1e-6f);
	assert_int_equal(last[0].flags, GLOVE_TRACKED);
	assert_int_equal(src->poll(src, 0.001, grab, NULL), 0); /* at most 60 Hz */
	virtual_nudge(v, 0, VIRTUAL_STEP);                       /* left hand, +x */
	src->poll(src, 0.05, grab, NULL);
	/* 50 ms at the speed limit: 2.5 cm of the 5 cm step */
	assert_true(fabsf(last[0].pos[0] - (-0.2f + VIRTUAL_SPEED * 0.05f)) < 1e-5f);
	assert_true(fabsf(last[1].pos[0] - 0.2f) < 1e-6f);      /* right hand did not move */
	src->poll(src, 0.5, grab, NULL);
	assert_true(fabsf(last[0].pos[0] - (-0.15f)) < 1e-5f);   /* arrived, no overshoot */
	virtual_free(v);
}

static void
test_select_fingers_limits(void **state)
{
	struct gp_config c;
	struct virtual_glove *v;
	struct glove_source *src;

	(void)state;
	cfg_boxes(&c);
	v = virtual_new(&c);
	src = virtual_source(v);
	src->poll(src, 0.0, grab, NULL);
	assert_int_equal(virtual_selected(v), VIRTUAL_LEFT);
	virtual_select_next(v);
	virtual_select_next(v);
	assert_int_equal(virtual_selected(v), VIRTUAL_BOTH);
	virtual_finger_toggle(v, FINGER_INDEX);
	virtual_finger_toggle(v, 99);             /* ignored */
	for (int i = 0; i < 40; i++)
		virtual_nudge(v, 2, VIRTUAL_STEP);   /* far forward: held at 1.5 half-sizes */
	src->poll(src, 2.0, grab, NULL);
	/* a single late poll moves at most 0.1 s worth (no jump after a stall) */
	assert_true(fabsf(last[0].bend[FINGER_INDEX] - 0.5f) < 1e-5f);
	for (int i = 1; i <= 120; i++)
		src->poll(src, 2.0 + i / 60.0, grab, NULL);
	assert_true(fabsf(last[0].bend[FINGER_INDEX] - 1.0f) < 1e-6f);
	assert_true(fabsf(last[1].bend[FINGER_INDEX] - 1.0f) < 1e-6f);
	assert_true(fabsf(last[0].pos[2] - (-0.2f + 0.3f)) < 1e-5f);
	assert_true(fabsf(last[1].pos[2] - (0.2f + 0.3f)) < 1e-5f);
	virtual_centre(v);
	src->poll(src, 4.1, grab, NULL);
	assert_true(fabsf(last[0].pos[2] + 0.2f) < 1e-6f);
	assert_true(last[0].bend[FINGER_INDEX] == 0.0f);
	virtual_free(v);
}

/* A thrust goes out faster than the default gesture rows' 1.5 m/s for at least three 60 Hz
 * frames, then comes back slowly to where the hand was; other axes do not move. */
static void
test_thrust(void **state)
{
	struct gp_config c;
	struct virtual_glove *v;
	struct glove_source *src;
	float z0, prev, peak = 0.0f;
	int fast = 0, fast_back = 0;

	(void)state;
	cfg_boxes(&c);
	v = virtual_new(&c);
	src = virtual_source(v);
	virtual_select_next(v); /* the right hand */
	src->poll(src, 0.0, grab, NULL);
	z0 = prev = last[1].pos[2];
	virtual_thrust(v);
	for (int i = 1; i <= 90; i++) {
		float vz;

		src->poll(src, i / 60.0, grab, NULL);
		vz = (last[1].pos[2] - prev) * 60.0f;
		fast += vz > 1.5f;
		fast_back += vz < -1.5f;
		if (last[1].pos[2] - z0 > peak)
			peak = last[1].pos[2] - z0;
		prev = last[1].pos[2];
		assert_true(fabsf(last[0].pos[2] + 0.2f) < 1e-6f); /* the left hand stays */
		assert_true(fabsf(last[1].pos[0] - 0.2f) < 1e-6f);
	}
	print_message("thrust: %d frames above 1.5 m/s, peak %.3f m\n", fast, peak);
	assert_true(fast >= 3);
	assert_int_equal(fast_back, 0);
	assert_true(fabsf(peak - VIRTUAL_THRUST) < 1e-5f);
	assert_true(fabsf(last[1].pos[2] - z0) < 1e-6f); /* back where it was */
	virtual_free(v);
}

/* Orientation keys turn toward their targets at a bounded speed, within limits, and the
 * centre key zeroes them. */
static void
test_turn(void **state)
{
	struct gp_config c;
	struct virtual_glove *v;
	struct glove_source *src;

	(void)state;
	cfg_boxes(&c);
	v = virtual_new(&c);
	src = virtual_source(v);
	src->poll(src, 0.0, grab, NULL);
	virtual_turn(v, 1, VIRTUAL_TURN_STEP);
	src->poll(src, 1.0 / 60.0, grab, NULL);
	/* one frame at the speed limit: 3 degrees of the 15 */
	assert_true(fabsf(last[0].ypr[1] - VIRTUAL_TURN_SPEED / 60.0f) < 1e-5f);
	assert_true(last[1].ypr[1] == 0.0f);
	for (int i = 0; i < 10; i++)
		virtual_turn(v, 1, VIRTUAL_TURN_STEP);
	virtual_turn(v, 2, -VIRTUAL_TURN_STEP);
	for (int i = 2; i <= 120; i++)
		src->poll(src, i / 60.0, grab, NULL);
	assert_true(fabsf(last[0].ypr[1] - 1.5707964f) < 1e-5f); /* pitch stops at 90 */
	assert_true(fabsf(last[0].ypr[2] + VIRTUAL_TURN_STEP) < 1e-5f);
	virtual_centre(v);
	src->poll(src, 2.1, grab, NULL);
	assert_true(last[0].ypr[1] == 0.0f && last[0].ypr[2] == 0.0f);
	virtual_free(v);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_centre_and_move),
		cmocka_unit_test(test_select_fingers_limits),
		cmocka_unit_test(test_thrust),
		cmocka_unit_test(test_turn),
	};

	return cmocka_run_group_tests_name("virtual", tests, NULL, NULL);
}
