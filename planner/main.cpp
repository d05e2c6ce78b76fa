// planner: scene file in, plan file out.
//   build/bin/planner SCENE -o PLAN [--seed N] [--time-limit S]
//                     [--algorithm paper|baseline] [--verbose] [--stats-json FILE]
//                     [--dump-task FILE]
// Exit 0 planned, 2 bad input (the reason on stderr), 3 no plan within the
// limit (the piece and stage that failed on stderr). Progress on stderr: one
// line per stage and a summary. --stats-json FILE: the summary's counters and
// the wall time per category (profile.hpp) as JSON, written when planning ran
// (exit 0 or 3), via a temporary file and rename. --dump-task FILE: the task
// layer's result as JSON (task/task_json.hpp) once the task is built, the
// same way; without -o the planner stops there.
#include "motion/arm_check.hpp"
#include "motion/assembly_planner.hpp"
#include "motion/baseline.hpp"
#include "motion/plan_output.hpp"
#include "motion/profile.hpp"
#include "motion/stage_world.hpp"
#include "task/task.hpp"
#include "task/task_detail.hpp"
#include "task/task_json.hpp"

#include "io/atomic_file.h"
extern "C" {
#include "wpf/wpf.h"
}

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/goals/GoalState.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <memory>
#include <string>

#include <unistd.h>

namespace ob = ompl::base;

