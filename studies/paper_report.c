/* walkbench — `walkbench paper`'s report (paper_internal.h): paper.md and
 * paper.html from the same content (support/doc.h), and paper.json with
 * the claims and the rigid-limit comparison, for scripts. */
#include "paper_internal.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>

#include "doc.h"
#include "stability.h"
#include "walkbench/report.h"

/* Each forced engine's headline runs, one row each. */
static void engines_table(wb_doc *d, const paper_jobs *j)
{
    static const char *const head[] = {"engine", "Table I", "Table II", "step length k 0.5e6 to 1.5e6", "0.3/0.2",
                                       "0.2/0.1"};
    wb_doc_table(d, 6, head);
    for (int i = 0; i < PAPER_NFORCED; ++i) {
        if (!j->have[i]) continue;
        const paper_quick *q = j->eng[i];
        const paper_quick a = q[0], b = q[1], kl = q[2], kh = q[3], s1 = q[4], s2 = q[5];
        char ta[64], tb[64], tk[64];
        if (a.fell) snprintf(ta, sizeof ta, "falls");
        else snprintf(ta, sizeof ta, "walks, %s, L %.4f m", a.period ? (a.period == 1 ? "period-1" : "periodic") : "aperiodic", a.L);
        if (b.fell) snprintf(tb, sizeof tb, "falls");
        else snprintf(tb, sizeof tb, "walks, steps alternate by %.1f %%", 100 * b.alternation);
        if (kl.fell || kh.fell) snprintf(tk, sizeof tk, "a run fell");
        else snprintf(tk, sizeof tk, "%+.2f %%", paper_pct(kl.L, kh.L));
        const char *row[6] = {j->name[i], ta, tb, tk, s1.fell ? "falls" : (s1.slipped ? "walks, slips" : "walks"),
                              s2.fell ? "falls" : "walks"};
        wb_doc_row(d, NULL, row);
    }
    wb_doc_table_end(d);
}

/* The compliant hip-mass walker at three k against the rigid one. */
static void rigid_table(wb_doc *d, const paper_measures *m)
{
    static const char *const head[] = {"k (c = 1e4 k)", "stance angle at heel strike [rad]", "error", "step time",
                                       "error", "step length", "error"};
    wb_doc_table(d, 7, head);
    for (int i = 0; i < PAPER_NRIGID; ++i) {
        if (m->rigid_ok[i] < 0) continue; /* the run failed */
        char c[7][32];
        snprintf(c[0], sizeof c[0], "%.0e", paper_rigid_k[i]);
        if (m->rigid_ok[i]) {
            snprintf(c[1], sizeof c[1], "%.6f", m->rigid_th[i]);
            snprintf(c[2], sizeof c[2], "%+.2e", m->rigid_th[i] - m->rigid_theta);
            snprintf(c[3], sizeof c[3], "%.6f", m->rigid_T[i]);
            snprintf(c[4], sizeof c[4], "%+.2e", m->rigid_T[i] - m->rigid_tau);
            snprintf(c[5], sizeof c[5], "%.6f", m->rigid_L[i]);
            snprintf(c[6], sizeof c[6], "%+.2e", m->rigid_L[i] - 2 * sin(m->rigid_theta));
        } else {
            snprintf(c[1], sizeof c[1], "fell or diverged");
            for (int k = 2; k < 7; ++k) c[k][0] = '\0';
        }
        const char *row[7] = {c[0], c[1], c[2], c[3], c[4], c[5], c[6]};
        wb_doc_row(d, NULL, row);
    }
    wb_doc_table_end(d);
}

static cJSON *report_json(const paper_scenarios *s, const paper_measures *m, const paper_jobs *j,
                          const paper_claim *claims, int held)
{
    cJSON *js = cJSON_CreateObject();
    cJSON_AddNumberToObject(js, "claims_held", held);
    cJSON_AddNumberToObject(js, "claims_total", PAPER_NCLAIMS);
    cJSON *cl = cJSON_AddArrayToObject(js, "claims");
    for (int i = 0; i < PAPER_NCLAIMS; ++i) {
        cJSON *o = cJSON_CreateObject();
        cJSON_AddStringToObject(o, "claim", claims[i].text);
        cJSON_AddStringToObject(o, "verdict", paper_verdict(claims[i].holds));
        cJSON_AddStringToObject(o, "measured", claims[i].measured);
        cJSON_AddItemToArray(cl, o);
    }
    cJSON *gj = cJSON_AddObjectToObject(js, "rigid_limit");
    cJSON_AddNumberToObject(gj, "gamma", s->garcia.gamma);
    cJSON_AddNumberToObject(gj, "rigid_stance_angle_rad", m->rigid_theta);
    cJSON_AddNumberToObject(gj, "rigid_step_time", m->rigid_tau);
    cJSON *rows = cJSON_AddArrayToObject(gj, "compliant");
    for (int i = 0; i < PAPER_NRIGID; ++i) {
        if (m->rigid_ok[i] <= 0) continue;
        cJSON *row = cJSON_CreateObject();
        cJSON_AddNumberToObject(row, "k", paper_rigid_k[i]);
        cJSON_AddNumberToObject(row, "c", 1e4 * paper_rigid_k[i]);
        cJSON_AddNumberToObject(row, "stance_angle_rad", m->rigid_th[i]);
        cJSON_AddNumberToObject(row, "step_time", m->rigid_T[i]);
        cJSON_AddNumberToObject(row, "step_length", m->rigid_L[i]);
        cJSON_AddItemToArray(rows, row);
    }
    if (isfinite(j->garcia)) cJSON_AddNumberToObject(gj, "period_doubling_gamma", j->garcia);
    else cJSON_AddNullToObject(gj, "period_doubling_gamma");
    return js;
}

