/* SPDX-License-Identifier: MIT */
/* replay.c - the fixed-rate replay loop of docs/trace-format.md §4 and the @expect checks (see
 * replay.h for the frame and expectation rules). */
#include "core/step/replay.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/editdist.h"
#include "core/base/numfmt.h"

#define TIME_EPS 1e-9 /* s: decimal times that name a frame fall on it */

double
replay_time(const struct replay *r, long k)
{
	return (double)k / r->rate;
}

/* The assertion's joint index into res->joint, or "unknown joint name" at its column. */
static int
resolve_joint(const struct trace *tr, const struct skel *sk, const struct trace_assert *a,
    struct replay_result *res, struct gp_error *err)
{
	const char *best = NULL;
	int bd = 4;

	res->joint = skel_find(sk, a->name);
	if (res->joint >= 0)
		return 0;
	for (int i = 0; i < sk->n; i++) {
		int d;

		if (sk->is_end[i])
			continue;
		d = gp_edit_distance(a->name, sk->name[i]);
		if (d < bd) {
			bd = d;
			best = sk->name[i];
		}
	}
	if (best != NULL)
		return gp_error_set(err, GP_ENOENT, tr->name, a->line, a->name_col,
		    "unknown joint name '%s' (did you mean '%s'?)", a->name, best);
	return gp_error_set(err, GP_ENOENT, tr->name, a->line, a->name_col,
	    "unknown joint name '%s' (the character's joints are listed by `glovepup bvh "
	    "info`)", a->name);
}

static int
resolve_motion(const struct trace *tr, const struct gp_config *cfg,
    const struct trace_assert *a, struct gp_error *err)
{
	char list[200];
	size_t o = 0;

	if (strcmp(a->name, "none") == 0)
		return 0;
	for (int i = 0; i < cfg->nmotions; i++)
		if (strcmp(a->name, cfg->motion[i].name) == 0)
			return 0;
	list[0] = '\0';
	for (int i = 0; i < cfg->nmotions && o + CFG_NAME_MAX + 8 < sizeof(list); i++)
		o += (size_t)snprintf(list + o, sizeof(list) - o, "%s%s", i ? ", " : "",
		    cfg->motion[i].name);
	return gp_error_set(err, GP_ENOENT, tr->name, a->line, a->name_col,
	    "unknown motion name '%s' (expected none or one of the motion table: %s)", a->name,
	    list);
}

/* First and last frame of expectation e; a range may not fall between two frames. */
static int
expect_span(struct replay *r, const struct trace_expect *e, long span[2],
    struct gp_error *err)
{
	span[0] = (long)ceil(e->t0 * r->rate - TIME_EPS * r->rate);
	if (span[0] < 1)
		span[0] = 1;
	if (!e->range) {
		span[1] = span[0];
		return 0;
	}
	span[1] = (long)floor(e->t1 * r->rate + TIME_EPS * r->rate);
	if (span[1] < span[0])
		return gp_error_set(err, GP_EPARSE, r->tr->name, e->line, 9,
		    "the range %.6g..%.6g holds no frame at %g Hz (frames are 1/rate apart)",
		    e->t0, e->t1, r->rate);
	return 0;
}

static int
resolve_all(struct replay *r, const struct skel *sk, const struct gp_config *cfg,
    struct gp_error *err)
{
	const struct trace *tr = r->tr;
	int rc;

	for (size_t i = 0; i < tr->nassert; i++) {
		const struct trace_assert *a = &tr->assert[i];

		r->res[i].joint = -1;
		if (a->kind == TA_JOINT && (rc = resolve_joint(tr, sk, a, &r->res[i], err)) != 0)
			return rc;
		if (a->kind == TA_MOTION && (rc = resolve_motion(tr, cfg, a, err)) != 0)
			return rc;
	}
	for (size_t i = 0; i < tr->nexpect; i++)
		if ((rc = expect_span(r, &tr->expect[i], r->span[i], err)) != 0)
			return rc;
	return 0;
}

/* The line that decides how long the trace replays: its last sample or raw line, or the
 * latest @expect when that lies beyond them (docs/trace-format.md §4). */
