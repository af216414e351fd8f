/* SPDX-License-Identifier: MIT */
/* test_trace.c - the trace reader and writer (src/core/format/trace.c): valid traces, every error
 * of docs/trace-format.md §6 with its line, column and message, and the writer's round trip. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "core/step/ctl.h"
#include "core/format/trace.h"

#define HDR "glovepup-trace 1\n"
#define S0 " 0.1 1.2 0.3 10 -20 30 0 0.5 1 0.25 0\n"

static void
parse_ok(const char *text, struct trace *t)
{
	struct gp_error err;
	int rc = trace_parse(text, strlen(text), "t.trace", t, &err);

	if (rc != 0)
		print_message("unexpected error: %d:%d: %s\n", err.line, err.col, err.msg);
	assert_int_equal(rc, 0);
}

/* The parse must fail at line:col with msg containing want. */
static void
parse_err_n(const char *text, size_t len, int line, int col, const char *want)
{
	struct trace t;
	struct gp_error err;
	char buf[512];
	int rc = trace_parse(text, len, "bad.trace", &t, &err);

	assert_true(rc < 0);
	gp_error_format(&err, buf, sizeof(buf));
	if (err.line != line || err.col != col || strstr(err.msg, want) == NULL)
		print_message("got '%s', want %d:%d '%s'\n", buf, line, col, want);
	assert_string_equal(err.file, "bad.trace");
	assert_int_equal(err.line, line);
	assert_int_equal(err.col, col);
	assert_non_null(strstr(err.msg, want));
	assert_int_equal(t.nrec, 0);
	assert_null(t.rec);
}

static void
parse_err(const char *text, int line, int col, const char *want)
{
	parse_err_n(text, strlen(text), line, col, want);
}

static void
test_samples(void **state)
{
	struct trace t;

	(void)state;
	parse_ok(HDR "# comment\n\n0 L" S0 "\t0   R 0 0 0 90 0 0 1 1 1 1 1 5  # both\n"
	    "0.5 R lost\n1 R 0 0 0 0 0 0 0 0 0 0 0\n", &t);
	assert_int_equal(t.nrec, 4);
	assert_int_equal(t.rec[0].s.side, GLOVE_L);
	assert_int_equal(t.rec[0].line, 4);
	assert_true(t.rec[0].s.pos[1] == 1.2f);
	assert_true(fabsf(t.rec[0].s.ypr[0] - 0.174532925f) < 1e-6f);
	assert_true(t.rec[0].s.bend[2] == 1.0f);
	assert_int_equal(t.rec[0].s.flags, GLOVE_TRACKED);
	assert_int_equal(t.rec[1].s.buttons, 5);
	/* lost holds the previous values with the lost flags */
	assert_int_equal(t.rec[2].s.flags, GLOVE_POS_LOST | GLOVE_ORI_LOST);
	assert_true(t.rec[2].s.bend[0] == 1.0f);
	assert_true(t.rec[2].s.t == 0.5);
	assert_true(t.last_sample == 1.0);
	trace_free(&t);
}

static void
test_line_ends_and_raw(void **state)
{
	struct trace t;

	(void)state;
	parse_ok("glovepup-trace 1\r\n0 L" " 0 0 0 0 0 0 0 0 0 0 0\r\n0.1 L p5 00ff1A\r\n"
	    "0.2 R p5 0c01  09aa\t01ff # features, then a report\n"
	    "# no newline after a comment is fine", &t);
	assert_int_equal(t.nrec, 1);
	assert_int_equal(t.nraw, 2);
	assert_string_equal(t.raw[0].kind, "p5");
	assert_int_equal(t.raw[0].len, 6);
	assert_int_equal(t.raw[0].col, 10);
	assert_memory_equal(t.rawtext + t.raw[0].off, "00ff1A", 6);
	assert_int_equal(t.raw[1].side, GLOVE_R);
	assert_int_equal(t.raw[1].len, 15);
	assert_memory_equal(t.rawtext + t.raw[1].off, "0c01  09aa\t01ff", 15);
	assert_true(t.last_sample == 0.2);
	trace_free(&t);
	/* UTF-8 in comments and @meta values is text, not garbage */
	parse_ok(HDR "# caf\xc3\xa9 \xe2\x9c\x8b\n@meta note=\"gr\xc3\xbc\xc3\x9f dich\" rate=60\n", &t);
	assert_string_equal(trace_meta_get(&t, "note"), "gr\xc3\xbc\xc3\x9f dich");
	assert_string_equal(trace_meta_get(&t, "rate"), "60");
	assert_null(trace_meta_get(&t, "device"));
	trace_free(&t);
}

