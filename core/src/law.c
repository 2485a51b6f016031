/* walkbench — the contact law (law.h). */
#include "walkbench/law.h"

#include <math.h>

double wb_law_step(double x, double x0, double h0, double x1, double h1, double *dh)
{
    if (x <= x0) {
        if (dh) *dh = 0.0;
        return h0;
    }
    if (x >= x1) {
        if (dh) *dh = 0.0;
        return h1;
    }
    const double w = x1 - x0, D = (x - x0) / w;
    if (dh) *dh = (h1 - h0) * 6.0 * D * (1.0 - D) / w;
    return h0 + (h1 - h0) * D * D * (3.0 - 2.0 * D);
}

double wb_law_normal(const wb_contact *c, double delta, double delta_dot,
                     double *dN_ddelta, double *dN_drate)
{
    if (dN_ddelta) *dN_ddelta = 0.0;
    if (dN_drate) *dN_drate = 0.0;
    if (!(delta > 0.0)) return 0.0;
    const double s = sqrt(delta), d32 = delta * s;
    const double N = d32 * (c->k + c->c * delta_dot);
    if (N <= 0.0) return 0.0; /* no adhesion */
    if (dN_ddelta) *dN_ddelta = 1.5 * s * (c->k + c->c * delta_dot);
    if (dN_drate) *dN_drate = c->c * d32;
    return N;
}

/* Hollars' curve as Simbody 3.7's HuntCrossleyForceImpl::calcForce has it
 * (Simbody/src/HuntCrossleyForce.cpp): with u = |v| / vt,
 *   |mu| = min(u, 1) (mud + 2 (mus - mud) / (1 + u^2)) + muv |v|,
 * against the slip.  Here vt = vs (both curves peak at mus there) and
 * muv = 0 (the paper's law has no viscous friction; simbody-native sets
 * Simbody's to 0).  Continuous, odd, zero at 0, with a kink at |v| = vs
 * (slope mud from below, -(mus - mud) from above, per vs). */
static double hollars(const wb_contact *c, double v, double *dmu)
{
    const double u = fabs(v) / c->vs, D = c->mus - c->mud, q = 1.0 + u * u;
    const double sgn = (v > 0.0) - (v < 0.0);
    double g, dg;
    if (u < 1.0) {
        g = u * (c->mud + 2.0 * D / q);
        dg = c->mud + 2.0 * D * (1.0 - u * u) / (q * q);
    } else {
        g = c->mud + 2.0 * D / q;
        dg = -4.0 * D * u / (q * q);
    }
    if (dmu) *dmu = -dg / c->vs; /* d|v|/dv = sgn, and -sgn * sgn = -1 (also at v = 0) */
    return -sgn * g;
}

double wb_law_friction_coef(const wb_contact *c, double v, double *dmu)
{
    if (c->friction == WB_FRICTION_HOLLARS) return hollars(c, v, dmu);
    /* The five pieces of docs/model.md §5; each STEP is flat outside its interval,
     * so choosing the piece by v is exact at the joints. */
    if (v <= -c->vs)
        return wb_law_step(v, -c->vd, c->mud, -c->vs, c->mus, dmu);
    if (v < c->vs)
        return wb_law_step(v, -c->vs, c->mus, c->vs, -c->mus, dmu);
    return wb_law_step(v, c->vs, -c->mus, c->vd, -c->mud, dmu);
}

void wb_law_eval_at(const wb_contact *c, double delta, double delta_dot, double vt, wb_law_eval *out)
{
    out->N = wb_law_normal(c, delta, delta_dot, &out->dN_ddelta, &out->dN_drate);
    out->mu = wb_law_friction_coef(c, vt, &out->dmu_dvt);
    out->f = out->mu * out->N;
    out->df_ddelta = out->mu * out->dN_ddelta;
    out->df_drate = out->mu * out->dN_drate;
    out->df_dvt = out->dmu_dvt * out->N;
}

double wb_law_elastic_energy(const wb_contact *c, double delta)
{
    return delta > 0.0 ? 0.4 * c->k * delta * delta * sqrt(delta) : 0.0;
}
