/* Tests of the contact law (core/src/law.c) against docs/model.md §4–§5. */
#include "test_util.h"

#include <string.h>

#include "walkbench/law.h"

static wb_contact table1(void)
{
    return wb_desc_default().contact;
}

/* The paper's five printed pieces, with docs/model.md §5's errata applied, written
 * out independently of wb_law_step: the reference the implementation is
 * checked against.  Returns the coefficient mu such that f = mu N. */
static double paper_mu(const wb_contact *c, double v)
{
    const double vs = c->vs, vd = c->vd, ms = c->mus, md = c->mud;
    if (v <= -vd) return md;
    if (v <= -vs) {
        const double x = (v + vd) / (vd - vs);
        return md + (ms - md) * x * x * (3.0 - 2.0 * x);
    }
    if (v <= vs) { /* erratum: vs for the printed vr */
        const double x = (v + vs) / (2.0 * vs);
        return ms - 2.0 * ms * x * x * (3.0 - 2.0 * x);
    }
    if (v <= vd) { /* erratum: 3 - 2(v - vs)/(vd - vs), printed with v + vs */
        const double x = (v - vs) / (vd - vs);
        return -ms + (ms - md) * x * x * (3.0 - 2.0 * x);
    }
    return -md;
}

static void step_function(void **state)
{
    (void)state;
    double dh;
    assert_near(wb_law_step(-1.0, 0.0, 2.0, 1.0, 5.0, &dh), 2.0, 0.0);
    assert_near(dh, 0.0, 0.0);
    assert_near(wb_law_step(2.0, 0.0, 2.0, 1.0, 5.0, &dh), 5.0, 0.0);
    assert_near(dh, 0.0, 0.0);
    /* Midpoint: h0 + (h1 - h0)/2, slope 1.5 (h1 - h0)/(x1 - x0). */
    assert_near(wb_law_step(0.5, 0.0, 2.0, 1.0, 5.0, &dh), 3.5, 1e-15);
    assert_near(dh, 4.5, 1e-14);
}

/* Each friction piece equals the paper's formula, at points inside it. */
static void friction_pieces(void **state)
{
    (void)state;
    const wb_contact c = table1();
    const double pts[] = {-5e-3, -1e-3, -9e-4, -5.5e-4, -2e-4, -1e-4, -7e-5, -1e-5, 0.0,
                          3e-5,  1e-4,  2.5e-4, 6e-4, 9.99e-4, 1e-3, 2e-3, 1.0};
    for (size_t i = 0; i < sizeof pts / sizeof pts[0]; ++i)
        assert_near(wb_law_friction_coef(&c, pts[i], NULL), paper_mu(&c, pts[i]), 1e-15);
    /* the plateaus and the peaks */
    assert_near(wb_law_friction_coef(&c, -1.0, NULL), c.mud, 0.0);
    assert_near(wb_law_friction_coef(&c, 1.0, NULL), -c.mud, 0.0);
    assert_near(wb_law_friction_coef(&c, c.vs, NULL), -c.mus, 1e-15);
    assert_near(wb_law_friction_coef(&c, -c.vs, NULL), c.mus, 1e-15);
    assert_near(wb_law_friction_coef(&c, 0.0, NULL), 0.0, 1e-16);
}

/* mu odd, and its derivative the finite difference of mu. */
static void friction_odd_and_derivative(void **state)
{
    (void)state;
    const wb_contact c = table1();
    for (double v = -3e-3; v <= 3e-3; v += 1.37e-5) {
        double d1, d2;
        const double a = wb_law_friction_coef(&c, v, &d1);
        const double b = wb_law_friction_coef(&c, -v, &d2);
        assert_near(a, -b, 1e-15);
        assert_near(d1, d2, 1e-9); /* mu' is even */
        const double h = 1e-9;
        const double fd = (wb_law_friction_coef(&c, v + h, NULL) -
                           wb_law_friction_coef(&c, v - h, NULL)) / (2 * h);
        /* mu'' is bounded by 6 (mus + mud) / (vd - vs)^2 ~ 1e7 s^2/m^2 away
         * from the middle piece, 6 mus / (2 vs)^2 ~ 8e7 in it: central
         * differences err by at most mu''' h^2, far below this bound. */
        assert_near(fd, d1, 1e-3 * (1.0 + fabs(d1)));
    }
}

