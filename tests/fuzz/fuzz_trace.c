/* SPDX-License-Identifier: MIT */
/* fuzz_trace.c - libFuzzer harness for the trace reader (src/core/format/trace.c) and the
 * re-decoding of its raw P5 lines (src/input/p5_trace.c).
 * Any input must give either a trace or an error with a line; a parsed sample, written back
 * by the trace writer, must parse again (the writer never emits what the reader refuses);
 * decoding the raw lines gives an error with a line and column, or records in file order
 * with finite values that replay can take; the quick reading of sample lines agrees with
 * the general one (trace_parse_general). */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/format/trace.h"
#include "input/p5_trace.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void
check_roundtrip(const struct trace *t)
{
	char buf[512];
	struct trace back;
	struct gp_error err;

	for (size_t i = 0; i < t->nrec && i < 64; i++) {
		int h = trace_format_header(buf, sizeof(buf));
		int n = trace_format_sample(buf + h, sizeof(buf) - (size_t)h, &t->rec[i].s);

		if (n < 0)
			abort();
		if (trace_parse(buf, (size_t)(h + n), "roundtrip", &back, &err) != 0 ||
		    back.nrec != 1)
			abort();
		trace_free(&back);
	}
}

static void
check_decode(struct trace *t)
{
	struct p5_options o;
	struct gp_error err;
	size_t bound = t->nrec + t->nraw;

	p5_options_default(&o, NULL);
	if (p5_trace_decode(t, &o.pipe, &err) != 0) {
		if (err.line <= 0 || err.col <= 0 || err.msg[0] == '\0')
			abort();
		return;
	}
	if (t->nrec > bound)
		abort();
	for (size_t i = 0; i < t->nrec; i++) {
		const struct glove_sample *g = &t->rec[i].s;

		if ((g->side != GLOVE_L && g->side != GLOVE_R) || !isfinite(g->t) ||
		    (i > 0 && (t->rec[i].line <= t->rec[i - 1].line || g->t < t->rec[i - 1].s.t)))
			abort();
		for (int k = 0; k < 3; k++)
			if (!(fabsf(g->pos[k]) <= TRACE_MAX_POS) || !isfinite(g->ypr[k]))
				abort();
		for (int k = 0; k < FINGER_COUNT; k++)
			if (!(g->bend[k] >= 0 && g->bend[k] <= 1))
				abort();
	}
}

/* The quick reading of sample lines must give what the general way gives: the same
 * error, or the same records. */
static void
check_general(const uint8_t *data, size_t size, int rc, const struct trace *t,
    const struct gp_error *err)
{
	struct trace g;
	struct gp_error eg;
	int rg = trace_parse_general((const char *)data, size, "fuzz", &g, &eg);

	if (rg != rc)
		abort();
	if (rc != 0) {
		if (eg.line != err->line || eg.col != err->col || strcmp(eg.msg, err->msg) != 0)
			abort();
		return;
	}
	if (g.nrec != t->nrec || g.nraw != t->nraw || g.nexpect != t->nexpect ||
	    g.nconfig != t->nconfig)
		abort();
	for (size_t i = 0; i < g.nrec; i++) {
		const struct glove_sample *a = &t->rec[i].s, *b = &g.rec[i].s;

		if (t->rec[i].line != g.rec[i].line || a->side != b->side ||
		    memcmp(&a->t, &b->t, sizeof(a->t)) != 0 ||
		    memcmp(a->pos, b->pos, sizeof(a->pos)) != 0 ||
		    memcmp(a->ypr, b->ypr, sizeof(a->ypr)) != 0 ||
		    memcmp(a->bend, b->bend, sizeof(a->bend)) != 0 || a->buttons != b->buttons ||
		    a->flags != b->flags)
			abort();
	}
	trace_free(&g);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct trace t;
	struct gp_error err;
	int rc = trace_parse((const char *)data, size, "fuzz", &t, &err);

	check_general(data, size, rc, &t, &err);
	if (rc == 0) {
		check_roundtrip(&t);
		check_decode(&t);
		trace_free(&t);
	} else if (err.line <= 0 || err.msg[0] == '\0') {
		abort();
	}
	return 0;
}
