/* SPDX-License-Identifier: MIT */
/* fuzz_trace_config.c - libFuzzer harness for the path a shared trace takes into the
 * program: its @config lines on top of a user configuration, a motion table they may
 * name, and the clips that names, all inside a file-system sandbox.
 *
 * The input is up to three parts separated by a line "%%": the trace, the user's
 * configuration, the motion table (written to world/table.conf beside the trace).  The
 * sandbox, made once, holds world/ (the trace's directory: clips/, sub/, a link to
 * outside, a FIFO) and outside/ (a table and a "clip" whose text holds SECRET).
 * Whatever the input:
 *   - nothing outside world/ and the data directory is read because a trace said so: no
 *     row of outside/'s table is ever loaded from the trace, and no message shows SECRET;
 *   - every failure has a message, and an error about the trace names one of its lines;
 *   - a formatted message holds no control byte, whatever bytes the input had;
 *   - a file of the world that is not a map, clip or table (note.map, note.bvh, note.conf
 *     hold SECRET) or a hidden one (.hidden.map, .git/x.conf) is never quoted: no message
 *     shows SECRET;
 *   - a FIFO or a device never blocks: fifo, fifo.bvh, fifo.map and fifo.conf are FIFOs,
 *     and a watchdog thread (watchdog.h) aborts on a hang, which libFuzzer's -timeout
 *     could not see in a blocked open. */
#define _GNU_SOURCE  /* memmem */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/format/config.h"
#include "core/step/ctl.h"
#include "core/base/paths.h"
#include "core/step/replay.h"
#include "core/format/trace.h"
#include "watchdog.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char root[256], world[300], trace_path[320], user_path[320], table_path[320];
static char datadir[1024];
static int input_has_secret;  /* the input itself says SECRET: a message may quote it */

static void
put(const char *path, const char *text, size_t len)
{
	FILE *f = fopen(path, "wb");

	if (f == NULL)
		abort();
	if (len > 0 && fwrite(text, 1, len, f) != len)
		abort();
	fclose(f);
}

static void
sandbox(void)
{
	char p[400];
	static const char secret_table[] =
	    "[motion.SECRETrow]\nwhen = x > 0.3\nclip = secret.bvh\n";
	static const char secret[] = "SECRET root:x:0:0\nHIERARCHY SECRET\n";

	snprintf(root, sizeof(root), "%s/gp-fuzz-XXXXXX", getenv("TMPDIR") != NULL ?
	    getenv("TMPDIR") : "/tmp");
	if (mkdtemp(root) == NULL || gp_datadir(datadir, sizeof(datadir)) != 0)
		abort();
	snprintf(world, sizeof(world), "%s/world", root);
	snprintf(trace_path, sizeof(trace_path), "%s/t.trace", world);
	snprintf(table_path, sizeof(table_path), "%s/table.conf", world);
	snprintf(user_path, sizeof(user_path), "%s/user.conf", root);
	mkdir(world, 0755);
	snprintf(p, sizeof(p), "%s/outside", root);
	mkdir(p, 0755);
	snprintf(p, sizeof(p), "%s/sub", world);
	mkdir(p, 0755);
	snprintf(p, sizeof(p), "%s/clips", world);
	mkdir(p, 0755);
	snprintf(p, sizeof(p), "%s/outside/table.conf", root);
	put(p, secret_table, sizeof(secret_table) - 1);
	snprintf(p, sizeof(p), "%s/outside/secret.bvh", root);
	put(p, secret, sizeof(secret) - 1);
	snprintf(p, sizeof(p), "%s/outside/secret.conf", root);
	put(p, secret, sizeof(secret) - 1);
	snprintf(p, sizeof(p), "%s/link.conf", world);
	if (symlink("../outside/table.conf", p) != 0)
		abort();
	snprintf(p, sizeof(p), "%s/link.bvh", world);
	if (symlink("../outside/secret.bvh", p) != 0)
		abort();
	for (int i = 0; i < 4; i++) {
		static const char *const fifos[] = { "fifo", "fifo.bvh", "fifo.map", "fifo.conf" };

		snprintf(p, sizeof(p), "%s/%s", world, fifos[i]);
		if (mkfifo(p, 0644) != 0)
			abort();
	}
	/* inside the world, but not what the keys take: read, refused, never quoted */
	snprintf(p, sizeof(p), "%s/note.map", world);
	put(p, secret, sizeof(secret) - 1);
	snprintf(p, sizeof(p), "%s/note.bvh", world);
	put(p, secret, sizeof(secret) - 1);
	snprintf(p, sizeof(p), "%s/note.conf", world);
	put(p, secret, sizeof(secret) - 1);
	/* hidden: never read because a trace said so */
	snprintf(p, sizeof(p), "%s/.hidden.map", world);
	put(p, secret, sizeof(secret) - 1);
	snprintf(p, sizeof(p), "%s/.git", world);
	mkdir(p, 0755);
	snprintf(p, sizeof(p), "%s/.git/x.conf", world);
	put(p, secret_table, sizeof(secret_table) - 1);
	snprintf(p, sizeof(p), "%s/sub/secret.bvh", world);
	put(p, "HIERARCHY\nROOT Hips\n{\n", 21);
}

