/* walkbench — mujoco-native-fixed's contact as MJCF for a user's own
 * model, and each snippet read back from its text alone (the ops'
 * snippets and snippet_read hooks).
 *
 * The foot geoms' MJCF (priority, condim, friction, solref, solimp) and
 * the <option> line, the solref in direct form (-kp A, -kd A) and in
 * MuJoCo's standard form (timeconst, dampratio).  A, the contact row's
 * normalisation [1/kg], and every other number are what the engine itself
 * set, as its native_constants hook reports them (mujoco_engine.h's
 * names).  MuJoCo 2.2.2's mj_makeImpedance (engine_core_constraint.c)
 * makes a row's K = -solref[0] / dmax^2, B = -solref[1] / dmax (direct) or
 * K = 1 / (dmax^2 tc^2 dr^2), B = 2 / (dmax tc) (standard): so
 * tc = -2 / solref[1] and dr = 1 / (tc sqrt(-solref[0])).  Its getsolparam
 * clamps a standard timeconst to >= 2 timestep unless <flag
 * refsafe="disable"/>.  A solref is direct when both its numbers are
 * negative, standard when both are positive (MuJoCo's own rule; the
 * engine refuses a mixed pair).
 *
 * Numbers are printed in the shortest text that reads back as the same
 * double (the fitted values have 7 digits).
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "mujoco_internal.h"
#include "walkbench/fields.h"

enum { MAX_CONSTS = 64 };

/* The constant called name among c[0..n), or NaN. */
static double constant(const wb_native_const *c, int n, const char *name)
{
    for (int i = 0; i < n; ++i)
        if (!strcmp(c[i].name, name)) return c[i].value;
    return NAN;
}

/* Foot i's (0, 1) constant "footN.KEY". */
static double foot_constant(const wb_native_const *c, int n, int i, const char *key)
{
    char name[64];
    snprintf(name, sizeof name, "foot%d.%s", i + 1, key);
    return constant(c, n, name);
}

/* MuJoCo's standard solref (timeconst [s], dampratio) of the direct one
 * (s0, s1) = (-stiffness [1/s^2], -damping [1/s]): mj_makeImpedance's
 * K = 1 / (dmax^2 tc^2 dr^2) = -s0 / dmax^2 and B = 2 / (dmax tc) =
 * -s1 / dmax. */
static void standard_solref(double s0, double s1, double *tc, double *dr)
{
    *tc = -2.0 / s1;
    *dr = 1.0 / (*tc * sqrt(-s0));
}

/* The MJCF snippet of the engine's feet, the solref direct or standard,
 * from its constants c[0..n) for kp [N/m], kd [N s/m].  0, or -1 when a
 * constant is missing, the solref is not direct or the text does not fit. */
static int mjcf_snippet(wb_snippet *sn, int standard, const wb_native_const *c, int n, double kp, double kd)
{
    const char *(*num)(double) = wb_number_text;
    const double dt = constant(c, n, "opt.timestep"), cone = constant(c, n, "opt.cone");
    const double noslip = constant(c, n, "opt.noslip_iterations"), impratio = constant(c, n, "opt.impratio");
    double A[2], sr[2][2], tc[2], dr[2];
    for (int i = 0; i < 2; ++i) {
        A[i] = foot_constant(c, n, i, "normalisation");
        sr[i][0] = foot_constant(c, n, i, "solref[0]");
        sr[i][1] = foot_constant(c, n, i, "solref[1]");
        if (isnan(A[i]) || !(sr[i][0] < 0) || !(sr[i][1] < 0)) return -1;
        standard_solref(sr[i][0], sr[i][1], &tc[i], &dr[i]);
    }
    if (isnan(dt) || isnan(cone) || isnan(noslip) || isnan(impratio)) return -1;
    /* getsolparam: a standard timeconst below 2 timestep is raised to it */
    const int clamped = standard && fmin(tc[0], tc[1]) < 2 * dt;
    size_t at = 0;
#define OUT(...) at += (size_t)snprintf(sn->text + at, at < sizeof sn->text ? sizeof sn->text - at : 0, __VA_ARGS__)
    OUT("<!-- MuJoCo 2.2.2 MJCF, Euler at a fixed timestep: kp = %s N/m, kd = %s N s/m as each foot's solref, "
        "%s;\n     A = MuJoCo's normalisation of the foot's contact row [1/kg]: foot1 A = %s, foot2 A = %s -->\n",
        num(kp), num(kd),
        standard ? "standard (timeconst = 2 / (kd A) [s], dampratio = 1 / (timeconst sqrt(kp A)))"
                 : "direct (-kp A [1/s^2], -kd A [1/s])",
        num(A[0]), num(A[1]));
    OUT("<option timestep=\"%s\" cone=\"%s\" noslip_iterations=\"%.0f\" impratio=\"%s\"%s\n", num(dt),
        cone == 1 ? "elliptic" : "pyramidal", noslip, num(impratio),
        clamped ? ">\n  <flag refsafe=\"disable\"/> <!-- timeconst < 2 timestep: else MuJoCo raises it -->\n"
                  "</option>"
                : "/>");
    OUT("<!-- in each leg's <body>: its foot geom, with the walker's type, size and pos -->\n");
    for (int i = 0; i < 2; ++i) {
        OUT("<geom name=\"foot%d\" priority=\"%.0f\" condim=\"%.0f\" friction=\"%s 0 0\" solref=\"%s %s\"", i + 1,
            foot_constant(c, n, i, "priority"), foot_constant(c, n, i, "condim"),
            num(foot_constant(c, n, i, "friction[0]")), num(standard ? tc[i] : sr[i][0]),
            num(standard ? dr[i] : sr[i][1]));
        OUT(" solimp=\"%s %s %s %s %s\"/>\n", num(foot_constant(c, n, i, "solimp[0]")),
            num(foot_constant(c, n, i, "solimp[1]")), num(foot_constant(c, n, i, "solimp[2]")),
            num(foot_constant(c, n, i, "solimp[3]")), num(foot_constant(c, n, i, "solimp[4]")));
    }
#undef OUT
    if (at >= sizeof sn->text) return -1;
    if (standard)
        snprintf(sn->note, sizeof sn->note,
                 "The same K and B as the direct form (MuJoCo 2.2.2's mj_makeImpedance; dmax cancels). MuJoCo "
                 "raises a standard timeconst below 2 timestep to it (refsafe, on by default): here timeconst "
                 "= %s s %s 2 timestep = %s s, %s.",
                 num(fmin(tc[0], tc[1])), clamped ? "<" : ">=", num(2 * dt),
                 clamped ? "so the snippet disables refsafe (with it on, the contact is not this one)"
                         : "so the clamp does not act");
    else
        snprintf(sn->note, sizeof sn->note,
                 "priority 1 makes the foot's solref, solimp and friction the contact's (two direct solrefs "
                 "would combine by min); condim 3 (1 when mu = 0). A is MuJoCo's own (body_invweight0 of the "
                 "leg at qpos0; a pyramidal cone's edges share it): a model with other masses has another A, "
                 "and then kp A, kd A must be recomputed.");
    return 0;
}

