/* walkbench — ode-implicit: the paper's law linearized over the step and
 * put into a contact joint's normal and friction rows, solved by ODE's LCP
 * with the dynamics, read back through dJointFeedback; optionally iterated
 * to the law at the step's end (docs/engines.md, "ode-implicit"). */
#include <math.h>
#include <string.h>

#include "ode_internal.h"
#include "walkbench/law.h"

/* The law in the contact rows.
 *
 * What ODE 0.16.2 does with a contact joint's rows (Debian's source package
 * ode_0.16.2-1, ode/src/; line numbers of that version):
 *
 *   joints/contact.cpp getInfo1 (56-71): with dContactMu2 (= dContactAxisDep)
 *       a friction row counts only if its mu > 0: mu2 = 0 gives one friction
 *       row.  Without the flag (101-105) mu > 0 makes two, and the second,
 *       along n x fdir1 = -Z, would fight Plane2D.
 *   getInfo2, normal row: 142-148  c = worldFPS soft_erp (depth - min_depth,
 *       clamped at 0) + motionN, capped at contactp.max_vel (154-155); 205-209
 *       rhs = c, cfm = soft_cfm; lo = 0, hi = inf.  Friction row 1 along
 *       fdir1 (dContactFDir1): 245 rhs = motion1, 249 cfm = slip1, lo = -mu,
 *       hi = mu, and 258 findex = the normal row with dContactApprox1_1.
 *   step.cpp (dWorldStep): 1101-1102 rhs and cfm both times stepsizeRecip;
 *       1168 cfm/h on A's diagonal; 1246-1248 and 433-455 rhs/h minus
 *       J (v/h + M^-1 fe); the LCP (J M^-1 J' + cfm/h) lambda = rhs/h -
 *       J (v/h + M^-1 fe) + w; 1562 v' = v + h M^-1 (fe + J' lambda).  For a
 *       row strictly inside its bounds (w = 0), times h:
 *                  J v' = c - cfm lambda,                              (1)
 *       lambda a force [N]; J' lambda is what dJointFeedback's f1 receives.
 *   quickstep.cpp: the same rows and the same 1/h scaling (1511-1512),
 *       solved by SOR: (1) to its iterations' convergence; the friction
 *       bound from the current normal lambda (2836).
 *   lcp.cpp (Dantzig): the findex rows are moved to the end (504-516) and
 *       their bounds set once, hi = |mu x_normal| (909-926), from the normal
 *       forces of the problem solved so far, i.e. without friction; the
 *       normal force moves on as the friction enters.  solve_rows() below
 *       repairs that.
 *
 * The normal row.  With n = +Y, J_n v' = -r', r' the penetration rate at the
 * step's end at the step-start contact point (the step's Jacobian).  The
 * law over the step, the end penetration predicted as delta + h r' and the
 * law linearized at the step's state (N0, Kt = dN/d delta, Ct = dN/d rate,
 * wb_law_normal's partials), weighted by theta:
 *     lambda = N0 + theta [Kt h r' + Ct (r' - r)] = a + b r',
 *     a = N0 - theta Ct r,   b = theta (h Kt + Ct).
 * (1) gives lambda = (c + r')/cfm: cfm = 1/b, c = a/b.  In ODE's own terms
 * that is its soft contact with kp = theta Kt, kd = theta Ct at an
 * effective depth:
 *     soft_cfm = 1/(h kp + kd),  soft_erp = h kp/(h kp + kd),  depth = a/kp,
 * as worldFPS soft_erp depth = (1/h)(h kp/(h kp + kd))(a/kp) = a/b.  With
 * surface layer 0 and no velocity cap (set in ode_create) nothing else
 * enters.  In the first solve a = delta^3/2 (k + (1 - theta) c r) > 0
 * whenever N0 > 0; a re-linearized solve can make a < 0, which ODE's depth
 * cannot carry (clamped at 0): then soft_erp = 0 and motionN = a/b.
 * lambda >= 0 is the law's clamp (no adhesion).  theta >= 1/2 keeps the
 * linearized spring stable at any h (amplification 1/(1 + theta W^2) per
 * step, W = h (Kt/m)^1/2; below 1/2 only while W^2 < 4/(1 - 2 theta)).
 *
 * The friction row.  Along fdir1 = +X, J_t v' = v', the slip at the step's
 * end through the step's Jacobian.  The law f = mu(v) N linearized about
 * the step's slip v:
 *     lambda = f0 + F' (v' - v),  f0 = mu(v) Nf,  F' = slope(v) Nf.
 * (1) with slip1 = -1/F' (> 0 for F' < 0) and motion1 = v + slip1 f0:
 *     lambda = (motion1 - v')/slip1 = f0 + F' (v' - v),
 * exactly.  The friction is fully implicit (no theta): its slope, up to
 * 1.5 mus N/vs, is the stiff part of the law, and a trapezoidal weight
 * would ring at -1 per step.  The slope is the tangent mu'(v) Nf while it
 * is at least half as steep as the secant mu(v)/v Nf; near |v| = vs, where
 * the tangent vanishes, on the Stribeck branch vs < |v| < vd, where it is
 * > 0 (a row that is not positive definite), and past vd, the secant,
 * which is dissipative and passes through 0.  mu = mus with
 * dContactApprox1_1 bounds |lambda_f| <= mus lambda_N by the step's own
 * normal force (the predicted N, not the step-start one, which would lag
 * a 2 ms impact).  Nf, the N scaling f0 and F', is the normal row at
 * unchanged velocity, a + b r = N0 + theta Kt h r: the same prediction.
 *
 * Passes (passes > 1).  After a solve, the law at the end-of-step state
 * (ODE's collision and point velocity after the step: delta_e, r_e, v_e)
 * is compared with what the rows carried; if they differ by more than
 * pass_tol N the bodies go back to the step's start and the rows are
 * re-linearized there — Newton's method on
 *     lambda_N = (1 - theta) N0 + theta N(delta_e, r_e),
 *     lambda_f = mu(v_e) lambda_N:
 *     a = (1 - theta) N0 + theta (N(e) - S r'_k),  b = theta S,
 *     S = h Kt(e) + Ct(e),  f0 = mu(v_e) lambda_N,k,  F' = slope(v_e) lambda_N,k,
 *     vlin = v'_k  (the previous solve's row velocities r'_k, v'_k).
 * With theta = 1 the converged force is the law at the step's end.  The end
 * state's slip v_e differs from the row's v'_k by the contact point's
 * motion over the step (h omega^2 times the lever arm, ~4e-5 m/s at 5e-4 s
 * in stance: of the order of vs), which is why the law is evaluated at
 * the end state and not through the step's Jacobian.
 *
 * Every number of the law comes from law.h. */

