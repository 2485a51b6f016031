/* walkbench — fixed points of the step-to-step map (fixedpoint.h). */
#include "fixedpoint.h"

#include <gsl/gsl_rng.h>
#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "walkbench/run.h"
#include "walkbench/walker.h"

/* The map is differenced numerically: its integration must be far finer
 * than the difference step (FD_STEP) times the map's slope, and than the
 * residual Newton is asked for. */
#define FP_RTOL 1e-12
#define FP_ATOL 1e-14
#define FD_STEP 1e-6
#define NEWTON_TOL 1e-10
/* With the Jacobian from forward sensitivities (an engine that has them,
 * the reference) Newton converges quadratically, down to the map's own
 * noise: a change of s by 1e-12 changes CVODE's step sequence, and with it
 * P(s) by up to 1.4e-9, 1.2e-10 and 3e-11 at rtol 1e-11, 1e-12 and 1e-13
 * (Table I, measured), where Newton stalls at residuals of 3e-11 (rtol
 * 1e-12) and 3e-12 (1e-13).  So the residual asked is NEWTON_TOL_SENS
 * times the map's rtol, a little above that floor: 1e-10 at the default
 * FP_RTOL (a residual far below 1e-10 would need a tighter integration,
 * and buys nothing: the multipliers move by ~1e-10 for such a change of s,
 * well below the integration's own 3e-10 between rtol 1e-11 and 1e-12). */
#define NEWTON_TOL_SENS 100.0
#define NEWTON_MAX 30
/* A period-n fixed point is of least period m | n when P^m(s) = s to this:
 * at a fixed point solved to NEWTON_TOL, |P^m(s) - s| is of the order of the
 * residual (times the conditioning of dP^n - I), while the points of a
 * genuine period-n orbit are apart by far more (even just past a doubling,
 * by the square root of the distance to it): 100 times Newton's tolerance. */

void wb_fp_section_of(const wb_initial *init, double s[WB_FP_DIM])
{
    s[0] = init->y0;
    s[1] = init->theta1;
    s[2] = init->theta2;
    s[3] = init->vx0;
    s[4] = init->vy0;
    s[5] = init->omega1;
    s[6] = init->omega2;
}

wb_initial wb_fp_initial_of(const double s[WB_FP_DIM])
{
    return (wb_initial){.theta1 = s[1], .theta2 = s[2], .x0 = 0.0, .y0 = s[0],
                        .omega1 = s[5], .omega2 = s[6], .vx0 = s[3], .vy0 = s[4]};
}

static int symmetric(const wb_desc *d)
{
    return memcmp(&d->leg[0], &d->leg[1], sizeof d->leg[0]) == 0;
}

/* The map's state y = (q, qd) on the section, relabelled (swap: legs
 * exchanged) so that the striking leg is leg 1 again; x0 dropped. */
static void relabel(const double y[8], int swap, double out[WB_FP_DIM])
{
    out[0] = y[1];
    out[1] = y[swap ? 3 : 2];
    out[2] = y[swap ? 2 : 3];
    out[3] = y[4];
    out[4] = y[5];
    out[5] = y[swap ? 7 : 6];
    out[6] = y[swap ? 6 : 7];
}

enum { NY = 8 };

typedef struct strike_watch {
    int leg;
    double t;
    /* with sensitivities: */
    wb_engine *eng;                 /* the engine, read at the strike */
    double S[NY * WB_FP_DIM];       /* dy/ds there (column-major) */
    double q[4], qd[4];             /* the state there */
    int sens_rc;                    /* wb_engine_sens's code there */
    wb_error err;
} strike_watch;

static void watch_strike(void *user, const wb_sample *smp)
{
    strike_watch *w = user;
    if (smp->event == WB_EV_HEEL_STRIKE) {
        w->leg = smp->event_leg;
        w->t = smp->t;
        if (w->eng) { /* the engine stopped at the strike it located */
            double ydot[NY];
            memcpy(w->q, smp->q, sizeof w->q);
            memcpy(w->qd, smp->qd, sizeof w->qd);
            w->sens_rc = wb_engine_sens(w->eng, w->S, ydot, &w->err);
        }
    }
}

/* The map's Jacobian from the sensitivities S = dy/ds at the strike (w) and
 * at the run's end (S1, with the vector field F1 there): the end is the
 * strike's time t_s plus the delay, and t_s moves with s where the
 * striking foot's penetration delta reaches 0, so dt_s/ds = -(ddelta/dy S)
 * / (ddelta/dy F) at the strike, and dP/ds = S1 + F1 dt_s/ds (the flow over
 * the delay carries F at the strike into F1).  delta depends on q alone,
 * so ddelta/dy applied to a tangent (dq, .) is wb_walker_foot's delta_dot
 * with dq for the rates, and applied to F the foot's delta_dot itself.  No
 * jump of S at the role events on the way: the law's force is 0 at each
 * and continuous, so is the vector field (docs/model.md §6).  Jstep:
 * column-major, relabelled with swap. */
static void step_jacobian(const wb_desc *d, const strike_watch *w, const double S1[NY * WB_FP_DIM],
                          const double F1[NY], int swap, double Jstep[WB_FP_DIM * WB_FP_DIM])
{
    const wb_pose p = wb_walker_pose(d, w->q);
    const double rate = wb_walker_foot(d, &p, w->leg, w->qd).delta_dot;
    for (int j = 0; j < WB_FP_DIM; ++j) {
        const double *Sj = w->S + NY * j;
        const double dts = -wb_walker_foot(d, &p, w->leg, Sj).delta_dot / rate;
        double col[NY];
        for (int i = 0; i < NY; ++i) col[i] = S1[NY * j + i] + F1[i] * dts;
        relabel(col, swap, Jstep + WB_FP_DIM * j);
    }
}

/* The map's tolerances for the reference: FP_RTOL and FP_ATOL, each
 * unless the description gives the reference its own (a setting:
 * --param reference.rtol=...). */
static int map_tolerances(wb_desc *d, const wb_engine_ops *e, wb_error *err)
{
    if (e->mode != WB_MODE_REFERENCE) return WB_OK;
    wb_params prm;
    const int rc = wb_params_resolve(e, d, &prm, err);
    if (rc != WB_OK) return rc;
    const char *const key[2] = {"rtol", "atol"};
    const double v[2] = {FP_RTOL, FP_ATOL};
    for (int k = 0; k < 2; ++k) {
        const int i = wb_param_index(e, key[k]);
        if (i >= 0 && !prm.given[i] && wb_desc_set_param(d, e->name, key[k], v[k], "fixedpoint", err) != WB_OK)
            return WB_ERR_INPUT;
    }
    return WB_OK;
}

