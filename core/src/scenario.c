/* walkbench — scenario files (scenario.h), parsed with inih.
 *
 * inih reports syntax errors only by line number and calls our handler once
 * per key; the line number comes from our own reader (inih 55 as Debian
 * builds it has no INI_HANDLER_LINENO), which is why the text is fed through
 * ini_parse_stream rather than ini_parse.
 */
#include "walkbench/scenario.h"

#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

typedef enum { T_DOUBLE, T_INT, T_BOOL, T_SHAPE } key_type;

typedef struct key_def {
    const char *section;
    const char *key;
    key_type type;
    size_t offset;  /* into wb_desc */
    int required;
    const char *help;
} key_def;

#define D(f) offsetof(wb_desc, f)
/* Leg keys of [model] set leg[0] and, unless [leg2] sets them, leg[1]. */
static const key_def KEYS[] = {
    {"model", "m", T_DOUBLE, D(leg[0].m), 1, "leg mass [kg]"},
    {"model", "l", T_DOUBLE, D(leg[0].l), 1, "leg length, hip to foot bottom [m]"},
    {"model", "c", T_DOUBLE, D(leg[0].c), 1, "hip to leg centre of mass [m]"},
    {"model", "r", T_DOUBLE, D(leg[0].r), 1, "foot radius [m] (0: point foot)"},
    {"model", "J", T_DOUBLE, D(leg[0].J), 1, "leg inertia about its centre of mass [kg m^2]"},
    {"model", "gamma", T_DOUBLE, D(gamma), 1, "ramp slope [rad]"},
    {"model", "g", T_DOUBLE, D(g), 0, "gravity [m/s^2] (9.8)"},
    {"model", "M", T_DOUBLE, D(M), 0, "hip point mass [kg] (0)"},
    {"leg2", "m", T_DOUBLE, D(leg[1].m), 0, "leg 2 mass [kg]"},
    {"leg2", "l", T_DOUBLE, D(leg[1].l), 0, "leg 2 length [m]"},
    {"leg2", "c", T_DOUBLE, D(leg[1].c), 0, "leg 2 hip to centre of mass [m]"},
    {"leg2", "r", T_DOUBLE, D(leg[1].r), 0, "leg 2 foot radius [m]"},
    {"leg2", "J", T_DOUBLE, D(leg[1].J), 0, "leg 2 inertia [kg m^2]"},
    {"contact", "k", T_DOUBLE, D(contact.k), 1, "Hertz stiffness [kg m^-1/2 s^-2]"},
    {"contact", "c", T_DOUBLE, D(contact.c), 1, "Hertz damping [kg m^-3/2 s^-1]"},
    {"contact", "vs", T_DOUBLE, D(contact.vs), 1, "slip speed of the static peak [m/s]"},
    {"contact", "vd", T_DOUBLE, D(contact.vd), 1, "slip speed of full kinetic friction [m/s]"},
    {"contact", "mus", T_DOUBLE, D(contact.mus), 1, "static peak friction coefficient"},
    {"contact", "mud", T_DOUBLE, D(contact.mud), 1, "kinetic friction coefficient"},
    {"contact", "enabled", T_BOOL, D(contact.enabled), 0, "contact forces on (true)"},
    {"foot", "shape", T_SHAPE, D(foot.shape), 0, "sphere (the paper's, radius model.r), capsule or box"},
    {"foot", "radius", T_DOUBLE, D(foot.radius), 0, "capsule radius [m]"},
    {"foot", "length", T_DOUBLE, D(foot.length), 0, "capsule or box length along the walk [m]"},
    {"foot", "height", T_DOUBLE, D(foot.height), 0, "box height along the leg [m]"},
    {"foot", "width", T_DOUBLE, D(foot.width), 0, "box width out of the plane [m]"},
    {"initial", "theta1", T_DOUBLE, D(init.theta1), 1, "leg 1 angle [rad]"},
    {"initial", "theta2", T_DOUBLE, D(init.theta2), 1, "leg 2 angle [rad]"},
    {"initial", "x0", T_DOUBLE, D(init.x0), 1, "hip x [m]"},
    {"initial", "y0", T_DOUBLE, D(init.y0), 1, "hip y [m]"},
    {"initial", "omega1", T_DOUBLE, D(init.omega1), 1, "leg 1 rate [rad/s]"},
    {"initial", "omega2", T_DOUBLE, D(init.omega2), 1, "leg 2 rate [rad/s]"},
    {"initial", "vx0", T_DOUBLE, D(init.vx0), 1, "hip x velocity [m/s]"},
    {"initial", "vy0", T_DOUBLE, D(init.vy0), 1, "hip y velocity [m/s]"},
    {"run", "time", T_DOUBLE, D(run.time), 0, "simulated time limit [s] (20)"},
    {"run", "steps", T_INT, D(run.steps), 0, "stop after N heel strikes (0: no limit)"},
    {"run", "output_dt", T_DOUBLE, D(run.output_dt), 0, "trajectory sample spacing [s] (0: every step)"},
    {"run", "period_tol", T_DOUBLE, D(run.period_tol), 0, "relative tolerance of the period-n test"},
    {"run", "quiet", T_DOUBLE, D(run.quiet), 0, "fallen after this long without a heel strike [s] (3)"},
};
#undef D
enum { NKEYS = sizeof KEYS / sizeof KEYS[0] };

