/* Tests of the calibration (studies/calibrate.h): the optimizer on
 * synthetic objectives, a calibration that starts at its optimum, the
 * snippets read back, and the errors a user can make. */
#include "test_util.h"

#include <cjson/cJSON.h>
#include <float.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "calibrate.h"
#include "engines.h"
#include "walkbench/fields.h"
#include "walkbench/report.h"

/* ---- the optimizer ------------------------------------------------------------------ */

/* A smooth valley in (log10 p0, p1) with its minimum at (opt0, opt1), the
 * two coupled. */
typedef struct valley {
    double opt0, opt1;
    int calls;
} valley;

static double valley_fn(void *user, const double p[], int eval)
{
    valley *v = user;
    v->calls++;
    assert_int_equal(eval, v->calls); /* one call per evaluation, numbered from 1 */
    const double a = log10(p[0]) - log10(v->opt0), b = (p[1] - v->opt1) / 100.0;
    return 1e-3 + a * a + 2 * b * b + a * b;
}

/* Every method finds the known optimum of a synthetic objective, one
 * coordinate in the log domain and one linear, from a start a factor 3 and
 * a third of the range away: within 1e-2 decades and 1 of the linear one,
 * with the best value the function's minimum to 1e-5. */
static void optimizer_finds_known_optimum(void **state)
{
    (void)state;
    const wb_calib_space s = {.n = 2, .lo = {1e2, 0.0}, .hi = {1e8, 1000.0}, .log = {1, 0}};
    for (int m = 0; m < WB_CALIB_NMETHODS; ++m) {
        valley v = {.opt0 = 4.2e4, .opt1 = 150.0};
        wb_calib_opts o = wb_calib_opts_default();
        o.method = (wb_calib_method)m;
        o.max_evals = 1000; /* COBYLA, the slowest, takes ~830 */
        o.xtol = 1e-5;
        o.ftol = 1e-12;
        const double start[2] = {1.4e4, 450.0};
        wb_calib_min r;
        wb_error err = {{0}};
        assert_int_equal(wb_calib_minimize(&s, &o, start, valley_fn, &v, &r, &err), WB_OK);
        print_message("%-10s %3d evaluations (%s): %.6g %.6g, f %.3g\n", wb_calib_method_name(o.method), r.evals,
                      r.stop, r.best[0], r.best[1], r.fbest);
        assert_true(r.evals <= o.max_evals);
        assert_near(log10(r.best[0]), log10(v.opt0), 1e-2);
        assert_near(r.best[1], v.opt1, 1.0);
        assert_near(r.fbest, 1e-3, 1e-5);
        /* the history holds every evaluation, the best among them */
        double best = HUGE_VAL;
        for (int i = 0; i < r.evals; ++i) best = fmin(best, r.f[i]);
        assert_true(best == r.fbest);
        assert_true(r.f[r.best_eval - 1] == r.fbest);
        wb_calib_min_free(&r);
    }
}

/* The global method's random numbers are seeded: two runs evaluate the
 * same points in the same order. */
static void global_search_repeats(void **state)
{
    (void)state;
    const wb_calib_space s = {.n = 2, .lo = {1e2, 0.0}, .hi = {1e8, 1000.0}, .log = {1, 0}};
    wb_calib_min r[2];
    for (int k = 0; k < 2; ++k) {
        valley v = {.opt0 = 4.2e4, .opt1 = 150.0};
        wb_calib_opts o = wb_calib_opts_default();
        o.method = WB_CALIB_CRS2;
        o.max_evals = 200;
        const double start[2] = {1.4e4, 450.0};
        wb_error err = {{0}};
        assert_int_equal(wb_calib_minimize(&s, &o, start, valley_fn, &v, &r[k], &err), WB_OK);
    }
    assert_int_equal(r[0].evals, r[1].evals);
    assert_memory_equal(r[0].p, r[1].p, (size_t)r[0].evals * 2 * sizeof r[0].p[0]);
    for (int k = 0; k < 2; ++k) wb_calib_min_free(&r[k]);
}

/* An optimum outside the bounds ends on the bound; a start outside them
 * is moved in. */
static void optimizer_stays_in_bounds(void **state)
{
    (void)state;
    const wb_calib_space s = {.n = 2, .lo = {1e2, 0.0}, .hi = {1e5, 1000.0}, .log = {1, 0}};
    valley v = {.opt0 = 1e7, .opt1 = 150.0};
    wb_calib_opts o = wb_calib_opts_default();
    o.max_evals = 300;
    const double start[2] = {1e9, -5.0};
    wb_calib_min r;
    wb_error err = {{0}};
    assert_int_equal(wb_calib_minimize(&s, &o, start, valley_fn, &v, &r, &err), WB_OK);
    for (int i = 0; i < r.evals; ++i) {
        assert_true(r.p[2 * i] >= 1e2 && r.p[2 * i] <= 1e5);
        assert_true(r.p[2 * i + 1] >= 0.0 && r.p[2 * i + 1] <= 1000.0);
    }
    assert_near(log10(r.best[0]), 5.0, 1e-2);
    wb_calib_min_free(&r);
}

/* ---- a calibration that starts at its optimum -------------------------------------- */

/* ode-native-fixed, which this test is built with. */
static const wb_engine_ops *ode_fixed(void)
{
    const wb_engine_ops *e = wb_engine_find("ode-native-fixed");
    assert_non_null(e);
    return e;
}

/* A calibration of ode-native-fixed on d alone (Table I), no held-out
 * variants, in a fresh directory (*dir, removed by the caller), against
 * ref (NULL: the reference core) over time seconds (0: the scenario's),
 * at most max_evals evaluations. */
