/* Tests of the ODE engines (engines/ode) against the reference core and
 * against the paper's law. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "ode/ode_engine.h"
#include "ode/ode_probe.h"
#include "walkbench/reference.h"
#include "walkbench/law.h"
#include "walkbench/run.h"
#include "walkbench/walker.h"


/* ODE's collision and point velocity equal docs/model.md §3's analytic
 * penetration, contact point and slip velocity, at states along a walk. */
static void ode_geometry_is_the_model(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_roles roles;
    const double q0[4] = {d.init.x0, d.init.y0, d.init.theta1, d.init.theta2};
    wb_roles_init(&roles, &d, q0);
    wb_engine eng = create_engine(&d, &wb_engine_ode_forced, 1e-4, NULL, 0);
    int checked = 0;
    for (int k = 0; k < 3000; ++k) {
        step_engine(&eng, &roles, 10.0, NULL);
        for (int i = 0; i < 2; ++i) {
            wb_ode_probe p;
            wb_ode_probe_foot(eng.content, i, &p);
            if (!p.in_contact) continue;
            /* the leg's own coordinates, from its body */
            double q[4] = {p.hip[0], p.hip[1], 0, 0}, qd[4] = {p.hip_vel[0], p.hip_vel[1], 0, 0};
            q[2 + i] = p.theta;
            qd[2 + i] = p.omega;
            const wb_pose pose = wb_walker_pose(&d, q);
            const wb_foot ft = wb_walker_foot(&d, &pose, i, qd);
            assert_near(p.depth, ft.delta, 1e-12);
            assert_near(p.point[0], ft.x, 1e-12);
            assert_near(p.point[1], ft.y, 1e-12);
            assert_near(p.normal[1], 1.0, 1e-15);
            assert_near(p.point_vel[0], ft.vt, 1e-12);
            assert_near(-p.point_vel[1], ft.delta_dot, 1e-12);
            checked++;
        }
    }
    assert_true(checked > 2000);
    wb_engine_destroy(&eng);
}

static void ode_forced_agrees_with_reference(void **state)
{
    (void)state;
    agrees_with_reference(&wb_engine_ode_forced);
}

/* ---- ode-native: walks, and its read-back force is the law's -------------- */

/* Steps ode-native by hand with both feet loaded for 1 s at dt, comparing
 * each read-back normal force with (a) the backward-Euler spring-damper
 * that ODE's ERP/CFM encode, worst relative error, and (b) the paper's law
 * at the step's start, RMS relative difference. */
static void native_fidelity(const wb_desc *d, double dt, double *worst_implicit, double *rms)
{
    wb_roles roles;
    const double q0[4] = {d->init.x0, d->init.y0, d->init.theta1, d->init.theta2};
    wb_roles_init(&roles, d, q0);
    roles.role[1] = WB_STANCE; /* both feet loaded: more contact samples */
    wb_engine eng = create_engine(d, &wb_engine_ode_native, dt, NULL, 0);
    int n = 0;
    double sum_sq = 0.0, t = 0.0;
    *worst_implicit = 0.0;
    while (t < 1.0) {
        wb_foot_force F[2];
        t = step_forces(&eng, &roles, F);
        for (int i = 0; i < 2; ++i) {
            if (!(F[i].N > 1.0)) continue;
            wb_ode_probe p;
            wb_ode_probe_foot(eng.content, i, &p);
            const double dn = F[i].delta;
            const double implicit = d->contact.k * sqrt(dn) * (dn + dt * p.rate_after) +
                                    d->contact.c * dn * sqrt(dn) * p.rate_after;
            *worst_implicit = fmax(*worst_implicit, fabs(F[i].N - implicit) / F[i].N);
            const double law = wb_law_normal(&d->contact, dn, F[i].delta_dot, NULL, NULL);
            if (law > 1.0) {
                sum_sq += (F[i].N - law) * (F[i].N - law) / (law * law);
                n++;
            }
        }
    }
    wb_engine_destroy(&eng);
    assert_true(n > 500);
    *rms = sqrt(sum_sq / n);
}

