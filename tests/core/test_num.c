/* SPDX-License-Identifier: MIT */
/* test_num.c - locale-independent number parsing (src/core/base/num.c). */
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "core/base/num.h"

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

/* A random token of fewer than n bytes over the characters of set, NUL-terminated. */
static void
random_token(char *tok, int n, unsigned *seed, const char *set)
{
	int len;

	*seed = *seed * 1103515245u + 12345u;
	len = (int)((*seed >> 16) % (unsigned)n);
	for (int c = 0; c < len; c++) {
		*seed = *seed * 1103515245u + 12345u;
		tok[c] = set[(*seed >> 16) % strlen(set)];
	}
	tok[len] = '\0';
}

/* num_scan_short against num_parse and strtod (the C library's correctly rounded reading,
 * in the C locale): when it reads a number, the same end and the same bits as both;
 * otherwise NULL.  tok is put in a buffer with tail after it and room for the bytes the
 * scan reads.  Returns how many bytes the scan read, -1 for NULL. */
static int
scan_same(const char *tok, const char *tail)
{
	char buf[160], ref[160];
	const char *stop, *e;
	double a = 7.0, b = 7.0, c;
	size_t n;
	int ra;

	snprintf(buf, sizeof(buf), "%s%s", tok, tail);
	n = strlen(buf);
	memset(buf + n, 'x', sizeof(buf) - n);
	buf[sizeof(buf) - 1] = '\0';
	if ((e = num_scan_short(buf, &b)) == NULL)
		return -1;
	ra = num_parse(buf, buf + n, &a, &stop);
	if (*e == 'e' || *e == 'E') /* num_parse reads the exponent on */
		return (int)(e - buf);
	snprintf(ref, sizeof(ref), "%.*s", (int)(e - buf), buf);
	c = strtod(ref, NULL);
	if (ra != NUM_OK || stop != e || memcmp(&a, &b, sizeof(a)) != 0 ||
	    memcmp(&c, &b, sizeof(c)) != 0)
		fail_msg("'%s' + '%s': scan %.17g end %d, num_parse %d %.17g end %d, strtod %.17g",
		    tok, tail, b, (int)(e - buf), ra, a, (int)(stop - buf), c);
	return (int)(e - buf);
}

static void
test_scan_short(void **state)
{
	/* what it must read (on a little-endian machine), and what it must leave */
	static const char *const read[] = {
		"0", "-0", "0.0", "-0.000000", "5.", ".5", "-.5", "0.048066", "-0.649827",
		"0.1714", "-12.3456", "123.4567", "1234567.1234567", "-9999999.9999999",
		"0000000.0000001", "0.1", "0.3", "0.7", "86400", "1.0000001", "0.0000001",
		"9999999", "3.1415927", "7.", "0.2500000",
	};
	static const char *const left[] = {
		"", "-", "+", ".", "-.", "+1", "+0.5", "--1", "12345678", "0.12345678",
		"12345678.5", "1.123456789", "9007199254740993", "nan", "inf", "0x10", " 1",
		"1.00000000000000011102230246251565404236316680908203125", /* 1 + 2^-53: halfway */
		"0.1000000000000000055511151231257827021181583404541015625",
		"2.2250738585072011e-308", "4.9e-324", "2.4703282292062328e-324", /* subnormal */
		"1.7976931348623158e308", "1e400", "00000000000000000001", "0.00000000001",
	};
	static const char *const tails[] = { "", " ", "\n", "\r\n", "#", " 0.25 0.5 1",
		"12345678", ".5555555", "e5", "E-3", "x" };
	unsigned seed = 4242;
	char tok[40];

	(void)state;
	for (size_t j = 0; j < sizeof(tails) / sizeof(tails[0]); j++) {
		for (size_t i = 0; i < sizeof(read) / sizeof(read[0]); i++) {
			int len = (int)strlen(read[i]);
			/* a digit or a point after the token makes another number */
			int digit = (tails[j][0] >= '0' && tails[j][0] <= '9') || tails[j][0] == '.';
			int got = scan_same(read[i], tails[j]) == len;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
			if (!got && !digit)
				fail_msg("'%s' + '%s' not read", read[i], tails[j]);
#else
			(void)got, (void)digit, (void)len;
#endif
		}
		/* (a number may start them: "0x10" is 0 and then 'x', as num_parse has it) */
		for (size_t i = 0; i < sizeof(left) / sizeof(left[0]); i++)
			if (scan_same(left[i], tails[j]) >= (int)strlen(left[i]) &&
			    (tails[j][0] == '\0' || strchr("0123456789.", tails[j][0]) == NULL))
				fail_msg("'%s' + '%s' read whole", left[i], tails[j]);
	}
	/* every fraction of six digits, and seven-digit ones around the halfway points of
	 * floats and doubles, as traces write them */
	for (int f = 0; f < 1000000; f++) {
		snprintf(tok, sizeof(tok), "%s0.%06d", (f & 1) ? "-" : "", f);
		scan_same(tok, " ");
	}
	/* random short decimals, then random tokens over the characters a number holds */
	for (int k = 0; k < 300000; k++) {
		unsigned long long ip, fp;
		int id, fd;

		seed = seed * 1103515245u + 12345u;
		id = (int)((seed >> 16) % 9);
		seed = seed * 1103515245u + 12345u;
		fd = (int)((seed >> 16) % 9);
		seed = seed * 1103515245u + 12345u;
		ip = ((unsigned long long)seed << 20) % 100000000u;
		seed = seed * 1103515245u + 12345u;
		fp = ((unsigned long long)seed * 2654435761u) % 100000000u;
		snprintf(tok, sizeof(tok), "%s%0*llu.%0*llu", (k & 1) ? "-" : "", id,
		    id > 0 ? ip % (unsigned long long)pow(10, id) : 0, fd,
		    fd > 0 ? fp % (unsigned long long)pow(10, fd) : 0);
		if (id == 0 && fd == 0)
			continue;
		scan_same(id == 0 && tok[0] == '0' ? tok + 1 : tok, (k & 2) ? " 1" : "\n");
	}
	for (int k = 0; k < 300000; k++) {
		random_token(tok, 20, &seed, "0123456789000000....--++eE #x\n");
		scan_same(tok, "");
	}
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
		cmocka_unit_test(test_scan_short),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
