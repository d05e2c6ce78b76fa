/* can_stream: stream numbered classic CAN frames between two processes over a
 * SocketCAN raw socket, and account for every frame.
 *
 *   can_stream send IFACE COUNT [--id HEXID] [--burst-done-file PATH]
 *                   [--last-wait-file PATH]
 *   can_stream recv IFACE COUNT [--id HEXID] [--rcvbuf BYTES] [--idle-ms MS]
 *                   [--ready-file PATH] [--start-file PATH] [--drained-file PATH]
 *                   [--expect complete|drops]
 *
 * Frame i carries can_id = ID and 8 data bytes: i (uint32 little endian) and
 * ~i. The receiver sizes its buffer with SO_RCVBUFFORCE (vcan has no flow
 * control and drops silently on overrun), enables SO_RXQ_OVFL, and checks per
 * frame: received size == CAN_MTU exactly, id, dlc, payload; sequence numbers
 * strictly increasing; and that the kernel's cumulative drop counter equals
 * the number of sequence numbers skipped so far (an independent count).
 * The kernel attaches the counter only once it is non-zero, so a frame
 * without it means "0 drops so far". It only reports drops that happened
 * before a frame that is received, so an overrun test uses a file handshake
 * (no timing assumptions): the receiver creates --ready-file once bound and
 * reads nothing until --start-file exists; the sender creates
 * --burst-done-file after COUNT-1 frames and sends the final frame only once
 * --last-wait-file exists; the receiver creates --drained-file the first time
 * it finds its queue empty. With start = burst-done and last-wait = drained,
 * every drop happens before the final frame, which reports them all. The
 * receiver stops at the final frame.
 * It prints one line of key=value statistics and exits
 *   0  when the expectation holds: "complete" (default) = all COUNT frames, in
 *      order, no drops; "drops" = at least one drop and the counter agrees
 *      with the gaps on every frame;
 *   1  when it does not; 2 on usage or system-call errors (reported).
 */
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <net/if.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/raw.h>

#include "sig/sig_stop.h"

#ifndef SO_RXQ_OVFL
#define SO_RXQ_OVFL 40
#endif
#ifndef SO_RCVBUFFORCE
#define SO_RCVBUFFORCE 33
#endif

#define MAX_COUNT           10000000u /* frames per run, bound on COUNT */
#define DEFAULT_ID          0x123u    /* standard 11-bit id */
#define DEFAULT_RCVBUF      (16 * 1024 * 1024) /* bytes requested (kernel doubles it) */
#define DEFAULT_IDLE_MS     2000      /* receiver gives up after this long without a frame */
#define SEND_RETRY_LIMIT    10000     /* ENOBUFS retries per frame before giving up */
#define SEND_RETRY_POLL_MS  1         /* wait for POLLOUT between retries */
#define PATH_BOUND          4096      /* bytes in a path incl. NUL */
#define FILE_WAIT_POLL_MS   5         /* period of checks for a handshake file */
#define FILE_WAIT_LIMIT_MS  60000     /* give up waiting for a handshake file */


static void usage(void)
{
    fprintf(stderr,
            "usage: can_stream send IFACE COUNT [--id HEXID] [--burst-done-file PATH]\n"
            "                       [--last-wait-file PATH]\n"
            "       can_stream recv IFACE COUNT [--id HEXID] [--rcvbuf BYTES] [--idle-ms MS]\n"
            "                       [--ready-file PATH] [--start-file PATH] [--drained-file PATH]\n"
            "                       [--expect complete|drops]\n");
}

static int parse_u32(const char *text, int base, uint32_t max, uint32_t *out, const char *what)
{
    char *end = NULL;
    unsigned long long v;

    errno = 0;
    v = strtoull(text, &end, base);
    if (errno != 0 || end == text || *end != '\0' || v > max) {
        fprintf(stderr, "can_stream: %s: '%s' is not a number in 0..%" PRIu32 "\n", what, text, max);
        return -1;
    }
    *out = (uint32_t)v;
    return 0;
}

