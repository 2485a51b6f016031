/* walkbench — results as JSON and CSV, atomic files (report.h). */
/* fopencookie: glibc and musl (a stream whose writes keep their errno) */
#define _GNU_SOURCE
#include "walkbench/report.h"

#include "walkbench/fields.h"
#include <cjson/cJSON.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>
#include <fcntl.h>
#include <stdint.h>
#include <sys/stat.h>
#include <unistd.h>

/* A number, or null where it is undefined (NaN: no step, no fall). */
static void add_num(cJSON *o, const char *key, double v)
{
    if (isfinite(v))
        cJSON_AddNumberToObject(o, key, v);
    else
        cJSON_AddNullToObject(o, key);
}

static cJSON *step_json(const wb_step *s)
{
    cJSON *o = cJSON_CreateObject();
    if (!o) return NULL;
    cJSON_AddNumberToObject(o, "leg", s->leg + 1);
    add_num(o, "t_s", s->t);
    add_num(o, "length_m", s->length);
    add_num(o, "period_s", s->period);
    add_num(o, "peak_normal_N", fmax(s->peak_normal[0], s->peak_normal[1]));
    add_num(o, "peak_friction_N", fmax(s->peak_friction[0], s->peak_friction[1]));
    cJSON *pn = cJSON_AddArrayToObject(o, "peak_normal_per_foot_N");
    cJSON *pf = cJSON_AddArrayToObject(o, "peak_friction_per_foot_N");
    for (int i = 0; i < 2 && pn && pf; ++i) {
        cJSON_AddItemToArray(pn, cJSON_CreateNumber(s->peak_normal[i]));
        cJSON_AddItemToArray(pf, cJSON_CreateNumber(s->peak_friction[i]));
    }
    add_num(o, "double_support_s", s->double_support);
    add_num(o, "friction_tv_N", s->friction_tv);
    cJSON_AddBoolToObject(o, "slipped", s->slipped);
    add_num(o, "theta_stance_rad", s->theta_stance);
    add_num(o, "theta_trail_rad", s->theta_trail);
    /* the energy books (docs/model.md §7) */
    add_num(o, "energy_change_J", s->energy_change);
    add_num(o, "work_normal_J", s->work_normal);
    add_num(o, "work_friction_J", s->work_friction);
    add_num(o, "work_slope_J", s->work_slope);
    add_num(o, "slope_work_J", s->slope_work);
    add_num(o, "energy_residual", s->energy_residual);
    add_num(o, "work_normal_rel", s->normal_rel);
    add_num(o, "work_friction_rel", s->friction_rel);
    return o;
}

/* The object holding path's last name, made as needed: "contact.vs_mps" is
 * o.contact, "legs.0.m_kg" o.legs[0] (a number names an array's item).
 * *leaf: the last name.  NULL when out of memory. */
static cJSON *json_parent(cJSON *o, const char *path, const char **leaf)
{
    const char *name = path;
    for (const char *dot; o && (dot = strchr(name, '.')); name = dot + 1) {
        char part[32];
        snprintf(part, sizeof part, "%.*s", (int)(dot - name), name);
        cJSON *next;
        if (cJSON_IsArray(o)) {
            const int i = atoi(part);
            while (cJSON_GetArraySize(o) <= i && cJSON_AddItemToArray(o, cJSON_CreateObject())) {}
            next = cJSON_GetArrayItem(o, i);
        } else if (!(next = cJSON_GetObjectItemCaseSensitive(o, part))) {
            next = isdigit((unsigned char)dot[1]) ? cJSON_AddArrayToObject(o, part)
                                                  : cJSON_AddObjectToObject(o, part);
        }
        o = next;
    }
    *leaf = name;
    return o;
}

cJSON *wb_desc_json(const wb_desc *d)
{
    cJSON *o = cJSON_CreateObject();
    if (!o) return NULL;
    cJSON_AddStringToObject(o, "scenario", d->name);
    for (int i = 0; i < WB_NFIELDS; ++i) {
        const wb_field *f = &wb_desc_fields[i];
        const char *leaf;
        cJSON *parent = json_parent(o, f->json, &leaf);
        const double v = wb_field_get(f, d);
        char text[48];
        if (!parent) break;
        if (f->type == WB_FIELD_BOOL) {
            cJSON_AddBoolToObject(parent, leaf, v != 0);
        } else if (f->type == WB_FIELD_CHOICE) {
            wb_field_text(f, v, text, sizeof text);
            cJSON_AddStringToObject(parent, leaf, text);
        } else {
            add_num(parent, leaf, v);
        }
    }
    cJSON *st = cJSON_AddArrayToObject(o, "engine_settings");
    for (int i = 0; st && i < d->nsettings; ++i) {
        cJSON *e = cJSON_CreateObject();
        cJSON_AddStringToObject(e, "engine", d->settings[i].engine);
        cJSON_AddStringToObject(e, "key", d->settings[i].key);
        cJSON_AddStringToObject(e, "value", d->settings[i].value);
        cJSON_AddItemToArray(st, e);
    }
    return o;
}

