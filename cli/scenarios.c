/* walkbench — where the scenarios are (scenarios.h).
 *
 * A scenario argument is a file as given, or else the name of one of the
 * data directory's scenarios ("table1" or "table1.ini").  The data
 * directory is found from the executable: DIR/bin/walkbench reads
 * DIR/share/walkbench/scenarios (WB_DATA_FROM_BIN, from the install
 * layout), and a binary in its build tree, which has none, reads the link
 * to its source tree's scenarios/ that CMake makes beside it
 * (WB_BUILD_SCENARIO_LINK).  So every command works from any directory,
 * installed or built, and the installed binary names no source tree.
 */
#include "scenarios.h"

#include <dirent.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static int is_dir(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISDIR(st.st_mode);
}

static int is_file(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0 && S_ISREG(st.st_mode);
}

static char data_dir[PATH_MAX + 64]; /* cli_scenario_dir's, once found */
static int data_dir_done;

void cli_scenario_dir_use(const char *path)
{
    if (!is_dir(path) || !realpath(path, data_dir)) data_dir[0] = '\0';
    data_dir_done = 1;
}

const char *cli_scenario_dir(void)
{
    if (data_dir_done) return data_dir[0] ? data_dir : NULL;
    data_dir_done = 1;
    static const char *const from_exe[] = {WB_DATA_FROM_BIN "/scenarios", WB_BUILD_SCENARIO_LINK};
    char exe[PATH_MAX];
    const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        exe[n] = '\0';
        char *slash = strrchr(exe, '/');
        if (slash) *slash = '\0';
        for (size_t i = 0; i < sizeof from_exe / sizeof *from_exe; ++i) {
            char path[PATH_MAX + 64];
            snprintf(path, sizeof path, "%s/%s", exe, from_exe[i]);
            if (is_dir(path) && realpath(path, data_dir)) return data_dir;
        }
    }
    data_dir[0] = '\0';
    return NULL;
}

int cli_scenario_path(const char *c, const char *arg, char *buf, size_t n)
{
    snprintf(buf, n, "%s", arg);
    if (is_file(arg) || strchr(arg, '/')) return 0; /* a path: as given (its loader says why not) */
    const char *dir = cli_scenario_dir();
    if (dir) {
        static const char *const forms[] = {"%s/%s", "%s/%s.ini"};
        for (int i = 0; i < 2; ++i) {
            snprintf(buf, n, forms[i], dir, arg);
            if (is_file(buf)) return 0;
        }
        fprintf(stderr, "walkbench %s: no scenario '%s': not a file here, nor among the scenarios in %s "
                "('walkbench scenarios' lists them)\n", c, arg, dir);
    } else {
        fprintf(stderr, "walkbench %s: no scenario '%s': not a file, and no installed scenarios were found\n", c,
                arg);
    }
    return EXIT_INPUT;
}

static int json_file(const struct dirent *e)
{
    const size_t n = strlen(e->d_name);
    return n > 5 && !strcmp(e->d_name + n - 5, ".json");
}

int cli_calibrations(const cli_args *a, const char **paths, int max)
{
    if (a->ncalibrated) {
        int n = 0;
        for (int i = 0; i < a->ncalibrated && n < max; ++i)
            if (strcmp(a->calibrated[i], "none") != 0) paths[n++] = a->calibrated[i];
        return n;
    }
    static char found[CLI_MAX_LIST][2 * PATH_MAX + 64];
    const char *dir = cli_scenario_dir();
    if (!dir) return 0;
    char sub[PATH_MAX + 128];
    snprintf(sub, sizeof sub, "%s/calibrated", dir);
    struct dirent **list = NULL;
    const int m = scandir(sub, &list, json_file, alphasort);
    int n = 0;
    for (int i = 0; i < m; ++i) {
        if (n < max && n < CLI_MAX_LIST) {
            snprintf(found[n], sizeof found[n], "%s/%s", sub, list[i]->d_name);
            paths[n] = found[n];
            n++;
        }
        free(list[i]);
    }
    free(list);
    return n;
}
