/* SPDX-License-Identifier: MIT */
/* glove.h - the glove sample (docs/design.md §2): what every source delivers (P5 driver,
 * trace replay, virtual glove) and what the control core consumes. */
#ifndef GP_GLOVE_H
#define GP_GLOVE_H

enum glove_side { GLOVE_L = 0, GLOVE_R = 1 };

enum glove_finger { FINGER_THUMB, FINGER_INDEX, FINGER_MIDDLE, FINGER_RING, FINGER_PINKY,
	FINGER_COUNT };

enum glove_button { GLOVE_BTN_A = 1, GLOVE_BTN_B = 2, GLOVE_BTN_C = 4 };

/* Validity flags.  A sample with none of the LOST/DISCONNECTED bits is fully tracked. */
enum glove_flag {
	GLOVE_TRACKED = 1,      /* position and orientation valid */
	GLOVE_POS_LOST = 2,     /* pos[] is stale */
	GLOVE_ORI_LOST = 4,     /* ypr[] is stale */
	GLOVE_DISCONNECTED = 8  /* no device; nothing in the sample is valid */
};

struct glove_sample {
	int side;          /* enum glove_side */
	double t;          /* seconds */
	float pos[3];      /* metres, user frame (x right, y up, z forward), raw: before calibration */
	float ypr[3];      /* radians: yaw about y, pitch about x, roll about z, applied in that order */
	float bend[FINGER_COUNT]; /* 0 straight .. 1 fully bent */
	unsigned buttons;  /* enum glove_button bits */
	unsigned flags;    /* enum glove_flag bits */
};

#endif
