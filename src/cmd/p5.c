/* SPDX-License-Identifier: MIT */
/* p5.c - `glovepup p5 decode`: P5 input and feature reports from hex (arguments or stdin
 * lines) to text or JSON, for people reading USB captures. */
#include <getopt.h>
#include <stdio.h>
#include <string.h>

#include "cmd/cmd.h"
#include "input/p5_decode.h"

#define LINE_MAX_P5 4096

static void
usage(FILE *f)
{
	fprintf(f, "usage: glovepup p5 decode [--json] [HEX ...]\n\n"
	    "Decode P5 glove reports: input report 1 (24 bytes) and feature reports\n"
	    "6, 9 and 12, report ID first.  Each HEX argument is one report (bytes may be\n"
	    "separated by ':', '-' or, quoted, spaces); arguments that are all single bytes\n"
	    "form one report.  Without HEX, each line of standard input is one report.\n\n"
	    "  -j, --json   one JSON object per report\n"
	    "  -h, --help   this text\n");
}

static const char *
button_names(unsigned b, char *buf, size_t n)
{
	snprintf(buf, n, "%s%s%s%s%s", b == 0 ? "none" : "", b & 1 ? " A" : "", b & 2 ? " B" : "",
	    b & 4 ? " C" : "", b & 8 ? " bit3" : "");
	return buf[0] == ' ' ? buf + 1 : buf;
}

static void
print_text(const struct p5_report *r)
{
	static const char *fname[5] = { "thumb", "index", "middle", "ring", "pinky" };
	char bb[32];

	switch (r->id) {
	case P5_ID_INPUT:
		printf("input report 1\n  fingers ");
		for (int f = 0; f < 5; f++)
			printf(" %s %d", fname[f], r->u.in.finger[f]);
		printf("  (0-63)\n  buttons  %u = %s\n", r->u.in.buttons,
		    button_names(r->u.in.buttons, bb, sizeof(bb)));
		for (int s = 0; s < P5_SLOTS; s++) {
			const struct p5_slot *sl = &r->u.in.slot[s];

			if (sl->led < 0)
				printf("  slot %d   empty (%d)\n", s, sl->led_raw);
			else
				printf("  slot %d   LED %d  v2 %d  v1 %d  h %d\n", s, sl->led, sl->v2,
				    sl->v1, sl->h);
		}
		break;
	case P5_ID_F12:
		printf("feature report 12: glove type %d%s\n", r->u.f12.glove_type,
		    r->u.f12.glove_type == 0 ? " (right-hand unit)" :
		    r->u.f12.glove_type == 1 ? " (left-hand unit)" : "");
		for (int i = 0; i < P5_F12_LEDS; i++) {
			const int *v = r->u.f12.led_raw[i];

			printf("  LED %d  raw %5d %5d %5d  = %6.2f %6.2f %6.2f in (x negated)\n", i,
			    v[0], v[1], v[2], -v[0] / 100.0, v[1] / 100.0, v[2] / 100.0);
		}
		break;
	case P5_ID_F6:
		printf("feature report 6: corrections %d %d %d %d (1/32 degree: %.3f %.3f %.3f "
		    "%.3f), separation %d (%.1f in = %.4f m)\n", r->u.f6.corr_raw[0],
		    r->u.f6.corr_raw[1], r->u.f6.corr_raw[2], r->u.f6.corr_raw[3],
		    r->u.f6.corr_raw[0] / 32.0, r->u.f6.corr_raw[1] / 32.0,
		    r->u.f6.corr_raw[2] / 32.0, r->u.f6.corr_raw[3] / 32.0,
		    r->u.f6.separation_raw, r->u.f6.separation_raw / 10.0,
		    r->u.f6.separation_raw * 0.00254);
		break;
	case P5_ID_F9:
		printf("feature report 9: firmware %d.%d\n", r->u.f9.major, r->u.f9.minor);
		break;
	}
}

static void
print_json(const struct p5_report *r)
{
	switch (r->id) {
	case P5_ID_INPUT:
		printf("{\"report\":1,\"fingers_raw\":[%d,%d,%d,%d,%d],\"buttons\":%u,\"slots\":[",
		    r->u.in.finger[0], r->u.in.finger[1], r->u.in.finger[2], r->u.in.finger[3],
		    r->u.in.finger[4], r->u.in.buttons);
		for (int s = 0; s < P5_SLOTS; s++) {
			const struct p5_slot *sl = &r->u.in.slot[s];

			if (sl->led < 0)
				printf("%s{\"led\":null", s ? "," : "");
			else
				printf("%s{\"led\":%d", s ? "," : "", sl->led);
			printf(",\"v2\":%d,\"v1\":%d,\"h\":%d}", sl->v2, sl->v1, sl->h);
		}
		printf("]}\n");
		break;
	case P5_ID_F12:
		printf("{\"report\":12,\"glove_type\":%d,\"leds_raw\":[", r->u.f12.glove_type);
		for (int i = 0; i < P5_F12_LEDS; i++)
			printf("%s[%d,%d,%d]", i ? "," : "", r->u.f12.led_raw[i][0],
			    r->u.f12.led_raw[i][1], r->u.f12.led_raw[i][2]);
		printf("]}\n");
		break;
	case P5_ID_F6:
		printf("{\"report\":6,\"corrections_raw\":[%d,%d,%d,%d],\"separation_raw\":%d}\n",
		    r->u.f6.corr_raw[0], r->u.f6.corr_raw[1], r->u.f6.corr_raw[2],
		    r->u.f6.corr_raw[3], r->u.f6.separation_raw);
		break;
	case P5_ID_F9:
		printf("{\"report\":9,\"firmware\":[%d,%d]}\n", r->u.f9.major, r->u.f9.minor);
		break;
	}
}