/* One step of the map from s: to the state WB_FP_DELAY after the next heel
 * strike, relabelled (for the symmetric walker) so that the striking leg is
 * leg 1 again.  *period receives the step's period (from strike to strike:
 * the strike's time plus the delay the step began with), *length the hip's
 * advance over the step, which on a periodic gait is the step length.
 * Jstep (nullable; an engine with sensitivities only) receives the step's
 * Jacobian dP/ds, column-major, from them.  Returns 0; -1 if the walker
 * fell, diverged or did not strike; or the engine's error code (err filled)
 * if it could not run at all -- bad input for that engine or a failure of
 * it, not a result of the state. */
static int one_step(const wb_desc *base, const wb_engine_ops *e, const double s[WB_FP_DIM], double out[WB_FP_DIM],
                    double *period, double *length, double *Jstep, wb_error *err)
{
    wb_desc d = *base;
    d.init = wb_fp_initial_of(s);
    int rc = map_tolerances(&d, e, err);
    if (rc != WB_OK) return rc;
    strike_watch w = {.leg = -1};
    wb_run_opts ro = wb_run_opts_default();
    ro.time = 10.0; /* a step is well under a second; 3 s without one is a fall */
    ro.steps = 0;
    ro.stop_strike = 1;
    ro.stop_delay = WB_FP_DELAY;
    ro.on_sample = watch_strike;
    ro.user = &w;
    wb_result r;
    double S1[NY * WB_FP_DIM], F1[NY];
    if (!Jstep) {
        rc = wb_run(&d, e, &ro, &r, err);
        if (rc != WB_OK) return rc;
    } else { /* the engine in hand, its sensitivities to s from the start */
        wb_engine eng;
        rc = wb_engine_create(e, &d, NULL, &eng, err);
        if (rc != WB_OK) return rc;
        double S0[NY * WB_FP_DIM] = {0}; /* s embedded in y: x0's row 0 */
        for (int j = 0; j < WB_FP_DIM; ++j) S0[NY * j + j + 1] = 1.0;
        rc = wb_engine_sens_start(&eng, WB_FP_DIM, S0, err);
        if (rc != WB_OK) {
            wb_engine_destroy(&eng);
            return rc;
        }
        w.eng = &eng;
        wb_run_engine(&eng, &d, &ro, &r);
        rc = w.leg >= 0 ? w.sens_rc : WB_OK;
        if (rc != WB_OK) *err = w.err;
        if (rc == WB_OK) rc = wb_engine_sens(&eng, S1, F1, err);
        wb_engine_destroy(&eng);
        if (rc != WB_OK) {
            wb_result_free(&r);
            return rc;
        }
    }
    const int ok = !r.fell && !r.diverged && r.strikes == 1 && w.leg >= 0;
    if (ok) {
        double y[NY];
        memcpy(y, r.final_q, sizeof r.final_q);
        memcpy(y + 4, r.final_qd, sizeof r.final_qd);
        const int swap = symmetric(base) && w.leg == 1;
        relabel(y, swap, out);
        if (period) *period = w.t + WB_FP_DELAY;
        if (length) *length = r.final_q[0];
        if (Jstep) step_jacobian(&d, &w, S1, F1, swap, Jstep);
    } else if (Jstep && r.diverged) {
        snprintf(err->msg, sizeof err->msg, "%s", r.diverge_reason); /* for sens_jacobian */
    }
    wb_result_free(&r);
    return ok ? 0 : -1;
}

/* P^n; returns as one_step. */
static int map_n(const wb_desc *d, const wb_engine_ops *e, int n, const double s[WB_FP_DIM], double out[WB_FP_DIM],
                 double *length, double *period, wb_error *err)
{
    double cur[WB_FP_DIM], nxt[WB_FP_DIM], T = 0, L = 0;
    memcpy(cur, s, sizeof cur);
    for (int k = 0; k < n; ++k) {
        double t, x;
        const int rc = one_step(d, e, cur, nxt, &t, &x, NULL, err);
        if (rc != 0) return rc;
        T += t;
        L += x;
        memcpy(cur, nxt, sizeof cur);
    }
    memcpy(out, cur, sizeof cur);
    if (period) *period = T / n;
    if (length) *length = L / n;
    return 0;
}

int wb_fp_map(const wb_desc *d, const wb_engine_ops *e, int n, const double s[WB_FP_DIM],
              double out[WB_FP_DIM], double *length, double *period)
{
    wb_error err = {{0}};
    return map_n(d, e, n, s, out, length, period, &err) == 0 ? 0 : -1;
}

/* How dP^n/ds is had (jacobian or sens_jacobian): column-major for
 * LAPACK; returns as one_step. */
typedef int jacobian_fn(const wb_desc *d, const wb_engine_ops *e, int n, const double s[WB_FP_DIM],
                        double J[WB_FP_DIM * WB_FP_DIM], wb_error *err);

/* dP^n/ds by central differences of step h. */
static int jacobian_step(const wb_desc *d, const wb_engine_ops *e, int n, const double s[WB_FP_DIM], double h,
                         double J[WB_FP_DIM * WB_FP_DIM], wb_error *err)
{
    for (int c = 0; c < WB_FP_DIM; ++c) {
        double sp[WB_FP_DIM], sm[WB_FP_DIM], fp[WB_FP_DIM], fm[WB_FP_DIM];
        memcpy(sp, s, sizeof sp);
        memcpy(sm, s, sizeof sm);
        sp[c] += h;
        sm[c] -= h;
        int rc = map_n(d, e, n, sp, fp, NULL, NULL, err);
        if (rc == 0) rc = map_n(d, e, n, sm, fm, NULL, NULL, err);
        if (rc != 0) return rc;
        for (int r = 0; r < WB_FP_DIM; ++r) J[c * WB_FP_DIM + r] = (fp[r] - fm[r]) / (2 * h);
    }
    return 0;
}

static int jacobian(const wb_desc *d, const wb_engine_ops *e, int n, const double s[WB_FP_DIM],
                    double J[WB_FP_DIM * WB_FP_DIM], wb_error *err)
{
    return jacobian_step(d, e, n, s, FD_STEP, J, err);
}

/* dP^n/ds from forward sensitivities: each step's (one_step's Jstep),
 * multiplied along the orbit.  A step the map makes but the sensitivities'
 * run does not (it diverged: on Garcia's walker, whose impact is a spring
 * of k = 1e7 in scaled units, the sensitivities' error test asks for more
 * steps than the run loop's work budget allows at the strike) is
 * WB_ERR_UNSUPPORTED, with the run's reason: not a fall of the walker. */
