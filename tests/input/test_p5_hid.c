/* SPDX-License-Identifier: MIT */
/* test_p5_hid.c - the P5 source (src/input/p5_source.c) over a fake transport standing in
 * for hidapi (src/input/p5_hid.c): interface selection, features and mouse mode at open,
 * sides by path and by button, disconnect (-1), rescans and re-opening, bounded polls. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <cmocka.h>

#include "core/format/config.h"
#include "input/p5_side.h"
#include "input/p5_source.h"

#define MAXDEV 4
#define MAXPKT 64

static const uint8_t f9[] = { 0x09, 0x04, 0x03 };
static const uint8_t f6[] = { 0x06, 0xed, 0xed, 0xb3, 0x1d, 0x4f };
static const uint8_t f12[62] = { 0x0c, 0x00, 0xff, 0x01, 0x00, 0x0c, 0x00, 0xad, 0xff, 0x0d,
	0xff, 0xe5, 0xff, 0xe4, 0xff, 0x50, 0x00, 0x1e, 0xff, 0xcf, 0xff, 0xdc, 0x00, 0x66, 0xff,
	0xf6, 0x00, 0xa9, 0xff, 0xef, 0xff, 0xa5, 0x00, 0xcc, 0x00, 0x03, 0x00, 0xd6, 0xfe, 0xea,
	0xff, 0xc1, 0x00, 0x9b, 0x00, 0xc6, 0xff, 0xb8, 0x00, 0xd9 };

struct fdev {
	char path[64];
	int iface;
	int present;       /* listed by enumerate */
	int deny;          /* open fails (permissions) */
	int no_f12;        /* feature 12 fails (not the data interface) */
	int is_open, gone; /* gone: reads return -1 */
	int flood;         /* reads never run dry */
	double age;        /* what age() says of every packet */
	int unplugged;     /* sysfs no longer lists it (libusb still may) */
	uint8_t pkt[MAXPKT][24];
	int plen[MAXPKT], head, tail;
	int opens, closes, feat[16], mouse_off;
};

struct fake {
	struct fdev d[MAXDEV];
	int nd, enums;
	long fp;           /* what presence() says, or -1 */
	int npresent;
};

static long
f_presence(void *ctx, int *n)
{
	struct fake *f = ctx;

	*n = f->npresent;
	return f->fp;
}

static int
f_enumerate(void *ctx, struct p5_devinfo *out, int max)
{
	struct fake *f = ctx;
	int n = 0;

	f->enums++;
	for (int i = 0; i < f->nd && n < max; i++) {
		if (!f->d[i].present)
			continue;
		snprintf(out[n].path, sizeof(out[n].path), "%s", f->d[i].path);
		out[n].interface = f->d[i].iface;
		out[n].release = 0x400;
		n++;
	}
	return n;
}

static void *
f_open(void *ctx, const char *path)
{
	struct fake *f = ctx;

	for (int i = 0; i < f->nd; i++) {
		struct fdev *d = &f->d[i];

		if (!d->present || strcmp(d->path, path) != 0)
			continue;
		/* the mouse interface must never be opened */
		assert_int_equal(d->iface, 1);
		if (d->deny)
			return NULL;
		d->opens++;
		d->is_open = 1;
		d->gone = 0;
		return d;
	}
	return NULL;
}

static int
f_read(void *ctx, void *dev, uint8_t *buf, size_t n)
{
	struct fdev *d = dev;

	(void)ctx;
	assert_true(n >= 64);
	if (d->gone)
		return -1;
	if (d->flood) {
		memset(buf, 0, 8);
		return 8;
	}
	if (d->head == d->tail)
		return 0;
	memcpy(buf, d->pkt[d->head], (size_t)d->plen[d->head]);
	n = (size_t)d->plen[d->head];
	d->head = (d->head + 1) % MAXPKT;
	return (int)n;
}

static int
f_get_feature(void *ctx, void *dev, uint8_t *buf, size_t n)
{
	struct fdev *d = dev;
	const uint8_t *src = NULL;
	size_t len = 0;

	(void)ctx;
	d->feat[buf[0] & 15]++;
	switch (buf[0]) {
	case 9: src = f9; len = sizeof(f9); break;
	case 6: src = f6; len = sizeof(f6); break;
	case 12: src = d->no_f12 ? NULL : f12; len = sizeof(f12); break;
	}
	if (src == NULL || n < len)
		return -1;
	memcpy(buf, src, len);
	return (int)len;
}

