/* Tests of the Simbody engines (engines/simbody): the model against the
 * core's equations, the Hunt-Crossley mapping against the law, the gaits
 * against the reference, the event location, and the C++ boundary.  (The
 * mass matrix against the paper's is the conformance suite's "mass
 * matrix", through the mass_matrix hook.) */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "walkbench/reference.h"
#include "simbody/simbody_engine.h"
#include "walkbench/law.h"
#include "walkbench/walker.h"

/* The engine's state reads back as set, and its free flight (contact off)
 * follows the core's equations: the accelerations agree with M^-1 b. */
static void simbody_free_flight_is_the_model(void **state)
{
    (void)state;
    const char *sets[] = {"contact.enabled=false"};
    const wb_desc d = load_scenario("table1.ini", sets, 1);
    wb_result s = run_engine(&d, &wb_engine_simbody_forced, 0, 0.2, NULL, NULL);
    wb_result r = run_engine(&d, &wb_engine_reference, 0, 0.2, NULL, NULL);
    double worst = 0;
    for (int i = 0; i < 4; ++i) {
        worst = fmax(worst, fabs(s.final_q[i] - r.final_q[i]));
        worst = fmax(worst, fabs(s.final_qd[i] - r.final_qd[i]));
    }
    print_message("free flight, 0.2 s: largest |state difference| from the reference %.3g\n", worst);
    assert_true(worst < 1e-5);
    wb_result_free(&s);
    wb_result_free(&r);
}

/* ---- the Hunt-Crossley mapping ------------------------------------------- */

/* Puts a native engine in state (q, qd) (its set_state hook) and compares
 * the force its own contact reports at foot `leg` (loaded) with the law at
 * the penetration, rate and slip of docs/model.md §3; returns the relative
 * difference of N. */
static double hc_against_law(wb_engine *eng, const wb_desc *d, const wb_roles *roles, int leg, const double q[4],
                             const double qd[4], double *N_out)
{
    wb_error err = {{0}};
    if (wb_engine_set_state(eng, q, qd, &err) != WB_OK) fail_msg("%s", err.msg);
    wb_foot_force F[2];
    engine_forces(eng, roles, F);
    const wb_pose p = wb_walker_pose(d, q);
    const wb_foot ft = wb_walker_foot(d, &p, leg, qd);
    const double N = wb_law_normal(&d->contact, ft.delta, ft.delta_dot, NULL, NULL);
    /* the geometry Simbody saw is the model's (its point delta / ratio above
     * D moves by |w| delta / ratio, 1e-12 m/s here, more than D) */
    assert_near(F[leg].delta, ft.delta, 1e-15);
    assert_near(F[leg].delta_dot, ft.delta_dot, 1e-12);
    assert_near(F[leg].vt, ft.vt, 1e-12);
    assert_near(F[leg].cop[0], ft.x, 1e-13);
    /* Simbody's point is delta / (1 + ratio) above D: the foot is that much
     * stiffer than the ground */
    assert_near(F[leg].cop[1], ft.y, 1.01 * ft.delta / WB_SIMBODY_FOOT_STIFFNESS_RATIO + 1e-16);
    /* Hollars' friction of the law (vt = vs, no viscous term) */
    wb_contact ch = d->contact;
    ch.friction = WB_FRICTION_HOLLARS;
    const double f = wb_law_friction_coef(&ch, ft.vt, NULL) * N;
    assert_near(F[leg].f, f, 1e-12 * fabs(N) + 1e-12);
    if (N_out) *N_out = N;
    if (N == 0) {
        assert_near(F[leg].N, 0.0, 0.0);
        return 0.0;
    }
    /* the mapping: against the law at the penetration and rate Simbody saw
     * (the model's to rounding, checked above; a rounding of 1e-17 m is
     * 1e-11 of the smallest depth), relative to the sizes of the law's two
     * terms, k delta^3/2 and c delta^3/2 |rate| (where the damping nearly
     * cancels the spring, their rounding is what is left) */
    const double Ns = wb_law_normal(&d->contact, F[leg].delta, F[leg].delta_dot, NULL, NULL);
    assert_near(F[leg].N, N, 1e-10 * N);
    const double scale = pow(F[leg].delta, 1.5) * (d->contact.k + d->contact.c * fabs(F[leg].delta_dot));
    return fabs(F[leg].N - Ns) / scale;
}

