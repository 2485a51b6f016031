/* walkbench — the engine adapters' shared glue (adapter.h). */
#include "walkbench/adapter.h"
#include "walkbench/walker.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

void wb_leg_body(const wb_desc *d, int leg, const double q[4], const double qd[4], wb_body_state *b)
{
    const wb_leg *L = &d->leg[leg];
    const double th = q[WB_TH1 + leg], w = qd[WB_TH1 + leg];
    const double s = sin(th), c = cos(th);
    b->com[0] = q[WB_X0] + L->c * s;
    b->com[1] = q[WB_Y0] - L->c * c;
    b->com[2] = 0.0;
    b->theta = th;
    b->v[0] = qd[WB_X0] + L->c * w * c;
    b->v[1] = qd[WB_Y0] + L->c * w * s;
    b->v[2] = 0.0;
    b->omega = w;
}

void wb_leg_initial_body(const wb_desc *d, int leg, wb_body_state *b)
{
    const wb_initial *s = &d->init;
    const double q[4] = {s->x0, s->y0, s->theta1, s->theta2}, qd[4] = {s->vx0, s->vy0, s->omega1, s->omega2};
    wb_leg_body(d, leg, q, qd, b);
}

double wb_unwrap_angle(double raw, double prev)
{
    /* Far from prev, the turns in one go: steps of 2 pi from raw to prev
     * take as many iterations as turns between them, and never end where
     * 2 pi is below prev's rounding (prev = 1e300 hung ODE's run). */
    if (fabs(raw - prev) > 8 * M_PI) return raw - 2 * M_PI * round((raw - prev) / (2 * M_PI));
    while (raw - prev > M_PI) raw -= 2 * M_PI;
    while (raw - prev < -M_PI) raw += 2 * M_PI;
    return raw;
}

double wb_step_size(double t, double dt, double t_stop)
{
    return (t_stop - t < dt && t_stop - t > 1e-12) ? t_stop - t : dt;
}

void wb_law_at_contact(const wb_contact *c, const wb_ground_contact *gc, const double v[3],
                       wb_foot_force *ff, double F[3])
{
    const double *n = gc->normal;
    /* the penetration rate along the normal (out of the ground); the slip
     * along the ground's +X */
    const double rate = -(v[0] * n[0] + v[1] * n[1] + v[2] * n[2]);
    const double N = wb_law_normal(c, gc->depth, rate, NULL, NULL);
    const double f = wb_law_friction_coef(c, v[0], NULL) * N;
    *ff = (wb_foot_force){.N = N, .f = f, .delta = gc->depth, .delta_dot = rate, .vt = v[0],
                          .contacts = N > 0, .cop = {gc->point[0], gc->point[1]}};
    if (F) {
        F[0] = N * n[0] + f;
        F[1] = N * n[1];
        F[2] = N * n[2];
    }
}

int wb_forced_law(const wb_desc *d, const wb_roles *roles, int leg, const double q[4],
                  const wb_leg_probe *probe, wb_foot_force *ff, wb_ground_contact *gc, double F[3])
{
    wb_ground_contact here;
    if (!gc) gc = &here;
    if (d->contact.enabled && wb_roles_loaded(roles, leg) && probe->contact(probe->engine, leg, gc)) {
        double v[3];
        probe->point_vel(probe->engine, leg, gc->point, v);
        wb_law_at_contact(&d->contact, gc, v, ff, F);
        return 1;
    }
    /* no force: the foot's lowest point at q, and its material point's
     * velocity there */
    double x, v[3];
    const double delta = wb_foot_penetration(d, leg, q, &x);
    const double p[3] = {x, -delta, 0.0};
    probe->point_vel(probe->engine, leg, p, v);
    *ff = (wb_foot_force){.delta = delta, .delta_dot = -v[1], .vt = v[0], .cop = {x, -delta}};
    if (F) F[0] = F[1] = F[2] = 0.0;
    return 0;
}

