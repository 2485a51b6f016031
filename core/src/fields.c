/* walkbench — the table of scenario keys and its accessors (fields.h). */
#include "walkbench/fields.h"

#include "walkbench/roles.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* INT, BOOL and CHOICE values are stored as int. */
_Static_assert(sizeof(wb_foot_shape) == sizeof(int), "an enum field must be int-sized");
_Static_assert(sizeof(wb_friction_curve) == sizeof(int), "an enum field must be int-sized");

static const char *const FOOT_SHAPES[] = {"sphere", "capsule", "box", NULL};
static const char *const FRICTION_CURVES[] = {"adams", "hollars", NULL};

#define AT(member) offsetof(wb_desc, member)
#define TEXT_(x) #x
#define TEXT(x) TEXT_(x) /* a bound's constant in a range's text */
#define ABOVE(x) .lo = (x), .bounds = WB_LO_OPEN
#define FROM(x) .lo = (x), .bounds = WB_LO_CLOSED

/* The reasons for the bounds that keep a problem resolvable (desc.h;
 * docs/model.md §1, "Bounds", has their measurements). */
#define FOOT_RADIUS_WHY                                                                             \
    "a smaller round foot is a point foot to every digit reported, and near a touch its guard is "   \
    "a number of r's size whose products underflow in CVODE's root test (r = 1e-314 never finished)"
#define SLIP_BAND_WHY                                                                               \
    "a narrower band of the friction law is below the velocity error an integrator admits at rtol " \
    "1e-6 on speeds of 1 m/s: at vs = 1e-8 CVODE fails, below 1e-12 it takes steps of 1e-14 s"
#define TURN_WHY                                                                                    \
    "one turn either way names every pose; beyond, an angle only loses digits (its rounding is a "   \
    "radian at 4.5e15 rad, and 1e300 hung the 3-D engines' unwrapping of their rotations)"
#define RATE_WHY                                                                                    \
    "a hundred times the pendulum's rate sqrt(g/l) or speed sqrt(g l) is hundreds of times the "     \
    "energy m g l, no walk, and the integrator's work grows with it (omega1 = 1e8 rad/s: 86 s for "  \
    "10 ms)"

/* One leg's five keys: [model]'s for leg 1 (leg 2 too unless [leg2] sets
 * them), [leg2]'s for leg 2.  Defaults: Table I of the paper (docs/model.md §1). */
#define LEG_FIELDS(sec, i, req, inh, who, path)                                                        \
    {.section = sec, .key = "m", .type = WB_FIELD_REAL, .offset = AT(leg[i].m), .unit = "kg",        \
     .required = req, .def = 1.0, .inherit = inh, ABOVE(0), .what = "a leg's mass",                \
     .json = path "m_kg", .help = who " mass"},                                                     \
    {.section = sec, .key = "l", .type = WB_FIELD_REAL, .offset = AT(leg[i].l), .unit = "m",         \
     .required = req, .def = 0.4, .inherit = inh, ABOVE(0), .what = "a leg's length",              \
     .json = path "l_m", .help = who " length, hip to the foot's lowest point"},                    \
    {.section = sec, .key = "c", .type = WB_FIELD_REAL, .offset = AT(leg[i].c), .unit = "m",         \
     .required = req, .def = 0.1, .inherit = inh, .range = "0 <= c <= l", .json = path "c_m",       \
     .help = "hip to " who " centre of mass"},                                                        \
    {.section = sec, .key = "r", .type = WB_FIELD_REAL, .offset = AT(leg[i].r), .unit = "m",         \
     .required = req, .def = 0.08, .inherit = inh,                                                  \
     .range = "0, or " TEXT(WB_FOOT_RADIUS_MIN_REL) " l <= r < l", .why = FOOT_RADIUS_WHY,          \
     .json = path "r_m", .help = who " foot radius (0: point foot)"},                               \
    {.section = sec, .key = "J", .type = WB_FIELD_REAL, .offset = AT(leg[i].J), .unit = "kg m^2",    \
     .required = req, .def = 0.0096, .inherit = inh, FROM(0), .what = "a moment of inertia",       \
     .json = path "J_kgm2", .help = who " inertia about its centre of mass (m c^2 + J > 0)"}

