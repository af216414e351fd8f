/* SPDX-License-Identifier: MIT */
/* blend.h - key-posture weights from the waist point (docs/design.md §4.2) and quaternion
 * blends of local poses: N-way for postures, two-way for clip blend in/out and easing. */
#ifndef GP_BLEND_H
#define GP_BLEND_H

#include <stddef.h>

#include <cglm/cglm.h>

#define BLEND_MAX_POSES 16

/* Weights of n key postures (n in 1..BLEND_MAX_POSES) for the point x, from the posture
 * points q[i] (same frame as x, normally the body frame): normalised inverse-distance
 * (Shepard) weights w_i = d_i^-2 / sum_j d_j^-2, with d_i = |x - q_i|.  Exact at every
 * q_i (w_i = 1 when d_i <= 1e-6 m, the others 0), every weight in [0, 1], and they sum to
 * 1.  Arrays are read only.  Returns 0, or GP_EINVAL for n out of range (w untouched). */
int blend_weights(vec3 *q, int n, const vec3 x, float *w);

/* Weighted blend of n local poses of count joints each: out[j] = normalise(sum_i s_ij
 * w_i pose[i][j]), where s_ij = +-1 puts each quaternion on the same hemisphere as the
 * running sum (sign alignment).  Weights should sum to 1; weights <= 0 are skipped.
 * A weight of 1 on one pose (the others 0) reproduces that pose.  A joint whose sum
 * vanishes gets pose[k][j] of the largest weight k.  out may alias none of the inputs. */
void blend_poses(versor **pose, const float *w, int n, int count, versor *out);
/* Poses that do not change (key postures) packed once for blend_poses_packed: per block
 * of four joints, per pose, the four joints' x, then their y, z and w (structure of
 * arrays, the last block padded with zeros), so a blend reads them as they lie instead of
 * transposing them every frame.  packed holds blend_packed_floats(n, count) floats. */
size_t blend_packed_floats(int n, int count);
void blend_pack(versor **pose, int n, int count, float *packed);
/* blend_poses on packed poses: the same bits (test_blend compares them). */
void blend_poses_packed(const float *packed, const float *w, int n, int count, versor *out);

/* Two-pose blend per joint: out = nlerp(a, b, t) (sign aligned), t clamped to [0, 1];
 * t = 0 gives a, t = 1 gives b.  out may alias a or b. */
void blend_pair(versor *a, versor *b, float t, int count, versor *out);
/* out = a + t (b - a), t clamped to [0, 1].  out may alias a or b. */
void blend_pair_positions(vec3 *a, vec3 *b, float t, int count, vec3 *out);

/* One nlerp of two unit quaternions, sign aligned (shortest arc), normalised.  out may
 * alias. */
void blend_nlerp(const versor a, const versor b, float t, versor out);

/* The blend in/out curve on [0, 1]: smoothstep 3x^2 - 2x^3 (zero slope at both ends, so a
 * blend that starts or ends never jerks); x is clamped. */
float blend_ease(float x);

#endif
