/* SPDX-License-Identifier: MIT */
/* test_gamepad.c - the twin-stick glove's mapping (src/input/gamepad_source.c, pad_*):
 * stick and trigger values to hand positions in the workspace boxes, dead zones, the
 * buttons as finger switches, remapped codes, what a frame without change gives, and
 * mapping keys that name no evdev code.  No device: events are fed by hand. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "input/gamepad_source.h"

static void
ev(struct pad_state *p, int type, int code, int value)
{
	struct input_event e;

	memset(&e, 0, sizeof(e));
	e.type = (unsigned short)type;
	e.code = (unsigned short)code;
	e.value = value;
	pad_event(p, &e);
}

static void
setup(struct pad_state *p, struct gp_config *c)
{
	struct gp_error err;

	config_defaults(c);
	assert_int_equal(pad_state_init(p, c, &err), GP_OK);
}

static void
near(float got, float want)
{
	if (fabsf(got - want) > 1e-5f)
		fail_msg("got %.7f, want %.7f", (double)got, (double)want);
}

/* A fresh state: each hand's first sample is the centre of its box, nothing bent. */
static void
test_rest_is_centre(void **state)
{
	struct gp_config c;
	struct pad_state p;
	struct glove_sample s;

	(void)state;
	setup(&p, &c);
	p.dirty[0] = p.dirty[1] = 1;
	for (int side = 0; side < 2; side++) {
		assert_int_equal(pad_hand(&p, side, 1.0, &s), 1);
		assert_int_equal(s.side, side);
		assert_true(s.flags & GLOVE_TRACKED);
		near(s.pos[0], 0.0f);
		near(s.pos[1], 0.05f);
		near(s.pos[2], -0.65f);
		for (int f = 0; f < 5; f++)
			near(s.bend[f], 0.0f);
	}
	/* nothing changed since: no new sample */
	assert_int_equal(pad_hand(&p, 0, 1.1, &s), 0);
	assert_int_equal(pad_hand(&p, 2, 1.1, &s), 0);
}

/* Full throw spans the box: stick right/up, trigger pulled to the front; evdev's y grows
 * downwards, so a stick pushed up (negative) raises the hand. */
static void
test_throw_spans_box(void **state)
{
	struct gp_config c;
	struct pad_state p;
	struct glove_sample s;

	(void)state;
	setup(&p, &c);
	ev(&p, EV_ABS, ABS_X, 32767);
	ev(&p, EV_ABS, ABS_Y, -32768);
	ev(&p, EV_ABS, ABS_Z, 255);
	ev(&p, EV_SYN, SYN_REPORT, 0);
	assert_int_equal(pad_hand(&p, 0, 2.0, &s), 1);
	near(s.pos[0], 0.20f);
	near(s.pos[1], 0.25f);
	near(s.pos[2], -0.45f);
	/* the right hand saw none of it */
	assert_int_equal(pad_hand(&p, 1, 2.0, &s), 0);
	/* half left, half pulled */
	ev(&p, EV_ABS, ABS_X, -16384);
	ev(&p, EV_ABS, ABS_Y, 0);
	ev(&p, EV_ABS, ABS_Z, 0);
	assert_int_equal(pad_hand(&p, 0, 2.1, &s), 1);
	assert_true(fabsf(s.pos[0] + 0.10f) < 1e-3f);
	near(s.pos[1], 0.05f);
	near(s.pos[2], -0.65f);
	/* beyond the device's range: clamped to the box */
	ev(&p, EV_ABS, ABS_X, 90000);
	assert_int_equal(pad_hand(&p, 0, 2.2, &s), 1);
	near(s.pos[0], 0.20f);
}

/* Inside the dead zone (flat) the stick is exactly centred; past it the deflection starts
 * from 0 again, so it never jumps. */
static void
test_dead_zone(void **state)
{
	struct gp_config c;
	struct pad_state p;
	struct glove_sample s;

	(void)state;
	setup(&p, &c);
	p.axis[1][0].min = -100, p.axis[1][0].max = 100, p.axis[1][0].flat = 10;
	ev(&p, EV_ABS, ABS_RX, 9);
	assert_int_equal(pad_hand(&p, 1, 0.0, &s), 1);
	near(s.pos[0], 0.0f);
	ev(&p, EV_ABS, ABS_RX, 11);
	assert_int_equal(pad_hand(&p, 1, 0.0, &s), 1);
	assert_true(s.pos[0] > 0.0f && s.pos[0] < 0.2f * 2.0f / 90.0f + 1e-6f);
	ev(&p, EV_ABS, ABS_RX, 100);
	assert_int_equal(pad_hand(&p, 1, 0.0, &s), 1);
	near(s.pos[0], 0.20f);
	/* an axis whose range is empty (a control the device lacks) stays centred */
	p.axis[1][1].min = p.axis[1][1].max = 0;
	ev(&p, EV_ABS, ABS_RY, 5);
	assert_int_equal(pad_hand(&p, 1, 0.0, &s), 1);
	near(s.pos[1], 0.05f);
}

