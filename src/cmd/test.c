/* test.c - `glovepup test FILE...`: replay each trace headless and check its @expect
 * lines (trace.md §5).  Failures, then one line per file, then "N passed, M failed".
 * With -j N the traces run in up to N forked worker processes, one trace each, and their
 * output is printed in the order of the operands, exactly as one process would print it. */
#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cmd/cmd.h"
#include "cmd/run.h"
#include "input/p5_trace.h"

/* Worker processes at most; each holds two pipes open in the parent. */
#define JOBS_MAX 256
/* Finished traces waiting for an earlier one to be printed, per worker: bounds the memory
 * held when a slow trace comes first. */
#define AHEAD_PER_JOB 32

static void
usage(FILE *f)
{
	fprintf(f, "usage: glovepup test [-j N] [--raw decode|ignore] [--config FILE] TRACE...\n\n"
	    "Replay each trace headless and check its @expect assertions.\n"
	    "Exit status: 0 all passed, 1 an assertion failed, 2 a file could not be read or "
	    "parsed.\n"
	    "  -c, --config FILE  configuration file instead of the glovepup.conf search\n"
	    "  -j, --jobs N       test up to N traces at once (1 to %d; default: the number\n"
	    "                     of online processors); the output is the same for any N\n"
	    "  --raw MODE         raw P5 lines: decode (default) or ignore them\n"
	    "  -h, --help         this text\n", JOBS_MAX);
}

/* What testing one trace came to, besides the report lines it printed. */
struct outcome {
	int rc;                 /* EXIT_OK, EXIT_FAIL or EXIT_USAGE */
	int pass, fail;         /* assertions */
	char err[4 * GP_ERR_FILE_MAX + GP_ERR_MSG_MAX + 128];  /* why it has no report; "" */
};

/* Print the failures of one replayed trace and its summary line to out; count into o. */
static void
report_file(FILE *out, const char *name, const struct run *r, struct outcome *o)
{
	const struct trace *tr = &r->tr;
	int p, f;

	for (size_t i = 0; i < tr->nassert; i++) {
		const struct replay_result *res = &r->rp.res[i];

		if (res->failed)
			fprintf(out, "%s:%d: t=%.3f: expected %s, got %s\n", name,
			    tr->assert[i].line, res->t, tr->assert[i].text, res->got);
		else if (res->checked == 0)
			fprintf(out, "%s:%d: expected %s, never checked\n", name,
			    tr->assert[i].line, tr->assert[i].text);
	}
	replay_summary(&r->rp, &p, &f);
	if (tr->nassert == 0)
		fprintf(out, "%s: nothing checked: the trace has no @expect lines\n", name);
	else if (f == 0)
		fprintf(out, "%s: ok, %d assertion%s\n", name, p, p == 1 ? "" : "s");
	else
		fprintf(out, "%s: FAILED, %d of %d assertions\n", name, f, p + f);
	o->pass = p;
	o->fail = f;
	o->rc = f == 0 ? EXIT_OK : EXIT_FAIL;
}

/* The file name as every line quotes it: escaped, like any message's. */
static void
quoted_name(char *name, size_t n, const char *path)
{
	gp_escape(name, n, path, strlen(path), strlen(path));
}

/* Test one trace: its report lines go to out; a trace that cannot be loaded prints
 * nothing there and leaves the message in o->err. */
static void
test_one(const char *path, const char *config, int raw, FILE *out, struct outcome *o)
{
	static struct run r;
	struct gp_error err;
	char name[4 * GP_ERR_FILE_MAX], msg[GP_ERR_FILE_MAX + GP_ERR_MSG_MAX + 32];

	memset(o, 0, sizeof(*o));
	quoted_name(name, sizeof(name), path);
	if (run_open(&r, path, config, 1, raw, &err) != 0) {
		/* msg's size is where a long message has always been cut */
		gp_error_format(&err, msg, sizeof(msg));
		snprintf(o->err, sizeof(o->err), "%s", msg);
		o->rc = EXIT_USAGE;
		return;
	}
	while (run_frame(&r))
		;
	report_file(out, name, &r, o);
	run_close(&r);
}

