/* Tests of the benchmark harness (walkbench bench, bench/harness/): its files agree
 * with each other, a diverging run is a row and not a crash, the reference
 * rows are walkbench run's numbers, and the results do not depend on the
 * number of parallel jobs. */
#include "test_util.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int exists(const char *dir, const char *name)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    struct stat st;
    return stat(path, &st) == 0 && st.st_size > 0;
}

/* Runs the small matrix: Table I for 2 s, ode-native at two dt and
 * ode-forced at a far too large one, with `jobs` workers, each finalist of
 * the pick timed `retime` times, into dir. */
static void small_bench(const char *dir, const char *jobs, const char *retime)
{
    const char *argv[] = {"walkbench", "bench", WB_SCENARIO_DIR "/table1.ini", "--engines",
                          "ode-native,ode-forced", "--dt", "5e-4,1e-3,0.02", "--time", "2",
                          "--jobs", jobs, "--retime", retime, "--out", dir, NULL};
    char err[4096];
    assert_int_equal(run_cli(argv, NULL, err, sizeof err), 0);
}

static cJSON *runs_of(const char *dir, cJSON **root)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/results.json", dir);
    char *text = wb_read_file(path, NULL);
    assert_non_null(text);
    *root = cJSON_Parse(text);
    free(text);
    assert_non_null(*root);
    cJSON *runs = cJSON_GetObjectItem(*root, "runs");
    assert_non_null(runs);
    return runs;
}

static const cJSON *find_run(const cJSON *runs, const char *engine, double dt)
{
    const cJSON *r;
    cJSON_ArrayForEach(r, runs)
    {
        const cJSON *e = cJSON_GetObjectItem(r, "engine"), *d = cJSON_GetObjectItem(r, "dt_s");
        if (!strcmp(e->valuestring, engine) && fabs(d->valuedouble - dt) <= 1e-12 * fmax(1.0, dt)) return r;
    }
    return NULL;
}

static double num_of(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItem(o, key);
    assert_non_null(v);
    return cJSON_IsNumber(v) ? v->valuedouble : NAN;
}

/* results.json's pick and the report's recommendation, against the runs:
 * each target's finalists are the (at most 3) cheapest by the runs' own
 * CPU time per simulated second of the engine-dt pairs whose worst |error|
 * of step length and period is within the target, both figures recomputed
 * here from the rows; each timed k times (its cost, the lower quartile,
 * at most the median, lo <= median <= hi) or, k 0,
 * at the pool's cost; the choice one of them, the cheapest unless a tie
 * decided it, and then a more accurate one tied with it, which the report
 * says ("tied within timing noise ... chosen by accuracy").  No timing's
 * value is asserted: only how the figures relate. */
