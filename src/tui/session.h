/* SPDX-License-Identifier: MIT */
/* session.h - what every interactive subcommand (demo, replay, virtual, live) shares:
 * options (parsed by src/cmd/session_opts.c), configuration, the character, a glove source, the loop, and teardown in
 * reverse order.  The subcommand files only choose the source. */
#ifndef GP_TUI_SESSION_H
#define GP_TUI_SESSION_H

#include "output/stream.h"

struct glove_sample;

/* The --help lines of the screen options live, virtual and demo take. */
#define SESSION_SCREEN_USAGE \
    "  --ascii        ASCII lines instead of braille\n" \
    "  --fps N        frame-rate cap (default 30)\n" \
    "  --log FILE     write diagnostics to FILE (never to the screen)\n" \
    "  -c, --config FILE  configuration file (see glovepup.conf(5))\n"

/* The --help lines of the stream and test options every interactive command takes. */
#define SESSION_STREAM_USAGE \
    "  --vmc[=HOST:PORT]  stream the pose over VMC (default 127.0.0.1:39539)\n" \
    "  --vmc-no-bundle    VMC messages one per datagram instead of one bundle\n" \
    "  --osc[=HOST:PORT]  stream gloves and modes over OSC (default 127.0.0.1:47110)\n" \
    "for tests and benchmarks (with the screen):\n" \
    "  --no-clock         step and draw every frame back to back, then quit\n" \
    "  --frames N         with --no-clock: quit after N frames\n" \
    "  --dump-state FILE  one line per frame: time, modes, active leg, motion\n"

enum session_source { SESSION_TRACE, SESSION_VIRTUAL, SESSION_P5, SESSION_DEVICE };

struct session_args {
	const char *cmd;          /* subcommand name for messages */
	int source;               /* enum session_source */
	const char *trace;        /* SESSION_TRACE: the file */
	const char *source_spec;  /* SESSION_DEVICE: the --source spec of a live source other
	                           * than the P5 (vmc, gamepad) */
	const char *config;       /* --config FILE or NULL */
	int ascii, fps, loop, paused, no_clock;
	long frames;              /* hidden --frames N (with --no-clock): stop after N frames */
	const char *log;          /* --log FILE or NULL */
	const char *dump;         /* hidden --dump-state FILE or NULL */
	const char *note;         /* first status message or NULL */
	struct stream_opts stream; /* --vmc, --vmc-no-bundle, --osc */
	/* every sample the source emits (tui_opts.tap), or NULL */
	int (*tap)(void *ctx, const struct glove_sample *s, const char *raw);
	void *tap_ctx;
};

/* Run the TUI for a; returns the exit status (2 for bad input, 1 runtime failure). */
int session_run(const struct session_args *a);

#endif
