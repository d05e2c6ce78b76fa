// What both motion algorithms (the paper's single tree and the baseline's
// per-stage RRTConnect) share: the tunables, collision questions with
// counting, fine-resolution edge checks, damped-least-squares straight lines,
// the reachability prefilter of a stage's grasps and the fixed parts of a
// pick-and-place cycle (approach, lift, pad rotation, insertion, retreat).
#pragma once

#include "arm.hpp"
#include "moment.hpp"
#include "motion.hpp"
#include "task/task.hpp"
#include "traj/traj_core.h"

#include <ompl/util/RandomNumbers.h>

#include <string>
#include <vector>

namespace plan {

// Largest rotation of the TCP along one straight line [rad] (135 degrees).
constexpr double kLineMaxRotation = 0.75 * M_PI;
// Every place and set-down ends this far above the piece's resting pose and
// the piece drops from there: a stiff servo at the exact resting height
// pressed it into its support (planner/README.md, "Release height") [m].
constexpr double kReleaseHeightDefault_m = 0.0005;

struct MotionParams {
    double pr = 0.3;                  // probability of a grasp / connect attempt per iteration
    double d_safe = 0.0622;           // node-grasp association: least retreat behind the grasp [m]
    double d_preasm = 0.06;           // pre-target distance along -a [m]
    double w_alpha = 0.5;             // association metric weight of alpha
    double w_beta = 0.5;              // association metric weight of beta
    double w_centre = 0.25;           // ... of the grip's centring of the pick's pose error (issue 15) [-]
    double range = 0.8;               // tree extension step, joint space Euclidean [rad]
    double goal_bias = 0.1;           // probability of sampling the stage's goal configuration
    double approach_step = 0.005;     // straight-line step in task space [m]
    double approach_radius = 0.25;    // Grasp_Part: candidates at most this far from the grasp [m]
    double approach_rot_step = 0.05;  // ... and in orientation [rad]
    double edge_resolution = 0.5 * M_PI / 180.0;  // max joint step when checking an edge [rad]
    double pregrasp_distance = 0.06;  // pre-grasp offset along -TCP z [m] (task layer's value)
    double lift_m = 0.04;             // straight lift after the pick, world +z [m]
    double retreat_m = 0.06;          // straight retreat after the release, along -TCP z [m]
    double release_height_m = kReleaseHeightDefault_m;  // release this far above the resting pose, world +z [m]
    // Line speeds are the transit speed (common/traj): the executive slows the
    // contact ends (TC_CONTACT_ZONE_M at TC_CONTACT_ZONE_M_S) itself.
    double speed_approach_m_s = TC_LINE_TRANSIT_M_S; // line speed near pieces [m/s]
    double speed_free_m_s = TC_LINE_TRANSIT_M_S;     // line speed for the longer approach to the pre-grasp [m/s]
    int shortcut_iters = 40;          // random shortcut attempts per joint path
    bool shortcut = true;
    bool return_home = true;          // end the plan with a joint path back to home
    bool verbose = false;             // diagnostics of failed attempts on stderr
};

// One planned pick-and-place cycle: every configuration list excludes the
// configuration it starts from.
struct StagePlan {
    int stage = 0;
    int fg = -1;                       // the grasp used (index into Stage::feasible)
    Eigen::Vector3d a = Eigen::Vector3d::Zero();  // the place direction used
    Q start{};                         // where the stage starts
    std::vector<Q> to_pick;            // joint path start -> q_cand (may be empty)
    std::vector<Q> to_pre;             // line q_cand -> pre-grasp
    std::vector<Q> to_grasp;           // line pre-grasp -> grasp
    std::vector<Q> lift;               // line grasp -> lifted
    std::vector<Q> to_place;           // joint path lifted -> pre-target
    std::vector<Q> insertion;          // line pre-target -> target (raised by place_lift when horizontal)
    std::vector<Q> lower;              // horizontal insertion: line raised target -> target (else empty)
    std::vector<Q> retreat;            // line target -> retreated
    Eigen::Isometry3d T_lift = Eigen::Isometry3d::Identity();     // TCP at the end of the lift (world)
    Eigen::Isometry3d T_insert = Eigen::Isometry3d::Identity();   // TCP at the end of the insertion line (world)
    Eigen::Isometry3d T_retreat = Eigen::Isometry3d::Identity();  // TCP at the end of the retreat (world)
    // The opening to this stage's width runs during to_pick (the executive
    // overlaps it) unless open_waits: then it is waited for at `start`,
    // because the fingers between open_from_m and the opening touch
    // something along the path (open_overlap.cpp).
    bool open_waits = false;
    double open_from_m = 0.0;          // the width the opening starts from [m]
};

class MotionKit {
public:
    MotionKit(const AssemblyTask &task, const Arm &arm, World &world, const gripper_params_t &gripper,
              const MotionParams &p, MotionStats &stats);

