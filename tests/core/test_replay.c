/* SPDX-License-Identifier: MIT */
/* test_replay.c - replay semantics (src/core/step/replay.c) with a recording stand-in for the
 * control core: frame times, sample-and-hold, absent and lost gloves, expectations at the
 * first frame >= t and over ranges, and the name checks done at replay time. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "core/step/replay.h"

struct fake {
	long frames;
	double t;
	int absent_l_frames;
	double last_lt;           /* time of the held left sample at the last frame */
	unsigned r_flags[128];
	int r_present[128];
};

/* Stands in for ctl_step: reports presence as the hand mode and time as the waist. */
static void
fake_step(void *ctx, const struct glove_sample *const glove[2], double dt,
    struct ctl_pose *pose, struct ctl_view *view)
{
	struct fake *f = ctx;

	f->frames++;
	f->t += dt;
	memset(view, 0, sizeof(*view));
	view->t = f->t;
	view->motion_name = f->frames >= 40 ? "walk" : "none";
	view->family = f->frames >= 30 ? CTL_WAIST : CTL_POSITION;
	view->active_leg = -1;
	for (int i = 0; i < 2; i++)
		view->hand[i] = glove[i] == NULL ? HAND_NONE :
		    (glove[i]->flags & GLOVE_POS_LOST) ? HAND_ARM : HAND_LEG;
	if (glove[0] == NULL)
		f->absent_l_frames++;
	else
		f->last_lt = glove[0]->t;
	if (f->frames < 128) {
		f->r_present[f->frames] = glove[1] != NULL;
		f->r_flags[f->frames] = glove[1] != NULL ? glove[1]->flags : 0;
	}
	view->waist[0] = (float)f->t;
	pose->n = 2;
	memset(pose->wpos, 0, sizeof(pose->wpos));
	pose->wpos[1][0] = (float)f->frames;
}

static struct skel sk;
static struct gp_config cfg;

static int
setup(void **state)
{
	(void)state;
	assert_int_equal(skel_alloc(&sk, 3), 0);
	strcpy(sk.name[0], "Hips");
	strcpy(sk.name[1], "RightHand");
	strcpy(sk.name[2], "RightHand_End");
	sk.parent[0] = -1;
	sk.parent[1] = 0;
	sk.parent[2] = 1;
	sk.is_end[2] = 1;
	memset(&cfg, 0, sizeof(cfg));
	cfg.replay_rate = 60;
	cfg.replay_max_duration = 3600;
	cfg.replay_max_frames = 1e6f;
	cfg.replay_max_expect_gap = 10.0f;
	cfg.nmotions = 2;
	strcpy(cfg.motion[0].name, "walk");
	strcpy(cfg.motion[1].name, "jump");
	return 0;
}

static int
teardown(void **state)
{
	(void)state;
	skel_free(&sk);
	return 0;
}

static void
load(const char *text, struct trace *t)
{
	struct gp_error err;

	assert_int_equal(trace_parse(text, strlen(text), "r.trace", t, &err), 0);
}

static const char semantics[] =
    "glovepup-trace 1\n"
    "0.1 L 0 0 0 0 0 0 0 0 0 0 0\n"
    "0.25 R 0 0 0 0 0 0 0 0 0 0 0\n"
    "0.5 L 0 0 0 0 0 0 0 0 0 0 0\n"
    "0.75 R lost\n"
    "@expect 0.09 L=none R=none\n"              /* fails: frame 6 (t 0.1) has L */
    "@expect 0.05 L=none\n"                     /* frame 3: before L's first sample */
    "@expect 0.2 R=none\n"
    "@expect 0.25 R=leg control=position\n"     /* frame 15: the 0.25 sample is fed */
    "@expect 0.1..0.48 control=position L=leg\n"
    "@expect 0.5 control=waist\n"               /* frame 30 */
    "@expect 0.75..0.8 R=arm\n"
    "@expect 1 joint.RightHand=60,0,0~0.001 motion=walk waist=1,0,0~1e-6\n"
    "@expect 0.3 R=sync motion=walk\n";         /* two failures */

