/* SPDX-License-Identifier: MIT */
/* test.c - `glovepup test FILE...`: replay each trace headless and check its @expect
 * lines (docs/trace-format.md §5).  Failures, then one line per file, then "N passed, M failed".
 * With -j N the traces run in up to N forked worker processes, trace after trace, and their
 * output is printed in the order of the operands, exactly as one process would print it. */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <getopt.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cmd/cmd.h"
#include "cmd/run.h"
#include "core/base/file.h"
#include "core/base/num.h"
#include "input/p5_trace.h"

/* Worker processes at most; each holds a socket and two pipes open in the parent. */
#define JOBS_MAX 256
/* Traces given out ahead of the first one not yet printed, per worker: bounds the memory
 * held when a slow trace comes first. */
#define AHEAD_PER_JOB 32

static void
usage(FILE *f)
{
	fprintf(f, "usage: glovepup test [-j N] [--raw decode|ignore] [--config FILE | --defaults] "
	    "TRACE...\n\n"
	    "Replay each trace headless and check its @expect assertions.\n"
	    "Exit status: 0 all passed, 1 an assertion failed, 2 a file could not be read or "
	    "parsed.\n"
	    "  -c, --config FILE  configuration file instead of the glovepup.conf search\n"
	    "  --defaults         the built-in defaults only: no configuration file is read\n"
	    "                     (each trace's @config lines still apply)\n"
	    "  -j, --jobs N       test up to N traces at once (1 to %d; default: the number\n"
	    "                     of online processors); the output is the same for any N\n"
	    "  --raw MODE         raw P5 lines: decode (default) or ignore them\n"
	    "  -h, --help         this text\n"
	    "A directory stands for the *.trace files in it, in name order.  Which\n"
	    "configuration was used goes to standard error, before the summary line.\n", JOBS_MAX);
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
		char got[REPLAY_GOT_MAX];

		if (res->failed)
			fprintf(out, "%s:%d: t=%.3f: expected %s, got %s\n", name,
			    tr->assert[i].line, res->t, tr->assert[i].text,
			    replay_got(&r->rp, i, got, sizeof(got)));
		else if (replay_checked(&r->rp, i) == 0)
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

/* --- parallel: a pool of forked workers ----------------------------------------------
 * Each worker is sent trace numbers over a socket, one at a time, and tests them in turn
 * as the sequential loop does (its memory reused from trace to trace, so a worker costs
 * one fork, not one a trace).  For each trace it writes its struct outcome and report
 * lines to a result pipe; its standard error (the model's warnings) goes to a second pipe,
 * closed off for the trace by a NUL byte, which no message holds (they are escaped).  The
 * parent reads both as they come and, for each trace in operand order, replays them as one
 * process writes them: standard error, then the message of a trace that could not be
 * loaded, then the report.  Processes rather than threads: the core keeps no shared
 * state, but the report goes through stdio, and a worker that crashes takes only its
 * trace with it. */

struct buf {
	char *p;
	size_t len, cap;
};

/* What the parent holds of one trace until it is printed. */
struct result {
	int state;              /* 0 waiting, 1 with a worker, 2 finished */
	struct outcome o;
	struct buf out, err;    /* its report lines, its standard error */
	int died;               /* its worker died testing it; status is the wait status */
	int status;
	int nostart;            /* no worker could be started for it: errno */
};

/* A worker is given its next trace while it tests one, so it never waits for the parent
 * to be scheduled between two (on a busy machine that wait outweighed the work). */
#define QUEUE 2

struct worker {
	pid_t pid;              /* 0: none */
	int cmd;                /* socket: trace numbers go to the worker */
	int fd[2];              /* result pipe, standard error pipe; -1 at end of file */
	struct buf res;         /* result bytes not yet taken apart */
	int job[QUEUE];         /* the traces given to it, the one it tests first */
	int njob;
	int got_res, got_err;   /* of those, from the first, how many results and ends of
	                         * standard error are in */
};

/* The header of a result: the outcome, then len bytes of report lines. */
struct result_head {
	struct outcome o;
	size_t len;
};

static int sig_pipe[2] = { -1, -1 };
static volatile sig_atomic_t got_signal;

static void
on_signal(int sig)
{
	int saved_errno = errno;
	char c = 0;

	got_signal = sig;
	if (write(sig_pipe[1], &c, 1) < 0) {
		/* the pipe is full: poll wakes already */
	}
	errno = saved_errno;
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


/* 0 when all n bytes came, 1 at end of file before any, -1 otherwise */
static int
read_all(int fd, void *p, size_t n)
{
	char *c = p;
	size_t got = 0;

	while (got < n) {
		ssize_t r = read(fd, c + got, n - got);

		if (r < 0 && errno == EINTR)
			continue;
		if (r <= 0)
			return got == 0 && r == 0 ? 1 : -1;
		got += (size_t)r;
	}
	return 0;
}

static int
buf_add(struct buf *b, const char *p, size_t n)
{
	if (n == 0)
		return 0;       /* b->p may still be NULL, which memcpy must not see */
	if (b->cap - b->len < n) {
		size_t cap = b->cap < 4096 ? 4096 : b->cap;
		char *q;

		while (cap - b->len < n)
			cap *= 2;
		q = realloc(b->p, cap);
		if (q == NULL)
			return -1;
		b->p = q;
		b->cap = cap;
	}
	memcpy(b->p + b->len, p, n);
	b->len += n;
	return 0;
}

static void
buf_free(struct buf *b)
{
	free(b->p);
	b->p = NULL;
	b->len = b->cap = 0;
}

/* The worker's loop: never returns.  Exit status 0 when the parent closed the socket. */
static void
worker_loop(char **paths, int n, const char *config, int raw, int cmd, int res)
{
	int i, rc;

	while ((rc = read_all(cmd, &i, sizeof(i))) == 0) {
		struct result_head h;
		char *text = NULL;
		FILE *mem;

		/* all of it, padding too: the whole struct goes down the pipe (valgrind) */
		memset(&h, 0, sizeof(h));
		/* zeroed: the padding of h goes down the pipe too (valgrind: uninitialised) */
		memset(&h, 0, sizeof(h));
		if (i < 0 || i >= n || (mem = open_memstream(&text, &h.len)) == NULL)
			_exit(3);
		test_one(paths[i], config, raw, mem, &h.o);
		if (fclose(mem) != 0)
			_exit(3);
		/* the end of this trace's standard error, then its result */
		if (gp_write_all(STDERR_FILENO, "", 1, NULL) != 0 ||
		    gp_write_all(res, &h, sizeof(h), NULL) != 0 ||
		    gp_write_all(res, text, h.len, NULL) != 0)
			_exit(3);
		free(text);
	}
	_exit(rc == 1 ? 0 : 3);
}

static void
close_fd(int *fd)
{
	if (*fd >= 0)
		close(*fd);
	*fd = -1;
}

/* Start worker w; 0, or an errno. */
static int
worker_start(struct worker *ws, int nw, int w, char **paths, int n, const char *config,
    int raw)
{
	struct worker *x = &ws[w];
	int sv[2], res[2], err[2], e;
	sigset_t all, old;

	if (socketpair(AF_UNIX, SOCK_STREAM, 0, sv) != 0)
		return errno;
	if (pipe(res) != 0) {
		e = errno;
		close(sv[0]);
		close(sv[1]);
		return e;
	}
	if (pipe(err) != 0) {
		e = errno;
		close(sv[0]);
		close(sv[1]);
		close(res[0]);
		close(res[1]);
		return e;
	}
	/* signals stay blocked until the worker has the dispositions it should have */
	sigfillset(&all);
	sigprocmask(SIG_BLOCK, &all, &old);
	x->pid = fork();
	if (x->pid == 0) {
		/* the other workers' ends: held here, they would keep a worker from seeing
		 * the end of its socket */
		for (int k = 0; k < nw; k++) {
			if (k == w)
				continue;
			close_fd(&ws[k].cmd);
			close_fd(&ws[k].fd[0]);
			close_fd(&ws[k].fd[1]);
		}
		close_fd(&sig_pipe[0]);
		close_fd(&sig_pipe[1]);
		signals_restore();
		sigprocmask(SIG_SETMASK, &old, NULL);
		close(sv[0]);
		close(res[0]);
		close(err[0]);
		if (dup2(err[1], STDERR_FILENO) < 0)
			_exit(3);
		close(err[1]);
		worker_loop(paths, n, config, raw, sv[1], res[1]);
	}
	e = x->pid < 0 ? errno : 0;
	sigprocmask(SIG_SETMASK, &old, NULL);
	close(sv[1]);
	close(res[1]);
	close(err[1]);
	if (x->pid < 0) {
		x->pid = 0;
		close(sv[0]);
		close(res[0]);
		close(err[0]);
		return e;
	}
	x->cmd = sv[0];
	x->fd[0] = res[0];
	x->fd[1] = err[0];
	x->njob = x->got_res = x->got_err = 0;
	x->res.len = 0;
	return 0;
}

/* Give trace i to worker x; 0, or -1 when the worker is gone. */
static int
worker_give(struct worker *x, int i)
{
	ssize_t s;

	do
		s = send(x->cmd, &i, sizeof(i), MSG_NOSIGNAL);
	while (s < 0 && errno == EINTR);
	if (s != (ssize_t)sizeof(i)) {
		/* it died: its pipes' end of file tells the rest */
		close_fd(&x->cmd);
		return -1;
	}
	x->job[x->njob++] = i;
	return 0;
}

/* Traces handed back untested, by a worker that died with them queued. */
struct pending {
	int *i;
	int n;
};

/* A worker's pipes are both at end of file: reap it.  The trace it was testing is an
 * error; the one queued behind it goes back to be given to another. */
static void
worker_reap(struct worker *x, struct result *rs, struct pending *pd)
{
	int st;

	close_fd(&x->cmd);
	close_fd(&x->fd[0]);
	close_fd(&x->fd[1]);
	while (waitpid(x->pid, &st, 0) < 0 && errno == EINTR)
		;
	for (int k = 0; k < x->njob; k++) {
		struct result *r = &rs[x->job[k]];

		if (k == 0) {
			r->died = 1;
			r->status = st;
			r->state = 2;
		} else {
			buf_free(&r->out);
			buf_free(&r->err);
			r->state = 0;
			pd->i[pd->n++] = x->job[k];
		}
	}
	x->pid = 0;
	x->njob = x->got_res = x->got_err = 0;
	buf_free(&x->res);
}

/* Take the complete results out of x->res, and finish each trace whose result and end of
 * standard error are both in. */
static void
worker_check(struct worker *x, struct result *rs)
{
	struct result_head h;

	while (x->got_res < x->njob && x->res.len >= sizeof(h)) {
		struct result *r = &rs[x->job[x->got_res]];
		size_t whole;

		memcpy(&h, x->res.p, sizeof(h));
		whole = sizeof(h) + h.len;
		if (x->res.len < whole)
			break;
		r->o = h.o;
		r->o.err[sizeof(r->o.err) - 1] = '\0';
		if (buf_add(&r->out, x->res.p + sizeof(h), h.len) != 0)
			r->nostart = ENOMEM;
		memmove(x->res.p, x->res.p + whole, x->res.len - whole);
		x->res.len -= whole;
		x->got_res++;
	}
	while (x->njob > 0 && x->got_res > 0 && x->got_err > 0) {
		rs[x->job[0]].state = 2;
		for (int k = 1; k < x->njob; k++)
			x->job[k - 1] = x->job[k];
		x->njob--;
		x->got_res--;
		x->got_err--;
	}
}

/* Read what pipe s of worker x has; at the end of both pipes the worker is reaped. */
static void
worker_read(struct worker *x, int s, struct result *rs, struct pending *pd)
{
	char chunk[16384];
	ssize_t r;

	do
		r = read(x->fd[s], chunk, sizeof(chunk));
	while (r < 0 && errno == EINTR);
	if (r <= 0) {
		close_fd(&x->fd[s]);
		if (x->fd[0] < 0 && x->fd[1] < 0)
			worker_reap(x, rs, pd);
		return;
	}
	if (s == 0) {
		if (buf_add(&x->res, chunk, (size_t)r) != 0 && x->njob > 0)
			rs[x->job[0]].nostart = ENOMEM;
	} else {
		/* each NUL ends the standard error of the next trace in the queue */
		for (const char *c = chunk, *end = chunk + r; c < end; ) {
			const char *nul = memchr(c, '\0', (size_t)(end - c));
			size_t k = nul != NULL ? (size_t)(nul - c) : (size_t)(end - c);

			if (x->got_err >= x->njob)
				fwrite(c, 1, k, stderr);    /* not a trace's: keep it anyway */
			else if (buf_add(&rs[x->job[x->got_err]].err, c, k) != 0)
				rs[x->job[x->got_err]].nostart = ENOMEM;
			if (nul != NULL && x->got_err < x->njob)
				x->got_err++;
			c += k + (nul != NULL);
		}
	}
	worker_check(x, rs);
}

/* Print one finished trace as test_here would have. */
static void
result_print(struct result *r, const char *path, int *pass, int *fail, int *status)
{
	char name[4 * GP_ERR_FILE_MAX];

	quoted_name(name, sizeof(name), path);
	fwrite(r->err.p != NULL ? r->err.p : "", 1, r->err.len, stderr);
	if (r->nostart != 0) {
		memset(&r->o, 0, sizeof(r->o));
		snprintf(r->o.err, sizeof(r->o.err), "%s: could not be tested: %s", name,
		    strerror(r->nostart));
		r->o.rc = EXIT_FAIL;
	} else if (r->died) {
		memset(&r->o, 0, sizeof(r->o));
		if (WIFSIGNALED(r->status))
			snprintf(r->o.err, sizeof(r->o.err), "%s: the process testing it was "
			    "killed by signal %d (%s); nothing of it is counted", name,
			    WTERMSIG(r->status), strsignal(WTERMSIG(r->status)));
		else
			snprintf(r->o.err, sizeof(r->o.err), "%s: the process testing it ended "
			    "(exit status %d) before reporting; nothing of it is counted", name,
			    WIFEXITED(r->status) ? WEXITSTATUS(r->status) : -1);
		r->o.rc = EXIT_FAIL;
	} else {
		fwrite(r->out.p != NULL ? r->out.p : "", 1, r->out.len, stdout);
	}
	if (r->o.err[0] != '\0')
		print_error(path, r->o.err);
	tally(&r->o, pass, fail, status);
	buf_free(&r->out);
	buf_free(&r->err);
}

/* Returns 0, or the signal that interrupted the run (the workers are then gone). */
static int
test_parallel(char **paths, int n, int nw, const char *config, int raw, int *pass,
    int *fail, int *status)
{
	struct result *rs = calloc((size_t)n, sizeof(*rs));
	struct worker *ws = calloc((size_t)nw, sizeof(*ws));
	struct pollfd *pfd = calloc(2 * (size_t)nw + 1, sizeof(*pfd));
	int *who = calloc(2 * (size_t)nw + 1, sizeof(*who));  /* pfd[k]: worker who[k] / 2's
	                                                      * pipe who[k] % 2 */
	struct pending pd = { calloc(QUEUE * (size_t)nw, sizeof(int)), 0 };
	int next = 0, printed = 0, sig;

	if (rs == NULL || ws == NULL || pfd == NULL || who == NULL || pd.i == NULL ||
	    pipe(sig_pipe) != 0) {
		free(rs);
		free(ws);
		free(pfd);
		free(who);
		free(pd.i);
		/* no room for workers: test the traces here, one after the other */
		test_here(paths, n, config, raw, pass, fail, status);
		return 0;
	}
	for (int w = 0; w < nw; w++)
		ws[w].cmd = ws[w].fd[0] = ws[w].fd[1] = -1;
	/* a burst of signals must not block the handler on a full pipe */
	fcntl(sig_pipe[1], F_SETFL, fcntl(sig_pipe[1], F_GETFL) | O_NONBLOCK);
	got_signal = 0;
	signals_catch();
	while (printed < n && !got_signal) {
		int np = 0, alive = 0, e = 0;

		if (rs[printed].state == 2) {
			result_print(&rs[printed], paths[printed], pass, fail, status);
			printed++;
			continue;
		}
		for (int w = 0; w < nw; w++) {
			struct worker *x = &ws[w];

			if (x->pid == 0 && (next < n || pd.n > 0))
				e = worker_start(ws, nw, w, paths, n, config, raw);
			if (x->pid == 0)
				continue;
			alive++;
			while (x->njob < QUEUE && x->cmd >= 0) {
				int i;

				if (pd.n > 0)
					i = pd.i[pd.n - 1];
				else if (next < n && next - printed < AHEAD_PER_JOB * nw)
					i = next;
				else
					break;
				if (worker_give(x, i) != 0)
					break;
				rs[i].state = 1;
				if (pd.n > 0 && i == pd.i[pd.n - 1])
					pd.n--;
				else
					next++;
			}
		}
		if (alive == 0 && (next < n || pd.n > 0)) {
			/* not one worker can be started: the next trace is not tested */
			int i = pd.n > 0 ? pd.i[--pd.n] : next++;

			rs[i].nostart = e != 0 ? e : EAGAIN;
			rs[i].state = 2;
			continue;
		}
		pfd[np].fd = sig_pipe[0];
		pfd[np++].events = POLLIN;
		for (int w = 0; w < nw; w++)
			for (int s = 0; s < 2; s++)
				if (ws[w].pid > 0 && ws[w].fd[s] >= 0) {
					who[np] = 2 * w + s;
					pfd[np].fd = ws[w].fd[s];
					pfd[np++].events = POLLIN;
				}
		if (poll(pfd, (nfds_t)np, -1) < 0 || got_signal)
			continue;
		for (int k = 1; k < np; k++)
			if (pfd[k].revents != 0 && ws[who[k] / 2].pid > 0)
				worker_read(&ws[who[k] / 2], who[k] % 2, rs, &pd);
	}
	sig = got_signal;
	/* the end (the workers are idle and leave when their socket closes) or a signal */
	for (int w = 0; w < nw; w++) {
		if (ws[w].pid > 0 && (sig != 0 || ws[w].njob > 0))
			kill(ws[w].pid, SIGKILL);
		close_fd(&ws[w].cmd);
	}
	for (int w = 0; w < nw; w++)
		if (ws[w].pid > 0)
			worker_reap(&ws[w], rs, &pd);
	for (int i = 0; i < n; i++) {
		buf_free(&rs[i].out);
		buf_free(&rs[i].err);
	}
	signals_restore();
	close_fd(&sig_pipe[0]);
	close_fd(&sig_pipe[1]);
	free(rs);
	free(ws);
	free(pfd);
	free(who);
	free(pd.i);
	return sig;
}

/* -j's value: a whole number from 1 to JOBS_MAX, else -1. */
static int
parse_jobs(const char *s)
{
	double v;

	if (num_parse_str(s, &v) != NUM_OK || v < 1.0 || v > JOBS_MAX || v != (int)v)
		return -1;
	return (int)v;
}

/* The traces to test (expand_operands): the operands, a directory replaced by the *.trace
 * entries in it (not its subdirectories), sorted bytewise so the order does not depend on
 * the locale or the file system.  A directory without one is refused, before anything is
 * tested (no traces from it would read as a pass); an operand that is not a directory is
 * kept as it is, and test_one reports what is wrong with it.  expand_operands returns the
 * number of paths, or -1 with *status EXIT_USAGE (an empty or unreadable directory: the
 * message is printed) or EXIT_FAIL (out of memory). */
struct paths {
	char **p;
	int n, cap;
};

static int
paths_add(struct paths *ps, char *path)
{
	if (path == NULL)
		return -1;
	if (ps->n == ps->cap) {
		int cap = ps->cap > 0 ? 2 * ps->cap : 64;
		char **q = realloc(ps->p, (size_t)cap * sizeof(*q));

		if (q == NULL) {
			free(path);
			return -1;
		}
		ps->p = q;
		ps->cap = cap;
	}
	ps->p[ps->n++] = path;
	return 0;
}

static void
paths_free(struct paths *ps)
{
	for (int i = 0; i < ps->n; i++)
		free(ps->p[i]);
	free(ps->p);
}

static int
cmp_name(const void *a, const void *b)
{
	return strcmp(*(char *const *)a, *(char *const *)b);
}

static char *
join(const char *dir, const char *name)
{
	size_t dl = strlen(dir), nl = strlen(name);
	int slash = dl > 0 && dir[dl - 1] != '/';
	char *p = malloc(dl + slash + nl + 1);

	if (p != NULL) {
		memcpy(p, dir, dl);
		if (slash)
			p[dl] = '/';
		memcpy(p + dl + slash, name, nl + 1);
	}
	return p;
}

/* Add dir's *.trace files, sorted; 0, 1 when it has none, -1 on an error (printed unless
 * out of memory: *oom). */
static int
add_dir(struct paths *ps, const char *name, const char *dir, int *oom)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	int first = ps->n;

	if (d == NULL) {
		cmd_warn(name, "%s: %s", dir, strerror(errno));
		return -1;
	}
	while ((e = readdir(d)) != NULL) {
		size_t len = strlen(e->d_name);
		struct stat st;
		char *p;

		if (len <= 6 || strcmp(e->d_name + len - 6, ".trace") != 0)
			continue;
		p = join(dir, e->d_name);
		if (p != NULL && stat(p, &st) == 0 && S_ISDIR(st.st_mode)) {
			free(p);    /* a directory named x.trace is not a trace */
			continue;
		}
		if (paths_add(ps, p) != 0) {    /* p NULL too: out of memory */
			*oom = 1;
			break;
		}
	}
	closedir(d);
	if (*oom)
		return -1;
	if (ps->n == first)
		return 1;   /* (and ps->p may still be NULL: no qsort of nothing) */
	qsort(ps->p + first, (size_t)(ps->n - first), sizeof(*ps->p), cmp_name);
	return 0;
}

static int
expand_operands(const char *name, char **args, int n, struct paths *ps, int *status)
{
	int oom = 0, bad = 0;

	memset(ps, 0, sizeof(*ps));
	for (int i = 0; i < n && !oom; i++) {
		struct stat st;
		int rc;

		if (stat(args[i], &st) != 0 || !S_ISDIR(st.st_mode)) {
			if (paths_add(ps, strdup(args[i])) != 0)
				oom = 1;
			continue;
		}
		rc = add_dir(ps, name, args[i], &oom);
		if (rc == 1)
			cmd_warn(name, "%s: a directory with no *.trace file in it", args[i]);
		if (rc != 0)
			bad = 1;
	}
	if (oom)
		cmd_warn(name, "out of memory");
	if (oom || bad) {
		*status = oom ? EXIT_FAIL : EXIT_USAGE;
		paths_free(ps);
		return -1;
	}
	return ps->n;
}

/* Say on standard error which configuration the traces ran with: the assertions of a
 * trace written against the defaults fail under a user's calibration, and the summary
 * alone would not say why. */
static void
config_note(const char *config)
{
	char path[CFG_PATH_MAX], shown[4 * CFG_PATH_MAX];

	if (config == run_config_defaults) {
		fprintf(stderr, "glovepup test: configuration: the built-in defaults (--defaults), "
		    "no file read\n");
		return;
	}
	if (config != NULL) {
		gp_escape(shown, sizeof(shown), config, strlen(config), strlen(config));
		fprintf(stderr, "glovepup test: configuration: %s (--config)\n", shown);
		return;
	}
	if (config_find(NULL, path, sizeof(path)) == GP_OK && path[0] != '\0') {
		gp_escape(shown, sizeof(shown), path, strlen(path), strlen(path));
		fprintf(stderr, "glovepup test: configuration: %s (use --defaults for the "
		    "built-in ones)\n", shown);
	} else if (config_save_path(NULL, path, sizeof(path)) == GP_OK && path[0] != '\0') {
		gp_escape(shown, sizeof(shown), path, strlen(path), strlen(path));
		fprintf(stderr, "glovepup test: configuration: the built-in defaults (no %s)\n",
		    shown);
	} else {
		fprintf(stderr, "glovepup test: configuration: the built-in defaults\n");
	}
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
		{ "defaults", no_argument, NULL, 'D' },
		{ "jobs", required_argument, NULL, 'j' },
		{ "raw", required_argument, NULL, 'R' },
		{ "help", no_argument, NULL, 'h' },
		{ NULL, 0, NULL, 0 }
	};
	const char *config = NULL;
	struct paths ps;
	int c, raw = P5_RAW_DECODE, pass = 0, fail = 0, status = EXIT_OK, njobs = 0, n, sig = 0;
	int defaults = 0;

	while ((c = cmd_getopt(argc, argv, "c:j:h", opts)) != -1) {
		switch (c) {
		case 'c': config = optarg; break;
		case 'D': defaults = 1; break;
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
		default: return EXIT_USAGE;
		}
	}
	if (defaults && config != NULL) {
		cmd_warn(argv[0], "--defaults and --config exclude each other");
		return EXIT_USAGE;
	}
	if (defaults)
		config = run_config_defaults;
	if (optind >= argc)
		return cmd_usage_error(argv[0], "a trace file or directory is needed");
	if ((n = expand_operands(argv[0], argv + optind, argc - optind, &ps, &status)) < 0)
		return status;
	if (njobs == 0)
		njobs = default_jobs();
	if (njobs > n)
		njobs = n;
	if (njobs <= 1)
		test_here(ps.p, n, config, raw, &pass, &fail, &status);
	else
		sig = test_parallel(ps.p, n, njobs, config, raw, &pass, &fail, &status);
	paths_free(&ps);
	if (sig != 0) {
		/* die of it, as one process would have: the reports so far are kept */
		fflush(stdout);
		signal(sig, SIG_DFL);
		raise(sig);
		return EXIT_FAIL;
	}
	fflush(stdout);
	config_note(config);
	/* after an error nothing was checked because a trace was unusable, not for want of
	 * @expect lines */
	printf("%d passed, %d failed%s\n", pass, fail, pass + fail != 0 ? "" :
	    status != EXIT_OK ? " (nothing was checked: see the errors above)" :
	    " (nothing was checked: no @expect lines)");
	if (fflush(stdout) != 0)
		return EXIT_FAIL;
	return status;
}
