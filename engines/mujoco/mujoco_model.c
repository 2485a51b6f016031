/* walkbench — the walker as MJCF, compiled by MuJoCo from memory, and the
 * contact row's normalisation MuJoCo makes of it (mujoco_internal.h).
 *
 * Reduced coordinates: a hip body on two slide joints (x, y) and the two
 * legs as its children on hinges about Z, so that qpos is exactly the
 * paper's q = (x0, y0, theta1, theta2) and qvel its qd.  Each leg's body
 * frame is at the hip, its centre of mass c below it along the leg, its
 * foot a geom whose centre is l - r below the hip.  MuJoCo refuses a
 * moving body without mass, so the hip carries MJA_HIP_MASS_FLOOR when the
 * description has no hip mass (model.M = 0); a hip mass M > 0 is built as
 * it is.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mujoco_internal.h"
#include "walkbench/geometry.h"
#include "walkbench/model_file.h"

/* ---- the walker as MJCF ----------------------------------------------------- */

/* The foot geom's type, size and position in the leg's body frame (at the
 * hip), from the core's placement (geometry.h: the centre in the frame of
 * the centre of mass, which is c below the hip). */
static void foot_geom(wb_text *t, const wb_desc *d, int i)
{
    const wb_foot_def *fd = &d->foot;
    double loc[3];
    wb_foot_centre_local(d, i, loc);
    const double pos[3] = {loc[0], loc[1] - d->leg[i].c, loc[2]};
    if (fd->shape == WB_FOOT_CAPSULE) /* MuJoCo's capsule lies along its Z: turn it to X */
        wb_text_add(t, "type=\"capsule\" size=\"%.17g %.17g\" zaxis=\"1 0 0\"", fd->radius, fd->length / 2);
    else if (fd->shape == WB_FOOT_BOX)
        wb_text_add(t, "type=\"box\" size=\"%.17g %.17g %.17g\"", fd->length / 2, fd->height / 2, fd->width / 2);
    else
        wb_text_add(t, "type=\"sphere\" size=\"%.17g\"", d->leg[i].r);
    wb_text_add(t, " pos=\"%.17g %.17g %.17g\"", pos[0], pos[1], pos[2]);
}

/* MJCF's names of the `integrator` parameter's choices, in its order. */
static const char *const xml_integrators[] = {"Euler", "RK4", "implicit"};

/* The keys behind a leg's numbers: [model] for leg 1, [leg2] (over
 * [model]) for leg 2. */
static const char *leg_section(int i)
{
    return i == 0 ? "[model]" : "[leg2] over [model]";
}

