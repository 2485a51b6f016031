/* Tests of the run loop's crossing logic on the scripted fake engine
 * (fake_engine.h): where the loop puts each crossing of a step and in which
 * order it applies them, the stop after a strike, the steps limit, touches
 * of zero, the progress it reports and in which step's peaks a sample just
 * after a heel strike counts; and its work budget (run.h), on the fake and
 * on the inputs that never finished before it.
 *
 * Every expectation is computed here from the script and this file's own
 * guard formulas (the sphere foot's delta = r + (l - r) cos theta - y0,
 * theta1 - theta2), not from the run loop's code. */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "engines.h"
#include "fake_engine.h"
#include "walkbench/geometry.h"
#include "walkbench/reference.h"
#include "walkbench/run.h"
#include "walkbench/walker.h"

/* ---- helpers ----------------------------------------------------------------- */

typedef struct rec {
    int n;              /* events */
    wb_sample ev[64];
    int nsamples;
    int stance_lost[2]; /* samples where leg i was not in stance */
    int armed_seen[2];  /* samples where leg i was armed */
    int nprogress;      /* progress reports */
    double progress[256];
} rec;

static void record(void *user, const wb_sample *s)
{
    rec *r = user;
    r->nsamples++;
    for (int i = 0; i < 2; ++i) {
        r->stance_lost[i] += s->role[i] != WB_STANCE;
        r->armed_seen[i] += s->armed[i];
    }
    if (s->event == WB_EV_NONE) return;
    assert_true(r->n < 64);
    r->ev[r->n++] = *s;
}

static void record_progress(void *user, double f)
{
    rec *r = user;
    assert_true(r->nprogress < 256);
    r->progress[r->nprogress++] = f;
}

/* Runs script s on the fake (the locating one if locating) at step dt with
 * the limits in ro (its observers set here), the events and the progress
 * into *out. */
static wb_result run_fake(int locating, const fake_script *s, const wb_desc *base, double dt, wb_run_opts ro,
                          rec *out)
{
    const wb_engine_ops *e = locating ? &fake_engine_locating : &fake_engine;
    memset(out, 0, sizeof *out);
    wb_desc d = fake_desc(base, s);
    wb_error err = {{0}};
    assert_int_equal(wb_desc_set_param(&d, e->name, "dt", dt, "test", &err), WB_OK);
    fake_use(s);
    ro.on_sample = record;
    if (ro.on_progress) ro.on_progress = record_progress;
    ro.user = out;
    wb_result r;
    if (wb_run(&d, e, &ro, &r, &err) != WB_OK) {
        print_error("%s\n", err.msg);
        fail();
    }
    assert_false(r.diverged);
    return r;
}

static wb_run_opts limits(double time, int steps)
{
    wb_run_opts ro = wb_run_opts_default();
    ro.time = time;
    ro.steps = steps;
    return ro;
}

/* Table I, whose legs the walking script is made for. */
static const wb_desc *table1(void)
{
    static wb_desc d;
    static int loaded;
    if (!loaded) d = load_scenario("table1.ini", NULL, 0);
    loaded = 1;
    return &d;
}

/* fake_walk's script of `steps` steps (at most 12), forces fn (nullable). */
static fake_knot walk_knots[4 * 12 + 1];
static fake_script walk_script(int steps, fake_force_fn fn, void *user)
{
    assert_true(steps <= 12);
    return (fake_script){walk_knots, fake_walk(walk_knots, steps), fn, user};
}

/* Runs the walk s on Table I at the walk's step u. */
static wb_result run_walk(int locating, const fake_script *s, wb_run_opts ro, rec *out)
{
    return run_fake(locating, s, table1(), FAKE_WALK_U, ro, out);
}

/* Time of the heel strike ending the walk's step j, and the end of the
 * fixed step u in which it falls. */
static double strike_time(int j)
{
    return fake_walk_strike_time(table1(), j);
}

static double step_end_after(double t)
{
    return ceil(t / FAKE_WALK_U) * FAKE_WALK_U;
}

/* This file's guards: leg i's penetration, and theta1 - theta2. */
static double delta_of(const wb_desc *d, int i, const double q[4])
{
    const wb_leg *L = &d->leg[i];
    return L->r + (L->l - L->r) * cos(q[2 + i]) - q[1];
}

static double guard_of(const wb_desc *d, int k, const double q[4])
{
    return k == WB_G_AHEAD ? q[2] - q[3] : delta_of(d, k, q);
}

