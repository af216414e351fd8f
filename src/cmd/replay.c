/* SPDX-License-Identifier: MIT */
/* replay.c - `glovepup replay`: play a trace.  --headless prints one JSON object per frame
 * (docs/trace-format.md §5); the options of both forms are parsed here, and the TUI player and the
 * streams are replay_full.c's (replay.h). */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd/cmd.h"
#include "cmd/replay.h"
#include "input/p5_trace.h"
#include "core/base/num.h"
#include "output/json.h"
#include "tui/session.h"

/* One text for both forms: `replay --help` describes every option of either. */
const char replay_usage[] =
    "usage: glovepup replay [--ascii] [--fps N] [--log FILE] [-c FILE] [--loop] [--paused]\n"
    "                       [--vmc[=HOST:PORT]] [--vmc-no-bundle] [--osc[=HOST:PORT]] TRACE\n"
    "       glovepup replay --headless [--joints all|none|NAME,...] [--heading]\n"
    "                       [--output json|none] [--raw decode|ignore] [-c FILE]\n"
    "                       [--vmc[=HOST:PORT]]\n"
    "                       [--vmc-no-bundle] [--osc[=HOST:PORT]] [--stream-rate HZ] TRACE\n\n"
    "Play a trace (glovepup-trace(5)) in real time in the terminal UI (keys: space pause,\n"
    ". , step on, back, Left Right PgUp PgDn seek 1 s, 10 s, g go to a time, + - speed,\n"
    "r back to start, l loop, v view, ? every key, q quit), or with\n"
    "--headless through the control core as JSON Lines, one object per frame.\n"
    "  --ascii            ASCII lines instead of braille\n"
    "  --fps N            frame-rate cap (default 30)\n"
    "  --log FILE         write diagnostics to FILE (never to the screen)\n"
    "  --loop             start over at the end\n"
    "  --paused           start paused on frame 0\n"
    "  -c, --config FILE  configuration file instead of the glovepup.conf search\n"
    "  --headless         no screen: print one JSON object per frame on standard output\n"
    "  --joints SPEC      headless: joints in each frame: none (default), all, or names\n"
    "  --heading          headless: end each frame with the heading, in degrees\n"
    "  --output FORMAT    headless: json (default), or none to run the core alone\n"
    "  --raw MODE         headless: raw P5 lines: decode (default) replaces the recorded\n"
    "                     samples of their hand, ignore replays the recorded samples\n"
    "  --stream-rate HZ   headless: pace the streams at HZ frames per second of wall\n"
    "                     clock (default: replay.rate, real time; 0: as fast as possible)\n"
    SESSION_STREAM_USAGE
    "  -h, --help         this text\n";

static void
usage(FILE *f)
{
	fputs(replay_usage, f);
}

/* Without --headless the trace plays in the TUI (replay_tui). */
static int
wants_headless(int argc, char **argv)
{
	for (int i = 1; i < argc && strcmp(argv[i], "--") != 0; i++)
		if (strcmp(argv[i], "--headless") == 0)
			return 1;
	return 0;
}

