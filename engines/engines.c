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

int wb_settings_check(const wb_desc *d, wb_error *err)
{
    for (int i = 0; i < d->nsettings; ++i) {
        const wb_setting *s = &d->settings[i];
        const wb_engine_ops *e = wb_engine_find(s->engine);
        if (!e)
            return wb_fail(err, WB_ERR_INPUT, "%s: %s.%s: unknown engine %s; 'walkbench engines' lists them", s->where,
                           s->engine, s->key, s->engine);
        wb_params p;
        if (wb_params_resolve(e, d, &p, err) != WB_OK) return WB_ERR_INPUT;
    }
    return WB_OK;
}
