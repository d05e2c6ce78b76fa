/* msgs/can/can_link: the --can SPEC opener and the one-frame reader shared by
 * the executive, the sim and tools/canfault.
 *  - fd:N over a real socketpair: adopted as it is, frames read with the exact
 *    CAN_MTU check (CAN FD, short and over-long datagrams skipped), the
 *    kernel's one ECONNRESET before the queued frames, then end of file;
 *  - bad specs give -1, fd -1, the caller's fd left open, and a reason that
 *    starts with the spec and names the call and the errno text the kernel
 *    gives for the same call made here directly;
 *  - an interface name: on a kernel without CAN (this host) socket() fails
 *    with EAFNOSUPPORT and the reason names the interface; where CAN exists a
 *    missing interface fails in SIOCGIFINDEX. Which of the two applies is
 *    probed here with socket() itself;
 *  - with CAN_LINK_TEST_IFACE set (a real vcan, e.g. in tools/vm/run.sh): an
 *    overrun counted by SO_RXQ_OVFL through can_link_recv. */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include <linux/can.h>
#include <linux/can/raw.h>

#include "can/can_link.h"
#include "tap.h"

static int starts_with(const char *s, const char *prefix) { return strncmp(s, prefix, strlen(prefix)) == 0; }

static int fd_is_open(int fd) { return fcntl(fd, F_GETFD) != -1; }

/* The errno text of getsockopt(SO_TYPE) on fd, made here independently. */
static const char *so_type_error(int fd)
{
    int type = 0;
    socklen_t len = sizeof type;
    if (getsockopt(fd, SOL_SOCKET, SO_TYPE, &type, &len) == 0) return "(no error)";
    return strerror(errno);
}

static void send_frame(int fd, canid_t id)
{
    struct can_frame f;
    memset(&f, 0, sizeof f);
    f.can_id = id;
    f.can_dlc = 2;
    f.data[0] = (uint8_t)id;
    CHECK(write(fd, &f, CAN_MTU) == (ssize_t)CAN_MTU, "peer write of frame 0x%x: %s", (unsigned)id, strerror(errno));
}

static void send_bytes(int fd, size_t n)
{
    unsigned char buf[CANFD_MTU + 32];
    memset(buf, 0xA5, sizeof buf);
    CHECK(n <= sizeof buf && write(fd, buf, n) == (ssize_t)n, "peer write of %zu bytes: %s", n, strerror(errno));
}

