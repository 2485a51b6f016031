/* walkbench — the gait's stability in each engine (stability.h). */
#include "stability.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "continuation.h"
#include "doc.h"
#include "jpool.h"
#include "walkbench/error.h"
#include "walkbench/report.h"

/* Table I's doubling slope on the reference, located to 1e-8 by the
 * sensitivities' multipliers (docs/studies.md), which the report quotes
 * beside the study's own. */
#define REF_DOUBLING 0.0984128

static double seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static void summarize(const wb_fixedpoint *fp, wb_stab_fp *o)
{
    memset(o, 0, sizeof *o);
    o->converged = fp->converged;
    o->period = fp->period;
    o->method = fp->method;
    o->mod = o->u_mod = o->re = o->im = o->u_re = o->u_im = o->step_length = NAN;
    o->noise = fp->noise;
    if (!fp->converged) {
        snprintf(o->why, sizeof o->why, "%s", fp->why);
        return;
    }
    o->stable = fp->stable;
    o->mod = fp->max_mult;
    o->u_mod = fp->max_mult_u;
    o->re = fp->mult_re[0];
    o->im = fabs(fp->mult_im[0]);
    o->u_re = fp->mult_u_re[0];
    o->u_im = fp->mult_u_im[0];
    o->step_length = fp->step_length;
}

static void first_doubling(void *user, const wb_bifurcation *b)
{
    wb_stability *s = user;
    if (s->doubling_found || b->kind != WB_BIF_PERIOD_DOUBLING || b->jump == WB_JUMP_ORBIT) return;
    s->doubling_found = 1;
    s->doubling = b->value;
    s->doubling_lo = b->lo;
    s->doubling_hi = b->hi;
    s->doubling_limited = b->limited;
}

int wb_stability_of(const wb_desc *t1, const wb_desc *t2, const wb_engine_ops *e, wb_stability *out, wb_error *err)
{
    const double t0 = seconds();
    memset(out, 0, sizeof *out);
    snprintf(out->engine, sizeof out->engine, "%s", e->name);
    out->doubling = out->doubling_lo = out->doubling_hi = out->lost_at = NAN;
    wb_params prm;
    int rc = wb_params_resolve(e, t1, &prm, err);
    if (rc != WB_OK) return rc;
    const int idt = wb_param_index(e, "dt");
    out->dt = idt >= 0 ? prm.v[idt] : 0.0;
    wb_fixedpoint f;
    if ((rc = wb_fp_solve(t1, e, 1, NULL, &f, err)) != WB_OK) return rc;
    summarize(&f, &out->t1);
    for (int p = 0; p < WB_NPUSH; ++p)
        out->push[p] = (wb_push_response){.kind = wb_push_defs[p].kind, .size = wb_push_defs[p].size,
                                          .re = NAN, .im = NAN, .modulus = NAN, .u_modulus = NAN,
                                          .rotation = NAN, .u_rotation = NAN};
    if (f.converged && (rc = wb_fp_push(t1, e, &f, out->push, err)) != WB_OK) return rc;
    wb_fixedpoint f2;
    if ((rc = wb_fp_solve(t2, e, 2, NULL, &f2, err)) != WB_OK) return rc;
    summarize(&f2, &out->t2);
    /* Table I's gait along the slope, to its first doubling */
    wb_vary v = {.from = t1->gamma, .to = WB_STAB_GAMMA_TO, .step = WB_STAB_GAMMA_STEP};
    snprintf(v.key, sizeof v.key, "model.gamma");
    v.n = (int)floor((v.to - v.from) / v.step + 1e-9) + 1;
    const wb_cont_plan cp = {.base = t1, .engine = e, .period = 1, .vary = v,
                             .stop = WB_CONT_STOP_DOUBLING | WB_CONT_STOP_LOST, .on_event = first_doubling,
                             .user = out};
    wb_cont_result cr;
    if ((rc = wb_continue(&cp, &cr, err)) != WB_OK) return rc;
    if (!out->doubling_found) out->lost_at = cr.lost_at;
    out->wall = seconds() - t0;
    out->have = 1;
    return WB_OK;
}

