/* Tests of scenario loading (core/src/scenario.c) and of the CLI's handling
 * of bad input: every class gets "FILE:LINE: message" naming the key, exit
 * status 2, and nothing written. */
#include "test_util.h"

#include "engines.h"
#include "walkbench/fields.h"
#include "walkbench/report.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <fcntl.h>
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
    /* docs/model.md §1's check of the conventions: vx0 is leg 1's rolling speed */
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
    assert_string_equal(g.settings[0].where, "override engine.ode-forced.dt=2e-5");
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
        {"k = 1e6", "k = 0", "contact.k = 0: the Hertz stiffness must satisfy 0 < k <= 1e+12"},
        {"c = 1e7", "c = -1", "contact.c = -1: the contact damping must be >= 0"},
        {"vs = 1e-4", "vs = 0", "contact.vs = 0: vs must be >= 1e-06 m/s"},
        {"vd = 1e-3", "vd = 1e-4", "contact.vd = 0.0001: vd must be >= vs + 1e-06 m/s"},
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
    assert_non_null(strstr(err.msg, "override model.m=-2: model.m = -2: a leg's mass must be > 0"));
    const char *bad2[] = {"model.mass=1"};
    assert_int_equal(wb_scenario_parse("s.ini", t, strlen(t), bad2, 1, &d, &err), WB_ERR_INPUT);
    assert_non_null(strstr(err.msg, "override model.mass=1: unknown key model.mass"));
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
    /* the limit, docs/inputs.md's: 198 characters and a newline fill
     * inih's line buffer of INI_MAX_LINE = 200 bytes with its NUL */
    for (int n = 198; n <= 199; ++n) {
        char *text = scenario_text(0, NULL, NULL);
        const size_t at = strlen(text);
        text = realloc(text, at + (size_t)n + 2);
        memset(text + at, ';', (size_t)n);
        strcpy(text + at + n, "\n");
        const int rc = wb_scenario_parse("s.ini", text, strlen(text), NULL, 0, &d, &err);
        if (n == 198) {
            assert_int_equal(rc, WB_OK);
        } else {
            snprintf(want, sizeof want, "s.ini:%d: line longer than 198 characters", NLINES + 1);
            assert_int_equal(rc, WB_ERR_INPUT);
            assert_non_null(strstr(err.msg, want));
        }
        free(text);
    }
}

/* ---- the field table: loader, dump, JSON ------------------------------------- */

/* The bounds that keep a problem resolvable (desc.h's WB_*_MIN, _MAX):
 * each input that passed validation and then never finished (issue 20:
 * vs = 1e-16 and r = 1e-314 ran for ever, omega1 = 1e30 for 30 s,
 * quiet = 4.9e-324 turned the no-heel-strike check off, theta1 = 1e300
 * hung ODE's modes) is refused naming
 * its file, line and key, the bound and its reason; the value on each
 * bound loads; so do the shipped scenarios (dump_loads_back_identical) and
 * every documented study's values. */
