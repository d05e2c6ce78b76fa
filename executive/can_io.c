/* SocketCAN I/O of the executive (see can_io.h). */
#include "can_io.h"

#include <errno.h>
#include <poll.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "can/can_link.h"

/* An I/O failure: on stderr, and the first one kept so the fault can name its cause. */
static void io_error(can_io_t *io, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void io_error(can_io_t *io, const char *fmt, ...)
{
    char msg[CAN_IO_ERROR_BYTES];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    fprintf(stderr, "executive: %s\n", msg);
    if (io->first_error[0] == '\0') snprintf(io->first_error, sizeof io->first_error, "%s", msg);
}

int64_t can_io_now_ns(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_MONOTONIC, &ts) != 0) return 0;   /* cannot fail for CLOCK_MONOTONIC */
    return (int64_t)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

/* The socket itself (interface or inherited fd:N link) is msgs/can/can_link. */
int can_io_open(can_io_t *io, const char *ifname)
{
    memset(io, 0, sizeof *io);
    io->fd = -1;
    if (strlen(ifname) >= sizeof io->ifname) {
        fprintf(stderr, "executive: --can %s: name too long (at most %zu characters)\n", ifname,
                sizeof io->ifname - 1);
        return -1;
    }
    strcpy(io->ifname, ifname);
    const can_link_opts_t opts = {.rcvbuf_bytes = CAN_IO_RCVBUF_BYTES, .rxq_ovfl = 1};
    can_link_t link;
    char why[CAN_LINK_WHY_BYTES];
    if (can_link_open(ifname, &opts, &link, why, sizeof why) != 0) {
        fprintf(stderr, "executive: --can %s\n", why);
        return -1;
    }
    io->fd = link.fd;
    return 0;
}

void can_io_close(can_io_t *io)
{
    if (io->fd >= 0 && close(io->fd) != 0)
        fprintf(stderr, "executive: close CAN socket: %s\n", strerror(errno));
    io->fd = -1;
}

static void merge_feedback(can_io_t *io, uint16_t counter, uint8_t bit, const ur5e_can_msg_t *m)
{
    /* Only sets newer than the newest complete one count: duplicates and
     * reordered or late frames are dropped. */
    if (io->have_complete && !ur5e_can_counter_after(counter, io->complete_counter)) {
        io->rx_stale++;
        return;
    }
    if (io->part_mask != 0 && counter != io->part_counter) {
        if (!ur5e_can_counter_after(counter, io->part_counter)) {
            io->rx_stale++;
            return;
        }
        io->part_mask = 0;   /* a newer set starts: the old one stays incomplete */
    }
    io->part_counter = counter;
    io->part_mask |= bit;
    if (m->kind == UR5E_CAN_MSG_ARM_FB_POS) {
        int pair = m->u.joint_pos.pair;
        io->part.q_rad[2 * pair] = m->u.joint_pos.pos_rad[0];
        io->part.q_rad[2 * pair + 1] = m->u.joint_pos.pos_rad[1];
    } else {
        io->part.grip_width_m = m->u.grip_fb.width_m;
        io->part.grip_rotation_rad = m->u.grip_fb.rotation_rad;
        io->part.grip_force_n = m->u.grip_fb.force_n;
        io->part.grip_status = m->u.grip_fb.status;
    }
    if (io->part_mask == CAN_IO_FB_ALL) {
        io->latest = io->part;
        io->latest.valid = 1;
        io->latest.fresh = 1;
        io->latest.counter = counter;
        memcpy(io->latest.qd_rad_s, io->qd_rad_s, sizeof io->qd_rad_s);
        memcpy(io->latest.effort_nm, io->effort_nm, sizeof io->effort_nm);
        io->have_complete = 1;
        io->complete_counter = counter;
        io->part_mask = 0;
    }
}