static void ode_native_walks_and_follows_the_law(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    agrees_with_reference(&wb_engine_ode_native);

    /* ODE's soft contact row, J v' = (ERP/h) delta - CFM lambda, with
     * ERP = h kp/(h kp + kd) and CFM = 1/(h kp + kd), gives
     * lambda = kp (delta_n + h rate') + kd rate': a spring and damper
     * integrated by backward Euler, rate' the penetration rate at the end of
     * the step (through the step's own Jacobian).  With kp = k delta_n^1/2
     * and kd = c delta_n^3/2 the read-back force must equal that to the
     * solver's round-off. */
    double worst[2], rms[2];
    const double dts[2] = {WB_ODE_NATIVE_DT, WB_ODE_NATIVE_DT / 2};
    for (int k = 0; k < 2; ++k) native_fidelity(&d, dts[k], &worst[k], &rms[k]);
    print_message("ode-native: implicit identity worst %.2e; RMS against the law at the step's start "
                  "%.4f at dt %g, %.4f at dt %g\n", worst[0], rms[0], dts[0], rms[1], dts[1]);
    assert_true(worst[0] < 1e-9 && worst[1] < 1e-9);
    /* Against the law at the step's start — the paper's explicit rate — the
     * difference is kp h rate' + kd (rate' - rate_n), first order in h:
     * 7.8 % RMS measured at the default dt; halving dt must shrink it. */
    assert_true(rms[0] < 0.15);
    assert_true(rms[1] < 0.7 * rms[0]);
}

/* ode-native-fixed, as users usually set ODE's contact: one spring and
 * damper from the static penetration.  Documented behaviour: it walks, but a
 * linear spring stiff enough to carry the walker's weight at delta0 is far
 * softer than Hertz at impact depth (k delta^3/2 grows faster than kp0
 * delta), so impacts go deeper and softer and the peak normal force falls
 * well below the law's. */
static void ode_native_fixed_documented_failure(void **state)
{
    (void)state;
    fixed_spring_documented_failure(&wb_engine_ode_native_fixed);
}

/* ---- ode-implicit: the law in the rows --------------------------------------- */

/* The friction row's slope as docs/engines.md states it: the tangent
 * mu'(v) Nf while it is at least half as steep as the secant mu(v)/v Nf,
 * the secant elsewhere (near |v| = vs, on the Stribeck branch, past vd). */
static double row_slope(const wb_contact *c, double v, double Nf)
{
    double dmu;
    const double mu = wb_law_friction_coef(c, v, &dmu);
    if (v == 0.0) return dmu * Nf;
    return (dmu < 0.0 && dmu <= 0.5 * mu / v) ? dmu * Nf : mu / v * Nf;
}

typedef struct algebra {
    int rows, at_bound, unloaded;
    double worst_N, worst_f; /* relative to the row's force */
} algebra;

/* Steps ode-implicit (one solve per step) by hand for T seconds with both
 * feet loaded, and holds every read-back force (dJointFeedback) to the
 * linearized law at the step's state, computed here from the core's law
 * and ODE's own collision before the step and its velocities after it:
 *   N = N0 + theta [Kt h r' + Ct (r' - r)],
 *   f = f0 + F' (v' - v),  f0 = mu(v) Nf,  F' = row_slope(v, Nf),
 *   Nf = N0 + theta Kt h r,
 * r', v' the end velocities at the step-start contact point (the step's
 * Jacobian).  Where |f| would pass mus N the force sits on that bound
 * (ODE's Approx1); where the normal formula is negative N is 0. */