    const AssemblyTask &task() const { return task_; }
    const Arm &arm() const { return arm_; }
    const MotionParams &params() const { return p_; }
    MotionParams &params() { return p_; }
    MotionStats &stats() { return stats_; }
    int num_stages() const { return (int)stages_.size(); }
    const Stage &stage(int s) const { return *stages_[s]; }
    const PieceTask &piece_of(int s) const { return *pieces_[s]; }
    const Grasp &grasp_of(int s, int fg) const;

    double open_width(int s, int fg) const;          // hand opening at pick/release of that grasp [m]
    double close_width(int s, int fg) const;         // closed on the piece [m]
    double width_max() const { return gripper_.width_max_m; }

    Moment reach(int s, int fg) const;               // fg < 0: hand fully open (tree growth)
    Moment carry(int s, int fg, double rot) const;
    Moment transit(int s, int fg, double rot) const;   // carry through free space (Moment::transit)
    Moment leave(int s, int fg, double rot) const;
    Moment done() const;                             // everything placed, hand open

    std::string explain(const Q &q, const Moment &m) { return world_.explain(q, m); }
    bool node_static(const Q &q, const Moment &m);   // counted as a node check
    bool node_full(const Q &q, const Moment &m);     // counted as a node check
    // Interior of the joint-space segment a->b at edge_resolution, midpoint
    // first (endpoints are nodes, checked separately).
    bool edge_full(const Q &a, const Q &b, const Moment &m, Q *hit = nullptr);

    // Straight TCP line from q0 to T_target in approach steps (DLS, then the
    // analytic IK polish for an exact pose); every step full-checked with its
    // edge. out gets the steps (last = at target). why on failure.
    bool line(const Q &q0, const Eigen::Isometry3d &T_target, const Moment &m, std::vector<Q> &out,
              std::string *why = nullptr);
    // A line's stretch between two of its steps (configurations a, b at TCP
    // poses Ta, Tb) as a follower of the line takes it: IK along the straight
    // TCP path, halved until no joint moves more than edge_resolution (the
    // joint chord strays from it where joints move fast: ur3e_formation1,
    // 0.1 mm of self contact plan_check found on a line).
    bool line_edge(const Q &a, const Q &b, const Eigen::Isometry3d &Ta, const Eigen::Isometry3d &Tb, const Moment &m,
                   int depth);
    // The checks line() makes before its first step (no collision check, no
    // IK): the rotation to T_target is within kLineMaxRotation and q0 is
    // conditioned well enough for Jacobian tracking.
    bool line_can_start(const Q &q0, const Eigen::Isometry3d &T_target, std::string *why = nullptr) const;
    // The fingers from w0_m to w1_m at q under moment m, in steps (w1_m checked, w0_m not).
    bool width_sweep_ok(const Q &q, Moment m, double w0_m, double w1_m);
    // Where stage s's retreat (grasp fg) ends, stage s + 1 can start: free
    // with the hand fully open, and for some grasp of stage s + 1 the hand
    // opened from fg's release width to that grasp's under its reach moment.
    bool next_start_ok(int s, int fg, const Q &q);
    // Pad rotation from r0 to r1 at configuration q (held piece or open fingers).
    bool rotation_ok(const Q &q, const Moment &m_at_r1, double r0, double r1);

    Eigen::Isometry3d pregrasp_pose(int s, int fg) const;
    // Behind the pre-grasp, extra beyond d_safe: where a node is associated
    // with the grasp at the best metric (alpha = beta = 1).
    Eigen::Isometry3d standoff_pose(int s, int fg, double extra) const;
    // The end of the insertion line: the place, raised by the stage's
    // place_lift for a horizontal direction (the piece slides in just above
    // its support and is lowered at the end).
    Eigen::Isometry3d insert_pose(int s, int fg, const Eigen::Vector3d &a) const;
    // The TCP where the hand opens: the place pose raised by release_height_m.
    Eigen::Isometry3d release_pose(int s, int fg) const;
    Eigen::Isometry3d pretarget_pose(int s, int fg, const Eigen::Vector3d &a) const;
    // The place directions usable with grasp fg (Stage::place_directions
    // filtered by StageGrasp::place_dir_mask).
    std::vector<Eigen::Vector3d> directions(int s, int fg) const;
    // Index into w of the next direction to try. Top-down (a = -z) first
    // when it is in w, else one at random (the paper's choice). Why: in the
    // sim a piece sits ~1 mm off in the hand after a fast carry; sliding in
    // sideways then pushes a neighbour it passes along (formation 1: L
    // pushed 59 mm by V), lowering it only grazes the neighbour's edge.
    static int pick_direction(const std::vector<Eigen::Vector3d> &w, ompl::RNG &rng);

