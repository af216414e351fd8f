/* SPDX-License-Identifier: MIT */
/* p5_decode.h - P5 glove reports as bytes -> structs (docs/p5-protocol.md §1-2): input report 1,
 * feature reports 6, 9 and 12, hex text, and the tangent-overflow unwrap.  Pure: no I/O. */
#ifndef GP_P5_DECODE_H
#define GP_P5_DECODE_H

#include <stddef.h>
#include <stdint.h>

#include "core/base/err.h"

#define P5_REPORT_LEN 24    /* input report 1, including the ID byte */
#define P5_F12_LEN 62       /* feature 12: glove type + 10 LEDs */
#define P5_F6_LEN 6
#define P5_F9_LEN 3
#define P5_MAX_REPORT 64    /* the longest report we accept (feature 12 is 62) */
#define P5_SLOTS 4
#define P5_LEDS 8           /* LEDs the glove reports (feature 12 lists 10; 8 and 9 are 0) */
#define P5_F12_LEDS 10
#define P5_RAW_MAX 511

enum p5_report_id { P5_ID_INPUT = 1, P5_ID_F6 = 6, P5_ID_F9 = 9, P5_ID_F12 = 12 };

/* One LED slot: which LED and its three raw signed 10-bit values (-512..511), in report
 * order: v2 (upper head vertical), v1 (lower head vertical), h (horizontal). */
struct p5_slot {
	int led;      /* 0..7, or -1 for an empty slot (LED number field >= 8) */
	int led_raw;  /* the 4-bit field as sent */
	int v2, v1, h;
};

struct p5_report1 {
	int finger[5];      /* raw 0..63, remapped to thumb, index, middle, ring, pinky */
	unsigned buttons;   /* bit 0 A, 1 B, 2 C, 3 the unknown fourth bit */
	struct p5_slot slot[P5_SLOTS];  /* brightest first */
};

struct p5_feature12 {
	int glove_type;                 /* byte 1; 0 = right-hand unit (Kenner), 1 = left */
	int led_raw[P5_F12_LEDS][3];    /* big-endian s16, 0.01 in, before any negation */
};

struct p5_feature6 {
	int corr_raw[4];     /* signed bytes 1..4, 1/32 degree each */
	int separation_raw;  /* byte 5, unsigned, 0.1 in */
};

struct p5_feature9 { int major, minor; };

/* Any decodable report, tagged by its ID. */
struct p5_report {
	int id;
	union {
		struct p5_report1 in;
		struct p5_feature12 f12;
		struct p5_feature6 f6;
		struct p5_feature9 f9;
	} u;
};

/* Each decoder checks the ID and the exact length (n includes the ID byte).  Returns 0, or
 * GP_EPARSE with a message in err (which may be NULL) naming what was wrong. */
int p5_decode_report1(const uint8_t *b, size_t n, struct p5_report1 *out, struct gp_error *err);
int p5_decode_feature12(const uint8_t *b, size_t n, struct p5_feature12 *out,
    struct gp_error *err);
int p5_decode_feature6(const uint8_t *b, size_t n, struct p5_feature6 *out,
    struct gp_error *err);
int p5_decode_feature9(const uint8_t *b, size_t n, struct p5_feature9 *out,
    struct gp_error *err);

/* Dispatch on b[0]: 1 (24 bytes), 6, 9, 12.  An unknown ID or a wrong length is GP_EPARSE. */
int p5_decode(const uint8_t *b, size_t n, struct p5_report *out, struct gp_error *err);

/* Parse hex text into bytes.  Pairs of hex digits; spaces, tabs, ':' and '-' may separate
 * bytes (not split a byte).  Returns 0 and the count in *n, or GP_EPARSE (err->col =
 * 1-based column of the bad character) or GP_ELIMIT when more than cap bytes. */
int p5_hex_parse(const char *s, size_t len, uint8_t *out, size_t cap, size_t *n,
    struct gp_error *err);

/* Lower-case hex of b, no separators, NUL-terminated; out needs 2n+1 bytes. */
void p5_hex_format(const uint8_t *b, size_t n, char *out);

/* Kenner's tangent-overflow fix: the sensors reach about +-615, which wraps in 10 bits.
 * prev is the previous unwrapped value of the same LED axis; returns the unwrapped value. */
int p5_unwrap(int prev, int now);

#endif
