// The sim's two CAN nodes (ARM, node 2; GRIPPER, node 3) as protocol logic
// over a World: frames in, frames out, no socket. The SocketCAN layer
// (sim_can.hpp) moves the frames; tests can feed frames directly.
// Protocol: msgs/CAN_PROTOCOL.md; frame layout only through the codec in
// msgs/can/ur5e_can.h.
#pragma once

#include <linux/can.h>

#include <array>
#include <atomic>
#include <cstdint>

#include "sim_grip_status.hpp"
#include "sim_world.hpp"

extern "C" {
#include "can/ur5e_can.h"
}

// Frames heartbeat_frames writes at most: two heartbeats and the arm's model report.
#define SIM_NODE_HB_FRAMES_MAX 3

namespace sim {

// Where the node's outgoing frames go. send returns 0 or a negative errno.
class FrameSink {
public:
    virtual ~FrameSink() = default;
    virtual int send(const struct can_frame &frame) = 0;
};

// Called after every tick of physics (telemetry).
class TickHook {
public:
    virtual ~TickHook() = default;
    virtual void after_tick() = 0;
};

struct NodeParams {
    int rate_hz = 500;                   // executive tick rate [Hz]; 1000 / rate physics steps per tick
    bool lockstep = false;               // one tick of physics per SYNC (else wall-clock paced)
    double setpoint_timeout_s = 0.050;   // real time: no SYNC this long while OPERATIONAL -> HOLD [s]
    double heartbeat_period_s = 1.0 / UR5E_CAN_HEARTBEAT_RATE_HZ;             // own heartbeats [s]
    double heartbeat_timeout_s = UR5E_CAN_HEARTBEAT_TIMEOUT_MS / 1000.0;       // executive lost [s]
    double aux_period_s = 1.0 / UR5E_CAN_AUX_RATE_HZ;  // VEL/EFF frames every this much sim time [s]
    bool emcy_on_contact = false;        // send EMCY COLLISION on each unplanned contact
    double hold_decel_rad_s2 = UR5E_JOINT_ACC_LIMIT_RAD_S2;  // HOLD decelerates the arm at this [rad/s^2]
    GripStatusParams grip;               // MOVING / REACHED / STALLED criteria (sim_grip_status.hpp)
    double initial_grip_width_m = -1;    // gripper command before any setpoint; < 0: width_max
};

// Counters for the report and the LCM status.
struct NodeCounters {
    long long rx_frames = 0;        // frames handed to on_frame
    long long rx_rejected = 0;      // rejected by the codec (unknown ID, DLC, type, value)
    long long rx_ignored = 0;       // valid protocol frames not addressed to the sim (e.g. other feedback)
    long long sync_count = 0;       // SYNC frames received
    long long stale_setpoints = 0;  // setpoint frames whose counter was not the SYNC's
    long long duplicate_syncs = 0;  // SYNC copies (the counter of the last one) ignored
    long long missing_setpoints = 0;// SYNCs at which a setpoint frame was missing (OPERATIONAL)
    long long tx_frames = 0;        // frames sent
    long long tx_errors = 0;        // sends that failed
    long long encode_errors = 0;    // values the codec refused (out of range, not finite)
    long long ticks = 0;            // ticks of physics run
    long long emcy_sent = 0;        // emergency frames sent
};

class Node {
public:
    // The world must outlive the node. Throws std::runtime_error when the
    // rate does not divide the physics rate.
    Node(World &world, const NodeParams &params, double wall_now_s);

    // One received frame at wall time now.
    void on_frame(const struct can_frame &frame, double wall_now_s, FrameSink &out);
    // Real time: one physics step (call at 1/step_s on the wall clock);
    // feedback goes out every steps_per_tick steps. step_due_wall_s is the
    // wall time the step is due at (its slot on the 1 kHz grid), not the time
    // it happens to run: after the sim was descheduled it catches up in a
    // burst, and each step of the burst follows the setpoints of its own slot.
    void realtime_step(double step_due_wall_s, FrameSink &out);
    // Wall-clock duties (both modes): heartbeats, executive heartbeat loss,
    // setpoint timeout. Call often (at least every few ms).
    void poll(double wall_now_s, FrameSink &out);
    // Heartbeats from another thread (the program's heartbeat thread, so a
    // long physics tick never delays them): after this, poll() sends none.
    void set_heartbeats_external() { hb_external_ = true; }
    // Thread-safe: the two heartbeat frames (arm, gripper) with the nodes'
    // current states, and while the arm is READY its model report (an
    // EMCY_ARM NO_ERROR, detail = ur_model_t code); advances the sequence
    // numbers. Returns the number of frames (2 or 3) or -1.
    int heartbeat_frames(struct can_frame out[SIM_NODE_HB_FRAMES_MAX]);
    // The socket reported frames lost to a full receive queue.
    void rx_overrun(uint32_t dropped_total, FrameSink &out);

