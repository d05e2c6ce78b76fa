#include "sim_node.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sim {

static const uint8_t NODE_ID[2] = {UR5E_CAN_NODE_ARM, UR5E_CAN_NODE_GRIPPER};

Node::Node(World &world, const NodeParams &params, double wall_now_s) : w_(world), p_(params)
{
    const double steps = 1.0 / (p_.rate_hz * w_.params().step_s);
    steps_per_tick_ = (int)std::lround(steps);
    if (p_.rate_hz <= 0 || steps_per_tick_ < 1 || std::fabs(steps - steps_per_tick_) > 1e-9)
        throw std::runtime_error("sim: --rate " + std::to_string(p_.rate_hz) +
                                 " Hz does not divide the physics rate (1 / step_s)");
    tick_s_ = steps_per_tick_ * w_.params().step_s;
    grip_status_calc_.configure(p_.grip, tick_s_);
    for (int i = 0; i < UR5E_DOF; i++) {
        sp_prev_[i] = sp_cur_[i] = hold_q_[i] = w_.arm().q_rad[i];
        hold_qd_[i] = qd_cmd_[i] = 0;
    }
    holding_ = true;
    const gripper_params_t &gp = w_.scene().gripper;
    grip_width_cmd_ = p_.initial_grip_width_m < 0 ? gp.width_max_m : std::min(p_.initial_grip_width_m, gp.width_max_m);
    grip_rot_cmd_ = grip_rot_prev_ = 0;
    grip_force_cmd_ = w_.params().finger_force_n;
    w_.set_gripper_setpoint(grip_width_cmd_, 0, 0, grip_force_cmd_);
    // Boot is instantaneous: both nodes come up READY and announce it.
    set_state(ARM, UR5E_CAN_STATE_READY);
    set_state(GRIP, UR5E_CAN_STATE_READY);
    next_hb_s_ = wall_now_s;
    last_sync_wall_s_ = wall_now_s;
}

// ---------------------------------------------------------------- output
void Node::send(const struct can_frame &f, FrameSink &out)
{
    if (out.send(f) == 0)
        c_.tx_frames++;
    else
        c_.tx_errors++;
}

void Node::send_emcy(int node, uint16_t code, uint16_t detail, FrameSink &out)
{
    ur5e_can_emcy_t e{};
    e.node_id = NODE_ID[node];
    e.error_code = code;
    e.node_state = state_[node];
    e.error_register = 0;
    e.counter = (uint16_t)(last_sync_ < 0 ? 0 : last_sync_);
    e.detail = detail;
    struct can_frame f;
    if (ur5e_can_encode_emcy(&e, &f) != UR5E_CAN_OK) {
        c_.encode_errors++;
        return;
    }
    send(f, out);
    c_.emcy_sent++;
}

void Node::send_feedback(uint16_t counter, bool aux, FrameSink &out)
{
    const ArmState &a = w_.arm();
    struct can_frame fr[UR5E_CAN_JOINT_PAIRS];
    if (ur5e_can_encode_arm_feedback_pos(a.q_rad.data(), counter, fr) == UR5E_CAN_OK) {
        for (unsigned k = 0; k < UR5E_CAN_JOINT_PAIRS; k++) send(fr[k], out);
    } else {
        c_.encode_errors++;
    }
    const GripperState &g = w_.gripper();
    ur5e_can_grip_fb_t gf{};
    gf.width_m = std::max(0.0, g.width_m);
    gf.rotation_rad = g.rot_rad;
    gf.force_n = std::min(255.0, std::max(0.0, g.force_n));
    gf.status = grip_status_;
    gf.counter = counter;
    struct can_frame f;
    if (ur5e_can_encode_grip_fb(&gf, &f) == UR5E_CAN_OK)
        send(f, out);
    else
        c_.encode_errors++;
    if (!aux) return;
    struct can_frame f3[UR5E_CAN_JOINT_TRIPLES];
    if (ur5e_can_encode_arm_feedback_vel(a.qd_rad_s.data(), counter, f3) == UR5E_CAN_OK) {
        for (unsigned k = 0; k < UR5E_CAN_JOINT_TRIPLES; k++) send(f3[k], out);
    } else {
        c_.encode_errors++;
    }
    // EFF: the mean motor torque since the last EFF sample (CAN_PROTOCOL.md).
    double eff[UR5E_DOF];
    const double span_s = w_.time_s() - eff_t_prev_s_;
    for (int i = 0; i < UR5E_DOF; i++) {
        eff[i] = span_s > 0 ? (a.torque_int_n_m_s[i] - eff_int_prev_[i]) / span_s : a.torque_n_m[i];
        eff_int_prev_[i] = a.torque_int_n_m_s[i];
    }
    eff_t_prev_s_ = w_.time_s();
    if (ur5e_can_encode_arm_feedback_eff(eff, counter, f3) == UR5E_CAN_OK) {
        for (unsigned k = 0; k < UR5E_CAN_JOINT_TRIPLES; k++) send(f3[k], out);
    } else {
        c_.encode_errors++;
    }
}

