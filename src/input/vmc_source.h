/* SPDX-License-Identifier: MIT */
/* vmc_source.h - a glove source from a VMC sender (a webcam or VR hand tracker, or another
 * glovepup): the hands' positions, orientations and finger bends from the bone stream,
 * direct hand poses or device trackers, read from UDP without blocking.  The meaning of
 * each message and the config keys are in glovepup(1), "No P5?", and glovepup.conf(5).
 *
 * Reading is split so that it can be tested and fuzzed without a socket: vmc_feed takes
 * one datagram, vmc_hand the sample a hand gives now.  Neither allocates; a datagram of
 * any content costs time in proportion to its length. */
#ifndef GP_VMC_SOURCE_H
#define GP_VMC_SOURCE_H

#include <stddef.h>

#include "core/format/config.h"
#include "core/base/err.h"
#include "input/source.h"

#define VMC_DEFAULT_PORT "39540" /* the Performer port: glovepup's own output keeps 39539 */
#define VMC_MAX_DATAGRAMS 256    /* read per poll: a flood costs bounded time a frame */
#define VMC_EMIT_MAX 32          /* samples emitted per poll, each datagram's own up to
                                  * this (a live step each), the rest of the read as one */

/* Bones the source reads: the chain from the hips to each hand, and the fingers. */
enum vmc_bone {
	VB_HIPS, VB_SPINE, VB_CHEST, VB_UPPER_CHEST,
	VB_SHOULDER,          /* + side * VB_SIDE for the right */
	VB_UPPER_ARM, VB_LOWER_ARM, VB_HAND,
	VB_FINGER,            /* 5 fingers x 4 phalanges: thumb metacarpal..distal, then the
	                       * others' (unused) metacarpal slot, proximal, intermediate, distal */
	VB_SIDE_END = VB_FINGER + 20,
};
#define VB_SIDE (VB_SIDE_END - VB_SHOULDER)
#define VB_COUNT (VB_SHOULDER + 2 * VB_SIDE)

struct vmc_xform {
	float p[3], q[4];       /* position, rotation (x, y, z, w) as received */
	double t;               /* when it arrived; < 0 never */
};

struct vmc_state {
	int mode;                            /* enum cfg_vmc_mode */
	double timeout;
	float offset[2][3];
	char serial[2][CFG_VMC_SERIAL_MAX];
	float curl[2];                       /* radians per joint of a fully bent finger, thumb */
	struct vmc_xform bone[VB_COUNT];
	struct vmc_xform dev[2];             /* devices mode: the trackers mapped to hands */
	float button_bend[2][5];             /* finger switches from /VMC/Ext/Con */
	int loaded, tracking;                /* /VMC/Ext/OK's first and fourth: 1, 0, or -1
	                                      * not sent; 0 for either loses both hands */
	int hidden;                          /* the root 999 m under the floor (XR Animator) */
	double heard;                        /* last valid datagram, or -1 */
	double mapped[2];                    /* last message that moved each hand, or -1 */
	double emitted[2];                   /* the last sample's time, or -1 */
	int lost_sent[2];                    /* a "lost" sample went out since the last data */
	struct glove_sample last[2];         /* the last tracked sample, which a lost one keeps */
	/* counters, for the glove panels, devices and tests */
	unsigned long datagrams, messages, ignored, malformed, dropped;
};

/* Defaults from the configuration (vmc.* and fingers.curl keys). */
void vmc_state_init(struct vmc_state *v, const struct gp_config *cfg);
/* One datagram (an OSC message or bundle) received at now.  Returns the number of VMC
 * messages it held that the source used; malformed input only counts as malformed. */
int vmc_feed(struct vmc_state *v, const void *data, size_t len, double now);
/* Fill *s for hand side as of now: 1 a new tracked sample (data arrived since the last
 * call), 2 a sample marking the hand lost (once, after vmc.timeout of silence or a
 * sender's "not tracking"), 0 nothing to deliver. */
int vmc_hand(struct vmc_state *v, int side, double now, struct glove_sample *s);
/* A line for a person about what the sender gives this hand. */
const char *vmc_describe(const struct vmc_state *v, int side, double now, char *buf,
    size_t n);

/* "[HOST:]PORT" (or "" for the default) -> host ("" = any address) and port, checked;
 * 0 or GP_EINVAL with err set. */
int vmc_parse_addr(const char *spec, char *host, size_t hn, char *port, size_t pn,
    struct gp_error *err);
/* Bind a UDP socket on spec and read it as src (kind "vmc").  0 or a gp_code. */
int vmc_source_open(struct glove_source *src, const char *spec, const struct gp_config *cfg,
    struct gp_error *err);
/* The state of an open VMC source (for the panels and devices). */
const struct vmc_state *vmc_source_state(const struct glove_source *src);

#endif
