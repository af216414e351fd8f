/* SPDX-License-Identifier: MIT */
/* numfmt.h - fixed-point number text that is the same on every machine and in every
 * locale: the trace writer and the headless JSON output both print numbers through it. */
#ifndef GP_NUMFMT_H
#define GP_NUMFMT_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#define NUMFMT_MAX 32 /* bytes numfmt_fixed may write */

/* Write v rounded to `decimals` (0..9) places with trailing zeros and a trailing point
 * dropped ("0.5", "2", "-0.25"); a value that rounds to zero prints "0", never "-0".
 * No NUL is written; returns the length (<= NUMFMT_MAX).  The rounding is v * 10^decimals
 * rounded half away from zero in double precision, so it is bit-for-bit reproducible on
 * IEEE-754 machines.  Magnitudes whose scaled value passes 2^62 print as integers (their
 * fraction is below a double's resolution at that size anyway).  A NaN or infinity prints
 * "null" (the JSON spelling; the trace writer refuses such values before formatting). */
int numfmt_fixed(char *buf, double v, int decimals);

/* numfmt_fixed6 for magnitudes from 10 on (and NaN, infinities): out of line. */
int numfmt_fixed6_wide(char *buf, double v);

/* numfmt_fixed6's tables (numfmt.c): "0.00" to "9.99" and the length of each without its
 * trailing zeros (and point); "0000" to "9999" and the trailing zeros of each. */
extern const char numfmt_i_ff[1000][4];
extern const unsigned char numfmt_i_ff_len[1000];
extern const char numfmt_4[10000][4];
extern const unsigned char numfmt_4_tz[10000];

/* The text of numfmt_fixed(buf, v, 6), byte for byte, in a fraction of the time: the
 * headless JSON prints every number through it, 150 a frame, hence inline.  numfmt_fixed
 * stays the plain reference; tests/core/test_numfmt.c, tests/cmd/test_replay_numbers.c and
 * tests/fuzz/fuzz_numfmt.c compare the two.  It may leave scratch digits past the returned
 * length, never past NUMFMT_MAX bytes; no NUL.
 *
 * The arithmetic is numfmt_fixed's (|v| * 1e6 + 0.5 in double, then floor), so the integer
 * u is the same and so is the text.  What differs is the work around it: the conversion
 * truncates, which is floor for the positive x, instead of calling floor(); and below 10
 * (u < 10^7, a pose's every number) u splits in two at 10^4: the top three digits with the
 * point between them come from one table, the last four from another, and tables give the
 * length without trailing zeros. */
static inline int
numfmt_fixed6(char *buf, double v)
{
	double x = fabs(v) * 1e6 + 0.5;
	uint32_t u, hi, lo;
	int n;

	if (!(x < 1e7)) /* also NaN */
		return numfmt_fixed6_wide(buf, v);
	u = (uint32_t)(int32_t)x;
	if (u == 0)
		return buf[0] = '0', 1;
	buf[0] = '-';
	n = signbit(v) != 0; /* v is not zero or NaN here: the sign bit is v < 0 */
	hi = u / 10000;
	lo = u - hi * 10000;
	memcpy(buf + n, numfmt_i_ff[hi], 4);
	if (lo == 0)
		return n + numfmt_i_ff_len[hi];
	memcpy(buf + n + 4, numfmt_4[lo], 4);
	return n + 8 - numfmt_4_tz[lo];
}

/* Write the shortest text that num_parse() reads back as exactly v: as a float when
 * as_float (9 significant digits always suffice), else as a double.  Fixed point with up
 * to 9 decimals when that is exact ("0.1", "-2.5", "1000"), else d.ddde[-]N ("1e-07",
 * "3.0000001e+20"); a double that needs more than 10 significant digits gets 10, so it
 * reads back within a relative 1e-9.  Same on every machine and locale; "null" for a NaN or infinity.  No
 * NUL is written; returns the length (<= NUMFMT_MAX). */
int numfmt_shortest(char *buf, double v, int as_float);

#endif
