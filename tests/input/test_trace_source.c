/* SPDX-License-Identifier: MIT */
/* test_trace_source.c - trace playback as a glove source (src/input/trace_source.c): the
 * caller's clock, speed, the end, and looping with times that keep increasing. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "input/trace_source.h"

struct got {
	int n;
	double t[16];
	int side[16];
};

static void
collect(void *ctx, const struct glove_sample *s, const char *raw)
{
	struct got *g = ctx;

	assert_null(raw);
	if (g->n < 16) {
		g->t[g->n] = s->t;
		g->side[g->n] = s->side;
	}
	g->n++;
}

static const char text[] = "glovepup-trace 1\n0 L 0 0 0 0 0 0 0 0 0 0 0\n"
    "0 R 0 0 0 0 0 0 0 0 0 0 0\n0.5 R lost\n1 L p5 00\n1 L 0 0 0 0 0 0 0 0 0 0 0\n";

static void
open_text(struct glove_source *src, double speed, int loop)
{
	struct trace tr;
	struct gp_error err;

	assert_int_equal(trace_parse(text, strlen(text), "s.trace", &tr, &err), 0);
	assert_int_equal(trace_source_open_trace(src, &tr, speed, loop, &err), 0);
	assert_null(tr.rec); /* taken over */
}

static void
test_clock(void **state)
{
	struct glove_source src;
	struct got g;

	(void)state;
	memset(&g, 0, sizeof(g));
	open_text(&src, 1, 0);
	assert_string_equal(src.kind, "trace");
	assert_int_equal(src.poll(&src, 100.0, collect, &g), 2);   /* t = 0 at the first poll */
	assert_int_equal(src.poll(&src, 100.4, collect, &g), 0);
	assert_string_equal(src.status(&src, 1), "trace");  /* tracked or not: the sample says */
	assert_int_equal(src.poll(&src, 100.5, collect, &g), 1);
	assert_string_equal(src.status(&src, 1), "trace");
	assert_false(trace_source_done(&src));
	assert_int_equal(src.poll(&src, 101.0, collect, &g), 1);   /* raw lines are not samples */
	assert_true(trace_source_done(&src));
	assert_int_equal(src.poll(&src, 200.0, collect, &g), 0);
	assert_int_equal(g.n, 4);
	assert_true(g.t[3] == 1.0 && g.side[3] == GLOVE_L);
	assert_int_equal(trace_source_trace(&src)->nraw, 1);
	src.close(&src);
}

static void
test_speed_and_loop(void **state)
{
	struct glove_source src;
	struct got g;

	(void)state;
	memset(&g, 0, sizeof(g));
	open_text(&src, 2, 1);
	src.poll(&src, 0.0, collect, &g);
	assert_int_equal(g.n, 2);
	src.poll(&src, 0.5, collect, &g);                           /* trace time 1.0 */
	assert_int_equal(g.n, 4);
	src.poll(&src, 0.6, collect, &g);                           /* 1.2: the second loop */
	assert_int_equal(g.n, 6);
	assert_true(g.t[4] > 1.0 && g.t[4] < 1.02);
	assert_false(trace_source_done(&src));
	src.close(&src);
	/* speed 0: everything at once */
	memset(&g, 0, sizeof(g));
	open_text(&src, 0, 0);
	assert_int_equal(src.poll(&src, 0.0, collect, &g), 4);
	src.close(&src);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_clock),
		cmocka_unit_test(test_speed_and_loop),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
