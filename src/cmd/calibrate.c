/* SPDX-License-Identifier: MIT */
/* calibrate.c - `glovepup calibrate`: the wizard (src/tui/calib_wizard.c), the headless
 * computation on a recorded sweep (--headless --trace), and --show. */
#include <errno.h>
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cmd/cmd.h"
#include "core/step/calib.h"
#include "core/format/config.h"
#include "core/base/num.h"
#include "core/format/trace.h"
#include "output/json.h"
#include "tui/calib_wizard.h"

static const char *const step_meta[3] = { "calib.rest", "calib.sweep", "calib.fingers" };
static const char *const step_opt[3] = { "--rest", "--sweep", "--fingers" };
static const char *const time_opt[3] = { "--rest-time", "--sweep-time", "--fingers-time" };

struct cal_args {
	int headless, show, json, ascii, only_step;
	const char *trace, *out, *config, *source, *record;
	const char *window[3];     /* --rest/--sweep/--fingers T0..T1 */
	double step_time[3];       /* --rest-time ...; 0: from the configuration */
	double countdown;          /* --countdown S */
};

static void
usage(FILE *f)
{
	fprintf(f, "usage: glovepup calibrate [--source SRC] [--record FILE]\n"
	    "                          [--step rest|sweep|fingers|ranges] [--config FILE]\n"
	    "       glovepup calibrate --headless --trace FILE [-o FILE] [--rest T0..T1]\n"
	    "                          [--sweep T0..T1] [--fingers T0..T1]\n"
	    "       glovepup calibrate --show [--json] [--config FILE]\n\n"
	    "Measure each glove's workspace box, rest point and finger ranges, and adjust the\n"
	    "range boxes; save them into the configuration file (see CALIBRATION in glovepup(1)).\n"
	    "  -s, --source SRC       wizard: p5 (default), virtual, trace:FILE, or\n"
	    "                         vmc[:[HOST:]PORT] (a VMC hand tracker, port 39540),\n"
	    "                         or gamepad[:DEVICE]\n"
	    "  -r, --record FILE      wizard: save the session as a trace with calib.* @meta\n"
	    "      --step STEP        wizard: redo one step only, then save\n"
	    "      --rest-time S      seconds of the rest step (calibrate.rest_time)\n"
	    "      --sweep-time S     seconds of the sweep step (calibrate.sweep_time)\n"
	    "      --fingers-time S   seconds of the fingers step (calibrate.fingers_time)\n"
	    "      --countdown S      wizard: seconds to get ready before each step (3)\n"
	    "      --headless         compute from --trace FILE, no screen\n"
	    "  -t, --trace FILE       headless: the recorded session\n"
	    "  -o, --output FILE      headless: write the keys into FILE (default: stdout)\n"
	    "      --rest T0..T1      headless: the rest window, seconds of the trace\n"
	    "      --sweep T0..T1     headless: the sweep window\n"
	    "      --fingers T0..T1   headless: the fingers window\n"
	    "      --show             print the active calibration and where each key came from\n"
	    "      --json             with --show: as one JSON object, for scripts\n"
	    "  -c, --config FILE      configuration file instead of the glovepup.conf search\n"
	    "      --ascii            wizard: ASCII lines only\n"
	    "  -h, --help             this text\n");
}

/* The configuration in use, and the path it came from ("" for the defaults).  With
 * create, a --config FILE that does not exist yet is the defaults: the wizard creates it
 * when it saves, as --headless -o does. */
static int
load_config(const struct cal_args *a, struct gp_config *cfg, char *path, size_t n,
    int create)
{
	struct gp_error e;

	if (create && a->config != NULL && access(a->config, F_OK) != 0 && errno == ENOENT) {
		config_defaults(cfg);
		path[0] = '\0';
	} else if (config_resolve(cfg, a->config, path, n, &e) != 0) {
		return cmd_error_in("calibrate", &e);
	}
	for (int i = 0; i < 3; i++)
		if (a->step_time[i] > 0)
			cfg->calib_time[i] = (float)a->step_time[i];
	return EXIT_OK;
}

/* Window of step i: the option, else the trace's @meta, else the default: the steps back
 * to back from the first sample, each as long as its configured duration. */
