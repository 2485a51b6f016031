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
 *           sets it).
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

enum { SNIP_WALKBENCH, SNIP_JSON, SNIP_ODE_SURFACE, SNIP_GAZEBO_KPKD, SNIP_GAZEBO_ERPCFM, SNIP_BULLET };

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
    if (ikp < 0 || ikd < 0 || s->n != 2 || !(dt > 0)) return n;
    const double kp = values[ikp], kd = values[ikd], mu = d->contact.mud;
    if (!strcmp(e->library, "ODE")) {
        const double erp = dt * kp / (dt * kp + kd), cfm = 1.0 / (dt * kp + kd);
        /* the mode's surface layer as set (not fitted: docs/studies.md) */
        wb_params prm;
        wb_error perr = {{0}};
        const int imd = wb_param_index(e, "min_depth");
        const double md = imd >= 0 && wb_params_resolve(e, d, &prm, &perr) == WB_OK ? prm.v[imd] : 0.0;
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
                     "dWorldSetContactSurfaceLayer(world, %s); /* the spring acts beyond this depth [m] */\n",
                     num(erp), num(cfm), num(md));
            snprintf(sn->note, sizeof sn->note,
                     "ERP and CFM hold for this dt only: at another step recompute them from kp and kd. A foot "
                     "that touches at several points (a box) shares kp and kd among them. The world's own "
                     "ERP/CFM (dWorldSetERP/CFM) act on the other joints only.");
        }
        if ((sn = add(out, &n, max, SNIP_GAZEBO_KPKD, "xml"))) {
            snprintf(sn->title, sizeof sn->title, "Gazebo classic (ODE): SDF <surface> of the foot's <collision>, kp/kd");
            char comment[128], ode[256], rest[128];
            snprintf(comment, sizeof comment, "<physics type=\"ode\"><max_step_size>%s</max_step_size>: the foot's "
                     "collision", num(dt));
            snprintf(ode, sizeof ode, "      <kp>%s</kp>\n      <kd>%s</kd>\n      <max_vel>100</max_vel>\n"
                     "      <min_depth>%s</min_depth>\n", num(kp), num(kd), num(md));
            snprintf(rest, sizeof rest, "  <friction><ode><mu>%s</mu><mu2>%s</mu2></ode></friction>\n", num(mu),
                     num(mu));
            sdf_surface(sn->text, sizeof sn->text, comment, ode, rest);
            const size_t at = strlen(sn->text);
            snprintf(sn->text + at, sizeof sn->text - at,
                     "<!-- the ground's <surface><contact><ode>: <kp>1e15</kp> <kd>0</kd> -->\n");
            snprintf(sn->note, sizeof sn->note,
                     "Gazebo classic's ODEPhysics::Collide computes soft_erp and soft_cfm from kp and kd at "
                     "max_step_size, the two surfaces' kp in series and their kd added: hence the ground's kp "
                     "of 1e15 and kd of 0 (Gazebo's defaults are 1e12 and 1). max_vel (SDF default 0.01 m/s) "
                     "caps the contact's correcting velocity: raised here so that the spring alone acts.");
        }
        if ((sn = add(out, &n, max, SNIP_GAZEBO_ERPCFM, "xml"))) {
            snprintf(sn->title, sizeof sn->title, "SDF <surface> with soft_erp/soft_cfm");
            char comment[96], ode[160];
            snprintf(comment, sizeof comment, "at <max_step_size>%s</max_step_size>", num(dt));
            snprintf(ode, sizeof ode, "      <soft_erp>%s</soft_erp>\n      <soft_cfm>%s</soft_cfm>\n", num(erp),
                     num(cfm));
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
              number_after(sn->text, "soft_cfm = ", &cfm);
        break;
    case SNIP_GAZEBO_KPKD:
        bad = number_after(sn->text, "<kp>", &kp) || number_after(sn->text, "<kd>", &kd);
        break;
    case SNIP_GAZEBO_ERPCFM:
        bad = number_after(sn->text, "<max_step_size>", &dt) || number_after(sn->text, "<soft_erp>", &erp) ||
              number_after(sn->text, "<soft_cfm>", &cfm);
        break;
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
