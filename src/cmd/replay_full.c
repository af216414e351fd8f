/* SPDX-License-Identifier: MIT */
/* replay_full.c - the parts of `glovepup replay` beyond JSON Lines: the trace played in
 * the TUI (src/tui/session.c) and the --vmc/--osc streams (liblo) of a headless replay,
 * paced when asked.  replay.c parses and decides; see replay.h. */
#include <getopt.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "cmd/cmd.h"
#include "cmd/replay.h"
#include "tui/session.h"

int
replay_tui(int argc, char **argv)
{
	struct session_args a = { .cmd = "replay", .source = SESSION_TRACE };
	int done, rc = cmd_session_parse(&a, argc, argv, 1, replay_usage, &done);

	if (rc != 0 || done)
		return rc;
	if (optind + 1 != argc) {
		if (cmd_operand_hint(argv[0], argc, argv, optind))
			return EXIT_USAGE;
		return cmd_usage_error(argv[0], "%s", optind == argc ? "a trace file is needed" :
		    "one trace at a time");
	}
	a.trace = argv[optind];
	return session_run(&a);
}

struct streams {
	const struct replay_opts *o;
	struct out_stream st;
	double rate;            /* frames per second sent; 0: unpaced */
	struct timespec t0;     /* when the first frame was due */
	long k;                 /* frames sent */
};

/* Wait until frame k of a stream paced at rate frames per second (wall clock since t0). */
static void
pace(const struct timespec *t0, long k, double rate)
{
	double at = (double)k / rate;
	struct timespec ts = *t0;

	ts.tv_sec += (time_t)at;
	ts.tv_nsec += (long)((at - (double)(time_t)at) * 1e9);
	if (ts.tv_nsec >= 1000000000L) {
		ts.tv_sec++;
		ts.tv_nsec -= 1000000000L;
	}
	while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) != 0)
		;
}

static int
streams_open(void *ctx, const struct run *r, struct gp_error *err)
{
	struct streams *s = ctx;
	int rc = out_stream_open(&s->st, &s->o->stream, ctl_model_skel(r->model),
	    strcmp(r->cfg.source, "built-in defaults") != 0 && r->cfg.source[0] != '\0', err);

	s->rate = s->o->stream_rate < 0 ? r->rp.rate : s->o->stream_rate;
	clock_gettime(CLOCK_MONOTONIC, &s->t0);
	return rc;
}

static void
streams_frame(void *ctx, const struct run *r)
{
	struct streams *s = ctx;

	if (!out_stream_active(&s->st))
		return;
	if (s->rate > 0)
		pace(&s->t0, s->k, s->rate);
	out_stream_frame(&s->st, run_time(r), r->rp.glove, &r->pose, &r->view);
	s->k++;
}

static void
streams_close(void *ctx)
{
	struct streams *s = ctx;

	out_stream_close(&s->st);
}

int
replay_streams(const char *argv0, const struct replay_opts *o)
{
	struct streams s = { .o = o };
	struct replay_send send = { streams_open, streams_frame, streams_close, &s };

	return replay_headless(argv0, o, &send);
}
