// common/kin/ur5e_dyn (RNEA) against the ODE arm: the joint torques the sim
// reports match the model's in quasi-static poses and along a moving joint
// trajectory (the inertial terms); a held piece's weight reaches the arm
// (WorldParams::hand_wrench_to_arm) and matches the piece as a payload at
// the TCP; pressing the held piece on the table shows as a residual.
#include <cmath>
#include <cstdio>

#include "sim/sim_world.hpp"
#include "sim_test_drive.hpp"
#include "sim_test_scene.hpp"
#include "tap.h"

using simtest::Driver;

static const double G_BASE[3] = {0, 0, -UR5E_GRAVITY_M_S2};

static ur5e_dyn_model_t hand_model(const scene::Scene &sc)
{
    ur5e_dyn_model_t m;
    if (ur5e_dyn_model_ur5e(&m) != 0 || ur5e_dyn_add_gripper(&m, &sc.gripper) != 0) std::abort();
    return m;
}

static scene::Scene test_scene()
{
    return simtest::make_scene(simtest::piece_yaml('V', 0.4, 0.4, 0.015, 0, 0.4, 0.4, 0.015, 0));
}

// Window means as the executive forms them (25 Hz EFF and VEL samples = 20
// ticks): per tick the model's gravity and velocity torques at the measured
// q (qd by differences), averaged over the window, plus the inertial torque
// M(q_mid) a of the window's mean acceleration a (from the VEL samples at
// its ends), against the sim's mean torque over the window.
struct WindowCheck {
    const ur5e_dyn_model_t *m;
    int per_window = 20;
    double q1[UR5E_DOF] = {0};                        // measured q one tick back
    double qd0[UR5E_DOF] = {0}, qmid[UR5E_DOF] = {0}; // VEL at the window's start, q at its middle
    int have = 0, n = 0;
    double sum[UR5E_DOF] = {0}, int0[UR5E_DOF] = {0};
    double worst[UR5E_DOF] = {0}, sumsq = 0;
    long windows = 0;
    bool inertia = true;  // false: gravity only
    void tick(const sim::ArmState &a)
    {
        const double dt = simtest::TICK_S;
        if (have > 1) {
            double qd[UR5E_DOF], tau[UR5E_DOF];
            for (int i = 0; i < UR5E_DOF; i++) qd[i] = (a.q_rad[i] - q1[i]) / dt;
            ur5e_inverse_dynamics(m, a.q_rad.data(), inertia ? qd : nullptr, nullptr, G_BASE, tau);
            for (int i = 0; i < UR5E_DOF; i++) sum[i] += tau[i];
            if (++n == per_window / 2)
                for (int i = 0; i < UR5E_DOF; i++) qmid[i] = a.q_rad[i];
            if (n == per_window) {
                double acc[UR5E_DOF], tin[UR5E_DOF];
                const double zero[3] = {0, 0, 0};
                for (int i = 0; i < UR5E_DOF; i++) acc[i] = (a.qd_rad_s[i] - qd0[i]) / (n * dt);
                ur5e_inverse_dynamics(m, qmid, nullptr, acc, zero, tin);
                for (int i = 0; i < UR5E_DOF; i++) {
                    const double meas = (a.torque_int_n_m_s[i] - int0[i]) / (n * dt);
                    const double e = meas - sum[i] / n - (inertia ? tin[i] : 0.0);
                    worst[i] = std::max(worst[i], std::fabs(e));
                    sumsq += e * e;
                }
                windows++;
                n = 0;
            }
        }
        if (n == 0) {
            for (int i = 0; i < UR5E_DOF; i++) {
                int0[i] = a.torque_int_n_m_s[i];
                qd0[i] = a.qd_rad_s[i];
                sum[i] = 0;
            }
        }
        for (int i = 0; i < UR5E_DOF; i++) q1[i] = a.q_rad[i];
        have++;
    }
};

// Minimum-jerk joint move q0 -> q1 in T seconds at 500 Hz, each tick judged by wc.
static void joint_move(Driver &d, const double q0[UR5E_DOF], const double q1[UR5E_DOF], double T, WindowCheck *wc)
{
    const int ticks = (int)std::ceil(T / simtest::TICK_S);
    for (int k = 1; k <= ticks; k++) {
        const double t = k * simtest::TICK_S, s = t / T;
        const double p = s * s * s * (10 - 15 * s + 6 * s * s), pd = 30 * s * s * (1 - s) * (1 - s) / T;
        double q[UR5E_DOF], qd[UR5E_DOF];
        for (int i = 0; i < UR5E_DOF; i++) {
            q[i] = q0[i] + p * (q1[i] - q0[i]);
            qd[i] = pd * (q1[i] - q0[i]);
        }
        d.tick(q, qd);
        if (wc) wc->tick(d.w.arm());
    }
}

