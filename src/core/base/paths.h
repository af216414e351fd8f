/* SPDX-License-Identifier: MIT */
/* paths.h - where glovepup's data files (the character, key postures, clips and the motion
 * table, docs/design.md §5) are found at run time: installed, or in the source tree. */
#ifndef GP_PATHS_H
#define GP_PATHS_H

#include <stddef.h>

/* The file whose presence marks a data directory. */
#define GP_DATA_MARK "character.bvh"

/* The data directory, in this order:
 *   1. $GLOVEPUP_DATADIR when set and not empty (taken as given);
 *   2. a source tree: DIR/data for DIR the running executable's directory (from
 *      /proc/self/exe), its parent or its grandparent, when DIR/data/character.bvh
 *      exists, so ./glovepup, build/rel/glovepup and build/rel/tools/x all work;
 *   3. the compiled-in GLOVEPUP_DATADIR ($(DATADIR)/glovepup).
 * Writes the directory (no trailing '/') into buf.  Returns 0; GP_ENOENT when only the
 * compiled-in directory is left and it holds no character.bvh (buf still names it, for
 * the caller's message); GP_ELIMIT when the path does not fit in n bytes. */
int gp_datadir(char *buf, size_t n);

/* The same search with its inputs given: env (NULL or "" = unset), exe (the executable's
 * path, or NULL) and builtin; buf must not overlap them.  gp_datadir is this with
 * gp_env_path, readlink and the macro. */
int gp_datadir_search(const char *env, const char *exe, const char *builtin, char *buf,
    size_t n);

/* rel resolved against the data directory ("motions/walk.bvh" -> ".../motions/walk.bvh");
 * an absolute rel is copied unchanged.  Returns as gp_datadir. */
int gp_data_path(const char *rel, char *buf, size_t n);

/* rel resolved against dir: rel itself when it is absolute or dir is "" or "."; else dir
 * and rel with one '/' between them.  Returns 0, or GP_ELIMIT when it does not fit in n
 * bytes (buf then holds as much as fits). */
int gp_join_path(const char *dir, const char *rel, char *buf, size_t n);

/* 1 when path, with symbolic links and ".." resolved, is root or lies below it (root
 * resolved the same way), else 0: a path that cannot be resolved is not inside.  A path
 * that does not exist is judged by its directory.  This is the rule that keeps a trace's
 * @config files in the trace's own directory and the data directory (glovepup-trace(5)). */
int gp_path_within(const char *path, const char *root);

/* What gp_trace_file() finds about a file a trace names. */
enum gp_world {
	GP_WORLD_OK = 0,
	GP_WORLD_OUTSIDE,  /* not below the trace's directory (nor in the data directory) */
	GP_WORLD_HIDDEN,   /* below it, but through a name starting with '.' */
	GP_WORLD_KIND      /* its name does not end in one of the kind's extensions */
};

/* A trace's world is its directory without its hidden files and folders: path, with links
 * and ".." resolved, must lie below root with no component from root on that starts with
 * '.', and its resolved name must end in one of exts (a '|'-separated list such as
 * ".conf|.motions"; NULL = any).  A file in datadir (when not NULL) is in the world as
 * well, the kind still checked.  A missing file is judged by its directory and its name, so
 * it gets the reader's own "No such file". */
enum gp_world gp_trace_file(const char *path, const char *root, const char *datadir,
    const char *exts);

/* The words for a refusal: "is outside the trace's directory and the data directory", ... */
const char *gp_world_why(enum gp_world w);

/* The environment variable name when it names a file, a directory or a program: its
 * value, or NULL when unset or when the process runs set-user-ID or set-group-ID (the
 * kernel's AT_SECURE: real and effective ids differ), whose caller must not choose
 * what glovepup reads.  secure_getenv(3); every such variable is read through this. */
const char *gp_env_path(const char *name);

#endif
