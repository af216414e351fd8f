/* SPDX-License-Identifier: MIT */
/* ctl_modes.c - the pure per-frame state machines of the control step: fingers, hand
 * modes, the one-leg rule, hand velocities, waist engage/release, triggers and playback. */
#include "core/step/ctl_modes.h"

#include <math.h>
#include <string.h>

#include "core/step/ctl.h"

void
ctl_latch_reset(struct ctl_latch *l)
{
	memset(l, 0, sizeof(*l));
}

int
ctl_latch_mode(struct ctl_latch *l, const int bent[FINGER_COUNT], int finger_switch)
{
	int thumb = bent[FINGER_THUMB] != 0, index = bent[FINGER_INDEX] != 0;
	int sync, arm;

	if (finger_switch == CFG_SWITCH_TOGGLE) {
		if (thumb && !l->prev_thumb)
			l->sync = !l->sync;
		if (index && !l->prev_index)
			l->arm = !l->arm;
		sync = l->sync;
		arm = l->arm;
	} else {
		sync = thumb;
		arm = index;
	}
	l->prev_thumb = thumb;
	l->prev_index = index;
	if (sync)
		return HAND_SYNC;
	return arm ? HAND_ARM : HAND_LEG;
}

int
ctl_hand_leg(int hand, int mode)
{
	if (mode == HAND_LEG)
		return hand;
	if (mode == HAND_SYNC)
		return 1 - hand;
	return -1;
}

void
ctl_legpick_reset(struct ctl_legpick *p)
{
	memset(p, 0, sizeof(*p));
	p->active = -1;
	p->leg[0] = p->leg[1] = -1;
}

static float
dist3(const float a[3], const float b[3])
{
	float dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];

	return sqrtf(dx * dx + dy * dy + dz * dz);
}

/* The anchor trails the target exponentially, so disp measures recent movement and
 * decays to 0 when the hand rests. */
static void
legpick_track(struct ctl_legpick *p, int h, int leg, const float target[3], float k)
{
	if (leg != p->leg[h]) {
		memcpy(p->anchor[h], target, sizeof(p->anchor[h]));
		p->leg[h] = leg;
	}
	if (leg < 0) {
		p->disp[h] = 0.0f;
		return;
	}
	p->disp[h] = dist3(target, p->anchor[h]);
	for (int a = 0; a < 3; a++)
		p->anchor[h][a] += (target[a] - p->anchor[h][a]) * k;
}

int
ctl_legpick_step(struct ctl_legpick *p, const int leg[2], float target[2][3],
    float dt, float window, float hyst)
{
	float k = 0.0f; /* no hand drives a leg: unused */
	int a = p->active;

	/* the anchors' trailing factor, worked out again only when dt or the window
	 * changes */
	if (leg[0] >= 0 || leg[1] >= 0) {
		if (!p->k_ok || dt != p->k_dt || window != p->k_window) {
			p->k = window > 0.0f ? 1.0f - expf(-dt / window) : 1.0f;
			p->k_dt = dt;
			p->k_window = window;
			p->k_ok = 1;
		}
		k = p->k;
	}

	for (int h = 0; h < 2; h++)
		legpick_track(p, h, leg[h], target[h], k);
	if (leg[0] < 0 && leg[1] < 0) {
		p->active = -1;
	} else if (leg[0] < 0 || leg[1] < 0) {
		p->active = leg[0] < 0 ? 1 : 0;
	} else if (a < 0) {
		/* Both want the same leg: it follows, by default the hand on its own side. */
		if (leg[0] == leg[1])
			p->active = leg[0];
		if (p->disp[0] > p->disp[1] + hyst)
			p->active = 0;
		else if (p->disp[1] > p->disp[0] + hyst)
			p->active = 1;
	} else if (p->disp[1 - a] > p->disp[a] + hyst) {
		p->active = 1 - a;
	}
	return p->active < 0 ? -1 : p->leg[p->active];
}

void
ctl_vel_reset(struct ctl_vel *v)
{
	memset(v, 0, sizeof(*v));
}

/* --- the velocity fit, plain reference (ctl_vel_update_ref) --------------------------
 * ctl_vel_update below computes the same bits in one pass over the history; test_ctl_modes
 * runs both side by side. */

/* The k-th newest sample of the history (k = 0 the newest). */
static int
vel_at_ref(const struct ctl_vel *v, int k)
{
	return (v->head - k + CTL_VEL_HIST) % CTL_VEL_HIST;
}

