/* SPDX-License-Identifier: MIT */
/* json.h - headless output (docs/trace-format.md §5): one JSON object per frame, with a fixed field
 * order and fixed number formatting, so the same replay prints the same bytes everywhere.
 *
 * Numbers go through numfmt_fixed6, numfmt_fixed's text with 6 decimals, trailing zeros
 * dropped and -0 printed as 0: {"t":0.016667,...,"motion_time":0,"waist":[0,0.7,0],...}. */
#ifndef GP_JSON_H
#define GP_JSON_H

#include <stddef.h>
#include <stdio.h>

#include "core/step/ctl.h"
#include "core/base/err.h"
#include "core/model/skel.h"

/* A frame fits, whatever its names: 512 bytes of fixed part with a CFG_NAME_MAX motion
 * name escaped, and per joint of CTL_MAX_NODES its key, the key copy's slack and 3 numbers. */
#define JSON_FRAME_MAX 65536

/* The longest key text of one joint: ',' "name" with every byte escaped as \u00XX, ':['. */
#define JSON_KEY_MAX (1 + 2 + 6 * (SKEL_NAME_MAX - 1) + 2)
#define JSON_KEY_PAD 32 /* json_frame copies keys 32 bytes at a time */

/* Which joints a frame lists, in output order, with each one's key text escaped once
 * here rather than every frame: key[key_off[i]..key_off[i + 1]) is joint i's
 * ,"name":[ (no comma for the first). */
struct json_sel {
	int n;
	int idx[CTL_MAX_NODES];
	int heading;          /* --heading: a last field "heading" (degrees) after "joints" */
	int key_off[CTL_MAX_NODES + 1];
	char key[CTL_MAX_NODES * JSON_KEY_MAX + JSON_KEY_PAD];
};

/* Parse --joints: "none" (the default), "all" (every joint, End Sites excluded, skeleton
 * order) or NAME,NAME,... (that order; an unknown name is an error naming it). */
int json_select(const struct skel *sk, const char *spec, struct json_sel *sel,
    struct gp_error *err);

/* Format one frame at time t, newline included, into buf: the joints sel lists (made by
 * json_select), at their positions in pose.  Returns the length, or -1 when n is too small
 * (never with JSON_FRAME_MAX).  Allocates nothing. */
int json_frame(char *buf, size_t n, double t, const struct ctl_view *v,
    const struct ctl_pose *pose, const struct json_sel *sel);

/* Frames gathered in one buffer and handed to stdio a chunk at a time: one fwrite per
 * JSON_CHUNK bytes instead of one per frame of a few microseconds. */
#define JSON_CHUNK (1 << 18)
struct json_out {
	FILE *f;
	size_t len;
	int failed;
	char buf[JSON_CHUNK + JSON_FRAME_MAX];
};

void json_out_init(struct json_out *o, FILE *f);
/* Append one frame (json_frame's arguments); writes a full chunk to the file.  Returns 0,
 * or -1 when the write failed; json_out_flush then fails too. */
int json_out_frame(struct json_out *o, double t, const struct ctl_view *v,
    const struct ctl_pose *pose, const struct json_sel *sel);
/* Write what is gathered and fflush the file: 0, or -1 when a write failed. */
int json_out_flush(struct json_out *o);

/* s as a JSON string, quoted, with " \\ and control bytes escaped, to f: for the --json
 * forms of the commands. */
void json_fput_string(FILE *f, const char *s);

#endif
