// The sim's CAN node logic without a bus: frames made with the protocol
// codec go in, the frames the nodes send are decoded with the same codec.
// Checks the lockstep contract (one tick of physics per SYNC, feedback with
// the SYNC's counter, VEL/EFF every 40 ms), setpoint following through the
// bus resolution, stale and bad frames, NMT states, heartbeats, the end of
// the plan, the executive's heartbeat loss and the real-time setpoint timeout.
#include <cmath>
#include <cstdio>
#include <vector>

#include "sim/sim_node.hpp"
#include "sim/sim_world.hpp"
#include "sim_test_frames.hpp"
#include "sim_test_scene.hpp"
#include "tap.h"

using simtest::exec_hb;
using simtest::nmt;
using simtest::sync_frame;

struct Capture : sim::FrameSink {
    std::vector<struct can_frame> frames;
    int send(const struct can_frame &f) override
    {
        frames.push_back(f);
        return 0;
    }
    std::vector<ur5e_can_msg_t> decoded(int *bad = nullptr) const
    {
        std::vector<ur5e_can_msg_t> out;
        for (const auto &f : frames) {
            ur5e_can_msg_t m;
            if (ur5e_can_decode(&f, &m) == UR5E_CAN_OK)
                out.push_back(m);
            else if (bad)
                (*bad)++;
        }
        return out;
    }
    int count(canid_t id) const
    {
        int n = 0;
        for (const auto &f : frames) n += f.can_id == id;
        return n;
    }
    void clear() { frames.clear(); }
};

// One executive tick: setpoints with counter n, then SYNC n.
static void exec_tick(sim::Node &node, Capture &out, const double q[UR5E_DOF], double width, double rot, uint16_t n,
                      double wall)
{
    struct can_frame sp[UR5E_CAN_JOINT_PAIRS];
    ur5e_can_encode_arm_setpoint(q, n, sp);
    for (auto &f : sp) node.on_frame(f, wall, out);
    ur5e_can_grip_sp_t g{width, rot, 20.0, n};
    struct can_frame gf;
    ur5e_can_encode_grip_sp(&g, &gf);
    node.on_frame(gf, wall, out);
    const struct can_frame s = sync_frame(n);
    node.on_frame(s, wall, out);
}

static scene::Scene test_scene()
{
    return simtest::make_scene(simtest::piece_yaml('V', 0.4, 0.4, 0.015, 0, 0.4, 0.4, 0.015, 0));
}

