/* Tests of the MuJoCo engines (engines/mujoco) against the paper's model,
 * its law and the reference core. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "mujoco/mujoco_engine.h"
#include "mujoco/mujoco_probe.h"
#include "walkbench/reference.h"
#include "walkbench/law.h"
#include "walkbench/run.h"
#include "walkbench/walker.h"

/* Roles at Table I's start, with both feet loaded when both_loaded is set
 * (more contact samples for the force tests). */
static wb_roles start_roles(const wb_desc *d, int both_loaded)
{
    wb_roles roles;
    const double q0[4] = {d->init.x0, d->init.y0, d->init.theta1, d->init.theta2};
    wb_roles_init(&roles, d, q0);
    if (both_loaded) roles.role[1] = WB_STANCE;
    return roles;
}

/* ---- the model: coordinates, geometry, planarity ---------------------------- */

/* qpos is the paper's q from the start; the forced law sees, through
 * MuJoCo's kinematics (the foot geom's centre) and mj_jac, exactly
 * docs/model.md §3's penetration, rate and slip velocity.  (MuJoCo's mass
 * matrix against the paper's: the conformance suite's "mass matrix".) */
static void geometry_is_the_model(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_engine eng = create_engine(&d, &wb_engine_mujoco_forced, 1e-4, NULL, 0);
    double t, q[4], qd[4];
    engine_state(&eng, &t, q, qd);
    const double q0[4] = {d.init.x0, d.init.y0, d.init.theta1, d.init.theta2};
    const double qd0[4] = {d.init.vx0, d.init.vy0, d.init.omega1, d.init.omega2};
    for (int k = 0; k < 4; ++k) {
        assert_true(q[k] == q0[k]);
        assert_true(qd[k] == qd0[k]);
    }
    wb_roles roles = start_roles(&d, 1);
    int checked = 0;
    for (int k = 0; k < 3000; ++k) {
        step_engine(&eng, &roles, 1e9, NULL);
        engine_state(&eng, &t, q, qd);
        wb_foot_force F[2];
        engine_forces(&eng, &roles, F);
        const wb_pose pose = wb_walker_pose(&d, q);
        for (int i = 0; i < 2; ++i) {
            const wb_foot ft = wb_walker_foot(&d, &pose, i, qd);
            assert_near(F[i].delta, ft.delta, 1e-12);
            assert_near(F[i].delta_dot, ft.delta_dot, 1e-12);
            assert_near(F[i].vt, ft.vt, 1e-12);
            assert_near(F[i].cop[0], ft.x, 1e-12);
            if (F[i].delta > 0) {
                assert_near(F[i].N, wb_law_normal(&d.contact, ft.delta, ft.delta_dot, NULL, NULL), 1e-9);
                checked++;
            }
        }
    }
    assert_true(checked > 2000);
    wb_engine_destroy(&eng);
}

/* No degree of freedom leaves the plane: z and the tilt are exactly 0. */
static void planarity_over_10s(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    const wb_engine_ops *engines[] = {&wb_engine_mujoco_forced, &wb_engine_mujoco_native};
    for (int e = 0; e < 2; ++e) {
        wb_roles roles = start_roles(&d, 0);
        wb_engine eng = create_engine(&d, engines[e], 0, NULL, 0);
        double worst = 0.0, t = 0.0, q[4], qd[4];
        int n = 0;
        while (t < 10.0) {
            step_engine(&eng, &roles, 1e9, NULL);
            engine_state(&eng, &t, q, qd);
            if (n++ % 100 == 0) worst = fmax(worst, wb_engine_planarity(&eng));
        }
        wb_engine_destroy(&eng);
        print_message("%s: out of plane %g\n", engines[e]->name, worst);
        assert_true(worst == 0.0);
    }
}

/* ---- mujoco-forced ------------------------------------------------------------- */

static void forced_agrees_with_reference(void **state)
{
    (void)state;
    agrees_with_reference(&wb_engine_mujoco_forced);
}

/* The walker's linear momentum from the paper's coordinates. */
static void momentum(const wb_desc *d, const double q[4], const double qd[4], double P[2])
{
    const double mt = wb_desc_total_mass(d);
    P[0] = mt * qd[0];
    P[1] = mt * qd[1];
    for (int i = 0; i < 2; ++i) {
        const double mc = d->leg[i].m * d->leg[i].c;
        P[0] += mc * qd[2 + i] * cos(q[2 + i]);
        P[1] += mc * qd[2 + i] * sin(q[2 + i]);
    }
}

