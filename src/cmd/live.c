/* SPDX-License-Identifier: MIT */
/* live.c - `glovepup live` (and plain `glovepup`): puppeteer with P5 gloves; without
 * gloves, says so in the status line and plays the demo instead. */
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
    SESSION_SCREEN_USAGE
    SESSION_STREAM_USAGE;

int
cmd_live(int argc, char **argv)
{
	struct session_args a = { .cmd = "live", .source = SESSION_P5 };

	return cmd_session_main(&a, argc, argv, 0, usage);
}
