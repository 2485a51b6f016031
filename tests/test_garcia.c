/* Validation against the literature, beyond the paper (issue 6 §4): with a
 * dominant hip mass, point feet and each leg's mass at its foot, the
 * compliant walker in the stiff-contact limit must approach the rigid,
 * plastic-impact simplest walker of Garcia, Chatterjee, Ruina & Coleman
 * (1998).  scenarios/garcia.ini is that walker in scaled units
 * (g = l = M = 1, m = 1e-4).
 *
 * The rigid values are not pasted: the rigid model is integrated here, by a
 * second method independent of everything in core/ (Garcia et al.'s own
 * equations for m/M -> 0, RK4, the heel strike phi = 2 theta located by
 * bisection, their impact map), and its fixed point is first checked
 * against the figures they print (stance angle 0.20031 rad, step time
 * 3.882, to the digits printed).  The compliant model is then compared with
 * the rigid fixed point at three stiffnesses, c/k fixed. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "reference/reference.h"
#include "walkbench/gait.h"

/* ---- the rigid simplest walker (Garcia et al. 1998, eqs. 4-5 for beta -> 0) */

typedef struct rigid {
    double gamma;
} rigid;

/* s = (theta, theta', phi, phi'): theta the stance leg's angle from the
 * slope normal, phi the swing leg's angle from the stance leg. */
static void rigid_f(const rigid *R, const double s[4], double ds[4])
{
    const double th = s[0], thd = s[1], ph = s[2];
    const double thdd = sin(th - R->gamma);
    ds[0] = thd;
    ds[1] = thdd;
    ds[2] = s[3];
    ds[3] = thdd + thd * thd * sin(ph) - cos(th - R->gamma) * sin(ph);
}

