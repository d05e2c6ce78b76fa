// GCC 12 warns inside Eigen's self-adjoint products used by the eigenvalue
// solver (a known false positive); the warning is raised in Eigen's headers,
// so it is silenced for them here, before they are included.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "arm.hpp"
#include "profile.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace plan {

double q_maxnorm(const Q &a, const Q &b) {
    double m = 0.0;
    for (int i = 0; i < UR5E_DOF; ++i) m = std::max(m, std::fabs(a[i] - b[i]));
    return m;
}

double q_dist(const Q &a, const Q &b) {
    double s = 0.0;
    for (int i = 0; i < UR5E_DOF; ++i) s += (a[i] - b[i]) * (a[i] - b[i]);
    return std::sqrt(s);
}

Arm::Arm(const Eigen::Isometry3d &T_world_base, const gripper_params_t &gripper, const ur_model_t *model)
    : T_world_base_(T_world_base), T_base_world_(T_world_base.inverse()), model_(model) {
    gripper_tcp_in_flange(&gripper, tcp_in_flange_rm_);
    T_flange_tcp_ = iso_from_rowmajor(tcp_in_flange_rm_);
    T_tcp_flange_ = T_flange_tcp_.inverse();
}

Eigen::Isometry3d Arm::tcp_world(const Q &q) const {
    double T[16];
    ur_fk(model_, q.data(), T);
    return T_world_base_ * iso_from_rowmajor(T) * T_flange_tcp_;
}

void Arm::ik_all(const Eigen::Isometry3d &T_world_tcp, const Q &ref, std::vector<Q> &out) const {
    prof::Scope timed(prof::Kinematics);
    out.clear();
    double T[16];
    rowmajor_from_iso(T_base_world_ * T_world_tcp * T_tcp_flange_, T);
    double sols[UR5E_MAX_IK_SOLUTIONS][UR5E_DOF];
    const int n = ur_ik(model_, T, ref[0], ref[5], sols);
    for (int s = 0; s < n; ++s) {
        // Each solution twice: with every joint at its principal value in
        // (-pi, pi] (inside the planner's sampling box), and with every joint
        // at the 2 pi equivalent nearest to ref (joints are independent).
        Q principal, nearest;
        bool ok = true;
        for (int j = 0; j < UR5E_DOF; ++j) {
            principal[j] = sols[s][j];
            double best = 0.0, best_d = INFINITY;
            for (int k = -1; k <= 1; ++k) {
                const double v = sols[s][j] + 2.0 * M_PI * k;
                if (v < model_->q_min_rad[j] || v > model_->q_max_rad[j]) continue;
                const double d = std::fabs(v - ref[j]);
                if (d < best_d) { best_d = d; best = v; }
            }
            if (!std::isfinite(best_d)) { ok = false; break; }
            nearest[j] = best;
        }
        if (!ok) continue;
        out.push_back(principal);
        if (q_maxnorm(principal, nearest) > 1e-12) out.push_back(nearest);
    }
    // In-box solutions first (the tree lives there), then by distance to ref.
    auto in_box = [](const Q &q) {
        for (int j = 0; j < UR5E_DOF; ++j)
            if (std::fabs(q[j]) > M_PI) return false;
        return true;
    };
    std::stable_sort(out.begin(), out.end(), [&](const Q &a, const Q &b) {
        const bool ia = in_box(a), ib = in_box(b);
        if (ia != ib) return ia;
        return q_dist(a, ref) < q_dist(b, ref);
    });
}

bool Arm::ik_nearest(const Eigen::Isometry3d &T_world_tcp, const Q &ref, Q &out) const {
    prof::Scope timed(prof::Kinematics);
    double T[16];
    rowmajor_from_iso(T_base_world_ * T_world_tcp * T_tcp_flange_, T);
    return ur_ik_nearest(model_, T, ref.data(), out.data()) == 0;
}

void Arm::jacobian(const Q &q, Eigen::Matrix<double, 6, 6> &J) const {
    prof::Scope timed(prof::Kinematics);
    double Jr[36];
    ur_jacobian(model_, q.data(), tcp_in_flange_rm_, Jr);
    for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 6; ++c) J(r, c) = Jr[6 * r + c];
    // Base frame -> world frame: rotate both the linear and the angular rows.
    const Eigen::Matrix3d R = T_world_base_.linear();
    J.topRows<3>() = R * J.topRows<3>();
    J.bottomRows<3>() = R * J.bottomRows<3>();
}

double Arm::sigma_min(const Q &q) const {
    prof::Scope timed(prof::Kinematics);
    // One implementation for every program (common/kin); a rotation of the
    // base does not change the singular values, so the base-frame J serves.
    double Jr[36];
    ur_jacobian(model_, q.data(), tcp_in_flange_rm_, Jr);
    return ur5e_sigma_min(Jr);
}

bool Arm::sigma_min_above(const Q &q, double s) const {
    prof::Scope timed(prof::Kinematics);
    double Jr[36];
    ur_jacobian(model_, q.data(), tcp_in_flange_rm_, Jr);
    return ur5e_sigma_min_above(Jr, s) != 0;
}

Eigen::Matrix<double, 6, 1> pose_error(const Eigen::Isometry3d &current, const Eigen::Isometry3d &target) {
    Eigen::Matrix<double, 6, 1> e;
    e.head<3>() = target.translation() - current.translation();
    const Eigen::AngleAxisd aa(target.linear() * current.linear().transpose());
    e.tail<3>() = aa.axis() * aa.angle();
    return e;
}

bool Arm::dls_solve(const Eigen::Isometry3d &T_world_tcp, Q &q, double damping, int iters,
                    double tol_pos_m, double tol_rot_rad) const {
    prof::Scope timed(prof::Kinematics);
    Eigen::Matrix<double, 6, 6> J;
    for (int it = 0; it <= iters; ++it) {
        const Eigen::Matrix<double, 6, 1> e = pose_error(tcp_world(q), T_world_tcp);
        if (e.head<3>().norm() < tol_pos_m && e.tail<3>().norm() < tol_rot_rad) return true;
        if (it == iters) break;
        jacobian(q, J);
        // dq = J^T (J J^T + lambda^2 I)^-1 e : bounded steps near singularities.
        const Eigen::Matrix<double, 6, 6> A =
            J * J.transpose() + damping * damping * Eigen::Matrix<double, 6, 6>::Identity();
        const Eigen::Matrix<double, 6, 1> dq = J.transpose() * A.ldlt().solve(e);
        for (int j = 0; j < UR5E_DOF; ++j) q[j] += dq[j];
    }
    return false;
}

Eigen::Isometry3d interpolate_pose(const Eigen::Isometry3d &A, const Eigen::Isometry3d &B, double s) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() = (1.0 - s) * A.translation() + s * B.translation();
    const Eigen::Quaterniond qa(A.linear()), qb(B.linear());
    X.linear() = qa.slerp(s, qb).normalized().toRotationMatrix();
    return X;
}

}  // namespace plan
