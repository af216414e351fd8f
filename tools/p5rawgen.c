/* SPDX-License-Identifier: MIT */
/* p5rawgen.c - writes traces with raw P5 lines made by the test simulator
 * (tests/input/p5_sim.h): real feature and input reports for a scripted right-hand pose,
 * for the raw-line replay tests (tests/cli/p5_raw.sh, tests/traces/p5-raw.trace).
 *   usage: p5rawgen raw|truth > FILE
 * raw: each report's raw line beside a decoded line that is deliberately not the pose (the
 * position 10 cm low, the fingers straight: an old driver's mistake), so replay can tell
 * which one it used.  truth: the simulator's pose itself as decoded lines, no raw lines.
 * The left hand holds still in both, as decoded lines only.  Both carry the same @expect
 * lines: the truth trace and the decoded raw lines pass them, the decoded lines of the raw
 * trace (replay --raw ignore) do not. */
#include <stdio.h>
#include <string.h>

#include "core/format/trace.h"
#include "../tests/input/p5_sim.h"

#define RATE 40.0      /* reports per second, about the P5's */
#define HOLD 1.0       /* seconds from one pose to the next */
#define RAMP 0.3       /* of which the move takes the first RAMP seconds */
#define F9 "090403"
#define F6 "06ededb31d4f"

struct pose {
	double ypr[3];     /* degrees, tower frame */
	double t[3];       /* metres, tower frame (z away from the tower) */
	unsigned fing[5];  /* 0..63, thumb index middle ring pinky */
};

/* The hand bends its index (arm mode) and straightens it only at rest: a leg is never
 * moved, so what the legs hold does not depend on when the filtered bend crosses the
 * threshold, and the whole character can be compared with the pose trace. */
static const struct pose script[] = {
	{ { 0, 0, 0 }, { 0.0, 0.05, 0.65 }, { 0, 0, 0, 0, 0 } },
	{ { 0, 0, 0 }, { 0.0, 0.05, 0.65 }, { 6, 58, 12, 6, 6 } },
	{ { 0, 0, 0 }, { 0.08, 0.15, 0.55 }, { 6, 58, 12, 6, 6 } },
	{ { 10, -5, 5 }, { -0.04, 0.2, 0.5 }, { 6, 58, 12, 6, 6 } },
	{ { 0, 0, 0 }, { 0.0, 0.05, 0.65 }, { 6, 58, 12, 6, 6 } },
	{ { 0, 0, 0 }, { 0.0, 0.05, 0.65 }, { 0, 2, 0, 0, 0 } },
};

/* The pose at t: a linear move from the previous scripted pose, then a hold. */
static void
pose_at(double t, struct pose *p)
{
	long i = (long)(t / HOLD);
	const struct pose *a = &script[i > 0 ? i - 1 : 0], *b = &script[i];
	double u = fmin(1.0, (t - (double)i * HOLD) / RAMP);

	for (int k = 0; k < 3; k++) {
		p->ypr[k] = a->ypr[k] + u * (b->ypr[k] - a->ypr[k]);
		p->t[k] = a->t[k] + u * (b->t[k] - a->t[k]);
	}
	for (int f = 0; f < 5; f++)
		p->fing[f] = (unsigned)lround(a->fing[f] + u * ((double)b->fing[f] - a->fing[f]));
}

static void
hex(const uint8_t *b, size_t n, char *out)
{
	static const char d[] = "0123456789abcdef";

	for (size_t i = 0; i < n; i++) {
		out[2 * i] = d[b[i] >> 4];
		out[2 * i + 1] = d[b[i] & 15];
	}
	out[2 * n] = '\0';
}

/* The user frame mirrors z (S = diag(1, 1, -1)): S Ry(a) Rx(b) Rz(c) S is
 * Ry(-a) Rx(-b) Rz(c), so yaw and pitch change sign and roll stays. */
