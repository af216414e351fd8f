/* SPDX-License-Identifier: MIT */
/* bvh.c - `glovepup bvh info`, `bvh convert` and `bvh retarget`: inspect a BVH file as the
 * loader sees it (control frame, metres, detected up axis and units), rewrite it as
 * standard Y-up BVH, and write a mocap file retargeted onto the character. */
#include <getopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd/cmd.h"
#include "core/format/bvh.h"
#include "core/base/num.h"
#include "core/base/numfmt.h"
#include "core/base/paths.h"
#include "core/model/retarget.h"
#include "output/json.h"

struct bvh_args {
	struct bvh_opts opts;
	double out_scale;
	int json;
	const char *out;
	const char *map;
};

static void
usage(FILE *f)
{
	fprintf(f,
	    "usage: glovepup bvh info [--json] [--scale S] [--up y|z] [--strict] FILE\n"
	    "       glovepup bvh convert [--scale S] [--up y|z] [--strict] [--out-scale S]\n"
	    "                            -o OUT IN\n"
	    "       glovepup bvh retarget [--scale S] [--up y|z] [--strict] [--map FILE]\n"
	    "                             -o OUT IN\n"
	    "       glovepup bvh joints [--scale S] [--up y|z] [--strict] FILE\n\n"
	    "info     print the structure of FILE: joints, End Sites, channels, frames,\n"
	    "         frame time, rotation orders, up axis, unit scale and standing height\n"
	    "convert  read IN and write OUT as right-handed Y-up BVH in metres\n"
	    "retarget read a mocap file IN and write OUT: its motion on the character\n"
	    "joints   print every joint's position in every frame of FILE as JSON Lines,\n"
	    "         in the form of a headless replay's joints\n\n"
	    "  --json           info as one JSON object\n"
	    "  --scale S        file units to metres (default: detected from the standing\n"
	    "                   height; see glovepup(1))\n"
	    "  --up y|z         the file's up axis (default: detected, feet to head)\n"
	    "  --map FILE       retarget: a joint map file (glovepup.conf(5))\n"
	    "  --strict         a Frames/values mismatch is an error, not a warning\n"
	    "  -o, --output OUT the file convert writes (atomically)\n"
	    "  --out-scale S    metres to output units (default 1: metres; 100: cm)\n");
}

static int
sub_usage(FILE *f, const char *sub)
{
	if (strcmp(sub, "info") == 0)
		fprintf(f, "usage: glovepup bvh info [--json] [--scale S] [--up y|z] [--strict] FILE\n"
		    "Print the structure of a BVH file (see glovepup(1)).\n");
	else if (strcmp(sub, "joints") == 0)
		fprintf(f, "usage: glovepup bvh joints [--scale S] [--up y|z] [--strict] FILE\n"
		    "Print each frame's joint positions as JSON Lines (see glovepup(1)).\n");
	else if (strcmp(sub, "retarget") == 0)
		fprintf(f, "usage: glovepup bvh retarget [--scale S] [--up y|z] [--strict] "
		    "[--map FILE] -o OUT IN\n"
		    "Write a mocap BVH file's motion retargeted onto the character (see "
		    "glovepup(1)).\n");
	else
		fprintf(f, "usage: glovepup bvh convert [--scale S] [--up y|z] [--strict] "
		    "[--out-scale S] -o OUT IN\n"
		    "Rewrite a BVH file as right-handed Y-up BVH in metres (see glovepup(1)).\n");
	return f == stdout ? EXIT_OK : EXIT_USAGE;
}

static int
positive(const char *what, const char *s, double *v)
{
	if (num_parse_str(s, v) != NUM_OK || !(*v > 0)) {
		cmd_warn("bvh", "%s must be a number > 0, not '%s'", what, s);
		return -1;
	}
	return 0;
}

/* The options of every subcommand; returns -1 on a usage error (reported), 1 for --help,
 * else 0.  Each subcommand's getopt sees only its own options, so that another's is
 * an unknown option with a "did you mean" among its own. */
