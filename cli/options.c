/* walkbench — the command line's one option grammar (options.h). */
#include "options.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "walkbench/fields.h"

/* What an option's value is, and where it goes (opt_def.at, .count):
 *   K_FLAG   no value; int 1
 *   K_TEXT   const char *
 *   K_REPEAT repeatable; const char *[CLI_MAX_LIST], its count an int
 *   K_LIST   a comma-separated list, split; as K_REPEAT
 *   K_PAIRS  a comma-separated list of KEY=V, checked as a list and kept
 *            whole for the command to read; const char *
 *   K_REAL   a number in [lo, hi]; double
 *   K_REALS  a number, or (cli_command.list_dt) a comma-separated list and
 *            repeatable; double[CLI_MAX_LIST], its count an int
 *   K_WHOLE  a whole number in [lo, hi]; long */
typedef enum { K_FLAG, K_TEXT, K_REPEAT, K_LIST, K_PAIRS, K_REAL, K_REALS, K_WHOLE } kind;

/* Which two values of a list (or of a repeated option) are the same, and
 * refused: D_ITEM equal text, D_KEY equal text before '=' (the key of a
 * KEY=V); a K_REALS list: equal numbers. */
typedef enum { D_NONE, D_ITEM, D_KEY } dup_rule;

typedef struct opt_def {
    unsigned long long bit;
    const char *name, *arg;
    kind k;
    double lo, hi;     /* K_REAL, K_REALS, K_WHOLE */
    size_t at;         /* where its value goes in cli_args */
    const char *help;  /* its lines ('\n') are aligned by cli_usage */
    size_t count;      /* lists: where their count goes */
    dup_rule dup;      /* lists */
    const char *alone; /* a value that must be the option's only one ("none") */
} opt_def;

#define AT(field) offsetof(cli_args, field)

