/* SPDX-License-Identifier: MIT */
/* test_help.c - the help overlay (src/tui/panel_help.c): in each kind of view it lists
 * that view's keys, says how to reach waist control and the motions and what the gauges'
 * letters are, and every line of it fits an 80x24 screen above the help line. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "tui/tui_curses.h"

static struct tui T;
static struct tui_opts O;
static struct gp_config C;

/* The overlay at cols x rows for a view of this kind; returns its text, one line a row. */
static const char *
help_text(int kind, int cols, int rows)
{
	static char text[64 * 200];
	size_t n = 0;

	memset(&T, 0, sizeof T);
	memset(&O, 0, sizeof O);
	config_defaults(&C);
	O.kind = kind;
	O.title = "t";
	T.o = &O;
	T.cfg = &C;
	T.runs = T.run_buf[0];
	T.help = 1;
	tui_layout_compute(&T.L, cols, rows);
	T.nruns = 0;
	help_panel_draw(&T);
	text[0] = '\0';
	for (int i = 0; i < T.nruns; i++) {
		const struct tui_run *r = &T.runs[i];

		/* inside the screen, above the help line, and drawn over the whole width (as far
		 * as a run goes: opening the overlay erases the screen) */
		assert_true(r->y >= 0 && r->y < T.L.help_row);
		assert_int_equal(r->x, 0);
		assert_true(r->len <= cols);
		assert_int_equal(r->w, cols < TUI_RUN_MAX ? cols : TUI_RUN_MAX - 1);
		n += (size_t)snprintf(text + n, sizeof text - n, "%s\n", r->s);
	}
	return text;
}

static void
has_all(const char *text, const char *const *want)
{
	for (int i = 0; want[i] != NULL; i++) {
		if (strstr(text, want[i]) == NULL)
			fail_msg("help overlay lacks '%s':\n%s", want[i], text);
	}
}

static const char *const every_view[] = {
	"q ", "? F1", "v V", "[ ]", "{ }", "orbit", "tilt", "o ", "Ctrl-L",
	"Waist control", "both hands the same way", "Motions", "threshold", "cancels",
	"Gauges", "r step_right", "l step_left", "b step_back", "j jump", "w walk", "d duck",
	"thumb bent sync", NULL,
};

static void
test_replay(void **state)
{
	static const char *const keys[] = { "space", "pause", ". ", "step", "+ -", "r Home",
		"loop", NULL };
	const char *t = help_text(TUI_REPLAY, 80, 24);

	(void)state;
	has_all(t, every_view);
	has_all(t, keys);
}

static void
test_live(void **state)
{
	static const char *const keys[] = { "c ", "recentre", "z ", "reset", "glove A",
		"glove C", "K ", "calibration", NULL };
	const char *t = help_text(TUI_LIVE, 80, 24);

	(void)state;
	has_all(t, every_view);
	has_all(t, keys);
}

static void
test_virtual(void **state)
{
	static const char *const keys[] = { "Tab", "both", "Left Right", "Up Down",
		"PgUp PgDn", "1 .. 5", "0 ", "z ", "reset", "mouse", "K ", NULL };
	const char *t = help_text(TUI_VIRTUAL, 80, 24);

	(void)state;
	has_all(t, every_view);
	has_all(t, keys);
	/* a bigger screen shows the same, padded to its width */
	has_all(help_text(TUI_VIRTUAL, 160, 50), keys);
}

/* ? and F1 open it; any key closes it, and only ?, F1 and Esc are taken by that. */
static void
test_keys(void **state)
{
	(void)state;
	memset(&T, 0, sizeof T);
	assert_int_equal(help_panel_key(&T, 'v'), 0);
	assert_int_equal(help_panel_key(&T, '?'), TUI_KEY_HANDLED);
	assert_true(T.help);
	assert_int_equal(help_panel_key(&T, '?'), TUI_KEY_HANDLED);
	assert_false(T.help);
	assert_int_equal(help_panel_key(&T, KEY_F(1)), TUI_KEY_HANDLED);
	assert_true(T.help);
	assert_int_equal(help_panel_key(&T, 27), TUI_KEY_HANDLED);
	assert_false(T.help);
	help_panel_key(&T, '?');
	assert_int_equal(help_panel_key(&T, 'v'), 0);  /* closes, and v still changes view */
	assert_false(T.help);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_replay),
		cmocka_unit_test(test_live),
		cmocka_unit_test(test_virtual),
		cmocka_unit_test(test_keys),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
