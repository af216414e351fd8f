/* SPDX-License-Identifier: MIT */
/* p5_sim.h - a P5 simulator written from the sensor geometry (docs/p5-protocol.md): projects a
 * known hand pose to the three angles per LED, quantises them to 10 bits (with wrap) and
 * encodes report 1.  Shared by tests/input/test_p5_solve.c and tools/p5rawgen.c, which
 * writes traces of real reports; it uses nothing of src/input, so it checks the driver
 * from outside. */
#ifndef GP_TEST_P5_SIM_H
#define GP_TEST_P5_SIM_H

#include <math.h>
#include <stdint.h>
#include <string.h>

#define DEG (3.14159265358979323846 / 180.0)

/* The captured unit (docs/p5-protocol.md appendix). */
static const char f12_hex[] = "0c00ff01000c00adff0dffe5ffe4ff50001effcfffdc0066fff600a9ffef"
    "ffa500cc000300d6feeaffc1009b00c6ffb800d9000000000000000000000000";
static const int f12_raw[8][3] = { { -255, 12, 173 }, { -243, -27, -28 }, { -176, 30, -49 },
	{ -36, 102, -10 }, { 169, -17, -91 }, { 204, 3, 214 }, { -278, -63, 155 },
	{ 198, -72, 217 } };

/* The simulator's own copy of the geometry: head tilts and separation from feature 6
 * bytes (-19, -19, -77, 29, 79), libp5glove's head order. */
struct sim {
	double sep, tl, tu, hc;
	double rot[3][3], t[3];  /* pose: tower = rot * model + t */
};

static inline void
sim_init(struct sim *s, int with_f6)
{
	memset(s, 0, sizeof(*s));
	s->sep = with_f6 ? 79 * 0.1 * 0.0254 : 0.20066;
	s->tl = (17.0 + (with_f6 ? -19 / 32.0 : 0)) * DEG;
	s->tu = (-10.0 + (with_f6 ? -77 / 32.0 : 0)) * DEG;
	s->hc = with_f6 ? 29 / 32.0 * DEG : 0;
}

/* rot = Ry(yaw) Rx(pitch) Rz(roll) in the tower frame */
static inline void
sim_pose(struct sim *s, double yaw, double pitch, double roll, double x, double y, double z)
{
	double cy = cos(yaw), sy = sin(yaw), cx = cos(pitch), sx = sin(pitch);
	double cz = cos(roll), sz = sin(roll);
	double r[3][3] = {
		{ cy * cz + sy * sx * sz, -cy * sz + sy * sx * cz, sy * cx },
		{ cx * sz, cx * cz, -sx },
		{ -sy * cz + cy * sx * sz, sy * sz + cy * sx * cz, cy * cx },
	};

	memcpy(s->rot, r, sizeof(r));
	s->t[0] = x;
	s->t[1] = y;
	s->t[2] = z;
}

static inline void
sim_led(const struct sim *s, int led, double p[3])
{
	double m[3] = { -f12_raw[led][0] * 0.000254, f12_raw[led][1] * 0.000254,
		f12_raw[led][2] * 0.000254 };

	for (int i = 0; i < 3; i++)
		p[i] = s->rot[i][0] * m[0] + s->rot[i][1] * m[1] + s->rot[i][2] * m[2] + s->t[i];
}

static inline int
quantise(double v)
{
	long q = lround(v);

	/* 10-bit two's complement: values past +-512 wrap like the glove's */
	return (int)(((q + 512) % 1024 + 1024) % 1024) - 512;
}

/* the three raw values (v2, v1, h) of a tower-frame point, before quantisation */
static inline void
sim_project(const struct sim *s, const double p[3], double raw[3])
{
	double e1 = atan2(p[1] + s->sep / 2, p[2]);
	double e2 = atan2(p[1] - s->sep / 2, p[2]);
	/* the horizontal sensor looks along the tilted upper head's axis */
	double zh = (p[1] - s->sep / 2) * sin(s->tu) + p[2] * cos(s->tu);

	raw[0] = 512 * tan(e2 - s->tu);
	raw[1] = 512 * tan(e1 - s->tl);
	raw[2] = 512 * tan(atan(-p[0] / zh) - s->hc);
}

static inline void
bw_put(uint8_t *b, unsigned pos, unsigned width, unsigned value)
{
	for (unsigned i = 0; i < width; i++) {
		unsigned p = pos + i;

		if ((value >> (width - 1 - i)) & 1u)
			b[p / 8] |= (uint8_t)(0x80u >> (p % 8));
	}
}

/* Encode report 1 with the LEDs in leds[] (-1 = empty slot); extra[s][a] is added to
 * slot s's value a after projection (to corrupt one LED). */
static inline void
sim_report(const struct sim *s, const int leds[4], const int extra[4][3], uint8_t b[24])
{
	memset(b, 0, 24);
	bw_put(b, 0, 8, 1);
	for (unsigned f = 0; f < 5; f++)
		bw_put(b, 8 + 6 * f, 6, 10 * f + 3);
	for (unsigned sl = 0; sl < 4; sl++) {
		double p[3], raw[3];

		if (leds[sl] < 0) {
			bw_put(b, 44 + 4 * sl, 4, 15);
			continue;
		}
		bw_put(b, 44 + 4 * sl, 4, (unsigned)leds[sl]);
		sim_led(s, leds[sl], p);
		sim_project(s, p, raw);
		/* the sensors reach about +-615 counts; past that the LED is out of view */
		if (fabs(raw[0]) > 615 || fabs(raw[1]) > 615 || fabs(raw[2]) > 615) {
			bw_put(b, 44 + 4 * sl, 4, 15);
			continue;
		}
		for (unsigned a = 0; a < 3; a++) {
			int q = quantise(raw[a] + (extra != NULL ? extra[sl][a] : 0));

			bw_put(b, 60 + 30 * sl + 10 * a, 10, (unsigned)q & 0x3ffu);
		}
	}
}

/* Overwrite the finger values of an encoded report 1: v[] in glove order (thumb index
 * middle ring pinky), 0..63; the report sends index, middle, ring, pinky, thumb. */
static inline void
sim_fingers(uint8_t b[24], const unsigned v[5])
{
	static const int from[5] = { 1, 2, 3, 4, 0 };

	for (unsigned p = 8; p < 38; p++)
		b[p / 8] &= (uint8_t)~(0x80u >> (p % 8));
	for (unsigned f = 0; f < 5; f++)
		bw_put(b, 8 + 6 * f, 6, v[from[f]] & 63u);
}

#endif