static int
parse_args(int argc, char **argv, struct bvh_args *a)
{
	static const struct option lopts[] = {
		{ "help", no_argument, NULL, 'h' },
		{ "json", no_argument, NULL, 'j' },
		{ "scale", required_argument, NULL, 's' },
		{ "up", required_argument, NULL, 'u' },
		{ "strict", no_argument, NULL, 'S' },
		{ "output", required_argument, NULL, 'o' },
		{ "out-scale", required_argument, NULL, 'O' },
		{ "map", required_argument, NULL, 'm' },
		{ NULL, 0, NULL, 0 }
	};
	struct option mine[sizeof(lopts) / sizeof(lopts[0])];
	int c, n = 0, conv = strstr(argv[0], "convert") != NULL;
	int ret = strstr(argv[0], "retarget") != NULL, jt = strstr(argv[0], "joints") != NULL;

	for (int i = 0; lopts[i].name != NULL; i++) {
		int v = lopts[i].val;

		if ((v == 'j' && (conv || ret || jt)) || (v == 'o' && !conv && !ret) ||
		    (v == 'O' && !conv) || (v == 'm' && !ret))
			continue;
		mine[n++] = lopts[i];
	}
	memset(&mine[n], 0, sizeof(mine[n]));
	memset(a, 0, sizeof(*a));
	a->out_scale = 1.0;
	optind = 0;
	while ((c = cmd_getopt(argc, argv, conv || ret ? "ho:" : "h", mine)) != -1) {
		if (c == 'h')
			return 1;
		if (c == 's' && positive("--scale", optarg, &a->opts.scale) == 0)
			continue;
		if (c == 'O' && positive("--out-scale", optarg, &a->out_scale) == 0)
			continue;
		if (c == 'u' && (strcmp(optarg, "y") == 0 || strcmp(optarg, "z") == 0)) {
			a->opts.up = optarg[0];
			continue;
		}
		if (c == 'u')
			cmd_warn("bvh", "--up must be y or z, not '%s'", optarg);
		if (c == 'j')
			a->json = 1;
		else if (c == 'S')
			a->opts.strict = 1;
		else if (c == 'o')
			a->out = optarg;
		else if (c == 'm')
			a->map = optarg;
		else
			return -1;
	}
	return 0;
}

static int
load(const char *path, const struct bvh_opts *opts, struct bvh *b)
{
	struct gp_error err;
	char msg[GP_ERR_FILE_MAX + GP_ERR_MSG_MAX + 32];

	if (bvh_load(path, opts, b, &err) != 0) {
		gp_error_format(&err, msg, sizeof(msg));
		fprintf(stderr, "glovepup bvh: %s\n", msg);
		return -1;
	}
	if (b->warning[0] != '\0')
		cmd_warn("bvh", "warning: %s: %s", path, b->warning);
	return 0;
}

static void
count_nodes(const struct bvh *b, int *joints, int *ends, int *roots)
{
	*joints = skel_joint_count(&b->skel);
	*ends = b->skel.n - *joints;
	*roots = 0;
	for (int i = 0; i < b->skel.n; i++)
		*roots += b->skel.parent[i] < 0;
}

static void
info_json(const char *path, const struct bvh *b, const struct bvh_units *u)
{
	int joints, ends, roots;

	count_nodes(b, &joints, &ends, &roots);
	printf("{\"file\": ");
	json_fput_string(stdout, path);
	printf(", \"joints\": %d, \"end_sites\": %d, \"roots\": %d, \"channels\": %d, "
	    "\"frames\": %d, \"frame_time\": %.9g, \"fps\": %.9g, \"duration\": %.9g, "
	    "\"rotation_orders\": [", joints, ends, roots, b->nchannels, b->nframes,
	    b->frame_time, 1.0 / b->frame_time, b->nframes * b->frame_time);
	for (int r = 0; r < b->nrotation_orders; r++)
		printf("%s\"%s\"", r ? ", " : "", b->rotation_orders[r]);
	printf("], \"rotation_order_joints\": {");
	for (int r = 0; r < b->nrotation_orders; r++)
		printf("%s\"%s\": %d", r ? ", " : "", b->rotation_orders[r],
		    b->rotation_order_joints[r]);
	printf("}, \"height\": %.6g, \"scale\": %.9g, \"up\": \"%c\", \"up_axis\": \"%s\", "
	    "\"up_how\": ", u->height, b->scale, b->up, u->up);
	json_fput_string(stdout, u->up_how);
	printf(", \"scale_how\": ");
	json_fput_string(stdout, u->scale_how);
	printf(", \"warning\": ");
	if (b->warning[0] != '\0')
		json_fput_string(stdout, b->warning);
	else
		printf("null");
	printf("}\n");
}

