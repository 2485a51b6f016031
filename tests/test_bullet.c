/* Tests of the Bullet engines (engines/bullet) against the reference core,
 * against the paper's law, and of the force bookkeeping. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "bullet/bullet_engine.h"
#include "walkbench/law.h"

static void bullet_forced_agrees_with_reference(void **state)
{
    (void)state;
    agrees_with_reference(&wb_engine_bullet_forced);
}

static void bullet_mb_forced_agrees_with_reference(void **state)
{
    (void)state;
    agrees_with_reference(&wb_engine_bullet_mb_forced);
}

/* One engine built by hand, both feet loaded (more contact samples). */
static void *make(const wb_engine_ops *e, const wb_desc *d, wb_roles *roles, double dt)
{
    const double q0[4] = {d->init.x0, d->init.y0, d->init.theta1, d->init.theta2};
    wb_roles_init(roles, d, q0);
    roles->role[1] = WB_STANCE;
    return create_engine(d, e, dt, NULL, 0);
}

/* Bullet adds forces up and clears them after the last substep; the
 * adapter steps one substep per call and clears and re-applies gravity in
 * the pre-tick callback.  So over every step the walker's momentum changes
 * by exactly (contact forces + weight) h: the hinge's impulses are internal
 * and cancel, the planar factors remove only Z.  For the rigid bodies this
 * holds to round-off.  A force counted twice, or kept from the step
 * before, would be off by a whole F h. */
static void bullet_forced_impulse_is_F_h(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_roles roles;
    const double h = 1e-4;
    void *ctx = make(&wb_engine_bullet_forced, &d, &roles, h);
    double worst = 0.0, Fmax = 0.0;
    for (int k = 0; k < 3000; ++k) {
        double P0[2], P1[2], W[2], F[2];
        wb_bullet_momentum(ctx, P0, W, F);
        wb_located ev;
        wb_error err = {{0}};
        assert_int_equal(wb_engine_bullet_forced.advance(ctx, &roles, 10.0, &ev, &err), WB_OK);
        wb_bullet_momentum(ctx, P1, W, F); /* F: the forces of this step */
        for (int j = 0; j < 2; ++j) {
            worst = fmax(worst, fabs((P1[j] - P0[j]) - (F[j] + W[j]) * h));
            Fmax = fmax(Fmax, fabs(F[j] + W[j]));
        }
    }
    wb_engine_bullet_forced.destroy(ctx);
    print_message("bullet-forced: worst |dP - (F + W) h| %.3g N s (largest (F + W) h %.3g)\n", worst, Fmax * h);
    /* round-off of momenta of order 1 kg m/s */
    assert_true(worst < 1e-12);
    assert_true(Fmax * h > 1e-3);
}

/* The multibody's momentum is a nonlinear function of its reduced
 * coordinates, so over a step it changes by (F + W) h only to first order
 * in h: the discrepancy must shrink in proportion to h, and stay far below
 * the F h that a doubled or missing force would add. */
static void bullet_mb_forced_impulse_is_F_h(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    double worst[2], Fh[2];
    const double hs[2] = {1e-4, 5e-5};
    for (int m = 0; m < 2; ++m) {
        wb_roles roles;
        void *ctx = make(&wb_engine_bullet_mb_forced, &d, &roles, hs[m]);
        worst[m] = 0.0;
        Fh[m] = 0.0;
        double t = 0, q[4], qd[4];
        while (t < 0.3) {
            double P0[2], P1[2], W[2], F[2];
            wb_bullet_momentum(ctx, P0, W, F);
            wb_located ev;
            wb_error err = {{0}};
            assert_int_equal(wb_engine_bullet_mb_forced.advance(ctx, &roles, 10.0, &ev, &err), WB_OK);
            wb_engine_bullet_mb_forced.state(ctx, &t, q, qd);
            wb_bullet_momentum(ctx, P1, W, F);
            for (int j = 0; j < 2; ++j) {
                worst[m] = fmax(worst[m], fabs((P1[j] - P0[j]) - (F[j] + W[j]) * hs[m]));
                Fh[m] = fmax(Fh[m], fabs(F[j] + W[j]) * hs[m]);
            }
        }
        wb_engine_bullet_mb_forced.destroy(ctx);
    }
    print_message("bullet-mb-forced: worst |dP - (F + W) h| %.3g at h = 1e-4, %.3g at 5e-5 (largest F h %.3g)\n",
                  worst[0], worst[1], Fh[0]);
    assert_true(worst[0] < 0.05 * Fh[0]);
    assert_true(worst[1] < 0.6 * worst[0]);
}

/* ---- native: walks, and the read-back force against the law -------------- */

typedef struct fidelity {
    const wb_desc *d;
    double sum_sq;
    int n;
} fidelity;

static void watch_fidelity(void *user, const wb_sample *s)
{
    fidelity *F = user;
    for (int i = 0; i < 2; ++i) {
        const double law = wb_law_normal(&F->d->contact, s->foot[i].delta, s->foot[i].delta_dot, NULL, NULL);
        if (s->role[i] != WB_STANCE || !(law > 1.0)) continue; /* the contact phases */
        F->sum_sq += (s->foot[i].N - law) * (s->foot[i].N - law) / (law * law);
        F->n++;
    }
}

static double native_rms(const wb_engine_ops *e, double dt)
{
    const char *sets[] = {"run.output_dt=0"};
    const wb_desc d = load_scenario("table1.ini", sets, 1);
    fidelity F = {&d, 0, 0};
    wb_result r = run_engine(&d, e, dt, 3.0, watch_fidelity, &F);
    assert_false(r.fell);
    wb_result_free(&r);
    assert_true(F.n > 200);
    return sqrt(F.sum_sq / F.n);
}