/* ---- JSON ------------------------------------------------------------- */

static cJSON *fp_json(const wb_stab_fp *f)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddBoolToObject(o, "converged", f->converged);
    cJSON_AddNumberToObject(o, "period", f->period);
    cJSON_AddStringToObject(o, "jacobian", wb_fp_method_name((wb_fp_method)f->method));
    cJSON_AddBoolToObject(o, "stable", f->stable);
    const double m[2] = {f->re, f->im}, u[2] = {f->u_re, f->u_im};
    wb_json_put_array(o, "dominant_multiplier", m, 2);
    wb_json_put_array(o, "dominant_multiplier_uncertainty", u, 2);
    wb_json_put(o, "modulus", f->mod);
    wb_json_put(o, "modulus_uncertainty", f->u_mod);
    wb_json_put(o, "step_length_m", f->step_length);
    wb_json_put(o, "map_noise", f->noise);
    if (!f->converged) cJSON_AddStringToObject(o, "why", f->why);
    return o;
}

static int fp_read(const cJSON *o, wb_stab_fp *f)
{
    memset(f, 0, sizeof *f);
    if (!cJSON_IsObject(o)) return -1;
    const cJSON *c = cJSON_GetObjectItem(o, "converged"), *j = cJSON_GetObjectItem(o, "jacobian");
    if (!cJSON_IsBool(c) || !cJSON_IsString(j)) return -1;
    f->converged = cJSON_IsTrue(c);
    f->period = wb_json_get_int(o, "period", 0);
    f->method = !strcmp(j->valuestring, "least_squares") ? WB_FP_LSQ : WB_FP_CENTRAL;
    f->stable = cJSON_IsTrue(cJSON_GetObjectItem(o, "stable"));
    double m[2] = {NAN, NAN}, u[2] = {NAN, NAN};
    wb_json_get_array(o, "dominant_multiplier", m, 2);
    wb_json_get_array(o, "dominant_multiplier_uncertainty", u, 2);
    f->re = m[0], f->im = m[1], f->u_re = u[0], f->u_im = u[1];
    f->mod = wb_json_get(o, "modulus");
    f->u_mod = wb_json_get(o, "modulus_uncertainty");
    f->step_length = wb_json_get(o, "step_length_m");
    f->noise = wb_json_get(o, "map_noise");
    const cJSON *w = cJSON_GetObjectItem(o, "why");
    if (cJSON_IsString(w)) snprintf(f->why, sizeof f->why, "%s", w->valuestring);
    return 0;
}

cJSON *wb_stability_json(const wb_stability *s)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "engine", s->engine);
    wb_json_put(o, "dt_s", s->dt);
    cJSON_AddItemToObject(o, "table1", fp_json(&s->t1));
    cJSON_AddItemToObject(o, "table2", fp_json(&s->t2));
    cJSON *pa = cJSON_AddArrayToObject(o, "push_response");
    for (int p = 0; p < WB_NPUSH; ++p) {
        const wb_push_response *r = &s->push[p];
        cJSON *j = cJSON_CreateObject();
        cJSON_AddStringToObject(j, "push", wb_push_name(r->kind));
        cJSON_AddNumberToObject(j, "size", r->size);
        cJSON_AddBoolToObject(j, "fell", r->fell);
        cJSON_AddBoolToObject(j, "fitted", r->fitted);
        cJSON_AddNumberToObject(j, "rows_fitted", r->rows);
        wb_json_put(j, "decay_per_step", r->modulus);
        wb_json_put(j, "decay_per_step_uncertainty", r->u_modulus);
        wb_json_put(j, "rotation_per_step_rad", r->rotation);
        wb_json_put(j, "rotation_per_step_uncertainty", r->u_rotation);
        cJSON_AddItemToArray(pa, j);
    }
    cJSON *db = cJSON_AddObjectToObject(o, "doubling");
    cJSON_AddBoolToObject(db, "found", s->doubling_found);
    wb_json_put(db, "gamma", s->doubling);
    const double br[2] = {s->doubling_lo, s->doubling_hi};
    wb_json_put_array(db, "bracket", br, 2);
    cJSON_AddBoolToObject(db, "precision_limited", s->doubling_limited);
    wb_json_put(db, "lost_at", s->lost_at);
    wb_json_put(o, "wall_s", s->wall);
    return o;
}

