/* SPDX-License-Identifier: MIT */
/* bench_replay.c - headless replay throughput on the long trace (make bench): frames per
 * second with --output none (parse + core) and while formatting every joint as JSON Lines
 * through json_out, replay --headless's path (written to /dev/null, unbuffered by stdio as
 * its standard output is).  The model load (BVH files) is outside the timed part; parsing
 * the trace is inside it.  Times are the process's CPU time (CLOCK_PROCESS_CPUTIME_ID), so
 * other load on a shared machine does not count; the best of REPS runs is reported, and
 * the parse alone is shown beside it.
 *   usage: bench_replay [TRACE]            (default $GLOVEPUP_BENCH_TRACE, set by tests/bench/run)
 *          bench_replay --modes            "none" and "json"
 *          bench_replay --count N MODE     N frames, replaying the trace again as needed */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cmd/run.h"
#include "output/json.h"

#define REPS 5

static double
now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

/* One timed replay: parse the trace, then run every frame; json = format all joints. */
static int
once(struct run *r, const char *path, int json, FILE *sink, double *secs, long *frames,
    double *parse)
{
	static struct json_out out;
	static struct json_sel sel;
	struct gp_error err;
	struct trace tr;
	double t0 = now();

	if (trace_load(path, &tr, &err) != 0)
		return -1;
	*parse = now() - t0;
	trace_free(&r->tr);
	r->tr = tr;
	replay_free(&r->rp);
	ctl_state_reset(r->model, r->state);
	if (replay_init(&r->rp, &r->tr, ctl_model_skel(r->model), &r->cfg, 0, &err) != 0)
		return -1;
	json_select(ctl_model_skel(r->model), "all", &sel, &err);
	json_out_init(&out, sink);
	while (run_frame(r))
		if (json && json_out_frame(&out, run_time(r), &r->view, &r->pose, &sel) != 0)
			return -1;
	if (json_out_flush(&out) != 0)
		return -1;
	*secs = now() - t0;
	*frames = r->rp.nframes;
	return 0;
}

/* --count N MODE: N frames for callgrind, the trace parsed once outside the count. */
static int
count_frames(struct run *r, long n, int json)
{
	int rc;
	static struct json_out out;
	static struct json_sel sel;
	struct gp_error err;
	FILE *sink = fopen("/dev/null", "w");

	if (sink == NULL)
		return 1;
	setvbuf(sink, NULL, _IONBF, 0);
	json_select(ctl_model_skel(r->model), "all", &sel, &err);
	json_out_init(&out, sink);
	for (long i = 0; i < n; i++) {
		if (!run_frame(r)) {
			replay_free(&r->rp);
			ctl_state_reset(r->model, r->state);
			if (replay_init(&r->rp, &r->tr, ctl_model_skel(r->model), &r->cfg, 0,
			    &err) != 0 || !run_frame(r))
				return 1;
		}
		if (json && json_out_frame(&out, run_time(r), &r->view, &r->pose, &sel) != 0)
			return 1;
	}
	rc = json_out_flush(&out);
	fclose(sink);
	return rc != 0;
}

static int
table(struct run *r, const char *path)
{
	FILE *sink = fopen("/dev/null", "w");

	if (sink == NULL)
		return 1;
	setvbuf(sink, NULL, _IONBF, 0); /* as replay --headless has standard output */
	for (int json = 0; json < 2; json++) {
		double best = 1e300, s, p, bp = 1e300;
		long frames = 0;

		for (int i = 0; i < REPS; i++) {
			if (once(r, path, json, sink, &s, &frames, &p) != 0) {
				fprintf(stderr, "bench_replay: replay failed\n");
				return 1;
			}
			if (s < best)
				best = s;
			if (p < bp)
				bp = p;
		}
		/* issue 18, target 4: --joints all at least 300k frames/s in-process; the
		 * core alone had its old 300k */
		long want = 300000;

		printf("replay %-20s %ld frames in %.4f s (parse %.4f s): %.0f frames/s "
		    "(target >= %ld)\n", json ? "--joints all (json)" : "--output none", frames,
		    best, bp, frames / best, want);
		/* a wall-clock figure: tests/bench/run reports it, never failing */
		printf("wall replay.%s %.0f >= %ld frames/s\n", json ? "joints_all" :
		    "inprocess.none", frames / best, want);
	}
	fclose(sink);
	return 0;
}

int
main(int argc, char **argv)
{
	static struct run r;
	struct gp_error err;
	const char *path = getenv("GLOVEPUP_BENCH_TRACE");
	char msg[600];
	int rc;

	if (argc == 2 && strcmp(argv[1], "--modes") == 0) {
		printf("none\njson\n");
		return 0;
	}
	if (argc == 2)
		path = argv[1];
	if (argc == 4 && strcmp(argv[1], "--count") != 0)
		argc = 0;
	if ((argc != 1 && argc != 2 && argc != 4) || path == NULL || path[0] == '\0') {
		fprintf(stderr, "usage: bench_replay [TRACE] | --modes | --count N none|json\n"
		    "(the trace defaults to $GLOVEPUP_BENCH_TRACE)\n");
		return 2;
	}
	if (run_open(&r, path, NULL, 0, 0, &err) != 0) {
		gp_error_format(&err, msg, sizeof(msg));
		fprintf(stderr, "bench_replay: %s\n", msg);
		return 1;
	}
	if (argc == 4)
		rc = count_frames(&r, atol(argv[2]), strcmp(argv[3], "json") == 0);
	else
		rc = table(&r, path);
	run_close(&r);
	return rc;
}
