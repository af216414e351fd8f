/* SPDX-License-Identifier: MIT */
/* ctl_body.c - where the body stands (docs/design.md §4.1-4.3): the natural stance, the
 * pelvis placed over the feet and moved by the waist point within the reach of bent legs,
 * balance, feet flat on the floor that roll onto the ball, the gap between the legs, and
 * the wrist's range with ik.wrist = follow.  The whole body's centre of mass is kept over
 * the feet under waist control (issue 27): the pelvis first, then the trunk.
 *
 * Everything here is solved from the current frame's inputs (the feet's plants, the
 * posture, the waist point), never from the previous frame's pose: hands held still give
 * a body held still.
 *
 * Segment masses and centres of mass are Winter's (core/model/winter.h), in float: the trunk's
 * centre half way from the hips to the shoulders, the head's at the Head joint. */
#include <math.h>
#include <string.h>

#include "core/model/blend.h"
#include "core/step/ctl_int.h"
#include "core/base/qmath.h"
#include "core/model/winter.h"

#define W_MASS(s) ((float)winter[s].mass)
#define W_AT(s) ((float)winter[s].at)
#define M_TRUNK W_MASS(WINTER_TRUNK)
#define M_HEAD W_MASS(WINTER_HEAD_NECK)
#define M_UARM W_MASS(WINTER_UPPER_ARM)
#define M_FARM W_MASS(WINTER_FOREARM)
#define M_HAND W_MASS(WINTER_HAND)
#define M_LEG (W_MASS(WINTER_THIGH) + W_MASS(WINTER_SHANK) + W_MASS(WINTER_FOOT))
#define M_UPPER (M_TRUNK + M_HEAD + 2.0f * (M_UARM + M_FARM + M_HAND))

static int
child_of(const struct ctl_model *m, int j)
{
	if (j < 0)
		return -1;
	for (int c = j + 1; c < m->n; c++)
		if (m->skel.parent[c] == j)
			return c;
	return -1;
}

static void
mid3(const vec3 a, const vec3 b, float t, vec3 out)
{
	glm_vec3_lerp((float *)a, (float *)b, t, out);
}

/* The upper body's centre of mass relative to the pelvis in a pose (world positions with
 * the pelvis anywhere, heading 0). */
static void
upper_com(const struct ctl_model *m, vec3 *wpos, vec3 out)
{
	const float *hips = wpos[m->hips];
	vec3 acc, t, sh = {0.0f, 0.0f, 0.0f}, hipmid;
	float mass = 0.0f;

	glm_vec3_zero(acc);
	glm_vec3_lerp(wpos[m->limb[LIMB_LEFT_LEG][0]], wpos[m->limb[LIMB_RIGHT_LEG][0]], 0.5f,
	    hipmid);
	for (int a = 0; a < 2; a++) {
		const int *lb = m->limb[LIMB_LEFT_ARM + a];
		int mid1 = m->finger[a][FINGER_MIDDLE][0];

		glm_vec3_muladds(wpos[lb[0]], 0.5f, sh);
		mid3(wpos[lb[0]], wpos[lb[1]], W_AT(WINTER_UPPER_ARM), t);
		glm_vec3_muladds(t, M_UARM, acc);
		mid3(wpos[lb[1]], wpos[lb[2]], W_AT(WINTER_FOREARM), t);
		glm_vec3_muladds(t, M_FARM, acc);
		if (mid1 >= 0)
			mid3(wpos[lb[2]], wpos[mid1], W_AT(WINTER_HAND), t);
		else
			glm_vec3_copy(wpos[lb[2]], t);
		glm_vec3_muladds(t, M_HAND, acc);
		mass += M_UARM + M_FARM + M_HAND;
	}
	mid3(hipmid, sh, W_AT(WINTER_TRUNK), t);
	glm_vec3_muladds(t, M_TRUNK, acc);
	mass += M_TRUNK;
	if (m->head >= 0) {
		glm_vec3_muladds(wpos[m->head], M_HEAD, acc);
		mass += M_HEAD;
	}
	glm_vec3_scale(acc, 1.0f / mass, acc);
	glm_vec3_sub(acc, (float *)hips, out);
}

