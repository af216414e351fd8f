/* tracegen.c - writes the long benchmark trace (traces/long-session.trace): SECONDS of
 * two-hand motion at 60 Hz, deterministic (no clock, a fixed LCG for tremor), built from a
 * 20 s routine repeated: wandering legs, an arm wave, sync mode, both hands pushed forward
 * together (waist control, then a walk), back to rest, both hands raised (jump).
 *   usage: tracegen SECONDS > FILE */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/trace.h"

#define RATE 60.0
#define PERIOD 20.0
#define TWO_PI 6.283185307179586

static uint32_t lcg = 12345u;

/* Tremor in [-a, a]: a P5 position is noisy by a few millimetres. */
static float
tremor(float a)
{
	lcg = lcg * 1664525u + 1013904223u;
	return a * ((float)(lcg >> 8) / 8388608.0f - 1.0f);
}

/* The workspace centre of the default configuration, raw glove frame. */
static const float centre[3] = { 0.0f, 0.05f, -0.65f };

/* Hand `side` at routine time u (0 .. PERIOD): position offsets and finger bends. */
static void
routine(int side, double u, float off[3], float bend[5])
{
	double sgn = side == GLOVE_L ? -1 : 1, w = TWO_PI * u;

	memset(bend, 0, 5 * sizeof(float));
	off[0] = off[1] = off[2] = 0;
	if (u < 4) {            /* legs: each hand wanders on its own */
		off[0] = (float)(0.06 * sin(w / (side ? 2.1 : 1.7)));
		off[1] = (float)(0.05 * sin(w / (side ? 1.3 : 2.3)));
		off[2] = (float)(0.04 * cos(w / (side ? 1.9 : 1.1)));
	} else if (u < 8) {     /* the right index bent: right arm waves */
		if (side == GLOVE_R) {
			bend[1] = 0.9f;
			off[0] = (float)(0.10 * sin(w));
			off[1] = 0.15f;
		}
	} else if (u < 10) {    /* thumb bent: sync, arm and opposite leg outward */
		bend[0] = 0.9f;
		off[0] = (float)(sgn * 0.08 * (1 - cos(w / 2)));
	} else if (u < 13) {    /* both hands forward together: waist control, then walk */
		double k = u - 10 < 1 ? u - 10 : 1;

		off[2] = (float)(0.19 * k);
	} else if (u < 16) {    /* back to rest and still */
		double k = u - 13 < 1 ? 1 - (u - 13) : 0;

		off[2] = (float)(0.19 * k);
	} else if (u < 18) {    /* both hands up together: jump */
		double k = u - 16 < 0.5 ? (u - 16) * 2 : 1;

		off[1] = (float)(0.19 * k);
	} else {                /* down again */
		double k = u - 18 < 1 ? 1 - (u - 18) : 0;

		off[1] = (float)(0.19 * k);
	}
	(void)sgn;
}

int
main(int argc, char **argv)
{
	char line[512];
	double seconds;
	long frames;
	int n;

	if (argc != 2 || (seconds = atof(argv[1])) <= 0) {
		fprintf(stderr, "usage: tracegen SECONDS > FILE\n");
		return 2;
	}
	frames = (long)(seconds * RATE);
	n = trace_format_header(line, sizeof(line));
	fwrite(line, 1, (size_t)n, stdout);
	printf("# The benchmark trace: %.0f s of two-hand motion, a 20 s routine repeated\n"
	    "# (tools/tracegen.c): wandering legs, a right-arm wave, sync, both hands forward\n"
	    "# (waist control, walk), rest, both hands up (jump), down.\n"
	    "@meta source=tracegen rate=60\n", seconds);
	for (long k = 0; k <= frames; k++) {
		double t = k / RATE, u = fmod(t, PERIOD);

		for (int side = 0; side < 2; side++) {
			struct glove_sample s;
			float off[3];

			memset(&s, 0, sizeof(s));
			s.side = side;
			s.t = t;
			s.flags = GLOVE_TRACKED;
			routine(side, u, off, s.bend);
			for (int i = 0; i < 3; i++)
				s.pos[i] = centre[i] + off[i] + tremor(0.002f);
			s.ypr[0] = (float)(0.1 * sin(TWO_PI * t / 7));
			s.ypr[1] = tremor(0.01f);
			for (int f = 0; f < 5; f++)
				s.bend[f] = fminf(1, fmaxf(0, s.bend[f] + tremor(0.02f) + 0.02f));
			n = trace_format_sample(line, sizeof(line), &s);
			if (n > 0)
				fwrite(line, 1, (size_t)n, stdout);
		}
	}
	return ferror(stdout) ? 1 : 0;
}
