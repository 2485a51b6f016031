// walkbench — the walker in Bullet 3.24 (double precision), docs/model.md §8:
// the hooks and the tables.
//
// C++ behind the core's C engine interface: every hook runs under
// wb::guarded (engines/cxx_guard.hpp), so no exception crosses it, and no
// Bullet type leaves this folder.  Eight modes, one create for all, the
// build and the mode read from the table:
//
//   bullet-forced, bullet-native,        rigid bodies (bullet_rigid.cpp):
//   bullet-native-fixed, bullet-implicit btDiscreteDynamicsWorld, two
//       btRigidBody legs (origin at the centre of mass, the foot an
//       offset child of a btCompoundShape), a btHingeConstraint about Z at
//       the hip, planar motion by linear factor (1,1,0) and angular factor
//       (0,0,1), no deactivation, no damping;
//   bullet-mb-forced, bullet-mb-native,  a Featherstone multibody
//   bullet-mb-native-fixed,              (bullet_multibody.cpp):
//   bullet-mb-implicit
//       btMultiBodyDynamicsWorld, a fixed massless base, a planar joint for
//       leg 1 and a revolute joint for leg 2, damping zero (Bullet's
//       default is 0.04).
//
// Forced: the feet have no contact response (CF_NO_CONTACT_RESPONSE keeps
// Bullet's collision detection); in the pre-tick callback each loaded
// foot's geometry comes from the core's geometry module, the core's law
// gives N and f, and they are applied at the contact point.  The world is
// stepped one substep per call (stepSimulation(h, 0)) and the callback
// clears the forces and re-applies gravity before adding the contact
// forces, so each force acts for exactly one step: the test
// bullet_forced_impulse_is_F_h measures the momentum change against F h.
//
// Native: Bullet's own contact for loaded feet, its stiffness and damping
// re-derived from the law before every step (kp = k delta^1/2,
// kd = c delta^3/2) with setContactStiffnessAndDamping; the ground's
// stiffness is effectively infinite (stiffnesses combine in series), its
// damping zero (dampings add) and its friction 1 (frictions multiply), so
// the foot's values are the ones used.  The forces are read back after the
// step from the manifold points' applied impulses divided by h.
//
// Native-fixed: the native contact, setContactStiffnessAndDamping(kp, kd)
// called once on each leg at creation (Bullet copies the values into every
// manifold point it makes); only the response switch follows the roles
// (parameters kp, kd; default: the law linearized at the static
// penetration, wb_native_fixed_spring).  Its snippet: bullet_snippets.cpp.
//
// Implicit: the law linearized into Bullet's own contact rows (normal and
// friction), solved by its constraint solver with the dynamics, read back as
// the native modes' are (bullet_implicit.cpp, where the derivation is).
//
// The fault hook: Bullet running out of memory (bullet_engine.h says what is
// simulated and why it is Bullet's own failure).

#include "bullet_internal.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <new>
#include <stdexcept>

using bta::Engine;

// ---- the allocator: Bullet's failure path ------------------------------------

namespace {

// On while a hook of an engine whose fault is armed runs on this thread.
thread_local bool alloc_fails = false;

// Bullet's own allocation failing, as operator new's does.
struct OutOfMemory : std::bad_alloc {
    const char *what() const noexcept override
    {
        return "btAlignedAllocInternal: out of memory (the allocator failing, as the fault hook armed it)";
    }
};

void *bullet_alloc(size_t size)
{
    if (alloc_fails) throw OutOfMemory();
    return std::malloc(size);
}

void bullet_free(void *p)
{
    std::free(p);
}

std::once_flag allocator_once;

// Bullet's allocator, once per process: malloc and free, as Bullet's
// default (btAllocDefault, btFreeDefault), but for the switch.
void install_allocator()
{
    btAlignedAllocSetCustom(bullet_alloc, bullet_free);
}

// The switch on for a scope (off again however the scope ends).
struct AllocFails {
    AllocFails() { alloc_fails = true; }
    ~AllocFails() { alloc_fails = false; }
    AllocFails(const AllocFails &) = delete;
    AllocFails &operator=(const AllocFails &) = delete;
};

// What contactTest reports: nothing is kept (the query is made to fail).
struct NoContacts : btCollisionWorld::ContactResultCallback {
    btScalar addSingleResult(btManifoldPoint &, const btCollisionObjectWrapper *, int, int,
                             const btCollisionObjectWrapper *, int, int) override
    {
        return 0;
    }
};

} // namespace

