/* SPDX-License-Identifier: MIT */
/* devices.c - `glovepup devices`: list the P5 gloves hidapi-libusb finds (path, interface,
 * firmware, glove type, the side the configuration gives it) and explain why a glove might
 * not be seen or opened, down to whether udev has glovepup's rule; and listen a second for
 * a VMC sender, saying what of it maps to each hand. */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cmd/cmd.h"
#include "core/format/config.h"
#include "core/base/paths.h"
#include "input/p5_decode.h"
#include "input/p5_sysfs.h"
#include "input/p5_transport.h"
#include "input/gamepad_source.h"
#include "input/vmc_source.h"
#include "output/json.h"

static void
usage(FILE *f)
{
	fprintf(f, "usage: glovepup devices [--json] [--config FILE] [--left PATH] [--right PATH]\n"
	    "                        [--vmc [HOST:]PORT]\n\n"
	    "List the P5 gloves (USB 0d7f:0100) found through hidapi-libusb: USB port path,\n"
	    "interface, firmware, glove type and side.  Interface 1 carries the glove data.\n"
	    "The side is the one p5.left.path or p5.right.path of the configuration names.\n"
	    "Then listen one second for a VMC sender (a hand tracker) and say what of it maps\n"
	    "to each hand.\n\n"
	    "  -j, --json         the same as one JSON object, for scripts\n"
	    "      --vmc ADDR     listen for VMC on [HOST:]PORT (default port 39540)\n"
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

/* --- VMC: a second of listening ---------------------------------------------------------- */

struct vmc_heard {
	char where[96];
	char error[GP_ERR_MSG_MAX];  /* the port could not be opened, or "" */
	unsigned long datagrams, messages;
	char hand[2][120];           /* what each hand gets */
};

static double
mono_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static void
drop_sample(void *ctx, const struct glove_sample *s, const char *raw)
{
	(void)ctx, (void)s, (void)raw;
}

/* Listen on spec for up to a second, or until both hands have data. */
static void
vmc_listen(const char *spec, const struct gp_config *cfg, struct vmc_heard *h)
{
	struct glove_source src;
	struct gp_error e;
	const struct vmc_state *st;
	double t0 = mono_s(), now = t0;

	memset(h, 0, sizeof(*h));
	snprintf(h->where, sizeof(h->where), "%s", spec[0] != '\0' ? spec : VMC_DEFAULT_PORT);
	if (vmc_source_open(&src, spec, cfg, &e) != 0) {
		snprintf(h->error, sizeof(h->error), "%s", e.msg);
		return;
	}
	st = vmc_source_state(&src);
	while (now - t0 < 1.0 && (st->mapped[0] < 0.0 || st->mapped[1] < 0.0)) {
		src.poll(&src, now, drop_sample, NULL);
		usleep(20000);
		now = mono_s();
	}
	src.poll(&src, now, drop_sample, NULL);
	h->datagrams = st->datagrams;
	h->messages = st->messages;
	for (int s = 0; s < 2; s++)
		vmc_describe(st, s, now, h->hand[s], sizeof(h->hand[s]));
	src.close(&src);
}

/* --- gamepads ------------------------------------------------------------------------- */

#define PADS_MAX 64

static void
pads_print(const struct pad_info *p, int n)
{
	int found = 0, denied = 0;

	for (int i = 0; i < n; i++) {
		if (p[i].error == 0) {
			if (!found++)
				printf("gamepads (--source gamepad takes the first):\n");
			printf("  %s  %s\n", p[i].node, p[i].name);
		} else if (p[i].error == EACCES || p[i].error == EPERM) {
			denied++;
		}
	}
	if (found == 0)
		printf("gamepads: none found under /dev/input%s\n", denied > 0 ?
		    "" : " (plug one in; --source gamepad waits for it)");
	if (denied > 0)
		printf("gamepads: %d event node%s under /dev/input cannot be read (permission "
		    "denied): join group input, or log in at the seat\n", denied,
		    denied == 1 ? "" : "s");
}

static void
pads_json(const struct pad_info *p, int n)
{
	int denied = 0, first = 1;

	fputs(",\"gamepads\":[", stdout);
	for (int i = 0; i < n; i++) {
		if (p[i].error != 0) {
			denied += p[i].error == EACCES || p[i].error == EPERM;
			continue;
		}
		fputs(first ? "{\"node\":" : ",{\"node\":", stdout);
		json_fput_string(stdout, p[i].node);
		fputs(",\"name\":", stdout);
		json_fput_string(stdout, p[i].name);
		fputs("}", stdout);
		first = 0;
	}
	printf("],\"event_nodes_unreadable\":%d", denied);
}

static void
vmc_print(const struct vmc_heard *h)
{
	if (h->error[0] != '\0')
		printf("VMC: %s\n", h->error);
	else if (h->messages == 0)
		printf("VMC: no sender heard on UDP %s in 1 s%s (point the tracker's VMC output at "
		    "this machine, that port; see \"No P5?\" in glovepup(1))\n", h->where,
		    h->datagrams > 0 ? ", only datagrams that are not OSC" : "");
	else
		printf("VMC: a sender is heard on UDP %s (%lu messages in 1 s): left hand %s; "
		    "right hand %s\n", h->where, h->messages, h->hand[0], h->hand[1]);
}

static void
vmc_json(const struct vmc_heard *h)
{
	printf(",\"vmc\":{\"address\":");
	json_fput_string(stdout, h->where);
	printf(",\"heard\":%s,\"messages\":%lu,\"left\":", h->messages > 0 ? "true" : "false",
	    h->messages);
	json_fput_string(stdout, h->hand[0]);
	fputs(",\"right\":", stdout);
	json_fput_string(stdout, h->hand[1]);
	fputs(",\"error\":", stdout);
	if (h->error[0] != '\0')
		json_fput_string(stdout, h->error);
	else
		fputs("null", stdout);
	fputs("}", stdout);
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

/* Open one data interface and read firmware and glove type; returns 0, or -1 when it
 * cannot be opened or its feature report 12 (what the driver needs) does not read. */
static int
probe(struct p5_transport *t, const struct p5_devinfo *d, const struct sides *sd)
{
	char side[64], why[200] = "";
	uint8_t b[256];
	struct p5_feature9 f9;
	struct p5_feature12 f12;
	struct gp_error err;
	char fw[16] = "?", type[24] = "?";
	void *dev = t->open(t->ctx, d->path);
	int n;

	if (dev == NULL) {
		if (t->present != NULL && t->present(t->ctx, d->path) == 0)
			printf("%-16s %-10s unplugged (while it was being listed)\n", d->path,
			    "1 (data)");
		else
			printf("%-16s %-10s cannot open: %s\n", d->path, "1 (data)",
			    t->error(t->ctx, NULL));
		return -1;
	}
	b[0] = P5_ID_F9;
	n = t->get_feature(t->ctx, dev, b, sizeof(b));
	if (n >= P5_F9_LEN && p5_decode_feature9(b, P5_F9_LEN, &f9, NULL) == GP_OK)
		snprintf(fw, sizeof(fw), "%d.%d", f9.major, f9.minor);
	b[0] = P5_ID_F12;
	n = t->get_feature(t->ctx, dev, b, sizeof(b));
	if (n < 0)
		snprintf(why, sizeof(why), "%.120s", t->error(t->ctx, dev));
	else if (n < P5_F12_LEN)
		snprintf(why, sizeof(why), "%d bytes, not %d", n, P5_F12_LEN);
	else if (p5_decode_feature12(b, P5_F12_LEN, &f12, &err) != GP_OK)
		snprintf(why, sizeof(why), "%.120s", err.msg);
	else
		snprintf(type, sizeof(type), "%d%s", f12.glove_type, f12.glove_type == 0
		    ? " (right)" : f12.glove_type == 1 ? " (left)" : "");
	t->close(t->ctx, dev);
	printf("%-16s %-10s %-9s %-11s %s\n", d->path, "1 (data)", fw, type,
	    side_of(d->path, sd, side, sizeof(side)));
	if (why[0] != '\0') {
		printf("%s: feature report 12 (LED positions) failed: %s.\n"
		    "  glovepup cannot use this glove; replug the tower, and if it persists it is "
		    "not a P5 data interface.\n", d->path, why);
		return -1;
	}
	return 0;
}

/* The only directories udev reads rules from (udev(7)); /lib is /usr/lib on a merged-/usr
 * system but not on every one.  A rule under /usr/local is never read. */
#define UDEV_RULE "70-glovepup-p5.rules"
static const char *const udev_dirs[] = {
	"/etc/udev/rules.d", "/run/udev/rules.d", "/usr/lib/udev/rules.d", "/lib/udev/rules.d"
};
#define UDEV_NDIRS (int)(sizeof(udev_dirs) / sizeof(udev_dirs[0]))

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
    const struct sides *sd, const struct p5_sysfs *sys, int nsys, const char *config,
    const struct vmc_heard *vmc, const struct pad_info *pads, int npads)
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
	vmc_json(vmc);
	pads_json(pads, npads);
	fputs("}\n", stdout);
	if (n <= 0)
		return nsys > 0 ? EXIT_FAIL : EXIT_OK;
	return failed || data == 0 ? EXIT_FAIL : EXIT_OK;
}

static void
explain_missing(const struct p5_sysfs *sys, int nsys)
{
	if (nsys == 0) {
		printf("no P5 glove found (USB 0d7f:0100 is not plugged in).\n");
	} else {
		printf("a P5 is plugged in (%s) but hidapi-libusb cannot see or open it.\n",
		    sys[0].node);
	}
	printf("The kernel ignores the P5 (it is on the HID ignore list), so it never has a\n"
	    "/dev/hidraw node: glovepup opens it through libusb, at /dev/bus/usb/BUS/DEV.\n"
	    "Plug the glove into its tower and the tower into USB; without root, udev must\n"
	    "have the rule " UDEV_RULE " (see UDEV in glovepup(1)).\n");
}

/* The installed rule's path in buf, or 0 when no udev directory has it. */
static int
udev_rule_find(char *buf, size_t n)
{
	for (int i = 0; i < UDEV_NDIRS; i++) {
		snprintf(buf, n, "%s/%s", udev_dirs[i], UDEV_RULE);
		if (access(buf, F_OK) == 0)
			return 1;
	}
	return 0;
}

/* The rule to copy: udev/ of the source tree whose data/ this program uses, or 0. */
static int
udev_rule_source(char *buf, size_t n)
{
	char dir[CFG_PATH_MAX];
	char *slash;

	if (gp_datadir(dir, sizeof(dir)) != 0 || (slash = strrchr(dir, '/')) == NULL ||
	    strcmp(slash, "/data") != 0)
		return 0;
	*slash = '\0';
	if ((size_t)snprintf(buf, n, "%s/udev/%s", dir, UDEV_RULE) >= n)
		return 0;
	return access(buf, R_OK) == 0;
}

/* Whether a glove that is not seen or not accessible is so because udev lacks the rule,
 * and if so exactly what to install where. */
static void
explain_access(const struct p5_sysfs *sys, int nsys)
{
	char rule[CFG_PATH_MAX + 64], src[CFG_PATH_MAX + 64];
	int denied = 0;

	for (int i = 0; i < nsys; i++)
		if (!sys[i].rw) {
			printf("%s is not readable and writable by you.\n", sys[i].node);
			denied = 1;
		}
	if (udev_rule_find(rule, sizeof(rule))) {
		printf("udev rule: %s is installed.\n", rule);
		if (denied)
			printf("udev applies it when the device appears: replug the tower, or as "
			    "root run\n  udevadm control --reload-rules && udevadm trigger "
			    "--subsystem-match=usb --attr-match=idVendor=0d7f\n"
			    "It gives access to the user logged in at the seat; over SSH, see UDEV "
			    "in glovepup(1).\n");
		return;
	}
	printf("udev rule: %s is in none of udev's directories\n  (%s, %s, %s, %s),\n"
	    "so only root can open the glove.  As root, install it and apply it:\n",
	    UDEV_RULE, udev_dirs[0], udev_dirs[1], udev_dirs[2], udev_dirs[3]);
	if (udev_rule_source(src, sizeof(src)))
		printf("  install -m 644 %s %s/%s\n", src, udev_dirs[0], UDEV_RULE);
	else
		printf("  install -m 644 udev/%s %s/%s   (udev/ of the glovepup source)\n",
		    UDEV_RULE, udev_dirs[0], UDEV_RULE);
	printf("  udevadm control --reload-rules && udevadm trigger --subsystem-match=usb "
	    "--attr-match=idVendor=0d7f\n"
	    "or, from the glovepup source tree, run 'sudo make install', which installs the "
	    "rule where udev reads it and applies it.\n");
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
		{ "vmc", required_argument, NULL, 'V' },
		{ NULL, 0, NULL, 0 }
	};
	static struct vmc_heard vmc;
	static struct pad_info pads[PADS_MAX];
	int npads;
	const char *vmc_spec = "";
	struct p5_devinfo list[P5_ENUM_MAX];
	struct p5_sysfs sys[P5_ENUM_MAX];
	static struct gp_config cfg;
	struct p5_transport t;
	struct sides sd;
	const char *side[2] = { NULL, NULL }, *config_path = NULL;
	char path[CFG_PATH_MAX];
	int c, n, nsys, rc, json = 0;

	while ((c = cmd_getopt(argc, argv, "c:hjl:r:", opts)) != -1) {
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
		case 'V':
			vmc_spec = optarg;
			break;
		default:
			return EXIT_USAGE;
		}
	}
	if (optind < argc)
		return cmd_usage_error(argv[0], "unexpected argument '%s'", argv[optind]);
	if ((rc = load_sides(argv[0], config_path, &cfg, side, &sd, path, json)) != EXIT_OK)
		return rc;
	{
		char host[64], port[8];
		struct gp_error e;

		if (vmc_parse_addr(vmc_spec, host, sizeof(host), port, sizeof(port), &e) != 0) {
			cmd_warn(argv[0], "--vmc %s", e.msg);
			return EXIT_USAGE;
		}
	}
	vmc_listen(vmc_spec, &cfg, &vmc);
	npads = gamepad_list(pads, PADS_MAX);
	nsys = p5_sysfs_scan(sys, P5_ENUM_MAX);
	if (p5_hid_transport(&t) != 0) {
		cmd_warn(argv[0], "hid_init failed: libusb could not start");
		return EXIT_FAIL;
	}
	n = t.enumerate(t.ctx, list, P5_ENUM_MAX);
	if (json) {
		rc = devices_json(&t, list, n, &sd, sys, nsys, path, &vmc, pads, npads);
		t.fini(t.ctx);
		return fflush(stdout) == 0 ? rc : EXIT_FAIL;
	}
	if (n <= 0) {
		explain_missing(sys, nsys);
		explain_access(sys, nsys);
		t.fini(t.ctx);
		vmc_print(&vmc);
		pads_print(pads, npads);
		return nsys > 0 ? EXIT_FAIL : EXIT_OK;
	}
	rc = list_devices(&t, list, n, &sd);
	t.fini(t.ctx);
	if (rc != EXIT_OK)
		explain_access(sys, nsys);
	vmc_print(&vmc);
	pads_print(pads, npads);
	return rc;
}
