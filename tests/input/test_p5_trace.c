/* SPDX-License-Identifier: MIT */
/* test_p5_trace.c - raw P5 trace lines decoded into sample records (src/input/p5_trace.c):
 * the hand with raw lines takes the pipeline's samples in file order, the other keeps its
 * decoded lines, the simulator's pose comes back, and errors name the line and column. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <string.h>
#include <cmocka.h>

#include "input/p5_sim.h"
#include "input/p5_trace.h"

#define F9 "090403"
#define F6 "06ededb31d4f"
#define R1 "012947a8c853fff1939c7fc0000000000000000000000000"
#define R1B "012947a8c853fff1839c7fc0000000000000000000000000"
#define REST " 0 0.05 -0.65 0 0 0 0 0.9 0 0 0\n"

static void
params(struct p5_pipe_param *par, int filtered)
{
	struct p5_options o;

	p5_options_default(&o, NULL);
	if (!filtered)
		o.pipe.pos.mincutoff = o.pipe.ori.mincutoff = o.pipe.bend.mincutoff = 0;
	*par = o.pipe;
}

static void
parse(const char *text, struct trace *tr)
{
	struct gp_error e;
	int rc = trace_parse(text, strlen(text), "t.trace", tr, &e);

	if (rc != 0)
		print_message("%s:%d:%d: %s\n", e.file, e.line, e.col, e.msg);
	assert_int_equal(rc, 0);
}

static void
test_mode_and_has_raw(void **state)
{
	struct trace tr;
	int m = -1;

	(void)state;
	assert_int_equal(p5_raw_mode_parse("decode", &m), 0);
	assert_int_equal(m, P5_RAW_DECODE);
	assert_int_equal(p5_raw_mode_parse("ignore", &m), 0);
	assert_int_equal(m, P5_RAW_IGNORE);
	assert_int_equal(p5_raw_mode_parse("Decode", &m), -1);
	parse("glovepup-trace 1\n0 L" REST "0 L p5 " R1 "\n", &tr);
	assert_true(p5_trace_has_raw(&tr, GLOVE_L));
	assert_false(p5_trace_has_raw(&tr, GLOVE_R));
	trace_free(&tr);
}

static void
test_no_raw_unchanged(void **state)
{
	struct p5_pipe_param par;
	struct trace tr;
	struct trace_rec *before;

	(void)state;
	params(&par, 1);
	parse("glovepup-trace 1\n0 L" REST "0.5 R" REST "1 R lost\n", &tr);
	before = tr.rec;
	assert_int_equal(p5_trace_decode(&tr, &par, NULL), 0);
	assert_ptr_equal(tr.rec, before);
	assert_int_equal(tr.nrec, 3);
	trace_free(&tr);
}

/* The right hand's records are the pipeline's, report by report; the left hand's decoded
 * line stays; a line of feature reports alone gives none. */
static void
test_replaces_that_hand(void **state)
{
	static const char text[] = "glovepup-trace 1\n"
	    "0 R" REST
	    "0 R p5 " F9 " " F6 "\n"
	    "0.1 R" REST
	    "0.1 R p5 " R1 "\n"
	    "0.2 L" REST
	    "0.2 R lost\n"
	    "0.2 R p5 " R1B "\n";
	struct p5_pipe_param par;
	struct p5_replay rp;
	struct p5_sample a, b;
	struct trace tr;

	(void)state;
	params(&par, 1);
	parse(text, &tr);
	assert_int_equal(tr.nrec, 4);
	assert_int_equal(p5_trace_decode(&tr, &par, NULL), 0);
	assert_int_equal(tr.nrec, 3);
	p5_replay_init(&rp, &par);
	assert_int_equal(p5_replay_raw(&rp, 0, GLOVE_R, F9 " " F6, 19, &a, NULL), 0);
	assert_int_equal(p5_replay_raw(&rp, 0.1, GLOVE_R, R1, 48, &a, NULL), 1);
	assert_int_equal(p5_replay_raw(&rp, 0.2, GLOVE_R, R1B, 48, &b, NULL), 1);
	assert_int_equal(tr.rec[0].line, 5);
	assert_memory_equal(&tr.rec[0].s, &a.s, sizeof(a.s));
	assert_int_equal(tr.rec[1].line, 6);
	assert_int_equal(tr.rec[1].s.side, GLOVE_L);
	assert_float_equal(tr.rec[1].s.bend[1], 0.9, 1e-6);
	assert_int_equal(tr.rec[2].line, 8);
	assert_memory_equal(&tr.rec[2].s, &b.s, sizeof(b.s));
	/* not the recorded 0.9: the report says index 10/63 */
	assert_float_equal(tr.rec[0].s.bend[1], 10 / 63.0, 1e-6);
	trace_free(&tr);
}