cJSON *wb_result_json(const wb_desc *d, const wb_result *r, int last_steps)
{
    const wb_gait_summary *s = &r->summary;
    cJSON *o = cJSON_CreateObject();
    if (!o) return NULL;
    cJSON_AddStringToObject(o, "engine", r->engine);
    cJSON *pj = cJSON_AddObjectToObject(o, "engine_params");
    for (int i = 0; pj && i < r->nparams; ++i) cJSON_AddStringToObject(pj, r->param_name[i], r->param_value[i]);
    cJSON_AddStringToObject(o, "scenario", d->name);
    cJSON_AddBoolToObject(o, "fell", r->fell);
    if (r->fell)
        cJSON_AddStringToObject(o, "fall_reason", r->fall_reason);
    else
        cJSON_AddNullToObject(o, "fall_reason");
    add_num(o, "fall_time_s", r->fall_time);
    cJSON_AddBoolToObject(o, "diverged", r->diverged);
    if (r->diverged)
        cJSON_AddStringToObject(o, "diverge_reason", r->diverge_reason);
    else
        cJSON_AddNullToObject(o, "diverge_reason");
    cJSON_AddNumberToObject(o, "steps", r->strikes);
    cJSON_AddNumberToObject(o, "gait_period", s->period);
    cJSON_AddNumberToObject(o, "cycle_steps", s->cycle_steps);
    add_num(o, "period_tol", d->run.period_tol);
    add_num(o, "cycle_spread", s->cycle_spread);
    cJSON_AddNumberToObject(o, "spread_period", s->spread_period);
    add_num(o, "step_length_m", s->step_length);
    add_num(o, "step_period_s", s->step_period);
    add_num(o, "speed_mps", s->speed);
    add_num(o, "hip_speed_mps", s->hip_speed);
    add_num(o, "peak_normal_N", s->peak_normal);
    add_num(o, "peak_friction_N", s->peak_friction);
    add_num(o, "double_support_s", s->double_support);
    add_num(o, "friction_tv_N", s->friction_tv);
    cJSON_AddBoolToObject(o, "slipped", s->slipped);
    add_num(o, "energy_residual", s->energy_residual);
    add_num(o, "work_normal_rel", s->work_normal);
    add_num(o, "work_friction_rel", s->work_friction);
    cJSON *bk = cJSON_AddObjectToObject(o, "energy_books");
    if (bk) {
        add_num(bk, "e_start_J", r->books.e_start);
        add_num(bk, "e_end_J", r->books.e_end);
        add_num(bk, "work_normal_J", r->books.work_normal);
        add_num(bk, "work_friction_J", r->books.work_friction);
        add_num(bk, "work_slope_J", r->books.work_slope);
        add_num(bk, "residual_J", r->books.residual);
    }
    add_num(o, "sim_s", r->sim_time);
    add_num(o, "wall_s", r->wall_time);
    add_num(o, "real_time_factor", r->wall_time > 0 ? r->sim_time / r->wall_time : NAN);
    cJSON_AddNumberToObject(o, "engine_steps", (double)r->engine_steps);
    cJSON *st = cJSON_AddObjectToObject(o, "engine_stats");
    for (int i = 0; i < r->nstats && st; ++i)
        cJSON_AddNumberToObject(st, r->stats[i].name, r->stats[i].value);
    cJSON *arr = cJSON_AddArrayToObject(o, "last_steps");
    const int n = r->gait.nsteps, first = n > last_steps ? n - last_steps : 0;
    for (int j = first; j < n && arr; ++j)
        cJSON_AddItemToArray(arr, step_json(&r->gait.steps[j]));
    cJSON_AddItemToObject(o, "description", wb_desc_json(d));
    return o;
}