/* A trace without a report: its message on standard error, after what standard output
 * holds so far, then its line. */
static void
print_error(const char *path, const char *msg)
{
	char name[4 * GP_ERR_FILE_MAX];

	quoted_name(name, sizeof(name), path);
	fflush(stdout);
	fprintf(stderr, "glovepup test: %s\n", msg);
	printf("%s: error\n", name);
}

static void
tally(const struct outcome *o, int *pass, int *fail, int *status)
{
	*pass += o->pass;
	*fail += o->fail;
	if (o->rc > *status)
		*status = o->rc;
}

static void
test_here(char **paths, int n, const char *config, int raw, int *pass, int *fail,
    int *status)
{
	for (int i = 0; i < n; i++) {
		struct outcome o;

		test_one(paths[i], config, raw, stdout, &o);
		if (o.err[0] != '\0')
			print_error(paths[i], o.err);
		tally(&o, pass, fail, status);
	}
}

/* --- parallel: one forked worker per trace ------------------------------------------
 * A worker writes its struct outcome and then its report lines to one pipe, and its
 * standard error (the model's warnings) goes to a second; the parent reads both as they
 * come and, for each trace in turn, replays them in the order one process writes them:
 * standard error first, then the message of a trace that could not be loaded, then the
 * report.  Processes rather than threads: the core keeps no shared state, but the report
 * is printed through stdio and a worker that crashes takes only its own trace with it. */

struct buf {
	char *p;
	size_t len, cap;
};

struct job {
	pid_t pid;              /* 0: not started or reaped */
	int fd[2];              /* result pipe, standard error pipe; -1 once at end of file */
	struct buf b[2];
	int done;               /* reaped; status holds the wait status */
	int status;
	int nostart;            /* fork or pipe failed: errno */
};

static int sig_pipe[2] = { -1, -1 };
static volatile sig_atomic_t got_signal;

static void
on_signal(int sig)
{
	int saved = errno;
	char c = 0;

	got_signal = sig;
	if (write(sig_pipe[1], &c, 1) < 0) {
		/* the pipe is full: poll wakes already */
	}
	errno = saved;
}

static const int caught[] = { SIGINT, SIGHUP, SIGTERM };
#define NCAUGHT (sizeof(caught) / sizeof(caught[0]))
/* The dispositions found at the start, given back to the workers and at the end; a signal
 * ignored there (SIGHUP under nohup) stays ignored. */
static struct sigaction saved[NCAUGHT];

static void
signals_catch(void)
{
	for (size_t i = 0; i < NCAUGHT; i++) {
		struct sigaction sa;

		sigaction(caught[i], NULL, &saved[i]);
		if (saved[i].sa_handler == SIG_IGN)
			continue;
		memset(&sa, 0, sizeof(sa));
		sa.sa_handler = on_signal;
		sigemptyset(&sa.sa_mask);
		sigaction(caught[i], &sa, NULL);
	}
}

static void
signals_restore(void)
{
	for (size_t i = 0; i < NCAUGHT; i++)
		sigaction(caught[i], &saved[i], NULL);
}

static int
write_all(int fd, const void *p, size_t n)
{
	const char *c = p;

	while (n > 0) {
		ssize_t w = write(fd, c, n);

		if (w < 0 && errno == EINTR)
			continue;
		if (w <= 0)
			return -1;
		c += w;
		n -= (size_t)w;
	}
	return 0;
}

/* The worker: never returns.  Exit status 0 means the whole result was written. */
static void
worker(const char *path, const char *config, int raw, int out_fd)
{
	struct outcome o;
	char *text = NULL;
	size_t len = 0;
	FILE *mem = open_memstream(&text, &len);

	if (mem == NULL)
		_exit(3);
	test_one(path, config, raw, mem, &o);
	if (fclose(mem) != 0)
		_exit(3);
	if (write_all(out_fd, &o, sizeof(o)) != 0 || write_all(out_fd, text, len) != 0)
		_exit(3);
	_exit(0);
}

