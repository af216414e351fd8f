/* SPDX-License-Identifier: MIT */
/* panel_motion.c - the motion panel: the waist control point against the motion table's
 * thresholds in a top-down gauge (x across, z up) and a side gauge (z across, y up), the
 * selected motion and its playback direction, clip progress and the cancellation window. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "tui/tui_curses.h"

#define GAUGE_W 15
#define GAUGE_H 5

struct gauge {
	int ax, ay;            /* control-frame axes across and up */
	float lo[2], hi[2];    /* metres covered across and up */
};

static int
to_cell(float v, float lo, float hi, int cells)
{
	float f = (v - lo) / (hi - lo);
	int c = (int)lrintf(f * (float)(cells - 1));

	return c < 0 ? 0 : c >= cells ? cells - 1 : c;
}

/* Across, a gauge's cells inside its '|' frame: neither a threshold nor the marker ever
 * covers the frame, even with the waist point outside range.waist. */
static int
inner_col(float v, const struct gauge *g)
{
	return 1 + to_cell(v, g->lo[0], g->hi[0], GAUGE_W - 2);
}

/* A motion's mark: the letter after '_' (step_right -> r), else its first letter. */
char
motion_panel_letter(const char *name)
{
	const char *u = strrchr(name, '_');

	return u != NULL && u[1] != '\0' ? u[1] : name[0] != '\0' ? name[0] : '?';
}

static void
draw_gauge(struct tui *T, const struct gauge *g, int x, int y, const char *label)
{
	const struct gp_config *c = T->cfg;
	const struct ctl_view *v = &T->view_s;
	char rows[GAUGE_H][GAUGE_W + 1];

	for (int r = 0; r < GAUGE_H; r++) {
		memset(rows[r], ' ', GAUGE_W);
		rows[r][GAUGE_W] = '\0';
		rows[r][0] = rows[r][GAUGE_W - 1] = '|';
	}
	/* threshold lines: ':' across for an across-axis condition, '-' for an up-axis one */
	for (int i = 0; i < c->nmotions; i++) {
		const struct cfg_motion *m = &c->motion[i];

		if (m->gesture)
			continue;  /* a hand speed: no place on the waist gauges */
		if (m->axis == g->ax) {
			int k = inner_col(m->value, g);

			for (int r = 0; r < GAUGE_H; r++)
				rows[r][k] = ':';
		} else if (m->axis == g->ay) {
			int r = GAUGE_H - 1 - to_cell(m->value, g->lo[1], g->hi[1], GAUGE_H);

			for (int k = 1; k < GAUGE_W - 1; k++)
				if (rows[r][k] == ' ')
					rows[r][k] = '-';
		}
	}
	for (int r = 0; r < GAUGE_H; r++)
		tui_str(T, y + r, x, GAUGE_W, ST_DIM, rows[r]);
	/* each motion's letter in its zone, reversed when it is the selected one */
	for (int i = 0; i < c->nmotions; i++) {
		const struct cfg_motion *m = &c->motion[i];
		int sel = v->motion == i, col, row;

		if (m->gesture || (m->axis != g->ax && m->axis != g->ay))
			continue;
		if (m->axis == g->ax) {
			col = m->op == CFG_OP_GT ? GAUGE_W - 2 : 1;
			row = GAUGE_H / 2;
		} else {
			col = GAUGE_W / 2;
			row = m->op == CFG_OP_GT ? 0 : GAUGE_H - 1;
		}
		tui_char(T, y + row, x + col, sel ? ST_REVERSE : ST_DIM, motion_panel_letter(m->name));
	}
	tui_char(T, y + GAUGE_H - 1 - to_cell(v->waist[g->ay], g->lo[1], g->hi[1], GAUGE_H),
	    x + inner_col(v->waist[g->ax], g), ST_MARK, 'o');
	if (T->L.motion.y + T->L.motion.h > y + GAUGE_H)
		tui_text(T, y + GAUGE_H, x, GAUGE_W, ST_DIM, "%s", label);
}

/* The clip line: "clip [###...] 1.53/2.03 s" and, right-aligned in its own 7 cells, the
 * cancel countdown or the heading.  The bar takes what the times leave of w (20 cells at
 * most, 4 at least), so the three never overwrite each other. */
