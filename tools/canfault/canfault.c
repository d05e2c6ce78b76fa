/* canfault: a userspace CAN gateway with seeded fault injection.
 *
 *   canfault -a IFACE_A -b IFACE_B [options]
 *
 * Forwards every classic CAN frame received on IFACE_A to IFACE_B and back
 * (two CAN_RAW sockets; a socket never receives its own frames, so nothing
 * loops). Either side may also be fd:N, an inherited socketpair end (the
 * shared link of msgs/can/can_link.h), so the gateway runs without a bus in a
 * test. Faults apply to the frames selected by --dir and --ids, starting
 * after the trigger (--after-id/--after-count), each with a probability drawn
 * from one seeded RNG (xorshift64*: same seed and same frame sequence, same
 * faults):
 *
 *   --drop PCT         drop the frame
 *   --dup PCT          forward it twice
 *   --reorder PCT      hold it and send it after the next forwarded frame of
 *                      the same direction (a swap), or after --hold-ms
 *   --bad-dlc PCT      also send a copy of it with a wrong DLC (the codec must
 *                      reject it); with --bad-dlc-replace the frame itself is
 *                      sent with the wrong DLC instead (a loss for the receiver)
 *   --inject PCT       after it, also send a frame with an ID outside the
 *                      protocol (--inject-id, default 0x555) to both sides
 *   --stall-ms T       when triggered, stop forwarding for T ms in the
 *                      selected direction(s); the frames are queued (up to
 *                      CANFAULT_QUEUE_CAP) and released in order afterwards
 *
 * Selection: --dir a2b|b2a|both (default both), --ids LIST (comma-separated
 * hex IDs or ranges, e.g. 0x181-0x183,0x191; default all). Trigger: faults
 * start after the N-th frame with ID --after-id has passed (in either
 * direction; default: at once). --seed N (default 1). --stats FILE: the
 * counters as key=value lines at exit (written atomically, common/io); they are
 * also printed on stderr. DIR_rx_dropped_kernel counts the frames the kernel
 * dropped from the gateway's own receive buffer (SO_RXQ_OVFL): faults nobody
 * asked for. --ready FILE: created once both sockets are bound.
 * --trigger-file FILE: created when the trigger fires (lets a test act on a
 * process at a deterministic point of a lockstep run).
 * Ends on SIGINT/SIGTERM (the handler only sets a flag).
 *
 * Exit status: 0 after a signal, 1 on a socket error, 2 on bad usage. */
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>

#include "can/can_link.h"
#include "io/atomic_file.h"
#include "sig/sig_stop.h"

#define CANFAULT_MAX_ID_RANGES 32        /* entries of --ids */
#define CANFAULT_QUEUE_CAP     8192      /* frames queued per direction during a stall */
#define CANFAULT_RCVBUF_BYTES  (1 << 20) /* vcan has no flow control */
#define CANFAULT_DEFAULT_HOLD_MS 5       /* longest hold of a reordered frame [ms] */
#define CANFAULT_DEFAULT_INJECT_ID 0x555u

enum { DIR_A2B = 0, DIR_B2A = 1, NUM_DIRS = 2 };
static const char *const dir_names[NUM_DIRS] = {"a2b", "b2a"};

typedef struct {
    canid_t lo, hi;                      /* inclusive range of 11-bit IDs */
} id_range_t;

typedef struct {
    const char *ifname[NUM_DIRS];        /* source interface of each direction: A for a2b, B for b2a */
    int dir_mask;                        /* bit per direction that faults apply to */
    id_range_t ids[CANFAULT_MAX_ID_RANGES]; /* selected IDs; none = all */
    int num_ids;
    uint64_t seed;                       /* RNG seed */
    double drop_pct, dup_pct, reorder_pct, bad_dlc_pct, inject_pct;   /* [%] */
    long stall_ms;                       /* [ms], 0 = no stall */
    long hold_ms;                        /* longest hold of a reordered frame [ms] */
    canid_t inject_id;                   /* ID of injected frames */
    int have_trigger;                    /* --after-id given */
    canid_t after_id;                    /* trigger frame ID */
    long after_count;                    /* faults start after this many trigger frames */
    const char *stats_path;              /* NULL: stderr only */
    const char *ready_path;              /* NULL: none */
    const char *trigger_path;            /* NULL: none */
    int bad_dlc_replace;                 /* --bad-dlc changes the frame instead of adding a copy */
} options_t;

