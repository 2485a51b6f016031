/* Tests of the run loop, the role machine and the gait analysis on the
 * reference core: Table I walks, its events are right and located, and
 * the integration has converged. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "walkbench/reference.h"
#include "walkbench/gait.h"
#include "walkbench/run.h"
#include "walkbench/walker.h"

/* Table I walks at least 30 steps without falling. */
static void table1_walks_30_steps(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_result r = run_engine(&d, &wb_engine_reference, 0, 20.0, NULL, NULL);
    assert_false(r.fell);
    assert_false(r.diverged);
    assert_true(r.strikes >= 30);
    for (int j = 0; j < r.gait.nsteps; ++j) {
        assert_true(r.gait.steps[j].length > 0.0);
        assert_true(r.gait.steps[j].period > 0.0);
    }
    wb_result_free(&r);
}

/* ---- events ---------------------------------------------------------------- */

typedef struct event_log {
    const wb_desc *d;
    int n, cap;
    wb_sample *s;
    int bad_force; /* samples where an unarmed swing leg carried force */
} event_log;

static void log_sample(void *user, const wb_sample *s)
{
    event_log *L = user;
    for (int i = 0; i < 2; ++i)
        if (s->role[i] == WB_SWING && !s->armed[i] && (s->foot[i].N != 0.0 || s->foot[i].f != 0.0))
            L->bad_force++;
    if (s->event == WB_EV_NONE) return;
    if (L->n == L->cap) {
        L->cap = L->cap ? 2 * L->cap : 256;
        L->s = realloc(L->s, (size_t)L->cap * sizeof *L->s);
        assert_non_null(L->s);
    }
    L->s[L->n++] = *s;
}

static void events_alternate_and_are_located(void **state)
{
    (void)state;
    const char *sets[] = {"run.output_dt=0"}; /* every integrator step is a sample */
    const wb_desc d = load_scenario("table1.ini", sets, 1);
    event_log L = {&d, 0, 0, NULL, 0};
    wb_result r = run_engine(&d, &wb_engine_reference, 0, 15.0, log_sample, &L);
    assert_false(r.fell);
    assert_true(r.strikes >= 20);
    /* A swing leg never carries a contact force before it is armed. */
    assert_int_equal(L.bad_force, 0);

    int last_leg = -1, strikes = 0, armed_since_liftoff[2] = {0, 0};
    double last_t = -1.0;
    for (int k = 0; k < L.n; ++k) {
        const wb_sample *s = &L.s[k];
        assert_true(s->t >= last_t); /* in time order */
        last_t = s->t;
        const int i = s->event_leg;
        const wb_pose p = wb_walker_pose(&d, s->q);
        const wb_foot ft = wb_walker_foot(&d, &p, i >= 0 ? i : 0, s->qd);
        /* Every event sits on its guard's zero, to the integrator's
         * tolerance: atol plus rtol times the scale of the coordinate. */
        const double tol = 10.0 * (ref_param("atol") + ref_param("rtol") * d.leg[0].l);
        switch (s->event) {
        case WB_EV_HEEL_STRIKE:
            assert_near(ft.delta, 0.0, tol);
            assert_true(ft.delta_dot > 0.0); /* entering */
            /* it was armed, and came out of the ground, since its lift-off */
            assert_int_equal(armed_since_liftoff[i], 2);
            /* legs alternate */
            assert_true(i != last_leg);
            last_leg = i;
            strikes++;
            armed_since_liftoff[i] = 0;
            break;
        case WB_EV_LIFTOFF:
            assert_near(ft.delta, 0.0, tol);
            assert_true(ft.delta_dot < 0.0);
            /* armed at once if it left the ground ahead of the other leg */
            armed_since_liftoff[i] = s->armed[i] ? 2 : 0;
            break;
        case WB_EV_ARM:
            assert_near(s->q[WB_TH1] - s->q[WB_TH2], 0.0, tol);
            armed_since_liftoff[i] = ft.delta <= 0.0 ? 2 : 1;
            break;
        case WB_EV_READY:
            assert_near(ft.delta, 0.0, tol);
            assert_int_equal(armed_since_liftoff[i], 1);
            armed_since_liftoff[i] = 2;
            break;
        default:
            fail_msg("unexpected event %d", s->event);
        }
    }
    assert_int_equal(strikes, r.strikes);
    free(L.s);
    wb_result_free(&r);
}

/* ---- convergence ------------------------------------------------------------ */

/* On the settled period-one gait, tightening both tolerances tenfold moves
 * the step length by less than 1e-6 m: the defaults have converged (a
 * convergence check, not a golden number; docs/convergence.md). */