/* Reports the simulator made for known poses come back as those poses (filters off). */
static void
test_simulated_poses(void **state)
{
	static const double pose[3][6] = {
		{ 0, 0, 0, 0.0, 0.05, 0.65 },
		{ 15, -10, 5, 0.08, 0.15, 0.55 },
		{ -20, 5, 0, -0.1, -0.05, 0.5 },
	};
	static const int leds[4] = { 0, 3, 4, 5 };
	static char text[4096];
	struct p5_pipe_param par;
	struct trace tr;
	size_t o;

	(void)state;
	params(&par, 0);
	o = (size_t)snprintf(text, sizeof(text), "glovepup-trace 1\n0 R p5 %s\n", f12_hex);
	for (int i = 0; i < 3; i++) {
		struct sim s;
		uint8_t b[24];

		sim_init(&s, 0);
		sim_pose(&s, pose[i][0] * DEG, pose[i][1] * DEG, pose[i][2] * DEG, pose[i][3],
		    pose[i][4], pose[i][5]);
		sim_report(&s, leds, NULL, b);
		o += (size_t)snprintf(text + o, sizeof(text) - o, "%d R p5 ", i);
		for (int k = 0; k < 24; k++)
			o += (size_t)snprintf(text + o, sizeof(text) - o, "%02x", b[k]);
		text[o++] = '\n';
	}
	text[o] = '\0';
	parse(text, &tr);
	assert_int_equal(p5_trace_decode(&tr, &par, NULL), 0);
	assert_int_equal(tr.nrec, 3);
	for (int i = 0; i < 3; i++) {
		const struct glove_sample *g = &tr.rec[i].s;
		double z = pose[i][5], tol = 1.5 * z * z / (0.20066 * 512) + 0.001;
		/* the user frame mirrors z: yaw and pitch change sign, roll stays */
		double ypr[3] = { -pose[i][0] * DEG, -pose[i][1] * DEG, pose[i][2] * DEG };

		assert_int_equal(g->flags, GLOVE_TRACKED);
		assert_float_equal(g->t, i, 1e-12);
		assert_float_equal(g->pos[0], pose[i][3], tol);
		assert_float_equal(g->pos[1], pose[i][4], tol);
		assert_float_equal(g->pos[2], -z, tol);
		for (int k = 0; k < 3; k++)
			assert_float_equal(g->ypr[k], ypr[k], 2.0 * atan(tol / 0.04));
	}
	trace_free(&tr);
}

static void
test_errors_name_line_and_column(void **state)
{
	static const char text[] = "glovepup-trace 1\n"
	    "0 L" REST
	    "0 L p5 " R1 "\n"
	    "0.1   L  p5 " F9 " 0203\n";
	struct p5_pipe_param par;
	struct trace tr;
	struct trace_rec *before;
	struct gp_error e;

	(void)state;
	params(&par, 1);
	parse(text, &tr);
	before = tr.rec;
	assert_int_equal(p5_trace_decode(&tr, &par, &e), GP_EPARSE);
	assert_string_equal(e.file, "t.trace");
	assert_int_equal(e.line, 4);
	assert_int_equal(e.col, 20);
	assert_non_null(strstr(e.msg, "raw p5 report: unknown report ID 2"));
	/* the trace is left as it was */
	assert_ptr_equal(tr.rec, before);
	assert_int_equal(tr.nrec, 1);
	trace_free(&tr);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_mode_and_has_raw),
		cmocka_unit_test(test_no_raw_unchanged),
		cmocka_unit_test(test_replaces_that_hand),
		cmocka_unit_test(test_simulated_poses),
		cmocka_unit_test(test_errors_name_line_and_column),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
