/* SPDX-License-Identifier: MIT */
/* record.c - `glovepup record -o FILE`: write every sample a glove source emits as a trace
 * (docs/trace-format.md §2), so that the file is valid up to the last sample whatever stops it.
 *
 * Each line goes to the file with one write(2) as soon as it is formatted (no stdio
 * buffer), so a kill, a crash or a dropped SSH session loses nothing written so far.  A
 * failed or short write (a full disk) truncates the file back to the end of the last
 * complete line, then stops with an error.  SIGINT, SIGTERM and SIGHUP end the recording
 * cleanly.  The virtual glove is played in the terminal UI, which hands every sample it
 * emits to the same writer.
 *
 * A take is never destroyed: an existing output is refused without --force, and the
 * recording goes to FILE.part (created afresh, never through a symbolic link), synced and
 * renamed over FILE only when the take is complete, so a crash or a write error leaves
 * the old take under its name and the partial new one in FILE.part.  A FILE.part that is
 * already there is such a partial take: it is never deleted, even with --force. */
#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cmd/cmd.h"
#include "core/base/file.h"
#include "core/base/num.h"
#include "core/format/trace.h"
#include "core/format/config.h"
#include "input/factory.h"
#include "input/p5_source.h"
#include "input/source.h"
#include "input/trace_source.h"
#include "tui/session.h"
#include "tui/tui.h"

static volatile sig_atomic_t stop_signal;

struct rec {
	const char *path;     /* the output, as named in messages */
	char part[4096];      /* the file being written, renamed to path at the end; "" when
	                       * path is written directly (standard output, a device, a FIFO) */
	int existed;          /* path was there before: an empty take does not replace it */
	const char *kind;     /* the source's kind, for raw lines */
	int fd;
	off_t good;           /* file size after the last complete line */
	int failed;           /* errno of a failed write, or 0 */
	long nsamples;
	long nskipped;        /* samples with non-finite values */
	double last_t;
	double duration;      /* virtual glove, trace: stop at this sample time (0: never) */
	int done;             /* a sample past the duration came: the take is complete */
};

static void
on_signal(int sig)
{
	stop_signal = sig;
}

static void
usage(FILE *f)
{
	fprintf(f, "usage: glovepup record -o FILE [--force] [--source SRC] [--duration S]\n"
	    "                       [--speed X] [--config FILE]\n\n"
	    "Record glove samples as a trace (glovepup-trace(5)) until interrupted.\n"
	    "  -o, --output FILE    the trace to write ('-' for standard output); it is\n"
	    "                       written as FILE.part and renamed when the take ends\n"
	    "  -f, --force          replace FILE when it exists\n"
	    "  -s, --source SRC     p5 (default); virtual: play the virtual glove in the\n"
	    "                       terminal and record it; trace:TRACE to re-record a trace;\n"
	    "                       vmc[:[HOST:]PORT]: a VMC hand tracker (port 39540);\n"
	    "                       gamepad[:DEVICE]: a gamepad's sticks and triggers\n"
	    "  -d, --duration S     stop after S seconds (> 0): of trace time for a trace\n"
	    "                       source and the virtual glove, of wall time otherwise\n"
	    "      --speed X        trace source only: play X times real time (0: at once)\n"
	    "  -c, --config FILE    configuration (P5 filters, VMC mapping) instead of the search\n"
	    "  -h, --help           this text\n");
}

/* Write one whole line; on a failure cut the file back to the last complete line. */
static int
put_line(struct rec *r, const char *buf, size_t len)
{
	size_t done = 0;

	if (r->failed)
		return -1;
	if (gp_write_all(r->fd, buf, len, &done) != 0) {
		r->failed = errno;
		if (done > 0 && ftruncate(r->fd, r->good) != 0) {
			/* not a regular file (a pipe, /dev/full): nothing to cut */
		}
		return -1;
	}
	r->good += (off_t)len;
	return 0;
}

