/* SPDX-License-Identifier: MIT */
/* p5_side.c - saving a learned glove side into the configuration (p5.left.path and
 * p5.right.path), so the next session knows the gloves by their USB ports. */
#include "input/p5_side.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "core/format/config.h"
#include "core/step/glove.h"

static const char *const side_key[2] = { "p5.left.path", "p5.right.path" };

/* The file as it stands: defaults when it does not exist yet. */
static int
current(struct gp_config *c, const char *path, struct gp_error *err)
{
	config_defaults(c);
	if (access(path, F_OK) != 0)
		return GP_OK;
	return config_load(c, path, err);
}

int
p5_remember_side(const char *config_path, int side, const char *usb_path,
    struct gp_error *err)
{
	const char *keys[2], *values[2];
	char path[CFG_PATH_MAX];
	struct gp_config *c;
	int n = 1, rc;

	gp_error_clear(err);
	if (side != GLOVE_L && side != GLOVE_R)
		return gp_error_set(err, GP_EINVAL, "", 0, 0, "no such glove side %d", side);
	if (usb_path == NULL || usb_path[0] == '\0' || strlen(usb_path) >= CFG_P5_PATH_MAX)
		return gp_error_set(err, GP_EINVAL, "", 0, 0, "a USB port path of 1 to %d "
		    "characters is needed", CFG_P5_PATH_MAX - 1);
	if ((rc = config_save_path(config_path, path, sizeof(path))) != GP_OK)
		return gp_error_set(err, rc, "", 0, 0, rc == GP_ELIMIT ? "configuration path "
		    "too long" : "no configuration file: neither XDG_CONFIG_HOME nor HOME is set");
	if ((c = malloc(sizeof(*c))) == NULL)
		return gp_error_set(err, GP_ENOMEM, path, 0, 0, "out of memory");
	if ((rc = current(c, path, err)) != GP_OK) {
		free(c);
		return rc;
	}
	keys[0] = side_key[side];
	values[0] = usb_path;
	if (strcmp(c->p5_path[1 - side], usb_path) == 0) {
		keys[1] = side_key[1 - side];
		values[1] = "";
		n = 2;
	}
	if (n == 1 && strcmp(c->p5_path[side], usb_path) == 0)
		rc = GP_OK;
	else
		rc = config_save_keys(path, keys, values, n, 0, err);
	free(c);
	return rc;
}

void
p5_remember_on_side(void *ctx, int side, const char *usb_path)
{
	struct p5_remember *r = ctx;
	struct gp_error e;
	int rc = p5_remember_side(r->config_path, side, usb_path, &e);

	if (rc == GP_OK) {
		r->saved++;
	} else if (r->rc == GP_OK) {
		r->rc = rc;
		r->err = e;
	}
}
