/* walkbench export and bench --export: what a user gets and what a bad
 * request gets (docs/export.md).  The file is read back by MuJoCo's own
 * loader, from the path the command wrote, and held to the description:
 * 4 degrees of freedom, the legs' masses and inertias, the mode's dt, the
 * initial state as keyframe 0.  (That the file's walker walks as the
 * in-code build: the conformance suite's "same as in code" on the modes
 * built from it; the installed example: test_install.) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <mujoco/mujoco.h>

#include "test_util.h"

static char dir[64];

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/wb_test_export_XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf %s", dir);
    return system(cmd) == 0 ? 0 : -1;
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* The calibrated mujoco-native-fixed of the must-show, as the issue names
 * it, loaded by mj_loadXML: the description's walker and the mode's dt. */
static void mjcf_loads_in_mujoco(void **state)
{
    (void)state;
    char out[128], cal[4096];
    snprintf(out, sizeof out, "%s/w.xml", dir);
    snprintf(cal, sizeof cal, "%s/calibrated/mujoco-native-fixed.json", WB_SCENARIO_DIR);
    const char *argv[] = {"walkbench", "export", "table1", "--format", "mjcf", "--engine", "mujoco-native-fixed",
                          "--settings", cal, "--out", out, NULL};
    char err[2048];
    assert_int_equal(run_cli(argv, NULL, err, sizeof err), 0);
    assert_non_null(strstr(err, "wrote"));
    char msg[1000] = "";
    mjModel *m = mj_loadXML(out, NULL, msg, sizeof msg);
    if (!m) fail_msg("mj_loadXML: %s", msg);
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    assert_int_equal(m->nq, 4);
    assert_int_equal(m->nv, 4);
    assert_true(m->opt.timestep == 1e-4); /* mujoco-native-fixed's documented dt (mujoco_engine.h) */
    for (int i = 0; i < 2; ++i) {
        char nm[8];
        snprintf(nm, sizeof nm, "leg%d", i + 1);
        const int b = mj_name2id(m, mjOBJ_BODY, nm);
        assert_true(b >= 0);
        assert_true(m->body_mass[b] == d.leg[i].m);
        for (int k = 0; k < 3; ++k) assert_true(m->body_inertia[3 * b + k] == d.leg[i].J);
        assert_true(m->body_ipos[3 * b + 1] == -d.leg[i].c);
    }
    assert_int_equal(m->nkey, 1);
    const double q0[4] = {d.init.x0, d.init.y0, d.init.theta1, d.init.theta2};
    for (int k = 0; k < 4; ++k) assert_true(m->key_qpos[k] == q0[k]);
    mj_deleteModel(m);
}

/* Standard output when there is no --out; the same text as the file. */
static void stdout_is_the_file(void **state)
{
    (void)state;
    char out[128], printed[128];
    snprintf(out, sizeof out, "%s/d.xml", dir);
    snprintf(printed, sizeof printed, "%s/d.stdout", dir);
    const char *a[] = {"walkbench", "export", "table2", "--format", "mjcf", "--engine", "mujoco-default", "--out",
                       out, NULL};
    const char *b[] = {"walkbench", "export", "table2", "--format", "mjcf", "--engine", "mujoco-default", NULL};
    assert_int_equal(run_cli(a, NULL, NULL, 0), 0);
    assert_int_equal(run_cli(b, printed, NULL, 0), 0);
    char cmd[512];
    snprintf(cmd, sizeof cmd, "cmp -s %s %s", out, printed);
    assert_int_equal(system(cmd), 0);
}

/* Bad requests: exit 2, the message naming what is wrong (and, for a mode
 * that writes no such file, the modes that do), nothing written. */
