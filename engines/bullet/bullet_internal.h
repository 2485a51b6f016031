// walkbench — what the Bullet adapter's files share (engines/bullet only).
//
//   bullet_engine.cpp     the hooks and the tables: one create for every
//                         mode, the world and the ground, the forced
//                         modes' pre-tick, the native modes' contact
//                         settings and read-back, the fault;
//   bullet_rigid.cpp      the rigid bodies with a hinge (bullet-forced,
//                         -native, -native-fixed, -implicit);
//   bullet_multibody.cpp  the Featherstone multibody (bullet-mb-*);
//   bullet_implicit.cpp   the implicit modes: the law in Bullet's contact
//                         rows, the solver and the world that carry them;
//   bullet_snippets.cpp   the native-fixed modes' contact as a snippet of
//                         Bullet calls, and its read-back.
//
// Names here are the adapter's own (namespace bta, functions bta_*);
// Bullet's are bt*.
#ifndef WALKBENCH_BULLET_INTERNAL_H
#define WALKBENCH_BULLET_INTERNAL_H

#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <memory>

#include "bullet_engine.h"
#include "cxx_guard.hpp"
#include "walkbench/adapter.h"

static_assert(sizeof(btScalar) == sizeof(double),
              "Bullet must be compiled with BT_USE_DOUBLE_PRECISION (pkg-config bullet-float64)");

namespace bta {

// The family's builds, the tables' `variant`.
enum Variant { RIGID = 0, MULTIBODY = 1 };

// A leg's centre of mass [m], rotation (row-major), velocity [m/s] and
// angular velocity about Z [rad/s], in the world.
struct Pose {
    double com[3], R[9], v[3], w;
};

// Velocity [m/s] of the material point at world position p [m] of a leg
// in pose P.
inline void point_vel(const Pose &P, const double p[3], double out[3])
{
    out[0] = P.v[0] - P.w * (p[1] - P.com[1]);
    out[1] = P.v[1] + P.w * (p[0] - P.com[0]);
    out[2] = P.v[2];
}

// One loaded foot's contact rows in an implicit step (bullet_implicit.cpp):
// N = A + B rate' on the normal row, f = a + b vt' on the friction row,
// rate' and vt' the foot point's penetration rate and slip velocity at the
// end of the step as the rows see them.
struct Row {
    bool on = false;
    btManifoldPoint *cp = nullptr;
    double sA = 1;          // +1: the foot is the manifold's body 0 (A); -1: body 1 (B)
    double sigma = 1;       // the friction row's velocity is sigma vt
    double p[3] = {0, 0, 0}; // contact point at the step's start [m]
    double delta = 0;       // penetration at the step's start [m]
    double Nn = 0;          // the law at the step's start [N]
    double A = 0, B = 0;    // normal row: N = A + B rate'      [N], [N s/m]
    double a = 0, b = 0;    // friction row: f = a + b vt'      [N], [N s/m]
    double Nf = 0;          // the normal force the friction is scaled by [N]
    double D = 0;           // rigid bodies: 1 / (J M^-1 J^T) of the friction row
    double rate = 0, vt = 0;  // the law's penetration rate and slip at the step's start
    double rate1 = 0, vt1 = 0; // the rows' rate and slip at the last solve's velocities
};

// A build's two legs in the world (bullet_rigid.cpp, bullet_multibody.cpp):
// what the modes ask of the bodies, whichever build holds them.  Its
// destructor takes its bodies and joints out of the world.
class Legs {
public:
    virtual ~Legs() = default;
    // Leg i's collision object: its foot's contacts are with it.
    virtual btCollisionObject *object(int i) const = 0;
    // Leg i's pose now.
    virtual Pose pose(int i) const = 0;
    // The legs' forces cleared and each leg's weight, its mass times g
    // [m/s^2], put back: what a forced step starts from.
    virtual void weight_only(const btVector3 &g) = 0;
    // Adds the force f [N] at r [m] from leg i's centre of mass, for the
    // coming step.
    virtual void add_force(int i, const btVector3 &f, const btVector3 &r) = 0;
    // Puts the legs at the bodies b (adapter.h's wb_leg_body), as the build
    // puts them at creation.
    virtual void place(const wb_body_state b[2]) = 0;
    // The legs' poses at the end of a step of h [s] with their velocities
    // now, as Bullet integrates them after the step's solve, the legs left
    // where they are (the implicit passes' end-of-step state).
    virtual void predict(double h, Pose P[2]) = 0;
    // The legs' velocities kept, and put back (an implicit pass after the
    // first starts from the step's start velocities).
    virtual void keep_velocities() = 0;
    virtual void restore_velocities() = 0;
    // The diagonal 1 / (J M^-1 J^T) of a friction row of leg i along n at
    // the world point p [m], as Bullet's solver computes it with its
    // successive over-relaxation sor; 0 where the adapter cannot know it
    // (the multibody's is Bullet's own).
    virtual double friction_diag(int i, const btVector3 &n, const double p[3], double sor) const = 0;
};

struct Engine;

// Each build's world and solver (the forced and native modes), and its legs
// in the world with the description's initial state.
void rigid_world(Engine &E);
void multibody_world(Engine &E);
std::unique_ptr<Legs> rigid_legs(Engine &E);
std::unique_ptr<Legs> multibody_legs(Engine &E);

// The implicit modes' world and solver of either build, whose constraint
// solve carries the law (bullet_implicit.cpp).
void implicit_world(Engine &E);

// One engine: a mode's walker in its world.
struct Engine {
    const wb_engine_ops *self = nullptr; // the mode's table
    wb_desc d;                           // the description, copied
    const wb_roles *roles = nullptr;     // advance()'s, for the pre-tick and the implicit solve
    bool multibody = false;
    wb_engine_mode mode = WB_MODE_FORCED;
    double dt = 0, t = 0;
    double deltaFloor = 0;   // native: the spring's onset floor [m]
    double kp0 = 0, kd0 = 0; // native-fixed: the contact's stiffness [N/m] and damping [N s/m]
    int fault = 0;           // 1 + the wb_engine_call whose hooks fail (0: none)

