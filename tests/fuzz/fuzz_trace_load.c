/* SPDX-License-Identifier: MIT */
/* fuzz_trace_load.c - libFuzzer harness for reading a trace file a piece at a time
 * (trace_load, src/core/format/trace.c) against parsing the same bytes whole (trace_parse): the
 * same result code, error (file, line, column, message) and trace, record for record.  The
 * fuzz build reads in pieces of 4,352 bytes (TRACE_LOAD_PIECE in the Makefile), so inputs
 * of a few kilobytes already cross piece boundaries. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/format/trace.h"

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char path[300];

int
LLVMFuzzerInitialize(int *argc, char ***argv)
{
	const char *tmp = getenv("TMPDIR");
	int fd;

	(void)argc;
	(void)argv;
	snprintf(path, sizeof(path), "%s/fuzz_trace_load.XXXXXX", tmp != NULL ? tmp : "/tmp");
	if ((fd = mkstemp(path)) < 0)
		abort();
	close(fd);
	return 0;
}

static void
same(int ok)
{
	if (!ok)
		abort();
}

static void
same_rec(const struct trace_rec *a, const struct trace_rec *b)
{
	same(a->line == b->line && a->s.side == b->s.side &&
	    memcmp(&a->s.t, &b->s.t, sizeof(a->s.t)) == 0 &&
	    memcmp(a->s.pos, b->s.pos, sizeof(a->s.pos)) == 0 &&
	    memcmp(a->s.ypr, b->s.ypr, sizeof(a->s.ypr)) == 0 &&
	    memcmp(a->s.bend, b->s.bend, sizeof(a->s.bend)) == 0 &&
	    a->s.buttons == b->s.buttons && a->s.flags == b->s.flags);
}

static void
same_assert(const struct trace_assert *a, const struct trace_assert *b)
{
	same(a->kind == b->kind && a->line == b->line && a->col == b->col &&
	    a->name_col == b->name_col && a->side == b->side && a->ival == b->ival &&
	    strcmp(a->name, b->name) == 0 && memcmp(a->v, b->v, sizeof(a->v)) == 0 &&
	    memcmp(&a->tol, &b->tol, sizeof(a->tol)) == 0 && strcmp(a->text, b->text) == 0);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct trace a, b;
	struct gp_error ea, eb;
	FILE *f = fopen(path, "wb");
	int ra, rb;

	if (f == NULL || fwrite(data, 1, size, f) != size || fclose(f) != 0)
		abort();
	ra = trace_load(path, &a, &ea);
	rb = trace_parse((const char *)data, size, path, &b, &eb);
	same(ra == rb && ea.code == eb.code && strcmp(ea.file, eb.file) == 0 &&
	    ea.line == eb.line && ea.col == eb.col && strcmp(ea.msg, eb.msg) == 0);
	same(strcmp(a.name, b.name) == 0 && a.nlines == b.nlines && a.nrec == b.nrec &&
	    a.nraw == b.nraw && a.nrawtext == b.nrawtext && a.nexpect == b.nexpect &&
	    a.nassert == b.nassert && a.nconfig == b.nconfig && a.nmeta == b.nmeta);
	same(memcmp(&a.last_sample, &b.last_sample, sizeof(a.last_sample)) == 0 &&
	    memcmp(&a.last_expect, &b.last_expect, sizeof(a.last_expect)) == 0);
	for (size_t i = 0; i < a.nrec; i++)
		same_rec(&a.rec[i], &b.rec[i]);
	same(a.nrawtext == 0 || memcmp(a.rawtext, b.rawtext, a.nrawtext) == 0);
	for (size_t i = 0; i < a.nraw; i++)
		same(memcmp(&a.raw[i].t, &b.raw[i].t, sizeof(a.raw[i].t)) == 0 &&
		    a.raw[i].side == b.raw[i].side && a.raw[i].line == b.raw[i].line &&
		    a.raw[i].col == b.raw[i].col && strcmp(a.raw[i].kind, b.raw[i].kind) == 0 &&
		    a.raw[i].off == b.raw[i].off && a.raw[i].len == b.raw[i].len);
	for (size_t i = 0; i < a.nexpect; i++)
		same(memcmp(&a.expect[i].t0, &b.expect[i].t0, sizeof(double)) == 0 &&
		    memcmp(&a.expect[i].t1, &b.expect[i].t1, sizeof(double)) == 0 &&
		    a.expect[i].range == b.expect[i].range && a.expect[i].line == b.expect[i].line &&
		    a.expect[i].col == b.expect[i].col && a.expect[i].first == b.expect[i].first &&
		    a.expect[i].n == b.expect[i].n);
	for (size_t i = 0; i < a.nassert; i++)
		same_assert(&a.assert[i], &b.assert[i]);
	for (size_t i = 0; i < a.nconfig; i++)
		same(a.config[i].line == b.config[i].line &&
		    a.config[i].key_col == b.config[i].key_col &&
		    a.config[i].value_col == b.config[i].value_col &&
		    strcmp(a.config[i].key, b.config[i].key) == 0 &&
		    strcmp(a.config[i].value, b.config[i].value) == 0);
	for (size_t i = 0; i < a.nmeta; i++)
		same(a.meta[i].line == b.meta[i].line && strcmp(a.meta[i].key, b.meta[i].key) == 0 &&
		    strcmp(a.meta[i].value, b.meta[i].value) == 0);
	if (ra == 0) {
		trace_free(&a);
		trace_free(&b);
	}
	return 0;
}
