/* walkbench — the Python binding (_walkbench), under python/walkbench.
 *
 * In C over the C library (the CPython and NumPy C APIs, Debian's
 * python3-dev and python3-numpy; docs/python.md says why not pybind11 or
 * cffi): a description (Desc), one run with its trajectory handed to NumPy
 * without a copy, and any command of the walkbench program run in this
 * process (its option grammar, its messages, its --json), for the studies.
 *
 * Threads.  A run releases the GIL; runs of different threads go in
 * parallel, but for an engine whose library is process-wide
 * (WB_ENGINE_PROCESS_GLOBAL, and WB_ENGINE_THREAD_BOUND, ODE's: one at a
 * time, serialised here).  A command
 * swaps the process's stdout and stderr (glibc's are variables) for
 * buffers while it runs, so commands are serialised too.
 *
 * KeyboardInterrupt.  While a run or a command of the main thread goes on,
 * SIGINT asks every run of the process to end at its next engine step
 * (wb_run_stop_request) and every pool of workers to stop at its next
 * boundary (wb_stop_request); the call then raises KeyboardInterrupt.
 * Python's own handler is put back after the call.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include <cjson/cJSON.h>
#include <float.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli_common.h"
#include "commands.h"
#include "engines.h"
#include "options.h"
#include "scenarios.h"
#include "stop.h"
#include "walkbench/fields.h"
#include "walkbench/report.h"
#include "walkbench/run.h"
#include "walkbench/scenario.h"

static PyObject *EngineError;

/* ---- SIGINT during a call of the main thread --------------------------------- */

static volatile pid_t interrupt_pid; /* the process whose call it stops */

/* In the calling process: the call's runs and pools asked to stop.  In a
 * worker the pool forked (which inherits the handler): the worker ends by
 * the signal, as the command line's do, so that its pool takes it for no
 * result -- never a run cut short for a result. */
static void on_sigint(int sig)
{
    if (getpid() != interrupt_pid) {
        signal(sig, SIG_DFL);
        raise(sig);
        return;
    }
    wb_stop_request(sig);
    wb_run_stop_request();
}

typedef struct interrupt {
    int on;
    struct sigaction old;
} interrupt;

static void interrupt_begin(interrupt *it, int on)
{
    it->on = 0;
    if (!on) return;
    /* SIGINT ignored (signal.signal(SIGINT, SIG_IGN), nohup) stays
     * ignored, as wb_stop_install leaves it */
    sigaction(SIGINT, NULL, &it->old);
    if (it->old.sa_handler == SIG_IGN) return;
    it->on = 1;
    interrupt_pid = getpid();
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &it->old);
}

static void interrupt_end(interrupt *it)
{
    if (it->on) sigaction(SIGINT, &it->old, NULL);
}

/* ---- the description --------------------------------------------------------- */

typedef struct {
    PyObject_HEAD wb_desc d;
} DescObject;

static PyTypeObject DescType;

/* A field's value in d as a Python object: float, int, bool or the choice's
 * name. */
static PyObject *field_value(const wb_field *f, const wb_desc *d)
{
    const double v = wb_field_get(f, d);
    switch (f->type) {
    case WB_FIELD_INT: return PyLong_FromLong((long)v);
    case WB_FIELD_BOOL: return PyBool_FromLong(v != 0.0);
    case WB_FIELD_CHOICE: return PyUnicode_FromString(wb_field_choice(f, (int)v));
    default: return PyFloat_FromDouble(v);
    }
}

static PyObject *desc_get(DescObject *self, PyObject *args)
{
    const char *section, *key;
    if (!PyArg_ParseTuple(args, "ss", &section, &key)) return NULL;
    const wb_field *f = wb_field_find(section, key);
    if (!f) return PyErr_Format(PyExc_KeyError, "%s.%s: no such key; walkbench.keys() lists them", section, key);
    return field_value(f, &self->d);
}

/* Text written to a FILE by fn, as a Python str. */
static PyObject *text_of(int (*fn)(FILE *, const wb_desc *), const wb_desc *d)
{
    char *buf = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&buf, &n);
    if (!f) return PyErr_NoMemory();
    const int rc = fn(f, d);
    fclose(f);
    PyObject *s = rc == WB_OK ? PyUnicode_FromStringAndSize(buf, (Py_ssize_t)n)
                              : PyErr_Format(PyExc_OSError, "the description could not be written");
    free(buf);
    return s;
}

