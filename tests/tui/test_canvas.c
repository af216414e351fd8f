/* SPDX-License-Identifier: MIT */
/* test_canvas.c - braille and ASCII rasters, Bresenham lines, clipping, the lit box and
 * the hash (src/tui/canvas.c). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdlib.h>
#include <string.h>
#include <cmocka.h>

#include "tui/canvas_hash.h"
#include "tui/canvas.h"

static struct canvas cv;

static void
test_braille_dots(void **state)
{
	uint32_t wc;
	int ink;

	(void)state;
	canvas_init(&cv, CANVAS_BRAILLE, 10, 5);
	assert_int_equal(cv.dw, 20);
	assert_int_equal(cv.dh, 20);
	canvas_dot(&cv, 0, 0, INK_BODY, 0);   /* dot 1 */
	canvas_dot(&cv, 1, 3, INK_LEFT, 0);   /* dot 8 */
	assert_true(canvas_cell(&cv, 0, 0, &wc, &ink));
	assert_int_equal(wc, 0x2800 + 0x01 + 0x80);
	assert_int_equal(ink, INK_LEFT);      /* the later stroke wins */
	assert_false(canvas_cell(&cv, 1, 0, &wc, &ink));
	assert_int_equal(wc, 0x2800);
}

static void
test_ascii_slopes(void **state)
{
	uint32_t wc;
	int ink;

	(void)state;
	canvas_init(&cv, CANVAS_ASCII, 20, 10);
	canvas_line(&cv, 0, 0, 9, 0, INK_BODY);
	assert_true(canvas_cell(&cv, 5, 0, &wc, &ink));
	assert_int_equal(wc, '-');
	canvas_line(&cv, 12, 0, 12, 9, INK_BODY);
	assert_true(canvas_cell(&cv, 12, 4, &wc, &ink));
	assert_int_equal(wc, '|');
	canvas_line(&cv, 0, 9, 5, 4, INK_BODY);   /* up and right on screen */
	assert_true(canvas_cell(&cv, 2, 7, &wc, &ink));
	assert_int_equal(wc, '/');
	canvas_line(&cv, 14, 1, 18, 5, INK_BODY);
	assert_true(canvas_cell(&cv, 16, 3, &wc, &ink));
	assert_int_equal(wc, '\\');
}

static void
test_bresenham_endpoints_and_count(void **state)
{
	uint32_t wc;
	int ink, lit = 0;

	(void)state;
	canvas_init(&cv, CANVAS_ASCII, 40, 20);
	canvas_line(&cv, 3, 2, 30, 11, INK_BODY);
	assert_true(canvas_cell(&cv, 3, 2, &wc, &ink));
	assert_true(canvas_cell(&cv, 30, 11, &wc, &ink));
	for (int r = 0; r < 20; r++)
		for (int c = 0; c < 40; c++)
			lit += canvas_cell(&cv, c, r, &wc, &ink);
	/* an x-major line lights exactly one cell per column */
	assert_int_equal(lit, 28);
	assert_int_equal(cv.x0, 3);
	assert_int_equal(cv.x1, 30);
	assert_int_equal(cv.y0, 2);
	assert_int_equal(cv.y1, 11);
}

static void
test_clipping_and_huge_coordinates(void **state)
{
	uint32_t wc;
	int ink;

	(void)state;
	canvas_init(&cv, CANVAS_BRAILLE, 8, 4);
	canvas_line(&cv, -1000000, 5, 1000000, 5, INK_BODY);  /* clamped, then clipped */
	assert_true(canvas_cell(&cv, 0, 1, &wc, &ink));
	assert_true(canvas_cell(&cv, 7, 1, &wc, &ink));
	canvas_line(&cv, -50, -50, -10, -10, INK_BODY);       /* wholly outside: nothing */
	assert_int_equal(cv.y0, 1);
	assert_false(canvas_cell(&cv, 8, 0, &wc, &ink));       /* outside the canvas */
	canvas_init(&cv, CANVAS_ASCII, 100000, -3);            /* clamped sizes */
	assert_int_equal(cv.cols, CANVAS_MAX_COLS);
	assert_int_equal(cv.rows, 0);
	canvas_dot(&cv, 0, 0, INK_BODY, 'x');
	assert_true(cv.x0 > cv.x1);
}