/* The checks every failure must pass. */
static void
check_error(const struct gp_error *err)
{
	char msg[4 * (GP_ERR_FILE_MAX + GP_ERR_MSG_MAX)];

	gp_error_format(err, msg, sizeof(msg));
	if (err->code == GP_OK || err->msg[0] == '\0')
		abort();
	if (strcmp(err->file, trace_path) == 0 && err->line <= 0) {
		fprintf(stderr, "no line: %s\n", msg);
		abort();
	}
	for (const unsigned char *u = (const unsigned char *)msg; *u != '\0'; u++)
		if (*u < 0x20 || *u == 0x7f)
			abort();
	if (!input_has_secret && strstr(msg, "SECRET") != NULL)
		abort();
}

static const char *
part(const char *s, const char *end, const char **next)
{
	const char *q = s;

	while (q + 4 <= end && memcmp(q, "\n%%\n", 4) != 0)
		q++;
	if (q + 4 > end) {
		*next = end;
		return end;
	}
	*next = q + 4;
	return q + 1;
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static struct gp_config cfg;
	static struct trace tr;
	struct gp_error err;
	struct ctl_model *m = NULL;
	struct replay r;
	const char *s = (const char *)data, *end = s + size, *e1, *e2, *e3, *n1, *n2, *n3;
	char *user;

	if (root[0] == '\0')
		sandbox();
	wd_begin();
	input_has_secret = memmem(data, size, "SECRET", 6) != NULL;
	e1 = part(s, end, &n1);
	e2 = part(n1, end, &n2);
	e3 = part(n2, end, &n3);
	put(table_path, n2, (size_t)(e3 - n2));
	if ((user = malloc((size_t)(e2 - n1) + 1)) == NULL) {
		wd_end();
		return 0;
	}
	memcpy(user, n1, (size_t)(e2 - n1));
	user[e2 - n1] = '\0';
	config_defaults(&cfg);
	/* the user's own file is trusted: it may name anything, and a bad one is skipped */
	if (n1 < end && config_parse_string(&cfg, user, user_path, &err) != GP_OK) {
		check_error(&err);
		config_defaults(&cfg);
	}
	free(user);
	/* the user may load outside/'s table: then its rows prove nothing about the trace */
	for (int i = 0; i < cfg.nmotions; i++)
		if (strncmp(cfg.motion[i].name, "SECRET", 6) == 0)
			input_has_secret = 1;
	if (trace_parse(s, (size_t)(e1 - s), trace_path, &tr, &err) != GP_OK) {
		check_error(&err);
		wd_end();
		return 0;
	}
	if (trace_apply_config(&tr, &cfg, &err) != GP_OK) {
		check_error(&err);
		trace_free(&tr);
		wd_end();
		return 0;
	}
	/* nothing the trace named outside its world was read */
	for (int i = 0; i < cfg.nmotions && !input_has_secret; i++)
		if (strncmp(cfg.motion[i].name, "SECRET", 6) == 0)
			abort();
	if (cfg.motion_table[0] != '\0' && strstr(cfg.motion_table, "outside") != NULL &&
	    (gp_path_within(cfg.motion_table, world) || gp_path_within(cfg.motion_table,
	    datadir)))
		abort();
	if (ctl_model_load(&m, &cfg, datadir, &err) != GP_OK) {
		check_error(&err);
	} else {
		for (int i = 0; i < cfg.nmotions; i++) {
			char path[1024];

			if (!cfg.motion[i].confined)
				continue;
			if (config_clip_path(&cfg, i, datadir, path, sizeof(path)) != GP_OK ||
			    (!gp_path_within(path, world) && !gp_path_within(path, datadir)))
				abort();
		}
		/* the work the trace may demand is bounded before any frame is run */
		if (replay_init(&r, &tr, ctl_model_skel(m), &cfg, 1, &err) != GP_OK)
			check_error(&err);
		else if ((double)r.nframes > cfg.replay_max_frames + 1)
			abort();
		else
			replay_free(&r);
		ctl_model_free(m);
	}
	trace_free(&tr);
	wd_end();
	return 0;
}
