/* SPDX-License-Identifier: MIT */
/* loop.c - the one loop: wall clock (or none), control steps (on each sample for live
 * sources, at a fixed rate for the others: docs/clock.md), input, signals, and at most
 * one paint per frame at the --fps cap, of only what changed since the last (nothing
 * when nothing did).  Owns the terminal: set up, restored on every exit path. */
#include <errno.h>
#include <fcntl.h>
#include <langinfo.h>
#include <locale.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "input/virtual.h"
#include "tui/tui_curses.h"

static volatile sig_atomic_t got_stop, got_tstp, got_cont, got_winch;

static void
on_stop(int sig)
{
	got_stop = sig;
}

static void
on_tstp(int sig)
{
	(void)sig;
	got_tstp = 1;
}

static void
on_cont(int sig)
{
	(void)sig;
	got_cont = 1;
}

static void
on_winch(int sig)
{
	(void)sig;
	got_winch = 1;
}

static void
set_handler(int sig, void (*fn)(int))
{
	struct sigaction sa;

	memset(&sa, 0, sizeof sa);
	sa.sa_handler = fn;
	sigemptyset(&sa.sa_mask);
	sa.sa_flags = 0;  /* no SA_RESTART: a signal wakes the input wait */
	sigaction(sig, &sa, NULL);
}

static double
now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

int
tui_can_run(char *why, size_t n)
{
	const char *term = getenv("TERM");

	if (term == NULL || *term == '\0' || strcmp(term, "dumb") == 0) {
		snprintf(why, n, "TERM=%s cannot show the screen; use `glovepup replay --headless`",
		    term != NULL ? term : "");
		return 0;
	}
	if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
		snprintf(why, n, "standard input and output must be a terminal; use `glovepup "
		    "replay --headless`");
		return 0;
	}
	return 1;
}

void
tui_dump_line(FILE *f, long frame, const struct ctl_view *v, const char *extra)
{
	static const char *const legs[3] = { "none", "L", "R" };
	int leg = v->active_leg >= 0 && v->active_leg <= 1 ? v->active_leg + 1 : 0;

	fprintf(f, "%ld %.6f %s %s %s %s %s %s%s%s\n", frame, v->t, ctl_family_name(v->family),
	    ctl_hand_name(v->hand[0]), ctl_hand_name(v->hand[1]), legs[leg],
	    v->motion_name != NULL ? v->motion_name : "none", ctl_playback_name(v->playback),
	    extra != NULL && *extra != '\0' ? " " : "", extra != NULL ? extra : "");
}

static void
tlog(const struct tui *T, const char *msg)
{
	if (T->o->log != NULL) {
		fprintf(T->o->log, "%s: %s\n", T->o->cmd, msg);
		fflush(T->o->log);
	}
}

static void live_step(struct tui *T);
static void live_poll(struct tui *T);

/* Each sample as it arrives: recentring offset, button edges (glove shortcuts), rate. */
static void
on_sample(void *ctx, const struct glove_sample *s, const char *raw)
{
	struct tui *T = ctx;
	int i = s->side == GLOVE_R ? 1 : 0;

	if (T->o->tap != NULL && !T->quit && T->o->tap(T->o->tap_ctx, s, raw) != 0)
		T->quit = 1;
	/* live: a second sample of a hand already waiting steps the ones waiting first */
	if (T->per_sample && lclock_arrive(&T->lc, i, s->t)) {
		live_step(T);
		lclock_arrive(&T->lc, i, s->t);
	}
	T->glove[i] = *s;
	for (int k = 0; k < 3; k++)
		T->glove[i].pos[k] += T->offset[i][k];
	T->have[i] = 1;
	T->count[i]++;
}

/* A source's clock starts at its first poll: that is t = 0, as in headless replay.  The
 * rate counts the samples after t = 0 over the time since, so the one at t = 0 only
 * opens the first window (counting it showed 61 Hz for a 60 Hz source). */
static void
first_poll(struct tui *T)
{
	if (T->per_sample) {
		T->t0 = now_s();
		lclock_init(&T->lc, 0.0, T->dt);
		live_poll(T);
	} else {
		T->src->poll(T->src, 0.0, on_sample, T);
	}
	T->count[0] = T->count[1] = 0;
}

