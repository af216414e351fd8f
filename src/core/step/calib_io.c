/* SPDX-License-Identifier: MIT */
/* calib_io.c - the text side of calibration: step windows ("T0..T1"), the keys a
 * calibration writes and their values, and which line of a file set a key (--show). */
#include "core/step/calib.h"

#include <ini.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "core/base/file.h"

#include "core/base/num.h"
#include "core/base/numfmt.h"

static const char *const calib_keys_all[] = {
	"workspace.left.min", "workspace.left.max", "workspace.right.min", "workspace.right.max",
	"fingers.left.min", "fingers.left.max", "fingers.right.min", "fingers.right.max",
	"range.left_hand.min", "range.left_hand.max", "range.right_hand.min",
	"range.right_hand.max", "range.left_foot.min", "range.left_foot.max",
	"range.right_foot.min", "range.right_foot.max", "range.waist.min", "range.waist.max",
	NULL
};
#define NCALIB_KEYS ((int)(sizeof(calib_keys_all) / sizeof(calib_keys_all[0])) - 1)
#define FIRST_RANGE_KEY 8

int
calib_window_parse(const char *s, struct calib_window *w, const char *what,
    struct gp_error *err)
{
	const char *end = s + strlen(s), *dd = strstr(s, ".."), *stop = NULL;
	double a, b;

	/* split at ".." first: "0..3" must not read "0." as the first number */
	if (dd == NULL || num_parse(s, dd, &a, &stop) != NUM_OK || stop != dd ||
	    num_parse(dd + 2, end, &b, &stop) != NUM_OK || *stop != '\0')
		return gp_error_set(err, GP_EPARSE, NULL, 0, 0, "%s: expected T0..T1 (seconds, "
		    "e.g. 2.5..8), not '%s'", what, s);
	if (!(a >= 0.0) || !(b > a) || b > 86400.0)
		return gp_error_set(err, GP_ERANGE, NULL, 0, 0, "%s: the window %s must have "
		    "0 <= T0 < T1 <= 86400", what, s);
	w->from = a;
	w->to = b;
	return GP_OK;
}

int
calib_window_format(char *buf, size_t n, const struct calib_window *w)
{
	char a[NUMFMT_MAX + 1], b[NUMFMT_MAX + 1];
	int len;

	/* outward to the microseconds sample times are written with, so a recorded session
	 * read back keeps the samples on the window's edges */
	a[numfmt_fixed(a, floor(w->from * 1e6) / 1e6, 6)] = '\0';
	b[numfmt_fixed(b, ceil(w->to * 1e6) / 1e6, 6)] = '\0';
	len = snprintf(buf, n, "%s..%s", a, b);
	return len < 0 || (size_t)len >= n ? -1 : len;
}

const char *
calib_key_name(int i)
{
	return i >= 0 && i < NCALIB_KEYS ? calib_keys_all[i] : NULL;
}

static int
format_vec(char *buf, size_t n, const float *v, int count)
{
	char tmp[5 * (NUMFMT_MAX + 1)];
	size_t len = 0;

	for (int i = 0; i < count; i++) {
		if (i > 0)
			tmp[len++] = ' ';
		len += (size_t)numfmt_fixed(tmp + len, v[i], 4);
	}
	if (len + 1 > n)
		return -1;
	memcpy(buf, tmp, len);
	buf[len] = '\0';
	return (int)len;
}

/* The floats a calibration key names inside cfg, and how many. */
static const float *
key_floats(const struct gp_config *cfg, const char *key, int *count)
{
	static const char *const boxes[] = { "range.left_hand", "range.right_hand",
		"range.left_foot", "range.right_foot", "range.waist" };
	const struct cfg_box *b = NULL;
	const char *dot = strrchr(key, '.');
	size_t stem = dot != NULL ? (size_t)(dot - key) : 0;
	int is_max;

	if (dot == NULL || (strcmp(dot, ".min") != 0 && strcmp(dot, ".max") != 0))
		return NULL;
	is_max = dot[2] == 'a';
	*count = 3;
	for (int side = 0; side < 2; side++) {
		const char *name = side ? "right" : "left";
		char want[32];

		snprintf(want, sizeof(want), "workspace.%s", name);
		if (strlen(want) == stem && strncmp(key, want, stem) == 0)
			b = &cfg->workspace[side];
		snprintf(want, sizeof(want), "fingers.%s", name);
		if (strlen(want) == stem && strncmp(key, want, stem) == 0) {
			*count = FINGER_COUNT;
			return is_max ? cfg->finger_max[side] : cfg->finger_min[side];
		}
	}
	for (int i = 0; i < 5 && b == NULL; i++)
		if (strlen(boxes[i]) == stem && strncmp(key, boxes[i], stem) == 0)
			b = i < 2 ? &cfg->range_hand[i] : i < 4 ? &cfg->range_foot[i - 2] :
			    &cfg->range_waist;
	if (b == NULL)
		return NULL;
	return is_max ? b->max : b->min;
}