// ---------------------------------------------------------------- states
void Node::set_state(int node, uint8_t s)
{
    state_[node] = s;
    state_shared_[node].store(s);
}

int Node::heartbeat_frames(struct can_frame out[SIM_NODE_HB_FRAMES_MAX])
{
    for (int node = 0; node < 2; node++) {
        ur5e_can_heartbeat_t hb{};
        hb.node_id = NODE_ID[node];
        hb.state = state_shared_[node].load();
        hb.seq = hb_seq_[node]++;
        hb.rx_rejected = (uint16_t)std::min<long long>(rejected_shared_.load(), 0xFFFF);
        if (ur5e_can_encode_heartbeat(&hb, &out[node]) != UR5E_CAN_OK) return -1;
    }
    // The arm's model report (CAN_PROTOCOL.md section 5): while READY, an
    // EMCY_ARM NO_ERROR after each heartbeat, detail = the model's code.
    const uint8_t arm_state = state_shared_[ARM].load();
    if (arm_state != UR5E_CAN_STATE_READY) return 2;
    ur5e_can_emcy_t id{};
    id.node_id = UR5E_CAN_NODE_ARM;
    id.error_code = UR5E_CAN_EMCY_NO_ERROR;
    id.node_state = arm_state;
    id.detail = (uint16_t)w_.scene().arm->code;
    if (ur5e_can_encode_emcy(&id, &out[2]) != UR5E_CAN_OK) return -1;
    return 3;
}

void Node::enter_hold(int node, uint8_t s)
{
    if (node == ARM && !holding_) {
        // Hold from where the arm is, decelerating from its current rate.
        for (int i = 0; i < UR5E_DOF; i++) {
            hold_q_[i] = w_.arm().q_rad[i];
            const double v_max = w_.scene().arm->qd_max_rad_s[i];
            hold_qd_[i] = std::max(-v_max, std::min(v_max, w_.arm().qd_rad_s[i]));
        }
        holding_ = true;
    }
    // The gripper keeps its last width, rotation and force: a held piece stays held.
    set_state(node, s);
}

void Node::hold_update()
{
    const double dv = p_.hold_decel_rad_s2 * tick_s_;
    for (int i = 0; i < UR5E_DOF; i++) {
        const double v = hold_qd_[i];
        const double v1 = std::fabs(v) <= dv ? 0.0 : v - std::copysign(dv, v);
        hold_q_[i] += 0.5 * (v + v1) * tick_s_;
        hold_qd_[i] = v1;
    }
    w_.set_arm_setpoint(hold_q_.data(), hold_qd_.data());
    sp_prev_ = sp_cur_ = hold_q_;
    qd_cmd_ = hold_qd_;
}