/* Every option of every subcommand: one range, one message each.  An
 * option is this row, its bit (options.h) and its field of cli_args; a
 * row names the list fields (count, dup, alone) only when it is a list,
 * the others being zero. */
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
static const opt_def OPTS[O_NOPT] = {
    {O_ENGINE, "engine", "NAME", K_TEXT, 0, 0, AT(engine), "the engine and mode (default: reference); 'walkbench engines'"},
    {O_ENGINES, "engines", "LIST", K_LIST, 0, 0, AT(engines),
     "comma-separated engines (default: all; the reference always runs, as the yardstick)",
     .count = AT(nengines), .dup = D_ITEM},
    {O_SET, "set", "S.K=V", K_REPEAT, 0, 0, AT(sets),
     "override one scenario key, e.g. model.gamma=0.015 (repeatable; validated as the file is)",
     .count = AT(nsets), .dup = D_KEY},
    {O_PARAM, "param", "E.K=V", K_REPEAT, 0, 0, AT(params),
     "set parameter K of engine E, e.g. ode-forced.stepper=quick (repeatable); the same as\n"
     "a scenario's [engine.E] K = V; 'walkbench engines' lists them",
     .count = AT(nparams), .dup = D_KEY},
    {O_DT, "dt", "H", K_REALS, 1e-7, 0.05, AT(dt), "fixed time step [s] of a fixed-step engine (default: its documented one)",
     .count = AT(ndt)},
    {O_TIME, "time", "T", K_REAL, 1e-6, 1e7, AT(time), "simulated time [s] (default: the scenario's [run] time)"},
    {O_STEPS, "steps", "N", K_WHOLE, 1, 1e9, AT(steps), "heel strikes to run"},
    {O_JOBS, "jobs", "J", K_WHOLE, 1, 256, AT(jobs), "worker processes (default: the number of cores)"},
    {O_OUT, "out", "DIR", K_TEXT, 0, 0, AT(out), "output directory (created if missing; files written atomically)"},
    {O_JSON, "json", NULL, K_FLAG, 0, 0, AT(json), "print the result as JSON on stdout"},
    {O_VARY, "vary", "S.K=A:B:H", K_REPEAT, 0, 0, AT(vary), "vary a scenario key from A to B (inclusive) in steps of H",
     .count = AT(nvary), .dup = D_KEY},
    {O_DISCARD, "discard", "M", K_WHOLE, 0, 1e9, AT(discard), "heel strikes discarded as transient"},
    {O_CONTINUE, "continue", NULL, K_FLAG, 0, 0, AT(cont),
     "start each point from the previous point's settled state (continuation)"},
    {O_PERIOD, "period", "N", K_WHOLE, 1, 16, AT(period), "the period (in steps) of the gait sought"},
    {O_PERIOD_TOL, "period-tol", "X", K_REAL, 1e-12, 0.5, AT(period_tol),
     "relative tolerance of the engines' period-n test (default 1e-3: a fixed step aliases\n"
     "the heel strike); the reference keeps its scenario's period_tol"},
    {O_RESUME, "resume", NULL, K_FLAG, 0, 0, AT(resume),
     "go on from what the output folder's progress/ journal holds, computing only the rest; refused\n"
     "if the plan recorded there differs (scenario, engine, parameters, grid, version)"},
    {O_SETTINGS, "settings", "FILE", K_REPEAT, 0, 0, AT(settings),
     "add every ENGINE.KEY of FILE's \"settings\" (e.g. calibrate.json) as engine settings,\n"
     "after the scenario's and before --param (repeatable)",
     .count = AT(nsettings), .dup = D_ITEM},
    {O_CALIBRATED, "calibrated", "FILE", K_REPEAT, 0, 0, AT(calibrated),
     "a calibrate.json whose fitted settings the bench also runs, for its section \"settings that\n"
     "reproduce the law\" (repeatable; default: the installed calibrated/*.json; 'none': no\n"
     "calibrations)",
     .count = AT(ncalibrated), .dup = D_ITEM, .alone = "none"},
    {O_WEIGHTS, "weights", "K=W,...", K_PAIRS, 0, 0, AT(weights),
     "the objective's weights: length, period, normal, friction (default 1 each) and fall,\n"
     "the score of a scenario that falls (default 10), e.g. normal=2,fall=100",
     .dup = D_KEY},
    {O_BOUNDS, "bounds", "KEY=LO:HI", K_REPEAT, 0, 0, AT(bounds),
     "search parameter KEY within [LO, HI] in its unit (default: its table's physical bounds;\n"
     "'walkbench engines' lists them); a real parameter the mode does not fit\n"
     "joins the fit (e.g. MuJoCo's dmax, width, power) (repeatable)",
     .count = AT(nbounds), .dup = D_KEY},
    {O_EVALS, "max-evals", "N", K_WHOLE, 1, 100000, AT(max_evals), "most objective evaluations (default 120)"},
    {O_OPTIMIZER, "optimizer", "NAME", K_TEXT, 0, 0, AT(optimizer),
     "NLopt's derivative-free method: neldermead (default), bobyqa, cobyla, sbplx (local), crs2 (global)"},
    {O_HELDOUT, "heldout", "S.K=V", K_REPEAT, 0, 0, AT(heldout),
     "a held-out variant of the first scenario, from a settled state (repeatable; 'none':\n"
     "no held-out validation; default model.gamma=0.01, model.gamma=0.04,\n"
     "contact.k=0.5e6, contact.k=1.5e6)",
     .count = AT(nheldout), .dup = D_ITEM, .alone = "none"},
    {O_UNIT_TIMEOUT, "unit-timeout", "S", K_REAL, 0, 1e7, AT(unit_timeout),
     "wall-clock seconds one unit of work (a run, a sweep's point, a paper study) may take;\n"
     "past it the unit is stopped and reported as having no result, and --resume computes it\n"
     "again (0: no limit; the default is far above what any normal unit takes)"},
    {O_POPULATION, "population", "N", K_WHOLE, 1, 10000, AT(population),
     "bench N walkers drawn around the scenarios (docs/population.md) instead of the scenarios"},
    {O_SEED, "seed", "S", K_WHOLE, 1, 4294967295.0, AT(seed),
     "the population's seed (default 1): the same seed, the same walkers on every machine"},
    {O_LADDER, "ladder", NULL, K_FLAG, 0, 0, AT(ladder),
     "with --population: each engine on the dt ladder (or the --dt list) too, not only at its\n"
     "documented dt"},
    {O_RETIME, "retime", "K", K_WHOLE, 0, 100, AT(retime),
     "time each finalist of the recommendation again K times, one run at a time, and pick by\n"
     "the timings' lower quartile (default 11; 0: the bench's own timing decides)"},
    {O_FORMAT, "format", "F", K_TEXT, 0, 0, AT(format), "model-file format: mjcf, urdf or sdf"},
    {O_EXPORT, "export", "DIR", K_TEXT, 0, 0, AT(export_dir),
     "also write each engine's walker, with the bench's settings, as the model files it can\n"
     "(walkbench export) into DIR/<scenario>/, named in the report"},
    {O_OUTFILE, "out", "FILE", K_TEXT, 0, 0, AT(out), "the file to write, atomically (default: standard output)"},
    {O_JACOBIAN, "jacobian", "M", K_TEXT, 0, 0, AT(jacobian),
     "how the map's Jacobian is found: central (differences of 1e-6: a smooth map),\n"
     "least_squares (random pairs on the slow manifold: a fixed-step engine's rough map) or\n"
     "sensitivities (the reference's CVODES, exact to its tolerance)\n"
     "(default: sensitivities for the reference, least_squares for the engines)"},
    {O_PUSH, "push", NULL, K_FLAG, 0, 0, AT(push),
     "also push the settled gait (a hip velocity impulse, a swing-leg angle offset, two sizes\n"
     "each) and fit the walk back's decay and rotation per step (Prony)"},
    {O_STABILITY, "stability", "FILE", K_TEXT, 0, 0, AT(stability),
     "a stability.json (walkbench stability) whose engines' multipliers, push responses and\n"
     "doubling slopes the report shows in its section \"Gait stability\""},
};
#pragma GCC diagnostic pop

