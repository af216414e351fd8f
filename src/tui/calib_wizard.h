/* SPDX-License-Identifier: MIT */
/* calib_wizard.h - the `glovepup calibrate` wizard in the terminal: rest, sweep, fingers
 * and ranges steps over a live glove source, then saving the calibration keys. */
#ifndef GP_TUI_CALIB_WIZARD_H
#define GP_TUI_CALIB_WIZARD_H

#include "core/step/calib.h"
#include "core/format/config.h"

enum calib_step { CALIB_REST, CALIB_SWEEP, CALIB_FINGERS, CALIB_RANGES, CALIB_REVIEW,
	CALIB_NSTEPS };

struct calib_wizard_opts {
	const char *cmd;        /* "calibrate", for messages */
	const char *source;     /* "virtual", "p5" or "trace:FILE" */
	const char *save_path;  /* the configuration file the keys are saved into */
	const char *record;     /* --record FILE: the session as a trace with calib.* @meta */
	int only_step;          /* -1: every step; else one enum calib_step, then save */
	int ascii;
	double countdown;       /* seconds of "get ready" before a step records */
	const struct calib_opts *copts;
	const struct gp_config *cfg;  /* the configuration in use (durations included) */
	/* inline: after each refresh(), hand what curses wrote to the real terminal (the main
	 * TUI's curses writes into a buffer, see term.h); NULL when curses owns the terminal */
	void (*flush)(void *ctx);
	void *flush_ctx;      /* passed to flush and resized */
	/* inline: whether the terminal was resized since the last call (the main TUI takes
	 * SIGWINCH, so curses never reports KEY_RESIZE), after resizing curses to it; NULL
	 * when curses owns the terminal */
	int (*resized)(void *ctx);
};

/* "rest", "sweep", "fingers", "ranges", "review"; calib_step_parse returns -1 if unknown. */
const char *calib_step_name(int step);
int calib_step_parse(const char *name);

/* Run the wizard until the user saves (0) or quits (1 when nothing was saved); 2 for a
 * source that cannot be opened.  Messages go to stderr once the screen is closed. */
int calib_wizard_run(const struct calib_wizard_opts *o);

/* The same on the screen and source the main TUI already has open (its `K` key): one
 * step (o->only_step, `n` chooses another) and back.  The source is polled on its own
 * clock from t_base; *t_end gets the clock at return.  note gets a line for the status
 * bar.  Returns 1 when the calibration was saved, with the configuration as saved (the
 * old one with the measured and edited keys) in *saved. */
struct glove_source;
struct virtual_glove;
int calib_wizard_inline(const struct calib_wizard_opts *o, struct glove_source *src,
    struct virtual_glove *vg, double t_base, double *t_end, char *note, size_t n,
    struct gp_config *saved);

#endif
