/* SPDX-License-Identifier: MIT */
/* calib_wizard.c - the calibration wizard's flow: glove source, per-step recording,
 * keys, computing after each step (core/step/calib.h), saving and --record.
 *
 * Every step records into one sample array; a step's window is the span of sample times
 * (the source's clock) it recorded, so redoing a step only moves its window and the
 * recorded session, with the windows as @meta, reproduces the result headless. */
#include <errno.h>
#include <fcntl.h>
#include <langinfo.h>
#include <locale.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "core/format/config.h"
#include "core/format/trace.h"
#include "input/factory.h"
#include "input/p5_source.h"
#include "input/trace_source.h"
#include "input/virtual.h"
#include "tui/calib_int.h"
#include "tui/tui_curses.h"

static const char *const step_names[CALIB_NSTEPS] = { "rest", "sweep", "fingers", "ranges",
	"review" };
static const char *const part_names[PART_COUNT] = { "left hand", "right hand", "left foot",
	"right foot", "waist" };
static volatile sig_atomic_t stop_flag;

const char *
calib_step_name(int step)
{
	return step >= 0 && step < CALIB_NSTEPS ? step_names[step] : "?";
}

int
calib_step_parse(const char *name)
{
	for (int i = 0; i < CALIB_NSTEPS; i++)
		if (strcmp(name, step_names[i]) == 0)
			return i;
	return -1;
}

const char *
calib_part_name(int part)
{
	return part >= 0 && part < PART_COUNT ? part_names[part] : "?";
}

struct cfg_box *
calib_part_box(struct gp_config *cfg, int part)
{
	switch (part) {
	case PART_LHAND: return &cfg->range_hand[0];
	case PART_RHAND: return &cfg->range_hand[1];
	case PART_LFOOT: return &cfg->range_foot[0];
	case PART_RFOOT: return &cfg->range_foot[1];
	default: return &cfg->range_waist;
	}
}

static void
on_stop(int sig)
{
	stop_flag = sig;
}

static double
clock_now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

/* --- the source and the recording ---------------------------------------------------- */

static void
on_sample(void *ctx, const struct glove_sample *s, const char *raw)
{
	struct wiz *w = ctx;

	(void)raw;
	if (s->side < 0 || s->side > 1)
		return;
	w->last[s->side] = *s;
	w->have[s->side] = 1;
	if (s->t > w->last_t)
		w->last_t = s->t;
	if (w->n == w->cap) {
		/* doubling: a reallocation every few minutes of recording, not per frame */
		int cap = w->cap * 2;
		void *p = realloc(w->s, (size_t)cap * sizeof(*w->s));

		if (p == NULL) {
			w->oom = 1;
			return;
		}
		w->s = p, w->cap = cap;
	}
	w->s[w->n++] = *s;
}

static void
discard(void *ctx, const struct glove_sample *s, const char *raw)
{
	(void)ctx, (void)s, (void)raw;
}

static int
open_source(struct wiz *w, struct gp_error *e)
{
	const char *spec = w->o->source, *arg;
	int kind;

	if (source_parse(spec, &kind, &arg, e) != 0)
		return -1;
	if (kind == SOURCE_VIRTUAL) {
		if ((w->vg = virtual_new(&w->cfg)) == NULL)
			return gp_error_set(e, GP_ENOMEM, NULL, 0, 0, "out of memory");
		w->src = virtual_source(w->vg);
		return 0;
	}
	if (source_open(kind == SOURCE_P5 ? &w->p5src : &w->tsrc, spec, &w->cfg, 1.0, 1, e) != 0)
		return -1;
	if (kind == SOURCE_P5) {
		w->p5_open = 1;
		w->src = &w->p5src;
		/* a wizard with no glove would wait on "no samples": say so first, as live does */
		w->src->poll(w->src, 0.0, discard, NULL);
		if (p5_source_count(w->src) == 0)
			return gp_error_set(e, GP_EIO, NULL, 0, 0, "no P5 glove found (`glovepup "
			    "devices` says why); plug one in and start again, or try the wizard "
			    "with --source virtual or --source vmc");
	} else {
		/* a trace or a VMC sender: both close through their own close() */
		w->tsrc_open = 1;
		w->src = &w->tsrc;
	}
	return 0;
}

