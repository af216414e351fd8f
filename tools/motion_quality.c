/* SPDX-License-Identifier: MIT */
/* motion_quality.c - the motion-quality metrics of motion_quality.h: foot contact and
 * slide, the lowest foot point, the still-input joint step, and the centre of mass against
 * the support polygon. */
#include "motion_quality.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/err.h"
#include "core/model/winter.h"

#define HULL_MAX 16 /* points mq_hull_distance takes; two feet give at most 6 */

/* Segment masses and centres of mass are Winter's (core/model/winter.h).  On the character: the
 * hand runs from *Hand to *HandMiddle2 (the middle finger's second knuckle), the foot from
 * *Foot (ankle) to *ToeBase (ball), the head and neck from Neck to Head (the Head joint
 * standing for the ear canal), and the trunk from the middle of the two hips (*UpLeg) to
 * the middle of the two shoulders (*Arm). */
struct seg_def {
	const char *prox, *dist; /* joint names after the side's "Left" or "Right" */
	enum winter_seg seg;
};

static const struct seg_def limb_segs[] = {
	{ "Arm", "ForeArm", WINTER_UPPER_ARM },
	{ "ForeArm", "Hand", WINTER_FOREARM },
	{ "Hand", "HandMiddle2", WINTER_HAND },
	{ "UpLeg", "Leg", WINTER_THIGH },
	{ "Leg", "Foot", WINTER_SHANK },
	{ "Foot", "ToeBase", WINTER_FOOT },
};

static const char *const side_name[2] = { "Left", "Right" };

static int
find_side(struct mq_body *b, const struct skel *sk, const char *joint, int side)
{
	char name[SKEL_NAME_MAX];
	int j;

	snprintf(name, sizeof(name), "%s%s", side_name[side], joint);
	j = skel_find(sk, name);
	if (j < 0 && b->com_missing[0] == '\0')
		snprintf(b->com_missing, sizeof(b->com_missing), "%s", name);
	return j;
}

static void
add_seg(struct mq_body *b, int p0, int p1, int d0, int d1, double mass, double at)
{
	struct mq_seg *s = &b->seg[b->nseg++];

	s->prox[0] = p0;
	s->prox[1] = p1;
	s->dist[0] = d0;
	s->dist[1] = d1;
	s->mass = mass;
	s->at = at;
}

/* The mass table on this skeleton; nseg stays 0 when a joint is missing. */
static void
mass_table(struct mq_body *b, const struct skel *sk)
{
	int ok = 1, hip[2], sh[2], neck, head;

	for (int s = 0; s < 2; s++) {
		for (size_t k = 0; k < sizeof(limb_segs) / sizeof(limb_segs[0]); k++) {
			const struct seg_def *d = &limb_segs[k];
			int p = find_side(b, sk, d->prox, s), q = find_side(b, sk, d->dist, s);

			if (p < 0 || q < 0) {
				ok = 0;
				continue;
			}
			add_seg(b, p, p, q, q, winter[d->seg].mass, winter[d->seg].at);
		}
		hip[s] = find_side(b, sk, "UpLeg", s);
		sh[s] = find_side(b, sk, "Arm", s);
	}
	neck = skel_find(sk, "Neck");
	head = skel_find(sk, "Head");
	if ((neck < 0 || head < 0) && b->com_missing[0] == '\0')
		snprintf(b->com_missing, sizeof(b->com_missing), "%s", neck < 0 ? "Neck" : "Head");
	if (!ok || neck < 0 || head < 0 || hip[0] < 0 || hip[1] < 0 || sh[0] < 0 || sh[1] < 0) {
		b->nseg = 0;
		return;
	}
	add_seg(b, neck, neck, head, head, winter[WINTER_HEAD_NECK].mass,
	    winter[WINTER_HEAD_NECK].at);
	add_seg(b, hip[0], hip[1], sh[0], sh[1], winter[WINTER_TRUNK].mass, winter[WINTER_TRUNK].at);
	b->com_missing[0] = '\0';
}

