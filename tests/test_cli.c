/* Tests of the CLI's outputs: the JSON object, and the files of --out,
 * consistent with each other and written atomically. */
#include "test_util.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int count_lines(const char *text)
{
    int n = 0;
    for (const char *p = text; *p; ++p) n += *p == '\n';
    return n;
}

static void json_and_files_agree(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_out_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char out[512], stdout_path[512], path[600];
    snprintf(out, sizeof out, "%s/run", dir);
    snprintf(stdout_path, sizeof stdout_path, "%s/stdout.json", dir);
    const char *argv[] = {"walkbench", "run", WB_SCENARIO_DIR "/table1.ini", "--steps", "12",
                          "--out", out, "--json", NULL};
    assert_int_equal(run_cli(argv, stdout_path, NULL, 0), 0);

    char *text = wb_read_file(stdout_path, NULL);
    cJSON *j = cJSON_Parse(text);
    assert_non_null(j);
    const char *keys[] = {"engine", "fell", "fall_reason", "fall_time_s", "steps", "gait_period",
                          "step_length_m", "step_period_s", "speed_mps", "peak_normal_N",
                          "peak_friction_N", "sim_s", "wall_s", "last_steps"};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; ++i)
        assert_non_null(cJSON_GetObjectItemCaseSensitive(j, keys[i]));
    assert_string_equal(cJSON_GetObjectItem(j, "engine")->valuestring, "reference");
    assert_true(cJSON_IsFalse(cJSON_GetObjectItem(j, "fell")));
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(j, "fall_reason")));
    assert_int_equal(cJSON_GetObjectItem(j, "steps")->valueint, 12);
    /* the description is complete: [initial] and [run] too (test_scenario checks every key) */
    const cJSON *desc = cJSON_GetObjectItem(j, "description");
    assert_true(cJSON_IsNumber(cJSON_GetObjectItem(cJSON_GetObjectItem(desc, "initial"), "theta1_rad")));
    assert_true(cJSON_IsNumber(cJSON_GetObjectItem(cJSON_GetObjectItem(desc, "run"), "period_tol")));
    const cJSON *last = cJSON_GetObjectItem(j, "last_steps");
    assert_true(cJSON_GetArraySize(last) > 0);
    const char *skeys[] = {"leg", "t_s", "length_m", "period_s", "peak_normal_N",
                           "peak_friction_N", "slipped"};
    const cJSON *s0 = cJSON_GetArrayItem(last, 0);
    for (size_t i = 0; i < sizeof skeys / sizeof skeys[0]; ++i)
        assert_non_null(cJSON_GetObjectItemCaseSensitive(s0, skeys[i]));

    /* summary.json is the same object (but for the wall time) */
    snprintf(path, sizeof path, "%s/summary.json", out);
    char *stext = wb_read_file(path, NULL);
    cJSON *sj = cJSON_Parse(stext);
    assert_non_null(sj);
    cJSON_DeleteItemFromObject(j, "wall_s");
    cJSON_DeleteItemFromObject(sj, "wall_s");
    cJSON_DeleteItemFromObject(j, "real_time_factor");
    cJSON_DeleteItemFromObject(sj, "real_time_factor");
    assert_true(cJSON_Compare(j, sj, 1));

    /* steps.csv: a header and one row per complete step (strikes - 1) */
    snprintf(path, sizeof path, "%s/steps.csv", out);
    char *steps = wb_read_file(path, NULL);
    assert_int_equal(count_lines(steps), 1 + 11);
    /* its last row's length is the JSON's last step length */
    const char *lastrow = steps + strlen(steps) - 1;
    while (lastrow > steps && lastrow[-1] != '\n') --lastrow;
    double fields[8];
    assert_int_equal(sscanf(lastrow, "%lf,%lf,%lf,%lf,%lf,%lf", &fields[0], &fields[1], &fields[2],
                            &fields[3], &fields[4], &fields[5]), 6);
    const cJSON *ls = cJSON_GetArrayItem(last, cJSON_GetArraySize(last) - 1);
    assert_near(fields[5], cJSON_GetObjectItem(ls, "length_m")->valuedouble, 1e-12);

    /* trajectory.csv: a header and samples ending at the last strike */
    snprintf(path, sizeof path, "%s/trajectory.csv", out);
    char *traj = wb_read_file(path, NULL);
    assert_non_null(strstr(traj, "t_s,x0_m,y0_m,theta1_rad"));
    assert_true(count_lines(traj) > 100);
    assert_non_null(strstr(traj, "heel_strike"));

    /* nothing half-written is left behind */
    DIR *dd = opendir(out);
    struct dirent *e;
    int files = 0;
    while ((e = readdir(dd))) {
        if (e->d_name[0] == '.') continue;
        assert_null(strstr(e->d_name, ".tmp"));
        files++;
    }
    closedir(dd);
    assert_int_equal(files, 4); /* trajectory.csv, steps.csv, summary.json, walker.html */

    cJSON_Delete(j);
    cJSON_Delete(sj);
    free(text);
    free(stext);
    free(steps);
    free(traj);
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

