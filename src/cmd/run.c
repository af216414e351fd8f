/* SPDX-License-Identifier: MIT */
/* run.c - setting up a headless replay (see run.h): the order of the loads is the order
 * of the errors a user sees, trace first, so a malformed trace is reported as such even
 * when the character data is missing. */
#include "cmd/run.h"

#include <stdio.h>
#include <string.h>

#include "core/model/bake.h"
#include "input/p5_trace.h"

static void
step_ctl(void *ctx, const struct glove_sample *const glove[2], double dt,
    struct ctl_pose *pose, struct ctl_view *view)
{
	struct run *r = ctx;

	ctl_step(r->model, r->state, glove, dt, pose, view);
}

const char run_config_defaults[] = "(built-in defaults)";

static int
load_config(struct run *r, const char *config_path, struct gp_error *err)
{
	char path[CFG_PATH_MAX];
	int rc;

	if (config_path == run_config_defaults) {
		gp_error_clear(err);
		config_defaults(&r->cfg);
		return trace_apply_config(&r->tr, &r->cfg, err);
	}
	rc = config_resolve(&r->cfg, config_path, path, sizeof(path), err);

	return rc != 0 ? rc : trace_apply_config(&r->tr, &r->cfg, err);
}

static int
load_model(struct run *r, struct gp_error *err)
{
	if (ctl_model_load_default(&r->model, &r->cfg, &gp_baked, err) != 0)
		return err != NULL && err->code != 0 ? err->code : GP_EIO;
	if (ctl_model_warning(r->model)[0] != '\0')
		fprintf(stderr, "glovepup: warning: %s\n", ctl_model_warning(r->model));
	r->state = ctl_state_new(r->model);
	if (r->state == NULL)
		return gp_error_set(err, GP_ENOMEM, NULL, 0, 0, "out of memory");
	return 0;
}

/* The raw lines go through the pipeline with the configuration's filter.* keys, the
 * trace's @config lines applied, as the live driver would have run them. */
static int
decode_raw(struct run *r, struct gp_error *err)
{
	struct p5_options o;

	p5_options_default(&o, &r->cfg);
	return p5_trace_decode(&r->tr, &o.pipe, err);
}

int
run_open(struct run *r, const char *path, const char *config_path, int check, int raw,
    struct gp_error *err)
{
	int rc;

	memset(r, 0, sizeof(*r));
	rc = trace_load(path, &r->tr, err);
	if (rc == 0)
		rc = load_config(r, config_path, err);
	if (rc == 0 && raw == P5_RAW_DECODE)
		rc = decode_raw(r, err);
	if (rc == 0)
		rc = load_model(r, err);
	if (rc == 0)
		rc = replay_init(&r->rp, &r->tr, ctl_model_skel(r->model), &r->cfg, check, err);
	if (rc != 0)
		run_close(r);
	return rc;
}

int
run_frame(struct run *r)
{
	return replay_frame(&r->rp, step_ctl, r, &r->pose, &r->view);
}

double
run_time(const struct run *r)
{
	return replay_time(&r->rp, r->rp.frame);
}

void
run_close(struct run *r)
{
	replay_free(&r->rp);
	if (r->state != NULL)
		ctl_state_free(r->state);
	if (r->model != NULL)
		ctl_model_free(r->model);
	trace_free(&r->tr);
	r->state = NULL;
	r->model = NULL;
}