static void calibrate_table1(wb_desc *d, const wb_engine_ops *ref, double time, int max_evals, char *dir,
                             wb_calib_plan *p, wb_calib_result *r)
{
    static const char *names[] = {"table1.ini"};
    assert_non_null(mkdtemp(dir));
    *p = (wb_calib_plan){.engine = wb_engine_find("ode-native-fixed"), .fit = d, .fit_names = names, .nfit = 1,
                         .no_heldout = 1, .reference = ref, .time = time, .weights = wb_calib_weights_default(),
                         .opts = wb_calib_opts_default(), .jobs = 2, .workdir = dir};
    assert_non_null(p->engine);
    p->opts.max_evals = max_evals;
    wb_error err = {{0}};
    if (wb_calib_run(p, r, &err) != WB_OK) print_error("%s\n", err.msg);
    assert_int_equal(err.msg[0], '\0');
}

/* The reference is ode-native-fixed itself at kp*, kd*, max_vel* (the
 * fitted scenario's settings, which are the start too): the objective is 0
 * there and nowhere less, so the search must end where it began -- the
 * fitted values are the start's, to every digit, with J = 0 after and the
 * static-penetration settings' J before above it. */
static void calibration_from_optimum_stays(void **state)
{
    (void)state;
    const wb_engine_ops *e = ode_fixed();
    wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_error err = {{0}};
    assert_int_equal(wb_desc_add_setting(&d, e->name, "kp", "52000", "test", &err), WB_OK);
    assert_int_equal(wb_desc_add_setting(&d, e->name, "kd", "190", "test", &err), WB_OK);
    assert_int_equal(wb_desc_add_setting(&d, e->name, "max_vel", "0.5", "test", &err), WB_OK);
    char dir[] = "/tmp/wb_test_calib_XXXXXX";
    wb_calib_plan p;
    wb_calib_result r;
    calibrate_table1(&d, e, 4.0, 15, dir, &p, &r);
    print_message("%d evaluations (%s), best at %d: kp %.9g kd %.9g, J %g -> %g\n", r.min.evals, r.min.stop,
                  r.min.best_eval, r.fitted[0], r.fitted[1], r.J_before, r.J_after);
    assert_int_equal(r.space.n, 3);
    assert_true(r.start_given[0] && r.start_given[1] && r.start_given[2]);
    assert_true(r.start[0] == 52000 && r.start[1] == 190 && r.start[2] == 0.5);
    assert_int_equal(r.min.best_eval, 1);
    assert_true(r.min.evals > 1); /* it looked around */
    assert_true(r.fitted[0] == 52000 && r.fitted[1] == 190 && r.fitted[2] == 0.5);
    assert_true(r.J_after == 0.0);
    assert_true(r.J_before > 1e-4);
    assert_int_equal(r.ncases, 1);
    assert_true(r.cases[0].after.verdict == WB_CAL_WALKS);
    /* and the outputs are written */
    assert_int_equal(wb_calib_write(&p, &r, dir, &err), WB_OK);
    const char *files[] = {"calibrate.json", "calibrate.md", "calibrate.html", "calibrate_history.png",
                           "calibrate_history.svg"};
    for (int i = 0; i < 5; ++i) {
        char path[256];
        snprintf(path, sizeof path, "%s/%s", dir, files[i]);
        struct stat st;
        assert_int_equal(stat(path, &st), 0);
        assert_true(st.st_size > 0);
        unlink(path);
    }
    rmdir(dir);
    wb_calib_result_free(&r);
}

/* ODE's max_vel defaults to 100 m/s, outside its search bounds (0.01 to 1
 * m/s: above 1 the cap does not bind and the search would be flat): the
 * before-run keeps the default, the search starts at the bounds' geometric
 * middle, 0.1 m/s; kp and kd, whose defaults lie inside, start there. */
static void default_outside_bounds_starts_in_middle(void **state)
{
    (void)state;
    const wb_engine_ops *e = ode_fixed();
    wb_desc d = load_scenario("table1.ini", NULL, 0);
    char dir[] = "/tmp/wb_test_calib_XXXXXX";
    wb_calib_plan p;
    wb_calib_result r;
    calibrate_table1(&d, e, 4.0, 1, dir, &p, &r);
    assert_int_equal(r.space.n, 3);
    assert_string_equal(e->params[r.space.index[2]].name, "max_vel");
    assert_true(r.before[2] == 100.0 && !r.start_given[2]);
    assert_near(r.start[2], 0.1, 1e-15);
    for (int k = 0; k < 2; ++k) assert_true(r.start[k] == r.before[k]);
    rmdir(dir);
    wb_calib_result_free(&r);
}

/* The bar the shipped calibration must clear: scenarios/calibrated/
 * ode-native-fixed.json's settings, run on Table I at the mode's dt
 * against the reference (the CVODE core, the law itself), cut the
 * step-length and the peak-N error each at least in half against the
 * static-penetration settings, by the calibration's own measure (means of
 * the last 20 steps).  The halving is the bar the calibration was made
 * for, not a number from a run: a regenerated file that loses it fails
 * here. */
static void shipped_ode_calibration_halves_both_errors(void **state)
{
    (void)state;
    (void)ode_fixed(); /* the mode the file calibrates is built */
    wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_error err = {{0}};
    char path[512];
    snprintf(path, sizeof path, "%s/calibrated/ode-native-fixed.json", WB_SCENARIO_DIR);
    if (wb_settings_load(path, &d, &err) != WB_OK) print_error("%s\n", err.msg);
    assert_int_equal(err.msg[0], '\0');
    char dir[] = "/tmp/wb_test_calib_XXXXXX";
    wb_calib_plan p;
    wb_calib_result r;
    calibrate_table1(&d, NULL, 0.0, 1, dir, &p, &r); /* the file's settings, evaluated once */
    for (int k = 0; k < r.space.n; ++k) assert_true(r.start_given[k]);
    const wb_calib_errors *b0 = &r.cases[0].e_before, *b1 = &r.cases[0].e_after;
    print_message("L %+.2f%% -> %+.2f%%, N %+.2f%% -> %+.2f%%\n", 100 * b0->L, 100 * b1->L, 100 * b0->N,
                  100 * b1->N);
    assert_true(r.cases[0].after.verdict == WB_CAL_WALKS);
    assert_true(fabs(b1->L) <= 0.5 * fabs(b0->L));
    assert_true(fabs(b1->N) <= 0.5 * fabs(b0->N));
    rmdir(dir);
    wb_calib_result_free(&r);
}

