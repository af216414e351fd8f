/* SPDX-License-Identifier: MIT */
/* demo.c - `glovepup demo`: loops the built-in demo trace (data/demo.trace, made by
 * tools/demotrace.c) in the TUI: what a new user sees first. */
#include <unistd.h>

#include "cmd/cmd.h"
#include "tui/session.h"

static const char usage[] =
    "usage: glovepup demo [--ascii] [--fps N] [--log FILE] [--config FILE] [--paused]\n\n"
    "Loop the built-in demo trace, which goes through every control mode and motion.\n"
    "  --ascii        ASCII lines instead of braille\n"
    "  --fps N        frame-rate cap (default 30)\n"
    "  --log FILE     write diagnostics to FILE (never to the screen)\n"
    "  -c, --config FILE  configuration file (see glovepup.conf(5))\n"
    "  --paused       start paused on the first frame\n"
    SESSION_STREAM_USAGE;

int
cmd_demo(int argc, char **argv)
{
	struct session_args a = { .cmd = "demo", .source = SESSION_TRACE, .loop = 1 };
	int done, rc = cmd_session_parse(&a, argc, argv, 1, usage, &done);

	if (rc != 0 || done)
		return rc;
	if (optind < argc) {
		if (cmd_operand_hint(argv[0], argc, argv, optind))
			return EXIT_USAGE;
		return cmd_usage_error(argv[0], "takes no operands ('%s')", argv[optind]);
	}
	return session_run(&a);
}
