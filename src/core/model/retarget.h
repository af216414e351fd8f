/* SPDX-License-Identifier: MIT */
/* retarget.h - any mocap BVH as a clip on the character (glovepup.conf(5), "Clips from a
 * mocap library"): joint roles by name (built-in conventions or a user map file) or by
 * topology, up axis and unit detection, rest-pose alignment in world space, the root
 * scaled by leg length, and feet put on the floor with the leg IK of ik.c.
 *
 * Everything here runs once at load; nothing is on the per-frame path. */
#ifndef GP_RETARGET_H
#define GP_RETARGET_H

#include <stddef.h>

#include "core/format/bvh.h"
#include "core/model/clip.h"
#include "core/base/err.h"
#include "core/model/skel.h"

/* Frames a retargeted clip may have: 5 minutes at 120 fps.  Retargeting costs about
 * 20 us per frame of a 50-joint file on one core (bench_retarget in make bench), so the
 * cap keeps one clip under a second; the clips of a motion table are seconds long. */
#define RT_MAX_FRAMES 36000
#define RT_MAP_MAX_LINE 512   /* bytes per line of a map file */
#define RT_MAP_MAX_FILE (64L << 20) /* bytes in a map file: the most replay.max_map_bytes
                                     * may allow */

/* The bones retargeting knows by role.  The spine is the chain between the hips and the
 * neck, whatever its length; it needs no role of its own. */
enum rt_role {
	RT_HIPS, RT_NECK, RT_HEAD,
	RT_L_CLAVICLE, RT_L_UPPER_ARM, RT_L_FOREARM, RT_L_HAND,
	RT_R_CLAVICLE, RT_R_UPPER_ARM, RT_R_FOREARM, RT_R_HAND,
	RT_L_UPPER_LEG, RT_L_LOWER_LEG, RT_L_FOOT, RT_L_TOE,
	RT_R_UPPER_LEG, RT_R_LOWER_LEG, RT_R_FOOT, RT_R_TOE,
	RT_NROLES
};

struct rt_roles {
	int node[RT_NROLES];   /* joint index per role, -1 when not found */
	const char *how;       /* the convention that named them, or "topology" */
};

/* Name of a role as the built-in maps and messages spell it ("left upper arm"). */
const char *rt_role_name(int role);

/* Roles of a skeleton's joints: the built-in naming convention that names the most
 * roles (names compared without case and without a "prefix:" such as "mixamorig:"),
 * else, when that leaves a leg or the hips unnamed, chains from the root by topology.
 * Returns the number of roles found. */
int rt_find_roles(const struct skel *s, struct rt_roles *r);

/* Read a user map file into src_of[chr->n] (source joint per character joint; entries
 * the file does not name are left as they are).  Blank lines and '#' comments are
 * skipped; a line is `character_joint = source_joint`, names compared exactly after
 * trimming blanks.  A leading UTF-8 byte order mark is skipped; a NUL byte is refused at
 * its line.  Errors name path and line: GP_ENOENT for a joint neither skeleton has,
 * GP_EPARSE for a malformed line or a character joint given twice, GP_ELIMIT for a line
 * over RT_MAP_MAX_LINE bytes; the file is read by gp_file_read (a FIFO or a device is
 * refused, a file over RT_MAP_MAX_FILE bytes too).  With err->no_quote (a map named by a
 * trace) no message quotes the file. */
int rt_map_read(const char *path, const struct skel *chr, const struct skel *src,
    int *src_of, struct gp_error *err);
/* The same for a map's text of len bytes; name is the file name for messages. */
int rt_map_parse(const char *text, size_t len, const char *name, const struct skel *chr,
    const struct skel *src, int *src_of, struct gp_error *err);

/* Up axis and units of a file, judged from the rest pose and the first frames. */
struct bvh_units {
	char up[3];            /* the file's up axis: "+y", "+z", "-x", ... */
	double scale;          /* file units -> metres */
	double height;         /* standing height, metres (rest pose along the body's up) */
	int standing;          /* 1: height is that; 0: no body found, the rest pose along y */
	char up_how[96];       /* how the up axis was decided */
	char scale_how[128];   /* how the scale was decided */
};

/* Judge b, which was loaded Y-up (opts.up 0 or 'y') with opts.scale `loaded_scale` (0 =
 * automatic), and convert it in place to Y-up metres: offsets and positions turned and
 * scaled, rotations turned, exactly as if loaded with that axis and scale.  up_given
 * ('y' or 'z', 0 = detect) and scale_given (> 0, 0 = detect) override the judgement.
 * The up axis is the direction from the feet to the head over the first frames; the
 * scale the first of metres, centimetres, millimetres, inches and CMU units (1/0.45 in)
 * that makes the standing height 1.4 to 2.0 m, else 1.70 m is assumed.  Without legs and
 * a head the file is left as loaded (the rest-height rule of bvh_load). */
void bvh_units_detect(struct bvh *b, char up_given, double scale_given, struct bvh_units *u);

/* A retargeting job's result besides the clip. */
struct rt_report {
	int mapped;            /* character joints driven */
	char warning[GP_ERR_MSG_MAX]; /* non-fatal problems, "" when none */
};

/* Retarget src (control frame, any scale) onto chr, writing out: a BVH on chr's skeleton
 * (End Sites included) with src's frames and frame time, the root translated in metres.
 * map_path names a user map file (NULL for none), lines of
 *     character_joint = source_joint     # comment
 * which set or override the built-in roles; an unknown joint on either side is refused
 * with map_path:LINE (GP_ENOENT).  driven, when not NULL, receives per chr node 1 when
 * the clip drives it.  name is used in messages.  Refuses (GP_EINVAL) a file without
 * legs or with one joint, and any result that is not finite; zero-length bones and
 * mismatched sides are warnings in rep->warning.  *out is empty on failure. */
int rt_retarget(const struct bvh *src, const struct skel *chr, const char *map_path,
    const char *name, struct bvh *out, unsigned char *driven, struct rt_report *rep,
    struct gp_error *err);

/* The one step from a file to a clip: load path (opts may be NULL), keep a clip made on
 * chr's own skeleton as it is (clip_from_bvh), else detect the up axis and retarget.
 * Character joints the clip does not drive keep the pose the caller gives clip_sample;
 * rep->warning says which, once. */
int rt_load_clip(struct clip *c, const char *path, const struct bvh_opts *opts,
    const char *map_path, const struct skel *chr, int cyclic, struct rt_report *rep,
    struct gp_error *err);
/* The same from the file's text, already read (len bytes; path names it in messages). */
int rt_clip_from_text(struct clip *c, const char *text, size_t len, const char *path,
    const struct bvh_opts *opts, const char *map_path, const struct skel *chr, int cyclic,
    struct rt_report *rep, struct gp_error *err);

/* 1 when b's joints are chr's: every chr joint named in b, and the rest offsets equal to
 * 1 mm (b in metres).  Such a file needs no retargeting. */
int rt_same_skeleton(const struct bvh *b, const struct skel *chr);

#endif
