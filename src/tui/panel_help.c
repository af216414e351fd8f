/* SPDX-License-Identifier: MIT */
/* panel_help.c - the help overlay (`?` or F1): every key of the view in use, how to
 * reach waist control and the motions, and what the gauges' letters mean.  It covers the
 * figure and the panels (the help and status lines stay) until a key closes it. */
#include <string.h>

#include "tui/tui_curses.h"

/* "KEYS\twhat", two a line in columns of 11 and 26 cells: a line fits 80. */
static const char *const common_keys[] = {
	"q\tquit", "? F1\tthis help; any key closes",
	"v V\tnext, previous view", "[ ]\torbit the view 15 deg",
	"{ }\ttilt the view 15 deg", "o\tback to the view's angles",
	"Ctrl-L\tredraw the screen", NULL,
};

static const char *const replay_keys[] = {
	"space\tpause or resume", "l\tloop on or off",
	", .\tstep one frame back, on", "+ -\tfaster, slower (x1/4..x4)",
	"Left Right\t1 s back, on", "PgUp PgDn\t10 s back, on",
	"g\tgo to a time: 12.5, 1:30", "r Home End\tframe 0, the last frame",
	"space\tat the end: play again", NULL,
};

static const char *const live_keys[] = {
	"c\trecentre both gloves", "z\treset the character",
	"glove A\trecentre that glove", "glove C\treset the character",
	"K\tredo the calibration sweep", NULL,
};

static const char *const virtual_keys[] = {
	"Tab\tcycle left, right, both", "Left Right\tmove along x",
	"Up Down\tmove forward, back (z)", "PgUp PgDn\tmove up, down (y)",
	"f\tthrust: punch, kick", "y p r\tyaw, pitch, roll +15 deg",
	"Y P R\tyaw, pitch, roll -15 deg", "1 .. 5\tbend thumb .. pinky",
	"0\tcentre both hands", "z\treset character, centre",
	"mouse drag\tmove in the screen plane", "K\tredo the calibration sweep", NULL,
};

/* Lines after the keys: how to reach the body's other control families, and the
 * panels' marks; the motions' letters follow the "letters" line. */
static const char *const how_to[] = {
	"Fingers choose each hand's mode: thumb bent sync, index bent arm, else leg.",
	"Waist control: move both hands the same way at once (the 'together' meter",
	"fills); the waist point o then follows them.",
	"Motions: in waist control push o past a threshold (: or - in a gauge) and",
	"that motion plays once; moving o back to where you began cancels it.",
	"Punch, kick: thrust one hand forward fast, in arm mode or in leg mode.",
	"Gauges: top x> z^, side z> y^; a letter is the motion of its zone, reversed",
	NULL,
};

static int
key_len(const char *e)
{
	const char *p = strchr(e, '\t');

	return p != NULL ? (int)(p - e) : (int)strlen(e);
}

static const char *
what(const char *e)
{
	const char *p = strchr(e, '\t');

	return p != NULL ? p + 1 : "";
}

static int
draw_pairs(struct tui *T, const char *const *keys, int y, int w)
{
	for (int i = 0; keys[i] != NULL; i += 2) {
		const char *a = keys[i], *b = keys[i + 1];

		tui_text(T, y++, 0, w, ST_NORMAL, " %-10.*s %-26s %-10.*s %s", key_len(a), a,
		    what(a), b != NULL ? key_len(b) : 0, b != NULL ? b : "", b != NULL ? what(b) : "");
		if (b == NULL)
			break;
	}
	return y;
}

/* "letter name" for every motion of the table, on as many lines as it takes. */
static int
draw_letters(struct tui *T, int y, int w, int last)
{
	const struct gp_config *c = T->cfg;
	char line[TUI_RUN_MAX];
	int n = 0;

	n = snprintf(line, sizeof line, "while it plays:");
	for (int i = 0; i < c->nmotions; i++) {
		char one[48];
		int k;

		if (c->motion[i].gesture)
			continue;  /* no zone in the gauges */
		k = snprintf(one, sizeof one, " %c %s", motion_panel_letter(c->motion[i].name),
		    c->motion[i].name);

		if (n + k >= w - 1 && y < last) {
			tui_str(T, y++, 0, w, ST_NORMAL, line);
			n = snprintf(line, sizeof line, "    ");
		}
		if (n + k < (int)sizeof line)
			n += snprintf(line + n, sizeof line - (size_t)n, "%s", one);
	}
	tui_str(T, y++, 0, w, ST_NORMAL, line);
	return y;
}

void
help_panel_draw(struct tui *T)
{
	static const char *const names[] = { "demo and replay", "live", "virtual" };
	int w = T->L.cols, last = T->L.help_row - 1, y = 0;
	int kind = T->o->kind >= 0 && T->o->kind <= TUI_VIRTUAL ? T->o->kind : TUI_LIVE;

	tui_text(T, y++, 0, w, ST_REVERSE, " HELP: the keys of %s", names[kind]);
	y = draw_pairs(T, common_keys, y, w);
	y = draw_pairs(T, kind == TUI_REPLAY ? replay_keys : kind == TUI_VIRTUAL ? virtual_keys :
	    live_keys, y, w);
	for (int i = 0; how_to[i] != NULL && y < last; i++)
		tui_str(T, y++, 0, w, ST_NORMAL, how_to[i]);
	if (y < last)
		y = draw_letters(T, y, w, last);
	if (y <= last)
		tui_str(T, y++, 0, w, ST_NORMAL, "Glove panels: * is the hand in its workspace box, "
		    "! outside it.");
	while (y <= last)
		tui_str(T, y++, 0, w, ST_NORMAL, "");
}

int
help_panel_key(struct tui *T, int ch)
{
	int opener = ch == '?' || ch == KEY_F(1);

	if (!T->help) {
		if (!opener)
			return 0;
		T->help = 1;
		T->force = 1;  /* the whole screen changes: erase it, as on a resize */
		return TUI_KEY_HANDLED;
	}
	/* any key closes it; ? F1 and Esc only that, any other also does its own work */
	T->help = 0;
	T->force = 1;
	return opener || ch == 27 ? TUI_KEY_HANDLED : 0;
}
