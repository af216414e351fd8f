/* SPDX-License-Identifier: MIT */
/* p5_hid.c - the P5 transport over hidapi-libusb: the only file that includes hidapi.h.
 * The kernel ignores the P5, so hidraw would see nothing; libusb opens it directly.
 *
 * Each open tower has a reader thread that drains hidapi into a ring of its own, with
 * each packet's arrival time.  hidapi-libusb keeps only about 30 packets (240 ms of a P5)
 * and then drops the oldest, while enumerating, opening or closing the *other* tower
 * blocks the caller's thread for that long or longer (docs/p5-protocol.md §6): without the
 * thread, one tower's unplug or replug cost the other glove its samples. */
#include "input/p5_source.h"
#include "input/p5_sysfs.h"
#include "input/p5_transport.h"

#include <errno.h>
#include <fcntl.h>
#include <hidapi.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#include <wchar.h>

#define HID_RING 4096     /* packets per tower: 32 s at the P5's 125 packets a second */
#define HID_WAIT_MS 50    /* the reader's read timeout, so a close is obeyed this soon */

struct hid_ctx {
	char err[256];
	int wake[2];          /* a pipe: the reader threads write a byte per packet */
};

struct hid_pkt {
	double t;             /* CLOCK_MONOTONIC at arrival */
	int len;
	uint8_t b[P5_MAX_REPORT];
};

/* One open tower.  The reader starts at the first read, after the feature reports of the
 * open, so only it touches the device's input queue from then on. */
struct hid_dev {
	hid_device *h;
	int wake;             /* the write end of the context's pipe, or -1 */
	pthread_t th;
	int started;
	pthread_mutex_t mu;   /* guards everything below */
	unsigned long head, tail;  /* packets read by the caller / written by the reader */
	int failed;           /* the reader got -1: read() says so once the ring is empty */
	int stop;
	double last_t;        /* arrival time of the packet read() returned last */
	struct hid_pkt ring[HID_RING];
};

static struct hid_ctx the_ctx = { "", { -1, -1 } };

static int
hid_t_enumerate(void *ctx, struct p5_devinfo *out, int max)
{
	struct hid_device_info *list = hid_enumerate(P5_VID, P5_PID), *d;
	int n = 0;

	(void)ctx;
	for (d = list; d != NULL && n < max; d = d->next) {
		snprintf(out[n].path, sizeof(out[n].path), "%s", d->path != NULL ? d->path : "");
		out[n].interface = d->interface_number;
		out[n].release = d->release_number;
		n++;
	}
	hid_free_enumeration(list);
	return n;
}

static double
mono_now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void *
hid_t_open(void *ctx, const char *path)
{
	struct hid_dev *d = calloc(1, sizeof(*d));

	if (d == NULL)
		return NULL;
	if ((d->h = hid_open_path(path)) == NULL) {
		free(d);
		return NULL;
	}
	pthread_mutex_init(&d->mu, NULL);
	d->wake = ((struct hid_ctx *)ctx)->wake[1];
	return d;
}

static void *
hid_reader(void *arg)
{
	struct hid_dev *d = arg;
	uint8_t buf[P5_MAX_REPORT];

	for (;;) {
		int n, stop;

		pthread_mutex_lock(&d->mu);
		stop = d->stop;
		pthread_mutex_unlock(&d->mu);
		if (stop)
			break;
		n = hid_read_timeout(d->h, buf, sizeof(buf), HID_WAIT_MS);
		if (n == 0)
			continue;
		pthread_mutex_lock(&d->mu);
		if (n < 0) {
			d->failed = 1;
			pthread_mutex_unlock(&d->mu);
			if (d->wake >= 0)
				(void)!write(d->wake, "", 1);  /* the loss is news too */
			break;
		}
		/* a caller that has not read for 32 s loses the oldest packets, as hidapi
		 * would have: the reassembler sees the gap */
		if (d->tail - d->head == HID_RING)
			d->head++;
		{
			struct hid_pkt *p = &d->ring[d->tail % HID_RING];

			p->t = mono_now();
			p->len = n;
			memcpy(p->b, buf, (size_t)n);
		}
		d->tail++;
		pthread_mutex_unlock(&d->mu);
		/* wake the caller's poll(2); a full pipe has a wake-up pending already */
		if (d->wake >= 0 && write(d->wake, "", 1) < 0 && errno != EAGAIN)
			d->wake = -1;
	}
	return NULL;
}

static int
hid_t_read(void *ctx, void *dev, uint8_t *buf, size_t n)
{
	struct hid_dev *d = dev;
	int r = 0;

	(void)ctx;
	if (!d->started) {
		/* no thread (out of resources): read inline, as before the ring */
		if (pthread_create(&d->th, NULL, hid_reader, d) != 0) {
			int k = hid_read_timeout(d->h, buf, n, 0);

			d->last_t = mono_now();
			return k;
		}
		d->started = 1;
	}
	pthread_mutex_lock(&d->mu);
	if (d->head != d->tail) {
		const struct hid_pkt *p = &d->ring[d->head % HID_RING];

		r = (size_t)p->len < n ? p->len : (int)n;
		memcpy(buf, p->b, (size_t)r);
		d->last_t = p->t;
		d->head++;
	} else if (d->failed) {
		r = -1;
	}
	pthread_mutex_unlock(&d->mu);
	return r;
}