static void
setup_wrist(struct ctl_model *m, vec3 *wpos, versor *wrot)
{
	/* the finger bases setup_fingers found (-1 when the character has none) */
	for (int a = 0; a < 2; a++) {
		int hand = m->limb[LIMB_LEFT_ARM + a][2];
		int idx = m->finger[a][FINGER_INDEX][0], pin = m->finger[a][FINGER_PINKY][0];
		int mid = m->finger[a][FINGER_MIDDLE][0];
		vec3 tw, fl, sd;
		versor inv;

		/* twist about the forearm; the hand's own bone (to the middle finger) only
		 * when the forearm has no length */
		glm_vec3_sub(wpos[hand], wpos[m->limb[LIMB_LEFT_ARM + a][1]], tw);
		if (glm_vec3_norm2(tw) < 1e-12f && mid >= 0)
			glm_vec3_sub(wpos[mid], wpos[hand], tw);
		if (idx >= 0 && pin >= 0)
			glm_vec3_sub(wpos[idx], wpos[pin], fl);
		else
			glm_vec3_copy((vec3){0.0f, 0.0f, 1.0f}, fl);
		if (glm_vec3_norm2(tw) < 1e-12f)
			glm_vec3_copy((vec3){0.0f, -1.0f, 0.0f}, tw);
		glm_vec3_normalize(tw);
		/* knuckle line across the twist axis; palm normal across both */
		glm_vec3_muladds(tw, -glm_vec3_dot(fl, tw), fl);
		if (glm_vec3_norm2(fl) < 1e-12f)
			glm_vec3_ortho(tw, fl);
		glm_vec3_normalize(fl);
		glm_vec3_cross(tw, fl, sd);
		glm_quat_conjugate(wrot[hand], inv);
		qmath_rotate(inv, tw, m->wrist_ax[a][0]);
		qmath_rotate(inv, fl, m->wrist_ax[a][1]);
		qmath_rotate(inv, sd, m->wrist_ax[a][2]);
	}
}

void
ctl_body_setup(struct ctl_model *m, vec3 *wpos, versor *wrot)
{
	const struct gp_config *c = &m->cfg;

	m->head = skel_find(&m->skel, "Head");
	m->neck = skel_find(&m->skel, "Neck");
	m->ball_h = 0.0f;
	for (int g = 0; g < 2; g++) {
		const int *lb = m->limb[LIMB_LEFT_LEG + g];

		m->ball[g] = child_of(m, lb[2]);
		m->toe[g] = child_of(m, m->ball[g]);
		glm_vec3_zero(m->ball_off[g]);
		if (m->ball[g] >= 0)
			glm_vec3_sub(wpos[m->ball[g]], wpos[lb[2]], m->ball_off[g]);
		m->ball_h += 0.5f * (m->ankle_h + m->ball_off[g][1]);
		glm_vec3_sub(wpos[lb[0]], wpos[m->hips], m->hip_off[g]);
	}
	/* The stance: the hip-to-ankle distance of a knee flexed by knee_flex (law of
	 * cosines), the pelvis lowered by what that takes from the rest pose's distance.
	 * Never higher than the rest pose, never into a squat deeper than min_pelvis. */
	{
		float drop = 0.0f;

		for (int g = 0; g < 2; g++) {
			const int *lb = m->limb[LIMB_LEFT_LEG + g];
			float l1 = glm_vec3_distance(wpos[lb[0]], wpos[lb[1]]);
			float l2 = glm_vec3_distance(wpos[lb[1]], wpos[lb[2]]);
			float d = sqrtf(l1 * l1 + l2 * l2 + 2.0f * l1 * l2 * cosf(c->knee_flex));
			float h = wpos[lb[0]][1] - wpos[lb[2]][1], dx2, want;

			dx2 = glm_vec3_distance2(wpos[lb[0]], wpos[lb[2]]) - h * h;
			want = d * d - dx2;
			want = want > 0.0f ? sqrtf(want) : 0.0f;
			if (h - want > drop)
				drop = h - want;
		}
		m->stance_h = m->pelvis_h - drop;
		if (m->stance_h < c->min_pelvis * m->pelvis_h)
			m->stance_h = c->min_pelvis * m->pelvis_h;
	}
	m->balance = c->balance * M_UPPER / (M_UPPER + 0.5f * 2.0f * M_LEG);
	m->com_gain = (M_UPPER + M_LEG) / (M_UPPER + 2.0f * M_LEG);
	m->spine = skel_find(&m->skel, "Spine");
	if (m->spine >= 0 && m->skel.parent[m->spine] != m->hips)
		m->spine = -1;
	for (int g = 0; g < 2; g++) {
		const int *lb = m->limb[LIMB_LEFT_LEG + g];

		glm_vec3_copy(m->ball_off[g], m->toe_off[g]);
		if (m->toe[g] >= 0)
			glm_vec3_sub(wpos[m->toe[g]], wpos[lb[2]], m->toe_off[g]);
	}
	setup_wrist(m, wpos, wrot);
}

