/* SPDX-License-Identifier: MIT */
/* filter.h - the 1-euro filter (Casiez, Roussel, Vogel, CHI 2012): a low-pass whose cutoff
 * rises with speed, so a still hand is smooth and a moving hand keeps little lag. */
#ifndef GP_FILTER_H
#define GP_FILTER_H

/* Parameters, shared by the channels of one kind. */
struct one_euro_param {
	float mincutoff;  /* Hz: cutoff at rest; lower = smoother, more lag */
	float beta;       /* s / unit: cutoff growth per unit of speed; higher = less lag */
	float dcutoff;    /* Hz: cutoff of the speed estimate */
};

struct one_euro {
	double x, dx;     /* last filtered value and filtered derivative */
	int primed;       /* the first value passes through unchanged */
};

void one_euro_reset(struct one_euro *f);

/* Filter value x arriving dt seconds after the previous one.  dt <= 0 (or not finite)
 * returns the previous output unchanged; mincutoff <= 0 disables filtering. */
double one_euro_step(struct one_euro *f, const struct one_euro_param *p, double x, double dt);

#endif
