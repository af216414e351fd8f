/* SPDX-License-Identifier: MIT */
/* skel.h - the skeleton (joints and End Sites as parent-before-child arrays) and
 * forward kinematics from local to world transforms.
 *
 * Space and units: control frame (x right, y up, z forward; see docs/design.md §1), metres.
 * Rotations are unit quaternions in cglm's versor layout {x, y, z, w}. */
#ifndef GP_SKEL_H
#define GP_SKEL_H

#include <cglm/cglm.h>

#define SKEL_MAX_NODES 1024 /* hard limit against hostile files (joints + End Sites) */
#define SKEL_NAME_MAX 64    /* including the NUL */

struct skel {
	int n;                       /* nodes: joints and End Sites */
	int *parent;                 /* parent[i] < i, or -1 for a root */
	unsigned char *is_end;       /* 1 for an End Site (no channels, a bone tip only) */
	char (*name)[SKEL_NAME_MAX]; /* End Sites are named "<parent>_End" */
	vec3 *offset;                /* rest local translation (parent frame) */
};

/* Allocate arrays for n nodes, zeroed.  0 or GP_ENOMEM; *s is left empty on failure. */
int skel_alloc(struct skel *s, int n);
/* Deep copy; dst must be empty.  0 or GP_ENOMEM. */
int skel_copy(struct skel *dst, const struct skel *src);
void skel_free(struct skel *s);

/* Index of the joint (not End Site) with this name, or -1. */
int skel_find(const struct skel *s, const char *name);
/* One past the last node of j's sub-tree (children follow their parent, so a sub-tree
 * is the run of nodes after j whose chain of parents reaches it). */
int skel_subtree_end(const struct skel *s, int j);
/* Number of joints (ROOT and JOINT nodes), End Sites excluded. */
int skel_joint_count(const struct skel *s);

/* World transforms from local ones for nodes [from, s->n).  lrot/lpos are local rotation
 * and translation per node (lpos is normally the offset, or the position channels when a
 * joint has them).  Nodes before `from` must already hold valid world values: this is how
 * IK updates only a limb's sub-tree.  Allocates nothing. */
void skel_fk(const struct skel *s, int from, versor *lrot, vec3 *lpos,
    versor *wrot, vec3 *wpos);

/* Rest-pose world positions (all rotations identity) into wpos[s->n]. */
void skel_rest_positions(const struct skel *s, vec3 *wpos);

/* Height of a set of world positions: max y - min y.  0 for n <= 0. */
float skel_height(const vec3 *wpos, int n);

#endif
