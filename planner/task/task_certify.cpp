// build_task: the proof that a piece has no chain of stages from its start
// to its goal after a given set of placed pieces, and the memo of each
// piece's plan per placed set that the order search (task_sequence.cpp) uses.
//
// The proof is a relaxation of the stages build_task makes: at the start and
// at the goal the same tests against the same environment (pick_ok,
// place_mask over the free place directions, rot_ok, and the arm's
// ArmCheck: the motion layer's prefilter), at every intermediate pose only
// the bare table (any place on it, any yaw: the other pieces, the table's
// edges and the arm can only remove stages). A chain is then a walk
// start -> families -> goal in which each step uses one grasp of the
// piece's grasp set (piece_grasps) with pad rotation 0 or +-pi/2. No walk:
// no plan exists, whatever intermediate poses are chosen.
// Not covered: other grasps than piece_grasps', other pad angles, poses that
// are not resting on a stable face, the arm at intermediate poses, and the
// motion layer's searched joint paths (planner/README.md).
#include "task_builder.hpp"

#include <algorithm>
#include <functional>
#include <string>
#include <vector>

namespace plan {
namespace task_detail {

namespace {

const char *const kDownName[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};

std::string family_list(const OrientationGraph &og, const std::vector<char> &sel)
{
    std::string s;
    for (size_t f = 0; f < og.families.size(); f++)
        if (sel[f]) s += std::string(s.empty() ? "" : ", ") + kDownName[og.families[f]] + " down";
    return s.empty() ? "none" : s;
}

}  // namespace

// Per family, grasp and pad rotation: the hand places the piece on a bare
// table along some free direction (-z or a horizontal cell axis).
void Builder::relax(char c)
{
    PieceData &d = data(c);
    if (d.relaxed_done) return;
    const OrientationGraph &og = graph(c);
    const PoseCheck pc = check(c);
    ShapeSet table;  // as orientation_graph's: only the support plane matters
    Eigen::Isometry3d Tt = Eigen::Isometry3d::Identity();
    Tt.translation() = Eigen::Vector3d(0, 0, -0.5);
    table.add("table", {make_box(Tt, Eigen::Vector3d(20.0, 20.0, 1.0))});
    const int F = (int)og.families.size();
    d.place_any.assign(F, std::vector<std::array<char, 3>>(d.G.size(), {0, 0, 0}));
    for (int f = 0; f < F; f++) {
        const Eigen::Isometry3d P = family_pose(sc_.part(c), og.families[f], 0.0, Eigen::Vector2d::Zero(), 0.0, sc_.cube);
        const std::vector<Eigen::Vector3d> dirs =
            free_place_directions(sc_.part(c), P, sc_.cube, table, opt_.preasm_distance_m, opt_.place_lift_m);
        for (size_t k = 0; k < d.G.size(); k++)
            for (int ri = 0; ri < 3; ri++)
                d.place_any[f][k][ri] = rot_ok(c, (int)k, ri) &&
                                        place_mask(pc, d.G[k], kPadRot[ri], P, table, dirs, opt_.place_lift_m) != 0;
    }
    d.relaxed_done = true;
}

// "" when the relaxation has a chain for piece i after `placed`; else why
// not. Memoised per (piece, placed set).
std::string Builder::blocked(int i, uint32_t placed)
{
    const auto key = std::make_pair(i, placed);
    auto it = blocked_.find(key);
    if (it != blocked_.end()) return it->second;
    return blocked_.emplace(key, find_block(i, placed)).first->second;
}

// The walk start -> families -> goal over the grasps: held0 pick the piece
// at its start, at_goal place it at the goal. reached gets the families the
// walk reaches; true when some grasp held on the way places it at the goal.
// start_ok(k) is asked only of start grasps that would add to the walk.
// early: stop at a direct grasp (else held is the whole walk's).
bool Builder::chain(char c, const std::vector<char> &held0, const std::function<bool(int)> &start_ok,
                    const std::vector<char> &at_goal, std::vector<char> &reached, std::vector<char> &held, bool early)
{
    const OrientationGraph &og = graph(c);
    PieceData &d = data(c);
    const int F = (int)og.families.size(), N = (int)d.G.size();
    std::vector<signed char> s0(N, -1);  // start grasp k passes start_ok: -1 not asked yet
    auto start = [&](int k) {
        if (s0[k] < 0) s0[k] = start_ok(k) ? 1 : 0;
        return s0[k] == 1;
    };
    reached.assign(F, 0);
    held.assign(N, 0);
    for (int k = 0; k < N && early; k++)
        if (held0[k] && at_goal[k] && start(k)) return true;
    for (bool grew = true; grew;) {
        grew = false;
        for (int f = 0; f < F; f++) {
            if (reached[f]) continue;
            for (int k = 0; k < N && !reached[f]; k++) {
                if (!(d.place_any[f][k][0] || d.place_any[f][k][1] || d.place_any[f][k][2])) continue;
                if (held[k] || (held0[k] && start(k))) reached[f] = 1;
            }
            if (!reached[f]) continue;
            grew = true;
            for (int k = 0; k < N; k++)
                if (og.pick_ok[f][k]) held[k] = 1;
        }
    }
    for (int k = 0; k < N; k++) {
        if (held0[k] && s0[k] == 1) held[k] = 1;
        if (held[k] && at_goal[k]) return true;
    }
    return false;
}

std::string Builder::find_block(int i, uint32_t placed)
{
    const scene::PieceSpec &ps = sc_.pieces[i];
    const char c = ps.piece;
    relax(c);
    const OrientationGraph &og = graph(c);
    PieceData &d = data(c);
    const PoseCheck pc = check(c);
    const ShapeSet env = env_without(i, placed);
    const int F = (int)og.families.size(), N = (int)d.G.size();
    const std::vector<Eigen::Vector3d> dirs =
        free_place_directions(sc_.part(c), ps.goal, sc_.cube, env, opt_.preasm_distance_m, opt_.place_lift_m);
    if (dirs.empty())
        return "no straight way into the goal is free for the piece itself (from above, or along a horizontal cell axis, "
               "over " + std::to_string((int)(opt_.preasm_distance_m * 1000 + 0.5)) + " mm)";
    std::vector<char> at_goal(N, 0);
    std::vector<std::array<uint32_t, 3>> goal_mask(N, {0, 0, 0});
    int n_goal = 0;
    for (int k = 0; k < N; k++)
        for (int ri = 0; ri < 3; ri++)
            if (rot_ok(c, k, ri) &&
                (goal_mask[k][ri] = place_mask(pc, d.G[k], kPadRot[ri], ps.goal, env, dirs, opt_.place_lift_m))) {
                n_goal += !at_goal[k];
                at_goal[k] = 1;
            }
    if (n_goal == 0)
        return "none of its " + std::to_string(N) + " grasps (pad rotation 0 or +-90 deg) fits the hand at the goal"
               " among the pieces and obstacles around it";
    std::vector<char> held0(N, 0);  // grasps that pick the piece at its start
    int n_start = 0;
    for (int k = 0; k < N; k++)
        if (pick_ok(pc, d.G[k], ps.start, env)) {
            held0[k] = 1;
            n_start++;
        }
    if (n_start == 0) return "none of its " + std::to_string(N) + " grasps can pick it at its start";
    std::vector<char> reached, held;
    const auto any = [](int) { return true; };
    bool ok = chain(c, held0, any, at_goal, reached, held, false);
    const bool arm = ok && opt_.arm && opt_.check_reachability;
    if (arm) {
        // The arm at the two ends (the motion layer's prefilter, ArmCheck):
        // the goal's grasps it can place, the start's it can pick. Asked
        // lazily: only goal grasps the walk above holds can matter, and the
        // first chain found ends the search.
        const ShapeSet atA = pieces_without(i, placed, &ps.start);
        const auto start_ok = [&](int k) {
            return arm_pick(i, placed, d.G[k], stage_grasp(d.G[k], 0.0, ps.start, ps.start, 0), ps.start, atA);
        };
        const std::vector<char> held_hand = held;
        std::vector<char> goal_arm(N, 0);
        int n_cand = 0, n_goal_arm = 0;
        ok = false;
        for (int k = 0; k < N && !ok; k++) {
            if (!at_goal[k] || !(held_hand[k] || held0[k])) continue;
            n_cand++;
            for (int ri = 0; ri < 3 && !goal_arm[k]; ri++)
                if (goal_mask[k][ri])
                    goal_arm[k] = opt_.arm->can_place(
                        i, placed, d.G[k], stage_grasp(d.G[k], kPadRot[ri], ps.goal, ps.goal, goal_mask[k][ri]), ps.goal,
                        dirs, opt_.place_lift_m);
            if (!goal_arm[k]) continue;
            n_goal_arm++;
            ok = chain(c, held0, start_ok, goal_arm, reached, held, true);
        }
        if (n_goal_arm == 0)
            return "the arm places it at the goal with none of the " + std::to_string(n_cand) +
                   " grasps that fit the hand there and that re-grasps reach (no IK branch at a pre-target with a "
                   "free insertion and retreat)";
        at_goal = goal_arm;
        if (!ok && std::find(reached.begin(), reached.end(), 1) == reached.end()) {
            bool any_start = false;
            for (int k = 0; k < N && !any_start; k++) any_start = held0[k] && start_ok(k);
            if (!any_start)
                return "the arm picks it at its start with none of the " + std::to_string(n_start) +
                       " grasps that fit the hand there (no IK branch with a free line to the pre-grasp and a free lift)";
        }
    }
    if (ok) return "";
    std::vector<char> need(F, 0);
    for (int f = 0; f < F; f++)
        for (int k = 0; k < N; k++)
            if (at_goal[k] && og.pick_ok[f][k]) need[f] = 1;
    const std::string where = std::find(need.begin(), need.end(), 1) == need.end()
                                  ? "pick it neither at its start nor resting in any stable way on a bare table"
                                  : "pick it only resting " + family_list(og, need);
    int n_goal_now = 0;
    for (int k = 0; k < N; k++) n_goal_now += at_goal[k];
    return "no chain of re-grasps: the " + std::to_string(n_goal_now) + " grasps that " +
           (arm ? "the hand and the arm can use" : "fit") + " at the goal " + where +
           ", and from its start (" + std::to_string(n_start) + " grasps pick it there) re-grasps on the table "
           "reach " + family_list(og, reached);
}

// Memo: piece i's plan after `placed` (a certified block, a plan, or neither).
const PieceResult &Builder::piece_result(int i, uint32_t placed)
{
    auto key = std::make_pair(i, placed);
    auto it = results_.find(key);
    if (it != results_.end()) return it->second;
    PieceResult r;
    r.why = blocked(i, placed);
    if (!r.why.empty()) {
        r.status = PieceResult::Impossible;
    } else {
        try {
            r.pt = plan_piece(i, placed);
            r.status = PieceResult::Planned;
        } catch (const TaskError &e) {
            r.status = PieceResult::NotFound;
            r.why = e.what();
        }
    }
    return results_.emplace(key, std::move(r)).first->second;
}

}  // namespace task_detail
}  // namespace plan
