// walkbench example: the exported URDF walked by DART, with the paper's
// contact law and stance/swing rule from the installed core.
//
//   walkbench export table1 --format urdf --engine dart-forced --out w.urdf
//   dart_walk w.urdf table1.ini [T [DT]]
//
// DART's DartLoader reads the walker: leg 1 on a planar joint, leg 2 on a
// revolute joint at the hip.  What the file cannot carry is code here:
// gravity (the ramp, tilted), the step, the initial state (URDF has none),
// and the contact -- the paper's Hertz law with its friction, applied at
// each loaded foot with BodyNode::addExtForce before every World::step, and
// the rule that only a foot in stance is loaded (walkbench's role machine,
// roles.h, driven by the core's run loop).  The feet's collision shapes
// are taken off: the law is the contact (the core computes the foot's
// penetration from the leg's pose).  The program is an engine in the
// core's sense -- one wb_engine_ops table -- so the run loop finds the heel
// strikes and measures the gait as `walkbench run` does: on Table I its
// step length and period equal dart-forced's at the same dt, and its bench
// row's.
//
// Built against an installed walkbench and Debian's DART 6.12 either way
// (P: the install prefix):
//   cmake -S examples -B ex -DCMAKE_PREFIX_PATH=P && cmake --build ex
//   PKG_CONFIG_PATH=P/lib/pkgconfig make -f examples/Makefile dart_walk
// DART's library was compiled, without sanitizers, with Eigen trusting
// glibc's 16-byte aligned malloc; Eigen compiled under AddressSanitizer
// does not (__SANITIZE_ADDRESS__), and would free the vectors DART returns
// as blocks of its own alignment scheme.  A sanitized build of this
// program (as the pkg-config route of a sanitized walkbench is: its Libs
// carry -fsanitize) says what DART assumed.
#if defined(__SANITIZE_ADDRESS__) && !defined(EIGEN_MALLOC_ALREADY_ALIGNED)
#define EIGEN_MALLOC_ALREADY_ALIGNED 1
#endif

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <dart/common/Uri.hpp>
#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/simulation/World.hpp>
#include <dart/utils/urdf/DartLoader.hpp>

#include <walkbench/adapter.h>
#include <walkbench/run.h>
#include <walkbench/scenario.h>

namespace {

std::string file_path;  // the URDF, for create (absolute: DART's URIs need it)
double step = 1e-4;     // the time step [s]: dart-forced's documented one

struct Walker {
    wb_desc d;
    dart::simulation::WorldPtr world;
    dart::dynamics::SkeletonPtr walker;
    dart::dynamics::BodyNode *leg[2];
    double dt;

