/* walkbench — the reference core: the paper's 4-DOF equations (docs/model.md §2)
 * integrated by SUNDIALS CVODE (BDF, Newton iteration, dense direct linear
 * solver, analytic Jacobian), every role event and fall condition located by
 * CVODE's root-finding.  CVODE is CVODES's (CVODE with forward
 * sensitivities, the same functions): on request (sens_start) the state's
 * sensitivities to its initial values are integrated with it, their
 * right-hand side J(y) S from the same analytic Jacobian.
 *
 * The integrator is never re-initialised: the law acts on every "loaded"
 * leg (roles.h), whose force is zero on both sides of each role event, so
 * the right-hand side is the same function before and after it; and the
 * quiet-time guard, which jumps at a heel strike, stays negative across the
 * jump.  Re-initialising at each event was measured to gain nothing in
 * accuracy and to cost steps (docs/convergence.md).
 */
#include "walkbench/reference.h"

#include <cvodes/cvodes.h>
#include <math.h>
#include <nvector/nvector_serial.h>
#include <stdlib.h>
#include <string.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include "walkbench/law.h"
#include "walkbench/walker.h"

enum { NY = 8 };

typedef struct ref {
    wb_desc d;              /* the description, copied */
    const wb_roles *roles;  /* the run loop's, during an advance */
    wb_roles roles0;        /* the initial roles, before the first advance */
    SUNContext ctx;
    void *cvode;
    N_Vector y;
    SUNMatrix A;
    SUNLinearSolver LS;
    double t;
    char cv_msg[WB_ERROR_LEN]; /* CVODE's last error message */
    wb_pose pose;           /* scratch, with the slope's trigonometry set once */
    int at_root;            /* the last CVode call returned at a root */
    int fault;              /* the fault hook's: the next advance asks CVODE for a stop time behind it */
    long base[7];           /* counters from before the last CVodeReInit */
    double rtol;            /* the state's, for the sensitivities' tolerances */
    int stepped;            /* an advance has been made */
    /* forward sensitivities (sens_start): */
    int nsens;              /* k, 0 when off */
    N_Vector *yS;           /* k vectors: S0, then scratch for CVodeGetSens */
    int sens_fresh;         /* no step since sens_start: S is yS itself */
    wb_roles last_roles;    /* the last advance's roles (roles0 before), for sens's F(y) */
    /* J(y) of the last sensitivity right-hand side, reused while y is the
     * same (the staggered corrector's iterations): */
    int jS_valid;
    double jS_y[8], jS[8][8];
} ref;

/* ---- the equations ------------------------------------------------------ */

/* Contact of stance leg i: N, f and their partials with respect to
 * z = (y0, theta_i, xd0, yd0, w_i) (index order below). */
enum { Z_Y0, Z_TH, Z_XD, Z_YD, Z_W, NZ };

typedef struct contact_eval {
    double N, f;
    double dN[NZ], df[NZ];
} contact_eval;

static void contact_at(const wb_desc *d, const wb_pose *p, int i, const double *qd,
                       contact_eval *ce, int want_partials)
{
    const wb_foot ft = wb_walker_foot(d, p, i, qd);
    wb_law_eval law;
    wb_law_eval_at(&d->contact, ft.delta, ft.delta_dot, ft.vt, &law);
    ce->N = law.N;
    ce->f = law.f;
    if (!want_partials) return;
    const wb_leg *L = &d->leg[i];
    const double a = L->l - L->r, w = qd[WB_TH1 + i], s = p->s[i], c = p->c[i];
    /* d(delta)/dz, d(delta_dot)/dz, d(vt)/dz (docs/model.md §3). */
    const double ddel[NZ] = {-1.0, -a * s, 0.0, 0.0, 0.0};
    const double drate[NZ] = {0.0, -a * c * w, 0.0, -1.0, -a * s};
    const double dvt[NZ] = {0.0, -a * w * s, 1.0, 0.0, a * c + L->r};
    /* the chain rule through docs/model.md §3; df/dz grouped as
     * dmu/dvt dvt/dz N + mu dN/dz, which is df_dvt dvt/dz + df_ddelta
     * ddelta/dz + df_drate drate/dz rounded as this Jacobian always was */
    for (int z = 0; z < NZ; ++z) {
        ce->dN[z] = law.dN_ddelta * ddel[z] + law.dN_drate * drate[z];
        ce->df[z] = law.dmu_dvt * dvt[z] * law.N + law.mu * ce->dN[z];
    }
}

