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
	c->mask_prev = 0;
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

static int
chunk_step(struct p5_chunk *c, const uint8_t *data, uint8_t out[P5_REPORT_LEN])
{
	unsigned p = (unsigned)(c->idx % c->k);
	int starts = data[0] == P5_ID_INPUT;
	int ready = 0;

	c->run[p] = starts ? c->run[p] + 1 : 0;
	if (c->phase == (int)p && !starts) {
		c->phase = -1;  /* a chunk was dropped or one too many came */
		c->mask_prev = 0;
		c->resyncs++;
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
		unsigned mask = 0;

		for (unsigned j = 0; j < c->k; j++) {
			unsigned s = (p + j) % c->k;

			memcpy(out + j * c->clen, c->ring + s * c->clen, c->clen);
			if (j > 0 && out[j * c->clen] == P5_ID_INPUT)
				mask |= 1u << j;
		}
		/* A later chunk that starts with 0x01 is a data byte that is 1 by chance, or a
		 * report start that a dropped chunk moved in (the next start then has a data
		 * byte of 1 too).  A still hand keeps its data bytes, so one that was there in
		 * the report before is data; a new one costs this report. */
		ready = (mask & ~c->mask_prev) == 0 && chunk_framed(out);
		c->mask_prev = mask;
		if (!ready)
			c->rejected++;
	}
	memcpy(c->ring + p * c->clen, data, c->clen);
	c->idx++;
	return ready;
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
	if (chunk_step(c, data, out)) {
		c->reports++;
		return 1;
	}
	return 0;
}
