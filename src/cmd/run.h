/* SPDX-License-Identifier: MIT */
/* run.h - the headless replay shared by `glovepup replay --headless` and `glovepup test`:
 * a trace, its configuration, the control core and the replay loop set up together. */
#ifndef GP_RUN_H
#define GP_RUN_H

#include "core/format/config.h"
#include "core/step/ctl.h"
#include "core/step/replay.h"
#include "core/format/trace.h"

struct run {
	struct trace tr;
	struct gp_config cfg;
	struct ctl_model *model;
	struct ctl_state *state;
	struct replay rp;
	struct ctl_pose pose;
	struct ctl_view view;
};

/* config_path for the built-in defaults alone, no file read (`glovepup test --defaults`) */
extern const char run_config_defaults[];

/* Load the trace at path, the configuration (config_path, or the search of glovepup.conf(5)
 * when NULL, or the defaults alone when run_config_defaults), apply the trace's @config lines, decode its raw P5 lines when raw is
 * P5_RAW_DECODE (input/p5_trace.h: they replace the recorded samples of their hand), load
 * the character and clips, and prepare the replay (check = 1 evaluates @expect).  Returns
 * 0, or a gp_code with *err naming the file, line and column; *r is then already closed. */
int run_open(struct run *r, const char *path, const char *config_path, int check, int raw,
    struct gp_error *err);
/* One frame (ctl_step); 1 while frames remain, 0 at the end. */
int run_frame(struct run *r);
/* The time of the frame run last. */
double run_time(const struct run *r);
void run_close(struct run *r);

#endif
