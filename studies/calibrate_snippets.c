/* walkbench — the fitted contact settings as snippets for a user's own
 * setup, and each read back from its text (calibrate.h).
 *
 * Every mode gets the walkbench scenario section; the others follow the
 * engine's library (its wb_engine_ops' `library`), for a fit of kp [N/m]
 * and kd [N s/m]:
 *   ODE     the dSurfaceParameters of each contact joint (soft_erp,
 *           soft_cfm at the step, as ode-native-fixed makes them:
 *           ERP = h kp / (h kp + kd), CFM = 1 / (h kp + kd)), and Gazebo
 *           classic's SDF <surface><contact><ode> with kp/kd -- what its
 *           ODEPhysics::Collide reads, combining the two surfaces' kp in
 *           series and adding their kd, at <max_step_size> -- and with
 *           soft_erp/soft_cfm;
 *   Bullet  setContactStiffnessAndDamping on the foot's collision object
 *           (the ground's effectively rigid and undamped, as the adapter
 *           sets it);
 *   MuJoCo  the foot geoms' MJCF (priority, condim, friction, solref,
 *           solimp) and the <option> line, the solref in direct form
 *           (-kp A, -kd A) and in MuJoCo's standard form (timeconst,
 *           dampratio).  A, the contact row's normalisation [1/kg], and
 *           every other number are what the engine itself set (its
 *           native_constants hook, engine.h): nothing here knows MuJoCo's
 *           model beyond its MJCF names.  MuJoCo 2.2.2's mj_makeImpedance
 *           (engine_core_constraint.c) makes a row's K = -solref[0] / dmax^2,
 *           B = -solref[1] / dmax (direct) or K = 1 / (dmax^2 tc^2 dr^2),
 *           B = 2 / (dmax tc) (standard): so tc = -2 / solref[1] and
 *           dr = 1 / (tc sqrt(-solref[0])).  Its getsolparam clamps a
 *           standard timeconst to >= 2 timestep unless <flag
 *           refsafe="disable"/>.
 * Numbers are printed in the shortest text that reads back as the same
 * double (the fitted values have 7 digits).
 */
#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "calibrate.h"
#include "walkbench/fields.h"
#include "walkbench/report.h"
#include "walkbench/scenario.h"

enum {
    SNIP_WALKBENCH,
    SNIP_JSON,
    SNIP_ODE_SURFACE,
    SNIP_GAZEBO_KPKD,
    SNIP_GAZEBO_ERPCFM,
    SNIP_BULLET,
    SNIP_MJCF_DIRECT,
    SNIP_MJCF_STANDARD
};

cJSON *wb_calib_settings_json(const wb_calib_space *s, double dt, const double values[])
{
    cJSON *all = cJSON_CreateObject(), *e = cJSON_AddObjectToObject(all, s->engine->name);
    if (dt > 0) cJSON_AddNumberToObject(e, "dt", dt);
    for (int k = 0; k < s->n; ++k) cJSON_AddNumberToObject(e, s->engine->params[s->index[k]].name, values[k]);
    return all;
}

/* The index of parameter name among s's fitted ones, or -1. */
static int fitted_index(const wb_calib_space *s, const char *name)
{
    for (int k = 0; k < s->n; ++k)
        if (!strcmp(s->engine->params[s->index[k]].name, name)) return k;
    return -1;
}

/* ODE's contact knobs besides kp and kd that its snippets carry: 0 the
 * surface layer, 1 the correcting-velocity cap; -1 another name. */
static const char *const ODE_KNOBS[2] = {"min_depth", "max_vel"};
static int ode_knob_slot(const char *name)
{
    for (int j = 0; j < 2; ++j)
        if (!strcmp(name, ODE_KNOBS[j])) return j;
    return -1;
}

/* ODE's knobs by slot (ode_knob_slot) as fitted, else as the description
 * sets them (their defaults). */
