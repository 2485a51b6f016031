/* Tests of the population (studies/population.c, walkbench bench --population). */
#include "test_util.h"

#include <cjson/cJSON.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "population.h"
#include "walkbench/fields.h"
#include "walkbench/scenario.h"

/* The draw is the Mersenne Twister itself: MT19937's reference
 * implementation (Matsumoto and Nishimura's mt19937ar.c, and C++'s
 * std::mt19937, whose 10000th output the standard fixes at 4123659995)
 * gives 3499211612 as its first output for its default seed 5489.  The
 * same sequence on every machine is what makes a seed the same walkers
 * everywhere. */
static void draw_is_the_reference_mt19937(void **state)
{
    (void)state;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 5489);
    assert_int_equal(gsl_rng_get(r), 3499211612UL);
    for (int i = 1; i < 9999; ++i) gsl_rng_get(r);
    assert_int_equal(gsl_rng_get(r), 4123659995UL);
    gsl_rng_free(r);
}

/* A Latin hypercube: every key's n strata hold one point each; the same
 * seed the same points to the bit; another seed others. */
static void lhs_is_stratified_and_seeded(void **state)
{
    (void)state;
    enum { N = 40 };
    double a[N * WB_POP_NDIMS], b[N * WB_POP_NDIMS], c[N * WB_POP_NDIMS];
    wb_error err = {{0}};
    assert_int_equal(wb_pop_lhs(N, 7, a, &err), WB_OK);
    assert_int_equal(wb_pop_lhs(N, 7, b, &err), WB_OK);
    assert_int_equal(wb_pop_lhs(N, 8, c, &err), WB_OK);
    assert_memory_equal(a, b, sizeof a);
    int same = 0;
    for (int i = 0; i < N * WB_POP_NDIMS; ++i) same += a[i] == c[i];
    assert_int_equal(same, 0);
    for (int j = 0; j < WB_POP_NDIMS; ++j) {
        int seen[N] = {0};
        for (int i = 0; i < N; ++i) {
            const double u = a[i * WB_POP_NDIMS + j];
            assert_true(u >= 0.0 && u < 1.0);
            seen[(int)floor(N * u)]++;
        }
        for (int s = 0; s < N; ++s) assert_int_equal(seen[s], 1);
    }
    /* and the bounds of the call */
    assert_int_equal(wb_pop_lhs(0, 7, a, &err), WB_ERR_INPUT);
    assert_int_equal(wb_pop_lhs(N, 0, a, &err), WB_ERR_INPUT);
    assert_non_null(strstr(err.msg, "--seed"));
}

/* v within [lo, hi] up to the rounding to WB_POP_DIGITS digits. */
static int within(double v, double lo, double hi)
{
    const double slack = 1e-5 * fmax(fabs(lo), fabs(hi));
    return v >= lo - slack && v <= hi + slack;
}

static const wb_field *key_field(const char *key)
{
    char section[16];
    const char *dot = strchr(key, '.');
    snprintf(section, sizeof section, "%.*s", (int)(dot - key), key);
    return wb_field_find(section, dot + 1);
}

/* Every walker lies inside the stated ranges (docs/population.md), both
 * legs alike, a valid description, each value exactly its six-digit
 * text; its base is the scenario of the nearest slope. */
static void walkers_lie_in_the_design_space(void **state)
{
    (void)state;
    enum { N = 64 };
    wb_desc bases[2] = {load_scenario("table1.ini", NULL, 0), load_scenario("table2.ini", NULL, 0)};
    double u[N * WB_POP_NDIMS];
    wb_error err = {{0}};
    assert_int_equal(wb_pop_lhs(N, 3, u, &err), WB_OK);
    for (int i = 0; i < N; ++i) {
        wb_desc d;
        double v[WB_POP_NDIMS];
        int base = -1;
        assert_int_equal(wb_pop_walker(bases, 2, u + i * WB_POP_NDIMS, &d, v, &base, &err), WB_OK);
        assert_int_equal(wb_desc_validate(&d, &err, NULL, NULL), WB_OK);
        assert_memory_equal(&d.leg[0], &d.leg[1], sizeof d.leg[0]);
        assert_true(base == (fabs(d.gamma - 0.02) <= fabs(d.gamma - 0.11) ? 0 : 1));
        for (int j = 0; j < WB_POP_NDIMS; ++j) {
            const wb_pop_dim *dim = &wb_pop_dims[j];
            const wb_field *f = key_field(dim->key);
            assert_true(wb_field_get(f, &d) == v[j]);
            char text[32];
            snprintf(text, sizeof text, "%.*g", WB_POP_DIGITS, v[j]);
            assert_true(strtod(text, NULL) == v[j]);
            double ratio = v[j];
            if (dim->scale == WB_POP_BASE) ratio = v[j] / wb_field_get(f, &bases[base]);
            if (dim->scale == WB_POP_OF) ratio = v[j] / wb_field_get(key_field(dim->of), &d);
            if (!within(ratio, dim->lo, dim->hi))
                fail_msg("walker %d: %s = %g (%g) outside %g to %g", i, dim->key, v[j], ratio, dim->lo, dim->hi);
        }
    }
}

/* The bench of a small population: the same walkers and numbers with one
 * worker or two (a walker's unit depends only on its index), the outputs
 * there, and --seed without --population refused. */
