/* SPDX-License-Identifier: MIT */
/* p5_sysfs.c - P5 towers from /sys/bus/usb/devices (see p5_sysfs.h). */
#include "input/p5_sysfs.h"

#include <dirent.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

static int
sysfs_read_line(const char *dir, const char *name, char *buf, size_t n)
{
	char path[512];
	FILE *f;
	int ok;

	snprintf(path, sizeof(path), "/sys/bus/usb/devices/%s/%s", dir, name);
	if ((f = fopen(path, "r")) == NULL)
		return 0;
	ok = fgets(buf, (int)n, f) != NULL;
	fclose(f);
	if (ok)
		buf[strcspn(buf, "\n")] = '\0';
	return ok;
}

/* sysfs numbers are plain decimal; anything else reads as -1 */
static int
atoi_safe(const char *s)
{
	int v = 0;

	if (*s == '\0')
		return -1;
	for (; *s != '\0'; s++) {
		if (*s < '0' || *s > '9' || v > 99999)
			return -1;
		v = v * 10 + (*s - '0');
	}
	return v;
}

int
p5_sysfs_present(const char *path)
{
	char dir[64], vid[16], pid[16];
	size_t n = strcspn(path, ":");

	/* no sysfs at all (a container): unknown.  With sysfs, a machine whose last USB
	 * device went away may have no bus/usb left either: then the tower is gone too. */
	if (access("/sys/bus", R_OK) != 0)
		return -1;
	/* the device part is digits, '-' and '.' only: nothing else reaches the path */
	if (n == 0 || n >= sizeof(dir) || strspn(path, "0123456789-.") != n)
		return -1;
	memcpy(dir, path, n);
	dir[n] = '\0';
	return sysfs_read_line(dir, "idVendor", vid, sizeof(vid)) &&
	    sysfs_read_line(dir, "idProduct", pid, sizeof(pid)) && strcmp(vid, "0d7f") == 0 &&
	    strcmp(pid, "0100") == 0;
}

int
p5_sysfs_scan(struct p5_sysfs *out, int max)
{
	DIR *d = opendir("/sys/bus/usb/devices");
	struct dirent *e;
	int n = 0;

	if (d == NULL)
		return 0;
	while ((e = readdir(d)) != NULL && n < max) {
		char vid[16], pid[16], bus[16], dev[16];

		if (e->d_name[0] == '.' || strchr(e->d_name, ':') != NULL)
			continue;
		if (!sysfs_read_line(e->d_name, "idVendor", vid, sizeof(vid)) ||
		    !sysfs_read_line(e->d_name, "idProduct", pid, sizeof(pid)) ||
		    strcmp(vid, "0d7f") != 0 || strcmp(pid, "0100") != 0)
			continue;
		if (!sysfs_read_line(e->d_name, "busnum", bus, sizeof(bus)) ||
		    !sysfs_read_line(e->d_name, "devnum", dev, sizeof(dev)))
			continue;
		out[n].bus = atoi_safe(bus);
		out[n].dev = atoi_safe(dev);
		snprintf(out[n].node, sizeof(out[n].node), "/dev/bus/usb/%03d/%03d", out[n].bus,
		    out[n].dev);
		out[n].rw = access(out[n].node, R_OK | W_OK) == 0;
		n++;
	}
	closedir(d);
	return n;
}

