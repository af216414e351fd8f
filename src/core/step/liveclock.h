/* SPDX-License-Identifier: MIT */
/* liveclock.h - the live clock (docs/clock.md): when the terminal's live loop steps the
 * control core, and with which time, for samples that arrive as they please.
 *
 * Each sample is stepped as it arrives, with dt the time since the previous step, so a
 * report reaches the pose (and the VMC stream) at once and no sample is held over a frame
 * or repeated.  Samples of the other hand that come with it (one VMC datagram, one poll of
 * the P5 towers) join its step; a second sample of a hand already waiting first steps the
 * ones waiting.
 *
 * A sample's time is when it arrived, which a USB or network path jitters by milliseconds.
 * The step time is that arrival time with the jitter taken out: a regular source's
 * arrivals are fitted, by least squares, with a line over their sample numbers (each
 * sample's weight decaying by LCLOCK_FORGET a sample, so the fit follows a drifting
 * clock), and a sample's step time is the line's value at its number.  A sample that
 * comes a whole period or two late counts as the next-but-one (a report lost); one too
 * far from the line (LCLOCK_BAND periods: the first samples, a rate change, a gap, a
 * burst after a stall) starts a new fit and takes its own time.  Step times never go
 * back.
 *
 * With no sample for LCLOCK_IDLE_GAP seconds (a gamepad held still, a sender that
 * paused), the loop steps on its own at the fixed rate with the samples held, so clips
 * play on and a lost glove is seen.
 *
 * Pure: no clock is read here; times are the caller's, in seconds.  Nothing allocates. */
#ifndef GP_LIVECLOCK_H
#define GP_LIVECLOCK_H

#define LCLOCK_FORGET 0.98    /* a sample's weight in the fit, one sample later */
#define LCLOCK_BAND 0.35      /* an arrival within this fraction of a period of the line
                               * is smoothed; beyond it, a new fit starts */
#define LCLOCK_IDLE_GAP 0.1   /* seconds without a sample before idle steps start */

struct lclock {
	double last;      /* time of the last step (sample or idle) */
	double tau;       /* step time of the last sample step */
	double raw;       /* arrival time of the last sample step */
	double k;         /* the last sample's number in the fit */
	int nfit;         /* samples in the fit (0: none yet) */
	double s0, s1, s2, sy, sky;  /* the fit's weighted sums: 1, k, k^2, t, k t */
	unsigned held;    /* sides (bit 1 << side) waiting for a step */
	double held_raw;  /* the latest arrival among them */
	double idle_dt;   /* idle steps' interval: 1 / the fixed rate */
	int idling;       /* the last step was an idle one */
	long sample_steps, idle_steps;
};

/* Start at time t0 (the first poll's), idle steps every idle_dt seconds. */
void lclock_init(struct lclock *c, double t0, double idle_dt);

/* A sample of side arrives at time t.  Returns 1 when the samples waiting must be stepped
 * before this one is taken (call lclock_step, step, then take it), else 0.  Either way,
 * the sample is counted as waiting once this returns 0 or lclock_step was called. */
int lclock_arrive(struct lclock *c, int side, double t);

/* The step for the samples waiting: returns its time in *at and its dt (>= 0: 0 only when
 * a late sample's time is not after the last step, which then takes it without moving
 * time).  0 waiting: returns -1. */
double lclock_step(struct lclock *c, double *at);

/* Whether samples are waiting. */
int lclock_waiting(const struct lclock *c);

/* When the next idle step is due (a time on the caller's clock). */
double lclock_idle_due(const struct lclock *c);

/* An idle step at time now, if due: returns its dt and the time in *at, or -1. */
double lclock_idle(struct lclock *c, double now, double *at);

#endif
