/* walkbench — what the MuJoCo adapter's files share (engines/mujoco only).
 *
 * mujoco_engine.c steps the walker and reads it back, mujoco_model.c
 * writes it as MJCF and compiles it, mujoco_snippets.c writes
 * mujoco-native-fixed's contact for a user's own MJCF and reads it back,
 * mujoco_probe.c answers the MuJoCo tests (mujoco_probe.h).  Names here
 * carry the adapter's own prefix, mja_ (MuJoCo's are mj_, mju_).
 */
#ifndef WALKBENCH_MUJOCO_INTERNAL_H
#define WALKBENCH_MUJOCO_INTERNAL_H

#include <mujoco/mujoco.h>

#include "mujoco_engine.h"
#include "walkbench/adapter.h"

enum { MJA_NV = 4 };        /* x0, y0, theta1, theta2: qpos is the paper's q */
#define MJA_IMP_FLOOR 1e-4  /* mjMINIMP: solimp's floor */
/* The hip's mass [kg] when the description has none (model.M = 0): MuJoCo
 * refuses a moving body without mass.  It adds to the x0 and y0 diagonal
 * of MuJoCo's mass matrix only (the hip has no rotation). */
#define MJA_HIP_MASS_FLOOR 1e-9

/* What the MJCF of a mode carries besides the description. */
typedef struct mja_build {
    wb_engine_mode mode;
    double dt;               /* MuJoCo's timestep [s] */
    int integrator;          /* index in the `integrator` parameter's choices */
    int elliptic, noslip;    /* the cone (0 pyramidal), noslip_iterations */
    double impratio;
    /* what a model file carries besides (mja_model_file); 0 / NULL in code */
    const double (*solref)[2];   /* native modes: each foot's solref (NULL: set after loading) */
    const double (*solimp)[5];   /* ... and solimp, with solref */
    int keyframe;                /* 1: the initial state as keyframe 0 */
    int tilted_inertia;          /* wb_model_opts's */
    const char *header;          /* comment lines after <mujoco> (NULL: none) */
} mja_build;

typedef struct mja_eng {
    wb_desc d;               /* the description, copied */
    const char *name;        /* the mode's */
    wb_engine_mode mode;
    double dt, h;            /* the time step, and the last step's [s] */
    mjModel *m;
    mjData *data;            /* the simulation */
    mjData *probe;           /* scratch: forces() and the hooks evaluate states here */
    int foot_geom[2], leg_body[2], ground_geom;
    double norm[2];          /* native: the contact row's normalisation [1/kg] */
    double kp0, kd0;         /* native-fixed spring and damper [N/m, N s/m] */
    double delta_floor;      /* native: the spring's onset floor [m] */
    double q0[MJA_NV], qd0[MJA_NV]; /* the last step's start */
    wb_foot_force applied[2];  /* native modes: what the last step's contact applied */
    wb_foot_force unloaded[2]; /* ... and the feet with no force, at that step's start */
    int warnings[mjNWARNING];  /* MuJoCo's warning counters after the last step */
    int fault;               /* 1 + the wb_engine_call that fails from now on (0: none) */
    mja_build o;             /* what its MJCF was written with (the model file's too) */
    int tilted;              /* a from_file mode's `inertia` (1: tilted, wb_model_opts) */
    int relative;            /* qpos[3] is theta2 - theta1 (compiled from URDF: to_paper) */
    int hip_floor;           /* the model has the hip of MJA_HIP_MASS_FLOOR */
    int format;              /* a from_file mode's wb_model_format (else MJCF) */
    int solref_given;        /* native-fixed's solref0, solref1 given as is (not from kp, kd) */
} mja_eng;

/* ---- the model (mujoco_model.c) ---------------------------------------------- */


/* The walker of d as MJCF text for the mode o describes (malloc'd; NULL:
 * out of memory): a hip body "hip" on slide joints "x0", "y0", legs
 * "leg1", "leg2" on hinges "theta1", "theta2", foot geoms "foot1",
 * "foot2", the ground plane "ground".  Calls nothing of MuJoCo's. */
char *mja_walker_xml(const wb_desc *d, const mja_build *o);

/* Compiles MJCF text from memory (mj_loadXML through a VFS).  NULL with
 * MuJoCo's message, on one line, in err. */
mjModel *mja_load_xml(const char *xml, char *err, int errlen);

/* MuJoCo's normalisation [1/kg] of a contact row of leg body `body`
 * against the ground at solimp's floor, for friction mu, the cone and
 * impratio: a direct solref (-kp A, -kd A) then gives a spring kp [N/m]
 * and a damper kd [N s/m] (the derivation is at the definition). */
double mja_normalisation(const mjModel *m, int body, double mu, int elliptic, double impratio);

/* ---- the engine (mujoco_engine.c) ---------------------------------------------- */

/* The native_constants hook (the names in mujoco_engine.h). */
int mja_native_constants(const void *content, wb_native_const *out, int max);

/* ---- the snippets (mujoco_snippets.c): mujoco-native-fixed's hooks ------------- */

int mja_snippets(const void *content, wb_snippet *out, int max);
int mja_snippet_read(const wb_engine_ops *self, const wb_snippet *sn, wb_params *p, wb_error *err);

#endif
