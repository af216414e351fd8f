/* SPDX-License-Identifier: MIT */
/* bvh.h - BVH reading and writing (docs/bvh-format.md), with the conversion to the control
 * frame (docs/design.md §1): x mirrored, units scaled to metres.
 *
 * Frames: a file is standard right-handed Y-up BVH (or Z-up by option).  Loading mirrors x,
 * so the character's right (BVH -x) becomes control +x.  Under the mirror M = diag(-1,1,1)
 * a rotation R becomes M R M: a quaternion (x, y, z, w) becomes (x, -y, -z, w), i.e. X
 * rotation angles keep their sign and Y and Z angles flip.  Writing applies the same
 * mirror again, so write(load(f)) reproduces f's pose.
 *
 * Euler channels become quaternions once, at load: per frame and node, a local rotation
 * and a local translation (the position channels when the joint has them, which replace
 * the OFFSET, else the OFFSET). */
#ifndef GP_BVH_H
#define GP_BVH_H

#include <stddef.h>
#include <stdio.h>

#include "core/base/err.h"
#include "core/model/skel.h"

#define BVH_MAX_DEPTH 64        /* nesting of ROOT/JOINT/End Site blocks */
#define BVH_MAX_CHANNELS 6144   /* total channels over all joints */
#define BVH_MAX_FRAMES 2000000  /* and frames * channels must fit BVH_MAX_VALUES */
#define BVH_MAX_VALUES 200000000
/* Stored poses (frames * nodes) may exceed 16 per value in the file by at most this much,
 * so a small file with many End Sites or channel-less joints cannot demand gigabytes. */
#define BVH_MAX_POSE_SLACK 4000000
#define BVH_MAX_FILE_BYTES ((size_t)1 << 28) /* bvh_load refuses larger files (256 MiB) */
#define BVH_MAX_METRES 1e6      /* |OFFSET or position value| after scaling, else GP_ERANGE */

enum bvh_channel { BVH_XPOS, BVH_YPOS, BVH_ZPOS, BVH_XROT, BVH_YROT, BVH_ZROT };

struct bvh_opts {
	double scale;   /* file units -> metres; 0 = automatic (see bvh_load) */
	char up;        /* 'y' (default when 0) or 'z': the file's up axis */
	int strict;     /* 1: a Frames/values mismatch is an error, not a warning */
};

struct bvh {
	struct skel skel;        /* control frame, metres; End Sites included as nodes */
	int *nchan;              /* per node: channel count 0..6 */
	unsigned char (*chan)[6];/* per node: enum bvh_channel in file order */
	int *chan_first;         /* per node: index of its first channel in a frame's values */
	int nchannels;           /* channels per frame */
	int nframes;
	double frame_time;       /* seconds per frame, > 0 */
	double scale;            /* the file-units-to-metres factor that was applied */
	char up;                 /* the up axis the file was read with */
	/* per frame f and node i: rot[f * skel.n + i], pos[f * skel.n + i] (local) */
	versor *rot;
	vec3 *pos;
	char rotation_orders[8][4]; /* distinct orders seen, e.g. "ZXY"; nrotation_orders used */
	int rotation_order_joints[8]; /* joints using rotation_orders[k] */
	int nrotation_orders;       /* joints with fewer than 3 rotation channels give "ZX", "Y";
	                             * orders past the 8th are not recorded */
	char warning[GP_ERR_MSG_MAX]; /* non-fatal problem (e.g. Frames/values mismatch), or "" */
};

/* Parse a BVH text of len bytes; name is used in error messages.  Scale 0 picks metres when
 * the rest height is under 3 units and centimetres otherwise (documented in glovepup(1)).
 * opts may be NULL (automatic scale, Y-up, not strict).  up = 'z' first turns the file's
 * axes by -90 degrees about x: (x, y, z) -> (x, z, -y), so +z up becomes +y up and -y
 * forward becomes +z forward; then scaling, then the mirror.
 * Several ROOTs form a forest (parent -1 each), their channels concatenated in file order.
 * A Frames/values mismatch keeps min(Frames, complete frames in the data) and sets
 * out->warning (GP_EPARSE when opts->strict); Frames > 0 with no complete frame is an
 * error.  With nframes 0, rot and pos are NULL.  End Site nodes get identity rotations and
 * their OFFSET in every frame.
 * On error returns a negative gp_code with err->file/line/col/msg set, and *out is empty. */
int bvh_parse(const char *text, size_t len, const char *name, const struct bvh_opts *opts,
    struct bvh *out, struct gp_error *err);
/* Read a file and parse it.  I/O errors name the file. */
int bvh_load(const char *path, const struct bvh_opts *opts, struct bvh *out,
    struct gp_error *err);
void bvh_free(struct bvh *b);

/* Write standard right-handed Y-up BVH in metres (scale 1) or scaled by `scale` (metres ->
 * file units) with every joint's rotation channels in its stored order.  Rotations are
 * written as Euler angles in each joint's channel order; the root gets 6 channels.
 * Uses skel, nchan, chan, nframes, frame_time, rot, pos (chan_first is not needed: data
 * are written in the written hierarchy's depth-first order).  nchan/chan may be NULL
 * (no channels stored).  Missing channels are added rather than losing data: a root
 * always gets Xposition Yposition Zposition in front and any missing rotation axes at
 * the end (Zrotation Xrotation Yrotation when it had none); another joint gets them only
 * when some frame moves it away from its OFFSET or from identity.
 * Numbers are "%.6f"-style with '.', whatever the locale.
 * Returns 0, GP_EINVAL (bad structure, non-finite value, scale <= 0) or GP_EIO. */
int bvh_write(FILE *f, const struct bvh *b, double scale, struct gp_error *err);
/* Same, into path atomically (temporary file + rename). */
int bvh_save(const char *path, const struct bvh *b, double scale, struct gp_error *err);

/* Rest height in metres (max y - min y of the rest pose, End Sites included). */
float bvh_rest_height(const struct bvh *b);

#endif
