/* SPDX-License-Identifier: MIT */
/* figure.h - the stick figure: bones, shadow, ground grid and head of a posed skeleton,
 * rasterised onto a canvas through a projection.  No curses. */
#ifndef GP_TUI_FIGURE_H
#define GP_TUI_FIGURE_H

#include <cglm/cglm.h>

#include "core/model/skel.h"
#include "tui/canvas.h"
#include "tui/proj.h"

#define FIGURE_MAX_NODES 1024

struct figure {
	int n;
	int parent[FIGURE_MAX_NODES];
	unsigned char ink[FIGURE_MAX_NODES];     /* INK_LEFT, INK_RIGHT or INK_BODY */
	unsigned char finger[FIGURE_MAX_NODES];  /* a finger bone (child of a *Hand* joint) */
	int head;       /* the Head joint, or -1 */
	int head_tip;   /* its first child (End Site), or -1 */
};

/* Classify the skeleton's nodes once (by joint names: Left*, Right*, *Hand<Finger>*). */
void figure_prepare(struct figure *f, const struct skel *s);

/* Draw ground grid (around focus, snapped to 1 m so it scrolls under a walking
 * character), shadow (bones flattened to y = 0), then the bones; finger bones only when
 * fingers is set.  wpos: world positions of the skeleton's nodes (control frame). */
void figure_draw(struct canvas *c, const struct proj *p, const struct figure *f,
    const vec3 *wpos, int fingers, const float focus[3]);

/* Whether the projection is big enough for fingers to be visible (>= 4 dots long). */
int figure_fingers_fit(const struct proj *p);

#endif
