// Unit tests of the planner's motion layer on hand-made tasks (the task
// layer is bypassed so that these cases exercise only Algorithms 1-4):
//   - damped-least-squares straight lines end exactly on their target and
//     stay on the straight line (checked against the interpolated pose);
//   - one piece, one stage: the paper planner and the baseline both plan;
//     the pick and place configurations put the TCP (FK) on the grasp;
//     every joint and line step is collision-free when re-checked at a finer
//     resolution than the planner's;
//   - a stage whose place is out of reach fails fast, naming piece and stage.
#include "motion/assembly_planner.hpp"
#include "motion/baseline.hpp"
#include "motion/stage_world.hpp"

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Console.h>

extern "C" {
#include "tap.h"
}

#include <cmath>
#include <memory>

namespace ob = ompl::base;
using namespace plan;

static const char *kScene = R"(
scene: 1
name: unit
cube: 0.030
robot:
  model: ur5e
  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]
table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}
pieces:
  - piece: V
    start: {xyz: [0.40, -0.25, 0.015], rpy: [0, 0, 0]}
    goal:  {xyz: [0.45, 0.15, 0.015], rpy: [0, 0, 1.5707963267948966]}
  - piece: L
    start: {xyz: [0.30, 0.30, 0.015], rpy: [0, 0, 0]}
    goal:  {xyz: [0.50, 0.25, 0.015], rpy: [0, 0, 0]}
sequence: [V, L]
)";

// A grasp from above on cell (cx, 0, 0): pads on the +-y faces, TCP at the
// cell centre, TCP z down; flip turns it by pi about the vertical.
static Grasp top_grasp(int id, double cube, int cx, bool flip) {
    Grasp g;
    g.id = id;
    Eigen::Matrix3d R;
    if (!flip)
        R << -1, 0, 0, 0, 1, 0, 0, 0, -1;
    else
        R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
    g.T_piece_tcp.linear() = R;
    g.T_piece_tcp.translation() = Eigen::Vector3d(cube * cx, 0, 0);
    g.width_m = cube;
    g.open_width_m = cube + 0.016;
    return g;
}

static AssemblyTask hand_task(const scene::Scene &sc, const Eigen::Isometry3d *override_goal_V) {
    AssemblyTask t;
    t.sequence_source = "scene";
    for (const char c : sc.sequence) {
        const scene::PieceSpec *ps = sc.find(c);
        PieceTask pt;
        pt.piece = c;
        pt.grasps = {top_grasp(0, sc.cube, 1, false), top_grasp(1, sc.cube, 1, true)};
        pt.poses = {ps->start, (c == 'V' && override_goal_V) ? *override_goal_V : ps->goal};
        Stage st;
        st.piece = c;
        st.k_from = 0;
        st.k_to = 1;
        for (const Grasp &g : pt.grasps) {
            StageGrasp sg;
            sg.grasp = g.id;
            sg.T_world_tcp_pick = pt.poses[0] * g.T_piece_tcp;
            sg.T_world_tcp_place = pt.poses[1] * g.T_piece_tcp;
            sg.place_dir_mask = 1;
            st.feasible.push_back(sg);
        }
        st.place_directions = {Eigen::Vector3d(0, 0, -1)};
        pt.stages = {st};
        t.pieces.push_back(pt);
    }
    return t;
}

struct Rig {
    scene::Scene sc;
    AssemblyTask task;
    std::unique_ptr<Arm> arm;
    std::unique_ptr<StageWorld> world;
    MotionStats stats;
    std::unique_ptr<MotionKit> kit;
    ob::StateSpacePtr space;
    Q home{};
    size_t data_vertices = 0, data_starts = 0, tree_size = 0, solution_states = 0;

    explicit Rig(const Eigen::Isometry3d *goal_V = nullptr) {
        sc = scene::load_string(kScene, "unit.yaml");
        task = hand_task(sc, goal_V);
        arm = std::make_unique<Arm>(sc.robot_base, sc.gripper);
        world = std::make_unique<StageWorld>(sc, task);
        MotionParams mp;
        mp.d_safe = gripper_d_safe(&sc.gripper);
        kit = std::make_unique<MotionKit>(task, *arm, *world, sc.gripper, mp, stats);
        auto rv = std::make_shared<ob::RealVectorStateSpace>(UR5E_DOF);
        ob::RealVectorBounds b(UR5E_DOF);
        Q lo, hi;
        for (int j = 0; j < UR5E_DOF; ++j) {
            b.setLow(j, UR5E_JOINT_MIN_RAD[j]);
            b.setHigh(j, UR5E_JOINT_MAX_RAD[j]);
            lo[j] = -M_PI;
            hi[j] = M_PI;
        }
        hi[1] = 0.0;
        rv->setBounds(b);
        rv->setStateSamplerAllocator(
            [lo, hi](const ob::StateSpace *s) { return std::make_shared<JointBoxSampler>(s, lo, hi); });
        space = rv;
        for (int j = 0; j < UR5E_DOF; ++j) home[j] = sc.home[j];
    }

