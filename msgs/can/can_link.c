/* The CAN link of every program (see can_link.h). */
#include "can/can_link.h"

#include <errno.h>
#include <limits.h>
#include <net/if.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <linux/can/raw.h>

#ifndef SO_RXQ_OVFL
#define SO_RXQ_OVFL 40   /* <asm-generic/socket.h>; older libc headers lack it */
#endif

static void say(char *why, size_t why_len, const char *fmt, ...) __attribute__((format(printf, 3, 4)));

static void say(char *why, size_t why_len, const char *fmt, ...)
{
    if (why == NULL || why_len == 0) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(why, why_len, fmt, ap);   /* truncation keeps the start, which names SPEC and the call */
    va_end(ap);
}

static const char *type_name(int type)
{
    switch (type) {
    case SOCK_STREAM: return "SOCK_STREAM";
    case SOCK_DGRAM: return "SOCK_DGRAM";
    case SOCK_SEQPACKET: return "SOCK_SEQPACKET";
    case SOCK_RAW: return "SOCK_RAW";
    default: return "unknown";
    }
}

/* "fd:N": parse N strictly (digits only), then check that it is an open,
 * connected socket that keeps datagram boundaries. */
static int adopt_fd(const char *spec, can_link_t *out, char *why, size_t why_len)
{
    const char *num = spec + strlen(CAN_LINK_FD_PREFIX);
    char *end = NULL;
    errno = 0;
    long fd = (num[0] >= '0' && num[0] <= '9') ? strtol(num, &end, 10) : -1;
    if (fd < 0 || errno != 0 || end == NULL || *end != '\0' || fd > INT_MAX) {
        say(why, why_len, "%s: expected fd:N with N a file descriptor number", spec);
        return -1;
    }
    int type = 0;
    socklen_t len = sizeof type;
    if (getsockopt((int)fd, SOL_SOCKET, SO_TYPE, &type, &len) < 0) {
        say(why, why_len, "%s: not an open socket: getsockopt(SO_TYPE): %s", spec, strerror(errno));
        return -1;
    }
    if (type != SOCK_SEQPACKET && type != SOCK_DGRAM) {
        say(why, why_len, "%s: socket type %s (%d) keeps no frame boundaries (need SOCK_SEQPACKET)", spec,
            type_name(type), type);
        return -1;
    }
    struct sockaddr_storage peer;
    socklen_t peer_len = sizeof peer;
    if (getpeername((int)fd, (struct sockaddr *)&peer, &peer_len) < 0) {
        say(why, why_len, "%s: getpeername: %s (need a connected socket, e.g. one end of a socketpair)", spec,
            strerror(errno));
        return -1;
    }
    int rcvbuf = 0;
    len = sizeof rcvbuf;
    if (getsockopt((int)fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, &len) < 0) {
        say(why, why_len, "%s: getsockopt(SO_RCVBUF): %s", spec, strerror(errno));
        return -1;
    }
    out->fd = (int)fd;
    out->kind = CAN_LINK_KIND_FD;
    out->rcvbuf_bytes = rcvbuf;
    return 0;
}

/* Close a half set-up socket after a failure: its close cannot report
 * anything the caller could act on, the first error is the one to tell. */
static int fail_close(int fd)
{
    int saved = errno;
    (void)close(fd);
    errno = saved;
    return -1;
}

