/* walkbench — the engine object: a mode's table bound to its content, and
 * every hook behind one wrapper with its default (engine.h). */
#include "walkbench/engine.h"

#include <string.h>

int wb_engine_create(const wb_engine_ops *ops, const wb_desc *d, const wb_params *p, wb_engine *e,
                     wb_error *err)
{
    memset(e, 0, sizeof *e);
    wb_params resolved;
    if (!p) {
        const int rc = wb_params_resolve(ops, d, &resolved, err);
        if (rc != WB_OK) return rc;
        p = &resolved;
    }
    void *content = NULL;
    const int rc = ops->create(ops, d, p, &content, err);
    if (rc != WB_OK) return rc;
    e->ops = ops;
    e->content = content;
    e->params = *p;
    return WB_OK;
}

void wb_engine_destroy(wb_engine *e)
{
    if (e->ops && e->content) e->ops->destroy(e->content);
    memset(e, 0, sizeof *e);
}

int wb_engine_advance(wb_engine *e, const wb_roles *roles, double t_stop, wb_located *ev, wb_error *err)
{
    ev->n = 0;
    const int rc = e->ops->advance(e->content, roles, t_stop, ev, err);
    if (rc == WB_OK) e->advances++;
    return rc;
}

int wb_engine_state(const wb_engine *e, double *t, double q[4], double qd[4], wb_error *err)
{
    return e->ops->state(e->content, t, q, qd, err);
}

int wb_engine_forces(const wb_engine *e, const wb_roles *roles, wb_foot_force out[2], wb_error *err)
{
    memset(out, 0, 2 * sizeof out[0]);
    const wb_engine_ops *o = e->ops;
    const int rc = e->advances == 0 && o->forces_at_start ? o->forces_at_start(e->content, roles, out, err)
                                                          : o->forces(e->content, roles, out, err);
    for (int i = 0; i < 2; ++i)
        if (!wb_roles_loaded(roles, i)) {
            out[i].N = out[i].f = 0.0;
            out[i].contacts = 0;
        }
    return rc;
}

int wb_stats_copy(const wb_stat *all, int n, wb_stat *out, int max)
{
    int k = 0;
    for (; k < n && k < max; ++k) out[k] = all[k];
    return k;
}

int wb_engine_stats(const wb_engine *e, wb_stat *out, int max)
{
    return e->ops->stats ? e->ops->stats(e->content, out, max) : 0;
}

double wb_engine_planarity(const wb_engine *e)
{
    return e->ops->planarity ? e->ops->planarity(e->content) : 0.0;
}

int wb_engine_native_constants(const wb_engine *e, wb_native_const *out, int max)
{
    return e->ops->native_constants ? e->ops->native_constants(e->content, out, max) : 0;
}

static int unsupported(const wb_engine_ops *o, const char *what, wb_error *err)
{
    return wb_fail(err, WB_ERR_UNSUPPORTED, "%s: %s is not available in this engine", o->name, what);
}

int wb_engine_mass_matrix(const wb_engine *e, double M[4][4], wb_error *err)
{
    if (!e->ops->mass_matrix) return unsupported(e->ops, "the mass matrix", err);
    return e->ops->mass_matrix(e->content, M, err);
}

int wb_engine_set_state(wb_engine *e, const double q[4], const double qd[4], wb_error *err)
{
    if (!e->ops->set_state) return unsupported(e->ops, "setting the state", err);
    const int rc = e->ops->set_state(e->content, q, qd, err);
    if (rc == WB_OK) e->advances = 0; /* as if created there: forces_at_start again */
    return rc;
}

int wb_engine_snippets(const wb_engine *e, wb_snippet *out, int max)
{
    return e->ops->snippets ? e->ops->snippets(e->content, out, max) : 0;
}

int wb_snippet_read(const wb_engine_ops *ops, const wb_snippet *sn, wb_params *p, wb_error *err)
{
    if (!ops->snippet_read) return unsupported(ops, "reading a snippet", err);
    return ops->snippet_read(ops, sn, p, err);
}

int wb_engine_fault(wb_engine *e, wb_engine_call call, wb_error *err)
{
    if (!e->ops->fault) return unsupported(e->ops, "a library fault", err);
    return e->ops->fault(e->content, call, err);
}

int wb_engine_model_file(const wb_engine *e, const wb_model_opts *o, char **text, wb_error *err)
{
    *text = NULL;
    if (!e->ops->model_file) return unsupported(e->ops, "a model file", err);
    return e->ops->model_file(e->content, o, text, err);
}

int wb_engine_has_sens(const wb_engine_ops *ops)
{
    return ops->sens_start && ops->sens;
}

int wb_engine_sens_start(wb_engine *e, int k, const double *S0, wb_error *err)
{
    if (!wb_engine_has_sens(e->ops)) return unsupported(e->ops, "forward sensitivities", err);
    return e->ops->sens_start(e->content, k, S0, err);
}

int wb_engine_sens(wb_engine *e, double *S, double ydot[8], wb_error *err)
{
    if (!wb_engine_has_sens(e->ops)) return unsupported(e->ops, "forward sensitivities", err);
    return e->ops->sens(e->content, S, ydot, err);
}

static const char *const format_names[WB_NFORMATS] = {"mjcf", "urdf", "sdf"};

const char *wb_model_format_name(wb_model_format f)
{
    return (unsigned)f < WB_NFORMATS ? format_names[f] : "?";
}

int wb_model_format_find(const char *name)
{
    for (int f = 0; f < WB_NFORMATS; ++f)
        if (strcmp(name, format_names[f]) == 0) return f;
    return -1;
}
