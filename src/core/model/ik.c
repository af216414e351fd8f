/* SPDX-License-Identifier: MIT */
/* ik.c - analytic two-bone IK: a hinge solve at the mid joint (law of cosines projected on
 * the hinge plane), then a swing and a swivel of the start joint, then sub-tree FK.
 *
 * Glossary: _ws world space; s, m, e the start, mid and end joint positions; k the hinge
 * axis (world); A = s - m, B = e - m; _par / _perp the parts along k / across it.
 *
 * No acos or atan2 at all: every rotation is built from a cosine and a sine through the
 * half-angle identity (cos t/2, sin t/2) = normalise(1 + cos t, sin t) (see half_angle
 * for its stable form near t = pi, where the axis is known anyway). */
#include "core/model/ik.h"

#include <math.h>
#include <string.h>

#include "core/base/err.h"
#include "core/base/qmath.h"

#define IK_EPS 1e-6f        /* metres: shorter vectors have no direction */
#define IK_POLE_BLEND 0.25f /* sine of the pole-to-line angle below which pole_fallback
                             * is faded in */

struct mid_solve {
	vec3 k;          /* hinge axis, world */
	float len_max;   /* start-end distance of the straight (fully open) limb */
	float hs, hw;    /* the hinge rotation's half-angle sine and cosine */
	int ok;          /* 0: a bone is zero or along the hinge; no hinge rotation */
};

/* dest -= a s */
static void
sub_scaled(const vec3 a, float s, vec3 dest)
{
	dest[0] -= a[0] * s;
	dest[1] -= a[1] * s;
	dest[2] -= a[2] * s;
}

/* (cos t/2, sin t/2) from (C, S) = (L cos t, L sin t), L > 0: the direction of
 * (L + C, S), or for t past 90 degrees the equal direction (|S|, sign(S) (L - C)), since
 * (L + C)(L - C) = S^2.  The second form keeps t near 180 degrees exact: there L + C
 * cancels to rounding noise while L - C is about 2 L, and at exactly 180 degrees either
 * sign of S gives the same rotation.  No normalisation of the inputs is needed. */
static inline void
half_angle(float L, float C, float S, float *hw, float *hs)
{
	float x, y, n2, r;

	if (C >= 0.0f) {
		x = L + C;
		y = S;
	} else {
		x = fabsf(S);
		y = S < 0.0f ? C - L : L - C;
	}
	n2 = x * x + y * y;
	if (!(n2 > 0.0f) || !isfinite(n2)) {
		*hw = 1.0f; /* L = 0 or NaN: no rotation */
		*hs = 0.0f;
		return;
	}
	r = 1.0f / sqrtf(n2);
	*hw = x * r;
	*hs = y * r;
}

/* Shortest rotation taking a onto b, given lab = |a| |b| > 0: the normalised
 * (a x b, lab + a . b).  Opposite vectors turn by pi about `hint` made perpendicular to a
 * (or about any perpendicular when hint is useless). */
static void
quat_from_to(const vec3 a, const vec3 b, float lab, const vec3 hint, versor out)
{
	float d = glm_vec3_dot((float *)a, (float *)b);
	vec3 ax, an;

	if (lab + d > 1e-6f * lab) {
		glm_vec3_cross((float *)a, (float *)b, ax);
		glm_quat_init(out, ax[0], ax[1], ax[2], lab + d);
		qmath_normalize(out);
		return;
	}
	glm_vec3_normalize_to((float *)a, an);
	glm_vec3_scale(an, glm_vec3_dot(an, (float *)hint), ax);
	glm_vec3_sub((float *)hint, ax, ax);
	if (glm_vec3_norm2(ax) < 1e-8f) {
		vec3 t = {1.0f, 0.0f, 0.0f};

		if (fabsf(an[0]) > 0.9f)
			glm_vec3_copy((vec3){0.0f, 1.0f, 0.0f}, t);
		glm_vec3_cross(an, t, ax);
	}
	glm_vec3_normalize(ax);
	glm_quat_init(out, ax[0], ax[1], ax[2], 0.0f);
}

static inline float
soften_reach(float d, float len, float soften)
{
	float da, ds, a;

	/* Softening: past da = soften * len the aimed reach follows
	 *   r(d) = da + ds * a / (1 + a),   a = (d - da) / ds,   ds = len - da,
	 * which has r(da) = da and slope 1 there (so the pose has no kink as the target
	 * crosses da) and approaches len only as d -> infinity: the limb is never pulled
	 * fully straight, so the mid joint never snaps.  At d = len the reach is
	 * da + ds / 2.  No transcendental function, unlike the exponential form. */
	if (!(len > 0.0f))
		return 0.0f;
	if (!(d > 0.0f))
		return 0.0f;
	if (!(soften < 1.0f))
		return d < len ? d : len;
	if (soften < 0.0f)
		soften = 0.0f;
	da = soften * len;
	if (d <= da)
		return d;
	ds = len - da;
	a = (d - da) / ds;
	return da + ds * a / (1.0f + a);
}