static double now_s(void)
{
    struct timespec ts;

    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0) {
        perror("can_stream: clock_gettime(CLOCK_MONOTONIC)");
        return -1.0;
    }
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* Opens a CAN_RAW socket bound to iface. Returns the fd or -1 (reported). */
static int open_bound(const char *iface)
{
    struct sockaddr_can addr;
    unsigned int ifindex;
    int fd;

    fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd < 0) {
        perror("can_stream: socket(PF_CAN, SOCK_RAW, CAN_RAW)");
        return -1;
    }
    ifindex = if_nametoindex(iface);
    if (ifindex == 0) {
        fprintf(stderr, "can_stream: interface '%s': %s\n", iface, strerror(errno));
        close(fd);
        return -1;
    }
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = (int)ifindex;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) != 0) {
        fprintf(stderr, "can_stream: bind to %s: %s\n", iface, strerror(errno));
        close(fd);
        return -1;
    }
    return fd;
}

static void fill_frame(struct can_frame *frame, uint32_t id, uint32_t seq)
{
    uint32_t inv = ~seq;
    int b;

    memset(frame, 0, sizeof *frame);
    frame->can_id = id;
    frame->can_dlc = CAN_MAX_DLEN;
    for (b = 0; b < 4; b++) {
        frame->data[b] = (uint8_t)(seq >> (8 * b));
        frame->data[4 + b] = (uint8_t)(inv >> (8 * b));
    }
}

/* Creates path atomically (temp file + rename): a handshake signal. */
static int signal_ready(const char *path)
{
    char tmp[PATH_BOUND];
    int fd;

    if (snprintf(tmp, sizeof tmp, "%s.tmp", path) >= (int)sizeof tmp) {
        fprintf(stderr, "can_stream: handshake path too long: %s\n", path);
        return -1;
    }
    fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) {
        fprintf(stderr, "can_stream: open %s: %s\n", tmp, strerror(errno));
        return -1;
    }
    if (close(fd) != 0 || rename(tmp, path) != 0) {
        fprintf(stderr, "can_stream: create %s: %s\n", path, strerror(errno));
        return -1;
    }
    return 0;
}

/* Waits until path exists. Returns 0, or -1 on timeout/stop (reported). */
static int wait_for_file(const char *path)
{
    struct timespec d = { .tv_sec = 0, .tv_nsec = FILE_WAIT_POLL_MS * 1000000L };
    int waited_ms = 0;

    while (access(path, F_OK) != 0) {
        if (errno != ENOENT) {
            fprintf(stderr, "can_stream: access %s: %s\n", path, strerror(errno));
            return -1;
        }
        if (sig_stop_received || waited_ms >= FILE_WAIT_LIMIT_MS) {
            fprintf(stderr, "can_stream: gave up waiting for %s after %d ms\n", path, waited_ms);
            return -1;
        }
        if (nanosleep(&d, NULL) != 0 && errno != EINTR) {
            perror("can_stream: nanosleep");
            return -1;
        }
        waited_ms += FILE_WAIT_POLL_MS;
    }
    return 0;
}