static int
pick_window(const struct cal_args *a, const struct trace *tr, const struct gp_config *cfg,
    int i, struct calib_window *w)
{
	struct gp_error e;
	const char *m = trace_meta_get(tr, step_meta[i]);
	double t0 = tr->nrec > 0 ? tr->rec[0].s.t : 0.0;

	gp_error_clear(&e);
	if (a->window[i] != NULL) {
		if (calib_window_parse(a->window[i], w, step_opt[i], &e) != 0)
			return cmd_error_in("calibrate", &e);
		return EXIT_OK;
	}
	if (m != NULL) {
		if (calib_window_parse(m, w, step_meta[i], &e) != 0) {
			snprintf(e.file, sizeof(e.file), "%s", tr->name);
			return cmd_error_in("calibrate", &e);
		}
		return EXIT_OK;
	}
	for (int k = 0; k < i; k++)
		t0 += cfg->calib_time[k];
	w->from = t0;
	w->to = t0 + cfg->calib_time[i];
	return EXIT_OK;
}

static int
write_keys(const char *out, const struct calib_keys *k)
{
	struct gp_error e;

	gp_error_clear(&e);
	if (out == NULL) {
		for (int i = 0; i < k->n; i++)
			printf("%s = %s\n", k->key[i], k->value[i]);
		return fflush(stdout) == 0 ? EXIT_OK : EXIT_FAIL;
	}
	if (config_save_keys(out, k->key, k->value, k->n, CFG_SAVE_BACKUP, &e) != 0)
		return cmd_error_in("calibrate", &e);
	cmd_warn("calibrate", "wrote %d keys to %s", k->n, out);
	return EXIT_OK;
}

static int
run_headless(const struct cal_args *a)
{
	struct gp_config cfg;
	struct trace tr;
	struct calib_opts o;
	struct calib_window w[3];
	struct calib_result r;
	struct calib_keys k;
	struct glove_sample *s;
	struct gp_error e;
	char path[CFG_PATH_MAX];
	int rc;

	if ((rc = load_config(a, &cfg, path, sizeof(path), 0)) != EXIT_OK)
		return rc;
	gp_error_clear(&e);
	if (trace_load(a->trace, &tr, &e) != 0)
		return cmd_error_in("calibrate", &e);
	for (int i = 0; i < 3 && rc == EXIT_OK; i++)
		rc = pick_window(a, &tr, &cfg, i, &w[i]);
	s = rc == EXIT_OK ? malloc((tr.nrec + 1) * sizeof(*s)) : NULL;
	if (rc == EXIT_OK && s == NULL)
		rc = EXIT_FAIL, cmd_warn("calibrate", "out of memory");
	for (size_t i = 0; s != NULL && i < tr.nrec; i++)
		s[i] = tr.rec[i].s;
	calib_opts_default(&o);
	if (rc == EXIT_OK && calib_compute(s, (int)tr.nrec, &w[0], &w[1], &w[2], &o, &r, &e) != 0) {
		snprintf(e.file, sizeof(e.file), "%s", tr.name);
		cmd_error_in("calibrate", &e);
		rc = EXIT_FAIL;  /* a refused calibration: the data, not the usage, is at fault */
	}
	if (rc == EXIT_OK) {
		calib_check(&cfg, &o, s, (int)tr.nrec, &w[2], &r);
		for (int i = 0; i < r.nwarnings; i++)
			fprintf(stderr, "glovepup calibrate: warning: %s\n", r.warning[i]);
		calib_keys_build(&r, &cfg, 0, &k);
		rc = write_keys(a->out, &k);
	}
	free(s);
	trace_free(&tr);
	return rc;
}

static void
json_path_or_null(const char *s)
{
	if (s != NULL && s[0] != '\0')
		json_fput_string(stdout, s);
	else
		fputs("null", stdout);
}

/* --show --json: the same facts for scripts, one object; every value is the string the
 * configuration file would hold. */
