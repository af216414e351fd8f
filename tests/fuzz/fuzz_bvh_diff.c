/* SPDX-License-Identifier: MIT */
/* fuzz_bvh_diff.c - libFuzzer harness holding bvh_parse (src/core/format/bvh.c, the fast reader)
 * to the reader it replaced (tests/core/bvh_ref.c): on every input the same return, the
 * same error (code, line, column, message) and, when it parses, every field and every
 * bit of every pose the same (bvh_ref_differ). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/format/bvh.h"
#include "../core/bvh_ref.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	/* the options vary with the length, so the text itself stays the file */
	static const double scales[4] = { 0.0, 1.0, 0.01, 2.5 };
	struct bvh_opts o = { scales[size % 4], size % 3 == 1 ? 'z' : 'y', size % 5 == 2 };
	struct gp_error ea, eb;
	struct bvh a, b;
	char why[512];
	int rca = bvh_parse((const char *)data, size, "fuzz.bvh", &o, &a, &ea);
	int rcb = bvh_ref_parse((const char *)data, size, "fuzz.bvh", &o, &b, &eb);

	if (bvh_ref_differ(rca, &ea, &a, rcb, &eb, &b, why, sizeof(why))) {
		fprintf(stderr, "fast and reference readers differ: %s\n", why);
		abort();
	}
	bvh_free(&a);
	bvh_free(&b);
	return 0;
}