/* walkbench dump: a scenario file that loads back to the description, and
 * walkbench keys: the key list with units and defaults. */
static void dump_and_keys(void **state)
{
    (void)state;
    char path[] = "/tmp/wb_test_dump_XXXXXX";
    const int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    const char *argv[] = {"walkbench", "dump", WB_SCENARIO_DIR "/garcia.ini", "--set", "model.gamma=0.015",
                          "--set", "engine.reference.rtol=1e-7", NULL}; /* the engine every build has */
    assert_int_equal(run_cli(argv, path, NULL, 0), 0);
    const char *sets[] = {"model.gamma=0.015"};
    const wb_desc want = load_scenario("garcia.ini", sets, 1);
    wb_desc got;
    wb_error err = {{0}};
    assert_int_equal(wb_scenario_load(path, NULL, 0, &got, &err), WB_OK);
    assert_memory_equal(&got, &want, offsetof(wb_desc, run) + sizeof want.run);
    assert_int_equal(got.nsettings, 1);
    assert_string_equal(got.settings[0].value, "1e-7");
    const char *bad[] = {"walkbench", "dump", WB_SCENARIO_DIR "/garcia.ini", "--sett", "x", NULL};
    assert_int_equal(run_cli(bad, NULL, NULL, 0), 2);
    const char *keys[] = {"walkbench", "keys", NULL};
    assert_int_equal(run_cli(keys, path, NULL, 0), 0);
    char *text = wb_read_file(path, NULL);
    assert_non_null(strstr(text, "    g           gravity [m/s^2]; > 0  (default 9.8)"));
    free(text);
    unlink(path);
}

/* --period beyond int is refused by name with exit 2 (it was once cast
 * to int first, 2^32 + 1 became 1 and period one ran with exit 0). */
static void fixedpoint_period_out_of_range(void **state)
{
    (void)state;
    const char *const bad[] = {"4294967297", "99999999999999999999", "-4294967295", "17", "0", "2x"};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        const char *argv[] = {"walkbench", "fixedpoint", WB_SCENARIO_DIR "/table1.ini", "--period", bad[i], NULL};
        char err[512];
        assert_int_equal(run_cli(argv, NULL, err, sizeof err), 2);
        assert_non_null(strstr(err, "--period"));
        assert_non_null(strstr(err, bad[i]));
    }
}

