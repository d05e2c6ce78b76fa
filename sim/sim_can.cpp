#include "sim_can.hpp"

#include <errno.h>
#include <net/if.h>
#include <poll.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <linux/can/raw.h>

#include <climits>
#include <cstdio>
#include <cstdlib>

#ifndef SO_RXQ_OVFL
#define SO_RXQ_OVFL 40
#endif

namespace sim {

static std::string syserr(const std::string &what) { return what + ": " + strerror(errno); }

CanSocket::~CanSocket() { close(); }

void CanSocket::close()
{
    if (fd_ >= 0) {
        if (::close(fd_) != 0) perror("sim: close CAN socket");
        fd_ = -1;
    }
}

std::string CanSocket::open(const std::string &ifname, int rcvbuf_bytes)
{
    ifname_ = ifname;
    // "fd:N": an inherited, connected SOCK_SEQPACKET socket carrying whole
    // CAN_MTU frames (one end of a socketpair; tools/dev/replay_local.py). A
    // development link between two programs, not a bus.
    if (ifname.compare(0, 3, "fd:") == 0) {
        const std::string num = ifname.substr(3);
        char *end = nullptr;
        errno = 0;
        const long fd = std::strtol(num.c_str(), &end, 10);
        if (errno != 0 || num.empty() || *end != '\0' || fd < 0 || fd > INT_MAX)
            return "--can " + ifname + ": expected fd:N with N a file descriptor number";
        int type = 0;
        socklen_t len = sizeof type;
        if (getsockopt((int)fd, SOL_SOCKET, SO_TYPE, &type, &len) < 0) return syserr("--can " + ifname + ": getsockopt(SO_TYPE)");
        if (type != SOCK_SEQPACKET && type != SOCK_DGRAM)
            return "--can " + ifname + ": socket type " + std::to_string(type) + " keeps no frame boundaries (need SOCK_SEQPACKET)";
        len = sizeof rcvbuf_;
        if (getsockopt((int)fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf_, &len) < 0) return syserr("getsockopt(SO_RCVBUF)");
        fd_ = (int)fd;
        return "";
    }
    if (ifname.empty() || ifname.size() >= IFNAMSIZ) return "--can " + ifname + ": interface name empty or too long";
    fd_ = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd_ < 0) return syserr("socket(PF_CAN, SOCK_RAW, CAN_RAW)");
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    memcpy(ifr.ifr_name, ifname.c_str(), ifname.size());
    if (ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) {
        const std::string e = syserr("ioctl(SIOCGIFINDEX, " + ifname + ")");
        close();
        return e;
    }
    // Receive buffer: vcan has no flow control, a full buffer drops silently.
    if (setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf_bytes, sizeof rcvbuf_bytes) < 0) {
        const int e = errno;
        if (setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf_bytes, sizeof rcvbuf_bytes) < 0) {
            const std::string m = syserr("setsockopt(SO_RCVBUF)");
            close();
            return m;
        }
        fprintf(stderr, "sim: warning: SO_RCVBUFFORCE: %s; used SO_RCVBUF (capped by net.core.rmem_max)\n",
                strerror(e));
    }
    socklen_t len = sizeof rcvbuf_;
    if (getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf_, &len) < 0) {
        const std::string m = syserr("getsockopt(SO_RCVBUF)");
        close();
        return m;
    }
    const int one = 1;
    if (setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one) < 0) {
        const std::string m = syserr("setsockopt(SO_RXQ_OVFL)");
        close();
        return m;
    }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (bind(fd_, (struct sockaddr *)&addr, sizeof addr) < 0) {
        const std::string m = syserr("bind(" + ifname + ")");
        close();
        return m;
    }
    return "";
}

int CanSocket::recv(struct can_frame *f, std::string *err)
{
    for (;;) {
        struct iovec iov;
        iov.iov_base = f;
        iov.iov_len = sizeof *f;
        char ctrl[CMSG_SPACE(sizeof(uint32_t))];
        struct msghdr msg;
        memset(&msg, 0, sizeof msg);
        msg.msg_iov = &iov;
        msg.msg_iovlen = 1;
        msg.msg_control = ctrl;
        msg.msg_controllen = sizeof ctrl;
        const ssize_t n = recvmsg(fd_, &msg, MSG_DONTWAIT);
        if (n < 0) {
            if (errno == EAGAIN || errno == EWOULDBLOCK) return 0;
            if (errno == EINTR) return 0;
            // fd: link: a peer that closed with frames unread makes the kernel
            // report ECONNRESET once, before the frames still queued here (its
            // last heartbeat among them): read on, end of file follows.
            if (errno == ECONNRESET) continue;
            if (err) *err = syserr("recvmsg(" + ifname_ + ")");
            return -1;
        }
        if (n == 0) {   // a CAN socket never reads 0 bytes; an fd: link does when the peer closed it
            if (err) *err = "recvmsg(" + ifname_ + "): the other end closed the link";
            return -1;
        }
        for (struct cmsghdr *c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c))
            if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(uint32_t)))
                memcpy(&dropped_, CMSG_DATA(c), sizeof(uint32_t));
        if ((size_t)n != CAN_MTU || (msg.msg_flags & MSG_TRUNC)) {
            bad_size_++;
            continue;  // not a classic CAN frame: skip it
        }
        return 1;
    }
}

int CanSocket::send_raw(const struct can_frame &frame) const
{
    const ssize_t n = write(fd_, &frame, CAN_MTU);
    if (n == (ssize_t)CAN_MTU) return 0;
    return n < 0 ? -errno : -EIO;
}

int CanSocket::send(const struct can_frame &frame)
{
    for (int attempt = 0; attempt < 2; attempt++) {
        const ssize_t n = write(fd_, &frame, CAN_MTU);
        if (n == (ssize_t)CAN_MTU) return 0;
        if (n >= 0) {
            last_tx_error_ = "write(" + ifname_ + "): short write of " + std::to_string(n) + " bytes";
            return -EIO;
        }
        const int e = errno;
        if (e == ENOBUFS && attempt == 0) {
            // Queue full: wait once, briefly, for room.
            tx_retries_++;
            struct pollfd p = {fd_, POLLOUT, 0};
            if (poll(&p, 1, 10) < 0 && errno != EINTR) {
                last_tx_error_ = syserr("poll(" + ifname_ + ", POLLOUT)");
                return -errno;
            }
            continue;
        }
        last_tx_error_ = "write(" + ifname_ + "): " + strerror(e);
        return -e;
    }
    last_tx_error_ = "write(" + ifname_ + "): " + strerror(ENOBUFS);
    return -ENOBUFS;
}

}  // namespace sim