static int
job_start(struct job *jobs, int n, int i, char **paths, const char *config, int raw)
{
	struct job *j = &jobs[i];
	int out[2], err[2];
	sigset_t all, old;

	if (pipe(out) != 0)
		return j->nostart = errno;
	if (pipe(err) != 0) {
		j->nostart = errno;
		close(out[0]);
		close(out[1]);
		return j->nostart;
	}
	/* signals stay blocked until the worker has its default handlers back */
	sigfillset(&all);
	sigprocmask(SIG_BLOCK, &all, &old);
	j->pid = fork();
	if (j->pid == 0) {
		for (int k = 0; k < n; k++)
			for (int s = 0; s < 2; s++)
				if (jobs[k].pid > 0 && jobs[k].fd[s] >= 0)
					close(jobs[k].fd[s]);
		close(sig_pipe[0]);
		close(sig_pipe[1]);
		signals_restore();
		sigprocmask(SIG_SETMASK, &old, NULL);
		close(out[0]);
		close(err[0]);
		if (dup2(err[1], STDERR_FILENO) < 0)
			_exit(3);
		close(err[1]);
		worker(paths[i], config, raw, out[1]);
	}
	if (j->pid < 0)
		j->nostart = errno;
	sigprocmask(SIG_SETMASK, &old, NULL);
	close(out[1]);
	close(err[1]);
	if (j->pid < 0) {
		j->pid = 0;
		close(out[0]);
		close(err[0]);
		return j->nostart;
	}
	j->fd[0] = out[0];
	j->fd[1] = err[0];
	return 0;
}

/* Read what a pipe has into b; 0 at end of file (or a read error), 1 for more, -1 when out
 * of memory. */
static int
buf_read(int fd, struct buf *b)
{
	ssize_t r;

	if (b->cap - b->len < 4096) {
		size_t cap = b->cap < 8192 ? 8192 : 2 * b->cap;
		char *p = realloc(b->p, cap);

		if (p == NULL)
			return -1;
		b->p = p;
		b->cap = cap;
	}
	do
		r = read(fd, b->p + b->len, b->cap - b->len);
	while (r < 0 && errno == EINTR);
	if (r <= 0)
		return 0;
	b->len += (size_t)r;
	return 1;
}

static void
job_free(struct job *j)
{
	for (int s = 0; s < 2; s++) {
		if (j->fd[s] >= 0)
			close(j->fd[s]);
		j->fd[s] = -1;
		free(j->b[s].p);
		j->b[s].p = NULL;
		j->b[s].len = j->b[s].cap = 0;
	}
}

/* Stop every worker still running and reap it, so none is left behind. */
static void
jobs_kill(struct job *jobs, int n)
{
	for (int i = 0; i < n; i++)
		if (jobs[i].pid > 0 && !jobs[i].done)
			kill(jobs[i].pid, SIGTERM);
	for (int i = 0; i < n; i++) {
		if (jobs[i].pid > 0 && !jobs[i].done) {
			while (waitpid(jobs[i].pid, &jobs[i].status, 0) < 0 && errno == EINTR)
				;
			jobs[i].done = 1;
		}
		job_free(&jobs[i]);
	}
}

