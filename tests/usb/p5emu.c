/* SPDX-License-Identifier: MIT */
/* p5emu.c - an emulated P5 tower at the USB level, for end-to-end tests of the real
 * glovepup binary through hidapi-libusb and libusb: umockdev fakes sysfs and
 * /dev/bus/usb, and this program answers the usbdevfs ioctls the way a P5 would
 * (descriptors, feature reports 9/12/6/5 with the captured bytes of docs/p5-protocol.md,
 * GET_REPORT / SET_REPORT, interrupt IN packets from a stream file), with unplug, replug
 * and faults.  It also writes stream files from poses (`gen`), through tests/input/p5_sim.h.
 *
 *   p5emu gen POSES > STREAM
 *   umockdev-wrapper p5emu run [--log FILE] [--hold] [--stop] --tower STREAM[,OPT...]
 *       [--tower ...] -- CMD...
 *
 * Tower i sits on USB port 1-(2+i).  OPT: left (glove type 1 in feature 12), eacces (the
 * device node refuses to open), wrongid (feature replies carry another report ID),
 * nof9 (feature 9 stalls), hold (this tower's packets wait for a URB however late, the
 * clock going on: no drop but the stream's own, whatever the machine's load).  --hold: every
 * packet waits for a URB however late, the stream's clock stopped meanwhile, so a loaded
 * machine loses nothing (tests wait on events, not on time); --stop: SIGINT to CMD once
 * every stream has been played and reaped.  See tests/usb/README for the file formats. */
#define _GNU_SOURCE
#define _XOPEN_SOURCE 700
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <grp.h>
#include <linux/usbdevice_fs.h>
#include <signal.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <glib.h>
#include <umockdev.h>

#include "input/p5_sim.h"

#define MAX_TOWERS 2
#define CHUNK_MAX 64
#define LATE_DROP 0.1    /* a packet no URB took within this many seconds is lost */

enum ev_kind { EV_CHUNK, EV_UNPLUG, EV_REPLUG, EV_STALL, EV_END };

struct event {
	double t;
	int kind;
	int len;                  /* EV_CHUNK: bytes; EV_STALL: unused */
	double dur;               /* EV_STALL: seconds */
	uint8_t b[CHUNK_MAX];
	int line;
};

struct conn;

/* One plug-in of a tower: a device node and its ioctl handler. */
struct dev {
	struct tower *tw;
	int gone;
	char devnode[64];
	char syspath[128];
	UMockdevIoctlBase *handler;
	GList *conns;
};

struct tower {
	int idx;
	char file[512];
	struct event *ev;
	size_t nev, next;
	int left, eacces, wrongid, nof9, hold;
	int present;
	struct dev *dev;
	double t0;                /* monotonic time of the first interrupt URB; <0 before */
	double st;                /* stream time reached (seconds from t0; --hold lags) */
	double wall;              /* monotonic time st was reached at */
	double stall_until;       /* stream time */
	int played;               /* every event is done (logged once) */
	unsigned long reaped;     /* data packets the command took back */
	unsigned long sent, dropped, stalls;
	int last_dropped;         /* the previous packet was dropped too: log runs once */
	uint8_t mouse_mode;
};

struct conn {
	struct dev *dev;
	GQueue reapable;          /* UMockdevIoctlData of completed URBs */
	GQueue in_wait;           /* interrupt IN URBs waiting for a packet */
	GQueue in_buf;            /* and their buffers (UMockdevIoctlData, same order) */
};

static struct tower towers[MAX_TOWERS];
static int ntowers;
static UMockdevTestbed *bed;
static FILE *logfp;
static GMutex lock;
static GMainLoop *loop;
static int next_devnum = 2;
static int child_status = -1;
static GPid child_pid;
static int hold, stop_at_end, stopped;

