/* The pick's tie rule, finalists and cost interval (wb_pick_choose,
 * wb_pick_finalists, wb_pick_order_stat, bench/harness/pick.c) on made-up
 * finalists, so that each expected choice follows from the rule as
 * harness.h states it: the cheapest by median; the finalists whose
 * interval [lo, hi] overlaps the cheapest's tied with it; among the tied
 * the most accurate, then the cheaper median, then the name, then dt.  No
 * timing is measured here: the costs are numbers given. */
#include "test_util.h"

#include <cjson/cJSON.h>
#include <string.h>

#include "harness.h"

/* A finalist: engine, dt [s], accuracy (relative), cost median and interval
 * [CPU s per simulated s]. */
static wb_pick_candidate fin(const char *engine, double dt, double acc, double med, double lo, double hi)
{
    wb_pick_candidate c;
    memset(&c, 0, sizeof c);
    snprintf(c.engine, sizeof c.engine, "%s", engine);
    c.dt = dt;
    c.accuracy = acc;
    c.pool_cost = med;
    c.samples = 5;
    c.cost_median = med, c.cost_lo = lo, c.cost_hi = hi;
    c.rtf_median = 1 / med, c.rtf_lo = 1 / hi, c.rtf_hi = 1 / lo;
    return c;
}

/* Which finalist was chosen, by name and dt (an index depends on the order). */
static void assert_chosen(const wb_pick_candidate *f, const wb_pick_choice *ch, const char *engine, double dt)
{
    assert_true(ch->chosen >= 0);
    assert_string_equal(f[ch->chosen].engine, engine);
    assert_true(f[ch->chosen].dt == dt);
}

/* Three finalists far apart (no range overlaps another): the cheapest,
 * though not the most accurate, with no tie. */
static void clear_winner(void **state)
{
    (void)state;
    const wb_pick_candidate f[3] = {fin("b", 1e-3, 0.002, 2.0, 1.9, 2.1), fin("a", 2e-3, 0.004, 1.0, 0.95, 1.05),
                                    fin("c", 5e-4, 0.001, 3.0, 2.8, 3.2)};
    const wb_pick_choice ch = wb_pick_choose(3, f);
    assert_int_equal(ch.cheapest, 1);
    assert_int_equal(ch.chosen, 1);
    assert_int_equal(ch.ntied, 0);
    assert_false(ch.by_accuracy);
    char s[1024];
    wb_pick_sentence(s, sizeof s, f, 3, &ch, "worst error");
    assert_non_null(strstr(s, "**a** at dt = 0.002 s"));
    assert_non_null(strstr(s, "worst error 0.40 %"));
    assert_null(strstr(s, "tied"));
}

/* The cheapest's range [1.0, 1.2] overlaps b's [1.1, 1.3]: tied within
 * timing noise, and b, the more accurate (1 % against 3 %), is chosen.
 * c is more accurate still but its range [1.25, 1.6] lies above the
 * cheapest's (1.25 > 1.2) and its median 1.45 is 1.32 times the
 * cheapest's 1.1, past WB_PICK_TIE_RATIO (1.25): it is tied with b, not
 * with the cheapest, and a tie is with the cheapest, not a chain, so c is
 * not chosen. */
static void overlap_by_accuracy(void **state)
{
    (void)state;
    const wb_pick_candidate f[3] = {fin("a", 1e-3, 0.03, 1.1, 1.0, 1.2), fin("b", 1e-3, 0.01, 1.2, 1.1, 1.3),
                                    fin("c", 1e-3, 0.001, 1.45, 1.25, 1.6)};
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
    assert_non_null(strstr(s, "tied within timing noise with a at dt = 0.001 s (1.1 CPU s per simulated s, 1–1.2"));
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
    assert_int_equal(cJSON_GetObjectItem(cJSON_GetArrayItem(fs, 1), "timings")->valueint, 5);
    cJSON_Delete(j);
    /* closed ranges: the cheapest's greatest equal to another's least is a
     * tie (the medians 1.0 and 1.3 apart by more than the ratio) */
    const wb_pick_candidate g[2] = {fin("a", 1e-3, 0.03, 1.0, 0.9, 1.2), fin("b", 1e-3, 0.01, 1.3, 1.2, 1.4)};
    const wb_pick_choice gh = wb_pick_choose(2, g);
    assert_chosen(g, &gh, "b", 1e-3);
    /* the cheapest tied and the most accurate as well: a tie, not decided by it */
    const wb_pick_candidate h[2] = {fin("a", 1e-3, 0.01, 1.1, 1.0, 1.2), fin("b", 1e-3, 0.03, 1.2, 1.1, 1.3)};
    const wb_pick_choice hh = wb_pick_choose(2, h);
    assert_chosen(h, &hh, "a", 1e-3);
    assert_int_equal(hh.ntied, 1);
    assert_false(hh.by_accuracy);
    wb_pick_sentence(s, sizeof s, h, 2, &hh, "worst error");
    assert_null(strstr(s, "chosen by accuracy"));
}

/* Ranges apart by a hair ([1.0, 1.19] against [1.2, 1.6]) and medians
 * 1.1 and 1.45 (1.32 times: past the ratio 1.25): no tie, the cheaper
 * chosen although its error (4.9 %) is ten times b's. */
