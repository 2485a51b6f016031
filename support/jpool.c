/* walkbench — the journaled pool (jpool.h): its books, and the worker pool
 * (pool.h) as the backend of a run on one machine.
 *
 * The books are kept in the journaling process only: which parts of each
 * unit are in hand (restored from the journal, or collected), and a
 * failure to journal, which does not stop the run (its results are still
 * computed and written) but is its verdict.  A backend hands over each
 * part and each unit's end (jpool_backend.h); MPI's lives in jpool_mpi.c.
 */
#include "jpool_backend.h"

#include <cjson/cJSON.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pool.h"
#include "stop.h"

/* The pool whose units run in this process (NULL: none), for
 * wb_jpool_send: a forked worker inherits its parent's. */
static wb_jpool *sending;

int wb_jpool_under_mpi(void)
{
    /* Open MPI, MPICH/Hydra and Slurm's PMI set these in every rank */
    return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK");
}

int wb_jpool_open(wb_jpool *jp, const char *out, cJSON *plan, int resume, wb_error *err)
{
    memset(jp, 0, sizeof *jp);
    jp->journal.fd = -1;
    if (!out) {
        cJSON_Delete(plan);
        return WB_OK;
    }
    jp->open_rc = wb_journal_open(&jp->journal, out, plan, resume, err);
    jp->journaled = jp->open_rc == WB_OK;
    return jp->open_rc;
}

void wb_jpool_close(wb_jpool *jp)
{
    if (jp->journaled) wb_journal_close(&jp->journal);
    jp->journaled = 0;
}

static int parts_of(const wb_jpool_spec *s) { return s->parts > 1 ? s->parts : 1; }

static const char *parts_what(const wb_jpool_spec *s) { return s->parts_what ? s->parts_what : s->what; }

/* The next part of unit k in hand, journaled (a failure to is the
 * verdict, once the units have ended). */
static void keep(wb_jpool *jp, int k, cJSON *entry)
{
    if (jp->journaled && !jp->journal_failed && wb_journal_append(&jp->journal, entry, &jp->journal_err) != WB_OK)
        jp->journal_failed = 1;
    cJSON_Delete(entry);
    jp->got[k]++;
    jp->kept++;
}

void wb_jpool_take(wb_jpool *jp, int k, const void *msg, size_t n)
{
    const wb_jpool_spec *s = jp->spec;
    if (!s->message || k < 0 || k >= s->units || jp->got[k] >= parts_of(s)) return;
    cJSON *entry = s->message(s->user, k, jp->got[k], msg, n);
    if (entry) keep(jp, k, entry);
}

/* Part `part` of unit k without a result, and why: the caller's, not
 * journaled. */
static void lose(wb_jpool *jp, int k, int part, const char *why)
{
    const wb_jpool_spec *s = jp->spec;
    s->lost(s->user, k, part, why);
    if (jp->lost++ == 0) {
        char name[160] = "";
        if (s->name) s->name(s->user, k, part, name, sizeof name);
        else snprintf(name, sizeof name, "%s %d", parts_what(s), k);
        snprintf(jp->first_lost, sizeof jp->first_lost, "%.150s: %.140s", name, why);
    }
}

void wb_jpool_finish(wb_jpool *jp, int k, const char *path, const wb_pool_end *end)
{
    const wb_jpool_spec *s = jp->spec;
    if (k < 0 || k >= s->units) return;
    char why[200];
    wb_pool_why(end, why, sizeof why);
    if (s->collect && jp->got[k] == 0) {
        cJSON *entry = end->ok ? s->collect(s->user, k, path) : NULL;
        if (entry) keep(jp, k, entry);
        else lose(jp, k, 0, why);
        return;
    }
    /* a unit of messages: the part it was on, then those it never reached */
    for (int part = jp->got[k]; part < parts_of(s); ++part) {
        char later[300];
        snprintf(later, sizeof later, "not reached: its worker ended earlier (%.200s)", why);
        lose(jp, k, part, part == jp->got[k] ? why : later);
    }
}

/* The journaled parts back into the caller's results, in order. */
static int restore(wb_jpool *jp, wb_error *err)
{
    const wb_jpool_spec *s = jp->spec;
    const cJSON *u;
    int line = 0;
    cJSON_ArrayForEach(u, jp->journal.done)
    {
        line++;
        int part = -1;
        const int k = s->locate(s->user, u, &part);
        if (k < 0 || k >= s->units || part != jp->got[k] || part >= parts_of(s) || s->restore(s->user, k, part, u) != 0)
            return wb_fail(err, WB_ERR_INPUT, "%s/journal.jsonl: line %d is not %s", jp->journal.dir, line, s->line_is);
        jp->got[k]++;
        jp->kept++;
    }
    return WB_OK;
}

