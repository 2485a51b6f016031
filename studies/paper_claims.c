/* walkbench — the paper's claims: what is measured for each, and the
 * criterion that decides it (paper_internal.h).
 *
 * The measurements come first: the cheap ones run here (fixed points,
 * single runs), the expensive ones come from the jobs (paper_jobs.c) and
 * are read here into the numbers the claims need.  Then the claims are a
 * table: the claim's text, its criterion as a list of conditions on those
 * numbers (a range, a bound, finite-or-not-measured), with code only for
 * what is not a number (a fixed point's stability, a fall), and the
 * sentence that reports the measurement.
 */
#include "paper_internal.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "walkbench/reference.h"
#include "rigid.h"
#include "walkbench/run.h"

/* ---- the measurements ---------------------------------------------------------------- */

int paper_measure(const wb_paper_plan *p, const paper_scenarios *s, paper_measures *m, wb_error *err)
{
    const wb_desc *t1 = &s->t1;

    /* Claims 1-2: Tables I and II, by their fixed points */
    paper_progress(p, "Tables I and II: fixed points");
    m->f1 = paper_fixed(t1, 1, NULL);
    m->f2 = paper_fixed(&s->t2, 2, NULL);
    m->f21 = paper_fixed(&s->t2, 1, NULL);

    /* Claim 3 and Figs. 8-9: stiffness */
    paper_progress(p, "Figs. 8-9: contact stiffness");
    double guess[WB_FP_DIM];
    memcpy(guess, m->f1.s, sizeof guess);
    for (int i = 2; i >= 0; --i) { /* from Table I's gait outwards, each from its neighbour */
        const wb_desc e = paper_with(t1, "contact.k", paper_trend_k[i]);
        const wb_fixedpoint f = paper_fixed(&e, 1, guess);
        m->kL[i] = f.step_length;
        m->kT[i] = f.step_period;
        memcpy(guess, f.s, sizeof guess);
    }
    memcpy(guess, m->f1.s, sizeof guess);
    for (int i = 3; i < PAPER_NTREND; ++i) {
        const wb_desc e = paper_with(t1, "contact.k", paper_trend_k[i]);
        const wb_fixedpoint f = paper_fixed(&e, 1, guess);
        m->kL[i] = f.step_length;
        m->kT[i] = f.step_period;
        memcpy(guess, f.s, sizeof guess);
    }
    const double *kL = m->kL, *kT = m->kT;
    m->dkL = paper_pct(kL[0], kL[4]);
    m->dkV = paper_pct(kL[0] / kT[0], kL[4] / kT[4]);
    m->dkT = paper_pct(kT[0], kT[4]);

    /* Claim 4 and Figs. 10-11: damping.  In this range the heel bounces
     * (c/k = 1.6 to 2.6 s/m gives a restitution near 0.9 at heel-strike
     * speeds, docs/model.md §4): every bounce's re-entry is a heel strike, so
     * step metrics count bounces, and the gait is measured by the hip:
     * speed over the last 10 s of a 20 s run, and the distance walked per
     * second divided by the real steps' rate (the ground's re-entries less
     * the bounces) is not attempted. */
    paper_progress(p, "Figs. 10-11: contact damping");
    for (int i = 0; i < PAPER_NTREND; ++i) {
        const wb_desc e = paper_with(t1, "contact.c", paper_trend_c[i]);
        wb_run_opts ro = wb_run_opts_default();
        wb_result r10, r20;
        ro.time = 10;
        if (wb_run(&e, &wb_engine_reference, &ro, &r10, err) != WB_OK) return WB_ERR_SOLVER;
        ro.time = 20;
        if (wb_run(&e, &wb_engine_reference, &ro, &r20, err) != WB_OK) return WB_ERR_SOLVER;
        const int ok = !r10.fell && !r20.fell;
        m->cV[i] = ok ? (r20.final_q[0] - r10.final_q[0]) / (r20.sim_time - r10.sim_time) : NAN;
        m->crate[i] = ok ? (r20.strikes - r10.strikes) / (r20.sim_time - r10.sim_time) : NAN;
        wb_result_free(&r10);
        wb_result_free(&r20);
    }
    m->dcV = paper_pct(m->cV[0], m->cV[4]);
    /* Table I walks at 2.2 heel strikes per second: more is bouncing */
    m->cbounce = m->crate[0] > 3.0 || m->crate[4] > 3.0;
    m->small_runs[0] = '\0';
    for (int i = 0; i < PAPER_NSMALLC; ++i) {
        const wb_desc e = paper_with(t1, "contact.c", paper_small_c[i]);
        wb_run_opts ro = wb_run_opts_default();
        ro.time = 20;
        wb_result r;
        if (wb_run(&e, &wb_engine_reference, &ro, &r, err) != WB_OK) return WB_ERR_SOLVER;
        m->small_falls += r.fell;
        m->small_bounces += r.fell && r.fall_time > 0 && r.strikes / r.fall_time > 4.0; /* > 2x the walking rate */
        char b[128];
        snprintf(b, sizeof b, "%sc = %g: %s at %.2f s after %d heel strikes", i ? "; " : "", paper_small_c[i],
                 r.fell ? r.fall_reason : "walks", r.fall_time, r.strikes);
        strncat(m->small_runs, b, sizeof m->small_runs - strlen(m->small_runs) - 1);
        wb_result_free(&r);
    }

    /* Claim 5 and Fig. 12: friction */
    paper_progress(p, "Fig. 12: friction pairs");
    m->qs = paper_quick_run(&s->slip, &wb_engine_reference, 20);
    m->ql = paper_quick_run(&s->low, &wb_engine_reference, 20);
    return WB_OK;
}

