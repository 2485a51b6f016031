/* walkbench — the run loop: one engine, the role machine, the gait analysis.
 *
 * Shared by every engine unchanged.  A fall or a divergence is a result,
 * never an error: wb_run() fails only when the engine cannot be built.
 */
#ifndef WALKBENCH_RUN_H
#define WALKBENCH_RUN_H

#include "walkbench/engine.h"
#include "walkbench/gait.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The work budget of a run on an adaptive engine (WB_ENGINE_ADAPTIVE;
 *  docs/model.md §7): an engine that takes more than WB_BUDGET_STEPS
 *  advances (its integrator's steps, each root it stops at included) while
 *  its simulated time moves less than WB_BUDGET_WINDOW has diverged, with
 *  that as its reason: more than 2e6 steps per simulated second, a mean
 *  step under 0.5 us.  The most any normal run was measured to take in
 *  any 10 ms is 3721 (the reference at the corner of its parameter table,
 *  rtol 1e-14 and atol 1e-16, on Table II; Simbody's at its tightest, 2999),
 *  697 at the tightest documented tolerances (rtol 1e-10, atol 1e-11),
 *  161-351 at the defaults: a margin of 5 at the corners, 29 to 120
 *  elsewhere.  A fixed-step engine makes exactly time / dt advances, each
 *  with its solver's iterations bounded by its own parameters: its work is
 *  known in advance, and is not counted. */
#define WB_BUDGET_STEPS 20000
#define WB_BUDGET_WINDOW 0.01 /* [s] */

/** One sample of the trajectory. */
typedef struct wb_sample {
    double t;                /**< [s] */
    double q[4], qd[4];      /**< the paper's coordinates and rates */
    wb_foot_force foot[2];   /**< forces applied at each foot */
    wb_role role[2];
    int armed[2];
    wb_event_kind event;     /**< WB_EV_NONE, or the event at this sample */
    int event_leg;           /**< its leg, -1 if none */
} wb_sample;

typedef void (*wb_sample_fn)(void *user, const wb_sample *s);
typedef void (*wb_progress_fn)(void *user, double fraction);

/** How to run: limits and observers.  Start from wb_run_opts_default(). */
typedef struct wb_run_opts {
    double time;            /**< time limit [s]; <= 0: the description's */
    int steps;              /**< heel-strike limit; < 0: the description's, 0: none.
                                 The run ends with the engine step in which
                                 that strike was found (at the strike for an
                                 engine that locates events); the crossings
                                 after it in that step are not applied */
    wb_sample_fn on_sample; /**< nullable: every output_dt and at every event */
    wb_progress_fn on_progress; /**< nullable: now and then (every 1 % at
                                     most), the fraction done: the larger of
                                     the time's and the strikes' (steps,
                                     stop_strike), never decreasing, 1 once at
                                     the end */
    int past_falls;         /**< 1: carry on after a fall (for studies of
                                 the equations); 0 (default): stop there */
    int stop_strike;        /**< > 0: stop stop_delay after this heel strike
                                 (exactly: the last step is shortened to end
                                 there), for return maps and continuation.
                                 A fixed-step engine has already stepped past
                                 the strike when it is found: a delay shorter
                                 than the rest of that step ends the run at
                                 that step's end instead */
    double stop_delay;      /**< [s], with stop_strike */
    void *user;
} wb_run_opts;

/** The energy books of a run, over all of it (docs/model.md §7): the
 *  mechanical energy E = T + V (kinetic, and potential in the ramp's
 *  gravity; no elastic energy of the feet), the work of the contact forces
 *  each engine reports (normal N and friction f at the contact point it
 *  reports, cop) through the velocity of the leg's material point there,
 *  computed from the engine's state (q, qd) by the core's geometry
 *  (wb_leg_point_velocity), and gravity's work.  Over each engine advance
 *  an adaptive engine's contact power is integrated on its steps' ends (a
 *  cubic through the last samples), a fixed-step engine's held force by
 *  the energy of its impulse (docs/model.md §7 says why).  The same books
 *  per step are in each wb_step. */
typedef struct wb_energy_books {
    double e_start, e_end;  /**< E at the run's start and end [J] */
    double work_normal;     /**< the normal forces' work [J] */
    double work_friction;   /**< the friction forces' work [J] */
    double work_slope;      /**< gravity's work, -(change of V) [J] */
    double residual;        /**< e_end - e_start - work_normal - work_friction [J]:
                                 energy the engine made (> 0) or lost (< 0)
                                 that no force accounts for */
} wb_energy_books;

/** The verdict and figures of one run. */
typedef struct wb_result {
    char engine[32];
    int fell;                 /**< the walker fell (docs/model.md §7) */
    char fall_reason[64];     /**< "hip_below_half_leg", "no_heel_strike",
                                   "nonpositive_step", or "" */
    double fall_time;         /**< [s], NaN if it did not fall */
    int diverged;             /**< the engine failed, the state blew up or
                                   the run broke its work budget */
    int stopped;              /**< ended early by wb_run_stop_request: not a
                                   result (its figures are of a part) */
    char diverge_reason[WB_ERROR_LEN];
    int strikes;              /**< heel strikes */
    wb_gait gait;             /**< every complete step (owned) */
    wb_gait_summary summary;  /**< over the last gait cycle */
    wb_energy_books books;    /**< the energy books of the whole run */
    double sim_time;          /**< simulated [s] */
    double wall_time;         /**< wall-clock [s] */
    double cpu_time;          /**< CPU time of the running thread [s]: on a
                                   shared virtual machine, free of the time
                                   the host took the core away */
    long engine_steps;        /**< advance() calls */
    double final_q[4], final_qd[4]; /**< the state where the run ended */
    int nstats;
    wb_stat stats[16];        /**< the engine's statistics at the end */
    int nparams;              /**< the engine's parameters as run: */
    char param_name[WB_MAX_PARAMS][24];  /**< name, */
    char param_value[WB_MAX_PARAMS][32]; /**< value as text ("derived": from d) */
} wb_result;

wb_run_opts wb_run_opts_default(void);

/** Asks every run of the process to end before its next engine step, with
 *  res->stopped set, until wb_run_stop_clear: a program's way to interrupt
 *  runs deep inside a study (the Python package's SIGINT, for
 *  KeyboardInterrupt).  Async-signal-safe.  The command line never calls
 *  it. */
void wb_run_stop_request(void);
void wb_run_stop_clear(void);
int wb_run_stop_requested(void);

/** Runs d on engine e, with e's parameters from d's settings (engine.h's
 *  wb_params_resolve).  Returns WB_OK with the verdict in *res (to be freed
 *  by wb_result_free), or an error code if a parameter is bad (WB_ERR_INPUT,
 *  naming it) or the engine could not be built. */
int wb_run(const wb_desc *d, const wb_engine_ops *e, const wb_run_opts *ro, wb_result *res,
           wb_error *err);

/** Runs engine e, created for d (wb_engine_create) and in its initial
 *  state, under the role machine started from d's initial state: wb_run
 *  with the engine in the caller's hands (a caller that needs the engine
 *  before or after the run, e.g. to make its library fail).  Every failure
 *  of the engine, in any hook, is the run's verdict ("diverged", with the
 *  engine's message).  Fills *res (to be freed by wb_result_free); e stays
 *  the caller's, to destroy. */
void wb_run_engine(wb_engine *e, const wb_desc *d, const wb_run_opts *ro, wb_result *res);

void wb_result_free(wb_result *res);

/** A native contact's fidelity to the law over a run, as the bench reports
 *  it: the relative difference of each reported normal force from the law
 *  at the engine's own penetration and rate, (N - law) / law, over the
 *  contact phases -- a stance foot where that law carries more than 1 N (a
 *  swing foot passes through the ground without force).  Start from
 *  {.law = &d->contact}. */
typedef struct wb_fidelity {
    const wb_contact *law; /**< the law compared with */
    double sum_sq;         /**< sum of the squared relative differences */
    double worst;          /**< their largest magnitude */
    int n;                 /**< samples counted */
} wb_fidelity;

/** Counts sample s's feet into the wb_fidelity user: a wb_sample_fn. */
void wb_fidelity_sample(void *user, const wb_sample *s);

/** The RMS relative difference of f's samples; NaN with none. */
double wb_fidelity_rms(const wb_fidelity *f);

/** The mechanical energy E = T + V [J] at (q, qd): kinetic, and the
 *  potential in the ramp's gravity (zero at the origin); the energy books'
 *  E.  Pure. */
double wb_mechanical_energy(const wb_desc *d, const double q[4], const double qd[4]);

/** The power [W] of the contact forces F[0..1] (each N along +Y and f along
 *  +X, at its cop) on the legs at the state (q, qd): the normal forces' in
 *  *normal, the friction forces' in *friction (sums over both feet).
 *  Pure. */
void wb_contact_power(const double q[4], const double qd[4], const wb_foot_force F[2], double *normal,
                      double *friction);

/** Total energy [J]: kinetic, gravity, and the elastic energy of the feet
 *  in stance (with q, qd and roles as given). */
double wb_total_energy(const wb_desc *d, const wb_roles *r, const double q[4],
                       const double qd[4]);

#ifdef __cplusplus
}
#endif
#endif