/* Where the run loop must put guard k's crossing in the step [t0, t1]: the
 * zero of the guard interpolated linearly between the step's ends, and
 * the state there interpolated linearly between the ends' states. */
static double lerp_crossing(const wb_desc *d, const fake_script *s, int k, double t0, double t1, double q[4],
                            double qd[4])
{
    double q0[4], q1[4], qd0[4], qd1[4];
    fake_q(s, t0, q0, qd0);
    fake_q(s, t1, q1, qd1);
    const double g0 = guard_of(d, k, q0), g1 = guard_of(d, k, q1);
    assert_true(g0 * g1 < 0.0);
    const double f = g0 / (g0 - g1);
    for (int i = 0; i < 4; ++i) {
        q[i] = q0[i] + f * (q1[i] - q0[i]);
        qd[i] = qd0[i] + f * (qd1[i] - qd0[i]);
    }
    return t0 + f * (t1 - t0);
}

/* The exact root of guard k of the script in [t0, t1] (one sign change),
 * by bisection to the adjacent double. */
static double exact_root(const wb_desc *d, const fake_script *s, int k, double t0, double t1)
{
    double q[4];
    fake_q(s, t0, q, NULL);
    const double g0 = guard_of(d, k, q);
    while (1) {
        const double mid = t0 + 0.5 * (t1 - t0);
        if (!(mid > t0 && mid < t1)) return t1;
        fake_q(s, mid, q, NULL);
        if (guard_of(d, k, q) * g0 > 0.0) t0 = mid;
        else t1 = mid;
    }
}

static void assert_event(const wb_sample *s, wb_event_kind kind, int leg, double t, double tol)
{
    if (s->event != kind || s->event_leg != leg) {
        print_error("event %s of leg %d at t = %.17g, expected %s of leg %d at %.17g\n", wb_event_name(s->event),
                    s->event_leg, s->t, wb_event_name(kind), leg, t);
        fail();
    }
    assert_near(s->t, t, tol);
}

static void assert_state(const double q[4], const double want[4], double tol)
{
    for (int i = 0; i < 4; ++i) assert_near(q[i], want[i], tol);
}

/* ---- (a) several crossings in one step --------------------------------------- */

/* One step of dt = 1/16 s, both feet out of the ground, leg 1 fixed at
 * -0.1 rad (armed: ahead of leg 2), leg 2 swinging from -0.3 to 0 rad past
 * it while the hip drops 1.2 mm.  The step holds three crossings, by time:
 * theta1 - theta2 at 2/3 (leg 2 passes leg 1: armed, and ready, its foot
 * being out), delta_1 at 5/6 (leg 1's heel strike), delta_2 at about 0.88
 * (leg 2's heel strike, possible only because leg 2 was armed first).  By
 * guard index the order would be delta_1, delta_2, theta1 - theta2, and
 * leg 2's heel strike would be lost. */
#define A_DT 0.0625
static fake_knot a_knots[2];
static const fake_script a_script = {a_knots, 2, NULL, NULL};

static wb_desc a_setup(void)
{
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    const double y = d.leg[0].r + (d.leg[0].l - d.leg[0].r) * cos(0.1) + 0.001; /* delta_1 = -1 mm */
    a_knots[0] = (fake_knot){0.0, {0.0, y, -0.1, -0.3}};
    a_knots[1] = (fake_knot){A_DT, {0.01, y - 0.0012, -0.1, 0.0}};
    return d;
}

/* Runs script (a) on the fake, *d its description: three events, two of
 * them heel strikes, whatever the mode. */
static wb_result run_a(int locating, wb_desc *d, rec *L)
{
    *d = a_setup();
    wb_result r = run_fake(locating, &a_script, d, A_DT, limits(2 * A_DT, 0), L);
    assert_int_equal(L->n, 3);
    assert_int_equal(r.strikes, 2);
    return r;
}

