/* SPDX-License-Identifier: MIT */
/* trace.c - reading glovepup trace files (docs/trace-format.md §1-3, §6) into a struct trace, and the
 * writer's line formatters.
 *
 * One pass over the buffer, line by line.  A plain sample line is read the quick way, in
 * one pass from the buffer (quick_line); any other line, and any line the quick way finds
 * anything unusual in, the general way: first checked as bytes (length, NUL and control
 * bytes, UTF-8), then split into fields at spaces and tabs with '#' comments cut off, then
 * read as a sample, a raw device line or a directive.  The first problem stops the parse:
 * the error names the line and the 1-based byte column. */
#include "core/format/trace.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/base/bigmem.h"
#include "core/base/file.h"
#include "core/step/ctl.h"
#include "core/base/num.h"

#define MAX_FIELDS 32
#define DEG2RAD 0.017453292519943295

struct field {
	const char *s;
	int len;
	int col;
};

/* Parser state for one trace. */
struct parser {
	struct trace *t;
	struct gp_error *err;
	const char *line;          /* start of the current line */
	int lineno;
	size_t cap_rec, cap_raw, cap_text, cap_expect, cap_assert, cap_config, cap_meta;
	double last_t;             /* time of the previous sample line */
	int last_t_line;
	struct glove_sample held[2]; /* the latest sample per hand, for `lost` lines */
	int general_only;          /* 1: no sample line takes the quick way (the reference) */
};

static const char *const finger_names[FINGER_COUNT] = {
	"thumb", "index", "middle", "ring", "pinky"
};
static const char *const field_names[13] = {
	"t", "hand", "x", "y", "z", "yaw", "pitch", "roll",
	"thumb", "index", "middle", "ring", "pinky"
};