static int
f_send_feature(void *ctx, void *dev, const uint8_t *buf, size_t n)
{
	struct fdev *d = dev;

	(void)ctx;
	if (n == 2 && buf[0] == 5 && buf[1] == 0xff)
		d->mouse_off++;
	return (int)n;
}

static void
f_close(void *ctx, void *dev)
{
	struct fdev *d = dev;

	(void)ctx;
	d->is_open = 0;
	d->closes++;
}

static const char *
f_error(void *ctx, void *dev)
{
	(void)ctx;
	return dev == NULL ? "Access denied (insufficient permissions)" : "pipe error";
}

static int
f_present(void *ctx, const char *path)
{
	struct fake *f = ctx;

	for (int i = 0; i < f->nd; i++)
		if (strcmp(f->d[i].path, path) == 0)
			return !f->d[i].unplugged;
	return 0;
}

static double
f_age(void *ctx, void *dev)
{
	(void)ctx;
	return ((struct fdev *)dev)->age;
}

static struct p5_transport
fake_transport(struct fake *f)
{
	struct p5_transport t = { f, f_enumerate, f_open, f_read, f_get_feature, f_send_feature,
		f_close, f_error, NULL, NULL, f_age, NULL, NULL, NULL };

	return t;
}

static struct fdev *
add_dev(struct fake *f, const char *path, int iface)
{
	struct fdev *d = &f->d[f->nd++];

	memset(d, 0, sizeof(*d));
	snprintf(d->path, sizeof(d->path), "%s", path);
	d->iface = iface;
	d->present = 1;
	return d;
}

/* one report (buttons in the high nibble of byte 5, slot 0 = LED 3) as three chunks */
static void
queue_report(struct fdev *d, unsigned buttons)
{
	uint8_t r[24] = { 0x01, 0x29, 0x47, 0xA8, 0xC8, 0x03, 0xFF, 0xF1, 0x93, 0x9C, 0x7F, 0xC0 };

	r[5] = (uint8_t)(buttons << 4 | 3);
	for (int j = 0; j < 3; j++) {
		memcpy(d->pkt[d->tail], r + 8 * j, 8);
		d->plen[d->tail] = 8;
		d->tail = (d->tail + 1) % MAXPKT;
	}
}

struct got {
	int n;
	struct glove_sample s[64];
	char raw[64][400];
};

static void
collect(void *ctx, const struct glove_sample *s, const char *raw)
{
	struct got *g = ctx;

	if (g->n >= 64)
		return;
	g->s[g->n] = *s;
	snprintf(g->raw[g->n], sizeof(g->raw[0]), "%s", raw != NULL ? raw : "(null)");
	g->n++;
}

struct sides { int n, side[4]; char path[4][64]; };

static void
on_side(void *ctx, int side, const char *path)
{
	struct sides *s = ctx;

	s->side[s->n] = side;
	snprintf(s->path[s->n], sizeof(s->path[0]), "%s", path);
	s->n++;
}

static int
count_side(const struct got *g, int side, unsigned flags)
{
	int n = 0;

	for (int i = 0; i < g->n; i++)
		n += g->s[i].side == side && g->s[i].flags == flags;
	return n;
}

