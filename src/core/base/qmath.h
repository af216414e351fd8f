/* SPDX-License-Identifier: MIT */
/* qmath.h - the quaternion operations of the per-frame path, inline and alias-safe
 * (out may be an input), for unit quaternions (cglm's rotatev renormalises every call).
 * With SSE2 the 4-wide ones use it; results stay deterministic (no reciprocal estimates:
 * sqrt and division are correctly rounded on every x86). */
#ifndef GP_QMATH_H
#define GP_QMATH_H

#include <cglm/cglm.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#define QMATH_SSE 1

/* A lane shuffle of one register into another (pshufd: no copy first, unlike shufps;
 * shuffles move bits, so the domain does not matter). */
#define QMATH_SHUF(v, z, y, x, w) \
	_mm_castsi128_ps(_mm_shuffle_epi32(_mm_castps_si128(v), _MM_SHUFFLE(z, y, x, w)))

/* p q as cglm's glm_quat_mul_sse2 computes it, operation for operation (so the same
 * bits), given p's w in every lane (pw) as well; glm_quat_mul is the reference. */
static inline __m128
qmath_mul_sse(__m128 p, __m128 pw, __m128 q)
{
	const __m128 s1 = _mm_set_ps(-0.0f, 0.0f, -0.0f, 0.0f);
	const __m128 s2 = _mm_set_ps(-0.0f, -0.0f, 0.0f, 0.0f);
	const __m128 s3 = _mm_set_ps(-0.0f, 0.0f, 0.0f, -0.0f);
	__m128 r = _mm_mul_ps(pw, q);

	r = _mm_add_ps(r, _mm_mul_ps(_mm_xor_ps(QMATH_SHUF(p, 0, 0, 0, 0), s1),
	    QMATH_SHUF(q, 0, 1, 2, 3)));
	r = _mm_add_ps(r, _mm_mul_ps(_mm_xor_ps(QMATH_SHUF(p, 1, 1, 1, 1), s2),
	    QMATH_SHUF(q, 1, 0, 3, 2)));
	return _mm_add_ps(r, _mm_mul_ps(_mm_xor_ps(QMATH_SHUF(p, 2, 2, 2, 2), s3),
	    QMATH_SHUF(q, 2, 3, 0, 1)));
}

/* a . b in every lane, summed as (x + y) + (z + w) in all of them */
static inline __m128
qmath_dot4_sse(__m128 a, __m128 b)
{
	__m128 m = _mm_mul_ps(a, b);
	__m128 s = _mm_add_ps(m, QMATH_SHUF(m, 2, 3, 0, 1));

	return _mm_add_ps(s, QMATH_SHUF(s, 1, 0, 3, 2));
}

/* q / |q| for a non-zero q; a (near) zero q gives the identity. */
static inline __m128
qmath_normalize_sse(__m128 q)
{
	__m128 n2 = qmath_dot4_sse(q, q);

	if (!(_mm_cvtss_f32(n2) > 1e-20f))
		return _mm_set_ps(1.0f, 0.0f, 0.0f, 0.0f);
	return _mm_div_ps(q, _mm_sqrt_ps(n2));
}
#endif

/* out = p q (apply q, then p): the reference, cglm's product with SSE2. */
static inline void
qmath_mul_ref(const versor p, const versor q, versor out)
{
#if defined(QMATH_SSE)
	/* cglm's SSE2 product loads both operands before it stores: alias-safe */
	glm_quat_mul((float *)p, (float *)q, out);
#else
	float x = p[3] * q[0] + p[0] * q[3] + p[1] * q[2] - p[2] * q[1];
	float y = p[3] * q[1] - p[0] * q[2] + p[1] * q[3] + p[2] * q[0];
	float z = p[3] * q[2] + p[0] * q[1] - p[1] * q[0] + p[2] * q[3];
	float w = p[3] * q[3] - p[0] * q[0] - p[1] * q[1] - p[2] * q[2];

	out[0] = x;
	out[1] = y;
	out[2] = z;
	out[3] = w;
#endif
}

/* out = p q: qmath_mul_ref's bits (out may be p or q). */
static inline void
qmath_mul(const versor p, const versor q, versor out)
{
#if defined(QMATH_SSE)
	/* both operands are loaded before the store: alias-safe */
	__m128 a = _mm_loadu_ps(p);

	_mm_storeu_ps(out, qmath_mul_sse(a, QMATH_SHUF(a, 3, 3, 3, 3), _mm_loadu_ps(q)));
#else
	qmath_mul_ref(p, q, out);
#endif
}

/* out = q v q^-1 for unit q: v + 2 w (u x v) + 2 u x (u x v), with u the vector part.
 * The plain-C reference; qmath_rotate is the same operations lane by lane with SSE2. */
static inline void
qmath_rotate_ref(const versor q, const vec3 v, vec3 out)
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

#if defined(QMATH_SSE)
/* A vec3 as (x, y, z, 0) without reading past its 12 bytes (the last node of an array). */
static inline __m128
qmath_load3_sse(const float *v)
{
	return _mm_movelh_ps(_mm_loadl_pi(_mm_setzero_ps(), (const __m64 *)v), _mm_load_ss(v + 2));
}

static inline void
qmath_store3_sse(float *out, __m128 r)
{
	_mm_storel_pi((__m64 *)out, r);
	_mm_store_ss(out + 2, _mm_movehl_ps(r, r));
}

/* qmath_rotate_ref on registers: each lane does lane 0's operations on the next axis
 * (yzx and zxy are the cross product's rotations of the axes), in the same order, so the
 * bits are the reference's (no contraction: -ffp-contract=off, and SSE2 has no FMA). */