/* ---- snippets ---------------------------------------------------------------------------- */

/* Every snippet of ODE's and Bullet's native-fixed modes reads back from
 * its text to the values written (the direct kp/kd ones exactly, the
 * ERP/CFM ones to round-off), and a snippet with a number missing is
 * refused.  Each mode built is checked (mujoco-native-fixed's MJCF has
 * tests of its own below). */
static void snippets_load_back(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    static const struct {
        const char *engine;
        int n;            /* walkbench's two, and the engine's */
        const char *must; /* a text one of them carries */
    } modes[] = {
        {"ode-native-fixed", 5, "c.surface.soft_erp = "},
        {"bullet-native-fixed", 3, "setContactStiffnessAndDamping(31415.93, 171.8282)"},
        {"bullet-mb-native-fixed", 3, "setContactStiffnessAndDamping(31415.93, 171.8282)"},
    };
    int built = 0;
    for (size_t i = 0; i < sizeof modes / sizeof modes[0]; ++i) {
        const wb_engine_ops *e = wb_engine_find(modes[i].engine);
        if (!e) {
            print_message("%s: not in this build\n", modes[i].engine);
            continue;
        }
        built++;
        wb_calib_space s;
        wb_error err = {{0}};
        assert_int_equal(wb_calib_space_init(&s, e, NULL, 0, &err), WB_OK);
        const int ode = !strcmp(e->library, "ODE");
        assert_int_equal(s.n, ode ? 3 : 2); /* kp, kd (and ODE's max_vel) */
        const double values[3] = {31415.93, 171.8282, 0.0625};
        wb_calib_snippet sn[WB_CALIB_MAX_SNIPPETS];
        const int n = wb_calib_snippets(&s, &d, 5e-4, values, sn, WB_CALIB_MAX_SNIPPETS);
        assert_int_equal(n, modes[i].n);
        int found = 0;
        for (int k = 0; k < n; ++k) {
            found |= strstr(sn[k].text, modes[i].must) != NULL;
            assert_int_equal(wb_calib_snippet_load(&s, &d, &sn[k], &err), WB_OK);
            assert_true(sn[k].loaded);
            const int direct = !strstr(sn[k].text, "soft_erp");
            for (int j = 0; j < s.n; ++j) {
                if (direct || j == 2) assert_true(sn[k].value[j] == values[j]);
                else assert_near(sn[k].value[j], values[j], 1e-12 * values[j]);
            }
            /* a number gone: refused */
            wb_calib_snippet bad = sn[k];
            char *at = direct ? strstr(bad.text, "171.8282") : strstr(bad.text, "soft_cfm");
            assert_non_null(at);
            memcpy(at, direct ? "gone-bad" : "soft_xxx", 8);
            assert_int_equal(wb_calib_snippet_load(&s, &d, &bad, &err), WB_ERR_INPUT);
            if (s.n < 3) continue;
            bad = sn[k]; /* ODE's cap gone */
            at = strstr(bad.text, "0.0625");
            assert_non_null(at);
            memcpy(at, "x.xxxx", 6);
            assert_int_equal(wb_calib_snippet_load(&s, &d, &bad, &err), WB_ERR_INPUT);
        }
        assert_true(found);
    }
    assert_true(built >= 1); /* this test is built with ODE */
}

/* Every shipped calibration (scenarios/calibrated/ *.json) of a mode built
 * reads back the same: each snippet the file says was read back, its text
 * as the file holds it (walkbench's through the scenario and settings
 * loaders, the engine's through its snippet_read hook), gives the values
 * the file records for it, which the calibration that wrote the file read
 * back from the same text, and the same largest relative difference from
 * the fitted values (the file's "settings").  The file holds numbers as
 * cJSON prints them: 15 digits wherever those read back within a relative
 * DBL_EPSILON, so that is the comparison's resolution; a recorded
 * difference of 0 (the direct snippets) is matched exactly. */
static int same_as_printed(double a, double b)
{
    return a == b || fabs(a - b) <= fmax(fabs(a), fabs(b)) * DBL_EPSILON;
}