/* r = b + Q_contact, the right-hand side of M qdd = r. */
static void rhs_force(const wb_desc *d, const wb_roles *roles, const wb_pose *p,
                      const double *qd, double r[4], contact_eval ce[2], int want_partials)
{
    wb_walker_bias(d, p, qd, r);
    for (int i = 0; i < 2; ++i) {
        memset(&ce[i], 0, sizeof ce[i]);
        if (!d->contact.enabled || !wb_roles_loaded(roles, i)) continue;
        contact_at(d, p, i, qd, &ce[i], want_partials);
        wb_walker_add_contact(d, p, i, ce[i].N, ce[i].f, r);
    }
}

/* M(q) has the block form [[mt I, B], [B^T, diag(I1, I2)]] with B's columns
 * m_i c_i (cos th_i, sin th_i): eliminating the leg rows leaves the 2 x 2
 * Schur complement S = mt I - sum_i b_i b_i^T / I_i for the hip, which is
 * positive definite whenever wb_desc_validate accepted the walker.  Solving
 * with it is exact and several times cheaper than a general 4 x 4
 * factorisation, which dominated the right-hand side's cost. */
typedef struct mass_fact {
    double b[2][2];  /* b_i = m_i c_i (cos, sin) */
    double Iinv[2];  /* 1 / (m_i c_i^2 + J_i) */
    double Sinv[2][2];
} mass_fact;

static int mass_factor(const wb_desc *d, const wb_pose *p, mass_fact *m)
{
    const double mt = wb_desc_total_mass(d);
    double S[2][2] = {{mt, 0.0}, {0.0, mt}};
    for (int i = 0; i < 2; ++i) {
        const wb_leg *L = &d->leg[i];
        const double mc = L->m * L->c;
        m->b[i][0] = mc * p->c[i];
        m->b[i][1] = mc * p->s[i];
        m->Iinv[i] = 1.0 / (L->m * L->c * L->c + L->J);
        for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 2; ++c) S[r][c] -= m->b[i][r] * m->b[i][c] * m->Iinv[i];
    }
    const double det = S[0][0] * S[1][1] - S[0][1] * S[1][0];
    if (!(det > 0.0) || !(S[0][0] > 0.0)) return -1;
    m->Sinv[0][0] = S[1][1] / det;
    m->Sinv[1][1] = S[0][0] / det;
    m->Sinv[0][1] = m->Sinv[1][0] = -S[0][1] / det;
    return 0;
}

/* Overwrites r with M^-1 r. */
static void mass_solve(const mass_fact *m, double r[4])
{
    double h[2] = {r[0], r[1]};
    for (int i = 0; i < 2; ++i) {
        h[0] -= m->b[i][0] * r[2 + i] * m->Iinv[i];
        h[1] -= m->b[i][1] * r[2 + i] * m->Iinv[i];
    }
    r[0] = m->Sinv[0][0] * h[0] + m->Sinv[0][1] * h[1];
    r[1] = m->Sinv[1][0] * h[0] + m->Sinv[1][1] * h[1];
    for (int i = 0; i < 2; ++i)
        r[2 + i] = (r[2 + i] - m->b[i][0] * r[0] - m->b[i][1] * r[1]) * m->Iinv[i];
}

/* The right-hand side at y; p carries the slope's trigonometry and is moved
 * to y here. */
static int rhs_eval(const wb_desc *d, const wb_roles *roles, wb_pose *p, const double *y,
                    double *ydot)
{
    double r[4];
    contact_eval ce[2];
    mass_fact mf;
    wb_walker_pose_move(p, y);
    if (mass_factor(d, p, &mf)) return -1;
    rhs_force(d, roles, p, y + 4, r, ce, 0);
    mass_solve(&mf, r);
    for (int i = 0; i < 4; ++i) {
        ydot[i] = y[4 + i];
        ydot[4 + i] = r[i];
    }
    for (int i = 0; i < NY; ++i)
        if (!isfinite(ydot[i])) return 1;
    return 0;
}