static int
end_line(const struct trace *tr)
{
	int a = tr->nrec > 0 ? tr->rec[tr->nrec - 1].line : 0;
	int b = tr->nraw > 0 ? tr->raw[tr->nraw - 1].line : 0;

	if (tr->last_expect > tr->last_sample)
		for (size_t i = 0; i < tr->nexpect; i++)
			if (tr->expect[i].t1 == tr->last_expect)
				return tr->expect[i].line;
	return a > b ? a : b;
}

/* ---- the index of the expectations (replay.h, Cost) ------------------------------- */

/* Do assertions a and b test the same thing?  (Their joints resolved alike.) */
static int
same_test(const struct trace_assert *a, const struct trace_assert *b, int ja, int jb)
{
	return a->kind == b->kind && a->side == b->side && a->ival == b->ival && ja == jb &&
	    strcmp(a->name, b->name) == 0 && memcmp(a->v, b->v, sizeof(a->v)) == 0 &&
	    memcmp(&a->tol, &b->tol, sizeof(a->tol)) == 0;
}

static uint64_t
test_hash(const struct trace_assert *a, int joint)
{
	uint64_t h = 1469598103934665603ull;
	unsigned char key[4 * sizeof(int) + sizeof(a->v) + sizeof(a->tol)];
	size_t o = 0;
	int ints[4] = { a->kind, a->side, a->ival, joint };

	memcpy(key, ints, sizeof(ints)), o += sizeof(ints);
	memcpy(key + o, a->v, sizeof(a->v)), o += sizeof(a->v);
	memcpy(key + o, &a->tol, sizeof(a->tol)), o += sizeof(a->tol);
	for (size_t i = 0; i < o; i++)
		h = (h ^ key[i]) * 1099511628211ull;
	for (const char *c = a->name; *c != '\0'; c++)
		h = (h ^ (unsigned char)*c) * 1099511628211ull;
	return h;
}

struct keyed {
	long key;
	int i;
};

static int
keyed_cmp(const void *x, const void *y)
{
	const struct keyed *a = x, *b = y;

	return a->key < b->key ? -1 : a->key > b->key ? 1 : (a->i > b->i) - (a->i < b->i);
}

/* out[] = the expectations in the order of span[e][end] (end 0: first frame, 1: last). */
static int
order_by(const struct replay *r, int end, int *out)
{
	size_t n = r->tr->nexpect;
	struct keyed *k = malloc((n + 1) * sizeof(*k));

	if (k == NULL)
		return -1;
	for (size_t e = 0; e < n; e++)
		k[e].key = r->span[e][end], k[e].i = (int)e;
	qsort(k, n, sizeof(*k), keyed_cmp);
	for (size_t e = 0; e < n; e++)
		out[e] = k[e].i;
	free(k);
	return 0;
}

/* Group the assertions by what they test (a hash table, open addressing, its slots
 * holding the first assertion of each predicate) and order the expectations by the frames
 * their spans start and end at.  Allocates once; 0 or -1. */
static int
index_init(struct replay *r)
{
	const struct trace *tr = r->tr;
	size_t n = tr->nassert, cap = 16, np = 0;
	int *table, *first;

	while (cap < 2 * n)
		cap *= 2;
	r->pred = malloc((n + 1) * sizeof(int));
	r->anext = malloc((n + 1) * sizeof(int));
	r->aprev = malloc((n + 1) * sizeof(int));
	r->in = calloc(n + 1, 1);
	r->by_start = malloc((tr->nexpect + 1) * sizeof(int));
	r->by_end = malloc((tr->nexpect + 1) * sizeof(int));
	table = malloc(cap * sizeof(int));
	first = malloc((n + 1) * sizeof(int));
	if (r->pred == NULL || r->anext == NULL || r->aprev == NULL || r->in == NULL ||
	    r->by_start == NULL || r->by_end == NULL || table == NULL || first == NULL) {
		free(table);
		free(first);
		return -1;
	}
	for (size_t k = 0; k < cap; k++)
		table[k] = -1;
	for (size_t j = 0; j < n; j++) {
		const struct trace_assert *a = &tr->assert[j];
		size_t k = (size_t)test_hash(a, r->res[j].joint) & (cap - 1);

		while (table[k] >= 0 && !same_test(&tr->assert[first[table[k]]], a,
		    r->res[first[table[k]]].joint, r->res[j].joint))
			k = (k + 1) & (cap - 1);
		if (table[k] < 0) {
			first[np] = (int)j;
			table[k] = (int)np++;
		}
		r->pred[j] = table[k];
	}
	free(table);
	/* per predicate: the assertion it is evaluated on, its list, its neighbours */
	r->npred = np;
	r->rep = realloc(first, (np + 1) * sizeof(int));
	if (r->rep == NULL)
		r->rep = first;
	r->head = malloc((np + 1) * sizeof(int));
	r->pnext = malloc((np + 1) * sizeof(int));
	r->pprev = malloc((np + 1) * sizeof(int));
	if (r->head == NULL || r->pnext == NULL || r->pprev == NULL)
		return -1;
	for (size_t p = 0; p < np; p++)
		r->head[p] = -1;
	r->pfirst = -1;
	return order_by(r, 0, r->by_start) != 0 || order_by(r, 1, r->by_end) != 0 ? -1 : 0;
}

