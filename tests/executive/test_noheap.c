/* No heap allocation in the loop. This program interposes malloc, calloc,
 * realloc and free (forwarding to glibc's __libc_* functions) and counts the
 * calls made while the loop runs: a whole pick-and-place plan through the
 * executive's own tick code (exec_core_tick), its CAN I/O module (can_io
 * send/poll/feedback assembly over a datagram socketpair standing in for the
 * CAN socket: same read/write/recvmsg calls, same 16-byte frames), the codec,
 * the supervision rules, the --latency-out histograms, the LCM message
 * encoding into its fixed buffer, the flight recorder, and the observations
 * in the loop (PIECE_OBSERVATIONS decoded by obs_decode, the pick and the
 * place corrected by exec_core_observe's means, the in-hand wait).
 * Positive controls prove the counter sees direct and libc-internal
 * allocations. Skipped under ASan, which owns malloc. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "../tap.h"
#include "can_io.h"
#include "exec_core.h"
#include "lcm_io.h"
#include "lcmtypes/ur5e_msgs_piece_observations_t.h"
#include "latency.h"
#include "obs_decode.h"
#include "recorder.h"
#include "kin/ur5e_dyn.h"
#include "supervise.h"
#include "test_util.h"

#if defined(__SANITIZE_ADDRESS__)
int main(void)
{
    printf("ok - no heap in the loop # SKIP under AddressSanitizer (it owns malloc)\n");
    return 0;
}
#else

extern void *__libc_malloc(size_t n);
extern void *__libc_calloc(size_t n, size_t m);
extern void *__libc_realloc(void *p, size_t n);
extern void __libc_free(void *p);

static volatile int g_counting;   /* count only while the loop runs */
static volatile long g_allocs;    /* malloc/calloc/realloc calls counted */
static volatile long g_frees;     /* free calls counted */

void *malloc(size_t n)
{
    if (g_counting) g_allocs++;
    return __libc_malloc(n);
}
void *calloc(size_t n, size_t m)
{
    if (g_counting) g_allocs++;
    return __libc_calloc(n, m);
}
void *realloc(void *p, size_t n)
{
    if (g_counting) g_allocs++;
    return __libc_realloc(p, n);
}
void free(void *p)
{
    if (g_counting && p) g_frees++;
    __libc_free(p);
}

static wpf_plan_t g_plan;
static traj_plan_t g_traj;
static exec_core_t g_core;
static can_io_t g_io;
static recorder_t g_rec;
static uint8_t g_lcm_buf[LCM_IO_BUF_BYTES];
static latency_t g_lat;

static const double HOME[UR5E_DOF] = {0, -1.5708, 1.5708, -1.5708, -1.5708, 0};
static const double ABOVE[UR5E_DOF] = {0.3, -1.2, 1.6, -1.97, -1.5708, 0.3};
static const double DOWN[UR5E_DOF] = {0.3, -1.1, 1.75, -2.22, -1.5708, 0.3};

static void *(*volatile g_malloc_fn)(size_t) = malloc;

/* The piece L where the plan puts it, 0.3 mm off along base x: a message
 * encoded once (before the loop), decoded in the loop as run.c does. */
static uint8_t g_obs_buf[LCM_IO_BUF_BYTES];
static int encode_observation(const wpf_plan_t *plan)
{
    static char src[] = "noheap", l[] = "L", none[] = "";
    ur5e_msgs_piece_observations_t m;
    memset(&m, 0, sizeof m);
    m.source = src;
    m.count = 1;
    for (int i = 0; i < 16; i++) m.name[i] = i == 0 ? l : none;
    memcpy(m.position[0], plan->parts[0].p_m, sizeof m.position[0]);
    m.position[0][0] += 0.3e-3;
    memcpy(m.orientation[0], plan->parts[0].q_wxyz, sizeof m.orientation[0]);
    return ur5e_msgs_piece_observations_t_encode(g_obs_buf, 0, (int)sizeof g_obs_buf, &m);
}

/* Parts L 0 and L 1 at the TCP of DOWN: the pick and the place there. */
static void add_piece_at_down(wpf_plan_t *p)
{
    double T_bf[16], T_ft[16], T[16];
    ur5e_fk(DOWN, T_bf);
    kin_pose_from_quat(p->tcp_p_m, p->tcp_q_wxyz, T_ft);
    kin_mat_mul(T_bf, T_ft, T);
    for (int k = 0; k < 2; k++) {
        wpf_part_pose_t *pp = &p->parts[p->num_parts++];
        pp->piece = 'L';
        pp->k = k;
        pp->p_m[0] = T[3], pp->p_m[1] = T[7], pp->p_m[2] = T[11];
        kin_quat_from_pose(T, pp->q_wxyz);
    }
    p->tolerance_m = 1e-3;
    p->tolerance_rad = 0.0175;
    p->tolerance_line = 1;
}