/* Where option o's value goes in a. */
#define SLOT(a, o, type) ((type *)((char *)(a) + (o)->at))
#define COUNT(a, o) ((int *)((char *)(a) + (o)->count))

/* A usage line is "  --name ARG  help", the option padded to HEAD_WIDTH:
 * every line of a help starts at HELP_COLUMN. */
enum { HEAD_WIDTH = 18, HELP_COLUMN = 2 + HEAD_WIDTH + 1 };

void cli_usage(const cli_command *c, FILE *f)
{
    fprintf(f, "usage: walkbench %s%s%s [options]\n\noptions:\n", c->name, c->synopsis[0] ? " " : "", c->synopsis);
    for (int i = 0; i < O_NOPT; ++i) {
        const opt_def *o = &OPTS[i];
        if (!(c->options & o->bit)) continue;
        char head[48];
        const char *arg = o->bit == O_DT && c->list_dt ? "LIST" : o->arg;
        snprintf(head, sizeof head, "--%s%s%s", o->name, arg ? " " : "", arg ? arg : "");
        fprintf(f, "  %-*s ", HEAD_WIDTH, head);
        for (const char *h = o->help; *h; ++h) {
            fputc(*h, f);
            if (*h == '\n') fprintf(f, "%*s", HELP_COLUMN, "");
        }
        if (o->bit == O_DT && c->list_dt) fprintf(f, " (a comma-separated list)");
        if (o->k == K_REAL || o->k == K_REALS || o->k == K_WHOLE) fprintf(f, "; %g to %g", o->lo, o->hi);
        fprintf(f, "\n");
    }
    fprintf(f, "  %-*s this text\n\n%s", HEAD_WIDTH, "--help", c->about);
}

static int bad(const cli_command *c, const opt_def *o, const char *v)
{
    const char *what = o->k == K_WHOLE ? "a whole number" : "a number";
    fprintf(stderr, "walkbench %s: --%s %s: expected %s from %g to %g\n", c->name, o->name, v, what, o->lo, o->hi);
    return EXIT_INPUT;
}

/* A real in o's range, in decimal (wb_number_parse: as a scenario's). */
static int parse_real(const opt_def *o, const char *v, double *out)
{
    double x = NAN;
    if (wb_number_parse(v, &x) != WB_NUMBER_OK || x < o->lo || x > o->hi) return -1;
    *out = x;
    return 0;
}