static void simbody_hunt_crossley_mapping(void **state)
{
    (void)state;
    const char *variants[2][2] = {{NULL}, {"contact.k=3.7e5", "contact.c=2.2e6"}};
    for (int v = 0; v < 2; ++v) {
        const char *more[3] = {variants[v][0], variants[v][1], "model.r=0.05"};
        const wb_desc d = load_scenario("table1.ini", more, v == 0 ? 0 : 3);
        wb_engine eng = create_engine(&d, &wb_engine_simbody_native, 0, NULL, 0);
        /* both feet loaded: the first advance enables leg 2's contact too */
        wb_roles roles;
        const double q0[4] = {d.init.x0, d.init.y0, d.init.theta1, d.init.theta2};
        wb_roles_init(&roles, &d, q0);
        roles.role[0] = roles.role[1] = WB_STANCE;
        step_engine(&eng, &roles, 1.0, NULL);
        double worst = 0, Nmax = 0;
        for (int leg = 0; leg < 2; ++leg)
            for (int k = 0; k < 40; ++k) {
                /* the hip at a height that puts foot `leg` 1e-6 .. 4e-4 m deep */
                const double th[2] = {0.21 - 0.013 * k, -0.17 + 0.011 * k};
                const wb_leg *L = &d.leg[leg];
                const double depth = 1e-6 + 1e-5 * k;
                const double y0 = (L->l - L->r) * cos(th[leg]) + L->r - depth;
                const double q[4] = {0.05 * k, y0, th[0], th[1]};
                /* static, then moving in, then moving out (the clamp) */
                const double rates[3][4] = {{0, 0, 0, 0},
                                            {0.3, -0.05 - 0.01 * k, -1.1, 0.7},
                                            {-0.2, 0.02 + 0.004 * k, 0.9, -0.4}};
                for (int m = 0; m < 3; ++m) {
                    double N;
                    const double rel = hc_against_law(&eng, &d, &roles, leg, q, rates[m], &N);
                    worst = fmax(worst, rel);
                    Nmax = fmax(Nmax, N);
                    /* static: k delta^3/2 (delta recomputed from y0: its rounding,
                     * 1e-16 m, is 1e-10 of the smallest depth) */
                    if (m == 0) assert_near(N, d.contact.k * pow(depth, 1.5), 1e-9 * N);
                }
            }
        wb_engine_destroy(&eng);
        print_message("Hunt-Crossley mapping (variant %d): worst |N_simbody - N_law(its delta, rate)| / (k + c |rate|) delta^3/2 = %.3g"
                      " (N up to %.1f N)\n",
                      v, worst, Nmax);
        assert_true(worst < 1e-12);
    }
}

/* Before its first advance -- here after set_state -- simbody-native
 * reports its contact for the roles it is given, though its force elements
 * are still those of the roles it was built with (Table I's leg 2 swings:
 * its element off): with both feet loaded and 1e-4 m deep at rest, both
 * carry the law's k delta^3/2. */
