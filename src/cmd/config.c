/* config.c - `glovepup config`: the effective configuration (defaults, then the file the
 * search finds, then a trace's @config lines) printed in glovepup.conf(5) syntax. */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd/cmd.h"
#include "core/config.h"
#include "core/replay.h"
#include "core/trace.h"

static void
usage(FILE *f)
{
	fprintf(f, "usage: glovepup config [--config FILE] [TRACE]\n\n"
	    "Print the configuration glovepup would run with: the built-in defaults, then the\n"
	    "configuration file, then TRACE's @config lines when a trace is given.  The text\n"
	    "is glovepup.conf(5) syntax and reads back as the same configuration; a bad file\n"
	    "is reported as FILE:LINE: a message naming the key (exit 2).\n"
	    "  -c, --config FILE  configuration file instead of the glovepup.conf search\n"
	    "  -h, --help         this text\n");
}

static int
load(const char *config, const char *trace_path, struct gp_config *cfg)
{
	static struct trace tr;  /* large: keep it off the stack */
	char path[CFG_PATH_MAX];
	struct gp_error err;
	int rc;

	if (config_resolve(cfg, config, path, sizeof(path), &err) != 0)
		return cmd_error_in("config", &err);
	if (trace_path == NULL)
		return EXIT_OK;
	if (trace_load(trace_path, &tr, &err) != 0)
		return cmd_error_in("config", &err);
	rc = trace_apply_config(&tr, cfg, &err);
	trace_free(&tr);
	return rc != 0 ? cmd_error_in("config", &err) : EXIT_OK;
}

static int
print(const struct gp_config *cfg)
{
	int n = config_format(cfg, NULL, 0);
	char *text = malloc((size_t)n + 1);

	if (text == NULL) {
		cmd_warn("config", "out of memory");
		return EXIT_FAIL;
	}
	config_format(cfg, text, (size_t)n + 1);
	errno = 0;
	if (fwrite(text, 1, (size_t)n, stdout) != (size_t)n || fflush(stdout) != 0) {
		cmd_warn("config", "cannot write the configuration: %s",
		    errno != 0 ? strerror(errno) : "write error");
		free(text);
		return EXIT_FAIL;
	}
	free(text);
	return EXIT_OK;
}

int
cmd_config(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "config", required_argument, NULL, 'c' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 }
	};
	static struct gp_config cfg;
	const char *config = NULL;
	int c, rc;

	while ((c = cmd_getopt(argc, argv, "c:h", opts)) != -1) {
		switch (c) {
		case 'c': config = optarg; break;
		case 'h': usage(stdout); return EXIT_OK;
		default: return EXIT_USAGE;
		}
	}
	if (argc - optind > 1)
		return cmd_usage_error(argv[0], "one trace at most");
	rc = load(config, optind < argc ? argv[optind] : NULL, &cfg);
	return rc != EXIT_OK ? rc : print(&cfg);
}