/* The expectation assertion i belongs to (they are in trace order). */
static size_t
expect_of(const struct trace *tr, size_t i)
{
	size_t lo = 0, hi = tr->nexpect;

	while (hi - lo > 1) {
		size_t mid = lo + (hi - lo) / 2;

		if ((size_t)tr->expect[mid].first <= i)
			lo = mid;
		else
			hi = mid;
	}
	return lo;
}

/* Assertion j joins (or leaves) its predicate's active list; a predicate with none left
 * leaves the list of predicates evaluated each frame. */
static void
activate(struct replay *r, int j)
{
	int p = r->pred[j];

	if (r->head[p] < 0) {
		r->pnext[p] = r->pfirst;
		r->pprev[p] = -1;
		if (r->pfirst >= 0)
			r->pprev[r->pfirst] = p;
		r->pfirst = p;
	}
	r->anext[j] = r->head[p];
	r->aprev[j] = -1;
	if (r->head[p] >= 0)
		r->aprev[r->head[p]] = j;
	r->head[p] = j;
	r->in[j] = 1;
}

static void
deactivate(struct replay *r, int j)
{
	int p = r->pred[j];

	if (!r->in[j])
		return;
	r->in[j] = 0;
	if (r->aprev[j] >= 0)
		r->anext[r->aprev[j]] = r->anext[j];
	else
		r->head[p] = r->anext[j];
	if (r->anext[j] >= 0)
		r->aprev[r->anext[j]] = r->aprev[j];
	if (r->head[p] >= 0)
		return;
	if (r->pprev[p] >= 0)
		r->pnext[r->pprev[p]] = r->pnext[p];
	else
		r->pfirst = r->pnext[p];
	if (r->pnext[p] >= 0)
		r->pprev[r->pnext[p]] = r->pprev[p];
}

int
replay_init(struct replay *r, const struct trace *tr, const struct skel *sk,
    const struct gp_config *cfg, int check, struct gp_error *err)
{
	double end;
	int rc;

	memset(r, 0, sizeof(*r));
	r->tr = tr;
	r->check = check;
	r->rate = cfg->replay_rate;
	if (!(r->rate >= 1 && r->rate <= 10000))
		return gp_error_set(err, GP_ERANGE, tr->name, 0, 0,
		    "replay.rate %g is outside [1, 10000] Hz", r->rate);
	r->dt = 1.0 / r->rate;
	/* an expectation far past the last sample checks nothing the samples decide: it
	 * only makes the core run on; refused at its line */
	for (size_t i = 0; i < tr->nexpect; i++)
		if (tr->expect[i].t1 > tr->last_sample + cfg->replay_max_expect_gap)
			return gp_error_set(err, GP_ELIMIT, tr->name, tr->expect[i].line, 0,
			    "@expect at %g s is %.1f s past the last sample (at %g s); at most "
			    "replay.max_expect_gap (%g s) is allowed (a configuration file can "
			    "raise it)", tr->expect[i].t1, tr->expect[i].t1 - tr->last_sample,
			    tr->last_sample, cfg->replay_max_expect_gap);
	end = tr->last_sample > tr->last_expect ? tr->last_sample : tr->last_expect;
	/* a trace is untrusted: the work it may ask for is bounded by keys it cannot set */
	if (end > cfg->replay_max_duration)
		return gp_error_set(err, GP_ELIMIT, tr->name, end_line(tr), 0, "the replay would "
		    "last %.1f s, longer than replay.max_duration (%g s; a configuration file "
		    "can raise it)", end, cfg->replay_max_duration);
	if (end * r->rate > cfg->replay_max_frames)
		return gp_error_set(err, GP_ELIMIT, tr->name, end_line(tr), 0, "%.1f s at "
		    "replay.rate %g Hz is %.0f frames, more than replay.max_frames (%g; a "
		    "configuration file can raise it)", end, r->rate, ceil(end * r->rate),
		    cfg->replay_max_frames);
	r->nframes = (long)ceil(end * r->rate - TIME_EPS * r->rate);
	if (r->nframes < 1)
		r->nframes = 1;
	r->res = calloc(tr->nassert + 1, sizeof(*r->res));
	r->span = calloc(tr->nexpect + 1, sizeof(*r->span));
	if (r->res == NULL || r->span == NULL) {
		replay_free(r);
		return gp_error_set(err, GP_ENOMEM, tr->name, 0, 0, "out of memory");
	}
	if ((rc = resolve_all(r, sk, cfg, err)) != 0) {
		replay_free(r);
		return rc;
	}
	if (check && index_init(r) != 0) {
		replay_free(r);
		return gp_error_set(err, GP_ENOMEM, tr->name, 0, 0, "out of memory");
	}
	return 0;
}