static int sens_jacobian(const wb_desc *d, const wb_engine_ops *e, int n, const double s[WB_FP_DIM],
                         double J[WB_FP_DIM * WB_FP_DIM], wb_error *err)
{
    double cur[WB_FP_DIM], nxt[WB_FP_DIM], Jk[WB_FP_DIM * WB_FP_DIM], P[WB_FP_DIM * WB_FP_DIM];
    memcpy(cur, s, sizeof cur);
    for (int k = 0; k < n; ++k) {
        const int rc = one_step(d, e, cur, nxt, NULL, NULL, Jk, err);
        if (rc < 0 && err->msg[0]) {
            char why[sizeof err->msg];
            snprintf(why, sizeof why, "%s", err->msg);
            if (one_step(d, e, cur, nxt, NULL, NULL, NULL, err) == 0)
                return wb_fail(err, WB_ERR_UNSUPPORTED, "%s: its sensitivities' run diverged where the map's did not "
                                                        "(%.300s)", e->name, why);
        }
        if (rc != 0) return rc;
        if (k == 0) {
            memcpy(J, Jk, sizeof Jk);
        } else { /* J := Jk J */
            for (int c = 0; c < WB_FP_DIM; ++c)
                for (int r = 0; r < WB_FP_DIM; ++r) {
                    double acc = 0.0;
                    for (int m = 0; m < WB_FP_DIM; ++m) acc += Jk[m * WB_FP_DIM + r] * J[c * WB_FP_DIM + m];
                    P[c * WB_FP_DIM + r] = acc;
                }
            memcpy(J, P, sizeof P);
        }
        memcpy(cur, nxt, sizeof cur);
    }
    return 0;
}

int wb_fp_sens_jacobian(const wb_desc *d, const wb_engine_ops *e, int n, const double s[WB_FP_DIM],
                        double J[WB_FP_DIM * WB_FP_DIM])
{
    wb_error err = {{0}};
    if (!wb_engine_has_sens(e) || n < 1) return -1;
    return sens_jacobian(d, e, n, s, J, &err) == 0 ? 0 : -1;
}


/* ---- the Jacobian by least squares on the slow manifold ---------------
 *
 * A fixed-step engine's map is piecewise smooth: within a piece of the
 * section (about 1e-5 wide in theta1 at dt = 1e-4) the heel strike falls
 * in the same engine step, so a difference step inside a piece measures a
 * "local" derivative that misses the strike time's sensitivity; steps of
 * 1e-3 and more see the map's true slope, with the pieces' jumps on top as
 * a roughness.  And the contact's two fast coordinates (y0, vy0: the
 * stance foot on its Hertz spring) cannot be perturbed by 1e-3 without a
 * penetration change far outside the linear range.  So:
 *
 *  1. K pairs s +- delta_k, delta_k random signs times h times each slow
 *     coordinate's scale (theta1, theta2, vx0, omega1, omega2), are
 *     mapped LSQ_SETTLE times: the images approach the gait's slow
 *     manifold, their fast coordinates functions of the slow ones (the
 *     off-manifold part shrinks by the fast multipliers, 0.005 and less
 *     on Table I, per map).  One settling map is not enough: the stance
 *     coordinates' slope is large, and the 0.5 % left off the manifold
 *     biased the reference's |lambda| by +0.047 (0.537 for 0.490); after
 *     three, by 2.6e-5 (h = 1e-3).
 *  2. The settled images a+-_k are mapped once more, b+-_k = P(a+-_k).
 *     The slow part of (b+ - b-) regressed on that of (a+ - a-)
 *     (LAPACKE_dgelsd, no intercept: a pair's quadratic terms cancel) is
 *     the map's Jacobian on the manifold, J_red (5 x 5); the directions
 *     the images do not span (the settling has shrunk them below
 *     LSQ_RCOND of the largest) get no coefficient, and their multipliers
 *     come out 0: what is resolved is the dominant ones.
 *  3. The fit's residuals are the map's roughness (it sets Newton's
 *     tolerance); a pairs bootstrap of the regression (LSQ_BOOT resamples)
 *     gives each multiplier's standard uncertainty.
 *  4. h climbs LSQ_STEPS until that uncertainty of the dominant modulus is
 *     below LSQ_TARGET, or two steps running have not cut it by a third:
 *     the smallest step the map's roughness allows (the bias grows with
 *     h: on the reference, 2.6e-5 at 1e-3, 7e-5 at 2e-3, 1.3e-3 at 1e-2;
 *     docs/studies.md).
 */
#define LSQ_PAIRS 24
#define LSQ_RCOND 1e-2
#define LSQ_BOOT 200
#define LSQ_SEED 24u
#define LSQ_NEWTON_MAX 8
#define LSQ_SETTLE 3
#define LSQ_TARGET 0.005
#define LSQ_LEVEL (2.0 / 3.0)
static const double LSQ_STEPS[] = {1e-3, 2e-3, 5e-3, 1e-2, 2e-2};
enum { LSQ_NSTEPS = sizeof LSQ_STEPS / sizeof LSQ_STEPS[0] };
enum { NSLOW = 5 };
static const int slow_coord[NSLOW] = {1, 2, 3, 5, 6};

static double coord_scale(const double *s, int i)
{
    return fmax(fabs(s[i]), 0.1);
}

typedef struct lsq_fit {
    double a[WB_FP_DIM];            /* P^n(s) */
    double b[WB_FP_DIM];            /* P^n(P^n(s)) */
    double J[NSLOW * NSLOW];        /* J_red, column-major */
    double H[2 * NSLOW];            /* d(y0, vy0)/d(slow) on the manifold, column-major */
    double noise;                   /* the map's roughness: the largest output's residual std, SI */
    double noise_length;            /* the same of the step length [m] */
    double noise_state[WB_FP_DIM];  /* each coordinate's, SI */
    double re[NSLOW], im[NSLOW];    /* J_red's eigenvalues, by modulus descending */
    double u_mod[NSLOW], u_re[NSLOW], u_im[NSLOW]; /* their bootstrap standard deviations */
    int maps;
    double h;                       /* the relative step */
} lsq_fit;

/* Eigenvalues of the column-major n x n A (destroyed), by modulus
 * descending, a complex pair with the positive imaginary part first. */
static int eig_sorted(int n, double *A, double *re, double *im)
{
    double wr[WB_FP_DIM], wi[WB_FP_DIM], vl[1], vr[1];
    if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', n, A, n, wr, wi, vl, 1, vr, 1) != 0) return -1;
    int idx[WB_FP_DIM];
    for (int i = 0; i < n; ++i) idx[i] = i;
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            const double mi = hypot(wr[idx[i]], wi[idx[i]]), mj = hypot(wr[idx[j]], wi[idx[j]]);
            if (mj > mi || (mj == mi && wi[idx[j]] > wi[idx[i]])) {
                const int t = idx[i];
                idx[i] = idx[j];
                idx[j] = t;
            }
        }
    for (int i = 0; i < n; ++i) {
        re[i] = wr[idx[i]];
        im[i] = wi[idx[i]];
    }
    return 0;
}