    // Reachability prefilter (analytic IK and the fixed straight lines, no
    // search): the grasp has a configuration at its pick with a free line
    // to the pre-grasp and a free lift, and for at least one place direction
    // a pre-target with a free insertion and a free retreat. Once per stage.
    // The task layer asks the same two halves (arm_check.hpp).
    const std::vector<char> &usable(int s);
    // Pick half: some analytic IK branch at the grasp (every one of ik_all),
    // free, with a free line to the pre-grasp and a free lift (and the pads'
    // turn in the air).
    bool pick_side_ok(int s, int fg);
    // Place half: for some usable direction a free pre-target branch with a
    // free insertion (and lowering) line, release and retreat.
    bool place_side_ok(int s, int fg);
    // Goal configurations for sampling bias / the baseline: IK of the
    // standoff pose of every usable grasp, collision-free at the reach moment.
    const std::vector<std::pair<int, Q>> &pregrasp_goals(int s, const Q &ref);

    // After the grasp is reached: lift (and rotate the pads in the air).
    bool plan_lift(int s, int fg, const Q &q_grasp, std::vector<Q> &lift, Eigen::Isometry3d &T_lift,
                   std::string *why);
    // Pre-target configurations for a direction, sorted by distance to ref,
    // each with its verified insertion line.
    bool plan_insertion(int s, int fg, const Eigen::Vector3d &a, const Q &ref, Q &q_pre,
                        std::vector<Q> &insertion, std::vector<Q> &lower);
    // After the insertion: release and retreat (-TCP z, else -a), pads back to 0.
    bool plan_retreat(int s, int fg, const Eigen::Vector3d &a, const Q &q_placed, std::vector<Q> &retreat,
                      Eigen::Isometry3d &T_retreat, std::string *why);

    // Shortcutting (10b): path[0] is the start; every shortcut is checked
    // against moment m at fine resolution.
    void shortcut(std::vector<Q> &path, const Moment &m, ompl::RNG &rng);
    // Shortcut both joint paths of a planned stage (to the pick, to the
    // place), each against the scene of its own phase (10b).
    void shortcut_stage(StagePlan &sp, ompl::RNG &rng);

    // Whether the opening that the executive overlaps with the transit to
    // the pick (after the previous retreat, or at the plan's start) keeps
    // every width it passes free along that transit; sets sp.open_waits
    // when not. prev: the stage before (nullptr for the first). After
    // shortcut_stage, before emit_stage (open_overlap.cpp).
    void check_open_overlap(StagePlan &sp, const StagePlan *prev);

    // The step sequence of a planned stage (see StagePlan), appended to out.
    void emit_stage(const StagePlan &sp, std::vector<Step> &out) const;
    // The blended joint paths the executive will run (common/traj), checked
    // against each step's scene; a colliding blend becomes a stop (the step
    // is split there). home: where the steps start (blend_check.cpp).
    void check_blends(const Q &home, std::vector<Step> &steps);
    int blend_hit(const std::vector<std::array<double, TC_MAX_DOF>> &wp, const Moment &m);
    // The joint step back home: from, then home_path (not empty), shortcut
    // against fin, appended to out.
    void emit_home(const Q &from, const std::vector<Q> &home_path, const Moment &fin, ompl::RNG &rng,
                   std::vector<Step> &out);

private:
    const AssemblyTask &task_;
    const Arm &arm_;
    World &world_;
    gripper_params_t gripper_;
    MotionParams p_;
    MotionStats &stats_;
    std::vector<const Stage *> stages_;
    std::vector<const PieceTask *> pieces_;
    std::vector<std::vector<char>> usable_;       // [stage][fg], empty until computed
    std::vector<std::vector<std::pair<int, Q>>> goals_;
    std::vector<char> goals_done_;
};

}  // namespace plan