/* The initial state's keys: required; a position any finite value (rule
 * ANY), an angle within a turn of hanging straight down (TURN_RULE), a
 * rate or the hip's velocity within WB_INITIAL_RATE_MAX of the pendulum's
 * (RATE_RULE, SPEED_RULE: the text of a rule that wb_desc_validate
 * checks). */
#define INITIAL(k, member, u, d, name, text, rule)                                                 \
    {.section = "initial", .key = k, .type = WB_FIELD_REAL, .offset = AT(init.member), .unit = u,   \
     .required = 1, .def = d, rule, .json = "initial." name, .help = text}
#define ANY .range = NULL
#define TURN_RULE(k)                                                                               \
    .lo = -2 * M_PI, .hi = 2 * M_PI, .bounds = WB_LO_CLOSED | WB_HI_CLOSED,                         \
    .range = "|" k "| <= 2 pi", .what = "a leg angle", .why = TURN_WHY,                            \
    .why_bound = WB_LO_CLOSED | WB_HI_CLOSED
#define RATE_RULE(k)                                                                               \
    .range = "|" k "| <= " TEXT(WB_INITIAL_RATE_MAX) " sqrt(g/l), l the shorter leg", .why = RATE_WHY
#define SPEED_RULE(k)                                                                              \
    .range = "|" k "| <= " TEXT(WB_INITIAL_RATE_MAX) " sqrt(g l), l the longer leg", .why = RATE_WHY

