/* Tests of the adapters' shared glue (core/src/adapter.c) and of the law's
 * one-call Jacobian (wb_law_eval_at), against docs/model.md and the reference
 * core. */
#include "test_util.h"

#include <string.h>

#include "walkbench/reference.h"
#include "walkbench/adapter.h"
#include "walkbench/walker.h"

/* The law's partials against central differences, at states on every
 * piece of the friction curve and on both sides of the clamp. */
static void law_jacobian_is_the_derivative(void **state)
{
    (void)state;
    const wb_contact c = wb_desc_default().contact;
    const double deltas[] = {1e-5, 6.3e-4, 2e-3};
    const double rates[] = {-0.05, 0.0, 0.02, 0.3};
    const double vts[] = {-2e-3, -5e-4, -5e-5, 0.0, 3e-5, 2.5e-4, 7e-4, 5e-3};
    int checked = 0;
    for (size_t a = 0; a < sizeof deltas / sizeof deltas[0]; ++a)
        for (size_t b = 0; b < sizeof rates / sizeof rates[0]; ++b)
            for (size_t e = 0; e < sizeof vts / sizeof vts[0]; ++e) {
                const double d = deltas[a], r = rates[b], v = vts[e];
                wb_law_eval L;
                wb_law_eval_at(&c, d, r, v, &L);
                assert_true(L.N == wb_law_normal(&c, d, r, NULL, NULL));
                assert_true(L.mu == wb_law_friction_coef(&c, v, NULL));
                assert_true(L.f == L.mu * L.N);
                if (!(L.N > 0)) { /* clamped: no force, no slope */
                    assert_true(L.dN_ddelta == 0 && L.dN_drate == 0 && L.df_ddelta == 0 &&
                                L.df_drate == 0 && L.df_dvt == 0);
                    continue;
                }
                const double hd = 1e-6 * d, hr = 1e-6, hv = 1e-9;
                wb_law_eval p, m;
                wb_law_eval_at(&c, d + hd, r, v, &p);
                wb_law_eval_at(&c, d - hd, r, v, &m);
                assert_near(L.dN_ddelta, (p.N - m.N) / (2 * hd), 1e-6 * fabs(L.dN_ddelta) + 1e-6);
                assert_near(L.df_ddelta, (p.f - m.f) / (2 * hd), 1e-6 * fabs(L.dN_ddelta) + 1e-6);
                wb_law_eval_at(&c, d, r + hr, v, &p);
                wb_law_eval_at(&c, d, r - hr, v, &m);
                assert_near(L.dN_drate, (p.N - m.N) / (2 * hr), 1e-6 * fabs(L.dN_drate) + 1e-9);
                assert_near(L.df_drate, (p.f - m.f) / (2 * hr), 1e-6 * fabs(L.dN_drate) + 1e-9);
                wb_law_eval_at(&c, d, r, v + hv, &p);
                wb_law_eval_at(&c, d, r, v - hv, &m);
                assert_near(L.df_dvt, (p.f - m.f) / (2 * hv), 1e-5 * fabs(L.dmu_dvt * L.N) + 1e-6);
                assert_near(L.df_dvt, L.dmu_dvt * L.N, 0.0);
                checked++;
            }
    assert_true(checked > 40);
}

/* docs/model.md §8's initial bodies: the hip c above each centre of mass along
 * the leg, both legs' hips at (x0, y0) with the same velocity (the hinge
 * holds at t = 0). */
static void initial_bodies_meet_at_the_hip(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table2.ini", NULL, 0);
    for (int i = 0; i < 2; ++i) {
        wb_body_state b;
        wb_leg_initial_body(&d, i, &b);
        const double c = d.leg[i].c, s = sin(b.theta), co = cos(b.theta);
        assert_near(b.theta, i ? d.init.theta2 : d.init.theta1, 0.0);
        assert_near(b.omega, i ? d.init.omega2 : d.init.omega1, 0.0);
        /* hip = com + c (-sin, cos); its velocity = v + omega x (hip - com) */
        assert_near(b.com[0] - c * s, d.init.x0, 1e-15);
        assert_near(b.com[1] + c * co, d.init.y0, 1e-15);
        assert_near(b.v[0] - b.omega * c * co, d.init.vx0, 1e-15);
        assert_near(b.v[1] - b.omega * c * s, d.init.vy0, 1e-15);
        assert_true(b.com[2] == 0 && b.v[2] == 0);
    }
}

