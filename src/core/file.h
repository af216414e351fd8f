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

/* What a file of this st_mode is, for messages: "a directory", "a character device", ... */
const char *gp_file_kind(unsigned mode);

#endif
