/* SPDX-License-Identifier: MIT */
/* test_p5_decode.c - P5 report decoding (src/input/p5_decode.c): report 1 against an
 * independent MSB-first bit writer, features 12/6/9 against the real captured bytes. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "input/p5_decode.h"

/* The writer puts field bits at explicit stream positions (bit 0 = MSB of byte 0),
 * written from the layout table of docs/p5-protocol.md §2, not from the decoder. */
struct bw { uint8_t b[P5_REPORT_LEN]; };

static void
bw_put(struct bw *w, unsigned pos, unsigned width, unsigned value)
{
	for (unsigned i = 0; i < width; i++) {
		unsigned bit = (value >> (width - 1 - i)) & 1u;
		unsigned p = pos + i;

		if (bit)
			w->b[p / 8] |= (uint8_t)(0x80u >> (p % 8));
		else
			w->b[p / 8] &= (uint8_t)~(0x80u >> (p % 8));
	}
}

struct slot_in { unsigned led; int v2, v1, h; };

/* fingers in report order: index, middle, ring, pinky, thumb */
static void
bw_report(struct bw *w, const unsigned fing[5], unsigned buttons, const struct slot_in s[4])
{
	memset(w->b, 0, sizeof(w->b));
	bw_put(w, 0, 8, 1);
	for (unsigned f = 0; f < 5; f++)
		bw_put(w, 8 + 6 * f, 6, fing[f]);
	bw_put(w, 40, 4, buttons);
	for (unsigned i = 0; i < 4; i++) {
		bw_put(w, 44 + 4 * i, 4, s[i].led);
		bw_put(w, 60 + 30 * i, 10, (unsigned)s[i].v2 & 0x3ffu);
		bw_put(w, 70 + 30 * i, 10, (unsigned)s[i].v1 & 0x3ffu);
		bw_put(w, 80 + 30 * i, 10, (unsigned)s[i].h & 0x3ffu);
	}
}

static void
test_synthetic_vector(void **state)
{
	/* the SDL fork's synthetic report, decoded independently in docs/p5-protocol.md §4 */
	static const uint8_t b[24] = { 0x01, 0x29, 0x47, 0xA8, 0xC8, 0x53, 0xFF, 0xF1, 0x93,
		0x9C, 0x7F, 0xC0 };
	struct p5_report1 r;

	(void)state;
	assert_int_equal(p5_decode_report1(b, 24, &r, NULL), GP_OK);
	assert_int_equal(r.finger[0], 50);  /* thumb */
	assert_int_equal(r.finger[1], 10);
	assert_int_equal(r.finger[2], 20);
	assert_int_equal(r.finger[3], 30);
	assert_int_equal(r.finger[4], 40);
	assert_int_equal(r.buttons, 5);
	assert_int_equal(r.slot[0].led, 3);
	assert_int_equal(r.slot[0].v2, 100);
	assert_int_equal(r.slot[0].v1, -100);
	assert_int_equal(r.slot[0].h, 511);
	for (int i = 1; i < 4; i++) {
		assert_int_equal(r.slot[i].led, -1);
		assert_int_equal(r.slot[i].led_raw, 15);
	}
}

