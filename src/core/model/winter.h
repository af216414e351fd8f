/* SPDX-License-Identifier: MIT */
/* winter.h - the body's segments as fractions, after D. A. Winter, "Biomechanics and
 * Motor Control of Human Movement", 4th ed., Wiley 2009, Table 4.1 (after Dempster 1955):
 * each segment's mass as a fraction of the body's, and its centre of mass as a fraction of
 * the segment's length from its proximal end.  The one table both the control step's
 * balance (ctl_body.c) and the motion-quality metrics (motion_quality.c) read.
 *   hand        wrist axis to knuckle II of the middle finger
 *   forearm     elbow to wrist
 *   upper arm   glenohumeral joint to elbow
 *   foot        lateral malleolus to head of metatarsal II
 *   shank       (Winter's "leg") femoral condyles to medial malleolus
 *   thigh       greater trochanter to femoral condyles
 *   head, neck  C7-T1 and first rib to ear canal
 *   trunk       greater trochanter to glenohumeral joint
 * The masses sum to 1 over the body (two of each limb segment). */
#ifndef GP_WINTER_H
#define GP_WINTER_H

enum winter_seg {
	WINTER_HAND,
	WINTER_FOREARM,
	WINTER_UPPER_ARM,
	WINTER_FOOT,
	WINTER_SHANK,
	WINTER_THIGH,
	WINTER_HEAD_NECK,
	WINTER_TRUNK,
	WINTER_NSEG
};

struct winter_segment {
	double mass; /* fraction of the body's mass */
	double at;   /* centre of mass, fraction of the way from the proximal end */
};

/* A table in the header, so that its entries fold to constants where they are read. */
static const struct winter_segment winter[WINTER_NSEG] = {
	[WINTER_HAND]      = { 0.006, 0.506 },
	[WINTER_FOREARM]   = { 0.016, 0.430 },
	[WINTER_UPPER_ARM] = { 0.028, 0.436 },
	[WINTER_FOOT]      = { 0.0145, 0.50 },
	[WINTER_SHANK]     = { 0.0465, 0.433 },
	[WINTER_THIGH]     = { 0.100, 0.433 },
	[WINTER_HEAD_NECK] = { 0.081, 1.000 },
	[WINTER_TRUNK]     = { 0.497, 0.50 },
};

#endif
