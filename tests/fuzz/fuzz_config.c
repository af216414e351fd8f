/* SPDX-License-Identifier: MIT */
/* fuzz_config.c - libFuzzer harness for the configuration reader: arbitrary bytes as a
 * glovepup.conf, then the effective configuration written and read back, which must give
 * the same configuration (the same text again). */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "core/format/config.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static struct gp_config c, back;
	static char formatted[32768], again[32768];
	struct gp_error err;
	char *text = malloc(size + 1);
	int n;

	if (text == NULL)
		return 0;
	memcpy(text, data, size);
	text[size] = '\0';
	config_defaults(&c);
	/* "fuzz.conf" has no directory part: a motion.table the input names is looked up in
	 * the current directory, and only regular files are read */
	if (config_parse_string(&c, text, "fuzz.conf", &err) == GP_OK) {
		/* a configuration that loaded is valid, and its own text reads back */
		if (config_validate(&c, &err) != GP_OK)
			abort();
		n = config_format(&c, formatted, sizeof(formatted));
		if (n < 0 || (size_t)n >= sizeof(formatted))
			abort();
		config_defaults(&back);
		if (config_parse_string(&back, formatted, "formatted", &err) != GP_OK)
			abort();
		if (back.nmotions != c.nmotions)
			abort();
		/* and reads back as the same configuration: the same text, past the comments
		 * that name where it came from */
		{
			int m = config_format(&back, again, sizeof(again));
			const char *x = strstr(formatted, "\n\n"), *y = strstr(again, "\n\n");

			if (m < 0 || (size_t)m >= sizeof(again) || x == NULL || y == NULL ||
			    strcmp(x, y) != 0)
				abort();
		}
	} else if (err.code == GP_OK || err.msg[0] == '\0') {
		abort();  /* every failure says why */
	}
	free(text);
	return 0;
}
