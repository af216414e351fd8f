/* SPDX-License-Identifier: MIT */
/* virtual.c - `glovepup virtual`: puppeteer from the keyboard and the terminal mouse, no
 * gloves needed (the key map is in glovepup(1), KEY BINDINGS). */
#include "cmd/cmd.h"
#include "tui/session.h"

static const char usage[] =
    "usage: glovepup virtual [--ascii] [--fps N] [--log FILE] [--config FILE]\n\n"
    "Drive the character with a virtual glove: Tab picks the left hand, the right hand or\n"
    "both; arrows move across and forward, PgUp/PgDn up and down; 1-5 bend thumb..pinky;\n"
    "0 centres the hands; z resets the character; K redoes the calibration sweep in\n"
    "place; a mouse drag moves the selected hand; ? lists every key; q quits.\n"
    SESSION_SCREEN_USAGE
    SESSION_STREAM_USAGE;

int
cmd_virtual(int argc, char **argv)
{
	struct session_args a = { .cmd = "virtual", .source = SESSION_VIRTUAL };

	return cmd_session_main(&a, argc, argv, 0, usage);
}