typedef struct {
    int64_t rx, forwarded, dropped, duplicated, reordered, bad_dlc, injected, stalled, queue_overflow, rejected_size;
    uint32_t rx_dropped_kernel;          /* frames the kernel dropped before we read them (SO_RXQ_OVFL) */
} dir_stats_t;

typedef struct {
    struct can_frame frames[CANFAULT_QUEUE_CAP];   /* FIFO storage */
    int head, count;
} frame_queue_t;

typedef struct {
    int fd[NUM_DIRS];                    /* fd[d] receives the frames of direction d (on its source iface) */
    dir_stats_t st[NUM_DIRS];
    frame_queue_t stall_q[NUM_DIRS];     /* frames held back by a stall */
    int held[NUM_DIRS];                  /* a reordered frame is held */
    struct can_frame held_frame[NUM_DIRS];
    int64_t held_since_ns[NUM_DIRS];     /* [ns] */
    int triggered;                       /* faults active */
    long trigger_seen;                   /* trigger frames seen */
    int stall_done;                      /* the stall happened already */
    int64_t stall_until_ns;              /* stall ends at [ns], 0 = no stall running */
    int64_t stall_start_ns;              /* [ns] CLOCK_MONOTONIC */
    uint64_t rng;                        /* xorshift64* state */
} gateway_t;


static int64_t now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);   /* cannot fail for CLOCK_MONOTONIC */
    return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

static double rng_uniform(gateway_t *g)
{
    /* xorshift64* (Vigna): small, fast, fully determined by the seed. */
    g->rng ^= g->rng >> 12;
    g->rng ^= g->rng << 25;
    g->rng ^= g->rng >> 27;
    uint64_t r = g->rng * 0x2545F4914F6CDD1DULL;
    return (double)(r >> 11) * (1.0 / 9007199254740992.0);   /* [0, 1) */
}

static int chance(gateway_t *g, double pct) { return pct > 0 && rng_uniform(g) * 100.0 < pct; }

/* The socket of one side: msgs/can/can_link (an interface, or an inherited
 * fd:N link for a test without a bus). Returns the fd or -1 (reported). */
static int open_can(const char *opt, const char *ifname)
{
    const can_link_opts_t lo = {.rcvbuf_bytes = CANFAULT_RCVBUF_BYTES, .rxq_ovfl = 1};
    can_link_t link;
    char why[CAN_LINK_WHY_BYTES];
    if (can_link_open(ifname, &lo, &link, why, sizeof why) != 0) {
        fprintf(stderr, "canfault: %s %s\n", opt, why);
        return -1;
    }
    return link.fd;
}

/* Write to the destination of direction d (the other direction's socket). */
static int send_to(gateway_t *g, const options_t *o, int d, const struct can_frame *f)
{
    int fd = g->fd[1 - d];
    for (int attempt = 0; attempt < 100; attempt++) {
        ssize_t n = write(fd, f, sizeof *f);
        if (n == (ssize_t)CAN_MTU) return 0;
        if (n < 0 && errno == EINTR) continue;
        if (n < 0 && errno == ENOBUFS) {   /* the interface queue is full: wait briefly */
            struct timespec ts = {0, 100000};
            nanosleep(&ts, NULL);
            continue;
        }
        /* an fd: link whose peer has ended: a frame to it is lost, as on a
         * bus without that node (the other direction still drains) */
        if (n < 0 && errno == EPIPE) return 0;
        if (n < 0)
            fprintf(stderr, "canfault: write frame 0x%03x to %s: %s\n", (unsigned)f->can_id, o->ifname[1 - d],
                    strerror(errno));
        else
            fprintf(stderr, "canfault: write to %s: short write %zd of %zu bytes\n", o->ifname[1 - d], n, sizeof *f);
        return -1;
    }
    fprintf(stderr, "canfault: write to %s: no buffer space after 100 attempts\n", o->ifname[1 - d]);
    return -1;
}