/* The slope of the friction row [N s/m] at slip v with normal force Nf. */
static double friction_slope(const wb_contact *c, double v, double Nf)
{
    double dmu;
    const double mu = wb_law_friction_coef(c, v, &dmu);
    if (v == 0.0) return dmu * Nf;
    const double secant = mu / v;
    return (dmu < 0.0 && dmu <= 0.5 * secant) ? dmu * Nf : secant * Nf;
}

/* The velocity of leg i's material point at arm from its centre of mass
 * (dBodyGetPointVel with the step-start lever arm): J v. */
static void arm_vel(ode_eng *E, int i, const double arm[3], double v[3])
{
    const dReal *lv = dBodyGetLinearVel(E->body[i]), *w = dBodyGetAngularVel(E->body[i]);
    v[0] = lv[0] + w[1] * arm[2] - w[2] * arm[1];
    v[1] = lv[1] + w[2] * arm[0] - w[0] * arm[2];
    v[2] = lv[2] + w[0] * arm[1] - w[1] * arm[0];
}

/* Builds foot i's contact joint from its row (see the block above). */
static void implicit_joint(ode_eng *E, int i, double h, double bound)
{
    const ode_row *R = &E->row[i];
    dContact ct;
    memset(&ct, 0, sizeof ct);
    ct.geom.depth = R->cg.depth;
    for (int k = 0; k < 3; ++k) {
        ct.geom.pos[k] = R->cg.point[k];
        ct.geom.normal[k] = R->cg.normal[k];
    }
    ct.geom.g1 = E->foot[i];
    ct.geom.g2 = E->ground;
    ct.surface.mode = dContactSoftERP | dContactSoftCFM | dContactMu2 | dContactFDir1;
    /* normal: cfm = 1/(h kp + kd), c = a cfm */
    ct.surface.soft_cfm = 1.0 / R->b;
    if (R->a >= 0.0 && R->kp > 0.0) {
        ct.surface.soft_erp = h * R->kp / R->b;
        ct.geom.depth = R->a / R->kp;
    } else {
        ct.surface.mode |= dContactMotionN;
        ct.surface.soft_erp = 0.0;
        ct.geom.depth = 0.0;
        ct.surface.motionN = R->a / R->b;
    }
    /* friction along +X only */
    ct.fdir1[0] = 1.0;
    ct.surface.mu2 = 0.0;
    if (R->fs < 0.0) {
        ct.surface.mode |= dContactSlip1 | dContactMotion1;
        if (bound < 0.0) { /* |lambda_f| <= mus lambda_N through findex */
            ct.surface.mode |= dContactApprox1_1;
            ct.surface.mu = E->d.contact.mus;
        } else { /* a repair: the bound as a force [N] */
            ct.surface.mu = bound;
        }
        ct.surface.slip1 = -1.0 / R->fs;
        ct.surface.motion1 = R->vlin + ct.surface.slip1 * R->f0;
    } else {
        ct.surface.mu = 0.0; /* no slope, no friction row */
    }
    dJointID j = dJointCreateContact(E->world, E->contacts, &ct);
    dJointAttach(j, E->body[i], 0);
    memset(&E->fb[i][0], 0, sizeof E->fb[i][0]);
    dJointSetFeedback(j, &E->fb[i][0]);
}

