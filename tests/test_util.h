/* walkbench tests — shared helpers (cmocka). */
#ifndef WALKBENCH_TEST_UTIL_H
#define WALKBENCH_TEST_UTIL_H

#include <math.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
/* cmocka after the headers it needs */
#include <cmocka.h>

#include "walkbench/desc.h"
#include "walkbench/report.h" /* wb_read_file: a whole file, NUL-terminated */
#include "walkbench/run.h"
#include "walkbench/scenario.h"

/* |a - b| <= tol, with both values in the failure message. */
#define assert_near(a, b, tol)                                                    \
    do {                                                                          \
        const double a_ = (a), b_ = (b), t_ = (tol);                               \
        if (!(fabs(a_ - b_) <= t_)) {                                              \
            print_error("%s = %.17g, %s = %.17g, |diff| = %.3g > %.3g\n", #a, a_,  \
                        #b, b_, fabs(a_ - b_), t_);                                \
            fail();                                                                \
        }                                                                         \
    } while (0)

/* Loads scenarios/NAME (the directory is compiled in) with overrides. */
wb_desc load_scenario(const char *name, const char *const *sets, int n);

/* Runs d on engine e (dt 0: its default) for T simulated seconds, with an
 * optional sample observer; fails the test if the engine cannot be built. */
wb_result run_engine(const wb_desc *d, const wb_engine_ops *e, double dt, double T,
                     wb_sample_fn fn, void *user);

/* Creates engine e for d at dt (0: its default) with n more parameter
 * settings params[2i] = params[2i + 1]; fails the test if it cannot.  To
 * be destroyed with wb_engine_destroy. */
wb_engine create_engine(const wb_desc *d, const wb_engine_ops *e, double dt, const char *const *params, int n);

/* The engine hooks (engine.h's wrappers), each failing the test, with the
 * engine's message, when the hook fails: one advance towards t_stop (ev
 * nullable), the state, the forces for the roles given. */
void step_engine(wb_engine *eng, const wb_roles *roles, double t_stop, wb_located *ev);
void engine_state(const wb_engine *eng, double *t, double q[4], double qd[4]);
void engine_forces(const wb_engine *eng, const wb_roles *roles, wb_foot_force F[2]);

/* One step of eng towards a stop far away, then its forces for the roles
 * given into F; returns the time reached [s]. */
double step_forces(wb_engine *eng, const wb_roles *roles, wb_foot_force F[2]);

/* The reference engine's default of parameter name (e.g. "rtol"). */
double ref_param(const char *name);

/* The largest |E(t) - E(0)| [J] of the total energy (wb_total_energy) over
 * T seconds of d on engine e at dt, carrying on past falls; *E0 (nullable)
 * receives E(0). */
double energy_excursion(const wb_desc *d, const wb_engine_ops *e, double dt, double T, double *E0);

/* The lines of the file dir/name (0 when it cannot be read). */
int lines_in(const char *dir, const char *name);

/* |a - b| / |b|. */
double rel_diff(double a, double b);

/* Engine e, at its documented dt, walks Table I for 10 s and agrees with
 * the reference core in steady state: step length and period within 1 %,
 * peak normal force within 5 % (the bars every law-following engine meets
 * at its documented dt: docs/engines.md). */
void agrees_with_reference(const wb_engine_ops *e);

/* Engine e, a native-fixed mode at its defaults (the spring of the static
 * penetration), on Table I for 10 s: the documented failure of a fixed
 * linear spring (docs/engines.md) -- it walks, its peak normal force below
 * 70 % of the reference's, its step length off by more than 1 %. */
void fixed_spring_documented_failure(const wb_engine_ops *e);

/* Runs the walkbench CLI with argv (argv[0] ignored), stdout into
 * stdout_path (NULL: discarded) and stderr into errbuf (nullable); returns
 * its exit status (-1 if it did not exit). */
int run_cli(const char *const argv[], const char *stdout_path, char *errbuf, size_t errlen);

/* The monotonic clock [s], for bounded-time checks with generous limits
 * (a run that used to hang ends within them). */
double wall_seconds(void);

/* run_cli for at most `seconds` of wall time (0: no limit): a command
 * still running then is ended by SIGALRM, and the status is -1; its
 * address space is limited to 1 GiB (but under AddressSanitizer), so that
 * one that reads without end fails instead of filling the memory.  For
 * what must end in bounded time (a FIFO, /dev/zero). */
int run_cli_within(const char *const argv[], const char *stdout_path, char *errbuf, size_t errlen, int seconds);

/* The file at path parsed as JSON (caller frees with cJSON_Delete); fails
 * the test if it cannot be read or is not JSON. */
struct cJSON *read_json(const char *path);

/* Runs the walkbench CLI with argv (argv[0] ignored), which must exit 0,
 * and parses what it printed as JSON (caller frees); fails the test
 * otherwise, with what the CLI said on stderr. */
struct cJSON *cli_json(const char *const argv[]);

/* Removes the directory dir and all it holds; fails the test if it cannot. */
void remove_tree(const char *dir);

struct cJSON;

/* The data of the nth animation (support/anim.h) embedded in the HTML
 * text html, parsed (caller frees with cJSON_Delete); fails the test if
 * there is none. */
struct cJSON *anim_data(const char *html, int nth);

/* The frames of the track named name in anim (anim_data) are the rows of
 * the trajectory.csv at csv_path decimated as anim.h says -- the first
 * sample that is not an event in each frame, every such row -- with the
 * same values to the precision printed.  Returns the number of frames. */
int anim_matches_csv(const struct cJSON *anim, const char *name, const char *csv_path);
/* What keeps an HTML report from showing right in a browser: an id
 * defined twice (inline SVGs sharing PLplot's glyph ids scramble every
 * figure after the first), a reference (href="#X", url(#X)) to no id, a
 * line starting with '|' outside <pre> and <code> (a Markdown table left
 * unrendered).  Returns how many, the first described in why. */
int html_problems(const char *html, char *why, size_t n);

/* Fails the test, naming the first problem, if the HTML file at path has any. */
void assert_html_renders(const char *path);

#endif