int paper_report(const wb_paper_plan *p, const paper_scenarios *s, const paper_measures *m, const paper_jobs *j,
                 const paper_claim claims[PAPER_NCLAIMS], wb_error *err)
{
    int held = 0, unmeasured = 0;
    for (int i = 0; i < PAPER_NCLAIMS; ++i) {
        held += claims[i].holds > 0;
        unmeasured += claims[i].holds < 0;
    }
    wb_doc d;
    wb_doc_begin(&d, "walkbench: the paper's claims",
                 "tr.holds td:nth-child(2){color:#060}tr.not td:nth-child(2){color:#a00}");
    wb_doc_heading(&d, 1, "The paper's claims, measured");
    wb_doc_para(&d,
                "Qi, Wang & Li, *The elastic contact influences on passive walking gaits* (Robotica 2010), "
                "docs/model.md §9, on the reference core (the paper's equations, CVODE), from the scenarios "
                "`table1.ini` and `table2.ini` (`walkbench scenarios`). Periodic gaits are exact fixed points of the step-to-step "
                "map (`walkbench fixedpoint`), with their Floquet multipliers; slope diagrams are continuation "
                "sweeps (`walkbench sweep --continue`, steps 45-60 recorded). Nothing in the model was adjusted "
                "to agree. **%d of %d claims hold**, %d could not be measured by these methods (see each).",
                held, PAPER_NCLAIMS, unmeasured);
    if (p->quick)
        wb_doc_para(&d, "**A reduced run** (`WALKBENCH_PAPER_QUICK`), a smoke test: of the pooled studies only the "
                    "first stiffness's slope diagram and the reference's headline runs were run; the claims "
                    "that need the others are not measured here.");
    static const char *const head[] = {"claim", "verdict", "measured"};
    wb_doc_table(&d, 3, head);
    for (int i = 0; i < PAPER_NCLAIMS; ++i) {
        char verdict[32];
        snprintf(verdict, sizeof verdict, "**%s**", paper_verdict(claims[i].holds));
        const char *row[3] = {claims[i].text, verdict, claims[i].measured};
        wb_doc_row(&d, claims[i].holds > 0 ? "holds" : "not", row);
    }
    wb_doc_table_end(&d);

    wb_doc_heading(&d, 2, "The headline claims on each forced engine (20 s runs at each engine's documented dt)");
    engines_table(&d, j);

    if (p->nstability) wb_stability_section(&d, 2, p->stability, p->nstability, "from --stability");

    wb_doc_heading(&d, 2, "Beyond the paper: the rigid-impact limit");
    wb_doc_para(&d,
                "`garcia.ini` is the simplest walker of Garcia, Chatterjee, Ruina & Coleman (1998) -- hip mass "
                "dominant (m/M = 1e-4), point feet, each leg's mass at its foot, g = l = 1 -- with the paper's "
                "contact made stiff at c/k = 1e4 s/m (restitution ~0) and friction 2/1.5, at gamma = %g. "
                "Garcia et al.'s rigid, plastic-impact walker has at gamma = 0.009 the stance angle 0.20031 rad "
                "and the step time 3.882; their equations integrated here (studies/rigid.c) give %.7f rad, "
                "%.6f and the step length 2 sin theta = %.6f, and the errors below are against those.",
                s->garcia.gamma, m->rigid_theta, m->rigid_tau, 2 * sin(m->rigid_theta));
    rigid_table(&d, m);
    wb_doc_para(&d,
                "Continuing the period-one fixed point up the slope, it doubles at gamma = %.5f (Garcia et al.: "
                "near 0.015).",
                j->garcia);

    wb_doc_heading(&d, 2, "Figures");
    static const char *const figs[][2] = {
        {"fig08_09_stiffness", "Figs. 8-9: step length, period and speed against the contact stiffness"},
        {"fig10_11_damping", "Figs. 10-11: the hip's speed against the contact damping (the heel bounces in this range)"},
        {"fig12_slip", "Fig. 12: the gait with slipping (mus/mud = 0.3/0.2): leg angles, and at a heel strike the striking foot's normal force and tangential speed"},
        {"fig13_stiffness", "Fig. 13: slope diagrams for four k"},
        {"fig14_damping", "Fig. 14: slope diagrams for three c"},
        {"fig15_friction", "Fig. 15: slope diagrams for three friction pairs"}};
    for (size_t i = 0; i < sizeof figs / sizeof figs[0]; ++i) wb_doc_figure(&d, p->out, figs[i][0], figs[i][1]);
    int rc = wb_doc_write(&d, p->out, "paper", err);

    cJSON *js = report_json(s, m, j, claims, held);
    char path[4200];
    snprintf(path, sizeof path, "%s/paper.json", p->out);
    if (rc == WB_OK) rc = wb_write_json(path, js, err);
    cJSON_Delete(js);
    return rc;
}