/* mu and dmu/dv continuous at the four joints (C^1 law). */
static void friction_continuous_at_joints(void **state)
{
    (void)state;
    const wb_contact c = table1();
    const double joints[] = {-c.vd, -c.vs, c.vs, c.vd};
    for (int i = 0; i < 4; ++i) {
        const double v = joints[i], e = 1e-12 * c.vd;
        double dl, dr;
        const double l = wb_law_friction_coef(&c, v - e, &dl);
        const double r = wb_law_friction_coef(&c, v + e, &dr);
        /* Across 2e at slope at most 1.5 (2 mus)/(2 vs): the jump bound. */
        assert_near(l, r, 2 * e * 1.5 * c.mus / c.vs + 1e-15);
        /* The slope of a cubic step is zero at both ends: so at every joint. */
        assert_near(dl, 0.0, 1e-3);
        assert_near(dr, 0.0, 1e-3);
    }
}

/* ---- Hollars' curve ([contact] friction = hollars) ----------------------- */

/* Simbody 3.7's expression (HuntCrossleyForceImpl::calcForce), transcribed
 * with its names: the friction magnitude per unit normal force, against the
 * slip, with the transition velocity vt and the viscous coefficient uv. */
static double simbody_mu(double us, double ud, double uv, double vt, double v)
{
    const double vslip = fabs(v);
    if (vslip == 0) return 0.0;
    const double vrel = vslip / vt;
    const double mag = fmin(vrel, 1.0) * (ud + 2 * (us - ud) / (1 + vrel * vrel)) + uv * vslip;
    return v > 0 ? -mag : mag;
}

static wb_contact hollars_table1(void)
{
    wb_contact c = table1();
    c.friction = WB_FRICTION_HOLLARS;
    return c;
}

/* The curve is Simbody's with vt = vs and uv = 0, at points on both sides
 * of the transition and far out; docs/model.md §5's figures; vd plays no part. */
static void hollars_is_simbodys_formula(void **state)
{
    (void)state;
    wb_contact c = hollars_table1();
    const double pts[] = {0.0, 1e-7, 3e-5, 9.99e-5, 1e-4, 1.01e-4, 2e-4, 3e-4, 1e-3, 5e-3, 0.1, 10.0};
    for (size_t i = 0; i < sizeof pts / sizeof pts[0]; ++i)
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            const double v = sgn * pts[i];
            assert_near(wb_law_friction_coef(&c, v, NULL), simbody_mu(c.mus, c.mud, 0.0, c.vs, v), 1e-15);
        }
    /* the peak mus at vs, 0.42 at 3 vs for 0.5 / 0.4 (ADAMS: 0.49), -> mud */
    assert_near(wb_law_friction_coef(&c, c.vs, NULL), -c.mus, 1e-15);
    assert_near(wb_law_friction_coef(&c, -c.vs, NULL), c.mus, 1e-15);
    assert_near(wb_law_friction_coef(&c, 3 * c.vs, NULL), -0.42, 1e-15);
    wb_contact a = table1();
    assert_near(wb_law_friction_coef(&a, 3 * a.vs, NULL), -0.488, 1e-3);
    assert_near(wb_law_friction_coef(&c, 1e3, NULL), -c.mud, 1e-12);
    /* vd is not part of it */
    const double before = wb_law_friction_coef(&c, 5e-4, NULL);
    c.vd = 7 * c.vd;
    assert_near(wb_law_friction_coef(&c, 5e-4, NULL), before, 0.0);
    /* other coefficients and transition speeds too */
    c.mus = 0.3;
    c.mud = 0.2;
    c.vs = 0.01;
    for (double v = -0.05; v <= 0.05; v += 0.0013)
        assert_near(wb_law_friction_coef(&c, v, NULL), simbody_mu(0.3, 0.2, 0.0, 0.01, v), 1e-15);
}