static void ode_knobs(const wb_calib_space *s, const wb_desc *d, const double values[], double knob[2])
{
    wb_params prm;
    wb_error perr = {{0}};
    const int resolved = wb_params_resolve(s->engine, d, &prm, &perr) == WB_OK;
    for (int j = 0; j < 2; ++j) {
        const int k = fitted_index(s, ODE_KNOBS[j]), i = wb_param_index(s->engine, ODE_KNOBS[j]);
        knob[j] = k >= 0 ? values[k] : i < 0 ? 0.0 : resolved ? prm.v[i] : s->engine->params[i].def;
    }
}

/* v in the shortest text that reads back exactly: one of 8 static
 * buffers in turn, enough for every argument of one snprintf. */
static const char *num(double v)
{
    static char buf[8][40];
    static int next;
    char *b = buf[next++ % 8];
    wb_format_number(v, b, sizeof buf[0]);
    return b;
}

/* An SDF <surface> whose <contact><ode> holds the elements ode (each line
 * indented by 6), then rest (nullable) inside <surface>, after a comment. */
static void sdf_surface(char *buf, size_t len, const char *comment, const char *ode, const char *rest)
{
    snprintf(buf, len, "<!-- %s -->\n<surface>\n  <contact>\n    <ode>\n%s    </ode>\n  </contact>\n%s</surface>\n",
             comment, ode, rest ? rest : "");
}

/* ---- MuJoCo: the engine's own numbers ------------------------------------------------- */

/* The position in MJCF's solimp of a mode parameter (the MuJoCo modes'
 * table names them so), or -1. */
static int solimp_slot(const char *name)
{
    static const char *const slots[5] = {"dmin", "dmax", "width", "midpoint", "power"};
    for (int i = 0; i < 5; ++i)
        if (!strcmp(name, slots[i])) return i;
    return -1;
}

enum { MAX_CONSTS = 64 };

/* The engine's own contact constants (engine.h's native_constants) for
 * values [units, s's order] at time step dt [s] on d's walker: the engine
 * created with d's parameters and these, asked and destroyed.  0 when it
 * has no such hook or cannot be built (err says why). */
static int engine_constants(const wb_calib_space *s, const wb_desc *d, double dt, const double values[],
                            wb_native_const out[], int max, wb_error *err)
{
    const wb_engine_ops *e = s->engine;
    if (!e->native_constants) return 0;
    wb_params prm;
    if (wb_params_resolve(e, d, &prm, err) != WB_OK) return 0;
    for (int k = 0; k < s->n; ++k) {
        prm.v[s->index[k]] = values[k];
        prm.given[s->index[k]] = 1;
    }
    const int idt = wb_param_index(e, "dt");
    if (idt >= 0 && dt > 0) prm.v[idt] = dt;
    void *c = NULL;
    if (e->create(d, &prm, &c, err) != WB_OK) return 0;
    const int n = e->native_constants(c, out, max);
    e->destroy(c);
    return n;
}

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
static void mj_standard_solref(double s0, double s1, double *tc, double *dr)
{
    *tc = -2.0 / s1;
    *dr = 1.0 / (*tc * sqrt(-s0));
}

/* The MJCF snippet of the MuJoCo engine's feet, the solref direct or
 * standard, from its constants c[0..n) (engine_constants) for kp, kd.
 * 0, or -1 when a constant is missing. */