static void
close_source(struct wiz *w)
{
	if (w->tsrc_open)
		w->tsrc.close(&w->tsrc);
	if (w->p5_open)
		w->p5src.close(&w->p5src);
	virtual_free(w->vg);
	w->tsrc_open = w->p5_open = 0;
	w->vg = NULL;
}

/* The session as a trace: header, the windows as @meta, every sample (times clamped to
 * be non-decreasing, as the format requires). */
static int
write_record(const struct wiz *w, const char *path)
{
	static const char *const meta[3] = { "calib.rest", "calib.sweep", "calib.fingers" };
	char buf[TRACE_LINE_MAX], win[64];
	double t = 0;
	FILE *f = fopen(path, "w");
	int n, bad = f == NULL;

	if (f == NULL)
		return -1;
	n = trace_format_header(buf, sizeof(buf));
	fwrite(buf, 1, (size_t)(n > 0 ? n : 0), f);
	fprintf(f, "@meta source=%s", w->src->kind);
	for (int i = 0; i < 3; i++)
		if (w->done[i] && calib_window_format(win, sizeof(win), &w->win[i]) > 0)
			fprintf(f, " %s=%s", meta[i], win);
	fputc('\n', f);
	for (int i = 0; i < w->n; i++) {
		struct glove_sample g = w->s[i];

		if (g.t < t)
			g.t = t;
		t = g.t;
		if ((n = trace_format_sample(buf, sizeof(buf), &g)) > 0)
			fwrite(buf, 1, (size_t)n, f);
	}
	bad |= ferror(f);
	bad |= fclose(f) != 0;
	return bad ? -1 : 0;
}

/* --- computing --------------------------------------------------------------------- */

static const struct calib_window *
win_of(const struct wiz *w, int i)
{
	return w->done[i] ? &w->win[i] : NULL;
}

/* Warnings for the result against the working configuration (range edits included). */
static void
refresh_warnings(struct wiz *w)
{
	w->res.nwarnings = 0;
	calib_check(&w->cfg, w->o->copts, w->s, w->n, win_of(w, CALIB_FINGERS), &w->res);
}

/* After a recorded step: recompute from every step done so far.  A refusal (a finger
 * that did not move, no tracked samples) keeps the previous result and asks for a redo. */
static void
compute(struct wiz *w)
{
	struct calib_result r;
	struct gp_error e;

	gp_error_clear(&e);
	w->refused = 0;
	w->msg[0] = '\0';
	if (w->step == CALIB_REST) {
		snprintf(w->msg, sizeof(w->msg), "rest recorded (%.1f s); the sweep measures the "
		    "box around it", w->win[0].to - w->win[0].from);
		return;
	}
	if (calib_compute(w->s, w->n, win_of(w, 0), win_of(w, 1), win_of(w, 2), w->o->copts,
	    &r, &e) != 0) {
		w->refused = 1;
		w->done[w->step] = 0;
		snprintf(w->msg, sizeof(w->msg), "refused: %s", e.msg);
		return;
	}
	/* a step whose result could not be saved (a sweep that never moved on an axis:
	 * a degenerate workspace) is refused here, not at Review */
	{
		struct gp_config c = *w->o->cfg;

		calib_apply(&r, &c);
		if (config_validate(&c, &e) != 0) {
			w->refused = 1;
			w->done[w->step] = 0;
			snprintf(w->msg, sizeof(w->msg), "refused: %s; %s", e.msg,
			    w->step == CALIB_SWEEP ? "sweep every axis of both hands" :
			    "redo the sweep or this step");
			return;
		}
	}
	w->res = r;
	w->cfg = *w->o->cfg;
	calib_apply(&w->res, &w->cfg);
	refresh_warnings(w);
	snprintf(w->msg, sizeof(w->msg), "%s recorded", step_names[w->step]);
}

static void
restore_ranges(struct wiz *w, const struct gp_config *edited)
{
	memcpy(w->cfg.range_hand, edited->range_hand, sizeof(w->cfg.range_hand));
	memcpy(w->cfg.range_foot, edited->range_foot, sizeof(w->cfg.range_foot));
	w->cfg.range_waist = edited->range_waist;
}

static void
end_record(struct wiz *w)
{
	struct gp_config edited = w->cfg;

	w->win[w->step].to = w->last_t;
	w->done[w->step] = 1;
	compute(w);
	restore_ranges(w, &edited);
	refresh_warnings(w);
	w->phase = PH_DONE;
}

