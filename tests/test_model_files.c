/* Tests of the walker as URDF and SDF (core/src/model_file.c) read by the
 * formats' own parsers (libsdformat 12, urdfdom) and by DART 6.12's loaders
 * (DartLoader, SdfParser), and of the DART modes built from those files
 * (engines/dart: dart-urdf-forced, dart-sdf-forced) against dart-forced.
 * The probe of the C++ libraries is tests/model_files_probe.cpp. */
#include "test_util.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "dart/dart_engine.h"
#include "model_files_probe.h"
#include "walkbench/model_file.h"

static const double PI_2 = 1.5707963267948966;

/* The three walkers every check is made on: Table I; Table I's inertias
 * tilted; and one with nothing symmetric -- a hip mass, a second leg of its
 * own, box feet. */
enum { PLAIN, TILTED, ODD, NWALKERS };

static wb_desc walker(int which, wb_model_opts *o, wb_model_format f)
{
    static const char *const odd[] = {"model.M=0.3", "leg2.m=0.7", "leg2.c=0.15", "leg2.J=0.004",
                                      "foot.shape=box", "foot.length=0.05", "foot.height=0.02",
                                      "foot.width=0.04"};
    wb_desc d = which == ODD ? load_scenario("table1.ini", odd, 8) : load_scenario("table1.ini", NULL, 0);
    o->format = f;
    o->tilted_inertia = which == TILTED;
    return d;
}

static char *write_text(const wb_desc *d, const wb_model_opts *o, const wb_model_contact *c)
{
    wb_error err = {{0}};
    char *t = NULL;
    const int rc = o->format == WB_FORMAT_URDF ? wb_model_urdf(d, o, c, &t, &err) : wb_model_sdf(d, o, c, &t, &err);
    if (rc != WB_OK) print_message("%s\n", err.msg);
    assert_int_equal(rc, WB_OK);
    assert_non_null(t);
    return t;
}

static const wb_probe_link *link_named(const wb_probe_link *l, int n, const char *name)
{
    for (int i = 0; i < n; ++i)
        if (strcmp(l[i].name, name) == 0) return &l[i];
    print_message("no link %s\n", name);
    fail();
    return NULL;
}

/* What the writers cannot say is refused, naming the key: a capsule foot
 * (neither URDF nor SDF 1.6 has a capsule) and a point foot (no sphere);
 * a format the writer is not. */
static void writers_refuse(void **state)
{
    (void)state;
    const char *const capsule[] = {"foot.shape=capsule", "foot.radius=0.05", "foot.length=0.02"};
    const char *const point[] = {"model.r=0"};
    wb_desc dc = load_scenario("table1.ini", capsule, 3), dp = load_scenario("table1.ini", point, 1);
    for (int f = WB_FORMAT_URDF; f <= WB_FORMAT_SDF; ++f) {
        wb_model_opts o = {.format = (wb_model_format)f, .tilted_inertia = 0};
        wb_error err = {{0}};
        char *t = (char *)"untouched";
        int rc = f == WB_FORMAT_URDF ? wb_model_urdf(&dc, &o, NULL, &t, &err) : wb_model_sdf(&dc, &o, NULL, &t, &err);
        assert_int_equal(rc, WB_ERR_INPUT);
        assert_null(t);
        assert_non_null(strstr(err.msg, "[foot] shape = capsule"));
        rc = f == WB_FORMAT_URDF ? wb_model_urdf(&dp, &o, NULL, &t, &err) : wb_model_sdf(&dp, &o, NULL, &t, &err);
        assert_int_equal(rc, WB_ERR_INPUT);
        assert_non_null(strstr(err.msg, "[model] r = 0"));
        o.format = f == WB_FORMAT_URDF ? WB_FORMAT_SDF : WB_FORMAT_URDF;
        rc = f == WB_FORMAT_URDF ? wb_model_urdf(&dc, &o, NULL, &t, &err) : wb_model_sdf(&dc, &o, NULL, &t, &err);
        assert_int_equal(rc, WB_ERR_INPUT);
    }
    /* DART writes no MJCF (MuJoCo's), and says why */
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_engine e = create_engine(&d, &wb_engine_dart_forced, 0, NULL, 0);
    wb_model_opts o = {.format = WB_FORMAT_MJCF, .tilted_inertia = 0};
    char *t = NULL;
    wb_error err = {{0}};
    assert_int_equal(wb_engine_model_file(&e, &o, &t, &err), WB_ERR_UNSUPPORTED);
    assert_non_null(strstr(err.msg, "MJCF"));
    wb_engine_destroy(&e);
}

