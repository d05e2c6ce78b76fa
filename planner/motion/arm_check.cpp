#include "arm_check.hpp"

#include "stage_world.hpp"


namespace plan {

MotionArmCheck::MotionArmCheck(const scene::Scene &sc, const MotionParams &p, double open_hand_clearance_m)
    : sc_(sc), p_(p), clearance_m_(open_hand_clearance_m), arm_(sc.robot_base, sc.gripper, sc.arm) {
    p_.verbose = false;
}

namespace {

void put(std::string &key, const void *p, size_t n) { key.append((const char *)p, n); }

void put_pose(std::string &key, const Eigen::Isometry3d &T) { put(key, T.matrix().data(), 16 * sizeof(double)); }

}  // namespace

bool MotionArmCheck::ask(bool pick, int i, uint32_t placed, const Grasp &g, const StageGrasp &sg,
                         const Eigen::Isometry3d &P, const std::vector<Eigen::Vector3d> &dirs, double place_lift_m) {
    ++queries_;
    // Exact bytes as the key: same question, same answer, no tolerance to tune.
    std::string key;
    put(key, &pick, sizeof pick);
    put(key, &i, sizeof i);
    put(key, &placed, sizeof placed);
    put(key, &g.id, sizeof g.id);
    put(key, &sg.pad_rotation_rad, sizeof sg.pad_rotation_rad);
    put_pose(key, P);
    put_pose(key, pick ? sg.T_world_tcp_pick : sg.T_world_tcp_place);
    if (!pick) {
        put(key, &sg.place_dir_mask, sizeof sg.place_dir_mask);
        put(key, &place_lift_m, sizeof place_lift_m);
        for (const Eigen::Vector3d &a : dirs) put(key, a.data(), 3 * sizeof(double));
    }
    auto it = memo_.find(key);
    if (it != memo_.end()) return it->second;

    AssemblyTask task;
    const int n = (int)sc_.pieces.size();
    auto rest = [&](int j, bool at_goal) {
        PieceTask pt;
        pt.piece = sc_.pieces[j].piece;
        pt.poses = {at_goal ? sc_.pieces[j].goal : sc_.pieces[j].start};
        task.pieces.push_back(pt);
    };
    for (int j = 0; j < n; ++j)
        if (j != i && (placed >> j & 1u)) rest(j, true);
    PieceTask own;
    own.piece = sc_.pieces[i].piece;
    Grasp g0 = g;
    g0.id = 0;
    own.grasps = {g0};
    // The held piece's pose in the hand comes from the pick TCP and pose
    // 0 (StageWorld::held), so a place question keeps the pick TCP as given.
    own.poses = {pick ? P : sg.T_world_tcp_pick * g.T_piece_tcp.inverse(), P};
    Stage st;
    st.piece = own.piece;
    st.place_directions = dirs;
    st.place_lift_m = place_lift_m;
    StageGrasp s0 = sg;
    s0.grasp = 0;
    st.feasible = {s0};
    own.stages = {st};
    task.pieces.push_back(own);
    for (int j = 0; j < n; ++j)
        if (j != i && !(placed >> j & 1u)) rest(j, false);

    StageWorld world(sc_, task);
    world.set_open_hand_clearance(clearance_m_);
    MotionStats stats;
    MotionKit kit(task, arm_, world, sc_.gripper, p_, stats);
    const bool ok = pick ? kit.pick_side_ok(0, 0) : kit.place_side_ok(0, 0);
    memo_.emplace(std::move(key), ok);
    return ok;
}

bool MotionArmCheck::can_pick(int i, uint32_t placed, const Grasp &g, const StageGrasp &sg, const Eigen::Isometry3d &A) {
    static const std::vector<Eigen::Vector3d> kNone;
    return ask(true, i, placed, g, sg, A, kNone, 0.0);
}

bool MotionArmCheck::can_place(int i, uint32_t placed, const Grasp &g, const StageGrasp &sg, const Eigen::Isometry3d &B,
                               const std::vector<Eigen::Vector3d> &dirs, double place_lift_m) {
    return ask(false, i, placed, g, sg, B, dirs, place_lift_m);
}

}  // namespace plan
