/* Tests of the worker pool (support/pool.c): every job runs in its own
 * process and is collected once, with its result file, whatever the
 * number of workers; a crashed worker is reported with its signal; and
 * the pool waits for its own workers only, leaving the caller's other
 * children to the caller (issue 9, bug 6: it called wait(), which reaps
 * any child of the process). */
#include "test_util.h"

#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "pool.h"
#include "stop.h"

enum { NJOBS = 5 };

typedef struct seen {
    int collected[NJOBS];
    int value[NJOBS];   /* what the job's result file held, -1 if none */
    int ok[NJOBS], signal[NJOBS];
    int crash;          /* job that kills itself, -1 for none */
    long sleep_ms;      /* each job's duration */
} seen;

static int work(void *user, int k, const char *path)
{
    const seen *s = user;
    const struct timespec ts = {s->sleep_ms / 1000, (s->sleep_ms % 1000) * 1000000L};
    nanosleep(&ts, NULL);
    if (k == s->crash) raise(SIGKILL);
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    fprintf(f, "%d\n", 10 * k);
    return fclose(f) == 0 ? 0 : -1;
}

/* Job 0 at once, the others 20 s. */
static int slow_but_first(void *user, int k, const char *path)
{
    if (k > 0) sleep(20);
    return work(user, k, path);
}

static void collect(void *user, int k, const char *path, int ok, int signal)
{
    seen *s = user;
    s->collected[k]++;
    s->ok[k] = ok;
    s->signal[k] = signal;
    s->value[k] = -1;
    FILE *f = ok ? fopen(path, "r") : NULL;
    if (f) {
        if (fscanf(f, "%d", &s->value[k]) != 1) s->value[k] = -1;
        fclose(f);
    }
}

static void run_pool(seen *s, int workers)
{
    char dir[] = "/tmp/wb_test_pool_XXXXXX";
    assert_non_null(mkdtemp(dir));
    wb_error err = {{0}};
    const wb_pool_spec spec = {.n = NJOBS, .workers = workers, .tmpdir_parent = dir, .what = "jobs", .work = work,
                               .collect = collect, .user = s};
    assert_int_equal(wb_pool_run(&spec, &err), WB_OK);
    assert_int_equal(rmdir(dir), 0); /* the pool removed its own directory */
}

static void every_job_collected_once(void **state)
{
    (void)state;
    for (int workers = 1; workers <= 3; ++workers) {
        seen s = {.crash = -1, .sleep_ms = 10};
        run_pool(&s, workers);
        for (int k = 0; k < NJOBS; ++k) {
            assert_int_equal(s.collected[k], 1);
            assert_true(s.ok[k]);
            assert_int_equal(s.value[k], 10 * k);
        }
    }
}

static void crashed_worker_reported(void **state)
{
    (void)state;
    seen s = {.crash = 2, .sleep_ms = 0};
    run_pool(&s, 2);
    for (int k = 0; k < NJOBS; ++k) {
        assert_int_equal(s.collected[k], 1);
        assert_int_equal(s.ok[k], k != 2);
        assert_int_equal(s.signal[k], k == 2 ? SIGKILL : 0);
    }
}

/* The caller has a child of its own, already exited when the pool starts;
 * the pool must leave it to the caller's waitpid, exit status and all. */
static void other_children_left_alone(void **state)
{
    (void)state;
    const pid_t mine = fork();
    assert_true(mine >= 0);
    if (mine == 0) _exit(42);
    /* wait until it has exited, without reaping it */
    siginfo_t info;
    memset(&info, 0, sizeof info);
    assert_int_equal(waitid(P_PID, (id_t)mine, &info, WEXITED | WNOWAIT), 0);

    seen s = {.crash = -1, .sleep_ms = 50};
    run_pool(&s, 2);
    for (int k = 0; k < NJOBS; ++k) assert_int_equal(s.collected[k], 1);

    int status = 0;
    pid_t got;
    do got = waitpid(mine, &status, 0);
    while (got < 0 && errno == EINTR);
    if (got != mine) fail_msg("the caller's child was reaped by the pool (waitpid: %s)", strerror(errno));
    assert_true(WIFEXITED(status));
    assert_int_equal(WEXITSTATUS(status), 42);
}

