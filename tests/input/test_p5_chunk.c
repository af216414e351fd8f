/* SPDX-License-Identifier: MIT */
/* test_p5_chunk.c - reassembly of P5 reports from 8-byte packets (src/input/p5_chunk.c):
 * clean streams, starting mid-report, dropped and inserted chunks, spurious 0x01 data
 * bytes, release at the next report's start, framing, whole 24-byte reads, and random
 * drops and garbage.  Every released report must be one that was sent, whole. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "input/p5_chunk.h"

#define NREP 40

/* Report k: ID 1, byte 1 = k (identifies it), LEDs 0, 1, 2 and 3 in the slots, the
 * rest a pattern of k; bytes 8 and 16 are 0x01 when spurious is set, so every chunk
 * starts with 0x01, and never otherwise. */
static void
make_report(uint8_t r[24], int k, int spurious)
{
	r[0] = 1;
	for (int i = 1; i < 24; i++)
		r[i] = (uint8_t)(k * 7 + i * 13);
	r[1] = (uint8_t)k;
	r[5] = (uint8_t)(r[5] & 0xf0);
	r[6] = 0x12;
	r[7] = (uint8_t)(0x30 | (r[7] & 0x0f));
	r[8] = (uint8_t)(r[8] == 1 ? 2 : r[8]);
	r[16] = (uint8_t)(r[16] == 1 ? 2 : r[16]);
	if (spurious) {
		r[8] = 1;
		r[16] = 1;
	}
}

static int
is_sent(const uint8_t got[24], int spurious, int *k)
{
	uint8_t want[24];

	*k = got[1];
	make_report(want, *k, spurious);
	return memcmp(got, want, 24) == 0;
}

/* Feed reports first..NREP-1 as 8-byte chunks, skipping chunk index `drop` (global
 * chunk count, -1 none) and starting `skip` chunks in; returns reports released. */
static int
feed_stream(struct p5_chunk *c, int spurious_from, int spurious_to, int skip, int drop,
    int *released)
{
	uint8_t r[24], out[24];
	int n = 0, ci = 0;

	for (int k = 0; k < NREP; k++) {
		int sp = k >= spurious_from && k < spurious_to;

		make_report(r, k, sp);
		for (int j = 0; j < 3; j++, ci++) {
			int got;

			if (ci < skip || ci == drop)
				continue;
			if (p5_chunk_feed(c, r + 8 * j, 8, out)) {
				got = -1;
				/* a released report is always one that was sent, whole */
				assert_true(is_sent(out, out[8] == 1 && out[16] == 1, &got));
				released[n++] = got;
			}
		}
	}
	return n;
}

static void
test_clean_stream(void **state)
{
	struct p5_chunk c;
	int rel[NREP], n;

	(void)state;
	p5_chunk_init(&c);
	n = feed_stream(&c, -1, -1, 0, -1, rel);
	/* every phase is watched for two periods before the lock (report 1 comes out as
	 * report 2 begins), then each report as the next one begins: the last one waits */
	assert_int_equal(n, NREP - 2);
	for (int i = 0; i < n; i++)
		assert_int_equal(rel[i], i + 1);
	assert_int_equal(c.resyncs, 0);
}

static void
test_start_mid_report(void **state)
{
	struct p5_chunk c;
	int rel[NREP], n;

	(void)state;
	for (int skip = 1; skip <= 2; skip++) {
		p5_chunk_init(&c);
		n = feed_stream(&c, -1, -1, skip, -1, rel);
		assert_true(n >= NREP - 3);
		assert_true(rel[0] <= 2);
		for (int i = 1; i < n; i++)
			assert_int_equal(rel[i], rel[i - 1] + 1);
		assert_int_equal(rel[n - 1], NREP - 2);
	}
}

static void
test_dropped_chunk(void **state)
{
	struct p5_chunk c;
	int rel[NREP], n;

	(void)state;
	for (int d = 0; d < 3; d++) {
		int drop = 3 * 10 + d;  /* a chunk of report 10 */

		p5_chunk_init(&c);
		n = feed_stream(&c, -1, -1, 0, drop, rel);
		for (int i = 0; i < n; i++)
			assert_int_not_equal(rel[i], 10);
		/* the stream recovers: the late reports all come through */
		assert_int_equal(rel[n - 1], NREP - 2);
		assert_true(n >= NREP - 7);
		assert_true(c.resyncs >= 1);
	}
}

static void
test_spurious_start_bytes(void **state)
{
	struct p5_chunk c;
	int rel[NREP], n;

	(void)state;
	/* every chunk starts with 0x01 from report 0 to 9: no phase can be told apart, so
	 * nothing may be released until the data changes */
	p5_chunk_init(&c);
	n = feed_stream(&c, 0, 10, 1, -1, rel);
	assert_true(n > 0);
	for (int i = 0; i < n; i++)
		assert_true(rel[i] >= 9);
	/* once locked, spurious starts that last (a still hand) on every phase cannot be told
	 * from report starts a drop moved in: those reports are dropped until the data
	 * changes (the last one, 29, passes its check in report 30) */
	p5_chunk_init(&c);
	n = feed_stream(&c, 15, 30, 0, -1, rel);
	assert_int_equal(n, 14 + NREP - 30);
	for (int i = 0; i < n; i++)
		assert_int_equal(rel[i], i < 14 ? i + 1 : 29 + i - 14);
}

