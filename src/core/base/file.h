/* SPDX-License-Identifier: MIT */
/* file.h - the one way the program opens a file it reads (a configuration, a motion table,
 * a BVH clip, a joint map, a trace): regular files only, never blocking on a FIFO or a
 * device, bounded in size; and the one loop that writes a buffer whole to a descriptor. */
#ifndef GP_FILE_H
#define GP_FILE_H

#include <stddef.h>

#include "core/base/err.h"

/* Open path for reading without blocking (O_NONBLOCK | O_CLOEXEC | O_NOCTTY) and check it
 * with fstat before anything is read: a directory, a device
 * (/dev/zero, /dev/null), a FIFO or a socket is refused with a message saying which
 * (GP_EINVAL), and so is a file over max bytes (GP_ELIMIT, the message naming the limit).
 * A file that cannot be opened is GP_EINPUT with strerror.  On success *fd is open for
 * reading and *size is the file's size; *err names path, without a line, on failure. */
int gp_file_open(const char *path, size_t max, int *fd, size_t *size,
    struct gp_error *err);

/* Read path through gp_file_open into a malloc'd, NUL-terminated buffer (*text, *len bytes
 * before the NUL).  A file that cannot be read is GP_EIO with strerror. */
int gp_file_read(const char *path, size_t max, char **text, size_t *len,
    struct gp_error *err);

/* gp_file_read in two steps, for a caller that needs the file's identity (st_dev,
 * st_ino) or size before it reads: open without blocking and fstat, refusing what is not
 * a regular file (*fd then -1); then read the open file (which the caller closes) as
 * gp_file_read does.  The same codes and messages. */
struct stat;
int gp_file_open_stat(const char *path, int *fd, struct stat *st, struct gp_error *err);
int gp_file_read_fd(int fd, const char *path, const struct stat *st, size_t max,
    char **text, size_t *len, struct gp_error *err);

/* What a file of this st_mode is, for messages: "a directory", "a character device", ... */
const char *gp_file_kind(unsigned mode);

/* Write n bytes from p to fd, again after a short write or EINTR.  Returns 0, or -1 with
 * errno set (ENOSPC for a write that wrote nothing); *done, when not NULL, is the number
 * of bytes written either way. */
int gp_write_all(int fd, const void *p, size_t n, size_t *done);

#endif
