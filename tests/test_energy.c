/* Tests of the energy books (docs/model.md §7, run.h's wb_energy_books and
 * gait.h's per-step figures):
 *
 *  - the reference's residual, per step, is at most 1e-4 of the slope's
 *    work m g L sin(gamma) on Tables I and II: the bar.  The
 *    reference solves the paper's equations, whose energy changes by
 *    exactly the contact's work, so what is left is the books' own
 *    precision at the reference's tolerance (measured: 6.5e-5 and 3.5e-5
 *    at rtol 1e-6; 1.2e-6 at rtol 1e-8: it follows CVODE's tolerance, the
 *    books' quadrature being 10 times below it);
 *  - on Table I's period-1 gait the books balance the other way: gravity's
 *    work per step (from the potential) is the slope's work from the step
 *    length (the walker comes back to the same state one step further down
 *    the slope), and the contact dissipates it (W_normal + W_friction =
 *    -W_slope): what checks the normalisation and the signs, which the
 *    residual alone would not (a residual divided by twice the slope's
 *    work would only pass more easily);
 *  - at the reference's located heel strikes each step's energy change is
 *    E = T + V at its strike less E at the last, from the samples there:
 *    the books of an advance are accounted to the step it belongs to;
 *  - with c = 0 and mu = 0 the contact is conservative, no force leaves
 *    energy unaccounted, and a fixed-step engine's residual over a time
 *    window is its integrator's alone: it must fall with dt at the
 *    engine's order.  ODE's dWorldStep and MuJoCo's Euler integrator are
 *    semi-implicit Euler, first order, and a forced mode holds the law of
 *    the step's start through the step, a first-order approximation too:
 *    order 1. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "engines.h"
#include "walkbench/desc.h"
#include "walkbench/reference.h"
#include "walkbench/run.h"
#include "walkbench/walker.h"

/* ---- the reference's residual per step -------------------------------------- */

/* The bar: the reference's residual per step, relative to the slope's work. */
#define REF_BAR 1e-4

/* The reference at its defaults on scenario `name` for its [run] time:
 * every complete step within the bar, enough of them to mean it. */
static void reference_within_bar(const char *name)
{
    const wb_desc d = load_scenario(name, NULL, 0);
    wb_result r = run_engine(&d, &wb_engine_reference, 0.0, 0.0, NULL, NULL);
    assert_false(r.fell);
    assert_false(r.diverged);
    assert_true(r.gait.nsteps >= 30); /* 20 s: 40 and 43 steps */
    double worst = 0.0;
    for (int k = 0; k < r.gait.nsteps; ++k) {
        const wb_step *s = &r.gait.steps[k];
        assert_true(isfinite(s->energy_residual));
        worst = fmax(worst, fabs(s->energy_residual));
    }
    print_message("%s: the reference's largest |residual| per step over %d steps: %.3g of the slope's work "
                  "(the last cycle's %.3g)\n", name, r.gait.nsteps, worst, r.summary.energy_residual);
    assert_true(worst <= REF_BAR);
    assert_true(fabs(r.summary.energy_residual) <= worst);
    wb_result_free(&r);
}

static void reference_table1(void **state)
{
    (void)state;
    reference_within_bar("table1.ini");
}

static void reference_table2(void **state)
{
    (void)state;
    reference_within_bar("table2.ini");
}

/* Table I's reference gait is period 1 with a cycle spread of 4e-6
 * (docs/engines.md): the state at each strike is the last one's moved
 * L down the slope, to that spread.  So gravity's work over the last step,
 * -(change of V), is m g L sin(gamma) (the mass centre falls L sin(gamma))
 * to the spread's order, and the contact's work is its negative to that
 * and the residual (the kinetic energy is back where it was): each within
 * 1e-4, the bar, of the slope's work. */