/* Print one finished trace as test_here would have. */
static void
job_print(const struct job *j, const char *path, int *pass, int *fail, int *status)
{
	struct outcome o;
	const struct buf *res = &j->b[0];
	char name[4 * GP_ERR_FILE_MAX];

	quoted_name(name, sizeof(name), path);
	fwrite(j->b[1].p != NULL ? j->b[1].p : "", 1, j->b[1].len, stderr);
	memset(&o, 0, sizeof(o));
	if (j->nostart != 0) {
		snprintf(o.err, sizeof(o.err), "%s: could not start a process to test it: %s",
		    name, strerror(j->nostart));
		o.rc = EXIT_FAIL;
	} else if (!WIFEXITED(j->status) || WEXITSTATUS(j->status) != 0 ||
	    res->len < sizeof(o)) {
		if (WIFSIGNALED(j->status))
			snprintf(o.err, sizeof(o.err), "%s: the process testing it was killed by "
			    "signal %d (%s); nothing of it is counted", name,
			    WTERMSIG(j->status), strsignal(WTERMSIG(j->status)));
		else
			snprintf(o.err, sizeof(o.err), "%s: the process testing it ended (exit "
			    "status %d) before reporting; nothing of it is counted", name,
			    WIFEXITED(j->status) ? WEXITSTATUS(j->status) : -1);
		o.rc = EXIT_FAIL;
	} else {
		memcpy(&o, res->p, sizeof(o));
		o.err[sizeof(o.err) - 1] = '\0';
		fwrite(res->p + sizeof(o), 1, res->len - sizeof(o), stdout);
	}
	if (o.err[0] != '\0')
		print_error(path, o.err);
	tally(&o, pass, fail, status);
}

/* Returns 0, or the signal that interrupted the run (the workers are then gone). */
static int
test_parallel(char **paths, int n, int njobs, const char *config, int raw, int *pass,
    int *fail, int *status)
{
	struct job *jobs = calloc((size_t)n, sizeof(*jobs));
	struct pollfd *pfd = calloc(2 * (size_t)njobs + 1, sizeof(*pfd));
	int *who = calloc(2 * (size_t)njobs + 1, sizeof(*who));  /* pfd[k] is job who[k] / 2's
	                                                          * pipe who[k] % 2 */
	int next = 0, printed = 0, running = 0, throttled = 0, sig = 0, nomem = 0;

	if (jobs == NULL || pfd == NULL || who == NULL || pipe(sig_pipe) != 0) {
		free(jobs);
		free(pfd);
		free(who);
		/* no room for workers: test them here, one after the other */
		test_here(paths, n, config, raw, pass, fail, status);
		return 0;
	}
	for (int i = 0; i < n; i++)
		jobs[i].fd[0] = jobs[i].fd[1] = -1;
	/* a burst of signals must not block the handler on a full pipe */
	fcntl(sig_pipe[1], F_SETFL, fcntl(sig_pipe[1], F_GETFL) | O_NONBLOCK);
	got_signal = 0;
	signals_catch();
	while (printed < n && !nomem) {
		int np = 0, pr;

		while (!throttled && running < njobs && next < n &&
		    next - printed < AHEAD_PER_JOB * njobs && !got_signal) {
			if (job_start(jobs, n, next, paths, config, raw) == 0) {
				running++;
			} else if (running > 0) {
				/* out of processes or descriptors: wait for a worker to end */
				jobs[next].nostart = 0;
				throttled = 1;
				break;
			} else {
				jobs[next].done = 1;
			}
			next++;
		}
		if (got_signal)
			break;
		if (jobs[printed].done) {
			job_print(&jobs[printed], paths[printed], pass, fail, status);
			job_free(&jobs[printed]);
			printed++;
			continue;
		}
		pfd[np].fd = sig_pipe[0];
		pfd[np++].events = POLLIN;
		for (int i = printed; i < next; i++)
			for (int s = 0; s < 2; s++)
				if (jobs[i].pid > 0 && !jobs[i].done && jobs[i].fd[s] >= 0) {
					who[np] = 2 * i + s;
					pfd[np].fd = jobs[i].fd[s];
					pfd[np++].events = POLLIN;
				}
		pr = poll(pfd, (nfds_t)np, -1);
		if (got_signal)
			break;
		if (pr < 0)
			continue;
		for (int k = 1; k < np; k++) {
			struct job *j = &jobs[who[k] / 2];
			int s = who[k] % 2, r;

			if (pfd[k].revents == 0)
				continue;
			r = buf_read(j->fd[s], &j->b[s]);
			if (r < 0) {
				nomem = 1;
				break;
			}
			if (r > 0)
				continue;
			close(j->fd[s]);
			j->fd[s] = -1;
			if (j->fd[0] < 0 && j->fd[1] < 0) {
				/* both pipes at end of file: the worker has ended or is ending */
				while (waitpid(j->pid, &j->status, 0) < 0 && errno == EINTR)
					;
				j->done = 1;
				running--;
				throttled = 0;
			}
		}
	}
	sig = got_signal;
	if (nomem) {
		fflush(stdout);
		fprintf(stderr, "glovepup test: out of memory for the workers' output\n");
		*status = EXIT_FAIL;
	}
	jobs_kill(jobs, n);
	signals_restore();
	close(sig_pipe[0]);
	close(sig_pipe[1]);
	sig_pipe[0] = sig_pipe[1] = -1;
	free(jobs);
	free(pfd);
	free(who);
	return sig;
}

