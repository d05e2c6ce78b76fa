// Friction grasp: a piece squeezed between the finger pads is lifted 0.1 m and
// carried 0.3 m sideways, with the arm driven by joint setpoints from
// ur5e_ik_nearest along straight TCP lines (500 Hz, velocity feedforward),
// without slipping in the grip by more than 1 mm; then set down, released,
// and left where the hand put it, with no unplanned contact on the way.
// Also: the pads turn a held piece about the closing axis.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sim/sim_world.hpp"
#include "sim_test_drive.hpp"
#include "sim_test_scene.hpp"
#include "tap.h"

using simtest::Driver;
using simtest::grasp_pose;
using simtest::scene_with_home;
using simtest::TICK_S;

struct SlipCtx {
    bool active = false;
    Eigen::Isometry3d T_tcp_piece0;  // piece in the measured TCP frame when the grip closed
    Eigen::Isometry3d T_pad_piece0;  // piece in pad 0's frame then
    double max_pos_m = 0, max_rot_rad = 0;          // vs the pads [m], [rad]
    double max_tcp_pos_m = 0, max_tcp_rot_rad = 0;  // vs the TCP [m], [rad]
};

static void slip_hook(Driver &d, void *vp)
{
    SlipCtx &c = *static_cast<SlipCtx *>(vp);
    if (!c.active) return;
    const Eigen::Isometry3d T = d.w.tcp_pose().inverse() * d.w.piece_pose(0);
    c.max_tcp_pos_m = std::max(c.max_tcp_pos_m, (T.translation() - c.T_tcp_piece0.translation()).norm());
    c.max_tcp_rot_rad =
        std::max(c.max_tcp_rot_rad, Eigen::AngleAxisd(c.T_tcp_piece0.linear().transpose() * T.linear()).angle());
    const Eigen::Isometry3d P = d.w.pad_pose(0).inverse() * d.w.piece_pose(0);
    c.max_pos_m = std::max(c.max_pos_m, (P.translation() - c.T_pad_piece0.translation()).norm());
    c.max_rot_rad = std::max(c.max_rot_rad, Eigen::AngleAxisd(c.T_pad_piece0.linear().transpose() * P.linear()).angle());
    if (getenv("SIM_TEST_TRACE") && (d.w.stats().steps % 100) == 0) {
        const Eigen::Vector3d dp = T.translation() - c.T_tcp_piece0.translation();
        const Eigen::AngleAxisd aa(c.T_tcp_piece0.linear().transpose() * T.linear());
        printf("# t %.3f slip %.6f %.6f %.6f rot %.4f deg axis %.2f %.2f %.2f  width %.5f rot %.5f centre %.6f force %.2f held %d\n",
               d.w.time_s(), dp.x(), dp.y(), dp.z(), aa.angle() * 180 / M_PI, aa.axis().x(), aa.axis().y(), aa.axis().z(),
               d.w.gripper().width_m, d.w.gripper().rot_rad, d.w.gripper().centre_offset_m, d.w.gripper().force_n,
               d.w.gripper().held_piece);
    }
}

// The L piece both carry cases hold: on the table far enough from the base
// that the carried piece clears the shoulder, grasped from above across its
// cell (1,0,0), closing along y over 0.0295 m; the slip hook installed.
struct OneCellGrip {
    static constexpr double approach = 0.08;   // pre-grasp height above the grasp [m]
    const Eigen::Vector3d start{-0.18, -0.45, 0.015};
    scene::Scene sc;
    sim::WorldParams wp;
    sim::World w;
    Driver d;
    SlipCtx slip;
    OneCellGrip()
        : sc(scene_with_home('L', start, start + Eigen::Vector3d(0.03, 0, approach))), w(sc, wp, 0.06), d(w)
    {
        d.on_tick = slip_hook;
        d.ctx = &slip;
    }
    // Let the piece settle; its grasped cell's measured centre.
    Eigen::Vector3d settle()
    {
        d.hold(0.3);
        return w.piece_pose(0) * Eigen::Vector3d(0.03, 0, 0);
    }
    // Start measuring slip from the piece's present place in the grip.
    void start_slip()
    {
        slip.T_tcp_piece0 = w.tcp_pose().inverse() * w.piece_pose(0);
        slip.T_pad_piece0 = w.pad_pose(0).inverse() * w.piece_pose(0);
        slip.max_pos_m = slip.max_rot_rad = slip.max_tcp_pos_m = slip.max_tcp_rot_rad = 0;
        slip.active = true;
    }
};

