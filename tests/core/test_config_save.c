/* SPDX-License-Identifier: MIT */
/* test_config_save.c - in-place, atomic rewriting of configuration keys
 * (src/core/format/config_save.c): comments and other keys survive byte for byte. */
#include <dirent.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <cmocka.h>

#include "core/format/config.h"

static char tmpdir[256];
static struct gp_error err;

static void
path_of(char *buf, size_t n, const char *name)
{
	snprintf(buf, n, "%s/%s", tmpdir, name);
}

static void
put(const char *name, const char *text)
{
	char path[512];
	FILE *f;

	path_of(path, sizeof(path), name);
	assert_non_null(f = fopen(path, "wb"));
	fputs(text, f);
	fclose(f);
}

/* The file's bytes, or NULL when it does not exist. */
static char *
get(const char *name)
{
	static char buf[8192];
	char path[512];
	size_t n;
	FILE *f;

	path_of(path, sizeof(path), name);
	if ((f = fopen(path, "rb")) == NULL)
		return NULL;
	n = fread(buf, 1, sizeof(buf) - 1, f);
	buf[n] = '\0';
	fclose(f);
	return buf;
}

static int
save(const char *name, const char *const *k, const char *const *v, int n, int flags)
{
	char path[512];
	int rc;

	path_of(path, sizeof(path), name);
	rc = config_save_keys(path, k, v, n, flags, &err);
	if (rc != GP_OK)
		print_message("save: %s:%d: %s\n", err.file, err.line, err.msg);
	return rc;
}

static void
test_replace_in_place(void **state)
{
	static const char before[] =
	    "# my glovepup settings\n"
	    "fingers.bend_on = 0.7\n"
	    "\n"
	    "[workspace.left]\n"
	    "min = -0.2 -0.15 -0.85   ; measured 12 Dec\n"
	    "max=0.2 0.25 -0.45\n"
	    "\n"
	    "; waist tuning\n"
	    "[waist]\n"
	    "  engage_speed   =   0.12\n"
	    "[fingers]\n"
	    "switch = toggle\n";
	static const char after[] =
	    "# my glovepup settings\n"
	    "fingers.bend_on = 0.7\n"
	    "\n"
	    "[workspace.left]\n"
	    "min = -0.3 -0.1 -0.9   ; measured 12 Dec\n"
	    "max=0.3 0.2 -0.4\n"
	    "\n"
	    "; waist tuning\n"
	    "[waist]\n"
	    "  engage_speed   =   0.12\n"
	    "[fingers]\n"
	    "switch = toggle\n";
	const char *k[] = { "workspace.left.max", "workspace.left.min" };
	const char *v[] = { "0.3 0.2 -0.4", "-0.3 -0.1 -0.9" };

	(void)state;
	put("a.conf", before);
	assert_int_equal(save("a.conf", k, v, 2, 0), GP_OK);
	assert_string_equal(get("a.conf"), after);
	assert_null(get("a.conf.bak"));
	/* saving the same values again changes nothing */
	assert_int_equal(save("a.conf", k, v, 2, 0), GP_OK);
	assert_string_equal(get("a.conf"), after);
}

static void
test_append_to_sections(void **state)
{
	static const char before[] =
	    "[workspace.left]\n"
	    "min = -0.2 -0.15 -0.85\n"
	    "; the right glove follows\n"
	    "\n"
	    "[fingers]\n"
	    "bend_on = 0.7\n"
	    "\n"
	    "# end";
	static const char after[] =
	    "[workspace.left]\n"
	    "min = -0.2 -0.15 -0.85\n"
	    "max = 0.3 0.3 -0.3\n"
	    "; the right glove follows\n"
	    "\n"
	    "[fingers]\n"
	    "bend_on = 0.7\n"
	    "left.min = 0.1 0.1 0.1 0.1 0.1\n"
	    "\n"
	    "# end\n"
	    "\n"
	    "[workspace.right]\n"
	    "min = -0.1 -0.1 -0.9\n"
	    "max = 0.1 0.1 -0.5\n"
	    "\n"
	    "[motion.walk]\n"
	    "cancel = 0.2\n";
	const char *k[] = { "workspace.left.max", "workspace.right.min", "fingers.left.min",
		"motion.walk.cancel", "workspace.right.max" };
	const char *v[] = { "0.3 0.3 -0.3", "-0.1 -0.1 -0.9", "0.1 0.1 0.1 0.1 0.1", "0.2",
		"0.1 0.1 -0.5" };

	(void)state;
	put("b.conf", before);
	assert_int_equal(save("b.conf", k, v, 5, 0), GP_OK);
	assert_string_equal(get("b.conf"), after);
}

