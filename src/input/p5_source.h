/* SPDX-License-Identifier: MIT */
/* p5_source.h - the P5 glove source: up to two gloves over a p5_transport, hotplug by
 * periodic enumeration, sides by USB port path or a button press, one pipeline each. */
#ifndef GP_P5_SOURCE_H
#define GP_P5_SOURCE_H

#include "core/base/err.h"
#include "input/p5_pipe.h"
#include "input/p5_transport.h"
#include "input/source.h"

#define P5_MAX_GLOVES 2
#define P5_MAX_READS 64   /* packets drained per poll per glove: bounds the time of a poll */
#define P5_STALL_S 0.5    /* an open glove silent this long is stalled (reports are ~24 ms) */

/* What one side's gloves delivered this session (over replugs). */
struct p5_counts {
	unsigned long reports;  /* decoded input reports */
	unsigned long bad;      /* packets or reports thrown away: wrong size or report ID,
	                         * broken packet phase, undecodable */
	unsigned long stalls;   /* times an open glove went silent for P5_STALL_S */
};

/* Open the P5 source over transport tr (copied; the source calls tr->fini at close) with
 * options opt (copied).  No glove needs to be present: gloves are found by the polls.
 * Returns 0, or GP_ENOMEM.  The caller's clock passed to poll drives the rescans. */
int p5_source_open(struct glove_source *src, const struct p5_transport *tr,
    const struct p5_options *opt, struct gp_error *err);

/* The same over hidapi-libusb; GP_EIO when hid_init fails. */
int p5_source_open_hid(struct glove_source *src, const struct p5_options *opt,
    struct gp_error *err);

/* The last full sample (raw values beside filtered, LED details) of the glove on side;
 * returns 1, or 0 when that side has delivered nothing since it was opened. */
int p5_source_last(struct glove_source *src, int side, struct p5_sample *out);

/* That side's counts; returns 1, or 0 when no glove was ever on that side. */
int p5_source_counts(struct glove_source *src, int side, struct p5_counts *out);

/* Per glove slot i < P5_MAX_GLOVES: 1 and its path / side (-1 unknown) when open. */
int p5_source_glove(struct glove_source *src, int i, const char **path, int *side);

/* How many gloves are open now (after a poll: the polls find them). */
int p5_source_count(struct glove_source *src);

#endif
