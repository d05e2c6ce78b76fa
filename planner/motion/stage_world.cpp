#include "stage_world.hpp"

namespace plan {

StageWorld::StageWorld(const scene::Scene &sc, const AssemblyTask &task)
    : task_(task), robot_(sc), static_(static_environment(sc)) {
    const int P = (int)task.pieces.size();
    for (int i = 0; i < P; ++i) {
        const PieceTask &pt = task.pieces[i];
        for (const Stage &st : pt.stages) {
            StageInfo info;
            info.piece = &pt;
            info.stage = &st;
            info.part = &sc.part(pt.piece);
            ShapeSet others;
            for (int o = 0; o < P; ++o) {
                if (o == i) continue;
                const PieceTask &ot = task.pieces[o];
                info.reach.add_piece(sc.part(ot.piece), o < i ? ot.poses.back() : ot.poses.front(), sc.cube);
            }
            info.carry = info.reach;
            info.leave = info.reach;
            info.reach.add_piece(sc.part(pt.piece), pt.poses[st.k_from], sc.cube);
            info.leave.add_piece(sc.part(pt.piece), pt.poses[st.k_to], sc.cube);
            stages_.push_back(std::move(info));
        }
    }
    for (const PieceTask &pt : task.pieces) done_.add_piece(sc.part(pt.piece), pt.poses.back(), sc.cube);
}

HeldPiece StageWorld::held(const Moment &m) const {
    HeldPiece h;
    if (m.phase != Phase::Carry || m.stage >= (int)stages_.size() || m.grasp < 0) return h;
    const StageInfo &si = stages_[m.stage];
    const StageGrasp &g = si.stage->feasible[m.grasp];
    h.part = si.part;
    // The pads turn the piece about TCP y (gripper.h, right-hand rule).
    h.T_tcp_piece = Eigen::AngleAxisd(m.pad_rot_rad, Eigen::Vector3d::UnitY()) *
                    (g.T_world_tcp_pick.inverse() * si.piece->poses[si.stage->k_from]);
    return h;
}

const ShapeSet &StageWorld::pieces(const Moment &m) const {
    if (m.stage >= (int)stages_.size()) return done_;
    const StageInfo &si = stages_[m.stage];
    switch (m.phase) {
    case Phase::Reach: return si.reach;
    case Phase::Carry: return si.carry;
    case Phase::Leave: return si.leave;
    }
    return si.reach;
}

bool StageWorld::collides(const RobotPose &rp, const ShapeSet &set, double hand_margin, double held_margin,
                          std::string *why) {
    std::string hit;
    if (set.intersects_any(rp.held, held_margin, &hit)) {
        if (why) *why = "held piece vs " + hit;
        return true;
    }
    if (set.intersects_any(rp.hand, hand_margin, &hit)) {
        if (why) *why = "hand vs " + hit;
        return true;
    }
    if (set.intersects_any(rp.arm, kArmMargin, &hit)) {
        if (why) *why = "arm vs " + hit;
        return true;
    }
    return false;
}

bool StageWorld::static_ok(const Q &q, const Moment &m) {
    robot_.pose(q.data(), m.width_m, held(m), rp_);
    return !robot_.self_collides(rp_) && !collides(rp_, static_, kHandMargin, kHeldMargin, nullptr);
}

bool StageWorld::full_ok(const Q &q, const Moment &m) {
    robot_.pose(q.data(), m.width_m, held(m), rp_);
    return !robot_.self_collides(rp_) && !collides(rp_, static_, kHandMargin, kHeldMargin, nullptr) && !collides(rp_, pieces(m), hand_margin(m), held_margin(m), nullptr);
}

std::string StageWorld::explain(const Q &q, const Moment &m) {
    robot_.pose(q.data(), m.width_m, held(m), rp_);
    std::string why;
    if (!ur_within_limits(robot_.model(), q.data())) return "joint limit";
    if (robot_.self_collides(rp_, 1e-6, &why)) return "self: " + why;
    if (collides(rp_, static_, kHandMargin, kHeldMargin, &why)) return why;
    if (collides(rp_, pieces(m), hand_margin(m), held_margin(m), &why)) return why;
    return "";
}

}  // namespace plan
