/* SPDX-License-Identifier: MIT */
/* proj.h - orthographic projection of control-frame points (x right, y up, z forward,
 * metres) onto canvas dots, for the views back, front, side and top, orbited by a yaw and
 * a pitch.  Pure maths, no curses. */
#ifndef GP_TUI_PROJ_H
#define GP_TUI_PROJ_H

enum proj_view { VIEW_BACK, VIEW_FRONT, VIEW_SIDE, VIEW_TOP, VIEW_COUNT };

struct proj {
	int view;          /* enum proj_view */
	float yaw, pitch;  /* total camera angles, radians (the view's base plus the orbit) */
	float cy, sy, cp, sp;
	float xs, ys;      /* dots per metre, horizontally and vertically */
	float ox, oy;      /* dot position of the focus point */
	float fu, fv;      /* the focus point in screen units (metres) */
};

/* "back" "front" "side" "top" */
const char *proj_view_name(int view);

/* Set up a view of a dw x dh dot canvas whose dots are dot_aspect times as tall as wide
 * (1 for braille, 2 for ASCII cells).  The orbit (yaw, pitch, radians) is added to the
 * view's base angles; the total pitch is clamped to [-90, 90] degrees.  focus (metres) is
 * drawn at the horizontal centre and span metres of height fit the canvas, with the
 * ground low in the frame.  A zero-sized canvas gives a projection that maps everything
 * to dot (0, 0). */
void proj_setup(struct proj *p, int view, float yaw, float pitch, int dw, int dh,
    float dot_aspect, const float focus[3], float span);

/* Project a point to dots (x right, y down), rounded to the nearest dot. */
void proj_point(const struct proj *p, const float w[3], int *x, int *y);

#endif