static int
show_json(const struct cal_args *a, const struct gp_config *cfg, const char *path,
    const char *const *keys, const int *line, int n)
{
	char bak[CFG_PATH_MAX + 8], where[CFG_PATH_MAX], value[CALIB_VALUE_MAX];

	snprintf(bak, sizeof(bak), "%s.bak", path);
	if (config_save_path(a->config, where, sizeof(where)) != 0)
		where[0] = '\0';
	fputs("{\"file\":", stdout);
	json_path_or_null(path);
	fputs(",\"backup\":", stdout);
	json_path_or_null(path[0] != '\0' && access(bak, F_OK) == 0 ? bak : NULL);
	fputs(",\"saves_into\":", stdout);
	json_path_or_null(where);
	fputs(",\"keys\":[", stdout);
	for (int i = 0; i < n; i++) {
		int from_file = path[0] != '\0' && line[i] > 0;

		calib_key_value(cfg, keys[i], value, sizeof(value));
		fputs(i > 0 ? ",\n {\"key\":" : "\n {\"key\":", stdout);
		json_fput_string(stdout, keys[i]);
		fputs(",\"value\":", stdout);
		json_fput_string(stdout, value);
		fputs(",\"file\":", stdout);
		json_path_or_null(from_file ? path : NULL);
		if (from_file)
			printf(",\"line\":%d}", line[i]);
		else
			fputs(",\"line\":null}", stdout);
	}
	fputs("]}\n", stdout);
	return fflush(stdout) == 0 ? EXIT_OK : EXIT_FAIL;
}

static int
run_show(const struct cal_args *a)
{
	const char *keys[CALIB_KEYS_MAX];
	int line[CALIB_KEYS_MAX], n = 0;
	struct gp_config cfg;
	struct gp_error e;
	char path[CFG_PATH_MAX], bak[CFG_PATH_MAX + 8], value[CALIB_VALUE_MAX];
	int rc;

	if ((rc = load_config(a, &cfg, path, sizeof(path), 0)) != EXIT_OK)
		return rc;
	while (n < CALIB_KEYS_MAX && (keys[n] = calib_key_name(n)) != NULL)
		n++;
	gp_error_clear(&e);
	if (path[0] != '\0' && calib_key_lines(path, keys, n, line, &e) != 0)
		return cmd_error_in("calibrate", &e);
	if (a->json)
		return show_json(a, &cfg, path, keys, line, n);
	if (path[0] == '\0') {
		char where[CFG_PATH_MAX];

		printf("# calibration: built-in defaults (no configuration file)\n");
		if (config_save_path(a->config, where, sizeof(where)) == 0)
			printf("# `glovepup calibrate` saves into %s\n", where);
	} else {
		snprintf(bak, sizeof(bak), "%s.bak", path);
		printf("# calibration: %s\n", path);
		printf("# previous calibration: %s\n", access(bak, F_OK) == 0 ? bak : "none");
	}
	for (int i = 0; i < n; i++) {
		calib_key_value(&cfg, keys[i], value, sizeof(value));
		if (path[0] != '\0' && line[i] > 0)
			printf("%-21s = %-34s # %s, line %d\n", keys[i], value, path, line[i]);
		else
			printf("%-21s = %-34s # built-in default\n", keys[i], value);
	}
	return fflush(stdout) == 0 ? EXIT_OK : EXIT_FAIL;
}

static int
run_wizard(const struct cal_args *a)
{
	struct calib_wizard_opts w;
	struct calib_opts o;
	struct gp_config cfg;
	char path[CFG_PATH_MAX], save[CFG_PATH_MAX];
	int rc;

	if ((rc = load_config(a, &cfg, path, sizeof(path), 1)) != EXIT_OK)
		return rc;
	if (config_save_path(a->config, save, sizeof(save)) != 0) {
		cmd_warn("calibrate", "nowhere to save: set HOME or XDG_CONFIG_HOME, or use "
		    "--config FILE");
		return EXIT_USAGE;
	}
	calib_opts_default(&o);
	memset(&w, 0, sizeof(w));
	w.cmd = "calibrate";
	w.source = a->source;
	w.save_path = save;
	w.record = a->record;
	w.only_step = a->only_step;
	w.ascii = a->ascii;
	w.countdown = a->countdown;
	w.copts = &o;
	w.cfg = &cfg;
	return calib_wizard_run(&w);
}

