/* SPDX-License-Identifier: MIT */
/* p5_decode.c - P5 report decoding: the MSB-first bit stream of input report 1 and the
 * fixed layouts of feature reports 6, 9 and 12 (docs/p5-protocol.md §1-2). */
#include "input/p5_decode.h"

#include <string.h>

/* Report 1 is a big-endian bit stream: bit 0 is the MSB of byte 0.  Fields never cross
 * the end of the 24 bytes, so no bounds check is needed beyond the length check. */
static unsigned
bits_get(const uint8_t *b, unsigned pos, unsigned width)
{
	unsigned v = 0;

	for (unsigned i = 0; i < width; i++) {
		unsigned bit = pos + i;

		v = (v << 1) | ((b[bit >> 3] >> (7 - (bit & 7))) & 1u);
	}
	return v;
}

/* Two's complement of a width-bit field. */
static int
bits_signed(unsigned v, unsigned width)
{
	unsigned sign = 1u << (width - 1);

	return (int)(v ^ sign) - (int)sign;
}

static int
check_report(const uint8_t *b, size_t n, int id, size_t want, const char *what,
    struct gp_error *err)
{
	if (n == 0)
		return gp_error_set(err, GP_EPARSE, NULL, 0, 0, "empty report");
	if (b[0] != id)
		return gp_error_set(err, GP_EPARSE, NULL, 0, 0,
		    "report ID %u is not %s (ID %d)", b[0], what, id);
	if (n != want)
		return gp_error_set(err, GP_EPARSE, NULL, 0, 0,
		    "%s is %zu bytes including the ID, got %zu", what, want, n);
	return GP_OK;
}

int
p5_decode_report1(const uint8_t *b, size_t n, struct p5_report1 *out, struct gp_error *err)
{
	/* report order is index, middle, ring, pinky, thumb; ours is thumb first */
	static const int finger_to[5] = { 1, 2, 3, 4, 0 };
	int rc = check_report(b, n, P5_ID_INPUT, P5_REPORT_LEN, "input report 1", err);

	if (rc != GP_OK)
		return rc;
	memset(out, 0, sizeof(*out));
	for (unsigned f = 0; f < 5; f++)
		out->finger[finger_to[f]] = (int)bits_get(b, 8 + 6 * f, 6);
	out->buttons = bits_get(b, 40, 4);
	for (unsigned s = 0; s < P5_SLOTS; s++) {
		struct p5_slot *sl = &out->slot[s];
		unsigned base = 60 + 30 * s;

		sl->led_raw = (int)bits_get(b, 44 + 4 * s, 4);
		/* bit 3 set means empty: 15 usually, but other values above 7 occur */
		sl->led = sl->led_raw > 7 ? -1 : sl->led_raw;
		sl->v2 = bits_signed(bits_get(b, base, 10), 10);
		sl->v1 = bits_signed(bits_get(b, base + 10, 10), 10);
		sl->h = bits_signed(bits_get(b, base + 20, 10), 10);
	}
	return GP_OK;
}

static int
be16s(const uint8_t *p)
{
	return (int)(int16_t)(uint16_t)((unsigned)p[0] << 8 | p[1]);
}

int
p5_decode_feature12(const uint8_t *b, size_t n, struct p5_feature12 *out,
    struct gp_error *err)
{
	int rc = check_report(b, n, P5_ID_F12, P5_F12_LEN, "feature report 12", err);

	if (rc != GP_OK)
		return rc;
	out->glove_type = b[1];
	for (int i = 0; i < P5_F12_LEDS; i++)
		for (int a = 0; a < 3; a++)
			out->led_raw[i][a] = be16s(b + 2 + 6 * i + 2 * a);
	return GP_OK;
}

int
p5_decode_feature6(const uint8_t *b, size_t n, struct p5_feature6 *out,
    struct gp_error *err)
{
	int rc = check_report(b, n, P5_ID_F6, P5_F6_LEN, "feature report 6", err);