static void lift_and_carry_case()
{
    tap_begin("a squeezed piece is lifted 0.1 m and carried 0.3 m slipping < 1 mm, placed, released");
    OneCellGrip f;
    const Eigen::Vector3d &start = f.start;
    const double approach = f.approach;
    const scene::Scene &sc = f.sc;
    const sim::WorldParams &wp = f.wp;
    sim::World &w = f.w;
    Driver &d = f.d;
    SlipCtx &slip = f.slip;
    const Eigen::Vector3d carry(0.3, 0, 0);
    const Eigen::Vector3d grasp_meas = f.settle();
    const Eigen::Isometry3d T_pre = grasp_pose(grasp_meas + Eigen::Vector3d(0, 0, approach));
    const double tcp_err0 = (w.tcp_pose().translation() - T_pre.translation()).norm();
    CHECK(tcp_err0 < 2e-3, "TCP starts %.3g m from the pre-grasp pose", tcp_err0);

    d.line(T_pre, grasp_meas, 1.6);                       // descend
    d.hold(0.1);
    w.set_gripper_setpoint(0.0, 0.0, 0.0, 0.0);           // close: squeeze at the nominal force
    d.hold(0.8);
    const sim::GripperState g = w.gripper();
    CHECK(g.held_piece == 0, "piece not held after closing (held %d, width %.4f m)", g.held_piece, g.width_m);
    const double expected_width = sc.cube - wp.piece_shrink_m;
    CHECK(std::fabs(g.width_m - expected_width) < 2e-4, "grip width %.5f m, the piece is %.5f m", g.width_m,
          expected_width);
    CHECK(std::fabs(g.force_n - wp.finger_force_n) < 0.2 * wp.finger_force_n, "grip force %.2f N", g.force_n);
    f.start_slip();

    const Eigen::Isometry3d T_g = grasp_pose(grasp_meas);
    const Eigen::Vector3d up = grasp_meas + Eigen::Vector3d(0, 0, 0.1);
    const Eigen::Vector3d over = up + carry;
    const Eigen::Vector3d down = grasp_meas + carry;
    d.line(T_g, up, 1.5);                                   // lift 0.1 m
    const double lifted = w.piece_pose(0).translation().z() - start.z();
    d.line(grasp_pose(up), over, 2.5);                       // carry 0.3 m
    const Eigen::Vector3d carried = w.piece_pose(0).translation();
    const double slip_pos = slip.max_pos_m, slip_rot = slip.max_rot_rad;
    const double tcp_pos = slip.max_tcp_pos_m, tcp_rot = slip.max_tcp_rot_rad;
    d.line(grasp_pose(over), down + Eigen::Vector3d(0, 0, 0.001), 1.5);  // set down (1 mm above the rest height)
    slip.active = false;
    w.set_gripper_setpoint(0.06, 0.0, 0.0, 0.0);            // open
    d.hold(0.6);
    d.line(grasp_pose(down + Eigen::Vector3d(0, 0, 0.001)), down + Eigen::Vector3d(0, 0, approach), 1.2);
    d.hold(0.5);

    CHECK(!d.ik_failed, "IK failed along the path");
    CHECK(lifted > 0.095, "piece rose only %.4f m", lifted);
    CHECK((carried - (start + carry + Eigen::Vector3d(0, 0, 0.1))).norm() < 2e-3, "piece carried to %.4f %.4f %.4f",
          carried.x(), carried.y(), carried.z());
    CHECK(slip_pos < 1e-3, "slip on the pads %.3g m", slip_pos);
    CHECK(slip_rot < 0.5 * M_PI / 180, "rotation on the pads %.3g rad", slip_rot);
    CHECK(tcp_pos < 1e-3, "piece moved %.3g m relative to the TCP", tcp_pos);
    CHECK(tcp_rot < 0.5 * M_PI / 180, "piece turned %.3g rad relative to the TCP", tcp_rot);
    // Placed where the hand put it: start moved by 0.3 m along y.
    const Eigen::Isometry3d Tf = w.piece_pose(0);
    Eigen::Isometry3d T_expect = sc.pieces[0].start;
    T_expect.translation() += carry;
    const double place_err = (Tf.translation() - T_expect.translation()).norm();
    const double place_rot = Eigen::AngleAxisd(T_expect.linear().transpose() * Tf.linear()).angle();
    CHECK(place_err < 0.1e-3, "placed %.3g m from the expected pose", place_err);
    CHECK(place_rot < 0.5 * M_PI / 180, "placed rotated by %.3g rad", place_rot);
    CHECK(w.gripper().held_piece < 0, "still held after opening");
    w.monitor().finish();
    CHECK(w.monitor().unplanned_total() == 0, "%ld unplanned contacts (first: %s / %s at %.3f s)",
          w.monitor().unplanned_total(),
          w.monitor().episodes().empty() ? "-" : w.monitor().name(w.monitor().episodes()[0].body_a).c_str(),
          w.monitor().episodes().empty() || w.monitor().episodes()[0].body_b < 0
              ? "-"
              : w.monitor().name(w.monitor().episodes()[0].body_b).c_str(),
          w.monitor().episodes().empty() ? 0.0 : w.monitor().episodes()[0].t_start_s);
    CHECK(w.stats().ode_messages == 0, "%ld ODE messages", w.stats().ode_messages);
    printf("# slip in the grip over lift 0.1 m + carry 0.3 m: %.3g m, %.3g deg on the pads; %.3g m, %.3g deg "
           "relative to the TCP; placed %.3g m / %.3g deg from "
           "the expected pose; grip width %.5f m force %.2f N; contacts merged %ld; physics x%.1f real time "
           "(CPU), x%.1f (wall)\n",
           slip_pos, slip_rot * 180 / M_PI, tcp_pos, tcp_rot * 180 / M_PI, place_err, place_rot * 180 / M_PI, g.width_m, g.force_n,
           w.stats().contacts_merged, w.time_s() / w.stats().step_cpu_s, w.time_s() / w.stats().step_wall_s);
    tap_end();
}

