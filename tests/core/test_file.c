/* SPDX-License-Identifier: MIT */
/* test_file.c - whole-file reads (src/core/base/file.c), whole-buffer writes (gp_write_all) and the escaping of quoted input
 * (gp_escape in src/core/base/err.c): what keeps hostile files from hanging the reader or
 * driving the terminal. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cmocka.h>

#include "core/base/err.h"
#include "core/base/file.h"

static void
test_escape(void **state)
{
	char out[128];
	static const char in[] = "a\033[2Jb\007c\nd\te\r\x7f \xc3\xa9 \xff\xfe \xe2\x82";

	(void)state;
	gp_escape(out, sizeof(out), in, sizeof(in) - 1, sizeof(in));
	/* valid UTF-8 (e acute) kept; each invalid byte, a cut sequence included, is '?' */
	assert_string_equal(out, "a\\x1b[2Jb\\x07c\\nd\\te\\r\\x7f \xc3\xa9 ?? ??");
	gp_escape(out, sizeof(out), "abcdefgh", 8, 3);
	assert_string_equal(out, "abc...");
	gp_escape(out, sizeof(out), "abc", 3, 3);
	assert_string_equal(out, "abc");
	/* a small buffer cuts between escapes, never inside one */
	gp_escape(out, 9, "\033\033\033\033", 4, 4);
	assert_string_equal(out, "\\x1b...");
	gp_escape(out, 1, "abc", 3, 3);
	assert_string_equal(out, "");
}

/* The formatted error escapes the file name and the message alike. */
static void
test_error_format(void **state)
{
	struct gp_error e;
	char out[256];

	(void)state;
	gp_error_set(&e, GP_EPARSE, "a\nb\033.conf", 3, 0, "unknown section '[x\033]'");
	gp_error_format(&e, out, sizeof(out));
	assert_string_equal(out, "a\\nb\\x1b.conf:3: unknown section '[x\\x1b]'");
}

static void
test_read(void **state)
{
	char dir[256], path[300], *text;
	size_t len;
	struct gp_error e;
	FILE *f;

	(void)state;
	snprintf(dir, sizeof(dir), "%s/gp-file-XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") :
	    "/tmp");
	assert_non_null(mkdtemp(dir));
	snprintf(path, sizeof(path), "%s/a.txt", dir);
	assert_non_null(f = fopen(path, "w"));
	fputs("hello\n", f);
	fclose(f);
	assert_int_equal(gp_file_read(path, 100, &text, &len, &e), GP_OK);
	assert_int_equal(len, 6);
	assert_string_equal(text, "hello\n");
	free(text);
	/* over the limit: refused before reading */
	assert_int_equal(gp_file_read(path, 5, &text, &len, &e), GP_ELIMIT);
	assert_null(text);
	assert_non_null(strstr(e.msg, "larger than 5 bytes"));
	/* devices, directories and FIFOs are refused at once (a FIFO would block a read) */
	assert_int_equal(gp_file_read("/dev/zero", 100, &text, &len, &e), GP_EINVAL);
	assert_string_equal(e.msg, "is a character device, not a regular file");
	assert_int_equal(gp_file_read(dir, 100, &text, &len, &e), GP_EINVAL);
	assert_string_equal(e.msg, "is a directory, not a regular file");
	snprintf(path, sizeof(path), "%s/fifo", dir);
	assert_int_equal(mkfifo(path, 0600), 0);
	assert_int_equal(gp_file_read(path, 100, &text, &len, &e), GP_EINVAL);
	assert_string_equal(e.msg, "is a FIFO (named pipe), not a regular file");
	unlink(path);
	snprintf(path, sizeof(path), "%s/missing", dir);
	assert_int_equal(gp_file_read(path, 100, &text, &len, &e), GP_EINPUT);
	assert_string_equal(e.file, path);
	assert_string_equal(e.msg, "No such file or directory");
	snprintf(path, sizeof(path), "%s/a.txt", dir);
	unlink(path);
	rmdir(dir);
}