float
ik_soften(float d, float len, float soften)
{
	return soften_reach(d, len, soften);
}

/* The fold limit, the softening's mirror image at the near end: from db = (1 + F) lo
 * inward the aimed reach follows
 *   r(d) = db - ds * a / (1 + a),   a = (db - d) / ds,   ds = F lo,
 * with r(db) = db and slope 1 there, and r > lo for every d >= 0 (r(0) is about
 * 1.04 lo): a target that passes through the shoulder moves the hand smoothly around
 * the sphere of radius lo instead of folding the elbow flat. */
static inline float
fold_reach(float d, float lo)
{
	float ds = IK_FOLD_SOFT * lo, db = lo + ds, a;

	if (!(d < db) || !(ds > 0.0f))
		return d;
	a = (db - (d > 0.0f ? d : 0.0f)) / ds;
	return db - ds * a / (1.0f + a);
}

float
ik_fold_reach(float d, float lo)
{
	return fold_reach(d, lo);
}

/* World transform of node i from its parent's (FK, skel.c's formulas). */
static inline void
fk_node(const struct skel *s, int i, versor *lrot, vec3 *lpos, versor *wrot, vec3 *wpos)
{
	int p = s->parent[i];

	if (p < 0) {
		glm_quat_copy(lrot[i], wrot[i]);
		glm_vec3_copy(lpos[i], wpos[i]);
		return;
	}
	qmath_fk(wrot[p], wpos[p], lrot[i], lpos[i], wrot[i], wpos[i]);
}

void
ik_subtree_fk(const struct skel *s, int root, versor *lrot, vec3 *lpos, versor *wrot,
    vec3 *wpos)
{
	/* in[i + 1]: node i lies in root's sub-tree; in[0] stands for "no parent".  A node
	 * after root has its parent before it: before root (cleared here), root, or a node
	 * after root (set by then). */
	unsigned char in[SKEL_MAX_NODES + 1];
	const int *parent = s->parent;
	int n = s->n < SKEL_MAX_NODES ? s->n : SKEL_MAX_NODES;

	if (root < 0 || root >= n)
		return;
	fk_node(s, root, lrot, lpos, wrot, wpos);
	memset(in, 0, (size_t)root + 1);
	in[root + 1] = 1;
	for (int i = root + 1; i < n; i++) {
		int p = parent[i];
		unsigned char c = in[p + 1];

		in[i + 1] = c;
		if (c) /* then p >= root */
			qmath_fk(wrot[p], wpos[p], lrot[i], lpos[i], wrot[i], wpos[i]);
	}
}

/* One past start's sub-tree when the sub-tree is the run of nodes right after it, else
 * 0.  A later node in the sub-tree would be the child of one in the run, the first such
 * one at least. */
static int
subtree_run(const struct skel *s, int start)
{
	int end = skel_subtree_end(s, start);

	for (int i = end; i < s->n; i++)
		if (s->parent[i] >= start && s->parent[i] < end)
			return 0;
	return end;
}

void
ik_pose_fk(const struct skel *s, const struct ik_two_bone *jobs, int njobs, versor *lrot,
    vec3 *lpos, versor *wrot, vec3 *wpos)
{
	/* f[i]: bit 0 on a job's chain (start .. end), bit 1 inside a job's sub-tree */
	unsigned char f[SKEL_MAX_NODES];
	const int *parent = s->parent;
	int n = s->n < SKEL_MAX_NODES ? s->n : SKEL_MAX_NODES;

	memset(f, 0, (size_t)n);
	for (int k = 0; k < njobs; k++) {
		int st = jobs[k].start;

		if (st < 0 || st >= n || jobs[k].end < 0 || jobs[k].end >= n)
			continue;
		for (int i = jobs[k].end; i > st; i = s->parent[i])
			f[i] |= 1;
		f[st] |= 3;
	}
	for (int i = 0, p; i < n; i++) {
		p = parent[i];
		if (p >= 0 && (f[p] & 2))
			f[i] |= 2;
		if ((f[i] & 3) == 2)
			continue;
		if (p < 0) {
			glm_quat_copy(lrot[i], wrot[i]);
			glm_vec3_copy(lpos[i], wpos[i]);
		} else {
			qmath_fk(wrot[p], wpos[p], lrot[i], lpos[i], wrot[i], wpos[i]);
		}
	}
}

