/* walkbench — the engine registry (engines.h): the modes compiled in, as
 * listed by the generated registry.inc (engines/CMakeLists.txt). */
#include "engines.h"

#include <string.h>

#include "registry.inc"

static const wb_engine_ops *const ENGINES[] = {WB_ENGINE_REGISTRY};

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