static int do_send(const char *iface, uint32_t count, uint32_t id, const char *burst_done_file,
                   const char *last_wait_file)
{
    struct can_frame frame;
    uint32_t seq;
    double t0, t1;
    int fd = open_bound(iface);

    if (fd < 0)
        return 2;
    /* The sender never reads: drop its own receive queue entirely. */
    if (setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, NULL, 0) != 0) {
        perror("can_stream: setsockopt(CAN_RAW_FILTER, none)");
        close(fd);
        return 2;
    }
    t0 = now_s();
    for (seq = 0; seq < count && !sig_stop_received; seq++) {
        int retries = 0;

        fill_frame(&frame, id, seq);
        if (count > 1 && seq == count - 1) {
            if (burst_done_file != NULL && signal_ready(burst_done_file) != 0) {
                close(fd);
                return 2;
            }
            if (last_wait_file != NULL && wait_for_file(last_wait_file) != 0) {
                close(fd);
                return 2;
            }
        }
        for (;;) {
            ssize_t n = write(fd, &frame, CAN_MTU);

            if (n == (ssize_t)CAN_MTU)
                break;
            if (n >= 0) {
                fprintf(stderr, "can_stream: short write of frame %" PRIu32 ": %zd of %d bytes\n",
                        seq, n, (int)CAN_MTU);
                close(fd);
                return 2;
            }
            if ((errno == ENOBUFS || errno == EAGAIN || errno == EINTR) && retries < SEND_RETRY_LIMIT
                && !sig_stop_received) {
                struct pollfd p = { .fd = fd, .events = POLLOUT, .revents = 0 };

                retries++;
                if (poll(&p, 1, SEND_RETRY_POLL_MS) < 0 && errno != EINTR) {
                    perror("can_stream: poll(POLLOUT)");
                    close(fd);
                    return 2;
                }
                continue;
            }
            fprintf(stderr, "can_stream: write frame %" PRIu32 " to %s: %s\n", seq, iface, strerror(errno));
            close(fd);
            return 2;
        }
    }
    t1 = now_s();
    printf("sent=%" PRIu32 " send_s=%.6f send_fps=%.0f\n", seq, t1 - t0,
           t1 > t0 ? (double)seq / (t1 - t0) : 0.0);
    if (close(fd) != 0) {
        perror("can_stream: close");
        return 2;
    }
    return seq == count ? 0 : 2;
}

struct recv_stats {
    uint32_t received;        /* frames accepted with a valid payload */
    uint32_t bad_size;        /* recvmsg results != CAN_MTU or truncated */
    uint32_t bad_content;     /* wrong id, dlc or payload */
    uint32_t out_of_order;    /* sequence number not above the previous one */
    uint32_t gaps;            /* sequence numbers skipped so far */
    uint32_t drops;           /* last SO_RXQ_OVFL counter value seen */
    uint32_t counter_mismatch;/* frames where drops != gaps */
    uint32_t no_counter;      /* frames without an SO_RXQ_OVFL cmsg (counter still 0) */
    double first_s, last_s;   /* CLOCK_MONOTONIC of first and last frame, s */
};

struct recv_files {
    const char *ready;     /* created once bound, or NULL */
    const char *start;     /* read nothing until it exists, or NULL */
    const char *drained;   /* created when the queue is first found empty, or NULL */
};