/* libsdformat 12 reads every SDF written with no error and no warning
 * (warnings and unknown elements made errors, its console captured), and
 * each link's inertial is the description's: leg i's mass m_i, centre c_i
 * below the hip, moment J_i about Z in the link's axes -- libsdformat
 * applies the inertial pose's rotation, so the tilted file's Izz is J too,
 * and its Ixx, Iyy are the written 1.5 J turned (Ixx stays 1.5 J, Iyy
 * becomes the principal Z's 1.5 J); the hip M (or the stated dummy), the
 * carriage the dummy.  And the probe itself sees a warning: an SDF 1.4
 * <physics><gravity> (moved to <world> in 1.5) is one. */
static void sdformat_reads_the_sdf(void **state)
{
    (void)state;
    for (int w = 0; w < NWALKERS; ++w) {
        wb_model_opts o;
        const wb_desc d = walker(w, &o, WB_FORMAT_SDF);
        char *text = write_text(&d, &o, NULL);
        wb_probe_link l[8];
        int n = 0;
        char diag[512];
        const int problems = wb_probe_sdformat(text, diag, sizeof diag, l, 8, &n);
        if (problems) print_message("walker %d: %s\n", w, diag);
        assert_int_equal(problems, 0);
        assert_int_equal(n, 5); /* ground, slider_x, hip, leg1, leg2 */
        for (int i = 0; i < 2; ++i) {
            const wb_probe_link *leg = link_named(l, n, i == 0 ? "leg1" : "leg2");
            const wb_leg *L = &d.leg[i];
            assert_near(leg->mass, L->m, 0.0);
            assert_near(leg->com[0], 0.0, 0.0);
            assert_near(leg->com[1], -L->c, 0.0);
            assert_near(leg->moi[2][2], L->J, 1e-15 * L->J);
            assert_near(leg->moi[0][0], w == TILTED ? 1.5 * L->J : L->J, 1e-15 * L->J);
            assert_near(leg->moi[1][1], w == TILTED ? 1.5 * L->J : L->J, 1e-15 * L->J);
            assert_near(leg->moi[0][1], 0.0, 1e-15 * L->J);
            assert_near(leg->moi[1][2], 0.0, 1e-15 * L->J);
        }
        assert_near(link_named(l, n, "hip")->mass, d.M > 0 ? d.M : WB_MODEL_DUMMY_MASS, 0.0);
        assert_near(link_named(l, n, "slider_x")->mass, WB_MODEL_DUMMY_MASS, 0.0);
        double dummy[2];
        wb_model_sdf_dummy_mass(&d, dummy);
        assert_near(dummy[0], d.M > 0 ? WB_MODEL_DUMMY_MASS : 2 * WB_MODEL_DUMMY_MASS, 0.0);
        assert_near(dummy[1], d.M > 0 ? 0.0 : WB_MODEL_DUMMY_MASS, 0.0);
        free(text);
    }
    const char *sdf14 = "<?xml version=\"1.0\"?><sdf version=\"1.6\"><world name=\"w\">"
                        "<physics name=\"p\" type=\"ode\"><gravity>0 -9.8 0</gravity></physics>"
                        "</world></sdf>";
    wb_probe_link l[1];
    int n;
    char diag[512];
    assert_true(wb_probe_sdformat(sdf14, diag, sizeof diag, l, 1, &n) > 0);
    print_message("libsdformat on <physics><gravity>: %s\n", diag);
}