int
mq_body_init(struct mq_body *b, const struct skel *sk, struct gp_error *err)
{
	static const char *const pt[2] = { "Foot", "ToeBase" };
	vec3 rest[CTL_MAX_NODES];
	double floor_y = INFINITY;

	memset(b, 0, sizeof(*b));
	if (sk->n < 1 || sk->n > CTL_MAX_NODES)
		return gp_error_set(err, GP_ELIMIT, NULL, 0, 0,
		    "the skeleton has %d nodes (1 to %d are measured)", sk->n, CTL_MAX_NODES);
	b->n = sk->n;
	for (int i = 0; i < sk->n; i++)
		b->joint[i] = !sk->is_end[i];
	for (int s = 0; s < 2; s++) {
		for (int k = 0; k < 2; k++) {
			char name[SKEL_NAME_MAX];

			snprintf(name, sizeof(name), "%s%s", side_name[s], pt[k]);
			b->foot[s][k] = skel_find(sk, name);
			if (b->foot[s][k] < 0)
				return gp_error_set(err, GP_ENOENT, NULL, 0, 0,
				    "the character has no joint named %s (the foot metrics need it)",
				    name);
		}
		b->foot[s][MQ_TOE] = -1;
		for (int i = b->foot[s][MQ_BALL] + 1; i < sk->n; i++)
			if (sk->is_end[i] && sk->parent[i] == b->foot[s][MQ_BALL]) {
				b->foot[s][MQ_TOE] = i;
				break;
			}
	}
	skel_rest_positions(sk, rest);
	for (int s = 0; s < 2; s++)
		for (int k = 0; k < MQ_POINTS; k++)
			if (b->foot[s][k] >= 0 && rest[b->foot[s][k]][1] < floor_y)
				floor_y = rest[b->foot[s][k]][1];
	for (int s = 0; s < 2; s++)
		for (int k = 0; k < MQ_POINTS; k++)
			b->rest_h[s][k] = b->foot[s][k] >= 0 ? rest[b->foot[s][k]][1] - floor_y : 0.0;
	mass_table(b, sk);
	return GP_OK;
}

static double
hdist(const float *a, const double b[2])
{
	return hypot((double)a[0] - b[0], (double)a[2] - b[1]);
}

void
mq_com(const struct mq_body *b, const struct ctl_pose *pose, double out[3])
{
	const vec3 *wpos = (const vec3 *)pose->wpos;
	double m = 0.0;

	out[0] = out[1] = out[2] = 0.0;
	for (int i = 0; i < b->nseg; i++) {
		const struct mq_seg *s = &b->seg[i];

		for (int c = 0; c < 3; c++) {
			double p = 0.5 * ((double)wpos[s->prox[0]][c] + wpos[s->prox[1]][c]);
			double d = 0.5 * ((double)wpos[s->dist[0]][c] + wpos[s->dist[1]][c]);

			out[c] += s->mass * (p + s->at * (d - p));
		}
		m += s->mass;
	}
	if (m > 0.0)
		for (int c = 0; c < 3; c++)
			out[c] /= m;
}

static double
cross(const double o[2], const double a[2], const double b[2])
{
	return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

static double
seg_distance(const double p[2], const double a[2], const double b[2])
{
	double dx = b[0] - a[0], dz = b[1] - a[1], l2 = dx * dx + dz * dz, u = 0.0;

	if (l2 > 0.0) {
		u = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dz) / l2;
		u = u < 0.0 ? 0.0 : u > 1.0 ? 1.0 : u;
	}
	return hypot(p[0] - (a[0] + u * dx), p[1] - (a[1] + u * dz));
}

/* Andrew's monotone chain: the hull counter-clockwise (x right, z up the page), collinear
 * points dropped. */
double
mq_hull_distance(double (*pts)[2], int n, const double p[2])
{
	double h[2 * HULL_MAX + 1][2], best = INFINITY;
	int k = 0, inside = 1;

	if (n > HULL_MAX)
		n = HULL_MAX;
	if (n <= 1)
		return n == 1 ? hypot(p[0] - pts[0][0], p[1] - pts[0][1]) : INFINITY;
	for (int i = 1; i < n; i++) {
		double t[2] = { pts[i][0], pts[i][1] };
		int j = i - 1;

		for (; j >= 0 && (pts[j][0] > t[0] || (pts[j][0] == t[0] && pts[j][1] > t[1])); j--)
			memcpy(pts[j + 1], pts[j], sizeof(pts[j]));
		memcpy(pts[j + 1], t, sizeof(t));
	}
	for (int i = 0; i < n; i++) {
		while (k >= 2 && cross(h[k - 2], h[k - 1], pts[i]) <= 0.0)
			k--;
		memcpy(h[k++], pts[i], sizeof(h[0]));
	}
	for (int i = n - 2, lo = k + 1; i >= 0; i--) {
		while (k >= lo && cross(h[k - 2], h[k - 1], pts[i]) <= 0.0)
			k--;
		memcpy(h[k++], pts[i], sizeof(h[0]));
	}
	k--; /* the last point is the first again */
	if (k <= 2)
		return seg_distance(p, h[0], h[k == 2 ? 1 : 0]);
	for (int i = 0; i < k; i++) {
		double d = seg_distance(p, h[i], h[(i + 1) % k]);

		if (cross(h[i], h[(i + 1) % k], p) < 0.0)
			inside = 0;
		if (d < best)
			best = d;
	}
	return inside ? 0.0 : best;
}

