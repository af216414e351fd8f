/* qmath.h - the two quaternion operations of the per-frame path, inline and alias-safe
 * (out may be an input), for unit quaternions (cglm's rotatev renormalises every call). */
#ifndef GP_QMATH_H
#define GP_QMATH_H

#include <cglm/cglm.h>

/* out = p q (apply q, then p). */
static inline void
qmath_mul(const versor p, const versor q, versor out)
{
	float x = p[3] * q[0] + p[0] * q[3] + p[1] * q[2] - p[2] * q[1];
	float y = p[3] * q[1] - p[0] * q[2] + p[1] * q[3] + p[2] * q[0];
	float z = p[3] * q[2] + p[0] * q[1] - p[1] * q[0] + p[2] * q[3];
	float w = p[3] * q[3] - p[0] * q[0] - p[1] * q[1] - p[2] * q[2];

	out[0] = x;
	out[1] = y;
	out[2] = z;
	out[3] = w;
}

/* out = q v q^-1 for unit q: v + 2 w (u x v) + 2 u x (u x v), with u the vector part. */
static inline void
qmath_rotate(const versor q, const vec3 v, vec3 out)
{
	float tx = 2.0f * (q[1] * v[2] - q[2] * v[1]);
	float ty = 2.0f * (q[2] * v[0] - q[0] * v[2]);
	float tz = 2.0f * (q[0] * v[1] - q[1] * v[0]);
	float x = v[0] + q[3] * tx + (q[1] * tz - q[2] * ty);
	float y = v[1] + q[3] * ty + (q[2] * tx - q[0] * tz);
	float z = v[2] + q[3] * tz + (q[0] * ty - q[1] * tx);

	out[0] = x;
	out[1] = y;
	out[2] = z;
}

/* q / |q|; a (near) zero q becomes the identity. */
static inline void
qmath_normalize(versor q)
{
	float n2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
	float r;

	if (!(n2 > 1e-20f)) {
		q[0] = q[1] = q[2] = 0.0f;
		q[3] = 1.0f;
		return;
	}
	r = 1.0f / sqrtf(n2);
	q[0] *= r;
	q[1] *= r;
	q[2] *= r;
	q[3] *= r;
}

#endif
