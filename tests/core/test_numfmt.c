/* SPDX-License-Identifier: MIT */
/* test_numfmt.c - locale-free number text (src/core/base/numfmt.c): fixed decimals for
 * traces and headless output, and the shortest exact text for configuration files. */
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "core/base/num.h"
#include "core/base/numfmt.h"

static void
test_numfmt(void **state)
{
	char b[NUMFMT_MAX + 1];

	(void)state;
#define NF(v, d, want) do { b[numfmt_fixed(b, (v), (d))] = '\0'; assert_string_equal(b, want); } while (0)
	NF(0.0, 6, "0");
	NF(-0.0, 6, "0");
	NF(-0.0000004, 6, "0");
	NF(1.0 / 60.0, 6, "0.016667");
	NF(0.95, 6, "0.95");
	NF(-2.5, 6, "-2.5");
	NF(100.0, 6, "100");
	NF(0.000001, 6, "0.000001");
	NF(0.0000005, 6, "0.000001");
	NF(123456.789, 2, "123456.79");
	NF(7.0, 0, "7");
	NF(1e300, 6, "4611686018427387904");
	NF(NAN, 6, "null");
#undef NF
}

/* Shortest text that reads back exactly, as a float or a double. */
static void
test_numfmt_shortest(void **state)
{
	static const double hard[] = { 1e-7, -3.0e-12, 0.1, 1.0 / 3.0, 123456789.0, 0.7f,
		6.02e23, -1e-30, 9.999999e-5, 1.0 / 60.0, 5e-324, 1.7976931348623157e308,
		4.2e15, 0.30000001192092896 };
	char b[NUMFMT_MAX + 1];
	double back;

	(void)state;
#define NS(v, f, want) do { b[numfmt_shortest(b, (v), (f))] = '\0'; \
	assert_string_equal(b, want); } while (0)
	NS(0.0, 1, "0");
	NS(-0.0, 0, "0");
	NS(0.1, 1, "0.1");
	NS(0.1f, 1, "0.1");
	NS(-2.5, 0, "-2.5");
	NS(1000.0, 1, "1000");
	NS(1e-7, 1, "0.0000001");
	NS(1e-7, 0, "0.0000001");
	NS(1e-12, 1, "1e-12");
	NS(-2.5e-10, 0, "-2.5e-10");
	NS(0.3f, 0, "3.000000119e-01");  /* the float's value needs 17 digits as a double: 10 */
	NS(1e22, 0, "1e+22");
	NS(9.9999999e-8, 1, "0.0000001");  /* the same float as 1e-7 */
	NS(9.9999999e-8, 0, "9.9999999e-08");
	NS(INFINITY, 1, "null");
#undef NS
	for (size_t i = 0; i < sizeof(hard) / sizeof(hard[0]); i++)
		for (int f = 0; f < 2; f++) {
			double v = f ? (double)(float)hard[i] : hard[i];
			int n = numfmt_shortest(b, v, f);

			if (f && !isfinite((float)hard[i]))
				continue;
			assert_true(n > 0 && n <= NUMFMT_MAX);
			b[n] = '\0';
			assert_int_equal(num_parse_str(b, &back), NUM_OK);
			if (f)
				assert_true((float)back == (float)v);
			else if (back != v)
				/* more than 10 significant digits: within 1e-9 relative */
				assert_true(fabs(back - v) <= 1e-9 * fabs(v));
		}
}

/* numfmt_fixed6 must print exactly numfmt_fixed's 6-decimal text (headless output's
 * promise of the same bytes as before).  tests/cmd/test_replay_numbers.c covers every
 * number the committed traces print; this covers the rest of the number line. */
static long fixed6_checked;

static void
same6(double v)
{
	char fast[NUMFMT_MAX + 1], ref[NUMFMT_MAX + 1];
	int nf, nr;

	memset(fast, 'x', sizeof(fast));
	nf = numfmt_fixed6(fast, v);
	nr = numfmt_fixed(ref, v, 6);
	assert_true(nf > 0 && nf <= NUMFMT_MAX);
	fast[nf] = '\0';
	ref[nr] = '\0';
	if (nf != nr || memcmp(fast, ref, (size_t)nr) != 0)
		fail_msg("%a (%.17g) printed as '%s', the reference '%s'", v, v, fast, ref);
	fixed6_checked++;
}

