/* servo_peer: the ARM and GRIPPER nodes of the CAN protocol as ideal servos,
 * for benchmarking the executive's loop (bench section 2, issue 5).
 *
 *   servo_peer --can SPEC PLAN [--rate HZ] [--quiet]
 *
 * Why: on this 2-CPU machine the sim's physics runs beside the executive and
 * its activity on the other CPU raises the executive's CPU's wake-up latency
 * (bench/EXEC_LATENCY.md, finding 2). On hardware the arm's and gripper's
 * controllers are other computers. This peer speaks the same protocol
 * (msgs/CAN_PROTOCOL.md, through the codec in msgs/can) at almost no cost:
 * it sleeps in ppoll until a frame or its heartbeat is due, and answers each
 * SYNC at once (as a CANopen node sends its synchronous PDOs on SYNC). It is
 * a bench fixture, not a simulation: no dynamics, no pieces, no collisions.
 * The hardware-in-the-loop tests and the demonstrations use the real sim.
 *
 * Model:
 *  - Nodes boot READY, send heartbeats at 10 Hz; NMT START -> OPERATIONAL,
 *    HOLD -> HOLD, RESET_FAULT -> READY from FAULT; losing the executive's
 *    heartbeat (after it was seen) -> HOLD with EMCY HEARTBEAT_LOSS.
 *  - Arm: starts at the plan's home; in OPERATIONAL, on SYNC n, takes the
 *    setpoints with counter n (a missing one keeps those joints) as its
 *    position: zero lag, so the feedback is the setpoint of this tick.
 *  - Gripper: width and pad rotation move to the latched command at the
 *    sim's motor rates; a closing move ends STALLED (a piece between the
 *    fingers, as the planner's close commands assume), an opening move or a
 *    pure rotation REACHED.
 *  - Each SYNC n is answered with ARM_FB_POS_A/B/C and GRIP_FB, counter n;
 *    VEL when n crosses a 40 ms boundary of ticks. No EFF: an ideal servo
 *    has no load model, and zeros would read as the arm held by something
 *    (the executive says contact detection is off without them).
 *  - Exits 0 when the executive closes an fd: link (seen on a read, or as
 *    EPIPE/ECONNRESET on a write) or on SIGINT/SIGTERM.
 *
 * No heap; every syscall checked and reported with its context. */
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/mman.h>
#include <unistd.h>

#include "can/can_link.h"
#include "can/ur5e_can.h"
#include "kin/gripper.h"
#include "kin/ur_model.h"
#include "sig/sig_stop.h"
#include "wpf/wpf.h"

/* The sim's finger and pad motor rate clamps (sim/sim_world.hpp,
 * GripperParams: finger_speed_m_s 0.05 per finger, pad_rate_max_rad_s 3). */
#define PEER_WIDTH_RATE_M_S   0.10     /* opening rate, both fingers [m/s] */
#define PEER_PAD_RATE_RAD_S   3.0      /* pad rotation rate [rad/s] */
#define PEER_GRIP_FORCE_N     40.0     /* force reported while stalled [N] (within the codec's 0..255) */
#define PEER_RATE_MIN_HZ      1.0
#define PEER_RATE_MAX_HZ      1000.0
#define PEER_RX_BATCH         64       /* frames read per wake-up before the heartbeat check */

#define NSEC_PER_SEC 1000000000LL

typedef struct {
    uint8_t state;                       /* UR5E_CAN_STATE_* (both nodes move together) */
    double q_rad[UR5E_CAN_NUM_JOINTS];   /* arm position = feedback [rad] */
    double q_prev_rad[UR5E_CAN_NUM_JOINTS]; /* position at the previous SYNC [rad] */
    double sp_rad[UR5E_CAN_NUM_JOINTS];  /* setpoints received for the next SYNC [rad] */
    uint16_t sp_counter[UR5E_CAN_JOINT_PAIRS]; /* counter of each pair in sp_rad */
    int sp_have[UR5E_CAN_JOINT_PAIRS];   /* 1: sp_rad holds a setpoint of that pair */
    ur5e_can_grip_sp_t grip_sp;          /* last gripper setpoint received */
    int grip_sp_have;                    /* 1: grip_sp is valid */
    double grip_cmd_m;                   /* latched width command [m] */
    double grip_rot_cmd_rad;             /* latched rotation command [rad] */
    double grip_width_m;                 /* opening [m] */
    double grip_rot_rad;                 /* pad rotation [rad] */
    int grip_closing;                    /* 1: the latched move closes the fingers */
    uint16_t last_sync;                  /* counter of the last SYNC */
    int64_t syncs;                       /* SYNCs answered */
    int64_t syncs_unanswered;            /* SYNCs read after a write found the link closed */
    int64_t last_exec_hb_ns;             /* when the executive's heartbeat was last seen, 0: never */
    int64_t next_hb_ns;                  /* our next heartbeat is due [CLOCK_MONOTONIC ns] */
    uint8_t hb_seq;                      /* heartbeat sequence number */
    uint16_t rx_rejected;                /* frames the codec rejected (saturating) */
    int64_t rx_frames, tx_frames;        /* counts */
    int aux_every;                       /* SYNCs per VEL/EFF period */
    double dt_s;                         /* one tick [s] */
    int link_gone;                       /* 1: a write found the executive gone: read on, write no more */
} peer_t;