static void
test_clear_and_hash(void **state)
{
	uint64_t empty, one, again;
	uint32_t wc;
	int ink;

	(void)state;
	canvas_init(&cv, CANVAS_BRAILLE, 30, 10);
	empty = canvas_hash(&cv, 1);
	canvas_line(&cv, 2, 2, 40, 30, INK_RIGHT);
	one = canvas_hash(&cv, 1);
	assert_true(one != empty);
	canvas_clear(&cv);
	assert_false(canvas_cell(&cv, 1, 1, &wc, &ink));
	assert_true(canvas_hash(&cv, 1) == empty);
	canvas_line(&cv, 2, 2, 40, 30, INK_RIGHT);
	again = canvas_hash(&cv, 1);
	assert_true(again == one);
	canvas_clear(&cv);
	canvas_line(&cv, 2, 2, 40, 30, INK_LEFT);  /* same dots, other ink: other hash */
	assert_true(canvas_hash(&cv, 1) != one);
	canvas_clear(&cv);
	canvas_line(&cv, 3, 2, 41, 30, INK_RIGHT); /* moved one dot */
	assert_true(canvas_hash(&cv, 1) != one);
}

/* canvas_line's fast paths (both ends on the canvas; horizontal lines clipped before the
 * loop) against a plain Bresenham that checks every dot: the same dots, inks, glyphs and
 * lit box, for lines inside, crossing the edges and far outside, in both modes. */
static struct canvas ref;

static void
ref_line(struct canvas *c, int x0, int y0, int x1, int y1, int ink, char ch)
{
	int dx = abs(x1 - x0), dy = -abs(y1 - y0), sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
	int err = dx + dy;

	for (;;) {
		canvas_dot(c, x0, y0, ink, ch);
		if (x0 == x1 && y0 == y1)
			break;
		int e2 = 2 * err;

		if (e2 >= dy)
			err += dy, x0 += sx;
		if (e2 <= dx)
			err += dx, y0 += sy;
	}
}

static char
ref_glyph(int dx, int dy)
{
	int ax = abs(dx), ay = abs(dy);

	if (dx == 0 && dy == 0)
		return 'o';
	if (ay * 2 < ax)
		return '-';
	if (ax * 2 < ay)
		return '|';
	return (dx > 0) == (dy > 0) ? '\\' : '/';
}

static void
test_line_fast_paths_match_plain_bresenham(void **state)
{
	unsigned seed = 12345;

	(void)state;
	for (int mode = 0; mode < 2; mode++) {
		for (int i = 0; i < 1500; i++) {
			int p[4], ink = 1 + i % (INK_COUNT - 1);

			canvas_init(&cv, mode, 23, 9);
			canvas_init(&ref, mode, 23, 9);
			for (int k = 0; k < 4; k++) {
				seed = seed * 1103515245u + 12345u;
				p[k] = (int)((seed >> 16) % 90) - 30;  /* -30..59: in and out */
			}
			if (i % 5 == 0)
				p[3] = p[1];                         /* horizontal */
			if (i % 7 == 0)
				p[2] = p[0];                         /* vertical */
			canvas_line(&cv, p[0], p[1], p[2], p[3], ink);
			ref_line(&ref, p[0], p[1], p[2], p[3], ink, ref_glyph(p[2] - p[0], p[3] - p[1]));
			assert_memory_equal(cv.bits, ref.bits, sizeof cv.bits);
			assert_memory_equal(cv.glyph, ref.glyph, sizeof cv.glyph);
			assert_memory_equal(cv.ink, ref.ink, sizeof cv.ink);
			assert_int_equal(cv.x0, ref.x0);
			assert_int_equal(cv.y0, ref.y0);
			assert_int_equal(cv.x1, ref.x1);
			assert_int_equal(cv.y1, ref.y1);
		}
	}
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_braille_dots),
		cmocka_unit_test(test_ascii_slopes),
		cmocka_unit_test(test_bresenham_endpoints_and_count),
		cmocka_unit_test(test_clipping_and_huge_coordinates),
		cmocka_unit_test(test_clear_and_hash),
		cmocka_unit_test(test_line_fast_paths_match_plain_bresenham),
	};

	return cmocka_run_group_tests_name("canvas", tests, NULL, NULL);
}
