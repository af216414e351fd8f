/* SPDX-License-Identifier: MIT */
/* virtual.c - the keyboard/mouse glove (see virtual.h).  State is two hands, each with a
 * target and a current position; poll() advances the current positions toward the targets
 * with a speed limit and emits one sample per hand per 1/60 s of the caller's clock. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "input/virtual.h"

struct vhand {
	float pos[3], target[3];
	float speed;             /* m/s toward target: VIRTUAL_SPEED, or a thrust's */
	float back[3];           /* during a thrust, where the hand returns to */
	int thrusting;
	float ypr[3], ypr_target[3];
	float bend[FINGER_COUNT], bend_target[FINGER_COUNT];
	float centre[3], half[3];
};

struct virtual_glove {
	struct glove_source src;
	struct vhand hand[2];
	int sel;
	double last;     /* caller's clock at the last emission, < 0 before the first */
};

static float
approach(float cur, float target, float step)
{
	if (fabsf(target - cur) <= step)
		return target;
	return cur + (target > cur ? step : -step);
}

static void
advance(struct vhand *h, float dt)
{
	float d[3], len = 0.0f;

	for (int k = 0; k < 3; k++) {
		d[k] = h->target[k] - h->pos[k];
		len += d[k] * d[k];
	}
	len = sqrtf(len);
	/* speed-limited straight move, so the velocity direction is the key's direction */
	if (len <= h->speed * dt) {
		memcpy(h->pos, h->target, sizeof h->pos);
		if (h->thrusting) {
			/* out at thrust speed, back at the ordinary one: the return is no gesture */
			memcpy(h->target, h->back, sizeof h->target);
			h->speed = VIRTUAL_SPEED;
			h->thrusting = 0;
		}
	} else {
		for (int k = 0; k < 3; k++)
			h->pos[k] += d[k] / len * h->speed * dt;
	}
	for (int k = 0; k < 3; k++)
		h->ypr[k] = approach(h->ypr[k], h->ypr_target[k], VIRTUAL_TURN_SPEED * dt);
	for (int f = 0; f < FINGER_COUNT; f++)
		h->bend[f] = approach(h->bend[f], h->bend_target[f], VIRTUAL_BEND_SPEED * dt);
}

static int
vg_poll(struct glove_source *src, double now, glove_emit_fn emit, void *ctx)
{
	struct virtual_glove *v = src->impl;
	int n = 0;

	/* the tolerance keeps a caller stepping at exactly VIRTUAL_RATE from skipping frames */
	if (v->last >= 0.0 && now - v->last < 1.0 / VIRTUAL_RATE - 1e-6)
		return 0;
	float dt = v->last < 0.0 ? 0.0f : (float)(now - v->last);

	if (dt > 0.1f)
		dt = 0.1f;  /* after a pause (SIGTSTP), do not jump */
	v->last = now;
	for (int i = 0; i < 2; i++) {
		struct glove_sample s;

		advance(&v->hand[i], dt);
		memset(&s, 0, sizeof s);
		s.side = i;
		s.t = now;
		memcpy(s.pos, v->hand[i].pos, sizeof s.pos);
		memcpy(s.ypr, v->hand[i].ypr, sizeof s.ypr);
		memcpy(s.bend, v->hand[i].bend, sizeof s.bend);
		s.flags = GLOVE_TRACKED;
		emit(ctx, &s, NULL);
		n++;
	}
	return n;
}

static const char *
vg_status(struct glove_source *src, int side)
{
	struct virtual_glove *v = src->impl;

	if (v->sel == VIRTUAL_BOTH || v->sel == side)
		return "virtual, selected";
	return "virtual";
}

static void
vg_close(struct glove_source *src)
{
	(void)src;
}

static void
hand_centre(struct vhand *h)
{
	memcpy(h->pos, h->centre, sizeof h->pos);
	memcpy(h->target, h->centre, sizeof h->target);
	h->speed = VIRTUAL_SPEED;
	h->thrusting = 0;
	memset(h->ypr, 0, sizeof h->ypr);
	memset(h->ypr_target, 0, sizeof h->ypr_target);
	memset(h->bend, 0, sizeof h->bend);
	memset(h->bend_target, 0, sizeof h->bend_target);
}

