// walkbench — the walker in DART 6.12 (Debian 12's libdart-dev), as a
// Gazebo user meets it.
//
// C++ behind the core's C engine interface (extern "C"), like the Bullet and
// Simbody adapters: every hook runs its DART calls under wb::guarded()
// (engines/cxx_guard.hpp), so that an exception out of DART becomes the
// engine's failure with DART's message, and no other file sees a DART type.  Debian 12's
// dart/dart.hpp does not compile (it includes an IkFast header the package
// lacks) and its pkg-config file pulls in fcl's, which forces -std=c++11:
// the headers are included one by one, through DART's CMake package.
//
// The walker: one Skeleton, a PlanarJoint (XY plane) from the world for
// leg 1 (its coordinates x0, y0, theta1: the body frame's origin is the
// hip, its -Y axis the leg) and a RevoluteJoint about Z at the hip for leg 2
// (theta2 - theta1); each leg's centre of mass c below the hip with inertia
// J about it, a hip point mass (model.M) merged into leg 1; tilted gravity.
// World::step is DART's semi-implicit Euler: velocities from the forces and
// the constraint impulses, then positions from the new velocities.
//
//   dart-forced   no contact in DART at all; before each World::step the
//       core's geometry and law at each loaded foot give (f, N), applied at
//       the foot's lowest point with BodyNode::addExtForce (World::step
//       clears external forces after the step, so each acts for one step).
//   dart-rigid    DART's own contact as a Gazebo user gets it: the World's
//       defaults (FCL collision with DART's default of meshes for
//       primitive shapes, the boxed LCP solver, Dantzig), a sphere per foot
//       and a box for the ground, friction mud on both (DART takes the
//       smaller), restitution 0, and DART's contact softening at its
//       defaults.  A collision filter lets only loaded feet touch the
//       ground.  DART holds a stance foot at a penetration near 0 that
//       jitters about it, which the role machine would read as lift-offs
//       and touch-downs; so the engine's ground lies `liftoff` below the
//       role machine's, Y = 0 (WB_DART_LIFTOFF).  The force is read back
//       from the last collision result's contacts (their impulses over h).
//   dart-urdf-forced, dart-sdf-forced   dart-forced's walker from the
//       mode's own URDF (DartLoader) or SDF (SdfParser), written to a
//       temporary file and loaded; the world around it is the in-code
//       modes' (what the loaders drop: load_walker).  The skeleton's
//       coordinates are found by joint name (Coord) and mapped to the
//       paper's by a fixed +-1 matrix.
//
// No native-law mode: DART 6.12's only contact softening is process-wide
// (ContactConstraint's static error reduction parameter, its cap on the
// error-correcting velocity, its constraint force mixing, which scales the
// LCP's diagonal by 1 + CFM, and its error allowance), one value for every
// contact of every world in the process, while the law's stiffness and
// damping differ per foot and per step (docs/engines.md: a prototype
// with the law linearised into them fell after 3-4 steps).  dart-rigid
// never writes them: the first live DART instance of the process sets them
// to DART's own defaults (what a Gazebo user runs), and every step checks
// that nothing else changed them, so instances can run side by side.

#include "dart_engine.h"

#include <dart/collision/CollisionFilter.hpp>
#include <dart/collision/CollisionObject.hpp>
#include <dart/collision/CollisionResult.hpp>
#include <dart/collision/fcl/FCLCollisionDetector.hpp>
#include <dart/common/LocalResourceRetriever.hpp>
#include <dart/common/Uri.hpp>
#include <dart/constraint/ConstraintSolver.hpp>
#include <dart/constraint/ContactConstraint.hpp>
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/BoxShape.hpp>
#include <dart/dynamics/PlanarJoint.hpp>
#include <dart/dynamics/RevoluteJoint.hpp>
#include <dart/dynamics/ShapeNode.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/dynamics/SphereShape.hpp>
#include <dart/dynamics/WeldJoint.hpp>
#include <dart/simulation/World.hpp>
#include <dart/utils/sdf/SdfParser.hpp>
#include <dart/utils/urdf/DartLoader.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include "cxx_guard.hpp"
#include "walkbench/adapter.h"
#include "walkbench/geometry.h"
#include "walkbench/law.h"
#include "walkbench/model_file.h"
#include "walkbench/roles.h"
#include "walkbench/walker.h"

#ifndef WB_DART_VERSION
#define WB_DART_VERSION "6.12"
#endif

