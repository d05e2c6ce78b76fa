// The task layer's reachability predicate (task.hpp ArmCheck) answered by
// the motion layer's own prefilter: a one-stage task with the piece between
// the pieces as the query says, its StageWorld and a MotionKit, asked
// pick_side_ok / place_side_ok. So the task layer's grasp, order and
// re-grasp search and the certificate route around exactly the grasps the
// motion layer would refuse (MotionKit::usable). Answers are memoised.
#pragma once

#include "arm.hpp"
#include "motion_kit.hpp"
#include "task/task.hpp"

#include <map>
#include <string>

namespace plan {

class MotionArmCheck : public ArmCheck {
public:
    // p and open_hand_clearance_m: the motion layer's (main.cpp); sc outlives this.
    MotionArmCheck(const scene::Scene &sc, const MotionParams &p, double open_hand_clearance_m);

    bool can_pick(int i, uint32_t placed, const Grasp &g, const StageGrasp &sg, const Eigen::Isometry3d &A) override;
    bool can_place(int i, uint32_t placed, const Grasp &g, const StageGrasp &sg, const Eigen::Isometry3d &B,
                   const std::vector<Eigen::Vector3d> &dirs, double place_lift_m) override;

    uint64_t queries() const { return queries_; }   // asked, memo hits included
    uint64_t evaluated() const { return (uint64_t)memo_.size(); }

private:
    // The one-stage task: placed pieces first (at their goals), piece i
    // (from A to B, the one stage with grasp g), then the rest at their starts.
    bool ask(bool pick, int i, uint32_t placed, const Grasp &g, const StageGrasp &sg, const Eigen::Isometry3d &P,
             const std::vector<Eigen::Vector3d> &dirs, double place_lift_m);

    const scene::Scene &sc_;
    MotionParams p_;
    double clearance_m_;
    Arm arm_;
    std::map<std::string, bool> memo_;
    uint64_t queries_ = 0;
};

}  // namespace plan
