/* SPDX-License-Identifier: MIT */
/* test_calib.c - calibration maths (src/core/step/calib.c) on synthetic sweeps with noise,
 * glitches and lost samples: the boxes must come out within 1 cm of the intended ones. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include <cglm/cglm.h>

#include "core/step/calib.h"

static uint64_t rng = 0x9e3779b97f4a7c15u;

static double
uniform(void)
{
	/* xorshift64*: deterministic, so a failure reproduces */
	rng ^= rng >> 12;
	rng ^= rng << 25;
	rng ^= rng >> 27;
	return (double)((rng * 2685821657736338717u) >> 11) / 9007199254740992.0;
}

static double
gauss(double sigma)
{
	double u = uniform() + 1e-12, v = uniform();

	return sigma * sqrt(-2.0 * log(u)) * cos(2.0 * GLM_PI * v);
}

static const struct cfg_box intended[2] = {
	{ { -0.30f, 0.10f, 0.25f }, { 0.05f, 0.45f, 0.70f } },
	{ { -0.02f, 0.12f, 0.20f }, { 0.33f, 0.50f, 0.62f } },
};

/* 5 s of rest at the centre, then 60 s of sweeping (sinusoids per axis, which dwell at the
 * extremes as a person reaching for them does), then 6 s open hand / fist.  noise_m is
 * the tracker noise, glitch the fraction of samples thrown far away. */
static int
synth(struct glove_sample *s, int max, double noise_m, double glitch, double lost)
{
	int n = 0;

	for (int k = 0; k < 71 * 60 && n + 2 <= max; k++) {
		double t = k / 60.0;

		for (int side = 0; side < 2; side++) {
			struct glove_sample *g = &s[n++];
			const struct cfg_box *b = &intended[side];
			static const double freq[3] = { 0.31, 0.23, 0.17 };

			memset(g, 0, sizeof(*g));
			g->side = side;
			g->t = t;
			g->flags = GLOVE_TRACKED;
			for (int a = 0; a < 3; a++) {
				double c = 0.5 * (b->min[a] + b->max[a]), h = 0.5 * (b->max[a] - b->min[a]);
				double x = c;

				if (t >= 5.0 && t < 65.0)
					x = c + h * sin(2.0 * GLM_PI * freq[a] * (t - 5.0) + a + side);
				g->pos[a] = (float)(x + gauss(noise_m));
			}
			if (uniform() < glitch)
				g->pos[(int)(uniform() * 3)] += (float)(uniform() < 0.5 ? -0.8 : 0.8);
			if (uniform() < lost) {
				g->flags = GLOVE_POS_LOST;
				g->pos[0] = g->pos[1] = g->pos[2] = 9.0f;
			}
			for (int f = 0; f < FINGER_COUNT; f++) {
				/* raw bends 0.1 open .. 0.8 fist, fist in the second half of the step */
				double fist = t >= 68.0 ? 0.8 - 0.05 * f : 0.1 + 0.02 * f;

				g->bend[f] = (float)(fist + gauss(0.01));
			}
		}
	}
	return n;
}

static const struct calib_window w_rest = { 0.5, 4.5 }, w_sweep = { 5.0, 65.0 },
    w_fingers = { 65.0, 71.0 };

static void
test_percentile(void **state)
{
	float v[5] = { 5, 1, 4, 2, 3 }, scratch[5];

	(void)state;
	assert_float_equal(calib_percentile(v, 5, 0, scratch), 1.0f, 1e-6);
	assert_float_equal(calib_percentile(v, 5, 50, scratch), 3.0f, 1e-6);
	assert_float_equal(calib_percentile(v, 5, 100, scratch), 5.0f, 1e-6);
	assert_float_equal(calib_percentile(v, 5, 12.5, scratch), 1.5f, 1e-6);
	assert_float_equal(v[0], 5.0f, 0); /* the input is untouched */
	assert_float_equal(calib_percentile(v, 0, 50, scratch), 0.0f, 0);
}

static void
check_boxes(double noise, double glitch, double lost)
{
	static struct glove_sample s[2 * 71 * 60];
	struct calib_opts o;
	struct calib_result r;
	struct gp_error e;
	int n = synth(s, 2 * 71 * 60, noise, glitch, lost);

	calib_opts_default(&o);
	assert_int_equal(calib_compute(s, n, &w_rest, &w_sweep, &w_fingers, &o, &r, &e), GP_OK);
	for (int side = 0; side < 2; side++) {
		assert_true(r.have_workspace[side]);
		for (int a = 0; a < 3; a++) {
			float c = 0.5f * (intended[side].min[a] + intended[side].max[a]);

			assert_float_equal(r.workspace[side].min[a], intended[side].min[a], 0.01);
			assert_float_equal(r.workspace[side].max[a], intended[side].max[a], 0.01);
			assert_float_equal(r.rest[side][a], c, 0.01);
		}
		assert_true(r.have_fingers[side]);
		for (int f = 0; f < FINGER_COUNT; f++) {
			assert_float_equal(r.finger_min[side][f], 0.1 + 0.02 * f, 0.03);
			assert_float_equal(r.finger_max[side][f], 0.8 - 0.05 * f, 0.03);
		}
	}
}

static void
test_clean_sweep(void **state)
{
	(void)state;
	check_boxes(0.0, 0.0, 0.0);
}

