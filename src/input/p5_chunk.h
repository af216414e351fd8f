/* SPDX-License-Identifier: MIT */
/* p5_chunk.h - reassembly of P5 input reports from the reads hidapi-libusb returns: one
 * interrupt packet per read (probably 8 bytes, so three per report) or whole 24-byte
 * reports.  Pure; docs/p5-protocol.md §2 "Mis-framing" and §6 "chunking". */
#ifndef GP_P5_CHUNK_H
#define GP_P5_CHUNK_H

#include <stddef.h>
#include <stdint.h>

#include "input/p5_decode.h"

#define P5_CHUNK_LOCK 2   /* periods a phase must start with 0x01 before we trust it */

struct p5_chunk {
	uint8_t ring[P5_REPORT_LEN];  /* the last k chunks, chunk i at (i mod k) * clen */
	size_t clen;                  /* chunk length of the current stream, 0 = none yet */
	unsigned k;                   /* chunks per report: 24 / clen */
	unsigned long idx;            /* chunks seen since the last reset */
	unsigned run[P5_REPORT_LEN];  /* per phase: consecutive periods starting with 0x01 */
	int phase;                    /* locked report-start phase, -1 = unlocked */
	uint8_t held[P5_REPORT_LEN];  /* a report waiting one report for its check */
	unsigned held_mask;           /* its chunks after the first that start with 0x01 */
	int have_held;
	uint8_t outq[2][P5_REPORT_LEN];  /* reports finished, for the next reads */
	int nout;
	/* counters for diagnostics */
	unsigned long reports, rejected, resyncs;
};

void p5_chunk_init(struct p5_chunk *c);

/* Feed one read of n bytes.  Returns 1 and fills out (24 bytes, out[0] == 1) when a
 * report is complete, 0 when more data is needed or the read was discarded.
 *
 * A whole 24-byte read starting with 0x01 is a report by itself.  Shorter reads whose
 * length divides 24 are chunks: a phase (chunk index mod k) is locked when it alone has
 * started with 0x01 for P5_CHUNK_LOCK periods in a row (a data byte can be 0x01 by
 * chance, and stay so while the hand is still).  A report is released when the next
 * chunk of the locked phase starts with 0x01 too, so exactly k-1 chunks came between two
 * report starts; a dropped chunk or an inserted one breaks the phase, which unlocks, and
 * the report spanning it is discarded instead of decoded as garbage.  A report in which a
 * chunk after the first starts with 0x01 (a data byte that is 1 by chance, or a report
 * start that a dropped chunk moved in) is held for one report: it goes out, one read
 * late, when the phase holds and that chunk's phase does not look like report starts
 * too; otherwise it is dropped (so a hand held still on such a byte sends nothing until
 * it moves).  Every report, whole or reassembled, must name each LED at most once (its
 * framing), or it is rejected.  A
 * change of chunk length, or any other length, resets the lock.  Limit: faults that add
 * up to whole reports within one (a drop and an insertion, three drops in a row) keep
 * the count and the phase, and cannot be told from bytes alone. */
int p5_chunk_feed(struct p5_chunk *c, const uint8_t *data, size_t n,
    uint8_t out[P5_REPORT_LEN]);

#endif
