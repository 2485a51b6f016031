/* The conformance suite: every property an engine mode promises, checked on
 * every engine in the registry (engines.h's wb_engine_at), selected by the
 * mode and flags its wb_engine_ops table declares.  A new engine is covered
 * as soon as it is registered: there is no line of test code per engine.
 *
 * One cmocka test per (engine, property), named "ENGINE: property".  A
 * property that does not apply to a mode is still listed, as a skipped test
 * that prints why (the reasons are in `excluded_*` below), never dropped
 * silently.  `test_conformance PATTERN` runs only the tests whose name
 * matches cmocka's glob PATTERN (e.g. "ode-*", "*: energy drift").
 *
 * Everything runs Table I (scenarios/table1.ini) for a few simulated
 * seconds, so the suite stays short (docs/testing.md gives its time).
 */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "engines.h"
#include "walkbench/reference.h"
#include "walkbench/geometry.h"
#include "walkbench/law.h"
#include "walkbench/walker.h"

/* Simulated time of the walks [s]: Table I's steps last ~0.45 s, so every
 * walk holds several heel strikes, lift-offs and double supports. */
#define WALK_T 3.0    /* planarity, the forces() contract */
#define ENERGY_T 1.0  /* energy drift (see energy_drift) */
#define AGREE_T 5.0   /* agreement with the reference */
#define DETERM_T 2.0  /* determinism */

/* How closely an engine's reported contact geometry (centre of pressure,
 * penetration) must match the state's [m].  A rigid-body engine's legs are
 * two bodies held by a hinge, and q is read from them (the hip from leg 1's
 * body), so the hinge's error separates leg 2's foot computed from its own
 * body from the one computed from q: measured up to 1.7e-8 m in the forced
 * modes and 4.3e-7 m in the native ones (the contact rows load the hinge in
 * the same solve), round-off in the reduced-coordinate multibody.  1e-6 m
 * is 1e-5 of the foot radius and a tenth of how far a rolling foot's
 * contact point moves in one forced step: geometry from the wrong state
 * shows. */
#define GEOMETRY_TOL 1e-6

static int is_law_mode(const wb_engine_ops *e)
{
    /* the modes whose forces() is the paper's law at the current state */
    return e->mode == WB_MODE_REFERENCE || e->mode == WB_MODE_FORCED || e->mode == WB_MODE_IMPLICIT;
}

static int has_own_contact(const wb_engine_ops *e)
{
    /* modes whose contact is the engine's own, not the law */
    return e->mode == WB_MODE_NATIVE_FIXED || e->mode == WB_MODE_DEFAULT;
}

/* The round-off of an engine's state [m, rad, m/s, rad/s]: double's
 * (dbl, the property's own bound), or a single-precision library's
 * (WB_ENGINE_SINGLE_PRECISION: Box2D's float).  Float keeps 24 bits: a
 * number of magnitude up to 4 (every state here) is rounded by up to
 * 2^-22 = 2.4e-7, and a reading composes two such roundings (a body's
 * centre of mass, and its angle or rate times a lever of at most 1 m):
 * 1e-6 bounds it with a margin of 2. */
static double state_roundoff(const wb_engine_ops *e, double dbl)
{
    return (e->flags & WB_ENGINE_SINGLE_PRECISION) ? 1e-6 : dbl;
}

/* Table I, and its roles at the initial state into *roles. */
static wb_desc table1_at_start(wb_roles *roles)
{
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    const double q[4] = {d.init.x0, d.init.y0, d.init.theta1, d.init.theta2};
    wb_roles_init(roles, &d, q);
    return d;
}

/* ---- a walk driven by hand, to see the engine's content ------------------- */

typedef void (*walk_fn)(void *user, const wb_engine *e, const wb_roles *roles, double t, const double q[4]);

/* Walks d on e at its default parameters for T seconds with the role
 * machine, calling fn at t = 0 and after every step's crossings (applied at
 * the step's end: the roles, not the event times, matter here).  Checks the
 * state() contract on the way: time increases and never passes t_stop, q
 * and qd are finite.  Returns the number of heel strikes. */
static int walk(const wb_desc *d, const wb_engine_ops *e, double T, walk_fn fn, void *user)
{
    wb_engine eng = create_engine(d, e, 0, NULL, 0);
    double t, q[4], qd[4], g0[WB_NGUARDS], g1[WB_NGUARDS];
    engine_state(&eng, &t, q, qd);
    assert_true(t == 0.0);
    wb_roles roles;
    wb_roles_init(&roles, d, q);
    wb_guards(d, &roles, t, q, g0);
    fn(user, &eng, &roles, t, q);
    int strikes = 0;
    while (t < T) {
        wb_located ev = {0};
        const double t0 = t;
        step_engine(&eng, &roles, T, &ev);
        engine_state(&eng, &t, q, qd);
        assert_true(t > t0 && t <= T + 1e-12);
        for (int k = 0; k < 4; ++k) assert_true(isfinite(q[k]) && isfinite(qd[k]));
        wb_guards(d, &roles, t, q, g1);
        for (int k = 0; k < WB_NGUARDS; ++k) {
            int dir = 0;
            if (e->flags & WB_ENGINE_LOCATES_EVENTS) {
                for (int j = 0; j < ev.n; ++j)
                    if (ev.guard[j] == k) dir = ev.dir[j];
            } else {
                dir = (g0[k] < 0.0 && g1[k] >= 0.0) ? 1 : (g0[k] > 0.0 && g1[k] <= 0.0) ? -1 : 0;
            }
            if (dir) strikes += wb_roles_cross(d, &roles, k, dir, t, q, NULL) == WB_EV_HEEL_STRIKE;
        }
        wb_guards(d, &roles, t, q, g0);
        fn(user, &eng, &roles, t, q);
    }
    wb_engine_destroy(&eng);
    return strikes;
}

/* ---- planarity ------------------------------------------------------------ */

static void watch_planarity(void *user, const wb_engine *e, const wb_roles *roles, double t, const double q[4])
{
    (void)roles, (void)t, (void)q;
    double *worst = user;
    *worst = fmax(*worst, wb_engine_planarity(e));
}