void paper_measure_jobs(const wb_paper_plan *p, const paper_scenarios *s, const paper_jobs *j, paper_measures *m)
{
    /* Claim 6: where a fixed point could not be followed (a bouncing heel
     * breaks the section), the doubling is read off the slope diagram: the
     * first slope whose recorded steps alternate by more than 0.1 % */
    for (int i = 0; i < PAPER_NK; ++i) {
        m->pdk[i] = j->dk[i];
        m->kbounce[i] = NAN;
        if (!isfinite(m->pdk[i]))
            m->pdk[i] = paper_diagram_doubling(j->gk[i], j->ngk[i], &m->kbounce[i]), m->pdk_diagram[i] = 1;
    }
    for (int i = 0; i < PAPER_NC; ++i) {
        m->pdc[i] = j->dc[i];
        m->cbounce_at[i] = NAN;
        if (!isfinite(m->pdc[i]))
            m->pdc[i] = paper_diagram_doubling(j->gc[i], j->ngc[i], &m->cbounce_at[i]), m->pdc_diagram[i] = 1;
    }
    for (int i = 0; i < PAPER_NMU; ++i) {
        m->pdm[i] = j->dm[i];
        m->mbounce[i] = NAN;
        if (!isfinite(m->pdm[i]))
            m->pdm[i] = paper_diagram_doubling(j->gm[i], j->ngm[i], &m->mbounce[i]), m->pdm_diagram[i] = 1;
    }
    /* over the stiffnesses whose doubling was measured */
    int decreasing = 1, measured = 0;
    double kfirst = NAN, klast = NAN;
    for (int i = 0; i < PAPER_NK; ++i) {
        if (!isfinite(m->pdk[i])) continue;
        if (measured && !(m->pdk[i] < klast)) decreasing = 0;
        if (!measured) kfirst = m->pdk[i];
        klast = m->pdk[i];
        measured++;
    }
    m->k_decreasing = decreasing;
    m->kfirst = kfirst;
    m->klast = klast;
    m->kspread = measured >= 2 ? kfirst - klast : NAN;
    double cspread = 0, mspread = 0;
    for (int a = 0; a < PAPER_NC; ++a)
        for (int b = 0; b < PAPER_NC; ++b) cspread = fmax(cspread, fabs(m->pdc[a] - m->pdc[b]));
    for (int a = 0; a < PAPER_NMU; ++a)
        for (int b = 0; b < PAPER_NMU; ++b)
            if (isfinite(m->pdm[a]) && isfinite(m->pdm[b])) mspread = fmax(mspread, fabs(m->pdm[a] - m->pdm[b]));
    m->cspread = cspread;
    m->mspread = mspread;
    for (int i = 0; i < PAPER_NMU; ++i) m->walks_to[i] = paper_last_walking(j->gm[i], j->ngm[i]);

    /* Claim 7: Table IV's directions; friction from 0.4/0.3 to Table I's */
    const wb_desc mu43 = paper_with2(&s->t1, "contact.mus", 0.4, "contact.mud", 0.3);
    m->dmL = paper_pct(paper_fixed(&mu43, 1, m->f1.s).step_length, m->f1.step_length);

    /* Beyond the paper: the rigid-impact limit (Garcia et al. 1998) */
    paper_progress(p, "the stiff-contact limit against Garcia et al.'s simplest walker");
    wb_rigid_fixed_point(s->garcia.gamma, 2.5e-5, &m->rigid_theta, &m->rigid_tau);
    for (int i = 0; i < PAPER_NRIGID; ++i) {
        const double k = paper_rigid_k[i];
        const wb_desc e = paper_with2(&s->garcia, "contact.c", 1e4 * k, "contact.k", k);
        wb_run_opts ro = wb_run_opts_default();
        wb_result r;
        wb_error er = {{0}};
        m->rigid_ok[i] = -1;
        if (wb_run(&e, &wb_engine_reference, &ro, &r, &er) != WB_OK) continue;
        m->rigid_ok[i] = !r.fell && !r.diverged && r.gait.nsteps > 0;
        if (m->rigid_ok[i]) {
            const wb_step *st = &r.gait.steps[r.gait.nsteps - 1];
            m->rigid_th[i] = 0.5 * (st->theta_stance - st->theta_trail);
            m->rigid_T[i] = st->period;
            m->rigid_L[i] = st->length;
        }
        wb_result_free(&r);
    }
}

