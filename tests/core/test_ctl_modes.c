/* SPDX-License-Identifier: MIT */
/* test_ctl_modes.c - the pure state machines of the control step (src/core/step/ctl_modes.c),
 * driven directly, without a character. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "core/step/ctl.h"
#include "core/step/ctl_modes.h"

static void
cfg_waist(struct gp_config *c)
{
	memset(c, 0, sizeof(*c));
	c->engage_speed = 0.10f;
	c->engage_angle = 30.0f * 3.14159265f / 180.0f;
	c->engage_time = 0.10f;
	c->release_angle = 60.0f * 3.14159265f / 180.0f;
	c->release_still_speed = 0.03f;
	c->release_hold = 0.15f;
}

static void
test_finger_hysteresis(void **state)
{
	(void)state;
	assert_int_equal(ctl_finger_bent(0, 0.5f, 0.6f, 0.4f), 0);
	assert_int_equal(ctl_finger_bent(0, 0.61f, 0.6f, 0.4f), 1);
	/* between the thresholds the state holds, in both directions */
	assert_int_equal(ctl_finger_bent(1, 0.5f, 0.6f, 0.4f), 1);
	assert_int_equal(ctl_finger_bent(1, 0.41f, 0.6f, 0.4f), 1);
	assert_int_equal(ctl_finger_bent(1, 0.39f, 0.6f, 0.4f), 0);
	assert_int_equal(ctl_finger_bent(1, NAN, 0.6f, 0.4f), 1);
	assert_int_equal(ctl_finger_bent(0, NAN, 0.6f, 0.4f), 0);
}

static void
test_latch_hold(void **state)
{
	struct ctl_latch l;
	int b[5] = {0};

	(void)state;
	ctl_latch_reset(&l);
	assert_int_equal(ctl_latch_mode(&l, b, CFG_SWITCH_HOLD), HAND_LEG);
	b[FINGER_INDEX] = 1;
	assert_int_equal(ctl_latch_mode(&l, b, CFG_SWITCH_HOLD), HAND_ARM);
	b[FINGER_THUMB] = 1;
	assert_int_equal(ctl_latch_mode(&l, b, CFG_SWITCH_HOLD), HAND_SYNC);
	b[FINGER_INDEX] = 0;
	assert_int_equal(ctl_latch_mode(&l, b, CFG_SWITCH_HOLD), HAND_SYNC);
	b[FINGER_THUMB] = 0;
	assert_int_equal(ctl_latch_mode(&l, b, CFG_SWITCH_HOLD), HAND_LEG);
}

static void
test_latch_toggle(void **state)
{
	struct ctl_latch l;
	int b[5] = {0};

	(void)state;
	ctl_latch_reset(&l);
	b[FINGER_INDEX] = 1;
	assert_int_equal(ctl_latch_mode(&l, b, CFG_SWITCH_TOGGLE), HAND_ARM);
	b[FINGER_INDEX] = 0; /* releasing keeps the mode */
	assert_int_equal(ctl_latch_mode(&l, b, CFG_SWITCH_TOGGLE), HAND_ARM);
	b[FINGER_INDEX] = 1; /* a second press toggles back */
	assert_int_equal(ctl_latch_mode(&l, b, CFG_SWITCH_TOGGLE), HAND_LEG);
	assert_int_equal(ctl_latch_mode(&l, b, CFG_SWITCH_TOGGLE), HAND_LEG);
	b[FINGER_INDEX] = 0;
	b[FINGER_THUMB] = 1;
	assert_int_equal(ctl_latch_mode(&l, b, CFG_SWITCH_TOGGLE), HAND_SYNC);
	b[FINGER_THUMB] = 0;
	assert_int_equal(ctl_latch_mode(&l, b, CFG_SWITCH_TOGGLE), HAND_SYNC);
	b[FINGER_THUMB] = 1;
	assert_int_equal(ctl_latch_mode(&l, b, CFG_SWITCH_TOGGLE), HAND_LEG);
}

static void
test_hand_leg(void **state)
{
	(void)state;
	assert_int_equal(ctl_hand_leg(0, HAND_LEG), 0);
	assert_int_equal(ctl_hand_leg(1, HAND_LEG), 1);
	assert_int_equal(ctl_hand_leg(0, HAND_SYNC), 1);
	assert_int_equal(ctl_hand_leg(1, HAND_SYNC), 0);
	assert_int_equal(ctl_hand_leg(0, HAND_ARM), -1);
	assert_int_equal(ctl_hand_leg(1, HAND_NONE), -1);
}

