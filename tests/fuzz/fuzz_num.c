/* SPDX-License-Identifier: MIT */
/* fuzz_num.c - libFuzzer harness for the number readers (src/core/base/num.h, num.c): at every
 * offset of the input, num_scan_short (the trace reader's quick way) must give num_parse's
 * value and end or decline, and num_parse must give what strtod gives in the C locale (the C library's correctly
 * rounded reading), bit for bit, on the same token.  Every 8 bytes are also made into a
 * decimal of the shape traces hold (up to 8 digits either side of the point), which random
 * bytes alone seldom are, and checked the same way. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/num.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static int
same_bits(double a, double b)
{
	return memcmp(&a, &b, sizeof(a)) == 0;
}

/* strtod of [s, e) must read all of it and give v (or overflow, for NUM_RANGE). */
static void
check_strtod(const char *s, const char *e, int rc, double v)
{
	char tok[NUM_TOKEN_MAX + 1], *endp;
	size_t n = (size_t)(e - s);
	double r;

	if (n > NUM_TOKEN_MAX)
		abort();
	memcpy(tok, s, n);
	tok[n] = '\0';
	errno = 0;
	r = strtod(tok, &endp);
	if (endp != tok + n)
		abort();
	if (rc == NUM_RANGE ? !isinf(r) : !same_bits(r, v))
		abort();
}

/* Every reading of the token at s (followed by NUM_SCAN_READ readable bytes, the first
 * of them not part of a number) against num_parse and strtod. */
static void
check_at(const char *s, const char *end)
{
	const char *sa = NULL, *e;
	double a = 0, c = 0;
	int ra = num_parse(s, end, &a, &sa);

	/* (num_parse sets the end on NUM_RANGE too, though only NUM_OK promises it) */
	if (ra == NUM_OK || (ra == NUM_RANGE && sa != NULL))
		check_strtod(s, sa, ra, a);
	if ((e = num_scan_short(s, &c)) != NULL && *e != 'e' && *e != 'E') {
		/* the tail is line ends, where any number stops */
		if (num_parse(s, end + NUM_SCAN_READ, &a, &sa) != NUM_OK || sa != e ||
		    !same_bits(a, c))
			abort();
		check_strtod(s, e, NUM_OK, c);
	}
}

/* A decimal made of the 8 bytes at d: sign, digits before and after the point, values. */
static void
check_shaped(const uint8_t *d)
{
	static const unsigned long long p10[9] = {
		1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000
	};
	char tok[64];
	uint64_t r;
	int id, fd, n;

	memcpy(&r, d, sizeof(r));
	id = (int)(r % 9);
	fd = (int)((r >> 4) % 9);
	n = snprintf(tok, sizeof(tok), "%s%0*llu%s%0*llu", (r >> 8) & 1 ? "-" : "", id,
	    (unsigned long long)((r >> 9) & 0x7ffffff) % p10[id], (r >> 36) & 1 ? "" : ".",
	    fd, (unsigned long long)(r >> 37) % p10[fd]);
	memset(tok + n, '\n', NUM_SCAN_READ);
	check_at(tok, tok + n);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	char *buf;
	const char *end;

	if (size > 512)
		return 0;
	/* the scan may read NUM_SCAN_READ bytes wherever it starts: a tail of line ends */
	buf = malloc(size + NUM_SCAN_READ);
	if (buf == NULL)
		return 0;
	memcpy(buf, data, size);
	memset(buf + size, '\n', NUM_SCAN_READ);
	end = buf + size;
	for (size_t i = 0; i < size; i++)
		check_at(buf + i, end);
	for (size_t i = 0; i + 8 <= size; i += 8)
		check_shaped(data + i);
	free(buf);
	return 0;
}