char *mja_walker_xml(const wb_desc *d, const mja_build *o)
{
    wb_text t = {0};
    const double mu = d->contact.mud;
    /* condim 1 (frictionless) when there is no friction: a pyramidal cone
     * with mu = 0 has no normal stiffness left (its R is 2 mu^2 R0) */
    const int condim = mu > 0 ? 3 : 1;
    wb_text_add(&t, "<mujoco model=\"walkbench\">\n");
    if (o->header) wb_text_add(&t, "%s", o->header);
    wb_text_add(&t, "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
                    "  <size njmax=\"64\" nconmax=\"16\"/>\n");
    wb_text_add(&t, "  <!-- the ramp as tilted gravity ([model] g, gamma): X down the ramp, Y out of it;\n"
                    "       the step is the mode's dt -->\n");
    wb_text_add(&t, "  <option timestep=\"%.17g\" gravity=\"%.17g %.17g 0\" integrator=\"%s\"", o->dt,
                d->g * sin(d->gamma), -d->g * cos(d->gamma), xml_integrators[o->integrator]);
    if (o->mode != WB_MODE_FORCED)
        wb_text_add(&t, " cone=\"%s\" noslip_iterations=\"%d\" impratio=\"%.17g\"",
                    o->elliptic ? "elliptic" : "pyramidal", o->noslip, o->impratio);
    wb_text_add(&t, "/>\n  <worldbody>\n");
    wb_text_add(&t, "    <!-- the ground, Y = 0; friction [contact] mud (the feet's priority makes theirs the contact's) -->\n"
                    "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" zaxis=\"0 1 0\" friction=\"%.17g 0.005 0.0001\"/>\n",
                mu);
    wb_text_add(&t, "    <!-- the hip: two slide joints, so that qpos is the paper's q = (x0, y0, theta1, theta2);\n"
                    "         mass [model] M, or %.0e kg when M = 0 (MuJoCo refuses a moving body without mass:\n"
                    "         it adds to the x0 and y0 diagonal of the mass matrix only) -->\n"
                    "    <body name=\"hip\">\n"
                    "      <joint name=\"x0\" type=\"slide\" axis=\"1 0 0\"/>\n"
                    "      <joint name=\"y0\" type=\"slide\" axis=\"0 1 0\"/>\n"
                    "      <inertial pos=\"0 0 0\" mass=\"%.17g\" diaginertia=\"1e-9 1e-9 1e-9\"/>\n",
                MJA_HIP_MASS_FLOOR, d->M > 0 ? d->M : MJA_HIP_MASS_FLOOR);
    for (int i = 0; i < 2; ++i) {
        const wb_leg *L = &d->leg[i];
        wb_text_add(&t, "      <!-- leg %d, %s: mass m, centre of mass c below the hip, J about it (the plane's\n"
                        "           normal); the foot a sphere of radius r centred l - r below the hip ([foot] shape) -->\n"
                        "      <body name=\"leg%d\">\n"
                        "        <joint name=\"theta%d\" type=\"hinge\" axis=\"0 0 1\"/>\n",
                    i + 1, leg_section(i), i + 1, i + 1);
        if (o->tilted_inertia) /* principal axes turned 90 degrees about X: Izz = J (engine.h) */
            wb_text_add(&t,
                        "        <inertial pos=\"0 %.17g 0\" quat=\"0.70710678118654757 0.70710678118654757 0 0\" "
                        "mass=\"%.17g\" diaginertia=\"%.17g %.17g %.17g\"/>\n",
                        -L->c, L->m, 1.5 * L->J, L->J, 1.5 * L->J);
        else
            wb_text_add(&t, "        <inertial pos=\"0 %.17g 0\" mass=\"%.17g\" diaginertia=\"%.17g %.17g %.17g\"/>\n",
                        -L->c, L->m, L->J, L->J, L->J);
        wb_text_add(&t, "        <geom name=\"foot%d\" ", i + 1);
        foot_geom(&t, d, i);
        switch (o->mode) {
        case WB_MODE_FORCED:
            wb_text_add(&t, " contype=\"0\" conaffinity=\"0\"");
            break;
        case WB_MODE_NATIVE:
        case WB_MODE_NATIVE_FIXED:
            /* a solref of the file, or set from the law (filter, or once after loading) */
            if (o->solref)
                wb_text_add(&t,
                            " priority=\"1\" condim=\"%d\" friction=\"%.17g 0 0\" solref=\"%.17g %.17g\""
                            " solimp=\"%.17g %.17g %.17g %.17g %.17g\"",
                            condim, mu, o->solref[i][0], o->solref[i][1], o->solimp[i][0], o->solimp[i][1],
                            o->solimp[i][2], o->solimp[i][3], o->solimp[i][4]);
            else
                wb_text_add(&t, " priority=\"1\" condim=\"%d\" friction=\"%.17g 0 0\" solref=\"-1 -1\""
                                " solimp=\"%.17g %.17g 0.001 0.5 2\"",
                            condim, mu, MJA_IMP_FLOOR, MJA_IMP_FLOOR);
            break;
        default: /* MuJoCo's defaults but friction */
            wb_text_add(&t, " priority=\"1\" friction=\"%.17g 0.005 0.0001\"", mu);
        }
        wb_text_add(&t, "/>\n      </body>\n");
    }
    wb_text_add(&t, "    </body>\n  </worldbody>\n");
    if (o->keyframe) {
        const wb_initial *s = &d->init;
        wb_text_add(&t,
                    "  <!-- the initial state ([initial]): qpos = (x0, y0, theta1, theta2), qvel their rates;\n"
                    "       load it with mj_resetDataKeyframe(m, d, 0) -->\n"
                    "  <keyframe>\n"
                    "    <key name=\"initial\" qpos=\"%.17g %.17g %.17g %.17g\" qvel=\"%.17g %.17g %.17g %.17g\"/>\n"
                    "  </keyframe>\n",
                    s->x0, s->y0, s->theta1, s->theta2, s->vx0, s->vy0, s->omega1, s->omega2);
    }
    wb_text_add(&t, "</mujoco>\n");
    return wb_text_take(&t);
}