int
mq_same_sample(const struct glove_sample *a, const struct glove_sample *b)
{
	if (a->side != b->side || a->buttons != b->buttons || a->flags != b->flags)
		return 0;
	for (int i = 0; i < 3; i++)
		if (a->pos[i] != b->pos[i] || a->ypr[i] != b->ypr[i])
			return 0;
	for (int i = 0; i < FINGER_COUNT; i++)
		if (a->bend[i] != b->bend[i])
			return 0;
	return 1;
}

void
mq_begin(struct mq_acc *a)
{
	memset(a, 0, sizeof(*a));
	a->st.slide.joint = a->st.lowest.joint = a->st.step.joint = -1;
}

static void
worst(struct mq_worst *w, double v, double t, int joint)
{
	w->v = v;
	w->t = t;
	w->joint = joint;
}

/* Both gloves as on the previous frame (absent on both counts as unchanged); keeps this
 * frame's samples for the next. */
static int
input_still(struct mq_acc *a, const struct glove_sample *const glove[2])
{
	int still = a->have_prev;

	for (int i = 0; i < 2; i++) {
		if ((glove[i] != NULL) != a->have_glove[i] ||
		    (glove[i] != NULL && !mq_same_sample(glove[i], &a->glove[i])))
			still = 0;
		a->have_glove[i] = glove[i] != NULL;
		if (glove[i] != NULL)
			a->glove[i] = *glove[i];
	}
	return still;
}

/* Is point k of foot s within MQ_PLANT_DH of its rest height? */
static int
low(const struct mq_body *b, const vec3 *w, int s, int k)
{
	int j = b->foot[s][k];

	return j >= 0 && w[j][1] <= b->rest_h[s][k] + MQ_PLANT_DH;
}

static void
feet(struct mq_acc *a, const struct mq_body *b, double t, double dt, const vec3 *w,
    const struct ctl_view *view)
{
	for (int s = 0; s < 2; s++) {
		int ball_low = low(b, w, s, MQ_BALL), heel_low = low(b, w, s, MQ_ANKLE);
		int j = b->foot[s][ball_low || !heel_low ? MQ_BALL : MQ_ANKLE];
		double speed = 0.0, here[2] = { w[j][0], w[j][2] };

		if (a->have_prev && dt > 0.0) {
			double before[2] = { a->prev[j][0], a->prev[j][2] };

			speed = hdist(w[j], before) / dt;
		}
		if (!ball_low && !heel_low)
			a->planted[s] = 0;
		else if (!a->planted[s] && speed < MQ_PLANT_V)
			a->planted[s] = 1;
		/* the ball is tracked; a foot a hand drives is being placed, and its slide
		 * counts from where the hand lets it go */
		if (!a->planted[s] || !ball_low || view->driven[LIMB_LEFT_LEG + s]) {
			a->anchored[s] = 0;
		} else if (!a->anchored[s]) {
			a->anchored[s] = 1;
			memcpy(a->anchor[s], here, sizeof(here));
		}
		if (a->anchored[s]) {
			double d = hdist(w[j], a->anchor[s]);

			if (a->st.slide.joint < 0 || d > a->st.slide.v)
				worst(&a->st.slide, d, t, j);
		}
	}
}

/* The support polygon of this frame's planted feet (their low points); 0 when none. */
static int
support_points(const struct mq_acc *a, const struct mq_body *b, const vec3 *w,
    double pts[2 * MQ_POINTS][2])
{
	int n = 0;

	for (int s = 0; s < 2; s++) {
		if (!a->planted[s])
			continue;
		for (int k = 0; k < MQ_POINTS; k++) {
			if (!low(b, w, s, k))
				continue;
			pts[n][0] = w[b->foot[s][k]][0];
			pts[n][1] = w[b->foot[s][k]][2];
			n++;
		}
	}
	return n;
}

