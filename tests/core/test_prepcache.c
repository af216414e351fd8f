/* test_prepcache.c - the prepared-data cache (src/core/prepcache.c, ctl_cache.c): entries
 * come back only for their exact key and intact, damaged ones are refused (into malloc'd
 * memory or an arena, leaving nothing allocated when refused), a directory
 * that cannot be written is no cache, and a model loaded through the cache, cold, warm or
 * over damaged entries, is bit for bit the model loaded without it. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include <cmocka.h>

#include "core/bigmem.h"
#include "core/config.h"
#include "core/ctl_int.h"
#include "core/prepcache.h"

static char tmpdir[256];

static int
setup(void **state)
{
	(void)state;
	snprintf(tmpdir, sizeof(tmpdir), "%s/gp-prepcache.XXXXXX",
	    getenv("TMPDIR") != NULL ? getenv("TMPDIR") : "/tmp");
	return mkdtemp(tmpdir) == NULL ? -1 : 0;
}

static int
teardown(void **state)
{
	char cmd[300];

	(void)state;
	snprintf(cmd, sizeof(cmd), "rm -rf '%s'", tmpdir);
	return system(cmd) == 0 ? 0 : -1;
}

static void
make_key(struct pc_buf *key, const char *slot, const char *tail)
{
	pc_key_begin(key, "test");
	pc_add_str(key, slot);
	assert_int_equal(pc_key_slot(key), 0);
	pc_key_tail(key, tail, strlen(tail));
}

/* The one file in dir (the entry just written). */
static void
entry_file(const char *dir, char *buf, size_t n)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	int found = 0;

	assert_non_null(d);
	while ((e = readdir(d)) != NULL) {
		if (e->d_name[0] == '.')
			continue;
		snprintf(buf, n, "%s/%s", dir, e->d_name);
		found++;
	}
	closedir(d);
	assert_int_equal(found, 1);
}

static int
got_malloc(const char *dir, const struct pc_buf *key, const char *want)
{
	unsigned char *p = NULL;
	size_t len = 0;
	int ok = pc_get(dir, key, NULL, &p, &len);

	if (ok)
		ok = len == strlen(want) && memcmp(p, want, len) == 0 ? 1 : 2;
	else
		assert_null(p);
	free(p);
	return ok;
}

/* The same read into an arena: a hit is the arena's latest block; a miss leaves nothing
 * allocated (the next block starts where the attempt's would have). */
static int
got_arena(const char *dir, const struct pc_buf *key, const char *want)
{
	struct gp_arena a = {0};
	unsigned char *p = NULL, *mark, *next;
	size_t len = 0;
	int ok;

	mark = gp_arena_alloc(&a, 1);
	assert_non_null(mark);
	gp_arena_undo(&a, mark);
	ok = pc_get(dir, key, &a, &p, &len);
	if (ok) {
		ok = len == strlen(want) && memcmp(p, want, len) == 0 ? 1 : 2;
		assert_ptr_equal(p, mark);
		gp_arena_undo(&a, p);
	} else {
		assert_null(p);
	}
	next = gp_arena_alloc(&a, 64);
	assert_ptr_equal(next, mark);
	for (int i = 0; i < 64; i++)
		assert_int_equal(next[i], 0);
	gp_arena_free(&a);
	return ok;
}

static int
got(const char *dir, const struct pc_buf *key, const char *want)
{
	int ok = got_malloc(dir, key, want);

	assert_int_equal(got_arena(dir, key, want), ok);
	return ok;
}