int wb_reference_rhs(const wb_desc *d, const wb_roles *roles, const double y[8],
                     double ydot[8])
{
    wb_pose p = wb_walker_pose(d, y);
    return rhs_eval(d, roles, &p, y, ydot);
}

/* Analytic Jacobian of (qd, M^-1 r) at y, given the accelerations acc there:
 *   d qdd / d q_k  = M^-1 (dr/dq_k - dM/dq_k qdd),  d qdd / d qd_k = M^-1 dr/dqd_k. */
static int jac_eval(const wb_desc *d, const wb_roles *roles, wb_pose *pp, const double *y,
                    const double *acc, double J[8][8])
{
    const double *q = y, *qd = y + 4;
    double r[4];
    contact_eval ce[2];
    mass_fact mf;
    wb_walker_pose_move(pp, q);
    const wb_pose p = *pp;
    if (mass_factor(d, &p, &mf)) return -1;
    rhs_force(d, roles, &p, qd, r, ce, 1);

    /* dr[k][row]: derivative of r by y_k, k = 0..7. */
    double dr[NY][4];
    memset(dr, 0, sizeof dr);
    for (int i = 0; i < 2; ++i) {
        const wb_leg *L = &d->leg[i];
        const double w = qd[WB_TH1 + i], mc = L->m * L->c;
        const double s = p.s[i], c = p.c[i];
        const int kth = WB_TH1 + i, kw = 4 + WB_TH1 + i;
        /* bias terms */
        dr[kth][0] += mc * w * w * c;
        dr[kth][1] += mc * w * w * s;
        dr[kth][2 + i] += -mc * d->g * (c * p.cg + s * p.sg); /* cos(th - gamma) */
        dr[kw][0] += 2.0 * mc * w * s;
        dr[kw][1] += -2.0 * mc * w * c;
        /* dM/dtheta_i times qdd, moved to the right-hand side */
        const double dM0 = -mc * s, dM1 = mc * c; /* entries (0,2+i), (1,2+i) */
        dr[kth][0] -= dM0 * acc[2 + i];
        dr[kth][1] -= dM1 * acc[2 + i];
        dr[kth][2 + i] -= dM0 * acc[0] + dM1 * acc[1];
        if (!d->contact.enabled || !wb_roles_loaded(roles, i)) continue;
        /* contact: Q = (f, N, N a s + f (a c + r)) */
        const double a = L->l - L->r;
        const int kz[NZ] = {WB_Y0, kth, 4 + WB_X0, 4 + WB_Y0, kw};
        for (int z = 0; z < NZ; ++z) {
            const double dN = ce[i].dN[z], df = ce[i].df[z];
            double *col = dr[kz[z]];
            col[0] += df;
            col[1] += dN;
            col[2 + i] += dN * a * s + df * (a * c + L->r);
        }
        dr[kth][2 + i] += ce[i].N * a * c - ce[i].f * a * s;
    }
    memset(J, 0, 8 * sizeof J[0]);
    for (int k = 0; k < NY; ++k) {
        mass_solve(&mf, dr[k]);
        for (int row = 0; row < 4; ++row) J[4 + row][k] = dr[k][row];
    }
    for (int i = 0; i < 4; ++i) J[i][4 + i] = 1.0;
    return 0;
}

int wb_reference_jacobian(const wb_desc *d, const wb_roles *roles, const double y[8],
                          double J[8][8])
{
    double ydot[8];
    wb_pose p = wb_walker_pose(d, y);
    int rc = rhs_eval(d, roles, &p, y, ydot);
    return rc ? rc : jac_eval(d, roles, &p, y, ydot + 4, J);
}

