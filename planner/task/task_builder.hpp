// build_task's working state (internal to planner/task/task*.cpp): the
// scene, the options, the grasp sets and orientation graphs computed so far
// per piece, and the steps of building the task. Defined in
//   task.cpp           stages, the per-piece plan, build_task
//   task_reach.cpp     reachability by the arm (IK, free lines)
//   task_regrasp.cpp   re-grasping through the orientation graph
//   task_sequence.cpp  the assembly sequence by disassembly (10a)
#pragma once

#include "task_detail.hpp"

#include <array>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace plan {
namespace task_detail {

struct PieceData {
    std::vector<Grasp> G;
    std::vector<std::array<signed char, 3>> rot;  // [grasp][0: none, 1: +pi/2, 2: -pi/2]: -1 not yet known, 0/1
    bool og_done = false;
    OrientationGraph og;
    // The certificate's relaxation (task_certify.cpp): [family][grasp][rot]
    // the hand places the piece on a bare table by some direction, -z or horizontal.
    bool relaxed_done = false;
    std::vector<std::vector<std::array<char, 3>>> place_any;
};

// What one piece's plan after a given set of placed pieces came to.
struct PieceResult {
    enum Status { Planned, Impossible, NotFound } status = NotFound;
    std::string why;   // Impossible / NotFound: the reason
    PieceTask pt;      // Planned
};

class Builder {
public:
    Builder(const scene::Scene &sc, const TaskOptions &opt);
    AssemblyTask run();

private:
    const scene::Scene &sc_;
    const TaskOptions &opt_;
    RobotModel rm_;
    ShapeSet statics_;
    int n_;
    std::vector<Shape> wrist_;   // arm shapes rigid with the TCP, TCP frame
    std::map<char, PieceData> data_;
    mutable RobotPose rp_;

    // task.cpp
    PieceData &data(char c);
    bool rot_ok(char c, int k, int ri);
    const OrientationGraph &graph(char c);
    PoseCheck check(char c) const;
    ShapeSet env_without(int i, uint32_t placed) const;
    ShapeSet pieces_without(int i, uint32_t placed, const Eigen::Isometry3d *own) const;
    Stage make_stage(int i, const Eigen::Isometry3d &A, const Eigen::Isometry3d &B, bool to_inter,
                     const ShapeSet &env, int k_from, bool first_only = false, bool all_rot = false);
    Stage arm_stage(int i, const Eigen::Isometry3d &A, const Eigen::Isometry3d &B, bool to_inter, const ShapeSet &env,
                    int k_from, uint32_t placed, double &score);
    StageGrasp stage_grasp(const Grasp &g, double r, const Eigen::Isometry3d &A, const Eigen::Isometry3d &B, uint32_t m) const;
    PieceTask plan_piece(int i, uint32_t placed);

    // task_reach.cpp: reachability (the arm, not only the hand)
    bool config_free(const double q[UR5E_DOF], double width, const HeldPiece &held, const ShapeSet &pieces) const;
    bool line_free(const double q0[UR5E_DOF], const Eigen::Isometry3d &T0, const Eigen::Isometry3d &T1, double width,
                   const HeldPiece &held, const ShapeSet &pieces) const;
    bool reach_with_line(const Eigen::Isometry3d &T, const Eigen::Isometry3d &T_far, double width, const HeldPiece &held,
                         const ShapeSet &pieces) const;
    bool pick_reachable(const Grasp &g, const Eigen::Isometry3d &T_tcp, const ShapeSet &pieces_with_own) const;
    bool place_reachable(char c, const Grasp &g, const StageGrasp &sg, const Stage &st, const ShapeSet &pieces) const;
    double tcp_score(const Eigen::Isometry3d &T) const;
    bool arm_pick(int i, uint32_t placed, const Grasp &g, const StageGrasp &sg, const Eigen::Isometry3d &A,
                  const ShapeSet &atA);
    bool arm_place(int i, uint32_t placed, const Grasp &g, const StageGrasp &sg, const Stage &st,
                   const Eigen::Isometry3d &B, const ShapeSet &others);
    double stage_score(int i, const Stage &st, const Eigen::Isometry3d &A, const Eigen::Isometry3d &B, uint32_t placed,
                       bool by_place);

    // task_regrasp.cpp: re-grasping through the orientation graph
    struct Candidate {
        Eigen::Vector2d xy;
        double cost;
    };
    std::vector<std::vector<int>> search_graph(int i, const ShapeSet &env);
    static std::vector<int> shortest_path(const std::vector<std::vector<int>> &E);
    std::vector<Candidate> candidates(int i, int j) const;
    bool on_table(const std::vector<Shape> &cells) const;
    void regrasp(int i, uint32_t placed, const ShapeSet &env, PieceTask &pt);
    bool goal_leg_ok(int i, uint32_t placed, int k, int ri, const ShapeSet &env,
                     const std::vector<Eigen::Vector3d> &goal_dirs);

    // task_sequence.cpp: assembly sequence by disassembly (10a), and the
    // search over every supported order when the first choice fails
    bool placeable(int i, uint32_t placed, bool need_removal);
    int placement_score(int i, uint32_t placed);
    std::vector<int> choose_sequence();
    bool solve_sequence(bool need_removal, std::vector<int> &order);
    std::vector<PieceTask> search_orders(const std::vector<int> &first, int failed_at);
    bool viable(uint32_t m);
    bool order_dfs(uint32_t m, std::vector<int> &order);
    std::vector<int> candidates_at(uint32_t m);
    std::string set_name(uint32_t m) const;
    std::string piece_label(int i) const;
    std::vector<int> rank_;            // preference of each piece in the search (its place in the first choice)
    std::vector<signed char> viable_;  // per placed set: -1 unknown, 0 no relaxed order completes it, 1 one does
    std::vector<char> dead_;           // per placed set: the search found no order completing it
    int sets_tried_ = 0;
    uint32_t furthest_ = 0;            // the placed set with most pieces the relaxation's orders reach

    // task_certify.cpp: the proof that a piece has no chain of stages
    void relax(char c);
    std::string blocked(int i, uint32_t placed);
    std::string find_block(int i, uint32_t placed);
    bool chain(char c, const std::vector<char> &held0, const std::function<bool(int)> &start_ok,
               const std::vector<char> &at_goal, std::vector<char> &reached, std::vector<char> &held, bool early);
    std::map<std::pair<int, uint32_t>, std::string> blocked_;
    const PieceResult &piece_result(int i, uint32_t placed);
    std::map<std::pair<int, uint32_t>, PieceResult> results_;
};

}  // namespace task_detail
}  // namespace plan