void
ctl_body_postures(struct ctl_model *m)
{
	versor wrot[CTL_MAX_NODES], lrot[CTL_MAX_NODES];
	vec3 wpos[CTL_MAX_NODES], lpos[CTL_MAX_NODES];

	for (int k = 0; k < POSTURE_COUNT; k++) {
		memcpy(lrot, m->posture[k], (size_t)m->n * sizeof(versor));
		memcpy(lpos, m->rest_lpos, (size_t)m->n * sizeof(vec3));
		skel_fk(&m->skel, 0, lrot, lpos, wrot, wpos);
		upper_com(m, wpos, m->com_up[k]);
	}
}

/* The ankle of a foot rolled onto its ball by phi about the lateral axis n (world):
 * A(phi) = B + R(n, phi) (A0 - B). */
static void
roll_ankle(const vec3 ankle0, const vec3 ball, const vec3 n, float phi, vec3 out)
{
	vec3 v;
	versor q;

	glm_vec3_sub((float *)ankle0, (float *)ball, v);
	qmath_quatv(q, phi, n);
	qmath_rotate(q, v, v);
	glm_vec3_add((float *)ball, v, out);
}

float
ctl_body_heel(const struct ctl_model *m, int g, const vec3 hip, const vec3 ankle0,
    const versor heading, float reach, vec3 ankle)
{
	vec3 ball, n, v, w, nv;
	float a, b, cc, k, r, phi, lim = m->cfg.heel_lift;

	glm_vec3_copy((float *)ankle0, ankle);
	if (!(lim > 0.0f) || m->ball[g] < 0 ||
	    glm_vec3_distance2((float *)hip, (float *)ankle0) <= reach * reach)
		return 0.0f;
	qmath_rotate(heading, m->ball_off[g], ball);
	glm_vec3_add(ball, (float *)ankle0, ball);
	qmath_rotate(heading, (vec3){1.0f, 0.0f, 0.0f}, n);
	/* |hip - A(phi)|^2 = |w|^2 + |v|^2 - 2 g(phi), w = hip - B, v = A0 - B, with
	 * g(phi) = w.R v = a cos phi + b sin phi + cc (Rodrigues); reach needs g >= k. */
	glm_vec3_sub((float *)hip, ball, w);
	glm_vec3_sub((float *)ankle0, ball, v);
	glm_vec3_cross(n, v, nv);
	cc = glm_vec3_dot(w, n) * glm_vec3_dot(n, v);
	a = glm_vec3_dot(w, v) - cc;
	b = glm_vec3_dot(w, nv);
	k = 0.5f * (glm_vec3_norm2(w) + glm_vec3_norm2(v) - reach * reach);
	r = sqrtf(a * a + b * b);
	phi = atan2f(b, a);
	if (r > 1e-9f && (k - cc) / r <= 1.0f)
		phi -= acosf((k - cc) / r < -1.0f ? -1.0f : (k - cc) / r);
	/* out of reach even on the toes: as far up as the heel goes toward the hip */
	if (!(phi > 0.0f))
		phi = 0.0f;
	if (phi > lim)
		phi = lim;
	roll_ankle(ankle0, ball, n, phi, ankle);
	return phi;
}

/* Pull p toward c until within reach r of it, softly: the ik_soften curve (linear to
 * soften r, then approaching r), so the pelvis meets the limit without a kink. */
static void
soft_ball(vec3 p, const vec3 c, float r, float soften)
{
	vec3 d;
	float l, l2;

	glm_vec3_sub(p, (float *)c, d);
	l = glm_vec3_norm(d);
	if (!(l > soften * r))
		return;
	l2 = ik_soften(l, r, soften);
	glm_vec3_scale(d, l2 / l, d);
	glm_vec3_add((float *)c, d, p);
}

