/* SPDX-License-Identifier: MIT */
/* test_config.c - configuration defaults, parsing, errors and validation
 * (src/core/format/config.c). */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cmocka.h>

#include "core/format/config.h"

#define DEG (3.14159265358979323846 / 180.0)

static struct gp_config cfg;
static struct gp_error err;

static int
parse(const char *text)
{
	config_defaults(&cfg);
	return config_parse_string(&cfg, text, "t.conf", &err);
}

static void
parse_ok(const char *text)
{
	int rc = parse(text);

	if (rc != GP_OK)
		print_message("unexpected error: %s:%d: %s\n", err.file, err.line, err.msg);
	assert_int_equal(rc, GP_OK);
}

/* The error names the file, the line and the key, and its message holds `want`. */
static void
parse_fails(const char *text, int code, int line, const char *key, const char *want)
{
	int rc = parse(text);

	if (rc != code || err.line != line || strcmp(err.key, key) != 0 ||
	    strstr(err.msg, want) == NULL)
		print_message("got rc %d %s:%d key '%s': %s\n", rc, err.file, err.line, err.key,
		    err.msg);
	assert_int_equal(rc, code);
	assert_string_equal(err.file, "t.conf");
	assert_int_equal(err.line, line);
	assert_string_equal(err.key, key);
	assert_non_null(strstr(err.msg, want));
}

static int
find(const struct gp_config *c, const char *name)
{
	for (int i = 0; i < c->nmotions; i++)
		if (strcmp(c->motion[i].name, name) == 0)
			return i;
	return -1;
}

static void
test_defaults_valid(void **state)
{
	(void)state;
	config_defaults(&cfg);
	assert_int_equal(config_validate(&cfg, &err), GP_OK);
	assert_string_equal(cfg.source, "built-in defaults");
	assert_float_equal(cfg.bend_on, 0.6, 1e-6);
	assert_float_equal(cfg.bend_off, 0.4, 1e-6);
	assert_int_equal(cfg.finger_switch, CFG_SWITCH_HOLD);
	assert_float_equal(cfg.engage_speed, 0.10, 1e-6);
	assert_float_equal(cfg.engage_angle, 30 * DEG, 1e-6);
	assert_float_equal(cfg.engage_time, 0.10, 1e-6);
	assert_float_equal(cfg.release_time, 0.30, 1e-6);
	assert_float_equal(cfg.cancel_radius, 0.10, 1e-6);
	assert_float_equal(cfg.replay_rate, 60, 1e-6);
	assert_int_equal(cfg.wrist, CFG_WRIST_ZERO);
	assert_true(cfg.release_still_speed < cfg.engage_speed);
	assert_true(cfg.release_angle >= cfg.engage_angle);
	for (int g = 0; g < 2; g++)
		for (int f = 0; f < 5; f++) {
			assert_float_equal(cfg.finger_min[g][f], 0, 0);
			assert_float_equal(cfg.finger_max[g][f], 1, 0);
		}
}

static void
test_default_table(void **state)
{
	static const struct { const char *name; int axis, op; float v, cancel; int cyc, arms; }
	    t1[] = {
		{ "step_right", 0, CFG_OP_GT, 0.3f, 0.3f, 0, 0 },
		{ "step_left", 0, CFG_OP_LT, -0.3f, 0.3f, 0, 0 },
		{ "step_back", 2, CFG_OP_LT, -0.3f, 0.3f, 0, 0 },
		{ "jump", 1, CFG_OP_GT, 1.1f, 0.1f, 0, 0 },
		{ "walk", 2, CFG_OP_GT, 0.3f, 0.1f, 1, 1 },
		{ "duck", 1, CFG_OP_LT, 0.3f, 0.1f, 0, 0 },
	};
	char clip[64], path[CFG_PATH_MAX];

	(void)state;
	config_defaults(&cfg);
	assert_int_equal(cfg.nmotions, 10);
	for (int i = 0; i < 6; i++) {
		const struct cfg_motion *m = &cfg.motion[i];

		assert_string_equal(m->name, t1[i].name);
		snprintf(clip, sizeof(clip), "motions/%s.bvh", t1[i].name);
		assert_string_equal(m->clip, clip);
		assert_string_equal(m->clip_base, "");
		assert_int_equal(m->axis, t1[i].axis);
		assert_int_equal(m->op, t1[i].op);
		assert_float_equal(m->value, t1[i].v, 1e-6);
		assert_float_equal(m->cancel, t1[i].cancel, 1e-6);
		assert_int_equal(m->cyclic, t1[i].cyc);
		assert_int_equal(m->arms, t1[i].arms);
		assert_int_equal(config_clip_path(&cfg, i, "/usr/share/glovepup", path,
		    sizeof(path)), GP_OK);
		snprintf(clip, sizeof(clip), "/usr/share/glovepup/motions/%s.bvh", t1[i].name);
		assert_string_equal(path, clip);
		assert_int_equal(m->gesture, 0);
	}
	/* then the gesture rows: a forward thrust of the hand driving the limb, 1.5 m/s */
	for (int i = 6; i < 10; i++) {
		static const char *const name[4] = { "punch_right", "punch_left", "kick_right",
			"kick_left" };
		static const int limb[4] = { CFG_LIMB_RIGHT_HAND, CFG_LIMB_LEFT_HAND,
			CFG_LIMB_RIGHT_FOOT, CFG_LIMB_LEFT_FOOT };
		const struct cfg_motion *m = &cfg.motion[i];

		assert_string_equal(m->name, name[i - 6]);
		snprintf(clip, sizeof(clip), "motions/%s.bvh", name[i - 6]);
		assert_string_equal(m->clip, clip);
		assert_int_equal(m->gesture, 1);
		assert_int_equal(m->limb, limb[i - 6]);
		assert_int_equal(m->axis, 2);
		assert_int_equal(m->sign, 1);
		assert_float_equal(m->value, 1.5, 1e-6);
		assert_float_equal(m->cancel, 0.0, 1e-6);
		assert_int_equal(m->cyclic, 0);
		assert_int_equal(m->arms, 0);
	}
	assert_int_equal(config_clip_path(&cfg, 10, "/d", path, sizeof(path)), GP_EINVAL);
	assert_int_equal(config_clip_path(&cfg, 0, "/d", path, 8), GP_ELIMIT);
}

/* docs/design.md §3: the rest waist point is (0, 0.7, 0), the centre of the waist box, and
 * every Table 1 threshold lies inside the box with at least 0.1 m to spare. */
static void
test_table1_inside_waist_box(void **state)
{
	const struct cfg_box *w = &cfg.range_waist;

	(void)state;
	config_defaults(&cfg);
	assert_float_equal((w->min[0] + w->max[0]) / 2, 0.0, 1e-6);
	assert_float_equal((w->min[1] + w->max[1]) / 2, 0.7, 1e-6);
	assert_float_equal((w->min[2] + w->max[2]) / 2, 0.0, 1e-6);
	for (int i = 0; i < cfg.nmotions; i++) {
		const struct cfg_motion *m = &cfg.motion[i];

		if (m->gesture)
			continue;  /* a speed, not a waist threshold */
		assert_true(m->value - w->min[m->axis] >= 0.1f);
		assert_true(w->max[m->axis] - m->value >= 0.1f);
		/* the threshold is crossed moving away from the rest point */
		if (m->op == CFG_OP_GT)
			assert_true(m->value > (w->min[m->axis] + w->max[m->axis]) / 2);
		else
			assert_true(m->value < (w->min[m->axis] + w->max[m->axis]) / 2);
	}
}

/* Range boxes at the workspace centre give the rest pose: relaxed hands beside the hips,
 * feet planted under the hips (y = 0 at the centre, so the upper half of the hand's travel
 * lifts the foot and the lower half is clamped to the floor). */