static void
recentre(struct tui *T, int side)
{
	const struct cfg_box *b = &T->cfg->workspace[side];

	if (!T->have[side])
		return;
	/* the offset that puts the hand's current raw position at its workspace centre */
	for (int k = 0; k < 3; k++)
		T->offset[side][k] += 0.5f * (b->min[k] + b->max[k]) - T->glove[side].pos[k];
}

/* Frame 0, before any step: the rest pose and the view of the reset state, so a replay
 * paused there shows one consistent state (waist point, modes, reasons). */
static void
rest_frame(struct tui *T, const struct ctl_model *m, const struct ctl_state *s)
{
	/* a skeleton too big for a pose draws nothing */
	if (T->skel->n <= CTL_MAX_NODES) {
		skel_rest_positions(T->skel, T->pose.wpos);
		T->pose.n = T->skel->n;
		ctl_view_now(m, s, &T->pose, &T->view_s);
	}
}

static void
restart(struct tui *T, const struct ctl_model *m, struct ctl_state *s)
{
	if (T->o->restart != NULL) {
		struct glove_source *ns = T->src;

		if (T->o->restart(T->o->ctx, &ns) != 0) {
			snprintf(T->note, sizeof T->note, "could not restart the trace");
			tlog(T, T->note);
			return;
		}
		T->src = ns;
	}
	ctl_state_reset(m, s);
	rest_frame(T, m, s);
	memset(T->have, 0, sizeof T->have);
	memset(T->glove, 0, sizeof T->glove);
	T->frame = 0;
	T->ended = 0;
	T->rate_t0 = 0.0;
	T->count[0] = T->count[1] = 0;
	first_poll(T);
}

/* One control step of dt seconds, at time t, with the samples held; then what follows
 * each step: the streams (VMC, OSC), the calibration note, the rate, --dump-state. */
static void
advance(struct tui *T, const struct ctl_model *m, struct ctl_state *s, double dt, double t,
    const char *cause)
{
	const struct glove_sample *g[2];

	for (int i = 0; i < 2; i++) {
		unsigned b = T->have[i] ? T->glove[i].buttons : 0;

		if (T->o->kind == TUI_LIVE && (b & ~T->prev_buttons[i] & GLOVE_BTN_A))
			recentre(T, i);
		if (T->o->kind == TUI_LIVE && (b & ~T->prev_buttons[i] & GLOVE_BTN_C))
			ctl_state_reset(m, s);
		T->prev_buttons[i] = b;
		g[i] = T->have[i] ? &T->glove[i] : NULL;
	}
	ctl_step(m, s, g, dt, &T->pose, &T->view_s);
	calib_quality_note(T);
	if (T->o->on_step != NULL)
		T->o->on_step(T->o->step_ctx, t, g, &T->pose, &T->view_s);
	T->frame++;
	if (t - T->rate_t0 >= 1.0) {
		/* A window of frames holds one sample more or less than a second's worth as
		 * the frame clock and the source's drift past each other: the shown rate moves
		 * only by more than that (a real change, 60 to 42 Hz, shows at once), so a
		 * still screen stays still. */
		for (int h = 0; h < 2; h++) {
			float r = (float)(T->count[h] / (t - T->rate_t0));

			if (fabsf(r - T->rate[h]) > 1.5f || (r == 0.0f) != (T->rate[h] == 0.0f))
				T->rate[h] = r;
		}
		T->count[0] = T->count[1] = 0;
		T->rate_t0 = t;
	}
	if (T->o->dump != NULL) {
		char why[48] = "";

		/* live: what made the step and its dt, after what headless output has */
		if (cause != NULL)
			snprintf(why, sizeof why, "%s %.6f", cause, dt);
		tui_dump_line(T->o->dump, T->frame, &T->view_s, why);
	}
}

/* The fixed-rate step (replay, demo, virtual; live with --no-clock): the source is read
 * up to the frame's time and its latest sample per hand held. */
static void
step(struct tui *T, const struct ctl_model *m, struct ctl_state *s)
{
	double t = (double)(T->frame + 1) * T->dt;
	int rc = T->src->poll(T->src, t, on_sample, T);

	if (rc < 0) {
		snprintf(T->note, sizeof T->note, "glove source error %d", rc);
		tlog(T, T->note);
	}
	advance(T, m, s, T->dt, t, NULL);
}

/* Live: step the samples waiting, at their step time (core/step/liveclock.h), which the
 * samples then carry, so the core's speeds use the same times as its dt. */
