/* walkbench — the walker description: defaults and validation (desc.h). */
#include "walkbench/desc.h"
#include "walkbench/fields.h"

#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

wb_desc wb_desc_default(void)
{
    wb_desc d;
    memset(&d, 0, sizeof d);
    for (int i = 0; i < WB_NFIELDS; ++i)
        if (!wb_desc_fields[i].inherit) wb_field_put(&wb_desc_fields[i], &d, wb_desc_fields[i].def);
    for (int i = 0; i < WB_NFIELDS; ++i) {
        const wb_field *f = &wb_desc_fields[i], *from = wb_field_source(f);
        if (from) wb_field_put(f, &d, wb_field_get(from, &d));
    }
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
    wb_error *err;
    const char **section, **key;
} check;

static int bad(check *ck, const wb_field *f, double v, const char *why)
{
    if (ck->section) *ck->section = f->section;
    if (ck->key) *ck->key = f->key;
    char num[40];
    wb_format_number(v, num, sizeof num);
    return wb_fail(ck->err, WB_ERR_INPUT, "%s.%s = %s: %s", f->section, f->key, num, why);
}

/* The field of leg i's member (leg 2's: [leg2]'s). */
static const wb_field *leg_field(int i, size_t member)
{
    return wb_field_at(offsetof(wb_desc, leg) + (size_t)i * sizeof(wb_leg) + member);
}
#define LEG(i, member) leg_field(i, offsetof(wb_leg, member))

#define REQUIRE(cond, field, v, why)                                          \
    do {                                                                      \
        if (!(cond)) return bad(&ck, field, v, why);                          \
    } while (0)

/* A bound that keeps the problem resolvable (desc.h), broken: its rule,
 * then the field's reason for it. */
static int out_of_bound(check *ck, const wb_field *f, double v, const char *rule)
{
    char why[WB_ERROR_LEN];
    snprintf(why, sizeof why, "%s: %s", rule, f->why ? f->why : "");
    return bad(ck, f, v, why);
}

/* |v| <= most, or the bound broken for field f: "|omega1| must be <= 100
 * sqrt(g/l) = 494.975 rad/s". */
static int within(check *ck, const wb_field *f, double v, double most, const char *scale)
{
    if (fabs(v) <= most) return WB_OK;
    char rule[160];
    snprintf(rule, sizeof rule, "|%s| must be <= %d %s = %.6g %s", f->key, WB_INITIAL_RATE_MAX, scale, most,
             f->unit);
    return out_of_bound(ck, f, v, rule);
}

int wb_desc_validate(const wb_desc *d, wb_error *err, const char **section,
                     const char **key)
{
    check ck = {err, section, key};
    /* Each key on its own: finite, in its range (the table's). */
    for (int i = 0; i < WB_NFIELDS; ++i) {
        const wb_field *f = &wb_desc_fields[i];
        const double v = wb_field_get(f, d);
        char why[WB_ERROR_LEN];
        if (!wb_field_check(f, v, why, sizeof why)) return bad(&ck, f, v, why);
    }

    /* Keys against each other. */
    for (int i = 0; i < 2; ++i) {
        const wb_leg *L = &d->leg[i];
        /* Leg 2's values are reported under [leg2] when they differ from
         * leg 1's (they then came from a [leg2] section); equal, they have
         * passed as leg 1's. */
        if (i == 1 && memcmp(L, &d->leg[0], sizeof *L) == 0) break;
        REQUIRE(L->c >= 0 && L->c <= L->l, LEG(i, c), L->c,
                "the centre of mass must lie on the leg: 0 <= c <= l");
        REQUIRE(L->r >= 0 && L->r < L->l, LEG(i, r), L->r,
                "the foot radius must satisfy 0 <= r < l (0 is a point foot)");
        if (L->r > 0 && L->r < WB_FOOT_RADIUS_MIN_REL * L->l) {
            char rule[160];
            snprintf(rule, sizeof rule, "the foot radius must be 0 (a point foot) or >= %g l = %.6g m",
                     WB_FOOT_RADIUS_MIN_REL, WB_FOOT_RADIUS_MIN_REL * L->l);
            return out_of_bound(&ck, LEG(i, r), L->r, rule);
        }
        REQUIRE(L->m * L->c * L->c + L->J > 0, LEG(i, J), L->J,
                "the leg has no rotational inertia about the hip: m c^2 + J must be > 0");
    }
    if (d->M == 0 && d->leg[0].J == 0 && d->leg[1].J == 0)
        return bad(&ck, WB_FIELD(leg[0].J), d->leg[0].J,
                   "with no hip mass (M = 0) at least one leg needs J > 0: "
                   "otherwise the mass matrix is singular when the legs are parallel");

    const wb_contact *c = &d->contact;
    /* vd - vs against the band to rounding: vd written as vs + 1e-6 is on it */
    if (!(c->vd - c->vs >= WB_SLIP_BAND_MIN * (1 - 1e-12))) {
        char rule[160];
        snprintf(rule, sizeof rule, "vd must be >= vs + %g m/s = %.6g m/s", WB_SLIP_BAND_MIN,
                 c->vs + WB_SLIP_BAND_MIN);
        return out_of_bound(&ck, WB_FIELD(contact.vd), c->vd, rule);
    }
    REQUIRE(c->mud <= c->mus, WB_FIELD(contact.mud), c->mud,
            "the kinetic coefficient mud must not exceed the static peak mus");

    /* The initial state within WB_INITIAL_RATE_MAX of the pendulum's rate
     * (the shorter leg's, the faster) and speed (the longer leg's). */
    const double lmin = fmin(d->leg[0].l, d->leg[1].l), lmax = fmax(d->leg[0].l, d->leg[1].l);
    const double rate = WB_INITIAL_RATE_MAX * sqrt(d->g / lmin);
    const double speed = WB_INITIAL_RATE_MAX * sqrt(d->g * lmax);
    int rc = within(&ck, WB_FIELD(init.omega1), d->init.omega1, rate, "sqrt(g/l)");
    if (rc == WB_OK) rc = within(&ck, WB_FIELD(init.omega2), d->init.omega2, rate, "sqrt(g/l)");
    if (rc == WB_OK) rc = within(&ck, WB_FIELD(init.vx0), d->init.vx0, speed, "sqrt(g l)");
    if (rc == WB_OK) rc = within(&ck, WB_FIELD(init.vy0), d->init.vy0, speed, "sqrt(g l)");
    if (rc != WB_OK) return rc;

    /* The foot's dimensions matter for its shape only. */
    const wb_foot_def *ft = &d->foot;
    if (ft->shape == WB_FOOT_CAPSULE) {
        REQUIRE(ft->radius > 0 && ft->radius < lmin, WB_FIELD(foot.radius), ft->radius,
                "a capsule foot needs 0 < radius < l");
        REQUIRE(ft->length >= 0, WB_FIELD(foot.length), ft->length, "the capsule length must be >= 0 m");
    } else if (ft->shape == WB_FOOT_BOX) {
        REQUIRE(ft->length > 0, WB_FIELD(foot.length), ft->length, "a box foot needs length > 0 m");
        REQUIRE(ft->height > 0 && ft->height < lmin, WB_FIELD(foot.height), ft->height,
                "a box foot needs 0 < height < l");
        REQUIRE(ft->width > 0, WB_FIELD(foot.width), ft->width, "a box foot needs width > 0 m");
    }
    return WB_OK;
}
