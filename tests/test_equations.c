/* Tests of the paper's equations (core/src/walker.c) and the reference
 * core's right-hand side and Jacobian (engines/reference). */
#include "test_util.h"

#include <stdlib.h>
#include <string.h>

#include "walkbench/reference.h"
#include "walkbench/law.h"
#include "walkbench/run.h"
#include "walkbench/walker.h"

/* A reproducible configuration near walking ones. */
static void random_state(unsigned *seed, double q[4], double qd[4])
{
    double u[8];
    for (int i = 0; i < 8; ++i) u[i] = (double)rand_r(seed) / RAND_MAX - 0.5;
    q[0] = u[0];
    q[1] = 0.39 + 0.01 * u[1];
    q[2] = 1.2 * u[2];
    q[3] = 1.2 * u[3];
    qd[0] = 0.5 + u[4];
    qd[1] = 0.2 * u[5];
    qd[2] = 4.0 * u[6];
    qd[3] = 4.0 * u[7];
}

static wb_desc asymmetric(void)
{
    /* Different legs and a hip mass, so no term can hide behind symmetry. */
    wb_desc d = wb_desc_default();
    d.leg[1] = (wb_leg){.m = 1.3, .l = 0.38, .c = 0.14, .r = 0.05, .J = 0.007};
    d.M = 0.4;
    return d;
}

/* Symmetric and positive definite: Cholesky succeeds with positive pivots. */
static void mass_matrix_spd(void **state)
{
    (void)state;
    const wb_desc d = asymmetric();
    unsigned seed = 1;
    for (int k = 0; k < 200; ++k) {
        double q[4], qd[4], M[4][4];
        random_state(&seed, q, qd);
        wb_pose p = wb_walker_pose(&d, q);
        wb_walker_mass_matrix(&d, &p, M);
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c) assert_near(M[r][c], M[c][r], 0.0);
        double L[4][4] = {{0}};
        for (int j = 0; j < 4; ++j) {
            double s = M[j][j];
            for (int m = 0; m < j; ++m) s -= L[j][m] * L[j][m];
            assert_true(s > 1e-6);
            L[j][j] = sqrt(s);
            for (int i = j + 1; i < 4; ++i) {
                double t = M[i][j];
                for (int m = 0; m < j; ++m) t -= L[i][m] * L[j][m];
                L[i][j] = t / L[j][j];
            }
        }
    }
}

/* The kinetic energy from the mass matrix equals the one summed from the
 * bodies' own velocities (a second, independent formula). */
static void kinetic_energy_from_bodies(void **state)
{
    (void)state;
    const wb_desc d = asymmetric();
    unsigned seed = 2;
    for (int k = 0; k < 100; ++k) {
        double q[4], qd[4];
        random_state(&seed, q, qd);
        double T = 0.5 * d.M * (qd[0] * qd[0] + qd[1] * qd[1]);
        for (int i = 0; i < 2; ++i) {
            const wb_leg *L = &d.leg[i];
            const double th = q[2 + i], w = qd[2 + i];
            const double vx = qd[0] + L->c * w * cos(th), vy = qd[1] + L->c * w * sin(th);
            T += 0.5 * L->m * (vx * vx + vy * vy) + 0.5 * L->J * w * w;
        }
        wb_pose p = wb_walker_pose(&d, q);
        assert_near(wb_walker_kinetic(&d, &p, qd), T, 1e-12 * (1 + T));
    }
}

/* The generalized gravity forces are minus the gradient of the potential;
 * the velocity terms vanish at rest (so the static part of the bias is the
 * gravity force alone). */
