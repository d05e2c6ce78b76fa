// C++ writer of the plan (waypoint) file format v1, used by the planner.
// Writes to a temporary file in the target's directory and renames it, so a
// crash never leaves half a plan. The format is specified in common/wpf/FORMAT.md.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

namespace wpf {

using Joints = std::array<double, 6>;

struct PartPose {
    char piece = '?';
    int k = 0;                                                // 0 = start, highest = goal
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();   // robot base frame
};

struct Segment {
    enum Kind { Joint, Line, Grip, Pick, Place } kind = Joint;
    std::vector<Joints> q;        // Joint: one or more waypoints; Line: exactly one (expected q at target)
    double speed_m_s = 0.0;       // Line: TCP speed [m/s]
    static constexpr int kContactUnset = -1;
    int contact = kContactUnset;  // Line: WPF_CONTACT_* bits (start 1, end 2), or unset: no `contact` line
    Eigen::Isometry3d to = Eigen::Isometry3d::Identity();     // Line: target TCP pose, base frame
    double width_m = 0.0;         // Grip: opening [m]
    double rotation_rad = 0.0;    // Grip: pad rotation [rad]
    char piece = '?';             // Pick/Place
    int k = 0;                    // Pick/Place: pose index
};

struct Plan {
    std::string robot = "ur5e";
    std::string scene;                                        // optional, "" = omitted
    Eigen::Isometry3d tcp = Eigen::Isometry3d::Identity();    // TCP in the flange frame
    Joints home{};
    // `tolerance POS_M ROT_RAD`: the start-pose error the planner kept clear
    // of (its --pose-tolerance); omitted when negative
    double tolerance_m = -1.0, tolerance_rad = -1.0;
    // `release H_M`: every place opens the hand H above the piece's pose;
    // omitted when negative
    double release_m = -1.0;
    std::vector<PartPose> parts;
    std::vector<Segment> segments;
    std::vector<std::string> header_comments;                 // written as "# ..." lines at the top
};

// Throws std::runtime_error naming the path and the errno text on I/O failure.
void write_plan(const std::string &path, const Plan &plan);

// The same text, for tests.
std::string format_plan(const Plan &plan);

// A pose from the file's numbers: position [m] and quaternion w x y z
// (normalised). The inverse of the writer's pose output: for any pose X,
// format(pose_from(parse(format(X)))) == format(X) byte for byte.
Eigen::Isometry3d pose_from(const double p_m[3], const double q_wxyz[4]);

}  // namespace wpf
