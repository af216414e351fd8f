/* SPDX-License-Identifier: MIT */
/* test_p5_solve.c - P5 pose (src/input/p5_solve.c, through src/input/p5_pipe.c): the
 * worked triangulation numbers of docs/p5-protocol.md §3.1, and the simulator of p5_sim.h
 * (written from the sensor geometry) that projects a known hand pose to the three angles
 * per LED, quantises them to 10 bits (with wrap), encodes report 1; the solved pose must
 * match. */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "core/step/map.h"
#include "input/p5_pipe.h"

#include "input/p5_sim.h"

static void
pipe_setup(struct p5_pipe *p)
{
	struct p5_options o;
	uint8_t b[64];
	size_t n;

	p5_options_default(&o, NULL);
	o.pipe.pos.mincutoff = o.pipe.ori.mincutoff = o.pipe.bend.mincutoff = 0; /* raw */
	p5_pipe_init(p, &o.pipe);
	assert_int_equal(p5_hex_parse(f12_hex, strlen(f12_hex), b, sizeof(b), &n, NULL), GP_OK);
	assert_int_equal(p5_pipe_feature(p, b, n, NULL), GP_OK);
	assert_int_equal(p5_hex_parse("06ededb31d4f", 12, b, sizeof(b), &n, NULL), GP_OK);
	assert_int_equal(p5_pipe_feature(p, b, n, NULL), GP_OK);
}

/* Quantisation bound: one count moves tan by about 1/512, and depth goes as
 * dz = z^2 / d dtan, so rounding (half a count per head) errs by at most ~z^2/(d 512)
 * in depth and far less sideways.  The fit averages LEDs, so this bounds its origin
 * error too; rotation errs by about that over the shortest LED baseline (~4 cm). */
static double
pos_tol(const struct sim *s)
{
	double z = s->t[2];

	return 1.5 * z * z / (s->sep * 512) + 0.001;
}

static double
ori_tol(const struct sim *s)
{
	return 2.0 * atan(pos_tol(s) / 0.04);
}

static void
check_pose(const struct sim *s, const struct p5_sample *o, int want_ori)
{
	double tu[3] = { s->t[0], s->t[1], -s->t[2] };  /* user frame: z forward */

	assert_true(o->pose.have_pos);
	for (int a = 0; a < 3; a++) {
		if (fabs(o->pos_raw[a] - tu[a]) > pos_tol(s))
			print_message("axis %d: got %f want %f tol %f\n", a, o->pos_raw[a], tu[a],
			    pos_tol(s));
		assert_true(fabs(o->pos_raw[a] - tu[a]) <= pos_tol(s));
	}
	if (!want_ori)
		return;
	{
		/* the rotation between truth and solution, both in the user frame: compare the
		 * tower-frame quaternion with the simulator's matrix by rotating unit axes */
		double worst = 0;

		for (int ax = 0; ax < 3; ax++) {
			vec3 e = { 0, 0, 0 }, r;
			double dot = 0;

			e[ax] = 1;
			glm_quat_rotatev((float *)o->pose.q_t, e, r);
			for (int i = 0; i < 3; i++)
				dot += r[i] * s->rot[i][ax];
			worst = fmax(worst, acos(fmin(1.0, dot)));
		}
		if (worst > ori_tol(s))
			print_message("orientation off by %f deg (tol %f)\n", worst / DEG,
			    ori_tol(s) / DEG);
		assert_true(worst <= ori_tol(s));
	}
}

static void
test_worked_numbers(void **state)
{
	struct p5_calib c;
	struct p5_feature6 f6 = { { -19, -19, -77, 29 }, 79 };
	struct sim s;
	vec3 p;
	double raw[3], q[3] = { 0.0, 0.0, 0.0 };

	(void)state;
	p5_calib_default(&c);
	assert_int_equal(p5_triangulate(&c, 0, 0, 0, p), GP_OK);
	assert_float_equal(p[2], 0.4163, 1e-4);
	assert_float_equal(p[1], 0.02693, 1e-5);
	assert_float_equal(p[0], 0, 1e-7);
	assert_int_equal(p5_triangulate(&c, -100, 100, 50, p), GP_OK);
	assert_float_equal(p[2], 0.2186, 1e-4);
	assert_float_equal(p[1], 0.01618, 1e-5);
	/* x follows the exact horizontal model: -(50/512) z cos(a2) / cos(e2) */
	assert_float_equal(p[0], -0.02245, 1e-4);
	p5_calib_apply_f6(&c, &f6, P5_HEADS_LOWER_FIRST);
	assert_float_equal(c.sep, 0.20066, 1e-6);
	assert_int_equal(p5_triangulate(&c, 0, 0, 0, p), GP_OK);
	assert_float_equal(p[2], 0.3901, 1e-4);
	assert_float_equal(p[1], 0.01452, 1e-5);
	/* the simulator's projection of that point gives back raw zeros (v2, v1) */
	sim_init(&s, 1);
	q[0] = p[0];
	q[1] = p[1];
	q[2] = p[2];
	sim_project(&s, q, raw);
	assert_float_equal(raw[0], 0, 1e-2);
	assert_float_equal(raw[1], 0, 1e-2);
	/* rays that do not meet in front of the tower */
	assert_int_equal(p5_triangulate(&c, 511, -512, 0, p), GP_ERANGE);
}