static void
info_text(const char *path, const struct bvh *b, const struct bvh_units *u)
{
	int joints, ends, roots;

	count_nodes(b, &joints, &ends, &roots);
	/* the name is input: escaped, so it cannot drive the terminal */
	{
		char safe[4 * 1024];

		printf("file        %s\n", gp_escape(safe, sizeof(safe), path, strlen(path),
		    strlen(path)));
	}
	printf("joints      %d (ROOT and JOINT nodes, %d root%s)\n", joints, roots,
	    roots == 1 ? "" : "s");
	printf("end sites   %d\n", ends);
	printf("channels    %d per frame\n", b->nchannels);
	printf("frames      %d\n", b->nframes);
	printf("frame time  %.9g s (%.4f fps)\n", b->frame_time, 1.0 / b->frame_time);
	printf("duration    %.4f s\n", b->nframes * b->frame_time);
	printf("rotation   ");
	for (int r = 0; r < b->nrotation_orders; r++)
		printf(" %s (%d joint%s)%s", b->rotation_orders[r], b->rotation_order_joints[r],
		    b->rotation_order_joints[r] == 1 ? "" : "s",
		    r + 1 < b->nrotation_orders ? "," : "");
	printf("%s\n", b->nrotation_orders == 0 ? " none" : "");
	printf("up axis     %s (%s)\n", u->up, u->up_how);
	printf("scale       %.9g m per file unit (%s)\n", b->scale, u->scale_how);
	printf("height      %.4f m (%s)\n", u->height, u->standing ?
	    "standing: the rest pose along the body" : "rest pose along y: no body found");
	if (b->warning[0] != '\0')
		printf("warning     %s\n", b->warning);
}

static int
bvh_info(int argc, char **argv)
{
	struct bvh_args a;
	struct bvh b;
	struct bvh_units u;
	int rc = parse_args(argc, argv, &a);

	if (rc != 0)
		return rc > 0 ? sub_usage(stdout, "info") : EXIT_USAGE;
	if (optind != argc - 1) {
		return cmd_usage_error("bvh info", "needs exactly one FILE");
	}
	if (load(argv[optind], &a.opts, &b) != 0)
		return EXIT_USAGE;
	bvh_units_detect(&b, a.opts.up, a.opts.scale, &u);
	if (a.json)
		info_json(argv[optind], &b, &u);
	else
		info_text(argv[optind], &b, &u);
	bvh_free(&b);
	return EXIT_OK;
}

static int
bvh_convert(int argc, char **argv)
{
	struct bvh_args a;
	struct gp_error err;
	struct bvh b;
	struct bvh_units u;
	char msg[GP_ERR_FILE_MAX + GP_ERR_MSG_MAX + 32];
	int rc = parse_args(argc, argv, &a);

	if (rc != 0)
		return rc > 0 ? sub_usage(stdout, "convert") : EXIT_USAGE;
	if (optind != argc - 1 || a.out == NULL) {
		return cmd_usage_error("bvh convert", "needs one IN and -o OUT");
	}
	if (load(argv[optind], &a.opts, &b) != 0)
		return EXIT_USAGE;
	bvh_units_detect(&b, a.opts.up, a.opts.scale, &u);
	rc = bvh_save(a.out, &b, a.out_scale, &err);
	bvh_free(&b);
	if (rc != 0) {
		gp_error_format(&err, msg, sizeof(msg));
		fprintf(stderr, "glovepup bvh: %s\n", msg);
		return EXIT_FAIL;
	}
	return EXIT_OK;
}

/* Every frame's world joint positions (End Sites left out), in the control frame and
 * metres as the loader gives them, one JSON object a line with the numbers formatted as
 * headless replay's: {"frame":1,"joints":{"Hips":[0,0.95,0],...}}.  Line k is frame k, so
 * a BVH viewer's import can be compared joint by joint (make interop does, in Blender). */
