/* SPDX-License-Identifier: MIT */
/* cli.c - what every command line shares: the "glovepup NAME:" prefix of messages, usage
 * errors on one line with a "did you mean" and where to read more, getopt without its own
 * messages, commands found by name or unique prefix, and `help` and `version`. */
#include <getopt.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cmd/cmd.h"
#include "core/base/editdist.h"
#include "core/base/err.h"

const char *
cmd_name(const char *name)
{
	return strncmp(name, "glovepup ", 9) == 0 ? name + 9 : name;
}

static void
vwarn(const char *name, const char *tail, const char *fmt, va_list ap)
{
	char msg[1024], safe[2048];

	/* messages quote arguments and file names: escaped, so they cannot drive the terminal */
	vsnprintf(msg, sizeof(msg), fmt, ap);
	gp_escape(safe, sizeof(safe), msg, strlen(msg), sizeof(msg));
	if (name == NULL || *cmd_name(name) == '\0' || strcmp(name, "glovepup") == 0)
		fprintf(stderr, "glovepup: %s%s\n", safe, tail);
	else
		fprintf(stderr, "glovepup %s: %s%s\n", cmd_name(name), safe, tail);
}

void
cmd_warn(const char *name, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vwarn(name, "", fmt, ap);
	va_end(ap);
}