// ---------------------------------------------------------------- setpoints
void Node::latch(uint16_t n)
{
    const bool arm_op = state_[ARM] == UR5E_CAN_STATE_OPERATIONAL;
    const bool grip_op = state_[GRIP] == UR5E_CAN_STATE_OPERATIONAL;
    if (arm_op) sp_prev_ = sp_cur_;
    for (unsigned k = 0; k < UR5E_CAN_JOINT_PAIRS; k++) {
        ArmSlot &s = arm_slot_[k];
        const bool fresh = s.valid && s.counter == n;
        if (s.valid && !fresh) c_.stale_setpoints++;
        if (!fresh && arm_op) c_.missing_setpoints++;
        if (fresh && arm_op) {
            sp_cur_[2 * k] = s.pos_rad[0];
            sp_cur_[2 * k + 1] = s.pos_rad[1];
        }
        s.valid = false;  // used or ignored: never latched twice
    }
    if (arm_op) {
        for (int i = 0; i < UR5E_DOF; i++) qd_cmd_[i] = (sp_cur_[i] - sp_prev_[i]) / tick_s_;
        if (!p_.lockstep) {
            // The servo starts tick n from setpoint n-1: the first SYNC after
            // START has the hold target as its predecessor.
            if (ref_newest_ < 0) ref_store(sync_unwrapped_ - 1, sp_prev_);
            ref_store(sync_unwrapped_, sp_cur_);
        }
    }
    const bool gfresh = grip_slot_.valid && grip_slot_.sp.counter == n;
    if (grip_slot_.valid && !gfresh) c_.stale_setpoints++;
    if (!gfresh && grip_op) c_.missing_setpoints++;
    grip_rot_prev_ = grip_rot_cmd_;
    if (gfresh && grip_op) {
        grip_width_cmd_ = grip_slot_.sp.width_m;
        grip_rot_cmd_ = grip_slot_.sp.rotation_rad;
        grip_force_cmd_ = grip_slot_.sp.force_max_n > 0 ? grip_slot_.sp.force_max_n : w_.params().finger_force_n;
    }
    grip_slot_.valid = false;
}

void Node::apply_to_world()
{
    // The setpoint of tick n is reached at the end of tick n: the servo runs
    // from the previous setpoint at the feedforward rate.
    if (p_.lockstep && state_[ARM] == UR5E_CAN_STATE_OPERATIONAL && !holding_) w_.set_arm_setpoint(sp_prev_.data(), qd_cmd_.data());
    const double rate = (grip_rot_cmd_ - grip_rot_prev_) / tick_s_;
    w_.set_gripper_setpoint(grip_width_cmd_, grip_rot_cmd_, rate, grip_force_cmd_);
}

void Node::handle_sync(uint16_t n, double wall_now_s, FrameSink &out)
{
    c_.sync_count++;
    // A copy of the last SYNC (a gateway that duplicates) is not a new
    // period: latched again it would hold the arm for a tick (no fresh
    // setpoints), and in lockstep run an extra tick whose feedback the
    // executive drops, its effort sample labelled with the counter of the
    // first, a false CONTACT (executive/README.md "Contact detection").
    if (last_sync_ >= 0 && n == (uint16_t)last_sync_) {
        c_.duplicate_syncs++;
        return;
    }
    sync_unwrapped_ = last_sync_ < 0 ? (long long)n : sync_unwrapped_ + (int16_t)(uint16_t)(n - (uint16_t)last_sync_);
    last_sync_ = n;
    last_sync_wall_s_ = wall_now_s;
    if (setpoint_timeout_sent_) {
        setpoint_timeout_sent_ = false;
        send_emcy(ARM, UR5E_CAN_EMCY_NO_ERROR, 0, out);
    }
    latch(n);
    if (!p_.lockstep && state_[ARM] == UR5E_CAN_STATE_OPERATIONAL && !holding_) {
        ref_arrival(wall_now_s);
    }
    apply_to_world();
    if (p_.lockstep) run_tick(out);
}

