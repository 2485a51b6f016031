/* Tests of the Box2D engines (engines/box2d): the bar for
 * box2d-forced on both of the paper's tables, its convergence, and
 * box2d-rigid's documented verdicts as the reinforcement-learning walkers
 * run it.  Planarity (exact by construction), set_state, determinism and
 * Box2D's failures are the conformance suite's (tests/test_conformance.c),
 * at float's precision (WB_ENGINE_SINGLE_PRECISION). */
#include "test_util.h"

#include "box2d/box2d_engine.h"
#include "walkbench/reference.h"

/* Relative errors of r's step length and period against ref's. */
static void errors(const wb_result *r, const wb_result *ref, double *eL, double *eT)
{
    *eL = rel_diff(r->summary.step_length, ref->summary.step_length);
    *eT = rel_diff(r->summary.step_period, ref->summary.step_period);
}

/* box2d-forced at its default dt (1e-4 s) walks Tables I and II over the
 * bench's 20 s within 1 % of the reference on step length and period (the
 * bar).  The reason the reference is what it must approach: box2d-forced is
 * the law integrated by Box2D's semi-implicit Euler, first order, so its
 * error must shrink as dt does -- at dt / 2 it is smaller on Table I,
 * whose gait is period-1 (Table II's is aperiodic in the reference too:
 * its last cycle is one draw from a spread). */
static void forced_within_one_percent(void **state)
{
    (void)state;
    static const char *const tables[2] = {"table1.ini", "table2.ini"};
    for (int k = 0; k < 2; ++k) {
        const wb_desc d = load_scenario(tables[k], NULL, 0);
        wb_result ref = run_engine(&d, &wb_engine_reference, 0, 20.0, NULL, NULL);
        wb_result r = run_engine(&d, &wb_engine_box2d_forced, 0, 20.0, NULL, NULL);
        double eL, eT;
        errors(&r, &ref, &eL, &eT);
        print_message("box2d-forced on %s at 1e-4 s: L %.6f (reference %.6f), T %.6f (%.6f): %.3f %%, %.3f %%\n",
                      tables[k], r.summary.step_length, ref.summary.step_length, r.summary.step_period,
                      ref.summary.step_period, 100 * eL, 100 * eT);
        assert_false(r.fell);
        assert_false(r.diverged);
        assert_true(eL < 0.01);
        assert_true(eT < 0.01);
        if (k == 0) {
            wb_result h = run_engine(&d, &wb_engine_box2d_forced, 5e-5, 20.0, NULL, NULL);
            double hL, hT;
            errors(&h, &ref, &hL, &hT);
            print_message("  at 5e-5 s: %.3f %%, %.3f %%\n", 100 * hL, 100 * hT);
            assert_true(hL < eL);
            assert_true(hT < eT);
            wb_result_free(&h);
        }
        wb_result_free(&r);
        wb_result_free(&ref);
    }
}

/* box2d-rigid's documented verdicts (docs/engines.md): as the RL walkers
 * run Box2D (50 Hz, 180 and 60 iterations) the passive walker falls on
 * both tables -- a step of 0.02 s is 4 % of its 0.45 s step, and Box2D's
 * rigid heel strike, an impulse within one step, loses the gait; at
 * 5e-3 s it walks Table I's 20 s. */
static void rigid_documented_verdicts(void **state)
{
    (void)state;
    for (int k = 0; k < 2; ++k) {
        const wb_desc d = load_scenario(k ? "table2.ini" : "table1.ini", NULL, 0);
        wb_result r = run_engine(&d, &wb_engine_box2d_rigid, 0, 20.0, NULL, NULL);
        print_message("box2d-rigid on Table %s at 0.02 s: %s at %.2f s after %d heel strikes\n", k ? "II" : "I",
                      r.fell ? "fell" : "walks", r.sim_time, r.gait.nsteps);
        assert_true(r.fell);
        assert_false(r.diverged);
        wb_result_free(&r);
    }
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_result r = run_engine(&d, &wb_engine_box2d_rigid, 5e-3, 20.0, NULL, NULL);
    print_message("box2d-rigid on Table I at 5e-3 s: %s, L %.4f m, T %.4f s\n", r.fell ? "fell" : "walks",
                  r.summary.step_length, r.summary.step_period);
    assert_false(r.fell);
    assert_false(r.diverged);
    wb_result_free(&r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(forced_within_one_percent),
        cmocka_unit_test(rigid_documented_verdicts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
