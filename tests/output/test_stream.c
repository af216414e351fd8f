/* SPDX-License-Identifier: MIT */
/* test_stream.c - the --vmc/--osc streams of a 10,000-frame replay, received by a liblo
 * server in the same process: every frame arrives, whole, and carries the replay's
 * values.  The receiver drains its socket after each frame, so the kernel's buffer can
 * never be what loses a frame: a missing one is the sender's fault. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include <lo/lo.h>

#include "core/format/config.h"
#include "core/step/ctl.h"
#include "core/base/paths.h"
#include "core/step/replay.h"
#include "core/format/trace.h"
#include "output/stream.h"

struct counts {
	long ok, t, root, bones, glove[2], state;
	float last_t, root_pos[3];
	int bad_types;
};

static int
on_msg(const char *path, const char *types, lo_arg **argv, int argc, lo_message m, void *ud)
{
	struct counts *c = ud;

	(void)m;
	if (strcmp(path, "/VMC/Ext/OK") == 0) {
		c->ok++;
		c->bad_types += strcmp(types, "iiii") != 0;
	} else if (strcmp(path, "/VMC/Ext/T") == 0) {
		c->t++;
		c->bad_types += strcmp(types, "f") != 0;
		if (argc == 1)
			memcpy(&c->last_t, (void *)argv[0], sizeof(float));
	} else if (strcmp(path, "/VMC/Ext/Root/Pos") == 0) {
		c->root++;
		c->bad_types += strcmp(types, "sfffffff") != 0;
		for (int k = 0; k < 3 && argc == 8; k++)
			memcpy(&c->root_pos[k], (void *)argv[1 + k], sizeof(float));
	} else if (strcmp(path, "/VMC/Ext/Bone/Pos") == 0) {
		c->bones++;
		c->bad_types += strcmp(types, "sfffffff") != 0;
	} else if (strcmp(path, "/glovepup/glove/L") == 0) {
		c->glove[0]++;
	} else if (strcmp(path, "/glovepup/glove/R") == 0) {
		c->glove[1]++;
	} else if (strcmp(path, "/glovepup/state") == 0) {
		c->state++;
		c->bad_types += strcmp(types, "ssssssf") != 0;
	}
	return 0;
}

struct fixture {
	struct trace tr;
	struct gp_config cfg;
	struct ctl_model *model;
	struct ctl_state *state;
	struct replay rp;
	struct ctl_pose pose;
	struct ctl_view view;
};

static void
step(void *ctx, const struct glove_sample *const glove[2], double dt, struct ctl_pose *pose,
    struct ctl_view *view)
{
	struct fixture *fx = ctx;

	ctl_step(fx->model, fx->state, glove, dt, pose, view);
}

/* 10,000 frames at 60 Hz (the last frame is the first at or past t = 166.66), both index
 * fingers bent so both arms follow hands that move every 20 s. */
static void
make_trace(char *buf, size_t n)
{
	size_t o = (size_t)snprintf(buf, n, "glovepup-trace 1\n");

	for (int k = 0; k < 9; k++)
		o += (size_t)snprintf(buf + o, n - o,
		    "%d L -0.0%d 0.05 -0.6%d 0 0 0 0 0.8 0 0 0\n%d R 0.0%d 0.0%d -0.65 0 0 0 0 0.8 0.3 0 0\n",
		    k * 20, k % 3, k % 3, k * 20, k % 3, k % 3);
	snprintf(buf + o, n - o, "@expect 166.66 control=position\n");
}

static void
test_10000_frames_nothing_lost(void **state)
{
	static struct fixture fx;
	static char text[4096];
	struct counts *c = calloc(1, sizeof(*c));
	char dir[CFG_PATH_MAX], hp[64];
	struct stream_opts so = { .vmc_bundle = 1 };
	struct out_stream st;
	struct gp_error e;
	lo_server srv;
	long frames = 0, mism = 0;

	(void)state;
	if (access("data/character.bvh", R_OK) == 0)
		setenv("GLOVEPUP_DATADIR", "data", 1);
	assert_int_equal(gp_datadir(dir, sizeof(dir)), 0);
	make_trace(text, sizeof(text));
	assert_int_equal(trace_parse(text, strlen(text), "stream.trace", &fx.tr, &e), 0);
	config_defaults(&fx.cfg);
	assert_int_equal(ctl_model_load(&fx.model, &fx.cfg, dir, &e), 0);
	fx.state = ctl_state_new(fx.model);
	assert_int_equal(replay_init(&fx.rp, &fx.tr, ctl_model_skel(fx.model), &fx.cfg, 0, &e), 0);
	assert_int_equal(fx.rp.nframes, 10000);

	srv = lo_server_new_with_proto(NULL, LO_UDP, NULL);
	assert_non_null(srv);
	lo_server_add_method(srv, NULL, NULL, on_msg, c);
	snprintf(hp, sizeof(hp), "127.0.0.1:%d", lo_server_get_port(srv));
	so.vmc = hp;
	so.osc = hp;
	assert_int_equal(out_stream_open(&st, &so, ctl_model_skel(fx.model), 0, &e), 0);
	while (replay_frame(&fx.rp, step, &fx, &fx.pose, &fx.view)) {
		double t = replay_time(&fx.rp, fx.rp.frame);
		int root = 0;

		out_stream_frame(&st, t, fx.rp.glove, &fx.pose, &fx.view);
		frames++;
		while (lo_server_recv_noblock(srv, 0) > 0)
			;
		/* the frame just sent is the newest received */
		if (c->t != frames || c->last_t != (float)t)
			mism++;
		/* the model's root: the floor under the hips */
		root += c->root_pos[0] != fx.pose.wpos[0][0] || c->root_pos[1] != 0.0f ||
		    c->root_pos[2] != fx.pose.wpos[0][2];
		mism += root != 0;
	}
	print_message("%ld frames sent; received %ld T, %ld Root/Pos, %ld Bone/Pos, %ld/%ld "
	    "glove, %ld state; %ld frames differing\n", frames, c->t, c->root, c->bones,
	    c->glove[0], c->glove[1], c->state, mism);
	assert_int_equal(frames, 10000);
	assert_int_equal(c->ok, frames);
	assert_int_equal(c->t, frames);
	assert_int_equal(c->root, frames);
	assert_int_equal(c->bones, 50 * frames);
	assert_int_equal(c->glove[0], frames);
	assert_int_equal(c->glove[1], frames);
	assert_int_equal(c->state, frames);
	assert_int_equal(c->bad_types, 0);
	assert_int_equal(mism, 0);
	out_stream_close(&st);
	lo_server_free(srv);
	replay_free(&fx.rp);
	ctl_state_free(fx.state);
	ctl_model_free(fx.model);
	trace_free(&fx.tr);
	free(c);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_10000_frames_nothing_lost),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
