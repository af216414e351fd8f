/* SPDX-License-Identifier: MIT */
/* test_trace_load.c - trace_load (src/core/format/trace.c), which parses a file a piece at a time
 * through one buffer: for texts whose lines cross the pieces' edges everywhere (LF and
 * CRLF, a byte order mark, long and overlong lines, errors far into the file, a last line
 * without a newline, an empty file) it gives exactly what trace_parse gives for the whole
 * text, records, directives, line count and error alike. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "core/format/trace.h"

static char path[300];

static int
setup(void **state)
{
	int fd;

	(void)state;
	snprintf(path, sizeof(path), "%s/gp-trace-load.XXXXXX",
	    getenv("TMPDIR") != NULL ? getenv("TMPDIR") : "/tmp");
	if ((fd = mkstemp(path)) < 0)
		return -1;
	close(fd);
	return 0;
}

static int
teardown(void **state)
{
	(void)state;
	return unlink(path);
}

/* A growing text. */
struct text {
	char *p;
	size_t len;
};

static void
add(struct text *t, const char *fmt, ...)
{
	char line[8192];
	va_list ap;
	int n;

	va_start(ap, fmt);
	n = vsnprintf(line, sizeof(line), fmt, ap);
	va_end(ap);
	assert_true(n >= 0 && (size_t)n < sizeof(line));
	t->p = realloc(t->p, t->len + (size_t)n + 1);
	assert_non_null(t->p);
	memcpy(t->p + t->len, line, (size_t)n + 1);
	t->len += (size_t)n;
}

static void
add_bytes(struct text *t, int c, size_t n)
{
	t->p = realloc(t->p, t->len + n + 1);
	assert_non_null(t->p);
	memset(t->p + t->len, c, n);
	t->len += n;
	t->p[t->len] = '\0';
}

static void
same_rec(const struct trace_rec *a, const struct trace_rec *b)
{
	assert_int_equal(a->line, b->line);
	assert_int_equal(a->s.side, b->s.side);
	assert_memory_equal(&a->s.t, &b->s.t, sizeof(a->s.t));
	assert_memory_equal(a->s.pos, b->s.pos, sizeof(a->s.pos));
	assert_memory_equal(a->s.ypr, b->s.ypr, sizeof(a->s.ypr));
	assert_memory_equal(a->s.bend, b->s.bend, sizeof(a->s.bend));
	assert_int_equal(a->s.buttons, b->s.buttons);
	assert_int_equal(a->s.flags, b->s.flags);
}

/* trace_load of the text written to a file against trace_parse of the text: the
 * result code, and *nrec the records. */
static int
load_matches_parse(const struct text *t, size_t *nrec)
{
	struct trace a, b;
	struct gp_error ea, eb;
	const char *text = t->p != NULL ? t->p : "";
	FILE *f = fopen(path, "wb");
	int ra, rb;

	assert_non_null(f);
	assert_int_equal(fwrite(text, 1, t->len, f), t->len);
	assert_int_equal(fclose(f), 0);
	ra = trace_load(path, &a, &ea);
	rb = trace_parse(text, t->len, path, &b, &eb);
	if (getenv("TEST_VERBOSE") != NULL || ra != rb || ea.line != eb.line ||
	    ea.col != eb.col)
		print_message("load %d %d:%d '%s', parse %d %d:%d '%s'\n", ra, ea.line, ea.col,
		    ea.msg, rb, eb.line, eb.col, eb.msg);
	assert_int_equal(ra, rb);
	assert_int_equal(ea.code, eb.code);
	assert_string_equal(ea.file, eb.file);
	assert_int_equal(ea.line, eb.line);
	assert_int_equal(ea.col, eb.col);
	assert_string_equal(ea.msg, eb.msg);
	assert_string_equal(a.name, b.name);
	assert_int_equal(a.nlines, b.nlines);
	assert_int_equal(a.nrec, b.nrec);
	for (size_t i = 0; i < a.nrec; i++)
		same_rec(&a.rec[i], &b.rec[i]);
	assert_int_equal(a.nraw, b.nraw);
	assert_int_equal(a.nrawtext, b.nrawtext);
	if (a.nrawtext > 0)
		assert_memory_equal(a.rawtext, b.rawtext, a.nrawtext);
	for (size_t i = 0; i < a.nraw; i++) {
		assert_int_equal(a.raw[i].line, b.raw[i].line);
		assert_int_equal(a.raw[i].col, b.raw[i].col);
		assert_int_equal(a.raw[i].off, b.raw[i].off);
		assert_int_equal(a.raw[i].len, b.raw[i].len);
	}
	assert_int_equal(a.nexpect, b.nexpect);
	assert_int_equal(a.nassert, b.nassert);
	assert_int_equal(a.nmeta, b.nmeta);
	assert_int_equal(a.nconfig, b.nconfig);
	assert_memory_equal(&a.last_sample, &b.last_sample, sizeof(a.last_sample));
	assert_memory_equal(&a.last_expect, &b.last_expect, sizeof(a.last_expect));
	*nrec = a.nrec;
	trace_free(&a);
	trace_free(&b);
	return ra;
}