int
cmd_usage_error(const char *name, const char *fmt, ...)
{
	char tail[96], cmd[32];
	const char *n = name != NULL ? cmd_name(name) : "";
	va_list ap;

	/* `help bvh` covers `bvh info` too: the first word is the command */
	snprintf(cmd, sizeof(cmd), "%.*s", (int)strcspn(n, " "), n);
	if (cmd[0] == '\0' || strcmp(cmd, "glovepup") == 0)
		snprintf(tail, sizeof(tail), "; see 'glovepup help'");
	else
		snprintf(tail, sizeof(tail), "; see 'glovepup help %s'", cmd);
	va_start(ap, fmt);
	vwarn(name, tail, fmt, ap);
	va_end(ap);
	return EXIT_USAGE;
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

/* --- suggestions ------------------------------------------------------------------- */

/* Close enough to suggest: at most three edits, and few for the word's length (but a
 * two-letter word may still be one edit off: p6 -> p5). */
static int
close_enough(int d, size_t len)
{
	return d <= 3 && (size_t)d * 3 <= len + 1;
}

struct near {
	const char *name[4];
	int n, best;
	size_t len;
	int prefixes;           /* the word is a prefix of name[] (they outrank edits) */
};

static void
near_init(struct near *nr, const char *word)
{
	memset(nr, 0, sizeof(*nr));
	nr->best = GP_EDIT_MAX + 1;
	nr->len = strlen(word);
}

static void
near_add(struct near *nr, const char *word, const char *cand)
{
	size_t wlen = strlen(word);
	int d;

	if (wlen > 0 && strncmp(word, cand, wlen) == 0 && cand[wlen] != '\0') {
		if (!nr->prefixes)
			nr->n = 0, nr->prefixes = 1;
		if (nr->n < 4)
			nr->name[nr->n++] = cand;
		return;
	}
	if (nr->prefixes)
		return;
	d = gp_edit_distance(word, cand);
	if (!close_enough(d, nr->len) || d > nr->best)
		return;
	if (d < nr->best)
		nr->best = d, nr->n = 0;
	if (nr->n < 4)
		nr->name[nr->n++] = cand;
}

/* " (did you mean X?)", " (did you mean X or Y?)", or "" */
static void
near_text(const struct near *nr, const char *quote, char *out, size_t n)
{
	size_t k = 0;

	out[0] = '\0';
	if (nr->n == 0)
		return;
	k += (size_t)snprintf(out + k, n - k, " (did you mean ");
	for (int i = 0; i < nr->n && k < n; i++)
		k += (size_t)snprintf(out + k, n - k, "%s%s%s%s", i == 0 ? "" :
		    i + 1 == nr->n ? " or " : ", ", quote, nr->name[i], quote);
	if (k < n)
		snprintf(out + k, n - k, "?)");
}

/* --- options ------------------------------------------------------------------------ */

/* An unknown long option word ("--headles", "--fsp=10"): the options it is a prefix of,
 * else the nearest names. */
static int
bad_long(const char *name, const char *elem, const struct option *longs,
    const char *const *also, const char *also_form)
{
	char word[GP_EDIT_MAX + 1], dword[GP_EDIT_MAX + 3], hint[320], cands[40][48];
	struct near nr;
	int nc = 0;

	snprintf(word, sizeof(word), "%.*s", (int)strcspn(elem + 2, "="), elem + 2);
	snprintf(dword, sizeof(dword), "--%s", word);
	for (int i = 0; also != NULL && also[i] != NULL; i++)
		if (strcmp(also[i], word) == 0)
			return cmd_usage_error(name, "--%s is an option of %s", word, also_form);
	near_init(&nr, word);
	for (int i = 0; longs[i].name != NULL && nc < 40; i++)
		snprintf(cands[nc++], sizeof(cands[0]), "--%s", longs[i].name);
	for (int i = 0; also != NULL && also[i] != NULL && nc < 40; i++)
		snprintf(cands[nc++], sizeof(cands[0]), "--%s", also[i]);
	for (int i = 0; i < nc; i++)
		near_add(&nr, dword, cands[i]);
	near_text(&nr, "'", hint, sizeof(hint));
	return cmd_usage_error(name, "unknown option '--%s'%s", word, hint);
}

static const struct option *
long_by_val(const struct option *longs, int val, int has_arg)
{
	for (int i = 0; longs[i].name != NULL; i++)
		if (longs[i].val == val && longs[i].flag == NULL &&
		    (has_arg < 0 || longs[i].has_arg == has_arg))
			return &longs[i];
	return NULL;
}

int
cmd_getopt_also(int argc, char **argv, const char *shorts, const struct option *longs,
    const char *const *also, const char *also_form)
{
	char os[64];
	const char *s = shorts, *elem;
	int li = -1, c, k = 0;

	/* a leading ':' makes a missing argument ':' rather than '?'; opterr = 0 silences
	 * getopt, which would start its messages with argv[0] and print nothing helpful */
	if (*s == '+')
		os[k++] = *s++;
	os[k++] = ':';
	snprintf(os + k, sizeof(os) - (size_t)k, "%s", s);
	opterr = 0;
	c = getopt_long(argc, argv, os, longs, &li);
	if (c == -1)
		return -1;
	elem = optind >= 1 && optind <= argc ? argv[optind - 1] : "";
	if (c == ':') {
		const struct option *o = long_by_val(longs, optopt, required_argument);

		if (strncmp(elem, "--", 2) == 0 && o != NULL)
			return cmd_usage_error(argv[0], "--%s needs a value", o->name), '?';
		if (o != NULL)
			return cmd_usage_error(argv[0], "-%c (--%s) needs a value", optopt,
			    o->name), '?';
		return cmd_usage_error(argv[0], "-%c needs a value", optopt), '?';
	}
	if (c == '?') {
		const struct option *o = optopt != 0 ? long_by_val(longs, optopt, no_argument) :
		    NULL;

		if (optopt == 0 && strncmp(elem, "--", 2) == 0)
			return bad_long(argv[0], elem, longs, also, also_form), '?';
		if (o != NULL && strncmp(elem, "--", 2) == 0 && strchr(elem, '=') != NULL)
			return cmd_usage_error(argv[0], "--%s takes no value", o->name), '?';
		if (optopt > ' ' && optopt < 127)
			return cmd_usage_error(argv[0], "unknown option '-%c'", optopt), '?';
		return cmd_usage_error(argv[0], "unknown option"), '?';
	}
	if (li >= 0) {
		/* Long options are written in full: getopt would take any unique prefix, which
		 * a new option can make ambiguous and which no page documents. */
		const char *e = elem;
		size_t n = strlen(longs[li].name);

		if (longs[li].has_arg == required_argument && optarg == elem && optind >= 2)
			e = argv[optind - 2];
		if (strncmp(e, "--", 2) == 0 && (strncmp(e + 2, longs[li].name, n) != 0 ||
		    (e[2 + n] != '\0' && e[2 + n] != '=')))
			return bad_long(argv[0], e, longs, also, also_form), '?';
	}
	return c;
}

int
cmd_getopt(int argc, char **argv, const char *shorts, const struct option *longs)
{
	return cmd_getopt_also(argc, argv, shorts, longs, NULL, NULL);
}

/* --- commands ----------------------------------------------------------------------- */

static const char *const builtin[] = { "help", "version" };

static void
overview(FILE *f)
{
	fprintf(f, "usage: glovepup [-h | --help] [-V | --version] [COMMAND [ARGS...]]\n\n"
	    "Puppeteer a 3D character with two data gloves.\n\ncommands:\n");
	for (const struct cmd *c = gp_commands; c->name != NULL; c++)
		fprintf(f, "  %-10s %s\n", c->name, c->summary);
	fprintf(f, "  %-10s %s\n  %-10s %s\n", "help", "this text, or `help COMMAND`: a "
	    "command's --help", "version", "print the version");
	fprintf(f, "\n`glovepup COMMAND --help` describes a command, and a command may be "
	    "shortened\nto a unique prefix (`glovepup cal`); see glovepup(1).\n");
}

/* The command a word names: exactly, or as the prefix of one command alone.  NULL with
 * the message printed when there is none (a "did you mean" when one is close). */
static const char *
resolve(const char *word)
{
	size_t wl = strlen(word);
	const char *only = NULL;
	char hint[320];
	struct near nr;
	int n = 0;

	for (const struct cmd *c = gp_commands; c->name != NULL; c++)
		if (strcmp(c->name, word) == 0)
			return c->name;
	for (int i = 0; i < 2; i++)
		if (strcmp(builtin[i], word) == 0)
			return builtin[i];
	for (const struct cmd *c = gp_commands; c->name != NULL; c++)
		if (wl > 0 && strncmp(c->name, word, wl) == 0)
			only = c->name, n++;
	for (int i = 0; i < 2; i++)
		if (wl > 0 && strncmp(builtin[i], word, wl) == 0)
			only = builtin[i], n++;
	if (n == 1 && word[0] != '-')
		return only;
	near_init(&nr, word);
	for (const struct cmd *c = gp_commands; c->name != NULL; c++)
		near_add(&nr, word, c->name);
	for (int i = 0; i < 2; i++)
		near_add(&nr, word, builtin[i]);
	near_text(&nr, "", hint, sizeof(hint));
	if (word[0] == '-')
		cmd_usage_error("glovepup", "'%s' is not a command (options go after it)%s", word,
		    hint);
	else
		cmd_usage_error("glovepup", "%s command '%s'%s", n > 1 ? "ambiguous" : "unknown",
		    word, hint);
	return NULL;
}

static const struct cmd *
find_command(const char *name)
{
	for (const struct cmd *c = gp_commands; c->name != NULL; c++)
		if (strcmp(c->name, name) == 0)
			return c;
	return NULL;
}

static int
run(const struct cmd *cm, int argc, char **argv)
{
	static char name[64];

	/* "glovepup NAME", the prefix of every message (cmd_name() drops it again) */
	snprintf(name, sizeof name, "glovepup %s", cm->name);
	argv[0] = name;
	/* glibc: optind = 0 fully resets getopt for the subcommand's own parse */
	optind = 0;
	return cm->run(argc, argv);
}

static int
help_usage(FILE *f, const char *which)
{
	if (strcmp(which, "help") == 0)
		fprintf(f, "usage: glovepup help [COMMAND]\n"
		    "Print the list of commands, or COMMAND's --help (see glovepup(1)).\n");
	else
		fprintf(f, "usage: glovepup version\nPrint the version (the same as "
		    "glovepup --version).\n");
	return EXIT_OK;
}

static int
is_help_opt(const char *s)
{
	return strcmp(s, "--help") == 0 || strcmp(s, "-h") == 0;
}

/* `glovepup help [COMMAND]`: the overview, or that command's --help. */
static int
help(int argc, char **argv)
{
	static char opt_help[] = "--help";
	const struct cmd *cm;
	const char *name;

	if (argc < 2) {
		overview(stdout);
		return EXIT_OK;
	}
	if (argc == 2 && is_help_opt(argv[1]))
		return help_usage(stdout, "help");
	if (argc > 2)
		return cmd_usage_error("help", "one command at a time");
	if (argv[1][0] == '-')
		return cmd_usage_error("help", "unknown option '%s'", argv[1]);
	if ((name = resolve(argv[1])) == NULL)
		return EXIT_USAGE;
	if ((cm = find_command(name)) == NULL)
		return help_usage(stdout, name);
	char *sub[] = { argv[1], opt_help, NULL };

	return run(cm, 2, sub);
}

static int
version(int argc, char **argv)
{
	if (argc == 2 && is_help_opt(argv[1]))
		return help_usage(stdout, "version");
	if (argc > 1)
		return cmd_usage_error("version", argv[1][0] == '-' ? "unknown option '%s'" :
		    "takes no operands ('%s')", argv[1]);
	printf("glovepup %s\n", GLOVEPUP_VERSION);
	return EXIT_OK;
}

int
cmd_main(int argc, char **argv, int (*dflt)(int, char **))
{
	static const struct option opts[] = {
		{ "help", no_argument, NULL, 'h' },
		{ "version", no_argument, NULL, 'V' },
		{ NULL, 0, NULL, 0 }
	};
	static char top[] = "glovepup";
	const struct cmd *cm;
	const char *name;
	int c, sub;

	if (argc > 0)
		argv[0] = top;
	/* '+' stops at the first non-option: the rest belongs to the subcommand. */
	while ((c = cmd_getopt(argc, argv, "+hV", opts)) != -1) {
		switch (c) {
		case 'h':
			overview(stdout);
			return EXIT_OK;
		case 'V':
			printf("glovepup %s\n", GLOVEPUP_VERSION);
			return EXIT_OK;
		default:
			return EXIT_USAGE;
		}
	}
	if (optind >= argc) {
		/* plain `glovepup` is live use (which falls back to the demo without gloves) */
		static char live_name[] = "live";
		char *live_argv[] = { live_name, NULL };

		optind = 0;
		return dflt(1, live_argv);
	}
	sub = optind;
	if ((name = resolve(argv[sub])) == NULL)
		return EXIT_USAGE;
	if ((cm = find_command(name)) != NULL)
		return run(cm, argc - sub, argv + sub);
	return strcmp(name, "help") == 0 ? help(argc - sub, argv + sub) :
	    version(argc - sub, argv + sub);
}