namespace {

// ---- DART's process-wide contact parameters ----------------------------------

// DART 6.12's defaults (dart/constraint/ContactConstraint.cpp: DART_ERP,
// DART_MAX_ERV, DART_CFM, DART_ERROR_ALLOWANCE).
constexpr double DART_ERP = 0.01, DART_MAX_ERV = 1e-3, DART_CFM = 1e-5, DART_ALLOWANCE = 0.0;

std::mutex globals_mutex;
int globals_users = 0;

void claim_globals()
{
    std::lock_guard<std::mutex> lock(globals_mutex);
    if (globals_users++ == 0) {
        using C = dart::constraint::ContactConstraint;
        C::setErrorReductionParameter(DART_ERP);
        C::setMaxErrorReductionVelocity(DART_MAX_ERV);
        C::setConstraintForceMixing(DART_CFM);
        C::setErrorAllowance(DART_ALLOWANCE);
    }
}

void release_globals()
{
    std::lock_guard<std::mutex> lock(globals_mutex);
    globals_users--;
}

void check_globals()
{
    using C = dart::constraint::ContactConstraint;
    if (C::getErrorReductionParameter() != DART_ERP || C::getMaxErrorReductionVelocity() != DART_MAX_ERV ||
        C::getConstraintForceMixing() != DART_CFM || C::getErrorAllowance() != DART_ALLOWANCE)
        throw std::runtime_error("DART's process-wide contact parameters (ERP, CFM, maximum error-reduction "
                                 "velocity, error allowance) were changed by other code in this process");
}

// ---- the skeleton's coordinates and the paper's -----------------------------------

// One of the skeleton's four coordinates: the `dof`-th of joint `joint`,
// equal to the paper's coordinate `paper` less the paper's `rel` (-1:
// none).  In this order, a `rel` is always an earlier entry's `paper`.
struct Coord {
    const char *joint;
    int dof, paper, rel;
};

// The in-code skeleton's and the URDF's (the same): PlanarJoint (x0, y0,
// theta1) and the hip's RevoluteJoint (theta2 - theta1).
const Coord PLANAR_COORDS[4] = {
    {"leg1_planar", 0, WB_X0, -1}, {"leg1_planar", 1, WB_Y0, -1}, {"leg1_planar", 2, WB_TH1, -1}, {"hip", 0, WB_TH2, WB_TH1}};
// The SDF's: a prismatic joint per hip coordinate, a revolute joint per
// leg by its absolute angle: the paper's q itself.
const Coord SDF_COORDS[4] = {
    {"hip_x", 0, WB_X0, -1}, {"hip_y", 0, WB_Y0, -1}, {"leg1_hinge", 0, WB_TH1, -1}, {"leg2_hinge", 0, WB_TH2, -1}};

struct Engine;

// Only a loaded foot and the ground collide.
class FootFilter : public dart::collision::CollisionFilter {
public:
    explicit FootFilter(const Engine *e) : E(e) {}
    bool ignoresCollision(const dart::collision::CollisionObject *a,
                          const dart::collision::CollisionObject *b) const override;

private:
    const Engine *E;
};

struct Engine {
    wb_desc d = {};                       // the description, copied
    const wb_engine_ops *ops = nullptr;   // the mode's table
    wb_engine_mode mode = WB_MODE_FORCED; // the table's: FORCED (dart-forced) or DEFAULT (dart-rigid)
    const char *name = "", *library = ""; // the table's
    double dt = 0, liftoff = 0;
    bool owns_globals = false;
    long steps = 0;
    int fault = 0; // 1 + the wb_engine_call every one of which fails (0: none)

    dart::simulation::WorldPtr world;
    dart::dynamics::SkeletonPtr walker, ground;
    dart::dynamics::BodyNode *leg[2] = {nullptr, nullptr};
    const dart::dynamics::ShapeFrame *foot[2] = {nullptr, nullptr};
    // a loaded rigid walker's feet, from its file: each one's shape and
    // placement on its leg (its node is made anew in build(), after the
    // skeleton joins the world, as the in-code foot's)
    dart::dynamics::ShapePtr file_foot[2];
    Eigen::Isometry3d file_foot_at[2] = {Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity()};
    const dart::dynamics::ShapeFrame *floor = nullptr;
    std::shared_ptr<FootFilter> filter;
    bool loaded[2] = {false, false};
    wb_foot_force applied[2] = {};
    int contacts_max = 0;
    const Coord *coords = PLANAR_COORDS; // the skeleton's coordinates ...
    int dof[4] = {0, 1, 2, 3};           // ... and each one's index in it
    double dummy[2] = {0, 0};            // the SDF's dummy masses on X and Y [kg] (wb_model_sdf_dummy_mass)

    ~Engine()
    {
        if (owns_globals) release_globals();
    }

    // Runs body() under the C++ adapters' one boundary (cxx_guard.hpp):
    // an exception out of DART is this engine's failure with its message.
    template <class Body> int guarded(wb_error *err, Body &&body) const noexcept
    {
        return wb::guarded(name, library, err, body);
    }

    void paper(double q[4], double qd[4]) const
    {
        const Eigen::VectorXd p = walker->getPositions(), v = walker->getVelocities();
        for (int k = 0; k < 4; ++k) {
            const Coord &c = coords[k];
            q[c.paper] = c.rel < 0 ? p[dof[k]] : p[dof[k]] + q[c.rel];
            qd[c.paper] = c.rel < 0 ? v[dof[k]] : v[dof[k]] + qd[c.rel];
        }
    }

    // The core's law at foot i (whatever its role); returns 1 when the foot
    // is in the ground, with (N, f) in ff.
    int law(int i, const double q[4], const double qd[4], wb_ground_contact &gc, wb_foot_force &ff) const
    {
        return wb_law_at_state(&d, i, q, qd, &gc, &ff);
    }

    // Before a forced step: the law's force at each loaded foot.
    void applyLaw(const wb_roles *roles)
    {
        double q[4], qd[4];
        paper(q, qd);
        for (int i = 0; i < 2; ++i) {
            wb_ground_contact gc;
            wb_foot_force ff;
            if (!wb_roles_loaded(roles, i) || !law(i, q, qd, gc, ff) || !(ff.N > 0)) continue;
            const double F[2] = {ff.N * gc.normal[0] + ff.f, ff.N * gc.normal[1]};
            const double th = q[WB_TH1 + i], c = std::cos(th), s = std::sin(th);
            const double rx = gc.point[0] - q[WB_X0], ry = gc.point[1] - q[WB_Y0];
            // the force in the world, its point in the leg's frame (origin the hip)
            leg[i]->addExtForce(Eigen::Vector3d(F[0], F[1], 0), Eigen::Vector3d(c * rx + s * ry, -s * rx + c * ry, 0),
                                false, true);
        }
    }

