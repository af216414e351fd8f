/* SPDX-License-Identifier: MIT */
/* bvh.c - BVH text to struct bvh (control frame, metres) and back (docs/bvh-format.md).
 * The HIERARCHY is read from a whitespace token stream; the MOTION tokens are counted
 * first (16 bytes at a time), so memory follows the data present, never the Frames
 * header, and then read by one fused loop that finds each number's end as it converts it
 * and works out a line and column only for an error.  The values are bit for bit those
 * of the plain reader this replaced, kept as tests/core/bvh_ref.c. */
#include "core/format/bvh.h"

#include <errno.h>
#include <limits.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h> /* fsync */

#include "core/base/ascii.h"
#include "core/base/file.h"
#include "core/base/num.h"

/* SSE2 (every x86-64) for the token count, the sines and the mirror; elsewhere, or with
 * -DBVH_NO_SIMD (how the plain code is tested on x86), the same results in plain C */
#if defined(__SSE2__) && !defined(BVH_NO_SIMD)
#include <emmintrin.h>
#endif

/* ---- tokens ------------------------------------------------------------------------ */

struct lex {
	const char *p, *end; /* cursor, end of text */
	const char *bol;     /* start of the current line: columns are byte offsets from it */
	int line;
};

struct tok {
	const char *s;
	size_t len;          /* 0 only at end of input */
	int line, col;
};

/* Byte classes of the lexer: blanks (is_space) and braces, which are tokens of their own;
 * anything else is part of a word. */
enum { C_WORD = 0, C_SPACE = 1, C_BRACE = 2 };

static const unsigned char byte_class[256] = {
	['\t'] = C_SPACE, ['\n'] = C_SPACE, ['\v'] = C_SPACE, ['\f'] = C_SPACE,
	['\r'] = C_SPACE, [' '] = C_SPACE, ['{'] = C_BRACE, ['}'] = C_BRACE
};

