/* SPDX-License-Identifier: MIT */
/* bvh_ref.c - the BVH reader as it was before issue 25 made it fast (main 525efdc's
 * src/core/format/bvh.c, its reading half, unchanged but for the entry point's name): the
 * reference that tests/core/test_bvh.c and tests/fuzz/fuzz_bvh_diff.c hold bvh_parse to,
 * error for error and bit for bit.  Two lexing passes, num_parse on every token, libm's
 * sin and cos on every rotation. */
#include "bvh_ref.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/num.h"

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
	while (lx->p < lx->end && is_space(*lx->p)) {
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
	while (lx->p < lx->end && !is_space(*lx->p) && *lx->p != '{' && *lx->p != '}')
		lx->p++;
	t->len = (size_t)(lx->p - t->s);
}

static int
lower(int c)
{
	return c >= 'A' && c <= 'Z' ? c + ('a' - 'A') : c;
}

/* ASCII case-insensitive prefix test (locale-free); kw is lower case. */
static int
ci_prefix(const char *s, size_t len, const char *kw)
{
	size_t k = strlen(kw);

	if (len < k)
		return 0;
	for (size_t i = 0; i < k; i++)
		if (lower((unsigned char)s[i]) != kw[i])
			return 0;
	return 1;
}

static int
tok_is(const struct tok *t, const char *kw)
{
	return t->len == strlen(kw) && ci_prefix(t->s, t->len, kw);
}

/* A token quoted for a message: a short escaped excerpt (gp_escape), at most 24 bytes of
 * it, so a file that is not BVH at all shows no more than that of its content. */
static const char *
tok_show(const struct tok *t, char *buf, size_t n)
{
	if (t->len == 0)
		return "end of file";
	buf[0] = '\'';
	/* quoted as the fast reader quotes, so the two readers' messages compare */
	gp_quote_cut(buf + 1, n - 2, t->s, t->len < 24 ? t->len : 24);
	strcat(buf, "'");
	return buf;
}

/* ---- parser state and errors --------------------------------------------------------- */

