/* walkbench tests — shared helpers (test_util.h). */
#include "test_util.h"
#include "walkbench/report.h"

#include <cjson/cJSON.h>
#include <string.h>

#include "walkbench/reference.h"

#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

wb_desc load_scenario(const char *name, const char *const *sets, int n)
{
    char path[1024];
    snprintf(path, sizeof path, "%s/%s", WB_SCENARIO_DIR, name);
    wb_desc d;
    wb_error err = {{0}};
    if (wb_scenario_load(path, sets, n, &d, &err) != WB_OK) {
        print_error("%s\n", err.msg);
        fail();
    }
    return d;
}

static wb_result run_with(const wb_desc *d, const wb_engine_ops *e, double dt, double T,
                          wb_sample_fn fn, void *user, int past_falls)
{
    wb_run_opts ro = wb_run_opts_default();
    ro.time = T;
    ro.on_sample = fn;
    ro.user = user;
    ro.past_falls = past_falls;
    wb_result r;
    wb_error err = {{0}};
    wb_desc dd = *d;
    if (dt > 0 && wb_desc_set_param(&dd, e->name, "dt", dt, "test", &err) != WB_OK) {
        print_error("%s\n", err.msg);
        fail();
    }
    if (wb_run(&dd, e, &ro, &r, &err) != WB_OK) {
        print_error("%s\n", err.msg);
        fail();
    }
    return r;
}

wb_result run_engine(const wb_desc *d, const wb_engine_ops *e, double dt, double T,
                     wb_sample_fn fn, void *user)
{
    return run_with(d, e, dt, T, fn, user, 0);
}

typedef struct energy_watch {
    const wb_desc *d;
    double E0, worst;
    int n;
} energy_watch;

static void watch_energy(void *user, const wb_sample *s)
{
    energy_watch *w = user;
    const wb_roles r = {.role = {s->role[0], s->role[1]}};
    const double E = wb_total_energy(w->d, &r, s->q, s->qd);
    if (w->n++ == 0) w->E0 = E;
    w->worst = fmax(w->worst, fabs(E - w->E0));
}

double energy_excursion(const wb_desc *d, const wb_engine_ops *e, double dt, double T, double *E0)
{
    energy_watch w = {d, 0, 0, 0};
    wb_result r = run_with(d, e, dt, T, watch_energy, &w, 1);
    assert_false(r.diverged);
    assert_true(r.sim_time >= T - 1e-9);
    assert_true(w.n > 100);
    wb_result_free(&r);
    if (E0) *E0 = w.E0;
    return w.worst;
}

#ifndef WB_CLI_PATH /* a build without the tools (WALKBENCH_TOOLS=OFF) registers no test that runs it */
#define WB_CLI_PATH "/nonexistent/walkbench (WALKBENCH_TOOLS=OFF)"
#endif

