/* SPDX-License-Identifier: MIT */
/* demo.c - `glovepup demo`: loops the built-in demo trace (data/demo.trace, made by
 * tools/demotrace.c) in the TUI: what a new user sees first. */
#include "cmd/cmd.h"
#include "tui/session.h"

static const char usage[] =
    "usage: glovepup demo [--ascii] [--fps N] [--log FILE] [--config FILE] [--paused]\n\n"
    "Loop the built-in demo trace, which goes through every control mode and motion.\n"
    SESSION_SCREEN_USAGE
    "  --paused       start paused on the first frame\n"
    SESSION_STREAM_USAGE;

int
cmd_demo(int argc, char **argv)
{
	struct session_args a = { .cmd = "demo", .source = SESSION_TRACE, .loop = 1 };

	return cmd_session_main(&a, argc, argv, 1, usage);
}