/* urdfdom reads every URDF written, its joints are URDF's planar (normal Z)
 * and continuous (about Z), and its inertials are the description's with
 * the hip mass merged into leg 1: checked against the merge's own
 * definition -- mass m1 + M, the same moment about the hip (J1 + m1 c1^2 =
 * I + (m1 + M) c^2) and the same first moment (m1 c1 = (m1 + M) c) -- and,
 * tilted, the written moments (1.5 I, I, 1.5 I) in axes turned pi/2 about X.
 * And a broken URDF is refused (the probe can fail). */
static void urdfdom_reads_the_urdf(void **state)
{
    (void)state;
    for (int w = 0; w < NWALKERS; ++w) {
        wb_model_opts o;
        const wb_desc d = walker(w, &o, WB_FORMAT_URDF);
        char *text = write_text(&d, &o, NULL);
        wb_probe_link l[8];
        int n = 0, planar = 0, hinge = 0;
        assert_int_equal(wb_probe_urdfdom(text, l, 8, &n, &planar, &hinge), 0);
        assert_true(planar);
        assert_true(hinge);
        assert_int_equal(n, 2); /* the legs: world and ground have no inertial */
        for (int i = 0; i < 2; ++i) {
            const wb_probe_link *leg = link_named(l, n, i == 0 ? "leg1" : "leg2");
            const wb_leg *L = &d.leg[i];
            const double M = i == 0 ? d.M : 0.0, m = leg->mass, c = -leg->com[1], I = leg->moi[1][1];
            assert_near(m, L->m + M, 0.0);
            assert_near(m * c, L->m * L->c, 1e-15);
            assert_near(I + m * c * c, L->J + L->m * L->c * L->c, 1e-15);
            assert_near(leg->moi[0][0], w == TILTED ? 1.5 * I : I, 0.0);
            assert_near(leg->moi[2][2], w == TILTED ? 1.5 * I : I, 0.0);
            assert_near(leg->rpy[0], w == TILTED ? PI_2 : 0.0, 1e-15);
            if (w != ODD) assert_near(I, L->J, 0.0); /* no hip mass: J itself, exactly */
        }
        free(text);
    }
    wb_probe_link l[1];
    int n, p, h;
    assert_int_equal(wb_probe_urdfdom("<robot name=\"x\"><link name=\"a\"/><joint name=\"j\" type=\"planar\">"
                                      "<parent link=\"a\"/><child link=\"nowhere\"/></joint></robot>",
                                      l, 1, &n, &p, &h),
                     -1);
}

/* text into a fresh file under dir; returns its path (static) */
static const char *to_file(const char *dir, const char *name, const char *text)
{
    static char path[2][512];
    static int k;
    k = !k;
    snprintf(path[k], sizeof path[k], "%s/%s", dir, name);
    FILE *f = fopen(path[k], "w");
    assert_non_null(f);
    assert_int_equal(fputs(text, f) >= 0, 1);
    assert_int_equal(fclose(f), 0);
    return path[k];
}

static char *temp_dir(void)
{
    static char dir[64];
    snprintf(dir, sizeof dir, "/tmp/wb-model-files-XXXXXX");
    assert_non_null(mkdtemp(dir));
    return dir;
}

/* DART's loaders read both files.  DartLoader applies the inertial
 * origin's rotation (DartLoader.cpp: J = R J R^T): leg 1's Izz is J from
 * the tilted URDF too.  SdfParser drops the inertial pose's rotation
 * (SdfParser.cpp, readBodyNode: only T.translation() is used), so from the
 * tilted SDF leg 1's Izz is the written <izz>, 1.5 J: a different walker,
 * which is why dart-sdf-forced has no `inertia` parameter.  And SdfParser reads gravity only from <physics>
 * (SDF 1.4's place), not from SDF 1.5+'s <world><gravity>, which the file
 * has (libsdformat warns on the other): the world it returns has DART's
 * default (0, 0, -9.81), which is why the loaded modes set gravity as the
 * in-code ones do. */