/* Over one Euler step the momentum changes by (F + W) h, F the contact
 * forces forces() reported before the step (the force the step applies), to
 * first order in h: the momentum is nonlinear in the reduced coordinates.
 * Returns the worst residual over the steps with contact, relative to
 * |F h|. */
static double momentum_residual(double h)
{
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_engine eng = create_engine(&d, &wb_engine_mujoco_forced, h, NULL, 0);
    wb_roles roles = start_roles(&d, 1);
    const double mt = wb_desc_total_mass(&d);
    const double W[2] = {mt * d.g * sin(d.gamma), -mt * d.g * cos(d.gamma)};
    double worst = 0.0, t = 0.0;
    while (t < 0.3) {
        double q0[4], qd0[4], q1[4], qd1[4], P0[2], P1[2];
        wb_foot_force F[2];
        engine_state(&eng, &t, q0, qd0);
        engine_forces(&eng, &roles, F);
        step_engine(&eng, &roles, 1e9, NULL);
        engine_state(&eng, &t, q1, qd1);
        momentum(&d, q0, qd0, P0);
        momentum(&d, q1, qd1, P1);
        const double Fx = F[0].f + F[1].f, Fy = F[0].N + F[1].N;
        if (!(Fy > 1.0)) continue;
        const double rx = P1[0] - P0[0] - (Fx + W[0]) * h, ry = P1[1] - P0[1] - (Fy + W[1]) * h;
        worst = fmax(worst, hypot(rx, ry) / (hypot(Fx, Fy) * h));
    }
    wb_engine_destroy(&eng);
    return worst;
}

static void forced_momentum_balance(void **state)
{
    (void)state;
    const double r1 = momentum_residual(1e-4), r2 = momentum_residual(5e-5);
    print_message("momentum residual / |F h|: %.3g at h = 1e-4, %.3g at 5e-5\n", r1, r2);
    assert_true(r1 < 0.05);
    assert_true(r2 < 0.6 * r1); /* first order */
}

/* What MuJoCo applied is what the engine reports: after an Euler step,
 * qfrc_passive (still the step's start) equals the generalized force of the
 * forces() reported before the step, applied at the foot's lowest point. */
static void forced_readback_is_imposed(void **state)
{
    (void)state;
    const char *const integrators[] = {"euler", "rk4"};
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    for (int k = 0; k < 2; ++k) {
        const char *params[] = {"integrator", integrators[k]};
        wb_engine eng = create_engine(&d, &wb_engine_mujoco_forced, 1e-4, params, 1);
        wb_roles roles = start_roles(&d, 1);
        double worst = 0.0;
        int n = 0;
        for (int s = 0; s < 3000; ++s) {
            wb_foot_force F[2];
            double t, q[4], qd[4];
            engine_state(&eng, &t, q, qd);
            engine_forces(&eng, &roles, F);
            step_engine(&eng, &roles, 1e9, NULL);
            if (k == 1) continue; /* RK4's qfrc_passive is its last stage's */
            double passive[4], constraint[4], q0[4], qd0[4], Q[4] = {0, 0, 0, 0};
            wb_mujoco_last_step(eng.content, passive, constraint, q0, qd0);
            const wb_pose pose = wb_walker_pose(&d, q0);
            for (int i = 0; i < 2; ++i) wb_walker_add_contact(&d, &pose, i, F[i].N, F[i].f, Q);
            for (int j = 0; j < 4; ++j) {
                assert_true(q0[j] == q[j]);
                worst = fmax(worst, fabs(passive[j] - Q[j]));
                assert_true(constraint[j] == 0.0);
            }
            n += F[0].N > 0 || F[1].N > 0;
        }
        if (k == 0) {
            print_message("forced: |qfrc_passive - J' F| worst %.3g N over %d loaded steps\n", worst, n);
            assert_true(n > 2000);
            assert_true(worst < 1e-10);
        }
        wb_engine_destroy(&eng);
    }
}

