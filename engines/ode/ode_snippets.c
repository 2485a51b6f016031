/* walkbench — ode-native-fixed's contact as snippets for a user's own
 * setup, and each read back from its text alone (the ops' snippets and
 * snippet_read hooks).
 *
 *   - the dSurfaceParameters of each contact joint: soft_erp and soft_cfm
 *     at the step, as ode-native-fixed makes them (ode_soft_row), and the
 *     world's surface layer and correcting-velocity cap;
 *   - Gazebo classic's SDF <surface><contact><ode> with kp/kd -- what its
 *     ODEPhysics::Collide reads, combining the two surfaces' kp in series
 *     and adding their kd, at <max_step_size> -- and with soft_erp/soft_cfm.
 *
 * Numbers are printed in the shortest text that reads back as the same
 * double.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "ode_internal.h"
#include "walkbench/fields.h"
#include "walkbench/model_file.h"

/* An SDF <surface> whose <contact><ode> holds the elements ode (each line
 * indented by 6), then rest (nullable) inside <surface>, after a comment. */
static void sdf_surface(char *buf, size_t len, const char *comment, const char *ode, const char *rest)
{
    snprintf(buf, len, "<!-- %s -->\n<surface>\n  <contact>\n    <ode>\n%s    </ode>\n  </contact>\n%s</surface>\n",
             comment, ode, rest ? rest : "");
}

/* Gazebo classic's <surface> of a foot's <collision> (kp/kd at the
 * step, ODE's surface layer and cap, friction mud) and of the ground
 * (the comment says why its numbers): the snippet's and the model files'. */
static void gazebo_foot_surface(const ode_eng *E, char *buf, size_t len)
{
    const char *(*num)(double) = wb_number_text;
    char comment[128], ode[256], rest[128];
    snprintf(comment, sizeof comment, "<physics type=\"ode\"><max_step_size>%s</max_step_size>: the foot's "
             "collision", num(E->dt));
    snprintf(ode, sizeof ode, "      <kp>%s</kp>\n      <kd>%s</kd>\n      <max_vel>%s</max_vel>\n"
             "      <min_depth>%s</min_depth>\n", num(E->kp0), num(E->kd0), num(E->max_vel), num(E->min_depth));
    snprintf(rest, sizeof rest, "  <friction><ode><mu>%s</mu><mu2>%s</mu2></ode></friction>\n",
             num(E->d.contact.mud), num(E->d.contact.mud));
    sdf_surface(buf, len, comment, ode, rest);
}

/* The ground's surface for Gazebo (GAZEBO_NOTE says why), as written. */
#define GROUND_KP "1e15"
#define GROUND_KD "0"
#define GROUND_MAX_VEL "100"

static const char GAZEBO_NOTE[] =
    "Gazebo classic's ODEPhysics::Collide makes soft_erp and soft_cfm from kp and kd at "
    "max_step_size, the surfaces' kp in series and kd added: hence the ground's kp 1e15, kd 0 "
    "(defaults 1e12, 1). A contact's max_vel and min_depth are the smaller of the two "
    "surfaces' (SDF defaults 0.01 m/s, 0), cut to the world's <contact_max_correcting_vel> "
    "(100) and <contact_surface_layer> (0.001 m): hence the ground's.";