static void
test_spurious_and_drop(void **state)
{
	struct p5_chunk c;
	uint8_t r[24], out[24];
	int n = 0, ci = 0, k, last = -1;

	(void)state;
	/* byte 16 is 0x01 in reports 15..29 (a still hand), and chunk 1 of report 20 is
	 * lost: the garbage span r20c0 r20c2 r21c0 must not come out, and the lock must come
	 * back on the true phase once the spurious byte changes */
	p5_chunk_init(&c);
	for (int rep = 0; rep < NREP; rep++) {
		make_report(r, rep, 0);
		if (rep >= 15 && rep < 30)
			r[16] = 1;
		for (int j = 0; j < 3; j++, ci++) {
			if (ci == 3 * 20 + 1 || !p5_chunk_feed(&c, r + 8 * j, 8, out))
				continue;
			k = out[1];
			make_report(r, k, 0);
			if (k >= 15 && k < 30)
				r[16] = 1;
			assert_memory_equal(out, r, 24);
			assert_int_not_equal(k, 20);
			last = k;
			n++;
			make_report(r, rep, 0);
			if (rep >= 15 && rep < 30)
				r[16] = 1;
		}
	}
	assert_int_equal(last, NREP - 2);
	assert_true(n >= 20);
}

/* Once locked, report k comes out as report k+1 begins, never at its own last chunk: a
 * packet inserted into it shows only then (the next start comes one chunk late).  A
 * report whose later chunks start with 0x01 (report 6) waits one report more for its
 * check, then comes out first, and the one after it one read later. */
static void
test_release_at_next_start(void **state)
{
	struct p5_chunk c;
	uint8_t r[24], out[24];

	(void)state;
	p5_chunk_init(&c);
	for (int k = 0; k < 12; k++) {
		make_report(r, k, k == 6);
		assert_int_equal(p5_chunk_feed(&c, r, 8, out), k >= 2 && k != 7);
		if (k >= 2 && k != 7)
			assert_int_equal(out[1], k == 8 ? 6 : k - 1);
		assert_int_equal(p5_chunk_feed(&c, r + 8, 8, out), k == 8);
		if (k == 8)
			assert_int_equal(out[1], 7);
		assert_int_equal(p5_chunk_feed(&c, r + 16, 8, out), 0);
	}
}

/* A packet inserted into report 10, at each place inside it, of any first byte but 0x01
 * (garbage, a short read padded, zeros): report 10 never comes out, nor anything else that
 * was not sent, and the stream recovers. */
static void
test_inserted_chunk(void **state)
{
	static const uint8_t junk[3][8] = { { 0xe0, 0xe0, 0xe0, 0xe0, 0xe0, 0xe0, 0xe0, 0xe0 },
		{ 0 }, { 0x02, 0xaa, 0xbb, 0xcc, 0xdd, 0xee, 0xff, 0x00 } };

	(void)state;
	for (int at = 1; at <= 3; at++)
		for (int g = 0; g < 3; g++) {
			struct p5_chunk c;
			uint8_t r[24], out[24];
			int n = 0, last = -1, k;

			p5_chunk_init(&c);
			for (int rep = 0; rep < NREP; rep++) {
				make_report(r, rep, 0);
				for (int j = 0; j <= 3; j++) {
					const uint8_t *pkt = r + 8 * (rep == 10 && j > at ? j - 1 : j);

					if (j == 3 && rep != 10)
						break;
					if (rep == 10 && j == at)
						pkt = junk[g];
					if (!p5_chunk_feed(&c, pkt, 8, out))
						continue;
					assert_true(is_sent(out, 0, &k));
					assert_int_not_equal(k, 10);
					last = k;
					n++;
				}
			}
			assert_int_equal(last, NREP - 2);
			assert_true(n >= NREP - 8);
		}
}

/* A still hand's report k: fingers fixed, k in bytes 9 and 17 (inside chunks 2 and 3). */
static void
still_report(uint8_t r[24], int k)
{
	make_report(r, 0, 0);
	r[9] = (uint8_t)k;
	r[17] = (uint8_t)k;
}

/* Three drops in a row keep the phase: a1 a2 [a3 b1 b2] b3 c1 puts a1 a2 b3 between two
 * starts (undetectable: p5_chunk.h's limit), but a1 a2 [a3] b1 [b2 b3] c1 puts b1, a
 * report start, at chunk 3 of the window: its fingers match, and it is dropped. */
static void
test_burst_moves_a_start_in(void **state)
{
	struct p5_chunk c;
	uint8_t r[24], out[24], want[24];
	int n = 0;

	(void)state;
	p5_chunk_init(&c);
	for (int k = 0; k < 30; k++) {
		still_report(r, k);
		for (int j = 0; j < 3; j++) {
			if ((k == 10 && j == 2) || (k == 11 && j > 0))
				continue;
			if (!p5_chunk_feed(&c, r + 8 * j, 8, out))
				continue;
			still_report(want, out[9]);
			assert_memory_equal(out, want, 24);
			assert_int_not_equal(out[9], 10);
			n++;
		}
	}
	assert_true(n >= 30 - 6);
}

