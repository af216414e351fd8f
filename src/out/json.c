/* json.c - the JSON Lines frame of trace.md §5, formatted by hand into a caller buffer
 * (about 150 numbers a frame with every joint: snprintf would dominate the replay). */
#include "out/json.h"

#include <stdio.h>
#include <string.h>

#include "core/numfmt.h"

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

static size_t
put_vec(char *buf, size_t o, const float v[3])
{
	buf[o++] = '[';
	for (int i = 0; i < 3; i++) {
		o += (size_t)numfmt_fixed(buf + o, v[i], 6);
		buf[o++] = i < 2 ? ',' : ']';
	}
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
    const struct ctl_pose *pose, const struct skel *sk, const struct json_sel *sel)
{
	static const char *const leg[3] = { "none", "L", "R" };
	size_t o = 0;
	int al = v->active_leg >= -1 && v->active_leg <= 1 ? v->active_leg + 1 : 0;

	/* fixed part: names are short, the motion name at most 6 * CFG_NAME_MAX escaped */
	if (!ROOM(o, 512 + 6 * strlen(v->motion_name)))
		return -1;
	o = put_lit(buf, o, "{\"t\":");
	o += (size_t)numfmt_fixed(buf + o, t, 6);
	o = put_field(buf, o, ",\"control\":", ctl_family_name(v->family));
	o = put_field(buf, o, ",\"L\":", ctl_hand_name(v->hand[0]));
	o = put_field(buf, o, ",\"R\":", ctl_hand_name(v->hand[1]));
	o = put_field(buf, o, ",\"active_leg\":", leg[al]);
	o = put_field(buf, o, ",\"motion\":", v->motion_name);
	o = put_field(buf, o, ",\"playback\":", ctl_playback_name(v->playback));
	o = put_lit(buf, o, ",\"motion_time\":");
	o += (size_t)numfmt_fixed(buf + o, v->motion_time, 6);
	o = put_lit(buf, o, ",\"waist\":");
	o = put_vec(buf, o, v->waist);
	o = put_lit(buf, o, ",\"root\":");
	o = put_vec(buf, o, v->root);
	o = put_lit(buf, o, ",\"joints\":{");
	for (int i = 0; i < sel->n; i++) {
		int j = sel->idx[i];

		if (!ROOM(o, 6 * SKEL_NAME_MAX + 3 * NUMFMT_MAX + 16))
			return -1;
		if (i > 0)
			buf[o++] = ',';
		o = put_str(buf, o, sk->name[j]);
		buf[o++] = ':';
		o = put_vec(buf, o, pose->wpos[j]);
	}
	/* The heading (degrees, as its assertion takes it), asked for with --heading, comes
	 * after the fields the trace format fixes, which end the line otherwise. */
	if (!ROOM(o, 16 + NUMFMT_MAX))
		return -1;
	if (sel->heading) {
		o = put_lit(buf, o, "},\"heading\":");
		o += (size_t)numfmt_fixed(buf + o, v->heading * (180.0 / 3.14159265358979323846),
		    6);
		o = put_lit(buf, o, "}\n");
	} else {
		o = put_lit(buf, o, "}}\n");
	}
	return (int)o;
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
	sel->idx[sel->n++] = j;
	return 0;
}

int
json_select(const struct skel *sk, const char *spec, struct json_sel *sel,
    struct gp_error *err)
{
	sel->n = 0;
	sel->heading = 0;
	if (spec == NULL || strcmp(spec, "none") == 0)
		return 0;
	if (strcmp(spec, "all") == 0) {
		for (int i = 0; i < sk->n && sel->n < CTL_MAX_NODES; i++)
			if (!sk->is_end[i])
				sel->idx[sel->n++] = i;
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