static void population_bench_runs(void **state)
{
    (void)state;
    char dir[2][64];
    for (int k = 0; k < 2; ++k) {
        snprintf(dir[k], sizeof dir[k], "test_population_out%d", k);
        remove_tree(dir[k]);
        const char *argv[] = {"walkbench", "bench", "--population", "3", "--seed", "5", "--engines", "ode-implicit",
                              "--time", "2", "--jobs", k ? "2" : "1", "--out", dir[k], NULL};
        char err[4096];
        assert_int_equal(run_cli(argv, NULL, err, sizeof err), 0);
    }
    char path[2][128];
    for (int k = 0; k < 2; ++k) snprintf(path[k], sizeof path[k], "%s/walkers.csv", dir[k]);
    assert_int_equal(lines_in(dir[0], "walkers.csv"), 4);
    char *a = NULL, *b = NULL;
    size_t na = 0, nb = 0;
    assert_int_equal(wb_read_input(path[0], 1 << 20, "walkers", &a, &na, NULL), WB_OK);
    assert_int_equal(wb_read_input(path[1], 1 << 20, "walkers", &b, &nb, NULL), WB_OK);
    assert_int_equal(na, nb);
    assert_memory_equal(a, b, na);
    free(a);
    free(b);
    /* --resume over a whole journal runs nothing again: every number comes
     * back from the journal, the timings too (a run again would not give
     * the same wall time to 17 digits) */
    char csv0[128];
    snprintf(csv0, sizeof csv0, "%s/results.csv", dir[0]);
    char *before = NULL, *after = NULL;
    size_t nbefore = 0, nafter = 0;
    assert_int_equal(wb_read_input(csv0, 1 << 20, "results", &before, &nbefore, NULL), WB_OK);
    const char *again[] = {"walkbench", "bench", "--population", "3", "--seed", "5", "--engines", "ode-implicit",
                           "--time", "2", "--out", dir[0], "--resume", NULL};
    char rerr[4096];
    assert_int_equal(run_cli(again, NULL, rerr, sizeof rerr), 0);
    assert_int_equal(wb_read_input(csv0, 1 << 20, "results", &after, &nafter, NULL), WB_OK);
    assert_int_equal(nbefore, nafter);
    assert_memory_equal(before, after, nbefore);
    free(before);
    free(after);
    cJSON *j = read_json("test_population_out0/results.json");
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(j, "walkers")), 3);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(j, "engines")), 2);
    cJSON_Delete(j);
    assert_html_renders("test_population_out0/report.html");
    const char *bad[] = {"walkbench", "bench", "--seed", "5", NULL};
    char err[4096];
    assert_int_equal(run_cli(bad, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "--population"));
    for (int k = 0; k < 2; ++k) remove_tree(dir[k]);
}

/* results.json without its timings (the only numbers a run again changes). */
static cJSON *untimed(const char *path)
{
    cJSON *j = read_json(path);
    cJSON *e;
    cJSON_ArrayForEach(e, cJSON_GetObjectItem(j, "engines"))
    {
        cJSON_DeleteItemFromObject(e, "cpu_s_per_sim_s");
        cJSON_DeleteItemFromObject(e, "real_time_factor");
    }
    return j;
}

/* Under MPI the walkers are split across the ranks (a walker a unit) and
 * rank 0 writes the outputs: the same walkers, gaits and statistics as
 * one process's. */
#if WB_TEST_WITH_MPI
static void mpi_equals_serial(void **state)
{
    (void)state;
    remove_tree("test_population_serial");
    remove_tree("test_population_mpi");
    const char *serial[] = {"walkbench", "bench", "--population", "3", "--seed", "5", "--engines", "ode-implicit",
                            "--time", "2", "--out", "test_population_serial", NULL};
    char err[4096];
    assert_int_equal(run_cli(serial, NULL, err, sizeof err), 0);
    char cmd[2048];
    /* leak checking off for the ranks only: see test_sweep's mpi_equals_serial */
    snprintf(cmd, sizeof cmd,
             "ASAN_OPTIONS=detect_leaks=0 mpirun --allow-run-as-root --oversubscribe -x ASAN_OPTIONS -np 2 '%s' bench "
             "--population 3 --seed 5 --engines ode-implicit --time 2 --out test_population_mpi >/dev/null 2>&1",
             WB_CLI_PATH);
    assert_int_equal(system(cmd), 0);
    cJSON *a = untimed("test_population_serial/results.json"), *b = untimed("test_population_mpi/results.json");
    assert_true(cJSON_Compare(cJSON_GetObjectItem(a, "walkers"), cJSON_GetObjectItem(b, "walkers"), 1));
    assert_true(cJSON_Compare(cJSON_GetObjectItem(a, "engines"), cJSON_GetObjectItem(b, "engines"), 1));
    /* the pick's timings differ; with one 3-D engine its choice cannot */
    for (int t = 0; t < 2; ++t)
        assert_true(cJSON_Compare(cJSON_GetObjectItem(cJSON_GetArrayItem(cJSON_GetObjectItem(a, "pick"), t), "chosen"),
                                  cJSON_GetObjectItem(cJSON_GetArrayItem(cJSON_GetObjectItem(b, "pick"), t), "chosen"),
                                  1));
    cJSON_Delete(a);
    cJSON_Delete(b);
    remove_tree("test_population_serial");
    remove_tree("test_population_mpi");
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(draw_is_the_reference_mt19937),
        cmocka_unit_test(lhs_is_stratified_and_seeded),
        cmocka_unit_test(walkers_lie_in_the_design_space),
        cmocka_unit_test(population_bench_runs),
#if WB_TEST_WITH_MPI
        cmocka_unit_test(mpi_equals_serial),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
