/* SPDX-License-Identifier: MIT */
/* test_calib_io.c - the text side of calibration (src/core/step/calib_io.c): step windows, key
 * values, the keys a result writes, and the line that set a key; and that a saved
 * calibration reads back with config_load and keeps the file's comments. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "core/step/calib.h"

static char tmpdir[256];

static int
setup(void **state)
{
	(void)state;
	snprintf(tmpdir, sizeof(tmpdir), "%s/gp-calib-io.XXXXXX",
	    getenv("TMPDIR") != NULL ? getenv("TMPDIR") : "/tmp");
	return mkdtemp(tmpdir) == NULL ? -1 : 0;
}

static int
teardown(void **state)
{
	char cmd[300];

	(void)state;
	snprintf(cmd, sizeof(cmd), "rm -rf '%s'", tmpdir);
	return system(cmd) == 0 ? 0 : -1;
}

static void
test_window_parse(void **state)
{
	struct calib_window w;
	struct gp_error e;

	(void)state;
	assert_int_equal(calib_window_parse("0..3", &w, "--rest", &e), GP_OK);
	assert_true(w.from == 0.0 && w.to == 3.0);
	assert_int_equal(calib_window_parse("2.5..12.25", &w, "--sweep", &e), GP_OK);
	assert_true(w.from == 2.5 && w.to == 12.25);
	assert_int_equal(calib_window_parse("1.5.. 3", &w, "--rest", &e), GP_EPARSE);
	assert_int_equal(calib_window_parse("3", &w, "--rest", &e), GP_EPARSE);
	assert_int_equal(calib_window_parse("1..2x", &w, "--rest", &e), GP_EPARSE);
	assert_int_equal(calib_window_parse("5..2", &w, "--sweep", &e), GP_ERANGE);
	assert_non_null(strstr(e.msg, "--sweep"));
	assert_int_equal(calib_window_parse("-1..2", &w, "--sweep", &e), GP_ERANGE);
	assert_int_equal(calib_window_parse("2..2", &w, "--sweep", &e), GP_ERANGE);
}

/* Written outward to microseconds, so the samples on the edges stay inside when read. */
static void
test_window_format(void **state)
{
	struct calib_window w = { 37.0666666667, 40.0833333333 }, r;
	char buf[64];
	struct gp_error e;

	(void)state;
	assert_true(calib_window_format(buf, sizeof(buf), &w) > 0);
	assert_string_equal(buf, "37.066666..40.083334");
	assert_int_equal(calib_window_parse(buf, &r, "x", &e), GP_OK);
	assert_true(r.from <= w.from && r.to >= w.to);
	assert_int_equal(calib_window_format(buf, 5, &w), -1);
}

static void
test_key_values(void **state)
{
	struct gp_config c;
	char buf[CALIB_VALUE_MAX];

	(void)state;
	config_defaults(&c);
	c.workspace[0].min[0] = -0.25f;
	assert_true(calib_key_value(&c, "workspace.left.min", buf, sizeof(buf)) > 0);
	assert_string_equal(buf, "-0.25 -0.15 -0.85");
	c.finger_max[1][3] = 0.875f;
	assert_true(calib_key_value(&c, "fingers.right.max", buf, sizeof(buf)) > 0);
	assert_string_equal(buf, "1 1 1 0.875 1");
	assert_true(calib_key_value(&c, "range.waist.max", buf, sizeof(buf)) > 0);
	assert_string_equal(buf, "0.45 1.25 0.45");
	assert_int_equal(calib_key_value(&c, "fingers.bend_on", buf, sizeof(buf)), -1);
	assert_int_equal(calib_key_value(&c, "workspace.left", buf, sizeof(buf)), -1);
	assert_int_equal(calib_key_value(&c, "range.waist.max", buf, 4), -1);
	for (int i = 0; calib_key_name(i) != NULL; i++)
		assert_true(calib_key_value(&c, calib_key_name(i), buf, sizeof(buf)) > 0);
	assert_null(calib_key_name(18));
}

