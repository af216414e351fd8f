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

/* A subcommand's argv[0] is "glovepup NAME" (so getopt's own messages carry the same
 * prefix as ours); cmd_name() gives NAME back, for messages and comparisons. */
const char *cmd_name(const char *argv0);

/* Exit statuses shared by every subcommand. */
enum { EXIT_OK = 0, EXIT_FAIL = 1, EXIT_USAGE = 2 };

/* Print "glovepup NAME: " + message to stderr; used for usage errors. */
void cmd_warn(const char *name, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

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