static void
test_crlf_and_backup(void **state)
{
	static const char before[] = "; dos\r\n[waist]\r\nengage_time = 0.1\r\n";
	const char *k[] = { "waist.engage_time", "waist.release_time" };
	const char *v[] = { "0.2", "0.4" };
	struct stat st;
	char path[512];

	(void)state;
	put("c.conf", before);
	path_of(path, sizeof(path), "c.conf");
	chmod(path, 0600);
	assert_int_equal(save("c.conf", k, v, 2, CFG_SAVE_BACKUP), GP_OK);
	assert_string_equal(get("c.conf"),
	    "; dos\r\n[waist]\r\nengage_time = 0.2\r\nrelease_time = 0.4\r\n");
	assert_string_equal(get("c.conf.bak"), before);
	assert_int_equal(stat(path, &st), 0);
	assert_int_equal(st.st_mode & 0777, 0600);
}

/* sudo must not take a user's file: run as root (CI is), a file owned by another uid and
 * gid keeps its owner, group and mode, and so does its backup. */
static void
test_owner_kept(void **state)
{
	const char *k[] = { "fingers.bend_on" };
	const char *v[] = { "0.7" };
	struct stat st;
	char path[512], bak[520];

	(void)state;
	if (geteuid() != 0) {
		skip();  /* only root can give a file to another user */
		return;
	}
	put("own.conf", "# theirs\n[fingers]\nbend_on = 0.6\n");
	path_of(path, sizeof(path), "own.conf");
	snprintf(bak, sizeof(bak), "%s.bak", path);
	assert_int_equal(chown(path, 4321, 4322), 0);
	assert_int_equal(chmod(path, 0640), 0);
	assert_int_equal(save("own.conf", k, v, 1, CFG_SAVE_BACKUP), GP_OK);
	assert_string_equal(get("own.conf"), "# theirs\n[fingers]\nbend_on = 0.7\n");
	assert_int_equal(stat(path, &st), 0);
	assert_int_equal(st.st_uid, 4321);
	assert_int_equal(st.st_gid, 4322);
	assert_int_equal(st.st_mode & 07777, 0640);
	assert_int_equal(stat(bak, &st), 0);
	assert_int_equal(st.st_uid, 4321);
	assert_int_equal(st.st_gid, 4322);
	assert_int_equal(st.st_mode & 07777, 0640);
}

/* A read-only file is not replaced behind its owner's back: refused, naming it. */
static void
test_read_only_refused(void **state)
{
	static const char before[] = "[fingers]\nbend_on = 0.6\n";
	const char *k[] = { "fingers.bend_on" };
	const char *v[] = { "0.7" };
	char path[512];

	(void)state;
	put("ro.conf", before);
	path_of(path, sizeof(path), "ro.conf");
	assert_int_equal(chmod(path, 0444), 0);
	assert_int_equal(config_save_keys(path, k, v, 1, CFG_SAVE_BACKUP, &err), GP_EINVAL);
	assert_string_equal(err.file, path);
	assert_non_null(strstr(err.msg, "read-only (mode 0444)"));
	assert_string_equal(get("ro.conf"), before);
	assert_null(get("ro.conf.bak"));
	chmod(path, 0644);
}

