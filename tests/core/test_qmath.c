/* SPDX-License-Identifier: MIT */
/* test_qmath.c - the per-frame quaternion operations (src/core/base/qmath.h): the SSE2 product,
 * rotate and forward-kinematics node give the references' bits exactly (cglm's product,
 * the plain-C rotate), on unit and non-unit quaternions, signed zeros, tiny and large
 * values, and in place; qmath_quatv gives glm_quatv's. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include <setjmp.h>
#include <cmocka.h>

#include "core/base/qmath.h"

#define N 200000

static uint32_t
next(uint32_t *st)
{
	*st = *st * 1664525u + 1013904223u;
	return *st;
}

/* A float of a random kind: mostly |x| <= 2, sometimes a signed zero, a value near the
 * bottom of the normal range, or a large one. */
static float
rnd(uint32_t *st)
{
	uint32_t k = next(st) >> 24;
	float u = (float)(next(st) >> 8) / 16777216.0f * 4.0f - 2.0f;

	if (k < 8)
		return k & 1 ? -0.0f : 0.0f;
	if (k < 16)
		return u * 1e-30f;
	if (k < 24)
		return u * 1e20f;
	return u;
}

/* The same bits in every float, except that any NaN equals any NaN: which NaN an
 * overflowing input ends in depends on the order a compiler gives commutative operands,
 * in the reference as much as in the fast path. */
static void
assert_same(const float *a, const float *b, int n)
{
	for (int i = 0; i < n; i++)
		if (!(isnan(a[i]) && isnan(b[i])))
			assert_memory_equal(&a[i], &b[i], sizeof(float));
}

static void
rnd_quat(uint32_t *st, versor q, int unit)
{
	for (int i = 0; i < 4; i++)
		q[i] = rnd(st);
	if (unit) {
		float n = sqrtf(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);

		if (n > 1e-10f && isfinite(n))
			for (int i = 0; i < 4; i++)
				q[i] /= n;
	}
}

static void
test_rotate_bits(void **state)
{
	uint32_t st = 7u;

	(void)state;
	for (int k = 0; k < N; k++) {
		versor q;
		vec3 v, a, b, c;

		rnd_quat(&st, q, k % 3 != 0);
		for (int i = 0; i < 3; i++)
			v[i] = rnd(&st);
		qmath_rotate_ref(q, v, a);
		qmath_rotate(q, v, b);
		assert_same(a, b, (int)(sizeof(a) / sizeof(float)));
		glm_vec3_copy(v, c);
		qmath_rotate(q, c, c); /* out may be v */
		assert_same(a, c, (int)(sizeof(a) / sizeof(float)));
	}
}

static void
test_mul_bits(void **state)
{
	uint32_t st = 13u;

	(void)state;
	for (int k = 0; k < N; k++) {
		versor p, q, a, b, c;

		rnd_quat(&st, p, k % 3 != 0);
		rnd_quat(&st, q, k % 5 != 0);
		qmath_mul_ref(p, q, a);
		qmath_mul(p, q, b);
		assert_same(a, b, (int)(sizeof(a) / sizeof(float)));
		glm_quat_copy(p, c);
		qmath_mul(c, q, c); /* out may be p */
		assert_same(a, c, (int)(sizeof(a) / sizeof(float)));
		glm_quat_copy(q, c);
		qmath_mul(p, c, c); /* or q */
		assert_same(a, c, (int)(sizeof(a) / sizeof(float)));
	}
}

static void
test_fk_bits(void **state)
{
	uint32_t st = 11u;

	(void)state;
	for (int k = 0; k < N; k++) {
		versor pr, lr, wa, wb;
		vec3 pp, lp, pa, pb;

		rnd_quat(&st, pr, k % 4 != 0);
		rnd_quat(&st, lr, 1);
		for (int i = 0; i < 3; i++) {
			pp[i] = rnd(&st);
			lp[i] = rnd(&st);
		}
		qmath_fk_ref(pr, pp, lr, lp, wa, pa);
		qmath_fk(pr, pp, lr, lp, wb, pb);
		assert_same(wa, wb, (int)(sizeof(wa) / sizeof(float)));
		assert_same(pa, pb, (int)(sizeof(pa) / sizeof(float)));
	}
}