/* "x,y,z (distance d)" with 3 decimals; fits in 4 * NUMFMT_MAX + 16 bytes. */
static void
format_vec(char *buf, size_t n, const float v[3], double dist)
{
	char tmp[4 * NUMFMT_MAX + 16];
	size_t o = 0;

	for (int i = 0; i < 3; i++) {
		o += (size_t)numfmt_fixed(tmp + o, v[i], 3);
		tmp[o++] = i < 2 ? ',' : ' ';
	}
	memcpy(tmp + o, "(distance ", 10);
	o += 10;
	o += (size_t)numfmt_fixed(tmp + o, dist, 3);
	tmp[o++] = ')';
	if (o >= n)
		o = n - 1;
	memcpy(buf, tmp, o);
	buf[o] = '\0';
}

/* Does assertion a hold for this frame?  On failure, keeps what was found in *got. */
static int
assert_holds(const struct trace_assert *a, int joint, const struct ctl_pose *pose,
    const struct ctl_view *view, struct replay_result *got)
{
	const float *v = NULL;
	int have = 0;
	double d2 = 0;

	switch (a->kind) {
	case TA_CONTROL: have = view->family; break;
	case TA_HAND: have = view->hand[a->side]; break;
	case TA_ACTIVE_LEG: have = view->active_leg; break;
	case TA_PLAYBACK: have = view->playback; break;
	case TA_MOTION:
		if (strcmp(view->motion_name, a->name) == 0)
			return 1;
		got->got.s = view->motion_name;
		return 0;
	case TA_JOINT: v = pose->wpos[joint]; break;
	case TA_WAIST: v = view->waist; break;
	case TA_HEADING: {
		/* degrees, the difference wrapped into [-180, 180] so 179 and -179 are 2 apart */
		double h = view->heading * (180.0 / 3.14159265358979323846);
		double d = fmod(h - a->v[0], 360.0);

		if (d > 180.0)
			d -= 360.0;
		else if (d < -180.0)
			d += 360.0;
		if (fabs(d) <= a->tol)
			return 1;
		got->got.d = h;
		return 0;
	}
	default: v = view->root; break;
	}
	if (v == NULL) {
		if (have == a->ival)
			return 1;
		got->got.i = have;
		return 0;
	}
	for (int i = 0; i < 3; i++)
		d2 += (v[i] - a->v[i]) * (v[i] - a->v[i]);
	if (sqrt(d2) <= a->tol)
		return 1;
	memcpy(got->got.v, v, 3 * sizeof(float));
	got->got.v[3] = (float)sqrt(d2);
	return 0;
}