/* The hinge's scalars from the parts of A and B along k (apar, bpar) and across it (la,
 * lb): the reach, whether the target is inside it, and the cosine and sine that place the
 * new B_perp; 0 when a bone has no part across the hinge (no hinge rotation).  Inlined
 * into both solves (gcc would call it, with its nine arguments, from the two). */
static inline __attribute__((always_inline)) int
mid_angle(const struct ik_two_bone *job, float d, float apar, float bpar, float la,
    float lb, struct mid_solve *ms, int *inside, float *c_out, float *sn_out)
{
	float h2, r, c, min2;

	h2 = (apar - bpar) * (apar - bpar);
	ms->len_max = sqrtf(h2 + (la + lb) * (la + lb));
	min2 = h2 + (la - lb) * (la - lb);
	ms->hs = 0.0f;
	ms->hw = 1.0f;
	ms->ok = la > IK_EPS && lb > IK_EPS;
	r = soften_reach(d, ms->len_max, job->soften);
	if (job->min_cos < 1.0f) {
		/* the reach at the least angle, on the hinge plane */
		float lo2 = h2 + la * la + lb * lb - 2.0f * la * lb * job->min_cos;
		float db = (1.0f + IK_FOLD_SOFT) * (1.0f + IK_FOLD_SOFT) * lo2;

		if (d * d < db && lo2 > min2)
			r = fold_reach(r, sqrtf(lo2));
	}
	*inside = d <= r + 1e-6f && d + 1e-6f >= r && d * d + 1e-6f >= min2 &&
	    d <= ms->len_max + 1e-6f;
	if (!ms->ok)
		return 0;
	c = (h2 + la * la + lb * lb - (r * r < min2 ? min2 : r * r)) / (2.0f * la * lb);
	c = c < -1.0f ? -1.0f : c > 1.0f ? 1.0f : c;
	*c_out = c;
	*sn_out = -sqrtf(1.0f - c * c);
	return 1;
}

/* Hinge solve.  Rotating B about k through m by t keeps B_par and turns B_perp, so
 *   |A - R B|^2 = (A_par - B_par)^2 + |A_perp|^2 + |B_perp|^2 - 2 A_perp . R B_perp
 * and the aimed reach r fixes the cosine of the angle between A_perp and R B_perp:
 *   c = (h2 + la^2 + lb^2 - r^2) / (2 la lb)   (law of cosines on the hinge plane).
 * Bending one way only: the new B_perp is placed at the signed angle -acos(c) from
 * A_perp about k (positive hinge rotations close the limb from straight, which sits at
 * +-pi), whatever side the pose had it on.  Vectors stay unnormalised: the direction
 * c A_perp + sin (k x A_perp) has length la, so the turn from B_perp to it has cosine and
 * sine scaled by la lb, which half_angle takes as they are. */
static void
solve_mid(const struct ik_two_bone *job, const vec3 s, const vec3 m, const vec3 e,
    const versor wmid, float d, struct mid_solve *ms, int *inside)
{
	vec3 A, B, kxa, dir, cr;
	float apar, bpar, la, lb, c, sn;

	qmath_rotate(wmid, job->mid_axis, ms->k);
	glm_vec3_sub((float *)s, (float *)m, A);
	glm_vec3_sub((float *)e, (float *)m, B);
	apar = glm_vec3_dot(A, ms->k);
	bpar = glm_vec3_dot(B, ms->k);
	sub_scaled(ms->k, apar, A);
	sub_scaled(ms->k, bpar, B);
	la = glm_vec3_norm(A);
	lb = glm_vec3_norm(B);
	if (!mid_angle(job, d, apar, bpar, la, lb, ms, inside, &c, &sn))
		return;
	glm_vec3_cross(ms->k, A, kxa);
	glm_vec3_scale(A, c, dir);
	glm_vec3_muladds(kxa, sn, dir);
	glm_vec3_cross(B, dir, cr);
	half_angle(la * lb, glm_vec3_dot(B, dir), glm_vec3_dot(ms->k, cr), &ms->hw, &ms->hs);
}

/* pole_dir's usual case: the pole's part across u in out, and 1 when that is all
 * (the pole not near the line); 0 when pole_fallback would be faded in. */
