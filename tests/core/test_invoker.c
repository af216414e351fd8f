/* SPDX-License-Identifier: MIT */
/* test_invoker.c - who sudo runs glovepup for (src/core/base/invoker.c): the decision from
 * the real uid, SUDO_UID/SUDO_GID/SUDO_USER and the passwd entry.  Acting as the user is
 * tested for real, as root, in tests/cli/sudo.sh. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "core/base/invoker.h"

static void
test_sudo_user(void **state)
{
	struct gp_invoker iv;

	(void)state;
	assert_int_equal(gp_invoker_from(0, "1000", "1001", "ann", "ann", "/home/ann/", &iv), 1);
	assert_int_equal(iv.uid, 1000);
	assert_int_equal(iv.gid, 1001);
	assert_string_equal(iv.home, "/home/ann");  /* trailing slashes cut */
	assert_int_equal(gp_invoker_from(0, "65534", "65534", "nobody", "nobody", "/", &iv), 1);
	assert_string_equal(iv.home, "/");
}

static void
test_not_sudo(void **state)
{
	struct gp_invoker iv;

	(void)state;
	/* not root: a setuid copy, or an ordinary user who set the variables */
	assert_int_equal(gp_invoker_from(1000, "1000", "1000", "ann", "ann", "/home/ann", &iv), 0);
	/* a variable missing */
	assert_int_equal(gp_invoker_from(0, NULL, "1000", "ann", "ann", "/home/ann", &iv), 0);
	assert_int_equal(gp_invoker_from(0, "1000", NULL, "ann", "ann", "/home/ann", &iv), 0);
	assert_int_equal(gp_invoker_from(0, "1000", "1000", NULL, "ann", "/home/ann", &iv), 0);
	/* sudo run by root itself */
	assert_int_equal(gp_invoker_from(0, "0", "0", "root", "root", "/root", &iv), 0);
	/* no passwd entry, a name that does not match it, a relative home */
	assert_int_equal(gp_invoker_from(0, "1000", "1000", "ann", NULL, NULL, &iv), 0);
	assert_int_equal(gp_invoker_from(0, "1000", "1000", "bob", "ann", "/home/ann", &iv), 0);
	assert_int_equal(gp_invoker_from(0, "1000", "1000", "ann", "ann", "home/ann", &iv), 0);
	assert_int_equal(gp_invoker_from(0, "1000", "1000", "ann", "ann", "", &iv), 0);
}

static void
test_bad_ids(void **state)
{
	static const char *const bad[] = { "", "-1", "+5", " 5", "5 ", "1e3", "0x10",
	    "12345678901", "4294967295", "10a" };
	struct gp_invoker iv;

	(void)state;
	for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
		assert_int_equal(gp_invoker_from(0, bad[i], "1000", "ann", "ann", "/h", &iv), 0);
		assert_int_equal(gp_invoker_from(0, "1000", bad[i], "ann", "ann", "/h", &iv), 0);
	}
	assert_int_equal(gp_invoker_from(0, "4294967294", "7", "ann", "ann", "/h", &iv), 1);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_sudo_user),
		cmocka_unit_test(test_not_sudo),
		cmocka_unit_test(test_bad_ids),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