/* The shoulder buttons bend the index, the stick clicks the thumb; autorepeat (value 2)
 * changes nothing. */
static void
test_buttons(void **state)
{
	struct gp_config c;
	struct pad_state p;
	struct glove_sample s;

	(void)state;
	setup(&p, &c);
	ev(&p, EV_KEY, BTN_TL, 1);
	ev(&p, EV_KEY, BTN_THUMBR, 1);
	assert_int_equal(pad_hand(&p, 0, 0.0, &s), 1);
	near(s.bend[1], 1.0f);
	near(s.bend[0], 0.0f);
	assert_int_equal(pad_hand(&p, 1, 0.0, &s), 1);
	near(s.bend[0], 1.0f);
	near(s.bend[1], 0.0f);
	ev(&p, EV_KEY, BTN_TL, 2);
	assert_int_equal(pad_hand(&p, 0, 0.0, &s), 0);
	ev(&p, EV_KEY, BTN_TL, 0);
	assert_int_equal(pad_hand(&p, 0, 0.0, &s), 1);
	near(s.bend[1], 0.0f);
	/* another key changes nothing */
	ev(&p, EV_KEY, BTN_SOUTH, 1);
	assert_int_equal(pad_hand(&p, 0, 0.0, &s), 0);
	assert_int_equal(pad_hand(&p, 1, 0.0, &s), 0);
}

/* The gamepad.* keys move the controls; a name that is no code of the right kind is an
 * error naming the key. */
static void
test_mapping_keys(void **state)
{
	struct gp_config c;
	struct pad_state p;
	struct glove_sample s;
	struct gp_error err;

	(void)state;
	config_defaults(&c);
	snprintf(c.pad_code[0][0], sizeof(c.pad_code[0][0]), "ABS_HAT0X");
	snprintf(c.pad_code[1][3], sizeof(c.pad_code[1][3]), "BTN_SOUTH");
	assert_int_equal(pad_state_init(&p, &c, &err), GP_OK);
	p.axis[0][0].min = -1, p.axis[0][0].max = 1;
	ev(&p, EV_ABS, ABS_X, 32767);
	assert_int_equal(pad_hand(&p, 0, 0.0, &s), 0);
	ev(&p, EV_ABS, ABS_HAT0X, -1);
	assert_int_equal(pad_hand(&p, 0, 0.0, &s), 1);
	near(s.pos[0], -0.20f);
	ev(&p, EV_KEY, BTN_SOUTH, 1);
	assert_int_equal(pad_hand(&p, 1, 0.0, &s), 1);
	near(s.bend[1], 1.0f);

	config_defaults(&c);
	snprintf(c.pad_code[1][2], sizeof(c.pad_code[1][2]), "BTN_TL");
	assert_int_equal(pad_state_init(&p, &c, &err), GP_EINVAL);
	assert_non_null(strstr(err.msg, "gamepad.right.z: 'BTN_TL' is no evdev axis code"));
	config_defaults(&c);
	snprintf(c.pad_code[0][4], sizeof(c.pad_code[0][4]), "ABS_X");
	assert_int_equal(pad_state_init(&p, &c, &err), GP_EINVAL);
	assert_non_null(strstr(err.msg, "gamepad.left.thumb: 'ABS_X' is no evdev button code"));
	config_defaults(&c);
	c.pad_code[0][1][0] = '\0';
	assert_int_equal(pad_state_init(&p, &c, &err), GP_EINVAL);
}

/* A workspace box moved by calibration moves the span. */
static void
test_box_follows_config(void **state)
{
	struct gp_config c;
	struct pad_state p;
	struct glove_sample s;
	struct gp_error err;

	(void)state;
	config_defaults(&c);
	c.workspace[1].min[0] = 1.0f, c.workspace[1].max[0] = 3.0f;
	assert_int_equal(pad_state_init(&p, &c, &err), GP_OK);
	ev(&p, EV_ABS, ABS_RX, -32768);
	assert_int_equal(pad_hand(&p, 1, 0.0, &s), 1);
	near(s.pos[0], 1.0f);
	ev(&p, EV_ABS, ABS_RX, 0);
	assert_int_equal(pad_hand(&p, 1, 0.0, &s), 1);
	assert_true(fabsf(s.pos[0] - 2.0f) < 1e-4f);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_rest_is_centre),
		cmocka_unit_test(test_throw_spans_box),
		cmocka_unit_test(test_dead_zone),
		cmocka_unit_test(test_buttons),
		cmocka_unit_test(test_mapping_keys),
		cmocka_unit_test(test_box_follows_config),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