int wb_stability_read(const cJSON *o, wb_stability *s)
{
    memset(s, 0, sizeof *s);
    const cJSON *e = cJSON_GetObjectItem(o, "engine"), *pa = cJSON_GetObjectItem(o, "push_response"),
                *db = cJSON_GetObjectItem(o, "doubling");
    if (!cJSON_IsString(e) || strlen(e->valuestring) >= sizeof s->engine || !cJSON_IsObject(db) ||
        cJSON_GetArraySize(pa) != WB_NPUSH || fp_read(cJSON_GetObjectItem(o, "table1"), &s->t1) ||
        fp_read(cJSON_GetObjectItem(o, "table2"), &s->t2))
        return -1;
    snprintf(s->engine, sizeof s->engine, "%s", e->valuestring);
    s->dt = wb_json_get(o, "dt_s");
    for (int p = 0; p < WB_NPUSH; ++p) {
        const cJSON *j = cJSON_GetArrayItem(pa, p);
        wb_push_response *r = &s->push[p];
        r->kind = wb_push_defs[p].kind;
        r->size = wb_push_defs[p].size;
        r->fell = cJSON_IsTrue(cJSON_GetObjectItem(j, "fell"));
        r->fitted = cJSON_IsTrue(cJSON_GetObjectItem(j, "fitted"));
        r->rows = wb_json_get_int(j, "rows_fitted", 0);
        r->modulus = wb_json_get(j, "decay_per_step");
        r->u_modulus = wb_json_get(j, "decay_per_step_uncertainty");
        r->rotation = wb_json_get(j, "rotation_per_step_rad");
        r->u_rotation = wb_json_get(j, "rotation_per_step_uncertainty");
    }
    s->doubling_found = cJSON_IsTrue(cJSON_GetObjectItem(db, "found"));
    s->doubling = wb_json_get(db, "gamma");
    double br[2] = {NAN, NAN};
    wb_json_get_array(db, "bracket", br, 2);
    s->doubling_lo = br[0], s->doubling_hi = br[1];
    s->doubling_limited = cJSON_IsTrue(cJSON_GetObjectItem(db, "precision_limited"));
    s->lost_at = wb_json_get(db, "lost_at");
    s->wall = wb_json_get(o, "wall_s");
    s->have = 1;
    return 0;
}

int wb_stability_load(const char *path, wb_stability **out, int *n, wb_error *err)
{
    *out = NULL;
    *n = 0;
    char *text = NULL;
    size_t len = 0;
    int rc = wb_read_input(path, WB_OUTPUT_MAX, "a stability.json", &text, &len, err);
    if (rc != WB_OK) return rc;
    cJSON *j = cJSON_ParseWithLength(text, len);
    free(text);
    const cJSON *recs = cJSON_GetObjectItem(j, "engines");
    const int m = cJSON_GetArraySize(recs);
    if (!j || !cJSON_IsArray(recs) || m < 1) {
        cJSON_Delete(j);
        return wb_fail(err, WB_ERR_INPUT, "%s: not a stability.json (walkbench stability): no \"engines\" array",
                       path);
    }
    wb_stability *s = calloc((size_t)m, sizeof *s);
    if (!s) {
        cJSON_Delete(j);
        return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    }
    for (int i = 0; i < m; ++i)
        if (wb_stability_read(cJSON_GetArrayItem(recs, i), &s[i]) != 0) {
            cJSON_Delete(j);
            free(s);
            return wb_fail(err, WB_ERR_INPUT, "%s: engines[%d] is not a stability record", path, i);
        }
    cJSON_Delete(j);
    *out = s;
    *n = m;
    return WB_OK;
}