/* Waist control alone: how far the centre of mass stands outside the support. */
static void
waist_support(struct mq_acc *a, const struct mq_body *b, double t,
    const struct ctl_pose *pose, const struct ctl_view *view)
{
	double pts[2 * MQ_POINTS][2], com[3], d;
	int n;

	if (b->nseg == 0 || view->family != CTL_WAIST)
		return;
	n = support_points(a, b, (const vec3 *)pose->wpos, pts);
	if (n == 0)
		return;
	mq_com(b, pose, com);
	d = mq_hull_distance(pts, n, (double[2]){ com[0], com[2] });
	a->st.waist_frames++;
	if (d <= MQ_COM_NEAR)
		a->st.waist_near++;
	if (a->st.waist_frames == 1 || d > a->st.waist_com.v)
		worst(&a->st.waist_com, d, t, -1);
}

/* Flight during a cyclic clip: no foot point low on either foot. */
static void
walk_flight(struct mq_acc *a, const struct mq_body *b, double t, double dt, const vec3 *w,
    const struct ctl_view *view)
{
	int any = 0;

	if (view->family != CTL_MOTION || view->motion < 0 || view->why.cfg == NULL ||
	    !view->why.cfg->motion[view->motion].cyclic) {
		a->air = 0.0;
		return;
	}
	a->st.walk_frames++;
	for (int s = 0; s < 2; s++)
		for (int k = 0; k < MQ_POINTS; k++)
			any |= low(b, w, s, k);
	if (any) {
		a->air = 0.0;
		return;
	}
	a->st.flight_frames++;
	a->air += dt;
	if (a->air > a->st.flight.v)
		worst(&a->st.flight, a->air, t, -1);
}

static void
support(struct mq_acc *a, const struct mq_body *b, const struct ctl_pose *pose)
{
	const vec3 *w = (const vec3 *)pose->wpos;
	double pts[2 * MQ_POINTS][2], com[3];
	int n = 0;

	if (b->nseg == 0)
		return;
	for (int s = 0; s < 2; s++) {
		if (!a->planted[s])
			continue;
		for (int k = 0; k < MQ_POINTS; k++) {
			int j = b->foot[s][k];

			if (!low(b, w, s, k))
				continue;
			pts[n][0] = w[j][0];
			pts[n][1] = w[j][2];
			n++;
		}
	}
	if (n == 0) {
		a->st.com_excluded++;
		return;
	}
	mq_com(b, pose, com);
	a->st.planted_frames++;
	if (mq_hull_distance(pts, n, (double[2]){ com[0], com[2] }) <= MQ_COM_NEAR)
		a->st.com_near++;
}

void
mq_frame(struct mq_acc *a, const struct mq_body *b, double t, double dt,
    const struct glove_sample *const glove[2], const struct ctl_pose *pose,
    const struct ctl_view *view)
{
	const vec3 *w = (const vec3 *)pose->wpos;
	int still = input_still(a, glove);

	a->st.frames++;
	for (int s = 0; s < 2; s++)
		for (int k = 0; k < MQ_POINTS; k++) {
			int j = b->foot[s][k];

			if (j >= 0 && (a->st.lowest.joint < 0 || w[j][1] < a->st.lowest.v))
				worst(&a->st.lowest, w[j][1], t, j);
		}
	feet(a, b, t, dt, w, view);
	support(a, b, pose);
	waist_support(a, b, t, pose, view);
	walk_flight(a, b, t, dt, w, view);
	if (still && view->family != CTL_MOTION) {
		a->st.still++;
		for (int j = 0; j < b->n; j++) {
			double d;

			if (!b->joint[j])
				continue;
			d = sqrt(glm_vec3_distance2((float *)w[j], a->prev[j]));
			if (a->st.step.joint < 0 || d > a->st.step.v)
				worst(&a->st.step, d, t, j);
		}
	}
	memcpy(a->prev, w, (size_t)b->n * sizeof(vec3));
	a->have_prev = 1;
}

static void
take(struct mq_worst *dst, const struct mq_worst *src, int tag)
{
	*dst = *src;
	dst->tag = tag;
}

void
mq_merge(struct mq_stats *total, const struct mq_stats *s, int tag)
{
	if (s->frames == 0)
		return;
	if (total->frames == 0 || s->slide.v > total->slide.v)
		take(&total->slide, &s->slide, tag);
	if (total->frames == 0 || s->lowest.v < total->lowest.v)
		take(&total->lowest, &s->lowest, tag);
	if (s->still > 0 && (total->still == 0 || s->step.v > total->step.v))
		take(&total->step, &s->step, tag);
	total->frames += s->frames;
	total->still += s->still;
	total->planted_frames += s->planted_frames;
	total->com_near += s->com_near;
	total->com_excluded += s->com_excluded;
	mq_merge_body(total, s, tag);
}