// The pads turn a held piece by +90 deg about the closing axis (TCP y) in
// the air; the piece follows them.
static void pad_rotation_case()
{
    tap_begin("the pads turn a held piece by -90 deg about the closing axis");
    // Grasp the L at its end cell (2,0,0); its other cells lie at TCP +x and
    // a negative turn swings them down, away from the palm and clear of the fingers.
    const Eigen::Vector3d start(-0.1, -0.45, 0.015);
    const Eigen::Vector3d cell(0.06, 0, 0);
    const double approach = 0.08;
    scene::Scene sc = scene_with_home('L', start, start + cell + Eigen::Vector3d(0, 0, approach));
    sim::World w(sc, sim::WorldParams(), 0.06);
    Driver d(w);
    d.hold(0.3);
    const Eigen::Vector3d grasp = w.piece_pose(0) * cell;
    d.line(grasp_pose(grasp + Eigen::Vector3d(0, 0, approach)), grasp, 1.6);
    w.set_gripper_setpoint(0.0, 0.0, 0.0, 0.0);
    d.hold(0.8);
    d.line(grasp_pose(grasp), grasp + Eigen::Vector3d(0, 0, 0.1), 1.5);
    d.hold(0.2);
    const Eigen::Isometry3d T0 = w.tcp_pose().inverse() * w.piece_pose(0);
    // Minimum-jerk ramp of the commanded rotation, 0 -> -pi/2 in 2 s, at 500 Hz.
    const double r_end = -M_PI / 2, dur = 2.0;
    const int n = (int)(dur / TICK_S);
    for (int k = 1; k <= n; k++) {
        const double s = (double)k / n;
        const double r = r_end * s * s * s * (10 - 15 * s + 6 * s * s);
        const double rd = r_end * 30 * s * s * (1 - s) * (1 - s) / dur;
        w.set_gripper_setpoint(0.0, r, rd, 0.0);
        d.hold(TICK_S);
        if (getenv("SIM_TEST_TRACE") && k % 50 == 0) {
            std::string t;
            for (int b = 0; b < w.monitor().num_bodies(); b++)
                if (w.monitor().touching(b, w.monitor().num_bodies() - 1)) t += " " + w.monitor().name(b);
            printf("# r_cmd %.3f r %.3f width %.5f touching:%s\n", r, w.gripper().rot_rad, w.gripper().width_m, t.c_str());
        }
    }
    w.set_gripper_setpoint(0.0, r_end, 0.0, 0.0);
    d.hold(0.5);
    const Eigen::Isometry3d T1 = w.tcp_pose().inverse() * w.piece_pose(0);
    // Expected: the initial grip pose turned by r_end about TCP y through the grasp point.
    const Eigen::Vector3d c0 = T0 * cell;  // grasp cell centre in the TCP frame
    Eigen::Isometry3d R = Eigen::Isometry3d::Identity();
    R.linear() = Eigen::AngleAxisd(r_end, Eigen::Vector3d::UnitY()).toRotationMatrix();
    R.translation() = c0 - R.linear() * c0;
    const Eigen::Isometry3d T_expect = R * T0;
    const double rot_err = Eigen::AngleAxisd(T_expect.linear().transpose() * T1.linear()).angle();
    const double cell_drift = (T1 * cell - T_expect * cell).norm();
    CHECK(w.gripper().held_piece == 0, "piece not held after the rotation");
    CHECK(std::fabs(w.gripper().rot_rad - r_end) < 1e-3, "pads at %.4f rad, commanded %.4f", w.gripper().rot_rad, r_end);
    CHECK(rot_err < 0.5 * M_PI / 180, "piece orientation %.3g deg off the pads' turn", rot_err * 180 / M_PI);
    CHECK(cell_drift < 1e-3, "grasped cell drifted %.3g m", cell_drift);
    CHECK(!d.ik_failed, "IK failed along the path");
    CHECK(w.stats().ode_messages == 0, "%ld ODE messages", w.stats().ode_messages);
    printf("# pad rotation -90 deg: piece follows to %.3g deg, grasped cell drifts %.3g m\n", rot_err * 180 / M_PI,
           cell_drift);
    tap_end();
}


