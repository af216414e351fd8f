/* SPDX-License-Identifier: MIT */
/* bench_core.c - microbenchmark of the maths of one control step on a synthetic 50-joint
 * character: a 5-posture blend, a clip sample mixed in, FK of 50 joints, IK on 4 limbs,
 * against a naive baseline (Euler -> quaternion per frame, slerp, matrices) in the same run.
 *
 *   bench_core                 time both pipelines and each stage; print a table
 *   bench_core --modes         list the modes callgrind can count (tests/bench/run)
 *   bench_core --count N MODE  run N frames of MODE silently (for instruction counts) */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/model/blend.h"
#include "core/format/bvh.h"
#include "core/model/clip.h"
#include "core/base/err.h"
#include "core/model/ik.h"
#include "core/step/map.h"
#include "core/model/skel.h"

#define NJ 50
#define NPOST 5
#define NFRAMES 240
#define NTARGETS 64
#define BLOCK 64
#define PI_F 3.14159265f

struct bench {
	struct skel s;
	struct clip clip;
	struct clip_cursor cur;
	struct ik_two_bone limb[4];
	versor post[NPOST][NJ];
	versor *post_p[NPOST];
	float post_packed[16 * NPOST * ((NJ + 3) / 4)]; /* post, blend_pack'd once */
	vec3 keys[NPOST];
	vec3 waist[NTARGETS];
	vec3 target[NTARGETS][4];
	float euler[NFRAMES][NJ][3];   /* naive baseline's clip: degrees, ZXY */
	vec3 root_path[NFRAMES];
	versor lrot[NJ], crot[NJ], wrot[NJ];
	vec3 lpos[NJ], wpos[NJ];
	mat4 wmat[NJ];                 /* naive baseline's FK output */
	int limb_idx[4][3];
	unsigned frame;
	double sink;
};

static float
rnd(uint32_t *st)
{
	*st = *st * 1664525u + 1013904223u;
	return (float)(*st >> 8) / 16777216.0f;
}

static int
add(struct skel *s, int *n, const char *name, int parent, float x, float y, float z)
{
	int i = (*n)++;

	snprintf(s->name[i], SKEL_NAME_MAX, "%s", name);
	s->parent[i] = parent;
	s->offset[i][0] = x;
	s->offset[i][1] = y;
	s->offset[i][2] = z;
	return i;
}

/* 50 joints: Hips Spine Neck Head, per side Shoulder Arm ForeArm Hand + 15 fingers,
 * per side UpLeg Leg Foot ToeBase.  Left is -x in the control frame. */
static void
build_skel(struct bench *b)
{
	static const char *fing[5] = {"Thumb", "Index", "Middle", "Ring", "Pinky"};
	struct skel *s = &b->s;
	int n = 0;

	if (skel_alloc(s, NJ) != GP_OK)
		exit(1);
	add(s, &n, "Hips", -1, 0.0f, 0.95f, 0.0f);
	add(s, &n, "Spine", 0, 0.0f, 0.15f, 0.0f);
	add(s, &n, "Neck", 1, 0.0f, 0.35f, 0.0f);
	add(s, &n, "Head", 2, 0.0f, 0.1f, 0.0f);
	for (int side = 0; side < 2; side++) {
		const char *sd = side ? "Right" : "Left";
		float sx = side ? 1.0f : -1.0f;
		char nm[SKEL_NAME_MAX];
		int sh, arm, fa, hand;

		snprintf(nm, sizeof(nm), "%sShoulder", sd);
		sh = add(s, &n, nm, 1, sx * 0.05f, 0.3f, 0.0f);
		snprintf(nm, sizeof(nm), "%sArm", sd);
		arm = add(s, &n, nm, sh, sx * 0.12f, 0.0f, 0.0f);
		snprintf(nm, sizeof(nm), "%sForeArm", sd);
		fa = add(s, &n, nm, arm, sx * 0.28f, 0.0f, 0.0f);
		snprintf(nm, sizeof(nm), "%sHand", sd);
		hand = add(s, &n, nm, fa, sx * 0.25f, 0.0f, 0.0f);
		b->limb_idx[side][0] = arm;
		b->limb_idx[side][1] = fa;
		b->limb_idx[side][2] = hand;
		for (int f = 0; f < 5; f++) {
			int p = hand;

			for (int k = 1; k <= 3; k++) {
				snprintf(nm, sizeof(nm), "%sHand%s%d", sd, fing[f], k);
				p = add(s, &n, nm, p, sx * (k == 1 ? 0.08f : 0.03f), 0.0f,
				    k == 1 ? 0.04f - 0.02f * (float)f : 0.0f);
			}
		}
	}
	for (int side = 0; side < 2; side++) {
		const char *sd = side ? "Right" : "Left";
		float sx = side ? 1.0f : -1.0f;
		char nm[SKEL_NAME_MAX];
		int up, lg, ft;

		snprintf(nm, sizeof(nm), "%sUpLeg", sd);
		up = add(s, &n, nm, 0, sx * 0.1f, -0.05f, 0.0f);
		snprintf(nm, sizeof(nm), "%sLeg", sd);
		lg = add(s, &n, nm, up, 0.0f, -0.42f, 0.0f);
		snprintf(nm, sizeof(nm), "%sFoot", sd);
		ft = add(s, &n, nm, lg, 0.0f, -0.4f, 0.0f);
		snprintf(nm, sizeof(nm), "%sToeBase", sd);
		add(s, &n, nm, ft, 0.0f, -0.05f, 0.12f);
		b->limb_idx[2 + side][0] = up;
		b->limb_idx[2 + side][1] = lg;
		b->limb_idx[2 + side][2] = ft;
	}
	if (n != NJ)
		exit(1);
}

