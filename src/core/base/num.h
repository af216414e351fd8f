/* SPDX-License-Identifier: MIT */
/* num.h - decimal number parsing that ignores the C locale, shared by every text parser
 * (BVH, traces, configuration).  Fast for the short numbers real files hold. */
#ifndef GP_NUM_H
#define GP_NUM_H

#include <string.h>

enum num_status {
	NUM_OK = 0,
	NUM_NOT_NUMBER, /* no number starts at s (this includes "nan", "inf", hex) */
	NUM_RANGE,      /* overflows a double; underflow quietly gives 0 or a subnormal */
	NUM_TOO_LONG    /* a token longer than NUM_TOKEN_MAX characters */
};

#define NUM_TOKEN_MAX 400

/* Parse [+-]digits[.digits][(e|E)[+-]digits] (".5", "5.", "-0", "1e-013" included) from s,
 * reading no further than end.  On NUM_OK, *out is the correctly rounded value and *stop
 * points just past the number; the caller decides whether what follows is acceptable. */
int num_parse(const char *s, const char *end, double *out, const char **stop);

#if defined(__GNUC__)
#define NUM_INLINE static inline __attribute__((always_inline))
#else
#define NUM_INLINE static inline
#endif

/* The index of the lowest byte of st (not 0) whose top bit is set. */
NUM_INLINE int
num_first_set(unsigned long long st)
{
#if defined(__GNUC__)
	return __builtin_ctzll(st) >> 3;
#else
	int k = 0;

	while (!(st & (0x80ull << (8 * k))))
		k++;
	return k;
#endif
}

/* The value of the eight digits in x, one digit (0..9) a byte, the first digit lowest
 * (the order they are read in), summed in pairs, fours and eights with three multiplies.
 * Little-endian byte order (num_scan_short reads no other). */
NUM_INLINE unsigned long long
num_swar8(unsigned long long x)
{
	x = x * 10 + (x >> 8);
	return (((x & 0x000000ff000000ffu) * (100 + (1000000ull << 32))) +
	    (((x >> 16) & 0x000000ff000000ffu) * (1 + (10000ull << 32)))) >> 32;
}

/* The short decimal at s that traces are made of: -?digits[.digits] with one digit at
 * least and at most seven on either side of the point.  It reads s[0..NUM_SCAN_READ),
 * which must exist, whatever the number's length.  Returns the end of the number with its
 * value in *out, or NULL for anything longer or otherwise unusual ('+' included), for
 * num_parse to read.  The digits after the point are read eight bytes at once and kept as
 * eight digits, zeros filling the end: with a the integer part and b that eight-digit
 * fraction, the value is (a * 10^8 + b) / 10^8, the number's own value as a quotient of two
 * exact doubles (the numerator is below 10^15 < 2^53), so the one IEEE division gives the
 * correctly rounded value (Clinger's fast path), num_parse's, and the end is num_parse's
 * whenever the byte there is not 'e' or 'E' (an exponent, which num_parse would read on).
 * Little-endian only; elsewhere it always returns NULL.  Compared with num_parse and
 * strtod by tests/core/test_num.c and tests/fuzz/fuzz_num.c. */
#define NUM_SCAN_READ 17

NUM_INLINE const char *
num_scan_short(const char *s, double *out)
{
	int neg = *s == '-', k;
	const unsigned char *q = (const unsigned char *)s + neg;
	unsigned long long a = q[0] - 48u, d, w, y, st;
	double v;

#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
	return NULL; /* the byte order below is little-endian's */
#endif
	/* the integer part is mostly one digit or two: byte by byte, those first */
	if (a < 10 && (d = q[1] - 48u) >= 10)
		k = 1;
	else if (a < 10 && q[2] - 48u >= 10)
		a = a * 10 + d, k = 2;
	else
		for (a = 0, k = 0; k < 8 && (d = q[k] - 48u) < 10; k++)
			a = a * 10 + d;
	if (k == 8)
		return NULL;
	q += k;
	if (*q != '.') {
		if (k == 0)
			return NULL;
		v = (double)(long long)a;
	} else {
		/* a byte minus '0' is a digit when below 10, which adding 0x76 cannot take to
		 * 0x80; the first other byte (below '0', whose borrow only disturbs the bytes
		 * after it, or above '9') gets its top bit set, and the bytes from there on
		 * are cleared */
		memcpy(&w, q + 1, 8);
		y = w - 0x3030303030303030u;
		st = (y | (y + 0x7676767676767676u)) & 0x8080808080808080u;
		if (st == 0 || (k == 0 && (st & 0x80) != 0))
			return NULL;
		q += 1 + num_first_set(st);
		y &= ((st & (0 - st)) >> 7) - 1;
		v = (double)(long long)(a * 100000000u + num_swar8(y)) / 1e8;
	}
	*out = neg ? -v : v;
	return (const char *)q;
}

/* Parse a whole NUL-terminated string (leading/trailing blanks allowed) as one number. */
int num_parse_str(const char *s, double *out);

#endif
