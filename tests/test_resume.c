/* Work that survives (support/journal.h, support/stop.h): a sweep stopped
 * by SIGINT keeps its finished points and, resumed, gives the
 * uninterrupted sweep's sweep.csv row for row -- continuation chains
 * resumed mid-chain included, also under MPI; a torn last line of the
 * journal is redone; --resume against another plan is refused naming what
 * differs, and writes nothing; a bench stopped and resumed gives the same
 * runs.  A worker killed from outside (as the OOM killer does) is no
 * result: the command names what it lost and exits 1, nothing of it is
 * journaled, and --resume computes it to the uninterrupted result; a unit
 * past --unit-timeout likewise. */
#include "test_util.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

/* Two continuation chains of seven points. */
#define SWEEP_ARGS                                                                                             \
    "walkbench", "sweep", WB_SCENARIO_DIR "/table1.ini", "--vary", "model.gamma=0.015:0.03:0.0025", "--vary", \
        "contact.k=0.8e6:1e6:0.2e6", "--steps", "60", "--discard", "40", "--continue", "--jobs", "2"
enum { NPOINTS = 14, CHAIN = 7 };

static char *read_in(const char *dir, const char *name)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    return wb_read_file(path, NULL);
}

static void sweep_into(const char *dir, int resume, int want_status, char *err, size_t errlen)
{
    const char *argv[] = {SWEEP_ARGS, "--out", dir, resume ? "--resume" : NULL, NULL};
    const int st = run_cli(argv, NULL, err, errlen);
    if (st != want_status) fail_msg("walkbench sweep exited %d: %s", st, err);
}

/* The uninterrupted sweep, once for the tests. */
static char ref_dir[] = "/tmp/wb_test_resume_ref_XXXXXX";

static int setup(void **state)
{
    (void)state;
    if (!mkdtemp(ref_dir)) return -1;
    char err[4096];
    sweep_into(ref_dir, 0, 0, err, sizeof err);
    return 0;
}

static int teardown(void **state)
{
    (void)state;
    remove_tree(ref_dir);
    return 0;
}

static void assert_same_file(const char *a_dir, const char *b_dir, const char *name)
{
    char *a = read_in(a_dir, name), *b = read_in(b_dir, name);
    if (!a || !b) fail_msg("%s missing", name);
    if (strcmp(a, b)) fail_msg("%s/%s differs from the uninterrupted %s/%s", b_dir, name, a_dir, name);
    free(a);
    free(b);
}

/* A child process of pid (a worker of the pool), or -1 when it has none
 * now: from /proc, as a user's `pgrep -P` finds it. */
static pid_t child_of(pid_t pid)
{
    DIR *d = opendir("/proc");
    if (!d) return -1;
    pid_t found = -1;
    for (struct dirent *e; found < 0 && (e = readdir(d));) {
        const long p = strtol(e->d_name, NULL, 10);
        if (p <= 0) continue;
        char path[64], buf[512];
        snprintf(path, sizeof path, "/proc/%ld/stat", p);
        FILE *f = fopen(path, "r");
        if (!f) continue;
        const size_t n = fread(buf, 1, sizeof buf - 1, f);
        fclose(f);
        buf[n] = '\0';
        const char *close_paren = strrchr(buf, ')'); /* "pid (comm) state ppid ..." */
        char state;
        long ppid;
        if (close_paren && sscanf(close_paren + 1, " %c %ld", &state, &ppid) == 2 && ppid == pid && state != 'Z')
            found = (pid_t)p;
    }
    closedir(d);
    return found;
}

/* Starts walkbench with argv, waits until at least k units are journaled
 * in dir, and then sends SIGINT to it (worker 0) or SIGKILL to one of its
 * workers (worker 1, as the OOM killer would); returns its exit status,
 * its stderr in err. */