/* ---- the section ------------------------------------------------------ */

static void fmt_fp(char *buf, size_t n, const wb_stab_fp *f)
{
    if (!f->converged) snprintf(buf, n, "no fixed point");
    else if (f->im > 0) snprintf(buf, n, "%.4f ± %.2g (%.4f ± %.4fi)", f->mod, f->u_mod, f->re, f->im);
    else snprintf(buf, n, "%.4f ± %.2g (real, %+.4f)", f->mod, f->u_mod, f->re);
}

/* The push responses' decay per step: the swing-angle push of 0.01 rad and
 * the hip's of 0.02 m/s, the smaller of each kind. */
static void fmt_push(char *buf, size_t n, const wb_stability *s)
{
    size_t k = 0;
    buf[0] = '\0';
    for (int p = 0; p < WB_NPUSH && k < n; ++p) {
        const wb_push_response *r = &s->push[p];
        const char *name = r->kind == WB_PUSH_HIP_VELOCITY ? "hip" : "swing";
        if (r->fell) k += (size_t)snprintf(buf + k, n - k, "%s%s %g: falls", k ? "; " : "", name, r->size);
        else if (!r->fitted) k += (size_t)snprintf(buf + k, n - k, "%s%s %g: –", k ? "; " : "", name, r->size);
        else k += (size_t)snprintf(buf + k, n - k, "%s%s %g: %.3f ± %.2g", k ? "; " : "", name, r->size, r->modulus,
                                   r->u_modulus);
    }
}

void wb_stability_section(wb_doc *d, int level, const wb_stability *s, int n, const char *source)
{
    const wb_stability *ref = NULL;
    for (int i = 0; i < n; ++i)
        if (s[i].have && !strcmp(s[i].engine, "reference")) ref = &s[i];
    char rl[64] = "not in this study", rd[64] = "not in this study";
    if (ref && ref->t1.converged) snprintf(rl, sizeof rl, "%.5f", ref->t1.mod);
    if (ref && ref->doubling_found) snprintf(rd, sizeof rd, "%.7f", ref->doubling);
    wb_doc_heading(d, level, "Gait stability");
    wb_doc_para(d,
                "Each engine's own step-to-step map (%s): Table I's period-one gait and Table II's period-two "
                "gait as fixed points, the dominant Floquet multiplier's modulus |λ| with its standard "
                "uncertainty (least squares on a rough, fixed-step map; docs/studies.md), the walk back from "
                "four pushes (the decay per step by Prony's method: a second estimate of |λ| without a Jacobian), "
                "and Table I's period-doubling slope along the slope, located by bisection to the precision the "
                "engine's map allows. The reference's Table I: |λ| = %s; its doubling: γ = %s (docs/studies.md: "
                "%.7f, to 1e-8). Δ is against the reference, in combined uncertainties u for |λ|.",
                source, rl, rd, REF_DOUBLING);
    static const char *const head[] = {"engine", "dt [s]", "Table I |λ| ± u", "Δ|λ| vs reference",
                                       "Table II (period 2) |λ| ± u", "doubling slope γ", "Δγ vs reference",
                                       "decay per step after a push", "time [s]"};
    wb_doc_table(d, 9, head);
    for (int i = 0; i < n; ++i) {
        const wb_stability *r = &s[i];
        char c[9][200];
        snprintf(c[0], sizeof c[0], "%s", r->engine);
        if (!r->have) {
            snprintf(c[1], sizeof c[1], "no result (its unit was lost)");
            for (int k = 2; k < 9; ++k) c[k][0] = '\0';
        } else {
            if (r->dt > 0) snprintf(c[1], sizeof c[1], "%g", r->dt);
            else snprintf(c[1], sizeof c[1], "adaptive");
            fmt_fp(c[2], sizeof c[2], &r->t1);
            if (ref && ref != r && r->t1.converged && ref->t1.converged)
                snprintf(c[3], sizeof c[3], "%+.4f (%.1f u)", r->t1.mod - ref->t1.mod,
                         fabs(r->t1.mod - ref->t1.mod) / hypot(r->t1.u_mod, ref->t1.u_mod));
            else c[3][0] = '\0';
            fmt_fp(c[4], sizeof c[4], &r->t2);
            if (r->doubling_found) { /* as many digits as the bracket holds */
                const double br = r->doubling_hi - r->doubling_lo;
                const int dig = br > 0 ? (int)fmin(9, fmax(3, ceil(-log10(br)))) : 5;
                snprintf(c[5], sizeof c[5], "%.*f (bracket %.1e%s)", dig, r->doubling, br,
                         r->doubling_limited ? ", the map's precision" : "");
            }
            else if (!isnan(r->lost_at)) snprintf(c[5], sizeof c[5], "none: no gait from γ = %.3f", r->lost_at);
            else snprintf(c[5], sizeof c[5], "none up to γ = %.2f", WB_STAB_GAMMA_TO);
            if (ref && ref != r && r->doubling_found && ref->doubling_found)
                snprintf(c[6], sizeof c[6], "%+.5f", r->doubling - ref->doubling);
            else c[6][0] = '\0';
            fmt_push(c[7], sizeof c[7], r);
            snprintf(c[8], sizeof c[8], "%.0f", r->wall);
        }
        const char *row[9] = {c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7], c[8]};
        wb_doc_row(d, NULL, row);
    }
    wb_doc_table_end(d);
}

