/* walkbench — the walker description: defaults and validation (desc.h). */
#include "walkbench/desc.h"
#include "walkbench/roles.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

wb_desc wb_desc_default(void)
{
    wb_desc d;
    memset(&d, 0, sizeof d);
    /* Table I of the paper (MODEL.md §1). */
    const wb_leg leg = {.m = 1.0, .l = 0.4, .c = 0.1, .r = 0.08, .J = 0.0096};
    d.leg[0] = leg;
    d.leg[1] = leg;
    d.M = 0.0;
    d.gamma = 0.02;
    d.g = 9.8;
    d.contact = (wb_contact){.k = 1e6, .c = 1e7, .vs = 1e-4, .vd = 1e-3,
                             .mus = 0.5, .mud = 0.4, .enabled = 1};
    d.foot = (wb_foot_def){.shape = WB_FOOT_SPHERE, .radius = 0.08, .length = 0.1,
                           .height = 0.04, .width = 0.05};
    d.init = (wb_initial){.theta1 = 0.1655, .theta2 = -0.2479, .x0 = 0.0,
                          .y0 = 0.3950, .omega1 = -1.2565, .omega2 = 0.0052,
                          .vx0 = 0.4971, .vy0 = 0.0486};
    /* Tolerances: the convergence study of docs/convergence.md. */
    d.run = (wb_run_settings){.time = 20.0, .steps = 0, .output_dt = 1e-3,
                              .period_tol = 1e-4, .quiet = WB_QUIET_LIMIT};
    return d;
}

int wb_desc_add_setting(wb_desc *d, const char *engine, const char *key, const char *value,
                        const char *where, wb_error *err)
{
    if (d->nsettings == WB_MAX_SETTINGS)
        return wb_fail(err, WB_ERR_INPUT, "%s: more than %d engine settings", where, WB_MAX_SETTINGS);
    wb_setting *s = &d->settings[d->nsettings];
    if (!engine[0] || !key[0] || strlen(engine) >= sizeof s->engine || strlen(key) >= sizeof s->key)
        return wb_fail(err, WB_ERR_INPUT, "%s: engine setting '%.60s.%.60s': expected ENGINE.KEY", where,
                       engine, key);
    if (strlen(value) >= sizeof s->value)
        return wb_fail(err, WB_ERR_INPUT, "%s: %s.%s: value longer than %zu characters", where, engine, key,
                       sizeof s->value - 1);
    snprintf(s->engine, sizeof s->engine, "%s", engine);
    snprintf(s->key, sizeof s->key, "%s", key);
    snprintf(s->value, sizeof s->value, "%s", value);
    snprintf(s->where, sizeof s->where, "%s", where);
    d->nsettings++;
    return WB_OK;
}

int wb_desc_set_param(wb_desc *d, const char *engine, const char *key, double value, const char *where,
                      wb_error *err)
{
    char text[40];
    snprintf(text, sizeof text, "%.17g", value);
    return wb_desc_add_setting(d, engine, key, text, where, err);
}

double wb_desc_total_mass(const wb_desc *d)
{
    return d->leg[0].m + d->leg[1].m + d->M;
}

/* One failed check: remembers which key it was about. */
typedef struct check {
    const wb_desc *d;
    wb_error *err;
    const char **section, **key;
} check;

static int bad(check *ck, const char *section, const char *key, double v,
               const char *why)
{
    if (ck->section) *ck->section = section;
    if (ck->key) *ck->key = key;
    /* The shortest form that reads back as the same double. */
    char num[40];
    for (int prec = 6; prec <= 17; ++prec) {
        snprintf(num, sizeof num, "%.*g", prec, v);
        if (strtod(num, NULL) == v || !isfinite(v)) break;
    }
    return wb_fail(ck->err, WB_ERR_INPUT, "%s.%s = %s: %s", section, key, num, why);
}

#define REQUIRE(cond, sec, key, v, why)                                       \
    do {                                                                      \
        if (!isfinite(v)) return bad(&ck, sec, key, v, "must be a finite number"); \
        if (!(cond)) return bad(&ck, sec, key, v, why);                        \
    } while (0)