/* Row-major design X (k x NSLOW) and responses Y (k x ny): the least
 * squares coefficients into C (NSLOW x ny, row-major); X, Y destroyed.
 * Returns 0 or -1. */
static int fit(int k, double *X, int ny, double *Y, double *C)
{
    double sv[NSLOW];
    lapack_int rank;
    if (LAPACKE_dgelsd(LAPACK_ROW_MAJOR, k, NSLOW, ny, X, NSLOW, Y, ny, sv, LSQ_RCOND, &rank) != 0) return -1;
    memcpy(C, Y, sizeof(double) * NSLOW * ny);
    return 0;
}

/* J_red (column-major) from the pairs rows[] of the differences. */
static int fit_jred(int k, const int *rows, const double *dA, const double *dB, double *J)
{
    double X[LSQ_PAIRS * NSLOW], Y[LSQ_PAIRS * NSLOW], C[NSLOW * NSLOW];
    for (int r = 0; r < k; ++r)
        for (int j = 0; j < NSLOW; ++j) {
            X[r * NSLOW + j] = dA[rows[r] * NSLOW + j];
            Y[r * NSLOW + j] = dB[rows[r] * NSLOW + j];
        }
    if (fit(k, X, NSLOW, Y, C)) return -1;
    /* dB = dA C, so J = C^T: J[i][j] = C[j][i]; column-major J[j * NSLOW + i] */
    for (int i = 0; i < NSLOW; ++i)
        for (int j = 0; j < NSLOW; ++j) J[j * NSLOW + i] = C[j * NSLOW + i];
    return 0;
}

static int lsq_jacobian(const wb_desc *d, const wb_engine_ops *e, int n, const double s[WB_FP_DIM], double h,
                        lsq_fit *f, wb_error *err)
{
    enum { K = LSQ_PAIRS };
    double ap[K][WB_FP_DIM], am[K][WB_FP_DIM], bp[K][WB_FP_DIM], bm[K][WB_FP_DIM], Lp[K], Lm[K];
    int rc = map_n(d, e, n, s, f->a, NULL, NULL, err);
    if (rc == 0) rc = map_n(d, e, n, f->a, f->b, NULL, NULL, err);
    if (rc != 0) return rc;
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    if (!g) return wb_fail(err, WB_ERR_SOLVER, "out of memory");
    gsl_rng_set(g, LSQ_SEED);
    for (int k = 0; k < K && rc == 0; ++k) {
        double sp[WB_FP_DIM], sm[WB_FP_DIM];
        memcpy(sp, s, sizeof sp);
        memcpy(sm, s, sizeof sm);
        for (int j = 0; j < NSLOW; ++j) {
            const int c = slow_coord[j];
            const double dl = (gsl_rng_uniform(g) < 0.5 ? -1 : 1) * h * coord_scale(s, c);
            sp[c] += dl;
            sm[c] -= dl;
        }
        for (int m = 0; m < LSQ_SETTLE && rc == 0; ++m) {
            rc = map_n(d, e, n, sp, ap[k], NULL, NULL, err);
            if (rc == 0) rc = map_n(d, e, n, sm, am[k], NULL, NULL, err);
            memcpy(sp, ap[k], sizeof sp);
            memcpy(sm, am[k], sizeof sm);
        }
        if (rc == 0) rc = map_n(d, e, n, ap[k], bp[k], &Lp[k], NULL, err);
        if (rc == 0) rc = map_n(d, e, n, am[k], bm[k], &Lm[k], NULL, err);
    }
    f->maps = 2 + 2 * K * (LSQ_SETTLE + 1);
    f->h = h;
    if (rc != 0) {
        gsl_rng_free(g);
        return rc;
    }
    double dA[K * NSLOW], dB[K * NSLOW], dF[K * (WB_FP_DIM + 1)], dY[K * 2];
    for (int k = 0; k < K; ++k) {
        for (int j = 0; j < NSLOW; ++j) {
            dA[k * NSLOW + j] = ap[k][slow_coord[j]] - am[k][slow_coord[j]];
            dB[k * NSLOW + j] = bp[k][slow_coord[j]] - bm[k][slow_coord[j]];
        }
        for (int i = 0; i < WB_FP_DIM; ++i) dF[k * (WB_FP_DIM + 1) + i] = bp[k][i] - bm[k][i];
        dF[k * (WB_FP_DIM + 1) + WB_FP_DIM] = Lp[k] - Lm[k];
        dY[k * 2 + 0] = ap[k][0] - am[k][0];
        dY[k * 2 + 1] = ap[k][4] - am[k][4];
    }
    int rows[K];
    for (int k = 0; k < K; ++k) rows[k] = k;
    int bad = fit_jred(K, rows, dA, dB, f->J);
    /* the fast coordinates on the manifold, and the residuals of every output */
    double X[K * NSLOW], C[NSLOW * (WB_FP_DIM + 1)], Y2[K * (WB_FP_DIM + 1)];
    memcpy(X, dA, sizeof X);
    memcpy(Y2, dY, sizeof dY);
    if (!bad) bad = fit(K, X, 2, Y2, C);
    for (int j = 0; j < NSLOW && !bad; ++j) {
        f->H[j * 2 + 0] = C[j * 2 + 0];
        f->H[j * 2 + 1] = C[j * 2 + 1];
    }
    memcpy(X, dA, sizeof X);
    memcpy(Y2, dF, sizeof dF);
    if (!bad) bad = fit(K, X, WB_FP_DIM + 1, Y2, C);
    f->noise = 0;
    for (int i = 0; i <= WB_FP_DIM && !bad; ++i) {
        double rss = 0;
        for (int k = 0; k < K; ++k) {
            double pred = 0;
            for (int j = 0; j < NSLOW; ++j) pred += dA[k * NSLOW + j] * C[j * (WB_FP_DIM + 1) + i];
            rss += pow(dF[k * (WB_FP_DIM + 1) + i] - pred, 2);
        }
        /* a difference of two maps carries twice one map's variance */
        const double sd = sqrt(rss / (K - NSLOW) / 2);
        if (i < WB_FP_DIM) {
            f->noise = fmax(f->noise, sd);
            f->noise_state[i] = sd;
        } else {
            f->noise_length = sd;
        }
    }
    double A[NSLOW * NSLOW];
    memcpy(A, f->J, sizeof A);
    if (!bad) bad = eig_sorted(NSLOW, A, f->re, f->im);
    /* pairs bootstrap */
    double sm_[NSLOW] = {0}, sm2[NSLOW] = {0}, sr[NSLOW] = {0}, sr2[NSLOW] = {0}, si[NSLOW] = {0}, si2[NSLOW] = {0};
    for (int b = 0; b < LSQ_BOOT && !bad; ++b) {
        for (int k = 0; k < K; ++k) rows[k] = (int)gsl_rng_uniform_int(g, K);
        double Jb[NSLOW * NSLOW], re[NSLOW], im[NSLOW];
        if (fit_jred(K, rows, dA, dB, Jb) || eig_sorted(NSLOW, Jb, re, im)) continue;
        for (int i = 0; i < NSLOW; ++i) {
            const double m = hypot(re[i], im[i]);
            sm_[i] += m;
            sm2[i] += m * m;
            sr[i] += re[i];
            sr2[i] += re[i] * re[i];
            si[i] += fabs(im[i]);
            si2[i] += im[i] * im[i];
        }
    }
    gsl_rng_free(g);
    if (bad) return wb_fail(err, WB_ERR_SOLVER, "the least-squares fit of the Jacobian failed");
    for (int i = 0; i < NSLOW; ++i) {
        const double B = LSQ_BOOT;
        f->u_mod[i] = sqrt(fmax(0, sm2[i] / B - pow(sm_[i] / B, 2)));
        f->u_re[i] = sqrt(fmax(0, sr2[i] / B - pow(sr[i] / B, 2)));
        f->u_im[i] = sqrt(fmax(0, si2[i] / B - pow(si[i] / B, 2)));
    }
    return 0;
}