static int
hid_t_present(void *ctx, const char *path)
{
	(void)ctx;
	return p5_sysfs_present(path);
}

static double
hid_t_age(void *ctx, void *dev)
{
	struct hid_dev *d = dev;
	double a = mono_now() - d->last_t;

	(void)ctx;
	return a > 0 ? a : 0;
}

static int
hid_t_get_feature(void *ctx, void *dev, uint8_t *buf, size_t n)
{
	(void)ctx;
	return hid_get_feature_report(((struct hid_dev *)dev)->h, buf, n);
}

static int
hid_t_send_feature(void *ctx, void *dev, const uint8_t *buf, size_t n)
{
	(void)ctx;
	return hid_send_feature_report(((struct hid_dev *)dev)->h, buf, n);
}

static void
hid_t_close(void *ctx, void *dev)
{
	struct hid_dev *d = dev;

	(void)ctx;
	if (d->started) {
		pthread_mutex_lock(&d->mu);
		d->stop = 1;
		pthread_mutex_unlock(&d->mu);
		pthread_join(d->th, NULL);
	}
	hid_close(d->h);
	pthread_mutex_destroy(&d->mu);
	free(d);
}

static const char *
hid_t_error(void *ctx, void *dev)
{
	struct hid_ctx *c = ctx;
	const wchar_t *w = hid_error(dev != NULL ? ((struct hid_dev *)dev)->h : NULL);

	/* %ls converts through the C locale; a message outside it comes out truncated, which
	 * beats none */
	if (w == NULL || snprintf(c->err, sizeof(c->err), "%ls", w) < 0)
		snprintf(c->err, sizeof(c->err), "unknown hidapi error");
	/* hidapi-libusb 0.13 keeps no reason for a failed enumerate or open */
	if (strncmp(c->err, "hid_error is not implemented", 28) == 0)
		snprintf(c->err, sizeof(c->err), "no reason given (often no permission)");
	return c->err;
}

static int
hid_t_wait_fd(void *ctx)
{
	return ((struct hid_ctx *)ctx)->wake[0];
}

static void
hid_t_wait_clear(void *ctx)
{
	struct hid_ctx *c = ctx;
	char buf[256];

	if (c->wake[0] >= 0)
		while (read(c->wake[0], buf, sizeof(buf)) > 0)
			;
}

static void
hid_t_fini(void *ctx)
{
	struct hid_ctx *c = ctx;

	for (int i = 0; i < 2; i++) {
		if (c->wake[i] >= 0)
			close(c->wake[i]);
		c->wake[i] = -1;
	}
	hid_exit();
}

/* FNV-1a over the towers' bus and device numbers, in sysfs order sorted: a replug gets a
 * new device number, so the fingerprint changes. */
static long
hid_t_presence(void *ctx, int *n)
{
	struct p5_sysfs sys[P5_ENUM_MAX];
	unsigned long h = 2166136261u;
	int k = p5_sysfs_scan(sys, P5_ENUM_MAX), key[P5_ENUM_MAX];

	(void)ctx;
	for (int i = 0; i < k; i++) {
		int v = sys[i].bus * 1000 + sys[i].dev, j = i;

		for (; j > 0 && key[j - 1] > v; j--)
			key[j] = key[j - 1];
		key[j] = v;
	}
	for (int i = 0; i < k; i++)
		h = ((h ^ (unsigned long)key[i]) * 16777619u) & 0x7fffffffu;
	*n = k;
	/* no sysfs (another kernel, a container): unknown, so always enumerate */
	return access("/sys/bus/usb/devices", R_OK) == 0 ? (long)h : -1;
}

int
p5_hid_transport(struct p5_transport *t)
{
	memset(t, 0, sizeof(*t));
	if (hid_init() != 0)
		return -1;
	t->ctx = &the_ctx;
	/* no pipe (out of descriptors): the caller polls on its timer, as with no thread */
	if (the_ctx.wake[0] < 0 && pipe(the_ctx.wake) == 0) {
		for (int i = 0; i < 2; i++) {
			fcntl(the_ctx.wake[i], F_SETFL, fcntl(the_ctx.wake[i], F_GETFL) | O_NONBLOCK);
			fcntl(the_ctx.wake[i], F_SETFD, FD_CLOEXEC);
		}
	} else if (the_ctx.wake[0] < 0) {
		the_ctx.wake[0] = the_ctx.wake[1] = -1;
	}
	t->wait_fd = hid_t_wait_fd;
	t->wait_clear = hid_t_wait_clear;
	t->enumerate = hid_t_enumerate;
	t->open = hid_t_open;
	t->read = hid_t_read;
	t->age = hid_t_age;
	t->present = hid_t_present;
	t->get_feature = hid_t_get_feature;
	t->send_feature = hid_t_send_feature;
	t->close = hid_t_close;
	t->error = hid_t_error;
	t->fini = hid_t_fini;
	t->presence = hid_t_presence;
	return 0;
}

int
p5_source_open_hid(struct glove_source *src, const struct p5_options *opt,
    struct gp_error *err)
{
	struct p5_transport t;

	if (p5_hid_transport(&t) != 0)
		return gp_error_set(err, GP_EIO, NULL, 0, 0, "hid_init failed (libusb)");
	if (p5_source_open(src, &t, opt, err) != GP_OK) {
		t.fini(t.ctx);
		return err != NULL ? err->code : GP_ENOMEM;
	}
	return GP_OK;
}
