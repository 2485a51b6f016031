/* Tests of the walker's animation (support/anim.h): walker.html of
 * `walkbench run --out` holds the run's trajectory decimated to the frame
 * rate, the same numbers as trajectory.csv, and needs no network; a track
 * keeps the last seconds it is asked to. */
#include "test_util.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "anim.h"

static void walker_html_is_the_trajectory(void **state)
{
    (void)state;
    char dir[] = "/tmp/wb_test_anim_XXXXXX";
    assert_non_null(mkdtemp(dir));
    const char *argv[] = {"walkbench", "run", WB_SCENARIO_DIR "/table1.ini", "--time", "3", "--out", dir, NULL};
    char err[4096];
    assert_int_equal(run_cli(argv, NULL, err, sizeof err), 0);
    char path[1100];
    snprintf(path, sizeof path, "%s/walker.html", dir);
    char *html = wb_read_file(path, NULL);
    assert_non_null(html);
    /* self-contained: nothing is loaded from anywhere */
    assert_null(strstr(html, "http"));
    assert_null(strstr(html, " src="));
    assert_null(strstr(html, "<link"));
    assert_non_null(strstr(html, "createElement('canvas')"));
    cJSON *a = anim_data(html, 0);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(a, "tracks")), 1);
    assert_near(cJSON_GetObjectItem(a, "gamma")->valuedouble, 0.02, 1e-12);
    const cJSON *leg = cJSON_GetArrayItem(cJSON_GetObjectItem(a, "legs"), 1);
    assert_near(cJSON_GetObjectItem(leg, "l")->valuedouble, 0.4, 1e-12);
    assert_near(cJSON_GetObjectItem(leg, "r")->valuedouble, 0.08, 1e-12);
    snprintf(path, sizeof path, "%s/trajectory.csv", dir);
    const int frames = anim_matches_csv(a, "reference", path);
    /* 50 frames a second over 3 s, the one at t = 3 included */
    assert_in_range(frames, 150, 151);
    print_message("walker.html: %d frames, %zu bytes\n", frames, strlen(html));
    cJSON_Delete(a);
    free(html);
    remove_tree(dir);
}

/* A track that keeps the last 10 s of a 100 s run: its page starts 10 s
 * before its last frame, one frame per 20 ms, at the samples' own times. */
static void a_track_keeps_its_span(void **state)
{
    (void)state;
    wb_anim_track t;
    wb_anim_track_init(&t, "x", 10.0);
    for (int i = 0; i <= 100000; ++i) {
        const double row[WB_ANIM_COLS] = {i * 1e-3 + 3e-4, i * 1e-3};
        wb_anim_track_add(&t, row);
    }
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_text h = {0};
    wb_anim_html(&h, &d, &t, 1, 0);
    cJSON *a = anim_data(h.s, 0);
    const cJSON *ts = cJSON_GetObjectItem(cJSON_GetArrayItem(cJSON_GetObjectItem(a, "tracks"), 0), "t");
    const int n = cJSON_GetArraySize(ts);
    assert_int_equal(n, 501); /* both ends */
    assert_near(cJSON_GetArrayItem(ts, 0)->valuedouble, 90.0003, 1e-9);
    assert_near(cJSON_GetArrayItem(ts, n - 1)->valuedouble, 100.0003, 1e-9);
    for (int i = 1; i < n; ++i)
        assert_near(cJSON_GetArrayItem(ts, i)->valuedouble - cJSON_GetArrayItem(ts, i - 1)->valuedouble, 0.02, 1e-9);
    cJSON_Delete(a);
    free(h.s);
    wb_anim_track_free(&t);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(walker_html_is_the_trajectory),
        cmocka_unit_test(a_track_keeps_its_span),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
