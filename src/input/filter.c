/* SPDX-License-Identifier: MIT */
/* filter.c - 1-euro filter.  Each stage is an exponential smoother with
 *   alpha = 1 / (1 + tau / dt),  tau = 1 / (2 pi cutoff),
 * first on the derivative (cutoff dcutoff), then on the value with
 *   cutoff = mincutoff + beta |dx|. */
#include "input/filter.h"

#include <math.h>

void
one_euro_reset(struct one_euro *f)
{
	f->x = 0;
	f->dx = 0;
	f->primed = 0;
}

static double
smooth_alpha(double cutoff, double dt)
{
	double tau = 1.0 / (2.0 * 3.14159265358979323846 * cutoff);

	return 1.0 / (1.0 + tau / dt);
}

double
one_euro_step(struct one_euro *f, const struct one_euro_param *p, double x, double dt)
{
	double dx, cutoff, a;

	if (!isfinite(x))
		return f->x;
	if (!f->primed || !(p->mincutoff > 0)) {
		f->x = x;
		f->dx = 0;
		f->primed = 1;
		return x;
	}
	if (!(dt > 0) || !isfinite(dt))
		return f->x;
	dx = (x - f->x) / dt;
	a = smooth_alpha(p->dcutoff > 0 ? p->dcutoff : 1.0, dt);
	f->dx += a * (dx - f->dx);
	cutoff = p->mincutoff + (p->beta > 0 ? p->beta : 0) * fabs(f->dx);
	a = smooth_alpha(cutoff, dt);
	f->x += a * (x - f->x);
	return f->x;
}