static void check_pick(const cJSON *root, const char *md, int k)
{
    const cJSON *pick = cJSON_GetObjectItem(root, "pick"), *runs = cJSON_GetObjectItem(root, "runs");
    assert_non_null(pick);
    assert_int_equal((int)num_of(pick, "retime"), k);
    const cJSON *targets = cJSON_GetObjectItem(pick, "targets");
    assert_int_equal(cJSON_GetArraySize(targets), 2);
    int ties = 0;
    for (int t = 0; t < 2; ++t) {
        const cJSON *tg = cJSON_GetArrayItem(targets, t);
        const double target = num_of(tg, "target");
        assert_true(target == (t ? 0.05 : 0.01));
        /* the qualifying pairs, from the rows: worst error, CPU over simulated s */
        int nq = 0;
        double qcost[64];
        const cJSON *r;
        cJSON_ArrayForEach(r, runs)
        {
            const char *eng = cJSON_GetObjectItem(r, "engine")->valuestring;
            const double dt = num_of(r, "dt_s");
            if (!strcmp(eng, "reference")) continue;
            double worst = 0, cpu = 0, sim = 0;
            int walks = 1;
            const cJSON *q;
            cJSON_ArrayForEach(q, runs)
            {
                if (strcmp(cJSON_GetObjectItem(q, "engine")->valuestring, eng) || num_of(q, "dt_s") != dt) continue;
                const double el = num_of(q, "rel_err_step_length"), et = num_of(q, "rel_err_step_period");
                walks &= !strcmp(cJSON_GetObjectItem(q, "verdict")->valuestring, "walks") && isfinite(el) &&
                         isfinite(et);
                worst = fmax(worst, fmax(fabs(el), fabs(et)));
                cpu += num_of(q, "cpu_s");
                sim += num_of(q, "sim_s");
            }
            if (walks && worst <= target && nq < 64) qcost[nq++] = cpu / sim;
        }
        const cJSON *fs = cJSON_GetObjectItem(tg, "finalists"), *f;
        assert_int_equal(cJSON_GetArraySize(fs), nq < 3 ? nq : 3);
        double prev = 0;
        int rank = 0;
        cJSON_ArrayForEach(f, fs)
        {
            const double pc = num_of(f, "pool_cpu_s_per_sim_s");
            assert_true(num_of(f, "accuracy") <= target);
            assert_true(pc >= prev); /* the cheapest first */
            prev = pc;
            int cheaper = 0; /* qualifying pairs cheaper than the rank-th finalist: at most rank */
            for (int i = 0; i < nq; ++i) cheaper += qcost[i] < pc * (1 - 1e-12);
            assert_true(cheaper <= rank++);
            assert_int_equal((int)num_of(f, "timings"), k);
            const double med = num_of(f, "cpu_s_per_sim_s_median"), cost = num_of(f, "cpu_s_per_sim_s");
            if (k) {
                assert_true(num_of(f, "cpu_s_per_sim_s_lo") <= med && med <= num_of(f, "cpu_s_per_sim_s_hi"));
                assert_true(cost <= med); /* the lower quartile */
                assert_true(num_of(f, "real_time_factor_lo") <= num_of(f, "real_time_factor_median"));
            } else {
                assert_true(med == pc && cost == pc);
                assert_true(cJSON_IsNull(cJSON_GetObjectItem(f, "real_time_factor_median")));
            }
        }
        const cJSON *chosen = cJSON_GetObjectItem(tg, "chosen"), *cheapest = cJSON_GetObjectItem(tg, "cheapest");
        if (!nq) {
            assert_true(cJSON_IsNull(chosen));
            continue;
        }
        const cJSON *cf = NULL, *pf = NULL; /* the chosen's and the cheapest's rows among the finalists */
        cJSON_ArrayForEach(f, fs)
        {
            const char *e = cJSON_GetObjectItem(f, "engine")->valuestring;
            const double dt = num_of(f, "dt_s");
            if (!strcmp(e, cJSON_GetObjectItem(chosen, "engine")->valuestring) && dt == num_of(chosen, "dt_s")) cf = f;
            if (!strcmp(e, cJSON_GetObjectItem(cheapest, "engine")->valuestring) && dt == num_of(cheapest, "dt_s"))
                pf = f;
        }
        assert_non_null(cf);
        assert_non_null(pf);
        cJSON_ArrayForEach(f, fs) assert_true(num_of(f, "cpu_s_per_sim_s") >= num_of(pf, "cpu_s_per_sim_s"));
        /* the rule on the figures as written: of the cheapest and those
         * within the tie ratio of its cost, the chosen is the most accurate */
        const double ratio = num_of(pick, "tie_ratio");
        assert_true(ratio >= 1);
        cJSON_ArrayForEach(f, fs)
        {
            const int tied = num_of(f, "cpu_s_per_sim_s") <= ratio * num_of(pf, "cpu_s_per_sim_s");
            assert_int_equal(cJSON_IsTrue(cJSON_GetObjectItem(f, "tied_with_cheapest")), tied && f != pf);
            if (tied) assert_true(num_of(cf, "accuracy") <= num_of(f, "accuracy"));
        }
        if (cJSON_IsTrue(cJSON_GetObjectItem(tg, "by_accuracy"))) {
            assert_true(cf != pf);
            assert_true(cJSON_IsTrue(cJSON_GetObjectItem(cf, "tied_with_cheapest")));
            assert_true(num_of(cf, "accuracy") <= num_of(pf, "accuracy"));
            ties++;
        } else {
            assert_true(cf == pf);
        }
        /* the report names the choice */
        char want[128];
        snprintf(want, sizeof want, "**%s** at dt = %g s", cJSON_GetObjectItem(chosen, "engine")->valuestring,
                 num_of(chosen, "dt_s"));
        assert_non_null(strstr(md, want));
    }
    int said = 0; /* "chosen by accuracy", once per tie that decided */
    for (const char *p = md; (p = strstr(p, "chosen by accuracy")); ++p) said++;
    assert_int_equal(said, ties);
    assert_non_null(strstr(md, k ? "timed again" : "--retime 0"));
}

