/* liveclock.c - the live clock (see liveclock.h). */
#include "core/liveclock.h"

#include <math.h>

void
lclock_init(struct lclock *c, double t0, double idle_dt)
{
	c->last = c->tau = c->raw = t0;
	c->period = 0.0;
	c->nsteps = 0;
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

double
lclock_step(struct lclock *c, double *at)
{
	double t = c->held_raw, tau = t, dt;

	if (c->held == 0)
		return -1.0;
	c->held = 0;
	if (c->nsteps > 0) {
		double gap = t - c->raw;

		if (c->period > 0.0) {
			double pred = c->tau + c->period;

			if (fabs(t - pred) <= LCLOCK_BAND * c->period)
				tau = pred + LCLOCK_GAIN * (t - pred);
			if (fabs(gap - c->period) <= LCLOCK_BAND * c->period)
				c->period += LCLOCK_PERIOD_GAIN * (gap - c->period);
			else if (fabs(t - pred) > LCLOCK_BAND * c->period && c->nsteps > 1 &&
			    gap > 0.0 && gap < LCLOCK_IDLE_GAP)
				c->period = gap;  /* a new rate: learn it again */
		} else if (gap > 0.0 && gap < LCLOCK_IDLE_GAP) {
			c->period = gap;
		}
	}
	if (tau < c->last)
		tau = c->last;  /* never back: a late sample takes the last step's time */
	dt = tau - c->last;
	c->last = c->tau = tau;
	c->raw = t;
	c->nsteps++;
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