static void
test_entries(void **state)
{
	char dir[300], path[600], cmd[3200];
	struct pc_buf key, other;
	struct stat st;
	FILE *f;

	(void)state;
	snprintf(dir, sizeof(dir), "%s/entries", tmpdir);
	make_key(&key, "slot A", "the bytes of a file");
	assert_int_equal(got(dir, &key, "payload"), 0);           /* nothing yet */
	pc_put(dir, &key, "payload", 7);
	assert_int_equal(got(dir, &key, "payload"), 1);
	assert_int_equal(stat(dir, &st), 0);
	assert_int_equal(st.st_mode & 0777, 0700);
	/* the same slot with other file bytes: not this entry */
	make_key(&other, "slot A", "the bytes of a file, edited");
	assert_int_equal(got(dir, &other, "payload"), 0);
	pc_put(dir, &other, "second", 6);                        /* replaces it */
	assert_int_equal(got(dir, &key, "payload"), 0);
	assert_int_equal(got(dir, &other, "second"), 1);
	entry_file(dir, path, sizeof(path));
	/* truncated, padded, a payload byte flipped, a key byte flipped: all refused */
	assert_int_equal(stat(path, &st), 0);
	assert_int_equal(truncate(path, st.st_size - 1), 0);
	assert_int_equal(got(dir, &other, "second"), 0);
	pc_put(dir, &other, "second", 6);
	f = fopen(path, "ab");
	assert_non_null(f);
	fputc('x', f);
	fclose(f);
	assert_int_equal(got(dir, &other, "second"), 0);
	pc_put(dir, &other, "second", 6);
	for (long at = 0; at < (long)st.st_size; at += 7) {
		int c;

		f = fopen(path, "r+b");
		assert_non_null(f);
		fseek(f, at, SEEK_SET);
		c = fgetc(f);
		fseek(f, at, SEEK_SET);
		fputc(c ^ 0x10, f);
		fclose(f);
		if (got(dir, &other, "second") != 0)
			fail_msg("a flipped byte at %ld was not noticed", at);
		pc_put(dir, &other, "second", 6);
		assert_int_equal(got(dir, &other, "second"), 1);
	}
	/* an entry replaced by a link to a valid-looking file is not followed */
	snprintf(cmd, sizeof(cmd), "cp '%s' '%s.real' && rm '%s' && ln -s '%s.real' '%s'", path,
	    tmpdir, path, tmpdir, path);
	assert_int_equal(system(cmd), 0);
	assert_int_equal(got(dir, &other, "second"), 0);
	pc_buf_free(&key);
	pc_buf_free(&other);
}

static void
test_unwritable(void **state)
{
	char dir[300];
	struct pc_buf key;

	(void)state;
	make_key(&key, "slot", "bytes");
	/* a parent that does not exist two levels up, and a file where the directory goes */
	snprintf(dir, sizeof(dir), "%s/no/such/dir", tmpdir);
	pc_put(dir, &key, "x", 1);
	assert_int_equal(got(dir, &key, "x"), 0);
	snprintf(dir, sizeof(dir), "%s/file", tmpdir);
	{
		FILE *f = fopen(dir, "w");

		assert_non_null(f);
		fclose(f);
	}
	pc_put(dir, &key, "x", 1);
	assert_int_equal(got(dir, &key, "x"), 0);
	pc_put(NULL, &key, "x", 1);
	assert_int_equal(got(NULL, &key, "x"), 0);
	pc_buf_free(&key);
}

static void
test_default_dir(void **state)
{
	char buf[256];

	(void)state;
	setenv("XDG_CACHE_HOME", "/x/cache", 1);
	assert_int_equal(pc_default_dir(buf, sizeof(buf)), 0);
	assert_string_equal(buf, "/x/cache/glovepup");
	setenv("XDG_CACHE_HOME", "relative", 1);       /* ignored, as the XDG rule says */
	setenv("HOME", "/home/u", 1);
	assert_int_equal(pc_default_dir(buf, sizeof(buf)), 0);
	assert_string_equal(buf, "/home/u/.cache/glovepup");
	unsetenv("XDG_CACHE_HOME");
	unsetenv("HOME");
	assert_int_not_equal(pc_default_dir(buf, sizeof(buf)), 0);
}

static void
same_model(const struct ctl_model *a, const struct ctl_model *b)
{
	assert_int_equal(a->n, b->n);
	assert_int_equal(a->nclips, b->nclips);
	assert_memory_equal(a->posture, b->posture, sizeof(a->posture));
	assert_string_equal(a->warning, b->warning);
	for (int i = 0; i < a->nclips; i++) {
		const struct clip *x = &a->clip[i], *y = &b->clip[i];

		assert_int_equal(x->nframes, y->nframes);
		assert_int_equal(x->nmap, y->nmap);
		assert_int_equal(x->n, y->n);
		assert_int_equal(x->root, y->root);
		assert_int_equal(x->cyclic, y->cyclic);
		assert_memory_equal(&x->frame_time, &y->frame_time, sizeof(double));
		assert_memory_equal(&x->length, &y->length, sizeof(double));
		assert_memory_equal(x->node, y->node, (size_t)x->nmap * sizeof(int));
		assert_memory_equal(x->rot, y->rot,
		    (size_t)x->nframes * (size_t)x->nmap * sizeof(versor));
		assert_memory_equal(x->root_pos, y->root_pos, (size_t)x->nframes * sizeof(vec3));
		assert_memory_equal(x->root0, y->root0, sizeof(vec3));
		assert_memory_equal(x->yaw0, y->yaw0, sizeof(versor));
		assert_memory_equal(x->cycle_rot, y->cycle_rot, sizeof(versor));
		assert_memory_equal(x->cycle_pos, y->cycle_pos, sizeof(vec3));
	}
}

