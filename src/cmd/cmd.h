/* SPDX-License-Identifier: MIT */
/* cmd.h - the subcommands src/main.c dispatches to, one file each under src/cmd/.
 * Each takes argv with argv[0] = the subcommand name and returns the exit status:
 * 0 success, 1 a failed check or runtime failure, 2 bad usage or bad input. */
#ifndef GP_CMD_H
#define GP_CMD_H

struct cmd {
	const char *name;
	int (*run)(int argc, char **argv);
	const char *summary;
};

/* The table, sorted by name, terminated by a NULL name (defined in main.c). */
extern const struct cmd gp_commands[];

/* main(): the global options, then the command argv[1] names, exactly or as a unique
 * prefix (`cal`), or `help` or `version`; dflt runs when there is none (cli.c). */
int cmd_main(int argc, char **argv, int (*dflt)(int argc, char **argv));

/* A subcommand's argv[0] is "glovepup NAME" (so getopt's own messages carry the same
 * prefix as ours); cmd_name() gives NAME back, for messages and comparisons. */
const char *cmd_name(const char *argv0);

/* Exit statuses shared by every subcommand. */
enum { EXIT_OK = 0, EXIT_FAIL = 1, EXIT_USAGE = 2 };

/* Print "glovepup NAME: " + message to stderr ("glovepup: " for NAME "glovepup"). */
void cmd_warn(const char *name, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* A usage error on one line, "glovepup NAME: message; see 'glovepup help CMD'" (CMD
 * the first word of NAME); returns EXIT_USAGE.  Never the whole --help: on a 24-row
 * terminal the line that matters would scroll away. */
int cmd_usage_error(const char *name, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* getopt_long with the project's messages: an unknown option (with "did you mean" among
 * longs and the extra names also, NULL-terminated or NULL, that only another form of the
 * command, also_form, takes), a long option not written in full, a missing or unwanted value are
 * reported through cmd_usage_error() with argv[0] as NAME, and return '?'.  Otherwise
 * what getopt_long returns (shorts as getopt's, '+' first allowed). */
struct option;
int cmd_getopt(int argc, char **argv, const char *shorts, const struct option *longs);
int cmd_getopt_also(int argc, char **argv, const char *shorts, const struct option *longs,
    const char *const *also, const char *also_form);

/* The options every interactive command takes (argv[0] is the subcommand): --ascii
 * --fps N --log FILE --config FILE --help, the streams --vmc[=HOST:PORT],
 * --vmc-no-bundle and --osc[=HOST:PORT], --source SRC for live (p5, vmc[:[HOST:]PORT]
 * or gamepad[:DEVICE]), plus --loop and --paused when timeline is set,
 * and the test options --dump-state FILE, --no-clock and --frames N.  usage is printed
 * for --help (returns 0 with *done set); an error is one line (returns 2).  Leaves optind
 * at the first operand (session_opts.c). */
struct session_args;
int cmd_session_parse(struct session_args *a, int argc, char **argv, int timeline,
    const char *usage, int *done);

/* A screen command that takes no operands (live, virtual, demo): cmd_session_parse, then
 * "takes no operands" for any operand left, then session_run.  Returns the exit status. */
int cmd_session_main(struct session_args *a, int argc, char **argv, int timeline,
    const char *usage);

/* After "takes no operands" or "one trace at a time": when --vmc or --osc was given
 * without '=' and an operand from argv[first] on looks like HOST:PORT, say to write
 * --vmc=HOST:PORT; returns 1 when it did (the caller exits EXIT_USAGE). */
int cmd_operand_hint(const char *name, int argc, char **argv, int first);

/* Print a core error as "glovepup NAME: FILE:LINE:COL: message" to stderr, the one style
 * of every command's errors; returns the exit status it calls for: EXIT_FAIL for out of
 * memory and I/O failures, else EXIT_USAGE (bad input). */
struct gp_error;
int cmd_error_in(const char *name, const struct gp_error *err);

/* subcommands: keep one line per command, sorted; main.c has the matching table. */
int cmd_bvh(int argc, char **argv);
int cmd_calibrate(int argc, char **argv);
int cmd_config(int argc, char **argv);
int cmd_demo(int argc, char **argv);
int cmd_devices(int argc, char **argv);
int cmd_export(int argc, char **argv);
int cmd_live(int argc, char **argv);
int cmd_p5(int argc, char **argv);
int cmd_record(int argc, char **argv);
int cmd_replay(int argc, char **argv);
int cmd_test(int argc, char **argv);
int cmd_virtual(int argc, char **argv);
/* @@CMD-PROTOTYPES@@ */

#endif
