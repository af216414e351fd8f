/* SPDX-License-Identifier: MIT */
/* p5_chunk.c - phase-locked reassembly of P5 input reports from packet-sized reads.
 *
 * Invariant: ring holds chunks idx-k .. idx-1 (when idx >= k), chunk i at slot i mod k, so
 * the k chunks before the current one read in order from the current chunk's own slot. */
#include "input/p5_chunk.h"

#include <string.h>

void
p5_chunk_init(struct p5_chunk *c)
{
	memset(c, 0, sizeof(*c));
	c->phase = -1;
}

static void
chunk_reset(struct p5_chunk *c, size_t clen)
{
	memset(c->ring, 0, sizeof(c->ring));
	memset(c->run, 0, sizeof(c->run));
	c->clen = clen;
	c->k = clen != 0 ? (unsigned)(P5_REPORT_LEN / clen) : 0;
	c->idx = 0;
	c->phase = -1;
	c->have_held = 0;
	c->nout = 0;
}

/* The phase that alone has a long enough run of 0x01 starts, or -1. */
static int
chunk_candidate(const struct p5_chunk *c)
{
	int found = -1;

	for (unsigned p = 0; p < c->k; p++) {
		if (c->run[p] < P5_CHUNK_LOCK)
			continue;
		if (found >= 0)
			return -1;  /* ambiguous: wait until the spurious one breaks */
		found = (int)p;
	}
	return found;
}

/* The framing of a whole report: a LED number (the four 4-bit fields of bytes 5-7; 8 and
 * up is an empty slot) appears at most once.  Packets of two reports spliced together
 * carry one report's LED numbers over the other's angles, and often a LED twice. */
static int
chunk_framed(const uint8_t r[P5_REPORT_LEN])
{
	unsigned seen = 0;

	for (int s = 0; s < P5_SLOTS; s++) {
		unsigned nib = (unsigned)(r[5 + (s + 1) / 2] >> ((s % 2 == 0) ? 0 : 4)) & 15u;

		if (nib > 7)
			continue;
		if (seen & (1u << nib))
			return 0;
		seen |= 1u << nib;
	}
	return 1;
}

/* Is phase q start-like too (a run of 0x01 long enough to lock on)?  Then a chunk of the
 * held report at that phase may have been a report start that a drop moved in. */
static int
chunk_ambiguous(const struct p5_chunk *c, unsigned p, unsigned mask)
{
	for (unsigned j = 1; j < c->k; j++)
		if ((mask & (1u << j)) && c->run[(p + j) % c->k] >= P5_CHUNK_LOCK)
			return 1;
	return 0;
}

/* Is a later chunk of the held report a report start after all: the ID and the finger
 * bytes (1-4) of its own start, or of the next report's?  Fingers change slowly, and a
 * data chunk matches them by chance once in 2^32.  This catches a start that a burst of
 * drops moved in without shifting the phase (three drops: a1 a2 b1 | c1). */
static int
chunk_start_inside(const struct p5_chunk *c, const uint8_t *next)
{
	size_t m = c->clen < 5 ? c->clen : 5;

	for (unsigned j = 1; j < c->k; j++) {
		const uint8_t *ch = c->held + j * c->clen;

		if ((c->held_mask & (1u << j)) &&
		    (memcmp(ch, c->held, m) == 0 || memcmp(ch, next, m) == 0))
			return 1;
	}
	return 0;
}

/* Queue a finished report for the caller; at most two wait at once (a held report and
 * the one after it, confirmed by the same start), and the caller takes one per read. */
static void
chunk_put(struct p5_chunk *c, const uint8_t r[P5_REPORT_LEN])
{
	if (!chunk_framed(r) || c->nout >= 2) {
		c->rejected++;
		return;
	}
	memcpy(c->outq[c->nout++], r, P5_REPORT_LEN);
}

static void
chunk_step(struct p5_chunk *c, const uint8_t *data)
{
	unsigned p = (unsigned)(c->idx % c->k);
	int starts = data[0] == P5_ID_INPUT;

	c->run[p] = starts ? c->run[p] + 1 : 0;
	if (c->phase == (int)p && !starts) {
		c->phase = -1;  /* a chunk was dropped or one too many came */
		c->resyncs++;
		if (c->have_held) {
			c->have_held = 0;  /* the report held for a check spanned the break */
			c->rejected++;
		}
	}
	/* every phase must have been seen P5_CHUNK_LOCK times before one can be unique */
	if (c->phase < 0 && c->idx + 1 >= (unsigned long)P5_CHUNK_LOCK * c->k &&
	    chunk_candidate(c) == (int)p)
		c->phase = (int)p;
	/* chunk idx-k started a report (run >= 2) and this one starts the next: exactly k-1
	 * chunks came in between, so the k chunks from idx-k are one report, unless one was
	 * dropped and one inserted alike.  A report is never released at its own last chunk:
	 * an inserted packet inside it shows only when the next report's start is late. */
	if (c->phase == (int)p && c->idx >= c->k && c->run[p] >= P5_CHUNK_LOCK) {
		uint8_t w[P5_REPORT_LEN];
		unsigned mask = 0;

		for (unsigned j = 0; j < c->k; j++) {
			memcpy(w + j * c->clen, c->ring + (p + j) % c->k * c->clen, c->clen);
			if (j > 0 && w[j * c->clen] == P5_ID_INPUT)
				mask |= 1u << j;
		}
		/* The held report: the phase has held one report more, so a later chunk of it
		 * that started with 0x01 was data, unless its phase still looks like report
		 * starts (a drop moved the true phase there, and this start is a data byte that
		 * is 1 by chance too).  Then it is dropped. */
		if (c->have_held) {
			c->have_held = 0;
			if (chunk_ambiguous(c, p, c->held_mask) || chunk_start_inside(c, data))
				c->rejected++;
			else
				chunk_put(c, c->held);
		}
		/* A later chunk that starts with 0x01 is a data byte that is 1 by chance, or a
		 * report start that a dropped chunk moved in: held for one report to tell. */
		if (mask != 0) {
			memcpy(c->held, w, P5_REPORT_LEN);
			c->held_mask = mask;
			c->have_held = 1;
		} else {
			chunk_put(c, w);
		}
	}
	memcpy(c->ring + p * c->clen, data, c->clen);
	c->idx++;
}

int
p5_chunk_feed(struct p5_chunk *c, const uint8_t *data, size_t n,
    uint8_t out[P5_REPORT_LEN])
{
	if (n == P5_REPORT_LEN) {
		if (c->clen != 0)
			chunk_reset(c, 0);
		if (data[0] != P5_ID_INPUT || !chunk_framed(data)) {
			c->rejected++;
			return 0;
		}
		memcpy(out, data, P5_REPORT_LEN);
		c->reports++;
		return 1;
	}
	if (n < 2 || n > P5_REPORT_LEN || P5_REPORT_LEN % n != 0) {
		c->rejected++;
		if (c->clen != 0)
			chunk_reset(c, c->clen);
		return 0;
	}
	if (n != c->clen)
		chunk_reset(c, n);
	chunk_step(c, data);
	if (c->nout == 0)
		return 0;
	memcpy(out, c->outq[0], P5_REPORT_LEN);
	if (--c->nout > 0)
		memcpy(c->outq[0], c->outq[1], P5_REPORT_LEN);
	c->reports++;
	return 1;
}