static void files_agree(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_bench_XXXXXX";
    assert_non_null(mkdtemp(dir));
    small_bench(dir, "2", "5");
    const char *files[] = {"results.csv", "results.json", "report.md", "report.html",
                           "table1_angles.png", "table1_angles.svg", "table1_phase.png",
                           "table1_forces.png", "table1_error_dt.png", "table1_error_wall.svg"};
    for (size_t i = 0; i < sizeof files / sizeof files[0]; ++i) {
        if (!exists(dir, files[i])) fail_msg("%s/%s missing", dir, files[i]);
    }
    cJSON *root;
    const cJSON *runs = runs_of(dir, &root);
    /* 1 reference + 2 engines x 3 dt */
    assert_int_equal(cJSON_GetArraySize(runs), 7);
    /* the CSV has the same rows with the same numbers */
    char path[1024];
    snprintf(path, sizeof path, "%s/results.csv", dir);
    char *csv = wb_read_file(path, NULL);
    int lines = 0;
    for (char *p = csv; *p; ++p) lines += *p == '\n';
    assert_int_equal(lines, 1 + 7);
    const cJSON *nat = find_run(runs, "ode-native", 5e-4);
    assert_non_null(nat);
    char want[128];
    snprintf(want, sizeof want, "%.17g", cJSON_GetObjectItem(nat, "step_length_m")->valuedouble);
    assert_non_null(strstr(csv, want));
    /* the report shows it, rounded as its table prints it */
    snprintf(path, sizeof path, "%s/report.md", dir);
    char *md = wb_read_file(path, NULL);
    snprintf(want, sizeof want, "| ode-native | 0.0005 | walks |");
    assert_non_null(strstr(md, want));
    snprintf(want, sizeof want, "%.6f", cJSON_GetObjectItem(nat, "step_length_m")->valuedouble);
    assert_non_null(strstr(md, want));
    assert_non_null(strstr(md, "## Recommendation"));
    check_pick(root, md, 5);
    snprintf(path, sizeof path, "%s/report.html", dir);
    char *html = wb_read_file(path, NULL);
    assert_non_null(strstr(html, "<svg"));
    assert_non_null(strstr(html, want));
    /* it shows in a browser: real tables, each figure's ids its own */
    assert_html_renders(path);
    assert_non_null(strstr(html, "<table>"));
    assert_non_null(strstr(html, "<td>ode-native</td>"));
    /* nothing half-written is left behind */
    snprintf(path, sizeof path, "ls -A '%s' | grep -c tmp > /dev/null", dir);
    assert_int_not_equal(system(path), 0);

    /* a dt far too large for a forced contact: diverged, a row like others */
    const cJSON *bad = find_run(runs, "ode-forced", 0.02);
    assert_non_null(bad);
    assert_string_equal(cJSON_GetObjectItem(bad, "verdict")->valuestring, "diverged");
    const cJSON *good = find_run(runs, "ode-forced", 5e-4);
    assert_string_equal(cJSON_GetObjectItem(good, "verdict")->valuestring, "walks");
    assert_true(cJSON_IsNumber(cJSON_GetObjectItem(good, "rel_err_step_length")));
    /* the per-engine observed order: ode-forced has two dt that may
     * qualify (the diverged 0.02 s cannot), fewer than the 3 an order is
     * fitted on, so none; the report's table has the column */
    const cJSON *es, *forced = NULL;
    cJSON_ArrayForEach(es, cJSON_GetObjectItem(root, "engines"))
    {
        if (!strcmp(cJSON_GetObjectItem(es, "engine")->valuestring, "ode-forced")) forced = es;
    }
    assert_non_null(forced);
    const cJSON *ord = cJSON_GetArrayItem(cJSON_GetObjectItem(forced, "observed_order"), 0);
    assert_non_null(ord);
    assert_non_null(strstr(cJSON_GetObjectItem(ord, "scenario")->valuestring, "table1"));
    const cJSON *ol = cJSON_GetObjectItem(ord, "step_length");
    assert_true(cJSON_GetObjectItem(ol, "points")->valueint <= 2);
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(ol, "order")));
    assert_non_null(strstr(md, "observed order of L [points]"));

    /* the reference row is walkbench run's result for the same scenario */
    const cJSON *r0;
    char out[1100], runs_dir[1100];
    snprintf(out, sizeof out, "%s/run.json", dir);
    snprintf(runs_dir, sizeof runs_dir, "%s/run-reference", dir);
    const char *argv[] = {"walkbench", "run", WB_SCENARIO_DIR "/table1.ini", "--time", "2", "--json",
                          "--out", runs_dir, NULL};
    assert_int_equal(run_cli(argv, out, NULL, 0), 0);
    /* and the animation in report.html shows the reference and the engine
     * at its documented dt (ode-forced's is not in this --dt list), each
     * its run's trajectory: walkbench run's trajectory.csv */
    cJSON *anim = anim_data(html, 0);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(anim, "tracks")), 2);
    char csv_path[1200];
    snprintf(csv_path, sizeof csv_path, "%s/trajectory.csv", runs_dir);
    assert_true(anim_matches_csv(anim, "reference", csv_path) > 90);
    snprintf(runs_dir, sizeof runs_dir, "%s/run-ode-native", dir);
    const char *argv_native[] = {"walkbench", "run", WB_SCENARIO_DIR "/table1.ini", "--time", "2", "--engine",
                                 "ode-native", "--out", runs_dir, NULL};
    assert_int_equal(run_cli(argv_native, NULL, NULL, 0), 0);
    snprintf(csv_path, sizeof csv_path, "%s/trajectory.csv", runs_dir);
    assert_true(anim_matches_csv(anim, "ode-native", csv_path) > 90);
    cJSON_Delete(anim);
    char *rt = wb_read_file(out, NULL);
    cJSON *run = cJSON_Parse(rt);
    const cJSON *ref = find_run(runs, "reference", 0.0);
    assert_non_null(ref);
    const char *keys[] = {"step_length_m", "step_period_s", "speed_mps", "peak_normal_N", "peak_friction_N",
                          "energy_residual", "work_normal_rel", "work_friction_rel"};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; ++i)
        assert_near(cJSON_GetObjectItem(ref, keys[i])->valuedouble,
                    cJSON_GetObjectItem(run, keys[i])->valuedouble, 0.0);
    assert_non_null(strstr(md, "energy residual per step"));
    /* the sentence for each engine whose residual dominates its error at
     * its documented dt (|residual| >= |step-length error|, of its sign,
     * and above the reference's |residual|), and for no other, from the
     * numbers in results.json */
    const double ref_res = fabs(cJSON_GetObjectItem(ref, "energy_residual")->valuedouble);
    cJSON_ArrayForEach(r0, runs)
    {
        const char *eng = cJSON_GetObjectItem(r0, "engine")->valuestring;
        if (!strcmp(eng, "reference") || cJSON_GetObjectItem(r0, "default_dt")->valuedouble != 1) continue;
        const cJSON *res = cJSON_GetObjectItem(r0, "energy_residual"), *el = cJSON_GetObjectItem(r0, "rel_err_step_length");
        const int dominates = cJSON_IsNumber(res) && cJSON_IsNumber(el) &&
                              fabs(res->valuedouble) >= fabs(el->valuedouble) && fabs(res->valuedouble) > ref_res &&
                              res->valuedouble * el->valuedouble >= 0 &&
                              !strcmp(cJSON_GetObjectItem(r0, "verdict")->valuestring, "walks");
        char sentence[128];
        snprintf(sentence, sizeof sentence, "**%s**'s energy residual dominates its error", eng);
        assert_int_equal(strstr(md, sentence) != NULL, dominates);
    }
    assert_int_equal(cJSON_GetObjectItem(ref, "gait_period")->valueint,
                     cJSON_GetObjectItem(run, "gait_period")->valueint);

    /* the same command with one job gives the same numbers, timings aside */
    char dir1[] = "/tmp/wb_test_bench1_XXXXXX";
    assert_non_null(mkdtemp(dir1));
    small_bench(dir1, "1", "0");
    cJSON *root1;
    const cJSON *runs1 = runs_of(dir1, &root1);
    assert_int_equal(cJSON_GetArraySize(runs1), 7);
    /* and, with --retime 0, its pick from the pool's timing alone */
    snprintf(path, sizeof path, "%s/report.md", dir1);
    char *md1 = wb_read_file(path, NULL);
    assert_non_null(md1);
    check_pick(root1, md1, 0);
    free(md1);
    const cJSON *r;
    cJSON_ArrayForEach(r, runs)
    {
        const cJSON *twin = find_run(runs1, cJSON_GetObjectItem(r, "engine")->valuestring,
                                     cJSON_GetObjectItem(r, "dt_s")->valuedouble);
        assert_non_null(twin);
        const cJSON *f;
        cJSON_ArrayForEach(f, r)
        {
            if (!strcmp(f->string, "wall_s") || !strcmp(f->string, "cpu_s") || !strcmp(f->string, "real_time_factor"))
                continue;
            assert_true(cJSON_Compare(f, cJSON_GetObjectItem(twin, f->string), 1));
        }
    }
    cJSON_Delete(root);
    cJSON_Delete(root1);
    cJSON_Delete(run);
    free(csv);
    free(md);
    free(html);
    free(rt);
    char cmd[2200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' '%s'", dir, dir1);
    assert_int_equal(system(cmd), 0);
}