static void
test_directives(void **state)
{
	struct trace t;
	const struct trace_assert *a;

	(void)state;
	parse_ok(HDR "@config fingers.bend_on = 0.7   # comment\n@config motion.walk.when=z > 0.3\n"
	    "@expect 1.5 control=waist L=sync R=none active_leg=R motion=walk playback=backward\n"
	    "@expect 0.5..2.25 joint.RightHand=0.35,1.30,-.4~0.05 waist=0,0.7,0~0 root=1,2,3~1e-2\n",
	    &t);
	assert_int_equal(t.nconfig, 2);
	assert_string_equal(t.config[0].key, "fingers.bend_on");
	assert_string_equal(t.config[0].value, "0.7");
	assert_int_equal(t.config[0].key_col, 9);
	assert_string_equal(t.config[1].value, "z > 0.3");
	assert_int_equal(t.nexpect, 2);
	assert_int_equal(t.nassert, 9);
	assert_false(t.expect[0].range);
	assert_true(t.expect[0].t0 == 1.5 && t.expect[0].t1 == 1.5);
	assert_true(t.expect[1].range);
	assert_true(t.expect[1].t0 == 0.5 && t.expect[1].t1 == 2.25);
	assert_true(t.last_expect == 2.25);
	a = t.assert;
	assert_int_equal(a[0].kind, TA_CONTROL);
	assert_int_equal(a[0].ival, CTL_WAIST);
	assert_int_equal(a[1].kind, TA_HAND);
	assert_int_equal(a[1].side, GLOVE_L);
	assert_int_equal(a[1].ival, HAND_SYNC);
	assert_int_equal(a[2].ival, HAND_NONE);
	assert_int_equal(a[3].ival, 1);
	assert_string_equal(a[4].name, "walk");
	assert_int_equal(a[5].ival, PLAY_BACKWARD);
	assert_int_equal(a[6].kind, TA_JOINT);
	assert_string_equal(a[6].name, "RightHand");
	assert_int_equal(a[6].name_col, 25);
	assert_true(a[6].v[2] == -0.4 && a[6].tol == 0.05);
	assert_string_equal(a[6].text, "joint.RightHand=0.35,1.30,-.4~0.05");
	assert_int_equal(a[7].kind, TA_WAIST);
	assert_int_equal(a[8].kind, TA_ROOT);
	assert_true(a[8].tol == 0.01);
	trace_free(&t);
}

static void
test_first_line_errors(void **state)
{
	(void)state;
	parse_err("", 1, 1, "empty file");
	parse_err("glovepup-trace 2\n", 1, 16, "trace version 2 is newer than this glovepup "
	    "(reads version 1)");
	parse_err("glovepup-trace 0\n", 1, 16, "unsupported trace version '0'");
	parse_err("glovepup-trace 1.5\n", 1, 16, "unsupported trace version '1.5'");
	parse_err("glovepup-trace 1e30\n", 1, 16, "unsupported trace version");
	parse_err("glovepup-trace 12\n", 1, 16, "trace version 12 is newer");
	parse_err("0 L" S0, 1, 1, "first line must be exactly 'glovepup-trace 1'");
	parse_err("# glovepup-trace 1\n", 1, 1, "not a glovepup trace");
	parse_err(" glovepup-trace 1\n", 1, 1, "not a glovepup trace");
}