static void
test_two_towers_by_path(void **state)
{
	static struct fake f;
	struct p5_transport t = fake_transport(&f);
	struct p5_options o;
	struct glove_source src;
	static struct got g;
	struct fdev *left, *right;

	(void)state;
	memset(&f, 0, sizeof(f));
	memset(&g, 0, sizeof(g));
	add_dev(&f, "1-2:1.0", 0);
	right = add_dev(&f, "1-2:1.1", 1);
	add_dev(&f, "1-3:1.0", 0);
	left = add_dev(&f, "1-3:1.1", 1);
	p5_options_default(&o, NULL);
	snprintf(o.left_path, sizeof(o.left_path), "1-3:1.1");
	snprintf(o.right_path, sizeof(o.right_path), "1-2:1.1");
	assert_int_equal(p5_source_open(&src, &t, &o, NULL), GP_OK);
	assert_string_equal(src.kind, "p5");
	assert_int_equal(src.poll(&src, 0.0, collect, &g), 0);
	assert_int_equal(left->opens, 1);
	assert_int_equal(right->opens, 1);
	assert_int_equal(left->feat[9] + left->feat[12] + left->feat[6], 3);
	assert_int_equal(left->mouse_off, 1);
	assert_non_null(strstr(src.status(&src, GLOVE_L), "connected"));
	/* four reports each: the chunk lock releases report 1 as report 2 begins, then each
	 * report as the next begins (report 3 waits for report 4) */
	for (int k = 0; k < 4; k++) {
		queue_report(left, 0);
		queue_report(right, 0);
	}
	assert_int_equal(src.poll(&src, 0.1, collect, &g), 4);
	assert_int_equal(count_side(&g, GLOVE_L, GLOVE_ORI_LOST), 2);
	assert_int_equal(count_side(&g, GLOVE_R, GLOVE_ORI_LOST), 2);
	/* the first raw text of a glove carries its feature reports for re-decoding */
	assert_non_null(strstr(g.raw[0], "090403 0c00ff01"));
	assert_non_null(strstr(g.raw[0], " 06ededb31d4f 0129"));
	assert_int_equal(strlen(g.raw[1]), 48);
	{
		struct p5_sample last;

		assert_int_equal(p5_source_last(&src, GLOVE_R, &last), 1);
		assert_int_equal(last.rep.finger[0], 50);
		assert_int_equal(last.pose.nseen, 1);
	}
	src.close(&src);
	assert_int_equal(left->closes, 1);
	assert_int_equal(right->closes, 1);
}

static void
test_disconnect_and_reopen(void **state)
{
	static struct fake f;
	struct p5_transport t = fake_transport(&f);
	struct p5_options o;
	struct glove_source src;
	static struct got g;
	struct fdev *d;
	int enums;

	(void)state;
	memset(&f, 0, sizeof(f));
	memset(&g, 0, sizeof(g));
	d = add_dev(&f, "3-1.4:1.1", 1);
	p5_options_default(&o, NULL);
	snprintf(o.right_path, sizeof(o.right_path), "3-1.4:1.1");
	assert_int_equal(p5_source_open(&src, &t, &o, NULL), GP_OK);
	src.poll(&src, 0.0, collect, &g);
	for (int k = 0; k < 3; k++)
		queue_report(d, 0);
	assert_int_equal(src.poll(&src, 0.05, collect, &g), 1);
	/* unplugged: the read fails, the glove is closed, one DISCONNECTED sample */
	d->gone = 1;
	d->present = 0;
	assert_int_equal(src.poll(&src, 0.1, collect, &g), 1);
	assert_int_equal(g.s[g.n - 1].flags, GLOVE_DISCONNECTED);
	assert_int_equal(g.s[g.n - 1].side, GLOVE_R);
	assert_string_equal(g.raw[g.n - 1], "(null)");
	assert_int_equal(d->closes, 1);
	assert_string_equal(src.status(&src, GLOVE_R), "disconnected, rescanning");
	/* rescans follow opt.rescan (1.5 s), not every poll */
	enums = f.enums;
	for (double now = 0.11; now < 1.45; now += 0.1)
		assert_int_equal(src.poll(&src, now, collect, &g), 0);
	assert_int_equal(f.enums, enums);
	assert_int_equal(src.poll(&src, 1.55, collect, &g), 0);
	assert_int_equal(f.enums, enums + 1);
	/* plugged back in: re-opened by the next scan, calibrated again, same side */
	d->present = 1;
	src.poll(&src, 2.0, collect, &g);
	assert_int_equal(d->opens, 1);
	src.poll(&src, 3.2, collect, &g);
	assert_int_equal(d->opens, 2);
	assert_int_equal(d->feat[12], 2);
	assert_int_equal(d->feat[6], 2);
	assert_int_equal(d->mouse_off, 2);
	for (int k = 0; k < 4; k++)
		queue_report(d, 0);
	assert_int_equal(src.poll(&src, 3.3, collect, &g), 2);
	assert_int_equal(g.s[g.n - 1].side, GLOVE_R);
	assert_int_equal(g.s[g.n - 1].flags, GLOVE_ORI_LOST);
	assert_non_null(strstr(g.raw[g.n - 2], "090403"));
	src.close(&src);
}