/* Odd; its derivative the finite difference of the curve away from the
 * kink at |v| = vs, and there the one-sided slopes mud / vs below and
 * -(mus - mud) / vs above. */
static void hollars_odd_and_derivative(void **state)
{
    (void)state;
    const wb_contact c = hollars_table1();
    for (double v = -3e-3; v <= 3e-3; v += 1.37e-5) {
        double d1, d2;
        const double a = wb_law_friction_coef(&c, v, &d1);
        const double b = wb_law_friction_coef(&c, -v, &d2);
        assert_near(a, -b, 1e-15);
        assert_near(d1, d2, 1e-9);
        if (fabs(fabs(v) - c.vs) < 1e-7) continue;
        const double h = 1e-10;
        const double fd = (wb_law_friction_coef(&c, v + h, NULL) - wb_law_friction_coef(&c, v - h, NULL)) / (2 * h);
        assert_near(fd, d1, 1e-4 * (1.0 + fabs(d1)));
    }
    double below, above, at0;
    wb_law_friction_coef(&c, c.vs * (1 - 1e-12), &below);
    wb_law_friction_coef(&c, c.vs * (1 + 1e-12), &above);
    wb_law_friction_coef(&c, 0.0, &at0);
    assert_near(below, -c.mud / c.vs, 1e-6 * c.mud / c.vs);
    assert_near(above, (c.mus - c.mud) / c.vs, 1e-6 * c.mus / c.vs);
    /* at 0: -(mud + 2 (mus - mud)) / vs, the slope of both sides */
    assert_near(at0, -(c.mud + 2 * (c.mus - c.mud)) / c.vs, 1e-9 / c.vs);
}

/* The scenario key: adams by default, hollars by name, anything else refused. */
static void friction_key(void **state)
{
    (void)state;
    assert_int_equal(wb_desc_default().contact.friction, WB_FRICTION_ADAMS);
    const char *sets[] = {"contact.friction=hollars"};
    const wb_desc d = load_scenario("table1.ini", sets, 1);
    assert_int_equal(d.contact.friction, WB_FRICTION_HOLLARS);
    const char *bad[] = {"contact.friction=coulomb"};
    wb_desc e;
    wb_error err = {{0}};
    char path[1024];
    snprintf(path, sizeof path, "%s/table1.ini", WB_SCENARIO_DIR);
    assert_int_not_equal(wb_scenario_load(path, bad, 1, &e, &err), WB_OK);
    print_message("refused: %s\n", err.msg);
    assert_non_null(strstr(err.msg, "friction"));
}

