/* walkbench — the paper's studies and claims (paper.h): the order of the
 * parts (paper_internal.h) and the helpers they share. */
#include "paper_internal.h"

#include "engines.h"

#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>

#include "jpool.h"
#include "stop.h"
#include "walkbench/report.h"
#include "walkbench/scenario.h"

const double paper_trend_k[PAPER_NTREND] = {0.5e6, 0.75e6, 1.0e6, 1.25e6, 1.5e6};
const double paper_trend_c[PAPER_NTREND] = {1.6e6, 1.85e6, 2.1e6, 2.35e6, 2.6e6};
const double paper_small_c[PAPER_NSMALLC] = {1e5, 1e4, 0.0};
const double paper_k[PAPER_NK] = {0.5e6, 0.75e6, 1.0e6, 1.5e6};
const double paper_c[PAPER_NC] = {5e6, 1e7, 2e7};
const double paper_mu[PAPER_NMU][2] = {{0.5, 0.4}, {0.4, 0.3}, {0.3, 0.2}};
const double paper_rigid_k[PAPER_NRIGID] = {1e6, 1e7, 1e8};
int paper_forced(const wb_engine_ops *out[PAPER_NFORCED])
{
    int n = 0;
    for (int i = 0; wb_engine_at(i) && n < PAPER_NFORCED; ++i) {
        const wb_engine_ops *e = wb_engine_at(i);
        if (e->mode == WB_MODE_REFERENCE || e->mode == WB_MODE_FORCED || e->mode == WB_MODE_IMPLICIT) out[n++] = e;
    }
    return n;
}

static int load(const wb_paper_plan *p, const char *name, wb_desc *d, wb_error *err)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", p->scenario_dir, name);
    int rc = wb_scenario_load(path, NULL, 0, d, err);
    for (int i = 0; rc == WB_OK && i < p->nsettings; ++i) {
        const wb_setting *st = &p->settings[i];
        rc = wb_desc_add_setting(d, st->engine, st->key, st->value, st->where, err);
    }
    return rc;
}

wb_desc paper_with(const wb_desc *d, const char *key, double v)
{
    wb_desc e = *d;
    char set[128];
    wb_error err = {{0}};
    snprintf(set, sizeof set, "%s=%.17g", key, v);
    wb_scenario_override(&e, set, &err);
    return e;
}

wb_desc paper_with2(const wb_desc *d, const char *k1, double v1, const char *k2, double v2)
{
    wb_desc e = *d;
    char set[128];
    wb_error err = {{0}};
    /* lower mud first when lowering, so that mud <= mus holds at each step */
    snprintf(set, sizeof set, "%s=%.17g", k2, v2);
    wb_scenario_override(&e, set, &err);
    snprintf(set, sizeof set, "%s=%.17g", k1, v1);
    wb_scenario_override(&e, set, &err);
    snprintf(set, sizeof set, "%s=%.17g", k2, v2);
    wb_scenario_override(&e, set, &err);
    return e;
}

void paper_progress(const wb_paper_plan *p, const char *what)
{
    if (p->progress) fprintf(stderr, "walkbench paper: %s\n", what);
}

int wb_paper_run(const wb_paper_plan *p, wb_error *err)
{
    if (wb_mkdirs(p->out, err) != WB_OK) return WB_ERR_IO;
    paper_scenarios s;
    if (load(p, "table1.ini", &s.t1, err) != WB_OK || load(p, "table2.ini", &s.t2, err) != WB_OK ||
        load(p, "garcia.ini", &s.garcia, err) != WB_OK)
        return WB_ERR_INPUT;
    s.slip = paper_with2(&s.t1, "contact.mus", 0.3, "contact.mud", 0.2);
    s.low = paper_with2(&s.t1, "contact.mus", 0.2, "contact.mud", 0.1);
    s.klo = paper_with(&s.t1, "contact.k", 0.5e6);
    s.khi = paper_with(&s.t1, "contact.k", 1.5e6);

    /* the plan: the scenarios, the engines of the headline claims, the version */
    cJSON *plan = cJSON_CreateObject();
    cJSON_AddStringToObject(plan, "command", "paper");
    cJSON *sc = cJSON_AddObjectToObject(plan, "scenarios");
    cJSON_AddItemToObject(sc, "table1", wb_journal_scenario(&s.t1));
    cJSON_AddItemToObject(sc, "table2", wb_journal_scenario(&s.t2));
    cJSON_AddItemToObject(sc, "garcia", wb_journal_scenario(&s.garcia));
    cJSON *eng = cJSON_AddArrayToObject(plan, "engines");
    const wb_engine_ops *forced[PAPER_NFORCED];
    for (int i = 0, n = paper_forced(forced); i < n; ++i) cJSON_AddItemToArray(eng, wb_journal_engine(forced[i], &s.t1));
    wb_jpool jp;
    const int jrc = wb_jpool_open(&jp, p->out, plan, p->resume, err);
    if (jrc != WB_OK) return jrc;

    paper_measures *m = calloc(1, sizeof *m);
    int rc = m ? paper_measure(p, &s, m, err) : wb_fail(err, WB_ERR_NOMEM, "out of memory");
    /* the cheap measurements are not journaled: a stop during them keeps
     * the studies journaled before */
    if (rc == WB_OK && wb_stop_requested())
        rc = wb_fail(err, WB_ERR_STOPPED, "stopped by %s: %d studies are kept in %s",
                     wb_stop_name(wb_stop_requested()), wb_journal_kept(&jp.journal), jp.journal.dir);
    paper_jobs j;
    if (rc == WB_OK) rc = paper_jobs_run(p, &s, &jp, &j, err);
    wb_jpool_close(&jp);
    if (rc != WB_OK) {
        free(m);
        return rc;
    }
    paper_measure_jobs(p, &s, &j, m);
    rc = paper_plots(p, &s, m, &j, err);
    paper_claim claims[PAPER_NCLAIMS];
    paper_claims(m, claims);
    if (rc == WB_OK) rc = paper_report(p, &s, m, &j, claims, err);
    paper_jobs_free(&j);
    free(m);
    return rc;
}