void
mq_merge_body(struct mq_stats *total, const struct mq_stats *s, int tag)
{
	if (s->waist_frames > 0 && (total->waist_frames == 0 ||
	    s->waist_com.v > total->waist_com.v))
		take(&total->waist_com, &s->waist_com, tag);
	if (s->walk_frames > 0 && (total->walk_frames == 0 || s->flight.v > total->flight.v))
		take(&total->flight, &s->flight, tag);
	total->waist_frames += s->waist_frames;
	total->waist_near += s->waist_near;
	total->walk_frames += s->walk_frames;
	total->flight_frames += s->flight_frames;
}

/* --- gait figures (issue 27 item 10) ---------------------------------------------------- */

enum { G_HIP, G_KNEE, G_ANKLE, G_BALL, G_TOE, G_POINTS };

static int
gait_joints(const struct skel *sk, int j[2][G_POINTS], struct gp_error *err)
{
	static const char *const ours[4] = { "UpLeg", "Leg", "Foot", "ToeBase" };
	static const char *const theirs[4] = { "UpperLeg_", "LowerLeg_", "Foot_", "Toes_" };

	for (int s = 0; s < 2; s++) {
		for (int k = 0; k < 4; k++) {
			char a[SKEL_NAME_MAX], b[SKEL_NAME_MAX];

			snprintf(a, sizeof(a), "%s%s", side_name[s], ours[k]);
			snprintf(b, sizeof(b), "%s%c", theirs[k], s ? 'R' : 'L');
			j[s][k] = skel_find(sk, a);
			if (j[s][k] < 0)
				j[s][k] = skel_find(sk, b);
			if (j[s][k] < 0)
				return gp_error_set(err, GP_ENOENT, NULL, 0, 0,
				    "no joint named %s or %s (the gait figures need it)", a, b);
		}
		j[s][G_TOE] = j[s][G_BALL];
		for (int i = j[s][G_BALL] + 1; i < sk->n; i++)
			if (sk->is_end[i] && sk->parent[i] == j[s][G_BALL]) {
				j[s][G_TOE] = i;
				break;
			}
	}
	return GP_OK;
}

static double
gdist(const float *a, const float *b)
{
	return sqrt(glm_vec3_distance2((float *)a, (float *)b));
}

int
mq_gait(const struct skel *sk, const vec3 *w, int n, double dt, struct mq_gait *out,
    struct gp_error *err)
{
	int j[2][G_POINTS], nn = sk->n, first = -1, last = -1, prev_strike = -1, prev_side = -1;
	double low[2][G_POINTS], leg, steps = 0.0, step_t = 0.0, knee_sum = 0.0, toe_sum = 0.0;
	long both = 0, span = 0;
	int nstep = 0;
	unsigned char *on;
	int rc = gait_joints(sk, j, err);

