/* bvh.c - `glovepup bvh`: inspect and convert BVH files. */
#include <stdio.h>

#include "cmd/cmd.h"

int
cmd_bvh(int argc, char **argv)
{
	(void)argc;
	cmd_warn(argv[0], "not built yet");
	return EXIT_FAIL;
}