static void crossings_in_time_order_interpolated(void **state)
{
    (void)state;
    wb_desc d;
    rec L;
    wb_result r = run_a(0, &d, &L);
    const wb_event_kind kind[3] = {WB_EV_ARM, WB_EV_HEEL_STRIKE, WB_EV_HEEL_STRIKE};
    const int leg[3] = {1, 0, 1}, guard[3] = {WB_G_AHEAD, WB_G_DELTA1, WB_G_DELTA2};
    double t[3];
    for (int j = 0; j < 3; ++j) {
        double q[4], qd[4];
        t[j] = lerp_crossing(&d, &a_script, guard[j], 0.0, A_DT, q, qd);
        assert_event(&L.ev[j], kind[j], leg[j], t[j], 1e-14);
        assert_state(L.ev[j].q, q, 1e-12);
        assert_state(L.ev[j].qd, qd, 1e-12);
    }
    /* The guards linear in time cross where the script says. */
    assert_near(t[0], 2.0 / 3.0 * A_DT, 1e-12);
    assert_near(t[1], 5.0 / 6.0 * A_DT, 1e-12);
    assert_true(L.ev[0].armed[1]);
    assert_int_equal(L.ev[2].role[1], WB_STANCE);
    /* The step between the strikes is leg 2's: its record says so. */
    assert_int_equal(r.gait.nsteps, 1);
    assert_near(r.gait.steps[0].t, t[2], 1e-15);
    assert_near(r.gait.steps[0].period, t[2] - t[1], 1e-15);
    wb_result_free(&r);
}

/* The same script on the engine that locates events: each crossing at the
 * script's exact root, in the engine's state there.  delta_2 is not
 * linear in time (its leg turns; cos is concave), and its exact root comes
 * before delta_1's, where the interpolation put it after: the order is
 * still the time order (arm, leg 2's strike, leg 1's), and the two paths
 * are told apart. */
static void located_crossings_at_exact_roots(void **state)
{
    (void)state;
    wb_desc d;
    rec L;
    wb_result r = run_a(1, &d, &L);
    const wb_event_kind kind[3] = {WB_EV_ARM, WB_EV_HEEL_STRIKE, WB_EV_HEEL_STRIKE};
    const int leg[3] = {1, 1, 0}, guard[3] = {WB_G_AHEAD, WB_G_DELTA2, WB_G_DELTA1};
    for (int j = 0; j < 3; ++j) {
        const double t = exact_root(&d, &a_script, guard[j], 0.0, A_DT);
        assert_event(&L.ev[j], kind[j], leg[j], t, 1e-13); /* bisection on rounding noise */
        double q[4], qd[4];
        fake_q(&a_script, L.ev[j].t, q, qd);
        assert_state(L.ev[j].q, q, 1e-15);
        assert_state(L.ev[j].qd, qd, 1e-12);
    }
    double q[4], qd[4];
    const double t_lerp = lerp_crossing(&d, &a_script, WB_G_DELTA2, 0.0, A_DT, q, qd);
    assert_true(t_lerp - L.ev[1].t > 0.1 * A_DT);
    wb_result_free(&r);
}

/* ---- (d) the steps limit ------------------------------------------------------ */

/* With a limit of one strike, the run stops at the first heel strike (leg
 * 1's where the loop interpolates, leg 2's at the exact roots): the
 * crossings after it in the same step (the other leg's strike) are not
 * applied, and the run ends with the engine step in which the strike was
 * found (that step's end for the fixed-step fake, the strike itself for
 * the locating one). */
static void steps_limit_stops_at_the_strike(void **state)
{
    (void)state;
    const wb_desc d = a_setup();
    for (int locating = 0; locating < 2; ++locating) {
        rec L;
        wb_result r = run_fake(locating, &a_script, &d, A_DT, limits(2 * A_DT, 1), &L);
        assert_int_equal(r.strikes, 1);
        assert_int_equal(L.n, 2);
        assert_int_equal(L.ev[1].event, WB_EV_HEEL_STRIKE);
        assert_int_equal(L.ev[1].event_leg, locating ? 1 : 0);
        assert_near(r.sim_time, locating ? L.ev[1].t : A_DT, 0.0);
        double q[4], qd[4];
        fake_q(&a_script, r.sim_time, q, qd);
        assert_state(r.final_q, q, 0.0);
        wb_result_free(&r);
    }
}

/* The same on the walking script over several steps: three strikes, two
 * complete steps, the last event the third strike. */
static void steps_limit_on_a_walk(void **state)
{
    (void)state;
    const fake_script s = walk_script(6, NULL, NULL);
    for (int locating = 0; locating < 2; ++locating) {
        rec L;
        wb_result r = run_walk(locating, &s, limits(10.0, 3), &L);
        assert_false(r.fell);
        assert_int_equal(r.strikes, 3);
        assert_int_equal(r.gait.nsteps, 2);
        const double ts = strike_time(2);
        assert_event(&L.ev[L.n - 1], WB_EV_HEEL_STRIKE, 1, ts, 1e-12); /* leg 2 strikes in even steps */
        assert_near(r.sim_time, locating ? L.ev[L.n - 1].t : step_end_after(ts), 1e-15);
        for (int j = 0; j < 2; ++j) {
            assert_near(r.gait.steps[j].t, strike_time(j + 1), 1e-12);
            assert_near(r.gait.steps[j].period, FAKE_WALK_STEP, 1e-12);
            assert_near(r.gait.steps[j].length, FAKE_WALK_V * FAKE_WALK_STEP, 1e-12);
        }
        wb_result_free(&r);
    }
}