static void gravity_is_potential_gradient(void **state)
{
    (void)state;
    wb_desc d = asymmetric();
    d.gamma = 0.1;
    unsigned seed = 3;
    const double zero[4] = {0, 0, 0, 0};
    for (int k = 0; k < 100; ++k) {
        double q[4], qd[4], b[4];
        random_state(&seed, q, qd);
        wb_pose p = wb_walker_pose(&d, q);
        wb_walker_bias(&d, &p, zero, b);
        for (int j = 0; j < 4; ++j) {
            double qp[4], qm[4];
            memcpy(qp, q, sizeof qp);
            memcpy(qm, q, sizeof qm);
            const double h = 1e-6;
            qp[j] += h;
            qm[j] -= h;
            wb_pose pp = wb_walker_pose(&d, qp), pm = wb_walker_pose(&d, qm);
            const double grad = (wb_walker_potential(&d, &pp) - wb_walker_potential(&d, &pm)) / (2 * h);
            assert_near(b[j], -grad, 1e-7);
        }
    }
}

/* The contact's generalized force does the work of (f, N) on the foot's
 * material point: Q . qd = f vt + N (-delta_dot). */
static void contact_force_virtual_power(void **state)
{
    (void)state;
    const wb_desc d = asymmetric();
    unsigned seed = 4;
    for (int k = 0; k < 100; ++k) {
        double q[4], qd[4];
        random_state(&seed, q, qd);
        wb_pose p = wb_walker_pose(&d, q);
        for (int i = 0; i < 2; ++i) {
            double Q[4] = {0};
            const double N = 37.0, f = -4.5;
            wb_walker_add_contact(&d, &p, i, N, f, Q);
            const wb_foot ft = wb_walker_foot(&d, &p, i, qd);
            double P = 0.0;
            for (int j = 0; j < 4; ++j) P += Q[j] * qd[j];
            assert_near(P, f * ft.vt + N * (-ft.delta_dot), 1e-10);
            /* and delta_dot is the time derivative of delta */
            double q2[4];
            for (int j = 0; j < 4; ++j) q2[j] = q[j] + 1e-7 * qd[j];
            wb_pose p2 = wb_walker_pose(&d, q2);
            assert_near((wb_walker_foot(&d, &p2, i, qd).delta - ft.delta) / 1e-7, ft.delta_dot, 1e-5);
        }
    }
}

/* The analytic Jacobian against central differences of the right-hand
 * side, in every friction regime and with the normal force both free and
 * clamped.  Each case keeps away from the law's joints (|v| = vs, vd and the
 * clamp), where the second derivative jumps and central differences are off
 * by h times the jump. */
static void jacobian_matches_differences(void **state)
{
    (void)state;
    wb_desc d = wb_desc_default();
    d.leg[1].m = 1.3; /* asymmetric masses, same geometry */
    d.leg[1].c = 0.14;
    d.leg[1].J = 0.007;
    d.M = 0.4;
    const wb_roles roles = {.role = {WB_STANCE, WB_STANCE}};
    const double a = d.leg[0].l - d.leg[0].r, r = d.leg[0].r;
    const double vts[] = {-2e-3, -5e-4, -1.2e-4, -3e-5, 0.0, 4e-5, 2e-4, 6e-4, 3e-3};
    const double rates[] = {0.03, -0.05, -0.3}; /* -0.3 < -k/c: clamped */
    for (size_t k = 0; k < sizeof vts / sizeof vts[0]; ++k)
        for (size_t m = 0; m < 3; ++m) {
            double y[8] = {0.1, 0.0, 0.12, -0.11, 0.0, 0.0, -1.1, 0.7};
            y[1] = a * cos(y[2]) + r - 5e-4; /* leg 1 0.5 mm in, leg 2 0.87 mm */
            y[4] = vts[k] - (a * cos(y[2]) + r) * y[6];
            y[5] = -rates[m] - a * sin(y[2]) * y[6];
            double J[8][8];
            assert_int_equal(wb_reference_jacobian(&d, &roles, y, J), 0);
            for (int c = 0; c < 8; ++c) {
                double yp[8], ym[8], fp[8], fm[8];
                memcpy(yp, y, sizeof y);
                memcpy(ym, y, sizeof y);
                /* small against vs = 1e-4 m/s and against the penetration */
                const double h = 1e-9;
                yp[c] += h;
                ym[c] -= h;
                assert_int_equal(wb_reference_rhs(&d, &roles, yp, fp), 0);
                assert_int_equal(wb_reference_rhs(&d, &roles, ym, fm), 0);
                for (int row = 0; row < 8; ++row) {
                    const double fd = (fp[row] - fm[row]) / (2 * h);
                    /* Round-off of the differences: |F| eps / h, with |F| up
                     * to 1e3 m/s^2, is 0.2; the truncation error, h^2 times
                     * the third derivative, is far smaller. */
                    assert_near(J[row][c], fd, 1e-5 * fabs(fd) + 0.5);
                }
            }
        }
}