static void dart_loaders_read_the_files(void **state)
{
    (void)state;
    char *dir = temp_dir();
    for (int w = PLAIN; w <= TILTED; ++w) {
        for (int f = WB_FORMAT_URDF; f <= WB_FORMAT_SDF; ++f) {
            wb_model_opts o;
            const wb_desc d = walker(w, &o, (wb_model_format)f);
            char *text = write_text(&d, &o, NULL);
            const char *path = to_file(dir, f == WB_FORMAT_URDF ? "w.urdf" : "w.sdf", text);
            wb_probe_dart p;
            assert_int_equal(wb_probe_dart_load(path, f == WB_FORMAT_URDF, &p), 0);
            assert_near(p.leg1_mass, d.leg[0].m, 0.0);
            const double J = d.leg[0].J;
            const double expect = w == TILTED && f == WB_FORMAT_SDF ? 1.5 * J : J;
            print_message("%s, %s inertia: DART's leg 1 Izz = %.17g (J = %.17g)\n", f == WB_FORMAT_URDF ? "URDF" : "SDF",
                          w == TILTED ? "tilted" : "principal", p.leg1_izz, J);
            assert_near(p.leg1_izz, expect, 1e-16 * J);
            if (f == WB_FORMAT_SDF) {
                assert_near(p.gravity[0], 0.0, 0.0);
                assert_near(p.gravity[1], 0.0, 0.0);
                assert_near(p.gravity[2], -9.81, 0.0);
            }
            unlink(path);
            free(text);
        }
    }
    rmdir(dir);
}

/* DART's SdfParser drops a collision's whole <surface> (SdfParser.cpp,
 * readCollisionShapeNode: a DynamicsAspect at its defaults): two SDFs with
 * ODE's contact kp/kd six orders of magnitude apart -- each read by
 * libsdformat with no warning, so a Gazebo-ODE user gets two different
 * contacts -- give DART feet with the same DynamicsAspect, DART's defaults:
 * friction 1 (not the file's mu 0.4), restitution 0, slip compliances -1
 * (unset).  The library's behaviour (gazebosim/gz-sim#1961: kp/kd are
 * ODE's, DART ignores them). */
static void dart_sdf_parser_drops_the_surface(void **state)
{
    (void)state;
    const char *surface[2] = {
        "<surface><friction><ode><mu>0.4</mu><mu2>0.4</mu2></ode></friction>"
        "<contact><ode><kp>1000</kp><kd>1</kd></ode></contact></surface>",
        "<surface><friction><ode><mu>0.4</mu><mu2>0.4</mu2></ode></friction>"
        "<contact><ode><kp>1e9</kp><kd>1e5</kd></ode></contact></surface>"};
    char *dir = temp_dir();
    wb_probe_dart p[2];
    for (int k = 0; k < 2; ++k) {
        wb_model_opts o;
        const wb_desc d = walker(PLAIN, &o, WB_FORMAT_SDF);
        const wb_model_contact c = {.mode = "test", .sdf_surface = surface[k]};
        char *text = write_text(&d, &o, &c);
        assert_non_null(strstr(text, k ? "<kp>1e9</kp>" : "<kp>1000</kp>"));
        wb_probe_link l[8];
        int n;
        char diag[512];
        const int problems = wb_probe_sdformat(text, diag, sizeof diag, l, 8, &n);
        if (problems) print_message("%s\n", diag);
        assert_int_equal(problems, 0);
        const char *path = to_file(dir, "s.sdf", text);
        assert_int_equal(wb_probe_dart_load(path, 0, &p[k]), 0);
        unlink(path);
        free(text);
    }
    rmdir(dir);
    assert_memory_equal(&p[0], &p[1], sizeof p[0]);
    print_message("DART's foot from either SDF: friction %g/%g, restitution %g, slip compliance %g/%g\n",
                  p[0].friction, p[0].friction2, p[0].restitution, p[0].slip1, p[0].slip2);
    assert_near(p[0].friction, 1.0, 0.0);
    assert_near(p[0].friction2, 1.0, 0.0);
    assert_near(p[0].restitution, 0.0, 0.0);
    assert_near(p[0].slip1, -1.0, 0.0);
}

