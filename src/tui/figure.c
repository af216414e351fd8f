/* SPDX-License-Identifier: MIT */
/* figure.c - rasterise the character (see figure.h).  Drawing order gives precedence:
 * ground, then shadow, then body, so the figure stays readable where they overlap. */
#include <math.h>
#include <string.h>

#include "tui/figure.h"

#define GRID_STEP 1.0f
#define GRID_HALF 2     /* grid lines each side of the focus */
#define HEAD_RADIUS 0.09f

static int
is_finger_name(const char *name)
{
	static const char *const fingers[] = { "Thumb", "Index", "Middle", "Ring", "Pinky" };
	const char *h = strstr(name, "Hand");

	if (h == NULL)
		return 0;
	for (size_t i = 0; i < sizeof fingers / sizeof fingers[0]; i++)
		if (strstr(h, fingers[i]) != NULL)
			return 1;
	return 0;
}

void
figure_prepare(struct figure *f, const struct skel *s)
{
	f->n = s->n < FIGURE_MAX_NODES ? s->n : FIGURE_MAX_NODES;
	f->head = f->head_tip = -1;
	for (int i = 0; i < f->n; i++) {
		const char *nm = s->name[i];

		f->parent[i] = s->parent[i];
		f->ink[i] = strncmp(nm, "Left", 4) == 0 ? INK_LEFT :
		    strncmp(nm, "Right", 5) == 0 ? INK_RIGHT : INK_BODY;
		f->finger[i] = (unsigned char)is_finger_name(nm);
		if (f->head < 0 && strcmp(nm, "Head") == 0)
			f->head = i;
		else if (f->head >= 0 && f->head_tip < 0 && s->parent[i] == f->head)
			f->head_tip = i;
	}
}

int
figure_fingers_fit(const struct proj *p)
{
	/* a finger is about 8 cm long; below 4 dots it is a smudge that costs terminal bytes */
	return p->ys * 0.08f >= 4.0f;
}

static void
seg(struct canvas *c, const struct proj *p, const float *a, const float *b, int ink)
{
	int x0, y0, x1, y1;

	proj_point(p, a, &x0, &y0);
	proj_point(p, b, &x1, &y1);
	canvas_line(c, x0, y0, x1, y1, ink);
}

/* The shadow: bones flattened onto the floor, drawn SHADOW_DROP dots lower, as if lit from
 * a little in front.  Seen level (the default view) the floor is a line and the shadow a
 * dark band under the feet on it, as wide as the figure's footprint. */
#define SHADOW_DROP 2

static void
shadow_seg(struct canvas *c, const struct proj *p, const float *a, const float *b)
{
	int x0, y0, x1, y1;

	proj_point(p, a, &x0, &y0);
	proj_point(p, b, &x1, &y1);
	canvas_line(c, x0, y0 + SHADOW_DROP, x1, y1 + SHADOW_DROP, INK_SHADOW);
}

static void
draw_grid(struct canvas *c, const struct proj *p, const float focus[3])
{
	float gx = floorf(focus[0] / GRID_STEP) * GRID_STEP;
	float gz = floorf(focus[2] / GRID_STEP) * GRID_STEP;
	float ext = GRID_STEP * GRID_HALF;

	for (int i = -GRID_HALF; i <= GRID_HALF; i++) {
		float a[3] = { gx + (float)i * GRID_STEP, 0.0f, gz - ext };
		float b[3] = { a[0], 0.0f, gz + ext };
		float d[3] = { gx - ext, 0.0f, gz + (float)i * GRID_STEP };
		float e[3] = { gx + ext, 0.0f, d[2] };

		seg(c, p, a, b, INK_GROUND);
		seg(c, p, d, e, INK_GROUND);
	}
}

static void
draw_head(struct canvas *c, const struct proj *p, const struct figure *f, const vec3 *wpos)
{
	float ctr[3], prev[3], cur[3];

	if (f->head < 0 || f->head_tip < 0)
		return;
	for (int k = 0; k < 3; k++)
		ctr[k] = 0.5f * (wpos[f->head][k] + wpos[f->head_tip][k]);
	if (c->mode == CANVAS_ASCII && p->ys * HEAD_RADIUS < 1.5f) {
		/* a ring under three rows tall is a tangle of slashes in ASCII: one O reads
		 * as a head */
		int x, y;

		proj_point(p, ctr, &x, &y);
		canvas_dot(c, x, y, INK_BODY, 'O');
		return;
	}
	/* a ring in the screen plane: right axis (cos a, 0, -sin a), up axis
	 * (sin a sin b, cos b, cos a sin b) for yaw a and pitch b (see proj.c) */
	for (int i = 0; i <= 8; i++) {
		float a = (float)i * 0.785398163f;
		float ru = HEAD_RADIUS * cosf(a), rv = HEAD_RADIUS * sinf(a);

		cur[0] = ctr[0] + ru * p->cy + rv * p->sp * p->sy;
		cur[1] = ctr[1] + rv * p->cp;
		cur[2] = ctr[2] - ru * p->sy + rv * p->sp * p->cy;
		if (i > 0)
			seg(c, p, prev, cur, INK_BODY);
		memcpy(prev, cur, sizeof prev);
	}
}

static void
draw_shadow(struct canvas *c, const struct proj *p, const struct figure *f,
    const vec3 *wpos, int fingers)
{
	/* Seen level, the floor is a line: the shadow is the footprint's extent on it, one
	 * segment instead of one per bone. */
	if (fabsf(p->sp) < 0.02f) {
		float lo[3] = { 0 };
		int xl = 1 << 30, xh = -(1 << 30), y = 0, x;

		for (int i = 0; i < f->n; i++) {
			lo[0] = wpos[i][0], lo[2] = wpos[i][2];
			proj_point(p, lo, &x, &y);
			xl = x < xl ? x : xl;
			xh = x > xh ? x : xh;
		}
		if (xl <= xh)
			canvas_line(c, xl, y + SHADOW_DROP, xh, y + SHADOW_DROP, INK_SHADOW);
		return;
	}
	for (int i = 0; i < f->n; i++) {
		int pa = f->parent[i];

		if (pa < 0 || (f->finger[i] && !fingers))
			continue;
		float a[3] = { wpos[pa][0], 0.0f, wpos[pa][2] };
		float b[3] = { wpos[i][0], 0.0f, wpos[i][2] };

		shadow_seg(c, p, a, b);
	}
}

void
figure_draw(struct canvas *c, const struct proj *p, const struct figure *f,
    const vec3 *wpos, int fingers, const float focus[3])
{
	draw_grid(c, p, focus);
	draw_shadow(c, p, f, wpos, fingers);
	for (int i = 0; i < f->n; i++) {
		int pa = f->parent[i];

		if (pa < 0 || (f->finger[i] && !fingers) || i == f->head_tip)
			continue;
		seg(c, p, wpos[pa], wpos[i], f->ink[i]);
	}
	draw_head(c, p, f, wpos);
}
