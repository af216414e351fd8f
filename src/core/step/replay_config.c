/* SPDX-License-Identifier: MIT */
/* replay_config.c - a trace's @config lines applied to a configuration (docs/trace-format.md §3:
 * before the first frame, wherever they stand).  Apart from replay.c so that the replay
 * loop links without the configuration reader.
 *
 * A trace is shared in bug reports, so it is untrusted: the files its lines name are
 * confined to its own directory and the data directory (config_confine), and it cannot
 * raise the limits that bound what it may demand (replay.max_*,
 * motion.max_clip_bytes). */
#include <stdio.h>
#include <string.h>

#include "core/step/replay.h"

static const char *
line_key(const void *ctx, int i)
{
	return ((const struct trace *)ctx)->config[i].key;
}

int
trace_apply_config(const struct trace *tr, struct gp_config *cfg, struct gp_error *err)
{
	int rc, i;

	config_confine(cfg, tr->name);
	for (size_t k = 0; k < tr->nconfig; k++) {
		const struct trace_config *c = &tr->config[k];

		if (strncmp(c->key, "replay.max_", 11) == 0 ||
		    strcmp(c->key, "motion.max_clip_bytes") == 0) {
			rc = gp_error_set(err, GP_EINVAL, tr->name, c->line, c->key_col, "%s cannot "
			    "be set by a trace (it bounds what a trace may demand); set it in "
			    "glovepup.conf or with --config", c->key);
			if (err != NULL)
				snprintf(err->key, sizeof(err->key), "%s", c->key);
			return rc;
		}
		rc = config_set(cfg, c->key, c->value, tr->name, c->line, err);
		if (rc != 0) {
			if (err != NULL && err->col == 0 && err->line == c->line &&
			    strcmp(err->file, tr->name) == 0)
				err->col = c->key_col;
			return rc;
		}
	}
	rc = config_validate(cfg, err);
	if (rc != 0 && err != NULL && err->file[0] == '\0') {
		/* a cross-key check: blame the @config line of the key (or its partner) */
		snprintf(err->file, sizeof(err->file), "%s", tr->name);
		i = config_blame(err->key, (int)tr->nconfig, line_key, tr);
		/* a row of a motion table the trace named: the line that named the table */
		for (size_t k = tr->nconfig; i < 0 && k-- > 0;)
			if (strcmp(tr->config[k].key, "motion.table") == 0)
				i = (int)k;
		/* otherwise the lines together made it: the last one completed it */
		if (i < 0 && tr->nconfig > 0)
			i = (int)tr->nconfig - 1;
		if (i >= 0) {
			err->line = tr->config[i].line;
			err->col = tr->config[i].key_col;
		}
	}
	return rc;
}
