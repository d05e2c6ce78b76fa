/* Flight recorder ring buffer. */
#include "recorder.h"

#include "io/atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <inttypes.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

void recorder_init(recorder_t *r)
{
    r->head = 0;
    r->count = 0;
}

void recorder_push(recorder_t *r, const recorder_entry_t *e)
{
    r->entries[r->head] = *e;
    r->head = (r->head + 1) % RECORDER_CAPACITY;
    if (r->count < RECORDER_CAPACITY) r->count++;
}

const recorder_entry_t *recorder_get(const recorder_t *r, int i)
{
    if (i < 0 || i >= r->count) return NULL;
    int idx = (r->head - r->count + i + RECORDER_CAPACITY) % RECORDER_CAPACITY;
    return &r->entries[idx];
}

/* Append text to a fixed buffer and write it out when full: open/write/fsync
 * instead of stdio, so that a dump in the loop (on a fault) allocates nothing. */
typedef struct {
    int fd;
    char buf[8192];
    size_t len;
    int err;   /* errno of the first failure, 0 = none */
} dump_out_t;

static void out_flush(dump_out_t *o)
{
    size_t off = 0;
    while (o->err == 0 && off < o->len) {
        ssize_t n = write(o->fd, o->buf + off, o->len - off);
        if (n < 0) {
            if (errno == EINTR) continue;
            o->err = errno;
        } else {
            off += (size_t)n;
        }
    }
    o->len = 0;
}

static void out_printf(dump_out_t *o, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void out_printf(dump_out_t *o, const char *fmt, ...)
{
    if (sizeof o->buf - o->len < 512) out_flush(o);
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(o->buf + o->len, sizeof o->buf - o->len, fmt, ap);
    va_end(ap);
    if (n > 0) o->len += (size_t)n < sizeof o->buf - o->len ? (size_t)n : sizeof o->buf - o->len - 1;
}

int recorder_dump(const recorder_t *r, const char *path, const char *reason)
{
    static atomic_file_t af;   /* 4.5 KB and */
    static dump_out_t o;       /* 8 KB: not on the loop's stack */
    if (atomic_file_begin(&af, path, 0) != 0) {
        fprintf(stderr, "executive: flight recorder: %s\n", af.msg);
        return -1;
    }
    o.len = 0;
    o.err = 0;
    o.fd = atomic_file_fd(&af);
    out_printf(&o, "# executive flight recorder: last %d ticks, oldest first\n# reason: %s\n", r->count,
               reason ? reason : "-");
    out_printf(&o, "# tick t_ns state segment fb_counter fb_fresh grip_status q_cmd[6] qd_cmd[6] q_meas[6] "
                   "grip_width_cmd grip_width tracking_pos_m tracking_rot_rad\n");
    for (int i = 0; i < r->count; i++) {
        const recorder_entry_t *e = recorder_get(r, i);
        out_printf(&o, "%" PRId64 " %" PRId64 " %d %d %u %u %u", e->tick, e->t_ns, e->state, e->segment,
                   (unsigned)e->fb_counter, (unsigned)e->fb_fresh, (unsigned)e->grip_status);
        for (int j = 0; j < UR5E_DOF; j++) out_printf(&o, " %.9g", e->q_cmd_rad[j]);
        for (int j = 0; j < UR5E_DOF; j++) out_printf(&o, " %.9g", e->qd_cmd_rad_s[j]);
        for (int j = 0; j < UR5E_DOF; j++) out_printf(&o, " %.9g", e->q_meas_rad[j]);
        out_printf(&o, " %.9g %.9g %.6g %.6g\n", e->grip_width_cmd_m, e->grip_width_m, e->tracking_pos_m,
                   e->tracking_rot_rad);
    }
    out_flush(&o);
    if (o.err != 0) atomic_file_fail(&af, o.err, "write");
    if (atomic_file_commit(&af) != 0) {
        const int err = errno;
        fprintf(stderr, "executive: flight recorder: %s\n", af.msg);
        errno = err;
        return -1;
    }
    return 0;
}
