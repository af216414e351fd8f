/* SPDX-License-Identifier: MIT */
/* session.c - option parsing, set-up and teardown shared by demo, replay, virtual and
 * live (see session.h).  Everything is loaded before the screen opens, so an error is
 * printed on a normal terminal with its file and line. */
#include <getopt.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/format/config.h"
#include "core/step/ctl.h"
#include "core/base/paths.h"
#include "core/model/bake.h"
#include "core/step/replay.h"
#include "core/format/trace.h"
#include "input/p5_side.h"
#include "input/factory.h"
#include "input/p5_source.h"
#include "input/p5_trace.h"
#include "input/trace_source.h"
#include "input/virtual.h"
#include "tui/session.h"
#include "tui/tui.h"

struct session {
	const struct session_args *a;
	struct gp_config cfg;
	struct ctl_model *model;
	struct ctl_state *state;
	struct glove_source tsrc, p5src;
	int tsrc_open, p5_open;
	struct virtual_glove *vg;
	struct out_stream stream;
	struct p5_remember remember;  /* sides learned by button press, saved to the config */
	FILE *log, *dump;
	double length;
};

/* argv[0] is "glovepup NAME" (src/main.c): the name alone */
static const char *
bare(const char *cmd)
{
	return strncmp(cmd, "glovepup ", 9) == 0 ? cmd + 9 : cmd;
}