struct pnode {
	int parent;
	unsigned char is_end, nchan, has_off, has_chan;
	unsigned char chan[6];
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
	unsigned char *vkind;/* per value of a frame: 1 position, 0 rotation */
};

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

	if (tok_is(t, "offset"))
		return parse_offset(ps, nd, t);
	if (tok_is(t, "channels") && !nd->is_end)
		return parse_channels(ps, nd, t, *nchild);
	if (tok_is(t, "joint") && !nd->is_end) {
		++*nchild;
		return parse_node(ps, idx, depth + 1, 0, t);
	}
	if (tok_is(t, "endsite") && !nd->is_end) {
		++*nchild;
		return parse_node(ps, idx, depth + 1, 1, t);
	}
	if (tok_is(t, "end") && !nd->is_end) {
		lex_next(&ps->lx, &s);
		if (!tok_is(&s, "site"))
			return expected(ps, &s, "'Site' after 'End'");
		++*nchild;
		return parse_node(ps, idx, depth + 1, 1, t);
	}
	if (t->len == 0)
		return expected(ps, t, "'}'");
	if (tok_is(t, "root"))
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
	if (!tok_is(&open, "{"))
		return expected(ps, &open, "'{'");
	for (;;) {
		lex_next(&ps->lx, &t);
		if (t.len == 0)
			return perr(ps, GP_EPARSE, &t, "unexpected end of file: '{' of '%s' at line %d "
			    "is not closed", nd->name, open.line);
		if (tok_is(&t, "}"))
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
	if (!tok_is(&t, "hierarchy"))
		return expected(ps, &t, "HIERARCHY");
	for (;;) {
		lex_next(&ps->lx, &t);
		if (tok_is(&t, "motion") && ps->n > 0)
			return 0;
		if (!tok_is(&t, "root"))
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
	if (tok_is(&t, "frame")) {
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
	float y = q[1], z = q[2];

	if (up == 'z') {
		y = q[2];
		z = -q[1];
	}
	q[1] = -y;
	q[2] = -z;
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
			if (!nodes[j].is_end && strcmp(nodes[i].name, nodes[j].name) == 0) {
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
	ps->vkind = calloc((size_t)ps->nchannels + 1, 1);
	if (b->nchan == NULL || b->chan == NULL || b->chan_first == NULL || ps->vkind == NULL)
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
			ps->vkind[first + c] = nd->chan[c] <= BVH_ZPOS;
		first += nd->nchan;
		note_order(b, nd);
	}
	b->nchannels = first;
	note_duplicates(b, ps->nodes, n);
	return 0;
}

/* ---- MOTION data -------------------------------------------------------------------- */

/* Local transform of node i from its channel values: T(positions, else OFFSET) and
 * R = R_A(a) R_B(b) R_C(c) for channels listed A B C (intrinsic, first listed leftmost). */
static void
node_pose(const struct parser *ps, int i, const double *v, versor q, vec3 p)
{
	const struct pnode *nd = &ps->nodes[i];
	double t[3] = { nd->off[0], nd->off[1], nd->off[2] };

	glm_quat_identity(q);
	for (int c = 0; c < nd->nchan; c++) {
		int ch = nd->chan[c];

		if (ch <= BVH_ZPOS) {
			t[ch] = v[c];
		} else {
			/* reduce in double first: float sin/cos of 1e6 degrees would be noise */
			double h = fmod(v[c], 360.0) * (GLM_PI / 360.0), s = sin(h);
			versor a = { 0.0f, 0.0f, 0.0f, (float)cos(h) };

			a[ch - BVH_XROT] = (float)s;
			glm_quat_mul(q, a, q);
		}
	}
	glm_quat_normalize(q);
	rot_to_control(ps->up, q);
	pos_to_control(ps, t, p);
}

static void
store_frame(const struct parser *ps, long f, const double *vals)
{
	const struct bvh *b = ps->b;
	versor *rot = b->rot + (size_t)f * (size_t)b->skel.n;
	vec3 *pos = b->pos + (size_t)f * (size_t)b->skel.n;

	for (int i = 0; i < b->skel.n; i++)
		node_pose(ps, i, vals + b->chan_first[i], rot[i], pos[i]);
}

/* Tokens left in the input, without parsing them. */
static size_t
count_tokens(struct lex lx)
{
	struct tok t;
	size_t n = 0;

	for (lex_next(&lx, &t); t.len > 0; lex_next(&lx, &t))
		n++;
	return n;
}

static int
value_check(struct parser *ps, const struct tok *t, double v, int k)
{
	if (ps->vkind[k] && fabs(v * ps->scale) > BVH_MAX_METRES)
		return perr(ps, GP_ERANGE, t, "position beyond %g m", BVH_MAX_METRES);
	return 0;
}

/* Every token must be a number; complete frames up to nframes are stored, the rest only
 * checked.  A partial frame is never converted. */
static int
read_values(struct parser *ps, long nframes, double *vals)
{
	struct tok t;
	long f = 0;
	int k = 0, rc;
	double v;

	for (lex_next(&ps->lx, &t); t.len > 0; lex_next(&ps->lx, &t)) {
		if ((rc = tok_number(ps, &t, &v)) != 0)
			return rc;
		if (ps->nchannels == 0 || f >= nframes)
			continue;
		if ((rc = value_check(ps, &t, v, k)) != 0)
			return rc;
		vals[k++] = v;
		if (k == ps->nchannels) {
			store_frame(ps, f++, vals);
			k = 0;
		}
	}
	return 0;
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

static int
parse_motion(struct parser *ps)
{
	struct bvh *b = ps->b;
	struct tok at;
	long frames = 0, used = 0;
	double *vals;
	size_t nv;
	int rc;

	if ((rc = parse_frames(ps, &frames, &at)) != 0 ||
	    (rc = parse_frame_time(ps, &b->frame_time)) != 0)
		return rc;
	nv = count_tokens(ps->lx);
	if ((rc = frames_used(ps, frames, nv, &at, &used)) != 0)
		return rc;
	b->nframes = (int)used;
	if (used > 0) {
		size_t np = (size_t)used * (size_t)b->skel.n;

		b->rot = malloc(np * sizeof(*b->rot));
		b->pos = malloc(np * sizeof(*b->pos));
		if (b->rot == NULL || b->pos == NULL)
			return gp_error_set(ps->err, GP_ENOMEM, ps->file, 0, 0, "out of memory");
	}
	vals = malloc(((size_t)ps->nchannels + 1) * sizeof(*vals));
	if (vals == NULL)
		return gp_error_set(ps->err, GP_ENOMEM, ps->file, 0, 0, "out of memory");
	rc = read_values(ps, used, vals);
	/* without channels every frame is the rest pose */
	for (long f = 0; rc == 0 && ps->nchannels == 0 && f < used; f++)
		store_frame(ps, f, vals);
	free(vals);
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
bvh_ref_parse(const char *text, size_t len, const char *name, const struct bvh_opts *opts,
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
	free(ps.vkind);
	if (rc != 0)
		bvh_free(out);
	return rc;
}


/* ---- comparing two readings ------------------------------------------------------------ */

#define DIFF(cond, ...) do { if (cond) { snprintf(why, n, __VA_ARGS__); return 1; } } while (0)

int
bvh_ref_differ(int rca, const struct gp_error *ea, const struct bvh *a, int rcb,
    const struct gp_error *eb, const struct bvh *b, char *why, size_t n)
{
	size_t np;
	int k = a->skel.n;

	DIFF(rca != rcb, "return %d against %d", rca, rcb);
	DIFF(ea->code != eb->code || ea->line != eb->line || ea->col != eb->col ||
	    strcmp(ea->file, eb->file) != 0 || strcmp(ea->key, eb->key) != 0 ||
	    strcmp(ea->msg, eb->msg) != 0, "error %d %s:%d:%d %s against %d %s:%d:%d %s",
	    ea->code, ea->file, ea->line, ea->col, ea->msg, eb->code, eb->file, eb->line,
	    eb->col, eb->msg);
	if (rca != 0)
		return 0;
	DIFF(k != b->skel.n || a->nchannels != b->nchannels || a->nframes != b->nframes,
	    "shape %d nodes %d channels %d frames against %d %d %d", k, a->nchannels,
	    a->nframes, b->skel.n, b->nchannels, b->nframes);
	DIFF(memcmp(&a->frame_time, &b->frame_time, sizeof(double)) != 0 ||
	    memcmp(&a->scale, &b->scale, sizeof(double)) != 0 || a->up != b->up,
	    "frame time, scale or up differ");
	DIFF(memcmp(a->skel.parent, b->skel.parent, (size_t)k * sizeof(int)) != 0 ||
	    memcmp(a->skel.is_end, b->skel.is_end, (size_t)k) != 0 ||
	    memcmp(a->skel.name, b->skel.name, (size_t)k * SKEL_NAME_MAX) != 0 ||
	    memcmp(a->skel.offset, b->skel.offset, (size_t)k * sizeof(vec3)) != 0,
	    "skeleton differs");
	DIFF(memcmp(a->nchan, b->nchan, (size_t)k * sizeof(int)) != 0 ||
	    memcmp(a->chan, b->chan, (size_t)k * 6) != 0 ||
	    memcmp(a->chan_first, b->chan_first, (size_t)k * sizeof(int)) != 0,
	    "channels differ");
	DIFF(a->nrotation_orders != b->nrotation_orders ||
	    memcmp(a->rotation_orders, b->rotation_orders, sizeof(a->rotation_orders)) != 0 ||
	    memcmp(a->rotation_order_joints, b->rotation_order_joints,
	    sizeof(a->rotation_order_joints)) != 0, "rotation orders differ");
	DIFF(strcmp(a->warning, b->warning) != 0, "warning '%s' against '%s'", a->warning,
	    b->warning);
	np = (size_t)a->nframes * (size_t)k;
	for (size_t i = 0; i < np; i++) {
		DIFF(memcmp(a->rot[i], b->rot[i], sizeof(versor)) != 0,
		    "frame %zu node %zu: rotation %.9g %.9g %.9g %.9g against %.9g %.9g %.9g %.9g",
		    i / (size_t)k, i % (size_t)k, a->rot[i][0], a->rot[i][1], a->rot[i][2],
		    a->rot[i][3], b->rot[i][0], b->rot[i][1], b->rot[i][2], b->rot[i][3]);
		DIFF(memcmp(a->pos[i], b->pos[i], sizeof(vec3)) != 0,
		    "frame %zu node %zu: position differs", i / (size_t)k, i % (size_t)k);
	}
	return 0;
}