static void
test_side_by_button(void **state)
{
	static struct fake f;
	struct p5_transport t = fake_transport(&f);
	struct p5_options o;
	struct glove_source src;
	static struct got g;
	struct sides sd = { 0 };
	struct fdev *a, *b;

	(void)state;
	memset(&f, 0, sizeof(f));
	memset(&g, 0, sizeof(g));
	a = add_dev(&f, "1-1:1.1", 1);
	p5_options_default(&o, NULL);
	o.mouse_mode = P5_MOUSE_KEEP;
	o.on_side = on_side;
	o.on_side_ctx = &sd;
	assert_int_equal(p5_source_open(&src, &t, &o, NULL), GP_OK);
	src.poll(&src, 0.0, collect, &g);
	assert_int_equal(a->mouse_off, 0);
	assert_non_null(strstr(src.status(&src, GLOVE_L), "press A on the left glove"));
	/* no side yet: nothing is delivered */
	for (int k = 0; k < 4; k++)
		queue_report(a, 0);
	assert_int_equal(src.poll(&src, 0.1, collect, &g), 0);
	/* A pressed on it: it is the left glove, and the caller is told to remember it */
	queue_report(a, GLOVE_BTN_A);
	queue_report(a, 0);
	assert_int_equal(src.poll(&src, 0.2, collect, &g), 1);
	assert_int_equal(g.s[0].side, GLOVE_L);
	assert_int_equal(sd.n, 1);
	assert_int_equal(sd.side[0], GLOVE_L);
	assert_string_equal(sd.path[0], "1-1:1.1");
	/* a second glove appears: the right side is implied */
	b = add_dev(&f, "1-4:1.1", 1);
	src.poll(&src, 2.0, collect, &g);
	assert_int_equal(b->opens, 1);
	assert_int_equal(sd.n, 2);
	assert_int_equal(sd.side[1], GLOVE_R);
	assert_string_equal(sd.path[1], "1-4:1.1");
	assert_non_null(strstr(src.status(&src, GLOVE_R), "connected"));
	src.close(&src);
}

/* Sides learned by a button press are saved with p5_remember_on_side, and the next
 * session's configuration gives each glove its side at once. */
static void
test_side_remembered(void **state)
{
	static struct fake f;
	static struct got g;
	static struct gp_config cfg;
	struct p5_transport t = fake_transport(&f);
	struct p5_remember rem = { 0 };
	struct p5_options o;
	struct glove_source src;
	struct gp_error e;
	char dir[] = "/tmp/gp-p5hid-XXXXXX", path[64];
	struct fdev *a, *b;

	(void)state;
	assert_non_null(mkdtemp(dir));
	snprintf(path, sizeof(path), "%s/glovepup.conf", dir);
	memset(&f, 0, sizeof(f));
	memset(&g, 0, sizeof(g));
	a = add_dev(&f, "1-1:1.1", 1);
	b = add_dev(&f, "1-4:1.1", 1);
	p5_options_default(&o, NULL);
	rem.config_path = path;
	o.on_side = p5_remember_on_side;
	o.on_side_ctx = &rem;
	assert_int_equal(p5_source_open(&src, &t, &o, NULL), GP_OK);
	src.poll(&src, 0.0, collect, &g);
	for (int k = 0; k < 4; k++)
		queue_report(b, 0);
	assert_int_equal(src.poll(&src, 0.1, collect, &g), 0);
	queue_report(b, GLOVE_BTN_B);
	queue_report(b, 0);
	assert_int_equal(src.poll(&src, 0.2, collect, &g), 1);
	src.close(&src);
	assert_int_equal(rem.rc, GP_OK);
	assert_int_equal(rem.saved, 2);
	config_defaults(&cfg);
	assert_int_equal(config_load(&cfg, path, &e), GP_OK);
	assert_string_equal(cfg.p5_path[GLOVE_R], "1-4:1.1");
	assert_string_equal(cfg.p5_path[GLOVE_L], "1-1:1.1");
	/* next session: sides from the configuration, no button needed, nothing saved */
	memset(&g, 0, sizeof(g));
	a->is_open = b->is_open = 0;
	p5_options_default(&o, &cfg);
	assert_int_equal(p5_source_open(&src, &t, &o, NULL), GP_OK);
	src.poll(&src, 0.0, collect, &g);
	/* the reassembly locks on first (P5_CHUNK_LOCK) and a report waits for the next
	 * one's start: four reports give two samples */
	for (int k = 0; k < 4; k++) {
		queue_report(a, 0);
		queue_report(b, 0);
	}
	assert_int_equal(src.poll(&src, 0.1, collect, &g), 4);
	assert_int_equal(count_side(&g, GLOVE_L, GLOVE_ORI_LOST), 2);
	assert_int_equal(count_side(&g, GLOVE_R, GLOVE_ORI_LOST), 2);
	src.close(&src);
	unlink(path);
	rmdir(dir);
}

