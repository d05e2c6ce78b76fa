// The sim's nodes' CAN link: the socket is opened and read by the shared
// msgs/can/can_link (a CAN_RAW socket on an interface, or an inherited fd:N
// link; every syscall checked, received sizes compared with CAN_MTU, a large
// receive buffer with SO_RCVBUFFORCE, kernel drop counting with SO_RXQ_OVFL).
// This class adds the sim's counters and the send side.
#pragma once

#include <linux/can.h>

#include <cstdint>
#include <string>

#include "sim_node.hpp"

namespace sim {

class CanSocket : public FrameSink {
public:
    CanSocket() = default;
    ~CanSocket() override;
    CanSocket(const CanSocket &) = delete;
    CanSocket &operator=(const CanSocket &) = delete;

    // Opens the link `--can ifname` names (an interface or fd:N, see
    // can_link.h). On an interface rcvbuf_bytes is asked with SO_RCVBUFFORCE
    // (needs CAP_NET_ADMIN), else SO_RCVBUF (with a warning on stderr).
    // Returns "" or "--can SPEC: CALL: why".
    std::string open(const std::string &ifname, int rcvbuf_bytes);
    void close();
    int fd() const { return fd_; }

    // Non-blocking: 1 = a frame in *f, 0 = nothing queued, -1 = error or the
    // fd link's peer closed it (in *err). Frames of any other size than
    // CAN_MTU are counted and skipped; an fd link's one ECONNRESET is read
    // past.
    int recv(struct can_frame *f, std::string *err);
    // 0 or -errno. Waits up to 10 ms for room once when the queue is full.
    int send(const struct can_frame &frame) override;

    // For a second thread: one write, no retry, no shared state. 0 or -errno.
    int send_raw(const struct can_frame &frame) const;

    uint32_t dropped_total() const { return dropped_; }       // SO_RXQ_OVFL counter
    long long bad_size() const { return bad_size_; }          // reads != CAN_MTU
    long long tx_retries() const { return tx_retries_; }      // sends that waited for room
    int rcvbuf_bytes() const { return rcvbuf_; }              // effective size (as the kernel reports it)
    const std::string &last_tx_error() const { return last_tx_error_; }

private:
    int fd_ = -1;
    uint32_t dropped_ = 0;
    long long bad_size_ = 0;
    long long tx_retries_ = 0;
    int rcvbuf_ = 0;
    std::string ifname_;
    std::string last_tx_error_;
};

}  // namespace sim
