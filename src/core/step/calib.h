/* SPDX-License-Identifier: MIT */
/* calib.h - calibration maths: the workspace box, rest point and finger ranges of each
 * glove from recorded samples, and the checks that warn about a poor calibration.  Used
 * by `glovepup calibrate`, live (the wizard) and headless (a recorded sweep). */
#ifndef GP_CALIB_H
#define GP_CALIB_H

#include "core/format/config.h"
#include "core/base/err.h"
#include "core/step/glove.h"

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

/* --- calib_io.c: windows, the keys a calibration writes, where keys came from --------- */

#define CALIB_KEYS_MAX 24
#define CALIB_VALUE_MAX 128

/* Parse "T0..T1" (seconds, T0 < T1, both >= 0) into *w; what names the option or @meta
 * key in the error.  GP_EPARSE / GP_ERANGE. */
int calib_window_parse(const char *s, struct calib_window *w, const char *what,
    struct gp_error *err);
/* "T0..T1" in microseconds, rounded outward; returns the length, or -1 when n is too small. */
int calib_window_format(char *buf, size_t n, const struct calib_window *w);

/* Every calibration key, in the order --show prints them: workspace.*, fingers.<side>.*,
 * range.*; NULL past the end. */
const char *calib_key_name(int i);
/* The value of a calibration key in cfg as configuration text ("x y z" or five numbers,
 * 4 decimals).  Returns the length, or -1 for a key that is not a calibration key or a
 * buffer too small. */
int calib_key_value(const struct gp_config *cfg, const char *key, char *buf, size_t n);

/* Keys and values to hand to config_save_keys(): the workspace and finger keys of the
 * gloves r measured, then (with ranges) every range.* key of cfg. */
struct calib_keys {
	int n;
	const char *key[CALIB_KEYS_MAX];
	const char *value[CALIB_KEYS_MAX];
	char text[CALIB_KEYS_MAX][CALIB_VALUE_MAX];
};
void calib_keys_build(const struct calib_result *r, const struct gp_config *cfg, int ranges,
    struct calib_keys *k);

/* For each keys[i], the line of the INI file at path that sets it (0 when the file does
 * not set it), read the way config_load() reads keys (`[section]` + `name`).  The file
 * is read by gp_file_read: GP_EINPUT when it cannot be opened, GP_EINVAL when it is not a
 * regular file, GP_EIO when a read fails. */
int calib_key_lines(const char *path, const char *const *keys, int n, int *line,
    struct gp_error *err);

#endif