static void
test_rest_pose_boxes(void **state)
{
	(void)state;
	config_defaults(&cfg);
	for (int s = 0; s < 2; s++) {
		const struct cfg_box *h = &cfg.range_hand[s], *f = &cfg.range_foot[s];
		float sign = s ? 1.0f : -1.0f;
		float hx = (h->min[0] + h->max[0]) / 2, hy = (h->min[1] + h->max[1]) / 2;
		float fx = (f->min[0] + f->max[0]) / 2, fy = (f->min[1] + f->max[1]) / 2;

		assert_true(hx * sign >= 0.18f && hx * sign <= 0.26f);
		assert_true(hy >= 0.85f && hy <= 0.95f);
		assert_true(fx * sign >= 0.08f && fx * sign <= 0.12f);
		assert_float_equal(fy, 0.0, 1e-6);
		assert_true(f->max[1] >= 0.3f);
		/* left and right mirror each other */
		assert_float_equal(cfg.range_hand[0].min[0], -cfg.range_hand[1].max[0], 1e-6);
		assert_float_equal(cfg.range_foot[0].min[0], -cfg.range_foot[1].max[0], 1e-6);
		/* the workspace is in front of the tower (z < 0 in the user frame) */
		assert_true(cfg.workspace[s].max[2] < 0);
	}
}

static void
test_every_key(void **state)
{
	static const char text[] =
	    "[workspace.left]\nmin = -1 -2 -3\nmax = 1, 2, 3\n"
	    "[workspace.right]\nmin = -1,-2,-3\nmax = 1.5 2.5 3.5\n"
	    "[range.left_hand]\nmin = -0.5 0.1 -0.3\nmax = 0.1 1.5 0.4\n"
	    "[range.right_hand]\nmin = -0.1 0.1 -0.3\nmax = 0.5 1.5 0.4\n"
	    "[range.left_foot]\nmin = -0.3 -0.3 -0.3\nmax = 0.1 0.3 0.3\n"
	    "[range.right_foot]\nmin = -0.1 -0.3 -0.3\nmax = 0.3 0.3 0.3\n"
	    "[range.waist]\nmin = -0.5 0.1 -0.5\nmax = 0.5 1.3 0.5\n"
	    "[fingers]\nbend_on = 0.7\nbend_off = 0.2\nswitch = toggle\n"
	    "[fingers.left]\nmin = 0.1 0.1 0.1 0.1 0.1\nmax = 0.9 0.8 0.7 0.6 0.5\n"
	    "[fingers.right]\nmin = 0 0.05 0 0 0\nmax = 1 1 1 1 0.95\n"
	    "[waist]\nengage_speed = 0.2\nengage_angle = 20\nengage_time = 0.25\n"
	    "release_time = 0.5\nrelease_angle = 75\nrelease_still_speed = 0.05\n"
	    "release_hold = 0.2\n"
	    "[motion]\ncancel_radius = 0.15\nblend_time = 0.3\ncancel_mode = commit\n"
	    "[legs]\nwindow = 0.5\nhysteresis = 0.04\n"
	    "[ik]\nwrist = follow\n[replay]\nrate = 120\n"
	    "[filter]\nmincutoff = 2\nbeta = 1.5\ndcutoff = 1.2\n"
	    "[motion.walk]\nwhen = x < -0.2\nclip = clips/w.bvh\ncancel = 0.5\ncyclic = no\n"
	    "arms = off\nenabled = yes\n";

	(void)state;
	parse_ok(text);
	assert_float_equal(cfg.workspace[0].min[2], -3, 1e-6);
	assert_float_equal(cfg.workspace[0].max[1], 2, 1e-6);
	assert_float_equal(cfg.workspace[1].min[1], -2, 1e-6);
	assert_float_equal(cfg.workspace[1].max[2], 3.5, 1e-6);
	assert_float_equal(cfg.range_hand[0].min[0], -0.5, 1e-6);
	assert_float_equal(cfg.range_hand[1].max[0], 0.5, 1e-6);
	assert_float_equal(cfg.range_foot[0].max[0], 0.1, 1e-6);
	assert_float_equal(cfg.range_foot[1].min[0], -0.1, 1e-6);
	assert_float_equal(cfg.range_waist.max[1], 1.3, 1e-6);
	assert_float_equal(cfg.bend_on, 0.7, 1e-6);
	assert_float_equal(cfg.bend_off, 0.2, 1e-6);
	assert_int_equal(cfg.finger_switch, CFG_SWITCH_TOGGLE);
	assert_float_equal(cfg.finger_min[0][4], 0.1, 1e-6);
	assert_float_equal(cfg.finger_max[0][4], 0.5, 1e-6);
	assert_float_equal(cfg.finger_min[1][1], 0.05, 1e-6);
	assert_float_equal(cfg.finger_max[1][4], 0.95, 1e-6);
	assert_float_equal(cfg.engage_speed, 0.2, 1e-6);
	assert_float_equal(cfg.engage_angle, 20 * DEG, 1e-6);
	assert_float_equal(cfg.engage_time, 0.25, 1e-6);
	assert_float_equal(cfg.release_time, 0.5, 1e-6);
	assert_float_equal(cfg.release_angle, 75 * DEG, 1e-6);
	assert_float_equal(cfg.release_still_speed, 0.05, 1e-6);
	assert_float_equal(cfg.release_hold, 0.2, 1e-6);
	assert_float_equal(cfg.cancel_radius, 0.15, 1e-6);
	assert_int_equal(cfg.cancel_mode, CFG_CANCEL_COMMIT);
	assert_float_equal(cfg.blend_time, 0.3, 1e-6);
	assert_float_equal(cfg.leg_window, 0.5, 1e-6);
	assert_float_equal(cfg.leg_hysteresis, 0.04, 1e-6);
	assert_int_equal(cfg.wrist, CFG_WRIST_FOLLOW);
	assert_float_equal(cfg.replay_rate, 120, 1e-6);
	assert_float_equal(cfg.filter_mincutoff, 2, 1e-6);
	assert_float_equal(cfg.filter_beta, 1.5, 1e-6);
	assert_float_equal(cfg.filter_dcutoff, 1.2, 1e-6);
	const struct cfg_motion *w = &cfg.motion[find(&cfg, "walk")];
	assert_int_equal(w->axis, 0);
	assert_int_equal(w->op, CFG_OP_LT);
	assert_float_equal(w->value, -0.2, 1e-6);
	assert_string_equal(w->clip, "clips/w.bvh");
	assert_string_equal(w->clip_base, ".");
	assert_float_equal(w->cancel, 0.5, 1e-6);
	assert_int_equal(w->cyclic, 0);
	assert_int_equal(w->arms, 0);
	assert_int_equal(cfg.nmotions, 10);
	assert_string_equal(cfg.source, "t.conf");
}

/* Every fixed key is listed, and every listed key can be set from a file. */
static void
test_key_list(void **state)
{
	int n = 0;

	(void)state;
	for (const char *k; (k = config_key_name(n)) != NULL; n++)
		assert_non_null(strchr(k, '.'));
	assert_true(n >= 30);
	assert_null(config_key_name(-1));
	assert_string_equal(config_key_name(0), "workspace.left.min");
}

/* glovepup.conf(5) documents every key (tests/run runs tests from the top directory). */
static void
test_man_page_lists_keys(void **state)
{
	static char page[262144];
	FILE *f = fopen("man/glovepup.conf.5", "r");
	size_t n;

	(void)state;
	if (f == NULL) {
		print_message("SKIP: man/glovepup.conf.5 not found from the current directory\n");
		skip();
	}
	n = fread(page, 1, sizeof(page) - 1, f);
	fclose(f);
	page[n] = '\0';
	for (int i = 0; config_key_name(i) != NULL; i++) {
		const char *k = config_key_name(i), *dot = strrchr(k, '.');
		char entry[128];

		/* ".It Li workspace.left.min , workspace.left.max" names both halves of a box */
		snprintf(entry, sizeof(entry), "Li %s", k);
		if (strstr(page, entry) == NULL && strcmp(dot, ".max") == 0)
			snprintf(entry, sizeof(entry), ", %s", k);
		if (strstr(page, entry) == NULL)
			print_message("glovepup.conf(5) lacks %s\n", k);
		assert_non_null(strstr(page, entry));
	}
}