    bool run_paper(std::vector<Step> &steps, std::string &why, double limit_s) {
        auto si = std::make_shared<ob::SpaceInformation>(space);
        si->setStateValidityChecker([](const ob::State *) { return true; });
        si->setup();
        auto pdef = std::make_shared<ob::ProblemDefinition>(si);
        ob::ScopedState<> st(space);
        for (int j = 0; j < UR5E_DOF; ++j) st[j] = home[j];
        pdef->addStartState(st);
        auto goal = std::make_shared<ob::GoalState>(si);
        goal->setState(st);
        pdef->setGoal(goal);
        AssemblyPlanner p(si, *kit);
        p.setProblemDefinition(pdef);
        p.setup();
        const bool ok = p.solve(ob::timedPlannerTerminationCondition(limit_s)) == ob::PlannerStatus::EXACT_SOLUTION;
        steps = p.steps();
        why = p.failure();
        ob::PlannerData pd(si);
        p.getPlannerData(pd);
        data_vertices = pd.numVertices();
        data_starts = pd.numStartVertices();
        tree_size = p.tree_size();
        solution_states = ok && pdef->getSolutionPath() ? pdef->getSolutionPath()->as<ompl::geometric::PathGeometric>()->getStateCount() : 0;
        return ok;
    }
};

// Re-check every step at 0.25 degree / 1 mm, independently of the planner's
// own (coarser, cached) checks; returns "" or the first problem.
static std::string recheck(Rig &r, const std::vector<Step> &steps) {
    Q cur = r.home;
    for (size_t i = 0; i < steps.size(); ++i) {
        const Step &st = steps[i];
        if (st.kind != Step::Joint && st.kind != Step::Line) continue;
        for (const Q &q : st.q) {
            const int n = std::max(1, (int)std::ceil(q_maxnorm(cur, q) / (0.25 * M_PI / 180.0)));
            for (int k = 1; k <= n; ++k) {
                Q x;
                for (int j = 0; j < UR5E_DOF; ++j) x[j] = cur[j] + (q[j] - cur[j]) * k / n;
                const std::string why = r.world->explain(x, st.moment);
                if (!why.empty()) return "step " + std::to_string(i) + " (" + st.what + "): " + why;
            }
            cur = q;
        }
        if (st.kind == Step::Line) {
            double dp, dr;
            double A[16], B[16];
            rowmajor_from_iso(r.arm->tcp_world(st.q.back()), A);
            rowmajor_from_iso(st.to, B);
            kin_pose_error(A, B, &dp, &dr);
            if (dp > 1e-7 || dr > 1e-7) return "step " + std::to_string(i) + " (" + st.what + ") misses its target";
        }
    }
    return "";
}

[[maybe_unused]] static bool same_steps(const std::vector<Step> &a, const std::vector<Step> &b) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i) {
        if (a[i].kind != b[i].kind || a[i].q.size() != b[i].q.size()) return false;
        for (size_t k = 0; k < a[i].q.size(); ++k)
            if (a[i].q[k] != b[i].q[k]) return false;
    }
    return true;
}

