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
#include <map>
#include <vector>

namespace plan {
namespace task_detail {

struct PieceData {
    std::vector<Grasp> G;
    std::vector<std::array<signed char, 3>> rot;  // [grasp][0: none, 1: +pi/2, 2: -pi/2]: -1 not yet known, 0/1
    bool og_done = false;
    OrientationGraph og;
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
                     const ShapeSet &env, int k_from, bool first_only = false);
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
    double stage_score(int i, const Stage &st, const Eigen::Isometry3d &A, uint32_t placed, bool by_place);
    bool stage_usable(int i, const Stage &st, const Eigen::Isometry3d &A, uint32_t placed);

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

    // task_sequence.cpp: assembly sequence by disassembly (10a)
    bool placeable(int i, uint32_t placed, bool need_removal);
    int placement_score(int i, uint32_t placed);
    std::vector<int> choose_sequence();
    bool solve_sequence(bool need_removal, std::vector<int> &order);
};

}  // namespace task_detail
}  // namespace plan