static void apart_by_cost(void **state)
{
    (void)state;
    const wb_pick_candidate f[2] = {fin("b", 5e-4, 0.0049, 1.45, 1.2, 1.6), fin("a", 2.5e-3, 0.049, 1.1, 1.0, 1.19)};
    const wb_pick_choice ch = wb_pick_choose(2, f);
    assert_chosen(f, &ch, "a", 2.5e-3);
    assert_int_equal(ch.ntied, 0);
    assert_false(ch.by_accuracy);
    cJSON *j = wb_pick_json(0.05, f, 2, &ch);
    assert_true(cJSON_IsFalse(cJSON_GetObjectItem(j, "tie")));
    assert_true(cJSON_IsFalse(cJSON_GetObjectItem(j, "by_accuracy")));
    cJSON_Delete(j);
}

/* Medians within WB_PICK_TIE_RATIO (1.25) are tied even when their
 * intervals are far narrower than their difference (a cost ratio moves
 * with the host's state, which one bench's timings do not see): 1.0 and
 * 1.24, each within ±1 %, tie and the more accurate is chosen; 1.0 and
 * 1.26 do not, and the cheaper is. */
static void within_ratio(void **state)
{
    (void)state;
    const wb_pick_candidate f[2] = {fin("a", 1e-3, 0.03, 1.0, 0.99, 1.01), fin("b", 5e-4, 0.01, 1.24, 1.23, 1.25)};
    wb_pick_choice ch = wb_pick_choose(2, f);
    assert_chosen(f, &ch, "b", 5e-4);
    assert_true(ch.by_accuracy);
    assert_true(wb_pick_tied(&f[0], &f[1]) && wb_pick_tied(&f[1], &f[0]));
    const wb_pick_candidate g[2] = {fin("a", 1e-3, 0.03, 1.0, 0.99, 1.01), fin("b", 5e-4, 0.01, 1.26, 1.25, 1.27)};
    ch = wb_pick_choose(2, g);
    assert_chosen(g, &ch, "a", 1e-3);
    assert_int_equal(ch.ntied, 0);
    assert_false(wb_pick_tied(&g[0], &g[1]));
}

/* Every order of five finalists gives the same choice and the same
 * cheapest: among them two of equal median (1.0) whose accuracy breaks it
 * for the cheapest (p, 2 %), one tied with p at the same accuracy as the
 * best of the tied (q and r both 1 %, q's median 1.05 the cheaper: q), a
 * twin of q with another dt (same engine, accuracy and median: the smaller
 * dt wins, so q at 1e-3 over q at 2e-3). */
static void any_order(void **state)
{
    (void)state;
    const wb_pick_candidate base[5] = {
        fin("p", 1e-3, 0.02, 1.0, 0.9, 1.1),   fin("s", 1e-3, 0.03, 1.0, 0.98, 1.02),
        fin("r", 1e-3, 0.01, 1.08, 1.0, 1.2),  fin("q", 2e-3, 0.01, 1.05, 1.0, 1.1),
        fin("q", 1e-3, 0.01, 1.05, 1.02, 1.1),
    };
    /* every permutation of 5 (Heap's algorithm, iterative) */
    int perm[5] = {0, 1, 2, 3, 4}, c[5] = {0}, tried = 0;
    for (int i = 0;;) {
        wb_pick_candidate f[5];
        for (int k = 0; k < 5; ++k) f[k] = base[perm[k]];
        const wb_pick_choice ch = wb_pick_choose(5, f);
        assert_chosen(f, &ch, "q", 1e-3);
        assert_string_equal(f[ch.cheapest].engine, "p");
        assert_int_equal(ch.ntied, 4); /* all four overlap p's [0.9, 1.1] */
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

/* One finalist: chosen, no tie; none, or none with a cost (not timed and
 * no pool cost: NaN): nothing chosen, and the sentence is empty; a
 * finalist without a cost beside one with is left out. */
static void degenerate(void **state)
{
    (void)state;
    const wb_pick_candidate one = fin("a", 1e-3, 0.01, 1.0, 0.9, 1.1);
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
    wb_pick_candidate two[2] = {fin("a", 1e-3, 0.001, NAN, NAN, NAN), fin("b", 1e-3, 0.04, 2.0, 1.9, 2.1)};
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
    wb_pick_candidate c[6] = {fin("a", 1e-3, 0.009, 4.0, 4, 4),   fin("b", 1e-3, 0.011, 1.0, 1, 1),
                              fin("c", 1e-3, NAN, 0.5, 0.5, 0.5), fin("d", 1e-3, 0.002, 3.0, 3, 3),
                              fin("e", 1e-3, 0.010, 2.0, 2, 2),   fin("f", 1e-3, 0.001, NAN, NAN, NAN)};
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
        cmocka_unit_test(clear_winner), cmocka_unit_test(overlap_by_accuracy), cmocka_unit_test(apart_by_cost),
        cmocka_unit_test(any_order),    cmocka_unit_test(degenerate),          cmocka_unit_test(finalists),
        cmocka_unit_test(within_ratio),  cmocka_unit_test(median_interval),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
