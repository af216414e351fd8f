/* SPDX-License-Identifier: MIT */
/* ascii.h - character tests that ignore the C locale, for the readers of names and keys
 * (BVH keywords, joint names, configuration keys, "did you mean"): a file reads the same
 * whatever LC_CTYPE says. */
#ifndef GP_ASCII_H
#define GP_ASCII_H

/* c in lower case when it is an ASCII capital, else c unchanged (bytes above 127 too). */
static inline int
gp_lower(int c)
{
	return c >= 'A' && c <= 'Z' ? c + ('a' - 'A') : c;
}

#endif
