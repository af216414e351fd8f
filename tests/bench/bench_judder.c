/* SPDX-License-Identifier: MIT */
/* bench_judder.c - judder: the head's acceleration peak on the review's 60 Hz judder
 * traces ($SHARED/docs/review-2026-12-25/traces/judder-60hz-*.trace, SHARED defaulting to
 * ../shared; a SKIP without them), through the two clocks of
 * docs/clock.md:
 *   fixed  recorded time, as replay --headless, test and export step: frames at
 *          k / replay.rate, each hand's latest sample held (src/core/step/replay.c);
 *   live   the terminal's live clock (src/core/step/liveclock.c): a step on each sample's
 *          arrival, with the jitter taken out of the step times.
 * Then the same hand path with its sample times jittered by up to +-2 ms (uniform, a fixed
 * seed per run, twenty runs: the worst is kept), as a real glove's reports arrive: the
 * positions are the path's at the nominal 60 Hz times, the times are not.
 *
 * Acceleration: the second difference of the head's position over the step times,
 * |2 ((p2 - p1) / (t2 - t1) - (p1 - p0) / (t1 - t0)) / (t2 - t0)|; the peak over the run.
 * Target (issue 25): live, jittered input at most 1.5 times the peak of perfectly timed
 * input.  All deterministic, so the figures are targets, not wall-clock lines.
 *   bench_judder [ON_FRAME_TRACE ROUNDED_TRACE] */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/model/bake.h"
#include "core/format/config.h"
#include "core/step/ctl.h"
#include "core/step/liveclock.h"
#include "core/step/replay.h"
#include "core/model/skel.h"
#include "core/format/trace.h"

struct run {
	const struct ctl_model *m;
	struct ctl_state *st;
	int head;
	double *t;
	float (*p)[3];
	long n, cap;
};

static void
keep(struct run *r, double t, const struct ctl_pose *pose)
{
	if (r->n == r->cap) {
		r->cap = r->cap ? 2 * r->cap : 1024;
		r->t = realloc(r->t, (size_t)r->cap * sizeof(*r->t));
		r->p = realloc(r->p, (size_t)r->cap * sizeof(*r->p));
		if (r->t == NULL || r->p == NULL)
			exit(1);
	}
	r->t[r->n] = t;
	memcpy(r->p[r->n], pose->wpos[r->head], sizeof(r->p[0]));
	r->n++;
}

static double
peak(const struct run *r)
{
	double worst = 0.0;

	for (long k = 1; k + 1 < r->n; k++) {
		double d1 = r->t[k] - r->t[k - 1], d2 = r->t[k + 1] - r->t[k], a2 = 0.0;

		if (d1 < 1e-6 || d2 < 1e-6)
			continue;
		for (int i = 0; i < 3; i++) {
			double a = 2.0 * ((r->p[k + 1][i] - r->p[k][i]) / d2 -
			    (r->p[k][i] - r->p[k - 1][i]) / d1) / (d1 + d2);

			a2 += a * a;
		}
		if (sqrt(a2) > worst)
			worst = sqrt(a2);
	}
	return worst;
}

static struct ctl_pose pose;
static struct ctl_view view;

static void
fixed_step(void *ctx, const struct glove_sample *const glove[2], double dt,
    struct ctl_pose *p, struct ctl_view *v)
{
	struct run *r = ctx;

	ctl_step(r->m, r->st, glove, dt, p, v);
}

static double
run_fixed(struct run *r, const struct trace *tr, const struct gp_config *cfg)
{
	struct replay rp;
	struct gp_error e;

	r->n = 0;
	ctl_state_reset(r->m, r->st);
	if (replay_init(&rp, tr, ctl_model_skel(r->m), cfg, 0, &e) != 0) {
		fprintf(stderr, "bench_judder: %s\n", e.msg);
		exit(1);
	}
	while (replay_frame(&rp, fixed_step, r, &pose, &view))
		keep(r, replay_time(&rp, rp.frame), &pose);
	replay_free(&rp);
	return peak(r);
}

static void
live_step(struct run *r, struct lclock *c, struct glove_sample held[2], int have[2])
{
	const struct glove_sample *g[2];
	unsigned sides = c->held;
	double at, dt = lclock_step(c, &at);

	for (int i = 0; i < 2; i++) {
		if (sides & (1u << i))
			held[i].t = at;
		g[i] = have[i] ? &held[i] : NULL;
	}
	ctl_step(r->m, r->st, g, dt, &pose, &view);
	keep(r, at, &pose);
}

/* The records of tr arrive at their times (t[i] when t is not NULL), in file order. */
static double
run_live(struct run *r, const struct trace *tr, const double *t)
{
	struct glove_sample held[2];
	struct lclock c;
	int have[2] = { 0, 0 };

	r->n = 0;
	ctl_state_reset(r->m, r->st);
	lclock_init(&c, 0.0, 1.0 / 60.0);
	for (size_t i = 0; i < tr->nrec; i++) {
		struct glove_sample s = tr->rec[i].s;
		int side = s.side == GLOVE_R;

		if (t != NULL)
			s.t = t[i];
		if (lclock_arrive(&c, side, s.t)) {
			live_step(r, &c, held, have);
			lclock_arrive(&c, side, s.t);
		}
		held[side] = s;
		have[side] = 1;
		/* the last record of an arrival (the next has another time): one poll's end */
		if (i + 1 == tr->nrec || (t != NULL ? t[i + 1] : tr->rec[i + 1].s.t) != s.t)
			live_step(r, &c, held, have);
	}
	return peak(r);
}

