// walkbench — the Bullet walker's implicit modes (bullet-implicit,
// bullet-mb-implicit): the law in Bullet's own contact rows.
//
// The law goes into Bullet's own contact rows, one normal and one friction
// row per loaded foot, and Bullet's solver solves them with the dynamics
// (the hinge, the multibody's joints).  solveImplicit runs inside the
// world's solveConstraints (a subclass of each world), that is after the
// step's collision detection and before its constraint solve
// (btDiscreteDynamicsWorld::internalSingleStepSimulation:
// performDiscreteCollisionDetection, then solveConstraints).  Each loaded
// foot in the ground keeps exactly one manifold point, overwritten with
// the core's contact (the deepest point p, normal +Y, distance -delta);
// every other foot's manifold is emptied, so no row of Bullet's own
// contact remains.
//
// What Bullet 3.24 does with a manifold point (BulletDynamics/
// ConstraintSolver/btSequentialImpulseConstraintSolver.cpp, "SI" below,
// and Featherstone/btMultiBodyConstraintSolver.cpp, "MB"):
//
//  normal row (SI setupContactConstraint: 825-830, 846, 873, 957, 975;
//  MB setupMultiBodyContactConstraint: 543-548, 565, 707, 803, 836): with
//  BT_CONTACT_FLAG_HAS_CONTACT_CFM|_ERP, cfm = cp.m_contactCFM and erp =
//  cp.m_contactERP, then cfm *= 1/h; the row's diagonal is
//  D = 1/(J M^-1 J^T + cfm/h), its rhs D (erp/h (-distance) - J v*) for
//  distance <= 0 (v* the velocity with the step's external forces, the
//  linear slop is 0), its m_cfm = (cfm/h) D, lower limit 0.  The
//  projected Gauss-Seidel update (SI 47-104, MB 235-316),
//  dlambda = rhs - m_cfm lambda - D J dv, is at rest when
//      J v' = erp delta / h - (cfm/h) lambda,      lambda >= 0,
//  with J v' = -rate' (the foot's velocity along the normal, whichever
//  body of the manifold it is) and lambda = N h.  So N = A + B rate' is
//      cfm = 1/B,   erp = h A / (B delta),
//  exactly, independent of D; lambda >= 0 is the law's N >= 0.
//
//  friction row, rigid bodies (SI setupFrictionConstraint, 518-607, and
//  convertContact, 1096 and 1139): with SOLVER_ENABLE_FRICTION_-
//  DIRECTION_CACHING in the solver mode and BT_CONTACT_FLAG_LATERAL_-
//  FRICTION_INITIALIZED on the point, the row runs along
//  cp.m_lateralFrictionDir1 (set to +X; no second row without
//  SOLVER_USE_2_FRICTION_DIRECTIONS, so nothing acts out of the plane),
//  with desiredVelocity = cp.m_contactMotion1 and cfmSlip =
//  cp.m_frictionCFM; its diagonal has no CFM, D = 1/(J M^-1 J^T) (577),
//  rhs = D (m_contactMotion1 - J v*) and m_cfm = cp.m_frictionCFM, NOT
//  scaled by h nor by D (604).  At rest
//      J v' = m_contactMotion1 - (m_frictionCFM / D) lambda_f,
//  |lambda_f| <= m_combinedFriction lambda_n of the same iteration
//  (solveSingleIteration, 1662-1667: the bound is the friction
//  coefficient times the normal row's current impulse, so the friction
//  is bounded by mu_s times the solved N, not the step's start N).  With
//  J v' = sigma vt', sigma = +-1 the direction's sign seen from the foot,
//  and the foot's friction f = sigma lambda_f / h, f = a + b vt' is
//      c = -1/(h b),   m_contactMotion1 = -sigma a / b,
//      m_frictionCFM = c D,
//  D computed here from the lines Bullet uses (566-577):
//  1/D = 1/m + n . ((I^-1 (r x n) * angular factor) x r).
//  Two things of Bullet's iteration keep it from that rest point, and
//  the solver is a subclass (ImplicitSolver, below) that corrects them
//  without moving it: (1) with no CFM in the diagonal, the update
//  dlambda = rhs - m_cfm lambda - D J dv diverges once m_cfm = c D > 1,
//  which the law's kinetic-branch slope reaches (c D = 1.2-2.5 at a heel
//  strike's slip: the foot slid on and the walker fell), so the row gets
//  the diagonal 1/(J M^-1 J^T + c) and m_cfm = c times it, like a normal
//  row; (2) a friction row is swept only while its normal impulse is
//  positive (1664), so one whose normal impulse fell to zero later kept
//  its impulse (0.17 N of friction at N = 0 at lift-off): after each
//  sweep it is projected onto its zero bound.
//
//  friction row, multibody: MB never reads desiredVelocity nor cfmSlip
//  (setupMultiBodyContactConstraint takes them, 501, and uses
//  infoGlobal.m_frictionCFM and a zero target instead, 533-536 and
//  786-793), and convertMultiBodyContact overwrites m_lateralFrictionDir1
//  with btPlaneSpace1 of the normal (1335), -X for the normal +Y.  So
//  the multibody solver is the same subclass, of Bullet's multibody
//  solver, which after Bullet has built the rows rebuilds a flagged
//  point's friction row to rest at J v' = m_contactMotion1 - m_frictionCFM lambda_f
//  (m_frictionCFM = c, a velocity per impulse: the adapter cannot know
//  the multibody's D), with the diagonal 1/(J M^-1 J^T + c), and projects
//  it onto its bound as the rigid one.  The direction stays Bullet's
//  (sigma accounts for it).
//
// The linearized law (every number from core/'s law.h: wb_law_eval_at, the
// law with its Jacobian, at the state wb_forced_law reads from the bodies):
//
//  pass 0, about the step's start (delta, rate, vt), h the step:
//      N = N0 + theta [Kt h rate' + Ct (rate' - rate)]
//        -> B = theta (Kt h + Ct),  A = N0 - theta Ct rate,
//      Kt = dN/ddelta, Ct = dN/drate from wb_law_eval_at;
//      f = f0 + F' (vt' - vt), f0 = mu(vt) Nf, F' = slope(vt) Nf
//        -> b = F',  a = f0 - F' vt,
//      Nf the predicted normal force N0 + theta Kt h rate (>= 0).
//  pass k >= 1 (passes > 1), about the end-of-step state of pass k - 1:
//  the bodies' velocities go back to the step's start, the end pose is
//  Bullet's own integration of the solved velocities
//  (predictIntegratedTransform, stepPositionsMultiDof), the law there
//  gives Ne, Kte, Cte and mu(vte); u, w are the rows' rate and slip
//  velocity at the solved velocities:
//      N = (1 - theta) N0 + theta [Ne + (Kte h + Cte)(rate' - u)]
//      f = mu(vte) Nc + slope(vte) Nc (vt' - w),  Nc the solved N,
//  so that at a fixed point N = (1 - theta) N0 + theta N(end) and
//  f = mu(vt end) N: with theta = 1, the law at the end of the step.
//  The passes stop when the solved forces equal that to passTol.
//
//  slope(v): the tangent dmu/dv where it is at least half as steep as the
//  secant mu(v)/v, else the secant -- near |v| = vs the tangent vanishes
//  and on the Stribeck branch (vs < |v| < vd) it has the wrong sign; the
//  secant is negative wherever v != 0, so the friction row is always a
//  damper (c > 0).