static void
euler_zxy(const float *deg, versor q)
{
	versor z, x, y, t;

	glm_quatv(z, deg[2] * PI_F / 180.0f, (vec3){0, 0, 1});
	glm_quatv(x, deg[0] * PI_F / 180.0f, (vec3){1, 0, 0});
	glm_quatv(y, deg[1] * PI_F / 180.0f, (vec3){0, 1, 0});
	glm_quat_mul(z, x, t);
	glm_quat_mul(t, y, q);
}

/* Clip data: a smooth cyclic wiggle of every joint, stored both as Euler angles (for
 * the baseline) and, through a struct bvh, as the optimised clip. */
static void
build_clip(struct bench *b)
{
	struct bvh bv;
	struct gp_error e;

	memset(&bv, 0, sizeof(bv));
	if (skel_copy(&bv.skel, &b->s) != GP_OK)
		exit(1);
	bv.nframes = NFRAMES;
	bv.frame_time = 1.0 / 60.0;
	bv.rot = calloc((size_t)NFRAMES * NJ, sizeof(*bv.rot));
	bv.pos = calloc((size_t)NFRAMES * NJ, sizeof(*bv.pos));
	if (bv.rot == NULL || bv.pos == NULL)
		exit(1);
	for (int f = 0; f < NFRAMES; f++) {
		float ph = 2.0f * PI_F * (float)f / (float)(NFRAMES - 1);

		for (int j = 0; j < NJ; j++) {
			float *eu = b->euler[f][j];

			eu[0] = 20.0f * sinf(ph + 0.3f * (float)j);
			eu[1] = 10.0f * sinf(2.0f * ph + 0.1f * (float)j);
			eu[2] = 5.0f * cosf(ph + 0.2f * (float)j);
			euler_zxy(eu, bv.rot[f * NJ + j]);
			glm_vec3_copy(b->s.offset[j], bv.pos[f * NJ + j]);
		}
		b->root_path[f][0] = 0.0f;
		b->root_path[f][1] = 0.95f + 0.02f * sinf(2.0f * ph);
		b->root_path[f][2] = 1.2f * (float)f / (float)(NFRAMES - 1);
		glm_vec3_copy(b->root_path[f], bv.pos[f * NJ]);
	}
	if (clip_from_bvh(&b->clip, &bv, &b->s, 1, "synthetic", &e) != GP_OK)
		exit(1);
	skel_free(&bv.skel);
	free(bv.rot);
	free(bv.pos);
}

