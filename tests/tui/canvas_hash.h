/* SPDX-License-Identifier: MIT */
/* canvas_hash.h - for the TUI tests: 64-bit FNV-1a (core/model/bake.h's bake_hash) over a
 * canvas's lit cells, position, dots, glyph and ink, so that equal hashes mean (with
 * overwhelming probability) an equal picture.  The program itself never compares
 * canvases this way: the painter compares this frame's runs with the last paint's
 * (tui/compose.c). */
#ifndef GP_TEST_CANVAS_HASH_H
#define GP_TEST_CANVAS_HASH_H

#include <stdint.h>

#include "core/model/bake.h"
#include "tui/canvas.h"

static inline uint64_t
canvas_hash(const struct canvas *c, uint64_t h)
{
	for (int r = c->y0; r <= c->y1; r++) {
		for (int k = c->x0; k <= c->x1; k++) {
			uint32_t v = (uint32_t)c->bits[r][k] |
			    (uint32_t)(unsigned char)c->glyph[r][k] << 8 | (uint32_t)c->ink[r][k] << 16;

			if (v != 0) {
				long at = r * CANVAS_MAX_COLS + k, lv = (long)v;

				h = bake_hash(h, &at, sizeof at);
				h = bake_hash(h, &lv, sizeof lv);
			}
		}
	}
	return h;
}

#endif
