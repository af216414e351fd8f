/* SPDX-License-Identifier: MIT */
/* fuzz_numfmt.c - libFuzzer harness for numfmt_fixed6 (src/core/base/numfmt.c), headless
 * output's fast formatter: every 8 bytes of input are a double's bits and every 4 a
 * float's, and each must print exactly the text of the reference, numfmt_fixed with 6
 * decimals. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/numfmt.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void
same(double v)
{
	char fast[NUMFMT_MAX], ref[NUMFMT_MAX];
	int nf = numfmt_fixed6(fast, v), nr = numfmt_fixed(ref, v, 6);

	if (nf <= 0 || nf > NUMFMT_MAX || nf != nr || memcmp(fast, ref, (size_t)nr) != 0)
		abort();
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	for (size_t i = 0; i + 8 <= size; i += 8) {
		double d;

		memcpy(&d, data + i, sizeof(d));
		same(d);
	}
	for (size_t i = 0; i + 4 <= size; i += 4) {
		float f;

		memcpy(&f, data + i, sizeof(f));
		same(f);
	}
	return 0;
}