// ---------------------------------------------------------------- real-time reference
void Node::ref_reset()
{
    for (RefEntry &e : ref_) e.n = -1;
    ref_newest_ = -1;
    ref_late_count_ = 0;
    ref_late_fill_ = 0;
    ref_gap_ = false;
}

void Node::ref_arrival(double wall_s)
{
    const double late = wall_s - (double)sync_unwrapped_ * tick_s_;
    if (ref_gap_) ref_late_fill_ = 0;
    ref_gap_ = false;
    ref_late_[(size_t)(ref_late_fill_ % REF_LATE_WINDOW)] = late;
    ref_late_fill_++;
    ref_late_count_++;
    const long long n = std::min<long long>(ref_late_fill_, REF_LATE_WINDOW);
    double m = ref_late_[0];
    for (long long i = 1; i < n; i++) m = std::min(m, ref_late_[(size_t)i]);
    ref_offset_target_s_ = m;
    // Further off than the servo extrapolates an old setpoint: the reference
    // has stopped anyway, start again from the new grid (the old behaviour).
    if (ref_late_count_ == 1 || std::fabs(ref_offset_s_ - m) > w_.params().setpoint_extrapolate_max_s) {
        ref_offset_s_ = m;
        ref_offset_rate_ = 0;
        ref_filter_wall_s_ = wall_s;
    }
}

void Node::ref_advance(double wall_s)
{
    // Critically damped: offset'' = w^2 (target - offset) - 2 w offset',
    // in steps of at most a physics step (semi-implicit Euler).
    const double w = REF_OFFSET_OMEGA_1_S, h_max = w_.params().step_s;
    while (ref_filter_wall_s_ < wall_s) {
        const double h = std::min(h_max, wall_s - ref_filter_wall_s_);
        ref_offset_rate_ += h * (w * w * (ref_offset_target_s_ - ref_offset_s_) - 2.0 * w * ref_offset_rate_);
        ref_offset_s_ += h * ref_offset_rate_;
        ref_filter_wall_s_ += h;
    }
}

static size_t ref_slot(long long n, int ring) { return (size_t)(((n % ring) + ring) % ring); }

void Node::ref_store(long long n, const std::array<double, UR5E_DOF> &q)
{
    if (n < 0) return;
    RefEntry &e = ref_[ref_slot(n, REF_RING)];
    e.n = n;
    e.q_rad = q;
    if (n > ref_newest_) ref_newest_ = n;
}

// The reference for the physics step due at wall_s: setpoints n-1 -> n
// interpolated over tick n's slot, or, past the newest setpoint, extrapolated
// from it at its rate for at most setpoint_extrapolate_max_s (as the world's
// servo does with an old setpoint). False when there is none yet.
bool Node::ref_at(double wall_s, double q[UR5E_DOF], double qd[UR5E_DOF])
{
    if (ref_late_count_ == 0 || ref_newest_ < 1) return false;
    const double c = (wall_s - ref_offset_s_) / tick_s_ - 1.0;  // fractional counter of the reference
    if (c > (double)ref_newest_ + REF_GAP_TICKS) ref_gap_ = true;
    const RefEntry &nw = ref_[ref_slot(ref_newest_, REF_RING)];
    if (c >= (double)ref_newest_) {
        const RefEntry &pv = ref_[ref_slot(ref_newest_ - 1, REF_RING)];
        const bool have_prev = pv.n == ref_newest_ - 1;
        const double age = std::min((c - (double)ref_newest_) * tick_s_, w_.params().setpoint_extrapolate_max_s);
        for (int i = 0; i < UR5E_DOF; i++) {
            qd[i] = have_prev ? (nw.q_rad[i] - pv.q_rad[i]) / tick_s_ : 0.0;
            q[i] = nw.q_rad[i] + qd[i] * age;
        }
        return true;
    }
    // Not before the oldest counter the ring can hold.
    long long lo = (long long)std::floor(c);
    if (lo < ref_newest_ - (REF_RING - 1)) lo = ref_newest_ - (REF_RING - 1);
    // A counter that never arrived (a lost SYNC): the nearest stored ones around it.
    long long a = lo;
    while (a > ref_newest_ - REF_RING && ref_[ref_slot(a, REF_RING)].n != a) a--;
    long long b = lo + 1;
    while (b < ref_newest_ && ref_[ref_slot(b, REF_RING)].n != b) b++;
    const RefEntry &ea = ref_[ref_slot(a, REF_RING)];
    const RefEntry &eb = ref_[ref_slot(b, REF_RING)];
    if (ea.n != a || eb.n != b) {  // before the first setpoint stored: hold the oldest
        const RefEntry &e0 = eb.n == b ? eb : nw;
        for (int i = 0; i < UR5E_DOF; i++) {
            q[i] = e0.q_rad[i];
            qd[i] = 0;
        }
        return true;
    }
    const double span = (double)(b - a);
    const double f = std::max(0.0, std::min(1.0, (c - (double)a) / span));
    for (int i = 0; i < UR5E_DOF; i++) {
        qd[i] = (eb.q_rad[i] - ea.q_rad[i]) / (span * tick_s_);
        q[i] = ea.q_rad[i] + f * (eb.q_rad[i] - ea.q_rad[i]);
    }
    return true;
}