static int
is_space(char c)
{
	return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

static int
lex_col(const struct lex *lx, const char *at)
{
	ptrdiff_t d = at - lx->bol;

	return d >= INT_MAX ? INT_MAX : (int)d + 1;
}

/* "\r\n", "\n" and a lone "\r" each end one line, so mixed endings count right. */
static void
lex_skip_space(struct lex *lx)
{
	while (lx->p < lx->end && byte_class[(unsigned char)*lx->p] == C_SPACE) {
		char c = *lx->p++;

		if (c == '\n' || (c == '\r' && (lx->p == lx->end || *lx->p != '\n'))) {
			if (lx->line < INT_MAX)
				lx->line++;
			lx->bol = lx->p;
		}
	}
}

/* Braces are tokens of their own, so "Hips{" and "0}" split as a reader expects. */
static void
lex_next(struct lex *lx, struct tok *t)
{
	lex_skip_space(lx);
	t->s = lx->p;
	t->line = lx->line;
	t->col = lex_col(lx, lx->p);
	if (lx->p == lx->end) {
		t->len = 0;
		return;
	}
	if (*lx->p == '{' || *lx->p == '}') {
		lx->p++;
		t->len = 1;
		return;
	}
	while (lx->p < lx->end && byte_class[(unsigned char)*lx->p] == C_WORD)
		lx->p++;
	t->len = (size_t)(lx->p - t->s);
}

/* ASCII case-insensitive prefix test (locale-free); kw is lower case. */
static int
ci_prefix(const char *s, size_t len, const char *kw)
{
	size_t k = strlen(kw);

	if (len < k)
		return 0;
	for (size_t i = 0; i < k; i++)
		if (gp_lower((unsigned char)s[i]) != kw[i])
			return 0;
	return 1;
}

static int
tok_is(const struct tok *t, const char *kw)
{
	return t->len == strlen(kw) && ci_prefix(t->s, t->len, kw);
}

/* tok_is for a literal keyword: the length is known, so most tokens fail on it at once */
#define TOK_IS(t, kw) ((t)->len == sizeof(kw) - 1 && ci_prefix((t)->s, (t)->len, kw))

/* A token quoted for a message: at most 24 bytes of it, cut at its first byte that is not
 * printable (gp_quote_cut), so a file that is not BVH at all shows no more than that of
 * its content; perr drops the quote altogether for a clip a trace named. */
static const char *
tok_show(const struct tok *t, char *buf, size_t n)
{
	if (t->len == 0)
		return "end of file";
	buf[0] = '\'';
	gp_quote_cut(buf + 1, n - 2, t->s, t->len < 24 ? t->len : 24);
	strcat(buf, "'");
	return buf;
}

/* ---- parser state and errors --------------------------------------------------------- */

struct pnode {
	int parent;
	unsigned char is_end, nchan, has_off, has_chan;
	unsigned char chan[6];
	/* the plan node_pose follows: channel c of each rotation and position, in order */
	unsigned char nrot, npos, rot_c[3], pos_c[3];
	char name[SKEL_NAME_MAX];
	double off[3];       /* file units and axes */
	int line, col;       /* of the OFFSET keyword, for range errors found later */
	int name_line;       /* of the ROOT/JOINT keyword */
};

struct parser {
	struct lex lx;
	const char *file;
	struct gp_error *err;
	struct bvh *b;
	struct pnode *nodes; /* SKEL_MAX_NODES */
	int n, nchannels;
	char up;
	int strict;
	double scale;        /* file units -> metres */
	int *posk, nposk;    /* the values of a frame that are positions, in order */
};

/* A clip a trace named is never quoted (err.h): every 'quoted' span of a message, the
 * only place a token or a joint name of the file appears, becomes "(not shown)". */
static void
unquote(char *msg, size_t n)
{
	static const char hidden[] = "(not shown)";
	char out[GP_ERR_MSG_MAX];
	size_t o = 0;

	for (const char *p = msg; *p != '\0' && o + sizeof(hidden) < sizeof(out); p++) {
		const char *close = *p == '\'' ? strchr(p + 1, '\'') : NULL;

		if (close != NULL) {
			memcpy(out + o, hidden, sizeof(hidden) - 1);
			o += sizeof(hidden) - 1;
			p = close;
		} else {
			out[o++] = *p;
		}
	}
	out[o] = '\0';
	snprintf(msg, n, "%s", out);
}

static int
perr(struct parser *ps, int code, const struct tok *t, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

static int
perr(struct parser *ps, int code, const struct tok *t, const char *fmt, ...)
{
	char msg[GP_ERR_MSG_MAX];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	if (gp_error_no_quote(ps->err))
		unquote(msg, sizeof(msg));
	return gp_error_set(ps->err, code, ps->file, t->line, t->col, "%s", msg);
}

static int
expected(struct parser *ps, const struct tok *t, const char *what)
{
	char sh[40];

	return perr(ps, GP_EPARSE, t, "expected %s, found %s", what, tok_show(t, sh, sizeof(sh)));
}

/* Appends to b->warning ("; " between), keeping the first ones when it is full. */
static void
add_warning(struct bvh *b, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

static void
add_warning(struct bvh *b, const char *fmt, ...)
{
	size_t o = strlen(b->warning);
	va_list ap;

	if (o + 3 >= sizeof(b->warning))
		return;
	if (o > 0) {
		memcpy(b->warning + o, "; ", 3);
		o += 2;
	}
	va_start(ap, fmt);
	vsnprintf(b->warning + o, sizeof(b->warning) - o, fmt, ap);
	va_end(ap);
}

/* A whole token as a number; "1.5x", "nan" and overflow are errors at the token. */
static int
tok_number(struct parser *ps, const struct tok *t, double *v)
{
	const char *stop;
	char sh[40];
	int rc = num_parse(t->s, t->s + t->len, v, &stop);

	if (rc == NUM_OK && stop == t->s + t->len)
		return 0;
	if (t->len == 0)
		return expected(ps, t, "a number");
	if (rc == NUM_RANGE)
		return perr(ps, GP_ERANGE, t, "number %s is out of range", tok_show(t, sh, sizeof(sh)));
	if (rc == NUM_TOO_LONG)
		return perr(ps, GP_ELIMIT, t, "number longer than %d characters", NUM_TOKEN_MAX);
	return perr(ps, GP_EPARSE, t, "bad number %s", tok_show(t, sh, sizeof(sh)));
}

static int
next_number(struct parser *ps, double *v, struct tok *t)
{
	lex_next(&ps->lx, t);
	return tok_number(ps, t, v);
}

/* ---- HIERARCHY ----------------------------------------------------------------------- */

/* A name is the rest of the line after ROOT/JOINT up to a brace, so Mixamo-style names
 * with spaces or colons survive; when the line is empty the next token is the name. */
static int
parse_name(struct parser *ps, const struct tok *kw, char *name)
{
	struct lex *lx = &ps->lx;
	const char *s, *e;
	struct tok t;

	while (lx->p < lx->end && (*lx->p == ' ' || *lx->p == '\t'))
		lx->p++;
	s = e = lx->p;
	while (e < lx->end && *e != '\n' && *e != '\r' && *e != '{' && *e != '}')
		e++;
	lx->p = e;
	while (e > s && is_space(e[-1]))
		e--;
	t.s = s;
	t.len = (size_t)(e - s);
	t.line = lx->line;
	t.col = lex_col(lx, s);
	if (t.len == 0)
		lex_next(lx, &t);
	if (t.len == 0 || *t.s == '{' || *t.s == '}')
		return expected(ps, &t, kw->len == 4 ? "a ROOT name" : "a JOINT name");
	if (t.len >= SKEL_NAME_MAX)
		return perr(ps, GP_ELIMIT, &t, "joint name longer than %d bytes", SKEL_NAME_MAX - 1);
	for (size_t i = 0; i < t.len; i++)
		if ((unsigned char)t.s[i] < 0x20 && t.s[i] != '\t')
			return perr(ps, GP_EPARSE, &t, "joint name contains a control character");
	memcpy(name, t.s, t.len);
	name[t.len] = '\0';
	return 0;
}

static int
parse_offset(struct parser *ps, struct pnode *nd, const struct tok *kw)
{
	struct tok t;

	if (nd->has_off)
		return perr(ps, GP_EPARSE, kw, "second OFFSET in '%s'", nd->name);
	nd->has_off = 1;
	nd->line = kw->line;
	nd->col = kw->col;
	for (int k = 0; k < 3; k++) {
		int rc = next_number(ps, &nd->off[k], &t);

		if (rc != 0)
			return rc;
	}
	return 0;
}

static int
channel_kind(const struct tok *t)
{
	static const char *const names[6] = {
		"xposition", "yposition", "zposition", "xrotation", "yrotation", "zrotation"
	};

	for (int c = 0; c < 6; c++)
		if (tok_is(t, names[c]))
			return c;
	return -1;
}

static int
parse_channels(struct parser *ps, struct pnode *nd, const struct tok *kw, int nchild)
{
	struct tok t;
	double v;
	int rc, seen = 0;
	char sh[40];

	if (nd->has_chan)
		return perr(ps, GP_EPARSE, kw, "second CHANNELS in '%s'", nd->name);
	if (nchild > 0)
		return perr(ps, GP_EPARSE, kw, "CHANNELS of '%s' after its first child", nd->name);
	nd->has_chan = 1;
	if ((rc = next_number(ps, &v, &t)) != 0)
		return rc;
	if (v != floor(v) || v < 0 || v > 6)
		return perr(ps, GP_EPARSE, &t, "channel count must be 0 to 6, found %s",
		    tok_show(&t, sh, sizeof(sh)));
	if (ps->nchannels + (int)v > BVH_MAX_CHANNELS)
		return perr(ps, GP_ELIMIT, &t, "more than %d channels", BVH_MAX_CHANNELS);
	for (int k = 0; k < (int)v; k++) {
		int c;

		lex_next(&ps->lx, &t);
		if ((c = channel_kind(&t)) < 0)
			return perr(ps, GP_EPARSE, &t, "expected a channel name (%d of %d), found %s",
			    k + 1, (int)v, tok_show(&t, sh, sizeof(sh)));
		if (seen & (1 << c))
			return perr(ps, GP_EPARSE, &t, "channel %s listed twice",
			    tok_show(&t, sh, sizeof(sh)));
		seen |= 1 << c;
		nd->chan[k] = (unsigned char)c;
		if (c <= BVH_ZPOS)
			nd->pos_c[nd->npos++] = (unsigned char)k;
		else
			nd->rot_c[nd->nrot++] = (unsigned char)k;
	}
	nd->nchan = (unsigned char)v;
	ps->nchannels += (int)v;
	return 0;
}

static int parse_node(struct parser *ps, int parent, int depth, int is_end,
    const struct tok *kw);

/* One item inside a ROOT/JOINT/End Site block (the caller handles the closing brace). */
static int
parse_item(struct parser *ps, int idx, int depth, int *nchild, const struct tok *t)
{
	struct pnode *nd = &ps->nodes[idx];
	const char *what = nd->is_end ? "an End Site" : "a joint";
	struct tok s;
	char sh[40];

	if (TOK_IS(t, "offset"))
		return parse_offset(ps, nd, t);
	if (TOK_IS(t, "channels") && !nd->is_end)
		return parse_channels(ps, nd, t, *nchild);
	if (TOK_IS(t, "joint") && !nd->is_end) {
		++*nchild;
		return parse_node(ps, idx, depth + 1, 0, t);
	}
	if (TOK_IS(t, "endsite") && !nd->is_end) {
		++*nchild;
		return parse_node(ps, idx, depth + 1, 1, t);
	}
	if (TOK_IS(t, "end") && !nd->is_end) {
		lex_next(&ps->lx, &s);
		if (!TOK_IS(&s, "site"))
			return expected(ps, &s, "'Site' after 'End'");
		++*nchild;
		return parse_node(ps, idx, depth + 1, 1, t);
	}
	if (t->len == 0)
		return expected(ps, t, "'}'");
	if (TOK_IS(t, "root"))
		return perr(ps, GP_EPARSE, t, "ROOT inside '%s' (a '}' is missing?)", nd->name);
	return perr(ps, GP_EPARSE, t, "unexpected %s in %s ('%s')", tok_show(t, sh, sizeof(sh)),
	    what, nd->name);
}

static void
end_site_name(struct pnode *nd, const struct pnode *parent)
{
	size_t l = strlen(parent->name);

	if (l > SKEL_NAME_MAX - 5)
		l = SKEL_NAME_MAX - 5;
	memcpy(nd->name, parent->name, l);
	memcpy(nd->name + l, "_End", 5);
}

/* A ROOT, JOINT or End Site block; nodes are numbered in file (pre-)order, which makes
 * parent[i] < i and the frame layout the index order. */
static int
parse_node(struct parser *ps, int parent, int depth, int is_end, const struct tok *kw)
{
	struct tok t, open;
	struct pnode *nd;
	int idx, rc, nchild = 0;

	if (depth > BVH_MAX_DEPTH)
		return perr(ps, GP_ELIMIT, kw, "nesting deeper than %d levels", BVH_MAX_DEPTH);
	if (ps->n >= SKEL_MAX_NODES)
		return perr(ps, GP_ELIMIT, kw, "more than %d nodes (joints and End Sites)",
		    SKEL_MAX_NODES);
	idx = ps->n++;
	nd = &ps->nodes[idx];
	memset(nd, 0, sizeof(*nd));
	nd->parent = parent;
	nd->is_end = (unsigned char)is_end;
	nd->name_line = kw->line;
	if (is_end)
		end_site_name(nd, &ps->nodes[parent]);
	else if ((rc = parse_name(ps, kw, nd->name)) != 0)
		return rc;
	lex_next(&ps->lx, &open);
	if (!TOK_IS(&open, "{"))
		return expected(ps, &open, "'{'");
	for (;;) {
		lex_next(&ps->lx, &t);
		if (t.len == 0)
			return perr(ps, GP_EPARSE, &t, "unexpected end of file: '{' of '%s' at line %d "
			    "is not closed", nd->name, open.line);
		if (TOK_IS(&t, "}"))
			break;
		if ((rc = parse_item(ps, idx, depth, &nchild, &t)) != 0)
			return rc;
	}
	if (!nd->has_off)
		return perr(ps, GP_EPARSE, &t, "'%s' has no OFFSET", nd->name);
	return 0;
}

static int
parse_hierarchy(struct parser *ps)
{
	struct tok t;
	int rc;

	/* a UTF-8 byte order mark is not text; columns start after it */
	if (ps->lx.end - ps->lx.p >= 3 && memcmp(ps->lx.p, "\xEF\xBB\xBF", 3) == 0)
		ps->lx.p = ps->lx.bol = ps->lx.p + 3;
	lex_next(&ps->lx, &t);
	if (!TOK_IS(&t, "hierarchy"))
		return expected(ps, &t, "HIERARCHY");
	for (;;) {
		lex_next(&ps->lx, &t);
		if (TOK_IS(&t, "motion") && ps->n > 0)
			return 0;
		if (!TOK_IS(&t, "root"))
			return expected(ps, &t, ps->n > 0 ? "ROOT or MOTION" : "ROOT");
		if ((rc = parse_node(ps, -1, 1, 0, &t)) != 0)
			return rc;
	}
}

/* ---- MOTION header --------------------------------------------------------------------- */

/* After a label word in token t ("Frames", "Time"), accept "w:" "v", "w" ":" "v",
 * "w:v" and "w" ":v"; *val receives the value token. */
static int
label_value(struct parser *ps, const struct tok *t, const char *word, const char *what,
    struct tok *val)
{
	size_t k = strlen(word);
	struct tok c = *t;

	if (!ci_prefix(t->s, t->len, word))
		return expected(ps, t, what);
	c.s += k;
	c.len -= k;
	c.col += (int)k;
	if (c.len == 0)
		lex_next(&ps->lx, &c);
	if (c.len == 0 || c.s[0] != ':')
		return expected(ps, &c, what);
	c.s++;
	c.len--;
	c.col++;
	if (c.len == 0)
		lex_next(&ps->lx, &c);
	*val = c;
	return 0;
}

static int
parse_frames(struct parser *ps, long *frames, struct tok *at)
{
	struct tok t;
	double v;
	int rc;
	char sh[40];

	lex_next(&ps->lx, &t);
	if ((rc = label_value(ps, &t, "frames", "'Frames:'", at)) != 0)
		return rc;
	if ((rc = tok_number(ps, at, &v)) != 0)
		return rc;
	if (v != floor(v))
		return perr(ps, GP_EPARSE, at, "Frames must be a whole number, found %s",
		    tok_show(at, sh, sizeof(sh)));
	if (v < 0)
		return perr(ps, GP_ERANGE, at, "Frames must not be negative");
	if (v > BVH_MAX_FRAMES)
		return perr(ps, GP_ELIMIT, at, "more than %d frames", BVH_MAX_FRAMES);
	if (v * ps->nchannels > BVH_MAX_VALUES)
		return perr(ps, GP_ELIMIT, at, "Frames x channels exceeds %d values", BVH_MAX_VALUES);
	*frames = (long)v;
	return 0;
}

static int
parse_frame_time(struct parser *ps, double *ft)
{
	struct tok t, val;
	int rc;

	lex_next(&ps->lx, &t);
	if (TOK_IS(&t, "frame")) {
		lex_next(&ps->lx, &t);
		rc = label_value(ps, &t, "time", "'Time:' after 'Frame'", &val);
	} else {
		rc = label_value(ps, &t, "frametime", "'Frame Time:'", &val);
	}
	if (rc != 0 || (rc = tok_number(ps, &val, ft)) != 0)
		return rc;
	if (!(*ft > 0))
		return perr(ps, GP_ERANGE, &val, "Frame Time must be > 0 seconds");
	return 0;
}

/* ---- unit and frame conversion ------------------------------------------------------ */

/* File axes -> Y-up (up 'z': a -90 degree turn about x) -> metres -> mirror x. */
static void
pos_to_control(const struct parser *ps, const double in[3], vec3 out)
{
	double y = in[1], z = in[2];

	if (ps->up == 'z') {
		y = in[2];
		z = -in[1];
	}
	out[0] = (float)(-in[0] * ps->scale);
	out[1] = (float)(y * ps->scale);
	out[2] = (float)(z * ps->scale);
}

/* The same maps on a rotation: a proper rotation C turns the vector part by C; the mirror
 * M = diag(-1, 1, 1) gives M R M, whose vector part is det(M) M v = (x, -y, -z). */
static void
rot_to_control(char up, versor q)
{
#if defined(__SSE2__) && !defined(BVH_NO_SIMD)
	/* in a register: the negations are sign flips, bit for bit */
	__m128 x = _mm_loadu_ps(q);

	if (up == 'z')
		x = _mm_xor_ps(_mm_shuffle_ps(x, x, _MM_SHUFFLE(3, 1, 2, 0)),
		    _mm_set_ps(0.0f, 0.0f, -0.0f, 0.0f));
	else
		x = _mm_xor_ps(x, _mm_set_ps(0.0f, -0.0f, -0.0f, 0.0f));
	_mm_storeu_ps(q, x);
#else
	float y = q[1], z = q[2];

	if (up == 'z') {
		y = q[2];
		z = -q[1];
	}
	q[1] = -y;
	q[2] = -z;
#endif
}

/* Auto scale: rest height (up extent of the rest pose, in file units) under 3 means metres,
 * else centimetres. */
static double
auto_scale(const struct parser *ps)
{
	double w[SKEL_MAX_NODES], lo = 0, hi = 0;
	int ax = ps->up == 'z' ? 2 : 1;

	for (int i = 0; i < ps->n; i++) {
		int p = ps->nodes[i].parent;

		w[i] = ps->nodes[i].off[ax] + (p < 0 ? 0.0 : w[p]);
		if (i == 0 || w[i] < lo)
			lo = w[i];
		if (i == 0 || w[i] > hi)
			hi = w[i];
	}
	return hi - lo < 3.0 ? 1.0 : 0.01;
}

static int
check_offsets(struct parser *ps)
{
	for (int i = 0; i < ps->n; i++) {
		struct pnode *nd = &ps->nodes[i];

		for (int k = 0; k < 3; k++) {
			if (fabs(nd->off[k] * ps->scale) > BVH_MAX_METRES) {
				struct tok t = { NULL, 6, nd->line, nd->col };

				return perr(ps, GP_ERANGE, &t, "OFFSET of '%s' is beyond %g m",
				    nd->name, BVH_MAX_METRES);
			}
		}
	}
	return 0;
}

/* ---- building struct bvh ---------------------------------------------------------- */

static void
note_order(struct bvh *b, const struct pnode *nd)
{
	char o[4];
	int k = 0, r;

	for (int c = 0; c < nd->nchan; c++)
		if (nd->chan[c] >= BVH_XROT)
			o[k++] = (char)('X' + (nd->chan[c] - BVH_XROT));
	if (k == 0)
		return;
	o[k] = '\0';
	for (r = 0; r < b->nrotation_orders; r++)
		if (strcmp(b->rotation_orders[r], o) == 0)
			break;
	if (r == b->nrotation_orders) {
		if (r == 8)
			return;
		memcpy(b->rotation_orders[r], o, sizeof(o));
		b->nrotation_orders++;
	}
	b->rotation_order_joints[r]++;
}

static void
note_duplicates(struct bvh *b, const struct pnode *nodes, int n)
{
	for (int i = 1; i < n; i++) {
		if (nodes[i].is_end)
			continue;
		for (int j = 0; j < i; j++) {
			if (!nodes[j].is_end && nodes[i].name[0] == nodes[j].name[0] &&
			    strcmp(nodes[i].name, nodes[j].name) == 0) {
				add_warning(b, "joint name '%s' is used more than once (line %d)",
				    nodes[i].name, nodes[i].name_line);
				return;
			}
		}
	}
}

static int
build_skeleton(struct parser *ps)
{
	struct bvh *b = ps->b;
	int n = ps->n, first = 0;

	if (skel_alloc(&b->skel, n) != GP_OK)
		return gp_error_set(ps->err, GP_ENOMEM, ps->file, 0, 0, "out of memory");
	b->nchan = calloc((size_t)n, sizeof(*b->nchan));
	b->chan = calloc((size_t)n, sizeof(*b->chan));
	b->chan_first = calloc((size_t)n, sizeof(*b->chan_first));
	ps->posk = calloc((size_t)ps->nchannels + 1, sizeof(*ps->posk));
	if (b->nchan == NULL || b->chan == NULL || b->chan_first == NULL || ps->posk == NULL)
		return gp_error_set(ps->err, GP_ENOMEM, ps->file, 0, 0, "out of memory");
	for (int i = 0; i < n; i++) {
		const struct pnode *nd = &ps->nodes[i];

		b->skel.parent[i] = nd->parent;
		b->skel.is_end[i] = nd->is_end;
		memcpy(b->skel.name[i], nd->name, SKEL_NAME_MAX);
		pos_to_control(ps, nd->off, b->skel.offset[i]);
		b->nchan[i] = nd->nchan;
		memcpy(b->chan[i], nd->chan, 6);
		b->chan_first[i] = first;
		for (int c = 0; c < nd->nchan; c++)
			if (nd->chan[c] <= BVH_ZPOS)
				ps->posk[ps->nposk++] = first + c;
		first += nd->nchan;
		note_order(b, nd);
	}
	b->nchannels = first;
	note_duplicates(b, ps->nodes, n);
	return 0;
}

/* ---- MOTION data -------------------------------------------------------------------- */

/* axis_quat's (float)sin(h) and (float)cos(h) for |h| <= pi, as libm's double sin and cos
 * rounded to float give them, at a fraction of the cost.
 * - Past pi/2, sin(h) = sin(r) and cos(h) = -cos(r) with r = pi - h, computed as
 *   (PI_HI - h) + PI_LO: the difference is exact (Sterbenz), so r is within 1.2e-16 of
 *   itself relative.
 * - For |r| <= pi/2, sin(r)/r and cos(r) by their Taylor series to r^18, side by side:
 *   the terms left out are below 2.6e-16 of sin and 3.4e-15 in cos; rounding in the sums
 *   adds about 1e-15 more.
 * libm is within an ulp of the truth, so its double lies within es = 1e-14 |s| of s and
 * ec = 2e-14 of c.  When s - es and s + es round to the same float, every double between
 * them does, libm's included, and that float is the answer; otherwise (a value near the
 * midpoint of two floats: about one in a million) libm is asked.  So the floats come out
 * as libm's would round, bit for bit (tests/core/bvh_ref.c holds the reader to the libm
 * one). */
#define PI_HI 3.141592653589793116
#define PI_LO 1.2246467991473532e-16 /* pi - PI_HI */

/* coefficient k of r^2k: in sin(r)/r, (-1)^k / (2k+1)!; in cos(r), (-1)^k / (2k)! */
static _Alignas(16) const double sincos_coef[10][2] = {
	{ 1.0, 1.0 },
	{ -1.0 / 6, -1.0 / 2 },
	{ 1.0 / 120, 1.0 / 24 },
	{ -1.0 / 5040, -1.0 / 720 },
	{ 1.0 / 362880, 1.0 / 40320 },
	{ -1.0 / 39916800, -1.0 / 3628800 },
	{ 1.0 / 6227020800.0, 1.0 / 479001600 },
	{ -1.0 / 1307674368000.0, -1.0 / 87178291200.0 },
	{ 1.0 / 355687428096000.0, 1.0 / 20922789888000.0 },
	{ -1.0 / 121645100408832000.0, -1.0 / 6402373705728000.0 },
};

/* The quaternion of a turn by deg degrees about axis (0 x, 1 y, 2 z): sin(h) on the axis,
 * cos(h) as w, h half the angle in radians, the angle reduced as the reader always has
 * (fmod from 360 degrees, exactly the angle below).  first: the quaternion is the first
 * factor of a product that starts from the identity, whose -0 the product makes +0. */
#if defined(__GNUC__)
#define BVH_INLINE static inline __attribute__((always_inline))
#else
#define BVH_INLINE static inline
#endif

BVH_INLINE void
axis_quat(double deg, int axis, int first, versor out)
{
	double d = deg, h, r, sign_c = 1.0;
	int ok;

	if (fabs(d) < 180.0) {
		h = r = d * (GLM_PI / 360.0); /* |h| < pi/2 */
	} else {
		if (!(fabs(d) < 360.0))
			d = fmod(d, 360.0);
		h = r = d * (GLM_PI / 360.0);
		if (h > PI_HI / 2) {
			r = (PI_HI - h) + PI_LO;
			sign_c = -1.0;
		} else if (h < -PI_HI / 2) {
			r = (-PI_HI - h) - PI_LO;
			sign_c = -1.0;
		}
	}
#if defined(__SSE2__) && !defined(BVH_NO_SIMD)
	{
		/* lane 0 sin, lane 1 cos */
		__m128d x = _mm_set1_pd(r * r), a = _mm_load_pd(sincos_coef[9]), e;
		__m128 lo, hi, f;

#define SINCOS_STEP(k) a = _mm_add_pd(_mm_mul_pd(a, x), _mm_load_pd(sincos_coef[k]))
		SINCOS_STEP(8); SINCOS_STEP(7); SINCOS_STEP(6); SINCOS_STEP(5); SINCOS_STEP(4);
		SINCOS_STEP(3); SINCOS_STEP(2); SINCOS_STEP(1); SINCOS_STEP(0);
#undef SINCOS_STEP
		a = _mm_mul_pd(a, _mm_set_pd(sign_c, r));
		e = _mm_add_pd(_mm_mul_pd(_mm_andnot_pd(_mm_set1_pd(-0.0), a), _mm_set_pd(0.0, 1e-14)),
		    _mm_set_pd(2e-14, 0.0));
		lo = _mm_cvtpd_ps(_mm_sub_pd(a, e));
		hi = _mm_cvtpd_ps(_mm_add_pd(a, e));
		f = _mm_cvtpd_ps(a); /* sin, cos, +0, +0 */
		ok = _mm_movemask_ps(_mm_cmpeq_ps(lo, hi)) & 3;
		if (ok == 3) {
			if (axis == 0)
				f = _mm_shuffle_ps(f, f, _MM_SHUFFLE(1, 2, 2, 0));
			else if (axis == 1)
				f = _mm_shuffle_ps(f, f, _MM_SHUFFLE(1, 2, 0, 2));
			else
				f = _mm_shuffle_ps(f, f, _MM_SHUFFLE(1, 0, 2, 2));
			if (first)
				f = _mm_add_ps(f, _mm_setzero_ps());
			_mm_storeu_ps(out, f);
			return;
		}
		out[0] = out[1] = out[2] = 0.0f;
		out[axis] = (ok & 1) ? _mm_cvtss_f32(f) : (float)sin(h);
		out[3] = (ok & 2) ? _mm_cvtss_f32(_mm_shuffle_ps(f, f, 1)) : (float)cos(h);
	}
#else
	{
		double ps = sincos_coef[9][0], pc = sincos_coef[9][1], s, c, es;

		for (int k = 8; k >= 0; k--) {
			ps = ps * (r * r) + sincos_coef[k][0];
			pc = pc * (r * r) + sincos_coef[k][1];
		}
		s = ps * r;
		c = pc * sign_c;
		es = fabs(s) * 1e-14;
		out[0] = out[1] = out[2] = 0.0f;
		ok = (float)(s - es) == (float)(s + es);
		out[axis] = ok ? (float)s : (float)sin(h);
		ok = (float)(c - 2e-14) == (float)(c + 2e-14);
		out[3] = ok ? (float)c : (float)cos(h);
	}
#endif
	if (first)
		for (int k = 0; k < 4; k++)
			out[k] += 0.0f;
}

/* Local transform of node i from its channel values: T(positions, else OFFSET) and
 * R = R_A(a) R_B(b) R_C(c) for channels listed A B C (intrinsic, first listed leftmost).
 * The first factor is taken as it is: the identity times a is a itself, but for a -0
 * that the sum of the product's zero terms makes +0 (cglm's SSE and plain code alike). */
static void
node_pose(const struct parser *ps, int i, const double *v, versor q, vec3 p)
{
	const struct pnode *nd = &ps->nodes[i];

	if (nd->nrot == 0) {
		glm_quat_identity(q);
	} else {
		int n = nd->nrot;
		versor a;

		axis_quat(v[nd->rot_c[0]], nd->chan[nd->rot_c[0]] - BVH_XROT, 1, q);
		if (n > 1) {
			axis_quat(v[nd->rot_c[1]], nd->chan[nd->rot_c[1]] - BVH_XROT, 0, a);
			glm_quat_mul(q, a, q);
		}
		if (n > 2) {
			axis_quat(v[nd->rot_c[2]], nd->chan[nd->rot_c[2]] - BVH_XROT, 0, a);
			glm_quat_mul(q, a, q);
		}
	}
	glm_quat_normalize(q);
	rot_to_control(ps->up, q);
	/* without position channels the translation is the OFFSET, converted once already */
	if (nd->npos > 0) {
		double t[3] = { nd->off[0], nd->off[1], nd->off[2] };

		for (int k = 0; k < nd->npos; k++)
			t[nd->chan[nd->pos_c[k]]] = v[nd->pos_c[k]];
		pos_to_control(ps, t, p);
	} else {
		memcpy(p, ps->b->skel.offset[i], sizeof(vec3));
	}
}

/* Nodes without channels (End Sites mostly) have frame 0's pose in every frame. */
static void
store_frame(const struct parser *ps, long f, const double *vals)
{
	const struct bvh *b = ps->b;
	versor *rot = b->rot + (size_t)f * (size_t)b->skel.n;
	vec3 *pos = b->pos + (size_t)f * (size_t)b->skel.n;

	for (int i = 0; i < b->skel.n; i++) {
		if (f > 0 && ps->nodes[i].nchan == 0) {
			memcpy(rot[i], b->rot[i], sizeof(versor));
			memcpy(pos[i], b->pos[i], sizeof(vec3));
		} else {
			node_pose(ps, i, vals + b->chan_first[i], rot[i], pos[i]);
		}
	}
}

/* Tokens in [p, end), as lex_next would find them, without parsing them: each brace, and
 * each word byte that follows no word byte. */
static size_t
count_tokens(const char *p, const char *end)
{
	size_t n = 0;
	int in_word = 0;

#if defined(__SSE2__) && !defined(BVH_NO_SIMD)
	/* 16 bytes a step: each byte's flag (0 or -1) for "starts a token" is subtracted from
	 * a byte counter, which is summed out before it can wrap (255 steps) */
	const __m128i sp = _mm_set1_epi8(' '), tab = _mm_set1_epi8('\t'),
	    four = _mm_set1_epi8(4), lb = _mm_set1_epi8('{'), rb = _mm_set1_epi8('}'),
	    ones = _mm_set1_epi8(-1);
	__m128i prev = _mm_setzero_si128(); /* the last step's word bytes */

	while (end - p >= 16) {
		__m128i acc = _mm_setzero_si128(), sum;

		for (int k = 0; k < 255 && end - p >= 16; k++, p += 16) {
			__m128i x = _mm_loadu_si128((const __m128i *)(const void *)p);
			__m128i t = _mm_sub_epi8(x, tab); /* \t \n \v \f \r: 0 to 4 */
			__m128i brace = _mm_or_si128(_mm_cmpeq_epi8(x, lb), _mm_cmpeq_epi8(x, rb));
			__m128i blank = _mm_or_si128(_mm_cmpeq_epi8(x, sp),
			    _mm_cmpeq_epi8(_mm_min_epu8(t, four), t));
			__m128i word = _mm_andnot_si128(_mm_or_si128(blank, brace), ones);
			__m128i before = _mm_or_si128(_mm_slli_si128(word, 1), _mm_srli_si128(prev, 15));

			acc = _mm_sub_epi8(acc, _mm_or_si128(brace, _mm_andnot_si128(before, word)));
			prev = word;
		}
		sum = _mm_sad_epu8(acc, _mm_setzero_si128());
		n += (size_t)_mm_cvtsi128_si32(sum) + (size_t)_mm_cvtsi128_si32(_mm_srli_si128(sum, 8));
	}
	in_word = (_mm_movemask_epi8(prev) >> 15) & 1;
#endif
	for (; p < end; p++) {
		int c = byte_class[(unsigned char)*p];

		n += c == C_BRACE || (c == C_WORD && !in_word);
		in_word = c == C_WORD;
	}
	return n;
}

/* The token at `at`, a position in the MOTION data, with its line and column: counted from
 * where the data begin (ps->lx), by lex_skip_space's rules.  Only errors need this. */
static void
locate(const struct parser *ps, const char *at, const char *tok_end, struct tok *t)
{
	const char *bol = ps->lx.bol, *end = ps->lx.end;
	int line = ps->lx.line;

	for (const char *p = ps->lx.p; p < at; p++) {
		if (*p == '\n' || (*p == '\r' && (p + 1 == end || p[1] != '\n'))) {
			if (line < INT_MAX)
				line++;
			bol = p + 1;
		}
	}
	t->s = at;
	t->len = (size_t)(tok_end - at);
	t->line = line;
	t->col = at - bol >= INT_MAX ? INT_MAX : (int)(at - bol) + 1;
}

/* The token at *pp that num_scan_short declined, whole, read by num_parse; *pp moves past
 * it.  Returns 0 for a number, 1 for a token that is not one (bad_token tells why). */
static int
slow_value(const struct parser *ps, const char **pp, double *v)
{
	const char *s = *pp, *e = s, *stop;

	if (byte_class[(unsigned char)*e] == C_BRACE)
		e++;
	else
		while (e < ps->lx.end && byte_class[(unsigned char)*e] == C_WORD)
			e++;
	*pp = e;
	return num_parse(s, e, v, &stop) == NUM_OK && stop == e ? 0 : 1;
}

/* tok_number's error for the token [s, e). */
static int
bad_token(struct parser *ps, const char *s, const char *e)
{
	struct tok t;
	double v;

	locate(ps, s, e, &t);
	return tok_number(ps, &t, &v);
}

/* The first of a frame's n values so far that is a position beyond BVH_MAX_METRES (its
 * index in the frame), or -1. */
static long
frame_range(const struct parser *ps, const double *vals, long n)
{
	for (int j = 0; j < ps->nposk && ps->posk[j] < n; j++)
		if (fabs(vals[ps->posk[j]] * ps->scale) > BVH_MAX_METRES)
			return ps->posk[j];
	return -1;
}

/* What read_values found wrong, reported by parse_motion once the data's token count has
 * had its say (the Frames checks come first, as they did when the data were counted
 * before being read). */
struct motion_fault {
	const char *tok, *tok_end; /* the first token that is no number, or NULL */
	const char *range;         /* the first position out of range before it, or NULL */
	long range_frame;          /* the frame that position is in */
};

/* Every token must be a number; complete frames are stored while fewer than nframes are,
 * the rest only checked; a partial frame is never converted.  Returns the number of
 * tokens, with *stored the frames stored and *mf what is wrong (the tokens after it are
 * only counted).  A number is mostly short, so num_scan_short reads it (num_parse's own
 * value) while 17 bytes are left to read; it must end at a blank, a brace or the end, as
 * a token would; anything else goes to slow_value, which reads the token as the lexer
 * would, as it reads the last bytes.  vals and at hold a frame's values and where each
 * began (ps->nchannels of each).  A position is range-checked when its frame is complete,
 * or when a bad token cuts the frame short: the reader this replaced checked each value
 * as it came.  The loop's state stays in locals whose address is never taken, so it
 * lives in registers. */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static size_t
read_values(struct parser *ps, long nframes, double *vals, const char **at, long *stored,
    struct motion_fault *mf)
{
	const char *p = ps->lx.p, *end = ps->lx.end, *s, *q;
	const char *fast_end = end - p >= NUM_SCAN_READ ? end - NUM_SCAN_READ : p - 1;
	const long nch = ps->nchannels;
	long k = 0, f = 0, r;
	size_t ntok = 0;
	int store = nch > 0 && nframes > 0, c;
	double v;

	memset(mf, 0, sizeof(*mf));
	for (;; ntok++) {
		if (p <= fast_end) {
			if (byte_class[(unsigned char)*p] == C_SPACE) {
				p++;
				ntok--;
				continue;
			}
			s = p;
			/* a number mostly ends at one blank before the next: that one is skipped */
			q = num_scan_short(p, &v);
			if (q != NULL && (c = byte_class[(unsigned char)*q]) != C_WORD) {
				p = q + (c == C_SPACE);
				goto take;
			}
		} else {
			while (p < end && byte_class[(unsigned char)*p] == C_SPACE)
				p++;
			if (p == end)
				break;
			s = p;
		}
		{
			const char *e = p;
			double w;

			if (slow_value(ps, &e, &w) != 0) {
				mf->tok = s;
				mf->tok_end = e;
				if (store && (r = frame_range(ps, vals, k)) >= 0) {
					mf->range = at[r];
					mf->range_frame = f;
				}
				ntok += 1 + count_tokens(e, end);
				break;
			}
			p = e;
			v = w;
		}
take:
		if (!store)
			continue;
		vals[k] = v;
		at[k] = s;
		if (++k == nch) {
			if (ps->nposk > 0 && (r = frame_range(ps, vals, k)) >= 0) {
				mf->range = at[r];
				mf->range_frame = f;
				ntok += 1 + count_tokens(p, end);
				break;
			}
			store_frame(ps, f, vals);
			k = 0;
			store = ++f < nframes;
		}
	}
	*stored = f;
	return ntok;
}

static int
frames_used(struct parser *ps, long frames, size_t nvalues, const struct tok *at, long *used)
{
	size_t complete = ps->nchannels > 0 ? nvalues / (size_t)ps->nchannels : (size_t)frames;
	size_t expect = (size_t)frames * (size_t)ps->nchannels;

	*used = complete < (size_t)frames ? (long)complete : frames;
	if (frames > 0 && *used == 0)
		return perr(ps, GP_EPARSE, at, "Frames: %ld but the data hold no complete frame "
		    "(%zu values, %d per frame)", frames, nvalues, ps->nchannels);
	if (nvalues != expect) {
		if (ps->strict)
			return perr(ps, GP_EPARSE, at, "Frames: %ld needs %zu values, the data hold %zu",
			    frames, expect, nvalues);
		add_warning(ps->b, "line %d: Frames: %ld but the data hold %zu values (%d per "
		    "frame); using %ld frames", at->line, frames, nvalues, ps->nchannels, *used);
	}
	if ((double)*used * ps->n > 16.0 * (double)nvalues + BVH_MAX_POSE_SLACK)
		return perr(ps, GP_ELIMIT, at, "%ld frames of %d nodes is too much for %zu values",
		    *used, ps->n, nvalues);
	return 0;
}

/* The frames a one-pass read may store without knowing the data's token count: as many
 * as the bytes left can hold (a number and a blank each), at most Frames.  0 when that
 * many would break frames_used's rule on memory (then the data are counted first). */
static long
frames_bound(const struct parser *ps, long frames)
{
	size_t vmax = ((size_t)(ps->lx.end - ps->lx.p) + 1) / 2;
	size_t cap = ps->nchannels > 0 ? vmax / (size_t)ps->nchannels : 0;

	if (cap > (size_t)frames)
		cap = (size_t)frames;
	if ((double)cap * ps->n > 16.0 * (double)vmax + BVH_MAX_POSE_SLACK)
		return 0;
	return (long)cap;
}

static int
alloc_frames(struct bvh *b, long n)
{
	size_t np = (size_t)n * (size_t)b->skel.n;

	if (n <= 0)
		return 0;
	b->rot = malloc(np * sizeof(*b->rot));
	b->pos = malloc(np * sizeof(*b->pos));
	if (b->rot == NULL || b->pos == NULL) {
		free(b->rot);
		free(b->pos);
		b->rot = NULL;
		b->pos = NULL;
		return -1;
	}
	return 0;
}

/* The data are read in one pass into room for frames_bound frames, counted as they are
 * read, and then held to frames_used, whose errors come before any error in the data
 * (as when the data were counted before being read); the room is then cut to the frames
 * used.  When that room would be too much, the data are counted first. */
static int
parse_motion(struct parser *ps)
{
	struct bvh *b = ps->b;
	struct motion_fault mf;
	struct tok fr, t;
	long frames = 0, used = 0, cap, stored = 0;
	double *vals = NULL;
	const char **at = NULL;
	size_t nv = 0;
	int rc, counted = 0;

	if ((rc = parse_frames(ps, &frames, &fr)) != 0 ||
	    (rc = parse_frame_time(ps, &b->frame_time)) != 0)
		return rc;
	cap = frames_bound(ps, frames);
	if (ps->nchannels == 0 || (cap == 0 && frames > 0) || alloc_frames(b, cap) != 0) {
		counted = 1;
		nv = count_tokens(ps->lx.p, ps->lx.end);
		if ((rc = frames_used(ps, frames, nv, &fr, &used)) != 0)
			return rc;
		cap = used;
		if (alloc_frames(b, cap) != 0)
			return gp_error_set(ps->err, GP_ENOMEM, ps->file, 0, 0, "out of memory");
	}
	vals = malloc(((size_t)ps->nchannels + 1) * sizeof(*vals));
	at = malloc(((size_t)ps->nchannels + 1) * sizeof(*at));
	if (vals == NULL || at == NULL) {
		rc = gp_error_set(ps->err, GP_ENOMEM, ps->file, 0, 0, "out of memory");
		goto done;
	}
	nv = read_values(ps, cap, vals, at, &stored, &mf);
	if (!counted && (rc = frames_used(ps, frames, nv, &fr, &used)) != 0)
		goto done;
	b->nframes = (int)used;
	if (mf.range != NULL && mf.range_frame < used) {
		locate(ps, mf.range, mf.range, &t);
		rc = perr(ps, GP_ERANGE, &t, "position beyond %g m", BVH_MAX_METRES);
	} else if (mf.tok != NULL) {
		rc = bad_token(ps, mf.tok, mf.tok_end);
	} else if (ps->nchannels == 0) {
		/* without channels every frame is the rest pose */
		for (long f = 0; f < used; f++)
			store_frame(ps, f, vals);
	} else if (stored != used) {
		rc = gp_error_set(ps->err, GP_EINVAL, ps->file, 0, 0,
		    "internal error: %ld frames read for %ld used", stored, used);
	} else if (cap > used) {
		/* give back the room the bound kept beyond the frames used */
		versor *r = used > 0 ? realloc(b->rot, (size_t)used * (size_t)b->skel.n *
		    sizeof(*b->rot)) : NULL;
		vec3 *p = used > 0 ? realloc(b->pos, (size_t)used * (size_t)b->skel.n *
		    sizeof(*b->pos)) : NULL;

		if (used == 0) {
			free(b->rot);
			free(b->pos);
		}
		if (used == 0 || r != NULL)
			b->rot = r;
		if (used == 0 || p != NULL)
			b->pos = p;
	}
done:
	free(vals);
	free(at);
	return rc;
}

/* ---- entry points ------------------------------------------------------------------ */

static int
parse_setup(struct parser *ps, const struct bvh_opts *opts)
{
	ps->up = opts != NULL && opts->up != 0 ? opts->up : 'y';
	ps->strict = opts != NULL && opts->strict;
	if (ps->up != 'y' && ps->up != 'z')
		return gp_error_set(ps->err, GP_EINVAL, ps->file, 0, 0, "up axis must be y or z");
	if (opts != NULL && (!(opts->scale >= 0) || !isfinite(opts->scale)))
		return gp_error_set(ps->err, GP_EINVAL, ps->file, 0, 0, "scale must be > 0");
	/* not calloc: clearing every slot would fault in 100 KB a file of 50 joints never
	 * uses; parse_node clears each node it takes */
	ps->nodes = malloc(SKEL_MAX_NODES * sizeof(*ps->nodes));
	if (ps->nodes == NULL)
		return gp_error_set(ps->err, GP_ENOMEM, ps->file, 0, 0, "out of memory");
	return 0;
}

int
bvh_parse(const char *text, size_t len, const char *name, const struct bvh_opts *opts,
    struct bvh *out, struct gp_error *err)
{
	struct parser ps;
	int rc;

	memset(out, 0, sizeof(*out));
	gp_error_clear(err);
	memset(&ps, 0, sizeof(ps));
	ps.lx.p = ps.lx.bol = text;
	ps.lx.end = text + len;
	ps.lx.line = 1;
	ps.file = name != NULL ? name : "";
	ps.err = err;
	ps.b = out;
	if ((rc = parse_setup(&ps, opts)) != 0 || (rc = parse_hierarchy(&ps)) != 0)
		goto done;
	ps.scale = opts != NULL && opts->scale > 0 ? opts->scale : auto_scale(&ps);
	out->scale = ps.scale;
	out->up = ps.up;
	if ((rc = check_offsets(&ps)) != 0 || (rc = build_skeleton(&ps)) != 0)
		goto done;
	rc = parse_motion(&ps);
done:
	free(ps.nodes);
	free(ps.posk);
	if (rc != 0)
		bvh_free(out);
	return rc;
}

int
bvh_load(const char *path, const struct bvh_opts *opts, struct bvh *out,
    struct gp_error *err)
{
	char *text = NULL;
	size_t len = 0;
	int rc;

	memset(out, 0, sizeof(*out));
	gp_error_clear(err);
	if ((rc = gp_file_read(path, BVH_MAX_FILE_BYTES, &text, &len, err)) != 0)
		return rc;
	rc = bvh_parse(text, len, path, opts, out, err);
	free(text);
	return rc;
}

void
bvh_free(struct bvh *b)
{
	skel_free(&b->skel);
	free(b->nchan);
	free(b->chan);
	free(b->chan_first);
	free(b->rot);
	free(b->pos);
	memset(b, 0, sizeof(*b));
}

float
bvh_rest_height(const struct bvh *b)
{
	vec3 w[SKEL_MAX_NODES];

	if (b->skel.n <= 0 || b->skel.n > SKEL_MAX_NODES)
		return 0.0f;
	skel_rest_positions(&b->skel, w);
	return skel_height((const vec3 *)w, b->skel.n);
}

/* ---- writing ------------------------------------------------------------------------- */

struct wjoint {
	int nch;
	unsigned char ch[6];
	unsigned char order[3]; /* rotation axes in channel order */
};

struct writer {
	FILE *f;
	const struct bvh *b;
	double scale;           /* metres -> file units */
	struct wjoint *wj;      /* per node */
	int *dfs, ndfs;         /* joints in written (depth-first) order */
	struct gp_error *err;
};

/* A name must read back as itself: one line, no braces, no blanks at either end. */
static int
name_ok(const char *s)
{
	size_t l = strnlen(s, SKEL_NAME_MAX);

	if (l == 0 || l == SKEL_NAME_MAX || is_space(s[0]) || is_space(s[l - 1]))
		return 0;
	for (size_t i = 0; i < l; i++)
		if (((unsigned char)s[i] < 0x20 && s[i] != '\t') || s[i] == '{' || s[i] == '}')
			return 0;
	return 1;
}

static int
check_node(const struct bvh *b, int i, int *depth, struct gp_error *err)
{
	const struct skel *s = &b->skel;
	int p = s->parent[i], seen = 0;

	if (p < -1 || p >= i)
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "node %d: parent must come before it", i);
	if ((p < 0 && s->is_end[i]) || (p >= 0 && s->is_end[p]))
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "node %d: an End Site must be a leaf under a joint", i);
	depth[i] = p < 0 ? 1 : depth[p] + 1;
	if (depth[i] > BVH_MAX_DEPTH)
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "node %d: nesting too deep", i);
	for (int a = 0; a < 3; a++)
		if (!isfinite(s->offset[i][a]))
			return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "node %d: offset not finite", i);
	if (!s->is_end[i] && !name_ok(s->name[i]))
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "node %d: name cannot be written", i);
	if (b->nchan == NULL || s->is_end[i])
		return 0;
	if (b->nchan[i] < 0 || b->nchan[i] > 6 || (b->nchan[i] > 0 && b->chan == NULL))
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "node %d: bad channel count", i);
	for (int c = 0; c < b->nchan[i]; c++) {
		if (b->chan[i][c] > BVH_ZROT || (seen & (1 << b->chan[i][c])))
			return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "node %d: bad or repeated channel", i);
		seen |= 1 << b->chan[i][c];
	}
	return 0;
}