static void
test_round_trip_poses(void **state)
{
	static const struct { double ypr[3], t[3]; int leds[4]; } cases[] = {
		{ { 0, 0, 0 }, { 0, 0, 0.6 }, { 0, 3, 4, 5 } },
		{ { 30, -20, 15 }, { 0.1, -0.05, 0.7 }, { 3, 0, 6, 4 } },
		{ { -40, 10, -25 }, { -0.15, 0.1, 0.45 }, { 1, 2, 7, 5 } },
		{ { 160, 5, 0 }, { 0.05, 0.2, 0.9 }, { 5, 7, 0, -1 } },
		{ { 0, 60, 90 }, { 0.0, -0.2, 0.55 }, { 6, 1, 3, 2 } },
	};
	struct p5_pipe p;
	struct p5_sample o;
	uint8_t b[24];

	(void)state;
	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		struct sim s;

		sim_init(&s, 1);
		sim_pose(&s, cases[i].ypr[0] * DEG, cases[i].ypr[1] * DEG, cases[i].ypr[2] * DEG,
		    cases[i].t[0], cases[i].t[1], cases[i].t[2]);
		pipe_setup(&p);
		sim_report(&s, cases[i].leds, NULL, b);
		assert_int_equal(p5_pipe_report(&p, 1.0, GLOVE_R, b, 24, &o, NULL), GP_OK);
		assert_int_equal(o.s.flags, GLOVE_TRACKED);
		assert_int_equal(o.pose.nused, o.pose.nseen);
		check_pose(&s, &o, 1);
		/* fingers come through remapped (thumb = the report's fifth) */
		assert_float_equal(o.s.bend[0], 43 / 63.0, 1e-6);
		assert_float_equal(o.s.bend[1], 3 / 63.0, 1e-6);
	}
}

static void
test_position_only(void **state)
{
	static const int full[4] = { 0, 3, 4, 5 }, two[4] = { 4, -1, 0, -1 };
	static const int one[4] = { -1, -1, -1, 3 }, none[4] = { -1, -1, -1, -1 };
	struct p5_pipe p;
	struct p5_sample o;
	struct sim s;
	uint8_t b[24];
	float held[3];

	(void)state;
	sim_init(&s, 1);
	sim_pose(&s, 20 * DEG, 10 * DEG, -5 * DEG, 0.05, 0.0, 0.6);
	pipe_setup(&p);
	sim_report(&s, full, NULL, b);
	assert_int_equal(p5_pipe_report(&p, 1.0, GLOVE_L, b, 24, &o, NULL), GP_OK);
	check_pose(&s, &o, 1);
	/* the hand moves without turning; only 2, then 1 LED are seen */
	sim_pose(&s, 20 * DEG, 10 * DEG, -5 * DEG, -0.05, 0.05, 0.65);
	sim_report(&s, two, NULL, b);
	assert_int_equal(p5_pipe_report(&p, 1.03, GLOVE_L, b, 24, &o, NULL), GP_OK);
	assert_int_equal(o.s.flags, GLOVE_ORI_LOST);
	assert_false(o.pose.have_ori);
	check_pose(&s, &o, 0);
	sim_report(&s, one, NULL, b);
	assert_int_equal(p5_pipe_report(&p, 1.06, GLOVE_L, b, 24, &o, NULL), GP_OK);
	assert_int_equal(o.s.flags, GLOVE_ORI_LOST);
	check_pose(&s, &o, 0);
	memcpy(held, o.s.pos, sizeof(held));
	/* nothing seen: the last position is held and flagged */
	sim_report(&s, none, NULL, b);
	assert_int_equal(p5_pipe_report(&p, 1.09, GLOVE_L, b, 24, &o, NULL), GP_OK);
	assert_int_equal(o.s.flags, GLOVE_POS_LOST | GLOVE_ORI_LOST);
	assert_memory_equal(held, o.s.pos, sizeof(held));
	assert_int_equal(o.s.side, GLOVE_L);
}