    // The executive's heartbeat went back to READY after OPERATIONAL
    // (its DONE state): the plan has ended.
    bool end_of_plan() const { return end_of_plan_; }
    // Wall time of the next heartbeat or timeout check [s].
    double next_deadline_s() const;
    int steps_per_tick() const { return steps_per_tick_; }
    uint8_t arm_state() const { return state_[0]; }
    uint8_t gripper_state() const { return state_[1]; }
    void set_heartbeat_timeout_s(double s) { p_.heartbeat_timeout_s = s; }
    const NodeCounters &counters() const { return c_; }
    int last_sync_counter() const { return last_sync_; }
    long long sync_unwrapped() const { return sync_unwrapped_; }  // SYNC counter without wrapping, -1 before any
    void set_tick_hook(TickHook *h) { hook_ = h; }
    int executive_state() const { return exec_state_; }
    bool executive_lost() const { return exec_lost_; }
    double executive_lost_at_s() const { return exec_lost_at_s_; }  // wall time [s]
    // Commanded state now (after latching) for telemetry.
    const std::array<double, UR5E_DOF> &q_cmd() const { return sp_cur_; }
    const std::array<double, UR5E_DOF> &qd_cmd() const { return qd_cmd_; }
    double grip_width_cmd() const { return grip_width_cmd_; }
    double grip_rot_cmd() const { return grip_rot_cmd_; }
    double grip_force_cmd() const { return grip_force_cmd_; }
    uint8_t grip_status() const { return grip_status_; }

private:
    enum { ARM = 0, GRIP = 1 };
    struct ArmSlot {                  // latest ARM_SP_x frame
        bool valid = false;
        double pos_rad[2] = {0, 0};
        uint16_t counter = 0;
    };
    struct GripSlot {
        bool valid = false;
        ur5e_can_grip_sp_t sp{};
    };

    void handle_sync(uint16_t n, double wall_now_s, FrameSink &out);
    void latch(uint16_t n);
    void apply_to_world();
    void run_tick(FrameSink &out);
    void hold_update();
    void send_feedback(uint16_t counter, bool aux, FrameSink &out);
    void send(const struct can_frame &f, FrameSink &out);
    void send_emcy(int node, uint16_t code, uint16_t detail, FrameSink &out);
    void set_state(int node, uint8_t s);
    void enter_hold(int node, uint8_t s);
    void update_grip_status();
    void ref_reset();
    void ref_store(long long n, const std::array<double, UR5E_DOF> &q);
    void ref_arrival(double wall_s);
    void ref_advance(double wall_s);
    bool ref_at(double wall_s, double q[UR5E_DOF], double qd[UR5E_DOF]);

    World &w_;
    NodeParams p_;
    int steps_per_tick_ = 2;
    double tick_s_ = 0.002;

    std::array<uint8_t, 2> state_{{UR5E_CAN_STATE_BOOT, UR5E_CAN_STATE_BOOT}};
    std::array<std::atomic<uint8_t>, 2> state_shared_{};  // copy of state_ for the heartbeat thread
    std::array<uint8_t, 2> hb_seq_{{0, 0}};               // used by one thread only
    std::atomic<long long> rejected_shared_{0};           // copy of c_.rx_rejected
    bool hb_external_ = false;
    double next_hb_s_ = 0;

    // Executive as seen from here.
    bool exec_seen_ = false;          // a heartbeat from it arrived
    bool exec_lost_ = false;          // its heartbeat timed out (until the next one)
    bool exec_was_operational_ = false;
    bool end_of_plan_ = false;
    int exec_state_ = -1;
    double exec_hb_wall_s_ = 0;       // wall time of its last heartbeat [s]
    double exec_lost_at_s_ = 0;       // wall time its loss was detected [s]

