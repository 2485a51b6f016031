/* walkbench — fixed points of the step-to-step map (fixedpoint.h). */
#include "fixedpoint.h"

#include <lapacke.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "walkbench/run.h"

/* The map is differenced numerically: its integration must be far finer
 * than the difference step (FD_STEP) times the map's slope, and than the
 * residual Newton is asked for. */
#define FP_RTOL 1e-12
#define FP_ATOL 1e-14
#define FD_STEP 1e-6
#define NEWTON_TOL 1e-10
#define NEWTON_MAX 30
/* A period-n fixed point is of least period m | n when P^m(s) = s to this:
 * at a fixed point solved to NEWTON_TOL, |P^m(s) - s| is of the order of the
 * residual (times the conditioning of dP^n - I), while the points of a
 * genuine period-n orbit are apart by far more (even just past a doubling,
 * by the square root of the distance to it). */
#define PERIOD_TOL (100 * NEWTON_TOL)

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

typedef struct strike_watch {
    int leg;
    double t;
} strike_watch;

static void watch_strike(void *user, const wb_sample *smp)
{
    strike_watch *w = user;
    if (smp->event == WB_EV_HEEL_STRIKE) {
        w->leg = smp->event_leg;
        w->t = smp->t;
    }
}

/* One step of the map from s: to the state WB_FP_DELAY after the next heel
 * strike, relabelled (for the symmetric walker) so that the striking leg is
 * leg 1 again.  *period receives the step's period (from strike to strike:
 * the strike's time plus the delay the step began with), *length the hip's
 * advance over the step, which on a periodic gait is the step length.
 * Returns 0; -1 if the walker fell, diverged or did not strike; or the
 * engine's error code (err filled) if it could not run at all -- bad input
 * for that engine or a failure of it, not a result of the state. */
