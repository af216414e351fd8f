/* SPDX-License-Identifier: MIT */
/* term.c - the real terminal behind curses (see term.h): a memory file as curses' output,
 * forwarded once per frame, and the terminal modes set and restored by hand.
 *
 * Why: ncurses 6.4 flushes its output buffer many times in one doupdate() (a write per
 * few lines), so over SSH a frame left as several packets.  Its output here is a file
 * that never blocks and never fills, and a frame's bytes go out in one write(2).  Since
 * curses' output is no terminal, its own mode calls (cbreak, noecho) do nothing, and the
 * same modes are set here on standard input and output. */
#define _GNU_SOURCE
#include <errno.h>
#include <poll.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tui/term.h"

static FILE *
memory_file(void)
{
#ifdef MFD_CLOEXEC
	int fd = memfd_create("glovepup-screen", MFD_CLOEXEC);

	if (fd >= 0) {
		FILE *f = fdopen(fd, "w");

		if (f != NULL)
			return f;
		close(fd);
	}
#endif
	return tmpfile();  /* where memfd_create is missing: an unlinked file */
}

int
term_open(struct tui_term *t)
{
	memset(t, 0, sizeof *t);
	t->fd = -1;
	t->tty_in = STDIN_FILENO, t->tty_out = STDOUT_FILENO;
	t->have_in = tcgetattr(t->tty_in, &t->saved_in) == 0;
	t->have_out = tcgetattr(t->tty_out, &t->saved_out) == 0;
	if ((t->buf = malloc(TERM_CHUNK)) == NULL)
		return -1;
	if ((t->out = memory_file()) == NULL) {
		free(t->buf);
		t->buf = NULL;
		return -1;
	}
	t->fd = fileno(t->out);
	return 0;
}

/* What ncurses' newterm, cbreak(), noecho() and nonl() do to their terminal's modes:
 * characters at once with signals kept (Ctrl-C, Ctrl-Z), no echo, Return as CR, and
 * output newlines not turned into CR-LF (curses moves the cursor itself). */
static void
program_modes(struct termios *m)
{
	m->c_lflag &= (tcflag_t)~(ICANON | ECHO | ECHONL);
	m->c_lflag |= ISIG;
	m->c_iflag &= (tcflag_t)~(ICRNL | INLCR | IGNCR);
	m->c_oflag &= (tcflag_t)~ONLCR;
	m->c_cc[VMIN] = 1;
	m->c_cc[VTIME] = 0;
}

void
term_program_mode(struct tui_term *t)
{
	struct termios m;

	if (t->have_in) {
		m = t->saved_in;
		program_modes(&m);
		tcsetattr(t->tty_in, TCSADRAIN, &m);
	}
	if (t->have_out) {
		m = t->saved_out;
		program_modes(&m);
		tcsetattr(t->tty_out, TCSADRAIN, &m);
	}
	t->program = 1;
}

void
term_shell_mode(struct tui_term *t)
{
	/* output first: when both are one terminal, the input's copy is the last word */
	if (t->have_out)
		tcsetattr(t->tty_out, TCSADRAIN, &t->saved_out);
	if (t->have_in)
		tcsetattr(t->tty_in, TCSADRAIN, &t->saved_in);
	t->program = 0;
}

static void
send_all(struct tui_term *t, const char *p, size_t n)
{
	while (n > 0 && !t->failed) {
		ssize_t w = write(t->tty_out, p, n);

		if (w < 0 && errno == EINTR)
			continue;
		if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
			/* someone made the terminal non-blocking: wait until it drains */
			struct pollfd pf = { .fd = t->tty_out, .events = POLLOUT };

			if (poll(&pf, 1, 1000) >= 0)
				continue;
		}
		if (w <= 0) {
			/* the terminal is gone (SIGHUP follows) or broken: drop the frame */
			t->failed = w < 0 ? errno : EIO;
			return;
		}
		t->writes++;
		p += w, n -= (size_t)w;
	}
}

size_t
term_flush(struct tui_term *t)
{
	off_t end, at = 0;

	if (t->fd < 0)
		return 0;
	fflush(t->out);  /* in case curses ever wrote through the FILE's buffer */
	end = lseek(t->fd, 0, SEEK_CUR);
	if (end <= 0)
		return 0;  /* the common still frame: one lseek, nothing sent */
	while (at < end) {
		size_t want = (size_t)(end - at) < TERM_CHUNK ? (size_t)(end - at) : TERM_CHUNK;
		ssize_t r = pread(t->fd, t->buf, want, at);

		if (r < 0 && errno == EINTR)
			continue;
		if (r <= 0)
			break;
		send_all(t, t->buf, (size_t)r);
		at += r;
	}
	/* empty the file and write from its start again: it never grows */
	if (ftruncate(t->fd, 0) != 0) {
		/* a memory file always truncates; an unlinked file on a broken disk may not,
		 * and then the next frame simply overwrites from offset 0 */
	}
	lseek(t->fd, 0, SEEK_SET);
	return (size_t)at;
}

int
term_size(const struct tui_term *t, int *rows, int *cols)
{
	struct winsize ws;

	if (ioctl(t->tty_out, TIOCGWINSZ, &ws) != 0 || ws.ws_row == 0 || ws.ws_col == 0)
		return -1;
	*rows = ws.ws_row, *cols = ws.ws_col;
	return 0;
}

void
term_close(struct tui_term *t)
{
	term_flush(t);
	term_shell_mode(t);
	if (t->out != NULL)
		fclose(t->out);
	t->out = NULL;
	t->fd = -1;
	free(t->buf);
	t->buf = NULL;
}