/* With c = 0 and mu = 0 the forced walker's energy drift shrinks with dt. */
static void forced_energy_drift_shrinks(void **state)
{
    (void)state;
    const char *sets[] = {"contact.c=0", "contact.mus=0", "contact.mud=0"};
    const wb_desc d = load_scenario("table1.ini", sets, 3);
    const double dts[3] = {4e-5, 2e-5, 1e-5};
    double drift[3];
    for (int k = 0; k < 3; ++k) drift[k] = energy_excursion(&d, &wb_engine_mujoco_forced, dts[k], 2.0, NULL);
    print_message("energy drift [J] at dt 4e-5, 2e-5, 1e-5: %.3g %.3g %.3g\n", drift[0], drift[1], drift[2]);
    assert_true(drift[1] < 0.6 * drift[0]);
    assert_true(drift[2] < 0.6 * drift[1]);
}

/* ---- the native modes ---------------------------------------------------------- */

/* Steps a native mode by hand for T s, with both feet loaded when
 * both_loaded is set, else with the roles of the start; over the
 * samples where the law carries more than 1 N, the RMS relative difference
 * of the read-back normal force from the law at the engine's own
 * penetration and rate, and the worst difference between qfrc_constraint
 * and the generalized force of the read-back force at its contact point. */
static void native_samples(const wb_desc *d, const wb_engine_ops *e, const char *const *params, int np,
                           double T, int both_loaded, double *rms, double *worst_readback, int *n)
{
    wb_roles roles = start_roles(d, both_loaded);
    wb_engine eng = create_engine(d, e, 1e-4, params, np);
    double sum_sq = 0.0, t = 0.0;
    *worst_readback = 0.0;
    *n = 0;
    while (t < T) {
        double q[4], qd[4];
        step_engine(&eng, &roles, 1e9, NULL);
        engine_state(&eng, &t, q, qd);
        wb_foot_force F[2];
        engine_forces(&eng, &roles, F);
        double passive[4], constraint[4], q0[4], qd0[4], Q[4] = {0, 0, 0, 0};
        wb_mujoco_last_step(eng.content, passive, constraint, q0, qd0);
        for (int i = 0; i < 2; ++i) {
            if (F[i].contacts == 0) continue;
            assert_int_equal(F[i].contacts, 1);
            /* at the contact point (the centre of pressure of one contact) */
            Q[0] += F[i].f;
            Q[1] += F[i].N;
            Q[2 + i] += (F[i].cop[0] - q0[0]) * F[i].N - (F[i].cop[1] - q0[1]) * F[i].f;
            const double law = wb_law_normal(&d->contact, F[i].delta, F[i].delta_dot, NULL, NULL);
            if (law > 1.0) {
                sum_sq += (F[i].N - law) * (F[i].N - law) / (law * law);
                (*n)++;
            }
        }
        for (int j = 0; j < 4; ++j) *worst_readback = fmax(*worst_readback, fabs(constraint[j] - Q[j]));
    }
    wb_engine_destroy(&eng);
    *rms = *n ? sqrt(sum_sq / *n) : NAN;
}

/* The harness's law fidelity (run.h's wb_fidelity) over a run. */
static double run_fidelity(const wb_desc *d, const wb_engine_ops *e, double T)
{
    wb_fidelity f = {.law = &d->contact};
    wb_result r = run_engine(d, e, 0, T, wb_fidelity_sample, &f);
    assert_false(r.fell);
    wb_result_free(&r);
    assert_true(f.n > 1000);
    return wb_fidelity_rms(&f);
}

/* The read-back force (mj_contactForce, turned into the world by the
 * contact frame) is what the constraint applied, and it is the law: to
 * MuJoCo's own approximations when frictionless (the a0 imp / diagApprox
 * term, about 1e-3 N, and imp (A - diagApprox)); within 2 % RMS with the
 * default pyramidal cone and no-slip solver at dt = 1e-4 while the stance
 * foot holds.  A sliding foot breaks it: two of the pyramid's four edges
 * (the out-of-plane pair) keep their share of the normal force and carry
 * no friction in X, the X pair's edges carry the slip's damping term
 * B mu |v_t| (both feet loaded from the start: the swing foot scuffs). */