/* The simulated nodes answer over the socketpair with real protocol frames. */
static int send_feedback(int fd, const sim_arm_t *arm, uint16_t counter)
{
    struct can_frame fr[UR5E_CAN_JOINT_PAIRS], g;
    if (ur5e_can_encode_arm_feedback_pos(arm->q, counter, fr) != UR5E_CAN_OK) return -1;
    ur5e_can_grip_fb_t gf = {.width_m = arm->width_m, .rotation_rad = arm->rot_rad, .force_n = 10,
                             .status = arm->status, .counter = counter};
    if (ur5e_can_encode_grip_fb(&gf, &g) != UR5E_CAN_OK) return -1;
    for (unsigned i = 0; i < UR5E_CAN_JOINT_PAIRS; i++)
        if (write(fd, &fr[i], sizeof fr[i]) != (ssize_t)sizeof fr[i]) return -1;
    if (write(fd, &g, sizeof g) != (ssize_t)sizeof g) return -1;
    if (counter == 0 || counter % 20 != 0) return 0;
    /* every 20 ticks (25 Hz at 500 Hz) the efforts: the model's gravity torques */
    static ur5e_dyn_model_t model;
    static int have_model;
    if (!have_model) {
        gripper_params_t gp;
        gripper_params_default(&gp);
        if (ur5e_dyn_model_ur5e(&model) != 0 || ur5e_dyn_add_gripper(&model, &gp) != 0) return -1;
        have_model = 1;
    }
    const double g_base[3] = {0, 0, -UR5E_GRAVITY_M_S2};
    double tau[UR5E_DOF];
    struct can_frame e[UR5E_CAN_JOINT_TRIPLES];
    ur5e_inverse_dynamics(&model, arm->q, NULL, NULL, g_base, tau);
    if (ur5e_can_encode_arm_feedback_eff(tau, counter, e) != UR5E_CAN_OK) return -1;
    for (unsigned i = 0; i < UR5E_CAN_JOINT_TRIPLES; i++)
        if (write(fd, &e[i], sizeof e[i]) != (ssize_t)sizeof e[i]) return -1;
    return 0;
}

/* Drain what the executive sent (setpoints + SYNC) and decode the setpoint. */
static int read_setpoint(int fd, exec_setpoint_t *sp)
{
    struct can_frame f;
    int n = 0;
    while (recv(fd, &f, sizeof f, MSG_DONTWAIT) == (ssize_t)sizeof f) {
        ur5e_can_msg_t m;
        if (ur5e_can_decode(&f, &m) != UR5E_CAN_OK) return -1;
        if (m.kind == UR5E_CAN_MSG_ARM_SP) {
            sp->q_rad[2 * m.u.joint_pos.pair] = m.u.joint_pos.pos_rad[0];
            sp->q_rad[2 * m.u.joint_pos.pair + 1] = m.u.joint_pos.pos_rad[1];
        } else if (m.kind == UR5E_CAN_MSG_GRIP_SP) {
            sp->grip_width_m = m.u.grip_sp.width_m;
            sp->grip_rotation_rad = m.u.grip_sp.rotation_rad;
        }
        n++;
    }
    return n;
}

