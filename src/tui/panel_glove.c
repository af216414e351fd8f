/* SPDX-License-Identifier: MIT */
/* panel_glove.c - one glove's panel (22 x 10 cells): source and tracking state, report
 * rate, buttons, raw and calibrated position, orientation, a top-down workspace box with
 * the hand's marker (flagged outside the workspace) and the percentage of recent frames it
 * clipped on the box's bottom edge, and five finger bars with the
 * bend_on / bend_off marks. */
#include <math.h>
#include <string.h>

#include "tui/tui_curses.h"

#define BOX_W 9   /* workspace box: x across, z up (forward), inner 7 x 3 */
#define BAR_H 4   /* finger bar height in cells */

static const char finger_letter[FINGER_COUNT] = { 'T', 'I', 'M', 'R', 'P' };

static const char *
track_state(const struct tui *T, int side)
{
	const struct glove_sample *g = &T->glove[side];

	if (!T->have[side])
		return "absent";
	if (g->flags & GLOVE_DISCONNECTED)
		return "disconnected";
	if ((g->flags & GLOVE_POS_LOST) && (g->flags & GLOVE_ORI_LOST))
		return "lost";
	if (g->flags & GLOVE_POS_LOST)
		return "pos lost";
	if (g->flags & GLOVE_ORI_LOST)
		return "ori lost";
	return "tracked";
}

static int
cell_of(float n, int cells)
{
	/* n in [-1, 1] -> 0 .. cells-1 */
	int c = (int)lrintf((n + 1.0f) * 0.5f * (float)(cells - 1));

	return c < 0 ? 0 : c >= cells ? cells - 1 : c;
}

static void
draw_header(struct tui *T, int side, int x, int y, int w)
{
	const char *st = T->src->status != NULL ? T->src->status(T->src, side) : "";
	const char *trk = track_state(T, side);
	unsigned b = T->glove[side].buttons;

	tui_text(T, y, x, w, side ? ST_RIGHT : ST_LEFT, "%s %.19s", side ? "R" : "L",
	    st != NULL ? st : "");
	tui_text(T, y + 1, x, w, strcmp(trk, "tracked") == 0 ? ST_OK : ST_WARN, "%-8s %3.0f Hz",
	    trk, (double)T->rate[side]);
	for (int k = 0; k < 3; k++)
		tui_char(T, y + 1, x + w - 5 + 2 * k, (b >> k) & 1 ? ST_REVERSE : ST_DIM, "ABC"[k]);
}

/* "label" then three numbers, each right-aligned in width with dec decimals. */
static void
vec_line(struct tui *T, int y, int x, int w, int style, const char *label, const float *v,
    float k, int width, int dec, const char *suffix)
{
	char buf[TUI_RUN_MAX], *p = buf;
	size_t n = strlen(label), m = strlen(suffix);

	memcpy(p, label, n);
	p += n;
	for (int i = 0; i < 3; i++)
		p = tui_fmt_num(p, (double)(v[i] * k), width, dec);
	if (m > 8)
		m = 8;
	memcpy(p, suffix, m);
	p[m] = '\0';
	tui_str(T, y, x, w, style, buf);
}

static void
draw_numbers(struct tui *T, int side, int x, int y, int w)
{
	const struct glove_sample *g = &T->glove[side];
	const struct ctl_view *v = &T->view_s;

	vec_line(T, y, x, w, ST_NORMAL, "raw", g->pos, 1.0f, 6, 2, "");
	vec_line(T, y + 1, x, w, v->clamped[side] ? ST_WARN : ST_NORMAL, "cal", v->norm[side],
	    1.0f, 6, 2, v->clamped[side] ? "!" : "");
	vec_line(T, y + 2, x, w, ST_NORMAL, "ypr", g->ypr, 57.2957795f, 6, 0, "");
}

/* The box's bottom edge shows how often the hand clipped lately: "+- 12%--+". */
static void
draw_clip_edge(struct tui *T, int side, int x, int y, int out)
{
	int pct = calib_quality_pct(T, side);
	char edge[BOX_W + 1] = "+-   %--+";

	if (!T->have[side]) {
		tui_str(T, y, x, BOX_W, out ? ST_WARN : ST_DIM, "+-------+");
		return;
	}
	/* right-aligned 0..100 by hand: no printf on the per-frame path */
	edge[2] = pct >= 100 ? '1' : ' ';
	edge[3] = pct >= 10 ? (char)('0' + (pct / 10) % 10) : ' ';
	edge[4] = (char)('0' + pct % 10);
	tui_str(T, y, x, BOX_W, out || pct > 0 ? ST_WARN : ST_DIM, edge);
}

static void
draw_workspace(struct tui *T, int side, int x, int y)
{
	const struct ctl_view *v = &T->view_s;
	int out = v->clamped[side] != 0;
	int mx = 1 + cell_of(v->norm[side][0], BOX_W - 2);
	int my = y + 1 + (2 - cell_of(v->norm[side][2], 3));
	int yy = y + (4 - cell_of(v->norm[side][1], 5));

	tui_str(T, y, x, BOX_W, out ? ST_WARN : ST_DIM, "+-------+");
	for (int r = 1; r <= 3; r++)
		tui_str(T, y + r, x, BOX_W, out ? ST_WARN : ST_DIM, "|       |");
	draw_clip_edge(T, side, x, y + 4, out);
	for (int r = 0; r < 5; r++)
		tui_char(T, y + r, x + BOX_W, ST_DIM, ':');
	if (!T->have[side])
		return;
	tui_char(T, my, x + mx, out ? ST_WARN : ST_MARK, out ? '!' : '*');
	tui_char(T, yy, x + BOX_W, out ? ST_WARN : ST_MARK, '-');
}

static void
draw_fingers(struct tui *T, int side, int x, int y)
{
	const struct ctl_view *v = &T->view_s;
	/* rounded outward so the two marks stay apart on a 4-cell bar */
	int on = (int)ceilf(T->cfg->bend_on * BAR_H);
	int off = (int)floorf(T->cfg->bend_off * BAR_H);

	for (int f = 0; f < FINGER_COUNT; f++) {
		float b = v->bend[side][f];
		int fill = (int)lrintf(b * BAR_H);

		for (int r = 0; r < BAR_H; r++) {
			int level = BAR_H - r;  /* 4 at the top */

			tui_char(T, y + r, x + 2 * f, level <= fill ?
			    (v->bent[side][f] ? ST_WARN : ST_MARK) : ST_DIM, level <= fill ? '#' : '.');
		}
		tui_char(T, y + BAR_H, x + 2 * f, v->bent[side][f] ? ST_BOLD : ST_NORMAL, finger_letter[f]);
	}
	/* the scale: '>' at bend_on, '<' at bend_off (the hysteresis band between) */
	for (int r = 0; r < BAR_H; r++) {
		int level = BAR_H - r;

		tui_char(T, y + r, x + 10, ST_DIM, level == on && level == off ?
		    '=' : level == on ? '>' : level == off ? '<' : ' ');
	}
}

void
glove_panel_draw(struct tui *T, int side)
{
	const struct tui_rect *r = &T->L.glove[side];
	int x = r->x + 1, w = r->w - 1;

	draw_header(T, side, x, r->y, w);
	draw_numbers(T, side, x, r->y + 2, w);
	draw_workspace(T, side, x, r->y + 5);
	draw_fingers(T, side, x + BOX_W + 1, r->y + 5);
}