static void bounds_refuse_what_never_finishes(void **state)
{
    (void)state;
    /* the bounds as Table I's numbers make them: 100 sqrt(g/l) with g = 9.8
     * and l = 0.4, 100 sqrt(g l), 1e-6 l; written here from their formulas */
    char rate[64], speed[64], foot[64];
    snprintf(rate, sizeof rate, "|omega1| must be <= 100 sqrt(g/l) = %.6g rad/s", 100 * sqrt(9.8 / 0.4));
    snprintf(speed, sizeof speed, "|vy0| must be <= 100 sqrt(g l) = %.6g m/s", 100 * sqrt(9.8 * 0.4));
    snprintf(foot, sizeof foot, "or >= 1e-06 l = %.6g m", 1e-6 * 0.4);
    struct { const char *line, *with, *extra, *key, *rule, *reason; } cases[] = {
        {"vs = 1e-4", "vs = 1e-16", NULL, "contact.vs = 1e-16", "vs must be >= 1e-06 m/s", "velocity error"},
        {"vd = 1e-3", "vd = 1.005e-4", NULL, "contact.vd = 0.0001005", "vd must be >= vs + 1e-06 m/s",
         "velocity error"},
        {"r = 0.08", "r = 1e-314", NULL, "model.r = 1e-314", foot, "underflow"},
        {"k = 1e6", "k = 1e20", NULL, "contact.k = 1e+20", "0 < k <= 1e+12", "diamond"},
        {"omega1 = -1.2565", "omega1 = 1e30", NULL, "initial.omega1 = 1e+30", rate, "energy m g l"},
        {"theta1 = 0.1655", "theta1 = 1e300", NULL, "initial.theta1 = 1e+300", "|theta1| <= 2 pi rad", "every pose"},
        {"vy0 = 0.0486", "vy0 = -1e3", NULL, "initial.vy0 = -1000", speed, "energy m g l"},
        {NULL, NULL, "[run]\nquiet = 4.9e-324\n", "run.quiet = 4.94066e-324", "must be >= 0.001 s", "sign test"},
        {NULL, NULL, "[leg2]\nr = 1e-9\n", "leg2.r = 1e-09", foot, "underflow"},
    };
    char want[600];
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const int at = cases[i].line ? line_of(cases[i].line) : NLINES + 2; /* an extra's key line */
        char *text = scenario_text(cases[i].line ? at : 0, cases[i].with, cases[i].extra);
        snprintf(want, sizeof want, "s.ini:%d: %s: ", at, cases[i].key);
        expect_error(text, want);
        expect_error(text, cases[i].rule);
        expect_error(text, cases[i].reason);
        free(text);
    }
    /* on each bound: loads */
    const char *on[] = {"contact.vs=1e-6", "contact.vd=0.000101", "model.r=4e-7", "model.r=0", "contact.k=1e12",
                        "initial.omega1=494.9", "initial.vx0=-197.9", "run.quiet=1e-3", "initial.theta2=-6.283185"};
    for (size_t i = 0; i < sizeof on / sizeof on[0]; ++i) {
        wb_desc d;
        wb_error err = {{0}};
        char *text = scenario_text(0, NULL, NULL);
        if (wb_scenario_parse("s.ini", text, strlen(text), &on[i], 1, &d, &err) != WB_OK)
            fail_msg("%s on its bound is refused: %s", on[i], err.msg);
        free(text);
    }
    /* the documented studies' extremes (docs/model.md §9, studies/paper.c):
     * k 0.5e6 to 1.5e6, c 0 to 2.6e7, the low friction pair, Simbody's
     * curve; Garcia's walker made rigid to k = 1e8 with c = 1e4 k */
    const char *t1[][2] = {{"contact.k=0.5e6", "contact.c=0"}, {"contact.k=1.5e6", "contact.c=2.6e7"},
                           {"contact.mus=0.2", "contact.mud=0.1"}, {"contact.friction=hollars", "model.gamma=0.11"}};
    for (size_t i = 0; i < sizeof t1 / sizeof t1[0]; ++i) load_scenario("table1.ini", t1[i], 2);
    const char *rigid[] = {"contact.k=1e8", "contact.c=1e12"};
    load_scenario("garcia.ini", rigid, 2);

    /* through the command: exit 2 in bounded time, naming the override, on
     * the reference and (where built) simbody-native, before any work */
    const char *engines[] = {"reference", "simbody-native"};
    for (int e = 0; e < 2; ++e) {
        if (!wb_engine_find(engines[e])) {
            print_message("%s: not built, its command line not run\n", engines[e]);
            continue;
        }
        const char *sets[] = {"contact.vs=1e-16", "model.r=1e-314", "initial.omega1=1e30", "run.quiet=4.9e-324"};
        for (int i = 0; i < 4; ++i) {
            const char *argv[] = {"walkbench", "run", "table1", "--engine", engines[e], "--time", "0.001",
                                  "--set", sets[i], NULL};
            char err[4096];
            assert_int_equal(run_cli_within(argv, NULL, err, sizeof err, 30), 2); /* it ran > 60 s */
            snprintf(want, sizeof want, "override %s: ", sets[i]);
            assert_non_null(strstr(err, want));
            assert_non_null(strstr(err, "must be"));
        }
    }
}