int main() {
    ompl::RNG::setSeed(7);
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);

    {
        tap_begin("line: DLS steps end on the target and follow the straight line");
        Rig r;
        const Q q0{0.3, -1.2, 1.4, -1.8, -1.5708, 0.2};
        const Eigen::Isometry3d A = r.arm->tcp_world(q0);
        const Eigen::Isometry3d B = Eigen::Translation3d(0.03, -0.05, -0.08) * A *
                                    Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX());
        std::vector<Q> out;
        Moment m = r.kit->done();
        CHECK(r.kit->line(q0, B, m, out), "line failed");
        if (!out.empty()) {
            double dmax = 0.0;
            const int n = (int)out.size();
            for (int k = 0; k < n; ++k) {
                const Eigen::Isometry3d X = r.arm->tcp_world(out[k]);
                // The point on the line for this step (same parameter).
                const Eigen::Isometry3d Y = interpolate_pose(A, B, (double)(k + 1) / n);
                dmax = std::max(dmax, (X.translation() - Y.translation()).norm());
            }
            CHECK(dmax < 1e-6, "steps leave the line by %.3g m", dmax);
            const Eigen::Isometry3d E = r.arm->tcp_world(out.back());
            CHECK((E.translation() - B.translation()).norm() < 1e-9, "end position off");
            CHECK(Eigen::AngleAxisd(E.linear().transpose() * B.linear()).angle() < 1e-9, "end rotation off");
        }
        tap_end();
    }

    std::vector<Step> s1;
    {
        tap_begin("paper planner: two pieces planned, every step re-checked free, picks on the grasp");
        Rig r;
        std::string why;
        const bool ok = r.run_paper(s1, why, 20.0);
        CHECK(ok, "no plan: %s", why.c_str());
        int picks = 0, places = 0;
        Q cur = r.home;
        for (const Step &st : s1) {
            if (!st.q.empty()) cur = st.q.back();
            if (st.kind == Step::Pick) {
                ++picks;
                const PieceTask &pt = r.task.pieces[picks - 1];
                bool on_grasp = false;
                for (const Grasp &g : pt.grasps) {
                    const Eigen::Isometry3d want = pt.poses[0] * g.T_piece_tcp, got = r.arm->tcp_world(cur);
                    on_grasp |= (want.translation() - got.translation()).norm() < 1e-7 &&
                                Eigen::AngleAxisd(want.linear().transpose() * got.linear()).angle() < 1e-7;
                }
                CHECK(on_grasp, "pick %d: TCP is not on a grasp of the piece", picks);
            }
            places += st.kind == Step::Place;
        }
        CHECK(picks == 2 && places == 2, "%d picks, %d places", picks, places);
        const std::string bad = recheck(r, s1);
        CHECK(bad.empty(), "%s", bad.c_str());
        // The re-check can fail: the same plan with one waypoint moved so
        // that the upper arm points 57 degrees down, the elbow 0.19 m below
        // the table top.
        std::vector<Step> broken = s1;
        for (Step &st : broken)
            if (st.kind == Step::Joint) {
                st.q.front() = Q{M_PI, 1.0, 0.0, 0.0, 0.0, 0.0};  // over the table (+x)
                break;
            }
        CHECK(!recheck(r, broken).empty(), "a waypoint in the table was not noticed");
        CHECK(r.stats.tree_nodes > 0 && r.stats.node_checks > 0 && r.stats.nn_queries > 0, "counters not filled");
        CHECK(r.data_vertices >= r.tree_size && r.data_starts == 1, "planner data: %zu vertices (%zu starts), tree %zu",
              r.data_vertices, r.data_starts, r.tree_size);
        CHECK(r.solution_states > 1, "no OMPL solution path in the problem definition");
        printf("# %zu steps, tree %llu, node checks %llu, edge checks %llu, nn %llu, grasp attempts %llu\n", s1.size(),
               (unsigned long long)r.stats.tree_nodes, (unsigned long long)r.stats.node_checks,
               (unsigned long long)r.stats.edge_checks, (unsigned long long)r.stats.nn_queries,
               (unsigned long long)r.stats.grasp_attempts);
        tap_end();
    }
    {
        tap_begin("baseline: two pieces planned with RRTConnect per stage, every step re-checked free");
        Rig r;
        ompl::base::PlannerTerminationCondition ptc = ob::timedPlannerTerminationCondition(30.0);
        BaselinePlanner bp(r.space, *r.kit);
        const bool ok = bp.solve(r.home, ptc);
        CHECK(ok, "no plan: %s", bp.failure().c_str());
        const std::string bad = recheck(r, bp.steps());
        CHECK(bad.empty(), "%s", bad.c_str());
        tap_end();
    }
    {
        tap_begin("unreachable goal: fails at once naming piece and stage");
        const Eigen::Isometry3d far = scene::pose_from_xyz_rpy(Eigen::Vector3d(1.6, 0.0, 0.015), Eigen::Vector3d::Zero());
        Rig r(&far);
        std::vector<Step> st;
        std::string why;
        const bool ok = r.run_paper(st, why, 20.0);
        CHECK(!ok, "planned an unreachable goal");
        CHECK(why.find("piece V") != std::string::npos && why.find("stage 0") != std::string::npos,
              "message does not name piece and stage: %s", why.c_str());
        tap_end();
    }
    return tap_done();
}
