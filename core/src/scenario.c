/* walkbench — scenario files (scenario.h), parsed with inih.
 *
 * inih reports syntax errors only by line number and calls our handler once
 * per key; the line number comes from our own reader (inih 55 as Debian
 * builds it has no INI_HANDLER_LINENO), which is why the text is fed through
 * ini_parse_stream rather than ini_parse.
 */
#include "walkbench/scenario.h"

#include "walkbench/fields.h"
#include "walkbench/report.h"

#include <cjson/cJSON.h>
#include <errno.h>
#include <ini.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Where each key got its value: a line of the file, an override, or none;
 * parser.where is index for index with the rows of wb_desc_fields. */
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
    int setting_line[WB_MAX_SETTINGS]; /* the file's line of each of desc's settings */
    origin where[WB_NFIELDS];
    int failed;            /* the handler recorded an error in err */
    int fail_line;         /* ... at this line */
    wb_error *err;
} parser;

/* The field [section] key and its index, or NULL. */
static const wb_field *find_key(const char *section, const char *key, int *index)
{
    const wb_field *f = wb_field_find(section, key);
    if (f && index) *index = (int)(f - wb_desc_fields);
    return f;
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

/* The engine whose setting [section] key is (an [engine.NAME] key or a
 * [run] alias). */
static const char *setting_engine(const char *section)
{
    return engine_section(section) ? section + strlen(ENGINE_SECTION) : "reference";
}

/* Stores an engine setting (an [engine.NAME] key or a [run] alias). */
static int add_engine_setting(wb_desc *d, const char *section, const char *key,
                              const char *value, const char *where, wb_error *err)
{
    return wb_desc_add_setting(d, setting_engine(section), key, value, where, err);
}

/* The index of d's setting ENGINE.KEY from index `from` on, or -1. */
static int find_setting(const wb_desc *d, int from, const char *engine, const char *key)
{
    for (int i = from; i < d->nsettings; ++i)
        if (!strcmp(d->settings[i].engine, engine) && !strcmp(d->settings[i].key, key)) return i;
    return -1;
}

/* Whether row i starts a new section of the table. */
static int section_starts(int i)
{
    return i == 0 || strcmp(wb_desc_fields[i].section, wb_desc_fields[i - 1].section) != 0;
}

/* A key's help with its unit: "leg mass [kg]", "foot radius [m] (0: point
 * foot)" (before a closing remark in parentheses). */
static void describe(const wb_field *f, char *buf, size_t len)
{
    const size_t n = strlen(f->help);
    const char *remark = n && f->help[n - 1] == ')' ? strstr(f->help, " (") : NULL;
    const int head = remark ? (int)(remark - f->help) : (int)n;
    if (strcmp(f->unit, "-") != 0)
        snprintf(buf, len, "%.*s [%s]%s", head, f->help, f->unit, f->help + head);
    else
        snprintf(buf, len, "%s", f->help);
}

static int known_section(const char *section)
{
    return engine_section(section) || wb_field_section_known(section);
}

static int handler(void *user, const char *section, const char *key, const char *value)
{
    parser *p = user;
    if (p->failed) return 1; /* only the first error is reported */
    p->fail_line = p->line;
    if (engine_section(section) || reference_alias(section, key)) {
        /* every setting so far is the file's: one given twice is refused
         * as a scenario key is (the last would win unseen) */
        const int twice = find_setting(&p->desc, 0, setting_engine(section), key);
        if (twice >= 0) {
            p->failed = 1;
            wb_fail(p->err, WB_ERR_INPUT, "%s:%d: %s.%s given twice (first at line %d)", p->name, p->line,
                    section, key, p->setting_line[twice]);
            return 0;
        }
        char where[WB_ERROR_LEN / 2];
        snprintf(where, sizeof where, "%s:%d", p->name, p->line);
        if (add_engine_setting(&p->desc, section, key, value, where, p->err) != WB_OK) {
            p->failed = 1;
            return 0;
        }
        p->setting_line[p->desc.nsettings - 1] = p->line;
        return 1;
    }
    int i = -1;
    const wb_field *k = find_key(section, key, &i);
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
    char why[128];
    if (!wb_field_parse(k, value, &p->desc, why, sizeof why)) {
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
        char list[160] = "";
        for (int i = 0; i < WB_NFIELDS; ++i)
            if (section_starts(i)) {
                const size_t at = strlen(list);
                snprintf(list + at, sizeof list - at, "%s, ", wb_desc_fields[i].section);
            }
        p->failed = 1;
        wb_fail(p->err, WB_ERR_INPUT, "%s:%d: unknown section [%s] (sections: %s" ENGINE_SECTION "NAME)",
                p->name, p->line, name, list);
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

/* inih's buffer holds a line, its newline and a NUL */
_Static_assert(WB_SCENARIO_MAX_LINE == INI_MAX_LINE - 2, "WB_SCENARIO_MAX_LINE is inih's line buffer");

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
        } else if (++col > WB_SCENARIO_MAX_LINE) {
            return wb_fail(err, WB_ERR_INPUT, "%s:%d: line longer than %d characters (inih's limit)",
                           p->name, line, WB_SCENARIO_MAX_LINE);
        }
    }
    return WB_OK;
}