static void reference_balance_the_other_way(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_result r = run_engine(&d, &wb_engine_reference, 0.0, 0.0, NULL, NULL);
    assert_int_equal(r.summary.period, 1);
    assert_true(r.summary.cycle_spread < 1e-5);
    const wb_step *s = &r.gait.steps[r.gait.nsteps - 1];
    const double S = wb_desc_total_mass(&d) * d.g * s->length * sin(d.gamma);
    assert_near(s->slope_work, S, 1e-12 * S);
    print_message("Table I's last step: W_slope %.9g J, m g L sin(gamma) %.9g J; W_normal %.6g, W_friction "
                  "%.6g of it\n", s->work_slope, S, s->normal_rel, s->friction_rel);
    assert_near(s->work_slope / S, 1.0, REF_BAR);
    assert_near(s->normal_rel + s->friction_rel, -1.0, REF_BAR);
    /* the friction's share is small and dissipative, the normal force's the rest */
    assert_true(s->friction_rel < 0.0 && s->friction_rel > -0.01);
    /* the summary's books are the last stride's, the cycle of one step
     * twice (gait.h): the mean of the two steps' works, the larger residual */
    const wb_step *p = s - 1;
    assert_near(r.summary.work_normal, 0.5 * (s->normal_rel + p->normal_rel), 1e-15);
    assert_near(r.summary.work_friction, 0.5 * (s->friction_rel + p->friction_rel), 1e-15);
    assert_near(r.summary.energy_residual,
                fabs(s->energy_residual) > fabs(p->energy_residual) ? s->energy_residual : p->energy_residual, 0.0);
    wb_result_free(&r);
}

/* The mechanical energy at each heel strike the reference located, from
 * the sample the run loop emits there. */
typedef struct strikes {
    int n;
    double E[64], V[64];
    const wb_desc *d;
} strikes;

static void at_strikes(void *user, const wb_sample *s)
{
    strikes *st = user;
    if (s->event != WB_EV_HEEL_STRIKE || st->n == 64) return;
    const wb_pose p = wb_walker_pose(st->d, s->q);
    st->V[st->n] = wb_walker_potential(st->d, &p);
    st->E[st->n] = wb_mechanical_energy(st->d, s->q, s->qd);
    assert_near(st->E[st->n], wb_walker_kinetic(st->d, &p, s->qd) + st->V[st->n], 1e-14);
    st->n++;
}

/* Step k runs from strike k to strike k + 1: its energy change and
 * gravity's work are E and -V there less at its start, the sums of its
 * advances' telescoping to the rounding of some 350 advances a step
 * (1e-12 J against an E of 6 J). */
static void steps_hold_their_advances(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    strikes st = {.d = &d};
    wb_result r = run_engine(&d, &wb_engine_reference, 0.0, 5.0, at_strikes, &st);
    assert_true(st.n >= 10);
    assert_int_equal(r.gait.nsteps, st.n - 1);
    for (int k = 0; k < r.gait.nsteps; ++k) {
        const wb_step *s = &r.gait.steps[k];
        assert_near(s->energy_change, st.E[k + 1] - st.E[k], 1e-12);
        assert_near(s->work_slope, st.V[k] - st.V[k + 1], 1e-12);
        assert_near(s->energy_residual * s->slope_work, s->energy_change - s->work_normal - s->work_friction,
                    1e-15);
    }
    /* the run's books are the sum of everything: its end less its start */
    assert_near(r.books.residual, r.books.e_end - r.books.e_start - r.books.work_normal - r.books.work_friction,
                1e-15);
    wb_result_free(&r);
}

/* ---- the residual's order with a conservative contact -------------------------- */

/* Over the first 0.25 s of Table I with c = 0, mus = mud = 0: the stance
 * foot slides on the frictionless ground, its spring giving back what it
 * stores, and the walker falls at 0.26 s (test_conformance) -- the window
 * ends before, on the same trajectory at every dt. */
#define WINDOW 0.25 /* [s] */

/* The residual over the window, E(T) - E(0) - W_contact(0..T), relative to
 * m g l sin(gamma) (l the leg: the slope's work over a leg's length,
 * 0.157 J on Table I), of engine e at dt. */