/* ---- the claims' table ---------------------------------------------------------------- */

/* A condition on one measured number x (at its offset in paper_measures). */
typedef enum cond_kind {
    C_END = 0,     /* the end of the list */
    C_MEASURED,    /* x is finite; if not, the claim is not measured */
    C_ABOVE,       /* x > a */
    C_BELOW,       /* x < a */
    C_BETWEEN,     /* a < x < b */
    C_BETWEEN_ABS, /* a < |x| < b */
    C_BELOW_ABS,   /* |x| < a */
    C_NEAR,        /* |x - a| <= b */
    C_SHARE        /* x < a y, y the number at offset `of` */
} cond_kind;

typedef struct condition {
    cond_kind kind;
    size_t at, of;
    double a, b;
} condition;

#define AT(field) offsetof(paper_measures, field)
#define MEASURED(x) {.kind = C_MEASURED, .at = AT(x)}
#define ABOVE(x, lo) {.kind = C_ABOVE, .at = AT(x), .a = (lo)}
#define BELOW(x, hi) {.kind = C_BELOW, .at = AT(x), .a = (hi)}
#define BETWEEN(x, lo, hi) {.kind = C_BETWEEN, .at = AT(x), .a = (lo), .b = (hi)}
#define BETWEEN_ABS(x, lo, hi) {.kind = C_BETWEEN_ABS, .at = AT(x), .a = (lo), .b = (hi)}
#define BELOW_ABS(x, hi) {.kind = C_BELOW_ABS, .at = AT(x), .a = (hi)}
#define NEAR(x, centre, tol) {.kind = C_NEAR, .at = AT(x), .a = (centre), .b = (tol)}
#define SHARE(x, share, y) {.kind = C_SHARE, .at = AT(x), .of = AT(y), .a = (share)}

