/* SPDX-License-Identifier: MIT */
/* calib_quality.c - calibration quality in the main TUI: how often each hand clipped at
 * its workspace box over the last TUI_CLIP_FRAMES steps (shown in the glove panels), and
 * the `K` key that redoes one calibration step on this screen and comes back. */
#include <stdio.h>
#include <string.h>

#include "core/step/calib.h"
#include "tui/calib_wizard.h"
#include "tui/tui_curses.h"

/* A ring of clamp bits with running counts: O(1) per step, nothing allocated. */
void
calib_quality_note(struct tui *T)
{
	unsigned char bits = (unsigned char)((T->view_s.clamped[0] != 0) |
	    (T->view_s.clamped[1] != 0) << 1);

	if (T->clip_frames == TUI_CLIP_FRAMES) {
		unsigned char old = T->clip_ring[T->clip_pos];

		T->clip_count[0] -= old & 1;
		T->clip_count[1] -= (old >> 1) & 1;
	} else {
		T->clip_frames++;
	}
	T->clip_ring[T->clip_pos] = bits;
	T->clip_count[0] += bits & 1;
	T->clip_count[1] += (bits >> 1) & 1;
	T->clip_pos = (T->clip_pos + 1) % TUI_CLIP_FRAMES;
}

int
calib_quality_pct(const struct tui *T, int side)
{
	if (T->clip_frames == 0)
		return 0;
	/* rounded up: a single clipped frame shows as 1%, never as a clean 0% */
	return (100 * T->clip_count[side] + T->clip_frames - 1) / T->clip_frames;
}

/* Trace playback has a timeline the wizard would not follow: `K` is for live and
 * virtual gloves. */
static void
flush_term(void *ctx)
{
	struct tui *T = ctx;

	term_flush(&T->term);
}

static int
resized(void *ctx)
{
	return tui_take_winch(ctx);
}

/* note = prefix + note, cut to n - 1 bytes */
static void
prefix_note(char *note, size_t n, const char *prefix)
{
	size_t p = strlen(prefix), len = strlen(note);

	if (p >= n)
		return;
	if (len > n - 1 - p)
		len = n - 1 - p;
	memmove(note + p, note, len);
	memcpy(note, prefix, p);
	note[p + len] = '\0';
}

int
calib_quality_key(struct tui *T, int ch)
{
	struct calib_wizard_opts w;
	struct calib_opts co;
	struct gp_config saved;
	char path[CFG_PATH_MAX];
	double t_end;

	if (ch != 'K')
		return 0;
	if (T->o->kind == TUI_REPLAY) {
		/* live without a glove plays the demo: say that, not "not a replay" */
		const char *c = strncmp(T->o->cmd, "glovepup ", 9) == 0 ? T->o->cmd + 9 : T->o->cmd;

		snprintf(T->note, sizeof(T->note), "%s", strcmp(c, "live") == 0 ?
		    "K: no P5 glove to calibrate (this is the demo); see calibrate --source virtual" :
		    "K calibrates live or virtual gloves, not a replay");
		return TUI_KEY_HANDLED;
	}
	if (config_save_path(T->o->config, path, sizeof(path)) != 0) {
		snprintf(T->note, sizeof(T->note), "calibration: nowhere to save (no HOME)");
		return TUI_KEY_HANDLED;
	}
	calib_opts_default(&co);
	memset(&w, 0, sizeof(w));
	w.cmd = T->o->cmd;
	w.source = T->src->kind;
	w.save_path = path;
	w.only_step = CALIB_SWEEP;
	w.ascii = T->ascii;
	w.countdown = 3.0;
	w.copts = &co;
	w.cfg = T->cfg;
	w.flush = flush_term;
	w.flush_ctx = T;
	w.resized = resized;
	if (calib_wizard_inline(&w, T->src, T->o->vg, (double)T->frame * T->dt, &t_end,
	    T->note, sizeof(T->note), &saved) != 0) {
		/* the clip counts were measured against the old boxes */
		memset(T->clip_ring, 0, sizeof(T->clip_ring));
		T->clip_pos = T->clip_frames = T->clip_count[0] = T->clip_count[1] = 0;
		if (T->o->recalibrate != NULL)
			T->o->recalibrate(T->o->ctx, &saved);
		/* what matters first, before a long path fills the status line */
		prefix_note(T->note, sizeof(T->note), T->o->recalibrate != NULL ?
		    "calibration in use; " : "restart to apply; ");
	}
	/* the source has been polled up to t_end: carry on from there */
	if (t_end > (double)T->frame * T->dt)
		T->frame = (long)(t_end / T->dt);
	T->force = 1;
	return TUI_KEY_HANDLED;
}
