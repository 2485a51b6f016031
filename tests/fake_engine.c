/* walkbench tests — the scripted fake engine (fake_engine.h). */
#include "fake_engine.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "walkbench/walker.h"

static const fake_script *current;

void fake_use(const fake_script *s)
{
    current = s;
}

void fake_q(const fake_script *s, double t, double q[4], double qd[4])
{
    const fake_knot *k = s->knot;
    const int n = s->n;
    if (n < 2 || t <= k[0].t || t > k[n - 1].t) { /* outside: constant */
        const fake_knot *e = n >= 2 && t > k[n - 1].t ? &k[n - 1] : &k[0];
        memcpy(q, e->q, 4 * sizeof *q);
        if (qd) /* at the first knot, the first piece's slope */
            for (int i = 0; i < 4; ++i)
                qd[i] = n >= 2 && t == k[0].t ? (k[1].q[i] - k[0].q[i]) / (k[1].t - k[0].t) : 0.0;
        return;
    }
    int j = 0; /* the piece (k[j].t, k[j + 1].t] holding t */
    while (t > k[j + 1].t) ++j;
    const double h = k[j + 1].t - k[j].t, u = (t - k[j].t) / h;
    for (int i = 0; i < 4; ++i) {
        q[i] = (1.0 - u) * k[j].q[i] + u * k[j + 1].q[i]; /* exact at both knots */
        if (qd) qd[i] = (k[j + 1].q[i] - k[j].q[i]) / h;
    }
}

wb_desc fake_desc(const wb_desc *d, const fake_script *s)
{
    wb_desc out = *d;
    double q[4], qd[4];
    fake_q(s, 0.0, q, qd);
    out.init = (wb_initial){.x0 = q[0], .y0 = q[1], .theta1 = q[2], .theta2 = q[3],
                            .vx0 = qd[0], .vy0 = qd[1], .omega1 = qd[2], .omega2 = qd[3]};
    return out;
}

/* ---- the engine ------------------------------------------------------------ */

typedef struct fake {
    wb_desc d;
    const fake_script *s;
    double dt, t;
    long k;                 /* the last grid time k dt reached */
    int locating;
    int side[WB_NGUARDS];   /* locating: sign of each guard's last nonzero value */
} fake;

enum { P_DT, NPARAMS };
static const wb_param_def fake_params[NPARAMS] = {
    [P_DT] = {.name = "dt", .unit = "s", .type = WB_PARAM_REAL, .def = FAKE_WALK_U, .lo = 1e-9, .hi = 10.0,
              .help = "the fixed step; steps end on the grid k dt (and at t_stop, and at located roots)"},
};

/* One create for both modes: the table says whether it locates events. */
static int fake_create(const wb_engine_ops *self, const wb_desc *d, const wb_params *p, void **content,
                       wb_error *err)
{
    if (!current) return wb_fail(err, WB_ERR_INPUT, "fake: no script (fake_use)");
    double q[4];
    fake_q(current, 0.0, q, NULL);
    const double init[4] = {d->init.x0, d->init.y0, d->init.theta1, d->init.theta2};
    for (int i = 0; i < 4; ++i)
        if (fabs(init[i] - q[i]) > 1e-12)
            return wb_fail(err, WB_ERR_INPUT, "fake: [initial] differs from the script's q(0) (fake_desc)");
    fake *F = calloc(1, sizeof *F);
    if (!F) return wb_fail(err, WB_ERR_NOMEM, "fake: out of memory");
    *F = (fake){.d = *d, .s = current, .dt = p->v[P_DT],
                .locating = (self->flags & WB_ENGINE_LOCATES_EVENTS) != 0};
    *content = F;
    return WB_OK;
}

static void guards_at(const fake *F, const wb_roles *roles, double t, double g[WB_NGUARDS])
{
    double q[4];
    fake_q(F->s, t, q, NULL);
    wb_guards(&F->d, roles, t, q, g);
}

static int sign_of(double x)
{
    return (x > 0.0) - (x < 0.0);
}

/* The earliest time in (t, te] at which guard k is past its side s (s g < 0),
 * to the adjacent double; te if none earlier. */
static double root_of(const fake *F, const wb_roles *roles, int k, int s, double t, double te)
{
    double lo = t, hi = te, g[WB_NGUARDS];
    for (;;) {
        const double mid = lo + 0.5 * (hi - lo);
        if (!(mid > lo && mid < hi)) return hi;
        guards_at(F, roles, mid, g);
        if (s * g[k] < 0.0) hi = mid;
        else lo = mid;
    }
}