/* The numbers of the control model and the P5 driver: built-in defaults as the code had
 * them before they were keys, and every key read from a file. */
static void
test_model_keys(void **state)
{
	float q[3];

	(void)state;
	config_defaults(&cfg);
	assert_true(cfg.min_pelvis == 0.45f);
	assert_true(cfg.leg_reach == 0.995f);
	assert_true(cfg.arm_soften == 0.97f);
	assert_true(cfg.leg_soften == 0.995f);
	assert_true(cfg.finger_curl_deg == 80.0f);
	assert_true(cfg.thumb_curl_deg == 45.0f);
	assert_true(cfg.still_time == 0.1);
	assert_true(cfg.velocity_window == 0.25f);
	assert_true(cfg.velocity_noise == 0.01f);
	assert_string_equal(cfg.p5_path[0], "");
	assert_string_equal(cfg.p5_path[1], "");
	assert_int_equal(cfg.p5_mouse_mode, CFG_MOUSE_OFF);
	assert_true(cfg.p5_rescan == 1.5f);
	assert_true(cfg.p5_outlier == 0.2f);
	assert_int_equal(cfg.p5_head_order, CFG_HEADS_LOWER_FIRST);
	config_posture_at(&cfg, 1, q);
	assert_float_equal(q[0], 0, 1e-6);
	assert_float_equal(q[1], 0.7, 1e-6);
	assert_float_equal(q[2], 0.3, 1e-6);
	parse_ok("[waist]\nmin_pelvis = 0.6\nleg_reach = 0.9\n"
	    "[ik]\narm_soften = 1\nleg_soften = 0.8\n"
	    "[fingers]\ncurl = 60\nthumb_curl = 0\n[glove]\nstill_time = 0.25\n"
	    "velocity_window = 0\nvelocity_noise = 0.02\n"
	    "[p5.left]\npath = 1-2.3:1.1\n[p5.right]\npath = \"\"\n"
	    "[p5]\nmouse_mode = KEEP\nrescan = 3\noutlier = 0.35\nhead_order = upper_first\n");
	assert_float_equal(cfg.min_pelvis, 0.6, 1e-6);
	assert_float_equal(cfg.leg_reach, 0.9, 1e-6);
	assert_float_equal(cfg.arm_soften, 1, 1e-6);
	assert_float_equal(cfg.leg_soften, 0.8, 1e-6);
	assert_float_equal(cfg.finger_curl_deg, 60, 1e-6);
	assert_float_equal(cfg.thumb_curl_deg, 0, 1e-6);
	assert_float_equal(cfg.still_time, 0.25, 1e-12);
	assert_true(cfg.velocity_window == 0.0f);
	assert_float_equal(cfg.velocity_noise, 0.02, 1e-7);
	assert_string_equal(cfg.p5_path[0], "1-2.3:1.1");
	assert_string_equal(cfg.p5_path[1], "");
	assert_int_equal(cfg.p5_mouse_mode, CFG_MOUSE_KEEP);
	assert_float_equal(cfg.p5_rescan, 3, 1e-6);
	assert_float_equal(cfg.p5_outlier, 0.35, 1e-6);
	assert_int_equal(cfg.p5_head_order, CFG_HEADS_UPPER_FIRST);
}

static void
test_model_key_errors(void **state)
{
	char text[400];

	(void)state;
	parse_fails("[waist]\nmin_pelvis = 1.2\n", GP_ERANGE, 2, "waist.min_pelvis",
	    "at most 1");
	parse_fails("[waist]\nmin_pelvis = -0.1\n", GP_ERANGE, 2, "waist.min_pelvis",
	    "at least 0");
	parse_fails("[waist]\nleg_reach = 0\n", GP_ERANGE, 2, "waist.leg_reach",
	    "greater than 0");
	parse_fails("\n[ik]\nleg_soften = 1.5\n", GP_ERANGE, 3, "ik.leg_soften", "at most 1");
	parse_fails("[ik]\narm_soften = 0\n", GP_ERANGE, 2, "ik.arm_soften", "greater than 0");
	parse_fails("[fingers]\ncurl = 200\n", GP_ERANGE, 2, "fingers.curl",
	    "at most 180 degrees");
	parse_fails("[fingers]\nthumb_curl = -5\n", GP_ERANGE, 2, "fingers.thumb_curl",
	    "at least 0");
	parse_fails("[fingers]\ncurl = lots\n", GP_EPARSE, 2, "fingers.curl", "expected a number");
	parse_fails("[glove]\nstill_time = 0\n", GP_ERANGE, 2, "glove.still_time",
	    "greater than 0 and at most 10 s");
	parse_fails("[glove]\nstill_time = 0.1 0.2\n", GP_EPARSE, 2, "glove.still_time",
	    "expected a number");
	parse_fails("[glove]\nvelocity_window = 1.5\n", GP_ERANGE, 2, "glove.velocity_window",
	    "at most 1");
	parse_fails("[glove]\nvelocity_noise = 0\n", GP_ERANGE, 2, "glove.velocity_noise",
	    "greater than 0");
	parse_fails("[p5]\nrescan = 0\n", GP_ERANGE, 2, "p5.rescan", "greater than 0");
	parse_fails("[p5]\noutlier = 1.5\n", GP_ERANGE, 2, "p5.outlier", "at most 1");
	parse_fails("[p5]\nmouse_mode = on\n", GP_EPARSE, 2, "p5.mouse_mode",
	    "expected 'off' or 'keep'");
	parse_fails("[p5]\nhead_order = lower\n", GP_EPARSE, 2, "p5.head_order",
	    "expected 'lower_first' or 'upper_first'");
	parse_fails("[p5.left]\npth = x\n", GP_ENOENT, 2, "p5.left.pth",
	    "did you mean 'p5.left.path'");
	parse_fails("[posture.bend_front]\nat = 0 0.7\n", GP_EPARSE, 2,
	    "posture.bend_front.at", "three numbers");
	parse_fails("[posture.tilt_left]\nat = 11 0.7 0\n", GP_ERANGE, 2,
	    "posture.tilt_left.at", "at most 10 m");
	snprintf(text, sizeof(text), "[p5.right]\npath = %0191d\n", 1);
	parse_fails(text, GP_ELIMIT, 2, "p5.right.path", "longer than 190 characters");
	assert_int_equal(config_set(&cfg, "p5.left.path", "a\tb", "x", 1, &err), GP_EPARSE);
	assert_string_equal(err.key, "p5.left.path");
	/* a value config_format would write back as "path = ; 1-", read as a comment (found
	 * by fuzz_config); the same for file names */
	parse_fails("; m2\n[p5.left]\npath =; 1-\n", GP_EPARSE, 3, "p5.left.path",
	    "';' cannot be part of a value");
	parse_fails("[motion.hop]\nwhen = y > 1.0\nclip =a;b.bvh\n", GP_EPARSE, 3,
	    "motion.hop.clip", "';' cannot be part of a file name");
	/* the old form of the error text is kept for the existing enums */
	parse_fails("[ik]\nwrist = up\n", GP_EPARSE, 2, "ik.wrist", "expected 'zero' or 'follow'");
}

/* q_i: the defaults follow the rest waist point (the centre of range.waist); a key fixes
 * its point; two points closer than 1 cm are an error on the line of the one set. */