/* Each job sends three messages while it runs; the parent receives them
 * in order, all before the job's collect. */
typedef struct chat {
    int got[NJOBS], collected[NJOBS], bad;
} chat;

static int chatty(void *user, int k, const char *path)
{
    (void)user, (void)path;
    for (int i = 0; i < 3; ++i) {
        int v[2000] = {k, i}; /* 8 kB: more than a pipe's atomic write */
        if (wb_pool_send(v, sizeof v) != 0) return -1;
    }
    return 0;
}

static void heard(void *user, int k, const void *msg, size_t n)
{
    chat *c = user;
    int v[2];
    memcpy(v, msg, sizeof v);
    if (n != 2000 * sizeof(int) || v[0] != k || v[1] != c->got[k] || c->collected[k]) c->bad = 1;
    c->got[k]++;
}

static void chat_collect(void *user, int k, const char *path, int ok, int signal)
{
    chat *c = user;
    (void)path, (void)signal;
    if (!ok) c->bad = 1;
    c->collected[k]++;
}

static void messages_in_order(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_pool_XXXXXX";
    assert_non_null(mkdtemp(dir));
    chat c;
    memset(&c, 0, sizeof c);
    wb_error err = {{0}};
    const wb_pool_spec spec = {.n = NJOBS, .workers = 2, .tmpdir_parent = dir, .what = "jobs", .work = chatty,
                               .collect = chat_collect, .message = heard, .user = &c};
    assert_int_equal(wb_pool_run(&spec, &err), WB_OK);
    assert_false(c.bad);
    for (int k = 0; k < NJOBS; ++k) {
        assert_int_equal(c.got[k], 3);
        assert_int_equal(c.collected[k], 1);
    }
    assert_int_equal(wb_pool_send("x", 1), -1); /* not in a worker */
    assert_int_equal(rmdir(dir), 0);
}

static void stop_soon(int sig)
{
    (void)sig;
    wb_stop_request(SIGTERM);
}

/* A stop request (here from an alarm, as a signal handler would make it):
 * the pool starts no more jobs, ends the running ones at once and returns
 * WB_ERR_STOPPED, having collected the job that had finished; its
 * temporary directory is gone. */
static void stop_request_ends_the_pool(void **state)
{
    (void)state;
    seen s = {.crash = -1, .sleep_ms = 0};
    char dir[] = "/tmp/wb_test_pool_XXXXXX";
    assert_non_null(mkdtemp(dir));
    signal(SIGALRM, stop_soon);
    alarm(1);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    wb_error err = {{0}};
    const wb_pool_spec spec = {.n = NJOBS, .workers = 2, .tmpdir_parent = dir, .what = "jobs", .work = slow_but_first,
                               .collect = collect, .user = &s};
    assert_int_equal(wb_pool_run(&spec, &err), WB_ERR_STOPPED);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    assert_non_null(strstr(err.msg, "SIGTERM"));
    assert_true(t1.tv_sec - t0.tv_sec < 5); /* the 20 s jobs were ended */
    assert_int_equal(s.collected[0], 1);
    assert_int_equal(s.value[0], 0);
    for (int k = 1; k < NJOBS; ++k) assert_int_equal(s.collected[k], 0);
    assert_int_equal(rmdir(dir), 0);
    signal(SIGALRM, SIG_DFL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_job_collected_once),
        cmocka_unit_test(crashed_worker_reported),
        cmocka_unit_test(other_children_left_alone),
        cmocka_unit_test(messages_in_order),
        cmocka_unit_test(stop_request_ends_the_pool), /* last: the request stays */
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