static void lockstep_case()
{
    tap_begin("lockstep: one tick per SYNC, feedback with its counter, setpoints followed");
    const scene::Scene sc = test_scene();
    sim::World w(sc, sim::WorldParams(), 0.06);
    sim::NodeParams np;
    np.rate_hz = 500;
    np.lockstep = true;
    double wall = 100.0;
    sim::Node node(w, np, wall);
    Capture out;
    node.poll(wall, out);
    // Boot: both nodes announce READY.
    int hb_ready = 0;
    for (const auto &m : out.decoded())
        if (m.kind == UR5E_CAN_MSG_HEARTBEAT && m.u.heartbeat.state == UR5E_CAN_STATE_READY) hb_ready++;
    CHECK(hb_ready == 2, "%d READY heartbeats at boot", hb_ready);
    out.clear();
    node.on_frame(exec_hb(UR5E_CAN_STATE_READY, 0), wall, out);
    node.on_frame(nmt(UR5E_CAN_NMT_START, UR5E_CAN_NODE_ALL), wall, out);
    CHECK(node.arm_state() == UR5E_CAN_STATE_OPERATIONAL && node.gripper_state() == UR5E_CAN_STATE_OPERATIONAL,
          "states after NMT START: arm %u gripper %u", node.arm_state(), node.gripper_state());
    node.on_frame(exec_hb(UR5E_CAN_STATE_OPERATIONAL, 1), wall, out);

    // 0.4 s of ticks: joint 1 ramps at 0.5 rad/s, the gripper closes to 0.04.
    double q[UR5E_DOF];
    for (int i = 0; i < UR5E_DOF; i++) q[i] = sc.home[i];
    const int ticks = 200;
    const double tick = 0.002;
    int bad_steps = 0, bad_counter = 0, fb_sets = 0, aux_sets = 0;
    double worst = 0;
    uint16_t n = 65500;  // wraps during the run
    for (int k = 0; k < ticks; k++) {
        q[0] = sc.home[0] + 0.5 * tick * (k + 1);
        const long steps0 = w.stats().steps;
        out.clear();
        exec_tick(node, out, q, 0.04, 0.0, n, wall);
        if (w.stats().steps - steps0 != 2) bad_steps++;
        int pos = 0, grip = 0, vel = 0, eff = 0;
        double fbq[UR5E_DOF] = {0};
        for (const auto &m : out.decoded()) {
            uint16_t c = 0;
            if (m.kind == UR5E_CAN_MSG_ARM_FB_POS) {
                pos++;
                c = m.u.joint_pos.counter;
                fbq[2 * m.u.joint_pos.pair] = m.u.joint_pos.pos_rad[0];
                fbq[2 * m.u.joint_pos.pair + 1] = m.u.joint_pos.pos_rad[1];
            } else if (m.kind == UR5E_CAN_MSG_GRIP_FB) {
                grip++;
                c = m.u.grip_fb.counter;
            } else if (m.kind == UR5E_CAN_MSG_ARM_FB_VEL) {
                vel++;
                c = m.u.joint_vel.counter;
            } else if (m.kind == UR5E_CAN_MSG_ARM_FB_EFF) {
                eff++;
                c = m.u.joint_eff.counter;
            } else {
                continue;
            }
            if (c != n) bad_counter++;
        }
        if (pos == 3 && grip == 1) fb_sets++;
        if (vel == 2 && eff == 2) aux_sets++;
        // The setpoint of tick n is reached at the end of tick n.
        if (k > 25) worst = std::max(worst, std::fabs(fbq[0] - q[0]));
        n++;
        wall += 0.0001;  // lockstep: the wall clock hardly moves
    }
    CHECK(bad_steps == 0, "%d SYNCs did not advance exactly 2 physics steps", bad_steps);
    CHECK(fb_sets == ticks, "%d complete feedback sets for %d SYNCs", fb_sets, ticks);
    CHECK(bad_counter == 0, "%d feedback frames with another counter", bad_counter);
    // 0.4 s of sim time crosses a multiple of 40 ms 10 times.
    CHECK(aux_sets == 10, "%d VEL/EFF sets in 0.4 s, expected 10", aux_sets);
    CHECK(worst < 2e-4, "joint 1 feedback %.3g rad from the setpoint of its tick", worst);
    CHECK(std::fabs(w.gripper().width_m - 0.04) < 1e-3, "gripper at %.4f m, commanded 0.04", w.gripper().width_m);
    CHECK(node.counters().stale_setpoints == 0 && node.counters().missing_setpoints == 0,
          "stale %lld missing %lld", node.counters().stale_setpoints, node.counters().missing_setpoints);

    // A stale setpoint (previous counter) is ignored and counted; the joint holds.
    const double q0_before = node.q_cmd()[0];
    {
        double qs[UR5E_DOF];
        for (int i = 0; i < UR5E_DOF; i++) qs[i] = q[i];
        qs[0] += 0.3;
        struct can_frame sp[UR5E_CAN_JOINT_PAIRS];
        ur5e_can_encode_arm_setpoint(qs, (uint16_t)(n - 1), sp);
        node.on_frame(sp[0], wall, out);
        node.on_frame(sync_frame(n), wall, out);
        n++;
    }
    CHECK(node.counters().stale_setpoints == 1, "stale setpoints %lld, expected 1", node.counters().stale_setpoints);
    CHECK(node.q_cmd()[0] == q0_before, "a stale setpoint moved joint 1 (%.6f -> %.6f)", q0_before, node.q_cmd()[0]);

    // A copy of the last SYNC (a duplicating gateway) is no tick: no physics,
    // no feedback, the commanded rate kept; counted.
    {
        const long steps_dup = w.stats().steps;
        double qd_before[UR5E_DOF];
        for (int i = 0; i < UR5E_DOF; i++) qd_before[i] = node.qd_cmd()[i];
        out.clear();
        node.on_frame(sync_frame((uint16_t)(n - 1)), wall, out);
        int fb = 0;
        for (const auto &m : out.decoded()) fb += m.kind == UR5E_CAN_MSG_ARM_FB_POS;
        CHECK(w.stats().steps == steps_dup, "a copied SYNC ran %ld physics steps", w.stats().steps - steps_dup);
        CHECK(fb == 0, "a copied SYNC was answered with %d position frames", fb);
        CHECK(node.counters().duplicate_syncs == 1, "duplicate SYNCs %lld, expected 1", node.counters().duplicate_syncs);
        int changed = 0;
        for (int i = 0; i < UR5E_DOF; i++) changed += node.qd_cmd()[i] != qd_before[i];
        CHECK(changed == 0, "a copied SYNC changed %d joints' commanded rate", changed);
    }

    // Bad frames: counted, nothing else.
    const long steps_before = w.stats().steps;
    struct can_frame bad = sync_frame(n);
    bad.can_dlc = 3;  // wrong DLC
    node.on_frame(bad, wall, out);
    struct can_frame unk = sync_frame(n);
    unk.can_id = 0x123;  // not in the protocol
    node.on_frame(unk, wall, out);
    struct can_frame ext = sync_frame(n);
    ext.can_id |= CAN_EFF_FLAG;
    node.on_frame(ext, wall, out);
    CHECK(node.counters().rx_rejected == 3, "rejected %lld, expected 3", node.counters().rx_rejected);
    CHECK(w.stats().steps == steps_before, "a rejected frame advanced the physics");
    out.clear();
    node.poll(wall + 1.0, out);  // heartbeat due
    int hb_rej = -1;
    for (const auto &m : out.decoded())
        if (m.kind == UR5E_CAN_MSG_HEARTBEAT && m.u.heartbeat.node_id == UR5E_CAN_NODE_ARM) hb_rej = m.u.heartbeat.rx_rejected;
    CHECK(hb_rej == 3, "arm heartbeat reports %d rejected frames", hb_rej);

    // End of the plan: the executive's heartbeat back to READY after OPERATIONAL.
    CHECK(!node.end_of_plan(), "end of plan before it ended");
    node.on_frame(exec_hb(UR5E_CAN_STATE_READY, 2), wall + 1.0, out);
    CHECK(node.end_of_plan(), "READY heartbeat after OPERATIONAL not taken as the end of the plan");
    printf("# lockstep: %d ticks, %d feedback sets, %d aux sets, joint 1 within %.2g rad of its setpoint\n", ticks,
           fb_sets, aux_sets, worst);
    tap_end();
}