/* The sorted residuals after d2, the newest, enters (and the oldest leaves); the median. */
static float
vel_noise_finish_ref(struct ctl_vel *v, float d2)
{
	int j;

	v->res_nan |= d2 != d2;
	if (v->nres == CTL_VEL_RES) {
		float old = v->res[v->res_head];

		for (j = 0; j < v->nres - 1 && v->res_sorted[j] != old; j++)
			;
		memmove(&v->res_sorted[j], &v->res_sorted[j + 1],
		    (size_t)(v->nres - 1 - j) * sizeof(float));
		v->nres--;
	}
	v->res[v->res_head] = d2;
	v->res_head = (v->res_head + 1) % CTL_VEL_RES;
	for (j = v->nres; j > 0 && v->res_sorted[j - 1] > d2; j--)
		v->res_sorted[j] = v->res_sorted[j - 1];
	v->res_sorted[j] = d2;
	v->nres++;
	if (v->nres < 3)
		return 0.0f;
	return sqrtf(v->res_sorted[v->nres / 2]) / 1.88f;
}

/* Per-axis position noise of the history, metres.  Each inner sample's distance from the
 * chord through its two neighbours (by time) is what a smooth path leaves: tremor.  The
 * median ignores the few corners of a clean piecewise-linear path, so noiseless input
 * measures 0; for independent per-axis noise of deviation s the distance has median about
 * 1.88 s (sqrt(3/2) from the chord, 1.54 for the median length of a 3-D normal vector).
 * A new sample completes the residual of the one before it, which then never changes, so
 * the last CTL_VEL_RES residuals are kept sorted: the oldest leaves, the new one enters.
 * Fewer than three residuals measure 0. */
static float
vel_noise_ref(struct ctl_vel *v)
{
	int i0 = vel_at_ref(v, 2), i1 = vel_at_ref(v, 1), i2 = v->head;
	double span = v->t[i2] - v->t[i0];
	float u = span > 0.0 ? (float)((v->t[i1] - v->t[i0]) / span) : 0.5f, d2 = 0.0f;

	for (int a = 0; a < 3; a++) {
		float d = v->pos[i1][a] - (v->pos[i0][a] + u * (v->pos[i2][a] - v->pos[i0][a]));

		d2 += d * d;
	}
	return vel_noise_finish_ref(v, d2);
}

/* How many of the newest samples to fit: the fewest (at least 2) whose slope noise
 * noise / sqrt(S), S = sum (t_i - mean t)^2, is at most target, never reaching back more
 * than window seconds (the last two always count). */
static int
vel_span_ref(const struct ctl_vel *v, float noise, float window, float target)
{
	double st = 0.0, stt = 0.0, t0 = v->t[v->head];
	int best = v->have < 2 ? v->have : 2;

	for (int k = 0; k < v->have; k++) {
		double dt = v->t[vel_at_ref(v, k)] - t0;

		if (k >= 2 && -dt > window)
			break;
		st += dt;
		stt += dt * dt;
		if (k < 1)
			continue;
		best = k + 1;
		if (noise * noise <= target * target * (stt - st * st / (k + 1)))
			break;
	}
	return best;
}

/* One sample into the fit's sums: time dt and position pos, both relative to the newest
 * sample (p0). */
static inline void
vel_sum(const float *pos, const float *p0, double dt, double *st, double *stt, double sp[3],
    double stp[3])
{
	*st += dt;
	*stt += dt * dt;
	for (int a = 0; a < 3; a++) {
		double dp = (double)pos[a] - p0[a];

		sp[a] += dp;
		stp[a] += dt * dp;
	}
}

/* The slope from the sums over n samples. */
static void
vel_slope(struct ctl_vel *v, int n, double st, double stt, const double sp[3],
    const double stp[3])
{
	double S = stt - st * st / n;

	for (int a = 0; a < 3; a++)
		v->v[a] = S > 0.0 ? (float)((stp[a] - st * sp[a] / n) / S) : 0.0f;
}

/* Least-squares slope of the newest n >= 2 samples, per axis (times and positions taken
 * relative to the newest sample, so float positions lose nothing). */
static void
vel_fit_ref(struct ctl_vel *v, int n)
{
	const float *p0 = v->pos[v->head];
	double st = 0.0, stt = 0.0, sp[3] = {0}, stp[3] = {0};

	for (int k = 0; k < n; k++) {
		int i = vel_at_ref(v, k);
		double dt = v->t[i] - v->t[v->head];

		vel_sum(v->pos[i], p0, dt, &st, &stt, sp, stp);
	}
	vel_slope(v, n, st, stt, sp, stp);
}

_Static_assert((CTL_VEL_HIST & (CTL_VEL_HIST - 1)) == 0, "the ring's index wraps by a mask");

