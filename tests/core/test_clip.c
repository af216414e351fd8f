/* SPDX-License-Identifier: MIT */
/* test_clip.c - clips (src/core/model/clip.c) built from a BVH held in memory: name remapping,
 * sampling between frames, root re-basing, cyclic accumulation without a pop. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "core/model/clip.h"
#include "core/base/err.h"
#include "core/step/map.h"

/* Character: 0 Hips, 1 Spine, 2 Head, 3 Head_End, 4 LeftUpLeg, 5 LeftLeg. */
enum { C_HIPS, C_SPINE, C_HEAD, C_HEAD_END, C_UPLEG, C_LEG, C_N };
/* Clip: 0 Hips, 1 LeftUpLeg, 2 LeftLeg, 3 Spine, 4 Tail, 5 Tail_End (same height). */
enum { B_HIPS, B_UPLEG, B_LEG, B_SPINE, B_TAIL, B_TAIL_END, B_N };

#define NF 5
#define FT 0.1

static void
set_node(struct skel *s, int i, const char *name, int parent, float x, float y, float z,
    int end)
{
	strcpy(s->name[i], name);
	s->parent[i] = parent;
	s->is_end[i] = (unsigned char)end;
	s->offset[i][0] = x;
	s->offset[i][1] = y;
	s->offset[i][2] = z;
}

static void
make_character(struct skel *s, float k)
{
	assert_int_equal(skel_alloc(s, C_N), GP_OK);
	set_node(s, C_HIPS, "Hips", -1, 0, 1.0f * k, 0, 0);
	set_node(s, C_SPINE, "Spine", 0, 0, 0.2f * k, 0, 0);
	set_node(s, C_HEAD, "Head", 1, 0, 0.3f * k, 0, 0);
	set_node(s, C_HEAD_END, "Head_End", 2, 0, 0.1f * k, 0, 1);
	set_node(s, C_UPLEG, "LeftUpLeg", 0, 0.1f * k, -0.05f * k, 0, 0);
	set_node(s, C_LEG, "LeftLeg", 4, 0, -0.45f * k, 0, 0);
}

/* A clip whose root walks +z by `step` per frame and turns by `turn` radians per frame;
 * Spine bends about x by 0.1 rad per frame; LeftUpLeg about z by -0.05 per frame. */
static void
make_bvh(struct bvh *b, int nframes, float step, float turn)
{
	memset(b, 0, sizeof(*b));
	assert_int_equal(skel_alloc(&b->skel, B_N), GP_OK);
	set_node(&b->skel, B_HIPS, "Hips", -1, 0, 1.0f, 0, 0);
	set_node(&b->skel, B_UPLEG, "LeftUpLeg", 0, 0.1f, -0.05f, 0, 0);
	set_node(&b->skel, B_LEG, "LeftLeg", 1, 0, -0.45f, 0, 0);
	set_node(&b->skel, B_SPINE, "Spine", 0, 0, 0.2f, 0, 0);
	set_node(&b->skel, B_TAIL, "Tail", 3, 0, 0.3f, 0, 0);
	set_node(&b->skel, B_TAIL_END, "Tail_End", 4, 0, 0.1f, 0, 1);
	b->nframes = nframes;
	b->frame_time = FT;
	b->rot = calloc((size_t)nframes * B_N, sizeof(*b->rot));
	b->pos = calloc((size_t)nframes * B_N, sizeof(*b->pos));
	assert_non_null(b->rot);
	assert_non_null(b->pos);
	for (int f = 0; f < nframes; f++) {
		versor *r = b->rot + f * B_N;
		vec3 *p = b->pos + f * B_N;
		float h = turn * (float)f;

		for (int i = 0; i < B_N; i++) {
			glm_quat_identity(r[i]);
			glm_vec3_copy(b->skel.offset[i], p[i]);
		}
		glm_quatv(r[B_HIPS], h, (vec3){0, 1, 0});
		/* the root path: forward along the turning heading (a circle arc) */
		p[B_HIPS][0] = 0.0f;
		p[B_HIPS][2] = 0.0f;
		for (int g = 0; g < f; g++) {
			p[B_HIPS][0] += step * sinf(turn * (float)g);
			p[B_HIPS][2] += step * cosf(turn * (float)g);
		}
		p[B_HIPS][1] = 0.95f + 0.01f * (float)f;
		glm_quatv(r[B_SPINE], 0.1f * (float)f, (vec3){1, 0, 0});
		glm_quatv(r[B_UPLEG], -0.05f * (float)f, (vec3){0, 0, 1});
	}
}

