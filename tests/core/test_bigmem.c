/* SPDX-License-Identifier: MIT */
/* test_bigmem.c - big blocks and the arena (src/core/base/bigmem.c): usable to their last
 * byte, kept across growth, big ones on a 2 MiB boundary where huge pages are asked for,
 * arena blocks zeroed, apart and aligned. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "core/base/bigmem.h"

#define MIB ((size_t)1 << 20)

static void
all_zero(const unsigned char *p, size_t n)
{
	for (size_t i = 0; i < n; i++)
		if (p[i] != 0)
			fail_msg("byte %zu of %zu is %d", i, n, p[i]);
}

static void
fill(unsigned char *p, size_t n, unsigned seed)
{
	for (size_t i = 0; i < n; i++)
		p[i] = (unsigned char)(i * 7 + seed);
}

static void
filled(const unsigned char *p, size_t n, unsigned seed)
{
	for (size_t i = 0; i < n; i++)
		if (p[i] != (unsigned char)(i * 7 + seed))
			fail_msg("byte %zu of %zu lost", i, n);
}

static void
test_blocks(void **state)
{
	static const size_t sizes[] = {0, 1, 100, GP_BIG_MIN - 1, GP_BIG_MIN, 2 * MIB - 64,
		2 * MIB, 5 * MIB + 3};

	(void)state;
	for (size_t k = 0; k < sizeof(sizes) / sizeof(sizes[0]); k++) {
		unsigned char *p = gp_big_alloc(sizes[k]);

		assert_non_null(p);
		assert_int_equal((uintptr_t)p % 16, 0);
		fill(p, sizes[k], (unsigned)k);
		filled(p, sizes[k], (unsigned)k);
#if defined(__linux__) && !defined(__SANITIZE_ADDRESS__)
		/* what makes it cheap: a huge page can back only an aligned 2 MiB */
		if (sizes[k] >= GP_BIG_MIN)
			assert_int_equal(((uintptr_t)p - 64) % (2 * MIB), 0);
#endif
		gp_big_free(p);
	}
	gp_big_free(NULL);
}

/* Growing and shrinking across the threshold and past a mapping's end keeps the bytes. */
static void
test_growth(void **state)
{
	static const size_t steps[] = {10, 1000, GP_BIG_MIN + 5, 2 * MIB - 64, 2 * MIB + 1,
		7 * MIB, 3 * MIB, 100, 64 * 1024};
	unsigned char *p = gp_big_realloc(NULL, 1);
	size_t have = 1;

	(void)state;
	assert_non_null(p);
	p[0] = 42;
	for (size_t k = 0; k < sizeof(steps) / sizeof(steps[0]); k++) {
		size_t keep = have < steps[k] ? have : steps[k];

		fill(p, have, 3);
		p = gp_big_realloc(p, steps[k]);
		assert_non_null(p);
		filled(p, keep, 3);
		memset(p, 0xa5, steps[k]); /* every byte usable */
		have = steps[k];
	}
	gp_big_free(p);
}

static void
test_arena(void **state)
{
	struct gp_arena a = {0};
	unsigned char *p[300], *q, *r;
	size_t n[300];

	(void)state;
	for (int i = 0; i < 300; i++) {
		n[i] = i % 10 == 9 ? 300000 : (size_t)(i * 37 % 5000) + 1;
		if (i == 150)
			n[i] = 5 * MIB; /* more than a chunk */
		p[i] = gp_arena_alloc(&a, n[i]);
		assert_non_null(p[i]);
		assert_int_equal((uintptr_t)p[i] % 16, 0);
		all_zero(p[i], n[i]);
		fill(p[i], n[i], (unsigned)i);
	}
	for (int i = 0; i < 300; i++)
		filled(p[i], n[i], (unsigned)i); /* no block overlaps another */
	/* a block after many is zeroed and apart from the last */
	q = gp_arena_alloc(&a, 1000);
	assert_non_null(q);
	memset(q, 1, 1000);
	r = gp_arena_alloc(&a, 800);
	assert_non_null(r);
	assert_true(r >= q + 1000 || r + 800 <= q);
	all_zero(r, 800);
	filled(p[0], n[0], 0);
	gp_arena_free(&a);
	assert_null(a.chunk);
	gp_arena_free(&a);
}

/* The arena's own struct may live in the arena (a model's does). */
static void
test_arena_inside(void **state)
{
	struct gp_arena a = {0}, *in;

	(void)state;
	in = gp_arena_alloc(&a, sizeof(*in));
	assert_non_null(in);
	*in = a;
	assert_non_null(gp_arena_alloc(in, 3 * MIB));
	gp_arena_free(in);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_blocks),
		cmocka_unit_test(test_growth),
		cmocka_unit_test(test_arena),
		cmocka_unit_test(test_arena_inside),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