namespace {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 2;
constexpr int kExitNoPlan = 3;
constexpr int kExitImpossible = 4;  // the task layer proved that no plan exists

void usage(FILE *f) {
    std::fprintf(f,
                 "usage: planner SCENE -o PLAN [--seed N] [--time-limit S] [--algorithm paper|baseline] "
                 "[--pose-tolerance MM DEG] [--release-height-mm MM] [--verbose] [--stats-json FILE] [--dump-task FILE]\n"
                 "       planner SCENE --dump-task FILE [--seed N]\n");
}

bool parse_u64(const char *s, uint64_t &out) {
    if (!s || !*s) return false;
    char *end = nullptr;
    errno = 0;
    const unsigned long long v = std::strtoull(s, &end, 10);
    if (errno || *end || s[0] == '-') return false;
    out = v;
    return true;
}

bool parse_double_min(const char *s, double &out, bool strictly_positive) {
    if (!s || !*s) return false;
    char *end = nullptr;
    errno = 0;
    const double v = std::strtod(s, &end);
    if (errno || *end || !std::isfinite(v) || !(strictly_positive ? v > 0.0 : v >= 0.0)) return false;
    out = v;
    return true;
}
bool parse_pos_double(const char *s, double &out) { return parse_double_min(s, out, true); }
bool parse_nonneg_double(const char *s, double &out) { return parse_double_min(s, out, false); }

// The si's own validity checker: self-collision and the static environment
// (what the paper planner asks of a new node).
class StaticChecker : public ob::StateValidityChecker {
public:
    StaticChecker(const ob::SpaceInformationPtr &si, plan::MotionKit &kit, plan::Moment m)
        : ob::StateValidityChecker(si), kit_(kit), m_(m) {}
    bool isValid(const ob::State *s) const override {
        plan::Q q;
        for (int j = 0; j < UR5E_DOF; ++j) q[j] = s->as<ob::RealVectorStateSpace::StateType>()->values[j];
        return kit_.node_static(q, m_);
    }

private:
    plan::MotionKit &kit_;
    plan::Moment m_;
};

// Everything the summary line says, the stage count and the time per
// category, as one JSON object (bench/bench.py reads it).
struct RunFacts {
    std::string scene, algorithm, status, failure;
    uint64_t seed = 0;
    double time_s = 0.0, task_s = 0.0;
    int stages = 0, stages_done = 0, regrasps = 0;
    size_t segments = 0, tree_main = 0, roots_left = 0;
};

bool write_stats_json(const std::string &path, const RunFacts &f, const plan::MotionStats &st) {
    namespace pf = plan::prof;
    pf::flush();
    const pf::Profile &p = pf::profile();
    const auto &cs = plan::collision_stats();
    double total = 0.0;
    for (int c = 0; c < pf::kCats; ++c) total += p.s[c];
    std::string j = "{\n";
    char b[512];
    auto kv = [&](const char *k, const std::string &v, bool quote) {
        j += std::string("  \"") + k + "\": " + (quote ? plan::json_string(v) : v) + ",\n";
    };
    auto u = [&](const char *k, uint64_t v) { kv(k, std::to_string(v), false); };
    auto d = [&](const char *k, double v) {
        std::snprintf(b, sizeof b, "%.6g", v);
        kv(k, b, false);
    };
    kv("scene", f.scene, true);
    kv("algorithm", f.algorithm, true);
    u("seed", f.seed);
    kv("status", f.status, true);
    kv("failure", f.failure, true);
    d("time_s", f.time_s);
    d("task_s", f.task_s);
    u("stages", (uint64_t)f.stages);
    u("stages_done", (uint64_t)f.stages_done);
    u("regrasps", (uint64_t)f.regrasps);
    u("segments", f.segments);
    u("tree_created", st.tree_nodes);
    u("tree_main", f.tree_main);
    u("roots_created", st.forest_roots_created);
    u("roots_reconnected", st.forest_roots_reconnected);
    u("roots_left", f.roots_left);
    u("dropped", st.nodes_killed);
    u("node_checks", st.node_checks);
    u("edge_checks", st.edge_checks);
    u("edges", st.edges_checked);
    u("shortcut_edge_checks", st.shortcut_checks);
    u("shortcut_removed", st.shortcut_removed);
    u("blend_stops", st.blend_stops);
    u("pregrasp_lines_as_joint", st.pregrasp_lines_as_joint);
    u("openings_waited", st.openings_waited);
    u("prefilter_checks", st.prefilter_checks);
    u("broad", cs.broad_tests);
    u("narrow", cs.narrow_tests);
    u("nn", st.nn_queries);
    u("grasp_attempts", st.grasp_attempts);
    u("place_attempts", st.place_attempts);
    d("len_before", st.path_length_before);
    d("len_after", st.path_length_after);
    // Wall time per category [s]; they partition the accounted time (from
    // the start of main's work to this write).
    j += "  \"time_by_category_s\": {";
    for (int c = 0; c < pf::kCats; ++c) {
        std::snprintf(b, sizeof b, "%s\"%s\": %.6g", c ? ", " : "", pf::name((pf::Cat)c), p.s[c]);
        j += b;
    }
    j += "},\n  \"time_share\": {";
    for (int c = 0; c < pf::kCats; ++c) {
        std::snprintf(b, sizeof b, "%s\"%s\": %.4f", c ? ", " : "", pf::name((pf::Cat)c),
                      total > 0.0 ? p.s[c] / total : 0.0);
        j += b;
    }
    j += "},\n  \"scopes_by_category\": {";
    for (int c = 0; c < pf::kCats; ++c) {
        std::snprintf(b, sizeof b, "%s\"%s\": %llu", c ? ", " : "", pf::name((pf::Cat)c),
                      (unsigned long long)p.scopes[c]);
        j += b;
    }
    j += "},\n";
    d("accounted_s", total);
    // Collision checks inside shortcutting (part of the shortcut figure): with
    // time_by_category_s.collision the whole collision-checking time.
    std::snprintf(b, sizeof b, "%.6g", p.collision_in_shortcut_s);
    j += std::string("  \"collision_in_shortcut_s\": ") + b + "\n}\n";
    char msg[ATOMIC_FILE_MSG_LEN];
    if (atomic_file_write_all(path.c_str(), j.data(), j.size(), 0, msg, sizeof msg) != 0) {
        std::fprintf(stderr, "planner: --stats-json: %s\n", msg);
        return false;
    }
    return true;
}

}  // namespace

