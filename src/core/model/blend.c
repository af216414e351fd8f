/* SPDX-License-Identifier: MIT */
/* blend.c - posture weights (inverse-distance kernel) and quaternion pose blends.
 *
 * Why nlerp, not iterated slerp: a weighted sum of sign-aligned unit quaternions followed
 * by one normalisation is order independent (iterated pairwise slerp is not: the result
 * depends on which pair is blended first), exact at weight 1, costs no trigonometry, and
 * for key postures a few tens of degrees apart its angular error against the true
 * spherical average is a small fraction of a degree.  Its speed is not constant along the
 * arc, which does not matter for weights that vary smoothly with the waist point. */
#include "core/model/blend.h"

#include <math.h>

#include "core/base/err.h"
#include "core/base/qmath.h"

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

/* The poses that take part (weight > 0; not NaN) and the heaviest. */
static int
blend_active(const float *w, int n, int *act, int *best)
{
	int na = 0;

	*best = 0;
	for (int i = 0; i < n; i++) {
		if (w[i] > w[*best])
			*best = i;
		if (w[i] > 0.0f)
			act[na++] = i;
	}
	return na;
}

#if !defined(QMATH_SSE)
/* out = (x, y, z, s) r */
static void
scale_to(versor out, float x, float y, float z, float s, float r)
{
	out[0] = x * r;
	out[1] = y * r;
	out[2] = z * r;
	out[3] = s * r;
}
#endif

#if defined(QMATH_SSE)
/* Four joints at a time in structure-of-arrays form (one register per component), so
 * the hemisphere test and the weighted sum of a pose cost a few instructions per four
 * joints.  A pose whose dot with the running sum is negative is added with its weight's
 * sign bit flipped.  The tail (count % 4) goes one joint at a time. */
static void
blend_run4(const float *const *row, const __m128 *wv, int na, int j, int best_j,
    versor **pose, int best, versor *out)
{
	const __m128 sign = _mm_set1_ps(-0.0f), zero = _mm_setzero_ps();
	__m128 ax = zero, ay = zero, az = zero, aw = zero, n2, r;

	for (int a = 0; a < na; a++) {
		__m128 x = _mm_loadu_ps(row[a] + 4 * j), y = _mm_loadu_ps(row[a] + 4 * j + 4);
		__m128 z = _mm_loadu_ps(row[a] + 4 * j + 8), w = _mm_loadu_ps(row[a] + 4 * j + 12);
		__m128 d, wa;

		_MM_TRANSPOSE4_PS(x, y, z, w);
		d = _mm_add_ps(_mm_add_ps(_mm_mul_ps(ax, x), _mm_mul_ps(ay, y)),
		    _mm_add_ps(_mm_mul_ps(az, z), _mm_mul_ps(aw, w)));
		wa = _mm_xor_ps(wv[a], _mm_and_ps(_mm_cmplt_ps(d, zero), sign));
		ax = _mm_add_ps(ax, _mm_mul_ps(wa, x));
		ay = _mm_add_ps(ay, _mm_mul_ps(wa, y));
		az = _mm_add_ps(az, _mm_mul_ps(wa, z));
		aw = _mm_add_ps(aw, _mm_mul_ps(wa, w));
	}
	n2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(ax, ax), _mm_mul_ps(ay, ay)),
	    _mm_add_ps(_mm_mul_ps(az, az), _mm_mul_ps(aw, aw)));
	r = _mm_sqrt_ps(n2);
	ax = _mm_div_ps(ax, r);
	ay = _mm_div_ps(ay, r);
	az = _mm_div_ps(az, r);
	aw = _mm_div_ps(aw, r);
	_MM_TRANSPOSE4_PS(ax, ay, az, aw);
	_mm_storeu_ps(out[j], ax);
	_mm_storeu_ps(out[j + 1], ay);
	_mm_storeu_ps(out[j + 2], az);
	_mm_storeu_ps(out[j + 3], aw);
	/* a vanished sum (only possible with cancelling weights) takes the heaviest pose */
	for (int k = 0; k < 4; k++) {
		float v[4];

		_mm_storeu_ps(v, n2);
		if (!(v[k] > 1e-12f))
			glm_quat_copy(pose[best][best_j + k], out[j + k]);
	}
}

