// The planner's result as a plan file (format v1, common/wpf/FORMAT.md):
// every pose in the robot base frame (world-to-base from scene.robot_base).
#pragma once

#include "motion.hpp"
#include "task/task.hpp"
#include "wpf/wpf_writer.hpp"

#include <string>
#include <vector>

namespace plan {

wpf::Plan make_plan(const scene::Scene &sc, const AssemblyTask &task, const Arm &arm, const std::vector<Step> &steps,
                    const std::vector<std::string> &header_comments);

}  // namespace plan
