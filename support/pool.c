/* walkbench — the worker pool (pool.h).
 *
 * The pool waits for its own workers only: a caller may have children of
 * its own (a test harness, an MPI launcher's helpers, a previous pool's
 * stragglers), and wait() would reap them and lose their exit status.
 * Blocking on one worker's pid in turn would stall the pool behind its
 * slowest job, and a SIGCHLD handler or a process group would change the
 * process's signal set-up, which a library must not; so each worker holds
 * the write end of a pipe, which the kernel closes when it exits: the
 * parent polls the read ends and reaps the worker whose pipe ended, by its
 * pid.
 */
#include "pool.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

static void progress_bar(const char *what, int done, int total)
{
    const int width = 40, n = total ? done * width / total : width;
    fprintf(stderr, "\r[");
    for (int i = 0; i < width; ++i) fputc(i < n ? '#' : ' ', stderr);
    fprintf(stderr, "] %d/%d %s", done, total, what);
    if (done == total) fputc('\n', stderr);
    fflush(stderr);
}

/* A running worker: job k, its pid and the read end of its pipe. */
typedef struct worker {
    int k;
    pid_t pid;
    int fd;
} worker;

/* Forks the worker of job k into *w; returns 0, or -1 if no process or
 * pipe could be made now. */
static int start(worker *w, int k, const char *tmp, wb_pool_work work, void *user)
{
    int fds[2];
    if (pipe(fds) != 0) return -1;
    /* not inherited by whatever a job may exec */
    fcntl(fds[0], F_SETFD, FD_CLOEXEC);
    fcntl(fds[1], F_SETFD, FD_CLOEXEC);
    fflush(NULL);
    const pid_t p = fork();
    if (p == 0) {
        close(fds[0]);
        char path[4200];
        snprintf(path, sizeof path, "%s/%d", tmp, k);
        _exit(work(user, k, path) == 0 ? 0 : 3);
    }
    close(fds[1]); /* the worker's copy is now the only write end */
    if (p < 0) {
        close(fds[0]);
        return -1;
    }
    *w = (worker){k, p, fds[0]};
    return 0;
}

/* Reaps w, whose pipe has ended; *status as waitpid gives it. */
static int reap(const worker *w, int *status)
{
    close(w->fd);
    pid_t p;
    do p = waitpid(w->pid, status, 0);
    while (p < 0 && errno == EINTR);
    return p == w->pid ? 0 : -1;
}

int wb_pool_run(int n, int workers, const char *tmpdir_parent, int progress, const char *what,
                wb_pool_work work, wb_pool_collect collect, void *user, wb_error *err)
{
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s/.work.XXXXXX", tmpdir_parent);
    if (!mkdtemp(tmp))
        return wb_fail(err, WB_ERR_IO, "%s: cannot create a temporary directory: %s", tmpdir_parent, strerror(errno));
    if (workers < 1) workers = 1;
    worker *run = calloc((size_t)workers, sizeof *run);
    struct pollfd *pfd = calloc((size_t)workers, sizeof *pfd);
    if (!run || !pfd) {
        free(run);
        free(pfd);
        rmdir(tmp);
        return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    }
    int next = 0, running = 0, done = 0, lost = 0;
    if (progress) progress_bar(what, 0, n);
    while (done + lost < n) {
        while (running < workers && next < n && start(&run[running], next, tmp, work, user) == 0) {
            next++;
            running++;
        }
        if (running <= 0) break; /* none could be started: give up */
        for (int i = 0; i < running; ++i) pfd[i] = (struct pollfd){.fd = run[i].fd, .events = POLLIN};
        if (poll(pfd, (nfds_t)running, -1) < 0) {
            if (errno == EINTR) continue;
            break;
        }
        for (int i = running - 1; i >= 0; --i) {
            if (!(pfd[i].revents & (POLLIN | POLLHUP | POLLERR | POLLNVAL))) continue;
            char c;
            if ((pfd[i].revents & POLLIN) && read(run[i].fd, &c, 1) > 0) continue; /* not the end */
            const worker w = run[i];
            run[i] = run[--running];
            int status = 0;
            char path[4200];
            snprintf(path, sizeof path, "%s/%d", tmp, w.k);
            if (reap(&w, &status) != 0) { /* reaped by someone else: SIGCHLD ignored */
                unlink(path);
                lost++;
                continue;
            }
            done++;
            const int ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
            collect(user, w.k, path, ok, WIFSIGNALED(status) ? WTERMSIG(status) : 0);
            unlink(path);
            if (progress) progress_bar(what, done, n);
        }
    }
    /* stopped early: the workers still running are ours to reap */
    for (int i = 0; i < running; ++i) {
        int status;
        reap(&run[i], &status);
        char path[4200];
        snprintf(path, sizeof path, "%s/%d", tmp, run[i].k);
        unlink(path);
    }
    free(run);
    free(pfd);
    rmdir(tmp);
    return done == n ? WB_OK : wb_fail(err, WB_ERR_IO, "the worker pool stopped early");
}
