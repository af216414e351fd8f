/* SPDX-License-Identifier: MIT */
/* virtual.c - `glovepup virtual`: puppeteer from the keyboard and the terminal mouse, no
 * gloves needed (the key map is in glovepup(1), KEY BINDINGS). */
#include <unistd.h>

#include "cmd/cmd.h"
#include "tui/session.h"

static const char usage[] =
    "usage: glovepup virtual [--ascii] [--fps N] [--log FILE] [--config FILE]\n\n"
    "Drive the character with a virtual glove: Tab picks the left hand, the right hand or\n"
    "both; arrows move across and forward, PgUp/PgDn up and down; 1-5 bend thumb..pinky;\n"
    "0 centres the hands; z resets the character; K redoes the calibration sweep in\n"
    "place; a mouse drag moves the selected hand; ? lists every key; q quits.\n"
    "  --ascii        ASCII lines instead of braille\n"
    "  --fps N        frame-rate cap (default 30)\n"
    "  --log FILE     write diagnostics to FILE (never to the screen)\n"
    "  -c, --config FILE  configuration file (see glovepup.conf(5))\n"
    SESSION_STREAM_USAGE;

int
cmd_virtual(int argc, char **argv)
{
	struct session_args a = { .cmd = "virtual", .source = SESSION_VIRTUAL };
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
