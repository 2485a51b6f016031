/* walkbench — the command line's one option grammar (options.h). */
#include "options.h"

#include <errno.h>
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef enum { K_FLAG, K_TEXT, K_REPEAT, K_LIST, K_REAL, K_REALS, K_WHOLE } kind;

typedef struct opt_def {
    unsigned bit;
    const char *name, *arg;
    kind k;
    double lo, hi;     /* K_REAL, K_REALS, K_WHOLE */
    const char *help;  /* its lines ('\n') are aligned by cli_usage */
} opt_def;

/* Every option of every subcommand: one range, one message each. */
static const opt_def OPTS[O_NOPT] = {
    {O_ENGINE, "engine", "NAME", K_TEXT, 0, 0, "the engine and mode (default: reference); 'walkbench engines'"},
    {O_ENGINES, "engines", "LIST", K_LIST, 0, 0,
     "comma-separated engines (default: all; the reference always runs, as the yardstick)"},
    {O_SET, "set", "S.K=V", K_REPEAT, 0, 0,
     "override one scenario key, e.g. model.gamma=0.015 (repeatable; validated as the file is)"},
    {O_PARAM, "param", "E.K=V", K_REPEAT, 0, 0,
     "set parameter K of engine E, e.g. ode-forced.stepper=quick (repeatable); the same as\n"
     "a scenario's [engine.E] K = V; 'walkbench engines' lists them"},
    {O_DT, "dt", "H", K_REALS, 1e-7, 0.05, "fixed time step [s] of a fixed-step engine (default: its documented one)"},
    {O_TIME, "time", "T", K_REAL, 1e-6, 1e7, "simulated time [s] (default: the scenario's [run] time)"},
    {O_STEPS, "steps", "N", K_WHOLE, 1, 1e9, "heel strikes to run"},
    {O_JOBS, "jobs", "J", K_WHOLE, 1, 256, "worker processes (default: the number of cores)"},
    {O_OUT, "out", "DIR", K_TEXT, 0, 0, "output directory (created if missing; files written atomically)"},
    {O_JSON, "json", NULL, K_FLAG, 0, 0, "print the result as JSON on stdout"},
    {O_VARY, "vary", "S.K=A:B:H", K_REPEAT, 0, 0, "vary a scenario key from A to B (inclusive) in steps of H"},
    {O_DISCARD, "discard", "M", K_WHOLE, 0, 1e9, "heel strikes discarded as transient"},
    {O_CONTINUE, "continue", NULL, K_FLAG, 0, 0,
     "start each point from the previous point's settled state (continuation)"},
    {O_PERIOD, "period", "N", K_WHOLE, 1, 16, "the period (in steps) of the gait sought"},
    {O_PERIOD_TOL, "period-tol", "X", K_REAL, 1e-12, 0.5,
     "relative tolerance of the engines' period-n test (default 1e-3: a fixed step aliases\n"
     "the heel strike); the reference keeps its scenario's period_tol"},
    {O_RESUME, "resume", NULL, K_FLAG, 0, 0,
     "go on from what the output folder's progress/ journal holds, computing only the rest; refused\n"
     "if the plan recorded there differs (scenario, engine, parameters, grid, version)"},
    {O_SETTINGS, "settings", "FILE", K_REPEAT, 0, 0,
     "add every ENGINE.KEY of FILE's \"settings\" (e.g. calibrate.json) as engine settings,\n"
     "after the scenario's and before --param (repeatable)"},
    {O_CALIBRATED, "calibrated", "FILE", K_REPEAT, 0, 0,
     "a calibrate.json whose fitted settings the bench also runs, for its section \"settings that\n"
     "reproduce the law\" (repeatable; default: the installed calibrated/*.json; 'none': no\n"
     "calibrations)"},
    {O_WEIGHTS, "weights", "K=W,...", K_TEXT, 0, 0,
     "the objective's weights: length, period, normal, friction (default 1 each) and fall,\n"
     "the score of a scenario that falls (default 10), e.g. normal=2,fall=100"},
    {O_BOUNDS, "bounds", "KEY=LO:HI", K_REPEAT, 0, 0,
     "search parameter KEY within [LO, HI] in its unit (default: its table's physical bounds;\n"
     "'walkbench engines' lists them); a real parameter the mode does not fit\n"
     "joins the fit (e.g. MuJoCo's dmax, width, power) (repeatable)"},
    {O_EVALS, "max-evals", "N", K_WHOLE, 1, 100000, "most objective evaluations (default 120)"},
    {O_OPTIMIZER, "optimizer", "NAME", K_TEXT, 0, 0,
     "NLopt's derivative-free method: neldermead (default), bobyqa, cobyla, sbplx (local), crs2 (global)"},
    {O_HELDOUT, "heldout", "S.K=V", K_REPEAT, 0, 0,
     "a held-out variant of the first scenario, from a settled state (repeatable; 'none':\n"
     "no held-out validation; default model.gamma=0.01, model.gamma=0.04,\n"
     "contact.k=0.5e6, contact.k=1.5e6)"},
    {O_UNIT_TIMEOUT, "unit-timeout", "S", K_REAL, 0, 1e7,
     "wall-clock seconds one unit of work (a run, a sweep's point, a paper study) may take;\n"
     "past it the unit is stopped and reported as having no result, and --resume computes it\n"
     "again (0: no limit; the default is far above what any normal unit takes)"},
};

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

