/* SPDX-License-Identifier: MIT */
/* stream.c - opening, feeding and closing the --vmc and --osc streams. */
#include "output/stream.h"

#include <string.h>

int
out_stream_open(struct out_stream *s, const struct stream_opts *opts,
    const struct skel *sk, int calibrated, struct gp_error *err)
{
	int rc = GP_OK;

	memset(s, 0, sizeof(*s));
	s->calibrated = calibrated;
	if (opts->vmc != NULL)
		rc = osc_vmc_open(&s->vmc, opts->vmc, opts->vmc_bundle, sk, err);
	if (rc == GP_OK && opts->osc != NULL)
		rc = osc_raw_open(&s->raw, opts->osc, err);
	if (rc != GP_OK)
		out_stream_close(s);
	return rc;
}

void
out_stream_frame(struct out_stream *s, double t, const struct glove_sample *const glove[2],
    const struct ctl_pose *pose, const struct ctl_view *view)
{
	if (s->vmc != NULL)
		osc_vmc_send(s->vmc, pose, view, t, s->calibrated);
	if (s->raw != NULL)
		osc_raw_send(s->raw, glove, view);
}

void
out_stream_close(struct out_stream *s)
{
	osc_vmc_close(s->vmc);
	osc_raw_close(s->raw);
	s->vmc = NULL;
	s->raw = NULL;
}

int
out_stream_active(const struct out_stream *s)
{
	return s->vmc != NULL || s->raw != NULL;
}