static algebra implicit_algebra(const wb_desc *d, double dt, const char *theta, double T)
{
    const wb_engine_ops *e = &wb_engine_ode_implicit;
    /* one pass: the rows linearize at the step's start (passes > 1
     * re-linearize at the end-of-step state: ode_implicit_passes_reach_the_law) */
    const char *prm[] = {"theta", theta, "passes", "1"};
    wb_engine eng = create_engine(d, e, dt, prm, 2);
    const double th = atof(theta);
    wb_roles roles;
    const double q0[4] = {d->init.x0, d->init.y0, d->init.theta1, d->init.theta2};
    wb_roles_init(&roles, d, q0);
    roles.role[0] = roles.role[1] = WB_STANCE;
    algebra a = {0};
    double t = 0.0;
    while (t < T) {
        wb_ode_probe p0[2];
        for (int i = 0; i < 2; ++i) wb_ode_probe_foot(eng.content, i, &p0[i]);
        wb_foot_force F[2];
        t = step_forces(&eng, &roles, F);
        for (int i = 0; i < 2; ++i) {
            const wb_ode_probe *p = &p0[i];
            double Kt, Ct;
            const double r = -p->point_vel[1], v = p->point_vel[0];
            const double N0 = p->in_contact ? wb_law_normal(&d->contact, p->depth, r, &Kt, &Ct) : 0.0;
            if (!(N0 > 0.0)) {
                assert_true(F[i].N == 0.0 && F[i].f == 0.0 && F[i].contacts == 0);
                continue;
            }
            wb_ode_probe p1;
            wb_ode_probe_foot(eng.content, i, &p1);
            const double arm[2] = {p->point[0] - p->com[0], p->point[1] - p->com[1]};
            const double v1 = p1.com_vel[0] - p1.omega * arm[1], r1 = -(p1.com_vel[1] + p1.omega * arm[0]);
            assert_near(p1.rate_after, r1, 1e-15);
            const double Nlin = N0 + th * (Kt * dt * r1 + Ct * (r1 - r));
            if (F[i].N == 0.0) { /* the clamp: the formula says pull */
                assert_true(Nlin <= 1e-9 * N0);
                a.unloaded++;
                continue;
            }
            a.rows++;
            a.worst_N = fmax(a.worst_N, fabs(F[i].N - Nlin) / F[i].N);
            const double Nf = fmax(0.0, N0 + th * Kt * dt * r);
            const double flin = wb_law_friction_coef(&d->contact, v, NULL) * Nf + row_slope(&d->contact, v, Nf) * (v1 - v);
            /* Coulomb at the solved N: the row's force clamped to +-mus N;
             * the error relative to the contact force N */
            const double bound = d->contact.mus * F[i].N;
            if (fabs(flin) > bound) a.at_bound++;
            a.worst_f = fmax(a.worst_f, fabs(F[i].f - fmin(fmax(flin, -bound), bound)) / F[i].N);
        }
    }
    wb_engine_destroy(&eng);
    return a;
}

static void ode_implicit_row_algebra(void **state)
{
    (void)state;
    const char *scen[2] = {"table1.ini", "table2.ini"};
    const char *thetas[2] = {"0.5", "1"};
    const double dts[2] = {1e-4, 5e-4};
    for (int s = 0; s < 2; ++s)
        for (int k = 0; k < 2; ++k)
            for (int m = 0; m < 2; ++m) {
                const wb_desc d = load_scenario(scen[s], NULL, 0);
                const algebra a = implicit_algebra(&d, dts[m], thetas[k], 1.0);
                print_message("%s theta %s dt %g: %d rows, worst relative N %.1e, f %.1e; %d at mus N, "
                              "%d unloaded by the clamp\n",
                              scen[s], thetas[k], dts[m], a.rows, a.worst_N, a.worst_f, a.at_bound, a.unloaded);
                assert_true(a.rows > 1000);
                assert_true(a.worst_N < 1e-9);
                assert_true(a.worst_f < 1e-9);
            }
}

/* Every sample of a walk: |f| <= mus N, N the force the rows carried (the
 * LCP bounds the friction by the step's own normal force), to round-off.
 * At lift-off the last step's rows still carry a little force while the
 * law at the step's end, out of the ground, is 0: that overshoot is
 * measured and bounded here (docs/engines.md states it). */
typedef struct bound_obs {
    const wb_desc *d;
    double worst_ratio;      /* max |f| / (mus N) */
    double over_law, over_law_N, over_law_law; /* max |f| - mus N_law(end state), N and N_law there */
    int over_law_sample, over_law_samples; /* its sample, and how many exceed by > 1e-9 */
    double liftoff_f, liftoff_N; /* largest |f|, N carried into a lift-off */
    int samples, liftoffs;
    wb_foot_force last[2];
    wb_role last_role[2];
} bound_obs;