static void angles_unwrap_across_pi(void **state)
{
    (void)state;
    assert_near(wb_unwrap_angle(-3.1, 3.1), -3.1 + 2 * M_PI, 1e-15);
    assert_near(wb_unwrap_angle(3.1, -3.1), 3.1 - 2 * M_PI, 1e-15);
    assert_near(wb_unwrap_angle(0.2, 0.1), 0.2, 0.0);
    /* a leg that has turned twice */
    assert_near(wb_unwrap_angle(0.5, 4 * M_PI + 0.4), 4 * M_PI + 0.5, 1e-14);
    /* prev so far out that 2 pi is below its rounding (a leg angle of 1e300
     * rad: steps of 2 pi never ended, and ODE's run hung): prev itself, to
     * four of its ulps (the turns' product and the difference each round
     * once) */
    assert_true(fabs(wb_unwrap_angle(0.1, 1e300) - 1e300) <= 1e300 * 0x1p-50);
    assert_true(fabs(wb_unwrap_angle(-0.1, -1e17) + 1e17) <= 1e17 * 0x1p-50);
    /* a thousand turns away, in one go: to four ulps of the result (2000
     * steps of 2 pi rounded each, 2.5e-11 off) */
    const double far = 2000 * M_PI + 0.5, ulp = far * 0x1p-52;
    assert_near(wb_unwrap_angle(0.5, 2000 * M_PI + 0.4), far, 4 * ulp);
    assert_near(wb_unwrap_angle(0.5, -2000 * M_PI + 0.4), -2000 * M_PI + 0.5, 4 * ulp);
    /* a full turn in small steps stays continuous */
    double th = 0.0;
    for (int k = 1; k <= 700; ++k) {
        const double want = 0.01 * k;
        th = wb_unwrap_angle(atan2(sin(want), cos(want)), th);
        assert_near(th, want, 1e-12);
    }
}

static void steps_stop_at_t_stop(void **state)
{
    (void)state;
    assert_near(wb_step_size(0.0, 1e-4, 10.0), 1e-4, 0.0);
    assert_near(wb_step_size(1.0, 1e-4, 1.00004), 1.00004 - 1.0, 0.0);
    /* a remainder of rounding size is not a step: the whole dt is taken */
    assert_near(wb_step_size(1.0, 1e-4, 1.0 + 1e-13), 1e-4, 0.0);
}

/* The native spring is the law's linearization (kp delta + kd delta_dot =
 * N), with the onset floor as documented; native-fixed's constants carry
 * the whole weight at delta0. */
static void native_spring_is_the_law_linearized(void **state)
{
    (void)state;
    const wb_desc d = wb_desc_default();
    const wb_contact *c = &d.contact;
    double kp, kd;
    assert_int_equal(wb_native_spring(c, 2e-4, WB_NATIVE_DELTA_FLOOR, &kp, &kd), 1);
    assert_near(kp * 2e-4 + kd * 0.01, wb_law_normal(c, 2e-4, 0.01, NULL, NULL), 1e-12);
    /* below the floor: the floor's spring */
    assert_int_equal(wb_native_spring(c, -3e-3, 1e-6, &kp, &kd), 1);
    assert_near(kp, c->k * 1e-3, 1e-9);
    assert_near(kd, c->c * 1e-9, 1e-15);
    /* floor 0: no spring at zero or negative depth */
    assert_int_equal(wb_native_spring(c, 0.0, 0.0, &kp, &kd), 0);
    assert_true(kp == 0 && kd == 0);
    assert_int_equal(wb_native_spring(c, -1e-4, 0.0, &kp, &kd), 0);
    const double W = wb_desc_total_mass(&d) * d.g * cos(d.gamma);
    const double delta0 = wb_native_fixed_spring(&d, &kp, &kd);
    assert_near(kp * delta0, W, 1e-9 * W);
    assert_near(c->k * pow(delta0, 1.5), W, 1e-9 * W);
    assert_near(kd, c->c * pow(delta0, 1.5), 1e-9 * kd);
    wb_foot_force ff = {.delta = delta0, .delta_dot = -1.0};
    wb_native_force(kp, kd, &ff); /* leaving fast: the damper would pull */
    assert_true(ff.N == 0 && ff.f == 0 && ff.contacts == 0);
    ff = (wb_foot_force){.delta = delta0, .delta_dot = 0.0};
    wb_native_force(kp, kd, &ff);
    assert_near(ff.N, W, 1e-9 * W);
    assert_int_equal(ff.contacts, 1);
}