static void
emit_sample(void *ctx, const struct glove_sample *s, const char *raw)
{
	struct rec *r = ctx;
	struct glove_sample g = *s;
	char buf[TRACE_LINE_MAX];
	int n;

	if (r->done)
		return;
	if (r->duration > 0 && g.t > r->duration) {
		r->done = 1;
		return;
	}
	/* the file's times never go backwards, whatever the source's clock does */
	if (!(g.t >= r->last_t))
		g.t = r->last_t;
	n = trace_format_sample(buf, sizeof(buf), &g);
	if (n < 0) {
		r->nskipped++;
		return;
	}
	if (put_line(r, buf, (size_t)n) != 0)
		return;
	r->last_t = g.t;
	r->nsamples++;
	if (raw != NULL && raw[0] != '\0') {
		n = trace_format_raw(buf, sizeof(buf), g.side, g.t, r->kind, raw);
		if (n > 0)
			put_line(r, buf, (size_t)n);
	}
}

static int
print_error(const struct gp_error *err)
{
	cmd_error_in("record", err);
	return -1;
}

/* The source spec names, through the factory; the P5 and VMC sources take their settings
 * (filters, the VMC mapping) from the configuration in use, a trace needs none. */
static int
open_source(struct glove_source *src, const char *spec, double speed, const char *config)
{
	static struct gp_config cfg;
	struct gp_error err;
	char path[CFG_PATH_MAX];
	const char *arg;
	int kind;

	if (source_parse(spec, &kind, &arg, &err) != 0)
		return print_error(&err);
	if (kind == SOURCE_TRACE)
		config_defaults(&cfg);
	else if (config_resolve(&cfg, config, path, sizeof(path), &err) != 0)
		return print_error(&err);
	if (source_open(src, spec, &cfg, speed, 0, &err) != 0)
		return print_error(&err);
	return 0;
}

static double
clock_now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + ts.tv_nsec * 1e-9;
}

static void
install_signals(void)
{
	struct sigaction sa;

	memset(&sa, 0, sizeof(sa));
	sa.sa_handler = on_signal;
	sigemptyset(&sa.sa_mask);
	sigaction(SIGINT, &sa, NULL);
	sigaction(SIGTERM, &sa, NULL);
	sigaction(SIGHUP, &sa, NULL);
	sa.sa_handler = SIG_IGN;
	sigaction(SIGPIPE, &sa, NULL); /* a closed pipe is a write error, reported */
	sigaction(SIGXFSZ, &sa, NULL); /* a file size limit too */
}

static int
write_header(struct rec *r)
{
	char buf[512], date[32];
	time_t now = time(NULL);
	struct tm tm;
	int n = trace_format_header(buf, sizeof(buf));

	gmtime_r(&now, &tm);
	strftime(date, sizeof(date), "%Y-%m-%dT%H:%M:%SZ", &tm);
	n += snprintf(buf + n, sizeof(buf) - (size_t)n, "@meta source=%s date=%s glovepup=%s\n",
	    r->kind, date, GLOVEPUP_VERSION);
	return put_line(r, buf, (size_t)n);
}

/* Poll the source until a signal, the duration, the end of a trace or a write error. */
static void
record_loop(struct rec *r, struct glove_source *src, double duration)
{
	const struct timespec pause = { 0, 2000000 }; /* 2 ms: well under a 60 Hz period */
	double t0 = clock_now();
	int p5 = strcmp(src->kind, "p5") == 0, gloves = -1;

	while (!stop_signal && !r->failed) {
		double now = clock_now() - t0;
		int rc = src->poll(src, now, emit_sample, r);

		if (rc < 0) {
			cmd_warn("record", "the %s source failed (%d)", r->kind, rc);
			break;
		}
		if (p5) {
			/* never wait in silence: say whether a glove is there, and when one comes */
			int n = p5_source_count(src);

			if (n == 0 && gloves < 0)
				cmd_warn("record", "no P5 glove found: waiting for one to be plugged in "
				    "(Ctrl-C stops; `glovepup devices` says why none is seen; "
				    "--source virtual records the virtual glove)");
			else if (n == 0 && gloves > 0)
				cmd_warn("record", "the P5 glove went away: waiting for it to come back");
			else if (n > 0 && n != gloves)
				cmd_warn("record", "recording %d P5 glove%s", n, n > 1 ? "s" : "");
			gloves = n;
		}
		if (r->done || (r->duration <= 0 && duration > 0 && now >= duration))
			break;
		if (strcmp(src->kind, "trace") == 0 && trace_source_done(src))
			break;
		nanosleep(&pause, NULL);
	}
}