// A start or goal that no grasp of its piece can reach with the arm (an IK
// solution within the joint limits, collisions ignored) is bad input, not an
// infeasible task: name the key. Returns "" when every pose has one.
static std::string reach_error(const scene::Scene &sc, const plan::TaskOptions &topt, const plan::Arm &arm,
                               const plan::Q &home)
{
    std::vector<plan::Q> sols;
    for (const scene::PieceSpec &p : sc.pieces) {
        const std::vector<plan::Grasp> G = plan::task_detail::piece_grasps(sc.part(p.piece), sc.cube, sc.gripper, topt);
        for (int which = 0; which < 2; ++which) {
            const Eigen::Isometry3d &P = which == 0 ? p.start : p.goal;
            bool reached = false;
            double nearest_m = 1e9;
            for (const plan::Grasp &g : G) {
                const Eigen::Isometry3d T = P * g.T_piece_tcp;
                nearest_m = std::min(nearest_m, arm.to_base(T).translation().norm());
                sols.clear();
                arm.ik_all(T, home, sols);
                if (!sols.empty()) { reached = true; break; }
            }
            if (!reached) {
                char why[200];
                std::snprintf(why, sizeof why,
                              ": out of reach: none of the %zu grasps of piece %c has an inverse-kinematics solution "
                              "within the joint limits (nearest grasp centre %.3f m from the robot base)",
                              G.size(), p.piece, nearest_m);
                return (which == 0 ? p.start_where : p.goal_where) + why;
            }
        }
    }
    return "";
}

namespace {

struct Options {
    std::string scene_path, out_path, algorithm = "paper", stats_path, dump_path;
    uint64_t seed = 1;
    double time_limit_s = 60.0;
    double pose_tol_m = plan::kPoseToleranceDefault_m, pose_tol_rad = plan::kPoseToleranceDefault_rad;
    double release_height_m = plan::kReleaseHeightDefault_m;
    bool verbose = false;
};

// -1: go on; else the exit code.
int parse_args(int argc, char **argv, Options &o) {
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&](const char *what) -> const char * {
            if (i + 1 >= argc) {
                std::fprintf(stderr, "planner: %s needs a value\n", what);
                usage(stderr);
                std::exit(kExitBadInput);
            }
            return argv[++i];
        };
        if (a == "-o") {
            o.out_path = value("-o");
        } else if (a == "--seed") {
            const char *v = value("--seed");
            if (!parse_u64(v, o.seed) || o.seed > 0xffffffffULL) {
                std::fprintf(stderr, "planner: --seed: '%s' is not an integer 0..4294967295\n", v);
                return kExitBadInput;
            }
        } else if (a == "--time-limit") {
            const char *v = value("--time-limit");
            if (!parse_pos_double(v, o.time_limit_s)) {
                std::fprintf(stderr, "planner: --time-limit: '%s' is not a positive number of seconds\n", v);
                return kExitBadInput;
            }
        } else if (a == "--pose-tolerance") {
            const char *mm = value("--pose-tolerance");
            const char *deg = value("--pose-tolerance");
            double m = 0, d = 0;
            if (!parse_nonneg_double(mm, m) || !parse_nonneg_double(deg, d)) {
                std::fprintf(stderr, "planner: --pose-tolerance: '%s %s' is not MM DEG (two numbers >= 0)\n", mm, deg);
                return kExitBadInput;
            }
            o.pose_tol_m = m * 1e-3;
            o.pose_tol_rad = d * M_PI / 180.0;
        } else if (a == "--release-height-mm") {
            const char *v = value("--release-height-mm");
            double mm = 0;
            if (!parse_nonneg_double(v, mm) || mm * 1e-3 > WPF_RELEASE_MAX_M) {
                std::fprintf(stderr, "planner: --release-height-mm: '%s' is not a height 0..%g mm\n", v,
                             WPF_RELEASE_MAX_M * 1e3);
                return kExitBadInput;
            }
            o.release_height_m = mm * 1e-3;
        } else if (a == "--algorithm") {
            o.algorithm = value("--algorithm");
            if (o.algorithm != "paper" && o.algorithm != "baseline") {
                std::fprintf(stderr, "planner: --algorithm: '%s' is neither 'paper' nor 'baseline'\n",
                             o.algorithm.c_str());
                return kExitBadInput;
            }
        } else if (a == "--stats-json" || a == "--dump-task") {
            std::string &path = a == "--stats-json" ? o.stats_path : o.dump_path;
            path = value(a.c_str());
            if (path.empty()) {
                std::fprintf(stderr, "planner: %s: empty file name\n", a.c_str());
                return kExitBadInput;
            }
        } else if (a == "--verbose") {
            o.verbose = true;
        } else if (a == "-h" || a == "--help") {
            usage(stdout);
            return kExitOk;
        } else if (!a.empty() && a[0] == '-') {
            std::fprintf(stderr, "planner: unknown option '%s'\n", a.c_str());
            usage(stderr);
            return kExitBadInput;
        } else if (o.scene_path.empty()) {
            o.scene_path = a;
        } else {
            std::fprintf(stderr, "planner: unexpected argument '%s'\n", a.c_str());
            usage(stderr);
            return kExitBadInput;
        }
    }
    if (o.scene_path.empty() || (o.out_path.empty() && o.dump_path.empty())) {
        std::fprintf(stderr, "planner: %s\n", o.scene_path.empty() ? "no SCENE given" : "no -o PLAN given");
        usage(stderr);
        return kExitBadInput;
    }
    return -1;
}