// The wrist turns fast with a piece held by one cell: joints 4 and 6 swing
// 1.2 rad out and back at up to 2.8 rad/s. The grip centre must stay put
// (the centring bias needs the true rate of the centre offset: the sliders'
// own rate reading ignores the wrist's turn and once cancelled the bias, so
// that the pair walked 1.2 mm along the closing axis in formation 1).
static void wrist_turn_case()
{
    tap_begin("a piece held by one cell stays in the grip while the wrist turns at 2.8 rad/s");
    OneCellGrip f;
    sim::World &w = f.w;
    Driver &d = f.d;
    const SlipCtx &slip = f.slip;
    const Eigen::Vector3d grasp_meas = f.settle();
    simtest::grasp_and_lift(d, grasp_meas, f.approach, 0.15);
    CHECK(w.gripper().held_piece == 0, "piece not held after the lift");
    f.start_slip();
    // Trapezoid in each direction: 2.8 rad/s, 8 rad/s^2, 1.2 rad (joints 4 and 6 together).
    const double vmax = 2.8, acc = 8.0, D = 1.2, ta = vmax / acc, T = D / vmax + ta;
    double q0[UR5E_DOF];
    for (int i = 0; i < UR5E_DOF; i++) q0[i] = d.q_cmd[i];
    double max_centre_m = 0;
    for (int dir = 0; dir < 2; dir++) {
        const int n = (int)std::ceil(T / TICK_S);
        for (int k = 1; k <= n; k++) {
            const double t = k * TICK_S;
            double s, v;
            simtest::trapezoid(t, D, vmax, acc, &s, &v);
            const double sign = dir == 0 ? 1.0 : -1.0, base = dir == 0 ? 0.0 : D;
            double q[UR5E_DOF], qd[UR5E_DOF] = {0};
            for (int i = 0; i < UR5E_DOF; i++) q[i] = q0[i];
            q[3] += base + sign * s;
            q[5] += base + sign * s;
            qd[3] = qd[5] = sign * v;
            d.tick(q, qd);
            max_centre_m = std::max(max_centre_m, std::fabs(w.gripper().centre_offset_m));
        }
    }
    d.hold(0.3);
    CHECK(w.gripper().held_piece == 0, "piece dropped while the wrist turned");
    CHECK(max_centre_m < 0.2e-3, "grip centre walked %.3g m along the closing axis", max_centre_m);
    CHECK(slip.max_tcp_pos_m < 0.3e-3, "piece moved %.3g m relative to the TCP", slip.max_tcp_pos_m);
    printf("# wrist turn (J4+J6 1.2 rad out and back, 2.8 rad/s): grip centre max %.3g mm, piece vs TCP max %.3g mm "
           "/ %.3g deg, vs pad %.3g mm\n",
           max_centre_m * 1e3, slip.max_tcp_pos_m * 1e3, slip.max_tcp_rot_rad * 180 / M_PI, slip.max_pos_m * 1e3);
    tap_end();
}

