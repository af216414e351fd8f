/* SPDX-License-Identifier: MIT */
/* gamepad_source.h - a gamepad as two gloves, the "twin-stick glove": each hand has a stick
 * for x and y and an analog trigger for z, a shoulder button as its index finger and a
 * stick click as its thumb (the gamepad.* keys of glovepup.conf(5) remap them), read from
 * evdev through libevdev without blocking.
 *
 * The sticks centre themselves, so a released stick puts its hand back at the centre of
 * its workspace box: the rest pose.  A trigger pulls its hand forward from the centre, so
 * a hand reaches the front of its box and never the back. */
#ifndef GP_GAMEPAD_SOURCE_H
#define GP_GAMEPAD_SOURCE_H

#include <linux/input.h>

#include "core/format/config.h"
#include "core/base/err.h"
#include "input/source.h"

#define PAD_RESCAN 1.0 /* s between looks for a gamepad while none is open */

/* One axis as the device reports it. */
struct pad_axis {
	int code;              /* ABS_* */
	int min, max, flat;    /* from the device; flat is the dead zone around the middle */
	int value;
};

/* What the events of an open pad have made of each hand (pure: no device). */
struct pad_state {
	struct pad_axis axis[2][3];     /* per hand: x, y, z (trigger) */
	int button[2][2];               /* per hand: the index and thumb buttons' KEY codes */
	int pressed[2][2];
	float centre[2][3], half[2][3]; /* each workspace box */
	int dirty[2];                   /* changed since the hand's last sample */
	unsigned long events, reports;
};

/* Axis and button codes from the gamepad.* keys: 0, or GP_EINVAL naming the key whose
 * value is no evdev code of the right kind. */
int pad_state_init(struct pad_state *p, const struct gp_config *cfg, struct gp_error *err);
/* One evdev event; a SYN_REPORT ends a frame.  Events of other codes are ignored. */
void pad_event(struct pad_state *p, const struct input_event *ev);
/* A hand's sample as of now: 1 when its frame changed since the last call, else 0. */
int pad_hand(struct pad_state *p, int side, double now, struct glove_sample *s);

/* Open src on dev (an event node), or on the first gamepad under /dev/input when dev is
 * "": a gamepad is a device with sticks (ABS_X, ABS_Y) and gamepad buttons.  No gamepad
 * yet is no error: the source looks again every PAD_RESCAN seconds, and an unplugged one
 * marks both gloves disconnected until it comes back.  0 or a gp_code. */
int gamepad_source_open(struct glove_source *src, const char *dev, const struct gp_config *cfg,
    struct gp_error *err);

/* What devices shows of one event node under /dev/input. */
struct pad_info {
	char node[280];
	char name[128];  /* the gamepad's name, "" when the node could not be opened */
	int error;       /* the errno of opening it, or 0 */
};

/* The gamepads under /dev/input, and the event nodes that cannot be opened (which may be
 * gamepads), in node order: how many were filled, at most max. */
int gamepad_list(struct pad_info *out, int max);

#endif
