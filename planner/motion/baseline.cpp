#include "baseline.hpp"
#include "profile_nn.hpp"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalStates.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <map>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace plan {

namespace {

// Counter of nearest-neighbour queries inside RRTConnect (single-threaded):
// the NN structures RRTConnect makes in setup() keep this pointer.
uint64_t *g_nn_counter = nullptr;

template <typename T>
class CountingGNAT : public prof::TimedGNAT<T> {
public:
    CountingGNAT() { this->counter = g_nn_counter; }
};

Q to_q(const ob::State *s) {
    Q q;
    const double *v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int j = 0; j < UR5E_DOF; ++j) q[j] = v[j];
    return q;
}

void from_q(const Q &q, ob::State *s) {
    double *v = s->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int j = 0; j < UR5E_DOF; ++j) v[j] = q[j];
}

// Full check of a configuration against the scene of one moment.
class KitValidity : public ob::StateValidityChecker {
public:
    KitValidity(const ob::SpaceInformationPtr &si, MotionKit &kit, const Moment &m)
        : ob::StateValidityChecker(si), kit_(kit), m_(m) {}
    bool isValid(const ob::State *s) const override { return kit_.node_full(to_q(s), m_); }

private:
    MotionKit &kit_;
    Moment m_;
};

// Edge check at the paper planner's resolution (MotionKit::edge_full); the
// end state is checked too, as OMPL's DiscreteMotionValidator does.
class KitMotion : public ob::MotionValidator {
public:
    KitMotion(const ob::SpaceInformationPtr &si, MotionKit &kit, const Moment &m)
        : ob::MotionValidator(si), kit_(kit), m_(m) {}
    bool checkMotion(const ob::State *s1, const ob::State *s2) const override {
        const Q a = to_q(s1), b = to_q(s2);
        if (!kit_.node_full(b, m_)) {
            ++invalid_;
            return false;
        }
        if (!kit_.edge_full(a, b, m_)) {
            ++invalid_;
            return false;
        }
        ++valid_;
        return true;
    }
    bool checkMotion(const ob::State *s1, const ob::State *s2, std::pair<ob::State *, double> &lastValid) const override {
        // Sequential walk, so that the last valid state is known.
        const Q a = to_q(s1), b = to_q(s2);
        const int n = std::max(1, (int)std::ceil(q_maxnorm(a, b) / kit_.params().edge_resolution));
        Q q;
        for (int i = 1; i <= n; ++i) {
            const double t = (double)i / n;
            for (int j = 0; j < UR5E_DOF; ++j) q[j] = a[j] + t * (b[j] - a[j]);
            ++kit_.stats().edge_checks;
            if (!kit_.node_full(q, m_)) {
                const double tv = (double)(i - 1) / n;
                if (lastValid.first) {
                    Q qv;
                    for (int j = 0; j < UR5E_DOF; ++j) qv[j] = a[j] + tv * (b[j] - a[j]);
                    from_q(qv, lastValid.first);
                }
                lastValid.second = tv;
                ++invalid_;
                return false;
            }
        }
        ++valid_;
        return true;
    }

private:
    MotionKit &kit_;
    Moment m_;
};

}  // namespace

BaselinePlanner::BaselinePlanner(const ob::StateSpacePtr &space, MotionKit &kit) : space_(space), kit_(kit) {}

std::string BaselinePlanner::stage_name(int s) const {
    const Stage &st = kit_.stage(s);
    return std::string("piece ") + st.piece + " stage " + std::to_string(s) + " (pose " +
           std::to_string(st.k_from) + " -> " + std::to_string(st.k_to) + ")";
}

