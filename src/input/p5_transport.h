/* SPDX-License-Identifier: MIT */
/* p5_transport.h - the USB HID operations the P5 source needs, as function pointers, so
 * the driver runs over hidapi-libusb (p5_hid.c) and over a fake transport in tests. */
#ifndef GP_P5_TRANSPORT_H
#define GP_P5_TRANSPORT_H

#include <stddef.h>
#include <stdint.h>

#define P5_VID 0x0d7f
#define P5_PID 0x0100
#define P5_DATA_INTERFACE 1
#define P5_DEVPATH_MAX 256
#define P5_ENUM_MAX 16

struct p5_devinfo {
	char path[P5_DEVPATH_MAX];  /* hidapi-libusb: "<bus>-<port>[.<port>]:<config>.<iface>" */
	int interface;              /* USB interface number; the glove data is interface 1 */
	unsigned release;           /* bcdDevice */
};

struct p5_transport {
	void *ctx;
	/* Fill up to max entries for VID 0x0d7f / PID 0x0100; returns the count or -1. */
	int (*enumerate)(void *ctx, struct p5_devinfo *out, int max);
	/* Open by path; NULL on failure (error() then says why). */
	void *(*open)(void *ctx, const char *path);
	/* Non-blocking read of one packet: bytes read, 0 when nothing is waiting, -1 when the
	 * device failed or is gone. */
	int (*read)(void *ctx, void *dev, uint8_t *buf, size_t n);
	/* buf[0] = report ID; returns the length including the ID, or -1. */
	int (*get_feature)(void *ctx, void *dev, uint8_t *buf, size_t n);
	int (*send_feature)(void *ctx, void *dev, const uint8_t *buf, size_t n);
	void (*close)(void *ctx, void *dev);
	/* The last error as text (dev NULL: of enumerate/open); never NULL. */
	const char *(*error)(void *ctx, void *dev);
	/* Release the transport itself (hid_exit); may be NULL. */
	void (*fini)(void *ctx);
	/* A cheap fingerprint of the towers plugged in (no USB traffic) and their count in
	 * *n, or -1 when unknown; may be NULL.  The source enumerates only when it changes or
	 * a tower present is not open: enumerating opens every tower and takes long. */
	long (*presence)(void *ctx, int *n);
	/* Seconds since the packet read() returned last arrived, so a sample carries the
	 * time its report came and not the time the caller got round to it; may be NULL
	 * (then 0: a transport that reads inline). */
	double (*age)(void *ctx, void *dev);
	/* Whether the tower at path is still plugged in: 1, 0 (gone), -1 unknown; may be
	 * NULL.  Asked when an open fails, so an unplugged tower says so. */
	int (*present)(void *ctx, const char *path);
	/* A descriptor that turns readable when a packet has come since the last wait_clear
	 * (the reader threads signal it), or -1; may be NULL.  wait_clear empties it: the
	 * source calls it before it reads, so a packet that comes later wakes the caller
	 * again. */
	int (*wait_fd)(void *ctx);
	void (*wait_clear)(void *ctx);
};

/* The hidapi-libusb transport (p5_hid.c).  Returns 0, or -1 when hid_init fails. */
int p5_hid_transport(struct p5_transport *t);

#endif
