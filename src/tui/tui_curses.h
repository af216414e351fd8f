/* SPDX-License-Identifier: MIT */
/* tui_curses.h - the one header that includes curses, and the TUI's internal state shared
 * by the loop, the panels and the painter.
 *
 * A frame is composed first, without curses: the figure is rasterised into a canvas and
 * each panel's _draw writes text runs into a list.  The painter compares that with what
 * the last paint drew (the previous run list, and a copy of the figure cells on screen),
 * makes curses calls only for what differs, and skips wnoutrefresh/doupdate entirely when
 * nothing does.  Panel _key handlers return TUI_KEY_* flags and never draw. */
#ifndef GP_TUI_CURSES_H
#define GP_TUI_CURSES_H

#define NCURSES_WIDECHAR 1
#include <curses.h>

#include <stdint.h>

#include "core/step/ctl.h"
#include "core/step/liveclock.h"
#include "tui/canvas.h"
#include "tui/figure.h"
#include "tui/proj.h"
#include "tui/term.h"
#include "tui/tui.h"

#define TUI_MIN_COLS 80
#define TUI_MIN_ROWS 24
#define TUI_SIDE_COLS 44    /* the panel column on the right, at 80 columns */
/* default orbit pitch: level, the cheapest view to send (the grid is one ground line) */
#define TUI_ELEVATION 0.0f
#define TUI_GLOVE_ROWS 10
#define TUI_MODE_ROWS 5
#define TUI_MAX_RUNS 160
#define TUI_RUN_MAX 160
#define TUI_CTRL_L 12       /* redraw everything, as in every curses program */
#define TUI_CLIP_FRAMES 240 /* steps the clip percentage is taken over: 4 s at 60 Hz */

/* Text styles, mapped to colours and attributes by the painter; every one stays readable
 * on a monochrome terminal (bold, reverse, dim). */
enum tui_style { ST_NORMAL, ST_DIM, ST_BOLD, ST_TITLE, ST_OK, ST_WARN, ST_LEFT, ST_RIGHT,
	ST_MARK, ST_REVERSE, ST_COUNT };

/* Key handler results. */
enum tui_key_flag {
	TUI_KEY_HANDLED = 1, TUI_KEY_QUIT = 2, TUI_KEY_RESTART = 4, TUI_KEY_RESET = 8,
	TUI_KEY_STEP = 16, TUI_KEY_RECENTRE = 32, TUI_KEY_RESHAPE = 64,
	TUI_KEY_SEEK = 128    /* replay: go to frame seek_to */
};

struct tui_run {
	short y, x, w;        /* w: pad with spaces to this width (0 = the text's own) */
	short len;            /* strlen(s) */
	unsigned char style;
	unsigned char ascii;  /* s is printable ASCII: one byte a cell */
	char s[TUI_RUN_MAX];
};

struct tui_rect { int x, y, w, h; };

struct tui_layout {
	int cols, rows, too_small;
	struct tui_rect fig, glove[2], mode, motion;
	int help_row, status_row;
};