static int64_t now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (int64_t)t.tv_sec * NSEC_PER_SEC + t.tv_nsec;
}

/* Write one frame; 0 or -1 with the reason printed. */
static int send_frame(int fd, const char *spec, const struct can_frame *f, peer_t *p)
{
    if (p->link_gone) return -1;
    ssize_t n = write(fd, f, CAN_MTU);
    if (n < 0 && (errno == EPIPE || errno == ECONNRESET)) {
        /* The executive closes the link right after its last SYNC: the normal
         * end (as in the sim). What it sent before is still read, to the end of file. */
        p->link_gone = 1;
        return -1;
    }
    if (n != (ssize_t)CAN_MTU) {
        if (n < 0) fprintf(stderr, "servo_peer: %s: write 0x%03x: %s\n", spec, (unsigned)f->can_id, strerror(errno));
        else fprintf(stderr, "servo_peer: %s: write 0x%03x: %zd of %zu bytes\n", spec, (unsigned)f->can_id, n,
                     (size_t)CAN_MTU);
        return -1;
    }
    p->tx_frames++;
    return 0;
}

static int send_encoded(int fd, const char *spec, int enc_rc, const struct can_frame *f, int n, peer_t *p)
{
    if (enc_rc != UR5E_CAN_OK) {
        fprintf(stderr, "servo_peer: encode 0x%03x: %s\n", (unsigned)f->can_id, ur5e_can_strerror(enc_rc));
        return -1;
    }
    for (int i = 0; i < n; i++)
        if (send_frame(fd, spec, &f[i], p) != 0) return -1;
    return 0;
}

static int send_heartbeats(int fd, const char *spec, peer_t *p)
{
    struct can_frame f;
    for (uint8_t node = UR5E_CAN_NODE_ARM; node <= UR5E_CAN_NODE_GRIPPER; node++) {
        ur5e_can_heartbeat_t hb = {.node_id = node, .state = p->state, .seq = p->hb_seq, .rx_rejected = p->rx_rejected};
        if (send_encoded(fd, spec, ur5e_can_encode_heartbeat(&hb, &f), &f, 1, p) != 0) return -1;
    }
    p->hb_seq++;
    if (p->state == UR5E_CAN_STATE_READY) {
        /* the arm's model report (CAN_PROTOCOL.md section 5): this peer stands in for a UR5e */
        ur5e_can_emcy_t id = {.node_id = UR5E_CAN_NODE_ARM, .error_code = UR5E_CAN_EMCY_NO_ERROR,
                              .node_state = p->state, .detail = UR_MODEL_CODE_UR5E};
        if (send_encoded(fd, spec, ur5e_can_encode_emcy(&id, &f), &f, 1, p) != 0) return -1;
    }
    return 0;
}

static int send_emcy(int fd, const char *spec, peer_t *p, uint16_t code, uint16_t detail)
{
    struct can_frame f;
    for (uint8_t node = UR5E_CAN_NODE_ARM; node <= UR5E_CAN_NODE_GRIPPER; node++) {
        ur5e_can_emcy_t e = {.node_id = node, .error_code = code, .node_state = p->state, .error_register = 0,
                             .counter = p->last_sync, .detail = detail};
        if (send_encoded(fd, spec, ur5e_can_encode_emcy(&e, &f), &f, 1, p) != 0) return -1;
    }
    return 0;
}

