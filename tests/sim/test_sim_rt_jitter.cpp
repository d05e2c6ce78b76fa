// Real time: the arm's servo reference must not depend on when each SYNC
// happens to arrive. The executive's 500 Hz ticks and the sim's 1 kHz physics
// run on two schedules of the same clock; when a SYNC's arrival sits near a
// physics step boundary, a few microseconds of jitter move it one step
// earlier or later, a descheduled sim drains several SYNCs at once and then
// catches up in a burst, and an executive that missed a deadline restarts its
// schedule later. Each of these once re-based the servo's reference on the
// arrival (the setpoint of tick n-1 at the step after SYNC n arrived), so the
// reference jumped by qd x (one step) and the stiff velocity servo turned
// that into single-step joint accelerations of 150-370 rad/s^2 (held pieces
// slipped out of the grip).
//
// Here one joint ramps at the executive's acceleration limit to 2.5 rad/s
// and cruises, sent as setpoints + SYNC through the node's frame interface
// on a simulated wall clock. The reference case has every SYNC arrive in the
// middle of a physics step's slot; the jittered case has the same setpoints
// arrive at the step boundary +-0.15 ms (seeded), with a 5 ms stall of the
// sim (a catch-up burst) and an executive deadline missed by 3 ms. Expected:
// the jittered case's largest joint acceleration stays within 10 rad/s^2 of
// the reference case's, and both follow the plan within a few mrad.
#include <cmath>
#include <cstdint>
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

struct Null : sim::FrameSink {
    int send(const struct can_frame &) override { return 0; }
};

static const int JOINT = 2;                 // joint 3, the elbow (the fast joint of the failing move)
static const double TICK_S = 0.002;         // executive period [s]
static const double STEP_S = 0.001;         // physics step [s]
static const double ACC_RAD_S2 = UR5E_JOINT_ACC_LIMIT_RAD_S2;  // the executive's limit [rad/s^2]
static const double VEL_RAD_S = 2.5;        // cruise [rad/s]
static const int TICKS = 300;               // 0.6 s of plan

// Plan position of the joint at plan time t, relative to home [rad].
static double plan_q(double t)
{
    const double t_acc = VEL_RAD_S / ACC_RAD_S2;
    if (t <= t_acc) return -0.5 * ACC_RAD_S2 * t * t;
    return -(0.5 * ACC_RAD_S2 * t_acc * t_acc + VEL_RAD_S * (t - t_acc));
}

struct Result {
    double max_acc_rad_s2 = 0;    // largest |qd change| / step while the plan runs (after its first 40 ms)
    double max_track_rad = 0;     // largest distance outside the band the plan allows (see run) [rad]
    double final_err_rad = 0;     // |q - plan| after the last tick, at its time
};

