// The gripper node's STALLED (sim/sim_grip_status.cpp) on a piece that turns
// into alignment between the pads (issue 15). The case is the one a 1 mm /
// 1 deg start error made of formation 1's plan (seed 3): the V standing on
// the table, turned 0.27 deg and moved 0.2 mm, gripped from the side by its
// upper cell. The pads turn it into line, then the width creeps and snaps
// back by ~0.08 mm every ~14 ms at the force limit: the fingers never stand
// still, and a stall on still fingers alone never came (the executive's
// 5 s grip timeout). The settle criterion must report STALLED, and the grip
// must hold: the piece is lifted with the hand. Then GripStatus's rules on
// states fed directly.
#include <cmath>
#include <cstdio>
#include <cstdlib>

extern "C" {
#include "can/ur5e_can.h"
}
#include "kin/grasp_limits.h"
#include "sim/sim_grip_status.hpp"
#include "sim/sim_world.hpp"
#include "sim_test_drive.hpp"
#include "sim_test_scene.hpp"
#include "tap.h"

using namespace simtest;

static double yaw_deg(const Eigen::Isometry3d &T)
{
    // Standing V (roll 90 deg): its body x stays horizontal; the turn about world z is that of body x.
    return std::atan2(T.linear()(1, 0), T.linear()(0, 0)) * 180.0 / M_PI;
}

