/* SPDX-License-Identifier: MIT */
/* bigmem.h - large arrays (a trace's records, a model) in memory that is cheap to touch
 * the first time: a fresh 4 KiB page costs a fault each, a 2 MiB huge page one fault for
 * 512 of them.  Small requests are plain malloc. */
#ifndef GP_BIGMEM_H
#define GP_BIGMEM_H

#include <stddef.h>

/* From this size up a request gets a mapping of its own, aligned to 2 MiB and advised as
 * huge pages (Linux MADV_HUGEPAGE; elsewhere, and under AddressSanitizer so that bounds
 * stay checked, it is malloc). */
#define GP_BIG_MIN ((size_t)256 << 10)

/* n bytes, not cleared (so that a block larger than it turns out to need costs only what
 * is touched), aligned as malloc's; NULL when out of memory.  Free with gp_big_free. */
void *gp_big_alloc(size_t n);
/* p (from gp_big_alloc, or NULL) holding n bytes, the first min(old, n) kept and the rest
 * unspecified; NULL when out of memory, p then still valid. */
void *gp_big_realloc(void *p, size_t n);
void gp_big_free(void *p);

/* Many allocations freed at once (a model's): bumped from 2 MiB chunks of gp_big_alloc,
 * so one huge page holds them all.  Zero-initialise the struct to start. */
struct gp_arena {
	unsigned char *chunk;   /* the current chunk; its first bytes link to the previous */
	size_t used, cap;
};

/* n zeroed bytes, aligned as malloc's (to 64 in a mapping), that live until
 * gp_arena_free; NULL when out of memory. */
void *gp_arena_alloc(struct gp_arena *a, size_t n);
void gp_arena_free(struct gp_arena *a);

#endif