const char *const wb_step_columns[WB_STEP_COLS] = {
    "step",          "leg",           "t_s",           "x_contact_m",      "hip_x_m",
    "length_m",      "period_s",      "peak_normal1_N", "peak_normal2_N",  "peak_friction1_N",
    "peak_friction2_N", "double_support_s", "slipped",  "theta_stance_rad", "theta_trail_rad",
    "energy_change_J", "work_normal_J", "work_friction_J", "work_slope_J",   "energy_residual"};

void wb_step_row(const wb_result *r, int j, double row[WB_STEP_COLS])
{
    const wb_step *s = &r->gait.steps[j];
    const double v[WB_STEP_COLS] = {j + 1,          s->leg + 1,          s->t,
                                    s->x_contact,   s->hip_x,            s->length,
                                    s->period,      s->peak_normal[0],   s->peak_normal[1],
                                    s->peak_friction[0], s->peak_friction[1], s->double_support,
                                    s->slipped,     s->theta_stance,     s->theta_trail,
                                    s->energy_change, s->work_normal,    s->work_friction,
                                    s->work_slope,  s->energy_residual};
    memcpy(row, v, sizeof v);
}

/* The header line of columns cols[0..n). */
static void csv_header(FILE *f, const char *const *cols, int n)
{
    for (int k = 0; k < n; ++k) fprintf(f, "%s%s", k ? "," : "", cols[k]);
    fputc('\n', f);
}

int wb_steps_csv(FILE *f, const wb_result *r)
{
    csv_header(f, wb_step_columns, WB_STEP_COLS);
    for (int j = 0; j < r->gait.nsteps; ++j) {
        double v[WB_STEP_COLS];
        wb_step_row(r, j, v);
        for (int k = 0; k < WB_STEP_COLS; ++k) {
            const int whole = k == 0 || k == 1 || k == 12; /* step, leg, slipped */
            if (whole) fprintf(f, "%s%d", k ? "," : "", (int)v[k]);
            else fprintf(f, ",%.17g", v[k]);
        }
        fputc('\n', f);
    }
    return ferror(f) ? WB_ERR_IO : WB_OK;
}

const char *const wb_sample_columns[WB_SAMPLE_COLS] = {
    "t_s",  "x0_m", "y0_m", "theta1_rad", "theta2_rad", "vx0_mps", "vy0_mps", "omega1_radps", "omega2_radps",
    "N1_N", "f1_N", "N2_N", "f2_N",       "delta1_m",   "delta2_m", "role1",  "role2",        "armed1",
    "armed2", "event", "event_leg"};

void wb_sample_row(const wb_sample *s, double row[WB_SAMPLE_COLS])
{
    row[0] = s->t;
    for (int i = 0; i < 4; ++i) row[1 + i] = s->q[i];
    for (int i = 0; i < 4; ++i) row[5 + i] = s->qd[i];
    for (int i = 0; i < 2; ++i) {
        row[9 + 2 * i] = s->foot[i].N;
        row[10 + 2 * i] = s->foot[i].f;
        row[13 + i] = s->foot[i].delta;
        row[15 + i] = s->role[i] == WB_STANCE;
        row[17 + i] = s->armed[i];
    }
    row[19] = s->event;
    row[20] = s->event_leg >= 0 ? s->event_leg + 1 : 0;
}

void wb_sample_table_add(void *table, const wb_sample *s)
{
    wb_sample_table *b = table;
    if (b->oom) return;
    if (b->n == b->cap) {
        const size_t cap = b->cap ? 2 * b->cap : 1024;
        double *v = realloc(b->v, cap * WB_SAMPLE_COLS * sizeof *v);
        if (!v) {
            b->oom = 1;
            return;
        }
        b->v = v;
        b->cap = cap;
    }
    wb_sample_row(s, b->v + b->n++ * WB_SAMPLE_COLS);
}

void wb_sample_csv_header(FILE *f) { csv_header(f, wb_sample_columns, WB_SAMPLE_COLS); }

void wb_sample_csv_row(FILE *f, const wb_sample *s)
{
    double v[WB_SAMPLE_COLS];
    wb_sample_row(s, v);
    for (int k = 0; k < 15; ++k) fprintf(f, "%s%.17g", k ? "," : "", v[k]);
    fprintf(f, ",%s,%s,%d,%d,%s,%d\n", v[15] ? "stance" : "swing", v[16] ? "stance" : "swing", (int)v[17],
            (int)v[18], wb_event_name((wb_event_kind)v[19]), (int)v[20]);
}

/* ---- files written atomically and checked ------------------------------------- */

