/* SPDX-License-Identifier: MIT */
/* virtual.h - the virtual glove: a glove_source for two hands moved by the keyboard and the
 * mouse, so anyone without gloves can puppeteer.  No curses here: the TUI maps keys to
 * these calls (key map in glovepup(1), KEY BINDINGS).
 *
 * Keys set a target; each hand moves toward its target at a bounded speed, so a key press
 * gives a short, smooth movement with a real velocity (what waist control detects) instead
 * of a jump.  Positions are raw user-frame metres, starting at each workspace's centre. */
#ifndef GP_VIRTUAL_H
#define GP_VIRTUAL_H

#include "core/format/config.h"
#include "input/source.h"

enum virtual_sel { VIRTUAL_LEFT, VIRTUAL_RIGHT, VIRTUAL_BOTH };

#define VIRTUAL_STEP 0.05f    /* metres per key press */
#define VIRTUAL_SPEED 0.5f    /* metres per second toward the target */
#define VIRTUAL_BEND_SPEED 5.0f /* bend units per second */
#define VIRTUAL_RATE 60.0     /* samples per second per hand */
/* A thrust: forward this far at this speed, then back at VIRTUAL_SPEED.  The default
 * gesture rows fire above 1.5 m/s held for motion.gesture_time (three 60 Hz frames); a
 * 0.15 m thrust at 2 m/s keeps that speed for 0.075 s, four or five frames. */
#define VIRTUAL_THRUST 0.15f
#define VIRTUAL_THRUST_SPEED 2.0f
#define VIRTUAL_TURN_STEP 0.2617994f  /* radians per key press: 15 degrees */
#define VIRTUAL_TURN_SPEED 3.1415927f /* radians per second toward the target angles */

struct virtual_glove;

/* Two hands at their workspace centres, fingers straight, left hand selected.  NULL when
 * out of memory. */
struct virtual_glove *virtual_new(const struct gp_config *cfg);
void virtual_free(struct virtual_glove *v);
/* The glove_source view of it (owned by v; its close() does nothing). */
struct glove_source *virtual_source(struct virtual_glove *v);

/* Which hand the keys move: left, right, both (both hands together engage waist control). */
int virtual_selected(const struct virtual_glove *v);
void virtual_select_next(struct virtual_glove *v);
/* Move the selected hand(s) target by d metres along axis (0 x, 1 y, 2 z), kept within
 * 1.5 times the workspace box so a hand can be pushed out of it (the TUI flags that). */
void virtual_nudge(struct virtual_glove *v, int axis, float d);
/* Toggle a finger (enum glove_finger) of the selected hand(s) between straight and bent. */
void virtual_finger_toggle(struct virtual_glove *v, int finger);
/* Thrust the selected hand(s) forward fast and bring them back (a punch or a kick with
 * the default gesture rows, in arm or leg mode). */
void virtual_thrust(struct virtual_glove *v);
/* Turn the selected hand(s) target orientation by d radians about axis (0 yaw, 1 pitch,
 * 2 roll), yaw and roll within +-180 degrees and pitch within +-90; the hands turn toward
 * it at a bounded speed, so ik.wrist = follow and ik.foot = follow can be tried. */
void virtual_turn(struct virtual_glove *v, int axis, float d);
/* Both hands back to their workspace centres, fingers straight, orientation zero. */
void virtual_centre(struct virtual_glove *v);

#endif