static int parse_real(const opt_def *o, const char *v, double *out)
{
    char *end = NULL;
    errno = 0;
    const double x = strtod(v, &end);
    if (*v == '\0' || *end || errno == ERANGE || !isfinite(x) || x < o->lo || x > o->hi) return -1;
    *out = x;
    return 0;
}

static char *own(cli_args *a, const char *s)
{
    if (a->nbuffers == CLI_MAX_LIST) return NULL;
    char *copy = strdup(s);
    if (copy) a->buffers[a->nbuffers++] = copy;
    return copy;
}

/* Splits a comma-separated list of v into out (max CLI_MAX_LIST). */
static int split(cli_args *a, const char *v, const char **out, int *n)
{
    char *s = own(a, v);
    if (!s) return -1;
    for (char *save = NULL, *t = strtok_r(s, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        if (*n == CLI_MAX_LIST) return -1;
        out[(*n)++] = t;
    }
    return 0;
}

/* The list that a repeatable option's values go to, and its length. */
static void repeated(cli_args *a, unsigned bit, const char ***list, int **n)
{
    switch (bit) {
    case O_SET: *list = a->sets, *n = &a->nsets; return;
    case O_PARAM: *list = a->params, *n = &a->nparams; return;
    case O_VARY: *list = a->vary, *n = &a->nvary; return;
    case O_SETTINGS: *list = a->settings, *n = &a->nsettings; return;
    case O_BOUNDS: *list = a->bounds, *n = &a->nbounds; return;
    case O_CALIBRATED: *list = a->calibrated, *n = &a->ncalibrated; return;
    default: *list = a->heldout, *n = &a->nheldout; return;
    }
}

static int take(const cli_command *c, const opt_def *o, const char *v, cli_args *a)
{
    switch (o->bit) {
    case O_ENGINE: a->engine = v; return 0;
    case O_WEIGHTS: a->weights = v; return 0;
    case O_OPTIMIZER: a->optimizer = v; return 0;
    case O_OUT: a->out = v; return 0;
    case O_JSON: a->json = 1; return 0;
    case O_CONTINUE: a->cont = 1; return 0;
    case O_RESUME: a->resume = 1; return 0;
    case O_ENGINES:
        if (split(a, v, a->engines, &a->nengines)) {
            fprintf(stderr, "walkbench %s: --engines: at most %d engines\n", c->name, CLI_MAX_LIST);
            return EXIT_INPUT;
        }
        return 0;
    case O_SET:
    case O_PARAM:
    case O_VARY:
    case O_SETTINGS:
    case O_BOUNDS:
    case O_CALIBRATED:
    case O_HELDOUT: {
        const char **list;
        int *n;
        repeated(a, o->bit, &list, &n);
        if (*n == CLI_MAX_LIST) {
            fprintf(stderr, "walkbench %s: at most %d --%s\n", c->name, CLI_MAX_LIST, o->name);
            return EXIT_INPUT;
        }
        list[(*n)++] = v;
        return 0;
    }
    case O_DT: {
        const char *items[CLI_MAX_LIST];
        int n = 0;
        if (split(a, v, items, &n) || n == 0) return bad(c, o, v);
        if (!c->list_dt && (n != 1 || a->ndt)) {
            fprintf(stderr, "walkbench %s: --dt takes one time step here (a list is for 'walkbench bench')\n",
                    c->name);
            return EXIT_INPUT;
        }
        for (int i = 0; i < n; ++i) {
            if (a->ndt == CLI_MAX_LIST || parse_real(o, items[i], &a->dt[a->ndt])) return bad(c, o, items[i]);
            a->ndt++;
        }
        return 0;
    }
    case O_TIME:
        return parse_real(o, v, &a->time) ? bad(c, o, v) : 0;
    case O_PERIOD_TOL:
        return parse_real(o, v, &a->period_tol) ? bad(c, o, v) : 0;
    case O_UNIT_TIMEOUT:
        return parse_real(o, v, &a->unit_timeout) ? bad(c, o, v) : 0;
    default: { /* the whole numbers */
        char *end = NULL;
        errno = 0;
        const long long x = strtoll(v, &end, 10);
        if (*v == '\0' || *end || errno == ERANGE || (double)x < o->lo || (double)x > o->hi) return bad(c, o, v);
        long *dst = o->bit == O_STEPS ? &a->steps : o->bit == O_JOBS ? &a->jobs
                  : o->bit == O_DISCARD ? &a->discard : o->bit == O_EVALS ? &a->max_evals : &a->period;
        *dst = (long)x;
        return 0;
    }
    }
}

int cli_parse(const cli_command *c, int argc, char **argv, cli_args *a)
{
    memset(a, 0, sizeof *a);
    a->argc = argc;
    a->argv = argv;
    a->time = a->period_tol = a->unit_timeout = NAN;
    a->steps = a->jobs = a->discard = a->period = a->max_evals = -1;
    struct option lopts[O_NOPT + 2];
    int n = 0;
    for (int i = 0; i < O_NOPT; ++i)
        /* val i + 1: getopt's optopt is 0 for an unknown long option */
        lopts[n++] = (struct option){OPTS[i].name, OPTS[i].arg ? required_argument : no_argument, NULL, i + 1};
    lopts[n++] = (struct option){"help", no_argument, NULL, 'h'};
    lopts[n] = (struct option){0, 0, 0, 0};
    optind = 1;
    opterr = 0;
    int ch;
    while ((ch = getopt_long(argc, argv, "", lopts, NULL)) != -1) {
        if (ch == 'h') {
            cli_usage(c, stdout);
            return -1;
        }
        if (ch == '?' || ch == ':') {
            const char *what = argv[optind - 1];
            if (optopt > 0 && optopt <= O_NOPT)
                fprintf(stderr, "walkbench %s: --%s needs a value (%s)\n", c->name, OPTS[optopt - 1].name,
                        OPTS[optopt - 1].arg);
            else
                fprintf(stderr, "walkbench %s: unknown option %s (see 'walkbench %s --help')\n", c->name, what,
                        c->name);
            return EXIT_INPUT;
        }
        const opt_def *o = &OPTS[ch - 1];
        if (!(c->options & o->bit)) {
            fprintf(stderr, "walkbench %s: --%s is not an option of %s (see 'walkbench %s --help')\n", c->name,
                    o->name, c->name, c->name);
            return EXIT_INPUT;
        }
        if (!(o->bit & (O_SET | O_PARAM | O_VARY | O_DT | O_SETTINGS | O_BOUNDS | O_HELDOUT | O_CALIBRATED)) &&
            (a->given & o->bit)) {
            fprintf(stderr, "walkbench %s: --%s given twice\n", c->name, o->name);
            return EXIT_INPUT;
        }
        a->given |= o->bit;
        const int rc = take(c, o, optarg, a);
        if (rc) return rc;
    }
    for (; optind < argc; ++optind) {
        if (a->npositional == CLI_MAX_LIST) {
            fprintf(stderr, "walkbench %s: too many arguments\n", c->name);
            return EXIT_INPUT;
        }
        a->positional[a->npositional++] = argv[optind];
    }
    if ((a->given & O_TIME) && (a->given & O_STEPS)) {
        fprintf(stderr, "walkbench %s: give --time or --steps, not both\n", c->name);
        return EXIT_INPUT;
    }
    return 0;
}

void cli_free(cli_args *a)
{
    for (int i = 0; i < a->nbuffers; ++i) free(a->buffers[i]);
    a->nbuffers = 0;
}
