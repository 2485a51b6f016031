/* Tests of scenario loading (core/src/scenario.c) and of the CLI's handling
 * of bad input: every class gets "FILE:LINE: message" naming the key, exit
 * status 2, and nothing written. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Table I, as a template with one line replaceable. */
static const char *const TABLE1[] = {
    "[model]", "m = 1", "l = 0.4", "c = 0.1", "r = 0.08", "J = 0.0096", "gamma = 0.02",
    "[contact]", "k = 1e6", "c = 1e7", "vs = 1e-4", "vd = 1e-3", "mus = 0.5", "mud = 0.4",
    "[initial]", "theta1 = 0.1655", "theta2 = -0.2479", "x0 = 0", "y0 = 0.3950",
    "omega1 = -1.2565", "omega2 = 0.0052", "vx0 = 0.4971", "vy0 = 0.0486",
};
enum { NLINES = sizeof TABLE1 / sizeof TABLE1[0] };

/* The text of TABLE1 with line `at` (1-based) replaced by `with` (NULL:
 * deleted), and `extra` appended. */
static char *scenario_text(int at, const char *with, const char *extra)
{
    size_t cap = 4096;
    char *buf = calloc(1, cap);
    for (int i = 0; i < NLINES; ++i) {
        const char *line = (i + 1 == at) ? with : TABLE1[i];
        if (!line) continue;
        strcat(buf, line);
        strcat(buf, "\n");
    }
    if (extra) strcat(buf, extra);
    return buf;
}

static int line_of(const char *key_line)
{
    for (int i = 0; i < NLINES; ++i)
        if (!strcmp(TABLE1[i], key_line)) return i + 1;
    fail_msg("no line %s", key_line);
    return 0;
}

/* Parses and expects failure with `want` (a substring) in the message. */
static void expect_error(const char *text, const char *want)
{
    wb_desc d;
    wb_error err = {{0}};
    const int rc = wb_scenario_parse("s.ini", text, strlen(text), NULL, 0, &d, &err);
    if (rc != WB_ERR_INPUT || !strstr(err.msg, want)) {
        print_error("wanted an input error containing '%s', got rc %d: '%s'\n", want, rc, err.msg);
        fail();
    }
}

static void table1_loads_exactly(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    for (int i = 0; i < 2; ++i) {
        assert_near(d.leg[i].m, 1.0, 0.0);
        assert_near(d.leg[i].l, 0.4, 0.0);
        assert_near(d.leg[i].c, 0.1, 0.0);
        assert_near(d.leg[i].r, 0.08, 0.0);
        assert_near(d.leg[i].J, 0.0096, 0.0);
    }
    assert_near(d.gamma, 0.02, 0.0);
    assert_near(d.contact.k, 1e6, 0.0);
    assert_near(d.contact.c, 1e7, 0.0);
    assert_near(d.contact.vs, 1e-4, 0.0);
    assert_near(d.contact.vd, 1e-3, 0.0);
    assert_near(d.contact.mus, 0.5, 0.0);
    assert_near(d.contact.mud, 0.4, 0.0);
    assert_near(d.init.theta1, 0.1655, 0.0);
    assert_near(d.init.theta2, -0.2479, 0.0);
    assert_near(d.init.y0, 0.3950, 0.0);
    assert_near(d.init.omega1, -1.2565, 0.0);
    assert_near(d.init.omega2, 0.0052, 0.0);
    assert_near(d.init.vx0, 0.4971, 0.0);
    assert_near(d.init.vy0, 0.0486, 0.0);
    const wb_desc d2 = load_scenario("table2.ini", NULL, 0);
    assert_near(d2.gamma, 0.11, 0.0);
    assert_near(d2.init.theta1, 0.3893, 0.0);
    assert_near(d2.init.theta2, -0.4109, 0.0);
    assert_near(d2.init.y0, 0.3737, 0.0);
    assert_near(d2.init.omega1, -2.1141, 0.0);
    assert_near(d2.init.omega2, 0.6477, 0.0);
    assert_near(d2.init.vx0, 0.7951, 0.0);
    assert_near(d2.init.vy0, 0.3162, 0.0);
    /* MODEL.md §1's check of the conventions: vx0 is leg 1's rolling speed */
    for (int k = 0; k < 2; ++k) {
        const wb_desc *t = k ? &d2 : &d;
        const double roll = -t->init.omega1 * ((t->leg[0].l - t->leg[0].r) * cos(t->init.theta1) + t->leg[0].r);
        assert_near(roll, t->init.vx0, 5e-4);
    }
}

