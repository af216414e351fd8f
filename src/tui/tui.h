/* SPDX-License-Identifier: MIT */
/* tui.h - the terminal program: one loop wiring a glove source to ctl_step and to the
 * screen, with a wall clock and a frame cap (or, for tests and benchmarks, no clock). */
#ifndef GP_TUI_H
#define GP_TUI_H

#include <stdio.h>

#include "core/step/ctl.h"
#include "input/source.h"

struct virtual_glove;

enum tui_kind {
	TUI_REPLAY,   /* a trace with a timeline: pause, step, speed, loop, back to start */
	TUI_LIVE,     /* real gloves: recentre and reset */
	TUI_VIRTUAL   /* the keyboard and mouse glove */
};

struct tui_opts {
	const char *cmd;      /* subcommand name, for messages: "demo", "replay", ... */
	int kind;             /* enum tui_kind */
	const char *title;    /* shown in the status line: the trace's file name, "P5", ... */
	const char *note;     /* first status message, or NULL */
	int ascii;            /* force ASCII lines even in a UTF-8 locale */
	int fps;              /* frame cap, 1..240 */
	int loop;             /* replay: start over at the end */
	int paused;           /* replay: start paused on frame 0 */
	int no_clock;         /* step and render every frame back to back, quit at the end */
	long frames;          /* no_clock: quit after this many composed frames (0: no limit) */
	double rate;          /* control steps per second (replay.rate) */
	double length;        /* replay: seconds of trace; 0 for live sources */
	FILE *log;            /* diagnostics, or NULL to drop them; never the screen */
	FILE *dump;           /* hidden --dump-state: one line per stepped frame, or NULL */
	struct virtual_glove *vg;  /* TUI_VIRTUAL: the glove the keys and mouse move */
	/* every sample the source emits, as emitted (before recentring), or NULL; a non-zero
	 * return ends the session (record: the trace could not be written) */
	int (*tap)(void *ctx, const struct glove_sample *s, const char *raw);
	void *tap_ctx;
	const char *config;   /* --config FILE or NULL: where `K` (calibrate) saves */
	/* replay: reopen the source at t = 0; returns 0 or a negative gp_code */
	int (*restart)(void *ctx, struct glove_source **src);
	/* `K` saved a calibration: take its keys into the model, which the caller owns (the
	 * loop never changes the model itself); NULL keeps the old one until a restart */
	void (*recalibrate)(void *ctx, const struct gp_config *cfg);
	void *ctx;
	/* called after every control step with what was fed and what came out (the --vmc
	 * and --osc streams), or NULL */
	void (*on_step)(void *ctx, double t, const struct glove_sample *const glove[2],
	    const struct ctl_pose *pose, const struct ctl_view *view);
	void *step_ctx;
};

/* Whether this process can show the screen: a terminal that is not TERM=dumb.  On failure
 * writes the reason into why and returns 0 (the caller exits 2). */
int tui_can_run(char *why, size_t n);

/* Run until the user quits, a signal asks to stop, or (no_clock) the trace ends.  The
 * terminal is always restored.  Returns an exit status (0, or 1 on a runtime failure). */
int tui_run(const struct tui_opts *o, const struct ctl_model *m, struct ctl_state *s,
    struct glove_source *src);

/* One line of --dump-state for a view: "FRAME T control L R active_leg motion playback",
 * using the names headless output prints, then extra when it is not NULL or "" (live:
 * "sample DT" or "idle DT", what made the step and its dt in seconds). */
void tui_dump_line(FILE *f, long frame, const struct ctl_view *v, const char *extra);

#endif
