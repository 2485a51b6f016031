/* Tests of the gait's stability in an engine (studies/fixedpoint.c): the
 * least-squares Jacobian that a fixed-step engine's rough map needs, its
 * uncertainty, and the walk back from a push (Prony) as a second,
 * Jacobian-free measure of the dominant multiplier. */
#include "test_util.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "engines.h"
#include "fixedpoint.h"
#include "stability.h"
#include "walkbench/reference.h"

static wb_fixedpoint solve(const char *engine, double dt, wb_fp_method method)
{
    wb_desc d = load_scenario("table1.ini", NULL, 0);
    const wb_engine_ops *e = engine ? wb_engine_find(engine) : &wb_engine_reference;
    assert_non_null(e);
    wb_error err = {{0}};
    if (dt > 0) assert_int_equal(wb_engine_set_dt(&d, e, dt, "dt", &err), WB_OK);
    wb_fixedpoint fp;
    assert_int_equal(wb_fp_solve_with(&d, e, 1, NULL, method, &fp, &err), WB_OK);
    assert_true(fp.converged);
    print_message("%s dt %g (%s, step %g): |lambda| %.6f +- %.2g, %.6f%+.6fi, residual %.2g < tol %.2g\n",
                  e->name, dt, wb_fp_method_name(fp.method), fp.step, fp.max_mult, fp.max_mult_u, fp.mult_re[0],
                  fp.mult_im[0], fp.residual, fp.tol);
    return fp;
}

/* The reference's map is smooth, so central differences of 1e-6 are its
 * Jacobian (they match the Prony estimate of tests/test_fixedpoint.c and
 * Garcia's analytic limit); the least-squares method, made for rough maps,
 * must find the same dominant pair on it: within 1e-3 (its bias at the
 * smallest step, 1e-3, is about 3e-5, and its bootstrap uncertainty below
 * 1e-4 on a smooth map). */
static void least_squares_agrees_with_central_differences(void **state)
{
    (void)state;
    const wb_fixedpoint c = solve(NULL, 0, WB_FP_CENTRAL), l = solve(NULL, 0, WB_FP_LSQ);
    assert_int_equal(c.method, WB_FP_CENTRAL);
    assert_int_equal(l.method, WB_FP_LSQ);
    assert_int_equal(c.nmult, WB_FP_DIM);
    assert_int_equal(l.nmult, 5);
    assert_near(l.mult_re[0], c.mult_re[0], 1e-3);
    assert_near(fabs(l.mult_im[0]), fabs(c.mult_im[0]), 1e-3);
    assert_true(l.max_mult_u > 0 && l.max_mult_u < 1e-3);
    /* central differences' own uncertainty (against twice the step) is
     * that of a smooth map's difference quotient: far below 1e-4 */
    assert_true(c.max_mult_u > 0 && c.max_mult_u < 1e-4);
}

/* After a push the step lengths return as a damped rotation at the rate of
 * the dominant multiplier: the Prony fit of the walk back is a second
 * estimate of it, made from the simulation alone.  The swing-angle pushes
 * are small enough to be linear: within 2e-3 (and 3 uncertainties) of the
 * Jacobian's modulus and 0.01 rad of its argument; the hip pushes of 2 and
 * 5 % of the hip's speed carry their nonlinearity into the first fitted
 * steps: within 0.01 and 0.02 rad. */
static void push_response_gives_the_dominant_multiplier(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    const wb_fixedpoint fp = solve(NULL, 0, WB_FP_AUTO);
    wb_push_response r[WB_NPUSH];
    wb_error err = {{0}};
    assert_int_equal(wb_fp_push(&d, &wb_engine_reference, &fp, r, &err), WB_OK);
    const double arg = fabs(atan2(fp.mult_im[0], fp.mult_re[0]));
    for (int p = 0; p < WB_NPUSH; ++p) {
        print_message("%s %g: decay %.5f +- %.2g, rotation %.5f +- %.2g (%d steps); Jacobian %.5f at %.5f\n",
                      wb_push_name(r[p].kind), r[p].size, r[p].modulus, r[p].u_modulus, r[p].rotation,
                      r[p].u_rotation, r[p].steps, fp.max_mult, arg);
        assert_false(r[p].fell);
        assert_true(r[p].fitted);
        assert_true(r[p].im > 0); /* a complex pair, as the Jacobian has */
        const int linear = r[p].kind == WB_PUSH_SWING_ANGLE;
        assert_near(r[p].modulus, fp.max_mult, linear ? 2e-3 : 1e-2);
        assert_near(r[p].rotation, arg, linear ? 1e-2 : 2e-2);
        assert_true(r[p].u_modulus > 0);
        /* the deviation decays: the last fitted step is far below the first */
        assert_true(fabs(r[p].dev[r[p].steps - 1]) < 1e-3 * fabs(r[p].dev[0]));
    }
}

