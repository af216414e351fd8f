/* SPDX-License-Identifier: MIT */
/* bench_start.c - issue 18's whole-process figures (make bench): `glovepup replay
 * --headless --output none` of a one-frame trace (the start: the model from the built-in
 * data, then one frame) and of the long trace, timed from spawn to exit on the wall
 * clock, the median of several runs.
 * Beside them, measured in the same run: `glovepup --version` (the program starting with
 * its libraries and doing nothing, this machine's floor for any command), and the page
 * faults of one run of each (on a VM a first touch of a fresh 4 KiB page costs 5-8 us).
 * Prints `wall NAME VALUE OP REFERENCE UNIT` lines (tests/bench/run: reported, never failing,
 * since they are wall-clock times).  The program is the
 * glovepup beside this binary's build directory (BUILDDIR/glovepup), or $GLOVEPUP.
 *   usage: bench_start            (no --modes: nothing here for callgrind to count) */
#include <fcntl.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cmd/run.h"

#define RUNS_SHORT 15
#define RUNS_LONG 5

extern char **environ;

static double
now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static double
children_cpu(void)
{
	struct rusage ru;

	getrusage(RUSAGE_CHILDREN, &ru);
	return (double)ru.ru_utime.tv_sec + ru.ru_utime.tv_usec * 1e-6 +
	    (double)ru.ru_stime.tv_sec + ru.ru_stime.tv_usec * 1e-6;
}

static long
children_faults(void)
{
	struct rusage ru;

	getrusage(RUSAGE_CHILDREN, &ru);
	return ru.ru_minflt + ru.ru_majflt;
}

static long last_faults; /* of the latest run */

/* One run of argv, its output discarded: seconds from spawn to exit (*cpu: its user +
 * system time), or -1 when it fails. */
static double
run_argv(char **argv, double *cpu)
{
	long faults = children_faults();
	posix_spawn_file_actions_t fa;
	pid_t pid;
	int st, rc;
	double t0;

	posix_spawn_file_actions_init(&fa);
	posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
	posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
	*cpu = children_cpu();
	t0 = now();
	rc = posix_spawn(&pid, argv[0], &fa, NULL, argv, environ);
	posix_spawn_file_actions_destroy(&fa);
	if (rc != 0 || waitpid(pid, &st, 0) != pid || !WIFEXITED(st) || WEXITSTATUS(st) != 0)
		return -1;
	t0 = now() - t0;
	*cpu = children_cpu() - *cpu;
	last_faults = children_faults() - faults;
	return t0;
}

/* `prog replay --headless --output none trace` */
static double
run_once(const char *prog, const char *trace, double *cpu)
{
	char *argv[] = { (char *)prog, (char *)"replay", (char *)"--headless",
		(char *)"--output", (char *)"none", (char *)trace, NULL };

	return run_argv(argv, cpu);
}