static inline __attribute__((always_inline)) int
pole_alone(const struct ik_two_bone *job, const vec3 s, const vec3 u, vec3 out, float *p2o,
    float *pp2o)
{
	vec3 p;
	float p2, pp2;

	if (job->pole_is_point)
		glm_vec3_sub((float *)job->pole, (float *)s, p);
	else
		glm_vec3_copy((float *)job->pole, p);
	p2 = glm_vec3_norm2(p);
	sub_scaled(u, glm_vec3_dot(p, (float *)u), p);
	pp2 = glm_vec3_norm2(p);
	glm_vec3_copy(p, out);
	*p2o = p2;
	*pp2o = pp2;
	return pp2 >= IK_POLE_BLEND * IK_POLE_BLEND * p2 && p2 > IK_EPS * IK_EPS;
}

int
ik_pole_dir_alone(const struct ik_two_bone *job, const vec3 s, const vec3 u, vec3 out)
{
	float p2, pp2;

	return pole_alone(job, s, u, out, &p2, &pp2);
}

/* The direction (across the unit start->target line u) the mid joint should point to:
 * the pole, with pole_fallback faded in as the pole nears the line (its sine to the line
 * below IK_POLE_BLEND).  Not normalised.  0 when both fail. */
static int
pole_dir(const struct ik_two_bone *job, const vec3 s, const vec3 u, vec3 out)
{
	vec3 f;
	float p2, pp2, lp, lf, t, wf;

	if (pole_alone(job, s, u, out, &p2, &pp2))
		return 1; /* the usual case: the pole alone */
	lp = sqrtf(p2);
	t = lp > IK_EPS ? sqrtf(pp2) / lp : 0.0f;
	if (lp > IK_EPS)
		glm_vec3_scale(out, 1.0f / lp, out);
	else
		glm_vec3_zero(out);
	glm_vec3_copy((float *)job->pole_fallback, f);
	lf = glm_vec3_norm(f);
	wf = 1.0f - t / IK_POLE_BLEND;
	if (lf > IK_EPS) {
		sub_scaled(u, glm_vec3_dot(f, (float *)u), f);
		glm_vec3_muladds(f, wf * wf / lf, out);
	}
	return glm_vec3_norm2(out) > 1e-10f;
}

int
ik_pole_dir(const struct ik_two_bone *job, const vec3 s, const vec3 u, vec3 out)
{
	return pole_dir(job, s, u, out);
}

/* Start joint: swing the end (after the hinge rotation, at e1) onto the line toward the
 * target, then swivel about that line so the mid joint points along the pole.  A target
 * at the start joint has no line: the start rotation is left alone. */
static void
solve_start(const struct ik_two_bone *job, const vec3 s, const vec3 m, const vec3 e1,
    const vec3 k, float d, versor q_ws)
{
	vec3 u, v, w, pp, cr;
	float v2, w2, pp2, hw, hs;
	versor qa, qt;

	glm_quat_identity(q_ws);
	if (!(d > IK_EPS) || !isfinite(d))
		return; /* no line to the target (or a NaN target): keep the start rotation */
	glm_vec3_sub((float *)job->target, (float *)s, u);
	glm_vec3_scale(u, 1.0f / d, u);
	glm_vec3_sub((float *)e1, (float *)s, v);
	v2 = glm_vec3_norm2(v);
	if (v2 > IK_EPS * IK_EPS)
		quat_from_to(v, u, sqrtf(v2), k, qa);
	else
		glm_quat_identity(qa);
	glm_vec3_sub((float *)m, (float *)s, w);
	qmath_rotate(qa, w, w);
	sub_scaled(u, glm_vec3_dot(w, u), w);
	w2 = glm_vec3_norm2(w);
	glm_quat_copy(qa, q_ws);
	if (w2 <= IK_EPS * IK_EPS || !pole_dir(job, s, u, pp))
		return; /* straight limb or no usable pole: no swivel to set */
	pp2 = glm_vec3_norm2(pp);
	glm_vec3_cross(w, pp, cr);
	half_angle(sqrtf(w2 * pp2), glm_vec3_dot(w, pp), glm_vec3_dot(u, cr), &hw, &hs);
	glm_quat_init(qt, u[0] * hs, u[1] * hs, u[2] * hs, hw);
	qmath_mul(qt, qa, q_ws);
}

#if defined(QMATH_SSE)
/* --- the same solve on registers ----------------------------------------------------
 * solve_mid and solve_start with each vec3 in a register (lane 3 zero): lane-wise
 * operations are the scalar ones, a dot product sums (x + y) + z as glm_vec3_dot does,
 * a cross product is glm_vec3_cross's, so the bits are the plain functions' (test_ik runs
 * ik_two_bone_run_ref beside ik_two_bone_run).  The rare paths (a pole along the line,
 * opposite vectors) go through the plain functions on the stored values. */