static void shipped_calibrations_read_back(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    static const char *const files[] = {"ode-native-fixed", "bullet-native-fixed", "bullet-mb-native-fixed",
                                        "mujoco-native-fixed"};
    int checked = 0;
    for (size_t f = 0; f < sizeof files / sizeof files[0]; ++f) {
        const wb_engine_ops *e = wb_engine_find(files[f]);
        if (!e) {
            print_message("%s: not in this build\n", files[f]);
            continue;
        }
        char path[1024];
        snprintf(path, sizeof path, "%s/calibrated/%s.json", WB_SCENARIO_DIR, files[f]);
        char *text = wb_read_file(path, NULL);
        assert_non_null(text);
        cJSON *j = cJSON_Parse(text);
        free(text);
        assert_non_null(j);
        wb_calib_space s;
        wb_error err = {{0}};
        assert_int_equal(wb_calib_space_init(&s, e, NULL, 0, &err), WB_OK);
        const cJSON *x;
        int n = 0;
        cJSON_ArrayForEach(x, cJSON_GetObjectItem(j, "snippets"))
        {
            if (!cJSON_IsTrue(cJSON_GetObjectItem(x, "read_back"))) continue;
            wb_calib_snippet sn;
            memset(&sn, 0, sizeof sn);
            const char *lang = cJSON_GetStringValue(cJSON_GetObjectItem(x, "language"));
            sn.kind = !strcmp(lang, "ini")    ? WB_CALIB_SNIPPET_SECTION
                      : !strcmp(lang, "json") ? WB_CALIB_SNIPPET_JSON
                                              : WB_CALIB_SNIPPET_ENGINE;
            snprintf(sn.lang, sizeof sn.lang, "%s", lang);
            snprintf(sn.title, sizeof sn.title, "%s", cJSON_GetStringValue(cJSON_GetObjectItem(x, "title")));
            snprintf(sn.text, sizeof sn.text, "%s", cJSON_GetStringValue(cJSON_GetObjectItem(x, "text")));
            if (wb_calib_snippet_load(&s, &d, &sn, &err) != WB_OK) fail_msg("%s: %s: %s", path, sn.title, err.msg);
            const cJSON *values = cJSON_GetObjectItem(x, "values");
            const cJSON *fitted = cJSON_GetObjectItem(cJSON_GetObjectItem(j, "settings"), e->name);
            assert_int_equal(cJSON_GetArraySize(values), s.n);
            double max_rel = 0;
            for (int k = 0; k < s.n; ++k) {
                const char *name = e->params[s.index[k]].name;
                const cJSON *v = cJSON_GetObjectItem(values, name), *fit = cJSON_GetObjectItem(fitted, name);
                assert_non_null(v);
                assert_non_null(fit);
                if (!same_as_printed(sn.value[k], v->valuedouble))
                    fail_msg("%s: %s: %s reads back %.17g, the file recorded %.17g", path, sn.title, name, sn.value[k],
                             v->valuedouble);
                max_rel = fmax(max_rel, fabs(sn.value[k] - fit->valuedouble) / fabs(fit->valuedouble));
            }
            const double recorded = cJSON_GetObjectItem(x, "max_relative_difference")->valuedouble;
            if (!(recorded == 0 ? max_rel == 0 : same_as_printed(max_rel, recorded)))
                fail_msg("%s: %s: reads back %.17g off the fitted values, the file recorded %.17g", path, sn.title,
                         max_rel, recorded);
            n++;
        }
        print_message("%s: %d snippets read back to the recorded values\n", files[f], n);
        assert_true(n >= 3);
        cJSON_Delete(j);
        checked++;
    }
    assert_true(checked >= 1);
}

/* The MuJoCo snippet of kind "direct" or "standard" among sn[0..n). */
static const wb_calib_snippet *mjcf(const wb_calib_snippet *sn, int n, const char *form)
{
    for (int k = 0; k < n; ++k)
        if (strstr(sn[k].title, "MuJoCo") && strstr(sn[k].title, form)) return &sn[k];
    return NULL;
}

/* foot1's solref in a MuJoCo snippet's text. */
static void foot1_solref(const wb_calib_snippet *sn, double v[2])
{
    if (!sn) {
        fail();
        return;
    }
    const char *at = strstr(sn->text, "<geom name=\"foot1\"");
    assert_non_null(at);
    at = strstr(at, "solref=\"");
    assert_non_null(at);
    assert_int_equal(sscanf(at + strlen("solref=\""), "%lf %lf", &v[0], &v[1]), 2);
}

/* mujoco-native-fixed's snippets: the two walkbench ones and the MJCF in
 * direct and standard form, each read back to the values written (the
 * direct form exactly or to the last bit of kp A / A, the standard one to
 * round-off); a number gone is refused.  The standard form's timeconst is
 * MuJoCo's 2 / (kd A): above 2 timestep at a plausible kd, so no refsafe
 * flag; with kd = 1e5 N s/m at dt = 1e-3 it falls under the clamp and the
 * snippet disables it. */