// jitter: false = each SYNC 0.5 ms after a physics slot begins; true =
// around the slot boundary, with a sim stall and an executive miss.
static Result run(bool jitter)
{
    const scene::Scene sc =
        simtest::make_scene(simtest::piece_yaml('V', 0.4, 0.4, 0.015, 0, 0.4, 0.4, 0.015, 0));
    sim::World w(sc, sim::WorldParams(), 0.06);
    sim::NodeParams np;
    np.lockstep = false;
    const double wall0 = 10.0;
    sim::Node node(w, np, wall0);
    Null out;
    node.on_frame(exec_hb(UR5E_CAN_STATE_READY, 0), wall0, out);
    node.on_frame(nmt(UR5E_CAN_NMT_START, UR5E_CAN_NODE_ALL), wall0, out);
    node.on_frame(exec_hb(UR5E_CAN_STATE_OPERATIONAL, 1), wall0, out);

    // Arrival wall time of each tick's frames (setpoints, then SYNC).
    std::vector<double> arrive(TICKS);
    uint32_t rng = 12345u;  // seeded LCG: the same jitter every run
    double grid_shift = 0;
    for (int n = 0; n < TICKS; n++) {
        const double base = wall0 + 0.010 + n * TICK_S;
        if (!jitter) {
            arrive[n] = base + 0.0005;
            continue;
        }
        rng = rng * 1664525u + 1013904223u;
        const double u = (double)(rng >> 8) / 16777216.0;  // [0, 1)
        if (n == 150) grid_shift = 0.003;                   // executive late by 3 ms: schedule restarted
        arrive[n] = base + grid_shift + (u - 0.5) * 0.0003;  // the slot boundary +-0.15 ms
    }
    // The sim stalls for 5 ms once (during the cruise): it sees nothing, then
    // drains what arrived and catches up the steps that were due.
    const double stall_from = wall0 + 0.010 + 200 * TICK_S + 0.0004, stall_to = stall_from + 0.005;

    const double q_home = w.arm().q_rad[JOINT];
    double q[UR5E_DOF];
    for (int i = 0; i < UR5E_DOF; i++) q[i] = w.arm().q_rad[i];
    Result r;
    int next = 0;
    double qd_prev = w.arm().qd_rad_s[JOINT];
    const double step_first = wall0 + 0.010;  // physics slots from here
    // Up to the slot the last SYNC arrives in: no extrapolation past the plan at the end.
    for (int k = 0;; k++) {
        const double due = step_first + k * STEP_S;
        if (due > arrive[TICKS - 1]) break;
        // When the loop gets to run this step: at its due time, or at the end of the stall.
        const double now = (jitter && due >= stall_from && due < stall_to) ? stall_to : due;
        while (next < TICKS && arrive[next] <= now) {
            const int n = next++;
            q[JOINT] = q_home + plan_q((n + 1) * TICK_S);  // the setpoint of tick n is reached at its end
            struct can_frame f[UR5E_CAN_JOINT_PAIRS];
            ur5e_can_encode_arm_setpoint(q, (uint16_t)n, f);
            for (auto &fr : f) node.on_frame(fr, now, out);
            node.on_frame(sync_frame((uint16_t)n), now, out);
        }
        node.realtime_step(due, out);
        const double qd = w.arm().qd_rad_s[JOINT];
        // Where the joint may be at the end of this step: not past the plan
        // at this wall time on the executive's first grid, and at most two
        // ticks (the lockstep lag, a tick of arrival slack) plus the
        // executive's later start behind it. The plan runs towards -q.
        if (next > 5 && next < TICKS) {
            const double t_hi = due + STEP_S - step_first;
            const double t_lo = t_hi - 2.0 * TICK_S - ((jitter && next > 150) ? 0.003 : 0.0);
            const double qrel = w.arm().q_rad[JOINT] - q_home;
            const double off = std::max(plan_q(t_hi) - qrel, qrel - plan_q(t_lo));
            r.max_track_rad = std::max(r.max_track_rad, off);
        }
        if (next > 20 && next < TICKS) r.max_acc_rad_s2 = std::max(r.max_acc_rad_s2, std::fabs(qd - qd_prev) / STEP_S);
        qd_prev = qd;
    }
    r.final_err_rad = std::fabs(w.arm().q_rad[JOINT] - q_home - plan_q(TICKS * TICK_S));
    return r;
}

int main()
{
    tap_begin("real time: SYNC arrival jitter, a sim stall and an executive miss do not jerk the arm");
    const Result ref = run(false);
    const Result jit = run(true);
    printf("# regular arrivals: max |joint 3 acc| %.1f rad/s^2, outside the band %.2f mrad, end %.2f mrad\n", ref.max_acc_rad_s2,
           1e3 * ref.max_track_rad, 1e3 * ref.final_err_rad);
    printf("# jittered arrivals: max |joint 3 acc| %.1f rad/s^2, outside the band %.2f mrad, end %.2f mrad\n", jit.max_acc_rad_s2,
           1e3 * jit.max_track_rad, 1e3 * jit.final_err_rad);
    // The plan accelerates at 8 rad/s^2; the servo's own start-up transient
    // adds some. A reference re-based on each arrival gives > 100 here.
    CHECK(ref.max_acc_rad_s2 < 3.0 * ACC_RAD_S2, "regular arrivals: joint acceleration %.1f rad/s^2",
          ref.max_acc_rad_s2);
    CHECK(jit.max_acc_rad_s2 < ref.max_acc_rad_s2 + 10.0,
          "jittered arrivals: joint acceleration %.1f rad/s^2, regular %.1f (a reference that jumps)",
          jit.max_acc_rad_s2, ref.max_acc_rad_s2);
    // Outside the band by more than 0.5 mrad: ahead of the plan, or left behind it.
    CHECK(ref.max_track_rad < 0.5e-3, "regular arrivals: %.2f mrad outside the plan's band", 1e3 * ref.max_track_rad);
    CHECK(jit.max_track_rad < 0.5e-3, "jittered arrivals: %.2f mrad outside the plan's band", 1e3 * jit.max_track_rad);
    CHECK(jit.final_err_rad < 10e-3, "jittered arrivals: %.2f mrad off the plan at the end", 1e3 * jit.final_err_rad);
    tap_end();
    return tap_done();
}
