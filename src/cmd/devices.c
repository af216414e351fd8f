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
#include "out/json.h"

static void
usage(FILE *f)
{
	fprintf(f, "usage: glovepup devices [--json] [--config FILE] [--left PATH] [--right PATH]\n\n"
	    "List the P5 gloves (USB 0d7f:0100) found through hidapi-libusb: USB port path,\n"
	    "interface, firmware, glove type and side.  Interface 1 carries the glove data.\n"
	    "The side is the one p5.left.path or p5.right.path of the configuration names.\n\n"
	    "  -j, --json         the same as one JSON object, for scripts\n"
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

/* What one data interface says: firmware "M.m" and glove type, -1 when unknown. */
struct probed {
	int opened;
	const char *error;    /* why it cannot be opened */
	int fw_major, fw_minor, glove_type;
};

static void
probe_info(struct p5_transport *t, const struct p5_devinfo *d, struct probed *p)
{
	uint8_t b[256];
	struct p5_feature9 f9;
	struct p5_feature12 f12;
	void *dev = t->open(t->ctx, d->path);
	int n;

	p->fw_major = p->fw_minor = p->glove_type = -1;
	p->opened = dev != NULL;
	p->error = dev == NULL ? t->error(t->ctx, NULL) : NULL;
	if (dev == NULL)
		return;
	b[0] = P5_ID_F9;
	n = t->get_feature(t->ctx, dev, b, sizeof(b));
	if (n >= P5_F9_LEN && p5_decode_feature9(b, P5_F9_LEN, &f9, NULL) == GP_OK)
		p->fw_major = f9.major, p->fw_minor = f9.minor;
	b[0] = P5_ID_F12;
	n = t->get_feature(t->ctx, dev, b, sizeof(b));
	if (n >= P5_F12_LEN && p5_decode_feature12(b, P5_F12_LEN, &f12, NULL) == GP_OK)
		p->glove_type = f12.glove_type;
	t->close(t->ctx, dev);
}

/* Open one data interface and print its row; returns 0 or -1. */
static int
probe(struct p5_transport *t, const struct p5_devinfo *d, const struct sides *sd)
{
	char side[64], fw[16] = "?", type[24] = "?";
	struct probed p;

	probe_info(t, d, &p);
	if (!p.opened) {
		printf("%-16s %-10s cannot open: %s\n", d->path, "1 (data)", p.error);
		return -1;
	}
	if (p.fw_major >= 0)
		snprintf(fw, sizeof(fw), "%d.%d", p.fw_major, p.fw_minor);
	if (p.glove_type >= 0)
		snprintf(type, sizeof(type), "%d%s", p.glove_type, p.glove_type == 0
		    ? " (right)" : p.glove_type == 1 ? " (left)" : "");
	printf("%-16s %-10s %-9s %-11s %s\n", d->path, "1 (data)", fw, type,
	    side_of(d->path, sd, side, sizeof(side)));
	return 0;
}

/* --json: the same facts as one object for scripts.  Returns the exit status the text
 * form would: 1 when a glove is plugged in but cannot be used. */
static void
json_str_or_null(const char *s)
{
	if (s != NULL)
		json_fput_string(stdout, s);
	else
		fputs("null", stdout);
}

static int
devices_json(struct p5_transport *t, const struct p5_devinfo *list, int n,
    const struct sides *sd, const struct sysfs_p5 *sys, int nsys, const char *config)
{
	static const char *const side_name[2] = { "left", "right" };
	int failed = 0, data = 0;

	fputs("{\"configuration\":", stdout);
	json_str_or_null(config[0] != '\0' ? config : NULL);
	fputs(",\"interfaces\":[", stdout);
	for (int i = 0; i < n; i++) {
		const struct p5_devinfo *d = &list[i];
		struct probed p = { 0, NULL, -1, -1, -1 };
		int s = -1;

		if (d->interface == P5_DATA_INTERFACE) {
			data++;
			probe_info(t, d, &p);
			failed |= !p.opened;
		}
		for (int k = 0; k < 2; k++)
			if (sd->path[k][0] != '\0' && strcmp(d->path, sd->path[k]) == 0)
				s = k;
		fputs(i > 0 ? ",\n {\"path\":" : "\n {\"path\":", stdout);
		json_fput_string(stdout, d->path);
		printf(",\"interface\":%d,\"data\":%s", d->interface,
		    d->interface == P5_DATA_INTERFACE ? "true" : "false");
		if (d->interface != P5_DATA_INTERFACE) {
			fputs("}", stdout);
			continue;
		}
		fputs(",\"firmware\":", stdout);
		if (p.fw_major >= 0)
			printf("\"%d.%d\"", p.fw_major, p.fw_minor);
		else
			fputs("null", stdout);
		if (p.glove_type >= 0)
			printf(",\"glove_type\":%d", p.glove_type);
		else
			fputs(",\"glove_type\":null", stdout);
		fputs(",\"side\":", stdout);
		json_str_or_null(s >= 0 ? side_name[s] : NULL);
		fputs(",\"side_from\":", stdout);
		json_str_or_null(s >= 0 ? sd->from[s] : NULL);
		fputs(",\"error\":", stdout);
		json_str_or_null(p.opened ? NULL : p.error);
		fputs("}", stdout);
	}
	fputs("],\"usb\":[", stdout);
	for (int i = 0; i < nsys; i++) {
		fputs(i > 0 ? "," : "", stdout);
		fputs("{\"node\":", stdout);
		json_fput_string(stdout, sys[i].node);
		printf(",\"accessible\":%s}", sys[i].rw ? "true" : "false");
	}
	fputs("],\"problem\":", stdout);
	json_str_or_null(n <= 0 ? (nsys == 0 ? "no P5 glove is plugged in" :
	    "a P5 is plugged in but hidapi-libusb cannot see or open it (see glovepup devices)") :
	    data == 0 ? "no interface 1: not the glove data interface layout glovepup expects" :
	    failed ? "a glove data interface cannot be opened" : NULL);
	fputs("}\n", stdout);
	if (n <= 0)
		return nsys > 0 ? EXIT_FAIL : EXIT_OK;
	return failed || data == 0 ? EXIT_FAIL : EXIT_OK;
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
    const char *opt[2], struct sides *sd, char *path, int quiet)
{
	static const char *const key[2] = { "p5.left.path", "p5.right.path" };
	static const char *const flag[2] = { "--left", "--right" };
	struct gp_error err;

	memset(sd, 0, sizeof(*sd));
	if (config_resolve(cfg, config_path, path, CFG_PATH_MAX, &err) != GP_OK)
		return cmd_error_in(name, &err);
	for (int i = 0; i < 2; i++) {
		sd->path[i] = opt[i] != NULL ? opt[i] : cfg->p5_path[i];
		sd->from[i] = opt[i] != NULL ? flag[i] : key[i];
	}
	if (!quiet)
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
		{ "json", no_argument, NULL, 'j' },
		{ NULL, 0, NULL, 0 }
	};
	struct p5_devinfo list[P5_ENUM_MAX];
	struct sysfs_p5 sys[P5_ENUM_MAX];
	static struct gp_config cfg;
	struct p5_transport t;
	struct sides sd;
	const char *side[2] = { NULL, NULL }, *config_path = NULL;
	char path[CFG_PATH_MAX];
	int c, n, nsys, rc, json = 0;

	while ((c = getopt_long(argc, argv, "c:hjl:r:", opts, NULL)) != -1) {
		switch (c) {
		case 'j':
			json = 1;
			break;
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
	if ((rc = load_sides(argv[0], config_path, &cfg, side, &sd, path, json)) != EXIT_OK)
		return rc;
	nsys = sysfs_scan(sys, P5_ENUM_MAX);
	if (p5_hid_transport(&t) != 0) {
		cmd_warn(argv[0], "hid_init failed: libusb could not start");
		return EXIT_FAIL;
	}
	n = t.enumerate(t.ctx, list, P5_ENUM_MAX);
	if (json) {
		rc = devices_json(&t, list, n, &sd, sys, nsys, path);
		t.fini(t.ctx);
		return fflush(stdout) == 0 ? rc : EXIT_FAIL;
	}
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