/* lsq_jacobian at the smallest of LSQ_STEPS whose dominant modulus is
 * known to LSQ_TARGET, or (none is) at the one that knows it best, the
 * climb ending where a larger step no longer helps; h0 > 0: at that step
 * alone. */
static int lsq_ladder(const wb_desc *d, const wb_engine_ops *e, int n, const double s[WB_FP_DIM], double h0,
                      lsq_fit *f, wb_error *err)
{
    if (h0 > 0) return lsq_jacobian(d, e, n, s, h0, f, err);
    lsq_fit best = {0}, cur;
    int have = 0, flat = 0;
    for (int i = 0; i < LSQ_NSTEPS; ++i) {
        const int rc = lsq_jacobian(d, e, n, s, LSQ_STEPS[i], &cur, err);
        if (rc > 0) return rc;
        if (rc < 0) break; /* the walker fell from a pair: larger steps will too */
        const int better = !have || cur.u_mod[0] < best.u_mod[0];
        /* past the noise's rule (u falling as 1/h) the nonlinearity takes
         * over: stop when two larger steps running have not cut the best
         * uncertainty by a third (one may not: u is itself an estimate) */
        flat = have && !(cur.u_mod[0] < LSQ_LEVEL * best.u_mod[0]) ? flat + 1 : 0;
        if (better) best = cur;
        have = 1;
        if (cur.u_mod[0] <= LSQ_TARGET || flat == 2) break;
    }
    if (!have) return -1;
    *f = best;
    return 0;
}

static double max_abs(const double *v, int n)
{
    double m = 0;
    for (int i = 0; i < n; ++i) m = fmax(m, fabs(v[i]));
    return m;
}

/* *period = the least divisor m of n with P^m(s) = s to tol (n if
 * none), and for m < n *residual = |P^m(s) - s|.  Returns 0, or an engine
 * error code. */
static int least_period(const wb_desc *d, const wb_engine_ops *e, int n, const double s[WB_FP_DIM], double tol,
                        double *residual, int *period, wb_error *err)
{
    *period = n;
    for (int m = 1; m < n; ++m) {
        if (n % m) continue;
        double Pm[WB_FP_DIM], F[WB_FP_DIM];
        const int rc = map_n(d, e, m, s, Pm, NULL, NULL, err);
        if (rc > 0) return rc;
        if (rc < 0) continue; /* P^n(s) exists, so P^m(s) does: not reached */
        for (int i = 0; i < WB_FP_DIM; ++i) F[i] = Pm[i] - s[i];
        const double r = max_abs(F, WB_FP_DIM);
        if (r < tol) {
            *period = m;
            *residual = r;
            break;
        }
    }
    return 0;
}

/* A run that could not be made (rc > 0) is an error of the solve; a fall
 * (rc < 0) is recorded in fp->why, and the solve ends without a fixed point. */
#define FP_RUN(call, why_text)                                                 \
    do {                                                                       \
        const int rc_ = (call);                                                \
        if (rc_ > 0) return rc_;                                               \
        if (rc_ < 0) {                                                         \
            snprintf(fp->why, sizeof fp->why, "%s", why_text);                 \
            return WB_OK;                                                      \
        }                                                                      \
    } while (0)

const char *wb_fp_method_name(wb_fp_method m)
{
    switch (m) {
    case WB_FP_AUTO: return "auto";
    case WB_FP_CENTRAL: return "central";
    case WB_FP_LSQ: return "least_squares";
    case WB_FP_SENS: return "sensitivities";
    }
    return "?";
}

/* Newton with the Jacobian jac (central differences or sensitivities), from
 * s (updated): the map is smooth and its residual falls to fp->tol. */
static int newton_central(const wb_desc *d, const wb_engine_ops *e, int n, double s[WB_FP_DIM], jacobian_fn *jac,
                          wb_fixedpoint *fp, wb_error *err)
{
    double F[WB_FP_DIM], Ps[WB_FP_DIM];
    for (fp->iterations = 0; fp->iterations <= NEWTON_MAX; ++fp->iterations) {
        FP_RUN(map_n(d, e, n, s, Ps, NULL, NULL, err), "the walker fell from a Newton iterate");
        for (int i = 0; i < WB_FP_DIM; ++i) F[i] = Ps[i] - s[i];
        fp->residual = max_abs(F, WB_FP_DIM);
        if (fp->residual < fp->tol) {
            fp->converged = 1;
            break;
        }
        if (fp->iterations == NEWTON_MAX) break;
        double A[WB_FP_DIM * WB_FP_DIM], b[WB_FP_DIM];
        lapack_int piv[WB_FP_DIM];
        FP_RUN(jac(d, e, n, s, A, err), "the walker fell near a Newton iterate");
        for (int i = 0; i < WB_FP_DIM; ++i) {
            A[i * WB_FP_DIM + i] -= 1.0; /* dP - I */
            b[i] = -F[i];
        }
        if (LAPACKE_dgesv(LAPACK_COL_MAJOR, WB_FP_DIM, 1, A, WB_FP_DIM, piv, b, WB_FP_DIM) != 0) {
            snprintf(fp->why, sizeof fp->why, "dP - I is singular: a multiplier at +1 (a fold)");
            return WB_OK;
        }
        /* a damped step: halve it while the residual does not fall */
        double lambda = 1.0;
        for (int tries = 0; tries < 8; ++tries, lambda *= 0.5) {
            double st[WB_FP_DIM], pt[WB_FP_DIM];
            for (int i = 0; i < WB_FP_DIM; ++i) st[i] = s[i] + lambda * b[i];
            const int rc = map_n(d, e, n, st, pt, NULL, NULL, err);
            if (rc > 0) return rc;
            if (rc < 0) continue;
            double r = 0;
            for (int i = 0; i < WB_FP_DIM; ++i) r = fmax(r, fabs(pt[i] - st[i]));
            if (r < fp->residual || tries == 7) {
                memcpy(s, st, sizeof s[0] * WB_FP_DIM);
                break;
            }
        }
    }
    return WB_OK;
}

