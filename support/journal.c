/* walkbench — the plan and the journal of finished work (journal.h). */
#include "journal.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <unistd.h>

#include "stop.h"
#include "walkbench/report.h"
#include "walkbench/scenario.h"

#ifndef WALKBENCH_VERSION
#define WALKBENCH_VERSION "unknown"
#endif

/* ---- numbers that read back exactly ------------------------------------------ */

/* v as a JSON item that parses back to the same double: in the fewest of
 * 15, 16 or 17 significant digits that do (0.1 as 0.1, not
 * 0.10000000000000001). */
static cJSON *exact(double v)
{
    if (isnan(v)) return cJSON_CreateNull();
    if (isinf(v)) return cJSON_CreateString(v > 0 ? "inf" : "-inf");
    char b[40];
    for (int digits = 15; digits <= 17; ++digits) {
        snprintf(b, sizeof b, "%.*g", digits, v);
        if (strtod(b, NULL) == v) break;
    }
    return cJSON_CreateRaw(b);
}

static double exact_value(const cJSON *it)
{
    if (cJSON_IsNumber(it)) return it->valuedouble;
    if (cJSON_IsString(it) && !strcmp(it->valuestring, "inf")) return INFINITY;
    if (cJSON_IsString(it) && !strcmp(it->valuestring, "-inf")) return -INFINITY;
    return NAN;
}

void wb_json_put(cJSON *o, const char *key, double v) { cJSON_AddItemToObject(o, key, exact(v)); }

void wb_json_put_array(cJSON *o, const char *key, const double *v, int n)
{
    cJSON *a = cJSON_AddArrayToObject(o, key);
    for (int i = 0; a && i < n; ++i) cJSON_AddItemToArray(a, exact(v[i]));
}

void wb_json_put_ints(cJSON *o, const char *key, const int *v, int n)
{
    cJSON *a = cJSON_AddArrayToObject(o, key);
    for (int i = 0; a && i < n; ++i) cJSON_AddItemToArray(a, cJSON_CreateNumber(v[i]));
}

double wb_json_get(const cJSON *o, const char *key) { return exact_value(cJSON_GetObjectItemCaseSensitive(o, key)); }

int wb_json_get_array(const cJSON *o, const char *key, double *v, int max)
{
    int n = 0;
    const cJSON *it;
    cJSON_ArrayForEach(it, cJSON_GetObjectItemCaseSensitive(o, key))
    {
        if (n == max) break;
        v[n++] = exact_value(it);
    }
    return n;
}

int wb_json_get_ints(const cJSON *o, const char *key, int *v, int max)
{
    int n = 0;
    const cJSON *it;
    cJSON_ArrayForEach(it, cJSON_GetObjectItemCaseSensitive(o, key))
    {
        if (n == max) break;
        v[n++] = cJSON_IsNumber(it) ? it->valueint : 0;
    }
    return n;
}

int wb_json_get_int(const cJSON *o, const char *key, int def)
{
    const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, key);
    return cJSON_IsNumber(it) ? it->valueint : cJSON_IsBool(it) ? cJSON_IsTrue(it) : def;
}

void wb_json_get_text(const cJSON *o, const char *key, char *buf, size_t len)
{
    const cJSON *it = cJSON_GetObjectItemCaseSensitive(o, key);
    snprintf(buf, len, "%s", cJSON_IsString(it) ? it->valuestring : "");
}

/* ---- the plan ------------------------------------------------------------------ */

cJSON *wb_journal_scenario(const wb_desc *d)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddItemToObject(o, "description", wb_desc_json(d));
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (f) {
        wb_scenario_dump(f, d);
        fclose(f);
    }
    cJSON_AddStringToObject(o, "file", text ? text : "");
    free(text);
    return o;
}