static int interrupt_cli(const char *const *argv, const char *dir, int k, int worker, char *err, size_t errlen)
{
    char errpath[] = "/tmp/wb_test_resume_err_XXXXXX";
    const int fd = mkstemp(errpath);
    assert_true(fd >= 0);
    const pid_t pid = fork();
    if (pid == 0) {
        dup2(fd, 2);
        const int out = open("/dev/null", O_WRONLY);
        dup2(out, 1);
        signal(SIGINT, SIG_DFL); /* as from a terminal */
        execv(WB_CLI_PATH, (char *const *)argv);
        _exit(127);
    }
    const struct timespec tick = {0, 2000000};
    while (lines_in(dir, "progress/journal.jsonl") < k) nanosleep(&tick, NULL);
    if (!worker) kill(pid, SIGINT);
    /* a worker of the running command (none between two jobs: try again) */
    for (siginfo_t info = {0}; worker; nanosleep(&tick, NULL)) {
        const pid_t w = child_of(pid);
        if (w > 0 && kill(w, SIGKILL) == 0) break;
        if (waitid(P_PID, (id_t)pid, &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid)
            fail_msg("walkbench ended before one of its workers could be killed");
    }
    int status = 0;
    waitpid(pid, &status, 0);
    const ssize_t n = pread(fd, err, errlen - 1, 0);
    err[n > 0 ? n : 0] = '\0';
    close(fd);
    unlink(errpath);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/* Starts the sweep into dir, waits until at least k points are journaled
 * and sends it SIGINT; returns its exit status, its stderr in err. */
static int interrupt_sweep(const char *dir, int k, char *err, size_t errlen)
{
    const char *argv[] = {SWEEP_ARGS, "--out", dir, NULL};
    return interrupt_cli(argv, dir, k, 0, err, errlen);
}

/* Whether some chain of the journal in dir is partly done. */
static int stopped_mid_chain(const char *dir)
{
    char *t = read_in(dir, "progress/journal.jsonl");
    int done[2] = {0, 0};
    for (char *line = t; line && *line;) {
        char *nl = strchr(line, '\n');
        cJSON *u = cJSON_ParseWithLength(line, (size_t)(nl - line));
        const int chain = cJSON_GetObjectItem(u, "chain")->valueint;
        if (chain >= 0 && chain < 2) done[chain]++;
        cJSON_Delete(u);
        line = nl + 1;
    }
    free(t);
    return (done[0] > 0 && done[0] < CHAIN) || (done[1] > 0 && done[1] < CHAIN);
}

static void interrupted_sweep_resumes_to_the_same_result(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_resume_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char err[8192];
    assert_int_equal(interrupt_sweep(dir, 3, err, sizeof err), 128 + SIGINT);
    const int kept = lines_in(dir, "progress/journal.jsonl");
    print_message("stopped with %d of %d points journaled: %s", kept, NPOINTS, err);
    assert_true(kept >= 3 && kept < NPOINTS);
    assert_non_null(strstr(err, "points are kept in"));
    assert_non_null(strstr(err, "to resume: walkbench sweep"));
    assert_non_null(strstr(err, "--resume"));
    assert_true(stopped_mid_chain(dir)); /* the case that needs the settled state */
    char *csv = read_in(dir, "sweep.csv");
    assert_null(csv); /* no partial result */
    char *plan = read_in(dir, "progress/plan.json");
    assert_non_null(strstr(plan, "\"walkbench_version\""));
    free(plan);
    sweep_into(dir, 1, 0, err, sizeof err);
    assert_non_null(strstr(err, "resuming"));
    assert_same_file(ref_dir, dir, "sweep.csv");
    assert_same_file(ref_dir, dir, "sweep.json");
    assert_int_equal(lines_in(dir, "progress/journal.jsonl"), NPOINTS);
    /* resuming a finished sweep computes nothing and writes the same */
    sweep_into(dir, 1, 0, err, sizeof err);
    assert_same_file(ref_dir, dir, "sweep.csv");
    remove_tree(dir);
}

/* The journal's last line cut short, as when the process is killed while
 * writing it: detected, cut off, and its point computed again. */
static void torn_last_line_is_redone(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_resume_torn_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char cmd[600], err[8192];
    /* the first five points, then half of the sixth's line */
    snprintf(cmd, sizeof cmd,
             "mkdir -p '%s/progress' && cp '%s/progress/plan.json' '%s/progress/' && "
             "head -n 5 '%s/progress/journal.jsonl' > '%s/progress/journal.jsonl' && "
             "sed -n 6p '%s/progress/journal.jsonl' | head -c 300 >> '%s/progress/journal.jsonl'",
             dir, ref_dir, dir, ref_dir, dir, ref_dir, dir);
    assert_int_equal(system(cmd), 0);
    sweep_into(dir, 1, 0, err, sizeof err);
    assert_non_null(strstr(err, "5 done"));
    assert_non_null(strstr(err, "torn"));
    assert_same_file(ref_dir, dir, "sweep.csv");
    assert_int_equal(lines_in(dir, "progress/journal.jsonl"), NPOINTS);
    remove_tree(dir);
}

/* Another plan in the same folder: refused with exit status 2, naming what
 * differs, and nothing written. */
static void another_plan_is_refused(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_resume_plan_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char cmd[600], err[8192];
    snprintf(cmd, sizeof cmd, "cp -r '%s/progress' '%s/'", ref_dir, dir);
    assert_int_equal(system(cmd), 0);
    char *before = read_in(dir, "progress/journal.jsonl");
    /* another grid */
    const char *grid[] = {"walkbench", "sweep", WB_SCENARIO_DIR "/table1.ini", "--vary", "model.gamma=0.015:0.0275:0.0025",
                          "--vary", "contact.k=0.8e6:1e6:0.2e6", "--steps", "60", "--discard", "40", "--continue",
                          "--out", dir, "--resume", NULL};
    assert_int_equal(run_cli(grid, NULL, err, sizeof err), 2);
    print_message("%s", err);
    assert_non_null(strstr(err, "--resume refused"));
    assert_non_null(strstr(err, "grid.vary[0].to is 0.0275 now, 0.03 in the recorded plan"));
    /* another engine parameter */
    const char *param[] = {SWEEP_ARGS, "--param", "reference.rtol=1e-7", "--out", dir, "--resume", NULL};
    assert_int_equal(run_cli(param, NULL, err, sizeof err), 2);
    print_message("%s", err);
    assert_non_null(strstr(err, "engine.params.rtol is \"1e-07\" now, \"1e-06\" in the recorded plan"));
    /* another scenario key */
    const char *key[] = {SWEEP_ARGS, "--set", "model.m=1.1", "--out", dir, "--resume", NULL};
    assert_int_equal(run_cli(key, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "scenario.description.legs[0].m_kg is 1.1 now, 1 in the recorded plan"));
    /* nothing written */
    char *after = read_in(dir, "progress/journal.jsonl");
    assert_string_equal(before, after);
    assert_null(read_in(dir, "sweep.csv"));
    /* and --resume needs the folder */
    const char *no_out[] = {SWEEP_ARGS, "--resume", NULL};
    assert_int_equal(run_cli(no_out, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "--resume needs --out"));
    free(before);
    free(after);
    remove_tree(dir);
}

/* The recorded plan and the journal are read by the one rule for every
 * file (a regular file, a size limit, the system's reason): a plan.json
 * that cannot be read is refused, exit status 2 naming it, where it once
 * was "nothing to resume" and the sweep started afresh over the journal;
 * a journal that is a FIFO is refused at once, where it once waited for a
 * writer for ever. */
static void unreadable_plan_or_journal_is_refused(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_resume_read_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char cmd[1200], path[600], err[8192];
    /* plan.json a directory, beside the journal of the finished sweep */
    snprintf(cmd, sizeof cmd, "mkdir -p '%s/progress/plan.json' && cp '%s/progress/journal.jsonl' '%s/progress/'", dir,
             ref_dir, dir);
    assert_int_equal(system(cmd), 0);
    char *before = read_in(dir, "progress/journal.jsonl");
    assert_non_null(before);
    const char *argv[] = {SWEEP_ARGS, "--out", dir, "--resume", NULL};
    assert_int_equal(run_cli_within(argv, NULL, err, sizeof err, 120), 2);
    snprintf(path, sizeof path, "%s/progress/plan.json: cannot read: Is a directory", dir);
    if (!strstr(err, path)) fail_msg("said: %s", err);
    char *after = read_in(dir, "progress/journal.jsonl");
    assert_non_null(after);
    assert_string_equal(before, after); /* not emptied for a fresh start */
    assert_null(read_in(dir, "sweep.csv"));
    /* the plan, and a FIFO for a journal */
    snprintf(cmd, sizeof cmd, "rm -rf '%s/progress' && mkdir '%s/progress' && cp '%s/progress/plan.json' '%s/progress/' "
             "&& mkfifo '%s/progress/journal.jsonl'", dir, dir, ref_dir, dir, dir);
    assert_int_equal(system(cmd), 0);
    assert_int_equal(run_cli_within(argv, NULL, err, sizeof err, 120), 2);
    snprintf(path, sizeof path, "%s/progress/journal.jsonl: cannot read: a FIFO, not a regular file", dir);
    if (!strstr(err, path)) fail_msg("said: %s", err);
    free(before);
    free(after);
    remove_tree(dir);
}

#if WB_TEST_WITH_MPI
/* Under MPI rank 0 journals every rank's points as they come: stopped
 * after three (WALKBENCH_STOP_AFTER, as if by Ctrl-C on rank 0) and
 * resumed on two ranks, the sweep is the serial one. */
static void mpi_sweep_resumes_to_the_serial_result(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_resume_mpi_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char cmd[2048];
    /* leak checking off for the ranks only: see test_sweep's mpi_equals_serial */
    const char *mpirun = "ASAN_OPTIONS=detect_leaks=0 mpirun --allow-run-as-root --oversubscribe -x ASAN_OPTIONS";
    const char *args = "sweep '" WB_SCENARIO_DIR "/table1.ini' --vary model.gamma=0.015:0.03:0.0025 --vary "
                       "contact.k=0.8e6:1e6:0.2e6 --steps 60 --discard 40 --continue";
    snprintf(cmd, sizeof cmd, "WALKBENCH_STOP_AFTER=3 %s -x WALKBENCH_STOP_AFTER -np 2 '%s' %s --out '%s' "
             ">/dev/null 2>&1", mpirun, WB_CLI_PATH, args, dir);
    assert_int_not_equal(system(cmd), 0);
    const int kept = lines_in(dir, "progress/journal.jsonl");
    print_message("MPI: stopped with %d of %d points journaled\n", kept, NPOINTS);
    assert_true(kept >= 3 && kept < NPOINTS);
    assert_null(read_in(dir, "sweep.csv"));
    snprintf(cmd, sizeof cmd, "%s -np 2 '%s' %s --out '%s' --resume >/dev/null 2>&1", mpirun, WB_CLI_PATH, args,
             dir);
    assert_int_equal(system(cmd), 0);
    assert_same_file(ref_dir, dir, "sweep.csv");
    remove_tree(dir);
}

#endif

/* results.json without the timings, which are the runs' own */
static cJSON *runs_without_timings(const char *dir)
{
    char *text = read_in(dir, "results.json");
    assert_non_null(text);
    cJSON *j = cJSON_Parse(text);
    free(text);
    cJSON *runs = cJSON_DetachItemFromObject(j, "runs"), *r;
    cJSON_Delete(j);
    cJSON_ArrayForEach(r, runs)
    {
        cJSON_DeleteItemFromObject(r, "wall_s");
        cJSON_DeleteItemFromObject(r, "cpu_s");
        cJSON_DeleteItemFromObject(r, "real_time_factor");
    }
    return runs;
}

/* The trajectories the bench journals are at the precision the report
 * prints them (anim.h: t to 1e-6 s, angles to 1e-5 rad, forces to 1e-3 N,
 * x0 and y0 to 1e-5 m; the rates to 1e-5 rad/s as the angles), each
 * number written in the few digits that says so: with every double in 17
 * digits, as before, the bench's journal was 20 MB of them.  Returns the
 * numbers checked. */
static int journal_trajectories_as_reported(const char *dir)
{
    static const int DECIMALS[11] = {6, 5, 5, 5, 5, 3, 3, 3, 3, 5, 5}; /* harness.h's WB_TRAJ_* order */
    char path[1100];
    snprintf(path, sizeof path, "%s/progress/journal.jsonl", dir);
    char *text = wb_read_file(path, NULL);
    assert_non_null(text);
    int checked = 0;
    for (char *line = text, *end; *line; line = end + 1) {
        end = strchr(line, '\n');
        assert_non_null(end);
        *end = '\0';
        const char *at = strstr(line, "\"traj\":[");
        if (!at) continue;
        at += strlen("\"traj\":[");
        const char *close = strchr(at, ']');
        assert_non_null(close);
        for (int i = 0; at < close; ++i) {
            const size_t len = strcspn(at, ",]");
            char num[64];
            assert_true(len < sizeof num);
            memcpy(num, at, len);
            num[len] = '\0';
            const int d = DECIMALS[i % 11];
            const char *dot = strchr(num, '.');
            /* no more decimals than the column's, and no exponent */
            assert_true(strcspn(num, "eE") == len);
            if (dot) assert_true((int)strlen(dot + 1) <= d);
            ++checked;
            at += len + (at[len] == ',');
        }
    }
    free(text);
    return checked;
}

/* A bench stopped after two runs (the test hook) and resumed gives the
 * uninterrupted bench's runs and animation. */
static void bench_resumes_to_the_same_result(void **state)
{
    (void)state;
    char a[] = "/tmp/wb_test_resume_bench_a_XXXXXX", b[] = "/tmp/wb_test_resume_bench_b_XXXXXX";
    assert_non_null(mkdtemp(a));
    assert_non_null(mkdtemp(b));
    char err[8192];
    /* three runs of the reference, the engine every build has */
    const char *argv_a[] = {"walkbench", "bench", WB_SCENARIO_DIR "/table1.ini", WB_SCENARIO_DIR "/table2.ini",
                            WB_SCENARIO_DIR "/garcia.ini", "--engines", "reference", "--time", "2", "--jobs", "1",
                            "--out", a, NULL};
    assert_int_equal(run_cli(argv_a, NULL, err, sizeof err), 0);
    const char *argv_b[] = {"walkbench", "bench", WB_SCENARIO_DIR "/table1.ini", WB_SCENARIO_DIR "/table2.ini",
                            WB_SCENARIO_DIR "/garcia.ini", "--engines", "reference", "--time", "2", "--jobs", "1",
                            "--out", b, NULL, NULL};
    setenv("WALKBENCH_STOP_AFTER", "2", 1);
    assert_int_equal(run_cli(argv_b, NULL, err, sizeof err), 128 + SIGINT);
    unsetenv("WALKBENCH_STOP_AFTER");
    assert_non_null(strstr(err, "2 of 3 runs are kept"));
    assert_null(read_in(b, "results.json"));
    argv_b[13] = "--resume";
    assert_string_equal(argv_b[12], b);
    assert_int_equal(run_cli(argv_b, NULL, err, sizeof err), 0);
    assert_non_null(strstr(err, "2 done"));
    cJSON *ra = runs_without_timings(a), *rb = runs_without_timings(b);
    assert_true(cJSON_Compare(ra, rb, 1));
    char *ha = read_in(a, "report.html"), *hb = read_in(b, "report.html");
    cJSON *aa = anim_data(ha, 0), *ab = anim_data(hb, 0);
    assert_true(cJSON_Compare(aa, ab, 1)); /* the journaled trajectories, exactly */
    /* three runs' trajectories of 2 s, the reference's hundreds of samples
     * each (1651 with this CVODE), of 11 columns: not a check of nothing */
    assert_true(journal_trajectories_as_reported(a) > 3 * 100 * 11);
    cJSON_Delete(ra);
    cJSON_Delete(rb);
    cJSON_Delete(aa);
    cJSON_Delete(ab);
    free(ha);
    free(hb);
    remove_tree(a);
    remove_tree(b);
}

/* A sweep's worker killed mid-chain (SIGKILL from outside, as the OOM
 * killer sends it): the sweep exits 1 naming the point it lost, journals
 * none of what the worker had not sent, writes its outputs with that
 * point marked as having no result, and --resume computes the lost points
 * to the uninterrupted sweep's sweep.csv. */
static void killed_worker_is_no_result_and_resumed(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_resume_kill_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char err[8192];
    const char *argv[] = {SWEEP_ARGS, "--out", dir, NULL};
    assert_int_equal(interrupt_cli(argv, dir, 2, 1, err, sizeof err), 1);
    print_message("%s", err);
    assert_non_null(strstr(err, "walkbench sweep: no result at model.gamma="));
    assert_non_null(strstr(err, "killed by signal 9"));
    assert_non_null(strstr(err, "--resume computes them again"));
    const int kept = lines_in(dir, "progress/journal.jsonl");
    assert_true(kept >= 2 && kept < NPOINTS);
    char *csv = read_in(dir, "sweep.csv");
    assert_non_null(csv); /* the outputs, with the lost points listed */
    assert_non_null(strstr(csv, ",1,its worker was killed by signal 9"));
    free(csv);
    sweep_into(dir, 1, 0, err, sizeof err);
    assert_same_file(ref_dir, dir, "sweep.csv");
    assert_same_file(ref_dir, dir, "sweep.json");
    assert_int_equal(lines_in(dir, "progress/journal.jsonl"), NPOINTS);
    remove_tree(dir);
}

/* A bench's worker killed: exit 1, the run named; report.md lists it
 * under "Runs without a result", results.csv has it as "no result"; the
 * journal holds the other runs only, and --resume computes it to the
 * uninterrupted bench's runs. */
static void killed_bench_worker_is_listed_and_resumed(void **state)
{
    (void)state;
    char a[] = "/tmp/wb_test_resume_bkill_a_XXXXXX", b[] = "/tmp/wb_test_resume_bkill_b_XXXXXX";
    assert_non_null(mkdtemp(a));
    assert_non_null(mkdtemp(b));
    char err[8192];
    const char *argv_a[] = {"walkbench", "bench", WB_SCENARIO_DIR "/table1.ini", WB_SCENARIO_DIR "/table2.ini",
                            WB_SCENARIO_DIR "/garcia.ini", "--engines", "reference", "--time", "3", "--jobs", "1",
                            "--out", a, NULL};
    assert_int_equal(run_cli(argv_a, NULL, err, sizeof err), 0);
    const char *argv_b[] = {"walkbench", "bench", WB_SCENARIO_DIR "/table1.ini", WB_SCENARIO_DIR "/table2.ini",
                            WB_SCENARIO_DIR "/garcia.ini", "--engines", "reference", "--time", "3", "--jobs", "1",
                            "--out", b, NULL, NULL};
    assert_int_equal(interrupt_cli(argv_b, b, 0, 1, err, sizeof err), 1);
    print_message("%s", err);
    assert_non_null(strstr(err, "1 of 3 runs have no result"));
    assert_non_null(strstr(err, "on reference: its worker was killed by signal 9"));
    assert_non_null(strstr(err, "report.md lists them"));
    assert_int_equal(lines_in(b, "progress/journal.jsonl"), 2);
    char *md = read_in(b, "report.md"), *csv = read_in(b, "results.csv");
    assert_true(md && csv);
    assert_non_null(strstr(md, "## Runs without a result"));
    assert_non_null(strstr(md, "| reference | adaptive | no result | its worker was killed by signal 9"));
    assert_non_null(strstr(csv, ",reference,no result,its worker was killed by signal 9"));
    free(md);
    free(csv);
    argv_b[13] = "--resume";
    assert_int_equal(run_cli(argv_b, NULL, err, sizeof err), 0);
    assert_non_null(strstr(err, "2 done"));
    cJSON *ra = runs_without_timings(a), *rb = runs_without_timings(b);
    assert_true(cJSON_Compare(ra, rb, 1));
    cJSON_Delete(ra);
    cJSON_Delete(rb);
    md = read_in(b, "report.md");
    assert_null(strstr(md, "Runs without a result"));
    free(md);
    remove_tree(a);
    remove_tree(b);
}

#if WB_TEST_WITH_ODE
/* A sweep with one point that would take minutes (ode-forced at dt
 * 1e-7: 10^7 steps a simulated second, where the other points' 1e-4 and
 * 2e-4 take under a second each) and --unit-timeout 5: it ends in bounded
 * time, that point stopped and reported as timed out, every other point
 * computed; exit 1, and the journal holds the others only. */
static void point_past_unit_timeout_is_stopped(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_resume_timeout_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char err[8192];
    const char *argv[] = {"walkbench", "sweep", WB_SCENARIO_DIR "/table1.ini", "--engine", "ode-forced", "--vary",
                          "engine.ode-forced.dt=1e-7:2.5e-4:1e-4", "--steps", "12", "--discard", "6", "--jobs",
                          "2", "--unit-timeout", "5", "--out", dir, NULL};
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    assert_int_equal(run_cli(argv, NULL, err, sizeof err), 1);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    print_message("%s", err);
    assert_true(t1.tv_sec - t0.tv_sec < 60); /* bounded: the limit, and the other points */
    assert_non_null(strstr(err, "no result at engine.ode-forced.dt=1e-07: it ran for more than 5 s"));
    assert_non_null(strstr(err, "1 of 3 points have no result"));
    assert_int_equal(lines_in(dir, "progress/journal.jsonl"), 2);
    char *text = read_in(dir, "sweep.json");
    cJSON *j = cJSON_Parse(text);
    free(text);
    const cJSON *pts = cJSON_GetObjectItem(j, "points");
    assert_int_equal(cJSON_GetArraySize(pts), 3);
    for (int i = 0; i < 3; ++i) {
        const cJSON *pt = cJSON_GetArrayItem(pts, i);
        assert_int_equal(cJSON_IsTrue(cJSON_GetObjectItem(pt, "no_result")), i == 0);
        if (i > 0) assert_true(cJSON_IsNumber(cJSON_GetObjectItem(pt, "step_length_m"))); /* computed, walks */
    }
    cJSON_Delete(j);
    remove_tree(dir);
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(interrupted_sweep_resumes_to_the_same_result),
        cmocka_unit_test(torn_last_line_is_redone),
        cmocka_unit_test(another_plan_is_refused),
        cmocka_unit_test(unreadable_plan_or_journal_is_refused),
#if WB_TEST_WITH_MPI /* a build without MPI: test_sweep's mpi_launch_is_refused_without_mpi */
        cmocka_unit_test(mpi_sweep_resumes_to_the_serial_result),
#endif
        cmocka_unit_test(bench_resumes_to_the_same_result),
        cmocka_unit_test(killed_worker_is_no_result_and_resumed),
        cmocka_unit_test(killed_bench_worker_is_listed_and_resumed),
#if WB_TEST_WITH_ODE
        cmocka_unit_test(point_past_unit_timeout_is_stopped),
#endif
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