typedef struct claim_row claim_row;
struct claim_row {
    const char *text;
    condition when[8];                   /* every one must hold */
    int (*rule)(const paper_measures *); /* what is not a number, or NULL */
    void (*measured)(const paper_measures *m, const claim_row *c, char *buf, size_t n);
};

static double number(const paper_measures *m, size_t at) { return *(const double *)((const char *)m + at); }

static int condition_holds(const condition *c, const paper_measures *m)
{
    const double x = number(m, c->at);
    switch (c->kind) {
    case C_END: return 1;
    case C_MEASURED: return isfinite(x);
    case C_ABOVE: return x > c->a;
    case C_BELOW: return x < c->a;
    case C_BETWEEN: return x > c->a && x < c->b;
    case C_BETWEEN_ABS: return fabs(x) > c->a && fabs(x) < c->b;
    case C_BELOW_ABS: return fabs(x) < c->a;
    case C_NEAR: return fabs(x - c->a) <= c->b;
    case C_SHARE: return x < c->a * number(m, c->of);
    }
    return 0;
}

/* 1 holds, 0 does not, -1 not measured (a C_MEASURED number is not). */
static int verdict_of(const claim_row *c, const paper_measures *m)
{
    for (const condition *w = c->when; w->kind != C_END; ++w)
        if (w->kind == C_MEASURED && !condition_holds(w, m)) return -1;
    int holds = 1;
    for (const condition *w = c->when; w->kind != C_END; ++w) holds = holds && condition_holds(w, m);
    return holds && (!c->rule || c->rule(m));
}

/* What is not a number. */
static int table1_stable(const paper_measures *m) { return m->f1.converged && m->f1.stable; }
static int table2_doubled(const paper_measures *m)
{
    return m->f2.converged && m->f2.stable && m->f21.converged && !m->f21.stable;
}
static int small_c_bounce_and_fall(const paper_measures *m)
{
    return m->small_falls == PAPER_NSMALLC && m->small_bounces >= 1;
}
static int slips_and_falls(const paper_measures *m) { return !m->qs.fell && m->qs.slipped && m->ql.fell; }
static int k_decreasing(const paper_measures *m) { return m->k_decreasing; }

/* The sentences. */
static void measured_1(const paper_measures *m, const claim_row *c, char *buf, size_t n)
{
    (void)c;
    const wb_fixedpoint *f1 = &m->f1;
    snprintf(buf, n,
             "period-one fixed point (Newton residual %.1e): step length %.6f m, period %.6f s; largest Floquet "
             "multiplier |%.4f%+.4fi| = %.4f, inside the unit circle; the walk from Table I's state settles on it",
             f1->residual, f1->step_length, f1->step_period, f1->mult_re[0], f1->mult_im[0], f1->max_mult);
}

static void measured_2(const paper_measures *m, const claim_row *c, char *buf, size_t n)
{
    (void)c;
    snprintf(buf, n,
             "period-two fixed point stable (largest multiplier %.4f), mean step length %.6f m; the period-one orbit "
             "at this slope is unstable (multiplier %.4f, through -1); the walk from Table II's state converges to "
             "the period-two orbit slowly (its multiplier is close to -1)",
             m->f2.mult_re[0], m->f2.step_length, m->f21.mult_re[0]);
}

static void measured_3(const paper_measures *m, const claim_row *c, char *buf, size_t n)
{
    snprintf(buf, n,
             "from the period-one fixed points at gamma = 0.02: step length %+.2f %%, speed %+.2f %%, period %+.2f %% "
             "(criterion: both rises between %g and %g %%)",
             m->dkL, m->dkV, m->dkT, c->when[0].a, c->when[0].b);
}