static int
check_bvh(const struct bvh *b, double scale, struct gp_error *err)
{
	int depth[SKEL_MAX_NODES], rc;

	if (b->skel.n <= 0 || b->skel.n > SKEL_MAX_NODES)
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "%d nodes: nothing to write or too many", b->skel.n);
	if (b->nframes < 0 || (b->nframes > 0 && (b->rot == NULL || b->pos == NULL)))
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "%d frames without rotations or positions", b->nframes);
	if (!(b->frame_time > 0) || !isfinite(b->frame_time))
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "frame time must be > 0");
	if (!(scale > 0) || !isfinite(scale))
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "output scale must be > 0");
	for (int i = 0; i < b->skel.n; i++)
		if ((rc = check_node(b, i, depth, err)) != 0)
			return rc;
	return 0;
}

/* Whether any frame moves node i off its OFFSET, or turns it, by more than float noise. */
static int
node_moves(const struct bvh *b, int i, int rotation)
{
	for (int f = 0; f < b->nframes; f++) {
		size_t k = (size_t)f * (size_t)b->skel.n + (size_t)i;

		for (int a = 0; a < 3; a++) {
			float d = rotation ? b->rot[k][a] : b->pos[k][a] - b->skel.offset[i][a];

			if (!(fabsf(d) <= 1e-6f))
				return 1;
		}
	}
	return 0;
}

