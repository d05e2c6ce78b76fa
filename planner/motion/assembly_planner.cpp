// AssemblyPlanner: setup, the goal-bias targets, Grasp_Part (Algorithm 3),
// Move_Part (Algorithm 4) and solve(); the tree it grows is in
// assembly_tree.cpp.
#include "assembly_planner.hpp"
#include "profile_nn.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Time.h>

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <cmath>
#include <limits>

namespace ob = ompl::base;

namespace plan {

namespace {
double now_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
// Iterations of growth spent on one place direction before the next is tried.
constexpr long kDirectionBudget = 4000;
}  // namespace

// ---- sampler ---------------------------------------------------------------

JointBoxSampler::JointBoxSampler(const ob::StateSpace *space, const Q &lo, const Q &hi)
    : ob::StateSampler(space), lo_(lo), hi_(hi) {}

void JointBoxSampler::sampleUniform(ob::State *state) {
    double *v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int j = 0; j < UR5E_DOF; ++j) v[j] = rng_.uniformReal(lo_[j], hi_[j]);
}

void JointBoxSampler::sampleUniformNear(ob::State *state, const ob::State *near, double distance) {
    double *v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const double *c = near->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int j = 0; j < UR5E_DOF; ++j)
        v[j] = rng_.uniformReal(std::max(lo_[j], c[j] - distance), std::min(hi_[j], c[j] + distance));
}

void JointBoxSampler::sampleGaussian(ob::State *state, const ob::State *mean, double stdDev) {
    double *v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const double *c = mean->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int j = 0; j < UR5E_DOF; ++j)
        v[j] = std::min(hi_[j], std::max(lo_[j], rng_.gaussian(c[j], stdDev)));
}

// ---- planner ---------------------------------------------------------------

AssemblyPlanner::AssemblyPlanner(const ob::SpaceInformationPtr &si, MotionKit &kit)
    : ob::Planner(si, "AssemblyRRT"), kit_(kit) {
    specs_.approximateSolutions = false;
    specs_.directed = false;
    specs_.multithreaded = false;
    declareParam<double>("pr", this, &AssemblyPlanner::setPr, &AssemblyPlanner::getPr, "0.:0.05:1.");
    declareParam<double>("d_safe", this, &AssemblyPlanner::setDSafe, &AssemblyPlanner::getDSafe, "0.:0.005:0.2");
    declareParam<double>("d_preasm", this, &AssemblyPlanner::setDPreasm, &AssemblyPlanner::getDPreasm,
                         "0.01:0.005:0.3");
    declareParam<double>("w_alpha", this, &AssemblyPlanner::setWAlpha, &AssemblyPlanner::getWAlpha, "0.:0.1:1.");
    declareParam<double>("w_beta", this, &AssemblyPlanner::setWBeta, &AssemblyPlanner::getWBeta, "0.:0.1:1.");
    declareParam<double>("range", this, &AssemblyPlanner::setRange, &AssemblyPlanner::getRange, "0.05:0.05:3.");
    declareParam<double>("goal_bias", this, &AssemblyPlanner::setGoalBias, &AssemblyPlanner::getGoalBias,
                         "0.:0.05:1.");
    declareParam<double>("approach_step", this, &AssemblyPlanner::setApproachStep,
                         &AssemblyPlanner::getApproachStep, "0.001:0.001:0.05");
}

AssemblyPlanner::~AssemblyPlanner() { freeMemory(); }

void AssemblyPlanner::setup() {
    ob::Planner::setup();
    if (!nn_) {
        nn_ = std::make_shared<prof::TimedGNAT<Node *>>();
        nn_->setDistanceFunction([](const Node *a, const Node *b) { return q_dist(a->q, b->q); });
    }
    if (!fr_nn_) {
        fr_nn_ = std::make_shared<prof::TimedLinear<Node *>>();
        fr_nn_->setDistanceFunction([](const Node *a, const Node *b) { return q_dist(a->q, b->q); });
    }
    if (!sampler_) sampler_ = si_->allocStateSampler();
}

void AssemblyPlanner::freeMemory() {
    for (Node &n : nodes_)
        if (n.state) si_->freeState(n.state);
    nodes_.clear();
    if (nn_) nn_->clear();
    if (fr_nn_) fr_nn_->clear();
    root_ = home_ = nullptr;
    asc_.clear();
    fg_axes_.clear();
    fg_rot_.clear();
    fg_centre_.clear();
}

