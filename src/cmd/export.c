/* SPDX-License-Identifier: MIT */
/* export.c - `glovepup export`: bake a trace's performance into a BVH file of the
 * default character, stepping the same core as `replay --headless`. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd/cmd.h"
#include "cmd/run.h"
#include "core/base/num.h"
#include "input/p5_trace.h"
#include "output/export.h"

static void
usage(FILE *f)
{
	fprintf(f, "usage: glovepup export [--fps N] [--raw decode|ignore] [--config FILE] "
	    "-o OUT.bvh TRACE\n\n"
	    "Bake the performance of a trace into a BVH file of the default character:\n"
	    "standard right-handed Y-up BVH in metres, one frame per control step.\n"
	    "  -o, --output FILE  the BVH file to write (atomically)\n"
	    "  --fps N            control steps (and frames) per second; default replay.rate\n"
	    "  --raw MODE         raw P5 lines: decode (default) replaces the recorded samples\n"
	    "                     with the decoded ones; ignore keeps the recorded samples\n"
	    "  -c, --config FILE  configuration file instead of the glovepup.conf search\n"
	    "  -h, --help         this text\n");
}

/* --fps replaces replay.rate: the replay is prepared again at the new rate. */
static int
set_rate(struct run *r, double fps, struct gp_error *err)
{
	replay_free(&r->rp);
	r->cfg.replay_rate = (float)fps;
	return replay_init(&r->rp, &r->tr, ctl_model_skel(r->model), &r->cfg, 0, err);
}

static int
bake(struct run *r, const char *out, struct gp_error *err)
{
	struct bvh b;
	long f = 0;
	int rc;

	rc = export_init(&b, ctl_model_skel(r->model), r->rp.dt, r->rp.nframes, err);
	if (rc != 0)
		return cmd_error_in("export", err);
	while (f < r->rp.nframes && run_frame(r))
		export_frame(&b, f++, &r->pose);
	export_truncate(&b, f);
	rc = bvh_save(out, &b, 1.0, err);
	bvh_free(&b);
	if (rc != 0) {
		if (err->file[0] == '\0')
			snprintf(err->file, sizeof(err->file), "%s", out);
		return cmd_error_in("export", err);
	}
	return EXIT_OK;
}

int
cmd_export(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "output", required_argument, NULL, 'o' },
		{ "fps", required_argument, NULL, 'f' },
		{ "raw", required_argument, NULL, 'R' },
		{ "config", required_argument, NULL, 'c' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 }
	};
	static struct run r;   /* large: keep it off the stack */
	const char *out = NULL, *config = NULL;
	double fps = 0.0;
	struct gp_error err;
	int c, rc, raw = P5_RAW_DECODE;

	while ((c = cmd_getopt(argc, argv, "o:c:h", opts)) != -1) {
		switch (c) {
		case 'o': out = optarg; break;
		case 'c': config = optarg; break;
		case 'R':
			if (p5_raw_mode_parse(optarg, &raw) != 0) {
				cmd_warn(argv[0], "--raw must be decode or ignore, not '%s'", optarg);
				return EXIT_USAGE;
			}
			break;
		case 'f':
			if (num_parse_str(optarg, &fps) != NUM_OK || fps < 1.0 || fps > 1000.0) {
				cmd_warn(argv[0], "--fps must be a number from 1 to 1000, not '%s'", optarg);
				return EXIT_USAGE;
			}
			break;
		case 'h': usage(stdout); return EXIT_OK;
		default: return EXIT_USAGE;
		}
	}
	if (out == NULL || optind + 1 != argc)
		return cmd_usage_error(argv[0], "%s", out == NULL ? "-o OUT.bvh is needed" :
		    optind == argc ? "a trace file is needed" : "one trace at a time");
	/* raw P5 lines are decoded again unless --raw ignore, as in replay --headless */
	if (run_open(&r, argv[optind], config, 0, raw, &err) != 0)
		return cmd_error_in("export", &err);
	if (fps > 0.0 && set_rate(&r, fps, &err) != 0) {
		run_close(&r);
		return cmd_error_in("export", &err);
	}
	rc = bake(&r, out, &err);
	run_close(&r);
	return rc;
}
