// walkbench — the model-file tests' probe of libsdformat, urdfdom and
// DART's loaders (model_files_probe.h).
#include "model_files_probe.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include <unistd.h>

#include <dart/dynamics/BodyNode.hpp>
#include <dart/dynamics/ShapeNode.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/simulation/World.hpp>
#include <dart/utils/sdf/SdfParser.hpp>
#include <dart/utils/urdf/DartLoader.hpp>
#include <sdf/Link.hh>
#include <sdf/Model.hh>
#include <sdf/ParserConfig.hh>
#include <sdf/Root.hh>
#include <sdf/World.hh>
#include <urdf_parser/urdf_parser.h>

namespace {

// What is written on stderr while f runs.
template <class F> std::string stderr_of(F &&f)
{
    std::fflush(stderr);
    FILE *tmp = std::tmpfile();
    const int saved = dup(2);
    if (!tmp || saved < 0) {
        f();
        return "";
    }
    dup2(fileno(tmp), 2);
    f();
    std::fflush(stderr);
    dup2(saved, 2);
    close(saved);
    std::string out;
    std::rewind(tmp);
    char buf[512];
    std::size_t k;
    while ((k = std::fread(buf, 1, sizeof buf, tmp)) > 0) out.append(buf, k);
    std::fclose(tmp);
    return out;
}

void name_copy(char *dst, const std::string &src)
{
    std::snprintf(dst, 32, "%s", src.c_str());
}

} // namespace

extern "C" int wb_probe_sdformat(const char *text, char *diag, size_t ndiag, wb_probe_link *links, int max, int *n)
{
    sdf::ParserConfig cfg;
    cfg.SetWarningsPolicy(sdf::EnforcementPolicy::ERR);
    cfg.SetUnrecognizedElementsPolicy(sdf::EnforcementPolicy::ERR);
    sdf::Root root;
    sdf::Errors errors;
    const std::string printed = stderr_of([&] { errors = root.LoadSdfString(text, cfg); });
    int problems = (int)errors.size() + (printed.empty() ? 0 : 1);
    std::string first = !errors.empty() ? errors[0].Message() : printed;
    std::snprintf(diag, ndiag, "%s", first.c_str());
    *n = 0;
    if (!errors.empty() || root.WorldCount() != 1) return problems + (errors.empty() ? 1 : 0);
    const sdf::World *w = root.WorldByIndex(0);
    for (uint64_t m = 0; m < w->ModelCount(); ++m) {
        const sdf::Model *model = w->ModelByIndex(m);
        for (uint64_t l = 0; l < model->LinkCount() && *n < max; ++l) {
            const sdf::Link *link = model->LinkByIndex(l);
            wb_probe_link &out = links[(*n)++];
            name_copy(out.name, link->Name());
            const ignition::math::Inertiald &in = link->Inertial();
            out.mass = in.MassMatrix().Mass();
            const ignition::math::Pose3d &p = in.Pose();
            for (int i = 0; i < 3; ++i) {
                out.com[i] = p.Pos()[i];
                out.rpy[i] = p.Rot().Euler()[i];
            }
            const ignition::math::Matrix3d I = in.Moi();
            for (int i = 0; i < 3; ++i)
                for (int j = 0; j < 3; ++j) out.moi[i][j] = I(i, j);
        }
    }
    return problems;
}

extern "C" int wb_probe_urdfdom(const char *text, wb_probe_link *links, int max, int *n, int *planar, int *hinge)
{
    *n = 0;
    *planar = *hinge = 0;
    urdf::ModelInterfaceSharedPtr model;
    stderr_of([&] { model = urdf::parseURDF(text); }); // (its console: nothing to check but the result)
    if (!model) return -1;
    std::vector<urdf::LinkSharedPtr> all;
    model->getLinks(all);
    for (const auto &link : all) {
        if (!link->inertial || *n >= max) continue;
        wb_probe_link &out = links[(*n)++];
        name_copy(out.name, link->name);
        const urdf::Inertial &in = *link->inertial;
        out.mass = in.mass;
        out.com[0] = in.origin.position.x;
        out.com[1] = in.origin.position.y;
        out.com[2] = in.origin.position.z;
        in.origin.rotation.getRPY(out.rpy[0], out.rpy[1], out.rpy[2]);
        const double I[3][3] = {{in.ixx, in.ixy, in.ixz}, {in.ixy, in.iyy, in.iyz}, {in.ixz, in.iyz, in.izz}};
        std::memcpy(out.moi, I, sizeof I);
    }
    const urdf::JointConstSharedPtr p = model->getJoint("leg1_planar"), h = model->getJoint("hip");
    *planar = p && p->type == urdf::Joint::PLANAR && p->axis.z == 1;
    *hinge = h && h->type == urdf::Joint::CONTINUOUS && h->axis.z == 1 && h->axis.x == 0 && h->axis.y == 0;
    return 0;
}

extern "C" int wb_probe_dart_load(const char *path, int urdf, wb_probe_dart *out)
{
    *out = wb_probe_dart{};
    const dart::common::Uri uri = dart::common::Uri::createFromPath(path);
    dart::dynamics::SkeletonPtr skel;
    out->gravity[0] = out->gravity[1] = out->gravity[2] = NAN;
    if (urdf) {
        dart::utils::DartLoader loader;
        skel = loader.parseSkeleton(uri);
    } else {
        const dart::simulation::WorldPtr w = dart::utils::SdfParser::readWorld(uri);
        if (!w) return -1;
        skel = w->getSkeleton("walker");
        for (int i = 0; i < 3; ++i) out->gravity[i] = w->getGravity()[i];
    }
    if (!skel) return -1;
    const dart::dynamics::BodyNode *leg1 = skel->getBodyNode("leg1");
    if (!leg1) return -1;
    out->leg1_mass = leg1->getMass();
    out->leg1_izz = leg1->getInertia().getMoment()(2, 2);
    const dart::dynamics::ShapeNode *foot = nullptr;
    for (std::size_t k = 0; k < leg1->getNumShapeNodes(); ++k)
        if (leg1->getShapeNode(k)->getDynamicsAspect()) foot = leg1->getShapeNode(k);
    if (!foot) return -1;
    const dart::dynamics::DynamicsAspect *a = foot->getDynamicsAspect();
    out->friction = a->getPrimaryFrictionCoeff();
    out->friction2 = a->getSecondaryFrictionCoeff();
    out->restitution = a->getRestitutionCoeff();
    out->slip1 = a->getPrimarySlipCompliance();
    out->slip2 = a->getSecondarySlipCompliance();
    return 0;
}