int wb_scenario_engine_key(const char *key, char *engine, size_t n, const char **param)
{
    const char *dot = strrchr(key, '.');
    char section[64];
    if (!dot || (size_t)(dot - key) >= sizeof section) return 0;
    snprintf(section, sizeof section, "%.*s", (int)(dot - key), key);
    if (!engine_section(section) && !reference_alias(section, dot + 1)) return 0;
    snprintf(engine, n, "%s", setting_engine(section));
    *param = dot + 1;
    return 1;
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
                       "override %s: expected section.key=value", assignment);
    char section[64], key[64];
    size_t ns = (size_t)(dot - assignment), nk = (size_t)(eq - dot - 1);
    if (ns == 0 || nk == 0 || ns >= sizeof section || nk >= sizeof key)
        return wb_fail(p->err, WB_ERR_INPUT,
                       "override %s: expected section.key=value", assignment);
    memcpy(section, assignment, ns);
    section[ns] = '\0';
    memcpy(key, dot + 1, nk);
    key[nk] = '\0';
    if (engine_section(section) || reference_alias(section, key)) {
        char where[WB_ERROR_LEN / 2];
        snprintf(where, sizeof where, "override %.200s", assignment);
        return add_engine_setting(&p->desc, section, key, eq + 1, where, p->err);
    }
    int i = -1;
    const wb_field *k = find_key(section, key, &i);
    if (!k)
        return wb_fail(p->err, WB_ERR_INPUT, "override %s: unknown %s %s%s%s",
                       assignment, known_section(section) ? "key" : "section",
                       section, known_section(section) ? "." : "",
                       known_section(section) ? key : "");
    char why[128];
    if (!wb_field_parse(k, eq + 1, &p->desc, why, sizeof why))
        return wb_fail(p->err, WB_ERR_INPUT, "override %s: %s.%s = '%s' %s",
                       assignment, section, key, eq + 1, why);
    p->where[i].line = -1;
    p->where[i].text = assignment;
    return WB_OK;
}

/* A key that inherits (leg 2's from [model]) takes its source's value
 * unless it was set itself. */
static void copy_inherited(parser *p)
{
    for (int i = 0; i < WB_NFIELDS; ++i) {
        const wb_field *f = &wb_desc_fields[i], *from = wb_field_source(f);
        if (from && p->where[i].line == 0) wb_field_put(f, &p->desc, wb_field_get(from, &p->desc));
    }
}