/* The framing of a report: a LED number twice is no report the glove sends. */
static void
test_framing(void **state)
{
	struct p5_chunk c;
	uint8_t r[24], out[24];
	int n = 0;

	(void)state;
	p5_chunk_init(&c);
	make_report(r, 1, 0);
	assert_int_equal(p5_chunk_feed(&c, r, 24, out), 1);
	r[6] = 0x32;  /* slot 1 says LED 3, as slot 3 does */
	assert_int_equal(p5_chunk_feed(&c, r, 24, out), 0);
	r[6] = 0xf2;  /* an empty slot (15) twice is fine */
	r[7] = (uint8_t)(0xf0 | (r[7] & 0x0f));
	assert_int_equal(p5_chunk_feed(&c, r, 24, out), 1);
	/* reassembled: reports 5..9 name LED 3 twice and never come out */
	p5_chunk_init(&c);
	for (int k = 0; k < 20; k++) {
		make_report(r, k, 0);
		if (k >= 5 && k < 10)
			r[6] = 0x32;
		for (int j = 0; j < 3; j++)
			if (p5_chunk_feed(&c, r + 8 * j, 8, out)) {
				assert_true(out[1] < 5 || out[1] >= 10);
				n++;
			}
	}
	assert_int_equal(n, 18 - 5);
	assert_int_equal(c.rejected, 5);
}

/* Random drops, or random inserted packets (of any first byte but 0x01), at most one in
 * any six chunks, over long streams: whatever comes out is a report that was sent, whole.
 * (Faults that add up to a whole report within one keep the count: that limit is
 * p5_chunk.h's.) */
static void
test_random_faults(void **state)
{
	unsigned long x = 12345;

	(void)state;
	for (int mode = 0; mode < 2; mode++)
		for (int round = 0; round < 20; round++) {
			struct p5_chunk c;
			uint8_t r[24], out[24], g[8];
			int n = 0, k, faults = 0, quiet = 0;

			p5_chunk_init(&c);
			for (int rep = 0; rep < 200; rep++) {
				make_report(r, rep, 0);
				for (int j = 0; j < 3; j++) {
					x = x * 6364136223846793005ul + 1442695040888963407ul;
					if (quiet > 0) {
						quiet--;
					} else if ((x >> 33) % 11 == 0) {
						faults++;
						quiet = 6;
						if (mode == 0)
							continue;  /* dropped */
						for (int i = 0; i < 8; i++)
							g[i] = (uint8_t)(x >> (8 * i));
						if (g[0] == 1)
							g[0] = 0x81;
						if (p5_chunk_feed(&c, g, 8, out)) {
							assert_true(is_sent(out, 0, &k));
							n++;
						}
					}
					if (p5_chunk_feed(&c, r + 8 * j, 8, out)) {
						assert_true(is_sent(out, 0, &k));
						n++;
					}
				}
			}
			/* most reports still come through */
			assert_true(faults > 10);
			assert_true(n > 200 - 6 * faults);
		}
}

static void
test_whole_reports(void **state)
{
	struct p5_chunk c;
	uint8_t r[24], out[24], junk[24] = { 2 };

	(void)state;
	p5_chunk_init(&c);
	for (int k = 0; k < 5; k++) {
		make_report(r, k, 0);
		assert_int_equal(p5_chunk_feed(&c, r, 24, out), 1);
		assert_memory_equal(r, out, 24);
	}
	assert_int_equal(p5_chunk_feed(&c, junk, 24, out), 0);
	assert_int_equal(p5_chunk_feed(&c, junk, 5, out), 0);
	assert_int_equal(p5_chunk_feed(&c, junk, 0, out), 0);
	assert_int_equal(p5_chunk_feed(&c, junk, 64, out), 0);
	assert_int_equal(c.rejected, 4);
	/* 12-byte packets work the same way: from the lock on, report k comes out as report
	 * k+1 begins */
	for (int k = 0; k < 5; k++) {
		make_report(r, k, 0);
		assert_int_equal(p5_chunk_feed(&c, r, 12, out), k >= 2);
		if (k >= 2)
			assert_int_equal(out[1], k - 1);
		assert_int_equal(p5_chunk_feed(&c, r + 12, 12, out), 0);
	}
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_clean_stream),
		cmocka_unit_test(test_start_mid_report),
		cmocka_unit_test(test_dropped_chunk),
		cmocka_unit_test(test_spurious_start_bytes),
		cmocka_unit_test(test_spurious_and_drop),
		cmocka_unit_test(test_release_at_next_start),
		cmocka_unit_test(test_inserted_chunk),
		cmocka_unit_test(test_framing),
		cmocka_unit_test(test_burst_moves_a_start_in),
		cmocka_unit_test(test_random_faults),
		cmocka_unit_test(test_whole_reports),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