static void
test_open_failures(void **state)
{
	static struct fake f;
	struct p5_transport t = fake_transport(&f);
	struct p5_options o;
	struct glove_source src;
	static struct got g;
	struct fdev *d, *e;

	(void)state;
	memset(&f, 0, sizeof(f));
	memset(&g, 0, sizeof(g));
	d = add_dev(&f, "2-1:1.1", 1);
	d->deny = 1;
	p5_options_default(&o, NULL);
	snprintf(o.left_path, sizeof(o.left_path), "2-1:1.1");
	assert_int_equal(p5_source_open(&src, &t, &o, NULL), GP_OK);
	src.poll(&src, 0.0, collect, &g);
	assert_non_null(strstr(src.status(&src, GLOVE_L), "cannot open 2-1:1.1: Access denied"));
	/* permission fixed (udev rule): the next rescan opens it */
	d->deny = 0;
	src.poll(&src, 2.0, collect, &g);
	assert_int_equal(d->opens, 1);
	assert_non_null(strstr(src.status(&src, GLOVE_L), "connected"));
	/* a device whose feature 12 fails is not the glove's data interface */
	e = add_dev(&f, "2-2:1.1", 1);
	e->no_f12 = 1;
	src.poll(&src, 4.0, collect, &g);
	assert_int_equal(e->opens, 1);
	assert_int_equal(e->closes, 1);
	assert_non_null(strstr(src.status(&src, GLOVE_R), "feature report 12 failed"));
	src.close(&src);
}

static void
test_poll_is_bounded(void **state)
{
	static struct fake f;
	struct p5_transport t = fake_transport(&f);
	struct p5_options o;
	struct glove_source src;
	static struct got g;
	struct fdev *d;

	(void)state;
	memset(&f, 0, sizeof(f));
	memset(&g, 0, sizeof(g));
	d = add_dev(&f, "1-9:1.1", 1);
	p5_options_default(&o, NULL);
	assert_int_equal(p5_source_open(&src, &t, &o, NULL), GP_OK);
	src.poll(&src, 0.0, collect, &g);
	d->flood = 1;
	/* a device that never runs dry (zeros: no report) cannot hold the caller */
	assert_int_equal(src.poll(&src, 0.1, collect, &g), 0);
	assert_int_equal(src.poll(&src, 0.2, collect, &g), 0);
	src.close(&src);
}

/* A report's time is when its packets arrived (the transport's reader thread keeps them
 * while the caller is busy, say opening the other tower), not when the poll came. */
static void
test_sample_time_is_arrival(void **state)
{
	static struct fake f;
	struct p5_transport t = fake_transport(&f);
	struct p5_options o;
	struct glove_source src;
	static struct got g;
	struct fdev *d;

	(void)state;
	memset(&f, 0, sizeof(f));
	memset(&g, 0, sizeof(g));
	d = add_dev(&f, "1-2:1.1", 1);
	p5_options_default(&o, NULL);
	snprintf(o.right_path, sizeof(o.right_path), "1-2:1.1");
	assert_int_equal(p5_source_open(&src, &t, &o, NULL), GP_OK);
	src.poll(&src, 0.0, collect, &g);
	for (int k = 0; k < 4; k++)
		queue_report(d, 0);
	d->age = 0.3;
	assert_true(src.poll(&src, 1.0, collect, &g) >= 2);
	for (int i = 0; i < g.n; i++)
		assert_float_equal(g.s[i].t, 0.7, 1e-9);
	/* an age reaching back before the glove's previous report is cut to it */
	g.n = 0;
	for (int k = 0; k < 2; k++)
		queue_report(d, 0);
	d->age = 5.0;
	assert_true(src.poll(&src, 1.1, collect, &g) >= 1);
	for (int i = 0; i < g.n; i++)
		assert_float_equal(g.s[i].t, 0.7, 1e-9);
	src.close(&src);
}

/* An unplugged tower says "unplugged": after its read failed and the scans no longer find
 * it in sysfs, and when libusb still lists it but it cannot be opened.  A tower that is
 * there but refuses the open still says "cannot open", and only on its own side. */
