/* SPDX-License-Identifier: MIT */
/* bench_step.c - the whole control step (ctl_step) on the project's character, postures
 * and clips, in three scripted sessions that stay in one control family each:
 *   position  left hand still in leg mode, right hand in sync mode circling: IK on an arm,
 *             the opposite leg and the planted leg, finger curl, FK of every node;
 *   waist     both hands circling together inside the thresholds: posture blend of five
 *             key postures, pelvis limited by the planted feet, leg IK;
 *   walk      the walk repeating, the right hand waving over it by arm IK;
 * and one recorded session:
 *   long      the long trace (traces/long-session.trace, $GLOVEPUP_BENCH_TRACE): its
 *             real mix of every family, its configuration applied.  Its glove inputs per
 *             frame (sample and hold, as replay feeds them) are gathered before the
 *             count, so a frame is ctl_step alone; past the trace's end the state resets
 *             and it starts over.
 *
 *   bench_step                 time each session, per frame: median and p99 in ns
 *   bench_step --modes         list the sessions (for tests/bench/run's callgrind count)
 *   bench_step --count N MODE  run N frames of MODE silently */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cmd/run.h"
#include "core/format/config.h"
#include "core/step/ctl.h"
#include "core/base/paths.h"

#define DT (1.0 / 60.0)
#define WARM 120
#define TIMED 20000

enum mode { M_POSITION, M_WAIST, M_WALK, M_LONG, M_COUNT };
static const char *const mode_name[M_COUNT] = {"position", "waist", "walk", "long"};

/* One frame of the long trace as replay feeds ctl_step: the held samples (present[h] 0
 * before a hand's first) and dt. */
struct rec_frame {
	struct glove_sample g[2];
	int present[2];
	double dt;
};

/* Circles without trigonometry in the timed loop (callgrind counts the whole program):
 * (c, s) = (cos wt, sin wt) advanced by one rotation per frame. */
struct rot {
	double c, s, dc, ds;
};

struct sess {
	struct gp_config cfg;
	struct ctl_model *m;
	struct ctl_state *s;
	struct ctl_pose pose;
	struct ctl_view v;
	struct glove_sample g[2];
	float centre[2][3];
	long frame;
	int mode;
	struct rot r2, r3;
	/* M_LONG: the trace's run (model, configuration, state) and its frames */
	struct run run;
	struct rec_frame *rec;
	long nrec;
};

static void
rot_init(struct rot *r, double w)
{
	r->c = 1.0;
	r->s = 0.0;
	r->dc = cos(w * DT);
	r->ds = sin(w * DT);
}

static void
rot_step(struct rot *r)
{
	double c = r->c * r->dc - r->s * r->ds;

	r->s = r->s * r->dc + r->c * r->ds;
	r->c = c;
}

/* The glove input of frame f for a session. */
static void
script(struct sess *x, long f)
{
	double t = (double)f * DT;
	float c, s;

	rot_step(&x->r2);
	rot_step(&x->r3);
	c = (float)x->r2.c;
	s = (float)x->r2.s;

	for (int h = 0; h < 2; h++) {
		x->g[h].t = t;
		memcpy(x->g[h].pos, x->centre[h], sizeof(x->g[h].pos));
		memset(x->g[h].bend, 0, sizeof(x->g[h].bend));
	}
	if (x->mode == M_POSITION) {
		x->g[1].bend[FINGER_THUMB] = 0.9f;
		x->g[1].pos[0] += 0.08f * c;
		x->g[1].pos[1] += 0.08f * s;
		x->g[0].bend[FINGER_MIDDLE] = 0.5f + 0.4f * s;
	} else if (x->mode == M_WAIST) {
		/* both hands on one circle at 0.15 m/s, the waist point inside every
		 * threshold (|x| <= 0.11 m, 0 <= z <= 0.23 m) */
		float c3 = (float)x->r3.c, s3 = (float)x->r3.s;

		for (int h = 0; h < 2; h++) {
			x->g[h].pos[0] += 0.05f * s3;
			x->g[h].pos[2] += 0.05f * (1.0f - c3);
		}
	} else {
		float push = t < 0.6 ? (float)t * 0.25f : 0.15f;

		for (int h = 0; h < 2; h++)
			x->g[h].pos[2] += push;
		x->g[1].bend[FINGER_INDEX] = t > 1.0 ? 0.9f : 0.0f;
		x->g[1].pos[1] += 0.1f + 0.05f * s;
		x->g[1].pos[0] += 0.05f * c;
	}
}

static void
frame(struct sess *x)
{
	const struct glove_sample *g[2] = {&x->g[0], &x->g[1]};

	if (x->mode == M_LONG) {
		const struct rec_frame *f;

		if (x->frame >= x->nrec) {
			x->frame = 0;
			ctl_state_reset(x->m, x->s);
		}
		f = &x->rec[x->frame++];
		g[0] = f->present[0] ? &f->g[0] : NULL;
		g[1] = f->present[1] ? &f->g[1] : NULL;
		ctl_step(x->m, x->s, g, f->dt, &x->pose, &x->v);
		return;
	}
	script(x, ++x->frame);
	ctl_step(x->m, x->s, g, DT, &x->pose, &x->v);
}

/* replay's step, gathering what it feeds instead of stepping */
static void
gather(void *ctx, const struct glove_sample *const glove[2], double dt, struct ctl_pose *pose,
    struct ctl_view *view)
{
	struct sess *x = ctx;
	struct rec_frame *f = &x->rec[x->nrec++];

