/* walkbench — calibration of a fixed native contact: the search space
 * (calibrate.h): which parameters of a mode are fitted, within which
 * bounds, and in which domain. */
#include "calibrate.h"
#include "walkbench/fields.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "engines.h"

static int fitted_count(const wb_engine_ops *e)
{
    int n = 0;
    for (int i = 0; i < e->nparams; ++i) n += (e->params[i].flags & WB_PARAM_FIT) != 0;
    return n;
}

int wb_calib_check_engine(const wb_engine_ops *e, wb_error *err)
{
    if (e->mode == WB_MODE_NATIVE_FIXED && fitted_count(e) > 0) return WB_OK;
    char list[512] = "";
    for (int i = 0; wb_engine_at(i); ++i) {
        const wb_engine_ops *o = wb_engine_at(i);
        if (o->mode != WB_MODE_NATIVE_FIXED || fitted_count(o) == 0) continue;
        const size_t n = strlen(list);
        snprintf(list + n, sizeof list - n, "%s%s", n ? ", " : "", o->name);
    }
    if (e->mode != WB_MODE_NATIVE_FIXED)
        return wb_fail(err, WB_ERR_INPUT,
                       "engine %s is a %s mode: calibrate fits the fixed contact settings of a native-fixed mode "
                       "(built in: %s)", e->name, wb_engine_mode_name(e->mode), list[0] ? list : "none");
    return wb_fail(err, WB_ERR_INPUT, "engine %s has no parameter marked for calibration (WB_PARAM_FIT) "
                                      "(calibrated modes built in: %s)", e->name, list[0] ? list : "none");
}

/* Checks one parameter's search bounds; origin begins the message. */
static int check_bounds(const wb_engine_ops *e, const wb_param_def *p, double lo, double hi, int log_domain,
                        const char *origin, wb_error *err)
{
    if (!(lo < hi) || !isfinite(lo) || !isfinite(hi))
        return wb_fail(err, WB_ERR_INPUT, "%s: %s.%s: bounds %g:%g: expected LO < HI, both finite", origin,
                       e->name, p->name, lo, hi);
    if (lo < p->lo || hi > p->hi)
        return wb_fail(err, WB_ERR_INPUT, "%s: %s.%s: bounds %g:%g outside the parameter's range %g..%g %s",
                       origin, e->name, p->name, lo, hi, p->lo, p->hi, p->unit);
    if (log_domain && !(lo > 0))
        return wb_fail(err, WB_ERR_INPUT, "%s: %s.%s: bounds %g:%g: a log-domain search needs LO > 0", origin,
                       e->name, p->name, lo, hi);
    return WB_OK;
}

int wb_calib_space_init(wb_calib_space *s, const wb_engine_ops *e, const char *const *bounds, int nbounds,
                        wb_error *err)
{
    memset(s, 0, sizeof *s);
    if (wb_calib_check_engine(e, err) != WB_OK) return WB_ERR_INPUT;
    s->engine = e;
    for (int i = 0; i < e->nparams; ++i) {
        const wb_param_def *p = &e->params[i];
        if (!(p->flags & WB_PARAM_FIT)) continue;
        if (s->n == WB_CALIB_MAX_PARAMS)
            return wb_fail(err, WB_ERR_INPUT, "%s: more than %d fitted parameters", e->name, WB_CALIB_MAX_PARAMS);
        if (p->type != WB_PARAM_REAL)
            return wb_fail(err, WB_ERR_INPUT, "%s.%s: only real parameters can be fitted", e->name, p->name);
        s->index[s->n] = i;
        s->lo[s->n] = p->fit_lo;
        s->hi[s->n] = p->fit_hi;
        s->log[s->n] = (p->flags & WB_PARAM_LOG) != 0;
        if (check_bounds(e, p, p->fit_lo, p->fit_hi, s->log[s->n], "the parameter table", err) != WB_OK)
            return WB_ERR_INPUT;
        s->n++;
    }
    for (int b = 0; b < nbounds; ++b)
        if (wb_calib_space_bound(s, bounds[b], err) != WB_OK) return WB_ERR_INPUT;
    return WB_OK;
}

int wb_calib_space_bound(wb_calib_space *s, const char *bound, wb_error *err)
{
    const wb_engine_ops *e = s->engine;
    const char *t = bound, *eq = strchr(t, '=');
    char key[48];
    const size_t nk = eq ? (size_t)(eq - t) : 0;
    const char *mid = eq ? strchr(eq + 1, ':') : NULL;
    double lo = NAN, hi = NAN;
    if (!mid || nk == 0 || nk >= sizeof key || wb_number_parse_n(eq + 1, (size_t)(mid - eq - 1), &lo) ||
        wb_number_parse(mid + 1, &hi))
        return wb_fail(err, WB_ERR_INPUT, "%s: expected KEY=LO:HI (decimal numbers)", t);
    memcpy(key, t, nk);
    key[nk] = '\0';
    int k = -1;
    for (int i = 0; i < s->n; ++i)
        if (!strcmp(e->params[s->index[i]].name, key)) k = i;
    /* another real parameter of the mode joins the fit, searched in the
     * log domain when its bounds are positive */
    const int other = k < 0 ? wb_param_index(e, key) : -1;
    if (other >= 0 && e->params[other].type == WB_PARAM_REAL && strcmp(key, "dt") != 0) {
        if (s->n == WB_CALIB_MAX_PARAMS)
            return wb_fail(err, WB_ERR_INPUT, "%s: more than %d fitted parameters", t, WB_CALIB_MAX_PARAMS);
        k = s->n++;
        s->index[k] = other;
        s->log[k] = lo > 0;
    }
    if (k < 0) {
        char list[256] = "";
        for (int i = 0; i < s->n; ++i) {
            const size_t n = strlen(list);
            snprintf(list + n, sizeof list - n, "%s%s", i ? ", " : "", e->params[s->index[i]].name);
        }
        return wb_fail(err, WB_ERR_INPUT, "%s: %s has no real parameter %s to fit besides dt (it fits: %s)", t,
                       e->name, key, list);
    }
    char origin[96];
    snprintf(origin, sizeof origin, "%.80s", t);
    if (check_bounds(e, &e->params[s->index[k]], lo, hi, s->log[k], origin, err) != WB_OK) return WB_ERR_INPUT;
    s->lo[k] = lo;
    s->hi[k] = hi;
    return WB_OK;
}

double wb_calib_space_coord(const wb_calib_space *s, int k, double value)
{
    return s->log[k] ? log10(value) : value;
}

double wb_calib_space_value(const wb_calib_space *s, int k, double coord)
{
    return s->log[k] ? pow(10.0, coord) : coord;
}