struct virtual_glove *
virtual_new(const struct gp_config *cfg)
{
	struct virtual_glove *v = calloc(1, sizeof *v);

	if (v == NULL)
		return NULL;
	for (int i = 0; i < 2; i++) {
		for (int k = 0; k < 3; k++) {
			v->hand[i].centre[k] = 0.5f * (cfg->workspace[i].min[k] + cfg->workspace[i].max[k]);
			v->hand[i].half[k] = 0.5f * (cfg->workspace[i].max[k] - cfg->workspace[i].min[k]);
		}
		hand_centre(&v->hand[i]);
	}
	v->sel = VIRTUAL_LEFT;
	v->last = -1.0;
	v->src.kind = "virtual";
	v->src.impl = v;
	v->src.poll = vg_poll;
	v->src.status = vg_status;
	v->src.close = vg_close;
	return v;
}

void
virtual_free(struct virtual_glove *v)
{
	free(v);
}

struct glove_source *
virtual_source(struct virtual_glove *v)
{
	return &v->src;
}

int
virtual_selected(const struct virtual_glove *v)
{
	return v->sel;
}

void
virtual_select_next(struct virtual_glove *v)
{
	v->sel = (v->sel + 1) % 3;
}

static int
selected(const struct virtual_glove *v, int i)
{
	return v->sel == VIRTUAL_BOTH || v->sel == i;
}

/* Within 1.5 times the workspace box on that axis. */
static float
keep_near(const struct vhand *h, int axis, float x)
{
	float lim = 1.5f * h->half[axis];

	if (x > h->centre[axis] + lim)
		return h->centre[axis] + lim;
	if (x < h->centre[axis] - lim)
		return h->centre[axis] - lim;
	return x;
}

void
virtual_nudge(struct virtual_glove *v, int axis, float d)
{
	if (axis < 0 || axis > 2)
		return;
	for (int i = 0; i < 2; i++) {
		struct vhand *h = &v->hand[i];

		if (!selected(v, i))
			continue;
		if (h->thrusting) {
			/* a key during a thrust moves where the hand comes back to */
			h->back[axis] = keep_near(h, axis, h->back[axis] + d);
			continue;
		}
		h->target[axis] = keep_near(h, axis, h->target[axis] + d);
	}
}

void
virtual_thrust(struct virtual_glove *v)
{
	for (int i = 0; i < 2; i++) {
		struct vhand *h = &v->hand[i];

		if (!selected(v, i) || h->thrusting)
			continue;
		/* from where the hand is now, so a hand still on its way does not thrust from
		 * a point it has not reached; forward is +z */
		memcpy(h->back, h->target, sizeof h->back);
		memcpy(h->target, h->pos, sizeof h->target);
		h->target[2] += VIRTUAL_THRUST;
		h->speed = VIRTUAL_THRUST_SPEED;
		h->thrusting = 1;
	}
}

void
virtual_turn(struct virtual_glove *v, int axis, float d)
{
	static const float lim[3] = { 3.1415927f, 1.5707964f, 3.1415927f };

	if (axis < 0 || axis > 2)
		return;
	for (int i = 0; i < 2; i++) {
		float *a = &v->hand[i].ypr_target[axis];

		if (!selected(v, i))
			continue;
		*a += d;
		if (*a > lim[axis])
			*a = lim[axis];
		if (*a < -lim[axis])
			*a = -lim[axis];
	}
}

void
virtual_finger_toggle(struct virtual_glove *v, int finger)
{
	if (finger < 0 || finger >= FINGER_COUNT)
		return;
	for (int i = 0; i < 2; i++)
		if (selected(v, i))
			v->hand[i].bend_target[finger] =
			    v->hand[i].bend_target[finger] > 0.5f ? 0.0f : 1.0f;
}

void
virtual_centre(struct virtual_glove *v)
{
	hand_centre(&v->hand[0]);
	hand_centre(&v->hand[1]);
}