static inline float
dot3_sse(__m128 a, __m128 b)
{
	__m128 m = _mm_mul_ps(a, b);

	return _mm_cvtss_f32(_mm_add_ss(_mm_add_ss(m, QMATH_SHUF(m, 1, 1, 1, 1)),
	    QMATH_SHUF(m, 2, 2, 2, 2)));
}

static inline __m128
cross3_sse(__m128 a, __m128 b)
{
	return _mm_sub_ps(_mm_mul_ps(QMATH_SHUF(a, 3, 0, 2, 1), QMATH_SHUF(b, 3, 1, 0, 2)),
	    _mm_mul_ps(QMATH_SHUF(a, 3, 1, 0, 2), QMATH_SHUF(b, 3, 0, 2, 1)));
}

/* a - k s, as sub_scaled */
static inline __m128
sub_scaled_sse(__m128 a, __m128 k, float s)
{
	return _mm_sub_ps(a, _mm_mul_ps(k, _mm_set1_ps(s)));
}

static void
solve_mid_sse(const struct ik_two_bone *job, __m128 s, __m128 m, __m128 e,
    const versor wmid, float d, struct mid_solve *ms, __m128 *kout, int *inside)
{
	__m128 k = qmath_rotate_sse(_mm_loadu_ps(wmid), qmath_load3_sse(job->mid_axis));
	__m128 A = _mm_sub_ps(s, m), B = _mm_sub_ps(e, m), dir, cr;
	float apar, bpar, la, lb, c, sn;

	*kout = k;
	qmath_store3_sse(ms->k, k);
	apar = dot3_sse(A, k);
	bpar = dot3_sse(B, k);
	A = sub_scaled_sse(A, k, apar);
	B = sub_scaled_sse(B, k, bpar);
	la = sqrtf(dot3_sse(A, A));
	lb = sqrtf(dot3_sse(B, B));
	if (!mid_angle(job, d, apar, bpar, la, lb, ms, inside, &c, &sn))
		return;
	dir = _mm_add_ps(_mm_mul_ps(A, _mm_set1_ps(c)),
	    _mm_mul_ps(cross3_sse(k, A), _mm_set1_ps(sn)));
	cr = cross3_sse(B, dir);
	half_angle(la * lb, dot3_sse(B, dir), dot3_sse(k, cr), &ms->hw, &ms->hs);
}

static void
solve_start_sse(const struct ik_two_bone *job, __m128 s, __m128 m, __m128 e1, __m128 k,
    float d, versor q_ws)
{
	__m128 u, v, w, pp, p;
	float v2, w2, pp2, p2, hw, hs;
	versor qa, qt;

	glm_quat_identity(q_ws);
	if (!(d > IK_EPS) || !isfinite(d))
		return;
	u = _mm_mul_ps(_mm_sub_ps(qmath_load3_sse(job->target), s), _mm_set1_ps(1.0f / d));
	v = _mm_sub_ps(e1, s);
	v2 = dot3_sse(v, v);
	if (v2 > IK_EPS * IK_EPS) {
		float lab = sqrtf(v2), dd = dot3_sse(v, u);

		if (lab + dd > 1e-6f * lab) {
			vec3 ax; /* quat_from_to's usual case */

			qmath_store3_sse(ax, cross3_sse(v, u));
			glm_quat_init(qa, ax[0], ax[1], ax[2], lab + dd);
			qmath_normalize(qa);
		} else {
			vec3 vv, uu, kk;

			qmath_store3_sse(vv, v);
			qmath_store3_sse(uu, u);
			qmath_store3_sse(kk, k);
			quat_from_to(vv, uu, lab, kk, qa);
		}
	} else {
		glm_quat_identity(qa);
	}
	w = qmath_rotate_sse(_mm_loadu_ps(qa), _mm_sub_ps(m, s));
	w = sub_scaled_sse(w, u, dot3_sse(w, u));
	w2 = dot3_sse(w, w);
	glm_quat_copy(qa, q_ws);
	if (w2 <= IK_EPS * IK_EPS)
		return;
	if (job->pole_dir_set) {
		/* the caller's pole_dir for this very s and u */
		pp = qmath_load3_sse(job->pole_dir_ws);
		pp2 = dot3_sse(pp, pp);
	} else {
		/* pole_dir's usual case: the pole alone */
		p = job->pole_is_point ? _mm_sub_ps(qmath_load3_sse(job->pole), s) :
		    qmath_load3_sse(job->pole);
		p2 = dot3_sse(p, p);
		p = sub_scaled_sse(p, u, dot3_sse(p, u));
		pp2 = dot3_sse(p, p);
		if (pp2 >= IK_POLE_BLEND * IK_POLE_BLEND * p2 && p2 > IK_EPS * IK_EPS) {
			pp = p;
		} else {
			vec3 ss, uu, po;

			qmath_store3_sse(ss, s);
			qmath_store3_sse(uu, u);
			if (!pole_dir(job, ss, uu, po))
				return;
			pp = qmath_load3_sse(po);
			pp2 = dot3_sse(pp, pp);
		}
	}
	half_angle(sqrtf(w2 * pp2), dot3_sse(w, pp), dot3_sse(u, cross3_sse(w, pp)), &hw, &hs);
	{
		vec3 uh;

		qmath_store3_sse(uh, _mm_mul_ps(u, _mm_set1_ps(hs)));
		glm_quat_init(qt, uh[0], uh[1], uh[2], hw);
	}
	qmath_mul(qt, qa, q_ws);
}
#endif