/* ---- the study on the journaled pool ----------------------------------- */

typedef struct stab_run {
    const wb_stability_plan *p;
    wb_stability *s; /* per engine */
} stab_run;

static int stab_work(void *user, int k, int from, const char *path)
{
    (void)from;
    const stab_run *R = user;
    const wb_engine_ops *e = R->p->engines[k];
    wb_desc t1 = *R->p->t1, t2 = *R->p->t2;
    wb_error err = {{0}};
    int rc = WB_OK;
    if (R->p->dt > 0 && wb_engine_default_dt(e) > 0) {
        rc = wb_engine_set_dt(&t1, e, R->p->dt, "--dt", &err);
        if (rc == WB_OK) rc = wb_engine_set_dt(&t2, e, R->p->dt, "--dt", &err);
    }
    wb_stability s;
    if (rc == WB_OK) rc = wb_stability_of(&t1, &t2, e, &s, &err);
    if (rc != WB_OK) {
        fprintf(stderr, "walkbench stability: %s: %s\n", e->name, err.msg);
        return -1;
    }
    wb_atomic a;
    rc = wb_atomic_open(&a, path, &err);
    if (rc == WB_OK) {
        fwrite(&s, sizeof s, 1, a.f);
        rc = wb_atomic_commit(&a, &err);
    }
    if (rc != WB_OK) fprintf(stderr, "walkbench stability: %s\n", err.msg);
    return rc == WB_OK ? 0 : -1;
}

static cJSON *stab_collect(void *user, int k, const char *path)
{
    const stab_run *R = user;
    char *f = NULL;
    size_t len = 0;
    if (wb_read_input(path, WB_OUTPUT_MAX, "a worker's result", &f, &len, NULL) != WB_OK) len = 0;
    cJSON *o = NULL;
    if (len == sizeof R->s[k]) {
        memcpy(&R->s[k], f, sizeof R->s[k]);
        o = wb_stability_json(&R->s[k]);
        cJSON_AddNumberToObject(o, "unit", k);
    }
    free(f);
    return o;
}

