/* SPDX-License-Identifier: MIT */
/* test_liveclock.c - the live clock (src/core/step/liveclock.c): a step on each sample, the
 * hands of one arrival in one step, the jitter taken out of regular arrivals, step times
 * that never go back, idle steps. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include "core/step/liveclock.h"

/* Feed one arrival (the sides in mask at time t) as the loop does; returns the number of
 * steps it caused and the last step's time and dt. */
static int
arrive(struct lclock *c, unsigned mask, double t, double *at, double *dt)
{
	int n = 0;

	for (int side = 0; side < 2; side++) {
		if (!(mask & (1u << side)))
			continue;
		if (lclock_arrive(c, side, t)) {
			*dt = lclock_step(c, at);
			n++;
			assert_int_equal(lclock_arrive(c, side, t), 0);
		}
	}
	return n;
}

static void
test_step_per_sample(void **state)
{
	struct lclock c;
	double at = -1, dt = -1;

	(void)state;
	lclock_init(&c, 0.0, 1.0 / 60);
	assert_false(lclock_waiting(&c));
	assert_true(lclock_step(&c, &at) < 0.0);
	/* both hands at once: one step */
	assert_int_equal(arrive(&c, 3, 0.010, &at, &dt), 0);
	assert_true(lclock_waiting(&c));
	dt = lclock_step(&c, &at);
	assert_float_equal(at, 0.010, 1e-12);
	assert_float_equal(dt, 0.010, 1e-12);
	/* three left samples drained by one poll: the first two are stepped as the next
	 * comes, the last at the end of the poll */
	assert_int_equal(arrive(&c, 1, 0.020, &at, &dt), 0);
	assert_int_equal(arrive(&c, 1, 0.030, &at, &dt), 1);
	assert_float_equal(at, 0.020, 1e-12);
	assert_int_equal(arrive(&c, 1, 0.040, &at, &dt), 1);
	dt = lclock_step(&c, &at);
	assert_true(dt >= 0.0);
	assert_int_equal(c.sample_steps, 4);
	assert_int_equal(c.idle_steps, 0);
}

static void
test_never_back(void **state)
{
	struct lclock c;
	double at, dt;

	(void)state;
	lclock_init(&c, 0.0, 1.0 / 60);
	arrive(&c, 1, 0.050, &at, &dt);
	lclock_step(&c, &at);
	/* the other tower's report, read later but older */
	arrive(&c, 2, 0.045, &at, &dt);
	dt = lclock_step(&c, &at);
	assert_float_equal(dt, 0.0, 0.0);
	assert_float_equal(at, 0.050, 1e-12);
}

/* 60 Hz arrivals with +-2 ms of jitter: the step intervals stay within 0.5 ms of the
 * period once the period is learnt, where the arrival intervals spread over 8 ms. */
static void
test_jitter(void **state)
{
	struct lclock c;
	double at, dt, prev = 0.0, worst = 0.0;
	unsigned long x = 12345;

	(void)state;
	lclock_init(&c, 0.0, 1.0 / 60);
	for (int k = 1; k <= 600; k++) {
		double j;

		x = x * 6364136223846793005ul + 1442695040888963407ul;
		j = ((double)(x >> 11) / 9007199254740992.0 * 2.0 - 1.0) * 0.002;
		arrive(&c, 3, k / 60.0 + j, &at, &dt);
		dt = lclock_step(&c, &at);
		assert_true(at >= prev);
		if (k > 120 && fabs(dt - 1.0 / 60) > worst)
			worst = fabs(dt - 1.0 / 60);
		/* the step time stays near the arrival time: no drift */
		if (k > 120)
			assert_true(fabs(at - k / 60.0) < 0.003);
		prev = at;
	}
	assert_true(worst < 0.0005);
	/* a gap, then a burst: taken at the arrival times */
	arrive(&c, 3, 20.0, &at, &dt);
	dt = lclock_step(&c, &at);
	assert_float_equal(at, 20.0, 1e-12);
}

static void
test_idle(void **state)
{
	struct lclock c;
	double at, dt;

	(void)state;
	lclock_init(&c, 0.0, 0.02);
	arrive(&c, 1, 1.0, &at, &dt);
	lclock_step(&c, &at);
	assert_float_equal(lclock_idle_due(&c), 1.0 + LCLOCK_IDLE_GAP, 1e-12);
	assert_true(lclock_idle(&c, 1.05, &at) < 0.0);
	dt = lclock_idle(&c, 1.0 + LCLOCK_IDLE_GAP, &at);
	assert_float_equal(dt, LCLOCK_IDLE_GAP, 1e-12);
	/* then at the fixed rate */
	assert_float_equal(lclock_idle_due(&c), 1.0 + LCLOCK_IDLE_GAP + 0.02, 1e-12);
	dt = lclock_idle(&c, 1.0 + LCLOCK_IDLE_GAP + 0.021, &at);
	assert_float_equal(dt, 0.021, 1e-9);
	assert_int_equal(c.idle_steps, 2);
	/* a sample ends the idling */
	arrive(&c, 2, 1.2, &at, &dt);
	dt = lclock_step(&c, &at);
	assert_true(dt >= 0.0);
	assert_float_equal(lclock_idle_due(&c), at + LCLOCK_IDLE_GAP, 1e-12);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_step_per_sample),
		cmocka_unit_test(test_never_back),
		cmocka_unit_test(test_jitter),
		cmocka_unit_test(test_idle),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
