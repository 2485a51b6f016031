/* walkbench — the parts of `walkbench paper`, private to studies/paper*.c.
 *
 *   paper.c         wb_paper_run: loads the scenarios, runs the parts in
 *                   order; the scenario helpers they share
 *   paper_jobs.c    the expensive studies -- doubling slopes, slope
 *                   diagrams, the forced engines' headline runs -- as
 *                   independent jobs on the worker pool, with the fixed
 *                   points and the period-doubling search they rest on
 *   paper_claims.c  the claims as a table: claim, measurement, criterion;
 *                   the cheap measurements, run here, and the figures read
 *                   off the jobs
 *   paper_plots.c   the figures (Figs. 8-15), PNG and SVG
 *   paper_report.c  paper.md, paper.html and paper.json
 *
 * Units are SI throughout: k in kg m^-1/2 s^-2, c in kg m^-3/2 s^-1 (the
 * Hertz law's, walkbench/desc.h), slopes gamma in rad, step lengths in m,
 * periods in s; changes "in %" are 100 (b - a) / a.
 */
#ifndef WALKBENCH_PAPER_INTERNAL_H
#define WALKBENCH_PAPER_INTERNAL_H

#include "fixedpoint.h"
#include "paper.h"
#include "sweep.h"
#include "walkbench/desc.h"
#include "walkbench/engine.h"

/* ---- the studies' grids (paper.c) --------------------------------------------------- */

enum {
    PAPER_NTREND = 5,  /* points of Figs. 8-11's trends */
    PAPER_NSMALLC = 3, /* the very small dampings of claim 4b */
    PAPER_NK = 4,      /* Fig. 13's stiffnesses */
    PAPER_NC = 3,      /* Fig. 14's dampings */
    PAPER_NMU = 3,     /* Fig. 15's friction pairs */
    PAPER_NRIGID = 3,  /* stiffnesses of the rigid-limit comparison */
    PAPER_NQUICK = 6   /* headline runs per forced engine */
};

extern const double paper_trend_k[PAPER_NTREND];  /* Figs. 8-9 [kg m^-1/2 s^-2] */
extern const double paper_trend_c[PAPER_NTREND];  /* Figs. 10-11 [kg m^-3/2 s^-1] */
extern const double paper_small_c[PAPER_NSMALLC]; /* claim 4b [kg m^-3/2 s^-1] */
extern const double paper_k[PAPER_NK];            /* Fig. 13 */
extern const double paper_c[PAPER_NC];            /* Fig. 14 */
extern const double paper_mu[PAPER_NMU][2];       /* Fig. 15: mus, mud [-] */
extern const double paper_rigid_k[PAPER_NRIGID];  /* with c = 1e4 k */

/* The engines whose headline claims are checked: the reference and every
 * mode that imposes the law (forced and implicit), from the registry: 16
 * in a build with every family (Box2D's two made it 16), room for 8 more. */
enum { PAPER_NFORCED = 24 };
int paper_forced(const wb_engine_ops *out[PAPER_NFORCED]);

/* The scenarios every part starts from, loaded once. */
typedef struct paper_scenarios {
    wb_desc t1, t2;   /* Tables I and II */
    wb_desc garcia;   /* Garcia et al.'s simplest walker */
    wb_desc slip;     /* Table I with mus/mud = 0.3/0.2 (Fig. 12) */
    wb_desc low;      /* Table I with mus/mud = 0.2/0.1 */
    wb_desc klo, khi; /* Table I with k = 0.5e6 and 1.5e6 */
} paper_scenarios;

/* ---- scenario helpers (paper.c) --------------------------------------------------------- */

/* d with "section.key=value" applied. */
wb_desc paper_with(const wb_desc *d, const char *key, double v);
/* d with two keys set (the friction pairs move together, mud <= mus). */
wb_desc paper_with2(const wb_desc *d, const char *k1, double v1, const char *k2, double v2);
/* A progress line on stderr, if the plan asks for them. */
void paper_progress(const wb_paper_plan *p, const char *what);
/* 100 (b - a) / a [%]. */
static inline double paper_pct(double a, double b) { return 100.0 * (b - a) / a; }

/* ---- runs, fixed points and the jobs (paper_jobs.c) ------------------------------------- */

/* One run of d on engine e: its result summary (fell, period, length). */
typedef struct paper_quick {
    int fell, period, slipped;
    double L, T;        /* step length [m], period [s] */
    double alternation; /* |L_k - L_k-1| / L over the last step pair */
} paper_quick;

/* d walked for T seconds on e; fell when the run failed. */
paper_quick paper_quick_run(const wb_desc *d, const wb_engine_ops *e, double T);

/* The period-n fixed point of d on the reference, from guess (NULL: d
 * walked 40 steps); not converged when Newton failed. */
wb_fixedpoint paper_fixed(const wb_desc *d, int n, const double *guess);

/* The first slope of a diagram whose recorded steps alternate by more
 * than 0.1 % without bouncing (a doubled gait), NaN if none; *bounce_at
 * receives the first slope where the heel bounces instead, NaN if none. */
double paper_diagram_doubling(const wb_sweep_point *pts, int n, double *bounce_at);

/* The largest slope of a diagram at which the walker still walks [rad]. */
double paper_last_walking(const wb_sweep_point *pts, int n);