static void
build(struct bench *b)
{
	uint32_t st = 42u;
	versor id;

	memset(b, 0, sizeof(*b));
	build_skel(b);
	build_clip(b);
	for (int j = 0; j < NJ; j++) {
		glm_quat_identity(b->lrot[j]);
		glm_vec3_copy(b->s.offset[j], b->lpos[j]);
	}
	skel_fk(&b->s, 0, b->lrot, b->lpos, b->wrot, b->wpos);
	glm_quat_identity(id);
	for (int l = 0; l < 4; l++)
		if (ik_two_bone_init(&b->limb[l], &b->s, b->limb_idx[l][0], b->limb_idx[l][1],
		    b->limb_idx[l][2], l < 2 ? IK_ARM : IK_LEG, b->wrot, b->wpos, id) != GP_OK)
			exit(1);
	for (int i = 0; i < NPOST; i++) {
		b->post_p[i] = b->post[i];
		for (int j = 0; j < NJ; j++) {
			vec3 ax = {rnd(&st) - 0.5f, rnd(&st) - 0.5f, rnd(&st) - 0.5f};

			glm_vec3_normalize(ax);
			glm_quatv(b->post[i][j], 0.5f * rnd(&st), ax);
		}
	}
	blend_pack(b->post_p, NPOST, NJ, b->post_packed);
	glm_vec3_copy((vec3){0.0f, 0.7f, 0.0f}, b->keys[0]);
	glm_vec3_copy((vec3){0.0f, 0.7f, 0.3f}, b->keys[1]);
	glm_vec3_copy((vec3){0.0f, 0.7f, -0.3f}, b->keys[2]);
	glm_vec3_copy((vec3){0.3f, 0.7f, 0.0f}, b->keys[3]);
	glm_vec3_copy((vec3){-0.3f, 0.7f, 0.0f}, b->keys[4]);
	for (int t = 0; t < NTARGETS; t++) {
		float a = 2.0f * PI_F * (float)t / NTARGETS;

		glm_vec3_copy((vec3){0.25f * cosf(a), 0.7f + 0.2f * sinf(a), 0.2f * sinf(2 * a)},
		    b->waist[t]);
		for (int l = 0; l < 4; l++) {
			float sx = (l & 1) ? 1.0f : -1.0f;

			if (l < 2)
				glm_vec3_copy((vec3){sx * (0.35f + 0.1f * cosf(a)),
				    1.2f + 0.15f * sinf(a), 0.25f + 0.15f * cosf(a)},
				    b->target[t][l]);
			else
				glm_vec3_copy((vec3){sx * 0.12f, 0.15f + 0.1f * sinf(a),
				    0.2f * cosf(a)}, b->target[t][l]);
		}
	}
	clip_cursor_init(&b->cur, &b->clip, b->wpos[0], b->wrot[0]);
}

/* --- the optimised pipeline, stage by stage ------------------------------------- */

static void
stage_blend(struct bench *b)
{
	float w[NPOST];

	blend_weights(b->keys, NPOST, b->waist[b->frame % NTARGETS], w);
	blend_poses_packed(b->post_packed, w, NPOST, NJ, b->lrot);
}

static void
stage_clip(struct bench *b)
{
	clip_cursor_advance(&b->cur, &b->clip, 1.0 / 60.0);
	clip_cursor_sample(&b->cur, &b->clip, b->crot, b->lpos);
	blend_pair(b->lrot, b->crot, 0.5f, NJ, b->lrot);
	b->lpos[0][0] = 0.0f; /* keep the character in place so IK targets stay useful */
	b->lpos[0][2] = 0.0f;
}

/* FK of the pose before IK: everything but the sub-trees the IK jobs recompute */
static void
stage_fk(struct bench *b)
{
	ik_pose_fk(&b->s, b->limb, 4, b->lrot, b->lpos, b->wrot, b->wpos);
}

static void
full_fk(struct bench *b)
{
	ik_subtree_fk(&b->s, 0, b->lrot, b->lpos, b->wrot, b->wpos);
}

static void
stage_ik(struct bench *b)
{
	for (int l = 0; l < 4; l++) {
		struct ik_result r;

		glm_vec3_copy(b->target[b->frame % NTARGETS][l], b->limb[l].target);
		ik_two_bone_run(&b->limb[l], &b->s, b->lrot, b->lpos, b->wrot, b->wpos, &r);
	}
}

static void
frame_fast(struct bench *b)
{
	stage_blend(b);
	stage_clip(b);
	stage_fk(b);
	stage_ik(b);
	b->sink += b->wpos[NJ - 1][1];
	b->frame++;
}

/* --- the naive baseline: what a first straightforward version does -------------- */