static void
free_bvh(struct bvh *b)
{
	skel_free(&b->skel);
	free(b->rot);
	free(b->pos);
}

static void
test_build(void **state)
{
	struct skel chr;
	struct bvh b;
	struct clip c;
	struct gp_error e;

	(void)state;
	make_character(&chr, 1.0f);
	make_bvh(&b, NF, 0.1f, 0.0f);
	assert_int_equal(clip_from_bvh(&c, &b, &chr, 0, "walk.bvh", &e), GP_OK);
	assert_int_equal(c.nmap, 4);
	assert_int_equal(c.node[0], C_HIPS);
	assert_int_equal(c.root, C_HIPS);
	assert_int_equal(c.nframes, NF);
	assert_float_equal(c.length, 0.4, 1e-12);
	clip_free(&c);
	/* no name in common */
	strcpy(b.skel.name[B_HIPS], "Root");
	strcpy(b.skel.name[B_UPLEG], "a");
	strcpy(b.skel.name[B_LEG], "b");
	strcpy(b.skel.name[B_SPINE], "c");
	assert_int_equal(clip_from_bvh(&c, &b, &chr, 0, "odd.bvh", &e), GP_EINVAL);
	assert_string_equal(e.file, "odd.bvh");
	assert_true(strstr(e.msg, "Root") != NULL);
	assert_null(c.rot);
	free_bvh(&b);
	/* no frames */
	make_bvh(&b, NF, 0.1f, 0.0f);
	b.nframes = 0;
	assert_int_equal(clip_from_bvh(&c, &b, &chr, 0, "empty.bvh", &e), GP_EINVAL);
	free_bvh(&b);
	skel_free(&chr);
}

static void
test_sample(void **state)
{
	struct skel chr;
	struct bvh b;
	struct clip c;
	versor lrot[C_N];
	vec3 lpos[C_N];

	(void)state;
	make_character(&chr, 1.0f);
	make_bvh(&b, NF, 0.1f, 0.0f);
	/* a frame stored with the other sign must not make the blend take the long way */
	glm_vec4_negate(b.rot[2 * B_N + B_SPINE]);
	assert_int_equal(clip_from_bvh(&c, &b, &chr, 0, "walk.bvh", NULL), GP_OK);
	for (int i = 0; i < C_N; i++) {
		glm_quat_init(lrot[i], 0.5f, 0.5f, 0.5f, 0.5f); /* sentinel */
		glm_vec3_copy(chr.offset[i], lpos[i]);
	}
	for (int f = 0; f < NF; f++) {
		clip_sample(&c, (double)f * FT, lrot, lpos);
		assert_true(fabsf(glm_quat_dot(lrot[C_SPINE], b.rot[f * B_N + B_SPINE])) >
		    1.0f - 1e-6f);
		assert_float_equal(lpos[C_HIPS][2], 0.1f * (float)f, 1e-5);
	}
	/* halfway between frames 1 and 2: rotations about one axis give the mean angle */
	clip_sample(&c, 0.15, lrot, lpos);
	assert_float_equal(fabsf(lrot[C_SPINE][0]), sinf(0.075f), 1e-5);
	assert_float_equal(fabsf(lrot[C_UPLEG][2]), sinf(0.0375f), 1e-5);
	assert_float_equal(lpos[C_HIPS][2], 0.15f, 1e-5);
	assert_float_equal(lpos[C_HIPS][1], 0.965f, 1e-5);
	/* joints the clip does not name, and the non-root translations, are untouched */
	assert_true(lrot[C_HEAD][0] == 0.5f && lrot[C_HEAD][3] == 0.5f);
	assert_true(glm_vec3_eqv(lpos[C_SPINE], chr.offset[C_SPINE]));
	/* clamped times, NaN included */
	clip_sample(&c, -1.0, lrot, lpos);
	assert_float_equal(lpos[C_HIPS][2], 0.0f, 1e-6);
	clip_sample(&c, 99.0, lrot, lpos);
	assert_float_equal(lpos[C_HIPS][2], 0.4f, 1e-5);
	clip_sample(&c, NAN, lrot, lpos);
	assert_float_equal(lpos[C_HIPS][2], 0.0f, 1e-6);
	clip_free(&c);
	free_bvh(&b);
	skel_free(&chr);
}