static void
test_semantics(void **state)
{
	struct trace t;
	struct replay r;
	struct fake f;
	struct ctl_pose pose;
	struct ctl_view view;
	struct gp_error err;
	char got[REPLAY_GOT_MAX];
	int passed, failed;

	(void)state;
	load(semantics, &t);
	assert_int_equal(replay_init(&r, &t, &sk, &cfg, 1, &err), 0);
	assert_int_equal(r.nframes, 60);
	assert_true(fabs(replay_time(&r, 1) - 1.0 / 60) < 1e-15);
	memset(&f, 0, sizeof(f));
	while (replay_frame(&r, fake_step, &f, &pose, &view))
		;
	assert_int_equal(f.frames, 60);
	assert_int_equal(f.absent_l_frames, 5);     /* frames 1-5, t < 0.1 */
	assert_true(f.last_lt == 0.5);              /* held after its last sample */
	assert_int_equal(f.r_present[14], 0);
	assert_int_equal(f.r_present[15], 1);
	assert_int_equal(f.r_flags[44], GLOVE_TRACKED);
	assert_int_equal(f.r_flags[45], GLOVE_POS_LOST | GLOVE_ORI_LOST);
	replay_summary(&r, &passed, &failed);
	assert_int_equal(failed, 3);
	assert_int_equal(passed, 12);
	/* @expect 0.09 L=none fails: frame 6 (t 0.1) is the first >= 0.09, and L is there */
	assert_int_equal(r.res[0].failed, 1);
	assert_string_equal(replay_got(&r, 0, got, sizeof(got)), "leg");
	assert_true(fabs(r.res[0].t - 0.1) < 1e-12);
	assert_int_equal(r.res[1].failed, 0);
	assert_int_equal(replay_checked(&r, 6), 23);     /* frames 6..28 */
	assert_int_equal(r.res[6].failed, 0);
	assert_int_equal(r.res[13].failed, 1);
	assert_string_equal(replay_got(&r, 13, got, sizeof(got)), "leg");
	assert_int_equal(r.res[14].failed, 1);      /* motion=walk at 0.3: frame 18 < 40 */
	assert_string_equal(replay_got(&r, 14, got, sizeof(got)), "none");
	assert_int_equal(r.res[12].failed, 0);
	replay_free(&r);
	trace_free(&t);
}

/* The @expect index (replay.h, Cost) against each line replayed alone: overlapping and
 * repeated ranges, points, and one predicate failing at different frames for different
 * spans give the results every line gives by itself; repeats are evaluated once. */
static const char *const index_lines[] = {
	"@expect 0..1 control=position",             /* fails at frame 30 (t 0.5) */
	"@expect 0.2..0.4 control=position",         /* holds: frames 12..24 */
	"@expect 0.2..0.6 control=position",         /* fails at frame 30 */
	"@expect 0.6..0.9 control=waist motion=walk",/* motion fails at frame 36 */
	"@expect 0..1 control=position",             /* a repeat of the first */
	"@expect 0.3 motion=none waist=0.3,0,0~0.01",
	"@expect 0.62..0.8 motion=walk",             /* fails at frame 38, not 36 */
	"@expect 0.8..1 motion=walk",                /* holds: frames 48..60 */
	"@expect 0.5 joint.RightHand=31,0,0~0.5",    /* frame 30 puts it at 30 */
	"@expect 0.5 joint.RightHand=31,0,0~0.5",
};
#define NINDEX ((int)(sizeof(index_lines) / sizeof(index_lines[0])))

static void
replay_text(const char *text, struct trace *t, struct replay *r)
{
	struct fake f;
	struct ctl_pose pose;
	struct ctl_view view;
	struct gp_error err;

	load(text, t);
	assert_int_equal(replay_init(r, t, &sk, &cfg, 1, &err), 0);
	memset(&f, 0, sizeof(f));
	while (replay_frame(r, fake_step, &f, &pose, &view))
		;
}