static int parse_whole(const opt_def *o, const char *v, long *out)
{
    char *end = NULL;
    errno = 0;
    const long long x = strtoll(v, &end, 10);
    if (*v == '\0' || *end || errno == ERANGE || (double)x < o->lo || (double)x > o->hi) return -1;
    *out = (long)x;
    return 0;
}

static char *own(cli_args *a, const char *s)
{
    if (a->nbuffers == CLI_MAX_LIST) return NULL;
    char *copy = strdup(s);
    if (copy) a->buffers[a->nbuffers++] = copy;
    return copy;
}

/* The key of a list item under o's rule: its text, or its text before '='. */
static size_t key_length(const opt_def *o, const char *item)
{
    return o->dup == D_KEY ? strcspn(item, "=") : strlen(item);
}

/* An item of o equal to item under o's rule among list[0..n), or NULL. */
static const char *same_item(const opt_def *o, const char *const *list, int n, const char *item)
{
    const size_t k = key_length(o, item);
    for (int i = 0; o->dup != D_NONE && i < n; ++i)
        if (key_length(o, list[i]) == k && !strncmp(list[i], item, k)) return list[i];
    return NULL;
}

static int twice(const cli_command *c, const opt_def *o, const char *item)
{
    fprintf(stderr, "walkbench %s: --%s %.*s given twice\n", c->name, o->name, (int)key_length(o, item), item);
    return EXIT_INPUT;
}

/* Splits the comma-separated list v of o into out[*n...] (at most
 * CLI_MAX_LIST): an empty list, an empty item and (under o's rule) an item
 * given twice are refused by name.  0, or EXIT_INPUT after saying why. */
static int split(const cli_command *c, const opt_def *o, cli_args *a, const char *v, const char **out, int *n)
{
    const char *why = !*v ? "an empty list" : NULL;
    char *s = why ? NULL : own(a, v);
    if (!why && !s) why = "too many lists";
    for (char *t = s; !why; ++t) {
        char *comma = strchr(t, ',');
        if (comma) *comma = '\0';
        if (!*t) why = "an empty item";
        else if (*n == CLI_MAX_LIST) why = "too many items";
        else if (same_item(o, out, *n, t)) return twice(c, o, t);
        else out[(*n)++] = t;
        if (!comma) break;
        t = comma;
    }
    if (!why) return 0;
    fprintf(stderr, "walkbench %s: --%s '%s': %s (expected a comma-separated list)\n", c->name, o->name, v, why);
    return EXIT_INPUT;
}

/* Stores v, the value of o, in a. */
static int take(const cli_command *c, const opt_def *o, const char *v, cli_args *a)
{
    switch (o->k) {
    case K_FLAG: *SLOT(a, o, int) = 1; return 0;
    case K_TEXT: *SLOT(a, o, const char *) = v; return 0;
    case K_PAIRS: {
        const char *items[CLI_MAX_LIST];
        int n = 0;
        const int rc = split(c, o, a, v, items, &n);
        if (!rc) *SLOT(a, o, const char *) = v;
        return rc;
    }
    case K_LIST: return split(c, o, a, v, SLOT(a, o, const char *), COUNT(a, o));
    case K_REPEAT: {
        const char **list = SLOT(a, o, const char *);
        int *n = COUNT(a, o);
        if (*n == CLI_MAX_LIST) {
            fprintf(stderr, "walkbench %s: at most %d --%s\n", c->name, CLI_MAX_LIST, o->name);
            return EXIT_INPUT;
        }
        if (same_item(o, list, *n, v)) return twice(c, o, v);
        list[(*n)++] = v;
        return 0;
    }
    case K_REALS: {
        const char *items[CLI_MAX_LIST];
        int n = 0;
        const int rc = split(c, o, a, v, items, &n);
        if (rc) return rc;
        double *dt = SLOT(a, o, double);
        int *ndt = COUNT(a, o);
        if (!c->list_dt && (n != 1 || *ndt)) {
            fprintf(stderr, "walkbench %s: --%s takes one value here (a list is for 'walkbench bench')\n", c->name,
                    o->name);
            return EXIT_INPUT;
        }
        for (int i = 0; i < n; ++i) {
            if (*ndt == CLI_MAX_LIST || parse_real(o, items[i], &dt[*ndt])) return bad(c, o, items[i]);
            for (int k = 0; k < *ndt; ++k)
                if (dt[k] == dt[*ndt]) {
                    fprintf(stderr, "walkbench %s: --%s %s given twice (as %s)\n", c->name, o->name,
                            items[i], wb_number_text(dt[k]));
                    return EXIT_INPUT;
                }
            ++*ndt;
        }
        return 0;
    }
    case K_REAL: return parse_real(o, v, SLOT(a, o, double)) ? bad(c, o, v) : 0;
    case K_WHOLE: return parse_whole(o, v, SLOT(a, o, long)) ? bad(c, o, v) : 0;
    }
    return 0;
}