static void turned_piece_case()
{
    tap_begin("a grip on a turned piece turns it into line and reports STALLED while the width creeps");
    const double yaw0_deg = 0.272, dx = 0.194e-3, dy = 0.096e-3;  // formation 1, --perturb-starts 1 1 --seed 3
    const double sxyz[3] = {0.383 + dx, -0.321 + dy, 0.015}, srpy[3] = {M_PI / 2, 0, yaw0_deg * M_PI / 180};
    const double gxyz[3] = {0.48, -0.03, 0.015}, grpy[3] = {0, 0, M_PI};
    scene::Scene sc = make_scene(piece_yaml_rpy('V', sxyz, srpy, gxyz, grpy));
    // The plan's pre-grasp: TCP 60 mm before the upper cell, approach +y, closing along world x.
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(0.5, -0.5, 0.5, 0.5).toRotationMatrix();
    const Eigen::Vector3d g(0.383, -0.321, 0.05);
    T.translation() = g - Eigen::Vector3d(0, 0.06, 0);
    const double q_pre[UR5E_DOF] = {-0.852376463713, -2.72438121622, -0.908471529457,
                                    -2.65033256151,  2.28921618988,  -1.57079632679};
    for (int i = 0; i < UR5E_DOF; i++) sc.home[i] = q_pre[i];
    sim::WorldParams wp;
    sim::World w(sc, wp, 0.06);
    Driver d(w);
    d.hold(0.3);
    d.line(T, g, 1.6);
    d.hold(0.1);
    const double tcp_err = (w.tcp_pose().translation() - g).norm();
    CHECK(!d.ik_failed && tcp_err < 1e-3, "TCP %.3g m from the grasp (IK failed %d)", tcp_err, d.ik_failed);

    sim::GripStatusParams both, still_only;
    still_only.settle_band_m = -1;  // never settled: the stall on still fingers alone (the criterion before)
    sim::GripStatus st, st_still;
    st.configure(both, TICK_S);
    st_still.configure(still_only, TICK_S);
    const double width_cmd = 0.026, force_n = 20.0, t_close = w.time_s();
    w.set_gripper_setpoint(width_cmd, 0.0, 0.0, force_n);
    double t_stalled = -1, t_still = -1, wmin = 1, wmax = 0, late_yaw_max = 0, late_yaw_sum = 0;
    int late_n = 0;
    int ticks_stalled_after = 0, ticks_after = 0, moving_after = 0;
    for (int k = 0; k < 1000; k++) {  // 2 s
        d.hold(TICK_S);
        const sim::GripperState &gs = w.gripper();
        const uint8_t s = st.update(gs, width_cmd, 0.0, force_n, w.time_s(), false);
        const uint8_t s_still = st_still.update(gs, width_cmd, 0.0, force_n, w.time_s(), false);
        if ((s & UR5E_CAN_GRIP_STATUS_STALLED) && t_stalled < 0) t_stalled = w.time_s();
        if ((s_still & UR5E_CAN_GRIP_STATUS_STALLED) && t_still < 0) t_still = w.time_s();
        if (t_stalled >= 0) {
            ticks_after++;
            ticks_stalled_after += (s & UR5E_CAN_GRIP_STATUS_STALLED) ? 1 : 0;
            moving_after += (s & UR5E_CAN_GRIP_STATUS_MOVING) ? 1 : 0;
        }
        if (w.time_s() - t_close > 1.0) {
            wmin = std::min(wmin, gs.width_m);
            wmax = std::max(wmax, gs.width_m);
            late_yaw_max = std::max(late_yaw_max, std::fabs(yaw_deg(w.piece_pose(0))));
            late_yaw_sum += yaw_deg(w.piece_pose(0));
            late_n++;
        }
        if (getenv("SIM_TEST_TRACE") && k % 5 == 0)
            printf("# t %.3f width %.6f rate %.5f force %.2f yaw %.4f status 0x%02x\n", w.time_s(), gs.width_m,
                   gs.width_rate_m_s, gs.force_n, yaw_deg(w.piece_pose(0)), s);
    }
    printf("# closed at %.3f s: STALLED after %.3f s (settle), still-only %s; last second width %.5f..%.5f m, "
           "yaw mean %.3f, |yaw| <= %.3f deg (from %.3f); stalled %d of %d ticks after, MOVING %d\n",
           t_close, t_stalled - t_close, t_still < 0 ? "never" : "stalled", wmin, wmax, late_yaw_sum / late_n, late_yaw_max, yaw0_deg,
           ticks_stalled_after, ticks_after, moving_after);
    // The case is the hard one: the piece turned into line and the fingers never stood still.
    CHECK(std::fabs(late_yaw_sum / late_n) < 0.3 * yaw0_deg, "the piece did not turn into line (mean yaw %.3f deg)",
          late_yaw_sum / late_n);
    CHECK(wmax - wmin > 2e-5 && moving_after > 0, "the width did not creep (%.6f m, MOVING %d ticks)", wmax - wmin,
          moving_after);
    CHECK(t_still < 0, "still fingers stalled at %.3f s: the case no longer needs the settle criterion", t_still);
    // The settle criterion reports STALLED soon (well inside the executive's 5 s) and keeps it.
    CHECK(t_stalled >= 0 && t_stalled - t_close < 1.0, "STALLED %.3f s after closing", t_stalled - t_close);
    CHECK(ticks_stalled_after > 0.9 * ticks_after, "STALLED on %d of %d ticks after it first was",
          ticks_stalled_after, ticks_after);
    CHECK(wmax - wmin <= both.settle_band_m, "width spread %.6f m beyond the band", wmax - wmin);
    CHECK(w.gripper().held_piece == 0, "piece not held (held %d)", w.gripper().held_piece);

    // The grip it ended on carries the piece.
    const double z0 = w.piece_pose(0).translation().z();
    d.line(Eigen::Translation3d(g) * Eigen::Isometry3d(T.linear()), g + Eigen::Vector3d(0, 0, 0.05), 1.0);
    d.hold(0.3);
    const double lifted = w.piece_pose(0).translation().z() - z0;
    CHECK(std::fabs(lifted - 0.05) < 1e-3, "piece lifted %.4f m with the hand (0.05)", lifted);
    tap_end();
}

