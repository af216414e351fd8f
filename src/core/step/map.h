/* SPDX-License-Identifier: MIT */
/* map.h - workspace-to-range scaling (docs/design.md §3), the waist control point, the body
 * frame (origin on the floor under the pelvis, turned by the heading) and glove rotations. */
#ifndef GP_MAP_H
#define GP_MAP_H

#include <cglm/cglm.h>

#include "core/format/config.h"

/* Clamp flags returned by map_normalize: bit a set when axis a was clamped. */
enum map_clamp { MAP_CLAMP_X = 1, MAP_CLAMP_Y = 2, MAP_CLAMP_Z = 4 };

/* The body frame: world = origin + R_y(heading) body.  heading is the yaw about +y that
 * turns +z (the character's forward) into its world forward (sin h, 0, cos h). */
struct map_body {
	vec3 origin;     /* world, y = 0: the floor under the pelvis */
	float heading;   /* radians */
	versor rot;      /* R_y(heading), cached so the per-frame path has no trig */
};

/* Normalise raw position p in workspace box ws per axis: n = 2 (p - min) / (max - min) - 1,
 * clamped to [-1, 1].  Returns the clamp bits (enum map_clamp).  A degenerate axis
 * (max <= min, which config_validate rejects) gives n = 0 and no clamp bit, never a
 * division by zero; a NaN coordinate gives n = 0 and the clamp bit. */
int map_normalize(const struct cfg_box *ws, const float p[3], float n[3]);

/* Range mapping: out = min + (n + 1) / 2 (max - min) per axis (body frame).  n is used
 * as given (map_normalize already clamps it), so out lies in the box for n in [-1, 1]. */
void map_range(const struct cfg_box *range, const float n[3], float out[3]);

/* The waist control point: map_range(range_waist, (n_left + n_right) / 2).  Body frame. */
void map_waist(const struct cfg_box *range_waist, const float n_left[3],
    const float n_right[3], float out[3]);

/* Centre of a box: the rest waist point for range.waist. */
void map_box_centre(const struct cfg_box *b, float out[3]);

/* Set the body frame from the pelvis's world position (only x and z are used) and the
 * heading (radians).  One sin/cos pair; call it when the heading changes, not per point. */
void map_body_set(struct map_body *b, const vec3 pelvis_ws, float heading);
/* Same, taking the heading from a world rotation (the pelvis's) with map_yaw. */
void map_body_set_rot(struct map_body *b, const vec3 pelvis_ws, const versor pelvis_rot);
/* The same frame without its heading angle (b->heading is left as it was): for a frame
 * that only maps points, built every frame, which then needs no atan2. */
void map_body_place(struct map_body *b, const vec3 pelvis_ws, const versor pelvis_rot);

/* Body frame -> world for a point, and for a direction (rotation only).  out may alias p. */
void map_body_to_world(const struct map_body *b, const vec3 p_bs, vec3 out_ws);
void map_body_dir_to_world(const struct map_body *b, const vec3 d_bs, vec3 out_ws);
/* World -> body frame for a point.  out may alias p. */
void map_world_to_body(const struct map_body *b, const vec3 p_ws, vec3 out_bs);

/* Heading of a rotation: yaw about +y of its forward axis q(0,0,1) projected on the floor,
 * atan2(f.x, f.z).  When the forward axis is (nearly) vertical it uses the right axis
 * q(1,0,0) instead, so any unit q gives a finite heading in (-pi, pi]. */
float map_yaw(const versor q);
/* The yaw-only part of q as a rotation about +y (the same robust axis choice), computed
 * without trigonometry.  out may alias q. */
void map_yaw_quat(const versor q, versor out);

/* Glove orientation (docs/design.md §2, radians: yaw about y, pitch about x, roll about z,
 * applied yaw then pitch then roll) as a rotation: q = R_y(yaw) R_x(pitch) R_z(roll),
 * i.e. intrinsic yaw, then pitch about the yawed x, then roll about the resulting z. */
void map_quat_from_ypr(const float ypr[3], versor out);

#endif
