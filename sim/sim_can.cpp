#include "sim_can.hpp"

#include <errno.h>
#include <poll.h>
#include <string.h>
#include <unistd.h>

#include <cstdio>

#include "can/can_link.h"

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

// The socket itself (interface or inherited fd:N link) is msgs/can/can_link,
// shared with the executive and tools/canfault.
std::string CanSocket::open(const std::string &ifname, int rcvbuf_bytes)
{
    close();
    ifname_ = ifname;
    const can_link_opts_t opts = {rcvbuf_bytes, 1};
    can_link_t link;
    char why[CAN_LINK_WHY_BYTES];
    if (can_link_open(ifname.c_str(), &opts, &link, why, sizeof why) != 0) return std::string("--can ") + why;
    if (link.kind == CAN_LINK_KIND_RAW && !link.rcvbuf_forced)
        fprintf(stderr, "sim: warning: SO_RCVBUFFORCE: %s; used SO_RCVBUF (capped by net.core.rmem_max)\n",
                strerror(link.rcvbuf_force_errno));
    fd_ = link.fd;
    rcvbuf_ = link.rcvbuf_bytes;
    return "";
}

int CanSocket::recv(struct can_frame *f, std::string *err)
{
    for (;;) {
        char why[CAN_LINK_WHY_BYTES];
        switch (can_link_recv(fd_, ifname_.c_str(), f, &dropped_, why, sizeof why)) {
        case CAN_LINK_RX_FRAME: return 1;
        case CAN_LINK_RX_NONE: return 0;
        case CAN_LINK_RX_RESET: continue;                 // fd link: the queued frames follow
        case CAN_LINK_RX_BAD_SIZE: bad_size_++; continue;  // not a classic CAN frame: skip it
        case CAN_LINK_RX_CLOSED:
        case CAN_LINK_RX_ERROR: break;
        }
        if (err) *err = std::string("--can ") + why;
        return -1;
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
