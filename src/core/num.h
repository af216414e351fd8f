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

/* The run of decimal digits at p (at most 8, reading the 8 bytes p[0..8), which must
 * exist): how many, with their value added to *m (*m * 10^count + value).  Eight bytes at
 * once: a byte minus '0' is a digit when it is below 10, which adding 0x76 cannot take to
 * 0x80; the first non-digit byte (below '0', whose borrow only disturbs the bytes after
 * it, or above '9') gets its top bit set.  The digits are then summed in pairs, fours and
 * eights with three multiplies.  Little-endian only; elsewhere it returns 0. */
#if defined(__GNUC__)
#define NUM_INLINE static inline __attribute__((always_inline))
#else
#define NUM_INLINE static inline
#endif

NUM_INLINE int
num_digits8(const char *p, unsigned long long *m)
{
	static const unsigned long long p10[9] = {
		1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000
	};
	unsigned long long w, x, stop;
	int k = 0;

#if !defined(__BYTE_ORDER__) || __BYTE_ORDER__ != __ORDER_LITTLE_ENDIAN__
	(void)p10;
	(void)m;
	return 0; /* the byte order below is little-endian's; num_parse_fast goes byte by byte */
#endif
	memcpy(&w, p, 8);
	x = w - 0x3030303030303030u;
	stop = (x | (x + 0x7676767676767676u)) & 0x8080808080808080u;
	if (stop == 0)
		k = 8;
	else
#if defined(__GNUC__)
		k = __builtin_ctzll(stop) >> 3;
#else
		while (!(stop & (0x80ull << (8 * k))))
			k++;
#endif
	if (k == 0)
		return 0;
	x <<= 8 * (8 - k); /* drop what follows the digits; zeros become leading digits */
	x = x * 10 + (x >> 8);
	x = (((x & 0x000000ff000000ffu) * (100 + (1000000ull << 32))) +
	    (((x >> 16) & 0x000000ff000000ffu) * (1 + (10000ull << 32)))) >> 32;
	*m = *m * p10[k] + x;
	return k;
}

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
 * (the order they are read in), summed in pairs, fours and eights with three multiplies as
 * num_digits8 does. */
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
		 * 0x80; the first other byte gets its top bit set (see num_digits8), and the
		 * bytes from there on are cleared */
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

/* num_parse with its commonest case inline, for the per-line parsers (traces):
 * [+-]digits[.digits] of at most 15 digits and no exponent.  num_parse takes such a
 * number down its exact path, the integer of the digits divided by a power of ten, and
 * so does this, giving the same bits; anything else is num_parse's own answer.  Tested
 * against num_parse (tests/core/test_num.c). */
NUM_INLINE int
num_parse_fast(const char *s, const char *end, double *out, const char **stop)
{
	static const double p10[16] = {
		1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14,
		1e15
	};
	const char *p = s, *d;
	unsigned long long m = 0;
	int neg = 0, nd, fd = 0, k;
	double v;

	if (p < end && (*p == '+' || *p == '-'))
		neg = *p++ == '-';
	/* the integer part is mostly a digit or two: byte by byte; the fraction by eights */
	for (d = p; p < end && (unsigned)(*p - '0') < 10u && p - d < 16; p++)
		m = m * 10u + (unsigned)(*p - '0');
	nd = (int)(p - d);
	if (p < end && *p == '.') {
		d = ++p;
		while (end - p >= 8 && nd + (p - d) < 16 && (k = num_digits8(p, &m)) > 0) {
			p += k;
			if (k < 8)
				goto fraction_done; /* a non-digit follows */
		}
		for (; p < end && (unsigned)(*p - '0') < 10u && nd + (p - d) < 16; p++)
			m = m * 10u + (unsigned)(*p - '0');
fraction_done:
		fd = (int)(p - d);
	}
	if (nd + fd == 0 || nd + fd > 15 || (p < end && ((unsigned)(*p - '0') < 10u ||
	    *p == 'e' || *p == 'E')))
		return num_parse(s, end, out, stop);
	v = (double)m;
	v = fd > 0 ? v / p10[fd] : v * p10[0];
	*out = neg ? -v : v;
	*stop = p;
	return NUM_OK;
}

/* Parse a whole NUL-terminated string (leading/trailing blanks allowed) as one number. */
int num_parse_str(const char *s, double *out);

#endif