/* The walk stays in the plane.  An engine with 3-D bodies reports their
 * largest |z| and out-of-plane tilt (its `planarity` hook); nothing in the
 * walker's loads or constraints leaves the plane, so only round-off may:
 * below 1e-9 (m or rad) over the walk.  An engine with no 3-D state (no
 * hook: the wrapper's 0) is planar by construction; its contract is a
 * finite planar q, which walk() checks at every step. */
static void planarity(void **state)
{
    const wb_engine_ops *e = *state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    double worst = 0.0;
    const int strikes = walk(&d, e, WALK_T, watch_planarity, &worst);
    print_message("%s: %d heel strikes, out-of-plane excursion %.3g\n", e->name, strikes, worst);
    assert_true(strikes >= 4);
    assert_true(worst < 1e-9);
}

/* ---- the forces() contract ------------------------------------------------ */

typedef struct contract {
    const wb_desc *d;
    int samples, loaded;
    double worst_cop, worst_cone, worst_delta;
    double q_prev[4]; /* the state at the last step's start */
} contract;

/* How far the engine's centre of pressure and penetration of foot i lie
 * from those of state q (0 where they are within the foot's reach). */
static void foot_offsets(const wb_desc *d, int i, const double q[4], const wb_foot_force *f, double *cop,
                         double *delta)
{
    double x_low;
    const double dq = wb_foot_penetration(d, i, q, &x_low);
    /* on the part of the round foot that is in the ground, whose chord
     * reaches sqrt(2 r delta) either side of the lowest point */
    const double reach = f->contacts ? sqrt(2 * d->leg[i].r * fmax(0.0, fmax(dq, f->delta))) : 0.0;
    *cop = fmax(0.0, fabs(f->cop[0] - x_low) - reach);
    *delta = fabs(f->delta - dq);
}

static void watch_forces(void *user, const wb_engine *eng, const wb_roles *roles, double t, const double q[4])
{
    contract *C = user;
    const wb_engine_ops *e = eng->ops;
    wb_foot_force F[2];
    engine_forces(eng, roles, F);
    if (C->samples++ == 0) memcpy(C->q_prev, q, sizeof C->q_prev);
    for (int i = 0; i < 2; ++i) {
        const wb_foot_force *f = &F[i];
        if (!(isfinite(f->N) && isfinite(f->f) && isfinite(f->delta) && isfinite(f->delta_dot) &&
              isfinite(f->vt) && isfinite(f->cop[0]) && isfinite(f->cop[1]))) {
            print_error("%s, t = %.6f, leg %d: a non-finite force or geometry\n", e->name, t, i + 1);
            fail();
        }
        /* the ground pushes and never pulls */
        if (!(f->N >= 0.0)) {
            print_error("%s, t = %.6f, leg %d: N = %.17g < 0\n", e->name, t, i + 1, f->N);
            fail();
        }
        /* an unloaded foot (a swing leg not yet ready) carries nothing */
        if (!wb_roles_loaded(roles, i) && (f->N != 0.0 || f->f != 0.0 || f->contacts != 0)) {
            print_error("%s, t = %.6f, leg %d unloaded (swing, not ready): N = %.6g, f = %.6g, contacts = %d\n",
                        e->name, t, i + 1, f->N, f->f, f->contacts);
            fail();
        }
        /* a force needs a contact point; in the law's modes a contact point
         * carries force (the law's N > 0 is what makes it a contact) */
        if ((f->N > 0.0 && f->contacts < 1) || (is_law_mode(e) && (f->contacts > 0) != (f->N > 0.0))) {
            print_error("%s, t = %.6f, leg %d: N = %.6g with %d contacts\n", e->name, t, i + 1, f->N, f->contacts);
            fail();
        }
        /* friction within the law's cone, |f| <= mus N (the law's |mu(v)|
         * peaks at mus); asserted by forces_contract() in the law's modes */
        C->worst_cone = fmax(C->worst_cone, fabs(f->f) - C->d->contact.mus * f->N);
        /* the geometry is the state's: the law modes' of the state now (an
         * implicit mode reads back the last step's force with the step's
         * end geometry); a fixed-step native mode reads back the last
         * step, whose contact the engine built from the step's start
         * (engine.h), so that state's; an adaptive engine's contact is a
         * force of its state, like the law, so the state now's
         * (simbody-native) */
        double cop, delta;
        const int now = is_law_mode(e) || (e->flags & WB_ENGINE_ADAPTIVE);
        foot_offsets(C->d, i, now ? q : C->q_prev, f, &cop, &delta);
        C->worst_cop = fmax(C->worst_cop, cop);
        C->worst_delta = fmax(C->worst_delta, delta);
        if (cop > GEOMETRY_TOL || delta > GEOMETRY_TOL) {
            print_error("%s, t = %.6f, leg %d: cop %.3g m beyond the foot's reach, penetration %.3g m off the "
                        "state's (%d contacts)\n", e->name, t, i + 1, cop, delta, f->contacts);
            fail();
        }
        C->loaded += f->N > 0.0;
    }
    memcpy(C->q_prev, q, sizeof C->q_prev);
}

/* For every engine, along a walk, with the roles of the walk: N >= 0;
 * unloaded feet carry zero force and no contact; N > 0 only with a contact
 * point (in the law's modes: contacts > 0 iff N > 0); |f| <= mus N; the
 * centre of pressure within the foot's reach of its lowest point, and the
 * penetration the state's, both to GEOMETRY_TOL. */
static void forces_contract(void **state)
{
    const wb_engine_ops *e = *state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    contract C = {.d = &d, .worst_cone = -INFINITY};
    walk(&d, e, WALK_T, watch_forces, &C);
    print_message("%s: %d samples, %d loaded feet; worst cop beyond reach %.3g m, penetration off %.3g m, "
                  "|f| - mus N %.3g N\n", e->name, C.samples, C.loaded, C.worst_cop, C.worst_delta, C.worst_cone);
    assert_true(C.loaded > C.samples / 2); /* the stance phases were seen */
    /* The law's modes meet the cone by construction (f = mu(v) N): to
     * round-off, 1e-9 N on forces of order 10 N.  A native mode's friction
     * is its solver's own Coulomb model, given mud = 0.4, and is only
     * reported: both libraries bound a friction row by a normal force that
     * is not the final one.  ODE's Dantzig LCP sets a friction row's
     * bound from the normal force when the row enters, and later pivots
     * still move that force: at a toe-off ode-native reads back |f| =
     * 0.59 N with N = 0.84 N.  Bullet's sequential impulses skip a
     * friction row in an iteration whose normal impulse is zero, keeping its
     * earlier impulse: at the first step of a heel strike bullet-native
     * reads back N = 0 with 0.27 N of friction.  (Measured at the default
     * dt; impulses below 3e-4 N s, invisible in the gait.)  A
     * single-precision library's forces are float's: 2^-24 of forces up to
     * 500 N is 3e-5 N, and box2d-implicit's friction, the law's mu times
     * the N its step gives, is iterated to 1e-5 of itself: 1e-4 N. */
    if (is_law_mode(e)) assert_true(C.worst_cone <= ((e->flags & WB_ENGINE_SINGLE_PRECISION) ? 1e-4 : 1e-9));
}