static void
test_bit_writer_fields(void **state)
{
	static const int vals[] = { -512, -511, -1, 0, 1, 255, 256, 510, 511 };
	struct bw w;
	struct p5_report1 r;

	(void)state;
	/* every finger value in every finger position */
	for (unsigned f = 0; f < 5; f++) {
		for (unsigned v = 0; v < 64; v++) {
			unsigned fing[5] = { 0 };
			struct slot_in s[4] = { { 15, 0, 0, 0 }, { 15, 0, 0, 0 }, { 15, 0, 0, 0 },
				{ 15, 0, 0, 0 } };

			fing[f] = v;
			bw_report(&w, fing, 0, s);
			assert_int_equal(p5_decode_report1(w.b, 24, &r, NULL), GP_OK);
			/* report finger f lands at thumb-first index (f + 1) % 5 */
			for (unsigned g = 0; g < 5; g++)
				assert_int_equal(r.finger[(g + 1) % 5], g == f ? (int)v : 0);
		}
	}
	/* each button bit alone */
	for (unsigned bit = 0; bit < 4; bit++) {
		unsigned fing[5] = { 63, 63, 63, 63, 63 };
		struct slot_in s[4] = { { 0, 0, 0, 0 }, { 1, 0, 0, 0 }, { 2, 0, 0, 0 }, { 3, 0, 0, 0 } };

		bw_report(&w, fing, 1u << bit, s);
		assert_int_equal(p5_decode_report1(w.b, 24, &r, NULL), GP_OK);
		assert_int_equal(r.buttons, 1u << bit);
	}
	/* every slot with extreme values, in every field */
	for (unsigned sl = 0; sl < 4; sl++) {
		for (size_t i = 0; i < sizeof(vals) / sizeof(vals[0]); i++) {
			unsigned fing[5] = { 1, 2, 3, 4, 5 };
			struct slot_in s[4] = { { 15, 0, 0, 0 }, { 15, 0, 0, 0 }, { 15, 0, 0, 0 },
				{ 15, 0, 0, 0 } };
			int v = vals[i], o = vals[(i + 3) % 9], q = vals[(i + 5) % 9];

			s[sl] = (struct slot_in){ 7 - sl, v, o, q };
			bw_report(&w, fing, 2, s);
			assert_int_equal(p5_decode_report1(w.b, 24, &r, NULL), GP_OK);
			assert_int_equal(r.slot[sl].led, (int)(7 - sl));
			assert_int_equal(r.slot[sl].v2, v);
			assert_int_equal(r.slot[sl].v1, o);
			assert_int_equal(r.slot[sl].h, q);
			assert_int_equal(r.buttons, 2);
			assert_int_equal(r.finger[0], 5);
			assert_int_equal(r.finger[1], 1);
			for (unsigned t = 0; t < 4; t++)
				if (t != sl)
					assert_int_equal(r.slot[t].v2, 0);
		}
	}
}

static void
test_empty_slots_and_unused_bits(void **state)
{
	unsigned fing[5] = { 9, 9, 9, 9, 9 };
	struct slot_in s[4] = { { 8, 1, 2, 3 }, { 9, 4, 5, 6 }, { 12, 0, 0, 0 }, { 7, -5, 5, -5 } };
	struct bw w;
	struct p5_report1 r, r2;

	(void)state;
	bw_report(&w, fing, 0, s);
	assert_int_equal(p5_decode_report1(w.b, 24, &r, NULL), GP_OK);
	assert_int_equal(r.slot[0].led, -1);
	assert_int_equal(r.slot[0].led_raw, 8);
	assert_int_equal(r.slot[1].led, -1);
	assert_int_equal(r.slot[2].led, -1);
	assert_int_equal(r.slot[3].led, 7);
	/* bits 38-39 and 180-191 carry nothing */
	bw_put(&w, 38, 2, 3);
	bw_put(&w, 180, 12, 0xfff);
	assert_int_equal(p5_decode_report1(w.b, 24, &r2, NULL), GP_OK);
	assert_memory_equal(&r, &r2, sizeof(r));
}

static void
test_rejects(void **state)
{
	uint8_t b[64] = { 1 };
	struct p5_report r;
	struct gp_error e;

	(void)state;
	assert_int_equal(p5_decode(b, 23, &r, &e), GP_EPARSE);
	assert_int_equal(p5_decode(b, 25, &r, &e), GP_EPARSE);
	assert_non_null(strstr(e.msg, "24 bytes"));
	assert_int_equal(p5_decode(b, 0, &r, &e), GP_EPARSE);
	b[0] = 2;
	assert_int_equal(p5_decode(b, 24, &r, &e), GP_EPARSE);
	assert_non_null(strstr(e.msg, "unknown report ID 2"));
	b[0] = 12;
	assert_int_equal(p5_decode(b, 61, &r, &e), GP_EPARSE);
	b[0] = 6;
	assert_int_equal(p5_decode(b, 5, &r, &e), GP_EPARSE);
	b[0] = 9;
	assert_int_equal(p5_decode(b, 4, &r, &e), GP_EPARSE);
	b[0] = 0;
	assert_int_equal(p5_decode_report1(b, 24, &r.u.in, &e), GP_EPARSE);
}

static size_t
hex(const char *s, uint8_t *out, size_t cap)
{
	size_t n = 0;

	assert_int_equal(p5_hex_parse(s, strlen(s), out, cap, &n, NULL), GP_OK);
	return n;
}

