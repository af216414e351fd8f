/* numfmt.c - locale-free fixed-point formatting (see numfmt.h).
 *
 * Why not snprintf("%.6f"): it follows LC_NUMERIC (the TUI sets the locale for ncursesw),
 * and it costs about 200 ns per number, while headless output prints 150 numbers a frame.
 * Here the value is scaled to an integer once and its digits are written right to left. */
#include "core/numfmt.h"

#include <math.h>
#include <stdint.h>
#include <string.h>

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