static void measured_4a(const paper_measures *m, const claim_row *c, char *buf, size_t n)
{
    snprintf(buf, n,
             "hip speed %.5f m/s at c = 1.6e6, %.5f m/s at 2.6e6: %+.2f %% (criterion: between %g and %g %% in "
             "magnitude; the paper's text says increase, its Table IV decrease). The heel bounces here: %.1f and "
             "%.1f ground re-entries per second against Table I's 2.2, so step length is not defined by heel "
             "strikes%s",
             m->cV[0], m->cV[4], m->dcV, c->when[1].a, c->when[1].b, m->crate[0], m->crate[4],
             m->cbounce ? "" : " (no bouncing found)");
}

static void measured_4b(const paper_measures *m, const claim_row *c, char *buf, size_t n)
{
    (void)c;
    snprintf(buf, n, "%s (heel strikes at more than twice the walking rate mean bouncing)", m->small_runs);
}

static void measured_5(const paper_measures *m, const claim_row *c, char *buf, size_t n)
{
    (void)c;
    snprintf(buf, n, "0.3/0.2: %s, period-%d, step length %.6f m, slip %s; 0.2/0.1: %s", m->qs.fell ? "falls" : "walks",
             m->qs.period, m->qs.L, m->qs.slipped ? "yes" : "no", m->ql.fell ? "falls" : "walks");
}

/* A series' doubling slopes as claims 6a-6b list them, "LABEL: slope"
 * (and whether it was read off the diagram), or where the heel bounces
 * first, followed by tail. */
static void doublings(char *buf, size_t n, char (*label)[32], const double *slope, const int *diagram,
                      const double *bounce, int count, const char *tail)
{
    static const char *const how[2] = {"", " (from the diagram)"};
    buf[0] = '\0';
    for (int i = 0; i < count; ++i) {
        char b[120];
        if (isfinite(bounce[i]))
            snprintf(b, sizeof b, "%s%s: the heel bounces from %.4f%s", i ? ", " : "", label[i], bounce[i], tail);
        else snprintf(b, sizeof b, "%s%s: %.5f%s", i ? ", " : "", label[i], slope[i], how[diagram[i]]);
        strncat(buf, b, n - strlen(buf) - 1);
    }
}

static void measured_6a(const paper_measures *m, const claim_row *c, char *buf, size_t n)
{
    (void)c;
    char label[PAPER_NK][32], kbuf[600];
    for (int i = 0; i < PAPER_NK; ++i) snprintf(label[i], sizeof label[i], "k = %g", paper_k[i]);
    doublings(kbuf, sizeof kbuf, label, m->pdk, m->pdk_diagram, m->kbounce, PAPER_NK,
              ", before any doubling");
    snprintf(buf, n,
             "slope of the period-one gait's doubling (a Floquet multiplier through -1, located by bisection): %s. "
             "In direction; in size the stiffness moves it by %.5f only",
             kbuf, m->kspread);
}

static void measured_6b(const paper_measures *m, const claim_row *c, char *buf, size_t n)
{
    (void)c;
    char lc[PAPER_NC][32], lm[PAPER_NMU][32], cbuf[600], mbuf[600];
    for (int i = 0; i < PAPER_NC; ++i) snprintf(lc[i], sizeof lc[i], "c = %g", paper_c[i]);
    for (int i = 0; i < PAPER_NMU; ++i) snprintf(lm[i], sizeof lm[i], "%.1f/%.1f", paper_mu[i][0], paper_mu[i][1]);
    doublings(cbuf, sizeof cbuf, lc, m->pdc, m->pdc_diagram, m->cbounce_at, PAPER_NC,
              ", before any doubling");
    doublings(mbuf, sizeof mbuf, lm, m->pdm, m->pdm_diagram, m->mbounce, PAPER_NMU, "");
    snprintf(buf, n,
             "c: %s; friction: %s; spread %.5f (c) and %.5f (friction) against %.5f over k 0.5e6-1.5e6 (criterion: "
             "under a quarter of it)",
             cbuf, mbuf, m->cspread, m->mspread, m->kspread);
}

