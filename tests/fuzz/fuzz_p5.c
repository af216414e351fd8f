/* fuzz_p5.c - libFuzzer harness for the P5 report path: decoder, chunk reassembly, the
 * pose pipeline and the raw-line replay parser must accept any bytes without a crash. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "input/p5_chunk.h"
#include "input/p5_decode.h"
#include "input/p5_pipe.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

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
	return 0;
}
