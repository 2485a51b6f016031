/* walkbench tests — shared helpers (test_util.h). */
#include "test_util.h"
#include "walkbench/report.h"

#include "reference/reference.h"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/wait.h>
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

int run_cli(const char *const argv[], const char *stdout_path, char *errbuf, size_t errlen)
{
    char errpath[] = "/tmp/wb_test_err_XXXXXX";
    const int fd = mkstemp(errpath);
    assert_true(fd >= 0);
    const pid_t pid = fork();
    if (pid == 0) {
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

char *slurp(const char *path, size_t *len)
{
    return wb_read_file(path, len);
}

void *create_engine(const wb_desc *d, const wb_engine_ops *e, double dt, const char *const *params, int n)
{
    static _Thread_local wb_desc held[8];
    static _Thread_local int next;
    wb_desc *dd = &held[next++ % 8]; /* outlives the engine while fewer than 8 are alive */
    *dd = *d;
    wb_error err = {{0}};
    if (dt > 0 && wb_desc_set_param(dd, e->name, "dt", dt, "test", &err) != WB_OK) goto bad;
    for (int i = 0; i + 1 < 2 * n; i += 2)
        if (wb_desc_add_setting(dd, e->name, params[i], params[i + 1], "test", &err) != WB_OK) goto bad;
    wb_params p;
    void *ctx = NULL;
    if (wb_params_resolve(e, dd, &p, &err) != WB_OK || e->create(dd, &p, &ctx, &err) != WB_OK) goto bad;
    return ctx;
bad:
    print_error("%s: %s\n", e->name, err.msg);
    fail();
    return NULL;
}

double ref_param(const char *name)
{
    const int i = wb_param_index(&wb_engine_reference, name);
    assert_true(i >= 0);
    return wb_engine_reference.params[i].def;
}
