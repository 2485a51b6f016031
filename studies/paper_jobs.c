/* walkbench — `walkbench paper`'s expensive studies, on the journaled
 * pool (paper_internal.h).
 *
 * Slope diagrams, doubling slopes, the forced engines' headline runs are
 * independent jobs on the journaled pool (support/jpool.h): each in its
 * own process, so the report is the same whatever --jobs is, and each
 * journaled as it is done, so that a stopped paper resumes.  The fixed
 * points, the continuation to the period doubling and what is read off
 * the diagrams live here too: the jobs are made of them.
 */
#include "continuation.h"
#include "paper_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cjson/cJSON.h>

#include "engines.h"
#include "jpool.h"
#include "walkbench/reference.h"
#include "walkbench/report.h"
#include "walkbench/run.h"

/* The period-one fixed point of d, from guess (NULL: d walked 40 steps). */
wb_fixedpoint paper_fixed(const wb_desc *d, int n, const double *guess)
{
    wb_fixedpoint fp;
    wb_error err = {{0}};
    wb_fp_solve(d, &wb_engine_reference, n, guess, &fp, &err);
    return fp;
}

/* The slope where d's period-one gait doubles: continuation from gamma =
 * 0.02 in steps of 0.005, then bisection.  NaN if it is lost otherwise. */
static double doubling_slope(const wb_desc *d, double *lost_at)
{
    /* the paper prints the slopes to 1e-5: the 14 halvings of 0.005 (a
     * bracket of 3e-7), and the multipliers' count without their
     * uncertainty, are enough */
    wb_cont_plan cp = {.base = d, .engine = &wb_engine_reference, .period = 1,
                       .method = (wb_fp_method)(WB_FP_AUTO | WB_FP_NO_UNCERTAINTY), .halvings = WB_CONT_BISECTIONS,
                       .stop = WB_CONT_STOP_LOST | WB_CONT_STOP_DOUBLING};
    wb_cont_result r = {0, 0, NAN, NAN};
    wb_error err = {{0}};
    char vary[96];
    snprintf(vary, sizeof vary, "model.gamma=%.17g:0.2:0.005", d->gamma);
    if (wb_vary_parse(vary, &cp.vary, &err) == WB_OK) wb_continue(&cp, &r, &err);
    *lost_at = r.lost_at;
    return r.first_doubling;
}

/* A slope diagram by continuation: gamma from 0.01 by 0.0025, its workers'
 * files in workdir. */
static wb_sweep_point *diagram(const char *workdir, const wb_desc *d, int *n)
{
    wb_sweep_plan sp;
    memset(&sp, 0, sizeof sp);
    wb_error err = {{0}};
    sp.base = d;
    sp.engine = &wb_engine_reference;
    wb_vary_parse("model.gamma=0.01:0.12:0.0025", &sp.vary[0], &err);
    sp.nvary = 1;
    sp.steps = 60;
    sp.discard = 44;
    sp.cont = 1;
    sp.jobs = 1;
    sp.workdir = workdir;
    sp.mpi_size = 1;
    *n = wb_sweep_size(&sp);
    wb_sweep_point *pts = calloc((size_t)*n, sizeof *pts);
    if (pts && wb_sweep_run(&sp, pts, &err) != WB_OK) {
        free(pts);
        return NULL;
    }
    return pts;
}

/* A point whose recorded "steps" include re-entries of a bouncing heel:
 * some far shorter than the others. */
static int bounces(const wb_sweep_point *pt)
{
    double lo = INFINITY, hi = 0;
    for (int r = 0; r < pt->nrec; ++r) lo = fmin(lo, pt->rec_length[r]), hi = fmax(hi, pt->rec_length[r]);
    return pt->nrec > 0 && lo < 0.3 * hi;
}

/* The first slope of a diagram whose recorded steps alternate by more
 * than 0.1 % without bouncing (a doubled gait), NaN if none; *bounce_at
 * receives the first slope where the heel bounces instead, NaN if none. */