    // Setpoints.
    std::array<ArmSlot, UR5E_CAN_JOINT_PAIRS> arm_slot_{};
    GripSlot grip_slot_{};
    std::array<double, UR5E_DOF> sp_prev_{}, sp_cur_{};  // setpoints of the last two ticks [rad]
    std::array<double, UR5E_DOF> qd_cmd_{};              // feedforward applied [rad/s]
    double grip_width_cmd_ = 0, grip_rot_cmd_ = 0, grip_rot_prev_ = 0, grip_force_cmd_ = 0;
    int last_sync_ = -1;              // counter of the last SYNC, -1 before any
    long long sync_unwrapped_ = -1;   // the same, unwrapped
    double last_sync_wall_s_ = 0;     // wall time of the last SYNC [s]
    bool sync_since_step_ = false;    // real time: a SYNC arrived since the last physics step
    bool setpoint_timeout_sent_ = false;
    long realtime_steps_ = 0;         // real time: physics steps since start

    // Real time: the arm's reference is played back on the executive's own
    // timeline, not restarted at each SYNC's arrival. Setpoint n is due at
    // wall time ref_offset_s_ + (n + 1) * tick (the lockstep timing: the
    // servo runs from setpoint n-1 towards n during the tick after SYNC n).
    // The offset follows the earliest arrival (wall time of SYNC n minus
    // n * tick: the executive's clock grid plus the least delay) of the last
    // REF_LATE_WINDOW SYNCs through a critically damped filter, so that a
    // new grid (the executive restarts its schedule after a missed deadline)
    // is taken up smoothly. Arrival jitter of a physics step, or a burst of
    // SYNCs after the sim was descheduled, then no longer makes the reference
    // jump by qd * jitter (2.9 mrad at 2.9 rad/s), which the stiff servo
    // turned into one-step joint accelerations of 150-370 rad/s^2 and a held
    // piece slipping.
    // Setpoints kept [ticks]: more than a catch-up burst spans (the main loop
    // skips ahead beyond 0.1 s of lag: 100 ticks at 1 kHz).
    static constexpr int REF_RING = 128;
    static constexpr int REF_LATE_WINDOW = 32;            // arrivals the earliest one is taken from [SYNCs]
    static constexpr double REF_OFFSET_OMEGA_1_S = 20.0;  // offset filter natural frequency [rad/s]
    // A step that ran this far past the newest setpoint's slot means the
    // executive was late: it restarts its schedule from then on (no burst),
    // so the arrivals before are dropped from the window. [ticks]
    static constexpr double REF_GAP_TICKS = 0.75;
    struct RefEntry {
        long long n = -1;                             // unwrapped counter, -1 = empty
        std::array<double, UR5E_DOF> q_rad{};         // latched setpoint [rad]
    };
    std::array<RefEntry, REF_RING> ref_{};
    long long ref_newest_ = -1;       // newest counter stored, -1 = none since START
    std::array<double, REF_LATE_WINDOW> ref_late_{};  // recent arrival offsets (wall - n * tick) [s]
    long long ref_late_count_ = 0;    // arrival offsets recorded since START
    long long ref_late_fill_ = 0;     // ... of them in the window since the last gap
    bool ref_gap_ = false;            // a step ran REF_GAP_TICKS past the newest setpoint since the last SYNC
    double ref_offset_target_s_ = 0;  // earliest arrival offset in the window [s]
    double ref_offset_s_ = 0;         // filtered offset the reference uses [s]
    double ref_offset_rate_ = 0;      // its rate [s/s]
    double ref_filter_wall_s_ = 0;    // wall time the filter was last advanced to [s]

    // HOLD: decelerating setpoint.
    bool holding_ = true;
    std::array<double, UR5E_DOF> hold_q_{}, hold_qd_{};

    // Gripper status.
    uint8_t grip_status_ = 0;
    GripStatus grip_status_calc_;
    // EFF frames carry the mean torque since the previous one.
    double eff_t_prev_s_ = 0;                       // sim time of the last EFF sample [s]
    std::array<double, UR5E_DOF> eff_int_prev_{};   // torque integral then [N m s]

    uint32_t last_overrun_total_ = 0;
    long last_contacts_reported_ = 0;
    NodeCounters c_;
    TickHook *hook_ = nullptr;
};

}  // namespace sim