static int
count_entries(const char *dir)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	int n = 0;

	if (d == NULL)
		return 0;
	while ((e = readdir(d)) != NULL)
		n += e->d_name[0] != '.';
	closedir(d);
	return n;
}

/* Every entry damaged in its middle, the way a bad disk or a stray write would. */
static void
damage_all(const char *dir)
{
	DIR *d = opendir(dir);
	struct dirent *e;

	assert_non_null(d);
	while ((e = readdir(d)) != NULL) {
		char path[600];
		struct stat st;
		FILE *f;

		if (e->d_name[0] == '.')
			continue;
		snprintf(path, sizeof(path), "%s/%s", dir, e->d_name);
		assert_int_equal(stat(path, &st), 0);
		f = fopen(path, "r+b");
		assert_non_null(f);
		fseek(f, st.st_size * 3 / 4, SEEK_SET);
		fputc(0x5a ^ fgetc(f), f);
		fclose(f);
	}
	closedir(d);
}

/* The first clip's entry replaced by one with its very key and a payload that passes
 * every check of the entry (sizes, hash) but is no clip. */
static void
forge_clip_entry(const struct ctl_model *m, const struct gp_config *cfg, const char *dir)
{
	struct pc_buf key;
	char path[1024], *text;
	unsigned char junk[4000];
	long n;
	FILE *f;

	assert_int_equal(config_clip_path(cfg, 0, "data", path, sizeof(path)), 0);
	assert_int_equal(ctl_cache_key(&key, "clip", m, path, cfg->motion[0].cyclic), 0);
	f = fopen(path, "rb");
	assert_non_null(f);
	fseek(f, 0, SEEK_END);
	n = ftell(f);
	rewind(f);
	text = malloc((size_t)n);
	assert_non_null(text);
	assert_int_equal(fread(text, 1, (size_t)n, f), (size_t)n);
	fclose(f);
	pc_key_tail(&key, text, (size_t)n);
	memset(junk, 0x7f, sizeof(junk));
	pc_put(dir, &key, junk, sizeof(junk));
	pc_buf_free(&key);
	free(text);
}

/* A load through the cache in dir is plain's model; returns the entries there after it. */
static int
load_same(const struct ctl_model *plain, const struct gp_config *cfg, const char *dir)
{
	struct ctl_model *cached;
	struct gp_error err;

	assert_int_equal(ctl_model_load_cached(&cached, cfg, "data", dir, &err), GP_OK);
	same_model(plain, cached);
	ctl_model_free(cached);
	return count_entries(dir);
}

static void
test_model_same_through_cache(void **state)
{
	struct gp_config cfg;
	struct gp_error err;
	struct ctl_model *plain;
	char dir[300], cmd[700];

	(void)state;
	snprintf(dir, sizeof(dir), "%s/model", tmpdir);
	config_defaults(&cfg);
	assert_int_equal(ctl_model_load(&plain, &cfg, "data", &err), GP_OK);
	/* cold: built and stored, one entry per key posture and clip; then warm */
	assert_int_equal(load_same(plain, &cfg, dir), POSTURE_COUNT + cfg.nmotions);
	snprintf(cmd, sizeof(cmd), "cp -r '%s' '%s.cold'", dir, dir);
	assert_int_equal(system(cmd), 0);
	assert_int_equal(load_same(plain, &cfg, dir), POSTURE_COUNT + cfg.nmotions);
	/* damaged: refused, rebuilt and stored again as they were, and read back */
	damage_all(dir);
	assert_int_equal(load_same(plain, &cfg, dir), POSTURE_COUNT + cfg.nmotions);
	snprintf(cmd, sizeof(cmd), "diff -r '%s' '%s.cold' >/dev/null", dir, dir);
	assert_int_equal(system(cmd), 0);
	assert_int_equal(load_same(plain, &cfg, dir), POSTURE_COUNT + cfg.nmotions);
	/* intact but not a clip for this character (a payload the clip reader refuses):
	 * rebuilt too, and stored as it was */
	forge_clip_entry(plain, &cfg, dir);
	snprintf(cmd, sizeof(cmd), "diff -r '%s' '%s.cold' >/dev/null", dir, dir);
	assert_int_not_equal(system(cmd), 0);
	assert_int_equal(load_same(plain, &cfg, dir), POSTURE_COUNT + cfg.nmotions);
	snprintf(cmd, sizeof(cmd), "diff -r '%s' '%s.cold' >/dev/null", dir, dir);
	assert_int_equal(system(cmd), 0);
	ctl_model_free(plain);
}

