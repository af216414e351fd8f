/* SPDX-License-Identifier: MIT */
/* num.c - locale-independent decimal parsing.
 *
 * Fast path (Clinger): with at most 19 significant digits the mantissa m is an exact
 * uint64; when m < 2^53 and the decimal exponent e has |e| <= 22, both m and 10^|e| are
 * exact doubles, so one IEEE multiply or divide gives the correctly rounded result.  That
 * covers every number in real BVH and trace files.  Anything else goes to strtod() on a
 * copy of the token whose '.' is replaced by the current locale's decimal point, so the
 * result is still correctly rounded and still independent of LC_NUMERIC. */
#include "core/base/num.h"

#include <errno.h>
#include <locale.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

static const double pow10_exact[23] = {
	1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11,
	1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22
};

static int
is_digit(char c)
{
	return c >= '0' && c <= '9';
}

static int
slow_path(const char *s, size_t len, double *out)
{
	char buf[NUM_TOKEN_MAX + 16];
	const char *dp = localeconv()->decimal_point;
	size_t dpl = strlen(dp), o = 0;
	char *endp;
	double v;

	for (size_t i = 0; i < len; i++) {
		if (s[i] == '.') {
			memcpy(buf + o, dp, dpl);
			o += dpl;
		} else {
			buf[o++] = s[i];
		}
	}
	buf[o] = '\0';
	errno = 0;
	v = strtod(buf, &endp);
	if (endp != buf + o)
		return NUM_NOT_NUMBER;
	if (errno == ERANGE && isinf(v))
		return NUM_RANGE;
	*out = v;
	return NUM_OK;
}

int
num_parse(const char *s, const char *end, double *out, const char **stop)
{
	const char *p = s, *start = s;
	int neg = 0, ndig = 0, exact = 1;
	uint64_t m = 0;
	long e10 = 0;

	if (p < end && (*p == '+' || *p == '-'))
		neg = (*p++ == '-');
	/* integer part */
	for (; p < end && is_digit(*p); p++, ndig++) {
		if (m < UINT64_C(1000000000000000000))
			m = m * 10 + (uint64_t)(*p - '0');
		else {
			e10++;
			if (*p != '0')
				exact = 0;
		}
	}
	if (p < end && *p == '.') {
		p++;
		for (; p < end && is_digit(*p); p++, ndig++) {
			if (m < UINT64_C(1000000000000000000)) {
				m = m * 10 + (uint64_t)(*p - '0');
				e10--;
			} else if (*p != '0') {
				exact = 0;
			}
		}
	}
	if (ndig == 0)
		return NUM_NOT_NUMBER;
	if (p < end && (*p == 'e' || *p == 'E')) {
		const char *q = p + 1;
		int eneg = 0;
		long ev = 0;

		if (q < end && (*q == '+' || *q == '-'))
			eneg = (*q++ == '-');
		if (q < end && is_digit(*q)) {
			for (; q < end && is_digit(*q); q++)
				if (ev < 100000)
					ev = ev * 10 + (*q - '0');
			e10 += eneg ? -ev : ev;
			p = q;
		}
		/* "1e" or "1e+" without digits: the number ends before the 'e' */
	}
	if ((size_t)(p - start) > NUM_TOKEN_MAX)
		return NUM_TOO_LONG;
	*stop = p;
	if (exact && m < (UINT64_C(1) << 53) && e10 >= -22 && e10 <= 22) {
		double v = (double)m;

		v = e10 < 0 ? v / pow10_exact[-e10] : v * pow10_exact[e10];
		*out = neg ? -v : v;
		return NUM_OK;
	}
	if (m == 0) {
		*out = neg ? -0.0 : 0.0;
		return NUM_OK;
	}
	return slow_path(start, (size_t)(p - start), out);
}

int
num_parse_str(const char *s, double *out)
{
	const char *end, *stop;
	int rc;

	while (*s == ' ' || *s == '\t')
		s++;
	end = s + strlen(s);
	while (end > s && (end[-1] == ' ' || end[-1] == '\t' || end[-1] == '\r' || end[-1] == '\n'))
		end--;
	rc = num_parse(s, end, out, &stop);
	if (rc == NUM_OK && stop != end)
		return NUM_NOT_NUMBER;
	return rc;
}