struct tui {
	const struct tui_opts *o;
	struct tui_term term;  /* the real terminal; curses writes to term.out */
	const struct ctl_model *model;
	const struct gp_config *cfg;
	const struct skel *skel;
	struct glove_source *src;
	/* presentation state (keys change it) */
	int view;
	float yaw, pitch;     /* orbit, radians */
	float cam[2];         /* x, z the camera looks at; follows the pelvis in jumps */
	int paused, speed_i, loop, ascii, colour;
	int help;             /* the help overlay is up */
	/* simulation */
	long frame;           /* ctl steps done */
	double dt;
	/* live: a step on each sample as it arrives (core/step/liveclock.h), on the wall clock
	 * from t0 (the first poll); off: fixed-rate steps (replay, demo, virtual) */
	int per_sample;
	double t0;
	struct lclock lc;
	struct ctl_state *state;
	int ended;            /* replay reached the end (and does not loop) */
	long seek_to;         /* TUI_KEY_SEEK: the frame to go to */
	int prompt_on;        /* replay: `g` is reading a time into prompt[] */
	char prompt[16];
	int quit;             /* the tap asked to stop */
	struct glove_sample glove[2];
	int have[2];
	int count[2];         /* samples in the current rate window */
	float rate[2];        /* samples per second over the last full window */
	double rate_t0;
	float offset[2][3];   /* recentring: added to raw positions */
	unsigned prev_buttons[2];
	struct ctl_pose pose;
	struct ctl_view view_s;
	/* composition */
	struct tui_layout L;
	struct canvas cv;
	struct figure fig;
	struct proj pj;
	int nruns, prev_nruns;
	struct tui_run *runs, *prev_runs;  /* this frame's and the last paint's (swapped) */
	struct tui_run run_buf[2][TUI_MAX_RUNS];
	int force;            /* repaint everything: first frame, resize, SIGCONT */
	int clear;            /* and clear the terminal first: what it shows is unknown */
	int prev_x0, prev_y0, prev_x1, prev_y1; /* screen cells the figure lit last paint */
	/* what each figure cell shows on screen, as the canvas holds it: braille dot bits (or
	 * the ASCII glyph) and ink, both 0 for blank */
	uint8_t shown_dot[CANVAS_MAX_ROWS][CANVAS_MAX_COLS];
	uint8_t shown_ink[CANVAS_MAX_ROWS][CANVAS_MAX_COLS];
	char note[128];
	/* calibration quality (calib_quality.c): bit `side` of clip_ring[i] is set when that
	 * hand was outside its workspace in the i-th of the last TUI_CLIP_FRAMES steps */
	unsigned char clip_ring[TUI_CLIP_FRAMES];
	int clip_pos, clip_frames, clip_count[2];
	long composed;        /* frames composed */
	long paints;          /* frames actually painted (the composed frame changed) */
};

/* loop.c: after a SIGWINCH, curses resized to the terminal and a full repaint (with a
 * clear) asked for; returns whether there was one */
int tui_take_winch(struct tui *T);

/* text runs (compose.c) */
void tui_text(struct tui *T, int y, int x, int w, int style, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;
void tui_char(struct tui *T, int y, int x, int style, char ch);
void tui_str(struct tui *T, int y, int x, int w, int style, const char *s);
char *tui_fmt_num(char *p, double v, int width, int dec);
void tui_layout_compute(struct tui_layout *L, int cols, int rows);
void tui_compose(struct tui *T);
/* Paint what changed; returns 0 when nothing did (and nothing was sent). */
int tui_paint(struct tui *T);

/* panels: _draw composes from const state, _key returns TUI_KEY_* flags */
void figure_panel_draw(struct tui *T);
int figure_panel_key(struct tui *T, int ch);
void glove_panel_draw(struct tui *T, int side);
void mode_panel_draw(struct tui *T);
/* A core reason in at most w cells: in form (CTL_TEXT_LONG or _BARE) when it fits, else
 * its short form, cut only at a clause or word boundary; returns the length. */
size_t mode_reason_fit(char *out, size_t n, const struct ctl_reason *r, int form, int w);

/* A heading in radians as the motion panel shows it: whole degrees, right of +z positive,
 * and 0 for anything that rounds to it (never "-0"). */
int motion_heading_deg(float heading);
/* The clip line in at most w cells, its last 8 left for the countdown or heading: the
 * bar's width is returned (the times and "s" always whole). */
int motion_clip_line(char *out, size_t n, int w, double time, double length);
void motion_panel_draw(struct tui *T);
char motion_panel_letter(const char *motion_name);  /* its mark in the gauges */
void help_panel_draw(struct tui *T);
int help_panel_key(struct tui *T, int ch);
void bar_panel_draw(struct tui *T);
int bar_panel_key(struct tui *T, int ch);
/* The `g` prompt's keys while it is open (it takes every key). */
int bar_prompt_key(struct tui *T, int ch);
/* "12.5", "90" or "1:30.5" as seconds into *t; 0, or -1 for anything else. */
int bar_parse_time(const char *s, double *t);
int virtual_panel_key(struct tui *T, int ch, const MEVENT *mev);
/* calib_quality.c: note each step's clamps; the percentage of recent steps a hand clipped;
 * `K` redoes one calibration step in place (the wizard on this screen and source) */
void calib_quality_note(struct tui *T);
int calib_quality_pct(const struct tui *T, int side);
int calib_quality_key(struct tui *T, int ch);

/* endwin(), then a cleared screen where the terminal has no alternate screen to leave. */
void tui_endwin(void);

extern const double tui_speeds[];
extern const int tui_nspeeds;

#endif
