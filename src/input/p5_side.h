/* SPDX-License-Identifier: MIT */
/* p5_side.h - remembering which P5 glove is which: the USB port path of a glove whose side
 * was learned (A = left, B = right) saved as p5.left.path / p5.right.path. */
#ifndef GP_P5_SIDE_H
#define GP_P5_SIDE_H

#include "core/base/err.h"

/* Save usb_path as the path of side (GLOVE_L or GLOVE_R) in the configuration file
 * config_path (NULL: the XDG file of config_save_path()), with config_save_keys(): atomic,
 * comments and other keys kept, the file and its directory created when missing.  When
 * the other side's key names the same path (the glove moved to the other hand) it is
 * cleared, so one port never names both sides.  Nothing is written when the file already
 * says so.  An existing file that does not load is left alone and its error returned.
 * Meant for the P5 source's on_side callback (which cannot return an error: report *err
 * from there).  Returns 0 or a gp_code. */
int p5_remember_side(const char *config_path, int side, const char *usb_path,
    struct gp_error *err);

/* The same as a ready on_side callback: set opt.on_side = p5_remember_on_side and
 * opt.on_side_ctx = &r, with r.config_path set (NULL: the XDG file) and the rest zero.
 * Each learned side is saved at once; the first failure stays in rc/err (a status line
 * can show it) and later sides are still tried. */
struct p5_remember {
	const char *config_path;
	int saved;              /* sides saved (or already in the file) */
	int rc;                 /* 0, or the code of the first failure */
	struct gp_error err;    /* that failure */
};
void p5_remember_on_side(void *ctx, int side, const char *usb_path);

#endif