static void
test_outlier_rejected(void **state)
{
	static const int leds[4] = { 0, 3, 4, 5 };
	struct p5_pipe p;
	struct p5_sample o;
	struct sim s;
	uint8_t b[24];

	(void)state;
	for (int bad = 0; bad < 4; bad++) {
		int extra[4][3] = { { 0 } };

		sim_init(&s, 1);
		sim_pose(&s, -15 * DEG, 5 * DEG, 10 * DEG, 0.0, 0.05, 0.6);
		/* a reflection: 40 counts on each head, opposite ways, move that LED about
		 * 15 cm in depth */
		extra[bad][0] = -40;
		extra[bad][1] = 40;
		pipe_setup(&p);
		sim_report(&s, leds, (const int (*)[3])extra, b);
		assert_int_equal(p5_pipe_report(&p, 1.0, GLOVE_R, b, 24, &o, NULL), GP_OK);
		assert_int_equal(o.pose.nseen, 4);
		assert_int_equal(o.pose.nused, 3);
		assert_false(o.pose.led_ok[bad]);
		check_pose(&s, &o, 1);
	}
}

static void
test_overflow_unwrap(void **state)
{
	static const int leds[4] = { 0, 3, 4, 5 };
	struct p5_pipe p;
	struct p5_sample o;
	struct sim s;
	uint8_t b[24];
	int wrapped = 0, fixed = 0;

	(void)state;
	/* the hand sweeps far to one side: horizontal values pass 511 and wrap */
	pipe_setup(&p);
	for (int k = 0; k <= 30; k++) {
		double x = 0.38 + 0.01 * k, p3[3], raw[3];

		sim_init(&s, 1);
		sim_pose(&s, 0, 0, 0, -x, 0.0, 0.45);
		sim_led(&s, 0, p3);
		sim_project(&s, p3, raw);
		wrapped |= raw[2] > 511.5;
		sim_report(&s, leds, NULL, b);
		assert_int_equal(p5_pipe_report(&p, 1.0 + 0.025 * k, GLOVE_R, b, 24, &o, NULL),
		    GP_OK);
		check_pose(&s, &o, o.pose.have_ori);
		for (int i = 0; i < 4; i++)
			fixed += o.pose.led_ok[i] && o.unwrapped[i][2] > 511;
	}
	assert_true(wrapped);
	assert_true(fixed >= 10);
}

static void
test_ypr_convention(void **state)
{
	static const float cases[][3] = { { 0.3f, -0.2f, 0.5f }, { -2.5f, 1.2f, -0.1f },
		{ 1.0f, 0.0f, 3.0f } };

	(void)state;
	for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
		struct sim s;
		versor q;
		float ypr[3];

		map_quat_from_ypr(cases[i], q);
		sim_pose(&s, cases[i][0], cases[i][1], cases[i][2], 0, 0, 0);
		/* the quaternion is the matrix Ry Rx Rz, column by column */
		for (int ax = 0; ax < 3; ax++) {
			vec3 e = { 0, 0, 0 }, r;

			e[ax] = 1;
			glm_quat_rotatev(q, e, r);
			for (int k = 0; k < 3; k++)
				assert_float_equal(r[k], s.rot[k][ax], 1e-5);
		}
		p5_ypr_from_quat(q, ypr);
		for (int k = 0; k < 3; k++)
			assert_float_equal(ypr[k], cases[i][k], 1e-4);
	}
}

static void
test_fit_degenerate(void **state)
{
	vec3 m[3] = { { 0, 0, 0 }, { 0.05f, 0, 0 }, { 0.1f, 0, 0 } };
	vec3 p[3] = { { 0, 0, 0.5f }, { 0.05f, 0, 0.5f }, { 0.1f, 0, 0.5f } };
	versor q;
	vec3 t;
	float rms;

	(void)state;
	assert_int_equal(p5_fit_rigid(m, p, 3, q, t, &rms), GP_ERANGE);
	assert_int_equal(p5_fit_rigid(m, p, 2, q, t, &rms), GP_ERANGE);
	m[2][1] = 0.05f;
	p[2][1] = 0.05f;
	assert_int_equal(p5_fit_rigid(m, p, 3, q, t, &rms), GP_OK);
	assert_float_equal(rms, 0, 1e-5);
	assert_float_equal(t[2], 0.5f, 1e-5);
	assert_float_equal(q[3], 1, 1e-5);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_worked_numbers),
		cmocka_unit_test(test_round_trip_poses),
		cmocka_unit_test(test_position_only),
		cmocka_unit_test(test_outlier_rejected),
		cmocka_unit_test(test_overflow_unwrap),
		cmocka_unit_test(test_ypr_convention),
		cmocka_unit_test(test_fit_degenerate),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