// text to path atomically (common/io/atomic_file.h); what names the option in the message.
bool write_text_atomic(const std::string &path, const std::string &text, const char *what) {
    char msg[ATOMIC_FILE_MSG_LEN];
    if (atomic_file_write_all(path.c_str(), text.data(), text.size(), 0, msg, sizeof msg) != 0) {
        std::fprintf(stderr, "planner: %s: %s\n", what, msg);
        return false;
    }
    return true;
}

// The task graph for tools (--dump-task). Its collision checks are not the
// run's: the counters are put back, so the summary and --stats-json say the
// same with and without it.
bool dump_task(const std::string &path, const scene::Scene &sc, const plan::TaskOptions &topt,
               const plan::AssemblyTask &task) {
    const plan::CollisionStats saved = plan::collision_stats();
    const std::string js = plan::task_json(sc, topt, task);
    plan::collision_stats() = saved;
    return write_text_atomic(path, js, "--dump-task");
}

// Joint space with the joint limits. Sampling uses a narrower box (see
// JointBoxSampler): +-pi for the +-2 pi joints (every orientation once;
// IK may still return the 2 pi equivalents, which the space accepts), the
// shoulder in [-pi, 0] so that the upper arm points up from the table.
std::shared_ptr<ob::RealVectorStateSpace> joint_space(const ur_model_t *m) {
    auto space = std::make_shared<ob::RealVectorStateSpace>(UR5E_DOF);
    ob::RealVectorBounds bounds(UR5E_DOF);
    plan::Q lo, hi;
    for (int j = 0; j < UR5E_DOF; ++j) {
        bounds.setLow(j, m->q_min_rad[j]);
        bounds.setHigh(j, m->q_max_rad[j]);
        lo[j] = std::max(m->q_min_rad[j], -M_PI);
        hi[j] = std::min(m->q_max_rad[j], M_PI);
    }
    lo[1] = -M_PI;
    hi[1] = 0.0;
    space->setBounds(bounds);
    space->setStateSamplerAllocator(
        [lo, hi](const ob::StateSpace *s) { return std::make_shared<plan::JointBoxSampler>(s, lo, hi); });
    return space;
}