static PyObject *desc_dump(DescObject *self, PyObject *unused)
{
    (void)unused;
    return text_of(wb_scenario_dump, &self->d);
}

/* cJSON j printed whole (numbers to the digits that read back exactly), as
 * a Python str; j deleted. */
static PyObject *json_text(cJSON *j)
{
    char *text = j ? cJSON_PrintUnformatted(j) : NULL;
    cJSON_Delete(j);
    if (!text) return PyErr_NoMemory();
    PyObject *s = PyUnicode_FromString(text);
    free(text);
    return s;
}

static PyObject *desc_json(DescObject *self, PyObject *unused)
{
    (void)unused;
    return json_text(wb_desc_json(&self->d));
}

static PyObject *desc_name(DescObject *self, void *closure)
{
    (void)closure;
    return PyUnicode_FromString(self->d.name);
}

static PyMethodDef desc_methods[] = {
    {"get", (PyCFunction)desc_get, METH_VARARGS, "get(section, key): the key's value"},
    {"dump", (PyCFunction)desc_dump, METH_NOARGS, "dump(): every key, as a scenario file's text"},
    {"json", (PyCFunction)desc_json, METH_NOARGS, "json(): the description as JSON text"},
    {NULL, NULL, 0, NULL}};

static PyGetSetDef desc_getset[] = {{"name", (getter)desc_name, NULL, "the scenario file it came from", NULL},
                                    {NULL, NULL, NULL, NULL, NULL}};

static PyTypeObject DescType = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "walkbench._walkbench.Desc",
    .tp_basicsize = sizeof(DescObject),
    .tp_flags = Py_TPFLAGS_DEFAULT,
    .tp_doc = "A walker description (the C library's wb_desc); made by load()",
    .tp_methods = desc_methods,
    .tp_getset = desc_getset,
};

/* ---- the command line, run in this process ------------------------------------ */

static pthread_mutex_t command_lock = PTHREAD_MUTEX_INITIALIZER;

/* stdout and stderr into buffers while a command runs (glibc's stdout and
 * stderr are variables: its manual, "Standard Streams"). */
typedef struct capture {
    FILE *out, *err, *old_out, *old_err;
    char *out_text, *err_text;
    size_t out_n, err_n;
} capture;

static int capture_begin(capture *c)
{
    memset(c, 0, sizeof *c);
    fflush(stdout);
    fflush(stderr);
    c->out = open_memstream(&c->out_text, &c->out_n);
    c->err = open_memstream(&c->err_text, &c->err_n);
    if (!c->out || !c->err) {
        if (c->out) fclose(c->out);
        if (c->err) fclose(c->err);
        free(c->out_text);
        free(c->err_text);
        return -1;
    }
    c->old_out = stdout;
    c->old_err = stderr;
    stdout = c->out;
    stderr = c->err;
    return 0;
}

static void capture_end(capture *c)
{
    stdout = c->old_out;
    stderr = c->old_err;
    fclose(c->out);
    fclose(c->err);
}

static void capture_free(capture *c)
{
    free(c->out_text);
    free(c->err_text);
}

/* fn(user) with the GIL released, under the command lock, stdout and
 * stderr into *cap (to be freed by capture_free): fn's return, or -1
 * (*cap empty) when the buffers could not be made. */
static int captured(int (*fn)(void *), void *user, capture *cap)
{
    int rc = -1;
    Py_BEGIN_ALLOW_THREADS pthread_mutex_lock(&command_lock);
    if (capture_begin(cap) == 0) {
        rc = fn(user);
        fflush(stdout);
        fflush(stderr);
        capture_end(cap);
    } else {
        memset(cap, 0, sizeof *cap);
    }
    pthread_mutex_unlock(&command_lock);
    Py_END_ALLOW_THREADS return rc;
}

/* ValueError with what the call printed on stderr, without its last
 * newline (PyErr_SetObject takes a reference of its own: the message's is
 * dropped here); cap freed.  NULL. */
static PyObject *input_error(capture *cap)
{
    size_t n = cap->err_n;
    while (n && cap->err_text[n - 1] == '\n') --n;
    PyObject *msg = PyUnicode_DecodeUTF8(cap->err_text, (Py_ssize_t)n, "replace");
    if (msg) {
        PyErr_SetObject(PyExc_ValueError, msg);
        Py_DECREF(msg);
    }
    capture_free(cap);
    return NULL;
}

