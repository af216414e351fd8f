/* SPDX-License-Identifier: MIT */
/* proj.c - views and orbit (see proj.h).
 * Screen axes for yaw a and pitch b: u = x cos a - z sin a (right), depth d = x sin a +
 * z cos a, v = y cos b + d sin b (up).  a = 0 looks from behind the character (its right
 * is screen right), 180 deg from the front, -90 deg from its right side (it faces screen
 * right); b = 90 deg looks down from above with the character's forward pointing up. */
#include <math.h>

#include "tui/proj.h"

static const char *const view_names[VIEW_COUNT] = { "back", "front", "side", "top" };
static const float base_yaw[VIEW_COUNT] = { 0.0f, 3.14159265f, -1.57079633f, 0.0f };
static const float base_pitch[VIEW_COUNT] = { 0.0f, 0.0f, 0.0f, 1.57079633f };

const char *
proj_view_name(int view)
{
	return view >= 0 && view < VIEW_COUNT ? view_names[view] : "?";
}

/* Round to a dot; NaN and absurd values (a degenerate pose) land far off the canvas,
 * where the canvas ignores them, instead of being undefined behaviour in the cast. */
static int
to_dot(float f)
{
	if (!(f > -8192.0f))
		return -8192;
	if (f > 8192.0f)
		return 8192;
	return (int)lrintf(f);
}

static void
screen_uv(const struct proj *p, const float w[3], float *u, float *v)
{
	float d = w[0] * p->sy + w[2] * p->cy;

	*u = w[0] * p->cy - w[2] * p->sy;
	*v = w[1] * p->cp + d * p->sp;
}

void
proj_setup(struct proj *p, int view, float yaw, float pitch, int dw, int dh,
    float dot_aspect, const float focus[3], float span)
{
	const float half_pi = 1.57079633f;
	float s, ground[3];

	if (view < 0 || view >= VIEW_COUNT)
		view = VIEW_BACK;
	p->view = view;
	p->yaw = base_yaw[view] + yaw;
	p->pitch = base_pitch[view] + pitch;
	if (p->pitch > half_pi)
		p->pitch = half_pi;
	if (p->pitch < -half_pi)
		p->pitch = -half_pi;
	p->cy = cosf(p->yaw), p->sy = sinf(p->yaw);
	p->cp = cosf(p->pitch), p->sp = sinf(p->pitch);
	if (dw <= 0 || dh <= 0 || !(span > 0.0f) || !(dot_aspect > 0.0f)) {
		p->xs = p->ys = p->ox = p->oy = p->fu = p->fv = 0.0f;
		return;
	}
	/* Fit span metres into the height (and the width, for the top view and orbits). */
	s = (float)dh / span;
	if ((float)dw / (span * dot_aspect) < s)
		s = (float)dw / (span * dot_aspect);
	p->ys = s;
	p->xs = s * dot_aspect;
	/* Centre on the focus horizontally; vertically put the focus's ground point (y = 0)
	 * near the bottom, unless looking from above, where the focus is centred. */
	ground[0] = focus[0], ground[1] = 0.0f, ground[2] = focus[2];
	screen_uv(p, ground, &p->fu, &p->fv);
	p->ox = (float)dw / 2.0f;
	p->oy = (float)dh - 1.0f - 0.15f * (float)dh * p->cp;
	p->oy -= (float)dh * 0.42f * fabsf(p->sp);
}

void
proj_point(const struct proj *p, const float w[3], int *x, int *y)
{
	float u, v;

	screen_uv(p, w, &u, &v);
	*x = to_dot(p->ox + (u - p->fu) * p->xs);
	*y = to_dot(p->oy - (v - p->fv) * p->ys);
}