static int
cmp_double(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

/* Medians of n runs of argv: the wall time (returned) and the CPU time (*cpu), which a
 * busy machine disturbs less. */
static double
median_argv(char **argv, int n, double *cpu)
{
	double t[RUNS_SHORT], c[RUNS_SHORT];

	for (int i = 0; i < n; i++)
		if ((t[i] = run_argv(argv, &c[i])) < 0)
			return -1;
	qsort(t, (size_t)n, sizeof(t[0]), cmp_double);
	qsort(c, (size_t)n, sizeof(c[0]), cmp_double);
	*cpu = c[n / 2];
	return t[n / 2];
}

static double
median_run(const char *prog, const char *trace, int n, double *cpu)
{
	char *argv[] = { (char *)prog, (char *)"replay", (char *)"--headless",
		(char *)"--output", (char *)"none", (char *)trace, NULL };

	return median_argv(argv, n, cpu);
}

int
main(int argc, char **argv)
{
	static struct run r;
	struct gp_error err;
	const char *trace = getenv("GLOVEPUP_BENCH_TRACE"), *tmpdir = getenv("TMPDIR");
	char prog[1024], dir[512], one[600], cmd[1200];
	double t1, tl, tv, c1, cl, cv, c;
	long frames, f1 = -1, fl = -1, fv = -1;
	FILE *f;

	(void)argv;
	if (argc > 1)
		return 1; /* --modes: none */
	if (getenv("GLOVEPUP") != NULL) {
		snprintf(prog, sizeof(prog), "%s", getenv("GLOVEPUP"));
	} else {
		ssize_t n = readlink("/proc/self/exe", prog, sizeof(prog) - 16);
		char *slash;

		if (n <= 0)
			return 1;
		prog[n] = '\0';
		/* BUILDDIR/bench/bench_start -> BUILDDIR/glovepup */
		if ((slash = strrchr(prog, '/')) != NULL)
			*slash = '\0';
		if ((slash = strrchr(prog, '/')) != NULL)
			strcpy(slash, "/glovepup");
	}
	if (trace == NULL) {
		fprintf(stderr, "bench_start: no long trace (GLOVEPUP_BENCH_TRACE)\n");
		return 1;
	}
	/* the one-frame trace's directory */
	snprintf(dir, sizeof(dir), "%s/glovepup-bench-start.XXXXXX", tmpdir ? tmpdir : "/tmp");
	if (mkdtemp(dir) == NULL)
		return 1;
	if (run_open(&r, trace, NULL, 0, 0, &err) != 0) {
		fprintf(stderr, "bench_start: %s:%d: %s\n", err.file, err.line, err.msg);
		return 1;
	}
	frames = r.rp.nframes;
	run_close(&r);
	/* the program's own start: the built-in data, which a data directory would replace */
	unsetenv("GLOVEPUP_DATADIR");
	snprintf(one, sizeof(one), "%s/one.trace", dir);
	if ((f = fopen(one, "w")) == NULL)
		return 1;
	fputs("glovepup-trace 1\n0 L 0 0.05 -0.65 0 0 0 0 0 0 0 0\n"
	    "0 R 0 0.05 -0.65 0 0 0 0 0 0 0 0\n", f);
	fclose(f);
	if (run_once(prog, one, &c1) < 0) {
		fprintf(stderr, "bench_start: %s replay failed\n", prog);
		return 1;
	}
	t1 = median_run(prog, one, RUNS_SHORT, &c1);
	tl = median_run(prog, trace, RUNS_LONG, &cl);
	{
		char *version[] = { prog, (char *)"--version", NULL };

		/* the baseline of the same run: the program starting with its libraries and
		 * doing nothing, so a figure can be read against this machine's own floor */
		tv = median_argv(version, RUNS_SHORT, &cv);

		if (run_once(prog, one, &c) >= 0)
			f1 = last_faults;
		if (run_once(prog, trace, &c) >= 0)
			fl = last_faults;
		if (run_argv(version, &c) >= 0)
			fv = last_faults;
	}
	snprintf(cmd, sizeof(cmd), "rm -rf '%s'", dir);
	if (system(cmd) != 0)
		fprintf(stderr, "bench_start: could not remove %s\n", dir);
	if (t1 < 0 || tl < 0 || tv < 0)
		return 1;
	printf("replay of a one-frame trace, whole process, median of %d: %.2f ms wall (%.2f ms "
	    "CPU), from the built-in data\n", RUNS_SHORT, t1 * 1e3, c1 * 1e3);
	printf("replay --output none of the long trace, whole process, median of %d: %ld frames "
	    "in %.1f ms wall (%.1f ms CPU: %.0f frames/s)\n", RUNS_LONG, frames, tl * 1e3,
	    cl * 1e3, frames / cl);
	printf("baseline in the same run: glovepup --version, whole process, median of %d: "
	    "%.2f ms wall (%.2f ms CPU); the one-frame replay takes %.2f ms more (%.2fx)\n",
	    RUNS_SHORT, tv * 1e3, cv * 1e3, (t1 - tv) * 1e3, t1 / tv);
	printf("page faults of one run, whole process: %ld the one-frame replay, "
	    "%ld the long replay, %ld glovepup --version (the libraries alone)\n", f1, fl, fv);
	/* a ratio of the same run: the start does about what --version does (the libraries'
	 * loading) and little more; wall-clock, so shown and never failing (the target is the
	 * instruction count above) */
	printf("wall startup.replay_vs_version %.2f <= 1.5 times\n", t1 / tv);
	printf("wall replay.process %.0f >= 400000 frames/s\n", frames / tl);
	return 0;
}
