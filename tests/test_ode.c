/* Tests of the ODE engines (engines/ode) against the reference core and
 * against the paper's law. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "ode/ode_engine.h"
#include "reference/reference.h"
#include "walkbench/law.h"
#include "walkbench/run.h"
#include "walkbench/walker.h"


/* ODE's collision and point velocity equal MODEL.md §3's analytic
 * penetration, contact point and slip velocity, at states along a walk. */
static void ode_geometry_is_the_model(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_roles roles;
    const double q0[4] = {d.init.x0, d.init.y0, d.init.theta1, d.init.theta2};
    wb_roles_init(&roles, &d, q0);
    void *ctx = NULL;
    wb_error err = {{0}};
    ctx = create_engine(&d, &wb_engine_ode_forced, 1e-4, NULL, 0);
    int checked = 0;
    for (int k = 0; k < 3000; ++k) {
        wb_located ev;
        assert_int_equal(wb_engine_ode_forced.advance(ctx, &roles, 10.0, &ev, &err), WB_OK);
        for (int i = 0; i < 2; ++i) {
            wb_ode_probe p;
            wb_ode_probe_foot(ctx, i, &p);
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
    wb_engine_ode_forced.destroy(ctx);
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
    void *ctx = NULL;
    wb_error err = {{0}};
    ctx = create_engine(d, &wb_engine_ode_native, dt, NULL, 0);
    int n = 0;
    double sum_sq = 0.0, t = 0.0;
    *worst_implicit = 0.0;
    while (t < 1.0) {
        wb_located ev;
        double q[4], qd[4];
        assert_int_equal(wb_engine_ode_native.advance(ctx, &roles, 10.0, &ev, &err), WB_OK);
        wb_engine_ode_native.state(ctx, &t, q, qd);
        wb_foot_force F[2];
        wb_engine_ode_native.forces(ctx, &roles, F);
        for (int i = 0; i < 2; ++i) {
            if (!(F[i].N > 1.0)) continue;
            wb_ode_probe p;
            wb_ode_probe_foot(ctx, i, &p);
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
    wb_engine_ode_native.destroy(ctx);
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

/* A capsule foot runs without error (it walks or falls: a result). */
static void capsule_foot_runs(void **state)
{
    (void)state;
    const char *sets[] = {"foot.shape=capsule", "foot.radius=0.08", "foot.length=0.02"};
    const wb_desc d = load_scenario("table1.ini", sets, 3);
    wb_result r = run_engine(&d, &wb_engine_ode_forced, 0, 5.0, NULL, NULL);
    assert_false(r.diverged);
    assert_true(r.fell || r.strikes > 5);
    wb_result_free(&r);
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

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(ode_geometry_is_the_model),
        cmocka_unit_test(ode_forced_agrees_with_reference),
        cmocka_unit_test(ode_native_walks_and_follows_the_law),
        cmocka_unit_test(ode_native_fixed_documented_failure),
        cmocka_unit_test(capsule_foot_runs),
        cmocka_unit_test(box_foot_native_carries_the_law_once),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
