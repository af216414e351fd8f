/* SPDX-License-Identifier: MIT */
/* clip.h - motion clips remapped onto the character skeleton by joint name, sampled at any
 * time without trigonometry, with the root re-based onto the character (the paper's
 * transformation matrix) and cyclic clips accumulating root motion cycle after cycle. */
#ifndef GP_CLIP_H
#define GP_CLIP_H

#include <cglm/cglm.h>

#include "core/format/bvh.h"
#include "core/base/err.h"
#include "core/model/skel.h"

/* A clip in the character's terms.  Frames are uniformly spaced; time runs over
 * [0, length] with length = (nframes - 1) * frame_time.  A cyclic clip's last frame
 * closes the loop: it is the first frame's pose, moved on by one cycle of root motion
 * (so sampling at length and at 0 of the next cycle agree: no pop between cycles). */
struct clip {
	int nframes;           /* >= 1 */
	int nmap;              /* character nodes the clip drives */
	int n;                 /* character node count (skel.n) */
	int root;              /* character root node (index 0's root, normally Hips) */
	double frame_time;     /* s, > 0 */
	double length;         /* s */
	int cyclic;
	int *node;             /* [nmap]: character node index of each driven node; node[0]
	                        * is the root */
	versor *rot;           /* [nframes * nmap]: local rotation per frame and driven node */
	vec3 *root_pos;        /* [nframes]: root translation per frame (clip space, metres,
	                        * scaled to the character's size) */
	/* root at frame 0 and the per-cycle root motion (last frame relative to the first,
	 * on the floor: a yaw and an x/z translation in the frame-0 heading frame) */
	vec3 root0;
	versor yaw0;           /* yaw-only rotation of the root at frame 0 */
	versor cycle_rot;      /* yaw of the last frame relative to frame 0 */
	vec3 cycle_pos;        /* x/z of the last frame relative to frame 0 (clip space) */
	int lent;              /* node, rot and root_pos belong to another (the built-in data,
	                        * or a clip of the same file): clip_free leaves them */
};

/* Build a clip from a loaded BVH for the character skeleton chr.  Nodes are matched by
 * joint name.  chr's root (node 0) takes the BVH joint of its name, with the motion of
 * that joint's ancestors folded in (files often put a "Root" above the Hips), or the BVH
 * root when no joint has the name.  Character joints the clip does not name keep the
 * pose the caller gives clip_sample; position channels of non-root joints are ignored
 * (the character keeps its own bone lengths).
 * The root translation is scaled by chr's rest root height over the clip's (when both
 * exceed 1 cm) so a clip made on a taller skeleton does not float.  name is used in
 * errors.  Returns 0, GP_ENOMEM, or GP_EINVAL (no frames, or no node matched) with *err
 * set; *c is left empty on failure. */
int clip_from_bvh(struct clip *c, const struct bvh *b, const struct skel *chr, int cyclic,
    const char *name, struct gp_error *err);
void clip_free(struct clip *c);

/* Stop driving the nodes whose keep[node] is 0 (the root always stays driven), so the
 * pose the caller gives clip_sample shows there. */
void clip_keep(struct clip *c, const unsigned char *keep);

/* Sample the clip at time t (seconds; clamped to [0, length], so a cyclic clip's caller
 * wraps time with clip_cursor) into the local pose: lrot[node] for every driven node and
 * lpos[root] (clip space: re-base with clip_rebase).  Other nodes are not touched.
 * Quaternions are nlerped between the two nearest frames (they are close, so nlerp is
 * within a fraction of a degree of slerp), translations lerped.  Allocates nothing. */
void clip_sample(const struct clip *c, double t, versor *lrot, vec3 *lpos);

/* The re-basing transform: world = pos + rot (clip - clip.root0) on the floor plane, with
 * the root's height kept from the clip.  clip_basis_init makes frame 0 of the clip start
 * at the character's pelvis x/z and heading: rot = yaw(character) yaw0^-1. */
struct clip_basis {
	versor rot;            /* yaw about +y */
	vec3 pos;              /* world x/z where clip.root0 maps (y unused, 0) */
};
void clip_basis_init(struct clip_basis *b, const struct clip *c, const vec3 pelvis_ws,
    const versor pelvis_rot_ws);

/* Re-base a sampled root in place: root position and rotation (clip space) -> world. */
void clip_rebase(const struct clip_basis *b, const struct clip *c, versor root_rot,
    vec3 root_pos);

/* Playback position in a clip, with the basis carried across cycles. */
struct clip_cursor {
	double t;              /* s into the current cycle, in [0, length] */
	int cycle;             /* completed cycles (cyclic clips), for display */
	struct clip_basis basis;
};
/* Start at time 0 with the basis from the character's pelvis. */
void clip_cursor_init(struct clip_cursor *cur, const struct clip *c, const vec3 pelvis_ws,
    const versor pelvis_rot_ws);
/* Move by dt seconds (negative plays backward).  A cyclic clip wraps: each wrap forward
 * moves the basis on by one cycle of root motion (backward wraps undo it), so the next
 * cycle continues where the previous ended.  A non-cyclic clip clamps to [0, length].
 * Returns 1 when a non-cyclic clip is at an end it is moving toward (t = 0 with dt < 0,
 * t = length with dt > 0; a clip of one frame has length 0), else 0 (always 0 for dt = 0
 * and for cyclic clips).  No trigonometry. */
int clip_cursor_advance(struct clip_cursor *cur, const struct clip *c, double dt);
/* Sample at the cursor and re-base the root: the clip's pose in world terms. */
void clip_cursor_sample(const struct clip_cursor *cur, const struct clip *c, versor *lrot,
    vec3 *lpos);

#endif