static const wb_field FIELDS[] = {
    LEG_FIELDS("model", 0, 1, NULL, "leg", "legs.0."),
    {.section = "model", .key = "gamma", .type = WB_FIELD_REAL, .offset = AT(gamma), .unit = "rad",
     .required = 1, .def = 0.02, .lo = -M_PI / 2, .hi = M_PI / 2, .bounds = WB_LO_OPEN | WB_HI_OPEN,
     .range = "|gamma| < pi/2", .what = "the slope", .json = "gamma_rad", .help = "ramp slope"},
    {.section = "model", .key = "g", .type = WB_FIELD_REAL, .offset = AT(g), .unit = "m/s^2",
     .def = 9.8, ABOVE(0), .what = "gravity", .json = "g_mps2", .help = "gravity"},
    {.section = "model", .key = "M", .type = WB_FIELD_REAL, .offset = AT(M), .unit = "kg", .def = 0.0,
     FROM(0), .what = "the hip mass", .json = "M_kg", .help = "hip point mass (0: none, then a leg needs J > 0)"},
    LEG_FIELDS("leg2", 1, 0, "model", "leg 2", "legs.1."),

    {.section = "contact", .key = "k", .type = WB_FIELD_REAL, .offset = AT(contact.k),
     .unit = "kg m^-1/2 s^-2", .required = 1, .def = 1e6, .lo = 0, .hi = WB_STIFFNESS_MAX,
     .bounds = WB_LO_OPEN | WB_HI_CLOSED, .what = "the Hertz stiffness", .why_bound = WB_HI_CLOSED,
     .why = "stiffer than diamond on diamond under a 1 m foot ((4/3) E* sqrt(R) = 7e11): Table I's "
            "static penetration would fall below 1e-7 m, and at 1e20 (2.5e-13 m, under every tolerance) "
            "the reference never finished",
     .json = "contact.k", .help = "Hertz stiffness"},
    {.section = "contact", .key = "c", .type = WB_FIELD_REAL, .offset = AT(contact.c),
     .unit = "kg m^-3/2 s^-1", .required = 1, .def = 1e7, FROM(0), .what = "the contact damping",
     .json = "contact.c", .help = "Hertz damping"},
    {.section = "contact", .key = "vs", .type = WB_FIELD_REAL, .offset = AT(contact.vs), .unit = "m/s",
     .required = 1, .def = 1e-4, FROM(WB_SLIP_BAND_MIN), .what = "vs", .why = SLIP_BAND_WHY,
     .why_bound = WB_LO_CLOSED, .json = "contact.vs_mps",
     .help = "slip speed of the static friction peak"},
    {.section = "contact", .key = "vd", .type = WB_FIELD_REAL, .offset = AT(contact.vd), .unit = "m/s",
     .required = 1, .def = 1e-3, .range = ">= vs + " TEXT(WB_SLIP_BAND_MIN), .why = SLIP_BAND_WHY,
     .json = "contact.vd_mps",
     .help = "slip speed of full kinetic friction"},
    {.section = "contact", .key = "mus", .type = WB_FIELD_REAL, .offset = AT(contact.mus), .unit = "-",
     .required = 1, .def = 0.5, FROM(0), .what = "a friction coefficient", .json = "contact.mus",
     .help = "static peak friction coefficient"},
    {.section = "contact", .key = "mud", .type = WB_FIELD_REAL, .offset = AT(contact.mud), .unit = "-",
     .required = 1, .def = 0.4, FROM(0), .range = "0 <= mud <= mus", .what = "a friction coefficient",
     .json = "contact.mud", .help = "kinetic friction coefficient"},
    {.section = "contact", .key = "friction", .type = WB_FIELD_CHOICE, .offset = AT(contact.friction),
     .unit = "-", .def = WB_FRICTION_ADAMS, .choices = FRICTION_CURVES, .json = "contact.friction",
     .help = "friction curve: adams (the paper's) or hollars (Simbody's; transition velocity vs, no vd)"},
    {.section = "contact", .key = "enabled", .type = WB_FIELD_BOOL, .offset = AT(contact.enabled),
     .unit = "-", .def = 1, .json = "contact.enabled", .help = "contact forces on (false: free flight)"},

    {.section = "foot", .key = "shape", .type = WB_FIELD_CHOICE, .offset = AT(foot.shape), .unit = "-",
     .def = WB_FOOT_SPHERE, .choices = FOOT_SHAPES, .json = "foot.shape",
     .help = "sphere (the paper's, radius model.r), capsule or box"},
    {.section = "foot", .key = "radius", .type = WB_FIELD_REAL, .offset = AT(foot.radius), .unit = "m",
     .def = 0.08, .range = "capsule: 0 < radius < l", .json = "foot.radius_m", .help = "capsule radius"},
    {.section = "foot", .key = "length", .type = WB_FIELD_REAL, .offset = AT(foot.length), .unit = "m",
     .def = 0.1, .range = "capsule: >= 0, box: > 0", .json = "foot.length_m",
     .help = "capsule or box length along the walk"},
    {.section = "foot", .key = "height", .type = WB_FIELD_REAL, .offset = AT(foot.height), .unit = "m",
     .def = 0.04, .range = "box: 0 < height < l", .json = "foot.height_m", .help = "box height along the leg"},
    {.section = "foot", .key = "width", .type = WB_FIELD_REAL, .offset = AT(foot.width), .unit = "m",
     .def = 0.05, .range = "box: > 0", .json = "foot.width_m", .help = "box width out of the plane"},

    /* Table I's initial state. */
    INITIAL("theta1", theta1, "rad", 0.1655, "theta1_rad", "leg 1 angle from -Y towards +X",
            TURN_RULE("theta1")),
    INITIAL("theta2", theta2, "rad", -0.2479, "theta2_rad", "leg 2 angle from -Y towards +X",
            TURN_RULE("theta2")),
    INITIAL("x0", x0, "m", 0.0, "x0_m", "hip x, down the ramp", ANY),
    INITIAL("y0", y0, "m", 0.3950, "y0_m", "hip y, normal to the ramp", ANY),
    INITIAL("omega1", omega1, "rad/s", -1.2565, "omega1_radps", "leg 1 rate", RATE_RULE("omega1")),
    INITIAL("omega2", omega2, "rad/s", 0.0052, "omega2_radps", "leg 2 rate", RATE_RULE("omega2")),
    INITIAL("vx0", vx0, "m/s", 0.4971, "vx0_mps", "hip x velocity", SPEED_RULE("vx0")),
    INITIAL("vy0", vy0, "m/s", 0.0486, "vy0_mps", "hip y velocity", SPEED_RULE("vy0")),

    /* The run settings of docs/convergence.md. */
    {.section = "run", .key = "time", .type = WB_FIELD_REAL, .offset = AT(run.time), .unit = "s",
     .def = 20.0, ABOVE(0), .what = "the time limit", .json = "run.time_s", .help = "simulated time limit"},
    {.section = "run", .key = "steps", .type = WB_FIELD_INT, .offset = AT(run.steps), .unit = "-",
     .def = 0, .lo = 0, .hi = INT32_MAX, .bounds = WB_LO_CLOSED | WB_HI_CLOSED, .what = "steps",
     .json = "run.steps", .help = "stop after N heel strikes (0: no limit)"},
    {.section = "run", .key = "output_dt", .type = WB_FIELD_REAL, .offset = AT(run.output_dt), .unit = "s",
     .def = 1e-3, FROM(0), .what = "output_dt", .json = "run.output_dt_s",
     .help = "trajectory sample spacing (0: every engine step)"},
    {.section = "run", .key = "period_tol", .type = WB_FIELD_REAL, .offset = AT(run.period_tol),
     .unit = "-", .def = 1e-4, ABOVE(0), .what = "period_tol", .json = "run.period_tol",
     .help = "relative tolerance of the period-n test"},
    {.section = "run", .key = "quiet", .type = WB_FIELD_REAL, .offset = AT(run.quiet), .unit = "s",
     .def = WB_QUIET_LIMIT, FROM(WB_QUIET_MIN), .what = "the no-heel-strike fall time",
     .why_bound = WB_LO_CLOSED,
     .why = "a millisecond is 450 times shorter than Table I's step and 50 times the rounding of t that "
            "CVODE's root-finding works to on the longest runs (2e-5 s at t = 1e9 s); at 4.9e-324 the "
            "guard underflowed in CVODE's sign test and the check never fired",
     .json = "run.quiet_s",
     .help = "fallen after this long without a heel strike"},
};
_Static_assert(sizeof FIELDS / sizeof FIELDS[0] == WB_NFIELDS, "WB_NFIELDS must count the table's rows");

