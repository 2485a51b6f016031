/* walkbench — the worker pool (pool.h).
 *
 * The pool waits for its own workers only: a caller may have children of
 * its own (a test harness, an MPI launcher's helpers, a previous pool's
 * stragglers), and wait() would reap them and lose their exit status.
 * Blocking on one worker's pid in turn would stall the pool behind its
 * slowest job, and a SIGCHLD handler would change the process's signal
 * set-up, which a library must not; so each worker holds the write end of
 * a pipe, which the kernel closes when it exits: the parent polls the
 * read ends and reaps the worker whose pipe ended, by its pid.  The same
 * pipe carries the worker's messages, each a 4-byte length and its bytes.
 */
#define _XOPEN_SOURCE 700 /* nftw */
#include "pool.h"

#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "stop.h"

/* In a worker: the write end of its pipe to the parent. */
static int to_parent = -1;

static void progress_bar(const char *what, int done, int total)
{
    const int width = 40, n = total ? done * width / total : width;
    fprintf(stderr, "\r[");
    for (int i = 0; i < width; ++i) fputc(i < n ? '#' : ' ', stderr);
    fprintf(stderr, "] %d/%d %s", done, total, what);
    if (done == total) fputc('\n', stderr);
    fflush(stderr);
}

/* A running worker: job k, its pid, the read end of its pipe, whether it
 * leads its own process group, the bytes of a message not yet whole, when
 * its time limit began (its start or its last message, monotonic
 * seconds) and whether the pool killed it for running past the limit. */
typedef struct worker {
    int k;
    pid_t pid;
    int fd, group;
    unsigned char *buf;
    size_t len, cap;
    double since;
    int timed_out;
} worker;

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

void wb_pool_why(const wb_pool_end *e, char *buf, size_t n)
{
    if (e->timed_out)
        snprintf(buf, n, "it ran for more than %g s without a result and was stopped (--unit-timeout)", e->limit);
    else if (e->signal)
        snprintf(buf, n, "its worker was killed by signal %d (%s)", e->signal, strsignal(e->signal));
    else if (e->status > 0)
        snprintf(buf, n, "its worker exited with status %d and no result", e->status);
    else
        snprintf(buf, n, "its worker left no result that could be read");
}

int wb_pool_send(const void *msg, size_t n)
{
    if (to_parent < 0 || n > UINT32_MAX) return -1;
    const uint32_t len = (uint32_t)n;
    const struct { const void *p; size_t n; } parts[2] = {{&len, sizeof len}, {msg, n}};
    for (int i = 0; i < 2; ++i)
        for (size_t off = 0; off < parts[i].n;) {
            const ssize_t w = write(to_parent, (const char *)parts[i].p + off, parts[i].n - off);
            if (w < 0 && errno == EINTR) continue;
            if (w <= 0) return -1;
            off += (size_t)w;
        }
    return 0;
}

/* Forks the worker of job k into *w; returns 0, or -1 if no process or
 * pipe could be made now. */
static int start(worker *w, int k, const char *tmp, const wb_pool_spec *s)
{
    int fds[2];
    if (pipe(fds) != 0) return -1;
    /* not inherited by whatever a job may exec */
    fcntl(fds[0], F_SETFD, FD_CLOEXEC);
    fcntl(fds[1], F_SETFD, FD_CLOEXEC);
    const int group = wb_stop_installed();
    fflush(NULL);
    const pid_t p = fork();
    if (p == 0) {
        if (group) setpgid(0, 0);
        wb_stop_child(); /* the parent stops this worker, by a signal */
        close(fds[0]);
        if (to_parent >= 0) close(to_parent); /* a nested pool's worker: its own pipe only */
        to_parent = fds[1];
        char path[4200];
        snprintf(path, sizeof path, "%s/%d", tmp, k);
        _exit(s->work(s->user, k, path) == 0 ? 0 : 3);
    }
    close(fds[1]); /* the worker's copy is now the only write end */
    if (p < 0) {
        close(fds[0]);
        return -1;
    }
    if (group) {
        setpgid(p, p); /* as the child does: whichever runs first */
        wb_stop_track(p);
    }
    *w = (worker){.k = k, .pid = p, .fd = fds[0], .group = group, .since = now_s()};
    return 0;
}

/* Reads what w's pipe holds now and hands each whole message over;
 * returns 1 at the pipe's end (the worker has exited), 0 otherwise. */
static int receive(worker *w, const wb_pool_spec *s)
{
    unsigned char chunk[65536];
    const ssize_t n = read(w->fd, chunk, sizeof chunk);
    if (n < 0) return errno == EINTR || errno == EAGAIN ? 0 : 1;
    if (n == 0) return 1;
    if (w->len + (size_t)n > w->cap) {
        size_t cap = w->cap ? w->cap : sizeof chunk;
        while (cap < w->len + (size_t)n) cap *= 2;
        unsigned char *b = realloc(w->buf, cap);
        if (!b) return 1; /* cannot hold it: as if the worker had gone */
        w->buf = b;
        w->cap = cap;
    }
    memcpy(w->buf + w->len, chunk, (size_t)n);
    w->len += (size_t)n;
    size_t off = 0;
    for (;;) {
        uint32_t m;
        if (w->len - off < sizeof m) break;
        memcpy(&m, w->buf + off, sizeof m);
        if (w->len - off - sizeof m < m) break;
        if (s->message) s->message(s->user, w->k, w->buf + off + sizeof m, m);
        off += sizeof m + m;
        w->since = now_s(); /* a part done: the limit starts again */
    }
    memmove(w->buf, w->buf + off, w->len - off);
    w->len -= off;
    return 0;
}