static void
naive_fk(struct bench *b)
{
	for (int j = 0; j < NJ; j++) {
		mat4 local;
		int p = b->s.parent[j];

		glm_quat_mat4(b->lrot[j], local);
		glm_vec3_copy(b->lpos[j], local[3]);
		if (p < 0)
			glm_mat4_copy(local, b->wmat[j]);
		else
			glm_mat4_mul(b->wmat[p], local, b->wmat[j]);
	}
}

static void
naive_ik(struct bench *b, int l)
{
	const int *ix = b->limb_idx[l];
	vec3 s, m, e, t, se, st, axis;
	versor ws, q, inv, lq;
	mat3 r3;
	float l1, l2, d, want, have, c;

	glm_vec3_copy(b->wmat[ix[0]][3], s);
	glm_vec3_copy(b->wmat[ix[1]][3], m);
	glm_vec3_copy(b->wmat[ix[2]][3], e);
	glm_vec3_copy(b->target[b->frame % NTARGETS][l], t);
	l1 = glm_vec3_distance(s, m);
	l2 = glm_vec3_distance(m, e);
	d = glm_min(glm_vec3_distance(s, t), l1 + l2 - 1e-4f);
	/* mid angle by the law of cosines, about the current bend axis */
	c = (l1 * l1 + l2 * l2 - d * d) / (2 * l1 * l2);
	want = acosf(glm_clamp(c, -1.0f, 1.0f));
	c = (l1 * l1 + l2 * l2 - glm_vec3_distance2(s, e)) / (2 * l1 * l2);
	have = acosf(glm_clamp(c, -1.0f, 1.0f));
	glm_vec3_copy(b->limb[l].mid_axis, axis);
	glm_quatv(lq, have - want, axis);
	glm_quat_mul(b->lrot[ix[1]], lq, b->lrot[ix[1]]);
	naive_fk(b);
	/* start: rotate start->end onto start->target, in the start's local frame */
	glm_vec3_copy(b->wmat[ix[2]][3], e);
	glm_vec3_sub(e, s, se);
	glm_vec3_sub(t, s, st);
	glm_vec3_normalize(se);
	glm_vec3_normalize(st);
	glm_quat_from_vecs(se, st, q);
	glm_mat4_pick3(b->wmat[ix[0]], r3);
	glm_mat3_quat(r3, ws);
	glm_quat_inv(ws, inv);
	glm_quat_mul(inv, q, lq);
	glm_quat_mul(lq, ws, lq);
	glm_quat_mul(b->lrot[ix[0]], lq, b->lrot[ix[0]]);
	naive_fk(b);
}

static void
frame_naive(struct bench *b)
{
	float w[NPOST], acc = 0.0f;
	unsigned f = b->frame % (NFRAMES - 1);

	/* blend by iterated slerp */
	blend_weights(b->keys, NPOST, b->waist[b->frame % NTARGETS], w);
	for (int j = 0; j < NJ; j++)
		glm_quat_copy(b->post[0][j], b->lrot[j]);
	acc = w[0];
	for (int i = 1; i < NPOST; i++) {
		acc += w[i];
		if (acc > 0.0f)
			for (int j = 0; j < NJ; j++)
				glm_quat_slerp(b->lrot[j], b->post[i][j], w[i] / acc, b->lrot[j]);
	}
	/* clip: Euler -> quaternion for both keys every frame, slerp, mix */
	for (int j = 0; j < NJ; j++) {
		versor q0, q1, q;

		euler_zxy(b->euler[f][j], q0);
		euler_zxy(b->euler[f + 1][j], q1);
		glm_quat_slerp(q0, q1, 0.5f, q);
		glm_quat_slerp(b->lrot[j], q, 0.5f, b->lrot[j]);
	}
	glm_vec3_copy(b->root_path[f], b->lpos[0]);
	b->lpos[0][0] = 0.0f;
	b->lpos[0][2] = 0.0f;
	naive_fk(b);
	for (int l = 0; l < 4; l++)
		naive_ik(b, l);
	b->sink += b->wmat[NJ - 1][3][1];
	b->frame++;
}

/* --- timing ---------------------------------------------------------------------- */

