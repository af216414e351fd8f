/* SPDX-License-Identifier: MIT */
/* factory.h - the one place a source spec given to --source is read and opened: p5,
 * virtual, trace:FILE, vmc[:[HOST:]PORT] and gamepad[:DEVICE].  A new device is a file in src/input and a
 * line in each of source_parse and source_open. */
#ifndef GP_FACTORY_H
#define GP_FACTORY_H

#include "core/format/config.h"
#include "core/base/err.h"
#include "input/source.h"

enum source_kind { SOURCE_P5, SOURCE_VIRTUAL, SOURCE_TRACE, SOURCE_VMC, SOURCE_GAMEPAD };

/* The kinds for messages and --help. */
extern const char source_kinds[];

/* spec -> its kind and its argument (the FILE of trace:FILE, the [HOST:]PORT of vmc, the
 * DEVICE of gamepad, "" for none).  GP_EINVAL, with a message naming the kinds, for anything else. */
int source_parse(const char *spec, int *kind, const char **arg, struct gp_error *err);

/* Open src on spec with the configuration in use.  A trace plays at speed (<= 0: all at
 * the first poll), and from its start again when loop is set.  The virtual glove is the
 * terminal's (its keys), so it is not opened here: GP_EINVAL. */
int source_open(struct glove_source *src, const char *spec, const struct gp_config *cfg,
    double speed, int loop, struct gp_error *err);

#endif