/* A chain of 1 to 6 nodes in any order of indices. */
static void
test_fk_chain_bits(void **state)
{
	uint32_t st = 17u;

	(void)state;
	for (int k = 0; k < N / 10; k++) {
		versor lrot[8], ra, rb;
		vec3 lpos[8], pa, pb;
		int chain[6], n = 1 + k % 6;

		for (int i = 0; i < 8; i++) {
			rnd_quat(&st, lrot[i], k % 5 != 0);
			for (int c = 0; c < 3; c++)
				lpos[i][c] = rnd(&st);
		}
		for (int i = 0; i < n; i++)
			chain[i] = (int)(next(&st) >> 29);
		qmath_fk_chain_ref(lrot, lpos, chain, n, ra, pa);
		qmath_fk_chain(lrot, lpos, chain, n, rb, pb);
		assert_same(ra, rb, (int)(sizeof(ra) / sizeof(float)));
		assert_same(pa, pb, (int)(sizeof(pa) / sizeof(float)));
	}
}

/* The last node of an array: the SSE loads and stores touch its 12 bytes only (ASan
 * builds catch a read or write past them). */
static void
test_fk_array_end(void **state)
{
	versor *wrot = test_malloc(2 * sizeof(versor));
	vec3 *wpos = test_malloc(2 * sizeof(vec3)), *lpos = test_malloc(2 * sizeof(vec3));
	versor lrot[2] = {{0.0f, 0.0f, 0.0f, 1.0f}, {0.0f, 0.70710678f, 0.0f, 0.70710678f}};

	(void)state;
	glm_quat_copy((versor){0.0f, 0.0f, 0.70710678f, 0.70710678f}, wrot[0]);
	glm_vec3_copy((vec3){1.0f, 2.0f, 3.0f}, wpos[0]);
	glm_vec3_copy((vec3){0.0f, 0.0f, 0.0f}, lpos[0]);
	glm_vec3_copy((vec3){1.0f, 0.0f, 0.0f}, lpos[1]);
	qmath_fk(wrot[0], wpos[0], lrot[1], lpos[1], wrot[1], wpos[1]);
	assert_float_equal(wpos[1][0], 1.0f, 1e-6f);
	assert_float_equal(wpos[1][1], 3.0f, 1e-6f);
	assert_float_equal(wpos[1][2], 3.0f, 1e-6f);
	test_free(wrot);
	test_free(wpos);
	test_free(lpos);
}

/* qmath_quatv gives glm_quatv's bits: at +0 and -0 (where it skips cosf and sinf), on
 * the axes the step uses, and on random angles and axes (signed zeros, tiny, large). */
static void
test_quatv_bits(void **state)
{
	static const float axes[3][3] = {{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f},
	    {-0.0f, 0.6f, -0.8f}};
	uint32_t st = 11u;

	(void)state;
	for (int a = 0; a < 3; a++)
		for (int z = 0; z < 2; z++) {
			versor q, r;
			vec3 ax = {axes[a][0], axes[a][1], axes[a][2]};

			qmath_quatv(q, z ? -0.0f : 0.0f, ax);
			glm_quatv(r, z ? -0.0f : 0.0f, ax);
			assert_memory_equal(q, r, sizeof(q));
		}
	for (int i = 0; i < N; i++) {
		versor q, r;
		vec3 ax = {rnd(&st), rnd(&st), rnd(&st)};
		float ang = rnd(&st);

		qmath_quatv(q, ang, ax);
		glm_quatv(r, ang, ax);
		assert_same(q, r, 4);
	}
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_rotate_bits),
		cmocka_unit_test(test_mul_bits),
		cmocka_unit_test(test_fk_bits),
		cmocka_unit_test(test_fk_chain_bits),
		cmocka_unit_test(test_fk_array_end),
		cmocka_unit_test(test_quatv_bits),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