/* M qdd = b + Q: the structured mass solve is exact. */
static void accelerations_solve_the_equations(void **state)
{
    (void)state;
    const wb_desc d = asymmetric();
    wb_roles roles = {.role = {WB_STANCE, WB_SWING}};
    unsigned seed = 6;
    for (int k = 0; k < 100; ++k) {
        double y[8], yd[8], M[4][4], b[4];
        random_state(&seed, y, y + 4);
        assert_int_equal(wb_reference_rhs(&d, &roles, y, yd), 0);
        wb_pose p = wb_walker_pose(&d, y);
        wb_walker_mass_matrix(&d, &p, M);
        wb_walker_bias(&d, &p, y + 4, b);
        const wb_foot ft = wb_walker_foot(&d, &p, 0, y + 4);
        const double N = wb_law_normal(&d.contact, ft.delta, ft.delta_dot, NULL, NULL);
        wb_walker_add_contact(&d, &p, 0, N, wb_law_friction_coef(&d.contact, ft.vt, NULL) * N, b);
        for (int r = 0; r < 4; ++r) {
            double lhs = 0.0;
            for (int c = 0; c < 4; ++c) lhs += M[r][c] * yd[4 + c];
            assert_near(lhs, b[r], 1e-9 * (1.0 + fabs(b[r])));
            assert_near(yd[r], y[4 + r], 0.0);
        }
    }
}

/* ---- energy conservation through the whole run loop ----------------------- */

static double energy_drift(const wb_desc *d, double T)
{
    double E0;
    const double worst = energy_excursion(d, &wb_engine_reference, 0, T, &E0);
    return worst / fabs(E0);
}

/* Free flight: the Lagrangian alone conserves T + V. */
static void energy_conserved_without_contact(void **state)
{
    (void)state;
    const char *sets[] = {"contact.enabled=false", "run.rtol=1e-11", "run.atol=1e-12"};
    const wb_desc d = load_scenario("table1.ini", sets, 3);
    assert_true(energy_drift(&d, 5.0) < 1e-7);
}

/* Elastic, frictionless contact (c = 0, mu = 0) is conservative too, roles
 * and all: T + V + the feet's elastic energy (docs/model.md §4). */
static void energy_conserved_elastic_frictionless(void **state)
{
    (void)state;
    const char *sets[] = {"contact.c=0", "contact.mus=0", "contact.mud=0",
                          "run.rtol=1e-11", "run.atol=1e-12"};
    const wb_desc d = load_scenario("table1.ini", sets, 5);
    assert_true(energy_drift(&d, 5.0) < 1e-7);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(mass_matrix_spd),
        cmocka_unit_test(kinetic_energy_from_bodies),
        cmocka_unit_test(gravity_is_potential_gradient),
        cmocka_unit_test(contact_force_virtual_power),
        cmocka_unit_test(jacobian_matches_differences),
        cmocka_unit_test(accelerations_solve_the_equations),
        cmocka_unit_test(energy_conserved_without_contact),
        cmocka_unit_test(energy_conserved_elastic_frictionless),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