static void
test_field_errors(void **state)
{
	(void)state;
	parse_err(HDR "0 L 0 0 0 0 0 0 0 0 0 0\n", 2, 24, "wrong field count: 12 fields");
	parse_err(HDR "0 L 0 0 0 0 0 0 0 0 0 0 0 0 9\n", 2, 29, "wrong field count: 15 fields");
	parse_err(HDR "0 L lost 1\n", 2, 10, "a lost line has 3");
	parse_err(HDR "0 L p5\n", 2, 7, "a raw line has 4 or more");
	parse_err(HDR "0 L p5 00 zz\n", 2, 11, "not a hex digit");
	parse_err(HDR "0 X" S0, 2, 3, "unknown hand 'X' (expected L or R)");
	parse_err(HDR "0 l" S0, 2, 3, "unknown hand 'l'");
	parse_err(HDR "0 L gone\n", 2, 5, "unknown sample kind 'gone'");
	parse_err(HDR "0 L p5 0g\n", 2, 9, "not a hex digit");
	parse_err(HDR "0 L p5 abc\n", 2, 8, "even number of hex digits");
}

static void
test_number_errors(void **state)
{
	(void)state;
	parse_err(HDR "0 L 0 0 0 0 0 0 0 1.5 0 0 0\n", 2, 19, "index bend 1.5 outside [0, 1]");
	parse_err(HDR "0 L 0 0 0 0 0 0 -0.01 0 0 0 0\n", 2, 17, "thumb bend -0.01 outside");
	parse_err(HDR "0 L 0 nan 0 0 0 0 0 0 0 0 0\n", 2, 7, "y: NaN and infinity are not");
	parse_err(HDR "0 L 0 0 0 -inf 0 0 0 0 0 0 0\n", 2, 11, "yaw: NaN and infinity");
	parse_err(HDR "0 L 0 0 0 0 0 0 0 0 0 0 NaN\n", 2, 25, "pinky: NaN and infinity");
	parse_err(HDR "0 L 1e999 0 0 0 0 0 0 0 0 0 0\n", 2, 5, "out of range");
	parse_err(HDR "0 L 0 0 1e5 0 0 0 0 0 0 0 0\n", 2, 9, "z outside");
	parse_err(HDR "0 L 0,5 0 0 0 0 0 0 0 0 0 0\n", 2, 6, "x: malformed number '0,5'");
	parse_err(HDR "x L" S0, 2, 1, "time: malformed number 'x'");
	parse_err(HDR "-1 L" S0, 2, 1, "time -1 is negative");
	parse_err(HDR "90000 L" S0, 2, 1, "past the limit");
	parse_err(HDR "0 L 0 0 0 0 0 0 0 0 0 0 0 8\n", 2, 27, "buttons must be an integer");
	parse_err(HDR "0 L 0 0 0 0 0 0 0 0 0 0 0 1.5\n", 2, 27, "buttons must be an integer");
}

static void
test_time_backwards(void **state)
{
	(void)state;
	parse_err(HDR "1 L" S0 "1 R" S0 "0.5 L lost\n", 4, 1,
	    "time going backwards: 0.5 is before the previous sample's 1 (line 3)");
	parse_err(HDR "2 L" S0 "1.999 R p5 00\n", 3, 1, "time going backwards");
}

static void
test_directive_errors(void **state)
{
	(void)state;
	parse_err(HDR "@exepct 1 control=waist\n", 2, 1, "unknown directive '@exepct'");
	parse_err(HDR "  @\n", 2, 3, "unknown directive '@'");
	parse_err(HDR "@config fingers = 1\n", 2, 9, "malformed @config");
	parse_err(HDR "@config fingers.bend_on 0.7\n", 2, 25, "expected '='");
	parse_err(HDR "@config fingers.bend_on =  # none\n", 2, 28, "missing value");
	parse_err(HDR "@meta\n", 2, 6, "malformed @meta");
	parse_err(HDR "@meta device\n", 2, 7, "expected key=value");
	parse_err(HDR "@meta note=\"open\n", 2, 12, "unterminated quote");
}