/* The optimal string alignment distance between a and b (edits of one
 * character, and swaps of two neighbours), at most 64 characters each. */
static int distance(const char *a, const char *b)
{
    const size_t n = strlen(a), m = strlen(b);
    if (n > 64 || m > 64) return 1000;
    int d[65][65];
    for (size_t i = 0; i <= n; ++i) d[i][0] = (int)i;
    for (size_t j = 0; j <= m; ++j) d[0][j] = (int)j;
    for (size_t i = 1; i <= n; ++i)
        for (size_t j = 1; j <= m; ++j) {
            int v = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            if (d[i - 1][j] + 1 < v) v = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < v) v = d[i][j - 1] + 1;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] && d[i - 2][j - 2] + 1 < v)
                v = d[i - 2][j - 2] + 1;
            d[i][j] = v;
        }
    return d[n][m];
}

/* The option of c (or "help") that name, mistyped, most likely is: the one
 * it begins, else the nearest within two edits (one for a name of three
 * letters or fewer); NULL when none is. */
static const char *nearest(const cli_command *c, const char *name)
{
    const char *best = NULL, *prefix_of = NULL;
    int best_d = strlen(name) <= 3 ? 1 : 2, prefixes = 0;
    for (int i = 0; i <= O_NOPT; ++i) {
        const char *cand = i < O_NOPT ? OPTS[i].name : "help";
        if (i < O_NOPT && !(c->options & OPTS[i].bit)) continue;
        if (*name && !strncmp(cand, name, strlen(name))) prefix_of = cand, prefixes++;
        const int d = distance(name, cand);
        if (d <= best_d && (!best || d < best_d)) best = cand, best_d = d;
    }
    return prefixes == 1 ? prefix_of : best;
}

static int unknown(const cli_command *c, const char *arg)
{
    char name[72];
    snprintf(name, sizeof name, "%.*s", (int)strcspn(arg + strspn(arg, "-"), "="), arg + strspn(arg, "-"));
    const char *like = nearest(c, name);
    if (like)
        fprintf(stderr, "walkbench %s: unknown option %s (did you mean --%s?)\n", c->name, arg, like);
    else
        fprintf(stderr, "walkbench %s: unknown option %s (see 'walkbench %s --help')\n", c->name, arg, c->name);
    return EXIT_INPUT;
}

/* Whether arg is an option rather than a value or an argument: "--NAME",
 * or "-" and a letter ("-x": a negative number such as -0.1 is a value). */
static int looks_like_option(const char *arg)
{
    return arg[0] == '-' && ((arg[1] == '-' && arg[2]) || (arg[1] >= 'a' && arg[1] <= 'z') ||
                             (arg[1] >= 'A' && arg[1] <= 'Z'));
}

