/* can_io's assembly of the arm's effort samples from their two triples:
 * a sample is taken whole, and a duplicated or late triple (the faults
 * test's dupreorder gateway) never mixes into one. Frames go through a
 * socketpair, as test_noheap's. */
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>
#include "../tap.h"
#include "can_io.h"

static int send_eff(int fd, const double tau[UR5E_DOF], uint16_t counter, int triple)
{
    struct can_frame e[UR5E_CAN_JOINT_TRIPLES];
    if (ur5e_can_encode_arm_feedback_eff(tau, counter, e) != UR5E_CAN_OK) return -1;
    return write(fd, &e[triple], sizeof e[triple]) == (ssize_t)sizeof e[triple] ? 0 : -1;
}

static void fill(double tau[UR5E_DOF], double v)
{
    for (int j = 0; j < UR5E_DOF; j++) tau[j] = v + j;
}

int main(void)
{
    static can_io_t io;
    int sv[2];
    double a[UR5E_DOF], b[UR5E_DOF], c[UR5E_DOF];
    fill(a, 10.0);
    fill(b, 20.0);
    fill(c, 30.0);
    exec_feedback_t fb;

    tap_begin("can_io: effort samples whole, duplicated and late triples dropped");
    CHECK(socketpair(AF_UNIX, SOCK_DGRAM, 0, sv) == 0, "socketpair");
    memset(&io, 0, sizeof io);
    io.fd = sv[0];
    strcpy(io.ifname, "socketpair");
    /* sample 100 whole */
    CHECK(send_eff(sv[1], a, 100, 0) == 0 && send_eff(sv[1], a, 100, 1) == 0, "send 100");
    CHECK(can_io_poll(&io, 0) == 2, "2 frames read");
    can_io_take_feedback(&io, &fb);
    CHECK(fb.effort_seq == 1 && fb.effort_counter == 100, "one sample, counter 100 (seq %u, counter %u)",
          (unsigned)fb.effort_seq, (unsigned)fb.effort_counter);
    CHECK(fb.effort_nm[0] == 10.0 && fb.effort_nm[5] == 15.0, "sample 100's values (%g, %g)", fb.effort_nm[0],
          fb.effort_nm[5]);
    /* a duplicate of 100's triple B, a late triple A of 99, then 101's A only */
    CHECK(send_eff(sv[1], c, 100, 1) == 0 && send_eff(sv[1], c, 99, 0) == 0 && send_eff(sv[1], b, 101, 0) == 0,
          "send dup, late, half");
    CHECK(can_io_poll(&io, 0) == 3, "3 frames read");
    can_io_take_feedback(&io, &fb);
    CHECK(io.rx_stale == 2, "2 stale triples counted (%lld)", (long long)io.rx_stale);
    CHECK(fb.effort_seq == 1 && fb.effort_nm[0] == 10.0 && fb.effort_nm[3] == 13.0,
          "the sample in hand is still 100's, unmixed (seq %u, J1 %g, J4 %g)", (unsigned)fb.effort_seq,
          fb.effort_nm[0], fb.effort_nm[3]);
    /* 102's B before 101's B: 101 is given up, 102 completes once its A comes */
    CHECK(send_eff(sv[1], c, 102, 1) == 0 && send_eff(sv[1], b, 101, 1) == 0 && send_eff(sv[1], c, 102, 0) == 0,
          "send reordered");
    CHECK(can_io_poll(&io, 0) == 3, "3 frames read");
    can_io_take_feedback(&io, &fb);
    CHECK(fb.effort_seq == 2 && fb.effort_counter == 102, "sample 102 (seq %u, counter %u)",
          (unsigned)fb.effort_seq, (unsigned)fb.effort_counter);
    for (int j = 0; j < UR5E_DOF; j++)
        CHECK(fb.effort_nm[j] == c[j], "sample 102 J%d %g, not %g", j + 1, fb.effort_nm[j], c[j]);
    close(sv[0]);
    close(sv[1]);
    tap_end();
    return tap_done();
}