int wb_foot_contact_at(const wb_desc *d, int leg, const double q[4], const double qd[4], wb_ground_contact *gc,
                       wb_foot_force *ff)
{
    const double th = q[WB_TH1 + leg], c = cos(th), s = sin(th), ci = d->leg[leg].c;
    const double R[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
    const double com[3] = {q[WB_X0] + ci * s, q[WB_Y0] - ci * c, 0.0};
    double x;
    *ff = (wb_foot_force){.delta = wb_foot_penetration(d, leg, q, &x)};
    const int in = wb_foot_ground_contact(d, leg, com, R, 0, gc) == 1;
    const double at[2] = {in ? gc->point[0] : x, in ? gc->point[1] : -ff->delta};
    /* the velocity of the leg's material point there */
    double v[2];
    wb_leg_point_velocity(q, qd, leg, at, v);
    ff->delta_dot = -v[1];
    ff->vt = v[0];
    if (in) ff->delta = gc->depth;
    ff->cop[0] = at[0];
    ff->cop[1] = at[1];
    return in;
}

int wb_law_at_state(const wb_desc *d, int leg, const double q[4], const double qd[4], wb_ground_contact *gc,
                    wb_foot_force *ff)
{
    if (!wb_foot_contact_at(d, leg, q, qd, gc, ff) || !d->contact.enabled) return 0;
    ff->N = wb_law_normal(&d->contact, gc->depth, ff->delta_dot, NULL, NULL);
    ff->f = wb_law_friction_coef(&d->contact, ff->vt, NULL) * ff->N;
    ff->contacts = ff->N > 0;
    return 1;
}

void wb_law_at_feet(const wb_desc *d, const double q[4], const double qd[4], wb_foot_force out[2])
{
    for (int i = 0; i < 2; ++i) {
        wb_ground_contact gc;
        wb_law_at_state(d, i, q, qd, &gc, &out[i]);
    }
}

void wb_feet_contact_at(const wb_desc *d, const double q[4], const double qd[4], wb_foot_force out[2])
{
    for (int i = 0; i < 2; ++i) {
        wb_ground_contact gc;
        wb_foot_contact_at(d, i, q, qd, &gc, &out[i]);
    }
}

int wb_native_spring(const wb_contact *c, double delta, double floor, double *kp, double *kd)
{
    const double de = fmax(delta, floor);
    if (!(de > 0.0)) {
        *kp = *kd = 0.0;
        return 0;
    }
    *kp = c->k * sqrt(de);
    *kd = c->c * de * sqrt(de);
    return 1;
}

double wb_native_fixed_spring(const wb_desc *d, double *kp, double *kd)
{
    const double W = wb_desc_total_mass(d) * d->g * cos(d->gamma);
    const double delta0 = pow(W / d->contact.k, 2.0 / 3.0);
    wb_native_spring(&d->contact, delta0, 0.0, kp, kd);
    return delta0;
}

double wb_native_fixed_default(const wb_desc *d, const char *name)
{
    double kp, kd;
    wb_native_fixed_spring(d, &kp, &kd);
    return !strcmp(name, "kp") ? kp : !strcmp(name, "kd") ? kd : NAN;
}

void wb_native_share(int n, const double depth[], double kp[], double kd[])
{
    if (n <= 1) return;
    int deep = 0;
    double S = 0.0;
    for (int k = 0; k < n; ++k) {
        if (depth[k] > depth[deep]) deep = k;
        S += kp[k] * depth[k];
    }
    const double kpm = kp[deep], kdm = kd[deep], Fm = kpm * depth[deep];
    for (int k = 0; k < n; ++k) {
        if (!(S > 0.0)) { /* nothing in the ground yet: equal shares */
            kp[k] /= n;
            kd[k] /= n;
            continue;
        }
        const double w = kp[k] * depth[k] / S;
        kp[k] = Fm * kp[k] / S; /* = kp_max depth_max w / depth[k] */
        kd[k] = kdm * w;
    }
}

void wb_native_force(double kp, double kd, wb_foot_force *ff)
{
    ff->N = fmax(0.0, kp * ff->delta + kd * ff->delta_dot);
    ff->f = 0.0;
    ff->contacts = ff->N > 0;
}

int wb_text_number_after(const char *text, const char *tag, double *v)
{
    const char *at = strstr(text, tag);
    if (!at) return -1;
    char *end = NULL;
    *v = strtod(at + strlen(tag), &end);
    return end == at + strlen(tag) || !isfinite(*v) ? -1 : 0;
}

int wb_text_attr_numbers(const char *text, const char *tag, const char *attr, double v[], int n)
{
    const char *at = strstr(text, tag), *end = at ? strstr(at, "/>") : NULL;
    const char *a = at ? strstr(at, attr) : NULL;
    if (!a || !end || a > end) return -1;
    const char *from = a + strlen(attr);
    for (int i = 0; i < n; ++i) {
        char *to = NULL;
        v[i] = strtod(from, &to);
        if (to == from || !isfinite(v[i])) return -1;
        from = to;
    }
    return 0;
}
