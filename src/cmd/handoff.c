/* handoff.c - the lean glovepup's stand-ins for what needs the terminal (ncursesw), the
 * P5 gloves (hidapi-libusb) or OSC (liblo): each execs glovepup-full with the command line
 * as given, so that glovepup links none of them.  Only the lean program links this file;
 * the full one links the real commands (src/cmd/NAME.c, replay_full.c) by the same names. */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cmd/cmd.h"
#include "cmd/replay.h"
#include "core/paths.h"

/* Replaces this process, so the pid, the terminal, signals and the exit status are the full
 * program's own; returns only when it cannot run. */
static int
handoff(const char *name)
{
	char path[4096];

	if (cmd_argv == NULL) {
		cmd_warn(name, "out of memory");
		return EXIT_FAIL;
	}
	if (gp_full_path(path, sizeof(path)) != 0) {
		cmd_warn(name, "the path of " GP_FULL_NAME " is too long");
		return EXIT_USAGE;
	}
	fflush(NULL);
	execv(path, cmd_argv);
	cmd_warn(name, "cannot run %s: %s (the terminal UI, the gloves and OSC are "
	    GP_FULL_NAME "'s; GLOVEPUP_FULL names it)", path, strerror(errno));
	return EXIT_USAGE;
}

/* A subcommand's argv[0] is its name ("glovepup demo"; "live" for plain `glovepup`). */
#define HANDOFF(fn) \
	int fn(int argc, char **argv) { (void)argc; return handoff(argv[0]); }

HANDOFF(cmd_calibrate)
HANDOFF(cmd_demo)
HANDOFF(cmd_devices)
HANDOFF(cmd_live)
HANDOFF(cmd_record)
HANDOFF(cmd_virtual)
HANDOFF(replay_tui)

int
replay_streams(const char *argv0, const struct replay_opts *o)
{
	(void)o;
	return handoff(argv0);
}