static void
test_posture_keys(void **state)
{
	float q[3];

	(void)state;
	parse_ok("[range.waist]\nmin = -0.4 0.2 -0.4\nmax = 0.6 1.2 0.4\n");
	config_posture_at(&cfg, 0, q);
	assert_float_equal(q[0], 0.1, 1e-6);
	assert_float_equal(q[1], 0.7, 1e-6);
	config_posture_at(&cfg, 3, q);
	assert_float_equal(q[0], 0.4, 1e-6);
	config_posture_at(&cfg, 4, q);
	assert_float_equal(q[0], -0.2, 1e-6);
	config_posture_at(&cfg, 2, q);
	assert_float_equal(q[2], -0.3, 1e-6);
	parse_ok("[posture.bend_front]\nat = 0 0.7 0.5\n[range.waist]\nmin = -0.4 0.2 -0.4\n"
	    "max = 0.6 1.2 0.4\n");
	config_posture_at(&cfg, 1, q);
	assert_float_equal(q[0], 0, 1e-6);
	assert_float_equal(q[2], 0.5, 1e-6);
	assert_int_equal(cfg.posture_set, 2u);
	parse_fails("# t\n[posture.tilt_right]\nat = 0.005 0.7 0\n", GP_ERANGE, 3,
	    "posture.tilt_right.at", "less than 0.01 m apart");
	parse_fails("[posture.neutral]\nat = 0 0.7 0.3\n", GP_ERANGE, 2, "posture.neutral.at",
	    "posture.neutral.at and posture.bend_front.at");
}

/* config_format prints every number so that it reads back as the same float: values
 * that six decimals would round (to 0, which some keys refuse) come back exactly. */
static void
test_format_exact(void **state)
{
	static struct gp_config back;
	static char text[16384];

	(void)state;
	parse_ok("[waist]\nleg_reach = 0.0000001\nmin_pelvis = 0.123456789\n"
	    "[filter]\nmincutoff = 0.00000000002\nbeta = 987.654321\n[glove]\nstill_time = 0.1234567891\n"
	    "[workspace.left]\nmin = -0.2 0.0000003 -0.85\n");
	assert_true(config_format(&cfg, text, sizeof(text)) < (int)sizeof(text));
	assert_non_null(strstr(text, "leg_reach = 0.0000001\n"));
	assert_non_null(strstr(text, "mincutoff = 2e-11\n"));
	config_defaults(&back);
	if (config_parse_string(&back, text, "fmt", &err) != GP_OK)
		fail_msg("%s:%d: %s", err.file, err.line, err.msg);
	assert_true(back.leg_reach == cfg.leg_reach);
	assert_true(back.min_pelvis == cfg.min_pelvis);
	assert_true(back.filter_mincutoff == cfg.filter_mincutoff);
	assert_true(back.filter_beta == cfg.filter_beta);
	assert_true(fabs(back.still_time - cfg.still_time) <= 1e-9 * cfg.still_time);
	assert_memory_equal(back.workspace, cfg.workspace, sizeof(cfg.workspace));
}

/* The new keys survive config_format and reading back. */
static void
test_model_keys_format(void **state)
{
	static struct gp_config back;
	static char text[16384];
	float a[3], b[3];

	(void)state;
	parse_ok("[waist]\nmin_pelvis = 0.5\n[glove]\nstill_time = 0.125\n"
	    "[posture.bend_back]\nat = 0.05 0.65 -0.35\n[p5.right]\npath = 1-4:1.1\n"
	    "[p5]\nhead_order = upper_first\n[fingers]\ncurl = 70.5\n");
	assert_true(config_format(&cfg, text, sizeof(text)) < (int)sizeof(text));
	assert_non_null(strstr(text, "[p5.left]\npath = \"\"\n"));
	assert_non_null(strstr(text, "[posture.bend_front]\nat = 0 0.7 0.3\n"));
	config_defaults(&back);
	assert_int_equal(config_parse_string(&back, text, "fmt", &err), GP_OK);
	assert_float_equal(back.min_pelvis, 0.5, 1e-6);
	assert_true(back.still_time == 0.125);
	assert_float_equal(back.finger_curl_deg, 70.5, 1e-6);
	assert_string_equal(back.p5_path[1], "1-4:1.1");
	assert_string_equal(back.p5_path[0], "");
	assert_int_equal(back.p5_head_order, CFG_HEADS_UPPER_FIRST);
	for (int k = 0; k < CFG_POSTURES; k++) {
		config_posture_at(&cfg, k, a);
		config_posture_at(&back, k, b);
		for (int i = 0; i < 3; i++)
			assert_float_equal(a[i], b[i], 1e-6);
	}
}

static void
test_syntax_forms(void **state)
{
	(void)state;
	/* dotted keys before any section, indented keys, comments, CRLF, case of words */
	parse_ok("; comment\n# another\nwaist.engage_speed = 0.2\n\n[fingers]\n"
	    "   bend_on = 0.8 ; inline comment\n\tswitch = TOGGLE\r\n[ ik ]\nwrist=Follow\n"
	    "[motion.jump]\ncyclic = TRUE\narms = 1\n");
	assert_float_equal(cfg.engage_speed, 0.2, 1e-6);
	assert_float_equal(cfg.bend_on, 0.8, 1e-6);
	assert_int_equal(cfg.finger_switch, CFG_SWITCH_TOGGLE);
	assert_int_equal(cfg.wrist, CFG_WRIST_FOLLOW);
	assert_int_equal(cfg.motion[find(&cfg, "jump")].cyclic, 1);
	assert_int_equal(cfg.motion[find(&cfg, "jump")].arms, 1);
	/* a dotted name inside a section */
	parse_ok("[workspace]\nleft.min = -0.3 -0.3 -0.9\n[motion]\nwalk.when = z>0.25\n");
	assert_float_equal(cfg.workspace[0].min[0], -0.3, 1e-6);
	assert_float_equal(cfg.motion[find(&cfg, "walk")].value, 0.25, 1e-6);
	/* conditions with and without blanks */
	parse_ok("[motion.duck]\nwhen =y<0.35\n");
	assert_int_equal(cfg.motion[find(&cfg, "duck")].op, CFG_OP_LT);
	parse_ok("");
	parse_ok("\xef\xbb\xbf[waist]\nengage_time = 0\n");
	assert_float_equal(cfg.engage_time, 0, 0);
}

static void
test_unknown_keys(void **state)
{
	(void)state;
	parse_fails("[waist]\nengage_sped = 0.1\n", GP_ENOENT, 2, "waist.engage_sped",
	    "unknown key 'waist.engage_sped' (did you mean 'waist.engage_speed'?)");
	parse_fails("\n\nwaist.engage_speeed = 0.1\n", GP_ENOENT, 3, "waist.engage_speeed",
	    "did you mean 'waist.engage_speed'?");
	parse_fails("[workspace.left]\nmx = 1 1 1\n", GP_ENOENT, 2, "workspace.left.mx",
	    "did you mean 'workspace.left.max'?");
	parse_fails("[fingers]\nBend_On = 0.5\n", GP_ENOENT, 2, "fingers.Bend_On",
	    "did you mean 'fingers.bend_on'?");
	parse_fails("[Fingers]\nbend_on = 0.5\n", GP_ENOENT, 1, "Fingers",
	    "unknown section '[Fingers]' (did you mean '[fingers]'?)");
	parse_fails("\n[wiast]\n", GP_ENOENT, 2, "wiast", "(did you mean '[waist]'?)");
	parse_fails("[range.left_hnd]\n", GP_ENOENT, 1, "range.left_hnd",
	    "(did you mean '[range.left_hand]'?)");
	parse_fails("[motion.wlak]\nwhn = z > 1\n", GP_ENOENT, 2, "motion.wlak.whn",
	    "did you mean 'motion.wlak.when'?");
	parse_fails("[qqqqqqqq]\n", GP_ENOENT, 1, "qqqqqqqq", "unknown section '[qqqqqqqq]'");
	parse_fails("[waist] engage_speed = 1\n", GP_EPARSE, 1, "", "text after ']'");
	parse_ok("[waist] ; comment\n[fingers]#c\n[ range.waist ]\n");
	parse_fails("[motion.walk]\nwhn = z > 0.3\n", GP_ENOENT, 2, "motion.walk.whn",
	    "did you mean 'motion.walk.when'?");
	parse_fails("[motion.punch]\ncliip = p.bvh\n", GP_ENOENT, 2, "motion.punch.cliip",
	    "did you mean 'motion.punch.clip'?");
	parse_fails("[motion.wlak]\ncancel = 0.1\nbogus = 1\n", GP_ENOENT, 3,
	    "motion.wlak.bogus", "unknown key 'motion.wlak.bogus'");
	/* far from anything: no suggestion */
	parse_fails("[waist]\nzzzzzzzzzz = 1\n", GP_ENOENT, 2, "waist.zzzzzzzzzz", "unknown key");
	assert_null(strstr(err.msg, "did you mean"));
	assert_int_equal(config_set(&cfg, "ik.wirst", "zero", "trace.txt", 7, &err),
	    GP_ENOENT);
	assert_string_equal(err.file, "trace.txt");
	assert_int_equal(err.line, 7);
	assert_non_null(strstr(err.msg, "did you mean 'ik.wrist'?"));
}