static void test_fd_link(void)
{
    tap_begin("can_link: fd:N socketpair adopted; exact CAN_MTU frames; other sizes skipped; reset once, then closed");
    int sv[2];
    CHECK(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv) == 0, "socketpair: %s", strerror(errno));
    int rcvbuf_before = 0;
    socklen_t len = sizeof rcvbuf_before;
    CHECK(getsockopt(sv[0], SOL_SOCKET, SO_RCVBUF, &rcvbuf_before, &len) == 0, "getsockopt");
    char spec[32], why[CAN_LINK_WHY_BYTES];
    snprintf(spec, sizeof spec, "fd:%d", sv[0]);
    can_link_t link;
    /* A buffer request is for CAN_RAW only: the fd link's creator sized it. */
    const can_link_opts_t opts = {.rcvbuf_bytes = 4 * rcvbuf_before + 4096, .rxq_ovfl = 1};
    CHECK(can_link_open(spec, &opts, &link, why, sizeof why) == 0, "open %s: %s", spec, why);
    CHECK(link.fd == sv[0] && link.kind == CAN_LINK_KIND_FD, "fd %d kind %d", link.fd, (int)link.kind);
    CHECK(link.rcvbuf_bytes == rcvbuf_before, "rcvbuf %d, the socket's own %d", link.rcvbuf_bytes, rcvbuf_before);

    struct can_frame f;
    uint32_t drops = 777;   /* a socketpair carries no SO_RXQ_OVFL: must stay as it was */
    CHECK(can_link_recv(sv[0], spec, &f, &drops, why, sizeof why) == CAN_LINK_RX_NONE, "empty link: not NONE");

    /* frame, CAN FD frame, frame, short datagram, over-long datagram, frame */
    send_frame(sv[1], 0x181);
    send_bytes(sv[1], CANFD_MTU);
    send_frame(sv[1], 0x182);
    send_bytes(sv[1], CAN_MTU - 1);
    send_bytes(sv[1], CANFD_MTU + 32);
    send_frame(sv[1], 0x183);
    const int expect[] = {CAN_LINK_RX_FRAME, CAN_LINK_RX_BAD_SIZE, CAN_LINK_RX_FRAME,
                          CAN_LINK_RX_BAD_SIZE, CAN_LINK_RX_BAD_SIZE, CAN_LINK_RX_FRAME, CAN_LINK_RX_NONE};
    canid_t next_id = 0x181;
    for (size_t k = 0; k < sizeof expect / sizeof expect[0]; k++) {
        memset(&f, 0, sizeof f);
        int r = can_link_recv(sv[0], spec, &f, &drops, why, sizeof why);
        CHECK(r == expect[k], "read %zu: %d, expected %d", k, r, expect[k]);
        if (r == CAN_LINK_RX_FRAME) {
            CHECK(f.can_id == next_id && f.can_dlc == 2 && f.data[0] == (uint8_t)next_id,
                  "read %zu: frame 0x%x dlc %u, expected 0x%x", k, (unsigned)f.can_id, f.can_dlc, (unsigned)next_id);
            next_id++;
        }
    }
    CHECK(drops == 777, "drop counter changed to %u without a SO_RXQ_OVFL message", (unsigned)drops);

    /* Peer leaves with one frame of ours unread and two of its own queued. */
    send_frame(sv[0], 0x80);
    send_frame(sv[1], 0x701);
    send_frame(sv[1], 0x702);
    CHECK(close(sv[1]) == 0, "peer close");
    int r = can_link_recv(sv[0], spec, &f, &drops, why, sizeof why);
    CHECK(r == CAN_LINK_RX_RESET, "first read after the peer left: %d, expected RESET", r);
    for (canid_t id = 0x701; id <= 0x702; id++) {
        r = can_link_recv(sv[0], spec, &f, &drops, why, sizeof why);
        CHECK(r == CAN_LINK_RX_FRAME && f.can_id == id, "queued frame 0x%x: r %d id 0x%x", (unsigned)id, r,
              (unsigned)f.can_id);
    }
    why[0] = '\0';
    r = can_link_recv(sv[0], spec, &f, &drops, why, sizeof why);
    char want[96];
    snprintf(want, sizeof want, "%s: recvmsg: ", spec);
    CHECK(r == CAN_LINK_RX_CLOSED && starts_with(why, want) && strstr(why, "closed") != NULL,
          "after the queue: r %d '%s'", r, why);
    CHECK(close(sv[0]) == 0, "close");

    /* A read error names the spec and recvmsg. */
    r = can_link_recv(sv[0], spec, &f, &drops, why, sizeof why);
    char want_err[160];
    snprintf(want_err, sizeof want_err, "%s: recvmsg: %s", spec, strerror(EBADF));
    CHECK(r == CAN_LINK_RX_ERROR && strcmp(why, want_err) == 0, "closed fd: r %d '%s'", r, why);

    /* SOCK_DGRAM keeps boundaries too (tests/executive/test_noheap's link). */
    CHECK(socketpair(AF_UNIX, SOCK_DGRAM, 0, sv) == 0, "socketpair dgram");
    snprintf(spec, sizeof spec, "fd:%d", sv[0]);
    CHECK(can_link_open(spec, NULL, &link, why, sizeof why) == 0 && link.fd == sv[0], "dgram: %s", why);
    send_frame(sv[1], 0x191);
    CHECK(can_link_recv(sv[0], spec, &f, NULL, NULL, 0) == CAN_LINK_RX_FRAME && f.can_id == 0x191, "dgram frame");
    close(sv[0]);
    close(sv[1]);
    tap_end();
}

/* One rejected spec: -1, fd -1, and why == expected (exactly). */
static void expect_refused(const char *spec, const char *expected)
{
    can_link_t link;
    char why[CAN_LINK_WHY_BYTES];
    memset(&link, 0x5A, sizeof link);
    int rc = can_link_open(spec, NULL, &link, why, sizeof why);
    CHECK(rc == -1 && link.fd == -1, "'%s': rc %d fd %d", spec, rc, link.fd);
    CHECK(strcmp(why, expected) == 0, "'%s':\n   got      '%s'\n   expected '%s'", spec, why, expected);
}

