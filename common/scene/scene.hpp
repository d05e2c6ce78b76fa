// Scene file format v1 (YAML, yaml-cpp): the contract shared by the planner,
// the sim and the tests. See scenes/README.md for the format.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

extern "C" {
#include "kin/gripper.h"
#include "kin/ur_model.h"
#include "soma/part.h"
#include "soma/soma.h"
}

namespace scene {

// Raised for every bad input; what() is "FILE:LINE:COL: KEY.PATH: reason".
class SceneError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct Box {
    std::string name;            // obstacle name ("table" for the table)
    Eigen::Isometry3d pose;      // box centre in the world frame
    Eigen::Vector3d size;        // full edge lengths [m]
};

// The seven Soma pieces (common/soma/soma.h), the parts every scene starts with.
inline part_set_t soma_part_set()
{
    part_set_t s;
    part_set_soma(&s);
    return s;
}

struct PieceSpec {
    char piece;                  // a part of the scene's set: V L T Z A B P or one of its own
    Eigen::Isometry3d start;     // piece frame in the world at the start
    Eigen::Isometry3d goal;      // piece frame in the world at the goal
    // Where each pose was given, for later messages (e.g. the planner's
    // reach check): "FILE:LINE:COL: pieces[i].start" / "...goal".
    std::string start_where, goal_where;
};

struct Scene {
    int version = 1;
    std::string name;
    std::string path;                    // file it was read from
    double cube = SOMA_CUBE_EDGE_DEFAULT_M;  // edge of one Soma cell [m]
    std::string robot_model = "ur5e";   // robot.model: ur3e | ur5e | ur10e | ur16e
    const ur_model_t *arm = &UR_MODEL_UR5E;  // its table (common/kin/ur_model.h)
    Eigen::Isometry3d robot_base = Eigen::Isometry3d::Identity();  // base in world
    std::array<double, 6> home{};        // [rad]
    gripper_params_t gripper{};          // defaults + the file's overrides
    Box table;                           // its top face is the support surface
    std::vector<Box> obstacles;
    part_set_t parts = soma_part_set();  // Soma, then the file's `parts` in file order
    std::vector<PieceSpec> pieces;       // in file order
    std::vector<char> sequence;          // empty when the file gives none

    double table_top_z() const { return table.pose.translation().z() + 0.5 * table.size.z(); }
    const PieceSpec *find(char piece) const;
    // The part named c; throws std::invalid_argument for a name not in parts.
    const part_t &part(char c) const;
};

// Parse and validate. Throws SceneError naming file, line, column, key path
// and reason: unknown/missing keys, wrong types, overlaps at start or goal
// (pieces, table, obstacles), a start not resting stably on the table, a goal
// nothing supports (table or pieces placed earlier in the sequence).
Scene load(const std::string &path);

// The same from a string (path is only used in messages).
Scene load_string(const std::string &yaml_text, const std::string &path);

// World-frame centres of the piece's cells at the given pose.
std::vector<Eigen::Vector3d> cell_centres(const part_t &part, const Eigen::Isometry3d &pose, double cube);

// Pose builders in the URDF convention R = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Isometry3d pose_from_xyz_rpy(const Eigen::Vector3d &xyz, const Eigen::Vector3d &rpy);

}  // namespace scene
