/* main.c - the entry point of glovepup: global options and subcommand dispatch.
 * Everything else lives in src/cmd/ (one file per subcommand). */
#include <getopt.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cmd/cmd.h"
#include "core/config.h"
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

const char *
cmd_name(const char *name)
{
	return strncmp(name, "glovepup ", 9) == 0 ? name + 9 : name;
}

void
cmd_warn(const char *name, const char *fmt, ...)
{
	char msg[1024], safe[2048];
	va_list ap;

	/* messages quote arguments and file names: escaped, so they cannot drive the terminal */
	va_start(ap, fmt);
	vsnprintf(msg, sizeof(msg), fmt, ap);
	va_end(ap);
	fprintf(stderr, "glovepup %s: %s\n", cmd_name(name),
	    gp_escape(safe, sizeof(safe), msg, strlen(msg), sizeof(msg)));
}

int
cmd_error_in(const char *name, const struct gp_error *err)
{
	char msg[GP_ERR_FILE_MAX + GP_ERR_MSG_MAX + 32];

	gp_error_format(err, msg, sizeof(msg));
	if (name != NULL)
		fprintf(stderr, "glovepup %s: %s\n", cmd_name(name), msg);
	else
		fprintf(stderr, "%s\n", msg);
	return err->code == GP_ENOMEM || err->code == GP_EIO ? EXIT_FAIL : EXIT_USAGE;
}


/* "HOST:PORT": a colon with one to five digits after it, and no such file. */
static int
looks_like_address(const char *s)
{
	const char *c = strrchr(s, ':');
	size_t d = c != NULL ? strspn(c + 1, "0123456789") : 0;

	return c != NULL && c > s && d > 0 && d <= 5 && c[1 + d] == '\0' &&
	    strchr(s, '/') == NULL && access(s, F_OK) != 0;
}

int
cmd_operand_hint(const char *name, int argc, char **argv, int first)
{
	static const char *const opts[] = { "--vmc", "--osc" };

	for (int k = 0; k < 2; k++) {
		int given = 0;

		for (int i = 1; i < argc; i++)
			given |= strcmp(argv[i], opts[k]) == 0;
		for (int i = first; given && i < argc; i++) {
			if (!looks_like_address(argv[i]))
				continue;
			cmd_warn(name, "'%s' looks like the address for %s: write %s=%s (its "
			    "value is optional, so it needs the '=')", argv[i], opts[k], opts[k],
			    argv[i]);
			return 1;
		}
	}
	return 0;
}

static void
usage(FILE *f)
{
	fprintf(f, "usage: glovepup [-h | --help] [-V | --version] [COMMAND [ARGS...]]\n\n"
	    "Puppeteer a 3D character with two data gloves.\n\ncommands:\n");
	for (const struct cmd *c = gp_commands; c->name != NULL; c++)
		fprintf(f, "  %-10s %s\n", c->name, c->summary);
	fprintf(f, "  %-10s %s\n  %-10s %s\n", "help", "this text, or `help COMMAND`: a "
	    "command's --help", "version", "print the version");
	fprintf(f, "\n`glovepup COMMAND --help` describes a command; see glovepup(1).\n");
}

static const struct cmd *
find_command(const char *name)
{
	for (const struct cmd *c = gp_commands; c->name != NULL; c++)
		if (strcmp(c->name, name) == 0)
			return c;
	return NULL;
}

/* An unknown command, with the nearest one when it is within two edits. */
static int
unknown_command(const char *name)
{
	static const char *const builtin[] = { "help", "version" };
	const char *best = NULL;
	int bd = 3;

	for (const struct cmd *c = gp_commands; c->name != NULL; c++) {
		int d = config_edit_distance(name, c->name);

		if (d < bd)
			bd = d, best = c->name;
	}
	for (int i = 0; i < 2; i++) {
		int d = config_edit_distance(name, builtin[i]);

		if (d < bd)
			bd = d, best = builtin[i];
	}
	if (best != NULL && bd * 3 <= (int)strlen(name))
		fprintf(stderr, "glovepup: unknown command '%s' (did you mean %s?)\n", name, best);
	else
		fprintf(stderr, "glovepup: unknown command '%s' (see glovepup --help)\n", name);
	return EXIT_USAGE;
}

static int
run(const struct cmd *cm, int argc, char **argv)
{
	static char name[64];

	/* getopt's own messages ("unrecognized option") start with argv[0]: make that
	 * "glovepup NAME", the prefix of every other message (cmd_name() drops it again) */
	snprintf(name, sizeof name, "glovepup %s", cm->name);
	argv[0] = name;
	/* glibc: optind = 0 fully resets getopt for the subcommand's own parse */
	optind = 0;
	return cm->run(argc, argv);
}

/* `glovepup help [COMMAND]`: the overview, or that command's --help. */
static int
help(int argc, char **argv)
{
	static char opt_help[] = "--help";
	const struct cmd *cm;

	if (argc < 2) {
		usage(stdout);
		return EXIT_OK;
	}
	if (argc > 2) {
		cmd_warn("help", "one command at a time");
		return EXIT_USAGE;
	}
	if (strcmp(argv[1], "help") == 0 || strcmp(argv[1], "version") == 0) {
		usage(stdout);
		return EXIT_OK;
	}
	if ((cm = find_command(argv[1])) == NULL)
		return unknown_command(argv[1]);
	char *sub[] = { argv[1], opt_help, NULL };

	return run(cm, 2, sub);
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
	const struct cmd *cm = find_command(argv[optind]);
	int sub = optind;

	if (cm != NULL)
		return run(cm, argc - sub, argv + sub);
	if (strcmp(argv[sub], "help") == 0)
		return help(argc - sub, argv + sub);
	if (strcmp(argv[sub], "version") == 0) {
		if (argc - sub > 1) {
			cmd_warn("version", "takes no operands");
			return EXIT_USAGE;
		}
		printf("glovepup %s\n", GLOVEPUP_VERSION);
		return EXIT_OK;
	}
	return unknown_command(argv[sub]);
}
