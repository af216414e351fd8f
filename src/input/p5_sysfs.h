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

#endif