static inline __m128
qmath_rotate_w_sse(__m128 q, __m128 w, __m128 v)
{
	const __m128 two = _mm_set1_ps(2.0f);
	__m128 q_yzx = QMATH_SHUF(q, 3, 0, 2, 1);
	__m128 q_zxy = QMATH_SHUF(q, 3, 1, 0, 2);
	__m128 t = _mm_mul_ps(two, _mm_sub_ps(_mm_mul_ps(q_yzx, QMATH_SHUF(v, 3, 1, 0, 2)),
	    _mm_mul_ps(q_zxy, QMATH_SHUF(v, 3, 0, 2, 1))));
	__m128 c = _mm_sub_ps(_mm_mul_ps(q_yzx, QMATH_SHUF(t, 3, 1, 0, 2)),
	    _mm_mul_ps(q_zxy, QMATH_SHUF(t, 3, 0, 2, 1)));

	return _mm_add_ps(_mm_add_ps(v, _mm_mul_ps(w, t)), c);
}

static inline __m128
qmath_rotate_sse(__m128 q, __m128 v)
{
	return qmath_rotate_w_sse(q, QMATH_SHUF(q, 3, 3, 3, 3), v);
}
#endif

/* out = q v q^-1 (out may be v): qmath_rotate_ref's bits. */
static inline void
qmath_rotate(const versor q, const vec3 v, vec3 out)
{
#if defined(QMATH_SSE)
	qmath_store3_sse(out, qmath_rotate_sse(_mm_loadu_ps(q), qmath_load3_sse(v)));
#else
	qmath_rotate_ref(q, v, out);
#endif
}

/* One node of forward kinematics from its parent's world transform (pr, pp) and its
 * local one (lr, lp): wr = pr lr, wp = pp + pr lp pr^-1.  The outputs may not alias the
 * parent's.  qmath_fk_ref is the plain-C reference; both give the same bits. */
static inline void
qmath_fk_ref(const versor pr, const vec3 pp, const versor lr, const vec3 lp, versor wr,
    vec3 wp)
{
	vec3 t;

	qmath_mul_ref(pr, lr, wr);
	qmath_rotate_ref(pr, lp, t);
	glm_vec3_add((float *)pp, t, wp);
}

static inline void
qmath_fk(const versor pr, const vec3 pp, const versor lr, const vec3 lp, versor wr, vec3 wp)
{
#if defined(QMATH_SSE)
	__m128 q = _mm_loadu_ps(pr), w = QMATH_SHUF(q, 3, 3, 3, 3);

	qmath_store3_sse(wp, _mm_add_ps(qmath_load3_sse(pp),
	    qmath_rotate_w_sse(q, w, qmath_load3_sse(lp))));
	_mm_storeu_ps(wr, qmath_mul_sse(q, w, _mm_loadu_ps(lr)));
#else
	qmath_fk_ref(pr, pp, lr, lp, wr, wp);
#endif
}

/* The world transform at the end of a chain of nodes, from chain[n - 1] (its local
 * transform taken as world: a root) down to chain[0], n >= 1: each step moves the position
 * by the rotation so far, then turns the rotation, as qmath_fk does node by node.
 * qmath_fk_chain_ref is the plain reference; both give the same bits. */
static inline void
qmath_fk_chain_ref(versor *lrot, vec3 *lpos, const int *chain, int n, versor rot, vec3 pos)
{
	glm_quat_copy(lrot[chain[n - 1]], rot);
	glm_vec3_copy(lpos[chain[n - 1]], pos);
	for (int k = n - 2; k >= 0; k--) {
		vec3 t;

		qmath_rotate_ref(rot, lpos[chain[k]], t);
		glm_vec3_add(pos, t, pos);
		qmath_mul_ref(rot, lrot[chain[k]], rot);
	}
}

static inline void
qmath_fk_chain(versor *lrot, vec3 *lpos, const int *chain, int n, versor rot, vec3 pos)
{
#if defined(QMATH_SSE)
	__m128 r = _mm_loadu_ps(lrot[chain[n - 1]]), p = qmath_load3_sse(lpos[chain[n - 1]]);

	for (int k = n - 2; k >= 0; k--) {
		__m128 w = QMATH_SHUF(r, 3, 3, 3, 3);

		p = _mm_add_ps(p, qmath_rotate_w_sse(r, w, qmath_load3_sse(lpos[chain[k]])));
		r = qmath_mul_sse(r, w, _mm_loadu_ps(lrot[chain[k]]));
	}
	_mm_storeu_ps(rot, r);
	qmath_store3_sse(pos, p);
#else
	qmath_fk_chain_ref(lrot, lpos, chain, n, rot, pos);
#endif
}

/* q / |q|; a (near) zero q becomes the identity. */
static inline void
qmath_normalize(versor q)
{
#if defined(QMATH_SSE)
	_mm_storeu_ps(q, qmath_normalize_sse(_mm_loadu_ps(q)));
#else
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
#endif
}

/* glm_quatv's rotation by angle about axis, its bits: an angle of zero (of either
 * sign: a foot flat on the floor, the usual case) skips cosf and sinf, whose values there
 * are exact (cos +-0 = 1, sin +-0 = +-0, C17 F.10.1). */
static inline void
qmath_quatv(versor q, float angle, const vec3 axis)
{
	float a = angle * 0.5f, c, s;
	vec3 k;

	if (a == 0.0f) {
		c = 1.0f;
		s = a;
	} else {
		c = cosf(a);
		s = sinf(a);
	}
	glm_normalize_to((float *)axis, k);
	q[0] = s * k[0];
	q[1] = s * k[1];
	q[2] = s * k[2];
	q[3] = c;
}

#endif
