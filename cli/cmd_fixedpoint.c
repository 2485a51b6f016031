/* walkbench fixedpoint — periodic gaits as fixed points of the step-to-step
 * map, their Floquet multipliers and their continuation. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "fixedpoint.h"
#include "options.h"
#include "sweep.h"
#include "walkbench/scenario.h"

static cJSON *fp_json(const wb_fixedpoint *fp, int n)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "period", n);
    cJSON_AddBoolToObject(o, "converged", fp->converged);
    if (!fp->converged) cJSON_AddStringToObject(o, "why", fp->why);
    cJSON_AddNumberToObject(o, "iterations", fp->iterations);
    cJSON_AddNumberToObject(o, "residual", fp->residual);
    if (fp->converged) {
        cJSON_AddNumberToObject(o, "step_length_m", fp->step_length);
        cJSON_AddNumberToObject(o, "step_period_s", fp->step_period);
        cJSON *m = cJSON_AddArrayToObject(o, "multipliers");
        for (int i = 0; i < WB_FP_DIM; ++i) {
            const double v[2] = {fp->mult_re[i], fp->mult_im[i]};
            cJSON_AddItemToArray(m, cJSON_CreateDoubleArray(v, 2));
        }
        cJSON_AddNumberToObject(o, "largest_multiplier_modulus", fp->max_mult);
        cJSON_AddBoolToObject(o, "stable", fp->stable);
        cJSON *st = cJSON_AddArrayToObject(o, "section_state");
        for (int i = 0; i < WB_FP_DIM; ++i) cJSON_AddItemToArray(st, cJSON_CreateNumber(fp->s[i]));
    } else {
        cJSON_AddNullToObject(o, "step_length_m");
        cJSON_AddNullToObject(o, "step_period_s");
        cJSON_AddNullToObject(o, "multipliers");
        cJSON_AddBoolToObject(o, "stable", 0);
    }
    return o;
}

/* The number of real multipliers beyond -1 and beyond +1. */
static void crossings(const wb_fixedpoint *fp, int *below_m1, int *above_p1)
{
    *below_m1 = *above_p1 = 0;
    for (int i = 0; i < WB_FP_DIM; ++i) {
        if (fabs(fp->mult_im[i]) > 1e-9) continue;
        if (fp->mult_re[i] < -1.0) (*below_m1)++;
        if (fp->mult_re[i] > 1.0) (*above_p1)++;
    }
}

static int solve_at(const wb_desc *base, const char *key, double v, const wb_engine_ops *e, int n,
                    const double *guess, wb_fixedpoint *fp, wb_error *err)
{
    wb_desc d = *base;
    char set[128];
    snprintf(set, sizeof set, "%s=%.17g", key, v);
    if (wb_scenario_override(&d, set, err) != WB_OK) return WB_ERR_INPUT;
    return wb_fp_solve(&d, e, n, guess, fp, err);
}

