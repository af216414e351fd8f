/* SPDX-License-Identifier: MIT */
/* canvas.c - braille and ASCII rasters with Bresenham lines (see canvas.h).
 * Braille dot numbering (Unicode): left column dots 1,2,3,7 = bits 0,1,2,6; right column
 * dots 4,5,6,8 = bits 3,4,5,7, top to bottom. */
#include <stdlib.h>
#include <string.h>

#include "tui/canvas.h"

/* A coordinate bound for line endpoints: projection of a point behind the camera or a huge
 * scale could give absurd values, and Bresenham would then loop for a long time. */
#define CANVAS_COORD_MAX 4096

static const uint8_t braille_bit[4][2] = {
	{ 0x01, 0x08 }, { 0x02, 0x10 }, { 0x04, 0x20 }, { 0x40, 0x80 }
};

void
canvas_init(struct canvas *c, int mode, int cols, int rows)
{
	if (cols < 0)
		cols = 0;
	if (rows < 0)
		rows = 0;
	c->mode = mode;
	c->cols = cols > CANVAS_MAX_COLS ? CANVAS_MAX_COLS : cols;
	c->rows = rows > CANVAS_MAX_ROWS ? CANVAS_MAX_ROWS : rows;
	c->dw = c->cols * (mode == CANVAS_BRAILLE ? 2 : 1);
	c->dh = c->rows * (mode == CANVAS_BRAILLE ? 4 : 1);
	memset(c->bits, 0, sizeof c->bits);
	memset(c->glyph, 0, sizeof c->glyph);
	memset(c->ink, 0, sizeof c->ink);
	c->x0 = c->y0 = 0;
	c->x1 = c->y1 = -1;
}

void
canvas_clear(struct canvas *c)
{
	for (int r = c->y0; r <= c->y1; r++) {
		size_t n = (size_t)(c->x1 - c->x0 + 1);

		memset(&c->bits[r][c->x0], 0, n);
		memset(&c->glyph[r][c->x0], 0, n);
		memset(&c->ink[r][c->x0], 0, n);
	}
	c->x0 = c->y0 = 0;
	c->x1 = c->y1 = -1;
}

static void
grow_box(struct canvas *c, int col, int row)
{
	if (c->x0 > c->x1) {
		c->x0 = c->x1 = col;
		c->y0 = c->y1 = row;
		return;
	}
	if (col < c->x0)
		c->x0 = col;
	if (col > c->x1)
		c->x1 = col;
	if (row < c->y0)
		c->y0 = row;
	if (row > c->y1)
		c->y1 = row;
}

void
canvas_dot(struct canvas *c, int x, int y, int ink, char ch)
{
	int col, row;

	if (x < 0 || y < 0 || x >= c->dw || y >= c->dh)
		return;
	if (c->mode == CANVAS_BRAILLE) {
		col = x / 2;
		row = y / 4;
		c->bits[row][col] |= braille_bit[y % 4][x % 2];
	} else {
		col = x;
		row = y;
		c->glyph[row][col] = ch;
	}
	c->ink[row][col] = (uint8_t)ink;
	grow_box(c, col, row);
}

static char
slope_glyph(int dx, int dy)
{
	int ax = abs(dx), ay = abs(dy);

	/* A cell is about twice as tall as wide, so "steep" starts at half the usual slope. */
	if (ay * 2 < ax)
		return '-';
	if (ax * 2 < ay)
		return '|';
	return (dx > 0) == (dy > 0) ? '\\' : '/';
}

static int
clampi(int v)
{
	return v < -CANVAS_COORD_MAX ? -CANVAS_COORD_MAX :
	    v > CANVAS_COORD_MAX ? CANVAS_COORD_MAX : v;
}

/* Plot one dot of a line without touching the lit box (the line updates it once). */
static inline int
plot(struct canvas *c, int x, int y, int ink, char ch)
{
	int col, row;

	if ((unsigned)x >= (unsigned)c->dw || (unsigned)y >= (unsigned)c->dh)
		return 0;
	if (c->mode == CANVAS_BRAILLE) {
		col = x >> 1, row = y >> 2;
		c->bits[row][col] |= braille_bit[y & 3][x & 1];
	} else {
		col = x, row = y;
		c->glyph[row][col] = ch;
	}
	c->ink[row][col] = (uint8_t)ink;
	return 1;
}

/* A line with both ends on the canvas: every dot Bresenham visits is on it (the canvas is
 * convex), so no dot needs a bounds check, and the lit box is the ends' box.  One loop per
 * mode: a store through a byte pointer could alias c->mode, which the compiler would
 * otherwise reload at every dot. */