/* One foot's spring shared among its contact points: the foot carries the
 * spring of its deepest point once, whatever the number of points; one
 * point is left alone; a point that just touches takes almost nothing. */
static void native_share_carries_the_foot_once(void **state)
{
    (void)state;
    const wb_contact c = wb_desc_default().contact;
    double kp[4], kd[4], kp1, kd1;
    const double d1[1] = {4e-4};
    wb_native_spring(&c, d1[0], 0.0, &kp1, &kd1);
    kp[0] = kp1;
    kd[0] = kd1;
    wb_native_share(1, d1, kp, kd);
    assert_true(kp[0] == kp1 && kd[0] == kd1); /* bit for bit */
    /* a box's edge: two corners at one depth get half each */
    const double d2[2] = {4e-4, 4e-4};
    for (int k = 0; k < 2; ++k) wb_native_spring(&c, d2[k], 0.0, &kp[k], &kd[k]);
    wb_native_share(2, d2, kp, kd);
    for (int k = 0; k < 2; ++k) {
        assert_near(kp[k], kp1 / 2, 1e-12 * kp1);
        assert_near(kd[k], kd1 / 2, 1e-12 * kd1);
    }
    /* a flat foot, heel deeper than toe: the elastic force and the damping
     * of the deepest point, split in proportion to each corner's own */
    const double d4[4] = {9e-4, 9e-4, 1e-4, 1e-4};
    double own[4];
    for (int k = 0; k < 4; ++k) {
        wb_native_spring(&c, d4[k], 0.0, &kp[k], &kd[k]);
        own[k] = kp[k] * d4[k];
    }
    const double F = own[0], kdm = kd[0];
    wb_native_share(4, d4, kp, kd);
    double sumF = 0, sumkd = 0;
    for (int k = 0; k < 4; ++k) {
        sumF += kp[k] * d4[k];
        sumkd += kd[k];
    }
    assert_near(sumF, F, 1e-12 * F);
    assert_near(sumkd, kdm, 1e-12 * kdm);
    assert_near(kp[0] * d4[0] / (kp[2] * d4[2]), own[0] / own[2], 1e-9 * own[0] / own[2]);
    /* the toe's corners just touching: the heel's edge carries it all */
    const double d5[4] = {9e-4, 9e-4, 1e-12, 1e-12};
    for (int k = 0; k < 4; ++k) wb_native_spring(&c, d5[k], 0.0, &kp[k], &kd[k]);
    const double kph = kp[0];
    wb_native_share(4, d5, kp, kd);
    assert_near(kp[0], kph / 2, 1e-6 * kph);
    assert_true(kp[2] * d5[2] < 1e-9 * kp[0] * d5[0]);
    /* nothing in the ground: equal shares of what there is */
    const double d0[2] = {0.0, 0.0};
    kp[0] = kp[1] = 10.0;
    kd[0] = kd[1] = 2.0;
    wb_native_share(2, d0, kp, kd);
    assert_true(kp[0] == 5.0 && kp[1] == 5.0 && kd[0] == 1.0 && kd[1] == 1.0);
}

/* A probe over the paper's own kinematics: leg i a rigid body whose angle
 * is theta_i, hip at (x0, y0) — what a perfect engine would report. */
typedef struct paper_engine {
    const wb_desc *d;
    double q[4], qd[4];
} paper_engine;

static int paper_contact(const void *engine, int i, wb_ground_contact *gc)
{
    const paper_engine *P = engine;
    const wb_pose p = wb_walker_pose(P->d, P->q);
    const wb_foot ft = wb_walker_foot(P->d, &p, i, P->qd);
    *gc = (wb_ground_contact){.depth = ft.delta, .point = {ft.x, ft.y, 0}, .normal = {0, 1, 0}};
    return ft.delta > 0;
}

static void paper_point_vel(const void *engine, int i, const double p[3], double v[3])
{
    const paper_engine *P = engine;
    const double w = P->qd[2 + i];
    /* the hip's velocity plus omega x (p - hip) */
    v[0] = P->qd[0] - w * (p[1] - P->q[1]);
    v[1] = P->qd[1] + w * (p[0] - P->q[0]);
    v[2] = 0.0;
}

