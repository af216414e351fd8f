/* json.h - headless output (trace.md §5): one JSON object per frame, with a fixed field
 * order and fixed number formatting, so the same replay prints the same bytes everywhere.
 *
 * Numbers go through numfmt_fixed with 6 decimals, trailing zeros dropped and -0 printed
 * as 0: {"t":0.016667,...,"motion_time":0,"waist":[0,0.7,0],...}. */
#ifndef GP_JSON_H
#define GP_JSON_H

#include <stddef.h>
#include <stdio.h>

#include "core/ctl.h"
#include "core/err.h"
#include "core/skel.h"

#define JSON_FRAME_MAX 16384 /* a frame with every joint of a CTL_MAX_NODES character fits */

/* Which joints a frame lists, in output order. */
struct json_sel {
	int n;
	int idx[CTL_MAX_NODES];
	int heading;          /* --heading: a last field "heading" (degrees) after "joints" */
};

/* Parse --joints: "none" (the default), "all" (every joint, End Sites excluded, skeleton
 * order) or NAME,NAME,... (that order; an unknown name is an error naming it). */
int json_select(const struct skel *sk, const char *spec, struct json_sel *sel,
    struct gp_error *err);

/* Format one frame at time t, newline included, into buf.  Returns the length, or -1 when
 * n is too small (never with JSON_FRAME_MAX).  Allocates nothing. */
int json_frame(char *buf, size_t n, double t, const struct ctl_view *v,
    const struct ctl_pose *pose, const struct skel *sk, const struct json_sel *sel);

/* s as a JSON string, quoted, with " \\ and control bytes escaped, to f: for the --json
 * forms of the commands. */
void json_fput_string(FILE *f, const char *s);

#endif