static int open_raw(const char *spec, const can_link_opts_t *opts, can_link_t *out, char *why, size_t why_len)
{
    size_t name_len = strlen(spec);
    if (name_len == 0 || name_len >= IFNAMSIZ) {
        say(why, why_len, "'%s': expected a CAN interface name of 1 to %d characters, or fd:N", spec, IFNAMSIZ - 1);
        return -1;
    }
    int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd < 0) {
        say(why, why_len, "%s: socket(PF_CAN, SOCK_RAW, CAN_RAW): %s%s", spec, strerror(errno),
            errno == EAFNOSUPPORT ? " (this kernel has no CAN: run inside the vcan VM, tools/vm)" : "");
        return -1;
    }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    memcpy(ifr.ifr_name, spec, name_len);
    if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
        say(why, why_len, "%s: ioctl(SIOCGIFINDEX): %s", spec, strerror(errno));
        return fail_close(fd);
    }
    int rcvbuf_asked = opts != NULL ? opts->rcvbuf_bytes : 0;
    if (rcvbuf_asked > 0) {
        if (setsockopt(fd, SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf_asked, sizeof rcvbuf_asked) == 0) {
            out->rcvbuf_forced = 1;
        } else {
            /* Without CAP_NET_ADMIN: the normal option, capped by rmem_max. */
            out->rcvbuf_force_errno = errno;
            if (setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf_asked, sizeof rcvbuf_asked) < 0) {
                say(why, why_len, "%s: setsockopt(SO_RCVBUF, %d): %s", spec, rcvbuf_asked, strerror(errno));
                return fail_close(fd);
            }
        }
    }
    int rcvbuf = 0;
    socklen_t len = sizeof rcvbuf;
    if (getsockopt(fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, &len) < 0) {
        say(why, why_len, "%s: getsockopt(SO_RCVBUF): %s", spec, strerror(errno));
        return fail_close(fd);
    }
    if (opts != NULL && opts->rxq_ovfl) {
        int one = 1;
        if (setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) < 0) {
            say(why, why_len, "%s: setsockopt(SO_RXQ_OVFL): %s", spec, strerror(errno));
            return fail_close(fd);
        }
    }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
        say(why, why_len, "%s: bind: %s", spec, strerror(errno));
        return fail_close(fd);
    }
    out->fd = fd;
    out->kind = CAN_LINK_KIND_RAW;
    out->rcvbuf_bytes = rcvbuf;
    return 0;
}

int can_link_open(const char *spec, const can_link_opts_t *opts, can_link_t *out, char *why, size_t why_len)
{
    memset(out, 0, sizeof *out);
    out->fd = -1;
    if (why != NULL && why_len > 0) why[0] = '\0';
    if (spec == NULL) {
        say(why, why_len, "(none): expected a CAN interface name or fd:N");
        return -1;
    }
    int rc = strncmp(spec, CAN_LINK_FD_PREFIX, strlen(CAN_LINK_FD_PREFIX)) == 0
                 ? adopt_fd(spec, out, why, why_len)
                 : open_raw(spec, opts, out, why, why_len);
    if (rc != 0) {
        memset(out, 0, sizeof *out);
        out->fd = -1;
    }
    return rc;
}

can_link_rx_t can_link_recv(int fd, const char *spec, struct can_frame *frame, uint32_t *rxq_drops, char *why,
                            size_t why_len)
{
    struct iovec iov = {.iov_base = frame, .iov_len = sizeof *frame};
    char ctrl[CMSG_SPACE(sizeof(uint32_t))];
    struct msghdr msg;
    memset(&msg, 0, sizeof msg);
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = ctrl;
    msg.msg_controllen = sizeof ctrl;
    ssize_t n = recvmsg(fd, &msg, MSG_DONTWAIT);
    if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return CAN_LINK_RX_NONE;
        /* fd link: a peer that closed with frames unread makes the kernel
         * report ECONNRESET once, before the frames still queued here (its
         * last heartbeat among them); end of file follows. A CAN socket does
         * not report it. */
        if (errno == ECONNRESET) return CAN_LINK_RX_RESET;
        say(why, why_len, "%s: recvmsg: %s", spec, strerror(errno));
        return CAN_LINK_RX_ERROR;
    }
    if (n == 0) {   /* a CAN socket never reads 0 bytes; an fd link does when the peer closed it */
        say(why, why_len, "%s: recvmsg: the other end closed the link", spec);
        return CAN_LINK_RX_CLOSED;
    }
    for (struct cmsghdr *c = CMSG_FIRSTHDR(&msg); c != NULL; c = CMSG_NXTHDR(&msg, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(uint32_t)) &&
            rxq_drops != NULL)
            memcpy(rxq_drops, CMSG_DATA(c), sizeof *rxq_drops);   /* the kernel's running count for this socket */
    }
    /* Exactly one classic frame: a CAN FD frame (CANFD_MTU) or a longer
     * datagram cut to the buffer (MSG_TRUNC) is not this protocol. */
    if (n != (ssize_t)CAN_MTU || (msg.msg_flags & MSG_TRUNC)) return CAN_LINK_RX_BAD_SIZE;
    return CAN_LINK_RX_FRAME;
}