static void
test_legpick(void **state)
{
	struct ctl_legpick p;
	int leg[2] = {0, 1};
	float tg[2][3] = {{-0.1f, 0, 0}, {0.1f, 0, 0}};
	float dt = 1.0f / 60, win = 0.3f, hy = 0.02f;

	(void)state;
	ctl_legpick_reset(&p);
	/* both hands still: neither leg follows */
	for (int i = 0; i < 10; i++)
		assert_int_equal(ctl_legpick_step(&p, leg, tg, dt, win, hy), -1);
	/* the right hand moves: the right leg takes over */
	for (int i = 0; i < 10; i++) {
		tg[1][2] += 0.01f;
		ctl_legpick_step(&p, leg, tg, dt, win, hy);
	}
	assert_int_equal(p.active, 1);
	/* small movement of the left hand does not steal it (hysteresis) */
	for (int i = 0; i < 30; i++) {
		tg[0][2] += 0.001f;
		assert_int_equal(ctl_legpick_step(&p, leg, tg, dt, win, hy), 1);
	}
	/* a clearly larger movement does */
	for (int i = 0; i < 15; i++) {
		tg[0][0] -= 0.02f;
		ctl_legpick_step(&p, leg, tg, dt, win, hy);
	}
	assert_int_equal(p.active, 0);
	/* one candidate only: it is active at once */
	leg[0] = -1;
	assert_int_equal(ctl_legpick_step(&p, leg, tg, dt, win, hy), 1);
	/* both hands want the same leg (left in sync drives R, right in leg drives R) */
	leg[0] = 1;
	assert_int_equal(ctl_legpick_step(&p, leg, tg, dt, win, hy), 1);
	/* from none, the same leg follows at once, driven by the hand on its side */
	ctl_legpick_reset(&p);
	assert_int_equal(ctl_legpick_step(&p, leg, tg, dt, win, hy), 1);
	assert_int_equal(p.active, 1);
	leg[0] = leg[1] = -1;
	assert_int_equal(ctl_legpick_step(&p, leg, tg, dt, win, hy), -1);
}

static void
test_velocity(void **state)
{
	struct gp_config c;
	struct ctl_vel v;
	float p[3] = {0, 0, 0};

	(void)state;
	cfg_waist(&c);
	c.still_time = 0.1;
	ctl_vel_reset(&v);
	ctl_vel_update(&v, &c, p, 0.0, 1, 0.0);
	p[2] = 0.01f;
	ctl_vel_update(&v, &c, p, 0.05, 1, 0.05);
	assert_float_equal(v.v[2], 0.2f, 1e-4);
	/* the same sample again: velocity held while fresh */
	ctl_vel_update(&v, &c, p, 0.05, 1, 0.08);
	assert_float_equal(v.v[2], 0.2f, 1e-4);
	/* stale: still */
	ctl_vel_update(&v, &c, p, 0.05, 1, 0.2);
	assert_float_equal(v.v[2], 0.0f, 1e-6);
	/* lost: forgets */
	ctl_vel_update(&v, &c, p, 0.3, 0, 0.3);
	assert_int_equal(v.have, 0);
}

static void
test_pair(void **state)
{
	struct ctl_pair pr;
	float a[3] = {0.2f, 0, 0}, b[3] = {0, 0.2f, 0}, z[3] = {0};

	(void)state;
	ctl_pair_measure(a, b, &pr);
	assert_float_equal(pr.angle, 3.14159265f / 2, 1e-4);
	assert_float_equal(pr.speed[1], 0.2f, 1e-6);
	ctl_pair_measure(a, z, &pr);
	assert_float_equal(pr.angle, 3.14159265f, 1e-4);
	ctl_pair_measure(a, a, &pr);
	assert_true(pr.angle < 1e-3f);
}

