/* SPDX-License-Identifier: MIT */
/* gamepad_source.c - the twin-stick glove (see gamepad_source.h): evdev events to hand
 * positions and finger switches, and the device's life: found, read, unplugged, found
 * again.
 *
 * A stick's value v in [min, max] becomes n = (v - mid) / (half range), 0 inside the
 * device's dead zone (flat) so a resting stick is exactly centred, clamped to [-1, 1];
 * the hand is at centre + n * half of its workspace box along x and y (evdev's y grows
 * downwards, so the stick's up is the hand's up).  A trigger's value in [min, max] is a
 * pull t in [0, 1] and the hand is t * half ahead of the centre.  libevdev keeps the
 * device's state and resynchronises it after a SYN_DROPPED, so no frame is half old. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <libevdev/libevdev.h>

#include "input/gamepad_source.h"

static const char *const key_part[5] = { "x", "y", "z", "index", "thumb" };

int
pad_state_init(struct pad_state *p, const struct gp_config *cfg, struct gp_error *err)
{
	memset(p, 0, sizeof(*p));
	for (int side = 0; side < 2; side++) {
		for (int k = 0; k < 5; k++) {
			const char *name = cfg->pad_code[side][k];
			int type = k < 3 ? EV_ABS : EV_KEY;
			int code = libevdev_event_code_from_name(type, name);

			if (code < 0)
				return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "gamepad.%s.%s: '%s' is "
				    "no evdev %s code (such as %s)", side ? "right" : "left", key_part[k],
				    name, k < 3 ? "axis" : "button", k < 3 ? "ABS_X" : "BTN_TL");
			if (k < 3)
				p->axis[side][k].code = code;
			else
				p->button[side][k - 3] = code;
		}
		for (int k = 0; k < 3; k++) {
			p->centre[side][k] = 0.5f * (cfg->workspace[side].min[k] +
			    cfg->workspace[side].max[k]);
			p->half[side][k] = 0.5f * (cfg->workspace[side].max[k] -
			    cfg->workspace[side].min[k]);
			/* until a device says otherwise: the usual signed 16-bit stick, 8-bit trigger */
			p->axis[side][k].min = k < 2 ? -32768 : 0;
			p->axis[side][k].max = k < 2 ? 32767 : 255;
			p->axis[side][k].value = k < 2 ? 0 : 0;
		}
	}
	return GP_OK;
}

void
pad_event(struct pad_state *p, const struct input_event *ev)
{
	p->events++;
	if (ev->type == EV_SYN && ev->code == SYN_REPORT) {
		p->reports++;
		return;
	}
	for (int side = 0; side < 2; side++) {
		if (ev->type == EV_ABS)
			for (int k = 0; k < 3; k++)
				if (p->axis[side][k].code == ev->code && p->axis[side][k].value != ev->value) {
					p->axis[side][k].value = ev->value;
					p->dirty[side] = 1;
				}
		if (ev->type == EV_KEY)
			for (int k = 0; k < 2; k++)
				if (p->button[side][k] == ev->code && ev->value != 2) {
					p->pressed[side][k] = ev->value != 0;
					p->dirty[side] = 1;
				}
	}
}

/* A stick's deflection in [-1, 1], 0 within the dead zone. */
static float
stick(const struct pad_axis *a)
{
	double mid = 0.5 * ((double)a->min + a->max), half = 0.5 * ((double)a->max - a->min);
	double d = a->value - mid;
	float n;

	if (!(half > 0.0) || (d >= -a->flat && d <= a->flat))
		return 0.0f;
	/* past the dead zone the deflection starts again from 0, so it never jumps */
	d = d > 0 ? d - a->flat : d + a->flat;
	n = (float)(d / (half - a->flat > 0.0 ? half - a->flat : half));
	return n > 1.0f ? 1.0f : n < -1.0f ? -1.0f : n;
}

