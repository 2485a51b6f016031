/* walkbench — the worker pool (pool.h). */
#include "pool.h"

#include <errno.h>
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

int wb_pool_run(int n, int workers, const char *tmpdir_parent, int progress, const char *what,
                wb_pool_work work, wb_pool_collect collect, void *user, wb_error *err)
{
    char tmp[4096];
    snprintf(tmp, sizeof tmp, "%s/.work.XXXXXX", tmpdir_parent);
    if (!mkdtemp(tmp))
        return wb_fail(err, WB_ERR_IO, "%s: cannot create a temporary directory: %s", tmpdir_parent, strerror(errno));
    pid_t *pid = calloc((size_t)(n > 0 ? n : 1), sizeof *pid);
    if (!pid) {
        rmdir(tmp);
        return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    }
    int next = 0, running = 0, done = 0;
    if (workers < 1) workers = 1;
    if (progress) progress_bar(what, 0, n);
    while (done < n) {
        while (running < workers && next < n) {
            fflush(NULL);
            const pid_t p = fork();
            if (p == 0) {
                char path[4200];
                snprintf(path, sizeof path, "%s/%d", tmp, next);
                _exit(work(user, next, path) == 0 ? 0 : 3);
            }
            if (p < 0) break; /* no more processes now: wait for one */
            pid[next++] = p;
            running++;
        }
        int status = 0;
        const pid_t p = wait(&status);
        if (p < 0) {
            if (errno == EINTR) continue;
            break;
        }
        int k = 0;
        while (k < next && pid[k] != p) ++k;
        if (k == next) continue;
        running--;
        done++;
        char path[4200];
        snprintf(path, sizeof path, "%s/%d", tmp, k);
        const int ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
        collect(user, k, path, ok, WIFSIGNALED(status) ? WTERMSIG(status) : 0);
        unlink(path);
        if (progress) progress_bar(what, done, n);
    }
    free(pid);
    rmdir(tmp);
    return done == n ? WB_OK : wb_fail(err, WB_ERR_IO, "the worker pool stopped early");
}