    // Each foot's geometry now, with no force: before a rigid step, where
    // DART detects the contacts the step's impulses act at; and what
    // dart-rigid reports before its first step (a rigid contact has no
    // force law without its LCP).
    void geometry(wb_foot_force out[2]) const
    {
        double q[4], qd[4];
        paper(q, qd);
        wb_feet_contact_at(&d, q, qd, out);
    }

    // After a rigid step: the forces DART's contacts applied to each foot.
    void readContacts()
    {
        double F[2][2] = {{0, 0}, {0, 0}}, W[2][2] = {{0, 0}, {0, 0}};
        int n[2] = {0, 0};
        const dart::collision::CollisionResult &res = world->getLastCollisionResult();
        for (std::size_t k = 0; k < res.getNumContacts(); ++k) {
            const dart::collision::Contact &c = res.getContact(k);
            for (int i = 0; i < 2; ++i) {
                // the stored force acts on the contact's first object
                double sign = 0;
                if (c.collisionObject1->getShapeFrame() == foot[i]) sign = 1;
                if (c.collisionObject2->getShapeFrame() == foot[i]) sign = -1;
                if (sign == 0) continue;
                const double fx = sign * c.force[0], fy = sign * c.force[1];
                F[i][0] += fx;
                F[i][1] += fy;
                W[i][0] += fy * c.point[0];
                W[i][1] += fy * c.point[1];
                n[i] += fy != 0;
            }
        }
        for (int i = 0; i < 2; ++i) {
            applied[i].f = F[i][0];
            applied[i].N = F[i][1];
            applied[i].contacts = n[i];
            contacts_max = std::max(contacts_max, n[i]);
            if (F[i][1] > 0) {
                applied[i].cop[0] = W[i][0] / F[i][1];
                applied[i].cop[1] = W[i][1] / F[i][1];
            }
        }
    }