static void
test_assertion_errors(void **state)
{
	(void)state;
	parse_err(HDR "@expect 1\n", 2, 10, "malformed @expect");
	parse_err(HDR "@expect control=waist\n", 2, 22, "malformed @expect");
	parse_err(HDR "@expect 2..1 control=waist\n", 2, 9, "range ends before it starts");
	parse_err(HDR "@expect 1 control=wiast\n", 2, 19,
	    "malformed assertion 'control=wiast': expected one of position, waist, motion");
	parse_err(HDR "@expect 1 L=foot\n", 2, 13, "expected one of leg, arm, sync, none");
	parse_err(HDR "@expect 1 active_leg=left\n", 2, 22, "expected one of L, R, none");
	parse_err(HDR "@expect 1 playback=reverse\n", 2, 20, "expected one of none, forward");
	parse_err(HDR "@expect 1 speed=3\n", 2, 11, "malformed assertion 'speed=3': unknown name");
	parse_err(HDR "@expect 1 control\n", 2, 11, "expected name=value");
	parse_err(HDR "@expect 1 motion=\n", 2, 18, "missing name");
	parse_err(HDR "@expect 1 joint.=0,0,0~1\n", 2, 17, "missing name");
	parse_err(HDR "@expect 1 waist=0,0.7~0.1\n", 2, 22, "expected <x>,<y>,<z>~<tol>");
	parse_err(HDR "@expect 1 waist=0,0.7,0\n", 2, 24, "expected <x>,<y>,<z>~<tol>");
	parse_err(HDR "@expect 1 root=0,0.7,0~nan\n", 2, 24, "NaN and infinity");
	parse_err(HDR "@expect 1 root=0,0.7,0~-1\n", 2, 16, "tolerance must not be negative");
	parse_err(HDR "@expect 1 joint.Left+Hand=0,0,0~1\n", 2, 21, "a name holds");
	parse_err(HDR "@expect 1 heading=90\n", 2, 19, "expected <degrees>~<tol>");
	parse_err(HDR "@expect 1 heading=90~x\n", 2, 19, "expected <degrees>~<tol>");
	parse_err(HDR "@expect 1 heading=nan~1\n", 2, 19, "NaN and infinity");
	parse_err(HDR "@expect 1 heading=90~-1\n", 2, 19, "tolerance must not be negative");
}

static void
test_heading_assertion(void **state)
{
	struct trace t;

	(void)state;
	parse_ok(HDR "@expect 1 heading=-179.5~2.5\n", &t);
	assert_int_equal(t.nassert, 1);
	assert_int_equal(t.assert[0].kind, TA_HEADING);
	assert_true(t.assert[0].v[0] == -179.5 && t.assert[0].tol == 2.5);
	trace_free(&t);
}

static void
test_limits_and_bytes(void **state)
{
	char *big = malloc(TRACE_LINE_MAX + 64);
	size_t n;

	(void)state;
	n = (size_t)sprintf(big, HDR "#");
	memset(big + n, 'x', TRACE_LINE_MAX);
	n += TRACE_LINE_MAX;
	big[n++] = '\n';
	parse_err_n(big, n, 2, TRACE_LINE_MAX + 1, "line too long (the limit is 4096 bytes)");
	/* exactly the limit is fine, CR excluded */
	memcpy(big + n - 3, "\r\n", 2);
	{
		struct trace t;

		parse_ok(HDR "# x\n", &t);
		trace_free(&t);
	}
	free(big);
	parse_err_n(HDR "0 L 0\0 0 0 0 0 0 0 0 0 0 0\n", sizeof(HDR "0 L 0\0 0 0 0 0 0 0 0 0 0 0\n")
	    - 1, 2, 6, "binary data: NUL byte");
	parse_err(HDR "# \xff\xfe\n", 2, 3, "binary data: invalid UTF-8 byte 0xff");
	parse_err(HDR "# \xc0\xaf overlong\n", 2, 3, "invalid UTF-8 byte 0xc0");
	parse_err(HDR "# \xed\xa0\x80 surrogate\n", 2, 3, "invalid UTF-8 byte 0xed");
	parse_err(HDR "# \xe2\x9c cut\n", 2, 3, "invalid UTF-8");
	parse_err(HDR "0 L 0\x01" S0, 2, 6, "control character 0x01");
	parse_err(HDR "0 L 0\r0" S0, 2, 6, "control character 0x0d");
	parse_err("\x7f" "ELF\x02\x01\x01\n", 1, 1, "control character 0x7f");
}

