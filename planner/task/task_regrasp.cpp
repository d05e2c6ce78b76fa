// build_task: re-grasping through the orientation graph (paper 3.2): the
// search graph of a piece, its shortest paths and the intermediate poses
// on the table that realise one.
#include "task_builder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace plan {
namespace task_detail {

namespace {

// Intermediate-pose search: grid step [m], keep-out from the table edge [m],
// radial band around the robot base [m], cost jitter from the seed [m].
constexpr double kGridStep_m = 0.025;
constexpr double kTableEdge_m = 0.05;
constexpr double kReachMin_m = 0.30;
constexpr double kReachMax_m = 0.70;
constexpr double kJitter_m = 0.05;
// Re-searches of the orientation graph after a path could not be realised.
constexpr int kMaxPathRetries = 24;
// Free places evaluated (all yaws) for one intermediate pose before that leg
// of the path is given up (bounds build_task's time when no place works).
constexpr int kMaxPlacesTried = 80;

// splitmix64: a tiny, fully specified RNG so that choices do not depend on
// the standard library's distributions.
struct Rng {
    uint64_t s;
    explicit Rng(uint64_t seed) : s(seed) {}
    uint64_t next()
    {
        uint64_t z = (s += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return (next() >> 11) * (1.0 / 9007199254740992.0); }
};

std::string fmt_stage(char piece, int k) { return std::string("piece ") + piece + ", stage " + std::to_string(k); }

}  // namespace

// Node 0 = start, 1..F = families, F+1 = goal. Edge kind -1 none, 0 plain, 1 pad rotation.
std::vector<std::vector<int>> Builder::search_graph(int i, const ShapeSet &env)
{
    const scene::PieceSpec &ps = sc_.pieces[i];
    const char c = ps.piece;
    const OrientationGraph &og = graph(c);
    PieceData &d = data(c);
    PoseCheck pc = check(c);
    const int F = (int)og.families.size();
    std::vector<std::vector<int>> E(F + 2, std::vector<int>(F + 2, -1));
    for (int a = 0; a < F; a++)
        for (int b = 0; b < F; b++) E[1 + a][1 + b] = og.edge[a][b];
    // start -> family
    std::vector<char> pick_start(d.G.size());
    for (size_t k = 0; k < d.G.size(); k++) pick_start[k] = pick_ok(pc, d.G[k], ps.start, env);
    for (int f = 0; f < F; f++)
        for (size_t k = 0; k < d.G.size(); k++) {
            if (!pick_start[k]) continue;
            if (og.place_ok[f][k][0]) { E[0][1 + f] = 0; break; }
            if (og.place_ok[f][k][1] || og.place_ok[f][k][2]) E[0][1 + f] = 1;
        }
    // family -> goal
    const std::vector<Eigen::Vector3d> dirs =
        free_place_directions(sc_.part(c), ps.goal, sc_.cube, env, opt_.preasm_distance_m, opt_.place_lift_m);
    if (!dirs.empty())
        for (int f = 0; f < F; f++)
            for (size_t k = 0; k < d.G.size() && E[1 + f][F + 1] != 0; k++) {
                if (!og.pick_ok[f][k]) continue;
                if (place_mask(pc, d.G[k], 0.0, ps.goal, env, dirs, opt_.place_lift_m)) { E[1 + f][F + 1] = 0; break; }
                for (int ri = 1; ri < 3; ri++)
                    if (rot_ok(c, (int)k, ri) && place_mask(pc, d.G[k], kPadRot[ri], ps.goal, env, dirs, opt_.place_lift_m))
                        E[1 + f][F + 1] = 1;
            }
    return E;
}

// Fewest stages, then fewest pad rotations (Dijkstra on a tiny graph).
std::vector<int> Builder::shortest_path(const std::vector<std::vector<int>> &E)
{
    const int N = (int)E.size();
    const long INF = std::numeric_limits<long>::max();
    std::vector<long> dist(N, INF);
    std::vector<int> prev(N, -1);
    std::vector<char> done(N, 0);
    dist[0] = 0;
    for (;;) {
        int u = -1;
        for (int v = 0; v < N; v++)
            if (!done[v] && dist[v] != INF && (u < 0 || dist[v] < dist[u])) u = v;
        if (u < 0) break;
        done[u] = 1;
        if (u == N - 1) break;
        for (int v = 1; v < N; v++) {
            if (E[u][v] < 0 || (u == 0 && v == N - 1)) continue;  // the direct edge is known unusable
            const long w = 1000 + E[u][v];
            if (dist[u] + w < dist[v]) {
                dist[v] = dist[u] + w;
                prev[v] = u;
            }
        }
    }
    if (dist[N - 1] == INF) return {};
    std::vector<int> path;
    for (int v = N - 1; v >= 0; v = prev[v]) {
        path.push_back(v);
        if (v == 0) break;
    }
    std::reverse(path.begin(), path.end());
    return path;
}

std::vector<Builder::Candidate> Builder::candidates(int i, int j) const
{
    const scene::PieceSpec &ps = sc_.pieces[i];
    Rng rng(opt_.seed * 0x100000001B3ull + (uint64_t)ps.piece * 131 + (uint64_t)j * 7919 + 1);
    const Eigen::Isometry3d &Tt = sc_.table.pose;
    const Eigen::Vector2d base = sc_.robot_base.translation().head<2>();
    const Eigen::Vector2d a = ps.start.translation().head<2>(), b = ps.goal.translation().head<2>();
    std::vector<Candidate> out;
    const double hx = 0.5 * sc_.table.size.x() - kTableEdge_m, hy = 0.5 * sc_.table.size.y() - kTableEdge_m;
    for (double x = -hx; x <= hx + 1e-9; x += kGridStep_m)
        for (double y = -hy; y <= hy + 1e-9; y += kGridStep_m) {
            const Eigen::Vector3d w = Tt * Eigen::Vector3d(x, y, 0.5 * sc_.table.size.z());
            const Eigen::Vector2d p = w.head<2>();
            const double r = (p - base).norm();
            if (r < kReachMin_m || r > kReachMax_m) continue;
            out.push_back({p, (p - a).norm() + (p - b).norm() + kJitter_m * rng.uniform()});
        }
    std::stable_sort(out.begin(), out.end(), [](const Candidate &u, const Candidate &v) { return u.cost < v.cost; });
    return out;
}

bool Builder::on_table(const std::vector<Shape> &cells) const
{
    const Eigen::Isometry3d Tinv = sc_.table.pose.inverse();
    for (const Shape &s : cells)
        for (int k = 0; k < 8; k++) {
            const Eigen::Vector3d corner = s.T * Eigen::Vector3d((k & 1 ? 1 : -1) * s.half.x(),
                                                                 (k & 2 ? 1 : -1) * s.half.y(),
                                                                 (k & 4 ? 1 : -1) * s.half.z());
            const Eigen::Vector3d l = Tinv * corner;
            if (std::fabs(l.x()) > 0.5 * sc_.table.size.x() - 0.01 || std::fabs(l.y()) > 0.5 * sc_.table.size.y() - 0.01)
                return false;
        }
    return true;
}

// Grasp k turned by kPadRot[ri] can end the walk: the hand fits at the
// goal, and with the motion layer's predicate installed the arm can place
// it there too (else an intermediate pose is chosen for a last leg that no
// grasp can finish: cs_111_1).
bool Builder::goal_leg_ok(int i, uint32_t placed, int k, int ri, const ShapeSet &env,
                          const std::vector<Eigen::Vector3d> &goal_dirs)
{
    const scene::PieceSpec &ps = sc_.pieces[i];
    if (goal_dirs.empty()) return false;
    const Grasp &g = data(ps.piece).G[k];
    const uint32_t m = place_mask(check(ps.piece), g, kPadRot[ri], ps.goal, env, goal_dirs, opt_.place_lift_m);
    if (!m) return false;
    if (!opt_.arm || !opt_.check_reachability) return true;
    return opt_.arm->can_place(i, placed, g, stage_grasp(g, kPadRot[ri], ps.goal, ps.goal, m), ps.goal, goal_dirs,
                               opt_.place_lift_m);
}

void Builder::regrasp(int i, uint32_t placed, const ShapeSet &env, PieceTask &pt)
{
    const scene::PieceSpec &ps = sc_.pieces[i];
    const char c = ps.piece;
    std::vector<std::vector<int>> E = search_graph(i, env);
    const OrientationGraph &og = graph(c);
    const int F = (int)og.families.size();
    PieceData &d = data(c);
    PoseCheck pc = check(c);
    const double top = sc_.table_top_z();
    // Occupied places for intermediate poses: every piece's start and
    // goal (this one's too) and the obstacles.
    ShapeSet occupied;
    for (const auto &o : sc_.obstacles) occupied.add(o.name, {make_box(o.pose, o.size)});
    for (const auto &p : sc_.pieces) {
        occupied.add(std::string("start of ") + p.piece, piece_shapes(sc_.part(p.piece), p.start, sc_.cube), p.piece);
        occupied.add(std::string("goal of ") + p.piece, piece_shapes(sc_.part(p.piece), p.goal, sc_.cube), p.piece);
    }
    const std::vector<Eigen::Vector3d> goal_dirs =
        free_place_directions(sc_.part(c), ps.goal, sc_.cube, env, opt_.preasm_distance_m, opt_.place_lift_m);
    std::string last_why = "the orientation graph has no path from the start to the goal";
    for (int attempt = 0; attempt < kMaxPathRetries; attempt++) {
        const std::vector<int> path = shortest_path(E);
        if (path.empty()) break;
        std::vector<Eigen::Isometry3d> poses = {ps.start};
        std::vector<Stage> stages;
        ShapeSet occ = occupied;
        bool ok = true;
        for (size_t j = 1; j + 1 < path.size(); j++) {
            const int f = path[j] - 1;
            const int next = path[j + 1];
            const int dd = og.families[f];
            bool found = false;
            const std::vector<Candidate> cand = candidates(i, (int)j);
            static const double kYaws[8] = {0.0, M_PI / 2, M_PI, -M_PI / 2, M_PI / 4, 3 * M_PI / 4, -3 * M_PI / 4, -M_PI / 4};
            int tried = 0;  // places that passed the free test
            for (const Candidate &cd : cand) {
                if (tried >= kMaxPlacesTried) break;
                bool counted = false;
                // Every yaw at this place; keep the one whose grasps are
                // easiest for the arm (tcp_score of the place here and of
                // the next pick here).
                double best = -1.0;
                Eigen::Isometry3d bestP = Eigen::Isometry3d::Identity();
                Stage best_in;
                for (double yaw : kYaws) {
                    const Eigen::Isometry3d P = family_pose(sc_.part(c), dd, yaw, cd.xy, top, sc_.cube);
                    const std::vector<Shape> cells = piece_shapes(sc_.part(c), P, sc_.cube);
                    if (!on_table(cells)) continue;
                    if (occ.intersects_any(cells, -opt_.intermediate_clearance_m)) continue;
                    if (!counted) {
                        counted = true;
                        tried++;
                    }
                    double s_in;
                    Stage in = arm_stage(i, poses.back(), P, true, env, (int)j - 1, placed, s_in);
                    if (s_in < 0.0) continue;
                    // Something must be able to pick it up here for the next leg.
                    const ShapeSet atP = pieces_without(i, placed, &P);
                    std::vector<std::pair<double, int>> outs;
                    for (size_t k = 0; k < d.G.size(); k++) {
                        if (!pick_ok(pc, d.G[k], P, env)) continue;
                        bool placeable = false;
                        for (int ri = 0; ri < 3 && !placeable; ri++) {
                            if (!rot_ok(c, (int)k, ri)) continue;
                            if (next == F + 1)
                                placeable = goal_leg_ok(i, placed, (int)k, ri, env, goal_dirs);
                            else
                                placeable = og.place_ok[next - 1][k][ri];
                        }
                        if (placeable) outs.emplace_back(-tcp_score(P * d.G[k].T_piece_tcp), (int)k);
                    }
                    std::stable_sort(outs.begin(), outs.end());
                    double s_out = -1.0;
                    for (const auto &o : outs)
                        if (arm_pick(i, placed, d.G[o.second], stage_grasp(d.G[o.second], 0.0, P, P, 0), P, atP)) {
                            s_out = -o.first;
                            break;
                        }
                    if (s_out < 0.0) continue;
                    if (s_in + s_out > best + 1e-9) {
                        best = s_in + s_out;
                        bestP = P;
                        best_in = in;
                    }
                    if (best >= 4.0 - 1e-9) break;
                }
                if (best < 0.0) continue;
                poses.push_back(bestP);
                stages.push_back(best_in);
                occ.add(std::string("intermediate of ") + c, piece_shapes(sc_.part(c), bestP, sc_.cube), c);
                found = true;
                break;
            }
            if (!found) {
                last_why = "no free, reachable place on the table for the intermediate pose (down direction " +
                           std::to_string(dd) + ")";
                E[path[j - 1]][path[j]] = -1;  // drop this leg and search again
                ok = false;
                break;
            }
        }
        if (!ok) continue;
        double s_fin;
        Stage fin = arm_stage(i, poses.back(), ps.goal, false, env, (int)poses.size() - 1, placed, s_fin);
        if (s_fin < 0.0) {
            last_why = "the last leg to the goal has no usable grasp";
            E[path[path.size() - 2]][path.back()] = -1;
            continue;
        }
        poses.push_back(ps.goal);
        stages.push_back(fin);
        pt.poses = poses;
        pt.stages = stages;
        return;
    }
    throw TaskError(fmt_stage(c, 0) + ": no direct grasp from start to goal and no re-grasp: " + last_why);
}

}  // namespace task_detail
}  // namespace plan