/* The bodies' state, to put back between passes. */
typedef struct body_state {
    dReal pos[2][3], quat[2][4], lvel[2][3], avel[2][3];
    double theta[2];
} body_state;

static void save_bodies(const ode_eng *E, body_state *s)
{
    for (int i = 0; i < 2; ++i) {
        memcpy(s->pos[i], dBodyGetPosition(E->body[i]), sizeof s->pos[i]);
        memcpy(s->quat[i], dBodyGetQuaternion(E->body[i]), sizeof s->quat[i]);
        memcpy(s->lvel[i], dBodyGetLinearVel(E->body[i]), sizeof s->lvel[i]);
        memcpy(s->avel[i], dBodyGetAngularVel(E->body[i]), sizeof s->avel[i]);
        s->theta[i] = E->theta[i];
    }
}

static void restore_bodies(ode_eng *E, const body_state *s)
{
    for (int i = 0; i < 2; ++i) {
        dBodySetPosition(E->body[i], s->pos[i][0], s->pos[i][1], s->pos[i][2]);
        dBodySetQuaternion(E->body[i], s->quat[i]);
        dBodySetLinearVel(E->body[i], s->lvel[i][0], s->lvel[i][1], s->lvel[i][2]);
        dBodySetAngularVel(E->body[i], s->avel[i][0], s->avel[i][1], s->avel[i][2]);
        E->theta[i] = s->theta[i];
    }
}

/* The law at foot i now (after a solve): penetration, rate, slip and the
 * normal force with its partials; 0 without contact. */
static double law_now(ode_eng *E, int i, double *delta, double *rate, double *vt, double *Kt, double *Ct)
{
    static const wb_roles loaded = {.role = {WB_STANCE, WB_STANCE}};
    wb_foot_force ff;
    *Kt = *Ct = 0.0;
    const int in = ode_forced_law(E, &loaded, i, &ff, NULL, NULL);
    *delta = ff.delta;
    *rate = ff.delta_dot;
    *vt = ff.vt;
    return in ? wb_law_normal(&E->d.contact, *delta, *rate, Kt, Ct) : 0.0;
}

/* Most re-solves of one step that repair its friction bound. */
enum { MAX_REPAIRS = 8 };

/* Solves the step with the rows as they are, from the bodies' state s0,
 * and reads back what the rows carried.  ODE's Dantzig solver fixes the
 * Approx1 bound mus lambda_N when it first reaches a friction row, from
 * the normal forces of the problem solved so far without friction
 * (lcp.cpp, hit_first_friction_index), and the normal force moves on as
 * the friction enters: |lambda_f| can pass mus lambda_N (measured: 5x at
 * a foot unloading to 0.06 N) or stop short of it.  Where the friction is
 * not the row's force clamped to +-mus lambda_N, the step is solved again
 * from s0 with the bound given as a force, mus lambda_N of the last solve,
 * until they agree to 1e-10 mus lambda_N. */
static void solve_rows(ode_eng *E, double h, const body_state *s0)
{
    double bound[2] = {-1.0, -1.0}; /* < 0: findex */
    const double mus = E->d.contact.mus;
    for (int rep = 0;; ++rep) {
        dJointGroupEmpty(E->contacts);
        for (int i = 0; i < 2; ++i)
            if (E->row[i].on) implicit_joint(E, i, h, bound[i]);
        ode_world_step(E, h);
        E->implicit_solves++;
        int bad = 0;
        for (int i = 0; i < 2; ++i) {
            ode_row *R = &E->row[i];
            if (!R->on) continue;
            R->lamN = E->fb[i][0].f1[1];
            R->lamf = E->fb[i][0].f1[0];
            double v[3];
            arm_vel(E, i, R->arm, v);
            R->r_row = -v[1];
            R->v_row = v[0];
            /* Coulomb at the solved normal force: the row's force, clamped
             * to +-mus lambda_N (no row: no friction) */
            const double cap = fmax(mus * R->lamN, 0.0);
            const double want = R->fs < 0.0 ? fmin(fmax(R->f0 + R->fs * (R->v_row - R->vlin), -cap), cap) : 0.0;
            if (fabs(R->lamf - want) > 1e-10 * cap + 1e-12) {
                bound[i] = cap;
                bad = 1;
            }
        }
        if (!bad || rep == MAX_REPAIRS) {
            if (bad) E->bound_unrepaired++;
            return;
        }
        E->repairs++;
        restore_bodies(E, s0);
    }
}

