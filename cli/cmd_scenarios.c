/* walkbench scenarios — the installed scenarios, by name (scenarios.h). */
#include <cjson/cJSON.h>
#include <dirent.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_common.h"
#include "commands.h"
#include "scenarios.h"
#include "walkbench/report.h"

/* The first line of the file's leading comment (';' or '#'), trimmed; the
 * reason it cannot be read (wb_read_input's rule) instead. */
static void description(const char *path, char *out, size_t n)
{
    out[0] = '\0';
    char *text = NULL;
    wb_error err = {{0}};
    if (wb_read_input(path, WB_INPUT_MAX, "a scenario", &text, NULL, &err) != WB_OK) {
        snprintf(out, n, "(%.400s)", err.msg);
        return;
    }
    const char *s = text + strspn(text, " \t\r\n");
    if (*s == ';' || *s == '#') {
        s += 1 + strspn(s + 1, " \t");
        snprintf(out, n, "%.*s", (int)strcspn(s, "\r\n"), s);
    }
    free(text);
}

static int ini_file(const struct dirent *e)
{
    const size_t n = strlen(e->d_name);
    return n > 4 && !strcmp(e->d_name + n - 4, ".ini");
}

static int run_scenarios(const cli_command *c, cli_args *a)
{
    (void)c;
    const char *dir = cli_scenario_dir();
    if (!dir) {
        fprintf(stderr, "walkbench scenarios: no installed scenarios were found\n");
        return EXIT_FAIL;
    }
    struct dirent **list = NULL;
    const int n = scandir(dir, &list, ini_file, alphasort);
    if (n < 0) {
        fprintf(stderr, "walkbench scenarios: cannot read %s\n", dir);
        return EXIT_FAIL;
    }
    cJSON *arr = a->json ? cJSON_CreateArray() : NULL;
    for (int i = 0; i < n; ++i) {
        char path[PATH_MAX + 400], name[256], desc[512];
        snprintf(path, sizeof path, "%s/%s", dir, list[i]->d_name);
        snprintf(name, sizeof name, "%.*s", (int)(strlen(list[i]->d_name) - 4), list[i]->d_name);
        description(path, desc, sizeof desc);
        if (arr) {
            cJSON *o = cJSON_CreateObject();
            cJSON_AddStringToObject(o, "name", name);
            cJSON_AddStringToObject(o, "path", path);
            cJSON_AddStringToObject(o, "description", desc);
            cJSON_AddItemToArray(arr, o);
        } else {
            printf("%-10s %s\n%-10s %s\n", name, path, "", desc);
        }
        free(list[i]);
    }
    free(list);
    cli_print_json(arr);
    cJSON_Delete(arr);
    return 0;
}

const cli_command cli_cmd_scenarios = {
    .name = "scenarios",
    .synopsis = "",
    .about = "Lists the installed scenarios: each one's name (what 'walkbench run NAME' takes), its file and\n"
             "the first line of its leading comment.  A SCENARIO argument of any command is a file as given,\n"
             "or else one of these by name (table1 or table1.ini).  They are in DIR/share/walkbench/scenarios\n"
             "for DIR/bin/walkbench, and in the source tree's scenarios/ for a binary in its build tree.\n"
             "--json prints them as a JSON array of {name, path, description}.\n",
    .options = O_JSON,
    .run = run_scenarios,
};