/* The forced law through a probe gives, at Table I's initial state, the
 * reference core's forces (N1 = 18.49 N at delta1 = 6.3e-4 m), the force
 * vector (f, N, 0), and the free foot's record for the unloaded leg; so
 * does the law from the paper's state (wb_law_at_state). */
static void forced_law_is_the_reference(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    paper_engine P = {.d = &d, .q = {d.init.x0, d.init.y0, d.init.theta1, d.init.theta2},
                      .qd = {d.init.vx0, d.init.vy0, d.init.omega1, d.init.omega2}};
    wb_roles roles;
    wb_roles_init(&roles, &d, P.q);
    const wb_leg_probe probe = {.contact = paper_contact, .point_vel = paper_point_vel, .engine = &P};
    wb_engine ref = create_engine(&d, &wb_engine_reference, 0, NULL, 0);
    wb_foot_force want[2];
    engine_forces(&ref, &roles, want);
    wb_engine_destroy(&ref);
    for (int i = 0; i < 2; ++i) {
        wb_foot_force ff;
        wb_ground_contact gc;
        double F[3];
        const int acts = wb_forced_law(&d, &roles, i, P.q, &probe, &ff, &gc, F);
        assert_int_equal(acts, wb_roles_loaded(&roles, i) && want[i].delta > 0);
        assert_near(ff.N, want[i].N, 1e-12 * (1 + want[i].N));
        assert_near(ff.f, want[i].f, 1e-12 * (1 + fabs(want[i].f)));
        assert_near(ff.delta, want[i].delta, 1e-15);
        assert_near(ff.delta_dot, want[i].delta_dot, 1e-14);
        assert_near(ff.vt, want[i].vt, 1e-14);
        assert_near(ff.cop[0], want[i].cop[0], 1e-15);
        assert_near(ff.cop[1], want[i].cop[1], 1e-15);
        assert_int_equal(ff.contacts, want[i].contacts);
        assert_near(F[0], ff.f, 0.0);
        assert_near(F[1], ff.N, 0.0);
        assert_near(F[2], 0.0, 0.0);
        /* the law from the paper's state itself (Simbody's and DART's way),
         * whatever the role: the reference's record wherever the foot is in
         * the ground, the free foot's otherwise */
        wb_foot_force fs;
        const int in = wb_law_at_state(&d, i, P.q, P.qd, &gc, &fs);
        assert_int_equal(in, want[i].delta > 0);
        assert_near(fs.N, want[i].N, 1e-12 * (1 + want[i].N));
        assert_near(fs.f, want[i].f, 1e-12 * (1 + fabs(want[i].f)));
        assert_near(fs.delta, want[i].delta, 1e-15);
        assert_near(fs.delta_dot, want[i].delta_dot, 1e-14);
        assert_near(fs.vt, want[i].vt, 1e-14);
        assert_near(fs.cop[0], want[i].cop[0], 1e-15);
        assert_near(fs.cop[1], want[i].cop[1], 1e-15);
        assert_int_equal(wb_foot_contact_at(&d, i, P.q, P.qd, &gc, &fs), in);
        assert_true(fs.N == 0 && fs.f == 0 && fs.contacts == 0);
    }
    /* leg 1 carries Table I's initial load; leg 2 is a swing leg */
    assert_near(want[0].N, 18.49, 0.01);
    assert_true(want[1].N == 0 && want[1].delta < 0);
    /* no contact law: nothing acts, the foot is still reported */
    wb_desc off = d;
    off.contact.enabled = 0;
    wb_foot_force ff;
    double F[3] = {1, 1, 1};
    assert_int_equal(wb_forced_law(&off, &roles, 0, P.q, &probe, &ff, NULL, F), 0);
    assert_true(ff.N == 0 && ff.contacts == 0 && F[0] == 0 && F[1] == 0 && F[2] == 0);
    assert_near(ff.delta, want[0].delta, 1e-15);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(law_jacobian_is_the_derivative),
        cmocka_unit_test(initial_bodies_meet_at_the_hip),
        cmocka_unit_test(angles_unwrap_across_pi),
        cmocka_unit_test(steps_stop_at_t_stop),
        cmocka_unit_test(native_spring_is_the_law_linearized),
        cmocka_unit_test(native_share_carries_the_foot_once),
        cmocka_unit_test(forced_law_is_the_reference),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