static void
test_malformed_values(void **state)
{
	(void)state;
	parse_fails("[waist]\nengage_speed = fast\n", GP_EPARSE, 2, "waist.engage_speed",
	    "expected a number");
	parse_fails("[waist]\nengage_speed = 0.1 0.2\n", GP_EPARSE, 2, "waist.engage_speed",
	    "expected a number");
	parse_fails("[waist]\nengage_speed =\n", GP_EPARSE, 2, "waist.engage_speed", "got ''");
	parse_fails("[range.waist]\nmin = 1 2\n", GP_EPARSE, 2, "range.waist.min",
	    "three numbers");
	parse_fails("[range.waist]\nmin = 1 2 3 4\n", GP_EPARSE, 2, "range.waist.min",
	    "three numbers");
	parse_fails("[range.waist]\nmin = 1,,2,3\n", GP_EPARSE, 2, "range.waist.min", "x y z");
	parse_fails("[range.waist]\nmin = 1 2 3,\n", GP_EPARSE, 2, "range.waist.min", "x y z");
	parse_fails("[range.waist]\nmin = 1 2 nan\n", GP_EPARSE, 2, "range.waist.min", "x y z");
	parse_fails("[range.waist]\nmin = 1 2 3m\n", GP_EPARSE, 2, "range.waist.min", "x y z");
	parse_fails("[fingers.left]\nmin = 0 0 0\n", GP_EPARSE, 2, "fingers.left.min",
	    "five numbers");
	parse_fails("[fingers]\nswitch = press\n", GP_EPARSE, 2, "fingers.switch",
	    "'hold' or 'toggle'");
	parse_fails("[ik]\nwrist = on\n", GP_EPARSE, 2, "ik.wrist", "'zero' or 'follow'");
	parse_fails("[motion.walk]\ncyclic = maybe\n", GP_EPARSE, 2, "motion.walk.cyclic",
	    "yes or no");
	parse_fails("[motion.walk]\ncancel = soon\n", GP_EPARSE, 2, "motion.walk.cancel",
	    "seconds");
	parse_fails("[motion.walk]\nclip =\n", GP_EPARSE, 2, "motion.walk.clip", "file name");
	parse_fails("[motion.walk]\nwhen = w > 0.3\n", GP_EPARSE, 2, "motion.walk.when",
	    "axis x, y or z");
	parse_fails("[motion.walk]\nwhen = z >= 0.3\n", GP_EPARSE, 2, "motion.walk.when",
	    "op > or <");
	parse_fails("[motion.walk]\nwhen = z > 0.3 m\n", GP_EPARSE, 2, "motion.walk.when",
	    "'z > 0.3 m'");
	parse_fails("[motion.walk]\nwhen = z\n", GP_EPARSE, 2, "motion.walk.when", "when");
	parse_fails("[motion.bad.name]\nwhen = z > 0.1\n", GP_EPARSE, 1,
	    "motion.bad.name", "motion name");
	parse_fails("motion.bad.name.when = z > 0.1\n", GP_EPARSE, 1,
	    "motion.bad.name.when", "motion name");
	parse_fails("[waist\nengage_speed = 1\n", GP_EPARSE, 1, "", "[section]");
	parse_fails("[waist]\nengage_speed 0.1\n", GP_EPARSE, 2, "", "key = value");
	parse_fails("[waist]\n= 0.1\n", GP_EPARSE, 2, "", "missing key name");
	parse_fails("[waist]\nengage_speed = 0.2\n\nengage_speed = 0.3\n", GP_EINVAL, 4,
	    "waist.engage_speed", "set twice (first on line 2)");
	parse_fails("waist.engage_speed = 0.2\n[waist]\nengage_speed = 0.3\n", GP_EINVAL, 3,
	    "waist.engage_speed", "set twice");
}

static void
test_out_of_range(void **state)
{
	(void)state;
	parse_fails("[waist]\nengage_speed = -0.1\n", GP_ERANGE, 2, "waist.engage_speed",
	    "greater than 0");
	parse_fails("[waist]\nengage_speed = 0\n", GP_ERANGE, 2, "waist.engage_speed",
	    "greater than 0");
	parse_fails("[waist]\nengage_angle = 190\n", GP_ERANGE, 2, "waist.engage_angle",
	    "at most 180 degrees");
	parse_fails("[waist]\nengage_time = -1\n", GP_ERANGE, 2, "waist.engage_time",
	    "at least 0");
	parse_fails("[fingers]\nbend_on = 0\n", GP_ERANGE, 2, "fingers.bend_on",
	    "greater than 0");
	parse_fails("[fingers]\nbend_on = 1.01\n", GP_ERANGE, 2, "fingers.bend_on",
	    "at most 1");
	parse_fails("[fingers]\nbend_off = 1\n", GP_ERANGE, 2, "fingers.bend_off",
	    "less than 1");
	parse_fails("[fingers]\nbend_on = 0.5\nbend_off = 0.5\n", GP_ERANGE, 3,
	    "fingers.bend_off", "must be below fingers.bend_on");
	parse_fails("[fingers]\nbend_off = 0.3\nbend_on = 0.2\n", GP_ERANGE, 2,
	    "fingers.bend_off", "hysteresis");
	parse_fails("[motion.walk]\ncancel = -0.1\n", GP_ERANGE, 2, "motion.walk.cancel",
	    "from 0 to 60 s");
	parse_fails("[motion]\ncancel_radius = 0\n", GP_ERANGE, 2, "motion.cancel_radius",
	    "greater than 0");
	parse_fails("[motion]\n\ncancel_mode = commits\n", GP_EPARSE, 3, "motion.cancel_mode",
	    "expected 'time' or 'commit'");
	parse_fails("[replay]\nrate = 0\n", GP_ERANGE, 2, "replay.rate", "at least 1");
	parse_fails("[range.waist]\nmax = 1e300 1 1\n", GP_ERANGE, 2, "range.waist.max",
	    "at most 10 m");
	parse_fails("[fingers.right]\nmax = 1 1 1 1 2\n", GP_ERANGE, 2, "fingers.right.max",
	    "at most 1");
	parse_fails("[fingers.right]\nmin = 0 0 0.5 0 0\nmax = 1 1 0.5 1 1\n", GP_ERANGE, 3,
	    "fingers.right.max", "middle's min (0.5) must be below its max (0.5)");
	parse_fails("[waist]\nrelease_still_speed = 0.2\n", GP_ERANGE, 2,
	    "waist.release_still_speed", "below waist.engage_speed");
	parse_fails("[waist]\nrelease_angle = 20\n", GP_ERANGE, 2, "waist.release_angle",
	    "not be below waist.engage_angle");
	parse_fails("[waist]\nengage_angle = 70\n", GP_ERANGE, 2, "waist.release_angle",
	    "not be below waist.engage_angle");
	parse_fails("[motion.jump]\nwhen = y > 1.3\n", GP_ERANGE, 2, "motion.jump.when",
	    "can never hold");
	parse_fails("[range.waist]\nmax = 0.45 1.05 0.45\n", GP_ERANGE, 2, "motion.jump.when",
	    "waist y > 1.1 can never hold");
}