static int finish(struct rec *r, int out_is_stdout);
static int open_output(struct rec *r, int force);

/* What each P5 glove delivered and threw away, and where it stands now (a glove that
 * waits for its side records nothing, and this says so). */
static void
p5_summary(struct glove_source *src)
{
	static const char *const name[2] = { "left", "right" };

	for (int side = GLOVE_L; side <= GLOVE_R; side++) {
		struct p5_counts c;
		const char *path = "", *p;
		int s;

		for (int i = 0; i < P5_MAX_GLOVES; i++)
			if (p5_source_glove(src, i, &p, &s) && s == side)
				path = p;
		if (p5_source_counts(src, side, &c))
			fprintf(stderr, "glovepup record: %s glove%s%s%s: %lu reports, %lu bad packets, "
			    "%lu stalls; %s%s\n", name[side], path[0] ? " (" : "", path,
			    path[0] ? ")" : "", c.reports, c.bad, c.stalls, src->status(src, side),
			    c.bad > 0 || c.stalls > 0 ? "; if that keeps happening, replug the tower "
			    "and check its cable (glovepup(1), HARDWARE CHECKLIST)" : "");
		else
			fprintf(stderr, "glovepup record: %s glove: %s\n", name[side],
			    src->status(src, side));
	}
}

/* The terminal UI's tap: each virtual-glove sample to the file; non-zero ends the session
 * (a write failed, or the duration is reached). */
static int
tap_sample(void *ctx, const struct glove_sample *s, const char *raw)
{
	struct rec *r = ctx;

	emit_sample(r, s, raw);
	return r->failed != 0 || r->done;
}

/* `record --source virtual`: the virtual glove's terminal UI, recording as it plays.  The
 * UI's own handlers turn SIGINT, SIGTERM and SIGHUP into a clean stop, after which the file
 * is closed here as for any source. */
static int
record_virtual(struct rec *r, const char *config, int force)
{
	struct session_args a = { .cmd = "record", .source = SESSION_VIRTUAL, .fps = 30,
		.config = config, .tap = tap_sample, .tap_ctx = r,
		.note = "recording the virtual glove: q stops" };
	char why[160];
	int rc;

	if (strcmp(r->path, "-") == 0) {
		cmd_warn("record", "the virtual glove needs the terminal: -o - is not possible");
		return EXIT_USAGE;
	}
	if (!tui_can_run(why, sizeof(why))) {
		cmd_warn("record", "%s", why);
		return EXIT_USAGE;
	}
	r->kind = "virtual";
	if ((rc = open_output(r, force)) != 0)
		return rc == -2 ? EXIT_USAGE : EXIT_FAIL;
	install_signals();
	if (write_header(r) != 0)
		return finish(r, 0);
	rc = session_run(&a);
	if (rc == EXIT_USAGE) {
		/* the session refused before the screen opened (it said why): no recording */
		close(r->fd);
		if (r->part[0] != '\0')
			unlink(r->part);
		return rc;
	}
	return finish(r, 0);
}

/* Put the take in place: FILE.part becomes FILE, unless nothing was recorded over an
 * existing take, which is then left as it was, or a write failed over one, when the
 * cut-off take stays in FILE.part and the old one in FILE.  With no take before, a
 * cut-off take becomes FILE: it is all there is. */
