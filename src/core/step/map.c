/* SPDX-License-Identifier: MIT */
/* map.c - workspace normalisation, range mapping, the waist point and the body frame.
 * Everything here is a handful of multiply-adds; only map_body_set calls sin/cos. */
#include "core/step/map.h"

#include <math.h>

int
map_normalize(const struct cfg_box *ws, const float p[3], float n[3])
{
	int clamp = 0;

	for (int a = 0; a < 3; a++) {
		float span = ws->max[a] - ws->min[a];
		float v;

		if (!(span > 0.0f)) {
			/* config_validate rejects this; stay finite anyway */
			n[a] = 0.0f;
			continue;
		}
		v = 2.0f * (p[a] - ws->min[a]) / span - 1.0f;
		if (v != v) {
			n[a] = 0.0f;
			clamp |= 1 << a;
		} else if (v < -1.0f) {
			n[a] = -1.0f;
			clamp |= 1 << a;
		} else if (v > 1.0f) {
			n[a] = 1.0f;
			clamp |= 1 << a;
		} else {
			n[a] = v;
		}
	}
	return clamp;
}

void
map_range(const struct cfg_box *range, const float n[3], float out[3])
{
	for (int a = 0; a < 3; a++)
		out[a] = range->min[a] + 0.5f * (n[a] + 1.0f) * (range->max[a] - range->min[a]);
}

void
map_waist(const struct cfg_box *range_waist, const float n_left[3],
    const float n_right[3], float out[3])
{
	float avg[3];

	for (int a = 0; a < 3; a++)
		avg[a] = 0.5f * (n_left[a] + n_right[a]);
	map_range(range_waist, avg, out);
}

void
map_box_centre(const struct cfg_box *b, float out[3])
{
	for (int a = 0; a < 3; a++)
		out[a] = 0.5f * (b->min[a] + b->max[a]);
}

void
map_body_set(struct map_body *b, const vec3 pelvis_ws, float heading)
{
	float h = isfinite(heading) ? heading : 0.0f;

	b->origin[0] = pelvis_ws[0];
	b->origin[1] = 0.0f;
	b->origin[2] = pelvis_ws[2];
	b->heading = h;
	b->rot[0] = 0.0f;
	b->rot[1] = sinf(0.5f * h);
	b->rot[2] = 0.0f;
	b->rot[3] = cosf(0.5f * h);
}

static void yaw_dir(const versor q, float *fx, float *fz);
static void yaw_quat_of(float fx, float fz, versor out);

void
map_body_set_rot(struct map_body *b, const vec3 pelvis_ws, const versor pelvis_rot)
{
	float fx, fz;

	b->origin[0] = pelvis_ws[0];
	b->origin[1] = 0.0f;
	b->origin[2] = pelvis_ws[2];
	/* map_yaw and map_yaw_quat of pelvis_rot, its floor direction found once */
	yaw_dir(pelvis_rot, &fx, &fz);
	b->heading = atan2f(fx, fz);
	yaw_quat_of(fx, fz, b->rot);
}

void
map_body_place(struct map_body *b, const vec3 pelvis_ws, const versor pelvis_rot)
{
	float fx, fz;

	b->origin[0] = pelvis_ws[0];
	b->origin[1] = 0.0f;
	b->origin[2] = pelvis_ws[2];
	yaw_dir(pelvis_rot, &fx, &fz);
	yaw_quat_of(fx, fz, b->rot);
}

/* R_y(h) applied to (x, y, z) with c = cos h, s = sin h recovered from the half-angle
 * quaternion: c = w^2 - y^2, s = 2 w y. */
static void
rot_y(const versor q, float sign, const vec3 v, vec3 out)
{
	float c = q[3] * q[3] - q[1] * q[1];
	float s = sign * 2.0f * q[3] * q[1];
	float x = v[0], z = v[2];

	out[0] = c * x + s * z;
	out[1] = v[1];
	out[2] = -s * x + c * z;
}

void
map_body_to_world(const struct map_body *b, const vec3 p_bs, vec3 out_ws)
{
	rot_y(b->rot, 1.0f, p_bs, out_ws);
	glm_vec3_add(out_ws, (float *)b->origin, out_ws);
}

void
map_body_dir_to_world(const struct map_body *b, const vec3 d_bs, vec3 out_ws)
{
	rot_y(b->rot, 1.0f, d_bs, out_ws);
}

void
map_world_to_body(const struct map_body *b, const vec3 p_ws, vec3 out_bs)
{
	vec3 d;

	glm_vec3_sub((float *)p_ws, (float *)b->origin, d);
	rot_y(b->rot, -1.0f, d, out_bs);
}

/* The floor direction (fx, fz) that defines the heading: the forward axis of q, or, when
 * that is within ~0.6 degrees of vertical, the right axis turned back by 90 degrees. */
static void
yaw_dir(const versor q, float *fx, float *fz)
{
	vec3 f, r;
	vec3 zf = {0.0f, 0.0f, 1.0f}, xr = {1.0f, 0.0f, 0.0f};

	glm_quat_rotatev((float *)q, zf, f);
	if (f[0] * f[0] + f[2] * f[2] > 1e-4f) {
		*fx = f[0];
		*fz = f[2];
		return;
	}
	/* R_y(h)(1,0,0) = (cos h, 0, -sin h): forward (sin h, cos h) = (-r.z, r.x) */
	glm_quat_rotatev((float *)q, xr, r);
	*fx = -r[2];
	*fz = r[0];
	if (*fx * *fx + *fz * *fz <= 1e-12f) {
		*fx = 0.0f;
		*fz = 1.0f;
	}
}

float
map_yaw(const versor q)
{
	float fx, fz;

	yaw_dir(q, &fx, &fz);
	return atan2f(fx, fz);
}

/* The yaw-only rotation of the floor direction (fx, fz). */
static void
yaw_quat_of(float fx, float fz, versor out)
{
	float hw, hy, len;

	/* cos h = fz, sin h = fx (up to the scale L); the half-angle (cos h/2, sin h/2) is
	 * the direction of (L + cos, sin), or, past 90 degrees, of the equal
	 * (|sin|, sign(sin) (L - cos)), which does not cancel near h = pi */
	len = sqrtf(fx * fx + fz * fz);
	if (fz >= 0.0f) {
		hw = len + fz;
		hy = fx;
	} else {
		hw = fabsf(fx);
		hy = fx < 0.0f ? fz - len : len - fz;
	}
	len = sqrtf(hw * hw + hy * hy);
	hw /= len; /* len >= the floor vector's length > 0 */
	hy /= len;
	out[0] = 0.0f;
	out[1] = hy;
	out[2] = 0.0f;
	out[3] = hw;
}

void
map_yaw_quat(const versor q, versor out)
{
	float fx, fz;

	yaw_dir(q, &fx, &fz);
	yaw_quat_of(fx, fz, out);
}

void
map_quat_from_ypr(const float ypr[3], versor out)
{
	versor qy, qx, qz, t;

	glm_quatv(qy, ypr[0], (vec3){0.0f, 1.0f, 0.0f});
	glm_quatv(qx, ypr[1], (vec3){1.0f, 0.0f, 0.0f});
	glm_quatv(qz, ypr[2], (vec3){0.0f, 0.0f, 1.0f});
	glm_quat_mul(qy, qx, t);
	glm_quat_mul(t, qz, out);
}