/* A loaded mode's create writes its file in TMPDIR and removes it after
 * loading; a TMPDIR it cannot write is WB_ERR_IO naming the path. */
static void loaded_modes_clean_up(void **state)
{
    (void)state;
    const char *old = getenv("TMPDIR");
    char saved[512] = "";
    if (old) snprintf(saved, sizeof saved, "%s", old);
    char *dir = temp_dir();
    setenv("TMPDIR", dir, 1);
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    const wb_engine_ops *ops[2] = {&wb_engine_dart_urdf_forced, &wb_engine_dart_sdf_forced};
    for (int k = 0; k < 2; ++k) {
        wb_engine e = create_engine(&d, ops[k], 0, NULL, 0);
        wb_engine_destroy(&e);
        assert_int_equal(rmdir(dir), 0); /* empty */
        wb_params p;
        wb_error err = {{0}};
        assert_int_equal(wb_params_resolve(ops[k], &d, &p, &err), WB_OK);
        assert_int_equal(wb_engine_create(ops[k], &d, &p, &e, &err), WB_ERR_IO);
        print_message("%s\n", err.msg);
        assert_non_null(strstr(err.msg, dir));
        assert_non_null(mkdtemp(strcpy(dir, "/tmp/wb-model-files-XXXXXX")));
        setenv("TMPDIR", dir, 1);
    }
    rmdir(dir);
    if (old)
        setenv("TMPDIR", saved, 1);
    else
        unsetenv("TMPDIR");
}

/* The loaded modes against dart-forced over the bench's 20 s, on Tables I
 * and II.  dart-urdf-forced is dart-forced's skeleton from the file
 * (PlanarJoint + RevoluteJoint, every number read back exactly): its runs
 * are bit for bit dart-forced's.  dart-sdf-forced is another skeleton (two
 * sliders and absolute angles, dummy links of 1e-9 kg): the same walker to
 * rounding (its mass matrix is the conformance suite's), yet its step
 * length and period differ by 1e-4 on Table I and 1.5 % on Table II,
 * because dart-forced at its dt of 1e-4 s is itself that sensitive to
 * rounding: moving the walker by 1e-15 m along the ramp (x0, a symmetry:
 * nothing in the law depends on it) changes its Table I step length and
 * period by as much.  So the SDF build cannot meet the 1e-6: this
 * checks the cause (dart-forced's own shift beyond 1e-6) and prints the
 * SDF's difference, which the conformance suite's "same as in code" holds
 * to three times dart-forced's response to a one-ulp change. */