/* Scale a correction by weight: nlerp from identity on the w >= 0 hemisphere. */
static void
weigh(versor q, float weight)
{
	if (weight >= 1.0f)
		return;
	if (q[3] < 0.0f)
		glm_vec4_negate(q);
	for (int i = 0; i < 3; i++)
		q[i] *= weight;
	q[3] = 1.0f - weight + weight * q[3];
	qmath_normalize(q);
}

#if defined(QMATH_SSE)
/* qmath_mul and glm_quat_conjugate on registers: the same operations, the same bits */
static inline __m128
mul_r(__m128 p, __m128 q)
{
	return qmath_mul_sse(p, QMATH_SHUF(p, 3, 3, 3, 3), q);
}

static inline __m128
conj_r(__m128 q)
{
	return _mm_xor_ps(q, _mm_set_ps(0.0f, -0.0f, -0.0f, -0.0f));
}
#endif

/* Wrist rule.  For IK_WRIST_WORLD the end's parent world rotation after the corrections
 * is W_p' = W_s c_s W_s^-1 W_m c_m W_m^-1 W_p (each correction turns what hangs below
 * it), so lrot[end] = W_p'^-1 wrist_ws without a second FK pass. */
static void
set_wrist(const struct ik_two_bone *job, const struct skel *s, versor *lrot,
    versor *wrot, const versor cs, const versor cm)
{
	int p = s->parent[job->end];
#if !defined(QMATH_SSE)
	versor a, b, inv;
#endif

	if (job->wrist == IK_WRIST_ZERO) {
		glm_quat_identity(lrot[job->end]);
		return;
	}
	if (job->wrist != IK_WRIST_WORLD || p < 0)
		return;
#if defined(QMATH_SSE)
	{
		/* the same products on registers */
		__m128 ws = _mm_loadu_ps(wrot[job->start]), wm = _mm_loadu_ps(wrot[job->mid]);
		__m128 ra = mul_r(wm, _mm_loadu_ps(cm)), rb;

		rb = mul_r(ws, mul_r(_mm_loadu_ps(cs), mul_r(conj_r(ws), ra)));
		if (p != job->mid)
			rb = mul_r(rb, mul_r(conj_r(wm), _mm_loadu_ps(wrot[p])));
		_mm_storeu_ps(lrot[job->end], qmath_normalize_sse(mul_r(conj_r(rb),
		    _mm_loadu_ps(job->wrist_ws))));
	}
#else
	glm_quat_conjugate(wrot[job->start], inv);
	qmath_mul(wrot[job->mid], (float *)cm, a);       /* W_m c_m */
	qmath_mul(inv, a, b);                             /* W_s^-1 W_m c_m */
	qmath_mul((float *)cs, b, a);                     /* c_s ... */
	qmath_mul(wrot[job->start], a, b);                /* W_m' */
	if (p != job->mid) {
		glm_quat_conjugate(wrot[job->mid], inv);
		qmath_mul(inv, wrot[p], a);
		qmath_mul(b, a, b);
	}
	glm_quat_conjugate(b, inv);
	qmath_mul(inv, (float *)job->wrist_ws, lrot[job->end]);
	qmath_normalize(lrot[job->end]);
#endif
}

/* World correction q about a joint with world rotation W -> right-multiplied local
 * correction: W^-1 q W. */