static void mujoco_snippets_load_back(void **state)
{
    (void)state;
    const wb_engine_ops *e = wb_engine_find("mujoco-native-fixed");
    if (!e) skip();
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_calib_space s;
    wb_error err = {{0}};
    assert_int_equal(wb_calib_space_init(&s, e, NULL, 0, &err), WB_OK);
    assert_int_equal(s.n, 2);
    const double values[2] = {31415.93, 171.8282};
    wb_calib_snippet sn[WB_CALIB_MAX_SNIPPETS];
    const int n = wb_calib_snippets(&s, &d, 1e-4, values, sn, WB_CALIB_MAX_SNIPPETS);
    assert_int_equal(n, 4);
    const wb_calib_snippet *direct = mjcf(sn, n, "direct"), *standard = mjcf(sn, n, "standard");
    if (!direct || !standard) {
        fail();
        return;
    }
    print_message("%s\n%s\n%s\n%s\n", direct->text, direct->note, standard->text, standard->note);
    assert_non_null(strstr(direct->text, "<option timestep=\"0.0001\" cone=\"pyramidal\" noslip_iterations=\"10\""));
    assert_non_null(strstr(direct->text, "solimp=\"0.0001 0.0001 0.001 0.5 2\""));
    char fr[64];
    snprintf(fr, sizeof fr, "friction=\"%g 0 0\"", d.contact.mud);
    assert_non_null(strstr(direct->text, fr));
    assert_null(strstr(standard->text, "refsafe"));
    for (int k = 0; k < n; ++k) {
        assert_int_equal(wb_calib_snippet_load(&s, &d, &sn[k], &err), WB_OK);
        assert_true(sn[k].loaded);
        for (int j = 0; j < 2; ++j) assert_near(sn[k].value[j], values[j], 1e-12 * values[j]);
    }
    for (int k = 2; k < 4; ++k) { /* a number gone: refused */
        wb_calib_snippet bad = sn[k];
        char *at = strstr(strstr(bad.text, "<geom name=\"foot2\""), "solref=\"");
        memcpy(at, "solref=\"x", 9);
        assert_int_equal(wb_calib_snippet_load(&s, &d, &bad, &err), WB_ERR_INPUT);
        assert_non_null(strstr(err.msg, "foot2's solref, solimp or A is missing"));
        bad = sn[k];
        at = strstr(bad.text, "foot1 A = ");
        at[strlen("foot1 A = ")] = '-';
        assert_int_equal(wb_calib_snippet_load(&s, &d, &bad, &err), WB_ERR_INPUT);
    }
    /* the feet disagree: refused */
    wb_calib_snippet two = *direct;
    char *f2 = strstr(strstr(two.text, "<geom name=\"foot2\""), "solref=\"-") + strlen("solref=\"-");
    *f2 = *f2 == '9' ? '8' : (char)(*f2 + 1);
    assert_int_equal(wb_calib_snippet_load(&s, &d, &two, &err), WB_ERR_INPUT);
    assert_non_null(strstr(err.msg, "the feet's solrefs are two contacts"));
    /* kd = 1e5 N s/m (the top of its fit bounds) at dt = 1e-3: timeconst
     * 2 / (kd A) < 2 timestep (A of the pyramidal cone, 0.039 1/kg) */
    const double stiff[2] = {31415.93, 1e5};
    const int m = wb_calib_snippets(&s, &d, 1e-3, stiff, sn, WB_CALIB_MAX_SNIPPETS);
    standard = mjcf(sn, m, "standard");
    if (!standard) {
        fail();
        return;
    }
    assert_non_null(strstr(standard->text, "<flag refsafe=\"disable\"/>"));
    assert_non_null(strstr(standard->note, "disables refsafe"));
    wb_calib_snippet back = *standard;
    assert_int_equal(wb_calib_snippet_load(&s, &d, &back, &err), WB_OK);
    for (int j = 0; j < 2; ++j) assert_near(back.value[j], stiff[j], 1e-12 * stiff[j]);
}

/* Table I on mujoco-native-fixed for T seconds at dt = 1e-4 with
 * parameters k0 = v0, k1 = v1 (and extra = its value, nullable): the final
 * state in q[8] (q, qd). */
static void mj_fixed_run(const wb_engine_ops *e, double T, const char *k0, double v0, const char *k1, double v1,
                         double q[8])
{
    wb_desc w = load_scenario("table1.ini", NULL, 0);
    wb_error err = {{0}};
    char a[40], b[40];
    wb_format_number(v0, a, sizeof a);
    wb_format_number(v1, b, sizeof b);
    assert_int_equal(wb_desc_add_setting(&w, e->name, k0, a, "test", &err), WB_OK);
    assert_int_equal(wb_desc_add_setting(&w, e->name, k1, b, "test", &err), WB_OK);
    wb_result r = run_engine(&w, e, 1e-4, T, NULL, NULL);
    assert_false(r.fell || r.diverged);
    memcpy(q, r.final_q, 4 * sizeof q[0]);
    memcpy(q + 4, r.final_qd, 4 * sizeof q[0]);
    wb_result_free(&r);
}

static double max_diff(const double a[8], const double b[8])
{
    double worst = 0;
    for (int k = 0; k < 8; ++k) worst = fmax(worst, fabs(a[k] - b[k]));
    return worst;
}

/* The MJCF snippets' solrefs run the engine as kp and kd do, on Table I
 * with mujoco-native-fixed: with solref0, solref1 the direct snippet's
 * numbers the run is kp and kd's to the bit (the A it prints is the
 * engine's); with the standard snippet's (timeconst, dampratio), which
 * MuJoCo turns into K and B by its own formula (mj_makeImpedance), the
 * state after 10 steps is the direct one's to round-off (1e-12), while a
 * dampratio off by 1e-6 (K off by 2e-6) is not: an independent check of
 * the conversion, able to see it wrong.  Over longer runs this walk
 * amplifies round-off by ~1e10 within 100 steps (its velocities jitter
 * with the soft contact's solver): a change of solref[0] by one ulp moves
 * the state as much as the standard form does, which is printed for 0.5 s. */
static void mujoco_standard_solref_runs_as_direct(void **state)
{
    (void)state;
    const wb_engine_ops *e = wb_engine_find("mujoco-native-fixed");
    if (!e) skip();
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_calib_space s;
    wb_error err = {{0}};
    assert_int_equal(wb_calib_space_init(&s, e, NULL, 0, &err), WB_OK);
    const double values[2] = {31415.93, 171.8282};
    wb_calib_snippet sn[WB_CALIB_MAX_SNIPPETS];
    const int n = wb_calib_snippets(&s, &d, 1e-4, values, sn, WB_CALIB_MAX_SNIPPETS);
    double dir[2], std[2];
    foot1_solref(mjcf(sn, n, "direct"), dir);
    foot1_solref(mjcf(sn, n, "standard"), std);
    double kpkd[8], direct[8], standard[8], wrong[8];
    const double T = 10 * 1e-4;
    mj_fixed_run(e, T, "kp", values[0], "kd", values[1], kpkd);
    mj_fixed_run(e, T, "solref0", dir[0], "solref1", dir[1], direct);
    mj_fixed_run(e, T, "solref0", std[0], "solref1", std[1], standard);
    mj_fixed_run(e, T, "solref0", std[0], "solref1", std[1] * (1 + 1e-6), wrong);
    for (int k = 0; k < 8; ++k) assert_true(direct[k] == kpkd[k]);
    print_message("direct (%.17g, %.17g), standard (%.17g, %.17g): after 10 steps the states differ by %.3g; "
                  "with dampratio x (1 + 1e-6) by %.3g\n",
                  dir[0], dir[1], std[0], std[1], max_diff(standard, direct), max_diff(wrong, direct));
    assert_true(max_diff(standard, direct) < 1e-12);
    assert_true(max_diff(wrong, direct) > 1e-10);
    double nudged[8];
    mj_fixed_run(e, 0.5, "solref0", dir[0], "solref1", dir[1], direct);
    mj_fixed_run(e, 0.5, "solref0", std[0], "solref1", std[1], standard);
    mj_fixed_run(e, 0.5, "solref0", nextafter(dir[0], 0), "solref1", dir[1], nudged);
    print_message("after 0.5 s: standard against direct %.3g, solref[0] one ulp off %.3g\n",
                  max_diff(standard, direct), max_diff(nudged, direct));
}

