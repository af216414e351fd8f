/* SPDX-License-Identifier: MIT */
/* json.c - the JSON Lines frame of docs/trace-format.md §5, formatted by hand into a caller buffer
 * (about 150 numbers a frame with every joint: snprintf would dominate the replay), and
 * the chunked writer headless replay sends the frames through. */
#include "output/json.h"

#include <stdio.h>
#include <string.h>

#include "core/base/numfmt.h"

/* Room left check: every append below writes at most `need` bytes. */
#define ROOM(o, need) ((o) + (need) <= n)

/* A JSON string: quotes, and \" \\ and control bytes escaped. */
static size_t
put_str(char *buf, size_t o, const char *s)
{
	static const char hex[] = "0123456789abcdef";

	buf[o++] = '"';
	for (; *s != '\0'; s++) {
		unsigned char c = (unsigned char)*s;

		if (c == '"' || c == '\\') {
			buf[o++] = '\\';
			buf[o++] = (char)c;
		} else if (c < 0x20) {
			memcpy(buf + o, "\\u00", 4);
			buf[o + 4] = hex[c >> 4];
			buf[o + 5] = hex[c & 15];
			o += 6;
		} else {
			buf[o++] = (char)c;
		}
	}
	buf[o++] = '"';
	return o;
}

static size_t
put_lit(char *buf, size_t o, const char *s)
{
	size_t l = strlen(s);

	memcpy(buf + o, s, l);
	return o + l;
}

/* Inline: it is the loop body of 50 joints a frame. */
static inline __attribute__((always_inline)) size_t
put_vec(char *buf, size_t o, const float v[3])
{
	o += (size_t)numfmt_fixed6(buf + o, v[0]);
	buf[o++] = ',';
	o += (size_t)numfmt_fixed6(buf + o, v[1]);
	buf[o++] = ',';
	o += (size_t)numfmt_fixed6(buf + o, v[2]);
	buf[o++] = ']';
	return o;
}

/* "key":"value", with the key written as a literal (no escaping needed). */
static size_t
put_field(char *buf, size_t o, const char *key, const char *val)
{
	o = put_lit(buf, o, key);
	return put_str(buf, o, val);
}

int
json_frame(char *buf, size_t n, double t, const struct ctl_view *v,
    const struct ctl_pose *pose, const struct json_sel *sel)
{
	static const char *const leg[3] = { "none", "L", "R" };
	size_t o = 0;
	int al = v->active_leg >= -1 && v->active_leg <= 1 ? v->active_leg + 1 : 0;

	/* fixed part: names are short, the motion name at most 6 * CFG_NAME_MAX escaped */
	if (!ROOM(o, 512 + 6 * strlen(v->motion_name)))
		return -1;
	o = put_lit(buf, o, "{\"t\":");
	o += (size_t)numfmt_fixed6(buf + o, t);
	o = put_field(buf, o, ",\"control\":", ctl_family_name(v->family));
	o = put_field(buf, o, ",\"L\":", ctl_hand_name(v->hand[0]));
	o = put_field(buf, o, ",\"R\":", ctl_hand_name(v->hand[1]));
	o = put_field(buf, o, ",\"active_leg\":", leg[al]);
	o = put_field(buf, o, ",\"motion\":", v->motion_name);
	o = put_field(buf, o, ",\"playback\":", ctl_playback_name(v->playback));
	o = put_lit(buf, o, ",\"motion_time\":");
	o += (size_t)numfmt_fixed6(buf + o, v->motion_time);
	o = put_lit(buf, o, ",\"waist\":[");
	o = put_vec(buf, o, v->waist);
	o = put_lit(buf, o, ",\"root\":[");
	o = put_vec(buf, o, v->root);
	o = put_lit(buf, o, ",\"joints\":{");
	/* one room check for every joint: its key, 3 numbers and their punctuation, then the
	 * slack of the last key copy and the closing "}}\n" */
	if (!ROOM(o, (size_t)sel->key_off[sel->n] + (size_t)sel->n * (3 * NUMFMT_MAX + 4) +
	    JSON_KEY_PAD + 3))
		return -1;
	for (int i = 0; i < sel->n; i++) {
		const char *key = sel->key + sel->key_off[i];
		size_t klen = (size_t)(sel->key_off[i + 1] - sel->key_off[i]);

		/* a fixed-size copy is two moves; the key buffer and the room allow the slack */
		if (klen <= JSON_KEY_PAD)
			memcpy(buf + o, key, JSON_KEY_PAD);
		else
			memcpy(buf + o, key, klen);
		o = put_vec(buf, o + klen, pose->wpos[sel->idx[i]]);
	}
	/* The heading (degrees, as its assertion takes it), asked for with --heading, comes
	 * after the fields the trace format fixes, which end the line otherwise (the room
	 * checked above covers the closing; this is the heading's). */
	if (sel->heading) {
		if (!ROOM(o, 16 + NUMFMT_MAX))
			return -1;
		o = put_lit(buf, o, "},\"heading\":");
		o += (size_t)numfmt_fixed6(buf + o, v->heading * (180.0 / 3.14159265358979323846));
		o = put_lit(buf, o, "}\n");
	} else {
		o = put_lit(buf, o, "}}\n");
	}
	return (int)o;
}

