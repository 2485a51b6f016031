/* walkbench — what the ODE adapter's files share (engines/ode only).
 *
 * ode_engine.c builds the walker and steps the forced and native modes,
 * ode_implicit.c puts the law into the contact rows (ode-implicit),
 * ode_snippets.c writes ode-native-fixed's contact for a user's own ODE or
 * Gazebo setup and reads it back.  Names here carry the adapter's own
 * prefix, ode_ (ODE's are d...).
 */
#ifndef WALKBENCH_ODE_INTERNAL_H
#define WALKBENCH_ODE_INTERNAL_H

#include <ode/ode.h>
#include <setjmp.h>

#include "ode_engine.h"
#include "walkbench/adapter.h"

enum { ODE_MAX_CONTACTS = 4 }; /* per foot: a flat box foot touches at 4 corners */

/* One foot's rows of an ode-implicit step (ode_implicit.c). */
typedef struct ode_row {
    int on;               /* a contact joint this pass */
    wb_ground_contact cg; /* the step-start contact */
    double arm[3];        /* its point relative to the centre of mass */
    double N0;            /* the law at the step's start [N] */
    double a, b;          /* normal row: lambda = a + b r', r' = -J_n v' */
    double f0, fs, vlin;  /* friction row: lambda = f0 + fs (J_t v' - vlin) */
    double S;             /* dN_end/dr' of the last linearization [N s/m] */
    double kp;            /* theta Kt: the spring of ODE's soft-contact form [N/m] */
    double lamN, lamf;    /* what the pass's rows carried [N] */
    double r_row, v_row;  /* -J_n v', J_t v' after the pass [m/s] */
} ode_row;

typedef struct ode_eng {
    wb_desc d;              /* the description, copied */
    const char *name;       /* the mode's */
    wb_engine_mode mode;
    int quick;
    double dt, t;
    dWorldID world;
    dBodyID body[2];
    dJointID hinge, plane[2];
    dGeomID foot[2], ground;
    dJointGroupID contacts;
    dJointFeedback fb[2][ODE_MAX_CONTACTS];
    int ncontacts[2];       /* contact joints this step (native) */
    double kp0, kd0;        /* native-fixed constants [N/m, N s/m] */
    double min_depth;       /* native-fixed: ODE's surface layer [m] (0 otherwise) */
    double max_vel;         /* native-fixed: ODE's cap on the correcting velocity [m/s] */
    double delta_floor;     /* native: the spring's onset floor [m] */
    double theta[2];        /* last leg angles, for unwrapping [rad] */
    wb_foot_force applied[2];
    double contact_pos[2][ODE_MAX_CONTACTS][3]; /* native: the step's contact points */
    double contact_arm[2][3]; /* ... relative to the body's centre of mass then */
    double rate_after[2];     /* native: the penetration rate there after it */
    int fault;                /* 1 + the wb_engine_call the next of which fails (0: none) */
    /* implicit */
    double th_w;              /* theta: weight of the step's end in the normal row */
    int passes;               /* most solves per step */
    double pass_tol;          /* relative residual that ends the passes */
    ode_row row[2];
    long implicit_steps, implicit_solves, unconverged;
    long repairs, bound_unrepaired; /* re-solves for the friction bound */
    double residual_max;      /* largest accepted relative residual (passes > 1) */
} ode_eng;

/* ODE's soft contact row for a spring kp [N/m] and a damper kd [N s/m] at
 * the step h [s]: ERP = h kp / (h kp + kd), CFM = 1 / (h kp + kd) -- the
 * row then carries kp (depth + h rate') + kd rate', the spring-damper by
 * backward Euler (ODE's manual, "Soft constraint and constraint force
 * mixing").  Pure. */
static inline void ode_soft_row(double h, double kp, double kd, double *erp, double *cfm)
{
    *erp = h * kp / (h * kp + kd);
    *cfm = 1.0 / (h * kp + kd);
}

/* The law at foot i now (adapter.h's wb_forced_law): 1 when it acts, with
 * the world force F (nullable) to apply at gc->point (gc nullable). */
int ode_forced_law(const ode_eng *E, const wb_roles *roles, int i, wb_foot_force *ff, wb_ground_contact *gc,
                   double F[3]);

/* Leg i's angle now, continuous across +-pi [rad]. */
double ode_leg_angle(const ode_eng *E, int i);

/* One step of h [s] with ODE's stepper as set (dWorldStep, dWorldQuickStep). */
void ode_world_step(ode_eng *E, double h);

/* ode-implicit's step (the rows, the solves) and its read-back into
 * E->applied, E->theta and E->rate_after (ode_implicit.c). */
void ode_implicit_step(ode_eng *E, const wb_roles *roles, double h);
void ode_implicit_readback(ode_eng *E);

/* The snippets and their read-back (ode_snippets.c): the engine ops'
 * hooks of ode-native-fixed. */
int ode_snippets(const void *content, wb_snippet *out, int max);
int ode_snippet_read(const wb_engine_ops *self, const wb_snippet *sn, wb_params *p, wb_error *err);
/* ode-native-fixed's walker as URDF and SDF for Gazebo classic
 * (ode_snippets.c: the snippet's surface, reused). */
int ode_model_file(const void *content, const wb_model_opts *o, char **text, wb_error *err);

#endif