cJSON *wb_journal_engine(const wb_engine_ops *e, const wb_desc *d)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "name", e->name);
    cJSON_AddStringToObject(o, "mode", wb_engine_mode_name(e->mode));
    cJSON_AddStringToObject(o, "library", e->library);
    cJSON_AddStringToObject(o, "library_version", e->version);
    wb_params p;
    wb_error err = {{0}};
    if (wb_params_resolve(e, d, &p, &err) != WB_OK) {
        cJSON_AddStringToObject(o, "params", err.msg);
        return o;
    }
    cJSON *params = cJSON_AddObjectToObject(o, "params");
    for (int i = 0; params && i < e->nparams; ++i) {
        char text[64] = "derived";
        if (!isnan(p.v[i])) wb_param_format(&e->params[i], p.v[i], text, sizeof text);
        cJSON_AddStringToObject(params, e->params[i].name, text);
    }
    return o;
}

/* The value of it, short, for a message. */
static void shown(const cJSON *it, char *buf, size_t len)
{
    char *s = it ? cJSON_PrintUnformatted(it) : NULL;
    snprintf(buf, len, "%s", s ? s : "nothing"); /* cut to len - 1: more than 60 is "differs" */
    free(s);
}

static int same_scalar(const cJSON *a, const cJSON *b)
{
    if ((a->type & 0xFF) != (b->type & 0xFF)) return 0;
    if (cJSON_IsNumber(a)) return a->valuedouble == b->valuedouble;
    if (cJSON_IsString(a)) return !strcmp(a->valuestring, b->valuestring);
    return 1;
}

/* Appends to msg (of len) the first differences between the recorded
 * plan was and this one now, at path; *count of them so far. */
static void differences(const cJSON *was, const cJSON *now, const char *path, char *msg, size_t len, int *count)
{
    enum { MAX_SHOWN = 3 };
    if (*count > MAX_SHOWN) return;
    char a[64], b[64], sub[512];
    const int composite = (cJSON_IsObject(was) && cJSON_IsObject(now)) || (cJSON_IsArray(was) && cJSON_IsArray(now));
    if (!was || !now || (!composite && !same_scalar(was, now)) ||
        (cJSON_IsArray(was) && cJSON_GetArraySize(was) != cJSON_GetArraySize(now))) {
        if (++*count > MAX_SHOWN) {
            snprintf(msg + strlen(msg), len - strlen(msg), "; ...");
            return;
        }
        const char *sep = *count > 1 ? "; " : "";
        shown(was, a, sizeof a);
        shown(now, b, sizeof b);
        if (cJSON_IsArray(was) && cJSON_IsArray(now))
            snprintf(msg + strlen(msg), len - strlen(msg), "%s%s has %d items now, %d in the recorded plan", sep, path,
                     cJSON_GetArraySize(now), cJSON_GetArraySize(was));
        else if (strlen(a) > 60 || strlen(b) > 60) /* a scenario file */
            snprintf(msg + strlen(msg), len - strlen(msg), "%s%s differs", sep, path);
        else
            snprintf(msg + strlen(msg), len - strlen(msg), "%s%s is %s now, %s in the recorded plan", sep, path, b, a);
        return;
    }
    if (cJSON_IsArray(now)) {
        for (int i = 0; i < cJSON_GetArraySize(now); ++i) {
            snprintf(sub, sizeof sub, "%s[%d]", path, i);
            differences(cJSON_GetArrayItem(was, i), cJSON_GetArrayItem(now, i), sub, msg, len, count);
        }
    } else if (cJSON_IsObject(now)) {
        const cJSON *it;
        cJSON_ArrayForEach(it, now)
        {
            snprintf(sub, sizeof sub, "%s%s%s", path, path[0] ? "." : "", it->string);
            differences(cJSON_GetObjectItemCaseSensitive(was, it->string), it, sub, msg, len, count);
        }
        cJSON_ArrayForEach(it, was)
        if (!cJSON_GetObjectItemCaseSensitive(now, it->string)) {
            snprintf(sub, sizeof sub, "%s%s%s", path, path[0] ? "." : "", it->string);
            differences(it, NULL, sub, msg, len, count);
        }
    }
}

