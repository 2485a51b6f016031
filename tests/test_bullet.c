/* Tests of the Bullet engines (engines/bullet) against the reference core,
 * against the paper's law, and of the force bookkeeping. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "bullet/bullet_engine.h"
#include "bullet/bullet_probe.h"
#include "walkbench/reference.h"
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

/* One engine built by hand, both feet loaded (more contact samples), with
 * n more parameter settings params[2i] = params[2i + 1]. */
static wb_engine make_with(const wb_engine_ops *e, const wb_desc *d, wb_roles *roles, double dt,
                           const char *const *params, int n)
{
    const double q0[4] = {d->init.x0, d->init.y0, d->init.theta1, d->init.theta2};
    wb_roles_init(roles, d, q0);
    roles->role[1] = WB_STANCE;
    return create_engine(d, e, dt, params, n);
}

static wb_engine make(const wb_engine_ops *e, const wb_desc *d, wb_roles *roles, double dt)
{
    return make_with(e, d, roles, dt, NULL, 0);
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
    wb_engine eng = make(&wb_engine_bullet_forced, &d, &roles, h);
    double worst = 0.0, Fmax = 0.0;
    for (int k = 0; k < 3000; ++k) {
        double P0[2], P1[2], W[2], F[2];
        wb_bullet_momentum(eng.content, P0, W, F);
        step_engine(&eng, &roles, 10.0, NULL);
        wb_bullet_momentum(eng.content, P1, W, F); /* F: the forces of this step */
        for (int j = 0; j < 2; ++j) {
            worst = fmax(worst, fabs((P1[j] - P0[j]) - (F[j] + W[j]) * h));
            Fmax = fmax(Fmax, fabs(F[j] + W[j]));
        }
    }
    wb_engine_destroy(&eng);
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
        wb_engine eng = make(&wb_engine_bullet_mb_forced, &d, &roles, hs[m]);
        worst[m] = 0.0;
        Fh[m] = 0.0;
        double t = 0, q[4], qd[4];
        while (t < 0.3) {
            double P0[2], P1[2], W[2], F[2];
            wb_bullet_momentum(eng.content, P0, W, F);
            step_engine(&eng, &roles, 10.0, NULL);
            engine_state(&eng, &t, q, qd);
            wb_bullet_momentum(eng.content, P1, W, F);
            for (int j = 0; j < 2; ++j) {
                worst[m] = fmax(worst[m], fabs((P1[j] - P0[j]) - (F[j] + W[j]) * hs[m]));
                Fh[m] = fmax(Fh[m], fabs(F[j] + W[j]) * hs[m]);
            }
        }
        wb_engine_destroy(&eng);
    }
    print_message("bullet-mb-forced: worst |dP - (F + W) h| %.3g at h = 1e-4, %.3g at 5e-5 (largest F h %.3g)\n",
                  worst[0], worst[1], Fh[0]);
    assert_true(worst[0] < 0.05 * Fh[0]);
    assert_true(worst[1] < 0.6 * worst[0]);
}

/* ---- native: walks, and the read-back force against the law -------------- */

