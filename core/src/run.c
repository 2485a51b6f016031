/* walkbench — the run loop (run.h). */
#include "walkbench/run.h"

#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "walkbench/geometry.h"
#include "walkbench/law.h"
#include "walkbench/walker.h"

/* wb_run_stop_request's flag, read before every engine step */
static volatile sig_atomic_t run_stop;

void wb_run_stop_request(void) { run_stop = 1; }
void wb_run_stop_clear(void) { run_stop = 0; }
int wb_run_stop_requested(void) { return run_stop; }

/* The state blew up when the walker gained more energy than it would take to
 * lift it by a whole leg length: the law only dissipates, so no faithful
 * engine comes near this. */
#define WB_ENERGY_CHECK_DT 0.01 /* [s] */

static double runaway_margin(const wb_desc *d)
{
    return wb_desc_total_mass(d) * d->g * fmax(d->leg[0].l, d->leg[1].l);
}

static double clock_s(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

wb_run_opts wb_run_opts_default(void)
{
    wb_run_opts o;
    memset(&o, 0, sizeof o);
    o.time = 0.0;
    o.steps = -1;
    return o;
}

double wb_mechanical_energy(const wb_desc *d, const double q[4], const double qd[4])
{
    const wb_pose p = wb_walker_pose(d, q);
    return wb_walker_kinetic(d, &p, qd) + wb_walker_potential(d, &p);
}

double wb_total_energy(const wb_desc *d, const wb_roles *r, const double q[4],
                       const double qd[4])
{
    double E = wb_mechanical_energy(d, q, qd);
    if (d->contact.enabled)
        for (int i = 0; i < 2; ++i)
            if (wb_roles_loaded(r, i))
                E += wb_law_elastic_energy(&d->contact, wb_foot_penetration(d, i, q, NULL));
    return E;
}

void wb_contact_power(const double q[4], const double qd[4], const wb_foot_force F[2], double *normal,
                      double *friction)
{
    *normal = *friction = 0.0;
    for (int i = 0; i < 2; ++i) {
        if (F[i].N == 0.0 && F[i].f == 0.0) continue; /* a foot off the ground: its cop may be anything */
        double v[2];
        wb_leg_point_velocity(q, qd, i, F[i].cop, v);
        *normal += F[i].N * v[1];
        *friction += F[i].f * v[0];
    }
}

void wb_fidelity_sample(void *user, const wb_sample *s)
{
    wb_fidelity *f = user;
    for (int i = 0; i < 2; ++i) {
        const double law = wb_law_normal(f->law, s->foot[i].delta, s->foot[i].delta_dot, NULL, NULL);
        if (s->role[i] != WB_STANCE || !(law > 1.0)) continue;
        f->sum_sq += (s->foot[i].N - law) * (s->foot[i].N - law) / (law * law);
        f->worst = fmax(f->worst, fabs(s->foot[i].N - law) / law);
        f->n++;
    }
}

double wb_fidelity_rms(const wb_fidelity *f)
{
    return f->n > 0 ? sqrt(f->sum_sq / f->n) : NAN;
}

void wb_result_free(wb_result *res)
{
    wb_gait_free(&res->gait);
}

/* One crossing found in a step, for sorting by time. */
typedef struct crossing {
    double t, s; /* time, and fraction of the step (0..1) */
    int guard, dir;
} crossing;

/* The contact's power at the last few advance ends on one smooth curve
 * (no event since has changed the forces), oldest first: t [s], the
 * normal and friction forces' power [W]. */
enum { POWER_SAMPLES = 8 };
typedef struct power_samples {
    int n;
    double t[POWER_SAMPLES], pn[POWER_SAMPLES], pf[POWER_SAMPLES];
} power_samples;

typedef struct loop {
    const wb_desc *d;
    wb_engine *e;
    const wb_run_opts *ro;
    wb_result *res;
    wb_roles roles;
    double t_end;
    int max_steps;
    int side[WB_NGUARDS]; /* sign of each guard's last nonzero value (0: none yet) */
    double last_emit, last_energy;
    double E0;
    /* the energy books at the last advance's end (or the start): E = T +
     * V [J], V [J]; an adaptive engine's contact power at the last advance
     * ends on its current curve, the newest for the roles after the
     * events there (power_integral) */
    double book_E, book_V;
    power_samples book_p;
    wb_pose book_pose; /* the slope's trigonometry set once, q per call */
    double window_t; /* the work budget's window: its start [s] ... */
    long window_n;   /* ... and the advances since */
} loop;

static void emit(loop *L, double t, const double q[4], const double qd[4],
                 const wb_foot_force F[2], wb_event_kind ev, int leg)
{
    if (!L->ro->on_sample) return;
    wb_sample s;
    s.t = t;
    memcpy(s.q, q, sizeof s.q);
    memcpy(s.qd, qd, sizeof s.qd);
    memcpy(s.foot, F, sizeof s.foot);
    for (int i = 0; i < 2; ++i) {
        s.role[i] = L->roles.role[i];
        s.armed[i] = L->roles.armed[i];
    }
    s.event = ev;
    s.event_leg = leg;
    L->ro->on_sample(L->ro->user, &s);
}

static void fall(loop *L, const char *why, double t)
{
    if (L->res->fell) return;
    L->res->fell = 1;
    snprintf(L->res->fall_reason, sizeof L->res->fall_reason, "%s", why);
    L->res->fall_time = t;
}

static void diverge(loop *L, const char *why, double t)
{
    L->res->diverged = 1;
    snprintf(L->res->diverge_reason, sizeof L->res->diverge_reason,
             "%.400s (at t = %.6g s)", why, t);
}

/* Counts an adaptive engine's advance that ended at t against the work
 * budget (run.h): whether it has taken more than WB_BUDGET_STEPS since its
 * simulated time last moved by WB_BUDGET_WINDOW.  A step that gets past
 * the window starts the next one there. */
static int over_budget(loop *L, double t)
{
    if (t >= L->window_t + WB_BUDGET_WINDOW) {
        L->window_t = t;
        L->window_n = 0;
        return 0;
    }
    return ++L->window_n > WB_BUDGET_STEPS;
}

/* The engine's hook failed: its message, else what the hook was doing. */
static void engine_failed(loop *L, const wb_error *err, const char *doing, double t)
{
    diverge(L, err->msg[0] ? err->msg : doing, t);
}

/* Applies one located crossing at time t, state (q, qd). */
static void apply_crossing(loop *L, int guard, int dir, double t, const double q[4],
                           const double qd[4], const wb_foot_force F[2])
{
    int leg = -1;
    wb_event_kind k = wb_roles_cross(L->d, &L->roles, guard, dir, t, q, &leg);
    if (k == WB_EV_NONE) return;
    if (k == WB_EV_HEEL_STRIKE) {
        double x_contact;
        wb_foot_penetration(L->d, leg, q, &x_contact);
        int oom = 0;
        const wb_step *s = wb_gait_strike(&L->res->gait, leg, t, x_contact, q[WB_X0],
                                          q[WB_TH1 + leg], q[WB_TH1 + 1 - leg], &oom);
        L->res->strikes = L->res->gait.strikes;
        if (oom) diverge(L, "out of memory for the step records", t);
        if (s && !(s->length > 0.0)) fall(L, "nonpositive_step", t);
    } else if (k == WB_EV_FALL_HIP) {
        fall(L, "hip_below_half_leg", t);
    } else if (k == WB_EV_FALL_QUIET) {
        fall(L, "no_heel_strike", t);
    }
    emit(L, t, q, qd, F, k, leg);
}

static int cmp_crossing(const void *a, const void *b)
{
    const crossing *x = a, *y = b;
    return (x->s > y->s) - (x->s < y->s);
}

static void sample_forces(loop *L, const wb_foot_force F[2])
{
    double N[2], f[2], vt[2];
    for (int i = 0; i < 2; ++i) {
        N[i] = F[i].N;
        f[i] = F[i].f;
        vt[i] = F[i].vt;
    }
    wb_gait_sample(&L->res->gait, N, f, vt);
}

/* The books' figures at (q, qd) with forces F: E, V and the contact's
 * normal and friction power. */
static void books_at(loop *L, const double q[4], const double qd[4], const wb_foot_force F[2], double *E,
                     double *V, double *pn, double *pf)
{
    wb_walker_pose_move(&L->book_pose, q);
    *V = wb_walker_potential(L->d, &L->book_pose);
    *E = wb_walker_kinetic(L->d, &L->book_pose, qd) + *V;
    wb_contact_power(q, qd, F, pn, pf);
}

/* The integral [J] over an advance [t0, t1] of the contact's power: of
 * the polynomial through the samples at t0 and t1 and at up to two
 * earlier advance ends on the same curve, each at least (t1 - t0)/4 before
 * the last taken -- a cubic, integrated exactly by the two-point Gauss
 * rule; at equal steps the fourth-order Adams-Moulton rule h/24 (9 p1 +
 * 19 p0 - 5 p-1 + p-2).  With no earlier sample, the trapezoid rule.
 *
 * Why not the trapezoid rule throughout: on the reference's steps through
 * a stance (up to 5e-4 s while the power halves in one step) its error,
 * -h^3/12 of the power's second derivative, came to 5.7e-4 of the slope's
 * work per walking step on Table I, the quadratic through three samples'
 * to 9e-5, the cubic's to 7e-6, measured against the power integrated on
 * CVODE's own interpolant at 64 points per step (docs/model.md §7).  The
 * spacing: the interpolation weighs a sample t - t_k from the others by
 * about h / (t - t_k), and a sample much nearer than h (a root CVODE
 * stopped at, with the rest of its step to come) would amplify its
 * rounding.  Every sample's weights over the advances it takes part in
 * sum to what the trapezoid rule gives it at equal steps, h: a spike one
 * sample wide is counted once whole, only shared differently among the
 * advances. */
static void power_integral(const power_samples *ps, double t1, double pn1, double pf1, double *wn, double *wf)
{
    double t[4], pn[4], pf[4];
    const double h = t1 - ps->t[ps->n - 1];
    int n = 0;
    for (int k = ps->n - 1; k >= 0 && n < 3; --k)
        if (n == 0 || (t[n - 1] - ps->t[k] >= 0.25 * h && t[n - 1] > ps->t[k])) {
            t[n] = ps->t[k];
            pn[n] = ps->pn[k];
            pf[n] = ps->pf[k];
            n++;
        }
    t[n] = t1;
    pn[n] = pn1;
    pf[n] = pf1;
    n++;
    *wn = *wf = 0.0;
    if (!(h > 0.0)) return;
    const double mid = t1 - 0.5 * h, r = 0.5 * h / sqrt(3.0);
    for (int g = -1; g <= 1; g += 2) {
        const double x = mid + g * r;
        for (int i = 0; i < n; ++i) {
            double l = 0.5 * h;
            for (int j = 0; j < n; ++j)
                if (j != i) l *= (x - t[j]) / (t[i] - t[j]);
            *wn += l * pn[i];
            *wf += l * pf[i];
        }
    }
}

static void push_sample(power_samples *ps, double t, double pn, double pf)
{
    if (ps->n == POWER_SAMPLES) {
        memmove(ps->t, ps->t + 1, (POWER_SAMPLES - 1) * sizeof ps->t[0]);
        memmove(ps->pn, ps->pn + 1, (POWER_SAMPLES - 1) * sizeof ps->pn[0]);
        memmove(ps->pf, ps->pf + 1, (POWER_SAMPLES - 1) * sizeof ps->pf[0]);
        ps->n--;
    }
    ps->t[ps->n] = t;
    ps->pn[ps->n] = pn;
    ps->pf[ps->n] = pf;
    ps->n++;
}

/* The work [J] of the forces Fh[0..1] that a fixed-step engine held
 * through its step of h [s] from (q0, qd0) to (q1, qd1), each on the point
 * of its leg at its cop at q0: the impulse Fh h times the mean of that
 * point's velocities at the step's ends (wb_leg_point_moved and _velocity),
 * the kinetic energy an impulse gives a body, 1/2 (v0 + v1) . M (v1 - v0)
 * = (v0 + v1)/2 . J.
 *
 * Why not the force times its point's displacement: a semi-implicit Euler
 * step moves the point by h v1, and the work F h v1 counts what a friction
 * force that changes sign every step (stick-slip chatter, opposing the
 * velocity of the step's start and so along the next) hands back and
 * takes again as energy made: on Table I at their documented dt it put
 * +0.15 of the slope's work per walking step in ode-forced's friction, and
 * a residual of -0.21 to match, where the gait was within 0.6 % of the
 * reference's; with the impulse's energy, -0.037 and -0.0024.  Nor the
 * power's samples at the step's ends, as for an adaptive engine: each is
 * the law at the state, f v <= 0 at every sample of a chatter that in
 * fact hands energy back and forth, which put -0.23 in the friction and
 * +0.21 in the residual (docs/model.md §7). */
static void held_work(const double q0[4], const double qd0[4], const double q1[4], const double qd1[4], double h,
                      const wb_foot_force Fh[2], double *wn, double *wf)
{
    *wn = *wf = 0.0;
    for (int i = 0; i < 2; ++i) {
        if (Fh[i].N == 0.0 && Fh[i].f == 0.0) continue; /* a foot off the ground: its cop may be anything */
        double p1[2], v0[2], v1[2];
        wb_leg_point_moved(q0, q1, i, Fh[i].cop, p1);
        wb_leg_point_velocity(q0, qd0, i, Fh[i].cop, v0);
        wb_leg_point_velocity(q1, qd1, i, p1, v1);
        *wn += Fh[i].N * h * 0.5 * (v0[1] + v1[1]);
        *wf += Fh[i].f * h * 0.5 * (v0[0] + v1[0]);
    }
}

/* One advance's books, and the parts of it accounted to the steps. */
typedef struct advance_books {
    double dE, wn, wf, wg; /* [J] */
} advance_books;

static void book_part(loop *L, const advance_books *b, double from, double to)
{
    const double w = to - from;
    if (w > 0.0) wb_gait_energy(&L->res->gait, w * b->dE, w * b->wn, w * b->wf, w * b->wg);
}

static int finite_state(const double q[4], const double qd[4])
{
    for (int i = 0; i < 4; ++i)
        if (!isfinite(q[i]) || !isfinite(qd[i])) return 0;
    return 1;
}

static void stance_of(const wb_roles *r, int st[2])
{
    st[0] = r->role[0] == WB_STANCE;
    st[1] = r->role[1] == WB_STANCE;
}

static int sign_of(double x)
{
    return (x > 0.0) - (x < 0.0);
}

/* Keeps each guard's side: the sign of its last nonzero value.  A guard
 * that lands on exactly zero at a step's end keeps its side until it
 * leaves zero, so that touching zero and turning back is no crossing
 * wherever the touch falls: inside a step (where the step's ends cannot
 * see it) or on a step's end. */
static void update_sides(loop *L, const double g[WB_NGUARDS])
{
    for (int k = 0; k < WB_NGUARDS; ++k)
        if (g[k] != 0.0) L->side[k] = sign_of(g[k]);
}

/* The crossings of the step from (t0, g0) to (t1, g1), unsorted: every
 * guard nonzero at t1 on the other side of its last nonzero value, at the
 * zero of the guard interpolated linearly between the step's ends (at t0
 * if it was exactly zero there).  A guard exactly zero since the start
 * crosses when it leaves zero, in the direction it leaves. */
static int find_crossings(const loop *L, double t0, double t1, const double g0[WB_NGUARDS],
                          const double g1[WB_NGUARDS], crossing cx[WB_NGUARDS])
{
    int nc = 0;
    for (int k = 0; k < WB_NGUARDS; ++k) {
        const int now = sign_of(g1[k]);
        if (now == 0 || now == L->side[k]) continue;
        const double s = g0[k] != 0.0 ? g0[k] / (g0[k] - g1[k]) : 0.0;
        cx[nc++] = (crossing){t0 + s * (t1 - t0), s, k, now};
    }
    return nc;
}

/* The fraction of the run done at time t: of the time limit, or of a
 * heel-strike limit when there is one (a run limited by strikes alone has
 * a time limit far away: the CLI's --steps sets 1e9 s). */
static double progress_of(const loop *L, double t)
{
    double f = t / L->t_end;
    if (L->max_steps > 0) f = fmax(f, (double)L->res->strikes / L->max_steps);
    if (L->ro->stop_strike > 0) f = fmax(f, (double)L->res->strikes / L->ro->stop_strike);
    return fmin(f, 1.0);
}

static void loop_body(loop *L)
{
    const wb_desc *d = L->d;
    double t0, q0[4], qd0[4], g0[WB_NGUARDS];
    wb_foot_force F[2];
    wb_error err0 = {{0}};
    if (wb_engine_state(L->e, &t0, q0, qd0, &err0) != WB_OK ||
        wb_engine_forces(L->e, &L->roles, F, &err0) != WB_OK) {
        engine_failed(L, &err0, "the engine failed", 0.0);
        if (L->ro->on_progress) L->ro->on_progress(L->ro->user, 1.0);
        return;
    }
    wb_guards(d, &L->roles, t0, q0, g0);
    update_sides(L, g0);
    emit(L, t0, q0, qd0, F, WB_EV_NONE, -1);
    L->E0 = wb_total_energy(d, &L->roles, q0, qd0);
    {
        double pn, pf;
        L->book_pose = wb_walker_pose(d, q0);
        books_at(L, q0, qd0, F, &L->book_E, &L->book_V, &pn, &pf);
        push_sample(&L->book_p, t0, pn, pf);
    }
    L->res->books.e_start = L->res->books.e_end = L->book_E;
    L->window_t = t0;
    double next_progress = 0.0;
    const int locates = (L->e->ops->flags & WB_ENGINE_LOCATES_EVENTS) != 0;
    const int adaptive = (L->e->ops->flags & WB_ENGINE_ADAPTIVE) != 0;

    /* what a fixed-step engine's forces() reports: the force its next step
     * applies (a forced mode: the law at the state), or what its last step
     * applied (the others: read back; engine.h) */
    const int reports_next = L->e->ops->mode == WB_MODE_FORCED;

    while (t0 < L->t_end && !(L->res->fell && !L->ro->past_falls) && !L->res->diverged) {
        if (run_stop) {
            L->res->stopped = 1;
            break;
        }
        wb_foot_force F0[2]; /* the forces at the step's start, for its roles */
        memcpy(F0, F, sizeof F0);
        wb_located ev = {0};
        wb_error err = {{0}};
        if (wb_engine_advance(L->e, &L->roles, L->t_end, &ev, &err) != WB_OK) {
            engine_failed(L, &err, "the engine failed", t0);
            break;
        }
        L->res->engine_steps++;
        double t1, q1[4], qd1[4];
        if (wb_engine_state(L->e, &t1, q1, qd1, &err) != WB_OK) {
            engine_failed(L, &err, "the engine failed reading its state", t0);
            break;
        }
        if (!finite_state(q1, qd1) || !isfinite(t1)) {
            diverge(L, "non-finite state", t1);
            break;
        }
        if (adaptive && over_budget(L, t1)) {
            char why[200];
            snprintf(why, sizeof why,
                     "work budget: the engine needed more than %d steps to advance %g s of simulated time "
                     "(%g steps per simulated second; docs/model.md §7)",
                     WB_BUDGET_STEPS, WB_BUDGET_WINDOW, WB_BUDGET_STEPS / WB_BUDGET_WINDOW);
            diverge(L, why, t1);
            break;
        }
        if (wb_engine_forces(L->e, &L->roles, F, &err) != WB_OK) {
            engine_failed(L, &err, "the engine failed reading its forces", t1);
            break;
        }

        /* The energy books of this step (docs/model.md §7): an adaptive
         * engine's forces are functions of its state, their power
         * integrated on its samples at the steps' ends (the end's with the
         * forces of the roles the step was taken under); a fixed-step
         * engine holds a force through its step, whose work is the
         * energy of its impulse (held_work). */
        advance_books bk;
        {
            double E1, V1, pn1, pf1;
            books_at(L, q1, qd1, F, &E1, &V1, &pn1, &pf1);
            bk.dE = E1 - L->book_E;
            bk.wg = L->book_V - V1;
            if (adaptive) {
                power_integral(&L->book_p, t1, pn1, pf1, &bk.wn, &bk.wf);
                push_sample(&L->book_p, t1, pn1, pf1);
            } else {
                held_work(q0, qd0, q1, qd1, t1 - t0, reports_next ? F0 : F, &bk.wn, &bk.wf);
            }
            L->book_E = E1;
            L->book_V = V1;
            wb_energy_books *B = &L->res->books;
            B->e_end = E1;
            B->work_normal += bk.wn;
            B->work_friction += bk.wf;
            B->work_slope += bk.wg;
            B->residual = B->e_end - B->e_start - B->work_normal - B->work_friction;
        }

        /* The crossings of this step, in time order. */
        crossing cx[WB_NGUARDS];
        int nc = 0;
        if (locates) {
            for (int i = 0; i < ev.n; ++i)
                cx[nc++] = (crossing){t1, 1.0, ev.guard[i], ev.dir[i]};
        } else {
            double g1[WB_NGUARDS];
            wb_guards(d, &L->roles, t1, q1, g1);
            nc = find_crossings(L, t0, t1, g0, g1, cx);
            qsort(cx, (size_t)nc, sizeof cx[0], cmp_crossing);
        }

        /* Account the step piece by piece between crossings. */
        double tp = t0, sp = 0.0;
        const unsigned rev = L->roles.revision;
        for (int c = 0; c < nc && !(L->res->fell && !L->ro->past_falls); ++c) {
            int st[2];
            stance_of(&L->roles, st);
            wb_gait_interval(&L->res->gait, tp, cx[c].t, st);
            tp = cx[c].t;
            /* the books of the step up to the crossing, in proportion to
             * the time (the state is interpolated linearly there too) */
            book_part(L, &bk, sp, cx[c].s);
            sp = cx[c].s;
            double qe[4], qde[4];
            for (int i = 0; i < 4; ++i) {
                /* at the step's end (a located event) the state itself */
                qe[i] = cx[c].s == 1.0 ? q1[i] : q0[i] + cx[c].s * (q1[i] - q0[i]);
                qde[i] = cx[c].s == 1.0 ? qd1[i] : qd0[i] + cx[c].s * (qd1[i] - qd0[i]);
            }
            const int before = L->res->strikes;
            apply_crossing(L, cx[c].guard, cx[c].dir, cx[c].t, qe, qde, F);
            if (L->ro->stop_strike > 0 && before < L->ro->stop_strike && L->res->strikes >= L->ro->stop_strike)
                L->t_end = cx[c].t + L->ro->stop_delay; /* the engine lands there */
            if (L->max_steps > 0 && L->res->strikes >= L->max_steps) {
                L->t_end = cx[c].t; /* stop here */
                break;
            }
        }
        int st[2];
        stance_of(&L->roles, st);
        wb_gait_interval(&L->res->gait, tp, t1, st);
        book_part(L, &bk, sp, 1.0);
        /* The forces at t1 for the roles after this step's events, counted
         * in the step they belong to (a sample just after a heel strike is
         * the new step's). */
        if (L->roles.revision != rev && wb_engine_forces(L->e, &L->roles, F, &err) != WB_OK) {
            engine_failed(L, &err, "the engine failed reading its forces", t1);
            break;
        }
        sample_forces(L, F);
        if (adaptive && L->roles.revision != rev) {
            /* forces of other roles from here: where they change the
             * power, the next advance starts a new curve */
            double pn, pf;
            wb_contact_power(q1, qd1, F, &pn, &pf);
            power_samples *ps = &L->book_p;
            if (pn != ps->pn[ps->n - 1] || pf != ps->pf[ps->n - 1]) {
                ps->n = 0;
                push_sample(ps, t1, pn, pf);
            }
        }

        /* Samples every output_dt; the energy check every 10 ms (a runaway
         * grows exponentially: it is caught within a few checks). */
        if (d->run.output_dt <= 0.0 || t1 - L->last_emit >= d->run.output_dt - 1e-12) {
            emit(L, t1, q1, qd1, F, WB_EV_NONE, -1);
            L->last_emit = t1;
        }
        if (t1 - L->last_energy >= WB_ENERGY_CHECK_DT) {
            L->last_energy = t1;
            if (wb_total_energy(d, &L->roles, q1, qd1) - L->E0 > runaway_margin(d))
                diverge(L, "runaway energy: the walker gained more than m g l", t1);
        }
        if (L->ro->on_progress) {
            /* every 1 % at most; 1 is reported once, at the end */
            const double f = progress_of(L, t1);
            if (f < 1.0 && f >= next_progress) {
                L->ro->on_progress(L->ro->user, f);
                next_progress = f + 0.01;
            }
        }
        t0 = t1;
        memcpy(q0, q1, sizeof q0);
        memcpy(qd0, qd1, sizeof qd0);
        if (!locates) {
            wb_guards(d, &L->roles, t1, q1, g0); /* for the roles now */
            update_sides(L, g0);
        }
        L->res->sim_time = t1;
        memcpy(L->res->final_q, q1, sizeof q1);
        memcpy(L->res->final_qd, qd1, sizeof qd1);
    }
    if (L->ro->on_progress) L->ro->on_progress(L->ro->user, 1.0);
}

void wb_run_engine(wb_engine *e, const wb_desc *d, const wb_run_opts *ro, wb_result *res)
{
    wb_run_opts dflt = wb_run_opts_default();
    if (!ro) ro = &dflt;
    memset(res, 0, sizeof *res);
    snprintf(res->engine, sizeof res->engine, "%s", e->ops->name);
    res->fall_time = NAN;
    wb_gait_init(&res->gait, d);
    res->nparams = e->ops->nparams;
    for (int i = 0; i < e->ops->nparams; ++i) {
        snprintf(res->param_name[i], sizeof res->param_name[i], "%s", e->ops->params[i].name);
        wb_param_format(&e->ops->params[i], e->params.v[i], res->param_value[i], sizeof res->param_value[i]);
    }

    loop L;
    memset(&L, 0, sizeof L);
    L.d = d;
    L.e = e;
    L.ro = ro;
    L.res = res;
    L.t_end = ro->time > 0 ? ro->time : d->run.time;
    L.max_steps = ro->steps >= 0 ? ro->steps : d->run.steps;
    L.last_emit = L.last_energy = -INFINITY;
    const double q[4] = {d->init.x0, d->init.y0, d->init.theta1, d->init.theta2};
    wb_roles_init(&L.roles, d, q);

    const double w0 = clock_s(CLOCK_MONOTONIC), c0 = clock_s(CLOCK_THREAD_CPUTIME_ID);
    loop_body(&L);
    res->wall_time = clock_s(CLOCK_MONOTONIC) - w0;
    res->cpu_time = clock_s(CLOCK_THREAD_CPUTIME_ID) - c0;
    res->summary = wb_gait_summarize(&res->gait, d->run.period_tol);
    res->nstats = wb_engine_stats(e, res->stats, 16);
}

int wb_run(const wb_desc *d, const wb_engine_ops *e, const wb_run_opts *ro, wb_result *res, wb_error *err)
{
    memset(res, 0, sizeof *res);
    wb_engine eng;
    const double w0 = clock_s(CLOCK_MONOTONIC), c0 = clock_s(CLOCK_THREAD_CPUTIME_ID);
    const int rc = wb_engine_create(e, d, NULL, &eng, err);
    if (rc != WB_OK) return rc;
    const double w1 = clock_s(CLOCK_MONOTONIC), c1 = clock_s(CLOCK_THREAD_CPUTIME_ID);
    wb_run_engine(&eng, d, ro, res);
    /* the engine's build is part of the run's cost */
    res->wall_time += w1 - w0;
    res->cpu_time += c1 - c0;
    wb_engine_destroy(&eng);
    return WB_OK;
}