const wb_field *const wb_desc_fields = FIELDS;

const wb_field *wb_field_find(const char *section, const char *key)
{
    for (int i = 0; i < WB_NFIELDS; ++i)
        if (!strcmp(wb_desc_fields[i].section, section) && !strcmp(wb_desc_fields[i].key, key))
            return &wb_desc_fields[i];
    return NULL;
}

const wb_field *wb_field_at(size_t offset)
{
    for (int i = 0; i < WB_NFIELDS; ++i)
        if (wb_desc_fields[i].offset == offset) return &wb_desc_fields[i];
    return NULL;
}

const wb_field *wb_field_source(const wb_field *f)
{
    return f->inherit ? wb_field_find(f->inherit, f->key) : NULL;
}

int wb_field_section_known(const char *section)
{
    for (int i = 0; i < WB_NFIELDS; ++i)
        if (!strcmp(wb_desc_fields[i].section, section)) return 1;
    return 0;
}

size_t wb_field_size(const wb_field *f)
{
    return f->type == WB_FIELD_REAL ? sizeof(double) : sizeof(int);
}

double wb_field_get(const wb_field *f, const wb_desc *d)
{
    const char *p = (const char *)d + f->offset;
    if (f->type == WB_FIELD_REAL) {
        double v;
        memcpy(&v, p, sizeof v);
        return v;
    }
    int v;
    memcpy(&v, p, sizeof v);
    return v;
}

void wb_field_put(const wb_field *f, wb_desc *d, double v)
{
    char *p = (char *)d + f->offset;
    if (f->type == WB_FIELD_REAL) {
        memcpy(p, &v, sizeof v);
    } else {
        const int iv = (int)v;
        memcpy(p, &iv, sizeof iv);
    }
}

static int nchoices(const wb_field *f)
{
    int n = 0;
    while (f->choices && f->choices[n]) ++n;
    return n;
}

const char *wb_field_choice(const wb_field *f, int i)
{
    return i >= 0 && i < nchoices(f) ? f->choices[i] : "?";
}