    // The fault hook's failure (dart_engine.h): DART's own exception, from
    // the one check of DART 6.12's core that raises one --
    // ResourceRetriever::readAll of a URI no retriever serves (here a
    // scheme of its own, so nothing is looked up on disk) -- in every call
    // of `call` once the fault is made.
    void faulted(wb_engine_call call) const
    {
        if (fault != 1 + (int)call) return;
        static const char *const what[] = {"walkbench-fault:advance", "walkbench-fault:state",
                                           "walkbench-fault:forces"};
        dart::common::LocalResourceRetriever().readAll(dart::common::Uri(what[call]));
    }
};

bool FootFilter::ignoresCollision(const dart::collision::CollisionObject *a,
                                  const dart::collision::CollisionObject *b) const
{
    const dart::dynamics::ShapeFrame *fa = a->getShapeFrame(), *fb = b->getShapeFrame();
    for (int i = 0; i < 2; ++i)
        if ((fa == E->foot[i] && fb == E->floor) || (fb == E->foot[i] && fa == E->floor)) return !E->loaded[i];
    return true; // nothing else collides (the legs pass through each other)
}

// A leg as a body: mass, centre of mass c below the hip (the body origin),
// inertia J about it; a hip point mass merged in (wb_leg_merged: the
// URDF's leg 1 is the same numbers).
void set_inertia(dart::dynamics::BodyNode *b, const wb_leg &L, double hip_mass)
{
    double m, c, I;
    wb_leg_merged(&L, hip_mass, &m, &c, &I);
    b->setMass(m);
    b->setLocalCOM(Eigen::Vector3d(0, -c, 0));
    b->setMomentOfInertia(I, I, I);
}

// The skeleton's coordinates (x0, y0, theta1, theta2 - theta1) and rates
// at the paper's (q, qd).
void set_paper_state(Engine &E, const double q[4], const double qd[4])
{
    Eigen::VectorXd p(4), v(4);
    for (int k = 0; k < 4; ++k) {
        const Coord &c = E.coords[k];
        p[E.dof[k]] = c.rel < 0 ? q[c.paper] : q[c.paper] - q[c.rel];
        v[E.dof[k]] = c.rel < 0 ? qd[c.paper] : qd[c.paper] - qd[c.rel];
    }
    E.walker->setPositions(p);
    E.walker->setVelocities(v);
}

// The walker's skeleton in code: the PlanarJoint and the RevoluteJoint.
void build_walker(Engine &E)
{
    const wb_desc *d = &E.d;
    E.walker = dart::dynamics::Skeleton::create("walker");
    // every joint and body named: DART prints a message on stdout for each
    // name it has to make unique
    dart::dynamics::PlanarJoint::Properties pp;
    pp.mName = "leg1_planar";
    auto p1 = E.walker->createJointAndBodyNodePair<dart::dynamics::PlanarJoint>(
        nullptr, pp, dart::dynamics::BodyNode::AspectProperties("leg1"));
    p1.first->setXYPlane();
    E.leg[0] = p1.second;
    dart::dynamics::RevoluteJoint::Properties rp;
    rp.mName = "hip";
    rp.mAxis = Eigen::Vector3d::UnitZ();
    auto p2 = E.walker->createJointAndBodyNodePair<dart::dynamics::RevoluteJoint>(
        E.leg[0], rp, dart::dynamics::BodyNode::AspectProperties("leg2"));
    E.leg[1] = p2.second;
    set_inertia(E.leg[0], d->leg[0], d->M);
    set_inertia(E.leg[1], d->leg[1], 0.0);
    for (int i = 0; i < 2; ++i) E.leg[i]->setGravityMode(true);
}

// The world around E.walker (built in code, or loaded from a file): the
// tilted gravity, the step, the initial state; dart-rigid's feet, ground
// and filter.
void build(Engine &E, int primitive)
{
    const wb_desc *d = &E.d;
    E.world = dart::simulation::World::create("walkbench");
    E.world->setGravity(Eigen::Vector3d(d->g * std::sin(d->gamma), -d->g * std::cos(d->gamma), 0));
    E.world->setTimeStep(E.dt);
    const wb_initial &in = d->init;
    const double q[4] = {in.x0, in.y0, in.theta1, in.theta2}, qd[4] = {in.vx0, in.vy0, in.omega1, in.omega2};
    set_paper_state(E, q, qd);
    E.world->addSkeleton(E.walker);
    if (E.mode == WB_MODE_FORCED) return;

    // dart-rigid: feet (a loaded walker's from its file: their friction
    // and restitution set here, which neither loader reads), ground, filter
    for (int i = 0; i < 2; ++i) {
        const wb_leg &L = d->leg[i];
        dart::dynamics::ShapeNode *sn;
        if (E.file_foot[i]) {
            sn = E.leg[i]->createShapeNodeWith<dart::dynamics::CollisionAspect, dart::dynamics::DynamicsAspect>(
                E.file_foot[i]);
            sn->setRelativeTransform(E.file_foot_at[i]);
        } else {
            sn = E.leg[i]->createShapeNodeWith<dart::dynamics::CollisionAspect, dart::dynamics::DynamicsAspect>(
                std::make_shared<dart::dynamics::SphereShape>(L.r));
            sn->setRelativeTranslation(Eigen::Vector3d(0, -(L.l - L.r), 0));
        }
        sn->getDynamicsAspect()->setFrictionCoeff(d->contact.mud);
        sn->getDynamicsAspect()->setRestitutionCoeff(0.0);
        E.foot[i] = sn;
    }
    E.ground = dart::dynamics::Skeleton::create("ground");
    dart::dynamics::WeldJoint::Properties wp;
    wp.mName = "ground_weld";
    auto g = E.ground->createJointAndBodyNodePair<dart::dynamics::WeldJoint>(
        nullptr, wp, dart::dynamics::BodyNode::AspectProperties("ground"));
    const double depth = 1.0, half = 500.0;
    auto gs = g.second->createShapeNodeWith<dart::dynamics::CollisionAspect, dart::dynamics::DynamicsAspect>(
        std::make_shared<dart::dynamics::BoxShape>(Eigen::Vector3d(2 * half, depth, 2 * half)));
    gs->setRelativeTranslation(Eigen::Vector3d(0, -E.liftoff - depth / 2, 0));
    gs->getDynamicsAspect()->setFrictionCoeff(d->contact.mud);
    gs->getDynamicsAspect()->setRestitutionCoeff(0.0);
    E.floor = gs;
    E.world->addSkeleton(E.ground);
    if (primitive) {
        auto fcl = dart::collision::FCLCollisionDetector::create();
        fcl->setPrimitiveShapeType(dart::collision::FCLCollisionDetector::PRIMITIVE);
        E.world->getConstraintSolver()->setCollisionDetector(fcl);
    }
    E.filter = std::make_shared<FootFilter>(&E);
    E.world->getConstraintSolver()->getCollisionOption().collisionFilter = E.filter;
    claim_globals();
    E.owns_globals = true;
}

enum { P_DT, P_LIFTOFF, P_COLLISION, NPARAMS_RIGID };
enum { NPARAMS_FORCED = 1 };
enum { P_INERTIA = 1, NPARAMS_URDF_FORCED };
const char *const COLLISION[] = {"mesh", "primitive", nullptr};
const char *const INERTIA[] = {"principal", "tilted", nullptr};
const wb_param_def forced_params[NPARAMS_FORCED] = {
    {.name = "dt", .unit = "s", .type = WB_PARAM_REAL, .def = WB_DART_FORCED_DT, .lo = 1e-7, .hi = 0.05,
     .choices = nullptr, .help = "fixed time step (World::setTimeStep)", .flags = 0, .fit_lo = 0, .fit_hi = 0}};
const wb_param_def urdf_forced_params[NPARAMS_URDF_FORCED] = {
    forced_params[0],
    {.name = "inertia", .unit = "-", .type = WB_PARAM_CHOICE, .def = 0, .lo = 0, .hi = 0, .choices = INERTIA,
     .help = "each leg's inertia in the file: principal (body axes) or tilted (axes turned 90 degrees about X, "
             "moments 1.5J, J, 1.5J: the same walker once the loader applies the rotation)",
     .flags = 0, .fit_lo = 0, .fit_hi = 0}};
const wb_param_def rigid_params[NPARAMS_RIGID] = {
    {.name = "dt", .unit = "s", .type = WB_PARAM_REAL, .def = WB_DART_RIGID_DT, .lo = 1e-7, .hi = 0.05,
     .choices = nullptr, .help = "fixed time step (World::setTimeStep; DART's and Gazebo's default is 1e-3)", .flags = 0, .fit_lo = 0, .fit_hi = 0},
    {.name = "liftoff", .unit = "m", .type = WB_PARAM_REAL, .def = WB_DART_LIFTOFF, .lo = 0, .hi = 0.01,
     .choices = nullptr, .help = "the engine's ground this far below the role machine's (lift-off threshold)", .flags = 0, .fit_lo = 0, .fit_hi = 0},
    {.name = "collision", .unit = "-", .type = WB_PARAM_CHOICE, .def = 0, .lo = 0, .hi = 0, .choices = COLLISION,
     .help = "FCL's shapes: mesh (DART's default) or primitive (FCL's analytic sphere and box)", .flags = 0, .fit_lo = 0, .fit_hi = 0}};

// ---- the hooks -----------------------------------------------------------------

// One create for both modes: the mode is self's.
// Which feet the role machine loads at the initial state (dart-rigid's
// filter reads them before the first step).
void load_initial_roles(Engine &E)
{
    const wb_desc *d = &E.d;
    wb_roles r;
    const double q0[4] = {d->init.x0, d->init.y0, d->init.theta1, d->init.theta2};
    wb_roles_init(&r, d, q0);
    for (int i = 0; i < 2; ++i) E.loaded[i] = d->contact.enabled && wb_roles_loaded(&r, i);
}

// An engine of mode self for d with parameters p, its world not yet built.
std::unique_ptr<Engine> new_engine(const wb_engine_ops *self, const wb_desc *d, const wb_params *p)
{
    auto E = std::make_unique<Engine>();
    E->d = *d;
    E->ops = self;
    E->mode = self->mode;
    E->name = self->name;
    E->library = self->library;
    E->dt = p->v[P_DT];
    if (self->mode == WB_MODE_DEFAULT) E->liftoff = p->v[P_LIFTOFF];
    return E;
}

int dart_create(const wb_engine_ops *self, const wb_desc *d, const wb_params *p, void **content, wb_error *err)
{
    const bool rigid = self->mode == WB_MODE_DEFAULT;
    if (rigid) {
        if (d->foot.shape != WB_FOOT_SPHERE)
            return wb_fail(err, WB_ERR_INPUT, "%s: built for the paper's round foot only ([foot] shape = sphere)",
                           self->name);
        for (int i = 0; i < 2; ++i)
            if (!(d->leg[i].r > 0))
                return wb_fail(err, WB_ERR_INPUT, "%s: a point foot (r = 0) has no sphere to collide", self->name);
    }
    return wb::guarded(self->name, self->library, err, [&] {
        auto E = new_engine(self, d, p);
        build_walker(*E);
        build(*E, rigid ? (int)p->v[P_COLLISION] : 0);
        load_initial_roles(*E);
        *content = E.release();
        return WB_OK;
    });
}

// ---- the walker as URDF and SDF, and built from them ----------------------------

// The walker as `self` builds it, with its contact in the format's terms.
int write_model(const wb_engine_ops *self, const wb_desc *d, double dt, const wb_model_opts *o, char **text,
                wb_error *err)
{
    *text = nullptr;
    if (o->format == WB_FORMAT_MJCF)
        return wb_fail(err, WB_ERR_UNSUPPORTED,
                       "%s: no MJCF: MJCF is MuJoCo's format and DART 6.12 reads none (its loaders read URDF, "
                       "SDF 1.4-1.6 and its own SKEL); a MuJoCo mode writes the walker as MJCF",
                       self->name);
    const bool rigid = self->mode == WB_MODE_DEFAULT;
    static const char *const forced_note =
        "none for DART to resolve: the paper's law is applied in code (each loaded foot's force by "
        "BodyNode::addExtForce before every step), so the feet must not collide: their shapes here give the "
        "geometry the law reads, and a mode built from this file drops them";
    static const char *const rigid_note =
        "DART's rigid contact (its boxed LCP, Dantzig), friction [contact] mud on both feet and the ground "
        "(DART takes the smaller), restitution 0; DART's contact softening is process-wide, at its defaults, "
        "and dart-rigid's ground lies its `liftoff` parameter below Y = 0: neither is in the file";
    char surface[512], gazebo[256];
    std::snprintf(surface, sizeof surface,
                  "<surface><friction><ode><mu>%.17g</mu><mu2>%.17g</mu2></ode></friction>"
                  "<bounce><restitution_coefficient>0</restitution_coefficient></bounce></surface>",
                  d->contact.mud, d->contact.mud);
    std::snprintf(gazebo, sizeof gazebo, "    <mu1>%.17g</mu1><mu2>%.17g</mu2>", d->contact.mud, d->contact.mud);
    wb_model_contact c = {};
    c.mode = self->name;
    c.dt = dt;
    c.sdf_physics = "dart";
    c.note = rigid ? rigid_note : forced_note;
    if (rigid) {
        c.sdf_surface = surface;
        c.urdf_gazebo = gazebo;
    }
    return o->format == WB_FORMAT_URDF ? wb_model_urdf(d, o, &c, text, err) : wb_model_sdf(d, o, &c, text, err);
}

int dart_model_file(const void *content, const wb_model_opts *o, char **text, wb_error *err)
{
    const Engine *E = static_cast<const Engine *>(content);
    return write_model(E->ops, &E->d, E->dt, o, text, err);
}

// A temporary file holding text, removed when this goes.
struct TempFile {
    std::string path;
    ~TempFile()
    {
        if (!path.empty()) unlink(path.c_str());
    }
    int write(const char *name, const char *suffix, const char *text, wb_error *err)
    {
        const char *dir = std::getenv("TMPDIR");
        std::string tmpl = std::string(dir && *dir ? dir : "/tmp") + "/walkbench-" + name + "-XXXXXX" + suffix;
        std::vector<char> buf(tmpl.begin(), tmpl.end());
        buf.push_back('\0');
        const int fd = mkstemps(buf.data(), (int)std::strlen(suffix));
        if (fd < 0)
            return wb_fail(err, WB_ERR_IO, "%s: cannot create a temporary file %s: %s", name, tmpl.c_str(),
                           std::strerror(errno));
        path = buf.data();
        const std::size_t n = std::strlen(text);
        std::size_t done = 0;
        while (done < n) {
            const ssize_t k = ::write(fd, text + done, n - done);
            if (k < 0 && errno == EINTR) continue;
            if (k <= 0) {
                const int e = k < 0 ? errno : EIO;
                close(fd);
                return wb_fail(err, WB_ERR_IO, "%s: cannot write %s: %s", name, path.c_str(), std::strerror(e));
            }
            done += (std::size_t)k;
        }
        if (close(fd) != 0)
            return wb_fail(err, WB_ERR_IO, "%s: cannot write %s: %s", name, path.c_str(), std::strerror(errno));
        return WB_OK;
    }
};

// The loaded skeleton's coordinates by joint name (E.coords), checked:
// each joint there with the dof, and nothing else moving.
void find_coords(Engine &E, const Coord *coords, const char *file)
{
    E.coords = coords;
    if (E.walker->getNumDofs() != 4)
        throw std::runtime_error(std::string("the skeleton loaded from ") + file + " has " +
                                 std::to_string(E.walker->getNumDofs()) + " degrees of freedom, not 4");
    for (int k = 0; k < 4; ++k) {
        const dart::dynamics::Joint *j = E.walker->getJoint(coords[k].joint);
        if (!j || (int)j->getNumDofs() <= coords[k].dof)
            throw std::runtime_error(std::string("the skeleton loaded from ") + file + " has no joint " +
                                     coords[k].joint);
        E.dof[k] = (int)j->getIndexInSkeleton((std::size_t)coords[k].dof);
    }
    for (int i = 0; i < 2; ++i) {
        E.leg[i] = E.walker->getBodyNode(i == 0 ? "leg1" : "leg2");
        if (!E.leg[i])
            throw std::runtime_error(std::string("the skeleton loaded from ") + file + " has no body leg" +
                                     std::to_string(i + 1));
    }
}

// The walker skeleton from its own URDF (DartLoader) or SDF (SdfParser):
// the bodies, inertias and joints as the file says them.  What DART's
// loaders do not read is set as the in-code build sets it (build()):
// gravity (URDF has none; SdfParser reads it only from <physics>, SDF
// 1.4's place, not SDF 1.5+'s <world><gravity>), the initial state (neither
// format holds one DART reads).  A forced mode drops the feet's shapes
// (the law is applied in code; in code they have none).
void load_walker(Engine &E, wb_model_format format, const char *path)
{
    const dart::common::Uri uri = dart::common::Uri::createFromPath(path);
    if (format == WB_FORMAT_URDF) {
        dart::utils::DartLoader loader;
        const dart::dynamics::SkeletonPtr all = loader.parseSkeleton(uri);
        if (!all) throw std::runtime_error(std::string("DartLoader could not read ") + path);
        // world -> ground (fixed) -> leg1 (planar) -> leg2: leg 1 and what
        // it carries become the walker, the ground is left behind
        dart::dynamics::BodyNode *leg1 = all->getBodyNode("leg1");
        if (!leg1) throw std::runtime_error(std::string("the skeleton loaded from ") + path + " has no body leg1");
        E.walker = leg1->split("walker");
        find_coords(E, PLANAR_COORDS, path);
    } else {
        const dart::simulation::WorldPtr w = dart::utils::SdfParser::readWorld(uri);
        if (!w) throw std::runtime_error(std::string("SdfParser could not read ") + path);
        E.walker = w->getSkeleton("walker");
        if (!E.walker) throw std::runtime_error(std::string("the world loaded from ") + path + " has no model walker");
        w->removeSkeleton(E.walker);
        find_coords(E, SDF_COORDS, path);
        wb_model_sdf_dummy_mass(&E.d, E.dummy);
    }
    // rigid: each leg's one collision shape is its foot, kept as a shape
    // and a placement; the nodes go before the skeleton joins a world (a
    // node removed from a skeleton in a world leaves DART's collision group
    // holding it: a later node at its address then collided as it)
    if (E.mode != WB_MODE_FORCED)
        for (int i = 0; i < 2; ++i) {
            if (E.leg[i]->getNumShapeNodes() != 1 || !E.leg[i]->getShapeNode(0)->getCollisionAspect())
                throw std::runtime_error(std::string("the skeleton loaded from ") + path +
                                         " has not one collision shape, the foot, on leg" + std::to_string(i + 1));
            E.file_foot[i] = E.leg[i]->getShapeNode(0)->getShape();
            E.file_foot_at[i] = E.leg[i]->getShapeNode(0)->getRelativeTransform();
        }
    for (std::size_t b = 0; b < E.walker->getNumBodyNodes(); ++b) E.walker->getBodyNode(b)->removeAllShapeNodes();
}

// The modes built from a file: the mode's own model_file() written to a
// temporary file, loaded, removed; then the in-code modes' world.
int dart_file_create(const wb_engine_ops *self, const wb_desc *d, const wb_params *p, void **content, wb_error *err)
{
    const wb_model_format format = (wb_model_format)(self->from_file - 1);
    wb_model_opts o = {};
    o.format = format;
    o.tilted_inertia = format == WB_FORMAT_URDF && self->mode == WB_MODE_FORCED && (int)p->v[P_INERTIA] == 1;
    char *text = nullptr;
    int rc = write_model(self, d, p->v[P_DT], &o, &text, err);
    if (rc != WB_OK) return rc;
    TempFile file;
    rc = file.write(self->name, format == WB_FORMAT_URDF ? ".urdf" : ".sdf", text, err);
    std::free(text);
    if (rc != WB_OK) return rc;
    return wb::guarded(self->name, self->library, err, [&] {
        auto E = new_engine(self, d, p);
        const bool rigid = self->mode == WB_MODE_DEFAULT;
        load_walker(*E, format, file.path.c_str());
        build(*E, rigid ? (int)p->v[P_COLLISION] : 0);
        load_initial_roles(*E);
        *content = E.release();
        return WB_OK;
    });
}

int dart_advance(void *content, const wb_roles *roles, double t_stop, wb_located *ev, wb_error *err)
{
    (void)ev; // the run loop finds the crossings
    Engine *E = static_cast<Engine *>(content);
    return E->guarded(err, [&] {
        E->faulted(WB_CALL_ADVANCE);
        // dt, or the rest to t_stop when that is shorter -- or longer by no
        // more than rounding: a step never leaves a sliver of 1e-13 s for
        // the next, whose contact impulses would be reported over it
        const double t = E->world->getTime();
        const double h = t_stop - t <= E->dt * (1 + 1e-9) ? t_stop - t : E->dt;
        E->world->setTimeStep(h);
        if (E->mode == WB_MODE_FORCED) {
            if (E->d.contact.enabled) E->applyLaw(roles);
        } else {
            check_globals();
            for (int i = 0; i < 2; ++i) E->loaded[i] = E->d.contact.enabled && wb_roles_loaded(roles, i);
            E->geometry(E->applied);
        }
        E->world->step(); // clears the external forces after the step
        if (E->mode != WB_MODE_FORCED) E->readContacts();
        E->world->setTimeStep(E->dt);
        E->steps++;
        return WB_OK;
    });
}

int dart_state(const void *content, double *t, double q[4], double qd[4], wb_error *err)
{
    const Engine *E = static_cast<const Engine *>(content);
    return E->guarded(err, [&] {
        E->faulted(WB_CALL_STATE);
        *t = E->world->getTime();
        E->paper(q, qd);
        return WB_OK;
    });
}

// dart-forced: the law at the state now, the force the next step applies;
// dart-rigid: what DART's contacts applied over the last step.
int dart_forces(const void *content, const wb_roles *roles, wb_foot_force out[2], wb_error *err)
{
    (void)roles; // the feet it does not load: cleared by the caller (engine.h)
    const Engine *E = static_cast<const Engine *>(content);
    return E->guarded(err, [&] {
        E->faulted(WB_CALL_FORCES);
        if (E->mode != WB_MODE_FORCED) {
            for (int i = 0; i < 2; ++i) out[i] = E->applied[i];
            return WB_OK;
        }
        double q[4], qd[4];
        E->paper(q, qd);
        wb_law_at_feet(&E->d, q, qd, out);
        return WB_OK;
    });
}

// dart-rigid before its first step: the geometry, no force.
int dart_forces_at_start(const void *content, const wb_roles *roles, wb_foot_force out[2], wb_error *err)
{
    (void)roles;
    const Engine *E = static_cast<const Engine *>(content);
    return E->guarded(err, [&] {
        E->faulted(WB_CALL_FORCES);
        E->geometry(out);
        return WB_OK;
    });
}

void dart_destroy(void *content)
{
    delete static_cast<Engine *>(content);
}

int dart_stats(const void *content, wb_stat *out, int max)
{
    const Engine *E = static_cast<const Engine *>(content);
    const wb_stat all[] = {{"dt_s", E->dt}, {"steps", (double)E->steps}, {"contacts_per_foot_max", (double)E->contacts_max}};
    return wb_stats_copy(all, (int)(sizeof all / sizeof all[0]), out, max);
}

// The largest |z| [m] of the legs' frames and out-of-plane tilt of their Z
// axes [rad] (exactly 0: a PlanarJoint and a RevoluteJoint about Z move
// only in the plane); NaN if DART failed reading them.
double dart_planarity(const void *content)
{
    const Engine *E = static_cast<const Engine *>(content);
    double worst = 0;
    const int rc = E->guarded(nullptr, [&] {
        for (int i = 0; i < 2; ++i) {
            const Eigen::Isometry3d &X = E->leg[i]->getWorldTransform();
            worst = std::fmax(worst, std::fabs(X.translation()[2]));
            worst = std::fmax(worst, std::fmax(std::fabs(X.linear()(0, 2)), std::fabs(X.linear()(1, 2))));
        }
        return WB_OK;
    });
    return rc == WB_OK ? worst : NAN;
}

// DART's own mass matrix (Skeleton::getMassMatrix, in its coordinates),
// mapped to the paper's.
int dart_mass_matrix(const void *content, double M[4][4], wb_error *err)
{
    const Engine *E = static_cast<const Engine *>(content);
    return E->guarded(err, [&] {
        const Eigen::MatrixXd Md = E->walker->getMassMatrix();
        // DART's rates u = (vx0, vy0, w1, w2 - w1) = T qd_paper
        double T[4][4] = {{0}};
        for (int k = 0; k < 4; ++k) {
            const Coord &c = E->coords[k];
            T[E->dof[k]][c.paper] = 1;
            if (c.rel >= 0) T[E->dof[k]][c.rel] = -1;
        }
        double Mu[4][4];
        for (int a = 0; a < 4; ++a)
            for (int b = 0; b < 4; ++b) Mu[a][b] = Md(a, b);
        wb_mass_to_paper(T, Mu, M);
        // the SDF's dummy links are not the paper's walker
        M[WB_X0][WB_X0] -= E->dummy[0];
        M[WB_Y0][WB_Y0] -= E->dummy[1];
        return WB_OK;
    });
}

// The skeleton's coordinates are the paper's (up to theta2 - theta1): the
// state is set exactly, the world's time kept.
int dart_set_state(void *content, const double q[4], const double qd[4], wb_error *err)
{
    Engine *E = static_cast<Engine *>(content);
    return E->guarded(err, [&] {
        set_paper_state(*E, q, qd);
        return WB_OK;
    });
}

} // namespace