int mja_snippets(const void *content, wb_snippet *out, int max)
{
    const mja_eng *E = content;
    wb_native_const c[MAX_CONSTS];
    const int nc = mja_native_constants(content, c, MAX_CONSTS);
    int n = 0;
    for (int standard = 0; standard < 2; ++standard) {
        wb_snippet *sn = wb_snippet_next(out, &n, max, "xml");
        if (!sn) break;
        snprintf(sn->title, sizeof sn->title, "MuJoCo: MJCF of the feet, solref in %s form",
                 standard ? "standard (timeconst, dampratio)" : "direct (-stiffness, -damping)");
        if (mjcf_snippet(sn, standard, c, nc, E->kp0, E->kd0) != 0) n--; /* not written: the slot is free again */
    }
    return n;
}

/* Each foot's solref with its A from the comment, to kp and kd (direct:
 * kp = -solref[0] / A, kd = -solref[1] / A; standard: kp = 1 / (tc^2 dr^2
 * A), kd = 2 / (tc A)); the two feet must give one kp and kd and have one
 * solimp.  Carries the timestep too. */
int mja_snippet_read(const wb_engine_ops *self, const wb_snippet *sn, wb_params *p, wb_error *err)
{
    double kp[2], kd[2], imp[2][5];
    for (int i = 0; i < 2; ++i) {
        char tag[32], atag[32];
        snprintf(tag, sizeof tag, "<geom name=\"foot%d\"", i + 1);
        snprintf(atag, sizeof atag, "foot%d A = ", i + 1);
        double A, sr[2];
        if (wb_text_number_after(sn->text, atag, &A) || wb_text_attr_numbers(sn->text, tag, "solref=\"", sr, 2) ||
            wb_text_attr_numbers(sn->text, tag, "solimp=\"", imp[i], 5))
            return wb_fail(err, WB_ERR_INPUT, "%s: foot%d's solref, solimp or A is missing", sn->title, i + 1);
        const int direct = sr[0] < 0 && sr[1] < 0, standard = sr[0] > 0 && sr[1] > 0;
        if (!(A > 0) || !(direct || standard))
            return wb_fail(err, WB_ERR_INPUT,
                           "%s: foot%d's solref \"%g %g\" with A = %g is neither a direct one (both < 0) nor a "
                           "standard one (both > 0) with A > 0",
                           sn->title, i + 1, sr[0], sr[1], A);
        kp[i] = standard ? 1.0 / (sr[0] * sr[0] * sr[1] * sr[1] * A) : -sr[0] / A;
        kd[i] = standard ? 2.0 / (sr[0] * A) : -sr[1] / A;
    }
    if (fabs(kp[1] - kp[0]) > 1e-12 * kp[0] || fabs(kd[1] - kd[0]) > 1e-12 * kd[0])
        return wb_fail(err, WB_ERR_INPUT, "%s: the feet's solrefs are two contacts (kp %g, %g; kd %g, %g)",
                       sn->title, kp[0], kp[1], kd[0], kd[1]);
    if (memcmp(imp[0], imp[1], sizeof imp[0]) != 0)
        return wb_fail(err, WB_ERR_INPUT, "%s: the feet's solimps differ", sn->title);
    double dt;
    if (wb_text_number_after(sn->text, "<option timestep=\"", &dt))
        return wb_fail(err, WB_ERR_INPUT, "%s: the <option>'s timestep is missing", sn->title);
    /* what it carries, by the parameters' names in self's table */
    static const char *const names[8] = {"dt", "kp", "kd", "dmin", "dmax", "width", "midpoint", "power"};
    const double v[8] = {dt, kp[0], kd[0], imp[0][0], imp[0][1], imp[0][2], imp[0][3], imp[0][4]};
    for (int k = 0; k < 8; ++k) wb_param_put(self, p, names[k], v[k]);
    return WB_OK;
}