// A piece held off its centre of mass with in-hand pose X (piece in the TCP
// frame, as a planner's grasp), set on the table so that the TCP is at
// tcp_z, grasped from above, lifted 0.15 m, then the arm swings along the
// joint direction dir (trapezoid: 2.83 rad/s, 8 rad/s^2, `dist` rad).
// Returns the piece's largest position and rotation change relative to the
// TCP during the swing. Formation plans held pieces like this and walked
// them 1-2.4 deg in the grip before the pad compliance and the friction
// anchors (WorldParams::pad_contact_soft_cfm, grip_anchor).
struct SwingResult {
    double pos_m = 1, rot_rad = 1;
    bool held = false;
};
static SwingResult held_swing(char piece, const Eigen::Isometry3d &X, double tcp_z, const double dir[UR5E_DOF],
                              double dist, const sim::WorldParams &wp)
{
    SwingResult res;
    const Eigen::Vector3d ptcp(-0.18, -0.45, tcp_z);
    const Eigen::Isometry3d Tp = grasp_pose(ptcp) * X;
    const Eigen::Vector3d ypr = Tp.linear().eulerAngles(2, 1, 0);
    const double s[3] = {Tp.translation().x(), Tp.translation().y(), Tp.translation().z()};
    const double rpy[3] = {ypr[2], ypr[1], ypr[0]};
    const double g[3] = {s[0], s[1] + 0.2, s[2]};
    scene::Scene sc = simtest::make_scene(simtest::piece_yaml_rpy(piece, s, rpy, g, rpy));
    double q_home[UR5E_DOF];
    if (!simtest::ik_tcp(sc, grasp_pose(ptcp + Eigen::Vector3d(0, 0, 0.08)), q_home)) return res;
    for (int i = 0; i < UR5E_DOF; i++) sc.home[i] = q_home[i];
    sim::World w(sc, wp, 0.06);
    Driver d(w);
    d.hold(0.3);
    const Eigen::Vector3d gm = (w.piece_pose(0) * X.inverse()).translation();
    simtest::grasp_and_lift(d, gm, 0.08, 0.15);
    if (w.gripper().held_piece != 0 || d.ik_failed) return res;
    const Eigen::Isometry3d X0 = w.tcp_pose().inverse() * w.piece_pose(0);
    const double vmax = 2.83, acc = 8.0, ta = vmax / acc, T = dist / vmax + ta;
    double q0[UR5E_DOF];
    for (int i = 0; i < UR5E_DOF; i++) q0[i] = d.q_cmd[i];
    res.pos_m = res.rot_rad = 0;
    const int n = (int)std::ceil(T / TICK_S) + 100;
    for (int k = 1; k <= n; k++) {
        const double t = k * TICK_S;
        double sp, v;
        simtest::trapezoid(t, dist, vmax, acc, &sp, &v);
        double q[UR5E_DOF], qd[UR5E_DOF];
        for (int i = 0; i < UR5E_DOF; i++) {
            q[i] = q0[i] + dir[i] * sp;
            qd[i] = dir[i] * v;
        }
        d.tick(q, qd);
        const Eigen::Isometry3d Xt = w.tcp_pose().inverse() * w.piece_pose(0);
        res.pos_m = std::max(res.pos_m, (Xt.translation() - X0.translation()).norm());
        res.rot_rad = std::max(res.rot_rad, Eigen::AngleAxisd(X0.linear().transpose() * Xt.linear()).angle());
    }
    res.held = w.gripper().held_piece == 0;
    return res;
}