static void test_bad_specs(void)
{
    tap_begin("can_link: bad fd:N specs refused with the spec, the call and the reason; caller's fd left open");
    const char *not_number = "expected fd:N with N a file descriptor number";
    const char *bad_nums[] = {"fd:", "fd:x", "fd:+3", "fd:-1", "fd: 3", "fd:3x", "fd:99999999999999999999"};
    char expected[CAN_LINK_WHY_BYTES];
    for (size_t i = 0; i < sizeof bad_nums / sizeof bad_nums[0]; i++) {
        snprintf(expected, sizeof expected, "%s: %s", bad_nums[i], not_number);
        expect_refused(bad_nums[i], expected);
    }

    /* fd:99999: not open (checked here first). */
    CHECK(!fd_is_open(99999), "fd 99999 is open in this process");
    snprintf(expected, sizeof expected, "fd:99999: not an open socket: getsockopt(SO_TYPE): %s", so_type_error(99999));
    expect_refused("fd:99999", expected);
    CHECK(strstr(expected, strerror(EBADF)) != NULL, "the kernel's reason for fd 99999 is not EBADF: %s", expected);

    /* A pipe: open, but no socket. */
    int p[2];
    CHECK(pipe(p) == 0, "pipe");
    char spec[32];
    snprintf(spec, sizeof spec, "fd:%d", p[0]);
    snprintf(expected, sizeof expected, "%s: not an open socket: getsockopt(SO_TYPE): %s", spec, so_type_error(p[0]));
    expect_refused(spec, expected);
    CHECK(strstr(expected, strerror(ENOTSOCK)) != NULL, "pipe: %s", expected);
    CHECK(fd_is_open(p[0]), "the pipe was closed by a refused open");
    close(p[0]);
    close(p[1]);

    /* A stream socket: no frame boundaries. */
    int sv[2];
    CHECK(socketpair(AF_UNIX, SOCK_STREAM, 0, sv) == 0, "socketpair stream");
    snprintf(spec, sizeof spec, "fd:%d", sv[0]);
    snprintf(expected, sizeof expected, "%s: socket type SOCK_STREAM (%d) keeps no frame boundaries (need SOCK_SEQPACKET)",
             spec, SOCK_STREAM);
    expect_refused(spec, expected);
    CHECK(fd_is_open(sv[0]), "the stream socket was closed by a refused open");
    close(sv[0]);
    close(sv[1]);

    /* A SOCK_SEQPACKET socket that is connected to nothing. */
    int lone = socket(AF_UNIX, SOCK_SEQPACKET, 0);
    CHECK(lone >= 0, "socket: %s", strerror(errno));
    snprintf(spec, sizeof spec, "fd:%d", lone);
    snprintf(expected, sizeof expected,
             "%s: getpeername: %s (need a connected socket, e.g. one end of a socketpair)", spec, strerror(ENOTCONN));
    expect_refused(spec, expected);
    close(lone);

    /* Interface names that cannot be one: refused before any syscall. */
    expect_refused("", "'': expected a CAN interface name of 1 to 15 characters, or fd:N");
    expect_refused("vcan0123456789ab", "'vcan0123456789ab': expected a CAN interface name of 1 to 15 characters, or fd:N");
    expect_refused(NULL, "(none): expected a CAN interface name or fd:N");

    /* why may be NULL. */
    can_link_t link;
    CHECK(can_link_open("fd:x", NULL, &link, NULL, 0) == -1 && link.fd == -1, "NULL why");
    tap_end();
}

static void test_can_raw(void)
{
    tap_begin("can_link: an interface name: CAN_RAW refused on a kernel without CAN, or a missing interface named");
    /* What this kernel says to the same socket() call. */
    int probe = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    int probe_errno = errno;
    if (probe >= 0) close(probe);
    const char *iface = "nocan_j0";   /* an interface no set-up creates */
    char expected[CAN_LINK_WHY_BYTES];
    if (probe < 0) {
        snprintf(expected, sizeof expected, "%s: socket(PF_CAN, SOCK_RAW, CAN_RAW): %s%s", iface,
                 strerror(probe_errno),
                 probe_errno == EAFNOSUPPORT ? " (this kernel has no CAN: run inside the vcan VM, tools/vm)" : "");
        printf("# this kernel: socket(PF_CAN): %s\n", strerror(probe_errno));
    } else {
        snprintf(expected, sizeof expected, "%s: ioctl(SIOCGIFINDEX): %s", iface, strerror(ENODEV));
        printf("# this kernel has CAN: expecting SIOCGIFINDEX to fail\n");
    }
    const can_link_opts_t opts = {.rcvbuf_bytes = 1 << 20, .rxq_ovfl = 1};
    can_link_t link;
    char why[CAN_LINK_WHY_BYTES];
    int rc = can_link_open(iface, &opts, &link, why, sizeof why);
    CHECK(rc == -1 && link.fd == -1, "rc %d fd %d", rc, link.fd);
    CHECK(strcmp(why, expected) == 0, "\n   got      '%s'\n   expected '%s'", why, expected);
    tap_end();
}