static int fail(const char *cmd, int status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static int
fail(const char *cmd, int status, const char *fmt, ...)
{
	va_list ap;

	fprintf(stderr, "glovepup %s: ", bare(cmd));
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
	return status;
}

static int
fail_err(const char *cmd, const struct gp_error *e)
{
	char buf[GP_ERR_FILE_MAX + GP_ERR_MSG_MAX + 64];

	gp_error_format(e, buf, sizeof buf);
	fprintf(stderr, "glovepup %s: %s\n", bare(cmd), buf);
	return e->code == GP_ENOMEM ? 1 : 2;
}

static int
load_config(struct session *S, const struct trace *tr)
{
	char path[CFG_PATH_MAX];
	struct gp_error e;

	if (config_resolve(&S->cfg, S->a->config, path, sizeof path, &e) != 0)
		return fail_err(S->a->cmd, &e);
	if (tr != NULL && trace_apply_config(tr, &S->cfg, &e) != 0)
		return fail_err(S->a->cmd, &e);
	if (config_validate(&S->cfg, &e) != 0)
		return fail_err(S->a->cmd, &e);
	return 0;
}

/* Trace length as the headless replayer counts it: up to the last sample or expectation. */
static double
trace_length(const struct trace *tr)
{
	return tr->last_sample > tr->last_expect ? tr->last_sample : tr->last_expect;
}

/* Parse the trace and, when it holds raw P5 lines, decode them again through the
 * driver's whole pipeline with the configuration's filter keys, exactly as replay
 * --headless does (glovepup-trace(5), Raw device lines); then hand it to the source.
 * A configuration error has been printed when this returns GP_EINVAL without a message. */
static int
open_trace_source(struct session *S, struct gp_error *e)
{
	struct trace tr;
	int rc;

	gp_error_clear(e);
	if ((rc = trace_load(S->a->trace, &tr, e)) != 0)
		return rc;
	if (p5_trace_has_raw(&tr, GLOVE_L) || p5_trace_has_raw(&tr, GLOVE_R)) {
		struct p5_options o;

		if (load_config(S, &tr) != 0) {
			trace_free(&tr);
			return GP_EINVAL;
		}
		p5_options_default(&o, &S->cfg);
		if ((rc = p5_trace_decode(&tr, &o.pipe, e)) != 0) {
			trace_free(&tr);
			return rc;
		}
	}
	return trace_source_open_trace(&S->tsrc, &tr, 1.0, 0, e);
}

static int
open_trace(struct session *S)
{
	struct gp_error e;

	if (open_trace_source(S, &e) != 0)
		return e.msg[0] != '\0' ? fail_err(S->a->cmd, &e) : 2;
	S->tsrc_open = 1;
	S->length = trace_length(trace_source_trace(&S->tsrc));
	return 0;
}

static int
restart_trace(void *ctx, struct glove_source **src)
{
	struct session *S = ctx;
	struct gp_error e;

	if (S->tsrc_open)
		S->tsrc.close(&S->tsrc);
	S->tsrc_open = 0;
	if (open_trace_source(S, &e) != 0)
		return e.code != 0 ? e.code : GP_EINVAL;
	S->tsrc_open = 1;
	/* the source's clock starts at its first poll: make that t = 0, as in headless */
	*src = &S->tsrc;
	return 0;
}

/* `K` saved a calibration: the model takes it at once, and the VMC stream reports the
 * gloves as calibrated from now on. */
static void
recalibrate(void *ctx, const struct gp_config *cfg)
{
	struct session *S = ctx;

	ctl_model_recalibrate(S->model, cfg);
	S->stream.calibrated = 1;
}

static FILE *
open_out(const char *cmd, const char *path)
{
	FILE *f = fopen(path, "w");

	if (f == NULL)
		fail(cmd, 0, "cannot write %s", path);
	return f;
}

static void
stream_step(void *ctx, double t, const struct glove_sample *const glove[2],
    const struct ctl_pose *pose, const struct ctl_view *view)
{
	out_stream_frame(ctx, t, glove, pose, view);
}

static void
session_close(struct session *S)
{
	/* --log: what each P5 glove delivered, beside the loop's count of steps */
	for (int side = 0; S->p5_open && S->log != NULL && side < 2; side++) {
		struct p5_counts c;

		if (strcmp(S->p5src.kind, "p5") == 0 && p5_source_counts(&S->p5src, side, &c))
			fprintf(S->log, "%s: %s glove: %lu reports, %lu bad, %lu stalls\n",
			    bare(S->a->cmd), side == GLOVE_L ? "left" : "right", c.reports, c.bad,
			    c.stalls);
	}
	out_stream_close(&S->stream);
	if (S->p5_open)
		S->p5src.close(&S->p5src);
	if (S->tsrc_open)
		S->tsrc.close(&S->tsrc);
	virtual_free(S->vg);
	ctl_state_free(S->state);
	ctl_model_free(S->model);
	if (S->dump != NULL)
		fclose(S->dump);
	if (S->log != NULL)
		fclose(S->log);
}


static void
discard_sample(void *ctx, const struct glove_sample *s, const char *raw)
{
	(void)ctx, (void)s, (void)raw;
}

/* Open the P5 source and look for gloves once; 0 when at least one glove is there.  On
 * failure a->note says why, for the status line. */
static int
open_p5(struct session *S, struct session_args *a)
{
	static char note[160];
	struct p5_options opt;
	struct gp_error e;

	gp_error_clear(&e);
	p5_options_default(&opt, &S->cfg);
	/* a side learned by pressing A (left) or B (right) is saved as p5.left.path or
	 * p5.right.path in the configuration file, so the next session knows it */
	S->remember.config_path = S->a->config;
	opt.on_side = p5_remember_on_side;
	opt.on_side_ctx = &S->remember;
	if (p5_source_open_hid(&S->p5src, &opt, &e) != 0) {
		snprintf(note, sizeof note, "no P5 glove (%.100s): playing the demo", e.msg);
		a->note = note;
		return -1;
	}
	S->p5_open = 1;
	S->p5src.poll(&S->p5src, 0.0, discard_sample, NULL);
	if (p5_source_count(&S->p5src) > 0)
		return 0;
	S->p5src.close(&S->p5src);
	S->p5_open = 0;
	a->note = "no P5 glove found: playing the demo";
	return -1;
}

static int
choose_source(struct session *S, struct session_args *a, char *path, size_t n,
    struct glove_source **src)
{
	if (a->source == SESSION_P5) {
		if (load_config(S, NULL) != 0)
			return 2;
		if (open_p5(S, a) == 0) {
			*src = &S->p5src;
			return 0;
		}
		/* no glove: say so in the status line and play the demo instead */
		a->source = SESSION_TRACE;
		a->loop = 1;
		a->trace = NULL;
	}
	if (a->source == SESSION_DEVICE) {
		struct gp_error e;

		if (load_config(S, NULL) != 0)
			return 2;
		if (source_open(&S->p5src, a->source_spec, &S->cfg, 1.0, 0, &e) != 0)
			return fail(a->cmd, 2, "%s", e.msg);
		S->p5_open = 1;
		*src = &S->p5src;
		return 0;
	}
	if (a->source == SESSION_TRACE) {
		if (a->trace == NULL) {
			if (gp_data_path("demo.trace", path, n) != 0)
				return fail(a->cmd, 2, "no demo trace: %s is not there (set "
				    "GLOVEPUP_DATADIR to the directory holding character.bvh)", path);
			a->trace = path;
		}
		if (open_trace(S) != 0)
			return 2;
		*src = &S->tsrc;
	}
	return 0;
}

static const char *
base_name(const char *p)
{
	const char *s = strrchr(p, '/');

	return s != NULL ? s + 1 : p;
}

int
session_run(const struct session_args *args)
{
	struct session_args a = *args;
	struct session S;
	struct tui_opts o;
	struct glove_source *src = NULL;
	struct gp_error e;
	char why[160], path[CFG_PATH_MAX + 16];
	int rc;

	memset(&S, 0, sizeof S);
	memset(&o, 0, sizeof o);
	S.a = &a;
	if (!tui_can_run(why, sizeof why))
		return fail(a.cmd, 2, "%s", why);
	if (a.log != NULL && (S.log = open_out(a.cmd, a.log)) == NULL)
		return 2;
	if (a.dump != NULL && (S.dump = open_out(a.cmd, a.dump)) == NULL) {
		session_close(&S);
		return 2;
	}
	rc = choose_source(&S, &a, path, sizeof path, &src);
	if (rc == 0)
		rc = load_config(&S, S.tsrc_open ? trace_source_trace(&S.tsrc) : NULL);
	if (rc == 0 && ctl_model_load_default(&S.model, &S.cfg, &gp_baked, &e) != 0)
		rc = fail_err(a.cmd, &e);
	/* on standard error, once, before the screen comes up */
	if (rc == 0 && ctl_model_warning(S.model)[0] != '\0')
		fprintf(stderr, "glovepup %s: warning: %s\n", a.cmd, ctl_model_warning(S.model));
	if (rc == 0 && (S.state = ctl_state_new(S.model)) == NULL)
		rc = fail(a.cmd, 1, "%s", "out of memory");
	if (rc == 0 && out_stream_open(&S.stream, &a.stream, ctl_model_skel(S.model),
	    strcmp(S.cfg.source, "built-in defaults") != 0, &e) != 0)
		rc = fail(a.cmd, 2, "%s", e.msg);
	if (rc == 0 && a.source == SESSION_VIRTUAL) {
		if ((S.vg = virtual_new(&S.cfg)) == NULL)
			rc = fail(a.cmd, 1, "%s", "out of memory");
		else
			src = virtual_source(S.vg);
	}
	if (rc != 0) {
		session_close(&S);
		return rc;
	}
	o.cmd = a.cmd;
	o.kind = a.source == SESSION_VIRTUAL ? TUI_VIRTUAL : a.source == SESSION_P5 ||
	    a.source == SESSION_DEVICE ? TUI_LIVE : TUI_REPLAY;
	o.title = a.source == SESSION_VIRTUAL ? "virtual glove" : a.source == SESSION_P5 ?
	    "P5 gloves" : a.source == SESSION_DEVICE ? a.source_spec : base_name(a.trace);
	o.note = a.note;
	o.ascii = a.ascii, o.fps = a.fps, o.loop = a.loop, o.paused = a.paused;
	o.no_clock = a.no_clock;
	o.frames = a.frames;
	o.rate = S.cfg.replay_rate;
	o.length = S.length;
	o.log = S.log, o.dump = S.dump;
	o.vg = S.vg;
	o.tap = a.tap, o.tap_ctx = a.tap_ctx;
	o.config = a.config;
	o.restart = restart_trace, o.recalibrate = recalibrate, o.ctx = &S;
	if (out_stream_active(&S.stream))
		o.on_step = stream_step, o.step_ctx = &S.stream;
	rc = tui_run(&o, S.model, S.state, src);
	session_close(&S);
	return rc;
}
