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
		cmocka_unit_test(test_layout),
	};

	return cmocka_run_group_tests_name("compose", tests, NULL, NULL);
}
