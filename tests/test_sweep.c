/* Tests of the sweeps (studies/sweep.c, walkbench sweep). */
#include "test_util.h"

#include <cjson/cJSON.h>
#include <limits.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "engines.h"
#include "sweep.h"

static double point_length(const cJSON *j, int i)
{
    const cJSON *pt = cJSON_GetArrayItem(cJSON_GetObjectItem(j, "points"), i);
    assert_non_null(pt);
    const cJSON *L = cJSON_GetObjectItem(pt, "step_length_m");
    assert_true(cJSON_IsNumber(L));
    return L->valuedouble;
}

/* A continuation sweep over a short slope range reaches the same gaits as
 * separate runs started from a settled state (Table I's own walk at
 * gamma = 0.02): each gamma has one stable period-one gait, and both roads
 * lead to it.  Tolerance 1e-4 relative: the transients decay geometrically
 * and, after 60 steps, leave a spread of about 1e-5 (measured). */
static void continuation_matches_separate_runs(void **state)
{
    (void)state;
    const char *cont[] = {"walkbench", "sweep", WB_SCENARIO_DIR "/table1.ini", "--vary",
                          "model.gamma=0.02:0.03:0.005", "--continue", "--json", NULL};
    cJSON *c = cli_json(cont);
    /* separate runs: a two-point chain from gamma = 0.02 straight to the
     * target gamma starts the target's point from Table I's settled state
     * (for 0.02 itself: Table I's own walk) */
    const double gammas[3] = {0.02, 0.025, 0.03};
    for (int k = 0; k < 3; ++k) {
        char vary[64];
        snprintf(vary, sizeof vary, "model.gamma=0.02:%.3f:%.3f", gammas[k], k ? gammas[k] - 0.02 : 1.0);
        const char *sep[] = {"walkbench", "sweep", WB_SCENARIO_DIR "/table1.ini", "--vary", vary,
                             "--continue", "--json", NULL};
        cJSON *s = cli_json(sep);
        const int last = cJSON_GetArraySize(cJSON_GetObjectItem(s, "points")) - 1;
        const double Lc = point_length(c, k), Ls = point_length(s, last);
        print_message("gamma %.3f: continuation %.7f m, from Table I's settled state %.7f m\n", gammas[k], Lc, Ls);
        assert_near(Lc, Ls, 1e-4 * Ls);
        cJSON_Delete(s);
    }
    /* and the gait grows with the slope, as a walker's does */
    assert_true(point_length(c, 0) < point_length(c, 1) && point_length(c, 1) < point_length(c, 2));
    cJSON_Delete(c);
}

/* Independent points give the same numbers whatever the number of jobs. */
static void jobs_do_not_change_results(void **state)
{
    (void)state;
    const char *a1[] = {"walkbench", "sweep", WB_SCENARIO_DIR "/table1.ini", "--vary", "model.gamma=0.015:0.025:0.005",
                        "--vary", "contact.k=0.8e6:1e6:0.2e6", "--steps", "20", "--discard", "10", "--jobs", "1", "--json", NULL};
    const char *a2[] = {"walkbench", "sweep", WB_SCENARIO_DIR "/table1.ini", "--vary", "model.gamma=0.015:0.025:0.005",
                        "--vary", "contact.k=0.8e6:1e6:0.2e6", "--steps", "20", "--discard", "10", "--jobs", "2", "--json", NULL};
    cJSON *x = cli_json(a1), *y = cli_json(a2);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(x, "points")), 6);
    assert_true(cJSON_Compare(cJSON_GetObjectItem(x, "points"), cJSON_GetObjectItem(y, "points"), 1));
    /* each point records steps 11..20 */
    const cJSON *p0 = cJSON_GetArrayItem(cJSON_GetObjectItem(x, "points"), 0);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(p0, "recorded_steps")), 10);
    cJSON_Delete(x);
    cJSON_Delete(y);
}

/* Under MPI the grid is split across ranks and each point sent to rank 0:
 * the result set equals the serial run's, continuation chains included. */
