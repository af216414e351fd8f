/* SPDX-License-Identifier: MIT */
/* paths.c - the data directory search of paths.h, and the containment
 * test that keeps a trace's files inside its own world.  Pure apart from secure_getenv, readlink
 * on /proc/self/exe, access(2) and realpath(3): nothing is printed or allocated. */
#define _GNU_SOURCE  /* secure_getenv(); realpath() */
#include "core/base/paths.h"

#include <limits.h>
#include <sys/stat.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/base/err.h"

#ifndef GLOVEPUP_DATADIR
#define GLOVEPUP_DATADIR "/usr/local/share/glovepup"
#endif

#define PATH_BUF 4096

/* Copy s into buf without trailing slashes (but keep a lone "/"). */
static int
copy_dir(const char *s, char *buf, size_t n)
{
	size_t len = strlen(s);

	while (len > 1 && s[len - 1] == '/')
		len--;
	if (len >= n)
		return GP_ELIMIT;
	memcpy(buf, s, len);
	buf[len] = '\0';
	return GP_OK;
}

static int
has_mark(const char *dir)
{
	char path[PATH_BUF];
	int len = snprintf(path, sizeof(path), "%s/" GP_DATA_MARK, dir);

	return len > 0 && (size_t)len < sizeof(path) && access(path, R_OK) == 0;
}

/* Cut the last path component of dir in place; 0 when nothing is left to cut. */
static int
dir_up(char *dir)
{
	char *slash = strrchr(dir, '/');

	if (slash == NULL || slash == dir)
		return 0;
	*slash = '\0';
	return 1;
}

/* Look for DIR/data beside exe, one and two levels up. */
static int
search_tree(const char *exe, char *buf, size_t n)
{
	char dir[PATH_BUF], data[PATH_BUF];
	int len;

	if (exe == NULL || strlen(exe) >= sizeof(dir))
		return GP_ENOENT;
	memcpy(dir, exe, strlen(exe) + 1);
	for (int up = 0; up < 3; up++) {
		if (!dir_up(dir))
			break;
		len = snprintf(data, sizeof(data), "%s/data", dir);
		if (len > 0 && (size_t)len < sizeof(data) && has_mark(data))
			return copy_dir(data, buf, n);
	}
	return GP_ENOENT;
}

int
gp_datadir_search(const char *env, const char *exe, const char *builtin, char *buf,
    size_t n)
{
	int rc;

	if (n == 0)
		return GP_ELIMIT;
	buf[0] = '\0';
	if (env != NULL && env[0] != '\0')
		return copy_dir(env, buf, n);
	rc = search_tree(exe, buf, n);
	if (rc != GP_ENOENT)
		return rc;
	rc = copy_dir(builtin, buf, n);
	if (rc != GP_OK)
		return rc;
	return has_mark(buf) ? GP_OK : GP_ENOENT;
}

/* The running executable's path into exe (PATH_BUF bytes); NULL without /proc, or for a
 * path too long to trust: the searches then skip their step beside it. */
static const char *
self_exe(char *exe)
{
	ssize_t len = readlink("/proc/self/exe", exe, PATH_BUF - 1);

	if (len <= 0 || (size_t)len >= PATH_BUF - 1)
		return NULL;
	exe[len] = '\0';
	return exe;
}

const char *
gp_env_path(const char *name)
{
	return secure_getenv(name);
}

int
gp_datadir(char *buf, size_t n)
{
	char exe[PATH_BUF];

	return gp_datadir_search(gp_env_path("GLOVEPUP_DATADIR"), self_exe(exe), GLOVEPUP_DATADIR,
	    buf, n);
}

int
gp_data_path(const char *rel, char *buf, size_t n)
{
	char dir[PATH_BUF];
	int rc, len;

	if (rel[0] == '/')
		return copy_dir(rel, buf, n) == GP_OK ? GP_OK : GP_ELIMIT;
	rc = gp_datadir(dir, sizeof(dir));
	if (rc == GP_ELIMIT)
		return rc;
	len = snprintf(buf, n, "%s/%s", dir, rel);
	if (len < 0 || (size_t)len >= n)
		return GP_ELIMIT;
	return rc;
}