static int mjcf_snippet(wb_calib_snippet *sn, int standard, const wb_native_const *c, int n, double kp, double kd)
{
    const double dt = constant(c, n, "opt.timestep"), cone = constant(c, n, "opt.cone");
    const double noslip = constant(c, n, "opt.noslip_iterations"), impratio = constant(c, n, "opt.impratio");
    double A[2], sr[2][2], tc[2], dr[2];
    for (int i = 0; i < 2; ++i) {
        A[i] = foot_constant(c, n, i, "normalisation");
        sr[i][0] = foot_constant(c, n, i, "solref[0]");
        sr[i][1] = foot_constant(c, n, i, "solref[1]");
        if (isnan(A[i]) || !(sr[i][0] < 0) || !(sr[i][1] < 0)) return -1;
        mj_standard_solref(sr[i][0], sr[i][1], &tc[i], &dr[i]);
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

static wb_calib_snippet *add(wb_calib_snippet out[], int *n, int max, int kind, const char *lang)
{
    if (*n >= max) return NULL;
    wb_calib_snippet *sn = &out[(*n)++];
    memset(sn, 0, sizeof *sn);
    sn->kind = kind;
    snprintf(sn->lang, sizeof sn->lang, "%s", lang);
    return sn;
}

int wb_calib_snippets(const wb_calib_space *s, const wb_desc *d, double dt, const double values[],
                      wb_calib_snippet out[], int max)
{
    const wb_engine_ops *e = s->engine;
    int n = 0;
    wb_calib_snippet *sn = add(out, &n, max, SNIP_WALKBENCH, "ini");
    if (sn) {
        snprintf(sn->title, sizeof sn->title, "walkbench: a scenario file's section (or `--settings calibrate.json`)");
        int at = snprintf(sn->text, sizeof sn->text, "[engine.%s]\n", e->name);
        if (dt > 0) at += snprintf(sn->text + at, sizeof sn->text - (size_t)at, "dt = %s\n", num(dt));
        for (int k = 0; k < s->n && at < (int)sizeof sn->text; ++k)
            at += snprintf(sn->text + at, sizeof sn->text - (size_t)at, "%s = %s\n",
                           e->params[s->index[k]].name, num(values[k]));
        snprintf(sn->note, sizeof sn->note, "Loaded by the scenario loader onto the walker's description.");
    }
    if ((sn = add(out, &n, max, SNIP_JSON, "json"))) {
        snprintf(sn->title, sizeof sn->title, "walkbench: calibrate.json's \"settings\", for `--settings FILE`");
        cJSON *j = cJSON_CreateObject();
        cJSON_AddItemToObject(j, "settings", wb_calib_settings_json(s, dt, values));
        char *text = cJSON_Print(j);
        snprintf(sn->text, sizeof sn->text, "%s\n", text ? text : "");
        free(text);
        cJSON_Delete(j);
        snprintf(sn->note, sizeof sn->note,
                 "`walkbench run|bench ... --settings calibrate.json` adds each as an engine setting (a later "
                 "--param or --dt wins).");
    }
    const int ikp = fitted_index(s, "kp"), ikd = fitted_index(s, "kd");
    if (ikp < 0 || ikd < 0 || !(dt > 0)) return n;
    /* MuJoCo's MJCF carries kp, kd and solimp; ODE's and Gazebo's kp, kd,
     * the surface layer and the correcting-velocity cap; Bullet's kp and kd */
    const int mujoco = !strcmp(e->library, "MuJoCo"), is_ode = !strcmp(e->library, "ODE");
    for (int k = 0; k < s->n; ++k)
        if (k != ikp && k != ikd && !(mujoco && solimp_slot(e->params[s->index[k]].name) >= 0) &&
            !(is_ode && ode_knob_slot(e->params[s->index[k]].name) >= 0))
            return n;
    const double kp = values[ikp], kd = values[ikd], mu = d->contact.mud;
    if (is_ode) {
        const double erp = dt * kp / (dt * kp + kd), cfm = 1.0 / (dt * kp + kd);
        double knob[2];
        ode_knobs(s, d, values, knob);
        const double md = knob[0], mv = knob[1];
        if ((sn = add(out, &n, max, SNIP_ODE_SURFACE, "c"))) {
            snprintf(sn->title, sizeof sn->title, "ODE: each foot contact's dSurfaceParameters");
            snprintf(sn->text, sizeof sn->text,
                     "/* ODE, double precision, dWorldStep with a fixed step dt = %s s:\n"
                     "   kp = %s N/m, kd = %s N s/m as ERP and CFM at that step */\n"
                     "dContact c;\n"
                     "c.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;\n"
                     "c.surface.mu = %s;\n",
                     num(dt), num(kp), num(kd), num(mu));
            const size_t at = strlen(sn->text);
            snprintf(sn->text + at, sizeof sn->text - at,
                     "c.surface.soft_erp = %s; /* dt kp / (dt kp + kd) */\n"
                     "c.surface.soft_cfm = %s; /* 1 / (dt kp + kd) */\n"
                     "dWorldSetContactSurfaceLayer(world, %s); /* the spring acts beyond this depth [m] */\n"
                     "dWorldSetContactMaxCorrectingVel(world, %s); /* the spring's push-out cap [m/s] */\n",
                     num(erp), num(cfm), num(md), num(mv));
            snprintf(sn->note, sizeof sn->note,
                     "ERP and CFM hold for this dt only: at another step recompute them from kp and kd. A foot "
                     "that touches at several points (a box) shares kp and kd among them. The world's own "
                     "ERP/CFM (dWorldSetERP/CFM) act on the other joints only. The cap cuts the spring's force "
                     "to (dt kp + kd) max_vel = %.4g N.", (dt * kp + kd) * mv);
        }
        if ((sn = add(out, &n, max, SNIP_GAZEBO_KPKD, "xml"))) {
            snprintf(sn->title, sizeof sn->title, "Gazebo classic (ODE): SDF <surface> of the foot's <collision>, kp/kd");
            char comment[128], ode[256], rest[128];
            snprintf(comment, sizeof comment, "<physics type=\"ode\"><max_step_size>%s</max_step_size>: the foot's "
                     "collision", num(dt));
            snprintf(ode, sizeof ode, "      <kp>%s</kp>\n      <kd>%s</kd>\n      <max_vel>%s</max_vel>\n"
                     "      <min_depth>%s</min_depth>\n", num(kp), num(kd), num(mv), num(md));
            snprintf(rest, sizeof rest, "  <friction><ode><mu>%s</mu><mu2>%s</mu2></ode></friction>\n", num(mu),
                     num(mu));
            sdf_surface(sn->text, sizeof sn->text, comment, ode, rest);
            const size_t at = strlen(sn->text);
            snprintf(sn->text + at, sizeof sn->text - at,
                     "<!-- the ground's <surface><contact><ode>: <kp>1e15</kp> <kd>0</kd> <max_vel>100</max_vel> "
                     "<min_depth>%s</min_depth> -->\n",
                     num(md));
            snprintf(sn->note, sizeof sn->note,
                     "Gazebo classic's ODEPhysics::Collide makes soft_erp and soft_cfm from kp and kd at "
                     "max_step_size, the surfaces' kp in series and kd added: hence the ground's kp 1e15, kd 0 "
                     "(defaults 1e12, 1). A contact's max_vel and min_depth are the smaller of the two "
                     "surfaces' (SDF defaults 0.01 m/s, 0), cut to the world's <contact_max_correcting_vel> "
                     "(100) and <contact_surface_layer> (0.001 m): hence the ground's.");
        }
        if ((sn = add(out, &n, max, SNIP_GAZEBO_ERPCFM, "xml"))) {
            snprintf(sn->title, sizeof sn->title, "SDF <surface> with soft_erp/soft_cfm");
            char comment[96], ode[256];
            snprintf(comment, sizeof comment, "at <max_step_size>%s</max_step_size>", num(dt));
            snprintf(ode, sizeof ode,
                     "      <soft_erp>%s</soft_erp>\n      <soft_cfm>%s</soft_cfm>\n      <max_vel>%s</max_vel>\n"
                     "      <min_depth>%s</min_depth>\n",
                     num(erp), num(cfm), num(mv), num(md));
            sdf_surface(sn->text, sizeof sn->text, comment, ode, NULL);
            snprintf(sn->note, sizeof sn->note,
                     "The same contact as ERP and CFM at this step, for an SDF consumer that reads "
                     "soft_erp/soft_cfm; Gazebo classic derives them from kp/kd (the snippet above).");
        }
    } else if (!strcmp(e->library, "Bullet") && (sn = add(out, &n, max, SNIP_BULLET, "cpp"))) {
        snprintf(sn->title, sizeof sn->title, "Bullet: setContactStiffnessAndDamping on the foot, once");
        snprintf(sn->text, sizeof sn->text,
                 "// Bullet, double precision, one substep of dt = %s s per step: world->stepSimulation(dt, 0)\n"
                 "foot->setContactStiffnessAndDamping(%s, %s); // kp [N/m], kd [N s/m]\n"
                 "foot->setFriction(%s);\n"
                 "ground->setContactStiffnessAndDamping(BT_LARGE_FLOAT, 0); // in series / added: the foot's rule\n"
                 "ground->setFriction(1);                                  // frictions multiply\n"
                 "world->getSolverInfo().m_splitImpulse = false;           // the spring is the only correction\n",
                 num(dt), num(kp), num(kd), num(mu));
        snprintf(sn->note, sizeof sn->note,
                 "foot: the btRigidBody (or a multibody's btMultiBodyLinkCollider) of the leg. Bullet makes "
                 "ERP and CFM from them at the solver's step exactly as ODE does.");
    } else if (!strcmp(e->library, "MuJoCo")) {
        wb_native_const c[MAX_CONSTS];
        wb_error why = {{0}};
        const int nc = engine_constants(s, d, dt, values, c, MAX_CONSTS, &why);
        for (int standard = 0; standard < 2; ++standard) {
            if (!(sn = add(out, &n, max, standard ? SNIP_MJCF_STANDARD : SNIP_MJCF_DIRECT, "xml"))) break;
            snprintf(sn->title, sizeof sn->title, "MuJoCo: MJCF of the feet, solref in %s form",
                     standard ? "standard (timeconst, dampratio)" : "direct (-stiffness, -damping)");
            if (mjcf_snippet(sn, standard, c, nc, kp, kd) != 0) {
                snprintf(sn->text, sizeof sn->text, "<!-- not available -->\n");
                snprintf(sn->note, sizeof sn->note, "The engine did not report its contact constants%s%.400s",
                         why.msg[0] ? ": " : ".", why.msg);
            }
        }
    }
    return n;
}

/* The number after the first occurrence of tag in text. */
static int number_after(const char *text, const char *tag, double *v)
{
    const char *at = strstr(text, tag);
    if (!at) return -1;
    char *end = NULL;
    *v = strtod(at + strlen(tag), &end);
    return end == at + strlen(tag) || !isfinite(*v) ? -1 : 0;
}

/* An ODE snippet's surface layer and cap (after tags md and mv) read back
 * into the fitted ones; -1 if a fitted one is missing. */
static int ode_knobs_back(const wb_calib_space *s, wb_calib_snippet *sn, const char *md, const char *mv)
{
    const char *tags[2] = {md, mv};
    for (int k = 0; k < s->n; ++k) {
        const int slot = ode_knob_slot(s->engine->params[s->index[k]].name);
        if (slot >= 0 && number_after(sn->text, tags[slot], &sn->value[k])) return -1;
    }
    return 0;
}

/* A scenario section read back through the scenario loader: d's
 * description without this engine's settings, then the section. */
static int load_section(const wb_calib_space *s, const wb_desc *d, wb_calib_snippet *sn, wb_error *err)
{
    wb_desc base = *d;
    int m = 0;
    for (int i = 0; i < d->nsettings; ++i)
        if (strcmp(d->settings[i].engine, s->engine->name) != 0) base.settings[m++] = d->settings[i];
    base.nsettings = m;
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    wb_scenario_dump(f, &base);
    fprintf(f, "\n%s", sn->text);
    fclose(f);
    wb_desc back;
    int rc = wb_scenario_parse("snippet", buf, len, NULL, 0, &back, err);
    free(buf);
    wb_params prm;
    if (rc == WB_OK) rc = wb_params_resolve(s->engine, &back, &prm, err);
    for (int k = 0; rc == WB_OK && k < s->n; ++k) {
        if (!prm.given[s->index[k]])
            return wb_fail(err, WB_ERR_INPUT, "the section does not set %s", s->engine->params[s->index[k]].name);
        sn->value[k] = prm.v[s->index[k]];
    }
    return rc;
}

/* calibrate.json's settings read back through --settings' loader. */
static int load_json(const wb_calib_space *s, const wb_desc *d, wb_calib_snippet *sn, wb_error *err)
{
    char path[] = "/tmp/walkbench_settings_XXXXXX";
    const int fd = mkstemp(path);
    if (fd < 0) return wb_fail(err, WB_ERR_IO, "cannot make a temporary file");
    FILE *f = fdopen(fd, "w");
    const int ok = f && fputs(sn->text, f) >= 0;
    if (f) fclose(f);
    wb_desc back = *d;
    back.nsettings = 0;
    int rc = ok ? wb_settings_load(path, &back, err) : wb_fail(err, WB_ERR_IO, "cannot write %s", path);
    unlink(path);
    wb_params prm;
    if (rc == WB_OK) rc = wb_params_resolve(s->engine, &back, &prm, err);
    for (int k = 0; rc == WB_OK && k < s->n; ++k) sn->value[k] = prm.v[s->index[k]];
    return rc;
}

/* The two numbers of attribute attr (e.g. "solref=\"") of the element
 * that starts with tag (e.g. "<geom name=\"foot1\""), before its end. */
/* The n numbers of attribute attr (e.g. "solref=\"") of the element that
 * starts with tag; -1 if it has not that many. */
static int numbers(const char *text, const char *tag, const char *attr, double v[], int n)
{
    const char *at = strstr(text, tag), *end = at ? strstr(at, "/>") : NULL;
    const char *a = at ? strstr(at, attr) : NULL;
    if (!a || !end || a > end) return -1;
    const char *from = a + strlen(attr);
    for (int i = 0; i < n; ++i) {
        char *to = NULL;
        v[i] = strtod(from, &to);
        if (to == from || !isfinite(v[i])) return -1;
        from = to;
    }
    return 0;
}

/* A MuJoCo MJCF snippet read back: each foot's solref with its A from the
 * comment, to kp and kd (direct: kp = -solref[0] / A, kd = -solref[1] / A;
 * standard: kp = 1 / (tc^2 dr^2 A), kd = 2 / (tc A)); the two feet must
 * give one kp and kd. */
static int load_mjcf(const wb_calib_space *s, wb_calib_snippet *sn, int ikp, int ikd, wb_error *err)
{
    double kp[2], kd[2], imp[2][5];
    for (int i = 0; i < 2; ++i) {
        char tag[32], atag[32];
        snprintf(tag, sizeof tag, "<geom name=\"foot%d\"", i + 1);
        snprintf(atag, sizeof atag, "foot%d A = ", i + 1);
        double A, sr[2];
        if (number_after(sn->text, atag, &A) || numbers(sn->text, tag, "solref=\"", sr, 2) ||
            numbers(sn->text, tag, "solimp=\"", imp[i], 5))
            return wb_fail(err, WB_ERR_INPUT, "%s: foot%d's solref, solimp or A is missing", sn->title, i + 1);
        const int standard = sn->kind == SNIP_MJCF_STANDARD;
        if (!(A > 0) || (standard ? !(sr[0] > 0 && sr[1] > 0) : !(sr[0] < 0 && sr[1] < 0)))
            return wb_fail(err, WB_ERR_INPUT, "%s: foot%d's solref \"%g %g\" with A = %g is not a %s one",
                           sn->title, i + 1, sr[0], sr[1], A, standard ? "standard" : "direct");
        kp[i] = standard ? 1.0 / (sr[0] * sr[0] * sr[1] * sr[1] * A) : -sr[0] / A;
        kd[i] = standard ? 2.0 / (sr[0] * A) : -sr[1] / A;
    }
    if (fabs(kp[1] - kp[0]) > 1e-12 * kp[0] || fabs(kd[1] - kd[0]) > 1e-12 * kd[0])
        return wb_fail(err, WB_ERR_INPUT, "%s: the feet's solrefs are two contacts (kp %g, %g; kd %g, %g)",
                       sn->title, kp[0], kp[1], kd[0], kd[1]);
    if (memcmp(imp[0], imp[1], sizeof imp[0]) != 0)
        return wb_fail(err, WB_ERR_INPUT, "%s: the feet's solimps differ", sn->title);
    for (int k = 0; k < s->n; ++k) {
        if (k == ikp || k == ikd) continue;
        const int slot = solimp_slot(s->engine->params[s->index[k]].name);
        if (slot < 0)
            return wb_fail(err, WB_ERR_INPUT, "%s: carries no %s", sn->title, s->engine->params[s->index[k]].name);
        sn->value[k] = imp[0][slot];
    }
    sn->value[ikp] = kp[0];
    sn->value[ikd] = kd[0];
    sn->loaded = 1;
    return WB_OK;
}

int wb_calib_snippet_load(const wb_calib_space *s, const wb_desc *d, wb_calib_snippet *sn, wb_error *err)
{
    sn->loaded = 0;
    if (sn->kind == SNIP_WALKBENCH || sn->kind == SNIP_JSON) {
        if ((sn->kind == SNIP_WALKBENCH ? load_section : load_json)(s, d, sn, err) != WB_OK) return WB_ERR_INPUT;
        sn->loaded = 1;
        return WB_OK;
    }
    const int ikp = fitted_index(s, "kp"), ikd = fitted_index(s, "kd");
    if (ikp < 0 || ikd < 0) return wb_fail(err, WB_ERR_INPUT, "no kp and kd to read back into");
    double kp = NAN, kd = NAN, dt = NAN, erp = NAN, cfm = NAN;
    int bad = 0;
    switch (sn->kind) {
    case SNIP_ODE_SURFACE:
        bad = number_after(sn->text, "dt = ", &dt) || number_after(sn->text, "soft_erp = ", &erp) ||
              number_after(sn->text, "soft_cfm = ", &cfm) ||
              ode_knobs_back(s, sn, "dWorldSetContactSurfaceLayer(world, ", "dWorldSetContactMaxCorrectingVel(world, ");
        break;
    case SNIP_GAZEBO_KPKD:
        bad = number_after(sn->text, "<kp>", &kp) || number_after(sn->text, "<kd>", &kd) ||
              ode_knobs_back(s, sn, "<min_depth>", "<max_vel>");
        break;
    case SNIP_GAZEBO_ERPCFM:
        bad = number_after(sn->text, "<max_step_size>", &dt) || number_after(sn->text, "<soft_erp>", &erp) ||
              number_after(sn->text, "<soft_cfm>", &cfm) || ode_knobs_back(s, sn, "<min_depth>", "<max_vel>");
        break;
    case SNIP_MJCF_DIRECT:
    case SNIP_MJCF_STANDARD:
        return load_mjcf(s, sn, ikp, ikd, err);
    case SNIP_BULLET: {
        const char *at = strstr(sn->text, "setContactStiffnessAndDamping(");
        bad = !at || sscanf(at + strlen("setContactStiffnessAndDamping("), "%lf , %lf", &kp, &kd) != 2;
        break;
    }
    default:
        return wb_fail(err, WB_ERR_INPUT, "unknown snippet");
    }
    if (bad) return wb_fail(err, WB_ERR_INPUT, "%s: a number is missing", sn->title);
    if (!isnan(erp)) { /* ODE's soft row: ERP = h kp / (h kp + kd), CFM = 1 / (h kp + kd) */
        kp = erp / (dt * cfm);
        kd = (1.0 - erp) / cfm;
    }
    sn->value[ikp] = kp;
    sn->value[ikd] = kd;
    sn->loaded = 1;
    return WB_OK;
}