#if WB_TEST_WITH_MPI
static void mpi_equals_serial(void **state)
{
    (void)state;
    const char *serial[] = {"walkbench", "sweep", WB_SCENARIO_DIR "/table1.ini", "--vary", "model.gamma=0.02:0.03:0.005",
                            "--vary", "contact.k=0.8e6:1e6:0.2e6", "--steps", "20", "--discard", "10",
                            "--continue", "--json", NULL};
    cJSON *a = cli_json(serial);
    char out[] = "/tmp/wb_test_mpi_XXXXXX";
    const int fd = mkstemp(out);
    assert_true(fd >= 0);
    close(fd);
    char cmd[2048];
    /* Open MPI loads its components with dlopen and unloads them, so in the
     * sanitizer build their exit-time allocations show as leaks of unknown
     * modules that no suppression can name: leak checking is off for the
     * ranks only.  The same sweep code runs under LeakSanitizer, serially,
     * in the tests above. */
    snprintf(cmd, sizeof cmd,
             "ASAN_OPTIONS=detect_leaks=0 mpirun --allow-run-as-root --oversubscribe -x ASAN_OPTIONS -np 2 '%s' sweep '%s/table1.ini' --vary model.gamma=0.02:0.03:0.005 "
             "--vary contact.k=0.8e6:1e6:0.2e6 --steps 20 --discard 10 --continue --json > '%s' 2>/dev/null",
             WB_CLI_PATH, WB_SCENARIO_DIR, out);
    assert_int_equal(system(cmd), 0);
    cJSON *b = read_json(out);
    unlink(out);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(b, "points")), 6);
    assert_true(cJSON_Compare(cJSON_GetObjectItem(a, "points"), cJSON_GetObjectItem(b, "points"), 1));
    cJSON_Delete(a);
    cJSON_Delete(b);
}

#else
/* A build without MPI, started as an MPI rank (the launcher's environment:
 * Open MPI's OMPI_COMM_WORLD_SIZE), refuses the sweep with exit status 2
 * and says how to run it, rather than run every point on every rank. */
static void mpi_launch_is_refused_without_mpi(void **state)
{
    (void)state;
    char err[4096];
    setenv("OMPI_COMM_WORLD_SIZE", "2", 1);
    const char *a[] = {"walkbench", "sweep", WB_SCENARIO_DIR "/table1.ini", "--vary", "model.gamma=0.02:0.03:0.005",
                       "--steps", "4", "--discard", "0", NULL};
    const int rc = run_cli(a, NULL, err, sizeof err);
    unsetenv("OMPI_COMM_WORLD_SIZE");
    assert_int_equal(rc, 2);
    assert_non_null(strstr(err, "built without MPI"));
}
#endif

/* A grid of 65536 x 65536 points is 2^32 of them, not 0: the product
 * wrapped in int, passed the CLI's 1e6 cap and ran an empty sweep, exit 0. */
static void grid_size_does_not_wrap(void **state)
{
    (void)state;
    wb_sweep_plan p;
    memset(&p, 0, sizeof p);
    p.nvary = 2;
    p.vary[0].n = p.vary[1].n = 65536;
    assert_int_equal(wb_sweep_size(&p), INT_MAX);
    char err[4096];
    const char *a[] = {"walkbench", "sweep", WB_SCENARIO_DIR "/table1.ini", "--vary", "model.gamma=0.01:0.010065535:1e-9",
                       "--vary", "model.m=1:1.065535:1e-6", "--steps", "2", "--discard", "0", NULL};
    assert_int_equal(run_cli(a, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "grid points"));
}

static void bad_arguments(void **state)
{
    (void)state;
    char err[4096];
    const char *a1[] = {"walkbench", "sweep", WB_SCENARIO_DIR "/table1.ini", "--vary", "model.gamma=0.1:0.05:0.01", NULL};
    assert_int_equal(run_cli(a1, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "TO must not be below FROM"));
    const char *a2[] = {"walkbench", "sweep", WB_SCENARIO_DIR "/table1.ini", "--vary", "model.m=-1:1:0.5", NULL};
    assert_int_equal(run_cli(a2, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "model.m"));
    const char *a3[] = {"walkbench", "sweep", WB_SCENARIO_DIR "/table1.ini", NULL};
    assert_int_equal(run_cli(a3, NULL, err, sizeof err), 2);
}

