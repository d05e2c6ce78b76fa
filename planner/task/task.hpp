// The task layer of the planner: what must be moved where, with which grasps.
// Built from a scene before any motion planning (paper 3.1, 3.2, Algorithm 1
// lines 1-4), consumed by the motion layer (Algorithms 1-4, lines 5-10).
#pragma once

#include "scene/scene.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace plan {

// A parallel grasp of a piece, in the piece frame (paper 3.1 / Fig. 8):
// s1 (normal anti-parallel to the TCP z) exposed, pads on two exposed
// anti-parallel faces s2, s3 orthogonal to s1, TCP y along the closing axis.
struct Grasp {
    int id = 0;                                            // index in PieceTask::grasps
    Eigen::Isometry3d T_piece_tcp = Eigen::Isometry3d::Identity();  // TCP in the piece frame
    double width_m = 0.0;                                  // pad opening when closed on the piece [m]
    double open_width_m = 0.0;                             // opening for approach/release: min(width_max, width + open_margin) [m]
};

// One pick-and-place cycle of a piece from pose k_from to pose k_to.
// A usable grasp of the stage: grasp id plus the pad rotation applied in the
// air (0, or +-pi/2 for in-hand re-orientation about the closing axis).
struct StageGrasp {
    int grasp = 0;                                          // into PieceTask::grasps
    double pad_rotation_rad = 0.0;                          // turned between pick and place
    Eigen::Isometry3d T_world_tcp_pick = Eigen::Isometry3d::Identity();   // TCP at the pick
    Eigen::Isometry3d T_world_tcp_place = Eigen::Isometry3d::Identity();  // TCP at the place
    // Bit k set: Stage::place_directions[k] is free for the hand with this
    // grasp too (piece and closed hand swept over preasm_distance_m). Never 0.
    uint32_t place_dir_mask = 0;
    // For pad_rotation_rad != 0: lift (world +z from the pick TCP) at which
    // the pads can turn the piece without it or the hand touching the table
    // or anything else present (>= TaskOptions.lift_m; the straight lift up
    // to it is free too) [m]. 0 for plain grasps.
    double rotation_lift_m = 0.0;
};
// Pad rotation convention: the held piece in the TCP frame after rotating the
// pads by r is Ry(r) * T_piece_tcp^-1, so T_world_tcp_place =
// T_world_piece(k_to) * T_piece_tcp * Ry(-r).

struct Stage {
    char piece = '?';
    int k_from = 0, k_to = 1;                  // pose indices into PieceTask::poses
    std::vector<StageGrasp> feasible;          // FG: hand free at both poses and along both approaches
    // Feasible directions (world, unit) in which the piece may travel in its
    // last straight segment into pose k_to (non-directional blocking graph
    // of the sub-assembly and the table); e.g. (0,0,-1) is "down from above".
    std::vector<Eigen::Vector3d> place_directions;
    // For a horizontal direction the piece slides in raised by this much and
    // is lowered onto its support at the end (ODE notes: stop short, slide in
    // 0.5-1 mm high, lower). 0 for -z [m].
    double place_lift_m = 0.0;
    bool to_intermediate = false;              // k_to is an intermediate pose on the table
};

struct PieceTask {
    char piece = '?';
    std::vector<Grasp> grasps;                 // G: every geometric grasp of the piece
    std::vector<Eigen::Isometry3d> poses;      // P_i,1..a in the world: [0] start, back() goal
    std::vector<Stage> stages;                 // poses.size() - 1 stages
    int regrasps() const { return (int)stages.size() - 1; }
};

struct AssemblyTask {
    std::vector<PieceTask> pieces;             // in assembly order
    std::string sequence_source;               // "scene" or "chosen"
    // Chosen only after the first choice failed: what failed, the order found.
    std::string sequence_note;
};

// Pose tolerance (issue 15): how far a piece may be from where the scene
// says, a typical camera's. --pose-tolerance MM DEG.
constexpr double kPoseToleranceDefault_m = 0.001;
constexpr double kPoseToleranceDefault_rad = 1.0 * 3.14159265358979323846 / 180.0;
// The hand's clearance kept from the pieces beyond the tolerance (the
// motion layer's kHandMargin) [m].
constexpr double kHandClearanceBase_m = 0.0005;