/* Decode one report's text; where = "argument 2" or "<stdin>:7" for messages. */
static int
decode_one(const char *text, size_t len, int json, const char *where)
{
	uint8_t b[P5_MAX_REPORT];
	struct p5_report r;
	struct gp_error e;
	size_t n;

	gp_error_clear(&e);
	if (p5_hex_parse(text, len, b, sizeof(b), &n, &e) != GP_OK) {
		cmd_warn("p5", "%s:%d: %s", where, e.col, e.msg);
		return EXIT_USAGE;
	}
	if (p5_decode(b, n, &r, &e) != GP_OK) {
		cmd_warn("p5", "%s: %s", where, e.msg);
		return EXIT_USAGE;
	}
	if (json)
		print_json(&r);
	else
		print_text(&r);
	return EXIT_OK;
}

static int
decode_stdin(int json)
{
	char line[LINE_MAX_P5 + 2], where[48];
	int lineno = 0;

	while (fgets(line, sizeof(line), stdin) != NULL) {
		size_t len = strlen(line);
		const char *p = line;

		lineno++;
		snprintf(where, sizeof(where), "<stdin>:%d", lineno);
		if (len > LINE_MAX_P5) {
			cmd_warn("p5", "%s: line longer than %d characters", where, LINE_MAX_P5);
			return EXIT_USAGE;
		}
		while (*p == ' ' || *p == '\t')
			p++;
		/* blank lines and # comments let people annotate captures */
		if (*p == '\0' || *p == '\n' || *p == '\r' || *p == '#')
			continue;
		if (decode_one(p, strlen(p), json, where) != EXIT_OK)
			return EXIT_USAGE;
	}
	if (ferror(stdin)) {
		cmd_warn("p5", "reading standard input failed");
		return EXIT_FAIL;
	}
	return EXIT_OK;
}

static int
decode_args(int argc, char **argv, int json)
{
	char buf[3 * P5_MAX_REPORT + 8], where[32];
	int bytes = 1;
	size_t k = 0;

	/* no report is one byte long, so all-single-byte arguments are one pasted report */
	for (int i = 0; i < argc; i++)
		bytes &= strlen(argv[i]) <= 2;
	if (bytes && argc > 1) {
		for (int i = 0; i < argc && k + 4 < sizeof(buf); i++)
			k += (size_t)snprintf(buf + k, sizeof(buf) - k, "%s ", argv[i]);
		if (argc > P5_MAX_REPORT) {
			cmd_warn("p5", "arguments: more than %d bytes", P5_MAX_REPORT);
			return EXIT_USAGE;
		}
		return decode_one(buf, k, json, "arguments");
	}
	for (int i = 0; i < argc; i++) {
		snprintf(where, sizeof(where), "argument %d", i + 1);
		if (decode_one(argv[i], strlen(argv[i]), json, where) != EXIT_OK)
			return EXIT_USAGE;
	}
	return EXIT_OK;
}

/* Options may stand before or after the action: glovepup p5 --json decode, or
 * glovepup p5 decode --json.  Returns -1 to go on, or an exit status. */
static int
parse_opts(int argc, char **argv, int *json)
{
	static const struct option opts[] = {
		{ "help", no_argument, NULL, 'h' },
		{ "json", no_argument, NULL, 'j' },
		{ NULL, 0, NULL, 0 }
	};
	int c;

	while ((c = cmd_getopt(argc, argv, "+hj", opts)) != -1) {
		switch (c) {
		case 'h':
			usage(stdout);
			return EXIT_OK;
		case 'j':
			*json = 1;
			break;
		default:
			return EXIT_USAGE;
		}
	}
	return -1;
}

int
cmd_p5(int argc, char **argv)
{
	int json = 0, rc;

	if ((rc = parse_opts(argc, argv, &json)) >= 0)
		return rc;
	if (optind >= argc || strcmp(argv[optind], "decode") != 0)
		return optind < argc ? cmd_usage_error("p5", "unknown action '%s' (only: decode)",
		    argv[optind]) : cmd_usage_error("p5", "an action is needed: decode");
	optind++;
	if ((rc = parse_opts(argc, argv, &json)) >= 0)
		return rc;
	if (optind >= argc)
		return decode_stdin(json);
	return decode_args(argc - optind, argv + optind, json);
}