#if WB_TEST_WITH_ODE
/* ode-implicit carries the law through a fixed step (an implicit row), so
 * its gait converges to the reference's as dt falls: at 1e-4 its dominant
 * |lambda| within 0.05 of the reference's, and at 5e-4 (rougher) agreeing
 * with 1e-4's within their combined uncertainty; each uncertainty at most
 * 0.05 (the bars).  The rough map's Newton tolerance is set from
 * its roughness, above the smooth 1e-10. */
static void ode_implicit_multipliers_with_their_uncertainty(void **state)
{
    (void)state;
    const wb_fixedpoint ref = solve(NULL, 0, WB_FP_AUTO);
    const wb_fixedpoint a = solve("ode-implicit", 1e-4, WB_FP_AUTO), b = solve("ode-implicit", 5e-4, WB_FP_AUTO);
    assert_int_equal(a.method, WB_FP_LSQ);
    assert_true(a.max_mult_u > 0 && a.max_mult_u <= 0.05);
    assert_true(b.max_mult_u > 0 && b.max_mult_u <= 0.05);
    assert_true(fabs(a.max_mult - b.max_mult) <= hypot(a.max_mult_u, b.max_mult_u));
    assert_near(a.max_mult, ref.max_mult, 0.05);
    assert_true(b.tol > 1e-10 && b.residual < b.tol && b.noise > 0);
}
#endif

#if WB_TEST_WITH_SIMBODY
/* simbody-forced applies the law itself with an adaptive integrator: its
 * dominant pair is the reference's to within 1e-3 (an independent
 * integration of the same equations). */
static void simbody_forced_has_the_reference_multipliers(void **state)
{
    (void)state;
    const wb_fixedpoint ref = solve(NULL, 0, WB_FP_AUTO), s = solve("simbody-forced", 0, WB_FP_AUTO);
    assert_near(s.mult_re[0], ref.mult_re[0], 1e-3);
    assert_near(fabs(s.mult_im[0]), fabs(ref.mult_im[0]), 1e-3);
    assert_true(s.max_mult_u < 1e-3);
}

/* simbody-native's contact is the law's Hertz normal force to rounding
 * with Hollars' friction curve: its dominant pair is the reference's run
 * with contact.friction = hollars, to within 1e-3 (the bar). */
static void simbody_native_has_the_hollars_reference_multipliers(void **state)
{
    (void)state;
    static const char *const hollars[] = {"contact.friction=hollars"};
    const wb_desc dh = load_scenario("table1.ini", hollars, 1);
    wb_fixedpoint ref;
    wb_error err = {{0}};
    assert_int_equal(wb_fp_solve(&dh, &wb_engine_reference, 1, NULL, &ref, &err), WB_OK);
    assert_true(ref.converged);
    const wb_fixedpoint s = solve("simbody-native", 0, WB_FP_AUTO);
    print_message("reference (hollars) %.6f%+.6fi, simbody-native %.6f%+.6fi\n", ref.mult_re[0], ref.mult_im[0],
                  s.mult_re[0], s.mult_im[0]);
    assert_near(s.mult_re[0], ref.mult_re[0], 1e-3);
    assert_near(fabs(s.mult_im[0]), fabs(ref.mult_im[0]), 1e-3);
}
#endif

/* fixedpoint's JSON gives every multiplier its uncertainty, names the
 * method and Newton's tolerance, and --push adds the four pushes; bad
 * input exits 2 naming the option. */
static void fixedpoint_json_has_uncertainties(void **state)
{
    (void)state;
    const char *argv[] = {"walkbench", "fixedpoint", "table1", "--push", "--json", NULL};
    cJSON *j = cli_json(argv);
    const cJSON *m = cJSON_GetObjectItem(j, "multipliers"), *u = cJSON_GetObjectItem(j, "multiplier_uncertainties");
    assert_int_equal(cJSON_GetArraySize(m), WB_FP_DIM);
    assert_int_equal(cJSON_GetArraySize(u), WB_FP_DIM);
    for (int i = 0; i < WB_FP_DIM; ++i) assert_int_equal(cJSON_GetArraySize(cJSON_GetArrayItem(u, i)), 3);
    /* the reference's own method, and its tolerance 100 x the map's rtol 1e-12 */
    assert_string_equal(cJSON_GetObjectItem(j, "jacobian")->valuestring, "sensitivities");
    assert_near(cJSON_GetObjectItem(j, "tolerance")->valuedouble, 1e-10, 1e-20);
    assert_true(cJSON_GetObjectItem(j, "largest_multiplier_modulus_uncertainty")->valuedouble > 0);
    const cJSON *p = cJSON_GetObjectItem(j, "push_response");
    assert_int_equal(cJSON_GetArraySize(p), WB_NPUSH);
    for (int i = 0; i < WB_NPUSH; ++i)
        assert_true(cJSON_IsTrue(cJSON_GetObjectItem(cJSON_GetArrayItem(p, i), "fitted")));
    cJSON_Delete(j);
    char err[1024];
    const char *bad[] = {"walkbench", "fixedpoint", "table1", "--jacobian", "newton", NULL};
    assert_int_equal(run_cli(bad, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "--jacobian newton"));
    const char *pv[] = {"walkbench", "fixedpoint", "table1", "--push", "--vary", "model.gamma=0.02:0.03:0.01", NULL};
    assert_int_equal(run_cli(pv, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "--push"));
}

