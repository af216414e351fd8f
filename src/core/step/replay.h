/* SPDX-License-Identifier: MIT */
/* replay.h - deterministic replay of a trace (docs/trace-format.md §4): fixed-rate frames, per-hand
 * sample-and-hold, and the @expect checks, independent of any output.
 *
 * Frames: frame k (k = 1, 2, ...) is at t_k = k / replay.rate and advances the core by
 * dt = 1 / rate, so the first frame is at 1/60 s = 0.016667 (docs/trace-format.md §5's example).  The
 * last frame is the first whose time reaches max(last sample, last expectation); a trace
 * with neither still gets one frame.  Before frame k the replayer feeds, per hand, every
 * record with t <= t_k in file order; the latest is that hand's sample (sample-and-hold);
 * a hand with no record yet is absent (NULL).  Times are compared with a 1 ns tolerance, so
 * a decimal time that names a frame (0.1 at 60 Hz is frame 6) falls on it.
 *
 * Expectations: `@expect t` is checked at the first frame with t_k >= t; `@expect t0..t1` at
 * every frame with t0 <= t_k <= t1, and a range that holds no frame is an error.  Each
 * assertion counts once: it passes when it held at every frame it was checked, and the
 * first failing frame is kept for the message.
 *
 * Cost: the expectations are indexed by their first and last frame, and assertions that
 * test the same thing (kind, joint or motion, values, tolerance) are evaluated once per
 * frame for all of them, so checking costs O(frames x distinct assertions active + the
 * assertions), never frames x @expect lines; a trace of 100,000 copies of one range checks
 * one thing per frame. */
#ifndef GP_REPLAY_H
#define GP_REPLAY_H

#include "core/format/config.h"
#include "core/step/ctl.h"
#include "core/base/err.h"
#include "core/model/skel.h"
#include "core/format/trace.h"

/* The core the replayer drives: ctl_step with its model and state in the program; tests
 * may pass a recorder of what was fed. */
typedef void (*replay_step_fn)(void *ctx, const struct glove_sample *const glove[2],
    double dt, struct ctl_pose *pose, struct ctl_view *view);

/* Per assertion, in trace order. */
struct replay_result {
	int joint;          /* TA_JOINT: the skeleton index of the joint; else -1 */
	int failed;         /* it failed at least once */
	double t;           /* time of the first failing frame */
	union {             /* what the core gave at that frame, by the assertion's kind; */
		float v[4];     /* replay_got() words it: a position and its distance; a */
		double d;       /* heading in degrees; an enum value; a motion name (pointing */
		int i;          /* into the model) */
		const char *s;
	} got;
};

struct replay {
	const struct trace *tr;
	double rate, dt;
	long nframes;       /* frames the trace runs for */
	long frame;         /* frames done */
	size_t next;        /* next record to feed */
	struct glove_sample held[2];
	const struct glove_sample *glove[2];
	long (*span)[2];    /* per expectation: first and last frame it is checked at */
	struct replay_result *res;
	/* the index (replay.c): per assertion, what it tests (its predicate), its
	 * neighbours in that predicate's list of active assertions, and whether it is in it;
	 * per predicate, the assertion it is evaluated on, the first of its list and its
	 * neighbours in the list of predicates with active assertions; the expectations in
	 * the order their spans start and end, and how far the frames have gone in each */
	int *pred, *anext, *aprev, *rep, *head, *pnext, *pprev;
	unsigned char *in;
	size_t npred;
	int *by_start, *by_end;
	size_t started, ended;
	int pfirst;
	int check;          /* evaluate expectations (glovepup test) */
};

/* Apply the trace's @config lines to *cfg in file order (config_set), then validate.  An
 * unknown key or a bad value names the trace, line and column of the key. */
int trace_apply_config(const struct trace *tr, struct gp_config *cfg, struct gp_error *err);

/* Prepare a replay of tr at cfg->replay_rate.  sk names the joints @expect may test
 * ("unknown joint name" otherwise, at the trace line and column) and cfg the motions.
 * check = 1 evaluates expectations.  Returns 0 or a gp_code; allocates once. */
int replay_init(struct replay *r, const struct trace *tr, const struct skel *sk,
    const struct gp_config *cfg, int check, struct gp_error *err);
/* Run the next frame: feed the samples, step, check.  Returns 1 after a frame, 0 when the
 * trace is over.  Allocates nothing. */
int replay_frame(struct replay *r, replay_step_fn step, void *ctx, struct ctl_pose *pose,
    struct ctl_view *view);
/* The time of frame k. */
double replay_time(const struct replay *r, long k);
/* Frames assertion i was checked at so far (0: never, as when the replay stopped early). */
long replay_checked(const struct replay *r, size_t i);
/* The words for what assertion i found when it failed: "position", "0.41,1.29,0.39
 * (distance 0.063)", "walk"; in buf (REPLAY_GOT_MAX bytes do). */
#define REPLAY_GOT_MAX 128
const char *replay_got(const struct replay *r, size_t i, char *buf, size_t n);

/* Count assertions that passed and failed. */
void replay_summary(const struct replay *r, int *passed, int *failed);
void replay_free(struct replay *r);

#endif