struct Outcome {
    std::vector<plan::Step> steps;
    std::string failure;
    bool ok = false;
    size_t tree_size = 0, forest = 0;
};

Outcome run_motion(const std::string &algorithm, const std::shared_ptr<ob::RealVectorStateSpace> &space,
                   plan::MotionKit &kit, const plan::MotionStats &stats, const plan::Q &home,
                   const ob::PlannerTerminationCondition &ptc,
                   const std::function<void(const plan::StageReport &)> &progress) {
    Outcome r;
    if (algorithm == "paper") {
        auto si = std::make_shared<ob::SpaceInformation>(space);
        si->setStateValidityChecker(std::make_shared<StaticChecker>(si, kit, kit.reach(0, -1)));
        si->setup();
        auto pdef = std::make_shared<ob::ProblemDefinition>(si);
        ob::ScopedState<> start(space);
        for (int j = 0; j < UR5E_DOF; ++j) start[j] = home[j];
        pdef->addStartState(start);
        // The plan ends back at home.
        auto goal = std::make_shared<ob::GoalState>(si);
        goal->setState(start);
        pdef->setGoal(goal);
        auto planner = std::make_shared<plan::AssemblyPlanner>(si, kit);
        planner->setProblemDefinition(pdef);
        planner->setup();
        planner->on_stage = progress;
        const ob::PlannerStatus st = planner->solve(ptc);
        r.ok = st == ob::PlannerStatus::EXACT_SOLUTION;
        r.steps = planner->steps();
        r.failure = planner->failure();
        r.tree_size = planner->tree_size();
        r.forest = planner->forest_roots();
    } else {
        plan::BaselinePlanner bp(space, kit);
        bp.on_stage = progress;
        r.ok = bp.solve(home, ptc);
        r.steps = bp.steps();
        r.failure = bp.failure();
        r.tree_size = stats.tree_nodes;
    }
    return r;
}

void print_summary(const RunFacts &f, const Outcome &r, const plan::MotionStats &stats) {
    const auto &cs = plan::collision_stats();
    std::fprintf(stderr,
                 "planner: planned %s with %s in %.3f s (task %.3f s): %d stages, %d re-grasps, %zu segments; "
                 "tree %llu nodes created (%zu in the main tree), forest roots %llu created / %llu reconnected "
                 "(%zu left), nodes dropped %llu; collision checks %llu node + %llu edge (%llu edges), "
                 "of which shortcutting %llu edge and prefilter %llu; narrow phase %llu, nn queries %llu; "
                 "grasp attempts %llu, place attempts %llu; "
                 "joint path %.2f -> %.2f rad after shortcutting\n",
                 f.scene.c_str(), f.algorithm.c_str(), f.time_s, f.task_s, f.stages, f.regrasps, r.steps.size(),
                 (unsigned long long)stats.tree_nodes, r.tree_size,
                 (unsigned long long)stats.forest_roots_created, (unsigned long long)stats.forest_roots_reconnected,
                 r.forest, (unsigned long long)stats.nodes_killed, (unsigned long long)stats.node_checks,
                 (unsigned long long)stats.edge_checks, (unsigned long long)stats.edges_checked,
                 (unsigned long long)stats.shortcut_checks, (unsigned long long)stats.prefilter_checks,
                 (unsigned long long)cs.narrow_tests, (unsigned long long)stats.nn_queries,
                 (unsigned long long)stats.grasp_attempts, (unsigned long long)stats.place_attempts,
                 stats.path_length_before, stats.path_length_after);
}