double paper_diagram_doubling(const wb_sweep_point *pts, int n, double *bounce_at)
{
    *bounce_at = NAN;
    for (int i = 0; i < n; ++i) {
        const wb_sweep_point *pt = &pts[i];
        if (pt->fell || pt->diverged || pt->nrec < 4) continue;
        if (bounces(pt)) {
            if (!isfinite(*bounce_at)) *bounce_at = pt->value[0];
            return NAN;
        }
        double worst = 0;
        for (int r = 1; r < pt->nrec; ++r) worst = fmax(worst, fabs(pt->rec_length[r] - pt->rec_length[r - 1]));
        if (worst > 1e-3 * pt->rec_length[0]) return pt->value[0];
    }
    return NAN;
}

/* The largest slope of a diagram at which the walker still walks. */
double paper_last_walking(const wb_sweep_point *pts, int n)
{
    double g = NAN;
    for (int i = 0; i < n; ++i)
        if (!pts[i].fell && !pts[i].diverged && pts[i].nrec) g = pts[i].value[0];
    return g;
}

paper_quick paper_quick_run(const wb_desc *d, const wb_engine_ops *e, double T)
{
    paper_quick q = {0};
    wb_run_opts ro = wb_run_opts_default();
    ro.time = T;
    wb_result r;
    wb_error err = {{0}};
    if (wb_run(d, e, &ro, &r, &err) != WB_OK) {
        q.fell = 1;
        return q;
    }
    q.fell = r.fell || r.diverged;
    q.period = r.summary.period;
    q.slipped = r.summary.slipped;
    q.L = r.summary.step_length;
    q.T = r.summary.step_period;
    const int n = r.gait.nsteps;
    if (n >= 2) q.alternation = fabs(r.gait.steps[n - 1].length - r.gait.steps[n - 2].length) / q.L;
    wb_result_free(&r);
    return q;
}

/* ---- the jobs ----------------------------------------------------------------------- */

typedef enum { JOB_NONE, JOB_DIAGRAM, JOB_DOUBLING, JOB_ENGINE } job_kind;

typedef struct job {
    job_kind kind;
    wb_desc d;                 /* the scenario (JOB_DIAGRAM, JOB_DOUBLING) */
    const wb_engine_ops *e;    /* JOB_ENGINE */
    const wb_desc *runs[PAPER_NQUICK]; /* JOB_ENGINE: the scenarios it runs */
    /* results */
    wb_sweep_point *pts;       /* JOB_DIAGRAM, owned */
    int npts;
    double slope, lost;        /* JOB_DOUBLING; NaN when not found */
    paper_quick q[PAPER_NQUICK]; /* JOB_ENGINE; all fell when the job failed */
} job;

/* The job table: 10 doubling slopes, 10 diagrams, the forced engines'
 * runs, the hip-mass walker's doubling. */
enum { J_DK = 0, J_DC = J_DK + PAPER_NK, J_DM = J_DC + PAPER_NC, J_GK = J_DM + PAPER_NMU, J_GC = J_GK + PAPER_NK,
       J_GM = J_GC + PAPER_NC, J_ENG = J_GM + PAPER_NMU, J_GARCIA = J_ENG + PAPER_NFORCED, NJOBS = J_GARCIA + 1 };

typedef struct jobs {
    job *j;
    const int *job_of; /* unit u is job j[job_of[u]] */
    const int *unit_of; /* of each job, -1 for none (JOB_NONE) */
} jobs;