/* -j's value: a whole number from 1 to JOBS_MAX, else -1. */
static int
parse_jobs(const char *s)
{
	long v = 0;

	if (*s == '\0')
		return -1;
	for (; *s != '\0'; s++) {
		if (*s < '0' || *s > '9')
			return -1;
		v = 10 * v + (*s - '0');
		if (v > JOBS_MAX)
			return -1;
	}
	return v >= 1 ? (int)v : -1;
}

static int
default_jobs(void)
{
	long n = sysconf(_SC_NPROCESSORS_ONLN);

	return n < 1 ? 1 : n > JOBS_MAX ? JOBS_MAX : (int)n;
}

int
cmd_test(int argc, char **argv)
{
	static const struct option opts[] = {
		{ "config", required_argument, NULL, 'c' },
		{ "jobs", required_argument, NULL, 'j' },
		{ "raw", required_argument, NULL, 'R' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 }
	};
	const char *config = NULL;
	int c, raw = P5_RAW_DECODE, pass = 0, fail = 0, status = EXIT_OK, njobs = 0, n, sig = 0;

	while ((c = getopt_long(argc, argv, "c:j:h", opts, NULL)) != -1) {
		switch (c) {
		case 'c': config = optarg; break;
		case 'j':
			njobs = parse_jobs(optarg);
			if (njobs < 0) {
				cmd_warn(argv[0], "-j must be a whole number of processes from 1 to "
				    "%d, not '%s'", JOBS_MAX, optarg);
				return EXIT_USAGE;
			}
			break;
		case 'R':
			if (p5_raw_mode_parse(optarg, &raw) != 0) {
				cmd_warn(argv[0], "--raw must be decode or ignore, not '%s'", optarg);
				return EXIT_USAGE;
			}
			break;
		case 'h': usage(stdout); return EXIT_OK;
		default: usage(stderr); return EXIT_USAGE;
		}
	}
	if (optind >= argc) {
		cmd_warn(argv[0], "no trace given");
		usage(stderr);
		return EXIT_USAGE;
	}
	n = argc - optind;
	if (njobs == 0)
		njobs = default_jobs();
	if (njobs > n)
		njobs = n;
	if (njobs <= 1)
		test_here(argv + optind, n, config, raw, &pass, &fail, &status);
	else
		sig = test_parallel(argv + optind, n, njobs, config, raw, &pass, &fail, &status);
	if (sig != 0) {
		/* die of it, as one process would have: the reports so far are kept */
		fflush(stdout);
		signal(sig, SIG_DFL);
		raise(sig);
		return EXIT_FAIL;
	}
	printf("%d passed, %d failed%s\n", pass, fail, pass + fail == 0 ?
	    " (nothing was checked: no @expect lines)" : "");
	if (fflush(stdout) != 0)
		return EXIT_FAIL;
	return status;
}