static void
plan_joint(const struct bvh *b, int i, struct wjoint *w)
{
	int nst = b->nchan != NULL ? b->nchan[i] : 0, seen = 0, npos = 0, nrot = 0;
	int root = b->skel.parent[i] < 0, need_pos, need_rot;

	for (int c = 0; c < nst; c++) {
		seen |= 1 << b->chan[i][c];
		npos += b->chan[i][c] <= BVH_ZPOS;
	}
	nrot = nst - npos;
	need_pos = root || npos > 0 || node_moves(b, i, 0);
	need_rot = root || nrot > 0 || node_moves(b, i, 1);
	w->nch = 0;
	for (int c = BVH_XPOS; need_pos && c <= BVH_ZPOS; c++)
		if (!(seen & (1 << c)))
			w->ch[w->nch++] = (unsigned char)c;
	for (int c = 0; c < nst; c++)
		w->ch[w->nch++] = b->chan[i][c];
	if (need_rot && nrot == 0) {
		static const unsigned char zxy[3] = { BVH_ZROT, BVH_XROT, BVH_YROT };

		memcpy(w->ch + w->nch, zxy, 3);
		w->nch += 3;
	}
	for (int c = BVH_XROT; need_rot && nrot > 0 && c <= BVH_ZROT; c++)
		if (!(seen & (1 << c)))
			w->ch[w->nch++] = (unsigned char)c;
	for (int c = 0, r = 0; c < w->nch; c++)
		if (w->ch[c] >= BVH_XROT)
			w->order[r++] = (unsigned char)(w->ch[c] - BVH_XROT);
}

