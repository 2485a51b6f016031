/* walkbench — what the model-file tests ask of the formats' own parsers
 * (libsdformat, urdfdom) and of DART's loaders (SdfParser, DartLoader):
 * C++ behind a C interface, compiled into tests/test_model_files only.
 * Units SI, as model_file.h. */
#ifndef WALKBENCH_MODEL_FILES_PROBE_H
#define WALKBENCH_MODEL_FILES_PROBE_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/** A link's inertial as a parser reads it. */
typedef struct wb_probe_link {
    char name[32];
    double mass;      /**< [kg] */
    double com[3];    /**< centre of mass in the link's frame [m] */
    double rpy[3];    /**< the inertial frame's rotation (roll, pitch, yaw) [rad] */
    double moi[3][3]; /**< libsdformat: the inertia about the centre of mass in the LINK's axes (the
                           inertial pose's rotation applied, Inertiald::Moi); urdfdom: as written (in the
                           inertial frame's axes) [kg m^2] */
} wb_probe_link;

/** Parses text with libsdformat 12 (sdf::Root::LoadSdfString, warnings and
 *  unrecognised elements made errors), capturing what it prints on stderr.
 *  Returns the number of problems (errors, and 1 more if anything was
 *  printed), with the first of them in diag; fills links with every link
 *  of the world's models (*n of at most max). */
int wb_probe_sdformat(const char *text, char *diag, size_t ndiag, wb_probe_link *links, int max, int *n);

/** Parses text with urdfdom (urdf::parseURDF): 0 and every link with an
 *  inertial (*n of at most max), or -1 when it fails.  *planar / *hinge:
 *  1 when joint leg1_planar is URDF's `planar` / joint hip `continuous`
 *  about Z. */
int wb_probe_urdfdom(const char *text, wb_probe_link *links, int max, int *n, int *planar, int *hinge);

/** What DART's loader built from the file at path (a URDF when urdf, else
 *  an SDF world): leg 1's mass and moment about Z at its centre of mass
 *  [kg, kg m^2]; the world's gravity (SDF; URDF: NaN); and foot 1's
 *  DynamicsAspect: friction (primary, secondary), restitution, slip
 *  compliances.  Returns 0, or -1 when the loader failed. */
typedef struct wb_probe_dart {
    double leg1_mass, leg1_izz;
    double gravity[3];
    double friction, friction2, restitution, slip1, slip2;
} wb_probe_dart;
int wb_probe_dart_load(const char *path, int urdf, wb_probe_dart *out);

#ifdef __cplusplus
}
#endif
#endif