/* Newton on the slow manifold with least-squares Jacobians, from s
 * (updated; on return the fit at s in *f when converged): from the image
 * a = P(s), the step solves (J_red - I) dz = -(P(a) - a) in the slow
 * coordinates and moves the fast ones along the manifold (H dz).  The
 * residual asked is 5 times the map's roughness measured by the fit at
 * each iterate (NEWTON_TOL when that is smaller). */
static int newton_lsq(const wb_desc *d, const wb_engine_ops *e, int n, double s[WB_FP_DIM], wb_fixedpoint *fp,
                      lsq_fit *f, wb_error *err)
{
    for (fp->iterations = 0; fp->iterations <= LSQ_NEWTON_MAX; ++fp->iterations) {
        FP_RUN(lsq_ladder(d, e, n, s, fp->iterations ? f->h : 0, f, err), "the walker fell near a Newton iterate");
        fp->step = f->h;
        fp->noise = f->noise;
        fp->tol = fmax(NEWTON_TOL, 5 * f->noise);
        fp->maps = f->maps;
        double F[WB_FP_DIM];
        for (int i = 0; i < WB_FP_DIM; ++i) F[i] = f->a[i] - s[i];
        fp->residual = max_abs(F, WB_FP_DIM);
        if (fp->residual < fp->tol) {
            fp->converged = 1;
            break;
        }
        if (fp->iterations == LSQ_NEWTON_MAX) break;
        double A[NSLOW * NSLOW], b[NSLOW];
        lapack_int piv[NSLOW];
        memcpy(A, f->J, sizeof A);
        for (int j = 0; j < NSLOW; ++j) {
            A[j * NSLOW + j] -= 1.0;
            b[j] = -(f->b[slow_coord[j]] - f->a[slow_coord[j]]);
        }
        if (LAPACKE_dgesv(LAPACK_COL_MAJOR, NSLOW, 1, A, NSLOW, piv, b, NSLOW) != 0) {
            snprintf(fp->why, sizeof fp->why, "dP - I is singular: a multiplier at +1 (a fold)");
            return WB_OK;
        }
        double st[WB_FP_DIM];
        memcpy(st, f->a, sizeof st);
        for (int j = 0; j < NSLOW; ++j) {
            st[slow_coord[j]] += b[j];
            st[0] += f->H[j * 2 + 0] * b[j];
            st[4] += f->H[j * 2 + 1] * b[j];
        }
        memcpy(s, st, sizeof st);
    }
    return WB_OK;
}

static void sort_multipliers(wb_fixedpoint *fp, int n, const double *re, const double *im)
{
    fp->nmult = n;
    fp->stable = 1;
    for (int i = 0; i < n; ++i) {
        fp->mult_re[i] = re[i];
        fp->mult_im[i] = im[i];
        if (hypot(re[i], im[i]) >= 1.0) fp->stable = 0;
    }
    fp->max_mult = hypot(fp->mult_re[0], fp->mult_im[0]);
}

/* The map's rtol for e (map_tolerances's), or 0 for an engine without one. */
static double map_rtol(const wb_desc *base, const wb_engine_ops *e, wb_error *err)
{
    wb_desc d = *base;
    wb_params prm;
    const int i = wb_param_index(e, "rtol");
    if (i < 0 || map_tolerances(&d, e, err) != WB_OK || wb_params_resolve(e, &d, &prm, err) != WB_OK) return 0;
    return prm.v[i];
}

/* The multipliers by central differences, and their uncertainty from the
 * same at twice the step: the truncation error of central differences
 * grows as h^2 and their rounding error as 1/h, so the difference between
 * the two bounds the error at h by (for truncation) a third of it or (for
 * rounding) the whole of it: the whole of it is taken.  From sensitivities
 * (method WB_FP_SENS), the second Jacobian is the sensitivities' at ten
 * times the map's rtol, at the same fixed point: their error falls with
 * the tolerance, so the difference bounds the error at rtol by a ninth of
 * it (measured on Table I: 3e-10 apart between 1e-11 and 1e-12, where
 * rtol 1e-12 is 4e-11 from 1e-13): the whole of it is taken. */
static int central_multipliers(const wb_desc *d, const wb_engine_ops *e, int m, const double s[WB_FP_DIM],
                               int with_u, wb_fixedpoint *fp, wb_error *err)
{
    double J[WB_FP_DIM * WB_FP_DIM], J2[WB_FP_DIM * WB_FP_DIM], re[WB_FP_DIM], im[WB_FP_DIM], re2[WB_FP_DIM],
        im2[WB_FP_DIM];
    if (fp->method == WB_FP_SENS) {
        wb_desc loose = *d;
        const double rtol = map_rtol(d, e, err);
        if (wb_desc_set_param(&loose, e->name, "rtol", fmin(10 * rtol, 0.1), "fixedpoint", err) != WB_OK)
            return WB_ERR_INPUT;
        FP_RUN(sens_jacobian(d, e, m, s, J, err), "the walker fell near the fixed point");
        if (with_u) FP_RUN(sens_jacobian(&loose, e, m, s, J2, err), "the walker fell near the fixed point");
    } else {
        FP_RUN(jacobian(d, e, m, s, J, err), "the walker fell near the fixed point");
        if (with_u)
            FP_RUN(jacobian_step(d, e, m, s, 2 * FD_STEP, J2, err), "the walker fell near the fixed point");
    }
    if (!with_u) memcpy(J2, J, sizeof J2);
    if (eig_sorted(WB_FP_DIM, J, re, im) || eig_sorted(WB_FP_DIM, J2, re2, im2)) {
        snprintf(fp->why, sizeof fp->why, "the eigenvalue solver failed");
        return WB_OK;
    }
    sort_multipliers(fp, WB_FP_DIM, re, im);
    for (int i = 0; i < WB_FP_DIM; ++i) {
        fp->mult_u[i] = with_u ? fabs(hypot(re[i], im[i]) - hypot(re2[i], im2[i])) : NAN;
        fp->mult_u_re[i] = with_u ? fabs(re[i] - re2[i]) : NAN;
        fp->mult_u_im[i] = with_u ? fabs(fabs(im[i]) - fabs(im2[i])) : NAN;
    }
    fp->max_mult_u = fp->mult_u[0];
    fp->maps = fp->method == WB_FP_SENS ? 2 : 4 * WB_FP_DIM;
    fp->step = fp->method == WB_FP_SENS ? 0 : FD_STEP;
    fp->converged = 1;
    return WB_OK;
}