static void
test_index(void **state)
{
	char all[4096], one[512], got1[REPLAY_GOT_MAX], got2[REPLAY_GOT_MAX];
	static const char head[] = "glovepup-trace 1\n0 L 0 0 0 0 0 0 0 0 0 0 0\n";
	static const char tail[] = "1 L 0 0 0 0 0 0 0 0 0 0 0\n";
	struct trace ta, t1;
	struct replay ra, r1;
	size_t o = 0;
	int k = 0;

	(void)state;
	o += (size_t)snprintf(all + o, sizeof(all) - o, "%s", head);
	for (int i = 0; i < NINDEX; i++)
		o += (size_t)snprintf(all + o, sizeof(all) - o, "%s\n", index_lines[i]);
	snprintf(all + o, sizeof(all) - o, "%s", tail);
	replay_text(all, &ta, &ra);
	/* control=position (4 lines), control=waist, motion=walk, motion=none, waist, joint */
	assert_int_equal(ra.npred, 6);
	for (int i = 0; i < NINDEX; i++) {
		snprintf(one, sizeof(one), "%s%s\n%s", head, index_lines[i], tail);
		replay_text(one, &t1, &r1);
		for (size_t j = 0; j < t1.nassert; j++, k++) {
			assert_int_equal(ra.res[k].failed, r1.res[j].failed);
			assert_true(ra.res[k].t == r1.res[j].t);
			assert_int_equal(replay_checked(&ra, (size_t)k), replay_checked(&r1, j));
			assert_string_equal(replay_got(&ra, (size_t)k, got1, sizeof(got1)),
			    replay_got(&r1, j, got2, sizeof(got2)));
		}
		replay_free(&r1);
		trace_free(&t1);
	}
	assert_int_equal(k, (int)ta.nassert);
	/* the expected outcomes themselves */
	assert_int_equal(ra.res[0].failed, 1);
	assert_true(fabs(ra.res[0].t - 0.5) < 1e-12);
	assert_int_equal(ra.res[1].failed, 0);
	assert_int_equal(replay_checked(&ra, 1), 13);
	assert_int_equal(ra.res[2].failed, 1);
	assert_int_equal(ra.res[3].failed, 0);
	assert_int_equal(ra.res[4].failed, 1);
	assert_true(fabs(ra.res[4].t - 0.6) < 1e-12);
	assert_int_equal(ra.res[5].failed, 1);
	assert_int_equal(ra.res[6].failed + ra.res[7].failed + ra.res[9].failed, 0);
	assert_int_equal(ra.res[8].failed, 1);
	assert_true(fabs(ra.res[8].t - 38.0 / 60) < 1e-12);
	assert_string_equal(replay_got(&ra, 8, got1, sizeof(got1)), "none");
	assert_int_equal(ra.res[10].failed + ra.res[11].failed, 2);
	assert_string_equal(replay_got(&ra, 11, got1, sizeof(got1)), "30,0,0 (distance 1)");
	replay_free(&ra);
	trace_free(&ta);
}

static void
expect_init_error(const char *text, int line, int col, const char *want)
{
	struct trace t;
	struct replay r;
	struct gp_error err;

	load(text, &t);
	assert_true(replay_init(&r, &t, &sk, &cfg, 1, &err) < 0);
	if (strstr(err.msg, want) == NULL || err.line != line || err.col != col)
		print_message("got %d:%d %s\n", err.line, err.col, err.msg);
	assert_string_equal(err.file, "r.trace");
	assert_int_equal(err.line, line);
	assert_int_equal(err.col, col);
	assert_non_null(strstr(err.msg, want));
	trace_free(&t);
}

