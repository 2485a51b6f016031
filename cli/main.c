/* walkbench — the command-line tool: its main(), around the dispatcher
 * (dispatch.c, shared with the Python package). */
/* fopencookie: glibc and musl (stdout's writes keep their errno) */
#define _GNU_SOURCE
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/types.h>
#include <unistd.h>

#include "commands.h"
#include "options.h"
#include "stop.h"
#include "walkbench/report.h"

/* stdout, written through a stream that keeps the errno of the write
 * that failed: stdio keeps only a flag, and drops what it could not write,
 * so that its last flush finds nothing to fail on. */
static int stdout_errno;

static ssize_t stdout_write(void *cookie, const char *buf, size_t n)
{
    (void)cookie;
    if (stdout_errno) return 0; /* short: the stream's error flag */
    stdout_errno = wb_write_fd(STDOUT_FILENO, buf, n);
    return stdout_errno ? 0 : (ssize_t)n;
}

static void stdout_checked(void)
{
    static const cookie_io_functions_t io = {.write = stdout_write};
    FILE *f = fopencookie(NULL, "w", io);
    if (!f) return; /* then the plain one, checked at the end all the same */
    setvbuf(f, NULL, isatty(STDOUT_FILENO) ? _IOLBF : _IOFBF, BUFSIZ);
    stdout = f; /* glibc's stdout is a variable, to be set (its manual, "Standard Streams") */
}

/* Exit status rc, or 1 if what was printed on stdout did not all get
 * written (a full disk, a closed pipe), said on stderr with the reason. */
static int stdout_written(int rc)
{
    const int flushed = fflush(stdout) == 0;
    if (flushed && !ferror(stdout)) return rc;
    fprintf(stderr, "walkbench: stdout: cannot write: %s\n",
            stdout_errno ? strerror(stdout_errno) : "a write failed (the output is incomplete)");
    return rc ? rc : EXIT_FAIL;
}

int main(int argc, char **argv)
{
    /* a signal ends any command with no temporary left behind (bench,
     * sweep and paper stop cleanly instead: cli_stoppable) */
    wb_stop_install_quit();
    stdout_checked();
    return stdout_written(cli_main(argc, argv));
}