static void
to_local(const versor w, const versor q, versor out)
{
#if defined(QMATH_SSE)
	__m128 rw = _mm_loadu_ps(w);

	_mm_storeu_ps(out, mul_r(conj_r(rw), mul_r(_mm_loadu_ps(q), rw)));
#else
	versor inv, t;

	glm_quat_conjugate((float *)w, inv);
	qmath_mul((float *)q, (float *)w, t);
	qmath_mul(inv, t, out);
#endif
}

/* The solve; fast = 0 runs the plain functions only (ik_two_bone_run_ref). */
static void
two_bone(const struct ik_two_bone *job, const struct skel *s, versor *lrot, vec3 *lpos,
    versor *wrot, vec3 *wpos, struct ik_result *out, int fast)
{
	struct mid_solve ms;
	vec3 st, e1, b;
	versor q_ws, cs, cm;
	float d, weight = job->weight;
	int inside;

	glm_vec3_sub((float *)job->target, wpos[job->start], st);
	d = glm_vec3_norm(st);
	if (!(d == d))
		d = 0.0f;
#if defined(QMATH_SSE)
	if (fast) {
		__m128 sv = qmath_load3_sse(wpos[job->start]), mv = qmath_load3_sse(wpos[job->mid]);
		__m128 ev = qmath_load3_sse(wpos[job->end]), k, bv;

		solve_mid_sse(job, sv, mv, ev, wrot[job->mid], d, &ms, &k, &inside);
		bv = qmath_rotate_sse(_mm_set_ps(ms.hw, ms.k[2] * ms.hs, ms.k[1] * ms.hs,
		    ms.k[0] * ms.hs), _mm_sub_ps(ev, mv));
		solve_start_sse(job, sv, mv, _mm_add_ps(mv, bv), k, d, q_ws);
	} else
#endif
	{
		(void)fast;
		solve_mid(job, wpos[job->start], wpos[job->mid], wpos[job->end], wrot[job->mid],
		    d, &ms, &inside);
		glm_vec3_sub(wpos[job->end], wpos[job->mid], b);
		qmath_rotate((versor){ms.k[0] * ms.hs, ms.k[1] * ms.hs, ms.k[2] * ms.hs, ms.hw},
		    b, b);
		glm_vec3_add(wpos[job->mid], b, e1);
		solve_start(job, wpos[job->start], wpos[job->mid], e1, ms.k, d, q_ws);
	}
	to_local(wrot[job->start], q_ws, cs);
	glm_quat_init(cm, job->mid_axis[0] * ms.hs, job->mid_axis[1] * ms.hs,
	    job->mid_axis[2] * ms.hs, ms.hw);
	if (!(weight > 0.0f))
		weight = 0.0f;
	weigh(cs, weight);
	weigh(cm, weight);
	set_wrist(job, s, lrot, wrot, cs, cm);
#if defined(QMATH_SSE)
	_mm_storeu_ps(lrot[job->start], qmath_normalize_sse(mul_r(_mm_loadu_ps(lrot[job->start]),
	    _mm_loadu_ps(cs))));
	_mm_storeu_ps(lrot[job->mid], qmath_normalize_sse(mul_r(_mm_loadu_ps(lrot[job->mid]),
	    _mm_loadu_ps(cm))));
#else
	qmath_mul(lrot[job->start], cs, lrot[job->start]);
	qmath_normalize(lrot[job->start]);
	qmath_mul(lrot[job->mid], cm, lrot[job->mid]);
	qmath_normalize(lrot[job->mid]);
#endif
	if (job->sub_end > job->start && job->sub_end <= s->n) {
		/* the run's root, then its nodes from their parents (a local: a vector store
		 * may alias the skeleton) */
		const int *parent = s->parent;
		int ps = parent[job->start];

		if (job->start_pos_fk && ps >= 0)
			qmath_mul(wrot[ps], lrot[job->start], wrot[job->start]);
		else
			fk_node(s, job->start, lrot, lpos, wrot, wpos);
		for (int i = job->start + 1, e = job->sub_end; i < e; i++) {
			int p = parent[i];

			qmath_fk(wrot[p], wpos[p], lrot[i], lpos[i], wrot[i], wpos[i]);
		}
	} else
		ik_subtree_fk(s, job->start, lrot, lpos, wrot, wpos);
	if (out != NULL) {
		out->reached = inside && weight >= 1.0f &&
		    (ms.ok || fabsf(d - ms.len_max) <= 1e-4f);
		out->reach = ms.len_max > IK_EPS ? d / ms.len_max : 0.0f;
	}
}

void
ik_two_bone_run(const struct ik_two_bone *job, const struct skel *s, versor *lrot,
    vec3 *lpos, versor *wrot, vec3 *wpos, struct ik_result *out)
{
	two_bone(job, s, lrot, lpos, wrot, wpos, out, 1);
}

