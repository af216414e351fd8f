/* SPDX-License-Identifier: MIT */
/* p5_sysfs.h - the P5 towers the kernel lists in /sys/bus/usb/devices: no USB traffic and
 * no permission needed, so it is cheap enough for every rescan, and it tells "not plugged
 * in" from "plugged in but not accessible". */
#ifndef GP_P5_SYSFS_H
#define GP_P5_SYSFS_H

struct p5_sysfs {
	char node[64];  /* /dev/bus/usb/BBB/DDD */
	int bus, dev;
	int rw;         /* the node is readable and writable by this process */
};

/* Fill up to max entries for VID 0d7f / PID 0100; returns the count (0 without sysfs). */
int p5_sysfs_scan(struct p5_sysfs *out, int max);

/* Whether the tower of a hidapi-libusb path ("1-2:1.1": its USB device is 1-2) is still
 * plugged in: 1, 0 when sysfs no longer lists it as a P5, -1 when there is no sysfs to
 * ask (no /sys/bus).  After an unplug, libusb may list the device a little longer, and opening it then
 * fails: this tells that failure from a permission problem. */
int p5_sysfs_present(const char *path);

#endif