static int do_recv(const char *iface, uint32_t count, uint32_t id, int rcvbuf, uint32_t idle_ms,
                   const struct recv_files *files, int expect_drops)
{
    struct recv_stats st;
    struct can_frame frame;
    char ctrl[CMSG_SPACE(sizeof(uint32_t))];
    int64_t next_seq = 0;
    int one = 1, got_rcvbuf = 0;
    socklen_t optlen = sizeof got_rcvbuf;
    int fd = open_bound(iface);
    int ok, drained_signalled = 0;

    memset(&st, 0, sizeof st);
    if (fd < 0)
        return 2;
    if (setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf, sizeof rcvbuf) != 0) {
        perror("can_stream: setsockopt(SO_RCVBUFFORCE) (needs CAP_NET_ADMIN)");
        close(fd);
        return 2;
    }
    if (getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &got_rcvbuf, &optlen) != 0) {
        perror("can_stream: getsockopt(SO_RCVBUF)");
        close(fd);
        return 2;
    }
    if (setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) != 0) {
        perror("can_stream: setsockopt(SO_RXQ_OVFL)");
        close(fd);
        return 2;
    }
    if (files->ready != NULL && signal_ready(files->ready) != 0) {
        close(fd);
        return 2;
    }
    /* Not reading until told lets a fast sender overrun the buffer. */
    if (files->start != NULL && wait_for_file(files->start) != 0) {
        close(fd);
        return 2;
    }

    while (st.received < count && !sig_stop_received) {
        struct pollfd p = { .fd = fd, .events = POLLIN, .revents = 0 };
        struct iovec iov = { .iov_base = &frame, .iov_len = sizeof frame };
        struct msghdr msg;
        struct cmsghdr *cm;
        ssize_t n;
        int pr, have_counter = 0;
        uint32_t seq, inv;
        int b;

        pr = poll(&p, 1, drained_signalled || files->drained == NULL ? (int)idle_ms : 0);
        if (pr == 0 && !drained_signalled && files->drained != NULL) {
            if (signal_ready(files->drained) != 0) {
                close(fd);
                return 2;
            }
            drained_signalled = 1;
            continue;
        }
        if (pr < 0) {
            if (errno == EINTR)
                continue;
            perror("can_stream: poll(POLLIN)");
            close(fd);
            return 2;
        }
        if (pr == 0)
            break; /* idle: the sender is done (or frames were lost) */

        memset(&msg, 0, sizeof msg);
        msg.msg_iov = &iov;
        msg.msg_iovlen = 1;
        msg.msg_control = ctrl;
        msg.msg_controllen = sizeof ctrl;
        n = recvmsg(fd, &msg, 0);
        if (n < 0) {
            if (errno == EINTR)
                continue;
            perror("can_stream: recvmsg");
            close(fd);
            return 2;
        }
        if (n != (ssize_t)CAN_MTU || (msg.msg_flags & MSG_TRUNC)) {
            st.bad_size++;
            continue;
        }
        for (cm = CMSG_FIRSTHDR(&msg); cm != NULL; cm = CMSG_NXTHDR(&msg, cm)) {
            if (cm->cmsg_level == SOL_SOCKET && cm->cmsg_type == SO_RXQ_OVFL
                && cm->cmsg_len >= CMSG_LEN(sizeof(uint32_t))) {
                memcpy(&st.drops, CMSG_DATA(cm), sizeof st.drops);
                have_counter = 1;
            }
        }
        if (!have_counter) {
            st.no_counter++;
            st.drops = 0; /* the kernel omits the counter while it is 0 */
        }

        seq = 0;
        inv = 0;
        for (b = 0; b < 4; b++) {
            seq |= (uint32_t)frame.data[b] << (8 * b);
            inv |= (uint32_t)frame.data[4 + b] << (8 * b);
        }
        if (frame.can_id != id || frame.can_dlc != CAN_MAX_DLEN || inv != ~seq || seq >= count) {
            st.bad_content++;
            continue;
        }
        if ((int64_t)seq < next_seq) {
            st.out_of_order++;
            continue;
        }
        st.gaps += (uint32_t)((int64_t)seq - next_seq);
        next_seq = (int64_t)seq + 1;
        if (have_counter && st.drops != st.gaps)
            st.counter_mismatch++;
        st.last_s = now_s();
        if (st.received == 0)
            st.first_s = st.last_s;
        st.received++;
        if (seq == count - 1)
            break; /* the final frame: nothing more can come */
    }

    printf("received=%" PRIu32 " expected=%" PRIu32 " drops=%" PRIu32 " gaps=%" PRIu32
           " tail_missing=%" PRId64 " bad_size=%" PRIu32 " bad_content=%" PRIu32
           " out_of_order=%" PRIu32 " counter_mismatch=%" PRIu32 " no_counter=%" PRIu32
           " rcvbuf=%d recv_s=%.6f recv_fps=%.0f\n",
           st.received, count, st.drops, st.gaps, (int64_t)count - next_seq, st.bad_size,
           st.bad_content, st.out_of_order, st.counter_mismatch, st.no_counter, got_rcvbuf,
           st.last_s - st.first_s,
           st.received > 1 && st.last_s > st.first_s
               ? (double)(st.received - 1) / (st.last_s - st.first_s) : 0.0);
    if (close(fd) != 0) {
        perror("can_stream: close");
        return 2;
    }
    ok = st.bad_size == 0 && st.bad_content == 0 && st.out_of_order == 0 && st.counter_mismatch == 0;
    if (expect_drops) /* every frame is either received or counted as dropped */
        ok = ok && st.drops > 0 && next_seq == (int64_t)count && (uint64_t)st.received + st.drops == count;
    else
        ok = ok && st.received == count && st.drops == 0 && st.gaps == 0;
    return ok ? 0 : 1;
}