static int f_rhs(sunrealtype t, N_Vector yv, N_Vector ydv, void *user)
{
    (void)t;
    ref *R = user;
    /* > 0 is recoverable: CVODE retries with a smaller step. */
    return rhs_eval(&R->d, R->roles, &R->pose, N_VGetArrayPointer(yv), N_VGetArrayPointer(ydv)) ? 1 : 0;
}

static int f_jac(sunrealtype t, N_Vector yv, N_Vector fy, SUNMatrix Jm, void *user,
                 N_Vector t1, N_Vector t2, N_Vector t3)
{
    (void)t; (void)t1; (void)t2; (void)t3;
    ref *R = user;
    double J[8][8];
    /* fy = F(t, y): its lower half is the accelerations at y. */
    if (jac_eval(&R->d, R->roles, &R->pose, N_VGetArrayPointer(yv), N_VGetArrayPointer(fy) + 4, J))
        return 1;
    for (int r = 0; r < NY; ++r)
        for (int c = 0; c < NY; ++c) SM_ELEMENT_D(Jm, r, c) = J[r][c];
    return 0;
}

/* The sensitivities' right-hand side: S_j' = J(y) S_j, with J the analytic
 * Jacobian of the same vector field (CVODES's own would be a difference
 * quotient). */
static int f_sens(int ns, sunrealtype t, N_Vector yv, N_Vector ydv, N_Vector *yS, N_Vector *ySdot, void *user,
                  N_Vector t1, N_Vector t2)
{
    (void)t; (void)t1; (void)t2;
    ref *R = user;
    const double *y = N_VGetArrayPointer(yv);
    if (!R->jS_valid || memcmp(y, R->jS_y, sizeof R->jS_y) != 0) {
        if (jac_eval(&R->d, R->roles, &R->pose, y, N_VGetArrayPointer(ydv) + 4, R->jS)) return 1;
        memcpy(R->jS_y, y, sizeof R->jS_y);
        R->jS_valid = 1;
    }
    for (int j = 0; j < ns; ++j) {
        const double *S = N_VGetArrayPointer(yS[j]);
        double *Sd = N_VGetArrayPointer(ySdot[j]);
        for (int r = 0; r < NY; ++r) {
            double acc = 0.0;
            for (int c = 0; c < NY; ++c) acc += R->jS[r][c] * S[c];
            Sd[r] = acc;
        }
    }
    return 0;
}

static int f_roots(sunrealtype t, N_Vector yv, sunrealtype *g, void *user)
{
    const ref *R = user;
    wb_guards(&R->d, R->roles, t, N_VGetArrayPointer(yv), g);
    return 0;
}

static void f_err(int code, const char *module, const char *function, char *msg, void *user)
{
    ref *R = user;
    snprintf(R->cv_msg, sizeof R->cv_msg, "%s/%s (%d): %s", module, function, code, msg);
}

/* ---- the engine interface ---------------------------------------------- */

static void ref_destroy(void *content)
{
    ref *R = content;
    if (!R) return;
    /* Reverse order of creation. */
    if (R->cvode) CVodeFree(&R->cvode); /* its sensitivities' memory too */
    if (R->yS) N_VDestroyVectorArray(R->yS, R->nsens);
    if (R->LS) SUNLinSolFree(R->LS);
    if (R->A) SUNMatDestroy(R->A);
    if (R->y) N_VDestroy(R->y);
    if (R->ctx) SUNContext_Free(&R->ctx);
    free(R);
}

/* One helper checks every SUNDIALS call (cvRoberts_dns.c's check_retval). */
static int ok(ref *R, int flag, const char *what, wb_error *err)
{
    if (flag >= 0) return 1;
    wb_fail(err, WB_ERR_SOLVER, "reference: %s failed (%d)%s%s", what, flag,
            R->cv_msg[0] ? ": " : "", R->cv_msg);
    return 0;
}

/* The reference's parameters: CVODE's tolerances and largest step, chosen by
 * the convergence study of docs/convergence.md. */