static void heartbeat_loss_case()
{
    tap_begin("executive heartbeat lost: both nodes HOLD and send EMCY 0x8130");
    const scene::Scene sc = test_scene();
    sim::World w(sc, sim::WorldParams(), 0.06);
    sim::NodeParams np;
    np.lockstep = true;
    double wall = 5.0;
    sim::Node node(w, np, wall);
    Capture out;
    node.on_frame(exec_hb(UR5E_CAN_STATE_READY, 0), wall, out);
    node.on_frame(nmt(UR5E_CAN_NMT_START, UR5E_CAN_NODE_ALL), wall, out);
    node.poll(wall + 0.2, out);
    CHECK(node.arm_state() == UR5E_CAN_STATE_OPERATIONAL, "arm not OPERATIONAL before the loss");
    out.clear();
    node.poll(wall + 0.36, out);  // 360 ms > 350 ms without a heartbeat
    int emcy = 0;
    for (const auto &m : out.decoded())
        if (m.kind == UR5E_CAN_MSG_EMCY && m.u.emcy.error_code == UR5E_CAN_EMCY_HEARTBEAT_LOSS &&
            m.u.emcy.detail == UR5E_CAN_NODE_EXECUTIVE && m.u.emcy.node_state == UR5E_CAN_STATE_HOLD)
            emcy++;
    CHECK(emcy == 2, "%d HEARTBEAT_LOSS emergencies, expected 2 (arm, gripper)", emcy);
    CHECK(node.arm_state() == UR5E_CAN_STATE_HOLD && node.gripper_state() == UR5E_CAN_STATE_HOLD,
          "states arm %u gripper %u", node.arm_state(), node.gripper_state());
    CHECK(node.executive_lost(), "loss not reported");
    tap_end();
}

static void realtime_timeout_case()
{
    tap_begin("real time: no SYNC for 50 ms while OPERATIONAL -> HOLD, EMCY 0x8250; feedback each tick");
    const scene::Scene sc = test_scene();
    sim::World w(sc, sim::WorldParams(), 0.06);
    sim::NodeParams np;
    np.lockstep = false;
    double wall = 1.0;
    sim::Node node(w, np, wall);
    Capture out;
    node.on_frame(nmt(UR5E_CAN_NMT_START, UR5E_CAN_NODE_ALL), wall, out);
    out.clear();
    int timeout_emcy = 0, fb_pos_a = 0;
    double t_timeout = -1;
    for (int k = 0; k < 100; k++) {  // 100 ms of 1 kHz physics, no SYNC
        wall += 0.001;
        node.realtime_step(wall, out);
        node.poll(wall, out);
        for (const auto &m : out.decoded())
            if (m.kind == UR5E_CAN_MSG_EMCY && m.u.emcy.error_code == UR5E_CAN_EMCY_SETPOINT_TIMEOUT) {
                timeout_emcy++;
                if (t_timeout < 0) t_timeout = wall - 1.0;
            }
        fb_pos_a += out.count(UR5E_CAN_ID_ARM_FB_POS_A);
        out.clear();
    }
    CHECK(timeout_emcy == 2, "%d SETPOINT_TIMEOUT emergencies, expected 2", timeout_emcy);
    CHECK(t_timeout > 0.05 && t_timeout < 0.053, "timeout after %.4f s, expected just over 0.050", t_timeout);
    CHECK(node.arm_state() == UR5E_CAN_STATE_HOLD, "arm state %u, expected HOLD", node.arm_state());
    CHECK(node.counters().ticks == 50, "%lld ticks in 100 physics steps at 500 Hz", node.counters().ticks);
    CHECK(fb_pos_a == 50, "%d ARM_FB_POS_A frames in 50 ticks", fb_pos_a);
    CHECK(w.stats().steps == 100, "%ld physics steps", w.stats().steps);
    tap_end();
}

int main()
{
    lockstep_case();
    heartbeat_loss_case();
    realtime_timeout_case();
    return tap_done();
}
