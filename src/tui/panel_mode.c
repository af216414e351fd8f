/* SPDX-License-Identifier: MIT */
/* panel_mode.c - the mode panel: control family, each hand's mode, the active leg, and
 * the reasons the control core gave, plus the waist-engagement meter. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "tui/tui_curses.h"

/* The core's reasons start with the mode's name ("leg: index 0.00 ..."): the panel
 * already shows it, so skip that prefix to leave room for the numbers. */
static const char *
after_name(const char *reason, const char *name)
{
	size_t n = strlen(name);

	if (strncmp(reason, name, n) == 0 && reason[n] == ':')
		return reason + n + (reason[n + 1] == ' ' ? 2 : 1);
	return reason;
}

/* The short form of a reason: the same words, shorter, in order.  Each long phrase the
 * core writes (src/core/ctl_view.c) that has a shorter one; the rest is kept. */
static const char *const shorter[][2] = {
	{ "position: ", "" }, { "waist: ", "" }, { "motion: ", "" },
	{ "hands not moving together, ", "not together " }, { "hands moving together, ", "together " },
	{ " and ", " " }, { " m/s, engaging", " m/s engaging" },
	{ ", waist control off", "" }, { " cancelled, back where it started", " cancelled" },
	{ "waist released, easing to neutral", "released, easing" },
	{ "one hand moving alone, releasing", "one hand alone, releasing" },
	{ "glove lost, its limbs hold their last target", "glove lost, limbs hold" },
	{ "waist control drives the body", "waist drives the body" },
	{ " drives the body (bend index for the arm)", " drives, index: arm" },
	{ " plays, index bent drives the arm", " plays, index: arm" },
	{ "planted: ", "" }, { " leg waits for the other hand to rest", " leg waits" },
	{ " straight", "" }, { "thumb bent ", "thumb " }, { "index bent ", "index " },
	{ " cancelled, waist back within ", " cancelled, back in " },
	{ ", playing backward", ", backward" }, { ", cancellable ", ", cancel " },
	{ ", cycle ", " cycle " },
};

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
mode_reason_fit(char *out, size_t n, const char *reason, int w)
{
	size_t len = strlen(reason), o = 0;

	if (n == 0)
		return 0;
	if (w < 0)
		w = 0;
	if (len <= (size_t)w && len < n) {
		memcpy(out, reason, len + 1);
		return len;
	}
	/* the short form: one pass, replacing each long phrase where it starts */
	for (const char *p = reason; *p != '\0' && o + 1 < n;) {
		size_t k, m = 0;

		for (k = 0; k < sizeof shorter / sizeof shorter[0]; k++) {
			m = strlen(shorter[k][0]);
			if (strncmp(p, shorter[k][0], m) == 0)
				break;
		}
		if (k < sizeof shorter / sizeof shorter[0]) {
			size_t r = strlen(shorter[k][1]);

			if (o + r >= n)
				break;
			memcpy(out + o, shorter[k][1], r);
			o += r, p += m;
		} else {
			out[o++] = *p++;
		}
	}
	o = cut_at_boundary(out, o, (size_t)w);
	out[o] = '\0';
	return o;
}

void
mode_panel_draw(struct tui *T)
{
	const struct tui_rect *r = &T->L.mode;
	const struct ctl_view *v = &T->view_s;
	static const char legs[3] = { '-', 'L', 'R' };
	int x = r->x + 1, w = r->w - 1, filled;
	char bar[11], fit[TUI_RUN_MAX], why[CTL_REASON_MAX];

	tui_text(T, r->y, x, w, ST_TITLE, "MODE %-8s  active leg %c", ctl_family_name(v->family),
	    legs[v->active_leg >= 0 && v->active_leg <= 1 ? v->active_leg + 1 : 0]);
	/* Frame 0 is the state at rest, before the first step: the glove panels already
	 * show the samples of t = 0, which the core has not read yet, so its reasons
	 * ("glove absent") would contradict them. */
	if (T->frame == 0)
		snprintf(fit, sizeof fit, "at rest: the first step reads the gloves");
	else
		mode_reason_fit(fit, sizeof fit, ctl_view_reason(v, 0, why, sizeof why), w);
	tui_str(T, r->y + 1, x, w, ST_NORMAL, fit);
	for (int i = 0; i < 2; i++) {
		const char *hn = ctl_hand_name(v->hand[i]);

		if (T->frame == 0)
			snprintf(fit, sizeof fit, "at rest");
		else
			mode_reason_fit(fit, sizeof fit,
			    after_name(ctl_view_reason(v, 1 + i, why, sizeof why), hn), w - 7);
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