    std::unique_ptr<btDefaultCollisionConfiguration> config;
    std::unique_ptr<btCollisionDispatcher> dispatcher;
    std::unique_ptr<btBroadphaseInterface> broadphase;
    std::unique_ptr<btConstraintSolver> solver;
    std::unique_ptr<btDiscreteDynamicsWorld> world;
    btMultiBodyDynamicsWorld *mbworld = nullptr; // world, when multibody

    std::unique_ptr<btCollisionShape> groundShape;
    std::unique_ptr<btRigidBody> ground;
    std::unique_ptr<btCollisionShape> footShape[2];
    std::unique_ptr<btCompoundShape> legShape[2];
    std::unique_ptr<Legs> legs; // after the world and the shapes: out of the world first

    wb_foot_force applied[2] = {};
    double theta[2] = {0, 0};

    // implicit modes
    double lawTheta = 1.0; // the normal force's theta (1: backward Euler)
    int passes = 1;        // most solves per step (1: linearized once)
    double passTol = 0;    // relative, of the law's forces
    Row row[2];
    long steps = 0, solves = 0, missed = 0;
    double lastResidual = 0, worstResidual = 0;

    ~Engine();

    btCollisionObject *legObject(int i) const { return legs->object(i); }
    Pose pose(int i) const { return legs->pose(i); }
    // Leg i's angle now, continuous across +-pi [rad].
    double angle(int i) const;
    // Velocity of leg i's material point at world position p.
    void pointVel(int i, const double p[3], double out[3]) const;
    // The paper's q of leg 1 in pose P0 and the angles th; of the legs now.
    void stateQ(const Pose &P0, const double th[2], double q[4]) const;
    void stateQ(double q[4]) const;
    // The law at foot i now, for the roles given (wb_forced_law): 1 when it
    // acts, with the world force F (nullable) to apply at gc->point (gc
    // nullable).
    int forcedLaw(const wb_roles *r, int i, wb_foot_force &ff, wb_ground_contact *gc, double F[3]) const;
    // A native contact's stiffness and damping at penetration delta, with
    // the onset floor (wb_native_spring); false: no spring.
    bool nativeSpring(double delta, double &kp, double &kd) const;
    // The friction, restitution and contact response of a leg's object.
    void configureLeg(btCollisionObject *o) const;
    void preTick();
    void prepareNative(double h);
    void readNative(double h);

    // ---- implicit modes (bullet_implicit.cpp) ----
    btPersistentManifold *footManifold(int i, double *sA) const;
    void writeRow(const Row &r, double h) const;
    void startRows(double h, const btContactSolverInfo &si);
    void endState(double h, wb_ground_contact gc[2], wb_foot_force ff[2], int in[2]);
    double relinearize(double h);
    template <class Solve> void solveImplicit(btContactSolverInfo &si, Solve solve);
    void readImplicit(double h);

    // ---- every hook's body ----
    // Runs body() under wb::guarded with the mode's name and library, after
    // the fault of `call`, if armed, has made Bullet fail (bullet_engine.cpp).
    template <class Body> int guarded(wb_engine_call call, wb_error *err, Body &&body) const
    {
        return wb::guarded(self->name, self->library, err, [&] {
            faulted(call);
            return body();
        });
    }
    void faulted(wb_engine_call call) const;
};

} // namespace bta

extern "C" {
// The native-fixed modes' snippets and their read-back (bullet_snippets.cpp):
// the ops' snippets and snippet_read hooks.
int bta_snippets(const void *content, wb_snippet *out, int max);
int bta_snippet_read(const wb_engine_ops *self, const wb_snippet *sn, wb_params *p, wb_error *err);
int bta_model_file(const void *content, const wb_model_opts *o, char **text, wb_error *err);
}

#endif