/* ---- (b) the stop after a strike ---------------------------------------------- */

/* stop_strike = 2, stop_delay = 0.1 s: the run ends exactly 0.1 s after
 * the second heel strike, off the step grid (the last step shortened), in
 * the engine's state at that time; both engines. */
static void stop_after_strike_is_exact(void **state)
{
    (void)state;
    const fake_script s = walk_script(6, NULL, NULL);
    for (int locating = 0; locating < 2; ++locating) {
        wb_run_opts ro = limits(10.0, 0);
        ro.stop_strike = 2;
        ro.stop_delay = 0.1;
        rec L;
        wb_result r = run_walk(locating, &s, ro, &L);
        assert_false(r.fell);
        assert_int_equal(r.strikes, 2);
        const wb_sample *last = &L.ev[L.n - 1];
        assert_event(last, WB_EV_HEEL_STRIKE, 0, strike_time(1), 1e-12);
        assert_near(r.sim_time, last->t + 0.1, 0.0);
        assert_true(fmod(r.sim_time, FAKE_WALK_U) > 1e-6); /* off the grid: shortened */
        double q[4], qd[4];
        fake_q(&s, r.sim_time, q, qd);
        assert_state(r.final_q, q, 0.0);
        assert_state(r.final_qd, qd, 0.0);
        wb_result_free(&r);
    }
}

/* A delay shorter than what is left of the engine step in which the strike
 * was found cannot be honoured by a fixed-step engine, whose step has
 * already gone past it: the run ends at that step's end (run.h says so).
 * The locating engine stops at the strike and honours it. */
static void stop_delay_inside_the_step(void **state)
{
    (void)state;
    const fake_script s = walk_script(3, NULL, NULL);
    const double ts = strike_time(0);
    assert_true(step_end_after(ts) - ts > 0.002);
    for (int locating = 0; locating < 2; ++locating) {
        wb_run_opts ro = limits(10.0, 0);
        ro.stop_strike = 1;
        ro.stop_delay = 0.001;
        rec L;
        wb_result r = run_walk(locating, &s, ro, &L);
        assert_int_equal(r.strikes, 1);
        assert_near(r.sim_time, locating ? L.ev[L.n - 1].t + 0.001 : step_end_after(ts), 1e-12);
        wb_result_free(&r);
    }
}

/* ---- (c) touching zero -------------------------------------------------------- */

/* Legs with l = 0.5, r = 0.125, so that delta is exactly 0.0 at
 * theta = 0, y0 = 0.5.  Leg 1 stands at theta1 = 0 with delta_1 = 1 mm;
 * leg 2 hangs behind, unarmed, its foot out.  Steps of dt:
 *   [dt, 2 dt]  delta_1 dips to -1 mm and back inside the step (two real
 *               crossings the step's ends cannot see);
 *   3 dt        delta_1 touches exactly 0.0 at a step's end and turns back;
 *   6 dt        theta2 reaches exactly theta1 at a step's end and turns
 *               back (leg 2 never passes leg 1).
 * What the loop does: none of these is a crossing.  A dip inside one step
 * is invisible to a fixed-step loop and to an engine that brackets roots
 * by its step's ends; a touch of exactly zero keeps the guard on its side
 * (its last nonzero sign), so it is not a crossing either.  Leg 1 stays in
 * stance and leg 2 is never armed: no event at all. */
#define C_DT 0.0625
static wb_desc c_desc(void)
{
    wb_desc d = load_scenario("table1.ini", NULL, 0);
    for (int i = 0; i < 2; ++i) {
        d.leg[i].l = 0.5;
        d.leg[i].r = 0.125;
    }
    return d;
}