static int job_work(void *user, int u, int from, const char *path)
{
    (void)from;
    const jobs *J = user;
    const job *j = &J->j[J->job_of[u]];
    /* the results first, then the file (a diagram forks its own workers) */
    wb_sweep_point *pts = NULL;
    int n = 0;
    double v[2];
    paper_quick q[PAPER_NQUICK];
    if (j->kind == JOB_DIAGRAM) {
        /* the diagram's own workers beside this job's file, in the pool's
         * directory (removed with it, whatever happens) */
        char dir[4200];
        snprintf(dir, sizeof dir, "%s", path);
        char *slash = strrchr(dir, '/');
        if (slash) *slash = '\0';
        if (!(pts = diagram(dir, &j->d, &n))) return -1;
    } else if (j->kind == JOB_DOUBLING) {
        v[0] = doubling_slope(&j->d, &v[1]);
    } else if (j->kind == JOB_ENGINE) {
        for (int i = 0; i < PAPER_NQUICK; ++i) q[i] = paper_quick_run(j->runs[i], j->e, 20);
    }
    wb_atomic a;
    wb_error err = {{0}};
    int rc = wb_atomic_open(&a, path, &err);
    if (rc == WB_OK) {
        if (j->kind == JOB_DIAGRAM) fwrite(&n, sizeof n, 1, a.f), fwrite(pts, sizeof *pts, (size_t)n, a.f);
        else if (j->kind == JOB_DOUBLING) fwrite(v, sizeof v[0], 2, a.f);
        else if (j->kind == JOB_ENGINE) fwrite(q, sizeof q[0], PAPER_NQUICK, a.f);
        rc = wb_atomic_commit(&a, &err);
    }
    free(pts);
    if (rc != WB_OK) fprintf(stderr, "walkbench paper: %s\n", err.msg); /* a failed write, with its reason */
    return rc == WB_OK ? 0 : -1;
}

/* A job's results as when it failed. */
static void job_failed(job *j)
{
    j->pts = NULL;
    j->npts = 0;
    j->slope = j->lost = NAN;
    for (int i = 0; i < PAPER_NQUICK; ++i) j->q[i] = (paper_quick){.fell = 1};
}

/* Job k's results as the journal records them. */
static cJSON *job_json(const job *j, int k)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "job", k);
    if (j->kind == JOB_DIAGRAM) {
        cJSON *pts = j->pts ? cJSON_AddArrayToObject(o, "points") : NULL;
        for (int i = 0; pts && i < j->npts; ++i) cJSON_AddItemToArray(pts, wb_sweep_point_json(&j->pts[i]));
    } else if (j->kind == JOB_DOUBLING) {
        wb_json_put(o, "slope", j->slope);
        wb_json_put(o, "lost", j->lost);
    } else if (j->kind == JOB_ENGINE) {
        cJSON *runs = cJSON_AddArrayToObject(o, "runs");
        for (int i = 0; runs && i < PAPER_NQUICK; ++i) {
            const paper_quick *q = &j->q[i];
            cJSON *r = cJSON_CreateObject();
            const int flags[3] = {q->fell, q->period, q->slipped};
            const double v[3] = {q->L, q->T, q->alternation};
            wb_json_put_ints(r, "flags", flags, 3);
            wb_json_put_array(r, "L_T_alternation", v, 3);
            cJSON_AddItemToArray(runs, r);
        }
    }
    return o;
}

/* The results of job j from its journal line u; -1 if u is not one. */
static int job_restore(job *j, const cJSON *u)
{
    job_failed(j);
    if (j->kind == JOB_DIAGRAM) {
        const cJSON *pts = cJSON_GetObjectItem(u, "points");
        const int n = cJSON_GetArraySize(pts);
        if (!pts) return 0; /* the job had failed */
        if (n <= 0 || !(j->pts = calloc((size_t)n, sizeof *j->pts))) return -1;
        for (int i = 0; i < n; ++i)
            if (wb_sweep_point_read(cJSON_GetArrayItem(pts, i), &j->pts[i]) != 0) {
                free(j->pts);
                j->pts = NULL;
                return -1;
            }
        j->npts = n;
    } else if (j->kind == JOB_DOUBLING) {
        j->slope = wb_json_get(u, "slope");
        j->lost = wb_json_get(u, "lost");
    } else if (j->kind == JOB_ENGINE) {
        const cJSON *runs = cJSON_GetObjectItem(u, "runs");
        if (cJSON_GetArraySize(runs) != PAPER_NQUICK) return -1;
        for (int i = 0; i < PAPER_NQUICK; ++i) {
            const cJSON *r = cJSON_GetArrayItem(runs, i);
            int flags[3];
            double v[3];
            if (wb_json_get_ints(r, "flags", flags, 3) != 3 || wb_json_get_array(r, "L_T_alternation", v, 3) != 3)
                return -1;
            j->q[i] = (paper_quick){.fell = flags[0], .period = flags[1], .slipped = flags[2], .L = v[0], .T = v[1],
                                    .alternation = v[2]};
        }
    }
    return 0;
}