static int
parse_opts(int argc, char **argv, struct replay_opts *o)
{
	static const struct option opts[] = {
		{ "headless", no_argument, NULL, 'H' },
		{ "joints", required_argument, NULL, 'j' },
		{ "heading", no_argument, NULL, 'D' },
		{ "output", required_argument, NULL, 'O' },
		{ "config", required_argument, NULL, 'c' },
		{ "raw", required_argument, NULL, 'R' },
		{ "vmc", optional_argument, NULL, STREAM_OPT_VMC },
		{ "vmc-no-bundle", no_argument, NULL, STREAM_OPT_VMC_NO_BUNDLE },
		{ "osc", optional_argument, NULL, STREAM_OPT_OSC },
		{ "stream-rate", required_argument, NULL, 'S' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 }
	};
	/* the TUI form's own options, named as such when given with --headless */
	static const char *const tui[] = { "ascii", "fps", "log", "loop", "paused", NULL };
	struct gp_error err;
	int c;

	memset(o, 0, sizeof(*o));
	o->json = 1;
	o->stream.vmc_bundle = 1;
	o->stream_rate = -1;
	o->joints = "none";
	while ((c = cmd_getopt_also(argc, argv, "c:h", opts, tui, "replay without --headless")) !=
	    -1) {
		switch (c) {
		case 'H': o->headless = 1; break;
		case 'j': o->joints = optarg; break;
		case 'D': o->heading = 1; break;
		case 'c': o->config = optarg; break;
		case 'R':
			if (p5_raw_mode_parse(optarg, &o->raw) != 0) {
				cmd_warn(argv[0], "--raw must be decode or ignore, not '%s'", optarg);
				return EXIT_USAGE;
			}
			break;
		case 'O':
			if (strcmp(optarg, "json") != 0 && strcmp(optarg, "none") != 0) {
				cmd_warn(argv[0], "--output must be json or none, not '%s'", optarg);
				return EXIT_USAGE;
			}
			o->json = strcmp(optarg, "json") == 0;
			break;
		case 'S':
			if (num_parse_str(optarg, &o->stream_rate) != NUM_OK || o->stream_rate < 0 ||
			    o->stream_rate > 100000) {
				cmd_warn(argv[0], "--stream-rate wants 0..100000 frames per second, "
				    "not '%s'", optarg);
				return EXIT_USAGE;
			}
			break;
		case STREAM_OPT_VMC:
		case STREAM_OPT_VMC_NO_BUNDLE:
		case STREAM_OPT_OSC:
			if (stream_opt(&o->stream, c, optarg, &err) < 0) {
				cmd_warn(argv[0], "%s", err.msg);
				return EXIT_USAGE;
			}
			break;
		case 'h': usage(stdout); return -1;
		default: return EXIT_USAGE;
		}
	}
	if (optind + 1 != argc) {
		if (cmd_operand_hint(argv[0], argc, argv, optind))
			return EXIT_USAGE;
		return cmd_usage_error(argv[0], "%s", optind == argc ? "a trace file is needed" :
		    "one trace at a time");
	}
	o->path = argv[optind];
	return 0;
}

/* The frame loop: the frames gather in json_out's buffer, which goes to standard output a
 * chunk at a time, unbuffered by stdio (no second copy); send gets each frame first. */
static int
headless(struct run *r, const struct json_sel *sel, int json, const struct replay_send *send)
{
	static struct json_out out;

	setvbuf(stdout, NULL, _IONBF, 0);
	json_out_init(&out, stdout);
	while (run_frame(r)) {
		if (send != NULL)
			send->frame(send->ctx, r);
		if (json && json_out_frame(&out, run_time(r), &r->view, &r->pose, sel) != 0)
			break;
	}
	if (json_out_flush(&out) != 0) {
		cmd_warn("replay", "standard output: write failed");
		return EXIT_FAIL;
	}
	return EXIT_OK;
}

int
replay_headless(const char *argv0, const struct replay_opts *o,
    const struct replay_send *send)
{
	struct gp_error err;
	struct json_sel sel;
	static struct run r;   /* the pose and view are large: keep them off the stack */
	int rc;

	if (run_open(&r, o->path, o->config, 0, o->raw, &err) != 0)
		return cmd_error_in("replay", &err);
	if (json_select(ctl_model_skel(r.model), o->joints, &sel, &err) != 0) {
		run_close(&r);
		cmd_warn(argv0, "%s", err.msg);
		return EXIT_USAGE;
	}
	sel.heading = o->heading;
	if (send != NULL && send->open(send->ctx, &r, &err) != 0) {
		run_close(&r);
		cmd_warn(argv0, "%s", err.msg);
		return EXIT_USAGE;
	}
	rc = headless(&r, &sel, o->json, send);
	if (send != NULL)
		send->close(send->ctx);
	run_close(&r);
	return rc;
}

int
cmd_replay(int argc, char **argv)
{
	struct replay_opts o;
	int rc;

	/* what the TUI's parse prints for this argv, without starting the terminal
	 * (`glovepup help replay` is this too) */
	if (argc == 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
		usage(stdout);
		return EXIT_OK;
	}
	if (!wants_headless(argc, argv))
		return replay_tui(argc, argv);
	rc = parse_opts(argc, argv, &o);
	if (rc != 0)
		return rc < 0 ? EXIT_OK : rc;
	/* the streams: replay_full.c */
	if (o.stream.vmc != NULL || o.stream.osc != NULL)
		return replay_streams(argv[0], &o);
	return replay_headless(argv[0], &o, NULL);
}
