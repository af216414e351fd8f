/* SPDX-License-Identifier: MIT */
/* padplug.c - the emulated gamepad of tests/usb/gamepad.* (evdev, /dev/input/event7)
 * unplugged and plugged in again while a command runs, for tests/cli/gamepad.sh: umockdev
 * fakes sysfs and /dev, this program adds the device (gamepad.umockdev, with the ioctl
 * answers of gamepad.ioctl), writes the input events it is told to into the device node,
 * removes the device and adds it again, one command a line on standard input:
 *
 *   umockdev-wrapper padplug [--log FILE] DIR -- CMD...
 *
 * DIR holds gamepad.umockdev and gamepad.ioctl.  Commands:
 *
 *   event TYPE CODE VALUE   one struct input_event (decimal, or hex with 0x) into the node
 *   unplug                  the device goes away: its sysfs entries, its node, its ioctls
 *   plug                    it comes back, as at the start (the axes at their rest
 *                           values), on the next number: event8, then event9 ...,
 *                           as the kernel numbers a replugged device
 *   stop                    SIGINT to CMD
 *
 * Each command is done in order when its line arrives; nothing here waits on time (the
 * test waits on what CMD writes).  CMD starts with the device plugged in and its standard
 * input on /dev/null; padplug exits with CMD's status once CMD ends.  --log writes each
 * command done, with CLOCK_MONOTONIC times. */
#define _GNU_SOURCE
#include <errno.h>
#include <linux/input.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <glib.h>
#include <umockdev.h>


static UMockdevTestbed *bed;
static GMainLoop *loop;
static FILE *logfp;
static const char *dir;
static int plugged, child_status;
static int devnum = 7;              /* the number the next plug takes */
static char node[64], syspath[128];  /* the device plugged in now, or last */
static GPid child_pid;

static void
logln(const char *fmt, ...)
{
	struct timespec ts;
	va_list ap;

	if (logfp == NULL)
		return;
	clock_gettime(CLOCK_MONOTONIC, &ts);
	fprintf(logfp, "%.6f ", (double)ts.tv_sec + ts.tv_nsec / 1e9);
	va_start(ap, fmt);
	vfprintf(logfp, fmt, ap);
	va_end(ap);
	fputc('\n', logfp);
	fflush(logfp);
}

/* gamepad.umockdev with the device numbered n: input7/event7 becomes inputN/eventN, the
 * node's minor 64 + n. */
static char *
describe(const char *text, int n)
{
	GString *out = g_string_new(NULL);

	for (const char *p = text; *p != '\0'; ) {
		if (strncmp(p, "input7", 6) == 0) {
			g_string_append_printf(out, "input%d", n);
			p += 6;
		} else if (strncmp(p, "event7", 6) == 0) {
			g_string_append_printf(out, "event%d", n);
			p += 6;
		} else if (strncmp(p, "MINOR=71", 8) == 0) {
			g_string_append_printf(out, "MINOR=%d", 64 + n);
			p += 8;
		} else if (strncmp(p, "dev=13:71", 9) == 0) {
			g_string_append_printf(out, "dev=13:%d", 64 + n);
			p += 9;
		} else {
			g_string_append_c(out, *p++);
		}
	}
	return g_string_free(out, FALSE);
}

/* Plug the device in as number devnum.  Each plug takes the next number, as the kernel
 * does (and umockdev keeps a removed node's stream, so a node cannot come back). */
static int
plug(void)
{
	char *path = g_strdup_printf("%s/gamepad.umockdev", dir);
	char *ioc = g_strdup_printf("%s/gamepad.ioctl", dir);
	char *text = NULL, *desc = NULL;
	GError *err = NULL;
	int ok;

	snprintf(node, sizeof(node), "/dev/input/event%d", devnum);
	snprintf(syspath, sizeof(syspath), "/sys/devices/virtual/input/input%d", devnum);
	ok = g_file_get_contents(path, &text, NULL, &err) &&
	    (desc = describe(text, devnum)) != NULL &&
	    umockdev_testbed_add_from_string(bed, desc, &err) &&
	    umockdev_testbed_load_ioctl(bed, node, ioc, &err);
	if (!ok)
		fprintf(stderr, "padplug: cannot add the gamepad as %s: %s\n", node,
		    err != NULL ? err->message : "?");
	g_clear_error(&err);
	g_free(path);
	g_free(ioc);
	g_free(text);
	g_free(desc);
	if (!ok)
		return -1;
	plugged = 1;
	devnum++;
	logln("plugged %s", node);
	return 0;
}

static void
unplug(void)
{
	char ev[300];

	if (!plugged)
		return;
	/* the event node first: removing the input device alone would leave the node's
	 * /sys/class/input link behind */
	snprintf(ev, sizeof(ev), "%s/event%d", syspath, devnum - 1);
	umockdev_testbed_remove_device(bed, ev);
	umockdev_testbed_remove_device(bed, syspath);
	plugged = 0;
	logln("unplugged %s", node);
}

