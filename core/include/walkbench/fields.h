/* walkbench — the description's fields as data: one table of the scenario keys.
 *
 * Each row is one key of a scenario file: its section and name, its type and
 * place in wb_desc, its unit, whether a file must give it, its default, its
 * own range, its name in the JSON description and a line of help.  The
 * loader and --set (scenario.c), the defaults and the per-key checks of
 * wb_desc_validate (desc.c), the key list of --help, the JSON description
 * (report.c) and the INI dump all read this one table.  Checks that relate
 * keys to each other (vd > vs, c <= l, mud <= mus, the foot's dimensions for
 * its shape, the initial rates against sqrt(g / l)) are code in
 * wb_desc_validate and name their keys through the table (wb_field_at);
 * their rule is stated in the row's `range` text, its reason in `why`.
 *
 * Engine parameters are not rows: they are settings (wb_desc.settings, from
 * [engine.NAME] sections and [run] rtol/atol/max_step), checked against each
 * engine's own parameter table (engine.h) when the engine is created.
 */
#ifndef WALKBENCH_FIELDS_H
#define WALKBENCH_FIELDS_H

#include <stddef.h>

#include "walkbench/desc.h"

#ifdef __cplusplus
extern "C" {
#endif

/** How a field is stored and written. */
typedef enum wb_field_type {
    WB_FIELD_REAL = 0, /**< double; finite */
    WB_FIELD_INT,      /**< int; a whole number in [lo, hi] */
    WB_FIELD_BOOL,     /**< int 0 or 1; written true or false */
    WB_FIELD_CHOICE    /**< an int-sized enum; written by name (`choices`) */
} wb_field_type;

/** Which bounds of a field's range hold (none: any finite value). */
enum {
    WB_LO_OPEN = 1u << 0,   /**< v > lo */
    WB_LO_CLOSED = 1u << 1, /**< v >= lo */
    WB_HI_OPEN = 1u << 2,   /**< v < hi */
    WB_HI_CLOSED = 1u << 3  /**< v <= hi */
};

/** One scenario key. */
typedef struct wb_field {
    const char *section; /**< "model", "leg2", "contact", "foot", "initial", "run" */
    const char *key;     /**< "gamma" */
    wb_field_type type;
    size_t offset;       /**< of the value in wb_desc */
    const char *unit;    /**< SI unit; "-" for none */
    int required;        /**< a scenario file must give it */
    double def;          /**< default (CHOICE: index; BOOL: 0 or 1) */
    const char *inherit; /**< non-NULL: the default is this section's key of
                              the same name (leg 2 follows [model]) */
    double lo, hi;       /**< the key's own range, checked by
                              wb_desc_validate ... */
    unsigned bounds;     /**< ... where these WB_LO_* / WB_HI_* say */
    const char *range;   /**< the rule as text where lo and hi do not say it
                              all ("|gamma| < pi/2", "0 <= c <= l"); NULL:
                              written from lo and hi */
    const char *what;    /**< subject of its range message: "a leg's mass"
                              gives "a leg's mass must be > 0 kg" */
    const char *why;     /**< the reason for a bound that is not the key's
                              meaning alone (a floor or ceiling that keeps
                              the problem resolvable: desc.h's WB_*_MIN and
                              _MAX), appended to its range message and
                              listed by `walkbench keys`; NULL: none */
    unsigned why_bound;  /**< which of `bounds` `why` is for (a WB_LO_* or
                              WB_HI_* bit); 0: for a rule of
                              wb_desc_validate's that the row's `range`
                              states */
    const char *json;    /**< path in the JSON description, with the unit in
                              the name: "gamma_rad", "legs.0.m_kg" */
    const char *const *choices; /**< CHOICE: NULL-terminated names */
    const char *help;    /**< one line, without unit or default */
} wb_field;

/** Number of scenario keys. */
#define WB_NFIELDS 39

/** The table (WB_NFIELDS rows), in the order of a scenario file's sections
 *  and keys. */
extern const wb_field *const wb_desc_fields;

/** The field [section] key, or NULL. */
const wb_field *wb_field_find(const char *section, const char *key);

/** The field stored at offset in wb_desc, or NULL.  WB_FIELD(gamma),
 *  WB_FIELD(contact.vd): a key named by its member, for messages. */
const wb_field *wb_field_at(size_t offset);
#define WB_FIELD(member) wb_field_at(offsetof(wb_desc, member))

/** The field f inherits its default from (leg2.m: model.m), or NULL. */
const wb_field *wb_field_source(const wb_field *f);

/** Whether a section has fields. */
int wb_field_section_known(const char *section);

/** Bytes of f's value in wb_desc. */
size_t wb_field_size(const wb_field *f);

/** f's value in d, as a double (INT, BOOL, CHOICE: the int). */
double wb_field_get(const wb_field *f, const wb_desc *d);

/** Stores v as f's value in d. */
void wb_field_put(const wb_field *f, wb_desc *d, double v);

/** Parses text as f's value into d.  Returns 1, or 0 with the reason it is
 *  not one in why ("is not a number"), to follow "section.key = 'text' ".
 *  An INT's bounds are checked here (they must lie within int's). */
int wb_field_parse(const wb_field *f, const char *text, wb_desc *d, char *why, size_t len);

/** Writes v as f's value is written in a scenario file: the shortest text
 *  that reads back as the same double, a whole number, true or false, a
 *  choice's name. */
void wb_field_text(const wb_field *f, double v, char *buf, size_t len);

/** Name of choice i of a CHOICE field, or "?". */
const char *wb_field_choice(const wb_field *f, int i);

/** f's range as text for --help ("> 0", "|gamma| < pi/2", "0 to 2147483647");
 *  "" when any finite value will do. */
void wb_field_range(const wb_field *f, char *buf, size_t len);

/** Checks v against f's own range (finite for REAL, lo and hi, a choice's
 *  index).  Returns 1, or 0 with the reason in why ("a leg's mass must be
 *  > 0 kg"). */
int wb_field_check(const wb_field *f, double v, char *why, size_t len);

/** What wb_number_parse found. */
enum {
    WB_NUMBER_OK = 0,
    WB_NUMBER_NOT = -1,      /**< not a decimal number (letters, spaces, nothing) */
    WB_NUMBER_HEX = -2,      /**< hexadecimal (0x10): refused, see below */
    WB_NUMBER_INFINITE = -3, /**< inf, infinity or nan */
    WB_NUMBER_RANGE = -4     /**< beyond a double's range (1e999) */
};

/** Reads the whole of text as a decimal number into *v: an optional sign,
 *  digits with an optional point, an optional exponent, nothing else (no
 *  spaces).  Every real a user writes is read by it -- scenario keys,
 *  engine parameters, the command line's numbers -- as whole numbers are
 *  read in base 10: strtod alone would take 0x10 as 16 and 0x1p-3 as
 *  0.125, which no author of a scenario means, while a whole-number key
 *  refuses them.  A value too small for a double reads as strtod rounds it
 *  (towards 0).  Returns WB_NUMBER_OK, or what it found instead (*v is
 *  then unchanged). */
int wb_number_parse(const char *text, double *v);

/** wb_number_parse of text[0..len) (e.g. "0.01" of "0.01:0.03"): of at
 *  most 127 characters. */
int wb_number_parse_n(const char *text, size_t len, double *v);

/** The shortest text that reads back as v ("%.6g" up to "%.17g"). */
void wb_format_number(double v, char *buf, size_t len);

/** v as wb_format_number writes it, in the next of 8 thread-local buffers
 *  used in turn: valid for the next 7 calls of the thread, enough for
 *  every number of one printf. */
const char *wb_number_text(double v);

#ifdef __cplusplus
}
#endif
#endif