static void
test_waist_engage_release(void **state)
{
	struct gp_config c;
	struct ctl_waistdet w;
	struct ctl_pair together = {{0.3f, 0.3f}, 0.1f};
	struct ctl_pair wide = {{0.3f, 0.3f}, 1.0f};  /* 57 deg: neither engage nor release */
	struct ctl_pair slow = {{0.05f, 0.3f}, 0.1f};
	struct ctl_pair still = {{0.0f, 0.0f}, 3.14159265f};
	struct ctl_pair apart = {{0.3f, 0.3f}, 2.0f};
	struct ctl_pair alone = {{0.3f, 0.0f}, 3.14159265f};
	float dt = 1.0f / 60;
	int ev = WAIST_NONE, n = 0;

	(void)state;
	cfg_waist(&c);
	ctl_waistdet_reset(&w);
	/* too slow, too wide: no engage however long */
	for (int i = 0; i < 60; i++) {
		assert_int_equal(ctl_waistdet_step(&w, &c, &slow, 1, dt), WAIST_NONE);
		assert_int_equal(ctl_waistdet_step(&w, &c, &wide, 1, dt), WAIST_NONE);
	}
	/* interrupted run does not accumulate */
	for (int i = 0; i < 4; i++)
		ctl_waistdet_step(&w, &c, &together, 1, dt);
	ctl_waistdet_step(&w, &c, &still, 1, dt);
	assert_float_equal(w.engage_timer, 0.0f, 1e-9);
	while (ev == WAIST_NONE && n < 100) {
		ev = ctl_waistdet_step(&w, &c, &together, 1, dt);
		n++;
	}
	assert_int_equal(ev, WAIST_ENGAGE);
	assert_int_equal(n, 6); /* 0.10 s at 60 Hz */
	/* two still hands never release */
	for (int i = 0; i < 600; i++)
		assert_int_equal(ctl_waistdet_step(&w, &c, &still, 1, dt), WAIST_NONE);
	/* a lost glove neither releases */
	for (int i = 0; i < 60; i++)
		assert_int_equal(ctl_waistdet_step(&w, &c, &apart, 0, dt), WAIST_NONE);
	/* apart releases after release_hold */
	for (n = 0, ev = WAIST_NONE; ev == WAIST_NONE && n < 100; n++)
		ev = ctl_waistdet_step(&w, &c, &apart, 1, dt);
	assert_int_equal(ev, WAIST_RELEASE);
	assert_int_equal(n, 9);
	/* one hand moving alone releases too */
	w.engaged = 1;
	for (n = 0, ev = WAIST_NONE; ev == WAIST_NONE && n < 100; n++)
		ev = ctl_waistdet_step(&w, &c, &alone, 1, dt);
	assert_int_equal(ev, WAIST_RELEASE);
	assert_int_equal(w.release_why, 2);
}

/* waist.release_still_speed = 0: "alone" can never hold, "apart" needs two moving
 * hands, so two resting hands (angle pi) still do not release; a glove that brings no
 * new sample for glove.still_time counts as still. */
static void
test_release_still_zero(void **state)
{
	struct gp_config c;
	struct ctl_waistdet w;
	struct ctl_pair still = {{0.0f, 0.0f}, 3.14159265f};
	struct ctl_pair alone = {{0.3f, 0.0f}, 3.14159265f};
	struct ctl_pair apart = {{0.3f, 0.01f}, 2.0f};
	struct ctl_vel v;
	float p[3] = {0, 0, 0};

	(void)state;
	cfg_waist(&c);
	c.release_still_speed = 0.0f;
	ctl_waistdet_reset(&w);
	w.engaged = 1;
	for (int i = 0; i < 120; i++) {
		assert_int_equal(ctl_waistdet_step(&w, &c, &still, 1, 1.0f / 60), WAIST_NONE);
		assert_int_equal(ctl_waistdet_step(&w, &c, &alone, 1, 1.0f / 60), WAIST_NONE);
	}
	assert_int_equal(ctl_waist_apart(&c, &apart), 1);
	c.still_time = 0.5;
	ctl_vel_reset(&v);
	ctl_vel_update(&v, &c, p, 0.0, 1, 0.0);
	p[0] = 0.01f;
	ctl_vel_update(&v, &c, p, 0.05, 1, 0.05);
	ctl_vel_update(&v, &c, p, 0.05, 1, 0.5);
	assert_float_equal(v.v[0], 0.2f, 1e-4);
	ctl_vel_update(&v, &c, p, 0.05, 1, 0.6);
	assert_float_equal(v.v[0], 0.0f, 0.0f);
}

/* Tremor in [-a, a] from a fixed LCG: a P5 position jitters by a few millimetres. */
static float
tremor(uint32_t *seed, float a)
{
	*seed = *seed * 1664525u + 1013904223u;
	return a * ((float)(*seed >> 8) / 8388608.0f - 1.0f);
}