	if (rc != GP_OK)
		return rc;
	for (int i = 0; i < 4; i++)
		out->corr_raw[i] = (int)(int8_t)b[1 + i];
	out->separation_raw = b[5];
	return GP_OK;
}

int
p5_decode_feature9(const uint8_t *b, size_t n, struct p5_feature9 *out,
    struct gp_error *err)
{
	int rc = check_report(b, n, P5_ID_F9, P5_F9_LEN, "feature report 9", err);

	if (rc != GP_OK)
		return rc;
	out->major = b[1];
	out->minor = b[2];
	return GP_OK;
}

int
p5_decode(const uint8_t *b, size_t n, struct p5_report *out, struct gp_error *err)
{
	if (n == 0)
		return gp_error_set(err, GP_EPARSE, NULL, 0, 0, "empty report");
	memset(out, 0, sizeof(*out));
	out->id = b[0];
	switch (b[0]) {
	case P5_ID_INPUT:
		return p5_decode_report1(b, n, &out->u.in, err);
	case P5_ID_F6:
		return p5_decode_feature6(b, n, &out->u.f6, err);
	case P5_ID_F9:
		return p5_decode_feature9(b, n, &out->u.f9, err);
	case P5_ID_F12:
		return p5_decode_feature12(b, n, &out->u.f12, err);
	default:
		return gp_error_set(err, GP_EPARSE, NULL, 0, 0,
		    "unknown report ID %u (known: 1 input, 6, 9, 12 feature)", b[0]);
	}
}

static int
hex_val(char c)
{
	if (c >= '0' && c <= '9')
		return c - '0';
	if (c >= 'a' && c <= 'f')
		return c - 'a' + 10;
	if (c >= 'A' && c <= 'F')
		return c - 'A' + 10;
	return -1;
}

static int
is_sep(char c)
{
	return c == ' ' || c == '\t' || c == ':' || c == '-' || c == '\r' || c == '\n';
}

static char
printable(char c)
{
	return c >= 0x20 && c < 0x7f ? c : '?';
}

int
p5_hex_parse(const char *s, size_t len, uint8_t *out, size_t cap, size_t *n,
    struct gp_error *err)
{
	size_t i = 0, k = 0;

	while (i < len) {
		char c = s[i];
		int hi, lo = -1;

		if (is_sep(c)) {
			i++;
			continue;
		}
		hi = hex_val(c);
		if (hi < 0)
			return gp_error_set(err, GP_EPARSE, NULL, 0, (int)i + 1,
			    "'%c' is not a hex digit", printable(c));
		if (i + 1 < len && (lo = hex_val(s[i + 1])) < 0 && !is_sep(s[i + 1]))
			return gp_error_set(err, GP_EPARSE, NULL, 0, (int)i + 2,
			    "'%c' is not a hex digit", printable(s[i + 1]));
		if (i + 1 >= len || lo < 0)
			return gp_error_set(err, GP_EPARSE, NULL, 0, (int)i + 1,
			    "odd number of hex digits: a byte needs two");
		if (k == cap)
			return gp_error_set(err, GP_ELIMIT, NULL, 0, (int)i + 1,
			    "more than %zu bytes", cap);
		out[k++] = (uint8_t)(hi << 4 | lo);
		i += 2;
	}
	*n = k;
	return GP_OK;
}

void
p5_hex_format(const uint8_t *b, size_t n, char *out)
{
	static const char digits[] = "0123456789abcdef";

	for (size_t i = 0; i < n; i++) {
		out[2 * i] = digits[b[i] >> 4];
		out[2 * i + 1] = digits[b[i] & 15];
	}
	out[2 * n] = '\0';
}

int
p5_unwrap(int prev, int now)
{
	/* A jump of >= 670 counts that lands beyond +-409 is a wrap, not motion: the sensor
	 * range (about +-615) cannot produce it in one report otherwise. */
	if (now <= -409 && prev - now >= 670)
		return now + 1024;
	if (now >= 409 && prev - now <= -670)
		return now - 1024;
	return now;
}
