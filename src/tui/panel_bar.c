/* SPDX-License-Identifier: MIT */
/* panel_bar.c - the one-line key help and the status line, and the keys they describe:
 * quit, the replay timeline (pause, step, speed, loop, back to start) and the live keys
 * (recentre, reset). */
#include "tui/tui_curses.h"

const double tui_speeds[] = { 0.25, 0.5, 1.0, 2.0, 4.0 };
const int tui_nspeeds = (int)(sizeof tui_speeds / sizeof tui_speeds[0]);
static const char *const speed_names[] = { "x1/4", "x1/2", "x1", "x2", "x4" };

static const char *
help_text(int kind)
{
	switch (kind) {
	case TUI_REPLAY:
		return "q quit  ? help  v view  []{} orbit  spc pause  . step  +- speed  r start  l loop";
	case TUI_VIRTUAL:
		return "q quit  ? help  v view  []{} orbit  Tab hand  arrows PgUp PgDn move  1-5 bend";
	default:
		return "q quit  ? help  v view  []{} orbit  c recentre  z reset  K calibrate  glove A C";
	}
}

void
bar_panel_draw(struct tui *T)
{
	const struct tui_opts *o = T->o;
	int w = T->L.cols;
	double t = (double)T->frame * T->dt;

	tui_text(T, T->L.help_row, 0, w, ST_REVERSE, "%s", help_text(o->kind));
	/* Playing, the clock is enough (and fewer changing digits mean fewer bytes per frame
	 * over SSH); paused, the frame number too, to name the frame on screen. */
	if (o->kind == TUI_REPLAY && (T->paused || T->ended))
		tui_text(T, T->L.status_row, 0, w, ST_NORMAL,
		    "%.18s  %s%sframe %ld  t %.3f/%.1f s  %s  %s%s", o->title, T->note,
		    T->note[0] != '\0' ? "  " : "", T->frame, t, o->length, speed_names[T->speed_i],
		    T->ended ? "end" : "paused", T->loop ? " loop" : "");
	else if (o->kind == TUI_REPLAY)
		tui_text(T, T->L.status_row, 0, w, ST_NORMAL, "%.18s  %s%st %.2f/%.1f s  %s  %s%s",
		    o->title, T->note, T->note[0] != '\0' ? "  " : "", t, o->length,
		    speed_names[T->speed_i], "playing", T->loop ? " loop" : "");
	else
		tui_text(T, T->L.status_row, 0, w, ST_NORMAL, "%.18s  %s  %s", o->title,
		    T->ascii ? "ascii" : "braille", T->note);
}

static int
replay_key(struct tui *T, int ch)
{
	switch (ch) {
	case ' ':
		T->paused = !T->paused;
		return TUI_KEY_HANDLED;
	case '.':
		T->paused = 1;
		return TUI_KEY_HANDLED | TUI_KEY_STEP;
	case '+':
	case '=':
		if (T->speed_i + 1 < tui_nspeeds)
			T->speed_i++;
		return TUI_KEY_HANDLED;
	case '-':
		if (T->speed_i > 0)
			T->speed_i--;
		return TUI_KEY_HANDLED;
	case 'l':
		T->loop = !T->loop;
		return TUI_KEY_HANDLED;
	case 'r':
	case KEY_HOME:
		return TUI_KEY_HANDLED | TUI_KEY_RESTART;
	default:
		return 0;
	}
}

int
bar_panel_key(struct tui *T, int ch)
{
	if (ch == 'q' || ch == 'Q')
		return TUI_KEY_HANDLED | TUI_KEY_QUIT;
	if (T->o->kind == TUI_REPLAY)
		return replay_key(T, ch);
	if (ch == 'z')
		return TUI_KEY_HANDLED | TUI_KEY_RESET;
	if (ch == 'c' && T->o->kind == TUI_LIVE)
		return TUI_KEY_HANDLED | TUI_KEY_RECENTRE;
	return 0;
}
