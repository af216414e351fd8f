/* SPDX-License-Identifier: MIT */
/* demotrace.c - writes data/demo.trace, the trace `glovepup demo` loops: a scripted
 * performance that goes through every control mode and every motion of Table 1 with the
 * default configuration.  Run as `build/rel/tools/demotrace > data/demo.trace`;
 * tests/cli/demo_trace.sh checks the committed file is this program's output.
 *
 * The script is a list of moves.  Each move lasts `dur` seconds and carries each hand
 * linearly by an offset from where it was (metres, user frame) while its fingers ease to
 * the given bends within 0.15 s.  Positions are offsets from the default workspace centre
 * (0, 0.05, -0.65) of glovepup.conf(5): with the default half-size 0.2 m and the default
 * waist box, an offset of 0.17 m on both hands puts the waist point 0.38 m out, past
 * Table 1's 0.3 m, and 0.18 m up or down passes the 1.1 m and 0.3 m height thresholds. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#define RATE 60.0
#define RAMP 0.15

/* bends: thumb index middle ring pinky */
#define STRAIGHT { 0, 0, 0, 0, 0 }
#define INDEX { 0.1f, 0.9f, 0.2f, 0.1f, 0.1f }
#define THUMB { 0.9f, 0.1f, 0.1f, 0.1f, 0.1f }

struct move {
	double dur;
	float d[2][3];       /* offset per hand over the move */
	float bend[2][5];    /* target bends per hand */
	const char *note;    /* a comment line written where the move starts */
};

