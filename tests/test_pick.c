/* The pick's tie rule, finalists and statistics (wb_pick_choose,
 * wb_pick_finalists, wb_pick_quartile, wb_pick_order_stat,
 * bench/harness/pick.c) on made-up finalists, so that each expected choice
 * follows from the rule as harness.h states it: the cheapest by cost (the
 * timings' lower quartile); the finalists within WB_PICK_TIE_RATIO (1.3)
 * of it tied with it; among the tied the most accurate, then the cheaper,
 * then the name, then dt.  No timing is measured here: the costs are
 * numbers given. */
#include "test_util.h"

#include <cjson/cJSON.h>
#include <string.h>

#include "harness.h"

/* A finalist: engine, dt [s], accuracy (relative), cost [CPU s per
 * simulated s] (its pool cost the same), and its timings' median and the
 * median's interval. */
static wb_pick_candidate fin_full(const char *engine, double dt, double acc, double cost, double med, double lo,
                                  double hi)
{
    wb_pick_candidate c;
    memset(&c, 0, sizeof c);
    snprintf(c.engine, sizeof c.engine, "%s", engine);
    c.dt = dt;
    c.accuracy = acc;
    c.pool_cost = cost;
    c.samples = 11;
    c.cost = cost;
    c.cost_median = med, c.cost_lo = lo, c.cost_hi = hi;
    c.rtf_median = 1 / med, c.rtf_lo = 1 / hi, c.rtf_hi = 1 / lo;
    return c;
}

/* The same with a median 5 % above the cost and an interval of +-5 % about it. */
static wb_pick_candidate fin(const char *engine, double dt, double acc, double cost)
{
    return fin_full(engine, dt, acc, cost, 1.05 * cost, cost, 1.1 * cost);
}

/* Which finalist was chosen, by name and dt (an index depends on the order). */
static void assert_chosen(const wb_pick_candidate *f, const wb_pick_choice *ch, const char *engine, double dt)
{
    assert_true(ch->chosen >= 0);
    assert_string_equal(f[ch->chosen].engine, engine);
    assert_true(f[ch->chosen].dt == dt);
}

/* Three finalists far apart (each at least twice another: past 1.3): the
 * cheapest, though not the most accurate, with no tie. */
static void clear_winner(void **state)
{
    (void)state;
    const wb_pick_candidate f[3] = {fin("b", 1e-3, 0.002, 2.0), fin("a", 2e-3, 0.004, 1.0), fin("c", 5e-4, 0.001, 3.0)};
    const wb_pick_choice ch = wb_pick_choose(3, f);
    assert_int_equal(ch.cheapest, 1);
    assert_int_equal(ch.chosen, 1);
    assert_int_equal(ch.ntied, 0);
    assert_false(ch.by_accuracy);
    char s[1024];
    wb_pick_sentence(s, sizeof s, f, 3, &ch, "worst error");
    assert_non_null(strstr(s, "**a** at dt = 0.002 s"));
    assert_non_null(strstr(s, "worst error 0.40 %"));
    assert_non_null(strstr(s, "1 CPU s per simulated s (the lower quartile of 11 timings; median 1.05"));
    assert_null(strstr(s, "tied"));
}

/* b costs 1.2 times the cheapest a (within 1.3): tied within timing noise,
 * and b, the more accurate (1 % against 3 %), is chosen.  c is more
 * accurate still but costs 1.4 times a: it is within 1.3 of b (1.17), not
 * of the cheapest, and a tie is with the cheapest, not a chain, so c is
 * not chosen. */