/* Sample times jittered by up to +-2 ms, the same for the records of one time. */
static void
jitter(const struct trace *tr, unsigned long seed, double *t)
{
	unsigned long x = seed;
	double j = 0.0;

	for (size_t i = 0; i < tr->nrec; i++) {
		if (i == 0 || tr->rec[i].s.t != tr->rec[i - 1].s.t) {
			x = x * 6364136223846793005ul + 1442695040888963407ul;
			j = ((double)(x >> 11) / 9007199254740992.0 * 2.0 - 1.0) * 0.002;
		}
		t[i] = tr->rec[i].s.t + j;
		if (t[i] < 0.0)
			t[i] = 0.0;
	}
}

static int
load(const char *path, struct trace *tr, struct gp_config *cfg)
{
	struct gp_error e;

	config_defaults(cfg);
	if (trace_load(path, tr, &e) != 0 || trace_apply_config(tr, cfg, &e) != 0) {
		fprintf(stderr, "bench_judder: %s: %s\n", path, e.msg);
		return -1;
	}
	return 0;
}

int
main(int argc, char **argv)
{
	static struct gp_config cfg, tcfg;
	struct trace on, rounded, jt;
	struct ctl_model *m;
	struct gp_error e;
	struct run r;
	char p1[1200], p2[1200];
	double *t, perfect_fixed, perfect_live, worst_fixed = 0, worst_live = 0;
	double rounded_fixed, rounded_live;

	if (argc == 2 && strcmp(argv[1], "--modes") == 0)
		return 0;  /* nothing to count with callgrind */
	if (argc == 3) {
		snprintf(p1, sizeof(p1), "%s", argv[1]);
		snprintf(p2, sizeof(p2), "%s", argv[2]);
	} else {
		const char *sh = getenv("SHARED");

		if (sh == NULL || *sh == '\0')
			sh = "../shared";
		snprintf(p1, sizeof(p1), "%s/docs/review-2026-12-25/traces/"
		    "judder-60hz-on-frame-times.trace", sh);
		snprintf(p2, sizeof(p2), "%s/docs/review-2026-12-25/traces/"
		    "judder-60hz-rounded-times.trace", sh);
	}
	if (access(p1, R_OK) != 0 || access(p2, R_OK) != 0) {
		printf("  judder: SKIP (no %s: set SHARED to the shared directory)\n", p1);
		printf("target judder.live_jitter - <= 1.5 times perfect\n");
		return 0;
	}
	config_defaults(&cfg);
	/* the program's own character: the built-in one, or $GLOVEPUP_DATADIR's */
	if (ctl_model_load_default(&m, &cfg, &gp_baked, &e) != GP_OK) {
		fprintf(stderr, "bench_judder: cannot load the character: %s\n", e.msg);
		return 1;
	}
	if (load(p1, &on, &tcfg) != 0 || load(p2, &rounded, &tcfg) != 0)
		return 1;
	memset(&r, 0, sizeof(r));
	r.m = m;
	r.st = ctl_state_new(m);
	r.head = skel_find(ctl_model_skel(m), "Head");
	if (r.st == NULL || r.head < 0) {
		fprintf(stderr, "bench_judder: no state or no Head joint\n");
		return 1;
	}
	perfect_fixed = run_fixed(&r, &on, &cfg);
	perfect_live = run_live(&r, &on, NULL);
	rounded_fixed = run_fixed(&r, &rounded, &cfg);
	rounded_live = run_live(&r, &rounded, NULL);
	if ((t = malloc(on.nrec * sizeof(*t))) == NULL)
		return 1;
	jt = on;
	jt.rec = malloc(on.nrec * sizeof(*jt.rec));
	if (jt.rec == NULL)
		return 1;
	for (unsigned long seed = 1; seed <= 20; seed++) {
		double f, l;

		jitter(&on, seed, t);
		memcpy(jt.rec, on.rec, on.nrec * sizeof(*jt.rec));
		for (size_t i = 0; i < on.nrec; i++)
			jt.rec[i].s.t = t[i];
		f = run_fixed(&r, &jt, &cfg);
		l = run_live(&r, &on, t);
		if (f > worst_fixed)
			worst_fixed = f;
		if (l > worst_live)
			worst_live = l;
	}
	printf("  head acceleration peak, m/s^2        fixed 60 Hz     live\n");
	printf("  %-36s %9.1f %8.1f\n", "samples on the frame times", perfect_fixed, perfect_live);
	printf("  %-36s %9.1f %8.1f\n", "times rounded to 6 decimals", rounded_fixed, rounded_live);
	printf("  %-36s %9.1f %8.1f\n", "+-2 ms jitter (worst of 20 seeds)", worst_fixed, worst_live);
	printf("target judder.live_jitter %.2f <= 1.5 times perfect\n", worst_live / perfect_live);
	printf("target judder.live_rounded %.2f <= 1.5 times perfect\n", rounded_live / perfect_live);
	printf("  (fixed 60 Hz, for comparison: jitter %.2f, rounded %.2f times perfect)\n",
	    worst_fixed / perfect_fixed, rounded_fixed / perfect_fixed);
	free(jt.rec);
	free(t);
	free(r.t);
	free(r.p);
	trace_free(&on);
	trace_free(&rounded);
	ctl_state_free(r.st);
	ctl_model_free(m);
	return 0;
}
