/* walkbench — gait analysis (gait.h). */
#include "walkbench/gait.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

static void open_step(wb_gait *g, double t_start)
{
    memset(&g->open, 0, sizeof g->open);
    g->open.t = t_start; /* start time until the strike closes it */
}

int wb_gait_init(wb_gait *g, const wb_desc *d)
{
    memset(g, 0, sizeof *g);
    g->vd = d->contact.vd;
    g->slope_force = wb_desc_total_mass(d) * d->g * sin(d->gamma);
    open_step(g, 0.0);
    return WB_OK;
}

void wb_gait_free(wb_gait *g)
{
    free(g->steps);
    memset(g, 0, sizeof *g);
}

void wb_gait_interval(wb_gait *g, double t0, double t1, const int stance[2])
{
    if (stance[0] && stance[1] && t1 > t0) g->open.double_support += t1 - t0;
}

void wb_gait_sample(wb_gait *g, const double N[2], const double f[2], const double vt[2])
{
    for (int i = 0; i < 2; ++i) {
        if (g->sampled) g->open.friction_tv += fabs(f[i] - g->last_f[i]);
        g->last_f[i] = f[i];
        if (N[i] > g->open.peak_normal[i]) g->open.peak_normal[i] = N[i];
        if (fabs(f[i]) > g->open.peak_friction[i]) g->open.peak_friction[i] = fabs(f[i]);
        if (N[i] > 0.0 && fabs(vt[i]) > g->vd) g->open.slipped = 1;
    }
    g->sampled = 1;
}

void wb_gait_energy(wb_gait *g, double energy_change, double work_normal, double work_friction,
                    double work_slope)
{
    g->open.energy_change += energy_change;
    g->open.work_normal += work_normal;
    g->open.work_friction += work_friction;
    g->open.work_slope += work_slope;
}

const wb_step *wb_gait_strike(wb_gait *g, int leg, double t, double x_contact,
                              double hip_x, double theta_stance, double theta_trail,
                              int *oom)
{
    if (oom) *oom = 0;
    const int first = g->strikes == 0;
    g->strikes++;
    wb_step s = g->open;
    s.leg = leg;
    s.t = t;
    s.x_contact = x_contact;
    s.hip_x = hip_x;
    s.theta_stance = theta_stance;
    s.theta_trail = theta_trail;
    /* The first strike closes no step: what came before it started from the
     * scenario's state, not from a heel strike.  It is kept as the anchor. */
    if (first) {
        open_step(g, t);
        g->open.x_contact = x_contact;
        g->open.hip_x_start = hip_x;
        return NULL;
    }
    s.length = x_contact - g->open.x_contact;
    s.period = t - g->open.t;
    s.slope_work = s.length > 0.0 && g->slope_force > 0.0 ? g->slope_force * s.length : NAN;
    s.energy_residual = (s.energy_change - s.work_normal - s.work_friction) / s.slope_work;
    s.normal_rel = s.work_normal / s.slope_work;
    s.friction_rel = s.work_friction / s.slope_work;
    if (g->nsteps == g->cap) {
        int cap = g->cap ? 2 * g->cap : 64;
        wb_step *p = realloc(g->steps, (size_t)cap * sizeof *p);
        if (!p) {
            if (oom) *oom = 1;
            return NULL;
        }
        g->steps = p;
        g->cap = cap;
    }
    g->steps[g->nsteps++] = s;
    open_step(g, t);
    g->open.x_contact = x_contact;
    g->open.hip_x_start = hip_x;
    return &g->steps[g->nsteps - 1];
}

static double rel_gap(double a, double b)
{
    const double m = fmax(fabs(a), fabs(b));
    return m > 0.0 ? fabs(a - b) / m : 0.0;
}

enum { CLASSIFY_M = 3 }; /* cycles each period's window spans, twice over */

double wb_gait_spread(const wb_step *steps, int n, int p)
{
    const int window = 2 * p * CLASSIFY_M;
    if (p < 1 || n < window + p) return NAN; /* each compared step needs its partner */
    double worst = 0.0;
    for (int j = n - window; j < n; ++j)
        worst = fmax(worst, fmax(rel_gap(steps[j].length, steps[j - p].length),
                                 rel_gap(steps[j].period, steps[j - p].period)));
    return worst;
}

int wb_gait_classify(const wb_step *steps, int n, double tol)
{
    for (int p = 1; p <= WB_GAIT_MAX_PERIOD; ++p) {
        const double s = wb_gait_spread(steps, n, p);
        if (isnan(s)) break; /* longer periods need more steps still */
        if (s <= tol) return p;
    }
    return 0;
}

wb_gait_summary wb_gait_summarize(const wb_gait *g, double tol)
{
    wb_gait_summary s;
    memset(&s, 0, sizeof s);
    s.period = wb_gait_classify(g->steps, g->nsteps, tol);
    s.cycle_spread = NAN;
    if (s.period) {
        s.spread_period = s.period;
        s.cycle_spread = wb_gait_spread(g->steps, g->nsteps, s.period);
    } else {
        for (int p = 1; p <= WB_GAIT_MAX_PERIOD; ++p) {
            const double sp = wb_gait_spread(g->steps, g->nsteps, p);
            if (isnan(sp)) break;
            if (!(sp >= s.cycle_spread)) {
                s.cycle_spread = sp;
                s.spread_period = p;
            }
        }
    }
    int n = s.period ? s.period : 2;
    if (n > g->nsteps) n = g->nsteps;
    s.cycle_steps = n;
    if (n == 0) {
        s.step_length = s.step_period = s.speed = s.hip_speed = NAN;
        s.peak_normal = s.peak_friction = s.double_support = s.friction_tv = NAN;
        s.energy_residual = s.work_normal = s.work_friction = NAN;
        return s;
    }
    double L = 0, T = 0, ds = 0, tv = 0;
    const wb_step *first = &g->steps[g->nsteps - n];
    for (int j = g->nsteps - n; j < g->nsteps; ++j) {
        const wb_step *st = &g->steps[j];
        L += st->length;
        T += st->period;
        ds += st->double_support;
        tv += st->friction_tv;
        for (int i = 0; i < 2; ++i) {
            s.peak_normal = fmax(s.peak_normal, st->peak_normal[i]);
            s.peak_friction = fmax(s.peak_friction, st->peak_friction[i]);
        }
        s.slipped |= st->slipped;
    }
    s.step_length = L / n;
    s.step_period = T / n;
    s.speed = L / T;
    s.hip_speed = (g->steps[g->nsteps - 1].hip_x - first->hip_x_start) / T;
    s.double_support = ds / n;
    s.friction_tv = tv / n;
    /* the energy books over whole strides: the cycle, twice when it has
     * an odd number of steps (gait.h) */
    int ne = n % 2 ? 2 * n : n;
    if (ne > g->nsteps) ne = g->nsteps;
    double wn = 0, wf = 0, res = 0;
    for (int j = g->nsteps - ne; j < g->nsteps; ++j) {
        const wb_step *st = &g->steps[j];
        wn += st->normal_rel;
        wf += st->friction_rel;
        /* a step without a slope to normalise by leaves the cycle without one */
        if (isnan(st->energy_residual) || isnan(res)) res = NAN;
        else if (fabs(st->energy_residual) > fabs(res)) res = st->energy_residual;
    }
    s.energy_residual = res;
    s.work_normal = wn / ne;
    s.work_friction = wf / ne;
    return s;
}
