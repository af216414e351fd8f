/* SPDX-License-Identifier: MIT */
/* test_blend.c - posture weights and quaternion blends (src/core/model/blend.c): weights of 0
 * and 1 reproduce an input, weights sum to 1, sign alignment, the ease curve. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include "core/model/blend.h"
#include "core/base/err.h"

#define NJ 7
#define NP 5

static float
rnd(uint32_t *st)
{
	*st = *st * 1664525u + 1013904223u;
	return (float)(*st >> 8) / 16777216.0f;
}

static void
rand_quat(uint32_t *st, versor q)
{
	vec3 ax = {rnd(st) - 0.5f, rnd(st) - 0.5f, rnd(st) - 0.5f};

	glm_vec3_normalize(ax);
	glm_quatv(q, 2.0f * (rnd(st) - 0.5f) * 2.5f, ax);
}

/* The five default key postures' waist points (docs/design.md Table 1's geometry). */
static vec3 keys[NP] = {
	{0.0f, 0.7f, 0.0f}, {0.0f, 0.7f, 0.3f}, {0.0f, 0.7f, -0.3f}, {0.3f, 0.7f, 0.0f},
	{-0.3f, 0.7f, 0.0f},
};

static void
test_weights_validity(void **state)
{
	float w[BLEND_MAX_POSES + 1];
	vec3 q[BLEND_MAX_POSES + 1] = {{0}};
	vec3 x = {0, 0, 0};

	(void)state;
	assert_int_equal(blend_weights(q, 0, x, w), GP_EINVAL);
	assert_int_equal(blend_weights(q, BLEND_MAX_POSES + 1, x, w), GP_EINVAL);
	assert_int_equal(blend_weights(q, 1, (vec3){5, 5, 5}, w), GP_OK);
	assert_float_equal(w[0], 1.0f, 0.0);
}

static void
test_weights_exact_and_sum(void **state)
{
	float w[NP];
	uint32_t st = 7u;

	(void)state;
	for (int i = 0; i < NP; i++) {
		assert_int_equal(blend_weights(keys, NP, keys[i], w), GP_OK);
		for (int j = 0; j < NP; j++)
			assert_true(w[j] == (i == j ? 1.0f : 0.0f));
	}
	for (int it = 0; it < 2000; it++) {
		vec3 x = {rnd(&st) - 0.5f, 0.3f + 0.8f * rnd(&st), rnd(&st) - 0.5f};
		float sum = 0.0f;

		assert_int_equal(blend_weights(keys, NP, x, w), GP_OK);
		for (int j = 0; j < NP; j++) {
			assert_true(w[j] >= 0.0f && w[j] <= 1.0f);
			sum += w[j];
		}
		assert_float_equal(sum, 1.0f, 1e-5);
	}
	/* continuity near a key point: almost all weight on it */
	assert_int_equal(blend_weights(keys, NP, (vec3){0.3001f, 0.7f, 0.0f}, w), GP_OK);
	assert_true(w[3] > 0.999f);
	/* the nearer posture always weighs more */
	assert_int_equal(blend_weights(keys, NP, (vec3){0.2f, 0.7f, 0.05f}, w), GP_OK);
	assert_true(w[3] > w[0] && w[0] > w[1] && w[1] > w[2] && w[0] > w[4]);
	/* a NaN point gives finite weights summing to 1 */
	assert_int_equal(blend_weights(keys, NP, (vec3){NAN, 0.7f, 0.0f}, w), GP_OK);
	assert_float_equal(w[0] + w[1] + w[2] + w[3] + w[4], 1.0f, 1e-5);
}