/* A file of n bytes in dir, its mtime `age` seconds before now. */
static void
aged_file(const char *dir, const char *name, size_t n, time_t now, time_t age)
{
	char path[600];
	struct timespec ts[2];
	FILE *f;

	snprintf(path, sizeof(path), "%s/%s", dir, name);
	assert_non_null(f = fopen(path, "w"));
	for (size_t i = 0; i < n; i++)
		fputc('x', f);
	assert_int_equal(fclose(f), 0);
	ts[0].tv_sec = ts[1].tv_sec = now - age;
	ts[0].tv_nsec = ts[1].tv_nsec = 0;
	assert_int_equal(utimensat(AT_FDCWD, path, ts, 0), 0);
}

static int
exists(const char *dir, const char *name)
{
	char path[600];

	snprintf(path, sizeof(path), "%s/%s", dir, name);
	return access(path, F_OK) == 0;
}

static void
test_trim(void **state)
{
	static const char *const entry[5] = {
		"00000000000000000000000000000001", "00000000000000000000000000000002",
		"00000000000000000000000000000003", "00000000000000000000000000000004",
		"00000000000000000000000000000005"
	};
	const char *stale = "0123456789abcdef0123456789abcdef.1234.0.tmp";
	const char *fresh = "0123456789abcdef0123456789abcdef.1235.0.tmp";
	char dir[400];
	time_t now = time(NULL);

	(void)state;
	snprintf(dir, sizeof(dir), "%s/trim", tmpdir);
	assert_int_equal(mkdir(dir, 0700), 0);
	/* five 1000-byte entries, entry[0] the oldest; a killed writer's file, a live one's,
	 * and files of nobody's that are old and large */
	for (int i = 0; i < 5; i++)
		aged_file(dir, entry[i], 1000, now, 5000 - 1000 * i);
	aged_file(dir, stale, 100, now, 2 * 3600);
	aged_file(dir, fresh, 100, now, 10);
	aged_file(dir, "notes.txt", 100000, now, 100000);
	aged_file(dir, "0000000000000000000000000000000g", 100000, now, 100000);
	/* under the limit: only the stale temporary file goes */
	pc_trim(dir, 5000, now);
	assert_false(exists(dir, stale));
	assert_true(exists(dir, fresh));
	for (int i = 0; i < 5; i++)
		assert_true(exists(dir, entry[i]));
	/* over it: the oldest go, down to three quarters (3000 bytes: two removed) */
	pc_trim(dir, 4000, now);
	assert_false(exists(dir, entry[0]));
	assert_false(exists(dir, entry[1]));
	for (int i = 2; i < 5; i++)
		assert_true(exists(dir, entry[i]));
	assert_true(exists(dir, fresh));
	assert_true(exists(dir, "notes.txt"));
	assert_true(exists(dir, "0000000000000000000000000000000g"));
	/* a missing directory is no error */
	pc_trim("/nonexistent/glovepup", 0, now);
}

/* A hit renews an entry's mtime when it is over a day old, so trimming goes by last use. */
static void
test_hit_renews(void **state)
{
	char dir[400], path[600];
	struct pc_buf key;
	struct timespec ts[2];
	struct stat st;
	unsigned char *p;
	size_t len;
	time_t now = time(NULL);

	(void)state;
	snprintf(dir, sizeof(dir), "%s/renew", tmpdir);
	make_key(&key, "renew", "tail bytes");
	pc_put(dir, &key, "payload", 7);
	entry_file(dir, path, sizeof(path));
	ts[0].tv_sec = ts[1].tv_sec = now - 3 * 86400;
	ts[0].tv_nsec = ts[1].tv_nsec = 0;
	assert_int_equal(utimensat(AT_FDCWD, path, ts, 0), 0);
	assert_int_equal(pc_get(dir, &key, NULL, &p, &len), 1);
	free(p);
	assert_int_equal(stat(path, &st), 0);
	assert_true(st.st_mtime >= now - 60);
	pc_buf_free(&key);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_entries),
		cmocka_unit_test(test_unwritable),
		cmocka_unit_test(test_default_dir),
		cmocka_unit_test(test_model_same_through_cache),
		cmocka_unit_test(test_trim),
		cmocka_unit_test(test_hit_renews),
	};

	return cmocka_run_group_tests(tests, setup, teardown);
}