namespace bta {

void Engine::faulted(wb_engine_call call) const
{
    if (fault != 1 + (int)call) return;
    AllocFails failing;
    for (int i = 0; i < 2; ++i) {
        NoContacts none;
        world->contactTest(legObject(i), none); // throws (bullet_engine.h)
    }
}

// ---- the walker --------------------------------------------------------------

Engine::~Engine()
{
    // reverse order of creation: the legs' bodies and joints out of the world first
    legs.reset();
    if (world && ground) world->removeRigidBody(ground.get());
}

double Engine::angle(int i) const
{
    const Pose P = pose(i);
    return wb_unwrap_angle(std::atan2(P.R[3], P.R[0]), theta[i]);
}

void Engine::pointVel(int i, const double p[3], double out[3]) const
{
    point_vel(pose(i), p, out);
}

void Engine::stateQ(const Pose &P0, const double th[2], double q[4]) const
{
    const double c = d.leg[0].c;
    // hip = com + R (0, c, 0)
    q[0] = P0.com[0] + P0.R[1] * c;
    q[1] = P0.com[1] + P0.R[4] * c;
    q[2] = th[0];
    q[3] = th[1];
}

void Engine::stateQ(double q[4]) const
{
    stateQ(pose(0), theta, q);
}

namespace {

// The probe's queries (adapter.h): the core's geometry module for the
// contact, the body's own velocity field.
int probe_contact(const void *engine, int i, wb_ground_contact *gc)
{
    const Engine *E = static_cast<const Engine *>(engine);
    const Pose P = E->pose(i);
    return wb_foot_ground_contact(&E->d, i, P.com, P.R, 0, gc) == 1;
}

void probe_point_vel(const void *engine, int i, const double p[3], double v[3])
{
    static_cast<const Engine *>(engine)->pointVel(i, p, v);
}

} // namespace

int Engine::forcedLaw(const wb_roles *r, int i, wb_foot_force &ff, wb_ground_contact *gc, double F[3]) const
{
    double q[4];
    stateQ(q);
    const wb_leg_probe probe = {probe_contact, probe_point_vel, this};
    return wb_forced_law(&d, r, i, q, &probe, &ff, gc, F);
}

bool Engine::nativeSpring(double delta, double &kp, double &kd) const
{
    if (mode == WB_MODE_NATIVE_FIXED) { // the constants, at every depth
        kp = kp0;
        kd = kd0;
        return true;
    }
    return wb_native_spring(&d.contact, delta, deltaFloor, &kp, &kd) != 0;
}

void Engine::configureLeg(btCollisionObject *o) const
{
    o->setFriction(d.contact.mud);
    o->setRestitution(0.0);
    o->setRollingFriction(0.0);
    o->setActivationState(DISABLE_DEACTIVATION);
    if (mode == WB_MODE_FORCED)
        o->setCollisionFlags(o->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE);
    if (mode == WB_MODE_NATIVE_FIXED) o->setContactStiffnessAndDamping(kp0, kd0); // once
}

// Pre-tick (forced modes): clear what Bullet accumulated, gravity back,
// the law's contact forces on top.
void Engine::preTick()
{
    legs->weight_only(world->getGravity());
    for (int i = 0; i < 2; ++i) {
        wb_ground_contact gc;
        double F[3];
        if (!forcedLaw(roles, i, applied[i], &gc, F)) continue;
        const Pose P = pose(i);
        const btVector3 f(F[0], F[1], F[2]);
        const btVector3 r(gc.point[0] - P.com[0], gc.point[1] - P.com[1], gc.point[2] - P.com[2]);
        legs->add_force(i, f, r);
    }
}

// Before a native step: contact response for loaded feet only, with the
// law linearized at each foot's penetration (the law's record of the
// foot: at its contact point when in the ground, else its clearance).
void Engine::prepareNative(double h)
{
    (void)h;
    for (int i = 0; i < 2; ++i) {
        forcedLaw(roles, i, applied[i], nullptr, nullptr); // N, f: read back after the step
        btCollisionObject *o = legObject(i);
        double kp, kd;
        const bool spring = nativeSpring(applied[i].delta, kp, kd);
        const bool respond = spring && d.contact.enabled && wb_roles_loaded(roles, i);
        o->setCollisionFlags(respond ? (o->getCollisionFlags() & ~btCollisionObject::CF_NO_CONTACT_RESPONSE)
                                     : (o->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE));
        // Bullet copies the stiffness into each manifold point it makes,
        // responding or not (native-fixed: set once, at creation)
        if (spring && mode != WB_MODE_NATIVE_FIXED) o->setContactStiffnessAndDamping(kp, kd);
    }
}

// After a native step: the forces the contacts applied, from the
// manifold points' impulses.
void Engine::readNative(double h)
{
    double F[2][2] = {{0, 0}, {0, 0}}, W[2][2] = {{0, 0}, {0, 0}};
    int n[2] = {0, 0};
    btDispatcher *disp = world->getDispatcher();
    for (int k = 0; k < disp->getNumManifolds(); ++k) {
        btPersistentManifold *m = disp->getManifoldByIndexInternal(k);
        for (int i = 0; i < 2; ++i) {
            double sign = 0;
            if (m->getBody0() == legObject(i)) sign = 1;
            if (m->getBody1() == legObject(i)) sign = -1;
            if (sign == 0) continue;
            for (int p = 0; p < m->getNumContacts(); ++p) {
                const btManifoldPoint &pt = m->getContactPoint(p);
                // the impulses act on body 0 along the normal on B and
                // the friction directions, on body 1 against them
                const btVector3 J = pt.m_normalWorldOnB * pt.m_appliedImpulse +
                                    pt.m_lateralFrictionDir1 * pt.m_appliedImpulseLateral1 +
                                    pt.m_lateralFrictionDir2 * pt.m_appliedImpulseLateral2;
                F[i][0] += sign * J.x() / h;
                F[i][1] += sign * J.y() / h;
                const btVector3 &at = sign > 0 ? pt.m_positionWorldOnA : pt.m_positionWorldOnB;
                W[i][0] += sign * J.y() / h * at.x();
                W[i][1] += sign * J.y() / h * at.y();
                n[i] += pt.m_appliedImpulse != 0;
            }
        }
    }
    for (int i = 0; i < 2; ++i) {
        applied[i].f = F[i][0];
        applied[i].N = F[i][1];
        applied[i].contacts = n[i];
        if (F[i][1] > 0) {
            applied[i].cop[0] = W[i][0] / F[i][1];
            applied[i].cop[1] = W[i][1] / F[i][1];
        }
    }
}

} // namespace bta

