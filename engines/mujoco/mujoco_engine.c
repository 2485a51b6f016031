/* walkbench — the walker in MuJoCo 2.2 (Debian 12's libmujoco-dev 2.2.2).
 *
 * The model is MJCF text written here from the description and loaded from
 * memory (mj_loadXML through a VFS).  Reduced coordinates: a hip body on
 * two slide joints (x, y) and the two legs as its children on hinges about
 * Z, so that qpos is exactly the paper's q = (x0, y0, theta1, theta2),
 * qvel its qd, and MuJoCo's mass matrix is the paper's (the test
 * mass_matrix_is_the_papers holds mj_fullM to it).  The motion cannot leave
 * the plane: there is no degree of freedom out of it.  Each leg's body
 * frame is at the hip, its centre of mass c below it along the leg, its
 * foot a geom whose centre is l - r below the hip.  MuJoCo refuses a moving
 * body without mass, so the hip carries 1e-9 kg when the description has
 * no hip mass (model.M = 0), which changes the mass matrix by 1e-9 kg; a
 * hip mass M > 0 is built as it is.
 *
 * Four modes:
 *
 *   mujoco-forced        the feet collide with nothing (contype =
 *                        conaffinity = 0, and the contact filter drops
 *                        their pairs); mjcb_passive applies the core's law
 *                        with mj_applyFT into qfrc_passive at each loaded
 *                        foot's lowest point, its velocity from mj_jac and
 *                        qvel.  The callback runs at every stage of every
 *                        integrator: Euler (semi-implicit, MuJoCo's
 *                        default), RK4 or implicit (parameter
 *                        `integrator`; implicit applies the callback's
 *                        force too, but its velocity derivative, which
 *                        makes it implicit, knows only MuJoCo's own
 *                        damping).
 *   mujoco-native        MuJoCo's soft contact for loaded feet, its
 *                        direct-form solref (-stiffness, -damping)
 *                        re-derived in mjcb_contactfilter before every
 *                        collision from the foot's penetration, scaled by
 *                        MuJoCo's own normalisation of the contact row (see
 *                        normalisation()) so that the contact force is
 *                        k delta^3/2 + c delta^3/2 delta_dot (the core's
 *                        wb_native_spring, with its onset floor
 *                        `delta_floor`); solimp at its floor (1e-4, flat)
 *                        so that the impedance does not reshape it.
 *                        Parameters `cone`, `noslip_iterations`,
 *                        `impratio`.  The contact is explicit: the force of
 *                        a step is the law at the step's start.
 *   mujoco-native-fixed  the same contact with one spring kp and damper kd
 *                        for the whole run (default: the law linearized at
 *                        the static penetration of the whole weight), or
 *                        MuJoCo's own solref and solimp, in its table so
 *                        that a calibration can set them; kp and kd are
 *                        adapter.h's fitted rows (`walkbench calibrate`).
 *
 * Every mode but mujoco-forced reports the contact it gave MuJoCo through
 * native_constants (engine.h; the names in mujoco_engine.h): the
 * calibration's MJCF snippets are written from it.
 *
 * The native modes carry WB_ENGINE_SOFT_FRICTION: MuJoCo's friction is its
 * soft cone, coupled to the normal force (docs/engines.md, "The friction
 * cone").
 *   mujoco-default       MuJoCo's contact as a new user gets it: default
 *                        solref (0.02, 1) and solimp (0.9, 0.95, 0.001,
 *                        0.5, 2), friction mu_d, the elliptic cone; only
 *                        the role machine added (the contact filter drops
 *                        unloaded feet).
 *
 * MuJoCo 2.2.2 facts this file depends on, read in its source
 * (engine_core_constraint.c, engine_collision_driver.c, engine_forward.c):
 *   - mjcb_passive, mjcb_contactfilter, mju_user_error and mju_user_warning
 *     are process-global; they are installed once and find the engine
 *     through thread-local state (tl_bind), set around every MuJoCo call.
 *   - A contact filter replaces contype/conaffinity filtering altogether,
 *     and receives a const model: the foot's solref is written through the
 *     engine's own (non-const) pointer to the same model, and read by the
 *     collision right after the filter.
 *   - Direct-form solrefs of two geoms combine by min, standard ones by
 *     solmix: the feet have priority 1, so theirs (and their friction) are
 *     the contact's.
 *   - solimp is clamped to [1e-4, 0.9999] and its power to >= 1.
 *   - mj_step2 integrates RK4 as Euler: only mj_step is used.
 *   - The implicit integrator does apply callback forces (qfrc_smooth
 *     holds qfrc_passive), explicitly: its qDeriv (mjd_smooth_vel) does not
 *     know them.  Measured: forced Table I walks, L within 0.04 % of
 *     Euler's.
 *   - After mj_step the kinematics, contacts and constraint forces describe
 *     the state at the step's start (Euler), which is what the native
 *     read-back wants.
 *   - mju_error exits the process by default: the handler here jumps back
 *     (longjmp) to a point set before every call sequence, and the error is
 *     the engine's failure.  MuJoCo's own check of bad qpos/qvel/qacc
 *     resets the state silently (with a warning): that warning is a
 *     failure too.
 */
#include "mujoco_engine.h"

#include <math.h>
#include <mujoco/mujoco.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "walkbench/adapter.h"
#include "walkbench/geometry.h"
#include "walkbench/law.h"
#include "walkbench/walker.h"

#ifndef WB_MUJOCO_VERSION
#define WB_MUJOCO_VERSION "unknown"
#endif

enum { MODE_FORCED, MODE_NATIVE, MODE_NATIVE_FIXED, MODE_DEFAULT };
enum { NV = 4 };                 /* x0, y0, theta1, theta2 */
#define IMP_FLOOR 1e-4           /* mjMINIMP: solimp's floor */