static void native_force_is_the_law(void **state)
{
    (void)state;
    const char *sets[] = {"contact.mus=0", "contact.mud=0"};
    const wb_desc nofric = load_scenario("table1.ini", sets, 2);
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    double rms, worst;
    int n;
    native_samples(&nofric, &wb_engine_mujoco_native, NULL, 0, 0.5, 1, &rms, &worst, &n);
    print_message("frictionless, both feet: RMS %.3g over %d steps, |qfrc_constraint - J' F| %.3g\n", rms, n,
                  worst);
    assert_true(n > 1000);
    assert_true(rms < 1e-3);
    assert_true(worst < 1e-9);
    native_samples(&d, &wb_engine_mujoco_native, NULL, 0, 0.4, 0, &rms, &worst, &n);
    print_message("pyramidal, noslip, first stance: RMS %.3g over %d steps, |qfrc_constraint - J' F| %.3g\n",
                  rms, n, worst);
    assert_true(n > 1000);
    assert_true(rms < 0.02);
    assert_true(worst < 1e-9);
    native_samples(&d, &wb_engine_mujoco_native, NULL, 0, 1.0, 1, &rms, &worst, &n);
    print_message("pyramidal, noslip, both feet (the swing foot slides): RMS %.3g over %d steps\n", rms, n);
    assert_true(worst < 1e-9);
    assert_true(rms > 0.1);
    const char *ell[] = {"cone", "elliptic", "impratio", "5"};
    native_samples(&d, &wb_engine_mujoco_native, ell, 2, 0.4, 0, &rms, &worst, &n);
    print_message("elliptic, impratio 5, first stance: RMS %.3g over %d steps, |qfrc_constraint - J' F| %.3g\n",
                  rms, n, worst);
    assert_true(worst < 1e-9);
    /* native-fixed: the read-back is right; the law is followed near the
     * static penetration it was fitted at, not through the impacts */
    native_samples(&d, &wb_engine_mujoco_native_fixed, NULL, 0, 0.4, 0, &rms, &worst, &n);
    print_message("native-fixed, first stance: RMS %.3g over %d steps\n", rms, n);
    assert_true(worst < 1e-9);
    /* the harness's measure over a 10 s walk, at the default dt */
    const double fid = run_fidelity(&d, &wb_engine_mujoco_native, 10.0);
    const double fid_fixed = run_fidelity(&d, &wb_engine_mujoco_native_fixed, 10.0);
    print_message("over 10 s of Table I: mujoco-native %.4f RMS, mujoco-native-fixed %.4f RMS\n", fid, fid_fixed);
    assert_true(fid < 0.02);
    assert_true(fid_fixed > 0.1);
}

static void native_agrees_with_reference(void **state)
{
    (void)state;
    agrees_with_reference(&wb_engine_mujoco_native);
}

/* mujoco-native-fixed, one spring and damper from the static penetration:
 * it walks, with the impacts deeper and softer than Hertz (peak normal
 * force far below the reference's) and the step more than 1 % short. */
static void native_fixed_documented_failure(void **state)
{
    (void)state;
    fixed_spring_documented_failure(&wb_engine_mujoco_native_fixed);
}

/* The constant called name among c[0..n), or NaN. */
static double constant(const wb_native_const *c, int n, const char *name)
{
    for (int i = 0; i < n; ++i)
        if (!strcmp(c[i].name, name)) return c[i].value;
    return NAN;
}

/* native_constants reports the contact as built: mujoco-native-fixed's
 * foot solref is (-kp A, -kd A) with A its footN.normalisation, solimp
 * the mode's parameters, the options the mode's (elliptic, impratio 5 as
 * given); a direct solref given as is is reported as is; mujoco-default's
 * is MuJoCo's default (0.02, 1) (mjmodel.h); mujoco-forced reports none. */
