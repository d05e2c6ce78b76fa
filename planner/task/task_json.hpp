// The task layer's result as JSON, for tools (planner --dump-task; schema in
// planner/README.md): per piece in assembly order its grasps, the orientation
// graph on a bare table, the chosen poses (start, intermediates, goal) and
// per stage the feasible grasps with their TCP poses and place directions.
#pragma once

#include "task.hpp"

#include <string>

namespace plan {

// The orientation graph is computed here with the task layer's own checks
// (task_detail::orientation_graph, the same PoseCheck build_task uses), not
// taken from build_task, which builds it only for pieces that need a
// re-grasp. Uses collision_stats() like any check.
std::string task_json(const scene::Scene &sc, const TaskOptions &opt, const AssemblyTask &task);

// s as a JSON string: quoted, '"' and '\\' escaped, control characters as \u00XX.
std::string json_string(const std::string &s);

}  // namespace plan
