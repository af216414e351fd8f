/* devices.c - `glovepup devices`: list the P5 gloves hidapi-libusb finds (path, interface,
 * firmware, glove type, the side the configuration gives it) and explain why a glove might
 * not be seen or opened. */
#include <dirent.h>
#include <getopt.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cmd/cmd.h"
#include "core/config.h"
#include "input/p5_decode.h"
#include "input/p5_transport.h"

static void
usage(FILE *f)
{
	fprintf(f, "usage: glovepup devices [--config FILE] [--left PATH] [--right PATH]\n\n"
	    "List the P5 gloves (USB 0d7f:0100) found through hidapi-libusb: USB port path,\n"
	    "interface, firmware, glove type and side.  Interface 1 carries the glove data.\n"
	    "The side is the one p5.left.path or p5.right.path of the configuration names.\n\n"
	    "  -c, --config FILE  read FILE instead of the usual glovepup.conf(5) search\n"
	    "  -l, --left PATH    take PATH as the left glove's (overrides p5.left.path)\n"
	    "  -r, --right PATH   take PATH as the right glove's (overrides p5.right.path)\n"
	    "  -h, --help         this text\n");
}

/* Where each side's path came from, for the SIDE column. */
struct sides {
	const char *path[2];
	const char *from[2];  /* "--left", "p5.left.path", ... */
};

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
side_of(const char *path, const struct sides *sd, char *buf, size_t n)
{
	static const char *const name[2] = { "left", "right" };

	for (int i = 0; i < 2; i++)
		if (sd->path[i][0] != '\0' && strcmp(path, sd->path[i]) == 0) {
			snprintf(buf, n, "%s (%s)", name[i], sd->from[i]);
			return buf;
		}
	return "unassigned (press A or B on it in live mode)";
}

/* Open one data interface and read firmware and glove type; returns 0 or -1. */
static int
probe(struct p5_transport *t, const struct p5_devinfo *d, const struct sides *sd)
{
	char side[64];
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
	    side_of(d->path, sd, side, sizeof(side)));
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
list_devices(struct p5_transport *t, const struct p5_devinfo *list, int n,
    const struct sides *sd)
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
		failed |= probe(t, &list[i], sd) != 0;
	}
	if (data == 0)
		printf("no interface 1 found: this is not the glove data interface layout "
		    "glovepup expects.\n");
	return failed || data == 0 ? EXIT_FAIL : EXIT_OK;
}

/* The configuration's p5.*.path, each overridden by --left / --right when given. */
static int
load_sides(const char *name, const char *config_path, struct gp_config *cfg,
    const char *opt[2], struct sides *sd)
{
	static const char *const key[2] = { "p5.left.path", "p5.right.path" };
	static const char *const flag[2] = { "--left", "--right" };
	char path[CFG_PATH_MAX];
	struct gp_error err;

	memset(sd, 0, sizeof(*sd));
	if (config_resolve(cfg, config_path, path, sizeof(path), &err) != GP_OK)
		return cmd_error_in(name, &err);
	for (int i = 0; i < 2; i++) {
		sd->path[i] = opt[i] != NULL ? opt[i] : cfg->p5_path[i];
		sd->from[i] = opt[i] != NULL ? flag[i] : key[i];
	}
	printf("configuration: %s\n", path[0] != '\0' ? path : "built-in defaults");
	return EXIT_OK;
}

int
cmd_devices(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "config", required_argument, NULL, 'c' },
		{ "help", no_argument, NULL, 'h' },
		{ "left", required_argument, NULL, 'l' },
		{ "right", required_argument, NULL, 'r' },
		{ NULL, 0, NULL, 0 }
	};
	struct p5_devinfo list[P5_ENUM_MAX];
	struct sysfs_p5 sys[P5_ENUM_MAX];
	static struct gp_config cfg;
	struct p5_transport t;
	struct sides sd;
	const char *side[2] = { NULL, NULL }, *config_path = NULL;
	int c, n, nsys, rc;

	while ((c = getopt_long(argc, argv, "c:hl:r:", opts, NULL)) != -1) {
		switch (c) {
		case 'c':
			config_path = optarg;
			break;
		case 'h':
			usage(stdout);
			return EXIT_OK;
		case 'l':
			side[0] = optarg;
			break;
		case 'r':
			side[1] = optarg;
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
	if ((rc = load_sides(argv[0], config_path, &cfg, side, &sd)) != EXIT_OK)
		return rc;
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
	rc = list_devices(&t, list, n, &sd);
	t.fini(t.ctx);
	if (rc != EXIT_OK)
		explain_access(sys, nsys);
	return rc;
}