static void
live_step(struct tui *T)
{
	unsigned held = T->lc.held;
	double at, dt = lclock_step(&T->lc, &at);

	if (dt < 0.0)
		return;
	for (int i = 0; i < 2; i++)
		if (held & (1u << i))
			T->glove[i].t = at;
	advance(T, T->model, T->state, dt, at, "sample");
}

/* Live: read every sample that came, stepping on each; with none for a while, an idle
 * step at the fixed rate (clips play on, a lost glove is seen). */
static void
live_poll(struct tui *T)
{
	double now = now_s() - T->t0, at, dt;
	int rc = T->src->poll(T->src, now, on_sample, T);

	if (rc < 0) {
		snprintf(T->note, sizeof T->note, "glove source error %d", rc);
		tlog(T, T->note);
	}
	if (lclock_waiting(&T->lc))
		live_step(T);
	if ((dt = lclock_idle(&T->lc, now, &at)) >= 0.0)
		advance(T, T->model, T->state, dt, at, "idle");
}

/* The replay's last frame: the first whose time reaches the trace's length. */
static long
end_frame(const struct tui *T)
{
	return (long)ceil(T->o->length / T->dt - 1e-9);
}

/* Go to frame T->seek_to: forward by stepping on, back by replaying from frame 0 (the
 * core is deterministic, so the pose is the one playing to that frame gives).  The
 * frames in between are not streamed or dumped: they were, or will be, when played.
 * Re-stepping all of traces/long-session.trace (320 s, 19200 steps) takes under 0.1 s. */
static void
seek(struct tui *T, const struct ctl_model *m, struct ctl_state *s)
{
	long to = T->seek_to, last = end_frame(T);
	struct tui_opts quiet = *T->o;
	const struct tui_opts *o = T->o;

	/* looping, the end is frame 0 again: stop one short of it */
	if (to > last - (T->loop ? 1 : 0))
		to = last - (T->loop ? 1 : 0);
	if (to < 0)
		to = 0;
	if (to < T->frame || T->ended)
		restart(T, m, s);
	quiet.on_step = NULL;
	quiet.dump = NULL;
	T->o = &quiet;
	while (T->frame < to)
		step(T, m, s);
	T->o = o;
	T->ended = !T->loop && T->frame >= last;
}

static void
init_colours(void)
{
	start_color();
	use_default_colors();
	init_pair(ST_DIM, COLOR_BLUE, -1);
	init_pair(ST_TITLE, COLOR_WHITE, -1);
	init_pair(ST_OK, COLOR_GREEN, -1);
	init_pair(ST_WARN, COLOR_RED, -1);
	init_pair(ST_LEFT, COLOR_CYAN, -1);
	init_pair(ST_RIGHT, COLOR_MAGENTA, -1);
	init_pair(ST_MARK, COLOR_YELLOW, -1);
}

/* The size curses draws at is the real terminal's: its output is a memory file, which
 * has none (so curses would take terminfo's 80x24). */
static void
sync_size(struct tui *T)
{
	int r, c;

	if (term_size(&T->term, &r, &c) == 0)
		resize_term(r, c);
}

/* newterm at the real terminal's size from the start (its set-up sequences, the scroll
 * region among them, use it): curses reads LINES and COLUMNS for a non-terminal. */
static SCREEN *
open_at_size(struct tui *T)
{
	char *old[2], lines[16], cols[16];
	const char *name[2] = { "LINES", "COLUMNS" };
	SCREEN *scr;
	int r, c;

	if (term_size(&T->term, &r, &c) != 0)
		return newterm(NULL, T->term.out, stdin);
	snprintf(lines, sizeof lines, "%d", r);
	snprintf(cols, sizeof cols, "%d", c);
	for (int i = 0; i < 2; i++) {
		old[i] = getenv(name[i]);
		old[i] = old[i] != NULL ? strdup(old[i]) : NULL;
	}
	setenv("LINES", lines, 1);
	setenv("COLUMNS", cols, 1);
	scr = newterm(NULL, T->term.out, stdin);
	for (int i = 0; i < 2; i++) {
		if (old[i] != NULL)
			setenv(name[i], old[i], 1);
		else
			unsetenv(name[i]);
		free(old[i]);
	}
	return scr;
}

