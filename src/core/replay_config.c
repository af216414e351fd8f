/* replay_config.c - a trace's @config lines applied to a configuration (trace.md §3:
 * before the first frame, wherever they stand).  Apart from replay.c so that the replay
 * loop links without the configuration reader. */
#include <stdio.h>

#include "core/replay.h"

int
trace_apply_config(const struct trace *tr, struct gp_config *cfg, struct gp_error *err)
{
	int rc;

	for (size_t i = 0; i < tr->nconfig; i++) {
		const struct trace_config *c = &tr->config[i];

		rc = config_set(cfg, c->key, c->value, tr->name, c->line, err);
		if (rc != 0) {
			if (err != NULL && err->col == 0)
				err->col = c->key_col;
			return rc;
		}
	}
	rc = config_validate(cfg, err);
	if (rc != 0 && err != NULL && err->file[0] == '\0')
		snprintf(err->file, sizeof(err->file), "%s", tr->name);
	return rc;
}
