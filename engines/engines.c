/* walkbench — the engine registry (engines.h). */
#include "engines.h"

#include <string.h>

#include "bullet/bullet_engine.h"
#include "ode/ode_engine.h"
#include "reference/reference.h"

static const wb_engine_ops *const ENGINES[] = {
    &wb_engine_reference,
    &wb_engine_ode_forced,
    &wb_engine_ode_native,
    &wb_engine_ode_native_fixed,
    &wb_engine_ode_implicit,
    &wb_engine_bullet_forced,
    &wb_engine_bullet_native,
    &wb_engine_bullet_mb_forced,
    &wb_engine_bullet_mb_native,
};

const wb_engine_ops *wb_engine_at(int i)
{
    if (i < 0 || (size_t)i >= sizeof ENGINES / sizeof ENGINES[0]) return NULL;
    return ENGINES[i];
}

const wb_engine_ops *wb_engine_find(const char *name)
{
    for (int i = 0; wb_engine_at(i); ++i)
        if (strcmp(wb_engine_at(i)->name, name) == 0) return wb_engine_at(i);
    return NULL;
}