static int selected(const options_t *o, int d, canid_t id)
{
    if (!(o->dir_mask & (1 << d))) return 0;
    if (o->num_ids == 0) return 1;
    for (int i = 0; i < o->num_ids; i++)
        if (id >= o->ids[i].lo && id <= o->ids[i].hi) return 1;
    return 0;
}

/* Forward one frame (after the stall queue and the reorder hold). */
static int forward(gateway_t *g, const options_t *o, int d, const struct can_frame *f)
{
    if (send_to(g, o, d, f) != 0) return -1;
    g->st[d].forwarded++;
    if (g->held[d]) {   /* the swap: the held frame goes after this one */
        g->held[d] = 0;
        if (send_to(g, o, d, &g->held_frame[d]) != 0) return -1;
        g->st[d].forwarded++;
    }
    return 0;
}

static int release_held(gateway_t *g, const options_t *o, int d)
{
    if (!g->held[d]) return 0;
    g->held[d] = 0;
    if (send_to(g, o, d, &g->held_frame[d]) != 0) return -1;
    g->st[d].forwarded++;
    return 0;
}

/* One received frame of direction d through the faults. */
static int handle(gateway_t *g, const options_t *o, int d, const struct can_frame *f_in)
{
    struct can_frame f = *f_in;
    canid_t id = f.can_id & CAN_EFF_MASK;
    g->st[d].rx++;
    if (o->have_trigger && !g->triggered && !(f.can_id & CAN_EFF_FLAG) && id == o->after_id &&
        ++g->trigger_seen >= o->after_count) {
        g->triggered = 1;
        fprintf(stderr, "canfault: faults active after %ld frames 0x%03x\n", g->trigger_seen, (unsigned)o->after_id);
        if (o->trigger_path != NULL) {
            int fd = open(o->trigger_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
            if (fd < 0 || close(fd) != 0) {
                fprintf(stderr, "canfault: create %s: %s\n", o->trigger_path, strerror(errno));
                return -1;
            }
        }
    }
    int sel = g->triggered && selected(o, d, id);

    if (sel && o->stall_ms > 0 && !g->stall_done && g->stall_until_ns == 0) {
        g->stall_start_ns = now_ns();
        g->stall_until_ns = g->stall_start_ns + (int64_t)o->stall_ms * 1000000LL;
        g->stall_done = 1;
        fprintf(stderr, "canfault: stall of %ld ms starts (%s)\n", o->stall_ms, dir_names[d]);
    }
    if (g->stall_until_ns != 0 && (o->dir_mask & (1 << d))) {
        frame_queue_t *q = &g->stall_q[d];
        if (q->count >= CANFAULT_QUEUE_CAP) {
            g->st[d].queue_overflow++;
            return 0;
        }
        q->frames[(q->head + q->count) % CANFAULT_QUEUE_CAP] = f;
        q->count++;
        g->st[d].stalled++;
        return 0;
    }
    if (!sel) return forward(g, o, d, &f);

    if (chance(g, o->drop_pct)) {
        g->st[d].dropped++;
        return 0;
    }
    if (chance(g, o->bad_dlc_pct)) {
        /* A wrong length for this ID: one byte shorter (or longer when empty). */
        struct can_frame bad = f;
        bad.can_dlc = f.can_dlc > 0 ? (uint8_t)(f.can_dlc - 1) : 1;
        g->st[d].bad_dlc++;
        if (o->bad_dlc_replace) f = bad;
        else if (send_to(g, o, d, &bad) != 0) return -1;
    }
    if (!g->held[d] && chance(g, o->reorder_pct)) {
        g->held[d] = 1;
        g->held_frame[d] = f;
        g->held_since_ns[d] = now_ns();
        g->st[d].reordered++;
        return 0;
    }
    if (forward(g, o, d, &f) != 0) return -1;
    if (chance(g, o->dup_pct)) {
        if (send_to(g, o, d, &f) != 0) return -1;
        g->st[d].duplicated++;
    }
    if (chance(g, o->inject_pct)) {
        struct can_frame inj;
        memset(&inj, 0, sizeof inj);
        inj.can_id = o->inject_id;
        inj.can_dlc = 8;
        for (int i = 0; i < 8; i++) inj.data[i] = (uint8_t)(rng_uniform(g) * 256.0);
        for (int dd = 0; dd < NUM_DIRS; dd++)
            if (send_to(g, o, dd, &inj) != 0) return -1;
        g->st[d].injected++;
    }
    return 0;
}

/* Timers: the end of a stall, the longest hold of a reordered frame. */
static int run_timers(gateway_t *g, const options_t *o)
{
    int64_t t = now_ns();
    if (g->stall_until_ns != 0 && t >= g->stall_until_ns) {
        g->stall_until_ns = 0;
        fprintf(stderr, "canfault: stall ends after %.1f ms; releasing %d + %d queued frames\n",
                (double)(t - g->stall_start_ns) / 1e6, g->stall_q[0].count, g->stall_q[1].count);
        for (int d = 0; d < NUM_DIRS; d++) {
            frame_queue_t *q = &g->stall_q[d];
            while (q->count > 0) {
                if (forward(g, o, d, &q->frames[q->head]) != 0) return -1;
                q->head = (q->head + 1) % CANFAULT_QUEUE_CAP;
                q->count--;
            }
            q->head = 0;
        }
    }
    for (int d = 0; d < NUM_DIRS; d++)
        if (g->held[d] && t - g->held_since_ns[d] >= (int64_t)o->hold_ms * 1000000LL && release_held(g, o, d) != 0)
            return -1;
    return 0;
}

/* The gateway stops (a peer closed): what a stall or a reorder still holds
 * goes out first, as the frames the closing side sent last (the executive's
 * end of plan) must reach the other side. */
static int flush_held(gateway_t *g, const options_t *o)
{
    if (g->stall_until_ns != 0) g->stall_until_ns = now_ns();   /* ends the stall: run_timers releases its queue */
    if (run_timers(g, o) != 0) return -1;
    for (int d = 0; d < NUM_DIRS; d++)
        if (release_held(g, o, d) != 0) return -1;
    return 0;
}

static int next_timeout_ms(const gateway_t *g, const options_t *o)
{
    int64_t t = now_ns(), next = t + 100000000LL;   /* at least every 100 ms (signals) */
    if (g->stall_until_ns != 0 && g->stall_until_ns < next) next = g->stall_until_ns;
    for (int d = 0; d < NUM_DIRS; d++) {
        int64_t h = g->held_since_ns[d] + (int64_t)o->hold_ms * 1000000LL;
        if (g->held[d] && h < next) next = h;
    }
    int64_t ms = (next - t + 999999) / 1000000LL;
    return ms < 0 ? 0 : (int)ms;
}

static int write_stats(const gateway_t *g, const options_t *o)
{
    char buf[2048];
    int len = 0;
    len += snprintf(buf + len, sizeof buf - (size_t)len, "seed=%" PRIu64 "\ntriggered=%d\n", o->seed, g->triggered);
    for (int d = 0; d < NUM_DIRS && len < (int)sizeof buf; d++) {
        const dir_stats_t *s = &g->st[d];
        len += snprintf(buf + len, sizeof buf - (size_t)len,
                        "%s_rx=%" PRId64 "\n%s_forwarded=%" PRId64 "\n%s_dropped=%" PRId64 "\n%s_duplicated=%" PRId64
                        "\n%s_reordered=%" PRId64 "\n%s_bad_dlc=%" PRId64 "\n%s_injected=%" PRId64
                        "\n%s_stalled=%" PRId64 "\n%s_queue_overflow=%" PRId64 "\n%s_rejected_size=%" PRId64
                        "\n%s_rx_dropped_kernel=%" PRIu32 "\n",
                        dir_names[d], s->rx, dir_names[d], s->forwarded, dir_names[d], s->dropped, dir_names[d],
                        s->duplicated, dir_names[d], s->reordered, dir_names[d], s->bad_dlc, dir_names[d], s->injected,
                        dir_names[d], s->stalled, dir_names[d], s->queue_overflow, dir_names[d], s->rejected_size,
                        dir_names[d], s->rx_dropped_kernel);
    }
    if (len >= (int)sizeof buf) len = (int)sizeof buf - 1;
    fputs(buf, stderr);
    if (o->stats_path == NULL) return 0;
    char msg[ATOMIC_FILE_MSG_LEN];
    if (atomic_file_write_all(o->stats_path, buf, (size_t)len, 0, msg, sizeof msg) != 0) {
        fprintf(stderr, "canfault: --stats: %s\n", msg);
        return -1;
    }
    return 0;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: canfault -a IFACE_A -b IFACE_B [--seed N] [--dir a2b|b2a|both] [--ids LIST]\n"
               "                [--drop PCT] [--dup PCT] [--reorder PCT] [--bad-dlc PCT] [--inject PCT]\n"
               "                [--inject-id ID] [--stall-ms T] [--hold-ms T] [--after-id ID --after-count N]\n"
               "                [--bad-dlc-replace] [--stats FILE] [--ready FILE] [--trigger-file FILE]\n");
}