/* A new sample into the history (both fits start here); 1 when there are two or more to
 * fit, 0 when the velocity is already settled (lost, repeated or first sample). */
static inline __attribute__((always_inline)) int
vel_push(struct ctl_vel *v, const struct gp_config *c, const float pos[3], double sample_t,
    int tracked, double now)
{
	if (!tracked) {
		ctl_vel_reset(v);
		return 0;
	}
	if (v->have > 0 && !(sample_t > v->t[v->head])) {
		/* Equal timestamps (a repeated sample) carry no motion information. */
		if (now - v->t_new > c->still_time)
			memset(v->v, 0, sizeof(v->v));
		return 0;
	}
	v->head = v->have > 0 ? (v->head + 1) & (CTL_VEL_HIST - 1) : 0;
	if (v->have < CTL_VEL_HIST)
		v->have++;
	v->t[v->head] = sample_t;
	memcpy(v->pos[v->head], pos, sizeof(v->pos[0]));
	v->t_new = now;
	if (v->have < 2) {
		memset(v->v, 0, sizeof(v->v));
		v->span = v->have;
		return 0;
	}
	return 1;
}

void
ctl_vel_update_ref(struct ctl_vel *v, const struct gp_config *c, const float pos[3],
    double sample_t, int tracked, double now)
{
	if (!vel_push(v, c, pos, sample_t, tracked, now))
		return;
	if (v->have >= 3)
		v->noise = vel_noise_ref(v);
	v->span = vel_span_ref(v, v->noise, c->velocity_window, c->velocity_noise);
	vel_fit_ref(v, v->span);
}

/* --- the velocity fit ------------------------------------------------------------- */

/* The sample before ring index i. */
static int
vel_prev(int i)
{
	return (i - 1) & (CTL_VEL_HIST - 1);
}

/* The first index in sorted r[0..n) whose value is not below x (x and r without NaN). */
static int
lower_bound(const float *r, int n, float x)
{
	int lo = 0;

	while (n > 0) {
		int h = n / 2;

		if (r[lo + h] < x) {
			lo += h + 1;
			n -= h + 1;
		} else {
			n = h;
		}
	}
	return lo;
}

/* vel_noise_ref's median with binary searches and one move: the oldest residual leaves
 * and the new one enters in a single shift of the values between them.  Equal values are
 * interchangeable, so the sorted array ends the same.  A NaN (never, from finite glove
 * positions) breaks the order the searches rely on: from then on, the reference's way. */
static float
vel_noise(struct ctl_vel *v)
{
	int i1 = vel_prev(v->head), i0 = vel_prev(i1), i2 = v->head, j;
	double span = v->t[i2] - v->t[i0];
	float u = span > 0.0 ? (float)((v->t[i1] - v->t[i0]) / span) : 0.5f, d2 = 0.0f;

	for (int a = 0; a < 3; a++) {
		float d = v->pos[i1][a] - (v->pos[i0][a] + u * (v->pos[i2][a] - v->pos[i0][a]));

		d2 += d * d;
	}
	if (v->res_nan || d2 != d2)
		return vel_noise_finish_ref(v, d2);
	if (v->nres == CTL_VEL_RES) {
		float *r = v->res_sorted;
		int out = lower_bound(r, v->nres, v->res[v->res_head]);
		int in = lower_bound(r, v->nres, d2);

		/* out holds the old value; d2 goes where the array stays sorted without it */
		/* a few values move: a loop is cheaper than a call */
		if (in > out) {
			for (in--, j = out; j < in; j++)
				r[j] = r[j + 1];
		} else {
			for (j = out; j > in; j--)
				r[j] = r[j - 1];
		}
		r[in] = d2;
	} else {
		j = lower_bound(v->res_sorted, v->nres, d2);
		memmove(&v->res_sorted[j + 1], &v->res_sorted[j],
		    (size_t)(v->nres - j) * sizeof(float));
		v->res_sorted[j] = d2;
		v->nres++;
	}
	v->res[v->res_head] = d2;
	if (++v->res_head == CTL_VEL_RES)
		v->res_head = 0;
	if (v->nres < 3)
		return 0.0f;
	return sqrtf(v->res_sorted[v->nres / 2]) / 1.88f;
}

/* vel_span_ref and vel_fit_ref in one pass: the span's search accumulates the very sums
 * the fit needs, in the same order, so the fit over the span it stops at is already
 * summed. */