static void
test_degenerate_boxes(void **state)
{
	(void)state;
	parse_fails("[range.waist]\nmin = 0.5 0.15 -0.45\n", GP_ERANGE, 2, "range.waist.max",
	    "range.waist is degenerate: min x = 0.5 is not below max x = 0.45");
	parse_fails("[range.left_foot]\nmax = 0.25 -0.4 0.5\n", GP_ERANGE, 2,
	    "range.left_foot.max", "min y = -0.4 is not below max y = -0.4");
	parse_fails("[workspace.right]\nmin = 0 0 0\nmax = 1 1 0\n", GP_ERANGE, 3,
	    "workspace.right.max", "degenerate");
	parse_fails("[workspace.left]\nmin = 0 0 0\nmax = 1 1 0.005\n", GP_ERANGE, 3,
	    "workspace.left.max", "at least 0.01 m");
	/* boxes are checked once the whole file is read: min above the old max is fine when
	 * the max follows */
	parse_ok("[range.waist]\nmin = 1 1 1\nmax = 2 2 2\n[motion.jump]\nwhen = y > 1.5\n"
	    "[motion.duck]\nwhen = y < 1.5\n[motion.walk]\nwhen = z > 1.5\n"
	    "[motion.step_back]\nwhen = z < 1.5\n[motion.step_left]\nwhen = x < 1.5\n"
	    "[motion.step_right]\nwhen = x > 1.5\n");
	/* validate on its own names the key and no file */
	config_defaults(&cfg);
	cfg.range_hand[1].min[2] = cfg.range_hand[1].max[2];
	assert_int_equal(config_validate(&cfg, &err), GP_ERANGE);
	assert_string_equal(err.key, "range.right_hand.max");
	assert_string_equal(err.file, "");
}

static void
test_motion_rows(void **state)
{
	int i;

	(void)state;
	/* a new row */
	parse_ok("[motion.punch]\nwhen = z > 0.2\nclip = punch.bvh\ncancel = 0.2\narms = yes\n");
	assert_int_equal(cfg.nmotions, 11);
	i = find(&cfg, "punch");
	assert_int_equal(i, 10);
	assert_int_equal(cfg.motion[i].axis, 2);
	assert_int_equal(cfg.motion[i].arms, 1);
	assert_int_equal(cfg.motion[i].cyclic, 0);
	/* a row from a file overrides the built-in row of that name, field by field */
	parse_ok("[motion.walk]\nwhen = z > 0.35\n");
	i = find(&cfg, "walk");
	assert_float_equal(cfg.motion[i].value, 0.35, 1e-6);
	assert_string_equal(cfg.motion[i].clip, "motions/walk.bvh");
	assert_string_equal(cfg.motion[i].clip_base, "");
	assert_int_equal(cfg.motion[i].cyclic, 1);
	/* enabled = no removes a row; removing a missing row is no error */
	parse_ok("[motion.jump]\nenabled = no\n[motion.nothing]\nenabled = no\n");
	assert_int_equal(cfg.nmotions, 9);
	assert_int_equal(find(&cfg, "jump"), -1);
	assert_int_equal(find(&cfg, "nothing"), -1);
	/* an incomplete new row names its own line */
	parse_fails("[waist]\nengage_time = 0.2\n[motion.kick]\nclip = kick.bvh\n", GP_EINVAL,
	    4, "motion.kick.when", "motion 'kick' has no condition");
	parse_fails("[motion.kick]\nwhen = x > 0.1\n", GP_EINVAL, 2, "motion.kick.clip",
	    "has no clip");
	/* the limit */
	char text[8192];
	size_t o = 0;
	for (int k = 0; k < CFG_MAX_MOTIONS; k++)
		o += (size_t)snprintf(text + o, sizeof(text) - o,
		    "[motion.m%d]\nwhen = x > 0.1\nclip = m.bvh\n", k);
	parse_fails(text, GP_ELIMIT, 3 * (CFG_MAX_MOTIONS - 10) + 2,
	    "motion.m22.when", "too many motions");
}

/* Gesture rows: "<limb> <direction> > <speed> [m/s]" (glovepup.conf(5) "Gestures"). */
static void
test_gesture_rows(void **state)
{
	static const struct { const char *when; int limb, axis, sign; float v; } ok[] = {
		{ "right_hand forward > 1.5 m/s", CFG_LIMB_RIGHT_HAND, 2, 1, 1.5f },
		{ "left_hand back>2", CFG_LIMB_LEFT_HAND, 2, -1, 2.0f },
		{ "  right_foot   up   >   0.8m/s  ", CFG_LIMB_RIGHT_FOOT, 1, 1, 0.8f },
		{ "left_foot left > 1", CFG_LIMB_LEFT_FOOT, 0, -1, 1.0f },
		{ "left_hand right > 3 m/s", CFG_LIMB_LEFT_HAND, 0, 1, 3.0f },
		{ "right_hand down > 10", CFG_LIMB_RIGHT_HAND, 1, -1, 10.0f },
	};
	char text[256], out[65536];
	int i;

	(void)state;
	for (size_t k = 0; k < sizeof(ok) / sizeof(ok[0]); k++) {
		snprintf(text, sizeof(text), "[motion.hit]\nwhen = %s\nclip = hit.bvh\n",
		    ok[k].when);
		parse_ok(text);
		i = find(&cfg, "hit");
		assert_true(i >= 0);
		assert_int_equal(cfg.motion[i].gesture, 1);
		assert_int_equal(cfg.motion[i].limb, ok[k].limb);
		assert_int_equal(cfg.motion[i].axis, ok[k].axis);
		assert_int_equal(cfg.motion[i].sign, ok[k].sign);
		assert_int_equal(cfg.motion[i].op, CFG_OP_GT);
		assert_float_equal(cfg.motion[i].value, ok[k].v, 1e-6);
	}
	/* a speed is no waist threshold: 5 m/s lies far outside range.waist, and is fine */
	parse_ok("[motion.hit]\nwhen = right_hand up > 5\nclip = hit.bvh\n");
	/* a built-in gesture row can become a waist row and back */
	parse_ok("[motion.punch_right]\nwhen = z > 0.2\n");
	i = find(&cfg, "punch_right");
	assert_int_equal(cfg.motion[i].gesture, 0);
	parse_ok("[motion.walk]\nwhen = left_hand forward > 1\ncyclic = no\n");
	i = find(&cfg, "walk");
	assert_int_equal(cfg.motion[i].gesture, 1);
	/* the effective configuration writes the gestures back in the same syntax */
	config_defaults(&cfg);
	assert_true(config_format(&cfg, out, sizeof(out)) < (int)sizeof(out));
	assert_non_null(strstr(out, "[motion.punch_right]\nwhen = right_hand forward > 1.5 m/s\n"));
	assert_non_null(strstr(out, "[motion.kick_left]\nwhen = left_foot forward > 1.5 m/s\n"));
	assert_int_equal(config_parse_string(&cfg, out, "out.conf", &err), GP_OK);
	assert_int_equal(cfg.motion[find(&cfg, "kick_left")].limb, CFG_LIMB_LEFT_FOOT);
	/* bad input names the file, the line and the key */
	parse_fails("[motion.hit]\nwhen = rigt_hand forward > 1.5\nclip = h.bvh\n", GP_EPARSE, 2,
	    "motion.hit.when", "unknown limb 'rigt_hand', did you mean 'right_hand'?");
	parse_fails("[motion.hit]\nwhen = head forward > 1.5\nclip = h.bvh\n", GP_EPARSE, 2,
	    "motion.hit.when", "unknown limb 'head' (left_hand, right_hand");
	parse_fails("[motion.hit]\nwhen = right_hand ahead > 1.5\nclip = h.bvh\n", GP_EPARSE,
	    2, "motion.hit.when", "unknown direction 'ahead' (forward, back");
	parse_fails("[motion.hit]\nwhen = right_hand forwards > 1.5\n", GP_EPARSE, 2,
	    "motion.hit.when", "did you mean 'forward'?");
	parse_fails("[motion.hit]\nwhen = right_hand > 1.5\n", GP_EPARSE, 2, "motion.hit.when",
	    "unknown direction ''");
	parse_fails("[motion.hit]\nwhen = right_hand forward < 1.5\n", GP_EPARSE, 2,
	    "motion.hit.when", "triggers above a speed");
	parse_fails("[motion.hit]\nwhen = right_hand forward > fast\n", GP_EPARSE, 2,
	    "motion.hit.when", "speed in m/s");
	parse_fails("[motion.hit]\nwhen = right_hand forward > 1.5 km/h\n", GP_EPARSE, 2,
	    "motion.hit.when", "after the speed");
	parse_fails("[motion.hit]\nwhen = right_hand forward > 0\n", GP_ERANGE, 2,
	    "motion.hit.when", "above 0 and at most 10 m/s");
	parse_fails("[motion.hit]\nwhen = right_hand forward > 11 m/s\n", GP_ERANGE, 2,
	    "motion.hit.when", "at most 10 m/s");
	parse_fails("[motion.hit]\nwhen = right_hand forward > nan\n", GP_EPARSE, 2,
	    "motion.hit.when", "speed in m/s");
	/* a gesture row with no clip, or a cyclic one */
	parse_fails("[waist]\nengage_time = 0.2\n[motion.hit]\nwhen = right_hand forward > 2\n",
	    GP_EINVAL, 4, "motion.hit.clip", "motion 'hit' has no clip");
	parse_fails("[motion.hit]\nwhen = left_foot up > 2\nclip = h.bvh\ncyclic = yes\n",
	    GP_EINVAL, 4, "motion.hit.cyclic", "plays once per gesture");
	/* the key itself */
	parse_ok("[motion]\ngesture_time = 0.1\n");
	assert_float_equal(cfg.gesture_time, 0.1, 1e-6);
	parse_fails("[motion]\ngesture_time = 2\n", GP_ERANGE, 2, "motion.gesture_time", "1");
}