static void watch_bound(void *user, const wb_sample *s)
{
    bound_obs *o = user;
    for (int i = 0; i < 2; ++i) {
        const wb_foot_force *F = &s->foot[i];
        if (F->N > 0) {
            o->worst_ratio = fmax(o->worst_ratio, fabs(F->f) / (o->d->contact.mus * F->N));
            o->samples++;
            /* against the law's own bound at the engine's end-of-step state */
            const double law = wb_law_normal(&o->d->contact, F->delta, F->delta_dot, NULL, NULL);
            const double over = fabs(F->f) - o->d->contact.mus * law;
            if (over > 1e-9) o->over_law_samples++;
            if (over > o->over_law) {
                o->over_law = over;
                o->over_law_N = F->N;
                o->over_law_law = law;
            }
        } else {
            assert_true(F->f == 0.0);
        }
        if (o->last_role[i] == WB_STANCE && s->role[i] == WB_SWING) { /* lift-off */
            o->liftoffs++;
            o->liftoff_f = fmax(o->liftoff_f, fabs(F->f));
            o->liftoff_N = fmax(o->liftoff_N, F->N);
        }
        o->last[i] = *F;
        o->last_role[i] = s->role[i];
    }
}

static void ode_implicit_friction_bound(void **state)
{
    (void)state;
    const char *scen[2] = {"table1.ini", "table2.ini"};
    const char *out0[] = {"run.output_dt=0"};
    for (int s = 0; s < 2; ++s) {
        const wb_desc d = load_scenario(scen[s], out0, 1);
        bound_obs o = {.d = &d};
        wb_result r = run_engine(&d, &wb_engine_ode_implicit, 0, 10.0, watch_bound, &o);
        print_message("%s: |f|/(mus N) at most 1 + %.2g over %d samples; |f| - mus N_law(end) > 0 at %d, "
                      "at most %.3g N (carried N %.3g N, the law's %.3g N); at %d lift-offs at most "
                      "|f| = %.3g N, N = %.3g N\n",
                      scen[s], o.worst_ratio - 1.0, o.samples, o.over_law_samples, o.over_law, o.over_law_N,
                      o.over_law_law, o.liftoffs, o.liftoff_f, o.liftoff_N);
        assert_false(r.fell);
        assert_true(o.samples > 10000 && o.liftoffs > 10);
        assert_true(o.worst_ratio <= 1.0 + 1e-9);
        /* the damping's clamp unloads a foot before it leaves the ground:
         * nothing is carried into a lift-off */
        assert_true(o.liftoff_N < 0.05 && o.liftoff_f < 0.02);
        /* against the law at the step's end the friction overshoots while
         * a foot unloads: the rows carry (1 - theta) N0 + theta N(end),
         * above the end's law by half the step's fall (measured 0.66 N on
         * Table I, 1.2 N on Table II, at 5e-4) */
        assert_true(o.over_law < 2.0 && o.over_law_law < o.over_law_N);
        wb_result_free(&r);
    }
}

/* passes > 1 with theta = 1: Newton on the step until the rows carry the
 * law at the step's end, N = N(delta, rate) and f = mu(vt) N at the state
 * forces() reports (ODE's collision and point velocity after the step). */
static void ode_implicit_passes_reach_the_law(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    const wb_engine_ops *e = &wb_engine_ode_implicit;
    const char *prm[] = {"theta", "1", "passes", "30", "pass_tol", "1e-10"};
    wb_engine eng = create_engine(&d, e, 5e-4, prm, 3);
    wb_roles roles;
    const double q0[4] = {d.init.x0, d.init.y0, d.init.theta1, d.init.theta2};
    wb_roles_init(&roles, &d, q0);
    roles.role[0] = roles.role[1] = WB_STANCE;
    int n = 0, met = 0;
    double t = 0.0;
    while (t < 1.0) {
        wb_foot_force F[2];
        t = step_forces(&eng, &roles, F);
        for (int i = 0; i < 2; ++i) {
            if (!(F[i].N > 0)) continue;
            const double law = wb_law_normal(&d.contact, F[i].delta, F[i].delta_dot, NULL, NULL);
            const double fl = wb_law_friction_coef(&d.contact, F[i].vt, NULL) * F[i].N;
            n++;
            met += fabs(F[i].N - law) <= 1e-9 * F[i].N && fabs(F[i].f - fl) <= 1e-9 * F[i].N;
        }
    }
    wb_stat st[8];
    const int ns = wb_engine_stats(&eng, st, 8);
    double solves = 0, unconverged = 0;
    for (int k = 0; k < ns; ++k) {
        if (!strcmp(st[k].name, "solves_per_contact_step")) solves = st[k].value;
        if (!strcmp(st[k].name, "unconverged_steps")) unconverged = st[k].value;
    }
    wb_engine_destroy(&eng);
    print_message("theta 1, passes <= 30: %d of %d contact samples carry the law at the step's end to "
                  "1e-9 N; %.2f solves per contact step, %.0f steps short of 1e-10\n",
                  met, n, solves, unconverged);
    assert_true(n > 2000);
    assert_true(met >= 0.97 * n);
}

