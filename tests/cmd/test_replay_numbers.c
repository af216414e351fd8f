/* SPDX-License-Identifier: MIT */
/* test_replay_numbers.c - headless JSON numbers (src/output/json.c, numfmt_fixed6) against
 * the reference formatter, numfmt_fixed with 6 decimals: every number that
 * `replay --headless --joints all` prints for every committed trace, with the raw P5
 * lines decoded and ignored, must come out as the same bytes, and the frames must hold
 * exactly those texts in that order. */
#include <dirent.h>
#include <limits.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "cmd/run.h"
#include "core/base/numfmt.h"
#include "input/p5_trace.h"
#include "output/json.h"

#define MAX_NUMS (8 + 3 * CTL_MAX_NODES)

static struct run r;
static struct json_sel sel;
static long numbers; /* compared so far, to show the test saw the traces */

/* One frame's numbers in print order, as the reference prints them. */
struct refs {
	int n;
	char text[MAX_NUMS][NUMFMT_MAX + 1];
};

static void
same(struct refs *rf, double v, const char *where, double t)
{
	char fast[NUMFMT_MAX + 1], *ref = rf->text[rf->n++];
	int nf = numfmt_fixed6(fast, v), nr = numfmt_fixed(ref, v, 6);

	fast[nf] = '\0';
	ref[nr] = '\0';
	if (nf != nr || strcmp(fast, ref) != 0)
		fail_msg("%s at t=%.17g: %.17g printed as '%s', the reference '%s'", where, t, v,
		    fast, ref);
	numbers++;
}

static void
same3(struct refs *rf, const float v[3], const char *where, double t)
{
	for (int i = 0; i < 3; i++)
		same(rf, v[i], where, t);
}

/* The numbers of the frame text, outside its strings, are rf's texts in order. */
static void
frame_has(const char *f, const struct refs *rf, double t)
{
	int k = 0;

	while (*f != '\0') {
		if (*f == '"') {
			for (f++; *f != '"'; f++)
				if (*f == '\\')
					f++;
			f++;
		} else if (*f == '-' || (*f >= '0' && *f <= '9')) {
			size_t len = strcspn(f, ",]}");

			if (k >= rf->n || strlen(rf->text[k]) != len ||
			    memcmp(f, rf->text[k], len) != 0)
				fail_msg("t=%.17g: number %d of the frame is '%.*s', the reference "
				    "'%s'", t, k, (int)len, f, k < rf->n ? rf->text[k] : "(none)");
			k++;
			f += len;
		} else {
			f++;
		}
	}
	if (k != rf->n)
		fail_msg("t=%.17g: %d numbers in the frame, %d expected", t, k, rf->n);
}

/* Replay one trace and compare every number a frame prints. */
static void
check_trace(const char *path, int raw)
{
	static char frame[JSON_FRAME_MAX];
	static struct refs rf;
	struct gp_error err;
	const struct skel *sk;
	char msg[600];

	if (run_open(&r, path, NULL, 0, raw, &err) != 0) {
		gp_error_format(&err, msg, sizeof(msg));
		fail_msg("%s: %s", path, msg);
	}
	sk = ctl_model_skel(r.model);
	assert_int_equal(json_select(sk, "all", &sel, &err), 0);
	while (run_frame(&r)) {
		double t = run_time(&r);
		int n;

		rf.n = 0;
		same(&rf, t, "t", t);
		same(&rf, r.view.motion_time, "motion_time", t);
		same3(&rf, r.view.waist, "waist", t);
		same3(&rf, r.view.root, "root", t);
		for (int i = 0; i < sel.n; i++)
			same3(&rf, r.pose.wpos[sel.idx[i]], sk->name[sel.idx[i]], t);
		n = json_frame(frame, sizeof(frame) - 1, t, &r.view, &r.pose, &sel);
		assert_true(n > 0);
		frame[n] = '\0';
		frame_has(frame, &rf, t);
	}
	run_close(&r);
}

static int
is_trace(const char *name)
{
	size_t n = strlen(name);

	return n > 6 && strcmp(name + n - 6, ".trace") == 0;
}

static int
by_name(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Every *.trace in dir, sorted; returns the count. */
static int
each_trace(const char *dir)
{
	char *names[256];
	char path[PATH_MAX];
	struct dirent *e;
	DIR *d = opendir(dir);
	int n = 0;

	if (d == NULL)
		fail_msg("%s: cannot open the directory", dir);
	while ((e = readdir(d)) != NULL)
		if (is_trace(e->d_name) && n < 256)
			names[n++] = strdup(e->d_name);
	closedir(d);
	qsort(names, (size_t)n, sizeof(names[0]), by_name);
	for (int i = 0; i < n; i++) {
		assert_non_null(names[i]);
		snprintf(path, sizeof(path), "%s/%s", dir, names[i]);
		check_trace(path, P5_RAW_DECODE);
		check_trace(path, P5_RAW_IGNORE);
		free(names[i]);
	}
	return n;
}

static void
test_committed_traces(void **state)
{
	(void)state;
	numbers = 0;
	assert_true(each_trace("traces") >= 20);
	assert_true(each_trace("tests/traces") >= 1);
	/* the long trace alone prints 19200 frames of 158 numbers, twice */
	assert_true(numbers > 2 * 19200L * 158);
}

/* The repository's own data/ and no user configuration: the same values on every machine. */
static int
setup(void **state)
{
	char dir[PATH_MAX];

	(void)state;
	if (realpath("data", dir) == NULL) {
		fprintf(stderr, "test_replay_numbers: run from the top of the tree (no data/)\n");
		return -1;
	}
	setenv("GLOVEPUP_DATADIR", dir, 1);
	setenv("XDG_CONFIG_HOME", "/nonexistent/glovepup-test", 1);
	return 0;
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_committed_traces),
	};

	return cmocka_run_group_tests(tests, setup, NULL);
}