static int
publish(struct rec *r)
{
	if (r->part[0] == '\0')
		return 0;
	if (r->failed && r->existed) {
		cmd_warn("record", "%s: %s", r->part, strerror(r->failed));
		if (r->nsamples == 0) {
			unlink(r->part);
			cmd_warn("record", "nothing was recorded: %s is left as it was", r->path);
		} else {
			cmd_warn("record", "%s holds the %ld samples written before the error; %s "
			    "(the previous take) is left as it was", r->part, r->nsamples, r->path);
		}
		return -1;
	}
	if (r->nsamples == 0 && r->existed) {
		unlink(r->part);
		cmd_warn("record", "nothing was recorded: %s is left as it was", r->path);
		return -1;
	}
	if (rename(r->part, r->path) != 0) {
		cmd_warn("record", "cannot rename %s to %s: %s (the take is in %s)", r->part,
		    r->path, strerror(errno), r->part);
		return -1;
	}
	return 0;
}

static int
finish(struct rec *r, int out_is_stdout)
{
	int put;

	if (!out_is_stdout && r->part[0] != '\0' && !r->failed && fsync(r->fd) != 0 &&
	    errno != EINVAL)
		r->failed = errno;
	if (!out_is_stdout && close(r->fd) != 0 && !r->failed)
		r->failed = errno;
	put = publish(r);
	if (r->failed && r->existed)
		return EXIT_FAIL;
	if (r->failed) {
		cmd_warn("record", "%s: %s", r->path, strerror(r->failed));
		if (r->nsamples > 0)
			cmd_warn("record", "%s holds the %ld samples written before the error",
			    r->path, r->nsamples);
		return EXIT_FAIL;
	}
	if (put != 0)
		return EXIT_FAIL;
	if (r->nskipped > 0)
		cmd_warn("record", "skipped %ld samples with non-finite values", r->nskipped);
	cmd_warn("record", "%ld samples, %.3f s, in %s%s", r->nsamples, r->last_t, r->path,
	    stop_signal ? " (stopped by a signal)" : "");
	return EXIT_OK;
}

/* A FIFO is written straight, once a reader has it open: without one, say so rather
 * than block in silence, then wait (Ctrl-C stops). */