	(void)pose;
	(void)view;
	memset(f, 0, sizeof(*f));
	for (int h = 0; h < 2; h++) {
		f->present[h] = glove[h] != NULL;
		if (glove[h] != NULL)
			f->g[h] = *glove[h];
	}
	f->dt = dt;
}

/* M_LONG: the trace loaded as replay loads it, its frames' inputs gathered. */
static int
long_open(struct sess *x)
{
	const char *path = getenv("GLOVEPUP_BENCH_TRACE");
	struct gp_error err;
	char buf[600];

	if (path == NULL || path[0] == '\0')
		path = "traces/long-session.trace";
	if (run_open(&x->run, path, NULL, 0, 0, &err) != 0) {
		gp_error_format(&err, buf, sizeof(buf));
		fprintf(stderr, "bench_step: %s\n", buf);
		return -1;
	}
	x->rec = calloc((size_t)x->run.rp.nframes + 1, sizeof(*x->rec));
	if (x->rec == NULL)
		return -1;
	while (x->nrec < x->run.rp.nframes &&
	    replay_frame(&x->run.rp, gather, x, &x->pose, &x->v))
		;
	if (x->nrec == 0) {
		fprintf(stderr, "bench_step: %s: no frames\n", path);
		return -1;
	}
	x->m = x->run.model;
	x->s = x->run.state;
	ctl_state_reset(x->m, x->s);
	x->frame = 0;
	return 0;
}

static int
sess_open(struct sess *x, int mode)
{
	char dir[1024];
	struct gp_error err;

	memset(x, 0, sizeof(*x));
	x->mode = mode;
	if (mode == M_LONG) {
		if (long_open(x) != 0)
			return -1;
		for (int i = 0; i < WARM; i++)
			frame(x);
		return 0;
	}
	rot_init(&x->r2, 2.0);
	rot_init(&x->r3, 3.0);
	config_defaults(&x->cfg);
	if (gp_datadir(dir, sizeof(dir)) != 0)
		snprintf(dir, sizeof(dir), "data");
	if (ctl_model_load(&x->m, &x->cfg, dir, &err) != GP_OK) {
		char buf[600];

		gp_error_format(&err, buf, sizeof(buf));
		fprintf(stderr, "bench_step: %s\n", buf);
		return -1;
	}
	x->s = ctl_state_new(x->m);
	if (x->s == NULL)
		return -1;
	for (int h = 0; h < 2; h++) {
		x->g[h].side = h;
		x->g[h].flags = GLOVE_TRACKED;
		for (int a = 0; a < 3; a++)
			x->centre[h][a] = 0.5f * (x->cfg.workspace[h].min[a] +
			    x->cfg.workspace[h].max[a]);
	}
	for (int i = 0; i < WARM; i++)
		frame(x);
	return 0;
}

static void
sess_close(struct sess *x)
{
	if (x->mode == M_LONG) {
		free(x->rec);
		run_close(&x->run);  /* its model and state */
		return;
	}
	ctl_state_free(x->s);
	ctl_model_free(x->m);
}

static int
cmp_u64(const void *a, const void *b)
{
	uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;

	return x < y ? -1 : x > y;
}

static uint64_t
now_ns(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

static int
time_mode(int mode, uint64_t *ns)
{
	static struct sess x;
	int fam[3] = {0, 0, 0};

	if (sess_open(&x, mode) != 0)
		return -1;
	for (int i = 0; i < TIMED; i++) {
		uint64_t t0 = now_ns();

		frame(&x);
		ns[i] = now_ns() - t0;
		fam[x.v.family]++;
	}
	qsort(ns, TIMED, sizeof(ns[0]), cmp_u64);
	printf("  %-9s %7.0f %7.0f   %5.1f%% position %5.1f%% waist %5.1f%% motion\n",
	    mode_name[mode], (double)ns[TIMED / 2], (double)ns[TIMED * 99 / 100],
	    100.0 * fam[0] / TIMED, 100.0 * fam[1] / TIMED, 100.0 * fam[2] / TIMED);
	sess_close(&x);
	return 0;
}

int
main(int argc, char **argv)
{
	static uint64_t ns[TIMED];

	if (argc == 2 && strcmp(argv[1], "--modes") == 0) {
		for (int i = 0; i < M_COUNT; i++)
			puts(mode_name[i]);
		return 0;
	}
	if (argc == 4 && strcmp(argv[1], "--count") == 0) {
		static struct sess x;
		long n = strtol(argv[2], NULL, 10);
		int mode = -1;

		for (int i = 0; i < M_COUNT; i++)
			if (strcmp(argv[3], mode_name[i]) == 0)
				mode = i;
		if (mode < 0 || n < 0 || sess_open(&x, mode) != 0)
			return 2;
		for (long i = 0; i < n; i++)
			frame(&x);
		sess_close(&x);
		return 0;
	}
	if (argc != 1) {
		fprintf(stderr, "usage: bench_step [--modes | --count N MODE]\n");
		return 2;
	}
	printf("ctl_step per frame, %d frames after %d warm-up (ns; wall clock, noisy)\n",
	    TIMED, WARM);
	printf("  %-9s %7s %7s   families seen\n", "session", "median", "p99");
	for (int i = 0; i < M_COUNT; i++)
		if (time_mode(i, ns) != 0)
			return 1;
	return 0;
}