// The task layer (exit 2 for a pose out of reach, 3 when it finds no way);
// -1 when task is built.
int make_task(const scene::Scene &sc, const plan::TaskOptions &topt, plan::AssemblyTask &task) {
    plan::prof::Scope timed(plan::prof::Task);
    plan::Q home_q;
    for (int j = 0; j < UR5E_DOF; ++j) home_q[j] = sc.home[j];
    const std::string bad = reach_error(sc, topt, plan::Arm(sc.robot_base, sc.gripper, sc.arm), home_q);
    if (!bad.empty()) {
        std::fprintf(stderr, "planner: %s\n", bad.c_str());
        return kExitBadInput;
    }
    try {
        task = plan::build_task(sc, topt);
    } catch (const plan::TaskImpossible &e) {
        // One line starting "impossible:" (scripts grep it), then what the proof covers.
        std::fprintf(stderr, "impossible: %s\n", e.what());
        std::fprintf(stderr, "planner: the proof covers every assembly order that keeps each piece supported, every "
                             "grasp of the task layer's grasp set with pad rotations 0 and +-90 deg, and re-grasps "
                             "through any stable pose on a bare table; at the start and the goal, every grasp the arm "
                             "reaches by analytic IK (every branch) with the planner's fixed lines (pre-grasp, lift, "
                             "pre-target, insertion, retreat) (planner/README.md)\n");
        return kExitImpossible;
    } catch (const plan::TaskError &e) {
        std::fprintf(stderr, "planner: no plan: %s\n", e.what());
        return kExitNoPlan;
    }
    return -1;
}

}  // namespace

