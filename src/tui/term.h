/* SPDX-License-Identifier: MIT */
/* term.h - the real terminal behind curses: curses draws into a memory file, and each
 * frame's bytes reach the terminal with one write(2); the terminal modes curses would
 * set on its output are set (and restored) here on the real terminal. */
#ifndef GP_TUI_TERM_H
#define GP_TUI_TERM_H

#include <stddef.h>
#include <stdio.h>
#include <termios.h>

#define TERM_CHUNK (256 * 1024)  /* one write(2) carries up to this many bytes */

struct tui_term {
	FILE *out;            /* what curses writes to (newterm's output): a memory file */
	int fd;               /* its descriptor */
	int tty_in, tty_out;  /* the real terminal: standard input and output */
	struct termios saved_in, saved_out;
	int have_in, have_out, program; /* saved modes valid; program modes in force */
	char *buf;            /* TERM_CHUNK bytes, allocated once at open */
	long writes;          /* write(2) calls to the terminal */
	int failed;           /* errno of a failed terminal write, or 0 */
};

/* Save the real terminal's modes and make the memory file; 0, or -1 with errno set. */
int term_open(struct tui_term *t);

/* The modes curses keeps while the screen is up (cbreak, no echo, no CR/NL mapping),
 * set on the real terminal; term_shell_mode puts back the modes saved at open. */
void term_program_mode(struct tui_term *t);
void term_shell_mode(struct tui_term *t);

/* Send what curses wrote since the last flush: nothing when it wrote nothing, otherwise
 * one write(2) per TERM_CHUNK bytes (a frame is far smaller).  Returns bytes sent. */
size_t term_flush(struct tui_term *t);

/* The real terminal's size; 0, or -1 when it cannot be asked. */
int term_size(const struct tui_term *t, int *rows, int *cols);

/* Flush, restore the modes and free everything (safe on a partly opened term). */
void term_close(struct tui_term *t);

#endif
