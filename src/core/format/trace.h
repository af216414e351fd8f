/* SPDX-License-Identifier: MIT */
/* trace.h - glovepup trace files (docs/trace-format.md, glovepup-trace(5)): the reader, which turns a
 * whole file into a compact struct trace, and the writer's line formatters.
 *
 * The reader prints nothing and reports the first error as a gp_error with file, line and
 * byte column.  Checks that need the character or the configuration (joint and motion
 * names in @expect, @config keys) are done by the replayer (core/step/replay.h), which still
 * names the trace line and column. */
#ifndef GP_TRACE_H
#define GP_TRACE_H

#include <stddef.h>

#include "core/base/err.h"
#include "core/step/glove.h"
#include "core/base/numfmt.h"

#define TRACE_LINE_MAX 4096     /* bytes per line, line end excluded */
#define TRACE_FILE_MAX ((size_t)1 << 31) /* bytes in a trace file */
#define TRACE_MAX_TIME 86400.0  /* seconds: a trace or expectation time past 24 h is refused */
#define TRACE_MAX_POS 1000.0    /* metres: |x|, |y|, |z| */
#define TRACE_MAX_ANGLE 1e6     /* degrees: |yaw|, |pitch|, |roll| */
#define TRACE_RAW_MAX 256       /* bytes of one raw device report (512 hex digits) */
#define TRACE_RAW_TOKENS 16     /* reports on one raw line */
#define TRACE_TEXT_MAX 128      /* an assertion's source text, a @meta/@config value */
#define TRACE_NAME_MAX 64       /* a joint, motion or key name */

/* One sample record, in file order.  A `lost` line becomes a sample holding the hand's
 * previous position, orientation, bends and buttons with GLOVE_POS_LOST | GLOVE_ORI_LOST
 * set (all zero before any sample); a tracked line has GLOVE_TRACKED. */
struct trace_rec {
	struct glove_sample s;
	int line;
};

/* A raw device line `<t> <hand> <kind> <hex> [<hex>...]` (kind "p5": P5 feature and input
 * reports, one hex token each), kept undecoded so a recording can be re-decoded by a newer
 * driver (src/input/p5_pipe.h: p5_replay_raw takes the text).  The replayer here reads
 * only rec[]; src/input/p5_trace.h rebuilds rec[] from the raw lines before replay
 * (`--raw decode`, the default of replay --headless and test). */
struct trace_raw {
	double t;
	int side;
	int line, col;           /* col: where the payload (the first hex token) starts */
	char kind[8];
	size_t off;              /* the payload text is rawtext[off .. off + len) */
	int len;
};

enum trace_assert_kind {
	TA_CONTROL, TA_HAND, TA_ACTIVE_LEG, TA_MOTION, TA_PLAYBACK, TA_JOINT, TA_WAIST, TA_ROOT,
	TA_HEADING
};

/* One assertion of an @expect line. */
struct trace_assert {
	unsigned char kind;         /* enum trace_assert_kind */
	unsigned char side;         /* TA_HAND: 0 L, 1 R */
	short ival;                 /* TA_CONTROL: enum ctl_family; TA_HAND: enum ctl_hand;
	                             * TA_ACTIVE_LEG: -1 none, 0 L, 1 R; TA_PLAYBACK: enum
	                             * ctl_playback */
	int line, col;              /* where the assertion starts */
	int name_col;               /* where the joint or motion name starts */
	/* The strings live in the trace's pool (freed by trace_free), so an assertion costs
	 * about its own length and not two fixed buffers: a trace's memory stays a small
	 * multiple of its size. */
	const char *name;           /* TA_JOINT: joint name; TA_MOTION: motion name; else "" */
	const char *text;           /* the assertion as written (at most TRACE_TEXT_MAX - 1
	                             * bytes), for messages */
	double v[3], tol;           /* TA_JOINT, TA_WAIST, TA_ROOT; TA_HEADING: v[0] and tol in
	                             * degrees */
};

/* `@expect t ...` (t0 == t1, range 0) or `@expect t0..t1 ...` (range 1); its assertions are
 * assert[first .. first + n). */
struct trace_expect {
	double t0, t1;
	int range;
	int line, col;              /* col: where the time starts */
	int first, n;
};

/* `@config section.key = value`, applied by the replayer before the first frame. */
struct trace_config {
	int line, key_col, value_col;
	char key[TRACE_NAME_MAX];
	char value[TRACE_TEXT_MAX];
};

/* `@meta key=value ...`: one entry per pair.  A value may be "double quoted". */
struct trace_meta {
	int line;
	char key[TRACE_NAME_MAX];
	char value[TRACE_TEXT_MAX];
};

struct trace {
	char name[256];            /* the file name used in messages */
	struct trace_rec *rec;     /* samples and lost lines, file order, times non-decreasing */
	size_t nrec;
	struct trace_raw *raw;
	size_t nraw;
	char *rawtext;             /* payloads of the raw lines, not NUL-separated */
	size_t nrawtext;
	struct trace_expect *expect;
	size_t nexpect;
	struct trace_assert *assert;
	size_t nassert;
	struct trace_config *config;
	size_t nconfig;
	struct trace_meta *meta;
	size_t nmeta;
	struct trace_pool *pool;   /* the assertions' strings (trace.c) */
	double last_sample;        /* time of the last sample, lost or raw line; 0 when none */
	double last_expect;        /* latest @expect time (t1 of a range); 0 when none */
	int nlines;
};

/* Parse a whole trace of len bytes.  name is used in messages.  Returns 0, or a negative
 * gp_code with *err set (file, line, column, message) and *out left empty.  Lines end in
 * LF or CRLF; the last line must end with a newline unless it is blank or a comment (a
 * record without one is reported as a truncated file: a recording cut mid-write). */
int trace_parse(const char *buf, size_t len, const char *name, struct trace *out,
    struct gp_error *err);
/* The same with every sample line read the general way (split into fields, each checked
 * and named in errors) instead of the one-pass reading of well-formed samples that
 * trace_parse tries first: the reference the tests and the fuzzer hold trace_parse to. */
int trace_parse_general(const char *buf, size_t len, const char *name, struct trace *out,
    struct gp_error *err);
/* Read a file and parse it.  I/O errors name the file. */
int trace_load(const char *path, struct trace *out, struct gp_error *err);
void trace_free(struct trace *t);

/* The value of a @meta key, or NULL. */
const char *trace_meta_get(const struct trace *t, const char *key);

/* The name an assertion's value has in a trace ("waist", "sync", "L", "backward") for the
 * kinds TA_CONTROL, TA_HAND, TA_ACTIVE_LEG and TA_PLAYBACK with the ival encoding above;
 * "?" for anything else. */
const char *trace_value_name(int kind, int ival);

/* Line formatters for the writer (glovepup record, tests).  Each writes one complete line,
 * newline included, into buf and returns its length, or -1 when n is too small.  Numbers
 * are formatted by numfmt_fixed: times and positions with 6 decimals, angles (degrees)
 * with 4, bends with 6.  A non-finite value in s gives -1 too: it could not be read back. */
int trace_format_header(char *buf, size_t n);
int trace_format_sample(char *buf, size_t n, const struct glove_sample *s);
/* `<t> <hand> lost` */
int trace_format_lost(char *buf, size_t n, int side, double t);
/* `<t> <hand> <kind> <hex>...`: kind is the source's kind ("p5"), hex the text its emit
 * callback gave (docs/trace-format.md §2 raw lines). */
int trace_format_raw(char *buf, size_t n, int side, double t, const char *kind,
    const char *hex);

#endif