static void
test_real_feature12(void **state)
{
	/* ezrec/libp5glove doc/usb-dump.txt, as in the appendix of docs/p5-protocol.md */
	static const char *cap = "0c 00 ff 01 00 0c 00 ad ff 0d ff e5 ff e4 ff 50 00 1e ff cf "
	    "ff dc 00 66 ff f6 00 a9 ff ef ff a5 00 cc 00 03 00 d6 fe ea ff c1 00 9b 00 c6 ff b8 "
	    "00 d9 00 00 00 00 00 00 00 00 00 00 00 00";
	static const int want[10][3] = { { -255, 12, 173 }, { -243, -27, -28 }, { -176, 30, -49 },
		{ -36, 102, -10 }, { 169, -17, -91 }, { 204, 3, 214 }, { -278, -63, 155 },
		{ 198, -72, 217 }, { 0, 0, 0 }, { 0, 0, 0 } };
	uint8_t b[P5_MAX_REPORT];
	size_t n = hex(cap, b, sizeof(b));
	struct p5_report r;

	(void)state;
	assert_int_equal(n, 62);
	assert_int_equal(p5_decode(b, n, &r, NULL), GP_OK);
	assert_int_equal(r.id, 12);
	assert_int_equal(r.u.f12.glove_type, 0);
	for (int i = 0; i < 10; i++)
		for (int a = 0; a < 3; a++)
			assert_int_equal(r.u.f12.led_raw[i][a], want[i][a]);
}

static void
test_real_feature6_9(void **state)
{
	uint8_t b[P5_MAX_REPORT];
	size_t n = hex("06 ed ed b3 1d 4f", b, sizeof(b));
	struct p5_report r;

	(void)state;
	assert_int_equal(p5_decode(b, n, &r, NULL), GP_OK);
	assert_int_equal(r.u.f6.corr_raw[0], -19);
	assert_int_equal(r.u.f6.corr_raw[1], -19);
	assert_int_equal(r.u.f6.corr_raw[2], -77);
	assert_int_equal(r.u.f6.corr_raw[3], 29);
	assert_int_equal(r.u.f6.separation_raw, 79);
	n = hex("090403", b, sizeof(b));
	assert_int_equal(p5_decode(b, n, &r, NULL), GP_OK);
	assert_int_equal(r.u.f9.major, 4);
	assert_int_equal(r.u.f9.minor, 3);
}

static void
test_hex(void **state)
{
	uint8_t b[4];
	size_t n;
	struct gp_error e;
	char out[9];

	(void)state;
	assert_int_equal(p5_hex_parse("0A:ff-01 7f", 11, b, 4, &n, NULL), GP_OK);
	assert_int_equal(n, 4);
	assert_int_equal(b[0], 0x0a);
	assert_int_equal(b[3], 0x7f);
	p5_hex_format(b, 4, out);
	assert_string_equal(out, "0aff017f");
	assert_int_equal(p5_hex_parse("0g", 2, b, 4, &n, &e), GP_EPARSE);
	assert_int_equal(e.col, 2);
	assert_int_equal(p5_hex_parse("g0", 2, b, 4, &n, &e), GP_EPARSE);
	assert_int_equal(e.col, 1);
	assert_int_equal(p5_hex_parse("01 2", 4, b, 4, &n, &e), GP_EPARSE);
	assert_int_equal(e.col, 4);
	assert_int_equal(p5_hex_parse("01 0 2", 6, b, 4, &n, &e), GP_EPARSE);
	assert_int_equal(p5_hex_parse("0102030405", 10, b, 4, &n, &e), GP_ELIMIT);
	assert_int_equal(p5_hex_parse("", 0, b, 4, &n, &e), GP_OK);
	assert_int_equal(n, 0);
}

static void
test_unwrap(void **state)
{
	(void)state;
	/* true value 540 wraps to 540 - 1024 = -484 */
	assert_int_equal(p5_unwrap(500, -484), 540);
	assert_int_equal(p5_unwrap(-500, 484), -540);
	/* thresholds: -409 and a jump of 670 */
	assert_int_equal(p5_unwrap(261, -409), 615);
	assert_int_equal(p5_unwrap(260, -409), -409);
	assert_int_equal(p5_unwrap(300, -408), -408);
	assert_int_equal(p5_unwrap(-261, 409), -615);
	assert_int_equal(p5_unwrap(-260, 409), 409);
	/* ordinary motion and values already past the wrap */
	assert_int_equal(p5_unwrap(100, 120), 120);
	assert_int_equal(p5_unwrap(560, 490), 490);
	assert_int_equal(p5_unwrap(560, -440), 584);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_synthetic_vector),
		cmocka_unit_test(test_bit_writer_fields),
		cmocka_unit_test(test_empty_slots_and_unused_bits),
		cmocka_unit_test(test_rejects),
		cmocka_unit_test(test_real_feature12),
		cmocka_unit_test(test_real_feature6_9),
		cmocka_unit_test(test_hex),
		cmocka_unit_test(test_unwrap),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
