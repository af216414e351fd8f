/* SPDX-License-Identifier: MIT */
/* calib_view.c - drawing the calibration wizard: the step list, instructions, progress,
 * live hands against their boxes, results, warnings, and the ranges preview (a stick
 * figure through the mapped targets, the waist box and the motion thresholds). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "core/step/map.h"
#include "tui/calib_int.h"
#include "tui/tui_curses.h"

static const char *const instructions[CALIB_NSTEPS][4] = {
	{ "Rest: hold both hands relaxed at the comfortable centre of where you will",
	  "puppeteer, and keep them still until the recording ends.", "", "" },
	{ "Sweep: move each hand slowly through all of its comfortable volume: left",
	  "and right, up and down, forward and back, and the corners.  The box is the",
	  "2nd to 98th percentile on each axis, so a glitch does not widen it.", "" },
	{ "Fingers: open both hands fully, then make a full fist, and repeat until",
	  "the recording ends.  Each finger gets its own min and max; a finger that",
	  "hardly moves is refused.", "" },
	{ "Ranges: p/P choose the part, x y z the axis, + and - widen or narrow it,",
	  ", and . shift it (2 cm a press).  The figure shows the mapped targets of",
	  "the hands now; motion thresholds are drawn against the waist box.", "" },
	{ "Review: the keys below are saved into the configuration file (the old file",
	  "is kept as FILE.bak).  s or Enter saves; b goes back; q quits unsaved; ? help.",
	  "", "" },
};

/* mvprintw, but a number that rounds to zero never shows as "-0.000": printf keeps the
 * sign of a tiny negative, and every signed number here is printed with %+. */