/* ---- errors --------------------------------------------------------------------------------- */

static void expect_space_error(const char *engine, const char *bound, const char *want)
{
    const wb_engine_ops *e = wb_engine_find(engine);
    assert_non_null(e);
    wb_calib_space s;
    wb_error err = {{0}};
    const char *b[] = {bound};
    assert_int_equal(wb_calib_space_init(&s, e, bound ? b : NULL, bound ? 1 : 0, &err), WB_ERR_INPUT);
    if (!strstr(err.msg, want)) print_error("'%s' lacks '%s'\n", err.msg, want);
    assert_non_null(strstr(err.msg, want));
}

/* Bounds on solimp's numbers add them to mujoco-native-fixed's fit; its
 * MJCF snippets then carry the fitted solimp (the engine's own, through
 * native_constants) and read back to every fitted value; so do ODE's,
 * which carry kp, kd, the fitted cap max_vel and the surface layer. */
static void fitted_solimp_loads_back(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_error err = {{0}};
    wb_calib_space s;
    const wb_engine_ops *o = wb_engine_find("ode-native-fixed");
    if (o) {
        const char *md[] = {"min_depth=0:1e-3"};
        assert_int_equal(wb_calib_space_init(&s, o, md, 1, &err), WB_OK);
        assert_int_equal(s.n, 4); /* kp, kd, max_vel; min_depth */
        double v[4];
        for (int k = 0; k < 4; ++k) {
            const char *name = o->params[s.index[k]].name;
            v[k] = !strcmp(name, "kp") ? 5e4 : !strcmp(name, "kd") ? 200 : !strcmp(name, "max_vel") ? 0.0625 : 1e-4;
        }
        wb_calib_snippet sn[WB_CALIB_MAX_SNIPPETS];
        const int n = wb_calib_snippets(&s, &d, 5e-4, v, sn, WB_CALIB_MAX_SNIPPETS);
        assert_int_equal(n, 5); /* ini, json, dSurfaceParameters, SDF kp/kd, SDF ERP/CFM */
        for (int k = 0; k < n; ++k) {
            assert_int_equal(wb_calib_snippet_load(&s, &d, &sn[k], &err), WB_OK);
            /* ERP and CFM back to kp and kd: round-off */
            for (int j = 0; j < 4; ++j) assert_near(sn[k].value[j], v[j], 1e-12 * v[j]);
        }
    }
    const wb_engine_ops *e = wb_engine_find("mujoco-native-fixed");
    if (!e) skip();
    const char *b[] = {"dmax=1e-4:0.9", "width=1e-5:0.1", "power=1:50"};
    assert_int_equal(wb_calib_space_init(&s, e, b, 3, &err), WB_OK);
    assert_int_equal(s.n, 5);
    const double values[5] = {31415.93, 171.8282, 0.0123, 0.0042, 3.25};
    wb_calib_snippet sn[WB_CALIB_MAX_SNIPPETS];
    const int n = wb_calib_snippets(&s, &d, 1e-4, values, sn, WB_CALIB_MAX_SNIPPETS);
    assert_int_equal(n, 4);
    const wb_calib_snippet *direct = mjcf(sn, n, "direct");
    if (!direct) {
        fail();
        return;
    }
    assert_non_null(strstr(direct->text, "solimp=\"0.0001 0.0123 0.0042 0.5 3.25\""));
    for (int k = 0; k < n; ++k) {
        assert_int_equal(wb_calib_snippet_load(&s, &d, &sn[k], &err), WB_OK);
        for (int j = 0; j < 5; ++j) assert_near(sn[k].value[j], values[j], 1e-12 * values[j]);
    }
}

/* An engine without a fixed native mode, and bad bounds, are refused with
 * messages that say what is wrong; bad weights and optimizers too.  The
 * study's parsers name the value (a bound, a method), the CLI puts the
 * option before it. */
