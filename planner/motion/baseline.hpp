// The baseline (issue item 9): every stage planned with a fresh OMPL
// RRTConnect and full checking (a StateValidityChecker and a motion
// validator against the stage's scene at the same resolution as the paper
// planner's path checks), the same grasps, the same approach segments.
// The grasp phase runs one RRTConnect per usable grasp (goal: the IK
// configurations of its pre-grasp), the move phase one per place direction
// (goal: the pre-target configuration).
#pragma once

#include "motion_kit.hpp"

#include <ompl/base/SpaceInformation.h>
#include <ompl/base/PlannerTerminationCondition.h>

#include <functional>

namespace plan {

class BaselinePlanner {
public:
    BaselinePlanner(const ompl::base::StateSpacePtr &space, MotionKit &kit);

    // true when every stage is planned; steps() then holds the motion.
    bool solve(const Q &home, const ompl::base::PlannerTerminationCondition &ptc);
    const std::vector<Step> &steps() const { return steps_; }
    const std::string &failure() const { return failure_; }
    std::function<void(const StageReport &)> on_stage;
    size_t last_tree_size() const { return last_tree_size_; }

private:
    // One RRTConnect query from a to any of goals, every state and motion
    // checked at moment m. path excludes a.
    bool query(const Q &a, const std::vector<Q> &goals, const Moment &m,
               const ompl::base::PlannerTerminationCondition &ptc, double budget_s, std::vector<Q> &path);
    bool grasp_stage(int s, const Q &cur, const ompl::base::PlannerTerminationCondition &ptc, double budget_s,
                     StagePlan &sp);
    bool place_stage(int s, const ompl::base::PlannerTerminationCondition &ptc, double budget_s, StagePlan &sp);
    std::string stage_name(int s) const;

    ompl::base::StateSpacePtr space_;
    MotionKit &kit_;
    ompl::RNG rng_;
    std::vector<Step> steps_;
    std::string failure_;
    size_t last_tree_size_ = 0;
};

}  // namespace plan