namespace {

void pre_tick(btDynamicsWorld *w, btScalar)
{
    static_cast<Engine *>(w->getWorldUserInfo())->preTick();
}

// The world and the ground, shared by the rigid and the multibody builds.
void build_world(Engine &E, int iterations)
{
    const wb_desc *d = &E.d;
    E.config = std::make_unique<btDefaultCollisionConfiguration>();
    E.dispatcher = std::make_unique<btCollisionDispatcher>(E.config.get());
    E.broadphase = std::make_unique<btDbvtBroadphase>();
    const bool implicit = E.mode == WB_MODE_IMPLICIT;
    if (implicit)
        bta::implicit_world(E);
    else if (E.multibody)
        bta::multibody_world(E);
    else
        bta::rigid_world(E);
    E.world->setGravity(btVector3(d->g * std::sin(d->gamma), -d->g * std::cos(d->gamma), 0));
    btContactSolverInfo &si = E.world->getSolverInfo();
    si.m_numIterations = iterations > 0 ? iterations : WB_BULLET_SOLVER_ITERATIONS;
    si.m_splitImpulse = false; // the law is the only position correction of a contact
    // implicit: the friction direction, target and CFM of a flagged point are
    // the adapter's (convertContact's cached branch)
    if (implicit) si.m_solverMode |= SOLVER_ENABLE_FRICTION_DIRECTION_CACHING;
    if (si.m_linearSlop != 0) throw std::logic_error("Bullet's linear slop must be 0 for the implicit rows");
    E.groundShape = std::make_unique<btStaticPlaneShape>(btVector3(0, 1, 0), 0);
    btRigidBody::btRigidBodyConstructionInfo gi(0, nullptr, E.groundShape.get());
    E.ground = std::make_unique<btRigidBody>(gi);
    E.ground->setFriction(1.0);
    E.ground->setRestitution(0.0);
    E.ground->setContactStiffnessAndDamping(BT_LARGE_FLOAT, 0.0);
    E.world->addRigidBody(E.ground.get());
    for (int i = 0; i < 2; ++i) {
        const wb_foot_def &fd = d->foot;
        if (fd.shape == WB_FOOT_CAPSULE)
            E.footShape[i] = std::make_unique<btCapsuleShapeX>(fd.radius, fd.length);
        else if (fd.shape == WB_FOOT_BOX)
            E.footShape[i] = std::make_unique<btBoxShape>(btVector3(fd.length / 2, fd.height / 2, fd.width / 2));
        else
            E.footShape[i] = std::make_unique<btSphereShape>(d->leg[i].r);
        double loc[3];
        wb_foot_centre_local(d, i, loc);
        E.legShape[i] = std::make_unique<btCompoundShape>();
        E.legShape[i]->addChildShape(btTransform(btQuaternion::getIdentity(), btVector3(loc[0], loc[1], loc[2])),
                                     E.footShape[i].get());
    }
    if (E.mode == WB_MODE_FORCED) E.world->setInternalTickCallback(pre_tick, &E, true);
}

// The parameters of every Bullet mode; native adds its spring's onset floor,
// native-fixed its spring and damper.
enum { P_DT, P_ITERATIONS, NPARAMS, P_FLOOR = NPARAMS, NPARAMS_NATIVE, P_KP = NPARAMS, P_KD, NPARAMS_FIXED };
#define BULLET_PARAMS(DT)                                                                                \
    {.name = "dt", .unit = "s", .type = WB_PARAM_REAL, .def = DT, .lo = 1e-7, .hi = 0.05, .choices = nullptr, \
     .help = "fixed time step (one substep per step)", .flags = 0, .fit_lo = 0, .fit_hi = 0},              \
    {.name = "iterations", .unit = "-", .type = WB_PARAM_INT, .def = WB_BULLET_SOLVER_ITERATIONS, .lo = 1,     \
     .hi = 100000, .choices = nullptr, .help = "the constraint solver's iterations", .flags = 0, .fit_lo = 0,  \
     .fit_hi = 0}
const wb_param_def forced_params[NPARAMS] = {BULLET_PARAMS(WB_BULLET_FORCED_DT)};
enum { P_THETA = NPARAMS, P_PASSES, P_PASS_TOL };
const wb_param_def implicit_params[] = {
    BULLET_PARAMS(WB_BULLET_IMPLICIT_DT),
    {.name = "theta", .unit = "-", .type = WB_PARAM_REAL, .def = WB_BULLET_IMPLICIT_THETA, .lo = 0.05, .hi = 1,
     .choices = nullptr,
     .help = "weight of the end of the step in the normal force (1: backward Euler, 0.5: trapezoidal)", .flags = 0, .fit_lo = 0, .fit_hi = 0},
    {.name = "passes", .unit = "-", .type = WB_PARAM_INT, .def = WB_BULLET_IMPLICIT_PASSES, .lo = 1, .hi = 50,
     .choices = nullptr,
     .help = "most solves per step: 1 linearizes the law at the step's start, more re-linearize it at the "
             "end-of-step state until the forces equal it", .flags = 0, .fit_lo = 0, .fit_hi = 0},
    {.name = "pass_tol", .unit = "-", .type = WB_PARAM_REAL, .def = WB_BULLET_IMPLICIT_PASS_TOL, .lo = 0, .hi = 1,
     .choices = nullptr,
     .help = "the passes stop when the solved forces are this close to the law at the end of the step "
             "(relative to max(N, 1 N))", .flags = 0, .fit_lo = 0, .fit_hi = 0}};
const wb_param_def native_params[NPARAMS_NATIVE] = {
    BULLET_PARAMS(WB_BULLET_NATIVE_DT),
    {.name = "delta_floor", .unit = "m", .type = WB_PARAM_REAL, .def = WB_BULLET_DELTA_FLOOR, .lo = 0.0,
     .hi = 1e-3, .choices = nullptr,
     .help = "kp, kd are the law's at max(delta, delta_floor); 0: no contact response at or above zero depth",
     .flags = 0, .fit_lo = 0, .fit_hi = 0}};
const wb_param_def native_fixed_params[NPARAMS_FIXED] = {BULLET_PARAMS(WB_BULLET_NATIVE_DT),
                                                         WB_NATIVE_FIXED_KP_PARAM, WB_NATIVE_FIXED_KD_PARAM};

} // namespace