static int
screen_open(struct tui *T, SCREEN **scr, int *saved_err)
{
	const char *cs;
	int utf8;

	setlocale(LC_CTYPE, "");  /* never LC_NUMERIC: numbers stay "0.5" */
	cs = nl_langinfo(CODESET);
	utf8 = cs != NULL && strcmp(cs, "UTF-8") == 0;
	T->ascii = T->o->ascii || !utf8;
	set_escdelay(25);
	if (term_open(&T->term) != 0)
		return -1;
	*scr = open_at_size(T);
	if (*scr == NULL) {
		term_close(&T->term);
		return -1;
	}
	term_program_mode(&T->term);
	/* diagnostics from any library go to --log (or nowhere) while the screen is up */
	fflush(stderr);
	*saved_err = dup(STDERR_FILENO);
	int fd = T->o->log != NULL ? dup(fileno(T->o->log)) : -1;

	if (fd < 0)
		fd = open("/dev/null", O_WRONLY);
	if (fd >= 0) {
		dup2(fd, STDERR_FILENO);
		close(fd);
	}
	set_escdelay(25);
	cbreak();  /* on the memory file these set curses' idea of the modes only */
	noecho();
	nonl();
	sync_size(T);
	keypad(stdscr, TRUE);
	/* Home and End as tmux, screen and the VT220 send them, also where TERM names a
	 * terminal that sends others (xterm's \EOH \EOF): the replay's first and last frame */
	define_key("\033[1~", KEY_HOME);
	define_key("\033[4~", KEY_END);
	define_key("\033[H", KEY_HOME);
	define_key("\033[F", KEY_END);
	leaveok(stdscr, TRUE);
	typeahead(-1);  /* never abandon a frame half-drawn because a key is pending */
	curs_set(0);
	T->colour = has_colors() && getenv("NO_COLOR") == NULL;
	if (T->colour)
		init_colours();
	if (T->o->kind == TUI_VIRTUAL) {
		mousemask(BUTTON1_PRESSED | BUTTON1_RELEASED | REPORT_MOUSE_POSITION, NULL);
		mouseinterval(0);
	}
	canvas_init(&T->cv, T->ascii ? CANVAS_ASCII : CANVAS_BRAILLE, 0, 0);
	term_flush(&T->term);
	return 0;
}

void
tui_endwin(void)
{
	/* Without an alternate screen (vt100 has no smcup/rmcup) the last frame would stay
	 * above the shell's prompt: wipe the screen once curses has let it go. */
	const char *rmcup = tigetstr("rmcup"), *cl = tigetstr("clear");
	int alt = rmcup != NULL && rmcup != (char *)-1 && *rmcup != '\0';

	endwin();
	if (!alt && cl != NULL && cl != (char *)-1)
		putp(cl);
	fflush(stdout);
}

static void
screen_close(struct tui *T, SCREEN *scr, int saved_err)
{
	tui_endwin();
	term_flush(&T->term);
	delscreen(scr);
	term_close(&T->term);
	if (saved_err >= 0) {
		dup2(saved_err, STDERR_FILENO);
		close(saved_err);
	}
}

static void
resize(struct tui *T)
{
	int r, c;

	getmaxyx(stdscr, r, c);
	tui_layout_compute(&T->L, c, r);
	T->force = 1;
	T->clear = 1;
}

int
tui_take_winch(struct tui *T)
{
	if (!got_winch)
		return 0;
	got_winch = 0;
	sync_size(T);
	resize(T);
	return 1;
}

/* Suspend on SIGTSTP: restore the terminal, stop with the default action, and on SIGCONT
 * come back with a full repaint. */
static void
suspend(struct tui *T)
{
	got_tstp = 0;
	endwin();
	term_flush(&T->term);
	term_shell_mode(&T->term);
	set_handler(SIGTSTP, SIG_DFL);
	raise(SIGTSTP);
	set_handler(SIGTSTP, on_tstp);
	got_cont = 0;
	term_program_mode(&T->term);
	refresh();
	got_winch = 1;  /* the terminal may have been resized while we were stopped */
	T->force = 1;
	T->clear = 1;
}

static int
handle_key(struct tui *T, int ch)
{
	MEVENT mev;
	int f;

	if (ch == KEY_RESIZE || ch == TUI_CTRL_L) {
		sync_size(T);
		resize(T);
		return TUI_KEY_HANDLED;
	}
	if (T->prompt_on)
		return bar_prompt_key(T, ch);
	if ((f = help_panel_key(T, ch)) != 0)
		return f;
	if (ch == KEY_MOUSE) {
		if (getmouse(&mev) != OK)
			return TUI_KEY_HANDLED;
		return virtual_panel_key(T, ch, &mev);
	}
	if (T->o->kind == TUI_VIRTUAL && (f = virtual_panel_key(T, ch, NULL)) != 0)
		return f;
	if ((f = calib_quality_key(T, ch)) != 0)
		return f;
	if ((f = bar_panel_key(T, ch)) != 0)
		return f;
	return figure_panel_key(T, ch);
}

