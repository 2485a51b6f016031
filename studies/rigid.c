/* walkbench — Garcia et al.'s rigid simplest walker (rigid.h). */
#include "rigid.h"

#include <math.h>
#include <string.h>

typedef struct rigid {
    double gamma; /* slope [rad] */
} rigid;

/* s = (theta, theta', phi, phi'): theta the stance leg's angle from the
 * slope normal, phi the swing leg's angle from the stance leg. */
static void rigid_f(const rigid *R, const double s[4], double ds[4])
{
    const double th = s[0], thd = s[1], ph = s[2];
    const double thdd = sin(th - R->gamma);
    ds[0] = thd;
    ds[1] = thdd;
    ds[2] = s[3];
    ds[3] = thdd + thd * thd * sin(ph) - cos(th - R->gamma) * sin(ph);
}

static void rigid_rk4(const rigid *R, const double s[4], double h, double out[4])
{
    double k1[4], k2[4], k3[4], k4[4], y[4];
    rigid_f(R, s, k1);
    for (int i = 0; i < 4; ++i) y[i] = s[i] + 0.5 * h * k1[i];
    rigid_f(R, y, k2);
    for (int i = 0; i < 4; ++i) y[i] = s[i] + 0.5 * h * k2[i];
    rigid_f(R, y, k3);
    for (int i = 0; i < 4; ++i) y[i] = s[i] + h * k3[i];
    rigid_f(R, y, k4);
    for (int i = 0; i < 4; ++i) out[i] = s[i] + h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
}

/* One step from just after a heel strike to just after the next; returns
 * the step time, *theta_strike the stance angle at the strike.  The swing
 * foot's scuffing while the legs are nearly parallel is ignored, as Garcia
 * et al. do: the strike is the first upward crossing of phi - 2 theta after
 * the first second (phi - 2 theta starts at zero after each impact). */
static double rigid_step(const rigid *R, double s[4], double h, double *theta_strike)
{
    double t = 0.0, n[4];
    for (;;) {
        rigid_rk4(R, s, h, n);
        const double g0 = s[2] - 2 * s[0], g1 = n[2] - 2 * n[0];
        if (t > 1.0 && g0 < 0.0 && g1 >= 0.0) break;
        memcpy(s, n, sizeof n);
        t += h;
    }
    double lo = 0.0, hi = h;
    for (int it = 0; it < 60; ++it) {
        const double m = 0.5 * (lo + hi);
        rigid_rk4(R, s, m, n);
        if (n[2] - 2 * n[0] < 0.0) lo = m;
        else hi = m;
    }
    rigid_rk4(R, s, hi, n);
    t += hi;
    *theta_strike = n[0];
    /* the plastic impact and the legs' exchange (Garcia et al., eq. 6) */
    const double c2 = cos(2 * n[0]);
    s[0] = -n[0];
    s[1] = c2 * n[1];
    s[2] = -2 * n[0];
    s[3] = c2 * (1 - c2) * n[1];
    return t;
}

void wb_rigid_fixed_point(double gamma, double h, double *theta, double *tau)
{
    const rigid R = {gamma};
    double s[4] = {0.20031, -0.19983, 0.40062, -0.01593};
    for (int k = 0; k < 40; ++k) *tau = rigid_step(&R, s, h, theta);
    *theta = fabs(*theta);
}