static Eigen::Isometry3d in_hand(const double R_rowmajor[9], const Eigen::Vector3d &t)
{
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) X.linear()(r, c) = R_rowmajor[3 * r + c];
    X.translation() = t;
    return X;
}

static void anchor_case()
{
    tap_begin("a piece held 22 mm past the fingertips stays put in the grip through a 2 rad swing of the arm");
    // Formation 4's P (seed 1): grasped by its upper cell, the rest below the tips.
    const double R[9] = {0, 0, -1, 0, -1, 0, -1, 0, 0};
    const Eigen::Isometry3d X = in_hand(R, Eigen::Vector3d(-0.005, 0, 0.03));
    const double dir[UR5E_DOF] = {0.53, -0.45, -0.54, -1.0, 0.04, -0.23};
    sim::WorldParams wp;
    const SwingResult with = held_swing('P', X, 0.045, dir, 2.0, wp);
    wp.grip_anchor = false;
    const SwingResult without = held_swing('P', X, 0.045, dir, 2.0, wp);
    CHECK(with.held, "piece dropped during the swing");
    // largest during the swing (the anchor lags the drift by ~1/50 s); it ends at 0
    CHECK(with.pos_m < 0.1e-3, "piece moved %.3g m relative to the TCP", with.pos_m);
    CHECK(with.rot_rad < 0.02 * M_PI / 180, "piece turned %.3g deg relative to the TCP", with.rot_rad * 180 / M_PI);
    // The effect the anchors remove is real here (measured 0.25 mm / 0.33 deg).
    CHECK(without.rot_rad > 5 * with.rot_rad + 0.05 * M_PI / 180,
          "without anchors the piece turned only %.3g deg (the case no longer tests them)", without.rot_rad * 180 / M_PI);
    printf("# P swing: with anchors %.4f mm / %.4f deg, without %.3f mm / %.3f deg\n", with.pos_m * 1e3,
           with.rot_rad * 180 / M_PI, without.pos_m * 1e3, without.rot_rad * 180 / M_PI);
    tap_end();
}

static void pad_compliance_case()
{
    tap_begin("a piece held by one cell, its mass off the closing axis, stays put while base and wrist turn together");
    // Formation 3's B (seed 1): held by one cell, centre of mass 27 mm along
    // the pads and 15 mm along the closing axis from the grasp centre.
    const double R[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1};
    const Eigen::Isometry3d X = in_hand(R, Eigen::Vector3d(0.035, 0, 0));
    const double dir[UR5E_DOF] = {0.29, 0, 0, 0, 0, -1.0};
    sim::WorldParams wp;
    const SwingResult with = held_swing('B', X, 0.015, dir, 3.4, wp);
    wp.pad_contact_soft_cfm = wp.contact_soft_cfm;   // pads as stiff as everything else
    const SwingResult stiff = held_swing('B', X, 0.015, dir, 3.4, wp);
    CHECK(with.held, "piece dropped during the turn");
    CHECK(with.pos_m < 0.05e-3, "piece moved %.3g m relative to the TCP", with.pos_m);
    CHECK(with.rot_rad < 0.02 * M_PI / 180, "piece turned %.3g deg relative to the TCP", with.rot_rad * 180 / M_PI);
    CHECK(stiff.rot_rad > 0.5 * M_PI / 180, "with stiff pads the piece turned only %.3g deg (the case no longer tests them)",
          stiff.rot_rad * 180 / M_PI);
    printf("# B turn: compliant pads %.4f mm / %.4f deg, stiff pads %.3f mm / %.3f deg\n", with.pos_m * 1e3,
           with.rot_rad * 180 / M_PI, stiff.pos_m * 1e3, stiff.rot_rad * 180 / M_PI);
    tap_end();
}

int main()
{
    lift_and_carry_case();
    pad_rotation_case();
    wrist_turn_case();
    anchor_case();
    pad_compliance_case();
    return tap_done();
}
