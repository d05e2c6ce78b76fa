// The integrated assembly planner of the paper (Algorithms 1-4) as an OMPL
// planner: ONE tree in joint space for the whole assembly, grown with the
// two-stage extend (main tree, then towards the nearest forest root), nodes
// associated with the feasible grasps of every stage still to come, semi-lazy
// collision checking (nodes: self + static environment; a path: nodes and
// edges against the scene of its stage; a colliding edge (a,b) is cut and b
// joins the forest roots FR), Grasp_Part and Move_Part.
//
// The tree is kept rooted at the robot's current configuration: after every
// executed motion the tree is re-rooted there (parent pointers reversed along
// the path), so that Find_Path from the current configuration is the path
// through the lowest common ancestor of the two nodes, and an edge cut always
// detaches the side away from the robot.
#pragma once

#include "motion_kit.hpp"

#include <ompl/base/Planner.h>
#include <ompl/base/StateSampler.h>
#include <ompl/datastructures/NearestNeighbors.h>

#include <deque>
#include <functional>
#include <map>
#include <set>
#include <memory>
#include <tuple>

namespace plan {

class AssemblyPlanner : public ompl::base::Planner {
public:
    AssemblyPlanner(const ompl::base::SpaceInformationPtr &si, MotionKit &kit);
    ~AssemblyPlanner() override;

    void setup() override;
    ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition &ptc) override;
    void clear() override;
    void getPlannerData(ompl::base::PlannerData &data) const override;

    // Tunables (also declared as OMPL params).
    void setPr(double v) { kit_.params().pr = v; }
    double getPr() const { return kit_.params().pr; }
    void setDSafe(double v) { kit_.params().d_safe = v; }
    double getDSafe() const { return kit_.params().d_safe; }
    void setDPreasm(double v) { kit_.params().d_preasm = v; }
    double getDPreasm() const { return kit_.params().d_preasm; }
    void setWAlpha(double v) { kit_.params().w_alpha = v; }
    double getWAlpha() const { return kit_.params().w_alpha; }
    void setWBeta(double v) { kit_.params().w_beta = v; }
    double getWBeta() const { return kit_.params().w_beta; }
    void setRange(double v) { kit_.params().range = v; }
    double getRange() const { return kit_.params().range; }
    void setGoalBias(double v) { kit_.params().goal_bias = v; }
    double getGoalBias() const { return kit_.params().goal_bias; }
    void setApproachStep(double v) { kit_.params().approach_step = v; }
    double getApproachStep() const { return kit_.params().approach_step; }

    // Results of the last solve().
    const std::vector<Step> &steps() const { return steps_; }
    const std::string &failure() const { return failure_; }
    size_t tree_size() const;            // nodes in the main tree
    size_t forest_roots() const;
    std::function<void(const StageReport &)> on_stage;  // progress, one call per stage

private:
    struct Node {
        ompl::base::State *state = nullptr;  // the same q as an OMPL state (planner data)
        Q q{};                              // joint angles [rad]
        Node *parent = nullptr;             // towards the root; nullptr for the root / a forest root
        std::vector<Node *> children;
        Eigen::Vector3d gcp = Eigen::Vector3d::Zero();  // grasp centre point (TCP) at q, world [m]
        Eigen::Vector3d z = Eigen::Vector3d::Zero();    // hand approach axis at q, world
        Eigen::Matrix3d R = Eigen::Matrix3d::Identity(); // TCP orientation at q, world
        int node_key = -1;                  // moment in which the node was full-checked
        int edge_key = -1;                  // moment in which the edge parent->this was checked
        bool in_main = false;               // connected to the root
        bool is_root_of_forest = false;     // member of FR
        bool dead = false;                  // found in collision on a path and dropped
        uint32_t id = 0;                    // creation order
    };
    struct Asc {
        Node *n;       // associated node
        double dist;   // |gcp_n - fg.gcp| [m]
    };

