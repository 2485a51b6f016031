/* walkbench example: robot code on the installed libraries.
 *
 * Loads Table I of the paper (an installed scenario), evaluates the
 * paper's contact law at a penetration, and walks the walker for one
 * second on the reference core.  Built against an installed walkbench
 * either way (P: the install prefix):
 *
 *   cmake -S examples -B ex -DCMAKE_PREFIX_PATH=P && cmake --build ex
 *       (CMakeLists.txt: find_package(walkbench COMPONENTS reference))
 *   PKG_CONFIG_PATH=P/lib/pkgconfig make -f examples/Makefile
 *       (pkg-config walkbench-reference)
 *
 * Usage: walkbench_example [SCENARIO]  (default: the installed table1.ini)
 */
#include <stdio.h>

#include <walkbench/law.h>
#include <walkbench/reference.h>
#include <walkbench/run.h>
#include <walkbench/scenario.h>

#ifndef WALKBENCH_SCENARIO_DIR
#define WALKBENCH_SCENARIO_DIR "."
#endif

int main(int argc, char **argv)
{
    const char *path = argc > 1 ? argv[1] : WALKBENCH_SCENARIO_DIR "/table1.ini";
    wb_desc d;
    wb_error err = {{0}};
    if (wb_scenario_load(path, NULL, 0, &d, &err) != WB_OK) {
        fprintf(stderr, "%s\n", err.msg);
        return 2;
    }

    /* the law: the normal force 0.1 mm deep, going deeper at 1 cm/s, and
     * the friction coefficient at a slip of 1 mm/s */
    const double delta = 1e-4, rate = 0.01, slip = 1e-3;
    printf("law: N(%g m, %g m/s) = %.6f N, mu(%g m/s) = %.6f\n", delta, rate,
           wb_law_normal(&d.contact, delta, rate, NULL, NULL), slip, wb_law_friction_coef(&d.contact, slip, NULL));

    /* the reference core, one simulated second */
    wb_run_opts ro = wb_run_opts_default();
    ro.time = 1.0;
    wb_result r;
    if (wb_run(&d, &wb_engine_reference, &ro, &r, &err) != WB_OK) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    printf("reference: %.3f s simulated, %d heel strikes, %s; last step %.6f m\n", r.sim_time, r.strikes,
           r.fell ? r.fall_reason : "walking", r.summary.step_length);
    const int fell = r.fell;
    wb_result_free(&r);
    return fell ? 1 : 0;
}