int
calib_key_value(const struct gp_config *cfg, const char *key, char *buf, size_t n)
{
	int count;
	const float *v = key_floats(cfg, key, &count);

	return v != NULL ? format_vec(buf, n, v, count) : -1;
}

static void
add_key(struct calib_keys *k, const struct gp_config *cfg, const char *key)
{
	if (k->n >= CALIB_KEYS_MAX ||
	    calib_key_value(cfg, key, k->text[k->n], sizeof(k->text[k->n])) < 0)
		return;
	k->key[k->n] = key;
	k->value[k->n] = k->text[k->n];
	k->n++;
}

void
calib_keys_build(const struct calib_result *r, const struct gp_config *cfg, int ranges,
    struct calib_keys *k)
{
	struct gp_config c = *cfg;

	k->n = 0;
	calib_apply(r, &c);
	for (int side = 0; side < 2; side++)
		if (r->have_workspace[side]) {
			add_key(k, &c, calib_keys_all[2 * side]);
			add_key(k, &c, calib_keys_all[2 * side + 1]);
		}
	for (int side = 0; side < 2; side++)
		if (r->have_fingers[side]) {
			add_key(k, &c, calib_keys_all[4 + 2 * side]);
			add_key(k, &c, calib_keys_all[4 + 2 * side + 1]);
		}
	for (int i = FIRST_RANGE_KEY; ranges && i < NCALIB_KEYS; i++)
		add_key(k, &c, calib_keys_all[i]);
}

/* --- which line set a key ------------------------------------------------------------- */

struct scan {
	const char *pos, *end;
	int line;
	const char *const *keys;
	int n;
	int *found;
};

/* Counts lines and strips leading blanks, as config.c's reader does, so inih sees the
 * same lines config_load() parsed (no multi-line continuations). */
static char *
scan_line(char *str, int num, void *stream)
{
	struct scan *s = stream;
	const char *nl;
	char *p;
	size_t len;

	/* fgets on the text read: at most num - 1 bytes, up to and with a newline */
	if (s->pos >= s->end || num < 2)
		return NULL;
	nl = memchr(s->pos, '\n', (size_t)(s->end - s->pos));
	len = nl != NULL ? (size_t)(nl + 1 - s->pos) : (size_t)(s->end - s->pos);
	if (len > (size_t)num - 1)
		len = (size_t)num - 1;
	memcpy(str, s->pos, len);
	str[len] = '\0';
	s->pos += len;
	if (str[len - 1] == '\n' || s->pos >= s->end)
		s->line++;
	for (p = str; *p == ' ' || *p == '\t'; p++)
		;
	memmove(str, p, strlen(p) + 1);
	return str;
}

static int
scan_pair(void *user, const char *section, const char *name, const char *value)
{
	struct scan *s = user;
	char key[GP_ERR_KEY_MAX];

	(void)value;
	while (*section == ' ' || *section == '\t')
		section++;
	snprintf(key, sizeof(key), "%s%s%s", section, *section ? "." : "", name);
	for (int i = 0; i < s->n; i++)
		if (strcmp(key, s->keys[i]) == 0)
			s->found[i] = s->line;
	return 1;
}

int
calib_key_lines(const char *path, const char *const *keys, int n, int *line,
    struct gp_error *err)
{
	struct scan s = { NULL, NULL, 0, keys, n, line };
	char *text;
	size_t len;
	int rc;

	for (int i = 0; i < n; i++)
		line[i] = 0;
	/* the configuration reader's limit: the file was read by it before */
	if ((rc = gp_file_read(path, 1024 * 1024, &text, &len, err)) != GP_OK)
		return rc;
	s.pos = text;
	s.end = text + len;
	ini_parse_stream(scan_line, &s, scan_pair, &s);
	free(text);
	return GP_OK;
}