static cJSON *job_collect(void *user, int u, const char *path)
{
    const jobs *J = user;
    job *j = &J->j[J->job_of[u]];
    job_failed(j);
    /* the worker's file, exactly what job_work wrote for the job's kind */
    char *f = NULL;
    size_t len = 0;
    if (wb_read_input(path, WB_OUTPUT_MAX, "a worker's result", &f, &len, NULL) != WB_OK) len = 0;
    if (j->kind == JOB_DIAGRAM && len >= sizeof(int)) {
        int n = 0;
        memcpy(&n, f, sizeof n);
        if (n > 0 && n < 100000 && len == sizeof n + (size_t)n * sizeof *j->pts &&
            (j->pts = calloc((size_t)n, sizeof *j->pts))) {
            memcpy(j->pts, f + sizeof n, (size_t)n * sizeof *j->pts);
            j->npts = n;
        }
    } else if (j->kind == JOB_DOUBLING && len == 2 * sizeof(double)) {
        double v[2];
        memcpy(v, f, sizeof v);
        j->slope = v[0], j->lost = v[1];
    } else if (j->kind == JOB_ENGINE && len == sizeof j->q) {
        memcpy(j->q, f, sizeof j->q);
    }
    free(f);
    return job_json(j, J->job_of[u]);
}

/* A job the tool lost (its worker killed, failed or timed out): no
 * results; the paper is not written without it (paper_jobs_run). */
static void job_lost(void *user, int u, int part, const char *why)
{
    (void)part, (void)why;
    const jobs *J = user;
    job_failed(&J->j[J->job_of[u]]);
}

/* Job u named for a message: what it computes, and for what. */
static void job_name(void *user, int u, int part, char *buf, size_t n)
{
    (void)part;
    const jobs *J = user;
    const int k = J->job_of[u];
    const job *j = &J->j[k];
    if (j->kind == JOB_ENGINE) snprintf(buf, n, "the study of %s's runs", j->e->name);
    else if (k == J_GARCIA) snprintf(buf, n, "the hip-mass walker's period-doubling slope");
    else if (j->kind == JOB_DOUBLING) snprintf(buf, n, "period-doubling slope %d of Figs. 13-15", k - J_DK + 1);
    else snprintf(buf, n, "slope diagram %d of Figs. 13-15", k - J_GK + 1);
}

static int job_locate(void *user, const cJSON *entry, int *part)
{
    const jobs *J = user;
    const int k = wb_json_get_int(entry, "job", -1);
    *part = 0;
    return k >= 0 && k < NJOBS ? J->unit_of[k] : -1;
}

static int job_read(void *user, int u, int part, const cJSON *entry)
{
    (void)part;
    const jobs *J = user;
    return job_restore(&J->j[J->job_of[u]], entry);
}