/* Stops te at the first root in (t, te] and reports the guards crossed. */
static double locate(fake *F, const wb_roles *roles, double te, wb_located *ev)
{
    double g0[WB_NGUARDS], g1[WB_NGUARDS];
    guards_at(F, roles, F->t, g0);
    guards_at(F, roles, te, g1);
    int side[WB_NGUARDS];
    double stop = te;
    for (int k = 0; k < WB_NGUARDS; ++k) {
        side[k] = g0[k] != 0.0 ? sign_of(g0[k]) : F->side[k];
        if (side[k] == 0 && g1[k] != 0.0) stop = F->t; /* leaves an exact zero: at once */
        else if (side[k] * g1[k] < 0.0) stop = fmin(stop, root_of(F, roles, k, side[k], F->t, te));
    }
    double g[WB_NGUARDS];
    guards_at(F, roles, stop, g);
    if (stop == F->t) memcpy(g, g1, sizeof g); /* leaving zero: the way it goes */
    for (int k = 0; k < WB_NGUARDS; ++k) {
        const int now = sign_of(g[k]);
        if (now != 0 && now != side[k]) {
            ev->guard[ev->n] = k;
            ev->dir[ev->n] = now;
            ev->n++;
            F->side[k] = now;
        } else if (now != 0) {
            F->side[k] = now;
        }
    }
    return stop;
}

static int fake_advance(void *content, const wb_roles *roles, double t_stop, wb_located *ev, wb_error *err)
{
    fake *F = content;
    ev->n = 0;
    double te = (double)(F->k + 1) * F->dt;
    if (te > t_stop) te = t_stop;
    if (!(te > F->t)) return wb_fail(err, WB_ERR_SOLVER, "fake: asked to step to %.17g from %.17g", t_stop, F->t);
    if (F->locating) te = locate(F, roles, te, ev);
    if (te == (double)(F->k + 1) * F->dt) F->k++;
    F->t = te;
    return WB_OK;
}

static int fake_state(const void *content, double *t, double q[4], double qd[4], wb_error *err)
{
    (void)err;
    const fake *F = content;
    *t = F->t;
    fake_q(F->s, F->t, q, qd);
    return WB_OK;
}

static int fake_forces(const void *content, const wb_roles *roles, wb_foot_force out[2], wb_error *err)
{
    (void)err;
    const fake *F = content;
    double q[4], qd[4];
    fake_q(F->s, F->t, q, qd);
    const wb_pose p = wb_walker_pose(&F->d, q);
    for (int i = 0; i < 2; ++i) {
        const wb_foot ft = wb_walker_foot(&F->d, &p, i, qd);
        out[i] = (wb_foot_force){.delta = ft.delta, .delta_dot = ft.delta_dot, .vt = ft.vt, .cop = {ft.x, ft.y}};
    }
    if (F->s->forces) F->s->forces(F->s->user, F->t, q, roles, out);
    return WB_OK;
}

static void fake_destroy(void *content)
{
    free(content);
}

/* The two modes differ in their name, summary and flags. */
#define FAKE_OPS(NAME, SUMMARY, FLAGS)                                                             \
    {                                                                                              \
        .name = NAME, .summary = SUMMARY, .mode = WB_MODE_FORCED, .library = "none (tests/fake_engine.c)", \
        .version = "1", .flags = WB_ENGINE_PROCESS_GLOBAL | (FLAGS), .params = fake_params,           \
        .nparams = NPARAMS, .create = fake_create, .advance = fake_advance, .state = fake_state,       \
        .forces = fake_forces, .destroy = fake_destroy,                                             \
    }

const wb_engine_ops fake_engine =
    FAKE_OPS("fake", "test-only: q(t) read from a script, fixed dt; the run loop finds the crossings", 0);
const wb_engine_ops fake_engine_locating =
    FAKE_OPS("fake-locating", "test-only: q(t) read from a script, fixed dt; advance() stops at the guards' roots",
             WB_ENGINE_LOCATES_EVENTS);

/* ---- the walking script ---------------------------------------------------- */

int fake_walk(fake_knot *k, int steps)
{
    const double u = FAKE_WALK_U;
    /* (time in u, angle of the stance leg a, of the swing leg b, hip height) */
    static const double piece[4][4] = {
        {0, FAKE_TRAIL, -FAKE_LEAD, FAKE_Y_LOW},   /* lift */
        {4, FAKE_TRAIL, -FAKE_LEAD, FAKE_Y_HIGH},  /* swing */
        {20, -FAKE_TRAIL, FAKE_LEAD, FAKE_Y_HIGH}, /* strike */
        {24, -FAKE_TRAIL, FAKE_LEAD, FAKE_Y_LOW},  /* vault */
    };
    int n = 0;
    for (int j = 0; j <= steps; ++j) {
        const int a = j % 2, b = 1 - a;
        for (int p = 0; p < (j < steps ? 4 : 1); ++p) {
            const double t = j * FAKE_WALK_STEP + piece[p][0] * u;
            k[n].t = t;
            k[n].q[WB_X0] = FAKE_WALK_V * t;
            k[n].q[WB_Y0] = piece[p][3];
            k[n].q[WB_TH1 + a] = piece[p][1];
            k[n].q[WB_TH1 + b] = piece[p][2];
            ++n;
        }
    }
    return n;
}

double fake_walk_strike_time(const wb_desc *d, int j)
{
    const wb_leg *L = &d->leg[1 - j % 2];
    const double y_touch = L->r + (L->l - L->r) * cos(FAKE_LEAD); /* the swing foot's delta = 0 */
    const double u = FAKE_WALK_U;
    return j * FAKE_WALK_STEP + 20 * u + 4 * u * (FAKE_Y_HIGH - y_touch) / (FAKE_Y_HIGH - FAKE_Y_LOW);
}
