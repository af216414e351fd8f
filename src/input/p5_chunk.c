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
	c->early = 0;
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

static int
chunk_step(struct p5_chunk *c, const uint8_t *data, uint8_t out[P5_REPORT_LEN])
{
	unsigned p = (unsigned)(c->idx % c->k);
	int starts = data[0] == P5_ID_INPUT;
	int ready = 0;

	c->run[p] = starts ? c->run[p] + 1 : 0;
	if (c->phase == (int)p && !starts) {
		c->phase = -1;  /* a chunk was dropped or a report cut short */
		c->early = 0;
		c->resyncs++;
	}
	/* every phase must have been seen P5_CHUNK_LOCK times before one can be unique */
	if (c->phase < 0 && c->idx + 1 >= (unsigned long)P5_CHUNK_LOCK * c->k &&
	    chunk_candidate(c) == (int)p)
		c->phase = (int)p;
	/* chunk idx-k started with 0x01 (run >= 2) and this one does too: the k chunks in
	 * between are one report */
	if (c->phase == (int)p && c->idx >= c->k && c->run[p] >= P5_CHUNK_LOCK) {
		if (c->early) {
			c->early = 0;  /* that report went out at its last chunk */
		} else {
			for (unsigned j = 0; j < c->k; j++) {
				unsigned s = (p + j) % c->k;

				memcpy(out + j * c->clen, c->ring + s * c->clen, c->clen);
			}
			ready = 1;
		}
	}
	memcpy(c->ring + p * c->clen, data, c->clen);
	/* The last chunk of a report at the locked phase: when none of the report's chunks
	 * after the first starts with 0x01, no chunk of it can be the next report's start,
	 * so a dropped chunk cannot hide in it; release it now instead of one chunk later
	 * (8 ms of latency at the P5's rate).  Otherwise the rule above decides. */
	if (c->phase >= 0 && p == ((unsigned)c->phase + c->k - 1) % c->k &&
	    c->run[c->phase] >= P5_CHUNK_LOCK && c->idx + 1 >= 2 * (unsigned long)c->k) {
		int clean = 1;

		for (unsigned j = 1; j < c->k; j++)
			clean &= c->ring[((unsigned)c->phase + j) % c->k * c->clen] != P5_ID_INPUT;
		if (clean) {
			for (unsigned j = 0; j < c->k; j++)
				memcpy(out + j * c->clen,
				    c->ring + ((unsigned)c->phase + j) % c->k * c->clen, c->clen);
			c->early = 1;
			ready = 1;
		}
	}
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
		if (data[0] != P5_ID_INPUT) {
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