/* The native modes walk Table I and agree with the reference like the
 * forced ones.  Their read-back normal force, against the law at Bullet's
 * own penetration and rate at the step's start: Bullet's contact with
 * stiffness kp and damping kd is, like ODE's, a spring and damper solved
 * implicitly (ERP = h kp/(h kp + kd), CFM = 1/(h kp + kd)), so
 * N = kp (delta + h rate') + kd rate', and N / law - 1 ~ h rate / delta.
 * That is first order in h once a contact is established, but of order 1 at
 * its first sample, where delta itself is a fraction of h rate.  Those
 * samples dominate the RMS, so it falls like the square root of h: measured
 * 3.6 % at the default dt, 2.9 % at half, 2.0 % at a quarter; the test asks
 * for a decrease at each halving and at least 30 % over a factor four. */
static void bullet_native_walks_and_follows_the_law(void **state)
{
    (void)state;
    const wb_engine_ops *engines[] = {&wb_engine_bullet_native, &wb_engine_bullet_mb_native};
    for (int k = 0; k < 2; ++k) {
        agrees_with_reference(engines[k]);
        const double a = native_rms(engines[k], WB_BULLET_NATIVE_DT);
        const double b = native_rms(engines[k], WB_BULLET_NATIVE_DT / 2);
        const double c = native_rms(engines[k], WB_BULLET_NATIVE_DT / 4);
        print_message("%s law fidelity: RMS %.4f at dt %g, %.4f at dt/2, %.4f at dt/4\n", engines[k]->name,
                      a, WB_BULLET_NATIVE_DT, b, c);
        assert_true(a < 0.15);
        assert_true(b < a && c < b);
        assert_true(c < 0.7 * a);
    }
}

/* The solver's iterations are enough: doubling them from the default does
 * not move the settled gait (the iterative solver has converged), while
 * Bullet's own default of 10 still does at a visible digit. */
static double step_length_with(const wb_engine_ops *e, int iterations)
{
    wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_run_opts ro = wb_run_opts_default();
    ro.time = 10.0;
    wb_result r;
    wb_error err = {{0}};
    assert_int_equal(wb_desc_set_param(&d, e->name, "iterations", iterations, "test", &err), WB_OK);
    assert_int_equal(wb_run(&d, e, &ro, &r, &err), WB_OK);
    const double L = r.summary.step_length;
    wb_result_free(&r);
    return L;
}

static void bullet_native_iterations_converged(void **state)
{
    (void)state;
    const wb_engine_ops *engines[] = {&wb_engine_bullet_native, &wb_engine_bullet_mb_native};
    for (int k = 0; k < 2; ++k) {
        const double L20 = step_length_with(engines[k], WB_BULLET_SOLVER_ITERATIONS);
        const double L40 = step_length_with(engines[k], 2 * WB_BULLET_SOLVER_ITERATIONS);
        const double L10 = step_length_with(engines[k], 10);
        print_message("%s step length at 10, %d, %d iterations: %.9f %.9f %.9f\n", engines[k]->name,
                      WB_BULLET_SOLVER_ITERATIONS, 2 * WB_BULLET_SOLVER_ITERATIONS, L10, L20, L40);
        assert_true(rel_diff(L40, L20) < 1e-7);
    }
}

/* bullet-native-fixed and bullet-mb-native-fixed, Bullet's contact as a
 * stock user sets it: one stiffness and damping, set once.  Before the
 * first step forces() is that spring at the initial state -- the static
 * penetration's constants by default (wb_native_fixed_spring), kp and kd
 * when they are given -- and the walk is the documented failure of a fixed
 * linear spring (as ode-native-fixed's, docs/engines.md): it walks, the
 * impacts too soft (peak N below 70 % of the law's), the step off by more
 * than 1 %. */
static void bullet_native_fixed_is_one_spring(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    double kp0, kd0;
    wb_native_fixed_spring(&d, &kp0, &kd0);
    const wb_engine_ops *const es[] = {&wb_engine_bullet_native_fixed, &wb_engine_bullet_mb_native_fixed};
    const char *const given[] = {"kp", "5e4", "kd", "300"};
    for (int k = 0; k < 2; ++k) {
        const wb_engine_ops *e = es[k];
        assert_int_equal(e->mode, WB_MODE_NATIVE_FIXED);
        for (int set = 0; set < 2; ++set) {
            const double q0[4] = {d.init.x0, d.init.y0, d.init.theta1, d.init.theta2};
            wb_roles roles;
            wb_roles_init(&roles, &d, q0);
            void *c = create_engine(&d, e, 0, given, set ? 2 : 0);
            wb_foot_force ff[2];
            e->forces(c, &roles, ff);
            const double kp = set ? 5e4 : kp0, kd = set ? 300 : kd0;
            const double N = fmax(0.0, kp * ff[0].delta + kd * ff[0].delta_dot);
            assert_true(N > 1.0); /* Table I starts on leg 1, 0.63 mm deep */
            assert_near(ff[0].N, N, 1e-12 * N);
            e->destroy(c);
        }
        fixed_spring_documented_failure(e);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(bullet_forced_agrees_with_reference),
        cmocka_unit_test(bullet_mb_forced_agrees_with_reference),
        cmocka_unit_test(bullet_forced_impulse_is_F_h),
        cmocka_unit_test(bullet_mb_forced_impulse_is_F_h),
        cmocka_unit_test(bullet_native_walks_and_follows_the_law),
        cmocka_unit_test(bullet_native_iterations_converged),
        cmocka_unit_test(bullet_native_fixed_is_one_spring),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