static void tolerances_converged(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    char rt[64], at[64];
    snprintf(rt, sizeof rt, "engine.reference.rtol=%.17g", ref_param("rtol") / 10);
    snprintf(at, sizeof at, "engine.reference.atol=%.17g", ref_param("atol") / 10);
    const char *sets[] = {rt, at};
    const wb_desc tight = load_scenario("table1.ini", sets, 2);
    wb_result a = run_engine(&d, &wb_engine_reference, 0, 20.0, NULL, NULL);
    wb_result b = run_engine(&tight, &wb_engine_reference, 0, 20.0, NULL, NULL);
    assert_int_equal(a.summary.period, 1);
    assert_int_equal(b.summary.period, 1);
    assert_near(a.summary.step_length, b.summary.step_length, 1e-6);
    /* the period converges alike: 1e-6 m at 0.42 m/s is 2.4e-6 s */
    assert_near(a.summary.step_period, b.summary.step_period, 2.4e-6);
    wb_result_free(&a);
    wb_result_free(&b);
}

/* ---- gait analysis on synthetic steps -------------------------------------- */

static void classify_periods(void **state)
{
    (void)state;
    wb_step s[64];
    memset(s, 0, sizeof s);
    const double tol = 1e-4;
    for (int j = 0; j < 64; ++j) s[j] = (wb_step){.length = 0.2, .period = 0.45};
    assert_int_equal(wb_gait_classify(s, 64, tol), 1);
    for (int j = 0; j < 64; ++j) s[j].length = j % 2 ? 0.21 : 0.19;
    assert_int_equal(wb_gait_classify(s, 64, tol), 2);
    for (int j = 0; j < 64; ++j) s[j].length = 0.18 + 0.01 * (j % 4);
    assert_int_equal(wb_gait_classify(s, 64, tol), 4);
    for (int j = 0; j < 64; ++j) s[j].length = 0.2 + 0.01 * sin(1.7 * j);
    assert_int_equal(wb_gait_classify(s, 64, tol), 0);
    /* too few steps to tell: 2 n m + n with m = 3 */
    for (int j = 0; j < 64; ++j) s[j].length = 0.2;
    assert_int_equal(wb_gait_classify(s, 6, tol), 0);
    assert_int_equal(wb_gait_classify(s, 7, tol), 1);
    /* a difference just above the tolerance is not periodic */
    s[5].length = 0.2 * (1 + 2e-4);
    assert_int_equal(wb_gait_classify(s, 7, tol), 0);
}

/* Every period from 1 to 8: steps j whose length cycles through p distinct
 * values are period-p, with zero spread; a period-p sequence with enough
 * steps for p but not for 2p still classifies. */
static void classify_every_period(void **state)
{
    (void)state;
    enum { N = 64 };
    wb_step s[N];
    for (int p = 1; p <= WB_GAIT_MAX_PERIOD; ++p) {
        for (int j = 0; j < N; ++j)
            s[j] = (wb_step){.length = 0.2 + 0.003 * (j % p), .period = 0.45 + 0.002 * ((j * 7) % p)};
        assert_int_equal(wb_gait_classify(s, N, 1e-4), p);
        assert_near(wb_gait_spread(s, N, p), 0.0, 0.0);
        /* one period shorter is clearly not it */
        if (p > 1) assert_true(wb_gait_spread(s, N, p - 1) > 1e-3);
        /* the fewest steps that can show period p: 2 p m + p with m = 3 */
        assert_int_equal(wb_gait_classify(s, 7 * p, 1e-4), p);
        assert_true(isnan(wb_gait_spread(s, 7 * p - 1, p)));
    }
    /* nine distinct values: beyond the longest period tried */
    for (int j = 0; j < N; ++j) s[j] = (wb_step){.length = 0.2 + 0.003 * (j % 9), .period = 0.45};
    assert_int_equal(wb_gait_classify(s, N, 1e-4), 0);
}

/* A period-1 gait seen by a fixed-step engine: the heel strike, located by
 * interpolation between steps, carries an error that depends on where it
 * falls in the time grid.  With T/dt = 907 + 1/3 the phase repeats every
 * 3 steps: at 1e-4 the steps repeat every 3 (the old 1-2-4-8 test called
 * this aperiodic), at the bench's 1e-3 it is period-1.  With an irrational
 * T/dt it is aperiodic at 1e-4 (smallest spread ~ the alias) and period-1
 * at 1e-3. */