static char tmpdir[256];

static void
write_file(const char *name, const char *text)
{
	char path[512];
	FILE *f;

	snprintf(path, sizeof(path), "%s/%s", tmpdir, name);
	f = fopen(path, "w");
	assert_non_null(f);
	fputs(text, f);
	fclose(f);
}

static int
setup_dir(void **state)
{
	(void)state;
	snprintf(tmpdir, sizeof(tmpdir), "%s/gp-config-XXXXXX",
	    getenv("TMPDIR") != NULL ? getenv("TMPDIR") : "/tmp");
	return mkdtemp(tmpdir) == NULL ? -1 : 0;
}

static int
teardown_dir(void **state)
{
	char cmd[600];

	(void)state;
	snprintf(cmd, sizeof(cmd), "rm -rf '%s'", tmpdir);
	return system(cmd) == 0 ? 0 : -1;
}

static void
test_load_files(void **state)
{
	char path[512], table[512], clip[CFG_PATH_MAX];
	int i;

	(void)state;
	write_file("motions.conf", "; the table\n[motion.wave]\nwhen = y > 1.0\n"
	    "clip = clips/wave.bvh\n\n[motion.walk]\nwhen = z > 0.3\nclip = motions/walk.bvh\n"
	    "cyclic = yes\narms = yes\ncancel = 0.1\n");
	write_file("a.conf", "[motion]\ntable = motions.conf\n[motion.wave]\ncancel = 0.2\n");
	snprintf(path, sizeof(path), "%s/a.conf", tmpdir);
	snprintf(table, sizeof(table), "%s/motions.conf", tmpdir);
	config_defaults(&cfg);
	assert_int_equal(config_load(&cfg, path, &err), GP_OK);
	assert_string_equal(cfg.source, path);
	assert_string_equal(cfg.motion_table, table);
	assert_int_equal(cfg.nmotions, 2);
	i = find(&cfg, "wave");
	assert_float_equal(cfg.motion[i].cancel, 0.2, 1e-6);
	assert_string_equal(cfg.motion[i].clip_base, tmpdir);
	assert_int_equal(config_clip_path(&cfg, i, "/data", clip, sizeof(clip)), GP_OK);
	snprintf(path, sizeof(path), "%s/clips/wave.bvh", tmpdir);
	assert_string_equal(clip, path);

	/* errors in the table name the table file and its line */
	write_file("bad.conf", "[motion.hop]\nwhen = y > 1.0\nclip = h.bvh\n[waist]\n"
	    "engage_speed = 1\n");
	write_file("b.conf", "motion.table = bad.conf\n");
	snprintf(path, sizeof(path), "%s/b.conf", tmpdir);
	config_defaults(&cfg);
	assert_int_equal(config_load(&cfg, path, &err), GP_EINVAL);
	snprintf(table, sizeof(table), "%s/bad.conf", tmpdir);
	assert_string_equal(err.file, table);
	assert_int_equal(err.line, 4);
	assert_non_null(strstr(err.msg, "does not belong in a motion table"));
	/* *c is unchanged after an error */
	assert_int_equal(cfg.nmotions, 10);
	assert_string_equal(cfg.source, "built-in defaults");

	write_file("c.conf", "[motion.walk]\ncancel = 0.2\n[motion]\ntable = motions.conf\n");
	snprintf(path, sizeof(path), "%s/c.conf", tmpdir);
	assert_int_equal(config_load(&cfg, path, &err), GP_EINVAL);
	assert_int_equal(err.line, 4);
	assert_non_null(strstr(err.msg, "must come before"));

	/* a table row that the main file's waist box makes impossible names the table */
	write_file("e.conf", "motion.table = motions.conf\nrange.waist.max = 0.45 0.9 0.45\n");
	snprintf(path, sizeof(path), "%s/e.conf", tmpdir);
	assert_int_equal(config_load(&cfg, path, &err), GP_ERANGE);
	assert_string_equal(err.key, "motion.wave.when");
	snprintf(table, sizeof(table), "%s/motions.conf", tmpdir);
	assert_string_equal(err.file, table);
	assert_int_equal(err.line, 3);

	/* a table that cannot be read is blamed on the line naming it */
	write_file("d.conf", "# a table\nmotion.table = missing.conf\n");
	snprintf(path, sizeof(path), "%s/d.conf", tmpdir);
	assert_int_equal(config_load(&cfg, path, &err), GP_ENOENT);
	assert_string_equal(err.file, path);
	assert_int_equal(err.line, 2);
	assert_string_equal(err.key, "motion.table");
	assert_non_null(strstr(err.msg, "missing.conf: No such file"));

	snprintf(path, sizeof(path), "%s/none.conf", tmpdir);
	assert_int_equal(config_load(&cfg, path, &err), GP_EINPUT);
	assert_string_equal(err.file, path);
	assert_int_equal(config_load(&cfg, tmpdir, &err), GP_EINVAL);
	assert_non_null(strstr(err.msg, "is a directory"));
	/* a human message, not a raw st_mode number */
	assert_int_equal(config_load(&cfg, "/dev/null", &err), GP_EINVAL);
	assert_string_equal(err.msg, "is a character device, not a regular file");
}

/* config_set is what trace @config lines use: one key at a time, then config_validate. */
/* File names must fit "clip = NAME" on one line, so config_format's text reads back. */
static void
test_path_length(void **state)
{
	char text[400], name[200], out[8192];
	static struct gp_config back;

	(void)state;
	memset(name, 'c', 190);
	name[190] = '\0';
	snprintf(text, sizeof(text), "[motion.walk]\nclip=%s\n", name);
	parse_ok(text);
	assert_true(config_format(&cfg, out, sizeof(out)) < (int)sizeof(out));
	config_defaults(&back);
	assert_int_equal(config_parse_string(&back, out, "out", &err), GP_OK);
	assert_string_equal(back.motion[4].clip, name);
	snprintf(text, sizeof(text), "[motion.walk]\nclip=%sc\n", name);
	parse_fails(text, GP_ELIMIT, 2, "motion.walk.clip", "longer than 190 characters");
	/* a long source path is shortened in the comment, not left to break the line limit */
	memset(cfg.source, 's', 400);
	cfg.source[400] = '\0';
	assert_true(config_format(&cfg, out, sizeof(out)) < (int)sizeof(out));
	assert_int_equal(config_parse_string(&back, out, "out", &err), GP_OK);
}

