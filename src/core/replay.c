/* replay.c - the fixed-rate replay loop of trace.md §4 and the @expect checks (see
 * replay.h for the frame and expectation rules). */
#include "core/replay.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/editdist.h"
#include "core/numfmt.h"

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
 * latest @expect when that lies beyond them (trace.md §4). */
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

/* Does assertion a hold for this frame?  On failure, writes what was found into got. */
static int
assert_holds(const struct trace_assert *a, int joint, const struct ctl_pose *pose,
    const struct ctl_view *view, char *got, size_t n)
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
		snprintf(got, n, "%s", view->motion_name);
		return 0;
	case TA_JOINT: v = pose->wpos[joint]; break;
	case TA_WAIST: v = view->waist; break;
	case TA_HEADING: {
		/* degrees, the difference wrapped into [-180, 180] so 179 and -179 are 2 apart */
		double h = view->heading * (180.0 / 3.14159265358979323846);
		double d = fmod(h - a->v[0], 360.0);
		char tmp[NUMFMT_MAX + 1];

		if (d > 180.0)
			d -= 360.0;
		else if (d < -180.0)
			d += 360.0;
		if (fabs(d) <= a->tol)
			return 1;
		tmp[numfmt_fixed(tmp, h, 1)] = '\0';
		snprintf(got, n, "%s", tmp);
		return 0;
	}
	default: v = view->root; break;
	}
	if (v == NULL) {
		if (have == a->ival)
			return 1;
		snprintf(got, n, "%s", trace_value_name(a->kind, have));
		return 0;
	}
	for (int i = 0; i < 3; i++)
		d2 += (v[i] - a->v[i]) * (v[i] - a->v[i]);
	if (sqrt(d2) <= a->tol)
		return 1;
	format_vec(got, n, v, sqrt(d2));
	return 0;
}

static void
check_frame(struct replay *r, long k, const struct ctl_pose *pose,
    const struct ctl_view *view)
{
	const struct trace *tr = r->tr;

	for (size_t i = 0; i < tr->nexpect; i++) {
		const struct trace_expect *e = &tr->expect[i];

		if (k < r->span[i][0] || k > r->span[i][1])
			continue;
		for (int j = e->first; j < e->first + e->n; j++) {
			struct replay_result *res = &r->res[j];
			char got[sizeof(res->got)];

			res->checked++;
			if (assert_holds(&tr->assert[j], res->joint, pose, view, got,
			    sizeof(got)) || res->failed)
				continue;
			res->failed = 1;
			res->t = replay_time(r, k);
			memcpy(res->got, got, sizeof(got));
		}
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

void
replay_summary(const struct replay *r, int *passed, int *failed)
{
	*passed = *failed = 0;
	for (size_t i = 0; i < r->tr->nassert; i++) {
		/* one never checked (a replay stopped early) is not a pass */
		if (r->res[i].failed || r->res[i].checked == 0)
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
	r->res = NULL;
	r->span = NULL;
}
