/* panel_glove.c - one glove's panel (22 x 10 cells): source and tracking state, report
 * rate, buttons, raw and calibrated position, orientation, a top-down workspace box with
 * the hand's marker (flagged outside the workspace), and five finger bars with the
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
		tui_text(T, y + 1, x + w - 5 + 2 * k, 1, (b >> k) & 1 ? ST_REVERSE : ST_DIM, "%c",
		    "ABC"[k]);
}

static void
draw_numbers(struct tui *T, int side, int x, int y, int w)
{
	const struct glove_sample *g = &T->glove[side];
	const struct ctl_view *v = &T->view_s;
	const float r2d = 57.2957795f;

	tui_text(T, y, x, w, ST_NORMAL, "raw%+6.2f%+6.2f%+6.2f", (double)g->pos[0],
	    (double)g->pos[1], (double)g->pos[2]);
	tui_text(T, y + 1, x, w, v->clamped[side] ? ST_WARN : ST_NORMAL, "cal%+6.2f%+6.2f%+6.2f%s",
	    (double)v->norm[side][0], (double)v->norm[side][1], (double)v->norm[side][2],
	    v->clamped[side] ? "!" : "");
	tui_text(T, y + 2, x, w, ST_NORMAL, "ypr%+5.0f %+5.0f %+5.0f", (double)(g->ypr[0] * r2d),
	    (double)(g->ypr[1] * r2d), (double)(g->ypr[2] * r2d));
}

static void
draw_workspace(struct tui *T, int side, int x, int y)
{
	const struct ctl_view *v = &T->view_s;
	int out = v->clamped[side] != 0;
	int mx = 1 + cell_of(v->norm[side][0], BOX_W - 2);
	int my = y + 1 + (2 - cell_of(v->norm[side][2], 3));
	int yy = y + (4 - cell_of(v->norm[side][1], 5));

	tui_text(T, y, x, BOX_W, out ? ST_WARN : ST_DIM, "+-------+");
	for (int r = 1; r <= 3; r++)
		tui_text(T, y + r, x, BOX_W, out ? ST_WARN : ST_DIM, "|       |");
	tui_text(T, y + 4, x, BOX_W, out ? ST_WARN : ST_DIM, "+-------+");
	for (int r = 0; r < 5; r++)
		tui_text(T, y + r, x + BOX_W, 1, ST_DIM, ":");
	if (!T->have[side])
		return;
	tui_text(T, my, x + mx, 1, out ? ST_WARN : ST_MARK, "%c", out ? '!' : '*');
	tui_text(T, yy, x + BOX_W, 1, out ? ST_WARN : ST_MARK, "-");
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

			tui_text(T, y + r, x + 2 * f, 1, level <= fill ?
			    (v->bent[side][f] ? ST_WARN : ST_MARK) : ST_DIM, "%c",
			    level <= fill ? '#' : '.');
		}
		tui_text(T, y + BAR_H, x + 2 * f, 1, v->bent[side][f] ? ST_BOLD : ST_NORMAL, "%c",
		    finger_letter[f]);
	}
	/* the scale: '>' at bend_on, '<' at bend_off (the hysteresis band between) */
	for (int r = 0; r < BAR_H; r++) {
		int level = BAR_H - r;

		tui_text(T, y + r, x + 10, 1, ST_DIM, "%c", level == on && level == off ?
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
