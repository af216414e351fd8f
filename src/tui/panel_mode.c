/* panel_mode.c - the mode panel: control family, each hand's mode, the active leg, and
 * the reasons the control core gave, plus the waist-engagement meter. */
#include <math.h>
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

void
mode_panel_draw(struct tui *T)
{
	const struct tui_rect *r = &T->L.mode;
	const struct ctl_view *v = &T->view_s;
	static const char legs[3] = { '-', 'L', 'R' };
	int x = r->x + 1, w = r->w - 1, filled;
	char bar[11];

	tui_text(T, r->y, x, w, ST_TITLE, "MODE %-8s  active leg %c", ctl_family_name(v->family),
	    legs[v->active_leg >= 0 && v->active_leg <= 1 ? v->active_leg + 1 : 0]);
	tui_text(T, r->y + 1, x, w, ST_NORMAL, "%s", v->reason[0]);
	for (int i = 0; i < 2; i++) {
		const char *hn = ctl_hand_name(v->hand[i]);

		tui_text(T, r->y + 2 + i, x, w, i ? ST_RIGHT : ST_LEFT, "%c %-4s %s", i ? 'R' : 'L',
		    hn, after_name(v->reason[1 + i], hn));
	}
	filled = (int)lrintf(v->engage_progress * 10.0f);
	filled = filled < 0 ? 0 : filled > 10 ? 10 : filled;
	for (int k = 0; k < 10; k++)
		bar[k] = k < filled ? '#' : '.';
	bar[10] = '\0';
	tui_text(T, r->y + 4, x, w, ST_DIM, "together [%s] %3.0f deg %4.2f %4.2f m/s", bar,
	    (double)(v->hands_angle * 57.2957795f), (double)v->speed[0], (double)v->speed[1]);
}