static const struct move script[] = {
	{ 1.5, { { 0 }, { 0 } }, { STRAIGHT, STRAIGHT }, "rest: position control, both hands leg" },
	{ 0.8, { { -0.06f, 0.08f, 0.04f }, { 0 } }, { STRAIGHT, STRAIGHT }, "left hand alone: left leg steps out" },
	{ 0.8, { { 0.06f, -0.08f, -0.04f }, { 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.5, { { 0 }, { 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.8, { { 0 }, { 0.06f, 0.08f, 0.04f } }, { STRAIGHT, STRAIGHT }, "right hand alone: right leg" },
	{ 0.8, { { 0 }, { -0.06f, -0.08f, -0.04f } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.5, { { 0 }, { 0 } }, { INDEX, INDEX }, "index fingers bent: both hands drive the arms" },
	{ 0.6, { { -0.05f, 0.15f, 0.05f }, { 0.05f, 0.12f, 0.05f } }, { INDEX, INDEX }, NULL },
	{ 0.4, { { 0.04f, -0.04f, 0 }, { -0.04f, 0.04f, 0 } }, { INDEX, INDEX }, NULL },
	{ 0.4, { { -0.04f, 0.04f, 0 }, { 0.04f, -0.04f, 0 } }, { INDEX, INDEX }, NULL },
	{ 0.6, { { 0.05f, -0.15f, -0.05f }, { -0.05f, -0.12f, -0.05f } }, { INDEX, INDEX }, NULL },
	{ 0.5, { { 0 }, { 0 } }, { STRAIGHT, THUMB }, "right thumb bent: sync, right arm and left leg" },
	{ 0.8, { { 0 }, { 0.08f, 0.08f, 0 } }, { STRAIGHT, THUMB }, NULL },
	{ 0.8, { { 0 }, { -0.08f, -0.08f, 0 } }, { STRAIGHT, THUMB }, NULL },
	{ 0.5, { { 0 }, { 0 } }, { THUMB, STRAIGHT }, "left thumb bent: sync, left arm and right leg" },
	{ 0.8, { { -0.08f, 0.08f, 0 }, { 0 } }, { THUMB, STRAIGHT }, NULL },
	{ 0.8, { { 0.08f, -0.08f, 0 }, { 0 } }, { THUMB, STRAIGHT }, NULL },
	{ 0.5, { { 0 }, { 0 } }, { STRAIGHT, STRAIGHT }, "both hands together: waist control and postures" },
	{ 0.5, { { 0.08f, 0, 0 }, { 0.08f, 0, 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.5, { { 0 }, { 0 } }, { STRAIGHT, STRAIGHT }, "held still: waist control stays" },
	{ 1.0, { { -0.16f, 0, 0 }, { -0.16f, 0, 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.5, { { 0.08f, 0, 0.08f }, { 0.08f, 0, 0.08f } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.8, { { 0, 0, -0.16f }, { 0, 0, -0.16f } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.4, { { 0, 0, 0.08f }, { 0, 0, 0.08f } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.6, { { 0, 0.08f, 0 }, { 0, -0.08f, 0 } }, { STRAIGHT, STRAIGHT }, "hands apart: release" },
	{ 0.6, { { 0, -0.08f, 0 }, { 0, 0.08f, 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 1.0, { { 0 }, { 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.85, { { 0.17f, 0, 0 }, { 0.17f, 0, 0 } }, { STRAIGHT, STRAIGHT }, "both right past 0.3 m: step_right" },
	{ 1.5, { { 0 }, { 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.85, { { -0.17f, 0, 0 }, { -0.17f, 0, 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 1.0, { { 0 }, { 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.85, { { -0.17f, 0, 0 }, { -0.17f, 0, 0 } }, { STRAIGHT, STRAIGHT }, "both left: step_left" },
	{ 1.5, { { 0 }, { 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.85, { { 0.17f, 0, 0 }, { 0.17f, 0, 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 1.0, { { 0 }, { 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.85, { { 0, 0, -0.17f }, { 0, 0, -0.17f } }, { STRAIGHT, STRAIGHT }, "both back: step_back" },
	{ 1.5, { { 0 }, { 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.85, { { 0, 0, 0.17f }, { 0, 0, 0.17f } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 1.0, { { 0 }, { 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.9, { { 0, 0.18f, 0 }, { 0, 0.18f, 0 } }, { STRAIGHT, STRAIGHT }, "both up past 1.1 m: jump" },
	{ 1.5, { { 0 }, { 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.9, { { 0, -0.18f, 0 }, { 0, -0.18f, 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 1.0, { { 0 }, { 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.9, { { 0, -0.18f, 0 }, { 0, -0.18f, 0 } }, { STRAIGHT, STRAIGHT }, "both down below 0.3 m: duck" },
	{ 1.5, { { 0 }, { 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.9, { { 0, 0.18f, 0 }, { 0, 0.18f, 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 1.0, { { 0 }, { 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.2, { { 0.14f, 0, 0 }, { 0.14f, 0, 0 } }, { STRAIGHT, STRAIGHT }, "quick out and back: step_right cancelled, played backward" },
	{ 0.2, { { -0.14f, 0, 0 }, { -0.14f, 0, 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 1.5, { { 0 }, { 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.85, { { 0, 0, 0.17f }, { 0, 0, 0.17f } }, { STRAIGHT, STRAIGHT }, "both forward: walk, repeating while held" },
	{ 1.0, { { 0 }, { 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.3, { { 0 }, { 0 } }, { STRAIGHT, INDEX }, "right index bent while walking: the right arm waves" },
	{ 0.5, { { 0 }, { 0, 0.15f, 0 } }, { STRAIGHT, INDEX }, NULL },
	{ 0.4, { { 0 }, { 0.06f, 0, 0 } }, { STRAIGHT, INDEX }, NULL },
	{ 0.4, { { 0 }, { -0.06f, 0, 0 } }, { STRAIGHT, INDEX }, NULL },
	{ 0.5, { { 0 }, { 0, -0.15f, 0 } }, { STRAIGHT, INDEX }, NULL },
	{ 0.6, { { 0 }, { 0 } }, { STRAIGHT, STRAIGHT }, NULL },
	{ 0.85, { { 0, 0, -0.17f }, { 0, 0, -0.17f } }, { STRAIGHT, STRAIGHT }, "hands back: the walk ends" },
	{ 2.0, { { 0 }, { 0 } }, { STRAIGHT, STRAIGHT }, NULL },
};

/* What the demo must show, checked by `glovepup test data/demo.trace` (make check): if a
 * change to the control core stops the demo from reaching a mode or a motion, the check
 * names it. */
static const char *const expects[] = {
	"1.0 control=position L=leg R=leg",
	"2.5 active_leg=L",
	"4.5 active_leg=R",
	"6.5 L=arm R=arm",
	"9.0 L=leg R=sync active_leg=L",
	"11.0 L=sync R=leg active_leg=R",
	"14.0 control=waist L=none R=none",
	"19.5 control=motion motion=step_right playback=forward",
	"23.7 motion=step_left",
	"27.9 motion=step_back",
	"32.5 motion=jump",
	"36.7 motion=duck",
	"39.87 motion=step_right playback=backward",
	"42.5 control=motion motion=walk",
	"44.5 motion=walk R=arm",
	"48.0 control=position motion=none",
};

static const float centre[3] = { 0.0f, 0.05f, -0.65f };

static float
ease(float cur, float target, float step)
{
	return fabsf(target - cur) <= step ? target : cur + (target > cur ? step : -step);
}

static void
line(double t, int side, const float p[3], const float b[5], float wave)
{
	printf("%.4f %c %.3f %.3f %.3f %.0f %.0f %.0f %.2f %.2f %.2f %.2f %.2f\n", t,
	    side ? 'R' : 'L', (double)(centre[0] + p[0]), (double)(centre[1] + p[1]),
	    (double)(centre[2] + p[2]), (double)(wave * (side ? -1.0f : 1.0f)), 0.0,
	    (double)(wave * 0.5f), (double)b[0], (double)b[1], (double)b[2], (double)b[3],
	    (double)b[4]);
}

int
main(void)
{
	float pos[2][3] = { { 0 } }, bend[2][5] = { { 0 } };
	double t = 0.0;
	long k = 0;

	printf("glovepup-trace 1\n# The demo `glovepup demo` loops (made by tools/demotrace.c; "
	    "do not edit by hand).\n@meta device=script rate=60 note=\"every mode and every "
	    "motion\"\n");
	for (size_t m = 0; m < sizeof script / sizeof script[0]; m++) {
		const struct move *mv = &script[m];
		long n = lrint(mv->dur * RATE);
		float from[2][3];

		memcpy(from, pos, sizeof from);
		if (mv->note != NULL)
			printf("# %.1f s: %s\n", t, mv->note);
		for (long i = 1; i <= n; i++) {
			float f = (float)i / (float)n;

			t = (double)++k / RATE;
			for (int h = 0; h < 2; h++) {
				for (int a = 0; a < 3; a++)
					pos[h][a] = from[h][a] + f * mv->d[h][a];
				for (int j = 0; j < 5; j++)
					bend[h][j] = ease(bend[h][j], mv->bend[h][j],
					    (float)(1.0 / (RAMP * RATE)));
				line(t, h, pos[h], bend[h], 10.0f * sinf((float)t));
			}
		}
	}
	for (size_t i = 0; i < sizeof expects / sizeof expects[0]; i++)
		printf("@expect %s\n", expects[i]);
	return 0;
}