int main(void)
{
    tap_begin("no heap in the loop: whole plan through exec_core, can_io, codec, supervision, histograms, LCM encoding, "
              "recorder, observations");
    plan_begin(&g_plan, HOME, 0.16);
    add_piece_at_down(&g_plan);
    plan_add_joint(&g_plan, 1, (const double(*)[UR5E_DOF])&ABOVE);
    plan_add_grip(&g_plan, 0.08, 0.0);
    plan_add_line(&g_plan, 0.05, DOWN);
    plan_add_grip(&g_plan, 0.02, 0.0);
    plan_add_event(&g_plan, WPF_SEG_PICK, 'L', 0);
    plan_add_line(&g_plan, 0.05, ABOVE);
    plan_add_joint(&g_plan, 1, (const double(*)[UR5E_DOF])&ABOVE);
    plan_add_line(&g_plan, 0.05, DOWN);
    plan_add_event(&g_plan, WPF_SEG_PLACE, 'L', 1);
    plan_add_grip(&g_plan, 0.08, 0.0);
    plan_add_line(&g_plan, 0.05, ABOVE);
    plan_add_joint(&g_plan, 1, (const double(*)[UR5E_DOF])&HOME);
    wpf_error_t err;
    const double dt = 0.002;
    CHECK(exec_core_init(&g_core, &g_plan, &g_traj, dt, &err) == 0, "init: %s", err.msg);
    const int obs_len = encode_observation(&g_plan);
    CHECK(obs_len > 0, "observation encoded");
    static verify_observation_t obs;
    int sv[2];
    CHECK(socketpair(AF_UNIX, SOCK_DGRAM, 0, sv) == 0, "socketpair");
    memset(&g_io, 0, sizeof g_io);
    g_io.fd = sv[0];
    strcpy(g_io.ifname, "socketpair");
    recorder_init(&g_rec);
    sim_arm_t arm;
    sim_arm_init(&arm, HOME, 0.005);
    arm.piece_w_m = 0.03;
    ur5e_msgs_executive_status_t st;
    ur5e_msgs_joint_state_t js;
    memset(&st, 0, sizeof st);
    memset(&js, 0, sizeof js);
    char plan_name[] = "noheap", fault_text[256] = "";
    st.plan_name = plan_name;
    st.fault_text = fault_text;

    /* Start-up (not counted: before the loop). */
    CHECK(send_feedback(sv[1], &arm, 0) == 0, "feedback");
    CHECK(can_io_poll(&g_io, 0) == 4, "start-up feedback not received");
    exec_feedback_t fb;
    can_io_take_feedback(&g_io, &fb);
    CHECK(fb.valid && exec_core_ready(&g_core, &fb) == 0 && exec_core_start(&g_core) == 0, "start: %s",
          g_core.fault_text);

    /* Positive controls: the counter sees a direct malloc and one made inside libc. */
    g_counting = 1;
    void *p = g_malloc_fn(32);
    char *d = strdup("x");
    g_counting = 0;
    long controls = g_allocs;
    free(p);
    free(d);
    CHECK(controls == 2, "counter saw %ld of the 2 control allocations", controls);
    g_allocs = 0;
    g_frees = 0;

    supervise_t sup;
    supervise_init(&sup, 1, 2000, 5000, (int64_t)(dt * 1e9), can_io_now_ns());
    sup.started = 1;
    static supervise_contact_t con;
    CHECK(supervise_contact_init(&con, &UR_MODEL_UR5E, dt) == 0, "contact monitor init");
    latency_init(&g_lat);
    long ticks = 0, sup_faults = 0;
    exec_setpoint_t sp, echoed;
    memset(&echoed, 0, sizeof echoed);
    g_counting = 1;
    for (uint16_t counter = 1; ticks < 60000 && g_core.fsm.state != FSM_DONE; counter++, ticks++) {
        if (can_io_poll(&g_io, 0) < 0) break;
        can_io_take_feedback(&g_io, &fb);
        const int64_t now_ns = can_io_now_ns();
        for (int node = (int)UR5E_CAN_NODE_ARM; node <= (int)UR5E_CAN_NODE_GRIPPER; node++)
            g_io.nodes[node] = (exec_node_t){.last_ns = now_ns, .state = UR5E_CAN_STATE_OPERATIONAL};
        sup_fault_t f;
        sup_faults += supervise_nodes(&sup, now_ns, g_io.nodes, NULL, &f);
        sup_faults += supervise_feedback(&sup, fb.fresh, 0, &f);
        if (counter % 10 == 0) {   /* 50 Hz of PIECE_OBSERVATIONS, as the sim */
            if (obs_decode(g_obs_buf, obs_len, &obs) != 0) break;
            exec_core_observe(&g_core, &obs);
        }
        /* its faults are not counted: the fake arm's efforts leave out inertia and payload */
        (void)supervise_contact(&con, &fb, g_core.held_piece, supervise_contact_judged(&g_core), &f);
        g_core.counter = counter;
        const int kind = latency_tick_kind(&g_core);
        if (exec_core_tick(&g_core, &fb, EXEC_CMD_NONE, &sp) != 0) break;
        hist_add(&g_lat.compute[kind], can_io_now_ns() - now_ns);
        if (can_io_send_setpoint(&g_io, &sp, counter) != 0 || can_io_send_sync(&g_io, counter) != 0) break;
        /* The "sim": apply what arrived on the bus, answer with feedback. */
        if (read_setpoint(sv[1], &echoed) < 5) break;
        exec_feedback_t sim_fb;
        sim_arm_step(&arm, &echoed, counter, dt, &sim_fb);
        if (send_feedback(sv[1], &arm, counter) != 0) break;
        recorder_entry_t re = {.tick = ticks, .state = (int8_t)g_core.fsm.state};
        memcpy(re.q_cmd_rad, sp.q_rad, sizeof re.q_cmd_rad);
        recorder_push(&g_rec, &re);
        st.tick_count = ticks;
        st.tracking_error_pos = g_core.tracking_pos_m;
        if (ur5e_msgs_executive_status_t_encode(g_lcm_buf, 0, (int)sizeof g_lcm_buf, &st) < 0) break;
        for (int j = 0; j < UR5E_DOF; j++) js.position_cmd[j] = sp.q_rad[j];
        if (ur5e_msgs_joint_state_t_encode(g_lcm_buf, 0, (int)sizeof g_lcm_buf, &js) < 0) break;
    }
    g_counting = 0;
    CHECK(g_core.fsm.state == FSM_DONE, "plan did not finish over the socketpair: %s after %ld ticks (%s)",
          fsm_state_name(g_core.fsm.state), ticks, g_core.fault_text);
    CHECK(ticks > 1000, "only %ld ticks", ticks);
    CHECK(sup_faults == 0 && g_lat.compute[TICK_KIND_LINE].n > 0, "supervision faults %ld, line ticks timed %lld",
          sup_faults, (long long)g_lat.compute[TICK_KIND_LINE].n);
    CHECK(g_allocs == 0 && g_frees == 0, "%ld allocations and %ld frees in %ld ticks", g_allocs, g_frees, ticks);
    CHECK(g_core.obs.picks_corrected == 1 && g_core.obs.places_corrected == 1 && g_core.obs.inhand_missed == 0,
          "observations: picks corrected %ld, places %ld, in-hand missed %ld", g_core.obs.picks_corrected,
          g_core.obs.places_corrected, g_core.obs.inhand_missed);
    CHECK(con.samples > 0, "the contact monitor judged no effort sample");
    CHECK(g_io.rx_rejected == 0 && g_io.tx_frames == 5 * ticks, "rx rejected %lld, tx %lld",
          (long long)g_io.rx_rejected, (long long)g_io.tx_frames);
    printf("# %ld ticks, %ld allocations, %ld frees, %lld frames sent, %lld received\n", ticks, g_allocs, g_frees,
           (long long)g_io.tx_frames, (long long)g_io.rx_frames);
    tap_end();

    /* The fault path: raising a fault and the hold ticks run in the loop; the
     * flight recorder dump runs after it (run.c), and allocates nothing either. */
    tap_begin("no heap on the fault path: fault, hold ticks, flight recorder dump");
    char path[] = "/tmp/exec_noheap_recorder_XXXXXX";
    int tfd = mkstemp(path);
    CHECK(tfd >= 0, "mkstemp");
    if (tfd >= 0) close(tfd);
    CHECK(exec_core_init(&g_core, &g_plan, &g_traj, dt, &err) == 0, "init");
    sim_arm_init(&arm, HOME, 0.005);
    sim_arm_feedback(&arm, &fb);
    CHECK(exec_core_ready(&g_core, &fb) == 0 && exec_core_start(&g_core) == 0, "start");
    g_allocs = 0;
    g_frees = 0;
    g_counting = 1;
    int dumped = -1;
    for (long t = 1; t < 600; t++) {
        exec_cmd_t cmd = t == 300 ? EXEC_CMD_ABORT : EXEC_CMD_NONE;
        if (exec_core_tick(&g_core, &fb, cmd, &sp) != 0) break;
        sim_arm_step(&arm, &sp, (uint16_t)t, dt, &fb);
        if (g_core.fault_new) {
            g_core.fault_new = 0;
            dumped = recorder_dump(&g_rec, path, g_core.fault_text);
        }
    }
    g_counting = 0;
    CHECK(g_core.fsm.state == FSM_FAULT && dumped == 0, "state %s, dump %d", fsm_state_name(g_core.fsm.state), dumped);
    CHECK(g_allocs == 0 && g_frees == 0, "%ld allocations and %ld frees on the fault path", g_allocs, g_frees);
    FILE *f = fopen(path, "r");
    int lines = 0;
    char buf[1024];
    while (f && fgets(buf, sizeof buf, f)) lines++;
    if (f) fclose(f);
    CHECK(lines == g_rec.count + 3, "dump has %d lines for %d entries", lines, g_rec.count);
    unlink(path);
    close(sv[0]);
    close(sv[1]);
    tap_end();
    return tap_done();
}
#endif
