/* walkbench — the walker as a model file: the text builder the writers
 * share, and the URDF and SDF of the walker with an engine's contact.
 *
 * `walkbench export` and the engines' model_file hooks (engine.h) write
 * the walker of a description in a format that other software's own
 * loader reads.  The bodies, joints and inertias of URDF and SDF do not
 * depend on the engine and are written here, once; an engine adds its
 * mode's contact in the format's own terms (wb_model_contact).  MJCF is
 * MuJoCo's alone and is written by its adapter (engines/mujoco), with the
 * text builder below.
 *
 * Units are SI (m, kg, kg m^2, s, N/m, N s/m); the frame is docs/model.md
 * §1's: X down the ramp, Y out of it, Z out of the walking plane.
 */
#ifndef WALKBENCH_MODEL_FILE_H
#define WALKBENCH_MODEL_FILE_H

#include <stddef.h>

#include "walkbench/desc.h"
#include "walkbench/engine.h"
#include "walkbench/error.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A growing text: wb_text_add appends, printf-style.  Zero-initialise;
 *  `oom` is set once an allocation failed (every later add is a no-op),
 *  and wb_text_take then gives NULL. */
typedef struct wb_text {
    char *s;
    size_t n, cap;
    int oom;
} wb_text;

/** Appends printf-style text to t. */
void wb_text_add(wb_text *t, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/** t's text, malloc'd, for the caller to free (t is emptied); NULL when an
 *  allocation failed. */
char *wb_text_take(wb_text *t);

/** Writes text to a new temporary file in $TMPDIR (else /tmp) named
 *  after name, whose XXXXXX is replaced (e.g. "walkbench-XXXXXX.urdf"),
 *  and gives its path: for a mode built from its own model file, which
 *  removes it after loading.  WB_ERR_IO naming the file and the system's
 *  reason. */
int wb_write_temp(const char *text, const char *name, char *path, size_t len, wb_error *err);

/** What an engine adds to the walker's URDF or SDF: its mode's contact,
 *  said in the format's terms.  Every field may be NULL / 0. */
typedef struct wb_model_contact {
    const char *mode;        /**< the mode's name, for the header comment */
    double dt;               /**< the mode's fixed step [s] (SDF's
                                  max_step_size); 0: adaptive */
    const char *sdf_surface; /**< SDF: the whole <surface> element of each
                                  foot's <collision>; NULL: a <surface> with
                                  the description's friction only */
    const char *urdf_gazebo; /**< URDF: the elements inside each foot's
                                  <gazebo reference="legN"> (Gazebo's
                                  extension); NULL: none */
    const char *sdf_ground_surface; /**< SDF: the ground's <surface>;
                                         NULL: sdf_surface's rule */
    const char *urdf_gazebo_ground; /**< URDF: inside <gazebo
                                         reference="ground">; NULL: none */
    const char *note;        /**< what the file cannot say of the mode's
                                  contact, for the header comment */
    const char *sdf_physics; /**< SDF: <physics type="..."> ("ode",
                                  "dart", ...); NULL: "ode" */
} wb_model_contact;

/** Negligible mass [kg] (and each principal moment [kg m^2]) of the SDF's
 *  massless links: the carriage `slider_x` always, and `hip` when [model] M
 *  is 0 (SDF has no massless link: its default inertial is 1 kg).  A
 *  loader's mass matrix holds it on the hip's rows: an engine takes it out
 *  again (wb_model_sdf_dummy_mass). */
#define WB_MODEL_DUMMY_MASS 1e-9

/** The dummy mass [kg] the SDF of d adds to the paper's M(q) at
 *  (x0, x0) and (y0, y0): out[0] (X: slider_x and a massless hip), out[1]
 *  (Y: a massless hip). */
void wb_model_sdf_dummy_mass(const wb_desc *d, double out[2]);

/** A leg as one rigid body with the hip point mass hip_mass merged into it
 *  exactly: mass *m = L->m + hip_mass [kg], centre of mass *c below the hip
 *  [m], moment of inertia *I about that centre [kg m^2] (parallel axes).
 *  The URDF's leg 1 and DART's in-code leg 1 are both this, bit for bit. */
void wb_leg_merged(const wb_leg *L, double hip_mass, double *m, double *c, double *I);

/** The walker of d as URDF (o->format must be WB_FORMAT_URDF): *text
 *  malloc'd.  WB_ERR_INPUT when d cannot be said in URDF (the reason names
 *  the key), WB_ERR_NOMEM.  docs/export.md gives the structure. */
int wb_model_urdf(const wb_desc *d, const wb_model_opts *o, const wb_model_contact *c, char **text,
                  wb_error *err);

/** The walker of d as SDF (a <world> with the walker model and the
 *  ground; o->format must be WB_FORMAT_SDF): *text malloc'd.  As
 *  wb_model_urdf. */
int wb_model_sdf(const wb_desc *d, const wb_model_opts *o, const wb_model_contact *c, char **text,
                 wb_error *err);

#ifdef __cplusplus
}
#endif
#endif