static int finish(parser *p, wb_desc *out)
{
    for (int i = 0; i < WB_NFIELDS; ++i) {
        const wb_field *f = &wb_desc_fields[i];
        if (f->required && p->where[i].line == 0) {
            char what[160];
            describe(f, what, sizeof what);
            return wb_fail(p->err, WB_ERR_INPUT, "%s:%d: missing required key %s.%s (%s)", p->name,
                           p->line, f->section, f->key, what);
        }
    }
    copy_inherited(p);
    const char *sec = NULL, *key = NULL;
    wb_error why;
    why.msg[0] = '\0';
    if (wb_desc_validate(&p->desc, &why, &sec, &key) != WB_OK) {
        int i = -1;
        find_key(sec, key, &i);
        /* An inherited value has the origin of its source's key. */
        const wb_field *from = i >= 0 ? wb_field_source(&wb_desc_fields[i]) : NULL;
        if (from && p->where[i].line == 0) find_key(from->section, from->key, &i);
        const origin *o = i >= 0 ? &p->where[i] : NULL;
        if (o && o->line > 0)
            return wb_fail(p->err, WB_ERR_INPUT, "%s:%d: %s", p->name, o->line, why.msg);
        if (o && o->line < 0)
            return wb_fail(p->err, WB_ERR_INPUT, "override %s: %s", o->text, why.msg);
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
    char *buf = NULL;
    size_t len = 0;
    int rc = wb_read_input(path, WB_INPUT_MAX, "a scenario", &buf, &len, err);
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
        const int same = memcmp(&d->leg[0], &d->leg[1], sizeof d->leg[0]) == 0;
        for (int i = 0; same && i < WB_NFIELDS; ++i) {
            const wb_field *f = &wb_desc_fields[i], *from = wb_field_source(f);
            int j = -1;
            if (from && find_key(from->section, from->key, &j) && p->where[j].line == -1)
                wb_field_put(f, &p->desc, wb_field_get(from, &p->desc));
        }
        const char *sec = NULL, *key = NULL;
        wb_error why;
        if (wb_desc_validate(&p->desc, &why, &sec, &key) != WB_OK)
            rc = wb_fail(err, WB_ERR_INPUT, "override %s: %s", assignment, why.msg);
        else
            *d = p->desc;
    }
    free(p);
    return rc;
}

/* text as lines of at most `width` characters after an indent of `indent`
 * spaces, the first line led by `lead` (which the indent includes). */
static void print_wrapped(FILE *out, int indent, const char *lead, const char *text, int width)
{
    int col = fprintf(out, "%*s%s", indent - (int)strlen(lead), "", lead);
    while (*text) {
        const size_t word = strcspn(text, " ");
        if (col > indent && col + 1 + (int)word > width) col = fprintf(out, "\n%*s", indent, "") - 1;
        else if (col > indent) col += fprintf(out, " ");
        col += fprintf(out, "%.*s", (int)word, text);
        text += word;
        while (*text == ' ') ++text;
    }
    fprintf(out, "\n");
}

void wb_scenario_print_keys(FILE *out)
{
    for (int i = 0; i < WB_NFIELDS; ++i) {
        const wb_field *f = &wb_desc_fields[i], *from = wb_field_source(f);
        if (section_starts(i)) fprintf(out, "  [%s]\n", f->section);
        char what[160], range[96], def[48];
        describe(f, what, sizeof what);
        wb_field_range(f, range, sizeof range);
        wb_field_text(f, f->def, def, sizeof def);
        fprintf(out, "    %-11s %s%s%s  (", f->key, what, range[0] ? "; " : "", range);
        if (f->required)
            fprintf(out, "required)\n");
        else if (from)
            fprintf(out, "default: %s.%s)\n", from->section, from->key);
        else
            fprintf(out, "default %s)\n", def);
        /* a bound's reason, once for the rows in a row that share it (the
         * initial rates) and not again for the keys that inherit (leg 2's) */
        if (f->why && !from && !(i > 0 && wb_desc_fields[i - 1].why == f->why))
            print_wrapped(out, 16, "why: ", f->why, 100);
    }
    fprintf(out, "  [" ENGINE_SECTION "NAME]\n"
                 "    KEY         a parameter of engine NAME, as 'walkbench engines' lists them;\n"
                 "                [run] rtol, atol and max_step are the reference's\n");
}

