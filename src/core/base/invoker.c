/* SPDX-License-Identifier: MIT */
/* invoker.c - the user behind sudo (invoker.h): who it is, and acting as that user for
 * the file system while the rest of the process stays root. */
#define _GNU_SOURCE  /* setgroups(), getgroups() */
#include "core/base/invoker.h"

#include <errno.h>
#include <grp.h>
#include <limits.h>
#include <pwd.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/base/paths.h"


/* A decimal id of 1 to 10 digits with no sign, blank or trailer. */
static int
parse_id(const char *s, unsigned long *out)
{
	unsigned long v = 0;
	size_t n = 0;

	if (s == NULL)
		return -1;
	for (; s[n] != '\0'; n++) {
		if (s[n] < '0' || s[n] > '9' || n >= 10)
			return -1;
		v = v * 10 + (unsigned long)(s[n] - '0');
	}
	if (n == 0 || v > (unsigned long)(uid_t)-1 - 1)
		return -1;
	*out = v;
	return 0;
}

int
gp_invoker_from(uid_t ruid, const char *sudo_uid, const char *sudo_gid,
    const char *sudo_user, const char *pw_name, const char *pw_dir, struct gp_invoker *iv)
{
	unsigned long uid, gid;
	size_t len;

	if (ruid != 0 || sudo_user == NULL || parse_id(sudo_uid, &uid) != 0 ||
	    parse_id(sudo_gid, &gid) != 0 || uid == 0 || pw_name == NULL || pw_dir == NULL ||
	    strcmp(pw_name, sudo_user) != 0 || pw_dir[0] != '/')
		return 0;
	len = strlen(pw_dir);
	while (len > 1 && pw_dir[len - 1] == '/')
		len--;
	if (len >= sizeof(iv->home))
		return 0;
	memcpy(iv->home, pw_dir, len);
	iv->home[len] = '\0';
	iv->uid = (uid_t)uid;
	iv->gid = (gid_t)gid;
	return 1;
}

int
gp_invoker(struct gp_invoker *iv)
{
	const char *su = gp_env_path("SUDO_UID");
	struct passwd *pw;
	unsigned long uid;

	if (getuid() != 0 || parse_id(su, &uid) != 0)
		return 0;
	pw = getpwuid((uid_t)uid);
	return gp_invoker_from(getuid(), su, gp_env_path("SUDO_GID"), gp_env_path("SUDO_USER"),
	    pw != NULL ? pw->pw_name : NULL, pw != NULL ? pw->pw_dir : NULL, iv);
}

int
gp_as_user(const struct gp_invoker *iv, struct gp_creds *c)
{
	int e;

	memset(c, 0, sizeof(*c));
	c->egid = getegid();
	if ((c->ngroups = getgroups((int)(sizeof(c->groups) / sizeof(c->groups[0])),
	    c->groups)) < 0)
		return -1;
	/* groups and gid first: once the effective uid is the user's, they cannot change */
	if (setgroups(1, &iv->gid) != 0)
		return -1;
	if (setegid(iv->gid) != 0) {
		e = errno;
		(void)setgroups((size_t)c->ngroups, c->groups);
		errno = e;
		return -1;
	}
	if (seteuid(iv->uid) != 0) {
		e = errno;
		(void)setegid(c->egid);
		(void)setgroups((size_t)c->ngroups, c->groups);
		errno = e;
		return -1;
	}
	c->active = 1;
	return 0;
}

void
gp_as_root(struct gp_creds *c)
{
	int e = errno;

	if (!c->active)
		return;
	/* the real and saved uid are 0, so these cannot fail; if they did, the process
	 * would stay the user, which is the safe side */
	(void)seteuid(0);
	(void)setegid(c->egid);
	(void)setgroups((size_t)c->ngroups, c->groups);
	c->active = 0;
	errno = e;
}

int
gp_invoker_owns(const char *path, struct gp_invoker *iv)
{
	char dir[PATH_MAX];
	size_t hl;
	struct stat st;

	if (!gp_invoker(iv))
		return 0;
	hl = strlen(iv->home);
	/* by name, not by realpath as root: a link the user planted in the home counts as
	 * the home, so following it is the user's business, checked as the user */
	if (path[0] == '/' && strncmp(path, iv->home, hl) == 0 && (path[hl] == '/' ||
	    path[hl] == '\0' || hl == 1))
		return 1;
	/* elsewhere, the nearest thing on the way that exists: the user's means the user's */
	if (strlen(path) >= sizeof(dir))
		return 1;  /* too long to judge: the less privileged side */
	memcpy(dir, path, strlen(path) + 1);
	for (;;) {
		char *slash;

		if (lstat(dir[0] != '\0' ? dir : ".", &st) == 0)
			return st.st_uid == iv->uid;
		if (dir[0] == '\0')
			return 1;  /* not even "." exists: the less privileged side */
		if ((slash = strrchr(dir, '/')) == NULL)
			dir[0] = '\0';
		else if (slash == dir)
			slash[1] = '\0';
		else
			*slash = '\0';
	}
}