static int
apply_flags(struct tui *T, int f, const struct ctl_model *m, struct ctl_state *s)
{
	if (f & TUI_KEY_RESTART)
		restart(T, m, s);
	if (f & TUI_KEY_RESET) {
		ctl_state_reset(m, s);
		if (T->o->vg != NULL)
			virtual_centre(T->o->vg);
	}
	if (f & TUI_KEY_RECENTRE) {
		recentre(T, 0);
		recentre(T, 1);
	}
	if ((f & TUI_KEY_STEP) && !T->ended)
		step(T, m, s);
	if (f & TUI_KEY_SEEK)
		seek(T, m, s);
	return (f & TUI_KEY_QUIT) != 0;
}

static void
check_end(struct tui *T, const struct ctl_model *m, struct ctl_state *s)
{
	if (T->o->kind != TUI_REPLAY || (double)T->frame * T->dt < T->o->length)
		return;
	if (T->loop && !T->o->no_clock)
		restart(T, m, s);
	else
		T->ended = 1;
}

/* Compose, paint what changed, and send it: the frame's one write(2), or none. */
static void
maybe_paint(struct tui *T)
{
	tui_take_winch(T);
	tui_compose(T);
	T->composed++;
	tui_paint(T);
	term_flush(&T->term);
}

static int
read_keys(struct tui *T, int wait_ms, const struct ctl_model *m, struct ctl_state *s)
{
	int ch;

	timeout(wait_ms);
	while ((ch = getch()) != ERR) {
		if (apply_flags(T, handle_key(T, ch), m, s))
			return 1;
		timeout(0);
	}
	return 0;
}

/* Tests and benchmarks: every frame stepped and composed back to back, no clock. */
static void
run_no_clock(struct tui *T, const struct ctl_model *m, struct ctl_state *s)
{
	while (!got_stop && !T->quit && !T->ended && (T->o->frames <= 0 || T->composed < T->o->frames)) {
		if (read_keys(T, 0, m, s))
			return;
		if (!T->paused)
			step(T, m, s);
		check_end(T, m, s);
		maybe_paint(T);
	}
}

static void
run_clock(struct tui *T, const struct ctl_model *m, struct ctl_state *s)
{
	double frame_s = 1.0 / T->o->fps, last = now_s(), next_paint = last, acc = 0.0;

	while (!got_stop && !T->quit) {
		double t = now_s();
		int wait = (int)ceil((next_paint - t) * 1000.0);

		if (got_tstp) {
			suspend(T);
			last = now_s();
		}
		if (got_cont) {
			got_cont = 0;
			T->force = 1;
			T->clear = 1;
		}
		if (read_keys(T, wait < 0 ? 0 : wait > 100 ? 100 : wait, m, s))
			return;
		t = now_s();
		if (!T->paused && !T->ended)
			acc += (t - last) * (T->o->kind == TUI_REPLAY ? tui_speeds[T->speed_i] : 1.0);
		last = t;
		/* catch up at most a quarter second; beyond that (a stall) drop the backlog */
		for (int n = 0; acc >= T->dt && !T->ended; n++) {
			if (n * T->dt > 0.25) {
				acc = 0.0;
				break;
			}
			step(T, m, s);
			acc -= T->dt;
			check_end(T, m, s);
		}
		if (t >= next_paint) {
			maybe_paint(T);
			next_paint += frame_s;
			if (next_paint < t)
				next_paint = t + frame_s;
		}
	}
}

/* Live: sleep in poll(2) on the terminal and the source's descriptor until a key, a
 * sample, the next paint or the next idle step (a source with no descriptor: the next
 * fixed-rate poll too); step on each sample as it comes; paint at the --fps cap. */
