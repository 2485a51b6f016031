/* walkbench — the journaled pool across MPI ranks (jpool.h,
 * jpool_backend.h): the one file of walkbench that includes <mpi.h>.
 *
 * Rank r runs units r, r + ranks, ... one after another, in its own
 * process, from the books rank 0 read from the journal (each unit's parts
 * in hand and unit_state, broadcast first).  Each part a unit sends goes
 * to rank 0 as soon as it is done, and so does each unit's end with its
 * result file; rank 0 hands them to the books (jpool.c) between its own
 * units' parts, as the worker pool's parent does.  Each rank ends with a
 * message saying whether a stop cut it short.  The units are computed as
 * on the worker pool, so rank 0's results are a serial run's
 * (tests/test_sweep.c, mpi_equals_serial).  No unit is forked here: a
 * crash ends the MPI job, as the launcher ends it for a rank that dies.
 * A build without MPI compiles jpool_nompi.c in its place.
 */
#include "jpool_backend.h"

#include <limits.h>
#include <mpi.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "pool.h"
#include "stop.h"
#include "walkbench/report.h"

int wb_jpool_mpi_begin(int *rank, int *ranks, wb_error *err)
{
    (void)err;
    *rank = 0;
    *ranks = 1;
    if (!wb_jpool_under_mpi()) return WB_OK;
    MPI_Init(NULL, NULL);
    MPI_Comm_rank(MPI_COMM_WORLD, rank);
    MPI_Comm_size(MPI_COMM_WORLD, ranks);
    return WB_OK;
}

void wb_jpool_mpi_end(void)
{
    int begun = 0, ended = 0;
    MPI_Initialized(&begun);
    MPI_Finalized(&ended);
    if (begun && !ended) MPI_Finalize();
}

/* A part (unit, bytes), a unit's end (unit, ok, its result file's bytes),
 * a rank's end (the stop that cut it short, 0: none). */
enum { TAG_PART = 1, TAG_UNIT = 2, TAG_DONE = 3, NSLOTS = 64 };

/* A message in flight from a rank to rank 0. */
typedef struct slot {
    char *buf;
    size_t cap;
    MPI_Request req;
} slot;

typedef struct books {
    slot slot[NSLOTS]; /* NSLOTS parts in flight, at most */
    int next;
    slot in;           /* on rank 0: the message received */
    int ranks_done;    /* on rank 0: the other ranks that have ended */
} books;

/* s->buf = the ints hdr[0..nhdr), then n bytes; its length, or -1 when it
 * cannot be (out of memory, more than an MPI count). */
static int pack(slot *s, const int *hdr, int nhdr, const void *bytes, size_t n)
{
    const size_t h = (size_t)nhdr * sizeof *hdr;
    if (n > (size_t)INT_MAX - h) return -1;
    if (s->cap < h + n) {
        char *b = realloc(s->buf, h + n);
        if (!b) return -1;
        s->buf = b;
        s->cap = h + n;
    }
    memcpy(s->buf, hdr, h);
    if (n) memcpy(s->buf + h, bytes, n);
    return (int)(h + n);
}

/* On rank 0: takes one message from another rank (blocking, or with poll
 * only one already there); returns 1 if it took one. */
