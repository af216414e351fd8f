/* calib.h - calibration maths: the workspace box, rest point and finger ranges of each
 * glove from recorded samples, and the checks that warn about a poor calibration.  Used
 * by `glovepup calibrate`, live (the wizard) and headless (a recorded sweep). */
#ifndef GP_CALIB_H
#define GP_CALIB_H

#include "core/config.h"
#include "core/err.h"
#include "core/glove.h"

#define CALIB_MAX_WARNINGS 24
#define CALIB_WARNING_MAX 160

struct calib_opts {
	float lo_pct, hi_pct;     /* robust extremes, percent: 2 and 98 by default */
	float min_size;           /* m: a workspace axis smaller than this is too small (0.08) */
	float max_size;           /* m: larger than this is too large (1.2) */
	float off_centre;         /* fraction of the half-extent the rest may sit off centre (0.25) */
	float min_finger_range;   /* a finger whose raw range is below this is refused (0.1) */
};

/* One calibration step's time window, seconds; from >= to means "not recorded". */
struct calib_window { double from, to; };

struct calib_result {
	int have_workspace[2];    /* per glove: a box was measured */
	struct cfg_box workspace[2];
	float rest[2][3];
	int have_fingers[2];
	float finger_min[2][FINGER_COUNT], finger_max[2][FINGER_COUNT];
	int nsamples[2];          /* tracked samples used for the box */
	int nwarnings;
	char warning[CALIB_MAX_WARNINGS][CALIB_WARNING_MAX];
};

void calib_opts_default(struct calib_opts *o);

/* The p-th percentile (0..100) of n values, by linear interpolation between order
 * statistics; scratch must hold n floats (the values are not modified).  0 for n == 0. */
float calib_percentile(const float *v, int n, float p, float *scratch);

/* Compute a calibration from samples (any order, both gloves mixed).  Samples with
 * position lost are ignored for the workspace; the rest point is the median over the rest
 * window, the box the percentile extremes over the sweep window, the finger ranges the
 * percentile extremes of the raw bends over the fingers window.  A degenerate finger
 * range is an error naming the glove and finger.  Allocates scratch, frees it. */
int calib_compute(const struct glove_sample *s, int n, const struct calib_window *rest,
    const struct calib_window *sweep, const struct calib_window *fingers,
    const struct calib_opts *o, struct calib_result *out, struct gp_error *err);

/* Add the warnings of issue 8 to r: a workspace too small or too large, hand workspaces
 * overlapping, a rest point off centre, motion-table thresholds outside the waist box, and
 * fingers that never reach bend_on in the fingers window (given the same samples). */
void calib_check(const struct gp_config *cfg, const struct calib_opts *o,
    const struct glove_sample *s, int n, const struct calib_window *fingers,
    struct calib_result *r);

/* Copy a result's boxes and finger ranges into a configuration. */
void calib_apply(const struct calib_result *r, struct gp_config *cfg);

#endif