static void native_constants_are_the_models(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    const wb_engine_ops *e = &wb_engine_mujoco_native_fixed;
    const char *prm[] = {"kp", "31415.93", "kd", "171.8282", "cone", "elliptic", "impratio", "5", "dmin", "0.002"};
    wb_engine c = create_engine(&d, e, 2e-4, prm, 5);
    wb_native_const k[64];
    const int n = wb_engine_native_constants(&c, k, 64);
    assert_true(n >= 4 + 2 * 11);
    assert_true(constant(k, n, "opt.timestep") == 2e-4);
    assert_true(constant(k, n, "opt.cone") == 1 && constant(k, n, "opt.impratio") == 5);
    assert_true(constant(k, n, "opt.noslip_iterations") == 10);
    for (int i = 0; i < 2; ++i) {
        char nm[32];
        snprintf(nm, sizeof nm, "foot%d.normalisation", i + 1);
        const double A = constant(k, n, nm);
        assert_true(A > 0);
        snprintf(nm, sizeof nm, "foot%d.solref[0]", i + 1);
        assert_true(constant(k, n, nm) == -31415.93 * A);
        snprintf(nm, sizeof nm, "foot%d.solref[1]", i + 1);
        assert_true(constant(k, n, nm) == -171.8282 * A);
        snprintf(nm, sizeof nm, "foot%d.solimp[0]", i + 1);
        assert_true(constant(k, n, nm) == 0.002);
        snprintf(nm, sizeof nm, "foot%d.priority", i + 1);
        assert_true(constant(k, n, nm) == 1);
        snprintf(nm, sizeof nm, "foot%d.friction[0]", i + 1);
        assert_true(constant(k, n, nm) == d.contact.mud);
    }
    wb_engine_destroy(&c);
    const char *raw[] = {"solref0", "-1234.5", "solref1", "-6.75"};
    c = create_engine(&d, e, 0, raw, 2);
    const int m = wb_engine_native_constants(&c, k, 64);
    assert_true(constant(k, m, "foot2.solref[0]") == -1234.5 && constant(k, m, "foot2.solref[1]") == -6.75);
    wb_engine_destroy(&c);
    c = create_engine(&d, &wb_engine_mujoco_default, 0, NULL, 0);
    const int nd = wb_engine_native_constants(&c, k, 64);
    assert_true(constant(k, nd, "foot1.solref[0]") == 0.02 && constant(k, nd, "foot1.solref[1]") == 1);
    assert_true(isnan(constant(k, nd, "foot1.normalisation")));
    wb_engine_destroy(&c);
    c = create_engine(&d, &wb_engine_mujoco_forced, 0, NULL, 0);
    assert_int_equal(wb_engine_native_constants(&c, k, 64), 0);
    wb_engine_destroy(&c);
}

/* The exported MJCF carries the spring and damper asked for (mujoco#1739,
 * #1741: N/m to solref): loaded by mj_loadXML from the file
 * (mujoco-mjcf-native-fixed), MuJoCo's own model holds the file's solref
 * (-kp A, -kd A), A MuJoCo's normalisation of the loaded model's contact
 * row (mujoco_model.c's derivation), and MuJoCo's own contact force, read
 * back through mj_contactForce while both feet are held loaded with no
 * friction, is that spring and damper, kp delta + kd delta_dot, at the
 * penetration and rate MuJoCo saw: to MuJoCo's own approximations, the
 * a0 imp / diagApprox term (about 1e-3 N) and imp (A - diagApprox) with
 * imp = 1e-4, so within 1e-3 RMS of the force over the samples carrying
 * more than 1 N.  A file whose solref were the stiffness itself (the
 * usual mistake: solref = -kp) would be off by the factor 1/A, here ~26. */
static void exported_solref_is_the_spring(void **state)
{
    (void)state;
    const char *sets[] = {"contact.mus=0", "contact.mud=0"};
    const wb_desc d = load_scenario("table1.ini", sets, 2);
    const double kp = 31415.93, kd = 171.8282;
    const char *prm[] = {"kp", "31415.93", "kd", "171.8282"};
    wb_engine c = create_engine(&d, &wb_engine_mujoco_mjcf_native_fixed, 1e-4, prm, 2);
    wb_native_const k[64];
    const int n = wb_engine_native_constants(&c, k, 64);
    for (int i = 0; i < 2; ++i) {
        char nm[32];
        snprintf(nm, sizeof nm, "foot%d.normalisation", i + 1);
        const double A = constant(k, n, nm);
        assert_true(A > 0 && fabs(1 / A - 1) > 1); /* a factor far from 1: the test can tell */
        snprintf(nm, sizeof nm, "foot%d.solref[0]", i + 1);
        assert_true(constant(k, n, nm) == -kp * A);
        snprintf(nm, sizeof nm, "foot%d.solref[1]", i + 1);
        assert_true(constant(k, n, nm) == -kd * A);
    }
    wb_roles roles = start_roles(&d, 1);
    double t = 0, sum_sq = 0;
    int samples = 0;
    while (t < 0.3) {
        double q[4], qd[4];
        step_engine(&c, &roles, 1e9, NULL);
        engine_state(&c, &t, q, qd);
        wb_foot_force F[2];
        engine_forces(&c, &roles, F);
        for (int i = 0; i < 2; ++i) {
            const double spring = kp * F[i].delta + kd * F[i].delta_dot;
            if (F[i].contacts == 0 || spring < 1.0) continue;
            sum_sq += (F[i].N - spring) * (F[i].N - spring) / (spring * spring);
            samples++;
        }
    }
    wb_engine_destroy(&c);
    const double rms = sqrt(sum_sq / samples);
    print_message("exported solref: MuJoCo's force vs kp delta + kd delta_dot, RMS %.3g over %d samples\n", rms,
                  samples);
    assert_true(samples > 1000);
    assert_true(rms < 1e-3);
}