	memset(out, 0, sizeof(*out));
	if (rc != GP_OK)
		return rc;
	if (n < 3 || !(dt > 0.0))
		return gp_error_set(err, GP_ELIMIT, NULL, 0, 0, "%d frames: too short a walk", n);
	on = calloc((size_t)n * 2, 1);
	if (on == NULL)
		return gp_error_set(err, GP_ENOMEM, NULL, 0, 0, "out of memory");
	for (int s = 0; s < 2; s++)
		for (int k = 0; k < G_POINTS; k++) {
			low[s][k] = INFINITY;
			for (int f = 0; f < n; f++)
				if (w[f * nn + j[s][k]][1] < low[s][k])
					low[s][k] = w[f * nn + j[s][k]][1];
		}
	for (int f = 0; f < n; f++)
		for (int s = 0; s < 2; s++)
			for (int k = G_ANKLE; k <= G_BALL; k++) {
				const float *p = w[f * nn + j[s][k]];
				const float *q = w[(f > 0 ? f - 1 : f + 1) * nn + j[s][k]];
				const float *r = w[(f + 1 < n ? f + 1 : f - 1) * nn + j[s][k]];
				double v = fmin(hypot((double)p[0] - q[0], (double)p[2] - q[2]),
				    hypot((double)p[0] - r[0], (double)p[2] - r[2]));

				if (p[1] - low[s][k] <= MQ_PLANT_DH && v <= MQ_GAIT_SLOW * dt)
					on[2 * f + s] = 1;
			}
	leg = 0.5 * (gdist(w[j[0][G_HIP]], w[j[0][G_KNEE]]) + gdist(w[j[0][G_KNEE]],
	    w[j[0][G_ANKLE]]) + gdist(w[j[1][G_HIP]], w[j[1][G_KNEE]]) +
	    gdist(w[j[1][G_KNEE]], w[j[1][G_ANKLE]]));
	/* heel strikes, alternating feet: steps and their times */
	for (int f = 1; f < n; f++)
		for (int s = 0; s < 2; s++) {
			const float *a, *b;
			double dx, dz, hx, hz, hl;

			if (!on[2 * f + s] || on[2 * (f - 1) + s])
				continue;
			out->strikes++;
			if (first < 0)
				first = f;
			last = f;
			if (prev_strike >= 0 && prev_side == 1 - s) {
				/* the step along the walk: the pelvis's way over the sequence */
				a = w[f * nn + j[s][G_ANKLE]];
				b = w[f * nn + j[1 - s][G_ANKLE]];
				hx = (double)w[(n - 1) * nn + j[0][G_HIP]][0] - w[j[0][G_HIP]][0];
				hz = (double)w[(n - 1) * nn + j[0][G_HIP]][2] - w[j[0][G_HIP]][2];
				hl = hypot(hx, hz);
				dx = (double)a[0] - b[0];
				dz = (double)a[2] - b[2];
				steps += hl > 1e-6 ? fabs((dx * hx + dz * hz) / hl) : hypot(dx, dz);
				step_t += (f - prev_strike) * dt;
				nstep++;
			}
			prev_strike = f;
			prev_side = s;
		}
	/* runs on the floor (knee) and off it (toe), whole ones only */
	for (int s = 0; s < 2; s++) {
		int f = 0;

		/* the first run may have begun before the sequence: left out, like the last */
		while (f < n && on[2 * f + s] == on[s])
			f++;
		while (f < n) {
			int a = f, v = on[2 * f + s];

			while (f < n && on[2 * f + s] == v)
				f++;
			if (f >= n)
				break;
			if (v) {
				double best = INFINITY;

				for (int g = a; g < f; g++) {
					const float *h = w[g * nn + j[s][G_HIP]], *k = w[g * nn + j[s][G_KNEE]];
					const float *an = w[g * nn + j[s][G_ANKLE]];
					double ux = h[0] - k[0], uy = h[1] - k[1], uz = h[2] - k[2];
					double vx = an[0] - k[0], vy = an[1] - k[1], vz = an[2] - k[2];
					double c = (ux * vx + uy * vy + uz * vz) /
					    (sqrt(ux * ux + uy * uy + uz * uz) * sqrt(vx * vx + vy * vy + vz * vz));
					double flex = 180.0 - acos(c < -1.0 ? -1.0 : c > 1.0 ? 1.0 : c) *
					    180.0 / GLM_PI;

					if (flex < best)
						best = flex;
				}
				knee_sum += best;
				out->stances++;
			} else {
				int m0 = a + (f - a) / 3, m1 = a + 2 * (f - a) / 3;
				double best = INFINITY;

				for (int g = m0; g <= m1 && g < f; g++) {
					double y = w[g * nn + j[s][G_TOE]][1] - low[s][G_TOE];

					if (y < best)
						best = y;
				}
				toe_sum += best;
				out->swings++;
			}
		}
	}
	if (first >= 0 && last > first)
		for (int f = first; f < last; f++) {
			span++;
			both += on[2 * f] && on[2 * f + 1];
		}
	free(on);
	if (!(step_t > 0.0))
		return gp_error_set(err, GP_ELIMIT, NULL, 0, 0,
		    "%d heel strikes: a walk needs two, one of each foot", out->strikes);
	out->cadence = 60.0 * nstep / step_t;
	out->stride_legs = leg > 0.0 ? 2.0 * steps / nstep / leg : 0.0;
	out->double_pct = span > 0 ? 100.0 * (double)both / (double)span : 0.0;
	out->knee_min = out->stances > 0 ? knee_sum / out->stances : NAN;
	out->toe_clear = out->swings > 0 ? toe_sum / out->swings : NAN;
	return GP_OK;
}

/* --- limb metrics (motion_quality.h, issue 27) --------------------------------------- */

