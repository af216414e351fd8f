/* SPDX-License-Identifier: MIT */
/* calib.c - workspace boxes, rest points and finger ranges from recorded samples.
 *
 * Robustness: every extreme is a percentile, never a min or max, so a tracking glitch
 * (one LED reflected, a sample from across the room) moves the box only if it lasts
 * longer than (100 - hi_pct)% of the sweep.  Percentiles interpolate linearly between
 * order statistics, so the result varies continuously with the data. */
#include "core/step/calib.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const side_name[2] = { "left", "right" };
static const char *const finger_name[FINGER_COUNT] = {
	"thumb", "index", "middle", "ring", "pinky"
};
static const char *const axis_name = "xyz";

void
calib_opts_default(struct calib_opts *o)
{
	o->lo_pct = 2.0f;
	o->hi_pct = 98.0f;
	o->min_size = 0.08f;
	o->max_size = 1.2f;
	o->off_centre = 0.25f;
	o->min_finger_range = 0.1f;
}

static int
cmp_float(const void *a, const void *b)
{
	float x = *(const float *)a, y = *(const float *)b;

	return (x > y) - (x < y);
}

float
calib_percentile(const float *v, int n, float p, float *scratch)
{
	double pos;
	int i;

	if (n <= 0)
		return 0.0f;
	memcpy(scratch, v, (size_t)n * sizeof(*v));
	qsort(scratch, (size_t)n, sizeof(*scratch), cmp_float);
	if (p <= 0.0f)
		return scratch[0];
	if (p >= 100.0f)
		return scratch[n - 1];
	pos = (double)p / 100.0 * (n - 1);
	i = (int)pos;
	if (i >= n - 1)
		return scratch[n - 1];
	return (float)(scratch[i] + (pos - i) * (scratch[i + 1] - scratch[i]));
}

static int
in_window(const struct calib_window *w, double t)
{
	return w != NULL && w->from < w->to && t >= w->from && t <= w->to;
}

static void warn(struct calib_result *r, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

static void
warn(struct calib_result *r, const char *fmt, ...)
{
	va_list ap;

	if (r->nwarnings >= CALIB_MAX_WARNINGS)
		return;
	va_start(ap, fmt);
	vsnprintf(r->warning[r->nwarnings++], CALIB_WARNING_MAX, fmt, ap);
	va_end(ap);
}

/* Gather one channel of one glove over a window into buf; returns the count. */
static int
gather(const struct glove_sample *s, int n, int side, const struct calib_window *w,
    int need_pos, int channel, float *buf)
{
	int k = 0;

	for (int i = 0; i < n; i++) {
		if (s[i].side != side || !in_window(w, s[i].t))
			continue;
		if (s[i].flags & GLOVE_DISCONNECTED)
			continue;
		if (need_pos && (s[i].flags & GLOVE_POS_LOST))
			continue;
		buf[k++] = channel < 3 ? s[i].pos[channel] : s[i].bend[channel - 3];
	}
	return k;
}

static void
side_workspace(const struct glove_sample *s, int n, int side, const struct calib_window *rest,
    const struct calib_window *sweep, const struct calib_opts *o, float *buf, float *scratch,
    struct calib_result *out)
{
	for (int a = 0; a < 3; a++) {
		int k = gather(s, n, side, sweep, 1, a, buf);

		if (k < 10)
			return;
		out->workspace[side].min[a] = calib_percentile(buf, k, o->lo_pct, scratch);
		out->workspace[side].max[a] = calib_percentile(buf, k, o->hi_pct, scratch);
		out->nsamples[side] = k;
		k = gather(s, n, side, rest, 1, a, buf);
		/* without a rest window the box centre is the rest point */
		out->rest[side][a] = k > 0 ? calib_percentile(buf, k, 50.0f, scratch) :
		    0.5f * (out->workspace[side].min[a] + out->workspace[side].max[a]);
	}
	out->have_workspace[side] = 1;
}

static int
side_fingers(const struct glove_sample *s, int n, int side, const struct calib_window *w,
    const struct calib_opts *o, float *buf, float *scratch, struct calib_result *out,
    struct gp_error *err)
{
	for (int f = 0; f < FINGER_COUNT; f++) {
		int k = gather(s, n, side, w, 0, 3 + f, buf);
		float lo, hi;

		if (k < 10)
			return GP_OK;
		lo = calib_percentile(buf, k, o->lo_pct, scratch);
		hi = calib_percentile(buf, k, o->hi_pct, scratch);
		if (hi - lo < o->min_finger_range)
			return gp_error_set(err, GP_ERANGE, NULL, 0, 0,
			    "%s %s finger: its bend only spans %.3f..%.3f; open the hand fully, then "
			    "make a full fist, and try again", side_name[side], finger_name[f], lo, hi);
		out->finger_min[side][f] = lo;
		out->finger_max[side][f] = hi;
	}
	out->have_fingers[side] = 1;
	return GP_OK;
}

int
calib_compute(const struct glove_sample *s, int n, const struct calib_window *rest,
    const struct calib_window *sweep, const struct calib_window *fingers,
    const struct calib_opts *o, struct calib_result *out, struct gp_error *err)
{
	float *buf, *scratch;
	int rc = GP_OK;

	memset(out, 0, sizeof(*out));
	if (n <= 0)
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "no samples to calibrate from");
	buf = malloc((size_t)n * sizeof(*buf));
	scratch = malloc((size_t)n * sizeof(*scratch));
	if (buf == NULL || scratch == NULL) {
		free(buf);
		free(scratch);
		return gp_error_set(err, GP_ENOMEM, NULL, 0, 0, "out of memory");
	}
	for (int side = 0; side < 2 && rc == GP_OK; side++) {
		side_workspace(s, n, side, rest, sweep, o, buf, scratch, out);
		rc = side_fingers(s, n, side, fingers, o, buf, scratch, out, err);
	}
	free(buf);
	free(scratch);
	if (rc == GP_OK && !out->have_workspace[0] && !out->have_workspace[1] &&
	    !out->have_fingers[0] && !out->have_fingers[1])
		rc = gp_error_set(err, GP_EINVAL, NULL, 0, 0,
		    "no glove has enough tracked samples (10 or more) in the calibration windows");
	return rc;
}

