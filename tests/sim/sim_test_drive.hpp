// Driving the simulated arm in tests: joint setpoints at 500 Hz from
// ur5e_ik_nearest along straight TCP lines, like the executive's line segments.
#pragma once

#include <cmath>

#include "kin/eigen_rowmajor.hpp"
#include "sim/sim_world.hpp"

namespace simtest {

inline const double TICK_S = 0.002;  // setpoint period, as the executive's 500 Hz [s]

using kin::rowmajor_from_iso;

struct Driver {
    sim::World &w;
    Eigen::Isometry3d T_tcp_flange;    // flange in the TCP frame
    double q_cmd[UR5E_DOF];            // last commanded joints [rad]
    bool ik_failed = false;
    // per-tick hook (measures slip)
    void (*on_tick)(Driver &, void *) = nullptr;
    void *ctx = nullptr;

    explicit Driver(sim::World &world) : w(world)
    {
        double T_ft[16];
        gripper_tcp_in_flange(&w.scene().gripper, T_ft);
        T_tcp_flange = kin::iso_from_rowmajor(T_ft).inverse();
        for (int i = 0; i < UR5E_DOF; i++) q_cmd[i] = w.arm().q_rad[i];
    }
    bool ik(const Eigen::Isometry3d &T_world_tcp, double q[UR5E_DOF]) const
    {
        double T[16];
        rowmajor_from_iso(w.base_pose().inverse() * T_world_tcp * T_tcp_flange, T);
        return ur5e_ik_nearest(T, q_cmd, q) == 0;
    }
    void tick(const double q[UR5E_DOF], const double qd[UR5E_DOF])
    {
        w.set_arm_setpoint(q, qd);
        for (int i = 0; i < UR5E_DOF; i++) q_cmd[i] = q[i];
        w.step_n(std::lround(TICK_S / w.params().step_s));
        if (on_tick) on_tick(*this, ctx);
    }
    // Straight TCP line from `from` to `to` (same orientation) in duration_s,
    // with a smooth (minimum-jerk) time law.
    void line(const Eigen::Isometry3d &from, const Eigen::Vector3d &to, double duration_s)
    {
        const int n = (int)std::ceil(duration_s / TICK_S);
        double q_prev[UR5E_DOF];
        for (int i = 0; i < UR5E_DOF; i++) q_prev[i] = q_cmd[i];
        for (int k = 1; k <= n; k++) {
            const double s = (double)k / n, s2 = std::min(1.0, (double)(k + 1) / n);
            const double a = s * s * s * (10 - 15 * s + 6 * s * s), b = s2 * s2 * s2 * (10 - 15 * s2 + 6 * s2 * s2);
            Eigen::Isometry3d T = from, T2 = from;
            T.translation() = from.translation() + a * (to - from.translation());
            T2.translation() = from.translation() + b * (to - from.translation());
            double q[UR5E_DOF], q2[UR5E_DOF], qd[UR5E_DOF];
            if (!ik(T, q) || !ik(T2, q2)) {
                ik_failed = true;
                return;
            }
            for (int i = 0; i < UR5E_DOF; i++) qd[i] = (q2[i] - q_prev[i]) / (2 * TICK_S);
            if (k == n) for (int i = 0; i < UR5E_DOF; i++) qd[i] = 0;
            for (int i = 0; i < UR5E_DOF; i++) q_prev[i] = q[i];
            tick(q, qd);
        }
    }
    void hold(double duration_s)
    {
        double qd[UR5E_DOF] = {0};
        double q[UR5E_DOF];
        for (int i = 0; i < UR5E_DOF; i++) q[i] = q_cmd[i];
        for (int k = 0; k < (int)std::ceil(duration_s / TICK_S); k++) tick(q, qd);
    }
};

// Trapezoidal time law over distance dist (vmax reached, acc both ways; the
// caller's dist >= vmax^2 / acc): position *s and rate *v at time t.
inline void trapezoid(double t, double dist, double vmax, double acc, double *s, double *v)
{
    const double ta = vmax / acc, T = dist / vmax + ta;
    if (t < ta) { *s = 0.5 * acc * t * t; *v = acc * t; }
    else if (t < T - ta) { *s = 0.5 * acc * ta * ta + vmax * (t - ta); *v = vmax; }
    else if (t < T) { const double r = T - t; *s = dist - 0.5 * acc * r * r; *v = acc * r; }
    else { *s = dist; *v = 0; }
}

// Grasp frame: TCP z down (world -z), closing along world y.
inline Eigen::Isometry3d grasp_pose(const Eigen::Vector3d &p)
{
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
    T.translation() = p;
    return T;
}

// Top-down grasp at `grasp` (the TCP starts approach_m above it): descend in
// 1.6 s, wait 0.1 s, squeeze at the nominal force for 0.8 s, lift lift_m in
// 1.5 s, wait 0.2 s.
inline void grasp_and_lift(Driver &d, const Eigen::Vector3d &grasp, double approach_m, double lift_m)
{
    d.line(grasp_pose(grasp + Eigen::Vector3d(0, 0, approach_m)), grasp, 1.6);
    d.hold(0.1);
    d.w.set_gripper_setpoint(0.0, 0.0, 0.0, 0.0);
    d.hold(0.8);
    d.line(grasp_pose(grasp), grasp + Eigen::Vector3d(0, 0, lift_m), 1.5);
    d.hold(0.2);
}

// Slip in the grip: the piece's motion relative to the finger pads (what
// friction must prevent), and relative to the TCP (adds the grip centre's
// own shift: on the table, table friction holds the piece a few um off the
// palm centre against the centring bias; it centres when lifted).
// A scene with one piece whose home puts the TCP at pre_tcp in the grasp
// orientation (no long joint move needed); goal 0.1 m along y.
scene::Scene scene_with_home(char piece, const Eigen::Vector3d &start, const Eigen::Vector3d &pre_tcp);

// Joints that put the TCP at T_world_tcp (elbow up, wrist down; the robot
// base at the world origin as in make_scene). false when unreachable.
bool ik_tcp(const scene::Scene &sc, const Eigen::Isometry3d &T_world_tcp, double q[UR5E_DOF]);

}  // namespace simtest