static void
test_scale(void **state)
{
	struct skel chr;
	struct bvh b;
	struct clip c;
	versor lrot[C_N];
	vec3 lpos[C_N];

	(void)state;
	make_character(&chr, 2.0f); /* twice as tall */
	make_bvh(&b, NF, 0.1f, 0.0f);
	assert_int_equal(clip_from_bvh(&c, &b, &chr, 0, "walk.bvh", NULL), GP_OK);
	clip_sample(&c, 0.4, lrot, lpos);
	assert_float_equal(lpos[C_HIPS][2], 0.8f, 1e-5);
	assert_float_equal(lpos[C_HIPS][1], 2.0f * 0.99f, 1e-5);
	clip_free(&c);
	free_bvh(&b);
	skel_free(&chr);
}

static void
test_rebase(void **state)
{
	struct skel chr;
	struct bvh b;
	struct clip c;
	struct clip_cursor cur;
	versor lrot[C_N], prot;
	vec3 lpos[C_N], pelvis = {2.0f, 0.7f, 3.0f};

	(void)state;
	make_character(&chr, 1.0f);
	make_bvh(&b, NF, 0.1f, 0.0f);
	/* the clip itself starts turned by 0.3 rad and away from the origin */
	for (int f = 0; f < NF; f++) {
		versor t, q;

		glm_quatv(t, 0.3f, (vec3){0, 1, 0});
		glm_quat_mul(t, b.rot[f * B_N], q);
		glm_quat_copy(q, b.rot[f * B_N]);
		glm_quat_rotatev(t, b.pos[f * B_N], b.pos[f * B_N]);
		b.pos[f * B_N][0] += 5.0f;
	}
	assert_int_equal(clip_from_bvh(&c, &b, &chr, 0, "walk.bvh", NULL), GP_OK);
	glm_quatv(prot, (float)M_PI / 2.0f, (vec3){0, 1, 0});
	clip_cursor_init(&cur, &c, pelvis, prot);
	for (int i = 0; i < C_N; i++) {
		glm_quat_identity(lrot[i]);
		glm_vec3_copy(chr.offset[i], lpos[i]);
	}
	clip_cursor_sample(&cur, &c, lrot, lpos);
	/* frame 0 starts under the pelvis, facing the character's heading, at clip height */
	assert_float_equal(lpos[C_HIPS][0], 2.0f, 1e-5);
	assert_float_equal(lpos[C_HIPS][2], 3.0f, 1e-5);
	assert_float_equal(lpos[C_HIPS][1], 0.95f, 1e-5);
	assert_float_equal(map_yaw(lrot[C_HIPS]), (float)M_PI / 2.0f, 1e-5);
	/* walking forward 0.4 m in the clip is walking forward for the character: +x */
	assert_int_equal(clip_cursor_advance(&cur, &c, 0.4), 1);
	clip_cursor_sample(&cur, &c, lrot, lpos);
	assert_float_equal(lpos[C_HIPS][0], 2.4f, 1e-5);
	assert_float_equal(lpos[C_HIPS][2], 3.0f, 1e-5);
	/* backward to the start: the end flag again, and the start pose */
	assert_int_equal(clip_cursor_advance(&cur, &c, -0.25), 0);
	assert_int_equal(clip_cursor_advance(&cur, &c, -0.25), 1);
	assert_true(cur.t == 0.0);
	clip_free(&c);
	free_bvh(&b);
	skel_free(&chr);
}

