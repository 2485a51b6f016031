/* Tests of the reference's Floquet multipliers from its forward
 * sensitivities (CVODES): the engine hooks sens_start and sens
 * (engines/reference/reference.c) and the step-to-step map's Jacobian made
 * of them (wb_fp_sens_jacobian, studies/fixedpoint.c). */
#include "test_util.h"

#include <lapacke.h>
#include <stdlib.h>
#include <string.h>

#include "fixedpoint.h"
#include "walkbench/reference.h"
#include "walkbench/run.h"
#include "walkbench/walker.h"

enum { N = WB_FP_DIM, NN = WB_FP_DIM * WB_FP_DIM };

/* Table I at the given reference rtol (0: the map's own, FP_RTOL). */
static wb_desc table1_at(double rtol)
{
    wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_error err = {{0}};
    if (rtol > 0) assert_int_equal(wb_desc_set_param(&d, "reference", "rtol", rtol, "test", &err), WB_OK);
    return d;
}

/* Table I's period-one fixed point at rtol 1e-11 (k = 0) and 1e-12 (k = 1),
 * each solved once for the tests below. */
static const wb_fixedpoint *table1_fixed_point(int k)
{
    static wb_fixedpoint fp[2];
    static int solved[2];
    if (!solved[k]) {
        const wb_desc d = table1_at(k ? 1e-12 : 1e-11);
        wb_error err = {{0}};
        assert_int_equal(wb_fp_solve(&d, &wb_engine_reference, 1, NULL, &fp[k], &err), WB_OK);
        assert_true(fp[k].converged);
        solved[k] = 1;
    }
    return &fp[k];
}

/* dP/ds at s by central differences of step h, column-major. */
static void central_differences(const wb_desc *d, const double s[N], double h, double J[NN])
{
    for (int c = 0; c < N; ++c) {
        double sp[N], sm[N], fp[N], fm[N];
        memcpy(sp, s, sizeof sp);
        memcpy(sm, s, sizeof sm);
        sp[c] += h;
        sm[c] -= h;
        assert_int_equal(wb_fp_map(d, &wb_engine_reference, 1, sp, fp, NULL, NULL), 0);
        assert_int_equal(wb_fp_map(d, &wb_engine_reference, 1, sm, fm, NULL, NULL), 0);
        for (int r = 0; r < N; ++r) J[c * N + r] = (fp[r] - fm[r]) / (2 * h);
    }
}

static double max_diff(const double *a, const double *b, int n)
{
    double m = 0;
    for (int i = 0; i < n; ++i) m = fmax(m, fabs(a[i] - b[i]));
    return m;
}

/* (a) The Jacobian from the sensitivities is the map's derivative: central
 * differences of step h carry a truncation error C h^2 + D h^4 + ...
 * (C ~ 1e5 here: the contact's stiff phases) and the map's noise over h
 * (~1e-10 at rtol 1e-12: a change of s changes CVODE's step sequence), so
 * no single step gets them closer than ~1e-5 (h = 1e-5; at 1e-6 the noise
 * gives 1e-4).  From three steps h, 2h, 4h the h^2 term is removed
 * (Richardson: R = (4 J(h) - J(2h)) / 3, off by -4 D h^4) and the h^4 term
 * estimated from the differences themselves: with d1 = J(2h) - J(h) =
 * 3 C h^2 + 15 D h^4 and d2 = J(4h) - J(2h) = 12 C h^2 + 240 D h^4,
 * d2 - 4 d1 = 180 D h^4, so R's error is |d2 - 4 d1| / 45.  At h = 1e-4
 * the noise in R is ~1.5 x 1e-10 / h = 1.5e-6.  The sensitivities' Jacobian
 * must then lie within 3 (|d2 - 4 d1| / 45) + 3e-6 of R, entry by entry --
 * and far closer to it than J(h) is (it has the h^2 trend of the
 * differences, not their error).  Without the correction by the strike's
 * time (dt_s/ds) the Jacobian is off by O(1); with a leg swapped, too. */