/* ---- the journal ---------------------------------------------------------------- */

/* The journal's complete lines of text[0..len) into done; *good: the
 * length they span; *torn: a last line cut short was found. */
static int read_lines(const char *path, const char *text, size_t len, cJSON *done, size_t *good, int *torn,
                      wb_error *err)
{
    size_t off = 0;
    int line = 0;
    *torn = 0;
    while (off < len) {
        line++;
        const char *nl = memchr(text + off, '\n', len - off);
        cJSON *u = nl ? cJSON_ParseWithLength(text + off, (size_t)(nl - (text + off))) : NULL;
        if (!cJSON_IsObject(u)) {
            cJSON_Delete(u);
            if (nl && (size_t)(nl + 1 - text) < len)
                return wb_fail(err, WB_ERR_IO, "%s: line %d is damaged and is not the last: start afresh (without "
                               "--resume) or remove the folder", path, line);
            *torn = 1;
            break;
        }
        cJSON_AddItemToArray(done, u);
        off = (size_t)(nl + 1 - text);
    }
    *good = off;
    return WB_OK;
}

/* Opens (creating) the journal at path for appending, locked. */
static int open_locked(wb_journal *j, const char *path, wb_error *err)
{
    j->fd = open(path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (j->fd < 0) return wb_fail(err, WB_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    if (flock(j->fd, LOCK_EX | LOCK_NB) != 0) {
        close(j->fd);
        j->fd = -1;
        return wb_fail(err, WB_ERR_IO, "%s: another walkbench is writing it", path);
    }
    return WB_OK;
}

/* Syncs the directory, so that the files made in it stay. */
static void sync_dir(const char *dir)
{
    const int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        fsync(fd);
        close(fd);
    }
}

/* The most a recorded plan may hold: WB_INPUT_MAX, or twice this plan's
 * text when that is more (a recorded plan this plan's size or less is
 * the only one that can match it). */
static size_t plan_max(const char *text)
{
    const size_t n = text ? strlen(text) : 0;
    return n < WB_INPUT_MAX / 2 ? WB_INPUT_MAX : 2 * n;
}

/* wb_read_input of a file that may not be there: WB_OK with *text NULL
 * then. */
static int read_if_there(const char *path, size_t max, const char *what, char **text, size_t *len, wb_error *err)
{
    wb_error why = {{0}};
    const int rc = wb_read_input(path, max, what, text, len, &why);
    if (rc == WB_OK || errno == ENOENT) return WB_OK;
    return wb_fail(err, rc, "%s", why.msg);
}

int wb_journal_open(wb_journal *j, const char *out, cJSON *plan, int resume, wb_error *err)
{
    memset(j, 0, sizeof *j);
    j->fd = -1;
    j->done = cJSON_CreateArray();
    snprintf(j->dir, sizeof j->dir, "%s/progress", out);
    cJSON_AddStringToObject(plan, "walkbench_version", WALKBENCH_VERSION);
    /* the plan as it will read back: the numbers as printed */
    char *text = cJSON_Print(plan);
    cJSON *now = text ? cJSON_Parse(text) : NULL;
    cJSON_Delete(plan);
    int rc = now && j->done ? WB_OK : wb_fail(err, WB_ERR_NOMEM, "out of memory");
    if (rc == WB_OK) rc = wb_mkdirs(j->dir, err);
    char plan_path[4200], path[4200];
    snprintf(plan_path, sizeof plan_path, "%s/plan.json", j->dir);
    snprintf(path, sizeof path, "%s/journal.jsonl", j->dir);
    /* the plan and the journal read by the one rule (wb_read_input): a
     * plan.json that is not there is nothing to resume, one that cannot be
     * read is refused, not started afresh over */
    char *recorded = NULL;
    if (rc == WB_OK && resume)
        rc = read_if_there(plan_path, plan_max(text), "a plan walkbench wrote", &recorded, NULL, err);
    if (recorded) { /* resuming */
        cJSON *was = cJSON_Parse(recorded);
        char msg[WB_ERROR_LEN - 100] = "";
        int count = 0;
        if (!was) rc = wb_fail(err, WB_ERR_INPUT, "%s: --resume: the recorded plan is damaged", plan_path);
        else differences(was, now, "", msg, sizeof msg, &count);
        if (rc == WB_OK && count)
            rc = wb_fail(err, WB_ERR_INPUT, "%s: --resume refused, this is not the plan recorded there: %s (start "
                         "afresh without --resume, or use another --out)", out, msg);
        cJSON_Delete(was);
        size_t len = 0, good = 0;
        char *lines = NULL;
        if (rc == WB_OK) rc = read_if_there(path, WB_OUTPUT_MAX, "a journal walkbench wrote", &lines, &len, err);
        if (rc == WB_OK) rc = read_lines(path, lines ? lines : "", lines ? len : 0, j->done, &good, &j->torn, err);
        free(lines);
        if (rc == WB_OK) rc = open_locked(j, path, err);
        if (rc == WB_OK && j->torn && (ftruncate(j->fd, (off_t)good) != 0 || fsync(j->fd) != 0))
            rc = wb_fail(err, WB_ERR_IO, "%s: cannot cut its torn last line: %s", path, strerror(errno));
        if (rc == WB_OK)
            fprintf(stderr, "walkbench: resuming from %s: %d done%s\n", j->dir, cJSON_GetArraySize(j->done),
                    j->torn ? "; its last line was torn (the process was killed writing it): that one is redone" : "");
    } else if (rc == WB_OK) { /* afresh: the journal emptied, then the plan */
        if (resume) fprintf(stderr, "walkbench: nothing to resume in %s: starting afresh\n", out);
        rc = open_locked(j, path, err);
        if (rc == WB_OK && ftruncate(j->fd, 0) != 0)
            rc = wb_fail(err, WB_ERR_IO, "%s: cannot empty it: %s", path, strerror(errno));
        /* as printed from the plan itself: its exact numbers stay exact */
        if (rc == WB_OK) rc = wb_write_text(plan_path, text, err);
        if (rc == WB_OK) sync_dir(j->dir);
    }
    free(recorded);
    free(text);
    cJSON_Delete(now);
    if (rc != WB_OK) wb_journal_close(j);
    return rc;
}

int wb_journal_append(wb_journal *j, const cJSON *unit, wb_error *err)
{
    char *s = cJSON_PrintUnformatted(unit);
    if (!s) return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    const size_t n = strlen(s);
    char *line = realloc(s, n + 2);
    if (!line) {
        free(s);
        return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    }
    line[n] = '\n';
    const off_t before = lseek(j->fd, 0, SEEK_END); /* where the line starts */
    int bad = wb_write_fd(j->fd, line, n + 1); /* one write, unless the disk takes less */
    free(line);
    if (!bad && fsync(j->fd) != 0) bad = errno;
    if (bad) {
        /* the part that was written cut off again: the journal stays whole lines */
        if (before >= 0 && ftruncate(j->fd, before) == 0) fsync(j->fd);
        return wb_fail(err, WB_ERR_IO, "%s/journal.jsonl: cannot append: %s", j->dir, strerror(bad));
    }
    j->appended++;
    /* a test hook: a stop requested after this many units, as by Ctrl-C */
    const char *after = getenv("WALKBENCH_STOP_AFTER");
    if (after && atoi(after) == j->appended) wb_stop_request(SIGINT);
    return WB_OK;
}

int wb_journal_kept(const wb_journal *j) { return cJSON_GetArraySize(j->done) + j->appended; }

void wb_journal_close(wb_journal *j)
{
    if (j->fd >= 0) close(j->fd);
    j->fd = -1;
    cJSON_Delete(j->done);
    j->done = NULL;
}