static int solve_with(const wb_desc *d, const wb_engine_ops *e, int n, const double *guess, wb_fp_method method,
                      int with_u, wb_fixedpoint *fp, wb_error *err);

int wb_fp_solve_with(const wb_desc *d, const wb_engine_ops *e, int n, const double *guess, wb_fp_method method,
                     wb_fixedpoint *fp, wb_error *err)
{
    const int with_u = !((int)method & WB_FP_NO_UNCERTAINTY);
    method = (wb_fp_method)((int)method & ~WB_FP_NO_UNCERTAINTY);
    const int rc = solve_with(d, e, n, guess, method, with_u, fp, err);
    if (rc != WB_ERR_UNSUPPORTED || method != WB_FP_AUTO || fp->method != WB_FP_SENS) return rc;
    /* the sensitivities could not be integrated where the map could
     * (sens_jacobian): the engine's other method */
    err->msg[0] = '\0';
    return solve_with(d, e, n, guess, e->mode == WB_MODE_REFERENCE ? WB_FP_CENTRAL : WB_FP_LSQ, with_u, fp, err);
}

static int solve_with(const wb_desc *d, const wb_engine_ops *e, int n, const double *guess, wb_fp_method method,
                      int with_u, wb_fixedpoint *fp, wb_error *err)
{
    memset(fp, 0, sizeof *fp);
    fp->period = n;
    /* the one place the Jacobian's method is chosen: from sensitivities
     * where the engine integrates them */
    if (method == WB_FP_AUTO)
        method = wb_engine_has_sens(e) ? WB_FP_SENS : e->mode == WB_MODE_REFERENCE ? WB_FP_CENTRAL : WB_FP_LSQ;
    fp->method = method;
    fp->tol = NEWTON_TOL;
    if (method == WB_FP_SENS) {
        if (!wb_engine_has_sens(e))
            return wb_fail(err, WB_ERR_INPUT, "%s integrates no sensitivities: its Jacobian is by central differences "
                                              "or least squares", e->name);
        const double rtol = map_rtol(d, e, err);
        if (rtol > 0) fp->tol = NEWTON_TOL_SENS * rtol;
    }
    if (n < 1 || n > 16) return wb_fail(err, WB_ERR_INPUT, "a period of %d steps: expected 1 to 16", n);
    if (!symmetric(d) && n % 2)
        return wb_fail(err, WB_ERR_INPUT, "a period of %d steps: the legs differ, so a gait's period is even "
                                          "(the legs are relabelled only for the symmetric walker)", n);
    double s[WB_FP_DIM];
    if (guess && method == WB_FP_LSQ) {
        /* a rough map's Newton from a guess afar (the continuation's last
         * value) can fall in its pairs' settling maps: walk from the guess
         * first, and start from the walk's state that moved least */
        double cur[WB_FP_DIM], nx[WB_FP_DIM], best = INFINITY;
        memcpy(s, guess, sizeof s);
        memcpy(cur, guess, sizeof cur);
        for (int k = 0; k <= 40; ++k) {
            const int rc = map_n(d, e, n, cur, nx, NULL, NULL, err);
            if (rc > 0) return rc;
            if (rc < 0) break;
            double r = 0;
            for (int i = 0; i < WB_FP_DIM; ++i) r = fmax(r, fabs(nx[i] - cur[i]));
            if (r < best) {
                best = r;
                memcpy(s, cur, sizeof s);
            }
            memcpy(cur, nx, sizeof cur);
        }
    } else if (guess) {
        memcpy(s, guess, sizeof s);
    } else { /* walk 40 steps from the scenario to near the gait */
        wb_fp_section_of(&d->init, s);
        for (int k = 0; k < 40; ++k) {
            double nx[WB_FP_DIM];
            FP_RUN(one_step(d, e, s, nx, NULL, NULL, NULL, err),
                   "the walker fell while settling from the scenario's state");
            memcpy(s, nx, sizeof s);
        }
    }
    lsq_fit f;
    const int rc = method == WB_FP_LSQ ? newton_lsq(d, e, n, s, fp, &f, err)
                                       : newton_central(d, e, n, s, method == WB_FP_SENS ? sens_jacobian : jacobian,
                                                        fp, err);
    if (rc != WB_OK || fp->why[0]) return rc;
    memcpy(fp->s, s, sizeof s);
    if (!fp->converged) {
        snprintf(fp->why, sizeof fp->why, "Newton did not reach %.3g in %d iterations (residual %.3g)", fp->tol,
                 fp->iterations, fp->residual);
        return WB_OK;
    }
    /* the orbit's least period: what is reported, means and multipliers its
     * own.  A smooth map's residual is far below the distance between a
     * genuine orbit's points (100 times it); a rough map's tolerance is its
     * noise, and 100 times that (0.8 for ode-implicit at 5e-4) would take a
     * period-two orbit for period one: 3 times it there. */
    const double tol = fp->tol * (method == WB_FP_LSQ ? 3 : 100);
    int m = n;
    const int prc = least_period(d, e, n, s, tol, &fp->residual, &m, err);
    if (prc != 0) return prc;
    fp->period = m;
    fp->converged = 0; /* until the multipliers are known */
    double Ps[WB_FP_DIM];
    FP_RUN(map_n(d, e, m, s, Ps, &fp->step_length, &fp->step_period, err), "the walker fell from the fixed point");
    if (method != WB_FP_LSQ) return central_multipliers(d, e, m, s, with_u, fp, err);
    if (m != n) FP_RUN(lsq_ladder(d, e, m, s, 0, &f, err), "the walker fell near the fixed point");
    fp->step = f.h;
    sort_multipliers(fp, NSLOW, f.re, f.im);
    for (int i = 0; i < NSLOW; ++i) {
        fp->mult_u[i] = f.u_mod[i];
        fp->mult_u_re[i] = f.u_re[i];
        fp->mult_u_im[i] = f.u_im[i];
    }
    fp->max_mult_u = fp->mult_u[0];
    fp->noise = f.noise;
    fp->noise_length = f.noise_length;
    memcpy(fp->noise_state, f.noise_state, sizeof fp->noise_state);
    fp->converged = 1;
    return WB_OK;
}

int wb_fp_solve(const wb_desc *d, const wb_engine_ops *e, int n, const double *guess, wb_fixedpoint *fp,
                wb_error *err)
{
    return wb_fp_solve_with(d, e, n, guess, WB_FP_AUTO, fp, err);
}

/* ---- the walk back from a push (Prony) -------------------------------- */

#define PUSH_SKIP 3       /* the first steps carry the fast modes and the zero multiplier's */
#define PUSH_FLOOR 10.0   /* times the map's roughness */
#define PUSH_BOOT 200