/* Move x toward target by at most step; returns the new value. */
static double approach(double x, double target, double step)
{
    if (target > x + step) return x + step;
    if (target < x - step) return x - step;
    return target;
}

/* SYNC n: latch, move, answer. */
static int answer_sync(int fd, const char *spec, peer_t *p, uint16_t n)
{
    p->last_sync = n;
    memcpy(p->q_prev_rad, p->q_rad, sizeof p->q_rad);
    if (p->state == UR5E_CAN_STATE_OPERATIONAL) {
        for (unsigned pair = 0; pair < UR5E_CAN_JOINT_PAIRS; pair++)
            if (p->sp_have[pair] && p->sp_counter[pair] == n) {
                p->q_rad[2 * pair] = p->sp_rad[2 * pair];
                p->q_rad[2 * pair + 1] = p->sp_rad[2 * pair + 1];
            }
        if (p->grip_sp_have && p->grip_sp.counter == n &&
            (p->grip_sp.width_m != p->grip_cmd_m || p->grip_sp.rotation_rad != p->grip_rot_cmd_rad)) {
            p->grip_closing = p->grip_sp.width_m < p->grip_width_m;
            p->grip_cmd_m = p->grip_sp.width_m;
            p->grip_rot_cmd_rad = p->grip_sp.rotation_rad;
        }
    }
    /* HOLD, FAULT, READY: the arm stays where it is (it is at rest: zero lag). */
    p->grip_width_m = approach(p->grip_width_m, p->grip_cmd_m, PEER_WIDTH_RATE_M_S * p->dt_s);
    p->grip_rot_rad = approach(p->grip_rot_rad, p->grip_rot_cmd_rad, PEER_PAD_RATE_RAD_S * p->dt_s);
    int at = p->grip_width_m == p->grip_cmd_m && p->grip_rot_rad == p->grip_rot_cmd_rad;
    ur5e_can_grip_fb_t gf = {.width_m = p->grip_width_m, .rotation_rad = p->grip_rot_rad, .force_n = 0.0,
                             .status = 0, .counter = n};
    if (!at) gf.status = UR5E_CAN_GRIP_STATUS_MOVING;
    else if (p->grip_closing) {
        gf.status = UR5E_CAN_GRIP_STATUS_STALLED;
        gf.force_n = PEER_GRIP_FORCE_N;
    } else gf.status = UR5E_CAN_GRIP_STATUS_REACHED;

    struct can_frame f[UR5E_CAN_JOINT_PAIRS];
    if (send_encoded(fd, spec, ur5e_can_encode_arm_feedback_pos(p->q_rad, n, f), f, UR5E_CAN_JOINT_PAIRS, p) != 0)
        return -1;
    if (send_encoded(fd, spec, ur5e_can_encode_grip_fb(&gf, &f[0]), f, 1, p) != 0) return -1;
    p->syncs++;
    if (p->syncs % p->aux_every == 0) {
        double qd[UR5E_CAN_NUM_JOINTS];
        for (unsigned j = 0; j < UR5E_CAN_NUM_JOINTS; j++) qd[j] = (p->q_rad[j] - p->q_prev_rad[j]) / p->dt_s;
        if (send_encoded(fd, spec, ur5e_can_encode_arm_feedback_vel(qd, n, f), f, UR5E_CAN_JOINT_TRIPLES, p) != 0)
            return -1;
    }
    return 0;
}

/* A SYNC that finds the link closed is counted, not an error. */
static int on_sync(int fd, const char *spec, peer_t *p, uint16_t n)
{
    int rc = answer_sync(fd, spec, p, n);
    if (rc != 0 && p->link_gone) {
        p->syncs_unanswered++;
        return 0;
    }
    return rc;
}

static int node_addressed(uint8_t id)
{
    return id == UR5E_CAN_NODE_ALL || id == UR5E_CAN_NODE_ARM || id == UR5E_CAN_NODE_GRIPPER;
}