int wb_desc_validate(const wb_desc *d, wb_error *err, const char **section,
                     const char **key)
{
    check ck = {d, err, section, key};
    for (int i = 0; i < 2; ++i) {
        const wb_leg *L = &d->leg[i];
        /* Leg 2's values are reported under [leg2] when they differ from
         * leg 1's (they then came from a [leg2] section), else under [model]. */
        const char *s = (i == 1 && memcmp(L, &d->leg[0], sizeof *L) != 0)
                            ? "leg2" : "model";
        REQUIRE(L->m > 0, s, "m", L->m, "a leg's mass must be > 0 kg");
        REQUIRE(L->l > 0, s, "l", L->l, "a leg's length must be > 0 m");
        REQUIRE(L->J >= 0, s, "J", L->J, "a moment of inertia must be >= 0 kg m^2");
        REQUIRE(L->c >= 0 && L->c <= L->l, s, "c", L->c,
                "the centre of mass must lie on the leg: 0 <= c <= l");
        REQUIRE(L->r >= 0 && L->r < L->l, s, "r", L->r,
                "the foot radius must satisfy 0 <= r < l (0 is a point foot)");
        REQUIRE(L->m * L->c * L->c + L->J > 0, s, "J", L->J,
                "the leg has no rotational inertia about the hip: m c^2 + J must be > 0");
    }
    REQUIRE(d->M >= 0, "model", "M", d->M, "the hip mass must be >= 0 kg");
    if (d->M == 0 && d->leg[0].J == 0 && d->leg[1].J == 0)
        return bad(&ck, "model", "J", d->leg[0].J,
                   "with no hip mass (M = 0) at least one leg needs J > 0: "
                   "otherwise the mass matrix is singular when the legs are parallel");
    REQUIRE(fabs(d->gamma) < M_PI / 2, "model", "gamma", d->gamma,
            "the slope must satisfy |gamma| < pi/2 rad");
    REQUIRE(d->g > 0, "model", "g", d->g, "gravity must be > 0 m/s^2");

    const wb_contact *c = &d->contact;
    REQUIRE(c->k > 0, "contact", "k", c->k, "the Hertz stiffness must be > 0");
    REQUIRE(c->c >= 0, "contact", "c", c->c, "the contact damping must be >= 0");
    REQUIRE(c->vs > 0, "contact", "vs", c->vs, "vs must be > 0 m/s");
    REQUIRE(c->vd > c->vs, "contact", "vd", c->vd, "vd must be > vs");
    REQUIRE(c->mus >= 0, "contact", "mus", c->mus, "a friction coefficient must be >= 0");
    REQUIRE(c->mud >= 0, "contact", "mud", c->mud, "a friction coefficient must be >= 0");
    REQUIRE(c->mud <= c->mus, "contact", "mud", c->mud,
            "the kinetic coefficient mud must not exceed the static peak mus");

    const wb_foot_def *ft = &d->foot;
    const double lmin = fmin(d->leg[0].l, d->leg[1].l);
    if (ft->shape == WB_FOOT_CAPSULE) {
        REQUIRE(ft->radius > 0 && ft->radius < lmin, "foot", "radius", ft->radius,
                "a capsule foot needs 0 < radius < l");
        REQUIRE(ft->length >= 0, "foot", "length", ft->length, "the capsule length must be >= 0 m");
    } else if (ft->shape == WB_FOOT_BOX) {
        REQUIRE(ft->length > 0, "foot", "length", ft->length, "a box foot needs length > 0 m");
        REQUIRE(ft->height > 0 && ft->height < lmin, "foot", "height", ft->height,
                "a box foot needs 0 < height < l");
        REQUIRE(ft->width > 0, "foot", "width", ft->width, "a box foot needs width > 0 m");
    }

    const wb_initial *q = &d->init;
    const double init[8] = {q->theta1, q->theta2, q->x0, q->y0,
                            q->omega1, q->omega2, q->vx0, q->vy0};
    static const char *const init_keys[8] = {"theta1", "theta2", "x0", "y0",
                                             "omega1", "omega2", "vx0", "vy0"};
    for (int i = 0; i < 8; ++i)
        REQUIRE(1, "initial", init_keys[i], init[i], "");

    const wb_run_settings *r = &d->run;
    REQUIRE(r->time > 0, "run", "time", r->time, "the time limit must be > 0 s");
    REQUIRE(r->steps >= 0, "run", "steps", (double)r->steps, "steps must be >= 0");
    REQUIRE(r->output_dt >= 0, "run", "output_dt", r->output_dt, "output_dt must be >= 0 s");
    REQUIRE(r->period_tol > 0, "run", "period_tol", r->period_tol, "period_tol must be > 0");
    REQUIRE(r->quiet > 0, "run", "quiet", r->quiet, "the no-heel-strike fall time must be > 0 s");
    return WB_OK;
}