/* Where each key got its value: a line of the file, an override, or none. */
typedef struct origin {
    int line;          /* > 0: file line; 0: not set; -1: override */
    const char *text;  /* the override's text when line == -1 */
} origin;

typedef struct parser {
    const char *name;
    const char *text;
    size_t len, pos;
    int line;              /* lines handed to inih so far */
    wb_desc desc;
    origin where[NKEYS];
    int failed;            /* the handler recorded an error in err */
    int fail_line;         /* ... at this line */
    wb_error *err;
} parser;

static const key_def *find_key(const char *section, const char *key, int *index)
{
    for (int i = 0; i < NKEYS; ++i)
        if (strcmp(KEYS[i].section, section) == 0 && strcmp(KEYS[i].key, key) == 0) {
            if (index) *index = i;
            return &KEYS[i];
        }
    return NULL;
}

/* An engine's section: [engine.NAME]. */
#define ENGINE_SECTION "engine."

static int engine_section(const char *section)
{
    return strncmp(section, ENGINE_SECTION, strlen(ENGINE_SECTION)) == 0 &&
           section[strlen(ENGINE_SECTION)] != '\0';
}

/* Keys of [run] that older scenario files use for the reference core's
 * tolerances: they are the reference engine's parameters now. */
static int reference_alias(const char *section, const char *key)
{
    return strcmp(section, "run") == 0 &&
           (!strcmp(key, "rtol") || !strcmp(key, "atol") || !strcmp(key, "max_step"));
}

/* Stores an engine setting (an [engine.NAME] key or a [run] alias). */
static int add_engine_setting(wb_desc *d, const char *section, const char *key,
                              const char *value, const char *where, wb_error *err)
{
    const char *engine = engine_section(section) ? section + strlen(ENGINE_SECTION) : "reference";
    return wb_desc_add_setting(d, engine, key, value, where, err);
}

static int known_section(const char *section)
{
    if (engine_section(section)) return 1;
    for (int i = 0; i < NKEYS; ++i)
        if (strcmp(KEYS[i].section, section) == 0) return 1;
    return 0;
}

/* Parses value into the field of key k.  Returns NULL or the reason. */
static const char *set_value(wb_desc *d, const key_def *k, const char *value)
{
    char *field = (char *)d + k->offset;
    char *end = NULL;
    errno = 0;
    switch (k->type) {
    case T_DOUBLE: {
        double v = strtod(value, &end);
        if (end == value || *end != '\0') return "is not a number";
        if (!isfinite(v)) return "must be a finite number (not NaN or infinity)";
        if (errno == ERANGE && fabs(v) > 1.0) return "is out of the range of a double";
        memcpy(field, &v, sizeof v);
        return NULL;
    }
    case T_INT: {
        long v = strtol(value, &end, 10);
        if (end == value || *end != '\0') return "is not a whole number";
        if (errno == ERANGE || v < 0 || v > INT32_MAX) return "must be a whole number from 0 to 2147483647";
        int iv = (int)v;
        memcpy(field, &iv, sizeof iv);
        return NULL;
    }
    case T_SHAPE: {
        wb_foot_shape sh;
        if (!strcmp(value, "sphere")) sh = WB_FOOT_SPHERE;
        else if (!strcmp(value, "capsule")) sh = WB_FOOT_CAPSULE;
        else if (!strcmp(value, "box")) sh = WB_FOOT_BOX;
        else return "must be sphere, capsule or box";
        memcpy(field, &sh, sizeof sh);
        return NULL;
    }
    case T_BOOL: {
        int b;
        if (!strcasecmp(value, "true") || !strcasecmp(value, "yes") ||
            !strcasecmp(value, "on") || !strcmp(value, "1"))
            b = 1;
        else if (!strcasecmp(value, "false") || !strcasecmp(value, "no") ||
                 !strcasecmp(value, "off") || !strcmp(value, "0"))
            b = 0;
        else
            return "must be true or false";
        memcpy(field, &b, sizeof b);
        return NULL;
    }
    }
    return "has an unknown type";
}