static int
save(struct wiz *w)
{
	struct calib_keys k;
	struct gp_error e;

	gp_error_clear(&e);
	calib_keys_build(&w->res, &w->cfg, w->ranges_edited, &k);
	if (k.n == 0) {
		snprintf(w->msg, sizeof(w->msg), "nothing to save yet: record a step first");
		return -1;
	}
	if (config_save_keys(w->o->save_path, k.key, k.value, k.n, CFG_SAVE_BACKUP, &e) != 0) {
		snprintf(w->msg, sizeof(w->msg), "cannot save: %s", e.msg);
		return -1;
	}
	snprintf(w->saved_msg, sizeof(w->saved_msg), "saved %d keys into %s", k.n,
	    w->o->save_path);
	w->saved = 1;
	return 0;
}

/* --- steps and keys ------------------------------------------------------------------ */

static void
go_step(struct wiz *w, int step, double now)
{
	w->step = step;
	w->phase = step >= CALIB_RANGES ? PH_DONE : PH_INSTRUCT;
	w->phase_t0 = now;
	w->refused = 0;
	w->msg[0] = '\0';
	if (step == CALIB_REVIEW)
		refresh_warnings(w);
}

static int
next_step(const struct wiz *w)
{
	if (w->only >= 0 && w->step != CALIB_REST)
		return CALIB_REVIEW;
	return w->step + 1 < CALIB_NSTEPS ? w->step + 1 : CALIB_REVIEW;
}

static int
prev_step(const struct wiz *w)
{
	if (w->only >= 0)
		return w->only;
	return w->step > 0 ? w->step - 1 : 0;
}

static void
range_key(struct wiz *w, int ch)
{
	struct cfg_box *b = calib_part_box(&w->cfg, w->part);
	float *lo = &b->min[w->axis], *hi = &b->max[w->axis], d = CALIB_RANGE_STEP;

	switch (ch) {
	case 'p': w->part = (w->part + 1) % PART_COUNT; return;
	case 'P': w->part = (w->part + PART_COUNT - 1) % PART_COUNT; return;
	case 'x': case 'y': case 'z': w->axis = ch - 'x'; return;
	case '+': case '=': *lo -= d, *hi += d; break;
	case '-':
		/* never narrower than 2 steps: a degenerate range is a configuration error */
		if (*hi - *lo <= 4 * d)
			return;
		*lo += d, *hi -= d;
		break;
	case ',': case '<': *lo -= d, *hi -= d; break;
	case '.': case '>': *lo += d, *hi += d; break;
	default: return;
	}
	w->ranges_edited = 1;
	refresh_warnings(w);
}

/* Keys for the virtual glove, so the wizard can be tried without hardware: those of
 * `glovepup virtual`, plus f for a whole fist. */
static int
virtual_key(struct wiz *w, int ch)
{
	if (w->vg == NULL)
		return 0;
	switch (ch) {
	case KEY_LEFT: virtual_nudge(w->vg, 0, -VIRTUAL_STEP); return 1;
	case KEY_RIGHT: virtual_nudge(w->vg, 0, VIRTUAL_STEP); return 1;
	case KEY_UP: virtual_nudge(w->vg, 2, VIRTUAL_STEP); return 1;
	case KEY_DOWN: virtual_nudge(w->vg, 2, -VIRTUAL_STEP); return 1;
	case KEY_PPAGE: virtual_nudge(w->vg, 1, VIRTUAL_STEP); return 1;
	case KEY_NPAGE: virtual_nudge(w->vg, 1, -VIRTUAL_STEP); return 1;
	case '\t': virtual_select_next(w->vg); return 1;
	case '1': case '2': case '3': case '4': case '5':
		virtual_finger_toggle(w->vg, ch - '1');
		return 1;
	case '0': virtual_centre(w->vg); return 1;
	case 'f':
		for (int f = 0; f < FINGER_COUNT; f++)
			virtual_finger_toggle(w->vg, f);
		return 1;
	default: return 0;
	}
}

