/* blend.c - posture weights (inverse-distance kernel) and quaternion pose blends.
 *
 * Why nlerp, not iterated slerp: a weighted sum of sign-aligned unit quaternions followed
 * by one normalisation is order independent (iterated pairwise slerp is not: the result
 * depends on which pair is blended first), exact at weight 1, costs no trigonometry, and
 * for key postures a few tens of degrees apart its angular error against the true
 * spherical average is a small fraction of a degree.  Its speed is not constant along the
 * arc, which does not matter for weights that vary smoothly with the waist point. */
#include "core/blend.h"

#include <math.h>

#include "core/err.h"
#include "core/qmath.h"

#define BLEND_EXACT 1e-6f /* m: closer than this to a q_i is that posture exactly */

int
blend_weights(vec3 *q, int n, const vec3 x, float *w)
{
	float sum = 0.0f;

	if (n < 1 || n > BLEND_MAX_POSES)
		return GP_EINVAL;
	/* Shepard's kernel w_i ~ 1 / d_i^2: smooth, positive, exact at each q_i (its weight
	 * goes to 1 there) with zero gradient, and far from all q_i it tends to the plain
	 * average.  No width to tune, so the key postures' q_i alone shape the blend. */
	for (int i = 0; i < n; i++) {
		vec3 dv;
		float d2;

		glm_vec3_sub(q[i], (float *)x, dv);
		d2 = glm_vec3_norm2(dv);
		if (!(d2 == d2)) {
			d2 = 1e30f; /* a NaN point counts as very far */
		} else if (d2 <= BLEND_EXACT * BLEND_EXACT) {
			for (int j = 0; j < n; j++)
				w[j] = j == i ? 1.0f : 0.0f;
			return GP_OK;
		}
		w[i] = 1.0f / d2;
		sum += w[i];
	}
	if (!(sum > 0.0f) || !isfinite(sum)) {
		for (int i = 0; i < n; i++)
			w[i] = 1.0f / (float)n;
		return GP_OK;
	}
	for (int i = 0; i < n; i++)
		w[i] /= sum;
	return GP_OK;
}

void
blend_poses(versor **pose, const float *w, int n, int count, versor *out)
{
	int best = 0;

	for (int i = 1; i < n; i++)
		if (w[i] > w[best])
			best = i;
	for (int j = 0; j < count; j++) {
		float x = 0.0f, y = 0.0f, z = 0.0f, s = 0.0f, n2, r;

		for (int i = 0; i < n; i++) {
			const float *p = pose[i][j];
			float wi = w[i];

			if (!(wi > 0.0f))
				continue;
			/* same hemisphere as the running sum, so q and -q count the same */
			if (x * p[0] + y * p[1] + z * p[2] + s * p[3] < 0.0f)
				wi = -wi;
			x += wi * p[0];
			y += wi * p[1];
			z += wi * p[2];
			s += wi * p[3];
		}
		n2 = x * x + y * y + z * z + s * s;
		if (!(n2 > 1e-12f)) {
			glm_quat_copy(pose[best][j], out[j]);
			continue;
		}
		r = 1.0f / sqrtf(n2);
		out[j][0] = x * r;
		out[j][1] = y * r;
		out[j][2] = z * r;
		out[j][3] = s * r;
	}
}

void
blend_positions(vec3 **pos, const float *w, int n, int count, vec3 *out)
{
	for (int j = 0; j < count; j++) {
		float x = 0.0f, y = 0.0f, z = 0.0f;

		for (int i = 0; i < n; i++) {
			if (!(w[i] > 0.0f))
				continue;
			x += w[i] * pos[i][j][0];
			y += w[i] * pos[i][j][1];
			z += w[i] * pos[i][j][2];
		}
		out[j][0] = x;
		out[j][1] = y;
		out[j][2] = z;
	}
}

static float
clamp01(float t)
{
	return t > 0.0f ? (t < 1.0f ? t : 1.0f) : 0.0f; /* NaN -> 0 */
}

void
blend_nlerp(const versor a, const versor b, float t, versor out)
{
	float d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
	float sa = 1.0f - t, sb = d < 0.0f ? -t : t;

	out[0] = sa * a[0] + sb * b[0];
	out[1] = sa * a[1] + sb * b[1];
	out[2] = sa * a[2] + sb * b[2];
	out[3] = sa * a[3] + sb * b[3];
	qmath_normalize(out);
}

void
blend_pair(versor *a, versor *b, float t, int count, versor *out)
{
	t = clamp01(t);
	if (t == 0.0f) {
		for (int j = 0; j < count; j++)
			glm_quat_copy(a[j], out[j]);
		return;
	}
	if (t == 1.0f) {
		for (int j = 0; j < count; j++)
			glm_quat_copy(b[j], out[j]);
		return;
	}
	for (int j = 0; j < count; j++)
		blend_nlerp(a[j], b[j], t, out[j]);
}

void
blend_pair_positions(vec3 *a, vec3 *b, float t, int count, vec3 *out)
{
	t = clamp01(t);
	for (int j = 0; j < count; j++)
		for (int k = 0; k < 3; k++)
			out[j][k] = (1.0f - t) * a[j][k] + t * b[j][k]; /* exact at 0 and 1 */
}

float
blend_ease(float x)
{
	x = clamp01(x);
	return x * x * (3.0f - 2.0f * x);
}