static void
check_box(const struct calib_opts *o, int side, const struct calib_result *r_in,
    struct calib_result *r)
{
	const struct cfg_box *b = &r_in->workspace[side];
	char what[48];

	for (int a = 0; a < 3; a++) {
		float size = b->max[a] - b->min[a];
		float half = 0.5f * size, c = 0.5f * (b->max[a] + b->min[a]);

		snprintf(what, sizeof(what), "%s glove, %c axis", side_name[side], axis_name[a]);
		if (size < o->min_size)
			warn(r, "%s: workspace too small (%.3f m, below %.3f m): sweep a larger volume",
			    what, size, o->min_size);
		else if (size > o->max_size)
			warn(r, "%s: workspace too large (%.3f m, above %.3f m): was the tracking lost?",
			    what, size, o->max_size);
		if (half > 0.0f && fabsf(r_in->rest[side][a] - c) > o->off_centre * half)
			warn(r, "%s: rest point off centre (%+.3f m from the box centre, half-size %.3f m)",
			    what, r_in->rest[side][a] - c, half);
	}
}

static int
boxes_overlap(const struct cfg_box *a, const struct cfg_box *b)
{
	for (int k = 0; k < 3; k++)
		if (a->max[k] <= b->min[k] || b->max[k] <= a->min[k])
			return 0;
	return 1;
}

static void
check_table(const struct gp_config *cfg, struct calib_result *r)
{
	const struct cfg_box *w = &cfg->range_waist;

	for (int i = 0; i < cfg->nmotions; i++) {
		const struct cfg_motion *m = &cfg->motion[i];
		int a = m->axis;

		if (m->gesture)
			continue;  /* a hand speed, not a waist threshold */
		/* a condition is reachable only if its threshold lies strictly inside the box */
		if (m->value <= w->min[a] || m->value >= w->max[a])
			warn(r, "motion %s: its threshold %c %s %.3f m lies outside the waist box "
			    "(%.3f .. %.3f m): it can never trigger", m->name, axis_name[a],
			    m->op == CFG_OP_GT ? ">" : "<", m->value, w->min[a], w->max[a]);
	}
}

/* With ranges taken at the 2nd/98th percentiles the normalised maximum is always >= 1,
 * so "reaches bend_on" is judged by how long: a finger that is above bend_on in under 5%
 * of the fingers step (a spike, or a fist held for a blink) will not switch modes
 * reliably.  Gloves without a measured range are judged with the configured one. */
static void
check_fingers(const struct gp_config *cfg, const struct glove_sample *s, int n,
    const struct calib_window *w, struct calib_result *r)
{
	for (int side = 0; side < 2; side++) {
		for (int f = 0; f < FINGER_COUNT; f++) {
			float lo = r->have_fingers[side] ? r->finger_min[side][f] : cfg->finger_min[side][f];
			float hi = r->have_fingers[side] ? r->finger_max[side][f] : cfg->finger_max[side][f];
			int total = 0, above = 0;

			if (hi <= lo)
				continue;
			for (int i = 0; i < n; i++) {
				if (s[i].side != side || !in_window(w, s[i].t) ||
				    (s[i].flags & GLOVE_DISCONNECTED))
					continue;
				total++;
				above += (s[i].bend[f] - lo) / (hi - lo) >= cfg->bend_on;
			}
			if (total >= 10 && above * 20 < total)
				warn(r, "%s %s finger never reaches bend_on %.2f for long (%d%% of the "
				    "fingers step): it cannot switch modes reliably", side_name[side],
				    finger_name[f], cfg->bend_on, 100 * above / total);
		}
	}
}

void
calib_check(const struct gp_config *cfg, const struct calib_opts *o,
    const struct glove_sample *s, int n, const struct calib_window *fingers,
    struct calib_result *r)
{
	for (int side = 0; side < 2; side++)
		if (r->have_workspace[side])
			check_box(o, side, r, r);
	if (r->have_workspace[0] && r->have_workspace[1] &&
	    boxes_overlap(&r->workspace[0], &r->workspace[1]))
		warn(r, "hand workspaces overlap: the left and right boxes intersect; fine with one "
		    "tower per glove, a problem when both gloves share one tower");
	check_table(cfg, r);
	check_fingers(cfg, s, n, fingers, r);
}

void
calib_apply(const struct calib_result *r, struct gp_config *cfg)
{
	for (int side = 0; side < 2; side++) {
		if (r->have_workspace[side])
			cfg->workspace[side] = r->workspace[side];
		if (r->have_fingers[side]) {
			memcpy(cfg->finger_min[side], r->finger_min[side], sizeof(cfg->finger_min[side]));
			memcpy(cfg->finger_max[side], r->finger_max[side], sizeof(cfg->finger_max[side]));
		}
	}
}