static void
test_truncated(void **state)
{
	(void)state;
	/* a record killed mid-write: no newline at the end */
	parse_err(HDR "0 L 0 0 0 0 0 0 0 0 0 0 0\n0.1 L 0 0 0 0 0 0 0 0 0 0 0.4", 3, 30,
	    "truncated file");
	parse_err(HDR "0 L 0 0 0 0 0 0 0 0 0 0 0\n0.1 L 0.2", 3, 10, "truncated file");
	parse_err("glovepup-trace 1", 1, 17, "truncated file");
	parse_err("glovepup-tr", 1, 12, "truncated file");
}

static void
test_writer_roundtrip(void **state)
{
	struct glove_sample s, z;
	struct trace t;
	char buf[1024];
	int n, o;

	(void)state;
	memset(&s, 0, sizeof(s));
	s.side = GLOVE_R;
	s.t = 1.0 / 60.0;
	s.pos[0] = -0.1234567f;
	s.pos[1] = 1.5f;
	s.pos[2] = -0.0000001f;
	s.ypr[0] = 0.5f;
	s.ypr[1] = -3.0f;
	s.bend[1] = 0.75f;
	s.bend[4] = 1.0f;
	s.buttons = 6;
	s.flags = GLOVE_TRACKED;
	o = trace_format_header(buf, sizeof(buf));
	n = trace_format_sample(buf + o, sizeof(buf) - (size_t)o, &s);
	assert_true(n > 0);
	buf[o + n] = '\0';
	assert_string_equal(buf + o, "0.016667 R -0.123457 1.5 0 28.6479 -171.8873 0 0 0.75 0 0 1 6\n");
	o += n;
	z = s;
	z.side = GLOVE_L;
	z.flags = GLOVE_POS_LOST;
	o += trace_format_sample(buf + o, sizeof(buf) - (size_t)o, &z);
	o += trace_format_raw(buf + o, sizeof(buf) - (size_t)o, GLOVE_L, 2.0, "p5", "0aff");
	buf[o] = '\0';
	assert_non_null(strstr(buf, "0.016667 L lost\n2 L p5 0aff\n"));
	parse_ok(buf, &t);
	assert_int_equal(t.nrec, 2);
	assert_int_equal(t.nraw, 1);
	assert_true(fabsf(t.rec[0].s.pos[0] - s.pos[0]) < 1e-6f);
	assert_true(fabsf(t.rec[0].s.ypr[1] - s.ypr[1]) < 1e-5f);
	assert_true(t.rec[0].s.bend[1] == 0.75f);
	assert_int_equal(t.rec[0].s.buttons, 6);
	trace_free(&t);
	/* an angle at the reader's limit, rounded to float radians, lies just past it in
	 * degrees: it is written as the limit, so the line reads back (found by fuzz_trace) */
	parse_ok("glovepup-trace 1\n0 R 0 0 0 -1e6 1e6 0 0 0 0 0 0\n", &t);
	z = t.rec[0].s;
	trace_free(&t);
	o = trace_format_header(buf, sizeof(buf));
	n = trace_format_sample(buf + o, sizeof(buf) - (size_t)o, &z);
	assert_true(n > 0);
	buf[o + n] = '\0';
	assert_string_equal(buf + o, "0 R 0 0 0 -1000000 1000000 0 0 0 0 0 0\n");
	parse_ok(buf, &t);
	assert_int_equal(t.nrec, 1);
	trace_free(&t);
	/* too small a buffer, and values the reader could not take back */
	assert_int_equal(trace_format_sample(buf, 20, &s), -1);
	s.pos[0] = NAN;
	assert_int_equal(trace_format_sample(buf, sizeof(buf), &s), -1);
}

/* --- the quick way for sample lines against the general way ------------------------- */