/* The forces at t = 0, before any step, for the roles of t = 0.  Every
 * engine is built in the description's initial state, so it sees the
 * reference's geometry (penetration, its rate, the slip velocity) to the
 * round-off of building bodies from q: 1e-9 (m, m/s); a single-precision
 * library's, state_roundoff.  A law mode's forces
 * are then the law's (a forced mode once reported zero force before its
 * first step): N and f within 1 % of the reference's.  A native mode's
 * contract before the first step is its own contact model at that state
 * (engine.h), which the law need not be
 * (native-fixed's spring gives 20.4 N where the law gives 18.5 N), so only
 * the geometry and the contract of forces_contract() are asked of it. */
static void forces_at_t0(void **state)
{
    const wb_engine_ops *e = *state;
    wb_roles roles;
    const wb_desc d = table1_at_start(&roles);
    wb_engine ref = create_engine(&d, &wb_engine_reference, 0, NULL, 0);
    wb_engine eng = create_engine(&d, e, 0, NULL, 0);
    wb_foot_force R[2], F[2];
    engine_forces(&ref, &roles, R);
    engine_forces(&eng, &roles, F);
    int loaded = 0;
    for (int i = 0; i < 2; ++i) {
        print_message("%s leg %d at t = 0: N %.6g (reference %.6g), f %.6g (%.6g), delta %.6g (%.6g)\n", e->name,
                      i + 1, F[i].N, R[i].N, F[i].f, R[i].f, F[i].delta, R[i].delta);
        if (!wb_roles_loaded(&roles, i)) continue;
        loaded++;
        const double eps = state_roundoff(e, 1e-9);
        assert_near(F[i].delta, R[i].delta, eps);
        assert_near(F[i].delta_dot, R[i].delta_dot, eps);
        assert_near(F[i].vt, R[i].vt, eps);
        if (is_law_mode(e)) {
            assert_near(F[i].N, R[i].N, 0.01 * R[i].N);
            assert_near(F[i].f, R[i].f, 0.01 * fabs(R[i].f));
            assert_int_equal(F[i].contacts, R[i].contacts);
        }
    }
    assert_true(loaded > 0); /* Table I starts in single support */
    wb_engine_destroy(&eng);
    wb_engine_destroy(&ref);
}

/* ---- energy with c = 0 and mu = 0 ----------------------------------------- */

/* With no damping and no friction the law is conservative: the total energy
 * (kinetic, gravity, and the feet's elastic (2/5) k delta^5/2) is an
 * invariant of the model, and what an engine loses or gains is its
 * integrator's error.  No fixed bound says how large that may be, but it
 * must vanish as the engine refines: a fixed-step engine's excursion must
 * shrink at each halving of dt at least like a first-order method (to
 * below 0.6 of the coarser one's, 0.5 being exactly first order), from half
 * its default dt; an adaptive engine's when its tolerances are made 100
 * times tighter (at least tenfold smaller: its error follows the tolerance
 * about linearly).
 *
 * Over ENERGY_T = 1 s: the frictionless walker slips and falls at 0.26 s (a
 * verdict, not an end: energy_excursion carries on), and 0.74 s of sliding
 * contact follow.  Over 2 s that sliding gets sensitive enough to the step
 * that runs at different dt part ways: a native mode makes 3 heel strikes
 * from its default dt to an eighth of it, 2 below, and its excursion does
 * not shrink across that range (1.08, 1.32, 1.38 J at dt/2, /4, /8).
 *
 * A single-precision library (WB_ENGINE_SINGLE_PRECISION) adds its own
 * error, which grows as dt shrinks (more steps, each rounding its position
 * increment h v, ~1e-5 m, to float's 24 bits of a coordinate of ~0.3 m:
 * 1e-3 of it) and parts the sliding runs the same way: box2d-forced gives
 * 0.0202, 0.0120, 0.00475 J where the double-precision forced modes give
 * 0.0194, 0.0097, 0.0049 J.  Its excursion must shrink at least like a
 * first-order method over the two halvings together (below 0.36 = 0.6^2),
 * not at each. */
static void energy_drift(void **state)
{
    const wb_engine_ops *e = *state;
    const char *sets[] = {"contact.c=0", "contact.mus=0", "contact.mud=0"};
    const wb_desc d = load_scenario("table1.ini", sets, 3);
    double E0, drift[3];
    if (e->flags & WB_ENGINE_ADAPTIVE) {
        drift[0] = energy_excursion(&d, e, 0, ENERGY_T, &E0);
        wb_desc tight = d;
        wb_error err = {{0}};
        const char *tols[] = {"rtol", "atol"};
        for (int k = 0; k < 2; ++k) {
            const int i = wb_param_index(e, tols[k]);
            assert_int_equal(wb_desc_set_param(&tight, e->name, tols[k], e->params[i].def / 100, "test", &err),
                             WB_OK);
        }
        drift[1] = energy_excursion(&tight, e, 0, ENERGY_T, NULL);
        print_message("%s: energy excursion over %g s (E0 = %.6g J) at the default tolerances %.3g J, "
                      "100 times tighter %.3g J\n", e->name, ENERGY_T, E0, drift[0], drift[1]);
        assert_true(drift[1] < 0.1 * drift[0]);
        return;
    }
    const double dt = wb_engine_default_dt(e) / 2;
    for (int k = 0; k < 3; ++k) drift[k] = energy_excursion(&d, e, dt / (1 << k), ENERGY_T, &E0);
    print_message("%s: energy excursion over %g s (E0 = %.6g J) at dt %.3g, %.3g, %.3g: %.3g %.3g %.3g J\n",
                  e->name, ENERGY_T, E0, dt, dt / 2, dt / 4, drift[0], drift[1], drift[2]);
    if (e->flags & WB_ENGINE_SINGLE_PRECISION) {
        assert_true(drift[2] < 0.36 * drift[0]);
        return;
    }
    assert_true(drift[1] < 0.6 * drift[0]);
    assert_true(drift[2] < 0.6 * drift[1]);
}

