/* SPDX-License-Identifier: MIT */
/* source.h - one interface for every glove source: the P5 driver, trace replay and the
 * virtual glove.  A source delivers docs/design.md §2 samples and never blocks. */
#ifndef GP_SOURCE_H
#define GP_SOURCE_H

#include "core/step/glove.h"

/* Receives each sample in arrival order (recording needs every one, not just the latest).
 * raw, when not NULL, is the device's undecoded report as text for docs/trace-format.md §2 raw lines. */
typedef void (*glove_emit_fn)(void *ctx, const struct glove_sample *s, const char *raw);

struct glove_source {
	const char *kind;   /* "p5", "trace", "virtual" */
	void *impl;
	/* Deliver every sample that arrived up to `now` (seconds on the caller's clock) through
	 * emit, without blocking.  Returns the number delivered, or a negative gp_code on a
	 * failure the caller should report (a disconnect is not one: it is a sample flag). */
	int (*poll)(struct glove_source *src, double now, glove_emit_fn emit, void *ctx);
	/* A file descriptor that poll(2) sees readable (POLLIN) when a sample may be waiting,
	 * or -1 when there is none now; NULL for a source without one (a trace, the virtual
	 * glove), which the caller polls on a timer.  It may change from one poll to the next
	 * (a device replugged), and a wake-up may find nothing: the caller polls, that is all.
	 * The live loop sleeps on it and steps on each sample (docs/clock.md). */
	int (*wait_fd)(struct glove_source *src);
	/* One line for a person: "connected, 41 Hz", "disconnected, rescanning". */
	const char *(*status)(struct glove_source *src, int side);
	void (*close)(struct glove_source *src);
};

#endif
