/* SPDX-License-Identifier: MIT */
/* test_panels.c - what the panels draw: the mode panel's reasons fitted to it (the long
 * form when it fits, else a short form, never cut inside a word), the waist gauges'
 * marker inside their frame, the camera following a walk smoothly, and a heading that
 * never reads -0. */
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

/* Reasons as src/core/ctl_view.c writes them, the longest of each kind. */
static const char *const reasons[] = {
	"position: hands not moving together, 0.00 and 0.13 m/s, 180 deg",
	"position: hands moving together, 12 deg, 0.31 m/s, engaging",
	"position: right glove absent, waist control off",
	"position: step_right cancelled, back where it started",
	"position: waist released, easing to neutral",
	"waist: hands apart, 180 deg, releasing",
	"waist: one hand moving alone, releasing",
	"waist: hands moving together, 12 deg, 0.31 m/s",
	"waist: engaged, waist -0.12 0.70 0.31",
	"motion: step_right cancelled, waist back within 0.10 m, playing backward",
	"motion: walk, waist z 0.09 not > 0.30, cycle 12, cancellable 0.45 s",
	"glove lost, its limbs hold their last target",
	"waist control drives the body",
	"step_right drives the body (bend index for the arm)",
	"step_right plays, index bent drives the arm",
	"index 0.10 and thumb 0.05 straight (toggle), planted: R leg waits for the other hand to rest",
	"index 0.10 and thumb 0.05 straight, L leg follows",
	"thumb bent 0.90 (toggle), planted: L leg waits for the other hand to rest",
	"glove absent",
};

/* Is fitted the start of the short form, ending where a word ends? */
static int
whole_words(const char *fitted, const char *full)
{
	const char *p = strncmp(full, fitted, strlen(fitted)) == 0 ? full : NULL;

	if (p == NULL)
		return 0;
	return p[strlen(fitted)] == '\0' || p[strlen(fitted)] == ' ' || p[strlen(fitted)] == ',';
}

static void
test_fits(void **state)
{
	char out[TUI_RUN_MAX], full[TUI_RUN_MAX];

	(void)state;
	for (size_t i = 0; i < sizeof reasons / sizeof reasons[0]; i++) {
		const char *r = reasons[i];

		/* the whole short form: one cell less than the long form needs */
		mode_reason_fit(full, sizeof full, r, (int)strlen(r) - 1);
		assert_int_equal(mode_reason_fit(out, sizeof out, r, 0), 0);
		for (int w = 12; w <= 70; w++) {
			size_t n = mode_reason_fit(out, sizeof out, r, w);

			assert_int_equal(n, strlen(out));
			assert_true(n <= (size_t)w);
			if (strlen(r) <= (size_t)w) {
				assert_string_equal(out, r);  /* the long form when there is room */
				continue;
			}
			if (!whole_words(out, full))
				fail_msg("'%s' at %d: '%s' is not whole words of '%s'", r, w, out, full);
			assert_true(n == 0 || (out[n - 1] != ' ' && out[n - 1] != ','));
		}
	}
}

/* At the panel's widths (80 and 100 columns: 43 and 49 cells, the hand lines 7 less) the
 * short form keeps what matters. */
static void
test_short_forms(void **state)
{
	char out[TUI_RUN_MAX];

	(void)state;
	mode_reason_fit(out, sizeof out, reasons[0], 43);
	assert_string_equal(out, "not together 0.00 0.13 m/s, 180 deg");
	mode_reason_fit(out, sizeof out, reasons[15], 36);
	assert_string_equal(out, "index 0.10 thumb 0.05 (toggle)");
	mode_reason_fit(out, sizeof out, reasons[15], 43);
	assert_string_equal(out, "index 0.10 thumb 0.05 (toggle), R leg waits");
	mode_reason_fit(out, sizeof out, reasons[10], 43);
	assert_string_equal(out, "walk, waist z 0.09 not > 0.30 cycle 12");
}

static struct tui T;
static struct tui_opts O;
static struct gp_config C;

static void
setup_tui(int cols, int rows)
{
	memset(&T, 0, sizeof T);
	memset(&O, 0, sizeof O);
	config_defaults(&C);
	O.title = "t";
	T.o = &O;
	T.cfg = &C;
	T.runs = T.run_buf[0];
	T.view_s.motion = -1;
	tui_layout_compute(&T.L, cols, rows);
	canvas_init(&T.cv, CANVAS_BRAILLE, 0, 0);
}