static void loaded_modes_against_code(void **state)
{
    (void)state;
    const char *shift[] = {"initial.x0=1e-15"};
    for (int tab = 1; tab <= 2; ++tab) {
        const char *scen = tab == 1 ? "table1.ini" : "table2.ini";
        const wb_desc d = load_scenario(scen, NULL, 0), ds = load_scenario(scen, shift, 1);
        wb_result code = run_engine(&d, &wb_engine_dart_forced, 0, 20.0, NULL, NULL);
        wb_result urdf = run_engine(&d, &wb_engine_dart_urdf_forced, 0, 20.0, NULL, NULL);
        wb_result sdf = run_engine(&d, &wb_engine_dart_sdf_forced, 0, 20.0, NULL, NULL);
        wb_result moved = run_engine(&ds, &wb_engine_dart_forced, 0, 20.0, NULL, NULL);
        assert_false(code.fell);
        assert_false(sdf.fell);
        const double L = code.summary.step_length, T = code.summary.step_period;
        print_message("Table %s over 20 s: dart-forced L %.17g T %.17g; URDF dL %.3g dT %.3g; SDF dL %.3g dT %.3g; "
                      "dart-forced moved 1e-15 m: dL %.3g dT %.3g\n",
                      tab == 1 ? "I" : "II", L, T, rel_diff(urdf.summary.step_length, L),
                      rel_diff(urdf.summary.step_period, T), rel_diff(sdf.summary.step_length, L),
                      rel_diff(sdf.summary.step_period, T), rel_diff(moved.summary.step_length, L),
                      rel_diff(moved.summary.step_period, T));
        assert_true(urdf.summary.step_length == L && urdf.summary.step_period == T);
        assert_int_equal(urdf.strikes, code.strikes);
        /* dart-forced's own sensitivity: beyond 1e-6 */
        assert_true(fmax(rel_diff(moved.summary.step_length, L), rel_diff(moved.summary.step_period, T)) > 1e-6);
        wb_result_free(&code);
        wb_result_free(&urdf);
        wb_result_free(&sdf);
        wb_result_free(&moved);
    }
    /* the rigid twins on Table I (dart-rigid falls on Table II): the URDF's
     * bit for bit -- its feet made after the skeleton joins the world, as
     * dart-rigid's (made before, the order of DART's collision objects
     * moved L, T by 2.3e-3, 6.0e-3); the SDF's difference printed (the
     * conformance suite bounds it by dart-rigid's own sensitivity) */
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_result code = run_engine(&d, &wb_engine_dart_rigid, 0, 20.0, NULL, NULL);
    wb_result urdf = run_engine(&d, &wb_engine_dart_urdf_rigid, 0, 20.0, NULL, NULL);
    wb_result sdf = run_engine(&d, &wb_engine_dart_sdf_rigid, 0, 20.0, NULL, NULL);
    assert_false(code.fell);
    assert_false(sdf.fell);
    const double L = code.summary.step_length, T = code.summary.step_period;
    if (urdf.fell || urdf.diverged) print_message("dart-urdf-rigid: %s %s\n", urdf.fall_reason, urdf.diverge_reason);
    print_message("Table I, rigid: URDF dL %.3g dT %.3g; SDF dL %.3g dT %.3g\n", rel_diff(urdf.summary.step_length, L),
                  rel_diff(urdf.summary.step_period, T), rel_diff(sdf.summary.step_length, L),
                  rel_diff(sdf.summary.step_period, T));
    assert_true(urdf.summary.step_length == L && urdf.summary.step_period == T);
    wb_result_free(&code);
    wb_result_free(&urdf);
    wb_result_free(&sdf);
}

/* The mode's contact is in each file: dart-rigid's friction mud in SDF's
 * <surface> and URDF's Gazebo tags; dart-forced's note that the law is
 * applied in code; dart-rigid's step as SDF's max_step_size. */
static void dart_contact_in_the_files(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_engine r = create_engine(&d, &wb_engine_dart_rigid, 0, NULL, 0);
    wb_engine f = create_engine(&d, &wb_engine_dart_forced, 0, NULL, 0);
    wb_error err = {{0}};
    char *t = NULL;
    wb_model_opts o = {.format = WB_FORMAT_SDF, .tilted_inertia = 0};
    assert_int_equal(wb_engine_model_file(&r, &o, &t, &err), WB_OK);
    assert_non_null(strstr(t, "<mu>0.40000000000000002</mu>"));
    assert_non_null(strstr(t, "<restitution_coefficient>0</restitution_coefficient>"));
    assert_non_null(strstr(t, "<max_step_size>0.001</max_step_size>"));
    wb_probe_link l[8];
    int n;
    char diag[512];
    assert_int_equal(wb_probe_sdformat(t, diag, sizeof diag, l, 8, &n), 0);
    free(t);
    o.format = WB_FORMAT_URDF;
    assert_int_equal(wb_engine_model_file(&r, &o, &t, &err), WB_OK);
    assert_non_null(strstr(t, "<gazebo reference=\"leg1\">"));
    assert_non_null(strstr(t, "<mu1>0.40000000000000002</mu1>"));
    int p, h;
    assert_int_equal(wb_probe_urdfdom(t, l, 8, &n, &p, &h), 0);
    free(t);
    assert_int_equal(wb_engine_model_file(&f, &o, &t, &err), WB_OK);
    assert_non_null(strstr(t, "the paper's law is applied in code"));
    assert_null(strstr(t, "<gazebo"));
    free(t);
    wb_engine_destroy(&r);
    wb_engine_destroy(&f);
}