static int parse_num(const char *opt, const char *s, double lo, double hi, double *out)
{
    char *end = NULL;
    errno = 0;
    double v = strtod(s, &end);
    if (errno != 0 || end == s || *end != '\0' || !(v >= lo && v <= hi)) {
        fprintf(stderr, "canfault: %s: expected a number in [%g, %g], got '%s'\n", opt, lo, hi, s);
        return -1;
    }
    *out = v;
    return 0;
}

static int parse_id(const char *opt, const char *s, canid_t *out)
{
    char *end = NULL;
    errno = 0;
    unsigned long v = strtoul(s, &end, 0);
    if (errno != 0 || end == s || *end != '\0' || v > CAN_SFF_MASK) {
        fprintf(stderr, "canfault: %s: expected an 11-bit CAN ID (0..0x7ff), got '%s'\n", opt, s);
        return -1;
    }
    *out = (canid_t)v;
    return 0;
}

static int parse_ids(const char *s, options_t *o)
{
    char buf[512];
    if (strlen(s) >= sizeof buf) {
        fprintf(stderr, "canfault: --ids: list too long\n");
        return -1;
    }
    strcpy(buf, s);
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok != NULL; tok = strtok_r(NULL, ",", &save)) {
        if (o->num_ids >= CANFAULT_MAX_ID_RANGES) {
            fprintf(stderr, "canfault: --ids: more than %d entries\n", CANFAULT_MAX_ID_RANGES);
            return -1;
        }
        id_range_t r;
        char *dash = strchr(tok, '-');
        if (dash != NULL) {
            *dash = '\0';
            if (parse_id("--ids", tok, &r.lo) != 0 || parse_id("--ids", dash + 1, &r.hi) != 0) return -1;
        } else {
            if (parse_id("--ids", tok, &r.lo) != 0) return -1;
            r.hi = r.lo;
        }
        if (r.hi < r.lo) {
            fprintf(stderr, "canfault: --ids: empty range 0x%03x-0x%03x\n", (unsigned)r.lo, (unsigned)r.hi);
            return -1;
        }
        o->ids[o->num_ids++] = r;
    }
    return 0;
}

