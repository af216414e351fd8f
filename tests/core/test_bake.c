/* SPDX-License-Identifier: MIT */
/* test_bake.c - the built-in data (gen/baked.c, core/model/bake.h) against data/ parsed now:
 * the same character, postures and clips bit for bit, the input hash of today's files,
 * the format check, and the clip loading beside it (a user's row parsed, one file under
 * two spellings loaded once, motion.max_clip_bytes).  Run from the source tree (make
 * check does); SKIPs without data/. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "core/model/bake.h"
#include "core/format/config.h"
#include "core/step/ctl_int.h"
#include "core/base/file.h"

static void
need_data(void)
{
	if (access("data/character.bvh", R_OK) != 0) {
		print_message("SKIP: data/character.bvh not found from the current directory\n");
		skip();
	}
}

static struct ctl_model *
load(const struct gp_config *cfg, const struct bake *bk)
{
	struct ctl_model *m = NULL;
	struct gp_error err;
	int rc = ctl_model_load_baked(&m, cfg, "data", bk, &err);

	if (rc != GP_OK)
		fail_msg("ctl_model_load_baked: %s (%s:%d)", err.msg, err.file, err.line);
	return m;
}

static void
same_clip(const struct clip *a, const struct clip *b)
{
	size_t nrot = (size_t)a->nframes * (size_t)a->nmap;

	assert_int_equal(a->nframes, b->nframes);
	assert_int_equal(a->nmap, b->nmap);
	assert_int_equal(a->n, b->n);
	assert_int_equal(a->root, b->root);
	assert_int_equal(a->cyclic, b->cyclic);
	assert_memory_equal(&a->frame_time, &b->frame_time, sizeof(double));
	assert_memory_equal(&a->length, &b->length, sizeof(double));
	assert_memory_equal(a->node, b->node, (size_t)a->nmap * sizeof(*a->node));
	assert_memory_equal(a->rot, b->rot, nrot * sizeof(*a->rot));
	assert_memory_equal(a->root_pos, b->root_pos, (size_t)a->nframes * sizeof(vec3));
	assert_memory_equal(a->root0, b->root0, sizeof(vec3));
	assert_memory_equal(a->yaw0, b->yaw0, sizeof(versor));
	assert_memory_equal(a->cycle_rot, b->cycle_rot, sizeof(versor));
	assert_memory_equal(a->cycle_pos, b->cycle_pos, sizeof(vec3));
}

/* The whole model, field by field where it holds pointers, bit for bit elsewhere. */
static void
same_model(const struct ctl_model *a, const struct ctl_model *b)
{
	size_t n = (size_t)a->n;

	assert_int_equal(a->n, b->n);
	assert_int_equal(a->skel.n, b->skel.n);
	assert_memory_equal(a->skel.parent, b->skel.parent, n * sizeof(int));
	assert_memory_equal(a->skel.is_end, b->skel.is_end, n);
	assert_memory_equal(a->skel.name, b->skel.name, n * SKEL_NAME_MAX);
	assert_memory_equal(a->skel.offset, b->skel.offset, n * sizeof(vec3));
	assert_memory_equal(a->rest_lpos, b->rest_lpos, sizeof(a->rest_lpos));
	assert_memory_equal(a->posture, b->posture, sizeof(a->posture));
	assert_memory_equal(a->pvar_packed, b->pvar_packed, sizeof(a->pvar_packed));
	assert_memory_equal(a->ik, b->ik, sizeof(a->ik));
	assert_string_equal(a->warning, b->warning);
	assert_int_equal(a->nclips, b->nclips);
	for (int i = 0; i < a->nclips; i++)
		same_clip(&a->clip[i], &b->clip[i]);
}

static void
test_baked_equal_parsed(void **state)
{
	struct gp_config cfg;
	struct ctl_model *parsed, *baked;

	(void)state;
	need_data();
	config_defaults(&cfg);
	parsed = load(&cfg, NULL);
	baked = load(&cfg, &gp_baked);
	assert_int_equal(baked->nclips, cfg.nmotions);
	/* every row came from the built-in data, none from a file */
	for (int i = 0; i < baked->nclips; i++) {
		assert_true(baked->clip[i].lent);
		assert_false(parsed->clip[i].lent);
	}
	same_model(parsed, baked);
	ctl_model_free(parsed);
	ctl_model_free(baked);
}

/* The hash gen/baked.c carries is that of the files data/ holds now: a baked.o older
 * than an edit of data/ (make not re-run) fails here. */