int
mq_limb_init(struct mq_limb_body *lb, const struct skel *sk, struct gp_error *err)
{
	static const char *const part[2][3] = { { "Arm", "ForeArm", "Hand" },
		{ "UpLeg", "Leg", "Foot" } };

	for (int l = 0; l < LIMB_COUNT; l++) {
		int side = l & 1, leg = l >= LIMB_LEFT_LEG;

		for (int k = 0; k < 3; k++) {
			char name[SKEL_NAME_MAX];

			snprintf(name, sizeof(name), "%s%s", side_name[side], part[leg][k]);
			lb->chain[l][k] = skel_find(sk, name);
			if (lb->chain[l][k] < 0)
				return gp_error_set(err, GP_ENOENT, NULL, 0, 0,
				    "the character has no joint named %s (the limb metrics need it)",
				    name);
		}
	}
	for (int i = 0; i < sk->n && i < CTL_MAX_NODES; i++) {
		int p = sk->parent[i];

		/* parents come first: a node below a hand is a finger */
		lb->body[i] = !sk->is_end[i] && !(p >= 0 && (p == lb->chain[LIMB_LEFT_ARM][2] ||
		    p == lb->chain[LIMB_RIGHT_ARM][2] || !lb->body[p]));
	}
	return GP_OK;
}

void
mq_limb_begin(struct mq_limb_acc *a)
{
	memset(a, 0, sizeof(*a));
	a->st.jump.joint = a->st.pop.joint = a->st.elbow.joint = a->st.knee.joint = -1;
	a->st.turn.joint = a->st.skate.joint = -1;
	a->switch_t = -INFINITY;
}

double
mq_mid_angle(const float a[3], const float m[3], const float e[3])
{
	double u[3], v[3], uu = 0.0, vv = 0.0, uv = 0.0, c;

	for (int i = 0; i < 3; i++) {
		u[i] = (double)a[i] - m[i];
		v[i] = (double)e[i] - m[i];
		uu += u[i] * u[i];
		vv += v[i] * v[i];
		uv += u[i] * v[i];
	}
	if (!(uu > 0.0 && vv > 0.0))
		return 180.0;
	c = uv / sqrt(uu * vv);
	c = c < -1.0 ? -1.0 : c > 1.0 ? 1.0 : c;
	return acos(c) * (180.0 / 3.14159265358979323846);
}

/* Angle in degrees of the rotation between two unit quaternions. */
static double
turn_deg(const float *p, const float *q)
{
	double d = fabs((double)p[0] * q[0] + (double)p[1] * q[1] + (double)p[2] * q[2] +
	    (double)p[3] * q[3]);

	return 2.0 * acos(d > 1.0 ? 1.0 : d) * (180.0 / 3.14159265358979323846);
}

/* Every tracked glove moved at most MQ_SLOW_HAND since the last frame; keeps the
 * positions. */
static int
hands_slow(struct mq_limb_acc *a, const struct glove_sample *const glove[2])
{
	int slow = a->frames_seen > 0;

	for (int h = 0; h < 2; h++) {
		const struct glove_sample *g = glove[h];
		int ok = g != NULL && !(g->flags & (GLOVE_POS_LOST | GLOVE_DISCONNECTED));

		if (ok && a->hand_ok[h]) {
			double d2 = 0.0;

			for (int i = 0; i < 3; i++)
				d2 += ((double)g->pos[i] - a->hand_pos[h][i]) *
				    ((double)g->pos[i] - a->hand_pos[h][i]);
			if (d2 > MQ_SLOW_HAND * MQ_SLOW_HAND)
				slow = 0;
		}
		a->hand_ok[h] = ok;
		if (ok)
			memcpy(a->hand_pos[h], g->pos, sizeof(a->hand_pos[h]));
	}
	return slow;
}

static void
limb_angles(struct mq_limb_acc *a, const struct mq_limb_body *lb, double t, const vec3 *w)
{
	for (int l = 0; l < LIMB_COUNT; l++) {
		const int *c = lb->chain[l];
		struct mq_worst *x = l >= LIMB_LEFT_LEG ? &a->st.knee : &a->st.elbow;
		double ang = mq_mid_angle(w[c[0]], w[c[1]], w[c[2]]);

		if (x->joint < 0 || ang < x->v)
			worst(x, ang, t, c[1]);
	}
}

static void
limb_moves(struct mq_limb_acc *a, const struct mq_body *b, const struct mq_limb_body *lb,
    double t, const vec3 *w, int slow)
{
	for (int j = 0; j < b->n; j++) {
		double d, p = 0.0;

		if (!lb->body[j])
			continue;
		d = sqrt(glm_vec3_distance2((float *)w[j], a->prev[j]));
		if (slow && (a->st.jump.joint < 0 || d > a->st.jump.v))
			worst(&a->st.jump, d, t, j);
		if (a->frames_seen < 2)
			continue;
		for (int i = 0; i < 3; i++) {
			double v = (double)w[j][i] - 2.0 * a->prev[j][i] + a->prev2[j][i];

			p += v * v;
		}
		p = sqrt(p);
		if (a->st.pop.joint < 0 || p > a->st.pop.v)
			worst(&a->st.pop, p, t, j);
	}
}

