// Arm kinematics in the world frame for the motion layer: FK of the TCP,
// analytic IK (all branches and 2 pi equivalents within the limits), the TCP
// Jacobian and the damped-least-squares straight-line stepping used for
// approaches, lifts, insertions and retreats (paper 3.3.3 / 3.3.4).
// Thin wrapper over common/kin (the one source of truth), no kinematics of its own.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <vector>

extern "C" {
#include "kin/gripper.h"
#include "kin/ur5e_kin.h"
}

#include "kin/eigen_rowmajor.hpp"

namespace plan {

using Q = std::array<double, UR5E_DOF>;   // joint angles [rad]

using kin::iso_from_rowmajor;   // kin/eigen_rowmajor.hpp
using kin::rowmajor_from_iso;

// Max-norm and Euclidean joint distances [rad].
double q_maxnorm(const Q &a, const Q &b);
double q_dist(const Q &a, const Q &b);

class Arm {
public:
    // model: the arm's table (common/kin/ur_model.h; the scene's robot.model).
    Arm(const Eigen::Isometry3d &T_world_base, const gripper_params_t &gripper,
        const ur_model_t *model = &UR_MODEL_UR5E);

    const ur_model_t *model() const { return model_; }
    bool within_limits(const Q &q) const { return ur_within_limits(model_, q.data()) != 0; }

    const Eigen::Isometry3d &T_world_base() const { return T_world_base_; }
    const Eigen::Isometry3d &T_flange_tcp() const { return T_flange_tcp_; }

    Eigen::Isometry3d tcp_world(const Q &q) const;        // TCP pose in the world
    Eigen::Isometry3d to_base(const Eigen::Isometry3d &T_world) const { return T_base_world_ * T_world; }

    // Every IK solution for a TCP pose (world), each with all joints at
    // their principal values and (if different) at the +-2 pi equivalents
    // nearest to ref; those inside (-pi, pi]^6 (the sampling box) first,
    // then by distance to ref.
    void ik_all(const Eigen::Isometry3d &T_world_tcp, const Q &ref, std::vector<Q> &out) const;
    // The solution nearest to ref (max-norm); false when none is within limits.
    bool ik_nearest(const Eigen::Isometry3d &T_world_tcp, const Q &ref, Q &out) const;

    // 6x6 geometric Jacobian of the TCP, world frame (linear rows first).
    void jacobian(const Q &q, Eigen::Matrix<double, 6, 6> &J) const;
    // Smallest singular value of the TCP Jacobian [m/rad] (0 at a singularity).
    double sigma_min(const Q &q) const;
    bool sigma_min_above(const Q &q, double s) const;   // sigma_min(q) > s, cheaper

    // Damped-least-squares step towards a TCP pose from q (one resolved-rate
    // solve, iterated until the pose error is below tol or iters run out).
    // Returns false when it does not converge.
    bool dls_solve(const Eigen::Isometry3d &T_world_tcp, Q &q, double damping, int iters,
                   double tol_pos_m, double tol_rot_rad) const;

private:
    Eigen::Isometry3d T_world_base_, T_base_world_;
    Eigen::Isometry3d T_flange_tcp_, T_tcp_flange_;
    double tcp_in_flange_rm_[16];
    const ur_model_t *model_;
};

// Interpolation between two TCP poses: position linear, orientation slerp,
// both with the same parameter s in [0,1] (the same convention as the
// executive's line tracking and the plan checker).
Eigen::Isometry3d interpolate_pose(const Eigen::Isometry3d &A, const Eigen::Isometry3d &B, double s);

// 6-vector pose error target - current (position, then rotation vector), world frame.
Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d &current, const Eigen::Isometry3d &target);

}  // namespace plan