/* Joint sel->n's key text, escaped, after the others. */
static void
add_key(struct json_sel *sel, const char *name)
{
	size_t o = (size_t)sel->key_off[sel->n];

	if (sel->n > 0)
		sel->key[o++] = ',';
	o = put_str(sel->key, o, name);
	sel->key[o++] = ':';
	sel->key[o++] = '[';
	sel->key_off[sel->n + 1] = (int)o;
}

static void
add_joint(struct json_sel *sel, const struct skel *sk, int j)
{
	sel->idx[sel->n] = j;
	add_key(sel, sk->name[j]);
	sel->n++;
}

static int
select_one(const struct skel *sk, const char *name, size_t len, struct json_sel *sel,
    struct gp_error *err)
{
	char nm[SKEL_NAME_MAX];
	int j;

	if (len == 0 || len >= sizeof(nm))
		return gp_error_set(err, GP_ENOENT, NULL, 0, 0, "--joints: empty or overlong "
		    "joint name");
	memcpy(nm, name, len);
	nm[len] = '\0';
	j = skel_find(sk, nm);
	if (j < 0)
		return gp_error_set(err, GP_ENOENT, NULL, 0, 0, "--joints: unknown joint name '%s'",
		    nm);
	if (sel->n >= CTL_MAX_NODES)
		return gp_error_set(err, GP_ELIMIT, NULL, 0, 0, "--joints: more than %d names",
		    CTL_MAX_NODES);
	add_joint(sel, sk, j);
	return 0;
}

int
json_select(const struct skel *sk, const char *spec, struct json_sel *sel,
    struct gp_error *err)
{
	sel->n = 0;
	sel->heading = 0;
	sel->key_off[0] = 0;
	memset(sel->key, 0, sizeof(sel->key)); /* the slack json_frame copies is defined */
	if (spec == NULL || strcmp(spec, "none") == 0)
		return 0;
	if (strcmp(spec, "all") == 0) {
		for (int i = 0; i < sk->n && sel->n < CTL_MAX_NODES; i++)
			if (!sk->is_end[i])
				add_joint(sel, sk, i);
		return 0;
	}
	for (const char *s = spec;;) {
		const char *c = strchr(s, ',');
		size_t len = c != NULL ? (size_t)(c - s) : strlen(s);
		int rc = select_one(sk, s, len, sel, err);

		if (rc != 0)
			return rc;
		if (c == NULL)
			return 0;
		s = c + 1;
	}
}

void
json_out_init(struct json_out *o, FILE *f)
{
	o->f = f;
	o->len = 0;
	o->failed = 0;
}

static int
out_write(struct json_out *o)
{
	size_t len = o->len;

	o->len = 0;
	if (len != 0 && fwrite(o->buf, 1, len, o->f) != len)
		o->failed = 1;
	return o->failed ? -1 : 0;
}

int
json_out_frame(struct json_out *o, double t, const struct ctl_view *v,
    const struct ctl_pose *pose, const struct json_sel *sel)
{
	int n = json_frame(o->buf + o->len, sizeof(o->buf) - o->len, t, v, pose, sel);

	if (n < 0) { /* never with JSON_FRAME_MAX of room; a failure, never a silent cut */
		o->failed = 1;
		return -1;
	}
	o->len += (size_t)n;
	return o->len >= JSON_CHUNK ? out_write(o) : 0;
}

int
json_out_flush(struct json_out *o)
{
	int rc = out_write(o);

	return fflush(o->f) != 0 || rc != 0 || ferror(o->f) ? -1 : 0;
}

void
json_fput_string(FILE *f, const char *s)
{
	fputc('"', f);
	for (; *s != '\0'; s++) {
		unsigned char c = (unsigned char)*s;

		if (c == '"' || c == '\\')
			fprintf(f, "\\%c", c);
		else if (c < 0x20)
			fprintf(f, "\\u%04x", c);
		else
			fputc(c, f);
	}
	fputc('"', f);
}