const struct wb_push_def wb_push_defs[WB_NPUSH] = {
    {WB_PUSH_HIP_VELOCITY, 0.02}, {WB_PUSH_HIP_VELOCITY, 0.05},
    {WB_PUSH_SWING_ANGLE, 0.01}, {WB_PUSH_SWING_ANGLE, 0.03},
};

const char *wb_push_name(wb_push_kind kind)
{
    return kind == WB_PUSH_HIP_VELOCITY ? "hip_velocity" : "swing_angle";
}

/* The channels fitted: the step length and the section's slow coordinates,
 * each governed by the same dominant multipliers once the fast modes have
 * died out. */
enum { NCHAN = 1 + NSLOW };
typedef struct prony_row {
    int chan, k;
} prony_row;

/* Linear prediction x[k+2] = a x[k+1] + b x[k] over rows[] (a channel and
 * a k each), least squares; the root of z^2 = a z + b of larger modulus
 * (im >= 0).  Returns 0, or -1 when the normal equations are singular. */
static int prony2(double x[NCHAN][WB_PUSH_STEPS], int nrow, const prony_row *rows, double *re, double *im)
{
    double A11 = 0, A12 = 0, A22 = 0, r1 = 0, r2 = 0;
    for (int i = 0; i < nrow; ++i) {
        const double *c = x[rows[i].chan];
        const int k = rows[i].k;
        /* each row scaled by its size: every step weighs the same, the
         * early large (and least linear) deviations no more than the rest,
         * and every channel whatever its unit */
        const double w = 1.0 / fmax(fabs(c[k]), fabs(c[k + 1])), x0 = w * c[k], x1 = w * c[k + 1], x2 = w * c[k + 2];
        A11 += x1 * x1;
        A12 += x1 * x0;
        A22 += x0 * x0;
        r1 += x2 * x1;
        r2 += x2 * x0;
    }
    const double det = A11 * A22 - A12 * A12;
    if (!(fabs(det) > 0)) return -1;
    const double a = (r1 * A22 - r2 * A12) / det, b = (A11 * r2 - A12 * r1) / det, disc = a * a + 4 * b;
    if (disc < 0) {
        *re = a / 2;
        *im = sqrt(-disc) / 2;
    } else {
        const double z1 = (a + sqrt(disc)) / 2, z2 = (a - sqrt(disc)) / 2;
        *re = fabs(z1) >= fabs(z2) ? z1 : z2;
        *im = 0;
    }
    return 0;
}

int wb_fp_push(const wb_desc *d, const wb_engine_ops *e, const wb_fixedpoint *fp, wb_push_response out[WB_NPUSH],
               wb_error *err)
{
    const int per = fp->period;
    /* the gait's own step lengths and section states over one period */
    double Lstar[16], Sstar[16][WB_FP_DIM], cur[WB_FP_DIM], nx[WB_FP_DIM];
    memcpy(cur, fp->s, sizeof cur);
    for (int k = 0; k < per; ++k) {
        double L;
        int rc = one_step(d, e, cur, nx, NULL, &L, NULL, err);
        if (rc > 0) return rc;
        if (rc < 0) return wb_fail(err, WB_ERR_SOLVER, "the walker fell from its fixed point");
        Lstar[k] = L;
        memcpy(Sstar[k], nx, sizeof nx);
        memcpy(cur, nx, sizeof cur);
    }
    /* each channel's noise floor */
    double floor[NCHAN];
    floor[0] = fmax(1e-12, PUSH_FLOOR * fp->noise_length);
    for (int j = 0; j < NSLOW; ++j)
        floor[1 + j] = fmax(1e-12 * coord_scale(fp->s, slow_coord[j]), PUSH_FLOOR * fp->noise_state[slow_coord[j]]);
    gsl_rng *g = gsl_rng_alloc(gsl_rng_mt19937);
    if (!g) return wb_fail(err, WB_ERR_SOLVER, "out of memory");
    gsl_rng_set(g, LSQ_SEED);
    for (int p = 0; p < WB_NPUSH; ++p) {
        wb_push_response *o = &out[p];
        memset(o, 0, sizeof *o);
        o->kind = wb_push_defs[p].kind;
        o->size = wb_push_defs[p].size;
        o->floor = floor[0];
        o->re = o->im = o->modulus = o->rotation = o->u_modulus = o->u_rotation = NAN;
        double x[NCHAN][WB_PUSH_STEPS];
        memcpy(cur, fp->s, sizeof cur);
        cur[o->kind == WB_PUSH_HIP_VELOCITY ? 3 : 2] += o->size;
        for (int k = 0; k < WB_PUSH_STEPS && !o->fell; ++k) {
            double L;
            const int rc = one_step(d, e, cur, nx, NULL, &L, NULL, err);
            if (rc > 0) {
                gsl_rng_free(g);
                return rc;
            }
            if (rc < 0) {
                o->fell = 1;
                break;
            }
            o->dev[k] = x[0][k] = L - Lstar[k % per];
            for (int j = 0; j < NSLOW; ++j) x[1 + j][k] = nx[slow_coord[j]] - Sstar[k % per][slow_coord[j]];
            memcpy(cur, nx, sizeof cur);
        }
        if (o->fell) continue;
        /* each channel's rows while x[k+2] stays above its floor */
        prony_row rows[NCHAN * WB_PUSH_STEPS];
        int nrow = 0;
        for (int c = 0; c < NCHAN; ++c)
            for (int k = PUSH_SKIP; k + 2 < WB_PUSH_STEPS; ++k) {
                if (fabs(x[c][k + 2]) < floor[c]) break;
                rows[nrow++] = (prony_row){c, k};
                if (c == 0) o->steps = k + 3;
            }
        o->rows = nrow;
        if (nrow < 4 || prony2(x, nrow, rows, &o->re, &o->im)) continue;
        o->fitted = 1;
        o->modulus = hypot(o->re, o->im);
        o->rotation = atan2(o->im, o->re);
        /* pairs bootstrap over the prediction's rows */
        double sm = 0, sm2 = 0, sa = 0, sa2 = 0;
        int nb = 0;
        for (int b = 0; b < PUSH_BOOT; ++b) {
            prony_row rb[NCHAN * WB_PUSH_STEPS];
            for (int i = 0; i < nrow; ++i) rb[i] = rows[gsl_rng_uniform_int(g, (unsigned long)nrow)];
            double re, im;
            if (prony2(x, nrow, rb, &re, &im)) continue;
            const double m = hypot(re, im), an = atan2(im, re);
            sm += m;
            sm2 += m * m;
            sa += an;
            sa2 += an * an;
            nb++;
        }
        if (nb > 1) {
            o->u_modulus = sqrt(fmax(0, sm2 / nb - pow(sm / nb, 2)));
            o->u_rotation = sqrt(fmax(0, sa2 / nb - pow(sa / nb, 2)));
        }
    }
    gsl_rng_free(g);
    return WB_OK;
}