static void sens_jacobian_is_the_maps_derivative(void **state)
{
    (void)state;
    const wb_desc d = table1_at(0);
    const wb_fixedpoint *fp = table1_fixed_point(1);
    double Js[NN], J1[NN], J2[NN], J4[NN];
    assert_int_equal(wb_fp_sens_jacobian(&d, &wb_engine_reference, 1, fp->s, Js), 0);
    const double h = 1e-4;
    central_differences(&d, fp->s, h, J1);
    central_differences(&d, fp->s, 2 * h, J2);
    central_differences(&d, fp->s, 4 * h, J4);
    double worst = 0, worst_tol = 0;
    for (int i = 0; i < NN; ++i) {
        const double R = (4 * J1[i] - J2[i]) / 3, d1 = J2[i] - J1[i], d2 = J4[i] - J2[i];
        const double tol = 3 * fabs(d2 - 4 * d1) / 45 + 3e-6;
        if (fabs(Js[i] - R) > tol)
            print_message("entry (%d, %d): sensitivities %.9g, extrapolated %.9g, tolerance %.3g\n", i % N, i / N,
                          Js[i], R, tol);
        assert_true(fabs(Js[i] - R) <= tol);
        worst = fmax(worst, fabs(Js[i] - R));
        worst_tol = fmax(worst_tol, tol);
    }
    const double off_h = max_diff(Js, J1, NN);
    print_message("sensitivities vs extrapolated differences: %.3g (tolerance up to %.3g); vs J(1e-4): %.3g\n",
                  worst, worst_tol, off_h);
    assert_true(worst < 0.1 * off_h);
}

/* The Jacobian of P^2 is the product of P's along the orbit, in order:
 * dP^2/ds (s) = dP/ds (P(s)) dP/ds (s), at a point off the fixed point
 * (where the factors differ and their order matters: the product the
 * other way round is 0.1 off).  The second factor here starts from the
 * plain map's P(s), the two-step Jacobian from the sensitivity run's, which
 * took other steps: the points differ by ~1e-10 (the map's noise) and the
 * Jacobians by that times P's second derivative (<= 1e3 here), 1e-7
 * (measured 2e-9). */
static void two_step_jacobian_is_the_product(void **state)
{
    (void)state;
    const wb_desc d = table1_at(0);
    double s[N], Ps[N], A[NN], B[NN], J2[NN], AB[NN];
    memcpy(s, table1_fixed_point(1)->s, sizeof s);
    s[5] += 0.02; /* leg 1's rate, rad/s */
    assert_int_equal(wb_fp_map(&d, &wb_engine_reference, 1, s, Ps, NULL, NULL), 0);
    assert_int_equal(wb_fp_sens_jacobian(&d, &wb_engine_reference, 1, s, A), 0);
    assert_int_equal(wb_fp_sens_jacobian(&d, &wb_engine_reference, 1, Ps, B), 0);
    assert_int_equal(wb_fp_sens_jacobian(&d, &wb_engine_reference, 2, s, J2), 0);
    for (int c = 0; c < N; ++c)
        for (int r = 0; r < N; ++r) {
            double acc = 0;
            for (int m = 0; m < N; ++m) acc += B[m * N + r] * A[c * N + m];
            AB[c * N + r] = acc;
        }
    double BA[NN];
    for (int c = 0; c < N; ++c)
        for (int r = 0; r < N; ++r) {
            double acc = 0;
            for (int m = 0; m < N; ++m) acc += A[m * N + r] * B[c * N + m];
            BA[c * N + r] = acc;
        }
    print_message("|dP2 - dP(P) dP| = %.3g; the other order: %.3g\n", max_diff(J2, AB, NN), max_diff(J2, BA, NN));
    assert_true(max_diff(J2, AB, NN) < 1e-7);
    assert_true(max_diff(J2, BA, NN) > 1e-2);
}