static void
blend_run(versor **pose, const float *w, const int *act, int na, int count, int best,
    versor *out)
{
	const __m128 sign = _mm_set1_ps(-0.0f), zero = _mm_setzero_ps();
	__m128 wv[BLEND_MAX_POSES];
	const float *row[BLEND_MAX_POSES];
	int j = 0;

	for (int a = 0; a < na; a++) {
		wv[a] = _mm_set1_ps(w[act[a]]);
		row[a] = pose[act[a]][0];
	}
	for (; j + 4 <= count; j += 4)
		blend_run4(row, wv, na, j, j, pose, best, out);
	for (; j < count; j++) {
		__m128 acc = zero, n2;

		for (int a = 0; a < na; a++) {
			__m128 p = _mm_loadu_ps(row[a] + 4 * j);
			__m128 neg = _mm_cmplt_ps(qmath_dot4_sse(acc, p), zero);

			acc = _mm_add_ps(acc, _mm_mul_ps(_mm_xor_ps(wv[a], _mm_and_ps(neg, sign)), p));
		}
		n2 = qmath_dot4_sse(acc, acc);
		if (!(_mm_cvtss_f32(n2) > 1e-12f))
			glm_quat_copy(pose[best][j], out[j]);
		else
			_mm_storeu_ps(out[j], _mm_div_ps(acc, _mm_sqrt_ps(n2)));
	}
}
#else
static void
blend_run(versor **pose, const float *w, const int *act, int na, int count, int best,
    versor *out)
{
	for (int j = 0; j < count; j++) {
		float x = 0.0f, y = 0.0f, z = 0.0f, s = 0.0f, n2;

		for (int a = 0; a < na; a++) {
			const float *p = pose[act[a]][j];
			float wi = w[act[a]];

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
		scale_to(out[j], x, y, z, s, 1.0f / sqrtf(n2));
	}
}
#endif

void
blend_poses(versor **pose, const float *w, int n, int count, versor *out)
{
	int act[BLEND_MAX_POSES], na, best;

	if (n > BLEND_MAX_POSES)
		n = BLEND_MAX_POSES;
	na = blend_active(w, n, act, &best); /* weights <= 0 (and NaN) take no part */
	blend_run(pose, w, act, na, count, best, out);
}

size_t
blend_packed_floats(int n, int count)
{
	if (n < 1 || count < 1)
		return 0;
	return (size_t)16 * (size_t)n * (size_t)((count + 3) / 4);
}

void
blend_pack(versor **pose, int n, int count, float *packed)
{
	for (int b = 0; b < (count + 3) / 4; b++)
		for (int i = 0; i < n; i++) {
			float *blk = packed + ((size_t)b * (size_t)n + (size_t)i) * 16;

			for (int k = 0; k < 4; k++)
				for (int c = 0; c < 4; c++)
					blk[4 * c + k] = 4 * b + k < count ? pose[i][4 * b + k][c] : 0.0f;
		}
}

#if defined(QMATH_SSE)
/* blend_run4 and blend_run's one-joint tail do the same operations per lane, so every
 * block (the padded last one too) goes four joints at a time; padding lanes are never
 * stored. */
void
blend_poses_packed(const float *packed, const float *w, int n, int count, versor *out)
{
	const __m128 sign = _mm_set1_ps(-0.0f), zero = _mm_setzero_ps();
	__m128 wv[BLEND_MAX_POSES];
	int act[BLEND_MAX_POSES], na, best;

	if (n > BLEND_MAX_POSES)
		n = BLEND_MAX_POSES;
	na = blend_active(w, n, act, &best);
	for (int a = 0; a < na; a++)
		wv[a] = _mm_set1_ps(w[act[a]]);
	for (int j = 0; j < count; j += 4) {
		const float *blk = packed + (size_t)(j / 4) * (size_t)n * 16;
		__m128 ax = zero, ay = zero, az = zero, aw = zero, n2, r;
		int ok;

		/* the first pose meets a zero sum: its dot is 0 (or NaN), never negative */
		if (na > 0) {
			const float *q = blk + (size_t)act[0] * 16;

			ax = _mm_add_ps(zero, _mm_mul_ps(wv[0], _mm_loadu_ps(q)));
			ay = _mm_add_ps(zero, _mm_mul_ps(wv[0], _mm_loadu_ps(q + 4)));
			az = _mm_add_ps(zero, _mm_mul_ps(wv[0], _mm_loadu_ps(q + 8)));
			aw = _mm_add_ps(zero, _mm_mul_ps(wv[0], _mm_loadu_ps(q + 12)));
		}
		for (int a = 1; a < na; a++) {
			const float *q = blk + (size_t)act[a] * 16;
			__m128 x = _mm_loadu_ps(q), y = _mm_loadu_ps(q + 4);
			__m128 z = _mm_loadu_ps(q + 8), ww = _mm_loadu_ps(q + 12);
			__m128 d = _mm_add_ps(_mm_add_ps(_mm_mul_ps(ax, x), _mm_mul_ps(ay, y)),
			    _mm_add_ps(_mm_mul_ps(az, z), _mm_mul_ps(aw, ww)));
			__m128 wa = _mm_xor_ps(wv[a], _mm_and_ps(_mm_cmplt_ps(d, zero), sign));

			ax = _mm_add_ps(ax, _mm_mul_ps(wa, x));
			ay = _mm_add_ps(ay, _mm_mul_ps(wa, y));
			az = _mm_add_ps(az, _mm_mul_ps(wa, z));
			aw = _mm_add_ps(aw, _mm_mul_ps(wa, ww));
		}
		n2 = _mm_add_ps(_mm_add_ps(_mm_mul_ps(ax, ax), _mm_mul_ps(ay, ay)),
		    _mm_add_ps(_mm_mul_ps(az, az), _mm_mul_ps(aw, aw)));
		ok = _mm_movemask_ps(_mm_cmpgt_ps(n2, _mm_set1_ps(1e-12f)));
		r = _mm_sqrt_ps(n2);
		ax = _mm_div_ps(ax, r);
		ay = _mm_div_ps(ay, r);
		az = _mm_div_ps(az, r);
		aw = _mm_div_ps(aw, r);
		_MM_TRANSPOSE4_PS(ax, ay, az, aw);
		if (j + 4 <= count && ok == 15) {
			_mm_storeu_ps(out[j], ax);
			_mm_storeu_ps(out[j + 1], ay);
			_mm_storeu_ps(out[j + 2], az);
			_mm_storeu_ps(out[j + 3], aw);
			continue;
		}
		{
			__m128 lane[4] = {ax, ay, az, aw};

			for (int k = 0; k < 4 && j + k < count; k++) {
				if (ok >> k & 1) {
					_mm_storeu_ps(out[j + k], lane[k]);
					continue;
				}
				/* a vanished sum (only possible with cancelling weights) takes the
				 * heaviest pose */
				for (int c = 0; c < 4; c++)
					out[j + k][c] = blk[(size_t)best * 16 + 4 * (size_t)c + (size_t)k];
			}
		}
	}
}
#else
void
blend_poses_packed(const float *packed, const float *w, int n, int count, versor *out)
{
	int act[BLEND_MAX_POSES], na, best;

	if (n > BLEND_MAX_POSES)
		n = BLEND_MAX_POSES;
	na = blend_active(w, n, act, &best);
	for (int j = 0; j < count; j++) {
		const float *blk = packed + (size_t)(j / 4) * (size_t)n * 16;
		float x = 0.0f, y = 0.0f, z = 0.0f, s = 0.0f, n2;
		int k = j % 4;

		for (int a = 0; a < na; a++) {
			const float *q = blk + (size_t)act[a] * 16;
			float wi = w[act[a]];

			if (x * q[k] + y * q[4 + k] + z * q[8 + k] + s * q[12 + k] < 0.0f)
				wi = -wi;
			x += wi * q[k];
			y += wi * q[4 + k];
			z += wi * q[8 + k];
			s += wi * q[12 + k];
		}
		n2 = x * x + y * y + z * z + s * s;
		if (!(n2 > 1e-12f)) {
			for (int c = 0; c < 4; c++)
				out[j][c] = blk[(size_t)best * 16 + 4 * (size_t)c + (size_t)k];
			continue;
		}
		scale_to(out[j], x, y, z, s, 1.0f / sqrtf(n2));
	}
}
#endif

static float
clamp01(float t)
{
	return t > 0.0f ? (t < 1.0f ? t : 1.0f) : 0.0f; /* NaN -> 0 */
}

void
blend_nlerp(const versor a, const versor b, float t, versor out)
{
#if defined(QMATH_SSE)
	__m128 qa = _mm_loadu_ps(a), qb = _mm_loadu_ps(b);
	__m128 neg = _mm_cmplt_ps(qmath_dot4_sse(qa, qb), _mm_setzero_ps());
	__m128 tb = _mm_xor_ps(_mm_set1_ps(t), _mm_and_ps(neg, _mm_set1_ps(-0.0f)));
	__m128 r = _mm_add_ps(_mm_mul_ps(_mm_set1_ps(1.0f - t), qa), _mm_mul_ps(tb, qb));

	_mm_storeu_ps(out, qmath_normalize_sse(r));
#else
	float d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
	float sa = 1.0f - t, sb = d < 0.0f ? -t : t;

	out[0] = sa * a[0] + sb * b[0];
	out[1] = sa * a[1] + sb * b[1];
	out[2] = sa * a[2] + sb * b[2];
	out[3] = sa * a[3] + sb * b[3];
	qmath_normalize(out);
#endif
}

#if defined(QMATH_SSE)
/* nlerp of joints j..j+3 in structure-of-arrays form, as in blend_run4.  After sign
 * alignment |sum| >= cos(pi/4) for unit inputs; anything else (a zero quaternion) makes
 * it return 0 before storing, for the careful per-joint path. */
static int
pair4(versor *a, versor *b, __m128 ta, __m128 tb, int j, versor *out)
{
	const __m128 sign = _mm_set1_ps(-0.0f), zero = _mm_setzero_ps();
	__m128 x = _mm_loadu_ps(a[j]), y = _mm_loadu_ps(a[j + 1]);
	__m128 z = _mm_loadu_ps(a[j + 2]), w = _mm_loadu_ps(a[j + 3]);
	__m128 bx = _mm_loadu_ps(b[j]), by = _mm_loadu_ps(b[j + 1]);
	__m128 bz = _mm_loadu_ps(b[j + 2]), bw = _mm_loadu_ps(b[j + 3]);
	__m128 d, wb, r;

	_MM_TRANSPOSE4_PS(x, y, z, w);
	_MM_TRANSPOSE4_PS(bx, by, bz, bw);
	d = _mm_add_ps(_mm_add_ps(_mm_mul_ps(x, bx), _mm_mul_ps(y, by)),
	    _mm_add_ps(_mm_mul_ps(z, bz), _mm_mul_ps(w, bw)));
	wb = _mm_xor_ps(tb, _mm_and_ps(_mm_cmplt_ps(d, zero), sign));
	x = _mm_add_ps(_mm_mul_ps(ta, x), _mm_mul_ps(wb, bx));
	y = _mm_add_ps(_mm_mul_ps(ta, y), _mm_mul_ps(wb, by));
	z = _mm_add_ps(_mm_mul_ps(ta, z), _mm_mul_ps(wb, bz));
	w = _mm_add_ps(_mm_mul_ps(ta, w), _mm_mul_ps(wb, bw));
	r = _mm_sqrt_ps(_mm_add_ps(_mm_add_ps(_mm_mul_ps(x, x), _mm_mul_ps(y, y)),
	    _mm_add_ps(_mm_mul_ps(z, z), _mm_mul_ps(w, w))));
	if (_mm_movemask_ps(_mm_cmpgt_ps(r, _mm_set1_ps(1e-6f))) != 15)
		return 0;
	x = _mm_div_ps(x, r);
	y = _mm_div_ps(y, r);
	z = _mm_div_ps(z, r);
	w = _mm_div_ps(w, r);
	_MM_TRANSPOSE4_PS(x, y, z, w);
	_mm_storeu_ps(out[j], x);
	_mm_storeu_ps(out[j + 1], y);
	_mm_storeu_ps(out[j + 2], z);
	_mm_storeu_ps(out[j + 3], w);
	return 1;
}
#endif

void
blend_pair(versor *a, versor *b, float t, int count, versor *out)
{
	int j = 0;

	t = clamp01(t);
	if (t == 0.0f || t == 1.0f) {
		versor *src = t == 0.0f ? a : b;

		for (j = 0; j < count; j++)
			glm_quat_copy(src[j], out[j]);
		return;
	}
#if defined(QMATH_SSE)
	for (; j + 4 <= count; j += 4)
		if (!pair4(a, b, _mm_set1_ps(1.0f - t), _mm_set1_ps(t), j, out))
			for (int k = j; k < j + 4; k++)
				blend_nlerp(a[k], b[k], t, out[k]);
#endif
	for (; j < count; j++)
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