// ---------------------------------------------------------------- physics
void Node::update_grip_status()
{
    const gripper_params_t &gp = w_.scene().gripper;
    const double width_cmd = std::max(0.0, std::min(grip_width_cmd_, gp.width_max_m));
    const double rot_cmd = std::max(-gp.rot_limit_rad, std::min(grip_rot_cmd_, gp.rot_limit_rad));
    const bool fault = state_[GRIP] == UR5E_CAN_STATE_FAULT || state_[GRIP] == UR5E_CAN_STATE_ESTOP;
    grip_status_ = grip_status_calc_.update(w_.gripper(), width_cmd, rot_cmd, grip_force_cmd_, w_.time_s(), fault);
}

void Node::run_tick(FrameSink &out)
{
    if (holding_) hold_update();
    const double t0 = w_.time_s();
    w_.step_n(steps_per_tick_);
    c_.ticks++;
    const double t1 = w_.time_s();
    const bool aux = std::floor(t1 / p_.aux_period_s + 1e-9) > std::floor(t0 / p_.aux_period_s + 1e-9);
    update_grip_status();
    send_feedback((uint16_t)(last_sync_ < 0 ? 0 : last_sync_), aux, out);
    if (p_.emcy_on_contact && w_.monitor().unplanned_total() > last_contacts_reported_) {
        last_contacts_reported_ = w_.monitor().unplanned_total();
        send_emcy(ARM, UR5E_CAN_EMCY_COLLISION, 0, out);
    }
    if (hook_) hook_->after_tick();
}

void Node::realtime_step(double step_due_wall_s, FrameSink &out)
{
    if (holding_ && realtime_steps_ % steps_per_tick_ == 0) hold_update();
    if (!holding_ && state_[ARM] == UR5E_CAN_STATE_OPERATIONAL) {
        double q[UR5E_DOF], qd[UR5E_DOF];
        if (ref_late_count_ > 0) ref_advance(step_due_wall_s);
        if (ref_at(step_due_wall_s, q, qd)) w_.set_arm_setpoint(q, qd);
    }
    const double t0 = w_.time_s();
    w_.step();
    realtime_steps_++;
    sync_since_step_ = false;
    if (realtime_steps_ % steps_per_tick_ != 0) return;
    c_.ticks++;
    const double t1 = w_.time_s(), t_tick0 = t1 - tick_s_;
    (void)t0;
    const bool aux = std::floor(t1 / p_.aux_period_s + 1e-9) > std::floor(t_tick0 / p_.aux_period_s + 1e-9);
    update_grip_status();
    send_feedback((uint16_t)(last_sync_ < 0 ? 0 : last_sync_), aux, out);
    if (p_.emcy_on_contact && w_.monitor().unplanned_total() > last_contacts_reported_) {
        last_contacts_reported_ = w_.monitor().unplanned_total();
        send_emcy(ARM, UR5E_CAN_EMCY_COLLISION, 0, out);
    }
    if (hook_) hook_->after_tick();
}