static int handler(void *user, const char *section, const char *key, const char *value)
{
    parser *p = user;
    if (p->failed) return 1; /* only the first error is reported */
    p->fail_line = p->line;
    if (engine_section(section) || reference_alias(section, key)) {
        char where[WB_ERROR_LEN / 2];
        snprintf(where, sizeof where, "%s:%d", p->name, p->line);
        if (add_engine_setting(&p->desc, section, key, value, where, p->err) != WB_OK) {
            p->failed = 1;
            return 0;
        }
        return 1;
    }
    int i = -1;
    const key_def *k = find_key(section, key, &i);
    if (!k) {
        p->failed = 1;
        if (!known_section(section))
            wb_fail(p->err, WB_ERR_INPUT, "%s:%d: unknown section [%s] (key %s)",
                    p->name, p->line, section, key);
        else
            wb_fail(p->err, WB_ERR_INPUT, "%s:%d: unknown key %s.%s",
                    p->name, p->line, section, key);
        return 0;
    }
    if (p->where[i].line > 0) {
        p->failed = 1;
        wb_fail(p->err, WB_ERR_INPUT,
                "%s:%d: %s.%s given twice (first at line %d)", p->name, p->line,
                section, key, p->where[i].line);
        return 0;
    }
    const char *why = set_value(&p->desc, k, value);
    if (why) {
        p->failed = 1;
        wb_fail(p->err, WB_ERR_INPUT, "%s:%d: %s.%s = '%s' %s", p->name,
                p->line, section, key, value, why);
        return 0;
    }
    p->where[i].line = p->line;
    return 1;
}

/* A section header's name must be known even when no key follows it (inih
 * reports sections to the handler only with their keys). */
static void check_section_line(parser *p, const char *line)
{
    while (*line == ' ' || *line == '\t') ++line;
    if (*line != '[' || p->failed) return;
    p->fail_line = p->line;
    const char *end = strchr(line, ']');
    if (!end) return; /* inih reports the syntax error */
    char name[64];
    const size_t n = (size_t)(end - line - 1);
    if (n >= sizeof name) {
        p->failed = 1;
        wb_fail(p->err, WB_ERR_INPUT, "%s:%d: unknown section [%.*s]", p->name, p->line,
                (int)(n > 40 ? 40 : n), line + 1);
        return;
    }
    memcpy(name, line + 1, n);
    name[n] = '\0';
    if (!known_section(name)) {
        p->failed = 1;
        wb_fail(p->err, WB_ERR_INPUT,
                "%s:%d: unknown section [%s] (sections: model, leg2, contact, foot, initial, run, "
                "engine.NAME)",
                p->name, p->line, name);
    }
}

/* inih's line reader over the text in memory; counts lines. */
static char *reader(char *str, int num, void *stream)
{
    parser *p = stream;
    if (p->pos >= p->len) return NULL;
    int n = 0;
    while (p->pos < p->len && n < num - 1) {
        char ch = p->text[p->pos++];
        str[n++] = ch;
        if (ch == '\n') break;
    }
    str[n] = '\0';
    p->line++;
    check_section_line(p, str);
    return str;
}

/* inih splits lines longer than its buffer and stops at NUL bytes: refuse
 * both up front, so every reported line number is a real one. */