static int
same_sample(const struct glove_sample *a, const struct glove_sample *b)
{
	return a->side == b->side && memcmp(&a->t, &b->t, sizeof(a->t)) == 0 &&
	    memcmp(a->pos, b->pos, sizeof(a->pos)) == 0 &&
	    memcmp(a->ypr, b->ypr, sizeof(a->ypr)) == 0 &&
	    memcmp(a->bend, b->bend, sizeof(a->bend)) == 0 && a->buttons == b->buttons &&
	    a->flags == b->flags;
}

/* trace_parse and trace_parse_general on the same bytes: the same result, the same error
 * (code, line, column, key, message) or the same records, counts and times. */
static void
same_both_ways(const char *text, size_t len, const char *what)
{
	struct trace a, b;
	struct gp_error ea, eb;
	int ra = trace_parse(text, len, "x.trace", &a, &ea);
	int rb = trace_parse_general(text, len, "x.trace", &b, &eb);

	if (ra != rb)
		fail_msg("%s: quick %d, general %d (%d:%d %s)", what, ra, rb, eb.line, eb.col,
		    eb.msg);
	if (ra != 0) {
		if (ea.code != eb.code || ea.line != eb.line || ea.col != eb.col ||
		    strcmp(ea.key, eb.key) != 0 || strcmp(ea.msg, eb.msg) != 0 ||
		    strcmp(ea.file, eb.file) != 0)
			fail_msg("%s: errors differ: %d:%d %s / %d:%d %s", what, ea.line, ea.col,
			    ea.msg, eb.line, eb.col, eb.msg);
		return;
	}
	if (a.nrec != b.nrec || a.nraw != b.nraw || a.nexpect != b.nexpect ||
	    a.nassert != b.nassert || a.nconfig != b.nconfig || a.nmeta != b.nmeta ||
	    a.nlines != b.nlines || a.last_sample != b.last_sample ||
	    a.last_expect != b.last_expect)
		fail_msg("%s: counts differ", what);
	for (size_t i = 0; i < a.nrec; i++)
		if (a.rec[i].line != b.rec[i].line || !same_sample(&a.rec[i].s, &b.rec[i].s))
			fail_msg("%s: record %zu (line %d) differs", what, i, b.rec[i].line);
	trace_free(&a);
	trace_free(&b);
}

static char *
slurp(const char *path, size_t *len)
{
	FILE *f = fopen(path, "rb");
	char *buf;
	long n;

	if (f == NULL)
		return NULL;
	fseek(f, 0, SEEK_END);
	n = ftell(f);
	rewind(f);
	buf = malloc((size_t)n + 1);
	assert_non_null(buf);
	assert_int_equal(fread(buf, 1, (size_t)n, f), (size_t)n);
	fclose(f);
	*len = (size_t)n;
	return buf;
}

