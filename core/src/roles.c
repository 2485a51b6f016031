/* walkbench — the stance/swing role machine (roles.h). */
#include "walkbench/roles.h"

#include <math.h>

#include "walkbench/geometry.h"
#include "walkbench/walker.h"

static double delta_of(const wb_desc *d, int i, const double q[4])
{
    return wb_foot_penetration(d, i, q, NULL);
}

void wb_roles_init(wb_roles *r, const wb_desc *d, const double q[4])
{
    for (int i = 0; i < 2; ++i) {
        const double delta = delta_of(d, i, q);
        r->role[i] = delta > 0.0 ? WB_STANCE : WB_SWING;
        r->armed[i] = r->role[i] == WB_SWING && q[WB_TH1 + i] > q[WB_TH1 + 1 - i];
        r->ready[i] = r->armed[i] && delta <= 0.0;
    }
    r->t_last_strike = 0.0;
    r->revision = 0;
}

void wb_guards(const wb_desc *d, const wb_roles *r, double t, const double q[4],
               double g[WB_NGUARDS])
{
    const double lmin = fmin(d->leg[0].l, d->leg[1].l);
    g[WB_G_DELTA1] = delta_of(d, 0, q);
    g[WB_G_DELTA2] = delta_of(d, 1, q);
    g[WB_G_AHEAD] = q[WB_TH1] - q[WB_TH2];
    g[WB_G_HIP] = q[WB_Y0] - 0.5 * lmin;
    g[WB_G_QUIET] = t - r->t_last_strike - d->run.quiet;
}

wb_event_kind wb_roles_cross(const wb_desc *d, wb_roles *r, int guard, int dir,
                             double t, const double q[4], int *leg)
{
    if (leg) *leg = -1;
    switch (guard) {
    case WB_G_DELTA1:
    case WB_G_DELTA2: {
        const int i = guard - WB_G_DELTA1;
        if (leg) *leg = i;
        if (r->role[i] == WB_STANCE && dir < 0) { /* rule 2: lift-off */
            r->role[i] = WB_SWING;
            r->armed[i] = q[WB_TH1 + i] > q[WB_TH1 + 1 - i]; /* rule 3 */
            r->ready[i] = r->armed[i]; /* its foot has just come out */
            r->revision++;
            return WB_EV_LIFTOFF;
        }
        if (r->role[i] == WB_SWING && r->armed[i] && !r->ready[i] && dir < 0) {
            r->ready[i] = 1; /* rule 4: out of the ground since arming */
            r->revision++;
            return WB_EV_READY;
        }
        if (r->role[i] == WB_SWING && r->ready[i] && dir > 0) { /* rule 4 */
            r->role[i] = WB_STANCE;
            r->armed[i] = r->ready[i] = 0;
            r->t_last_strike = t;
            r->revision++;
            return WB_EV_HEEL_STRIKE;
        }
        return WB_EV_NONE;
    }
    case WB_G_AHEAD: {
        /* theta1 - theta2 upwards: leg 1 passes leg 2; downwards: leg 2
         * passes leg 1.  Only a swing leg that is not yet armed cares. */
        const int i = dir > 0 ? 0 : 1;
        if (leg) *leg = i;
        if (r->role[i] == WB_SWING && !r->armed[i]) {
            r->armed[i] = 1;
            /* A foot still in the ground must come out first (rule 4). */
            r->ready[i] = delta_of(d, i, q) <= 0.0;
            r->revision++;
            return WB_EV_ARM;
        }
        return WB_EV_NONE;
    }
    case WB_G_HIP:
        return dir < 0 ? WB_EV_FALL_HIP : WB_EV_NONE;
    case WB_G_QUIET:
        return dir > 0 ? WB_EV_FALL_QUIET : WB_EV_NONE;
    default:
        WB_ASSERT(0 && "unknown guard");
        return WB_EV_NONE;
    }
}

const char *wb_event_name(wb_event_kind k)
{
    switch (k) {
    case WB_EV_LIFTOFF: return "liftoff";
    case WB_EV_ARM: return "arm";
    case WB_EV_READY: return "ready";
    case WB_EV_HEEL_STRIKE: return "heel_strike";
    case WB_EV_FALL_HIP: return "fall_hip";
    case WB_EV_FALL_QUIET: return "fall_quiet";
    case WB_EV_NONE: break;
    }
    return "none";
}
