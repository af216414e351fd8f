/* SPDX-License-Identifier: MIT */
/* editdist.h - the one edit distance behind every "did you mean": commands, options,
 * configuration keys and words, joint names. */
#ifndef GP_EDITDIST_H
#define GP_EDITDIST_H

/* Strings longer than this count as far apart (names and keys are short). */
#define GP_EDIT_MAX 96

/* Edits from a to b, case-insensitive (ASCII): insert, delete, change, or swap two
 * neighbours (optimal string alignment, so "wiast" is one edit from "waist");
 * GP_EDIT_MAX when either is longer than GP_EDIT_MAX. */
int gp_edit_distance(const char *a, const char *b);

#endif