static void
line_inside(struct canvas *c, int x0, int y0, int x1, int y1, int ink, char ch)
{
	int dx = abs(x1 - x0), dy = -abs(y1 - y0), sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
	int err = dx + dy;
	uint8_t in = (uint8_t)ink, (*inks)[CANVAS_MAX_COLS] = c->ink;

	if (c->mode == CANVAS_BRAILLE) {
		uint8_t (*bits)[CANVAS_MAX_COLS] = c->bits;

		for (;;) {
			bits[y0 >> 2][x0 >> 1] |= braille_bit[y0 & 3][x0 & 1];
			inks[y0 >> 2][x0 >> 1] = in;
			if (x0 == x1 && y0 == y1)
				return;
			int e2 = 2 * err;

			if (e2 >= dy)
				err += dy, x0 += sx;
			if (e2 <= dx)
				err += dx, y0 += sy;
		}
	}
	for (;;) {
		c->glyph[y0][x0] = ch;
		inks[y0][x0] = in;
		if (x0 == x1 && y0 == y1)
			return;
		int e2 = 2 * err;

		if (e2 >= dy)
			err += dy, x0 += sx;
		if (e2 <= dx)
			err += dx, y0 += sy;
	}
}

/* A horizontal line visits every x between its ends (Bresenham with dy = 0), so only the
 * part over the canvas is drawn: the ground grid seen level runs far past both edges. */
static int
line_row(struct canvas *c, int xa, int xb, int y, int ink, char ch)
{
	int lo = xa < xb ? xa : xb, hi = xa < xb ? xb : xa;

	if (y < 0 || y >= c->dh || hi < 0 || lo >= c->dw)
		return 0;
	lo = lo < 0 ? 0 : lo;
	hi = hi >= c->dw ? c->dw - 1 : hi;
	if (c->mode == CANVAS_BRAILLE) {
		uint8_t *bits = c->bits[y >> 2], *inks = c->ink[y >> 2];
		const uint8_t *bit = braille_bit[y & 3];

		for (int x = lo; x <= hi; x++) {
			bits[x >> 1] |= bit[x & 1];
			inks[x >> 1] = (uint8_t)ink;
		}
		grow_box(c, lo >> 1, y >> 2);
		grow_box(c, hi >> 1, y >> 2);
	} else {
		memset(&c->glyph[y][lo], ch, (size_t)(hi - lo + 1));
		memset(&c->ink[y][lo], ink, (size_t)(hi - lo + 1));
		grow_box(c, lo, y);
		grow_box(c, hi, y);
	}
	return 1;
}

static int
inside(const struct canvas *c, int x, int y)
{
	return (unsigned)x < (unsigned)c->dw && (unsigned)y < (unsigned)c->dh;
}

void
canvas_line(struct canvas *c, int x0, int y0, int x1, int y1, int ink)
{
	int dx, dy, sx, sy, err, lit = 0;
	int bx0 = 1 << 30, by0 = 1 << 30, bx1 = -1, by1 = -1;
	char ch;

	x0 = clampi(x0), y0 = clampi(y0), x1 = clampi(x1), y1 = clampi(y1);
	ch = (x0 == x1 && y0 == y1) ? 'o' : slope_glyph(x1 - x0, y1 - y0);
	if (y0 == y1) {
		line_row(c, x0, x1, y0, ink, ch);
		return;
	}
	if (inside(c, x0, y0) && inside(c, x1, y1)) {
		int sh = c->mode == CANVAS_BRAILLE;

		line_inside(c, x0, y0, x1, y1, ink, ch);
		grow_box(c, (x0 < x1 ? x0 : x1) >> sh, (y0 < y1 ? y0 : y1) >> (2 * sh));
		grow_box(c, (x0 > x1 ? x0 : x1) >> sh, (y0 > y1 ? y0 : y1) >> (2 * sh));
		return;
	}
	dx = abs(x1 - x0);
	dy = -abs(y1 - y0);
	sx = x0 < x1 ? 1 : -1;
	sy = y0 < y1 ? 1 : -1;
	err = dx + dy;
	for (;;) {
		if (plot(c, x0, y0, ink, ch)) {
			lit = 1;
			bx0 = x0 < bx0 ? x0 : bx0, bx1 = x0 > bx1 ? x0 : bx1;
			by0 = y0 < by0 ? y0 : by0, by1 = y0 > by1 ? y0 : by1;
		}
		if (x0 == x1 && y0 == y1)
			break;
		int e2 = 2 * err;

		if (e2 >= dy) {
			err += dy;
			x0 += sx;
		}
		if (e2 <= dx) {
			err += dx;
			y0 += sy;
		}
	}
	if (!lit)
		return;
	if (c->mode == CANVAS_BRAILLE)
		bx0 >>= 1, bx1 >>= 1, by0 >>= 2, by1 >>= 2;
	grow_box(c, bx0, by0);
	grow_box(c, bx1, by1);
}

int
canvas_cell(const struct canvas *c, int col, int row, uint32_t *wc, int *ink)
{
	if (col < 0 || row < 0 || col >= c->cols || row >= c->rows)
		return 0;
	*ink = c->ink[row][col];
	if (c->mode == CANVAS_BRAILLE) {
		*wc = 0x2800u + c->bits[row][col];
		return c->bits[row][col] != 0;
	}
	*wc = (unsigned char)c->glyph[row][col];
	return c->glyph[row][col] != 0;
}
