/* Tests of the worker pool (support/pool.c): every job runs in its own
 * process and is collected once, with its result file, whatever the
 * number of workers; a crashed worker is reported with its signal; and
 * the pool waits for its own workers only, leaving the caller's other
 * children to the caller (it once called wait(), which reaps any child
 * of the process); a job past its time limit is killed.  And of the
 * journaled pool on it (support/jpool.c), as a build without MPI has it:
 * units resumed where their journal ends, a crash's parts lost (never
 * journaled) and computed again on resume, no MPI said so. */
#include "test_util.h"

#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "jpool.h"
#include "pool.h"
#include "stop.h"

enum { NJOBS = 5 };

typedef struct seen {
    int collected[NJOBS];
    int value[NJOBS];   /* what the job's result file held, -1 if none */
    int ok[NJOBS], signal[NJOBS], timed_out[NJOBS];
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

static void collect(void *user, int k, const char *path, const wb_pool_end *end)
{
    seen *s = user;
    s->collected[k]++;
    s->ok[k] = end->ok;
    s->signal[k] = end->signal;
    s->timed_out[k] = end->timed_out;
    s->value[k] = -1;
    FILE *f = end->ok ? fopen(path, "r") : NULL;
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

static void chat_collect(void *user, int k, const char *path, const wb_pool_end *end)
{
    chat *c = user;
    (void)path;
    if (!end->ok) c->bad = 1;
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

/* A job past the time limit (job 1 of 20 s, the limit 0.5 s) is killed
 * and collected as timed out, without a result, well before its 20 s;
 * the others are collected as ever. */
static void a_job_past_its_limit_is_killed(void **state)
{
    (void)state;
    seen s = {.crash = -1, .sleep_ms = 0};
    char dir[] = "/tmp/wb_test_pool_XXXXXX";
    assert_non_null(mkdtemp(dir));
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    wb_error err = {{0}};
    const wb_pool_spec spec = {.n = NJOBS, .workers = 2, .tmpdir_parent = dir, .what = "jobs",
                               .work = slow_but_first, .collect = collect, .user = &s, .timeout = 0.5};
    assert_int_equal(wb_pool_run(&spec, &err), WB_OK);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    assert_true(t1.tv_sec - t0.tv_sec < 10); /* four 20 s jobs, two at a time, ended at 0.5 s each */
    assert_true(s.ok[0] && !s.timed_out[0]);
    for (int k = 1; k < NJOBS; ++k) {
        assert_int_equal(s.collected[k], 1);
        assert_false(s.ok[k]);
        assert_true(s.timed_out[k]);
        assert_int_equal(s.signal[k], SIGKILL);
    }
    char why[200];
    wb_pool_why(&(wb_pool_end){.timed_out = 1, .signal = SIGKILL, .limit = 0.5}, why, sizeof why);
    assert_non_null(strstr(why, "more than 0.5 s"));
    wb_pool_why(&(wb_pool_end){.signal = SIGKILL, .status = -1}, why, sizeof why);
    assert_non_null(strstr(why, "killed by signal 9"));
    assert_int_equal(rmdir(dir), 0);
}

/* The limit is per message: a job that sends one every 0.1 s for 1.5 s is
 * not stopped by a limit of 0.6 s, which its whole run exceeds. */
static int steady(void *user, int k, const char *path)
{
    (void)user, (void)path;
    const struct timespec ts = {0, 100000000L};
    for (int i = 0; i < 15; ++i) {
        nanosleep(&ts, NULL);
        if (wb_pool_send(&k, sizeof k) != 0) return -1;
    }
    return 0;
}

static void the_limit_restarts_with_each_message(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_pool_XXXXXX";
    assert_non_null(mkdtemp(dir));
    chat c;
    memset(&c, 0, sizeof c);
    wb_error err = {{0}};
    const wb_pool_spec spec = {.n = 2, .workers = 2, .tmpdir_parent = dir, .what = "jobs", .work = steady,
                               .collect = chat_collect, .user = &c, .timeout = 0.6};
    assert_int_equal(wb_pool_run(&spec, &err), WB_OK);
    assert_false(c.bad); /* both ended well */
    assert_int_equal(c.collected[0] + c.collected[1], 2);
    assert_int_equal(rmdir(dir), 0);
}

/* ---- the journaled pool (jpool.h), as a build without MPI has it --------------------------
 * This program links support/jpool_nompi.c in place of jpool_mpi.c. */

enum { NU = 4, NP = 3 };

typedef struct book {
    int value[NU][NP]; /* each part's value: part_value, LOST for one without a result */
    char why[200];     /* the last lost part's why */
    int from[NU];      /* where each unit's work began, -1: not run */
    int start[NU];     /* unit_state: the value of the part a unit's next follows */
    int crash;         /* unit whose worker dies after its first part, -1: none */
    int files;         /* units of one file, else of NP messages */
    int bad;           /* a part out of order, or a resumed unit that did not follow on */
} book;

static int part_value(int k, int i) { return 10 * k + i + 1; }

static int jwork(void *user, int k, int from, const char *path)
{
    const book *b = user;
    if (b->files) {
        if (k == b->crash) raise(SIGKILL);
        FILE *f = fopen(path, "w");
        if (!f) return -1;
        fprintf(f, "%d\n", part_value(k, 0));
        return fclose(f) == 0 ? 0 : -1;
    }
    for (int i = from; i < NP; ++i) {
        /* each part says where its unit began and what it followed */
        const int msg[4] = {k, i, from, b->start[k]};
        if (wb_jpool_send(msg, sizeof msg) != 0) return -1;
        if (k == b->crash) raise(SIGKILL);
    }
    return 0;
}

static cJSON *part_entry(book *b, int k, int i, int v)
{
    b->value[k][i] = v;
    cJSON *u = cJSON_CreateObject();
    cJSON_AddNumberToObject(u, "unit", k);
    cJSON_AddNumberToObject(u, "part", i);
    cJSON_AddNumberToObject(u, "value", v);
    return u;
}

static cJSON *jmessage(void *user, int k, int part, const void *msg, size_t n)
{
    book *b = user;
    int m[4];
    if (n != sizeof m) return NULL;
    memcpy(m, msg, sizeof m);
    if (m[0] != k || m[1] != part) b->bad = 1;
    if (b->from[k] < 0) b->from[k] = m[2];
    if (m[3] != (m[2] > 0 ? b->value[k][m[2] - 1] : 0)) b->bad = 1;
    return part_entry(b, k, part, part_value(k, part));
}

static cJSON *jcollect(void *user, int k, const char *path)
{
    book *b = user;
    b->from[k] = 0;
    char *text = wb_read_file(path, NULL);
    const int v = text ? atoi(text) : 0;
    free(text);
    return v ? part_entry(b, k, 0, v) : NULL;
}

enum { LOST = -1000 };

static void jlost(void *user, int k, int part, const char *why)
{
    book *b = user;
    b->value[k][part] = LOST;
    snprintf(b->why, sizeof b->why, "%s", why);
}

static int jlocate(void *user, const cJSON *u, int *part)
{
    (void)user;
    *part = cJSON_GetObjectItem(u, "part") ? cJSON_GetObjectItem(u, "part")->valueint : -1;
    return cJSON_GetObjectItem(u, "unit") ? cJSON_GetObjectItem(u, "unit")->valueint : -1;
}

static int jrestore(void *user, int k, int part, const cJSON *u)
{
    book *b = user;
    const cJSON *v = cJSON_GetObjectItem(u, "value");
    if (!cJSON_IsNumber(v) || (v->valueint > 0 && v->valueint != part_value(k, part))) return -1;
    b->value[k][part] = b->start[k] = v->valueint;
    return 0;
}

/* A fresh book of units of one file (files) or of messages, unit crash's
 * worker dying (-1: none), run on two workers and journaled in out (NULL:
 * not journaled), the results' files in tmp. */
static int run_book(book *b, int files, int crash, const char *out, const char *tmp, int resume, int ranks,
                    wb_error *err)
{
    memset(b, 0, sizeof *b);
    b->crash = crash;
    b->files = files;
    for (int k = 0; k < NU; ++k) b->from[k] = -1;
    cJSON *plan = cJSON_CreateObject();
    cJSON_AddStringToObject(plan, "command", "test");
    wb_jpool jp;
    int rc = wb_jpool_open(&jp, out, plan, resume, err);
    const wb_jpool_spec spec = {.units = NU, .parts = files ? 1 : NP, .work = jwork, .collect = files ? jcollect : NULL,
                                .message = files ? NULL : jmessage, .lost = jlost, .locate = jlocate,
                                .restore = jrestore, .user = b, .unit_state = b->start,
                                .unit_state_size = sizeof b->start[0], .workers = 2, .tmpdir_parent = tmp,
                                .what = "units", .parts_what = "parts", .line_is = "a part of this test",
                                .ranks = ranks};
    if (rc == WB_OK) rc = wb_jpool_run(&jp, &spec, err);
    wb_jpool_close(&jp);
    return rc;
}

/* Every part of b is its unit's, and the units that ran began at from[]
 * (-1: not run). */
static void assert_book(const book *b, const int from[NU])
{
    assert_false(b->bad);
    for (int k = 0; k < NU; ++k) {
        for (int i = 0; i < (b->files ? 1 : NP); ++i) assert_int_equal(b->value[k][i], part_value(k, i));
        assert_int_equal(b->from[k], from[k]);
    }
}

/* Two empty folders for a test of the journaled pool, removed after it. */
typedef struct folders {
    char a[32], c[32];
} folders;

static int make_folders(void **state)
{
    folders *f = malloc(sizeof *f);
    if (!f) return -1;
    snprintf(f->a, sizeof f->a, "/tmp/wb_test_jpool_XXXXXX");
    snprintf(f->c, sizeof f->c, "/tmp/wb_test_jpool_XXXXXX");
    *state = f;
    return mkdtemp(f->a) && mkdtemp(f->c) ? 0 : -1;
}

static int remove_folders(void **state)
{
    folders *f = *state;
    remove_tree(f->a);
    remove_tree(f->c);
    free(f);
    return 0;
}

/* Units of messages, each part journaled as it comes; a folder holding
 * the first parts of some units only (as a stop leaves it) is resumed:
 * a whole unit is not run again, the others go on from their first part
 * not journaled, from the state restored from their last journaled one,
 * and the result is the uninterrupted run's. */
static void journaled_pool_resumes_mid_unit(void **state)
{
    const char *a = ((folders *)*state)->a, *c = ((folders *)*state)->c;
    wb_error err = {{0}};
    book b;
    const int from_start[NU] = {0, 0, 0, 0}, keep[NU] = {NP, 2, 1, 0}, from_kept[NU] = {-1, 2, 1, 0},
              none[NU] = {-1, -1, -1, -1};
    assert_int_equal(run_book(&b, 0, -1, a, a, 0, 1, &err), WB_OK);
    assert_book(&b, from_start);
    assert_int_equal(lines_in(a, "progress/journal.jsonl"), NU * NP);
    /* unit k's first keep[k] parts only */
    char cmd[600];
    snprintf(cmd, sizeof cmd, "mkdir -p '%s/progress' && cp '%s/progress/plan.json' '%s/progress/'", c, a, c);
    assert_int_equal(system(cmd), 0);
    snprintf(cmd, sizeof cmd, "%s/progress/journal.jsonl", a);
    char *text = wb_read_file(cmd, NULL);
    snprintf(cmd, sizeof cmd, "%s/progress/journal.jsonl", c);
    FILE *f = fopen(cmd, "w");
    assert_true(text && f);
    for (char *line = text, *nl; (nl = strchr(line, '\n')); line = nl + 1) {
        cJSON *u = cJSON_ParseWithLength(line, (size_t)(nl - line));
        int part;
        if (part < keep[jlocate(NULL, u, &part)]) fprintf(f, "%.*s\n", (int)(nl - line), line);
        cJSON_Delete(u);
    }
    fclose(f);
    free(text);
    assert_int_equal(run_book(&b, 0, -1, c, c, 1, 1, &err), WB_OK);
    assert_book(&b, from_kept);
    assert_int_equal(lines_in(c, "progress/journal.jsonl"), NU * NP);
    /* resumed again: nothing runs */
    assert_int_equal(run_book(&b, 0, -1, c, c, 1, 1, &err), WB_OK);
    assert_book(&b, none);
}

/* A worker that dies (the OOM killer's SIGKILL) leaves no result: the
 * parts it did not hand over are lost (not journaled), the run says how
 * many and why (WB_ERR_LOST), and a resumed run computes them -- a unit of
 * messages from its first part not journaled, from the state its last
 * one left -- to the uninterrupted run's result; likewise a unit of one
 * file.  A journal line that is no part of the plan is refused, naming
 * the line. */
static void journaled_pool_recomputes_what_a_crash_loses(void **state)
{
    const char *a = ((folders *)*state)->a, *c = ((folders *)*state)->c;
    wb_error err = {{0}};
    book b;
    assert_int_equal(run_book(&b, 0, 1, a, a, 0, 1, &err), WB_ERR_LOST);
    assert_false(b.bad);
    assert_non_null(strstr(err.msg, "2 of 12 parts have no result"));
    assert_non_null(strstr(err.msg, "killed by signal 9"));
    assert_non_null(strstr(err.msg, "--resume"));
    const int lost[NP] = {part_value(1, 0), LOST, LOST};
    assert_memory_equal(b.value[1], lost, sizeof lost);
    assert_non_null(strstr(b.why, "not reached")); /* part 2: after the one it died on */
    assert_int_equal(b.value[3][2], part_value(3, 2));
    assert_int_equal(lines_in(a, "progress/journal.jsonl"), NU * NP - 2);
    const int from_lost[NU] = {-1, 1, -1, -1};
    assert_int_equal(run_book(&b, 0, -1, a, a, 1, 1, &err), WB_OK);
    assert_book(&b, from_lost);
    assert_int_equal(lines_in(a, "progress/journal.jsonl"), NU * NP);
    char path[200];
    snprintf(path, sizeof path, "%s/progress/journal.jsonl", a);
    FILE *f = fopen(path, "a");
    assert_non_null(f);
    fprintf(f, "{\"unit\":%d,\"part\":0,\"value\":1}\n", NU);
    fclose(f);
    assert_int_equal(run_book(&b, 0, -1, a, a, 1, 1, &err), WB_ERR_INPUT);
    assert_non_null(strstr(err.msg, "journal.jsonl: line 13 is not a part of this test"));
    /* units of one file */
    assert_int_equal(run_book(&b, 1, 2, c, c, 0, 1, &err), WB_ERR_LOST);
    assert_non_null(strstr(err.msg, "1 of 4 parts have no result"));
    assert_int_equal(b.value[2][0], LOST);
    assert_int_equal(b.value[3][0], part_value(3, 0));
    assert_int_equal(lines_in(c, "progress/journal.jsonl"), NU - 1);
    const int from_file[NU] = {-1, -1, 0, -1};
    assert_int_equal(run_book(&b, 1, -1, c, c, 1, 1, &err), WB_OK);
    assert_book(&b, from_file);
    assert_int_equal(lines_in(c, "progress/journal.jsonl"), NU);
}

/* Without MPI compiled in: a launcher's environment, or a run across
 * ranks, is told that this build has no MPI; without either, the worker
 * pool runs the units (and no journal is needed). */
static void without_mpi_says_so(void **state)
{
    const char *tmp = ((folders *)*state)->a;
    wb_error err = {{0}};
    int rank = -1, ranks = -1;
    assert_int_equal(wb_jpool_mpi_begin(&rank, &ranks, &err), WB_OK);
    assert_true(rank == 0 && ranks == 1);
    setenv("PMI_SIZE", "2", 1); /* as MPICH's launcher starts a rank */
    assert_int_equal(wb_jpool_mpi_begin(&rank, &ranks, &err), WB_ERR_INPUT);
    unsetenv("PMI_SIZE");
    assert_non_null(strstr(err.msg, "built without MPI"));
    assert_int_equal(ranks, 1);
    book b;
    assert_int_equal(run_book(&b, 0, -1, NULL, tmp, 0, 2, &err), WB_ERR_INPUT);
    assert_non_null(strstr(err.msg, "2 ranks asked for: this walkbench is built without MPI"));
    const int from_start[NU] = {0, 0, 0, 0};
    assert_int_equal(run_book(&b, 0, -1, NULL, tmp, 0, 1, &err), WB_OK);
    assert_book(&b, from_start);
    wb_jpool_mpi_end();
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(every_job_collected_once),
        cmocka_unit_test(crashed_worker_reported),
        cmocka_unit_test(other_children_left_alone),
        cmocka_unit_test(messages_in_order),
        cmocka_unit_test(a_job_past_its_limit_is_killed),
        cmocka_unit_test(the_limit_restarts_with_each_message),
        cmocka_unit_test_setup_teardown(journaled_pool_resumes_mid_unit, make_folders, remove_folders),
        cmocka_unit_test_setup_teardown(journaled_pool_recomputes_what_a_crash_loses, make_folders, remove_folders),
        cmocka_unit_test_setup_teardown(without_mpi_says_so, make_folders, remove_folders),
        cmocka_unit_test(stop_request_ends_the_pool), /* last: the request stays */
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