/* A fresh directory *dir with a calibration file cal.json (ode-native-fixed
 * at dt 5e-4, kp 50000, kd 250) and the path of an output directory in it. */
static void calibration_fixture(char *dir, char *cal, size_t ncal, char *out, size_t nout)
{
    assert_non_null(mkdtemp(dir));
    snprintf(cal, ncal, "%s/cal.json", dir);
    snprintf(out, nout, "%s/out", dir);
    FILE *f = fopen(cal, "w");
    assert_non_null(f);
    fputs("{\"settings\": {\"ode-native-fixed\": {\"dt\": 0.0005, \"kp\": 50000, \"kd\": 250}}}\n", f);
    fclose(f);
}

/* A calibration runs as its own row on every scenario: its settings are
 * the file's (the row equals `walkbench run --settings FILE` to the last
 * bit, the same engine run twice) and differ from the mode's defaults. */
static void calibrated_rows(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_bench_cal_XXXXXX";
    char cal[1100], out[1100], runjson[1100];
    calibration_fixture(dir, cal, sizeof cal, out, sizeof out);
    snprintf(runjson, sizeof runjson, "%s/run.json", dir);
    const char *argv[] = {"walkbench", "bench", WB_SCENARIO_DIR "/table1.ini", "--engines", "ode-native-fixed",
                          "--dt", "5e-4", "--time", "3", "--calibrated", cal, "--out", out, NULL};
    char err[4096];
    assert_int_equal(run_cli(argv, NULL, err, sizeof err), 0);
    cJSON *root;
    const cJSON *runs = runs_of(out, &root);
    assert_int_equal(cJSON_GetArraySize(runs), 3); /* reference, the mode at its defaults, calibrated */
    const cJSON *r, *calibrated = NULL, *plain = NULL;
    cJSON_ArrayForEach(r, runs)
    {
        if (strcmp(cJSON_GetObjectItem(r, "engine")->valuestring, "ode-native-fixed")) continue;
        if (cJSON_GetObjectItem(r, "calibrated")->valuedouble == 1) calibrated = r;
        else plain = r;
    }
    assert_non_null(calibrated);
    assert_non_null(plain);
    assert_non_null(strstr(cJSON_GetObjectItem(calibrated, "settings")->valuestring, "kp = 50000, kd = 250"));
    const char *run[] = {"walkbench", "run", WB_SCENARIO_DIR "/table1.ini", "--engine", "ode-native-fixed",
                         "--settings", cal, "--time", "3", "--json", NULL};
    assert_int_equal(run_cli(run, runjson, NULL, 0), 0);
    char *rt = wb_read_file(runjson, NULL);
    cJSON *one = cJSON_Parse(rt);
    assert_non_null(one);
    const char *keys[] = {"step_length_m", "step_period_s", "peak_normal_N", "peak_friction_N"};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; ++i) {
        assert_true(cJSON_GetObjectItem(calibrated, keys[i])->valuedouble ==
                    cJSON_GetObjectItem(one, keys[i])->valuedouble);
        assert_true(cJSON_GetObjectItem(calibrated, keys[i])->valuedouble !=
                    cJSON_GetObjectItem(plain, keys[i])->valuedouble);
    }
    char md_path[1200];
    snprintf(md_path, sizeof md_path, "%s/report.md", out);
    char *md = wb_read_file(md_path, NULL);
    assert_non_null(md);
    assert_non_null(strstr(md, "## Settings that reproduce the law"));
    assert_non_null(strstr(md, "| ode-native-fixed | kp = 50000, kd = 250 (cal.json) |"));
    free(md);
    free(rt);
    cJSON_Delete(one);
    cJSON_Delete(root);
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