static void simbody_native_forces_at_start_follow_the_roles(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_engine eng = create_engine(&d, &wb_engine_simbody_native, 0, NULL, 0);
    wb_roles roles;
    const double q0[4] = {d.init.x0, d.init.y0, d.init.theta1, d.init.theta2};
    wb_roles_init(&roles, &d, q0);
    assert_int_equal(roles.role[1], WB_SWING);
    roles.role[0] = roles.role[1] = WB_STANCE;
    const double depth = 1e-4, th = 0.2;
    const wb_leg *L = &d.leg[0];
    assert_true(d.leg[1].l == L->l && d.leg[1].r == L->r); /* equal legs: both feet equally deep */
    const double q[4] = {0.0, (L->l - L->r) * cos(th) + L->r - depth, th, -th}, qd[4] = {0, 0, 0, 0};
    wb_error err = {{0}};
    if (wb_engine_set_state(&eng, q, qd, &err) != WB_OK) fail_msg("%s", err.msg);
    wb_foot_force F[2];
    engine_forces(&eng, &roles, F);
    const double N = d.contact.k * pow(depth, 1.5);
    print_message("both feet loaded before the first advance: N %.9g, %.9g (law %.9g)\n", F[0].N, F[1].N, N);
    for (int i = 0; i < 2; ++i) {
        assert_near(F[i].N, N, 1e-9 * N);
        assert_int_equal(F[i].contacts, 1);
    }
    wb_engine_destroy(&eng);
}

/* ---- law fidelity over a walk ----------------------------------------------- */

/* simbody-native's normal force, read back from its Hunt-Crossley element,
 * against the law at the penetration and rate it saw: <= 1e-6 RMS (a
 * native contact that is the law, to a millionth) over every sample of
 * 10 s of Table I and of Table II. */
static void simbody_native_law_fidelity(void **state)
{
    (void)state;
    const char *scen[2] = {"table1.ini", "table2.ini"};
    for (int k = 0; k < 2; ++k) {
        const char *sets[] = {"run.output_dt=0", "contact.friction=hollars"};
        const wb_desc d = load_scenario(scen[k], sets, 2);
        wb_fidelity F = {.law = &d.contact};
        wb_result r = run_engine(&d, &wb_engine_simbody_native, 0, 10.0, wb_fidelity_sample, &F);
        assert_false(r.fell);
        wb_result_free(&r);
        const double rms = wb_fidelity_rms(&F);
        print_message("%s: simbody-native normal force against the law: RMS %.3g, worst %.3g over %d samples\n",
                      scen[k], rms, F.worst, F.n);
        assert_true(F.n > 1000);
        assert_true(rms <= 1e-6);
    }
}

/* ---- gaits ------------------------------------------------------------------- */

/* Each mode at its default tolerance against the reference (simbody-native
 * against the reference with Hollars' friction, its own curve): step length
 * and period within 0.1 % on both tables, 10 s. */
static void gait_within(const wb_engine_ops *e, const char *scen, int hollars, double bar)
{
    const char *sets[] = {"contact.friction=hollars"};
    const wb_desc d = load_scenario(scen, sets, hollars);
    wb_result ref = run_engine(&d, &wb_engine_reference, 0, 10.0, NULL, NULL);
    wb_result r = run_engine(&d, e, 0, 10.0, NULL, NULL);
    assert_false(r.fell);
    assert_false(r.diverged);
    assert_int_equal(r.strikes, ref.strikes);
    const double eL = rel_diff(r.summary.step_length, ref.summary.step_length);
    const double eT = rel_diff(r.summary.step_period, ref.summary.step_period);
    print_message("%s on %s against the reference%s: L %.2e, T %.2e relative (%.2f s wall)\n", e->name, scen,
                  hollars ? " (hollars)" : "", eL, eT, r.wall_time);
    assert_true(eL < bar);
    assert_true(eT < bar);
    assert_true(rel_diff(r.summary.peak_normal, ref.summary.peak_normal) < 10 * bar);
    wb_result_free(&ref);
    wb_result_free(&r);
}

static void simbody_forced_walks_with_the_reference(void **state)
{
    (void)state;
    gait_within(&wb_engine_simbody_forced, "table1.ini", 0, 1e-3);
    gait_within(&wb_engine_simbody_forced, "table2.ini", 0, 1e-3);
    /* and with Hollars' curve in both */
    gait_within(&wb_engine_simbody_forced, "table1.ini", 1, 1e-3);
}