void AssemblyPlanner::clear() {
    ob::Planner::clear();
    freeMemory();
    keys_.clear();
    skip_edges_.clear();
    steps_.clear();
    failure_.clear();
}

size_t AssemblyPlanner::tree_size() const { return nn_ ? nn_->size() : 0; }
size_t AssemblyPlanner::forest_roots() const { return fr_nn_ ? fr_nn_->size() : 0; }

void AssemblyPlanner::getPlannerData(ob::PlannerData &data) const {
    ob::Planner::getPlannerData(data);
    for (const Node &n : nodes_) {
        if (n.dead || !n.in_main) continue;
        if (!n.parent)
            data.addStartVertex(ob::PlannerDataVertex(n.state));
        else
            data.addEdge(ob::PlannerDataVertex(n.parent->state), ob::PlannerDataVertex(n.state));
    }
    // Forest roots are tagged 1 (their subtrees are left out).
    for (const Node &n : nodes_)
        if (!n.dead && n.is_root_of_forest) data.addVertex(ob::PlannerDataVertex(n.state, 1));
}


std::string AssemblyPlanner::stage_name(int s) const {
    const Stage &st = kit_.stage(s);
    return std::string("piece ") + st.piece + " stage " + std::to_string(s) + " (pose " +
           std::to_string(st.k_from) + " -> " + std::to_string(st.k_to) + ")";
}

// Goal-bias targets of the grasp phase of stage s (sampling only, not part of
// the paper's algorithms): per usable grasp up to two IK configurations of
// its standoff pose behind d_safe (else of its pre-grasp), free at the reach
// moment and able to start the approach line. Unlike the baseline's goals
// (MotionKit::pregrasp_goals) their approach lines and lift are not planned
// here: Grasp_Part checks those for the candidate it picks, and planning
// them for every target cost the paper algorithm as much as its whole search
// (measured, callgrind: a third of the instructions on formation5).
const std::vector<std::pair<int, Q>> &AssemblyPlanner::bias_targets(int s) {
    bias_store_.clear();
    const uint64_t c0 = kit_.stats().node_checks;
    const std::vector<char> &u = kit_.usable(s);
    std::vector<Q> sols;
    for (int fg = 0; fg < (int)u.size(); ++fg) {
        if (!u[fg]) continue;
        const Moment m = kit_.reach(s, fg);
        for (const double extra : {0.03, -1.0}) {
            const Eigen::Isometry3d T = extra > 0.0 ? kit_.standoff_pose(s, fg, extra) : kit_.pregrasp_pose(s, fg);
            kit_.arm().ik_all(T, root_->q, sols);
            int kept = 0;
            for (const Q &q : sols) {
                if (!kit_.line_can_start(q, kit_.pregrasp_pose(s, fg)) || !kit_.node_full(q, m)) continue;
                bias_store_.emplace_back(fg, q);
                if (++kept >= 2) break;
            }
            if (kept > 0) break;
        }
    }
    kit_.stats().prefilter_checks += kit_.stats().node_checks - c0;
    return bias_store_;
}

// The feasible grasp with the most associated nodes (in the main tree),
// among those with a candidate within approach_radius: a task-space approach
// from across the workspace almost always fails, so the tree grows on until
// it is near (goal bias towards the standoff). Drops dead nodes from the
// lists; ci / cd: the candidate (index into asc_[s][fg]) nearest in task
// space and its distance. -1 when no grasp has a candidate near enough.
int AssemblyPlanner::most_associated(int s, const std::vector<char> &usable, size_t &ci, double &cd) {
    int fg = -1;
    size_t most = 0;
    const double rmax = kit_.params().approach_radius;
    for (int g = 0; g < (int)usable.size(); ++g) {
        if (!usable[g]) continue;
        auto &lst = asc_[s][g];
        lst.erase(std::remove_if(lst.begin(), lst.end(), [](const Asc &a) { return a.n->dead; }), lst.end());
        size_t cnt = 0, best_i = 0;
        double best_d = std::numeric_limits<double>::infinity();
        for (size_t i = 0; i < lst.size(); ++i) {
            if (!lst[i].n->in_main) continue;
            ++cnt;
            if (lst[i].dist < best_d) {
                best_d = lst[i].dist;
                best_i = i;
            }
        }
        if (best_d <= rmax && cnt > most) {
            most = cnt;
            fg = g;
            ci = best_i;
            cd = best_d;
        }
    }
    return fg;
}

