/* SPDX-License-Identifier: MIT */
/* fuzz_p5.c - libFuzzer harness for the P5 report path: decoder, chunk reassembly, the
 * pose pipeline and the raw-line replay parser must accept any bytes without a crash.
 * And an oracle for the reassembly: reports made from the input (distinct LEDs, no data
 * chunk starting with 0x01, as p5_chunk.h's limits require) sent as 8-byte packets with
 * drops and inserted packets the input chooses, at most one in any six packets, must come
 * out only as reports that were sent, whole. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "input/p5_chunk.h"
#include "input/p5_decode.h"
#include "input/p5_pipe.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Report k of the oracle: byte 1 and 2 say k, the LEDs are a permutation the input picks,
 * the rest comes from the input with bytes 8 and 16 kept off 0x01. */
static void
oracle_report(uint8_t r[24], unsigned k, const uint8_t *data, size_t size)
{
	for (int i = 0; i < 24; i++)
		r[i] = size > 0 ? data[(k * 24 + (unsigned)i) % size] : 0;
	r[0] = 1;
	r[1] = (uint8_t)k;
	r[2] = (uint8_t)(k >> 8);
	r[5] = (uint8_t)((r[5] & 0xf0) | (k % 8));
	r[6] = (uint8_t)(((k + 1) % 8) << 4 | ((k + 2) % 8));
	r[7] = (uint8_t)(((k + 3) % 8) << 4 | (r[7] & 0x0f));
	if (r[8] == 1)
		r[8] = 2;
	if (r[16] == 1)
		r[16] = 2;
}

static void
oracle(const uint8_t *data, size_t size)
{
	struct p5_chunk c;
	uint8_t r[24], out[24], junk[8], want[24];
	unsigned quiet = 0;
	size_t op = 0;

	p5_chunk_init(&c);
	for (unsigned k = 0; k < 64; k++) {
		oracle_report(r, k, data, size);
		for (int j = 0; j < 3; j++) {
			/* the input's bytes, read backwards, say which packet meets a fault */
			uint8_t f = size > 0 ? data[size - 1 - op % size] : 0;

			op++;
			if (quiet > 0) {
				quiet--;
			} else if (f % 7 == 0) {
				quiet = 6;
				if (f & 8)
					continue;  /* dropped */
				for (int i = 0; i < 8; i++)
					junk[i] = size > 0 ? data[(op * 8 + (size_t)i) % size] : 0;
				if (junk[0] == 1)
					junk[0] = 0x81;
				if (p5_chunk_feed(&c, junk, 8, out)) {
					oracle_report(want, (unsigned)out[1] | (unsigned)out[2] << 8, data, size);
					if (memcmp(out, want, 24) != 0)
						abort();
				}
			}
			if (p5_chunk_feed(&c, r + 8 * j, 8, out)) {
				oracle_report(want, (unsigned)out[1] | (unsigned)out[2] << 8, data, size);
				if (memcmp(out, want, 24) != 0)
					abort();
			}
		}
	}
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static struct p5_replay rp;
	struct p5_options opt;
	struct p5_report r;
	struct p5_chunk c;
	struct p5_pipe pipe;
	struct p5_sample smp;
	struct gp_error err;
	uint8_t rep[P5_REPORT_LEN];
	size_t i = 0;
	int k = 0;

	p5_options_default(&opt, NULL);
	(void)p5_decode(data, size, &r, &err);
	/* reads of the lengths the first byte's low bits pick, as a USB stream would give */
	p5_chunk_init(&c);
	p5_pipe_init(&pipe, &opt.pipe);
	while (i < size) {
		static const size_t lens[4] = { 8, 8, 24, 12 };
		size_t n = lens[(data[0] + k++) & 3];

		if (n > size - i)
			n = size - i;
		if (p5_chunk_feed(&c, data + i, n, rep))
			(void)p5_pipe_report(&pipe, 0.024 * k, GLOVE_R, rep, sizeof(rep), &smp, &err);
		(void)p5_pipe_feature(&pipe, data + i, n, &err);
		i += n;
	}
	p5_replay_init(&rp, &opt.pipe);
	(void)p5_replay_raw(&rp, 0, GLOVE_L, (const char *)data, size, &smp, &err);
	oracle(data, size);
	return 0;
}
