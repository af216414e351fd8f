/* file.h - reading a whole input file (a configuration, a motion table, a BVH clip) into
 * memory safely: regular files only, never blocking on a FIFO, bounded in size. */
#ifndef GP_FILE_H
#define GP_FILE_H

#include <stddef.h>

#include "core/err.h"

/* Read path into a malloc'd, NUL-terminated buffer (*text, *len bytes before the NUL).
 * The file is opened without blocking and checked with fstat before anything is read: a
 * directory, a device (/dev/zero, /dev/null), a FIFO or a socket is refused with a message
 * saying which (GP_EINVAL), and so is a file over max bytes (GP_ELIMIT).  A file that
 * cannot be opened or read is GP_EIO with strerror; *err names path, without a line. */
int gp_file_read(const char *path, size_t max, char **text, size_t *len,
    struct gp_error *err);

/* gp_file_read in two steps, for a caller that needs the file's identity (st_dev,
 * st_ino) or size before it reads: open without blocking and fstat, refusing what is not
 * a regular file (*fd then -1); then read the open file (which the caller closes) as
 * gp_file_read does.  The same codes and messages. */
struct stat;
int gp_file_open(const char *path, int *fd, struct stat *st, struct gp_error *err);
int gp_file_read_fd(int fd, const char *path, const struct stat *st, size_t max,
    char **text, size_t *len, struct gp_error *err);

/* What a file of this st_mode is, for messages: "a directory", "a character device", ... */
const char *gp_file_kind(unsigned mode);

#endif