static double native_rms(const wb_engine_ops *e, double dt)
{
    const char *sets[] = {"run.output_dt=0"};
    const wb_desc d = load_scenario("table1.ini", sets, 1);
    wb_fidelity F = {.law = &d.contact};
    wb_result r = run_engine(&d, e, dt, 3.0, wb_fidelity_sample, &F);
    assert_false(r.fell);
    wb_result_free(&r);
    assert_true(F.n > 200);
    return wb_fidelity_rms(&F);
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

/* ---- implicit: the rows carry the linearized law ---------------------------- */

static double param_default(const wb_engine_ops *e, const char *name)
{
    const int k = wb_param_index(e, name);
    assert_true(k >= 0);
    return e->params[k].def;
}

/* The friction slope the implicit modes linearize with (the derivation at
 * the top of engines/bullet/bullet_implicit.cpp): the tangent dmu/dv where
 * it is at least half as steep as the secant mu(v)/v, else the secant. */
static double friction_slope(const wb_contact *c, double v, double *mu)
{
    double dmu;
    *mu = wb_law_friction_coef(c, v, &dmu);
    if (v == 0.0) return dmu;
    const double sec = *mu / v;
    return dmu <= 0.5 * sec ? dmu : sec;
}

/* Step an implicit engine by hand (one pass per step), both feet loaded, over 1.5 s of Table I
 * (two heel strikes' worth of contact: onset, rolling, slip, lift-off): at
 * every step the read-back force of each foot with rows equals the law
 * linearized at the step's start,
 *   N = N0 + theta [Kt h rate' + Ct (rate' - rate)]       (0 where that is < 0),
 *   f = mu(vt) Nf + F' (vt' - vt), Nf = N0 + theta Kt h rate, F' = slope Nf,
 *       clipped to mu_s N,
 * with every number of the law from law.h, the step's start state from the
 * engine's forces() before the step, and rate', vt' the rows' velocities at
 * the solution (wb_bullet_rows).  This holds only where Bullet's solver
 * encodes the rows as derived (the rigid bodies' friction CFM scaled by the
 * row's diagonal, recomputed here from Bullet's lines) and its Gauss-Seidel
 * iteration has converged: measured N to 4e-14 and f to 4e-11 relative (of
 * max(|f|, 1 N)). */
static void bullet_implicit_row_algebra(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    const wb_contact *c = &d.contact;
    const wb_engine_ops *engines[] = {&wb_engine_bullet_implicit, &wb_engine_bullet_mb_implicit};
    const double dts[] = {1e-4, 5e-4};
    for (int e = 0; e < 2; ++e)
        for (int k = 0; k < 2; ++k) {
            const double h = dts[k], theta = param_default(engines[e], "theta");
            wb_roles roles;
            const char *one_pass[] = {"passes", "1"};
            wb_engine eng = make_with(engines[e], &d, &roles, h, one_pass, 1);
            double worstN = 0, worstf = 0, worst_state = 0;
            int rows = 0, clipped = 0, separating = 0;
            for (int n = 0; n * h < 1.5; ++n) {
                wb_foot_force F0[2], F1[2];
                engine_forces(&eng, &roles, F0);
                step_engine(&eng, &roles, 10.0, NULL);
                engine_forces(&eng, &roles, F1);
                wb_bullet_row R[2];
                wb_bullet_rows(eng.content, R);
                for (int i = 0; i < 2; ++i) {
                    if (!R[i].on) continue;
                    rows++;
                    /* the rows were built on the state forces() reported */
                    worst_state = fmax(worst_state, fabs(R[i].delta - F0[i].delta) / R[i].delta);
                    worst_state = fmax(worst_state, fabs(R[i].rate - F0[i].delta_dot));
                    worst_state = fmax(worst_state, fabs(R[i].vt - F0[i].vt));
                    double Kt, Ct, mu;
                    const double N0 = wb_law_normal(c, R[i].delta, R[i].rate, &Kt, &Ct);
                    double N = N0 + theta * (Kt * h * R[i].rate1 + Ct * (R[i].rate1 - R[i].rate));
                    if (N < 0) {
                        N = 0;
                        separating++;
                    }
                    worstN = fmax(worstN, fabs(F1[i].N - N) / fmax(N, 1.0));
                    const double Nf = fmax(0.0, N0 + theta * Kt * h * R[i].rate);
                    const double slope = friction_slope(c, R[i].vt, &mu) * Nf;
                    double f = mu * Nf + slope * (R[i].vt1 - R[i].vt);
                    if (fabs(f) > c->mus * F1[i].N) {
                        f = copysign(c->mus * F1[i].N, f);
                        clipped++;
                    }
                    worstf = fmax(worstf, fabs(F1[i].f - f) / fmax(fabs(f), 1.0));
                }
            }
            wb_engine_destroy(&eng);
            print_message("%s at dt %g: %d rows (%d at the friction bound, %d separating); "
                          "read-back against the linearized law: N %.3g, f %.3g relative; state %.3g\n",
                          engines[e]->name, h, rows, clipped, separating, worstN, worstf, worst_state);
            assert_true(rows > 1000);
            assert_true(worst_state < 1e-12);
            assert_true(worstN < 1e-9);
            assert_true(worstf < 1e-9);
        }
}

/* The iterated variant: with theta = 1 and passes until the forces stop
 * changing, each step's read-back force is the law at the end of the step
 * (N = N(delta, rate), f = mu(vt) N at the state forces() reports after the
 * step).  Stepping Table I by hand, both feet loaded: the passes converge
 * (quadratically: 7e-2, 4e-4, 1e-9 in a stance) everywhere but in the first
 * steps of an impact, where 20 passes leave the fraction printed. */
static void bullet_implicit_passes_reach_the_law(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    const wb_contact *c = &d.contact;
    const wb_engine_ops *engines[] = {&wb_engine_bullet_implicit, &wb_engine_bullet_mb_implicit};
    const char *converged[] = {"theta", "1", "passes", "20", "pass_tol", "1e-11"};
    for (int e = 0; e < 2; ++e) {
        const double h = wb_engine_default_dt(engines[e]);
        wb_roles roles;
        wb_engine eng = make_with(engines[e], &d, &roles, h, converged, 3);
        int rows = 0, at_law = 0;
        double worst_at_law = 0;
        for (int n = 0; n * h < 1.5; ++n) {
            step_engine(&eng, &roles, 10.0, NULL);
            wb_foot_force F[2];
            engine_forces(&eng, &roles, F);
            wb_bullet_row R[2];
            wb_bullet_rows(eng.content, R);
            for (int i = 0; i < 2; ++i) {
                if (!R[i].on) continue;
                rows++;
                const double N = wb_law_normal(c, F[i].delta, F[i].delta_dot, NULL, NULL);
                const double f = wb_law_friction_coef(c, F[i].vt, NULL) * F[i].N;
                const double dev = fmax(fabs(F[i].N - N), fabs(F[i].f - f)) / fmax(N, 1.0);
                if (dev < 1e-9) {
                    at_law++;
                    worst_at_law = fmax(worst_at_law, dev);
                }
            }
        }
        wb_stat st[8];
        const int ns = wb_engine_stats(&eng, st, 8);
        double spw = 0;
        for (int k = 0; k < ns; ++k)
            if (!strcmp(st[k].name, "solves_per_step")) spw = st[k].value;
        wb_engine_destroy(&eng);
        print_message("%s at dt %g, theta 1, passes to 1e-11: %d of %d rows at the end-of-step law "
                      "to 1e-9 (worst of those %.2g), %.2f solves per step\n",
                      engines[e]->name, h, at_law, rows, worst_at_law, spw);
        assert_true(rows > 1000);
        assert_true(at_law > 0.9 * rows);
        assert_true(spw > 2);
    }
}

/* Over every sample of 20 s on both tables at the default dt, and of 5 s at 1e-4:
 * |f| <= mu_s N.  Bullet bounds a friction row by the friction coefficient
 * times the normal row's impulse of the same Gauss-Seidel sweep, and the
 * normal row is swept before the friction rows, so the bound holds for the
 * solved N itself (ODE's, bounded by the step's start N, overshoots at
 * lift-off).  Measured: no sample exceeds it at all; the sample before
 * each lift-off is at the bound.  Against the law's N at the state the
 * sample reports (the step's end), a foot that unloads carries more: the
 * rows carry (1 - theta) N0 + theta N(end), so |f| passes mu_s N_law(end)
 * by up to the amount printed (measured, not asserted). */
typedef struct bound_watch {
    const wb_contact *c;
    double mus, worst_excess, worst_ratio, liftoff_ratio, last_ratio[2];
    double worst_over_law; /* |f| - mu_s N(law at the sample's state) */
    int n, liftoffs, over_law;
} bound_watch;

static void watch_bound(void *user, const wb_sample *s)
{
    bound_watch *w = user;
    for (int i = 0; i < 2; ++i) {
        const double N = s->foot[i].N, f = fabs(s->foot[i].f);
        if (s->event == WB_EV_LIFTOFF && s->event_leg == i) {
            w->liftoff_ratio = fmax(w->liftoff_ratio, w->last_ratio[i]);
            w->liftoffs++;
        }
        if (N <= 0 && f == 0) continue;
        w->n++;
        w->worst_excess = fmax(w->worst_excess, f - w->mus * N);
        w->last_ratio[i] = N > 0 ? f / (w->mus * N) : INFINITY;
        w->worst_ratio = fmax(w->worst_ratio, w->last_ratio[i]);
        const double over = f - w->mus * wb_law_normal(w->c, s->foot[i].delta, s->foot[i].delta_dot, NULL, NULL);
        w->worst_over_law = fmax(w->worst_over_law, over);
        w->over_law += over > 1e-9;
    }
}

static void bullet_implicit_friction_bound(void **state)
{
    (void)state;
    const char *tables[] = {"table1.ini", "table2.ini"};
    const wb_engine_ops *engines[] = {&wb_engine_bullet_implicit, &wb_engine_bullet_mb_implicit};
    const char *sets[] = {"run.output_dt=0"};
    for (int t = 0; t < 2; ++t) {
        const wb_desc d = load_scenario(tables[t], sets, 1);
        for (int e = 0; e < 2; ++e)
            for (int k = 0; k < 2; ++k) {
                const double dt = k ? 1e-4 : 0;
                bound_watch w = {.c = &d.contact, .mus = d.contact.mus};
                wb_result r = run_engine(&d, engines[e], dt, k ? 5.0 : 20.0, watch_bound, &w);
                assert_false(r.fell);
                wb_result_free(&r);
                print_message("%s %s dt %g: %d contact samples, largest |f| - mu_s N %.3g N, "
                              "|f| / (mu_s N) at most %.6f, %.6f before a lift-off (%d); against the law's N "
                              "at the step's end, |f| - mu_s N_law up to %.3g N at %d samples\n",
                              tables[t], engines[e]->name, dt ? dt : wb_engine_default_dt(engines[e]), w.n,
                              w.worst_excess, w.worst_ratio, w.liftoff_ratio, w.liftoffs, w.worst_over_law,
                              w.over_law);
                assert_true(w.n > 1000);
                assert_true(w.liftoffs >= 10);
                assert_true(w.worst_excess <= 1e-12 * 500); /* round-off of N ~ 500 N */
            }
    }
}

/* No chatter: over the last complete step of 10 s on Table I at the default
 * dt, the friction's total variation (both feet, sample to sample) is within
 * 1.5 times the reference core's and its peak within 5 % -- bullet-forced's
 * chatters through every stance (measured below, for comparison). */
typedef struct tv_watch {
    double t_prev_strike, t_last_strike;
    double *t, *f0, *f1;
    int n, cap;
} tv_watch;

static void watch_tv(void *user, const wb_sample *s)
{
    tv_watch *w = user;
    if (s->event == WB_EV_HEEL_STRIKE) {
        w->t_prev_strike = w->t_last_strike;
        w->t_last_strike = s->t;
    }
    if (w->n == w->cap) {
        w->cap = w->cap ? 2 * w->cap : 4096;
        w->t = realloc(w->t, (size_t)w->cap * sizeof *w->t);
        w->f0 = realloc(w->f0, (size_t)w->cap * sizeof *w->f0);
        w->f1 = realloc(w->f1, (size_t)w->cap * sizeof *w->f1);
        assert_non_null(w->t);
        assert_non_null(w->f0);
        assert_non_null(w->f1);
    }
    w->t[w->n] = s->t;
    w->f0[w->n] = s->foot[0].f;
    w->f1[w->n++] = s->foot[1].f;
}

/* Total variation of the friction over the last complete step, and its peak. */
static double friction_tv(const wb_engine_ops *e, double *peak)
{
    const char *sets[] = {"run.output_dt=0"};
    const wb_desc d = load_scenario("table1.ini", sets, 1);
    tv_watch w = {0};
    wb_result r = run_engine(&d, e, 0, 10.0, watch_tv, &w);
    assert_false(r.fell);
    wb_result_free(&r);
    double tv = 0;
    *peak = 0;
    for (int k = 1; k < w.n; ++k) {
        if (w.t[k - 1] < w.t_prev_strike || w.t[k] > w.t_last_strike) continue;
        tv += fabs(w.f0[k] - w.f0[k - 1]) + fabs(w.f1[k] - w.f1[k - 1]);
        *peak = fmax(*peak, fmax(fabs(w.f0[k]), fabs(w.f1[k])));
    }
    free(w.t);
    free(w.f0);
    free(w.f1);
    return tv;
}

static void bullet_implicit_friction_is_smooth(void **state)
{
    (void)state;
    double ref_peak, peak;
    const double ref = friction_tv(&wb_engine_reference, &ref_peak);
    const double forced = friction_tv(&wb_engine_bullet_forced, &peak);
    print_message("friction over a step: reference TV %.2f N (peak %.2f N), bullet-forced TV %.1f N (peak %.1f N)\n",
                  ref, ref_peak, forced, peak);
    const wb_engine_ops *engines[] = {&wb_engine_bullet_implicit, &wb_engine_bullet_mb_implicit};
    for (int e = 0; e < 2; ++e) {
        const double tv = friction_tv(engines[e], &peak);
        print_message("%s at dt %g: TV %.2f N (%.3f of the reference's), peak %.2f N (%+.2f %%)\n",
                      engines[e]->name, wb_engine_default_dt(engines[e]), tv, tv / ref, peak,
                      100 * (peak / ref_peak - 1));
        assert_true(tv < 1.5 * ref);
        assert_true(fabs(peak / ref_peak - 1) < 0.05);
    }
}

static void bullet_implicit_agrees_with_reference(void **state)
{
    (void)state;
    agrees_with_reference(&wb_engine_bullet_implicit);
    agrees_with_reference(&wb_engine_bullet_mb_implicit);
}

/* Planarity, exactly: each foot's one friction row runs along X (no second
 * row out of the plane, which Bullet adds only with
 * SOLVER_USE_2_FRICTION_DIRECTIONS), so over 10 s of Table I the legs' |z|
 * and out-of-plane tilt stay exactly 0 -- not just below the conformance
 * suite's 1e-9. */
static void bullet_implicit_planar_exactly(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    const wb_engine_ops *engines[] = {&wb_engine_bullet_implicit, &wb_engine_bullet_mb_implicit};
    for (int e = 0; e < 2; ++e) {
        wb_roles roles;
        wb_engine eng = make(engines[e], &d, &roles, 0);
        double worst = 0.0, t = 0.0, q[4], qd[4];
        int rows = 0;
        while (t < 10.0) {
            step_engine(&eng, &roles, 10.0, NULL);
            engine_state(&eng, &t, q, qd);
            worst = fmax(worst, wb_engine_planarity(&eng));
            wb_bullet_row R[2];
            wb_bullet_rows(eng.content, R);
            rows += R[0].on + R[1].on;
        }
        wb_engine_destroy(&eng);
        print_message("%s: out-of-plane %.3g over 10 s (%d contact rows)\n", engines[e]->name, worst, rows);
        assert_true(rows > 10000);
        assert_true(worst == 0.0);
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
            wb_engine eng = create_engine(&d, e, 0, given, set ? 2 : 0);
            wb_foot_force ff[2];
            engine_forces(&eng, &roles, ff);
            const double kp = set ? 5e4 : kp0, kd = set ? 300 : kd0;
            const double N = fmax(0.0, kp * ff[0].delta + kd * ff[0].delta_dot);
            assert_true(N > 1.0); /* Table I starts on leg 1, 0.63 mm deep */
            assert_near(ff[0].N, N, 1e-12 * N);
            wb_engine_destroy(&eng);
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
        cmocka_unit_test(bullet_implicit_agrees_with_reference),
        cmocka_unit_test(bullet_implicit_row_algebra),
        cmocka_unit_test(bullet_implicit_passes_reach_the_law),
        cmocka_unit_test(bullet_implicit_friction_bound),
        cmocka_unit_test(bullet_implicit_friction_is_smooth),
        cmocka_unit_test(bullet_implicit_planar_exactly),
        cmocka_unit_test(bullet_native_fixed_is_one_spring),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
