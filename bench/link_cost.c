/* link_cost: what the kernel charges the executive's loop for its CAN link
 * (bench section 2: where the real loop's compute time goes).
 *
 *   link_cost [--ticks N] [--rate HZ] [--loop-cpu C] [--peer-cpu P]   (root: SCHED_FIFO, PM QoS)
 *
 * The link of the real-time replays: a SOCK_SEQPACKET socketpair carrying
 * whole CAN frames (tools/dev/replay_local.py), 1 MB buffers. A "loop"
 * process (CPU C, SCHED_FIFO 80 if permitted) paced by clock_nanosleep
 * TIMER_ABSTIME does per tick what the executive's does: drain the feedback
 * queued since the last tick, then write ARM_SP_A/B/C, GRIP_SP and SYNC. A
 * "peer" process (CPU P, SCHED_FIFO 70 if permitted) answers every SYNC with
 * ARM_FB_POS_A/B/C and GRIP_FB (the per-tick feedback of msgs/CAN_PROTOCOL.md).
 *
 * Three runs, one after the other: a peer that waits for frames in ppoll (as
 * the sim does: the loop's first write each tick wakes it on the other CPU),
 * the same while the loop holds the PM QoS request /dev/cpu_dma_latency = 0
 * (as the executive does: an idle CPU polls instead of sleeping, so waking it
 * is cheaper), and a peer that never waits on the socket (it sleeps 200 us at
 * a time and drains: the loop's writes wake nobody). Each run records the
 * kernel's PM QoS target as it starts (another program may hold a request). Two ways to move the frames, alternating
 * every 100 ticks: one syscall per frame (msgs/can/can_link.c's reader until
 * it finds the queue empty, one write per frame, as the executive does) and
 * batched (one recvmmsg, one sendmmsg). Besides, the cost of a bare syscall
 * (getppid) and of a clock read.
 *
 * Prints one JSON object on stdout: per peer and way, the per-tick time to
 * receive (and frames received) and to send 5 frames, median / p90 / p99 [us].
 * Every syscall is checked; a failure is reported with its context, exit 1. */
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <sched.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "can/can_link.h"
#include "can/ur5e_can.h"

#define LOOP_FIFO_PRIORITY 80      /* the executive's (executive/rt.h) */
#define PEER_FIFO_PRIORITY 70      /* the sim's in make bench */
#define LINK_BUF_BYTES (1 << 20)   /* replay_local.py's SO_SNDBUF / SO_RCVBUF */
#define TX_FRAMES 5                /* ARM_SP_A/B/C, GRIP_SP, SYNC */
#define FB_FRAMES 4                /* ARM_FB_POS_A/B/C, GRIP_FB */
#define RX_BATCH 64                /* frames one recvmmsg takes at most */
#define SWITCH_EVERY 100           /* ticks per way before alternating */
#define WARMUP_TICKS 50            /* first ticks of each peer not measured */
#define MAX_TICKS 100000           /* --ticks bound (static storage) */
#define NOWAIT_PEER_SLEEP_NS 200000L   /* the peer that never waits on the socket sleeps this long [ns] */
#define PM_QOS_PATH "/dev/cpu_dma_latency"   /* executive/rt.h RT_CPU_DMA_LATENCY_PATH */

enum { WAY_SINGLE = 0, WAY_BATCH = 1, WAYS };
static const char *const WAY_NAMES[WAYS] = {"per_frame_syscalls", "batched_mmsg"};

static double g_rx_us[WAYS][MAX_TICKS], g_tx_us[WAYS][MAX_TICKS];   /* per measured tick [us] */
static long g_rx_frames[WAYS];                                      /* frames received [count] */
static int g_n[WAYS];                                               /* measured ticks per way [count] */

static void die(const char *what)
{
    fprintf(stderr, "link_cost: %s: %s\n", what, strerror(errno));
    exit(1);
}

static int64_t now_ns(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0) die("clock_gettime(CLOCK_MONOTONIC)");
    return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

/* Pin to cpu and ask for SCHED_FIFO prio; returns 1 when FIFO took (0: not permitted, reported). */
static int place(const char *who, int cpu, int prio)
{
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(cpu, &set);
    if (sched_setaffinity(0, sizeof set, &set) != 0) {
        fprintf(stderr, "link_cost: %s: sched_setaffinity(CPU %d): %s\n", who, cpu, strerror(errno));
        exit(1);
    }
    struct sched_param sp;
    memset(&sp, 0, sizeof sp);
    sp.sched_priority = prio;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) != 0) {
        fprintf(stderr, "link_cost: %s: warning: sched_setscheduler(SCHED_FIFO, %d): %s\n", who, prio,
                strerror(errno));
        return 0;
    }
    return 1;
}