/* About 300 KB of samples, raw lines, comments and directives whose lengths move every
 * line end across the 64 KiB pieces, each line ending with eol; times from first / 100 s.
 * Returns the number of sample lines. */
static size_t
body(struct text *t, const char *eol, int first, int lines)
{
	size_t samples = 0;

	for (int i = first; i < first + lines; i++) {
		double s = i * 0.01;

		switch (i % 7) {
		case 3:
			add(t, "# %*s%s", i % 97, "", eol);
			break;
		case 5:
			add(t, "%.2f %c p5 01%0*d%s", s, "LR"[i % 2], 46, 0, eol);
			break;
		case 6:
			if (i % 70 == 6) {
				add(t, "@expect %.2f control=position%s", s, eol);
				break;
			}
			/* fall through */
		default:
			add(t, "%.2f %c 0.%d 1.2 -0.3 %d -20 30 0 0.5 1 0.25 0%*s%s", s, "LR"[i % 2],
			    i % 1000, i % 360, i % 13, "", eol);
			samples++;
		}
	}
	return samples;
}

static void
test_pieces(void **state)
{
	static const char *const eols[] = {"\n", "\r\n"};
	size_t n, want;

	(void)state;
	for (int e = 0; e < 2; e++) {
		for (int bom = 0; bom < 2; bom++) {
			struct text t = {0};

			add(&t, "%sglovepup-trace 1%s@meta who=\"a test\"%s", bom ? "\xef\xbb\xbf" : "",
			    eols[e], eols[e]);
			want = body(&t, eols[e], 0, 5000);
			assert_int_equal(load_matches_parse(&t, &n), 0);
			assert_int_equal(n, want);
			/* the same without the last newline: a truncated file */
			t.len -= strlen(eols[e]);
			assert_int_equal(load_matches_parse(&t, &n), GP_EPARSE);
			free(t.p);
		}
	}
}

/* A line of the largest length, and one over it, at a piece's edge and far past it. */
static void
test_long_lines(void **state)
{
	size_t n;

	(void)state;
	for (size_t over = 0; over < 3; over++) {
		for (int at = 1000; at <= 4000; at += 1500) {
			struct text t = {0};

			add(&t, "glovepup-trace 1\n");
			body(&t, "\n", 0, at);
			add(&t, "#");
			add_bytes(&t, 'x', TRACE_LINE_MAX - 1 + (over == 1));
			add(&t, "\n");
			if (over == 2) {
				/* longer than the whole buffer */
				add(&t, "#");
				add_bytes(&t, 'y', 200000);
				add(&t, "\n");
			}
			body(&t, "\n", at, 300);
			assert_int_equal(load_matches_parse(&t, &n), over > 0 ? GP_ELIMIT : 0);
			free(t.p);
		}
	}
}

static void
test_errors(void **state)
{
	struct text t = {0};
	size_t n;

	(void)state;
	assert_int_equal(load_matches_parse(&t, &n), GP_EPARSE); /* an empty file */
	add(&t, "glovepup-trace 1\n");
	assert_int_equal(load_matches_parse(&t, &n), 0);
	body(&t, "\n", 0, 4000);
	add(&t, "99 L 0 0 0 0 0 0 0 0 0 0 0\n3 L 0 0 0 0 0 0 0 0 0 0 0\n"); /* backwards */
	body(&t, "\n", 4000, 100);
	assert_int_equal(load_matches_parse(&t, &n), GP_EPARSE);
	free(t.p);
	t.p = NULL;
	t.len = 0;
	add(&t, "glovepup-trace 1\n");
	body(&t, "\n", 0, 2500);
	add(&t, "30 L 0 0 0 0 0 0 0 0 0 0 0 1 2 3\n");    /* too many fields */
	assert_int_equal(load_matches_parse(&t, &n), GP_EPARSE);
	free(t.p);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_pieces),
		cmocka_unit_test(test_long_lines),
		cmocka_unit_test(test_errors),
	};

	return cmocka_run_group_tests(tests, setup, teardown);
}
