/* SPDX-License-Identifier: MIT */
/* numfmt.c - locale-free fixed-point formatting (see numfmt.h).
 *
 * Why not snprintf("%.6f"): it follows LC_NUMERIC (the TUI sets the locale for ncursesw),
 * and it costs about 200 ns per number, while headless output prints 150 numbers a frame.
 * Here the value is scaled to an integer once and its digits are written right to left.
 * numfmt_fixed6 (numfmt.h, inline) is headless output's faster spelling of the same text
 * with 6 decimals; numfmt_fixed stays the plain reference the tests compare it with. */
#include "core/base/numfmt.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "core/base/num.h"

static const double pow10_tab[10] = {
	1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9
};

/* Digits of u, most significant first, into buf; returns the count. */
static int
put_uint(char *buf, uint64_t u)
{
	char tmp[24];
	int n = 0;

	do {
		tmp[n++] = (char)('0' + u % 10);
		u /= 10;
	} while (u != 0);
	for (int i = 0; i < n; i++)
		buf[i] = tmp[n - 1 - i];
	return n;
}

/* numfmt_fixed6's tables, spelt out by macros: NF_10(a, b) is a b "0" to a b "9". */
#define NF_10(a, b) a b "0", a b "1", a b "2", a b "3", a b "4", a b "5", a b "6", \
	a b "7", a b "8", a b "9"
#define NF_100(a) NF_10(a, "0"), NF_10(a, "1"), NF_10(a, "2"), NF_10(a, "3"), \
	NF_10(a, "4"), NF_10(a, "5"), NF_10(a, "6"), NF_10(a, "7"), NF_10(a, "8"), \
	NF_10(a, "9")
#define NF_1000(a) NF_100(a "0"), NF_100(a "1"), NF_100(a "2"), NF_100(a "3"), \
	NF_100(a "4"), NF_100(a "5"), NF_100(a "6"), NF_100(a "7"), NF_100(a "8"), \
	NF_100(a "9")
/* lengths of "i.f0" to "i.f9" without trailing zeros: f = 0, then f = 1..9 */
#define NF_LEN0 1, 4, 4, 4, 4, 4, 4, 4, 4, 4
#define NF_LENF 3, 4, 4, 4, 4, 4, 4, 4, 4, 4
#define NF_LEN100 NF_LEN0, NF_LENF, NF_LENF, NF_LENF, NF_LENF, NF_LENF, NF_LENF, NF_LENF, \
	NF_LENF, NF_LENF
/* trailing zeros of 10, 100, 1000 four-digit groups whose first, or first two or three,
 * digits are zero: k for the group's first entry (its higher digits decide), then what
 * the lower digits alone give */
#define NF_TZ10(k) k, 0, 0, 0, 0, 0, 0, 0, 0, 0
#define NF_TZ100(k) NF_TZ10(k), NF_TZ10(1), NF_TZ10(1), NF_TZ10(1), NF_TZ10(1), \
	NF_TZ10(1), NF_TZ10(1), NF_TZ10(1), NF_TZ10(1), NF_TZ10(1)
#define NF_TZ1000(k) NF_TZ100(k), NF_TZ100(2), NF_TZ100(2), NF_TZ100(2), NF_TZ100(2), \
	NF_TZ100(2), NF_TZ100(2), NF_TZ100(2), NF_TZ100(2), NF_TZ100(2)

/* each entry is exactly its 4 characters, no NUL */
const char numfmt_i_ff[1000][4] = {
	NF_100("0" "."), NF_100("1" "."), NF_100("2" "."), NF_100("3" "."), NF_100("4" "."),
	NF_100("5" "."), NF_100("6" "."), NF_100("7" "."), NF_100("8" "."), NF_100("9" ".")
};
const unsigned char numfmt_i_ff_len[1000] = {
	NF_LEN100, NF_LEN100, NF_LEN100, NF_LEN100, NF_LEN100, NF_LEN100, NF_LEN100,
	NF_LEN100, NF_LEN100, NF_LEN100
};
const char numfmt_4[10000][4] = {
	NF_1000("0"), NF_1000("1"), NF_1000("2"), NF_1000("3"), NF_1000("4"), NF_1000("5"),
	NF_1000("6"), NF_1000("7"), NF_1000("8"), NF_1000("9")
};
static const char pairs[100][2] = { NF_100("") }; /* numfmt_fixed6_wide's */
const unsigned char numfmt_4_tz[10000] = {
	NF_TZ1000(4), NF_TZ1000(3), NF_TZ1000(3), NF_TZ1000(3), NF_TZ1000(3), NF_TZ1000(3),
	NF_TZ1000(3), NF_TZ1000(3), NF_TZ1000(3), NF_TZ1000(3)
};

