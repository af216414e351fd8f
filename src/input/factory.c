/* SPDX-License-Identifier: MIT */
/* factory.c - --source specs to glove sources (see factory.h). */
#include <string.h>

#include "input/factory.h"
#include "input/gamepad_source.h"
#include "input/p5_source.h"
#include "input/trace_source.h"
#include "input/vmc_source.h"

const char source_kinds[] = "p5, virtual, trace:FILE, vmc[:[HOST:]PORT] or gamepad[:DEVICE]";

int
source_parse(const char *spec, int *kind, const char **arg, struct gp_error *err)
{
	*arg = "";
	if (strcmp(spec, "p5") == 0)
		*kind = SOURCE_P5;
	else if (strcmp(spec, "virtual") == 0)
		*kind = SOURCE_VIRTUAL;
	else if (strncmp(spec, "trace:", 6) == 0 && spec[6] != '\0')
		*kind = SOURCE_TRACE, *arg = spec + 6;
	else if (strcmp(spec, "vmc") == 0 || (strncmp(spec, "vmc:", 4) == 0 && spec[4] != '\0'))
		*kind = SOURCE_VMC, *arg = spec[3] == ':' ? spec + 4 : "";
	else if (strcmp(spec, "gamepad") == 0 || (strncmp(spec, "gamepad:", 8) == 0 && spec[8] != '\0'))
		*kind = SOURCE_GAMEPAD, *arg = spec[7] == ':' ? spec + 8 : "";
	else
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "unknown source '%s' (expected %s)",
		    spec, source_kinds);
	return GP_OK;
}

int
source_open(struct glove_source *src, const char *spec, const struct gp_config *cfg,
    double speed, int loop, struct gp_error *err)
{
	struct p5_options opt;
	const char *arg;
	int kind, rc;

	if ((rc = source_parse(spec, &kind, &arg, err)) != GP_OK)
		return rc;
	switch (kind) {
	case SOURCE_P5:
		p5_options_default(&opt, cfg);
		return p5_source_open_hid(src, &opt, err);
	case SOURCE_TRACE:
		return trace_source_open(src, arg, speed, loop, err);
	case SOURCE_VMC:
		return vmc_source_open(src, arg, cfg, err);
	case SOURCE_GAMEPAD:
		return gamepad_source_open(src, arg, cfg, err);
	default:
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "the virtual glove is played in "
		    "the terminal: it cannot be opened here");
	}
}