static void tie_by_accuracy(void **state)
{
    (void)state;
    const wb_pick_candidate f[3] = {fin("a", 1e-3, 0.03, 1.0), fin("b", 1e-3, 0.01, 1.2), fin("c", 1e-3, 0.001, 1.4)};
    const wb_pick_choice ch = wb_pick_choose(3, f);
    assert_int_equal(ch.cheapest, 0);
    assert_chosen(f, &ch, "b", 1e-3);
    assert_int_equal(ch.ntied, 1);
    assert_true(ch.by_accuracy);
    assert_true(wb_pick_tied(&f[0], &f[1]) && wb_pick_tied(&f[1], &f[0]));
    assert_false(wb_pick_tied(&f[0], &f[2]));
    assert_true(wb_pick_tied(&f[1], &f[2]));
    /* the report says so, naming the cheapest with its cost */
    char s[1024];
    wb_pick_sentence(s, sizeof s, f, 3, &ch, "worst error");
    assert_non_null(strstr(s, "**b**"));
    assert_non_null(strstr(s, "tied within timing noise with a at dt = 0.001 s (1 CPU s per simulated s, within 1.3 "
                              "times; worst error 3.00 %)"));
    assert_non_null(strstr(s, "chosen by accuracy"));
    /* and results.json: the tie, whom, and that accuracy decided */
    cJSON *j = wb_pick_json(0.05, f, 3, &ch);
    assert_true(cJSON_IsTrue(cJSON_GetObjectItem(j, "tie")));
    assert_true(cJSON_IsTrue(cJSON_GetObjectItem(j, "by_accuracy")));
    assert_string_equal(cJSON_GetObjectItem(cJSON_GetObjectItem(j, "chosen"), "engine")->valuestring, "b");
    assert_string_equal(cJSON_GetObjectItem(cJSON_GetObjectItem(j, "cheapest"), "engine")->valuestring, "a");
    const cJSON *fs = cJSON_GetObjectItem(j, "finalists");
    assert_int_equal(cJSON_GetArraySize(fs), 3);
    assert_false(cJSON_IsTrue(cJSON_GetObjectItem(cJSON_GetArrayItem(fs, 0), "tied_with_cheapest"))); /* itself */
    assert_true(cJSON_IsTrue(cJSON_GetObjectItem(cJSON_GetArrayItem(fs, 1), "tied_with_cheapest")));
    assert_false(cJSON_IsTrue(cJSON_GetObjectItem(cJSON_GetArrayItem(fs, 2), "tied_with_cheapest")));
    assert_int_equal(cJSON_GetObjectItem(cJSON_GetArrayItem(fs, 1), "timings")->valueint, 11);
    assert_true(cJSON_GetObjectItem(cJSON_GetArrayItem(fs, 1), "cpu_s_per_sim_s")->valuedouble == 1.2);
    cJSON_Delete(j);
    /* the ratio's edge is a tie: 1.3 times the cheapest (1.3 * 1.0 is 1.3
     * to the bit) */
    const wb_pick_candidate g[2] = {fin("a", 1e-3, 0.03, 1.0), fin("b", 1e-3, 0.01, 1.3)};
    const wb_pick_choice gh = wb_pick_choose(2, g);
    assert_chosen(g, &gh, "b", 1e-3);
    /* the cheapest tied and the most accurate as well: a tie, not decided by it */
    const wb_pick_candidate h[2] = {fin("a", 1e-3, 0.01, 1.0), fin("b", 1e-3, 0.03, 1.1)};
    const wb_pick_choice hh = wb_pick_choose(2, h);
    assert_chosen(h, &hh, "a", 1e-3);
    assert_int_equal(hh.ntied, 1);
    assert_false(hh.by_accuracy);
    wb_pick_sentence(s, sizeof s, h, 2, &hh, "worst error");
    assert_null(strstr(s, "chosen by accuracy"));
}

/* Past the ratio by a hair (1.31 times): no tie, the cheaper chosen
 * although its error (4.9 %) is ten times b's. */
static void apart_by_cost(void **state)
{
    (void)state;
    const wb_pick_candidate f[2] = {fin("b", 5e-4, 0.0049, 1.31), fin("a", 2.5e-3, 0.049, 1.0)};
    const wb_pick_choice ch = wb_pick_choose(2, f);
    assert_chosen(f, &ch, "a", 2.5e-3);
    assert_int_equal(ch.ntied, 0);
    assert_false(ch.by_accuracy);
    cJSON *j = wb_pick_json(0.05, f, 2, &ch);
    assert_true(cJSON_IsFalse(cJSON_GetObjectItem(j, "tie")));
    assert_true(cJSON_IsFalse(cJSON_GetObjectItem(j, "by_accuracy")));
    cJSON_Delete(j);
}

/* The cost compared is the lower quartile, not the median: b's median
 * (2.0, its interval 1.9-2.1, far from a's 0.99-1.01) is twice a's, but
 * its cost 1.25 is within 1.3 of a's 1.0 -- its slow timings are the
 * host's -- so b ties and wins on accuracy; c's median 1.0 and interval
 * 0.98-1.02 are a's, but its cost 1.35 is past the ratio, and it does
 * not tie. */
