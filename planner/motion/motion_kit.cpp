#include "motion_kit.hpp"

#include "wpf/wpf.h"
#include "profile.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

namespace plan {

// Lines keep the TCP Jacobian's sigma_min above UR5E_SIGMA_LINE_PLAN_M
// (common/kin: the same thresholds the executive accepts and holds at).
// The close command is this much below the piece's width [m]: the fingers
// stall on the piece at their force limit and squeeze it, as a real parallel
// gripper does (a command equal to the width never builds a grip force).
constexpr double kGripSqueeze_m = 0.004;
// Goal configurations kept per grasp (IK branches in the sampling box and
// nearest the reference first); each costs three verified lines.
constexpr size_t kGoalsPerGrasp = 2;
// Steps of a finger width change checked at one configuration: below the
// fingers' thickness, so the steps' boxes cover the swept volume [m].
constexpr double kWidthSweepStep_m = 0.002;
// Halvings of a line's step before the joint chord stands in (2^6 pieces of
// a 5 mm step: below edge_resolution for any joint jump line() accepts).
constexpr int kLineEdgeMaxDepth = 6;
// A line's joint chord stands for its path while its midpoint is this close
// to the path's (IK) midpoint: 1e-4 rad moves no arm point more than ~0.13 mm [rad].
constexpr double kLineChordDeviation_rad = 1e-4;
// Damping of the Newton steps to a line's midpoint: far below the lines'
// sigma_min (UR5E_SIGMA_LINE_PLAN_M), so nearly undamped [m].
constexpr double kLineNewtonDamping = 1e-4;

MotionKit::MotionKit(const AssemblyTask &task, const Arm &arm, World &world, const gripper_params_t &gripper,
                     const MotionParams &p, MotionStats &stats)
    : task_(task), arm_(arm), world_(world), gripper_(gripper), p_(p), stats_(stats) {
    for (const PieceTask &pt : task_.pieces)
        for (const Stage &st : pt.stages) {
            stages_.push_back(&st);
            pieces_.push_back(&pt);
        }
    usable_.resize(stages_.size());
    goals_.resize(stages_.size());
    goals_done_.assign(stages_.size(), 0);
}

const Grasp &MotionKit::grasp_of(int s, int fg) const {
    return pieces_[s]->grasps[stages_[s]->feasible[fg].grasp];
}

double MotionKit::close_width(int s, int fg) const { return grasp_of(s, fg).width_m; }

double MotionKit::open_width(int s, int fg) const { return grasp_of(s, fg).open_width_m; }

Moment MotionKit::reach(int s, int fg) const {
    Moment m;
    m.stage = s;
    m.phase = Phase::Reach;
    m.grasp = fg;
    m.width_m = fg < 0 ? gripper_.width_max_m : open_width(s, fg);
    return m;
}

Moment MotionKit::carry(int s, int fg, double rot) const {
    Moment m;
    m.stage = s;
    m.phase = Phase::Carry;
    m.grasp = fg;
    m.width_m = close_width(s, fg);
    m.pad_rot_rad = rot;
    return m;
}

Moment MotionKit::transit(int s, int fg, double rot) const {
    Moment m = carry(s, fg, rot);
    m.transit = true;
    return m;
}

Moment MotionKit::leave(int s, int fg, double rot) const {
    Moment m;
    m.stage = s;
    m.phase = Phase::Leave;
    m.grasp = fg;
    m.width_m = open_width(s, fg);
    m.pad_rot_rad = rot;
    return m;
}

Moment MotionKit::done() const {
    Moment m;
    m.stage = num_stages();
    m.phase = Phase::Reach;
    m.width_m = gripper_.width_max_m;
    return m;
}

bool MotionKit::node_static(const Q &q, const Moment &m) {
    prof::Scope timed(prof::Collision);
    ++stats_.node_checks;
    return world_.static_ok(q, m);
}

bool MotionKit::node_full(const Q &q, const Moment &m) {
    prof::Scope timed(prof::Collision);
    ++stats_.node_checks;
    return arm_.within_limits(q) && world_.full_ok(q, m);
}

bool MotionKit::edge_full(const Q &a, const Q &b, const Moment &m, Q *hit) {
    const int n = (int)std::ceil(q_maxnorm(a, b) / p_.edge_resolution);
    if (n <= 1) return true;
    prof::Scope timed(prof::Collision);
    ++stats_.edges_checked;
    // Midpoints first (as OMPL's DiscreteMotionValidator): a collision in
    // the middle of an edge is found after few checks.
    std::deque<std::pair<int, int>> todo;
    todo.emplace_back(0, n);
    Q q;
    while (!todo.empty()) {
        const auto iv = todo.front();
        todo.pop_front();
        const int mid = (iv.first + iv.second) / 2;
        if (mid == iv.first) continue;
        const double t = (double)mid / n;
        for (int j = 0; j < UR5E_DOF; ++j) q[j] = a[j] + t * (b[j] - a[j]);
        ++stats_.edge_checks;
        if (!world_.full_ok(q, m)) {
            if (hit) *hit = q;
            return false;
        }
        todo.emplace_back(iv.first, mid);
        todo.emplace_back(mid, iv.second);
    }
    return true;
}

bool MotionKit::line_can_start(const Q &q0, const Eigen::Isometry3d &T_target, std::string *why) const {
    const Eigen::Isometry3d T0 = arm_.tcp_world(q0);
    const double ang = Eigen::AngleAxisd(T_target.linear() * T0.linear().transpose()).angle();
    // Near a half turn the shortest rotation (slerp) is ambiguous: a follower
    // of the line could turn the other way round and end 2 pi away.
    if (ang > kLineMaxRotation) {
        if (why) *why = "rotation too large for one straight line";
        return false;
    }
    if (!arm_.sigma_min_above(q0, UR5E_SIGMA_LINE_PLAN_M)) {
        if (why) *why = "line starts too close to a singularity for Jacobian tracking";
        return false;
    }
    return true;
}

bool MotionKit::line(const Q &q0, const Eigen::Isometry3d &T_target, const Moment &m, std::vector<Q> &out,
                     std::string *why) {
    out.clear();
    if (!line_can_start(q0, T_target, why)) return false;
    const Eigen::Isometry3d T0 = arm_.tcp_world(q0);
    const double dp = (T_target.translation() - T0.translation()).norm();
    const double ang = Eigen::AngleAxisd(T_target.linear() * T0.linear().transpose()).angle();
    const int n = std::max(1, (int)std::max(std::ceil(dp / p_.approach_step), std::ceil(ang / p_.approach_rot_step)));
    // A joint jump larger than this between two task-space steps means the
    // stepping went through a singularity or changed IK branch.
    const double max_joint_step = 0.2;
    Q prev = q0;
    Eigen::Isometry3d T_prev = T0;
    for (int k = 1; k <= n; ++k) {
        const Eigen::Isometry3d Td = interpolate_pose(T0, T_target, (double)k / n);
        // Damped-least-squares stepping (the paper's inverse-Jacobian
        // approach), then the analytic solution nearest to the previous step
        // for an exact pose; both must agree, so that the branch is the one
        // any follower of the line (executive, checker) takes.
        Q q = prev;
        const bool converged = arm_.dls_solve(Td, q, 0.01, 30, 1e-6, 1e-6);
        Q qi;
        if (!arm_.ik_nearest(Td, prev, qi)) {
            if (why) *why = "line leaves the reachable workspace";
            return false;
        }
        if (converged && q_maxnorm(qi, q) > 1e-2) {
            if (why) *why = "inverse Jacobian and IK disagree (branch change near a singularity)";
            return false;
        }
        q = qi;
        if (!arm_.within_limits(q)) {
            if (why) *why = "joint limit";
            return false;
        }
        if (!arm_.sigma_min_above(q, UR5E_SIGMA_LINE_PLAN_M)) {
            if (why) *why = "too close to a singularity for Jacobian tracking";
            return false;
        }
        if (q_maxnorm(q, prev) > max_joint_step) {
            if (why) *why = "joint jump (singularity)";
            return false;
        }
        if (!node_full(q, m) || !line_edge(prev, q, T_prev, Td, m, 0)) {
            if (why) *why = "collision";
            return false;
        }
        out.push_back(q);
        prev = q;
        T_prev = Td;
    }
    return true;
}

bool MotionKit::line_edge(const Q &a, const Q &b, const Eigen::Isometry3d &Ta, const Eigen::Isometry3d &Tb,
                          const Moment &m, int depth) {
    if (q_maxnorm(a, b) <= p_.edge_resolution) return true;
    const Eigen::Isometry3d Tm = interpolate_pose(Ta, Tb, 0.5);
    Q chord;
    for (int j = 0; j < UR5E_DOF; ++j) chord[j] = 0.5 * (a[j] + b[j]);
    // The path's midpoint by Newton from the chord's (a few times cheaper
    // than every analytic branch); the analytic one where that stalls.
    Q qm = chord;
    if (!arm_.dls_solve(Tm, qm, kLineNewtonDamping, 4, 1e-9, 1e-9) && !arm_.ik_nearest(Tm, a, qm)) return false;
    // Where the chord stays on the path (nearly everywhere) it is checked as
    // any edge, at no more cost than before.
    if (depth >= kLineEdgeMaxDepth || q_maxnorm(qm, chord) <= kLineChordDeviation_rad) return edge_full(a, b, m);
    if (!node_full(qm, m)) return false;
    return line_edge(a, qm, Ta, Tm, m, depth + 1) && line_edge(qm, b, Tm, Tb, m, depth + 1);
}

bool MotionKit::rotation_ok(const Q &q, const Moment &m_at_r1, double r0, double r1) {
    const double step = 5.0 * M_PI / 180.0;
    const int n = std::max(1, (int)std::ceil(std::fabs(r1 - r0) / step));
    Moment mm = m_at_r1;
    for (int k = 1; k <= n; ++k) {
        mm.pad_rot_rad = r0 + (r1 - r0) * k / n;
        if (!node_full(q, mm)) return false;
    }
    return true;
}

Eigen::Isometry3d MotionKit::pregrasp_pose(int s, int fg) const {
    return stages_[s]->feasible[fg].T_world_tcp_pick * Eigen::Translation3d(0, 0, -p_.pregrasp_distance);
}

Eigen::Isometry3d MotionKit::standoff_pose(int s, int fg, double extra) const {
    const double d = std::max(p_.pregrasp_distance, p_.d_safe) + extra;
    return stages_[s]->feasible[fg].T_world_tcp_pick * Eigen::Translation3d(0, 0, -d);
}

static bool horizontal(const Eigen::Vector3d &a) { return std::fabs(a.z()) < 0.5; }

Eigen::Isometry3d MotionKit::release_pose(int s, int fg) const {
    return Eigen::Translation3d(0, 0, p_.release_height_m) * stages_[s]->feasible[fg].T_world_tcp_place;
}

Eigen::Isometry3d MotionKit::insert_pose(int s, int fg, const Eigen::Vector3d &a) const {
    const double lift_m = stages_[s]->place_lift_m;
    if (!horizontal(a) || lift_m <= p_.release_height_m) return release_pose(s, fg);
    return Eigen::Translation3d(0, 0, lift_m) * stages_[s]->feasible[fg].T_world_tcp_place;
}

Eigen::Isometry3d MotionKit::pretarget_pose(int s, int fg, const Eigen::Vector3d &a) const {
    return Eigen::Translation3d(-a * p_.d_preasm) * insert_pose(s, fg, a);
}

std::vector<Eigen::Vector3d> MotionKit::directions(int s, int fg) const {
    std::vector<Eigen::Vector3d> w;
    const Stage &st = *stages_[s];
    const uint32_t mask = st.feasible[fg].place_dir_mask;
    for (size_t k = 0; k < st.place_directions.size(); ++k)
        if (k >= 32 || (mask >> k) & 1u) w.push_back(st.place_directions[k]);
    return w;
}

int MotionKit::pick_direction(const std::vector<Eigen::Vector3d> &w, ompl::RNG &rng) {
    for (size_t i = 0; i < w.size(); ++i)
        if (w[i].z() < -0.5) return (int)i;
    return rng.uniformInt(0, (int)w.size() - 1);
}

bool MotionKit::pick_side_ok(int s, int fg) {
    const uint64_t c0 = stats_.node_checks + stats_.edge_checks;
    const StageGrasp &g = stages_[s]->feasible[fg];
    Q ref;
    for (int j = 0; j < UR5E_DOF; ++j) ref[j] = 0.0;
    std::vector<Q> sols, tmp, lift;
    Eigen::Isometry3d T_lift;
    bool ok = false;
    arm_.ik_all(g.T_world_tcp_pick, ref, sols);
    for (const Q &q : sols) {
        if (!node_full(q, reach(s, fg))) continue;
        if (!line(q, pregrasp_pose(s, fg), reach(s, fg), tmp)) continue;
        if (!plan_lift(s, fg, q, lift, T_lift, nullptr)) continue;
        ok = true;
        break;
    }
    stats_.prefilter_checks += stats_.node_checks + stats_.edge_checks - c0;
    return ok;
}

bool MotionKit::place_side_ok(int s, int fg) {
    const uint64_t c0 = stats_.node_checks + stats_.edge_checks;
    Q ref;
    for (int j = 0; j < UR5E_DOF; ++j) ref[j] = 0.0;
    std::vector<Q> ins, low, ret;
    Eigen::Isometry3d T_ret;
    bool ok = false;
    for (const Eigen::Vector3d &a : directions(s, fg)) {
        Q q_pre;
        if (plan_insertion(s, fg, a, ref, q_pre, ins, low) &&
            plan_retreat(s, fg, a, low.empty() ? ins.back() : low.back(), ret, T_ret, nullptr)) {
            ok = true;
            break;
        }
    }
    stats_.prefilter_checks += stats_.node_checks + stats_.edge_checks - c0;
    return ok;
}

const std::vector<char> &MotionKit::usable(int s) {
    if (!usable_[s].empty() || stages_[s]->feasible.empty()) return usable_[s];
    const Stage &st = *stages_[s];
    usable_[s].assign(st.feasible.size(), 0);
    for (int fg = 0; fg < (int)st.feasible.size(); ++fg) usable_[s][fg] = pick_side_ok(s, fg) && place_side_ok(s, fg);
    return usable_[s];
}

const std::vector<std::pair<int, Q>> &MotionKit::pregrasp_goals(int s, const Q &ref) {
    if (goals_done_[s]) return goals_[s];
    goals_done_[s] = 1;
    const std::vector<char> &u = usable(s);
    const uint64_t c0 = stats_.node_checks + stats_.edge_checks;
    std::vector<Q> sols;
    for (int fg = 0; fg < (int)u.size(); ++fg) {
        if (!u[fg]) continue;
        // The standoff behind d_safe where possible, else nearer, down to the pre-grasp.
        for (const double extra : {0.03, 0.01, -1.0}) {
            const Eigen::Isometry3d T = extra > 0.0 ? standoff_pose(s, fg, extra) : pregrasp_pose(s, fg);
            arm_.ik_all(T, ref, sols);
            size_t n0 = goals_[s].size();
            std::vector<Q> a, b, c;
            Eigen::Isometry3d T_lift;
            for (const Q &q : sols) {
                // Only configurations from which the approach lines and the
                // lift work (an IK branch beside a singularity would not).
                if (!node_full(q, reach(s, fg))) continue;
                if (extra > 0.0 && !line(q, pregrasp_pose(s, fg), reach(s, fg), a)) continue;
                const Q &qp = extra > 0.0 ? a.back() : q;
                if (!line(qp, stages_[s]->feasible[fg].T_world_tcp_pick, reach(s, fg), b)) continue;
                if (!plan_lift(s, fg, b.back(), c, T_lift, nullptr)) continue;
                goals_[s].emplace_back(fg, q);
                if (goals_[s].size() - n0 >= kGoalsPerGrasp) break;
            }
            if (goals_[s].size() > n0) break;
        }
    }
    stats_.prefilter_checks += stats_.node_checks + stats_.edge_checks - c0;
    return goals_[s];
}

bool MotionKit::plan_lift(int s, int fg, const Q &q_grasp, std::vector<Q> &lift, Eigen::Isometry3d &T_lift,
                          std::string *why) {
    const Eigen::Isometry3d Tg = arm_.tcp_world(q_grasp);
    const Moment m = carry(s, fg, 0.0);
    const double r = stages_[s]->feasible[fg].pad_rotation_rad;
    // Straight up (the piece leaves the table), else back along the approach.
    // A grasp that turns the piece in the pads lifts higher when the turn
    // needs the room (a long piece sweeps a circle of its own length).
    const int tries = r != 0.0 ? 4 : 1;
    for (int k = 1; k <= tries; ++k) {
        const double h = p_.lift_m * k;
        T_lift = Eigen::Translation3d(0, 0, h) * Tg;
        if (!line(q_grasp, T_lift, m, lift, why)) {
            if (k > 1) return false;
            T_lift = Tg * Eigen::Translation3d(0, 0, -h);
            if (!line(q_grasp, T_lift, m, lift, why)) return false;
        }
        if (r == 0.0 || rotation_ok(lift.back(), transit(s, fg, r), 0.0, r)) return true;
    }
    if (why) *why = "pad rotation in the air collides";
    return false;
}

bool MotionKit::plan_insertion(int s, int fg, const Eigen::Vector3d &a, const Q &ref, Q &q_pre,
                               std::vector<Q> &insertion, std::vector<Q> &lower) {
    const StageGrasp &g = stages_[s]->feasible[fg];
    const Moment mc = carry(s, fg, g.pad_rotation_rad);
    const Eigen::Isometry3d T_ins = insert_pose(s, fg, a);
    const Eigen::Isometry3d T_rel = release_pose(s, fg);
    const bool raised = !T_ins.isApprox(T_rel, 0.0);
    std::vector<Q> sols;
    arm_.ik_all(pretarget_pose(s, fg, a), ref, sols);
    for (const Q &q : sols) {
        if (!node_full(q, mc)) continue;   // the transit ends here, the insertion begins: touching allowed
        if (!line(q, T_ins, mc, insertion)) continue;
        lower.clear();
        if (raised && !line(insertion.back(), T_rel, mc, lower)) continue;
        q_pre = q;
        return true;
    }
    return false;
}

bool MotionKit::plan_retreat(int s, int fg, const Eigen::Vector3d &a, const Q &q_placed, std::vector<Q> &retreat,
                             Eigen::Isometry3d &T_retreat, std::string *why) {
    const double r = stages_[s]->feasible[fg].pad_rotation_rad;
    const Moment m = leave(s, fg, r);
    if (!node_full(q_placed, m)) {
        if (why) *why = "opening the hand at the place collides";
        return false;
    }
    const Eigen::Isometry3d Tt = arm_.tcp_world(q_placed);
    // Back along the approach, else along -a; twice as far back last, for
    // fingers still beside the piece at the first end (next_start_ok).
    const Eigen::Isometry3d targets[3] = {Tt * Eigen::Translation3d(0, 0, -p_.retreat_m),
                                          Eigen::Translation3d(-a * p_.d_preasm) * Tt,
                                          Tt * Eigen::Translation3d(0, 0, -2.0 * p_.retreat_m)};
    for (const Eigen::Isometry3d &T : targets) {
        T_retreat = T;
        if (!line(q_placed, T_retreat, m, retreat, why)) continue;
        if (r != 0.0 && !rotation_ok(retreat.back(), leave(s, fg, 0.0), r, 0.0)) {
            if (why) *why = "pad rotation back to 0 collides";
            continue;
        }
        if (!next_start_ok(s, fg, retreat.back())) {
            if (why) *why = "the next stage's hand collides where the retreat ends";
            continue;
        }
        return true;
    }
    return false;
}

bool MotionKit::width_sweep_ok(const Q &q, Moment m, double w0_m, double w1_m) {
    const int n = std::max(1, (int)std::ceil(std::fabs(w1_m - w0_m) / kWidthSweepStep_m));
    for (int k = 1; k <= n; ++k) {
        m.width_m = w0_m + (w1_m - w0_m) * k / n;
        if (!node_full(q, m)) return false;
    }
    return true;
}

bool MotionKit::next_start_ok(int s, int fg, const Q &q) {
    const int sn = s + 1;
    // Fully open: the moment the tree grows with (cs_161_0: fingers opening
    // there would have pushed a neighbour).
    if (!node_full(q, sn < num_stages() ? reach(sn, -1) : done())) return false;
    if (sn >= num_stages()) return true;
    // The next stage opens (or closes) the hand from this release width to
    // its grasp's, with its tolerance clearance (ur10e_formation1: T's root).
    for (int fn = 0; fn < (int)stages_[sn]->feasible.size(); ++fn)
        if (width_sweep_ok(q, reach(sn, fn), open_width(s, fg), open_width(sn, fn))) return true;
    return false;
}

static double path_length(const std::vector<Q> &path) {
    double L = 0.0;
    for (size_t i = 1; i < path.size(); ++i) L += q_dist(path[i - 1], path[i]);
    return L;
}

void MotionKit::shortcut(std::vector<Q> &path, const Moment &m, ompl::RNG &rng) {
    prof::Scope timed(prof::Shortcut);
    const uint64_t c0 = stats_.edge_checks;
    stats_.path_length_before += path_length(path);
    if (p_.shortcut && path.size() > 2) {
        const size_t n0 = path.size();
        // The whole path in one edge first: often the tree detour was needless.
        if (edge_full(path.front(), path.back(), m)) {
            path.erase(path.begin() + 1, path.end() - 1);
        } else {
            for (int it = 0; it < p_.shortcut_iters && path.size() > 2; ++it) {
                const int n = (int)path.size();
                const int i = rng.uniformInt(0, n - 3);
                const int j = rng.uniformInt(i + 2, n - 1);
                if (edge_full(path[i], path[j], m)) path.erase(path.begin() + i + 1, path.begin() + j);
            }
        }
        stats_.shortcut_removed += n0 - path.size();
    }
    stats_.path_length_after += path_length(path);
    stats_.shortcut_checks += stats_.edge_checks - c0;
}

static Step joint_step(const std::vector<Q> &q, const Moment &m, const char *what) {
    Step st;
    st.kind = Step::Joint;
    st.q = q;
    st.moment = m;
    st.what = what;
    return st;
}

static Step line_step(const std::vector<Q> &q, const Eigen::Isometry3d &to, double v, const Moment &m,
                      const char *what, int contact) {
    Step st;
    st.contact = contact;
    st.kind = Step::Line;
    st.q = q;
    st.to = to;
    st.speed_m_s = v;
    st.moment = m;
    st.what = what;
    return st;
}

// b lies on the straight TCP line a -> c, between them, at one orientation:
// two lines a -> b -> c are then the one line a -> c.
static bool collinear(const Eigen::Isometry3d &a, const Eigen::Isometry3d &b, const Eigen::Isometry3d &c) {
    constexpr double kTol_m = 1e-6, kTolRot_rad = 1e-6;
    const Eigen::Vector3d d1 = b.translation() - a.translation(), d2 = c.translation() - b.translation();
    if (d1.norm() < kTol_m || d2.norm() < kTol_m || d1.dot(d2) <= 0.0) return false;
    if (d1.cross(d2).norm() > kTol_m * (d1.norm() + d2.norm())) return false;
    const Eigen::Quaterniond qa(a.linear()), qb(b.linear()), qc(c.linear());
    return qa.angularDistance(qb) < kTolRot_rad && qb.angularDistance(qc) < kTolRot_rad;
}

static Step grip_step(double w, double r, const char *what) {
    Step st;
    st.kind = Step::Grip;
    st.width_m = w;
    st.rotation_rad = r;
    st.what = what;
    return st;
}

static Step event_step(Step::Kind kind, char piece, int k) {
    Step st;
    st.kind = kind;
    st.piece = piece;
    st.k = k;
    st.what = kind == Step::Pick ? "pick" : "place";
    return st;
}

void MotionKit::shortcut_stage(StagePlan &sp, ompl::RNG &rng) {
    const StageGrasp &g = stage(sp.stage).feasible[sp.fg];
    std::vector<Q> p{sp.start};
    p.insert(p.end(), sp.to_pick.begin(), sp.to_pick.end());
    // The free line to the pre-grasp becomes one more joint waypoint when
    // that edge is free: the executive blends through it instead of stopping
    // twice and tracking a line whose joints move far (measured: up to 2 s).
    if (!sp.to_pre.empty() && edge_full(p.back(), sp.to_pre.back(), reach(sp.stage, sp.fg))) {
        p.push_back(sp.to_pre.back());
        sp.to_pre.clear();
        stats_.pregrasp_lines_as_joint++;
    }
    shortcut(p, reach(sp.stage, sp.fg), rng);
    sp.to_pick.assign(p.begin() + 1, p.end());
    p.assign(1, sp.lift.back());
    p.insert(p.end(), sp.to_place.begin(), sp.to_place.end());
    shortcut(p, transit(sp.stage, sp.fg, g.pad_rotation_rad), rng);
    sp.to_place.assign(p.begin() + 1, p.end());
}

void MotionKit::emit_home(const Q &from, const std::vector<Q> &home_path, const Moment &fin, ompl::RNG &rng,
                          std::vector<Step> &out)
{
    std::vector<Q> p{from};
    p.insert(p.end(), home_path.begin(), home_path.end());
    shortcut(p, fin, rng);
    Step st;
    st.kind = Step::Joint;
    st.q.assign(p.begin() + 1, p.end());
    st.moment = fin;
    st.what = "home";
    out.push_back(st);
}

void MotionKit::emit_stage(const StagePlan &sp, std::vector<Step> &out) const {
    const int s = sp.stage, fg = sp.fg;
    const Stage &st = *stages_[s];
    const StageGrasp &g = st.feasible[fg];
    const double r = g.pad_rotation_rad;
    const double wo = open_width(s, fg), wc = close_width(s, fg);
    if (sp.open_waits) out.push_back(grip_step(sp.open_from_m, 0.0, "hold: the opening waits"));
    out.push_back(grip_step(wo, 0.0, "open"));
    if (!sp.to_pick.empty()) out.push_back(joint_step(sp.to_pick, reach(s, fg), "to pick"));
    const Q &q_line0 = sp.to_pick.empty() ? sp.start : sp.to_pick.back();
    if (!sp.to_pre.empty() && collinear(arm_.tcp_world(q_line0), pregrasp_pose(s, fg), g.T_world_tcp_pick)) {
        // One line through the pre-grasp: the same path, without a stop there.
        std::vector<Q> q = sp.to_pre;
        q.insert(q.end(), sp.to_grasp.begin(), sp.to_grasp.end());
        out.push_back(line_step(q, g.T_world_tcp_pick, std::min(p_.speed_free_m_s, p_.speed_approach_m_s), reach(s, fg),
                                "to grasp", WPF_CONTACT_END));
    } else {
        if (!sp.to_pre.empty())
            out.push_back(line_step(sp.to_pre, pregrasp_pose(s, fg), p_.speed_free_m_s, reach(s, fg), "to pre-grasp",
                                    WPF_CONTACT_NONE));
        out.push_back(line_step(sp.to_grasp, g.T_world_tcp_pick, p_.speed_approach_m_s, reach(s, fg), "to grasp",
                                WPF_CONTACT_END));
    }
    const double w_cmd = std::max(0.0, wc - kGripSqueeze_m);   // collision models keep wc
    out.push_back(grip_step(w_cmd, 0.0, "close"));
    out.push_back(event_step(Step::Pick, st.piece, st.k_from));
    out.push_back(line_step(sp.lift, sp.T_lift, p_.speed_approach_m_s, carry(s, fg, 0.0), "lift", WPF_CONTACT_START));
    if (r != 0.0) out.push_back(grip_step(w_cmd, r, "turn pads"));
    if (!sp.to_place.empty()) out.push_back(joint_step(sp.to_place, transit(s, fg, r), "to place"));
    out.push_back(line_step(sp.insertion, sp.T_insert, p_.speed_approach_m_s, carry(s, fg, r), "insert",
                            sp.lower.empty() ? WPF_CONTACT_END : WPF_CONTACT_NONE));
    if (!sp.lower.empty())
        out.push_back(line_step(sp.lower, release_pose(s, fg), p_.speed_approach_m_s, carry(s, fg, r), "lower", WPF_CONTACT_END));
    out.push_back(event_step(Step::Place, st.piece, st.k_to));
    out.push_back(grip_step(wo, r, "release"));
    out.push_back(line_step(sp.retreat, sp.T_retreat, p_.speed_approach_m_s, leave(s, fg, r), "retreat", WPF_CONTACT_START));
    if (r != 0.0) out.push_back(grip_step(wo, 0.0, "pads back"));
}

}  // namespace plan