int
gp_join_path(const char *dir, const char *rel, char *buf, size_t n)
{
	int len;

	if (rel[0] == '/' || dir[0] == '\0' || strcmp(dir, ".") == 0)
		len = snprintf(buf, n, "%s", rel);
	else
		len = snprintf(buf, n, "%s%s%s", dir, dir[strlen(dir) - 1] == '/' ? "" : "/",
		    rel);
	return len >= 0 && (size_t)len < n ? GP_OK : GP_ELIMIT;
}

/* realpath of path, or of its directory joined to its last component when the file does
 * not exist (yet), so a missing file inside a root is still "inside" and gets the reader's
 * own "No such file" message. */
static int
resolve(const char *path, char *out)
{
	char dir[PATH_MAX];
	const char *slash, *base;
	size_t dl;

	struct stat st;

	if (realpath(path, out) != NULL)
		return 0;
	if (lstat(path, &st) == 0)
		return -1;  /* it exists but does not resolve: a dangling or looping link */
	slash = strrchr(path, '/');
	base = slash != NULL ? slash + 1 : path;
	if (strcmp(base, "") == 0 || strcmp(base, ".") == 0 || strcmp(base, "..") == 0)
		return -1;
	dl = slash == NULL ? 0 : slash == path ? 1 : (size_t)(slash - path);
	if (dl >= sizeof(dir))
		return -1;
	if (dl == 0)
		snprintf(dir, sizeof(dir), ".");
	else
		snprintf(dir, sizeof(dir), "%.*s", (int)dl, path);
	if (realpath(dir, out) == NULL)
		return -1;
	dl = strlen(out);
	if (dl + 1 + strlen(base) >= PATH_MAX)
		return -1;
	snprintf(out + dl, PATH_MAX - dl, "%s%s", out[dl - 1] == '/' ? "" : "/", base);
	return 0;
}

int
gp_path_within(const char *path, const char *root)
{
	char rp[PATH_MAX], rr[PATH_MAX];
	size_t n;

	if (root == NULL || root[0] == '\0' || resolve(path, rp) != 0 ||
	    realpath(root, rr) == NULL)
		return 0;
	n = strlen(rr);
	if (n == 1)
		return 1;  /* the root is "/" */
	return strncmp(rp, rr, n) == 0 && (rp[n] == '/' || rp[n] == '\0');
}

/* Is the resolved rp below the resolved root rr, and does no name below rr hide? */
static enum gp_world
below(const char *rp, const char *root)
{
	char rr[PATH_MAX];
	size_t n;

	if (root == NULL || root[0] == '\0' || realpath(root, rr) == NULL)
		return GP_WORLD_OUTSIDE;
	n = strlen(rr);
	if (n == 1)
		n = 0;  /* the root is "/" */
	else if (strncmp(rp, rr, n) != 0 || (rp[n] != '/' && rp[n] != '\0'))
		return GP_WORLD_OUTSIDE;
	for (const char *c = rp + n; (c = strchr(c, '/')) != NULL; c++)
		if (c[1] == '.')
			return GP_WORLD_HIDDEN;
	return GP_WORLD_OK;
}

static int
ends_in(const char *name, const char *exts)
{
	size_t nl = strlen(name);

	if (exts == NULL)
		return 1;
	for (const char *e = exts; *e != '\0';) {
		const char *bar = strchr(e, '|');
		size_t el = bar != NULL ? (size_t)(bar - e) : strlen(e);

		if (nl > el && memcmp(name + nl - el, e, el) == 0)
			return 1;
		e += el + (bar != NULL);
	}
	return 0;
}

enum gp_world
gp_trace_file(const char *path, const char *root, const char *datadir, const char *exts)
{
	char rp[PATH_MAX];
	enum gp_world w;

	if (resolve(path, rp) != 0)
		return GP_WORLD_OUTSIDE;
	w = below(rp, root);
	/* the data directory is ours: only the kind is checked there */
	if (w != GP_WORLD_OK && datadir != NULL && gp_path_within(rp, datadir))
		w = GP_WORLD_OK;
	if (w == GP_WORLD_OK && !ends_in(rp, exts))
		w = GP_WORLD_KIND;
	return w;
}

const char *
gp_world_why(enum gp_world w)
{
	switch (w) {
	case GP_WORLD_OK: return "is in the trace's world";
	case GP_WORLD_OUTSIDE: return "is outside the trace's directory and the data directory "
	    "(a trace may name files only there)";
	case GP_WORLD_HIDDEN: return "is a hidden file or lies in a hidden folder (a name "
	    "starting with '.'), which a trace may not name";
	default: return "is not of the kind this key takes";
	}
}