static void
test_poses_reproduce(void **state)
{
	versor data[NP][NJ], out[NJ];
	versor *pose[NP];
	uint32_t st = 99u;

	(void)state;
	for (int i = 0; i < NP; i++) {
		pose[i] = data[i];
		for (int j = 0; j < NJ; j++)
			rand_quat(&st, data[i][j]);
	}
	/* make some inputs the negated (same rotation) quaternion */
	glm_vec4_negate(data[2][3]);
	glm_vec4_negate(data[4][0]);
	for (int k = 0; k < NP; k++) {
		float w[NP] = {0};

		w[k] = 1.0f;
		blend_poses(pose, w, NP, NJ, out);
		for (int j = 0; j < NJ; j++)
			for (int c = 0; c < 4; c++)
				assert_float_equal(out[j][c], data[k][j][c], 1e-6);
	}
	/* a blend of postures is unit and lies "between": equal weights of two rotations
	 * about one axis give the half angle, whatever the inputs' signs */
	{
		versor a[1], b[1], o[1];
		versor *pp[2] = {a, b};
		float w2[2] = {0.5f, 0.5f};

		glm_quatv(a[0], 0.2f, (vec3){0, 1, 0});
		glm_quatv(b[0], 1.0f, (vec3){0, 1, 0});
		glm_vec4_negate(b[0]);
		blend_poses(pp, w2, 2, 1, o);
		assert_float_equal(fabsf(o[0][1]), sinf(0.3f), 1e-6);
		assert_float_equal(fabsf(o[0][3]), cosf(0.3f), 1e-6);
		assert_true(o[0][1] * o[0][3] > 0.0f);
	}
	{
		float w[NP] = {0.1f, 0.3f, 0.2f, 0.15f, 0.25f};

		blend_poses(pose, w, NP, NJ, out);
		for (int j = 0; j < NJ; j++)
			assert_float_equal(glm_quat_norm(out[j]), 1.0f, 1e-5);
	}
}

static void
test_positions(void **state)
{
	vec3 a[2] = {{1, 2, 3}, {-1, 0, 4}}, b[2] = {{0, 0, 0}, {5, 5, 5}}, o[2];

	(void)state;
	blend_pair_positions(a, b, 0.0f, 2, o);
	assert_true(glm_vec3_eqv(o[0], a[0]) && glm_vec3_eqv(o[1], a[1]));
	blend_pair_positions(a, b, 1.0f, 2, o);
	assert_true(glm_vec3_eqv(o[0], b[0]) && glm_vec3_eqv(o[1], b[1]));
	blend_pair_positions(a, b, 7.0f, 2, o);
	assert_true(glm_vec3_eqv(o[1], b[1]));
}

static void
test_pair(void **state)
{
	versor a[NJ], b[NJ], o[NJ];
	uint32_t st = 5u;

	(void)state;
	for (int j = 0; j < NJ; j++) {
		rand_quat(&st, a[j]);
		rand_quat(&st, b[j]);
	}
	blend_pair(a, b, 0.0f, NJ, o);
	for (int j = 0; j < NJ; j++)
		assert_true(glm_vec4_eqv(o[j], a[j]));
	blend_pair(a, b, 1.0f, NJ, o);
	for (int j = 0; j < NJ; j++)
		assert_true(glm_vec4_eqv(o[j], b[j]));
	blend_pair(a, b, -3.0f, NJ, o);
	for (int j = 0; j < NJ; j++)
		assert_true(glm_vec4_eqv(o[j], a[j]));
	/* zero quaternions (garbage in) never give NaN */
	{
		versor z[NJ] = {{0}};

		blend_pair(z, z, 0.5f, NJ, o);
		for (int j = 0; j < NJ; j++)
			for (int c = 0; c < 4; c++)
				assert_true(isfinite(o[j][c]));
	}
	/* continuity in t, and the shortest arc even with a negated input */
	glm_vec4_negate(b[0]);
	for (float t = 0.0f; t < 1.0f; t += 0.01f) {
		versor p, q;

		blend_nlerp(a[0], b[0], t, p);
		blend_nlerp(a[0], b[0], t + 0.01f, q);
		assert_true(fabsf(glm_quat_dot(p, q)) > cosf(0.05f));
		assert_float_equal(glm_quat_norm(p), 1.0f, 1e-5);
	}
}