/* "%.6f" without the locale: fixed point through a 64-bit integer when it is exact
 * (|v| < 1e9 keeps v * 1e6 below 2^53); larger values (only from callers' own data or
 * scales) go through "%.10e", which the reader accepts, with the decimal point put back. */
static char *
put_num(char *p, double v)
{
	char tmp[24];
	uint64_t u, ip;
	int n = 0;

	if (!(fabs(v) < 1e9)) {
		const char *dp = localeconv()->decimal_point;
		char buf[64], *q;

		snprintf(buf, sizeof(buf), "%.10e", v);
		if ((q = strstr(buf, dp)) != NULL && strcmp(dp, ".") != 0) {
			*q = '.';
			memmove(q + 1, q + strlen(dp), strlen(q + strlen(dp)) + 1);
		}
		n = (int)strlen(buf);
		memcpy(p, buf, (size_t)n);
		return p + n;
	}
	u = (uint64_t)llround(fabs(v) * 1e6);
	if (u != 0 && v < 0)
		*p++ = '-';
	for (int d = 0; d < 6; d++, u /= 10)
		tmp[n++] = (char)('0' + u % 10);
	tmp[n++] = '.';
	ip = u;
	do {
		tmp[n++] = (char)('0' + ip % 10);
		ip /= 10;
	} while (ip > 0);
	while (n > 0)
		*p++ = tmp[--n];
	return p;
}