/* A Python list of str into a NULL-terminated array (pointers into the
 * list's strings, which outlive the call), after lead when it is not NULL;
 * *n its length.  NULL with an exception set. */
static char **argv_of(PyObject *list, const char *lead, Py_ssize_t *n)
{
    if (!PyList_Check(list)) {
        PyErr_SetString(PyExc_TypeError, "expected a list of str");
        return NULL;
    }
    const Py_ssize_t first = lead != NULL;
    *n = first + PyList_GET_SIZE(list);
    char **v = calloc((size_t)*n + 1, sizeof *v);
    if (!v) {
        PyErr_NoMemory();
        return NULL;
    }
    if (lead) v[0] = (char *)lead;
    for (Py_ssize_t i = first; i < *n; ++i) {
        PyObject *s = PyList_GET_ITEM(list, i - first);
        v[i] = PyUnicode_Check(s) ? (char *)PyUnicode_AsUTF8(s) : NULL;
        if (!v[i]) {
            free(v);
            if (!PyErr_Occurred()) PyErr_SetString(PyExc_TypeError, "expected a list of str");
            return NULL;
        }
    }
    return v;
}

/* A command line, run as the program runs it. */
typedef struct command_call {
    char **argv;
    int argc, interruptible, stopped;
} command_call;

static int run_command(void *user)
{
    command_call *k = user;
    interrupt it;
    /* a request an interrupted run left (on_sigint makes both) is not
     * this command's: it would stop it at once */
    wb_stop_reset();
    wb_run_stop_clear();
    interrupt_begin(&it, k->interruptible);
    const int rc = cli_main(k->argc, k->argv);
    k->stopped = wb_stop_requested() || wb_run_stop_requested();
    wb_stop_reset(); /* what the command's wb_stop_install replaced */
    wb_run_stop_clear();
    interrupt_end(&it);
    return rc;
}

/* command(argv, interruptible) -> (status, stdout, stderr, stopped): the
 * command line ["walkbench", COMMAND, ARGS...] run as the program runs it. */
static PyObject *py_command(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *list;
    command_call k = {0};
    if (!PyArg_ParseTuple(args, "O!p", &PyList_Type, &list, &k.interruptible)) return NULL;
    Py_ssize_t n;
    k.argv = argv_of(list, NULL, &n);
    if (!k.argv) return NULL;
    k.argc = (int)n;
    capture cap;
    const int rc = captured(run_command, &k, &cap);
    free(k.argv);
    if (rc < 0) return PyErr_NoMemory();
    PyObject *r = Py_BuildValue("(is#s#i)", rc, cap.out_text, (Py_ssize_t)cap.out_n, cap.err_text,
                                (Py_ssize_t)cap.err_n, k.stopped);
    capture_free(&cap);
    return r;
}

/* A scenario loaded as the command line loads it. */
typedef struct load_call {
    const cli_command *c;
    const cli_args *a;
    const char *path;
    wb_desc *d;
} load_call;

static int run_load(void *user)
{
    const load_call *k = user;
    return cli_load(k->c, k->a, k->path, k->d);
}

/* load(command, path, sets, settings, params) -> Desc: the scenario as the
 * command line loads it (cli_load: the installed scenarios by name, --set,
 * --settings, --param, every setting checked), or ValueError with its
 * message. */