static double
now_ns(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int
cmp_d(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

#define NBLOCKS 2000

/* Minimum, median and p99 of per-frame ns over blocks of BLOCK calls of fn.  On a
 * shared machine the p99 mostly measures preemption; the minimum shows the floor. */
static void
measure(struct bench *b, void (*fn)(struct bench *), double *mn, double *med, double *p99)
{
	static double ns[NBLOCKS];

	for (int i = 0; i < 200; i++)
		fn(b); /* warm up */
	for (int k = 0; k < NBLOCKS; k++) {
		double t0 = now_ns();

		for (int i = 0; i < BLOCK; i++)
			fn(b);
		ns[k] = (now_ns() - t0) / BLOCK;
	}
	qsort(ns, NBLOCKS, sizeof(ns[0]), cmp_d);
	*mn = ns[0];
	*med = ns[NBLOCKS / 2];
	*p99 = ns[NBLOCKS * 99 / 100];
}

static void
ik_stage_only(struct bench *b)
{
	stage_ik(b);
	b->frame++;
}

static void
fk_stage_only(struct bench *b)
{
	full_fk(b);
}

static void
skel_fk_only(struct bench *b)
{
	skel_fk(&b->s, 0, b->lrot, b->lpos, b->wrot, b->wpos);
}

static void
blend_stage_only(struct bench *b)
{
	stage_blend(b);
	b->frame++;
}

static void
clip_stage_only(struct bench *b)
{
	stage_clip(b);
}

static const struct mode {
	const char *name;
	void (*fn)(struct bench *);
	const char *what;
} modes[] = {
	{"core", frame_fast, "whole maths step (blend + clip + FK + 4 IK)"},
	{"naive", frame_naive, "naive baseline of the same step"},
	{"ik4", ik_stage_only, "IK on 4 limbs incl. sub-tree FK"},
	{"fk50", fk_stage_only, "FK of 50 joints (ik_subtree_fk from the root)"},
	{"skelfk50", skel_fk_only, "FK of 50 joints (skel_fk)"},
	{"blend5", blend_stage_only, "5-posture weights + blend"},
	{"clip", clip_stage_only, "clip advance + sample + re-base + mix"},
};
#define NMODES (int)(sizeof(modes) / sizeof(modes[0]))

int
main(int argc, char **argv)
{
	static struct bench b;
	double mn[NMODES], med[NMODES], p99[NMODES];

	if (argc == 2 && strcmp(argv[1], "--modes") == 0) {
		for (int i = 0; i < NMODES; i++)
			printf("%s\n", modes[i].name);
		return 0;
	}
	build(&b);
	if (argc == 4 && strcmp(argv[1], "--count") == 0) {
		long n = strtol(argv[2], NULL, 10);

		for (int i = 0; i < NMODES; i++)
			if (strcmp(argv[3], modes[i].name) == 0) {
				for (long k = 0; k < n; k++)
					modes[i].fn(&b);
				return b.sink == 12345.678 ? 3 : 0;
			}
		fprintf(stderr, "bench_core: unknown mode %s\n", argv[3]);
		return 2;
	}
	if (argc != 1) {
		fprintf(stderr, "usage: bench_core [--modes | --count N MODE]\n");
		return 2;
	}
	printf("bench_core: %d joints, %d postures, %d-frame clip; ns per frame over %d blocks "
	    "of %d\n", NJ, NPOST, NFRAMES, NBLOCKS, BLOCK);
	printf("  %-9s %9s %9s %9s   %s\n", "mode", "min", "median", "p99", "what");
	for (int i = 0; i < NMODES; i++) {
		measure(&b, modes[i].fn, &mn[i], &med[i], &p99[i]);
		printf("  %-9s %9.1f %9.1f %9.1f   %s\n", modes[i].name, mn[i], med[i], p99[i],
		    modes[i].what);
	}
	printf("  ratio naive/core (median): %.2fx\n", med[1] / med[0]);
	printf("  IK per limb: %.1f ns (target <= 600)   FK 50 joints: %.1f ns (target <= 1000)\n",
	    med[2] / 4.0, med[3]);
	/* wall-clock figures: tests/bench/run reports them beside their references, never failing */
	printf("wall core.ik_per_limb %.1f <= 600 ns\n", med[2] / 4.0);
	printf("wall core.fk50 %.1f <= 1000 ns\n", med[3]);
	printf("  (checksum %.3f)\n", b.sink);
	clip_free(&b.clip);
	skel_free(&b.s);
	return 0;
}
