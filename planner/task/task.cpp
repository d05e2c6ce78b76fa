// build_task: assembly sequence (given or chosen by assembly-by-disassembly),
// per-stage feasible grasps, orientation-graph re-grasping with intermediate
// poses on the table (paper Algorithm 1 lines 1-4, 3.1, 3.2; issue 4 items
// 1, 2, 6, 10a, 10c).
#include "task_builder.hpp"

extern "C" {
#include "soma/part.h"
}

#include <cmath>
#include <cstdint>

namespace plan {
namespace task_detail {

namespace {

// Highest lift considered for turning a piece with the pads in the air [m].
constexpr double kMaxRotationLift_m = 0.25;

}  // namespace

Builder::Builder(const scene::Scene &sc, const TaskOptions &opt)
    : sc_(sc), opt_(opt), rm_(sc), statics_(static_environment(sc)), n_((int)sc.pieces.size()),
      wrist_(rm_.tcp_rigid_arm_shapes())
{
    for (const auto &p : sc.pieces)
        if (!part_set_find(&sc.parts, p.piece)) throw TaskError(std::string("piece ") + p.piece + ": unknown piece");
}

AssemblyTask Builder::run()
{
    AssemblyTask task;
    std::vector<int> order;
    const bool given = !sc_.sequence.empty();
    if (given) {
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
    for (size_t k = 0; k < order.size(); k++) {
        const int i = order[k];
        try {
            task.pieces.push_back(plan_piece(i, placed));
        } catch (const TaskError &e) {
            if (given) {
                const std::string why = blocked(i, placed);
                if (why.empty()) throw;
                throw TaskImpossible("piece " + piece_label(i) + ", in the scene's sequence after " +
                                     set_name(placed) + ": " + why);
            }
            // The first choice failed: search every supported order (the
            // pieces planned so far are memoised for it).
            uint32_t m = 0;
            for (size_t j = 0; j < k; j++) {
                PieceResult r;
                r.status = PieceResult::Planned;
                r.pt = task.pieces[j];
                results_.emplace(std::make_pair(order[j], m), std::move(r));
                m |= 1u << order[j];
            }
            PieceResult r;
            r.why = blocked(i, placed);
            r.status = r.why.empty() ? PieceResult::NotFound : PieceResult::Impossible;
            if (r.why.empty()) r.why = e.what();
            results_.emplace(std::make_pair(i, placed), std::move(r));
            task.pieces = search_orders(order, (int)k);
            std::string first, found;
            for (int j : order) first += sc_.pieces[j].piece;
            for (const PieceTask &p : task.pieces) found += p.piece;
            task.sequence_note = "the first choice " + first + " failed at piece " + sc_.pieces[i].piece + " after " +
                                 set_name(placed) + " (" + results_.at(std::make_pair(i, placed)).why + "); " +
                                 std::to_string(sets_tried_) + " placed sets searched, order " + found;
            return task;
        }
        placed |= 1u << i;
    }
    return task;
}

PieceData &Builder::data(char c)
{
    auto it = data_.find(c);
    if (it != data_.end()) return it->second;
    PieceData &d = data_[c];
    d.G = piece_grasps(sc_.part(c), sc_.cube, sc_.gripper, opt_);
    d.rot.assign(d.G.size(), {1, -1, -1});
    if (!opt_.allow_pad_rotation)
        for (auto &r : d.rot) r[1] = r[2] = 0;
    return d;
}

// The pads can turn grasp k's piece by kPadRot[ri] in the air (computed on first use).
bool Builder::rot_ok(char c, int k, int ri)
{
    PieceData &d = data(c);
    signed char &v = d.rot[k][ri];
    if (v < 0) v = rotation_ok(check(c), d.G[k], kPadRot[ri]) ? 1 : 0;
    return v == 1;
}

const OrientationGraph &Builder::graph(char c)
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

PoseCheck Builder::check(char c) const
{
    return PoseCheck{&sc_.part(c), sc_.cube, &sc_.gripper, &opt_, opt_.wrist_in_hand_checks ? &wrist_ : nullptr};
}

// Everything but piece i: statics, pieces in `placed` at their goals,
// the others at their starts.
ShapeSet Builder::env_without(int i, uint32_t placed) const
{
    ShapeSet e = statics_;
    for (int j = 0; j < n_; j++) {
        if (j == i) continue;
        const auto &p = sc_.pieces[j];
        e.add_piece(sc_.part(p.piece), (placed >> j & 1u) ? p.goal : p.start, sc_.cube);
    }
    return e;
}

ShapeSet Builder::pieces_without(int i, uint32_t placed, const Eigen::Isometry3d *own) const
{
    ShapeSet e;
    for (int j = 0; j < n_; j++) {
        const auto &p = sc_.pieces[j];
        if (j == i) {
            if (own) e.add_piece(sc_.part(p.piece), *own, sc_.cube);
            continue;
        }
        e.add_piece(sc_.part(p.piece), (placed >> j & 1u) ? p.goal : p.start, sc_.cube);
    }
    return e;
}

// FG of one stage. first_only: stop at the first feasible grasp. all_rot:
// the pad-rotated grasps even when plain ones exist.
Stage Builder::make_stage(int i, const Eigen::Isometry3d &A, const Eigen::Isometry3d &B, bool to_inter,
                 const ShapeSet &env, int k_from, bool first_only, bool all_rot)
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
    st.place_directions = free_place_directions(sc_.part(c), B, sc_.cube, env, opt_.preasm_distance_m, opt_.place_lift_m);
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
    if (!st.feasible.empty() && !all_rot) return st;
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

// make_stage, scored by stage_score; when the arm can use none of its
// grasps, the stage with the pad-rotated grasps too (a plain grasp the hand
// fits but the arm cannot place may work turned: cs_156_3).
Stage Builder::arm_stage(int i, const Eigen::Isometry3d &A, const Eigen::Isometry3d &B, bool to_inter,
                         const ShapeSet &env, int k_from, uint32_t placed, double &score)
{
    Stage st = make_stage(i, A, B, to_inter, env, k_from);
    score = stage_score(i, st, A, B, placed, true);
    if (score >= 0.0 || !opt_.arm || !opt_.check_reachability || !opt_.allow_pad_rotation) return st;
    Stage all = make_stage(i, A, B, to_inter, env, k_from, false, true);
    if (all.feasible.size() == st.feasible.size()) return st;
    const double s_all = stage_score(i, all, A, B, placed, true);
    if (s_all < 0.0) return st;
    score = s_all;
    return all;
}

StageGrasp Builder::stage_grasp(const Grasp &g, double r, const Eigen::Isometry3d &A, const Eigen::Isometry3d &B, uint32_t m) const
{
    StageGrasp sg;
    sg.grasp = g.id;
    sg.pad_rotation_rad = r;
    sg.T_world_tcp_pick = A * g.T_piece_tcp;
    sg.T_world_tcp_place = B * g.T_piece_tcp * rot_y(-r);
    sg.place_dir_mask = m;
    return sg;
}

PieceTask Builder::plan_piece(int i, uint32_t placed)
{
    const scene::PieceSpec &ps = sc_.pieces[i];
    const ShapeSet env = env_without(i, placed);
    PieceTask pt;
    pt.piece = ps.piece;
    pt.grasps = data(ps.piece).G;
    double score;
    Stage direct = arm_stage(i, ps.start, ps.goal, false, env, 0, placed, score);
    if (score >= 0.0) {
        pt.poses = {ps.start, ps.goal};
        pt.stages = {direct};
        return pt;
    }
    regrasp(i, placed, env, pt);
    return pt;
}

}  // namespace task_detail

AssemblyTask build_task(const scene::Scene &sc, const TaskOptions &opt)
{
    if (sc.pieces.empty()) throw TaskError("scene has no pieces");
    if (sc.pieces.size() > 16) throw TaskError("scene has more than 16 pieces");
    task_detail::Builder b(sc, opt);
    return b.run();
}

double tolerance_clearance_m(const scene::Scene &sc, double tol_m, double tol_rad)
{
    double lever = 0;
    for (const scene::PieceSpec &ps : sc.pieces) {
        const part_t *sp = &sc.part(ps.piece);
        for (int c = 0; sp && c < sp->num_cells; c++)
            for (int k = 0; k < 8; k++) {  // the cell's corners, in cells from the piece origin
                const double x = sp->cells[c][0] + ((k & 1) ? 0.5 : -0.5), y = sp->cells[c][1] + ((k & 2) ? 0.5 : -0.5),
                             z = sp->cells[c][2] + ((k & 4) ? 0.5 : -0.5);
                lever = std::max(lever, sc.cube * std::sqrt(x * x + y * y + z * z));
            }
    }
    return kHandClearanceBase_m + tol_m + tol_rad * lever;
}

}  // namespace plan
