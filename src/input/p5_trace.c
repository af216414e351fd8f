/* SPDX-License-Identifier: MIT */
/* p5_trace.c - raw P5 trace lines decoded again (see p5_trace.h): the records of a hand
 * that has raw lines are rebuilt from them, so replay sees what this driver makes of the
 * glove's reports rather than what the recording driver wrote. */
#include "input/p5_trace.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/bigmem.h"

int
p5_raw_mode_parse(const char *s, int *mode)
{
	if (strcmp(s, "decode") == 0)
		*mode = P5_RAW_DECODE;
	else if (strcmp(s, "ignore") == 0)
		*mode = P5_RAW_IGNORE;
	else
		return -1;
	return 0;
}

static int
is_p5(const struct trace_raw *r)
{
	return strcmp(r->kind, "p5") == 0;
}

int
p5_trace_has_raw(const struct trace *tr, int side)
{
	for (size_t i = 0; i < tr->nraw; i++)
		if (tr->raw[i].side == side && is_p5(&tr->raw[i]))
			return 1;
	return 0;
}

/* A pipeline sample the control core can take, as the trace reader demands of a decoded
 * line: a value that is not finite would spread through the IK's maths, and a position past
 * TRACE_MAX_POS is no hand; either is refused rather than replayed. */
static int
sample_ok(const struct glove_sample *s)
{
	int ok = isfinite(s->t);

	for (int i = 0; i < 3; i++)
		ok = ok && fabsf(s->pos[i]) <= TRACE_MAX_POS && isfinite(s->ypr[i]);
	for (int i = 0; i < FINGER_COUNT; i++)
		ok = ok && isfinite(s->bend[i]);
	return ok;
}

/* Decode raw line r into out[*n] when it gives a sample. */
static int
decode_one(const struct trace *tr, const struct trace_raw *r, struct p5_replay *rp,
    struct trace_rec *out, size_t *n, struct gp_error *err)
{
	struct p5_sample smp;
	struct gp_error e;
	int rc;

	gp_error_clear(&e);
	rc = p5_replay_raw(rp, r->t, r->side, tr->rawtext + r->off, (size_t)r->len, &smp, &e);
	if (rc < 0)
		return gp_error_set(err, GP_EPARSE, tr->name, r->line,
		    r->col + (e.col > 0 ? e.col - 1 : 0), "raw p5 report: %s", e.msg);
	if (rc == 0)
		return 0;
	if (!sample_ok(&smp.s))
		return gp_error_set(err, GP_EPARSE, tr->name, r->line, r->col,
		    "raw p5 report: the P5 pipeline gave a position outside +-%g m or a value "
		    "that is not finite", TRACE_MAX_POS);
	out[*n].s = smp.s;
	out[*n].line = r->line;
	(*n)++;
	return 0;
}

/* Merge by line number (both arrays are in file order): the file order of the result. */
static int
merge(const struct trace *tr, const int has[2], struct p5_replay *rp,
    struct trace_rec *out, size_t *n, struct gp_error *err)
{
	size_t i = 0, j = 0;
	int rc;

	*n = 0;
	while (i < tr->nrec || j < tr->nraw) {
		if (j >= tr->nraw || (i < tr->nrec && tr->rec[i].line < tr->raw[j].line)) {
			const struct trace_rec *rec = &tr->rec[i++];

			if (!has[rec->s.side])
				out[(*n)++] = *rec;
			continue;
		}
		if (is_p5(&tr->raw[j]) && (rc = decode_one(tr, &tr->raw[j], rp, out, n, err)) != 0)
			return rc;
		j++;
	}
	return 0;
}

int
p5_trace_decode(struct trace *tr, const struct p5_pipe_param *par, struct gp_error *err)
{
	int has[2] = { p5_trace_has_raw(tr, GLOVE_L), p5_trace_has_raw(tr, GLOVE_R) };
	struct p5_replay *rp;
	struct trace_rec *out;
	size_t n;
	int rc;

	if (!has[0] && !has[1])
		return 0;
	out = gp_big_alloc((tr->nrec + tr->nraw) * sizeof(*out)); /* trace_free's kind */
	rp = malloc(sizeof(*rp));
	if (out == NULL || rp == NULL) {
		gp_big_free(out);
		free(rp);
		return gp_error_set(err, GP_ENOMEM, tr->name, 0, 0, "out of memory");
	}
	p5_replay_init(rp, par);
	rc = merge(tr, has, rp, out, &n, err);
	free(rp);
	if (rc != 0) {
		gp_big_free(out);
		return rc;
	}
	gp_big_free(tr->rec);
	tr->rec = out;
	tr->nrec = n;
	return 0;
}