// The clearance the hand keeps from a resting piece on approach and release
// so that a piece off by tol_m and turned by tol_rad (about its origin,
// the farthest cell corner of any piece of the scene on the lever) is
// still not touched: kHandClearanceBase_m + tol_m + tol_rad * lever [m].
double tolerance_clearance_m(const scene::Scene &sc, double tol_m, double tol_rad);

// The arm's half of one stage grasp, asked by the task layer's grasp, order
// and re-grasp search and by the certificate; the motion layer implements it
// with its own prefilter (motion/arm_check.hpp over MotionKit::pick_side_ok /
// place_side_ok), so the search and the motion layer use one predicate.
// Environment: the pieces in `placed` at their goals, the others at their
// starts, piece i resting at the pose in question.
class ArmCheck {
public:
    virtual ~ArmCheck() = default;
    // sg: the stage grasp (Builder::stage_grasp) of grasp g: pad rotation,
    // the TCP at the pick and at the place, the usable directions' mask.
    // Piece i resting at A: some analytic IK branch at sg's pick, free, with
    // a free line to the pre-grasp and a free lift, the pads then turning the
    // piece in the air. Pad rotation 0 is implied by every other.
    virtual bool can_pick(int i, uint32_t placed, const Grasp &g, const StageGrasp &sg, const Eigen::Isometry3d &A) = 0;
    // Piece i placed at B (sg's place): for some direction of dirs in sg's
    // mask a free pre-target IK branch, insertion (and lowering) line,
    // release and retreat.
    virtual bool can_place(int i, uint32_t placed, const Grasp &g, const StageGrasp &sg, const Eigen::Isometry3d &B,
                           const std::vector<Eigen::Vector3d> &dirs, double place_lift_m) = 0;
};

struct TaskOptions {
    double pregrasp_distance_m = 0.06;         // pre-grasp offset along -TCP z
    double clearance_m = 0.002;                // hand clearance when testing feasibility (raised to the tolerance's)
    uint64_t seed = 1;                         // intermediate-pose choices
    double lift_m = 0.04;                      // straight lift after the pick, world +z [m]
    double retreat_m = 0.06;                   // straight retreat after the release, -TCP z [m]
    double preasm_distance_m = 0.06;           // pre-target distance along -a (paper d_preasm) [m]
    double open_margin_m = 0.016;              // opening beyond the grasp width for approach/release [m]
    double width_margin_m = 0.004;             // a grasp needs width <= width_max - this [m]
    double place_lift_m = 0.001;               // height of a horizontal slide-in above the target [m]
    double intermediate_clearance_m = 0.04;    // intermediate pose: least gap to other pieces' starts/goals and obstacles [m]
    bool allow_pad_rotation = true;            // in-hand re-orientation by the pads (10c)
    // Check the arm parts rigid with the TCP (wrist 3, the wrist-2 core) with
    // the hand in every feasibility sweep: no configuration could use a grasp
    // they block. false: palm and fingers only, as in the paper.
    bool wrist_in_hand_checks = true;
    bool check_reachability = true;            // intermediate poses and direct-grasp use need an IK solution free of collisions
    // The reachability predicate (not owned). The planner installs the
    // motion layer's; without one (the task layer alone, its unit tests)
    // the coarser check of task_reach.cpp stands in.
    ArmCheck *arm = nullptr;
    // Margins of the reachability checks (collision.hpp convention), the
    // motion layer's values: clearance for arm and hand, contact for the held piece.
    double reach_arm_margin_m = -0.001;
    double reach_hand_margin_m = -0.0005;
    double reach_held_margin_m = 1e-5;
};

// Throws TaskError("piece X: why") when some piece has no way from start to goal.
class TaskError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Thrown (a TaskError) when the task layer proves that no plan exists: every
// assembly order that keeps each piece supported reaches a piece with no
// chain of stages (task_certify.cpp says what the proof covers). The
// planner exits 4 on it, 3 on a plain TaskError (nothing found).
class TaskImpossible : public TaskError {
public:
    using TaskError::TaskError;
};

AssemblyTask build_task(const scene::Scene &sc, const TaskOptions &opt);

}  // namespace plan