    void freeMemory();
    Node *new_node(const Q &q);
    Node *add_node(const Q &q, Node *parent, bool assoc = true);  // into the main tree
    void associate(Node *n);
    void set_main(Node *sub, bool in_main);     // whole subtree in/out of the main NN
    void rebuild_main_nn();
    void cut(Node *b);                          // edge (parent, b) deleted, b -> FR
    void kill(Node *n);                         // n dropped, its children -> FR
    void detach_from_parent(Node *n);
    void reverse_to(Node *n);                   // make n the root of its component
    void reroot(Node *n);
    void attach(Node *t, Node *via);            // t's component joins the main tree below via
    Node *nearest_main(const Q &q);
    void sample(Q &q);
    Q steer(const Q &from, const Q &to) const;
    bool edge_static_probe(const Q &a, const Q &b, const Moment &m);
    Node *connect_towards(Node *from, const Q &target, const Moment &m, bool &reached);
    void two_stage_extend(const Moment &m);
    int key_of(const Moment &m);
    bool find_path(Node *target, const Moment &m, std::vector<Node *> &path);
    bool reach_node(Node *t, const Moment &m, const ompl::base::PlannerTerminationCondition &ptc,
                    long budget);
    const std::vector<std::pair<int, Q>> &bias_targets(int s);
    int most_associated(int s, const std::vector<char> &usable, size_t &ci, double &cd);
    bool grasp_part(int s, StagePlan &sp, const ompl::base::PlannerTerminationCondition &ptc);
    bool move_part(int s, StagePlan &sp, const ompl::base::PlannerTerminationCondition &ptc);
    void report(int s, double t0);
    std::string stage_name(int s) const;

    MotionKit &kit_;
    ompl::RNG rng_;
    ompl::base::StateSamplerPtr sampler_;
    std::deque<Node> nodes_;
    std::shared_ptr<ompl::NearestNeighbors<Node *>> nn_;      // main tree
    std::shared_ptr<ompl::NearestNeighbors<Node *>> fr_nn_;   // forest roots FR
    Node *root_ = nullptr;
    Node *home_ = nullptr;
    double root_width_m_ = -1.0;                              // hand opening at the root; < 0: at home (unchecked sweep)
    int asc_from_ = 0;                                        // first stage new nodes are associated with
    std::vector<std::vector<std::vector<Asc>>> asc_;          // [stage][fg] associated nodes
    std::vector<std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>>> fg_axes_;  // [stage][fg] (gcp, z)
    std::vector<std::vector<Eigen::Matrix3d>> fg_rot_;        // [stage][fg] TCP orientation at the pick
    // How much of a resting piece's pose error (on the table, about the vertical) the
    // grip takes out: 0.5 (closing axis horizontal) + 0.5 (approach vertical: the turn). [0, 1]
    std::vector<std::vector<double>> fg_centre_;
    const std::vector<std::pair<int, Q>> *bias_goals_ = nullptr;  // grasp phase: standoff configurations
    std::vector<std::pair<int, Q>> bias_store_;               // what bias_targets() returned last
    const Node *bias_node_ = nullptr;                         // move phase: the pre-target
    std::map<std::tuple<int, int, int, long>, int> keys_;
    // Non-tree edges find_path checked: (from id, to id, moment key) -> free.
    std::map<std::tuple<uint32_t, uint32_t, int>, bool> skip_edges_;
    // Edges found in collision in the current phase (ids, smaller first):
    // never linked again, or the same cut would repeat forever.
    std::set<std::pair<uint32_t, uint32_t>> bad_edges_;
    static std::pair<uint32_t, uint32_t> edge_id(const Node *a, const Node *b) {
        return a->id < b->id ? std::make_pair(a->id, b->id) : std::make_pair(b->id, a->id);
    }
    std::vector<Step> steps_;
    std::string failure_;
    double solve_t0_ = 0.0;
};

// Uniform sampling in a joint box narrower than the joint limits (see
// main.cpp / README: the +-2 pi joints are sampled in [-pi, pi], the shoulder
// in [-pi, 0] so the upper arm points up from the table).
class JointBoxSampler : public ompl::base::StateSampler {
public:
    JointBoxSampler(const ompl::base::StateSpace *space, const Q &lo, const Q &hi);
    void sampleUniform(ompl::base::State *state) override;
    void sampleUniformNear(ompl::base::State *state, const ompl::base::State *near, double distance) override;
    void sampleGaussian(ompl::base::State *state, const ompl::base::State *mean, double stdDev) override;

private:
    Q lo_, hi_;
};

}  // namespace plan