int wb_scenario_dump(FILE *out, const wb_desc *d)
{
    fprintf(out, "; walkbench scenario: every key of the description");
    if (d->name[0]) {
        fprintf(out, " loaded from ");
        for (const char *c = d->name; *c; ++c) fputc((unsigned char)*c < ' ' ? '?' : *c, out);
    }
    fprintf(out, "\n");
    for (int i = 0; i < WB_NFIELDS; ++i) {
        const wb_field *f = &wb_desc_fields[i], *from = wb_field_source(f);
        const double v = wb_field_get(f, d);
        char text[48];
        wb_field_text(f, v, text, sizeof text);
        if (section_starts(i)) fprintf(out, "\n[%s]\n", f->section);
        /* A key equal to the one it inherits from stays inherited (so that
         * --set on its source moves both, as in the file it came from). */
        if (from && !memcmp((const char *)d + f->offset, (const char *)d + from->offset, wb_field_size(f)))
            fprintf(out, "; %s = %s  (as %s.%s)\n", f->key, text, from->section, from->key);
        else
            fprintf(out, "%s = %s\n", f->key, text);
    }
    /* each ENGINE.KEY once, with the value that wins (the last: a file
     * refuses a key twice), in their order */
    const char *section = NULL;
    for (int i = 0; i < d->nsettings; ++i) {
        const wb_setting *s = &d->settings[i];
        if (find_setting(d, i + 1, s->engine, s->key) >= 0) continue;
        if (!section || strcmp(section, s->engine) != 0) fprintf(out, "\n[" ENGINE_SECTION "%s]\n", s->engine);
        section = s->engine;
        fprintf(out, "%s = %s\n", s->key, s->value);
    }
    return ferror(out) ? WB_ERR_IO : WB_OK;
}

/* The first member name of object o that another member has too, or NULL. */
static const char *twice_named(const cJSON *o)
{
    for (const cJSON *a = cJSON_IsObject(o) ? o->child : NULL; a; a = a->next)
        for (const cJSON *b = a->next; b; b = b->next)
            if (a->string && b->string && !strcmp(a->string, b->string)) return a->string;
    return NULL;
}

int wb_settings_load(const char *path, wb_desc *d, wb_error *err)
{
    size_t len = 0;
    char *text = NULL;
    const int read = wb_read_input(path, WB_INPUT_MAX, "a settings file", &text, &len, err);
    if (read != WB_OK) return read;
    cJSON *j = cJSON_ParseWithLength(text, len);
    free(text);
    if (!j) return wb_fail(err, WB_ERR_INPUT, "%s: not a JSON file", path);
    const cJSON *all = cJSON_GetObjectItemCaseSensitive(j, "settings");
    int rc = WB_OK;
    wb_desc out = *d;
    const char *twice = NULL;
    /* cJSON keeps every member of a name given twice and finds the first:
     * one given twice is refused, as in a scenario file */
    if ((twice = twice_named(j)))
        rc = wb_fail(err, WB_ERR_INPUT, "%s: \"%.60s\" given twice", path, twice);
    else if (!cJSON_IsObject(all))
        rc = wb_fail(err, WB_ERR_INPUT, "%s: no \"settings\" object ({\"ENGINE\": {\"KEY\": VALUE}}, as calibrate.json has)",
                     path);
    else if ((twice = twice_named(all)))
        rc = wb_fail(err, WB_ERR_INPUT, "%s: settings.%.60s given twice", path, twice);
    const cJSON *eng = NULL;
    if (rc == WB_OK) cJSON_ArrayForEach(eng, all) {
        const cJSON *kv = NULL;
        if (!cJSON_IsObject(eng)) {
            rc = wb_fail(err, WB_ERR_INPUT, "%s: settings.%s: expected an object of KEY: VALUE", path, eng->string);
            break;
        }
        if ((twice = twice_named(eng))) {
            rc = wb_fail(err, WB_ERR_INPUT, "%s: settings.%.60s.%.60s given twice", path, eng->string, twice);
            break;
        }
        cJSON_ArrayForEach(kv, eng) {
            char where[192], number[48];
            snprintf(where, sizeof where, "%.118s: settings.%.30s.%.30s", path, eng->string, kv->string);
            const char *value = kv->valuestring;
            if (cJSON_IsNumber(kv)) {
                wb_format_number(kv->valuedouble, number, sizeof number);
                value = number;
            } else if (!cJSON_IsString(kv)) {
                rc = wb_fail(err, WB_ERR_INPUT, "%s: expected a number or a string", where);
                break;
            }
            if ((rc = wb_desc_add_setting(&out, eng->string, kv->string, value, where, err)) != WB_OK) break;
        }
        if (rc != WB_OK) break;
    }
    cJSON_Delete(j);
    if (rc == WB_OK) *d = out;
    return rc;
}
