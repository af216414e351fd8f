/* SPDX-License-Identifier: MIT */
/* test_map.c - workspace normalisation, range mapping, the waist point, the body frame
 * and glove rotations (src/core/step/map.c). */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include "core/step/map.h"

static const struct cfg_box ws = {{-0.2f, -0.1f, -0.3f}, {0.2f, 0.3f, 0.1f}};

static void
test_normalize(void **state)
{
	float n[3];
	float c[3] = {0.0f, 0.1f, -0.1f};

	(void)state;
	assert_int_equal(map_normalize(&ws, c, n), 0);
	for (int a = 0; a < 3; a++)
		assert_float_equal(n[a], 0.0f, 1e-6);
	assert_int_equal(map_normalize(&ws, ws.min, n), 0);
	for (int a = 0; a < 3; a++)
		assert_float_equal(n[a], -1.0f, 1e-6);
	assert_int_equal(map_normalize(&ws, ws.max, n), 0);
	for (int a = 0; a < 3; a++)
		assert_float_equal(n[a], 1.0f, 1e-6);
	/* outside: clamped, and flagged per axis */
	assert_int_equal(map_normalize(&ws, (float[3]){0.5f, 0.1f, -0.1f}, n), MAP_CLAMP_X);
	assert_true(n[0] == 1.0f);
	assert_int_equal(map_normalize(&ws, (float[3]){0.0f, -5.0f, 7.0f}, n),
	    MAP_CLAMP_Y | MAP_CLAMP_Z);
	assert_true(n[1] == -1.0f && n[2] == 1.0f);
	assert_int_equal(map_normalize(&ws, (float[3]){0.1f, 0.2f, 0.0f}, n), 0);
	assert_float_equal(n[0], 0.5f, 1e-6);
	assert_float_equal(n[1], 0.5f, 1e-6);
	assert_float_equal(n[2], 0.5f, 1e-6);
	/* NaN: flagged, finite */
	assert_int_equal(map_normalize(&ws, (float[3]){NAN, 0.1f, 0.0f}, n), MAP_CLAMP_X);
	assert_true(n[0] == 0.0f);
}

static void
test_degenerate_box(void **state)
{
	struct cfg_box bad = {{0.0f, 1.0f, 0.0f}, {1.0f, 1.0f, -1.0f}};
	float n[3];

	(void)state;
	assert_int_equal(map_normalize(&bad, (float[3]){0.5f, 1.0f, 0.0f}, n), 0);
	assert_float_equal(n[0], 0.0f, 1e-6);
	assert_true(n[1] == 0.0f && n[2] == 0.0f);
}

static void
test_range_and_waist(void **state)
{
	struct cfg_box r = {{-0.4f, 0.3f, -0.4f}, {0.4f, 1.1f, 0.4f}};
	float o[3], c[3], nl[3] = {-1.0f, 0.5f, 1.0f}, nr[3] = {1.0f, 0.5f, 0.0f};

	(void)state;
	map_range(&r, (float[3]){-1, -1, -1}, o);
	for (int a = 0; a < 3; a++)
		assert_float_equal(o[a], r.min[a], 1e-6);
	map_range(&r, (float[3]){1, 1, 1}, o);
	for (int a = 0; a < 3; a++)
		assert_float_equal(o[a], r.max[a], 1e-6);
	map_box_centre(&r, c);
	map_range(&r, (float[3]){0, 0, 0}, o);
	for (int a = 0; a < 3; a++)
		assert_float_equal(o[a], c[a], 1e-6);
	assert_float_equal(c[1], 0.7f, 1e-6);
	/* waist = map of the average of both hands */
	map_waist(&r, nl, nr, o);
	assert_float_equal(o[0], 0.0f, 1e-6);
	assert_float_equal(o[1], 0.3f + 0.75f * 0.8f, 1e-6);
	assert_float_equal(o[2], 0.0f + 0.5f * 0.4f / 1.0f * 1.0f, 1e-6);
	/* both hands at their centres -> the rest waist point */
	map_waist(&r, (float[3]){0, 0, 0}, (float[3]){0, 0, 0}, o);
	for (int a = 0; a < 3; a++)
		assert_float_equal(o[a], c[a], 1e-6);
}