/* The double of the shortest 7- or 8-digit decimal that rounds to the same float: scaled
 * output would otherwise print binary noise (0.9f * 100 = 89.99999761...). */
static double
float_decimal(float f)
{
	double v = f, a = fabs(v);

	if (a == 0 || !isfinite(v))
		return v;
	for (int digits = 7; digits <= 8; digits++) {
		double p = pow(10.0, digits - 1 - floor(log10(a)));
		double r = round(v * p) / p;

		if ((float)r == f)
			return r;
	}
	return v;
}

/* Euler angles in degrees with R = R_i(a) R_j(b) R_k(c) for ax = {i, j, k}.  The matrix is
 * built in double from the quaternion: float entries would put noise of 1e-7 into cos(b)
 * and make the gimbal-lock test (cos b ~ 0, where only a + s c is defined) unreliable.
 * s = +1 for the cyclic orders XYZ, YZX, ZXY, -1 for the others. */
static void
euler_from_quat(const double q[4], const unsigned char ax[3], double deg[3])
{
	double x = q[0], y = q[1], z = q[2], w = q[3], m[3][3], a, b, c, cb, s;
	int i = ax[0], j = ax[1], k = ax[2];

	m[0][0] = 1 - 2 * (y * y + z * z);
	m[0][1] = 2 * (x * y - z * w);
	m[0][2] = 2 * (x * z + y * w);
	m[1][0] = 2 * (x * y + z * w);
	m[1][1] = 1 - 2 * (x * x + z * z);
	m[1][2] = 2 * (y * z - x * w);
	m[2][0] = 2 * (x * z - y * w);
	m[2][1] = 2 * (y * z + x * w);
	m[2][2] = 1 - 2 * (x * x + y * y);
	s = j == (i + 1) % 3 ? 1.0 : -1.0;
	cb = hypot(m[i][i], m[i][j]);
	b = atan2(s * m[i][k], cb);
	if (cb > 1e-9) {
		a = atan2(-s * m[j][k], m[k][k]);
		c = atan2(-s * m[i][j], m[i][i]);
	} else {
		/* c = 0 then R e_j = R_i(a) e_j = cos(a) e_j + s sin(a) e_k */
		a = atan2(s * m[k][j], m[j][j]);
		c = 0.0;
	}
	deg[0] = a * (180.0 / GLM_PI);
	deg[1] = b * (180.0 / GLM_PI);
	deg[2] = c * (180.0 / GLM_PI);
}