static PyObject *py_load(PyObject *self, PyObject *args)
{
    (void)self;
    const char *name, *path;
    PyObject *sets, *settings, *params;
    if (!PyArg_ParseTuple(args, "ssO!O!O!", &name, &path, &PyList_Type, &sets, &PyList_Type, &settings, &PyList_Type,
                          &params))
        return NULL;
    cli_args a;
    memset(&a, 0, sizeof a);
    Py_ssize_t ns, nf, np;
    char **vs = argv_of(sets, NULL, &ns), **vf = vs ? argv_of(settings, NULL, &nf) : NULL,
         **vp = vf ? argv_of(params, NULL, &np) : NULL;
    DescObject *obj = NULL;
    if (vp && (ns > CLI_MAX_LIST || nf > CLI_MAX_LIST || np > CLI_MAX_LIST))
        PyErr_Format(PyExc_ValueError, "at most %d settings of each kind", CLI_MAX_LIST);
    else if (vp)
        obj = PyObject_New(DescObject, &DescType);
    if (!obj) {
        free(vs);
        free(vf);
        free(vp);
        return NULL;
    }
    memcpy(a.sets, vs, (size_t)ns * sizeof *vs);
    memcpy(a.settings, vf, (size_t)nf * sizeof *vf);
    memcpy(a.params, vp, (size_t)np * sizeof *vp);
    a.nsets = (int)ns;
    a.nsettings = (int)nf;
    a.nparams = (int)np;
    const cli_command c = {.name = name};
    load_call k = {&c, &a, path, &obj->d};
    capture cap;
    const int rc = captured(run_load, &k, &cap);
    free(vs);
    free(vf);
    free(vp);
    if (rc != 0) {
        Py_DECREF(obj);
        return rc < 0 ? PyErr_NoMemory() : input_error(&cap);
    }
    capture_free(&cap);
    return (PyObject *)obj;
}

/* ---- cJSON as Python objects -------------------------------------------------- */

/* A cJSON number as json.loads reads cJSON_Print's text of it (cJSON 1.7's
 * print_number, which the command's --json is): None for NaN and the
 * infinities; valueint printed ("%d") when the value is it; else the text
 * "%1.15g" when it reads back within cJSON's compare_double (a relative
 * DBL_EPSILON), else "%1.17g" (exact) -- read back as an int when that
 * text has neither a point nor an exponent.  A value whose shortest
 * decimal (Python's repr) has at most 15 digits is its own "%1.15g" (the
 * shortest is within 2^-52 of it, the 15 digits' half step at least
 * 5e-16: the nearest 15 digits are those), so only the longer ones are
 * printed and read here. */
static PyObject *json_number(const cJSON *j)
{
    const double d = j->valuedouble;
    if (isnan(d) || isinf(d)) Py_RETURN_NONE;
    if (d == (double)j->valueint) return PyLong_FromLong(j->valueint);
    char *repr = PyOS_double_to_string(d, 'r', 0, 0, NULL);
    if (!repr) return NULL;
    int digits = 0, lead = 1;
    for (const char *c = repr; *c && *c != 'e'; ++c)
        if (*c >= '0' && *c <= '9' && !(lead && *c == '0')) {
            lead = 0;
            ++digits;
        }
    PyMem_Free(repr);
    if (digits <= 15) /* "%1.15g" has a point or an exponent but for a whole number below 1e15 */
        return d == floor(d) && fabs(d) < 1e15 ? PyLong_FromDouble(d) : PyFloat_FromDouble(d);
    char text[32];
    snprintf(text, sizeof text, "%1.15g", d);
    double v = strtod(text, NULL);
    if (!(fabs(v - d) <= fmax(fabs(v), fabs(d)) * DBL_EPSILON)) {
        snprintf(text, sizeof text, "%1.17g", d);
        v = d;
    }
    return strpbrk(text, ".eE") ? PyFloat_FromDouble(v) : PyLong_FromString(text, NULL, 10);
}

/* cJSON j as json.loads reads its cJSON_PrintUnformatted text, without the
 * text (NULL with an exception set).  cJSON's printer is most of the cost
 * of a short run's result: bench/timing/bench_python.py. */
static PyObject *json_object_of(const cJSON *j)
{
    if (cJSON_IsNumber(j)) return json_number(j);
    if (cJSON_IsString(j)) return PyUnicode_FromString(j->valuestring);
    if (cJSON_IsTrue(j)) Py_RETURN_TRUE;
    if (cJSON_IsFalse(j)) Py_RETURN_FALSE;
    if (cJSON_IsNull(j)) Py_RETURN_NONE;
    const int array = cJSON_IsArray(j);
    if (!array && !cJSON_IsObject(j)) return PyErr_Format(PyExc_SystemError, "a cJSON item of type %d", j->type);
    /* keys as json.loads makes them: not interned (PyDict_SetItemString
     * would, growing the interpreter's table of them) */
    PyObject *o = array ? PyList_New(0) : PyDict_New();
    for (const cJSON *c = j->child; o && c; c = c->next) {
        PyObject *k = array ? NULL : PyUnicode_FromString(c->string), *v = array || k ? json_object_of(c) : NULL;
        if (!v || (array ? PyList_Append(o, v) : PyDict_SetItem(o, k, v)) != 0) Py_CLEAR(o);
        Py_XDECREF(k);
        Py_XDECREF(v);
    }
    return o;
}

