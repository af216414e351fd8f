/* devices.c - `glovepup devices`: list the P5 gloves hidapi-libusb finds (path, interface,
 * firmware, glove type, side) and explain why a glove might not be seen or opened. */
#include <dirent.h>
#include <getopt.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cmd/cmd.h"
#include "input/p5_decode.h"
#include "input/p5_transport.h"

static void
usage(FILE *f)
{
	fprintf(f, "usage: glovepup devices [--left PATH] [--right PATH]\n\n"
	    "List the P5 gloves (USB 0d7f:0100) found through hidapi-libusb: USB port path,\n"
	    "interface, firmware, glove type and side.  Interface 1 carries the glove data.\n\n"
	    "  --left PATH   the path p5.left.path names, to show the side\n"
	    "  --right PATH  the path p5.right.path names\n"
	    "  --help        this text\n");
}

/* A P5 the kernel knows about in sysfs, with its usbfs node.  This works without any
 * permission, so it tells "not plugged in" apart from "plugged in but not accessible". */
struct sysfs_p5 { char node[64]; int rw; };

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

static int
sysfs_scan(struct sysfs_p5 *out, int max)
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
		snprintf(out[n].node, sizeof(out[n].node), "/dev/bus/usb/%03d/%03d", atoi_safe(bus),
		    atoi_safe(dev));
		out[n].rw = access(out[n].node, R_OK | W_OK) == 0;
		n++;
	}
	closedir(d);
	return n;
}

static const char *
side_of(const char *path, const char *left, const char *right)
{
	if (left != NULL && strcmp(path, left) == 0)
		return "left";
	if (right != NULL && strcmp(path, right) == 0)
		return "right";
	return "unassigned";
}

/* Open one data interface and read firmware and glove type; returns 0 or -1. */
static int
probe(struct p5_transport *t, const struct p5_devinfo *d, const char *left,
    const char *right)
{
	uint8_t b[256];
	struct p5_feature9 f9;
	struct p5_feature12 f12;
	char fw[16] = "?", type[24] = "?";
	void *dev = t->open(t->ctx, d->path);
	int n;

	if (dev == NULL) {
		printf("%-16s %-10s cannot open: %s\n", d->path, "1 (data)", t->error(t->ctx, NULL));
		return -1;
	}
	b[0] = P5_ID_F9;
	n = t->get_feature(t->ctx, dev, b, sizeof(b));
	if (n >= P5_F9_LEN && p5_decode_feature9(b, P5_F9_LEN, &f9, NULL) == GP_OK)
		snprintf(fw, sizeof(fw), "%d.%d", f9.major, f9.minor);
	b[0] = P5_ID_F12;
	n = t->get_feature(t->ctx, dev, b, sizeof(b));
	if (n >= P5_F12_LEN && p5_decode_feature12(b, P5_F12_LEN, &f12, NULL) == GP_OK)
		snprintf(type, sizeof(type), "%d%s", f12.glove_type, f12.glove_type == 0
		    ? " (right)" : f12.glove_type == 1 ? " (left)" : "");
	t->close(t->ctx, dev);
	printf("%-16s %-10s %-9s %-11s %s\n", d->path, "1 (data)", fw, type,
	    side_of(d->path, left, right));
	return 0;
}

static void
explain_missing(const struct sysfs_p5 *sys, int nsys)
{
	if (nsys == 0) {
		printf("no P5 glove found (USB 0d7f:0100 is not plugged in).\n");
	} else {
		printf("a P5 is plugged in (%s) but hidapi-libusb cannot see or open it.\n",
		    sys[0].node);
	}
	printf("The kernel ignores the P5 (it is on the HID ignore list), so it never has a\n"
	    "/dev/hidraw node: glovepup opens it through libusb, at /dev/bus/usb/BUS/DEV.\n"
	    "Plug the glove into its tower and the tower into USB; without root, install the\n"
	    "udev rule 70-glovepup-p5.rules (make install does) and replug (see glovepup(1)).\n");
}

static void
explain_access(const struct sysfs_p5 *sys, int nsys)
{
	for (int i = 0; i < nsys; i++)
		if (!sys[i].rw)
			printf("%s is not readable and writable by you: install the udev rule "
			    "70-glovepup-p5.rules (TAG+=\"uaccess\"), then replug the tower or run "
			    "`udevadm control --reload-rules && udevadm trigger`.\n", sys[i].node);
}

/* The table; returns EXIT_FAIL when a data interface cannot be opened or none exists. */
static int
list_devices(struct p5_transport *t, const struct p5_devinfo *list, int n, const char *left,
    const char *right)
{
	int failed = 0, data = 0;

	printf("%-16s %-10s %-9s %-11s %s\n", "PATH", "INTERFACE", "FIRMWARE", "GLOVE TYPE",
	    "SIDE");
	for (int i = 0; i < n; i++) {
		if (list[i].interface != P5_DATA_INTERFACE) {
			printf("%-16s %-10d (mouse mode interface; not used)\n", list[i].path,
			    list[i].interface);
			continue;
		}
		data++;
		failed |= probe(t, &list[i], left, right) != 0;
	}
	if (data == 0)
		printf("no interface 1 found: this is not the glove data interface layout "
		    "glovepup expects.\n");
	return failed || data == 0 ? EXIT_FAIL : EXIT_OK;
}

int
cmd_devices(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "help", no_argument, NULL, 'h' },
		{ "left", required_argument, NULL, 'l' },
		{ "right", required_argument, NULL, 'r' },
		{ NULL, 0, NULL, 0 }
	};
	struct p5_devinfo list[P5_ENUM_MAX];
	struct sysfs_p5 sys[P5_ENUM_MAX];
	struct p5_transport t;
	const char *left = NULL, *right = NULL;
	int c, n, nsys, rc;

	while ((c = getopt_long(argc, argv, "hl:r:", opts, NULL)) != -1) {
		switch (c) {
		case 'h':
			usage(stdout);
			return EXIT_OK;
		case 'l':
			left = optarg;
			break;
		case 'r':
			right = optarg;
			break;
		default:
			usage(stderr);
			return EXIT_USAGE;
		}
	}
	if (optind < argc) {
		cmd_warn(argv[0], "unexpected argument '%s'", argv[optind]);
		return EXIT_USAGE;
	}
	nsys = sysfs_scan(sys, P5_ENUM_MAX);
	if (p5_hid_transport(&t) != 0) {
		cmd_warn(argv[0], "hid_init failed: libusb could not start");
		return EXIT_FAIL;
	}
	n = t.enumerate(t.ctx, list, P5_ENUM_MAX);
	if (n <= 0) {
		explain_missing(sys, nsys);
		explain_access(sys, nsys);
		t.fini(t.ctx);
		return nsys > 0 ? EXIT_FAIL : EXIT_OK;
	}
	rc = list_devices(&t, list, n, left, right);
	t.fini(t.ctx);
	if (rc != EXIT_OK)
		explain_access(sys, nsys);
	return rc;
}
