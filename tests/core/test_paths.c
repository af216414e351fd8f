/* SPDX-License-Identifier: MIT */
/* test_paths.c - the data directory search, joining a path to a directory
 * and the containment test
 * (src/core/base/paths.c). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cmocka.h>

#include "core/base/err.h"
#include "core/base/paths.h"

/* A scratch tree: T/repo/data/character.bvh, T/inst/character.bvh, T/empty/. */
static char top[256];

static void
touch(const char *path)
{
	FILE *f = fopen(path, "w");

	assert_non_null(f);
	fputs("HIERARCHY\n", f);
	fclose(f);
}

static void
sub(char *buf, size_t n, const char *rel)
{
	snprintf(buf, n, "%s/%s", top, rel);
}

static int
setup(void **state)
{
	char p[512];
	const char *dirs[] = { "repo", "repo/data", "repo/build", "repo/build/rel",
		"repo/build/rel/tools", "inst", "empty", "empty/bin" };

	(void)state;
	snprintf(top, sizeof(top), "%s/gp-paths-XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
	if (mkdtemp(top) == NULL)
		return -1;
	for (size_t i = 0; i < sizeof(dirs) / sizeof(dirs[0]); i++) {
		sub(p, sizeof(p), dirs[i]);
		if (mkdir(p, 0700) != 0)
			return -1;
	}
	sub(p, sizeof(p), "repo/data/" GP_DATA_MARK);
	touch(p);
	sub(p, sizeof(p), "inst/" GP_DATA_MARK);
	touch(p);
	return 0;
}

static int
teardown(void **state)
{
	char cmd[600];

	(void)state;
	snprintf(cmd, sizeof(cmd), "rm -rf '%s'", top);
	return system(cmd) == 0 ? 0 : -1;
}

static void
expect(const char *env, const char *exe_rel, const char *builtin_rel, int rc,
    const char *want_rel)
{
	char exe[512], builtin[512], want[512], got[512];

	sub(exe, sizeof(exe), exe_rel);
	sub(builtin, sizeof(builtin), builtin_rel);
	sub(want, sizeof(want), want_rel);
	assert_int_equal(gp_datadir_search(env, exe, builtin, got, sizeof(got)), rc);
	assert_string_equal(got, want);
}

static void
test_source_tree(void **state)
{
	(void)state;
	/* ./glovepup and build/rel/glovepup find repo/data; an empty variable counts as unset */
	expect(NULL, "repo/glovepup", "inst", GP_OK, "repo/data");
	expect(NULL, "repo/build/rel/glovepup", "inst", GP_OK, "repo/data");
	expect("", "repo/build/glovepup", "inst", GP_OK, "repo/data");
	/* three levels down is not a source tree's program */
	expect(NULL, "repo/build/rel/tools/motiongen", "inst", GP_OK, "inst");
}

static void
test_installed(void **state)
{
	(void)state;
	expect(NULL, "empty/bin/glovepup", "inst", GP_OK, "inst");
	expect(NULL, "empty/bin/glovepup", "inst///", GP_OK, "inst");
	/* nothing anywhere: the compiled-in directory is named, with GP_ENOENT */
	expect(NULL, "empty/bin/glovepup", "empty", GP_ENOENT, "empty");
}

static void
test_environment_wins(void **state)
{
	char got[512], want[512];

	(void)state;
	sub(want, sizeof(want), "empty");
	assert_int_equal(gp_datadir_search(want, NULL, "/nonexistent", got, sizeof(got)), GP_OK);
	assert_string_equal(got, want);
	assert_int_equal(setenv("GLOVEPUP_DATADIR", want, 1), 0);
	assert_int_equal(gp_datadir(got, sizeof(got)), GP_OK);
	assert_string_equal(got, want);
	assert_int_equal(gp_data_path("motions/walk.bvh", got, sizeof(got)), GP_OK);
	strcat(want, "/motions/walk.bvh");
	assert_string_equal(got, want);
	assert_int_equal(gp_data_path("/abs/clip.bvh", got, sizeof(got)), GP_OK);
	assert_string_equal(got, "/abs/clip.bvh");
	unsetenv("GLOVEPUP_DATADIR");
}

/* Run from the repository (tests/run does), the real data directory is found. */
static void
test_this_tree(void **state)
{
	char got[4096], exe[4096], cwd[2048], want[4096];

	(void)state;
	assert_non_null(getcwd(cwd, sizeof(cwd)));
	snprintf(want, sizeof(want), "%s/data", cwd);
	if (access("data/" GP_DATA_MARK, R_OK) != 0) {
		print_message("SKIP: not run from a source tree with data/\n");
		skip();
	}
	snprintf(exe, sizeof(exe), "%s/build/rel/glovepup", cwd);
	assert_int_equal(gp_datadir_search(NULL, exe, "/nonexistent", got, sizeof(got)), GP_OK);
	assert_string_equal(got, want);
}

static void
test_truncation(void **state)
{
	char small[8], exe[512];

	(void)state;
	assert_int_equal(gp_datadir_search("/a/long/directory", NULL, "/x", small, sizeof(small)),
	    GP_ELIMIT);
	sub(exe, sizeof(exe), "repo/glovepup");
	assert_int_equal(gp_datadir_search(NULL, exe, "/x", small, sizeof(small)), GP_ELIMIT);
	assert_int_equal(gp_datadir_search(NULL, NULL, "/x", small, 0), GP_ELIMIT);
	assert_int_equal(setenv("GLOVEPUP_DATADIR", "/d", 1), 0);
	assert_int_equal(gp_data_path("motions/walk.bvh", small, sizeof(small)), GP_ELIMIT);
	unsetenv("GLOVEPUP_DATADIR");
}

/* gp_path_within: what a trace's @config may reach (its directory and below). */
/* gp_join_path: one '/' between, none added after a trailing one; an absolute rel, or a
 * dir of "" or ".", gives rel itself; what does not fit is GP_ELIMIT. */
static void
test_join(void **state)
{
	char buf[16];

	(void)state;
	assert_int_equal(gp_join_path("/d", "a.bvh", buf, sizeof(buf)), 0);
	assert_string_equal(buf, "/d/a.bvh");
	assert_int_equal(gp_join_path("/d/", "a.bvh", buf, sizeof(buf)), 0);
	assert_string_equal(buf, "/d/a.bvh");
	assert_int_equal(gp_join_path("/d", "/abs", buf, sizeof(buf)), 0);
	assert_string_equal(buf, "/abs");
	assert_int_equal(gp_join_path("", "a", buf, sizeof(buf)), 0);
	assert_string_equal(buf, "a");
	assert_int_equal(gp_join_path(".", "a", buf, sizeof(buf)), 0);
	assert_string_equal(buf, "a");
	assert_int_equal(gp_join_path("rel/dir", "a", buf, sizeof(buf)), 0);
	assert_string_equal(buf, "rel/dir/a");
	assert_int_equal(gp_join_path("/0123456789", "abcd", buf, sizeof(buf)), GP_ELIMIT);
	assert_int_equal(gp_join_path("/0123456789", "abc", buf, sizeof(buf)), 0);
	assert_string_equal(buf, "/0123456789/abc");
}

static void
test_within(void **state)
{
	char root[512], p[512], q[512];

	(void)state;
	sub(root, sizeof(root), "repo");
	sub(p, sizeof(p), "repo/data/" GP_DATA_MARK);
	assert_int_equal(gp_path_within(p, root), 1);
	assert_int_equal(gp_path_within(root, root), 1);
	sub(p, sizeof(p), "repo/data/missing.bvh");        /* judged by its directory */
	assert_int_equal(gp_path_within(p, root), 1);
	sub(p, sizeof(p), "repo/../inst/" GP_DATA_MARK);   /* ".." resolved */
	assert_int_equal(gp_path_within(p, root), 0);
	sub(p, sizeof(p), "repo/data/../../inst/missing");
	assert_int_equal(gp_path_within(p, root), 0);
	sub(p, sizeof(p), "repository");                     /* a prefix is not a parent */
	assert_int_equal(mkdir(p, 0700), 0);
	assert_int_equal(gp_path_within(p, root), 0);
	/* a link inside that points outside is outside; a dangling link is never inside */
	sub(p, sizeof(p), "repo/out.bvh");
	sub(q, sizeof(q), "inst/" GP_DATA_MARK);
	assert_int_equal(symlink(q, p), 0);
	assert_int_equal(gp_path_within(p, root), 0);
	sub(p, sizeof(p), "repo/dangling.bvh");
	assert_int_equal(symlink("/nonexistent/x", p), 0);
	assert_int_equal(gp_path_within(p, root), 0);
	assert_int_equal(gp_path_within("/etc/passwd", root), 0);
	assert_int_equal(gp_path_within(p, ""), 0);
	assert_int_equal(gp_path_within("/etc/passwd", "/"), 1);
}

/* A trace's world: below its directory, no hidden name, the kind's extension. */
static void
test_trace_world(void **state)
{
	char root[512], p[512], q[512];

	(void)state;
	sub(root, sizeof(root), "world");
	assert_int_equal(mkdir(root, 0700), 0);
	sub(p, sizeof(p), "world/.git");
	assert_int_equal(mkdir(p, 0700), 0);
	sub(p, sizeof(p), "world/walk.map");
	assert_int_equal(gp_trace_file(p, root, NULL, ".map"), GP_WORLD_OK);
	assert_int_equal(gp_trace_file(p, root, NULL, ".bvh"), GP_WORLD_KIND);
	assert_int_equal(gp_trace_file(p, root, NULL, ".conf|.motions"), GP_WORLD_KIND);
	sub(p, sizeof(p), "world/t.motions");
	assert_int_equal(gp_trace_file(p, root, NULL, ".conf|.motions"), GP_WORLD_OK);
	sub(p, sizeof(p), "world/.git-credentials");
	assert_int_equal(gp_trace_file(p, root, NULL, NULL), GP_WORLD_HIDDEN);
	sub(p, sizeof(p), "world/.git/x.map");
	assert_int_equal(gp_trace_file(p, root, NULL, ".map"), GP_WORLD_HIDDEN);
	sub(p, sizeof(p), "world/./.git/../a.map");       /* "." and ".." are no names */
	assert_int_equal(gp_trace_file(p, root, NULL, ".map"), GP_WORLD_OK);
	sub(p, sizeof(p), "world/.map");                   /* the extension is not a name */
	assert_int_equal(gp_trace_file(p, root, NULL, ".map"), GP_WORLD_HIDDEN);
	/* a link is judged by what it names */
	sub(p, sizeof(p), "world/cred.map");
	assert_int_equal(symlink(".git-credentials", p), 0);
	sub(q, sizeof(q), "world/.git-credentials");
	assert_int_equal(close(creat(q, 0600)), 0);
	assert_int_equal(gp_trace_file(p, root, NULL, ".map"), GP_WORLD_HIDDEN);
	sub(p, sizeof(p), "world/../repo/data/" GP_DATA_MARK);
	assert_int_equal(gp_trace_file(p, root, NULL, NULL), GP_WORLD_OUTSIDE);
	sub(q, sizeof(q), "repo/data");
	assert_int_equal(gp_trace_file(p, root, q, NULL), GP_WORLD_OK);
	assert_int_equal(gp_trace_file(p, root, q, ".map"), GP_WORLD_KIND);
	/* a root inside a hidden folder is fine: only names below it count */
	sub(p, sizeof(p), "world/.git/x.map");
	sub(q, sizeof(q), "world/.git");
	assert_int_equal(gp_trace_file(p, q, NULL, ".map"), GP_WORLD_OK);
	assert_non_null(strstr(gp_world_why(GP_WORLD_HIDDEN), "hidden"));
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_source_tree),
		cmocka_unit_test(test_join),
		cmocka_unit_test(test_installed),
		cmocka_unit_test(test_environment_wins),
		cmocka_unit_test(test_this_tree),
		cmocka_unit_test(test_truncation),
		cmocka_unit_test(test_within),
		cmocka_unit_test(test_trace_world),
	};

	return cmocka_run_group_tests(tests, setup, teardown);
}