static void handle_frame(can_io_t *io, const struct can_frame *f)
{
    ur5e_can_msg_t m;
    if (ur5e_can_decode(f, &m) != UR5E_CAN_OK) {
        io->rx_rejected++;
        return;
    }
    switch (m.kind) {
    case UR5E_CAN_MSG_ARM_FB_POS:
        merge_feedback(io, m.u.joint_pos.counter, (uint8_t)(CAN_IO_FB_POS_A << m.u.joint_pos.pair), &m);
        break;
    case UR5E_CAN_MSG_GRIP_FB: merge_feedback(io, m.u.grip_fb.counter, CAN_IO_FB_GRIP, &m); break;
    case UR5E_CAN_MSG_ARM_FB_VEL:
        for (int i = 0; i < 3; i++) io->qd_rad_s[3 * m.u.joint_vel.triple + i] = m.u.joint_vel.vel_rad_s[i];
        break;
    case UR5E_CAN_MSG_ARM_FB_EFF:
        /* As for the position sets: a duplicated or late triple is dropped;
         * mixed into a sample it reads as a torque residual (the faults
         * test's dupreorder case tripped CONTACT). */
        if ((io->effort_seq > 0 && !ur5e_can_counter_after(m.u.joint_eff.counter, io->effort_counter)) ||
            (io->eff_part_mask != 0 && m.u.joint_eff.counter != io->eff_part_counter &&
             !ur5e_can_counter_after(m.u.joint_eff.counter, io->eff_part_counter))) {
            io->rx_stale++;
            break;
        }
        /* a sample is complete when both triples with one counter arrived */
        if (m.u.joint_eff.counter != io->eff_part_counter) io->eff_part_mask = 0;
        io->eff_part_counter = m.u.joint_eff.counter;
        for (int i = 0; i < 3; i++) io->eff_part_nm[3 * m.u.joint_eff.triple + i] = m.u.joint_eff.effort_nm[i];
        io->eff_part_mask |= (uint8_t)(1u << m.u.joint_eff.triple);
        if (io->eff_part_mask == (1u << UR5E_CAN_JOINT_TRIPLES) - 1u) {
            memcpy(io->effort_nm, io->eff_part_nm, sizeof io->effort_nm);
            io->effort_counter = m.u.joint_eff.counter;
            io->effort_seq++;
            io->eff_part_mask = 0;
        }
        break;
    case UR5E_CAN_MSG_HEARTBEAT:
        if (m.u.heartbeat.node_id <= UR5E_CAN_NUM_NODES) {
            exec_node_t *n = &io->nodes[m.u.heartbeat.node_id];
            n->last_ns = can_io_now_ns();
            n->state = m.u.heartbeat.state;
            n->rx_rejected = m.u.heartbeat.rx_rejected;
        }
        break;
    case UR5E_CAN_MSG_EMCY:
        /* the arm's model report: NO_ERROR with a nonzero detail (CAN_PROTOCOL.md section 5) */
        if (m.u.emcy.node_id == UR5E_CAN_NODE_ARM && m.u.emcy.error_code == UR5E_CAN_EMCY_NO_ERROR &&
            m.u.emcy.detail != 0)
            io->arm_model_code = m.u.emcy.detail;
        if (m.u.emcy.node_id != UR5E_CAN_NODE_EXECUTIVE && m.u.emcy.error_code != UR5E_CAN_EMCY_NO_ERROR &&
            !io->emcy_pending) {
            io->emcy_pending = 1;
            io->emcy = m.u.emcy;
        }
        break;
    default:
        /* SYNC, setpoints, NMT: the executive's own kind of frames (another master?) - ignored. */
        break;
    }
}

int can_io_poll(can_io_t *io, int timeout_ms)
{
    int processed = 0;
    for (int k = 0; k < CAN_IO_MAX_FRAMES_PER_POLL; k++) {
        if (k == 0 && timeout_ms > 0) {
            struct pollfd pfd = {.fd = io->fd, .events = POLLIN, .revents = 0};
            int pr = poll(&pfd, 1, timeout_ms);
            if (pr < 0) {
                if (errno == EINTR) return processed;
                io_error(io, "poll CAN socket %s: %s", io->ifname, strerror(errno));
                return -1;
            }
            if (pr == 0) return processed;
        }
        struct can_frame frame;
        uint32_t drops = (uint32_t)io->rx_overflow;
        char why[CAN_LINK_WHY_BYTES];
        can_link_rx_t r = can_link_recv(io->fd, io->ifname, &frame, &drops, why, sizeof why);
        if (r == CAN_LINK_RX_NONE) return processed;
        if (r == CAN_LINK_RX_RESET) continue;   /* fd link: the queued frames follow */
        if (r < 0) {
            io_error(io, "--can %s", why);
            return -1;
        }
        io->rx_frames++;
        processed++;
        io->rx_overflow = drops;   /* the kernel's running count for this socket */
        if (r == CAN_LINK_RX_BAD_SIZE) {   /* a CAN FD or truncated frame: not this protocol */
            io->rx_rejected++;
            continue;
        }
        handle_frame(io, &frame);
    }
    return processed;
}

int can_io_wait_feedback(can_io_t *io, uint16_t counter, int timeout_ms)
{
    int64_t deadline = can_io_now_ns() + (int64_t)timeout_ms * 1000000LL;
    for (;;) {
        if (io->have_complete && io->complete_counter == counter) return 0;
        if (io->have_complete && ur5e_can_counter_after(io->complete_counter, counter)) return 0;
        int64_t left_ns = deadline - can_io_now_ns();
        if (left_ns <= 0) return 1;
        int left_ms = (int)((left_ns + 999999) / 1000000);
        if (can_io_poll(io, left_ms) < 0) return -1;
    }
}