static void
test_keys_build(void **state)
{
	struct calib_result r;
	struct calib_keys k;
	struct gp_config c;

	(void)state;
	config_defaults(&c);
	memset(&r, 0, sizeof(r));
	r.have_workspace[1] = 1;
	r.workspace[1] = (struct cfg_box){ { 0.1f, -0.1f, -0.2f }, { 0.4f, 0.25f, 0.15f } };
	r.have_fingers[0] = 1;
	for (int f = 0; f < FINGER_COUNT; f++)
		r.finger_min[0][f] = 0.1f, r.finger_max[0][f] = 0.9f;
	calib_keys_build(&r, &c, 0, &k);
	assert_int_equal(k.n, 4);
	assert_string_equal(k.key[0], "workspace.right.min");
	assert_string_equal(k.value[0], "0.1 -0.1 -0.2");
	assert_string_equal(k.key[3], "fingers.left.max");
	assert_string_equal(k.value[3], "0.9 0.9 0.9 0.9 0.9");
	calib_keys_build(&r, &c, 1, &k);
	assert_int_equal(k.n, 14);
	assert_string_equal(k.key[13], "range.waist.max");
}

static void
write_file(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");

	assert_non_null(f);
	fputs(text, f);
	assert_int_equal(fclose(f), 0);
}

/* A saved calibration loads back, the comments stay, and --show's lines are right. */
static void
test_save_round_trip(void **state)
{
	static const char *const names[3] = { "workspace.left.min", "fingers.right.max",
		"range.waist.min" };
	struct calib_result r;
	struct calib_keys k;
	struct gp_config c, back;
	struct gp_error e;
	char path[300], text[2048];
	int line[3];
	FILE *f;
	size_t n;

	(void)state;
	snprintf(path, sizeof(path), "%s/g.conf", tmpdir);
	write_file(path, "# mine\n  [workspace.left] ; the left tower\nmin = -1 -1 -1\n"
	    "max = 1 1 1\n\n[fingers]\nbend_on = 0.7\n");
	config_defaults(&c);
	memset(&r, 0, sizeof(r));
	r.have_workspace[0] = r.have_fingers[1] = 1;
	r.workspace[0] = (struct cfg_box){ { -0.4f, -0.1f, -0.2f }, { -0.05f, 0.25f, 0.15f } };
	for (int i = 0; i < FINGER_COUNT; i++)
		r.finger_min[1][i] = 0.05f, r.finger_max[1][i] = 0.8f + 0.01f * i;
	calib_keys_build(&r, &c, 0, &k);
	assert_int_equal(config_save_keys(path, k.key, k.value, k.n, CFG_SAVE_BACKUP, &e), GP_OK);
	config_defaults(&back);
	assert_int_equal(config_load(&back, path, &e), GP_OK);
	assert_float_equal(back.workspace[0].min[0], -0.4f, 1e-6);
	assert_float_equal(back.workspace[0].max[2], 0.15f, 1e-6);
	assert_float_equal(back.finger_max[1][4], 0.84f, 1e-6);
	assert_float_equal(back.bend_on, 0.7f, 1e-6);
	f = fopen(path, "r");
	assert_non_null(f);
	n = fread(text, 1, sizeof(text) - 1, f);
	fclose(f);
	text[n] = '\0';
	assert_non_null(strstr(text, "# mine\n"));
	assert_non_null(strstr(text, "; the left tower"));
	assert_int_equal(calib_key_lines(path, names, 3, line, &e), GP_OK);
	assert_int_equal(line[0], 3);
	assert_true(line[1] > 4);
	assert_int_equal(line[2], 0);
	snprintf(path + strlen(path), sizeof(path) - strlen(path), ".bak");
	assert_int_equal(access(path, F_OK), 0);
	assert_int_equal(calib_key_lines("/nonexistent/g.conf", names, 3, line, &e), GP_EINPUT);
}

static void
test_step_time_keys(void **state)
{
	struct gp_config c;
	struct gp_error e;

	(void)state;
	config_defaults(&c);
	assert_float_equal(c.calib_time[0], 3.0f, 0);
	assert_float_equal(c.calib_time[1], 10.0f, 0);
	assert_float_equal(c.calib_time[2], 6.0f, 0);
	assert_int_equal(config_parse_string(&c, "[calibrate]\nsweep_time = 20\n", "t", &e), GP_OK);
	assert_float_equal(c.calib_time[1], 20.0f, 0);
	assert_int_not_equal(config_parse_string(&c, "[calibrate]\nrest_time = 0\n", "t", &e),
	    GP_OK);
	assert_string_equal(e.key, "calibrate.rest_time");
	assert_int_not_equal(config_parse_string(&c, "calibrate.fingers_time = 601\n", "t", &e),
	    GP_OK);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_window_parse),
		cmocka_unit_test(test_window_format),
		cmocka_unit_test(test_key_values),
		cmocka_unit_test(test_keys_build),
		cmocka_unit_test(test_save_round_trip),
		cmocka_unit_test(test_step_time_keys),
	};

	return cmocka_run_group_tests(tests, setup, teardown);
}