const char *
replay_got(const struct replay *r, size_t i, char *buf, size_t n)
{
	const struct replay_result *res = &r->res[i];
	char tmp[NUMFMT_MAX + 1];

	if (n == 0)
		return buf;
	buf[0] = '\0';
	if (!res->failed)
		return buf;
	switch (r->tr->assert[i].kind) {
	case TA_MOTION:
		snprintf(buf, n, "%s", res->got.s);
		break;
	case TA_HEADING:
		tmp[numfmt_fixed(tmp, res->got.d, 1)] = '\0';
		snprintf(buf, n, "%s", tmp);
		break;
	case TA_JOINT: case TA_WAIST: case TA_ROOT:
		format_vec(buf, n, res->got.v, res->got.v[3]);
		break;
	default:
		snprintf(buf, n, "%s", trace_value_name(r->tr->assert[i].kind, res->got.i));
		break;
	}
	return buf;
}

static void
check_frame(struct replay *r, long k, const struct ctl_pose *pose,
    const struct ctl_view *view)
{
	const struct trace *tr = r->tr;
	size_t n = tr->nexpect;

	for (; r->started < n && r->span[r->by_start[r->started]][0] <= k; r->started++) {
		const struct trace_expect *e = &tr->expect[r->by_start[r->started]];

		for (int j = e->first; j < e->first + e->n; j++)
			activate(r, j);
	}
	for (int p = r->pfirst, pn; p >= 0; p = pn) {
		struct replay_result got;

		pn = r->pnext[p];
		if (assert_holds(&tr->assert[r->rep[p]], r->res[r->rep[p]].joint, pose, view,
		    &got))
			continue;
		/* every active assertion of this predicate fails here, once */
		for (int j = r->head[p], jn; j >= 0; j = jn) {
			struct replay_result *res = &r->res[j];

			jn = r->anext[j];
			res->failed = 1;
			res->t = replay_time(r, k);
			res->got = got.got;
			deactivate(r, j);
		}
	}
	for (; r->ended < n && r->span[r->by_end[r->ended]][1] <= k; r->ended++) {
		const struct trace_expect *e = &tr->expect[r->by_end[r->ended]];

		for (int j = e->first; j < e->first + e->n; j++)
			deactivate(r, j);
	}
}

int
replay_frame(struct replay *r, replay_step_fn step, void *ctx, struct ctl_pose *pose,
    struct ctl_view *view)
{
	const struct trace *tr = r->tr;
	double t;

	if (r->frame >= r->nframes)
		return 0;
	r->frame++;
	t = replay_time(r, r->frame) + TIME_EPS;
	while (r->next < tr->nrec && tr->rec[r->next].s.t <= t) {
		const struct glove_sample *s = &tr->rec[r->next++].s;

		r->held[s->side] = *s;
		r->glove[s->side] = &r->held[s->side];
	}
	step(ctx, r->glove, r->dt, pose, view);
	if (r->check)
		check_frame(r, r->frame, pose, view);
	return 1;
}

long
replay_checked(const struct replay *r, size_t i)
{
	long last, first;
	size_t e;

	if (!r->check || r->pred == NULL || r->tr->nexpect == 0)
		return 0;
	e = expect_of(r->tr, i);
	first = r->span[e][0];
	last = r->span[e][1] < r->frame ? r->span[e][1] : r->frame;
	/* a failed one was checked up to its first failure, and no more */
	if (r->res[i].failed)
		last = (long)floor(r->res[i].t * r->rate + 0.5);
	return last >= first ? last - first + 1 : 0;
}

void
replay_summary(const struct replay *r, int *passed, int *failed)
{
	*passed = *failed = 0;
	for (size_t i = 0; i < r->tr->nassert; i++) {
		/* one never checked (a replay stopped early) is not a pass */
		if (r->res[i].failed || replay_checked(r, i) == 0)
			(*failed)++;
		else
			(*passed)++;
	}
}

void
replay_free(struct replay *r)
{
	free(r->res);
	free(r->span);
	free(r->rep);
	free(r->pred);
	free(r->anext);
	free(r->aprev);
	free(r->head);
	free(r->pnext);
	free(r->pprev);
	free(r->in);
	free(r->by_start);
	free(r->by_end);
	r->res = NULL;
	r->span = NULL;
	r->rep = r->pred = r->anext = r->aprev = r->head = r->pnext = r->pprev = NULL;
	r->in = NULL;
	r->by_start = r->by_end = NULL;
}
