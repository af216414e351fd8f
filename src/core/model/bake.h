/* SPDX-License-Identifier: MIT */
/* bake.h - the built-in character, key postures and clips as the program carries them:
 * fitted to the character at build time by tools/bake.c (from data/, through this very
 * core), compiled in as build/<flavour>/gen/baked.c, so a start parses no BVH.  The
 * layout here is the format; BAKE_FORMAT names it, and a program refuses data of another
 * format rather than misread them (ctl_model_load_baked). */
#ifndef GP_BAKE_H
#define GP_BAKE_H

#include <stddef.h>
#include <stdint.h>

#include <cglm/cglm.h>

#include "core/model/skel.h"

/* Bump on any change to these structs or to what a field means. */
#define BAKE_FORMAT 1u
#define BAKE_POSTURES 5 /* neutral, bend_front, bend_back, tilt_right, tilt_left */

/* One clip of the default motion table, as rt_load_clip made it (clip.h's fields). */
struct bake_clip {
	const char *name;          /* the row ("walk"); its file is motions/NAME.bvh */
	int cyclic;                /* the row's cyclic when it was fitted */
	int nframes, nmap, n, root;
	double frame_time, length;
	const int *node;           /* [nmap] */
	const versor *rot;         /* [nframes * nmap] */
	const vec3 *root_pos;      /* [nframes] */
	vec3 root0;
	versor yaw0, cycle_rot;
	vec3 cycle_pos;
	const char *warning;       /* the load's warning (rt_report), usually "" */
};

struct bake {
	uint32_t format;           /* BAKE_FORMAT of the generator that wrote it */
	uint32_t size, clip_size;  /* sizeof(struct bake), sizeof(struct bake_clip) there */
	uint64_t input_hash;       /* bake_hash over every input file's name and bytes */
	const char *inputs;        /* those files, relative to data/, one per line */
	/* the character (data/character.bvh) */
	int n;
	const int *parent;
	const unsigned char *is_end;
	const char (*name)[SKEL_NAME_MAX];
	const vec3 *offset;
	const vec3 *rest_lpos;     /* [n]: the offsets, the root at its first frame */
	/* the key postures (data/postures/NAME.bvh): local rotations, heading removed */
	const versor *posture[BAKE_POSTURES]; /* each [n] */
	int nclips;
	const struct bake_clip *clip;
};

/* The program's built-in data (gen/baked.c).  Only programs link it, never libcore. */
extern const struct bake gp_baked;

/* 64-bit FNV-1a over n bytes, continuing from h (start with BAKE_HASH_SEED). */
#define BAKE_HASH_SEED 0xcbf29ce484222325ull
uint64_t bake_hash(uint64_t h, const void *p, size_t n);

#endif