static void
vel_span_fit(struct ctl_vel *v, float noise, float window, float target)
{
	const float *p0 = v->pos[v->head];
	double st = 0.0, stt = 0.0, sp[3] = {0}, stp[3] = {0}, t0 = v->t[v->head];
	/* the newest sample adds exact zeros to every sum unless it is not finite */
	int k = isfinite(t0) && isfinite(p0[0]) && isfinite(p0[1]) && isfinite(p0[2]);
	int n = 2, i = k ? vel_prev(v->head) : v->head;

	for (; k < v->have; k++, i = vel_prev(i)) {
		double dt = v->t[i] - t0;

		if (k >= 2 && -dt > window)
			break;
		vel_sum(v->pos[i], p0, dt, &st, &stt, sp, stp);
		if (k < 1)
			continue;
		n = k + 1;
		if (noise * noise <= target * target * (stt - st * st / (k + 1)))
			break;
	}
	v->span = n;
	vel_slope(v, n, st, stt, sp, stp);
}

void
ctl_vel_update(struct ctl_vel *v, const struct gp_config *c, const float pos[3],
    double sample_t, int tracked, double now)
{
	if (!vel_push(v, c, pos, sample_t, tracked, now))
		return;
	if (v->have >= 3)
		v->noise = vel_noise(v);
	vel_span_fit(v, v->noise, c->velocity_window, c->velocity_noise);
}

void
ctl_pair_measure(const float v0[3], const float v1[3], struct ctl_pair *out)
{
	float s0 = sqrtf(v0[0] * v0[0] + v0[1] * v0[1] + v0[2] * v0[2]);
	float s1 = sqrtf(v1[0] * v1[0] + v1[1] * v1[1] + v1[2] * v1[2]);

	out->speed[0] = s0;
	out->speed[1] = s1;
	if (s0 <= 0.0f || s1 <= 0.0f || !isfinite(s0) || !isfinite(s1)) {
		out->angle = 3.14159265f;
		return;
	}
	float c = (v0[0] * v1[0] + v0[1] * v1[1] + v0[2] * v1[2]) / (s0 * s1);

	/* Rounding can push the cosine just past 1. */
	out->angle = acosf(c > 1.0f ? 1.0f : c < -1.0f ? -1.0f : c);
}

void
ctl_waistdet_reset(struct ctl_waistdet *w)
{
	memset(w, 0, sizeof(*w));
}

int
ctl_waist_together(const struct gp_config *c, const struct ctl_pair *p)
{
	return p->speed[0] >= c->engage_speed && p->speed[1] >= c->engage_speed &&
	    p->angle <= c->engage_angle;
}

/* 1 apart (both moving, clearly different directions), 2 alone (one moving, one still),
 * 0 neither.  A hand with no speed at all is still whatever release_still_speed says:
 * with that key at 0, two resting hands (whose angle reads as pi) must not release. */
int
ctl_waist_apart(const struct gp_config *c, const struct ctl_pair *p)
{
	float lo = p->speed[0] < p->speed[1] ? p->speed[0] : p->speed[1];
	float hi = p->speed[0] < p->speed[1] ? p->speed[1] : p->speed[0];

	if (lo > 0.0f && lo >= c->release_still_speed && p->angle > c->release_angle)
		return 1;
	if (hi >= c->engage_speed && lo < c->release_still_speed)
		return 2;
	return 0;
}

int
ctl_waistdet_step(struct ctl_waistdet *w, const struct gp_config *c,
    const struct ctl_pair *p, int valid, float dt)
{
	if (!valid) {
		w->engage_timer = 0.0f;
		w->release_timer = 0.0f;
		w->release_why = 0;
		return WAIST_NONE;
	}
	if (!w->engaged) {
		w->engage_timer = ctl_waist_together(c, p) ? w->engage_timer + dt : 0.0f;
		if (w->engage_timer + 1e-6f >= c->engage_time) {
			w->engaged = 1;
			w->engage_timer = 0.0f;
			w->release_timer = 0.0f;
			return WAIST_ENGAGE;
		}
		return WAIST_NONE;
	}
	w->release_why = ctl_waist_apart(c, p);
	w->release_timer = w->release_why ? w->release_timer + dt : 0.0f;
	if (w->release_timer + 1e-6f >= c->release_hold && w->release_why) {
		w->engaged = 0;
		w->release_timer = 0.0f;
		return WAIST_RELEASE;
	}
	return WAIST_NONE;
}

float
ctl_motion_margin(const struct cfg_motion *m, const float waist[3])
{
	int axis = m->axis < 0 || m->axis > 2 ? 0 : m->axis;
	float v = waist[axis];

	if (m->gesture)
		return -1.0f;  /* the waist point never makes a gesture (ctl_gesture.c) */
	return m->op == CFG_OP_GT ? v - m->value : m->value - v;
}