/* The recommendation names, scenario by scenario, the calibrated mode
 * closest to the reference among those that walk it: with one calibrated
 * mode over Tables I and II, a scenario is named exactly when that mode's
 * calibrated row walks it (Table II at these settings may fall: then it is
 * left out, and no mode walks every scenario). */
static void calibrated_pick_per_scenario(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_bench_pick_XXXXXX";
    char cal[1100], out[1100], md_path[1200];
    calibration_fixture(dir, cal, sizeof cal, out, sizeof out);
    snprintf(md_path, sizeof md_path, "%s/report.md", out);
    const char *argv[] = {"walkbench", "bench", WB_SCENARIO_DIR "/table1.ini", WB_SCENARIO_DIR "/table2.ini",
                          "--engines", "ode-native-fixed", "--dt", "5e-4", "--time", "3", "--calibrated", cal,
                          "--out", out, NULL};
    assert_int_equal(run_cli(argv, NULL, NULL, 0), 0);
    cJSON *root;
    const cJSON *runs = runs_of(out, &root), *r;
    char *md = wb_read_file(md_path, NULL);
    assert_non_null(md);
    const char *picks = strstr(md, "Scenario by scenario, the closest calibrated mode:");
    int walks = 0;
    cJSON_ArrayForEach(r, runs)
    {
        if (cJSON_GetObjectItem(r, "calibrated")->valuedouble != 1) continue;
        const char *scen = cJSON_GetObjectItem(r, "scenario")->valuestring;
        const int w = !strcmp(cJSON_GetObjectItem(r, "verdict")->valuestring, "walks");
        walks += w;
        char want[64];
        snprintf(want, sizeof want, " %s **ode-native-fixed** (worst L or T error", scen);
        const char *at = picks ? strstr(picks, want) : NULL;
        assert_true(w ? at != NULL : at == NULL);
    }
    assert_true(walks == 0 ? picks == NULL : picks != NULL);
    free(md);
    cJSON_Delete(root);
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

/* A stop that comes once every run is in (the test hook asks for it as
 * the last run is journaled) stops the bench while it re-times the pick's
 * finalists: exit 128 + SIGINT saying every run is kept, no results
 * written; resumed, it computes no run again, times the finalists and
 * writes the outputs with the pick. */
static void stop_while_retiming(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_bench_stop_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char err[8192], path[1100];
    /* the reference and ode-native at one dt: two runs, one finalist */
    const char *argv[] = {"walkbench", "bench", WB_SCENARIO_DIR "/table1.ini", "--engines", "ode-native",
                          "--dt", "1e-3", "--time", "2", "--jobs", "1", "--retime", "3", "--out", dir, NULL, NULL};
    setenv("WALKBENCH_STOP_AFTER", "2", 1);
    assert_int_equal(run_cli(argv, NULL, err, sizeof err), 128 + 2 /* SIGINT */);
    unsetenv("WALKBENCH_STOP_AFTER");
    assert_non_null(strstr(err, "while re-timing the pick's finalists: all 2 runs are kept in"));
    snprintf(path, sizeof path, "%s/results.json", dir);
    struct stat st;
    assert_int_not_equal(stat(path, &st), 0);
    argv[15] = "--resume";
    assert_int_equal(run_cli(argv, NULL, err, sizeof err), 0);
    assert_non_null(strstr(err, "2 done"));
    cJSON *root;
    runs_of(dir, &root);
    snprintf(path, sizeof path, "%s/report.md", dir);
    char *md = wb_read_file(path, NULL);
    assert_non_null(md);
    check_pick(root, md, 3);
    free(md);
    cJSON_Delete(root);
    remove_tree(dir);
}

/* Bad arguments exit 2 and write nothing. */
static void bad_arguments(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_bench_bad_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char out[1100], err[4096];
    snprintf(out, sizeof out, "%s/out", dir);
    const char *a1[] = {"walkbench", "bench", "--engines", "nope", "--out", out, NULL};
    assert_int_equal(run_cli(a1, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "unknown engine 'nope'"));
    const char *a2[] = {"walkbench", "bench", "--dt", "-1", "--out", out, NULL};
    assert_int_equal(run_cli(a2, NULL, err, sizeof err), 2);
    const char *a3[] = {"walkbench", "bench", "/nonexistent.ini", "--out", out, NULL};
    assert_int_equal(run_cli(a3, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "/nonexistent.ini: cannot open"));
    const char *a4[] = {"walkbench", "bench", "--calibrated", "/nonexistent.json", "--out", out, NULL};
    assert_int_equal(run_cli(a4, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "/nonexistent.json: cannot open: No such file or directory"));
    const char *a5[] = {"walkbench", "bench", "--retime", "101", "--out", out, NULL};
    assert_int_equal(run_cli(a5, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "--retime 101: expected"));
    const char *a6[] = {"walkbench", "bench", "--retime", "-1", "--out", out, NULL};
    assert_int_equal(run_cli(a6, NULL, err, sizeof err), 2);
    struct stat st;
    assert_int_not_equal(stat(out, &st), 0);
    rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(files_agree),
        cmocka_unit_test(calibrated_rows),
        cmocka_unit_test(calibrated_pick_per_scenario),
        cmocka_unit_test(stop_while_retiming),
        cmocka_unit_test(bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