static int
count_entries(const char *dir)
{
	struct dirent *e;
	DIR *d = opendir(dir);
	int n = 0;

	assert_non_null(d);
	while ((e = readdir(d)) != NULL)
		n += e->d_name[0] != '.';
	closedir(d);
	return n;
}

static void
test_create_and_round_trip(void **state)
{
	const char *k[] = { "workspace.left.min", "workspace.left.max", "fingers.right.max" };
	const char *v[] = { "-0.25 -0.2 -0.9", "0.25 0.3 -0.4", "0.9 0.9 0.9 0.9 0.8" };
	struct gp_config c;
	char path[512];

	(void)state;
	path_of(path, sizeof(path), "new/dir/glovepup.conf");
	assert_int_equal(config_save_keys(path, k, v, 3, CFG_SAVE_BACKUP, &err), GP_OK);
	assert_string_equal(get("new/dir/glovepup.conf"),
	    "[workspace.left]\nmin = -0.25 -0.2 -0.9\nmax = 0.25 0.3 -0.4\n\n"
	    "[fingers.right]\nmax = 0.9 0.9 0.9 0.9 0.8\n");
	assert_null(get("new/dir/glovepup.conf.bak"));
	config_defaults(&c);
	assert_int_equal(config_load(&c, path, &err), GP_OK);
	assert_float_equal(c.workspace[0].min[0], -0.25, 1e-6);
	assert_float_equal(c.workspace[0].max[2], -0.4, 1e-6);
	assert_float_equal(c.finger_max[1][4], 0.8, 1e-6);
	/* no temporary file is left behind */
	path_of(path, sizeof(path), "new/dir");
	assert_int_equal(count_entries(path), 1);
}

static void
test_symlink_kept(void **state)
{
	const char *k[] = { "ik.wrist" };
	const char *v[] = { "follow" };
	char target[512], link[512], buf[512];
	ssize_t n;

	(void)state;
	put("target.conf", "# dotfiles\n[ik]\nwrist = zero\n");
	path_of(target, sizeof(target), "target.conf");
	path_of(link, sizeof(link), "link.conf");
	assert_int_equal(symlink(target, link), 0);
	assert_int_equal(save("link.conf", k, v, 1, 0), GP_OK);
	n = readlink(link, buf, sizeof(buf) - 1);
	assert_true(n > 0);
	buf[n] = '\0';
	assert_string_equal(buf, target);
	assert_string_equal(get("target.conf"), "# dotfiles\n[ik]\nwrist = follow\n");
}

static void
test_rejects(void **state)
{
	static const char before[] = "[waist]\nengage_speed = 0.2\n";
	const char *bad_key[] = { "waist.engage_sped" };
	const char *bad_val[] = { "fast" };
	const char *k1[] = { "waist.engage_speed" };
	const char *semi[] = { "0.1 ; x" };
	const char *nl[] = { "0.1\nfoo = 1" };
	const char *k2[] = { "waist.engage_speed", "waist.engage_speed" };
	const char *v2[] = { "0.1", "0.2" };
	const char *k3[] = { "fingers.bend_on" };
	const char *v3[] = { "0.3" };

	(void)state;
	put("r.conf", before);
	assert_int_equal(save("r.conf", bad_key, v2, 1, 0), GP_ENOENT);
	assert_non_null(strstr(err.msg, "did you mean 'waist.engage_speed'?"));
	assert_int_equal(save("r.conf", k1, bad_val, 1, 0), GP_EPARSE);
	assert_non_null(strstr(err.file, "r.conf"));
	assert_int_equal(save("r.conf", k1, semi, 1, 0), GP_EINVAL);
	assert_int_equal(save("r.conf", k1, nl, 1, 0), GP_EINVAL);
	assert_int_equal(save("r.conf", k2, v2, 2, 0), GP_EINVAL);
	/* bend_on 0.3 is below the default bend_off 0.4: the file would not load */
	assert_int_equal(save("r.conf", k3, v3, 1, 0), GP_ERANGE);
	assert_int_equal(save("r.conf", k1, v2, -1, 0), GP_EINVAL);
	assert_string_equal(get("r.conf"), before);
	/* a directory is not a file to replace */
	assert_int_equal(save("", k1, v2, 1, 0), GP_EINVAL);
	assert_non_null(strstr(err.msg, "is a directory"));
	assert_int_equal(config_save_keys(NULL, k1, v2, 1, 0, &err), GP_EINVAL);
}

