/* SPDX-License-Identifier: MIT */
/* test_p5_pipe.c - the P5 pipeline and raw-line replay (src/input/p5_pipe.c): feature
 * tokens calibrate, report tokens give samples through decode, solve and filter, errors
 * name their column, and the two sides keep separate state. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "input/p5_pipe.h"

#define F9 "090403"
#define F6 "06ededb31d4f"
#define F12 "0c00ff01000c00adff0dffe5ffe4ff50001effcfffdc0066fff600a9ffefffa500cc000300d6" \
    "feeaffc1009b00c6ffb800d9000000000000000000000000"
/* the SDL fork's synthetic report: fingers 10..50, buttons A+C, slot 0 = LED 3 */
#define R1 "012947a8c853fff1939c7fc0000000000000000000000000"
#define R1B "012947a8c853fff1839c7fc0000000000000000000000000"

static int
replay(struct p5_replay *r, double t, int side, const char *s, struct p5_sample *o,
    struct gp_error *e)
{
	return p5_replay_raw(r, t, side, s, strlen(s), o, e);
}

static void
params(struct p5_pipe_param *par)
{
	struct p5_options o;

	p5_options_default(&o, NULL);
	*par = o.pipe;
}

static void
test_features_then_report(void **state)
{
	struct p5_pipe_param par;
	struct p5_replay r;
	struct p5_sample o;
	struct gp_error e;

	(void)state;
	params(&par);
	p5_replay_init(&r, &par);
	assert_int_equal(replay(&r, 0, GLOVE_R, F9 " " F12 "\t" F6, &o, &e), 0);
	assert_int_equal(r.pipe[GLOVE_R].fw_major, 4);
	assert_int_equal(r.pipe[GLOVE_R].fw_minor, 3);
	assert_true(r.pipe[GLOVE_R].calib.have_model);
	assert_float_equal(r.pipe[GLOVE_R].calib.sep, 0.20066, 1e-6);
	assert_false(r.pipe[GLOVE_L].calib.have_model);
	assert_int_equal(replay(&r, 0.025, GLOVE_R, R1, &o, &e), 1);
	assert_int_equal(o.s.side, GLOVE_R);
	assert_float_equal(o.s.t, 0.025, 1e-12);
	assert_int_equal(o.s.buttons, 5);
	assert_float_equal(o.bend_raw[0], 50 / 63.0, 1e-6);
	assert_float_equal(o.bend_raw[1], 10 / 63.0, 1e-6);
	assert_int_equal(o.pose.nused, 1);
	assert_int_equal(o.s.flags, GLOVE_ORI_LOST);
	assert_int_equal(o.seq, 1);
	/* one line may carry features and a report */
	assert_int_equal(replay(&r, 0.05, GLOVE_L, F12 " " F6 " " R1, &o, &e), 1);
	assert_int_equal(o.s.side, GLOVE_L);
	assert_int_equal(o.seq, 1);
}

static void
test_replay_equals_pipeline(void **state)
{
	struct p5_pipe_param par;
	struct p5_replay r;
	struct p5_pipe p;
	struct p5_sample a, b;
	uint8_t buf[64];
	size_t n;
	const char *lines[] = { R1, R1B, R1, R1B };

	(void)state;
	params(&par);
	p5_replay_init(&r, &par);
	p5_pipe_init(&p, &par);
	assert_int_equal(replay(&r, 0, GLOVE_L, F6, &a, NULL), 0);
	assert_int_equal(p5_hex_parse(F6, strlen(F6), buf, sizeof(buf), &n, NULL), GP_OK);
	assert_int_equal(p5_pipe_feature(&p, buf, n, NULL), GP_OK);
	for (int i = 0; i < 4; i++) {
		assert_int_equal(replay(&r, 0.025 * i, GLOVE_L, lines[i], &a, NULL), 1);
		assert_int_equal(p5_hex_parse(lines[i], 48, buf, sizeof(buf), &n, NULL), GP_OK);
		assert_int_equal(p5_pipe_report(&p, 0.025 * i, GLOVE_L, buf, n, &b, NULL), GP_OK);
		assert_memory_equal(&a.s, &b.s, sizeof(a.s));
	}
	/* the filter ran: the raw position jumped with R1B, the filtered one lags */
	assert_true(fabsf(a.s.pos[1] - a.pos_raw[1]) > 1e-4f ||
	    fabsf(a.s.pos[2] - a.pos_raw[2]) > 1e-4f);
}

static void
test_errors(void **state)
{
	struct p5_pipe_param par;
	struct p5_replay r;
	struct p5_sample o;
	struct gp_error e;

	(void)state;
	params(&par);
	p5_replay_init(&r, &par);
	assert_int_equal(replay(&r, 0, GLOVE_L, F9 " 0x0403", &o, &e), GP_EPARSE);
	assert_int_equal(e.col, 9);
	assert_int_equal(replay(&r, 0, GLOVE_L, F9 " 0203", &o, &e), GP_EPARSE);
	assert_int_equal(e.col, 8);
	assert_non_null(strstr(e.msg, "unknown report ID 2"));
	assert_int_equal(replay(&r, 0, GLOVE_L, "0129", &o, &e), GP_EPARSE);
	assert_non_null(strstr(e.msg, "24 bytes"));
	assert_int_equal(replay(&r, 0, GLOVE_L, "  ", &o, &e), GP_EPARSE);
	assert_int_equal(replay(&r, 0, GLOVE_L, "06ededb31d4", &o, &e), GP_EPARSE);
	assert_int_equal(replay(&r, 0, 2, R1, &o, &e), GP_EINVAL);
}

/* p5_options_default takes every p5.* key and the filter from the configuration. */
static void
test_options_from_config(void **state)
{
	static struct gp_config c;
	struct p5_options o;
	struct gp_error e;

	(void)state;
	config_defaults(&c);
	p5_options_default(&o, &c);
	assert_string_equal(o.left_path, "");
	assert_string_equal(o.right_path, "");
	assert_int_equal(o.mouse_mode, P5_MOUSE_OFF);
	assert_float_equal(o.rescan, 1.5, 1e-6);
	assert_float_equal(o.pipe.outlier_rel, P5_OUTLIER_REL, 1e-9);
	assert_int_equal(o.pipe.head_order, P5_HEADS_LOWER_FIRST);
	assert_float_equal(o.pipe.pos.beta, c.filter_beta, 1e-9);
	assert_null(o.on_side);
	assert_int_equal(config_parse_string(&c, "[p5.left]\npath = 1-1:1.1\n[p5.right]\n"
	    "path = 1-2.4:1.1\n[p5]\nmouse_mode = keep\nrescan = 4\noutlier = 0.3\n"
	    "head_order = upper_first\n[filter]\nbeta = 2\nmincutoff = 3\n", "t.conf", &e),
	    GP_OK);
	p5_options_default(&o, &c);
	assert_string_equal(o.left_path, "1-1:1.1");
	assert_string_equal(o.right_path, "1-2.4:1.1");
	assert_int_equal(o.mouse_mode, P5_MOUSE_KEEP);
	assert_float_equal(o.rescan, 4, 1e-6);
	assert_float_equal(o.pipe.outlier_rel, 0.3, 1e-6);
	assert_int_equal(o.pipe.head_order, P5_HEADS_UPPER_FIRST);
	assert_float_equal(o.pipe.ori.beta, 2, 1e-6);
	assert_float_equal(o.pipe.bend.mincutoff, 3, 1e-6);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_features_then_report),
		cmocka_unit_test(test_replay_equals_pipeline),
		cmocka_unit_test(test_errors),
		cmocka_unit_test(test_options_from_config),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