static void touching_zero_is_no_crossing(void **state)
{
    (void)state;
    const wb_desc d = c_desc();
    const double in = 0.499, out = 0.501, zero = 0.5;
    const fake_knot k[] = {
        {0 * C_DT, {0.0, in, 0.0, -0.3}},   {1 * C_DT, {0.0, in, 0.0, -0.3}},
        {1.5 * C_DT, {0.0, out, 0.0, -0.3}}, {2 * C_DT, {0.0, in, 0.0, -0.3}},
        {3 * C_DT, {0.0, zero, 0.0, -0.3}},  {4 * C_DT, {0.0, in, 0.0, -0.3}},
        {5 * C_DT, {0.0, in, 0.0, -0.3}},    {6 * C_DT, {0.0, in, 0.0, 0.0}},
        {7 * C_DT, {0.0, in, 0.0, -0.3}},
    };
    const fake_script s = {k, (int)(sizeof k / sizeof k[0]), NULL, NULL};
    double q[4];
    fake_q(&s, 3 * C_DT, q, NULL);
    assert_true(wb_foot_penetration(&d, 0, q, NULL) == 0.0); /* the touch is exact */
    fake_q(&s, 6 * C_DT, q, NULL);
    assert_true(q[2] - q[3] == 0.0);
    for (int locating = 0; locating < 2; ++locating) {
        wb_run_opts ro = limits(8 * C_DT, 0);
        rec L;
        wb_result r = run_fake(locating, &s, &d, C_DT, ro, &L);
        for (int j = 0; j < L.n; ++j)
            print_error("unexpected %s of leg %d at t = %.17g\n", wb_event_name(L.ev[j].event), L.ev[j].event_leg,
                        L.ev[j].t);
        assert_int_equal(L.n, 0);
        assert_int_equal(L.stance_lost[0], 0);
        assert_int_equal(L.armed_seen[1], 0);
        wb_result_free(&r);
    }
}

/* A guard that starts at exactly zero crosses when it leaves it: legs
 * together at t = 0 (theta1 = theta2 = 0, both feet out, neither leg
 * armed), leg 1 swinging ahead: leg 1 is armed at t = 0, in the state of
 * t = 0, and its foot's entry in the next step is a heel strike. */
static void leaving_zero_is_a_crossing(void **state)
{
    (void)state;
    const wb_desc d = c_desc();
    const fake_knot k[] = {
        {0 * C_DT, {0.0, 0.51, 0.0, 0.0}},
        {1 * C_DT, {0.01, 0.51, 0.2, 0.0}},
        {2 * C_DT, {0.02, 0.49, 0.2, 0.0}},
    };
    const fake_script s = {k, 3, NULL, NULL};
    for (int locating = 0; locating < 2; ++locating) {
        rec L;
        wb_result r = run_fake(locating, &s, &d, C_DT, limits(3 * C_DT, 0), &L);
        assert_int_equal(L.n, 2);
        assert_event(&L.ev[0], WB_EV_ARM, 0, 0.0, 0.0);
        assert_state(L.ev[0].q, k[0].q, 0.0);
        double q[4], qd[4];
        const double ts = locating ? exact_root(&d, &s, WB_G_DELTA1, C_DT, 2 * C_DT)
                                   : lerp_crossing(&d, &s, WB_G_DELTA1, C_DT, 2 * C_DT, q, qd);
        assert_event(&L.ev[1], WB_EV_HEEL_STRIKE, 0, ts, 1e-15);
        assert_int_equal(r.strikes, 1);
        wb_result_free(&r);
    }
}

/* ---- progress with a steps limit ------------------------------------------------ */

/* The fractions reported: in [0, 1], never decreasing, 1 once and last,
 * at least 0.9 before the end, and now and then (every 1 % at most), not
 * at every step. */
static void check_progress(const rec *L)
{
    const int n = L->nprogress;
    const double *f = L->progress;
    assert_true(n >= 2 && n <= 101);
    for (int j = 0; j < n; ++j) {
        assert_true(f[j] >= 0.0 && f[j] <= 1.0);
        if (j) assert_true(f[j] >= f[j - 1]);
    }
    assert_true(f[n - 1] == 1.0);
    assert_true(f[n - 2] < 1.0);
    print_message("progress: %d reports, the last before the end %.3f\n", n, f[n - 2]);
    assert_true(f[n - 2] >= 0.9);
}

/* `walkbench run --steps 10` sets the time limit to 1e9 s: the progress
 * must follow the strikes.  And a run limited by time alone follows the
 * time. */
