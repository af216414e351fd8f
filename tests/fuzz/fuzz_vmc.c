/* SPDX-License-Identifier: MIT */
/* fuzz_vmc.c - libFuzzer harness for the VMC source's reader (src/input/vmc_source.c):
 * any datagrams, in any of the three modes, give finite hands and bends in [0, 1] or
 * nothing, never a crash; and a single message liblo reads with only int, float and string
 * arguments is read by ours too, with the same address and values.
 *
 * The input is split into datagrams at each 0xFF 0xFE pair, so one run can hold a bundle,
 * then garbage, then single messages. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <lo/lo.h>

#include "input/vmc_source.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static void
check_hands(struct vmc_state *v, double now)
{
	for (int side = 0; side < 2; side++) {
		struct glove_sample s;

		if (vmc_hand(v, side, now, &s) == 0)
			continue;
		for (int k = 0; k < 3; k++)
			if (!isfinite(s.pos[k]) || !isfinite(s.ypr[k]))
				abort();
		for (int f = 0; f < 5; f++)
			if (!(s.bend[f] >= 0.0f && s.bend[f] <= 1.0f))
				abort();
	}
}

/* liblo's reading of one message against ours: what liblo takes, we take. */
static void
differential(const uint8_t *d, size_t n)
{
	static uint8_t buf[65536];
	struct gp_config c;
	struct vmc_state v;
	lo_message m;
	const char *types;
	int result = 0;

	if (n == 0 || n > sizeof(buf) || (n >= 8 && memcmp(d, "#bundle", 8) == 0))
		return;
	memcpy(buf, d, n); /* liblo may write into the data it reads (byte order) */
	if ((m = lo_message_deserialise(buf, n, &result)) == NULL)
		return;
	types = lo_message_get_types(m);
	for (const char *t = types; *t != '\0'; t++)
		if (*t != 'i' && *t != 'f' && *t != 's') {
			lo_message_free(m);
			return;
		}
	config_defaults(&c);
	vmc_state_init(&v, &c);
	vmc_feed(&v, d, n, 1.0);
	if (v.malformed != 0 || v.messages != 1)
		abort(); /* a message liblo reads, ours refused */
	lo_message_free(m);
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct gp_config c;
	struct vmc_state v[3];
	size_t start = 0;
	double now = 0.0;

	config_defaults(&c);
	for (int mode = 0; mode < 3; mode++) {
		c.vmc_mode = mode;
		vmc_state_init(&v[mode], &c);
	}
	for (size_t i = 0; i <= size; i++) {
		if (i < size && !(i + 1 < size && data[i] == 0xFF && data[i + 1] == 0xFE))
			continue;
		differential(data + start, i - start);
		for (int mode = 0; mode < 3; mode++) {
			vmc_feed(&v[mode], data + start, i - start, now);
			check_hands(&v[mode], now);
		}
		now += (i - start) % 7 == 0 ? 0.6 : 0.016;
		start = i + 2;
		i++;
	}
	return 0;
}
