/* record.c - `glovepup record -o FILE`: write every sample a glove source emits as a trace
 * (trace.md §2), so that the file is valid up to the last sample whatever stops it.
 *
 * Each line goes to the file with one write(2) as soon as it is formatted (no stdio
 * buffer), so a kill, a crash or a dropped SSH session loses nothing written so far.  A
 * failed or short write (a full disk) truncates the file back to the end of the last
 * complete line, then stops with an error.  SIGINT, SIGTERM and SIGHUP end the recording
 * cleanly.  The virtual glove is played in the terminal UI, which hands every sample it
 * emits to the same writer. */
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
#include "core/num.h"
#include "core/trace.h"
#include "core/config.h"
#include "input/p5_source.h"
#include "input/source.h"
#include "input/trace_source.h"
#include "tui/session.h"
#include "tui/tui.h"

static volatile sig_atomic_t stop_signal;

struct rec {
	const char *path;
	const char *kind;     /* the source's kind, for raw lines */
	int fd;
	off_t good;           /* file size after the last complete line */
	int failed;           /* errno of a failed write, or 0 */
	long nsamples;
	long nskipped;        /* samples with non-finite values */
	double last_t;
	double duration;      /* the virtual glove: stop at this sample time (0: never) */
};

static void
on_signal(int sig)
{
	stop_signal = sig;
}

static void
usage(FILE *f)
{
	fprintf(f, "usage: glovepup record -o FILE [--source p5|virtual|trace:TRACE] "
	    "[--duration S] [--speed X] [--config FILE]\n\n"
	    "Record glove samples as a trace (glovepup-trace(5)) until interrupted.\n"
	    "  -o, --output FILE    the trace to write ('-' for standard output)\n"
	    "  -s, --source SRC     p5 (default); virtual: play the virtual glove in the\n"
	    "                       terminal and record it; trace:TRACE to re-record a trace\n"
	    "  -d, --duration S     stop after S seconds\n"
	    "      --speed X        trace source only: play X times real time (0: at once)\n"
	    "  -c, --config FILE    configuration (P5 filter settings) instead of the search\n"
	    "  -h, --help           this text\n");
}