/* One step of ode-implicit: the rows, the solve(s), the read-back. */
void ode_implicit_step(ode_eng *E, const wb_roles *roles, double h)
{
    const wb_contact *c = &E->d.contact;
    const double th = E->th_w;
    int any = 0;
    for (int i = 0; i < 2; ++i) {
        ode_row *R = &E->row[i];
        memset(R, 0, sizeof *R);
        wb_foot_force ff;
        if (!ode_forced_law(E, roles, i, &ff, &R->cg, NULL) || !(ff.N > 0.0)) continue;
        double Kt, Ct;
        R->N0 = wb_law_normal(c, ff.delta, ff.delta_dot, &Kt, &Ct);
        const dReal *com = dBodyGetPosition(E->body[i]);
        for (int k = 0; k < 3; ++k) R->arm[k] = R->cg.point[k] - com[k];
        R->S = h * Kt + Ct;
        R->kp = th * Kt;
        R->b = th * R->S;
        R->a = R->N0 - th * Ct * ff.delta_dot;
        const double Nf = fmax(0.0, R->a + R->b * ff.delta_dot); /* N0 + theta Kt h r */
        R->vlin = ff.vt;
        R->f0 = wb_law_friction_coef(c, ff.vt, NULL) * Nf;
        R->fs = friction_slope(c, ff.vt, Nf);
        R->on = 1;
        any = 1;
    }
    if (!any) { /* nothing to solve with the dynamics */
        dJointGroupEmpty(E->contacts);
        ode_world_step(E, h);
        return;
    }
    body_state s0;
    save_bodies(E, &s0);
    E->implicit_steps++;
    for (int pass = 1;; ++pass) {
        solve_rows(E, h, &s0);
        if (E->passes == 1) break;
        /* the law at the end of this solve, and Newton's next rows */
        for (int i = 0; i < 2; ++i) E->theta[i] = ode_leg_angle(E, i);
        double resid = 0.0;
        ode_row next[2];
        for (int i = 0; i < 2; ++i) {
            ode_row *R = &E->row[i];
            next[i] = *R;
            if (!R->on) continue;
            double de, re, ve, Kt, Ct;
            const double Ne = law_now(E, i, &de, &re, &ve, &Kt, &Ct);
            const double tN = (1.0 - th) * R->N0 + th * Ne;
            const double tf = wb_law_friction_coef(c, ve, NULL) * R->lamN;
            const double scale = fmax(fmax(R->lamN, tN), 1e-12);
            resid = fmax(resid, fmax(fabs(R->lamN - tN), fabs(R->lamf - tf)) / scale);
            ode_row *X = &next[i];
            if (Kt > 0.0 || Ct > 0.0) { /* else the law is 0 there: keep the last slopes */
                X->S = h * Kt + Ct;
                X->kp = th * Kt;
            }
            X->b = th * X->S;
            X->a = (1.0 - th) * R->N0 + th * (Ne - X->S * R->r_row);
            X->vlin = R->v_row;
            X->f0 = tf;
            X->fs = friction_slope(c, ve, R->lamN);
        }
        if (resid <= E->pass_tol || pass == E->passes) {
            E->residual_max = fmax(E->residual_max, resid);
            if (resid > E->pass_tol) E->unconverged++;
            break;
        }
        restore_bodies(E, &s0);
        E->row[0] = next[0];
        E->row[1] = next[1];
    }
}

/* What ode-implicit's rows carried (dJointFeedback), with the geometry of
 * the step's end. */
void ode_implicit_readback(ode_eng *E)
{
    for (int i = 0; i < 2; ++i) {
        E->theta[i] = ode_leg_angle(E, i);
        const ode_row *R = &E->row[i];
        wb_foot_force *a = &E->applied[i];
        double Kt, Ct;
        law_now(E, i, &a->delta, &a->delta_dot, &a->vt, &Kt, &Ct);
        /* a row the clamp left at 0 (the linearized law would pull) is no
         * contact: the law's N > 0 is what makes one */
        const int carried = R->on && R->lamN > 0.0;
        a->N = carried ? R->lamN : 0.0;
        a->f = carried ? R->lamf : 0.0;
        a->contacts = carried;
        if (carried) {
            a->cop[0] = R->cg.point[0];
            a->cop[1] = R->cg.point[1];
        } else {
            static const wb_roles unloaded = {.role = {WB_SWING, WB_SWING}};
            wb_foot_force ff;
            ode_forced_law(E, &unloaded, i, &ff, NULL, NULL); /* the free foot's lowest point */
            a->cop[0] = ff.cop[0];
            a->cop[1] = ff.cop[1];
        }
        E->rate_after[i] = R->on ? R->r_row : 0.0;
    }
}