// ---------------------------------------------------------------- input
void Node::on_frame(const struct can_frame &frame, double wall_now_s, FrameSink &out)
{
    c_.rx_frames++;
    ur5e_can_msg_t m;
    if (ur5e_can_decode(&frame, &m) != UR5E_CAN_OK) {
        c_.rx_rejected++;
        rejected_shared_.store(c_.rx_rejected);
        return;
    }
    switch (m.kind) {
    case UR5E_CAN_MSG_NMT: {
        const unsigned target = m.u.nmt.node_id;
        for (int node = 0; node < 2; node++) {
            if (target != UR5E_CAN_NODE_ALL && target != NODE_ID[node]) continue;
            const uint8_t s = state_[node];
            if (m.u.nmt.command == UR5E_CAN_NMT_START) {
                if (s == UR5E_CAN_STATE_READY || s == UR5E_CAN_STATE_HOLD) {
                    if (node == ARM) {
                        // Continue from the hold target: no jump at the first setpoint.
                        sp_prev_ = sp_cur_ = hold_q_;
                        qd_cmd_.fill(0.0);
                        holding_ = false;
                        w_.set_arm_setpoint(sp_cur_.data(), qd_cmd_.data());
                        last_sync_wall_s_ = wall_now_s;
                        setpoint_timeout_sent_ = false;
                        ref_reset();
                    }
                    set_state(node, UR5E_CAN_STATE_OPERATIONAL);
                }
            } else if (m.u.nmt.command == UR5E_CAN_NMT_HOLD) {
                if (s == UR5E_CAN_STATE_READY || s == UR5E_CAN_STATE_OPERATIONAL || s == UR5E_CAN_STATE_HOLD)
                    enter_hold(node, UR5E_CAN_STATE_HOLD);
            } else if (m.u.nmt.command == UR5E_CAN_NMT_RESET_FAULT) {
                if (s == UR5E_CAN_STATE_FAULT) set_state(node, UR5E_CAN_STATE_READY);
            }
        }
        break;
    }
    case UR5E_CAN_MSG_SYNC: handle_sync(m.u.sync.counter, wall_now_s, out); break;
    case UR5E_CAN_MSG_EMCY:
        if (m.u.emcy.node_id == UR5E_CAN_NODE_EXECUTIVE && m.u.emcy.error_code == UR5E_CAN_EMCY_ESTOP) {
            enter_hold(ARM, UR5E_CAN_STATE_ESTOP);
            enter_hold(GRIP, UR5E_CAN_STATE_ESTOP);
        } else {
            c_.rx_ignored++;
        }
        break;
    case UR5E_CAN_MSG_ARM_SP: {
        ArmSlot &s = arm_slot_[m.u.joint_pos.pair];
        s.valid = true;
        s.pos_rad[0] = m.u.joint_pos.pos_rad[0];
        s.pos_rad[1] = m.u.joint_pos.pos_rad[1];
        s.counter = m.u.joint_pos.counter;
        break;
    }
    case UR5E_CAN_MSG_GRIP_SP:
        grip_slot_.valid = true;
        grip_slot_.sp = m.u.grip_sp;
        break;
    case UR5E_CAN_MSG_HEARTBEAT:
        if (m.u.heartbeat.node_id != UR5E_CAN_NODE_EXECUTIVE) {
            c_.rx_ignored++;
            break;
        }
        if (exec_lost_) {
            exec_lost_ = false;
            send_emcy(ARM, UR5E_CAN_EMCY_NO_ERROR, 0, out);
            send_emcy(GRIP, UR5E_CAN_EMCY_NO_ERROR, 0, out);
        }
        exec_seen_ = true;
        exec_hb_wall_s_ = wall_now_s;
        exec_state_ = m.u.heartbeat.state;
        if (exec_state_ == UR5E_CAN_STATE_OPERATIONAL) exec_was_operational_ = true;
        if (exec_state_ == UR5E_CAN_STATE_READY && exec_was_operational_) end_of_plan_ = true;
        if (exec_state_ == UR5E_CAN_STATE_ESTOP) {
            enter_hold(ARM, UR5E_CAN_STATE_ESTOP);
            enter_hold(GRIP, UR5E_CAN_STATE_ESTOP);
        }
        break;
    default: c_.rx_ignored++; break;  // feedback of another node, our own kinds from elsewhere
    }
}