enum { P_RTOL, P_ATOL, P_MAX_STEP, NPARAMS };
static const wb_param_def ref_params[NPARAMS] = {
    [P_RTOL] = {.name = "rtol", .unit = "-", .type = WB_PARAM_REAL, .def = 1e-6, .lo = 1e-14, .hi = 0.1,
                .help = "CVODE's relative tolerance (docs/convergence.md)"},
    [P_ATOL] = {.name = "atol", .unit = "SI", .type = WB_PARAM_REAL, .def = 1e-9, .lo = 1e-16, .hi = 1.0,
                .help = "CVODE's absolute tolerance, every component of (q, qdot) in its unit"},
    /* from 1e-5 s: a largest step below the steps CVODE takes through a
     * heel strike anyway (tens of us) buys only work, and at 1e-5 s that
     * work is 1e5 steps per simulated second, a twentieth of the run
     * loop's budget (run.h) */
    [P_MAX_STEP] = {.name = "max_step", .unit = "s", .type = WB_PARAM_REAL, .def = 0.01, .lo = 1e-5, .hi = 1.0,
                    .help = "largest step; below the shortest time a swing foot is out of the ground"},
};

static int ref_create(const wb_engine_ops *self, const wb_desc *d, const wb_params *prm, void **content,
                      wb_error *err)
{
    (void)self; /* one mode */
    if (d->foot.shape != WB_FOOT_SPHERE)
        return wb_fail(err, WB_ERR_INPUT,
                       "reference: the reference core integrates the paper's round foot only "
                       "([foot] shape = sphere); a %s foot runs on the 3-D engines",
                       d->foot.shape == WB_FOOT_CAPSULE ? "capsule" : "box");
    ref *R = calloc(1, sizeof *R);
    if (!R) return wb_fail(err, WB_ERR_NOMEM, "reference: out of memory");
    R->d = *d;
    R->rtol = prm->v[P_RTOL];
    wb_roles_init(&R->roles0, d, (const double[4]){d->init.x0, d->init.y0, d->init.theta1, d->init.theta2});
    R->roles = &R->roles0;
    R->last_roles = R->roles0;
    static const double q_origin[4] = {0.0, 0.0, 0.0, 0.0};
    R->pose = wb_walker_pose(d, q_origin); /* slope terms; q set per call */
    int good = SUNContext_Create(NULL, &R->ctx) == 0;
    if (good) good = (R->y = N_VNew_Serial(NY, R->ctx)) != NULL;
    if (good) {
        double *y = N_VGetArrayPointer(R->y);
        const wb_initial *s = &d->init;
        const double y0[NY] = {s->x0, s->y0, s->theta1, s->theta2,
                               s->vx0, s->vy0, s->omega1, s->omega2};
        memcpy(y, y0, sizeof y0);
        good = (R->cvode = CVodeCreate(CV_BDF, R->ctx)) != NULL;
    }
    if (!good) {
        ref_destroy(R);
        return wb_fail(err, WB_ERR_NOMEM, "reference: cannot create the CVODE solver");
    }
    CVodeSetErrHandlerFn(R->cvode, f_err, R);
    good = ok(R, CVodeInit(R->cvode, f_rhs, 0.0, R->y), "CVodeInit", err) &&
           ok(R, CVodeSetUserData(R->cvode, R), "CVodeSetUserData", err) &&
           ok(R, CVodeSStolerances(R->cvode, prm->v[P_RTOL], prm->v[P_ATOL]), "CVodeSStolerances", err) &&
           ok(R, CVodeRootInit(R->cvode, WB_NGUARDS, f_roots), "CVodeRootInit", err) &&
           ok(R, CVodeSetNoInactiveRootWarn(R->cvode), "CVodeSetNoInactiveRootWarn", err) &&
           ok(R, CVodeSetMaxStep(R->cvode, prm->v[P_MAX_STEP]), "CVodeSetMaxStep", err);
    if (good)
        good = ok(R, CVodeSetNonlinConvCoef(R->cvode, WB_REFERENCE_NEWTON_COEF),
                  "CVodeSetNonlinConvCoef", err);
    if (good) {
        R->A = SUNDenseMatrix(NY, NY, R->ctx);
        R->LS = R->A ? SUNLinSol_Dense(R->y, R->A, R->ctx) : NULL;
        good = R->LS && ok(R, CVodeSetLinearSolver(R->cvode, R->LS, R->A), "CVodeSetLinearSolver", err) &&
               ok(R, CVodeSetJacFn(R->cvode, f_jac), "CVodeSetJacFn", err);
        if (!R->LS && good) wb_fail(err, WB_ERR_NOMEM, "reference: cannot create the linear solver");
    }
    if (!good) {
        ref_destroy(R);
        return WB_ERR_SOLVER;
    }
    *content = R;
    return WB_OK;
}