/* (b) Table I's multipliers are those of the equations to 1e-9: solved at
 * rtol 1e-11 and at 1e-12 they agree to 1e-9, each one (measured 3e-11 on
 * the dominant pair; at the state's own sensitivity tolerances they were
 * 3e-9 apart, by central differences 5e-5).  And they are the 0.4065 +-
 * 0.2734i central differences gave (docs/studies.md), to those 4 digits.
 * The uncertainty each solve reports (its multipliers against the
 * sensitivities' at ten times its rtol) covers the other tolerance's, and
 * says 1e-9 or better at the default rtol. */
static void multipliers_reproducible_across_rtol(void **state)
{
    (void)state;
    const wb_fixedpoint *a = table1_fixed_point(0), *b = table1_fixed_point(1);
    for (int i = 0; i < N; ++i) {
        print_message("multiplier %d: %.12f %+.12fi (rtol 1e-11), %.12f %+.12fi (1e-12)\n", i, a->mult_re[i],
                      a->mult_im[i], b->mult_re[i], b->mult_im[i]);
        assert_near(a->mult_re[i], b->mult_re[i], 1e-9);
        assert_near(a->mult_im[i], b->mult_im[i], 1e-9);
    }
    assert_int_equal(a->method, WB_FP_SENS);
    assert_int_equal(b->method, WB_FP_SENS);
    assert_true(fabs(a->max_mult - b->max_mult) <= a->max_mult_u);
    assert_true(b->max_mult_u > 0 && b->max_mult_u < 1e-9);
    assert_near(b->mult_re[0], 0.4065, 5e-5);
    assert_near(fabs(b->mult_im[0]), 0.2734, 5e-5);
    assert_true(a->residual < 100 * 1e-11 && b->residual < 100 * 1e-12); /* fixedpoint.c's NEWTON_TOL_SENS */
}

/* (c) The section is a delay after the strike: a start moved along the
 * flow by dt strikes dt earlier and ends in the same state, so P's
 * Jacobian maps the vector field at s (x0's rate dropped) to 0 -- the
 * section's zero multiplier, with its eigenvector known.  |J F| / |F| is
 * then the Jacobian's error along F: the sensitivities' tolerance, 1e-12
 * times the map's magnification (<= 12, the largest entry), and F's
 * length; 1e-8 leaves a margin of 100 (central differences of 1e-6 give
 * 1e-4 there).  Without the strike-time correction J F is the vector
 * field at the end: O(1). */
static void flow_direction_is_the_zero_multiplier(void **state)
{
    (void)state;
    const wb_desc d = table1_at(0);
    const wb_fixedpoint *fp = table1_fixed_point(1);
    double J[NN], y[8], f[8];
    assert_int_equal(wb_fp_sens_jacobian(&d, &wb_engine_reference, 1, fp->s, J), 0);
    const wb_initial in = wb_fp_initial_of(fp->s);
    const double y0[8] = {in.x0, in.y0, in.theta1, in.theta2, in.vx0, in.vy0, in.omega1, in.omega2};
    memcpy(y, y0, sizeof y);
    wb_roles roles; /* the run's own start: docs/model.md §6 rule 1 */
    wb_roles_init(&roles, &d, y);
    assert_int_equal(wb_reference_rhs(&d, &roles, y, f), 0);
    double JF[N] = {0}, norm = 0, worst = 0;
    for (int r = 0; r < N; ++r) {
        for (int c = 0; c < N; ++c) JF[r] += J[c * N + r] * f[1 + c];
        norm = fmax(norm, fabs(f[1 + r]));
        worst = fmax(worst, fabs(JF[r]));
    }
    print_message("|J F| / |F| = %.3g\n", worst / norm);
    assert_true(norm > 0.1);
    assert_true(worst / norm < 1e-8);
}