static void frame(struct can_frame *f, uint32_t id, uint8_t dlc)
{
    memset(f, 0, sizeof *f);
    f->can_id = id;
    f->can_dlc = dlc;
}

/* One frame; 0, or -1 with errno set (a short write is reported and exits). */
static int write_frame(int fd, const struct can_frame *f, const char *who)
{
    for (;;) {
        ssize_t n = write(fd, f, sizeof *f);
        if (n == (ssize_t)CAN_MTU) return 0;
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) return -1;
        fprintf(stderr, "link_cost: %s: short write %zd of %zu bytes\n", who, n, sizeof *f);
        exit(1);
    }
}

/* The peer: answers every SYNC with the per-tick feedback; ends at end of file. */
static void peer(int fd, int waits, int cpu)
{
    (void)place("peer", cpu, PEER_FIFO_PRIORITY);
    struct can_frame fb[FB_FRAMES];
    frame(&fb[0], UR5E_CAN_ID_ARM_FB_POS_A, 8);
    frame(&fb[1], UR5E_CAN_ID_ARM_FB_POS_B, 8);
    frame(&fb[2], UR5E_CAN_ID_ARM_FB_POS_C, 8);
    frame(&fb[3], UR5E_CAN_ID_GRIP_FB, 8);
    for (;;) {
        if (waits) {
            struct pollfd p = {.fd = fd, .events = POLLIN, .revents = 0};
            struct timespec to = {.tv_sec = 0, .tv_nsec = 5000000L};
            if (ppoll(&p, 1, &to, NULL) < 0 && errno != EINTR) die("peer: ppoll");
        } else {
            struct timespec to = {.tv_sec = 0, .tv_nsec = NOWAIT_PEER_SLEEP_NS};
            if (clock_nanosleep(CLOCK_MONOTONIC, 0, &to, NULL) != 0 && errno != EINTR) die("peer: clock_nanosleep");
        }
        for (;;) {
            struct can_frame f;
            char why[CAN_LINK_WHY_BYTES];
            can_link_rx_t r = can_link_recv(fd, "peer", &f, NULL, why, sizeof why);
            if (r == CAN_LINK_RX_NONE) break;
            if (r == CAN_LINK_RX_CLOSED || r == CAN_LINK_RX_RESET) _exit(0);   /* the loop is done */
            if (r < 0) {
                fprintf(stderr, "link_cost: %s\n", why);
                _exit(1);
            }
            if (r == CAN_LINK_RX_FRAME && f.can_id == UR5E_CAN_ID_SYNC)
                for (int i = 0; i < FB_FRAMES; i++)
                    if (write_frame(fd, &fb[i], "peer: write feedback") != 0) {
                        if (errno == EPIPE || errno == ECONNRESET) _exit(0);   /* the loop closed the link: done */
                        die("peer: write feedback");
                    }
        }
    }
}

/* Drain the link; returns the frames read. */
static int rx_single(int fd)
{
    int got = 0;
    for (;;) {
        struct can_frame f;
        char why[CAN_LINK_WHY_BYTES];
        can_link_rx_t r = can_link_recv(fd, "loop", &f, NULL, why, sizeof why);
        if (r == CAN_LINK_RX_NONE) return got;
        if (r < 0) {
            fprintf(stderr, "link_cost: %s\n", why);
            exit(1);
        }
        got++;
    }
}

/* One frame per message, for recvmmsg / sendmmsg. */
static void fill_mmsg(struct mmsghdr *mm, struct iovec *iov, struct can_frame *f, int n)
{
    memset(mm, 0, (size_t)n * sizeof mm[0]);
    for (int i = 0; i < n; i++) {
        iov[i].iov_base = &f[i];
        iov[i].iov_len = sizeof f[i];
        mm[i].msg_hdr.msg_iov = &iov[i];
        mm[i].msg_hdr.msg_iovlen = 1;
    }
}

static int rx_batch(int fd)
{
    static struct can_frame f[RX_BATCH];
    static struct iovec iov[RX_BATCH];
    static struct mmsghdr mm[RX_BATCH];
    fill_mmsg(mm, iov, f, RX_BATCH);
    int n = recvmmsg(fd, mm, RX_BATCH, MSG_DONTWAIT, NULL);
    if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return 0;
        die("loop: recvmmsg");
    }
    return n;
}

static void tx_single(int fd, const struct can_frame *tx)
{
    for (int i = 0; i < TX_FRAMES; i++)
        if (write_frame(fd, &tx[i], "loop: write") != 0) die("loop: write");
}

