/* SPDX-License-Identifier: MIT */
/* test_p5_side.c - p5_remember_side (src/input/p5_side.c): a learned side saved into a
 * temporary configuration file, comments kept, the other side cleared when it named the
 * same port, nothing written when already so, errors for bad arguments and bad files. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cmocka.h>

#include "core/format/config.h"
#include "core/step/glove.h"
#include "input/p5_side.h"

static char tmpdir[256];

static void
tmp_path(char *buf, size_t n, const char *name)
{
	snprintf(buf, n, "%s/%s", tmpdir, name);
}

static void
write_file(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");

	assert_non_null(f);
	fputs(text, f);
	fclose(f);
}

static char *
read_file(const char *path)
{
	static char buf[4096];
	FILE *f = fopen(path, "r");
	size_t n;

	assert_non_null(f);
	n = fread(buf, 1, sizeof(buf) - 1, f);
	fclose(f);
	buf[n] = '\0';
	return buf;
}

static void
load(const char *path, struct gp_config *c)
{
	struct gp_error e;

	config_defaults(c);
	assert_int_equal(config_load(c, path, &e), GP_OK);
}

static void
test_new_file(void **state)
{
	static struct gp_config c;
	char path[512];
	struct gp_error e;

	(void)state;
	tmp_path(path, sizeof(path), "sub/new.conf");
	assert_int_equal(p5_remember_side(path, GLOVE_R, "1-1.2:1.1", &e), GP_OK);
	load(path, &c);
	assert_string_equal(c.p5_path[GLOVE_R], "1-1.2:1.1");
	assert_string_equal(c.p5_path[GLOVE_L], "");
}

static void
test_keeps_comments(void **state)
{
	static struct gp_config c;
	char path[512];
	struct gp_error e;
	const char *text;

	(void)state;
	tmp_path(path, sizeof(path), "keep.conf");
	write_file(path, "# my gloves\n[waist]\nengage_speed = 0.2 ; faster\n\n[p5.left]\n"
	    "path = 1-3:1.1  ; old port\n");
	assert_int_equal(p5_remember_side(path, GLOVE_L, "1-4:1.1", &e), GP_OK);
	text = read_file(path);
	assert_non_null(strstr(text, "# my gloves\n"));
	assert_non_null(strstr(text, "engage_speed = 0.2 ; faster\n"));
	assert_null(strstr(text, "1-3:1.1"));
	load(path, &c);
	assert_string_equal(c.p5_path[GLOVE_L], "1-4:1.1");
	assert_true(c.engage_speed == 0.2f);
}

/* The glove on port X was the left one; now B on it says right: left is cleared. */
static void
test_moves_side(void **state)
{
	static struct gp_config c;
	char path[512];
	struct gp_error e;

	(void)state;
	tmp_path(path, sizeof(path), "move.conf");
	write_file(path, "[p5.left]\npath = 1-1:1.1\n[p5.right]\npath = 1-2:1.1\n");
	assert_int_equal(p5_remember_side(path, GLOVE_R, "1-1:1.1", &e), GP_OK);
	load(path, &c);
	assert_string_equal(c.p5_path[GLOVE_R], "1-1:1.1");
	assert_string_equal(c.p5_path[GLOVE_L], "");
}

static void
test_no_rewrite(void **state)
{
	char path[512];
	struct gp_error e;
	struct stat a, b;

	(void)state;
	tmp_path(path, sizeof(path), "same.conf");
	write_file(path, "[p5.left]\npath = 1-1:1.1\n");
	assert_int_equal(stat(path, &a), 0);
	assert_int_equal(p5_remember_side(path, GLOVE_L, "1-1:1.1", &e), GP_OK);
	assert_int_equal(stat(path, &b), 0);
	/* a rename would give a new inode */
	assert_true(a.st_ino == b.st_ino);
}

static void
test_errors(void **state)
{
	char path[512];
	struct gp_error e;

	(void)state;
	tmp_path(path, sizeof(path), "bad.conf");
	assert_int_equal(p5_remember_side(path, 2, "1-1:1.1", &e), GP_EINVAL);
	assert_int_equal(p5_remember_side(path, GLOVE_L, "", &e), GP_EINVAL);
	assert_int_equal(p5_remember_side(path, GLOVE_L, NULL, &e), GP_EINVAL);
	write_file(path, "[waist]\nengage_sped = 0.2\n");
	assert_int_not_equal(p5_remember_side(path, GLOVE_L, "1-1:1.1", &e), GP_OK);
	assert_int_equal(e.line, 2);
	assert_string_equal(read_file(path), "[waist]\nengage_sped = 0.2\n");
}

static int
setup(void **state)
{
	(void)state;
	snprintf(tmpdir, sizeof(tmpdir), "%s/gp-side-XXXXXX",
	    getenv("TMPDIR") != NULL ? getenv("TMPDIR") : "/tmp");
	return mkdtemp(tmpdir) == NULL ? -1 : 0;
}

static int
teardown(void **state)
{
	char cmd[320];

	(void)state;
	snprintf(cmd, sizeof(cmd), "rm -rf '%s'", tmpdir);
	return system(cmd) == 0 ? 0 : -1;
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_new_file),
		cmocka_unit_test(test_keeps_comments),
		cmocka_unit_test(test_moves_side),
		cmocka_unit_test(test_no_rewrite),
		cmocka_unit_test(test_errors),
	};

	return cmocka_run_group_tests(tests, setup, teardown);
}
