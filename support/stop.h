/* walkbench — stopping cleanly on SIGINT and SIGTERM.
 *
 * A long command (bench, sweep, paper) journals each unit of work as it
 * finishes (journal.h); a stop request makes its loops -- the worker pool,
 * the sweep's MPI ranks -- end at their next boundary, with what is
 * finished kept, and return WB_ERR_STOPPED.  The program decides whether
 * signals ask for it (wb_stop_install, called by the CLI); a library
 * never changes the process's signal set-up.
 */
#ifndef WALKBENCH_STOP_H
#define WALKBENCH_STOP_H

#ifdef __cplusplus
extern "C" {
#endif

/** Makes SIGINT (unless it is ignored, as in a background job) and
 *  SIGTERM ask for a stop: the first one sets the request and says so on
 *  stderr; a second one ends the process at once, by that signal, and
 *  the workers' process groups tracked (what is journaled is safe either
 *  way). */
void wb_stop_install(void);

/** Makes SIGINT (unless it is ignored) and SIGTERM end the process at
 *  once, by that signal, as they would by default, but with the
 *  temporary of every output being written removed first
 *  (wb_atomic_remove_all, walkbench/report.h): what a stop does to a
 *  command that does not resume (run, fixedpoint, calibrate...).  The
 *  CLI sets it up for every command; wb_stop_install replaces it, and
 *  its second signal removes them likewise. */
void wb_stop_install_quit(void);

/** Whether wb_stop_install has set the handlers up. */
int wb_stop_installed(void);

/** Asks for a stop as if signal sig had come (async-signal-safe). */
void wb_stop_request(int sig);

/** The signal that asked for a stop, 0 if none has. */
int wb_stop_requested(void);

/** The process group of a running worker (the pool's), which a second
 *  signal ends with the process; untracked when the worker is reaped. */
void wb_stop_track(int pgid);
void wb_stop_untrack(int pgid);

/** In a forked worker: the dispositions wb_stop_install replaced, and no
 *  request (a worker is stopped by its parent, by a signal). */
void wb_stop_child(void);

/** The dispositions wb_stop_install replaced put back, the request and the
 *  tracked workers forgotten: a program that runs commands one after the
 *  other in one process (the Python package) after each. */
void wb_stop_reset(void);

/** "SIGINT", "SIGTERM", or "signal N". */
const char *wb_stop_name(int sig);

#ifdef __cplusplus
}
#endif
#endif