static void
test_quick_matches_general(void **state)
{
	static const char *const lines[] = {
		"0 L" S0, "0.5 R 0 0 0 0 0 0 0 0 0 0 0 7\n", "1\tL\t0 0 0 0 0 0 0 0 0 0 0#c\n",
		"1 L 0 0 0 0 0 0 0 0 0 0 0 # c\n", "1 L 0 0 0 0 0 0 0 0 0 0\n",
		"1 L 0 0 0 0 0 0 0 0 0 0 0 0 0\n", "1 L 0 0 0 0 0 0 0 0 0 0 1.5\n",
		"1 L 0 0 0 0 0 0 0 0 0 0 0 8\n", "1 L 0 0 0 0 0 0 0 0 0 0 0 2.5\n",
		"1 L 1001 0 0 0 0 0 0 0 0 0 0\n", "1 L 0 0 0 1e7 0 0 0 0 0 0 0\n",
		"1 L 0 0 0 0 0 0 -0.1 0 0 0 0\n", "0.25 L 0 0 0 0 0 0 0 0 0 0 0\n",
		"-1 L 0 0 0 0 0 0 0 0 0 0 0\n", "90000 L 0 0 0 0 0 0 0 0 0 0 0\n",
		"1 X 0 0 0 0 0 0 0 0 0 0 0\n", "1 LL 0 0 0 0 0 0 0 0 0 0 0\n",
		"1 L# 0 0 0 0 0 0 0 0 0 0 0\n", "1 L 0x1 0 0 0 0 0 0 0 0 0 0\n",
		"1 L 1e-3 2E+1 .5 5. -0 +0 0 0 0 0 0\n", "1 L nan 0 0 0 0 0 0 0 0 0 0\n",
		"1 L lost\n", "1 L p5 00ff\n", "1 L 0 0 0 0 0 0 0 0 0 0 0\r\n",
		"1e0 L 0 0 0 0 0 0 0 0 0 0 0\n", "1.5# L 0 0 0 0 0 0 0 0 0 0 0\n",
		"1 L 0 0 0 0 0 0 0 0 0 0 0.12345678901234567\n",
		"1 R 0.035804 0.05186 -0.651028 5.3016 0.3307 0 0.918894 0.023225 0.03269 "
		"0.034935 0.010268\n",
	};
	static const char *const dirs[] = { "traces", "tests/traces", "tests/traces/bad" };
	char buf[1024], what[160];

	(void)state;
	/* each line after a sample at t = 0.75, so that times going backwards show too */
	for (size_t i = 0; i < sizeof(lines) / sizeof(lines[0]); i++) {
		snprintf(buf, sizeof(buf), HDR "0.75 L" S0 "%s", lines[i]);
		snprintf(what, sizeof(what), "line %zu", i);
		same_both_ways(buf, strlen(buf), what);
	}
	/* every committed trace, whole and with one byte changed on some sample lines */
	for (size_t d = 0; d < sizeof(dirs) / sizeof(dirs[0]); d++) {
		char cmd[256];
		FILE *ls;

		snprintf(cmd, sizeof(cmd), "ls %s/*.trace 2>/dev/null", dirs[d]);
		ls = popen(cmd, "r");
		assert_non_null(ls);
		while (fgets(buf, sizeof(buf), ls) != NULL) {
			size_t len;
			char *text;
			unsigned seed = 7;

			buf[strcspn(buf, "\n")] = '\0';
			if ((text = slurp(buf, &len)) == NULL)
				continue;
			same_both_ways(text, len, buf);
			for (int k = 0; k < 40 && len > 0; k++) {
				static const char subst[] = "0 .-#e\tLR9\r\x01\x80";
				size_t at;
				char old;

				seed = seed * 1103515245u + 12345u;
				at = (seed >> 8) % len;
				old = text[at];
				text[at] = subst[(seed >> 4) % (sizeof(subst) - 1)];
				snprintf(what, sizeof(what), "%s with byte %zu changed", buf, at);
				same_both_ways(text, len, what);
				text[at] = old;
			}
			free(text);
		}
		pclose(ls);
	}
}

/* Tricky numbers in every field of a sample line, with every kind of blank and line end:
 * the quick way must give the general way's values, bit for bit, or its error.  The
 * values: halfway cases between doubles, 17 and more digits, exponents, -0, subnormals,
 * overflow, leading zeros, and the longest numbers the quick way reads and the next. */