/* A turning walk cycle: the root path over many cycles is continuous (no pop at the
 * wraps), turns on by the same amount each cycle, and reverses exactly. */
static void
test_cyclic(void **state)
{
	struct skel chr;
	struct bvh b;
	struct clip c;
	struct clip_cursor cur;
	versor lrot[C_N], prot, prev_rot;
	vec3 lpos[C_N], pelvis = {0.0f, 0.9f, 0.0f}, prev;
	const double dt = 1.0 / 60.0;
	float worst = 0.0f, worst_rot = 0.0f;
	int steps = 0;

	(void)state;
	make_character(&chr, 1.0f);
	make_bvh(&b, 9, 0.1f, 0.05f);
	/* close the loop: the last frame's pose is the first's (the height bob returns) */
	for (int f = 0; f <= 8; f++)
		b.pos[f * B_N][1] = 0.95f + 0.02f * sinf(2.0f * (float)M_PI * (float)f / 8.0f);
	for (int i = 1; i < B_N; i++)
		glm_quat_copy(b.rot[i], b.rot[8 * B_N + i]);
	assert_int_equal(clip_from_bvh(&c, &b, &chr, 1, "walk.bvh", NULL), GP_OK);
	assert_float_equal(c.cycle_rot[1], sinf(0.2f), 1e-5);
	glm_quat_identity(prot);
	clip_cursor_init(&cur, &c, pelvis, prot);
	for (int i = 0; i < C_N; i++) {
		glm_quat_identity(lrot[i]);
		glm_vec3_copy(chr.offset[i], lpos[i]);
	}
	clip_cursor_sample(&cur, &c, lrot, lpos);
	glm_vec3_copy(lpos[C_HIPS], prev);
	glm_quat_copy(lrot[C_HIPS], prev_rot);
	while (cur.cycle < 4) {
		float jump;

		assert_int_equal(clip_cursor_advance(&cur, &c, dt), 0);
		clip_cursor_sample(&cur, &c, lrot, lpos);
		jump = glm_vec3_distance(prev, lpos[C_HIPS]);
		worst = jump > worst ? jump : worst;
		jump = 1.0f - fabsf(glm_quat_dot(prev_rot, lrot[C_HIPS]));
		worst_rot = jump > worst_rot ? jump : worst_rot;
		glm_vec3_copy(lpos[C_HIPS], prev);
		glm_quat_copy(lrot[C_HIPS], prev_rot);
		steps++;
	}
	/* speed is 1 m/s: at most ~1/60 m per step (plus the height bob), never a pop */
	assert_true(worst < 0.02f);
	assert_true(worst_rot < 1e-4f);
	assert_true(cur.t < c.length);
	/* four cycles turned the heading by 4 * 8 * 0.05 rad */
	assert_float_equal(map_yaw(cur.basis.rot), 1.6f, 1e-4);
	/* and playing backward across the same wraps comes home */
	for (int i = 0; i < steps; i++)
		clip_cursor_advance(&cur, &c, -dt);
	/* (rounding may leave it just before the start, at the end of cycle -1: the same
	 * place, since the cycles join without a pop) */
	assert_true(cur.cycle == 0 || cur.cycle == -1);
	clip_cursor_sample(&cur, &c, lrot, lpos);
	assert_true(glm_vec3_distance(lpos[C_HIPS], (vec3){0.0f, 0.95f, 0.0f}) < 1e-4f);
	/* a hostile dt stays finite and in range */
	clip_cursor_advance(&cur, &c, 1e12);
	assert_true(cur.t >= 0.0 && cur.t < c.length);
	clip_cursor_advance(&cur, &c, NAN);
	assert_true(cur.t >= 0.0 && cur.t < c.length);
	clip_free(&c);
	free_bvh(&b);
	skel_free(&chr);
}