/* The character at screen cell (y, x) as the runs draw it, later runs on top. */
static char
cell(int y, int x)
{
	char ch = ' ';

	for (int i = 0; i < T.nruns; i++) {
		const struct tui_run *r = &T.runs[i];
		int w = r->w > 0 ? r->w : r->len;

		if (r->y == y && x >= r->x && x < r->x + w)
			ch = x - r->x < r->len ? r->s[x - r->x] : ' ';
	}
	return ch;
}

/* The waist point far outside range.waist on every side: the marker stays inside the
 * gauges' '|' frames, which stay whole. */
static void
test_gauge_marker(void **state)
{
	static const float far[4][3] = { { 9, 0.7f, 0 }, { -9, 0.7f, 0 }, { 0, 0.7f, 9 },
		{ 0, 0.7f, -9 } };

	(void)state;
	for (int i = 0; i < 4; i++) {
		int y0, x0, marks = 0;

		setup_tui(80, 24);
		memcpy(T.view_s.waist, far[i], sizeof far[i]);
		motion_panel_draw(&T);
		y0 = T.L.motion.y + 2, x0 = T.L.motion.x + 1;
		for (int g = 0; g < 2; g++) {
			int gx = x0 + g * 16;

			for (int r = 0; r < 5; r++) {
				assert_int_equal(cell(y0 + r, gx), '|');
				assert_int_equal(cell(y0 + r, gx + 14), '|');
				for (int k = 1; k < 14; k++)
					marks += cell(y0 + r, gx + k) == 'o';
			}
		}
		assert_int_equal(marks, 2);
	}
}

/* A walk along the side view: the camera holds still for the first 0.6 m, then trails
 * the pelvis by 0.6 m, moving as much each frame as the pelvis did, never in a jump. */
static void
test_camera_follows(void **state)
{
	float last = 0.0f;

	(void)state;
	setup_tui(80, 24);
	T.view = VIEW_SIDE;
	for (int f = 0; f <= 300; f++) {
		T.view_s.root[0] = 0.0f;
		T.view_s.root[2] = 0.01f * (float)f;  /* 0.6 m/s at 60 frames a second */
		T.nruns = 0;
		figure_panel_draw(&T);
		assert_true(T.cam[1] - last <= 0.0101f && T.cam[1] >= last);
		assert_true(T.view_s.root[2] - T.cam[1] <= 0.6001f);
		if (f <= 60)
			assert_true(T.cam[1] == 0.0f);
		last = T.cam[1];
	}
	assert_true(fabsf(last - 2.4f) < 1e-3f);
	/* and back: it trails the other way */
	T.view_s.root[2] = 2.9f;
	figure_panel_draw(&T);
	assert_true(fabsf(T.cam[1] - 2.4f) < 1e-3f);
}

/* The heading never reads "-0": a small turn left rounds to +0, as "%+4d" prints it. */
static void
test_heading_no_negative_zero(void **state)
{
	char buf[16];

	(void)state;
	assert_int_equal(motion_heading_deg(0.0f), 0);
	assert_int_equal(motion_heading_deg(-0.0f), 0);
	assert_int_equal(motion_heading_deg(-0.004f), 0);   /* -0.23 degrees */
	snprintf(buf, sizeof buf, "hdg%+4d", motion_heading_deg(-0.004f));
	assert_string_equal(buf, "hdg  +0");
	assert_int_equal(motion_heading_deg(-0.0175f), -1);
	assert_int_equal(motion_heading_deg(1.5708f), 90);
	assert_int_equal(motion_heading_deg(-3.14159f), -180);
}

/* Row y from column x0 to the screen's edge, as the runs draw it. */
static void
row_text(int y, int x0, char *out)
{
	int n = 0;

	for (int x = x0; x < T.L.cols; x++)
		out[n++] = cell(y, x);
	out[n] = '\0';
}

/* The clip line at every width from 80 columns: the times stay whole with their unit,
 * and the cancel countdown or the heading sits after them, never over them. */
