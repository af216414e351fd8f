/* p5_hid.c - the P5 transport over hidapi-libusb: the only file that includes hidapi.h.
 * The kernel ignores the P5, so hidraw would see nothing; libusb opens it directly. */
#include "input/p5_source.h"
#include "input/p5_sysfs.h"
#include "input/p5_transport.h"

#include <hidapi.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <wchar.h>

struct hid_ctx {
	char err[256];
};

static struct hid_ctx the_ctx;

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

static void *
hid_t_open(void *ctx, const char *path)
{
	(void)ctx;
	return hid_open_path(path);
}

static int
hid_t_read(void *ctx, void *dev, uint8_t *buf, size_t n)
{
	(void)ctx;
	return hid_read_timeout(dev, buf, n, 0);
}

static int
hid_t_get_feature(void *ctx, void *dev, uint8_t *buf, size_t n)
{
	(void)ctx;
	return hid_get_feature_report(dev, buf, n);
}

static int
hid_t_send_feature(void *ctx, void *dev, const uint8_t *buf, size_t n)
{
	(void)ctx;
	return hid_send_feature_report(dev, buf, n);
}

static void
hid_t_close(void *ctx, void *dev)
{
	(void)ctx;
	hid_close(dev);
}

static const char *
hid_t_error(void *ctx, void *dev)
{
	struct hid_ctx *c = ctx;
	const wchar_t *w = hid_error(dev);

	/* %ls converts through the C locale; a message outside it comes out truncated, which
	 * beats none */
	if (w == NULL || snprintf(c->err, sizeof(c->err), "%ls", w) < 0)
		snprintf(c->err, sizeof(c->err), "unknown hidapi error");
	/* hidapi-libusb 0.13 keeps no reason for a failed enumerate or open */
	if (strncmp(c->err, "hid_error is not implemented", 28) == 0)
		snprintf(c->err, sizeof(c->err), "no reason given (often no permission)");
	return c->err;
}

static void
hid_t_fini(void *ctx)
{
	(void)ctx;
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
	t->enumerate = hid_t_enumerate;
	t->open = hid_t_open;
	t->read = hid_t_read;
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