/* A trigger's pull in [0, 1]. */
static float
pull(const struct pad_axis *a)
{
	float t;

	if (a->max <= a->min)
		return 0.0f;
	t = (float)(((double)a->value - a->min) / ((double)a->max - a->min));
	return t > 1.0f ? 1.0f : t < 0.0f ? 0.0f : t;
}

int
pad_hand(struct pad_state *p, int side, double now, struct glove_sample *s)
{
	if (side < 0 || side > 1 || !p->dirty[side])
		return 0;
	p->dirty[side] = 0;
	memset(s, 0, sizeof(*s));
	s->side = side;
	s->t = now;
	s->pos[0] = p->centre[side][0] + stick(&p->axis[side][0]) * p->half[side][0];
	s->pos[1] = p->centre[side][1] - stick(&p->axis[side][1]) * p->half[side][1];
	s->pos[2] = p->centre[side][2] + pull(&p->axis[side][2]) * p->half[side][2];
	s->bend[1] = p->pressed[side][0] ? 1.0f : 0.0f;
	s->bend[0] = p->pressed[side][1] ? 1.0f : 0.0f;
	s->flags = GLOVE_TRACKED;
	return 1;
}

/* --- the device ------------------------------------------------------------------------ */

struct pad_src {
	struct pad_state st, base;   /* base: the state a newly opened device starts from */
	char want[256];              /* the node asked for, or "" for any gamepad */
	char node[256];              /* the node open now, or "" */
	dev_t rdev;
	int fd;
	struct libevdev *dev;
	double next_scan, next_check;
	int was_open;                /* a device was open: its loss is still to be said */
	int open_errno;              /* why the node asked for did not open, or 0 */
	char status[2][320];
};

static int
is_gamepad(const struct libevdev *d)
{
	return libevdev_has_event_code(d, EV_ABS, ABS_X) &&
	    libevdev_has_event_code(d, EV_ABS, ABS_Y) &&
	    (libevdev_has_event_code(d, EV_KEY, BTN_GAMEPAD) ||
	    libevdev_has_event_code(d, EV_KEY, BTN_TL));
}

static int
try_open(struct pad_src *ps, const char *node)
{
	struct stat st;
	int fd = open(node, O_RDONLY | O_NONBLOCK | O_CLOEXEC);

	ps->open_errno = fd < 0 ? errno : 0;
	if (fd < 0)
		return -1;
	if (fstat(fd, &st) != 0 || !S_ISCHR(st.st_mode) ||
	    libevdev_new_from_fd(fd, &ps->dev) < 0) {
		close(fd);
		ps->dev = NULL;
		return -1;
	}
	if (!is_gamepad(ps->dev)) {
		libevdev_free(ps->dev);
		ps->dev = NULL;
		close(fd);
		return -1;
	}
	ps->fd = fd;
	/* the node's own stat, as unplugged() will look at it again */
	ps->rdev = stat(node, &st) == 0 ? st.st_rdev : 0;
	snprintf(ps->node, sizeof(ps->node), "%s", node);
	/* the device's ranges, dead zones and present values: a stick held at the start is
	 * where it is, not at the centre */
	ps->st = ps->base;
	for (int side = 0; side < 2; side++) {
		for (int k = 0; k < 3; k++) {
			struct pad_axis *a = &ps->st.axis[side][k];
			const struct input_absinfo *ai = libevdev_get_abs_info(ps->dev, (unsigned)a->code);

			if (ai == NULL) {
				/* a control the device lacks: its coordinate stays at the centre */
				a->min = a->max = a->value = 0;
				continue;
			}
			a->min = ai->minimum, a->max = ai->maximum, a->flat = ai->flat;
			a->value = ai->value;
		}
		for (int k = 0; k < 2; k++)
			ps->st.pressed[side][k] = libevdev_get_event_value(ps->dev, EV_KEY,
			    (unsigned)ps->st.button[side][k]) > 0;
		ps->st.dirty[side] = 1;
	}
	ps->was_open = 1;
	return 0;
}