/* The temporaries being written, for wb_atomic_remove_all in a signal
 * handler: each slot a wb_atomic of this process or NULL, claimed and
 * released lock-free. */
enum { OPEN_MAX = 64 };
static _Atomic(wb_atomic *) open_files[OPEN_MAX];

static void remember(wb_atomic *a)
{
    for (int i = 0; i < OPEN_MAX; ++i) {
        wb_atomic *none = NULL;
        if (atomic_compare_exchange_strong(&open_files[i], &none, a)) return;
    }
}

static void forget(wb_atomic *a)
{
    for (int i = 0; i < OPEN_MAX; ++i) {
        wb_atomic *was = a;
        atomic_compare_exchange_strong(&open_files[i], &was, NULL);
    }
}

void wb_atomic_remove_all(void)
{
    const long pid = (long)getpid();
    for (int i = 0; i < OPEN_MAX; ++i) {
        const wb_atomic *a = atomic_load(&open_files[i]);
        if (a && a->pid == pid) unlink(a->tmp); /* a worker's copy of its parent's is not its own */
    }
}

static void failed(wb_atomic *a, int e)
{
    if (!a->error) a->error = e ? e : EIO;
}

int wb_write_fd(int fd, const void *buf, size_t n)
{
    size_t off = 0;
    while (off < n) {
        const ssize_t w = write(fd, (const char *)buf + off, n - off);
        if (w < 0 && errno == EINTR) continue;
        if (w < 0) return errno ? errno : EIO;
        if (w == 0) return ENOSPC; /* a regular file that takes nothing more */
        off += (size_t)w;
    }
    return 0;
}

/* The stream's writes, straight to the descriptor: every byte, or the
 * first failure's errno kept (stdio itself keeps only a flag). */
static ssize_t cookie_write(void *cookie, const char *buf, size_t n)
{
    wb_atomic *a = cookie;
    if (a->error) return 0; /* short: the stream's error flag */
    const int e = wb_write_fd(a->fd, buf, n);
    if (e) {
        failed(a, e);
        return 0;
    }
    a->bytes += (long long)n;
    return (ssize_t)n;
}

/* Whoever closes the stream (PLplot closes the one it is given): the
 * bytes synced to the disk, then the descriptor closed. */
static int cookie_close(void *cookie)
{
    wb_atomic *a = cookie;
    if (!a->error && fsync(a->fd) != 0 && errno != EINVAL) failed(a, errno); /* EINVAL: cannot sync */
    if (close(a->fd) != 0) failed(a, errno);
    a->fd = -1;
    a->f = NULL;
    return a->error ? EOF : 0;
}

int wb_atomic_open(wb_atomic *a, const char *path, wb_error *err)
{
    memset(a, 0, sizeof a[0]);
    a->fd = -1;
    if (snprintf(a->path, sizeof a->path, "%s", path) >= (int)sizeof a->path ||
        snprintf(a->tmp, sizeof a->tmp, "%s.tmp.XXXXXX", path) >= (int)sizeof a->tmp)
        return wb_fail(err, WB_ERR_IO, "%s: path too long", path);
    a->fd = mkstemp(a->tmp);
    if (a->fd < 0) {
        a->tmp[0] = '\0';
        return wb_fail(err, WB_ERR_IO, "%s: cannot create: %s", path, strerror(errno));
    }
    a->pid = (long)getpid();
    remember(a);
    static const cookie_io_functions_t io = {.write = cookie_write, .close = cookie_close};
    a->f = fopencookie(a, "w", io);
    if (!a->f) {
        const int e = errno;
        wb_atomic_abort(a);
        return wb_fail(err, WB_ERR_IO, "%s: cannot open: %s", path, strerror(e));
    }
    setvbuf(a->f, NULL, _IOFBF, 1 << 16);
    return WB_OK;
}

int wb_atomic_commit(wb_atomic *a, wb_error *err)
{
    if (a->f) {
        if (ferror(a->f)) failed(a, 0);
        fclose(a->f); /* flushes, syncs and closes through the cookie */
    }
    if (a->fd >= 0) cookie_close(a);
    if (a->error) {
        const int e = a->error;
        unlink(a->tmp);
        a->tmp[0] = '\0';
        forget(a);
        return wb_fail(err, WB_ERR_IO, "%s: cannot write: %s", a->path, strerror(e));
    }
    /* mkstemp makes the file 0600; outputs are ordinary files. */
    chmod(a->tmp, 0644);
    if (rename(a->tmp, a->path) != 0) {
        const int e = errno;
        unlink(a->tmp);
        a->tmp[0] = '\0';
        forget(a);
        return wb_fail(err, WB_ERR_IO, "%s: cannot rename into place: %s", a->path, strerror(e));
    }
    a->tmp[0] = '\0';
    forget(a);
    return WB_OK;
}