void Node::rx_overrun(uint32_t dropped_total, FrameSink &out)
{
    if (dropped_total == last_overrun_total_) return;
    last_overrun_total_ = dropped_total;
    const uint16_t detail = (uint16_t)std::min<uint32_t>(dropped_total, 0xFFFFu);
    send_emcy(ARM, UR5E_CAN_EMCY_RX_OVERRUN, detail, out);
}

// ---------------------------------------------------------------- wall clock
void Node::poll(double wall_now_s, FrameSink &out)
{
    if (!hb_external_ && wall_now_s >= next_hb_s_) {
        struct can_frame f[SIM_NODE_HB_FRAMES_MAX];
        const int nf = heartbeat_frames(f);
        if (nf >= 0) {
            for (int k = 0; k < nf; k++) send(f[k], out);
        } else {
            c_.encode_errors++;
        }
        next_hb_s_ += p_.heartbeat_period_s;
        if (next_hb_s_ < wall_now_s) next_hb_s_ = wall_now_s + p_.heartbeat_period_s;  // fell behind
    }
    if (exec_seen_ && !exec_lost_ && wall_now_s - exec_hb_wall_s_ > p_.heartbeat_timeout_s) {
        exec_lost_ = true;
        exec_lost_at_s_ = wall_now_s;
        for (int node = 0; node < 2; node++) {
            const uint8_t s = state_[node];
            if (s == UR5E_CAN_STATE_OPERATIONAL || s == UR5E_CAN_STATE_READY || s == UR5E_CAN_STATE_HOLD)
                enter_hold(node, UR5E_CAN_STATE_HOLD);
            send_emcy(node, UR5E_CAN_EMCY_HEARTBEAT_LOSS, UR5E_CAN_NODE_EXECUTIVE, out);
        }
    }
    if (!p_.lockstep && state_[ARM] == UR5E_CAN_STATE_OPERATIONAL && !setpoint_timeout_sent_ &&
        wall_now_s - last_sync_wall_s_ > p_.setpoint_timeout_s) {
        setpoint_timeout_sent_ = true;
        const uint16_t ticks = (uint16_t)std::min(65535.0, (wall_now_s - last_sync_wall_s_) / tick_s_);
        for (int node = 0; node < 2; node++) {
            if (state_[node] == UR5E_CAN_STATE_OPERATIONAL) enter_hold(node, UR5E_CAN_STATE_HOLD);
            send_emcy(node, UR5E_CAN_EMCY_SETPOINT_TIMEOUT, ticks, out);
        }
    }
}

double Node::next_deadline_s() const
{
    double t = hb_external_ ? 1e300 : next_hb_s_;
    if (exec_seen_ && !exec_lost_) t = std::min(t, exec_hb_wall_s_ + p_.heartbeat_timeout_s + 1e-3);
    if (!p_.lockstep && state_[ARM] == UR5E_CAN_STATE_OPERATIONAL && !setpoint_timeout_sent_)
        t = std::min(t, last_sync_wall_s_ + p_.setpoint_timeout_s + 1e-3);
    return t;
}

}  // namespace sim
