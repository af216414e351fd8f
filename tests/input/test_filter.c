/* SPDX-License-Identifier: MIT */
/* test_filter.c - the 1-euro filter (src/input/filter.c): exact first steps, lag falling
 * with beta, jitter suppression at rest, and degenerate time steps. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include "input/filter.h"

static void
test_first_steps_exact(void **state)
{
	struct one_euro_param p = { 1.0f, 0.0f, 1.0f };
	struct one_euro f;
	double tau = 1.0 / (2 * 3.14159265358979323846), a = 1.0 / (1.0 + tau / 0.01);

	(void)state;
	one_euro_reset(&f);
	assert_float_equal(one_euro_step(&f, &p, 5.0, 0.01), 5.0, 1e-12);
	assert_float_equal(one_euro_step(&f, &p, 5.0, 0.01), 5.0, 1e-12);
	/* beta 0: a plain exponential smoother at mincutoff */
	assert_float_equal(one_euro_step(&f, &p, 6.0, 0.01), 5.0 + a, 1e-9);
	assert_float_equal(one_euro_step(&f, &p, 6.0, 0.01), 5.0 + a + a * (1 - a), 1e-9);
}

static double
ramp_lag(float beta)
{
	struct one_euro_param p = { 1.0f, beta, 1.0f };
	struct one_euro f;
	double y = 0;

	one_euro_reset(&f);
	for (int i = 0; i <= 100; i++)
		y = one_euro_step(&f, &p, 0.5 * i * 0.025, 0.025);
	return 0.5 * 100 * 0.025 - y;
}

static void
test_beta_cuts_lag(void **state)
{
	double l0 = ramp_lag(0.0f), l1 = ramp_lag(1.0f), l10 = ramp_lag(10.0f);

	(void)state;
	assert_true(l0 > 0.05);
	assert_true(l1 < l0);
	assert_true(l10 < l1);
	assert_true(l10 < 0.02);
}

static void
test_jitter_at_rest(void **state)
{
	struct one_euro_param p = { 1.0f, 0.5f, 1.0f };
	struct one_euro f;
	double worst = 0;

	(void)state;
	one_euro_reset(&f);
	/* +-2 mm alternating jitter at 40 Hz around 0.5 m */
	for (int i = 0; i < 200; i++) {
		double y = one_euro_step(&f, &p, 0.5 + (i % 2 ? 0.002 : -0.002), 0.025);

		if (i > 50)
			worst = fmax(worst, fabs(y - 0.5));
	}
	assert_true(worst < 0.0006);
}

static void
test_degenerate(void **state)
{
	struct one_euro_param p = { 1.0f, 0.5f, 1.0f }, off = { 0.0f, 0.0f, 0.0f };
	struct one_euro f;

	(void)state;
	one_euro_reset(&f);
	assert_float_equal(one_euro_step(&f, &p, 1.0, 0.0), 1.0, 0);
	assert_float_equal(one_euro_step(&f, &p, 2.0, 0.0), 1.0, 0);
	assert_float_equal(one_euro_step(&f, &p, 2.0, -1.0), 1.0, 0);
	assert_float_equal(one_euro_step(&f, &p, NAN, 0.01), 1.0, 0);
	assert_float_equal(one_euro_step(&f, &p, 2.0, INFINITY), 1.0, 0);
	assert_true(one_euro_step(&f, &p, 2.0, 0.01) > 1.0);
	assert_float_equal(one_euro_step(&f, &off, 7.0, 0.01), 7.0, 0);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_first_steps_exact),
		cmocka_unit_test(test_beta_cuts_lag),
		cmocka_unit_test(test_jitter_at_rest),
		cmocka_unit_test(test_degenerate),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