/* One key; returns 1 to leave the wizard. */
static int
on_key(struct wiz *w, int ch, double now)
{
	int enter = ch == '\n' || ch == '\r' || ch == KEY_ENTER || ch == ' ';
	int help_key = ch == '?' || ch == KEY_F(1);

	/* the help: any key closes it; ?, F1 and Esc only that, any other does its work too */
	if (w->help || help_key) {
		w->help = !w->help && help_key;
		if (help_key || ch == 27)
			return 0;
	}
	if (w->step == CALIB_REVIEW && (ch == KEY_UP || ch == KEY_DOWN)) {
		w->review_top += ch == KEY_UP ? -1 : 1;  /* the view clamps it */
		return 0;
	}
	if (virtual_key(w, ch))
		return 0;
	if (ch == 'q' || ch == 'Q')
		return 1;
	if (ch == 'b' || ch == KEY_BACKSPACE || ch == 127 || ch == 8) {
		if (w->phase == PH_COUNTDOWN || w->phase == PH_RECORD)
			w->phase = PH_INSTRUCT;
		else
			go_step(w, prev_step(w), now);
		return 0;
	}
	if (ch == 'n' && w->only >= 0 && w->step < CALIB_REVIEW &&
	    (w->phase == PH_INSTRUCT || w->step == CALIB_RANGES)) {
		/* one-step mode: choose which step to redo */
		w->only = (w->step + 1) % CALIB_REVIEW;
		go_step(w, w->only, now);
		return 0;
	}
	if (w->step == CALIB_RANGES)
		range_key(w, ch);
	if (ch == 'r' && w->step < CALIB_RANGES && w->phase == PH_DONE) {
		go_step(w, w->step, now);
		return 0;
	}
	if ((ch == 's' || (enter && w->step == CALIB_REVIEW)) && w->step == CALIB_REVIEW)
		return save(w) == 0;
	if (!enter)
		return 0;
	if (w->phase == PH_INSTRUCT) {
		w->phase = PH_COUNTDOWN;
		w->phase_t0 = now;
	} else if (w->phase == PH_DONE && !w->refused) {
		go_step(w, next_step(w), now);
	}
	return 0;
}

/* Countdown, then recording, by the wall clock. */
static void
advance(struct wiz *w, double now)
{
	double len = w->step < 3 ? w->cfg.calib_time[w->step] : 0;

	if (w->phase == PH_COUNTDOWN && now - w->phase_t0 >= w->o->countdown) {
		w->phase = PH_RECORD;
		w->phase_t0 = now;
		w->win[w->step].from = w->last_t;
	} else if (w->phase == PH_RECORD && now - w->phase_t0 >= len) {
		end_record(w);
	}
}

/* --- the screen --------------------------------------------------------------------- */

static int
screen_open(struct wiz *w)
{
	const char *cs;

	setlocale(LC_CTYPE, "");
	cs = nl_langinfo(CODESET);
	w->ascii = w->o->ascii || cs == NULL || strcmp(cs, "UTF-8") != 0;
	set_escdelay(25);
	if (initscr() == NULL)
		return -1;
	cbreak();
	noecho();
	nonl();
	keypad(stdscr, TRUE);
	curs_set(0);
	timeout(33);  /* about 30 frames a second */
	return 0;
}

static void
session_loop(struct wiz *w)
{
	double t0 = clock_now();

	while (!stop_flag && !w->oom) {
		double now = clock_now() - t0;
		int ch, rc = w->src->poll(w->src, w->t_base + now, on_sample, w);

		if (rc < 0) {
			snprintf(w->msg, sizeof(w->msg), "the %s source failed (%d)", w->src->kind, rc);
		}
		advance(w, now);
		if (w->o->resized != NULL && w->o->resized(w->o->flush_ctx))
			clearok(curscr, TRUE);
		calib_view_draw(w, now);
		refresh();
		if (w->o->flush != NULL)
			w->o->flush(w->o->flush_ctx);
		if ((ch = getch()) == KEY_RESIZE || ch == TUI_CTRL_L)
			clearok(curscr, TRUE);  /* the terminal's old screen is unknown: repaint it all */
		else if (ch != ERR && on_key(w, ch, now))
			break;
	}
}

static const int stop_signals[3] = { SIGINT, SIGTERM, SIGHUP };

/* Our handlers for the stop signals; the previous ones go into old (when not NULL). */
static void
install_signals(struct sigaction old[3])
{
	struct sigaction sa;

	memset(&sa, 0, sizeof(sa));
	sa.sa_handler = on_stop;
	sigemptyset(&sa.sa_mask);
	stop_flag = 0;
	for (int i = 0; i < 3; i++)
		sigaction(stop_signals[i], &sa, old != NULL ? &old[i] : NULL);
}