/* `walkbench stability` on the reference: its record is the fixed point
 * computed on its own (the same solve), the doubling slope the
 * continuation's (tests/test_fixedpoint.c: 0.098413 to 4e-6, itself
 * docs/studies.md's 0.09841 +- 3e-6); stability.json reads back, and the
 * bench's and the paper's reports show the section from it.  A file that
 * is not one is refused naming it, exit 2. */
static void stability_command_and_reports(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_stab_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char out[4200], json[4300], md[4300];
    snprintf(out, sizeof out, "%s/st", dir);
    snprintf(json, sizeof json, "%s/stability.json", out);
    snprintf(md, sizeof md, "%s/stability.md", out);
    const char *argv[] = {"walkbench", "stability", "--engines", "reference", "--out", out, "--jobs", "1", NULL};
    char err[2048];
    assert_int_equal(run_cli(argv, NULL, err, sizeof err), 0);
    wb_stability *s;
    int n;
    wb_error e = {{0}};
    assert_int_equal(wb_stability_load(json, &s, &n, &e), WB_OK);
    assert_int_equal(n, 1);
    assert_string_equal(s[0].engine, "reference");
    const wb_fixedpoint fp = solve(NULL, 0, WB_FP_AUTO);
    assert_near(s[0].t1.mod, fp.max_mult, 1e-12);
    assert_true(s[0].t1.u_mod > 0);
    assert_true(s[0].t2.converged && s[0].t2.period == 2 && s[0].t2.stable);
    assert_true(s[0].doubling_found);
    assert_near(s[0].doubling, 0.098413, 4e-6);
    assert_true(s[0].doubling_lo < s[0].doubling && s[0].doubling < s[0].doubling_hi);
    for (int p = 0; p < WB_NPUSH; ++p) assert_true(s[0].push[p].fitted);
    free(s);
    char *text = wb_read_file(md, NULL);
    assert_non_null(strstr(text, "Gait stability"));
    assert_non_null(strstr(text, "| reference |"));
    free(text);
    /* the bench's report and the paper's, from the file */
    char bout[4200], rep[4300];
    snprintf(bout, sizeof bout, "%s/bench", dir);
    snprintf(rep, sizeof rep, "%s/report.md", bout);
    const char *bench[] = {"walkbench", "bench", "table1", "--engines", "reference", "--time", "1", "--calibrated",
                           "none", "--stability", json, "--out", bout, NULL};
    assert_int_equal(run_cli(bench, NULL, err, sizeof err), 0);
    text = wb_read_file(rep, NULL);
    assert_non_null(strstr(text, "## Gait stability"));
    free(text);
    char pout[4200], prep[4300];
    snprintf(pout, sizeof pout, "%s/paper", dir);
    snprintf(prep, sizeof prep, "%s/paper.md", pout);
    setenv("WALKBENCH_PAPER_QUICK", "1", 1);
    const char *paper[] = {"walkbench", "paper", "--stability", json, "--out", pout, "--jobs", "1", NULL};
    assert_int_equal(run_cli(paper, NULL, err, sizeof err), 0);
    unsetenv("WALKBENCH_PAPER_QUICK");
    text = wb_read_file(prep, NULL);
    assert_non_null(strstr(text, "## Gait stability"));
    free(text);
    /* a file that is not a stability.json */
    const char *badb[] = {"walkbench", "bench", "table1", "--engines", "reference", "--time", "1", "--stability", md,
                          "--out", bout, NULL};
    assert_int_equal(run_cli(badb, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, md));
    const char *badp[] = {"walkbench", "paper", "--stability", "/nonexistent/stability.json", "--out", bout, NULL};
    assert_int_equal(run_cli(badp, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "/nonexistent/stability.json"));
    remove_tree(dir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(least_squares_agrees_with_central_differences),
        cmocka_unit_test(push_response_gives_the_dominant_multiplier),
        cmocka_unit_test(fixedpoint_json_has_uncertainties),
        cmocka_unit_test(stability_command_and_reports),
#if WB_TEST_WITH_ODE
        cmocka_unit_test(ode_implicit_multipliers_with_their_uncertainty),
#endif
#if WB_TEST_WITH_SIMBODY
        cmocka_unit_test(simbody_forced_has_the_reference_multipliers),
        cmocka_unit_test(simbody_native_has_the_hollars_reference_multipliers),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
