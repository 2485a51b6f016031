/* Tests of `walkbench paper` (studies/paper.c): it runs the paper's
 * studies and reports every claim of docs/model.md §9 with a verdict and its
 * numbers, consistent with the fixed-point analysis run on its own, and
 * the same report with one worker as with two. */
#include "test_util.h"

#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "fixedpoint.h"
#include "walkbench/reference.h"

static void paper_reports_every_claim(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_paper_XXXXXX";
    assert_non_null(mkdtemp(dir));
    const char *argv[] = {"walkbench", "paper", "--out", dir, "--jobs", "2", NULL};
    char err[4096];
    /* the paper's scenarios are the installed ones, from any directory */
    assert_int_equal(chdir("/"), 0);
    assert_int_equal(run_cli(argv, NULL, err, sizeof err), 0);
    char path[1100];
    snprintf(path, sizeof path, "%s/paper.md", dir);
    char *md = wb_read_file(path, NULL);
    assert_non_null(md);
    const char *claims[] = {"| 1. ", "| 2. ", "| 3. ", "| 4a. ", "| 4b. ", "| 5. ", "| 6a. ", "| 6b. ", "| 6c. ", "| 7. "};
    for (size_t i = 0; i < sizeof claims / sizeof claims[0]; ++i) {
        const char *row = strstr(md, claims[i]);
        if (!row) fail_msg("claim %s missing", claims[i]);
        const char *end = strchr(row, '\n');
        const int verdict = (strstr(row, "**holds**") && strstr(row, "**holds**") < end) ||
                            (strstr(row, "**does not hold**") && strstr(row, "**does not hold**") < end) ||
                            (strstr(row, "**not measured**") && strstr(row, "**not measured**") < end);
        assert_true(verdict);
    }
    /* claim 1's numbers are the fixed point's, computed here on their own */
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_fixedpoint fp;
    wb_error e = {{0}};
    assert_int_equal(wb_fp_solve(&d, &wb_engine_reference, 1, NULL, &fp, &e), WB_OK);
    char want[64];
    snprintf(want, sizeof want, "step length %.6f m", fp.step_length);
    assert_non_null(strstr(md, want));
    /* the rigid-impact limit: three stiffnesses, and a doubling slope
     * within Garcia et al.'s "near 0.015" (test_garcia checks it closely) */
    const char *lim = strstr(md, "## Beyond the paper: the rigid-impact limit");
    assert_non_null(lim);
    assert_non_null(strstr(lim, "| 1e+06 | 0."));
    assert_non_null(strstr(lim, "| 1e+08 | 0."));
    const char *dbl = strstr(lim, "it doubles at gamma = ");
    assert_non_null(dbl);
    assert_near(strtod(dbl + strlen("it doubles at gamma = "), NULL), 0.015, 5e-4);
    /* the figures and the HTML with them inline */
    const char *figs[] = {"fig08_09_stiffness.png", "fig10_11_damping.png", "fig12_slip.png", "fig12_slip.svg",
                          "fig13_stiffness.png",
                          "fig14_damping.svg", "fig15_friction.svg", "paper.html"};
    for (size_t i = 0; i < sizeof figs / sizeof figs[0]; ++i) {
        snprintf(path, sizeof path, "%s/%s", dir, figs[i]);
        struct stat st;
        if (stat(path, &st) != 0 || st.st_size == 0) fail_msg("%s missing", figs[i]);
    }
    snprintf(path, sizeof path, "%s/paper.html", dir);
    char *html = wb_read_file(path, NULL);
    assert_non_null(strstr(html, "<svg"));
    /* it shows in a browser: the claims, engines and rigid-limit tables are
     * tables, each figure's ids its own */
    assert_html_renders(path);
    int tables = 0;
    for (const char *t = html; (t = strstr(t, "<table>")); ++t) tables++;
    assert_int_equal(tables, 3);
    /* paper.json: the same claims and verdicts as paper.md */
    snprintf(path, sizeof path, "%s/paper.json", dir);
    char *js = wb_read_file(path, NULL);
    assert_non_null(js);
    cJSON *j = cJSON_Parse(js);
    assert_non_null(j);
    const cJSON *cl = cJSON_GetObjectItem(j, "claims");
    assert_int_equal(cJSON_GetArraySize(cl), 10);
    int held = 0;
    for (int i = 0; i < 10; ++i) {
        const cJSON *o = cJSON_GetArrayItem(cl, i);
        const char *v = cJSON_GetObjectItem(o, "verdict")->valuestring;
        char row[260];
        snprintf(row, sizeof row, "| %s | **%s** |", cJSON_GetObjectItem(o, "claim")->valuestring, v);
        assert_non_null(strstr(md, row));
        held += !strcmp(v, "holds");
    }
    assert_int_equal(cJSON_GetObjectItem(j, "claims_held")->valueint, held);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(cJSON_GetObjectItem(j, "rigid_limit"), "compliant")), 3);
    cJSON_Delete(j);
    free(js);
    /* one worker gives the same report, byte for byte, also
     * when stopped after five studies and resumed (each study is
     * journaled as it is done and not run again) */
    char dir1[] = "/tmp/wb_test_paper1_XXXXXX";
    assert_non_null(mkdtemp(dir1));
    const char *argv1[] = {"walkbench", "paper", "--out", dir1, "--jobs", "1", NULL, NULL};
    setenv("WALKBENCH_STOP_AFTER", "5", 1); /* as if by Ctrl-C after the fifth */
    assert_int_equal(run_cli(argv1, NULL, err, sizeof err), 128 + SIGINT);
    unsetenv("WALKBENCH_STOP_AFTER");
    assert_non_null(strstr(err, "stopped by SIGINT: 5 of "));
    assert_non_null(strstr(err, "to resume: walkbench paper"));
    snprintf(path, sizeof path, "%s/paper.md", dir1);
    assert_null(wb_read_file(path, NULL));
    argv1[6] = "--resume";
    assert_int_equal(run_cli(argv1, NULL, err, sizeof err), 0);
    assert_non_null(strstr(err, "5 done"));
    snprintf(path, sizeof path, "%s/paper.md", dir1);
    char *md1 = wb_read_file(path, NULL);
    assert_non_null(md1);
    assert_string_equal(md1, md);
    free(md1);
    free(md);
    free(html);
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' '%s'", dir, dir1);
    assert_int_equal(system(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(paper_reports_every_claim),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