static void
test_body_frame(void **state)
{
	struct map_body b;
	vec3 p, q, f;
	versor rot;

	(void)state;
	map_body_set(&b, (vec3){1.0f, 0.9f, 2.0f}, (float)M_PI / 2.0f);
	/* origin on the floor under the pelvis */
	map_body_to_world(&b, (vec3){0, 0, 0}, p);
	assert_float_equal(p[0], 1.0f, 1e-6);
	assert_float_equal(p[1], 0.0f, 1e-6);
	assert_float_equal(p[2], 2.0f, 1e-6);
	/* forward (+z body) turned by 90 degrees is +x world */
	map_body_dir_to_world(&b, (vec3){0, 0, 1}, f);
	assert_float_equal(f[0], 1.0f, 1e-6);
	assert_float_equal(f[2], 0.0f, 1e-6);
	/* round trip */
	map_body_to_world(&b, (vec3){0.3f, 0.7f, -0.2f}, p);
	map_world_to_body(&b, p, q);
	assert_float_equal(q[0], 0.3f, 1e-5);
	assert_float_equal(q[1], 0.7f, 1e-5);
	assert_float_equal(q[2], -0.2f, 1e-5);
	/* from a pelvis rotation with pitch and roll: only the yaw counts */
	glm_quatv(rot, 0.8f, (vec3){0, 1, 0});
	{
		versor tilt, full;

		glm_quatv(tilt, 0.4f, (vec3){1, 0, 0});
		glm_quat_mul(rot, tilt, full);
		map_body_set_rot(&b, (vec3){0, 1, 0}, full);
	}
	assert_float_equal(b.heading, 0.8f, 1e-5);
	assert_float_equal(b.rot[1], sinf(0.4f), 1e-5);
	assert_float_equal(b.rot[3], cosf(0.4f), 1e-5);
}

static void
test_yaw(void **state)
{
	versor q, y, t;

	(void)state;
	for (float h = -3.1f; h < 3.1f; h += 0.1f) {
		glm_quatv(q, h, (vec3){0, 1, 0});
		assert_float_equal(map_yaw(q), h, 1e-5);
		map_yaw_quat(q, y);
		assert_true(fabsf(glm_quat_dot(q, y)) > 1.0f - 1e-6f);
	}
	/* near a half turn the yaw quaternion stays exact (no cancellation) */
	for (int k = 0; k < 4; k++) {
		float h = (k & 1 ? -1.0f : 1.0f) * ((float)M_PI - (k < 2 ? 1e-3f : 2e-5f));

		glm_quatv(q, h, (vec3){0, 1, 0});
		map_yaw_quat(q, y);
		assert_true(fabsf(glm_quat_dot(q, y)) > 1.0f - 1e-7f);
	}
	/* facing straight down (pitched 90 degrees): the right axis decides */
	glm_quatv(y, 0.5f, (vec3){0, 1, 0});
	glm_quatv(t, (float)M_PI / 2.0f, (vec3){1, 0, 0});
	glm_quat_mul(y, t, q); /* (cglm's scalar product must not alias) */
	assert_float_equal(map_yaw(q), 0.5f, 1e-4);
	map_yaw_quat(q, y);
	assert_true(isfinite(y[3]) && isfinite(y[1]));
	assert_float_equal(y[1], sinf(0.25f), 1e-4);
	/* turned by pi: finite */
	glm_quatv(q, (float)M_PI, (vec3){0, 1, 0});
	map_yaw_quat(q, y);
	assert_float_equal(fabsf(y[1]), 1.0f, 1e-5);
}

static void
test_ypr(void **state)
{
	versor q;
	vec3 v;

	(void)state;
	/* yaw alone turns forward toward +x */
	map_quat_from_ypr((float[3]){(float)M_PI / 2.0f, 0, 0}, q);
	glm_quat_rotatev(q, (vec3){0, 0, 1}, v);
	assert_float_equal(v[0], 1.0f, 1e-6);
	/* yaw then pitch: pitch about the yawed x axis, so forward tilts within the yawed
	 * vertical plane: yaw 90, pitch -90 (x rotation taking z to +y) points up */
	map_quat_from_ypr((float[3]){(float)M_PI / 2.0f, -(float)M_PI / 2.0f, 0}, q);
	glm_quat_rotatev(q, (vec3){0, 0, 1}, v);
	assert_float_equal(v[1], 1.0f, 1e-6);
	/* roll turns about the (final) forward axis: forward stays put */
	map_quat_from_ypr((float[3]){0.3f, 0.2f, 1.0f}, q);
	{
		versor q2;
		vec3 v2;

		map_quat_from_ypr((float[3]){0.3f, 0.2f, 0.0f}, q2);
		glm_quat_rotatev(q, (vec3){0, 0, 1}, v);
		glm_quat_rotatev(q2, (vec3){0, 0, 1}, v2);
		assert_true(glm_vec3_distance(v, v2) < 1e-6f);
	}
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_normalize),
		cmocka_unit_test(test_degenerate_box),
		cmocka_unit_test(test_range_and_waist),
		cmocka_unit_test(test_body_frame),
		cmocka_unit_test(test_yaw),
		cmocka_unit_test(test_ypr),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
