/* walkbench — the dispatcher: a command line to its command (commands.h).
 * The program (main.c) and the Python package (python/) both call it. */
#include <stdio.h>
#include <string.h>

#include "commands.h"
#include "options.h"

static const cli_command *const COMMANDS[] = {&cli_cmd_run,   &cli_cmd_bench,   &cli_cmd_paper, &cli_cmd_fixedpoint, &cli_cmd_stability,
                                              &cli_cmd_sweep, &cli_cmd_calibrate, &cli_cmd_engines,
                                              &cli_cmd_export, &cli_cmd_keys, &cli_cmd_dump,
                                              &cli_cmd_scenarios};
enum { NCOMMANDS = sizeof COMMANDS / sizeof COMMANDS[0] };

static void usage_main(FILE *f)
{
    fprintf(f, "usage: walkbench COMMAND [ARGS]\n"
               "\n"
               "A planar passive-dynamic walker (Qi, Wang & Li, Robotica 2010) built in\n"
               "several physics engines, its foot contact forced to the paper's law.\n"
               "\n"
               "commands:\n"
               "  run SCENARIO        simulate one scenario on one engine (a file, or an installed\n"
               "                      scenario by name: table1)\n"
               "  bench [SCENARIO...] every engine and mode against the reference, and a report\n"
               "  paper               every study of the paper, claim by claim\n"
               "  fixedpoint SCENARIO the periodic gait as a fixed point of the step-to-step map,\n"
               "                      its Floquet multipliers and their continuation\n"
               "  stability           each engine's gait stability: multipliers with uncertainties,\n"
               "                      the walk back from a push, the period-doubling slope\n"
               "  sweep SCENARIO --vary S.K=FROM:TO:STEP\n"
               "                      a grid of variants, the settled steps (bifurcation diagrams)\n"
               "  calibrate [SCENARIO...] --engine E\n"
               "                      the fixed contact settings of a native-fixed mode that best\n"
               "                      reproduce the reference, validated and exported as snippets\n"
               "  export SCENARIO --format mjcf|urdf|sdf\n"
               "                      the walker as a model file other software loads, with a\n"
               "                      mode's contact (MuJoCo's MJCF, URDF, SDF)\n"
               "  engines             the engines and modes, with their parameters\n"
               "  keys                every scenario section and key with its unit\n"
               "  dump SCENARIO       the full description, every key, as a scenario file\n"
               "  scenarios           the installed scenarios, by name, with their files\n"
               "  help                this text\n"
               "'walkbench COMMAND --help' lists a command's options.\n"
               "\n"
               "Exit status: 0 when the simulation ran (whether the walker walked, fell or\n"
               "diverged: that is the result), 2 for bad arguments or a bad scenario (the\n"
               "message names file, line and key; nothing is written), 1 when the tool\n"
               "itself failed (an output could not be written, a solver failed, a worker was\n"
               "killed or ran past --unit-timeout: each such unit is named, its outputs list\n"
               "it, and --resume computes it), 128 + the signal when SIGINT or SIGTERM stopped\n"
               "bench, sweep or paper (what was finished is kept: the same command with\n"
               "--resume goes on).\n");
}

int cli_main(int argc, char **argv)
{
    if (argc < 2) {
        usage_main(stderr);
        return EXIT_INPUT;
    }
    const char *name = argv[1];
    if (!strcmp(name, "help") || !strcmp(name, "--help") || !strcmp(name, "-h")) {
        usage_main(stdout);
        return 0;
    }
    for (int i = 0; i < NCOMMANDS; ++i) {
        if (strcmp(COMMANDS[i]->name, name) != 0) continue;
        cli_args a;
        int rc = cli_parse(COMMANDS[i], argc - 1, argv + 1, &a);
        if (rc == 0) rc = COMMANDS[i]->run(COMMANDS[i], &a);
        cli_free(&a);
        return rc < 0 ? 0 : rc;
    }
    fprintf(stderr, "walkbench: unknown command '%s'\n\n", name);
    usage_main(stderr);
    return EXIT_INPUT;
}