extern "C" {


// Both modes' tables: the same hooks, one create reading the mode.
// Designated initializers, in declaration order (C++).
#define DART_ENGINE(var, NAME, MODE, FLAGS, PARAMS, AT_START, SUMMARY)                                           \
    DART_ENGINE_FROM(var, NAME, MODE, FLAGS, PARAMS, AT_START, SUMMARY, 0, nullptr, 0, dart_create)
#define DART_ENGINE_FROM(var, NAME, MODE, FLAGS, PARAMS, AT_START, SUMMARY, FROM, TWIN, TOL, CREATE)             \
    const wb_engine_ops var = {.name = NAME, .summary = SUMMARY, .mode = MODE, .library = "DART",                 \
                               .version = WB_DART_VERSION, .flags = FLAGS, .from_file = FROM, .code_twin = TWIN,  \
                               .twin_tol = TOL, .variant = 0, .params = PARAMS,                                   \
                               .nparams = (int)(sizeof PARAMS / sizeof PARAMS[0]), .create = CREATE,              \
                               .advance = dart_advance, .state = dart_state, .forces = dart_forces,               \
                               .destroy = dart_destroy, .forces_at_start = AT_START, .stats = dart_stats,         \
                               .planarity = dart_planarity, .native_constants = nullptr,                          \
                               .mass_matrix = dart_mass_matrix, .set_state = dart_set_state, .snippets = nullptr, \
                               .snippet_read = nullptr, .model_file = dart_model_file, .fault = wb::record_fault<Engine>, \
                               .sens_start = nullptr, .sens = nullptr}

DART_ENGINE(wb_engine_dart_forced, "dart-forced", WB_MODE_FORCED, 0u, forced_params, nullptr,
            "PlanarJoint + RevoluteJoint skeleton, the law by addExtForce before each step");
DART_ENGINE(wb_engine_dart_rigid, "dart-rigid", WB_MODE_DEFAULT, WB_ENGINE_PROCESS_GLOBAL | WB_ENGINE_NATIVE_FORCE,
            rigid_params, dart_forces_at_start,
            "DART's rigid LCP contact as a Gazebo user gets it (friction mud), feet switched by a collision filter");
DART_ENGINE_FROM(wb_engine_dart_urdf_forced, "dart-urdf-forced", WB_MODE_FORCED, 0u, urdf_forced_params, nullptr,
                 "dart-forced's walker from its own URDF (DartLoader: world, ground, planar, continuous)",
                 1 + WB_FORMAT_URDF, &wb_engine_dart_forced, WB_DART_URDF_TWIN_TOL, dart_file_create);
DART_ENGINE_FROM(wb_engine_dart_urdf_rigid, "dart-urdf-rigid", WB_MODE_DEFAULT,
                 WB_ENGINE_PROCESS_GLOBAL | WB_ENGINE_NATIVE_FORCE, rigid_params, dart_forces_at_start,
                 "dart-rigid's walker and feet from its own URDF (DartLoader); friction mud and restitution 0 set "
                 "in code (URDF has none), the ground dart-rigid's",
                 1 + WB_FORMAT_URDF, &wb_engine_dart_rigid, WB_DART_URDF_TWIN_TOL, dart_file_create);
DART_ENGINE_FROM(wb_engine_dart_sdf_rigid, "dart-sdf-rigid", WB_MODE_DEFAULT,
                 WB_ENGINE_PROCESS_GLOBAL | WB_ENGINE_NATIVE_FORCE, rigid_params, dart_forces_at_start,
                 "dart-rigid's walker and feet from its own SDF (SdfParser); friction mud and restitution 0 set in "
                 "code (SdfParser drops <surface>), the ground dart-rigid's",
                 1 + WB_FORMAT_SDF, &wb_engine_dart_rigid, WB_DART_SDF_RIGID_TWIN_TOL, dart_file_create);
DART_ENGINE_FROM(wb_engine_dart_sdf_forced, "dart-sdf-forced", WB_MODE_FORCED, 0u, forced_params, nullptr,
                 "dart-forced's walker from its own SDF (SdfParser: sliders x, y with 1e-9 kg dummy links, a "
                 "revolute per leg)",
                 1 + WB_FORMAT_SDF, &wb_engine_dart_forced, WB_DART_SDF_TWIN_TOL, dart_file_create);

} // extern "C"