void can_io_take_feedback(can_io_t *io, exec_feedback_t *fb)
{
    *fb = io->latest;
    io->latest.fresh = 0;
    /* the newest effort sample, also when it came after its position set */
    memcpy(fb->effort_nm, io->effort_nm, sizeof fb->effort_nm);
    fb->effort_counter = io->effort_counter;
    fb->effort_seq = io->effort_seq;
}

static int send_frame(can_io_t *io, const struct can_frame *f, const char *what)
{
    for (int attempt = 0; attempt < 3; attempt++) {
        ssize_t n = write(io->fd, f, sizeof *f);
        if (n == (ssize_t)CAN_MTU) {
            io->tx_frames++;
            return 0;
        }
        if (n < 0 && errno == EINTR) continue;
        if (n < 0)
            io_error(io, "write %s frame 0x%03x to %s: %s", what, (unsigned)f->can_id, io->ifname, strerror(errno));
        else
            io_error(io, "write %s frame to %s: short write %zd of %zu bytes", what, io->ifname, n, sizeof *f);
        return -1;
    }
    io_error(io, "write %s frame to %s: interrupted repeatedly", what, io->ifname);
    return -1;
}

static int encode_fail(const char *what, int rc)
{
    fprintf(stderr, "executive: encoding %s refused: %s\n", what, ur5e_can_strerror(rc));
    return -1;
}

int can_io_send_setpoint(can_io_t *io, const exec_setpoint_t *sp, uint16_t counter)
{
    struct can_frame arm[UR5E_CAN_JOINT_PAIRS], grip;
    int rc = ur5e_can_encode_arm_setpoint(sp->q_rad, counter, arm);
    if (rc != UR5E_CAN_OK) return encode_fail("arm setpoint", rc);
    ur5e_can_grip_sp_t g = {.width_m = sp->grip_width_m,
                            .rotation_rad = sp->grip_rotation_rad,
                            .force_max_n = sp->grip_force_n,
                            .counter = counter};
    rc = ur5e_can_encode_grip_sp(&g, &grip);
    if (rc != UR5E_CAN_OK) return encode_fail("gripper setpoint", rc);
    for (unsigned i = 0; i < UR5E_CAN_JOINT_PAIRS; i++)
        if (send_frame(io, &arm[i], "ARM_SP") != 0) return -1;
    return send_frame(io, &grip, "GRIP_SP");
}

int can_io_send_sync(can_io_t *io, uint16_t counter)
{
    struct can_frame f;
    ur5e_can_sync_t s = {.counter = counter};
    int rc = ur5e_can_encode_sync(&s, &f);
    if (rc != UR5E_CAN_OK) return encode_fail("SYNC", rc);
    return send_frame(io, &f, "SYNC");
}

int can_io_send_nmt(can_io_t *io, uint8_t command, uint8_t node_id)
{
    struct can_frame f;
    ur5e_can_nmt_t m = {.command = command, .node_id = node_id};
    int rc = ur5e_can_encode_nmt(&m, &f);
    if (rc != UR5E_CAN_OK) return encode_fail("NMT", rc);
    return send_frame(io, &f, "NMT");
}

int can_io_send_heartbeat(can_io_t *io, uint8_t state, uint8_t seq, uint16_t rx_rejected)
{
    struct can_frame f;
    ur5e_can_heartbeat_t m = {.node_id = UR5E_CAN_NODE_EXECUTIVE, .state = state, .seq = seq, .rx_rejected = rx_rejected};
    int rc = ur5e_can_encode_heartbeat(&m, &f);
    if (rc != UR5E_CAN_OK) return encode_fail("heartbeat", rc);
    return send_frame(io, &f, "HB_EXECUTIVE");
}

int can_io_send_emcy(can_io_t *io, uint16_t code, uint8_t state, uint16_t counter, uint16_t detail)
{
    struct can_frame f;
    ur5e_can_emcy_t m = {.node_id = UR5E_CAN_NODE_EXECUTIVE,
                         .error_code = code,
                         .node_state = state,
                         .error_register = 0,
                         .counter = counter,
                         .detail = detail};
    int rc = ur5e_can_encode_emcy(&m, &f);
    if (rc != UR5E_CAN_OK) return encode_fail("EMCY", rc);
    return send_frame(io, &f, "EMCY_EXECUTIVE");
}