// A piece lying 2 mm off the closing centre: the first finger pushes it to
// the centre before both hold it. That move is the grip correcting the pose
// error, counted as grip_centring_moves, not as an unplanned piece motion;
// a piece the fingers push and never hold stays unplanned (sim_monitor.cpp).
static void centring_case()
{
    tap_begin("the grip centring a piece 2 mm off is not an unplanned motion; a push without a hold is");
    const Eigen::Vector3d start{-0.18, -0.45, 0.015};
    const double approach = 0.08, off_m = 0.002;
    for (int hold = 1; hold >= 0; hold--) {
        scene::Scene sc = scene_with_home('L', start, start + Eigen::Vector3d(0.03, 0, approach));
        sc.pieces[0].start.translation().y() += off_m;  // the truth 2 mm along the closing axis
        sim::WorldParams wp;
        sim::World w(sc, wp, 0.06);
        Driver d(w);
        d.hold(0.3);
        const Eigen::Vector3d g = start + Eigen::Vector3d(0.03, 0, 0);  // where the plan grasps
        const double y0 = w.piece_pose(0).translation().y();
        d.line(grasp_pose(g + Eigen::Vector3d(0, 0, approach)), g, 1.6);
        d.hold(0.1);
        // hold = 0: the fingers stop short of a hold (wider than the piece) after pushing it.
        w.set_gripper_setpoint(hold ? 0.026 : 0.0305, 0.0, 0.0, 20.0);
        d.hold(0.6);
        const double moved = std::fabs(w.piece_pose(0).translation().y() - y0);
        const sim::Monitor &m = w.monitor();
        printf("# hold %d: piece moved %.3f mm by the fingers; unplanned motions %ld, grip centring %ld, held %d\n", hold,
               moved * 1e3, m.piece_moves(), m.grip_centring_moves(), w.gripper().held_piece);
        CHECK(moved > 1e-3, "hold %d: the piece moved only %.3f mm (the case needs a push)", hold, moved * 1e3);
        if (hold) {
            CHECK(w.gripper().held_piece == 0 && std::fabs(moved - off_m) < 3e-4, "held %d, centred by %.3f mm (2)",
                  w.gripper().held_piece, moved * 1e3);
            CHECK(m.piece_moves() == 0 && m.grip_centring_moves() == 1, "unplanned %ld, centring %ld",
                  m.piece_moves(), m.grip_centring_moves());
        } else {
            w.set_gripper_setpoint(0.06, 0.0, 0.0, 20.0);
            d.hold(0.5);
            CHECK(w.gripper().held_piece < 0 && m.piece_moves() == 1 && m.grip_centring_moves() == 0,
                  "push without a hold: held %d, unplanned %ld, centring %ld", w.gripper().held_piece, m.piece_moves(),
                  m.grip_centring_moves());
        }
    }
    tap_end();
}

// Held-piece slip against common/kin/grasp_limits (issue 16 section 3), in
// the physics: the L held across its cell (1,0,0) from above (its centre of
// mass 7.5 mm from the pads' centre across the closing axis, the lever),
// lifted, then the squeeze lowered step by step. The model's force to hold
// still (a = 0) with the pad patch's uniform-pressure torsion radius and the
// safety factor must hold it; well below the model without safety factor it
// must slip (else the model says nothing about the sim).
static void slip_case()
{
    tap_begin("held-piece slip: the grasp_limits force holds, half its no-margin value slips");
    const Eigen::Vector3d start{-0.18, -0.45, 0.015};
    const double approach = 0.08;
    const sim::WorldParams wp0;
    scene::Scene sc0 = scene_with_home('L', start, start + Eigen::Vector3d(0.03, 0, approach));
    const gripper_params_t &gp = sc0.gripper;
    const double pad_side = std::min(gp.finger_width_m, 2.0 * gp.tip_beyond_tcp_m) / std::sqrt(2.0);
    grasp_load_t load;
    load.mu = wp0.contact_mu;
    load.grip_force_n = 1.0;
    load.mass_kg = 4 * std::pow(sc0.cube, 3) * wp0.piece_density_kg_m3;
    load.lever_m = 0.25 * sc0.cube;  // COM (0.75, 0.25, 0) cells, gripped cell (1, 0, 0), closing along y
    load.pad_radius_m = grasp_pad_torsion_radius_m(pad_side, pad_side);
    load.safety_factor = GRASP_SAFETY_FACTOR;
    const double f_safe = grasp_force_needed_n(&load, 0.0);
    load.safety_factor = 1.0;
    const double f_edge = grasp_force_needed_n(&load, 0.0);
    const double forces[2] = {f_safe, 0.5 * f_edge};
    double turn_deg[2] = {0, 0};
    for (int k = 0; k < 2; k++) {
        scene::Scene sc = sc0;
        sim::World w(sc, wp0, 0.06);
        Driver d(w);
        d.hold(0.3);
        const Eigen::Vector3d g = w.piece_pose(0) * Eigen::Vector3d(0.03, 0, 0);
        d.line(grasp_pose(g + Eigen::Vector3d(0, 0, approach)), g, 1.6);
        d.hold(0.1);
        w.set_gripper_setpoint(0.0, 0.0, 0.0, 20.0);
        d.hold(0.5);
        d.line(grasp_pose(g), g + Eigen::Vector3d(0, 0, 0.05), 1.0);
        d.hold(0.2);
        const Eigen::Isometry3d T0 = w.tcp_pose().inverse() * w.piece_pose(0);
        w.set_gripper_setpoint(0.0, 0.0, 0.0, forces[k]);
        d.hold(1.0);
        const Eigen::Isometry3d T1 = w.tcp_pose().inverse() * w.piece_pose(0);
        turn_deg[k] = Eigen::AngleAxisd(T0.linear().transpose() * T1.linear()).angle() * 180 / M_PI;
    }
    printf("# L (%.1f g, lever %.1f mm, pad %.1f mm, rho %.2f mm): holds still from %.3f N (SF 1), %.3f N (SF %.0f); "
           "turned in the grip %.3f deg at %.3f N, %.3f deg at %.3f N\n",
           load.mass_kg * 1e3, load.lever_m * 1e3, pad_side * 1e3, load.pad_radius_m * 1e3, f_edge, f_safe,
           GRASP_SAFETY_FACTOR, turn_deg[0], forces[0], turn_deg[1], forces[1]);
    CHECK(turn_deg[0] < 0.1, "at the model's safe force %.3f N the piece turned %.3f deg", forces[0], turn_deg[0]);
    CHECK(turn_deg[1] > 1.0, "at %.3f N (half the no-margin force) it turned only %.3f deg", forces[1], turn_deg[1]);
    tap_end();
}