#include "bullet_internal.h"

#include <cmath>
#include <cstring>

namespace bta {

namespace {

constexpr double kMinB = 1e-9; // N s/m: a row's smallest slope

// The friction slope dF/dvt / N at the state e (wb_law_eval_at) of slip v.
double friction_slope(double v, const wb_law_eval &e)
{
    if (v == 0.0) return e.dmu_dvt;
    const double sec = e.mu / v;
    return e.dmu_dvt <= 0.5 * sec ? e.dmu_dvt : sec;
}

// A probe (adapter.h) over given poses: the law at the end-of-step state,
// before Bullet has moved the bodies there.
struct PoseProbe {
    const Engine *E;
    Pose P[2];
    static int contact(const void *pp, int i, wb_ground_contact *gc)
    {
        const PoseProbe *p = static_cast<const PoseProbe *>(pp);
        return wb_foot_ground_contact(&p->E->d, i, p->P[i].com, p->P[i].R, 0, gc) == 1;
    }
    static void pointVel(const void *pp, int i, const double x[3], double v[3])
    {
        point_vel(static_cast<const PoseProbe *>(pp)->P[i], x, v);
    }
};

} // namespace

btPersistentManifold *Engine::footManifold(int i, double *sA) const
{
    btDispatcher *disp = world->getDispatcher();
    for (int k = 0; k < disp->getNumManifolds(); ++k) {
        btPersistentManifold *m = disp->getManifoldByIndexInternal(k);
        if (m->getBody0() == legObject(i) && m->getBody1() == ground.get()) {
            *sA = 1;
            return m;
        }
        if (m->getBody1() == legObject(i) && m->getBody0() == ground.get()) {
            *sA = -1;
            return m;
        }
    }
    return nullptr;
}

// Writes row r's relations into its manifold point.
void Engine::writeRow(const Row &r, double h) const
{
    btManifoldPoint &cp = *r.cp;
    const double B = std::fmax(r.B, kMinB);
    cp.m_contactPointFlags = BT_CONTACT_FLAG_HAS_CONTACT_CFM | BT_CONTACT_FLAG_HAS_CONTACT_ERP |
                             BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
    cp.m_contactCFM = 1.0 / B;
    cp.m_contactERP = h * r.A / (B * r.delta);
    if (r.Nf > 0 && r.b < 0) {
        const double c = -1.0 / (h * r.b);
        cp.m_contactMotion1 = -r.sigma * r.a / r.b;
        cp.m_frictionCFM = multibody ? c : c * r.D;
        cp.m_combinedFriction = d.contact.mus;
    } else { // no friction: a zero bound
        cp.m_contactMotion1 = 0;
        cp.m_frictionCFM = multibody ? 1.0 : r.D;
        cp.m_combinedFriction = 0;
    }
}

// Pass 0: the rows of every loaded foot in the ground, linearized at the
// step's start; the other feet's manifolds emptied.
void Engine::startRows(double h, const btContactSolverInfo &si)
{
    for (int i = 0; i < 2; ++i) {
        Row &r = row[i];
        r = Row{};
        double sA = 1;
        btPersistentManifold *m = footManifold(i, &sA);
        wb_ground_contact gc;
        wb_foot_force ff;
        // the law acts: contact enabled, the foot loaded and in the ground
        const bool loaded = forcedLaw(roles, i, ff, &gc, nullptr) && gc.depth > 0;
        if (loaded && (!m || m->getNumContacts() == 0)) ++missed; // Bullet saw no contact
        if (!m) continue;
        if (!loaded || m->getNumContacts() == 0) {
            m->clearManifold();
            continue;
        }
        // one point: the deepest
        int keep = 0;
        for (int p = 1; p < m->getNumContacts(); ++p)
            if (m->getContactPoint(p).getDistance() < m->getContactPoint(keep).getDistance()) keep = p;
        while (m->getNumContacts() > 1) { // removeContactPoint moves the last point into the gap
            const int last = m->getNumContacts() - 1;
            if (last == keep) {
                m->removeContactPoint(0);
                keep = 0;
            } else {
                m->removeContactPoint(last);
            }
        }
        btManifoldPoint &cp = m->getContactPoint(0);
        const btVector3 P(gc.point[0], gc.point[1], gc.point[2]);
        const btVector3 n(gc.normal[0], gc.normal[1], gc.normal[2]);
        const btVector3 S = P + n * gc.depth; // on the ground
        cp.m_normalWorldOnB = sA * n;         // from B towards A
        cp.m_positionWorldOnA = sA > 0 ? P : S;
        cp.m_positionWorldOnB = sA > 0 ? S : P;
        cp.m_distance1 = -gc.depth;
        cp.m_combinedRestitution = 0;
        cp.m_combinedRollingFriction = 0;
        cp.m_combinedSpinningFriction = 0;
        cp.m_appliedImpulseLateral2 = 0;
        btVector3 dir1(1, 0, 0), dir2(0, 0, 1);
        if (multibody) btPlaneSpace1(cp.m_normalWorldOnB, dir1, dir2); // as convertMultiBodyContact does
        cp.m_lateralFrictionDir1 = dir1;
        cp.m_lateralFrictionDir2 = dir2;
        r.on = true;
        r.cp = &cp;
        r.sA = sA;
        r.sigma = sA * dir1.x();
        std::memcpy(r.p, gc.point, sizeof r.p);
        r.delta = gc.depth;
        if (!multibody) r.D = legs->friction_diag(i, dir1, r.p, si.m_sor);
        wb_law_eval e;
        wb_law_eval_at(&d.contact, gc.depth, ff.delta_dot, ff.vt, &e);
        const double Kt = e.dN_ddelta, Ct = e.dN_drate;
        r.rate = ff.delta_dot;
        r.vt = ff.vt;
        r.Nn = e.N;
        r.B = lawTheta * (Kt * h + Ct);
        r.A = r.Nn - lawTheta * Ct * ff.delta_dot;
        r.Nf = std::fmax(0.0, r.Nn + lawTheta * Kt * h * ff.delta_dot);
        const double F1 = friction_slope(ff.vt, e) * r.Nf;
        r.b = F1;
        r.a = e.mu * r.Nf - F1 * ff.vt;
        writeRow(r, h);
    }
}

// The end-of-step state of the solved velocities: each foot's contact
// there (the legs not moved: Bullet integrates them after the solve).
void Engine::endState(double h, wb_ground_contact gc[2], wb_foot_force ff[2], int in[2])
{
    PoseProbe pp;
    pp.E = this;
    legs->predict(h, pp.P);
    double th[2], q[4];
    for (int i = 0; i < 2; ++i) th[i] = wb_unwrap_angle(std::atan2(pp.P[i].R[3], pp.P[i].R[0]), theta[i]);
    stateQ(pp.P[0], th, q);
    const wb_leg_probe probe = {PoseProbe::contact, PoseProbe::pointVel, &pp};
    for (int i = 0; i < 2; ++i) in[i] = wb_forced_law(&d, roles, i, q, &probe, &ff[i], &gc[i], nullptr);
}

// Pass k >= 1: the rows re-linearized at the end state of the last solve.
// Returns how far the last solve's forces were from the law there
// (relative to max(N, 1 N)).
double Engine::relinearize(double h)
{
    wb_ground_contact gc[2];
    wb_foot_force ff[2];
    int in[2];
    endState(h, gc, ff, in);
    double worst = 0;
    for (int i = 0; i < 2; ++i) {
        Row &r = row[i];
        if (!r.on) continue;
        const double Nc = r.cp->m_appliedImpulse / h;
        const double fc = r.sigma * r.cp->m_appliedImpulseLateral1 / h;
        double u[3];
        pointVel(i, r.p, u); // the rows' velocities now: start pose, solved velocities
        const double rate = -u[1], w = u[0];
        wb_law_eval e; // the law at the end state (no force out of the ground)
        wb_law_eval_at(&d.contact, in[i] ? gc[i].depth : 0.0, ff[i].delta_dot, ff[i].vt, &e);
        const double Kt = e.dN_ddelta, Ct = e.dN_drate, Ne = e.N;
        const double slope = friction_slope(ff[i].vt, e);
        const double Nt = (1 - lawTheta) * r.Nn + lawTheta * Ne, ft = e.mu * Nc;
        const double scale = std::fmax(Nt, 1.0);
        worst = std::fmax(worst, std::fmax(std::fabs(Nc - Nt), std::fabs(fc - ft)) / scale);
        r.B = lawTheta * (Kt * h + Ct);
        r.A = Nt - r.B * rate;
        r.Nf = Nc;
        r.b = slope * Nc;
        r.a = ft - r.b * w;
        writeRow(r, h);
    }
    return worst;
}

// The step's constraint solve with the law in the rows: `solve` is the
// world's own solveConstraints.
template <class Solve> void Engine::solveImplicit(btContactSolverInfo &si, Solve solve)
{
    const double h = si.m_timeStep;
    startRows(h, si);
    const bool any = row[0].on || row[1].on;
    // the velocities at the step's start, for the passes after the first
    if (passes > 1 && any) legs->keep_velocities();
    solve(si);
    ++solves;
    lastResidual = 0;
    for (int k = 1; k < passes && any; ++k) {
        lastResidual = relinearize(h);
        if (lastResidual <= passTol) break;
        legs->restore_velocities();
        solve(si);
        ++solves;
    }
    worstResidual = std::fmax(worstResidual, lastResidual);
    ++steps;
    for (int i = 0; i < 2; ++i) { // for the tests: the rows' velocities at the solution
        if (!row[i].on) continue;
        double u[3];
        pointVel(i, row[i].p, u);
        row[i].rate1 = -u[1];
        row[i].vt1 = u[0];
    }
}

// After an implicit step: the forces the rows carried, and the state
// the law sees now (the end of the step).
void Engine::readImplicit(double h)
{
    for (int i = 0; i < 2; ++i) forcedLaw(roles, i, applied[i], nullptr, nullptr); // N, f: read back
    readNative(h);
}

namespace {

// A world whose constraint solve carries the law.
template <class World> struct ImplicitWorld : World {
    Engine *E;
    template <class... Args>
    explicit ImplicitWorld(Engine *e, Args... args) : World(args...), E(e)
    {
    }
    void solveConstraints(btContactSolverInfo &si) override
    {
        E->solveImplicit(si, [this](btContactSolverInfo &s) { World::solveConstraints(s); });
    }
};

// A friction row that rests at J v' = target - c lambda, given as Bullet
// builds one (diagonal D0 = 1/(J M^-1 J^T) > 0, rhs = D0 (target - J v*)),
// made a proper Gauss-Seidel row: its diagonal 1/(J M^-1 J^T + c), as the
// normal row's (setupContactConstraint puts its CFM there, 873).  Bullet's
// own friction row keeps D0 and m_cfm = c D0 (setupFrictionConstraint, 577
// and 604): its update lambda += rhs - m_cfm lambda - D0 J dv then diverges
// once c D0 > 1 -- on the kinetic branch, where the law's secant slope is a
// few 100 N s/m, c D0 reaches 1.2-2.5.  The rest point is the same.
template <class Row> void condition_friction_row(Row &c, double compliance, double target_rhs)
{
    const double D = 1.0 / (1.0 / c.m_jacDiagABInv + compliance);
    c.m_rhs = D * target_rhs; // D (target - J v*)
    c.m_jacDiagABInv = D;
    c.m_cfm = compliance * D;
}

// Whether a contact point's relations are the adapter's (startRows flags it).
inline bool flagged(const void *cp)
{
    return cp && (static_cast<const btManifoldPoint *>(cp)->m_contactPointFlags &
                  BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED);
}

// The solver rows of Bullet's solver Base (btSolverConstraint, or the
// multibody's btMultiBodySolverConstraint).
template <class Base> struct SolverRows;
template <> struct SolverRows<btSequentialImpulseConstraintSolver> {
    using type = btSolverConstraint;
};
template <> struct SolverRows<btMultiBodyConstraintSolver> {
    using type = btMultiBodySolverConstraint;
};

// Bullet's solver Base, its friction rows of flagged points completed and
// held to their bound -- written once for the rigid bodies' solver
// (btSequentialImpulseConstraintSolver) and the multibody's
// (btMultiBodyConstraintSolver); what differs between them is the five
// accessors below, specialized for each.
//
// The rigid bodies' friction row already carries the adapter's relation
// (from m_contactMotion1 and m_frictionCFM, convertContact's cached
// branch): it is only conditioned.  The multibody's does not: Bullet 3.24's
// never reads a flagged point's m_contactMotion1 and m_frictionCFM (see the
// comment block at the top of this file), and builds the row with
// rhs = D0 (0 - J v*) and m_cfm = (infoGlobal.m_frictionCFM / h) D0 = 0;
// it is made to rest at J v' = m_contactMotion1 - m_frictionCFM lambda
// (m_frictionCFM there a velocity per impulse: the adapter cannot know the
// multibody's D0).
//
// Bullet sweeps a friction row only while its normal row's impulse is
// positive (SI solveSingleIteration, 1662-1664; MB, 183-185): a row whose
// normal impulse fell to zero in a later sweep keeps the friction impulse it
// had, and the foot gets friction without a normal force (0.17 N measured
// on Table I at lift-off).  After each sweep such a row is projected onto
// its bound, mu times zero.
template <class Base> struct ImplicitSolver : Base {
    using RowT = typename SolverRows<Base>::type;

    // The friction rows, a friction row's normal row and the contact point
    // it was built from, its relation (the compliance c and the target
    // rhs / D0 of its rest J v' = target - c lambda) from Bullet's row of
    // diagonal D0 and the point cp, and one Gauss-Seidel update of it.
    btAlignedObjectArray<RowT> &frictionRows();
    const RowT &normalRow(const RowT &c);
    const void *contactPoint(const RowT &c);
    void relation(const RowT &c, const btManifoldPoint &cp, double D0, double &compliance, double &target) const;
    void resolve(RowT &c);

    void convertContacts(btPersistentManifold **manifolds, int n, const btContactSolverInfo &si) override
    {
        Base::convertContacts(manifolds, n, si);
        btAlignedObjectArray<RowT> &rows = frictionRows();
        for (int k = 0; k < rows.size(); ++k) {
            RowT &c = rows[k];
            const void *cp = contactPoint(c);
            const double D0 = c.m_jacDiagABInv;
            if (!flagged(cp) || !(D0 > 0)) continue; // not the adapter's, or a row Bullet disabled (singular)
            double compliance, target;
            relation(c, *static_cast<const btManifoldPoint *>(cp), D0, compliance, target);
            condition_friction_row(c, compliance, target);
        }
    }

    btScalar solveSingleIteration(int iteration, btCollisionObject **bodies, int numBodies,
                                  btPersistentManifold **manifolds, int numManifolds, btTypedConstraint **constraints,
                                  int numConstraints, const btContactSolverInfo &si, btIDebugDraw *draw) override
    {
        const btScalar r = Base::solveSingleIteration(iteration, bodies, numBodies, manifolds, numManifolds,
                                                      constraints, numConstraints, si, draw);
        btAlignedObjectArray<RowT> &rows = frictionRows();
        for (int k = 0; k < rows.size(); ++k) {
            RowT &c = rows[k];
            if (!flagged(contactPoint(c)) || normalRow(c).m_appliedImpulse > 0 || c.m_appliedImpulse == 0) continue;
            c.m_lowerLimit = c.m_upperLimit = 0;
            resolve(c);
        }
        return r;
    }
};

using RigidSolver = ImplicitSolver<btSequentialImpulseConstraintSolver>;
using MultiBodySolver = ImplicitSolver<btMultiBodyConstraintSolver>;

// The rigid bodies' rows: the point is the normal row's (a friction row of
// Bullet's solver keeps none), the relation Bullet's own row's.
template <> btAlignedObjectArray<btSolverConstraint> &RigidSolver::frictionRows()
{
    return this->m_tmpSolverContactFrictionConstraintPool;
}
template <> const btSolverConstraint &RigidSolver::normalRow(const btSolverConstraint &c)
{
    return this->m_tmpSolverContactConstraintPool[c.m_frictionIndex];
}
template <> const void *RigidSolver::contactPoint(const btSolverConstraint &c)
{
    return normalRow(c).m_originalContactPoint;
}
template <>
void RigidSolver::relation(const btSolverConstraint &c, const btManifoldPoint &, double D0, double &compliance,
                           double &target) const
{
    compliance = c.m_cfm / D0;
    target = c.m_rhs / D0;
}
template <> void RigidSolver::resolve(btSolverConstraint &c)
{
    this->resolveSingleConstraintRowGeneric(this->m_tmpSolverBodyPool[c.m_solverBodyIdA],
                                            this->m_tmpSolverBodyPool[c.m_solverBodyIdB], c);
}

// The multibody's rows: the point is the friction row's own, the relation
// the point's (m_frictionCFM, m_contactMotion1).
template <> btAlignedObjectArray<btMultiBodySolverConstraint> &MultiBodySolver::frictionRows()
{
    return this->m_multiBodyFrictionContactConstraints;
}
template <> const btMultiBodySolverConstraint &MultiBodySolver::normalRow(const btMultiBodySolverConstraint &c)
{
    return this->m_multiBodyNormalContactConstraints[c.m_frictionIndex];
}
template <> const void *MultiBodySolver::contactPoint(const btMultiBodySolverConstraint &c)
{
    return c.m_originalContactPoint;
}
template <>
void MultiBodySolver::relation(const btMultiBodySolverConstraint &c, const btManifoldPoint &cp, double D0,
                               double &compliance, double &target) const
{
    compliance = cp.m_frictionCFM;
    target = c.m_rhs / D0 + cp.m_contactMotion1;
}
template <> void MultiBodySolver::resolve(btMultiBodySolverConstraint &c)
{
    this->resolveSingleConstraintRowGeneric(c);
}

} // namespace

void implicit_world(Engine &E)
{
    if (E.multibody) {
        auto *s = new MultiBodySolver();
        E.solver.reset(s);
        auto *w = new ImplicitWorld<btMultiBodyDynamicsWorld>(&E, E.dispatcher.get(), E.broadphase.get(), s,
                                                               E.config.get());
        E.world.reset(w);
        E.mbworld = w;
    } else {
        E.solver = std::make_unique<RigidSolver>();
        E.world = std::make_unique<ImplicitWorld<btDiscreteDynamicsWorld>>(&E, E.dispatcher.get(), E.broadphase.get(),
                                                                           E.solver.get(), E.config.get());
    }
}

} // namespace bta

