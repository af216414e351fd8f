/* SPDX-License-Identifier: MIT */
/* test_compose.c - the layout at the sizes the screen supports and refuses, and the
 * number formatter the panels use instead of printf (src/tui/compose.c). */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "tui/tui_curses.h"

static const char *
num(double v, int width, int dec)
{
	static char buf[64];

	*tui_fmt_num(buf, v, width, dec) = '\0';
	return buf;
}

static void
test_fmt_num(void **state)
{
	(void)state;
	assert_string_equal(num(0.0, 6, 2), " +0.00");
	assert_string_equal(num(1.234, 6, 2), " +1.23");
	assert_string_equal(num(-1.236, 6, 2), " -1.24");
	assert_string_equal(num(-0.004, 6, 2), " +0.00");  /* no "-0.00" */
	assert_string_equal(num(12.0, 6, 0), "   +12");
	assert_string_equal(num(-57.3, 5, 0), "  -57");
	assert_string_equal(num(0.999, 5, 2), "+1.00");
	assert_string_equal(num(123.456, 2, 1), "+123.5"); /* wider than asked: not cut */
	assert_string_equal(num(NAN, 6, 2), "   nan");
	assert_string_equal(num(1e12, 0, 0), "+999999");
	assert_string_equal(num(2.5, 0, 9), "+2.500");     /* decimals capped at 3 */
	/* the same digits as printf for ordinary values */
	for (int i = -2000; i <= 2000; i += 7) {
		char want[32];
		double v = i / 997.0;

		snprintf(want, sizeof want, "%+7.2f", v);
		if (strcmp(want, " -0.00") != 0 && strcmp(want, "  -0.00") != 0)
			assert_string_equal(num(v, 7, 2), want);
	}
}

/* tui_text's own formatter against vsnprintf: every format the panels use, and the values
 * where a hand-made one goes wrong (ties, negative zero, huge, not finite). */
#define CHECK_TEXT(...) do { \
	char want_[512]; \
	snprintf(want_, sizeof want_, __VA_ARGS__); \
	want_[TUI_RUN_MAX - 1] = '\0'; /* a run holds TUI_RUN_MAX - 1 bytes */ \
	T.nruns = 0; \
	tui_text(&T, 0, 0, 0, ST_NORMAL, __VA_ARGS__); \
	assert_int_equal(T.nruns, 1); \
	assert_string_equal(T.runs[0].s, want_); \
} while (0)

static void
test_text_like_printf(void **state)
{
	static struct tui T;
	static const double vals[] = { 0.0, -0.0, 0.125, 0.375, 2.675, 1.005, -0.001, -0.004,
		0.005, 0.015, 0.045, 9.995, 99.5, 0.5, 1.5, 2.5, -2.5, 123.456, -57.3, 1e6, 1e12,
		-1e300, 1e-300, 59.99999, 60.0, 0.1 + 0.2 };
	char long_s[300];

	(void)state;
	T.runs = T.run_buf[0];
	for (size_t i = 0; i < sizeof vals / sizeof vals[0]; i++) {
		double v = vals[i];

		CHECK_TEXT("%4.2f", v);
		CHECK_TEXT("%3.0f Hz", v);
		CHECK_TEXT("%5.2f s", v);
		CHECK_TEXT("t %.2f/%.1f s", v, -v);
		CHECK_TEXT("%.3f", v);
		CHECK_TEXT("%-8.1f|", v);
	}
	CHECK_TEXT("%4.2f %4.2f", NAN, INFINITY);
	CHECK_TEXT("%3.0f", -INFINITY);
	for (int i = -3000; i <= 3000; i++)
		CHECK_TEXT("%4.2f %3.0f %.1f %.3f", i / 400.0, i / 8.0, i / 20.0, i / 1000.0);
	CHECK_TEXT("MODE %-8s  active leg %c", "waist", 'L');
	CHECK_TEXT("%.18s  %s%s", "a-very-long-trace-file-name.trace", "", "x");
	CHECK_TEXT("%c %-4s %s|%-3s|", 'R', "arm", "glove absent", "toolong");
	CHECK_TEXT("frame %ld %d %5d %-5d|", 123456789L, -42, 7, -7);
	CHECK_TEXT("100%% %s", "done");
	CHECK_TEXT("%+d %05.1f % d", 5, 2.5, 3);  /* flags it leaves to vsnprintf */
	memset(long_s, 'x', sizeof long_s - 1);
	long_s[sizeof long_s - 1] = '\0';
	CHECK_TEXT("%s tail", long_s);          /* cut at the run's size, as vsnprintf does */
	CHECK_TEXT("%-200s|", "pad");
}

/* Each run knows its length and whether it is printable ASCII (one byte a cell), which
 * decides how the painter sends it. */
static void
test_run_ascii(void **state)
{
	static struct tui T;
	static const struct { const char *s; int ascii; } cases[] = {
		{ "", 1 }, { "abc", 1 }, { "exactly8", 1 }, { "sixteen chars ok", 1 },
		{ " !~ 0123456789 x", 1 }, { "d\xc3\xabmo.trace", 0 }, { "eight..\x7f", 0 },
		{ "\x7f", 0 }, { "tab\there", 0 }, { "0123456789abcde\x1f", 0 },
		{ "\x80", 0 }, { "longer than eight \xe2\xa0\x80", 0 }, { "~~~~~~~~", 1 },
	};

	(void)state;
	T.runs = T.run_buf[0];
	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		T.nruns = 0;
		tui_str(&T, 0, 0, 0, ST_NORMAL, cases[i].s);
		tui_text(&T, 0, 0, 0, ST_NORMAL, "%s", cases[i].s);
		for (int k = 0; k < 2; k++) {
			assert_int_equal(T.runs[k].len, (int)strlen(cases[i].s));
			assert_int_equal(T.runs[k].ascii, cases[i].ascii);
		}
	}
	T.nruns = 0;
	tui_char(&T, 0, 0, ST_NORMAL, 'x');
	tui_char(&T, 0, 0, ST_NORMAL, '\t');
	assert_true(T.runs[0].ascii && T.runs[0].len == 1);
	assert_false(T.runs[1].ascii);
}

static void
test_layout(void **state)
{
	struct tui_layout L;

	(void)state;
	tui_layout_compute(&L, 80, 24);
	assert_false(L.too_small);
	assert_int_equal(L.fig.w + L.mode.w, 80);
	assert_int_equal(L.mode.w, TUI_SIDE_COLS);
	assert_int_equal(L.help_row, 22);
	assert_int_equal(L.status_row, 23);
	assert_int_equal(L.glove[1].x, L.glove[0].x + L.glove[0].w);
	assert_true(L.motion.y + L.motion.h <= L.help_row);
	assert_true(L.motion.h >= 7);              /* clip lines and both gauges */
	tui_layout_compute(&L, 200, 60);
	assert_false(L.too_small);
	assert_true(L.mode.w > TUI_SIDE_COLS && L.mode.w <= 64);  /* wider panels */
	assert_int_equal(L.fig.w + L.mode.w, 200);
	assert_int_equal(L.status_row, 59);
	tui_layout_compute(&L, 79, 24);
	assert_true(L.too_small);
	tui_layout_compute(&L, 80, 23);
	assert_true(L.too_small);
	tui_layout_compute(&L, 40, 10);
	assert_true(L.too_small);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_fmt_num),
		cmocka_unit_test(test_text_like_printf),
		cmocka_unit_test(test_run_ascii),
		cmocka_unit_test(test_layout),
	};

	return cmocka_run_group_tests_name("compose", tests, NULL, NULL);
}
