/* walkbench — continuation and bifurcations (continuation.h). */
#include "continuation.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "walkbench/scenario.h"

/* A multiplier is real when LAPACK's imaginary part is this small (dgeev
 * returns exactly 0 for a real eigenvalue). */
#define REAL_TOL 1e-9
/* Across a final bracket, a multiplier off the unit circle by more than
 * JUMP_TOL has jumped across it, and a fixed point that moved by more than
 * ORBIT_TOL (max norm, SI) is another orbit: along a smooth branch it moves
 * by its slope times the bracket (of the order of 1e-5 for the slope's
 * bracket of 3e-7). */
#define JUMP_TOL 0.05
#define ORBIT_TOL 1e-3

const char *wb_bif_name(wb_bif_kind kind)
{
    switch (kind) {
    case WB_BIF_PERIOD_DOUBLING: return "period_doubling";
    case WB_BIF_FOLD: return "fold";
    case WB_BIF_NEIMARK_SACKER: return "neimark_sacker";
    }
    return "?";
}

wb_unstable wb_cont_unstable(const wb_fixedpoint *fp)
{
    wb_unstable u = {0, 0, 0};
    for (int i = 0; i < WB_FP_DIM; ++i) {
        const double re = fp->mult_re[i], im = fp->mult_im[i];
        if (fabs(im) > REAL_TOL) u.complex += hypot(re, im) > 1.0;
        else if (re < -1.0) u.below_m1++;
        else if (re > 1.0) u.above_p1++;
    }
    return u;
}

static int outside(const wb_unstable *u)
{
    return u->below_m1 + u->above_p1 + u->complex;
}

int wb_cont_crossed(const wb_unstable *a, const wb_unstable *b, wb_bif_kind *kind)
{
    if (outside(a) == outside(b)) return 0;
    const int dm = b->below_m1 - a->below_m1, dp = b->above_p1 - a->above_p1;
    if (dm % 2) *kind = WB_BIF_PERIOD_DOUBLING;
    else if (dp % 2) *kind = WB_BIF_FOLD;
    else if (b->complex != a->complex) *kind = WB_BIF_NEIMARK_SACKER;
    else *kind = dm ? WB_BIF_PERIOD_DOUBLING : WB_BIF_FOLD; /* two real ones at once */
    return 1;
}

/* The multiplier of fp nearest to where one of kind crosses. */
static void nearest(const wb_fixedpoint *fp, wb_bif_kind kind, double *re, double *im)
{
    double best = INFINITY;
    *re = *im = NAN;
    for (int i = 0; i < WB_FP_DIM; ++i) {
        const double r = fp->mult_re[i], m = fp->mult_im[i];
        double dist;
        if (kind == WB_BIF_NEIMARK_SACKER) {
            if (fabs(m) <= REAL_TOL) continue;
            dist = fabs(hypot(r, m) - 1.0);
        } else {
            dist = hypot(r - (kind == WB_BIF_FOLD ? 1.0 : -1.0), m);
        }
        if (dist < best) {
            best = dist;
            *re = r;
            *im = fabs(m);
        }
    }
}

int wb_cont_bisections(const wb_engine_ops *e, wb_fp_method m, double width)
{
    int n = WB_CONT_BISECTIONS;
    if (m == WB_FP_SENS || (m == WB_FP_AUTO && wb_engine_has_sens(e)))
        while (fabs(width) / (double)(1L << n) >= WB_CONT_BRACKET_SENS && n < 52) n++;
    return n;
}

static int solve_at(const wb_cont_plan *p, double v, const double *guess, wb_fixedpoint *fp, wb_error *err)
{
    wb_desc d = *p->base;
    char set[128];
    snprintf(set, sizeof set, "%s=%.17g", p->vary.key, v);
    wb_error why = {{0}};
    int rc = wb_scenario_override(&d, set, &why);
    if (rc == WB_OK) rc = wb_fp_solve_with(&d, p->engine, p->period, guess, p->method, fp, &why);
    if (rc != WB_OK) return wb_fail(err, rc, "%s = %.6g: %.450s", p->vary.key, v, why.msg);
    return WB_OK;
}

/* Whether a least-squares fixed point cannot tell which side of the unit
 * circle one of its multipliers is on: within 2 of its uncertainties of
 * it.  (Central differences on the reference's smooth map resolve the
 * circle far below the brackets bisected to.) */
static int uncertain(const wb_fixedpoint *fp)
{
    if (fp->method != WB_FP_LSQ) return 0;
    for (int i = 0; i < fp->nmult; ++i)
        if (fabs(hypot(fp->mult_re[i], fp->mult_im[i]) - 1.0) < 2 * fp->mult_u[i]) return 1;
    return 0;
}

static double distance(const wb_fixedpoint *a, const wb_fixedpoint *b)
{
    double m = 0;
    for (int i = 0; i < WB_FP_DIM; ++i) m = fmax(m, fabs(a->s[i] - b->s[i]));
    return m;
}

/* Locates every change of the count between (lo, *a) and (hi, *b), in
 * order; *b is replaced when the sample at hi proves to be on another
 * orbit and the branch is found there again; *stop set when the plan asks
 * to stop at what was found. */