/* ---- agreement with the reference at a fine dt ---------------------------- */

/* The worst relative differences, step by step, of run r's step lengths,
 * periods and peak normal forces from ref's, over the steps both have. */
typedef struct step_errors {
    int n;
    double L, T, N;
} step_errors;

static step_errors against(const wb_result *r, const wb_result *ref)
{
    step_errors w = {r->gait.nsteps < ref->gait.nsteps ? r->gait.nsteps : ref->gait.nsteps, 0, 0, 0};
    for (int k = 0; k < w.n; ++k) {
        const wb_step *a = &r->gait.steps[k], *b = &ref->gait.steps[k];
        w.L = fmax(w.L, rel_diff(a->length, b->length));
        w.T = fmax(w.T, rel_diff(a->period, b->period));
        w.N = fmax(w.N, rel_diff(fmax(a->peak_normal[0], a->peak_normal[1]),
                                 fmax(b->peak_normal[0], b->peak_normal[1])));
    }
    return w;
}

/* At a quarter of its default dt a law-following engine must walk the
 * reference's gait: every complete step's length and period within 1 % and
 * its peak normal force within 5 % (agrees_with_reference's bars, met at the
 * default dt already), and the same number of heel strikes.  Step by step
 * rather than a steady-gait summary, so the walk's transient is compared
 * too and no steady state need be reached in the few seconds.  And the
 * refinement must be a convergence: each worst error at dt/4 below half the
 * one at the default dt (a first-order engine divides it by 4; half leaves
 * room for the reference's own error and the sampling of the peaks).  An
 * adaptive engine other than the reference is held to the bars at its
 * default tolerances. */
static void agrees_at_fine_dt(void **state)
{
    const wb_engine_ops *e = *state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_result ref = run_engine(&d, &wb_engine_reference, 0, AGREE_T, NULL, NULL);
    /* an adaptive engine has no dt: it is run to its tolerances, once */
    const double dt = wb_engine_default_dt(e);
    wb_result fine = run_engine(&d, e, dt / 4, AGREE_T, NULL, NULL);
    assert_false(fine.fell || fine.diverged);
    const step_errors f = against(&fine, &ref);
    print_message("%s against the reference over %d steps, worst L, T, peak N: %.3f %%, %.3f %%, %.3f %% at dt %.3g\n",
                  e->name, f.n, 100 * f.L, 100 * f.T, 100 * f.N, dt / 4);
    assert_int_equal(fine.strikes, ref.strikes);
    assert_true(f.n >= 8);
    assert_true(f.L < 0.01 && f.T < 0.01 && f.N < 0.05);
    if (dt > 0) {
        wb_result coarse = run_engine(&d, e, dt, AGREE_T, NULL, NULL);
        const step_errors c = against(&coarse, &ref);
        print_message("%s at its default dt %.3g: %.3f %%, %.3f %%, %.3f %%\n", e->name, dt, 100 * c.L, 100 * c.T,
                      100 * c.N);
        assert_true(f.L < 0.5 * c.L && f.T < 0.5 * c.T && f.N < 0.5 * c.N);
        wb_result_free(&coarse);
    }
    wb_result_free(&ref);
    wb_result_free(&fine);
}

/* ---- determinism ---------------------------------------------------------- */

static int same_bits(double a, double b)
{
    return memcmp(&a, &b, sizeof a) == 0;
}

/* Two runs of the same description give the same results bit for bit:
 * nothing may depend on addresses, uninitialised memory, the clock or state
 * left by an earlier instance.  The second run follows the first in the same
 * process, as in a sweep. */
static void deterministic(void **state)
{
    const wb_engine_ops *e = *state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_result a = run_engine(&d, e, 0, DETERM_T, NULL, NULL);
    wb_result b = run_engine(&d, e, 0, DETERM_T, NULL, NULL);
    assert_int_equal(a.strikes, b.strikes);
    assert_int_equal(a.gait.nsteps, b.gait.nsteps);
    assert_int_equal(a.engine_steps, b.engine_steps);
    assert_true(a.strikes >= 4);
    for (int k = 0; k < a.gait.nsteps; ++k) {
        const wb_step *x = &a.gait.steps[k], *y = &b.gait.steps[k];
        const int same = x->leg == y->leg && x->slipped == y->slipped && same_bits(x->t, y->t) &&
                         same_bits(x->length, y->length) && same_bits(x->period, y->period) &&
                         same_bits(x->double_support, y->double_support) &&
                         same_bits(x->peak_normal[0], y->peak_normal[0]) &&
                         same_bits(x->peak_normal[1], y->peak_normal[1]) &&
                         same_bits(x->peak_friction[0], y->peak_friction[0]) &&
                         same_bits(x->peak_friction[1], y->peak_friction[1]);
        if (!same) {
            print_error("%s: step %d differs between two runs: L %.17g / %.17g, T %.17g / %.17g\n", e->name, k,
                        x->length, y->length, x->period, y->period);
            fail();
        }
    }
    for (int k = 0; k < 4; ++k)
        assert_true(same_bits(a.final_q[k], b.final_q[k]) && same_bits(a.final_qd[k], b.final_qd[k]));
    wb_result_free(&a);
    wb_result_free(&b);
}

/* Steps eng to time T with roles held, stepping `other`
 * (nullable) once between each two of its steps; *t, q, qd: where it ends. */
static void step_beside(wb_engine *eng, wb_engine *other, const wb_roles *roles, double T, double *t, double q[4],
                        double qd[4])
{
    double to, qo[4], qdo[4];
    *t = 0.0;
    while (*t < T) {
        step_engine(eng, roles, T, NULL);
        engine_state(eng, t, q, qd);
        if (!other) continue;
        step_engine(other, roles, 10 * T, NULL);
        engine_state(other, &to, qo, qdo);
    }
}