static void progress_follows_the_steps_limit(void **state)
{
    (void)state;
    const fake_script s = walk_script(12, NULL, NULL);
    const double time[2] = {1e9, 4.0};
    const int steps[2] = {10, 0};
    for (int c = 0; c < 2; ++c) {
        wb_run_opts ro = limits(time[c], steps[c]);
        ro.on_progress = record_progress;
        rec L;
        wb_result r = run_walk(0, &s, ro, &L);
        assert_false(r.fell);
        if (steps[c]) assert_int_equal(r.strikes, steps[c]);
        else assert_near(r.sim_time, time[c], 1e-9);
        check_progress(&L);
        wb_result_free(&r);
    }
}

/* ---- a sample just after a heel strike ----------------------------------------- */

/* The walking script with 10 N on every loaded foot and a spike of 1000 N on
 * leg 1 from the second heel strike (leg 1's) to the first step end after
 * it: the samples there (the step's end for the fixed-step fake; the
 * strike itself and that step's end for the locating one) are the new
 * step's, the one leg 1 stands in, not the one its strike ended. */
typedef struct spike {
    double from, to;
} spike;

static void spike_forces(void *user, double t, const double q[4], const wb_roles *roles, wb_foot_force out[2])
{
    (void)q;
    const spike *sp = user;
    for (int i = 0; i < 2; ++i) out[i].N = wb_roles_loaded(roles, i) ? 10.0 : 0.0;
    if (t >= sp->from && t <= sp->to) out[0].N = 1000.0;
}

static void sample_after_strike_counts_in_the_new_step(void **state)
{
    (void)state;
    const double ts = strike_time(1);
    spike sp = {ts - 1e-9, step_end_after(ts)};
    const fake_script s = walk_script(4, spike_forces, &sp);
    for (int locating = 0; locating < 2; ++locating) {
        rec L;
        wb_result r = run_walk(locating, &s, limits(10.0, 3), &L);
        assert_int_equal(r.gait.nsteps, 2);
        assert_near(r.gait.steps[0].t, ts, 1e-12); /* ended by leg 1's strike */
        assert_int_equal(r.gait.steps[0].leg, 0);
        assert_near(r.gait.steps[0].peak_normal[0], 10.0, 0.0);
        assert_near(r.gait.steps[1].peak_normal[0], 1000.0, 0.0);
        assert_near(r.gait.steps[1].peak_normal[1], 10.0, 0.0);
        wb_result_free(&r);
    }
}

/* The energy books of an advance a heel strike cuts go to the two steps
 * in proportion to the time (run.c's book_part), as the state is
 * interpolated there.  In the walk's strike piece the angles are fixed and
 * the hip moves at a constant velocity, so E = T + V is linear in time
 * there (T constant: the hip's block of M is the whole mass; V linear in
 * x0, y0), and the strike at 22.2 u falls inside the advance [22 u, 23 u]
 * whose ends both lie in the piece: the proportional share is exact.  So
 * each step's energy change and gravity's work are E and -V at its strike
 * less at the last, from the script's own state there (1e-12 J, the
 * rounding of the sums), on the interpolating fake as on the locating
 * one; without forces the contact did no work and the residual is the
 * energy change over the slope's work m g L sin(gamma). */
static void books_split_at_the_strike(void **state)
{
    (void)state;
    const fake_script s = walk_script(6, NULL, NULL);
    const wb_desc *d = table1();
    for (int locating = 0; locating < 2; ++locating) {
        rec L;
        wb_result r = run_walk(locating, &s, limits(10.0, 4), &L);
        assert_int_equal(r.gait.nsteps, 3);
        for (int j = 0; j < 3; ++j) {
            const double t0 = strike_time(j), t1 = strike_time(j + 1);
            assert_true(fmod(t1, FAKE_WALK_U) > 0.1 * FAKE_WALK_U); /* inside an advance */
            double q0[4], qd0[4], q1[4], qd1[4];
            fake_q(&s, t0, q0, qd0);
            fake_q(&s, t1, q1, qd1);
            const wb_pose p0 = wb_walker_pose(d, q0), p1 = wb_walker_pose(d, q1);
            const wb_step *st = &r.gait.steps[j];
            assert_near(st->energy_change, wb_mechanical_energy(d, q1, qd1) - wb_mechanical_energy(d, q0, qd0), 1e-12);
            assert_near(st->work_slope, wb_walker_potential(d, &p0) - wb_walker_potential(d, &p1), 1e-12);
            assert_true(st->work_normal == 0.0 && st->work_friction == 0.0);
            const double S = wb_desc_total_mass(d) * d->g * FAKE_WALK_V * FAKE_WALK_STEP * sin(d->gamma);
            assert_near(st->slope_work, S, 1e-12 * S);
            assert_near(st->energy_residual, st->energy_change / S, 1e-12);
        }
        wb_result_free(&r);
    }
}

