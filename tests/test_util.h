/* walkbench tests — shared helpers (cmocka). */
#ifndef WALKBENCH_TEST_UTIL_H
#define WALKBENCH_TEST_UTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
/* cmocka after the headers it needs */
#include <cmocka.h>

#include "walkbench/desc.h"
#include "walkbench/scenario.h"

/* |a - b| <= tol, with both values in the failure message. */
#define assert_near(a, b, tol)                                                    \
    do {                                                                          \
        const double a_ = (a), b_ = (b), t_ = (tol);                               \
        if (!(fabs(a_ - b_) <= t_)) {                                              \
            print_error("%s = %.17g, %s = %.17g, |diff| = %.3g > %.3g\n", #a, a_,  \
                        #b, b_, fabs(a_ - b_), t_);                                \
            fail();                                                                \
        }                                                                         \
    } while (0)

/* Loads scenarios/NAME (the directory is compiled in) with overrides. */
static inline wb_desc load_scenario(const char *name, const char *const *sets, int n)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", WB_SCENARIO_DIR, name);
    wb_desc d;
    wb_error err = {{0}};
    if (wb_scenario_load(path, sets, n, &d, &err) != WB_OK) {
        print_error("%s\n", err.msg);
        fail();
    }
    return d;
}

#endif