    // The paper's q and rates from the skeleton's: (x, y, rotation) of the
    // planar joint, then leg 2's angle on leg 1.
    void paper(double q[4], double qd[4]) const
    {
        const Eigen::VectorXd p = walker->getPositions(), v = walker->getVelocities();
        for (int k = 0; k < 3; ++k) {
            q[k] = p[k];
            qd[k] = v[k];
        }
        q[3] = p[3] + q[2];
        qd[3] = v[3] + qd[2];
    }
};

int create(const wb_engine_ops *, const wb_desc *d, const wb_params *, void **content, wb_error *err)
{
    auto w = std::make_unique<Walker>();
    w->d = *d;
    w->dt = step;
    dart::utils::DartLoader loader;
    const auto all = loader.parseSkeleton(dart::common::Uri::createFromPath(file_path));
    dart::dynamics::BodyNode *leg1 = all ? all->getBodyNode("leg1") : nullptr;
    if (!leg1) return wb_fail(err, WB_ERR_INPUT, "%s: DartLoader read no leg1", file_path.c_str());
    w->walker = leg1->split("walker"); // leg 1 and leg 2, without the world and ground links
    w->leg[0] = w->walker->getBodyNode("leg1");
    w->leg[1] = w->walker->getBodyNode("leg2");
    for (std::size_t b = 0; b < w->walker->getNumBodyNodes(); ++b) w->walker->getBodyNode(b)->removeAllShapeNodes();
    w->world = dart::simulation::World::create("walk");
    w->world->setGravity(Eigen::Vector3d(d->g * std::sin(d->gamma), -d->g * std::cos(d->gamma), 0));
    w->world->setTimeStep(w->dt);
    const wb_initial &in = d->init;
    Eigen::Vector4d p(in.x0, in.y0, in.theta1, in.theta2 - in.theta1), v(in.vx0, in.vy0, in.omega1,
                                                                          in.omega2 - in.omega1);
    w->walker->setPositions(p);
    w->walker->setVelocities(v);
    w->world->addSkeleton(w->walker);
    *content = w.release();
    return WB_OK;
}

// One World::step, never past the run loop's stop time, with the law's
// force at each loaded foot.
int advance(void *content, const wb_roles *roles, double t_stop, wb_located *, wb_error *)
{
    Walker *w = static_cast<Walker *>(content);
    const double t = w->world->getTime();
    w->world->setTimeStep(t_stop - t <= w->dt * (1 + 1e-9) ? t_stop - t : w->dt);
    double q[4], qd[4];
    w->paper(q, qd);
    for (int i = 0; i < 2; ++i) {
        wb_ground_contact gc;
        wb_foot_force ff;
        if (!wb_roles_loaded(roles, i) || !wb_law_at_state(&w->d, i, q, qd, &gc, &ff) || !(ff.N > 0)) continue;
        const double F[2] = {ff.N * gc.normal[0] + ff.f, ff.N * gc.normal[1]};
        const double th = q[2 + i], c = std::cos(th), s = std::sin(th);
        const double rx = gc.point[0] - q[0], ry = gc.point[1] - q[1];
        // the force in the world, at its point in the leg's frame (origin the hip)
        w->leg[i]->addExtForce(Eigen::Vector3d(F[0], F[1], 0), Eigen::Vector3d(c * rx + s * ry, -s * rx + c * ry, 0),
                               false, true);
    }
    w->world->step(); // clears the external forces
    w->world->setTimeStep(w->dt);
    return WB_OK;
}

int state(const void *content, double *t, double q[4], double qd[4], wb_error *)
{
    const Walker *w = static_cast<const Walker *>(content);
    *t = w->world->getTime();
    w->paper(q, qd);
    return WB_OK;
}

// The law at each loaded foot now: the force the next step applies.
int forces(const void *content, const wb_roles *roles, wb_foot_force out[2], wb_error *)
{
    const Walker *w = static_cast<const Walker *>(content);
    double q[4], qd[4];
    w->paper(q, qd);
    for (int i = 0; i < 2; ++i) {
        wb_ground_contact gc;
        if (wb_roles_loaded(roles, i)) wb_law_at_state(&w->d, i, q, qd, &gc, &out[i]);
    }
    return WB_OK;
}

void destroy(void *content)
{
    delete static_cast<Walker *>(content);
}

wb_engine_ops dart_from_file()
{
    wb_engine_ops e = {};
    e.name = "dart_walk";
    e.summary = "an exported URDF read by DartLoader, the law by addExtForce";
    e.mode = WB_MODE_FORCED;
    e.library = "DART";
    e.version = "6.12";
    e.create = create;
    e.advance = advance;
    e.state = state;
    e.forces = forces;
    e.destroy = destroy;
    return e;
}

} // namespace

int main(int argc, char **argv)
{
    if (argc < 3) {
        std::fprintf(stderr, "usage: dart_walk URDF SCENARIO [TIME [DT]]\n");
        return 2;
    }
    file_path = std::filesystem::absolute(argv[1]).string();
    if (argc > 4) step = std::atof(argv[4]);
    wb_desc d;
    wb_error err = {};
    if (wb_scenario_load(argv[2], nullptr, 0, &d, &err) != WB_OK) {
        std::fprintf(stderr, "%s\n", err.msg);
        return 2;
    }
    wb_run_opts ro = wb_run_opts_default();
    ro.time = argc > 3 ? std::atof(argv[3]) : d.run.time;
    const wb_engine_ops ops = dart_from_file();
    wb_result r;
    if (wb_run(&d, &ops, &ro, &r, &err) != WB_OK) {
        std::fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    std::printf("%s: %.3f s simulated, %d heel strikes, %s\n", argv[1], r.sim_time, r.strikes,
                r.fell ? r.fall_reason : "walking");
    std::printf("step_length_m %.17g\nstep_period_s %.17g\n", r.summary.step_length, r.summary.step_period);
    /* the gait as `walkbench bench` classifies an engine's: its period at a
     * relative tolerance of 1e-3 (a fixed step aliases the heel strike),
     * the figures over that last cycle -- the bench row's */
    const wb_gait_summary b = wb_gait_summarize(&r.gait, 1e-3);
    std::printf("bench_step_length_m %.17g\nbench_step_period_s %.17g\n", b.step_length, b.step_period);
    const int fell = r.fell;
    wb_result_free(&r);
    return fell ? 1 : 0;
}
