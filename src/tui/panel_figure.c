/* SPDX-License-Identifier: MIT */
/* panel_figure.c - the stick-figure panel: projection set-up each frame from the view and
 * orbit, the figure rasterised from the const pose, and the view/orbit keys. */
#include <math.h>
#include <string.h>

#include "tui/tui_curses.h"

#define ORBIT_STEP 0.2617994f   /* 15 degrees */
#define FIGURE_SPAN 2.3f        /* metres of height shown: 1.7 m character, jump headroom */
#define CAMERA_SLACK 0.6f       /* metres the pelvis may wander before the camera follows */

void
figure_panel_draw(struct tui *T)
{
	const struct tui_rect *r = &T->L.fig;
	float focus[3];
	int fingers;

	/* Follow the pelvis over the ground so a walking character stays in view: the camera
	 * stays put while the pelvis is within CAMERA_SLACK of it (a step to the side shows
	 * as a step) and beyond that trails it at that distance, smoothly, frame by frame. */
	for (int k = 0; k < 2; k++) {
		float p = T->view_s.root[k * 2];

		if (!isfinite(T->cam[k]) || !isfinite(p))
			T->cam[k] = isfinite(p) ? p : 0.0f;
		else if (p - T->cam[k] > CAMERA_SLACK)
			T->cam[k] = p - CAMERA_SLACK;
		else if (p - T->cam[k] < -CAMERA_SLACK)
			T->cam[k] = p + CAMERA_SLACK;
	}
	focus[0] = T->cam[0];
	focus[1] = 0.0f;
	focus[2] = T->cam[1];
	if (T->cv.cols != r->w || T->cv.rows != r->h)
		canvas_init(&T->cv, T->cv.mode, r->w, r->h);
	proj_setup(&T->pj, T->view, T->yaw, T->pitch, T->cv.dw, T->cv.dh,
	    T->cv.mode == CANVAS_BRAILLE ? 1.0f : 2.0f, focus, FIGURE_SPAN);
	fingers = figure_fingers_fit(&T->pj);
	if (T->pose.n > 0)
		figure_draw(&T->cv, &T->pj, &T->fig, (const vec3 *)T->pose.wpos, fingers, focus);
	tui_text(T, r->y, r->x, 20, ST_TITLE, "%s view%s", proj_view_name(T->view),
	    T->yaw != 0.0f || T->pitch != TUI_ELEVATION ? " (orbited)" : "");
}

int
figure_panel_key(struct tui *T, int ch)
{
	switch (ch) {
	case 'v':
		T->view = (T->view + 1) % VIEW_COUNT;
		break;
	case 'V':
		T->view = (T->view + VIEW_COUNT - 1) % VIEW_COUNT;
		break;
	case '[':
		T->yaw -= ORBIT_STEP;
		break;
	case ']':
		T->yaw += ORBIT_STEP;
		break;
	case '{':
		T->pitch -= ORBIT_STEP;
		break;
	case '}':
		T->pitch += ORBIT_STEP;
		break;
	case 'o':
		T->yaw = 0.0f;
		T->pitch = TUI_ELEVATION;
		break;
	default:
		return 0;
	}
	if (T->pitch > 1.5707964f)
		T->pitch = 1.5707964f;
	if (T->pitch < -1.5707964f)
		T->pitch = -1.5707964f;
	return TUI_KEY_HANDLED;
}