static void
say(int y, int x, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static void
say(int y, int x, const char *fmt, ...)
{
	char buf[512];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(buf, sizeof buf, fmt, ap);
	va_end(ap);
	for (char *p = buf; (p = strstr(p, "-0.")) != NULL; p++) {
		size_t z = strspn(p + 3, "0");

		if (z > 0 && (p[3 + z] < '0' || p[3 + z] > '9') && (p == buf || p[-1] == ' '))
			*p = '+';
	}
	mvaddstr(y, x, buf);
}

static void
draw_steps(const struct wiz *w)
{
	int x = 0;

	mvaddstr(0, 0, "glovepup calibrate ");
	x = 19;
	for (int i = 0; i < CALIB_NSTEPS; i++) {
		int cur = i == w->step;

		if (cur)
			attron(A_REVERSE | A_BOLD);
		say(0, x, " %d %s ", i + 1, calib_step_name(i));
		if (cur)
			attroff(A_REVERSE | A_BOLD);
		x += (int)strlen(calib_step_name(i)) + 4;
		if (i < 3 && w->done[i])
			mvaddch(0, x - 1, '*');
	}
}

static void
draw_phase(const struct wiz *w, double now, int y)
{
	double len = w->step < 3 ? w->cfg.calib_time[w->step] : 0, el = now - w->phase_t0;
	char bar[41];
	int fill;

	switch (w->phase) {
	case PH_INSTRUCT:
		say(y, 0, "Enter: start (%.0f s to get ready, %.1f s recording)  b: back  "
		    "q: quit  ?: help", w->o->countdown, len);
		if (w->only >= 0)
			mvaddstr(y + 1, 0, "Redoing one step: n chooses another step");
		break;
	case PH_COUNTDOWN:
		attron(A_BOLD);
		say(y, 0, "Get ready: %.0f", ceil(w->o->countdown - el));
		attroff(A_BOLD);
		mvaddstr(y, 16, "b: cancel   ?: help");
		break;
	case PH_RECORD:
		fill = len > 0 ? (int)(40 * el / len) : 40;
		fill = fill < 0 ? 0 : fill > 40 ? 40 : fill;
		memset(bar, '#', (size_t)fill);
		memset(bar + fill, '-', (size_t)(40 - fill));
		bar[40] = '\0';
		attron(A_BOLD);
		say(y, 0, "Recording [%s] %.1f / %.1f s", bar, el, len);
		attroff(A_BOLD);
		break;
	default:
		if (w->step < CALIB_RANGES)
			say(y, 0, "%s   r: redo   b: back   q: quit   ?: help", w->refused ?
			    "Refused: redo this step (r)" : "Enter: next step");
		else if (w->step == CALIB_RANGES)
			say(y, 0, "Enter: review   b: back   q: quit   ?: help%s", w->only >= 0 ?
			    "   n: another step" : "");
		break;
	}
}

/* Each hand: raw position, where it sits in its (working) workspace box, and bends;
 * the bends with one decimal where two do not fit the width (80 columns). */
static void
draw_hands(const struct wiz *w, int y, int cols)
{
	int dec = cols >= 86 ? 2 : 1;

	for (int side = 0; side < 2; side++) {
		const struct glove_sample *g = &w->last[side];
		float n[3];
		int clip;

		if (!w->have[side]) {
			say(y + side, 0, "%-5s no samples", side ? "right" : "left");
			continue;
		}
		clip = map_normalize(&w->cfg.workspace[side], g->pos, n);
		say(y + side, 0, "%-5s %+.3f %+.3f %+.3f m %sbox %+.2f %+.2f %+.2f%s bend "
		    "%.*f %.*f %.*f %.*f %.*f", side ? "right" : "left", g->pos[0], g->pos[1],
		    g->pos[2], dec == 2 ? " " : "", n[0], n[1], n[2], clip ? " CLIP" : "     ",
		    dec, g->bend[0], dec, g->bend[1], dec, g->bend[2], dec, g->bend[3], dec,
		    g->bend[4]);
	}
}

/* text from column 0 of row y on, broken between words into lines of at most cols - 1
 * cells, the first after prefix, the others indented as deep; returns the next row, at
 * most maxy (what does not fit is left out).  With draw 0 it only counts the rows. */
static int
wrap(int y, int maxy, int cols, const char *prefix, const char *text, int draw)
{
	int indent = (int)strlen(prefix), room = cols - 1 - indent;
	const char *p = text;

	if (room < 10)
		room = 10;
	while (*p != '\0' && y < maxy) {
		int n = (int)strlen(p), cut = n;

		if (n > room) {
			cut = room;
			while (cut > 0 && p[cut] != ' ')
				cut--;
			if (cut == 0)
				cut = room;  /* one word longer than the line: cut it */
		}
		if (draw)
			say(y, 0, "%-*s%.*s", indent, p == text ? prefix : "", cut, p);
		y++;
		p += cut;
		while (*p == ' ')
			p++;
	}
	return y;
}

static void
draw_result(const struct wiz *w, int y, int maxy)
{
	const struct calib_result *r = &w->res;

	for (int side = 0; side < 2 && y < maxy; side++) {
		const struct cfg_box *b = &r->workspace[side];

		if (r->have_workspace[side])
			say(y++, 0, "%-5s box %+.3f %+.3f %+.3f..%+.3f %+.3f %+.3f  rest %+.3f "
			    "%+.3f %+.3f", side ? "right" : "left", b->min[0], b->min[1], b->min[2],
			    b->max[0], b->max[1], b->max[2], r->rest[side][0], r->rest[side][1],
			    r->rest[side][2]);
		if (r->have_fingers[side] && y < maxy)
			say(y++, 0, "%-5s fingers %.2f-%.2f %.2f-%.2f %.2f-%.2f %.2f-%.2f "
			    "%.2f-%.2f", side ? "right" : "left", r->finger_min[side][0],
			    r->finger_max[side][0], r->finger_min[side][1], r->finger_max[side][1],
			    r->finger_min[side][2], r->finger_max[side][2], r->finger_min[side][3],
			    r->finger_max[side][3], r->finger_min[side][4], r->finger_max[side][4]);
	}
}

/* The step's message and the warnings, wrapped at words; when they do not all fit, the
 * last row says how many are left out (Review lists them all). */
static void
draw_warnings(const struct wiz *w, int y, int maxy, int cols)
{
	int i;

	if (w->msg[0] != '\0' && y < maxy) {
		attron(A_BOLD);
		y = wrap(y, maxy, cols, "", w->msg, 1);
		attroff(A_BOLD);
	}
	for (i = 0; i < w->res.nwarnings && y < maxy; i++) {
		int lines = wrap(0, 1000, cols, "! ", w->res.warning[i], 0);

		/* keep the last row for the count when this one would not leave it */
		if (i + 1 < w->res.nwarnings && y + lines >= maxy)
			break;
		y = wrap(y, maxy, cols, "! ", w->res.warning[i], 1);
	}
	if (i < w->res.nwarnings && y < maxy)
		say(y, 0, "! and %d more warning%s", w->res.nwarnings - i,
		    w->res.nwarnings - i == 1 ? "" : "s");
}

/* The part and axis the keys change, and each motion row's threshold against the waist
 * range, in the RANGES_TEXT_W columns left of the preview; the rows that do not fit
 * above maxy are counted on the last. */
#define RANGES_TEXT_W 51
static void
draw_ranges_text(struct wiz *w, int y, int maxy)
{
	const struct cfg_box *b = calib_part_box(&w->cfg, w->part);
	const int tw = RANGES_TEXT_W - 1;  /* the gesture rows' limb name is cut to fit */
	int i;

	say(y++, 0, "part: %-10s axis: %c", calib_part_name(w->part), 'x' + w->axis);
	say(y++, 0, "  min %+.2f %+.2f %+.2f", b->min[0], b->min[1], b->min[2]);
	say(y++, 0, "  max %+.2f %+.2f %+.2f", b->max[0], b->max[1], b->max[2]);
	for (i = 0; i < w->cfg.nmotions && (y < maxy - 1 || (y < maxy &&
	    i + 1 == w->cfg.nmotions)); i++) {
		const struct cfg_motion *m = &w->cfg.motion[i];
		int a = m->axis, in = m->value > w->cfg.range_waist.min[a] &&
		    m->value < w->cfg.range_waist.max[a];

		if (m->gesture) {
			say(y++, 0, "  %-11.11s %.*s %s > %.2f m/s", m->name, tw - 30,
			    config_limb_name(m->limb), config_direction_name(m->axis, m->sign),
			    m->value);
			continue;
		}
		say(y++, 0, "  %-11.11s %c %s %+.2f waist %+.2f..%+.2f %s", m->name, 'x' + a,
		    m->op == CFG_OP_GT ? ">" : "<", m->value, w->cfg.range_waist.min[a],
		    w->cfg.range_waist.max[a], in ? "ok" : "OUTSIDE");
	}
	if (i < w->cfg.nmotions)
		say(y, 0, "  and %d more rows (glovepup config)", w->cfg.nmotions - i);
}

static void
line3(struct wiz *w, const float a[3], const float b[3], int ink)
{
	int x0, y0, x1, y1;

	proj_point(&w->pj, a, &x0, &y0);
	proj_point(&w->pj, b, &x1, &y1);
	canvas_line(&w->cv, x0, y0, x1, y1, ink);
}

/* The waist box (x-y face) and each x or y threshold as a line across it. */
static void
draw_waist(struct wiz *w)
{
	const struct cfg_box *b = &w->cfg.range_waist;
	float c[4][3] = { { b->min[0], b->min[1], 0 }, { b->max[0], b->min[1], 0 },
		{ b->max[0], b->max[1], 0 }, { b->min[0], b->max[1], 0 } };

	for (int i = 0; i < 4; i++)
		line3(w, c[i], c[(i + 1) % 4], INK_SHADOW);
	for (int i = 0; i < w->cfg.nmotions; i++) {
		const struct cfg_motion *m = &w->cfg.motion[i];
		float p[3] = { 0, 0, 0 }, q[3] = { 0, 0, 0 };

		if (m->axis == 2 || m->gesture)
			continue;  /* forward/back thresholds face the camera: listed as text */
		p[m->axis] = q[m->axis] = m->value;
		p[1 - m->axis] = b->min[1 - m->axis] - 0.05f;
		q[1 - m->axis] = b->max[1 - m->axis] + 0.05f;
		line3(w, p, q, INK_MARK);
	}
}

/* Stick figure through the targets: torso up from the waist point, arms from the neck to
 * the hand targets, legs to the foot targets (clamped to the floor). */
static void
draw_figure(struct wiz *w)
{
	float n[2][3] = { { 0 } }, hand[2][3], foot[2][3], waist[3], neck[3], head[3];

	for (int s = 0; s < 2; s++)
		if (w->have[s])
			map_normalize(&w->cfg.workspace[s], w->last[s].pos, n[s]);
	map_waist(&w->cfg.range_waist, n[0], n[1], waist);
	memcpy(neck, waist, sizeof(neck));
	neck[1] += 0.55f;
	memcpy(head, neck, sizeof(head));
	head[1] += 0.2f;
	line3(w, waist, neck, INK_BODY);
	line3(w, neck, head, INK_BODY);
	for (int s = 0; s < 2; s++) {
		map_range(&w->cfg.range_hand[s], n[s], hand[s]);
		map_range(&w->cfg.range_foot[s], n[s], foot[s]);
		if (foot[s][1] < 0)
			foot[s][1] = 0;
		line3(w, neck, hand[s], s ? INK_RIGHT : INK_LEFT);
		line3(w, waist, foot[s], s ? INK_RIGHT : INK_LEFT);
	}
}

static void
paint_canvas(const struct wiz *w, int y0, int x0)
{
	for (int r = 0; r < w->cv.rows; r++)
		for (int c = 0; c < w->cv.cols; c++) {
			uint32_t wc;
			int ink;

			if (!canvas_cell(&w->cv, c, r, &wc, &ink))
				continue;
			if (wc < 128) {
				mvaddch(y0 + r, x0 + c, (chtype)wc);
			} else {
				wchar_t s[2] = { (wchar_t)wc, 0 };
				cchar_t cc;

				setcchar(&cc, s, 0, 0, NULL);
				mvadd_wch(y0 + r, x0 + c, &cc);
			}
		}
}

static void
draw_preview(struct wiz *w, int y0, int x0, int cols, int rows)
{
	static const float focus[3] = { 0, 0.8f, 0 };

	if (cols < 10 || rows < 6)
		return;
	canvas_init(&w->cv, w->ascii ? CANVAS_ASCII : CANVAS_BRAILLE, cols, rows);
	proj_setup(&w->pj, VIEW_BACK, 0, 0, w->cv.dw, w->cv.dh, w->ascii ? 2.0f : 1.0f, focus,
	    2.2f);
	draw_waist(w);
	draw_figure(w);
	paint_canvas(w, y0, x0);
}

/* The help (? or F1): every key of the wizard, the virtual glove's when it is in use. */
static void
draw_help(const struct wiz *w, int y, int rows)
{
	static const char *const keys[] = {
		"Enter, space  start the step; when it is recorded, go on to the next",
		"b, Backspace  cancel the countdown or recording; else the step before",
		"r             record the step again",
		"q             quit without saving",
		"n             (--step, or K in the program) choose another step to redo",
		"p P           ranges: next, previous part (hands, feet, waist)",
		"x y z         ranges: the axis the next keys change",
		"+ -           ranges: widen, narrow the range (2 cm a press)",
		", .           ranges: shift the range down, up",
		"s, Enter      review: save the keys into the configuration file",
		"Ctrl-L        redraw the screen;  ? F1  this help (any key closes it)",
		NULL,
	};
	static const char *const glove[] = {
		"virtual glove: arrows move across and forward, PgUp PgDn up and down;",
		"  Tab picks the left hand, the right hand or both; 1-5 bend a finger;",
		"  f bends or straightens all five (a fist); 0 centres the hands",
		NULL,
	};

	attron(A_BOLD);
	mvaddstr(y++, 0, "The wizard's keys:");
	attroff(A_BOLD);
	for (int i = 0; keys[i] != NULL && y < rows; i++)
		mvaddstr(y++, 0, keys[i]);
	y++;
	for (int i = 0; w->vg != NULL && glove[i] != NULL && y < rows; i++)
		mvaddstr(y++, 0, glove[i]);
}

/* Review: every key that will be saved (the hands' live lines give way to them), the
 * warnings in the rows left; when the keys do not fit, Up and Down scroll them. */
static void
draw_review(struct wiz *w, int y, int rows, int cols)
{
	struct calib_keys k;
	int room = rows - 1 - y, first;

	calib_keys_build(&w->res, &w->cfg, w->ranges_edited, &k);
	if (k.n == 0) {
		mvaddstr(y++, 0, "(nothing measured yet)");
		draw_warnings(w, y, rows, cols);
		return;
	}
	if (k.n <= room) {
		w->review_top = 0;
		for (int i = 0; i < k.n; i++)
			say(y++, 0, "%s = %s", k.key[i], k.value[i]);
		draw_warnings(w, y, rows, cols);
		return;
	}
	/* one row says what is above and below */
	room = room > 2 ? room - 1 : 1;
	if (w->review_top > k.n - room)
		w->review_top = k.n - room;
	if (w->review_top < 0)
		w->review_top = 0;
	first = w->review_top;
	for (int i = first; i < k.n && i < first + room; i++)
		say(y++, 0, "%s = %s", k.key[i], k.value[i]);
	attron(A_BOLD);
	say(y, 0, "keys %d-%d of %d (all are saved): Up, Down scroll", first + 1,
	    first + room < k.n ? first + room : k.n, k.n);
	attroff(A_BOLD);
}

void
calib_view_draw(struct wiz *w, double now)
{
	int rows, cols, y = 2;

	getmaxyx(stdscr, rows, cols);
	erase();
	if (cols < TUI_MIN_COLS || rows < TUI_MIN_ROWS) {
		/* below 80x24 the lines would wrap into each other: say so instead */
		mvaddstr(0, 0, "make the terminal bigger");
		say(1, 0, "%dx%d, the wizard needs %dx%d", cols, rows, TUI_MIN_COLS, TUI_MIN_ROWS);
		mvaddstr(2, 0, "q quits");
		return;
	}
	draw_steps(w);
	if (w->help) {
		draw_help(w, y, rows);
		return;
	}
	for (int i = 0; i < 4 && instructions[w->step][i][0] != '\0'; i++)
		mvaddstr(y++, 0, instructions[w->step][i]);
	draw_phase(w, now, ++y);
	y += 2;
	if (w->step == CALIB_REVIEW) {
		draw_review(w, y, rows, cols);
		return;
	}
	draw_hands(w, y, cols);
	y += 3;
	if (w->step == CALIB_RANGES) {
		draw_ranges_text(w, y, rows);
		draw_preview(w, y, RANGES_TEXT_W, cols - RANGES_TEXT_W - 1, rows - y - 1);
		return;
	}
	draw_result(w, y, rows - 1);
	draw_warnings(w, y + 4, w->vg != NULL ? rows - 1 : rows, cols);
	if (w->vg != NULL)
		mvaddstr(rows - 1, 0, "virtual glove: arrows, PgUp/PgDn move; Tab hand; 1-5 "
		    "finger; f fist; 0 centre");
}
