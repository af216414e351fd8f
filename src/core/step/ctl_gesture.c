/* SPDX-License-Identifier: MIT */
/* ctl_gesture.c - motion rows a limb gesture triggers (glovepup.conf(5) "Gestures"): a
 * hand driving a limb moves along a body direction faster than the row's speed, and its
 * clip plays (a punch, a kick).  The speed is the hand velocity ctl_modes.c already
 * estimates for waist control; this file only reads it, a few compares per row a frame. */
#include "core/step/ctl_int.h"

/* The limbs hand h drives in its fingers' mode, as bits (1 << enum ctl_limb). */
static unsigned
drive_mask(const struct ctl_state *s, int h)
{
	unsigned d = 0;
	int leg;

	if (!s->tracked[h])
		return 0;
	if (s->mode[h] == HAND_ARM || s->mode[h] == HAND_SYNC)
		d |= 1u << (LIMB_LEFT_ARM + h);
	if ((leg = ctl_hand_leg(h, s->mode[h])) >= 0)
		d |= 1u << (LIMB_LEFT_LEG + leg);
	return d;
}

/* Both hands may drive one leg (leg mode and the other's sync): the faster counts.  A
 * hand driving the opposite leg has its sideways motion mirrored, as the foot's target
 * has. */
static float
row_speed(const struct ctl_state *s, const struct cfg_motion *row, const unsigned drive[2])
{
	float best = 0.0f;
	int any = 0;

	if (row->axis < 0 || row->axis > 2 || row->limb < 0 || row->limb >= LIMB_COUNT)
		return -1.0f;
	for (int h = 0; h < 2; h++) {
		float v;

		if (!(drive[h] >> row->limb & 1u))
			continue;
		v = s->vel[h].v[row->axis] * (float)row->sign;
		if (row->axis == 0 && row->limb >= LIMB_LEFT_LEG && row->limb - LIMB_LEFT_LEG != h)
			v = -v;
		if (!any || v > best)
			best = v;
		any = 1;
	}
	return any ? best : -1.0f;
}

float
ctl_gesture_speed(const struct ctl_state *s, const struct cfg_motion *row)
{
	const unsigned drive[2] = { drive_mask(s, 0), drive_mask(s, 1) };

	return row_speed(s, row, drive);
}

int
ctl_gesture_step(const struct ctl_model *m, struct ctl_state *s, float dt, int allowed)
{
	const struct gp_config *c = &m->cfg;
	unsigned drive[2] = { 0, 0 };
	float best_margin = 0.0f;
	int best = -1, have_drive = 0;

	/* Both hands moving together is the waist's gesture, not a limb's. */
	allowed = allowed && !s->together;
	for (int i = 0; i < c->nmotions && i < CFG_MAX_MOTIONS; i++) {
		const struct cfg_motion *row = &c->motion[i];
		float v, mg;

		if (!row->gesture)
			continue;
		/* when no row may fire (a clip plays), only a spent row needs its speed, to
		 * re-arm: the per-frame cost during clips stays a compare a row */
		if (!allowed) {
			s->gest.held[i] = 0.0f;
			if (s->armed[i])
				continue;
		}
		if (!have_drive) {
			drive[0] = drive_mask(s, 0);
			drive[1] = drive_mask(s, 1);
			have_drive = 1;
		}
		v = row_speed(s, row, drive);
		mg = v - row->value;
		/* re-armed once the hand has slowed to half the trigger speed: one thrust
		 * plays one clip */
		if (v < 0.5f * row->value)
			s->armed[i] = 1;
		if (!(mg > 0.0f) || !allowed || !s->armed[i]) {
			s->gest.held[i] = 0.0f;
			continue;
		}
		s->gest.held[i] += dt;
		if (s->gest.held[i] + 1e-4f >= c->gesture_time && (best < 0 || mg > best_margin)) {
			best = i;
			best_margin = mg;
		}
	}
	if (best < 0)
		return -1;
	s->gest.speed = best_margin + c->motion[best].value;
	/* every row this thrust satisfies is spent (sync drives an arm and a leg) */
	for (int i = 0; i < c->nmotions && i < CFG_MAX_MOTIONS; i++)
		if (c->motion[i].gesture && s->gest.held[i] > 0.0f) {
			s->armed[i] = 0;
			s->gest.held[i] = 0.0f;
		}
	return best;
}