static void quartile_not_median(void **state)
{
    (void)state;
    const wb_pick_candidate f[3] = {fin_full("a", 1e-3, 0.03, 1.0, 1.0, 0.99, 1.01),
                                    fin_full("b", 5e-4, 0.01, 1.25, 2.0, 1.9, 2.1),
                                    fin_full("c", 5e-4, 0.001, 1.35, 1.0, 0.98, 1.02)};
    const wb_pick_choice ch = wb_pick_choose(3, f);
    assert_int_equal(ch.cheapest, 0);
    assert_chosen(f, &ch, "b", 5e-4);
    assert_int_equal(ch.ntied, 1);
    assert_false(wb_pick_tied(&f[0], &f[2]));
}

/* Every order of five finalists gives the same choice and the same
 * cheapest: among them two of equal cost (1.0) whose accuracy breaks it
 * for the cheapest (p, 2 %), all within 1.3 of it, two as accurate as the
 * best (q and r both 1 %, q's cost 1.05 the cheaper: q), and a twin of q
 * with another dt (same engine, accuracy and cost: the smaller dt wins,
 * so q at 1e-3 over q at 2e-3). */
static void any_order(void **state)
{
    (void)state;
    const wb_pick_candidate base[5] = {
        fin("p", 1e-3, 0.02, 1.0),  fin("s", 1e-3, 0.03, 1.0),  fin("r", 1e-3, 0.01, 1.08),
        fin("q", 2e-3, 0.01, 1.05), fin("q", 1e-3, 0.01, 1.05),
    };
    /* every permutation of 5 (Heap's algorithm, iterative) */
    int perm[5] = {0, 1, 2, 3, 4}, c[5] = {0}, tried = 0;
    for (int i = 0;;) {
        wb_pick_candidate f[5];
        for (int k = 0; k < 5; ++k) f[k] = base[perm[k]];
        const wb_pick_choice ch = wb_pick_choose(5, f);
        assert_chosen(f, &ch, "q", 1e-3);
        assert_string_equal(f[ch.cheapest].engine, "p");
        assert_int_equal(ch.ntied, 4); /* all four within 1.3 of p's 1.0 */
        assert_true(ch.by_accuracy);
        /* the finalists by the pool's cost, likewise: by cost, then name, then dt */
        int out[3];
        assert_int_equal(wb_pick_finalists(5, f, 0.05, 3, out), 3);
        assert_string_equal(f[out[0]].engine, "p"); /* 1.0, "p" < "s" */
        assert_string_equal(f[out[1]].engine, "s");
        assert_string_equal(f[out[2]].engine, "q"); /* 1.05: the two q's, the smaller dt first */
        assert_true(f[out[2]].dt == 1e-3);
        ++tried;
        while (i < 5 && c[i] >= i) c[i++] = 0;
        if (i == 5) break;
        const int a = i % 2 ? c[i] : 0, t = perm[a];
        perm[a] = perm[i], perm[i] = t;
        c[i]++;
        i = 0;
    }
    assert_int_equal(tried, 120);
}

/* One finalist: chosen, no tie; none, or none with a cost (NaN: not
 * timed and no pool cost): nothing chosen, and the sentence is empty; a
 * finalist without a cost beside one with is left out. */
static void degenerate(void **state)
{
    (void)state;
    const wb_pick_candidate one = fin("a", 1e-3, 0.01, 1.0);
    wb_pick_choice ch = wb_pick_choose(1, &one);
    assert_int_equal(ch.chosen, 0);
    assert_int_equal(ch.cheapest, 0);
    assert_int_equal(ch.ntied, 0);
    assert_false(ch.by_accuracy);
    ch = wb_pick_choose(0, NULL);
    assert_int_equal(ch.chosen, -1);
    assert_int_equal(ch.cheapest, -1);
    char s[256] = "x";
    wb_pick_sentence(s, sizeof s, NULL, 0, &ch, "worst error");
    assert_string_equal(s, "");
    cJSON *j = wb_pick_json(0.01, NULL, 0, &ch);
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(j, "chosen")));
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(j, "finalists")), 0);
    cJSON_Delete(j);
    wb_pick_candidate two[2] = {fin("a", 1e-3, 0.001, NAN), fin("b", 1e-3, 0.04, 2.0)};
    ch = wb_pick_choose(2, two);
    assert_chosen(two, &ch, "b", 1e-3);
    assert_int_equal(ch.ntied, 0);
    ch = wb_pick_choose(1, two);
    assert_int_equal(ch.chosen, -1);
}