static void tx_batch(int fd, struct can_frame *tx)
{
    struct iovec iov[TX_FRAMES];
    struct mmsghdr mm[TX_FRAMES];
    fill_mmsg(mm, iov, tx, TX_FRAMES);
    int sent = 0;
    while (sent < TX_FRAMES) {
        int n = sendmmsg(fd, mm + sent, (unsigned)(TX_FRAMES - sent), 0);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) die("loop: sendmmsg");
        sent += n;
    }
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Nearest-rank percentile of n sorted values. */
static double pct(const double *v, int n, double q)
{
    if (n <= 0) return 0.0;
    int i = (int)(q * (double)n + 0.999999) - 1;
    if (i < 0) i = 0;
    if (i >= n) i = n - 1;
    return v[i];
}

static void print_stats(const char *name, double *v, int n)
{
    qsort(v, (size_t)n, sizeof v[0], cmp_double);
    printf("\"%s\": {\"p50\": %.3f, \"p90\": %.3f, \"p99\": %.3f}", name, pct(v, n, 0.5), pct(v, n, 0.9),
           pct(v, n, 0.99));
}

/* The kernel's current PM QoS target [us] (a read gives the aggregate of every request), -1 if unreadable. */
static long pm_qos_target_us(void)
{
    int f = open(PM_QOS_PATH, O_RDONLY | O_CLOEXEC);
    if (f < 0) return -1;
    int32_t v = -1;
    ssize_t n = read(f, &v, sizeof v);
    if (close(f) != 0) die("close " PM_QOS_PATH);
    return n == (ssize_t)sizeof v ? (long)v : -1;
}

/* One run: ticks of the loop, the ways alternating; with hold_qos the loop
 * holds the PM QoS request (0 us) meanwhile. Prints its JSON member. */
static void run_peer(const char *name, int waits, int hold_qos, int ticks, int64_t period_ns, int peer_cpu)
{
    int qos_fd = -1;
    if (hold_qos) {
        qos_fd = open(PM_QOS_PATH, O_WRONLY | O_CLOEXEC);
        if (qos_fd < 0) die("open " PM_QOS_PATH " (the PM QoS run needs it)");
        const int32_t zero = 0;
        if (write(qos_fd, &zero, sizeof zero) != (ssize_t)sizeof zero) die("write " PM_QOS_PATH);
    }
    const long qos_target = pm_qos_target_us();
    int sv[2];
    if (socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv) != 0) die("socketpair(AF_UNIX, SOCK_SEQPACKET)");
    for (int i = 0; i < 2; i++) {
        int b = LINK_BUF_BYTES;
        if (setsockopt(sv[i], SOL_SOCKET, SO_SNDBUF, &b, sizeof b) != 0) die("setsockopt(SO_SNDBUF)");
        if (setsockopt(sv[i], SOL_SOCKET, SO_RCVBUF, &b, sizeof b) != 0) die("setsockopt(SO_RCVBUF)");
    }
    fflush(stdout);
    pid_t pid = fork();
    if (pid < 0) die("fork");
    if (pid == 0) {
        if (close(sv[1]) != 0) die("peer: close");
        peer(sv[0], waits, peer_cpu);
        _exit(0);
    }
    if (close(sv[0]) != 0) die("close");
    const int fd = sv[1];
    struct can_frame tx[TX_FRAMES];
    frame(&tx[0], UR5E_CAN_ID_ARM_SP_A, 8);
    frame(&tx[1], UR5E_CAN_ID_ARM_SP_B, 8);
    frame(&tx[2], UR5E_CAN_ID_ARM_SP_C, 8);
    frame(&tx[3], UR5E_CAN_ID_GRIP_SP, 7);
    frame(&tx[4], UR5E_CAN_ID_SYNC, 2);
    memset(g_n, 0, sizeof g_n);
    memset(g_rx_frames, 0, sizeof g_rx_frames);
    int64_t deadline = now_ns();
    for (int k = 0; k < ticks + WARMUP_TICKS; k++) {
        const int way = (k / SWITCH_EVERY) % WAYS;
        deadline += period_ns;
        struct timespec dl = {.tv_sec = (time_t)(deadline / 1000000000LL), .tv_nsec = (long)(deadline % 1000000000LL)};
        int s;
        while ((s = clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &dl, NULL)) == EINTR) {
        }
        if (s != 0) {
            errno = s;
            die("loop: clock_nanosleep");
        }
        const int64_t t0 = now_ns();
        const int got = way == WAY_SINGLE ? rx_single(fd) : rx_batch(fd);
        const int64_t t1 = now_ns();
        if (way == WAY_SINGLE) tx_single(fd, tx);
        else tx_batch(fd, tx);
        const int64_t t2 = now_ns();
        if (k >= WARMUP_TICKS && g_n[way] < MAX_TICKS) {
            g_rx_us[way][g_n[way]] = (double)(t1 - t0) / 1e3;
            g_tx_us[way][g_n[way]] = (double)(t2 - t1) / 1e3;
            g_rx_frames[way] += got;
            g_n[way]++;
        }
    }
    if (close(fd) != 0) die("close");
    int status = 0;
    if (waitpid(pid, &status, 0) != pid) die("waitpid");
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        fprintf(stderr, "link_cost: the peer ended with status 0x%x\n", status);
        exit(1);
    }
    if (qos_fd >= 0 && close(qos_fd) != 0) die("close " PM_QOS_PATH);
    printf("\"%s\": {\"pm_qos_target_us\": %ld, \"loop_holds_pm_qos\": %d, ", name, qos_target, hold_qos);
    for (int w = 0; w < WAYS; w++) {
        printf("%s\"%s\": {\"ticks\": %d, \"frames_received_per_tick\": %.3f, ", w ? ", " : "", WAY_NAMES[w], g_n[w],
               g_n[w] ? (double)g_rx_frames[w] / g_n[w] : 0.0);
        print_stats("receive_us", g_rx_us[w], g_n[w]);
        printf(", ");
        print_stats("send_5_frames_us", g_tx_us[w], g_n[w]);
        printf("}");
    }
    printf("}");
}