static int prescan(const parser *p, wb_error *err)
{
    int line = 1;
    size_t col = 0;
    for (size_t i = 0; i < p->len; ++i) {
        char ch = p->text[i];
        if (ch == '\0')
            return wb_fail(err, WB_ERR_INPUT, "%s:%d: NUL byte in a text file", p->name, line);
        if (ch == '\n') {
            ++line;
            col = 0;
        } else if (++col >= (size_t)INI_MAX_LINE - 1) {
            return wb_fail(err, WB_ERR_INPUT, "%s:%d: line longer than %d characters",
                           p->name, line, INI_MAX_LINE - 2);
        }
    }
    return WB_OK;
}

/* Applies "section.key=value"; returns WB_OK or an error naming the override. */
static int apply_override(parser *p, const char *assignment)
{
    const char *eq = strchr(assignment, '=');
    /* The key follows the last dot: engine.NAME.KEY=V is [engine.NAME] KEY. */
    const char *dot = NULL;
    for (const char *c = assignment; eq && c < eq; ++c)
        if (*c == '.') dot = c;
    if (!eq || !dot)
        return wb_fail(p->err, WB_ERR_INPUT,
                       "--set %s: expected section.key=value", assignment);
    char section[64], key[64];
    size_t ns = (size_t)(dot - assignment), nk = (size_t)(eq - dot - 1);
    if (ns == 0 || nk == 0 || ns >= sizeof section || nk >= sizeof key)
        return wb_fail(p->err, WB_ERR_INPUT,
                       "--set %s: expected section.key=value", assignment);
    memcpy(section, assignment, ns);
    section[ns] = '\0';
    memcpy(key, dot + 1, nk);
    key[nk] = '\0';
    if (engine_section(section) || reference_alias(section, key)) {
        char where[WB_ERROR_LEN / 2];
        snprintf(where, sizeof where, "--set %.200s", assignment);
        return add_engine_setting(&p->desc, section, key, eq + 1, where, p->err);
    }
    int i = -1;
    const key_def *k = find_key(section, key, &i);
    if (!k)
        return wb_fail(p->err, WB_ERR_INPUT, "--set %s: unknown %s %s%s%s",
                       assignment, known_section(section) ? "key" : "section",
                       section, known_section(section) ? "." : "",
                       known_section(section) ? key : "");
    const char *why = set_value(&p->desc, k, eq + 1);
    if (why)
        return wb_fail(p->err, WB_ERR_INPUT, "--set %s: %s.%s = '%s' %s",
                       assignment, section, key, eq + 1, why);
    p->where[i].line = -1;
    p->where[i].text = assignment;
    return WB_OK;
}

/* Leg 2 takes leg 1's value for every leg key [leg2] did not set. */
static void copy_leg_defaults(parser *p)
{
    for (int i = 0; i < NKEYS; ++i) {
        if (strcmp(KEYS[i].section, "model") != 0) continue;
        int j = -1;
        if (!find_key("leg2", KEYS[i].key, &j) || p->where[j].line != 0) continue;
        memcpy((char *)&p->desc + KEYS[j].offset,
               (const char *)&p->desc + KEYS[i].offset, sizeof(double));
    }
}

static int finish(parser *p, wb_desc *out)
{
    for (int i = 0; i < NKEYS; ++i)
        if (KEYS[i].required && p->where[i].line == 0)
            return wb_fail(p->err, WB_ERR_INPUT, "%s:%d: missing required key %s.%s (%s)",
                           p->name, p->line, KEYS[i].section, KEYS[i].key, KEYS[i].help);
    copy_leg_defaults(p);
    const char *sec = NULL, *key = NULL;
    wb_error why;
    why.msg[0] = '\0';
    if (wb_desc_validate(&p->desc, &why, &sec, &key) != WB_OK) {
        int i = -1;
        find_key(sec, key, &i);
        /* A derived leg-2 value inherits the origin of its [model] key. */
        if (i >= 0 && p->where[i].line == 0 && strcmp(sec, "leg2") == 0)
            find_key("model", key, &i);
        const origin *o = i >= 0 ? &p->where[i] : NULL;
        if (o && o->line > 0)
            return wb_fail(p->err, WB_ERR_INPUT, "%s:%d: %s", p->name, o->line, why.msg);
        if (o && o->line < 0)
            return wb_fail(p->err, WB_ERR_INPUT, "--set %s: %s", o->text, why.msg);
        return wb_fail(p->err, WB_ERR_INPUT, "%s: %s (default value)", p->name, why.msg);
    }
    snprintf(p->desc.name, sizeof p->desc.name, "%s", p->name);
    *out = p->desc;
    return WB_OK;
}

