/* SPDX-License-Identifier: MIT */
/* test_export.c - a performance baked to BVH (src/output/export.c + bvh_save), read back,
 * gives every joint within 1 mm of the replay's pose at every frame. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "core/format/config.h"
#include "core/step/ctl.h"
#include "core/base/paths.h"
#include "core/step/replay.h"
#include "core/format/trace.h"
#include "output/export.h"

struct fixture {
	struct trace tr;
	struct gp_config cfg;
	struct ctl_model *model;
	struct ctl_state *state;
	struct replay rp;
	struct ctl_pose pose;
	struct ctl_view view;
	vec3 *want;            /* [frames * n] world positions the replay produced */
};

static void
step(void *ctx, const struct glove_sample *const glove[2], double dt, struct ctl_pose *pose,
    struct ctl_view *view)
{
	struct fixture *fx = ctx;

	ctl_step(fx->model, fx->state, glove, dt, pose, view);
}

static int
open_fixture(struct fixture *fx, const char *trace, float rate)
{
	char dir[CFG_PATH_MAX];
	struct gp_error e;

	memset(fx, 0, sizeof(*fx));
	if (access("data/character.bvh", R_OK) == 0)
		setenv("GLOVEPUP_DATADIR", "data", 1);
	assert_int_equal(gp_datadir(dir, sizeof(dir)), 0);
	assert_int_equal(trace_load(trace, &fx->tr, &e), 0);
	config_defaults(&fx->cfg);
	assert_int_equal(trace_apply_config(&fx->tr, &fx->cfg, &e), 0);
	if (rate > 0)
		fx->cfg.replay_rate = rate;
	assert_int_equal(ctl_model_load(&fx->model, &fx->cfg, dir, &e), 0);
	fx->state = ctl_state_new(fx->model);
	assert_non_null(fx->state);
	assert_int_equal(replay_init(&fx->rp, &fx->tr, ctl_model_skel(fx->model), &fx->cfg, 0,
	    &e), 0);
	return 0;
}

static void
close_fixture(struct fixture *fx)
{
	free(fx->want);
	replay_free(&fx->rp);
	ctl_state_free(fx->state);
	ctl_model_free(fx->model);
	trace_free(&fx->tr);
}

static void
roundtrip(const char *trace, float rate)
{
	static struct fixture fx;
	const struct skel *sk;
	struct bvh b, back;
	struct gp_error e;
	char path[] = "/tmp/glovepup-export-XXXXXX";
	long f = 0;
	int fd, n;
	double worst = 0.0;
	static versor wrot[CTL_MAX_NODES];
	static vec3 wpos[CTL_MAX_NODES];

	open_fixture(&fx, trace, rate);
	sk = ctl_model_skel(fx.model);
	n = sk->n;
	fx.want = calloc((size_t)fx.rp.nframes * (size_t)n, sizeof(*fx.want));
	assert_non_null(fx.want);
	assert_int_equal(export_init(&b, sk, fx.rp.dt, fx.rp.nframes, &e), 0);
	while (replay_frame(&fx.rp, step, &fx, &fx.pose, &fx.view)) {
		memcpy(fx.want + f * n, fx.pose.wpos, (size_t)n * sizeof(vec3));
		export_frame(&b, f++, &fx.pose);
	}
	assert_int_equal(f, fx.rp.nframes);
	fd = mkstemp(path);
	assert_true(fd >= 0);
	close(fd);
	assert_int_equal(bvh_save(path, &b, 1.0, &e), 0);
	assert_int_equal(bvh_load(path, NULL, &back, &e), 0);
	unlink(path);
	assert_int_equal(back.nframes, f);
	assert_int_equal(back.skel.n, n);
	assert_float_equal(back.frame_time, fx.rp.dt, 1e-9);
	assert_float_equal(back.scale, 1.0, 0);
	for (long k = 0; k < f; k++) {
		skel_fk(&back.skel, 0, back.rot + k * n, back.pos + k * n, wrot, wpos);
		for (int i = 0; i < n; i++) {
			double d = glm_vec3_distance(wpos[i], fx.want[k * n + i]);

			if (d > worst)
				worst = d;
		}
	}
	print_message("%s at %g Hz: %ld frames, worst joint error %.6f m\n", trace,
	    fx.rp.rate, f, worst);
	assert_true(worst <= 0.001);
	bvh_free(&b);
	bvh_free(&back);
	close_fixture(&fx);
}

static void
test_walk_roundtrip(void **state)
{
	(void)state;
	roundtrip("traces/motion-walk.trace", 0);
}

static void
test_waist_roundtrip_30hz(void **state)
{
	(void)state;
	roundtrip("traces/key-postures.trace", 30);
}

static void
test_init_errors(void **state)
{
	struct skel sk;
	struct bvh b;
	struct gp_error e;

	(void)state;
	assert_int_equal(skel_alloc(&sk, 2), 0);
	sk.parent[0] = -1;
	sk.parent[1] = 0;
	sk.is_end[1] = 1;
	assert_int_equal(export_init(&b, &sk, 0.0, 10, &e), GP_EINVAL);
	assert_int_equal(export_init(&b, &sk, 1.0 / 60, 0, &e), GP_EINVAL);
	assert_int_equal(export_init(&b, &sk, 1.0 / 60, 3, &e), 0);
	assert_int_equal(b.nchan[0], 6);
	assert_int_equal(b.nchan[1], 0);
	assert_int_equal(b.nchannels, 6);
	export_truncate(&b, 2);
	assert_int_equal(b.nframes, 2);
	bvh_free(&b);
	skel_free(&sk);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_walk_roundtrip),
		cmocka_unit_test(test_waist_roundtrip_30hz),
		cmocka_unit_test(test_init_errors),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