static int on_frame(int fd, const char *spec, peer_t *p, const struct can_frame *frame, int64_t t_ns)
{
    ur5e_can_msg_t m;
    p->rx_frames++;
    if (ur5e_can_decode(frame, &m) != UR5E_CAN_OK) {
        if (p->rx_rejected < UINT16_MAX) p->rx_rejected++;
        return 0;
    }
    switch (m.kind) {
    case UR5E_CAN_MSG_SYNC:
        return on_sync(fd, spec, p, m.u.sync.counter);
    case UR5E_CAN_MSG_ARM_SP: {
        int pair = m.u.joint_pos.pair;
        p->sp_rad[2 * pair] = m.u.joint_pos.pos_rad[0];
        p->sp_rad[2 * pair + 1] = m.u.joint_pos.pos_rad[1];
        p->sp_counter[pair] = m.u.joint_pos.counter;
        p->sp_have[pair] = 1;
        return 0;
    }
    case UR5E_CAN_MSG_GRIP_SP:
        p->grip_sp = m.u.grip_sp;
        p->grip_sp_have = 1;
        return 0;
    case UR5E_CAN_MSG_NMT:
        if (!node_addressed(m.u.nmt.node_id) || p->state == UR5E_CAN_STATE_ESTOP) return 0;
        if (m.u.nmt.command == UR5E_CAN_NMT_START && p->state != UR5E_CAN_STATE_FAULT)
            p->state = UR5E_CAN_STATE_OPERATIONAL;
        else if (m.u.nmt.command == UR5E_CAN_NMT_HOLD && p->state != UR5E_CAN_STATE_FAULT)
            p->state = UR5E_CAN_STATE_HOLD;
        else if (m.u.nmt.command == UR5E_CAN_NMT_RESET_FAULT && p->state == UR5E_CAN_STATE_FAULT)
            p->state = UR5E_CAN_STATE_READY;
        return 0;
    case UR5E_CAN_MSG_HEARTBEAT:
        if (m.u.heartbeat.node_id == UR5E_CAN_NODE_EXECUTIVE) p->last_exec_hb_ns = t_ns;
        return 0;
    default:
        return 0;   /* other nodes' feedback, emergencies: not for us */
    }
}

static void usage(FILE *f)
{
    fprintf(f, "usage: servo_peer --can SPEC PLAN [--rate HZ] [--quiet]\n"
               "  --can SPEC   interface (vcan0) or fd:N (an inherited socketpair end)\n"
               "  PLAN         the plan the executive runs (its home is the arm's start)\n"
               "  --rate HZ    the executive's tick rate, for VEL/EFF pacing and the gripper's motion (500)\n"
               "  --quiet      no summary line at exit\n");
}

