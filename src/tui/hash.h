/* SPDX-License-Identifier: MIT */
/* hash.h - 64-bit FNV-1a, used to tell whether a frame's drawn state changed. */
#ifndef GP_TUI_HASH_H
#define GP_TUI_HASH_H

#include <stddef.h>
#include <stdint.h>

#define HASH_SEED 0xcbf29ce484222325ull

static inline uint64_t
hash_bytes(uint64_t h, const void *p, size_t n)
{
	const unsigned char *b = p;

	for (size_t i = 0; i < n; i++) {
		h ^= b[i];
		h *= 0x100000001b3ull;
	}
	return h;
}

static inline uint64_t
hash_int(uint64_t h, long v)
{
	return hash_bytes(h, &v, sizeof v);
}

#endif