static void simbody_native_walks_with_the_reference(void **state)
{
    (void)state;
    gait_within(&wb_engine_simbody_native, "table1.ini", 1, 1e-3);
    gait_within(&wb_engine_simbody_native, "table2.ini", 1, 1e-3);
}

/* ---- events ------------------------------------------------------------------- */

/* The guards as Simbody event triggers (CPodes's root-finding: a copy of a
 * registered table with WB_ENGINE_LOCATES_EVENTS, located()) against the
 * run loop's linear interpolation between CPodes's steps (the registered
 * modes): per step, the largest differences of step length and period from
 * the tightly converged reference (same friction curve), and the cost. */
typedef struct event_cost {
    double dL, dT; /* worst per-step |L_k - L_ref,k|, |T_k - T_ref,k| [m], [s] */
    double cpu, realizations;
} event_cost;

static event_cost events_against(const wb_engine_ops *e, const wb_desc *d, double tol, const wb_result *ref)
{
    wb_desc dd = *d;
    wb_error err = {{0}};
    if (tol > 0) assert_int_equal(wb_desc_set_param(&dd, e->name, "tolerance", tol, "test", &err), WB_OK);
    wb_result r = run_engine(&dd, e, 0, 5.0, NULL, NULL);
    assert_false(r.fell);
    assert_int_equal(r.gait.nsteps, ref->gait.nsteps);
    event_cost c = {0, 0, r.cpu_time, 0};
    for (int k = 0; k < r.gait.nsteps; ++k) {
        c.dL = fmax(c.dL, fabs(r.gait.steps[k].length - ref->gait.steps[k].length));
        c.dT = fmax(c.dT, fabs(r.gait.steps[k].period - ref->gait.steps[k].period));
    }
    for (int k = 0; k < r.nstats; ++k)
        if (!strcmp(r.stats[k].name, "realizations")) c.realizations = r.stats[k].value;
    wb_result_free(&r);
    return c;
}

/* Mode e with its events located by Simbody: its table, with the flag
 * and a name of its own (its settings are addressed to that name). */
static wb_engine_ops located(const wb_engine_ops *e, const char *name)
{
    wb_engine_ops L = *e;
    L.name = name;
    L.summary = "events located by Simbody's triggers (CPodes root-finding)";
    L.flags |= WB_ENGINE_LOCATES_EVENTS;
    return L;
}

static void simbody_events_located_vs_interpolated(void **state)
{
    (void)state;
    const wb_engine_ops forced_located = located(&wb_engine_simbody_forced, "simbody-forced-located");
    const wb_engine_ops native_located = located(&wb_engine_simbody_native, "simbody-native-located");
    const wb_engine_ops *es[2][2] = {{&forced_located, &wb_engine_simbody_forced},
                                     {&native_located, &wb_engine_simbody_native}};
    for (int m = 0; m < 2; ++m) {
        const char *sets[] = {"contact.friction=hollars"};
        const wb_desc d = load_scenario("table1.ini", sets, m); /* native: its own curve */
        wb_desc dt = d;
        wb_error err = {{0}};
        assert_int_equal(wb_desc_set_param(&dt, "reference", "rtol", 1e-10, "test", &err), WB_OK);
        assert_int_equal(wb_desc_set_param(&dt, "reference", "atol", 1e-13, "test", &err), WB_OK);
        wb_result ref = run_engine(&dt, &wb_engine_reference, 0, 5.0, NULL, NULL);
        const double tols[2] = {0, 1e-10};
        for (int t = 0; t < 2; ++t) {
            event_cost c[2];
            for (int k = 0; k < 2; ++k) {
                c[k] = events_against(es[m][k], &d, tols[t], &ref);
                print_message("%-28s tol %-7s per-step worst |dL| %.2e m, |dT| %.2e s; cpu %.2f s, %.0f realizations\n",
                              es[m][k]->name, t ? "1e-10" : "default", c[k].dL, c[k].dT, c[k].cpu, c[k].realizations);
            }
            /* the interpolation errs less than the integrator itself: the
             * same per-step agreement (within a factor 2, well under the
             * bars), at a lower cost */
            assert_true(c[1].dL < 2 * c[0].dL + 1e-9 && c[1].dT < 2 * c[0].dT + 1e-9);
            assert_true(c[1].realizations < 0.8 * c[0].realizations);
            /* converged dynamics: both are the reference's to 1e-8 */
            if (t == 1) assert_true(c[0].dL < 1e-8 && c[0].dT < 1e-8 && c[1].dL < 1e-8 && c[1].dT < 1e-8);
        }
        wb_result_free(&ref);
    }
}