/* Table I with `what` appended or `from` replaced by `to`, in dir/name. */
static void variant(const char *dir, const char *name, const char *from, const char *to, const char *what,
                    char *path, size_t len)
{
    char *text = wb_read_file(WB_SCENARIO_DIR "/table1.ini", NULL);
    assert_non_null(text);
    snprintf(path, len, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    assert_non_null(f);
    char *at = from ? strstr(text, from) : NULL;
    if (from) assert_non_null(at);
    if (at) {
        fwrite(text, 1, (size_t)(at - text), f);
        fputs(to, f);
        fputs(at + strlen(from), f);
    } else {
        fputs(text, f);
    }
    if (what) fputs(what, f);
    assert_int_equal(fclose(f), 0);
    free(text);
}

/* fixedpoint's exit status: 1 when the solver finds no fixed point
 * (a walker that falls on a slope of 0.3), 2 only for bad input (a box foot,
 * which the reference core cannot build; it was reported as a fall). */
static void fixedpoint_exit_status(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_fp_XXXXXX", steep[600], box[600];
    assert_non_null(mkdtemp(dir));
    variant(dir, "steep.ini", "\ngamma = 0.02", "\ngamma = 0.3", NULL, steep, sizeof steep);
    variant(dir, "box.ini", NULL, NULL, "\n[foot]\nshape = box\n", box, sizeof box);
    char err[512];
    const char *a1[] = {"walkbench", "fixedpoint", steep, NULL};
    assert_int_equal(run_cli(a1, NULL, err, sizeof err), 1);
    const char *a2[] = {"walkbench", "fixedpoint", steep, "--json", NULL};
    assert_int_equal(run_cli(a2, NULL, err, sizeof err), 1);
    const char *a3[] = {"walkbench", "fixedpoint", box, NULL};
    assert_int_equal(run_cli(a3, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "box"));
    /* along a key, a value without a fixed point is a result of the continuation */
    const char *a4[] = {"walkbench", "fixedpoint", steep, "--vary", "model.gamma=0.3:0.3:0.1", NULL};
    assert_int_equal(run_cli(a4, NULL, err, sizeof err), 0);
    char cmd[700];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

/* --period 3 on Table I finds the period-one gait and says so: "period" 1
 * in the JSON, the period asked beside it. */
static void fixedpoint_reports_least_period(void **state)
{
    (void)state;
    char out[] = "/tmp/wb_test_fp_json_XXXXXX";
    const int fd = mkstemp(out);
    assert_true(fd >= 0);
    close(fd);
    const char *argv[] = {"walkbench", "fixedpoint", WB_SCENARIO_DIR "/table1.ini", "--period", "3", "--json", NULL};
    assert_int_equal(run_cli(argv, out, NULL, 0), 0);
    char *text = wb_read_file(out, NULL);
    unlink(out);
    cJSON *j = cJSON_Parse(text);
    assert_non_null(j);
    assert_true(cJSON_IsTrue(cJSON_GetObjectItem(j, "converged")));
    assert_int_equal(cJSON_GetObjectItem(j, "period")->valueint, 1);
    assert_int_equal(cJSON_GetObjectItem(j, "requested_period")->valueint, 3);
    assert_near(cJSON_GetObjectItem(j, "step_length_m")->valuedouble, 0.1927404906, 2e-9);
    cJSON_Delete(j);
    free(text);
}

/* An option the command line does not know is named as such, and an
 * option given without its value is named with the value it wants: each
 * with exit status 2.  (The option table's first row, --engine, once
 * took the blame for every unknown option.) */
static void unknown_and_valueless_options(void **state)
{
    (void)state;
    char err[1024];
    const char *unknown[] = {"walkbench", "run", "--bogus", NULL};
    assert_int_equal(run_cli(unknown, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "unknown option --bogus"));
    const char *valueless[] = {"walkbench", "run", WB_SCENARIO_DIR "/table1.ini", "--time", NULL};
    assert_int_equal(run_cli(valueless, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "--time needs a value"));
    const char *first[] = {"walkbench", "run", "--engine", NULL};
    assert_int_equal(run_cli(first, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "--engine needs a value"));
}

/* An unknown option is named with the option of the command it most
 * likely mistypes (edit distance among the command's own options, or the
 * one it begins: an abbreviation is not taken for the option, which a new
 * option could make ambiguous), and without a guess when none is near:
 * exit status 2 each. */
static void unknown_option_with_its_nearest(void **state)
{
    (void)state;
    static const struct { const char *cmd, *opt, *want; } cases[] = {
        {"run", "--tme", "unknown option --tme (did you mean --time?)"},
        {"run", "--tim", "unknown option --tim (did you mean --time?)"},     /* a prefix */
        {"run", "--engnie", "unknown option --engnie (did you mean --engine?)"}, /* two letters swapped */
        {"run", "-time", "unknown option -time (did you mean --time?)"},     /* one dash */
        {"bench", "--engine", "--engine is not an option of bench"},          /* another command's */
        {"sweep", "--vari", "unknown option --vari (did you mean --vary?)"},
        {"paper", "--bogus", "unknown option --bogus (see 'walkbench paper --help')"},
        {"keys", "--frob", "unknown option --frob (see 'walkbench keys --help')"},
    };
    char err[1024];
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const char *argv[] = {"walkbench", cases[i].cmd, WB_SCENARIO_DIR "/table1.ini", cases[i].opt, "1", NULL};
        assert_int_equal(run_cli(argv, NULL, err, sizeof err), 2);
        if (!strstr(err, cases[i].want)) fail_msg("walkbench %s %s said: %s", cases[i].cmd, cases[i].opt, err);
    }
}

/* A value that is an option is refused as the missing value it is:
 * "--engine --time 0.3" once ran an engine named --time, "--out --json"
 * made a directory named --json.  A negative number stays a value. */
static void option_is_no_value(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_optval_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char cwd[4096], err[1024];
    assert_non_null(getcwd(cwd, sizeof cwd));
    assert_int_equal(chdir(dir), 0); /* where --out --json made its folder */
    const char *engine[] = {"walkbench", "run", WB_SCENARIO_DIR "/table1.ini", "--engine", "--time", "0.3", NULL};
    assert_int_equal(run_cli(engine, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "--engine needs a value (NAME), not the option --time"));
    const char *out[] = {"walkbench", "run", WB_SCENARIO_DIR "/table1.ini", "--time", "0.01", "--out", "--json", NULL};
    const int rc = run_cli(out, NULL, err, sizeof err);
    struct stat st;
    const int made = stat("--json", &st) == 0;
    if (made) remove_tree("--json");
    assert_int_equal(chdir(cwd), 0);
    rmdir(dir);
    assert_int_equal(rc, 2);
    assert_false(made);
    assert_non_null(strstr(err, "--out needs a value (DIR), not the option --json"));
    /* a negative number is a value, refused by its range, not as an option */
    const char *neg[] = {"walkbench", "run", WB_SCENARIO_DIR "/table1.ini", "--time", "-0.1", NULL};
    assert_int_equal(run_cli(neg, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "--time -0.1: expected a number from 1e-06 to 1e+07"));
}

/* An empty list, an empty item and an item given twice are refused by
 * name, before any run and with nothing written: "--engines ," once ran
 * all the modes, "--dt 1e-4,1e-4" each step twice.  A key given twice to
 * a repeatable option is refused as a scenario file refuses it. */
static void lists_without_empty_or_twice(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_lists_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char out[600], err[2048];
    snprintf(out, sizeof out, "%s/out", dir);
    static const struct { const char *opt, *value, *want; } cases[] = {
        {"--engines", ",", "--engines ',': an empty item"},
        {"--engines", "", "--engines '': an empty list"},
        {"--engines", "ode-forced,,reference", "--engines 'ode-forced,,reference': an empty item"},
        {"--engines", "reference,reference", "--engines reference given twice"},
        {"--dt", "1e-4,,5e-4", "--dt '1e-4,,5e-4': an empty item"},
        {"--dt", "1e-4,1e-4", "--dt 1e-4 given twice"},
        {"--dt", "1e-4,0.0001", "--dt 0.0001 given twice (as 0.0001)"}, /* the same number */
        {"--set", "", "--set needs a value (S.K=V), not an empty one"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        /* the bench that would run is short: 10 ms per run */
        const char *argv[] = {"walkbench", "bench", WB_SCENARIO_DIR "/table1.ini", "--time", "0.01", "--calibrated",
                              "none", "--out", out, cases[i].opt, cases[i].value, NULL};
        const int rc = run_cli_within(argv, NULL, err, sizeof err, 600);
        struct stat st;
        const int wrote = stat(out, &st) == 0;
        if (wrote) remove_tree(out);
        if (rc != 2 || wrote || !strstr(err, cases[i].want))
            fail_msg("bench %s '%s': exit %d, %s, said: %s", cases[i].opt, cases[i].value, rc,
                     wrote ? "wrote its folder" : "wrote nothing", err);
    }
    const char *dt2[] = {"walkbench", "bench", "--dt", "1e-4", "--dt", "1e-4", "--out", out, NULL};
    assert_int_equal(run_cli(dt2, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "--dt 1e-4 given twice"));
    const char *set2[] = {"walkbench", "run", WB_SCENARIO_DIR "/table1.ini", "--time", "0.01", "--set",
                          "model.gamma=0.01", "--set", "model.gamma=0.02", NULL};
    assert_int_equal(run_cli(set2, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "--set model.gamma given twice"));
    rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(json_and_files_agree),
        cmocka_unit_test(unknown_and_valueless_options),
        cmocka_unit_test(unknown_option_with_its_nearest),
        cmocka_unit_test(option_is_no_value),
        cmocka_unit_test(lists_without_empty_or_twice),
        cmocka_unit_test(dump_and_keys),
        cmocka_unit_test(fixedpoint_period_out_of_range),
        cmocka_unit_test(fixedpoint_exit_status),
        cmocka_unit_test(fixedpoint_reports_least_period),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