/* Two instances of an engine alive at once do not see each other: a run
 * stepped in turn with a neighbour on another slope ends bit for bit where
 * it ends alone (no state kept in the library or the adapter outside the
 * content, engine.h).  Half a second with the roles of t = 0 held: the
 * arithmetic is compared, not the walk.  Selected out for engines flagged
 * WB_ENGINE_PROCESS_GLOBAL, which promise one instance at a time. */
static void independent_instances(void **state)
{
    const wb_engine_ops *e = *state;
    wb_roles roles;
    const wb_desc d = table1_at_start(&roles);
    const char *steeper[] = {"model.gamma=0.03"};
    const wb_desc d2 = load_scenario("table1.ini", steeper, 1);
    double t[2], q[2][4], qd[2][4];
    wb_engine alone = create_engine(&d, e, 0, NULL, 0);
    step_beside(&alone, NULL, &roles, 0.5, &t[0], q[0], qd[0]);
    wb_engine_destroy(&alone);
    wb_engine neighbour = create_engine(&d2, e, 0, NULL, 0);
    wb_engine beside = create_engine(&d, e, 0, NULL, 0);
    step_beside(&beside, &neighbour, &roles, 0.5, &t[1], q[1], qd[1]);
    wb_engine_destroy(&beside);
    wb_engine_destroy(&neighbour);
    assert_true(same_bits(t[0], t[1]));
    for (int k = 0; k < 4; ++k) {
        if (!same_bits(q[0][k], q[1][k]) || !same_bits(qd[0][k], qd[1][k])) {
            print_error("%s: q[%d] %.17g alone, %.17g beside another instance\n", e->name, k, q[0][k], q[1][k]);
            fail();
        }
    }
}

/* ---- the library's own failures -------------------------------------------- */

typedef struct fault_at {
    wb_engine *eng;
    wb_engine_call call;
    double t;       /* the fault is made at the first sample from here on [s] */
    int made;
    double t_made;
} fault_at;

static void make_fault(void *user, const wb_sample *s)
{
    fault_at *f = user;
    if (f->made || s->t < f->t) return;
    wb_error err = {{0}};
    assert_int_equal(wb_engine_fault(f->eng, f->call, &err), WB_OK);
    f->made = 1;
    f->t_made = s->t;
}

/* The last word of a library's name ("SUNDIALS CVODES": "CVODES"), which
 * its failures' messages carry. */
static const char *library_word(const wb_engine_ops *e)
{
    const char *sp = strrchr(e->library, ' ');
    return sp ? sp + 1 : e->library;
}

/* A failure of the engine's library in state(), forces() or advance() is
 * the run's verdict, never a process exit or silent zeros: the engine's
 * fault hook makes the library itself fail (its own error: ODE's error
 * handler, MuJoCo's mju_error, a C++ library's exception) from 0.2 s on,
 * mid-walk, and the run must end "diverged" there, with a message that
 * names the library (the adapter reports the library's own), not the run
 * loop's generic one.  Every engine makes its library fail in state()
 * and forces() but the reference, whose state is CVODE's vector itself
 * and whose forces are the law evaluated in walkbench: nothing of a
 * library runs there (its hook says so), so only its advance() is
 * faulted. */
static void library_fault(void **state)
{
    const wb_engine_ops *e = *state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    static const wb_engine_call calls[3] = {WB_CALL_STATE, WB_CALL_FORCES, WB_CALL_ADVANCE};
    static const char *const names[3] = {"state", "forces", "advance"};
    int faulted = 0;
    for (int c = 0; c < 3; ++c) {
        wb_engine eng = create_engine(&d, e, 0, NULL, 0);
        wb_error err = {{0}};
        const int rc = wb_engine_fault(&eng, calls[c], &err);
        if (rc == WB_ERR_UNSUPPORTED && e == &wb_engine_reference && calls[c] != WB_CALL_ADVANCE) {
            print_message("%s: no library call in %s() to fail: %s\n", e->name, names[c], err.msg);
            wb_engine_destroy(&eng);
            continue;
        }
        assert_int_equal(rc, WB_OK);
        wb_engine_destroy(&eng);
        eng = create_engine(&d, e, 0, NULL, 0);
        fault_at f = {.eng = &eng, .call = calls[c], .t = 0.2};
        wb_run_opts ro = wb_run_opts_default();
        ro.time = 1.0;
        ro.on_sample = make_fault;
        ro.user = &f;
        wb_result r;
        wb_run_engine(&eng, &d, &ro, &r);
        print_message("%s: the library failing in %s() from t = %.4f s: %s at t = %.4f s: %s\n", e->name, names[c],
                      f.t_made, r.diverged ? "diverged" : "NOT diverged", r.sim_time, r.diverge_reason);
        assert_true(f.made);
        assert_true(r.diverged);
        assert_false(r.fell);
        assert_true(r.sim_time >= f.t_made && r.sim_time < f.t_made + 0.05);
        if (!strstr(r.diverge_reason, library_word(e)) || strstr(r.diverge_reason, "the engine failed")) {
            print_error("%s: the reason does not carry %s's own message: %s\n", e->name, e->library,
                        r.diverge_reason);
            fail();
        }
        wb_result_free(&r);
        wb_engine_destroy(&eng);
        faulted++;
    }
    assert_true(faulted >= (e == &wb_engine_reference ? 1 : 3));
}

/* ---- the engine's own mass matrix and state --------------------------------- */

/* States of the paper's coordinates far from a walk's (a leg swung past
 * the horizontal, one upside down), and a velocity: a map from the
 * library's coordinates that holds only near the gait shows there. */
static const double Q_FAR[5][4] = {{0.0, 0.395, 0.1655, -0.2479},
                                   {0.31, 0.37, -0.4, 0.52},
                                   {-1.2, 0.41, 1.3, -2.9},
                                   {2.5, -0.3, 3.0, 0.05},
                                   {0.0, 1.7, -2.2, -1.1}};
#define NFAR (int)(sizeof Q_FAR / sizeof Q_FAR[0])
static const double QD_FAR[4] = {0.3, -0.1, 1.0, -2.0};

/* The engine put in state (q, qd) by its set_state hook reads back that
 * state (to 1e-12: a rigid-body engine computes q from its bodies, exact
 * to round-off; a single-precision library to its round-off,
 * state_roundoff), and can step from there. */