int main(int argc, char **argv)
{
    int ticks = 3000, loop_cpu = 1, peer_cpu = 0;
    double rate_hz = 1000.0;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        char *end = NULL;
        if (i + 1 >= argc) {
            fprintf(stderr, "link_cost: %s: missing value (usage: link_cost [--ticks N] [--rate HZ] [--loop-cpu C] "
                            "[--peer-cpu P])\n", a);
            return 2;
        }
        const char *v = argv[++i];
        long n = strtol(v, &end, 10);
        if (strcmp(a, "--rate") == 0) {
            rate_hz = strtod(v, &end);
            if (*end || !(rate_hz >= 1.0 && rate_hz <= 10000.0)) {
                fprintf(stderr, "link_cost: --rate %s: expected 1..10000 Hz\n", v);
                return 2;
            }
        } else if (*end || n < 0) {
            fprintf(stderr, "link_cost: %s %s: expected a non-negative integer\n", a, v);
            return 2;
        } else if (strcmp(a, "--ticks") == 0 && n >= 2 * SWITCH_EVERY && n <= MAX_TICKS) {
            ticks = (int)n;
        } else if (strcmp(a, "--loop-cpu") == 0 && n < CPU_SETSIZE) {
            loop_cpu = (int)n;
        } else if (strcmp(a, "--peer-cpu") == 0 && n < CPU_SETSIZE) {
            peer_cpu = (int)n;
        } else {
            fprintf(stderr, "link_cost: %s %s: unknown option or out of range (--ticks %d..%d)\n", a, v,
                    2 * SWITCH_EVERY, MAX_TICKS);
            return 2;
        }
    }
    if (signal(SIGPIPE, SIG_IGN) == SIG_ERR) die("signal(SIGPIPE)");
    const int fifo = place("loop", loop_cpu, LOOP_FIFO_PRIORITY);
    /* A bare syscall and a clock read, hot, on the loop's CPU. */
    enum { REPS = 200000 };
    int64_t t0 = now_ns();
    for (int i = 0; i < REPS; i++)
        if (syscall(SYS_getppid) < 0) die("getppid");
    const double syscall_us = (double)(now_ns() - t0) / 1e3 / REPS;
    t0 = now_ns();
    int64_t sink = 0;
    for (int i = 0; i < REPS; i++) sink += now_ns() & 1;
    const double clock_us = (double)(now_ns() - t0) / 1e3 / REPS;
    const int64_t period_ns = (int64_t)(1e9 / rate_hz + 0.5);
    printf("{\"rate_hz\": %g, \"ticks_per_peer\": %d, \"loop_cpu\": %d, \"peer_cpu\": %d, \"sched_fifo\": %d, "
           "\"syscall_getppid_us\": %.4f, \"clock_gettime_us\": %.4f, \"sink\": %lld, ",
           rate_hz, ticks, loop_cpu, peer_cpu, fifo, syscall_us, clock_us, (long long)(sink & 1));
    run_peer("peer_waits_in_ppoll", 1, 0, ticks, period_ns, peer_cpu);
    printf(", ");
    run_peer("peer_waits_in_ppoll_pm_qos", 1, 1, ticks, period_ns, peer_cpu);
    printf(", ");
    run_peer("peer_never_waits", 0, 0, ticks, period_ns, peer_cpu);
    printf("}\n");
    if (fflush(stdout) != 0 || ferror(stdout)) die("write stdout");
    return 0;
}
