/* Tests of the step-to-step map's fixed points (studies/fixedpoint.c). */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "continuation.h"
#include "fixedpoint.h"
#include "walkbench/reference.h"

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

/* A fixed point set up with the given multipliers (the rest 0). */
static wb_fixedpoint with_multipliers(const double (*m)[2], int n)
{
    wb_fixedpoint fp;
    memset(&fp, 0, sizeof fp);
    for (int i = 0; i < n; ++i) fp.mult_re[i] = m[i][0], fp.mult_im[i] = m[i][1];
    return fp;
}

static int crossed(const double (*a)[2], int na, const double (*b)[2], int nb, wb_bif_kind *kind)
{
    const wb_fixedpoint fa = with_multipliers(a, na), fb = with_multipliers(b, nb);
    const wb_unstable ua = wb_cont_unstable(&fa), ub = wb_cont_unstable(&fb);
    return wb_cont_crossed(&ua, &ub, kind);
}

/* The criterion: the number of multipliers outside the unit circle, and
 * what crossed from the class whose count changed. */
static void crossing_criterion(void **state)
{
    (void)state;
    wb_bif_kind k;
    /* a real multiplier through -1, and through +1 */
    const double pd_a[][2] = {{-0.99, 0}, {0.3, 0.2}, {0.3, -0.2}}, pd_b[][2] = {{-1.01, 0}, {0.3, 0.2}, {0.3, -0.2}};
    assert_true(crossed(pd_a, 3, pd_b, 3, &k));
    assert_int_equal(k, WB_BIF_PERIOD_DOUBLING);
    const double f_a[][2] = {{0.99, 0}}, f_b[][2] = {{1.01, 0}};
    assert_true(crossed(f_a, 1, f_b, 1, &k));
    assert_int_equal(k, WB_BIF_FOLD);
    /* a complex pair leaving the circle: Neimark-Sacker, no real multiplier moved */
    const double ns_a[][2] = {{0.6, 0.79}, {0.6, -0.79}, {-0.5, 0}}, ns_b[][2] = {{0.6, 0.81}, {0.6, -0.81}, {-0.5, 0}};
    assert_true(crossed(ns_a, 3, ns_b, 3, &k));
    assert_int_equal(k, WB_BIF_NEIMARK_SACKER);
    /* a complex pair outside the circle meeting on the real axis and parting
     * into two reals below -1: nothing crossed (counting the real ones below
     * -1 alone saw two more, a "doubling") */
    const double co_a[][2] = {{-1.3, 0.1}, {-1.3, -0.1}}, co_b[][2] = {{-1.2, 0}, {-1.4, 0}};
    assert_false(crossed(co_a, 2, co_b, 2, &k));
    /* a doubling behind a larger unstable pair (the dominant multiplier alone
     * did not show it) */
    const double bh_a[][2] = {{0.1, 1.5}, {0.1, -1.5}, {-0.98, 0}}, bh_b[][2] = {{0.1, 1.5}, {0.1, -1.5}, {-1.02, 0}};
    assert_true(crossed(bh_a, 3, bh_b, 3, &k));
    assert_int_equal(k, WB_BIF_PERIOD_DOUBLING);
    /* and back inside: a crossing too */
    assert_true(crossed(pd_b, 3, pd_a, 3, &k));
    assert_int_equal(k, WB_BIF_PERIOD_DOUBLING);
}

typedef struct events {
    int n, points;
    double T[8];
    wb_bifurcation b[4];
} events;

static void count_point(void *user, double v, const wb_fixedpoint *fp)
{
    (void)v;
    events *E = user;
    if (fp->converged && E->points < 8) E->T[E->points++] = fp->step_period;
}

static void record_event(void *user, const wb_bifurcation *b)
{
    events *E = user;
    if (E->n < 4) E->b[E->n] = *b;
    E->n++;
}

/* Table I's period-one gait continued up the slope by 0.04 from 0.02.  At
 * 0.06 Newton, started from 0.02's fixed point, reaches another orbit, an
 * unstable one (step period 0.378 s, a multiplier 3.8): the bisection
 * shows the branch going on unchanged to within a bracket of 0.06, so the
 * value is solved again from there -- no "fold" is reported, and the point
 * is the branch's (0.4686 s).  Between 0.06 and 0.1 the gait doubles:
 * located, the reference's multipliers being from its sensitivities, by
 * halvings down to a bracket below WB_CONT_BRACKET_SENS (22 of them: 0.04 /
 * 2^22 = 9.5e-9), the multiplier at its ends straddling -1 closely (a
 * smooth crossing), where steps of 0.005 put it too (0.0984135 at rtol
 * 1e-11 and 1e-12 alike, docs/studies.md: the 1e-8 asked covers both the
 * bracket and the integration), and the continuation stops there as
 * asked. */
static void continuation_locates_the_doubling(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    events E = {0};
    wb_cont_plan p = {.base = &d, .engine = &wb_engine_reference, .period = 1,
                      .stop = WB_CONT_STOP_DOUBLING | WB_CONT_STOP_LOST,
                      .on_point = count_point, .on_event = record_event, .user = &E};
    wb_error err = {{0}};
    assert_int_equal(wb_vary_parse("model.gamma=0.02:0.14:0.04", &p.vary, &err), WB_OK);
    wb_cont_result r;
    assert_int_equal(wb_continue(&p, &r, &err), WB_OK);
    assert_int_equal(E.n, 1);
    assert_int_equal(r.events, 1);
    assert_int_equal(r.points, 3); /* 0.02, 0.06, 0.1: stopped at the doubling, before 0.14 */
    assert_int_equal(E.points, 3);
    assert_near(E.T[1], 0.468586, 1e-6);
    assert_int_equal(E.b[0].kind, WB_BIF_PERIOD_DOUBLING);
    assert_int_equal(E.b[0].bisections, 22);
    assert_int_equal(wb_cont_bisections(&wb_engine_reference, WB_FP_AUTO, 0.04), 22);
    assert_int_equal(wb_cont_bisections(&wb_engine_reference, WB_FP_CENTRAL, 0.04), WB_CONT_BISECTIONS);
    assert_near(E.b[0].hi - E.b[0].lo, 0.04 / (1 << 22), 1e-15);
    assert_true(E.b[0].hi - E.b[0].lo < WB_CONT_BRACKET_SENS);
    assert_true(E.b[0].re[0] > -1.0 && E.b[0].re[0] < -0.999 && E.b[0].im[0] == 0.0);
    assert_true(E.b[0].re[1] < -1.0 && E.b[0].re[1] > -1.001 && E.b[0].im[1] == 0.0);
    assert_int_equal(E.b[0].jump, WB_JUMP_NONE);
    assert_near(r.first_doubling, 0.098413, 4e-6);
    assert_true(isnan(r.lost_at));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(newton_converges_on_table1),
        cmocka_unit_test(multipliers_match_perturbation_decay),
        cmocka_unit_test(table2_period_two),
        cmocka_unit_test(least_period_is_reported),
        cmocka_unit_test(crossing_criterion),
        cmocka_unit_test(continuation_locates_the_doubling),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
