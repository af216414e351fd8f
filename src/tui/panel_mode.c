/* SPDX-License-Identifier: MIT */
/* panel_mode.c - the mode panel: control family, each hand's mode, the active leg, and
 * the reasons the control core gave (as codes: the panel picks the long text when it
 * fits, else the short one), plus the waist-engagement meter. */
#include <math.h>
#include <stdio.h>

#include "tui/tui_curses.h"

/* Cut s (len bytes) to at most w cells at a clause (", ") or else a word boundary, never
 * inside a word; a clause boundary only when it keeps half the room.  Returns the length. */
static size_t
cut_at_boundary(const char *s, size_t len, size_t w)
{
	size_t word = 0;

	if (len <= w)
		return len;
	for (size_t i = w; i > 0; i--) {
		if (s[i] == ',' && 2 * i >= w)
			return i;
		if (s[i] == ' ' && word == 0)
			word = i;
	}
	while (word > 0 && (s[word - 1] == ',' || s[word - 1] == ' '))
		word--;
	return word;
}

size_t
mode_reason_fit(char *out, size_t n, const struct ctl_reason *r, int form, int w)
{
	size_t len;

	if (n == 0)
		return 0;
	if (w < 0)
		w = 0;
	len = ctl_reason_text(r, form, out, n);
	if (len <= (size_t)w && len + 1 < n)
		return len;
	len = cut_at_boundary(out, ctl_reason_text(r, CTL_TEXT_SHORT, out, n), (size_t)w);
	out[len] = '\0';
	return len;
}

void
mode_panel_draw(struct tui *T)
{
	const struct tui_rect *r = &T->L.mode;
	const struct ctl_view *v = &T->view_s;
	static const char legs[3] = { '-', 'L', 'R' };
	int x = r->x + 1, w = r->w - 1, filled;
	char bar[11], fit[TUI_RUN_MAX];
	struct ctl_reason why;

	tui_text(T, r->y, x, w, ST_TITLE, "MODE %-8s  active leg %c", ctl_family_name(v->family),
	    legs[v->active_leg >= 0 && v->active_leg <= 1 ? v->active_leg + 1 : 0]);
	/* Frame 0 is the state at rest, before the first step: the glove panels already
	 * show the samples of t = 0, which the core has not read yet, so its reasons
	 * ("glove absent") would contradict them. */
	if (T->frame == 0) {
		snprintf(fit, sizeof fit, "at rest: the first step reads the gloves");
	} else {
		ctl_view_why(v, 0, &why);
		mode_reason_fit(fit, sizeof fit, &why, CTL_TEXT_LONG, w);
	}
	tui_str(T, r->y + 1, x, w, ST_NORMAL, fit);
	for (int i = 0; i < 2; i++) {
		const char *hn = ctl_hand_name(v->hand[i]);

		if (T->frame == 0) {
			snprintf(fit, sizeof fit, "at rest");
		} else {
			/* the line shows the hand's mode already: the bare form leaves room */
			ctl_view_why(v, 1 + i, &why);
			mode_reason_fit(fit, sizeof fit, &why, CTL_TEXT_BARE, w - 7);
		}
		tui_text(T, r->y + 2 + i, x, w, i ? ST_RIGHT : ST_LEFT, "%c %-4s %s", i ? 'R' : 'L',
		    hn, fit);
	}
	filled = (int)lrintf(v->engage_progress * 10.0f);
	filled = filled < 0 ? 0 : filled > 10 ? 10 : filled;
	for (int k = 0; k < 10; k++)
		bar[k] = k < filled ? '#' : '.';
	bar[10] = '\0';
	tui_text(T, r->y + 4, x, w, ST_DIM, "together [%s] %3.0f deg %4.2f %4.2f m/s", bar,
	    (double)(v->hands_angle * 57.2957795f), (double)v->speed[0], (double)v->speed[1]);
}