static void classify_aliased(void **state)
{
    (void)state;
    enum { N = 60 };
    const double eps = 1.5e-4, T = 0.4537, L = 0.1927;
    const double ratios[2] = {907.0 + 1.0 / 3.0, 907.0 + (sqrt(5.0) - 1.0) / 2.0};
    for (int r = 0; r < 2; ++r) {
        const double dt = T / ratios[r];
        wb_step s[N];
        double t_prev = 0.0, x_prev = 0.0;
        for (int k = 0; k <= N; ++k) {
            const double t = k * T, phase = t / dt - floor(t / dt);
            /* the located strike lags by up to eps T with the grid's phase */
            const double te = t + eps * T * phase, xe = k * L + eps * L * phase;
            if (k > 0) s[k - 1] = (wb_step){.length = xe - x_prev, .period = te - t_prev};
            t_prev = te;
            x_prev = xe;
        }
        const double spread1 = wb_gait_spread(s, N, 1);
        print_message("aliased (T/dt = %.4f): spread at period 1 %.2e, class at 1e-4: %d, at 1e-3: %d\n",
                      ratios[r], spread1, wb_gait_classify(s, N, 1e-4), wb_gait_classify(s, N, 1e-3));
        assert_true(spread1 > 1e-4 && spread1 < 1e-3);
        assert_int_equal(wb_gait_classify(s, N, 1e-4), r == 0 ? 3 : 0);
        assert_int_equal(wb_gait_classify(s, N, 1e-3), 1);
        if (r == 0) assert_true(wb_gait_spread(s, N, 3) < 1e-12);
    }
}

/* The friction's total variation per step: the sum of |f - f_prev| over
 * the samples of both feet, counted in the step the sample belongs to;
 * the summary reports the cycle's mean and the cycle spread. */
static void friction_total_variation(void **state)
{
    (void)state;
    wb_desc d = wb_desc_default();
    wb_gait g;
    wb_gait_init(&g, &d);
    const double N[2] = {10, 10}, vt[2] = {0, 0};
    double t = 0.1, x = 0.0;
    for (int k = 0; k < 12; ++k) {
        /* foot 1: 0 -> 3 -> -1 -> 0 (variation 8), foot 2: a chatter of
         * +-2 over four samples when k is odd (variation 2 + 4 + 4 + 2) */
        const double f1[4] = {3, -1, 0, 0}, f2[4] = {2, -2, 2, 0};
        for (int m = 0; m < 4; ++m) {
            const double f[2] = {f1[m], k % 2 ? f2[m] : 0.0};
            wb_gait_sample(&g, N, f, vt);
        }
        int oom;
        wb_gait_strike(&g, k % 2, t, x, x, 0.2, -0.2, &oom);
        t += 0.45;
        x += 0.2;
    }
    assert_near(g.steps[0].friction_tv, 8.0 + 12.0, 1e-12); /* strike 1 closes step 1 (k = 1) */
    assert_near(g.steps[1].friction_tv, 8.0, 1e-12);
    const wb_gait_summary s = wb_gait_summarize(&g, 1e-4);
    assert_int_equal(s.period, 1);
    assert_near(s.cycle_spread, 0.0, 1e-12);
    assert_int_equal(s.spread_period, 1);
    assert_near(s.friction_tv, g.steps[g.nsteps - 1].friction_tv, 1e-12);
    wb_gait_free(&g);
}

static void summary_over_last_cycle(void **state)
{
    (void)state;
    wb_desc d = wb_desc_default();
    wb_gait g;
    wb_gait_init(&g, &d);
    const double N[2] = {0, 0}, f[2] = {0, 0}, vt[2] = {0, 0};
    double t = 0.1, x = 0.0;
    for (int k = 0; k < 20; ++k) {
        const double L = k % 2 ? 0.21 : 0.19, T = k % 2 ? 0.46 : 0.44;
        const double Nk[2] = {k == 19 ? 150.0 : 100.0, 20.0};
        wb_gait_sample(&g, Nk, f, vt);
        (void)N;
        int oom;
        wb_gait_strike(&g, k % 2, t, x, x - 0.05, 0.2, -0.2, &oom);
        t += T;
        x += L;
    }
    wb_gait_summary s = wb_gait_summarize(&g, 1e-4);
    assert_int_equal(s.period, 2);
    assert_int_equal(s.cycle_steps, 2);
    /* the last two steps: one of each length */
    assert_near(s.step_length, 0.20, 1e-12);
    assert_near(s.step_period, 0.45, 1e-12);
    assert_near(s.speed, 0.40 / 0.90, 1e-12);
    assert_near(s.hip_speed, 0.40 / 0.90, 1e-12);
    /* step 19's peak was sampled before strike 19, so it is in the last step */
    assert_near(s.peak_normal, 150.0, 0.0);
    wb_gait_free(&g);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(classify_periods),
        cmocka_unit_test(classify_every_period),
        cmocka_unit_test(classify_aliased),
        cmocka_unit_test(friction_total_variation),
        cmocka_unit_test(summary_over_last_cycle),
        cmocka_unit_test(table1_walks_30_steps),
        cmocka_unit_test(events_alternate_and_are_located),
        cmocka_unit_test(tolerances_converged),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