/* json_object_of(j), j deleted (NULL: out of memory). */
static PyObject *json_object(cJSON *j)
{
    PyObject *o = j ? json_object_of(j) : PyErr_NoMemory();
    cJSON_Delete(j);
    return o;
}

/* ---- one run --------------------------------------------------------------------- */

static void free_capsule(PyObject *cap) { free(PyCapsule_GetPointer(cap, "walkbench.samples")); }

/* The samples as an (n, WB_SAMPLE_COLS) float64 array that owns their memory. */
static PyObject *samples_array(wb_sample_table *b)
{
    npy_intp dims[2] = {(npy_intp)b->n, WB_SAMPLE_COLS};
    if (!b->v) { /* no sample: an empty array of its own */
        return PyArray_ZEROS(2, dims, NPY_DOUBLE, 0);
    }
    PyObject *a = PyArray_SimpleNewFromData(2, dims, NPY_DOUBLE, b->v);
    if (!a) return NULL;
    PyObject *cap = PyCapsule_New(b->v, "walkbench.samples", free_capsule);
    if (!cap || PyArray_SetBaseObject((PyArrayObject *)a, cap) != 0) {
        Py_XDECREF(cap);
        Py_DECREF(a);
        return NULL;
    }
    b->v = NULL; /* the array's now */
    PyArray_CLEARFLAGS((PyArrayObject *)a, NPY_ARRAY_WRITEABLE);
    return a;
}

/* The steps as an (n, WB_STEP_COLS) float64 array: steps.csv's rows. */
static PyObject *steps_array(const wb_result *r)
{
    npy_intp dims[2] = {r->gait.nsteps, WB_STEP_COLS};
    PyObject *a = PyArray_ZEROS(2, dims, NPY_DOUBLE, 0);
    for (int j = 0; a && j < r->gait.nsteps; ++j) wb_step_row(r, j, PyArray_GETPTR2((PyArrayObject *)a, j, 0));
    return a;
}

static pthread_mutex_t global_engine_lock = PTHREAD_MUTEX_INITIALIZER;

/* run(desc, engine, dt, time, steps, trajectory, interruptible) ->
 * (json, trajectory or None, steps): `walkbench run` without its files,
 * json its --json as a dict (json_object).  dt, time: NaN for none;
 * steps: < 0 for none. */
static PyObject *py_run(PyObject *self, PyObject *args)
{
    (void)self;
    DescObject *desc;
    const char *engine;
    double dt, time;
    int steps, want_traj, interruptible;
    if (!PyArg_ParseTuple(args, "O!sddipp", &DescType, &desc, &engine, &dt, &time, &steps, &want_traj,
                          &interruptible))
        return NULL;
    const wb_engine_ops *e = wb_engine_find(engine);
    if (!e)
        return PyErr_Format(PyExc_ValueError, "engine %s: unknown engine; walkbench.engines() lists them", engine);
    wb_desc *d = malloc(sizeof *d);
    if (!d) return PyErr_NoMemory();
    *d = desc->d;
    wb_error err = {{0}};
    if (!isnan(dt) && wb_engine_set_dt(d, e, dt, "dt", &err) != WB_OK) {
        free(d);
        PyErr_SetString(PyExc_ValueError, err.msg);
        return NULL;
    }
    /* as `walkbench run --time --steps`: into the description, so that its
     * JSON is what ran */
    if (!isnan(time)) d->run.time = time;
    if (steps >= 0) {
        d->run.steps = steps;
        d->run.time = 1e9; /* until the steps are done or it falls */
    }
    wb_sample_table b = {0};
    wb_run_opts ro = wb_run_opts_default();
    if (want_traj) {
        ro.on_sample = wb_sample_table_add;
        ro.user = &b;
    }
    wb_result r;
    int rc;
    /* a thread-bound family (ODE) is process-wide too, in threads of one
     * process: Debian's ODE (no ODE_EXT_mt_collisions) shares its collider
     * and its default stepping threads between all worlds, and quickstep's
     * random numbers (two runs at once crashed in dWorldStep) */
    const int global = (e->flags & (WB_ENGINE_PROCESS_GLOBAL | WB_ENGINE_THREAD_BOUND)) != 0;
    Py_BEGIN_ALLOW_THREADS if (global) pthread_mutex_lock(&global_engine_lock);
    interrupt it;
    /* a SIGINT after the main thread's last call had ended its run is not
     * this run's (only that call's handler sets the flag) */
    if (interruptible) wb_run_stop_clear();
    interrupt_begin(&it, interruptible);
    rc = wb_run(d, e, &ro, &r, &err);
    interrupt_end(&it);
    if (global) pthread_mutex_unlock(&global_engine_lock);
    Py_END_ALLOW_THREADS if (rc != WB_OK)
    {
        free(d);
        free(b.v);
        PyErr_SetString(rc == WB_ERR_INPUT ? PyExc_ValueError : EngineError, err.msg);
        return NULL;
    }
    if (r.stopped) {
        wb_run_stop_clear();
        wb_result_free(&r);
        free(d);
        free(b.v);
        PyErr_SetNone(PyExc_KeyboardInterrupt);
        return NULL;
    }
    PyObject *json = b.oom ? PyErr_NoMemory() : json_object(wb_result_json(d, &r, 10));
    PyObject *traj = json && want_traj ? samples_array(&b) : (Py_INCREF(Py_None), Py_None);
    PyObject *st = json && traj ? steps_array(&r) : NULL;
    wb_result_free(&r);
    free(d);
    free(b.v);
    if (!json || !traj || !st) {
        Py_XDECREF(json);
        Py_XDECREF(traj);
        Py_XDECREF(st);
        return NULL;
    }
    return Py_BuildValue("(NNN)", json, traj, st);
}