/* (c) Liouville: with the contact off the walker is a conservative
 * Lagrangian system, whose flow keeps the volume of (q, p), p = M(q) qd;
 * in (q, qd) the flow's Jacobian S then has det S(t) = det M(q(0)) /
 * det M(q(t)).  The sensitivities of all 8 coordinates (S0 = I) over 0.4 s
 * of a falling walker (its legs swinging: M changes by some per cent) must
 * give that determinant to their tolerance: each column of S is good to
 * ~1e-11 relative at rtol 1e-10, the determinant of an 8 x 8 of entries <=
 * 10 to 1e-8. */
static void liouville_without_contact(void **state)
{
    (void)state;
    wb_desc d = load_scenario("table1.ini", NULL, 0);
    d.contact.enabled = 0;
    d.run.quiet = 10.0; /* no heel strike comes: not a fall here */
    static const char *const params[] = {"rtol", "1e-10", "atol", "1e-12"};
    wb_engine eng = create_engine(&d, &wb_engine_reference, 0, params, 2);
    double S[64] = {0}, f[8];
    for (int i = 0; i < 8; ++i) S[8 * i + i] = 1.0;
    wb_error err = {{0}};
    assert_int_equal(wb_engine_sens_start(&eng, 8, S, &err), WB_OK);
    wb_run_opts ro = wb_run_opts_default();
    ro.time = 0.4;
    ro.steps = 0;
    ro.past_falls = 1;
    wb_result r;
    wb_run_engine(&eng, &d, &ro, &r);
    assert_false(r.diverged);
    assert_near(r.sim_time, 0.4, 1e-12);
    assert_int_equal(wb_engine_sens(&eng, S, f, &err), WB_OK);
    const double q0[4] = {d.init.x0, d.init.y0, d.init.theta1, d.init.theta2};
    double M0[4][4], M1[4][4];
    const wb_pose p0 = wb_walker_pose(&d, q0), p1 = wb_walker_pose(&d, r.final_q);
    wb_walker_mass_matrix(&d, &p0, M0);
    wb_walker_mass_matrix(&d, &p1, M1);
    lapack_int piv[8];
    double A[64], m0[16], m1[16];
    memcpy(A, S, sizeof A);
    for (int i = 0; i < 16; ++i) m0[i] = M0[i / 4][i % 4], m1[i] = M1[i / 4][i % 4];
    assert_int_equal(LAPACKE_dgetrf(LAPACK_COL_MAJOR, 8, 8, A, 8, piv), 0);
    double detS = 1, det0 = 1, det1 = 1;
    for (int i = 0; i < 8; ++i) detS *= (piv[i] != i + 1 ? -1 : 1) * A[9 * i];
    lapack_int p4[4];
    assert_int_equal(LAPACKE_dgetrf(LAPACK_COL_MAJOR, 4, 4, m0, 4, p4), 0);
    for (int i = 0; i < 4; ++i) det0 *= (p4[i] != i + 1 ? -1 : 1) * m0[5 * i];
    assert_int_equal(LAPACKE_dgetrf(LAPACK_COL_MAJOR, 4, 4, m1, 4, p4), 0);
    for (int i = 0; i < 4; ++i) det1 *= (p4[i] != i + 1 ? -1 : 1) * m1[5 * i];
    print_message("det S = %.12f, det M0 / det M1 = %.12f\n", detS, det0 / det1);
    assert_true(fabs(det0 / det1 - 1.0) > 1e-3); /* the volume in (q, qd) did change */
    assert_near(detS, det0 / det1, 1e-8);
    wb_result_free(&r);
    wb_engine_destroy(&eng);
}

/* The hooks' contract: sensitivities read before any are asked for, or
 * asked for in a number out of 1..8, are bad input; a new state drops them
 * (they were of the old one); before the first advance they are S0. */