bool BaselinePlanner::query(const Q &a, const std::vector<Q> &goals, const Moment &m,
                            const ob::PlannerTerminationCondition &ptc, double budget_s, std::vector<Q> &path) {
    path.clear();
    auto si = std::make_shared<ob::SpaceInformation>(space_);
    si->setStateValidityChecker(std::make_shared<KitValidity>(si, kit_, m));
    si->setMotionValidator(std::make_shared<KitMotion>(si, kit_, m));
    si->setup();
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::State *st = si->allocState();
    from_q(a, st);
    pdef->addStartState(st);
    auto goal = std::make_shared<ob::GoalStates>(si);
    for (const Q &g : goals) {
        from_q(g, st);
        goal->addState(st);
    }
    si->freeState(st);
    pdef->setGoal(goal);
    auto rrt = std::make_shared<og::RRTConnect>(si);
    rrt->setRange(kit_.params().range);
    rrt->setProblemDefinition(pdef);
    // The trees' NN structures take the counter when they are made (setup()).
    g_nn_counter = &kit_.stats().nn_queries;
    rrt->setNearestNeighbors<CountingGNAT>();  // also runs setup()
    const ob::PlannerStatus status =
        rrt->solve(ob::plannerOrTerminationCondition(ptc, ob::timedPlannerTerminationCondition(budget_s)));
    g_nn_counter = nullptr;
    ob::PlannerData pd(si);
    rrt->getPlannerData(pd);
    last_tree_size_ = pd.numVertices();
    kit_.stats().tree_nodes += pd.numVertices();
    if (status != ob::PlannerStatus::EXACT_SOLUTION) return false;
    auto *gp = pdef->getSolutionPath()->as<og::PathGeometric>();
    for (size_t i = 1; i < gp->getStateCount(); ++i) path.push_back(to_q(gp->getState(i)));
    return !path.empty();
}

// The grasp phase of stage s from cur: the first grasp with a path, approach
// lines and a lift.
bool BaselinePlanner::grasp_stage(int s, const Q &cur, const ob::PlannerTerminationCondition &ptc, double budget_s,
                                  StagePlan &sp) {
    const std::vector<char> &usable = kit_.usable(s);
    const auto &goals = kit_.pregrasp_goals(s, cur);
    // Grasps in order of their nearest pre-grasp configuration.
    std::map<int, std::vector<Q>> by_fg;
    std::map<int, double> near;
    for (const auto &g : goals) {
        by_fg[g.first].push_back(g.second);
        const double d = q_dist(cur, g.second);
        if (!near.count(g.first) || d < near[g.first]) near[g.first] = d;
    }
    std::vector<int> order;
    for (const auto &kv : by_fg) order.push_back(kv.first);
    std::stable_sort(order.begin(), order.end(), [&](int x, int y) { return near[x] < near[y]; });
    bool grasped = false;
    for (int fg : order) {
        if (ptc) break;
        if (!usable[fg]) continue;
        const Moment m = kit_.reach(s, fg);
        std::vector<Q> path, to_pre, to_grasp, lift;
        std::string why;
        if (!query(cur, by_fg[fg], m, ptc, budget_s, path)) {
            if (kit_.params().verbose) std::fprintf(stderr, "  baseline grasp %d: no path\n", fg);
            continue;
        }
        // The same approach segments as the paper planner: standoff ->
        // pre-grasp -> grasp (the first is empty when the goal was the pre-grasp).
        if (!kit_.line(path.back(), kit_.pregrasp_pose(s, fg), m, to_pre, &why) ||
            !kit_.line(to_pre.back(), kit_.stage(s).feasible[fg].T_world_tcp_pick, m, to_grasp, &why)) {
            if (kit_.params().verbose) std::fprintf(stderr, "  baseline grasp %d: approach: %s\n", fg, why.c_str());
            continue;
        }
        Eigen::Isometry3d T_lift;
        if (!kit_.plan_lift(s, fg, to_grasp.back(), lift, T_lift, &why)) {
            if (kit_.params().verbose) std::fprintf(stderr, "  baseline grasp %d: lift: %s\n", fg, why.c_str());
            continue;
        }
        sp.fg = fg;
        sp.to_pick = path;
        sp.to_pre = to_pre;
        sp.to_grasp = to_grasp;
        sp.lift = lift;
        sp.T_lift = T_lift;
        grasped = true;
        break;
    }
    if (!grasped) {
        failure_ = stage_name(s) + (ptc ? ": time limit reached while grasping" : ": no grasp could be reached");
        return false;
    }
    return true;
}

