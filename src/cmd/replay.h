/* SPDX-License-Identifier: MIT */
/* replay.h - `glovepup replay` in two parts: replay.c, the options and the headless JSON
 * replay, and replay_full.c, the TUI player and the --vmc/--osc streams. */
#ifndef GP_CMD_REPLAY_H
#define GP_CMD_REPLAY_H

#include "cmd/run.h"
#include "core/base/err.h"
#include "output/stream.h"

struct replay_opts {
	int headless;
	int json;              /* --output json (1) or none (0) */
	const char *joints;    /* --joints spec */
	int heading;           /* --heading */
	const char *config;    /* --config FILE or NULL */
	int raw;               /* --raw: enum p5_raw_mode */
	const char *path;
	struct stream_opts stream; /* --vmc, --vmc-no-bundle, --osc */
	double stream_rate;    /* frames per second sent; -1: the replay rate; 0: unpaced */
};

/* `replay --help`, the text of both forms. */
extern const char replay_usage[];

/* What a headless replay sends besides its JSON, every frame before the frame's JSON:
 * open once the run is loaded (a gp_code with *err on failure), frame, close. */
struct replay_send {
	int (*open)(void *ctx, const struct run *r, struct gp_error *err);
	void (*frame)(void *ctx, const struct run *r);
	void (*close)(void *ctx);
	void *ctx;
};

/* The headless replay of o (argv0 for messages), with send NULL or the streams; returns
 * the exit status. */
int replay_headless(const char *argv0, const struct replay_opts *o,
    const struct replay_send *send);

/* The terminal and streaming parts (replay_full.c). */
/* replay without --headless: the trace in the TUI */
int replay_tui(int argc, char **argv);
/* replay --headless with --vmc or --osc */
int replay_streams(const char *argv0, const struct replay_opts *o);

#endif