void wb_atomic_abort(wb_atomic *a)
{
    failed(a, ECANCELED); /* what is buffered is dropped, not written */
    if (a->f) fclose(a->f);
    if (a->fd >= 0) close(a->fd);
    a->f = NULL;
    a->fd = -1;
    if (a->tmp[0]) unlink(a->tmp);
    a->tmp[0] = '\0';
    forget(a);
}

int wb_write_data(const char *path, const void *data, size_t n, wb_error *err)
{
    wb_atomic a;
    if (wb_atomic_open(&a, path, err) != WB_OK) return WB_ERR_IO;
    fwrite(data, 1, n, a.f);
    return wb_atomic_commit(&a, err);
}

int wb_write_text(const char *path, const char *text, wb_error *err)
{
    return wb_write_data(path, text, strlen(text), err);
}

int wb_write_json(const char *path, const cJSON *j, wb_error *err)
{
    char *text = j ? cJSON_Print(j) : NULL;
    if (!text) return wb_fail(err, WB_ERR_NOMEM, "%s: out of memory", path);
    wb_atomic a;
    int rc = wb_atomic_open(&a, path, err);
    if (rc == WB_OK) {
        fputs(text, a.f);
        fputc('\n', a.f);
        rc = wb_atomic_commit(&a, err);
    }
    free(text);
    return rc;
}

int wb_mkdirs(const char *path, wb_error *err)
{
    char buf[4096];
    if (snprintf(buf, sizeof buf, "%s", path) >= (int)sizeof buf)
        return wb_fail(err, WB_ERR_IO, "%s: path too long", path);
    for (char *p = buf + 1; ; ++p) {
        const int end = *p == '\0';
        if (*p == '/' || end) {
            *p = '\0';
            if (mkdir(buf, 0755) != 0 && errno != EEXIST)
                return wb_fail(err, WB_ERR_IO, "%s: cannot create directory: %s", buf, strerror(errno));
            if (end) break;
            *p = '/';
        }
    }
    struct stat st;
    if (stat(path, &st) != 0 || !S_ISDIR(st.st_mode))
        return wb_fail(err, WB_ERR_IO, "%s: not a directory", path);
    return WB_OK;
}

/* A size limit as text: "16 MiB", "4 GiB", else bytes. */
static void size_text(size_t n, char *buf, size_t len)
{
    if (n >= ((size_t)1 << 30) && n % ((size_t)1 << 30) == 0)
        snprintf(buf, len, "%zu GiB", n >> 30);
    else if (n >= ((size_t)1 << 20) && n % ((size_t)1 << 20) == 0)
        snprintf(buf, len, "%zu MiB", n >> 20);
    else
        snprintf(buf, len, "%zu bytes", n);
}

/* What a file that is not a regular one is, for the message. */
static const char *file_kind(mode_t m)
{
    return S_ISFIFO(m) ? "a FIFO" : S_ISCHR(m) ? "a character device" : S_ISBLK(m) ? "a block device"
         : S_ISSOCK(m) ? "a socket" : "a special file";
}