static void
test_clip_line_fits(void **state)
{
	static const struct { double t, len, cancel; } cases[] = {
		{ 1.53, 2.03, 0.0 }, { 0.02, 1.20, 0.28 }, { 0.0, 0.0, 0.0 }, { 12.34, 15.50, 1.25 },
	};
	char row[256], want[64], tail[16];

	(void)state;
	for (int cols = 80; cols <= 130; cols += 5) {
		for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
			setup_tui(cols, 24);
			T.view_s.motion_time = cases[i].t;
			T.view_s.motion_length = cases[i].len;
			T.view_s.cancel_left = cases[i].cancel;
			T.view_s.heading = -0.001f;
			motion_panel_draw(&T);
			row_text(T.L.motion.y + 1, T.L.motion.x + 1, row);
			snprintf(want, sizeof want, "] %4.2f/%4.2f s ", cases[i].t, cases[i].len);
			assert_non_null(strstr(row, want));
			if (cases[i].cancel > 0.0)
				snprintf(tail, sizeof tail, "%5.2f s", cases[i].cancel);
			else
				snprintf(tail, sizeof tail, "hdg  +0");
			/* the tail ends the panel's row, after the times */
			assert_true(strlen(row) >= 7);
			assert_string_equal(row + strlen(row) - 7, tail);
			assert_true(strstr(row, want) + strlen(want) <= row + strlen(row) - 7);
		}
	}
}

/* The status line gives the trace name the room the width leaves, and marks a cut. */
static void
test_status_title_room(void **state)
{
	char row[256];

	(void)state;
	setup_tui(120, 24);
	O.kind = TUI_REPLAY;
	O.title = "waist-engage-release.trace";
	O.length = 12.0;
	T.dt = 1.0 / 60;
	T.paused = 1;
	T.speed_i = 2;
	bar_panel_draw(&T);
	row_text(T.L.status_row, 0, row);
	assert_non_null(strstr(row, "waist-engage-release.trace  frame 0  t 0.000/12.0 s"));
	setup_tui(80, 24);
	O.kind = TUI_REPLAY;
	O.title = "a-very-long-trace-name-that-cannot-fit-beside-the-status-at-eighty.trace";
	O.length = 12.0;
	T.dt = 1.0 / 60;
	T.paused = 1;
	T.speed_i = 2;
	bar_panel_draw(&T);
	row_text(T.L.status_row, 0, row);
	assert_non_null(strstr(row, "...  frame 0  t 0.000/12.0 s  x1  paused"));
	assert_true(strncmp(row, "a-very-long-trace-name", 22) == 0);
}

/* Times the `g` prompt takes, and what it refuses. */
static void
test_parse_time(void **state)
{
	double t = -1.0;

	(void)state;
	assert_int_equal(bar_parse_time("12.5", &t), 0);
	assert_true(t == 12.5);
	assert_int_equal(bar_parse_time("2:05", &t), 0);
	assert_true(t == 125.0);
	assert_int_equal(bar_parse_time("0:30.5", &t), 0);
	assert_true(t == 30.5);
	assert_int_equal(bar_parse_time(".5", &t), 0);
	assert_true(t == 0.5);
	assert_int_equal(bar_parse_time("", &t), -1);
	assert_int_equal(bar_parse_time("1:5", &t), -1);
	assert_int_equal(bar_parse_time("1:75", &t), -1);
	assert_int_equal(bar_parse_time(":30", &t), -1);
	assert_int_equal(bar_parse_time("1.2.3", &t), -1);
	assert_int_equal(bar_parse_time("-3", &t), -1);
}

/* Frame 0: the mode panel describes the state at rest, never "glove absent" while the
 * glove panels show the samples of t = 0. */
static void
test_frame0_reasons(void **state)
{
	char row[256];

	(void)state;
	setup_tui(80, 24);
	T.view_s.why.cfg = &C;
	mode_panel_draw(&T);
	for (int r = 1; r <= 3; r++) {
		row_text(T.L.mode.y + r, T.L.mode.x + 1, row);
		assert_null(strstr(row, "absent"));
		assert_non_null(strstr(row, "at rest"));
	}
	T.frame = 1;
	T.nruns = 0;
	mode_panel_draw(&T);
	row_text(T.L.mode.y + 1, T.L.mode.x + 1, row);
	assert_non_null(strstr(row, "absent"));
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_fits),
		cmocka_unit_test(test_short_forms),
		cmocka_unit_test(test_gauge_marker),
		cmocka_unit_test(test_camera_follows),
		cmocka_unit_test(test_heading_no_negative_zero),
		cmocka_unit_test(test_clip_line_fits),
		cmocka_unit_test(test_status_title_room),
		cmocka_unit_test(test_parse_time),
		cmocka_unit_test(test_frame0_reasons),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
