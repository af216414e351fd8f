/* SPDX-License-Identifier: MIT */
/* main.c - the entry point of glovepup: the table of subcommands.  Dispatch, global
 * options and `help` are src/cmd/cli.c's; each subcommand has its own file in src/cmd/. */
#include <stddef.h>

#include "cmd/cmd.h"

const struct cmd gp_commands[] = {
	{ "bvh", cmd_bvh, "inspect and convert BVH files" },
	{ "calibrate", cmd_calibrate, "calibrate the gloves: wizard, --headless, --show" },
	{ "config", cmd_config, "print the effective configuration" },
	{ "demo", cmd_demo, "loop the built-in demo in the terminal UI" },
	{ "devices", cmd_devices, "list P5 gloves and explain access problems" },
	{ "export", cmd_export, "bake a trace into a BVH file of the character" },
	{ "live", cmd_live, "puppeteer with P5 gloves (the default command)" },
	{ "p5", cmd_p5, "decode P5 glove reports from hex" },
	{ "record", cmd_record, "record glove samples as a trace" },
	{ "replay", cmd_replay, "replay a trace (--headless: JSON Lines)" },
	{ "test", cmd_test, "check the @expect lines of traces" },
	{ "virtual", cmd_virtual, "puppeteer from the keyboard and mouse, no gloves" },
	/* @@CMD-TABLE@@ */
	{ NULL, NULL, NULL }
};

int
main(int argc, char **argv)
{
	/* @@DEFAULT-COMMAND@@ plain `glovepup` is live use */
	return cmd_main(argc, argv, cmd_live);
}
