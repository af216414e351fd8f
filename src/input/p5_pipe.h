/* SPDX-License-Identifier: MIT */
/* p5_pipe.h - the P5 per-glove pipeline shared by the live driver and trace replay:
 * report bytes -> decode -> unwrap -> triangulate -> reject outliers -> rigid fit ->
 * user frame -> 1-euro filters -> docs/design.md §2 sample.  Pure; allocates nothing. */
#ifndef GP_P5_PIPE_H
#define GP_P5_PIPE_H

#include <stddef.h>
#include <stdint.h>

#include "core/format/config.h"
#include "core/base/err.h"
#include "core/step/glove.h"
#include "input/filter.h"
#include "input/p5_decode.h"
#include "input/p5_solve.h"

#define P5_PATH_MAX 256
#define P5_UNWRAP_AGE 10      /* reports an LED's last value stays usable for the unwrap */
#define P5_NOMINAL_HZ 41.7    /* Kenner's frame; only used until the rate is measured */
#define P5_RAW_TEXT_MAX 256   /* features + report as hex text, see p5_pipe_raw_text */

enum p5_mouse_mode { P5_MOUSE_OFF = 0, P5_MOUSE_KEEP = 1 };

struct p5_pipe_param {
	int head_order;                 /* enum p5_head_order */
	float outlier_rel;              /* pairwise distance tolerance, relative */
	struct one_euro_param pos, ori, bend;
};

/* Options of the P5 source (configuration keys p5.* in glovepup.conf(5)). */
struct p5_options {
	char left_path[P5_PATH_MAX];    /* p5.left.path: USB port path of the left glove */
	char right_path[P5_PATH_MAX];   /* p5.right.path */
	int mouse_mode;                 /* p5.mouse_mode: P5_MOUSE_OFF sends 05 ff at open */
	float rescan;                   /* p5.rescan: seconds between enumerations */
	struct p5_pipe_param pipe;
	/* Called when a glove's side is learned from a button press or implied by the other
	 * glove, so the caller can store the path in the configuration. */
	void (*on_side)(void *ctx, int side, const char *path);
	void *on_side_ctx;
};

/* From cfg: p5.left.path, p5.right.path, p5.mouse_mode, p5.rescan, p5.outlier,
 * p5.head_order and filter.*; on_side unset.  cfg NULL: no paths, mouse mode off, rescan
 * 1.5 s, lower_first, P5_OUTLIER_REL, and 1-euro 1 Hz / 0.5 s/m / 1 Hz (the pipeline
 * tests' values, not the configuration's filter.beta default of 5). */
void p5_options_default(struct p5_options *o, const struct gp_config *cfg);

/* Everything one report gives, raw beside filtered. */
struct p5_sample {
	struct glove_sample s;          /* filtered: what the control core consumes */
	float pos_raw[3];               /* user frame, m, before the filter */
	float ypr_raw[3];               /* radians, before the filter */
	float bend_raw[FINGER_COUNT];   /* finger / 63 */
	struct p5_report1 rep;          /* the decoded report, slots as sent */
	int unwrapped[P5_SLOTS][3];     /* v2, v1, h after the overflow fix */
	struct p5_pose pose;
	unsigned long seq;              /* reports since the pipeline was reset */
	float rate;                     /* Hz over the last second or more, 0 = not yet */
};

struct p5_pipe {
	struct p5_pipe_param par;
	struct p5_calib calib;
	int fw_major, fw_minor;         /* -1 until feature 9 */
	int prev[P5_LEDS][3];
	unsigned long prev_seq[P5_LEDS];  /* seq + 1 when last seen, 0 never */
	versor q_hold;                  /* last orientation, tower frame */
	int have_q;
	struct one_euro fpos[3], fori[4], fbend[FINGER_COUNT];
	float out_pos[3], out_ypr[3];   /* held while tracking is lost */
	versor out_q;
	double t_prev;
	int have_t;
	unsigned long seq;
	double win_t0;
	unsigned long win_n;
	float rate;
};

void p5_pipe_init(struct p5_pipe *p, const struct p5_pipe_param *par);

/* Take a feature report (6, 9 or 12) into the calibration.  Other IDs: GP_EPARSE. */
int p5_pipe_feature(struct p5_pipe *p, const uint8_t *b, size_t n, struct gp_error *err);

/* Run one input report 1 received at time t (seconds) through the pipeline. */
int p5_pipe_report(struct p5_pipe *p, double t, int side, const uint8_t *b, size_t n,
    struct p5_sample *out, struct gp_error *err);

/* Replay of raw trace lines (glovepup(1) "RAW P5 TRACE LINES"): one pipeline per side. */
struct p5_replay {
	struct p5_pipe pipe[2];
};

void p5_replay_init(struct p5_replay *r, const struct p5_pipe_param *par);

/* text[0..len) holds one or more whitespace-separated hex reports, each one token
 * (feature reports 9, 12, 6 update that side's calibration; an input report gives a
 * sample).  Returns 1 and fills *out when the line held an input report, 0 when it held
 * only feature reports, or GP_EPARSE with err->col = 1-based column inside text. */
int p5_replay_raw(struct p5_replay *r, double t, int side, const char *text, size_t len,
    struct p5_sample *out, struct gp_error *err);

#endif