int main(int argc, char **argv)
{
    const char *spec = NULL, *plan_path = NULL;
    double rate_hz = 500.0;
    int quiet = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--can") && i + 1 < argc) spec = argv[++i];
        else if (!strcmp(argv[i], "--rate") && i + 1 < argc) {
            char *end;
            rate_hz = strtod(argv[++i], &end);
            if (*end || !(rate_hz >= PEER_RATE_MIN_HZ && rate_hz <= PEER_RATE_MAX_HZ)) {
                fprintf(stderr, "servo_peer: --rate %s: expected a number of Hz in %g..%g\n", argv[i],
                        PEER_RATE_MIN_HZ, PEER_RATE_MAX_HZ);
                return 2;
            }
        } else if (!strcmp(argv[i], "--quiet")) quiet = 1;
        else if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            usage(stdout);
            return 0;
        } else if (argv[i][0] != '-' && !plan_path) plan_path = argv[i];
        else {
            fprintf(stderr, "servo_peer: unexpected argument '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        }
    }
    if (!spec || !plan_path) {
        usage(stderr);
        return 2;
    }

    static wpf_plan_t plan;   /* large: static storage, not the stack */
    wpf_error_t perr;
    if (wpf_parse_file(plan_path, &plan, &perr) != WPF_OK) {
        if (perr.line > 0) fprintf(stderr, "%s:%d:%d: %s\n", plan_path, perr.line, perr.col, perr.msg);
        else fprintf(stderr, "%s: %s\n", plan_path, perr.msg);
        return 2;
    }

    static peer_t p;
    memset(&p, 0, sizeof p);
    p.state = UR5E_CAN_STATE_READY;
    memcpy(p.q_rad, plan.home_rad, sizeof p.q_rad);
    memcpy(p.q_prev_rad, plan.home_rad, sizeof p.q_rad);
    gripper_params_t gp;
    gripper_params_default(&gp);
    p.grip_width_m = p.grip_cmd_m = gp.width_max_m;   /* as the sim: open before any setpoint */
    p.dt_s = 1.0 / rate_hz;
    p.aux_every = (int)lround(rate_hz / UR5E_CAN_AUX_RATE_HZ);
    if (p.aux_every < 1) p.aux_every = 1;

    /* As a servo controller (and the executive) does: no page fault once the
     * loop runs, so a busy disk cannot stall an answer for tens of ms. */
    if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
        fprintf(stderr, "servo_peer: warning: mlockall(MCL_CURRENT | MCL_FUTURE): %s\n", strerror(errno));
    char why[CAN_LINK_WHY_BYTES];
    can_link_t link;
    if (can_link_open(spec, NULL, &link, why, sizeof why) != 0) {
        fprintf(stderr, "servo_peer: --can %s\n", why);
        return 1;
    }
    if (sig_stop_install(SIG_STOP_IGNORE_SIGPIPE) != 0) {
        fprintf(stderr, "servo_peer: sigaction: %s\n", strerror(errno));
        close(link.fd);
        return 1;
    }

    const int64_t hb_period_ns = NSEC_PER_SEC / UR5E_CAN_HEARTBEAT_RATE_HZ;
    const int64_t exec_lost_ns = (int64_t)UR5E_CAN_HEARTBEAT_TIMEOUT_MS * 1000000LL;
    int rc = 0, closed = 0;
    p.next_hb_ns = now_ns();
    while (!sig_stop_received && !closed && rc == 0) {
        int64_t t = now_ns();
        if (t >= p.next_hb_ns) {
            if (send_heartbeats(link.fd, spec, &p) != 0 && !p.link_gone) {
                rc = 1;
                break;
            }
            p.next_hb_ns += hb_period_ns;
            if (p.next_hb_ns <= t) p.next_hb_ns = t + hb_period_ns;   /* after a stall: no burst */
        }
        if (p.last_exec_hb_ns && t - p.last_exec_hb_ns > exec_lost_ns && p.state == UR5E_CAN_STATE_OPERATIONAL) {
            p.state = UR5E_CAN_STATE_HOLD;
            if (send_emcy(link.fd, spec, &p, UR5E_CAN_EMCY_HEARTBEAT_LOSS, UR5E_CAN_NODE_EXECUTIVE) != 0 &&
                !p.link_gone) {
                rc = 1;
                break;
            }
        }
        int64_t wait_ns = p.next_hb_ns - t;
        struct timespec to = {.tv_sec = (time_t)(wait_ns / NSEC_PER_SEC), .tv_nsec = (long)(wait_ns % NSEC_PER_SEC)};
        struct pollfd pfd = {.fd = link.fd, .events = POLLIN, .revents = 0};
        int pr = ppoll(&pfd, 1, &to, NULL);
        if (pr < 0) {
            if (errno == EINTR) continue;
            fprintf(stderr, "servo_peer: %s: ppoll: %s\n", spec, strerror(errno));
            rc = 1;
            break;
        }
        if (pr == 0) continue;
        const int64_t t_rx = now_ns();
        for (int k = 0; k < PEER_RX_BATCH; k++) {
            struct can_frame frame;
            can_link_rx_t r = can_link_recv(link.fd, spec, &frame, NULL, why, sizeof why);
            if (r == CAN_LINK_RX_NONE) break;
            if (r == CAN_LINK_RX_CLOSED) {
                closed = 1;
                break;
            }
            if (r == CAN_LINK_RX_ERROR) {
                fprintf(stderr, "servo_peer: %s\n", why);
                rc = 1;
                break;
            }
            if (r == CAN_LINK_RX_RESET) continue;   /* the executive left with our frames unread: read on */
            if (r != CAN_LINK_RX_FRAME) {
                if (p.rx_rejected < UINT16_MAX) p.rx_rejected++;
                continue;
            }
            if (on_frame(link.fd, spec, &p, &frame, t_rx) != 0 && !p.link_gone) {
                rc = 1;
                break;
            }
        }
    }
    if (close(link.fd) != 0) {
        fprintf(stderr, "servo_peer: %s: close: %s\n", spec, strerror(errno));
        rc = 1;
    }
    if (!quiet)
        printf("servo_peer: %s; %lld SYNCs answered, %lld after the link closed, %lld frames in (%u rejected), "
               "%lld out, state %u\n",
               closed ? "link closed by the executive" : sig_stop_received ? "stopped by signal" : "stopped on an error",
               (long long)p.syncs, (long long)p.syncs_unanswered, (long long)p.rx_frames, (unsigned)p.rx_rejected, (long long)p.tx_frames,
               (unsigned)p.state);
    return rc;
}
