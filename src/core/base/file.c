/* SPDX-License-Identifier: MIT */
/* file.c - opening and reading the files the readers take from users and traces (file.h).
 * O_NONBLOCK on open is what keeps a FIFO from hanging us before fstat can refuse it; the
 * size is checked before a byte is read, so /dev/zero or a sparse 4 GiB file costs nothing. */
#include "core/base/file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

const char *
gp_file_kind(unsigned mode)
{
	switch (mode & S_IFMT) {
	case S_IFREG: return "a regular file";
	case S_IFDIR: return "a directory";
	case S_IFCHR: return "a character device";
	case S_IFBLK: return "a block device";
	case S_IFIFO: return "a FIFO (named pipe)";
	case S_IFSOCK: return "a socket";
	case S_IFLNK: return "a symbolic link";
	default: return "not a regular file";
	}
}

int
gp_file_open_stat(const char *path, int *fd, struct stat *st, struct gp_error *err)
{
	/* missing, unreadable: bad input (exit 2), as the rest of the readers have it */
	if ((*fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)) < 0)
		return gp_error_set(err, GP_EINPUT, path, 0, 0, "%s", strerror(errno));
	if (fstat(*fd, st) != 0) {
		int e = errno;

		close(*fd);
		*fd = -1;
		return gp_error_set(err, GP_EIO, path, 0, 0, "cannot stat: %s", strerror(e));
	}
	if (!S_ISREG(st->st_mode)) {
		close(*fd);
		*fd = -1;
		return gp_error_set(err, GP_EINVAL, path, 0, 0, "is %s, not a regular file",
		    gp_file_kind((unsigned)st->st_mode));
	}
	return GP_OK;
}

static int
too_big(const char *path, const struct stat *st, size_t max, struct gp_error *err)
{
	if (st->st_size >= 0 && (unsigned long long)st->st_size <= max)
		return GP_OK;
	return gp_error_set(err, GP_ELIMIT, path, 0, 0, "is %lld bytes, larger than %zu "
	    "bytes (the limit for this kind of file)", (long long)st->st_size, max);
}

int
gp_file_open(const char *path, size_t max, int *fd, size_t *size, struct gp_error *err)
{
	struct stat st;
	int rc;

	*size = 0;
	if ((rc = gp_file_open_stat(path, fd, &st, err)) != GP_OK)
		return rc;
	if ((rc = too_big(path, &st, max, err)) != GP_OK) {
		close(*fd);
		*fd = -1;
		return rc;
	}
	*size = (size_t)st.st_size;
	return GP_OK;
}

int
gp_file_read_fd(int fd, const char *path, const struct stat *st, size_t max, char **text,
    size_t *len, struct gp_error *err)
{
	size_t have = 0, size;
	int rc;

	*text = NULL;
	*len = 0;
	if ((rc = too_big(path, st, max, err)) != GP_OK)
		return rc;
	size = (size_t)st->st_size;
	if ((*text = malloc(size + 1)) == NULL)
		return gp_error_set(err, GP_ENOMEM, path, 0, 0, "out of memory");
	while (have < size) {
		ssize_t got = read(fd, *text + have, size - have);

		if (got < 0 && errno == EINTR)
			continue;
		if (got < 0) {
			int e = errno;

			free(*text);
			*text = NULL;
			return gp_error_set(err, GP_EIO, path, 0, 0, "cannot read: %s",
			    strerror(e));
		}
		if (got == 0)
			break;  /* the file shrank while we read: take what is there */
		have += (size_t)got;
	}
	(*text)[have] = '\0';
	*len = have;
	return GP_OK;
}

int
gp_file_read(const char *path, size_t max, char **text, size_t *len, struct gp_error *err)
{
	struct stat st;
	int fd, rc;

	*text = NULL;
	*len = 0;
	if ((rc = gp_file_open_stat(path, &fd, &st, err)) != GP_OK)
		return rc;
	rc = gp_file_read_fd(fd, path, &st, max, text, len, err);
	close(fd);
	return rc;
}

int
gp_write_all(int fd, const void *p, size_t n, size_t *done)
{
	const char *c = p;
	size_t sent = 0;
	int rc = 0;

	while (sent < n) {
		ssize_t w = write(fd, c + sent, n - sent);

		if (w < 0 && errno == EINTR)
			continue;
		if (w <= 0) {
			if (w == 0)
				errno = ENOSPC;
			rc = -1;
			break;
		}
		sent += (size_t)w;
	}
	if (done != NULL)
		*done = sent;
	return rc;
}