void
ik_two_bone_run_ref(const struct ik_two_bone *job, const struct skel *s, versor *lrot,
    vec3 *lpos, versor *wrot, vec3 *wpos, struct ik_result *out)
{
	two_bone(job, s, lrot, lpos, wrot, wpos, out, 0);
}

/* 1 when anc is a proper ancestor of node. */
static int
is_ancestor(const struct skel *s, int anc, int node)
{
	for (int i = s->parent[node]; i >= 0; i = s->parent[i])
		if (i == anc)
			return 1;
	return 0;
}

int
ik_two_bone_validate(const struct ik_two_bone *job, const struct skel *s)
{
	float l;

	if (job->start < 0 || job->mid < 0 || job->end < 0 || job->start >= s->n ||
	    job->mid >= s->n || job->end >= s->n || s->n > SKEL_MAX_NODES)
		return GP_EINVAL;
	if (!is_ancestor(s, job->start, job->mid) || !is_ancestor(s, job->mid, job->end))
		return GP_EINVAL;
	l = glm_vec3_norm((float *)job->mid_axis);
	if (!(fabsf(l - 1.0f) < 1e-3f))
		return GP_EINVAL;
	if (!(job->soften >= 0.0f && job->soften <= 1.0f) ||
	    !(job->weight >= 0.0f && job->weight <= 1.0f) ||
	    !(job->min_cos >= -1.0f && job->min_cos <= 1.0f))
		return GP_EINVAL;
	if (job->sub_end != 0 && job->sub_end != subtree_run(s, job->start))
		return GP_EINVAL;
	return GP_OK;
}

/* Hinge from a pose: bending must move the mid joint toward the pole, i.e. turn the
 * lower bone away from it, k = pole x (e - m); then into the mid joint's frame. */
static void
axis_from_pose(struct ik_two_bone *job, versor *wrot, vec3 *wpos)
{
	vec3 b, k;
	versor inv;

	glm_vec3_sub(wpos[job->end], wpos[job->mid], b);
	glm_vec3_cross(job->pole, b, k);
	if (glm_vec3_norm2(k) < 1e-10f) {
		glm_vec3_sub(wpos[job->mid], wpos[job->start], b);
		glm_vec3_cross(job->pole, b, k);
	}
	if (glm_vec3_norm2(k) < 1e-10f) {
		glm_vec3_copy((vec3){1.0f, 0.0f, 0.0f}, job->mid_axis);
		return;
	}
	glm_vec3_normalize(k);
	glm_quat_conjugate(wrot[job->mid], inv);
	qmath_rotate(inv, k, job->mid_axis);
	glm_vec3_normalize(job->mid_axis);
}

int
ik_two_bone_init(struct ik_two_bone *job, const struct skel *s, int start, int mid,
    int end, int kind, versor *wrot, vec3 *wpos, const versor heading_rot)
{
	static const float s2 = 0.70710678f;
	vec3 pole_bs = {0.0f, 0.0f, 1.0f}, fb_bs = {0.0f, 0.0f, 1.0f};

	job->start = start;
	job->mid = mid;
	job->end = end;
	job->soften = 0.97f;
	job->min_cos = 1.0f;
	job->weight = 1.0f;
	job->wrist = IK_WRIST_KEEP;
	job->pole_is_point = 0;
	job->sub_end = 0;
	job->pole_dir_set = 0;
	glm_vec3_zero(job->pole_dir_ws);
	job->start_pos_fk = 0;
	glm_vec3_copy((vec3){1.0f, 0.0f, 0.0f}, job->mid_axis);
	glm_quat_identity(job->wrist_ws);
	glm_vec3_zero(job->target);
	if (kind == IK_ARM) {
		glm_vec3_copy((vec3){0.0f, -s2, -s2}, pole_bs);
		glm_vec3_copy((vec3){0.0f, -1.0f, 0.0f}, fb_bs);
	}
	qmath_rotate((float *)heading_rot, pole_bs, job->pole);
	qmath_rotate((float *)heading_rot, fb_bs, job->pole_fallback);
	if (start < 0 || mid < 0 || end < 0 || start >= s->n || mid >= s->n || end >= s->n ||
	    !is_ancestor(s, start, mid) || !is_ancestor(s, mid, end))
		return GP_EINVAL;
	glm_vec3_copy(wpos[end], job->target);
	glm_quat_copy(wrot[end], job->wrist_ws);
	axis_from_pose(job, wrot, wpos);
	job->sub_end = subtree_run(s, start);
	return GP_OK;
}