static void bad_requests(void **state)
{
    (void)state;
    char out[128], err[2048];
    snprintf(out, sizeof out, "%s/bad.xml", dir);
    const char *no_format[] = {"walkbench", "export", "table1", "--out", out, NULL};
    assert_int_equal(run_cli(no_format, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "--format"));
    const char *bad_format[] = {"walkbench", "export", "table1", "--format", "usd", "--out", out, NULL};
    assert_int_equal(run_cli(bad_format, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "--format usd"));
    const char *per_step[] = {"walkbench", "export", "table1", "--format", "mjcf", "--engine", "mujoco-native",
                              "--out", out, NULL};
    assert_int_equal(run_cli(per_step, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "re-derived"));
    assert_non_null(strstr(err, "mujoco-native-fixed")); /* the modes that can */
    const char *loaded[] = {"walkbench", "export", "table1", "--format", "mjcf", "--engine", "mujoco-mjcf-default",
                            "--out", out, NULL};
    assert_int_equal(run_cli(loaded, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "export mujoco-default")); /* its twin writes its file */
    const char *reference[] = {"walkbench", "export", "table1", "--format", "mjcf", "--engine", "reference",
                               "--out", out, NULL};
    assert_int_equal(run_cli(reference, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "reference writes no model file"));
    const char *bad_key[] = {"walkbench", "export", "table1", "--format", "mjcf", "--set", "model.m=-1", "--out",
                             out, NULL};
    assert_int_equal(run_cli(bad_key, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "model.m"));
    assert_false(exists(out));
    /* an unwritable --out: exit 1 naming the file */
    const char *nowhere[] = {"walkbench", "export", "table1", "--format", "mjcf", "--out", "/nonexistent/w.xml", NULL};
    assert_int_equal(run_cli(nowhere, NULL, err, sizeof err), 1);
    assert_non_null(strstr(err, "/nonexistent/w.xml"));
    /* --export is for the scenarios' bench */
    const char *pop[] = {"walkbench", "bench", "--population", "4", "--export", out, NULL};
    assert_int_equal(run_cli(pop, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "--export"));
}

/* --help says every format's limits. */
static void help_says_the_limits(void **state)
{
    (void)state;
    char out[128];
    snprintf(out, sizeof out, "%s/help.txt", dir);
    const char *argv[] = {"walkbench", "export", "--help", NULL};
    assert_int_equal(run_cli(argv, out, NULL, 0), 0);
    FILE *f = fopen(out, "r");
    assert_non_null(f);
    char text[8192];
    const size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = '\0';
    const char *said[] = {"  mjcf ", "  urdf ", "  sdf ", "stance/swing rule", "1e-9 kg", "no planar joint",
                          "--format", "--out FILE"};
    for (size_t k = 0; k < sizeof said / sizeof said[0]; ++k)
        if (!strstr(text, said[k])) fail_msg("export --help does not say \"%s\"", said[k]);
}

/* bench --export writes each mode's file, the calibrated one too, and the
 * report names them; each loads in MuJoCo. */
static void bench_exports(void **state)
{
    (void)state;
    char models[128], out[128], err[4096];
    snprintf(models, sizeof models, "%s/models", dir);
    snprintf(out, sizeof out, "%s/bench", dir);
    const char *argv[] = {"walkbench", "bench", "table1", "--engines", "mujoco-native-fixed", "--time", "1",
                          "--retime", "0", "--jobs", "2", "--export", models, "--out", out, NULL};
    assert_int_equal(run_cli(argv, NULL, err, sizeof err), 0);
    const char *files[] = {"mujoco-native-fixed.xml", "mujoco-native-fixed-calibrated.xml"};
    char report[256];
    snprintf(report, sizeof report, "%s/report.md", out);
    FILE *f = fopen(report, "r");
    assert_non_null(f);
    static char md[1 << 20];
    const size_t n = fread(md, 1, sizeof md - 1, f);
    fclose(f);
    md[n] = '\0';
    assert_non_null(strstr(md, "## Model files"));
    for (int k = 0; k < 2; ++k) {
        char path[512], msg[1000] = "";
        snprintf(path, sizeof path, "%s/table1/%s", models, files[k]);
        assert_non_null(strstr(md, path));
        mjModel *m = mj_loadXML(path, NULL, msg, sizeof msg);
        if (!m) fail_msg("%s: %s", path, msg);
        mj_deleteModel(m);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(mjcf_loads_in_mujoco),
        cmocka_unit_test(stdout_is_the_file),
        cmocka_unit_test(bad_requests),
        cmocka_unit_test(help_says_the_limits),
        cmocka_unit_test(bench_exports),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
