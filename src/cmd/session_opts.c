/* SPDX-License-Identifier: MIT */
/* session_opts.c - the options every interactive command (demo, replay, virtual, live)
 * takes, into the struct session_args that src/tui/session.c runs. */
#include <getopt.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd/cmd.h"
#include "input/factory.h"
#include "tui/session.h"

static int usage_fail(const char *name, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/* A bad value: one line, the status of bad usage. */
static int
usage_fail(const char *name, const char *fmt, ...)
{
	char msg[512];
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	cmd_warn(name, "%s", msg);
	return EXIT_USAGE;
}

int
cmd_session_parse(struct session_args *a, int argc, char **argv, int timeline,
    const char *usage, int *done)
{
	static const struct option opts[] = {
		{ "ascii", no_argument, NULL, 'a' },
		{ "fps", required_argument, NULL, 'f' },
		{ "log", required_argument, NULL, 'L' },
		{ "config", required_argument, NULL, 'c' },
		{ "loop", no_argument, NULL, 'l' },
		{ "paused", no_argument, NULL, 'p' },
		{ "dump-state", required_argument, NULL, 'D' },
		{ "no-clock", no_argument, NULL, 'N' },
		{ "frames", required_argument, NULL, 'F' },
		{ "vmc", optional_argument, NULL, STREAM_OPT_VMC },
		{ "vmc-no-bundle", no_argument, NULL, STREAM_OPT_VMC_NO_BUNDLE },
		{ "osc", optional_argument, NULL, STREAM_OPT_OSC },
		{ "source", required_argument, NULL, 's' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 }
	};
	/* replay --headless's own options, named as such when given to the TUI form */
	static const char *const headless[] = { "headless", "joints", "heading", "output", "raw",
		"stream-rate", NULL };
	const char *const *also = strcmp(cmd_name(argv[0]), "replay") == 0 ? headless : NULL;
	int c;

	*done = 0;
	a->fps = 30;
	a->stream.vmc_bundle = 1;
	while ((c = cmd_getopt_also(argc, argv, "c:hs:", opts, also, "replay --headless")) != -1) {
		struct gp_error e;
		char *end;

		switch (c) {
		case STREAM_OPT_VMC:
		case STREAM_OPT_VMC_NO_BUNDLE:
		case STREAM_OPT_OSC:
			if (stream_opt(&a->stream, c, optarg, &e) < 0)
				return usage_fail(argv[0], "%s", e.msg);
			break;
		case 's': {
			const char *arg;
			int kind;

			if (a->source != SESSION_P5 && a->source != SESSION_DEVICE)
				return usage_fail(argv[0], "--source applies to live only");
			if (source_parse(optarg, &kind, &arg, &e) != 0)
				return usage_fail(argv[0], "%s", e.msg);
			if (kind == SOURCE_VIRTUAL || kind == SOURCE_TRACE)
				return usage_fail(argv[0], "live --source takes p5, vmc[:[HOST:]PORT] or "
				    "gamepad[:DEVICE] (glovepup virtual plays the virtual glove, glovepup "
				    "replay a trace)");
			a->source = kind == SOURCE_P5 ? SESSION_P5 : SESSION_DEVICE;
			a->source_spec = optarg;
			break;
		}
		case 'a': a->ascii = 1; break;
		case 'f':
			a->fps = (int)strtol(optarg, &end, 10);
			if (*optarg == '\0' || *end != '\0' || a->fps < 1 || a->fps > 240)
				return usage_fail(argv[0], "--fps wants a whole number from 1 to 240, "
				    "not '%s'", optarg);
			break;
		case 'L': a->log = optarg; break;
		case 'c': a->config = optarg; break;
		case 'D': a->dump = optarg; break;
		case 'N': a->no_clock = 1; break;
		case 'F':
			a->frames = strtol(optarg, &end, 10);
			if (*optarg == '\0' || *end != '\0' || a->frames < 1)
				return usage_fail(argv[0], "--frames wants a positive count, not '%s'",
				    optarg);
			break;
		case 'l':
		case 'p':
			if (!timeline)
				return usage_fail(argv[0], "%s applies to trace playback only",
				    c == 'l' ? "--loop" : "--paused");
			if (c == 'l')
				a->loop = 1;
			else
				a->paused = 1;
			break;
		case 'h':
			fputs(usage, stdout);
			*done = 1;
			return 0;
		default:
			return EXIT_USAGE;
		}
	}
	return 0;
}

int
cmd_session_main(struct session_args *a, int argc, char **argv, int timeline,
    const char *usage)
{
	int done, rc = cmd_session_parse(a, argc, argv, timeline, usage, &done);

	if (rc != 0 || done)
		return rc;
	if (optind < argc) {
		if (cmd_operand_hint(argv[0], argc, argv, optind))
			return EXIT_USAGE;
		return cmd_usage_error(argv[0], "takes no operands ('%s')", argv[optind]);
	}
	return session_run(a);
}
