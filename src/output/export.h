/* SPDX-License-Identifier: MIT */
/* export.h - baking a performance into a BVH clip of the character: one frame per control
 * step, each frame the pose the step produced (what headless replay prints). */
#ifndef GP_EXPORT_H
#define GP_EXPORT_H

#include "core/format/bvh.h"
#include "core/step/ctl.h"
#include "core/base/err.h"
#include "core/model/skel.h"

/* Prepare *b to hold nframes frames of the character chr at frame_time seconds per
 * frame: the root gets 6 channels (position, then Z X Y rotations), every other joint
 * Z X Y rotations, End Sites none, as in the shipped data files.  Allocates everything
 * here, once; bvh_free releases it.  0, GP_EINVAL or GP_ENOMEM with *err set. */
int export_init(struct bvh *b, const struct skel *chr, double frame_time, long nframes,
    struct gp_error *err);

/* Store frame f (0-based, < nframes) from a pose's local transforms.  Allocates nothing. */
void export_frame(struct bvh *b, long f, const struct ctl_pose *pose);

/* Keep only the first nframes frames (a replay that ended early). */
void export_truncate(struct bvh *b, long nframes);

#endif
