/* SPDX-License-Identifier: MIT */
/* live.c - `glovepup live` (and plain `glovepup`): puppeteer with P5 gloves; without
 * gloves, says so in the status line and plays the demo instead. */
#include <unistd.h>

#include "cmd/cmd.h"
#include "tui/session.h"

static const char usage[] =
    "usage: glovepup [live] [--source SRC] [--ascii] [--fps N] [--log FILE]\n"
    "                [--config FILE]\n\n"
    "Puppeteer with P5 gloves; when none is plugged in, play the demo instead.  With\n"
    "--source vmc, with the hands of a VMC tracker (XR Animator, SlimeVR, ALVR) sending\n"
    "to UDP port 39540; with --source gamepad, with a gamepad's sticks and triggers\n"
    "(see \"No P5?\" in glovepup(1)).\n"
    "Keys: c recentres both workspaces on the hands, z resets the character, K redoes\n"
    "the calibration sweep in place, ? lists every key; glove button A recentres that\n"
    "glove, C resets.\n"
    "  -s, --source SRC  p5 (default), vmc[:[HOST:]PORT] or gamepad[:DEVICE]\n"
    "  --ascii        ASCII lines instead of braille\n"
    "  --fps N        frame-rate cap (default 30)\n"
    "  --log FILE     write diagnostics to FILE (never to the screen)\n"
    "  -c, --config FILE  configuration file (see glovepup.conf(5))\n"
    SESSION_STREAM_USAGE;

int
cmd_live(int argc, char **argv)
{
	struct session_args a = { .cmd = "live", .source = SESSION_P5 };
	int done, rc = cmd_session_parse(&a, argc, argv, 0, usage, &done);

	if (rc != 0 || done)
		return rc;
	if (optind < argc) {
		if (cmd_operand_hint(argv[0], argc, argv, optind))
			return EXIT_USAGE;
		return cmd_usage_error(argv[0], "takes no operands ('%s')", argv[optind]);
	}
	return session_run(&a);
}