/* Write one whole line; on a failure cut the file back to the last complete line. */
static int
put_line(struct rec *r, const char *buf, size_t len)
{
	size_t done = 0;

	if (r->failed)
		return -1;
	while (done < len) {
		ssize_t w = write(r->fd, buf + done, len - done);

		if (w < 0 && errno == EINTR)
			continue;
		if (w <= 0) {
			r->failed = w < 0 ? errno : ENOSPC;
			if (done > 0 && ftruncate(r->fd, r->good) != 0) {
				/* not a regular file (a pipe, /dev/full): nothing to cut */
			}
			return -1;
		}
		done += (size_t)w;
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

/* The P5 source with the 1-euro filter settings of the configuration in use. */
static int
open_p5(struct glove_source *src, const char *config_path)
{
	static struct gp_config cfg;
	struct p5_options opt;
	struct gp_error err;
	char path[CFG_PATH_MAX];

	if (config_resolve(&cfg, config_path, path, sizeof(path), &err) != 0)
		return print_error(&err);
	p5_options_default(&opt, &cfg);
	if (p5_source_open_hid(src, &opt, &err) != 0)
		return print_error(&err);
	return 0;
}

static int
open_source(struct glove_source *src, const char *spec, double speed, const char *config)
{
	struct gp_error err;

	if (strncmp(spec, "trace:", 6) == 0) {
		if (trace_source_open(src, spec + 6, speed, 0, &err) == 0)
			return 0;
		return print_error(&err);
	}
	if (strcmp(spec, "p5") == 0)
		return open_p5(src, config);
	cmd_warn("record", "unknown source '%s' (expected p5, virtual or trace:FILE)", spec);
	return -1;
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
		if (duration > 0 && now >= duration)
			break;
		if (strcmp(src->kind, "trace") == 0 && trace_source_done(src))
			break;
		nanosleep(&pause, NULL);
	}
}

static int finish(struct rec *r, int out_is_stdout);

/* The terminal UI's tap: each virtual-glove sample to the file; non-zero ends the session
 * (a write failed, or the duration is reached). */
static int
tap_sample(void *ctx, const struct glove_sample *s, const char *raw)
{
	struct rec *r = ctx;

	if (r->duration > 0 && s->t > r->duration)
		return 1;
	emit_sample(r, s, raw);
	return r->failed != 0;
}

/* `record --source virtual`: the virtual glove's terminal UI, recording as it plays.  The
 * UI's own handlers turn SIGINT, SIGTERM and SIGHUP into a clean stop, after which the file
 * is closed here as for any source. */
static int
record_virtual(struct rec *r, const char *config)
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
	r->fd = open(r->path, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
	if (r->fd < 0) {
		cmd_warn("record", "%s: %s", r->path, strerror(errno));
		return EXIT_FAIL;
	}
	install_signals();
	if (write_header(r) != 0)
		return finish(r, 0);
	rc = session_run(&a);
	if (rc == EXIT_USAGE) {
		/* the session refused before the screen opened (it said why): no recording */
		close(r->fd);
		unlink(r->path);
		return rc;
	}
	return finish(r, 0);
}

static int
finish(struct rec *r, int out_is_stdout)
{
	if (!out_is_stdout && close(r->fd) != 0 && !r->failed)
		r->failed = errno;
	if (r->failed) {
		cmd_warn("record", "%s: %s", r->path, strerror(r->failed));
		if (r->nsamples > 0)
			fprintf(stderr, "glovepup record: %s holds the %ld samples written "
			    "before the error\n", r->path, r->nsamples);
		return EXIT_FAIL;
	}
	if (r->nskipped > 0)
		cmd_warn("record", "skipped %ld samples with non-finite values", r->nskipped);
	fprintf(stderr, "glovepup record: %ld samples, %.3f s, in %s%s\n", r->nsamples,
	    r->last_t, r->path, stop_signal ? " (stopped by a signal)" : "");
	return EXIT_OK;
}

int
cmd_record(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "output", required_argument, NULL, 'o' },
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
	int c;

	while ((c = getopt_long(argc, argv, "o:s:d:c:h", opts, NULL)) != -1) {
		switch (c) {
		case 'o': out = optarg; break;
		case 's': source = optarg; break;
		case 'c': config = optarg; break;
		case 'd':
		case 'S':
			if (num_parse_str(optarg, c == 'd' ? &duration : &speed) != NUM_OK ||
			    (c == 'd' ? duration : speed) < 0) {
				cmd_warn(argv[0], "--%s wants a number >= 0, not '%s'",
				    c == 'd' ? "duration" : "speed", optarg);
				return EXIT_USAGE;
			}
			break;
		case 'h': usage(stdout); return EXIT_OK;
		default: usage(stderr); return EXIT_USAGE;
		}
	}
	if (out == NULL || optind != argc) {
		cmd_warn(argv[0], out == NULL ? "-o FILE is required" : "unexpected argument '%s'",
		    out == NULL ? "" : argv[optind]);
		usage(stderr);
		return EXIT_USAGE;
	}
	memset(&r, 0, sizeof(r));
	r.path = out;
	if (strcmp(source, "virtual") == 0) {
		r.duration = duration;
		return record_virtual(&r, config);
	}
	if (open_source(&src, source, speed, config) != 0)
		return EXIT_USAGE;
	r.kind = src.kind;
	r.fd = strcmp(out, "-") == 0 ? STDOUT_FILENO :
	    open(out, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
	if (r.fd < 0) {
		cmd_warn(argv[0], "%s: %s", out, strerror(errno));
		src.close(&src);
		return EXIT_FAIL;
	}
	install_signals();
	if (write_header(&r) == 0)
		record_loop(&r, &src, duration);
	src.close(&src);
	return finish(&r, r.fd == STDOUT_FILENO);
}
