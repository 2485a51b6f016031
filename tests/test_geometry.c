/* Tests of the foot contact geometry (core/src/geometry.c): libccd against
 * the exact answers for a convex body on a plane. */
#include "test_util.h"

#include <stdlib.h>

#include "walkbench/geometry.h"
#include "walkbench/walker.h"

/* A leg body at the paper's coordinates q: centre of mass and rotation. */
static void body_pose(const wb_desc *d, int leg, const double q[4], double com[3], double R[9])
{
    const double th = q[2 + leg], s = sin(th), c = cos(th), cc = d->leg[leg].c;
    com[0] = q[0] + cc * s;
    com[1] = q[1] - cc * c;
    com[2] = 0.0;
    const double Rm[9] = {c, -s, 0, s, c, 0, 0, 0, 1};
    for (int k = 0; k < 9; ++k) R[k] = Rm[k];
}

static double urand(unsigned *seed) { return (double)rand_r(seed) / RAND_MAX; }

/* The round foot through libccd equals docs/model.md §3's analytic result: depth
 * and point to 1e-11 m over random poses (measured worst: 2e-13 m). */
static void sphere_through_libccd_is_analytic(void **state)
{
    (void)state;
    const wb_desc d = wb_desc_default();
    unsigned seed = 11;
    int n = 0;
    for (int k = 0; k < 5000; ++k) {
        const double th = 1.2 * (urand(&seed) - 0.5);
        double q[4] = {urand(&seed), 0, th, -th};
        const double a = d.leg[0].l - d.leg[0].r;
        q[1] = a * cos(th) + d.leg[0].r - (1e-6 + 5e-3 * urand(&seed)); /* in the ground */
        double com[3], R[9];
        body_pose(&d, 0, q, com, R);
        wb_ground_contact exact, ccd;
        assert_int_equal(wb_foot_ground_contact(&d, 0, com, R, 0, &exact), 1);
        assert_int_equal(wb_foot_ground_contact(&d, 0, com, R, 1, &ccd), 1);
        const double qd[4] = {0, 0, 0, 0};
        const wb_pose p = wb_walker_pose(&d, q);
        const wb_foot ft = wb_walker_foot(&d, &p, 0, qd);
        assert_near(exact.depth, ft.delta, 1e-15);
        assert_near(exact.point[0], ft.x, 1e-15);
        assert_near(ccd.depth, exact.depth, 1e-11);
        for (int j = 0; j < 3; ++j) assert_near(ccd.point[j], exact.point[j], 1e-11);
        assert_near(ccd.normal[1], 1.0, 1e-12);
        n++;
    }
    assert_int_equal(n, 5000);
}

/* Capsule and box feet through libccd equal their exact support point along
 * -Y (wb_foot_penetration, which the role guards use), and a foot out of the
 * ground reports no contact. */
static void capsule_and_box_match_support_point(void **state)
{
    (void)state;
    for (int shape = WB_FOOT_CAPSULE; shape <= WB_FOOT_BOX; ++shape) {
        wb_desc d = wb_desc_default();
        d.foot.shape = (wb_foot_shape)shape;
        d.foot.radius = 0.05;
        d.foot.length = 0.06;
        d.foot.height = 0.03;
        d.foot.width = 0.05;
        unsigned seed = 13 + (unsigned)shape;
        for (int k = 0; k < 3000; ++k) {
            const double th = 1.2 * (urand(&seed) - 0.5);
            double q[4] = {urand(&seed), 0.39, th, -th};
            const double pen0 = wb_foot_penetration(&d, 0, q, NULL);
            const double want = (k % 4 == 0) ? -1e-3 : 1e-6 + 5e-3 * urand(&seed);
            q[1] += pen0 - want; /* move the hip to get the wanted penetration */
            double x_low;
            const double pen = wb_foot_penetration(&d, 0, q, &x_low);
            assert_near(pen, want, 1e-12);
            double com[3], R[9];
            body_pose(&d, 0, q, com, R);
            wb_ground_contact c;
            const int rc = wb_foot_ground_contact(&d, 0, com, R, 1, &c);
            if (want < 0) {
                assert_int_equal(rc, 0);
                continue;
            }
            assert_int_equal(rc, 1);
            assert_near(c.depth, want, 1e-11);
            assert_near(c.point[1], -want, 1e-11);
            /* a flat box face has a whole set of lowest points: x only when
             * an edge or corner is lowest */
            if (shape == WB_FOOT_CAPSULE || fabs(sin(th)) > 1e-6) assert_near(c.point[0], x_low, 1e-9);
        }
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sphere_through_libccd_is_analytic),
        cmocka_unit_test(capsule_and_box_match_support_point),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
