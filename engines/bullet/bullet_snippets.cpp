// walkbench — bullet-native-fixed's and bullet-mb-native-fixed's contact as
// a snippet for a user's own Bullet setup, and the snippet read back from
// its text alone (the ops' snippets and snippet_read hooks).
//
// The snippet is the calls the adapter makes: setContactStiffnessAndDamping
// (kp, kd) on the foot's collision object, once, its friction, the ground
// effectively rigid and undamped with friction 1 (stiffnesses combine in
// series, dampings add, frictions multiply: the foot's values are the
// contact's), no split impulse, one substep of dt per step.  Numbers are
// printed in the shortest text that reads back as the same double.
#include "bullet_internal.h"

#include <cstdio>
#include <cstring>

#include "walkbench/fields.h"
#include "walkbench/model_file.h"

extern "C" {

int bta_snippets(const void *content, wb_snippet *out, int max)
{
    const bta::Engine *E = static_cast<const bta::Engine *>(content);
    int n = 0;
    wb_snippet *sn = wb_snippet_next(out, &n, max, "cpp");
    if (!sn) return 0;
    std::snprintf(sn->title, sizeof sn->title, "Bullet: setContactStiffnessAndDamping on the foot, once");
    std::snprintf(sn->text, sizeof sn->text,
                  "// Bullet, double precision, one substep of dt = %s s per step: world->stepSimulation(dt, 0)\n"
                  "foot->setContactStiffnessAndDamping(%s, %s); // kp [N/m], kd [N s/m]\n"
                  "foot->setFriction(%s);\n"
                  "ground->setContactStiffnessAndDamping(BT_LARGE_FLOAT, 0); // in series / added: the foot's rule\n"
                  "ground->setFriction(1);                                  // frictions multiply\n"
                  "world->getSolverInfo().m_splitImpulse = false;           // the spring is the only correction\n",
                  wb_number_text(E->dt), wb_number_text(E->kp0), wb_number_text(E->kd0),
                  wb_number_text(E->d.contact.mud));
    std::snprintf(sn->note, sizeof sn->note,
                  "foot: the btRigidBody (or a multibody's btMultiBodyLinkCollider) of the leg. Bullet makes "
                  "ERP and CFM from them at the solver's step exactly as ODE does.");
    return n;
}

// dt from "dt = ", kp and kd from the foot's setContactStiffnessAndDamping
// (the first in the text, before the ground's).
int bta_snippet_read(const wb_engine_ops *self, const wb_snippet *sn, wb_params *p, wb_error *err)
{
    static const char call[] = "setContactStiffnessAndDamping(";
    const char *text = sn->text, *at = std::strstr(text, call);
    if (!at) return wb_fail(err, WB_ERR_INPUT, "%s: not Bullet's snippet (no %s)", sn->title, call);
    double v[3]; // dt, kp, kd
    if (wb_text_number_after(text, "dt = ", &v[0]) || wb_text_number_after(at, call, &v[1]) ||
        wb_text_number_after(at, ", ", &v[2]))
        return wb_fail(err, WB_ERR_INPUT, "%s: a number is missing", sn->title);
    static const char *const names[3] = {"dt", "kp", "kd"};
    for (int k = 0; k < 3; ++k) wb_param_put(self, p, names[k], v[k]);
    return WB_OK;
}

// The native-fixed modes' walker as SDF for Gazebo classic with its Bullet
// physics (<physics type="bullet">): each foot's <surface> with Bullet's
// kp and kd -- the spring and damper the adapter gives
// setContactStiffnessAndDamping -- and its friction; the ground stiff and
// undamped (the foot's values are the contact's, as in the snippet).  SDF
// only: URDF says no contact, and Gazebo's URDF tags are ODE's.
int bta_model_file(const void *content, const wb_model_opts *o, char **text, wb_error *err)
{
    const bta::Engine *E = static_cast<const bta::Engine *>(content);
    *text = nullptr;
    if (o->format != WB_FORMAT_SDF)
        return wb_fail(err, WB_ERR_UNSUPPORTED,
                       "%s: SDF only (Gazebo classic's Bullet contact is SDF's <surface><contact><bullet>; URDF "
                       "says no contact, and MJCF is MuJoCo's)",
                       E->self->name);
    const char *mu = wb_number_text(E->d.contact.mud);
    char foot[1024], ground[640], note[512];
    std::snprintf(foot, sizeof foot,
                  "<surface><!-- [contact] mud; Bullet's kp [N/m] and kd [N s/m]: the mode's kp, kd -->\n"
                  "          <friction><bullet><friction>%s</friction><friction2>%s</friction2></bullet></friction>\n"
                  "          <contact><bullet><kp>%s</kp><kd>%s</kd><split_impulse>false</split_impulse></bullet>"
                  "</contact>\n"
                  "        </surface>",
                  mu, mu, wb_number_text(E->kp0), wb_number_text(E->kd0));
    std::snprintf(ground, sizeof ground,
                  "<surface><!-- stiff and undamped: in series with the foot's, the foot's are the contact's -->\n"
                  "          <friction><bullet><friction>1</friction><friction2>1</friction2></bullet></friction>\n"
                  "          <contact><bullet><kp>1e15</kp><kd>0</kd><split_impulse>false</split_impulse></bullet>"
                  "</contact>\n"
                  "        </surface>");
    std::snprintf(note, sizeof note,
                  "Bullet's contact as %s sets it: kp %s N/m and kd %s N s/m on each foot "
                  "(setContactStiffnessAndDamping), a linear spring-damper fixed once (not the law's Hertz "
                  "contact), friction [contact] mud; one substep of the step per step; the stance/swing rule is "
                  "code (docs/export.md)",
                  E->self->name, wb_number_text(E->kp0), wb_number_text(E->kd0));
    wb_model_contact c = {};
    c.mode = E->self->name;
    c.dt = E->dt;
    c.sdf_surface = foot;
    c.sdf_ground_surface = ground;
    c.note = note;
    c.sdf_physics = "bullet";
    return wb_model_sdf(&E->d, o, &c, text, err);
}

} // extern "C"