static void set_state_reads_back(void **state)
{
    const wb_engine_ops *e = *state;
    wb_roles roles;
    const wb_desc d = table1_at_start(&roles);
    double worst = 0;
    for (int k = 0; k < 3; ++k) {
        wb_engine eng = create_engine(&d, e, 0, NULL, 0);
        wb_error err = {{0}};
        if (wb_engine_set_state(&eng, Q_FAR[k], QD_FAR, &err) != WB_OK) fail_msg("%s: %s", e->name, err.msg);
        double t, q[4], qd[4];
        engine_state(&eng, &t, q, qd);
        assert_true(t == 0.0);
        for (int i = 0; i < 4; ++i) worst = fmax(worst, fmax(fabs(q[i] - Q_FAR[k][i]), fabs(qd[i] - QD_FAR[i])));
        step_engine(&eng, &roles, 1.0, NULL);
        engine_state(&eng, &t, q, qd);
        assert_true(t > 0.0);
        wb_engine_destroy(&eng);
    }
    print_message("%s: largest |state read back - state set| %.3g\n", e->name, worst);
    assert_true(worst < state_roundoff(e, 1e-12));
}

/* The engine's own mass matrix, mapped to the paper's coordinates (its
 * mass_matrix hook), is the paper's M(q) (wb_walker_mass_matrix, docs/
 * model.md §2) at states set far from the gait, with a hip point mass and
 * with unequal legs where the engine builds them.  Both are the same
 * rigid bodies' inertia computed two ways, so they agree to round-off:
 * 1e-12 of the largest entry (the entries are of order 1 kg m^2). */
static void mass_matrix_is_the_papers(void **state)
{
    const wb_engine_ops *e = *state;
    const char *variants[3][3] = {{NULL}, {"model.M=0.7"}, {"leg2.m=1.7", "leg2.c=0.23", "leg2.J=0.02"}};
    const int nv[3] = {0, 1, 3};
    /* a mode built from its model file also from a file whose legs'
     * inertias are written in tilted principal axes (engine.h's
     * wb_model_opts): a loader that dropped the rotation (MuJoCo's URDF
     * importer, google-deepmind/mujoco#3559) would give 1.5 J about the
     * plane's normal, 50 % off */
    const int tilt = wb_param_index(e, "inertia");
    int built = 0;
    for (int v = 0; v < 3; ++v)
        for (int tilted = 0; tilted <= (tilt >= 0); ++tilted) {
            const wb_desc d = load_scenario("table1.ini", variants[v], nv[v]);
            wb_engine eng;
            wb_error err = {{0}};
            wb_params prm;
            if (wb_params_resolve(e, &d, &prm, &err) != WB_OK) fail_msg("%s: %s", e->name, err.msg);
            if (tilted) prm.v[tilt] = 1;
            if (wb_engine_create(e, &d, &prm, &eng, &err) != WB_OK) {
                assert_true(v > 0); /* Table I itself is built by every engine */
                print_message("%s: variant %d not built: %s\n", e->name, v, err.msg);
                continue;
            }
            double worst = 0, largest = 0;
            for (int k = 0; k < NFAR; ++k) {
                if (wb_engine_set_state(&eng, Q_FAR[k], QD_FAR, &err) != WB_OK) fail_msg("%s: %s", e->name, err.msg);
                double Me[4][4], Mc[4][4];
                if (wb_engine_mass_matrix(&eng, Me, &err) != WB_OK) fail_msg("%s: %s", e->name, err.msg);
                const wb_pose p = wb_walker_pose(&d, Q_FAR[k]);
                wb_walker_mass_matrix(&d, &p, Mc);
                for (int r = 0; r < 4; ++r)
                    for (int c = 0; c < 4; ++c) {
                        worst = fmax(worst, fabs(Me[r][c] - Mc[r][c]));
                        largest = fmax(largest, fabs(Mc[r][c]));
                    }
            }
            wb_engine_destroy(&eng);
            print_message("%s: mass matrix, variant %d%s: largest |M_engine - M_paper| %.3g (largest entry %.3g)\n",
                          e->name, v, tilted ? ", inertia tilted in the file" : "", worst, largest);
            assert_true(worst <= 1e-12 * largest);
            built++;
        }
    assert_true(built >= 1);
}

/* ---- the parameter table and the metadata --------------------------------- */

/* A description with the one setting engine.key = value, resolved: it must
 * be refused with a message naming ENGINE.KEY and the setting's origin. */
static void refused(const wb_engine_ops *e, const char *key, const char *value)
{
    wb_desc d = wb_desc_default();
    wb_error err = {{0}};
    assert_int_equal(wb_desc_add_setting(&d, e->name, key, value, "conformance.ini:7", &err), WB_OK);
    wb_params p;
    if (wb_params_resolve(e, &d, &p, &err) != WB_ERR_INPUT) {
        print_error("%s: %s.%s = %s was accepted\n", e->name, e->name, key, value);
        fail();
    }
    char named[128];
    snprintf(named, sizeof named, "%s.%s", e->name, key);
    if (!strstr(err.msg, named) || !strstr(err.msg, "conformance.ini:7")) {
        print_error("%s: the message for %s = %s does not name the key and its origin: %s\n", e->name, named, value,
                    err.msg);
        fail();
    }
}

/* Every parameter has a name (unique), a unit and a help line; its default
 * lies in its range, or is NaN, derived from the description, when the
 * help says how ("default ..."); a `dt` (seconds, > 0) exactly when the
 * engine is not adaptive; the defaults resolve as they are; an unknown key,
 * a value past either end of a range and an unknown choice are refused,
 * naming the key and the origin. */
