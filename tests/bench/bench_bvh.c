/* SPDX-License-Identifier: MIT */
/* bench_bvh.c - what bvh_parse costs on a text already in memory, for the instructions per
 * byte that tests/bench/bvh_parse.sh counts with callgrind.
 *
 *   bench_bvh                      time the built-in clips (data/); print MB/s (wall clock,
 *                                  for reading only: no target rests on it)
 *   bench_bvh --parse N FILE...    read every FILE, then parse each N times; prints nothing
 *                                  (the difference of two N cancels reading and start-up) */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/format/bvh.h"
#include "core/base/err.h"
#include "core/base/file.h"

struct text {
	char *s;
	size_t len;
	const char *path;
};

static int
read_texts(char **paths, int n, struct text *t)
{
	struct gp_error e;

	for (int i = 0; i < n; i++) {
		t[i].path = paths[i];
		if (gp_file_read(paths[i], BVH_MAX_FILE_BYTES, &t[i].s, &t[i].len, &e) != 0) {
			fprintf(stderr, "bench_bvh: %s: %s\n", paths[i], e.msg);
			return -1;
		}
	}
	return 0;
}

static int
parse_once(const struct text *t)
{
	struct gp_error e;
	struct bvh b;

	if (bvh_parse(t->s, t->len, t->path, NULL, &b, &e) != 0) {
		fprintf(stderr, "bench_bvh: %s:%d:%d: %s\n", t->path, e.line, e.col, e.msg);
		return -1;
	}
	bvh_free(&b);
	return 0;
}

static double
now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* The clips a default start parses, timed: the best of five rounds. */
static int
time_builtin(void)
{
	static const char *const rel[] = {
		"character.bvh", "motions/walk.bvh", "motions/jump.bvh", "motions/duck.bvh",
		"motions/kick_left.bvh", "motions/kick_right.bvh", "motions/punch_left.bvh",
		"motions/punch_right.bvh", "motions/step_back.bvh", "motions/step_left.bvh",
		"motions/step_right.bvh"
	};
	enum { N = sizeof(rel) / sizeof(rel[0]) };
	const char *dir = getenv("GLOVEPUP_DATADIR");
	char buf[N][1024], *paths[N];
	struct text t[N];
	double best = 1e30;
	size_t bytes = 0;

	for (int i = 0; i < N; i++) {
		snprintf(buf[i], sizeof(buf[i]), "%s/%s", dir != NULL && dir[0] ? dir : "data",
		    rel[i]);
		paths[i] = buf[i];
	}
	if (read_texts(paths, N, t) != 0)
		return 1;
	for (int i = 0; i < N; i++)
		bytes += t[i].len;
	for (int r = 0; r < 5; r++) {
		double t0 = now();

		for (int i = 0; i < N; i++)
			if (parse_once(&t[i]) != 0)
				return 1;
		if (now() - t0 < best)
			best = now() - t0;
	}
	printf("bvh_parse of the built-in clips (%zu bytes): %.2f ms, %.0f MB/s (wall clock)\n",
	    bytes, best * 1e3, (double)bytes / best * 1e-6);
	for (int i = 0; i < N; i++)
		free(t[i].s);
	return 0;
}

int
main(int argc, char **argv)
{
	struct text *t;
	long n;

	if (argc == 1)
		return time_builtin();
	if (argc < 4 || strcmp(argv[1], "--parse") != 0 || (n = atol(argv[2])) < 0) {
		fprintf(stderr, "usage: bench_bvh [--parse N FILE...]\n");
		return 2;
	}
	if ((t = calloc((size_t)argc, sizeof(*t))) == NULL || read_texts(argv + 3, argc - 3, t) != 0)
		return 1;
	for (long k = 0; k < n; k++)
		for (int i = 0; i < argc - 3; i++)
			if (parse_once(&t[i]) != 0)
				return 1;
	for (int i = 0; i < argc - 3; i++)
		free(t[i].s);
	free(t);
	return 0;
}
