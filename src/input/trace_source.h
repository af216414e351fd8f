/* SPDX-License-Identifier: MIT */
/* trace_source.h - a glove source that plays a trace's samples by the caller's clock
 * (glovepup replay in the TUI, demo, and `glovepup record --source trace:FILE`). */
#ifndef GP_TRACE_SOURCE_H
#define GP_TRACE_SOURCE_H

#include "core/base/err.h"
#include "core/format/trace.h"
#include "input/source.h"

/* Open src on the trace at path.  The first poll's `now` is the trace's t = 0; after that a
 * poll delivers every sample with t <= (now - start) * speed, in file order (speed <= 0
 * delivers the whole trace at the first poll).  With loop, the trace starts again after
 * its last sample, one frame (1/60 s) later, and delivered times keep increasing.  Raw
 * device lines are not delivered (their decoded samples are).  0 or a gp_code. */
int trace_source_open(struct glove_source *src, const char *path, double speed, int loop,
    struct gp_error *err);
/* The same on a parsed trace, which the source takes over (and frees at close). */
int trace_source_open_trace(struct glove_source *src, struct trace *tr, double speed,
    int loop, struct gp_error *err);
/* The trace being played (for its @config lines and @meta), and whether it is over. */
const struct trace *trace_source_trace(const struct glove_source *src);
int trace_source_done(const struct glove_source *src);

#endif
