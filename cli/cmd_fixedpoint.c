/* walkbench fixedpoint — periodic gaits as fixed points of the step-to-step
 * map, their Floquet multipliers and their continuation. */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_common.h"
#include "commands.h"
#include "continuation.h"
#include "fixedpoint.h"
#include "sweep.h"
#include "walkbench/scenario.h"

static cJSON *fp_json(const wb_fixedpoint *fp, int n)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddNumberToObject(o, "period", fp->period);
    cJSON_AddNumberToObject(o, "requested_period", n);
    cJSON_AddBoolToObject(o, "converged", fp->converged);
    if (!fp->converged) cJSON_AddStringToObject(o, "why", fp->why);
    cJSON_AddNumberToObject(o, "iterations", fp->iterations);
    cJSON_AddNumberToObject(o, "residual", fp->residual);
    cJSON_AddStringToObject(o, "jacobian", wb_fp_method_name(fp->method));
    cJSON_AddNumberToObject(o, "jacobian_maps", fp->maps);
    cJSON_AddNumberToObject(o, "jacobian_step", fp->step);
    cJSON_AddNumberToObject(o, "tolerance", fp->tol);
    if (fp->method == WB_FP_LSQ) {
        cJSON_AddNumberToObject(o, "map_noise", fp->noise);
        cJSON_AddNumberToObject(o, "map_noise_length_m", fp->noise_length);
    } else {
        cJSON_AddNullToObject(o, "map_noise");
        cJSON_AddNullToObject(o, "map_noise_length_m");
    }
    if (fp->converged) {
        cJSON_AddNumberToObject(o, "step_length_m", fp->step_length);
        cJSON_AddNumberToObject(o, "step_period_s", fp->step_period);
        cJSON *m = cJSON_AddArrayToObject(o, "multipliers");
        cJSON *mu = cJSON_AddArrayToObject(o, "multiplier_uncertainties");
        for (int i = 0; i < fp->nmult; ++i) {
            const double v[2] = {fp->mult_re[i], fp->mult_im[i]}, u[3] = {fp->mult_u_re[i], fp->mult_u_im[i], fp->mult_u[i]};
            cJSON_AddItemToArray(m, cJSON_CreateDoubleArray(v, 2));
            cJSON_AddItemToArray(mu, cJSON_CreateDoubleArray(u, 3));
        }
        cJSON_AddNumberToObject(o, "largest_multiplier_modulus", fp->max_mult);
        cJSON_AddNumberToObject(o, "largest_multiplier_modulus_uncertainty", fp->max_mult_u);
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

/* The walk back from the four pushes, as JSON, and printed unless json. */
static cJSON *push_json(const wb_push_response *r, int json)
{
    cJSON *a = cJSON_CreateArray();
    if (!json) printf("  the walk back from a push (Prony over the step lengths and the section's coordinates):\n");
    for (int p = 0; p < WB_NPUSH; ++p) {
        const wb_push_response *o = &r[p];
        cJSON *j = cJSON_CreateObject();
        cJSON_AddStringToObject(j, "push", wb_push_name(o->kind));
        cJSON_AddNumberToObject(j, "size", o->size);
        cJSON_AddStringToObject(j, "unit", o->kind == WB_PUSH_HIP_VELOCITY ? "m/s" : "rad");
        cJSON_AddBoolToObject(j, "fell", o->fell);
        cJSON_AddBoolToObject(j, "fitted", o->fitted);
        cJSON_AddNumberToObject(j, "steps_above_floor", o->steps);
        cJSON_AddNumberToObject(j, "rows_fitted", o->rows);
        cJSON_AddNumberToObject(j, "noise_floor_m", o->floor);
        if (o->fitted) {
            const double m[2] = {o->re, o->im};
            cJSON_AddItemToObject(j, "multiplier", cJSON_CreateDoubleArray(m, 2));
            cJSON_AddNumberToObject(j, "decay_per_step", o->modulus);
            cJSON_AddNumberToObject(j, "decay_per_step_uncertainty", o->u_modulus);
            cJSON_AddNumberToObject(j, "rotation_per_step_rad", o->rotation);
            cJSON_AddNumberToObject(j, "rotation_per_step_uncertainty", o->u_rotation);
        } else {
            cJSON_AddNullToObject(j, "multiplier");
            cJSON_AddNullToObject(j, "decay_per_step");
        }
        cJSON_AddItemToObject(j, "step_length_deviation_m", cJSON_CreateDoubleArray(o->dev, WB_PUSH_STEPS));
        cJSON_AddItemToArray(a, j);
        if (json) continue;
        printf("    %-12s %5.3g %-4s ", wb_push_name(o->kind), o->size, o->kind == WB_PUSH_HIP_VELOCITY ? "m/s" : "rad");
        if (o->fell) printf("the walker fell\n");
        else if (!o->fitted) printf("no fit: %d rows above the noise floors\n", o->rows);
        else
            printf("decay %.4f +- %.2g per step, rotation %.4f +- %.2g rad (%d rows)\n", o->modulus, o->u_modulus,
                   o->rotation, o->u_rotation, o->rows);
    }
    return a;
}

/* The continuation's points and events, printed as they come (text) or
 * collected (JSON). */
typedef struct fp_cont_out {
    const char *key;
    int n, json;
    cJSON *pts, *evs;
} fp_cont_out;

static void fp_cont_point(void *user, double v, const wb_fixedpoint *fp)
{
    fp_cont_out *o = user;
    cJSON *pj = fp_json(fp, o->n);
    cJSON_AddNumberToObject(pj, o->key, v);
    cJSON_AddItemToArray(o->pts, pj);
    if (o->json) return;
    char per[32] = "";
    if (fp->converged && fp->period != o->n) snprintf(per, sizeof per, "  (period %d)", fp->period);
    printf("%s = %-10.6g %s  L %.6f m  T %.6f s  |mult| %.5f  %s%s\n", o->key, v,
           fp->converged ? "converged" : "no fixed point", fp->converged ? fp->step_length : NAN,
           fp->converged ? fp->step_period : NAN, fp->converged ? fp->max_mult : NAN,
           fp->converged ? (fp->stable ? "stable" : "unstable") : fp->why, per);
}

static void fp_cont_event(void *user, const wb_bifurcation *b)
{
    fp_cont_out *o = user;
    cJSON *ev = cJSON_CreateObject();
    cJSON_AddStringToObject(ev, "kind", wb_bif_name(b->kind));
    cJSON_AddNumberToObject(ev, o->key, b->value);
    cJSON_AddNumberToObject(ev, "bracket", b->hi - b->lo);
    cJSON_AddNumberToObject(ev, "bisections", b->bisections);
    cJSON_AddBoolToObject(ev, "precision_limited", b->limited);
    for (int k = 0; k < 2; ++k) {
        const double m[2] = {b->re[k], b->im[k]};
        cJSON_AddItemToObject(ev, k ? "multiplier_after" : "multiplier_before", cJSON_CreateDoubleArray(m, 2));
    }
    static const char *const jump[] = {NULL, "multiplier", "orbit"};
    if (b->jump == WB_JUMP_NONE) cJSON_AddNullToObject(ev, "jump");
    else cJSON_AddStringToObject(ev, "jump", jump[b->jump]);
    cJSON_AddItemToArray(o->evs, ev);
    if (o->json) return;
    static const char *const what[] = {"period doubling", "fold", "Neimark-Sacker bifurcation"};
    static const char *const how[] = {"", ": it jumps across the circle (the map is not smooth there)",
                                      ": not a bifurcation, Newton reached another orbit there"};
    printf("  %s at %s = %.6g (bracket %.2g%s), multiplier %.5f%+.5fi -> %.5f%+.5fi%s\n", what[b->kind], o->key,
           b->value, b->hi - b->lo, b->limited ? ", the map's precision" : "", b->re[0], b->im[0], b->re[1], b->im[1],
           how[b->jump]);
}

static void print_fp(const wb_fixedpoint *fp, int n)
{
    if (!fp->converged) {
        printf("no period-%d fixed point: %s\n", n, fp->why);
        return;
    }
    printf("period-%d fixed point after %d Newton iterations, residual %.2e\n", fp->period, fp->iterations,
           fp->residual);
    if (fp->period != n) printf("  (solved as a period-%d orbit: its least period is %d)\n", n, fp->period);
    printf("  step length %.9f m, step period %.9f s\n", fp->step_length, fp->step_period);
    printf("  Jacobian: %s, step %.2g, %d maps; Newton's tolerance %.2g", wb_fp_method_name(fp->method), fp->step,
           fp->maps, fp->tol);
    if (fp->method == WB_FP_LSQ) printf(" (5 x the map's roughness %.2g)", fp->noise);
    printf("\n  Floquet multipliers (+- standard uncertainty of the modulus):\n");
    for (int i = 0; i < fp->nmult; ++i)
        printf("    %.6f%+.6fi  |%.6f| +- %.2g\n", fp->mult_re[i], fp->mult_im[i],
               hypot(fp->mult_re[i], fp->mult_im[i]), fp->mult_u[i]);
    printf("  %s (largest |multiplier| %.5f +- %.2g)\n", fp->stable ? "stable" : "unstable", fp->max_mult,
           fp->max_mult_u);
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
    if (a->nvary && a->push) {
        fprintf(stderr, "walkbench fixedpoint: --push pushes one fixed point, not a continuation's (--vary)\n");
        return EXIT_INPUT;
    }
    const int n = a->period > 0 ? (int)a->period : 1, json = a->json, have_vary = a->nvary == 1;
    wb_vary vary;
    wb_error err = {{0}};
    if (have_vary && wb_vary_parse(a->vary[0], &vary, &err) != WB_OK) {
        fprintf(stderr, "walkbench fixedpoint: --vary %s\n", err.msg);
        return EXIT_INPUT;
    }
    wb_fp_method method = WB_FP_AUTO;
    if (a->jacobian) {
        if (!strcmp(a->jacobian, "central")) method = WB_FP_CENTRAL;
        else if (!strcmp(a->jacobian, "least_squares")) method = WB_FP_LSQ;
        else if (!strcmp(a->jacobian, "sensitivities")) method = WB_FP_SENS;
        else {
            fprintf(stderr, "walkbench fixedpoint: --jacobian %s: expected central, least_squares or sensitivities\n",
                    a->jacobian);
            return EXIT_INPUT;
        }
    }
    const wb_engine_ops *e = cli_engine(c, a);
    if (!e) return EXIT_INPUT;
    wb_desc d;
    int lrc = cli_load(c, a, a->positional[0], &d);
    if (!lrc) lrc = cli_apply_dt(c, a, e, &d);
    if (lrc) return lrc;
    if (!have_vary) {
        wb_fixedpoint fp;
        const int rc = wb_fp_solve_with(&d, e, n, NULL, method, &fp, &err);
        if (rc != WB_OK) { /* bad input (2), or the engine failed (1) */
            fprintf(stderr, "walkbench fixedpoint: %s\n", err.msg);
            return cli_exit(rc);
        }
        cJSON *resp = NULL;
        if (fp.converged && a->push) {
            wb_push_response pr[WB_NPUSH];
            const int prc = wb_fp_push(&d, e, &fp, pr, &err);
            if (prc != WB_OK) {
                fprintf(stderr, "walkbench fixedpoint: %s\n", err.msg);
                return cli_exit(prc);
            }
            if (!json) print_fp(&fp, n);
            resp = push_json(pr, json);
            if (!json) {
                cJSON_Delete(resp);
                return 0;
            }
        }
        if (json) {
            cJSON *j = fp_json(&fp, n);
            if (resp) cJSON_AddItemToObject(j, "push_response", resp);
            cli_print_json(j);
            cJSON_Delete(j);
        } else {
            print_fp(&fp, n);
        }
        return fp.converged ? 0 : EXIT_FAIL; /* no fixed point found: the solver failed */
    }
    /* continuation along the key (studies/continuation.h) */
    cJSON *out = cJSON_CreateObject();
    cJSON_AddStringToObject(out, "key", vary.key);
    fp_cont_out co = {vary.key, n, json, cJSON_AddArrayToObject(out, "points"), cJSON_AddArrayToObject(out, "events")};
    const wb_cont_plan cp = {.base = &d, .engine = e, .period = n, .vary = vary, .method = method,
                             .on_point = fp_cont_point, .on_event = fp_cont_event, .user = &co};
    wb_cont_result cr;
    const int rc = wb_continue(&cp, &cr, &err);
    if (rc != WB_OK) {
        fprintf(stderr, "walkbench fixedpoint: --vary %s\n", err.msg);
        cJSON_Delete(out);
        return cli_exit(rc);
    }
    if (json) cli_print_json(out);
    cJSON_Delete(out);
    return 0;
}


const cli_command cli_cmd_fixedpoint = {
    .name = "fixedpoint",
    .synopsis = "SCENARIO",
    .about = "Finds the period-N gait (--period, default 1) as a fixed point of the step-to-step map by\n"
             "Newton's method, from the scenario walked 40 steps: the map takes the state 0.05 s after a\n"
             "heel strike, without x0, to the same point of the next step, the legs relabelled after each\n"
             "step for the symmetric walker.  The Jacobian (--jacobian) is the reference's forward\n"
             "sensitivities (CVODES; Newton's tolerance 100 x the map's rtol), and by least squares over\n"
             "random pairs for an engine, whose fixed step makes the map rough; Newton's tolerance is then\n"
             "set from the roughness measured.  The Floquet multipliers are the\n"
             "Jacobian's eigenvalues (LAPACK), each with its standard uncertainty; one of them is 0 on this\n"
             "section (the flow's own direction).  The gait is stable when every multiplier is inside the\n"
             "unit circle.\n"
             "  --vary S.K=FROM:TO:STEP continues the fixed point along the key, each value from the last\n"
             "  one's fixed point, and reports every period doubling (a multiplier through -1) and fold\n"
             "  (through +1), its parameter value located by bisection.\n"
             "  --json prints a JSON object: step_length_m, step_period_s, multipliers ([re, im] each),\n"
             "  multiplier_uncertainties ([re, im, modulus] each), stable, residual, iterations, jacobian,\n"
             "  tolerance, map_noise (an array of them, and the events, with --vary).\n"
             "Exit status 2 for bad input, 1 when a solver fails.\n",
    .options = O_ENGINE | O_SET | O_PARAM | O_SETTINGS | O_DT | O_PERIOD | O_VARY | O_JSON | O_JACOBIAN | O_PUSH,
    .run = run,
};