static void
test_ease(void **state)
{
	(void)state;
	assert_true(blend_ease(0.0f) == 0.0f);
	assert_true(blend_ease(1.0f) == 1.0f);
	assert_true(blend_ease(-1.0f) == 0.0f);
	assert_true(blend_ease(2.0f) == 1.0f);
	assert_float_equal(blend_ease(0.5f), 0.5f, 1e-7);
	assert_true(blend_ease(NAN) == 0.0f);
	for (float x = 0.0f; x < 1.0f; x += 0.01f)
		assert_true(blend_ease(x + 0.01f) >= blend_ease(x));
	/* zero slope at the ends */
	assert_true(blend_ease(0.001f) < 1e-5f);
	assert_true(1.0f - blend_ease(0.999f) < 1e-5f);
}

/* Packed poses blend to blend_poses's bits: every block size (1 to 19 joints), 1 to 6
 * poses, weights that are one-hot, random, partly zero, negative or NaN, and weights so
 * small that the sum counts as vanished (the heaviest pose is taken). */
static void
test_packed_matches(void **state)
{
	enum { MJ = 19, MP = 6 };
	static versor data[MP][MJ];
	static float packed[16 * MP * ((MJ + 3) / 4)];
	versor *pose[MP], a[MJ], b[MJ];
	uint32_t st = 5u;

	(void)state;
	assert_int_equal(blend_packed_floats(MP, MJ), sizeof(packed) / sizeof(packed[0]));
	assert_int_equal(blend_packed_floats(0, MJ), 0);
	for (int i = 0; i < MP; i++) {
		pose[i] = data[i];
		for (int j = 0; j < MJ; j++)
			rand_quat(&st, data[i][j]);
	}
	glm_vec4_negate(data[1][2]);
	for (int i = 0; i < MP; i++)
		data[i][5][1] = -0.0f; /* a signed zero in every pose */
	for (int count = 1; count <= MJ; count++)
		for (int n = 1; n <= MP; n++) {
			blend_pack(pose, n, count, packed);
			for (int trial = 0; trial < 40; trial++) {
				float w[MP], sum = 0.0f;

				for (int i = 0; i < n; i++) {
					w[i] = rnd(&st);
					if (trial % 5 == 1 && i % 2 == 0)
						w[i] = 0.0f;
					if (trial % 7 == 3 && i == n - 1)
						w[i] = -0.3f;
					if (trial % 11 == 4 && i == 0)
						w[i] = NAN;
					sum += w[i];
				}
				if (trial % 5 == 0)
					for (int i = 0; i < n; i++)
						w[i] = i == trial % n ? 1.0f : 0.0f;
				else if (trial % 3 == 0 && sum > 0.0f && sum == sum)
					for (int i = 0; i < n; i++)
						w[i] /= sum;
				blend_poses(pose, w, n, count, a);
				blend_poses_packed(packed, w, n, count, b);
				assert_memory_equal(a, b, (size_t)count * sizeof(versor));
			}
		}
	/* weights so small that the sum counts as vanished: the heaviest pose, here the
	 * second (and on some joints only, with a pose scaled down there) */
	for (int j = 0; j < MJ; j += 3)
		glm_vec4_scale(data[0][j], 1e-3f, data[0][j]);
	for (int count = 1; count <= MJ; count++) {
		float w[3] = {2e-7f, 3e-7f, 0.0f};

		blend_pack(pose, 3, count, packed);
		blend_poses(pose, w, 3, count, a);
		blend_poses_packed(packed, w, 3, count, b);
		assert_memory_equal(a, b, (size_t)count * sizeof(versor));
		assert_memory_equal(b[0], data[1][0], sizeof(versor));
	}
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_weights_validity),
		cmocka_unit_test(test_weights_exact_and_sum),
		cmocka_unit_test(test_poses_reproduce),
		cmocka_unit_test(test_positions),
		cmocka_unit_test(test_pair),
		cmocka_unit_test(test_ease),
		cmocka_unit_test(test_packed_matches),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