/* ode-implicit's bars on Table I over 20 s: at dt = 1e-4 step length and
 * period within 0.5 %, peak N and |f| within 3 %, period-1 at the bench's
 * tolerance; at the default 5e-4 within 1 % and 5 %, the friction's total
 * variation per step within 1.5 times the reference's (no chatter); and
 * Table II walks its 20 s at 5e-4. */
static void ode_implicit_meets_the_bars(void **state)
{
    (void)state;
    const wb_desc d1 = load_scenario("table1.ini", NULL, 0);
    wb_result ref = run_engine(&d1, &wb_engine_reference, 0, 20.0, NULL, NULL);
    const double dts[2] = {1e-4, WB_ODE_IMPLICIT_DT}, gait_tol[2] = {0.005, 0.01}, force_tol[2] = {0.03, 0.05};
    for (int k = 0; k < 2; ++k) {
        wb_result r = run_engine(&d1, &wb_engine_ode_implicit, dts[k], 20.0, NULL, NULL);
        const wb_gait_summary s = wb_gait_summarize(&r.gait, 1e-3);
        const wb_gait_summary *f = &ref.summary;
        print_message("ode-implicit dt %g: L %+.2f %% T %+.2f %% N %+.2f %% f %+.2f %%, period-%d (spread %.1e), "
                      "friction TV %.2f x the reference's\n",
                      dts[k], 100 * (s.step_length / f->step_length - 1), 100 * (s.step_period / f->step_period - 1),
                      100 * (s.peak_normal / f->peak_normal - 1), 100 * (s.peak_friction / f->peak_friction - 1),
                      s.period, s.cycle_spread, s.friction_tv / f->friction_tv);
        assert_false(r.fell || r.diverged);
        assert_int_equal(s.period, 1);
        assert_true(rel_diff(s.step_length, f->step_length) < gait_tol[k]);
        assert_true(rel_diff(s.step_period, f->step_period) < gait_tol[k]);
        assert_true(rel_diff(s.peak_normal, f->peak_normal) < force_tol[k]);
        assert_true(rel_diff(s.peak_friction, f->peak_friction) < force_tol[k]);
        assert_true(s.friction_tv < 1.5 * f->friction_tv);
        wb_result_free(&r);
    }
    wb_result_free(&ref);
    const wb_desc d2 = load_scenario("table2.ini", NULL, 0);
    wb_result r2 = run_engine(&d2, &wb_engine_ode_implicit, 0, 20.0, NULL, NULL);
    assert_false(r2.fell || r2.diverged);
    assert_true(r2.sim_time >= 20.0 - 1e-9);
    wb_result_free(&r2);
}

/* A capsule foot runs without error (it walks or falls: a result). */
static void capsule_foot_runs(void **state)
{
    (void)state;
    const char *sets[] = {"foot.shape=capsule", "foot.radius=0.08", "foot.length=0.02"};
    const wb_desc d = load_scenario("table1.ini", sets, 3);
    const wb_engine_ops *engines[] = {&wb_engine_ode_forced, &wb_engine_ode_implicit};
    for (int e = 0; e < 2; ++e) {
        wb_result r = run_engine(&d, engines[e], 0, 5.0, NULL, NULL);
        assert_false(r.diverged);
        assert_true(r.fell || r.strikes > 5);
        wb_result_free(&r);
    }
}