static void
indent(FILE *f, int depth)
{
	for (int d = 1; d < depth; d++)
		fputc('\t', f);
}

static void
put_offset(struct writer *w, const float *o, int depth)
{
	char buf[160], *p = buf;

	/* back to right-handed: mirror x, then metres -> file units */
	p = put_num(p, -float_decimal(o[0]) * w->scale);
	*p++ = ' ';
	p = put_num(p, float_decimal(o[1]) * w->scale);
	*p++ = ' ';
	p = put_num(p, float_decimal(o[2]) * w->scale);
	*p = '\0';
	indent(w->f, depth + 1);
	fprintf(w->f, "OFFSET %s\n", buf);
}

static void
write_node(struct writer *w, int i, int depth)
{
	static const char *const names[6] = {
		"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"
	};
	const struct skel *s = &w->b->skel;
	const struct wjoint *wj = &w->wj[i];

	indent(w->f, depth);
	if (s->is_end[i])
		fputs("End Site\n", w->f);
	else
		fprintf(w->f, "%s %s\n", s->parent[i] < 0 ? "ROOT" : "JOINT", s->name[i]);
	indent(w->f, depth);
	fputs("{\n", w->f);
	put_offset(w, s->offset[i], depth);
	if (!s->is_end[i]) {
		w->dfs[w->ndfs++] = i;
		indent(w->f, depth + 1);
		fprintf(w->f, "CHANNELS %d", wj->nch);
		for (int c = 0; c < wj->nch; c++)
			fprintf(w->f, " %s", names[wj->ch[c]]);
		fputc('\n', w->f);
	}
	for (int j = i + 1; j < s->n; j++)
		if (s->parent[j] == i)
			write_node(w, j, depth + 1);
	indent(w->f, depth);
	fputs("}\n", w->f);
}