// Algorithm 3.
bool AssemblyPlanner::grasp_part(int s, StagePlan &sp, const ob::PlannerTerminationCondition &ptc) {
    std::vector<char> usable = kit_.usable(s);
    if (std::find(usable.begin(), usable.end(), 1) == usable.end()) {
        failure_ = stage_name(s) + ": no feasible grasp is reachable by the arm at both the pick and the place";
        return false;
    }
    // Every path of a grasp starts at the root with the hand opened there
    // to that grasp's width: one that collides there is refused now, not
    // after the time limit (the retreat's next_start_ok keeps one free).
    std::string root_why;
    for (int g = 0; g < (int)usable.size(); ++g) {
        if (!usable[g]) continue;
        const double w1 = kit_.open_width(s, g), w0 = root_width_m_ < 0.0 ? w1 : root_width_m_;
        if (kit_.width_sweep_ok(root_->q, kit_.reach(s, g), w0, w1)) continue;
        usable[g] = 0;
        if (root_why.empty()) root_why = kit_.explain(root_->q, kit_.reach(s, g));
        if (root_why.empty()) root_why = "while the fingers move to it";
    }
    if (std::find(usable.begin(), usable.end(), 1) == usable.end()) {
        failure_ = stage_name(s) + ": the hand collides where the stage starts, at every usable grasp's opening (" +
                   root_why + ")";
        return false;
    }
    asc_from_ = s;
    bad_edges_.clear();
    bias_goals_ = &bias_targets(s);
    bias_node_ = nullptr;
    if (kit_.params().verbose) {
        std::string u;
        for (size_t g = 0; g < usable.size(); ++g) u += usable[g] ? '1' : '0';
        std::fprintf(stderr, "  %s: usable grasps %s, %zu standoff configurations\n", stage_name(s).c_str(), u.c_str(),
                     bias_goals_->size());
    }
    const Moment grow = kit_.reach(s, -1);
    std::vector<Node *> path;
    std::vector<Q> to_pre, to_grasp, lift;
    while (!ptc) {
        two_stage_extend(grow);
        if (rng_.uniform01() >= kit_.params().pr) continue;
        size_t ci = 0;
        double cd = 0.0;
        const int fg = most_associated(s, usable, ci, cd);
        if (fg < 0) continue;
        auto &lst = asc_[s][fg];
        Node *cand = lst[ci].n;
        ++kit_.stats().grasp_attempts;
        const Moment m = kit_.reach(s, fg);
        auto drop = [&]() {
            auto &l = asc_[s][fg];
            l.erase(std::remove_if(l.begin(), l.end(), [&](const Asc &a) { return a.n == cand; }), l.end());
        };
        // What line() would refuse before its first step costs no collision
        // check: test it before the path to the candidate is checked.
        std::string why;
        if (!kit_.line_can_start(cand->q, kit_.pregrasp_pose(s, fg), &why)) {
            if (kit_.params().verbose)
                std::fprintf(stderr, "  grasp %d: approach to the pre-grasp from %u (%.3f m): %s\n", fg, cand->id,
                             cd, why.c_str());
            drop();
            continue;
        }
        if (!find_path(cand, m, path)) {
            if (kit_.params().verbose) std::fprintf(stderr, "  grasp %d: path to candidate %u collides\n", fg, cand->id);
            drop();
            continue;
        }
        // Approach the pre-grasp, then the grasp, in task space; the steps
        // become tree nodes as they are verified.
        const bool pre_ok = kit_.line(cand->q, kit_.pregrasp_pose(s, fg), m, to_pre, &why);
        if (!pre_ok) {
            if (kit_.params().verbose)
                std::fprintf(stderr, "  grasp %d: approach to the pre-grasp from %u (%.3f m): %s\n", fg, cand->id,
                             cd, why.c_str());
            drop();
            continue;
        }
        const bool grasp_ok = kit_.line(to_pre.back(), kit_.stage(s).feasible[fg].T_world_tcp_pick, m, to_grasp, &why);
        if (!grasp_ok) {
            if (kit_.params().verbose) std::fprintf(stderr, "  grasp %d: approach to the grasp: %s\n", fg, why.c_str());
            drop();
            continue;
        }
        // Close_fingers, then the lift (a property of the grasp, not of the node).
        Eigen::Isometry3d T_lift;
        if (!kit_.plan_lift(s, fg, to_grasp.back(), lift, T_lift, &why)) {
            if (kit_.params().verbose) std::fprintf(stderr, "  grasp %d: lift: %s\n", fg, why.c_str());
            usable[fg] = 0;
            if (std::find(usable.begin(), usable.end(), 1) == usable.end()) {
                failure_ = stage_name(s) + ": no grasp can lift the piece";
                return false;
            }
            continue;
        }
        sp.fg = fg;
        sp.to_pick.clear();
        for (size_t i = 1; i < path.size(); ++i) sp.to_pick.push_back(path[i]->q);
        sp.to_pre = to_pre;
        sp.to_grasp = to_grasp;
        sp.lift = lift;
        sp.T_lift = T_lift;
        // The pre-grasp joins the tree below the candidate, the lifted
        // configuration below its nearest tree node; both edges are joint-space
        // edges like any other, checked when a path uses them.
        add_node(to_pre.back(), cand, false);
        Node *top = add_node(lift.back(), nearest_main(lift.back()), false);
        reroot(top);
        return true;
    }
    failure_ = stage_name(s) + ": time limit reached while grasping";
    return false;
}

