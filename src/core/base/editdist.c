/* SPDX-License-Identifier: MIT */
/* editdist.c - optimal string alignment distance (Damerau's swaps of neighbours on top
 * of Levenshtein's edits), the one all suggestions use so that they agree. */
#include <string.h>

#include "core/base/ascii.h"
#include "core/base/editdist.h"

/* Three rows suffice: a swap looks two rows back. */
int
gp_edit_distance(const char *a, const char *b)
{
	int row[3][GP_EDIT_MAX + 1];
	int la = (int)strlen(a), lb = (int)strlen(b);

	if (la > GP_EDIT_MAX || lb > GP_EDIT_MAX)
		return GP_EDIT_MAX;
	for (int j = 0; j <= lb; j++)
		row[0][j] = j;
	for (int i = 1; i <= la; i++) {
		int *cur = row[i % 3], *prev = row[(i - 1) % 3], *pp = row[(i + 1) % 3];

		cur[0] = i;
		for (int j = 1; j <= lb; j++) {
			int d = prev[j - 1] + (gp_lower(a[i - 1]) != gp_lower(b[j - 1]));

			if (prev[j] + 1 < d)
				d = prev[j] + 1;
			if (cur[j - 1] + 1 < d)
				d = cur[j - 1] + 1;
			if (i > 1 && j > 1 && gp_lower(a[i - 1]) == gp_lower(b[j - 2]) &&
			    gp_lower(a[i - 2]) == gp_lower(b[j - 1]) && pp[j - 2] + 1 < d)
				d = pp[j - 2] + 1;
			cur[j] = d;
		}
	}
	return row[la % 3][lb];
}