static int
perr(struct parser *p, int code, int col, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static int
perr(struct parser *p, int code, int col, const char *fmt, ...)
{
	char msg[GP_ERR_MSG_MAX];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	return gp_error_set(p->err, code, p->t->name, p->lineno, col, "%s", msg);
}

/* Grow *arr (elements of size sz) so that it holds at least n + 1. */
static int
grow(struct parser *p, void **arr, size_t *cap, size_t n, size_t sz)
{
	void *q;
	size_t nc;

	if (n < *cap)
		return 0;
	nc = *cap != 0 ? *cap * 2 : 64;
	q = realloc(*arr, nc * sz);
	if (q == NULL)
		return gp_error_set(p->err, GP_ENOMEM, p->t->name, p->lineno, 0, "out of memory");
	*arr = q;
	*cap = nc;
	return 0;
}

static int
field_is(const struct field *f, const char *s)
{
	size_t n = strlen(s);

	return (size_t)f->len == n && memcmp(f->s, s, n) == 0;
}

/* Blocks of strings that never move once written, so assertions can point into them. */
struct trace_pool {
	struct trace_pool *next;
	size_t used, cap;
	char data[];
};

#define POOL_BLOCK ((size_t)64 << 10)

/* A NUL-terminated copy of [s, s + len) in t's pool, or NULL when out of memory. */
static const char *
pool_str(struct trace *t, const char *s, size_t len)
{
	struct trace_pool *b = t->pool;
	char *d;

	if (len == 0)
		return "";
	if (b == NULL || b->cap - b->used < len + 1) {
		size_t cap = len + 1 > POOL_BLOCK ? len + 1 : POOL_BLOCK;

		if ((b = malloc(sizeof(*b) + cap)) == NULL)
			return NULL;
		b->next = t->pool;
		b->used = 0;
		b->cap = cap;
		t->pool = b;
	}
	d = b->data + b->used;
	memcpy(d, s, len);
	d[len] = '\0';
	b->used += len + 1;
	return d;
}

/* Copy a field into a NUL-terminated buffer of n bytes, cutting it if needed. */
static void
field_copy(char *dst, size_t n, const char *s, int len)
{
	size_t l = (size_t)len < n - 1 ? (size_t)len : n - 1;

	memcpy(dst, s, l);
	dst[l] = '\0';
}

/* --- bytes ------------------------------------------------------------------------- */

/* Check the bytes of one line [s, s + len) (its LF excluded) and find where its content
 * ends: a CR just before the LF is part of the line end.  Returns 0 or an error. */
static int
check_bytes(struct parser *p, const char *s, size_t len, size_t *content_len)
{
	const unsigned char *u = (const unsigned char *)s;
	size_t i = 0;
	char hex[8];

	if (len > 0 && u[len - 1] == '\r')
		len--;
	while (i < len) {
		unsigned c = u[i];

		/* eight bytes at once while all are printable ASCII (0x20..0x7e): no byte has
		 * its top bit set, none is below 0x20 (subtracting 0x20 would borrow) and none
		 * is 0x7f (adding 1 would reach 0x80); the byte loop below is the rule */
		if (len - i >= 8) {
			uint64_t w;

			memcpy(&w, u + i, 8);
			if (((w | (w - UINT64_C(0x2020202020202020)) |
			    (w + UINT64_C(0x0101010101010101))) & UINT64_C(0x8080808080808080)) == 0) {
				i += 8;
				continue;
			}
		}

		if (c >= 0x20 && c < 0x7f) {
			i++;
			continue;
		}
		if (c == '\t') {
			i++;
			continue;
		}
		if (c >= 0x80) {
			int n = gp_utf8_len(u + i, len - i);

			if (n > 0) {
				i += (size_t)n;
				continue;
			}
			snprintf(hex, sizeof(hex), "0x%02x", c);
			return perr(p, GP_EPARSE, (int)i + 1,
			    "binary data: invalid UTF-8 byte %s (a trace is UTF-8 text)", hex);
		}
		if (c == 0)
			return perr(p, GP_EPARSE, (int)i + 1,
			    "binary data: NUL byte (a trace is UTF-8 text)");
		snprintf(hex, sizeof(hex), "0x%02x", c);
		return perr(p, GP_EPARSE, (int)i + 1,
		    "binary data: control character %s (a trace is UTF-8 text)", hex);
	}
	*content_len = len;
	return 0;
}

/* Split [s, s + len) into fields; a '#' starts a comment.  Returns the field count, which
 * may exceed MAX_FIELDS (only the first MAX_FIELDS are stored). */
enum { C_BLANK = 1, C_HASH = 2 };
static const unsigned char char_class[256] = {
	['\t'] = C_BLANK, [' '] = C_BLANK, ['#'] = C_HASH
};

static int
split(const char *s, size_t len, struct field *f)
{
	const unsigned char *u = (const unsigned char *)s;
	size_t i = 0;
	int n = 0;

	for (;;) {
		while (i < len && char_class[u[i]] == C_BLANK)
			i++;
		if (i >= len || s[i] == '#')
			return n;
		size_t b = i;

		while (i < len && char_class[u[i]] == 0)
			i++;
		if (n < MAX_FIELDS) {
			f[n].s = s + b;
			f[n].len = (int)(i - b);
			f[n].col = (int)b + 1;
		}
		n++;
	}
}

/* --- numbers ------------------------------------------------------------------------ */

static int
looks_nonfinite(const char *s, int len)
{
	if (len > 0 && (*s == '+' || *s == '-')) {
		s++;
		len--;
	}
	return len >= 3 && ((s[0] | 0x20) == 'n' || (s[0] | 0x20) == 'i') &&
	    ((s[1] | 0x20) == 'a' || (s[1] | 0x20) == 'n');
}

/* Parse the whole of [s, s + len) as a number named `what`; col is where s starts. */
static int
parse_num(struct parser *p, const char *s, int len, int col, const char *what, double *out)
{
	const char *stop;
	char tok[48];
	int rc = num_parse(s, s + len, out, &stop);

	if (rc == NUM_OK && stop == s + len)
		return 0;
	/* the token is quoted only when something is wrong with it */
	field_copy(tok, sizeof(tok), s, len);
	if (looks_nonfinite(s, len))
		return perr(p, GP_EPARSE, col, "%s: NaN and infinity are not allowed (got '%s')",
		    what, tok);
	if (rc == NUM_RANGE)
		return perr(p, GP_ERANGE, col, "%s: number '%s' is out of range", what, tok);
	if (rc == NUM_OK)
		col += (int)(stop - s);
	return perr(p, GP_EPARSE, col, "%s: malformed number '%s'", what, tok);
}

static int
parse_field_num(struct parser *p, const struct field *f, const char *what, double *out)
{
	return parse_num(p, f->s, f->len, f->col, what, out);
}

static int
check_range(struct parser *p, const struct field *f, const char *what, double v, double lim)
{
	char tok[48], buf[40];

	if (v >= -lim && v <= lim)
		return 0;
	field_copy(tok, sizeof(tok), f->s, f->len);
	snprintf(buf, sizeof(buf), "%s outside [-%g, %g]", what, lim, lim);
	return perr(p, GP_ERANGE, f->col, "%s: %s", buf, tok);
}

/* A time: a number in [0, TRACE_MAX_TIME]. */
static int
parse_time(struct parser *p, const char *s, int len, int col, double *out)
{
	char tok[48];
	int rc = parse_num(p, s, len, col, "time", out);

	if (rc != 0 || (*out >= 0 && *out <= TRACE_MAX_TIME))
		return rc;
	field_copy(tok, sizeof(tok), s, len);
	if (*out < 0)
		return perr(p, GP_ERANGE, col, "time %s is negative (times count from 0)", tok);
	return perr(p, GP_ELIMIT, col, "time %s is past the limit of 86400 s (24 h)", tok);
}

/* --- sample lines --------------------------------------------------------------------- */

static int
parse_hand(struct parser *p, const struct field *f, int *side)
{
	char tok[48];

	if (field_is(f, "L")) {
		*side = GLOVE_L;
		return 0;
	}
	if (field_is(f, "R")) {
		*side = GLOVE_R;
		return 0;
	}
	field_copy(tok, sizeof(tok), f->s, f->len);
	return perr(p, GP_EPARSE, f->col, "unknown hand '%s' (expected L or R)", tok);
}

/* Time and hand of any sample-like line, with the non-decreasing check. */
static int
parse_t_hand(struct parser *p, const struct field *f, double *t, int *side)
{
	char a[48], b[64];
	int rc = parse_time(p, f[0].s, f[0].len, f[0].col, t);

	if (rc != 0)
		return rc;
	if (*t < p->last_t) {
		field_copy(a, sizeof(a), f[0].s, f[0].len);
		snprintf(b, sizeof(b), "%.6g (line %d)", p->last_t, p->last_t_line);
		return perr(p, GP_EPARSE, f[0].col,
		    "time going backwards: %s is before the previous sample's %s", a, b);
	}
	rc = parse_hand(p, &f[1], side);
	if (rc != 0)
		return rc;
	p->last_t = *t;
	p->last_t_line = p->lineno;
	return 0;
}

static int
push_rec(struct parser *p, const struct glove_sample *s)
{
	struct trace *t = p->t;

	if (t->nrec == p->cap_rec) {
		/* rec[] is a big array (bigmem.h): cheap pages */
		void *q = p->cap_rec < SIZE_MAX / 2 / sizeof(*t->rec) ?
		    gp_big_realloc(t->rec, 2 * p->cap_rec * sizeof(*t->rec)) : NULL;

		if (q == NULL)
			return gp_error_set(p->err, GP_ENOMEM, t->name, p->lineno, 0,
			    "out of memory");
		t->rec = q;
		p->cap_rec *= 2;
	}
	t->rec[t->nrec].s = *s;
	t->rec[t->nrec].line = p->lineno;
	t->nrec++;
	t->last_sample = s->t;
	p->held[s->side] = *s;
	return 0;
}

static int
parse_sample(struct parser *p, const struct field *f, int nf)
{
	struct glove_sample s;
	double v;
	int rc;

	memset(&s, 0, sizeof(s));
	if ((rc = parse_t_hand(p, f, &s.t, &s.side)) != 0)
		return rc;
	for (int i = 0; i < 6; i++) {
		if ((rc = parse_field_num(p, &f[2 + i], field_names[2 + i], &v)) != 0)
			return rc;
		if (i < 3) {
			if ((rc = check_range(p, &f[2 + i], field_names[2 + i], v,
			    TRACE_MAX_POS)) != 0)
				return rc;
			s.pos[i] = (float)v;
		} else {
			if ((rc = check_range(p, &f[2 + i], field_names[2 + i], v,
			    TRACE_MAX_ANGLE)) != 0)
				return rc;
			s.ypr[i - 3] = (float)(v * DEG2RAD);
		}
	}
	for (int i = 0; i < FINGER_COUNT; i++) {
		const struct field *g = &f[8 + i];
		char tok[48];

		if ((rc = parse_field_num(p, g, finger_names[i], &v)) != 0)
			return rc;
		if (!(v >= 0 && v <= 1)) {
			field_copy(tok, sizeof(tok), g->s, g->len);
			return perr(p, GP_ERANGE, g->col, "%s bend %s outside [0, 1]",
			    finger_names[i], tok);
		}
		s.bend[i] = (float)v;
	}
	if (nf == 14) {
		if ((rc = parse_field_num(p, &f[13], "buttons", &v)) != 0)
			return rc;
		if (!(v >= 0 && v <= 7 && v == (double)(int)v))
			return perr(p, GP_ERANGE, f[13].col,
			    "buttons must be an integer 0..7 (A=1, B=2, C=4)");
		s.buttons = (unsigned)v;
	}
	s.flags = GLOVE_TRACKED;
	return push_rec(p, &s);
}

static int
parse_lost(struct parser *p, const struct field *f)
{
	struct glove_sample s;
	double t;
	int side, rc;

	if ((rc = parse_t_hand(p, f, &t, &side)) != 0)
		return rc;
	s = p->held[side];
	s.side = side;
	s.t = t;
	s.flags = GLOVE_POS_LOST | GLOVE_ORI_LOST;
	return push_rec(p, &s);
}

static int
hex_val(char c)
{
	if (c >= '0' && c <= '9')
		return c - '0';
	c = (char)(c | 0x20);
	if (c >= 'a' && c <= 'f')
		return c - 'a' + 10;
	return -1;
}

static int
check_hex(struct parser *p, const struct field *h)
{
	if (h->len % 2 != 0 || h->len > 2 * TRACE_RAW_MAX)
		return perr(p, GP_EPARSE, h->col, "raw p5 report: expected an even number of hex "
		    "digits, 2 to 512");
	for (int i = 0; i < h->len; i++)
		if (hex_val(h->s[i]) < 0)
			return perr(p, GP_EPARSE, h->col + i, "raw p5 report: not a hex digit");
	return 0;
}

static int
parse_raw(struct parser *p, const struct field *f, int nf)
{
	struct trace *t = p->t;
	struct trace_raw *r;
	double tm;
	int side, rc, len;

	if (nf > 3 + TRACE_RAW_TOKENS)
		return perr(p, GP_ELIMIT, f[3 + TRACE_RAW_TOKENS].col, "too many reports on a raw "
		    "line (the limit is %d)", TRACE_RAW_TOKENS);
	for (int i = 3; i < nf; i++)
		if ((rc = check_hex(p, &f[i])) != 0)
			return rc;
	if ((rc = parse_t_hand(p, f, &tm, &side)) != 0)
		return rc;
	if ((rc = grow(p, (void **)&t->raw, &p->cap_raw, t->nraw, sizeof(*t->raw))) != 0)
		return rc;
	len = f[nf - 1].col + f[nf - 1].len - f[3].col;
	while (t->nrawtext + (size_t)len >= p->cap_text) {
		char *q = realloc(t->rawtext, p->cap_text != 0 ? p->cap_text * 2 : 4096);

		if (q == NULL)
			return gp_error_set(p->err, GP_ENOMEM, t->name, p->lineno, 0, "out of memory");
		t->rawtext = q;
		p->cap_text = p->cap_text != 0 ? p->cap_text * 2 : 4096;
	}
	r = &t->raw[t->nraw++];
	memset(r, 0, sizeof(*r));
	r->t = tm;
	r->side = side;
	r->line = p->lineno;
	r->col = f[3].col;
	field_copy(r->kind, sizeof(r->kind), f[2].s, f[2].len);
	r->off = t->nrawtext;
	r->len = len;
	memcpy(t->rawtext + t->nrawtext, f[3].s, (size_t)len);
	t->nrawtext += (size_t)len;
	t->last_sample = tm;
	return 0;
}

static int
is_word(const struct field *f)
{
	return f->len > 0 && ((f->s[0] | 0x20) >= 'a' && (f->s[0] | 0x20) <= 'z');
}

/* A sample line: 13 or 14 fields, `t hand lost`, or a raw line `t hand p5 hex`. */
static int
parse_record(struct parser *p, const struct field *f, int nf, size_t content_len)
{
	char n[16];

	if (nf >= 3 && field_is(&f[2], "lost")) {
		if (nf == 3)
			return parse_lost(p, f);
		snprintf(n, sizeof(n), "%d", nf);
		return perr(p, GP_EPARSE, f[3].col,
		    "wrong field count: %s fields, a lost line has 3 (t hand lost)", n);
	}
	if (nf >= 3 && field_is(&f[2], "p5")) {
		if (nf >= 4)
			return parse_raw(p, f, nf);
		return perr(p, GP_EPARSE, (int)content_len + 1,
		    "wrong field count: 3 fields, a raw line has 4 or more (t hand p5 hex...)");
	}
	if (nf >= 3 && nf != 13 && nf != 14 && is_word(&f[2])) {
		char tok[48];

		field_copy(tok, sizeof(tok), f[2].s, f[2].len);
		return perr(p, GP_EPARSE, f[2].col, "unknown sample kind '%s' (expected a "
		    "number, 'lost' or the raw kind 'p5')", tok);
	}
	if (nf == 13 || nf == 14)
		return parse_sample(p, f, nf);
	snprintf(n, sizeof(n), "%d", nf);
	return perr(p, GP_EPARSE, nf > 14 ? f[14].col : (int)content_len + 1,
	    "wrong field count: %s fields, a sample line has 13 or 14 (t hand x y z yaw pitch "
	    "roll thumb index middle ring pinky [buttons])", n);
}

/* --- directives ------------------------------------------------------------------------ */

static const char *const family_vals[] = { "position", "waist", "motion", NULL };
static const char *const hand_vals[] = { "none", "leg", "arm", "sync", NULL };
static const char *const playback_vals[] = { "none", "forward", "backward", NULL };
static const char *const leg_vals[] = { "none", "L", "R", NULL };

static int
lookup(const char *const *vals, const char *s, int len)
{
	for (int i = 0; vals[i] != NULL; i++)
		if (strlen(vals[i]) == (size_t)len && memcmp(vals[i], s, (size_t)len) == 0)
			return i;
	return -1;
}

const char *
trace_value_name(int kind, int ival)
{
	const char *const *vals;
	int n;

	switch (kind) {
	case TA_CONTROL:
		vals = family_vals, n = 3;
		break;
	case TA_HAND:
		vals = hand_vals, n = 4;
		break;
	case TA_ACTIVE_LEG:
		vals = leg_vals, n = 3, ival++;
		break;
	case TA_PLAYBACK:
		vals = playback_vals, n = 3;
		break;
	default:
		return "?";
	}
	return ival >= 0 && ival < n ? vals[ival] : "?";
}

static int
bad_assert(struct parser *p, const struct trace_assert *a, int col, const char *why)
{
	return perr(p, GP_EPARSE, col, "malformed assertion '%s': %s", a->text, why);
}

/* "<x>,<y>,<z>~<tol>" at [s, s + len), column col. */
static int
parse_vector(struct parser *p, struct trace_assert *a, const char *s, int len, int col)
{
	static const char seps[4] = { ',', ',', '~', '\0' };
	const char *q = s, *end = s + len, *stop;

	for (int i = 0; i < 4; i++) {
		double v;
		int rc = num_parse(q, end, &v, &stop);

		if (rc != NUM_OK || (seps[i] != '\0' && (stop >= end || *stop != seps[i])) ||
		    (seps[i] == '\0' && stop != end)) {
			if (looks_nonfinite(q, (int)(end - q)))
				return bad_assert(p, a, col + (int)(q - s),
				    "NaN and infinity are not allowed");
			return bad_assert(p, a, col + (int)((rc == NUM_OK ? stop : q) - s),
			    "expected <x>,<y>,<z>~<tol> (metres)");
		}
		if (i < 3)
			a->v[i] = v;
		else
			a->tol = v;
		q = stop + 1;
	}
	if (a->tol < 0)
		return bad_assert(p, a, col, "the tolerance must not be negative");
	return 0;
}

/* "<degrees>~<tol>" at [s, s + len), column col: a heading. */
static int
parse_heading(struct parser *p, struct trace_assert *a, const char *s, int len, int col)
{
	const char *end = s + len, *stop;
	double v, tol;
	int rc = num_parse(s, end, &v, &stop);

	if (rc == NUM_OK && stop < end && *stop == '~') {
		const char *q = stop + 1;

		rc = num_parse(q, end, &tol, &stop);
		if (rc == NUM_OK && stop == end) {
			if (tol < 0)
				return bad_assert(p, a, col, "the tolerance must not be negative");
			a->v[0] = v;
			a->tol = tol;
			return 0;
		}
	}
	if (looks_nonfinite(s, len))
		return bad_assert(p, a, col, "NaN and infinity are not allowed");
	return bad_assert(p, a, col, "expected <degrees>~<tol>");
}

static int
parse_enum(struct parser *p, struct trace_assert *a, const char *const *vals, const char *v,
    int vlen, int vcol, const char *expect)
{
	char why[160];

	a->ival = lookup(vals, v, vlen);
	if (a->ival >= 0)
		return 0;
	snprintf(why, sizeof(why), "expected one of %s", expect);
	return bad_assert(p, a, vcol, why);
}

static int
is_name_char(char c)
{
	return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
	    c == '_' || c == '-' || c == '.' || c == ':';
}

static int
parse_name(struct parser *p, struct trace_assert *a, const char *s, int len, int col)
{
	if (len == 0)
		return bad_assert(p, a, col, "missing name");
	if (len >= TRACE_NAME_MAX)
		return bad_assert(p, a, col, "name too long (limit 63 bytes)");
	for (int i = 0; i < len; i++)
		if (!is_name_char(s[i]))
			return bad_assert(p, a, col + i, "a name holds letters, digits and _-.:");
	if ((a->name = pool_str(p->t, s, (size_t)len)) == NULL)
		return perr(p, GP_ENOMEM, 0, "out of memory");
	a->name_col = col;
	return 0;
}

/* One `name=value` assertion in field f. */
static int
parse_assert(struct parser *p, const struct field *f, struct trace_assert *a)
{
	const char *eq = memchr(f->s, '=', (size_t)f->len);
	const char *v;
	int klen, vlen, vcol;

	memset(a, 0, sizeof(*a));
	a->name = "";
	a->line = p->lineno;
	a->col = f->col;
	a->text = pool_str(p->t, f->s, f->len < TRACE_TEXT_MAX - 1 ? (size_t)f->len :
	    TRACE_TEXT_MAX - 1);
	if (a->text == NULL)
		return perr(p, GP_ENOMEM, 0, "out of memory");
	if (eq == NULL || eq == f->s)
		return bad_assert(p, a, f->col, "expected name=value");
	klen = (int)(eq - f->s);
	v = eq + 1;
	vlen = f->len - klen - 1;
	vcol = f->col + klen + 1;
	if (klen == 7 && memcmp(f->s, "control", 7) == 0) {
		a->kind = TA_CONTROL;
		return parse_enum(p, a, family_vals, v, vlen, vcol, "position, waist, motion");
	}
	if (klen == 1 && (f->s[0] == 'L' || f->s[0] == 'R')) {
		a->kind = TA_HAND;
		a->side = f->s[0] == 'L' ? GLOVE_L : GLOVE_R;
		return parse_enum(p, a, hand_vals, v, vlen, vcol, "leg, arm, sync, none");
	}
	if (klen == 10 && memcmp(f->s, "active_leg", 10) == 0) {
		a->kind = TA_ACTIVE_LEG;
		if (parse_enum(p, a, leg_vals, v, vlen, vcol, "L, R, none") != 0)
			return p->err != NULL ? p->err->code : GP_EPARSE;
		a->ival--; /* none -1, L 0, R 1 */
		return 0;
	}
	if (klen == 8 && memcmp(f->s, "playback", 8) == 0) {
		a->kind = TA_PLAYBACK;
		return parse_enum(p, a, playback_vals, v, vlen, vcol, "none, forward, backward");
	}
	if (klen == 6 && memcmp(f->s, "motion", 6) == 0) {
		a->kind = TA_MOTION;
		return parse_name(p, a, v, vlen, vcol);
	}
	if (klen >= 6 && memcmp(f->s, "joint.", 6) == 0) {
		int rc;

		a->kind = TA_JOINT;
		if ((rc = parse_name(p, a, f->s + 6, klen - 6, f->col + 6)) != 0)
			return rc;
		return parse_vector(p, a, v, vlen, vcol);
	}
	if ((klen == 5 && memcmp(f->s, "waist", 5) == 0) ||
	    (klen == 4 && memcmp(f->s, "root", 4) == 0)) {
		a->kind = klen == 5 ? TA_WAIST : TA_ROOT;
		return parse_vector(p, a, v, vlen, vcol);
	}
	if (klen == 7 && memcmp(f->s, "heading", 7) == 0) {
		a->kind = TA_HEADING;
		return parse_heading(p, a, v, vlen, vcol);
	}
	return bad_assert(p, a, f->col, "unknown name (expected control, L, R, active_leg, "
	    "motion, playback, joint.NAME, waist, root or heading)");
}

/* `@expect t ...` or `@expect t0..t1 ...`. */
static int
parse_expect(struct parser *p, const struct field *f, int nf)
{
	struct trace *t = p->t;
	struct trace_expect e;
	const char *dd;
	int rc;

	if (nf < 3)
		return perr(p, GP_EPARSE, nf < 2 ? f[0].col + f[0].len : f[1].col + f[1].len,
		    "malformed @expect: expected '@expect <t> <assertion>...' or "
		    "'@expect <t0>..<t1> <assertion>...'");
	if (nf > MAX_FIELDS)
		return perr(p, GP_ELIMIT, f[MAX_FIELDS - 1].col,
		    "too many assertions on one @expect line (the limit is %d)", MAX_FIELDS - 2);
	memset(&e, 0, sizeof(e));
	e.line = p->lineno;
	e.col = f[1].col;
	dd = NULL;
	for (int i = 0; i + 1 < f[1].len; i++)
		if (f[1].s[i] == '.' && f[1].s[i + 1] == '.') {
			dd = f[1].s + i;
			break;
		}
	if (dd == NULL) {
		rc = parse_time(p, f[1].s, f[1].len, f[1].col, &e.t0);
		e.t1 = e.t0;
	} else {
		int l0 = (int)(dd - f[1].s);

		e.range = 1;
		rc = parse_time(p, f[1].s, l0, f[1].col, &e.t0);
		if (rc == 0)
			rc = parse_time(p, dd + 2, f[1].len - l0 - 2, f[1].col + l0 + 2, &e.t1);
		if (rc == 0 && e.t1 < e.t0)
			return perr(p, GP_EPARSE, f[1].col, "malformed @expect: the range ends "
			    "before it starts");
	}
	if (rc != 0)
		return rc;
	e.first = (int)t->nassert;
	e.n = nf - 2;
	for (int i = 2; i < nf; i++) {
		if ((rc = grow(p, (void **)&t->assert, &p->cap_assert, t->nassert,
		    sizeof(*t->assert))) != 0)
			return rc;
		if ((rc = parse_assert(p, &f[i], &t->assert[t->nassert])) != 0)
			return rc;
		t->nassert++;
	}
	if ((rc = grow(p, (void **)&t->expect, &p->cap_expect, t->nexpect,
	    sizeof(*t->expect))) != 0)
		return rc;
	t->expect[t->nexpect++] = e;
	if (e.t1 > t->last_expect)
		t->last_expect = e.t1;
	return 0;
}

static size_t
skip_blank(const char *s, size_t i, size_t len)
{
	while (i < len && (s[i] == ' ' || s[i] == '\t'))
		i++;
	return i;
}

/* `@config section.key = value`; the value runs to the end of the line or a '#'. */
static int
parse_config(struct parser *p, const char *s, size_t len, size_t i)
{
	struct trace *t = p->t;
	struct trace_config c;
	size_t kb, ke, vb, ve;
	int rc;

	memset(&c, 0, sizeof(c));
	c.line = p->lineno;
	kb = i = skip_blank(s, i, len);
	while (i < len && s[i] != ' ' && s[i] != '\t' && s[i] != '=' && s[i] != '#')
		i++;
	ke = i;
	if (ke == kb || memchr(s + kb, '.', ke - kb) == NULL)
		return perr(p, GP_EPARSE, (int)kb + 1, "malformed @config: expected "
		    "'@config <section>.<key> = <value>'");
	if (ke - kb >= TRACE_NAME_MAX)
		return perr(p, GP_ELIMIT, (int)kb + 1, "@config key too long (limit 63 bytes)");
	i = skip_blank(s, i, len);
	if (i >= len || s[i] != '=')
		return perr(p, GP_EPARSE, (int)i + 1, "malformed @config: expected '=' after "
		    "the key");
	vb = i = skip_blank(s, i + 1, len);
	while (i < len && s[i] != '#')
		i++;
	ve = i;
	while (ve > vb && (s[ve - 1] == ' ' || s[ve - 1] == '\t'))
		ve--;
	if (ve == vb)
		return perr(p, GP_EPARSE, (int)vb + 1, "malformed @config: missing value");
	if (ve - vb >= TRACE_TEXT_MAX)
		return perr(p, GP_ELIMIT, (int)vb + 1, "@config value too long (limit 127 bytes)");
	field_copy(c.key, sizeof(c.key), s + kb, (int)(ke - kb));
	field_copy(c.value, sizeof(c.value), s + vb, (int)(ve - vb));
	c.key_col = (int)kb + 1;
	c.value_col = (int)vb + 1;
	if ((rc = grow(p, (void **)&t->config, &p->cap_config, t->nconfig,
	    sizeof(*t->config))) != 0)
		return rc;
	t->config[t->nconfig++] = c;
	return 0;
}

/* One `key=value` or `key="value with spaces"` of a @meta line, from s[*ip]. */
static int
parse_meta_pair(struct parser *p, const char *s, size_t len, size_t *ip)
{
	struct trace *t = p->t;
	struct trace_meta m;
	size_t i = *ip, kb = i, vb, ve;
	int rc;

	while (i < len && s[i] != '=' && s[i] != ' ' && s[i] != '\t' && s[i] != '#')
		i++;
	if (i == kb || i >= len || s[i] != '=')
		return perr(p, GP_EPARSE, (int)kb + 1, "malformed @meta: expected key=value");
	if (i - kb >= TRACE_NAME_MAX)
		return perr(p, GP_ELIMIT, (int)kb + 1, "@meta key too long (limit 63 bytes)");
	memset(&m, 0, sizeof(m));
	m.line = p->lineno;
	field_copy(m.key, sizeof(m.key), s + kb, (int)(i - kb));
	i++;
	if (i < len && s[i] == '"') {
		vb = ++i;
		while (i < len && s[i] != '"')
			i++;
		if (i >= len)
			return perr(p, GP_EPARSE, (int)vb, "malformed @meta: unterminated quote");
		ve = i++;
	} else {
		vb = i;
		while (i < len && s[i] != ' ' && s[i] != '\t' && s[i] != '#')
			i++;
		ve = i;
	}
	if (ve - vb >= TRACE_TEXT_MAX)
		return perr(p, GP_ELIMIT, (int)vb + 1, "@meta value too long (limit 127 bytes)");
	field_copy(m.value, sizeof(m.value), s + vb, (int)(ve - vb));
	if ((rc = grow(p, (void **)&t->meta, &p->cap_meta, t->nmeta, sizeof(*t->meta))) != 0)
		return rc;
	t->meta[t->nmeta++] = m;
	*ip = i;
	return 0;
}

static int
parse_meta(struct parser *p, const char *s, size_t len, size_t i)
{
	int n = 0, rc;

	for (;;) {
		i = skip_blank(s, i, len);
		if (i >= len || s[i] == '#')
			break;
		if ((rc = parse_meta_pair(p, s, len, &i)) != 0)
			return rc;
		n++;
	}
	if (n == 0)
		return perr(p, GP_EPARSE, (int)i + 1, "malformed @meta: expected key=value ...");
	return 0;
}

static int
parse_directive(struct parser *p, const char *s, size_t len, const struct field *f, int nf)
{
	char tok[48];
	size_t after = (size_t)(f[0].col - 1 + f[0].len);

	if (field_is(&f[0], "@expect"))
		return parse_expect(p, f, nf);
	if (field_is(&f[0], "@config"))
		return parse_config(p, s, len, after);
	if (field_is(&f[0], "@meta"))
		return parse_meta(p, s, len, after);
	field_copy(tok, sizeof(tok), f[0].s, f[0].len);
	return perr(p, GP_EPARSE, f[0].col, "unknown directive '%s' (expected @meta, @config "
	    "or @expect)", tok);
}

/* --- lines ------------------------------------------------------------------------------- */

static int
parse_header(struct parser *p, const char *s, size_t len)
{
	struct field f[MAX_FIELDS];
	char tok[48];
	int nf = split(s, len, f);

	if (len == 16 && memcmp(s, "glovepup-trace 1", 16) == 0)
		return 0;
	if (nf == 2 && field_is(&f[0], "glovepup-trace")) {
		double v;
		const char *stop;

		field_copy(tok, sizeof(tok), f[1].s, f[1].len);
		if (num_parse(f[1].s, f[1].s + f[1].len, &v, &stop) == NUM_OK &&
		    stop == f[1].s + f[1].len && v > 1 && v < 1e9 && v == floor(v))
			return perr(p, GP_EPARSE, f[1].col, "trace version %s is newer than this "
			    "glovepup (reads version 1)", tok);
		if (!field_is(&f[1], "1"))
			return perr(p, GP_EPARSE, f[1].col, "unsupported trace version '%s' (this "
			    "glovepup reads version 1)", tok);
	}
	return perr(p, GP_EPARSE, 1, "not a glovepup trace: the first line must be exactly "
	    "'glovepup-trace 1'");
}

/* --- the quick way for sample lines -------------------------------------------------- */

static int
is_blank(char c)
{
	return c == ' ' || c == '\t';
}

/* A sample line read straight from the buffer (which ends at end) in one pass, before
 * its end is even looked for: bytes, fields and numbers together, nothing copied.  Returns
 * 1 with *next at the following line when the line is a well-formed sample (pushed as
 * parse_sample would push it) made of short numbers (num_scan_short), single-letter hand,
 * blanks and a "\n" or "\r\n" end, with no comment; 0 when it is anything else or has
 * anything wrong, for the general way to read from the start and name the problem; or an
 * error from push_rec.  Such a line holds only bytes check_bytes accepts.  The general way
 * is the rule: trace_parse_general reads every line that way, and tests/core/test_trace.c
 * and the trace fuzzer check that both give the same trace. */
static int
quick_line(struct parser *p, const char *s, const char *end, const char **next)
{
	/* a number at q < lim can be read, with the byte after it */
	const char *q = s, *e, *lim = end - s > NUM_SCAN_READ ? end - NUM_SCAN_READ : s;
	struct glove_sample g;
	double t, v[12];
	int side, n = 0, rc;

	while (q < end && is_blank(*q))
		q++;
	if (q >= lim || (e = num_scan_short(q, &t)) == NULL || !is_blank(*e) ||
	    !(t >= 0 && t <= TRACE_MAX_TIME) || t < p->last_t)
		return 0;
	for (q = e + 1; q < end && is_blank(*q); q++)
		;
	if (end - q < 2 || (*q != 'L' && *q != 'R') || !is_blank(q[1]))
		return 0;
	side = *q == 'L' ? GLOVE_L : GLOVE_R;
	for (q += 2;; q = e + 1) {
		if (q >= lim || (e = num_scan_short(q, &v[n])) == NULL) {
			if (q >= lim || !is_blank(*q))
				return 0;
			e = q; /* one more blank */
			continue;
		}
		if (++n == 12 || !is_blank(*e))
			break;
	}
	q = e + (*e == '\r');
	if (*q != '\n' || n < 11 || e - s > TRACE_LINE_MAX)
		return 0;
	memset(&g, 0, sizeof(g));
	g.t = t;
	g.side = side;
	for (int i = 0; i < 6; i++) {
		double l = i < 3 ? TRACE_MAX_POS : TRACE_MAX_ANGLE;

		if (!(v[i] >= -l && v[i] <= l))
			return 0;
		if (i < 3)
			g.pos[i] = (float)v[i];
		else
			g.ypr[i - 3] = (float)(v[i] * DEG2RAD);
	}
	for (int i = 0; i < FINGER_COUNT; i++) {
		if (!(v[6 + i] >= 0 && v[6 + i] <= 1))
			return 0;
		g.bend[i] = (float)v[6 + i];
	}
	if (n == 12) {
		if (!(v[11] >= 0 && v[11] <= 7 && v[11] == (double)(int)v[11]))
			return 0;
		g.buttons = (unsigned)v[11];
	}
	g.flags = GLOVE_TRACKED;
	p->last_t = t;
	p->last_t_line = p->lineno;
	if ((rc = push_rec(p, &g)) != 0)
		return rc;
	*next = q + 1;
	return 1;
}

static int
parse_line(struct parser *p, const char *s, size_t len)
{
	struct field f[MAX_FIELDS];
	int nf;

	if (p->lineno == 1)
		return parse_header(p, s, len);
	nf = split(s, len, f);
	if (nf == 0)
		return 0;
	if (f[0].s[0] == '@')
		return parse_directive(p, s, len, f, nf);
	return parse_record(p, f, nf, len);
}

/* A last line without '\n': blank or a comment is fine; a record is a cut-off write. */
static int
check_unterminated(struct parser *p, const char *s, size_t len)
{
	struct field f[MAX_FIELDS];

	if (p->lineno == 1 || split(s, len, f) > 0)
		return perr(p, GP_EPARSE, (int)len + 1, "truncated file: the last line ends "
		    "without a newline (a recording cut off mid-write?)");
	return 0;
}

static int
parse_lines(struct parser *p, const char *buf, size_t len)
{
	const char *s = buf, *end = buf + len;
	int rc;

	if (len == 0) {
		p->lineno = 1;
		return perr(p, GP_EPARSE, 1, "empty file: the first line must be "
		    "'glovepup-trace 1'");
	}
	while (s < end) {
		const char *nl, *next = NULL;
		size_t raw_len, clen = 0;

		p->lineno++;
		p->line = s;
		if (p->lineno > 1 && !p->general_only) {
			if ((rc = quick_line(p, s, end, &next)) < 0)
				return rc;
			if (rc > 0) {
				s = next;
				continue;
			}
		}
		nl = memchr(s, '\n', (size_t)(end - s));
		raw_len = nl != NULL ? (size_t)(nl - s) : (size_t)(end - s);
		if (p->lineno == 1 && raw_len >= 3 && memcmp(s, "\xef\xbb\xbf", 3) == 0) {
			s += 3;  /* a UTF-8 byte order mark, as some editors write */
			raw_len -= 3;
		}
		if (raw_len > (size_t)TRACE_LINE_MAX + (raw_len > 0 && s[raw_len - 1] == '\r')) {
			/* a binary file's first "line" is often this long: call it binary when
			 * the bytes within the limit say so (not cutting a UTF-8 character) */
			size_t w = TRACE_LINE_MAX;

			while (w > 0 && ((unsigned char)s[w] & 0xc0) == 0x80)
				w--;
			if ((rc = check_bytes(p, s, w, &clen)) != 0)
				return rc;
			return perr(p, GP_ELIMIT, TRACE_LINE_MAX + 1,
			    "line too long (the limit is 4096 bytes)");
		}
		if ((rc = check_bytes(p, s, raw_len, &clen)) != 0)
			return rc;
		if (nl == NULL && (rc = check_unterminated(p, s, clen)) != 0)
			return rc;
		if ((rc = parse_line(p, s, clen)) != 0)
			return rc;
		s = nl != NULL ? nl + 1 : end;
	}
	p->t->nlines = p->lineno;
	return 0;
}

/* Everything before the first line; size is the text's length when known (0 if not). */
static int
parse_begin(struct parser *p, const char *name, struct trace *out, struct gp_error *err,
    int general_only, size_t size)
{
	memset(out, 0, sizeof(*out));
	memset(p, 0, sizeof(*p));
	p->general_only = general_only;
	snprintf(out->name, sizeof(out->name), "%s", name != NULL ? name : "");
	p->t = out;
	p->err = err;
	p->held[0].side = GLOVE_L;
	p->held[1].side = GLOVE_R;
	gp_error_clear(err);
	/* a sample line is at least 26 bytes and usually 60 to 80: size the array once */
	p->cap_rec = size / 48 + 16;
	out->rec = gp_big_alloc(p->cap_rec * sizeof(*out->rec));
	if (out->rec == NULL)
		return gp_error_set(err, GP_ENOMEM, out->name, 0, 0, "out of memory");
	return 0;
}

/* A parse that failed (rc) leaves *out empty but for its name. */
static int
parse_end(struct parser *p, int rc)
{
	if (rc != 0) {
		char keep[sizeof(p->t->name)];

		memcpy(keep, p->t->name, sizeof(keep));
		trace_free(p->t);
		memcpy(p->t->name, keep, sizeof(keep));
	}
	return rc;
}

static int
parse_all(const char *buf, size_t len, const char *name, struct trace *out,
    struct gp_error *err, int general_only)
{
	struct parser p;
	int rc = parse_begin(&p, name, out, err, general_only, len);

	return rc != 0 ? rc : parse_end(&p, parse_lines(&p, buf, len));
}

int
trace_parse(const char *buf, size_t len, const char *name, struct trace *out,
    struct gp_error *err)
{
	return parse_all(buf, len, name, out, err, 0);
}

int
trace_parse_general(const char *buf, size_t len, const char *name, struct trace *out,
    struct gp_error *err)
{
	return parse_all(buf, len, name, out, err, 1);
}

/* The file goes through one buffer a piece at a time, so the text is read into memory
 * already touched and still in the CPU cache when parsed (a copy of the whole file would
 * cost a fresh page per 4 KiB).  Every piece but the last ends with a newline, so
 * parse_lines sees whole lines; a full buffer without one is a line longer than any may
 * be, and parse_lines reports it as such. */
#ifdef TRACE_LOAD_PIECE
#define LOAD_PIECE ((size_t)TRACE_LOAD_PIECE) /* the fuzz build's, so pieces break often */
#else
#define LOAD_PIECE ((size_t)64 << 10)
#endif
/* a longest line with a byte order mark and CRLF must fit with room to spare */
_Static_assert(LOAD_PIECE > TRACE_LINE_MAX + 5, "a trace piece must hold a whole line");

int
trace_load(const char *path, struct trace *out, struct gp_error *err)
{
	struct parser p;
	char *buf;
	size_t have = 0, total = 0, size;
	int fd, rc;

	memset(out, 0, sizeof(*out));
	/* a FIFO or a device as a trace (or as a `test DIR` entry) is refused, not waited on */
	if ((rc = gp_file_open(path, TRACE_FILE_MAX, &fd, &size, err)) != GP_OK)
		return rc == GP_ELIMIT || rc == GP_EIO ? rc : GP_EINPUT;
	if ((buf = malloc(LOAD_PIECE)) == NULL) {
		close(fd);
		return gp_error_set(err, GP_ENOMEM, path, 0, 0, "out of memory");
	}
	rc = parse_begin(&p, path, out, err, 0, size);
	while (rc == 0) {
		ssize_t got = read(fd, buf + have, LOAD_PIECE - have);
		size_t whole;

		if (got < 0 && errno == EINTR)
			continue;
		if (got < 0 || total + (size_t)got > TRACE_FILE_MAX) {
			rc = got < 0 ? gp_error_set(err, GP_EIO, path, 0, 0, "%s", strerror(errno)) :
			    gp_error_set(err, GP_ENOMEM, path, 0, 0,
			    "out of memory (or file over 2 GB)");
			trace_free(out); /* as a file that could not be read: no name */
			break;
		}
		if (got == 0) {
			if (have > 0 || total == 0)
				rc = parse_end(&p, parse_lines(&p, buf, have));
			break;
		}
		have += (size_t)got;
		total += (size_t)got;
		for (whole = have; whole > 0 && buf[whole - 1] != '\n'; whole--)
			;
		if (whole == 0) {
			if (have < LOAD_PIECE)
				continue;
			whole = have;
		}
		if ((rc = parse_end(&p, parse_lines(&p, buf, whole))) != 0)
			break;
		have -= whole;
		memmove(buf, buf + whole, have);
	}
	free(buf);
	close(fd);
	return rc;
}

void
trace_free(struct trace *t)
{
	gp_big_free(t->rec);
	free(t->raw);
	free(t->rawtext);
	free(t->expect);
	free(t->assert);
	free(t->config);
	free(t->meta);
	while (t->pool != NULL) {
		struct trace_pool *next = t->pool->next;

		free(t->pool);
		t->pool = next;
	}
	memset(t, 0, sizeof(*t));
}

const char *
trace_meta_get(const struct trace *t, const char *key)
{
	for (size_t i = t->nmeta; i-- > 0;)
		if (strcmp(t->meta[i].key, key) == 0)
			return t->meta[i].value;
	return NULL;
}

/* --- writer ------------------------------------------------------------------------------ */

#define RAD2DEG 57.29577951308232

/* Append a number and a separator to buf at *o (buf holds at least n bytes). */
static int
put_num(char *buf, size_t n, size_t *o, double v, int decimals, char sep)
{
	if (*o + NUMFMT_MAX + 1 > n)
		return -1;
	*o += (size_t)numfmt_fixed(buf + *o, v, decimals);
	buf[(*o)++] = sep;
	return 0;
}

int
trace_format_header(char *buf, size_t n)
{
	static const char hdr[] = "glovepup-trace 1\n";

	if (n < sizeof(hdr))
		return -1;
	memcpy(buf, hdr, sizeof(hdr));
	return (int)sizeof(hdr) - 1;
}

int
trace_format_lost(char *buf, size_t n, int side, double t)
{
	size_t o = 0;

	if (!isfinite(t) || put_num(buf, n, &o, t, 6, ' ') != 0 || o + 8 > n)
		return -1;
	memcpy(buf + o, side == GLOVE_L ? "L lost\n" : "R lost\n", 8);
	return (int)o + 7;
}

int
trace_format_sample(char *buf, size_t n, const struct glove_sample *s)
{
	size_t o = 0;
	int rc = 0;

	if (s->flags & (GLOVE_POS_LOST | GLOVE_ORI_LOST | GLOVE_DISCONNECTED))
		return trace_format_lost(buf, n, s->side, s->t);
	rc |= !isfinite(s->t);
	for (int i = 0; i < 3; i++)
		rc |= !isfinite(s->pos[i]) || !isfinite(s->ypr[i]);
	for (int i = 0; i < FINGER_COUNT; i++)
		rc |= !isfinite(s->bend[i]);
	if (rc != 0 || put_num(buf, n, &o, s->t, 6, ' ') != 0 || o + 2 > n)
		return -1;
	buf[o++] = s->side == GLOVE_L ? 'L' : 'R';
	buf[o++] = ' ';
	for (int i = 0; i < 3; i++)
		rc |= put_num(buf, n, &o, s->pos[i], 6, ' ');
	for (int i = 0; i < 3; i++) {
		/* the reader allows +-TRACE_MAX_ANGLE degrees, then rounds the radians to a float:
		 * back in degrees that can lie just outside, so the limit is written instead */
		double deg = s->ypr[i] * RAD2DEG;

		deg = deg > TRACE_MAX_ANGLE ? TRACE_MAX_ANGLE : deg < -TRACE_MAX_ANGLE ?
		    -TRACE_MAX_ANGLE : deg;
		rc |= put_num(buf, n, &o, deg, 4, ' ');
	}
	for (int i = 0; i < FINGER_COUNT; i++)
		rc |= put_num(buf, n, &o, s->bend[i], 6,
		    i + 1 < FINGER_COUNT || s->buttons != 0 ? ' ' : '\n');
	if (s->buttons != 0)
		rc |= put_num(buf, n, &o, (double)(s->buttons & 7u), 0, '\n');
	return rc != 0 ? -1 : (int)o;
}

int
trace_format_raw(char *buf, size_t n, int side, double t, const char *kind,
    const char *hex)
{
	size_t o = 0, lk = strlen(kind), lh = strlen(hex);

	if (!isfinite(t) || put_num(buf, n, &o, t, 6, ' ') != 0 || o + lk + lh + 5 > n)
		return -1;
	buf[o++] = side == GLOVE_L ? 'L' : 'R';
	buf[o++] = ' ';
	memcpy(buf + o, kind, lk);
	o += lk;
	buf[o++] = ' ';
	memcpy(buf + o, hex, lh);
	o += lh;
	buf[o++] = '\n';
	return (int)o;
}