static int parse_option(const cli_command *c, int argc, char **argv, int *i, cli_args *a)
{
    const char *arg = argv[*i], *eq = strchr(arg, '=');
    if (arg[1] != '-') return unknown(c, arg); /* "-x": no short options */
    const size_t len = eq ? (size_t)(eq - arg - 2) : strlen(arg + 2);
    if (len == 4 && !strncmp(arg + 2, "help", 4) && !eq) {
        cli_usage(c, stdout);
        return -1;
    }
    const opt_def *o = NULL;
    for (int k = 0; k < O_NOPT; ++k) /* the command's own row of that name first (--out DIR, --out FILE) */
        if (strlen(OPTS[k].name) == len && !strncmp(OPTS[k].name, arg + 2, len) &&
            (!o || (c->options & OPTS[k].bit)))
            o = &OPTS[k];
    if (!o) return unknown(c, arg);
    if (!(c->options & o->bit)) {
        fprintf(stderr, "walkbench %s: --%s is not an option of %s (see 'walkbench %s --help')\n", c->name, o->name,
                c->name, c->name);
        return EXIT_INPUT;
    }
    const int repeatable = o->k == K_REPEAT || o->k == K_REALS;
    if (!repeatable && (a->given & o->bit)) {
        fprintf(stderr, "walkbench %s: --%s given twice\n", c->name, o->name);
        return EXIT_INPUT;
    }
    a->given |= o->bit;
    if (o->k == K_FLAG) {
        if (eq) {
            fprintf(stderr, "walkbench %s: --%s takes no value (%s)\n", c->name, o->name, arg);
            return EXIT_INPUT;
        }
        return take(c, o, NULL, a);
    }
    const char *v = eq ? eq + 1 : *i + 1 < argc ? argv[++*i] : NULL;
    if (!v) {
        fprintf(stderr, "walkbench %s: --%s needs a value (%s)\n", c->name, o->name, o->arg);
        return EXIT_INPUT;
    }
    /* "--engine --time 0.3" is an option without its value, not an engine
     * named --time (a file so named is ./--time) */
    if (!strncmp(v, "--", 2)) {
        fprintf(stderr, "walkbench %s: --%s needs a value (%s), not the option %s\n", c->name, o->name, o->arg, v);
        return EXIT_INPUT;
    }
    if (!*v && (o->k == K_TEXT || o->k == K_REPEAT)) {
        fprintf(stderr, "walkbench %s: --%s needs a value (%s), not an empty one\n", c->name, o->name, o->arg);
        return EXIT_INPUT;
    }
    return take(c, o, v, a);
}

/* An option whose `alone` value ("none") is given beside others. */
static int alone_refused(const cli_command *c, cli_args *a)
{
    for (int k = 0; k < O_NOPT; ++k) {
        const opt_def *o = &OPTS[k];
        if (!o->alone || !(a->given & o->bit) || *COUNT(a, o) < 2) continue;
        const char **list = SLOT(a, o, const char *);
        for (int i = 0; i < *COUNT(a, o); ++i)
            if (!strcmp(list[i], o->alone)) {
                fprintf(stderr, "walkbench %s: --%s %s stands alone: it cannot be given with other --%s\n", c->name,
                        o->name, o->alone, o->name);
                return EXIT_INPUT;
            }
    }
    return 0;
}

int cli_parse(const cli_command *c, int argc, char **argv, cli_args *a)
{
    memset(a, 0, sizeof *a);
    a->argc = argc;
    a->argv = argv;
    for (int k = 0; k < O_NOPT; ++k) {
        if (OPTS[k].k == K_REAL) *SLOT(a, &OPTS[k], double) = NAN;
        if (OPTS[k].k == K_WHOLE) *SLOT(a, &OPTS[k], long) = -1;
    }
    int only_arguments = 0;
    for (int i = 1; i < argc; ++i) {
        if (!only_arguments && !strcmp(argv[i], "--")) {
            only_arguments = 1;
            continue;
        }
        if (!only_arguments && looks_like_option(argv[i])) {
            const int rc = parse_option(c, argc, argv, &i, a);
            if (rc) return rc;
            continue;
        }
        if (a->npositional == CLI_MAX_LIST) {
            fprintf(stderr, "walkbench %s: too many arguments\n", c->name);
            return EXIT_INPUT;
        }
        a->positional[a->npositional++] = argv[i];
    }
    if ((a->given & O_TIME) && (a->given & O_STEPS)) {
        fprintf(stderr, "walkbench %s: give --time or --steps, not both\n", c->name);
        return EXIT_INPUT;
    }
    return alone_refused(c, a);
}

void cli_free(cli_args *a)
{
    for (int i = 0; i < a->nbuffers; ++i) free(a->buffers[i]);
    a->nbuffers = 0;
}

int cli_option_repeats(const char *name)
{
    for (int i = 0; i < O_NOPT; ++i)
        if (OPTS[i].name && strcmp(OPTS[i].name, name) == 0) return OPTS[i].k == K_REPEAT;
    return -1;
}