/* Within the reach of the planted legs: each hip stays within leg_reach of its ankle,
 * rolled onto the ball as far as the heel may rise.  Two rounds over the two legs come
 * within a millimetre of the nearest point both legs reach (one, within a few). */
static void
reach_limit(const struct ctl_model *m, const struct map_body *body, const vec3 hip_o[2],
    vec3 foot[2], const int planted[2], int rounds, vec3 out)
{
	for (int round = 0; round < rounds; round++) {
		for (int g = 0; g < 2; g++) {
			float reach = m->cfg.leg_reach * m->leg_len[g];
			vec3 hip, ankle, cg;

			if (!planted[g])
				continue;
			glm_vec3_add(out, (float *)hip_o[g], hip);
			ctl_body_heel(m, g, hip, foot[g], body->rot, reach, ankle);
			glm_vec3_sub(ankle, (float *)hip_o[g], cg);
			soft_ball(out, cg, reach, 0.99f);
		}
	}
}

static float
cross2(const float o[2], const float a[2], const float b[2])
{
	return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

/* The support polygon of both planted feet (ankle, ball, toe tip of each, on the floor
 * plane x, z; the heel's corner moves from the ankle to the ball as the heel rises,
 * heel[g] 0 to 1), counter-clockwise in h; its corner count. */
static int
support_hull(const struct ctl_model *m, const struct map_body *body, vec3 foot[2],
    const float heel[2], float h[7][2])
{
	float p[6][2], t[2];
	int n = 0, k = 0;

	for (int g = 0; g < 2; g++) {
		vec3 b, e;

		qmath_rotate(body->rot, (float *)m->ball_off[g], b);
		qmath_rotate(body->rot, (float *)m->toe_off[g], e);
		p[n][0] = foot[g][0] + heel[g] * b[0], p[n++][1] = foot[g][2] + heel[g] * b[2];
		p[n][0] = foot[g][0] + b[0], p[n++][1] = foot[g][2] + b[2];
		p[n][0] = foot[g][0] + e[0], p[n++][1] = foot[g][2] + e[2];
	}
	/* Andrew's monotone chain over six points */
	for (int i = 1; i < n; i++) {
		int j = i - 1;

		t[0] = p[i][0], t[1] = p[i][1];
		for (; j >= 0 && (p[j][0] > t[0] || (p[j][0] == t[0] && p[j][1] > t[1])); j--)
			p[j + 1][0] = p[j][0], p[j + 1][1] = p[j][1];
		p[j + 1][0] = t[0], p[j + 1][1] = t[1];
	}
	for (int i = 0; i < n; i++) {
		while (k >= 2 && cross2(h[k - 2], h[k - 1], p[i]) <= 0.0f)
			k--;
		h[k][0] = p[i][0], h[k++][1] = p[i][1];
	}
	for (int i = n - 2, lo = k + 1; i >= 0; i--) {
		while (k >= lo && cross2(h[k - 2], h[k - 1], p[i]) <= 0.0f)
			k--;
		h[k][0] = p[i][0], h[k++][1] = p[i][1];
	}
	return k - 1;
}

/* Is c (x, z) inside the quadrilateral of both heel corners and both toe tips?  (Convex
 * for feet side by side; any other stance only fails the test, it never passes wrongly:
 * the quadrilateral's corners are the polygon's points.) */
static int
in_quad(const struct ctl_model *m, const struct map_body *body, vec3 foot[2],
    const float heel[2], const float c[2])
{
	float q[4][2], s = 0.0f;

	for (int g = 0; g < 2; g++) {
		vec3 e, b;

		qmath_rotate(body->rot, (float *)m->toe_off[g], e);
		qmath_rotate(body->rot, (float *)m->ball_off[g], b);
		q[g][0] = foot[g][0] + heel[g] * b[0], q[g][1] = foot[g][2] + heel[g] * b[2];
		q[3 - g][0] = foot[g][0] + e[0], q[3 - g][1] = foot[g][2] + e[2];
	}
	for (int i = 0; i < 4; i++) {
		float x = cross2(q[i], q[(i + 1) & 3], c);

		if (x == 0.0f || (s != 0.0f && (x > 0.0f) != (s > 0.0f)))
			return 0;
		s = x;
	}
	return 1;
}

/* How far c (x, z) lies outside the polygon h (0 inside), and the way out (unit). */
static float
hull_out(float h[7][2], int k, const float c[2], float dir[2])
{
	float best = -1.0f;
	int inside = 1;

	dir[0] = dir[1] = 0.0f;
	for (int i = 0; i < k; i++) {
		const float *a = h[i], *b = h[(i + 1) % k];
		float ex = b[0] - a[0], ez = b[1] - a[1], l2 = ex * ex + ez * ez, u = 0.0f;
		float qx, qz, d;

		if (k >= 3 && cross2(a, b, c) >= 0.0f)
			continue;
		inside = 0;
		if (l2 > 1e-12f) {
			u = ((c[0] - a[0]) * ex + (c[1] - a[1]) * ez) / l2;
			u = u < 0.0f ? 0.0f : u > 1.0f ? 1.0f : u;
		}
		qx = c[0] - (a[0] + u * ex);
		qz = c[1] - (a[1] + u * ez);
		d = sqrtf(qx * qx + qz * qz);
		if (best < 0.0f || d < best) {
			best = d;
			if (d > 1e-9f)
				dir[0] = qx / d, dir[1] = qz / d;
		}
	}
	return inside || best < 0.0f ? 0.0f : best;
}

/* The centre of mass may go a soft margin past the feet: e -> r (1 - exp(-e / r)), which
 * leaves it where it is at the edge (slope 1) and never reaches r. */
static float
soft_out(float e, float r)
{
	return r > 1e-6f ? r * (1.0f - expf(-e / r)) : 0.0f;
}

/* The whole body's centre of mass on the floor plane (x, z) with the pelvis at p: the
 * upper body's at p + up (world), each leg's from its hip, its knee and its ankle, the
 * knee where a leg of two equal halves bends it, forward of the hip-ankle line. */
static void
com_at(const struct ctl_model *m, const struct map_body *body, const vec3 p, const vec3 up,
    const vec3 hip_o[2], vec3 foot[2], float out[2])
{
	float mt = M_UPPER + 2.0f * M_LEG;
	vec3 fwd;

	qmath_rotate(body->rot, (vec3){0.0f, 0.0f, 1.0f}, fwd);
	out[0] = M_UPPER * (p[0] + up[0]);
	out[1] = M_UPPER * (p[2] + up[2]);
	for (int g = 0; g < 2; g++) {
		float hx = p[0] + hip_o[g][0], hy = p[1] + hip_o[g][1], hz = p[2] + hip_o[g][2];
		float ax = foot[g][0], ay = foot[g][1], az = foot[g][2];
		float dx = ax - hx, dy = ay - hy, dz = az - hz, half = 0.5f * m->leg_len[g];
		float d2 = dx * dx + dy * dy + dz * dz, bend = half * half - 0.25f * d2;
		float kx = 0.5f * (hx + ax), kz = 0.5f * (hz + az), b, tx, tz;

		/* the knee off the hip-ankle line, along forward less its part along the line */
		b = bend > 0.0f ? sqrtf(bend) : 0.0f;
		tx = fwd[0], tz = fwd[2];
		if (d2 > 1e-9f) {
			float along = (fwd[0] * dx + fwd[1] * dy + fwd[2] * dz) / d2;

			tx -= along * dx, tz -= along * dz;
		}
		kx += b * tx, kz += b * tz;
		/* thigh 0.100 at 0.433 from the hip, shank 0.0465 at 0.433 from the knee, the
		 * foot 0.0145 at the ankle */
		out[0] += 0.100f * (hx + 0.433f * (kx - hx)) + 0.0465f * (kx + 0.433f * (ax - kx)) +
		    0.0145f * ax;
		out[1] += 0.100f * (hz + 0.433f * (kz - hz)) + 0.0465f * (kz + 0.433f * (az - kz)) +
		    0.0145f * az;
	}
	out[0] /= mt;
	out[1] /= mt;
}

#define HEEL_FULL 0.17f /* radians (10 degrees, the ankle about 2 cm up) of heel lift that
                         * put a foot on its ball */
#define RISE_SHIFT 0.06f /* m of the pelvis's rise over which the weight goes to the balls */

/* Balance over both planted feet.  When the pelvis at out puts the centre of mass (com_at)
 * outside the support polygon, the pelvis goes back by what is past the soft margin (two
 * Newton steps at com_gain per metre, the legs half with the pelvis), though its offset
 * from the support sup never drops below follow_min of the waist displacement
 * (behaviour.md §4.2: at least a third, per body axis); what is still too far the trunk
 * takes, turning toward the feet about the Spine joint: hips back, trunk forward. */
static void
balance_feet(const struct ctl_model *m, const struct map_body *body, vec3 foot[2],
    const vec3 hip_o[2], const vec3 sup, const vec3 up_com, const vec3 spine,
    const vec3 d_bs, vec3 out, versor trunk)
{
	const struct gp_config *cf = &m->cfg;
	float h[7][2], c[2], dir[2], e, allow, k = m->com_gain, heel[2], lift;
	int n;
	versor inv;
	vec3 o, pre, at;

	/* a leg that cannot reach its flat foot from where the reach limit will put the
	 * pelvis stands on its ball, all of its weight there once the heel is up by
	 * HEEL_FULL.  Only a pelvis above the stance's height is looked at (a lean at that
	 * height keeps the feet flat), faded in over its first 2 cm so nothing jumps. */
	glm_vec3_copy(out, at);
	heel[0] = heel[1] = 0.0f;
	lift = (out[1] - m->stance_h) / 0.02f;
	if (lift > 1e-3f) {
		static const int both[2] = {1, 1};

		reach_limit(m, body, hip_o, foot, both, 1, at);
		for (int g = 0; g < 2; g++) {
			vec3 hip, ankle;

			glm_vec3_add(at, (float *)hip_o[g], hip);
			heel[g] = ctl_body_heel(m, g, hip, foot[g], body->rot, cf->leg_reach *
			    m->leg_len[g], ankle) / HEEL_FULL;
			heel[g] = heel[g] > 1.0f ? 1.0f : heel[g];
			heel[g] *= lift < 1.0f ? blend_ease(lift) : 1.0f;
		}
	}
	/* Rising, the weight goes onto the balls before the heels leave the floor, as a
	 * person's does: over the first RISE_SHIFT of the pelvis's rise, so the pelvis moves
	 * forward with the waist point instead of in the frame the heel comes up. */
	{
		float up = cf->follow[1] * d_bs[1] / RISE_SHIFT;

		up = blend_ease(up < 0.0f ? 0.0f : up > 1.0f ? 1.0f : up);
		for (int g = 0; g < 2; g++)
			heel[g] = heel[g] > up ? heel[g] : up;
	}
	com_at(m, body, at, up_com, hip_o, foot, c);
	/* most frames: inside the ankles' and toe tips' quadrilateral, part of the polygon */
	if (in_quad(m, body, foot, heel, c))
		return;
	n = support_hull(m, body, foot, heel, h);
	e = hull_out(h, n, c, dir);
	if (!(e > 0.0f))
		return;
	allow = soft_out(e, cf->com_margin);
	/* the pelvis keeps follow_min of the waist displacement on each body axis (or what
	 * it had, if less: the limit never pushes it) */
	glm_quat_conjugate((float *)body->rot, inv);
	glm_vec3_sub(out, (float *)sup, pre);
	qmath_rotate(inv, pre, pre);
	for (int it = 0; it < 2 && e > allow; it++) {
		out[0] -= (e - allow) * dir[0] / k;
		out[2] -= (e - allow) * dir[1] / k;
		glm_vec3_sub(out, (float *)sup, o);
		qmath_rotate(inv, o, o);
		for (int a = 0; a < 3; a += 2) {
			float w = cf->follow[a] > 0.0f ? cf->follow_min * d_bs[a] : 0.0f;

			w = w > 0.0f ? fminf(w, pre[a]) : fmaxf(w, pre[a]);
			if ((w > 0.0f && o[a] < w) || (w < 0.0f && o[a] > w))
				o[a] = w;
		}
		map_body_dir_to_world(body, o, o);
		out[0] = sup[0] + o[0];
		out[2] = sup[2] + o[2];
		at[0] = out[0], at[2] = out[2];
		com_at(m, body, at, up_com, hip_o, foot, c);
		e = hull_out(h, n, c, dir);
	}
	if (trunk != NULL && e > allow) {
		/* What turns at the spine: the upper body less the lower half of the trunk
		 * (Winter's trunk runs from the hips to the shoulders and its centre is half
		 * way: half its mass stays with the hips). */
		float fixed = 0.5f * M_TRUNK, share = (M_UPPER - fixed) / (M_UPPER + 2.0f * M_LEG);
		float u, v, r, q, th;
		vec3 ax, w, hm;

		glm_vec3_lerp((float *)hip_o[0], (float *)hip_o[1], 0.5f, hm);
		glm_vec3_scale((float *)up_com, M_UPPER, w);
		glm_vec3_muladds(hm, -fixed, w);
		glm_vec3_scale(w, 1.0f / (M_UPPER - fixed), w);
		glm_vec3_sub(w, (float *)spine, w);
		/* in the plane of dir and up: u along dir, v up; turned by th toward -dir,
		 * u' = r cos(th + phi); th gives u - u' = q */
		u = w[0] * dir[0] + w[2] * dir[1];
		v = w[1];
		r = sqrtf(u * u + v * v);
		q = (e - allow) / share;
		th = r > 1e-3f ? (u - q) / r : 1.0f;
		th = th < -1.0f ? -1.0f : th > 1.0f ? 1.0f : th;
		th = acosf(th) - atan2f(v, u);
		th = th < 0.0f ? 0.0f : th > cf->trunk_max ? cf->trunk_max : th;
		/* about y x (-dir): the top moves toward -dir, back over the feet */
		glm_vec3_copy((vec3){-dir[1], 0.0f, dir[0]}, ax);
		glm_quatv(trunk, th, ax);
	}
}

void
ctl_body_pelvis(const struct ctl_model *m, const struct map_body *body,
    const versor hips_rot, vec3 foot[2], const int planted[2], const vec3 d_bs,
    const vec3 com_bs, int lifted, float lift, vec3 out, versor trunk)
{
	const struct gp_config *c = &m->cfg;
	vec3 sup, d, com, hip_o[2];
	float floor_y = c->min_pelvis * m->pelvis_h, lam;

	/* The support is the line between the ankles, where the neutral stance has the hips;
	 * balance then moves them against the upper body's lean from neutral. */
	glm_vec3_lerp(foot[0], foot[1], 0.5f, sup);
	/* Weight shift: a foot lifted moves the support toward the other foot. */
	if (lifted >= 0 && c->weight_shift > 0.0f) {
		lam = lift / c->weight_shift;
		lam = lam < 0.0f ? 0.0f : lam > 1.0f ? 1.0f : lam;
		lam = blend_ease(lam);
		glm_vec3_lerp(sup, foot[1 - lifted], lam, sup);
	}
	glm_vec3_sub((float *)com_bs, (float *)m->com_up[POSTURE_NEUTRAL], com);
	map_body_dir_to_world(body, com, com);
	/* the waist point's pull, in the body frame's own axes: sideways x, forward z */
	glm_vec3_copy((vec3){c->follow[0] * d_bs[0], 0.0f, c->follow[2] * d_bs[2]}, d);
	map_body_dir_to_world(body, d, d);
	out[0] = sup[0] - m->balance * com[0] + d[0];
	out[2] = sup[2] - m->balance * com[2] + d[2];
	out[1] = m->stance_h + c->follow[1] * d_bs[1];
	if (out[1] < floor_y)
		out[1] = floor_y;
	for (int g = 0; g < 2; g++)
		qmath_rotate((float *)hips_rot, (float *)m->hip_off[g], hip_o[g]);
	if (trunk != NULL)
		glm_quat_identity(trunk);
	/* Balance over both feet (body.balance 0 leaves the hips to the waist point) */
	if (planted[0] && planted[1] && lifted < 0 && c->balance > 0.0f) {
		vec3 wc, so = {0.0f, 0.0f, 0.0f};

		map_body_dir_to_world(body, (float *)com_bs, wc);
		if (m->spine >= 0)
			qmath_rotate((float *)hips_rot, (float *)m->rest_lpos[m->spine], so);
		balance_feet(m, body, foot, (const vec3 *)hip_o, sup, wc, so, d_bs, out, trunk);
	}
	reach_limit(m, body, (const vec3 *)hip_o, foot, planted, 2, out);
	if (out[1] < floor_y)
		out[1] = floor_y;
}

void
ctl_body_gap(const struct ctl_model *m, const struct map_body *body, int leg,
    const vec3 other, vec3 want)
{
	vec3 a, b;
	float side = leg == 0 ? -1.0f : 1.0f, gap = m->cfg.foot_gap, dz, u, wz;

	if (!(gap > 0.0f))
		return;
	map_world_to_body(body, want, a);
	map_world_to_body(body, (float *)other, b);
	/* side by side (within a foot's length in depth) the swing ankle stays at least gap
	 * to its own side of the support ankle; in front or behind it may cross, and the
	 * limit fades out over the second half of a foot's length */
	dz = fabsf(a[2] - b[2]);
	u = side * (a[0] - b[0]);
	if (u >= gap || dz >= 0.2f)
		return;
	wz = dz <= 0.1f ? 1.0f : blend_ease(1.0f - (dz - 0.1f) / 0.1f);
	a[0] += side * (gap - u) * wz;
	map_body_to_world(body, a, want);
}

void
ctl_body_trunk(const struct ctl_model *m, versor *lrot, const versor trunk)
{
	versor inv, q;

	if (m->spine < 0 || (trunk[0] == 0.0f && trunk[1] == 0.0f && trunk[2] == 0.0f))
		return;
	/* world R about the spine: lrot[spine] <- H^-1 R H lrot[spine], H the root's */
	glm_quat_conjugate(lrot[m->hips], inv);
	qmath_mul(inv, (float *)trunk, q);
	qmath_mul(q, lrot[m->hips], q);
	qmath_mul(q, lrot[m->spine], lrot[m->spine]);
	qmath_normalize(lrot[m->spine]);
}

/* Swing-twist about the forearm axis: the twist moves to the forearm (turning it about
 * its own bone leaves the wrist where it is), the swing is kept inside an ellipse of
 * wrist_flex about the knuckle line and wrist_side about the palm normal. */
void
ctl_body_wrist(const struct ctl_model *m, int arm, versor *lrot, int mid, int end)
{
	const float *tw = m->wrist_ax[arm][0];
	versor q, twist, tinv, sw;
	float p, n2, s2, sn, ang, c1, c2, lim, fl = m->cfg.wrist_flex, sd = m->cfg.wrist_side;
	vec3 ax;

	glm_quat_copy(lrot[end], q);
	if (q[3] < 0.0f)
		glm_vec4_negate(q);
	p = q[0] * tw[0] + q[1] * tw[1] + q[2] * tw[2];
	glm_quat_init(twist, tw[0] * p, tw[1] * p, tw[2] * p, q[3]);
	n2 = glm_vec4_norm2(twist);
	if (n2 < 1e-12f)
		glm_quat_identity(twist);
	else
		glm_vec4_scale(twist, 1.0f / sqrtf(n2), twist);
	glm_quat_conjugate(twist, tinv);
	/* q = sw twist  =>  sw = q twist^-1 (a rotation about an axis across tw) */
	qmath_mul(q, tinv, sw);
	/* the forearm takes the twist: lrot[mid] twist' with twist' the same turn about the
	 * forearm axis in mid's frame, which is the hand's frame turned by lrot[end]... at
	 * rest both frames agree, so the hand's axis serves */
	qmath_mul(lrot[mid], twist, lrot[mid]);
	qmath_normalize(lrot[mid]);
	/* the hand keeps the swing, seen from the twisted forearm: twist^-1 sw twist */
	qmath_mul(tinv, sw, q);
	qmath_mul(q, twist, sw);
	if (sw[3] < 0.0f)
		glm_vec4_negate(sw);
	s2 = sw[0] * sw[0] + sw[1] * sw[1] + sw[2] * sw[2];
	if (s2 < 1e-12f) {
		glm_quat_identity(lrot[end]);
		return;
	}
	sn = sqrtf(s2);
	glm_vec3_scale(sw, 1.0f / sn, ax);
	ang = 2.0f * atan2f(sn, sw[3]);
	c1 = glm_vec3_dot(ax, (float *)m->wrist_ax[arm][1]);
	c2 = glm_vec3_dot(ax, (float *)m->wrist_ax[arm][2]);
	lim = (fl > 0.0f && sd > 0.0f) ?
	    1.0f / sqrtf(c1 * c1 / (fl * fl) + c2 * c2 / (sd * sd)) : 0.0f;
	if (ang > lim) {
		float h = 0.5f * lim;

		sn = sinf(h);
		glm_quat_init(sw, ax[0] * sn, ax[1] * sn, ax[2] * sn, cosf(h));
	}
	glm_quat_copy(sw, lrot[end]);
}