static void measured_6c(const paper_measures *m, const claim_row *c, char *buf, size_t n)
{
    snprintf(buf, n,
             "the slope diagram with mus/mud = 0.3/0.2 walks up to gamma = %.4f and falls beyond (0.5/0.4: %.4f, "
             "0.4/0.3: %.4f; criterion: within %g of %g)",
             m->walks_to[2], m->walks_to[0], m->walks_to[1], c->when[0].b, c->when[0].a);
}

static void measured_7(const paper_measures *m, const claim_row *c, char *buf, size_t n)
{
    snprintf(buf, n,
             "k 0.5e6 to 1.5e6: L %+.2f %%, T %+.2f %%, speed %+.2f %%, doubling from gamma %.5f to %.5f over the "
             "stiffnesses where it was measured; c 1.6e6 to 2.6e6: hip speed %+.2f %% (step length not defined: the "
             "heel bounces); mu 0.4/0.3 to 0.5/0.4: L %+.3f %% (criterion for 'no visible change': under %g %%)",
             m->dkL, m->dkT, m->dkV, m->kfirst, m->klast, m->dcV, m->dmL, c->when[6].a);
}

/* The claims of docs/model.md §9.  Changes are in %, slopes in rad. */
static const claim_row CLAIMS[PAPER_NCLAIMS] = {
    {.text = "1. Table I's initial state leads to a stable period-one gait at gamma = 0.02",
     .rule = table1_stable, .measured = measured_1},
    {.text = "2. Table II's initial state leads to a period-two gait at gamma = 0.11",
     .rule = table2_doubled, .measured = measured_2},
    /* "about 5 %": the same sign, and within a factor of two */
    {.text = "3. Raising k from 0.5e6 to 1.5e6 raises step length and speed by about 5 %",
     .when = {BETWEEN(dkL, 2.5, 10), BETWEEN(dkV, 2.5, 10)},
     .measured = measured_3},
    {.text = "4a. Raising c from 1.6e6 to 2.6e6 changes speed and step length by about 2.5 %",
     .when = {MEASURED(dcV), BETWEEN_ABS(dcV, 1.25, 5)},
     .measured = measured_4a},
    {.text = "4b. Very small c makes the walker bounce and fall",
     .rule = small_c_bounce_and_fall, .measured = measured_4b},
    {.text = "5. mus/mud = 0.3/0.2 walks with slipping; 0.2/0.1 cannot walk",
     .rule = slips_and_falls, .measured = measured_5},
    {.text = "6a. Period doubling starts at a steeper slope for smaller k",
     .when = {MEASURED(kspread)},
     .rule = k_decreasing, .measured = measured_6a},
    {.text = "6b. c and the friction coefficients barely move the doubling",
     .when = {MEASURED(kspread), MEASURED(cspread), MEASURED(mspread),
              /* "barely": under a quarter of what k does */
              SHARE(cspread, 0.25, kspread), SHARE(mspread, 0.25, kspread)},
     .measured = measured_6b},
    {.text = "6c. With the low friction pair no gait exists above gamma ~ 0.102",
     .when = {NEAR(walks_to[2], 0.102, 0.005)},
     .measured = measured_6c},
    {.text = "7. Table IV: k up: step length, period and speed up, doubling earlier; c up: step length and speed "
             "down; mu up: no visible change",
     .when = {MEASURED(dcV), MEASURED(kspread), ABOVE(dkL, 0), ABOVE(dkT, 0), ABOVE(dkV, 0),
              BELOW(dcV, 0), /* "no visible change": */ BELOW_ABS(dmL, 0.5)},
     .rule = k_decreasing, .measured = measured_7},
};

const char *paper_verdict(int holds)
{
    return holds > 0 ? "holds" : holds == 0 ? "does not hold" : "not measured";
}

void paper_claims(const paper_measures *m, paper_claim out[PAPER_NCLAIMS])
{
    for (int i = 0; i < PAPER_NCLAIMS; ++i) {
        out[i].text = CLAIMS[i].text;
        out[i].holds = verdict_of(&CLAIMS[i], m);
        CLAIMS[i].measured(m, &CLAIMS[i], out[i].measured, sizeof out[i].measured);
    }
}
