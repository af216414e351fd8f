/* SPDX-License-Identifier: MIT */
/* invoker.h - the user sudo(8) runs glovepup for.  Under `sudo glovepup calibrate` the
 * real user is root, HOME is root's (Debian's env_reset) or the user's (sudo -E), and
 * SUDO_UID, SUDO_GID and SUDO_USER name the user who typed it.  The configuration that
 * glovepup reads by default and that calibration saves is that user's, and whatever is
 * written into it is written as that user (glovepup(1) ENVIRONMENT). */
#ifndef GP_INVOKER_H
#define GP_INVOKER_H

#include <stddef.h>
#include <sys/types.h>

#define GP_INVOKER_HOME_MAX 4096

struct gp_invoker {
	uid_t uid;
	gid_t gid;
	char home[GP_INVOKER_HOME_MAX];  /* the passwd entry's home, absolute */
};

/* 1 and *iv filled when the real uid is 0 and SUDO_UID, SUDO_GID and SUDO_USER are set,
 * SUDO_UID is not 0, and the passwd entry of SUDO_UID has the name SUDO_USER and an
 * absolute home; else 0 (plain root, an ordinary user, or variables that do not agree:
 * then nothing changes).  Only root can set these variables for itself, and all they do
 * is make glovepup act with less privilege, so they are trusted as they are. */
int gp_invoker(struct gp_invoker *iv);

/* The same decision from given inputs, for tests: ruid, the three variables (NULL when
 * unset) and the passwd entry's name and home for SUDO_UID (NULL when there is none). */
int gp_invoker_from(uid_t ruid, const char *sudo_uid, const char *sudo_gid,
    const char *sudo_user, const char *pw_name, const char *pw_dir, struct gp_invoker *iv);

/* Saved credentials for gp_as_user / gp_as_root. */
struct gp_creds {
	int active;
	gid_t egid;
	int ngroups;
	gid_t groups[64];
};

/* Become iv's user for the file system (effective uid and gid, supplementary groups
 * reduced to its gid) while the real uid stays root, so files and directories created
 * now belong to the user, and the kernel checks the user's permissions, not root's: a
 * link or a directory the user planted cannot make root write where the user could
 * not.  0 on success (saved into *c), -1 with errno when a call fails (nothing changed).
 * gp_as_root undoes it; it is a no-op when *c is not active. */
int gp_as_user(const struct gp_invoker *iv, struct gp_creds *c);
void gp_as_root(struct gp_creds *c);

/* 1 when a write to path is done as the invoking user: under sudo (gp_invoker), path
 * names a place in the user's home by name (links not followed: one the user planted is
 * the user's to follow), or the nearest existing file or directory on its way (lstat,
 * path itself first) belongs to the user.  0 when not under sudo, or for a place that
 * is not the user's, which root writes as root. */
int gp_invoker_owns(const char *path, struct gp_invoker *iv);

#endif
