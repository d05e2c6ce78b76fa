// The sim's fd: link (CanSocket::open("fd:N"), tools/dev/replay_local.py):
// the peer closing with frames still unread here makes the kernel report
// ECONNRESET once before the queued frames; they must all be read (the
// executive's last heartbeat is among them), then end of file is an error
// naming the link. Found in a CI run: the sim missed the end of the plan.
#include <errno.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstring>
#include <string>

#include "sim/sim_can.hpp"
#include "tap.h"

int main()
{
    tap_begin("fd: link: frames queued before the peer left are read, then end of file");
    int sv[2];
    CHECK(socketpair(AF_UNIX, SOCK_SEQPACKET, 0, sv) == 0, "socketpair: %s", strerror(errno));
    sim::CanSocket sock;
    const std::string e = sock.open("fd:" + std::to_string(sv[0]), 1 << 16);
    CHECK(e.empty(), "open: %s", e.c_str());
    for (int i = 0; i < 3; i++) {
        struct can_frame f;
        memset(&f, 0, sizeof f);
        f.can_id = 0x700 + (canid_t)i;
        f.can_dlc = 1;
        CHECK(write(sv[1], &f, CAN_MTU) == (ssize_t)CAN_MTU, "peer write %d", i);
    }
    struct can_frame mine;
    memset(&mine, 0, sizeof mine);
    mine.can_id = 0x80;
    CHECK(sock.send(mine) == 0, "send to the peer");   // left unread by the peer
    CHECK(close(sv[1]) == 0, "peer close");
    int got = 0, rr = 0;
    std::string err;
    for (int k = 0; k < 10; k++) {
        struct can_frame f;
        rr = sock.recv(&f, &err);
        if (rr != 1) break;
        CHECK(f.can_id == 0x700u + (canid_t)got, "frame %d has id 0x%x", got, (unsigned)f.can_id);
        got++;
    }
    CHECK(got == 3, "read %d of the 3 queued frames (rr %d: %s)", got, rr, err.c_str());
    CHECK(rr == -1 && err.find("closed") != std::string::npos, "after them: rr %d, '%s'", rr, err.c_str());
    tap_end();
    return tap_done();
}