/* Reaps w, whose pipe has ended; *status as waitpid gives it. */
static int reap(worker *w, int *status)
{
    close(w->fd);
    free(w->buf);
    w->buf = NULL;
    pid_t p;
    do p = waitpid(w->pid, status, 0);
    while (p < 0 && errno == EINTR);
    if (w->group) wb_stop_untrack(w->pid);
    return p == w->pid ? 0 : -1;
}

static int remove_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw)
{
    (void)st, (void)flag, (void)ftw;
    remove(path);
    return 0;
}

/* A worker ended by one of these was interrupted, not failed. */
static int interrupting(int sig) { return sig == SIGINT || sig == SIGTERM || sig == SIGHUP; }

int wb_pool_run(const wb_pool_spec *s, wb_error *err)
{
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s/.work.XXXXXX", s->tmpdir_parent);
    if (!mkdtemp(tmp))
        return wb_fail(err, WB_ERR_IO, "%s: cannot create a temporary directory: %s", s->tmpdir_parent,
                       strerror(errno));
    const int workers = s->workers < 1 ? 1 : s->workers, n = s->n;
    worker *run = calloc((size_t)workers, sizeof *run);
    struct pollfd *pfd = calloc((size_t)workers, sizeof *pfd);
    if (!run || !pfd) {
        free(run);
        free(pfd);
        rmdir(tmp);
        return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    }
    int next = 0, running = 0, done = 0, lost = 0;
    if (s->progress) progress_bar(s->what, 0, n);
    while (done + lost < n && !wb_stop_requested()) {
        while (running < workers && next < n && start(&run[running], next, tmp, s) == 0) {
            next++;
            running++;
        }
        if (running <= 0) break; /* none could be started: give up */
        for (int i = 0; i < running; ++i) pfd[i] = (struct pollfd){.fd = run[i].fd, .events = POLLIN};
        /* a stop asked for between the loop's test and poll is seen within
         * the poll's timeout, and so is a worker past its limit */
        if (s->timeout > 0) {
            const double t = now_s();
            for (int i = 0; i < running; ++i)
                if (!run[i].timed_out && t - run[i].since > s->timeout) {
                    /* its process group: a nested pool's workers with it */
                    kill(run[i].group ? -run[i].pid : run[i].pid, SIGKILL);
                    run[i].timed_out = 1;
                }
        }
        const int ready = poll(pfd, (nfds_t)running, 250);
        if (ready < 0 && errno != EINTR) break;
        if (ready <= 0) continue;
        for (int i = running - 1; i >= 0; --i) {
            if (!(pfd[i].revents & (POLLIN | POLLHUP | POLLERR | POLLNVAL))) continue;
            if (!receive(&run[i], s)) continue; /* not the end */
            worker w = run[i];
            run[i] = run[--running];
            int status = 0;
            char path[4200];
            snprintf(path, sizeof path, "%s/%d", tmp, w.k);
            if (reap(&w, &status) != 0) { /* reaped by someone else: SIGCHLD ignored */
                unlink(path);
                lost++;
                continue;
            }
            const int sig = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
            if (interrupting(sig)) { /* stopped from elsewhere: no result */
                wb_stop_request(sig);
                unlink(path);
                continue;
            }
            done++;
            const wb_pool_end end = {.ok = !w.timed_out && WIFEXITED(status) && WEXITSTATUS(status) == 0,
                                     .signal = sig, .status = WIFEXITED(status) ? WEXITSTATUS(status) : -1,
                                     .timed_out = w.timed_out, .limit = s->timeout};
            s->collect(s->user, w.k, path, &end);
            unlink(path);
            if (s->progress) progress_bar(s->what, done, n);
        }
    }
    const int stopped = done + lost < n ? wb_stop_requested() : 0;
    if (stopped && s->progress) fputc('\n', stderr);
    /* stopped early: the workers still running are ours to end and reap,
     * their last messages received */
    for (int i = 0; i < running; ++i) {
        if (stopped) kill(run[i].group ? -run[i].pid : run[i].pid, SIGTERM);
        while (!receive(&run[i], s)) {}
        int status;
        reap(&run[i], &status);
    }
    free(run);
    free(pfd);
    nftw(tmp, remove_entry, 16, FTW_DEPTH | FTW_PHYS);
    if (stopped) return wb_fail(err, WB_ERR_STOPPED, "stopped by %s", wb_stop_name(stopped));
    return done == n ? WB_OK : wb_fail(err, WB_ERR_IO, "the worker pool stopped early");
}