static int
parse_long(const char *s, long *v)
{
	char *end;

	errno = 0;
	*v = strtol(s, &end, 0);
	return errno == 0 && end != s && *end == '\0' ? 0 : -1;
}

static int
send_event(char **w)
{
	struct input_event ev;
	long type, code, value;
	int fd;

	if (w[1] == NULL || w[2] == NULL || w[3] == NULL || w[4] != NULL ||
	    parse_long(w[1], &type) != 0 || parse_long(w[2], &code) != 0 ||
	    parse_long(w[3], &value) != 0)
		return -1;
	if (!plugged || (fd = umockdev_testbed_get_dev_fd(bed, node)) < 0) {
		fprintf(stderr, "padplug: event while the gamepad is unplugged\n");
		return -1;
	}
	memset(&ev, 0, sizeof(ev));
	gettimeofday(&ev.time, NULL);
	ev.type = (unsigned short)type;
	ev.code = (unsigned short)code;
	ev.value = (int)value;
	if (write(fd, &ev, sizeof(ev)) != (ssize_t)sizeof(ev)) {
		fprintf(stderr, "padplug: writing the event: %s\n", strerror(errno));
		return -1;
	}
	logln("event %ld %ld %ld", type, code, value);
	return 0;
}

static int
command(char *line)
{
	char **w = g_strsplit_set(g_strstrip(line), " \t", 0);
	int rc = 0;

	if (w[0] == NULL || w[0][0] == '\0' || w[0][0] == '#')
		rc = 0;
	else if (strcmp(w[0], "event") == 0)
		rc = send_event(w);
	else if (strcmp(w[0], "unplug") == 0 && w[1] == NULL)
		unplug();
	else if (strcmp(w[0], "plug") == 0 && w[1] == NULL)
		rc = plugged ? 0 : plug();
	else if (strcmp(w[0], "stop") == 0 && w[1] == NULL) {
		if (child_pid > 0)
			kill(child_pid, SIGINT);
		logln("stop");
	} else
		rc = -1;
	if (rc != 0)
		fprintf(stderr, "padplug: bad command '%s'\n", line);
	g_strfreev(w);
	return rc;
}

static gboolean
on_input(GIOChannel *ch, GIOCondition cond, gpointer user)
{
	gchar *line = NULL;
	GIOStatus st;

	(void)cond;
	(void)user;
	while ((st = g_io_channel_read_line(ch, &line, NULL, NULL, NULL)) == G_IO_STATUS_NORMAL) {
		(void)command(line);
		g_free(line);
		line = NULL;
	}
	g_free(line);
	/* at the end of the commands, CMD runs on until it ends by itself */
	return st == G_IO_STATUS_AGAIN;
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
	fprintf(stderr, "usage: umockdev-wrapper padplug [--log FILE] DIR -- CMD...\n");
	return 2;
}

int
main(int argc, char **argv)
{
	GIOChannel *in;
	GError *err = NULL;
	int i = 1;

	if (i + 1 < argc && strcmp(argv[i], "--log") == 0) {
		if ((logfp = fopen(argv[i + 1], "w")) == NULL) {
			fprintf(stderr, "padplug: %s: %s\n", argv[i + 1], strerror(errno));
			return 2;
		}
		i += 2;
	}
	if (i + 2 >= argc || strcmp(argv[i + 1], "--") != 0)
		return usage();
	dir = argv[i];
	i += 2;
	if (getenv("LD_PRELOAD") == NULL || strstr(getenv("LD_PRELOAD"), "umockdev") == NULL) {
		fprintf(stderr, "padplug: not under the umockdev preload library "
		    "(run it through umockdev-wrapper)\n");
		return 77;
	}
	bed = umockdev_testbed_new();
	if (plug() != 0)
		return 2;
	loop = g_main_loop_new(NULL, FALSE);
	if (!g_spawn_async(NULL, argv + i, NULL, G_SPAWN_DO_NOT_REAP_CHILD |
	    G_SPAWN_SEARCH_PATH, NULL, NULL, &child_pid, &err)) {
		fprintf(stderr, "padplug: %s: %s\n", argv[i], err->message);
		return 2;
	}
	g_child_watch_add(child_pid, on_child, NULL);
	in = g_io_channel_unix_new(STDIN_FILENO);
	g_io_channel_set_flags(in, G_IO_FLAG_NONBLOCK, NULL);
	g_io_add_watch(in, G_IO_IN | G_IO_HUP | G_IO_ERR, on_input, NULL);
	g_main_loop_run(loop);
	if (WIFEXITED(child_status))
		return WEXITSTATUS(child_status);
	return 128 + (WIFSIGNALED(child_status) ? WTERMSIG(child_status) : 0);
}
