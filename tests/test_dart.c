/* Tests of the DART engines (engines/dart): dart-forced against the
 * reference, dart-rigid's documented behaviour, and the guard of DART's
 * process-wide contact parameters.  DART's mass matrix against the core's
 * equations, set_state and DART's own failures are the conformance suite's
 * (tests/test_conformance.c: "mass matrix", "set state", "library fault"). */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "dart/dart_engine.h"
#include "dart/dart_probe.h"
#include "walkbench/reference.h"

/* dart-forced at its default dt (1e-4 s) walks Table I within 1 % of the
 * reference on step length and period and 5 % on the peak normal force
 * (agrees_with_reference), and Table II
 * within 2 % (measured 0.5 % and 0.7 % over 10 s, 0.7 % and 1.0 % over
 * the bench's 20 s). */
static void dart_forced_agrees_with_reference(void **state)
{
    (void)state;
    agrees_with_reference(&wb_engine_dart_forced);
    const wb_desc d = load_scenario("table2.ini", NULL, 0);
    wb_result r = run_engine(&d, &wb_engine_dart_forced, 0, 10.0, NULL, NULL);
    wb_result ref = run_engine(&d, &wb_engine_reference, 0, 10.0, NULL, NULL);
    assert_false(r.fell);
    print_message("dart-forced, Table II: L %+.2f %%, T %+.2f %%\n",
                  100 * (r.summary.step_length / ref.summary.step_length - 1),
                  100 * (r.summary.step_period / ref.summary.step_period - 1));
    assert_true(rel_diff(r.summary.step_length, ref.summary.step_length) < 0.02);
    assert_true(rel_diff(r.summary.step_period, ref.summary.step_period) < 0.02);
    wb_result_free(&r);
    wb_result_free(&ref);
}

static wb_result rigid(const char *scen, double dt, const char *liftoff, double T)
{
    wb_desc d = load_scenario(scen, NULL, 0);
    wb_error err = {{0}};
    if (liftoff) assert_int_equal(wb_desc_add_setting(&d, "dart-rigid", "liftoff", liftoff, "test", &err), WB_OK);
    return run_engine(&d, &wb_engine_dart_rigid, dt, T, NULL, NULL);
}

/* dart-rigid's documented verdicts (docs/engines.md): it walks Table I at
 * DART's default dt with the default lift-off threshold, but not without
 * one (the stance foot's jitter about DART's ground reads as lift-offs);
 * its peak normal force is the heel strike's impulse over dt, so it scales
 * as 1/dt; and it falls on Table II, whose initial state has the stance
 * foot 2.4 mm in the ground. */
static void dart_rigid_documented_verdicts(void **state)
{
    (void)state;
    wb_result a = rigid("table1.ini", 1e-3, NULL, 10.0);
    wb_result b = rigid("table1.ini", 1e-4, NULL, 10.0);
    assert_false(a.fell);
    assert_false(b.fell);
    print_message("dart-rigid, Table I: L %.4f m at dt 1e-3, %.4f at 1e-4; peak N %.0f N and %.0f N: "
                  "N dt %.3f and %.3f N s\n", a.summary.step_length, b.summary.step_length,
                  a.summary.peak_normal, b.summary.peak_normal, a.summary.peak_normal * 1e-3,
                  b.summary.peak_normal * 1e-4);
    assert_near(a.summary.peak_normal * 1e-3, b.summary.peak_normal * 1e-4, 0.05 * a.summary.peak_normal * 1e-3);
    /* within 5 % of the reference's gait, not 1 %: a rigid, plastic impact */
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_result ref = run_engine(&d, &wb_engine_reference, 0, 10.0, NULL, NULL);
    assert_true(rel_diff(a.summary.step_length, ref.summary.step_length) < 0.05);
    assert_true(rel_diff(a.summary.step_period, ref.summary.step_period) < 0.05);
    wb_result z = rigid("table1.ini", 1e-3, "0", 10.0);
    print_message("dart-rigid without a lift-off threshold: %s at %.2f s\n", z.fell ? z.fall_reason : "walks", z.fall_time);
    assert_true(z.fell);
    wb_result t2 = rigid("table2.ini", 1e-3, NULL, 5.0);
    print_message("dart-rigid, Table II: %s at %.2f s after %d heel strikes\n", t2.fell ? t2.fall_reason : "walks",
                  t2.fall_time, t2.strikes);
    assert_true(t2.fell);
    wb_result_free(&a);
    wb_result_free(&b);
    wb_result_free(&ref);
    wb_result_free(&z);
    wb_result_free(&t2);
}

/* DART's contact softening is process-wide: if other code changes it while
 * a dart-rigid engine lives, its next step is an engine error, not a run
 * with someone else's contact; two instances side by side run alike. */
static void dart_globals_guarded(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_engine a = create_engine(&d, &wb_engine_dart_rigid, 0, NULL, 0);
    wb_engine b = create_engine(&d, &wb_engine_dart_rigid, 0, NULL, 0);
    wb_roles roles;
    const double q0[4] = {d.init.x0, d.init.y0, d.init.theta1, d.init.theta2};
    wb_roles_init(&roles, &d, q0);
    for (int i = 0; i < 100; ++i) {
        step_engine(&a, &roles, 10.0, NULL);
        step_engine(&b, &roles, 10.0, NULL);
    }
    double t[2], q[2][4], qd[2][4];
    engine_state(&a, &t[0], q[0], qd[0]);
    engine_state(&b, &t[1], q[1], qd[1]);
    for (int i = 0; i < 4; ++i) assert_near(q[0][i], q[1][i], 0.0);
    wb_dart_set_global_erp(0.2);
    wb_located ev;
    wb_error err = {{0}};
    assert_int_equal(wb_engine_advance(&a, &roles, 10.0, &ev, &err), WB_ERR_SOLVER);
    print_message("after a change of DART's ERP: %s\n", err.msg);
    assert_non_null(strstr(err.msg, "dart-rigid"));
    wb_dart_set_global_erp(0.01); /* DART's default back */
    step_engine(&b, &roles, 10.0, NULL);
    wb_engine_destroy(&a);
    wb_engine_destroy(&b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(dart_forced_agrees_with_reference),
        cmocka_unit_test(dart_rigid_documented_verdicts),
        cmocka_unit_test(dart_globals_guarded),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
