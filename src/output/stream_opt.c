/* SPDX-License-Identifier: MIT */
/* stream_opt.c - the command-line side of the --vmc and --osc streams: their options and
 * HOST:PORT values checked, apart from stream.c and osc.c so that a command parsing them
 * links no liblo (the lean glovepup parses `replay --headless` options itself). */
#include "output/stream.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int
osc_parse_hostport(const char *s, char *host, int hostn, char *port, int portn,
    struct gp_error *err)
{
	const char *colon, *h = s;
	size_t hl;

	if (s[0] == '[') {
		const char *close = strchr(s, ']');

		if (close == NULL || close[1] != ':')
			return gp_error_set(err, GP_EINVAL, NULL, 0, 0,
			    "'%s': expected [IPV6]:PORT", s);
		h = s + 1;
		hl = (size_t)(close - h);
		colon = close + 1;
	} else {
		colon = strrchr(s, ':');
		if (colon == NULL)
			return gp_error_set(err, GP_EINVAL, NULL, 0, 0,
			    "'%s': expected HOST:PORT", s);
		hl = (size_t)(colon - s);
	}
	if (hl == 0 || hl >= (size_t)hostn)
		return gp_error_set(err, GP_EINVAL, NULL, 0, 0, "'%s': bad host", s);
	{
		char *end;
		long p = strtol(colon + 1, &end, 10);

		if (colon[1] == '\0' || *end != '\0' || p < 1 || p > 65535)
			return gp_error_set(err, GP_EINVAL, NULL, 0, 0,
			    "'%s': port must be 1..65535", s);
	}
	memcpy(host, h, hl);
	host[hl] = '\0';
	snprintf(port, (size_t)portn, "%s", colon + 1);
	return GP_OK;
}

int
stream_opt(struct stream_opts *o, int opt, const char *arg, struct gp_error *err)
{
	char host[256], port[16];

	switch (opt) {
	case STREAM_OPT_VMC:
	case STREAM_OPT_OSC:
		if (arg == NULL)
			arg = opt == STREAM_OPT_VMC ? OSC_DEFAULT_VMC : OSC_DEFAULT_RAW;
		if (osc_parse_hostport(arg, host, sizeof(host), port, sizeof(port), err) != GP_OK)
			return -1;
		if (opt == STREAM_OPT_VMC)
			o->vmc = arg;
		else
			o->osc = arg;
		return 1;
	case STREAM_OPT_VMC_NO_BUNDLE:
		o->vmc_bundle = 0;
		return 1;
	default:
		return 0;
	}
}
