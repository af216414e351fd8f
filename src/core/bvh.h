/* bvh.h - BVH reading and writing (docs/bvh-format.md), with the conversion to the control
 * frame (behaviour.md §1): x mirrored, units scaled to metres.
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

#include "core/err.h"
#include "core/skel.h"

#define BVH_MAX_DEPTH 64        /* nesting of ROOT/JOINT/End Site blocks */
#define BVH_MAX_CHANNELS 6144   /* total channels over all joints */
#define BVH_MAX_FRAMES 2000000  /* and frames * channels must fit BVH_MAX_VALUES */
#define BVH_MAX_VALUES 200000000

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
	int nrotation_orders;
	char warning[GP_ERR_MSG_MAX]; /* non-fatal problem (e.g. Frames/values mismatch), or "" */
};

/* Parse a BVH text of len bytes; name is used in error messages.  Scale 0 picks metres when
 * the rest height is under 3 units and centimetres otherwise (documented in glovepup(1)).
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
 * Returns 0 or GP_EIO. */
int bvh_write(FILE *f, const struct bvh *b, double scale, struct gp_error *err);
/* Same, into path atomically (temporary file + rename). */
int bvh_save(const char *path, const struct bvh *b, double scale, struct gp_error *err);

/* Rest height in metres (max y - min y of the rest pose, End Sites included). */
float bvh_rest_height(const struct bvh *b);

#endif