static int
bvh_joints(int argc, char **argv)
{
	struct bvh_args a;
	struct bvh b;
	struct bvh_units u;
	versor *wrot;
	vec3 *wpos;
	int rc = parse_args(argc, argv, &a), n;

	if (rc != 0)
		return rc > 0 ? sub_usage(stdout, "joints") : EXIT_USAGE;
	if (optind != argc - 1) {
		return cmd_usage_error("bvh joints", "needs one FILE");
	}
	if (load(argv[optind], &a.opts, &b) != 0)
		return EXIT_USAGE;
	/* the unit and up axis info reports and convert applies, not the loader's guess */
	bvh_units_detect(&b, a.opts.up, a.opts.scale, &u);
	n = b.skel.n;
	wrot = malloc((size_t)n * sizeof(*wrot));
	wpos = malloc((size_t)n * sizeof(*wpos));
	if (wrot == NULL || wpos == NULL) {
		free(wrot);
		free(wpos);
		bvh_free(&b);
		cmd_warn("bvh", "out of memory");
		return EXIT_FAIL;
	}
	for (int f = 0; f < b.nframes; f++) {
		int first = 1;

		skel_fk(&b.skel, 0, b.rot + (size_t)f * n, b.pos + (size_t)f * n, wrot, wpos);
		printf("{\"frame\":%d,\"joints\":{", f + 1);
		for (int i = 0; i < n; i++) {
			char x[NUMFMT_MAX], y[NUMFMT_MAX], z[NUMFMT_MAX];

			if (b.skel.is_end[i])
				continue;
			x[numfmt_fixed(x, wpos[i][0], 6)] = '\0';
			y[numfmt_fixed(y, wpos[i][1], 6)] = '\0';
			z[numfmt_fixed(z, wpos[i][2], 6)] = '\0';
			fputs(first ? "" : ",", stdout);
			json_fput_string(stdout, b.skel.name[i]);
			printf(":[%s,%s,%s]", x, y, z);
			first = 0;
		}
		fputs("}}\n", stdout);
	}
	free(wrot);
	free(wpos);
	bvh_free(&b);
	return fflush(stdout) == 0 && !ferror(stdout) ? EXIT_OK : EXIT_FAIL;
}

/* The character the motions play on: character.bvh of the data directory. */
static int
load_character(struct bvh *chr)
{
	struct bvh_opts o = {0};
	char dir[1024], path[1100];

	if (gp_datadir(dir, sizeof(dir)) != 0) {
		cmd_warn("bvh", "cannot find the data directory (set GLOVEPUP_DATADIR)");
		return -1;
	}
	snprintf(path, sizeof(path), "%s/character.bvh", dir);
	return load(path, &o, chr);
}

static int
bvh_retarget(int argc, char **argv)
{
	struct bvh_args a;
	struct gp_error err;
	struct rt_report rep;
	struct bvh_units u;
	struct bvh b, chr, out;
	int rc = parse_args(argc, argv, &a);

	if (rc != 0)
		return rc > 0 ? sub_usage(stdout, "retarget") : EXIT_USAGE;
	if (optind != argc - 1 || a.out == NULL) {
		return cmd_usage_error("bvh retarget", "needs one IN and -o OUT");
	}
	if (load_character(&chr) != 0)
		return EXIT_USAGE;
	if (load(argv[optind], &a.opts, &b) != 0) {
		bvh_free(&chr);
		return EXIT_USAGE;
	}
	bvh_units_detect(&b, a.opts.up, a.opts.scale, &u);
	rc = rt_retarget(&b, &chr.skel, a.map, argv[optind], &out, NULL, &rep, &err);
	bvh_free(&b);
	bvh_free(&chr);
	if (rc != 0)
		return cmd_error_in("bvh retarget", &err);
	if (rep.warning[0] != '\0')
		cmd_warn("bvh", "warning: %s", rep.warning);
	rc = bvh_save(a.out, &out, 1.0, &err);
	bvh_free(&out);
	if (rc != 0)
		return cmd_error_in("bvh retarget", &err);
	return EXIT_OK;
}

int
cmd_bvh(int argc, char **argv)
{
	static char info[] = "glovepup bvh info", convert[] = "glovepup bvh convert";
	static char retarget[] = "glovepup bvh retarget", joints[] = "glovepup bvh joints";

	/* argv[0] of a subcommand names it whole, for getopt's messages */
	if (argc >= 2 && strcmp(argv[1], "info") == 0)
		return argv[1] = info, bvh_info(argc - 1, argv + 1);
	if (argc >= 2 && strcmp(argv[1], "convert") == 0)
		return argv[1] = convert, bvh_convert(argc - 1, argv + 1);
	if (argc >= 2 && strcmp(argv[1], "joints") == 0)
		return argv[1] = joints, bvh_joints(argc - 1, argv + 1);
	if (argc >= 2 && strcmp(argv[1], "retarget") == 0)
		return argv[1] = retarget, bvh_retarget(argc - 1, argv + 1);
	if (argc >= 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
		usage(stdout);
		return EXIT_OK;
	}
	if (argc < 2)
		return cmd_usage_error("bvh", "a subcommand is needed: info, convert, joints or "
		    "retarget");
	return cmd_usage_error("bvh", "unknown subcommand '%s' (info, convert, joints or "
	    "retarget)", argv[1]);
}