/* Every byte of wb_desc before the engine settings is a field's, or the
 * padding after an int-sized one: a member added without a row fails here. */
static void table_covers_the_description(void **state)
{
    (void)state;
    const size_t end = offsetof(wb_desc, nsettings);
    unsigned char owner[sizeof(wb_desc)] = {0};
    for (int i = 0; i < WB_NFIELDS; ++i) {
        const wb_field *f = &wb_desc_fields[i];
        assert_non_null(f->section);
        assert_non_null(f->key);
        assert_non_null(f->unit);
        assert_non_null(f->json);
        assert_non_null(f->help);
        assert_true(f->offset + wb_field_size(f) <= end);
        assert_ptr_equal(wb_field_find(f->section, f->key), f);
        assert_ptr_equal(wb_field_at(f->offset), f);
        assert_false(f->required && f->inherit);
        if (f->bounds) assert_non_null(f->what);
        for (size_t b = f->offset; b < f->offset + wb_field_size(f); ++b) {
            assert_int_equal(owner[b], 0); /* no two rows share a byte */
            owner[b] = 1;
        }
        for (int j = 0; j < i; ++j) assert_string_not_equal(wb_desc_fields[j].json, f->json);
    }
    for (size_t b = 0; b < end; ++b) {
        if (owner[b]) continue;
        int padding = 0;
        for (int i = 0; i < WB_NFIELDS; ++i) {
            const wb_field *f = &wb_desc_fields[i];
            const size_t after = f->offset + wb_field_size(f);
            padding |= wb_field_size(f) < sizeof(double) && b >= after && b < after + sizeof(double) - wb_field_size(f);
        }
        if (!padding) fail_msg("byte %zu of wb_desc belongs to no field of the table", b);
    }
    /* the defaults are valid and are the table's */
    const wb_desc d = wb_desc_default();
    wb_error err = {{0}};
    assert_int_equal(wb_desc_validate(&d, &err, NULL, NULL), WB_OK);
    assert_near(d.leg[1].J, wb_field_find("model", "J")->def, 0.0);
    assert_near(d.run.quiet, WB_QUIET_LIMIT, 0.0);
}

/* a and b are the same description: every field's bytes (driven by the
 * table) and every engine setting's engine, key and value. */
static void assert_same_desc(const wb_desc *a, const wb_desc *b)
{
    for (int i = 0; i < WB_NFIELDS; ++i) {
        const wb_field *f = &wb_desc_fields[i];
        if (memcmp((const char *)a + f->offset, (const char *)b + f->offset, wb_field_size(f)) != 0)
            fail_msg("%s.%s: %.17g != %.17g", f->section, f->key, wb_field_get(f, a), wb_field_get(f, b));
    }
    assert_int_equal(a->nsettings, b->nsettings);
    for (int i = 0; i < a->nsettings; ++i) {
        assert_string_equal(a->settings[i].engine, b->settings[i].engine);
        assert_string_equal(a->settings[i].key, b->settings[i].key);
        assert_string_equal(a->settings[i].value, b->settings[i].value);
    }
}

/* The dump of d as text (caller frees). */
static char *dump_text(const wb_desc *d)
{
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    assert_non_null(f);
    assert_int_equal(wb_scenario_dump(f, d), WB_OK);
    fclose(f);
    return text;
}

/* dump -> load gives d again, and dumping that gives the same text. */
static wb_desc round_trip(const wb_desc *d, const char *const *sets, int n)
{
    char *text = dump_text(d);
    wb_desc back;
    wb_error err = {{0}};
    if (wb_scenario_parse("dump.ini", text, strlen(text), sets, n, &back, &err) != WB_OK)
        fail_msg("the dump of %s does not load: %s\n%s", d->name, err.msg, text);
    if (n == 0) {
        assert_same_desc(d, &back);
        snprintf(back.name, sizeof back.name, "%s", d->name);
        char *again = dump_text(&back);
        assert_string_equal(text, again);
        free(again);
    }
    free(text);
    return back;
}

