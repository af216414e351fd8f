/* numfmt.c - locale-free fixed-point formatting (see numfmt.h).
 *
 * Why not snprintf("%.6f"): it follows LC_NUMERIC (the TUI sets the locale for ncursesw),
 * and it costs about 200 ns per number, while headless output prints 150 numbers a frame.
 * Here the value is scaled to an integer once and its digits are written right to left. */
#include "core/numfmt.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

#include "core/num.h"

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

/* "00" to "99": numfmt_fixed6 writes two digits per division. */
static const char pairs[201] =
	"000102030405060708091011121314151617181920212223242526272829"
	"303132333435363738394041424344454647484950515253545556575859"
	"606162636465666768697071727374757677787980818283848586878889"
	"90919293949596979899";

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

/* The same arithmetic as numfmt_fixed with 6 decimals (a * 1e6 + 0.5 in double, then
 * floor), so the same integer and the same text.  What differs is the work around it: the
 * conversion truncates, which is floor for the positive x, instead of calling floor();
 * the six fraction digits go out as three pairs from a table and the trailing zeros are
 * cut by length, instead of a division per digit.  NaN, infinities and magnitudes past
 * 2^62 (never in a pose) take the reference path. */
int
numfmt_fixed6(char *buf, double v)
{
	double x = fabs(v) * 1e6 + 0.5;
	uint64_t u, ip;
	uint32_t fp, hi, mid, lo;
	int n = 0;

	if (!(x < 4611686018427387904.0)) /* also NaN */
		return numfmt_fixed(buf, v, 6);
	u = (uint64_t)x;
	if (u == 0) {
		buf[0] = '0';
		return 1;
	}
	if (v < 0)
		buf[n++] = '-';
	ip = u / 1000000;
	fp = (uint32_t)(u - ip * 1000000);
	if (ip < 10) {
		buf[n++] = (char)('0' + ip);
	} else if (ip < 100) {
		memcpy(buf + n, pairs + 2 * ip, 2);
		n += 2;
	} else {
		n += put_uint(buf + n, ip);
	}
	if (fp == 0)
		return n;
	hi = fp / 10000;
	mid = fp / 100 - hi * 100;
	lo = fp % 100;
	buf[n] = '.';
	memcpy(buf + n + 1, pairs + 2 * hi, 2);
	memcpy(buf + n + 3, pairs + 2 * mid, 2);
	memcpy(buf + n + 5, pairs + 2 * lo, 2);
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
