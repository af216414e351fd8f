/* SPDX-License-Identifier: MIT */
/* test_editdist.c - the one edit distance of every "did you mean" (src/core/base/editdist.c). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "core/base/editdist.h"

static void
test_edits(void **state)
{
	(void)state;
	assert_int_equal(gp_edit_distance("waist", "waist"), 0);
	assert_int_equal(gp_edit_distance("", "abc"), 3);
	assert_int_equal(gp_edit_distance("abc", ""), 3);
	assert_int_equal(gp_edit_distance("replay", "replya"), 1);     /* a swap is one edit */
	assert_int_equal(gp_edit_distance("wiast", "waist"), 1);
	assert_int_equal(gp_edit_distance("bhv", "bvh"), 1);
	assert_int_equal(gp_edit_distance("headles", "headless"), 1);  /* insert */
	assert_int_equal(gp_edit_distance("headlesss", "headless"), 1); /* delete */
	assert_int_equal(gp_edit_distance("p6", "p5"), 1);              /* change */
	assert_int_equal(gp_edit_distance("calbrate", "calibrate"), 1);
	assert_int_equal(gp_edit_distance("kitten", "sitting"), 3);
	/* OSA, not full Damerau: a swapped pair is not edited again */
	assert_int_equal(gp_edit_distance("ca", "abc"), 3);
}

static void
test_case_and_length(void **state)
{
	char long_a[GP_EDIT_MAX + 2], long_b[GP_EDIT_MAX + 2];

	(void)state;
	assert_int_equal(gp_edit_distance("DEMO", "demo"), 0);
	assert_int_equal(gp_edit_distance("LeftHnad", "lefthand"), 1);
	memset(long_a, 'a', sizeof(long_a) - 1);
	long_a[sizeof(long_a) - 1] = '\0';
	memcpy(long_b, long_a, sizeof(long_b));
	assert_int_equal(gp_edit_distance(long_a, long_b), GP_EDIT_MAX);
	long_a[GP_EDIT_MAX] = '\0';
	long_b[GP_EDIT_MAX] = '\0';
	long_b[0] = 'b';
	assert_int_equal(gp_edit_distance(long_a, long_b), 1);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_edits),
		cmocka_unit_test(test_case_and_length),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
