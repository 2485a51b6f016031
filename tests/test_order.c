/* The observed order of convergence (wb_bench_order, bench/harness/): on
 * synthetic dt ladders whose error is C dt^p exactly, so the order is
 * known, it recovers p, leaves out a noise floor, a fall and another gait,
 * and fits nothing on fewer than WB_ORDER_MIN_POINTS points. */
#include "test_util.h"

#include "harness.h"

enum { N = WB_BENCH_NLADDER };

/* The bench's ladder around a documented dt of 1 ms [s]. */
static void ladder(double *dt)
{
    for (int i = 0; i < N; ++i) dt[i] = 1e-3 * wb_bench_ladder[i];
}

/* err = C (dt / 1 ms)^p at every point, all usable, no floor: the log of
 * a power law is a straight line of slope p, which least squares fits
 * exactly, so p comes back to rounding (1e-9 is 1e5 times the rounding of
 * logs of O(1e-3) values). */
static void exact_power(void **state)
{
    (void)state;
    double dt[N], err[N];
    int usable[N];
    ladder(dt);
    for (int p = 1; p <= 2; ++p) {
        for (int i = 0; i < N; ++i) {
            err[i] = -3e-3 * pow(wb_bench_ladder[i], p); /* the sign is not the fit's business */
            usable[i] = 1;
        }
        const wb_order_fit f = wb_bench_order(N, dt, err, NULL, usable);
        assert_near(f.order, (double)p, 1e-9);
        assert_int_equal(f.points, N); /* every point rises at slope p >= 0.5 */
        assert_near(f.dt_lo, 0.25e-3, 1e-18);
        assert_near(f.dt_hi, 20e-3, 1e-18);
    }
}

/* First order above a floor the error stops falling at, with a fall at
 * the largest dt, the ladder given out of order: err = max(1e-3, 1e-3 dt/1ms)
 * with the two floor points scattered by -1 % and +1 %, and dt = 20 ms
 * fallen (not usable, its error undefined).  The floor points' local
 * slopes are log(1/0.99)/log 2 = 0.014 and log(0.99/1.01)/log 2 < 0, both
 * below 0.5, so the converged part is 1, 2, 5, 10 ms, where the error is
 * exactly first order: p = 1 to rounding, on 4 points. */
static void floor_and_fall(void **state)
{
    (void)state;
    double dt[N], err[N];
    int usable[N];
    ladder(dt);
    for (int i = 0; i < N; ++i) {
        err[i] = 1e-3 * fmax(1.0, wb_bench_ladder[i]);
        usable[i] = 1;
    }
    err[0] *= 1.01, err[1] *= 0.99;
    err[N - 1] = NAN, usable[N - 1] = 0;
    /* reversed: the fit orders the ladder by dt itself */
    double rdt[N], rerr[N];
    int rus[N];
    for (int i = 0; i < N; ++i) rdt[i] = dt[N - 1 - i], rerr[i] = err[N - 1 - i], rus[i] = usable[N - 1 - i];
    const wb_order_fit f = wb_bench_order(N, rdt, rerr, NULL, rus);
    assert_near(f.order, 1.0, 1e-9);
    assert_int_equal(f.points, 4);
    assert_near(f.dt_lo, 1e-3, 1e-18);
    assert_near(f.dt_hi, 10e-3, 1e-18);

    /* a fall that still reports an error (the last cycle before it) is
     * left out all the same: usable says so, not the number */
    err[N - 1] = 2e-2;
    const wb_order_fit g = wb_bench_order(N, dt, err, NULL, usable);
    assert_int_equal(g.points, 4);
    assert_near(g.order, 1.0, 1e-9);
}

/* Second order with the floor given as the runs' cycle spread (2e-5):
 * err = 1e-4 (dt/1ms)^2 is 6.25e-6 and 2.5e-5 at 0.25 and 0.5 ms, the
 * first under the floor; at 0.5 ms it is above the floor, so the
 * converged part is 0.5 .. 10 ms; 20 ms is another gait (usable 0).  The
 * fit is exact: p = 2 on 5 points.  Raise the floor to 3e-5 and 0.5 ms
 * drops out too: 4 points, p = 2. */