static void parameter_table(void **state)
{
    const wb_engine_ops *e = *state;
    assert_true(e->nparams >= 0 && e->nparams <= WB_MAX_PARAMS);
    assert_true(e->nparams == 0 || e->params);
    for (int i = 0; i < e->nparams; ++i) {
        const wb_param_def *p = &e->params[i];
        assert_true(p->name && p->name[0] && p->unit && p->unit[0] && p->help && p->help[0]);
        for (int j = 0; j < i; ++j) assert_string_not_equal(p->name, e->params[j].name);
        if (p->type == WB_PARAM_CHOICE) {
            int n = 0;
            assert_non_null(p->choices);
            while (p->choices[n]) n++;
            assert_true(n >= 1 && p->def >= 0 && p->def < n && p->def == floor(p->def));
            refused(e, p->name, "no-such-choice");
            continue;
        }
        assert_true(p->type == WB_PARAM_REAL || p->type == WB_PARAM_INT);
        assert_true(p->lo <= p->hi);
        if (isnan(p->def)) {
            if (!strstr(p->help, "default")) {
                print_error("%s.%s: a derived default whose help does not say how: \"%s\"\n", e->name, p->name,
                            p->help);
                fail();
            }
        } else {
            assert_true(p->def >= p->lo && p->def <= p->hi);
            if (p->type == WB_PARAM_INT) assert_true(p->def == floor(p->def));
        }
        char v[64];
        snprintf(v, sizeof v, "%.17g", p->hi + fmax(1.0, fabs(p->hi)));
        refused(e, p->name, v);
        snprintf(v, sizeof v, "%.17g", p->lo - fmax(1.0, fabs(p->lo)));
        refused(e, p->name, v);
    }
    refused(e, "no_such_parameter", "1");
    const int dt = wb_param_index(e, "dt");
    if (e->flags & WB_ENGINE_ADAPTIVE) {
        assert_int_equal(dt, -1);
        assert_true(wb_engine_default_dt(e) == 0.0);
    } else {
        assert_true(dt >= 0);
        assert_string_equal(e->params[dt].unit, "s");
        assert_true(e->params[dt].type == WB_PARAM_REAL && e->params[dt].lo > 0 && e->params[dt].def > 0);
    }
    const wb_desc d = wb_desc_default();
    wb_params p;
    wb_error err = {{0}};
    assert_int_equal(wb_params_resolve(e, &d, &p, &err), WB_OK);
    for (int i = 0; i < e->nparams; ++i) {
        assert_true(same_bits(p.v[i], e->params[i].def));
        assert_false(p.given[i]);
    }
}

/* The ops table is complete and says what it is: a unique name the registry
 * finds, a summary, a known mode, a library and its version, known flags, the
 * hooks every mode must have. */
static void metadata(void **state)
{
    const wb_engine_ops *e = *state;
    assert_true(e->name && e->name[0] && e->summary && e->summary[0]);
    assert_true(e->library && e->library[0] && e->version && e->version[0]);
    assert_true((unsigned)e->mode < WB_NMODES);
    assert_true(strcmp(wb_engine_mode_name(e->mode), "?") != 0);
    const unsigned known = WB_ENGINE_ADAPTIVE | WB_ENGINE_THREAD_BOUND | WB_ENGINE_PROCESS_GLOBAL |
                           WB_ENGINE_NATIVE_FORCE | WB_ENGINE_SOFT_FRICTION | WB_ENGINE_LOCATES_EVENTS |
                           WB_ENGINE_SINGLE_PRECISION;
    assert_int_equal(e->flags & ~known, 0);
    assert_true(e->create && e->advance && e->state && e->forces && e->destroy);
    assert_ptr_equal(wb_engine_find(e->name), e);
    int same = 0;
    for (int i = 0; wb_engine_at(i); ++i) same += strcmp(wb_engine_at(i)->name, e->name) == 0;
    assert_int_equal(same, 1);
    /* a forces() read from the engine's own contact (joint feedback) is what
     * native modes do, and implicit ones, whose rows carry the law */
    if (e->flags & WB_ENGINE_NATIVE_FORCE) assert_true(e->mode >= WB_MODE_NATIVE || e->mode == WB_MODE_IMPLICIT);
}

/* ---- selection ------------------------------------------------------------ */

/* Each returns NULL when the property applies to e, else why it does not. */
static const char *applies(const wb_engine_ops *e)
{
    (void)e;
    return NULL;
}

static const char *excluded_energy(const wb_engine_ops *e)
{
    if (has_own_contact(e))
        return "its contact is not the law (a linear spring set once, or the engine's default): the law's "
               "elastic energy is not its invariant, so the excursion does not vanish as it refines";
    if ((e->flags & WB_ENGINE_ADAPTIVE) && (wb_param_index(e, "rtol") < 0 || wb_param_index(e, "atol") < 0))
        return "adaptive, with no rtol/atol parameters to tighten";
    return NULL;
}

/* Largest relative difference of the mean step length and the mean
 * period over the steps after the second (the gait, its transient left
 * out; a mean, because a chattering or aperiodic gait's single cycle is
 * one draw from a spread: mujoco-default's steps vary by 2 %) between a
 * and b. */
static double gait_difference(const wb_result *a, const wb_result *b)
{
    double m[2][2] = {{0}};
    const wb_result *r[2] = {a, b};
    for (int k = 0; k < 2; ++k) {
        int n = 0;
        for (int i = 2; i < r[k]->gait.nsteps; ++i, ++n) {
            m[k][0] += r[k]->gait.steps[i].length;
            m[k][1] += r[k]->gait.steps[i].period;
        }
        assert_true(n >= 10);
        m[k][0] /= n;
        m[k][1] /= n;
    }
    return fmax(fabs(m[0][0] - m[1][0]) / m[1][0], fabs(m[0][1] - m[1][1]) / m[1][1]);
}

/* A mode built from its own model file by its library's loader walks as
 * its in-code twin.  Where the loader compiles the same model (twin_tol
 * 0): the same steps to the bit over Table I's first DETERM_T seconds.
 * Where it changes the model (another parameterization, dummy links), the
 * two differ by round-off at each step, which the engine amplifies as it
 * amplifies any round-off: so over TWIN_T seconds of Table I the mean step
 * length and period are held to twin_tol, or to TWIN_FACTOR times the
 * twin's own response to a one-ulp change of its initial state (theta1 and
 * omega1 one ulp up and down: the largest of the four), whichever is
 * larger -- a fixed-step engine's explicit friction chatters and turns
 * round-off into differences of 1e-4 (docs/export.md).  (The model itself
 * is held to the paper's to 1e-12 by the mass-matrix property.) */
