/* test_p5_chunk.c - reassembly of P5 reports from 8-byte packets (src/input/p5_chunk.c):
 * clean streams, starting mid-report, dropped chunks, spurious 0x01 data bytes, release
 * at a report's last chunk, whole 24-byte reads.  Every released report must be one that was sent, whole. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <string.h>
#include <cmocka.h>

#include "input/p5_chunk.h"

#define NREP 40

/* Report k: ID 1, byte 1 = k (identifies it), the rest a pattern of k; bytes 8 and 16
 * are 0x01 when spurious is set, so every chunk starts with 0x01. */
static void
make_report(uint8_t r[24], int k, int spurious)
{
	r[0] = 1;
	for (int i = 1; i < 24; i++)
		r[i] = (uint8_t)(k * 7 + i * 13);
	r[1] = (uint8_t)k;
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
	 * report 2 begins), then each report is released at its own last chunk */
	assert_int_equal(n, NREP - 1);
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
		assert_int_equal(rel[n - 1], NREP - 1);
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
		assert_int_equal(rel[n - 1], NREP - 1);
		assert_true(n >= NREP - 6);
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
	/* once locked, spurious starts change nothing (but the release waits for the next
	 * report's start while they last) */
	p5_chunk_init(&c);
	n = feed_stream(&c, 15, 30, 0, -1, rel);
	assert_int_equal(n, NREP - 1);
	for (int i = 0; i < n; i++)
		assert_int_equal(rel[i], i + 1);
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
	assert_int_equal(last, NREP - 1);
	assert_true(n >= 25);
}

/* Latency: once locked, a report comes out at its last chunk, not one chunk later; while
 * a later chunk starts with 0x01 (a data byte that happens to be 1), it waits for the next
 * report's start, which proves no chunk was dropped into it. */
static void
test_release_at_last_chunk(void **state)
{
	struct p5_chunk c;
	uint8_t r[24], out[24];

	(void)state;
	p5_chunk_init(&c);
	for (int k = 0, deferred = 0; k < 12; k++) {
		int clean;

		make_report(r, k, k == 6);
		/* (report 7 has 0x01 at byte 16 by itself) */
		clean = r[8] != 1 && r[16] != 1;
		assert_int_equal(p5_chunk_feed(&c, r, 8, out), k == 2 || deferred);
		if (k == 2 || deferred)
			assert_int_equal(out[1], k - 1);
		assert_int_equal(p5_chunk_feed(&c, r + 8, 8, out), 0);
		assert_int_equal(p5_chunk_feed(&c, r + 16, 8, out), k >= 2 && clean);
		if (k >= 2 && clean)
			assert_int_equal(out[1], k);
		deferred = k >= 2 && !clean;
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
	/* 12-byte packets work the same way: at the lock report 1 comes out as report 2
	 * begins, and from then on each report at its last packet */
	for (int k = 0; k < 5; k++) {
		make_report(r, k, 0);
		assert_int_equal(p5_chunk_feed(&c, r, 12, out), k == 2);
		if (k == 2)
			assert_int_equal(out[1], 1);
		assert_int_equal(p5_chunk_feed(&c, r + 12, 12, out), k >= 2);
		if (k >= 2)
			assert_int_equal(out[1], k);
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
		cmocka_unit_test(test_release_at_last_chunk),
		cmocka_unit_test(test_whole_reports),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