static int parse_args(int argc, char **argv, options_t *o)
{
    memset(o, 0, sizeof *o);
    o->dir_mask = 3;
    o->seed = 1;
    o->hold_ms = CANFAULT_DEFAULT_HOLD_MS;
    o->inject_id = CANFAULT_DEFAULT_INJECT_ID;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *v = i + 1 < argc ? argv[i + 1] : NULL;
        double x;
        if (v == NULL && strcmp(a, "-h") != 0 && strcmp(a, "--help") != 0 && strcmp(a, "--bad-dlc-replace") != 0) {
            fprintf(stderr, "canfault: option '%s' needs a value\n", a);
            return -1;
        }
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            usage(stdout);
            exit(0);
        } else if (strcmp(a, "-a") == 0) {
            o->ifname[DIR_A2B] = v;
        } else if (strcmp(a, "-b") == 0) {
            o->ifname[DIR_B2A] = v;
        } else if (strcmp(a, "--seed") == 0) {
            if (parse_num(a, v, 0, 1.8e19, &x) != 0) return -1;
            o->seed = (uint64_t)x;
        } else if (strcmp(a, "--dir") == 0) {
            if (strcmp(v, "a2b") == 0) o->dir_mask = 1;
            else if (strcmp(v, "b2a") == 0) o->dir_mask = 2;
            else if (strcmp(v, "both") == 0) o->dir_mask = 3;
            else {
                fprintf(stderr, "canfault: --dir: expected a2b, b2a or both, got '%s'\n", v);
                return -1;
            }
        } else if (strcmp(a, "--ids") == 0) {
            if (parse_ids(v, o) != 0) return -1;
        } else if (strcmp(a, "--drop") == 0) {
            if (parse_num(a, v, 0, 100, &o->drop_pct) != 0) return -1;
        } else if (strcmp(a, "--dup") == 0) {
            if (parse_num(a, v, 0, 100, &o->dup_pct) != 0) return -1;
        } else if (strcmp(a, "--reorder") == 0) {
            if (parse_num(a, v, 0, 100, &o->reorder_pct) != 0) return -1;
        } else if (strcmp(a, "--bad-dlc") == 0) {
            if (parse_num(a, v, 0, 100, &o->bad_dlc_pct) != 0) return -1;
        } else if (strcmp(a, "--inject") == 0) {
            if (parse_num(a, v, 0, 100, &o->inject_pct) != 0) return -1;
        } else if (strcmp(a, "--inject-id") == 0) {
            if (parse_id(a, v, &o->inject_id) != 0) return -1;
        } else if (strcmp(a, "--stall-ms") == 0) {
            if (parse_num(a, v, 1, 600000, &x) != 0) return -1;
            o->stall_ms = (long)x;
        } else if (strcmp(a, "--hold-ms") == 0) {
            if (parse_num(a, v, 0, 10000, &x) != 0) return -1;
            o->hold_ms = (long)x;
        } else if (strcmp(a, "--after-id") == 0) {
            if (parse_id(a, v, &o->after_id) != 0) return -1;
            o->have_trigger = 1;
        } else if (strcmp(a, "--after-count") == 0) {
            if (parse_num(a, v, 0, 1e9, &x) != 0) return -1;
            o->after_count = (long)x;
        } else if (strcmp(a, "--stats") == 0) {
            o->stats_path = v;
        } else if (strcmp(a, "--trigger-file") == 0) {
            o->trigger_path = v;
        } else if (strcmp(a, "--bad-dlc-replace") == 0) {
            o->bad_dlc_replace = 1;
            continue;   /* no value */
        } else if (strcmp(a, "--ready") == 0) {
            o->ready_path = v;
        } else {
            fprintf(stderr, "canfault: unknown option '%s'\n", a);
            return -1;
        }
        i++;
    }
    if (o->ifname[DIR_A2B] == NULL || o->ifname[DIR_B2A] == NULL) {
        fprintf(stderr, "canfault: -a and -b are required\n");
        return -1;
    }
    if (strcmp(o->ifname[DIR_A2B], o->ifname[DIR_B2A]) == 0) {
        fprintf(stderr, "canfault: -a and -b must be different interfaces (a gateway onto itself loops)\n");
        return -1;
    }
    return 0;
}