static int
parse_time(const char *opt, const char *s, double *out)
{
	if (num_parse_str(s, out) != NUM_OK || !(*out > 0) || *out > 600) {
		cmd_warn("calibrate", "%s wants seconds, more than 0 and at most 600, not '%s'",
		    opt, s);
		return -1;
	}
	return 0;
}

/* What the options allow together; 0 when fine. */
static int
check_args(const struct cal_args *a)
{
	const char *bad = NULL;

	if (a->headless && a->show)
		bad = "--headless and --show do not go together";
	else if (a->headless && a->trace == NULL)
		bad = "--headless needs --trace FILE";
	else if (!a->headless && (a->trace != NULL || a->out != NULL || a->window[0] != NULL ||
	    a->window[1] != NULL || a->window[2] != NULL))
		bad = "--trace, -o and the --rest/--sweep/--fingers windows need --headless";
	else if (a->json && !a->show)
		bad = "--json goes with --show";
	else if ((a->headless || a->show) && (a->record != NULL || a->only_step >= 0))
		bad = "--record and --step belong to the wizard";
	if (bad != NULL)
		cmd_warn("calibrate", "%s", bad);
	return bad != NULL;
}

int
cmd_calibrate(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "headless", no_argument, NULL, 'H' }, { "show", no_argument, NULL, 'S' },
		{ "trace", required_argument, NULL, 't' }, { "output", required_argument, NULL, 'o' },
		{ "config", required_argument, NULL, 'c' }, { "source", required_argument, NULL, 's' },
		{ "record", required_argument, NULL, 'r' }, { "step", required_argument, NULL, 'p' },
		{ "rest", required_argument, NULL, 1 }, { "sweep", required_argument, NULL, 2 },
		{ "fingers", required_argument, NULL, 3 },
		{ "rest-time", required_argument, NULL, 4 }, { "sweep-time", required_argument, NULL, 5 },
		{ "fingers-time", required_argument, NULL, 6 },
		{ "countdown", required_argument, NULL, 7 },
		{ "ascii", no_argument, NULL, 'a' }, { "help", no_argument, NULL, 'h' },
		{ "json", no_argument, NULL, 'j' },
		{ NULL, 0, NULL, 0 }
	};
	struct cal_args a;
	int c;

	memset(&a, 0, sizeof(a));
	a.source = "p5";
	a.only_step = -1;
	a.countdown = 3;
	while ((c = cmd_getopt(argc, argv, "t:o:c:s:r:h", opts)) != -1) {
		switch (c) {
		case 'H': a.headless = 1; break;
		case 'S': a.show = 1; break;
		case 'j': a.json = 1; break;
		case 't': a.trace = optarg; break;
		case 'o': a.out = optarg; break;
		case 'c': a.config = optarg; break;
		case 's': a.source = optarg; break;
		case 'r': a.record = optarg; break;
		case 'a': a.ascii = 1; break;
		case 'p':
			a.only_step = calib_step_parse(optarg);
			if (a.only_step < 0 || a.only_step == CALIB_REVIEW) {
				cmd_warn(argv[0], "--step wants rest, sweep, fingers or ranges, not '%s'",
				    optarg);
				return EXIT_USAGE;
			}
			break;
		case 1: case 2: case 3: a.window[c - 1] = optarg; break;
		case 4: case 5: case 6:
			if (parse_time(time_opt[c - 4], optarg, &a.step_time[c - 4]) != 0)
				return EXIT_USAGE;
			break;
		case 7:
			if (num_parse_str(optarg, &a.countdown) != NUM_OK || !(a.countdown >= 0) ||
			    a.countdown > 60) {
				cmd_warn(argv[0], "--countdown wants seconds from 0 to 60, not '%s'",
				    optarg);
				return EXIT_USAGE;
			}
			break;
		case 'h': usage(stdout); return EXIT_OK;
		default: return EXIT_USAGE;
		}
	}
	if (optind != argc)
		return cmd_usage_error(argv[0], "unexpected argument '%s'", argv[optind]);
	if (check_args(&a) != 0)
		return EXIT_USAGE;
	if (a.show)
		return run_show(&a);
	return a.headless ? run_headless(&a) : run_wizard(&a);
}
