/* Tests of the step-to-step map's fixed points (studies/fixedpoint.c). */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "fixedpoint.h"
#include "reference/reference.h"

/* Table I's period-one fixed point, solved once for the tests below. */
static wb_fixedpoint table1_fixed_point(void)
{
    static wb_fixedpoint fp;
    static int solved;
    if (!solved) {
        const wb_desc d = load_scenario("table1.ini", NULL, 0);
        wb_error err = {{0}};
        assert_int_equal(wb_fp_solve(&d, &wb_engine_reference, 1, NULL, &fp, &err), WB_OK);
        solved = 1;
    }
    return fp;
}

/* Newton converges from Table I's settled gait to a residual below 1e-10,
 * and the fixed point is the gait the direct simulation converges to: the
 * tightest run of docs/convergence.md's study settles at 0.1927404906 m
 * (rtol 1e-10, atol 1e-11), an independent computation of the same number. */
static void newton_converges_on_table1(void **state)
{
    (void)state;
    const wb_fixedpoint fp = table1_fixed_point();
    assert_true(fp.converged);
    assert_true(fp.residual < 1e-10);
    assert_near(fp.step_length, 0.1927404906, 2e-9);
    assert_true(fp.stable);
    /* one multiplier is the section's zero */
    assert_near(hypot(fp.mult_re[WB_FP_DIM - 1], fp.mult_im[WB_FP_DIM - 1]), 0.0, 1e-3);
}

/* The multipliers are those of the walk: a perturbed fixed point, walked on
 * step after step, returns to it along the dominant complex pair.  One
 * coordinate's deviation x_k then obeys x_{k+2} = a x_{k+1} + b x_k, whose
 * roots are that pair: a least-squares fit of a and b over steps 2-13
 * (after the stiff contact modes have died out, before the 1e-11 noise of
 * the map) estimates the multipliers by a second method, Prony's, from the
 * simulation alone; its modulus and argument must match the Jacobian's
 * eigenvalues. */
static void multipliers_match_perturbation_decay(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    const wb_fixedpoint fp = table1_fixed_point();
    assert_true(fp.converged);
    double s[WB_FP_DIM];
    memcpy(s, fp.s, sizeof s);
    s[5] += 1e-2; /* leg 1's rate, rad/s */
    enum { K = 14 };
    double x[K];
    for (int k = 0; k < K; ++k) {
        double nx[WB_FP_DIM];
        assert_int_equal(wb_fp_map(&d, &wb_engine_reference, 1, s, nx, NULL, NULL), 0);
        memcpy(s, nx, sizeof s);
        x[k] = s[5] - fp.s[5];
    }
    double A11 = 0, A12 = 0, A22 = 0, r1 = 0, r2 = 0;
    for (int k = 2; k + 2 < K; ++k) {
        A11 += x[k + 1] * x[k + 1];
        A12 += x[k + 1] * x[k];
        A22 += x[k] * x[k];
        r1 += x[k + 2] * x[k + 1];
        r2 += x[k + 2] * x[k];
    }
    const double det = A11 * A22 - A12 * A12;
    const double a = (r1 * A22 - r2 * A12) / det, b = (A11 * r2 - A12 * r1) / det;
    assert_true(a * a + 4 * b < 0); /* a complex pair, as the Jacobian says */
    const double mod = sqrt(-b), arg = acos(a / (2 * mod));
    const double jmod = hypot(fp.mult_re[0], fp.mult_im[0]), jarg = fabs(atan2(fp.mult_im[0], fp.mult_re[0]));
    print_message("dominant multiplier: Jacobian %.5f at %.5f rad; from the walk %.5f at %.5f rad\n", jmod, jarg,
                  mod, arg);
    assert_near(mod, jmod, 0.02 * jmod);
    assert_near(arg, jarg, 0.02 * jarg);
}

/* Table II's period-two gait is a stable fixed point of the two-step map,
 * and of the one-step map only an unstable one (its doubling has happened):
 * the paper's claim 2, by the multipliers rather than by eye. */
static void table2_period_two(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table2.ini", NULL, 0);
    wb_fixedpoint p1, p2;
    wb_error err = {{0}};
    assert_int_equal(wb_fp_solve(&d, &wb_engine_reference, 2, NULL, &p2, &err), WB_OK);
    assert_true(p2.converged);
    assert_int_equal(p2.period, 2);
    assert_true(p2.stable);
    assert_int_equal(wb_fp_solve(&d, &wb_engine_reference, 1, NULL, &p1, &err), WB_OK);
    assert_true(p1.converged);
    assert_false(p1.stable);
    /* the period-one orbit lost its stability through -1 */
    assert_true(p1.mult_re[0] < -1.0 && fabs(p1.mult_im[0]) < 1e-9);
}

/* Solved as a period-3 orbit, Table I's gait is reported as what it is:
 * the period-one orbit (least period 1), with P's own multipliers, not
 * their cubes. */
static void least_period_is_reported(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    const wb_fixedpoint p1 = table1_fixed_point();
    wb_fixedpoint p3;
    wb_error err = {{0}};
    assert_int_equal(wb_fp_solve(&d, &wb_engine_reference, 3, NULL, &p3, &err), WB_OK);
    assert_true(p3.converged);
    assert_int_equal(p3.period, 1);
    assert_true(p3.residual < 1e-8);
    assert_near(p3.step_length, p1.step_length, 1e-9);
    assert_near(p3.max_mult, p1.max_mult, 1e-4);
    assert_near(p3.mult_re[0], p1.mult_re[0], 1e-4);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(newton_converges_on_table1),
        cmocka_unit_test(multipliers_match_perturbation_decay),
        cmocka_unit_test(table2_period_two),
        cmocka_unit_test(least_period_is_reported),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
