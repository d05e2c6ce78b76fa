// The motion layer of the integrated assembly planner: what it produces
// (a sequence of motion steps, each tagged with the moment whose scene it was
// checked against) and the counters the benchmarks read.
#pragma once

#include "arm.hpp"
#include "moment.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace plan {

// One step of the final motion, in execution order.
struct Step {
    enum Kind { Joint, Line, Grip, Pick, Place } kind = Joint;
    // Joint: the waypoints after the current configuration (>= 1).
    // Line: the configurations the planner stepped through, the last one is
    //       the expected configuration at the target.
    std::vector<Q> q;
    Eigen::Isometry3d to = Eigen::Isometry3d::Identity();  // Line: target TCP pose (world)
    double speed_m_s = 0.0;     // Line: TCP speed [m/s]
    int contact = 0;            // Line: which end is near a piece (WPF_CONTACT_START 1 / END 2 bits)
    double width_m = 0.0;       // Grip: opening [m]
    double rotation_rad = 0.0;  // Grip: pad rotation [rad]
    char piece = '?';           // Pick / Place
    int k = 0;                  // Pick / Place: pose index
    Moment moment;              // Joint / Line: the scene it was checked against
    const char *what = "";      // short label for messages ("to pick", "lift", ...)
};

// Counters of one planning run (both algorithms fill them).
struct MotionStats {
    uint64_t node_checks = 0;        // configurations checked as nodes (static or full)
    uint64_t edge_checks = 0;        // configurations checked along edges and lines
    uint64_t edges_checked = 0;      // edges (tree edges, shortcuts) checked at fine resolution
    uint64_t nn_queries = 0;         // nearest-neighbour queries
    uint64_t tree_nodes = 0;         // nodes created
    uint64_t forest_roots_created = 0;
    uint64_t forest_roots_reconnected = 0;
    uint64_t nodes_killed = 0;       // nodes found in collision on a path and dropped
    uint64_t grasp_attempts = 0;     // Grasp_Part candidate attempts
    uint64_t place_attempts = 0;     // Move_Part direction attempts
    uint64_t shortcut_removed = 0;   // waypoints removed by shortcutting
    uint64_t blend_stops = 0;        // joint steps split where the executive's blend would collide
    uint64_t pregrasp_lines_as_joint = 0; // free lines to the pre-grasp run as a joint edge instead
    uint64_t openings_waited = 0;         // openings not overlapped with the transit: fingers would touch
    uint64_t shortcut_checks = 0;    // edge checks spent by shortcutting (part of edge_checks)
    uint64_t prefilter_checks = 0;   // node + edge checks of the grasp prefilter and goal set (part of both)
    double path_length_before = 0.0; // joint path length before shortcutting [rad]
    double path_length_after = 0.0;  // ... after [rad]
};

// One line of progress per stage.
struct StageReport {
    char piece = '?';
    int k_from = 0, k_to = 1;
    size_t tree_size = 0;        // main tree size at the end of the stage
    size_t forest_roots = 0;     // current forest roots
    uint64_t checks = 0;         // node + edge checks so far
    double elapsed_s = 0.0;      // since the start of solve
};

}  // namespace plan