static void counters(const ref *R, long v[7])
{
    CVodeGetNumSteps(R->cvode, &v[0]);
    CVodeGetNumRhsEvals(R->cvode, &v[1]);
    CVodeGetNumJacEvals(R->cvode, &v[2]);
    CVodeGetNumLinSolvSetups(R->cvode, &v[3]);
    CVodeGetNumNonlinSolvIters(R->cvode, &v[4]);
    CVodeGetNumErrTestFails(R->cvode, &v[5]);
    CVodeGetNumGEvals(R->cvode, &v[6]);
}

/* CVODE fails with "Root found at and very near t" (CV_ILL_INPUT) when a
 * root function is exactly 0.0 at the root it just returned and still
 * exactly 0.0 a rounding step later, which happens when a guard moves by
 * less than an ulp in that step (a slowly scuffing point foot in scaled
 * units does).  Restarting the integrator there lets its start-up check
 * (cvRcheck1) set such a guard aside until it moves off zero; its crossing
 * has already been reported.  Only then: a restart drops the BDF history,
 * and restarting at every root would cost accuracy at the default
 * tolerances. */
static int restart_here(ref *R, wb_error *err)
{
    long v[7];
    counters(R, v);
    for (int k = 0; k < 7; ++k) R->base[k] += v[k];
    R->cv_msg[0] = '\0';
    if (!ok(R, CVodeReInit(R->cvode, R->t, R->y), "CVodeReInit", err)) return 0;
    if (R->nsens && !R->sens_fresh) {
        /* the sensitivities at R->t, a fresh start of theirs too (CVodeReInit
         * leaves their history as it was) */
        double t;
        if (!ok(R, CVodeGetSens(R->cvode, &t, R->yS), "CVodeGetSens", err) ||
            !ok(R, CVodeSensReInit(R->cvode, CV_STAGGERED, R->yS), "CVodeSensReInit", err))
            return 0;
        R->sens_fresh = 1;
    }
    return 1;
}

static int ref_advance(void *content, const wb_roles *roles, double t_stop, wb_located *ev, wb_error *err)
{
    ref *R = content;
    R->roles = roles; /* read by the right-hand side during this call */
    R->jS_valid = 0;  /* J depends on the roles too */
    ev->n = 0;
    if (!ok(R, CVodeSetStopTime(R->cvode, t_stop), "CVodeSetStopTime", err)) return WB_ERR_SOLVER;
    if (R->fault && /* a stop time behind the solution: CVODE refuses it (CV_ILL_INPUT) */
        !ok(R, CVodeSetStopTime(R->cvode, R->t - 1.0), "CVodeSetStopTime", err))
        return WB_ERR_SOLVER;
    double t = R->t;
    int flag = CVode(R->cvode, t_stop, R->y, &t, CV_ONE_STEP);
    if (flag == CV_ILL_INPUT && R->at_root) {
        if (!restart_here(R, err) ||
            !ok(R, CVodeSetStopTime(R->cvode, t_stop), "CVodeSetStopTime", err))
            return WB_ERR_SOLVER;
        t = R->t;
        flag = CVode(R->cvode, t_stop, R->y, &t, CV_ONE_STEP);
    }
    if (!ok(R, flag, "CVode", err)) return WB_ERR_SOLVER;
    R->t = t;
    R->stepped = 1;
    R->last_roles = *roles;
    R->sens_fresh = 0;
    R->at_root = flag == CV_ROOT_RETURN;
    if (flag == CV_ROOT_RETURN) {
        int found[WB_NGUARDS];
        if (!ok(R, CVodeGetRootInfo(R->cvode, found), "CVodeGetRootInfo", err)) return WB_ERR_SOLVER;
        for (int k = 0; k < WB_NGUARDS; ++k)
            if (found[k]) {
                ev->guard[ev->n] = k;
                ev->dir[ev->n] = found[k] > 0 ? 1 : -1;
                ev->n++;
            }
    }
    return WB_OK;
}