/* What the jobs found. */
typedef struct paper_jobs {
    /* the period-one gait's doubling slope [rad], NaN if not found, and
     * where continuation lost the fixed point, NaN if it did not */
    double dk[PAPER_NK], dc[PAPER_NC], dm[PAPER_NMU];
    double dk_lost[PAPER_NK], dc_lost[PAPER_NC], dm_lost[PAPER_NMU];
    double garcia; /* the hip-mass walker's doubling slope */
    /* slope diagrams, gamma 0.01 to 0.12 by 0.0025 (owned; NULL if failed) */
    wb_sweep_point *gk[PAPER_NK], *gc[PAPER_NC], *gm[PAPER_NMU];
    int ngk[PAPER_NK], ngc[PAPER_NC], ngm[PAPER_NMU];
    /* each forced engine on Tables I and II, k low and high, the two
     * friction pairs (the order of paper_scenarios); have: the engine is
     * compiled in */
    int have[PAPER_NFORCED];
    const char *name[PAPER_NFORCED];
    paper_quick eng[PAPER_NFORCED][PAPER_NQUICK];
} paper_jobs;

/* Runs the jobs on p->jobs workers of the journaled pool jp (open on
 * p->out), each journaled as it is done; those the journal holds already
 * are not run again.  Returns WB_OK, WB_ERR_STOPPED (saying what is kept),
 * WB_ERR_INPUT for a journal line that is not one of the jobs, or
 * WB_ERR_IO. */
struct wb_jpool;
int paper_jobs_run(const wb_paper_plan *p, const paper_scenarios *s, struct wb_jpool *jp, paper_jobs *out,
                   wb_error *err);
void paper_jobs_free(paper_jobs *j);

/* ---- the claims (paper_claims.c) -------------------------------------------------------- */

/* Every number the claims and the report are made of. */
typedef struct paper_measures {
    /* claims 1-2: the fixed points of Tables I (period 1) and II (2, 1) */
    wb_fixedpoint f1, f2, f21;
    /* claim 3, Figs. 8-9: Table I's period-one gait at paper_trend_k */
    double kL[PAPER_NTREND], kT[PAPER_NTREND];
    double dkL, dkT, dkV; /* step length, period, speed from k 0.5e6 to 1.5e6 [%] */
    /* claim 4a, Figs. 10-11: the hip's speed over 10-20 s at paper_trend_c
     * [m/s] and the heel strikes per second, NaN where a run fell */
    double cV[PAPER_NTREND], crate[PAPER_NTREND];
    double dcV;          /* hip speed from c 1.6e6 to 2.6e6 [%] */
    int cbounce;         /* the heel bounces at either end */
    /* claim 4b: the very small dampings */
    int small_falls, small_bounces;
    char small_runs[400];
    /* claim 5: the friction pairs 0.3/0.2 and 0.2/0.1 */
    paper_quick qs, ql;
    /* claim 6: the doubling slopes, from the fixed point or else the
     * diagram (*_diagram), or the slope from which the heel bounces first
     * (*_bounce, NaN if it does not) */
    double pdk[PAPER_NK], pdc[PAPER_NC], pdm[PAPER_NMU];
    int pdk_diagram[PAPER_NK], pdc_diagram[PAPER_NC], pdm_diagram[PAPER_NMU];
    double kbounce[PAPER_NK], cbounce_at[PAPER_NC], mbounce[PAPER_NMU];
    int k_decreasing;      /* over the stiffnesses where it was measured */
    double kfirst, klast;  /* the doubling at the softest and stiffest measured k */
    double kspread;        /* kfirst - klast, NaN under two measured */
    double cspread, mspread; /* the largest differences over c and friction */
    double walks_to[PAPER_NMU]; /* the last walking slope of each friction diagram */
    /* claim 7: step length from mu 0.4/0.3 to Table I's 0.5/0.4 [%] */
    double dmL;
    /* beyond the paper: the rigid walker's fixed point at garcia's slope
     * (stance angle [rad], step time [sqrt(l/g)]) and the compliant one's
     * last step at paper_rigid_k; ok 0 where it fell or diverged, -1 where
     * the run failed */
    double rigid_theta, rigid_tau;
    int rigid_ok[PAPER_NRIGID];
    double rigid_th[PAPER_NRIGID], rigid_T[PAPER_NRIGID], rigid_L[PAPER_NRIGID];
} paper_measures;

/* The cheap measurements, in this process: claims 1 to 5.  Returns WB_OK,
 * or WB_ERR_SOLVER when a run failed (the message in err). */
int paper_measure(const wb_paper_plan *p, const paper_scenarios *s, paper_measures *m, wb_error *err);
/* Claims 6 and 7 from the jobs, and the rigid-impact limit. */
void paper_measure_jobs(const wb_paper_plan *p, const paper_scenarios *s, const paper_jobs *j,
                        paper_measures *m);

/* One claim's verdict. */
enum { PAPER_NCLAIMS = 10 };
typedef struct paper_claim {
    const char *text;   /* the claim, numbered as in docs/model.md §9 */
    char measured[900]; /* what was measured, and the criterion */
    int holds;          /* 1 holds, 0 does not hold, -1 could not be measured */
} paper_claim;

/* The claims' verdicts, in the table's order. */
void paper_claims(const paper_measures *m, paper_claim out[PAPER_NCLAIMS]);
/* "holds", "does not hold" or "not measured". */
const char *paper_verdict(int holds);

/* ---- figures and report (paper_plots.c, paper_report.c) ------------------------------- */

/* Draws Figs. 8-15 into p->out (Fig. 12 runs its own trace); WB_OK, or
 * WB_ERR_IO when a figure could not be written (err names it). */
int paper_plots(const wb_paper_plan *p, const paper_scenarios *s, const paper_measures *m, const paper_jobs *j,
                wb_error *err);

/* Writes paper.md, paper.html and paper.json into p->out. */
int paper_report(const wb_paper_plan *p, const paper_scenarios *s, const paper_measures *m, const paper_jobs *j,
                 const paper_claim claims[PAPER_NCLAIMS], wb_error *err);

#endif