static void
test_name_errors(void **state)
{
	(void)state;
	expect_init_error("glovepup-trace 1\n@expect 1 joint.RightHnad=0,0,0~1\n", 2, 17,
	    "unknown joint name 'RightHnad' (did you mean 'RightHand'?)");
	expect_init_error("glovepup-trace 1\n\n@expect 1 root=0,0,0~1 joint.Tail=0,0,0~1\n", 3,
	    30, "unknown joint name 'Tail'");
	expect_init_error("glovepup-trace 1\n@expect 1 joint.RightHand_End=0,0,0~1\n", 2, 17,
	    "unknown joint name");
	expect_init_error("glovepup-trace 1\n@expect 1 motion=wlak\n", 2, 18,
	    "unknown motion name 'wlak' (expected none or one of the motion table: walk, jump)");
	expect_init_error("glovepup-trace 1\n@expect 0.501..0.51 control=waist\n", 2, 9,
	    "holds no frame at 60 Hz");
}

static void
test_empty_and_rate(void **state)
{
	struct trace t;
	struct replay r;
	struct fake f;
	struct ctl_pose pose;
	struct ctl_view view;
	struct gp_error err;
	int passed, failed;

	(void)state;
	load("glovepup-trace 1\n@expect 0 L=none R=none\n", &t);
	cfg.replay_rate = 100;
	assert_int_equal(replay_init(&r, &t, &sk, &cfg, 1, &err), 0);
	assert_int_equal(r.nframes, 1);
	memset(&f, 0, sizeof(f));
	assert_int_equal(replay_frame(&r, fake_step, &f, &pose, &view), 1);
	assert_int_equal(replay_frame(&r, fake_step, &f, &pose, &view), 0);
	assert_true(fabs(f.t - 0.01) < 1e-15);
	replay_summary(&r, &passed, &failed);
	assert_int_equal(passed, 2);
	assert_int_equal(failed, 0);
	replay_free(&r);
	cfg.replay_rate = 0;
	assert_true(replay_init(&r, &t, &sk, &cfg, 1, &err) < 0);
	assert_non_null(strstr(err.msg, "replay.rate"));
	cfg.replay_rate = 60;
	trace_free(&t);
}

static void
test_config_lines(void **state)
{
	struct trace t;
	struct gp_config c;
	struct gp_error err;

	(void)state;
	/* @config applies wherever it stands, in file order */
	load("glovepup-trace 1\n@expect 1 L=none\n@config fingers.bend_on = 0.7\n"
	    "@config replay.rate=120\n@config fingers.bend_on = 0.8\n", &t);
	config_defaults(&c);
	assert_int_equal(trace_apply_config(&t, &c, &err), 0);
	assert_true(c.bend_on == 0.8f);
	assert_true(c.replay_rate == 120.0f);
	trace_free(&t);
	load("glovepup-trace 1\n\n@config  fingers.bend_onn = 0.7\n", &t);
	config_defaults(&c);
	assert_true(trace_apply_config(&t, &c, &err) < 0);
	assert_string_equal(err.file, "r.trace");
	assert_int_equal(err.line, 3);
	assert_int_equal(err.col, 10);
	assert_non_null(strstr(err.msg, "unknown key 'fingers.bend_onn'"));
	assert_non_null(strstr(err.msg, "did you mean 'fingers.bend_on'"));
	trace_free(&t);
	load("glovepup-trace 1\n@config fingers.bend_on = high\n", &t);
	config_defaults(&c);
	assert_true(trace_apply_config(&t, &c, &err) < 0);
	assert_int_equal(err.line, 2);
	assert_true(err.col > 0);
	trace_free(&t);
}