static void
pad_close_dev(struct pad_src *ps)
{
	if (ps->dev != NULL)
		libevdev_free(ps->dev);
	if (ps->fd >= 0)
		close(ps->fd);
	ps->dev = NULL;
	ps->fd = -1;
	ps->node[0] = '\0';
}

static int
by_name(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

static int
by_node(const void *a, const void *b)
{
	return strcmp(((const struct pad_info *)a)->node, ((const struct pad_info *)b)->node);
}

/* The first gamepad under /dev/input, event nodes in name order. */
static void
scan(struct pad_src *ps)
{
	DIR *d;
	struct dirent *e;
	char *names[256];
	int n = 0;

	if (ps->want[0] != '\0') {
		(void)try_open(ps, ps->want);
		return;
	}
	if ((d = opendir("/dev/input")) == NULL)
		return;
	while ((e = readdir(d)) != NULL && n < 256)
		if (strncmp(e->d_name, "event", 5) == 0 && (names[n] = strdup(e->d_name)) != NULL)
			n++;
	closedir(d);
	qsort(names, (size_t)n, sizeof(names[0]), by_name);
	for (int i = 0; i < n; i++) {
		char node[300];

		snprintf(node, sizeof(node), "/dev/input/%s", names[i]);
		if (ps->dev == NULL)
			(void)try_open(ps, node);
		free(names[i]);
	}
}

int
gamepad_list(struct pad_info *out, int max)
{
	DIR *d;
	struct dirent *e;
	int n = 0;

	if ((d = opendir("/dev/input")) == NULL)
		return 0;
	while ((e = readdir(d)) != NULL && n < max) {
		struct pad_info *p = &out[n];
		struct libevdev *dev = NULL;
		int fd;

		if (strncmp(e->d_name, "event", 5) != 0)
			continue;
		memset(p, 0, sizeof(*p));
		snprintf(p->node, sizeof(p->node), "/dev/input/%s", e->d_name);
		if ((fd = open(p->node, O_RDONLY | O_NONBLOCK | O_CLOEXEC)) < 0) {
			/* a node we cannot read may be the gamepad: said, so permissions can be
			 * fixed, but only when nothing readable is listed (see devices) */
			p->error = errno;
			n++;
			continue;
		}
		if (libevdev_new_from_fd(fd, &dev) == 0) {
			if (is_gamepad(dev)) {
				snprintf(p->name, sizeof(p->name), "%s", libevdev_get_name(dev));
				n++;
			}
			libevdev_free(dev);
		}
		close(fd);
	}
	closedir(d);
	qsort(out, (size_t)n, sizeof(out[0]), by_node);
	return n;
}

/* The node is gone or is another device now: the pad was unplugged. */
static int
unplugged(const struct pad_src *ps)
{
	struct stat st;

	return stat(ps->node, &st) != 0 || !S_ISCHR(st.st_mode) || st.st_rdev != ps->rdev;
}

static int
emit_lost(struct pad_src *ps, double now, glove_emit_fn emit, void *ctx)
{
	if (!ps->was_open)
		return 0;
	ps->was_open = 0;
	for (int side = 0; side < 2; side++) {
		struct glove_sample s;

		memset(&s, 0, sizeof(s));
		s.side = side;
		s.t = now;
		s.flags = GLOVE_DISCONNECTED;
		emit(ctx, &s, NULL);
	}
	return 2;
}

static int
gp_poll(struct glove_source *src, double now, glove_emit_fn emit, void *ctx)
{
	struct pad_src *ps = src->impl;
	int n = 0;

	if (ps->dev != NULL && now >= ps->next_check) {
		ps->next_check = now + PAD_RESCAN;
		if (unplugged(ps))
			pad_close_dev(ps);
	}
	if (ps->dev == NULL) {
		n += emit_lost(ps, now, emit, ctx);
		if (now < ps->next_scan)
			return n;
		ps->next_scan = now + PAD_RESCAN;
		scan(ps);
		if (ps->dev == NULL)
			return n;
	}
	for (int k = 0; k < 4096; k++) {
		struct input_event ev;
		int rc = libevdev_next_event(ps->dev, LIBEVDEV_READ_FLAG_NORMAL, &ev);

		if (rc == LIBEVDEV_READ_STATUS_SYNC) {
			/* events were dropped: libevdev hands over the device's state as it is */
			while (rc == LIBEVDEV_READ_STATUS_SYNC) {
				pad_event(&ps->st, &ev);
				rc = libevdev_next_event(ps->dev, LIBEVDEV_READ_FLAG_SYNC, &ev);
			}
			continue;
		}
		if (rc == -EAGAIN)
			break;
		if (rc < 0) {
			/* ENODEV and the like: unplugged */
			pad_close_dev(ps);
			n += emit_lost(ps, now, emit, ctx);
			return n;
		}
		pad_event(&ps->st, &ev);
	}
	for (int side = 0; side < 2; side++) {
		struct glove_sample s;

		if (pad_hand(&ps->st, side, now, &s)) {
			emit(ctx, &s, NULL);
			n++;
		}
	}
	return n;
}

static const char *
gp_status(struct glove_source *src, int side)
{
	struct pad_src *ps = src->impl;

	if (side < 0 || side > 1)
		return "";
	/* the glove panel shows the first 19 characters: what matters comes first */
	if (ps->dev == NULL)
		snprintf(ps->status[side], sizeof(ps->status[side]), "%s%s%s",
		    ps->want[0] == '\0' ? "pad: none yet (looking every second)" :
		    ps->open_errno == EACCES ? "pad: no access to " : "pad: waiting for ",
		    ps->want, ps->want[0] != '\0' && ps->open_errno == EACCES ?
		    " (join group input)" : "");
	else
		snprintf(ps->status[side], sizeof(ps->status[side]), "pad: %s (%s)",
		    libevdev_get_name(ps->dev), ps->node);
	return ps->status[side];
}

static void
gp_close(struct glove_source *src)
{
	struct pad_src *ps = src->impl;

	if (ps == NULL)
		return;
	pad_close_dev(ps);
	free(ps);
	src->impl = NULL;
}

static int
gp_wait_fd(struct glove_source *src)
{
	struct pad_src *ps = src->impl;

	return ps->dev != NULL ? ps->fd : -1;
}

int
gamepad_source_open(struct glove_source *src, const char *dev, const struct gp_config *cfg,
    struct gp_error *err)
{
	struct pad_src *ps;
	int rc;

	memset(src, 0, sizeof(*src));
	if (strlen(dev) >= sizeof(ps->want))
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "gamepad:%s: path too long", dev);
	if ((ps = calloc(1, sizeof(*ps))) == NULL)
		return gp_error_set(err, GP_ENOMEM, NULL, 0, 0, "out of memory");
	if ((rc = pad_state_init(&ps->base, cfg, err)) != GP_OK) {
		free(ps);
		return rc;
	}
	ps->st = ps->base;
	ps->fd = -1;
	snprintf(ps->want, sizeof(ps->want), "%s", dev);
	if (dev[0] != '\0' && access(dev, F_OK) != 0 && errno != ENOENT) {
		rc = gp_error_set(err, GP_EIO, NULL, 0, 0, "gamepad:%s: %s", dev, strerror(errno));
		free(ps);
		return rc;
	}
	scan(ps);
	ps->next_scan = 0.0;
	src->kind = "gamepad";
	src->impl = ps;
	src->poll = gp_poll;
	src->wait_fd = gp_wait_fd;
	src->status = gp_status;
	src->close = gp_close;
	return GP_OK;
}