/* v and its neighbours a few ulps either side, both signs. */
static void
around(double v)
{
	double lo = v, hi = v;

	same6(v);
	same6(-v);
	for (int i = 0; i < 3; i++) {
		lo = nextafter(lo, -INFINITY);
		hi = nextafter(hi, INFINITY);
		same6(lo);
		same6(hi);
		same6(-lo);
		same6(-hi);
	}
}

static uint64_t
next_rand(uint64_t *s) /* xorshift64: the same sweep on every machine */
{
	*s ^= *s << 13;
	*s ^= *s >> 7;
	*s ^= *s << 17;
	return *s;
}

static void
test_fixed6_edges(void **state)
{
	static const double edge[] = { 0.0, 5e-324, 2.2250738585072009e-308, DBL_MIN, DBL_MAX,
		FLT_MIN, FLT_TRUE_MIN, FLT_MAX, 1e-7, 4e-7, 5e-7, 6e-7, 1e-6, 1.5e-6, 0.5, 1.0,
		1.0 / 60.0, 0.95f, 0.7f, 9.9999995, 9.999999, 99.9999995, 999.9999995,
		4611686018427.387904, 4611686018427.3877, 9007199254.740992, 1e15, 1e16, 1e20,
		4611686018427387904.0, 9.2233720368547758e18, 1.8446744073709552e19, 1e300 };
	char b[NUMFMT_MAX + 1];

	(void)state;
	fixed6_checked = 0;
	for (size_t i = 0; i < sizeof(edge) / sizeof(edge[0]); i++)
		around(edge[i]);
	/* every power of ten and the integers either side, where the digit count changes */
	for (double p = 1e-9; p < 1e22; p *= 10)
		for (int d = -1; d <= 1; d++)
			around(p + d);
	same6(INFINITY);
	same6(-INFINITY);
	same6(NAN);
	same6(-NAN);
	b[numfmt_fixed6(b, -0.0)] = '\0';
	assert_string_equal(b, "0");
	b[numfmt_fixed6(b, -0.0000004)] = '\0';
	assert_string_equal(b, "0");
	b[numfmt_fixed6(b, -12.3400004)] = '\0';
	assert_string_equal(b, "-12.34");
	b[numfmt_fixed6(b, NAN)] = '\0';
	assert_string_equal(b, "null");
	/* the rounding ties: m + 0.5 millionths, where half away from zero decides */
	for (long m = 0; m < 300000; m++)
		around(((double)m + 0.5) / 1e6);
	for (long m = 1; m < 40; m++)
		around(((double)m * 987654321.0 + 0.5) / 1e6);
	assert_true(fixed6_checked > 300000L * 14);
}

static void
test_fixed6_sweep(void **state)
{
	uint64_t s = 0x9e3779b97f4a7c15u;

	(void)state;
	fixed6_checked = 0;
	/* every scaled integer of the inline path (u < 10^7: |v| < 10), each table entry and
	 * digit pair in every combination; the negatives at a stride */
	for (long u = 0; u < 10000000; u++) {
		same6((double)u / 1e6);
		if (u % 7 == 0)
			same6(-(double)u / 1e6);
	}
	/* floats (every pose number is one) across all exponents: every 1021st bit pattern */
	for (uint64_t i = 0; i < (1ull << 32); i += 1021) {
		uint32_t bits = (uint32_t)i;
		float f;

		memcpy(&f, &bits, sizeof(f));
		same6(f);
	}
	for (int i = 0; i < 1000000; i++) {
		uint64_t bits = next_rand(&s);
		double d;

		memcpy(&d, &bits, sizeof(d)); /* any double, NaNs included */
		same6(d);
		/* values of the size a pose, a time or a clip time has */
		same6((double)(int64_t)(next_rand(&s) >> 20) / 1099511627776.0);
		same6((float)((double)(int64_t)(next_rand(&s) >> 40) / 1048576.0));
		/* times: a frame count over a rate */
		same6((double)(next_rand(&s) % 10000000u) / (double)(1 + next_rand(&s) % 240u));
	}
	assert_true(fixed6_checked > 19000000L);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_numfmt),
		cmocka_unit_test(test_numfmt_shortest),
		cmocka_unit_test(test_fixed6_edges),
		cmocka_unit_test(test_fixed6_sweep),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