int
motion_clip_line(char *out, size_t n, int w, double time, double length)
{
	char times[40];
	int tn = snprintf(times, sizeof times, "%4.2f/%4.2f s", time, length);
	int bw = w - 8 - 8 - tn, k, m = 0;

	bw = bw > 20 ? 20 : bw < 4 ? 4 : bw;
	if (length > 0.0)
		m = (int)lrint(time / length * bw);
	m = m < 0 ? 0 : m > bw ? bw : m;
	k = snprintf(out, n, "clip [");
	for (int i = 0; i < bw && (size_t)k + 1 < n; i++)
		out[k++] = i < m ? '#' : '.';
	if ((size_t)k < n)
		snprintf(out + k, n - (size_t)k, "] %s", times);
	return bw;
}

static void
draw_clip(struct tui *T, int x, int y, int w)
{
	const struct ctl_view *v = &T->view_s;
	char line[TUI_RUN_MAX];

	/* what the clip will do next: cancellable (until the commit point with
	 * motion.cancel_mode = commit), stopping at a foot plant, or turning */
	{
		char note[24] = "";
		const float deg = 57.29578f;

		if (v->cancel_left > 0.0)
			snprintf(note, sizeof(note), "%s", v->commit ? "until commit" : "cancel open");
		else if (v->stopping)
			snprintf(note, sizeof(note), "stopping");
		else if (v->turn != 0.0f)
			snprintf(note, sizeof(note), "turn %c %.0f deg/s", v->turn > 0.0f ? 'R' : 'L',
			    fabs((double)(v->turn * deg)));
		tui_text(T, y, x, w, v->motion >= 0 ? ST_BOLD : ST_DIM, "MOTION %-10s %-8s %s",
		    v->motion_name != NULL ? v->motion_name : "none",
		    ctl_playback_name(v->playback), note);
	}
	motion_clip_line(line, sizeof line, w, v->motion_time, v->motion_length);
	tui_str(T, y + 1, x, w - 7, ST_NORMAL, line);
	/* the countdown of the cancellable window, or else the heading (whole degrees, right
	 * of +z positive) */
	if (v->cancel_left > 0.0)
		tui_text(T, y + 1, x + w - 7, 7, ST_WARN, "%5.2f s", v->cancel_left);
	else
		tui_text(T, y + 1, x + w - 7, 7, ST_DIM, "hdg%+4d", motion_heading_deg(v->heading));
}

int
motion_heading_deg(float heading)
{
	/* rounded as an int, so -0.4 degrees is 0, not printf's "-0" */
	return (int)lround((double)heading * 57.29578);
}

void
motion_panel_draw(struct tui *T)
{
	const struct tui_rect *r = &T->L.motion;
	const struct cfg_box *b = &T->cfg->range_waist;
	const struct ctl_view *v = &T->view_s;
	int x = r->x + 1, w = r->w - 1;
	struct gauge top = { 0, 2, { b->min[0], b->min[2] }, { b->max[0], b->max[2] } };
	struct gauge side = { 2, 1, { b->min[2], b->min[1] }, { b->max[2], b->max[1] } };

	draw_clip(T, x, r->y, w);
	if (r->h < 2 + GAUGE_H)
		return;
	draw_gauge(T, &top, x, r->y + 2, "top  x>  z^");
	draw_gauge(T, &side, x + GAUGE_W + 1, r->y + 2, "side z>  y^");
	tui_str(T, r->y + 2, x + 2 * GAUGE_W + 3, w - 2 * GAUGE_W - 3, ST_NORMAL, "waist");
	for (int k = 0; k < 3; k++) {
		char buf[16] = { "xyz"[k], ' ' };

		*tui_fmt_num(buf + 2, (double)v->waist[k], 5, 2) = '\0';
		tui_str(T, r->y + 3 + k, x + 2 * GAUGE_W + 3, w - 2 * GAUGE_W - 3, ST_NORMAL, buf);
	}
	tui_str(T, r->y + 6, x + 2 * GAUGE_W + 3, w - 2 * GAUGE_W - 3, ST_DIM, "top|side");

}