// ---- the hooks -----------------------------------------------------------------

extern "C" {

// One create for every Bullet mode: the build is self's variant, the mode
// self's mode.
static int bta_create(const wb_engine_ops *self, const wb_desc *d, const wb_params *p, void **content,
                      wb_error *err)
{
    const char *name = self->name;
    for (int i = 0; i < 2; ++i) {
        if (!(d->leg[i].J > 0)) return wb_fail(err, WB_ERR_INPUT, "%s: a leg has J = 0; a rigid body needs J > 0", name);
        if (d->foot.shape == WB_FOOT_SPHERE && !(d->leg[i].r > 0))
            return wb_fail(err, WB_ERR_INPUT, "%s: a point foot (r = 0) has no sphere to collide", name);
    }
    if (d->M != 0)
        return wb_fail(err, WB_ERR_INPUT, "%s: a hip point mass (model.M) is not built in the 3-D engines", name);
    return wb::guarded(name, self->library, err, [&] {
        std::call_once(allocator_once, install_allocator);
        auto E = std::make_unique<Engine>();
        E->self = self;
        E->d = *d;
        E->multibody = self->variant == bta::MULTIBODY;
        E->mode = self->mode;
        E->dt = p->v[P_DT];
        if (E->mode == WB_MODE_NATIVE) E->deltaFloor = p->v[P_FLOOR];
        if (E->mode == WB_MODE_IMPLICIT) {
            E->lawTheta = p->v[P_THETA];
            E->passes = (int)p->v[P_PASSES];
            E->passTol = p->v[P_PASS_TOL];
        }
        if (E->mode == WB_MODE_NATIVE_FIXED) { // the law at the static penetration, unless set
            wb_native_fixed_spring(d, &E->kp0, &E->kd0);
            if (!std::isnan(p->v[P_KP])) E->kp0 = p->v[P_KP];
            if (!std::isnan(p->v[P_KD])) E->kd0 = p->v[P_KD];
        }
        build_world(*E, (int)p->v[P_ITERATIONS]);
        E->legs = E->multibody ? bta::multibody_legs(*E) : bta::rigid_legs(*E);
        *content = E.release();
        return WB_OK;
    });
}

static int bta_advance(void *content, const wb_roles *roles, double t_stop, wb_located *ev, wb_error *err)
{
    (void)ev; // the run loop finds the crossings
    Engine *E = static_cast<Engine *>(content);
    E->roles = roles; // read by the pre-tick callback and the implicit solve during this step
    return E->guarded(WB_CALL_ADVANCE, err, [&] {
        const double h = wb_step_size(E->t, E->dt, t_stop);
        if (E->mode != WB_MODE_FORCED) E->prepareNative(h);
        // one substep of exactly h (maxSubSteps = 0: a variable step)
        E->world->stepSimulation(h, 0);
        if (E->mode != WB_MODE_FORCED) E->readNative(h);
        for (int i = 0; i < 2; ++i) E->theta[i] = E->angle(i);
        if (E->mode == WB_MODE_IMPLICIT) E->readImplicit(h); // the state now: after the angles
        E->t += h;
        return WB_OK;
    });
}

static int bta_state(const void *content, double *t, double q[4], double qd[4], wb_error *err)
{
    const Engine *E = static_cast<const Engine *>(content);
    return E->guarded(WB_CALL_STATE, err, [&] {
        *t = E->t;
        E->stateQ(q);
        double hip[3] = {q[0], q[1], 0.0}, v[3];
        E->pointVel(0, hip, v);
        qd[0] = v[0];
        qd[1] = v[1];
        for (int i = 0; i < 2; ++i) qd[2 + i] = E->pose(i).w;
        return WB_OK;
    });
}

// forces(): a forced mode's law now; the others' read-back of the last step
// -- an implicit mode's for the feet the roles load (a foot the roles no
// longer load lifted off in that step: the law's record of it now).
static int bta_forces(const void *content, const wb_roles *roles, wb_foot_force out[2], wb_error *err)
{
    const Engine *E = static_cast<const Engine *>(content);
    return E->guarded(WB_CALL_FORCES, err, [&] {
        for (int i = 0; i < 2; ++i) {
            const bool law = E->mode == WB_MODE_FORCED || (E->mode == WB_MODE_IMPLICIT && !wb_roles_loaded(roles, i));
            if (law)
                E->forcedLaw(roles, i, out[i], nullptr, nullptr);
            else
                out[i] = E->applied[i];
        }
        return WB_OK;
    });
}

// Before the first step: an implicit mode's law at the state, a native
// mode's Bullet spring and damper there.
static int bta_forces_at_start(const void *content, const wb_roles *roles, wb_foot_force out[2], wb_error *err)
{
    const Engine *E = static_cast<const Engine *>(content);
    return E->guarded(WB_CALL_FORCES, err, [&] {
        for (int i = 0; i < 2; ++i) {
            if (!E->forcedLaw(roles, i, out[i], nullptr, nullptr) || E->mode == WB_MODE_IMPLICIT) continue;
            double kp, kd;
            E->nativeSpring(out[i].delta, kp, kd);
            wb_native_force(kp, kd, &out[i]);
        }
        return WB_OK;
    });
}

// Puts the legs in the state (q, qd) at the current time, as if created
// there: the bodies (or the multibody's joints) placed, the contact
// manifolds emptied (a new world has none, and no impulse to warm-start
// from), the forces of the last step forgotten.
static int bta_set_state(void *content, const double q[4], const double qd[4], wb_error *err)
{
    Engine *E = static_cast<Engine *>(content);
    return wb::guarded(E->self->name, E->self->library, err, [&] {
        wb_body_state b[2];
        for (int i = 0; i < 2; ++i) wb_leg_body(&E->d, i, q, qd, &b[i]);
        E->legs->place(b);
        for (int i = 0; i < 2; ++i) E->theta[i] = b[i].theta;
        btDispatcher *disp = E->world->getDispatcher();
        for (int k = 0; k < disp->getNumManifolds(); ++k) disp->getManifoldByIndexInternal(k)->clearManifold();
        std::memset(E->applied, 0, sizeof E->applied);
        return WB_OK;
    });
}

static int bta_stats(const void *content, wb_stat *out, int max)
{
    const Engine *E = static_cast<const Engine *>(content);
    if (max < 2) return 0;
    out[0] = wb_stat{"dt_s", E->dt};
    out[1] = wb_stat{"solver_iterations", (double)E->world->getSolverInfo().m_numIterations};
    if (E->mode != WB_MODE_IMPLICIT || max < 7) return 2;
    out[2] = wb_stat{"theta", E->lawTheta};
    out[3] = wb_stat{"passes", (double)E->passes};
    out[4] = wb_stat{"solves_per_step", E->steps ? (double)E->solves / (double)E->steps : 0.0};
    out[5] = wb_stat{"worst_pass_residual", E->worstResidual};
    out[6] = wb_stat{"missed_contacts", (double)E->missed};
    return 7;
}

// The largest |z| [m] and out-of-plane tilt [rad] of the two legs now.
static double bta_planarity(const void *content)
{
    const Engine *E = static_cast<const Engine *>(content);
    double worst = 0;
    for (int i = 0; i < 2; ++i) {
        const bta::Pose P = E->pose(i);
        worst = std::fmax(worst, std::fabs(P.com[2]));
        worst = std::fmax(worst, std::fmax(std::fabs(P.R[2]), std::fabs(P.R[5]))); // body Z's x, y
    }
    return worst;
}

static void bta_destroy(void *content)
{
    delete static_cast<Engine *>(content);
}

// Every Bullet mode: one create, the build and the mode as data.
// Designated initializers in declaration order (as C++17 compilers accept
// them): a field added to wb_engine_ops cannot shift the others.
#define BULLET_ENGINE(var, cname, VARIANT, MODE, FLAGS, PARAMS, SUMMARY, AT_START, SNIPPETS, SNIPPET_READ, FILE) \
    const wb_engine_ops var = {.name = cname, .summary = SUMMARY, .mode = MODE, .library = "Bullet",          \
                               .version = WB_BULLET_VERSION, .flags = FLAGS, .from_file = 0, .code_twin = nullptr, .twin_tol = 0, .variant = VARIANT, \
                               .params = PARAMS, .nparams = (int)(sizeof PARAMS / sizeof PARAMS[0]),          \
                               .create = bta_create, .advance = bta_advance, .state = bta_state,              \
                               .forces = bta_forces, .destroy = bta_destroy, .forces_at_start = AT_START,     \
                               .stats = bta_stats, .planarity = bta_planarity, .native_constants = nullptr,   \
                               .mass_matrix = nullptr, .set_state = bta_set_state, .snippets = SNIPPETS,     \
                               .snippet_read = SNIPPET_READ, .model_file = FILE, .fault = wb::record_fault<Engine>, \
                               .sens_start = nullptr, .sens = nullptr}

BULLET_ENGINE(wb_engine_bullet_forced, "bullet-forced", bta::RIGID, WB_MODE_FORCED, 0u, forced_params,
              "rigid bodies and a hinge, the paper's law applied as forces each substep", nullptr, nullptr, nullptr, nullptr);
BULLET_ENGINE(wb_engine_bullet_native, "bullet-native", bta::RIGID, WB_MODE_NATIVE, WB_ENGINE_NATIVE_FORCE,
              native_params, "rigid bodies, Bullet's contact with stiffness and damping re-derived from the law",
              bta_forces_at_start, nullptr, nullptr, nullptr);
BULLET_ENGINE(wb_engine_bullet_implicit, "bullet-implicit", bta::RIGID, WB_MODE_IMPLICIT, WB_ENGINE_NATIVE_FORCE,
              implicit_params,
              "rigid bodies, the law linearized into Bullet's contact rows and solved with the dynamics",
              bta_forces_at_start, nullptr, nullptr, nullptr);
BULLET_ENGINE(wb_engine_bullet_mb_forced, "bullet-mb-forced", bta::MULTIBODY, WB_MODE_FORCED, 0u, forced_params,
              "Featherstone multibody (planar + revolute joints), the law applied as forces", nullptr, nullptr,
              nullptr, nullptr);
BULLET_ENGINE(wb_engine_bullet_mb_native, "bullet-mb-native", bta::MULTIBODY, WB_MODE_NATIVE,
              WB_ENGINE_NATIVE_FORCE, native_params,
              "Featherstone multibody, Bullet's contact with stiffness and damping from the law", bta_forces_at_start,
              nullptr, nullptr, nullptr);
BULLET_ENGINE(wb_engine_bullet_mb_implicit, "bullet-mb-implicit", bta::MULTIBODY, WB_MODE_IMPLICIT,
              WB_ENGINE_NATIVE_FORCE, implicit_params,
              "Featherstone multibody, the law linearized into Bullet's contact rows (friction rows completed)",
              bta_forces_at_start, nullptr, nullptr, nullptr);
BULLET_ENGINE(wb_engine_bullet_native_fixed, "bullet-native-fixed", bta::RIGID, WB_MODE_NATIVE_FIXED,
              WB_ENGINE_NATIVE_FORCE, native_fixed_params,
              "rigid bodies, Bullet's contact stiffness and damping set once (default: at the static penetration)",
              bta_forces_at_start, bta_snippets, bta_snippet_read, bta_model_file);
BULLET_ENGINE(wb_engine_bullet_mb_native_fixed, "bullet-mb-native-fixed", bta::MULTIBODY, WB_MODE_NATIVE_FIXED,
              WB_ENGINE_NATIVE_FORCE, native_fixed_params,
              "Featherstone multibody, Bullet's contact stiffness and damping set once (default: static penetration)",
              bta_forces_at_start, bta_snippets, bta_snippet_read, bta_model_file);

} // extern "C"