static int receive(wb_jpool *jp, int poll)
{
    books *b = jp->backend;
    MPI_Status st;
    int flag = 1, n = 0;
    if (poll) MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
    else MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
    if (!flag) return 0;
    MPI_Get_count(&st, MPI_BYTE, &n);
    if (b->in.cap < (size_t)n + 2 * sizeof(int)) {
        char *p = realloc(b->in.buf, (size_t)n + 2 * sizeof(int));
        if (!p) MPI_Abort(MPI_COMM_WORLD, WB_ERR_NOMEM);
        b->in.buf = p;
        b->in.cap = (size_t)n + 2 * sizeof(int);
    }
    MPI_Recv(b->in.buf, n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    int hdr[2] = {0, 0};
    const int nhdr = st.MPI_TAG == TAG_UNIT ? 2 : 1;
    const size_t h = (size_t)nhdr * sizeof(int);
    if ((size_t)n < h) return 1; /* not one of ours */
    memcpy(hdr, b->in.buf, h);
    if (st.MPI_TAG == TAG_PART) {
        wb_jpool_take(jp, hdr[0], b->in.buf + h, (size_t)n - h);
    } else if (st.MPI_TAG == TAG_UNIT) {
        /* its result file, here, for collect */
        char path[4200];
        snprintf(path, sizeof path, "%s/.unit.%ld.%d", jp->spec->tmpdir_parent, (long)getpid(), hdr[0]);
        wb_error err = {{0}};
        const int whole = (size_t)n > h && wb_write_data(path, b->in.buf + h, (size_t)n - h, &err) == WB_OK;
        if ((size_t)n > h && !whole) fprintf(stderr, "walkbench: %s\n", err.msg);
        const int ok = hdr[1] && (whole || (size_t)n == h);
        wb_jpool_finish(jp, hdr[0], path, &(wb_pool_end){.ok = ok, .status = ok ? 0 : 1});
        unlink(path);
    } else if (st.MPI_TAG == TAG_DONE) {
        if (hdr[0] && !jp->stopped_by) jp->stopped_by = hdr[0];
        b->ranks_done++;
    }
    return 1;
}

/* wb_jpool_send in a rank: on rank 0 to the books (then whatever the
 * others have sent meanwhile), from another rank to rank 0. */
static int send_part(wb_jpool *jp, const void *msg, size_t n)
{
    books *b = jp->backend;
    if (jp->spec->rank == 0) {
        wb_jpool_take(jp, jp->unit, msg, n);
        while (receive(jp, 1)) {}
        return 0;
    }
    slot *s = &b->slot[b->next++ % NSLOTS];
    MPI_Wait(&s->req, MPI_STATUS_IGNORE); /* the slot's last message has gone */
    const int len = pack(s, &jp->unit, 1, msg, n);
    if (len < 0) return -1;
    MPI_Isend(s->buf, len, MPI_BYTE, 0, TAG_PART, MPI_COMM_WORLD, &s->req);
    return 0;
}

/* Unit k has run here (ok: its work returned 0, its result at path): its
 * end to the books, on rank 0 at once, from another rank with the file. */
static void unit_ended(wb_jpool *jp, int k, const char *path, int ok)
{
    if (jp->spec->rank == 0) {
        wb_jpool_finish(jp, k, path, &(wb_pool_end){.ok = ok, .status = ok ? 0 : 1});
        while (receive(jp, 1)) {}
        return;
    }
    size_t n = 0;
    char *file = ok ? wb_read_file(path, &n) : NULL;
    slot s = {NULL, 0, MPI_REQUEST_NULL};
    const int hdr[2] = {k, ok};
    int len = pack(&s, hdr, 2, file, file ? n : 0);
    if (len < 0) { /* the unit's end without its result: a failed unit */
        const int failed[2] = {k, 0};
        len = pack(&s, failed, 2, NULL, 0);
    }
    if (len >= 0) MPI_Send(s.buf, len, MPI_BYTE, 0, TAG_UNIT, MPI_COMM_WORLD);
    free(file);
    free(s.buf);
}

int wb_jpool_mpi_run(wb_jpool *jp, int rc, wb_error *err)
{
    const wb_jpool_spec *s = jp->spec;
    const int parts = s->parts > 1 ? s->parts : 1;
    /* every rank learns whether rank 0 can go, and what it read back */
    MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
    if (rc != WB_OK) return s->rank == 0 ? rc : wb_fail(err, rc, "rank 0 could not start");
    if (!jp->got) MPI_Abort(MPI_COMM_WORLD, WB_ERR_NOMEM);
    MPI_Bcast(jp->got, s->units, MPI_INT, 0, MPI_COMM_WORLD);
    if (s->unit_state && s->unit_state_size) {
        MPI_Datatype state;
        MPI_Type_contiguous((int)s->unit_state_size, MPI_BYTE, &state);
        MPI_Type_commit(&state);
        MPI_Bcast(s->unit_state, s->units, state, 0, MPI_COMM_WORLD);
        MPI_Type_free(&state);
    }
    books b;
    memset(&b, 0, sizeof b);
    for (int i = 0; i < NSLOTS; ++i) b.slot[i].req = MPI_REQUEST_NULL;
    jp->backend = &b;
    jp->send = send_part;
    char path[4200];
    for (int k = s->rank; k < s->units && !wb_stop_requested(); k += s->ranks) {
        if (jp->got[k] >= parts) continue;
        jp->unit = k;
        snprintf(path, sizeof path, "%s/.unit.%ld.%d", s->tmpdir_parent, (long)getpid(), k);
        const int ok = s->work(s->user, k, jp->got[k], path) == 0;
        /* a unit cut short by a stop is not whole: it is resumed */
        if (!wb_stop_requested()) unit_ended(jp, k, path, ok);
        unlink(path);
    }
    if (s->rank == 0) {
        while (b.ranks_done < s->ranks - 1) receive(jp, 0);
    } else {
        for (int i = 0; i < NSLOTS; ++i) MPI_Wait(&b.slot[i].req, MPI_STATUS_IGNORE);
        const int sig = wb_stop_requested();
        MPI_Send(&sig, (int)sizeof sig, MPI_BYTE, 0, TAG_DONE, MPI_COMM_WORLD);
    }
    for (int i = 0; i < NSLOTS; ++i) free(b.slot[i].buf);
    free(b.in.buf);
    jp->backend = NULL;
    jp->send = NULL;
    if (s->rank == 0) rc = wb_jpool_verdict(jp, WB_OK, err);
    MPI_Bcast(&rc, 1, MPI_INT, 0, MPI_COMM_WORLD);
    return rc;
}
