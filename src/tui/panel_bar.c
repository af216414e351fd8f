/* SPDX-License-Identifier: MIT */
/* panel_bar.c - the one-line key help and the status line, and the keys they describe:
 * quit, the replay timeline (pause, step, speed, loop, back to start) and the live keys
 * (recentre, reset). */
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

/* The status line: the title gets the room the rest leaves, cut with "..." when it
 * does not fit (at least 8 cells of it stay). */
static void
status_line(struct tui *T, const char *rest)
{
	const char *title = T->o->title;
	int w = T->L.cols, n = (int)strlen(title), room = w - (int)strlen(rest) - 2;

	if (room < 8)
		room = 8;
	if (n <= room)
		tui_text(T, T->L.status_row, 0, w, ST_NORMAL, "%s  %s", title, rest);
	else
		tui_text(T, T->L.status_row, 0, w, ST_NORMAL, "%.*s...  %s", room - 3, title, rest);
}

void
bar_panel_draw(struct tui *T)
{
	const struct tui_opts *o = T->o;
	int w = T->L.cols;
	double t = (double)T->frame * T->dt;
	char rest[256];

	tui_text(T, T->L.help_row, 0, w, ST_REVERSE, "%s", help_text(o->kind));
	if (o->kind == TUI_REPLAY && T->prompt_on) {
		tui_text(T, T->L.status_row, 0, w, ST_BOLD, "go to time: %s_   (seconds or m:ss; "
		    "Enter goes, Esc cancels; 0 to %.1f s)", T->prompt, o->length);
		return;
	}
	/* Playing, the clock is enough (and fewer changing digits mean fewer bytes per frame
	 * over SSH); paused, the frame number too, to name the frame on screen. */
	if (o->kind == TUI_REPLAY && (T->paused || T->ended))
		snprintf(rest, sizeof rest, "%s%sframe %ld  t %.3f/%.1f s  %s  %s%s", T->note,
		    T->note[0] != '\0' ? "  " : "", T->frame, t, o->length, speed_names[T->speed_i],
		    T->ended ? "end" : "paused", T->loop ? " loop" : "");
	else if (o->kind == TUI_REPLAY)
		snprintf(rest, sizeof rest, "%s%st %.2f/%.1f s  %s  %s%s", T->note,
		    T->note[0] != '\0' ? "  " : "", t, o->length, speed_names[T->speed_i], "playing",
		    T->loop ? " loop" : "");
	else
		snprintf(rest, sizeof rest, "%s  %s", T->ascii ? "ascii" : "braille", T->note);
	status_line(T, rest);
}

int
bar_parse_time(const char *s, double *t)
{
	double min = 0.0, sec;
	char *end;
	const char *colon = strchr(s, ':');

	if (*s == '\0')
		return -1;
	if (colon != NULL) {
		long mm = strtol(s, &end, 10);

		if (end != colon || mm < 0 || colon == s)
			return -1;
		min = (double)mm;
		s = colon + 1;
		if (!(s[0] >= '0' && s[0] <= '5' && s[1] >= '0' && s[1] <= '9'))
			return -1;  /* m:ss: two digits of seconds, below 60 */
	}
	if (!((*s >= '0' && *s <= '9') || *s == '.'))
		return -1;
	sec = strtod(s, &end);
	if (*end != '\0' || end == s || !(sec >= 0.0))
		return -1;
	*t = 60.0 * min + sec;
	return 0;
}

/* The frame of time t, as the status line counts frames (t = frame / rate). */
static long
frame_at(const struct tui *T, double t)
{
	return (long)floor(t / T->dt + 0.5);
}

int
bar_prompt_key(struct tui *T, int ch)
{
	size_t n = strlen(T->prompt);
	double t;

	if (ch == 27 || ch == 'q') {
		T->prompt_on = 0;
		return TUI_KEY_HANDLED;
	}
	if (ch == KEY_BACKSPACE || ch == 127 || ch == 8) {
		if (n > 0)
			T->prompt[n - 1] = '\0';
		return TUI_KEY_HANDLED;
	}
	if (ch == '\r' || ch == '\n' || ch == KEY_ENTER) {
		T->prompt_on = 0;
		if (bar_parse_time(T->prompt, &t) != 0) {
			snprintf(T->note, sizeof T->note, "not a time: '%s' (seconds, or m:ss)",
			    T->prompt);
			return TUI_KEY_HANDLED;
		}
		T->note[0] = '\0';
		T->seek_to = frame_at(T, t);
		return TUI_KEY_HANDLED | TUI_KEY_SEEK;
	}
	if (((ch >= '0' && ch <= '9') || ch == '.' || ch == ':') && n + 1 < sizeof T->prompt) {
		T->prompt[n] = (char)ch;
		T->prompt[n + 1] = '\0';
	}
	return TUI_KEY_HANDLED;
}

/* Seek by sec seconds from the frame on screen. */
static int
seek_by(struct tui *T, double sec)
{
	T->seek_to = T->frame + frame_at(T, sec);
	return TUI_KEY_HANDLED | TUI_KEY_SEEK;
}

static int
replay_key(struct tui *T, int ch)
{
	switch (ch) {
	case ' ':
		if (T->ended) {  /* at the end: play again from the start */
			T->paused = 0;
			return TUI_KEY_HANDLED | TUI_KEY_RESTART;
		}
		T->paused = !T->paused;
		return TUI_KEY_HANDLED;
	case '.':
		T->paused = 1;
		return TUI_KEY_HANDLED | TUI_KEY_STEP;
	case ',':
		T->paused = 1;
		T->seek_to = T->frame - 1;
		return TUI_KEY_HANDLED | TUI_KEY_SEEK;
	case KEY_LEFT:
		return seek_by(T, -1.0);
	case KEY_RIGHT:
		return seek_by(T, 1.0);
	case KEY_PPAGE:
		return seek_by(T, -10.0);
	case KEY_NPAGE:
		return seek_by(T, 10.0);
	case KEY_END:
		T->seek_to = LONG_MAX;
		return TUI_KEY_HANDLED | TUI_KEY_SEEK;
	case 'g':
		T->prompt_on = 1;
		T->prompt[0] = '\0';
		return TUI_KEY_HANDLED;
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
