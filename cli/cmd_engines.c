/* walkbench engines, walkbench keys — what is built in, and what a scenario holds. */
#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_common.h"
#include "commands.h"
#include "engines.h"
#include "walkbench/report.h"
#include "walkbench/scenario.h"

static cJSON *engines_json(void)
{
    cJSON *arr = cJSON_CreateArray();
    for (int i = 0; wb_engine_at(i); ++i) cJSON_AddItemToArray(arr, wb_engine_json(wb_engine_at(i)));
    return arr;
}

static int run_engines(const cli_command *c, cli_args *a)
{
    (void)c;
    if (a->json) {
        cJSON *j = engines_json();
        cli_print_json(j);
        cJSON_Delete(j);
        return 0;
    }
    for (int i = 0; wb_engine_at(i); ++i) {
        const wb_engine_ops *e = wb_engine_at(i);
        printf("%s — %s (%s %s): %s\n", e->name, wb_engine_mode_name(e->mode), e->library, e->version, e->summary);
        for (int k = 0; k < e->nparams; ++k) {
            const wb_param_def *p = &e->params[k];
            char def[32], range[128], key[64];
            wb_param_format(p, p->def, def, sizeof def);
            wb_param_range_text(p, range, sizeof range);
            snprintf(key, sizeof key, "%s.%s", e->name, p->name);
            printf("    %-30s [%s] default %s, %s: %s", key, p->unit, def, range, p->help);
            if (p->flags & WB_PARAM_FIT)
                printf(" (calibrated within %g..%g%s)", p->fit_lo, p->fit_hi, p->flags & WB_PARAM_LOG ? ", log" : "");
            printf("\n");
        }
    }
    printf("\nSet a parameter with --param ENGINE.KEY=VALUE, or in a scenario file:\n"
           "  [engine.ENGINE]\n  KEY = VALUE\n");
    return 0;
}

static int run_keys(const cli_command *c, cli_args *a)
{
    (void)c;
    (void)a;
    wb_scenario_print_keys(stdout);
    return 0;
}

const cli_command cli_cmd_engines = {
    .name = "engines",
    .synopsis = "",
    .about = "Lists every engine and mode built into this binary: its kind of contact (reference, forced,\n"
             "implicit, native, native-fixed, default), its library and version, and its parameters with\n"
             "unit, default, range and meaning.  --json prints the same as JSON.\n",
    .options = O_JSON,
    .run = run_engines,
};

const cli_command cli_cmd_keys = {
    .name = "keys",
    .synopsis = "",
    .about = "Lists every scenario section and key with its unit.\n",
    .options = 0,
    .run = run_keys,
};

static int run_dump(const cli_command *c, cli_args *a)
{
    if (a->npositional != 1) {
        fprintf(stderr, "walkbench dump: expected one SCENARIO (see 'walkbench dump --help')\n");
        return EXIT_INPUT;
    }
    wb_desc d;
    const int rc = cli_load(c, a, a->positional[0], &d);
    if (rc) return rc;
    wb_scenario_dump(stdout, &d); /* a write that failed: main says so, with the reason, and exits 1 */
    return 0;
}

const cli_command cli_cmd_dump = {
    .name = "dump",
    .synopsis = "SCENARIO",
    .about = "Prints the full description SCENARIO gives (with --set and --param applied) as a scenario file:\n"
             "every section and key, engine settings as [engine.NAME] sections.  It loads back to the same\n"
             "description.\n",
    .options = O_SET | O_PARAM | O_SETTINGS,
    .run = run_dump,
};