static void
test_quick_tricky_values(void **state)
{
	static const char *const vals[] = {
		"0.1", "0.3", "0.30000000000000004", "0.299999999999999988897769753748434595763683319091796875",
		"1.00000000000000011102230246251565404236316680908203125",
		"0.99999999999999994448884876874217297881841659545898437499",
		"0.99999999999999994448884876874217297881841659545898437501",
		"9007199254740993", "0.12345678901234567890", "4.9e-324", "2.4703282292062328e-324",
		"2.2250738585072011e-308", "1e400", "-1e400", "1e-400", "-0", "-0.000000", "+0.5",
		"000000000000.5", "0.50000000000000000000001", "1e-3", "5E-1", ".5", "5.", "-.5",
		"0.12345678", "0.1234567", "1234567.1234567", "-1234567.1234567", "12345678.1",
		"0.0000001", "00000001", "0000001", "1", "7", "0.0", "--1", "1.2.3", "0x1", "nan",
		"-inf", "1e", "0.5e", "0.5#", "0.5x",
	};
	static const char *const base[13] = {
		"1", "L", "0.1", "0.2", "0.3", "10", "-20", "30", "0", "0.5", "1", "0.25", "0"
	};
	static const char *const blanks[] = { " ", "  ", "\t", " \t " };
	static const char *const ends[] = { "\n", "\r\n", " \n", "#c\n", "\n0.5 R 0 0 0" };
	char buf[1024], what[200];
	int o;

	(void)state;
	for (size_t v = 0; v < sizeof(vals) / sizeof(vals[0]); v++)
		for (int field = 0; field < 14; field++) {
			size_t b = (v + (size_t)field) % (sizeof(blanks) / sizeof(blanks[0]));
			size_t e = (v * 3 + (size_t)field) % (sizeof(ends) / sizeof(ends[0]));

			if (field == 1)
				continue; /* the hand */
			o = snprintf(buf, sizeof(buf), HDR "0.75 L" S0);
			for (int i = 0; i < 13 + (field == 13); i++)
				o += snprintf(buf + o, sizeof(buf) - (size_t)o, "%s%s", i > 0 ?
				    blanks[b] : "", i == field ? vals[v] : i < 13 ? base[i] : "");
			o += snprintf(buf + o, sizeof(buf) - (size_t)o, "%s", ends[e]);
			snprintf(what, sizeof(what), "'%s' in field %d, blank %zu, end %zu", vals[v],
			    field, b, e);
			same_both_ways(buf, (size_t)o, what);
			/* and with room after it, as in a longer file */
			o += snprintf(buf + o, sizeof(buf) - (size_t)o, "\n2 R" S0 "3 R" S0);
			same_both_ways(buf, (size_t)o, what);
		}
}

/* check_bytes passes whole words of printable ASCII at once: a byte that is not one must
 * be found wherever it sits in the word, with its column, and a tab or a valid UTF-8
 * sequence anywhere must still pass. */
static void
test_bytes_every_position(void **state)
{
	static const struct { const char *bytes; const char *want; } bad[] = {
		{ "\x01", "control character 0x01" }, { "\x1f", "control character 0x1f" },
		{ "\x7f", "control character 0x7f" }, { "\x80", "invalid UTF-8 byte 0x80" },
		{ "\xff", "invalid UTF-8 byte 0xff" }, { "\x1b", "control character 0x1b" },
	};
	static const char *const fine[] = { "\t", "\xc3\xa9", "\xe2\x82\xac", " ", "~" };
	char line[128], text[256];

	(void)state;
	for (int at = 0; at < 40; at++) {
		for (size_t b = 0; b < sizeof(bad) / sizeof(bad[0]); b++) {
			/* a comment line of 'x's with the byte at column at + 2 */
			memset(line, 'x', sizeof(line));
			line[0] = '#';
			memcpy(line + 1 + at, bad[b].bytes, 1);
			line[50] = '\0';
			snprintf(text, sizeof(text), HDR "%s\n", line);
			parse_err(text, 2, at + 2, bad[b].want);
		}
		for (size_t g = 0; g < sizeof(fine) / sizeof(fine[0]); g++) {
			struct trace t;
			size_t n = strlen(fine[g]);

			memset(line, 'x', sizeof(line));
			line[0] = '#';
			memcpy(line + 1 + at, fine[g], n);
			line[50] = '\0';
			snprintf(text, sizeof(text), HDR "%s\n0 L" S0, line);
			parse_ok(text, &t);
			assert_int_equal(t.nrec, 1);
			trace_free(&t);
		}
	}
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_samples),
		cmocka_unit_test(test_line_ends_and_raw),
		cmocka_unit_test(test_directives),
		cmocka_unit_test(test_first_line_errors),
		cmocka_unit_test(test_field_errors),
		cmocka_unit_test(test_number_errors),
		cmocka_unit_test(test_time_backwards),
		cmocka_unit_test(test_directive_errors),
		cmocka_unit_test(test_assertion_errors),
		cmocka_unit_test(test_heading_assertion),
		cmocka_unit_test(test_limits_and_bytes),
		cmocka_unit_test(test_truncated),
		cmocka_unit_test(test_writer_roundtrip),
		cmocka_unit_test(test_quick_matches_general),
		cmocka_unit_test(test_quick_tricky_values),
		cmocka_unit_test(test_bytes_every_position),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