typedef struct mj_eng {
    const wb_desc *d;
    const char *name;
    int mode;
    double dt, h;            /* the time step, and the last step's [s] */
    mjModel *m;
    mjData *data;  /* the simulation */
    mjData *probe; /* scratch: forces() and tests evaluate states here */
    int foot_geom[2], leg_body[2], ground_geom;
    double norm[2];          /* native: the contact row's normalisation [1/kg] */
    double kp0, kd0;         /* native-fixed spring and damper [N/m, N s/m] */
    double delta_floor;      /* native: the spring's onset floor [m] */
    int stepped;
    double q0[NV], qd0[NV];  /* the last step's start */
    wb_foot_force applied[2];/* native modes: what the last step's contact applied */
    wb_foot_force unloaded[2];/* ... and the feet with no force, at that step's start */
    int warnings[mjNWARNING];/* MuJoCo's warning counters after the last step */
} mj_eng;

/* ---- MuJoCo's process-global hooks, routed through thread-local state ---- */

typedef struct binding {
    mj_eng *E;
    const wb_roles *roles;
} binding;

static _Thread_local binding tl_bind;
static _Thread_local jmp_buf *mj_jump;
static _Thread_local char mj_msg[WB_ERROR_LEN];
static _Thread_local char mj_warn[WB_ERROR_LEN];

static void on_error(const char *msg)
{
    snprintf(mj_msg, sizeof mj_msg, "MuJoCo error: %s", msg);
    if (mj_jump) longjmp(*mj_jump, 1);
    /* No recovery point (no MuJoCo call of this file is outside one):
     * returning lets MuJoCo carry on, which beats its exit(). */
}

static void on_warning(const char *msg)
{
    /* kept for the failure message; MuJoCo would print it and append it
     * to MUJOCO_LOG.TXT in the working directory */
    snprintf(mj_warn, sizeof mj_warn, "%s", msg);
}

static void cb_passive(const mjModel *m, mjData *d);
static int cb_filter(const mjModel *m, mjData *d, int g1, int g2);

static pthread_once_t mj_once = PTHREAD_ONCE_INIT;

static void mj_init_once(void)
{
    mju_user_error = on_error;
    mju_user_warning = on_warning;
    mjcb_passive = cb_passive;
    mjcb_contactfilter = cb_filter;
}

/* ---- the walker as MJCF ----------------------------------------------------- */

typedef struct text {
    char *s;
    size_t n, cap;
    int oom;
} text;

static void tx(text *t, const char *fmt, ...)
{
    if (t->oom) return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        const int k = vsnprintf(t->s ? t->s + t->n : NULL, t->s ? t->cap - t->n : 0, fmt, ap);
        va_end(ap);
        if (k < 0) {
            t->oom = 1;
            return;
        }
        if (t->s && t->n + (size_t)k < t->cap) {
            t->n += (size_t)k;
            return;
        }
        const size_t cap = 2 * (t->cap + (size_t)k + 256);
        char *p = realloc(t->s, cap);
        if (!p) {
            t->oom = 1;
            return;
        }
        t->s = p;
        t->cap = cap;
    }
}

typedef struct build_opts {
    int mode;
    double dt;
    int integrator, elliptic, noslip; /* integrator: index in mj_integrators */
    double impratio;
} build_opts;

/* The foot geom's type, size and position in the leg's body frame (at the
 * hip), from the core's placement (geometry.h: the centre in the frame of
 * the centre of mass, which is c below the hip). */
static void foot_geom(text *t, const wb_desc *d, int i)
{
    const wb_foot_def *fd = &d->foot;
    double loc[3];
    wb_foot_centre_local(d, i, loc);
    const double pos[3] = {loc[0], loc[1] - d->leg[i].c, loc[2]};
    if (fd->shape == WB_FOOT_CAPSULE) /* MuJoCo's capsule lies along its Z: turn it to X */
        tx(t, "type=\"capsule\" size=\"%.17g %.17g\" zaxis=\"1 0 0\"", fd->radius, fd->length / 2);
    else if (fd->shape == WB_FOOT_BOX)
        tx(t, "type=\"box\" size=\"%.17g %.17g %.17g\"", fd->length / 2, fd->height / 2, fd->width / 2);
    else
        tx(t, "type=\"sphere\" size=\"%.17g\"", d->leg[i].r);
    tx(t, " pos=\"%.17g %.17g %.17g\"", pos[0], pos[1], pos[2]);
}

static const char *const mjcf_integrators[] = {"Euler", "RK4", "implicit"};

static char *walker_xml(const wb_desc *d, const build_opts *o)
{
    text t = {0};
    const double mu = d->contact.mud;
    /* condim 1 (frictionless) when there is no friction: a pyramidal cone
     * with mu = 0 has no normal stiffness left (its R is 2 mu^2 R0) */
    const int condim = mu > 0 ? 3 : 1;
    tx(&t, "<mujoco model=\"walkbench\">\n"
           "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
           "  <size njmax=\"64\" nconmax=\"16\"/>\n");
    tx(&t, "  <option timestep=\"%.17g\" gravity=\"%.17g %.17g 0\" integrator=\"%s\"", o->dt,
       d->g * sin(d->gamma), -d->g * cos(d->gamma), mjcf_integrators[o->integrator]);
    if (o->mode != MODE_FORCED)
        tx(&t, " cone=\"%s\" noslip_iterations=\"%d\" impratio=\"%.17g\"", o->elliptic ? "elliptic" : "pyramidal",
           o->noslip, o->impratio);
    tx(&t, "/>\n  <worldbody>\n");
    tx(&t, "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" zaxis=\"0 1 0\" friction=\"%.17g 0.005 0.0001\"/>\n",
       mu);
    tx(&t, "    <body name=\"hip\">\n"
           "      <joint name=\"x0\" type=\"slide\" axis=\"1 0 0\"/>\n"
           "      <joint name=\"y0\" type=\"slide\" axis=\"0 1 0\"/>\n"
           "      <inertial pos=\"0 0 0\" mass=\"%.17g\" diaginertia=\"1e-9 1e-9 1e-9\"/>\n",
       d->M > 0 ? d->M : 1e-9);
    for (int i = 0; i < 2; ++i) {
        const wb_leg *L = &d->leg[i];
        tx(&t, "      <body name=\"leg%d\">\n"
               "        <joint name=\"theta%d\" type=\"hinge\" axis=\"0 0 1\"/>\n"
               "        <inertial pos=\"0 %.17g 0\" mass=\"%.17g\" diaginertia=\"%.17g %.17g %.17g\"/>\n"
               "        <geom name=\"foot%d\" ",
           i + 1, i + 1, -L->c, L->m, L->J, L->J, L->J, i + 1);
        foot_geom(&t, d, i);
        switch (o->mode) {
        case MODE_FORCED:
            tx(&t, " contype=\"0\" conaffinity=\"0\"");
            break;
        case MODE_NATIVE:
        case MODE_NATIVE_FIXED:
            /* solref is set from the law (filter, or once after loading) */
            tx(&t, " priority=\"1\" condim=\"%d\" friction=\"%.17g 0 0\" solref=\"-1 -1\""
                   " solimp=\"%.17g %.17g 0.001 0.5 2\"",
               condim, mu, IMP_FLOOR, IMP_FLOOR);
            break;
        default: /* MuJoCo's defaults but friction */
            tx(&t, " priority=\"1\" friction=\"%.17g 0.005 0.0001\"", mu);
        }
        tx(&t, "/>\n      </body>\n");
    }
    tx(&t, "    </body>\n  </worldbody>\n</mujoco>\n");
    if (t.oom) {
        free(t.s);
        return NULL;
    }
    return t.s;
}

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
static mjModel *load_xml(const char *xml, char *err, int errlen)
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

