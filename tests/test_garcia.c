/* Validation against the literature, beyond the paper: with a
 * dominant hip mass, point feet and each leg's mass at its foot, the
 * compliant walker in the stiff-contact limit must approach the rigid,
 * plastic-impact simplest walker of Garcia, Chatterjee, Ruina & Coleman
 * (1998).  scenarios/garcia.ini is that walker in scaled units
 * (g = l = M = 1, m = 1e-4).
 *
 * The rigid values are not pasted: the rigid model is integrated by a
 * second method independent of everything in core/ (studies/rigid.c:
 * Garcia et al.'s own equations for m/M -> 0, RK4, the heel strike
 * phi = 2 theta located by bisection, their impact map), and its fixed
 * point is first checked against the figures they print (stance angle 0.20031 rad, step time
 * 3.882, to the digits printed).  The compliant model is then compared with
 * the rigid fixed point at three stiffnesses, c/k fixed. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <cjson/cJSON.h>

#include "walkbench/reference.h"
#include "rigid.h"
#include "walkbench/gait.h"

/* The second method reproduces Garcia et al.'s figures to the digits they
 * print, and has converged in its step (h and h/4 agree to 1e-8). */
static void rigid_model_reproduces_garcia(void **state)
{
    (void)state;
    double th1, tau1, th2, tau2;
    wb_rigid_fixed_point(0.009, 1e-4, &th1, &tau1);
    wb_rigid_fixed_point(0.009, 2.5e-5, &th2, &tau2);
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
    wb_rigid_fixed_point(0.009, 2.5e-5, &theta, &tau);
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
    const char *argv[] = {"walkbench", "fixedpoint", WB_SCENARIO_DIR "/garcia.ini",
                          "--vary", "model.gamma=0.013:0.017:0.001", "--json", NULL};
    cJSON *j = cli_json(argv);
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
