/* SPDX-License-Identifier: MIT */
/* tracegen.c - writes the long trace (traces/long-session.trace, `make long-trace`): SECONDS
 * of two-hand motion at 60 Hz, deterministic (no clock, a fixed LCG for tremor), built from
 * a 20 s routine repeated: wandering legs, an arm wave, sync mode, both hands pushed forward
 * together (waist control, then a walk), back to rest, both hands raised (jump), down.
 * It writes @expect lines for what every whole repeat does, so `make check` tests them.
 *   usage: tracegen SECONDS > FILE */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/format/trace.h"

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
	if (u < 4) {            /* legs: one hand loops, then the other (one leg at a time) */
		/* The resting hand is still, so the moving one is "alone": it releases the
		 * waist control the previous repeat's last gesture engaged, and the hands
		 * never move together here. */
		double v = side == GLOVE_L ? u : u - 2;

		if (v >= 0 && v < 2) {
			off[0] = (float)(sgn * 0.05 * (1 - cos(TWO_PI * v / 2)));
			off[1] = (float)(0.06 * sin(TWO_PI * v / 2));
			off[2] = (float)(0.04 * sin(TWO_PI * v / 4));
		}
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
}

/* What each whole repeat must do, routine times relative to its start (@expect ranges,
 * docs/trace-format.md section 3), with margins of 0.2 s or more around every switch seen in replay. */
static const struct {
	double t0, t1;
	const char *what;
} expect[] = {
	{ 0.5, 1.9, "control=position L=leg R=leg active_leg=L" },
	{ 2.6, 3.9, "control=position L=leg R=leg active_leg=R" },
	{ 4.3, 7.9, "control=position L=leg R=arm" },
	{ 8.3, 9.9, "control=position L=sync R=sync" },
	{ 10.4, 10.6, "control=waist L=none R=none" },
	{ 11.0, 13.4, "control=motion motion=walk playback=forward" },
	{ 14.6, 16.1, "motion=none" },
	{ 16.6, 18.2, "control=motion motion=jump playback=forward" },
	{ 19.0, 19.9, "control=waist" },
};

static void
write_header(double seconds)
{
	char line[64];
	int n = trace_format_header(line, sizeof(line));
	long repeats = (long)(seconds / PERIOD + 1e-9);

	fwrite(line, 1, (size_t)n, stdout);
	printf("# The long trace: %.0f s of two-hand motion at 60 Hz with +-2 mm of tremor (a fixed\n"
	    "# LCG), tools/tracegen.c's 20 s routine, %ld whole repeats; `make long-trace` regenerates\n"
	    "# it byte-identically.  tests/bench/run replays it.  Each repeat:\n"
	    "#   0-2 s    the left hand loops, the right rests: leg mode, the left foot follows\n"
	    "#            (a hand moving alone also releases the waist control of 18-19 s)\n"
	    "#   2-4 s    the other way round: the right foot follows\n"
	    "#   4-8 s    right index bent: the right arm waves\n"
	    "#   8-10 s   both thumbs bent: sync, each arm and the opposite leg outward\n"
	    "#   10-11 s  both hands forward together: waist control engages, then the waist point\n"
	    "#            crosses z > 0.3 m and the walk starts, cycle after cycle while held\n"
	    "#   13-14 s  back together: the walk plays on to its next foot plant and ends with\n"
	    "#            the feet together (motion.cancel_mode = commit), then position\n"
	    "#            control, or waist control where the walk ends (13.9 s in most\n"
	    "#            repeats) before the hands have come back together; still to 16 s\n"
	    "#   16-16.5 s both hands up together: jump (hands held up to 18 s)\n"
	    "#   18-19 s  down together: waist control, held to the end of the repeat\n"
	    "# The @expect lines check each repeat's modes, its walk and its jump.\n"
	    "@meta source=tracegen rate=60\n", seconds, repeats);
	for (long r = 0; r < repeats; r++) {
		for (size_t i = 0; i < sizeof(expect) / sizeof(expect[0]); i++)
			printf("@expect %.1f..%.1f %s\n", r * PERIOD + expect[i].t0,
			    r * PERIOD + expect[i].t1, expect[i].what);
	}
}

int
main(int argc, char **argv)
{
	char line[512];
	double seconds;
	long frames;
	int n;

	if (argc != 2 || (seconds = atof(argv[1])) <= 0 || seconds > 86400) {
		fprintf(stderr, "usage: tracegen SECONDS > FILE   (0 < SECONDS <= 86400)\n");
		return 2;
	}
	frames = (long)(seconds * RATE);
	write_header(seconds);
	for (long k = 0; k <= frames; k++) {
		double t = k / RATE, u = fmod(t, PERIOD);

		for (int side = 0; side < 2; side++) {
			struct glove_sample s;
			float off[3];

			memset(&s, 0, sizeof(s));
			s.side = side;
			/* Timestamps are written to the microsecond: rounding down keeps each
			 * sample at or before its 60 Hz frame (10.016666, not 10.016667, which
			 * replay would feed one frame late). */
			s.t = floor(k * (1e6 / RATE)) / 1e6;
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