/* ---- the work budget ----------------------------------------------------------- */

/* The walker held still, the hip 0.5 m up (above l = 0.4: both feet out of
 * the ground), the legs apart: no guard crosses in the runs below (the
 * quiet guard's 3 s are never reached), so that the advances are all the
 * run loop sees. */
static fake_knot still_knots[2] = {{0.0, {0.0, 0.5, 0.1, -0.1}}, {1.0, {0.0, 0.5, 0.1, -0.1}}};
static const fake_script still_script = {still_knots, 2, NULL, NULL};

/* The still script on engine e (a fake's table) at dt for T seconds. */
static wb_result run_still(const wb_engine_ops *e, double dt, double T)
{
    wb_desc d = fake_desc(table1(), &still_script);
    wb_error err = {{0}};
    assert_int_equal(wb_desc_set_param(&d, e->name, "dt", dt, "test", &err), WB_OK);
    fake_use(&still_script);
    wb_run_opts ro = limits(T, 0);
    wb_result r;
    assert_int_equal(wb_run(&d, e, &ro, &r, &err), WB_OK);
    return r;
}

static int budget_broken(const wb_result *r)
{
    return r->diverged && strstr(r->diverge_reason, "work budget") &&
           strstr(r->diverge_reason, "more than 20000 steps to advance 0.01 s of simulated time");
}

/* The rule on an adaptive engine whose steps are known (the fake, flagged
 * adaptive): at dt = 1e-7 s it takes 1e5 steps per 0.01 s, five times the
 * budget of WB_BUDGET_STEPS = 20000 per WB_BUDGET_WINDOW = 0.01 s, so the
 * run ends diverged at its 20001st step (every step so far inside the
 * first window, which starts at t = 0), at t = 20001 dt, the last step
 * accounted at 20000 dt; at dt = 1e-6 s, 1e4 per window, half the budget,
 * it runs to its end.  A fixed-step engine is not counted (its time / dt
 * advances are its known work): the unflagged fake at 1e-7 s runs on. */
static void budget_ends_an_adaptive_engine_that_stalls(void **state)
{
    (void)state;
    assert_int_equal(WB_BUDGET_STEPS, 20000);
    assert_near(WB_BUDGET_WINDOW, 0.01, 0.0);
    wb_engine_ops adaptive = fake_engine;
    adaptive.flags |= WB_ENGINE_ADAPTIVE;
    wb_result r = run_still(&adaptive, 1e-7, 0.005);
    if (!budget_broken(&r)) fail_msg("diverged %d: '%s'", r.diverged, r.diverge_reason);
    assert_int_equal(r.engine_steps, 20001);
    assert_near(r.sim_time, 20000 * 1e-7, 1e-15);
    assert_non_null(strstr(r.diverge_reason, "(at t = 0.0020001 s)"));
    wb_result_free(&r);
    r = run_still(&adaptive, 1e-6, 0.05);
    assert_false(r.diverged);
    assert_near(r.sim_time, 0.05, 1e-12);
    wb_result_free(&r);
    r = run_still(&fake_engine, 1e-7, 0.005);
    assert_false(r.diverged);
    assert_int_equal(r.engine_steps, 50000);
    wb_result_free(&r);
}

/* Runs d on e for T simulated seconds with a deadline: a run still going
 * after `deadline` seconds of wall-clock ends the test program (SIGALRM's
 * default), which is the failure of a run that never finishes. */
static wb_result run_with_deadline(const wb_desc *d, const wb_engine_ops *e, double T, unsigned deadline)
{
    const double t0 = wall_seconds();
    alarm(deadline);
    wb_result r = run_engine(d, e, 0, T, NULL, NULL);
    alarm(0);
    print_message("%s: %s after %.2f s of wall-clock, %ld steps to t = %.3g s\n", e->name,
                  r.diverged ? r.diverge_reason : r.fell ? r.fall_reason : "ran to the end",
                  wall_seconds() - t0, r.engine_steps, r.sim_time);
    return r;
}

