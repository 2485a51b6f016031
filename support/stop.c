/* walkbench — stopping cleanly on SIGINT and SIGTERM (stop.h). */
#include "stop.h"

#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "walkbench/report.h"

static volatile sig_atomic_t requested;
static int installed, caught_int;
static struct sigaction old_int, old_term;

enum { MAX_TRACKED = 512 };
static volatile sig_atomic_t tracked[MAX_TRACKED];

void wb_stop_track(int pgid)
{
    for (int i = 0; i < MAX_TRACKED; ++i)
        if (!tracked[i]) {
            tracked[i] = pgid;
            return;
        }
}

void wb_stop_untrack(int pgid)
{
    for (int i = 0; i < MAX_TRACKED; ++i)
        if (tracked[i] == pgid) tracked[i] = 0;
}

/* Ends the process by sig, at once, leaving no temporary of an output
 * behind. */
static void quit(int sig)
{
    wb_atomic_remove_all();
    signal(sig, SIG_DFL);
    raise(sig);
}

static volatile pid_t quit_pid; /* who set on_quit up: a worker stops silently */

static void on_quit(int sig)
{
    static const char msg[] = "\nwalkbench: stopped by a signal; the outputs being written are removed\n";
    if (getpid() == quit_pid) {
        const ssize_t n = write(STDERR_FILENO, msg, sizeof msg - 1);
        (void)n;
    }
    quit(sig);
}

static void on_signal(int sig)
{
    if (requested) { /* the second: at once, with the workers */
        for (int i = 0; i < MAX_TRACKED; ++i)
            if (tracked[i] > 0) kill(-(pid_t)tracked[i], SIGTERM);
        quit(sig);
        return;
    }
    requested = sig;
    static const char msg[] = "\nwalkbench: stopping; what is finished is kept (again to quit at once)\n";
    const ssize_t n = write(STDERR_FILENO, msg, sizeof msg - 1);
    (void)n;
}

void wb_stop_install(void)
{
    if (installed) return;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0; /* no SA_RESTART: a blocking call returns EINTR */
    sigaction(SIGINT, NULL, &old_int);
    caught_int = old_int.sa_handler != SIG_IGN;
    if (caught_int) sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, &old_term);
    installed = 1;
}

int wb_stop_installed(void) { return installed; }

void wb_stop_install_quit(void)
{
    struct sigaction sa, old;
    memset(&sa, 0, sizeof sa);
    quit_pid = getpid();
    sa.sa_handler = on_quit;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, NULL, &old);
    if (old.sa_handler != SIG_IGN) sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
}

void wb_stop_request(int sig)
{
    if (!requested) requested = sig;
}

int wb_stop_requested(void) { return requested; }

void wb_stop_child(void) { wb_stop_reset(); }

void wb_stop_reset(void)
{
    requested = 0;
    for (int i = 0; i < MAX_TRACKED; ++i) tracked[i] = 0;
    if (!installed) return;
    if (caught_int) sigaction(SIGINT, &old_int, NULL);
    sigaction(SIGTERM, &old_term, NULL);
    installed = 0;
}

const char *wb_stop_name(int sig)
{
    static char buf[32];
    if (sig == SIGINT) return "SIGINT";
    if (sig == SIGTERM) return "SIGTERM";
    snprintf(buf, sizeof buf, "signal %d", sig);
    return buf;
}