static void stab_lost(void *user, int k, int part, const char *why)
{
    (void)part, (void)why;
    const stab_run *R = user;
    memset(&R->s[k], 0, sizeof R->s[k]);
    snprintf(R->s[k].engine, sizeof R->s[k].engine, "%s", R->p->engines[k]->name);
}

static void stab_name(void *user, int k, int part, char *buf, size_t n)
{
    (void)part;
    const stab_run *R = user;
    snprintf(buf, n, "the stability of %s", R->p->engines[k]->name);
}

static int stab_locate(void *user, const cJSON *entry, int *part)
{
    const stab_run *R = user;
    const int k = wb_json_get_int(entry, "unit", -1);
    *part = 0;
    return k >= 0 && k < R->p->nengines ? k : -1;
}

static int stab_restore(void *user, int k, int part, const cJSON *entry)
{
    (void)part;
    const stab_run *R = user;
    return wb_stability_read(entry, &R->s[k]) == 0 && !strcmp(R->s[k].engine, R->p->engines[k]->name) ? 0 : -1;
}

int wb_stability_run(const wb_stability_plan *p, wb_error *err)
{
    if (wb_mkdirs(p->out, err) != WB_OK) return WB_ERR_IO;
    cJSON *plan = cJSON_CreateObject();
    cJSON_AddStringToObject(plan, "command", "stability");
    cJSON *sc = cJSON_AddObjectToObject(plan, "scenarios");
    cJSON_AddItemToObject(sc, "table1", wb_journal_scenario(p->t1));
    cJSON_AddItemToObject(sc, "table2", wb_journal_scenario(p->t2));
    cJSON *eng = cJSON_AddArrayToObject(plan, "engines");
    for (int i = 0; i < p->nengines; ++i) cJSON_AddItemToArray(eng, wb_journal_engine(p->engines[i], p->t1));
    wb_json_put(plan, "dt", p->dt > 0 ? p->dt : 0.0);
    wb_jpool jp;
    int rc = wb_jpool_open(&jp, p->out, plan, p->resume, err);
    if (rc != WB_OK) return rc;
    stab_run R = {.p = p, .s = calloc((size_t)p->nengines, sizeof(wb_stability))};
    if (!R.s) {
        wb_jpool_close(&jp);
        return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    }
    const wb_jpool_spec spec = {.units = p->nengines, .work = stab_work, .collect = stab_collect, .lost = stab_lost,
                                .name = stab_name, .locate = stab_locate, .restore = stab_restore, .user = &R,
                                .workers = p->jobs, .timeout = p->unit_timeout, .tmpdir_parent = p->out,
                                .progress = p->progress, .what = "engines", .line_is = "an engine of this study"};
    rc = wb_jpool_run(&jp, &spec, err);
    wb_jpool_close(&jp);
    if (rc != WB_OK && rc != WB_ERR_LOST) {
        free(R.s);
        return rc;
    }
    /* the outputs, with any engine lost listed as having no result */
    wb_error werr = {{0}};
    cJSON *out = cJSON_CreateObject();
    cJSON *recs = cJSON_AddArrayToObject(out, "engines");
    for (int i = 0; i < p->nengines; ++i)
        if (R.s[i].have) cJSON_AddItemToArray(recs, wb_stability_json(&R.s[i]));
    char path[4200];
    snprintf(path, sizeof path, "%s/stability.json", p->out);
    int wrc = wb_write_json(path, out, &werr);
    cJSON_Delete(out);
    wb_doc d;
    wb_doc_begin(&d, "walkbench stability", NULL);
    wb_stability_section(&d, 1, R.s, p->nengines, "walkbench stability");
    if (wrc == WB_OK) wrc = wb_doc_write(&d, p->out, "stability", &werr);
    wb_doc_free(&d);
    free(R.s);
    if (wrc != WB_OK) return wb_fail(err, wrc, "%s", werr.msg);
    return rc;
}