// States fed directly: the rules of each bit.
static void rules_case()
{
    tap_begin("GripStatus: settle band, force, command direction, REACHED");
    sim::GripStatusParams p;
    const double dt = 0.002, f = 20.0;
    auto run = [&](double rate_m_s, double chatter_m, double force_n, double width_cmd, int n, uint8_t *last) {
        sim::GripStatus st;
        st.configure(p, dt);
        int first = -1;
        for (int k = 0; k < n; k++) {
            sim::GripperState g;
            g.width_m = 0.0295 + rate_m_s * k * dt + ((k % 7) < 4 ? chatter_m : 0.0);
            g.width_rate_m_s = rate_m_s + (chatter_m > 0 && (k % 7) == 0 ? 0.05 : 0.0);  // chatter: spikes of the rate
            g.force_n = force_n;
            *last = st.update(g, width_cmd, 0.0, f, k * dt, false);
            if ((*last & UR5E_CAN_GRIP_STATUS_STALLED) && first < 0) first = k;
        }
        return first;
    };
    uint8_t s = 0;
    const int win = (int)std::ceil(p.settle_window_s / dt);
    int k = run(0.0, 8e-5, f, 0.026, 200, &s);
    CHECK(k == win - 1, "chatter within the band at the force limit: STALLED at tick %d (window %d)", k, win);
    CHECK(s & UR5E_CAN_GRIP_STATUS_STALLED, "not STALLED at the end (0x%02x)", s);
    k = run(0.006, 0.0, f, 0.020, 200, &s);
    CHECK(k < 0, "fingers closing at 6 mm/s stalled at tick %d", k);
    k = run(0.0, 8e-5, 0.7 * f, 0.026, 200, &s);
    CHECK(k < 0, "force at 70 %% of the limit stalled at tick %d", k);
    k = run(0.0, 8e-5, f, 0.035, 200, &s);
    CHECK(k < 0, "commanded wider than the fingers stalled at tick %d", k);
    k = run(0.0, 0.0, f, 0.026, 200, &s);
    CHECK(k >= 0 && k <= (int)std::ceil(p.stall_time_s / dt), "still fingers stalled at tick %d", k);
    k = run(0.0, 0.0, 0.0, 0.0295, 5, &s);
    CHECK((s & UR5E_CAN_GRIP_STATUS_REACHED) && !(s & UR5E_CAN_GRIP_STATUS_STALLED), "at the command: 0x%02x", s);
    sim::GripStatus bad;
    sim::GripStatusParams pb;
    pb.settle_window_s = 1.0;
    bool threw = false;
    try {
        bad.configure(pb, dt);
    } catch (const std::exception &) {
        threw = true;
    }
    CHECK(threw, "a 500-tick window was accepted");
    tap_end();
}

int main()
{
    turned_piece_case();
    centring_case();
    slip_case();
    rules_case();
    return tap_done();
}
