/* SPDX-License-Identifier: MIT */
/* osc.h - live OSC output: the VMC protocol for avatar apps (--vmc) and a raw glove and
 * state stream (--osc).  liblo encodes every message; we send the encoded bytes through
 * our own non-blocking UDP socket so a frame never blocks and never allocates. */
#ifndef GP_OSC_H
#define GP_OSC_H

#include "core/step/ctl.h"
#include "core/base/err.h"
#include "core/step/glove.h"
#include "core/model/skel.h"

#define OSC_DEFAULT_VMC "127.0.0.1:39539"
#define OSC_DEFAULT_RAW "127.0.0.1:47110"

struct osc_stats {
	unsigned long frames;   /* frames handed to the sender */
	unsigned long packets;  /* UDP datagrams sent */
	unsigned long dropped;  /* datagrams the kernel refused (EAGAIN, unreachable) */
	unsigned long bytes;
};

struct osc_vmc;
struct osc_raw;

/* Parse "HOST:PORT" ("[::1]:39539" for IPv6).  0 or GP_EINVAL with a message. */
int osc_parse_hostport(const char *s, char *host, int hostn, char *port, int portn,
    struct gp_error *err);

/* A VMC sender for skeleton sk (bones mapped to Unity humanoid names by joint name).
 * bundle = 0 sends every message as its own datagram. */
int osc_vmc_open(struct osc_vmc **out, const char *hostport, int bundle,
    const struct skel *sk, struct gp_error *err);
/* Send one frame: /VMC/Ext/OK, /VMC/Ext/T, /VMC/Ext/Root/Pos, /VMC/Ext/Bone/Pos per bone.
 * calibrated: the glove calibration state (0 none, 1 calibrated).  Allocates nothing. */
void osc_vmc_send(struct osc_vmc *v, const struct ctl_pose *pose, const struct ctl_view *view,
    double t, int calibrated);
const struct osc_stats *osc_vmc_stats(const struct osc_vmc *v);
/* Number of /VMC/Ext/Bone/Pos messages per frame. */
int osc_vmc_bone_count(const struct osc_vmc *v);
void osc_vmc_close(struct osc_vmc *v);

/* Unity humanoid bone name for one of our joint names, or NULL when it has none. */
const char *osc_vmc_bone_name(const char *joint);

/* The raw stream: /glovepup/glove/L, /glovepup/glove/R and /glovepup/state. */
int osc_raw_open(struct osc_raw **out, const char *hostport, struct gp_error *err);
/* glove[i] NULL while that glove has not been seen (its message then says untracked). */
void osc_raw_send(struct osc_raw *r, const struct glove_sample *const glove[2],
    const struct ctl_view *view);
void osc_raw_close(struct osc_raw *r);

#endif