/* ---- contact geometry, through MuJoCo's kinematics ---------------------------- */

static int foot_of_geom(const mj_eng *E, int g)
{
    return g == E->foot_geom[0] ? 0 : g == E->foot_geom[1] ? 1 : -1;
}

/* Foot i's contact with the ground in d's kinematics: the round foot from
 * its geom's centre (MuJoCo's sphere-plane collision, exactly), other
 * shapes from the core's geometry module.  Returns 1 when in the ground. */
static int foot_contact(const mj_eng *E, const mjData *d, int i, wb_ground_contact *gc)
{
    if (E->d->foot.shape == WB_FOOT_SPHERE) {
        const double *c = d->geom_xpos + 3 * E->foot_geom[i], r = E->d->leg[i].r;
        gc->depth = r - c[1];
        gc->point[0] = c[0];
        gc->point[1] = c[1] - r;
        gc->point[2] = c[2];
        gc->normal[0] = gc->normal[2] = 0.0;
        gc->normal[1] = 1.0;
        return gc->depth > 0.0;
    }
    const int b = E->leg_body[i];
    /* the core's body frame is at the centre of mass (xipos); MuJoCo's
     * inertial frame has the body's axes (diagonal inertia, no rotation) */
    return wb_foot_ground_contact(E->d, i, d->xipos + 3 * b, d->xmat + 9 * b, 0, gc) == 1;
}

/* Velocity [m/s] of leg i's material point at p, in d's kinematics, with
 * velocities qvel. */
static void point_velocity(const mj_eng *E, const mjData *d, int i, const double p[3], const double *qvel,
                           double v[3])
{
    mjtNum jacp[3 * NV];
    mj_jac(E->m, d, jacp, NULL, p, E->leg_body[i]);
    for (int r = 0; r < 3; ++r) {
        v[r] = 0.0;
        for (int k = 0; k < NV; ++k) v[r] += jacp[r * NV + k] * qvel[k];
    }
}

/* The core's two queries (adapter.h's wb_leg_probe) on one mjData: its
 * kinematics, and the velocities qvel (the state's, or a step's start). */
typedef struct mj_probe {
    const mj_eng *E;
    const mjData *d;
    const double *qvel;
} mj_probe;

static int probe_contact(const void *engine, int leg, wb_ground_contact *gc)
{
    const mj_probe *P = engine;
    return foot_contact(P->E, P->d, leg, gc);
}

static void probe_point_vel(const void *engine, int leg, const double p[3], double v[3])
{
    const mj_probe *P = engine;
    point_velocity(P->E, P->d, leg, p, P->qvel, v);
}

/* The law at foot i in d's kinematics and state (adapter.h's
 * wb_forced_law): 1 when it acts, with gc its contact and F the world force
 * to apply at gc->point. */
static int forced_law(const mj_eng *E, const mjData *d, const wb_roles *roles, int i, wb_foot_force *ff,
                      wb_ground_contact *gc, double F[3])
{
    const mj_probe P = {E, d, d->qvel};
    const wb_leg_probe probe = {probe_contact, probe_point_vel, &P};
    return wb_forced_law(E->d, roles, i, d->qpos, &probe, ff, gc, F);
}

/* What the engine reports of a foot with no contact force: its clearance
 * at q, its lowest point's velocity with qd (in d's kinematics). */
static wb_foot_force free_foot(const mj_eng *E, const mjData *d, int i, const double *q, const double *qd)
{
    const mj_probe P = {E, d, qd};
    const wb_leg_probe probe = {probe_contact, probe_point_vel, &P};
    const wb_roles none = {.role = {WB_SWING, WB_SWING}}; /* not loaded: the law does not act */
    wb_foot_force ff;
    wb_forced_law(E->d, &none, i, q, &probe, &ff, NULL, NULL);
    return ff;
}

/* ---- the callbacks ------------------------------------------------------------ */

static mj_eng *bound(const mjData *d)
{
    mj_eng *E = tl_bind.E;
    return (E && (d == E->data || d == E->probe)) ? E : NULL;
}

static void cb_passive(const mjModel *m, mjData *d)
{
    mj_eng *E = bound(d);
    if (!E || E->mode != MODE_FORCED) return;
    for (int i = 0; i < 2; ++i) {
        wb_foot_force ff;
        wb_ground_contact gc;
        double F[3]; /* N along the ground's normal, the friction along +X */
        if (forced_law(E, d, tl_bind.roles, i, &ff, &gc, F) && ff.N > 0)
            mj_applyFT(m, d, F, NULL, gc.point, E->leg_body[i], d->qfrc_passive);
    }
}