int ode_snippets(const void *content, wb_snippet *out, int max)
{
    const ode_eng *E = content;
    const double dt = E->dt, kp = E->kp0, kd = E->kd0, mu = E->d.contact.mud, md = E->min_depth,
                 mv = E->max_vel;
    double erp, cfm;
    ode_soft_row(dt, kp, kd, &erp, &cfm);
    const char *(*num)(double) = wb_number_text;
    int n = 0;
    wb_snippet *sn;
    if ((sn = wb_snippet_next(out, &n, max, "c"))) {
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
    if ((sn = wb_snippet_next(out, &n, max, "xml"))) {
        snprintf(sn->title, sizeof sn->title, "Gazebo classic (ODE): SDF <surface> of the foot's <collision>, kp/kd");
        gazebo_foot_surface(E, sn->text, sizeof sn->text);
        const size_t at = strlen(sn->text);
        snprintf(sn->text + at, sizeof sn->text - at,
                 "<!-- the ground's <surface><contact><ode>: <kp>" GROUND_KP "</kp> <kd>" GROUND_KD "</kd> "
                 "<max_vel>" GROUND_MAX_VEL "</max_vel> <min_depth>%s</min_depth> -->\n",
                 num(md));
        snprintf(sn->note, sizeof sn->note, "%s", GAZEBO_NOTE);
    }
    if ((sn = wb_snippet_next(out, &n, max, "xml"))) {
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
    return n;
}

int ode_snippet_read(const wb_engine_ops *self, const wb_snippet *sn, wb_params *p, wb_error *err)
{
    const char *text = sn->text;
    const char *const(*tag)[5]; /* dt, ERP or kp, CFM or kd, surface layer, cap */
    static const char *const surface[5] = {"dt = ", "soft_erp = ", "soft_cfm = ",
                                           "dWorldSetContactSurfaceLayer(world, ",
                                           "dWorldSetContactMaxCorrectingVel(world, "};
    static const char *const sdf_kpkd[5] = {"<max_step_size>", "<kp>", "<kd>", "<min_depth>", "<max_vel>"};
    static const char *const sdf_erpcfm[5] = {"<max_step_size>", "<soft_erp>", "<soft_cfm>", "<min_depth>",
                                              "<max_vel>"};
    /* which snippet, from the text alone */
    if (strstr(text, "c.surface.soft_erp"))
        tag = &surface;
    else if (strstr(text, "<kp>"))
        tag = &sdf_kpkd;
    else if (strstr(text, "<soft_erp>"))
        tag = &sdf_erpcfm;
    else
        return wb_fail(err, WB_ERR_INPUT, "%s: not one of ODE's snippets (no soft_erp, <kp> or <soft_erp>)",
                       sn->title);
    double v[5];
    for (int k = 0; k < 5; ++k)
        if (wb_text_number_after(text, (*tag)[k], &v[k]))
            return wb_fail(err, WB_ERR_INPUT, "%s: a number is missing", sn->title);
    double kp = v[1], kd = v[2];
    if (tag != &sdf_kpkd) { /* ODE's soft row: ERP = h kp / (h kp + kd), CFM = 1 / (h kp + kd) */
        kp = v[1] / (v[0] * v[2]);
        kd = (1.0 - v[1]) / v[2];
    }
    wb_param_put(self, p, "dt", v[0]);
    wb_param_put(self, p, "kp", kp);
    wb_param_put(self, p, "kd", kd);
    wb_param_put(self, p, "min_depth", v[3]);
    wb_param_put(self, p, "max_vel", v[4]);
    return WB_OK;
}

/* ode-native-fixed's walker for Gazebo classic (ODE inside): the SDF with
 * the snippet's <surface> on each foot and the ground's on the ground; the
 * URDF with the same numbers as Gazebo's URDF extension tags. */
int ode_model_file(const void *content, const wb_model_opts *o, char **text, wb_error *err)
{
    const ode_eng *E = content;
    *text = NULL;
    if (o->format == WB_FORMAT_MJCF)
        return wb_fail(err, WB_ERR_UNSUPPORTED,
                       "ode-native-fixed: no MJCF: ODE reads no model file, and MJCF is MuJoCo's; the URDF and "
                       "SDF are for Gazebo classic, whose ODE contact they say");
    const char *(*num)(double) = wb_number_text;
    char foot[1024], ground[512], gz_foot[256], gz_ground[256], note[640];
    gazebo_foot_surface(E, foot, sizeof foot);
    char ode[256];
    snprintf(ode, sizeof ode, "      <kp>" GROUND_KP "</kp>\n      <kd>" GROUND_KD "</kd>\n      <max_vel>"
             GROUND_MAX_VEL "</max_vel>\n      <min_depth>%s</min_depth>\n", num(E->min_depth));
    char rest[128];
    snprintf(rest, sizeof rest, "  <friction><ode><mu>%s</mu><mu2>%s</mu2></ode></friction>\n",
             num(E->d.contact.mud), num(E->d.contact.mud));
    sdf_surface(ground, sizeof ground, "the ground's collision", ode, rest);
    snprintf(gz_foot, sizeof gz_foot,
             "    <kp>%s</kp><kd>%s</kd><maxVel>%s</maxVel><minDepth>%s</minDepth><mu1>%s</mu1><mu2>%s</mu2>",
             num(E->kp0), num(E->kd0), num(E->max_vel), num(E->min_depth), num(E->d.contact.mud),
             num(E->d.contact.mud));
    snprintf(gz_ground, sizeof gz_ground,
             "    <kp>" GROUND_KP "</kp><kd>" GROUND_KD "</kd><maxVel>" GROUND_MAX_VEL "</maxVel><minDepth>%s</minDepth>"
             "<mu1>%s</mu1><mu2>%s</mu2>",
             num(E->min_depth), num(E->d.contact.mud), num(E->d.contact.mud));
    snprintf(note, sizeof note,
             "ODE's soft contact as Gazebo classic makes it: kp %s N/m and kd %s N s/m on each foot, a linear "
             "spring-damper fixed once (not the law's Hertz contact; [contact] k, c give it), friction "
             "[contact] mud. %s",
             num(E->kp0), num(E->kd0), GAZEBO_NOTE);
    wb_model_contact c = {.mode = "ode-native-fixed", .dt = E->dt, .sdf_surface = foot,
                          .sdf_ground_surface = ground, .urdf_gazebo = gz_foot, .urdf_gazebo_ground = gz_ground,
                          .note = note, .sdf_physics = "ode"};
    return o->format == WB_FORMAT_URDF ? wb_model_urdf(&E->d, o, &c, text, err)
                                       : wb_model_sdf(&E->d, o, &c, text, err);
}