/* A trace is untrusted: what it may demand is bounded by keys it cannot set itself. */
static void
test_limits(void **state)
{
	struct trace t;
	struct replay r;
	struct gp_config c;
	struct gp_error err;

	(void)state;
	/* three lines asking for 864 million frames */
	load("glovepup-trace 1\n@config replay.rate = 10000\n"
	    "86400 R 0 0 0 0 0 0 0 0 0 0 0\n", &t);
	config_defaults(&c);
	assert_int_equal(trace_apply_config(&t, &c, &err), 0);
	assert_int_equal(replay_init(&r, &t, &sk, &c, 1, &err), GP_ELIMIT);
	assert_string_equal(err.file, "r.trace");
	assert_int_equal(err.line, 3);
	assert_non_null(strstr(err.msg, "replay.max_duration (3600 s"));
	trace_free(&t);
	/* within the duration, but too many frames at this rate */
	load("glovepup-trace 1\n@config replay.rate = 10000\n"
	    "200 R 0 0 0 0 0 0 0 0 0 0 0\n", &t);
	config_defaults(&c);
	assert_int_equal(trace_apply_config(&t, &c, &err), 0);
	assert_int_equal(replay_init(&r, &t, &sk, &c, 1, &err), GP_ELIMIT);
	assert_int_equal(err.line, 3);
	assert_non_null(strstr(err.msg, "2000000 frames, more than replay.max_frames"));
	/* the user's own configuration can raise them */
	c.replay_max_frames = 3e6f;
	assert_int_equal(replay_init(&r, &t, &sk, &c, 1, &err), 0);
	replay_free(&r);
	trace_free(&t);
	/* one @expect far past the samples: refused at its line */
	load("glovepup-trace 1\n0 R 0 0 0 0 0 0 0 0 0 0 0\n@expect 86400 control=position\n",
	    &t);
	config_defaults(&c);
	assert_int_equal(replay_init(&r, &t, &sk, &c, 1, &err), GP_ELIMIT);
	assert_int_equal(err.line, 3);
	assert_non_null(strstr(err.msg, "replay.max_expect_gap"));
	/* within the gap it runs, and the gap is a key a configuration can widen */
	c.replay_max_expect_gap = 1e5f;
	c.replay_max_duration = 86400.0f;
	c.replay_max_frames = 1e7f;
	assert_int_equal(replay_init(&r, &t, &sk, &c, 1, &err), 0);
	replay_free(&r);
	trace_free(&t);
	/* and a trace cannot lift the limits */
	load("glovepup-trace 1\n@config replay.max_duration = 86400\n", &t);
	config_defaults(&c);
	assert_int_equal(trace_apply_config(&t, &c, &err), GP_EINVAL);
	assert_int_equal(err.line, 2);
	assert_int_equal(err.col, 9);
	assert_non_null(strstr(err.msg, "cannot be set by a trace"));
	trace_free(&t);
	load("glovepup-trace 1\n@config replay.max_frames = 1e9\n", &t);
	assert_int_equal(trace_apply_config(&t, &c, &err), GP_EINVAL);
	trace_free(&t);
}

/* Cross-key checks of @config lines name the line that set the key or its partner. */
static void
test_cross_key_lines(void **state)
{
	static const struct { const char *text; int line; } cases[] = {
		{ "glovepup-trace 1\n# c\n@config fingers.bend_off = 0.9\n", 3 },
		{ "glovepup-trace 1\n@config fingers.bend_on = 0.5\n@config replay.rate = 30\n"
		  "@config fingers.bend_off = 0.5\n", 4 },
		{ "glovepup-trace 1\n\n\n@config workspace.left.min = 0 0 0\n"
		  "@config workspace.left.max = 0 1 1\n", 5 },
		{ "glovepup-trace 1\n@config workspace.right.max = -1 -1 -1\n", 2 },
		{ "glovepup-trace 1\n@config posture.bend_front.at = 0 0.7 0.001\n", 2 },
	};
	struct trace t;
	struct gp_config c;
	struct gp_error err;

	(void)state;
	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		load(cases[i].text, &t);
		config_defaults(&c);
		assert_true(trace_apply_config(&t, &c, &err) < 0);
		if (err.line != cases[i].line)
			print_error("case %zu: %d: %s\n", i, err.line, err.msg);
		assert_string_equal(err.file, "r.trace");
		assert_int_equal(err.line, cases[i].line);
		assert_true(err.col > 0);
		trace_free(&t);
	}
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_semantics),
		cmocka_unit_test(test_index),
		cmocka_unit_test(test_name_errors),
		cmocka_unit_test(test_empty_and_rate),
		cmocka_unit_test(test_limits),
		cmocka_unit_test(test_cross_key_lines),
		cmocka_unit_test(test_config_lines),
	};

	return cmocka_run_group_tests(tests, setup, teardown);
}