/* "sphere, capsule or box" */
static void choice_list(const wb_field *f, char *buf, size_t len)
{
    const int n = nchoices(f);
    buf[0] = '\0';
    for (int i = 0; i < n; ++i) {
        const size_t at = strlen(buf);
        snprintf(buf + at, len - at, "%s%s", i == 0 ? "" : i == n - 1 ? " or " : ", ", f->choices[i]);
    }
}

/* The rule of f's range, without its subject: "must be > 0 kg",
 * "must satisfy |gamma| < pi/2 rad", "must be a whole number from 0 to 9". */
static void rule(const wb_field *f, char *buf, size_t len)
{
    char range[96];
    wb_field_range(f, range, sizeof range);
    const char *unit = strcmp(f->unit, "-") != 0 ? f->unit : "";
    const char *verb = range[0] == '<' || range[0] == '>' ? "be" : "satisfy";
    if (f->type == WB_FIELD_INT && !f->range && (f->bounds & (WB_LO_OPEN | WB_LO_CLOSED)) &&
        (f->bounds & (WB_HI_OPEN | WB_HI_CLOSED)))
        verb = "be a whole number from";
    snprintf(buf, len, "must %s %s%s%s", verb, range, *unit ? " " : "", unit);
}

static int reason(char *why, size_t len, const char *text)
{
    snprintf(why, len, "%s", text);
    return 0;
}

int wb_field_parse(const wb_field *f, const char *text, wb_desc *d, char *why, size_t len)
{
    char *end = NULL;
    errno = 0;
    switch (f->type) {
    case WB_FIELD_REAL: {
        double v = 0;
        switch (wb_number_parse(text, &v)) {
        case WB_NUMBER_OK: wb_field_put(f, d, v); return 1;
        case WB_NUMBER_HEX: return reason(why, len, "is not a decimal number (hexadecimal is not read)");
        case WB_NUMBER_INFINITE: return reason(why, len, "must be a finite number (not NaN or infinity)");
        case WB_NUMBER_RANGE: return reason(why, len, "is out of the range of a double");
        default: return reason(why, len, "is not a number");
        }
    }
    case WB_FIELD_INT: {
        const long long v = strtoll(text, &end, 10);
        if (end == text || *end != '\0') return reason(why, len, "is not a whole number");
        if (errno == ERANGE || v < INT_MIN || v > INT_MAX || !wb_field_check(f, (double)v, why, len))
        {
            rule(f, why, len);
            return 0;
        }
        wb_field_put(f, d, (double)v);
        return 1;
    }
    case WB_FIELD_CHOICE:
        for (int i = 0; f->choices[i]; ++i)
            if (!strcmp(f->choices[i], text)) {
                wb_field_put(f, d, i);
                return 1;
            }
        return wb_field_check(f, -1, why, len);
    case WB_FIELD_BOOL:
        if (!strcasecmp(text, "true") || !strcasecmp(text, "yes") || !strcasecmp(text, "on") ||
            !strcmp(text, "1"))
            wb_field_put(f, d, 1);
        else if (!strcasecmp(text, "false") || !strcasecmp(text, "no") || !strcasecmp(text, "off") ||
                 !strcmp(text, "0"))
            wb_field_put(f, d, 0);
        else
            return reason(why, len, "must be true or false");
        return 1;
    }
    return reason(why, len, "has an unknown type");
}

int wb_number_parse_n(const char *text, size_t len, double *v)
{
    char buf[128];
    if (len >= sizeof buf || memchr(text, '\0', len)) return WB_NUMBER_NOT;
    memcpy(buf, text, len);
    buf[len] = '\0';
    return wb_number_parse(buf, v);
}