int
ctl_motion_trigger(const struct gp_config *c, int armed[CFG_MAX_MOTIONS],
    const float waist[3], int allowed)
{
	int best = -1;
	float best_margin = 0.0f;

	for (int i = 0; i < c->nmotions && i < CFG_MAX_MOTIONS; i++) {
		float mg;

		/* a gesture row is armed and triggered by ctl_gesture_step; with no trigger
		 * allowed (a clip plays) an armed row has nothing to change */
		if (c->motion[i].gesture || (!allowed && armed[i]))
			continue;
		mg = ctl_motion_margin(&c->motion[i], waist);
		if (!(mg > 0.0f)) {
			armed[i] = 1;
			continue;
		}
		if (allowed && armed[i] && (best < 0 || mg > best_margin)) {
			best = i;
			best_margin = mg;
		}
	}
	if (best >= 0)
		armed[best] = 0;
	return best;
}

void
ctl_play_start(struct ctl_play *p, double length)
{
	memset(p, 0, sizeof(*p));
	p->dir = PLAY_FORWARD;
	p->length = length > 0.0 ? length : 0.0;
	p->window = -1.0;
	p->stop = -1.0;
	p->rate = 1.0;
}

static double
play_window(const struct ctl_play *p, const struct cfg_motion *m)
{
	return p->window >= 0.0 ? p->window : m->cancel;
}

/* A cancelled clip slows, stops and comes back: the rate runs from +1 to -1 over
 * p->turn at a constant rate of change, so every joint's velocity passes through zero
 * instead of flipping sign between two frames (behaviour.md §4.3, revised 2026-12-25).
 * The clip runs on turn / 4 past the frame it was cancelled on.  The rate is advanced
 * by half the frame's change before and after the step (midpoint rule): the time moved
 * is exact for the linear ramp. */
static int
play_backward(struct ctl_play *p, double dt)
{
	double r0 = p->rate, r1 = -1.0;

	if (p->turn > 0.0 && r0 - 2.0 * dt / p->turn > -1.0)
		r1 = r0 - 2.0 * dt / p->turn;
	p->rate = r1;
	p->time += p->turn > 0.0 ? 0.5 * (r0 + r1) * dt : -dt;
	if (p->time > p->length)
		p->time = p->length;
	/* Tolerance against the rounding of repeated subtraction of dt. */
	if (p->time > 1e-9)
		return PLAY_EV_NONE;
	p->time = 0.0;
	p->dir = PLAY_NONE;
	return PLAY_EV_CANCELLED;
}

int
ctl_play_step(struct ctl_play *p, const struct cfg_motion *m, double dt, int cond,
    int near_start, double blend)
{
	if (p->dir == PLAY_BACKWARD)
		return play_backward(p, dt);
	if (p->dir != PLAY_FORWARD)
		return PLAY_EV_NONE;
	/* The window is judged at the time reached so far, before this frame's advance. */
	if (p->cycle == 0 && p->time < play_window(p, m) && near_start) {
		p->dir = PLAY_BACKWARD;
		p->cancelled = 1;
		/* a commit point is not passed: the turn runs on a quarter of its length, so
		 * close to the commit it turns faster (three frames at the least) */
		if (p->window >= 0.0 && p->turn > 4.0 * (p->window - p->time))
			p->turn = 4.0 * (p->window - p->time) > 3.0 * dt ?
			    4.0 * (p->window - p->time) : 3.0 * dt;
		/* the turn starts on this frame: a held frame would be a velocity jump */
		if (p->turn > 0.0)
			(void)play_backward(p, dt);
		return PLAY_EV_CANCEL;
	}
	p->time += dt;
	/* A stop point ends the clip there, whatever the condition (it was chosen when the
	 * condition went). */
	if (p->stop >= 0.0 && p->stop <= p->length && p->time + 1e-9 >= p->stop) {
		p->time = p->stop;
		p->dir = PLAY_NONE;
		return PLAY_EV_DONE;
	}
	if (m->cyclic && !p->ending && p->time > p->length - blend && !cond)
		p->ending = 1;
	if (p->time < p->length)
		return PLAY_EV_NONE;
	if (m->cyclic && !p->ending && cond && p->length > 0.0) {
		p->time -= p->length;
		if (p->time >= p->length)
			p->time = 0.0;
		p->cycle++;
		return PLAY_EV_WRAP;
	}
	p->time = p->length;
	p->dir = PLAY_NONE;
	return PLAY_EV_DONE;
}

double
ctl_play_cancel_left(const struct ctl_play *p, const struct cfg_motion *m)
{
	double w = play_window(p, m);

	if (p->dir != PLAY_FORWARD || p->cycle > 0 || p->time >= w)
		return 0.0;
	return w - p->time;
}
