/* walkbench — the command-line tool: the dispatcher. */
/* fopencookie: glibc and musl (stdout's writes keep their errno) */
#define _GNU_SOURCE
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/types.h>
#include <unistd.h>

#include "commands.h"
#include "options.h"
#include "stop.h"
#include "walkbench/report.h"

static const cli_command *const COMMANDS[] = {&cli_cmd_run,   &cli_cmd_bench,   &cli_cmd_paper, &cli_cmd_fixedpoint,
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

/* stdout, written through a stream that keeps the errno of the write
 * that failed: stdio keeps only a flag, and drops what it could not write,
 * so that its last flush finds nothing to fail on. */
static int stdout_errno;

static ssize_t stdout_write(void *cookie, const char *buf, size_t n)
{
    (void)cookie;
    if (stdout_errno) return 0; /* short: the stream's error flag */
    stdout_errno = wb_write_fd(STDOUT_FILENO, buf, n);
    return stdout_errno ? 0 : (ssize_t)n;
}

static void stdout_checked(void)
{
    static const cookie_io_functions_t io = {.write = stdout_write};
    FILE *f = fopencookie(NULL, "w", io);
    if (!f) return; /* then the plain one, checked at the end all the same */
    setvbuf(f, NULL, isatty(STDOUT_FILENO) ? _IOLBF : _IOFBF, BUFSIZ);
    stdout = f; /* glibc's stdout is a variable, to be set (its manual, "Standard Streams") */
}

/* Exit status rc, or 1 if what was printed on stdout did not all get
 * written (a full disk, a closed pipe), said on stderr with the reason. */
static int stdout_written(int rc)
{
    const int flushed = fflush(stdout) == 0;
    if (flushed && !ferror(stdout)) return rc;
    fprintf(stderr, "walkbench: stdout: cannot write: %s\n",
            stdout_errno ? strerror(stdout_errno) : "a write failed (the output is incomplete)");
    return rc ? rc : EXIT_FAIL;
}

int main(int argc, char **argv)
{
    if (argc < 2) {
        usage_main(stderr);
        return EXIT_INPUT;
    }
    const char *name = argv[1];
    /* a signal ends any command with no temporary left behind (bench,
     * sweep and paper stop cleanly instead: cli_stoppable) */
    wb_stop_install_quit();
    stdout_checked();
    if (!strcmp(name, "help") || !strcmp(name, "--help") || !strcmp(name, "-h")) {
        usage_main(stdout);
        return stdout_written(0);
    }
    for (int i = 0; i < NCOMMANDS; ++i) {
        if (strcmp(COMMANDS[i]->name, name) != 0) continue;
        cli_args a;
        int rc = cli_parse(COMMANDS[i], argc - 1, argv + 1, &a);
        if (rc == 0) rc = COMMANDS[i]->run(COMMANDS[i], &a);
        cli_free(&a);
        return stdout_written(rc < 0 ? 0 : rc);
    }
    fprintf(stderr, "walkbench: unknown command '%s'\n\n", name);
    usage_main(stderr);
    return EXIT_INPUT;
}
