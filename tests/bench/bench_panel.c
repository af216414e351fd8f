/* SPDX-License-Identifier: MIT */
/* bench_panel.c - the TUI's mode panel (src/tui/panel_mode.c) alone: the views of every
 * STRIDE-th frame of the long trace (VIEWS at most) are stepped once at the start (outside the count: the
 * same work for any N), then each counted frame draws the panel for the next of them,
 * at the 80x24 layout (the hand lines 36 cells, the family line 43: most reasons need
 * their short form) and at 120x40 (most fit whole).
 *   bench_panel                 time each layout, per frame: the mean in ns
 *   bench_panel --modes         list the layouts (for tests/bench/run's callgrind count)
 *   bench_panel --count N MODE  draw N frames of MODE silently
 * The trace is $GLOVEPUP_BENCH_TRACE (tests/bench/run sets it). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "cmd/run.h"
#include "tui/tui_curses.h"

#define VIEWS 4000
#define STRIDE 4 /* every 4th frame: the whole long trace in VIEWS views */

static const struct layout {
	const char *name;
	int cols, rows;
} layouts[] = { { "80x24", 80, 24 }, { "120x40", 120, 40 } };
#define NLAYOUTS (int)(sizeof layouts / sizeof layouts[0])

static struct run R;
static struct ctl_view views[VIEWS];
static int nviews;
static struct tui T;
static struct tui_opts O;

/* Step the trace once, keeping each frame's view (the model stays loaded, so the views'
 * configuration pointers stay good). */
static int
collect(void)
{
	for (long f = 0; nviews < VIEWS && run_frame(&R); f++)
		if (f % STRIDE == 0)
			views[nviews++] = R.view;
	return nviews > 0 ? 0 : -1;
}

static void
setup(const struct layout *l)
{
	memset(&T, 0, sizeof T);
	O.title = "bench";
	T.o = &O;
	T.cfg = &R.cfg;
	T.runs = T.run_buf[0];
	T.frame = 1; /* past frame 0, which the panel shows "at rest" without the reasons */
	tui_layout_compute(&T.L, l->cols, l->rows);
}

static void
draw(long n)
{
	for (long i = 0; i < n; i++) {
		T.view_s = views[i % nviews];
		T.nruns = 0;
		mode_panel_draw(&T);
	}
}

static double
now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

int
main(int argc, char **argv)
{
	const char *path = getenv("GLOVEPUP_BENCH_TRACE");
	struct gp_error err;
	char msg[600];

	if (argc == 2 && strcmp(argv[1], "--modes") == 0) {
		for (int k = 0; k < NLAYOUTS; k++)
			printf("%s\n", layouts[k].name);
		return 0;
	}
	if ((argc != 1 && !(argc == 4 && strcmp(argv[1], "--count") == 0)) || path == NULL ||
	    path[0] == '\0') {
		fprintf(stderr, "usage: bench_panel [--modes | --count N 80x24|120x40]\n"
		    "(the trace is $GLOVEPUP_BENCH_TRACE)\n");
		return 2;
	}
	if (run_open(&R, path, run_config_defaults, 0, 0, &err) != 0) {
		gp_error_format(&err, msg, sizeof(msg));
		fprintf(stderr, "bench_panel: %s\n", msg);
		return 1;
	}
	if (collect() != 0) {
		fprintf(stderr, "bench_panel: %s has no frames\n", path);
		run_close(&R);
		return 1;
	}
	if (argc == 4) {
		int k = 0;

		while (k < NLAYOUTS && strcmp(layouts[k].name, argv[3]) != 0)
			k++;
		if (k == NLAYOUTS) {
			fprintf(stderr, "bench_panel: no layout '%s'\n", argv[3]);
			run_close(&R);
			return 2;
		}
		setup(&layouts[k]);
		draw(atol(argv[2]));
	} else {
		for (int k = 0; k < NLAYOUTS; k++) {
			double t0, t;
			long n = 20000;

			setup(&layouts[k]);
			draw(nviews);  /* warm */
			t0 = now();
			draw(n);
			t = now() - t0;
			printf("mode panel %-7s %8.0f ns/frame (%ld frames, %d views)\n",
			    layouts[k].name, t / (double)n * 1e9, n, nviews);
		}
	}
	run_close(&R);
	return 0;
}