static int one_step(const wb_desc *base, const wb_engine_ops *e, const double s[WB_FP_DIM], double out[WB_FP_DIM],
                    double *period, double *length, wb_error *err)
{
    wb_desc d = *base;
    d.init = wb_fp_initial_of(s);
    if (e->mode == WB_MODE_REFERENCE &&
        (wb_desc_set_param(&d, e->name, "rtol", FP_RTOL, "fixedpoint", NULL) != WB_OK ||
         wb_desc_set_param(&d, e->name, "atol", FP_ATOL, "fixedpoint", NULL) != WB_OK))
        return -1;
    strike_watch w = {-1, 0.0};
    wb_run_opts ro = wb_run_opts_default();
    ro.time = 10.0; /* a step is well under a second; 3 s without one is a fall */
    ro.steps = 0;
    ro.stop_strike = 1;
    ro.stop_delay = WB_FP_DELAY;
    ro.on_sample = watch_strike;
    ro.user = &w;
    wb_result r;
    const int rc = wb_run(&d, e, &ro, &r, err);
    if (rc != WB_OK) return rc;
    const int ok = !r.fell && !r.diverged && r.strikes == 1 && w.leg >= 0;
    if (ok) {
        const double *q = r.final_q, *qd = r.final_qd;
        const int swap = symmetric(base) && w.leg == 1;
        out[0] = q[1];
        out[1] = q[swap ? 3 : 2];
        out[2] = q[swap ? 2 : 3];
        out[3] = qd[0];
        out[4] = qd[1];
        out[5] = qd[swap ? 3 : 2];
        out[6] = qd[swap ? 2 : 3];
        if (period) *period = w.t + WB_FP_DELAY;
        if (length) *length = q[0];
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
        const int rc = one_step(d, e, cur, nxt, &t, &x, err);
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

/* dP^n/ds by central differences, column-major for LAPACK; returns as
 * one_step. */
static int jacobian(const wb_desc *d, const wb_engine_ops *e, int n, const double s[WB_FP_DIM],
                    double J[WB_FP_DIM * WB_FP_DIM], wb_error *err)
{
    for (int c = 0; c < WB_FP_DIM; ++c) {
        double sp[WB_FP_DIM], sm[WB_FP_DIM], fp[WB_FP_DIM], fm[WB_FP_DIM];
        memcpy(sp, s, sizeof sp);
        memcpy(sm, s, sizeof sm);
        sp[c] += FD_STEP;
        sm[c] -= FD_STEP;
        int rc = map_n(d, e, n, sp, fp, NULL, NULL, err);
        if (rc == 0) rc = map_n(d, e, n, sm, fm, NULL, NULL, err);
        if (rc != 0) return rc;
        for (int r = 0; r < WB_FP_DIM; ++r) J[c * WB_FP_DIM + r] = (fp[r] - fm[r]) / (2 * FD_STEP);
    }
    return 0;
}

static double max_abs(const double *v, int n)
{
    double m = 0;
    for (int i = 0; i < n; ++i) m = fmax(m, fabs(v[i]));
    return m;
}

/* *period = the least divisor m of n with P^m(s) = s to PERIOD_TOL (n if
 * none), and for m < n *residual = |P^m(s) - s|.  Returns 0, or an engine
 * error code. */
static int least_period(const wb_desc *d, const wb_engine_ops *e, int n, const double s[WB_FP_DIM], double *residual,
                        int *period, wb_error *err)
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
        if (r < PERIOD_TOL) {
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

int wb_fp_solve(const wb_desc *d, const wb_engine_ops *e, int n, const double *guess, wb_fixedpoint *fp,
                wb_error *err)
{
    memset(fp, 0, sizeof *fp);
    fp->period = n;
    if (n < 1 || n > 16) return wb_fail(err, WB_ERR_INPUT, "a period of %d steps: expected 1 to 16", n);
    if (!symmetric(d) && n % 2)
        return wb_fail(err, WB_ERR_INPUT, "a period of %d steps: the legs differ, so a gait's period is even "
                                          "(the legs are relabelled only for the symmetric walker)", n);
    double s[WB_FP_DIM];
    if (guess) {
        memcpy(s, guess, sizeof s);
    } else { /* walk 40 steps from the scenario to near the gait */
        wb_fp_section_of(&d->init, s);
        for (int k = 0; k < 40; ++k) {
            double nx[WB_FP_DIM];
            FP_RUN(one_step(d, e, s, nx, NULL, NULL, err), "the walker fell while settling from the scenario's state");
            memcpy(s, nx, sizeof s);
        }
    }
    double F[WB_FP_DIM], Ps[WB_FP_DIM];
    for (fp->iterations = 0; fp->iterations <= NEWTON_MAX; ++fp->iterations) {
        FP_RUN(map_n(d, e, n, s, Ps, NULL, NULL, err), "the walker fell from a Newton iterate");
        for (int i = 0; i < WB_FP_DIM; ++i) F[i] = Ps[i] - s[i];
        fp->residual = max_abs(F, WB_FP_DIM);
        if (fp->residual < NEWTON_TOL) {
            fp->converged = 1;
            break;
        }
        if (fp->iterations == NEWTON_MAX) break;
        double A[WB_FP_DIM * WB_FP_DIM], b[WB_FP_DIM];
        lapack_int piv[WB_FP_DIM];
        FP_RUN(jacobian(d, e, n, s, A, err), "the walker fell near a Newton iterate");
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
                memcpy(s, st, sizeof s);
                break;
            }
        }
    }
    memcpy(fp->s, s, sizeof s);
    if (!fp->converged) {
        snprintf(fp->why, sizeof fp->why, "Newton did not reach %g in %d iterations (residual %.3g)", NEWTON_TOL,
                 NEWTON_MAX, fp->residual);
        return WB_OK;
    }
    /* the orbit's least period: what is reported, means and multipliers its own */
    const int rc = least_period(d, e, n, s, &fp->residual, &fp->period, err);
    if (rc != 0) return rc;
    const int m = fp->period;
    fp->converged = 0; /* until the multipliers are known */
    FP_RUN(map_n(d, e, m, s, Ps, &fp->step_length, &fp->step_period, err), "the walker fell from the fixed point");
    double J[WB_FP_DIM * WB_FP_DIM], vl[1], vr[1];
    FP_RUN(jacobian(d, e, m, s, J, err), "the walker fell near the fixed point");
    double wr[WB_FP_DIM], wi[WB_FP_DIM];
    if (LAPACKE_dgeev(LAPACK_COL_MAJOR, 'N', 'N', WB_FP_DIM, J, WB_FP_DIM, wr, wi, vl, 1, vr, 1) != 0) {
        snprintf(fp->why, sizeof fp->why, "the eigenvalue solver failed");
        return WB_OK;
    }
    fp->converged = 1;
    /* sort by modulus, descending */
    int idx[WB_FP_DIM];
    for (int i = 0; i < WB_FP_DIM; ++i) idx[i] = i;
    for (int i = 0; i < WB_FP_DIM; ++i)
        for (int j = i + 1; j < WB_FP_DIM; ++j)
            if (hypot(wr[idx[j]], wi[idx[j]]) > hypot(wr[idx[i]], wi[idx[i]])) {
                const int t = idx[i];
                idx[i] = idx[j];
                idx[j] = t;
            }
    fp->stable = 1;
    for (int i = 0; i < WB_FP_DIM; ++i) {
        fp->mult_re[i] = wr[idx[i]];
        fp->mult_im[i] = wi[idx[i]];
        if (hypot(wr[idx[i]], wi[idx[i]]) >= 1.0) fp->stable = 0;
    }
    fp->max_mult = hypot(fp->mult_re[0], fp->mult_im[0]);
    return WB_OK;
}
