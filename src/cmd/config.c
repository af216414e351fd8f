/* SPDX-License-Identifier: MIT */
/* config.c - `glovepup config`: the effective configuration (defaults, then the file the
 * search finds, then a trace's @config lines) printed in glovepup.conf(5) syntax, once
 * every clip and map it names can be read. */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cmd/cmd.h"
#include "core/format/config.h"
#include "core/base/err.h"
#include "core/base/file.h"
#include "core/base/paths.h"
#include "core/step/replay.h"
#include "core/format/trace.h"

static void
usage(FILE *f)
{
	fprintf(f, "usage: glovepup config [--config FILE] [TRACE]\n\n"
	    "Print the configuration glovepup would run with: the built-in defaults, then the\n"
	    "configuration file, then TRACE's @config lines when a trace is given.  The text\n"
	    "is glovepup.conf(5) syntax and reads back as the same configuration; a bad file,\n"
	    "or a clip or map it names that cannot be read, is reported as FILE:LINE: a\n"
	    "message naming the key (exit 2).\n"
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

/* Every clip and map file a motion row names can be read, as a replay will need them:
 * else the line that named it, the key and why, as replay says it (exit 2).  Built-in
 * rows are checked only where the data directory is found. */
static int
check_files(const struct gp_config *cfg)
{
	char dir[CFG_PATH_MAX], path[CFG_PATH_MAX], map[CFG_PATH_MAX];
	int have_dir = gp_datadir(dir, sizeof(dir)) == 0;
	struct gp_error err;

	for (int i = 0; i < cfg->nmotions; i++) {
		const struct cfg_motion *row = &cfg->motion[i];

		if (row->clip_base[0] == '\0' && row->clip[0] != '/' && !have_dir)
			continue;
		if (config_clip_path(cfg, i, have_dir ? dir : "", path, sizeof(path)) != 0 ||
		    config_map_path(cfg, i, have_dir ? dir : "", map, sizeof(map)) != 0) {
			gp_error_set(&err, GP_ELIMIT, row->clip_from, row->clip_line, 0,
			    "motion.%s.clip: the clip's or map's path is too long", row->name);
			return cmd_error_in("config", &err);
		}
		for (int k = 0; k < 2; k++) {
			const char *p = k == 0 ? path : map;

			if (p[0] == '\0')
				continue;
			char why[GP_ERR_MSG_MAX];
			size_t size;
			int fd;

			/* readable, and a regular file: the size is the loader's to judge */
			if (gp_file_open(p, (size_t)-1, &fd, &size, &err) == GP_OK) {
				close(fd);
				continue;
			}
			snprintf(why, sizeof(why), "%s", err.msg);
			gp_error_set(&err, GP_EINPUT, row->clip_from, k == 0 ? row->clip_line : 0,
			    0, "motion.%s.%s: %.200s: %.80s", row->name, k == 0 ? "clip" : "map",
			    p, why);
			return cmd_error_in("config", &err);
		}
	}
	return EXIT_OK;
}

/* The built-in rows' clips and maps are relative to the data directory, which a file
 * cannot say (a relative name in a file is relative to that file): printed as absolute
 * paths, the text reads back to the same files. */
static void
absolute_builtin(struct gp_config *cfg)
{
	char dir[CFG_PATH_MAX], path[CFG_PATH_MAX];

	if (gp_datadir(dir, sizeof(dir)) != 0)
		return;
	for (int i = 0; i < cfg->nmotions; i++) {
		struct cfg_motion *row = &cfg->motion[i];

		if (row->clip_base[0] == '\0' && row->clip[0] != '\0' && row->clip[0] != '/' &&
		    config_clip_path(cfg, i, dir, path, sizeof(path)) == 0 &&
		    strlen(path) < sizeof(row->clip))
			memcpy(row->clip, path, strlen(path) + 1);
		if (row->map_base[0] == '\0' && row->map[0] != '\0' && row->map[0] != '/' &&
		    config_map_path(cfg, i, dir, path, sizeof(path)) == 0 &&
		    strlen(path) < sizeof(row->map))
			memcpy(row->map, path, strlen(path) + 1);
	}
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
	if (rc == EXIT_OK)
		rc = check_files(&cfg);
	if (rc != EXIT_OK)
		return rc;
	absolute_builtin(&cfg);
	return print(&cfg);
}
