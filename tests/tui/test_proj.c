/* SPDX-License-Identifier: MIT */
/* test_proj.c - views, orbit and fitting (src/tui/proj.c), and the figure's node
 * classification and drawing (src/tui/figure.c). */
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "tui/canvas_hash.h"
#include "core/model/skel.h"
#include "tui/figure.h"
#include "tui/proj.h"

static const float origin[3] = { 0, 0, 0 };

static void
px(const struct proj *p, float x, float y, float z, int *sx, int *sy)
{
	const float w[3] = { x, y, z };

	proj_point(p, w, sx, sy);
}

static void
test_back_and_front(void **state)
{
	struct proj p;
	int x0, y0, x1, y1;

	(void)state;
	proj_setup(&p, VIEW_BACK, 0, 0, 100, 100, 1.0f, origin, 2.0f);
	px(&p, 0, 0, 0, &x0, &y0);
	px(&p, 0.5f, 1.0f, 0, &x1, &y1);
	assert_int_equal(x0, 50);           /* focus centred */
	assert_true(x1 > x0);                /* from behind, the character's right is right */
	assert_true(y1 < y0);                /* up is up (dots grow down) */
	assert_int_equal(y0 - y1, 50);       /* 2 m fit 100 dots: 1 m = 50 dots */
	px(&p, 0, 0, 1.0f, &x1, &y1);
	assert_int_equal(x1, x0);            /* depth does not move a point in the back view */
	proj_setup(&p, VIEW_FRONT, 0, 0, 100, 100, 1.0f, origin, 2.0f);
	px(&p, 0.5f, 0, 0, &x1, &y1);
	assert_true(x1 < 50);                /* mirrored from the front */
}

static void
test_side_top_and_orbit(void **state)
{
	struct proj p, q;
	int x0, y0, x1, y1;

	(void)state;
	proj_setup(&p, VIEW_SIDE, 0, 0, 100, 100, 1.0f, origin, 2.0f);
	px(&p, 0, 0, 0, &x0, &y0);
	px(&p, 0, 0, 0.5f, &x1, &y1);
	assert_true(x1 > x0);                /* facing screen right */
	proj_setup(&p, VIEW_TOP, 0, 0, 100, 100, 1.0f, origin, 2.0f);
	px(&p, 0, 0, 0, &x0, &y0);
	px(&p, 0, 0, 0.5f, &x1, &y1);
	assert_true(y1 < y0);                /* forward points up */
	px(&p, 0, 1.0f, 0, &x1, &y1);
	assert_int_equal(x1, x0);            /* height is depth from above */
	assert_int_equal(y1, y0);
	/* orbiting the back view by -90 degrees of yaw is the side view */
	proj_setup(&q, VIEW_BACK, -1.5707963f, 0, 100, 100, 1.0f, origin, 2.0f);
	proj_setup(&p, VIEW_SIDE, 0, 0, 100, 100, 1.0f, origin, 2.0f);
	px(&p, 0.3f, 1.2f, -0.4f, &x0, &y0);
	px(&q, 0.3f, 1.2f, -0.4f, &x1, &y1);
	assert_int_equal(x0, x1);
	assert_int_equal(y0, y1);
	/* pitch is clamped at straight down */
	proj_setup(&p, VIEW_TOP, 0, 3.0f, 100, 100, 1.0f, origin, 2.0f);
	assert_true(fabsf(p.pitch - 1.5707963f) < 1e-5f);
}

static void
test_aspect_and_degenerate(void **state)
{
	struct proj p;
	int x0, y0, x1, y1;
	const float nan3[3] = { NAN, 0, 0 };

	(void)state;
	proj_setup(&p, VIEW_BACK, 0, 0, 200, 40, 2.0f, origin, 2.0f);  /* ASCII cells */
	px(&p, 0, 0, 0, &x0, &y0);
	px(&p, 1.0f, 1.0f, 0, &x1, &y1);
	assert_int_equal(x1 - x0, 2 * (y0 - y1));  /* tall cells: twice the dots across */
	proj_setup(&p, VIEW_BACK, 0, 0, 0, 0, 1.0f, origin, 2.0f);
	px(&p, 1, 1, 1, &x0, &y0);
	assert_int_equal(x0, 0);
	proj_setup(&p, VIEW_BACK, 0, 0, 100, 100, 1.0f, origin, 2.0f);
	proj_point(&p, nan3, &x0, &y0);             /* NaN lands off the canvas */
	assert_true(x0 < -1000);
	assert_string_equal(proj_view_name(VIEW_TOP), "top");
	assert_string_equal(proj_view_name(99), "?");
}

/* A tiny skeleton: Hips -> Spine -> Head -> Head_End, Hips -> LeftUpLeg, Spine ->
 * RightHand -> RightHandIndex1. */
static void
test_figure(void **state)
{
	static struct canvas cv;
	static const char *const names[] = { "Hips", "Spine", "Head", "Head_End", "LeftUpLeg",
		"RightHand", "RightHandIndex1" };
	static const int parents[] = { -1, 0, 1, 2, 0, 1, 5 };
	struct skel s;
	struct figure f;
	struct proj p;
	vec3 w[7];
	uint64_t with, without;

	(void)state;
	assert_int_equal(skel_alloc(&s, 7), 0);
	for (int i = 0; i < 7; i++) {
		strcpy(s.name[i], names[i]);
		s.parent[i] = parents[i];
	}
	s.is_end[3] = 1;
	figure_prepare(&f, &s);
	assert_int_equal(f.head, 2);
	assert_int_equal(f.head_tip, 3);
	assert_int_equal(f.ink[4], INK_LEFT);
	assert_int_equal(f.ink[5], INK_RIGHT);
	assert_int_equal(f.ink[1], INK_BODY);
	assert_false(f.finger[5]);
	assert_true(f.finger[6]);
	const float pos[7][3] = { { 0, 1, 0 }, { 0, 1.3f, 0 }, { 0, 1.5f, 0 }, { 0, 1.7f, 0 },
		{ -0.1f, 0.5f, 0 }, { 0.4f, 1.3f, 0 }, { 0.5f, 1.3f, 0 } };
	memcpy(w, pos, sizeof w);
	canvas_init(&cv, CANVAS_BRAILLE, 40, 20);
	proj_setup(&p, VIEW_BACK, 0, 0, cv.dw, cv.dh, 1.0f, origin, 2.0f);
	figure_draw(&cv, &p, &f, (const vec3 *)w, 1, origin);
	with = canvas_hash(&cv, 7);
	assert_true(cv.x0 <= cv.x1);
	canvas_clear(&cv);
	figure_draw(&cv, &p, &f, (const vec3 *)w, 0, origin);
	without = canvas_hash(&cv, 7);
	assert_true(with != without);        /* the finger bone is drawn only when asked */
	skel_free(&s);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_back_and_front),
		cmocka_unit_test(test_side_top_and_orbit),
		cmocka_unit_test(test_aspect_and_degenerate),
		cmocka_unit_test(test_figure),
	};

	return cmocka_run_group_tests_name("proj", tests, NULL, NULL);
}