static void overrides_and_leg2(void **state)
{
    (void)state;
    const char *sets[] = {"model.gamma=0.015", "model.m=2"};
    const wb_desc d = load_scenario("table1.ini", sets, 2);
    assert_near(d.gamma, 0.015, 0.0);
    assert_near(d.leg[0].m, 2.0, 0.0);
    assert_near(d.leg[1].m, 2.0, 0.0); /* no [leg2]: both legs */
    char *text = scenario_text(0, NULL, "[leg2]\nm = 1.5\nJ = 0\n");
    wb_desc e;
    wb_error err = {{0}};
    assert_int_equal(wb_scenario_parse("s.ini", text, strlen(text), NULL, 0, &e, &err), WB_OK);
    assert_near(e.leg[0].m, 1.0, 0.0);
    assert_near(e.leg[1].m, 1.5, 0.0);
    assert_near(e.leg[1].J, 0.0, 0.0); /* a point-mass leg is allowed */
    assert_near(e.leg[1].l, 0.4, 0.0); /* inherited from [model] */
    /* the paper's walker is the default; a point foot and a hip mass are fine */
    const char *pf[] = {"model.r=0", "model.J=0", "model.M=1"};
    const wb_desc f = load_scenario("table1.ini", pf, 3);
    assert_near(f.leg[1].r, 0.0, 0.0);
    free(text);
    /* an engine's parameter: the key is what follows the last dot */
    const char *eng[] = {"engine.ode-forced.dt=2e-5", "run.rtol=1e-9"};
    const wb_desc g = load_scenario("table1.ini", eng, 2);
    assert_int_equal(g.nsettings, 2);
    assert_string_equal(g.settings[0].engine, "ode-forced");
    assert_string_equal(g.settings[0].key, "dt");
    assert_string_equal(g.settings[0].value, "2e-5");
    assert_string_equal(g.settings[0].where, "--set engine.ode-forced.dt=2e-5");
    assert_string_equal(g.settings[1].engine, "reference");
}