int wb_scenario_parse(const char *name, const char *text, size_t len,
                      const char *const *overrides, int n, wb_desc *out,
                      wb_error *err)
{
    parser *p = calloc(1, sizeof *p);
    if (!p) return wb_fail(err, WB_ERR_NOMEM, "%s: out of memory", name);
    p->name = name;
    p->text = text;
    p->len = len;
    p->desc = wb_desc_default();
    p->err = err;
    int rc = prescan(p, err);
    if (rc == WB_OK) {
        int line = ini_parse_stream(reader, p, handler, p);
        if (p->failed && !(line > 0 && line < p->fail_line)) {
            rc = WB_ERR_INPUT;
        } else if (line > 0) {
            rc = wb_fail(err, WB_ERR_INPUT,
                         "%s:%d: syntax error: expected [section] or key = value",
                         name, line);
        } else if (line < 0) {
            rc = wb_fail(err, WB_ERR_NOMEM, "%s: out of memory while parsing", name);
        }
    }
    for (int i = 0; rc == WB_OK && i < n; ++i) rc = apply_override(p, overrides[i]);
    if (rc == WB_OK) rc = finish(p, out);
    free(p);
    return rc;
}

int wb_scenario_load(const char *path, const char *const *overrides, int n,
                     wb_desc *out, wb_error *err)
{
    FILE *f = fopen(path, "rb");
    if (!f) return wb_fail(err, WB_ERR_INPUT, "%s: cannot open: %s", path, strerror(errno));
    size_t cap = 4096, len = 0;
    char *buf = malloc(cap);
    int rc = WB_OK;
    while (buf) {
        size_t got = fread(buf + len, 1, cap - len, f);
        len += got;
        if (len < cap) break;
        if (cap >= ((size_t)1 << 24)) {
            rc = wb_fail(err, WB_ERR_INPUT, "%s: larger than 16 MiB: not a scenario", path);
            break;
        }
        char *bigger = realloc(buf, cap *= 2);
        if (!bigger) free(buf);
        buf = bigger;
    }
    if (!buf) rc = wb_fail(err, WB_ERR_NOMEM, "%s: out of memory", path);
    else if (rc == WB_OK && ferror(f)) rc = wb_fail(err, WB_ERR_INPUT, "%s: read error", path);
    fclose(f);
    if (rc == WB_OK) rc = wb_scenario_parse(path, buf, len, overrides, n, out, err);
    free(buf);
    return rc;
}

int wb_scenario_override(wb_desc *d, const char *assignment, wb_error *err)
{
    parser *p = calloc(1, sizeof *p);
    if (!p) return wb_fail(err, WB_ERR_NOMEM, "out of memory");
    p->name = d->name;
    p->desc = *d;
    p->err = err;
    int rc = apply_override(p, assignment);
    if (rc == WB_OK) {
        /* A [model] leg key moves both legs while they are alike, as it
         * does in a file without a [leg2] section. */
        int same = memcmp(&d->leg[0], &d->leg[1], sizeof d->leg[0]) == 0;
        for (int i = 0; i < NKEYS; ++i) {
            int j = -1;
            if (p->where[i].line != -1 || strcmp(KEYS[i].section, "model") != 0) continue;
            if (same && find_key("leg2", KEYS[i].key, &j))
                memcpy((char *)&p->desc + KEYS[j].offset,
                       (const char *)&p->desc + KEYS[i].offset, sizeof(double));
        }
        const char *sec = NULL, *key = NULL;
        wb_error why;
        if (wb_desc_validate(&p->desc, &why, &sec, &key) != WB_OK)
            rc = wb_fail(err, WB_ERR_INPUT, "--set %s: %s", assignment, why.msg);
        else
            *d = p->desc;
    }
    free(p);
    return rc;
}

void wb_scenario_print_keys(FILE *f)
{
    const char *last = "";
    for (int i = 0; i < NKEYS; ++i) {
        if (strcmp(last, KEYS[i].section) != 0) {
            fprintf(f, "  [%s]\n", KEYS[i].section);
            last = KEYS[i].section;
        }
        fprintf(f, "    %-11s %s%s\n", KEYS[i].key, KEYS[i].help,
                KEYS[i].required ? "  (required)" : "");
    }
}
