/* test_num.c - locale-independent number parsing (src/core/num.c). */
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "core/num.h"

static double
parse_ok(const char *s)
{
	double v = 12345.0;

	assert_int_equal(num_parse_str(s, &v), NUM_OK);
	return v;
}

static void
test_forms(void **state)
{
	(void)state;
	assert_true(parse_ok("0") == 0.0);
	assert_true(parse_ok("-2.6667") == -2.6667);
	assert_true(parse_ok(".03333") == 0.03333);
	assert_true(parse_ok("5.") == 5.0);
	assert_true(parse_ok("+1.5") == 1.5);
	assert_true(parse_ok("5.1072e-06") == 5.1072e-06);
	assert_true(parse_ok("2.36234e-013") == 2.36234e-13);
	assert_true(parse_ok("9.27476E-16") == 9.27476E-16);
	assert_true(parse_ok("1e300") == 1e300);
	assert_true(parse_ok("4.9e-324") == 4.9e-324);
	assert_true(parse_ok("1e-400") == 0.0);
	double z = parse_ok("-0.000000");
	assert_true(z == 0.0 && signbit(z));
}

static void
test_correct_rounding(void **state)
{
	/* the slow path must agree with strtod, digit for digit */
	static const char *cases[] = {
		"0.1", "123456789012345678901234567890", "3.141592653589793238462643383279",
		"1.7976931348623157e308", "2.2250738585072014e-308", "9007199254740993",
		"0.000000000000000000000000000001", "1234567.891011121314151617", "7e22", "7e23",
	};

	(void)state;
	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++)
		assert_true(parse_ok(cases[i]) == strtod(cases[i], NULL));
}

static void
test_rejects(void **state)
{
	double v;

	(void)state;
	assert_int_equal(num_parse_str("nan", &v), NUM_NOT_NUMBER);
	assert_int_equal(num_parse_str("inf", &v), NUM_NOT_NUMBER);
	assert_int_equal(num_parse_str("-", &v), NUM_NOT_NUMBER);
	assert_int_equal(num_parse_str(".", &v), NUM_NOT_NUMBER);
	assert_int_equal(num_parse_str("1.2.3", &v), NUM_NOT_NUMBER);
	assert_int_equal(num_parse_str("0x10", &v), NUM_NOT_NUMBER);
	assert_int_equal(num_parse_str("1e", &v), NUM_NOT_NUMBER);
	assert_int_equal(num_parse_str("1e999", &v), NUM_RANGE);
	assert_int_equal(num_parse_str("", &v), NUM_NOT_NUMBER);
}

static void
test_bounded_by_end(void **state)
{
	const char s[] = "12345";
	const char *stop;
	double v;

	(void)state;
	assert_int_equal(num_parse(s, s + 3, &v, &stop), NUM_OK);
	assert_true(v == 123.0);
	assert_ptr_equal(stop, s + 3);
}

static void
test_comma_locale(void **state)
{
	(void)state;
	/* a locale whose decimal point is ',' must not change the result */
	if (setlocale(LC_NUMERIC, "de_DE.UTF-8") == NULL &&
	    setlocale(LC_NUMERIC, "fr_FR.UTF-8") == NULL) {
		print_message("SKIP: no comma-decimal locale installed\n");
		skip();
	}
	assert_true(parse_ok("1.5") == 1.5);
	assert_true(parse_ok("3.141592653589793238462643383279") == 3.141592653589793);
	setlocale(LC_NUMERIC, "C");
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_forms),
		cmocka_unit_test(test_correct_rounding),
		cmocka_unit_test(test_rejects),
		cmocka_unit_test(test_bounded_by_end),
		cmocka_unit_test(test_comma_locale),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
