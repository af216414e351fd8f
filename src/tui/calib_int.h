/* SPDX-License-Identifier: MIT */
/* calib_int.h - the calibration wizard's state, shared by its flow (calib_wizard.c) and
 * its drawing (calib_view.c).  Includes curses through tui_curses.h. */
#ifndef GP_TUI_CALIB_INT_H
#define GP_TUI_CALIB_INT_H

#include "input/source.h"
#include "tui/calib_wizard.h"
#include "tui/canvas.h"
#include "tui/proj.h"

enum calib_phase { PH_INSTRUCT, PH_COUNTDOWN, PH_RECORD, PH_DONE };
enum calib_part { PART_LHAND, PART_RHAND, PART_LFOOT, PART_RFOOT, PART_WAIST, PART_COUNT };

#define CALIB_RANGE_STEP 0.02f /* metres per key press in the ranges step */

struct wiz {
	const struct calib_wizard_opts *o;
	struct gp_config cfg;         /* working copy: measured keys and range edits applied */
	struct glove_source tsrc, p5src, *src;
	int tsrc_open, p5_open;
	struct virtual_glove *vg;
	struct glove_sample *s;       /* every sample of the session, arrival order */
	int n, cap, oom;
	struct glove_sample last[2];
	int have[2];
	double last_t;                /* latest sample time: the clock windows are taken on */
	int step, phase;
	int only;                     /* -1 every step, else the one step being redone */
	double t_base;                /* source clock at the wizard's start (inline: the TUI's) */
	double phase_t0;              /* wall clock when the phase began */
	struct calib_window win[3];
	int done[3];
	struct calib_result res;      /* from the done steps, warnings for the current cfg */
	int refused;                  /* the last recorded step was refused: redo it */
	char msg[GP_ERR_MSG_MAX + 64];
	int part, axis;               /* ranges step: the part and axis the keys change */
	int ranges_edited;
	int ascii;
	int help;                     /* the key help is up (? or F1) */
	int review_top;               /* review: the first key shown, when they do not fit */
	int saved;
	char saved_msg[CFG_PATH_MAX + 64];
	struct canvas cv;
	struct proj pj;
};

/* calib_view.c */
void calib_view_draw(struct wiz *w, double now);

/* calib_wizard.c: what the view shows of a part's range box */
struct cfg_box *calib_part_box(struct gp_config *cfg, int part);
const char *calib_part_name(int part);

#endif