static double
now_mono(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static void
logln(const struct tower *tw, const char *fmt, ...) G_GNUC_PRINTF(2, 3);

static void
logln(const struct tower *tw, const char *fmt, ...)
{
	va_list ap;

	if (logfp == NULL)
		return;
	fprintf(logfp, "%.6f tower%d ", now_mono(), tw->idx);
	va_start(ap, fmt);
	vfprintf(logfp, fmt, ap);
	va_end(ap);
	fputc('\n', logfp);
	fflush(logfp);
}

static void
hexs(const uint8_t *b, int n, char *out)
{
	for (int i = 0; i < n; i++)
		sprintf(out + 2 * i, "%02x", b[i]);
	out[2 * n] = '\0';
}

static int
unhex(const char *s, uint8_t *b, int max)
{
	int n = 0;

	while (*s != '\0' && *s != '\n' && *s != ' ') {
		unsigned v;

		if (n >= max || sscanf(s, "%2x", &v) != 1 || s[1] == '\0')
			return -1;
		b[n++] = (uint8_t)v;
		s += 2;
	}
	return n;
}

/* --- descriptors ------------------------------------------------------------------- */

static const uint8_t dev_desc[18] = {
	0x12, 0x01, 0x10, 0x01, 0x00, 0x00, 0x00, 0x08, 0x7f, 0x0d, 0x00, 0x01, 0x00, 0x04,
	0x01, 0x02, 0x03, 0x01
};

/* Feature report IDs and sizes (ID included) from the Windows capture's table. */
static const int feat_id[] = { 1, 2, 5, 6, 7, 8, 9, 10, 11, 12 };
static const int feat_len[] = { 2, 4, 2, 6, 8, 8, 3, 2, 4, 62 };

/* The data interface: vendor use of usage page 0x8C, input report 1 of 24 bytes and the
 * feature reports above; items built from the HID 1.11 short-item encoding. */
static size_t
data_report_desc(uint8_t *d)
{
	size_t n = 0;

	d[n++] = 0x06; d[n++] = 0x8c; d[n++] = 0x00;      /* usage page 0x8C */
	d[n++] = 0x09; d[n++] = 0x01;                     /* usage 1 */
	d[n++] = 0xa1; d[n++] = 0x01;                     /* collection application */
	d[n++] = 0x15; d[n++] = 0x00;                     /* logical min 0 */
	d[n++] = 0x26; d[n++] = 0xff; d[n++] = 0x00;      /* logical max 255 */
	d[n++] = 0x75; d[n++] = 0x08;                     /* report size 8 */
	d[n++] = 0x85; d[n++] = 0x01;                     /* report ID 1 */
	d[n++] = 0x09; d[n++] = 0x01;
	d[n++] = 0x95; d[n++] = 23;                       /* report count */
	d[n++] = 0x81; d[n++] = 0x02;                     /* input (data, var, abs) */
	for (size_t i = 0; i < sizeof(feat_id) / sizeof(feat_id[0]); i++) {
		d[n++] = 0x85; d[n++] = (uint8_t)feat_id[i];
		d[n++] = 0x09; d[n++] = 0x01;
		d[n++] = 0x95; d[n++] = (uint8_t)(feat_len[i] - 1);
		d[n++] = 0xb1; d[n++] = 0x02;             /* feature */
	}
	d[n++] = 0xc0;
	return n;
}

/* The mouse-mode interface: a three-button relative mouse, 3-byte reports. */
static const uint8_t mouse_report_desc[] = {
	0x05, 0x01, 0x09, 0x02, 0xa1, 0x01, 0x09, 0x01, 0xa1, 0x00, 0x05, 0x09, 0x19, 0x01,
	0x29, 0x03, 0x15, 0x00, 0x25, 0x01, 0x95, 0x03, 0x75, 0x01, 0x81, 0x02, 0x95, 0x01,
	0x75, 0x05, 0x81, 0x01, 0x05, 0x01, 0x09, 0x30, 0x09, 0x31, 0x15, 0x81, 0x25, 0x7f,
	0x75, 0x08, 0x95, 0x02, 0x81, 0x06, 0xc0, 0xc0
};

static size_t
config_desc(uint8_t *d)
{
	uint8_t rd[256];
	size_t rl = data_report_desc(rd), n = 0;
	const size_t ml = sizeof(mouse_report_desc);
	const uint8_t head[9] = { 0x09, 0x02, 59, 0, 2, 1, 0, 0x80, 50 };
	/* interface, HID class descriptor, one interrupt IN endpoint each */
	const uint8_t if0[25] = { 9, 4, 0, 0, 1, 3, 0, 0, 0, 9, 0x21, 0x10, 0x01, 0, 1, 0x22,
		(uint8_t)ml, 0, 7, 5, 0x82, 3, 4, 0, 10 };
	const uint8_t if1[25] = { 9, 4, 1, 0, 1, 3, 0, 0, 0, 9, 0x21, 0x10, 0x01, 0, 1, 0x22,
		(uint8_t)rl, (uint8_t)(rl >> 8), 7, 5, 0x81, 3, 8, 0, 8 };

	memcpy(d + n, head, 9); n += 9;
	memcpy(d + n, if0, 25); n += 25;
	memcpy(d + n, if1, 25); n += 25;
	return n;
}

/* --- feature reports (docs/p5-protocol.md appendix) -------------------------------------- */

static int
feature_reply(struct tower *tw, int id, uint8_t *out)
{
	static const char f6[] = "06ededb31d4f";
	char hex[160];
	int n;

	switch (id) {
	case 12:
		snprintf(hex, sizeof(hex), "%s", f12_hex);
		break;
	case 6: snprintf(hex, sizeof(hex), "%s", f6); break;
	case 9:
		if (tw->nof9)
			return -1;
		snprintf(hex, sizeof(hex), "090403");
		break;
	case 5: snprintf(hex, sizeof(hex), "05%02x", tw->mouse_mode); break;
	case 10: snprintf(hex, sizeof(hex), "0a05"); break;
	case 11: snprintf(hex, sizeof(hex), "0b000201"); break;
	case 2: snprintf(hex, sizeof(hex), "02000053"); break;
	default: return -1;
	}
	n = unhex(hex, out, 64);
	if (id == 12 && tw->left)
		out[1] = 1;
	if (tw->wrongid)
		out[0] = (uint8_t)(id == 6 ? 9 : 6);
	return n;
}

/* --- URB handling ------------------------------------------------------------------- */

static struct conn *
conn_of(UMockdevIoctlClient *client, struct dev *d)
{
	struct conn *c = g_object_get_data(G_OBJECT(client), "p5conn");

	if (c == NULL) {
		c = g_new0(struct conn, 1);
		c->dev = d;
		g_queue_init(&c->reapable);
		g_queue_init(&c->in_wait);
		g_queue_init(&c->in_buf);
		g_object_set_data(G_OBJECT(client), "p5conn", c);
		d->conns = g_list_append(d->conns, c);
	}
	return c;
}

static void
urb_finish(struct conn *c, UMockdevIoctlData *ud, int status, int actual)
{
	struct usbdevfs_urb *urb = (struct usbdevfs_urb *)ud->data;

	urb->status = status;
	urb->actual_length = actual;
	g_queue_push_tail(&c->reapable, ud);
}

/* A control transfer: setup packet first, data after it. */
static void
control(struct conn *c, UMockdevIoctlData *ud, uint8_t *buf, int buflen)
{
	struct tower *tw = c->dev->tw;
	uint8_t rt = buf[0], req = buf[1];
	unsigned val = buf[2] | buf[3] << 8, idx = buf[4] | buf[5] << 8;
	unsigned len = buf[6] | buf[7] << 8;
	uint8_t *data = buf + 8, reply[300];
	int n = -1;

	if (len > (unsigned)buflen - 8)
		len = (unsigned)buflen - 8;
	if (rt == 0x80 && req == 6) {                      /* GET_DESCRIPTOR, device */
		if (val >> 8 == 1) {
			memcpy(reply, dev_desc, sizeof(dev_desc));
			n = sizeof(dev_desc);
		} else if (val >> 8 == 2) {
			n = (int)config_desc(reply);
		} else if (val == 0x0300) {
			const uint8_t langs[4] = { 4, 3, 0x09, 0x04 };

			memcpy(reply, langs, 4);
			n = 4;
		} else if (val == 0x0303) {
			reply[0] = 2; reply[1] = 3;       /* the empty serial number */
			n = 2;
		}
		/* product and manufacturer strings fail, as in the capture */
	} else if (rt == 0x81 && req == 6 && val >> 8 == 0x22) {  /* HID report descriptor */
		if (idx == 1) {
			n = (int)data_report_desc(reply);
		} else {
			memcpy(reply, mouse_report_desc, sizeof(mouse_report_desc));
			n = sizeof(mouse_report_desc);
		}
	} else if (rt == 0xa1 && req == 1 && idx == 1) {   /* GET_REPORT */
		if (val >> 8 == 3) {
			n = feature_reply(tw, val & 0xff, reply);
			logln(tw, "get_feature %u -> %d", val & 0xff, n);
		}
	} else if (rt == 0x21 && req == 9 && idx == 1) {   /* SET_REPORT */
		char hex[2 * 64 + 1];

		hexs(data, len > 64 ? 64 : (int)len, hex);
		logln(tw, "set_report %u %s", val, hex);
		if (val == 0x0305 && len >= 2)
			tw->mouse_mode = data[1];
		urb_finish(c, ud, 0, (int)len);
		return;
	} else if ((rt & 0x60) == 0 || (rt == 0x21 && req == 0x0a)) {
		/* SET_CONFIGURATION, SET_INTERFACE, SET_IDLE ...: accepted */
		urb_finish(c, ud, 0, 0);
		return;
	}
	if (n < 0) {
		urb_finish(c, ud, -EPIPE, 0);
		return;
	}
	if ((unsigned)n > len)
		n = (int)len;
	memcpy(data, reply, (size_t)n);
	urb_finish(c, ud, 0, n);
}

static gboolean
on_ioctl(UMockdevIoctlBase *h, UMockdevIoctlClient *client, gpointer user)
{
	struct dev *d = user;
	struct tower *tw = d->tw;
	UMockdevIoctlData *arg = umockdev_ioctl_client_get_arg(client);
	gulong request = umockdev_ioctl_client_get_request(client);
	struct conn *c;

	(void)h;
	g_mutex_lock(&lock);
	c = conn_of(client, d);
	if (getenv("P5EMU_DEBUG") != NULL)
		logln(tw, "ioctl %#lx%s", request, d->gone ? " (gone)" : "");
	/* unplugged: what was in flight can still be reaped (killed, -ESHUTDOWN), as with
	 * USBDEVFS_CAP_REAP_AFTER_DISCONNECT; everything else fails with ENODEV */
	if (d->gone && request != USBDEVFS_DISCARDURB && request != USBDEVFS_REAPURB &&
	    request != USBDEVFS_REAPURBNDELAY) {
		umockdev_ioctl_client_complete(client, -1, ENODEV);
		goto out;
	}
	switch (request) {
	case USBDEVFS_GET_CAPABILITIES: {
		UMockdevIoctlData *x = umockdev_ioctl_data_resolve(arg, 0, sizeof(guint32), NULL);

		*(guint32 *)x->data = USBDEVFS_CAP_BULK_CONTINUATION |
		    USBDEVFS_CAP_NO_PACKET_SIZE_LIM | USBDEVFS_CAP_REAP_AFTER_DISCONNECT;
		umockdev_ioctl_client_complete(client, 0, 0);
		break;
	}
	case USBDEVFS_CLAIMINTERFACE:
	case USBDEVFS_RELEASEINTERFACE:
	case USBDEVFS_SETINTERFACE:
	case USBDEVFS_SETCONFIGURATION:
	case USBDEVFS_CLEAR_HALT:
	case USBDEVFS_RESET:
	case USBDEVFS_RESETEP:
	case USBDEVFS_DISCONNECT_CLAIM:
		umockdev_ioctl_client_complete(client, 0, 0);
		break;
	case USBDEVFS_GETDRIVER:
	case USBDEVFS_IOCTL:
		/* no kernel driver is bound: the P5 is on the HID ignore list */
		umockdev_ioctl_client_complete(client, -1, ENODATA);
		break;
	case USBDEVFS_SUBMITURB: {
		UMockdevIoctlData *ud = umockdev_ioctl_data_resolve(arg, 0,
		    sizeof(struct usbdevfs_urb), NULL);
		struct usbdevfs_urb *urb = (struct usbdevfs_urb *)ud->data;
		UMockdevIoctlData *bd = umockdev_ioctl_data_resolve(ud,
		    offsetof(struct usbdevfs_urb, buffer), (gsize)urb->buffer_length, NULL);

		g_object_ref(ud);
		if (urb->type == USBDEVFS_URB_TYPE_CONTROL && bd != NULL &&
		    urb->buffer_length >= 8) {
			control(c, ud, bd->data, urb->buffer_length);
		} else if (urb->type == USBDEVFS_URB_TYPE_INTERRUPT && urb->endpoint == 0x81 &&
		    bd != NULL) {
			if (tw->t0 < 0) {
				tw->t0 = tw->wall = now_mono();
				tw->st = 0;
				logln(tw, "stream starts");
			}
			g_queue_push_tail(&c->in_wait, ud);
			g_queue_push_tail(&c->in_buf, bd);
		} else if (urb->type == USBDEVFS_URB_TYPE_INTERRUPT && urb->endpoint == 0x82) {
			/* mouse mode reports: never sent (the glove only has the LED stream here) */
			g_queue_push_tail(&c->in_wait, ud);
			g_queue_push_tail(&c->in_buf, NULL);
		} else {
			g_object_unref(ud);
			umockdev_ioctl_client_complete(client, -1, EINVAL);
			break;
		}
		umockdev_ioctl_client_complete(client, 0, 0);
		break;
	}
	case USBDEVFS_REAPURB:
	case USBDEVFS_REAPURBNDELAY: {
		UMockdevIoctlData *ud = g_queue_pop_head(&c->reapable);
		UMockdevIoctlData *p;

		if (ud == NULL) {
			umockdev_ioctl_client_complete(client, -1, d->gone ? ENODEV : EAGAIN);
			break;
		}
		p = umockdev_ioctl_data_resolve(arg, 0, sizeof(gpointer), NULL);
		umockdev_ioctl_data_set_ptr(p, 0, ud);
		{
			struct usbdevfs_urb *urb = (struct usbdevfs_urb *)ud->data;

			if (urb->type == USBDEVFS_URB_TYPE_INTERRUPT && urb->endpoint == 0x81) {
				char hex[2 * CHUNK_MAX + 1] = "";
				int n = urb->actual_length;

				/* resolve() pointed the local copy at the local buffer */
				if (urb->status == 0 && n > 0 && n <= CHUNK_MAX) {
					hexs(urb->buffer, n, hex);
					tw->reaped++;
				}
				logln(tw, "reap %d %d %s", urb->status, n, hex);
			}
		}
		umockdev_ioctl_client_complete(client, 0, 0);
		g_object_unref(ud);
		break;
	}
	case USBDEVFS_DISCARDURB: {
		gulong addr = *(gulong *)arg->data;
		int done = 0;

		for (GList *l = c->in_wait.head, *m = c->in_buf.head; l != NULL;
		    l = l->next, m = m->next) {
			UMockdevIoctlData *ud = l->data;

			if (ud->client_addr == addr) {
				g_queue_delete_link(&c->in_wait, l);
				g_queue_delete_link(&c->in_buf, m);
				urb_finish(c, ud, -ENOENT, 0);
				done = 1;
				break;
			}
		}
		umockdev_ioctl_client_complete(client, done ? 0 : -1, done ? 0 : EINVAL);
		break;
	}
	default:
		umockdev_ioctl_client_complete(client, -1, ENOTTY);
		break;
	}
out:
	g_mutex_unlock(&lock);
	return TRUE;
}

/* --- plugging ---------------------------------------------------------------------- */

static void
tower_plug(struct tower *tw)
{
	struct dev *d = g_new0(struct dev, 1);
	uint8_t cd[128];
	size_t cl = config_desc(cd);
	char hex[2 * 160 + 1], *desc, node[512];
	int devnum = next_devnum++;
	GError *err = NULL;

	hexs(dev_desc, 18, hex);
	hexs(cd, (int)cl, hex + 36);
	d->tw = tw;
	snprintf(d->devnode, sizeof(d->devnode), "/dev/bus/usb/001/%03d", devnum);
	snprintf(d->syspath, sizeof(d->syspath), "/sys/devices/pci0000:00/0000:00:14.0/usb1/1-%d",
	    2 + tw->idx);
	d->handler = umockdev_ioctl_base_new();
	g_signal_connect(d->handler, "handle-ioctl", G_CALLBACK(on_ioctl), d);
	if (!umockdev_testbed_attach_ioctl(bed, d->devnode, d->handler, &err)) {
		fprintf(stderr, "p5emu: attach_ioctl %s: %s\n", d->devnode, err->message);
		exit(2);
	}
	desc = g_strdup_printf(
	    "P: /devices/pci0000:00/0000:00:14.0/usb1/1-%d\n"
	    "N: bus/usb/001/%03d\n"
	    "E: DEVNAME=/dev/bus/usb/001/%03d\n"
	    "E: DEVTYPE=usb_device\n"
	    "E: DRIVER=usb\n"
	    "E: BUSNUM=001\n"
	    "E: DEVNUM=%03d\n"
	    "E: PRODUCT=d7f/100/400\n"
	    "E: SUBSYSTEM=usb\n"
	    "A: busnum=1\\n\n"
	    "A: devnum=%d\\n\n"
	    "A: idVendor=0d7f\\n\n"
	    "A: idProduct=0100\\n\n"
	    "A: bcdDevice=0400\\n\n"
	    "A: bConfigurationValue=1\\n\n"
	    "A: bNumInterfaces= 2\\n\n"
	    "A: speed=1.5\\n\n"
	    "H: descriptors=%s\n",
	    2 + tw->idx, devnum, devnum, devnum, devnum, hex);
	if (!umockdev_testbed_add_from_string(bed, desc, &err)) {
		fprintf(stderr, "p5emu: add device: %s\n", err->message);
		exit(2);
	}
	g_free(desc);
	if (tw->eacces) {
		snprintf(node, sizeof(node), "%s%s", umockdev_testbed_get_root_dir(bed),
		    d->devnode);
		chmod(node, 0);
	}
	tw->dev = d;
	tw->present = 1;
	logln(tw, "plugged %s", d->devnode);
}

static void
tower_unplug(struct tower *tw)
{
	struct dev *d = tw->dev;

	if (!tw->present)
		return;
	d->gone = 1;
	for (GList *l = d->conns; l != NULL; l = l->next) {
		struct conn *c = l->data;
		UMockdevIoctlData *ud;

		while ((ud = g_queue_pop_head(&c->in_wait)) != NULL) {
			g_queue_pop_head(&c->in_buf);
			urb_finish(c, ud, -ESHUTDOWN, 0);
		}
	}
	umockdev_testbed_remove_device(bed, d->syspath);
	tw->present = 0;
	logln(tw, "unplugged %s", d->devnode);
}

/* --- the stream --------------------------------------------------------------------- */

/* Complete a waiting interrupt URB of the data endpoint with e's bytes; 0 when none
 * is waiting. */
static int
deliver(struct tower *tw, const struct event *e)
{
	for (GList *l = tw->dev->conns; l != NULL; l = l->next) {
		struct conn *c = l->data;

		for (GList *m = c->in_buf.head, *k = c->in_wait.head; m != NULL;
		    m = m->next, k = k->next) {
			UMockdevIoctlData *bd = m->data, *ud = k->data;
			struct usbdevfs_urb *urb = (struct usbdevfs_urb *)ud->data;
			int n;

			if (bd == NULL)
				continue;
			n = e->len < urb->buffer_length ? e->len : urb->buffer_length;
			memcpy(bd->data, e->b, (size_t)n);
			g_queue_delete_link(&c->in_wait, k);
			g_queue_delete_link(&c->in_buf, m);
			urb_finish(c, ud, 0, n);
			tw->sent++;
			return 1;
		}
	}
	return 0;
}

/* Every pending interrupt URB of the data endpoint fails with -EPIPE. */
static void
stall_all(struct tower *tw)
{
	for (GList *l = tw->dev->conns; l != NULL; l = l->next) {
		struct conn *c = l->data;

		for (GList *m = c->in_buf.head, *k = c->in_wait.head; m != NULL;) {
			GList *mn = m->next, *kn = k->next;

			if (m->data != NULL) {
				urb_finish(c, k->data, -EPIPE, 0);
				g_queue_delete_link(&c->in_wait, k);
				g_queue_delete_link(&c->in_buf, m);
				tw->stalls++;
			}
			m = mn;
			k = kn;
		}
	}
}

/* --stop: once every tower's events are done and each packet sent has been reaped. */
static void
maybe_stop(void)
{
	if (!stop_at_end || stopped || child_pid <= 0)
		return;
	for (int i = 0; i < ntowers; i++)
		if (!towers[i].played || towers[i].reaped < towers[i].sent)
			return;
	stopped = 1;
	logln(&towers[0], "every stream played: SIGINT to the command");
	kill(child_pid, SIGINT);
}

static gboolean
tick(gpointer user)
{
	double now = now_mono();

	(void)user;
	g_mutex_lock(&lock);
	for (int i = 0; i < ntowers; i++) {
		struct tower *tw = &towers[i];
		double st;

		if (tw->t0 < 0)
			continue;
		/* stream time: the wall clock since the first URB, or with --hold what of it
		 * passed while no packet was kept waiting */
		st = hold ? tw->st + (now - tw->wall) : now - tw->t0;
		while (tw->next < tw->nev && tw->ev[tw->next].t <= st) {
			struct event *e = &tw->ev[tw->next];

			if (e->kind == EV_UNPLUG) {
				tower_unplug(tw);
			} else if (e->kind == EV_REPLUG) {
				if (!tw->present)
					tower_plug(tw);
			} else if (e->kind == EV_STALL) {
				tw->stall_until = e->t + e->dur;
				logln(tw, "stall %.3f s", e->dur);
			} else if (e->kind == EV_END) {
				logln(tw, "end of stream");
			} else if (!tw->present || e->t < tw->stall_until) {
				tw->dropped++;
			} else if (!deliver(tw, e)) {
				if (hold) {
					st = e->t;  /* the clock waits with the packet */
					break;
				}
				if (tw->hold || st - e->t <= LATE_DROP)
					break;  /* the device holds it until a URB comes */
				if (!tw->last_dropped)
					logln(tw, "dropped line %d: no URB waiting", e->line);
				tw->last_dropped = 1;
				tw->next++;
				continue;
			}
			tw->last_dropped = 0;
			tw->next++;
		}
		tw->st = st;
		tw->wall = now;
		if (tw->present && st < tw->stall_until)
			stall_all(tw);
		if (tw->next == tw->nev && !tw->played) {
			tw->played = 1;
			logln(tw, "stream played");
		}
	}
	maybe_stop();
	g_mutex_unlock(&lock);
	return G_SOURCE_CONTINUE;
}

/* Stream file: "T chunk HEX", "T unplug", "T replug", "T stall SECONDS", "T end",
 * comments (#) and blank lines; times in seconds from the tower's first interrupt URB,
 * non-decreasing. */
static int
load_stream(struct tower *tw)
{
	FILE *f = fopen(tw->file, "r");
	char line[512];
	size_t cap = 0;
	int ln = 0;
	double last = 0;

	if (f == NULL) {
		fprintf(stderr, "p5emu: %s: %s\n", tw->file, strerror(errno));
		return -1;
	}
	while (fgets(line, sizeof(line), f) != NULL) {
		struct event e;
		char kind[16], arg[256];
		int k;

		ln++;
		if (line[0] == '#' || line[0] == '\n')
			continue;
		memset(&e, 0, sizeof(e));
		e.line = ln;
		arg[0] = '\0';
		k = sscanf(line, "%lf %15s %255s", &e.t, kind, arg);
		if (k < 2 || e.t < last) {
			fprintf(stderr, "p5emu: %s:%d: bad line (or time going back)\n", tw->file, ln);
			fclose(f);
			return -1;
		}
		last = e.t;
		if (strcmp(kind, "chunk") == 0) {
			e.kind = EV_CHUNK;
			e.len = unhex(arg, e.b, CHUNK_MAX);
			if (e.len <= 0)
				goto bad;
		} else if (strcmp(kind, "unplug") == 0) {
			e.kind = EV_UNPLUG;
		} else if (strcmp(kind, "replug") == 0) {
			e.kind = EV_REPLUG;
		} else if (strcmp(kind, "stall") == 0) {
			e.kind = EV_STALL;
			if (sscanf(arg, "%lf", &e.dur) != 1 || e.dur < 0)
				goto bad;
		} else if (strcmp(kind, "end") == 0) {
			e.kind = EV_END;
		} else {
			goto bad;
		}
		if (tw->nev == cap) {
			cap = cap ? 2 * cap : 1024;
			tw->ev = g_realloc_n(tw->ev, cap, sizeof(*tw->ev));
		}
		tw->ev[tw->nev++] = e;
		continue;
bad:
		fprintf(stderr, "p5emu: %s:%d: bad %s line\n", tw->file, ln, kind);
		fclose(f);
		return -1;
	}
	fclose(f);
	return 0;
}

/* --- gen: poses in, packets out ------------------------------------------------------ */

struct key {
	double t, pos[3], ypr[3];
	unsigned fing[5], buttons;
	int visible;  /* LEDs shown, 4 by default */
};

/* Poses file: "T x y z yaw pitch roll thumb index middle ring pinky [buttons]" keyframes
 * (metres and degrees in the tower frame, z away from the tower; bends 0..63), linearly
 * interpolated; "@rate HZ" (default 41.7); "T unplug|replug|stall S|end" pass through;
 * "T garbage HEX" and "T short HEX" insert a packet as given between reports. */
static int
gen(const char *path)
{
	FILE *f = fopen(path, "r");
	struct key keys[256];
	char line[512], extra[64][160];
	double extra_t[64], rate = 41.7;
	int nk = 0, nx = 0, ln = 0;
	static const int order[8] = { 0, 3, 5, 1, 4, 2, 6, 7 };

	if (f == NULL) {
		fprintf(stderr, "p5emu gen: %s: %s\n", path, strerror(errno));
		return 2;
	}
	while (fgets(line, sizeof(line), f) != NULL) {
		struct key k;
		char w[32];
		double t;
		int n;

		ln++;
		if (line[0] == '#' || line[0] == '\n')
			continue;
		if (sscanf(line, "@rate %lf", &rate) == 1)
			continue;
		memset(&k, 0, sizeof(k));
		k.visible = 4;
		if (sscanf(line, "%lf %31s", &t, w) == 2 && (w[0] < '0' || w[0] > '9') &&
		    w[0] != '-' && w[0] != '.') {
			if (nx == 64)
				goto bad;
			extra_t[nx] = t;
			line[strcspn(line, "\n")] = '\0';
			snprintf(extra[nx++], sizeof(extra[0]), "%s", strchr(line, ' ') + 1);
			continue;
		}
		n = sscanf(line, "%lf %lf %lf %lf %lf %lf %lf %u %u %u %u %u %u %d", &k.t, &k.pos[0],
		    &k.pos[1], &k.pos[2], &k.ypr[0], &k.ypr[1], &k.ypr[2], &k.fing[0], &k.fing[1],
		    &k.fing[2], &k.fing[3], &k.fing[4], &k.buttons, &k.visible);
		if (n < 12 || nk == 256 || (nk > 0 && k.t < keys[nk - 1].t))
			goto bad;
		keys[nk++] = k;
	}
	fclose(f);
	if (nk == 0)
		goto bad;
	printf("# p5emu stream from %s: %.1f Hz, 24-byte reports as three 8-byte packets\n",
	    path, rate);
	{
		double end = keys[nk - 1].t;
		int xi = 0;

		for (long r = 0;; r++) {
			double t = (double)r / rate;
			struct key p = keys[0];
			struct sim s;
			uint8_t b[24];
			int leds[4], kk = 0;
			char hex[17];

			if (t > end + 1e-9)
				break;
			while (xi < nx && extra_t[xi] <= t + 1e-9)
				printf("%.4f %s\n", t, extra[xi++]);
			while (kk + 1 < nk && keys[kk + 1].t <= t)
				kk++;
			if (kk + 1 < nk) {
				const struct key *a = &keys[kk], *c = &keys[kk + 1];
				double u = c->t > a->t ? (t - a->t) / (c->t - a->t) : 1;

				p = *a;
				for (int i = 0; i < 3; i++) {
					p.pos[i] = a->pos[i] + u * (c->pos[i] - a->pos[i]);
					p.ypr[i] = a->ypr[i] + u * (c->ypr[i] - a->ypr[i]);
				}
				for (int i = 0; i < 5; i++)
					p.fing[i] = (unsigned)lround(a->fing[i] + u *
					    ((double)c->fing[i] - a->fing[i]));
			} else {
				p = keys[nk - 1];
			}
			sim_init(&s, 1);
			sim_pose(&s, p.ypr[0] * DEG, p.ypr[1] * DEG, p.ypr[2] * DEG, p.pos[0],
			    p.pos[1], p.pos[2]);
			/* the visible LEDs rotate through the eight, brightest first */
			for (int i = 0; i < 4; i++)
				leds[i] = i < p.visible ? order[(r + i) % 8] : -1;
			sim_report(&s, leds, NULL, b);
			sim_fingers(b, p.fing);
			b[5] = (uint8_t)((b[5] & 0x0f) | (p.buttons & 0x0f) << 4);
			for (int j = 0; j < 3; j++) {
				hexs(b + 8 * j, 8, hex);
				printf("%.4f chunk %s\n", t + 0.008 * j, hex);
			}
		}
		while (xi < nx)
			printf("%.4f %s\n", extra_t[xi], extra[xi]), xi++;
	}
	return 0;
bad:
	fprintf(stderr, "p5emu gen: %s:%d: bad line (want T x y z yaw pitch roll and five "
	    "bends 0..63, times non-decreasing)\n", path, ln);
	return 2;
}

/* --- run ------------------------------------------------------------------------------ */

static int
open_socket(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
	(void)flag;
	(void)ftw;
	if (S_ISSOCK(st->st_mode))
		chmod(path, 0777);
	return 0;
}

/* Root opens any file, so a refused device node needs an unprivileged child. */
static void
drop_root(gpointer user)
{
	(void)user;
	if (setgroups(0, NULL) != 0 || setgid(65534) != 0 || setuid(65534) != 0)
		_exit(125);
}

static void
on_child(GPid pid, gint status, gpointer user)
{
	(void)user;
	g_spawn_close_pid(pid);
	child_pid = 0;
	child_status = status;
	g_main_loop_quit(loop);
}

static int
usage(void)
{
	fprintf(stderr, "usage: p5emu gen POSES > STREAM\n"
	    "       umockdev-wrapper p5emu run [--log FILE] [--hold] [--stop] "
	    "--tower STREAM[,left,eacces,wrongid,nof9,hold] ... -- CMD [ARG...]\n");
	return 2;
}

static int
parse_tower(char *spec)
{
	struct tower *tw;
	char *opt;

	if (ntowers == MAX_TOWERS)
		return -1;
	tw = &towers[ntowers];
	memset(tw, 0, sizeof(*tw));
	tw->idx = ntowers++;
	tw->t0 = -1;
	tw->mouse_mode = 1;
	opt = strchr(spec, ',');
	if (opt != NULL)
		*opt++ = '\0';
	snprintf(tw->file, sizeof(tw->file), "%s", spec);
	while (opt != NULL && *opt != '\0') {
		char *nx = strchr(opt, ',');

		if (nx != NULL)
			*nx++ = '\0';
		if (strcmp(opt, "left") == 0)
			tw->left = 1;
		else if (strcmp(opt, "eacces") == 0)
			tw->eacces = 1;
		else if (strcmp(opt, "wrongid") == 0)
			tw->wrongid = 1;
		else if (strcmp(opt, "nof9") == 0)
			tw->nof9 = 1;
		else if (strcmp(opt, "hold") == 0)
			tw->hold = 1;
		else
			return -1;
		opt = nx;
	}
	return load_stream(tw);
}

int
main(int argc, char **argv)
{
	int i, as_nobody = 0;
	GPid pid;
	GError *err = NULL;

	if (argc == 3 && strcmp(argv[1], "gen") == 0)
		return gen(argv[2]);
	if (argc < 2 || strcmp(argv[1], "run") != 0)
		return usage();
	for (i = 2; i < argc && strcmp(argv[i], "--") != 0; i++) {
		if (strcmp(argv[i], "--tower") == 0 && i + 1 < argc) {
			if (parse_tower(argv[++i]) != 0)
				return usage();
		} else if (strcmp(argv[i], "--hold") == 0) {
			hold = 1;
		} else if (strcmp(argv[i], "--stop") == 0) {
			stop_at_end = 1;
		} else if (strcmp(argv[i], "--log") == 0 && i + 1 < argc) {
			if ((logfp = fopen(argv[++i], "w")) == NULL) {
				fprintf(stderr, "p5emu: %s: %s\n", argv[i], strerror(errno));
				return 2;
			}
		} else {
			return usage();
		}
	}
	if (i + 1 >= argc || ntowers == 0)
		return usage();
	if (getenv("LD_PRELOAD") == NULL || strstr(getenv("LD_PRELOAD"), "umockdev") == NULL) {
		fprintf(stderr, "p5emu: not under the umockdev preload library "
		    "(run it through umockdev-wrapper)\n");
		return 77;
	}
	bed = umockdev_testbed_new();
	for (int t = 0; t < ntowers; t++)
		tower_plug(&towers[t]);
	for (int t = 0; t < ntowers; t++)
		as_nobody |= towers[t].eacces && geteuid() == 0;
	if (as_nobody) {
		/* the testbed is private to its owner; the child must read it, and bind its uevent
		 * socket in it */
		chmod(umockdev_testbed_get_root_dir(bed), 01777);
		nftw(umockdev_testbed_get_root_dir(bed), open_socket, 16, FTW_PHYS);
		fprintf(stderr, "p5emu: running the command as nobody (uid 65534), since root "
		    "opens any device node\n");
	}
	loop = g_main_loop_new(NULL, FALSE);
	if (!g_spawn_async(NULL, argv + i + 1, NULL, G_SPAWN_DO_NOT_REAP_CHILD |
	    G_SPAWN_SEARCH_PATH | G_SPAWN_CHILD_INHERITS_STDIN, as_nobody ? drop_root : NULL,
	    NULL, &pid, &err)) {
		fprintf(stderr, "p5emu: %s: %s\n", argv[i + 1], err->message);
		return 2;
	}
	child_pid = pid;
	g_child_watch_add(pid, on_child, NULL);
	g_timeout_add(1, tick, NULL);
	g_main_loop_run(loop);
	for (int t = 0; t < ntowers; t++)
		logln(&towers[t], "summary sent=%lu dropped=%lu stalled=%lu", towers[t].sent,
		    towers[t].dropped, towers[t].stalls);
	if (WIFEXITED(child_status))
		return WEXITSTATUS(child_status);
	return 128 + (WIFSIGNALED(child_status) ? WTERMSIG(child_status) : 0);
}