static void
test_unplugged_says_so(void **state)
{
	static struct fake f;
	struct p5_transport t = fake_transport(&f);
	struct p5_options o;
	struct glove_source src;
	static struct got g;
	struct fdev *d;

	(void)state;
	memset(&f, 0, sizeof(f));
	memset(&g, 0, sizeof(g));
	t.present = f_present;
	d = add_dev(&f, "1-2:1.1", 1);
	p5_options_default(&o, NULL);
	snprintf(o.right_path, sizeof(o.right_path), "1-2:1.1");
	assert_int_equal(p5_source_open(&src, &t, &o, NULL), GP_OK);
	src.poll(&src, 0.0, collect, &g);
	for (int k = 0; k < 4; k++)
		queue_report(d, 0);
	assert_int_equal(src.poll(&src, 0.05, collect, &g), 2);
	d->gone = 1;
	d->present = 0;
	d->unplugged = 1;
	assert_int_equal(src.poll(&src, 0.1, collect, &g), 1);
	assert_int_equal(g.s[g.n - 1].flags, GLOVE_DISCONNECTED);
	src.poll(&src, 1.7, collect, &g);
	assert_string_equal(src.status(&src, GLOVE_R), "unplugged, rescanning");
	assert_string_equal(src.status(&src, GLOVE_L), "no glove, rescanning");
	/* still listed by libusb, gone from sysfs: the open fails */
	d->present = 1;
	d->deny = 1;
	src.poll(&src, 3.3, collect, &g);
	assert_string_equal(src.status(&src, GLOVE_R), "unplugged (1-2:1.1); rescanning");
	assert_string_equal(src.status(&src, GLOVE_L), "no glove, rescanning");
	/* there, but refusing: a permission problem, said as such */
	d->unplugged = 0;
	src.poll(&src, 4.9, collect, &g);
	assert_non_null(strstr(src.status(&src, GLOVE_R), "cannot open 1-2:1.1: Access denied"));
	/* plugged back in and allowed: connected again */
	d->deny = 0;
	src.poll(&src, 6.5, collect, &g);
	assert_non_null(strstr(src.status(&src, GLOVE_R), "connected"));
	src.close(&src);
}

/* With one glove open and its tower the only one present, rescans do not enumerate
 * (hid_enumerate opens every tower and stalls the poll); a new tower, or one present but
 * not open, does. */
static void
test_rescan_only_on_change(void **state)
{
	static struct fake f;
	struct p5_transport t = fake_transport(&f);
	struct p5_options o;
	struct glove_source src;
	static struct got g;
	struct fdev *right;

	(void)state;
	memset(&f, 0, sizeof(f));
	memset(&g, 0, sizeof(g));
	t.presence = f_presence;
	f.fp = 1000;
	f.npresent = 1;
	add_dev(&f, "1-2:1.0", 0);
	right = add_dev(&f, "1-2:1.1", 1);
	p5_options_default(&o, NULL);
	snprintf(o.right_path, sizeof(o.right_path), "1-2:1.1");
	assert_int_equal(p5_source_open(&src, &t, &o, NULL), GP_OK);
	src.poll(&src, 0.0, collect, &g);
	assert_int_equal(f.enums, 1);
	assert_int_equal(right->opens, 1);
	for (int i = 1; i <= 10; i++)
		src.poll(&src, 2.0 * i, collect, &g);
	assert_int_equal(f.enums, 1);
	/* a second tower plugged in: a new fingerprint */
	f.fp = 2000;
	f.npresent = 2;
	src.poll(&src, 30.0, collect, &g);
	assert_int_equal(f.enums, 2);
	/* it did not open (not listed yet): present > open keeps enumerating */
	src.poll(&src, 32.0, collect, &g);
	assert_int_equal(f.enums, 3);
	/* unknown presence: every rescan enumerates, as before */
	f.fp = -1;
	src.poll(&src, 34.0, collect, &g);
	src.poll(&src, 36.0, collect, &g);
	assert_int_equal(f.enums, 5);
	src.close(&src);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_two_towers_by_path),
		cmocka_unit_test(test_disconnect_and_reopen),
		cmocka_unit_test(test_side_by_button),
		cmocka_unit_test(test_side_remembered),
		cmocka_unit_test(test_open_failures),
		cmocka_unit_test(test_poll_is_bounded),
		cmocka_unit_test(test_rescan_only_on_change),
		cmocka_unit_test(test_sample_time_is_arrival),
		cmocka_unit_test(test_unplugged_says_so),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
