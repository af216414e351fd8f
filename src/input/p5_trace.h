/* SPDX-License-Identifier: MIT */
/* p5_trace.h - re-decoding the raw P5 lines of a trace (glovepup-trace(5), "Raw device
 * lines") through the P5 pipeline into the trace's sample records, before replay. */
#ifndef GP_P5_TRACE_H
#define GP_P5_TRACE_H

#include "core/base/err.h"
#include "core/format/trace.h"
#include "input/p5_pipe.h"

/* What replay does with raw p5 lines (`--raw decode|ignore`). */
enum p5_raw_mode { P5_RAW_DECODE = 0, P5_RAW_IGNORE = 1 };

/* Parse "decode" or "ignore" into *mode; -1 for anything else. */
int p5_raw_mode_parse(const char *s, int *mode);

/* Does tr hold a raw p5 line for side (GLOVE_L or GLOVE_R)? */
int p5_trace_has_raw(const struct trace *tr, int side);

/* For each hand with raw p5 lines, replace that hand's sample and lost records by the
 * samples the P5 pipeline (par: the configuration's filter.* keys) decodes from its raw
 * lines, in file order; the other hand's records stay.  A raw line pairs with the
 * decoded line the recorder wrote just before it (same t and hand); a line of feature
 * reports alone gives no record.  Returns 0 (tr unchanged when it has no raw p5 line),
 * or GP_EPARSE / GP_ENOMEM with *err naming the trace, line and column inside the line;
 * tr is unchanged then.  Allocates once; replay afterwards is as for any trace. */
int p5_trace_decode(struct trace *tr, const struct p5_pipe_param *par,
    struct gp_error *err);

#endif