double wall_seconds(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int run_cli(const char *const argv[], const char *stdout_path, char *errbuf, size_t errlen)
{
    return run_cli_within(argv, stdout_path, errbuf, errlen, 0);
}

int run_cli_within(const char *const argv[], const char *stdout_path, char *errbuf, size_t errlen, int seconds)
{
    char errpath[] = "/tmp/wb_test_err_XXXXXX";
    const int fd = mkstemp(errpath);
    assert_true(fd >= 0);
    const pid_t pid = fork();
    if (pid == 0) {
        if (seconds > 0) {
            alarm((unsigned)seconds); /* kept across exec: SIGALRM ends it */
#if !defined(__SANITIZE_ADDRESS__)
            /* and a command that reads without end stops at 1 GiB (not
             * under AddressSanitizer, whose shadow memory is larger) */
            const struct rlimit as = {(rlim_t)1 << 30, (rlim_t)1 << 30};
            setrlimit(RLIMIT_AS, &as);
#endif
        }
        dup2(fd, 2);
        const int out = open(stdout_path ? stdout_path : "/dev/null", O_WRONLY | O_CREAT | O_TRUNC, 0644);
        dup2(out, 1);
        execv(WB_CLI_PATH, (char *const *)argv);
        _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    if (errbuf && errlen) {
        FILE *f = fdopen(fd, "r");
        rewind(f);
        const size_t n = fread(errbuf, 1, errlen - 1, f);
        errbuf[n] = '\0';
        fclose(f);
    } else {
        close(fd);
    }
    unlink(errpath);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

cJSON *read_json(const char *path)
{
    char *text = wb_read_file(path, NULL);
    if (!text) fail_msg("%s: cannot be read", path);
    cJSON *j = cJSON_Parse(text);
    free(text);
    if (!j) fail_msg("%s: not JSON", path);
    return j;
}

cJSON *cli_json(const char *const argv[])
{
    char out[] = "/tmp/wb_test_json_XXXXXX";
    const int fd = mkstemp(out);
    assert_true(fd >= 0);
    close(fd);
    char err[4096];
    const int rc = run_cli(argv, out, err, sizeof err);
    if (rc != 0) {
        unlink(out);
        fail_msg("walkbench %s: exit status %d: %s", argv[1], rc, err);
    }
    cJSON *j = read_json(out);
    unlink(out);
    return j;
}

double rel_diff(double a, double b)
{
    return fabs(a - b) / fabs(b);
}

void agrees_with_reference(const wb_engine_ops *e)
{
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_result ref = run_engine(&d, &wb_engine_reference, 0, 10.0, NULL, NULL);
    wb_result r = run_engine(&d, e, 0, 10.0, NULL, NULL);
    assert_false(r.fell);
    assert_false(r.diverged);
    print_message("%s against the reference: L %+.3f %%, T %+.3f %%, peak N %+.3f %%\n", e->name,
                  100 * (r.summary.step_length / ref.summary.step_length - 1),
                  100 * (r.summary.step_period / ref.summary.step_period - 1),
                  100 * (r.summary.peak_normal / ref.summary.peak_normal - 1));
    assert_true(rel_diff(r.summary.step_length, ref.summary.step_length) < 0.01);
    assert_true(rel_diff(r.summary.step_period, ref.summary.step_period) < 0.01);
    assert_true(rel_diff(r.summary.peak_normal, ref.summary.peak_normal) < 0.05);
    wb_result_free(&ref);
    wb_result_free(&r);
}

void fixed_spring_documented_failure(const wb_engine_ops *e)
{
    const wb_desc d = load_scenario("table1.ini", NULL, 0);
    wb_result ref = run_engine(&d, &wb_engine_reference, 0, 10.0, NULL, NULL);
    wb_result fx = run_engine(&d, e, 0, 10.0, NULL, NULL);
    print_message("%s: L %.6f T %.6f N %.2f (reference %.6f %.6f %.2f)\n", e->name, fx.summary.step_length,
                  fx.summary.step_period, fx.summary.peak_normal, ref.summary.step_length, ref.summary.step_period,
                  ref.summary.peak_normal);
    assert_false(fx.fell);
    assert_false(fx.diverged);
    assert_true(fx.summary.peak_normal < 0.7 * ref.summary.peak_normal);
    assert_true(rel_diff(fx.summary.step_length, ref.summary.step_length) > 0.01);
    wb_result_free(&ref);
    wb_result_free(&fx);
}

wb_engine create_engine(const wb_desc *d, const wb_engine_ops *e, double dt, const char *const *params, int n)
{
    wb_desc dd = *d; /* the engine copies what it needs */
    wb_error err = {{0}};
    wb_engine eng;
    memset(&eng, 0, sizeof eng);
    if (dt > 0 && wb_desc_set_param(&dd, e->name, "dt", dt, "test", &err) != WB_OK) goto bad;
    for (int i = 0; i + 1 < 2 * n; i += 2)
        if (wb_desc_add_setting(&dd, e->name, params[i], params[i + 1], "test", &err) != WB_OK) goto bad;
    if (wb_engine_create(e, &dd, NULL, &eng, &err) != WB_OK) goto bad;
    return eng;
bad:
    print_error("%s: %s\n", e->name, err.msg);
    fail();
    return eng;
}

void step_engine(wb_engine *eng, const wb_roles *roles, double t_stop, wb_located *ev)
{
    wb_located here;
    wb_error err = {{0}};
    if (wb_engine_advance(eng, roles, t_stop, ev ? ev : &here, &err) != WB_OK)
        fail_msg("%s: advance failed: %s", eng->ops->name, err.msg);
}

void engine_state(const wb_engine *eng, double *t, double q[4], double qd[4])
{
    wb_error err = {{0}};
    if (wb_engine_state(eng, t, q, qd, &err) != WB_OK) fail_msg("%s: state failed: %s", eng->ops->name, err.msg);
}

void engine_forces(const wb_engine *eng, const wb_roles *roles, wb_foot_force F[2])
{
    wb_error err = {{0}};
    if (wb_engine_forces(eng, roles, F, &err) != WB_OK) fail_msg("%s: forces failed: %s", eng->ops->name, err.msg);
}

double step_forces(wb_engine *eng, const wb_roles *roles, wb_foot_force F[2])
{
    double t, q[4], qd[4];
    step_engine(eng, roles, 1e9, NULL);
    engine_state(eng, &t, q, qd);
    engine_forces(eng, roles, F);
    return t;
}

double ref_param(const char *name)
{
    const int i = wb_param_index(&wb_engine_reference, name);
    assert_true(i >= 0);
    return wb_engine_reference.params[i].def;
}

int lines_in(const char *dir, const char *name)
{
    char path[4200];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    char *t = wb_read_file(path, NULL);
    int n = 0;
    for (char *p = t; p && *p; ++p) n += *p == '\n';
    free(t);
    return n;
}

void remove_tree(const char *dir)
{
    char cmd[4200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

cJSON *anim_data(const char *html, int nth)
{
    static const char open[] = "<script type=\"application/json\" class=\"wb-anim-data\">";
    const char *p = html;
    for (int i = 0; p && i <= nth; ++i) {
        p = strstr(p, open);
        if (p) p += strlen(open);
    }
    if (!p) fail_msg("animation %d not found", nth);
    const char *end = strstr(p, "</script>");
    assert_non_null(end);
    cJSON *j = cJSON_ParseWithLength(p, (size_t)(end - p));
    assert_non_null(j);
    return j;
}

/* Column `key` of track t at frame i. */
static double frame_value(const cJSON *t, const char *key, int i)
{
    const cJSON *v = cJSON_GetArrayItem(cJSON_GetObjectItem(t, key), i);
    if (!cJSON_IsNumber(v)) fail_msg("%s[%d] is not a number", key, i);
    return v->valuedouble;
}

int anim_matches_csv(const cJSON *anim, const char *name, const char *csv_path)
{
    const cJSON *t = NULL, *it;
    cJSON_ArrayForEach(it, cJSON_GetObjectItem(anim, "tracks"))
        if (!strcmp(cJSON_GetObjectItem(it, "name")->valuestring, name)) t = it;
    if (!t) fail_msg("no track %s", name);
    const int fps = cJSON_GetObjectItem(anim, "fps")->valueint, n = cJSON_GetArraySize(cJSON_GetObjectItem(t, "t"));
    /* the frame's keys, the CSV's columns, the decimals printed */
    static const struct { const char *key; int col, decimals; } COLS[] = {
        {"t", 0, 6}, {"x0", 1, 5}, {"y0", 2, 5}, {"th1", 3, 5}, {"th2", 4, 5},
        {"N1", 9, 3}, {"f1", 10, 3}, {"N2", 11, 3}, {"f2", 12, 3}};
    FILE *f = fopen(csv_path, "r");
    assert_non_null(f);
    static char line[4096];
    assert_non_null(fgets(line, sizeof line, f)); /* the header */
    int i = 0;
    double last = -INFINITY;
    while (fgets(line, sizeof line, f)) {
        double v[13];
        char *p = line;
        for (int c = 0; c < 13; ++c) {
            v[c] = strtod(p, &p);
            p++; /* the comma */
        }
        if (!strstr(line, ",none,")) continue; /* an event's sample */
        const double k = floor(v[0] * fps + 1e-6);
        if (k <= last) continue; /* not the first of its frame */
        last = k;
        if (i == n) fail_msg("%s: the row at t = %.9g has no frame", name, v[0]);
        for (size_t c = 0; c < sizeof COLS / sizeof COLS[0]; ++c) {
            const double tol = 0.5 * pow(10, -COLS[c].decimals) * (1 + 1e-9) + 1e-12 * fabs(v[COLS[c].col]);
            const double got = frame_value(t, COLS[c].key, i);
            if (!(fabs(got - v[COLS[c].col]) <= tol))
                fail_msg("%s frame %d (t = %.9g): %s = %.9g, trajectory.csv %.17g", name, i, v[0], COLS[c].key,
                         got, v[COLS[c].col]);
        }
        i++;
    }
    fclose(f);
    if (i != n) fail_msg("%s: %d frames, %d in trajectory.csv", name, n, i);
    return n;
}

/* The value of the attribute or reference whose text starts at s, up to
 * its closing quote or parenthesis. */
static size_t token_len(const char *s)
{
    return strcspn(s, "\"')");
}

static int by_string(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Whether line [s, e) starts (after blanks) with '|'. */
static int pipe_line(const char *s, const char *e)
{
    while (s < e && (*s == ' ' || *s == '\t')) ++s;
    return s < e && *s == '|';
}

int html_problems(const char *html, char *why, size_t n)
{
    int problems = 0;
    why[0] = '\0';
#define PROBLEM(...)                                                                   \
    do {                                                                               \
        if (!problems++) snprintf(why, n, __VA_ARGS__);                                \
    } while (0)
    /* every id="X", then every reference href="#X" or url(#X) */
    size_t nid = 0, cap = 0;
    char **ids = NULL;
    for (const char *s = html; (s = strstr(s, "id=\"")); s += 4) {
        if (s == html || !strchr(" \t\n", s[-1])) continue;
        if (nid == cap) {
            cap = cap ? 2 * cap : 256;
            ids = realloc(ids, cap * sizeof *ids);
        }
        ids[nid++] = strndup(s + 4, token_len(s + 4));
    }
    if (nid) qsort(ids, nid, sizeof *ids, by_string);
    for (size_t i = 1; i < nid; ++i)
        if (!strcmp(ids[i], ids[i - 1])) PROBLEM("id \"%s\" defined more than once", ids[i]);
    static const char *const refs[] = {"href=\"#", "url(#"};
    for (size_t r = 0; r < 2; ++r)
        for (const char *s = html; (s = strstr(s, refs[r])); s += strlen(refs[r])) {
            char *id = strndup(s + strlen(refs[r]), token_len(s + strlen(refs[r])));
            if (!nid || !bsearch(&id, ids, nid, sizeof *ids, by_string)) PROBLEM("reference to no id: #%s", id);
            free(id);
        }
    for (size_t i = 0; i < nid; ++i) free(ids[i]);
    free(ids);
    /* no Markdown table left as text: no line starting with '|' outside
     * <pre> and <code> */
    int pre = 0, code = 0;
    for (const char *s = html; *s;) {
        const char *e = strchr(s, '\n');
        if (!e) e = s + strlen(s);
        if (!pre && !code && pipe_line(s, e)) PROBLEM("unrendered table line: %.60s", s);
        for (const char *t = s; t < e; ++t) {
            if (*t != '<') continue;
            if (!strncmp(t, "<pre", 4)) pre++;
            else if (!strncmp(t, "</pre>", 6)) pre--;
            else if (!strncmp(t, "<code", 5)) code++;
            else if (!strncmp(t, "</code>", 7)) code--;
        }
        s = *e ? e + 1 : e;
    }
#undef PROBLEM
    return problems;
}

void assert_html_renders(const char *path)
{
    char *html = wb_read_file(path, NULL);
    if (!html) fail_msg("%s: cannot read", path);
    char why[300];
    const int n = html_problems(html, why, sizeof why);
    free(html);
    if (n) fail_msg("%s: %d problem(s), the first: %s", path, n, why);
}
