/* SPDX-License-Identifier: MIT */
/* bake.c - the hash that ties the built-in data (bake.h) to the files they were made
 * from: tools/bake.c writes it into gen/baked.c, test_bake recomputes it from data/. */
#include "core/model/bake.h"

uint64_t
bake_hash(uint64_t h, const void *p, size_t n)
{
	const unsigned char *b = p;

	for (size_t i = 0; i < n; i++) {
		h ^= b[i];
		h *= 0x100000001b3ull;
	}
	return h;
}
