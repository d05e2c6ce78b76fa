// build_task: reachability by the arm, not only the hand: the installed
// ArmCheck (the motion layer's prefilter, one predicate for both layers),
// else (the task layer alone) an IK solution free of collisions with a free
// straight TCP line to the pre-grasp or the pre-target; and how easy a TCP
// pose is for the arm.
#include "task_builder.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace plan {
namespace task_detail {

bool Builder::config_free(const double q[UR5E_DOF], double width, const HeldPiece &held, const ShapeSet &pieces) const
{
    if (!ur_within_limits(sc_.arm, q)) return false;
    rm_.pose(q, width, held, rp_);
    RobotModel::Margins m;
    m.arm = opt_.reach_arm_margin_m;
    m.hand = opt_.reach_hand_margin_m;
    m.held = opt_.reach_held_margin_m;
    return !rm_.self_collides(rp_) && !rm_.env_collides(rp_, statics_, m) && !rm_.env_collides(rp_, pieces, m);
}

// A straight TCP line from q0 (at T0) to T1, followed with the nearest IK
// solution at steps of at most kLineStep_m / kLineStepRot_rad, every step
// collision-free and without a branch jump.
bool Builder::line_free(const double q0[UR5E_DOF], const Eigen::Isometry3d &T0, const Eigen::Isometry3d &T1, double width,
               const HeldPiece &held, const ShapeSet &pieces) const
{
    constexpr double kLineStep_m = 0.01, kLineStepRot_rad = 0.05, kMaxJointStep_rad = 0.3;
    const Eigen::Quaterniond qa(T0.linear()), qb(T1.linear());
    const double dist = (T1.translation() - T0.translation()).norm();
    const double ang = qa.angularDistance(qb);
    const int n = std::max(1, (int)std::ceil(std::max(dist / kLineStep_m, ang / kLineStepRot_rad)));
    double q[UR5E_DOF], qn[UR5E_DOF], Tb[16];
    std::copy(q0, q0 + UR5E_DOF, q);
    for (int k = 1; k <= n; k++) {
        const double t = (double)k / n;
        Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
        T.linear() = qa.slerp(t, qb).toRotationMatrix();
        T.translation() = (1 - t) * T0.translation() + t * T1.translation();
        rm_.flange_in_base(T, Tb);
        if (ur_ik_nearest(sc_.arm, Tb, q, qn) != 0) return false;
        for (int j = 0; j < UR5E_DOF; j++)
            if (std::fabs(qn[j] - q[j]) > kMaxJointStep_rad) return false;
        if (!config_free(qn, width, held, pieces)) return false;
        std::copy(qn, qn + UR5E_DOF, q);
    }
    return true;
}

// Some IK branch at T (free) from which the line to T_far is free.
bool Builder::reach_with_line(const Eigen::Isometry3d &T, const Eigen::Isometry3d &T_far, double width, const HeldPiece &held,
                     const ShapeSet &pieces) const
{
    double Tb[16], sols[UR5E_MAX_IK_SOLUTIONS][UR5E_DOF];
    rm_.flange_in_base(T, Tb);
    const int n = ur_ik(sc_.arm, Tb, sc_.home[0], sc_.home[5], sols);
    for (int s = 0; s < n; s++) {
        double q[UR5E_DOF];
        // the 2 pi equivalent nearest to home within the limits
        if (ur_ik_nearest(sc_.arm, Tb, sols[s], q) != 0) continue;
        if (!config_free(q, width, held, pieces)) continue;
        if (line_free(q, T, T_far, width, held, pieces)) return true;
    }
    return false;
}

// Pick side: open hand at the grasp with a free line back to the pre-grasp
// (pieces_with_own has the piece at its pick pose).
bool Builder::pick_reachable(const Grasp &g, const Eigen::Isometry3d &T_tcp, const ShapeSet &pieces_with_own) const
{
    if (!opt_.check_reachability) return true;
    Eigen::Isometry3d pre = T_tcp;
    pre.translation() -= opt_.pregrasp_distance_m * T_tcp.linear().col(2);
    return reach_with_line(T_tcp, pre, g.open_width_m, HeldPiece{}, pieces_with_own);
}

// Place side: holding the piece (closed hand) at the place, with a free
// line back to the pre-target of some usable place direction (pieces
// without the piece itself).
bool Builder::place_reachable(char c, const Grasp &g, const StageGrasp &sg, const Stage &st, const ShapeSet &pieces) const
{
    if (!opt_.check_reachability) return true;
    HeldPiece h;
    h.part = &sc_.part(c);
    h.T_tcp_piece = rot_y(sg.pad_rotation_rad) * g.T_piece_tcp.inverse();
    for (size_t k = 0; k < st.place_directions.size() && k < 32; k++) {
        if (!(sg.place_dir_mask >> k & 1u)) continue;
        const Eigen::Vector3d &a = st.place_directions[k];
        Eigen::Isometry3d T_ins = sg.T_world_tcp_place;
        if (std::fabs(a.z()) < 0.5) T_ins.translation().z() += st.place_lift_m;
        Eigen::Isometry3d T_pre = T_ins;
        T_pre.translation() -= opt_.preasm_distance_m * a;
        if (reach_with_line(T_ins, T_pre, g.width_m, h, pieces)) return true;
    }
    return false;
}

// How easy a TCP pose is for the arm: straight down best (2), a side
// approach by how well it points away from the robot base (0..1).
double Builder::tcp_score(const Eigen::Isometry3d &T) const
{
    const Eigen::Vector3d z = T.linear().col(2);
    if (z.z() < -0.99) return 2.0;
    Eigen::Vector2d r = T.translation().head<2>() - sc_.robot_base.translation().head<2>();
    Eigen::Vector2d zh = z.head<2>();
    if (r.norm() < 1e-9 || zh.norm() < 1e-9) return 0.0;
    return 0.5 * (1.0 + zh.normalized().dot(r.normalized()));
}

// The arm's pick half of sg at A (ArmCheck::can_pick): the installed
// predicate (the motion layer's), else this file's coarser check.
bool Builder::arm_pick(int i, uint32_t placed, const Grasp &g, const StageGrasp &sg, const Eigen::Isometry3d &A,
                       const ShapeSet &atA)
{
    if (!opt_.check_reachability) return true;
    if (opt_.arm) return opt_.arm->can_pick(i, placed, g, sg, A);
    return pick_reachable(g, sg.T_world_tcp_pick, atA);
}

// The place half of sg at B with the stage's directions (ArmCheck::can_place).
bool Builder::arm_place(int i, uint32_t placed, const Grasp &g, const StageGrasp &sg, const Stage &st,
                        const Eigen::Isometry3d &B, const ShapeSet &others)
{
    if (!opt_.check_reachability) return true;
    if (opt_.arm) return opt_.arm->can_place(i, placed, g, sg, B, st.place_directions, st.place_lift_m);
    return place_reachable(sc_.pieces[i].piece, g, sg, st, others);
}

// -1 when no grasp of the stage is reachable at both ends (A to B); else the
// best tcp_score (of the place TCP when by_place, of the pick TCP otherwise)
// among the reachable ones.
double Builder::stage_score(int i, const Stage &st, const Eigen::Isometry3d &A, const Eigen::Isometry3d &B,
                            uint32_t placed, bool by_place)
{
    if (st.feasible.empty()) return -1.0;
    std::vector<std::pair<double, int>> order;
    for (int k = 0; k < (int)st.feasible.size(); k++) {
        const StageGrasp &sg = st.feasible[k];
        order.emplace_back(-tcp_score(by_place ? sg.T_world_tcp_place : sg.T_world_tcp_pick), k);
    }
    std::stable_sort(order.begin(), order.end());
    if (!opt_.check_reachability) return -order.front().first;
    const PieceData &d = data(sc_.pieces[i].piece);
    const ShapeSet atA = pieces_without(i, placed, &A), others = pieces_without(i, placed, nullptr);
    for (const auto &o : order) {
        const StageGrasp &sg = st.feasible[o.second];
        const Grasp &g = d.G[sg.grasp];
        if (arm_pick(i, placed, g, sg, A, atA) && arm_place(i, placed, g, sg, st, B, others)) return -o.first;
    }
    return -1.0;
}

}  // namespace task_detail
}  // namespace plan