/* `walkbench run`'s options parsed. */
typedef struct parse_call {
    char **argv;
    int argc;
} parse_call;

static int run_parse(void *user)
{
    const parse_call *k = user;
    cli_args a;
    const int rc = cli_parse(&cli_cmd_run, k->argc, k->argv, &a);
    cli_free(&a);
    return rc == 0 ? 0 : EXIT_INPUT; /* -1 is --help's: not an option to check */
}

/* check_run(args): args (["--time", "20"], ...) checked as `walkbench run`
 * checks its options (the one option table: its ranges, its messages), or
 * ValueError with the message. */
static PyObject *py_check_run(PyObject *self, PyObject *args)
{
    (void)self;
    PyObject *list;
    if (!PyArg_ParseTuple(args, "O!", &PyList_Type, &list)) return NULL;
    Py_ssize_t n;
    parse_call k = {argv_of(list, cli_cmd_run.name, &n), 0};
    if (!k.argv) return NULL;
    k.argc = (int)n;
    capture cap;
    const int rc = captured(run_parse, &k, &cap);
    free(k.argv);
    if (rc < 0) return PyErr_NoMemory();
    if (rc != 0) return input_error(&cap);
    capture_free(&cap);
    Py_RETURN_NONE;
}

/* ---- the tables -------------------------------------------------------------------- */

/* fields() -> [dict]: every scenario key, as `walkbench keys` lists it. */
static PyObject *py_fields(PyObject *self, PyObject *unused)
{
    (void)self;
    (void)unused;
    static const char *const types[] = {"real", "int", "bool", "choice"};
    PyObject *list = PyList_New(0);
    const wb_desc dflt = wb_desc_default();
    for (int i = 0; list && i < WB_NFIELDS; ++i) {
        const wb_field *f = &wb_desc_fields[i];
        char range[160];
        wb_field_range(f, range, sizeof range);
        PyObject *choices = PyList_New(0);
        for (int k = 0; choices && f->choices && f->choices[k]; ++k) {
            PyObject *s = PyUnicode_FromString(f->choices[k]);
            if (!s || PyList_Append(choices, s) != 0) Py_CLEAR(choices);
            Py_XDECREF(s);
        }
        PyObject *def = f->required ? (Py_INCREF(Py_None), Py_None) : field_value(f, &dflt);
        PyObject *row = choices && def ? Py_BuildValue("{s:s,s:s,s:s,s:s,s:O,s:O,s:s,s:s,s:s,s:O,s:s}", "section",
                                                       f->section, "key", f->key, "unit", f->unit, "type",
                                                       types[f->type], "required", f->required ? Py_True : Py_False,
                                                       "default", def, "inherit", f->inherit ? f->inherit : "",
                                                       "range", range, "help", f->help ? f->help : "", "choices",
                                                       choices, "json", f->json ? f->json : "")
                                       : NULL;
        Py_XDECREF(choices);
        Py_XDECREF(def);
        if (!row || PyList_Append(list, row) != 0) Py_CLEAR(list);
        Py_XDECREF(row);
    }
    return list;
}