static void bad_input_is_a_clear_error(void **state)
{
    (void)state;
    expect_space_error("ode-native", NULL, "ode-native is a native mode: calibrate fits the fixed contact");
    expect_space_error("ode-native", NULL, "ode-native-fixed");
    expect_space_error("reference", NULL, "reference mode");
    expect_space_error("ode-native-fixed", "kp=1e5:1e4", "expected LO < HI");
    expect_space_error("ode-native-fixed", "kd=0:10", "a log-domain search needs LO > 0");
    expect_space_error("ode-native-fixed", "kp=10:1e13", "outside the parameter's range");
    expect_space_error("ode-native-fixed", "kq=1:2", "has no real parameter kq to fit besides dt (it fits: kp, kd, max_vel)");
    expect_space_error("ode-native-fixed", "dt=1e-4:1e-3", "no real parameter dt");
    expect_space_error("ode-native-fixed", "stepper=0:1", "no real parameter stepper");
    expect_space_error("ode-native-fixed", "min_depth=0:0.02", "outside the parameter's range");
    expect_space_error("ode-native-fixed", "kp", "expected KEY=LO:HI");
    expect_space_error("ode-native-fixed", "kp=1:", "expected KEY=LO:HI");
    wb_calib_space s;
    wb_error err = {{0}};
    const char *ok[] = {"kp=1e3:1e6", "kd=1:1e3"};
    assert_int_equal(wb_calib_space_init(&s, wb_engine_find("ode-native-fixed"), ok, 2, &err), WB_OK);
    assert_true(s.lo[0] == 1e3 && s.hi[0] == 1e6 && s.lo[1] == 1 && s.hi[1] == 1e3 && s.log[0] && s.log[1]);
    /* bounds on another real parameter add it to the fit: linear from 0,
     * log from a positive bound */
    const char *more[] = {"min_depth=0:1e-3"};
    assert_int_equal(wb_calib_space_init(&s, wb_engine_find("ode-native-fixed"), more, 1, &err), WB_OK);
    assert_int_equal(s.n, 4); /* kp, kd, max_vel, then the added one */
    assert_string_equal(wb_engine_find("ode-native-fixed")->params[s.index[3]].name, "min_depth");
    assert_true(s.lo[3] == 0 && s.hi[3] == 1e-3 && !s.log[3]);
    /* one bound at a time, the message beginning with it */
    assert_int_equal(wb_calib_space_init(&s, wb_engine_find("ode-native-fixed"), NULL, 0, &err), WB_OK);
    assert_int_equal(wb_calib_space_bound(&s, "kd=5:1", &err), WB_ERR_INPUT);
    assert_string_equal(err.msg, "kd=5:1: ode-native-fixed.kd: bounds 5:1: expected LO < HI, both finite");

    wb_calib_method m;
    assert_int_equal(wb_calib_method_parse("bobyqa", &m, &err), WB_OK);
    assert_int_equal(m, WB_CALIB_BOBYQA);
    assert_int_equal(wb_calib_method_parse("newton", &m, &err), WB_ERR_INPUT);
    assert_string_equal(err.msg, "newton: expected neldermead, bobyqa, cobyla, sbplx or crs2");

    /* the CLI: exit status 2, the message on stderr */
    char buf[4096];
    const char *a1[] = {"walkbench", "calibrate", "--engine", "ode-native", NULL};
    assert_int_equal(run_cli(a1, NULL, buf, sizeof buf), 2);
    assert_non_null(strstr(buf, "ode-native is a native mode"));
    const char *a3[] = {"walkbench", "calibrate", NULL};
    assert_int_equal(run_cli(a3, NULL, buf, sizeof buf), 2);
    assert_non_null(strstr(buf, "--engine is required"));
    /* each bad value refused before any run, the whole message on stderr */
    static const struct {
        const char *option, *value, *msg;
    } bad[] = {
        {"--bounds", "kd=5:1", "--bounds kd=5:1: ode-native-fixed.kd: bounds 5:1: expected LO < HI, both finite"},
        {"--bounds", "kp", "--bounds kp: expected KEY=LO:HI"},
        {"--bounds", "kq=1:2", "--bounds kq=1:2: ode-native-fixed has no real parameter kq to fit besides dt "
                               "(it fits: kp, kd, max_vel)"},
        {"--optimizer", "newton", "--optimizer newton: expected neldermead, bobyqa, cobyla, sbplx or crs2"},
        {"--weights", "foo=1", "--weights: 'foo=1': expected KEY=W with KEY one of length, period, normal, "
                               "friction (W >= 0) or fall (W > 0)"},
        {"--weights", "normal=2,fall=0", "--weights: 'fall=0': expected KEY=W"},
        {"--weights", "normal=-1", "--weights: 'normal=-1': expected KEY=W"},
        {"--weights", "normal", "--weights: 'normal': expected KEY=W"},
        {"--weights", "normal=2x", "--weights: 'normal=2x': expected KEY=W"},
        {"--weights", "normal=1,,fall=2", "--weights 'normal=1,,fall=2': an empty item"},
        {"--weights", "normal=1,normal=2", "--weights normal given twice"},
        {"--weights", "length=0,period=0,normal=0,friction=0",
         "--weights length=0,period=0,normal=0,friction=0: the four figures' weights are all zero"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        const char *a[] = {"walkbench", "calibrate", "--engine", "ode-native-fixed", bad[i].option, bad[i].value,
                           NULL};
        char want[512];
        snprintf(want, sizeof want, "walkbench calibrate: %s", bad[i].msg);
        assert_int_equal(run_cli(a, NULL, buf, sizeof buf), 2);
        if (!strstr(buf, want)) print_error("'%s' lacks '%s'\n", buf, want);
        assert_non_null(strstr(buf, want));
    }
}

/* --heldout is read and checked before any work: an unknown key, a
 * malformed variant, a value that is no number or that the key refuses,
 * 'none' beside others, a variant twice -- each exit status 2 naming it,
 * nothing written (it once ran the whole calibration, exit 0, and noted
 * "Not held out" in calibrate.md).  The calibration that would run is
 * one evaluation of 1.5 s runs (the fewest in which the reference walks
 * both tables' two complete steps), so that the test stays short either
 * way. */
static void heldout_checked_before_any_work(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_heldout_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char out[600], buf[4096];
    snprintf(out, sizeof out, "%s/out", dir);
    static const struct { const char *h1, *h2, *want; } bad[] = {
        {"model.nokey=1", NULL, "--heldout model.nokey=1: no scenario key model.nokey"},
        {"model.gamma", NULL, "--heldout model.gamma: expected SECTION.KEY=NUMBER"},
        {"model.gamma=steep", NULL, "--heldout model.gamma=steep: 'steep' is not a decimal number"},
        {"model.gamma=0x1", NULL, "--heldout model.gamma=0x1: '0x1' is not a decimal number"},
        {"model.m=-1", NULL, "--heldout model.m=-1: model.m = -1: a leg's mass must be > 0"},
        {"run.steps=5", NULL, "--heldout run.steps=5: run.steps is not a real key"},
        {"engine.ode-native-fixed.kp=1e5", NULL, "no scenario key engine.ode-native-fixed.kp"},
        {"none", "model.gamma=0.01", "--heldout none stands alone"},
        {"model.gamma=0.01", "model.gamma=0.01", "--heldout model.gamma=0.01 given twice"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        const char *a[] = {"walkbench", "calibrate", "--engine", "ode-native-fixed", "--max-evals", "1", "--time",
                           "1.5", "--out", out, "--heldout", bad[i].h1, bad[i].h2 ? "--heldout" : NULL, bad[i].h2,
                           NULL};
        const int rc = run_cli_within(a, NULL, buf, sizeof buf, 300);
        struct stat st;
        const int wrote = stat(out, &st) == 0;
        if (wrote) remove_tree(out);
        if (rc != 2 || wrote || !strstr(buf, bad[i].want))
            fail_msg("--heldout %s%s%s: exit %d, %s, said: %s", bad[i].h1, bad[i].h2 ? " --heldout " : "",
                     bad[i].h2 ? bad[i].h2 : "", rc, wrote ? "wrote its folder" : "wrote nothing", buf);
    }
    /* the study's own check, for a caller of the library */
    const wb_desc t1 = load_scenario("table1.ini", NULL, 0);
    wb_error err = {{0}};
    assert_int_equal(wb_calib_heldout_check(&t1, "contact.k=1.5e6", &err), WB_OK);
    assert_int_equal(wb_calib_heldout_check(&t1, "contact.kk=1.5e6", &err), WB_ERR_INPUT);
    assert_non_null(strstr(err.msg, "--heldout contact.kk=1.5e6: no scenario key contact.kk"));
    rmdir(dir);
}

/* ---- the CLI end to end ------------------------------------------------------------------- */

/* A short calibration writes calibrate.json, with the objective's weights
 * as --weights set them, and settings that `run --settings` loads: the
 * run's parameters are the fitted ones. */
static void cli_calibrate_then_run_with_settings(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_calib_cli_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char table1[512], out[600], json[700], buf[8192];
    snprintf(table1, sizeof table1, "%s/table1.ini", WB_SCENARIO_DIR);
    snprintf(out, sizeof out, "%s/out", dir);
    const char *a1[] = {"walkbench", "calibrate", table1, "--engine", "ode-native-fixed", "--time", "2",
                        "--max-evals", "4", "--heldout", "none", "--jobs", "2", "--weights", "normal=2,fall=100",
                        "--out", out, NULL};
    assert_int_equal(run_cli(a1, NULL, buf, sizeof buf), 0);
    assert_non_null(strstr(buf, "calibrate ode-native-fixed: eval 4/4")); /* the progress line */
    snprintf(json, sizeof json, "%s/calibrate.json", out);
    char *text = wb_read_file(json, NULL);
    assert_non_null(text);
    cJSON *j = cJSON_Parse(text);
    free(text);
    /* --weights set the two it names, the others kept their defaults */
    const cJSON *w = cJSON_GetObjectItem(cJSON_GetObjectItem(j, "objective"), "weights");
    static const char *const wk[] = {"length", "period", "normal", "friction", "fall"};
    static const double wv[] = {1, 1, 2, 1, 100};
    for (int k = 0; k < 5; ++k) assert_true(cJSON_GetObjectItem(w, wk[k])->valuedouble == wv[k]);
    const cJSON *st = cJSON_GetObjectItem(cJSON_GetObjectItem(j, "settings"), "ode-native-fixed");
    assert_non_null(st);
    const double kp = cJSON_GetObjectItem(st, "kp")->valuedouble, kd = cJSON_GetObjectItem(st, "kd")->valuedouble;
    cJSON_Delete(j);
    char res[700];
    snprintf(res, sizeof res, "%s/run.json", dir);
    const char *a2[] = {"walkbench", "run", table1, "--engine", "ode-native-fixed", "--settings", json, "--time",
                        "1", "--json", NULL};
    assert_int_equal(run_cli(a2, res, buf, sizeof buf), 0);
    text = wb_read_file(res, NULL);
    j = cJSON_Parse(text);
    free(text);
    const cJSON *ep = cJSON_GetObjectItem(j, "engine_params");
    assert_true(strtod(cJSON_GetObjectItem(ep, "kp")->valuestring, NULL) == kp);
    assert_true(strtod(cJSON_GetObjectItem(ep, "kd")->valuestring, NULL) == kd);
    cJSON_Delete(j);
    const char *rm[] = {"calibrate.json", "calibrate.md", "calibrate.html", "calibrate_history.png",
                        "calibrate_history.svg"};
    for (int i = 0; i < 5; ++i) {
        char path[800];
        snprintf(path, sizeof path, "%s/%s", out, rm[i]);
        unlink(path);
    }
    rmdir(out);
    unlink(res);
    rmdir(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(optimizer_finds_known_optimum),
        cmocka_unit_test(optimizer_stays_in_bounds),
        cmocka_unit_test(global_search_repeats),
        cmocka_unit_test(calibration_from_optimum_stays),
        cmocka_unit_test(default_outside_bounds_starts_in_middle),
        cmocka_unit_test(shipped_ode_calibration_halves_both_errors),
        cmocka_unit_test(snippets_load_back),
        cmocka_unit_test(shipped_calibrations_read_back),
        cmocka_unit_test(mujoco_snippets_load_back),
        cmocka_unit_test(mujoco_standard_solref_runs_as_direct),
        cmocka_unit_test(fitted_solimp_loads_back),
        cmocka_unit_test(bad_input_is_a_clear_error),
        cmocka_unit_test(heldout_checked_before_any_work),
        cmocka_unit_test(cli_calibrate_then_run_with_settings),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