// Algorithm 4.
bool AssemblyPlanner::move_part(int s, StagePlan &sp, const ob::PlannerTerminationCondition &ptc) {
    const int fg = sp.fg;
    const StageGrasp &g = kit_.stage(s).feasible[fg];
    const Moment mc = kit_.transit(s, fg, g.pad_rotation_rad);
    const int key = key_of(mc);
    asc_from_ = s + 1;
    bad_edges_.clear();
    bias_goals_ = nullptr;
    std::vector<Eigen::Vector3d> w = kit_.directions(s, fg), parked;
    std::vector<Q> insertion, lower, retreat;
    std::vector<Node *> path;
    while (!ptc) {
        if (w.empty()) {
            if (parked.empty()) break;
            w.swap(parked);  // directions that only ran out of budget get another turn
        }
        const int ai = MotionKit::pick_direction(w, rng_);
        const Eigen::Vector3d a = w[ai];
        ++kit_.stats().place_attempts;
        Q q_pre;
        Eigen::Isometry3d T_retreat;
        if (!kit_.plan_insertion(s, fg, a, root_->q, q_pre, insertion, lower)) {
            if (kit_.params().verbose)
                std::fprintf(stderr, "  place dir (%.2f %.2f %.2f): no pre-target / insertion\n", a.x(), a.y(), a.z());
            w.erase(w.begin() + ai);
            continue;
        }
        std::string why;
        if (!kit_.plan_retreat(s, fg, a, lower.empty() ? insertion.back() : lower.back(), retreat, T_retreat, &why)) {
            if (kit_.params().verbose)
                std::fprintf(stderr, "  place dir (%.2f %.2f %.2f): retreat: %s\n", a.x(), a.y(), a.z(), why.c_str());
            w.erase(w.begin() + ai);
            continue;
        }
        Node *t = new_node(q_pre);
        t->node_key = key;
        bias_node_ = t;
        const bool ok = reach_node(t, mc, ptc, kDirectionBudget);
        bias_node_ = nullptr;
        if (!ok) {
            if (kit_.params().verbose)
                std::fprintf(stderr, "  place dir (%.2f %.2f %.2f): pre-target not connected (%s)\n", a.x(), a.y(),
                             a.z(), t->dead ? "dropped" : "budget");
            if (!t->dead && !ptc) parked.push_back(a);
            w.erase(w.begin() + ai);
            continue;
        }
        if (!find_path(t, mc, path)) continue;  // cannot happen: reach_node just checked it
        sp.a = a;
        sp.to_place.clear();
        for (size_t i = 1; i < path.size(); ++i) sp.to_place.push_back(path[i]->q);
        sp.insertion = insertion;
        sp.lower = lower;
        sp.T_insert = kit_.insert_pose(s, fg, a);
        sp.retreat = retreat;
        sp.T_retreat = T_retreat;
        // The retreated configuration joins the tree below its nearest node
        // (usually the pre-target), a lazy edge like any other.
        Node *back = add_node(retreat.back(), nearest_main(retreat.back()), false);
        reroot(back);
        root_width_m_ = kit_.open_width(s, fg);
        return true;
    }
    failure_ = stage_name(s) + (ptc ? ": time limit reached while moving the piece to its target"
                                    : ": no place direction can be approached");
    return false;
}

void AssemblyPlanner::report(int s, double t0) {
    if (!on_stage) return;
    StageReport r;
    const Stage &st = kit_.stage(s);
    r.piece = st.piece;
    r.k_from = st.k_from;
    r.k_to = st.k_to;
    r.tree_size = tree_size();
    r.forest_roots = forest_roots();
    r.checks = kit_.stats().node_checks + kit_.stats().edge_checks;
    r.elapsed_s = now_s() - t0;
    on_stage(r);
}