#define TWIN_T 20.0
#define TWIN_FACTOR 3.0
static void same_as_in_code(void **state)
{
    const wb_engine_ops *e = *state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    if (e->twin_tol == 0) {
        wb_result a = run_engine(&d, e, 0, DETERM_T, NULL, NULL);
        wb_result b = run_engine(&d, e->code_twin, 0, DETERM_T, NULL, NULL);
        assert_int_equal(a.strikes, b.strikes);
        assert_int_equal(a.gait.nsteps, b.gait.nsteps);
        assert_true(a.gait.nsteps >= 3);
        for (int k = 0; k < a.gait.nsteps; ++k)
            assert_true(same_bits(a.gait.steps[k].length, b.gait.steps[k].length) &&
                        same_bits(a.gait.steps[k].period, b.gait.steps[k].period));
        print_message("%s: %d steps, the same bits as %s's\n", e->name, a.gait.nsteps, e->code_twin->name);
        wb_result_free(&a);
        wb_result_free(&b);
        return;
    }
    wb_result a = run_engine(&d, e, 0, TWIN_T, NULL, NULL);
    wb_result b = run_engine(&d, e->code_twin, 0, TWIN_T, NULL, NULL);
    assert_false(a.fell || b.fell);
    const double diff = gait_difference(&a, &b);
    double spread = 0;
    for (int k = 0; k < 4; ++k) {
        wb_desc p = d;
        double *x = k < 2 ? &p.init.theta1 : &p.init.omega1;
        *x = nextafter(*x, k % 2 ? INFINITY : -INFINITY);
        wb_result r = run_engine(&p, e->code_twin, 0, TWIN_T, NULL, NULL);
        spread = fmax(spread, gait_difference(&r, &b));
        wb_result_free(&r);
    }
    const double allowed = fmax(e->twin_tol, TWIN_FACTOR * spread);
    print_message("%s: L and T over %g s differ from %s's by %.3g; %s's own under a one-ulp change of its initial "
                  "state by up to %.3g; allowed %.3g\n",
                  e->name, TWIN_T, e->code_twin->name, diff, e->code_twin->name, spread, allowed);
    assert_true(diff <= allowed);
    wb_result_free(&a);
    wb_result_free(&b);
}

static const char *excluded_twin(const wb_engine_ops *e)
{
    if (!e->from_file) return "it is built in code, not from a model file";
    return NULL;
}

static const char *excluded_set_state(const wb_engine_ops *e)
{
    if (!e->set_state) return "it has no set_state hook";
    return NULL;
}

static const char *excluded_mass_matrix(const wb_engine_ops *e)
{
    if (e == &wb_engine_reference) return "it integrates the paper's equations: its mass matrix is the one compared with";
    if (!e->mass_matrix)
        return "its library gives no mass matrix of the walker's coordinates (maximal coordinates: bodies "
               "held by joints), so it has no mass_matrix hook";
    if (!e->set_state) return "it has no set_state hook to put it in the states compared";
    return NULL;
}

static const char *excluded_neighbours(const wb_engine_ops *e)
{
    if (e->flags & WB_ENGINE_PROCESS_GLOBAL)
        return "its library keeps process-wide state: one instance per process at a time (engine.h)";
    return NULL;
}

static const char *excluded_agreement(const wb_engine_ops *e)
{
    if (e == &wb_engine_reference) return "it is the reference the others are compared with";
    if (has_own_contact(e))
        return "its contact is not the law: it walks another gait by design (test_ode's documented failure "
               "of ode-native-fixed: peak N below 70 % of the law's)";
    if (e->flags & WB_ENGINE_SOFT_FRICTION)
        return "its friction is the engine's soft cone, not the law's: where a foot slides or creeps it "
               "walks that model's gait (mujoco-native at dt/4: Table I's second step 2.4 % long in period, "
               "its peak N 13 % low, while the normal force follows the law to 0.1 %; docs/engines.md)";
    return NULL;
}

static const struct {
    const char *name;
    CMUnitTestFunction fn;
    const char *(*excluded)(const wb_engine_ops *e);
} PROPERTIES[] = {
    {"metadata", metadata, applies},
    {"parameter table", parameter_table, applies},
    {"planarity", planarity, applies},
    {"forces at t = 0", forces_at_t0, applies},
    {"forces contract", forces_contract, applies},
    {"energy drift", energy_drift, excluded_energy},
    {"agreement at dt/4", agrees_at_fine_dt, excluded_agreement},
    {"determinism", deterministic, applies},
    {"independent instances", independent_instances, excluded_neighbours},
    {"library fault", library_fault, applies},
    {"set state", set_state_reads_back, excluded_set_state},
    {"mass matrix", mass_matrix_is_the_papers, excluded_mass_matrix},
    {"same as in code", same_as_in_code, excluded_twin},
};
#define NPROPERTIES (int)(sizeof PROPERTIES / sizeof PROPERTIES[0])

/* A property selected out for an engine: listed, skipped, with its reason. */
typedef struct excluded_case {
    const wb_engine_ops *e;
    const char *why;
} excluded_case;

static void not_applicable(void **state)
{
    const excluded_case *x = *state;
    print_message("%s: not applicable: %s\n", x->e->name, x->why);
    skip();
}

int main(int argc, char **argv)
{
    if (argc > 1) cmocka_set_test_filter(argv[1]);
    int nengines = 0;
    while (wb_engine_at(nengines)) nengines++;
    struct CMUnitTest *tests = calloc((size_t)(nengines * NPROPERTIES), sizeof *tests);
    excluded_case *why = calloc((size_t)(nengines * NPROPERTIES), sizeof *why);
    char (*names)[96] = calloc((size_t)(nengines * NPROPERTIES), sizeof *names);
    if (!tests || !why || !names) return 1;
    int n = 0;
    for (int p = 0; p < NPROPERTIES; ++p)
        for (int i = 0; i < nengines; ++i, ++n) {
            const wb_engine_ops *e = wb_engine_at(i);
            snprintf(names[n], sizeof names[n], "%s: %s", e->name, PROPERTIES[p].name);
            why[n] = (excluded_case){e, PROPERTIES[p].excluded(e)};
            tests[n] = (struct CMUnitTest){.name = names[n],
                                           .test_func = why[n].why ? not_applicable : PROPERTIES[p].fn,
                                           .initial_state = why[n].why ? (void *)&why[n] : (void *)e};
        }
    const int rc = _cmocka_run_group_tests("conformance", tests, (size_t)n, NULL, NULL);
    free(tests);
    free(why);
    free(names);
    return rc;
}