/* A real file (SHARED fixtures): a clip built onto the file's own skeleton reproduces
 * every frame, and onto a Hips-rooted character its root follows the file's Hips
 * (whose parent "joint_Root" carries motion too), checked against skel_fk. */
static void
test_fixture(void **state)
{
	const char *shared = getenv("SHARED");
	char path[1024];
	struct bvh b;
	struct bvh_opts o = {0.0, 'y', 0};
	struct gp_error e;
	struct clip c, ch;
	struct skel chr;
	versor *lrot, *wrot;
	vec3 *lpos, *wpos;
	int hips;

	(void)state;
	if (shared == NULL || shared[0] == '\0') {
		print_message("SKIP: SHARED is not set (no fixtures)\n");
		skip();
	}
	snprintf(path, sizeof(path), "%s/fixtures/bvh/bnr1_walk_normal_002.bvh", shared);
	assert_int_equal(bvh_load(path, &o, &b, &e), GP_OK);
	hips = skel_find(&b.skel, "Hips");
	assert_true(hips > 0);
	assert_int_equal(clip_from_bvh(&c, &b, &b.skel, 0, path, &e), GP_OK);
	lrot = calloc((size_t)b.skel.n, sizeof(*lrot));
	wrot = calloc((size_t)b.skel.n, sizeof(*wrot));
	lpos = calloc((size_t)b.skel.n, sizeof(*lpos));
	wpos = calloc((size_t)b.skel.n, sizeof(*wpos));
	assert_true(lrot && wrot && lpos && wpos);
	for (int f = 0; f < b.nframes; f += 7) {
		clip_sample(&c, (double)f * b.frame_time, lrot, lpos);
		for (int i = 0; i < b.skel.n; i++)
			if (!b.skel.is_end[i])
				assert_true(fabsf(glm_quat_dot(lrot[i], b.rot[f * b.skel.n + i])) >
				    1.0f - 1e-5f);
		assert_true(glm_vec3_distance(lpos[0], b.pos[f * b.skel.n]) < 1e-5f);
	}
	/* a character rooted at Hips, with a few of the file's joints */
	assert_int_equal(skel_alloc(&chr, 3), GP_OK);
	set_node(&chr, 0, "Hips", -1, 0, 0.9f, 0, 0);
	set_node(&chr, 1, "Spine", 0, 0, 0.1f, 0, 0);
	set_node(&chr, 2, "Nothing", 1, 0, 0.1f, 0, 0);
	assert_int_equal(clip_from_bvh(&ch, &b, &chr, 0, path, &e), GP_OK);
	assert_int_equal(ch.nmap, 2);
	for (int f = 0; f < b.nframes; f += 11) {
		versor cr[3];
		vec3 cp[3];
		float k;

		skel_fk(&b.skel, 0, b.rot + f * b.skel.n, b.pos + f * b.skel.n, wrot, wpos);
		clip_sample(&ch, (double)f * b.frame_time, cr, cp);
		assert_true(fabsf(glm_quat_dot(cr[0], wrot[hips])) > 1.0f - 1e-5f);
		/* the root path is scaled by the height ratio: compare directions and size */
		k = glm_vec3_norm(cp[0]) / glm_vec3_norm(wpos[hips]);
		assert_true(glm_vec3_distance((vec3){cp[0][0] / k, cp[0][1] / k, cp[0][2] / k},
		    wpos[hips]) < 1e-4f);
	}
	free(lrot);
	free(wrot);
	free(lpos);
	free(wpos);
	clip_free(&ch);
	clip_free(&c);
	skel_free(&chr);
	bvh_free(&b);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_build),
		cmocka_unit_test(test_sample),
		cmocka_unit_test(test_scale),
		cmocka_unit_test(test_rebase),
		cmocka_unit_test(test_cyclic),
		cmocka_unit_test(test_fixture),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