static int ref_state(const void *content, double *t, double q[4], double qd[4], wb_error *err)
{
    (void)err; /* the state is CVODE's vector itself: nothing to fail */
    const ref *R = content;
    const double *y = N_VGetArrayPointer(R->y);
    *t = R->t;
    memcpy(q, y, 4 * sizeof *q);
    memcpy(qd, y + 4, 4 * sizeof *qd);
    return WB_OK;
}

static int ref_forces(const void *content, const wb_roles *roles, wb_foot_force out[2], wb_error *err)
{
    (void)err; /* the law, evaluated here: nothing to fail */
    const ref *R = content;
    const double *y = N_VGetArrayPointer(R->y);
    wb_pose p = R->pose;
    wb_walker_pose_move(&p, y);
    for (int i = 0; i < 2; ++i) {
        const wb_foot ft = wb_walker_foot(&R->d, &p, i, y + 4);
        contact_eval ce = {0};
        if (R->d.contact.enabled && wb_roles_loaded(roles, i))
            contact_at(&R->d, &p, i, y + 4, &ce, 0);
        out[i] = (wb_foot_force){.N = ce.N, .f = ce.f, .delta = ft.delta, .delta_dot = ft.delta_dot,
                                 .vt = ft.vt, .contacts = ce.N > 0, .cop = {ft.x, ft.y}};
    }
    return WB_OK;
}

/* A new start of the integration at (q, qd), the time kept: CVODE's
 * history belongs to the old state (its counters carry on). */
static int ref_set_state(void *content, const double q[4], const double qd[4], wb_error *err)
{
    ref *R = content;
    double *y = N_VGetArrayPointer(R->y);
    memcpy(y, q, 4 * sizeof *q);
    memcpy(y + 4, qd, 4 * sizeof *qd);
    R->at_root = 0;
    if (R->nsens) { /* they were of the old state */
        if (!ok(R, CVodeSensToggleOff(R->cvode), "CVodeSensToggleOff", err)) return WB_ERR_SOLVER;
        N_VDestroyVectorArray(R->yS, R->nsens);
        R->yS = NULL;
        R->nsens = 0;
    }
    return restart_here(R, err) ? WB_OK : WB_ERR_SOLVER;
}

/* The sensitivities in CVODES's error test (CVodeSetSensErrCon), with
 * tolerances WB_REFERENCE_SENS_TOL rtol (reference.h): without the test
 * their error is not controlled at all, and the map's Jacobian was off by
 * 1e-4 (the contact's stiff phases need steps the state alone does not
 * ask for); with the state's own rtol and atol (atol 1e-14 per unit of s:
 * far below rtol |S| for sensitivities of order 1) the steps were 3.5
 * times as many as the state's alone and the multipliers 3e-9 apart
 * between rtol 1e-11 and 1e-12.  Staggered (the state's corrector first,
 * then the sensitivities' with the same Newton matrix): CV_SIMULTANEOUS
 * gave the same precision five times slower. */