#if WB_TEST_WITH_ODE || WB_TEST_WITH_BULLET
#include "walkbench/adapter.h"

/* A Gazebo-classic mode's SDF (engine e of table ops, on d): libsdformat
 * reads it with no error or warning, and the first number after each of
 * tags[0..n) in the file (the walker's model comes before the ground's) is
 * the mode's parameter keys[k] exactly -- its snippet sn read back (kp and
 * kd are derived at create when not given).  The SDF text, malloc'd. */
static char *sdf_holds_the_modes_numbers(const wb_desc *d, const wb_engine_ops *ops, const wb_engine *e,
                                         const wb_snippet *sn, const char *const *keys, const char *const *tags,
                                         int n)
{
    const wb_model_opts o = {.format = WB_FORMAT_SDF, .tilted_inertia = 0};
    char *t = NULL;
    wb_error err = {{0}};
    assert_int_equal(wb_engine_model_file(e, &o, &t, &err), WB_OK);
    wb_probe_link l[8];
    int nl;
    char diag[512];
    const int problems = wb_probe_sdformat(t, diag, sizeof diag, l, 8, &nl);
    if (problems) print_message("%s\n", diag);
    assert_int_equal(problems, 0);
    wb_params want;
    assert_int_equal(wb_params_resolve(ops, d, &want, &err), WB_OK);
    assert_int_equal(wb_snippet_read(ops, sn, &want, &err), WB_OK);
    for (int k = 0; k < n; ++k) {
        const int at = wb_param_index(ops, keys[k]);
        assert_true(at >= 0);
        double v = NAN;
        assert_int_equal(wb_text_number_after(t, tags[k], &v), 0);
        print_message("%s: %.17g first in the SDF, %.17g the mode's\n", keys[k], v, want.v[at]);
        assert_true(v == want.v[at]);
    }
    return t;
}
#endif

#if WB_TEST_WITH_ODE
#include "ode/ode_engine.h"

/* ode-native-fixed's walker for Gazebo classic (ODE inside): its SDF holds
 * on each foot the very <surface> of its Gazebo snippet (the same code),
 * libsdformat reads it with no warning, and the first <max_step_size>,
 * <kp>, <kd>, <min_depth>, <max_vel> of the file (the walker's model comes
 * before the ground's) are the mode's own numbers, exactly; its URDF's Gazebo tags carry the same
 * kp and kd, and urdfdom reads it. */