static void
test_hash_of_inputs(void **state)
{
	uint64_t h = BAKE_HASH_SEED;
	const char *p = gp_baked.inputs;
	int files = 0;

	(void)state;
	need_data();
	assert_int_equal(gp_baked.format, BAKE_FORMAT);
	assert_int_equal(gp_baked.size, sizeof(struct bake));
	assert_int_equal(gp_baked.clip_size, sizeof(struct bake_clip));
	while (*p != '\0') {
		const char *nl = strchr(p, '\n');
		char rel[256], path[300], *text;
		size_t len;
		struct gp_error err;

		assert_non_null(nl);
		assert_true((size_t)(nl - p) < sizeof(rel));
		memcpy(rel, p, (size_t)(nl - p));
		rel[nl - p] = '\0';
		snprintf(path, sizeof(path), "data/%s", rel);
		assert_int_equal(gp_file_read(path, BVH_MAX_FILE_BYTES, &text, &len, &err), GP_OK);
		h = bake_hash(h, rel, strlen(rel) + 1);
		h = bake_hash(h, text, len);
		free(text);
		files++;
		p = nl + 1;
	}
	/* the character, five postures and the ten clips of the default table */
	assert_int_equal(files, 16);
	assert_true(h == gp_baked.input_hash);
}

/* Data of another format are refused, never read. */
static void
test_stale_format(void **state)
{
	struct gp_config cfg;
	struct bake old = gp_baked;
	struct ctl_model *m = NULL;
	struct gp_error err;

	(void)state;
	config_defaults(&cfg);
	old.format = BAKE_FORMAT + 1;
	assert_int_equal(ctl_model_load_baked(&m, &cfg, "data", &old, &err), GP_EINVAL);
	assert_null(m);
	assert_non_null(strstr(err.msg, "stale"));
	old = gp_baked;
	old.clip_size--;
	assert_int_equal(ctl_model_load_baked(&m, &cfg, "data", &old, &err), GP_EINVAL);
}

/* A row a user changed is parsed from its file (and equals what parsing gives); the
 * rows left as built stay built in. */
static void
test_user_rows_parsed(void **state)
{
	struct gp_config cfg;
	struct gp_error err;
	struct ctl_model *parsed, *baked;
	int walk = -1;

	(void)state;
	need_data();
	config_defaults(&cfg);
	assert_int_equal(config_set(&cfg, "motion.walk.cyclic", "no", "t.conf", 1, &err), 0);
	assert_int_equal(config_set(&cfg, "motion.jump.clip", "data/motions/duck.bvh", "t.conf",
	    2, &err), 0);
	parsed = load(&cfg, NULL);
	baked = load(&cfg, &gp_baked);
	for (int i = 0; i < cfg.nmotions; i++) {
		int user = strcmp(cfg.motion[i].name, "walk") == 0 ||
		    strcmp(cfg.motion[i].name, "jump") == 0;

		if (strcmp(cfg.motion[i].name, "walk") == 0)
			walk = i;
		assert_int_equal(baked->clip[i].lent, !user);
	}
	assert_true(walk >= 0);
	assert_int_equal(baked->clip[walk].cyclic, 0);
	same_model(parsed, baked);
	ctl_model_free(parsed);
	ctl_model_free(baked);
}

/* One file named two ways loads once; the bytes limit counts it once and names its key. */
static void
test_one_file_once(void **state)
{
	struct gp_config cfg;
	struct gp_error err;
	struct ctl_model *m = NULL;
	char *text;
	size_t len;
	int a = -1, b = -1;

	(void)state;
	need_data();
	assert_int_equal(gp_file_read("data/motions/duck.bvh", BVH_MAX_FILE_BYTES, &text, &len,
	    &err), GP_OK);
	free(text);
	config_defaults(&cfg);
	assert_int_equal(config_set(&cfg, "motion.step_left.clip", "data/motions/duck.bvh",
	    "t.conf", 1, &err), 0);
	assert_int_equal(config_set(&cfg, "motion.step_right.clip",
	    "./data/postures/../motions//duck.bvh", "t.conf", 2, &err), 0);
	for (int i = 0; i < cfg.nmotions; i++) {
		if (strcmp(cfg.motion[i].name, "step_left") == 0)
			a = i;
		if (strcmp(cfg.motion[i].name, "step_right") == 0)
			b = i;
	}
	assert_true(a >= 0 && b >= 0);
	/* room for the one file, not for two */
	cfg.max_clip_bytes = (double)len + (double)len / 2;
	m = load(&cfg, &gp_baked);
	/* the first row to name it loads it, the other shares it */
	assert_false(m->clip[a < b ? a : b].lent);
	assert_true(m->clip[a < b ? b : a].lent);
	assert_ptr_equal(m->clip[a].rot, m->clip[b].rot);
	ctl_model_free(m);
	/* a different file on top passes the limit */
	assert_int_equal(config_set(&cfg, "motion.jump.clip", "data/motions/jump.bvh",
	    "t.conf", 3, &err), 0);
	cfg.max_clip_bytes = (double)len + 10.0;
	assert_int_equal(ctl_model_load_baked(&m, &cfg, "data", &gp_baked, &err), GP_ELIMIT);
	assert_null(m);
	assert_string_equal(err.key, "motion.max_clip_bytes");
	assert_non_null(strstr(err.msg, "motion.max_clip_bytes"));
	assert_string_equal(err.file, "t.conf");
	assert_int_equal(err.line, 3);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_baked_equal_parsed),
		cmocka_unit_test(test_hash_of_inputs),
		cmocka_unit_test(test_stale_format),
		cmocka_unit_test(test_user_rows_parsed),
		cmocka_unit_test(test_one_file_once),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