/* config_format writes the whole effective configuration; reading it back gives the same
 * configuration. */
static void
test_format_round_trip(void **state)
{
	static struct gp_config a, b;
	static char text[16384];
	int n;

	(void)state;
	config_defaults(&a);
	assert_int_equal(config_parse_string(&a, "[waist]\nengage_angle = 25\n[ik]\n"
	    "wrist = follow\n[motion.punch]\nwhen = z > 0.2\nclip = /abs/punch.bvh\n"
	    "arms = yes\n[motion.duck]\nenabled = no\n[fingers]\nswitch = toggle\n",
	    "fmt.conf", &err), GP_OK);
	n = config_format(&a, text, sizeof(text));
	assert_true(n > 0 && (size_t)n < sizeof(text));
	assert_int_equal((int)strlen(text), n);
	assert_int_equal(config_format(&a, NULL, 0), n);
	config_defaults(&b);
	if (config_parse_string(&b, text, "formatted", &err) != GP_OK)
		print_message("%d: %s\n%s", err.line, err.msg, text);
	assert_int_equal(err.code, GP_OK);
	assert_int_equal(b.nmotions, a.nmotions);
	for (int i = 0; i < a.nmotions; i++) {
		assert_string_equal(b.motion[i].name, a.motion[i].name);
		assert_string_equal(b.motion[i].clip, a.motion[i].clip);
		assert_int_equal(b.motion[i].axis, a.motion[i].axis);
		assert_int_equal(b.motion[i].op, a.motion[i].op);
		assert_float_equal(b.motion[i].value, a.motion[i].value, 1e-6);
		assert_int_equal(b.motion[i].arms, a.motion[i].arms);
	}
	assert_float_equal(b.engage_angle, a.engage_angle, 1e-6);
	assert_int_equal(b.wrist, CFG_WRIST_FOLLOW);
	assert_int_equal(b.finger_switch, CFG_SWITCH_TOGGLE);
	assert_memory_equal(&b.range_waist, &a.range_waist, sizeof(a.range_waist));
	assert_memory_equal(b.workspace, a.workspace, sizeof(a.workspace));
	assert_memory_equal(b.finger_max, a.finger_max, sizeof(a.finger_max));
	/* a short buffer still gets a NUL-terminated prefix */
	assert_int_equal(config_format(&a, text, 10), n);
	assert_int_equal((int)strlen(text), 9);
}

static int
setup(void **state)
{
	(void)state;
	snprintf(tmpdir, sizeof(tmpdir), "%s/gp-save-XXXXXX",
	    getenv("TMPDIR") != NULL ? getenv("TMPDIR") : "/tmp");
	return mkdtemp(tmpdir) == NULL ? -1 : 0;
}

static int
teardown(void **state)
{
	char cmd[600];

	(void)state;
	snprintf(cmd, sizeof(cmd), "rm -rf '%s'", tmpdir);
	return system(cmd) == 0 ? 0 : -1;
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_replace_in_place),
		cmocka_unit_test(test_append_to_sections),
		cmocka_unit_test(test_crlf_and_backup),
		cmocka_unit_test(test_create_and_round_trip),
		cmocka_unit_test(test_symlink_kept),
		cmocka_unit_test(test_owner_kept),
		cmocka_unit_test(test_read_only_refused),
		cmocka_unit_test(test_rejects),
		cmocka_unit_test(test_format_round_trip),
	};

	return cmocka_run_group_tests(tests, setup, teardown);
}
