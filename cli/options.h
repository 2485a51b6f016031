/* walkbench — the command line's one option grammar.
 *
 * Every option of every subcommand is one row of one table (options.c):
 * its name, its argument, its kind, its range, the field of cli_args its
 * value goes to and its help.  A subcommand names the options it takes;
 * the parser accepts those, refuses any other known option by name ("--dt
 * is not an option of paper") and an unknown one with the nearest of the
 * command's ("unknown option --tme (did you mean --time?)"), refuses a
 * value that is an option ("--engine --time"), an empty list or item and
 * an item given twice, checks every value against the option's one range
 * with the option's one message, and generates the usage text from the
 * same rows (docs/inputs.md).  An option is its bit below, its field of
 * cli_args and its row.
 *
 * The grammar is the bottom of the command line: it knows no scenario,
 * engine or study.  Above it, scenarios.h finds the scenarios,
 * cli_common.h holds what the subcommands share, and commands.h lists
 * them.
 */
#ifndef WALKBENCH_CLI_OPTIONS_H
#define WALKBENCH_CLI_OPTIONS_H

#include <stdio.h>

#define EXIT_INPUT 2 /* bad arguments or scenario */
#define EXIT_FAIL 1  /* the tool itself failed (I/O, a solver) */

/** The options, one bit each (a subcommand's set is their OR). */
enum {
    O_ENGINE = 1 << 0,   /* --engine NAME */
    O_ENGINES = 1 << 1,  /* --engines LIST */
    O_SET = 1 << 2,      /* --set SECTION.KEY=VALUE (repeatable) */
    O_PARAM = 1 << 3,    /* --param ENGINE.KEY=VALUE (repeatable) */
    O_DT = 1 << 4,       /* --dt H (bench: a list) */
    O_TIME = 1 << 5,     /* --time T */
    O_STEPS = 1 << 6,    /* --steps N */
    O_JOBS = 1 << 7,     /* --jobs J */
    O_OUT = 1 << 8,      /* --out DIR */
    O_JSON = 1 << 9,     /* --json */
    O_VARY = 1 << 10,    /* --vary SECTION.KEY=FROM:TO:STEP (repeatable) */
    O_DISCARD = 1 << 11, /* --discard M */
    O_CONTINUE = 1 << 12, /* --continue */
    O_PERIOD = 1 << 13,  /* --period N */
    O_PERIOD_TOL = 1 << 14, /* --period-tol X */
    O_RESUME = 1 << 15,  /* --resume */
    O_SETTINGS = 1 << 16, /* --settings FILE (repeatable) */
    O_WEIGHTS = 1 << 17, /* --weights K=W,... */
    O_BOUNDS = 1 << 18,  /* --bounds KEY=LO:HI (repeatable) */
    O_EVALS = 1 << 19,   /* --max-evals N */
    O_OPTIMIZER = 1 << 20, /* --optimizer NAME */
    O_HELDOUT = 1 << 21, /* --heldout S.K=V (repeatable) */
    O_CALIBRATED = 1 << 22, /* --calibrated FILE|none (repeatable) */
    O_UNIT_TIMEOUT = 1 << 23, /* --unit-timeout S */
    O_POPULATION = 1 << 24, /* --population N */
    O_SEED = 1 << 25,    /* --seed S */
    O_LADDER = 1 << 26,  /* --ladder */
    O_RETIME = 1 << 27,  /* --retime K */
    O_FORMAT = 1 << 28,  /* --format mjcf|urdf|sdf */
    O_EXPORT = 1 << 29,  /* --export DIR */
    O_OUTFILE = 1u << 30  /* --out FILE (the same field as --out DIR) */
};
/* past an int's bits: the options are a 64-bit set */
#define O_JACOBIAN (1ull << 31) /* --jacobian METHOD */
#define O_PUSH (1ull << 32)     /* --push */
#define O_STABILITY (1ull << 33) /* --stability FILE */
#define O_NOPT 34

/** Most values of a repeatable or list option. */
#define CLI_MAX_LIST 64

/** What the parser found.  Unset numbers are NaN (reals) or -1 (whole). */
typedef struct cli_args {
    unsigned long long given;       /**< options present (O_*) */
    const char *engine;             /**< --engine */
    const char *engines[CLI_MAX_LIST]; /**< --engines, split */
    int nengines;
    const char *sets[CLI_MAX_LIST];    /**< --set, in order */
    int nsets;
    const char *params[CLI_MAX_LIST];  /**< --param, in order */
    int nparams;
    double dt[CLI_MAX_LIST];        /**< --dt, one or (bench) a list [s] */
    int ndt;
    double time;                    /**< --time [s] */
    double period_tol;              /**< --period-tol */
    double unit_timeout;            /**< --unit-timeout [s] */
    long steps, jobs, discard, period;
    long population, seed;          /**< --population, --seed */
    int ladder;                     /**< --ladder */
    const char *out;
    int json, cont, resume, push;
    const char *jacobian;           /**< --jacobian */
    const char *stability;          /**< --stability */
    const char *vary[CLI_MAX_LIST];    /**< --vary, in order */
    int nvary;
    const char *settings[CLI_MAX_LIST]; /**< --settings files, in order */
    int nsettings;
    const char *bounds[CLI_MAX_LIST];  /**< --bounds, in order */
    int nbounds;
    const char *heldout[CLI_MAX_LIST]; /**< --heldout, in order */
    int nheldout;
    const char *calibrated[CLI_MAX_LIST]; /**< --calibrated files, in order */
    int ncalibrated;
    const char *weights;            /**< --weights */
    const char *optimizer;          /**< --optimizer */
    long max_evals;                 /**< --max-evals */
    long retime;                    /**< --retime */
    const char *format;             /**< --format */
    const char *export_dir;         /**< --export */
    char *positional[CLI_MAX_LIST];    /**< the other arguments */
    int npositional;
    char *buffers[CLI_MAX_LIST];       /**< owned copies (freed by cli_free) */
    int nbuffers;
    int argc;                       /**< the command line as given (the */
    char **argv;                    /**< subcommand first), for messages */
} cli_args;

/** A subcommand: its name, its arguments, what it does, its options. */
typedef struct cli_command {
    const char *name;
    const char *synopsis;  /**< positional arguments, e.g. "SCENARIO" */
    const char *about;     /**< paragraphs printed after the options */
    unsigned long long options; /**< O_* it takes */
    int list_dt;           /**< --dt takes a comma-separated list */
    int (*run)(const struct cli_command *c, cli_args *a);
} cli_command;

/** Parses argv[1..argc-1] (argv[0]: the subcommand) for c.  Returns 0, or
 *  EXIT_INPUT after printing the message (for --help: prints the usage and
 *  returns -1, meaning "done, exit 0"). */
int cli_parse(const cli_command *c, int argc, char **argv, cli_args *a);

/** The usage text of c, generated from the option table. */
void cli_usage(const cli_command *c, FILE *f);

/** Whether option --name is repeatable (1: each value its own --name), a
 *  single value or a comma-separated list (0), or unknown (-1): how a
 *  program that builds a command line (the Python package) writes a list. */
int cli_option_repeats(const char *name);

/** Frees the copies cli_parse made of list values (a's lists point into
 *  them). */
void cli_free(cli_args *a);

#endif