int
numfmt_fixed(char *buf, double v, int decimals)
{
	double a, scaled;
	uint64_t u, ip, fp, div;
	int n = 0;

	if (!isfinite(v)) {
		memcpy(buf, "null", 4);
		return 4;
	}
	if (decimals < 0)
		decimals = 0;
	if (decimals > 9)
		decimals = 9;
	a = fabs(v);
	scaled = floor(a * pow10_tab[decimals] + 0.5);
	if (scaled >= 4611686018427387904.0) { /* 2^62: print the integer part only */
		scaled = floor(a + 0.5);
		decimals = 0;
		if (scaled >= 4611686018427387904.0)
			scaled = 4611686018427387904.0; /* beyond any value a trace or pose holds */
	}
	u = (uint64_t)scaled;
	if (u == 0) {
		buf[0] = '0';
		return 1;
	}
	if (v < 0)
		buf[n++] = '-';
	div = (uint64_t)pow10_tab[decimals];
	ip = u / div;
	fp = u % div;
	n += put_uint(buf + n, ip);
	if (fp != 0) {
		int d = decimals;

		while (fp % 10 == 0) {
			fp /= 10;
			d--;
		}
		buf[n++] = '.';
		/* leading zeros of the fraction */
		for (uint64_t lim = (uint64_t)pow10_tab[d - 1]; fp < lim; lim /= 10)
			buf[n++] = '0';
		n += put_uint(buf + n, fp);
	}
	return n;
}

/* numfmt_fixed6's path for the rest (times from 10 s on, anything at all): the same
 * arithmetic, the integer split at 10^6 by division, the fraction in pairs. */
int
numfmt_fixed6_wide(char *buf, double v)
{
	double x = fabs(v) * 1e6 + 0.5;
	uint64_t u, ip;
	uint32_t fp, hi, mid, lo;
	int n;

	if (!(x < 4611686018427387904.0)) /* 2^62, where numfmt_fixed changes; also NaN */
		return numfmt_fixed(buf, v, 6);
	u = (uint64_t)x; /* x >= 0.5: truncation is floor */
	if (u == 0) {
		buf[0] = '0';
		return 1;
	}
	n = 0;
	if (v < 0)
		buf[n++] = '-';
	ip = u / 1000000;
	fp = (uint32_t)(u - ip * 1000000);
	n += put_uint(buf + n, ip);
	if (fp == 0)
		return n;
	hi = fp / 10000;
	mid = fp / 100 % 100;
	lo = fp % 100;
	buf[n] = '.';
	memcpy(buf + n + 1, pairs[hi], 2);
	memcpy(buf + n + 3, pairs[mid], 2);
	memcpy(buf + n + 5, pairs[lo], 2);
	if (lo != 0)
		return n + 7 - (buf[n + 6] == '0');
	if (mid != 0)
		return n + 5 - (buf[n + 4] == '0');
	return n + 3 - (buf[n + 2] == '0');
}

/* Whether text reads back as v (as a float when as_float). */
static int
reads_back(const char *text, int len, double v, int as_float)
{
	double back;
	const char *stop;

	if (num_parse(text, text + len, &back, &stop) != NUM_OK || stop != text + len)
		return 0;
	return as_float ? (float)back == (float)v : back == v;
}

/* v / 10^e without overflow or underflow: 10^e alone leaves the double range below
 * about 1e-308 (subnormal v) and above 1e308. */
static double
scale_down(double v, int e)
{
	if (e < -290)
		return (v * 1e300) / pow(10.0, e + 300);
	if (e > 290)
		return (v / 1e300) / pow(10.0, e - 300);
	return v / pow(10.0, e);
}

/* d.ddd with `decimals` places, then e[+-]NN: the mantissa through numfmt_fixed.  At the
 * top of the double range the mantissa is cut rather than rounded, so that it never
 * rounds up past the largest double. */
static int
put_exp(char *buf, double v, int e, int decimals)
{
	double m = scale_down(v, e), p = pow10_tab[decimals];
	int n, ae;

	if (fabs(m) < 1.0) { /* log10 of a value just below a power of ten rounded up */
		e--;
		m = scale_down(v, e);
	}
	/* rounding can carry the mantissa to 10 (9.9999 -> 10): renormalise */
	if (floor(fabs(m) * p + 0.5) / p >= 10.0) {
		e++;
		m = scale_down(v, e);
	}
	if (e >= 308)
		m = trunc(m * p) / p;
	ae = e < 0 ? -e : e;
	n = numfmt_fixed(buf, m, decimals);
	buf[n++] = 'e';
	buf[n++] = e < 0 ? '-' : '+';
	if (ae < 10)
		buf[n++] = '0';
	n += put_uint(buf + n, (uint64_t)ae);
	return n;
}

int
numfmt_shortest(char *buf, double v, int as_float)
{
	char tmp[NUMFMT_MAX + 8];
	int n, e, maxd = as_float ? 8 : 9;

	if (as_float)
		v = (float)v;
	if (!isfinite(v) || v == 0.0)
		return numfmt_fixed(buf, v, 0);
	/* fixed point while the integer part stays below 2^53 (every digit exact) */
	if (fabs(v) < 9007199254740992.0)
		for (int d = 0; d <= 9; d++) {
			n = numfmt_fixed(tmp, v, d);
			if (reads_back(tmp, n, v, as_float)) {
				memcpy(buf, tmp, (size_t)n);
				return n;
			}
		}
	e = (int)floor(log10(fabs(v)));
	for (int d = 0; d <= maxd; d++) {
		n = put_exp(tmp, v, e, d);
		if (reads_back(tmp, n, v, as_float) || d == maxd) {
			memcpy(buf, tmp, (size_t)n);
			return n;
		}
	}
	return 0; /* not reached */
}
