/* walkbench — what the subcommands share (cli_common.h). */
#include "cli_common.h"

#include <cjson/cJSON.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "engines.h"
#include "scenarios.h"
#include "stability.h"
#include "stop.h"
#include "walkbench/report.h"
#include "walkbench/scenario.h"

int cli_load(const cli_command *c, const cli_args *a, const char *path, wb_desc *d)
{
    wb_error err = {{0}};
    char file[4096];
    const int frc = cli_scenario_path(c->name, path, file, sizeof file);
    if (frc) return frc;
    if (wb_scenario_load(file, a->sets, a->nsets, d, &err) != WB_OK) {
        fprintf(stderr, "%s\n", err.msg);
        return EXIT_INPUT;
    }
    for (int i = 0; i < a->nsettings; ++i)
        if (wb_settings_load(a->settings[i], d, &err) != WB_OK) {
            fprintf(stderr, "walkbench %s: --settings %s\n", c->name, err.msg);
            return EXIT_INPUT;
        }
    for (int i = 0; i < a->nparams; ++i) {
        const char *v = a->params[i], *eq = strchr(v, '='), *dot = strchr(v, '.');
        char where[160], engine[64], key[64];
        snprintf(where, sizeof where, "--param %.140s", v);
        const size_t ne = dot ? (size_t)(dot - v) : 0, nk = dot && eq ? (size_t)(eq - dot - 1) : 0;
        if (!eq || !dot || dot > eq || ne == 0 || nk == 0 || ne >= sizeof engine || nk >= sizeof key) {
            fprintf(stderr, "walkbench %s: --param %s: expected ENGINE.KEY=VALUE\n", c->name, v);
            return EXIT_INPUT;
        }
        memcpy(engine, v, ne);
        engine[ne] = '\0';
        memcpy(key, dot + 1, nk);
        key[nk] = '\0';
        if (wb_desc_add_setting(d, engine, key, eq + 1, where, &err) != WB_OK) {
            fprintf(stderr, "walkbench %s: %s\n", c->name, err.msg);
            return EXIT_INPUT;
        }
    }
    if (wb_settings_check(d, &err) != WB_OK) {
        fprintf(stderr, "%s\n", err.msg);
        return EXIT_INPUT;
    }
    return 0;
}

int cli_engine_list(const cli_command *c, const cli_args *a, const wb_engine_ops **out)
{
    int ne = 0;
    out[ne++] = wb_engine_find("reference");
    for (int i = 0; i < a->nengines; ++i) {
        const wb_engine_ops *e = wb_engine_find(a->engines[i]);
        if (!e) {
            fprintf(stderr, "walkbench %s: --engines: unknown engine '%s'; 'walkbench engines' lists them\n", c->name,
                    a->engines[i]);
            return -1;
        }
        int dup = 0;
        for (int k = 0; k < ne; ++k) dup |= out[k] == e;
        if (!dup) out[ne++] = e;
    }
    return ne;
}

int cli_stability(const cli_command *c, const cli_args *a, struct wb_stability **out, int *n)
{
    *out = NULL;
    *n = 0;
    if (!a->stability) return 0;
    wb_error err = {{0}};
    if (wb_stability_load(a->stability, out, n, &err) == WB_OK) return 0;
    fprintf(stderr, "walkbench %s: --stability %s\n", c->name, err.msg);
    return EXIT_INPUT;
}

const wb_engine_ops *cli_engine(const cli_command *c, const cli_args *a)
{
    const char *name = a->engine ? a->engine : "reference";
    const wb_engine_ops *e = wb_engine_find(name);
    if (!e)
        fprintf(stderr, "walkbench %s: --engine %s: unknown engine; 'walkbench engines' lists them\n", c->name,
                name);
    return e;
}

int cli_apply_dt(const cli_command *c, const cli_args *a, const wb_engine_ops *e, wb_desc *d)
{
    if (!a->ndt) return 0;
    wb_error err = {{0}};
    if (wb_engine_set_dt(d, e, a->dt[0], "--dt", &err) != WB_OK) {
        fprintf(stderr, "walkbench %s: %s\n", c->name, err.msg);
        return EXIT_INPUT;
    }
    return 0;
}

int cli_scenarios(const cli_args *a, const char *const **paths)
{
    static const char *const tables[] = {"table1", "table2"}; /* by name: cli_scenario_path */
    if (a->npositional == 0) {
        *paths = tables;
        return 2;
    }
    *paths = (const char *const *)a->positional;
    return a->npositional;
}

int cli_jobs(const cli_args *a)
{
    if (a->jobs > 0) return (int)a->jobs;
    const long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : n > 256 ? 256 : (int)n;
}

double cli_unit_timeout(const cli_args *a, double dflt)
{
    return (a->given & O_UNIT_TIMEOUT) ? a->unit_timeout : dflt;
}

static int embedded;

void cli_set_embedded(int on) { embedded = on; }

int cli_progress_shown(void) { return !embedded && isatty(STDERR_FILENO); }

void cli_progress(void *user, double frac)
{
    (void)user;
    const int width = 40, n = (int)(frac * width + 0.5);
    fprintf(stderr, "\r[");
    for (int i = 0; i < width; ++i) fputc(i < n ? '#' : ' ', stderr);
    fprintf(stderr, "] %3.0f%%", 100.0 * frac);
    if (frac >= 1.0) fprintf(stderr, "\n");
    fflush(stderr);
}

void cli_print_json(const cJSON *j)
{
    char *text = j ? cJSON_Print(j) : NULL;
    if (text) puts(text);
    free(text);
}

int cli_print_file(const char *dir, const char *name)
{
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    char *text = NULL;
    wb_error err = {{0}};
    if (wb_read_input(path, WB_OUTPUT_MAX, "a file walkbench wrote", &text, NULL, &err) != WB_OK) {
        fprintf(stderr, "walkbench: %s\n", err.msg);
        return -1;
    }
    fputs(text, stdout);
    free(text);
    return 0;
}

int cli_exit(int rc)
{
    if (rc == WB_ERR_STOPPED) return 128 + (wb_stop_requested() ? wb_stop_requested() : SIGINT);
    return rc == WB_OK ? 0 : rc == WB_ERR_INPUT ? EXIT_INPUT : EXIT_FAIL;
}

void cli_stoppable(void) { wb_stop_install(); }

/* s quoted for a POSIX shell where it needs to be. */
static void shell_word(const char *s, FILE *f)
{
    if (*s && strspn(s, "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_./=:,+@%") == strlen(s)) {
        fputs(s, f);
        return;
    }
    fputc('\'', f);
    for (; *s; ++s) {
        if (*s == '\'') fputs("'\\''", f);
        else fputc(*s, f);
    }
    fputc('\'', f);
}

void cli_stopped(const cli_command *c, const cli_args *a, const char *msg)
{
    fprintf(stderr, "walkbench %s: %s\nwalkbench %s: to resume: walkbench", c->name, msg, c->name);
    for (int i = 0; i < a->argc; ++i) {
        fputc(' ', stderr);
        shell_word(a->argv[i], stderr);
    }
    fprintf(stderr, "%s\n", a->resume ? "" : " --resume");
}