/* The finalists: only those within the target (a NaN accuracy, a run
 * that did not walk, never) with a pool cost, at most max, the cheapest
 * first; none within it gives none. */
static void finalists(void **state)
{
    (void)state;
    wb_pick_candidate c[6] = {fin("a", 1e-3, 0.009, 4.0), fin("b", 1e-3, 0.011, 1.0), fin("c", 1e-3, NAN, 0.5),
                              fin("d", 1e-3, 0.002, 3.0), fin("e", 1e-3, 0.010, 2.0), fin("f", 1e-3, 0.001, NAN)};
    int out[3];
    /* within 1 %: a, d, e (b is 1.1 %, c did not walk, f has no cost) */
    assert_int_equal(wb_pick_finalists(6, c, 0.01, 3, out), 3);
    assert_string_equal(c[out[0]].engine, "e");
    assert_string_equal(c[out[1]].engine, "d");
    assert_string_equal(c[out[2]].engine, "a");
    /* at most 2: the two cheapest */
    assert_int_equal(wb_pick_finalists(6, c, 0.01, 2, out), 2);
    assert_string_equal(c[out[0]].engine, "e");
    assert_string_equal(c[out[1]].engine, "d");
    /* within 5 %, b joins and is the cheapest */
    assert_int_equal(wb_pick_finalists(6, c, 0.05, 3, out), 3);
    assert_string_equal(c[out[0]].engine, "b");
    assert_int_equal(wb_pick_finalists(6, c, 1e-4, 3, out), 0);
    assert_int_equal(wb_pick_finalists(0, NULL, 0.05, 3, out), 0);
}

/* The lower quartile's rank: floor((k + 1) / 4), at least 1 -- the
 * quartile's usual position (k + 1) / 4 among k sorted values, rounded
 * towards the quicker end. */
static void lower_quartile(void **state)
{
    (void)state;
    const int want[16] = {0, 1, 1, 1, 1, 1, 1, 2, 2, 2, 2, 3, 3, 3, 3, 4}; /* k = 0 .. 15 */
    for (int k = 0; k < 16; ++k) assert_int_equal(wb_pick_quartile(k), want[k]);
}

/* The median's interval (wb_pick_order_stat) against its definition,
 * counted out: each of k timings falls below or above the true median
 * with probability 1/2, independently, so over the 2^k equally likely
 * patterns x(j) .. x(k + 1 - j) holds the median in those with at least j
 * below and j above; the interval is the largest j whose share is at
 * least WB_PICK_CONFIDENCE, else 1.  And the values harness.h quotes. */
static void median_interval(void **state)
{
    (void)state;
    for (int k = 1; k <= 16; ++k) {
        int want = 1;
        for (int j = 1; j <= (k + 1) / 2; ++j) {
            long hold = 0;
            for (long p = 0; p < (1L << k); ++p) {
                const int below = __builtin_popcountl((unsigned long)p);
                hold += below >= j && k - below >= j;
            }
            if ((double)hold / (double)(1L << k) >= WB_PICK_CONFIDENCE) want = j;
        }
        assert_int_equal(wb_pick_order_stat(k), want);
    }
    assert_int_equal(wb_pick_order_stat(5), 1); /* 1 - 2/32 = 93.8 % */
    assert_int_equal(wb_pick_order_stat(9), 2);
    assert_int_equal(wb_pick_order_stat(11), 3);
    assert_int_equal(wb_pick_order_stat(15), 4);
    assert_int_equal(wb_pick_order_stat(4), 1); /* 87.5 %: none reaches 90 %, the range */
    assert_int_equal(wb_pick_order_stat(0), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(clear_winner),        cmocka_unit_test(tie_by_accuracy), cmocka_unit_test(apart_by_cost),
        cmocka_unit_test(quartile_not_median), cmocka_unit_test(any_order),       cmocka_unit_test(degenerate),
        cmocka_unit_test(finalists),           cmocka_unit_test(lower_quartile),  cmocka_unit_test(median_interval),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