/* event_names() -> [str]: the names of the trajectory's event codes. */
static PyObject *py_event_names(PyObject *self, PyObject *unused)
{
    (void)self;
    (void)unused;
    PyObject *list = PyList_New(0);
    for (int k = WB_EV_NONE; list && k <= WB_EV_FALL_QUIET; ++k) {
        PyObject *s = PyUnicode_FromString(wb_event_name((wb_event_kind)k));
        if (!s || PyList_Append(list, s) != 0) Py_CLEAR(list);
        Py_XDECREF(s);
    }
    return list;
}

/* A tuple of the n names. */
static PyObject *names_tuple(const char *const *names, int n)
{
    PyObject *t = PyTuple_New(n);
    for (int k = 0; t && k < n; ++k) {
        PyObject *s = PyUnicode_FromString(names[k]);
        if (!s) Py_CLEAR(t);
        else PyTuple_SET_ITEM(t, k, s);
    }
    return t;
}

/* columns() -> (trajectory.csv's, steps.csv's) */
static PyObject *py_columns(PyObject *self, PyObject *unused)
{
    (void)self;
    (void)unused;
    return Py_BuildValue("(NN)", names_tuple(wb_sample_columns, WB_SAMPLE_COLS),
                         names_tuple(wb_step_columns, WB_STEP_COLS));
}

/* option_repeats(name) -> 1, 0 or -1 (options.h). */
static PyObject *py_option_repeats(PyObject *self, PyObject *args)
{
    (void)self;
    const char *name;
    if (!PyArg_ParseTuple(args, "s", &name)) return NULL;
    return PyLong_FromLong(cli_option_repeats(name));
}

/* use_scenarios(dir): where the installed scenarios are. */
static PyObject *py_use_scenarios(PyObject *self, PyObject *args)
{
    (void)self;
    const char *dir;
    if (!PyArg_ParseTuple(args, "s", &dir)) return NULL;
    cli_scenario_dir_use(dir);
    Py_RETURN_NONE;
}

static PyMethodDef methods[] = {
    {"command", py_command, METH_VARARGS, "command(argv, interruptible) -> (status, stdout, stderr, stopped)"},
    {"load", py_load, METH_VARARGS, "load(command, path, sets, settings, params) -> Desc"},
    {"run", py_run, METH_VARARGS,
     "run(desc, engine, dt, time, steps, trajectory, interruptible) -> (json, trajectory, steps)"},
    {"check_run", py_check_run, METH_VARARGS, "check_run(args): walkbench run's options checked, or ValueError"},
    {"fields", py_fields, METH_NOARGS, "fields() -> [dict]: the scenario keys"},
    {"columns", py_columns, METH_NOARGS, "columns() -> (trajectory.csv's, steps.csv's)"},
    {"event_names", py_event_names, METH_NOARGS, "event_names() -> [str]"},
    {"option_repeats", py_option_repeats, METH_VARARGS, "option_repeats(name) -> 1, 0 or -1"},
    {"use_scenarios", py_use_scenarios, METH_VARARGS, "use_scenarios(dir)"},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef module = {PyModuleDef_HEAD_INIT, .m_name = "walkbench._walkbench",
                                    .m_doc = "The C library under the walkbench package", .m_size = -1,
                                    .m_methods = methods};

PyMODINIT_FUNC PyInit__walkbench(void);

PyMODINIT_FUNC PyInit__walkbench(void)
{
    import_array();
    if (PyType_Ready(&DescType) < 0) return NULL;
    PyObject *m = PyModule_Create(&module);
    if (!m) return NULL;
    cli_set_embedded(1);
    EngineError = PyErr_NewExceptionWithDoc("walkbench.EngineError",
                                            "An engine's library failed (not a fall or a divergence: those are results)",
                                            PyExc_RuntimeError, NULL);
    if (!EngineError || PyModule_AddObjectRef(m, "EngineError", EngineError) < 0 ||
        PyModule_AddObjectRef(m, "Desc", (PyObject *)&DescType) < 0) {
        Py_DECREF(m);
        return NULL;
    }
    return m;
}