/* Two hands at 60 Hz with tremor `a` metres: at rest until `onset`, then hand h moves
 * along dir[h] at `speed` m/s.  Runs the velocity estimate, the pair measure and the
 * waist detector with the default configuration from `t_end - dur` (engaged = start
 * engaged) to t_end; returns the time of the first engage or release event, or -1. */
static double
tremor_run(uint32_t seed, float a, float speed, const float dir[2][3], double onset,
    double dur, int engaged, int *event)
{
	struct gp_config c;
	struct ctl_vel v[2];
	struct ctl_waistdet w;
	struct ctl_pair pr;

	config_defaults(&c);
	ctl_vel_reset(&v[0]);
	ctl_vel_reset(&v[1]);
	ctl_waistdet_reset(&w);
	w.engaged = engaged;
	for (long k = 0; k <= (long)(dur * 60.0 + 0.5); k++) {
		double t = k / 60.0, d = t > onset ? (t - onset) * speed : 0.0;

		for (int h = 0; h < 2; h++) {
			float p[3];

			for (int i = 0; i < 3; i++)
				p[i] = (float)(dir[h][i] * d) + tremor(&seed, a);
			ctl_vel_update(&v[h], &c, p, t, 1, t);
		}
		ctl_pair_measure(v[0].v, v[1].v, &pr);
		*event = ctl_waistdet_step(&w, &c, &pr, 1, 1.0f / 60);
		if (*event != WAIST_NONE)
			return t;
	}
	return -1.0;
}

/* Both hands pushed forward together at 0.3 m/s with +-3 mm tremor (and at 0.19 m/s with
 * +-2 mm, the long trace's gesture) engage waist control every time, within 0.3 s, and
 * never while they rest.  With raw frame differences the tremor alone moves a resting
 * hand at ~0.15 m/s and turns a moving hand's velocity by ~40 degrees, so the hands
 * rarely stay within 30 degrees for the 0.1 s engage time. */
static void
test_tremor_engage(void **state)
{
	static const float fwd[2][3] = {{0, 0, 1}, {0, 0, 1}};
	int ev;

	(void)state;
	for (uint32_t s = 1; s <= 40; s++) {
		double t = tremor_run(s * 7919u, 0.003f, 0.3f, fwd, 1.0, 2.0, 0, &ev);

		assert_int_equal(ev, WAIST_ENGAGE);
		assert_true(t > 1.0 && t <= 1.3);
		t = tremor_run(s * 104729u, 0.002f, 0.19f, fwd, 1.0, 2.0, 0, &ev);
		assert_int_equal(ev, WAIST_ENGAGE);
		assert_true(t > 1.0 && t <= 1.3);
	}
}

/* Engaged, two hands held still with +-3 mm tremor do not release (docs/design.md 4.2);
 * one hand moving away alone at 0.3 m/s releases within 0.5 s. */
static void
test_tremor_still_holds(void **state)
{
	static const float alone[2][3] = {{0, 0, 0}, {1, 0, 0}};
	static const float none[2][3] = {{0, 0, 0}, {0, 0, 0}};
	int ev;

	(void)state;
	for (uint32_t s = 1; s <= 20; s++) {
		double t = tremor_run(s * 31337u, 0.003f, 0.0f, none, 0.0, 10.0, 1, &ev);

		assert_int_equal(ev, WAIST_NONE);
		assert_true(t < 0.0);
		t = tremor_run(s * 7727u, 0.003f, 0.3f, alone, 1.0, 2.0, 1, &ev);
		assert_int_equal(ev, WAIST_RELEASE);
		assert_true(t > 1.0 && t <= 1.5);
	}
}

/* Noiseless samples measure no tremor: the velocity is the difference of the last two
 * samples from the first moving one on, as without the fit. */
static void
test_velocity_clean(void **state)
{
	struct gp_config c;
	struct ctl_vel v;

	(void)state;
	config_defaults(&c);
	ctl_vel_reset(&v);
	for (int k = 0; k < 40; k++) {
		float p[3] = {0.1f, 0.05f, k < 20 ? -0.65f : -0.65f + 0.005f * (float)(k - 19)};

		ctl_vel_update(&v, &c, p, k / 60.0, 1, k / 60.0);
		if (k >= 20) {
			assert_int_equal(v.span, 2);
			assert_float_equal(v.v[2], 0.3f, 1e-3);
		}
	}
	assert_float_equal(v.noise, 0.0f, 1e-6);
}