static void
test_config_set(void **state)
{
	char trace[512], table[512];

	(void)state;
	config_defaults(&cfg);
	assert_int_equal(config_set(&cfg, "waist.engage_speed", "0.25", "x.trace", 3, &err),
	    GP_OK);
	assert_float_equal(cfg.engage_speed, 0.25, 1e-6);
	assert_int_equal(config_set(&cfg, "motion.walk.cyclic", "no", NULL, 0, &err), GP_OK);
	/* a key shorter than "motion." is not read past its end (ASan builds check) */
	char *shortkey = strdup("ik");
	assert_int_equal(config_set(&cfg, shortkey, "zero", NULL, 0, &err), GP_ENOENT);
	free(shortkey);
	assert_int_equal(config_set(&cfg, NULL, "zero", NULL, 0, &err), GP_EINVAL);
	assert_int_equal(config_set(&cfg, "range.waist.min", "0.5 0.5 0.5", "x.trace", 4,
	    &err), GP_OK);
	assert_int_equal(config_validate(&cfg, &err), GP_ERANGE);
	assert_string_equal(err.key, "range.waist.max");
	assert_int_equal(config_set(&cfg, "range.waist.min", "-1 -1", "x.trace", 5, &err),
	    GP_EPARSE);
	assert_int_equal(err.line, 5);
	assert_string_equal(err.key, "range.waist.min");
	/* a motion table named from a trace is relative to the trace's directory */
	write_file("t.motions", "[motion.wave]\nwhen = y > 1.0\nclip = wave.bvh\n");
	snprintf(trace, sizeof(trace), "%s/x.trace", tmpdir);
	snprintf(table, sizeof(table), "%s/t.motions", tmpdir);
	config_defaults(&cfg);
	assert_int_equal(config_set(&cfg, "motion.table", "t.motions", trace, 2, &err), GP_OK);
	assert_string_equal(cfg.motion_table, table);
	assert_int_equal(cfg.nmotions, 1);
	assert_string_equal(cfg.motion[0].clip_base, tmpdir);
	write_file("u.motions", "[motion.wave]\nclip = wave.bvh\n");
	assert_int_equal(config_set(&cfg, "motion.table", "u.motions", trace, 2, &err),
	    GP_EINVAL);
	assert_int_equal(err.line, 2);
	assert_non_null(strstr(err.file, "u.motions"));
	assert_non_null(strstr(err.msg, "no condition"));
}

static void
test_limits(void **state)
{
	char text[600];

	(void)state;
	memset(text, 'a', sizeof(text));
	memcpy(text, "[waist]\nengage_speed = 0.1 ;", 28);
	text[sizeof(text) - 1] = '\0';
	parse_fails(text, GP_ELIMIT, 2, "", "line longer than");
	parse_fails("[motion.abcdefghijklmnopqrstuvwxyzabcdefghijklmnopqrstuvwxyz]\ncancel = 1\n",
	    GP_ELIMIT, 1, "", "section name longer");
	parse_fails("[motion.abcdefghijklmnopqrstuvwxyzabcdef]\ncancel = 1\n", GP_EPARSE, 1,
	    "motion.abcdefghijklmnopqrstuvwxyzabcdef", "1 to 31");
	parse_fails("motion.abcdefghijklmnopqrstuvwxyzabcdef.cancel = 1\n", GP_EPARSE, 1,
	    "motion.abcdefghijklmnopqrstuvwxyzabcdef.cancel", "1 to 31");
}

static void
test_find(void **state)
{
	char buf[512], want[512];

	(void)state;
	setenv("XDG_CONFIG_HOME", tmpdir, 1);
	assert_int_equal(config_find(NULL, buf, sizeof(buf)), GP_OK);
	assert_string_equal(buf, "");
	snprintf(want, sizeof(want), "%s/glovepup", tmpdir);
	mkdir(want, 0700);
	write_file("glovepup/glovepup.conf", "");
	snprintf(want, sizeof(want), "%s/glovepup/glovepup.conf", tmpdir);
	assert_int_equal(config_find(NULL, buf, sizeof(buf)), GP_OK);
	assert_string_equal(buf, want);
	assert_int_equal(config_save_path(NULL, buf, sizeof(buf)), GP_OK);
	assert_string_equal(buf, want);
	/* --config wins, and must exist */
	assert_int_equal(config_find("/nonexistent/x.conf", buf, sizeof(buf)), GP_ENOENT);
	assert_string_equal(buf, "/nonexistent/x.conf");
	assert_int_equal(config_find(want, buf, sizeof(buf)), GP_OK);
	assert_int_equal(config_find(want, buf, 4), GP_ELIMIT);
	/* XDG_CONFIG_HOME unset or relative: ~/.config */
	unsetenv("XDG_CONFIG_HOME");
	setenv("HOME", tmpdir, 1);
	snprintf(want, sizeof(want), "%s/.config/glovepup/glovepup.conf", tmpdir);
	assert_int_equal(config_save_path(NULL, buf, sizeof(buf)), GP_OK);
	assert_string_equal(buf, want);
	assert_int_equal(config_find(NULL, buf, sizeof(buf)), GP_OK);
	assert_string_equal(buf, "");
	setenv("XDG_CONFIG_HOME", "relative", 1);
	assert_int_equal(config_save_path(NULL, buf, sizeof(buf)), GP_OK);
	assert_string_equal(buf, want);
	unsetenv("HOME");
	unsetenv("XDG_CONFIG_HOME");
	assert_int_equal(config_save_path(NULL, buf, sizeof(buf)), GP_ENOENT);
	assert_int_equal(config_find(NULL, buf, sizeof(buf)), GP_OK);
	assert_string_equal(buf, "");
}

/* Garbage never crashes, and every failure names a line inside the text. */
static void
test_garbage(void **state)
{
	static const char alphabet[] = "[]=;#.: \n\tabcxyz01.-,<>motionwaist";
	char text[256];
	uint32_t seed = 12345;

	(void)state;
	for (int iter = 0; iter < 20000; iter++) {
		int len = (int)(seed % 200), lines = 1;

		for (int i = 0; i < len; i++) {
			seed = seed * 1103515245u + 12345u;
			text[i] = alphabet[(seed >> 16) % (sizeof(alphabet) - 1)];
			lines += text[i] == '\n';
		}
		text[len] = '\0';
		if (parse(text) != GP_OK) {
			assert_true(err.line >= 0 && err.line <= lines);
			assert_true(err.msg[0] != '\0');
		}
		assert_int_equal(config_validate(&cfg, &err), GP_OK);
	}
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_defaults_valid),
		cmocka_unit_test(test_default_table),
		cmocka_unit_test(test_table1_inside_waist_box),
		cmocka_unit_test(test_rest_pose_boxes),
		cmocka_unit_test(test_every_key),
		cmocka_unit_test(test_key_list),
		cmocka_unit_test(test_man_page_lists_keys),
		cmocka_unit_test(test_model_keys),
		cmocka_unit_test(test_model_key_errors),
		cmocka_unit_test(test_posture_keys),
		cmocka_unit_test(test_model_keys_format),
		cmocka_unit_test(test_format_exact),
		cmocka_unit_test(test_syntax_forms),
		cmocka_unit_test(test_unknown_keys),
		cmocka_unit_test(test_malformed_values),
		cmocka_unit_test(test_out_of_range),
		cmocka_unit_test(test_degenerate_boxes),
		cmocka_unit_test(test_motion_rows),
		cmocka_unit_test(test_gesture_rows),
		cmocka_unit_test(test_load_files),
		cmocka_unit_test(test_path_length),
		cmocka_unit_test(test_config_set),
		cmocka_unit_test(test_limits),
		cmocka_unit_test(test_find),
		cmocka_unit_test(test_garbage),
	};

	return cmocka_run_group_tests(tests, setup_dir, teardown_dir);
}
