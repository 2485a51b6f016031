/* walkbench — the glue every engine adapter needs, written once.
 *
 * An adapter builds docs/model.md §8's walker in its engine, makes the contact
 * forces (the law applied as forces, or the engine's own contact set from
 * the law) and reads the state back.  What does not depend on the engine
 * is here, so that a new adapter writes only its engine's calls:
 *
 *   - the legs' initial body states from the description's [initial]
 *     (wb_leg_initial_body);
 *   - a leg's angle kept continuous across +-pi (wb_unwrap_angle), and
 *     the size of a fixed step that must not pass the run loop's stop
 *     time (wb_step_size);
 *   - the forced law at a foot: the roles, the contact the engine's
 *     collision reports, the velocity of the foot's material point there,
 *     giving the wb_foot_force that forces() reports and the world force
 *     to apply (wb_forced_law, and wb_law_at_contact below it);
 *   - the law linearized into a native spring-damper, with one onset
 *     policy (wb_native_spring), the constants of a native-fixed mode
 *     (wb_native_fixed_spring), one foot's spring shared among the points
 *     its collision reports (wb_native_share), and the force such a
 *     contact carries at a state (wb_native_force);
 *   - the law with its Jacobian in one call, for implicit modes: that one
 *     is the law's own, wb_law_eval_at in law.h.
 *
 * Units are SI throughout: m, s, kg, N, rad.  World frame = the ramp frame
 * of docs/model.md §1: X down the ramp, Y out of it, Z out of the walking plane;
 * the ground is Y = 0 and its normal points out of the ground.  All
 * functions are pure except for the calls they make through a wb_leg_probe.
 */
#ifndef WALKBENCH_ADAPTER_H
#define WALKBENCH_ADAPTER_H

#include "walkbench/desc.h"
#include "walkbench/engine.h"
#include "walkbench/geometry.h"
#include "walkbench/law.h"
#include "walkbench/roles.h"