static void
motion_row(struct cfg_motion *m, const char *name, int axis, int op, float v, int cyclic)
{
	memset(m, 0, sizeof(*m));
	strcpy(m->name, name);
	m->axis = axis;
	m->op = op;
	m->value = v;
	m->cancel = 0.3f;
	m->cyclic = cyclic;
}

static void
test_trigger_rearm(void **state)
{
	struct gp_config c;
	int armed[CFG_MAX_MOTIONS];
	float w[3] = {0, 0.7f, 0};

	(void)state;
	memset(&c, 0, sizeof(c));
	motion_row(&c.motion[0], "step_right", 0, CFG_OP_GT, 0.3f, 0);
	motion_row(&c.motion[1], "walk", 2, CFG_OP_GT, 0.3f, 1);
	c.nmotions = 2;
	memset(armed, 0, sizeof(armed));
	/* not armed until seen inside */
	w[0] = 0.4f;
	assert_int_equal(ctl_motion_trigger(&c, armed, w, 1), -1);
	w[0] = 0.0f;
	assert_int_equal(ctl_motion_trigger(&c, armed, w, 1), -1);
	/* crossing while not allowed (position control) keeps it armed */
	w[0] = 0.35f;
	assert_int_equal(ctl_motion_trigger(&c, armed, w, 0), -1);
	assert_int_equal(ctl_motion_trigger(&c, armed, w, 1), 0);
	/* held beyond: no repeat */
	assert_int_equal(ctl_motion_trigger(&c, armed, w, 1), -1);
	w[0] = 0.29f;
	assert_int_equal(ctl_motion_trigger(&c, armed, w, 1), -1);
	/* both conditions: the larger margin wins */
	w[0] = 0.32f;
	w[2] = 0.45f;
	assert_int_equal(ctl_motion_trigger(&c, armed, w, 1), 1);
	assert_float_equal(ctl_motion_margin(&c.motion[1], w), 0.15f, 1e-5);
}

static void
test_play_cancel(void **state)
{
	struct cfg_motion m;
	struct ctl_play p;
	double dt = 1.0 / 60;
	int ev = 0, n;

	(void)state;
	motion_row(&m, "step_right", 0, CFG_OP_GT, 0.3f, 0);
	ctl_play_start(&p, 1.0);
	for (int i = 0; i < 10; i++)
		assert_int_equal(ctl_play_step(&p, &m, dt, 1, 0, 0.2), PLAY_EV_NONE);
	assert_true(ctl_play_cancel_left(&p, &m) > 0.1);
	assert_int_equal(ctl_play_step(&p, &m, dt, 0, 1, 0.2), PLAY_EV_CANCEL);
	assert_int_equal(p.dir, PLAY_BACKWARD);
	for (n = 0; (ev = ctl_play_step(&p, &m, dt, 0, 1, 0.2)) == PLAY_EV_NONE; n++)
		assert_true(p.time > 0.0);
	assert_int_equal(ev, PLAY_EV_CANCELLED);
	assert_int_equal(n, 9);
	assert_true(p.time == 0.0);
	/* after the window the clip plays to its end */
	ctl_play_start(&p, 1.0);
	for (int i = 0; i < 20; i++)
		ctl_play_step(&p, &m, dt, 1, 0, 0.2);
	assert_true(ctl_play_cancel_left(&p, &m) == 0.0);
	for (n = 0; (ev = ctl_play_step(&p, &m, dt, 0, 1, 0.2)) == PLAY_EV_NONE; n++)
		assert_int_equal(p.dir, PLAY_FORWARD);
	assert_int_equal(ev, PLAY_EV_DONE);
}

static void
test_play_cyclic(void **state)
{
	struct cfg_motion m;
	struct ctl_play p;
	double dt = 0.05;
	int wraps = 0, ev;

	(void)state;
	motion_row(&m, "walk", 2, CFG_OP_GT, 0.3f, 1);
	ctl_play_start(&p, 1.0);
	for (int i = 0; i < 58; i++) {
		ev = ctl_play_step(&p, &m, dt, 1, 0, 0.2);
		wraps += ev == PLAY_EV_WRAP;
		assert_int_not_equal(ev, PLAY_EV_DONE);
		assert_true(p.time >= 0.0 && p.time < 1.0);
	}
	assert_int_equal(wraps, 2);
	assert_int_equal(p.cycle, 2);
	/* the cancellation window applies to the first cycle only */
	assert_true(ctl_play_cancel_left(&p, &m) == 0.0);
	/* condition released: this cycle is the last */
	for (ev = 0; ev != PLAY_EV_DONE && ev != PLAY_EV_WRAP;)
		ev = ctl_play_step(&p, &m, dt, 0, 0, 0.2);
	assert_int_equal(ev, PLAY_EV_DONE);
}

