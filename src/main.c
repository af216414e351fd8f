/* main.c - glovepup's entry point: global options and subcommand dispatch.
 * Everything else lives in src/cmd/ (one file per subcommand). */
#include <getopt.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "cmd/cmd.h"
#include "core/err.h"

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

void
cmd_warn(const char *name, const char *fmt, ...)
{
	char msg[1024], safe[2048];
	va_list ap;

	/* messages quote arguments and file names: escaped, so they cannot drive the terminal */
	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	fprintf(stderr, "glovepup %s: %s\n", name,
	    gp_escape(safe, sizeof(safe), msg, strlen(msg), sizeof(msg)));
}

int
cmd_error_in(const char *name, const struct gp_error *err)
{
	char msg[GP_ERR_FILE_MAX + GP_ERR_MSG_MAX + 32];

	gp_error_format(err, msg, sizeof(msg));
	if (name != NULL)
		fprintf(stderr, "glovepup %s: %s\n", name, msg);
	else
		fprintf(stderr, "%s\n", msg);
	return err->code == GP_ENOMEM || err->code == GP_EIO ? EXIT_FAIL : EXIT_USAGE;
}

int
cmd_error(const struct gp_error *err)
{
	return cmd_error_in(NULL, err);
}

static void
usage(FILE *f)
{
	fprintf(f, "usage: glovepup [--help] [--version] [COMMAND [ARGS...]]\n\n"
	    "Puppeteer a 3D character with two data gloves.\n\ncommands:\n");
	for (const struct cmd *c = gp_commands; c->name != NULL; c++)
		fprintf(f, "  %-10s %s\n", c->name, c->summary);
	fprintf(f, "\n`glovepup COMMAND --help` describes a command; see glovepup(1).\n");
}

int
main(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "help", no_argument, NULL, 'h' },
		{ "version", no_argument, NULL, 'V' },
		{ NULL, 0, NULL, 0 }
	};
	int c;

	/* '+' stops at the first non-option: the rest belongs to the subcommand. */
	while ((c = getopt_long(argc, argv, "+hV", opts, NULL)) != -1) {
		switch (c) {
		case 'h':
			usage(stdout);
			return EXIT_OK;
		case 'V':
			printf("glovepup %s\n", GLOVEPUP_VERSION);
			return EXIT_OK;
		default:
			usage(stderr);
			return EXIT_USAGE;
		}
	}
	if (optind >= argc) {
		/* @@DEFAULT-COMMAND@@ */
		/* plain `glovepup` is live use (which falls back to the demo without gloves) */
		static char live_name[] = "live";
		char *live_argv[] = { live_name, NULL };

		optind = 0;
		return cmd_live(1, live_argv);
	}
	for (const struct cmd *cm = gp_commands; cm->name != NULL; cm++) {
		if (strcmp(cm->name, argv[optind]) == 0) {
			int sub = optind;

			/* glibc: optind = 0 fully resets getopt for the subcommand's own parse */
			optind = 0;
			return cm->run(argc - sub, argv + sub);
		}
	}
	fprintf(stderr, "glovepup: unknown command '%s' (see glovepup --help)\n", argv[optind]);
	return EXIT_USAGE;
}