/* gp_file_open checks before reading: a sparse 4 GiB file costs one fstat (issue 29). */
static void
test_open_bounded(void **state)
{
	char dir[256], path[300];
	struct gp_error e;
	size_t size;
	int fd;

	(void)state;
	snprintf(dir, sizeof(dir), "%s/gp-file-XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") :
	    "/tmp");
	assert_non_null(mkdtemp(dir));
	snprintf(path, sizeof(path), "%s/big.map", dir);
	fd = open(path, O_WRONLY | O_CREAT, 0600);
	assert_true(fd >= 0);
	if (ftruncate(fd, (off_t)4 << 30) != 0) {
		close(fd);
		unlink(path);
		rmdir(dir);
		skip();
	}
	close(fd);
	assert_int_equal(gp_file_open(path, 1 << 20, &fd, &size, &e), GP_ELIMIT);
	assert_int_equal(fd, -1);
	assert_non_null(strstr(e.msg, "is 4294967296 bytes, larger than 1048576 bytes"));
	assert_int_equal(gp_file_open(path, (size_t)8 << 30, &fd, &size, &e), GP_OK);
	assert_true(fd >= 0);
	assert_true(size == (size_t)4 << 30);
	close(fd);
	unlink(path);
	/* a FIFO with no writer: refused, not waited on (open is O_NONBLOCK) */
	snprintf(path, sizeof(path), "%s/f.trace", dir);
	assert_int_equal(mkfifo(path, 0600), 0);
	assert_int_equal(gp_file_open(path, 100, &fd, &size, &e), GP_EINVAL);
	assert_string_equal(e.msg, "is a FIFO (named pipe), not a regular file");
	unlink(path);
	rmdir(dir);
}

/* Quoting a file the user named stops at its first byte that is not printable. */
static void
test_quote_cut(void **state)
{
	char out[16];
	struct gp_error e;

	(void)state;
	assert_string_equal(gp_quote_cut(out, sizeof(out), "bad line\001here", 60), "bad line");
	assert_string_equal(gp_quote_cut(out, sizeof(out), "caf\xc3\xa9 ok\xff", 60),
	    "caf\xc3\xa9 ok");
	assert_string_equal(gp_quote_cut(out, sizeof(out), "\xef\xbb\xbfHips", 60), "");
	assert_string_equal(gp_quote_cut(out, sizeof(out), "0123456789abcdefghij", 60),
	    "0123456789abcde");
	assert_string_equal(gp_quote_cut(out, sizeof(out), "abcdef", 3), "abc");
	/* no_quote counts only as GP_NO_QUOTE, and gp_error_clear keeps it */
	memset(&e, 0x01, sizeof(e));
	assert_false(gp_error_no_quote(&e));
	e.no_quote = GP_NO_QUOTE;
	gp_error_clear(&e);
	assert_true(gp_error_no_quote(&e));
	assert_int_equal(e.code, GP_OK);
	gp_error_set(&e, GP_EPARSE, "f", 1, 0, "x");
	assert_true(gp_error_no_quote(&e));
	e.no_quote = 1;
	gp_error_clear(&e);
	assert_false(gp_error_no_quote(&e));
}

/* gp_write_all: a buffer larger than a pipe holds arrives whole while a reader drains
 * it; a full device fails with ENOSPC and counts what went out. */
static void
test_write_all(void **state)
{
	static char big[200000], back[sizeof(big)];
	size_t done = 1, got = 0;
	int p[2], fd;
	pid_t pid;

	(void)state;
	for (size_t i = 0; i < sizeof(big); i++)
		big[i] = (char)(i * 7 + 3);
	assert_int_equal(pipe(p), 0);
	pid = fork();
	assert_true(pid >= 0);
	if (pid == 0) {
		close(p[0]);
		_exit(gp_write_all(p[1], big, sizeof(big), &done) == 0 && done == sizeof(big) ?
		    0 : 1);
	}
	close(p[1]);
	for (ssize_t r; (r = read(p[0], back + got, sizeof(back) - got)) > 0;)
		got += (size_t)r;
	close(p[0]);
	{
		int st = -1;

		assert_int_equal(waitpid(pid, &st, 0), pid);
		assert_true(WIFEXITED(st) && WEXITSTATUS(st) == 0);
	}
	assert_int_equal(got, sizeof(big));
	assert_memory_equal(back, big, sizeof(big));
	if ((fd = open("/dev/full", O_WRONLY)) < 0) {
		print_message("SKIP: no /dev/full\n");
		return;
	}
	errno = 0;
	assert_int_equal(gp_write_all(fd, big, 10, &done), -1);
	assert_int_equal(errno, ENOSPC);
	assert_int_equal(done, 0);
	close(fd);
	assert_int_equal(gp_write_all(-1, big, 10, NULL), -1);
	assert_int_equal(errno, EBADF);
}

int
main(void)
{
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_escape),
		cmocka_unit_test(test_error_format),
		cmocka_unit_test(test_read),
		cmocka_unit_test(test_open_bounded),
		cmocka_unit_test(test_quote_cut),
		cmocka_unit_test(test_write_all),
	};

	return cmocka_run_group_tests(tests, NULL, NULL);
}