static const double POSES[][UR5E_DOF] = {
    {0, -1.5708, 1.5708, -1.5708, -1.5708, 0},
    {0.5, -1.2, 1.2, -1.5, -1.5708, 0.3},
    {-0.7, -2.0, 1.9, -1.2, -1.2, 1.0},
    {1.2, -1.0, 0.8, -2.0, -1.9, -0.5},
    {0.0, -1.5708, 0.0, -1.5708, 0.0, 0.0},   // stretched up: gravity mostly on the axes
    {2.0, -0.6, 0.6, -1.0, -1.0, 0.0},        // shoulder loaded forward
};
#define NUM_POSES (int)(sizeof POSES / sizeof POSES[0])

static void static_case()
{
    tap_begin("quasi-static poses: the sim's joint torques are the model's gravity torques");
    const scene::Scene sc = test_scene();
    sim::World w(sc, sim::WorldParams(), 0.06);
    Driver d(w);
    const ur5e_dyn_model_t m = hand_model(sc);
    const double tol[UR5E_DOF] = {0.02, 0.05, 0.05, 0.02, 0.02, 0.02};  // [N m]
    double q_prev[UR5E_DOF];
    for (int i = 0; i < UR5E_DOF; i++) q_prev[i] = w.arm().q_rad[i];
    for (int p = 0; p < NUM_POSES; p++) {
        joint_move(d, q_prev, POSES[p], 2.0, nullptr);
        d.hold(0.5);
        double tau[UR5E_DOF], worst = 0;
        ur5e_inverse_dynamics(&m, w.arm().q_rad.data(), nullptr, nullptr, G_BASE, tau);
        for (int i = 0; i < UR5E_DOF; i++) {
            const double e = w.arm().torque_n_m[i] - tau[i];
            worst = std::max(worst, std::fabs(e));
            CHECK(std::fabs(e) < tol[i], "pose %d joint %d: sim %.4f N m, model %.4f N m", p, i + 1,
                  w.arm().torque_n_m[i], tau[i]);
        }
        printf("# pose %d: sim %.3f %.3f %.3f %.3f %.3f %.3f N m, largest difference %.4f N m\n", p,
               w.arm().torque_n_m[0], w.arm().torque_n_m[1], w.arm().torque_n_m[2], w.arm().torque_n_m[3],
               w.arm().torque_n_m[4], w.arm().torque_n_m[5], worst);
        for (int i = 0; i < UR5E_DOF; i++) q_prev[i] = POSES[p][i];
    }
    tap_end();
}

static void motion_case()
{
    tap_begin("moving: the sim's 40 ms mean joint torques follow the model's inertial and gravity torques");
    const scene::Scene sc = test_scene();
    const ur5e_dyn_model_t m = hand_model(sc);
    WindowCheck full, grav;
    full.m = grav.m = &m;
    grav.inertia = false;
    for (WindowCheck *wc : {&full, &grav}) {
        sim::World w(sc, sim::WorldParams(), 0.06);
        Driver d(w);
        double q_prev[UR5E_DOF];
        for (int i = 0; i < UR5E_DOF; i++) q_prev[i] = w.arm().q_rad[i];
        // 1.2 s per move: peak rates ~2 rad/s, accelerations ~7 rad/s^2
        for (int p = 1; p < NUM_POSES; p++) {
            joint_move(d, q_prev, POSES[p], 1.2, wc);
            for (int i = 0; i < UR5E_DOF; i++) q_prev[i] = POSES[p][i];
        }
    }
    const double tol[UR5E_DOF] = {0.3, 0.4, 0.2, 0.05, 0.05, 0.02};  // [N m] (measured 0.16 0.26 0.10 0.013 0.010 0.001)
    for (int i = 0; i < UR5E_DOF; i++) {
        CHECK(full.worst[i] < tol[i], "joint %d: |sim - model| up to %.4f N m while moving", i + 1, full.worst[i]);
        CHECK(grav.worst[i] > 3.0 * full.worst[i] || grav.worst[i] < 0.02,
              "joint %d: gravity alone is as good (%.4f vs %.4f N m): the inertial terms did not matter", i + 1,
              grav.worst[i], full.worst[i]);
    }
    printf("# moving, full model: largest |sim - model| %.4f %.4f %.4f %.4f %.4f %.4f N m, rms %.4f N m over %ld "
           "windows; gravity only: %.3f %.3f %.3f %.3f %.3f %.3f N m\n",
           full.worst[0], full.worst[1], full.worst[2], full.worst[3], full.worst[4], full.worst[5],
           std::sqrt(full.sumsq / (6.0 * full.windows)), full.windows, grav.worst[0], grav.worst[1], grav.worst[2],
           grav.worst[3], grav.worst[4], grav.worst[5]);
    tap_end();
}