/* The fast velocity fit (one pass, binary-searched median) against its plain reference,
 * bit for bit in every field, over random hands: tremor of several sizes (ties among the
 * residuals included), repeated timestamps, gaps past the window, lost tracking, and a
 * few non-finite positions and times, after which the fast one must follow the
 * reference's way (any NaN then equals any NaN). */
/* any NaN equals any NaN: which one comes out depends on how a compiler orders
 * commutative operands */
static void
assert_floats_same(const float *a, const float *b, size_t n)
{
	for (size_t i = 0; i < n; i++)
		if (!(isnan(a[i]) && isnan(b[i])))
			assert_memory_equal(&a[i], &b[i], sizeof(float));
}

static void
assert_vel_same(const struct ctl_vel *a, const struct ctl_vel *b)
{
	assert_int_equal(a->have, b->have);
	assert_int_equal(a->head, b->head);
	assert_memory_equal(a->t, b->t, sizeof(a->t));
	assert_memory_equal(a->pos, b->pos, sizeof(a->pos));
	assert_int_equal(a->nres, b->nres);
	assert_int_equal(a->res_head, b->res_head);
	assert_int_equal(a->res_nan, b->res_nan);
	assert_floats_same(a->res, b->res, CTL_VEL_RES);
	assert_floats_same(a->res_sorted, b->res_sorted, CTL_VEL_RES);
	assert_memory_equal(&a->t_new, &b->t_new, sizeof(a->t_new));
	assert_floats_same(&a->noise, &b->noise, 1);
	assert_int_equal(a->span, b->span);
	assert_floats_same(a->v, b->v, 3);
}

static void
test_vel_fast_matches_reference(void **state)
{
	static const float amp[4] = {0.0f, 0.0005f, 0.003f, 0.02f};
	struct gp_config c;
	uint32_t seed = 99u;

	(void)state;
	memset(&c, 0, sizeof(c));
	c.still_time = 0.2f;
	c.velocity_window = 0.25f;
	c.velocity_noise = 0.05f;
	for (int run = 0; run < 400; run++) {
		struct ctl_vel a, b;
		double t = 0.0, now = 0.0;
		float tr = amp[run % 4], p[3];

		ctl_vel_reset(&a);
		ctl_vel_reset(&b);
		for (int f = 0; f < 600; f++) {
			float r = tremor(&seed, 1.0f);
			int tracked = !(r > 0.97f);

			now += 1.0 / 60.0;
			if (r > -0.9f)
				t += r < -0.8f ? 0.4 : 1.0 / 60.0; /* else a repeated timestamp */
			for (int k = 0; k < 3; k++) {
				p[k] = 0.3f * sinf((float)f * 0.05f * (float)(k + 1)) + tremor(&seed, tr);
				if (run % 8 == 7) /* coarse steps: many equal residuals */
					p[k] = roundf(p[k] * 100.0f) / 100.0f;
			}
			if (run % 50 == 49 && f == 300)
				p[1] = NAN;
			if (run % 50 == 24 && f == 200)
				p[2] = INFINITY;
			ctl_vel_update_ref(&a, &c, p, run % 100 == 99 && f == 400 ? INFINITY : t,
			    tracked, now);
			ctl_vel_update(&b, &c, p, run % 100 == 99 && f == 400 ? INFINITY : t,
			    tracked, now);
			assert_vel_same(&a, &b);
		}
	}
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_finger_hysteresis),
		cmocka_unit_test(test_latch_hold),
		cmocka_unit_test(test_latch_toggle),
		cmocka_unit_test(test_hand_leg),
		cmocka_unit_test(test_legpick),
		cmocka_unit_test(test_velocity),
		cmocka_unit_test(test_pair),
		cmocka_unit_test(test_waist_engage_release),
		cmocka_unit_test(test_release_still_zero),
		cmocka_unit_test(test_tremor_engage),
		cmocka_unit_test(test_tremor_still_holds),
		cmocka_unit_test(test_velocity_clean),
		cmocka_unit_test(test_trigger_rearm),
		cmocka_unit_test(test_play_cancel),
		cmocka_unit_test(test_play_cyclic),
		cmocka_unit_test(test_vel_fast_matches_reference),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