#ifdef __cplusplus
extern "C" {
#endif

/* ---- initial state and angles ---------------------------------------------- */

/** A leg's rigid body in the plane (docs/model.md §8: origin at its centre of
 *  mass, rotation about +Z). */
typedef struct wb_body_state {
    double com[3];  /**< centre of mass in the world [m]; z = 0 */
    double theta;   /**< rotation about +Z from the body frame to the world
                         [rad]: the leg angle theta_i */
    double v[3];    /**< velocity of the centre of mass [m/s]; z = 0 */
    double omega;   /**< angular velocity about +Z [rad/s] */
} wb_body_state;

/** Leg `leg`'s (0 or 1) body at the paper's state (q, qd) [m, rad, m/s,
 *  rad/s]: com = (x0 + c sin th, y0 - c cos th, 0), v = (vx0 + c w cos th,
 *  vy0 + c w sin th, 0), theta = th, omega = w, with th and w the leg's
 *  angle and rate (docs/model.md §8).  Pure. */
void wb_leg_body(const wb_desc *d, int leg, const double q[4], const double qd[4], wb_body_state *b);

/** Leg `leg`'s (0 or 1) body at the description's [initial] state:
 *  com = (x0 + c sin th, y0 - c cos th, 0), v = (vx0 + c w cos th,
 *  vy0 + c w sin th, 0), theta = th, omega = w (docs/model.md §8).  Pure. */
void wb_leg_initial_body(const wb_desc *d, int leg, wb_body_state *b);

/** The angle raw [rad] (e.g. an atan2 of the body's rotation, in
 *  [-pi, pi]) moved by whole turns to within pi of prev [rad], the leg's
 *  angle at the last step: the leg angle stays continuous across +-pi.
 *  Pure. */
double wb_unwrap_angle(double raw, double prev);

/** The step [s] a fixed-step engine at time t [s] with time step dt [s]
 *  takes towards t_stop [s]: dt, or what is left to t_stop when that is
 *  shorter (and more than 1e-12 s, so that rounding never makes a step of
 *  nothing).  Pure. */
double wb_step_size(double t, double dt, double t_stop);

/* ---- the forced law ----------------------------------------------------------- */

/** The law at one contact point, no roles: gc is the foot's contact (depth
 *  [m], deepest point [m], unit normal out of the ground), v the velocity
 *  [m/s] of the foot's material point at gc->point.  Fills *ff with
 *  N = wb_law_normal(depth, delta_dot) [N], f = mu(vt) N [N],
 *  delta = depth, delta_dot = -v . n (> 0: going deeper), vt = v_x (the
 *  slip along the ground), contacts = (N > 0), cop = the point's (x, y);
 *  and F (nullable) with the world force on the foot, F = N n + f X [N],
 *  to be applied at gc->point.  Pure. */
void wb_law_at_contact(const wb_contact *c, const wb_ground_contact *gc, const double v[3],
                       wb_foot_force *ff, double F[3]);

/** How the core reads one engine's legs: two queries the adapter answers
 *  from its engine. */
typedef struct wb_leg_probe {
    /** The foot of leg `leg` against the ground now, as the engine's (or
     *  the core geometry module's) collision sees it: 1 and *gc when the
     *  foot is in the ground (its deepest point), 0 when it is not. */
    int (*contact)(const void *engine, int leg, wb_ground_contact *gc);
    /** Velocity [m/s], in the world, of leg `leg`'s material point that is
     *  at world position p [m] now. */
    void (*point_vel)(const void *engine, int leg, const double p[3], double v[3]);
    const void *engine; /**< passed to both */
} wb_leg_probe;

/** The forced law at leg `leg`'s foot now, for the roles given, with the
 *  walker at the paper's coordinates q (the adapter's state()).
 *
 *  The law acts when contact is enabled, the leg is loaded
 *  (wb_roles_loaded) and probe->contact finds the foot in the ground: then
 *  *ff and F are wb_law_at_contact's at that contact, *gc (nullable)
 *  receives it, and the return is 1; apply F at gc->point.
 *  Otherwise the return is 0, F (nullable) is zero and *ff reports the
 *  foot with no force: delta = its penetration at q (negative clearance,
 *  wb_foot_penetration), delta_dot and vt from the velocity of the
 *  material point at its lowest point, cop = that point, N = f = 0,
 *  contacts = 0.  A foot the law does not act on is not collided at all. */
int wb_forced_law(const wb_desc *d, const wb_roles *roles, int leg, const double q[4],
                  const wb_leg_probe *probe, wb_foot_force *ff, wb_ground_contact *gc, double F[3]);

/** For an engine whose state is the paper's (q, qd) itself (Simbody's and
 *  DART's coordinates map onto it): foot `leg` against the ground Y = 0
 *  by the core's geometry at q (wb_foot_ground_contact, the leg's centre
 *  of mass c below the hip along the leg), with the velocity of the leg's
 *  material point from qd.  In the ground: returns 1, *gc its contact,
 *  ff->delta its depth [m], delta_dot [m/s] and vt [m/s] at gc->point,
 *  cop that point.  Out of it: returns 0, ff->delta the clearance as a
 *  negative penetration (wb_foot_penetration), the rates and cop at the
 *  foot's lowest point.  N = f = 0, contacts = 0 either way.  Pure. */
int wb_foot_contact_at(const wb_desc *d, int leg, const double q[4], const double qd[4], wb_ground_contact *gc,
                       wb_foot_force *ff);

/** wb_foot_contact_at with the law's N [N] and f [N] at that contact,
 *  whatever the leg's role; returns 1 when the foot is in the ground and
 *  contact is enabled, else 0 with no force.  Pure. */
int wb_law_at_state(const wb_desc *d, int leg, const double q[4], const double qd[4], wb_ground_contact *gc,
                    wb_foot_force *ff);

/** wb_law_at_state at both feet, into out[0] and out[1]: a forced mode's
 *  forces() for an engine whose state is the paper's.  Pure. */
void wb_law_at_feet(const wb_desc *d, const double q[4], const double qd[4], wb_foot_force out[2]);

/** wb_foot_contact_at at both feet, into out[0] and out[1]: each foot's
 *  geometry with no force (a rigid contact's before its solver runs).
 *  Pure. */
void wb_feet_contact_at(const wb_desc *d, const double q[4], const double qd[4], wb_foot_force out[2]);

/* ---- the native spring-damper ------------------------------------------------- */

/** The default onset floor of a native contact's spring [m]: the smallest
 *  penetration its stiffness and damping are evaluated at (see
 *  wb_native_spring).  One micrometre: about 1/50 of the depth a heel
 *  strike reaches in one default native step (h dδ/dt, 5e-4 s x 0.1 m/s). */
#define WB_NATIVE_DELTA_FLOOR 1e-6

/** The law's spring and damper at penetration delta [m], the law
 *  linearized as docs/model.md §4 reads it: kp = k δe^1/2 [N/m],
 *  kd = c δe^3/2 [N s/m], so that kp δ + kd δ̇ is the law's N at δe = δ.
 *
 *  The onset policy: δe = max(delta, floor) [m].  At a contact's onset the
 *  law has no stiffness (k δ^1/2 -> 0), which an engine's contact row
 *  cannot carry; the floor gives every contact at least the stiffness of a
 *  penetration of `floor`.  With floor = 0 a contact at zero (or negative)
 *  penetration gets no spring at all.  Returns 1 when there is a spring
 *  (δe > 0), 0 when there is none (kp = kd = 0): the adapter then creates
 *  no contact there.  Every native mode uses this, with its `delta_floor`
 *  parameter (default WB_NATIVE_DELTA_FLOOR).  Pure. */
int wb_native_spring(const wb_contact *c, double delta, double floor, double *kp, double *kd);

/** A native-fixed mode's constants, set once as a stock-simulator user
 *  sets them: the law's spring and damper (floor 0) at the static
 *  penetration of the walker's whole weight on one foot,
 *  δ0 = (W/k)^(2/3) [m] with W = total mass x g cos γ [N]; kp0 = k δ0^1/2
 *  [N/m], kd0 = c δ0^3/2 [N s/m].  Returns δ0.  Pure. */
double wb_native_fixed_spring(const wb_desc *d, double *kp, double *kd);

/** The default of a native-fixed mode's parameter `name` for d: "kp" and
 *  "kd" are wb_native_fixed_spring's; NaN for any other name.  What a
 *  calibration starts from and compares with (the static-penetration
 *  settings).  Pure. */
double wb_native_fixed_default(const wb_desc *d, const char *name);

/** A native-fixed mode's two parameter rows (engine.h's wb_param_def, in
 *  declaration order so that C++ accepts them): kp [N/m] and kd [N s/m],
 *  default NaN (wb_native_fixed_spring's at the description), fitted by
 *  `walkbench calibrate` in the log domain within physical bounds.  For a
 *  walker of a few kg (Table I's weighs 19.6 N): kp from 1e2 N/m (the
 *  weight would sink the foot by 0.2 m, half a leg) to 1e8 N/m (0.2 um,
 *  stiffer than Hertz's k delta^1/2 at any depth a step reaches); kd from
 *  0.1 N s/m (a damping ratio ~1e-4 at kp0) to 1e5 N s/m (an impact
 *  stopped within one step at any dt of the ladder).  An engine maps them
 *  to its own knobs (ODE's soft_erp/soft_cfm at dt, Bullet's contact
 *  stiffness and damping, MuJoCo's direct solref). */
#define WB_NATIVE_FIXED_KP_PARAM                                                                    \
    {.name = "kp", .unit = "N/m", .type = WB_PARAM_REAL, .def = NAN, .lo = 0.0, .hi = 1e12,          \
     .choices = NULL,                                                                               \
     .help = "contact spring; default k delta0^1/2 at the static penetration delta0 of the whole weight", \
     .flags = WB_PARAM_FIT | WB_PARAM_LOG, .fit_lo = 1e2, .fit_hi = 1e8}
#define WB_NATIVE_FIXED_KD_PARAM                                                                    \
    {.name = "kd", .unit = "N s/m", .type = WB_PARAM_REAL, .def = NAN, .lo = 0.0, .hi = 1e12,        \
     .choices = NULL, .help = "contact damper; default c delta0^3/2",                               \
     .flags = WB_PARAM_FIT | WB_PARAM_LOG, .fit_lo = 1e-1, .fit_hi = 1e5}

/** One foot's native spring-damper shared among the n contact points an
 *  engine's collision reports for it (a box foot's corners; a round foot
 *  has one).  On entry kp[k] [N/m] and kd[k] [N s/m] are what point k
 *  would have alone (wb_native_spring at its depth, or a native-fixed
 *  mode's constants) and depth[k] [m] is the depth that spring was
 *  evaluated at; on return they are point k's share.
 *
 *  Giving every point the spring of a whole foot would make the foot n
 *  times as stiff as the law (a box foot's edge is two corners at the same
 *  depth: twice the law).  The forced modes apply the law once, at the
 *  foot's deepest point; so the foot as a whole carries the spring-damper
 *  of its deepest point, kp_max at depth_max, split in proportion to each
 *  point's own spring force kp[k] depth[k]: with
 *  w_k = kp[k] depth[k] / sum_j kp[j] depth[j],
 *    kp[k] <- kp_max depth_max w_k / depth[k],   kd[k] <- kd_max w_k,
 *  so that sum_k kp[k] depth[k] = kp_max depth_max (the law's elastic force
 *  at the deepest point) and sum_k kd[k] = kd_max.  n points at one depth
 *  get kp/n and kd/n each; a point that just touches (depth -> 0) takes a
 *  share -> 0, so the total is continuous as points come and go.  n = 1:
 *  unchanged.  With all depths 0 the n points share equally.  Pure. */
void wb_native_share(int n, const double depth[], double kp[], double kd[]);

/** The force a native spring-damper (kp [N/m], kd [N s/m]) carries at the
 *  state *ff reports (its delta and delta_dot): N = max(0, kp δ + kd δ̇),
 *  f = 0, contacts = (N > 0) — what forces() reports before a native
 *  engine's first step, when no contact has been solved yet. */
void wb_native_force(double kp, double kd, wb_foot_force *ff);

/* ---- snippets: numbers in a library's own text ------------------------------ */

/** The number right after the first occurrence of tag in text, into *v.
 *  Returns 0, or -1 when tag is missing or no finite number follows it.
 *  Pure. */
int wb_text_number_after(const char *text, const char *tag, double *v);

/** The n numbers of the attribute attr (e.g. "solref=\"") of the XML
 *  element that starts with tag (e.g. "<geom name=\"foot1\""), before the
 *  element's end ("/>"), into v.  Returns 0, or -1 when the element, the
 *  attribute or n finite numbers are missing.  Pure. */
int wb_text_attr_numbers(const char *text, const char *tag, const char *attr, double v[], int n);

#ifdef __cplusplus
}
#endif
#endif