static void dump_loads_back_identical(void **state)
{
    (void)state;
    /* every scenario shipped, as it is and with overrides */
    DIR *dir = opendir(WB_SCENARIO_DIR);
    assert_non_null(dir);
    int n = 0;
    const char *sets[] = {"model.gamma=0.015", "contact.k=1.5e6", "initial.theta1=0.30000000000000004",
                          "run.steps=7", "foot.shape=box", "contact.enabled=false", "leg2.m=0.3333333333333333",
                          "engine.ode-forced.dt=2e-5", "run.rtol=1e-9", "engine.bullet-forced.iterations=40",
                          "engine.ode-forced.stepper=quick"};
    for (struct dirent *e; (e = readdir(dir));) {
        const size_t len = strlen(e->d_name);
        if (len < 5 || strcmp(e->d_name + len - 4, ".ini") != 0) continue;
        const wb_desc d = load_scenario(e->d_name, NULL, 0);
        round_trip(&d, NULL, 0);
        const wb_desc v = load_scenario(e->d_name, sets, sizeof sets / sizeof sets[0]);
        assert_int_equal(v.nsettings, 4);
        round_trip(&v, NULL, 0);
        ++n;
    }
    closedir(dir);
    assert_true(n >= 3);

    /* a [leg2] section, [engine.NAME] sections, [run] aliases, every foot
     * key, numbers that need 17 digits and a negative zero */
    char *text = scenario_text(0, NULL,
                               "[leg2]\nm = 1.5\nJ = 0\n"
                               "[engine.ode-native]\ndt = 1e-4\n"
                               "[run]\nrtol = 1e-11\nsteps = 40\nquiet = 5\noutput_dt = 0\n"
                               "[engine.ode-native]\nstepper = quick\n"
                               "[foot]\nshape = capsule\nradius = 0.05\nlength = 0.1234567890123456789\n"
                               "height = 0.01\nwidth = 0.2\n");
    const char *more[] = {"model.gamma=0.1", "initial.x0=-0", "contact.vs=1e-4", "contact.vd=0.00030000000000000003"};
    wb_desc d;
    wb_error err = {{0}};
    assert_int_equal(wb_scenario_parse("leg2.ini", text, strlen(text), more, 4, &d, &err), WB_OK);
    assert_int_equal(d.nsettings, 3);
    assert_true(signbit(d.init.x0));
    round_trip(&d, NULL, 0);
    free(text);

    /* a [leg2] key equal to [model]'s stays inherited: --set on the dump
     * moves both legs, as on the file it came from */
    const wb_desc t1 = load_scenario("table1.ini", NULL, 0);
    const char *heavier[] = {"model.m=2"};
    const wb_desc h = round_trip(&t1, heavier, 1);
    assert_near(h.leg[0].m, 2.0, 0.0);
    assert_near(h.leg[1].m, 2.0, 0.0);
}

/* The JSON description has every key of the table at its path, with its
 * value, and the engine settings. */
static const cJSON *json_at(const cJSON *o, const char *path)
{
    char part[64];
    while (o && *path) {
        const size_t n = strcspn(path, ".");
        snprintf(part, sizeof part, "%.*s", (int)n, path);
        o = cJSON_IsArray(o) ? cJSON_GetArrayItem(o, atoi(part)) : cJSON_GetObjectItemCaseSensitive(o, part);
        path += n + (path[n] == '.');
    }
    return o;
}

