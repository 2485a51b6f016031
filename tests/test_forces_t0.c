/* The forces at t = 0 (issue 9 bug 3): the same state gives the same forces
 * in every forced engine, and they are the reference's.  Before f7b8256,
 * forces() reported what the last step applied, so at t = 0 ode-forced
 * reported nothing and bullet-forced the right delta with N = 0, while the
 * reference reported the law at the initial state (18.49 N on Table I). */
#include "test_util.h"

#include <string.h>

#include "engines.h"
#include "reference/reference.h"

typedef struct first {
    int n;
    wb_sample s;
} first;

static void keep_first(void *user, const wb_sample *s)
{
    first *f = user;
    if (f->n++ == 0) f->s = *s;
}

/* The first sample of d on e (one engine step is enough). */
static wb_sample first_sample(const wb_desc *d, const wb_engine_ops *e)
{
    first f = {0};
    wb_run_opts ro = wb_run_opts_default();
    ro.time = 1e-3;
    ro.on_sample = keep_first;
    ro.user = &f;
    wb_result r;
    wb_error err = {{0}};
    if (wb_run(d, e, &ro, &r, &err) != WB_OK) {
        print_error("%s: %s\n", e->name, err.msg);
        fail();
    }
    wb_result_free(&r);
    assert_true(f.n > 0);
    assert_true(f.s.t == 0.0);
    return f.s;
}

/* a within 1 % of b (and 1e-9 absolute, for the unloaded foot's zeros). */
static int near_1pc(double a, double b)
{
    return fabs(a - b) <= 0.01 * fabs(b) + 1e-9;
}

static void forced_engines_agree_at_t0(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    const wb_sample ref = first_sample(&d, &wb_engine_reference);
    /* Table I starts on leg 1 with delta_1 = 0.63 mm: a loaded foot. */
    assert_true(ref.foot[0].delta > 0.0 && ref.foot[0].N > 10.0);
    assert_true(ref.foot[1].delta < 0.0 && ref.foot[1].N == 0.0);
    int checked = 0, bad = 0;
    const char *const must[] = {"ode-forced", "bullet-forced", "bullet-mb-forced", "mujoco-forced"};
    enum { NMUST = sizeof must / sizeof must[0] };
    int seen[NMUST] = {0};
    for (int i = 0; wb_engine_at(i); ++i) {
        const wb_engine_ops *e = wb_engine_at(i);
        if (e->mode != WB_MODE_FORCED) continue;
        for (int m = 0; m < NMUST; ++m) seen[m] |= strcmp(e->name, must[m]) == 0;
        const wb_sample s = first_sample(&d, e);
        for (int leg = 0; leg < 2; ++leg) {
            const wb_foot_force *a = &s.foot[leg], *b = &ref.foot[leg];
            print_message("%-18s leg %d: N %10.6g f %10.6g delta %10.6g (reference %10.6g %10.6g %10.6g)\n",
                          e->name, leg + 1, a->N, a->f, a->delta, b->N, b->f, b->delta);
            if (!near_1pc(a->N, b->N) || !near_1pc(a->f, b->f) || !near_1pc(a->delta, b->delta)) bad++;
        }
        checked++;
    }
    int built = 0; /* of the named ones, those compiled in (WALKBENCH_WITH_<FAMILY>) */
    for (int m = 0; m < NMUST; ++m) {
        if (!wb_engine_find(must[m])) continue;
        built++;
        if (!seen[m]) print_error("%s is not registered as a forced engine\n", must[m]);
        assert_true(seen[m]);
    }
    assert_true(checked >= built);
    assert_int_equal(bad, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(forced_engines_agree_at_t0),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
