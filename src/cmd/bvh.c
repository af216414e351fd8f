/* bvh.c - `glovepup bvh info` and `glovepup bvh convert`: inspect a BVH file as the loader
 * sees it (control frame, metres), and rewrite it as standard Y-up BVH. */
#include <getopt.h>
#include <stdio.h>
#include <string.h>

#include "cmd/cmd.h"
#include "core/bvh.h"
#include "core/num.h"
#include "out/json.h"

struct bvh_args {
	struct bvh_opts opts;
	double out_scale;
	int json;
	const char *out;
};

static void
usage(FILE *f)
{
	fprintf(f,
	    "usage: glovepup bvh info [--json] [--scale S] [--up y|z] [--strict] FILE\n"
	    "       glovepup bvh convert [--scale S] [--up y|z] [--strict] [--out-scale S]\n"
	    "                            -o OUT IN\n\n"
	    "info     print the structure of FILE: joints, End Sites, channels, frames,\n"
	    "         frame time, rotation orders and rest height (metres)\n"
	    "convert  read IN and write OUT as right-handed Y-up BVH in metres\n\n"
	    "  --json           info as one JSON object\n"
	    "  --scale S        file units to metres (default: automatic, metres when the\n"
	    "                   rest height is under 3 units, else centimetres)\n"
	    "  --up y|z         the file's up axis (default y)\n"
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

/* Options of both subcommands; returns -1 on a usage error, 1 for --help, else 0. */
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
		{ NULL, 0, NULL, 0 }
	};
	int c, conv = strstr(argv[0], "convert") != NULL;

	memset(a, 0, sizeof(*a));
	a->out_scale = 1.0;
	optind = 0;
	while ((c = getopt_long(argc, argv, conv ? "ho:" : "h", lopts, NULL)) != -1) {
		if (c == 'h')
			return 1;
		if (c == 's' && positive("--scale", optarg, &a->opts.scale) == 0)
			continue;
		if (c == 'O' && conv && positive("--out-scale", optarg, &a->out_scale) == 0)
			continue;
		if (c == 'u' && (strcmp(optarg, "y") == 0 || strcmp(optarg, "z") == 0)) {
			a->opts.up = optarg[0];
			continue;
		}
		if (c == 'u')
			cmd_warn("bvh", "--up must be y or z, not '%s'", optarg);
		if (c == 'j' && !conv)
			a->json = 1;
		else if (c == 'S')
			a->opts.strict = 1;
		else if (c == 'o' && conv)
			a->out = optarg;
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
info_json(const char *path, const struct bvh *b)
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
	printf("}, \"height\": %.6g, \"scale\": %.9g, \"up\": \"%c\", \"warning\": ",
	    (double)bvh_rest_height(b), b->scale, b->up);
	if (b->warning[0] != '\0')
		json_fput_string(stdout, b->warning);
	else
		printf("null");
	printf("}\n");
}

static void
info_text(const char *path, const struct bvh *b, int auto_scale)
{
	int joints, ends, roots;

	count_nodes(b, &joints, &ends, &roots);
	printf("file        %s\n", path);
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
	printf("up axis     %c\n", b->up);
	printf("scale       %.9g m per file unit%s\n", b->scale,
	    !auto_scale ? "" : b->scale == 1.0 ? " (automatic: metres)" :
	    " (automatic: centimetres)");
	printf("height      %.4f m (rest pose)\n", (double)bvh_rest_height(b));
	if (b->warning[0] != '\0')
		printf("warning     %s\n", b->warning);
}

static int
bvh_info(int argc, char **argv)
{
	struct bvh_args a;
	struct bvh b;
	int rc = parse_args(argc, argv, &a);

	if (rc != 0)
		return sub_usage(rc > 0 ? stdout : stderr, "info");
	if (optind != argc - 1) {
		cmd_warn("bvh", "info needs exactly one FILE");
		return sub_usage(stderr, "info");
	}
	if (load(argv[optind], &a.opts, &b) != 0)
		return EXIT_USAGE;
	if (a.json)
		info_json(argv[optind], &b);
	else
		info_text(argv[optind], &b, a.opts.scale == 0);
	bvh_free(&b);
	return EXIT_OK;
}

static int
bvh_convert(int argc, char **argv)
{
	struct bvh_args a;
	struct gp_error err;
	struct bvh b;
	char msg[GP_ERR_FILE_MAX + GP_ERR_MSG_MAX + 32];
	int rc = parse_args(argc, argv, &a);

	if (rc != 0)
		return sub_usage(rc > 0 ? stdout : stderr, "convert");
	if (optind != argc - 1 || a.out == NULL) {
		cmd_warn("bvh", "convert needs one IN and -o OUT");
		return sub_usage(stderr, "convert");
	}
	if (load(argv[optind], &a.opts, &b) != 0)
		return EXIT_USAGE;
	rc = bvh_save(a.out, &b, a.out_scale, &err);
	bvh_free(&b);
	if (rc != 0) {
		gp_error_format(&err, msg, sizeof(msg));
		fprintf(stderr, "glovepup bvh: %s\n", msg);
		return EXIT_FAIL;
	}
	return EXIT_OK;
}

int
cmd_bvh(int argc, char **argv)
{
	static char info[] = "glovepup bvh info", convert[] = "glovepup bvh convert";

	/* argv[0] of a subcommand names it whole, for getopt's messages */
	if (argc >= 2 && strcmp(argv[1], "info") == 0)
		return argv[1] = info, bvh_info(argc - 1, argv + 1);
	if (argc >= 2 && strcmp(argv[1], "convert") == 0)
		return argv[1] = convert, bvh_convert(argc - 1, argv + 1);
	if (argc >= 2 && (strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "-h") == 0)) {
		usage(stdout);
		return EXIT_OK;
	}
	if (argc >= 2)
		cmd_warn("bvh", "unknown subcommand '%s'", argv[1]);
	usage(stderr);
	return EXIT_USAGE;
}