static gateway_t g_gw;   /* large (the stall queues): static storage */

int main(int argc, char **argv)
{
    options_t o;
    if (parse_args(argc, argv, &o) != 0) {
        usage(stderr);
        return 2;
    }
    gateway_t *g = &g_gw;
    g->rng = o.seed ^ 0x9E3779B97F4A7C15ULL;
    if (g->rng == 0) g->rng = 1;   /* xorshift must not start at 0 */
    g->triggered = !o.have_trigger;

    if (sig_stop_install(0) != 0) {
        fprintf(stderr, "canfault: sigaction: %s\n", strerror(errno));
        return 1;
    }
    g->fd[DIR_A2B] = open_can("-a", o.ifname[DIR_A2B]);
    if (g->fd[DIR_A2B] < 0) return 1;
    g->fd[DIR_B2A] = open_can("-b", o.ifname[DIR_B2A]);
    if (g->fd[DIR_B2A] < 0) {
        close(g->fd[DIR_A2B]);
        return 1;
    }
    if (o.ready_path != NULL) {
        int fd = open(o.ready_path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd < 0 || close(fd) != 0) {
            fprintf(stderr, "canfault: create %s: %s\n", o.ready_path, strerror(errno));
            return 1;
        }
    }
    fprintf(stderr, "canfault: %s <-> %s, seed %" PRIu64 "\n", o.ifname[0], o.ifname[1], o.seed);

    int rc = 0, peer_closed = 0;
    while (!sig_stop_received) {
        struct pollfd pfd[NUM_DIRS] = {{.fd = g->fd[0], .events = POLLIN, .revents = 0},
                                       {.fd = g->fd[1], .events = POLLIN, .revents = 0}};
        int pr = poll(pfd, NUM_DIRS, next_timeout_ms(g, &o));
        if (pr < 0) {
            if (errno == EINTR) continue;
            fprintf(stderr, "canfault: poll: %s\n", strerror(errno));
            rc = 1;
            break;
        }
        for (int d = 0; d < NUM_DIRS && rc == 0 && !peer_closed; d++) {
            /* An fd: link whose peer closed (the executive ended) still holds
             * its last frames (POLLIN | POLLHUP): forward them, then stop. */
            const int hup = (pfd[d].revents & POLLHUP) != 0;
            if (pfd[d].revents & (POLLERR | POLLNVAL)) {
                fprintf(stderr, "canfault: socket on %s: poll revents 0x%x\n", o.ifname[d], (unsigned)pfd[d].revents);
                rc = 1;
                break;
            }
            if (hup) {
                fprintf(stderr, "canfault: %s closed by its peer: stopping after its last frames\n", o.ifname[d]);
                peer_closed = 1;
            }
            if (!(pfd[d].revents & POLLIN)) continue;
            /* Bounded drain per wake-up so that one side cannot starve the
             * other; a closed link is read to its end, nothing follows it. */
            for (int k = 0; hup || k < 64; k++) {
                struct can_frame f;
                char why[CAN_LINK_WHY_BYTES];
                can_link_rx_t r = can_link_recv(g->fd[d], o.ifname[d], &f, &g->st[d].rx_dropped_kernel, why, sizeof why);
                if (r == CAN_LINK_RX_NONE) break;
                if (r == CAN_LINK_RX_RESET) continue;   /* fd link: the queued frames follow */
                /* The end of a closed link (also when it closed after this
                 * wake-up's poll): nothing follows it. */
                if (r == CAN_LINK_RX_CLOSED) {
                    peer_closed = 1;
                    break;
                }
                if (r < 0) {
                    fprintf(stderr, "canfault: %s %s\n", d == DIR_A2B ? "-a" : "-b", why);
                    rc = 1;
                    break;
                }
                if (r == CAN_LINK_RX_BAD_SIZE) {   /* CAN FD or truncated: not forwarded */
                    g->st[d].rejected_size++;
                    continue;
                }
                if (handle(g, &o, d, &f) != 0) {
                    rc = 1;
                    break;
                }
            }
        }
        if (rc != 0) break;
        if (peer_closed) {
            if (flush_held(g, &o) != 0) rc = 1;
            break;
        }
        if (run_timers(g, &o) != 0) {
            rc = 1;
            break;
        }
    }
    if (write_stats(g, &o) != 0 && rc == 0) rc = 1;
    for (int d = 0; d < NUM_DIRS; d++)
        if (close(g->fd[d]) != 0) fprintf(stderr, "canfault: close socket on %s: %s\n", o.ifname[d], strerror(errno));
    return rc;
}
