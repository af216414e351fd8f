/* SPDX-License-Identifier: MIT */
/* stream.h - the live streams a session can send every control step: VMC to avatar
 * apps (--vmc) and the raw glove and state stream (--osc).  One object so that the TUI
 * and headless replay wire them the same way. */
#ifndef GP_STREAM_H
#define GP_STREAM_H

#include "core/format/config.h"
#include "core/step/ctl.h"
#include "core/base/err.h"
#include "output/osc.h"

struct stream_opts {
	const char *vmc;        /* HOST:PORT, or NULL for no VMC stream */
	int vmc_bundle;         /* 1: one OSC bundle per frame (default); 0: separate messages */
	const char *osc;        /* HOST:PORT, or NULL for no raw stream */
};

struct out_stream {
	struct osc_vmc *vmc;
	struct osc_raw *raw;
	int calibrated;         /* VMC calibration state to report */
};

/* Open what opts asks for.  calibrated: the configuration came from a file (the
 * calibration is the user's), reported as VMC calibration state 3, else 0. */
int out_stream_open(struct out_stream *s, const struct stream_opts *opts,
    const struct skel *sk, int calibrated, struct gp_error *err);
/* Send one frame to every open stream; never blocks, allocates nothing. */
void out_stream_frame(struct out_stream *s, double t, const struct glove_sample *const glove[2],
    const struct ctl_pose *pose, const struct ctl_view *view);
void out_stream_close(struct out_stream *s);
/* Whether any stream is open. */
int out_stream_active(const struct out_stream *s);

/* Parse the shared command-line options; returns 1 when opt was one of them (consuming
 * arg), 0 when not, -1 on a bad value (message in *err).  Option ids are the STREAM_OPT_*
 * values below, for getopt_long tables. */
enum { STREAM_OPT_VMC = 0x1000, STREAM_OPT_VMC_NO_BUNDLE, STREAM_OPT_OSC };
int stream_opt(struct stream_opts *o, int opt, const char *arg, struct gp_error *err);

#endif