static int locate(const wb_cont_plan *p, double lo, const wb_fixedpoint *a, double hi, wb_fixedpoint *b,
                  wb_cont_result *r, int *stop, wb_error *err)
{
    wb_fixedpoint flo = *a, fhi, mid;
    wb_unstable ub = wb_cont_unstable(b), ulo = wb_cont_unstable(&flo);
    int resolved = 0;
    /* by the method the lower side was solved with (AUTO's sensitivities
     * may have fallen back to the engine's other method) */
    const int halvings = p->halvings > 0 ? p->halvings : wb_cont_bisections(p->engine, a->method, hi - lo);
    for (int k = 0; k < 2 * WB_FP_DIM && outside(&ulo) != outside(&ub); ++k) {
        double h = hi;
        fhi = *b;
        int it = 0, limited = 0;
        /* [zlo, zhi]: the midpoints whose map could not tell the side (a
         * rough map's, near the crossing); the bracket then shrinks from
         * either side of that zone, never into it */
        double zlo = NAN, zhi = NAN;
        for (; it < halvings; ++it) {
            double m = 0.5 * (lo + h);
            if (limited) { /* the larger gap beside the zone */
                if (zlo - lo >= h - zhi) m = 0.5 * (lo + zlo);
                else m = 0.5 * (zhi + h);
                if (fmax(zlo - lo, h - zhi) < 0.25 * (zhi - zlo)) break; /* the zone is the precision */
            }
            const int rc = solve_at(p, m, flo.s, &mid, err);
            if (rc != WB_OK) return rc;
            if (!mid.converged || mid.period != flo.period) break; /* lost, or on another orbit */
            if (uncertain(&mid)) {
                zlo = limited ? fmin(zlo, m) : m;
                zhi = limited ? fmax(zhi, m) : m;
                limited = 1;
                continue;
            }
            const wb_unstable um = wb_cont_unstable(&mid);
            if (outside(&um) == outside(&ulo)) {
                lo = m;
                flo = mid;
                if (limited && m > zhi) limited = 0; /* the zone was short of the crossing */
            } else {
                h = m;
                fhi = mid;
                if (limited && m < zlo) limited = 0;
            }
        }
        const int done = it == halvings || limited, orbit = !limited && done && distance(&flo, &fhi) > ORBIT_TOL;
        if (orbit && h == hi && !resolved) {
            /* every midpoint stayed on the branch: the sample at hi is another
             * orbit; solve it again from the branch, a bracket away */
            resolved = 1;
            const int rc = solve_at(p, hi, flo.s, &mid, err);
            if (rc != WB_OK) return rc;
            if (mid.converged && mid.period == flo.period && distance(&flo, &mid) <= ORBIT_TOL) {
                *b = mid;
                ub = wb_cont_unstable(b);
                continue; /* from lo on, against the branch's own point at hi */
            }
        }
        wb_bifurcation ev = {.value = 0.5 * (lo + h), .lo = lo, .hi = h, .bisections = it, .limited = limited};
        const wb_unstable uhi = wb_cont_unstable(&fhi);
        wb_cont_crossed(&ulo, &uhi, &ev.kind);
        nearest(&flo, ev.kind, &ev.re[0], &ev.im[0]);
        nearest(&fhi, ev.kind, &ev.re[1], &ev.im[1]);
        if (orbit) ev.jump = WB_JUMP_ORBIT;
        else if (done && !limited && (fabs(hypot(ev.re[0], ev.im[0]) - 1.0) > JUMP_TOL ||
                          fabs(hypot(ev.re[1], ev.im[1]) - 1.0) > JUMP_TOL))
            ev.jump = WB_JUMP_MULTIPLIER;
        r->events++;
        if (p->on_event) p->on_event(p->user, &ev);
        if (ev.kind == WB_BIF_PERIOD_DOUBLING && ev.jump != WB_JUMP_ORBIT) {
            if (isnan(r->first_doubling)) r->first_doubling = ev.value;
            if (p->stop & WB_CONT_STOP_DOUBLING) {
                *stop = 1;
                return WB_OK;
            }
        }
        if (!done || orbit) break; /* the rest of the interval is out of reach */
        lo = h; /* on past this one, from its far side */
        flo = fhi;
        ulo = uhi;
    }
    return WB_OK;
}

int wb_continue(const wb_cont_plan *p, wb_cont_result *r, wb_error *err)
{
    *r = (wb_cont_result){0, 0, NAN, NAN};
    wb_fixedpoint prev, cur;
    int have = 0, stop = 0;
    double vprev = 0;
    const int check = wb_vary_check(&p->vary, 1, p->engine, err);
    if (check != WB_OK) return check;
    for (int i = 0; i < p->vary.n && !stop; ++i) {
        const double v = p->vary.from + i * p->vary.step;
        int rc = solve_at(p, v, have ? prev.s : NULL, &cur, err);
        if (rc != WB_OK) return rc;
        if (!cur.converged) {
            if (p->on_point) p->on_point(p->user, v, &cur);
            if (isnan(r->lost_at)) r->lost_at = v;
            if (p->stop & WB_CONT_STOP_LOST) break;
            have = 0;
            continue;
        }
        /* a point whose map cannot tell a multiplier's side of the circle is
         * no end of a bracket: the bracket spans it, from the last point
         * that could to the next */
        const int ambiguous = uncertain(&cur);
        if (have && prev.period == cur.period && !ambiguous) {
            rc = locate(p, vprev, &prev, v, &cur, r, &stop, err);
            if (rc != WB_OK) return rc;
        }
        r->points++;
        if (p->on_point) p->on_point(p->user, v, &cur);
        if (ambiguous && have) continue;
        prev = cur;
        vprev = v;
        have = 1;
    }
    return WB_OK;
}
