/* libFuzzer target: the scenario loader must never crash, leak or read out
 * of bounds, whatever the bytes; it either loads a valid description or
 * reports an input error naming the file. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "walkbench/scenario.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    wb_desc d;
    wb_error err = {{0}};
    const int rc = wb_scenario_parse("fuzz.ini", (const char *)data, size, NULL, 0, &d, &err);
    if (rc == WB_OK) {
        /* what loads is valid */
        if (wb_desc_validate(&d, &err, NULL, NULL) != WB_OK) __builtin_trap();
    } else if (strncmp(err.msg, "fuzz.ini", 8) != 0) {
        __builtin_trap(); /* every message names the file */
    }
    return 0;
}
