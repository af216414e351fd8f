/* SPDX-License-Identifier: MIT */
/* canvas.h - a raster of terminal cells for line drawings, without curses: braille cells
 * (2x4 dots each, U+2800 + dot bits) or one ASCII glyph per cell chosen by line slope.
 * Fixed-size storage, so nothing is allocated per frame. */
#ifndef GP_TUI_CANVAS_H
#define GP_TUI_CANVAS_H

#include <stdint.h>

#define CANVAS_MAX_COLS 320
#define CANVAS_MAX_ROWS 120

enum canvas_mode { CANVAS_BRAILLE, CANVAS_ASCII };

/* What a cell shows, for colour: later strokes override earlier ones in a cell. */
enum canvas_ink { INK_NONE, INK_GROUND, INK_SHADOW, INK_BODY, INK_LEFT, INK_RIGHT,
	INK_MARK, INK_COUNT };

struct canvas {
	int mode;             /* enum canvas_mode */
	int cols, rows;       /* cells in use */
	int dw, dh;           /* dots: braille 2 x 4 per cell, ASCII 1 x 1 */
	uint8_t bits[CANVAS_MAX_ROWS][CANVAS_MAX_COLS];  /* braille dot bits */
	char glyph[CANVAS_MAX_ROWS][CANVAS_MAX_COLS];    /* ASCII glyph, 0 = empty */
	uint8_t ink[CANVAS_MAX_ROWS][CANVAS_MAX_COLS];
	int x0, y0, x1, y1;   /* bounding box of lit cells, empty when x0 > x1 */
};

/* Size the canvas (clamped to the maxima) and clear it. */
void canvas_init(struct canvas *c, int mode, int cols, int rows);
/* Clear only the lit bounding box: cost follows the drawing, not the canvas size. */
void canvas_clear(struct canvas *c);
/* Light one dot (dot coordinates, y down); dots outside the canvas are ignored.
 * ch is the ASCII glyph for that dot (ignored in braille mode). */
void canvas_dot(struct canvas *c, int x, int y, int ink, char ch);
/* A Bresenham line between two dots, inclusive; in ASCII mode the glyph follows the
 * slope ('-', '|', '/', '\\').  Endpoints far outside are clipped, never looped over. */
void canvas_line(struct canvas *c, int x0, int y0, int x1, int y1, int ink);
/* Whether cell (col, row) is lit; *wc gets its character (braille code point or ASCII),
 * *ink its ink. */
int canvas_cell(const struct canvas *c, int col, int row, uint32_t *wc, int *ink);

#endif