/* The inputs of issue 20 that passed validation and never finished, set
 * here as the loader now refuses them (test_scenario's
 * bounds_refuse_what_never_finishes): what the floors might miss ends in
 * bounded time.  On the reference, vs = 1e-16 m/s ran for ever (steps of
 * 1e-14 s: 5e5 of them in 1e-7 s), r = 1e-314 m over 0.3 s for ever
 * (CVODE's root returns went back and forth about t = 0.007 s), and
 * omega1 = 1e30 rad/s took 31 s of 8e6 steps to call a fall before
 * t = 1e-4 s (issue 20 saw 27 s): each now
 * ends diverged with the budget's reason, before its time limit, in well
 * under the 120 s deadline (a tenth of a second in Release). */
static void budget_ends_what_never_finished(void **state)
{
    (void)state;
    const wb_desc t1 = load_scenario("table1.ini", NULL, 0);
    wb_desc vs = t1, r = t1, w = t1;
    vs.contact.vs = 1e-16;
    r.leg[0].r = r.leg[1].r = 1e-314;
    w.init.omega1 = 1e30;
    const struct { const wb_desc *d; double T; } cases[] = {{&vs, 0.001}, {&r, 0.3}, {&w, 0.001}};
    for (int i = 0; i < 3; ++i) {
        wb_result res = run_with_deadline(cases[i].d, &wb_engine_reference, cases[i].T, 120);
        if (!budget_broken(&res)) fail_msg("case %d: diverged %d: '%s'", i, res.diverged, res.diverge_reason);
        assert_true(res.sim_time < cases[i].T);
        wb_result_free(&res);
    }
}

/* A leg angle of 1e300 rad hung ODE's modes (their rotation unwrapped
 * towards it in steps of 2 pi, below its rounding: test_adapter's
 * angles_unwrap_across_pi): a fixed-step run of 0.3 s ends (by a fall: the
 * angle's pose is wherever cos(1e300) puts it) well within the deadline. */
#if WB_TEST_WITH_ODE
static void huge_angle_ends_on_ode(void **state)
{
    (void)state;
    const wb_engine_ops *e = wb_engine_find("ode-forced");
    assert_non_null(e);
    wb_desc d = load_scenario("table1.ini", NULL, 0);
    d.init.theta1 = 1e300;
    wb_result r = run_with_deadline(&d, e, 0.3, 120);
    assert_true(r.fell || r.diverged || r.sim_time == 0.3);
    wb_result_free(&r);
}
#endif

/* simbody-native hung on vs = 1e-16 as the reference did (Simbody's CPodes
 * takes steps of 1e-11 s there): it ends diverged with the budget's reason
 * (in about 9 s in Release: Simbody's steps cost 0.4 ms).  Its r = 1e-314
 * run ends at its time limit (Simbody sees the foot through its own
 * geometry, not the core's guard). */
#if WB_TEST_WITH_SIMBODY
static void budget_ends_simbody_native(void **state)
{
    (void)state;
    const wb_engine_ops *e = wb_engine_find("simbody-native");
    assert_non_null(e);
    const wb_desc t1 = load_scenario("table1.ini", NULL, 0);
    wb_desc vs = t1, r = t1;
    vs.contact.vs = 1e-16;
    wb_result res = run_with_deadline(&vs, e, 0.001, 600);
    if (!budget_broken(&res)) fail_msg("diverged %d: '%s'", res.diverged, res.diverge_reason);
    wb_result_free(&res);
    r.leg[0].r = r.leg[1].r = 1e-314;
    res = run_with_deadline(&r, e, 0.3, 600);
    assert_false(res.diverged);
    assert_near(res.sim_time, 0.3, 1e-12);
    wb_result_free(&res);
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(crossings_in_time_order_interpolated),
        cmocka_unit_test(located_crossings_at_exact_roots),
        cmocka_unit_test(steps_limit_stops_at_the_strike),
        cmocka_unit_test(steps_limit_on_a_walk),
        cmocka_unit_test(stop_after_strike_is_exact),
        cmocka_unit_test(stop_delay_inside_the_step),
        cmocka_unit_test(touching_zero_is_no_crossing),
        cmocka_unit_test(leaving_zero_is_a_crossing),
        cmocka_unit_test(progress_follows_the_steps_limit),
        cmocka_unit_test(sample_after_strike_counts_in_the_new_step),
        cmocka_unit_test(books_split_at_the_strike),
        cmocka_unit_test(budget_ends_an_adaptive_engine_that_stalls),
        cmocka_unit_test(budget_ends_what_never_finished),
#if WB_TEST_WITH_SIMBODY
        cmocka_unit_test(budget_ends_simbody_native),
#endif
#if WB_TEST_WITH_ODE
        cmocka_unit_test(huge_angle_ends_on_ode),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