static void json_has_every_key(void **state)
{
    (void)state;
    const char *sets[] = {"leg2.m=1.25", "foot.shape=capsule", "run.steps=9", "contact.enabled=off",
                          "engine.ode-forced.dt=2e-5", "run.atol=1e-12"};
    const wb_desc d = load_scenario("table2.ini", sets, 6);
    cJSON *j = wb_desc_json(&d);
    assert_non_null(j);
    for (int i = 0; i < WB_NFIELDS; ++i) {
        const wb_field *f = &wb_desc_fields[i];
        const cJSON *v = json_at(j, f->json);
        if (!v) fail_msg("%s.%s: no \"%s\" in the JSON description", f->section, f->key, f->json);
        char text[48];
        wb_field_text(f, wb_field_get(f, &d), text, sizeof text);
        if (f->type == WB_FIELD_BOOL)
            assert_int_equal(cJSON_IsTrue(v), wb_field_get(f, &d) != 0);
        else if (f->type == WB_FIELD_CHOICE)
            assert_string_equal(cJSON_GetStringValue(v), text);
        else
            assert_near(cJSON_GetNumberValue(v), wb_field_get(f, &d), 0.0);
    }
    /* the names the harness and older readers know */
    const char *old[] = {"scenario", "legs.0.m_kg", "legs.1.J_kgm2", "M_kg", "gamma_rad", "g_mps2",
                         "contact.k", "contact.vs_mps", "contact.enabled", "foot.shape", "foot.radius_m"};
    for (size_t i = 0; i < sizeof old / sizeof old[0]; ++i) assert_non_null(json_at(j, old[i]));
    assert_near(cJSON_GetNumberValue(json_at(j, "legs.1.m_kg")), 1.25, 0.0);
    const cJSON *st = cJSON_GetObjectItem(j, "engine_settings");
    assert_int_equal(cJSON_GetArraySize(st), 2);
    assert_string_equal(cJSON_GetStringValue(json_at(st, "0.engine")), "ode-forced");
    assert_string_equal(cJSON_GetStringValue(json_at(st, "1.engine")), "reference");
    assert_string_equal(cJSON_GetStringValue(json_at(st, "1.key")), "atol");
    assert_string_equal(cJSON_GetStringValue(json_at(st, "1.value")), "1e-12");
    cJSON_Delete(j);
}

/* --help's key list: every row, with its unit, range and default. */
static void key_list_from_the_table(void **state)
{
    (void)state;
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    wb_scenario_print_keys(f);
    fclose(f);
    for (int i = 0; i < WB_NFIELDS; ++i) {
        char line[64];
        snprintf(line, sizeof line, "    %-11s %.8s", wb_desc_fields[i].key, wb_desc_fields[i].help);
        assert_non_null(strstr(text, line));
    }
    assert_non_null(strstr(text, "gravity [m/s^2]; > 0  (default 9.8)"));
    assert_non_null(strstr(text, "ramp slope [rad]; |gamma| < pi/2  (required)"));
    assert_non_null(strstr(text, "(default: model.m)"));
    assert_non_null(strstr(text, "0 to 2147483647  (default 0)"));
    assert_non_null(strstr(text, "[engine.NAME]"));
    free(text);
}

/* ---- a settings file (--settings) ----------------------------------------------- */

/* Writes text to a fresh file under /tmp; returns its path (static). */
static const char *settings_file(const char *text)
{
    static char path[64];
    snprintf(path, sizeof path, "/tmp/wb_test_settings_XXXXXX");
    const int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "w");
    fputs(text, f);
    fclose(f);
    return path;
}

/* wb_settings_load adds every ENGINE.KEY of "settings" after the
 * description's own, numbers exactly, choices by name, each with the file
 * as its origin; a file without "settings", with a value that is neither
 * number nor string, or not JSON, is refused naming the file, and leaves
 * the description as it was. */
