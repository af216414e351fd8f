/* virtual.c - the keyboard/mouse glove (see virtual.h).  State is two hands, each with a
 * target and a current position; poll() advances the current positions toward the targets
 * with a speed limit and emits one sample per hand per 1/60 s of the caller's clock. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "input/virtual.h"

struct vhand {
	float pos[3], target[3];
	float bend[FINGER_COUNT], bend_target[FINGER_COUNT];
	unsigned buttons;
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
	if (len <= VIRTUAL_SPEED * dt)
		memcpy(h->pos, h->target, sizeof h->pos);
	else
		for (int k = 0; k < 3; k++)
			h->pos[k] += d[k] / len * VIRTUAL_SPEED * dt;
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
		memcpy(s.bend, v->hand[i].bend, sizeof s.bend);
		s.buttons = v->hand[i].buttons;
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
	memset(h->bend, 0, sizeof h->bend);
	memset(h->bend_target, 0, sizeof h->bend_target);
	h->buttons = 0;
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

void
virtual_nudge(struct virtual_glove *v, int axis, float d)
{
	if (axis < 0 || axis > 2)
		return;
	for (int i = 0; i < 2; i++) {
		struct vhand *h = &v->hand[i];
		float lim = 1.5f * h->half[axis];

		if (!selected(v, i))
			continue;
		h->target[axis] += d;
		if (h->target[axis] > h->centre[axis] + lim)
			h->target[axis] = h->centre[axis] + lim;
		if (h->target[axis] < h->centre[axis] - lim)
			h->target[axis] = h->centre[axis] - lim;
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
virtual_buttons(struct virtual_glove *v, unsigned buttons)
{
	for (int i = 0; i < 2; i++)
		if (selected(v, i))
			v->hand[i].buttons = buttons;
}

void
virtual_centre(struct virtual_glove *v)
{
	hand_centre(&v->hand[0]);
	hand_centre(&v->hand[1]);
}