static void sens_hooks_contract(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_engine eng = create_engine(&d, &wb_engine_reference, 0, NULL, 0);
    assert_true(wb_engine_has_sens(&wb_engine_reference));
    double S[64] = {0}, f[8], out[64];
    wb_error err = {{0}};
    assert_int_equal(wb_engine_sens(&eng, out, f, &err), WB_ERR_INPUT);
    assert_int_equal(wb_engine_sens_start(&eng, 0, S, &err), WB_ERR_INPUT);
    assert_int_equal(wb_engine_sens_start(&eng, 9, S, &err), WB_ERR_INPUT);
    for (int j = 0; j < 3; ++j) S[8 * j + 2 * j + 1] = 1.0 + j;
    assert_int_equal(wb_engine_sens_start(&eng, 3, S, &err), WB_OK);
    assert_int_equal(wb_engine_sens(&eng, out, f, &err), WB_OK);
    assert_memory_equal(out, S, 24 * sizeof *S);
    const double q[4] = {d.init.x0, d.init.y0, d.init.theta1, d.init.theta2};
    const double qd[4] = {d.init.vx0, d.init.vy0, d.init.omega1, d.init.omega2};
    assert_int_equal(wb_engine_set_state(&eng, q, qd, &err), WB_OK);
    assert_int_equal(wb_engine_sens(&eng, out, f, &err), WB_ERR_INPUT);
    wb_engine_destroy(&eng);
}

/* The method is the engine's: an engine without sensitivities asked for
 * them is bad input, and by default gets its own (central differences for
 * a reference-mode table, as before). */
static void sensitivities_only_where_the_engine_has_them(void **state)
{
    (void)state;
    wb_engine_ops plain = wb_engine_reference;
    plain.name = "reference-without-sensitivities";
    plain.sens_start = NULL;
    plain.sens = NULL;
    assert_false(wb_engine_has_sens(&plain));
    const wb_desc d = table1_at(0);
    wb_fixedpoint fp;
    wb_error err = {{0}};
    assert_int_equal(wb_fp_solve_with(&d, &plain, 1, table1_fixed_point(1)->s, WB_FP_SENS, &fp, &err),
                     WB_ERR_INPUT);
    assert_non_null(strstr(err.msg, "reference-without-sensitivities"));
    double J[NN];
    assert_int_equal(wb_fp_sens_jacobian(&d, &plain, 1, table1_fixed_point(1)->s, J), -1);
    assert_int_equal(wb_fp_solve_with(&d, &plain, 1, table1_fixed_point(1)->s, WB_FP_AUTO, &fp, &err), WB_OK);
    assert_int_equal(fp.method, WB_FP_CENTRAL);
    assert_true(fp.converged);
}

/* Garcia's walker in scaled units strikes on a spring of k = 1e7: there the
 * sensitivities' error test asks for more steps than the run loop's work
 * budget allows (the map's own run stays within it).  Asked for, the
 * sensitivities are then an error of the solve that says so; by default
 * the solve falls back to central differences and finds the gait. */
static void sensitivities_fall_back_where_they_cannot_be_integrated(void **state)
{
    (void)state;
    static const char *const sets[] = {"model.gamma=0.013"};
    const wb_desc d = load_scenario("garcia.ini", sets, 1);
    wb_fixedpoint fp;
    wb_error err = {{0}};
    assert_int_equal(wb_fp_solve_with(&d, &wb_engine_reference, 1, NULL, WB_FP_SENS, &fp, &err), WB_ERR_UNSUPPORTED);
    assert_non_null(strstr(err.msg, "work budget"));
    memset(&err, 0, sizeof err);
    assert_int_equal(wb_fp_solve(&d, &wb_engine_reference, 1, NULL, &fp, &err), WB_OK);
    assert_true(fp.converged);
    assert_int_equal(fp.method, WB_FP_CENTRAL);
    assert_true(fp.stable);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(sens_hooks_contract),
        cmocka_unit_test(sens_jacobian_is_the_maps_derivative),
        cmocka_unit_test(two_step_jacobian_is_the_product),
        cmocka_unit_test(multipliers_reproducible_across_rtol),
        cmocka_unit_test(flow_direction_is_the_zero_multiplier),
        cmocka_unit_test(liouville_without_contact),
        cmocka_unit_test(sensitivities_only_where_the_engine_has_them),
        cmocka_unit_test(sensitivities_fall_back_where_they_cannot_be_integrated),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