static void settings_file_adds_engine_settings(void **state)
{
    (void)state;
    wb_desc d = wb_desc_default();
    wb_error err = {{0}};
    assert_int_equal(wb_desc_add_setting(&d, "ode-native-fixed", "kp", "1", "test", &err), WB_OK);
    const char *p = settings_file("{\"engine\": \"x\", \"settings\": {\"ode-native-fixed\": "
                                  "{\"kp\": 31622.776601683792, \"kd\": 0.1, \"stepper\": \"quick\"}}}");
    assert_int_equal(wb_settings_load(p, &d, &err), WB_OK);
    unlink(p);
    assert_int_equal(d.nsettings, 4);
    assert_string_equal(d.settings[1].key, "kp");
    assert_non_null(strstr(d.settings[1].where, ": settings.ode-native-fixed.kp"));
    /* resolved against a table of the keys set (a real number, a choice):
     * what matters is the loader, not an engine */
    static const char *const steppers[] = {"world", "quick", NULL};
    static const wb_param_def defs[] = {
        {.name = "kp", .unit = "N/m", .type = WB_PARAM_REAL, .def = 1, .lo = 0, .hi = 1e12, .help = "a spring"},
        {.name = "kd", .unit = "N s/m", .type = WB_PARAM_REAL, .def = 1, .lo = 0, .hi = 1e12, .help = "a damper"},
        {.name = "stepper", .unit = "-", .type = WB_PARAM_CHOICE, .def = 0, .choices = steppers, .help = "a choice"},
    };
    const wb_engine_ops table = {.name = "ode-native-fixed", .params = defs, .nparams = 3};
    const wb_engine_ops *e = &table;
    wb_params prm;
    assert_int_equal(wb_params_resolve(e, &d, &prm, &err), WB_OK);
    assert_true(prm.v[wb_param_index(e, "kp")] == 31622.776601683792); /* the file's, read back exactly */
    assert_true(prm.v[wb_param_index(e, "kd")] == 0.1);
    assert_true(prm.v[wb_param_index(e, "stepper")] == 1);
    const char *bad[] = {"{\"results\": []}", "{\"settings\": {\"ode-native-fixed\": {\"kp\": [1]}}}",
                         "{\"settings\": {\"ode-native-fixed\": 3}}", "not json"};
    const char *why[] = {"no \"settings\" object", "settings.ode-native-fixed.kp: expected a number or a string",
                         "expected an object", "not a JSON file"};
    for (int i = 0; i < 4; ++i) {
        const wb_desc before = d;
        p = settings_file(bad[i]);
        assert_int_equal(wb_settings_load(p, &d, &err), WB_ERR_INPUT);
        unlink(p);
        assert_non_null(strstr(err.msg, p));
        assert_non_null(strstr(err.msg, why[i]));
        assert_int_equal(d.nsettings, before.nsettings);
    }
    assert_int_equal(wb_settings_load("/nonexistent.json", &d, &err), WB_ERR_INPUT);
    assert_non_null(strstr(err.msg, "/nonexistent.json: cannot open: No such file or directory"));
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

/* ---- engine keys given twice ------------------------------------------------ */

/* An engine's key given twice in one file is refused as a scenario key
 * is, naming file, line and key (the last once won unseen): twice in a
 * section, in two sections of the engine, as [run] rtol and
 * [engine.reference] rtol; in a settings file, twice in an engine's
 * object, the engine twice, "settings" twice (cJSON keeps both and finds
 * the first).  The same key of two engines is two settings. */
static void engine_key_given_twice(void **state)
{
    (void)state;
    char want[256];
    char *t = scenario_text(0, NULL, "[engine.ode-forced]\ndt = 1e-4\nstepper = quick\ndt = 2e-4\n");
    snprintf(want, sizeof want, "s.ini:%d: engine.ode-forced.dt given twice (first at line %d)", NLINES + 4, NLINES + 2);
    expect_error(t, want);
    free(t);
    t = scenario_text(0, NULL, "[engine.ode-forced]\ndt = 1e-4\n[engine.reference]\nrtol = 1e-8\n"
                               "[engine.ode-forced]\ndt = 2e-4\n");
    snprintf(want, sizeof want, "s.ini:%d: engine.ode-forced.dt given twice (first at line %d)", NLINES + 6, NLINES + 2);
    expect_error(t, want);
    free(t);
    t = scenario_text(0, NULL, "[run]\nrtol = 1e-8\n[engine.reference]\nrtol = 1e-9\n");
    snprintf(want, sizeof want, "s.ini:%d: engine.reference.rtol given twice (first at line %d)", NLINES + 4,
             NLINES + 2);
    expect_error(t, want);
    free(t);
    t = scenario_text(0, NULL, "[engine.ode-forced]\ndt = 1e-4\n[engine.ode-native]\ndt = 1e-4\n");
    wb_desc d;
    wb_error err = {{0}};
    assert_int_equal(wb_scenario_parse("s.ini", t, strlen(t), NULL, 0, &d, &err), WB_OK);
    assert_int_equal(d.nsettings, 2);
    free(t);

    static const struct { const char *json, *want; } bad[] = {
        {"{\"settings\": {\"ode-native-fixed\": {\"kp\": 1, \"kd\": 2, \"kp\": 3}}}",
         "settings.ode-native-fixed.kp given twice"},
        {"{\"settings\": {\"ode-native-fixed\": {\"kp\": 1}, \"ode-native-fixed\": {\"kd\": 2}}}",
         "settings.ode-native-fixed given twice"},
        {"{\"settings\": {\"ode-native-fixed\": {\"kp\": 1}}, \"settings\": {\"ode-native-fixed\": {\"kp\": 2}}}",
         "\"settings\" given twice"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        wb_desc before = wb_desc_default(), after = before;
        const char *p = settings_file(bad[i].json);
        const int rc = wb_settings_load(p, &after, &err);
        unlink(p);
        if (rc != WB_ERR_INPUT || !strstr(err.msg, p) || !strstr(err.msg, bad[i].want))
            fail_msg("%s: rc %d, '%s'", bad[i].json, rc, err.msg);
        assert_int_equal(after.nsettings, before.nsettings);
    }
}

/* walkbench dump writes each engine key once, with the value that wins
 * (it once wrote every value given, which the file then refused or read
 * as the last): a --param over the same key of a --set. */
static void dump_writes_an_engine_key_once(void **state)
{
    (void)state;
    char path[] = "/tmp/wb_test_dump_twice_XXXXXX";
    const int fd = mkstemp(path);
    assert_true(fd >= 0);
    close(fd);
    const char *argv[] = {"walkbench", "dump", WB_SCENARIO_DIR "/table1.ini", "--set", "engine.reference.rtol=1e-7",
                          "--param", "reference.rtol=1e-8", NULL};
    char err[1024];
    assert_int_equal(run_cli(argv, path, err, sizeof err), 0);
    char *text = wb_read_file(path, NULL);
    assert_non_null(text);
    int n = 0;
    for (const char *at = text; (at = strstr(at, "\nrtol = ")); ++at) ++n;
    assert_int_equal(n, 1);
    assert_non_null(strstr(text, "\nrtol = 1e-8\n"));
    wb_desc d;
    wb_error why = {{0}};
    assert_int_equal(wb_scenario_load(path, NULL, 0, &d, &why), WB_OK);
    assert_int_equal(d.nsettings, 1);
    assert_string_equal(d.settings[0].value, "1e-8");
    free(text);
    unlink(path);
}

/* ---- numbers: decimal, for reals as for whole numbers --------------------------- */

/* A real key reads decimal only, as a whole-number key does: strtod alone
 * took 0x10 for 16 and 0x1p-20 for 2^-20.  Engine parameters and the
 * command line's numbers read them so too. */
static void reals_are_decimal(void **state)
{
    (void)state;
    struct { const char *line, *with, *want; } cases[] = {
        {"k = 1e6", "k = 0x10", "contact.k = '0x10' is not a decimal number"},
        {"m = 1", "m = 0x1p0", "model.m = '0x1p0' is not a decimal number"},
        {"m = 1", "m = -0X1", "model.m = '-0X1' is not a decimal number"},
    };
    char want[64];
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const int at = line_of(cases[i].line);
        char *text = scenario_text(at, cases[i].with, NULL);
        snprintf(want, sizeof want, "s.ini:%d: ", at);
        expect_error(text, want);
        expect_error(text, cases[i].want);
        free(text);
    }
    /* a whole-number key, as before */
    char *t = scenario_text(0, NULL, "[run]\nsteps = 0x10\n");
    expect_error(t, "run.steps = '0x10' is not a whole number");
    free(t);
    /* what decimal numbers look like still reads: signs, exponents, a point */
    wb_desc d;
    wb_error err = {{0}};
    t = scenario_text(line_of("m = 1"), "m = +1.5e0", NULL);
    assert_int_equal(wb_scenario_parse("s.ini", t, strlen(t), NULL, 0, &d, &err), WB_OK);
    assert_true(d.leg[0].m == 1.5);
    free(t);
    t = scenario_text(line_of("x0 = 0"), "x0 = -.5E-1", NULL);
    assert_int_equal(wb_scenario_parse("s.ini", t, strlen(t), NULL, 0, &d, &err), WB_OK);
    assert_true(d.init.x0 == -0.05); /* strtod's nearest double to -0.05, as the literal's */
    free(t);
    /* an engine parameter: refused when the engine resolves it */
    t = scenario_text(0, NULL, "[engine.reference]\nrtol = 0x1p-20\n");
    assert_int_equal(wb_scenario_parse("s.ini", t, strlen(t), NULL, 0, &d, &err), WB_OK);
    wb_params p;
    assert_int_equal(wb_params_resolve(wb_engine_find("reference"), &d, &p, &err), WB_ERR_INPUT);
    snprintf(want, sizeof want, "s.ini:%d: reference.rtol = 0x1p-20", NLINES + 2);
    assert_non_null(strstr(err.msg, want));
    free(t);
    /* the command line's */
    char buf[1024];
    const char *argv[] = {"walkbench", "run", WB_SCENARIO_DIR "/table1.ini", "--time", "0x1", NULL};
    assert_int_equal(run_cli(argv, NULL, buf, sizeof buf), 2);
    assert_non_null(strstr(buf, "--time 0x1: expected a number"));
}

/* ---- one rule for every file read ----------------------------------------------- */

/* A regular file of at most 16 MiB, else the reason, the system's where
 * it has one, with exit status 2, in bounded time: a directory as
 * scenario once said "read error", a FIFO waited for a writer for ever,
 * --settings /dev/zero grew by 400 MB/s, a settings file of 17 MiB was
 * read whole before it was found not to be JSON. */
static void every_file_read_by_one_rule(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_files_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char fifo[600], big[600], err[2048];
    snprintf(fifo, sizeof fifo, "%s/fifo.ini", dir);
    snprintf(big, sizeof big, "%s/big.json", dir);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    const int fd = open(big, O_WRONLY | O_CREAT, 0600);
    assert_true(fd >= 0);
    assert_int_equal(ftruncate(fd, (off_t)17 << 20), 0); /* sparse: no 17 MiB written */
    close(fd);
    static const struct { const char *what; int scenario; const char *want; } cases[] = {
        {"dir", 1, "cannot read: Is a directory"},
        {"fifo", 1, "cannot read: a FIFO, not a regular file"},
        {"big", 1, "larger than 16 MiB: not a scenario"},
        {"dir", 0, "cannot read: Is a directory"},
        {"fifo", 0, "cannot read: a FIFO, not a regular file"},
        {"big", 0, "larger than 16 MiB: not a settings file"},
        {"/dev/zero", 0, "/dev/zero: cannot read: a character device, not a regular file"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; ++i) {
        const char *w = cases[i].what;
        const char *file = !strcmp(w, "dir") ? dir : !strcmp(w, "fifo") ? fifo : !strcmp(w, "big") ? big : w;
        const char *run[] = {"walkbench", "run", file, NULL};
        const char *set[] = {"walkbench", "run", WB_SCENARIO_DIR "/table1.ini", "--settings", file, NULL};
        /* 30 s: what used to wait or read for ever is ended by then */
        const int rc = run_cli_within(cases[i].scenario ? run : set, NULL, err, sizeof err, 30);
        if (rc != 2 || !strstr(err, file) || !strstr(err, cases[i].want))
            fail_msg("%s %s: exit %d, said: %s", cases[i].scenario ? "scenario" : "--settings", file, rc, err);
    }
    unlink(fifo);
    unlink(big);
    rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(table1_loads_exactly),
        cmocka_unit_test(overrides_and_leg2),
        cmocka_unit_test(bad_files),
        cmocka_unit_test(bounds_refuse_what_never_finishes),
        cmocka_unit_test(table_covers_the_description),
        cmocka_unit_test(dump_loads_back_identical),
        cmocka_unit_test(json_has_every_key),
        cmocka_unit_test(key_list_from_the_table),
        cmocka_unit_test(cli_rejects_bad_input),
        cmocka_unit_test(settings_file_adds_engine_settings),
        cmocka_unit_test(engine_key_given_twice),
        cmocka_unit_test(dump_writes_an_engine_key_once),
        cmocka_unit_test(reals_are_decimal),
        cmocka_unit_test(every_file_read_by_one_rule),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