int wb_jpool_verdict(wb_jpool *jp, int rc, wb_error *err)
{
    const wb_jpool_spec *s = jp->spec;
    const int total = s->units * parts_of(s);
    const int sig = wb_stop_requested() ? wb_stop_requested() : jp->stopped_by;
    if (jp->journal_failed) return wb_fail(err, WB_ERR_IO, "%s", jp->journal_err.msg);
    if (rc != WB_OK && rc != WB_ERR_STOPPED) return rc;
    if (jp->kept == total) return WB_OK; /* a stop that came with the last part did */
    if (!sig && jp->kept + jp->lost == total)
        return wb_fail(err, WB_ERR_LOST, "%d of %d %s have no result (a failure of walkbench or of this machine, "
                       "not of the walker: the first, %s)%s", jp->lost, total, parts_what(s), jp->first_lost,
                       jp->journaled ? "; --resume computes them again" : "");
    if (sig && jp->journaled)
        return wb_fail(err, WB_ERR_STOPPED, "stopped by %s: %d of %d %s are kept in %s", wb_stop_name(sig), jp->kept,
                       total, parts_what(s), jp->journal.dir);
    if (sig)
        return wb_fail(err, WB_ERR_STOPPED, "stopped by %s: %d of %d %s were done, none kept (no --out)",
                       wb_stop_name(sig), jp->kept, total, parts_what(s));
    return wb_fail(err, WB_ERR_IO, "%d of %d %s are missing", total - jp->kept, total, parts_what(s));
}

/* ---- on the worker pool: its job j is the j-th unit not whole, todo[j] ----------- */

typedef struct forked {
    wb_jpool *jp;
    const int *todo;
} forked;

static int forked_work(void *user, int j, const char *path)
{
    const forked *f = user;
    const wb_jpool_spec *s = f->jp->spec;
    const int k = f->todo[j];
    return s->work(s->user, k, f->jp->got[k], path);
}

static void forked_message(void *user, int j, const void *msg, size_t n)
{
    const forked *f = user;
    wb_jpool_take(f->jp, f->todo[j], msg, n);
}

static void forked_collect(void *user, int j, const char *path, const wb_pool_end *end)
{
    const forked *f = user;
    wb_jpool_finish(f->jp, f->todo[j], path, end);
}

static int run_forked(wb_jpool *jp, wb_error *err)
{
    const wb_jpool_spec *s = jp->spec;
    int *todo = calloc((size_t)s->units + 1, sizeof *todo), ntodo = 0;
    if (!todo) return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    for (int k = 0; k < s->units; ++k)
        if (jp->got[k] < parts_of(s)) todo[ntodo++] = k;
    forked f = {jp, todo};
    const wb_pool_spec ps = {.n = ntodo, .workers = s->workers, .tmpdir_parent = s->tmpdir_parent,
                             .progress = s->progress, .what = s->what, .work = forked_work,
                             .collect = forked_collect, .message = s->message ? forked_message : NULL, .user = &f,
                             .timeout = s->timeout};
    const int rc = ntodo ? wb_pool_run(&ps, err) : WB_OK;
    free(todo);
    return rc;
}

int wb_jpool_run(wb_jpool *jp, const wb_jpool_spec *spec, wb_error *err)
{
    jp->spec = spec;
    jp->kept = jp->lost = jp->journal_failed = jp->stopped_by = 0;
    jp->first_lost[0] = 0;
    jp->got = calloc((size_t)spec->units + 1, sizeof *jp->got);
    int rc = jp->open_rc;
    if (rc == WB_OK && !jp->got) rc = wb_fail(err, WB_ERR_NOMEM, "out of memory");
    if (rc == WB_OK && jp->journaled) rc = restore(jp, err);
    wb_jpool *const outer = sending; /* a pool run by a unit of another */
    sending = jp;
    if (spec->ranks > 1) rc = wb_jpool_mpi_run(jp, rc, err);
    else if (rc == WB_OK) rc = wb_jpool_verdict(jp, run_forked(jp, err), err);
    sending = outer;
    free(jp->got);
    jp->got = NULL;
    return rc;
}

int wb_jpool_send(const void *msg, size_t n)
{
    if (sending && sending->send) return sending->send(sending, msg, n);
    return wb_pool_send(msg, n);
}
