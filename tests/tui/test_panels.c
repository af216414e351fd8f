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

/* Reasons as src/core/step/ctl_view.c reports them, the longest of each kind, and their long
 * text without the line's name (the hand lines show it bare). */
#define C(code_, ...) { .code = code_, __VA_ARGS__ }
#define LONG(text_) .form = CTL_TEXT_LONG, .text = text_
#define BARE(text_) .form = CTL_TEXT_BARE, .text = text_
static const struct {
	struct ctl_reason r;
	int form;
	const char *text;
} reasons[] = {
	{ { "position", 1, { C(CTL_WHY_NOT_TOGETHER, .v = { 0.0f, 0.13f, 180.0f }) } },
	  LONG("position: hands not moving together, 0.00 and 0.13 m/s, 180 deg") },
	{ { "position", 1, { C(CTL_WHY_ENGAGING, .v = { 12.0f, 0.31f }) } },
	  LONG("position: hands moving together, 12 deg, 0.31 m/s, engaging") },
	{ { "position", 1, { C(CTL_WHY_GLOVE_ABSENT_OFF, .s = { "right" }) } },
	  LONG("position: right glove absent, waist control off") },
	{ { "position", 1, { C(CTL_WHY_CANCELLED, .s = { "step_right" }) } },
	  LONG("position: step_right cancelled, back where it started") },
	{ { "position", 1, { C(CTL_WHY_FADING, .u = 0) } },
	  LONG("position: waist released, easing to neutral") },
	{ { "waist", 1, { C(CTL_WHY_RELEASE_APART, .v = { 180.0f }) } },
	  LONG("waist: hands apart, 180 deg, releasing") },
	{ { "waist", 1, { C(CTL_WHY_RELEASE_ALONE, .u = 0) } },
	  LONG("waist: one hand moving alone, releasing") },
	{ { "waist", 1, { C(CTL_WHY_TOGETHER, .v = { 12.0f, 0.31f }) } },
	  LONG("waist: hands moving together, 12 deg, 0.31 m/s") },
	{ { "waist", 1, { C(CTL_WHY_ENGAGED, .v = { -0.12f, 0.70f, 0.31f }) } },
	  LONG("waist: engaged, waist -0.12 0.70 0.31") },
	{ { "motion", 1, { C(CTL_WHY_BACKWARD, .s = { "step_right" }, .v = { 0.10f }) } },
	  LONG("motion: step_right cancelled, waist back within 0.10 m, playing backward") },
	{ { "motion", 3, { C(CTL_WHY_WAIST_TEST, .s = { "walk", "z", " not", ">" },
	    .v = { 0.09f, 0.30f }), C(CTL_WHY_CYCLE, .u = 12),
	    C(CTL_WHY_CANCELLABLE, .v = { 0.45f }) } },
	  LONG("motion: walk, waist z 0.09 not > 0.30, cycle 12, cancellable 0.45 s") },
	{ { "none", 1, { C(CTL_WHY_HAND_LOST, .u = 0) } },
	  BARE("glove lost, its limbs hold their last target") },
	{ { "none", 1, { C(CTL_WHY_WAIST_DRIVES, .u = 0) } },
	  BARE("waist control drives the body") },
	{ { "none", 1, { C(CTL_WHY_CLIP_DRIVES_ARMS, .s = { "step_right" }) } },
	  BARE("step_right drives the body (bend index for the arm)") },
	{ { "arm", 1, { C(CTL_WHY_CLIP_PLAYS, .s = { "step_right" }) } },
	  BARE("step_right plays, index bent drives the arm") },
	{ { "leg", 3, { C(CTL_WHY_LEG, .v = { 0.10f, 0.05f }), C(CTL_WHY_TOGGLE, .u = 0),
	    C(CTL_WHY_LEG_WAITS, .s = { "R" }) } },
	  BARE("index 0.10 and thumb 0.05 straight (toggle), planted: R leg waits for the "
	  "other hand to rest") },
	{ { "leg", 2, { C(CTL_WHY_LEG, .v = { 0.10f, 0.05f }),
	    C(CTL_WHY_LEG_FOLLOWS, .s = { "L" }) } },
	  BARE("index 0.10 and thumb 0.05 straight, L leg follows") },
	{ { "sync", 3, { C(CTL_WHY_SYNC, .v = { 0.90f }), C(CTL_WHY_TOGGLE, .u = 0),
	    C(CTL_WHY_LEG_WAITS, .s = { "L" }) } },
	  BARE("thumb bent 0.90 (toggle), planted: L leg waits for the other hand to rest") },
	{ { "none", 1, { C(CTL_WHY_HAND_ABSENT, .u = 0) } }, BARE("glove absent") },
};
#define NREASONS (sizeof reasons / sizeof reasons[0])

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
	for (size_t i = 0; i < NREASONS; i++) {
		const struct ctl_reason *r = &reasons[i].r;
		const char *text = reasons[i].text;
		int form = reasons[i].form;

		/* the codes' long text is the core's wording */
		assert_int_equal(ctl_reason_text(r, form, out, sizeof out), strlen(text));
		assert_string_equal(out, text);
		/* the whole short form: one cell less than the long form needs */
		mode_reason_fit(full, sizeof full, r, form, (int)strlen(text) - 1);
		assert_int_equal(mode_reason_fit(out, sizeof out, r, form, 0), 0);
		for (int w = 12; w <= 70; w++) {
			size_t n = mode_reason_fit(out, sizeof out, r, form, w);

			assert_int_equal(n, strlen(out));
			assert_true(n <= (size_t)w);
			if (strlen(text) <= (size_t)w) {
				assert_string_equal(out, text);  /* the long form when there is room */
				continue;
			}
			if (!whole_words(out, full))
				fail_msg("'%s' at %d: '%s' is not whole words of '%s'", text, w, out,
				    full);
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
	mode_reason_fit(out, sizeof out, &reasons[0].r, CTL_TEXT_LONG, 43);
	assert_string_equal(out, "not together 0.00 0.13 m/s, 180 deg");
	mode_reason_fit(out, sizeof out, &reasons[15].r, CTL_TEXT_BARE, 36);
	assert_string_equal(out, "index 0.10 thumb 0.05 (toggle)");
	mode_reason_fit(out, sizeof out, &reasons[15].r, CTL_TEXT_BARE, 43);
	assert_string_equal(out, "index 0.10 thumb 0.05 (toggle), R leg waits");
	mode_reason_fit(out, sizeof out, &reasons[10].r, CTL_TEXT_LONG, 43);
	assert_string_equal(out, "walk, waist z 0.09 not > 0.30 cycle 12");
}

/* Every code has both texts, and the short one shows the same values in the same order
 * (the formatter takes them by position) and is never longer. */
static void
test_short_table(void **state)
{
	(void)state;
	for (int c = 1; c < CTL_WHY_COUNT; c++) {
		const char *l = ctl_why_text(c, CTL_TEXT_LONG), *s = ctl_why_text(c, CTL_TEXT_SHORT);
		char tl[16] = "", ts[16] = "";
		size_t nl = 0, ns = 0;

		assert_true(l[0] != '\0' && s[0] != '\0');
		assert_string_equal(ctl_why_text(c, CTL_TEXT_BARE), l);
		assert_true(strlen(s) <= strlen(l));
		for (; *l != '\0' && nl + 2 < sizeof tl; l++)
			if (*l == '@' || *l == '%' || *l == '#')
				tl[nl++] = *l, tl[nl] = *l == '#' ? l[1] : '\0', nl += *l == '#';
		for (; *s != '\0' && ns + 2 < sizeof ts; s++)
			if (*s == '@' || *s == '%' || *s == '#')
				ts[ns++] = *s, ts[ns] = *s == '#' ? s[1] : '\0', ns += *s == '#';
		tl[nl] = ts[ns] = '\0';
		if (strcmp(tl, ts) != 0)
			fail_msg("code %d: long shows %s, short %s", c, tl, ts);
	}
	assert_string_equal(ctl_why_text(CTL_WHY_COUNT, CTL_TEXT_LONG), "");
	assert_string_equal(ctl_why_text(-1, CTL_TEXT_SHORT), "");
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
		cmocka_unit_test(test_short_table),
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