static void normal_force(void **state)
{
    (void)state;
    const wb_contact c = table1();
    double a, b;
    /* no force out of the ground, whatever the rate */
    assert_near(wb_law_normal(&c, 0.0, 1.0, &a, &b), 0.0, 0.0);
    assert_near(wb_law_normal(&c, -1e-3, 1.0, &a, &b), 0.0, 0.0);
    assert_near(a, 0.0, 0.0);
    assert_near(b, 0.0, 0.0);
    /* static: k delta^3/2 */
    const double d = 7e-4;
    assert_near(wb_law_normal(&c, d, 0.0, NULL, NULL), c.k * pow(d, 1.5), 1e-12);
    /* going deeper pushes harder (the dissipative sign, docs/model.md §4) */
    assert_true(wb_law_normal(&c, d, 0.05, NULL, NULL) > wb_law_normal(&c, d, 0.0, NULL, NULL));
    assert_near(wb_law_normal(&c, d, 0.05, NULL, NULL), pow(d, 1.5) * (c.k + c.c * 0.05), 1e-12);
    /* the clamp: leaving faster than k/c = 0.1 m/s, the ground does not pull */
    assert_near(wb_law_normal(&c, d, -0.2, &a, &b), 0.0, 0.0);
    assert_near(a, 0.0, 0.0);
    assert_near(b, 0.0, 0.0);
    assert_true(wb_law_normal(&c, d, -0.09, NULL, NULL) > 0.0);
    /* partials against finite differences */
    wb_law_normal(&c, d, 0.03, &a, &b);
    const double h = 1e-10;
    assert_near(a, (wb_law_normal(&c, d + h, 0.03, NULL, NULL) - wb_law_normal(&c, d - h, 0.03, NULL, NULL)) / (2 * h), 1e-4 * fabs(a));
    assert_near(b, (wb_law_normal(&c, d, 0.03 + 1e-6, NULL, NULL) - wb_law_normal(&c, d, 0.03 - 1e-6, NULL, NULL)) / 2e-6, 1e-6 * fabs(b));
    /* the elastic energy is the potential of the elastic part */
    assert_near((wb_law_elastic_energy(&c, d + h) - wb_law_elastic_energy(&c, d - h)) / (2 * h),
                c.k * pow(d, 1.5), 1e-4 * c.k * pow(d, 1.5));
}

/* Work of the normal force over a prescribed compress-release cycle
 * delta(t) = A sin^2(pi t / tau): the elastic part returns what it took
 * (a conservative force: zero net work), the damping takes energy out. */
static double cycle_work(const wb_contact *c, double A, double tau)
{
    const int n = 200000; /* Simpson's rule, even n */
    double W = 0.0;
    for (int i = 0; i <= n; ++i) {
        const double t = tau * i / n, w = M_PI / tau;
        const double delta = A * sin(w * t) * sin(w * t);
        const double rate = 2.0 * A * w * sin(w * t) * cos(w * t);
        const double p = wb_law_normal(c, delta, rate, NULL, NULL) * rate; /* power into the ground */
        W += p * ((i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0));
    }
    return W * tau / n / 3.0;
}

static void damping_dissipates(void **state)
{
    (void)state;
    wb_contact c = table1();
    const double A = 1e-3, tau = 0.02; /* peak rate pi A / tau = 0.16 m/s > k/c: clamps */
    const double W = cycle_work(&c, A, tau);
    assert_true(W > 0.0); /* energy taken from the foot */
    wb_contact elastic = c;
    elastic.c = 0.0;
    /* Conservative: zero net work, up to Simpson's error on this smooth cycle. */
    const double Wel = cycle_work(&elastic, A, tau);
    assert_near(Wel, 0.0, 1e-9 * c.k * pow(A, 2.5));
    /* Slower, unclamped cycle: the loss is the integral of c delta^3/2 rate^2. */
    const double tau2 = 0.5;
    double expect = 0.0;
    const int n = 200000;
    for (int i = 0; i <= n; ++i) {
        const double t = tau2 * i / n, w = M_PI / tau2;
        const double delta = A * sin(w * t) * sin(w * t), rate = 2.0 * A * w * sin(w * t) * cos(w * t);
        expect += c.c * pow(delta, 1.5) * rate * rate * ((i == 0 || i == n) ? 1.0 : (i % 2 ? 4.0 : 2.0));
    }
    expect *= tau2 / n / 3.0;
    assert_near(cycle_work(&c, A, tau2), expect, 1e-9 * expect);
    assert_true(expect > 0.0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(step_function),
        cmocka_unit_test(friction_pieces),
        cmocka_unit_test(friction_odd_and_derivative),
        cmocka_unit_test(friction_continuous_at_joints),
        cmocka_unit_test(hollars_is_simbodys_formula),
        cmocka_unit_test(hollars_odd_and_derivative),
        cmocka_unit_test(friction_key),
        cmocka_unit_test(normal_force),
        cmocka_unit_test(damping_dissipates),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
