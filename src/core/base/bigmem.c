/* SPDX-License-Identifier: MIT */
/* bigmem.c - big allocations in mappings of their own, advised as huge pages, and the
 * arena on top (bigmem.h).  Every block starts with a header saying how it was made, so
 * that one free serves both kinds. */
#define _DEFAULT_SOURCE /* MAP_ANONYMOUS, madvise */
#include "core/base/bigmem.h"

#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>

#define HUGE ((size_t)2 << 20)
#define HEAD ((size_t)64)   /* the header: a multiple of malloc's alignment */
#define CHUNK (HUGE - HEAD) /* an arena chunk and its header fill one huge page */

/* AddressSanitizer checks the bounds of malloc'd blocks only: keep it checking ours */
#if defined(__SANITIZE_ADDRESS__)
#define BIG_NOMAP 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define BIG_NOMAP 1
#endif
#endif
#if !defined(BIG_NOMAP) && defined(MAP_ANONYMOUS)
#define BIG_MAP 1
#endif

struct head {
	size_t cap;     /* bytes usable after the header */
	size_t map_len; /* the mapping's length; 0: malloc'd */
	void *map;      /* where the mapping starts */
};

static void *
with_head(unsigned char *base, size_t cap, size_t map_len, void *map)
{
	struct head h = {cap, map_len, map};

	memcpy(base, &h, sizeof(h));
	return base + HEAD;
}

static struct head
head_of(const void *p)
{
	struct head h;

	memcpy(&h, (const unsigned char *)p - HEAD, sizeof(h));
	return h;
}

#ifdef BIG_MAP
/* len bytes (a multiple of 2 MiB) at a 2 MiB boundary in a mapping *map: a huge page can
 * back only an aligned 2 MiB, so the mapping is one huge page longer.  Its ends are left
 * mapped (never touched, they cost nothing): cutting them off costs more than the rest. */
static unsigned char *
map_huge(size_t len, void **map)
{
	unsigned char *p = mmap(NULL, len + HUGE, PROT_READ | PROT_WRITE,
	    MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);

	if (p == MAP_FAILED)
		return NULL;
	*map = p;
#ifdef MADV_HUGEPAGE
	/* advice only: where huge pages are off this is an ordinary mapping.  All of it, so
	 * that the kernel need not split it in three. */
	(void)madvise(p, len + HUGE, MADV_HUGEPAGE);
#endif
	return p + (HUGE - (uintptr_t)p % HUGE) % HUGE;
}
#endif

void *
gp_big_alloc(size_t n)
{
	unsigned char *p;

	if (n > SIZE_MAX / 2)
		return NULL;
#ifdef BIG_MAP
	if (n >= GP_BIG_MIN) {
		size_t len = (n + HEAD + HUGE - 1) / HUGE * HUGE;
		void *map;

		if ((p = map_huge(len, &map)) != NULL)
			return with_head(p, len - HEAD, len + HUGE, map);
	}
#endif
	p = malloc(HEAD + n);
	return p != NULL ? with_head(p, n, 0, NULL) : NULL;
}

void *
gp_big_realloc(void *p, size_t n)
{
	struct head h;
	unsigned char *q;

	if (p == NULL)
		return gp_big_alloc(n);
	h = head_of(p);
	if (h.map_len != 0 && n <= h.cap)
		return p;
	if (h.map_len == 0 && n < GP_BIG_MIN) {
		q = realloc((unsigned char *)p - HEAD, HEAD + n);
		return q != NULL ? with_head(q, n, 0, NULL) : NULL;
	}
	if ((q = gp_big_alloc(n)) == NULL)
		return NULL;
	memcpy(q, p, h.cap < n ? h.cap : n);
	gp_big_free(p);
	return q;
}

void
gp_big_free(void *p)
{
	if (p == NULL)
		return;
#ifdef BIG_MAP
	{
		struct head h = head_of(p);

		if (h.map_len != 0) {
			(void)munmap(h.map, h.map_len);
			return;
		}
	}
#endif
	free((unsigned char *)p - HEAD);
}

void *
gp_arena_alloc(struct gp_arena *a, size_t n)
{
	size_t at = (a->used + 63) & ~(size_t)63;

	if (n > SIZE_MAX / 4)
		return NULL;
	if (a->chunk == NULL || at > a->cap || n > a->cap - at) {
		/* a chunk starts with the link to the one before */
		size_t size = n + 64 > CHUNK ? n + 64 : CHUNK;
		unsigned char *c = gp_big_alloc(size);

		if (c == NULL)
			return NULL;
		if (head_of(c).map_len == 0)
			memset(c, 0, size); /* a fresh mapping is zero already */
		memcpy(c, &a->chunk, sizeof(a->chunk));
		a->chunk = c;
		a->cap = size;
		at = 64;
	}
	a->used = at + n;
	return a->chunk + at;
}

/* The struct is cleared first: it may live in its own arena (a model does). */
void
gp_arena_free(struct gp_arena *a)
{
	unsigned char *c = a->chunk;

	memset(a, 0, sizeof(*a));
	while (c != NULL) {
		unsigned char *prev;

		memcpy(&prev, c, sizeof(prev));
		gp_big_free(c);
		c = prev;
	}
}