int paper_jobs_run(const wb_paper_plan *p, const paper_scenarios *s, wb_jpool *jp, paper_jobs *out,
                   wb_error *err)
{
    memset(out, 0, sizeof *out);
    paper_progress(p, "Figs. 13-15: period doubling for four k, three c, three friction pairs");
    job *J = calloc(NJOBS, sizeof *J);
    if (!J) return wb_fail(err, WB_ERR_IO, "out of memory");
    for (int i = 0; i < PAPER_NK; ++i) {
        J[J_DK + i] = (job){.kind = JOB_DOUBLING, .d = paper_with(&s->t1, "contact.k", paper_k[i])};
        J[J_GK + i] = (job){.kind = JOB_DIAGRAM, .d = J[J_DK + i].d};
    }
    for (int i = 0; i < PAPER_NC; ++i) {
        J[J_DC + i] = (job){.kind = JOB_DOUBLING, .d = paper_with(&s->t1, "contact.c", paper_c[i])};
        J[J_GC + i] = (job){.kind = JOB_DIAGRAM, .d = J[J_DC + i].d};
    }
    for (int i = 0; i < PAPER_NMU; ++i) {
        J[J_DM + i] = (job){.kind = JOB_DOUBLING,
                            .d = paper_with2(&s->t1, "contact.mus", paper_mu[i][0], "contact.mud", paper_mu[i][1])};
        J[J_GM + i] = (job){.kind = JOB_DIAGRAM, .d = J[J_DM + i].d};
    }
    const wb_engine_ops *forced[PAPER_NFORCED];
    const int nforced = paper_forced(forced);
    for (int i = 0; i < PAPER_NFORCED; ++i) {
        const wb_engine_ops *e = i < nforced ? forced[i] : NULL;
        J[J_ENG + i] = (job){.kind = e ? JOB_ENGINE : JOB_NONE, .e = e,
                             .runs = {&s->t1, &s->t2, &s->klo, &s->khi, &s->slip, &s->low}};
    }
    J[J_GARCIA] = (job){.kind = JOB_DOUBLING, .d = s->garcia};
    if (p->quick) /* the plan's smoke test: one diagram, the reference's runs */
        for (int i = 0; i < NJOBS; ++i)
            if (i != J_GK && i != J_ENG) J[i].kind = JOB_NONE;
    /* the jobs: each study one unit, journaled as it is done (those the
     * journal holds are not run again) */
    int job_of[NJOBS], unit_of[NJOBS], nstudies = 0;
    for (int k = 0; k < NJOBS; ++k) {
        if (J[k].kind == JOB_NONE) job_failed(&J[k]); /* no engine: no results, as ever */
        unit_of[k] = J[k].kind == JOB_NONE ? -1 : nstudies;
        if (J[k].kind != JOB_NONE) job_of[nstudies++] = k;
    }
    jobs JS = {.j = J, .job_of = job_of, .unit_of = unit_of};
    const wb_jpool_spec spec = {.units = nstudies, .work = job_work, .collect = job_collect, .lost = job_lost,
                                .name = job_name, .locate = job_locate, .restore = job_read, .user = &JS,
                                .workers = p->jobs, .timeout = p->unit_timeout, .tmpdir_parent = p->out,
                                .progress = p->progress, .what = "paper studies", .parts_what = "studies",
                                .line_is = "a study of this paper"};
    const int rc = wb_jpool_run(jp, &spec, err);
    if (rc != WB_OK) { /* a study lost: the others are journaled for --resume */
        for (int i = 0; i < NJOBS; ++i) free(J[i].pts);
        free(J);
        return rc == WB_ERR_STOPPED || rc == WB_ERR_INPUT || rc == WB_ERR_LOST ? rc : WB_ERR_IO;
    }
    for (int i = 0; i < PAPER_NK; ++i) {
        out->dk[i] = J[J_DK + i].slope, out->dk_lost[i] = J[J_DK + i].lost;
        out->gk[i] = J[J_GK + i].pts, out->ngk[i] = J[J_GK + i].npts;
    }
    for (int i = 0; i < PAPER_NC; ++i) {
        out->dc[i] = J[J_DC + i].slope, out->dc_lost[i] = J[J_DC + i].lost;
        out->gc[i] = J[J_GC + i].pts, out->ngc[i] = J[J_GC + i].npts;
    }
    for (int i = 0; i < PAPER_NMU; ++i) {
        out->dm[i] = J[J_DM + i].slope, out->dm_lost[i] = J[J_DM + i].lost;
        out->gm[i] = J[J_GM + i].pts, out->ngm[i] = J[J_GM + i].npts;
    }
    for (int i = 0; i < PAPER_NFORCED; ++i) {
        out->have[i] = J[J_ENG + i].kind == JOB_ENGINE;
        out->name[i] = out->have[i] ? J[J_ENG + i].e->name : NULL;
        memcpy(out->eng[i], J[J_ENG + i].q, sizeof out->eng[i]);
    }
    out->garcia = J[J_GARCIA].slope;
    free(J);
    return WB_OK;
}

void paper_jobs_free(paper_jobs *j)
{
    for (int i = 0; i < PAPER_NK; ++i) free(j->gk[i]);
    for (int i = 0; i < PAPER_NC; ++i) free(j->gc[i]);
    for (int i = 0; i < PAPER_NMU; ++i) free(j->gm[i]);
    memset(j, 0, sizeof *j);
}