int main(int argc, char **argv) {
    Options o;
    if (const int rc = parse_args(argc, argv, o); rc >= 0) return rc;
    const std::string &algorithm = o.algorithm;
    const uint64_t seed = o.seed;

    // Every random choice goes through OMPL's RNG, seeded before any RNG
    // exists (OMPL rejects seed 0, so the seed is offset by one).
    ompl::RNG::setSeed((std::uint_fast32_t)(seed + 1));
    ompl::msg::setLogLevel(o.verbose ? ompl::msg::LOG_INFO : ompl::msg::LOG_WARN);
    // The time accounting runs only for --stats-json (a plain run pays one
    // branch per timed call); it never feeds back into a choice.
    if (!o.stats_path.empty()) plan::prof::start();
    const auto t_start = std::chrono::steady_clock::now();
    auto elapsed = [&]() { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count(); };

    scene::Scene sc;
    try {
        sc = scene::load(o.scene_path);
    } catch (const scene::SceneError &e) {
        std::fprintf(stderr, "planner: %s\n", e.what());
        return kExitBadInput;
    } catch (const std::exception &e) {
        std::fprintf(stderr, "planner: %s: %s\n", o.scene_path.c_str(), e.what());
        return kExitBadInput;
    }

    plan::TaskOptions topt;
    topt.seed = seed;
    // The hand keeps the pose tolerance's clearance on approach and release.
    const double tol_clear_m = plan::tolerance_clearance_m(sc, o.pose_tol_m, o.pose_tol_rad);
    topt.clearance_m = std::max(topt.clearance_m, tol_clear_m);
    // The open hand leaves each side that clearance and 2 mm more.
    topt.open_margin_m = std::max(topt.open_margin_m, 2.0 * (tol_clear_m + 0.002));
    plan::MotionParams mp;
    mp.d_safe = gripper_d_safe(&sc.gripper);
    mp.pregrasp_distance = topt.pregrasp_distance_m;
    mp.d_preasm = topt.preasm_distance_m;
    mp.verbose = o.verbose;
    mp.lift_m = topt.lift_m;
    mp.retreat_m = topt.retreat_m;
    mp.release_height_m = o.release_height_m;
    // The task layer's search asks the motion layer's own prefilter (one predicate).
    plan::MotionArmCheck arm_check(sc, mp, tol_clear_m);
    topt.arm = &arm_check;
    plan::AssemblyTask task;
    if (const int rc = make_task(sc, topt, task); rc >= 0) return rc;
    const double t_task = elapsed();
    if (!task.sequence_note.empty()) std::fprintf(stderr, "planner: sequence: %s\n", task.sequence_note.c_str());
    if (!o.dump_path.empty() && !dump_task(o.dump_path, sc, topt, task)) return kExitBadInput;
    if (o.out_path.empty()) return kExitOk;  // --dump-task alone

    auto space = joint_space(sc.arm);
    plan::Arm arm(sc.robot_base, sc.gripper, sc.arm);
    plan::StageWorld world(sc, task);
    world.set_open_hand_clearance(tol_clear_m);
    plan::MotionStats stats;
    plan::MotionKit kit(task, arm, world, sc.gripper, mp, stats);

    plan::Q home;
    for (int j = 0; j < UR5E_DOF; ++j) home[j] = sc.home[j];
    if (!arm.within_limits(home)) {
        std::fprintf(stderr, "planner: %s: robot.home: outside the joint limits\n", o.scene_path.c_str());
        return kExitBadInput;
    }

    int S = kit.num_stages(), regrasps = 0;
    for (const plan::PieceTask &pt : task.pieces) regrasps += pt.regrasps();
    std::fprintf(stderr, "planner: %s: %zu pieces, %d stages (%d re-grasps), sequence from %s, task %.3f s; "
                 "pose tolerance %g mm / %g deg: open hand clear by %.2f mm\n",
                 sc.name.c_str(), task.pieces.size(), S, regrasps, task.sequence_source.c_str(), t_task,
                 o.pose_tol_m * 1e3, o.pose_tol_rad * 180.0 / M_PI, tol_clear_m * 1e3);

    int stage_no = 0;
    auto progress = [&](const plan::StageReport &r) {
        ++stage_no;
        std::fprintf(stderr,
                     "planner: stage %d/%d piece %c pose %d->%d: tree %zu, forest roots %zu, checks %llu, %.3f s\n",
                     stage_no, S, r.piece, r.k_from, r.k_to, r.tree_size, r.forest_roots,
                     (unsigned long long)r.checks, r.elapsed_s + t_task);
    };

    const ob::PlannerTerminationCondition ptc = ob::timedPlannerTerminationCondition(std::max(0.0, o.time_limit_s - t_task));
    const Outcome r = run_motion(algorithm, space, kit, stats, home, ptc, progress);
    const double t_plan = elapsed();
    RunFacts facts;
    facts.scene = sc.name;
    facts.algorithm = algorithm;
    facts.seed = seed;
    facts.time_s = t_plan;
    facts.task_s = t_task;
    facts.stages = S;
    facts.stages_done = stage_no;
    facts.regrasps = regrasps;
    facts.tree_main = r.tree_size;
    facts.roots_left = r.forest;
    if (!r.ok) {
        std::fprintf(stderr, "planner: no plan within %.1f s: %s\n", o.time_limit_s, r.failure.c_str());
        facts.status = "no_plan";
        facts.failure = r.failure;
        if (!o.stats_path.empty()) write_stats_json(o.stats_path, facts, stats);
        return kExitNoPlan;
    }

    std::vector<std::string> header{"planner " + algorithm + ", seed " + std::to_string(seed),
                                    "scene " + sc.name + ": " + std::to_string(S) + " stages, " +
                                        std::to_string(regrasps) + " re-grasps"};
    try {
        wpf::Plan out_plan = plan::make_plan(sc, task, arm, r.steps, header);
        out_plan.tolerance_m = o.pose_tol_m;   // what the clearances above were kept for
        out_plan.tolerance_rad = o.pose_tol_rad;
        out_plan.release_m = o.release_height_m;   // the places end this far above their poses
        wpf::write_plan(o.out_path, out_plan);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "planner: %s\n", e.what());
        return kExitBadInput;
    }
    print_summary(facts, r, stats);
    if (!o.stats_path.empty()) {
        facts.status = "planned";
        facts.segments = r.steps.size();
        if (!write_stats_json(o.stats_path, facts, stats)) return kExitBadInput;
    }
    return kExitOk;
}