/* --vary of a key twice, or of a parameter of an engine the sweep does
 * not run, is refused before any point runs, naming it, and nothing is
 * written: the first gave a table whose first column was never run, the
 * second identical rows without comment.  [run] rtol is the reference's
 * rtol (one key under two names); a value the engine's parameter refuses
 * and a number in hexadecimal are refused likewise.  The sweep that would
 * run is two points of three steps. */
static void vary_refused_before_any_run(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_vary_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char out[600], err[4096];
    snprintf(out, sizeof out, "%s/out", dir);
    static const struct { const char *engine, *v1, *v2, *want; } bad[] = {
        {"reference", "model.gamma=0.01:0.02:0.01", "model.gamma=0.015:0.025:0.01", "--vary model.gamma given twice"},
        {"reference", "run.rtol=1e-8:2e-8:1e-8", "engine.reference.rtol=1e-9:2e-9:1e-9",
         "--vary engine.reference.rtol: varied twice (as run.rtol too)"},
        {"reference", "engine.ode-native.dt=1e-4:2e-4:1e-4", NULL,
         "--vary engine.ode-native.dt: a parameter of ode-native, which is not the engine run (reference)"},
        {"ode-forced", "run.rtol=1e-8:2e-8:1e-8", NULL,
         "--vary run.rtol: a parameter of reference, which is not the engine run (ode-forced)"},
        {"reference", "engine.reference.rtol=-1:1:2", NULL, "reference.rtol = -1: expected a number from"},
        {"reference", "model.gamma=0x0:0x0:1", NULL, "--vary model.gamma=0x0:0x0:1: FROM, TO and STEP must be"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        if (!wb_engine_find(bad[i].engine)) continue; /* a build without ODE: its case is the reference's above */
        const char *a[] = {"walkbench", "sweep", WB_SCENARIO_DIR "/table1.ini", "--engine", bad[i].engine, "--steps",
                           "3", "--discard", "1", "--out", out, "--vary", bad[i].v1, bad[i].v2 ? "--vary" : NULL,
                           bad[i].v2, NULL};
        const int rc = run_cli_within(a, NULL, err, sizeof err, 300);
        struct stat st;
        const int wrote = stat(out, &st) == 0;
        if (wrote) remove_tree(out);
        if (rc != 2 || wrote || !strstr(err, bad[i].want))
            fail_msg("--vary %s%s%s: exit %d, %s, said: %s", bad[i].v1, bad[i].v2 ? " --vary " : "",
                     bad[i].v2 ? bad[i].v2 : "", rc, wrote ? "wrote its folder" : "wrote nothing", err);
    }
    /* fixedpoint's continuation likewise */
    const char *fp[] = {"walkbench", "fixedpoint", WB_SCENARIO_DIR "/table1.ini", "--vary",
                        "engine.ode-native.dt=1e-4:2e-4:1e-4", NULL};
    assert_int_equal(run_cli_within(fp, NULL, err, sizeof err, 300), 2);
    assert_non_null(strstr(err, "walkbench fixedpoint: --vary engine.ode-native.dt: a parameter of ode-native, "
                                "which is not the engine run (reference)"));
    rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(continuation_matches_separate_runs),
        cmocka_unit_test(jobs_do_not_change_results),
#if WB_TEST_WITH_MPI
        cmocka_unit_test(mpi_equals_serial),
#else
        cmocka_unit_test(mpi_launch_is_refused_without_mpi),
#endif
        cmocka_unit_test(grid_size_does_not_wrap),
        cmocka_unit_test(bad_arguments),
        cmocka_unit_test(vary_refused_before_any_run),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