/* mujoco-default walks Table I (its verdict, whatever its figures). */
static void default_walks_table1(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_result r = run_engine(&d, &wb_engine_mujoco_default, 0, 10.0, NULL, NULL);
    print_message("mujoco-default on Table I: %s, %d heel strikes in 10 s\n",
                  r.fell ? "fell" : r.diverged ? "diverged" : "walks", r.strikes);
    assert_true(!r.fell && !r.diverged && r.strikes >= 20);
    wb_result_free(&r);
}

/* ---- errors: MuJoCo's messages, never an exit -------------------------------------- */

static void bad_model_is_an_error_not_an_exit(void **state)
{
    (void)state;
    /* an impossible foot: a point foot is a sphere of size 0 to MuJoCo */
    const char *sets[] = {"model.r=0"};
    const wb_desc d = load_scenario("table1.ini", sets, 1);
    wb_engine eng;
    wb_error err = {{0}};
    assert_int_equal(wb_engine_create(&wb_engine_mujoco_native, &d, NULL, &eng, &err), WB_ERR_INPUT);
    print_message("%s\n", err.msg);
    assert_non_null(strstr(err.msg, "mujoco-native: MuJoCo cannot build this walker"));
    assert_non_null(strstr(err.msg, "sizes must be positive in object 'foot1'"));
    assert_null(strchr(err.msg, '\n'));
    /* an mju_error inside MuJoCo (its own stack check, made to fire by the
     * fault hook; the conformance suite runs it in every hook) comes back
     * as the hook's failure with MuJoCo's message */
    const wb_desc t1 = load_scenario("table1.ini", NULL, 0);
    eng = create_engine(&t1, &wb_engine_mujoco_forced, 0, NULL, 0);
    assert_int_equal(wb_engine_fault(&eng, WB_CALL_FORCES, &err), WB_OK);
    wb_roles roles = start_roles(&t1, 0);
    wb_foot_force F[2];
    assert_int_equal(wb_engine_forces(&eng, &roles, F, &err), WB_ERR_SOLVER);
    assert_string_equal(err.msg, "MuJoCo error: Stack overflow");
    wb_engine_destroy(&eng);
    /* MuJoCo resets a state it finds bad (and only warns): a failure.  A
     * rate of 1e11 rad/s is past what a description may hold (desc.h's
     * WB_INITIAL_RATE_MAX), so it is set here as the loader never would:
     * what MuJoCo does with such a state is under test */
    wb_desc df = t1;
    df.init.omega1 = 1e11;
    wb_result r = run_engine(&df, &wb_engine_mujoco_forced, 0, 0.01, NULL, NULL);
    assert_true(r.diverged);
    assert_non_null(strstr(r.diverge_reason, "bad qvel"));
    wb_result_free(&r);
    /* and the engine still works after all of this */
    wb_result ok = run_engine(&t1, &wb_engine_mujoco_native, 0, 1.0, NULL, NULL);
    assert_false(ok.diverged);
    assert_true(ok.strikes >= 2);
    wb_result_free(&ok);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(geometry_is_the_model),
        cmocka_unit_test(planarity_over_10s),
        cmocka_unit_test(forced_agrees_with_reference),
        cmocka_unit_test(forced_momentum_balance),
        cmocka_unit_test(forced_readback_is_imposed),
        cmocka_unit_test(forced_energy_drift_shrinks),
        cmocka_unit_test(native_force_is_the_law),
        cmocka_unit_test(native_agrees_with_reference),
        cmocka_unit_test(native_fixed_documented_failure),
        cmocka_unit_test(native_constants_are_the_models),
        cmocka_unit_test(exported_solref_is_the_spring),
        cmocka_unit_test(default_walks_table1),
        cmocka_unit_test(bad_model_is_an_error_not_an_exit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