// The place phase of stage s from the lift: place directions drawn with the
// RNG, the first with an insertion, a retreat and a path to its pre-target.
bool BaselinePlanner::place_stage(int s, const ob::PlannerTerminationCondition &ptc, double budget_s, StagePlan &sp) {
    const StageGrasp &g = kit_.stage(s).feasible[sp.fg];
    const Moment mc = kit_.transit(s, sp.fg, g.pad_rotation_rad);
    std::vector<Eigen::Vector3d> w = kit_.directions(s, sp.fg);
    bool placed = false;
    while (!w.empty() && !ptc) {
        const int ai = MotionKit::pick_direction(w, rng_);
        const Eigen::Vector3d a = w[ai];
        w.erase(w.begin() + ai);
        Q q_pre;
        std::vector<Q> insertion, lower, retreat, path;
        Eigen::Isometry3d T_retreat;
        if (!kit_.plan_insertion(s, sp.fg, a, sp.lift.back(), q_pre, insertion, lower)) continue;
        if (!kit_.plan_retreat(s, sp.fg, a, lower.empty() ? insertion.back() : lower.back(), retreat, T_retreat, nullptr)) continue;
        if (!query(sp.lift.back(), {q_pre}, mc, ptc, budget_s, path)) continue;
        sp.a = a;
        sp.to_place = path;
        sp.insertion = insertion;
        sp.lower = lower;
        sp.T_insert = kit_.insert_pose(s, sp.fg, a);
        sp.retreat = retreat;
        sp.T_retreat = T_retreat;
        placed = true;
        break;
    }
    if (!placed) {
        failure_ = stage_name(s) + (ptc ? ": time limit reached while moving the piece to its target"
                                        : ": no place direction could be reached");
        return false;
    }
    return true;
}

bool BaselinePlanner::solve(const Q &home, const ob::PlannerTerminationCondition &ptc) {
    const auto t0 = std::chrono::steady_clock::now();
    steps_.clear();
    failure_.clear();
    const double budget_s = 2.0;  // per RRTConnect query, before the next grasp / direction is tried
    std::vector<StagePlan> plans;
    Q cur = home;
    for (int s = 0; s < kit_.num_stages() && !ptc; ++s) {
        StagePlan sp;
        sp.stage = s;
        sp.start = cur;
        if (!grasp_stage(s, cur, ptc, budget_s, sp) || !place_stage(s, ptc, budget_s, sp)) return false;
        plans.push_back(sp);
        cur = sp.retreat.back();
        if (on_stage) {
            StageReport r;
            r.piece = kit_.stage(s).piece;
            r.k_from = kit_.stage(s).k_from;
            r.k_to = kit_.stage(s).k_to;
            r.tree_size = last_tree_size_;
            r.checks = kit_.stats().node_checks + kit_.stats().edge_checks;
            r.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            on_stage(r);
        }
    }
    if (ptc) {
        failure_ = "time limit reached";
        return false;
    }
    std::vector<Q> home_path;
    const Moment fin = kit_.done();
    if (kit_.params().return_home && !query(cur, {home}, fin, ptc, 1e9, home_path)) {
        failure_ = "return to home: time limit reached";
        return false;
    }
    for (size_t i = 0; i < plans.size(); ++i) {
        kit_.shortcut_stage(plans[i], rng_);
        kit_.check_open_overlap(plans[i], i ? &plans[i - 1] : nullptr);
        kit_.emit_stage(plans[i], steps_);
    }
    if (!home_path.empty()) kit_.emit_home(cur, home_path, fin, rng_, steps_);
    kit_.check_blends(home, steps_);
    return true;
}

}  // namespace plan