// A held piece: the arm carries its weight; pressed on the table, the
// residual shows the push.
static void payload_case()
{
    tap_begin("a held piece's weight reaches the joints; pressing it on the table shows as a residual");
    const Eigen::Vector3d start(-0.18, -0.45, 0.015);
    const scene::Scene sc = simtest::scene_with_home('L', start, start + Eigen::Vector3d(0.03, 0, 0.08));
    sim::World w(sc, sim::WorldParams(), 0.06);
    Driver d(w);
    d.hold(0.3);
    const Eigen::Vector3d grasp = w.piece_pose(0) * Eigen::Vector3d(0.03, 0, 0);
    simtest::grasp_and_lift(d, grasp, 0.08, 0.05);
    d.hold(0.5);
    const ur5e_dyn_model_t bare = hand_model(sc);
    ur5e_dyn_model_t held = bare;
    // the piece's COM in the flange frame, from the poses the sim reports
    const Eigen::Isometry3d T_fl = w.link_frame(UR5E_DOF);
    double com_cells[3];
    soma_com_cells(soma_piece('L'), com_cells);
    const Eigen::Vector3d com_f =
        T_fl.inverse() * (w.piece_pose(0) * (sc.cube * Eigen::Vector3d(com_cells[0], com_cells[1], com_cells[2])));
    const double mass = soma_piece_mass_kg(soma_piece('L'), sc.cube, SOMA_DENSITY_KG_M3);
    const double c[3] = {com_f.x(), com_f.y(), com_f.z()};
    CHECK(ur5e_dyn_add_to_flange(&held, mass, c, nullptr) == 0, "add payload");
    double tb[UR5E_DOF], th[UR5E_DOF], rb = 0, rh = 0;
    ur5e_inverse_dynamics(&bare, w.arm().q_rad.data(), nullptr, nullptr, G_BASE, tb);
    ur5e_inverse_dynamics(&held, w.arm().q_rad.data(), nullptr, nullptr, G_BASE, th);
    for (int i = 0; i < UR5E_DOF; i++) {
        rb = std::max(rb, std::fabs(w.arm().torque_n_m[i] - tb[i]));
        rh = std::max(rh, std::fabs(w.arm().torque_n_m[i] - th[i]));
    }
    CHECK(w.gripper().held_piece == 0, "piece not held");
    CHECK(rh < 0.02, "with the payload the residual is %.4f N m", rh);
    CHECK(rb > 3.0 * rh && rb > 0.05, "without the payload the residual is only %.4f N m (with: %.4f)", rb, rh);
    // press: 3 mm below where the piece rested on the table
    const Eigen::Vector3d up = grasp + Eigen::Vector3d(0, 0, 0.05);
    d.line(simtest::grasp_pose(up), grasp - Eigen::Vector3d(0, 0, 0.003), 1.0);
    d.hold(0.2);
    double rp = 0;
    ur5e_inverse_dynamics(&held, w.arm().q_rad.data(), nullptr, nullptr, G_BASE, th);
    for (int i = 0; i < UR5E_DOF; i++) rp = std::max(rp, std::fabs(w.arm().torque_n_m[i] - th[i]));
    CHECK(rp > 0.5, "pressed 3 mm into the table, the residual is only %.4f N m", rp);
    printf("# piece L %.4f kg held: residual %.4f N m with it as the payload, %.4f N m without; pressed 3 mm into the "
           "table: %.3f N m\n",
           mass, rh, rb, rp);
    tap_end();
}

int main()
{
    static_case();
    motion_case();
    payload_case();
    return tap_done();
}