static int
open_fifo(struct rec *r)
{
	int fl;

	r->fd = open(r->path, O_WRONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
	if (r->fd < 0 && errno == ENXIO) {
		cmd_warn("record", "%s is a FIFO with no reader: waiting for one to open it "
		    "(Ctrl-C stops)", r->path);
		r->fd = open(r->path, O_WRONLY | O_NOCTTY | O_CLOEXEC);
	}
	if (r->fd < 0) {
		cmd_warn("record", "%s: %s", r->path, strerror(errno));
		return -1;
	}
	/* writes block as for any pipe, so a slow reader slows the take, never cuts it */
	if ((fl = fcntl(r->fd, F_GETFL)) >= 0)
		(void)fcntl(r->fd, F_SETFL, fl & ~O_NONBLOCK);
	return 0;
}

/* Open the output.  A regular file or a symbolic link (dangling or not) already there is
 * a take: refused without --force.  A FIFO is written once it has a reader, anything
 * else that exists (/dev/full) straight, as standard output is.  A new take goes to
 * FILE.part, created with O_EXCL | O_NOFOLLOW so no link, planted or left over, is
 * written through.  A FILE.part already there is a take that was cut off and is never
 * removed; a symbolic link there holds no take, and --force removes the link itself. */
static int
open_output(struct rec *r, int force)
{
	struct stat st;

	if (strcmp(r->path, "-") == 0) {
		r->fd = STDOUT_FILENO;
		return 0;
	}
	if (lstat(r->path, &st) == 0) {
		if (S_ISDIR(st.st_mode)) {
			cmd_warn("record", "%s is a directory", r->path);
			return -1;
		}
		if (S_ISFIFO(st.st_mode))
			return open_fifo(r);
		if (!S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode)) {
			r->fd = open(r->path, O_WRONLY | O_NOCTTY | O_CLOEXEC);
			if (r->fd < 0) {
				cmd_warn("record", "%s: %s", r->path, strerror(errno));
				return -1;
			}
			return 0;
		}
		if (!force) {
			cmd_warn("record", "%s already exists: not replacing a take (use --force "
			    "to replace it)", r->path);
			return -2;
		}
		r->existed = 1;
	}
	if (snprintf(r->part, sizeof(r->part), "%s.part", r->path) >= (int)sizeof(r->part)) {
		cmd_warn("record", "%s: file name too long", r->path);
		return -2;
	}
	if (force && lstat(r->part, &st) == 0 && S_ISLNK(st.st_mode))
		unlink(r->part);
	r->fd = open(r->part, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
	if (r->fd < 0) {
		int e = errno;

		if (e == EEXIST)
			cmd_warn("record", "%s exists (left by a take that was cut off?): move it "
			    "away or delete it first; --force never deletes it", r->part);
		else
			cmd_warn("record", "%s: %s", r->part, strerror(e));
		r->part[0] = '\0';
		return e == EEXIST ? -2 : -1;
	}
	return 0;
}

int
cmd_record(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "output", required_argument, NULL, 'o' },
		{ "force", no_argument, NULL, 'f' },
		{ "source", required_argument, NULL, 's' },
		{ "duration", required_argument, NULL, 'd' },
		{ "speed", required_argument, NULL, 'S' },
		{ "config", required_argument, NULL, 'c' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 }
	};
	const char *out = NULL, *source = "p5", *config = NULL;
	double duration = 0, speed = 1;
	struct glove_source src;
	struct rec r;
	int c, force = 0, rc;

	while ((c = cmd_getopt(argc, argv, "o:fs:d:c:h", opts)) != -1) {
		switch (c) {
		case 'o': out = optarg; break;
		case 'f': force = 1; break;
		case 's': source = optarg; break;
		case 'c': config = optarg; break;
		case 'd':
		case 'S':
			/* --duration 0 would mean "never stop", which leaving it out says */
			if (num_parse_str(optarg, c == 'd' ? &duration : &speed) != NUM_OK ||
			    (c == 'd' ? !(duration > 0) : speed < 0)) {
				cmd_warn(argv[0], "--%s wants a number %s, not '%s'",
				    c == 'd' ? "duration" : "speed", c == 'd' ? "> 0" : ">= 0",
				    optarg);
				return EXIT_USAGE;
			}
			break;
		case 'h': usage(stdout); return EXIT_OK;
		default: return EXIT_USAGE;
		}
	}
	if (out == NULL || optind != argc)
		return cmd_usage_error(argv[0], out == NULL ? "-o FILE is needed%s" :
		    "unexpected argument '%s'", out == NULL ? "" : argv[optind]);
	memset(&r, 0, sizeof(r));
	r.path = out;
	if (strcmp(source, "virtual") == 0) {
		r.duration = duration;
		return record_virtual(&r, config, force);
	}
	if (open_source(&src, source, speed, config) != 0)
		return EXIT_USAGE;
	r.kind = src.kind;
	/* a trace's --duration is its own time, so it works at --speed 0 too */
	if (strcmp(src.kind, "trace") == 0)
		r.duration = duration;
	if ((rc = open_output(&r, force)) != 0) {
		src.close(&src);
		return rc == -2 ? EXIT_USAGE : EXIT_FAIL;
	}
	install_signals();
	if (write_header(&r) == 0)
		record_loop(&r, &src, duration);
	if (strcmp(src.kind, "p5") == 0)
		p5_summary(&src);
	src.close(&src);
	return finish(&r, r.fd == STDOUT_FILENO);
}