int wb_number_parse(const char *text, double *v)
{
    const char *p = text + (*text == '+' || *text == '-');
    if (p[0] == '0' && (p[1] == 'x' || p[1] == 'X')) return WB_NUMBER_HEX;
    if (!*p || strspn(p, "0123456789.eE+-") != strlen(p)) {
        /* what strtod would take for inf or nan, to say so */
        char *end = NULL;
        const double x = strtod(text, &end);
        return *text && end && !*end && !isfinite(x) && !isspace((unsigned char)*text) ? WB_NUMBER_INFINITE
                                                                                       : WB_NUMBER_NOT;
    }
    char *end = NULL;
    errno = 0;
    const double x = strtod(text, &end);
    if (end == text || *end) return WB_NUMBER_NOT;
    if (errno == ERANGE && fabs(x) > 1.0) return WB_NUMBER_RANGE;
    *v = x;
    return WB_NUMBER_OK;
}

void wb_format_number(double v, char *buf, size_t len)
{
    for (int prec = 6; prec <= 17; ++prec) {
        snprintf(buf, len, "%.*g", prec, v);
        if (strtod(buf, NULL) == v || !isfinite(v)) break;
    }
}

const char *wb_number_text(double v)
{
    static _Thread_local char buf[8][40];
    static _Thread_local int next;
    char *b = buf[next++ % 8];
    wb_format_number(v, b, sizeof buf[0]);
    return b;
}

void wb_field_text(const wb_field *f, double v, char *buf, size_t len)
{
    switch (f->type) {
    case WB_FIELD_REAL: wb_format_number(v, buf, len); return;
    case WB_FIELD_INT: snprintf(buf, len, "%.0f", v); return;
    case WB_FIELD_BOOL: snprintf(buf, len, "%s", v != 0 ? "true" : "false"); return;
    case WB_FIELD_CHOICE: snprintf(buf, len, "%s", wb_field_choice(f, v >= 0 && v < INT_MAX ? (int)v : -1)); return;
    }
    snprintf(buf, len, "?");
}

void wb_field_range(const wb_field *f, char *buf, size_t len)
{
    char lo[40], hi[40];
    wb_format_number(f->lo, lo, sizeof lo);
    wb_format_number(f->hi, hi, sizeof hi);
    const int has_lo = (f->bounds & (WB_LO_OPEN | WB_LO_CLOSED)) != 0;
    const int has_hi = (f->bounds & (WB_HI_OPEN | WB_HI_CLOSED)) != 0;
    const char *lop = f->bounds & WB_LO_OPEN ? "<" : "<=", *hip = f->bounds & WB_HI_OPEN ? "<" : "<=";
    if (f->range)
        snprintf(buf, len, "%s", f->range);
    else if (f->type == WB_FIELD_INT && has_lo && has_hi)
        snprintf(buf, len, "%s to %s", lo, hi);
    else if (has_lo && has_hi)
        snprintf(buf, len, "%s %s %s %s %s", lo, lop, f->key, hip, hi);
    else if (has_lo)
        snprintf(buf, len, "%s %s", f->bounds & WB_LO_OPEN ? ">" : ">=", lo);
    else if (has_hi)
        snprintf(buf, len, "%s %s", hip, hi);
    else
        buf[0] = '\0';
}

int wb_field_check(const wb_field *f, double v, char *why, size_t len)
{
    if (f->type == WB_FIELD_REAL && !isfinite(v)) {
        snprintf(why, len, "must be a finite number");
        return 0;
    }
    if (f->type == WB_FIELD_CHOICE && !(v >= 0 && v < nchoices(f))) {
        char names[96];
        choice_list(f, names, sizeof names);
        snprintf(why, len, "must be %s", names);
        return 0;
    }
    const unsigned b = f->bounds;
    const unsigned broken = (b & WB_LO_OPEN && !(v > f->lo) ? WB_LO_OPEN : 0) |
                            (b & WB_LO_CLOSED && !(v >= f->lo) ? WB_LO_CLOSED : 0) |
                            (b & WB_HI_OPEN && !(v < f->hi) ? WB_HI_OPEN : 0) |
                            (b & WB_HI_CLOSED && !(v <= f->hi) ? WB_HI_CLOSED : 0);
    if (!broken) return 1;
    char r[128];
    rule(f, r, sizeof r);
    const char *reason = broken & f->why_bound ? f->why : NULL; /* the bound's own reason */
    snprintf(why, len, "%s %s%s%s", f->what ? f->what : f->key, r, reason ? ": " : "", reason ? reason : "");
    return 0;
}