/* One joint's values for frame f, in its written channel order. */
static int
put_joint(const struct writer *w, int f, int i, char **pp)
{
	const struct wjoint *wj = &w->wj[i];
	size_t k = (size_t)f * (size_t)w->b->skel.n + (size_t)i;
	const float *p = w->b->pos[k], *r = w->b->rot[k];
	double t[3] = { -float_decimal(p[0]) * w->scale, float_decimal(p[1]) * w->scale,
		float_decimal(p[2]) * w->scale };
	double q[4] = { r[0], -r[1], -r[2], r[3] }, len, e[3];

	len = sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
	if (!(len > 1e-6) || !isfinite(len) || !isfinite(t[0] + t[1] + t[2]))
		return gp_error_set(w->err, GP_EINVAL, NULL, 0, 0,
		    "frame %d, joint '%s': not a finite pose", f, w->b->skel.name[i]);
	for (int a = 0; a < 4; a++)
		q[a] /= len;
	euler_from_quat(q, wj->order, e);
	for (int c = 0, r3 = 0; c < wj->nch; c++) {
		int ch = wj->ch[c];

		*pp = put_num(*pp, ch <= BVH_ZPOS ? t[ch] : e[r3++]);
		*(*pp)++ = ' ';
	}
	return 0;
}

static int
write_frames(struct writer *w, char *line)
{
	for (int f = 0; f < w->b->nframes; f++) {
		char *p = line;
		int rc;

		for (int d = 0; d < w->ndfs; d++)
			if ((rc = put_joint(w, f, w->dfs[d], &p)) != 0)
				return rc;
		if (p > line)
			p--;
		*p++ = '\n';
		fwrite(line, 1, (size_t)(p - line), w->f);
	}
	return 0;
}

static int
write_document(struct writer *w)
{
	const struct bvh *b = w->b;
	const char *dp = localeconv()->decimal_point;
	char ft[64], *q, *line;
	size_t nch = 0;
	int rc;

	fputs("HIERARCHY\n", w->f);
	for (int i = 0; i < b->skel.n; i++) {
		if (!b->skel.is_end[i])
			plan_joint(b, i, &w->wj[i]);
		nch += (size_t)w->wj[i].nch;
	}
	for (int i = 0; i < b->skel.n; i++)
		if (b->skel.parent[i] < 0)
			write_node(w, i, 1);
	snprintf(ft, sizeof(ft), "%.9g", b->frame_time);
	if ((q = strstr(ft, dp)) != NULL && strcmp(dp, ".") != 0) {
		*q = '.';
		memmove(q + 1, q + strlen(dp), strlen(q + strlen(dp)) + 1);
	}
	fprintf(w->f, "MOTION\nFrames: %d\nFrame Time: %s\n", b->nframes, ft);
	/* a value is at most 24 characters ("%.10e", or 1e9 in "%.6f") plus a blank */
	if ((line = malloc(nch * 32 + 2)) == NULL)
		return gp_error_set(w->err, GP_ENOMEM, NULL, 0, 0, "out of memory");
	rc = write_frames(w, line);
	free(line);
	return rc;
}

int
bvh_write(FILE *f, const struct bvh *b, double scale, struct gp_error *err)
{
	struct writer w = { f, b, scale, NULL, NULL, 0, err };
	int rc;

	gp_error_clear(err);
	if ((rc = check_bvh(b, scale, err)) != 0)
		return rc;
	w.wj = calloc((size_t)b->skel.n, sizeof(*w.wj));
	w.dfs = calloc((size_t)b->skel.n, sizeof(*w.dfs));
	if (w.wj == NULL || w.dfs == NULL)
		rc = gp_error_set(err, GP_ENOMEM, NULL, 0, 0, "out of memory");
	else
		rc = write_document(&w);
	free(w.wj);
	free(w.dfs);
	if (rc == 0 && (fflush(f) != 0 || ferror(f)))
		rc = gp_error_set(err, GP_EIO, NULL, 0, 0, "write failed: %s", strerror(errno));
	return rc;
}

/* A fresh name beside path, so rename() stays within one file system; "wx" (C11)
 * creates it exclusively, so a concurrent save picks the next number. */
static FILE *
open_temp(const char *path, char *tmp, size_t n)
{
	for (int k = 0; k < 100; k++) {
		FILE *f;

		snprintf(tmp, n, "%s.tmp%d", path, k);
		errno = 0;
		if ((f = fopen(tmp, "wx")) != NULL || errno != EEXIST)
			return f;
	}
	return NULL;
}

int
bvh_save(const char *path, const struct bvh *b, double scale, struct gp_error *err)
{
	size_t n = strlen(path) + 16;
	char *tmp = malloc(n);
	FILE *f;
	int rc;

	if (tmp == NULL)
		return gp_error_set(err, GP_ENOMEM, path, 0, 0, "out of memory");
	if ((f = open_temp(path, tmp, n)) == NULL) {
		rc = gp_error_set(err, GP_EIO, path, 0, 0, "%s", strerror(errno));
		free(tmp);
		return rc;
	}
	rc = bvh_write(f, b, scale, err);
	/* the data must be on disk before the rename makes them the file */
	if (rc == 0 && fsync(fileno(f)) != 0)
		rc = gp_error_set(err, GP_EIO, path, 0, 0, "%s", strerror(errno));
	if (fclose(f) != 0 && rc == 0)
		rc = gp_error_set(err, GP_EIO, path, 0, 0, "%s", strerror(errno));
	if (rc == 0 && rename(tmp, path) != 0)
		rc = gp_error_set(err, GP_EIO, path, 0, 0, "%s", strerror(errno));
	if (rc != 0) {
		remove(tmp);
		if (err != NULL && err->file[0] == '\0')
			snprintf(err->file, sizeof(err->file), "%s", path);
	}
	free(tmp);
	return rc;
}