static void
user_sample(const struct pose *p, double t, struct glove_sample *s)
{
	memset(s, 0, sizeof(*s));
	s->side = GLOVE_R;
	s->t = t;
	s->flags = GLOVE_TRACKED;
	s->pos[0] = (float)p->t[0];
	s->pos[1] = (float)p->t[1];
	s->pos[2] = (float)-p->t[2];
	s->ypr[0] = (float)(-p->ypr[0] * DEG);
	s->ypr[1] = (float)(-p->ypr[1] * DEG);
	s->ypr[2] = (float)(p->ypr[2] * DEG);
	for (int f = 0; f < 5; f++)
		s->bend[f] = (float)p->fing[f] / 63.0f;
}

static void
put_raw(const struct pose *p, double t, int first)
{
	static const int leds[4] = { 0, 3, 4, 5 };
	char text[TRACE_LINE_MAX], buf[TRACE_LINE_MAX];
	struct sim s;
	uint8_t b[24];
	size_t o = 0;
	int n;

	sim_init(&s, 1);
	sim_pose(&s, p->ypr[0] * DEG, p->ypr[1] * DEG, p->ypr[2] * DEG, p->t[0], p->t[1],
	    p->t[2]);
	sim_report(&s, leds, NULL, b);
	sim_fingers(b, p->fing);
	if (first)
		o = (size_t)snprintf(text, sizeof(text), "%s %s %s ", F9, f12_hex, F6);
	hex(b, sizeof(b), text + o);
	n = trace_format_raw(buf, sizeof(buf), GLOVE_R, t, "p5", text);
	if (n > 0)
		fwrite(buf, 1, (size_t)n, stdout);
}

static void
put_sample(const struct glove_sample *s)
{
	char buf[TRACE_LINE_MAX];
	int n = trace_format_sample(buf, sizeof(buf), s);

	if (n > 0)
		fwrite(buf, 1, (size_t)n, stdout);
}

int
main(int argc, char **argv)
{
	int raw = argc == 2 && strcmp(argv[1], "raw") == 0;
	long n = (long)(sizeof(script) / sizeof(script[0]) * HOLD * RATE);
	struct glove_sample left = { .side = GLOVE_L, .flags = GLOVE_TRACKED,
		.pos = { 0.0f, 0.05f, -0.65f } };

	if (argc != 2 || (!raw && strcmp(argv[1], "truth") != 0)) {
		fputs("usage: p5rawgen raw|truth > FILE\n", stderr);
		return 2;
	}
	printf("glovepup-trace 1\n# made by tools/p5rawgen %s: the right hand's P5 reports from "
	    "the test simulator\n@meta device=p5 rate=40\n", argv[1]);
	/* what the simulated pose makes the character do: the joint and waist positions are
	 * those of replaying the truth trace; a replay of the raw lines must meet them within
	 * the quantisation error (a few millimetres at 0.6 m) */
	printf("@expect 0.9 L=leg R=leg\n"
	    "@expect 1.5..4.95 R=arm\n"
	    "@expect 1.9 joint.RightHand=0.225,0.9,0.05~0.01\n"
	    "@expect 2.9 joint.RightHand=0.415,1.25,0.275~0.01\n"
	    "@expect 3.9 joint.RightHand=0.13,1.425,0.3875~0.01 waist=-0.045,0.90625,0.16875~0.01\n"
	    "@expect 5.9 R=leg joint.RightHand=0.259,0.878,0.052~0.01\n");
	put_sample(&left);
	for (long k = 0; k < n; k++) {
		double t = (double)k / RATE;
		struct glove_sample s;
		struct pose p;

		pose_at(t, &p);
		user_sample(&p, t, &s);
		if (raw) {
			s.pos[1] -= 0.1f;
			memset(s.bend, 0, sizeof(s.bend));
		}
		put_sample(&s);
		if (raw)
			put_raw(&p, t, k == 0);
	}
	return 0;
}
