// build_task: assembly sequence (given or chosen by assembly-by-disassembly),
// per-stage feasible grasps, orientation-graph re-grasping with intermediate
// poses on the table (paper Algorithm 1 lines 1-4, 3.1, 3.2; issue 4 items
// 1, 2, 6, 10a, 10c).
#include "task_detail.hpp"

extern "C" {
#include "soma/soma.h"
}

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace plan {

using namespace task_detail;

namespace {

// Removal sweep length for assembly-by-disassembly [m]: far enough to leave
// any formation of seven pieces.
constexpr double kRemovalSweep_m = 0.3;
// Contact tolerance [m].
constexpr double kContact_m = 1e-6;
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
// Highest lift considered for turning a piece with the pads in the air [m].
constexpr double kMaxRotationLift_m = 0.25;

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

struct PieceData {
    std::vector<Grasp> G;
    std::vector<std::array<signed char, 3>> rot;  // [grasp][0: none, 1: +pi/2, 2: -pi/2]: -1 not yet known, 0/1
    bool og_done = false;
    OrientationGraph og;
};

std::string fmt_stage(char piece, int k) { return std::string("piece ") + piece + ", stage " + std::to_string(k); }

class Builder {
public:
    Builder(const scene::Scene &sc, const TaskOptions &opt)
        : sc_(sc), opt_(opt), rm_(sc), statics_(static_environment(sc)), n_((int)sc.pieces.size()),
          wrist_(rm_.tcp_rigid_arm_shapes())
    {
        for (const auto &p : sc.pieces)
            if (!soma_piece(p.piece)) throw TaskError(std::string("piece ") + p.piece + ": unknown piece");
    }

    AssemblyTask run()
    {
        AssemblyTask task;
        std::vector<int> order;
        if (!sc_.sequence.empty()) {
            for (char c : sc_.sequence)
                for (int i = 0; i < n_; i++)
                    if (sc_.pieces[i].piece == c) order.push_back(i);
            if ((int)order.size() != n_) throw TaskError("sequence does not name every piece exactly once");
            task.sequence_source = "scene";
        } else {
            order = choose_sequence();
            task.sequence_source = "chosen";
        }
        uint32_t placed = 0;
        for (int i : order) {
            task.pieces.push_back(plan_piece(i, placed));
            placed |= 1u << i;
        }
        return task;
    }

private:
    const scene::Scene &sc_;
    const TaskOptions &opt_;
    RobotModel rm_;
    ShapeSet statics_;
    int n_;
    std::vector<Shape> wrist_;   // arm shapes rigid with the TCP, TCP frame
    std::map<char, PieceData> data_;
    mutable RobotPose rp_;

    PieceData &data(char c)
    {
        auto it = data_.find(c);
        if (it != data_.end()) return it->second;
        PieceData &d = data_[c];
        d.G = piece_grasps(c, sc_.cube, sc_.gripper, opt_);
        d.rot.assign(d.G.size(), {1, -1, -1});
        if (!opt_.allow_pad_rotation)
            for (auto &r : d.rot) r[1] = r[2] = 0;
        return d;
    }

    // The pads can turn grasp k's piece by kPadRot[ri] in the air (computed on first use).
    bool rot_ok(char c, int k, int ri)
    {
        PieceData &d = data(c);
        signed char &v = d.rot[k][ri];
        if (v < 0) v = rotation_ok(check(c), d.G[k], kPadRot[ri]) ? 1 : 0;
        return v == 1;
    }

    const OrientationGraph &graph(char c)
    {
        PieceData &d = data(c);
        if (!d.og_done) {
            std::vector<std::array<char, 3>> ro(d.G.size());
            for (size_t k = 0; k < d.G.size(); k++)
                for (int ri = 0; ri < 3; ri++) ro[k][ri] = rot_ok(c, (int)k, ri);
            d.og = orientation_graph(check(c), d.G, ro);
            d.og_done = true;
        }
        return d.og;
    }

    PoseCheck check(char c) const
    {
        return PoseCheck{c, sc_.cube, &sc_.gripper, &opt_, opt_.wrist_in_hand_checks ? &wrist_ : nullptr};
    }

    // Everything but piece i: statics, pieces in `placed` at their goals,
    // the others at their starts.
    ShapeSet env_without(int i, uint32_t placed) const
    {
        ShapeSet e = statics_;
        for (int j = 0; j < n_; j++) {
            if (j == i) continue;
            const auto &p = sc_.pieces[j];
            e.add_piece(p.piece, (placed >> j & 1u) ? p.goal : p.start, sc_.cube);
        }
        return e;
    }

    ShapeSet pieces_without(int i, uint32_t placed, const Eigen::Isometry3d *own) const
    {
        ShapeSet e;
        for (int j = 0; j < n_; j++) {
            const auto &p = sc_.pieces[j];
            if (j == i) {
                if (own) e.add_piece(p.piece, *own, sc_.cube);
                continue;
            }
            e.add_piece(p.piece, (placed >> j & 1u) ? p.goal : p.start, sc_.cube);
        }
        return e;
    }

    // FG of one stage. first_only: stop at the first feasible grasp.
    Stage make_stage(int i, const Eigen::Isometry3d &A, const Eigen::Isometry3d &B, bool to_inter,
                     const ShapeSet &env, int k_from, bool first_only = false)
    {
        const char c = sc_.pieces[i].piece;
        PieceData &d = data(c);
        PoseCheck pc = check(c);
        Stage st;
        st.piece = c;
        st.k_from = k_from;
        st.k_to = k_from + 1;
        st.to_intermediate = to_inter;
        st.place_lift_m = opt_.place_lift_m;
        st.place_directions = free_place_directions(c, B, sc_.cube, env, opt_.preasm_distance_m, opt_.place_lift_m);
        if (st.place_directions.empty()) return st;
        std::vector<int> pickable;
        for (const Grasp &g : d.G) {
            if (!pick_ok(pc, g, A, env)) continue;
            pickable.push_back(g.id);
            uint32_t m = place_mask(pc, g, 0.0, B, env, st.place_directions, opt_.place_lift_m);
            if (m) {
                st.feasible.push_back(stage_grasp(g, 0.0, A, B, m));
                if (first_only) return st;
            }
        }
        if (!st.feasible.empty()) return st;
        // In-hand re-orientation by the pads (10c) only where a plain grasp
        // cannot do the stage: it saves a re-grasp through the table.
        for (int k : pickable)
            for (int ri = 1; ri < 3; ri++) {
                if (!rot_ok(c, k, ri)) continue;
                uint32_t m = place_mask(pc, d.G[k], kPadRot[ri], B, env, st.place_directions, opt_.place_lift_m);
                if (!m) continue;
                const double L = rotation_lift(pc, d.G[k], kPadRot[ri], A, env, kMaxRotationLift_m);
                if (L < 0.0) continue;
                st.feasible.push_back(stage_grasp(d.G[k], kPadRot[ri], A, B, m));
                st.feasible.back().rotation_lift_m = L;
                if (first_only) return st;
            }
        return st;
    }

    StageGrasp stage_grasp(const Grasp &g, double r, const Eigen::Isometry3d &A, const Eigen::Isometry3d &B, uint32_t m) const
    {
        StageGrasp sg;
        sg.grasp = g.id;
        sg.pad_rotation_rad = r;
        sg.T_world_tcp_pick = A * g.T_piece_tcp;
        sg.T_world_tcp_place = B * g.T_piece_tcp * rot_y(-r);
        sg.place_dir_mask = m;
        return sg;
    }

    // ---- reachability (the arm, not only the hand) ------------------------------

    bool config_free(const double q[UR5E_DOF], double width, const HeldPiece &held, const ShapeSet &pieces) const
    {
        if (!ur5e_within_limits(q)) return false;
        rm_.pose(q, width, held, rp_);
        RobotModel::Margins m;
        m.arm = opt_.reach_arm_margin_m;
        m.hand = opt_.reach_hand_margin_m;
        m.held = opt_.reach_held_margin_m;
        return !rm_.self_collides(rp_) && !rm_.env_collides(rp_, statics_, m) && !rm_.env_collides(rp_, pieces, m);
    }

    // A straight TCP line from q0 (at T0) to T1, followed with the nearest IK
    // solution at steps of at most kLineStep_m / kLineStepRot_rad, every step
    // collision-free and without a branch jump.
    bool line_free(const double q0[UR5E_DOF], const Eigen::Isometry3d &T0, const Eigen::Isometry3d &T1, double width,
                   const HeldPiece &held, const ShapeSet &pieces) const
    {
        constexpr double kLineStep_m = 0.01, kLineStepRot_rad = 0.05, kMaxJointStep_rad = 0.3;
        const Eigen::Quaterniond qa(T0.linear()), qb(T1.linear());
        const double dist = (T1.translation() - T0.translation()).norm();
        const double ang = qa.angularDistance(qb);
        const int n = std::max(1, (int)std::ceil(std::max(dist / kLineStep_m, ang / kLineStepRot_rad)));
        double q[UR5E_DOF], qn[UR5E_DOF], Tb[16];
        std::copy(q0, q0 + UR5E_DOF, q);
        for (int k = 1; k <= n; k++) {
            const double t = (double)k / n;
            Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
            T.linear() = qa.slerp(t, qb).toRotationMatrix();
            T.translation() = (1 - t) * T0.translation() + t * T1.translation();
            rm_.flange_in_base(T, Tb);
            if (ur5e_ik_nearest(Tb, q, qn) != 0) return false;
            for (int j = 0; j < UR5E_DOF; j++)
                if (std::fabs(qn[j] - q[j]) > kMaxJointStep_rad) return false;
            if (!config_free(qn, width, held, pieces)) return false;
            std::copy(qn, qn + UR5E_DOF, q);
        }
        return true;
    }

    // Some IK branch at T (free) from which the line to T_far is free.
    bool reach_with_line(const Eigen::Isometry3d &T, const Eigen::Isometry3d &T_far, double width, const HeldPiece &held,
                         const ShapeSet &pieces) const
    {
        double Tb[16], sols[UR5E_MAX_IK_SOLUTIONS][UR5E_DOF];
        rm_.flange_in_base(T, Tb);
        const int n = ur5e_ik(Tb, sc_.home[0], sc_.home[5], sols);
        for (int s = 0; s < n; s++) {
            double q[UR5E_DOF];
            // the 2 pi equivalent nearest to home within the limits
            if (ur5e_ik_nearest(Tb, sols[s], q) != 0) continue;
            if (!config_free(q, width, held, pieces)) continue;
            if (line_free(q, T, T_far, width, held, pieces)) return true;
        }
        return false;
    }

    // Pick side: open hand at the grasp with a free line back to the pre-grasp
    // (pieces_with_own has the piece at its pick pose).
    bool pick_reachable(const Grasp &g, const Eigen::Isometry3d &T_tcp, const ShapeSet &pieces_with_own) const
    {
        if (!opt_.check_reachability) return true;
        Eigen::Isometry3d pre = T_tcp;
        pre.translation() -= opt_.pregrasp_distance_m * T_tcp.linear().col(2);
        return reach_with_line(T_tcp, pre, g.open_width_m, HeldPiece{}, pieces_with_own);
    }

    // Place side: holding the piece (closed hand) at the place, with a free
    // line back to the pre-target of some usable place direction (pieces
    // without the piece itself).
    bool place_reachable(char c, const Grasp &g, const StageGrasp &sg, const Stage &st, const ShapeSet &pieces) const
    {
        if (!opt_.check_reachability) return true;
        HeldPiece h;
        h.piece = c;
        h.T_tcp_piece = rot_y(sg.pad_rotation_rad) * g.T_piece_tcp.inverse();
        for (size_t k = 0; k < st.place_directions.size() && k < 32; k++) {
            if (!(sg.place_dir_mask >> k & 1u)) continue;
            const Eigen::Vector3d &a = st.place_directions[k];
            Eigen::Isometry3d T_ins = sg.T_world_tcp_place;
            if (std::fabs(a.z()) < 0.5) T_ins.translation().z() += st.place_lift_m;
            Eigen::Isometry3d T_pre = T_ins;
            T_pre.translation() -= opt_.preasm_distance_m * a;
            if (reach_with_line(T_ins, T_pre, g.width_m, h, pieces)) return true;
        }
        return false;
    }

    // How easy a TCP pose is for the arm: straight down best (2), a side
    // approach by how well it points away from the robot base (0..1).
    double tcp_score(const Eigen::Isometry3d &T) const
    {
        const Eigen::Vector3d z = T.linear().col(2);
        if (z.z() < -0.99) return 2.0;
        Eigen::Vector2d r = T.translation().head<2>() - sc_.robot_base.translation().head<2>();
        Eigen::Vector2d zh = z.head<2>();
        if (r.norm() < 1e-9 || zh.norm() < 1e-9) return 0.0;
        return 0.5 * (1.0 + zh.normalized().dot(r.normalized()));
    }

    // -1 when no grasp of the stage is reachable at both ends; else the best
    // tcp_score (of the place TCP when by_place, of the pick TCP otherwise)
    // among the reachable ones.
    double stage_score(int i, const Stage &st, const Eigen::Isometry3d &A, uint32_t placed, bool by_place)
    {
        if (st.feasible.empty()) return -1.0;
        std::vector<std::pair<double, int>> order;
        for (int k = 0; k < (int)st.feasible.size(); k++) {
            const StageGrasp &sg = st.feasible[k];
            order.emplace_back(-tcp_score(by_place ? sg.T_world_tcp_place : sg.T_world_tcp_pick), k);
        }
        std::stable_sort(order.begin(), order.end());
        if (!opt_.check_reachability) return -order.front().first;
        const char c = sc_.pieces[i].piece;
        const PieceData &d = data(c);
        const ShapeSet atA = pieces_without(i, placed, &A), others = pieces_without(i, placed, nullptr);
        for (const auto &o : order) {
            const StageGrasp &sg = st.feasible[o.second];
            const Grasp &g = d.G[sg.grasp];
            if (pick_reachable(g, sg.T_world_tcp_pick, atA) && place_reachable(c, g, sg, st, others)) return -o.first;
        }
        return -1.0;
    }

    bool stage_usable(int i, const Stage &st, const Eigen::Isometry3d &A, uint32_t placed)
    {
        return stage_score(i, st, A, placed, true) >= 0.0;
    }

    PieceTask plan_piece(int i, uint32_t placed)
    {
        const scene::PieceSpec &ps = sc_.pieces[i];
        const ShapeSet env = env_without(i, placed);
        PieceTask pt;
        pt.piece = ps.piece;
        pt.grasps = data(ps.piece).G;
        Stage direct = make_stage(i, ps.start, ps.goal, false, env, 0);
        if (stage_usable(i, direct, ps.start, placed)) {
            pt.poses = {ps.start, ps.goal};
            pt.stages = {direct};
            return pt;
        }
        regrasp(i, placed, env, pt);
        return pt;
    }

    // ---- re-grasping through the orientation graph --------------------------

    // Node 0 = start, 1..F = families, F+1 = goal. Edge kind -1 none, 0 plain, 1 pad rotation.
    std::vector<std::vector<int>> search_graph(int i, const ShapeSet &env)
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
            free_place_directions(c, ps.goal, sc_.cube, env, opt_.preasm_distance_m, opt_.place_lift_m);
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
    static std::vector<int> shortest_path(const std::vector<std::vector<int>> &E)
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

    struct Candidate {
        Eigen::Vector2d xy;
        double cost;
    };

    std::vector<Candidate> candidates(int i, int j) const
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

    bool on_table(const std::vector<Shape> &cells) const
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

    void regrasp(int i, uint32_t placed, const ShapeSet &env, PieceTask &pt)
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
            occupied.add(std::string("start of ") + p.piece, piece_shapes(p.piece, p.start, sc_.cube), p.piece);
            occupied.add(std::string("goal of ") + p.piece, piece_shapes(p.piece, p.goal, sc_.cube), p.piece);
        }
        const std::vector<Eigen::Vector3d> goal_dirs =
            free_place_directions(c, ps.goal, sc_.cube, env, opt_.preasm_distance_m, opt_.place_lift_m);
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
                        const Eigen::Isometry3d P = family_pose(c, dd, yaw, cd.xy, top, sc_.cube);
                        const std::vector<Shape> cells = piece_shapes(c, P, sc_.cube);
                        if (!on_table(cells)) continue;
                        if (occ.intersects_any(cells, -opt_.intermediate_clearance_m)) continue;
                        if (!counted) {
                            counted = true;
                            tried++;
                        }
                        Stage in = make_stage(i, poses.back(), P, true, env, (int)j - 1);
                        const double s_in = stage_score(i, in, poses.back(), placed, true);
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
                                    placeable = !goal_dirs.empty() &&
                                                place_mask(pc, d.G[k], kPadRot[ri], ps.goal, env, goal_dirs, opt_.place_lift_m);
                                else
                                    placeable = og.place_ok[next - 1][k][ri];
                            }
                            if (placeable) outs.emplace_back(-tcp_score(P * d.G[k].T_piece_tcp), (int)k);
                        }
                        std::stable_sort(outs.begin(), outs.end());
                        double s_out = -1.0;
                        for (const auto &o : outs)
                            if (pick_reachable(d.G[o.second], P * d.G[o.second].T_piece_tcp, atP)) {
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
                    occ.add(std::string("intermediate of ") + c, piece_shapes(c, bestP, sc_.cube), c);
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
            Stage fin = make_stage(i, poses.back(), ps.goal, false, env, (int)poses.size() - 1);
            if (!stage_usable(i, fin, poses.back(), placed)) {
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

    // ---- assembly sequence by disassembly (10a) -------------------------------

    bool placeable(int i, uint32_t placed, bool need_removal)
    {
        std::vector<bool> pl(n_);
        for (int j = 0; j < n_; j++) pl[j] = placed >> j & 1u;
        if (!goal_supported(sc_, i, pl)) return false;
        const auto &p = sc_.pieces[i];
        const std::vector<Shape> cells = piece_shapes(p.piece, p.goal, sc_.cube);
        ShapeSet sub, waiting;
        for (int j = 0; j < n_; j++) {
            if (j == i) continue;
            const auto &q = sc_.pieces[j];
            if (placed >> j & 1u) sub.add_piece(q.piece, q.goal, sc_.cube);
            else waiting.add_piece(q.piece, q.start, sc_.cube);
        }
        if (waiting.intersects_any(cells, kContact_m)) return false;
        if (!need_removal) return true;
        // Removable from the sub-assembly it completes: the placement in reverse.
        return !free_place_directions(p.piece, p.goal, sc_.cube, sub, kRemovalSweep_m, 0.0).empty();
    }

    int placement_score(int i, uint32_t placed)
    {
        const auto &p = sc_.pieces[i];
        const ShapeSet env = env_without(i, placed);
        Stage direct = make_stage(i, p.start, p.goal, false, env, 0, true);
        if (!direct.feasible.empty()) return 3;
        // Some grasp at least fits at the goal.
        PieceData &d = data(p.piece);
        PoseCheck pc = check(p.piece);
        if (direct.place_directions.empty()) return 0;
        for (const Grasp &g : d.G)
            if (place_mask(pc, g, 0.0, p.goal, env, direct.place_directions, opt_.place_lift_m)) return 1;
        return 0;
    }

    // Assembly by disassembly (10a): the order that maximises the summed
    // placement scores over all orders in which every piece is supported by
    // those before it, clear of the starts still waiting and removable from
    // the sub-assembly it completes (a free translation out, +z or along its
    // horizontal cell axes). Dynamic programming over the placed sets; ties go
    // to the scene's piece order. Without any removable order, removability is
    // dropped (the scene loader's conditions only).
    std::vector<int> choose_sequence()
    {
        for (int strict = 1; strict >= 0; strict--) {
            std::vector<int> order;
            if (solve_sequence(strict != 0, order)) return order;
        }
        std::string stuck;
        for (int i = 0; i < n_; i++)
            if (!placeable(i, 0, false)) stuck += std::string(stuck.empty() ? "" : " ") + sc_.pieces[i].piece;
        throw TaskError("no assembly sequence: no order places every piece supported and clear of the waiting starts"
                        " (first placements impossible for: " + stuck + ")");
    }

    bool solve_sequence(bool need_removal, std::vector<int> &order)
    {
        const uint32_t full = (1u << n_) - 1;
        const int NEG = std::numeric_limits<int>::min() / 2;
        std::vector<int> best(full + 1, NEG), pick(full + 1, -1);
        std::vector<char> done(full + 1, 0);
        // best[m]: the highest total score for placing the pieces not in m,
        // given those in m are placed.
        std::function<int(uint32_t)> solve = [&](uint32_t m) -> int {
            if (m == full) return 0;
            if (done[m]) return best[m];
            done[m] = 1;
            for (int i = 0; i < n_; i++) {
                if (m >> i & 1u) continue;
                if (!placeable(i, m, need_removal)) continue;
                const int rest = solve(m | 1u << i);
                if (rest <= NEG) continue;
                const int s = placement_score(i, m) + rest;
                if (s > best[m]) {
                    best[m] = s;
                    pick[m] = i;
                }
            }
            return best[m];
        };
        if (solve(0) <= NEG) return false;
        order.clear();
        for (uint32_t m = 0; m != full; m |= 1u << pick[m]) order.push_back(pick[m]);
        return true;
    }
};

}  // namespace

AssemblyTask build_task(const scene::Scene &sc, const TaskOptions &opt)
{
    if (sc.pieces.empty()) throw TaskError("scene has no pieces");
    if (sc.pieces.size() > 16) throw TaskError("scene has more than 16 pieces");
    Builder b(sc, opt);
    return b.run();
}

}  // namespace plan
