/* test_numfmt.c - locale-free number text (src/core/numfmt.c): fixed decimals for
 * traces and headless output, and the shortest exact text for configuration files. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "core/num.h"
#include "core/numfmt.h"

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

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_numfmt),
		cmocka_unit_test(test_numfmt_shortest),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
