/* SPDX-License-Identifier: MIT */
/* liveclock.c - the live clock (see liveclock.h). */
#include "core/step/liveclock.h"

#include <math.h>

void
lclock_init(struct lclock *c, double t0, double idle_dt)
{
	c->last = c->tau = c->raw = t0;
	c->k = 0.0;
	c->nfit = 0;
	c->s0 = c->s1 = c->s2 = c->sy = c->sky = 0.0;
	c->held = 0;
	c->held_raw = t0;
	c->idle_dt = idle_dt > 0.0 ? idle_dt : 1.0 / 60.0;
	c->idling = 0;
	c->sample_steps = c->idle_steps = 0;
}

int
lclock_arrive(struct lclock *c, int side, double t)
{
	unsigned bit = 1u << (side & 1);
	int flush = (c->held & bit) != 0;

	if (flush)
		return 1;
	if (c->held == 0 || t > c->held_raw)
		c->held_raw = t;
	c->held |= bit;
	return 0;
}

int
lclock_waiting(const struct lclock *c)
{
	return c->held != 0;
}

/* The fit's line: t = a + b k; 0 when it has fewer than two samples. */
static int
line(const struct lclock *c, double *a, double *b)
{
	double d = c->s0 * c->s2 - c->s1 * c->s1;

	if (c->nfit < 2 || !(d > 1e-12))
		return 0;
	*b = (c->s0 * c->sky - c->s1 * c->sy) / d;
	*a = (c->sy - *b * c->s1) / c->s0;
	return *b > 0.0;
}

static void
fit_add(struct lclock *c, double k, double t)
{
	c->s0 = LCLOCK_FORGET * c->s0 + 1.0;
	c->s1 = LCLOCK_FORGET * c->s1 + k;
	c->s2 = LCLOCK_FORGET * c->s2 + k * k;
	c->sy = LCLOCK_FORGET * c->sy + t;
	c->sky = LCLOCK_FORGET * c->sky + k * t;
	c->k = k;
	c->nfit++;
}

/* A new fit at t: sample number 0.  Numbers restart, so the sums stay small. */
static void
fit_restart(struct lclock *c, double t)
{
	c->s0 = c->s1 = c->s2 = c->sy = c->sky = 0.0;
	c->nfit = 0;
	fit_add(c, 0.0, t);
}

double
lclock_step(struct lclock *c, double *at)
{
	double t = c->held_raw, tau = t, a, b, dt;

	if (c->held == 0)
		return -1.0;
	c->held = 0;
	if (c->nfit == 0) {
		fit_restart(c, t);
	} else if (line(c, &a, &b)) {
		/* the sample's number: the next, or the one after a lost sample or two */
		double m = floor((t - c->raw) / b + 0.5), k = c->k + (m < 1.0 ? 1.0 : m);

		if (m <= 3.0 && fabs(t - (a + b * k)) <= LCLOCK_BAND * b) {
			fit_add(c, k, t);
			if (line(c, &a, &b))
				tau = a + b * k;
		} else {
			fit_restart(c, t);
		}
	} else if (t - c->raw > 1e-4 && t - c->raw < LCLOCK_IDLE_GAP) {
		fit_add(c, c->k + 1.0, t);  /* the second sample: the period */
	} else {
		fit_restart(c, t);
	}
	if (tau < c->last)
		tau = c->last;  /* never back: a late sample takes the last step's time */
	dt = tau - c->last;
	c->last = c->tau = tau;
	c->raw = t;
	c->idling = 0;
	c->sample_steps++;
	*at = tau;
	return dt;
}

double
lclock_idle_due(const struct lclock *c)
{
	return c->last + (c->idling ? c->idle_dt : LCLOCK_IDLE_GAP);
}

double
lclock_idle(struct lclock *c, double now, double *at)
{
	double dt;

	if (now < lclock_idle_due(c))
		return -1.0;
	dt = now - c->last;
	c->last = now;
	c->idling = 1;
	c->idle_steps++;
	*at = now;
	return dt;
}