static void spread_floor(void **state)
{
    (void)state;
    double dt[N], err[N], floor[N];
    int usable[N];
    ladder(dt);
    for (int i = 0; i < N; ++i) {
        err[i] = 1e-4 * pow(wb_bench_ladder[i], 2);
        floor[i] = 2e-5;
        usable[i] = i < N - 1;
    }
    wb_order_fit f = wb_bench_order(N, dt, err, floor, usable);
    assert_near(f.order, 2.0, 1e-9);
    assert_int_equal(f.points, 5);
    assert_near(f.dt_lo, 0.5e-3, 1e-18);
    for (int i = 0; i < N; ++i) floor[i] = 3e-5;
    f = wb_bench_order(N, dt, err, floor, usable);
    assert_near(f.order, 2.0, 1e-9);
    assert_int_equal(f.points, 4);
    assert_near(f.dt_lo, 1e-3, 1e-18);
    assert_near(f.dt_hi, 10e-3, 1e-18);
    /* NaN floor: none (a run whose spread is undefined) */
    for (int i = 0; i < N; ++i) floor[i] = NAN;
    f = wb_bench_order(N, dt, err, floor, usable);
    assert_int_equal(f.points, N - 1);
}

/* A multiplicative scatter of +-2 % (alternating) on an exact first-order
 * error: each log|err| moves by at most eps = log(1.02), so the slope
 * sum(x_i - mx) d_i / sum (x_i - mx)^2 moves by at most
 * eps sum|x_i - mx| / sum (x_i - mx)^2, x = log dt: the bound, computed
 * here from the ladder, is the test's tolerance (about 0.02). */
static void scatter(void **state)
{
    (void)state;
    double dt[N], err[N];
    int usable[N];
    ladder(dt);
    double mx = 0;
    for (int i = 0; i < N; ++i) {
        err[i] = 1e-3 * wb_bench_ladder[i] * (i % 2 ? 0.98 : 1.02);
        usable[i] = 1;
        mx += log(dt[i]) / N;
    }
    double sabs = 0, sxx = 0;
    for (int i = 0; i < N; ++i) {
        sabs += fabs(log(dt[i]) - mx);
        sxx += (log(dt[i]) - mx) * (log(dt[i]) - mx);
    }
    const double tol = log(1.02) * sabs / sxx;
    assert_true(tol < 0.05); /* the bound says something */
    const wb_order_fit f = wb_bench_order(N, dt, err, NULL, usable);
    assert_int_equal(f.points, N); /* each local slope >= 1 - 2 eps / log 2 = 0.94 > 0.5 */
    assert_near(f.order, 1.0, tol);
}

/* Fewer than 3 points qualify: no order, and the number of points says
 * how many did.  Another gait at 2 ms splits a first-order ladder into
 * 0.25-1 ms and 5-20 ms, three points each: the tie goes to the smaller
 * dt.  Two walking points at 0.25 and 0.5 ms (the rest fallen): a slope
 * through two points tests nothing, so none. */
static void too_few(void **state)
{
    (void)state;
    double dt[N], err[N];
    int usable[N];
    ladder(dt);
    for (int i = 0; i < N; ++i) {
        err[i] = 1e-3 * wb_bench_ladder[i];
        usable[i] = i != 3;
    }
    wb_order_fit f = wb_bench_order(N, dt, err, NULL, usable);
    assert_int_equal(f.points, 3);
    assert_near(f.order, 1.0, 1e-9);
    assert_near(f.dt_lo, 0.25e-3, 1e-18);
    assert_near(f.dt_hi, 1e-3, 1e-18);

    for (int i = 0; i < N; ++i) usable[i] = i < 2;
    f = wb_bench_order(N, dt, err, NULL, usable);
    assert_int_equal(f.points, 2);
    assert_true(isnan(f.order));

    /* an error that does not fall with dt at all (a model's own error):
     * every local slope 0, no run longer than one point */
    for (int i = 0; i < N; ++i) err[i] = 5e-3, usable[i] = 1;
    f = wb_bench_order(N, dt, err, NULL, usable);
    assert_int_equal(f.points, 1);
    assert_true(isnan(f.order));

    /* nothing walks; an empty ladder */
    for (int i = 0; i < N; ++i) usable[i] = 0;
    f = wb_bench_order(N, dt, err, NULL, usable);
    assert_int_equal(f.points, 0);
    assert_true(isnan(f.order) && isnan(f.dt_lo) && isnan(f.dt_hi));
    f = wb_bench_order(0, dt, err, NULL, usable);
    assert_int_equal(f.points, 0);
    assert_true(isnan(f.order));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(exact_power),  cmocka_unit_test(floor_and_fall), cmocka_unit_test(spread_floor),
        cmocka_unit_test(scatter),      cmocka_unit_test(too_few),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
