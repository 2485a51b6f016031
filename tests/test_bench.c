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
 * ode-forced at a far too large one, with `jobs` workers, into dir. */
static void small_bench(const char *dir, const char *jobs)
{
    const char *argv[] = {"walkbench", "bench", WB_SCENARIO_DIR "/table1.ini", "--engines",
                          "ode-native,ode-forced", "--dt", "5e-4,1e-3,0.02", "--time", "2",
                          "--jobs", jobs, "--out", dir, NULL};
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

static void files_agree(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_bench_XXXXXX";
    assert_non_null(mkdtemp(dir));
    small_bench(dir, "2");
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
    small_bench(dir1, "1");
    cJSON *root1;
    const cJSON *runs1 = runs_of(dir1, &root1);
    assert_int_equal(cJSON_GetArraySize(runs1), 7);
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
        cmocka_unit_test(bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