static void
test_noise_glitches_and_lost_samples(void **state)
{
	(void)state;
	/* 3 mm tracker noise, 1% of samples thrown 0.8 m away, 5% lost with garbage positions */
	check_boxes(0.003, 0.01, 0.05);
}

static void
test_degenerate_finger_refused(void **state)
{
	static struct glove_sample s[2 * 71 * 60];
	struct calib_opts o;
	struct calib_result r;
	struct gp_error e;
	int n = synth(s, 2 * 71 * 60, 0.0, 0.0, 0.0);

	(void)state;
	for (int i = 0; i < n; i++)
		if (s[i].side == 1)
			s[i].bend[FINGER_RING] = 0.4f; /* a dead sensor */
	calib_opts_default(&o);
	assert_int_equal(calib_compute(s, n, &w_rest, &w_sweep, &w_fingers, &o, &r, &e), GP_ERANGE);
	assert_non_null(strstr(e.msg, "right ring finger"));
}

static void
test_no_samples(void **state)
{
	struct glove_sample s[3];
	struct calib_opts o;
	struct calib_result r;
	struct gp_error e;

	(void)state;
	memset(s, 0, sizeof(s));
	calib_opts_default(&o);
	assert_int_equal(calib_compute(s, 0, &w_rest, &w_sweep, &w_fingers, &o, &r, &e), GP_EINVAL);
	assert_int_equal(calib_compute(s, 3, &w_rest, &w_sweep, &w_fingers, &o, &r, &e), GP_EINVAL);
}

static int
has_warning(const struct calib_result *r, const char *needle)
{
	for (int i = 0; i < r->nwarnings; i++)
		if (strstr(r->warning[i], needle) != NULL)
			return 1;
	return 0;
}

static void
test_warnings(void **state)
{
	static struct glove_sample s[2 * 71 * 60];
	static struct gp_config cfg;
	struct calib_opts o;
	struct calib_result r;
	struct gp_error e;
	int n = synth(s, 2 * 71 * 60, 0.0, 0.0, 0.0);

	(void)state;
	memset(&cfg, 0, sizeof(cfg));
	cfg.bend_on = 0.6f;
	cfg.range_waist = (struct cfg_box){ { -0.45f, 0.15f, -0.45f }, { 0.45f, 1.25f, 0.45f } };
	cfg.nmotions = 2;
	cfg.motion[0] = (struct cfg_motion){ .name = "walk", .axis = 2, .op = CFG_OP_GT, .value = 0.3f };
	cfg.motion[1] = (struct cfg_motion){ .name = "fly", .axis = 1, .op = CFG_OP_GT, .value = 1.5f };
	calib_opts_default(&o);
	assert_int_equal(calib_compute(s, n, &w_rest, &w_sweep, &w_fingers, &o, &r, &e), GP_OK);
	calib_check(&cfg, &o, s, n, &w_fingers, &r);
	assert_true(has_warning(&r, "motion fly"));
	assert_false(has_warning(&r, "motion walk"));
	assert_true(has_warning(&r, "workspaces overlap"));
	assert_false(has_warning(&r, "too small"));
	assert_false(has_warning(&r, "off centre"));
	assert_false(has_warning(&r, "never reaches"));

	/* a tiny sweep, a rest point at one end, and a finger that only blinks into a fist */
	for (int i = 0; i < n; i++) {
		if (s[i].side == 0)
			s[i].pos[1] = 0.3f + 0.1f * (s[i].pos[1] - 0.3f);
		if (s[i].side == 1 && s[i].t < 5.0)
			s[i].pos[0] = intended[1].min[0];
		if (s[i].side == 0 && s[i].t >= 65.0)
			s[i].bend[FINGER_INDEX] = s[i].t > 70.83 ? 0.9f : 0.1f;
	}
	assert_int_equal(calib_compute(s, n, &w_rest, &w_sweep, &w_fingers, &o, &r, &e), GP_OK);
	calib_check(&cfg, &o, s, n, &w_fingers, &r);
	assert_true(has_warning(&r, "left glove, y axis: workspace too small"));
	assert_true(has_warning(&r, "right glove, x axis: rest point off centre"));
	assert_true(has_warning(&r, "left index finger never reaches bend_on"));
}

static void
test_apply(void **state)
{
	static struct gp_config cfg;
	struct calib_result r;

	(void)state;
	memset(&cfg, 0, sizeof(cfg));
	memset(&r, 0, sizeof(r));
	r.have_workspace[1] = 1;
	r.workspace[1] = intended[1];
	r.have_fingers[0] = 1;
	r.finger_max[0][2] = 0.7f;
	calib_apply(&r, &cfg);
	assert_float_equal(cfg.workspace[1].max[2], 0.62f, 1e-6);
	assert_float_equal(cfg.workspace[0].max[2], 0.0f, 0);
	assert_float_equal(cfg.finger_max[0][2], 0.7f, 1e-6);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_percentile),
		cmocka_unit_test(test_clean_sweep),
		cmocka_unit_test(test_noise_glitches_and_lost_samples),
		cmocka_unit_test(test_degenerate_finger_refused),
		cmocka_unit_test(test_no_samples),
		cmocka_unit_test(test_warnings),
		cmocka_unit_test(test_apply),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