static void
limb_skate(struct mq_limb_acc *a, const struct mq_body *b, double t, const vec3 *w)
{
	for (int s = 0; s < 2; s++) {
		int j = b->foot[s][MQ_BALL];
		double here[2] = { w[j][0], w[j][2] };

		if (!low(b, w, s, MQ_BALL)) {
			a->anchored[s] = 0;
			continue;
		}
		if (!a->anchored[s]) {
			a->anchored[s] = 1;
			memcpy(a->anchor[s], here, sizeof(here));
		}
		{
			double d = hdist(w[j], a->anchor[s]);

			if (a->st.skate.joint < 0 || d > a->st.skate.v)
				worst(&a->st.skate, d, t, j);
		}
	}
}

void
mq_limb_frame(struct mq_limb_acc *a, const struct mq_body *b, const struct mq_limb_body *lb,
    double t, const struct glove_sample *const glove[2], const struct ctl_pose *pose,
    const struct ctl_view *view)
{
	const vec3 *w = (const vec3 *)pose->wpos;
	int slow = hands_slow(a, glove) && view->family != CTL_MOTION;

	int sw = view->hand[0] != a->prev_mode[0] || view->hand[1] != a->prev_mode[1] ||
	    view->family != a->prev_family || view->active_leg != a->prev_leg;

	a->st.frames++;
	for (int l = 0; l < LIMB_COUNT; l++)
		sw |= view->driven[l] != a->prev_driven[l];
	if (a->frames_seen > 0 && sw)
		a->switch_t = t;
	limb_angles(a, lb, t, w);
	limb_skate(a, b, t, w);
	if (a->frames_seen > 0) {
		if (slow)
			a->st.slow++;
		limb_moves(a, b, lb, t, w, slow);
		if (slow && t - a->switch_t <= MQ_SWITCH_WINDOW + 1e-9) {
			a->st.switch_frames++;
			for (int l = 0; l < LIMB_COUNT; l++) {
				int j = lb->chain[l][2];
				double d = turn_deg(pose->wrot[j], a->prev_rot[l]);

				if (a->st.turn.joint < 0 || d > a->st.turn.v)
					worst(&a->st.turn, d, t, j);
			}
		}
	}
	for (int l = 0; l < LIMB_COUNT; l++)
		glm_quat_copy((float *)pose->wrot[lb->chain[l][2]], a->prev_rot[l]);
	memcpy(a->prev2, a->prev, (size_t)b->n * sizeof(vec3));
	memcpy(a->prev, w, (size_t)b->n * sizeof(vec3));
	a->prev_mode[0] = view->hand[0];
	a->prev_mode[1] = view->hand[1];
	a->prev_family = view->family;
	a->prev_leg = view->active_leg;
	for (int l = 0; l < LIMB_COUNT; l++)
		a->prev_driven[l] = view->driven[l];
	if (a->frames_seen < 2)
		a->frames_seen++;
}

static void
take_max(struct mq_worst *dst, const struct mq_worst *src, int tag, int first)
{
	if (src->joint >= 0 && (first || dst->joint < 0 || src->v > dst->v))
		take(dst, src, tag);
}

static void
take_min(struct mq_worst *dst, const struct mq_worst *src, int tag, int first)
{
	if (src->joint >= 0 && (first || dst->joint < 0 || src->v < dst->v))
		take(dst, src, tag);
}

void
mq_limb_merge(struct mq_limb_stats *total, const struct mq_limb_stats *s, int tag)
{
	int first = total->frames == 0;

	if (s->frames == 0)
		return;
	if (first) {
		total->jump.joint = total->pop.joint = total->elbow.joint = -1;
		total->knee.joint = total->turn.joint = total->skate.joint = -1;
	}
	take_max(&total->jump, &s->jump, tag, first);
	take_max(&total->pop, &s->pop, tag, first);
	take_min(&total->elbow, &s->elbow, tag, first);
	take_min(&total->knee, &s->knee, tag, first);
	take_max(&total->turn, &s->turn, tag, first);
	take_max(&total->skate, &s->skate, tag, first);
	total->frames += s->frames;
	total->slow += s->slow;
	total->switch_frames += s->switch_frames;
}