int main(int argc, char **argv)
{
    uint32_t count = 0, id = DEFAULT_ID, idle_ms = DEFAULT_IDLE_MS, rcvbuf_u = DEFAULT_RCVBUF;
    struct recv_files files = { NULL, NULL, NULL };
    const char *burst_done_file = NULL, *last_wait_file = NULL;
    int expect_drops = 0, send_mode, i;

    if (argc < 4) {
        usage();
        return 2;
    }
    if (strcmp(argv[1], "send") == 0)
        send_mode = 1;
    else if (strcmp(argv[1], "recv") == 0)
        send_mode = 0;
    else {
        usage();
        return 2;
    }
    if (strlen(argv[2]) >= IFNAMSIZ) {
        fprintf(stderr, "can_stream: interface name '%s' longer than %d\n", argv[2], IFNAMSIZ - 1);
        return 2;
    }
    if (parse_u32(argv[3], 10, MAX_COUNT, &count, "COUNT") != 0)
        return 2;
    for (i = 4; i < argc; i++) {
        const char *opt = argv[i];
        const char *val = i + 1 < argc ? argv[i + 1] : NULL;

        if (val == NULL) {
            fprintf(stderr, "can_stream: %s needs a value\n", opt);
            return 2;
        }
        if (strcmp(opt, "--id") == 0) {
            if (parse_u32(val, 16, CAN_SFF_MASK, &id, "--id") != 0)
                return 2;
        } else if (send_mode && strcmp(opt, "--burst-done-file") == 0) {
            burst_done_file = val;
        } else if (send_mode && strcmp(opt, "--last-wait-file") == 0) {
            last_wait_file = val;
        } else if (!send_mode && strcmp(opt, "--rcvbuf") == 0) {
            if (parse_u32(val, 10, 1u << 30, &rcvbuf_u, "--rcvbuf") != 0)
                return 2;
        } else if (!send_mode && strcmp(opt, "--start-file") == 0) {
            files.start = val;
        } else if (!send_mode && strcmp(opt, "--drained-file") == 0) {
            files.drained = val;
        } else if (!send_mode && strcmp(opt, "--idle-ms") == 0) {
            if (parse_u32(val, 10, 600000u, &idle_ms, "--idle-ms") != 0)
                return 2;
        } else if (!send_mode && strcmp(opt, "--ready-file") == 0) {
            files.ready = val;
        } else if (!send_mode && strcmp(opt, "--expect") == 0) {
            if (strcmp(val, "complete") == 0)
                expect_drops = 0;
            else if (strcmp(val, "drops") == 0)
                expect_drops = 1;
            else {
                fprintf(stderr, "can_stream: --expect %s: expected 'complete' or 'drops'\n", val);
                return 2;
            }
        } else {
            fprintf(stderr, "can_stream: unknown option '%s' for %s\n", opt, argv[1]);
            usage();
            return 2;
        }
        i++;
    }

    if (sig_stop_install(0) != 0) {
        perror("can_stream: sigaction");
        return 2;
    }
    if (send_mode)
        return do_send(argv[2], count, id, burst_done_file, last_wait_file);
    return do_recv(argv[2], count, id, (int)rcvbuf_u, idle_ms, &files, expect_drops);
}