/* On a real interface (CAN_LINK_TEST_IFACE=vcan0, as root, e.g. inside
 * tools/vm/run.sh): a small receive buffer overrun by a second socket's
 * burst. Every frame is either read, whole and in order, or counted by the
 * kernel in SO_RXQ_OVFL: read + dropped == sent, and the gaps in the
 * sequence numbers read equal the drop count. */
#define RAW_BURST_FRAMES 2000   /* more than a 4 KiB buffer holds */
static void test_can_raw_overrun(const char *iface)
{
    tap_begin("can_link: CAN_RAW on a real interface: an overrun is counted by SO_RXQ_OVFL, read + dropped = sent");
    const can_link_opts_t small = {.rcvbuf_bytes = 4096, .rxq_ovfl = 1};
    can_link_t rx, tx;
    char why[CAN_LINK_WHY_BYTES];
    CHECK(can_link_open(iface, &small, &rx, why, sizeof why) == 0, "open rx: %s", why);
    CHECK(rx.kind == CAN_LINK_KIND_RAW && rx.rcvbuf_forced, "kind %d forced %d (errno %d)", (int)rx.kind,
          rx.rcvbuf_forced, rx.rcvbuf_force_errno);
    CHECK(can_link_open(iface, NULL, &tx, why, sizeof why) == 0, "open tx: %s", why);
    int sent = 0, tx_waits = 0;
    while (sent < RAW_BURST_FRAMES && rx.fd >= 0 && tx.fd >= 0 && tx_waits < 100000) {
        struct can_frame f;
        memset(&f, 0, sizeof f);
        f.can_id = 0x123;
        f.can_dlc = 4;
        memcpy(f.data, &sent, sizeof sent);
        ssize_t n = write(tx.fd, &f, CAN_MTU);
        if (n == (ssize_t)CAN_MTU) {
            sent++;
        } else if (n < 0 && errno == ENOBUFS) {   /* the sender's queue is full: wait, send the same again */
            tx_waits++;
            usleep(100);
        } else {
            CHECK(0, "write: %s", n < 0 ? strerror(errno) : "short write");
            break;
        }
    }
    /* The kernel stamps each frame with the drop count at the time it was
     * queued: the frames that fitted carry 0, so one more frame after the
     * drain brings the total. */
    int got = 0, gaps = 0, last = -1, bad = 0, marker = 0;
    uint32_t drops = 0;
    for (int k = 0; k < 4 * RAW_BURST_FRAMES && rx.fd >= 0; k++) {
        struct can_frame f;
        int r = can_link_recv(rx.fd, iface, &f, &drops, why, sizeof why);
        if (r == CAN_LINK_RX_NONE) {
            if (marker++ > 0) break;
            struct can_frame m;
            memset(&m, 0, sizeof m);
            m.can_id = 0x124;
            CHECK(write(tx.fd, &m, CAN_MTU) == (ssize_t)CAN_MTU, "marker write: %s", strerror(errno));
            continue;
        }
        if (r != CAN_LINK_RX_FRAME) {
            bad++;
            continue;
        }
        if (f.can_id == 0x124) continue;
        int seq;
        memcpy(&seq, f.data, sizeof seq);
        if (seq <= last) bad++;
        gaps += seq - last - 1;
        last = seq;
        got++;
    }
    gaps += (sent - 1) - last;   /* a dropped tail */
    printf("# %s: rcvbuf %d bytes, sent %d, read %d, SO_RXQ_OVFL %u, sequence gaps %d\n", iface, rx.rcvbuf_bytes, sent,
           got, (unsigned)drops, gaps);
    CHECK(sent == RAW_BURST_FRAMES && bad == 0, "sent %d, %d bad reads", sent, bad);
    CHECK(gaps > 0, "no overrun: the test did not test the counter (read %d)", got);
    CHECK(got + (int)drops == sent && gaps == (int)drops, "read %d + dropped %u != sent %d, or gaps %d", got,
          (unsigned)drops, sent, gaps);
    if (rx.fd >= 0) close(rx.fd);
    if (tx.fd >= 0) close(tx.fd);
    tap_end();
}

int main(void)
{
    test_fd_link();
    test_bad_specs();
    test_can_raw();
    const char *iface = getenv("CAN_LINK_TEST_IFACE");
    if (iface != NULL && iface[0] != '\0') test_can_raw_overrun(iface);
    else printf("# CAN_LINK_TEST_IFACE not set: the overrun case on a real interface is not run\n");
    return tap_done();
}
