/* SPDX-License-Identifier: MIT */
/* trace_source.c - trace playback as a glove source (see trace_source.h). */
#include "input/trace_source.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define LOOP_GAP (1.0 / 60.0) /* s between the last sample and the next loop's first */

struct tsrc {
	struct trace tr;
	double speed;
	int loop;
	int started;
	double start;          /* caller clock at t = 0 */
	double offset;         /* added to sample times: loops played * length */
	size_t next;
	int seen[2];
	char status[2][64];
};

static int
tsrc_poll(struct glove_source *src, double now, glove_emit_fn emit, void *ctx)
{
	struct tsrc *s = src->impl;
	double tt;
	int n = 0;

	if (!s->started) {
		s->started = 1;
		s->start = now;
	}
	tt = s->speed > 0 ? (now - s->start) * s->speed : 1e300;
	for (;;) {
		if (s->next >= s->tr.nrec) {
			if (!s->loop || s->tr.nrec == 0)
				return n;
			s->offset += s->tr.last_sample + LOOP_GAP;
			s->next = 0;
		}
		const struct glove_sample *g = &s->tr.rec[s->next].s;
		struct glove_sample out;

		if (g->t + s->offset > tt)
			return n;
		out = *g;
		out.t += s->offset;
		s->seen[g->side] = 1;
		emit(ctx, &out, NULL);
		s->next++;
		/* a looping trace polled with an unbounded clock would never return */
		if (++n >= 1000000 && s->speed <= 0)
			return n;
	}
}

static const char *
tsrc_status(struct glove_source *src, int side)
{
	struct tsrc *s = src->impl;

	/* the source's own state only: whether a sample tracked is the panel's next line */
	side = side != 0;
	snprintf(s->status[side], sizeof(s->status[side]), "trace%s%s",
	    !s->seen[side] ? ", not seen yet" : "",
	    s->next >= s->tr.nrec && !s->loop ? ", ended" : "");
	return s->status[side];
}

static void
tsrc_close(struct glove_source *src)
{
	struct tsrc *s = src->impl;

	if (s == NULL)
		return;
	trace_free(&s->tr);
	free(s);
	src->impl = NULL;
}

int
trace_source_open_trace(struct glove_source *src, struct trace *tr, double speed,
    int loop, struct gp_error *err)
{
	struct tsrc *s = calloc(1, sizeof(*s));

	memset(src, 0, sizeof(*src));
	if (s == NULL) {
		trace_free(tr);
		return gp_error_set(err, GP_ENOMEM, tr->name, 0, 0, "out of memory");
	}
	s->tr = *tr;
	memset(tr, 0, sizeof(*tr));
	s->speed = speed;
	s->loop = loop;
	src->kind = "trace";
	src->impl = s;
	src->poll = tsrc_poll;
	src->status = tsrc_status;
	src->close = tsrc_close;
	return 0;
}

int
trace_source_open(struct glove_source *src, const char *path, double speed, int loop,
    struct gp_error *err)
{
	struct trace tr;
	int rc = trace_load(path, &tr, err);

	memset(src, 0, sizeof(*src));
	if (rc != 0)
		return rc;
	return trace_source_open_trace(src, &tr, speed, loop, err);
}

const struct trace *
trace_source_trace(const struct glove_source *src)
{
	return &((const struct tsrc *)src->impl)->tr;
}

int
trace_source_done(const struct glove_source *src)
{
	const struct tsrc *s = src->impl;

	return !s->loop && s->next >= s->tr.nrec;
}