static double windowed_residual(const wb_engine_ops *e, double dt)
{
    const char *sets[] = {"contact.c=0", "contact.mus=0", "contact.mud=0"};
    const wb_desc d = load_scenario("table1.ini", sets, 3);
    wb_result r = run_engine(&d, e, dt, WINDOW, NULL, NULL);
    assert_false(r.fell);
    assert_false(r.diverged);
    assert_near(r.sim_time, WINDOW, dt);
    assert_true(r.books.work_friction == 0.0); /* mu = 0: no friction, exactly */
    assert_true(fabs(r.books.work_normal) > 1e-3); /* the spring did work: 4e-3 J */
    const double scale = wb_desc_total_mass(&d) * d.g * d.leg[0].l * sin(d.gamma);
    const double res = r.books.residual / scale;
    wb_result_free(&r);
    return res;
}

/* The order band: a first-order method's residual is C dt + O(dt^2), and
 * over a factor 4 of dt the second-order term moves the fitted slope by
 * about its relative size; +-0.25 tells first order from books that stop
 * converging (slope 0) or from a second-order fall. */
#define ORDER 1.0
#define ORDER_BAND 0.25

/* The residual of a forced mode (ODE's, MuJoCo's) at dt, dt/2 and dt/4
 * from half its documented dt: the least-squares slope of log |residual|
 * against log dt is 1 to the band, and the residual shrinks at each
 * halving. */
static void residual_order(void **state)
{
    const wb_engine_ops *e = *state;
    const double dt = wb_engine_default_dt(e) / 2;
    double x[3], y[3], res[3];
    for (int k = 0; k < 3; ++k) {
        res[k] = windowed_residual(e, dt / (1 << k));
        x[k] = log(dt / (1 << k));
        y[k] = log(fabs(res[k]));
    }
    const double xm = (x[0] + x[1] + x[2]) / 3, ym = (y[0] + y[1] + y[2]) / 3;
    double sxy = 0, sxx = 0;
    for (int k = 0; k < 3; ++k) {
        sxy += (x[k] - xm) * (y[k] - ym);
        sxx += (x[k] - xm) * (x[k] - xm);
    }
    const double slope = sxy / sxx;
    print_message("%s, c = 0, mu = 0, %g s: residual %.4g, %.4g, %.4g of m g l sin(gamma) at dt %g, %g, %g s: "
                  "order %.3f\n", e->name, WINDOW, res[0], res[1], res[2], dt, dt / 2, dt / 4, slope);
    assert_true(fabs(res[1]) < fabs(res[0]) && fabs(res[2]) < fabs(res[1]));
    assert_near(slope, ORDER, ORDER_BAND);
}

int main(int argc, char **argv)
{
    struct CMUnitTest tests[8];
    int n = 0;
    tests[n++] = (struct CMUnitTest)cmocka_unit_test(reference_table1);
    tests[n++] = (struct CMUnitTest)cmocka_unit_test(reference_table2);
    tests[n++] = (struct CMUnitTest)cmocka_unit_test(reference_balance_the_other_way);
    tests[n++] = (struct CMUnitTest)cmocka_unit_test(steps_hold_their_advances);
    /* the order on each forced mode of a first-order family built (none
     * registered where neither is) */
    static const char *const forced[] = {"ode-forced", "mujoco-forced"};
    static char names[2][64];
    for (int k = 0; k < 2; ++k) {
        const wb_engine_ops *e = wb_engine_find(forced[k]);
        if (!e) continue;
        snprintf(names[k], sizeof names[k], "%s: residual order", forced[k]);
        tests[n++] = (struct CMUnitTest){.name = names[k], .test_func = residual_order, .initial_state = (void *)e};
    }
    (void)argc;
    (void)argv;
    return _cmocka_run_group_tests("test_energy", tests, (size_t)n, NULL, NULL);
}