static void rigid_rk4(const rigid *R, const double s[4], double h, double out[4])
{
    double k1[4], k2[4], k3[4], k4[4], y[4];
    rigid_f(R, s, k1);
    for (int i = 0; i < 4; ++i) y[i] = s[i] + 0.5 * h * k1[i];
    rigid_f(R, y, k2);
    for (int i = 0; i < 4; ++i) y[i] = s[i] + 0.5 * h * k2[i];
    rigid_f(R, y, k3);
    for (int i = 0; i < 4; ++i) y[i] = s[i] + h * k3[i];
    rigid_f(R, y, k4);
    for (int i = 0; i < 4; ++i) out[i] = s[i] + h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

/* One step from just after a heel strike to just after the next; returns
 * the step time, *theta_strike the stance angle at the strike.  The swing
 * foot's scuffing while the legs are nearly parallel is ignored, as Garcia
 * et al. do: the strike is the first upward crossing of phi - 2 theta after
 * the first second (phi - 2 theta starts at zero after each impact). */
static double rigid_step(const rigid *R, double s[4], double h, double *theta_strike)
{
    double t = 0.0, n[4];
    for (;;) {
        rigid_rk4(R, s, h, n);
        const double g0 = s[2] - 2 * s[0], g1 = n[2] - 2 * n[0];
        if (t > 1.0 && g0 < 0.0 && g1 >= 0.0) break;
        memcpy(s, n, sizeof n);
        t += h;
    }
    double lo = 0.0, hi = h;
    for (int it = 0; it < 60; ++it) {
        const double m = 0.5 * (lo + hi);
        rigid_rk4(R, s, m, n);
        if (n[2] - 2 * n[0] < 0.0) lo = m;
        else hi = m;
    }
    rigid_rk4(R, s, hi, n);
    t += hi;
    *theta_strike = n[0];
    /* the plastic impact and the legs' exchange (Garcia et al., eq. 6) */
    const double c2 = cos(2 * n[0]);
    s[0] = -n[0];
    s[1] = c2 * n[1];
    s[2] = -2 * n[0];
    s[3] = c2 * (1 - c2) * n[1];
    return t;
}

/* Garcia et al.'s printed fixed point at gamma = 0.009, iterated 40 steps
 * (its multipliers are ~0.56 in modulus, so 40 steps settle it to ~1e-10). */
static void rigid_fixed_point(double h, double *theta, double *tau)
{
    const rigid R = {0.009};
    double s[4] = {0.20031, -0.19983, 0.40062, -0.01593};
    for (int k = 0; k < 40; ++k) *tau = rigid_step(&R, s, h, theta);
    *theta = fabs(*theta);
}

/* The second method reproduces Garcia et al.'s figures to the digits they
 * print, and has converged in its step (h and h/4 agree to 1e-8). */
static void rigid_model_reproduces_garcia(void **state)
{
    (void)state;
    double th1, tau1, th2, tau2;
    rigid_fixed_point(1e-4, &th1, &tau1);
    rigid_fixed_point(2.5e-5, &th2, &tau2);
    assert_near(th1, th2, 1e-8);
    assert_near(tau1, tau2, 1e-8);
    assert_near(th2, 0.20031, 0.5e-5);
    assert_near(tau2, 3.882, 0.5e-3);
}

/* ---- the compliant walker against it ------------------------------------- */

typedef struct gait_at_k {
    double theta; /* half the inter-leg angle at heel strike [rad] */
    double tau;   /* step time [scaled s] */
} gait_at_k;

static gait_at_k compliant(const char *k, const char *c, int expect_period)
{
    const char *sets[] = {k, c};
    const wb_desc d = load_scenario("garcia.ini", sets, 2);
    wb_result r = run_engine(&d, &wb_engine_reference, 0, 200.0, NULL, NULL);
    assert_false(r.fell);
    assert_false(r.diverged);
    if (expect_period) assert_int_equal(r.summary.period, 1);
    assert_true(r.gait.nsteps >= 40);
    const wb_step *st = &r.gait.steps[r.gait.nsteps - 1];
    const gait_at_k g = {0.5 * (st->theta_stance - st->theta_trail), st->period};
    wb_result_free(&r);
    return g;
}

/* The stance angle and step time approach the rigid walker's as k grows
 * with c/k = 1e4 s/m (a restitution of ~0: docs/studies.md), the error
 * shrinking at each of three k, and within 2e-4 rad and 2e-4 of the step
 * time at the stiffest. */
static void stiff_limit_approaches_rigid_walker(void **state)
{
    (void)state;
    double theta, tau;
    rigid_fixed_point(2.5e-5, &theta, &tau);
    const char *ks[3][2] = {{"contact.k=1e6", "contact.c=1e10"},
                            {"contact.k=1e7", "contact.c=1e11"},
                            {"contact.k=1e8", "contact.c=1e12"}};
    double eth_prev = INFINITY, etau_prev = INFINITY;
    for (int i = 0; i < 3; ++i) {
        const gait_at_k g = compliant(ks[i][0], ks[i][1], 1);
        const double eth = fabs(g.theta - theta), etau = fabs(g.tau - tau);
        print_message("%s: stance angle %.6f (rigid %.6f, error %.2e), step time %.6f (rigid %.6f, error %.2e)\n",
                      ks[i][0], g.theta, theta, eth, g.tau, tau, etau);
        assert_true(eth < eth_prev);
        assert_true(etau < etau_prev);
        eth_prev = eth;
        etau_prev = etau;
    }
    assert_true(eth_prev < 2e-4);
    assert_true(etau_prev < 2e-4 * tau);
}

/* A point foot in scaled units moves its penetration by less than an ulp in
 * CVODE's rounding step, so a root function can be exactly zero at a root
 * and just after; CVODE then stops ("Root found at and very near t").  The
 * reference restarts there instead (engines/reference): this case stopped
 * at t = 1.8 s before it did. */
static void exact_zero_guard_does_not_stop_the_run(void **state)
{
    (void)state;
    compliant("contact.k=1e7", "contact.c=1e10", 0);
}

/* Continuing the fixed point along the slope finds Garcia et al.'s period
 * doubling "near gamma = 0.015" (two digits printed: within 5e-4). */
static void continuation_finds_the_doubling(void **state)
{
    (void)state;
    char out[] = "/tmp/wb_test_garcia_XXXXXX";
    const int fd = mkstemp(out);
    assert_true(fd >= 0);
    const char *argv[] = {"walkbench", "fixedpoint", WB_SCENARIO_DIR "/garcia.ini",
                          "--vary", "model.gamma=0.013:0.017:0.001", "--json", NULL};
    assert_int_equal(run_cli(argv, out, NULL, 0), 0);
    FILE *f = fopen(out, "rb");
    assert_non_null(f);
    static char buf[1 << 20];
    buf[fread(buf, 1, sizeof buf - 1, f)] = '\0';
    fclose(f);
    unlink(out);
    cJSON *j = cJSON_Parse(buf);
    assert_non_null(j);
    const cJSON *ev = cJSON_GetObjectItem(j, "events");
    assert_int_equal(cJSON_GetArraySize(ev), 1);
    const cJSON *e0 = cJSON_GetArrayItem(ev, 0);
    assert_string_equal(cJSON_GetObjectItem(e0, "kind")->valuestring, "period_doubling");
    const double g = cJSON_GetObjectItem(e0, "model.gamma")->valuedouble;
    print_message("period doubling at gamma = %.7f\n", g);
    assert_near(g, 0.015, 5e-4);
    cJSON_Delete(j);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(rigid_model_reproduces_garcia),
        cmocka_unit_test(stiff_limit_approaches_rigid_walker),
        cmocka_unit_test(exact_zero_guard_does_not_stop_the_run),
        cmocka_unit_test(continuation_finds_the_doubling),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