/* Foot i's penetration in d's kinematics [m] (> 0: in the ground). */
static double foot_depth(const mj_eng *E, const mjData *d, int i)
{
    wb_ground_contact gc;
    return foot_contact(E, d, i, &gc) ? gc.depth : 0.0;
}

/* The contact filter: only a loaded foot against the ground; for
 * mujoco-native, the foot's solref for this collision. */
static int cb_filter(const mjModel *m, mjData *d, int g1, int g2)
{
    (void)m;
    mj_eng *E = bound(d);
    if (!E || E->mode == MODE_FORCED) return 1;
    const int i = foot_of_geom(E, g1) >= 0 ? foot_of_geom(E, g1) : foot_of_geom(E, g2);
    const int other = foot_of_geom(E, g1) >= 0 ? g2 : g1;
    if (i < 0 || other != E->ground_geom) return 1;
    if (!E->d->contact.enabled || !wb_roles_loaded(tl_bind.roles, i)) return 1;
    if (E->mode == MODE_NATIVE) {
        /* the law's spring and damper at this penetration (adapter.h's
         * onset policy); no spring, no contact */
        double kp, kd;
        if (!wb_native_spring(&E->d->contact, foot_depth(E, d, i), E->delta_floor, &kp, &kd)) return 1;
        /* direct form: K = -solref[0] / dmax^2, B = -solref[1] / dmax;
         * normalisation() turns them into force per metre and per m/s */
        mjtNum *sr = E->m->geom_solref + mjNREF * E->foot_geom[i];
        sr[0] = -kp * E->norm[i];
        sr[1] = -kd * E->norm[i];
    }
    return 0;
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
static double normalisation(const mjModel *m, int body, double mu, int elliptic, double impratio)
{
    const double tran = m->body_invweight0[2 * body] + m->body_invweight0[0];
    const double imp = IMP_FLOOR;
    if (!(mu > 0) || elliptic) return imp * tran + (1 - imp) * tran;
    const int dim = 3;
    const double dA = (1 + mu * mu) * tran;
    return (imp * dA + 2 * (mu * mu / impratio) * dA * (1 - imp)) / (2 * (dim - 1));
}

/* ---- parameters ---------------------------------------------------------------- */

static const char *const mj_integrators[] = {"euler", "rk4", "implicit", NULL};
static const char *const mj_cones[] = {"pyramidal", "elliptic", NULL};

#define P_DT(DT)                                                                                   \
    {.name = "dt", .unit = "s", .type = WB_PARAM_REAL, .def = DT, .lo = 1e-7, .hi = 0.05,           \
     .help = "fixed time step (MuJoCo's timestep)"}
#define P_CONE(DEF)                                                                                \
    {.name = "cone", .unit = "-", .type = WB_PARAM_CHOICE, .def = DEF, .choices = mj_cones,         \
     .help = "MuJoCo's friction cone"}
#define P_NOSLIP(DEF)                                                                              \
    {.name = "noslip_iterations", .unit = "-", .type = WB_PARAM_INT, .def = DEF, .lo = 0, .hi = 1000, \
     .help = "iterations of MuJoCo's no-slip solver after the main one (0: off)"}
#define P_IMPRATIO                                                                                 \
    {.name = "impratio", .unit = "-", .type = WB_PARAM_REAL, .def = 1, .lo = 1e-3, .hi = 1e6,       \
     .help = "MuJoCo's ratio of frictional to normal impedance (stiffens the soft friction)"}

static const wb_param_def mj_forced_params[] = {
    P_DT(WB_MUJOCO_FORCED_DT),
    {.name = "integrator", .unit = "-", .type = WB_PARAM_CHOICE, .def = 0, .choices = mj_integrators,
     .help = "euler: MuJoCo's semi-implicit Euler; rk4: its 4th-order Runge-Kutta (the law at every stage); "
             "implicit: implicit in velocity, the law explicit (its derivative does not see callbacks)"},
};
static const wb_param_def mj_native_params[] = {
    P_DT(WB_MUJOCO_NATIVE_DT),
    P_CONE(0),
    P_NOSLIP(10),
    P_IMPRATIO,
    {.name = "delta_floor", .unit = "m", .type = WB_PARAM_REAL, .def = WB_NATIVE_DELTA_FLOOR, .lo = 0.0,
     .hi = 1e-3, .help = "the spring and damper are the law's at max(delta, delta_floor) (adapter.h)"},
};
static const wb_param_def mj_fixed_params[] = {
    P_DT(WB_MUJOCO_NATIVE_DT),
    P_CONE(0),
    P_NOSLIP(10),
    P_IMPRATIO,
    /* fitted by `walkbench calibrate` (adapter.h); the solref is (-kp, -kd)
     * times the contact row's normalisation */
    WB_NATIVE_FIXED_KP_PARAM,
    WB_NATIVE_FIXED_KD_PARAM,
    /* MuJoCo's own contact parameters, for a calibration or a user's values */
    {.name = "solref0", .unit = "-", .type = WB_PARAM_REAL, .def = NAN, .lo = -1e15, .hi = 1e15,
     .help = "MuJoCo's solref[0] as is (< 0: -stiffness, direct; > 0: time constant [s]); "
             "default from kp (-kp times the contact row's normalisation)"},
    {.name = "solref1", .unit = "-", .type = WB_PARAM_REAL, .def = NAN, .lo = -1e15, .hi = 1e15,
     .help = "MuJoCo's solref[1] as is (< 0: -damping, direct; > 0: damping ratio); default from kd"},
    {.name = "dmin", .unit = "-", .type = WB_PARAM_REAL, .def = IMP_FLOOR, .lo = IMP_FLOOR, .hi = 0.9999,
     .help = "solimp[0], the impedance at zero penetration (default MuJoCo's floor, 1e-4)"},
    {.name = "dmax", .unit = "-", .type = WB_PARAM_REAL, .def = IMP_FLOOR, .lo = IMP_FLOOR, .hi = 0.9999,
     .help = "solimp[1], the impedance at penetration >= width (default 1e-4: a flat impedance)"},
    {.name = "width", .unit = "m", .type = WB_PARAM_REAL, .def = 0.001, .lo = 0.0, .hi = 1.0,
     .help = "solimp[2], the penetration over which the impedance goes from dmin to dmax"},
    {.name = "midpoint", .unit = "-", .type = WB_PARAM_REAL, .def = 0.5, .lo = IMP_FLOOR, .hi = 0.9999,
     .help = "solimp[3]"},
    {.name = "power", .unit = "-", .type = WB_PARAM_REAL, .def = 2, .lo = 1, .hi = 1000,
     .help = "solimp[4] (MuJoCo clamps it to >= 1)"},
};
static const wb_param_def mj_default_params[] = {
    P_DT(WB_MUJOCO_DEFAULT_DT),
    P_CONE(1),
};

/* Parameter `name` of e from p, or fallback when e has none. */
static double param(const wb_engine_ops *e, const wb_params *p, const char *name, double fallback)
{
    const int i = wb_param_index(e, name);
    return i < 0 ? fallback : p->v[i];
}

/* ---- create / destroy ------------------------------------------------------------ */

static void mj_destroy(void *content)
{
    mj_eng *E = content;
    if (!E) return;
    if (tl_bind.E == E) tl_bind = (binding){0};
    if (E->probe) mj_deleteData(E->probe);
    if (E->data) mj_deleteData(E->data);
    if (E->m) mj_deleteModel(E->m);
    free(E);
}

/* Puts the description's initial state into d. */
static void initial_state(const wb_desc *d, mjData *md)
{
    md->qpos[0] = d->init.x0;
    md->qpos[1] = d->init.y0;
    md->qpos[2] = d->init.theta1;
    md->qpos[3] = d->init.theta2;
    md->qvel[0] = d->init.vx0;
    md->qvel[1] = d->init.vy0;
    md->qvel[2] = d->init.omega1;
    md->qvel[3] = d->init.omega2;
}

static int mj_create(const wb_desc *d, const wb_params *prm, void **content, wb_error *err, int mode,
                     const wb_engine_ops *ops)
{
    const char *name = ops->name;
    pthread_once(&mj_once, mj_init_once);
    if (mj_version() != mjVERSION_HEADER)
        return wb_fail(err, WB_ERR_SOLVER, "%s: libmujoco is version %d, its headers %d", name, mj_version(),
                       mjVERSION_HEADER);
    const double s0 = param(ops, prm, "solref0", NAN), s1 = param(ops, prm, "solref1", NAN);
    if (isnan(s0) != isnan(s1) || (!isnan(s0) && (s0 > 0) != (s1 > 0)))
        /* MuJoCo would replace a mixed pair by its default, with a warning */
        return wb_fail(err, WB_ERR_INPUT,
                       "%s: solref0 = %g, solref1 = %g: give both, both negative (direct: -stiffness, -damping) "
                       "or both positive (time constant, damping ratio)",
                       name, s0, s1);
    mj_eng *E = calloc(1, sizeof *E);
    if (!E) return wb_fail(err, WB_ERR_NOMEM, "%s: out of memory", name);
    E->d = d;
    E->name = name;
    E->mode = mode;
    E->dt = prm->v[wb_param_index(ops, "dt")];
    const build_opts o = {
        .mode = mode,
        .dt = E->dt,
        .integrator = (int)param(ops, prm, "integrator", 0),
        .elliptic = param(ops, prm, "cone", 1) == 1,
        .noslip = (int)param(ops, prm, "noslip_iterations", 0),
        .impratio = param(ops, prm, "impratio", 1),
    };
    char *volatile xml = walker_xml(d, &o);
    if (!xml) {
        free(E);
        return wb_fail(err, WB_ERR_NOMEM, "%s: out of memory", name);
    }
    jmp_buf here;
    mj_jump = &here;
    if (setjmp(here)) {
        mj_jump = NULL;
        free(xml);
        wb_fail(err, WB_ERR_SOLVER, "%s: %s", name, mj_msg);
        mj_destroy(E);
        return WB_ERR_SOLVER;
    }
    char msg[1000];
    E->m = load_xml(xml, msg, sizeof msg);
    free(xml);
    xml = NULL;
    if (!E->m) {
        mj_jump = NULL;
        mj_destroy(E);
        return wb_fail(err, WB_ERR_INPUT, "%s: MuJoCo cannot build this walker: %s", name, msg);
    }
    E->data = mj_makeData(E->m);
    E->probe = mj_makeData(E->m);
    if (!E->data || !E->probe) {
        mj_jump = NULL;
        mj_destroy(E);
        return wb_fail(err, WB_ERR_NOMEM, "%s: out of memory", name);
    }
    E->ground_geom = mj_name2id(E->m, mjOBJ_GEOM, "ground");
    for (int i = 0; i < 2; ++i) {
        char nm[16];
        snprintf(nm, sizeof nm, "foot%d", i + 1);
        E->foot_geom[i] = mj_name2id(E->m, mjOBJ_GEOM, nm);
        snprintf(nm, sizeof nm, "leg%d", i + 1);
        E->leg_body[i] = mj_name2id(E->m, mjOBJ_BODY, nm);
        E->norm[i] = normalisation(E->m, E->leg_body[i], d->contact.mud, o.elliptic, o.impratio);
    }
    if (E->m->nq != NV || E->m->nv != NV) {
        const int nq = E->m->nq;
        mj_jump = NULL;
        mj_destroy(E);
        return wb_fail(err, WB_ERR_SOLVER, "%s: the model has %d coordinates, expected %d", name, nq, NV);
    }
    /* native-fixed: the linearized law at the static penetration under the
     * walker's whole weight, delta0 = (m g cos(gamma) / k)^(2/3) */
    wb_native_fixed_spring(d, &E->kp0, &E->kd0);
    E->delta_floor = param(ops, prm, "delta_floor", 0.0);
    if (mode == MODE_NATIVE_FIXED) {
        /* kp and kd in N/m and N s/m, or MuJoCo's own solref and solimp */
        const double kp = param(ops, prm, "kp", NAN), kd = param(ops, prm, "kd", NAN);
        if (!isnan(kp)) E->kp0 = kp;
        if (!isnan(kd)) E->kd0 = kd;
        const char *const imp[5] = {"dmin", "dmax", "width", "midpoint", "power"};
        for (int i = 0; i < 2; ++i) {
            mjtNum *sr = E->m->geom_solref + mjNREF * E->foot_geom[i];
            sr[0] = isnan(s0) ? -E->kp0 * E->norm[i] : s0;
            sr[1] = isnan(s1) ? -E->kd0 * E->norm[i] : s1;
            for (int k = 0; k < 5; ++k)
                E->m->geom_solimp[mjNIMP * E->foot_geom[i] + k] = param(ops, prm, imp[k], 0);
        }
    }
    initial_state(d, E->data);
    initial_state(d, E->probe);
    memcpy(E->q0, E->data->qpos, sizeof E->q0);
    memcpy(E->qd0, E->data->qvel, sizeof E->qd0);
    for (int k = 0; k < mjNWARNING; ++k) E->warnings[k] = E->data->warning[k].number;
    mj_jump = NULL;
    *content = E;
    return WB_OK;
}

/* ---- stepping and read-back ---------------------------------------------------------- */

/* The native contact's force on each foot in d (after mj_step: the step
 * just taken, in the step's start kinematics), with qvel the velocities
 * the contact saw and (q, qd) for the feet without contact. */
static void read_native(const mj_eng *E, const mjData *d, const double *q, const double *qd, wb_foot_force out[2],
                        wb_foot_force *unloaded)
{
    double deepest[2] = {-INFINITY, -INFINITY}, wx[2] = {0, 0}, wy[2] = {0, 0};
    for (int i = 0; i < 2; ++i) out[i] = free_foot(E, d, i, q, qd);
    if (unloaded) memcpy(unloaded, out, 2 * sizeof out[0]);
    for (int k = 0; k < d->ncon; ++k) {
        const mjContact *con = d->contact + k;
        if (con->exclude || con->efc_address < 0) continue;
        const int i = foot_of_geom(E, con->geom1) >= 0 ? foot_of_geom(E, con->geom1) : foot_of_geom(E, con->geom2);
        if (i < 0) continue;
        const int sign = foot_of_geom(E, con->geom2) == i ? 1 : -1; /* the force on geom2 is +frame' f */
        mjtNum res[6];
        mj_contactForce(E->m, d, k, res);
        double F[3] = {0, 0, 0};
        for (int r = 0; r < 3; ++r)
            for (int a = 0; a < 3; ++a) F[a] += sign * res[r] * con->frame[3 * r + a];
        out[i].N += F[1];
        out[i].f += F[0];
        out[i].contacts += res[0] > 0; /* points that carried force (engine.h) */
        wx[i] += F[1] * con->pos[0];
        wy[i] += F[1] * con->pos[1];
        const double depth = -con->dist;
        if (depth > deepest[i]) {
            /* the geometry the law would see: the deepest contact, and the
             * velocity of the foot's material point at its deepest point,
             * dist/2 along the normal from the contact's position (MuJoCo
             * puts it midway between the surfaces) */
            deepest[i] = depth;
            const double p[3] = {con->pos[0] + 0.5 * con->dist * con->frame[0],
                                 con->pos[1] + 0.5 * con->dist * con->frame[1],
                                 con->pos[2] + 0.5 * con->dist * con->frame[2]};
            double v[3];
            point_velocity(E, d, i, p, qd, v);
            out[i].delta = depth;
            out[i].delta_dot = -(v[0] * con->frame[0] + v[1] * con->frame[1] + v[2] * con->frame[2]);
            out[i].vt = v[0];
        }
    }
    for (int i = 0; i < 2; ++i) {
        if (!out[i].contacts) continue;
        if (out[i].N > 0) {
            out[i].cop[0] = wx[i] / out[i].N;
            out[i].cop[1] = wy[i] / out[i].N;
        }
    }
}

static const char *const warning_names[mjNWARNING] = {
    "near-singular inertia", "too many contacts", "too many constraints", "too many visual geoms",
    "bad qpos", "bad qvel", "bad qacc", "bad ctrl"};

static int mj_advance(void *content, const wb_roles *roles, double t_stop, wb_located *ev, wb_error *err)
{
    mj_eng *E = content;
    ev->n = 0;
    mjData *d = E->data;
    /* never past t_stop: what is left after the sum of the steps' rounding
     * (2.9999999999999996 after 1500 steps of 2e-3 towards 3) is stepped
     * as it is, not as a whole dt (wb_step_size leaves steps below 1e-12 s
     * to the engine) */
    const double left = t_stop - d->time;
    E->h = (left > 0.0 && left <= 1e-12) ? left : wb_step_size(d->time, E->dt, t_stop);
    jmp_buf here;
    mj_jump = &here;
    if (setjmp(here)) {
        mj_jump = NULL;
        tl_bind = (binding){0};
        E->m->opt.timestep = E->dt;
        return wb_fail(err, WB_ERR_SOLVER, "%s", mj_msg);
    }
    tl_bind = (binding){E, roles};
    memcpy(E->q0, d->qpos, sizeof E->q0);
    memcpy(E->qd0, d->qvel, sizeof E->qd0);
    E->m->opt.timestep = E->h;
    mj_step(E->m, d);
    E->m->opt.timestep = E->dt;
    if (E->mode != MODE_FORCED) read_native(E, d, E->q0, E->qd0, E->applied, E->unloaded);
    tl_bind = (binding){0};
    mj_jump = NULL;
    E->stepped = 1;
    for (int k = 0; k < mjNWARNING; ++k) {
        const int n = d->warning[k].number;
        if (n != E->warnings[k] && k != mjWARN_VGEOMFULL)
            return wb_fail(err, WB_ERR_SOLVER, "MuJoCo warning: %s (%s)%s", warning_names[k], mj_warn,
                           (k >= mjWARN_BADQPOS && k <= mjWARN_BADQACC) ? "; MuJoCo reset the state" : "");
        E->warnings[k] = n;
    }
    return WB_OK;
}

static void mj_state(const void *content, double *t, double q[4], double qd[4])
{
    const mj_eng *E = content;
    *t = E->data->time;
    memcpy(q, E->data->qpos, NV * sizeof q[0]);
    memcpy(qd, E->data->qvel, NV * sizeof qd[0]);
}

/* The probe at the simulation's current state: kinematics, and for
 * full = 1 the whole forward pass (contacts and their forces). */
static void probe_now(const mj_eng *E, const wb_roles *roles, int full)
{
    mjData *p = E->probe;
    memcpy(p->qpos, E->data->qpos, NV * sizeof p->qpos[0]);
    memcpy(p->qvel, E->data->qvel, NV * sizeof p->qvel[0]);
    p->time = E->data->time;
    if (full) {
        tl_bind = (binding){(mj_eng *)E, roles}; /* the callbacks only read it */
        mj_forward(E->m, p);
        tl_bind = (binding){0};
    } else {
        mj_kinematics(E->m, p);
        mj_comPos(E->m, p);
    }
}

static void mj_forces(const void *content, const wb_roles *roles, wb_foot_force out[2])
{
    const mj_eng *E = content;
    memset(out, 0, 2 * sizeof out[0]);
    if (E->mode != MODE_FORCED && E->stepped) {
        /* what the last step's contact applied; a foot the roles given no
         * longer load (a lift-off found at that step's end, where the
         * explicit contact still carried k delta^3/2 + c delta^3/2 delta_dot
         * of a tiny delta) carries nothing (engine.h) */
        for (int i = 0; i < 2; ++i) out[i] = wb_roles_loaded(roles, i) ? E->applied[i] : E->unloaded[i];
        return;
    }
    jmp_buf here;
    mj_jump = &here;
    if (setjmp(here)) { /* MuJoCo failed on a state it stepped from: nothing to report */
        mj_jump = NULL;
        tl_bind = (binding){0};
        return;
    }
    if (E->mode == MODE_FORCED) { /* the law at the state now: the force the next step applies */
        probe_now(E, roles, 0);
        for (int i = 0; i < 2; ++i) {
            forced_law(E, E->probe, roles, i, &out[i], NULL, NULL);
        }
    } else { /* before the first step: MuJoCo's contact at the initial state */
        probe_now(E, roles, 1);
        read_native(E, E->probe, E->probe->qpos, E->probe->qvel, out, NULL);
    }
    mj_jump = NULL;
}

static int mj_stats(const void *content, wb_stat *out, int max)
{
    const mj_eng *E = content;
    if (max < 2) return 0;
    out[0] = (wb_stat){"dt_s", E->dt};
    out[1] = (wb_stat){"solver_iterations_last", E->data->solver_iter};
    return 2;
}

/* ---- for tests ---------------------------------------------------------------------- */

void wb_mujoco_mass_matrix(const void *content, double M[4][4])
{
    const mj_eng *E = content;
    jmp_buf here;
    mj_jump = &here;
    if (setjmp(here)) {
        mj_jump = NULL;
        memset(M, 0, 16 * sizeof M[0][0]);
        return;
    }
    probe_now(E, NULL, 0);
    mj_crb(E->m, E->probe);
    mjtNum full[NV * NV];
    mj_fullM(E->m, full, E->probe->qM);
    for (int r = 0; r < NV; ++r)
        for (int c = 0; c < NV; ++c) M[r][c] = full[r * NV + c];
    mj_jump = NULL;
}

double wb_mujoco_planarity(const void *content)
{
    const mj_eng *E = content;
    const mjData *d = E->probe;
    jmp_buf here;
    mj_jump = &here;
    if (setjmp(here)) {
        mj_jump = NULL;
        return INFINITY;
    }
    probe_now(E, NULL, 0);
    mj_jump = NULL;
    double worst = 0.0;
    for (int b = 1; b < E->m->nbody; ++b) {
        worst = fmax(worst, fmax(fabs(d->xpos[3 * b + 2]), fabs(d->xipos[3 * b + 2])));
        /* the body Z axis against world Z: R_xz and R_yz */
        worst = fmax(worst, fmax(fabs(d->xmat[9 * b + 2]), fabs(d->xmat[9 * b + 5])));
    }
    for (int g = 0; g < E->m->ngeom; ++g)
        if (g != E->ground_geom) worst = fmax(worst, fabs(d->geom_xpos[3 * g + 2]));
    return worst;
}

void wb_mujoco_last_step(const void *content, double passive[4], double constraint[4], double q0[4],
                         double qd0[4])
{
    const mj_eng *E = content;
    for (int k = 0; k < NV; ++k) {
        passive[k] = E->data->qfrc_passive[k];
        constraint[k] = E->data->qfrc_constraint[k];
        q0[k] = E->q0[k];
        qd0[k] = E->qd0[k];
    }
}

double wb_mujoco_normalisation(const void *content, int leg)
{
    const mj_eng *E = content;
    return E->norm[leg];
}

int wb_mujoco_raise(const char *msg, wb_error *err)
{
    pthread_once(&mj_once, mj_init_once);
    jmp_buf here;
    mj_jump = &here;
    if (setjmp(here)) {
        mj_jump = NULL;
        return wb_fail(err, WB_ERR_SOLVER, "%s", mj_msg);
    }
    mju_error_s("%s", msg);
    mj_jump = NULL;
    return WB_OK; /* not reached: the handler jumps */
}

int wb_mujoco_try_xml(const char *xml, int steps, wb_error *err)
{
    pthread_once(&mj_once, mj_init_once);
    mjModel *volatile m = NULL;
    mjData *volatile d = NULL;
    jmp_buf here;
    mj_jump = &here;
    if (setjmp(here)) {
        mj_jump = NULL;
        if (d) mj_deleteData(d);
        if (m) mj_deleteModel(m);
        return wb_fail(err, WB_ERR_SOLVER, "%s", mj_msg);
    }
    char msg[1000];
    m = load_xml(xml, msg, sizeof msg);
    if (!m) {
        mj_jump = NULL;
        return wb_fail(err, WB_ERR_INPUT, "MuJoCo cannot build the model: %s", msg);
    }
    d = mj_makeData(m);
    for (int k = 0; k < steps; ++k) mj_step(m, d);
    mj_jump = NULL;
    mj_deleteData(d);
    mj_deleteModel(m);
    return WB_OK;
}

/* ---- the contact as set, in MuJoCo's names (wb_native_const; mujoco_engine.h) ------------ */

static const char *const foot_const_names[2][11] = {
    {"foot1.priority", "foot1.condim", "foot1.friction[0]", "foot1.normalisation", "foot1.solref[0]",
     "foot1.solref[1]", "foot1.solimp[0]", "foot1.solimp[1]", "foot1.solimp[2]", "foot1.solimp[3]",
     "foot1.solimp[4]"},
    {"foot2.priority", "foot2.condim", "foot2.friction[0]", "foot2.normalisation", "foot2.solref[0]",
     "foot2.solref[1]", "foot2.solimp[0]", "foot2.solimp[1]", "foot2.solimp[2]", "foot2.solimp[3]",
     "foot2.solimp[4]"},
};

static int mj_native_constants(const void *content, wb_native_const *out, int max)
{
    const mj_eng *E = content;
    if (E->mode == MODE_FORCED) return 0; /* the feet collide with nothing */
    const mjModel *m = E->m;
    int n = 0;
#define PUT(NAME, UNIT, VALUE)                                           \
    do {                                                                 \
        if (n < max) out[n++] = (wb_native_const){NAME, UNIT, (VALUE)}; \
    } while (0)
    PUT("opt.timestep", "s", E->dt); /* m->opt.timestep is E->dt between steps */
    PUT("opt.cone", "-", m->opt.cone);
    PUT("opt.noslip_iterations", "-", m->opt.noslip_iterations);
    PUT("opt.impratio", "-", m->opt.impratio);
    for (int i = 0; i < 2; ++i) {
        const int g = E->foot_geom[i];
        const char *const *nm = foot_const_names[i];
        const mjtNum *sr = m->geom_solref + mjNREF * g, *si = m->geom_solimp + mjNIMP * g;
        PUT(nm[0], "-", m->geom_priority[g]);
        PUT(nm[1], "-", m->geom_condim[g]);
        PUT(nm[2], "-", m->geom_friction[3 * g]);
        if (E->mode == MODE_NATIVE || E->mode == MODE_NATIVE_FIXED) PUT(nm[3], "1/kg", E->norm[i]);
        if (E->mode != MODE_NATIVE) { /* mujoco-native re-derives it at every collision */
            const int direct = sr[0] <= 0;
            PUT(nm[4], direct ? "1/s^2" : "s", sr[0]);
            PUT(nm[5], direct ? "1/s" : "-", sr[1]);
        }
        for (int k = 0; k < 5; ++k) PUT(nm[6 + k], k == 2 ? "m" : "-", si[k]);
    }
#undef PUT
    return n;
}

/* ---- the modes ------------------------------------------------------------------------ */

#define MJ_ENGINE(var, cname, MODE, WBMODE, FLAGS, PARAMS, SUMMARY)                          \
    extern const wb_engine_ops var;                                                          \
    static int var##_create(const wb_desc *d, const wb_params *p, void **c, wb_error *e)     \
    {                                                                                        \
        return mj_create(d, p, c, e, MODE, &var);                                            \
    }                                                                                        \
    const wb_engine_ops var = {                                                              \
        .name = cname, .summary = SUMMARY, .mode = WBMODE, .library = "MuJoCo",              \
        .version = WB_MUJOCO_VERSION, .flags = WB_ENGINE_PROCESS_GLOBAL | (FLAGS),           \
        .locates_events = 0, .params = PARAMS,                                               \
        .nparams = (int)(sizeof PARAMS / sizeof PARAMS[0]), .create = var##_create,          \
        .advance = mj_advance, .state = mj_state, .forces = mj_forces, .stats = mj_stats,    \
        .planarity = wb_mujoco_planarity, .destroy = mj_destroy,                             \
        .native_constants = mj_native_constants,                                             \
    }

MJ_ENGINE(wb_engine_mujoco_forced, "mujoco-forced", MODE_FORCED, WB_MODE_FORCED, 0, mj_forced_params,
          "the paper's law applied in mjcb_passive (mj_applyFT at the foot's lowest point)");
MJ_ENGINE(wb_engine_mujoco_native, "mujoco-native", MODE_NATIVE, WB_MODE_NATIVE,
          WB_ENGINE_NATIVE_FORCE | WB_ENGINE_SOFT_FRICTION,
          mj_native_params, "MuJoCo's soft contact, direct solref re-derived from the law each collision");
MJ_ENGINE(wb_engine_mujoco_native_fixed, "mujoco-native-fixed", MODE_NATIVE_FIXED, WB_MODE_NATIVE_FIXED,
          WB_ENGINE_NATIVE_FORCE | WB_ENGINE_SOFT_FRICTION, mj_fixed_params,
          "MuJoCo's soft contact, one spring and damper (default: at the static penetration)");
MJ_ENGINE(wb_engine_mujoco_default, "mujoco-default", MODE_DEFAULT, WB_MODE_DEFAULT,
          WB_ENGINE_NATIVE_FORCE | WB_ENGINE_SOFT_FRICTION,
          mj_default_params, "MuJoCo's contact as a new user gets it: default solref/solimp, elliptic cone");