static void bad_files(void **state)
{
    (void)state;
    char want[256];
    struct { const char *line, *with, *want; } cases[] = {
        /* unknown section and key */
        {"[contact]", "[contakt]", "unknown section [contakt]"},
        {"m = 1", "mass = 1", "unknown key model.mass"},
        /* text, NaN and infinity where a number belongs */
        {"m = 1", "m = one", "model.m = 'one' is not a number"},
        {"k = 1e6", "k = 1e6 N", "contact.k = '1e6 N' is not a number"},
        {"m = 1", "m = nan", "model.m = 'nan' must be a finite number"},
        {"k = 1e6", "k = inf", "contact.k = 'inf' must be a finite number"},
        {"y0 = 0.3950", "y0 = -inf", "initial.y0 = '-inf' must be a finite number"},
        /* non-physical values */
        {"m = 1", "m = 0", "model.m = 0: a leg's mass must be > 0"},
        {"m = 1", "m = -1", "model.m = -1: a leg's mass must be > 0"},
        {"J = 0.0096", "J = -0.1", "model.J = -0.1: a moment of inertia must be >= 0"},
        {"l = 0.4", "l = 0", "model.l = 0: a leg's length must be > 0"},
        {"r = 0.08", "r = -0.01", "model.r = -0.01: the foot radius"},
        {"r = 0.08", "r = 0.4", "model.r = 0.4: the foot radius"},
        {"c = 0.1", "c = -0.1", "model.c = -0.1: the centre of mass must lie on the leg"},
        {"c = 0.1", "c = 0.5", "model.c = 0.5: the centre of mass must lie on the leg"},
        {"k = 1e6", "k = 0", "contact.k = 0: the Hertz stiffness must be > 0"},
        {"c = 1e7", "c = -1", "contact.c = -1: the contact damping must be >= 0"},
        {"vs = 1e-4", "vs = 0", "contact.vs = 0: vs must be > 0"},
        {"vd = 1e-3", "vd = 1e-4", "contact.vd = 0.0001: vd must be > vs"},
        {"mus = 0.5", "mus = -0.1", "contact.mus = -0.1: a friction coefficient must be >= 0"},
        {"mud = 0.4", "mud = 0.6", "contact.mud = 0.6: the kinetic coefficient mud must not exceed"},
        {"gamma = 0.02", "gamma = 1.6", "model.gamma = 1.6: the slope must satisfy |gamma| < pi/2"},
        {"gamma = 0.02", "gamma = -1.6", "model.gamma = -1.6"},
        /* syntax */
        {"k = 1e6", "k 1e6", "syntax error"},
        {"[initial]", "[initial", "syntax error"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const int at = line_of(cases[i].line);
        char *text = scenario_text(at, cases[i].with, NULL);
        /* the message names the file and the offending line */
        snprintf(want, sizeof want, "s.ini:%d: ", at);
        expect_error(text, want);
        expect_error(text, cases[i].want);
        free(text);
    }
    /* m c^2 + J <= 0: c = 0 and J = 0 */
    char *t = scenario_text(line_of("c = 0.1"), "c = 0", "");
    char *t2 = malloc(strlen(t) + 64);
    strcpy(t2, t);
    char *j = strstr(t2, "J = 0.0096");
    memcpy(j, "J = 0     ", 10);
    expect_error(t2, "m c^2 + J must be > 0");
    free(t);
    free(t2);
    /* a missing required key names itself */
    t = scenario_text(line_of("vd = 1e-3"), NULL, NULL);
    expect_error(t, "missing required key contact.vd");
    free(t);
    /* a key given twice names both lines */
    t = scenario_text(0, NULL, "[model]\nm = 2\n");
    snprintf(want, sizeof want, "s.ini:%d: model.m given twice (first at line %d)", NLINES + 2, line_of("m = 1"));
    expect_error(t, want);
    free(t);
    /* foot shapes: a name that is none, and non-physical dimensions */
    t = scenario_text(0, NULL, "[foot]\nshape = triangle\n");
    snprintf(want, sizeof want, "s.ini:%d: foot.shape = 'triangle' must be sphere, capsule or box", NLINES + 2);
    expect_error(t, want);
    free(t);
    t = scenario_text(0, NULL, "[foot]\nshape = capsule\nradius = 0\n");
    snprintf(want, sizeof want, "s.ini:%d: foot.radius = 0: a capsule foot needs 0 < radius < l", NLINES + 3);
    expect_error(t, want);
    free(t);
    t = scenario_text(0, NULL, "[foot]\nshape = box\nheight = 0.5\n");
    expect_error(t, "foot.height = 0.5: a box foot needs 0 < height < l");
    free(t);
    /* unknown key in [run] and a bad whole number */
    t = scenario_text(0, NULL, "[run]\nsteps = 3.5\n");
    expect_error(t, "run.steps = '3.5' is not a whole number");
    free(t);
    /* a bad override names itself */
    wb_desc d;
    wb_error err = {{0}};
    const char *bad[] = {"model.m=-2"};
    t = scenario_text(0, NULL, NULL);
    assert_int_equal(wb_scenario_parse("s.ini", t, strlen(t), bad, 1, &d, &err), WB_ERR_INPUT);
    assert_non_null(strstr(err.msg, "--set model.m=-2: model.m = -2: a leg's mass must be > 0"));
    const char *bad2[] = {"model.mass=1"};
    assert_int_equal(wb_scenario_parse("s.ini", t, strlen(t), bad2, 1, &d, &err), WB_ERR_INPUT);
    assert_non_null(strstr(err.msg, "--set model.mass=1: unknown key model.mass"));
    const char *bad3[] = {"gamma=1"};
    assert_int_equal(wb_scenario_parse("s.ini", t, strlen(t), bad3, 1, &d, &err), WB_ERR_INPUT);
    assert_non_null(strstr(err.msg, "expected section.key=value"));
    free(t);
    /* NUL bytes and over-long lines are refused with their line */
    const char nul[] = "[model]\nm = 1\0\n";
    assert_int_equal(wb_scenario_parse("s.ini", nul, sizeof nul - 1, NULL, 0, &d, &err), WB_ERR_INPUT);
    assert_non_null(strstr(err.msg, "s.ini:2: NUL byte"));
    char longl[400];
    memset(longl, 'x', sizeof longl);
    memcpy(longl, "[model]\n", 8);
    longl[sizeof longl - 1] = '\n';
    assert_int_equal(wb_scenario_parse("s.ini", longl, sizeof longl, NULL, 0, &d, &err), WB_ERR_INPUT);
    assert_non_null(strstr(err.msg, "s.ini:2: line longer than"));
}

/* ---- the CLI: exit status 2 and nothing written ------------------------------ */

static void cli_rejects_bad_input(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_cli_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char path[512], out[512], err[4096];
    snprintf(path, sizeof path, "%s/bad.ini", dir);
    snprintf(out, sizeof out, "%s/out", dir);
    struct { const char *line, *with, *want; } cases[] = {
        {"[contact]", "[contakt]", "unknown section"},
        {"m = 1", "m = heavy", "model.m = 'heavy' is not a number"},
        {"k = 1e6", "k = nan", "must be a finite number"},
        {"k = 1e6", "k = -5", "contact.k = -5"},
        {"mud = 0.4", NULL, "missing required key contact.mud"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const int at = line_of(cases[i].line);
        char *text = scenario_text(at, cases[i].with, NULL);
        FILE *f = fopen(path, "w");
        fputs(text, f);
        fclose(f);
        free(text);
        const char *argv[] = {"walkbench", "run", path, "--out", out, "--json", NULL};
        assert_int_equal(run_cli(argv, NULL, err, sizeof err), 2);
        char want[600];
        snprintf(want, sizeof want, "%s:", path);
        assert_non_null(strstr(err, want));
        assert_non_null(strstr(err, cases[i].want));
        struct stat st;
        assert_int_not_equal(stat(out, &st), 0); /* nothing written */
    }
    /* bad arguments exit 2 too */
    const char *a1[] = {"walkbench", "run", path, "--steps", "many", NULL};
    assert_int_equal(run_cli(a1, NULL, err, sizeof err), 2);
    const char *a2[] = {"walkbench", "run", path, "--engine", "nope", NULL};
    assert_int_equal(run_cli(a2, NULL, err, sizeof err), 2);
    const char *a3[] = {"walkbench", "run", "/nonexistent.ini", NULL};
    assert_int_equal(run_cli(a3, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "/nonexistent.ini: cannot open"));
    const char *a4[] = {"walkbench", "frobnicate", NULL};
    assert_int_equal(run_cli(a4, NULL, err, sizeof err), 2);
    unlink(path);
    rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(table1_loads_exactly),
        cmocka_unit_test(overrides_and_leg2),
        cmocka_unit_test(bad_files),
        cmocka_unit_test(cli_rejects_bad_input),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