static void
run_live(struct tui *T, const struct ctl_model *m, struct ctl_state *s)
{
	double frame_s = 1.0 / T->o->fps, next_paint = now_s(), last_poll = next_paint;

	while (!got_stop && !T->quit) {
		struct pollfd pf[2];
		int fd = T->src->wait_fd != NULL ? T->src->wait_fd(T->src) : -1, nfd = 1, wait;
		double t = now_s(), wake = next_paint, idle = T->t0 + lclock_idle_due(&T->lc);

		if (idle < wake)
			wake = idle;
		if (fd < 0 && last_poll + T->dt < wake)
			wake = last_poll + T->dt;
		wait = (int)ceil((wake - t) * 1000.0);
		if (got_tstp) {
			suspend(T);
			/* the time stopped is not stepped: the clock goes on from now */
			T->lc.last = now_s() - T->t0;
		}
		if (got_cont) {
			got_cont = 0;
			T->force = 1;
			T->clear = 1;
		}
		pf[0].fd = STDIN_FILENO, pf[0].events = POLLIN, pf[0].revents = 0;
		if (fd >= 0)
			pf[1].fd = fd, pf[1].events = POLLIN, pf[1].revents = 0, nfd = 2;
		/* EINTR (a signal) and a timeout alike: look at everything below */
		(void)poll(pf, (nfds_t)nfd, wait < 0 ? 0 : wait > 100 ? 100 : wait);
		if (read_keys(T, 0, m, s))
			return;
		live_poll(T);
		last_poll = t = now_s();
		if (t >= next_paint) {
			maybe_paint(T);
			next_paint += frame_s;
			if (next_paint < t)
				next_paint = t + frame_s;
		}
	}
}

static void
restore_handlers(void)
{
	set_handler(SIGTSTP, SIG_DFL);
	set_handler(SIGCONT, SIG_DFL);
	set_handler(SIGWINCH, SIG_DFL);
}

int
tui_run(const struct tui_opts *o, const struct ctl_model *m, struct ctl_state *s,
    struct glove_source *src)
{
	struct tui *T = calloc(1, sizeof *T);
	SCREEN *scr = NULL;
	int saved_err = -1;

	if (T == NULL)
		return EXIT_FAILURE;
	T->o = o, T->model = m, T->src = src;
	T->cfg = ctl_model_config(m);
	T->skel = ctl_model_skel(m);
	T->dt = 1.0 / (o->rate > 0.0 ? o->rate : 60.0);
	T->speed_i = 2;
	T->pitch = TUI_ELEVATION;
	T->loop = o->loop;
	T->paused = o->paused;
	T->prev_x1 = -1;
	T->runs = T->run_buf[0];
	T->prev_runs = T->run_buf[1];
	snprintf(T->note, sizeof T->note, "%s", o->note != NULL ? o->note : "");
	figure_prepare(&T->fig, T->skel);
	rest_frame(T, m, s);
	got_stop = got_tstp = got_cont = got_winch = 0;
	/* ours before newterm: curses then installs none of its own */
	set_handler(SIGINT, on_stop);
	set_handler(SIGTERM, on_stop);
	set_handler(SIGHUP, on_stop);
	set_handler(SIGTSTP, on_tstp);
	set_handler(SIGCONT, on_cont);
	set_handler(SIGWINCH, on_winch);
	if (screen_open(T, &scr, &saved_err) != 0) {
		restore_handlers();
		fprintf(stderr, "glovepup %s: cannot start the screen: TERM=%s has no terminfo "
		    "entry here, or out of memory\n", o->cmd,
		    getenv("TERM") != NULL ? getenv("TERM") : "");
		free(T);
		return EXIT_FAILURE;
	}
	resize(T);
	T->state = s;
	/* live sources step on each sample; no_clock (tests, benchmarks) keeps the fixed rate */
	T->per_sample = o->kind == TUI_LIVE && !o->no_clock;
	first_poll(T);
	if (o->no_clock)
		run_no_clock(T, m, s);
	else if (T->per_sample)
		run_live(T, m, s);
	else
		run_clock(T, m, s);
	screen_close(T, scr, saved_err);
	restore_handlers();
	if (o->log != NULL) {
		if (got_stop)
			fprintf(o->log, "%s: stopped by signal %d\n", o->cmd, (int)got_stop);
		fprintf(o->log, "%s: frames: stepped %ld, composed %ld, painted %ld\n", o->cmd,
		    T->frame, T->composed, T->paints);
		if (T->per_sample)
			fprintf(o->log, "%s: steps: %ld on samples, %ld idle\n", o->cmd,
			    T->lc.sample_steps, T->lc.idle_steps);
	}
	free(T);
	return EXIT_SUCCESS;
}
