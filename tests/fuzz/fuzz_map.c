/* SPDX-License-Identifier: MIT */
/* fuzz_map.c - libFuzzer harness for the joint map reader (rt_map_parse, rt_map_read in
 * src/core/model/rt_names.c) on the character's own skeleton.
 *
 * The first input byte chooses how the rest is read: bit 0 as a map a trace named
 * (gp_error.no_quote), bit 1 from a file through rt_map_read (gp_file_read) instead of
 * from memory.  Whatever the input:
 *   - it is read or refused with a message naming the file and a line;
 *   - read from memory or from the file, the outcome is the same (code, line, message,
 *     and every joint paired);
 *   - a map a trace named is never quoted: no run of 5 bytes of the input shows in the
 *     message unless the message's own words hold it;
 *   - a message holds no control byte, and the user's own map is quoted only up to its
 *     first byte that is not printable;
 *   - nothing hangs (watchdog.h). */
#define _GNU_SOURCE  /* memmem */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/format/bvh.h"
#include "core/base/paths.h"
#include "core/model/retarget.h"
#include "watchdog.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static struct bvh chr;
static char map_path[300];

/* Every fixed word a map message may hold, for the no-quote oracle. */
static const char vocabulary[] =
    "expected 'character_joint = source_joint' (not a joint map) "
    "the left side names no joint of the character "
    "the right side names no joint of the motion file "
    "a character joint is mapped twice "
    "line longer than 512 bytes "
    "a NUL byte in the line (a joint map is text) ";

static void
setup(void)
{
	char dir[1024], path[1100];
	struct gp_error e;
	const char *tmp = getenv("TMPDIR") != NULL ? getenv("TMPDIR") : "/tmp";

	if (gp_datadir(dir, sizeof(dir)) != 0)
		abort();
	snprintf(path, sizeof(path), "%s/character.bvh", dir);
	if (bvh_load(path, NULL, &chr, &e) != GP_OK)
		abort();
	snprintf(map_path, sizeof(map_path), "%s/gp-fuzz-map-%ld.map", tmp, (long)getpid());
}

static void
check_message(const struct gp_error *e, const uint8_t *data, size_t size, int quiet)
{
	char msg[4 * (GP_ERR_FILE_MAX + GP_ERR_MSG_MAX)];
	const char *m = e->msg;

	if (e->code == GP_OK || e->msg[0] == '\0' || e->line <= 0)
		abort();
	gp_error_format(e, msg, sizeof(msg));
	for (const unsigned char *u = (const unsigned char *)msg; *u != '\0'; u++)
		if (*u < 0x20 || *u == 0x7f)
			abort();
	for (const unsigned char *u = (const unsigned char *)m; *u != '\0'; u++)
		if (*u < 0x20 || *u == 0x7f)
			abort();  /* quoted text is cut at its first odd byte, never escaped */
	if (!quiet)
		return;
	for (size_t i = 0; m[i] != '\0' && m[i + 1] != '\0' && m[i + 2] != '\0' &&
	    m[i + 3] != '\0' && m[i + 4] != '\0'; i++)
		if (memmem(data, size, m + i, 5) != NULL &&
		    memmem(vocabulary, sizeof(vocabulary) - 1, m + i, 5) == NULL) {
			fprintf(stderr, "quoted: %s\n", m);
			abort();
		}
}

int
LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	struct gp_error e1, e2;
	int a[SKEL_MAX_NODES], b[SKEL_MAX_NODES], r1, r2, quiet, from_file;
	const char *text;
	FILE *f;

	if (chr.skel.n == 0)
		setup();
	if (size == 0)
		return 0;
	wd_begin();
	quiet = data[0] & 1;
	from_file = data[0] & 2;
	text = (const char *)data + 1;
	size--;
	for (int i = 0; i < chr.skel.n; i++)
		a[i] = b[i] = -1;
	memset(&e1, 0, sizeof(e1));
	memset(&e2, 0, sizeof(e2));
	e1.no_quote = e2.no_quote = quiet ? GP_NO_QUOTE : 0;
	r1 = rt_map_parse(text, size, map_path, &chr.skel, &chr.skel, a, &e1);
	if (r1 != GP_OK)
		check_message(&e1, data + 1, size, quiet);
	if (from_file) {
		if ((f = fopen(map_path, "wb")) == NULL)
			abort();
		if (size > 0 && fwrite(text, 1, size, f) != size)
			abort();
		fclose(f);
		r2 = rt_map_read(map_path, &chr.skel, &chr.skel, b, &e2);
		unlink(map_path);
		if (r2 != r1 || (r1 != GP_OK && (e1.line != e2.line ||
		    strcmp(e1.msg, e2.msg) != 0)) || memcmp(a, b, sizeof(int) *
		    (size_t)chr.skel.n) != 0)
			abort();
	}
	for (int i = 0; r1 == GP_OK && i < chr.skel.n; i++)
		if (a[i] < -1 || a[i] >= chr.skel.n)
			abort();
	wd_end();
	return 0;
}