/* ---- compiling it ----------------------------------------------------------- */

/* Joins MuJoCo's multi-line message (its compiler names the object on a
 * second line) into one, lines separated by "; ". */
static void one_line(char *msg, size_t len)
{
    char out[1000];
    size_t n = 0;
    for (const char *c = msg; *c && n + 3 < sizeof out; ++c) {
        if (*c != '\n') {
            out[n++] = *c;
        } else if (c[1]) {
            out[n++] = ';';
            out[n++] = ' ';
        }
    }
    out[n] = '\0';
    snprintf(msg, len, "%s", out);
}

/* Compiles MJCF text from memory.  NULL with MuJoCo's message in err. */
mjModel *mja_load_xml(const char *xml, char *err, int errlen)
{
    mjVFS *vfs = malloc(sizeof *vfs); /* 2 MB of names: not on the stack */
    if (!vfs) {
        snprintf(err, (size_t)errlen, "out of memory");
        return NULL;
    }
    mj_defaultVFS(vfs);
    const int len = (int)strlen(xml);
    mjModel *m = NULL;
    if (mj_makeEmptyFileVFS(vfs, "walkbench.xml", len) != 0) {
        snprintf(err, (size_t)errlen, "mj_makeEmptyFileVFS failed");
    } else {
        const int k = mj_findFileVFS(vfs, "walkbench.xml");
        memcpy(vfs->filedata[k], xml, (size_t)len);
        err[0] = '\0';
        m = mj_loadXML("walkbench.xml", vfs, err, errlen);
        if (!m && !err[0]) snprintf(err, (size_t)errlen, "mj_loadXML failed without a message");
        one_line(err, (size_t)errlen);
    }
    mj_deleteVFS(vfs);
    free(vfs);
    return m;
}

/* ---- the contact row's normalisation ------------------------------------------- */

/* With a flat impedance imp (solimp[0] = solimp[1] = imp) and a direct
 * solref (-a, -b), MuJoCo 2.2.2 builds each contact row with
 *   K = a / imp^2, B = b / imp  (mj_makeImpedance)
 *   aref = -B v - K imp pos = (a delta + b delta_dot) / imp
 *        (pos = dist = -delta, v = J qvel = -delta_dot; mj_referenceConstraint)
 *   R = (1 - imp)/imp * diagApprox
 * and an active row's force is f = (aref - a0) / (A + R), a0 the
 * unconstrained acceleration, A = J M^-1 J' (mj_fwdConstraint's solver).
 * So f = (a delta + b delta_dot) / (imp A + (1 - imp) diagApprox) - a0 imp/...,
 * a spring a/s and damper b/s with s = imp A + (1 - imp) diagApprox, plus
 * a0 imp / diagApprox (about 1e-3 N here).  diagApprox is MuJoCo's
 * approximation of A: tran = body_invweight0 of the foot's body (the
 * ground's is 0) for a frictionless or an elliptic contact's normal row.
 * A pyramidal contact of dimension dim has 2 (dim - 1) rows J_n +- mu J_t,
 * each with diagApprox (1 + mu^2) tran, all with the same
 * R = 2 (mu^2 / impratio) R_0, and the normal force is the sum of the rows'
 * forces: s = (imp (1 + mu^2) tran + 2 (mu^2 / impratio) (1 + mu^2) tran
 * (1 - imp)) / (2 (dim - 1)).  The test native_force_is_the_law holds the
 * read-back force to the law, which checks this. */
double mja_normalisation(const mjModel *m, int body, double mu, int elliptic, double impratio)
{
    const double tran = m->body_invweight0[2 * body] + m->body_invweight0[0];
    const double imp = MJA_IMP_FLOOR;
    if (!(mu > 0) || elliptic) return imp * tran + (1 - imp) * tran;
    const int dim = 3;
    const double dA = (1 + mu * mu) * tran;
    return (imp * dA + 2 * (mu * mu / impratio) * dA * (1 - imp)) / (2 * (dim - 1));
}