ob::PlannerStatus AssemblyPlanner::solve(const ob::PlannerTerminationCondition &ptc) {
    checkValidity();
    const double t0 = now_s();
    freeMemory();
    steps_.clear();
    failure_.clear();
    const ob::State *start = pis_.nextStart();
    if (!start) {
        failure_ = "no start configuration";
        return ob::PlannerStatus::INVALID_START;
    }
    Q home;
    for (int j = 0; j < UR5E_DOF; ++j) home[j] = start->as<ob::RealVectorStateSpace::StateType>()->values[j];

    const int S = kit_.num_stages();
    asc_.assign(S, {});
    fg_axes_.assign(S, {});
    fg_rot_.assign(S, {});
    fg_centre_.assign(S, {});
    for (int s = 0; s < S; ++s) {
        const Stage &st = kit_.stage(s);
        asc_[s].assign(st.feasible.size(), {});
        for (const StageGrasp &g : st.feasible) {
            fg_axes_[s].emplace_back(g.T_world_tcp_pick.translation(), g.T_world_tcp_pick.linear().col(2));
            fg_rot_[s].push_back(g.T_world_tcp_pick.linear());
            const Eigen::Matrix3d &R = g.T_world_tcp_pick.linear();
            fg_centre_[s].push_back(0.5 * (1.0 - std::fabs(R(2, 1))) + 0.5 * std::fabs(R(2, 2)));
        }
    }
    asc_from_ = 0;
    root_ = home_ = add_node(home, nullptr);
    root_width_m_ = -1.0;
    if (S > 0 && !kit_.node_full(home, kit_.reach(0, -1))) {
        failure_ = "the home configuration is in collision";
        return ob::PlannerStatus::INVALID_START;
    }

    std::vector<StagePlan> plans;
    for (int s = 0; s < S; ++s) {
        StagePlan sp;
        sp.stage = s;
        sp.start = root_->q;
        if (!grasp_part(s, sp, ptc) || !move_part(s, sp, ptc)) {
            OMPL_INFORM("%s: %s", getName().c_str(), failure_.c_str());
            return ptc ? ob::PlannerStatus::TIMEOUT : ob::PlannerStatus::ABORT;
        }
        plans.push_back(sp);
        report(s, t0);
    }
    std::vector<Q> home_path;
    const Moment fin = kit_.done();
    if (kit_.params().return_home) {
        asc_from_ = S;
        bad_edges_.clear();
        Node *h = home_;
        if (h->dead) h = new_node(home);
        bias_node_ = h;
        std::vector<Node *> path;
        const bool ok = reach_node(h, fin, ptc, std::numeric_limits<long>::max()) && find_path(h, fin, path);
        bias_node_ = nullptr;
        if (!ok) {
            failure_ = "return to home: time limit reached";
            return ob::PlannerStatus::TIMEOUT;
        }
        for (size_t i = 1; i < path.size(); ++i) home_path.push_back(path[i]->q);
    }

    // Shortcutting (10b): every joint path against the scene of its own stage.
    for (StagePlan &sp : plans) {
        kit_.shortcut_stage(sp, rng_);
    }
    for (size_t i = 0; i < plans.size(); ++i) kit_.check_open_overlap(plans[i], i ? &plans[i - 1] : nullptr);
    for (const StagePlan &sp : plans) kit_.emit_stage(sp, steps_);
    if (!home_path.empty())
        kit_.emit_home(plans.empty() ? home : plans.back().retreat.back(), home_path, fin, rng_, steps_);
    kit_.check_blends(home, steps_);

    // The whole motion as an OMPL path (joint waypoints and line steps).
    auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
    path->append(start);
    ob::State *tmp = si_->allocState();
    for (const Step &st : steps_) {
        if (st.kind != Step::Joint && st.kind != Step::Line) continue;
        for (const Q &q : st.q) {
            double *v = tmp->as<ob::RealVectorStateSpace::StateType>()->values;
            for (int j = 0; j < UR5E_DOF; ++j) v[j] = q[j];
            path->append(tmp);
        }
    }
    si_->freeState(tmp);
    pdef_->addSolutionPath(path, false, 0.0, getName());
    return ob::PlannerStatus::EXACT_SOLUTION;
}

}  // namespace plan