static int
finish(struct wiz *w)
{
	int rc = w->saved ? 0 : 1;

	if (w->o->record != NULL && w->n > 0) {
		if (write_record(w, w->o->record) != 0) {
			fprintf(stderr, "glovepup %s: cannot write %s: %s\n", w->o->cmd, w->o->record,
			    strerror(errno));
			rc = 1;
		} else {
			fprintf(stderr, "glovepup %s: the session is in %s\n", w->o->cmd, w->o->record);
		}
	}
	if (w->oom)
		fprintf(stderr, "glovepup %s: out of memory recording samples\n", w->o->cmd);
	if (w->saved) {
		fprintf(stderr, "glovepup %s: %s\n", w->o->cmd, w->saved_msg);
		for (int i = 0; i < w->res.nwarnings; i++)
			fprintf(stderr, "glovepup %s: warning: %s\n", w->o->cmd, w->res.warning[i]);
	} else {
		fprintf(stderr, "glovepup %s: nothing saved\n", w->o->cmd);
	}
	return rc;
}

static struct wiz wizard;  /* large (canvas): not on the stack */

int
calib_wizard_inline(const struct calib_wizard_opts *o, struct glove_source *src,
    struct virtual_glove *vg, double t_base, double *t_end, char *note, size_t n,
    struct gp_config *saved)
{
	struct wiz *w = &wizard;
	struct sigaction old[3];
	double t0 = clock_now();

	memset(w, 0, sizeof(*w));
	w->o = o;
	w->cfg = *o->cfg;
	w->src = src;
	w->vg = vg;
	w->t_base = t_base;
	w->only = o->only_step;
	w->ascii = o->ascii;
	w->cap = 8192;
	if ((w->s = malloc((size_t)w->cap * sizeof(*w->s))) == NULL) {
		snprintf(note, n, "calibration: out of memory");
		*t_end = t_base;
		return 0;
	}
	/* a hang-up or ^C must end the program from here too: take the signals for the
	 * wizard's loop, then hand any that came to the TUI's own handlers */
	install_signals(old);
	timeout(33);
	go_step(w, w->only >= 0 ? w->only : CALIB_REST, 0.0);
	session_loop(w);
	for (int i = 0; i < 3; i++)
		sigaction(stop_signals[i], &old[i], NULL);
	if (stop_flag)
		raise(stop_flag);
	*t_end = t_base + (clock_now() - t0);
	snprintf(note, n, "%s", w->saved ? w->saved_msg : "calibration: nothing saved");
	if (w->saved)
		*saved = w->cfg;
	free(w->s);
	w->s = NULL;
	erase();
	return w->saved;
}

int
calib_wizard_run(const struct calib_wizard_opts *o)
{
	struct wiz *w = &wizard;
	struct gp_error e;
	char why[160];
	int rc;

	memset(w, 0, sizeof(*w));
	w->o = o;
	w->cfg = *o->cfg;
	gp_error_clear(&e);
	if (!tui_can_run(why, sizeof(why))) {
		fprintf(stderr, "glovepup %s: %s (or `glovepup calibrate --headless`)\n", o->cmd, why);
		return 2;
	}
	w->cap = 8192;
	if ((w->s = malloc((size_t)w->cap * sizeof(*w->s))) == NULL)
		return 1;
	if (open_source(w, &e) != 0) {
		char buf[GP_ERR_FILE_MAX + GP_ERR_MSG_MAX + 64];

		gp_error_format(&e, buf, sizeof(buf));
		fprintf(stderr, "glovepup %s: %s\n", o->cmd, buf);
		close_source(w);
		free(w->s);
		return e.code == GP_EIO || e.code == GP_ENOMEM ? 1 : 2;  /* no glove: runtime */
	}
	install_signals(NULL);
	if (screen_open(w) != 0) {
		close_source(w);
		free(w->s);
		fprintf(stderr, "glovepup %s: cannot open the terminal\n", o->cmd);
		return 1;
	}
	w->only = o->only_step;
	go_step(w, w->only >= 0 ? w->only : CALIB_REST, 0.0);
	session_loop(w);
	tui_endwin();
	rc = finish(w);
	close_source(w);
	free(w->s);
	return rc;
}