/* A box foot's edge is two of ODE's contact points at one depth, a flat
 * foot four.  ode-native shares the foot's spring among them
 * (wb_native_share), so that it carries the law of its deepest point once,
 * as ode-forced does: on a 5 cm box foot, which walks, the read-back normal
 * force is the law at the deepest point (RMS within 15 %, like the round
 * foot's), not twice it, and the gait is ode-forced's to 1 %.  Giving every
 * point the whole foot's spring doubled the force and made this walker fall
 * at 1.2 s. */
typedef struct box_watch {
    const wb_desc *d;
    double sum_ratio, sum_sq;
    int n, multi;
} box_watch;

static void watch_box(void *user, const wb_sample *s)
{
    box_watch *B = user;
    for (int i = 0; i < 2; ++i) {
        const double law = wb_law_normal(&B->d->contact, s->foot[i].delta, s->foot[i].delta_dot, NULL, NULL);
        if (s->role[i] != WB_STANCE || !(law > 1.0) || s->foot[i].contacts < 2) continue;
        B->sum_ratio += s->foot[i].N / law;
        B->sum_sq += (s->foot[i].N - law) * (s->foot[i].N - law) / (law * law);
        B->n++;
    }
}

static void box_foot_native_carries_the_law_once(void **state)
{
    (void)state;
    const char *sets[] = {"foot.shape=box", "foot.length=0.05", "foot.height=0.04", "foot.width=0.05",
                          "run.output_dt=0"};
    const wb_desc d = load_scenario("table1.ini", sets, 5);
    box_watch B = {.d = &d};
    wb_result nat = run_engine(&d, &wb_engine_ode_native, 0, 10.0, watch_box, &B);
    wb_result frc = run_engine(&d, &wb_engine_ode_forced, 0, 10.0, NULL, NULL);
    print_message("box foot: ode-native N / law at the deepest point %.3f mean, %.3f RMS difference over %d "
                  "samples with 2+ contacts; step length %.6f against ode-forced's %.6f\n",
                  B.sum_ratio / B.n, sqrt(B.sum_sq / B.n), B.n, nat.summary.step_length, frc.summary.step_length);
    assert_false(nat.fell);
    assert_false(frc.fell);
    assert_true(B.n > 1000);
    assert_true(fabs(B.sum_ratio / B.n - 1.0) < 0.1);
    assert_true(sqrt(B.sum_sq / B.n) < 0.15);
    assert_true(rel_diff(nat.summary.step_length, frc.summary.step_length) < 0.01);
    wb_result_free(&nat);
    wb_result_free(&frc);
}

/* dWorldQuickStep draws on ODE's process-wide random numbers: a run after
 * another in the same process (a sweep's chain, an MPI rank's chains, a
 * chain resumed in a new process) must still be the same run, bit for bit
 * -- as conformance's determinism asks of the default stepper. */
static void quickstep_runs_do_not_depend_on_earlier_ones(void **state)
{
    (void)state;
    const char *const set[] = {"engine.ode-forced.stepper=quick"};
    const wb_desc d = load_scenario("table1.ini", set, 1);
    wb_result a = run_engine(&d, &wb_engine_ode_forced, 0, 1.0, NULL, NULL);
    wb_result b = run_engine(&d, &wb_engine_ode_forced, 0, 1.0, NULL, NULL);
    assert_true(a.strikes >= 2);
    assert_memory_equal(a.final_q, b.final_q, sizeof a.final_q);
    assert_memory_equal(a.final_qd, b.final_qd, sizeof a.final_qd);
    wb_result_free(&a);
    wb_result_free(&b);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(ode_geometry_is_the_model),
        cmocka_unit_test(ode_forced_agrees_with_reference),
        cmocka_unit_test(ode_native_walks_and_follows_the_law),
        cmocka_unit_test(ode_native_fixed_documented_failure),
        cmocka_unit_test(ode_implicit_row_algebra),
        cmocka_unit_test(ode_implicit_friction_bound),
        cmocka_unit_test(ode_implicit_passes_reach_the_law),
        cmocka_unit_test(ode_implicit_meets_the_bars),
        cmocka_unit_test(capsule_foot_runs),
        cmocka_unit_test(box_foot_native_carries_the_law_once),
        cmocka_unit_test(quickstep_runs_do_not_depend_on_earlier_ones),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