int wb_read_input(const char *path, size_t max, const char *what, char **text, size_t *len, wb_error *err)
{
    *text = NULL;
    if (len) *len = 0;
    /* O_NONBLOCK: a FIFO opens at once, to be refused, instead of waiting
     * for a writer; it changes nothing for a regular file */
    const int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) {
        const int e = errno;
        wb_fail(err, WB_ERR_INPUT, "%s: cannot open: %s", path, strerror(e));
        errno = e;
        return WB_ERR_INPUT;
    }
    struct stat st;
    int e = fstat(fd, &st) != 0 ? errno : S_ISDIR(st.st_mode) ? EISDIR : 0, rc = WB_OK;
    char limit[32];
    size_text(max, limit, sizeof limit);
    if (e) {
        rc = wb_fail(err, WB_ERR_INPUT, "%s: cannot read: %s", path, strerror(e));
    } else if (!S_ISREG(st.st_mode)) {
        e = EINVAL;
        rc = wb_fail(err, WB_ERR_INPUT, "%s: cannot read: %s, not a regular file", path, file_kind(st.st_mode));
    } else if ((uintmax_t)st.st_size > (uintmax_t)max) {
        e = EFBIG;
        rc = wb_fail(err, WB_ERR_INPUT, "%s: larger than %s: not %s", path, limit, what);
    }
    /* its size as it was, read to the end (a file that grows meanwhile is
     * read on, to the limit) */
    size_t cap = (size_t)st.st_size + 1, n = 0;
    char *buf = rc == WB_OK ? malloc(cap) : NULL;
    if (rc == WB_OK && !buf) rc = wb_fail(err, WB_ERR_NOMEM, "%s: out of memory", path);
    while (rc == WB_OK) {
        if (n == cap - 1) {
            if (n > max) {
                e = EFBIG;
                rc = wb_fail(err, WB_ERR_INPUT, "%s: larger than %s: not %s", path, limit, what);
                break;
            }
            /* up to one byte past the limit, to see a file pass it */
            size_t bigger = cap < 2048 ? 4096 : cap - 1 > max / 2 ? max + 2 : 2 * cap;
            if (bigger > max + 2) bigger = max + 2;
            char *p = realloc(buf, bigger);
            if (!p) {
                rc = wb_fail(err, WB_ERR_NOMEM, "%s: out of memory", path);
                break;
            }
            buf = p;
            cap = bigger;
        }
        const ssize_t got = read(fd, buf + n, cap - 1 - n);
        if (got < 0 && errno == EINTR) continue;
        if (got < 0) {
            e = errno;
            rc = wb_fail(err, WB_ERR_INPUT, "%s: cannot read: %s", path, strerror(e));
        } else if (got == 0) {
            break;
        } else {
            n += (size_t)got;
        }
    }
    close(fd);
    if (rc == WB_OK && n > max) {
        e = EFBIG;
        rc = wb_fail(err, WB_ERR_INPUT, "%s: larger than %s: not %s", path, limit, what);
    }
    if (rc != WB_OK) {
        free(buf);
        errno = e;
        return rc;
    }
    buf[n] = '\0';
    *text = buf;
    if (len) *len = n;
    return WB_OK;
}

char *wb_read_file(const char *path, size_t *len)
{
    char *text = NULL;
    return wb_read_input(path, WB_OUTPUT_MAX, "a file walkbench wrote", &text, len, NULL) == WB_OK ? text : NULL;
}

cJSON *wb_engine_json(const wb_engine_ops *e)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "name", e->name);
    cJSON_AddStringToObject(o, "mode", wb_engine_mode_name(e->mode));
    cJSON_AddStringToObject(o, "library", e->library);
    cJSON_AddStringToObject(o, "version", e->version);
    cJSON_AddStringToObject(o, "summary", e->summary);
    cJSON_AddBoolToObject(o, "adaptive", (e->flags & WB_ENGINE_ADAPTIVE) != 0);
    cJSON_AddBoolToObject(o, "thread_bound", (e->flags & WB_ENGINE_THREAD_BOUND) != 0);
    cJSON_AddBoolToObject(o, "process_global", (e->flags & WB_ENGINE_PROCESS_GLOBAL) != 0);
    cJSON_AddBoolToObject(o, "soft_friction", (e->flags & WB_ENGINE_SOFT_FRICTION) != 0);
    cJSON_AddBoolToObject(o, "single_precision", (e->flags & WB_ENGINE_SINGLE_PRECISION) != 0);
    cJSON *ps = cJSON_AddArrayToObject(o, "params");
    for (int k = 0; k < e->nparams; ++k) {
        const wb_param_def *p = &e->params[k];
        char def[32], range[128];
        wb_param_format(p, p->def, def, sizeof def);
        wb_param_range_text(p, range, sizeof range);
        cJSON *pj = cJSON_CreateObject();
        cJSON_AddStringToObject(pj, "name", p->name);
        cJSON_AddStringToObject(pj, "unit", p->unit);
        cJSON_AddStringToObject(pj, "default", def);
        cJSON_AddStringToObject(pj, "range", range);
        cJSON_AddStringToObject(pj, "help", p->help);
        if (p->flags & WB_PARAM_FIT) {
            cJSON *fit = cJSON_AddObjectToObject(pj, "calibrated");
            cJSON_AddNumberToObject(fit, "lo", p->fit_lo);
            cJSON_AddNumberToObject(fit, "hi", p->fit_hi);
            cJSON_AddBoolToObject(fit, "log_domain", (p->flags & WB_PARAM_LOG) != 0);
        }
        cJSON_AddItemToArray(ps, pj);
    }
    return o;
}