/* ---- the C++ boundary ------------------------------------------------------------ */

/* Simbody failing inside a hook -- its integrator on a NaN state
 * (advance), its stage check on a state realized too low (state, forces):
 * the fault hook -- becomes the engine's error, WB_ERR_SOLVER, with
 * Simbody's own message (CPodes's failure, StageTooLow's "Expected stage
 * to be at least ...") after the engine's name, and the process survives.
 * (That a run then ends "diverged" is the conformance suite's "library
 * fault".) */
static void simbody_exception_is_an_engine_error(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    const wb_engine_ops *es[2] = {&wb_engine_simbody_forced, &wb_engine_simbody_native};
    static const wb_engine_call calls[3] = {WB_CALL_ADVANCE, WB_CALL_STATE, WB_CALL_FORCES};
    static const char *const names[3] = {"advance", "state", "forces"};
    for (int k = 0; k < 2; ++k)
        for (int c = 0; c < 3; ++c) {
            wb_engine eng = create_engine(&d, es[k], 0, NULL, 0);
            wb_roles roles;
            const double q0[4] = {d.init.x0, d.init.y0, d.init.theta1, d.init.theta2};
            wb_roles_init(&roles, &d, q0);
            for (int i = 0; i < 10; ++i) step_engine(&eng, &roles, 10.0, NULL);
            wb_error err = {{0}};
            assert_int_equal(wb_engine_fault(&eng, calls[c], &err), WB_OK);
            int rc = WB_OK;
            for (int i = 0; i < 100 && rc == WB_OK; ++i) {
                wb_located ev;
                double t, q[4], qd[4];
                wb_foot_force F[2];
                rc = calls[c] == WB_CALL_ADVANCE ? wb_engine_advance(&eng, &roles, 10.0, &ev, &err)
                     : calls[c] == WB_CALL_STATE ? wb_engine_state(&eng, &t, q, qd, &err)
                                                 : wb_engine_forces(&eng, &roles, F, &err);
            }
            print_message("%s, Simbody failing in %s(): %.300s\n", es[k]->name, names[c], err.msg);
            assert_int_equal(rc, WB_ERR_SOLVER);
            char prefix[64];
            snprintf(prefix, sizeof prefix, "%s: Simbody: SimTK Exception thrown at ", es[k]->name);
            assert_true(strncmp(err.msg, prefix, strlen(prefix)) == 0);
            if (calls[c] != WB_CALL_ADVANCE) assert_non_null(strstr(err.msg, "Expected stage to be at least"));
            wb_engine_destroy(&eng);
        }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(simbody_free_flight_is_the_model),
        cmocka_unit_test(simbody_hunt_crossley_mapping),
        cmocka_unit_test(simbody_native_forces_at_start_follow_the_roles),
        cmocka_unit_test(simbody_native_law_fidelity),
        cmocka_unit_test(simbody_forced_walks_with_the_reference),
        cmocka_unit_test(simbody_native_walks_with_the_reference),
        cmocka_unit_test(simbody_events_located_vs_interpolated),
        cmocka_unit_test(simbody_exception_is_an_engine_error),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