static int run(const cli_command *c, cli_args *a)
{
    if (a->npositional != 1) {
        fprintf(stderr, "walkbench fixedpoint: expected one SCENARIO (see 'walkbench fixedpoint --help')\n");
        return EXIT_INPUT;
    }
    if (a->nvary > 1) {
        fprintf(stderr, "walkbench fixedpoint: one --vary (a continuation follows one key)\n");
        return EXIT_INPUT;
    }
    const int n = a->period > 0 ? (int)a->period : 1, json = a->json, have_vary = a->nvary == 1;
    wb_vary vary;
    wb_error err = {{0}};
    if (have_vary && wb_vary_parse(a->vary[0], &vary, &err) != WB_OK) {
        fprintf(stderr, "walkbench fixedpoint: %s\n", err.msg);
        return EXIT_INPUT;
    }
    const wb_engine_ops *e = cli_engine(c, a);
    if (!e) return EXIT_INPUT;
    wb_desc d;
    int lrc = cli_load(c, a, a->positional[0], &d);
    if (!lrc) lrc = cli_apply_dt(c, a, e, &d);
    if (lrc) return lrc;
    if (!have_vary) {
        wb_fixedpoint fp;
        const int rc = wb_fp_solve(&d, e, n, NULL, &fp, &err);
        if (rc != WB_OK) {
            fprintf(stderr, "walkbench fixedpoint: %s\n", err.msg);
            return cli_exit(rc);
        }
        if (json) {
            cJSON *j = fp_json(&fp, n);
            char *text = cJSON_Print(j);
            puts(text);
            free(text);
            cJSON_Delete(j);
        } else if (!fp.converged) {
            printf("no period-%d fixed point: %s\n", n, fp.why);
        } else {
            printf("period-%d fixed point after %d Newton iterations, residual %.2e\n", n, fp.iterations, fp.residual);
            printf("  step length %.9f m, step period %.9f s\n", fp.step_length, fp.step_period);
            printf("  Floquet multipliers:");
            for (int i = 0; i < WB_FP_DIM; ++i) printf(" %.5f%+.5fi", fp.mult_re[i], fp.mult_im[i]);
            printf("\n  %s (largest |multiplier| %.5f)\n", fp.stable ? "stable" : "unstable", fp.max_mult);
        }
        return 0;
    }
    /* continuation along the key */
    cJSON *out = cJSON_CreateObject(), *pts = cJSON_AddArrayToObject(out, "points"),
          *evs = cJSON_AddArrayToObject(out, "events");
    cJSON_AddStringToObject(out, "key", vary.key);
    wb_fixedpoint prev, cur;
    int have_prev = 0;
    double vprev = 0;
    for (int i = 0; i < vary.n; ++i) {
        const double v = vary.from + i * vary.step;
        const int rc = solve_at(&d, vary.key, v, e, n, have_prev ? prev.s : NULL, &cur, &err);
        if (rc != WB_OK) {
            fprintf(stderr, "walkbench fixedpoint: --vary %s at %g: %s\n", vary.key, v, err.msg);
            cJSON_Delete(out);
            return cli_exit(rc);
        }
        cJSON *pj = fp_json(&cur, n);
        cJSON_AddNumberToObject(pj, vary.key, v);
        cJSON_AddItemToArray(pts, pj);
        if (!json)
            printf("%s = %-10.6g %s  L %.6f m  T %.6f s  |mult| %.5f  %s\n", vary.key, v,
                   cur.converged ? "converged" : "no fixed point", cur.converged ? cur.step_length : NAN,
                   cur.converged ? cur.step_period : NAN, cur.converged ? cur.max_mult : NAN,
                   cur.converged ? (cur.stable ? "stable" : "unstable") : cur.why);
        if (!cur.converged) {
            have_prev = 0;
            continue;
        }
        if (have_prev) {
            int a_m1, a_p1, b_m1, b_p1;
            crossings(&prev, &a_m1, &a_p1);
            crossings(&cur, &b_m1, &b_p1);
            for (int kind = 0; kind < 2; ++kind) {
                if ((kind == 0 && a_m1 == b_m1) || (kind == 1 && a_p1 == b_p1)) continue;
                /* bisection between vprev and v for the change of that count */
                double lo = vprev, hi = v;
                wb_fixedpoint flo = prev, mid;
                for (int it = 0; it < 12; ++it) {
                    const double m = 0.5 * (lo + hi);
                    if (solve_at(&d, vary.key, m, e, n, flo.s, &mid, &err) != WB_OK || !mid.converged) break;
                    int m_m1, m_p1;
                    crossings(&mid, &m_m1, &m_p1);
                    const int same = kind == 0 ? m_m1 == a_m1 : m_p1 == a_p1;
                    if (same) {
                        lo = m;
                        flo = mid;
                    } else {
                        hi = m;
                    }
                }
                const char *what = kind == 0 ? "period_doubling" : "fold";
                cJSON *ev = cJSON_CreateObject();
                cJSON_AddStringToObject(ev, "kind", what);
                cJSON_AddNumberToObject(ev, vary.key, 0.5 * (lo + hi));
                cJSON_AddNumberToObject(ev, "bracket", hi - lo);
                cJSON_AddItemToArray(evs, ev);
                if (!json)
                    printf("  %s at %s = %.6g (bracket %.2g)\n", kind == 0 ? "period doubling" : "fold", vary.key,
                           0.5 * (lo + hi), hi - lo);
            }
        }
        prev = cur;
        vprev = v;
        have_prev = 1;
    }
    if (json) {
        char *text = cJSON_Print(out);
        puts(text);
        free(text);
    }
    cJSON_Delete(out);
    return 0;
}


const cli_command cli_cmd_fixedpoint = {
    .name = "fixedpoint",
    .synopsis = "SCENARIO",
    .about = "Finds the period-N gait (--period, default 1) as a fixed point of the step-to-step map by\n"
             "Newton's method, from the scenario walked 40 steps: the map takes the state 0.05 s after a\n"
             "heel strike, without x0, to the same point of the next step, the legs relabelled after each\n"
             "step for the symmetric walker.  The Jacobian is by central differences; the Floquet\n"
             "multipliers are its eigenvalues (LAPACK); one of them is 0 on this section (the flow's own\n"
             "direction).  The gait is stable when every multiplier is inside the unit circle.\n"
             "  --vary S.K=FROM:TO:STEP continues the fixed point along the key, each value from the last\n"
             "  one's fixed point, and reports every period doubling (a multiplier through -1) and fold\n"
             "  (through +1), its parameter value located by bisection.\n"
             "  --json prints a JSON object: step_length_m, step_period_s, multipliers ([re, im] each),\n"
             "  stable, residual, iterations (an array of them, and the events, with --vary).\n"
             "Exit status 2 for bad input, 1 when a solver fails.\n",
    .options = O_ENGINE | O_SET | O_PARAM | O_DT | O_PERIOD | O_VARY | O_JSON,
    .run = run,
};