static void ode_files_for_gazebo(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    const wb_engine_ops *ops = &wb_engine_ode_native_fixed;
    wb_engine e = create_engine(&d, ops, 0, NULL, 0);
    wb_snippet sn[8];
    const int n = wb_engine_snippets(&e, sn, 8);
    const wb_snippet *kpkd = NULL;
    for (int i = 0; i < n; ++i)
        if (strstr(sn[i].title, "kp/kd")) kpkd = &sn[i];
    assert_non_null(kpkd);
    const char *end = strstr(kpkd->text, "</surface>\n");
    assert_non_null(end);
    char surface[1024];
    snprintf(surface, sizeof surface, "%.*s", (int)(end - kpkd->text + strlen("</surface>")), kpkd->text);
    const char *const keys[] = {"dt", "kp", "kd", "min_depth", "max_vel"};
    const char *const tags[] = {"<max_step_size>", "<kp>", "<kd>", "<min_depth>", "<max_vel>"};
    char *t = sdf_holds_the_modes_numbers(&d, ops, &e, kpkd, keys, tags, 5);
    assert_non_null(strstr(t, surface));
    assert_non_null(strstr(kpkd->text, "<kp>1e15</kp>"));
    assert_non_null(strstr(t, "<kp>1e15</kp>")); /* the ground's, as the snippet's comment says */
    free(t);
    wb_model_opts o = {.format = WB_FORMAT_URDF, .tilted_inertia = 0};
    wb_error err = {{0}};
    assert_int_equal(wb_engine_model_file(&e, &o, &t, &err), WB_OK);
    assert_non_null(strstr(t, "<gazebo reference=\"leg1\">"));
    assert_non_null(strstr(t, "<gazebo reference=\"ground\">"));
    wb_probe_link l[8];
    int nl, p, h;
    assert_int_equal(wb_probe_urdfdom(t, l, 8, &nl, &p, &h), 0);
    free(t);
    o.format = WB_FORMAT_MJCF;
    assert_int_equal(wb_engine_model_file(&e, &o, &t, &err), WB_ERR_UNSUPPORTED);
    wb_engine_destroy(&e);
}
#endif

#if WB_TEST_WITH_BULLET
#include "bullet/bullet_engine.h"

/* bullet-native-fixed's walker for Gazebo classic with Bullet physics:
 * libsdformat reads its SDF with no error or warning (the <bullet>
 * elements of <surface> are SDF's), the physics is Bullet's at the mode's
 * step, and the first <kp> and <kd> of the file (the walker's model comes
 * before the ground's) are the mode's own spring and damper exactly -- its
 * snippet's setContactStiffnessAndDamping read back; no URDF, no MJCF. */
static void bullet_sdf_for_gazebo(void **state)
{
    (void)state;
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    const wb_engine_ops *ops = &wb_engine_bullet_native_fixed;
    wb_engine e = create_engine(&d, ops, 0, NULL, 0);
    wb_snippet sn[4];
    assert_int_equal(wb_engine_snippets(&e, sn, 4), 1);
    const char *const keys[] = {"dt", "kp", "kd"};
    const char *const tags[] = {"<max_step_size>", "<kp>", "<kd>"};
    char *t = sdf_holds_the_modes_numbers(&d, ops, &e, &sn[0], keys, tags, 3);
    assert_non_null(strstr(t, "type=\"bullet\""));
    wb_model_opts o = {.format = WB_FORMAT_SDF, .tilted_inertia = 0};
    wb_error err = {{0}};
    free(t);
    for (int f = 0; f < 2; ++f) {
        o.format = f ? WB_FORMAT_URDF : WB_FORMAT_MJCF;
        assert_int_equal(wb_engine_model_file(&e, &o, &t, &err), WB_ERR_UNSUPPORTED);
    }
    wb_engine_destroy(&e);
}
#endif

int main(int argc, char **argv)
{
    if (argc > 1) cmocka_set_test_filter(argv[1]);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(writers_refuse),
        cmocka_unit_test(sdformat_reads_the_sdf),
        cmocka_unit_test(urdfdom_reads_the_urdf),
        cmocka_unit_test(dart_loaders_read_the_files),
        cmocka_unit_test(dart_sdf_parser_drops_the_surface),
        cmocka_unit_test(loaded_modes_clean_up),
        cmocka_unit_test(dart_contact_in_the_files),
        cmocka_unit_test(loaded_modes_against_code),
#if WB_TEST_WITH_ODE
        cmocka_unit_test(ode_files_for_gazebo),
#endif
#if WB_TEST_WITH_BULLET
        cmocka_unit_test(bullet_sdf_for_gazebo),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