static int ref_sens_start(void *content, int k, const double *S0, wb_error *err)
{
    ref *R = content;
    if (k < 1 || k > NY)
        return wb_fail(err, WB_ERR_INPUT, "reference: %d sensitivities: expected 1 to %d", k, NY);
    if (R->stepped && !restart_here(R, err)) return WB_ERR_SOLVER; /* a fresh start here */
    if (R->nsens != k) {
        if (R->nsens) {
            CVodeSensFree(R->cvode);
            N_VDestroyVectorArray(R->yS, R->nsens);
            R->nsens = 0;
        }
        R->yS = N_VCloneVectorArray(k, R->y);
        if (!R->yS) return wb_fail(err, WB_ERR_NOMEM, "reference: out of memory");
    }
    for (int j = 0; j < k; ++j) memcpy(N_VGetArrayPointer(R->yS[j]), S0 + (size_t)NY * j, NY * sizeof *S0);
    double abstol[NY];
    for (int j = 0; j < k; ++j) abstol[j] = WB_REFERENCE_SENS_TOL * R->rtol;
    int good = R->nsens == k ? ok(R, CVodeSensReInit(R->cvode, CV_STAGGERED, R->yS), "CVodeSensReInit", err)
                             : ok(R, CVodeSensInit(R->cvode, k, CV_STAGGERED, f_sens, R->yS), "CVodeSensInit", err);
    const int had = R->nsens;
    R->nsens = k;
    good = good &&
           ok(R, CVodeSensSStolerances(R->cvode, WB_REFERENCE_SENS_TOL * R->rtol, abstol), "CVodeSensSStolerances",
              err) &&
           ok(R, CVodeSetSensErrCon(R->cvode, SUNTRUE), "CVodeSetSensErrCon", err);
    if (!good) {
        if (!had) { /* nothing half made */
            N_VDestroyVectorArray(R->yS, k);
            R->yS = NULL;
            R->nsens = 0;
        }
        return WB_ERR_SOLVER;
    }
    R->sens_fresh = 1;
    return WB_OK;
}

static int ref_sens(void *content, double *S, double ydot[8], wb_error *err)
{
    ref *R = content;
    if (!R->nsens)
        return wb_fail(err, WB_ERR_INPUT, "reference: no sensitivities asked for (sens_start)");
    if (!R->sens_fresh) {
        double t; /* into yS: S0 is no longer needed */
        if (!ok(R, CVodeGetSens(R->cvode, &t, R->yS), "CVodeGetSens", err)) return WB_ERR_SOLVER;
    }
    for (int j = 0; j < R->nsens; ++j) memcpy(S + (size_t)NY * j, N_VGetArrayPointer(R->yS[j]), NY * sizeof *S);
    wb_pose p = R->pose;
    if (rhs_eval(&R->d, &R->last_roles, &p, N_VGetArrayPointer(R->y), ydot))
        return wb_fail(err, WB_ERR_SOLVER, "reference: the vector field is not finite at the current state");
    return WB_OK;
}

static int ref_stats(const void *content, wb_stat *out, int max)
{
    const ref *R = content;
    long v[7] = {0};
    counters(R, v);
    for (int k = 0; k < 7; ++k) v[k] += R->base[k];
    static const char *const names[7] = {
        "cvode_steps", "rhs_evals", "jac_evals", "lin_setups",
        "newton_iters", "err_test_fails", "root_evals"};
    int n = 0;
    for (; n < 7 && n < max; ++n) out[n] = (wb_stat){names[n], (double)v[n]};
    return n;
}

static int ref_fault(void *content, wb_engine_call call, wb_error *err)
{
    ref *R = content;
    if (call != WB_CALL_ADVANCE)
        return wb_fail(err, WB_ERR_UNSUPPORTED, "reference: its state is CVODE's own vector and its forces the "
                                                "law evaluated here: no library call there can fail");
    R->fault = 1;
    return WB_OK;
}

const wb_engine_ops wb_engine_reference = {
    .name = "reference",
    .summary = "the paper's equations, SUNDIALS CVODE (BDF, Newton, dense, analytic Jacobian), events by root-finding",
    .mode = WB_MODE_REFERENCE,
    .library = "SUNDIALS CVODES",
    .version = SUNDIALS_VERSION,
    .flags = WB_ENGINE_ADAPTIVE | WB_ENGINE_LOCATES_EVENTS,
    .params = ref_params,
    .nparams = NPARAMS,
    .create = ref_create,
    .advance = ref_advance,
    .state = ref_state,
    .forces = ref_forces,
    .destroy = ref_destroy,
    /* no planarity: its state is the paper's planar q, nothing can leave the plane */
    .stats = ref_stats,
    .set_state = ref_set_state,
    .fault = ref_fault,
    .sens_start = ref_sens_start,
    .sens = ref_sens,
};
