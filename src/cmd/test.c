/* test.c - `glovepup test FILE...`: replay each trace headless and check its @expect
 * lines (trace.md §5).  Failures, then one line per file, then "N passed, M failed". */
#include <getopt.h>
#include <stdio.h>
#include <string.h>

#include "cmd/cmd.h"
#include "cmd/run.h"
#include "input/p5_trace.h"

static void
usage(FILE *f)
{
	fprintf(f, "usage: glovepup test [--raw decode|ignore] [--config FILE] TRACE...\n\n"
	    "Replay each trace headless and check its @expect assertions.\n"
	    "Exit status: 0 all passed, 1 an assertion failed, 2 a file could not be read or "
	    "parsed.\n"
	    "  -c, --config FILE  configuration file instead of the glovepup.conf search\n"
	    "  --raw MODE         raw P5 lines: decode (default) or ignore them\n"
	    "  -h, --help         this text\n");
}

/* Print the failures of one replayed trace and its summary line; count into pass and fail. */
static int
report_file(const char *path, const struct run *r, int *pass, int *fail)
{
	const struct trace *tr = &r->tr;
	int p, f;

	for (size_t i = 0; i < tr->nassert; i++) {
		const struct replay_result *res = &r->rp.res[i];

		if (res->failed)
			printf("%s:%d: t=%.3f: expected %s, got %s\n", path, tr->assert[i].line,
			    res->t, tr->assert[i].text, res->got);
		else if (res->checked == 0)
			printf("%s:%d: expected %s, never checked\n", path, tr->assert[i].line,
			    tr->assert[i].text);
	}
	replay_summary(&r->rp, &p, &f);
	if (tr->nassert == 0)
		printf("%s: nothing checked: the trace has no @expect lines\n", path);
	else if (f == 0)
		printf("%s: ok, %d assertion%s\n", path, p, p == 1 ? "" : "s");
	else
		printf("%s: FAILED, %d of %d assertions\n", path, f, p + f);
	*pass += p;
	*fail += f;
	return f == 0 ? EXIT_OK : EXIT_FAIL;
}

static int
test_one(const char *path, const char *config, int raw, int *pass, int *fail)
{
	static struct run r;
	struct gp_error err;
	char msg[GP_ERR_FILE_MAX + GP_ERR_MSG_MAX + 32], name[4 * GP_ERR_FILE_MAX];
	int rc;

	/* the file name is quoted on every line: escaped, like any message's */
	gp_escape(name, sizeof(name), path, strlen(path), strlen(path));
	if (run_open(&r, path, config, 1, raw, &err) != 0) {
		gp_error_format(&err, msg, sizeof(msg));
		fflush(stdout);
		fprintf(stderr, "glovepup test: %s\n", msg);
		printf("%s: error\n", name);
		return EXIT_USAGE;
	}
	while (run_frame(&r))
		;
	rc = report_file(name, &r, pass, fail);
	run_close(&r);
	return rc;
}

int
cmd_test(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "config", required_argument, NULL, 'c' },
		{ "raw", required_argument, NULL, 'R' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 }
	};
	const char *config = NULL;
	int c, raw = P5_RAW_DECODE, pass = 0, fail = 0, status = EXIT_OK;

	while ((c = getopt_long(argc, argv, "c:h", opts, NULL)) != -1) {
		switch (c) {
		case 'c': config = optarg; break;
		case 'R':
			if (p5_raw_mode_parse(optarg, &raw) != 0) {
				cmd_warn(argv[0], "--raw must be decode or ignore, not '%s'", optarg);
				return EXIT_USAGE;
			}
			break;
		case 'h': usage(stdout); return EXIT_OK;
		default: usage(stderr); return EXIT_USAGE;
		}
	}
	if (optind >= argc) {
		cmd_warn(argv[0], "no trace given");
		usage(stderr);
		return EXIT_USAGE;
	}
	for (int i = optind; i < argc; i++) {
		int rc = test_one(argv[i], config, raw, &pass, &fail);

		if (rc > status)
			status = rc;
	}
	printf("%d passed, %d failed%s\n", pass, fail, pass + fail == 0 ?
	    " (nothing was checked: no @expect lines)" : "");
	if (fflush(stdout) != 0)
		return EXIT_FAIL;
	return status;
}
