// Independent plan checker (issue 4 item 11).
//
// Replays a plan file against its scene and checks, without any of the
// planner's shortcuts and with its own geometry code (no libccd, no planner
// objects), that:
//   - every configuration is within the joint limits;
//   - every joint segment (piecewise linear in joint space, as the executive
//     runs it) and every line segment (straight TCP line) is free of
//     collision at fine resolution against the scene as it is at that moment:
//     arm links, palm and fingers, the held piece, the placed and unplaced
//     pieces, the table and the obstacles, and the arm against itself; on
//     joint segments the held piece also keeps kHeldTransitGapM from the
//     resting pieces; a joint segment that a grip runs during
//     (wpf_grip_overlaps) is free at every width the fingers pass;
//   - at every pick the TCP through FK holds the piece at its declared pose
//     by a valid parallel grasp (approach face exposed, pads on the outer faces
//     of one cell row, grip width matching), and at every place the piece
//     carried by that grasp arrives at its declared pose (raised by the
//     plan's release height, from which it drops onto that pose);
//   - every intermediate pose rests stably on the table;
//   - the declared start poses are the scene's starts, and every piece ends
//     at its goal.
// Usage: plan_check SCENE PLAN [--step-rad R] [--step-m M] [--quiet]
// Prints one "ok - ..." / "not ok - ..." line per check group and exits 1 on
// any failure.

#include "kin/eigen_rowmajor.hpp"
#include "scene/scene.hpp"

extern "C" {
#include "kin/gripper.h"
#include "kin/ur5e_geom.h"
#include "kin/ur5e_kin.h"
#include "soma/part.h"
#include "wpf/wpf.h"
}

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace {

using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// Penetration deeper than this counts as a collision [m]; touching faces
// (a piece on the table, pads on a piece, a piece against its neighbour)
// are contacts, not collisions.
constexpr double kPenetrationTol = 1e-4;
// On joint segments (transits) the held piece must keep a gap of at least
// this from the resting pieces [m]: there face contact only
// drags what it touches (issue 14, vr_moved_3006). The planner keeps 0.5 mm
// at its samples; this bound is looser, for the samples between.
constexpr double kHeldTransitGapM = 2e-4;
constexpr double kPoseTolM = 1e-5;      // declared vs carried pose [m]
constexpr double kPoseTolRad = 1e-5;    // [rad]
constexpr double kSweepStepM = 0.002;   // widths checked while a grip runs during a joint segment [m]
constexpr double kSqueezeMinM = 0.001;  // close command at least this far below the grasp width [m]
constexpr double kSqueezeMaxM = 0.020;  // and at most this far [m]


Isometry3d pose_pq(const double p[3], const double q[4])
{
    double T[16];
    kin_pose_from_quat(p, q, T);
    return kin::iso_from_rowmajor(T);
}

void pose_err(const Isometry3d &A, const Isometry3d &B, double *dp, double *dr)
{
    *dp = (A.translation() - B.translation()).norm();
    Eigen::AngleAxisd aa(A.linear().transpose() * B.linear());
    *dr = std::fabs(aa.angle());
}

// ---- Geometry: boxes and capsules, own implementation ----------------------

struct Box {
    Vector3d c;      // centre
    Matrix3d R;      // columns: box axes
    Vector3d h;      // half extents
};

struct Capsule {
    Vector3d a, b;   // segment ends
    double r;
};

// Separating-axis test; returns the smallest overlap over the 15 axes
// (negative when separated).
double box_box_overlap(const Box &A, const Box &B)
{
    const Vector3d d = B.c - A.c;
    double best = 1e9;
    auto test = [&](Vector3d ax) {
        double n = ax.norm();
        if (n < 1e-9) return;
        ax /= n;
        double ra = 0, rb = 0;
        for (int i = 0; i < 3; i++) {
            ra += A.h(i) * std::fabs(ax.dot(A.R.col(i)));
            rb += B.h(i) * std::fabs(ax.dot(B.R.col(i)));
        }
        best = std::min(best, ra + rb - std::fabs(ax.dot(d)));
    };
    for (int i = 0; i < 3; i++) test(A.R.col(i));
    for (int i = 0; i < 3; i++) test(B.R.col(i));
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) test(A.R.col(i).cross(B.R.col(j)));
    return best;
}

double point_box_dist(const Box &B, const Vector3d &p)
{
    Vector3d l = B.R.transpose() * (p - B.c);
    Vector3d e;
    for (int i = 0; i < 3; i++) e(i) = std::max(0.0, std::fabs(l(i)) - B.h(i));
    return e.norm();
}

// Distance from a segment to a box: the distance is convex along the
// segment, so a golden-section search finds its minimum.
double segment_box_dist(const Box &B, const Vector3d &a, const Vector3d &b)
{
    double lo = 0, hi = 1;
    const double g = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    double f1 = point_box_dist(B, a + x1 * (b - a)), f2 = point_box_dist(B, a + x2 * (b - a));
    for (int it = 0; it < 80; it++) {
        if (f1 < f2) { hi = x2; x2 = x1; f2 = f1; x1 = hi - g * (hi - lo); f1 = point_box_dist(B, a + x1 * (b - a)); }
        else { lo = x1; x1 = x2; f1 = f2; x2 = lo + g * (hi - lo); f2 = point_box_dist(B, a + x2 * (b - a)); }
    }
    double f = std::min({f1, f2, point_box_dist(B, a), point_box_dist(B, b)});
    // A segment passing through the box interior has distance 0 at its
    // inside points; the search above finds them since 0 is the minimum.
    return f;
}

// Closest distance between segments p1q1 and p2q2 (Ericson, Real-Time
// Collision Detection, 5.1.9).
double segment_segment_dist(const Vector3d &p1, const Vector3d &q1, const Vector3d &p2, const Vector3d &q2)
{
    const Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
    const double a = d1.dot(d1), e = d2.dot(d2), f = d2.dot(r);
    double s, t;
    if (a <= 1e-15 && e <= 1e-15) return r.norm();
    if (a <= 1e-15) { s = 0; t = std::clamp(f / e, 0.0, 1.0); }
    else {
        const double c = d1.dot(r);
        if (e <= 1e-15) { t = 0; s = std::clamp(-c / a, 0.0, 1.0); }
        else {
            const double b = d1.dot(d2), den = a * e - b * b;
            s = den > 1e-15 ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
            t = (b * s + f) / e;
            if (t < 0) { t = 0; s = std::clamp(-c / a, 0.0, 1.0); }
            else if (t > 1) { t = 1; s = std::clamp((b - c) / a, 0.0, 1.0); }
        }
    }
    return ((p1 + s * d1) - (p2 + t * d2)).norm();
}

// Penetration-like measures (> kPenetrationTol means collision).
double overlap(const Box &A, const Box &B) { return box_box_overlap(A, B); }
double overlap(const Capsule &C, const Box &B) { return C.r - segment_box_dist(B, C.a, C.b); }
double overlap(const Box &B, const Capsule &C) { return overlap(C, B); }
double overlap(const Capsule &A, const Capsule &B) { return A.r + B.r - segment_segment_dist(A.a, A.b, B.a, B.b); }

// A named convex solid.
struct Solid {
    std::string name;
    bool is_box = true;
    Box box;
    Capsule cap;
    Vector3d lo, hi;   // bounds for a quick reject
    void bounds()
    {
        if (is_box) {
            Vector3d e;
            for (int i = 0; i < 3; i++) e(i) = box.R.row(i).cwiseAbs().dot(box.h);
            lo = box.c - e; hi = box.c + e;
        } else {
            lo = cap.a.cwiseMin(cap.b).array() - cap.r;
            hi = cap.a.cwiseMax(cap.b).array() + cap.r;
        }
    }
};

double overlap(const Solid &a, const Solid &b)
{
    for (int i = 0; i < 3; i++)
        if (a.lo(i) > b.hi(i) || b.lo(i) > a.hi(i)) return -1.0;
    if (a.is_box && b.is_box) return overlap(a.box, b.box);
    if (a.is_box) return overlap(a.box, b.cap);
    if (b.is_box) return overlap(a.cap, b.box);
    return overlap(a.cap, b.cap);
}

Solid box_solid(const std::string &name, const Isometry3d &T, const Vector3d &size)
{
    Solid s;
    s.name = name;
    s.is_box = true;
    s.box.c = T.translation();
    s.box.R = T.linear();
    s.box.h = 0.5 * size;
    s.bounds();
    return s;
}

// ---- The world as the checker sees it ---------------------------------------

struct PieceState {
    char name;
    Isometry3d pose;     // world frame
    int k;               // current pose index (-1 while held)
};

struct Checker {
    const scene::Scene &sc;
    const wpf_plan_t &plan;
    double step_rad, step_m;
    bool quiet;

    gripper_params_t grip{};
    Isometry3d T_world_base, T_flange_tcp;
    std::vector<Solid> statics;                 // table + obstacles
    std::map<char, PieceState> pieces;
    std::map<std::pair<char, int>, Isometry3d> declared;  // (piece, k) -> world pose
    std::map<char, int> last_k;
    const ur_model_t *arm = &UR_MODEL_UR5E;     // the plan's robot line
    ur5e_shape_t arm_shapes[UR5E_MAX_SHAPES];
    int num_arm_shapes = 0;

    // the moving state
    double q[6];
    double width = 0.0, rot = 0.0;
    char held = 0;
    bool in_transit = false;          // sampling a joint segment: the held piece keeps kHeldTransitGapM
    double sweep_from = -1.0;         // >= 0: the grip just read runs during the next joint segment, from this width
    Isometry3d T_tcp_piece_at_rot0;   // held piece in the TCP frame, pad rotation 0

    // results
    std::vector<std::string> failures;
    long samples = 0, pair_tests = 0;

    Checker(const scene::Scene &s, const wpf_plan_t &p, double sr, double sm, bool qt)
        : sc(s), plan(p), step_rad(sr), step_m(sm), quiet(qt)
    {
        grip = sc.gripper;
        T_world_base = sc.robot_base;
        T_flange_tcp = pose_pq(plan.tcp_p_m, plan.tcp_q_wxyz);
        statics.push_back(box_solid("table", sc.table.pose, sc.table.size));
        for (const auto &o : sc.obstacles) statics.push_back(box_solid("obstacle " + o.name, o.pose, o.size));
        arm = wpf_plan_model(&plan);
        if (arm != sc.arm)
            fail(std::string("plan: robot ") + arm->name + " but the scene's robot.model is " + sc.arm->name);
        num_arm_shapes = ur_shapes(arm, arm_shapes);
        for (int i = 0; i < UR5E_DOF; i++) q[i] = plan.home_rad[i];
    }

    void fail(const std::string &m)
    {
        if (failures.size() < 50) failures.push_back(m);
    }

    std::string where(int seg) const
    {
        char b[96];
        if (seg < 0) return "plan";
        snprintf(b, sizeof b, "segment %d (%s, line %d)", seg, wpf_seg_kind_name(plan.segments[seg].kind),
                 plan.segments[seg].line);
        return b;
    }

    Isometry3d tcp_world(const double qq[6]) const
    {
        double T[16];
        ur_fk(arm, qq, T);
        return T_world_base * kin::iso_from_rowmajor(T) * T_flange_tcp;
    }

    // grow_m: each cell grown by this on every side (a gap demanded) [m].
    std::vector<Solid> piece_solids(char name, const Isometry3d &pose, const std::string &label,
                                    double grow_m = 0.0) const
    {
        std::vector<Solid> out;
        const part_t *p = &sc.part(name);
        for (int i = 0; i < p->num_cells; i++) {
            Vector3d c(p->cells[i][0], p->cells[i][1], p->cells[i][2]);
            Isometry3d T = pose * Eigen::Translation3d(sc.cube * c);
            out.push_back(box_solid(label, T, Vector3d::Constant(sc.cube + 2 * grow_m)));
        }
        return out;
    }

    Isometry3d held_pose_world(const double qq[6]) const
    {
        return tcp_world(qq) * Eigen::AngleAxisd(rot, Vector3d::UnitY()) * T_tcp_piece_at_rot0;
    }

    // Check one configuration; returns false (and records why) on collision.
    bool check_config(const double qq[6], int seg)
    {
        samples++;
        if (!ur5e_within_limits(qq)) {
            char b[200];
            snprintf(b, sizeof b, "%s: configuration outside the joint limits (%.4f %.4f %.4f %.4f %.4f %.4f)",
                     where(seg).c_str(), qq[0], qq[1], qq[2], qq[3], qq[4], qq[5]);
            fail(b);
            return false;
        }
        // arm
        double frames[UR5E_DOF + 1][16];
        ur_fk_frames(arm, qq, frames);
        std::vector<Solid> arm;
        for (int i = 0; i < num_arm_shapes; i++) {
            const ur5e_shape_t &s = arm_shapes[i];
            Isometry3d T = T_world_base * kin::iso_from_rowmajor(frames[s.link]) * kin::iso_from_rowmajor(s.T_link_shape);
            Solid so;
            so.name = std::string("arm ") + s.name;
            if (s.kind == UR5E_SHAPE_BOX) {
                so = box_solid(so.name, T, Vector3d(s.size_m[0], s.size_m[1], s.size_m[2]));
            } else {
                so.is_box = false;
                so.cap.a = T * Vector3d(0, 0, -0.5 * s.length_m);
                so.cap.b = T * Vector3d(0, 0, 0.5 * s.length_m);
                so.cap.r = s.radius_m;
                so.bounds();
            }
            arm.push_back(so);
        }
        // gripper
        const Isometry3d T_tcp = T_world_base * kin::iso_from_rowmajor(frames[6]) * T_flange_tcp;
        gripper_box_t gb[GRIPPER_NUM_BOXES];
        gripper_boxes(&grip, width, gb);
        static const char *gnames[GRIPPER_NUM_BOXES] = {"palm", "finger -y", "finger +y"};
        std::vector<Solid> hand;
        for (int i = 0; i < GRIPPER_NUM_BOXES; i++)
            hand.push_back(box_solid(gnames[i], T_tcp * kin::iso_from_rowmajor(gb[i].T),
                                     Vector3d(gb[i].size_m[0], gb[i].size_m[1], gb[i].size_m[2])));
        std::vector<Solid> held_cells, held_grown;
        if (held) held_cells = piece_solids(held, held_pose_world(qq), std::string("held piece ") + held);
        if (held && in_transit)   // grown by the gap plus the contact tolerance: a gap below kHeldTransitGapM fails
            held_grown = piece_solids(held, held_pose_world(qq), std::string("held piece ") + held + " (transit gap " +
                                      std::to_string(kHeldTransitGapM * 1e3).substr(0, 3) + " mm)",
                                      kHeldTransitGapM + kPenetrationTol);

        std::vector<Solid> world = statics;
        for (const auto &kv : pieces) {
            if (kv.first == held) continue;
            auto cells = piece_solids(kv.first, kv.second.pose, std::string("piece ") + kv.first);
            world.insert(world.end(), cells.begin(), cells.end());
        }

        auto clash = [&](const Solid &a, const Solid &b) {
            pair_tests++;
            double ov = overlap(a, b);
            if (ov > kPenetrationTol) {
                char buf[256];
                snprintf(buf, sizeof buf, "%s: %s collides with %s (penetration %.2f mm)", where(seg).c_str(),
                         a.name.c_str(), b.name.c_str(), ov * 1e3);
                fail(buf);
                return true;
            }
            return false;
        };
        for (const auto &a : arm)
            for (const auto &w : world)
                if (clash(a, w)) return false;
        for (const auto &h : hand)
            for (const auto &w : world)
                if (clash(h, w)) return false;
        for (const auto &c : held_grown)
            for (size_t k = statics.size(); k < world.size(); k++)   // the pieces (world = statics, then pieces)
                if (clash(c, world[k])) return false;
        for (const auto &c : held_cells) {
            for (const auto &w : world)
                if (clash(c, w)) return false;
            for (const auto &a : arm)
                if (clash(c, a)) return false;
            if (clash(c, hand[0])) return false;   // the palm never touches the piece
        }
        for (int i = 0; i < num_arm_shapes; i++) {
            for (int j = i + 1; j < num_arm_shapes; j++)
                if (ur_shapes_may_collide(this->arm, i, j) && clash(arm[i], arm[j])) return false;
            if (!ur_shape_touches_flange_tool(this->arm, i))
                for (const auto &h : hand)
                    if (clash(arm[i], h)) return false;
        }
        return true;
    }

    // The held piece keeps kHeldTransitGapM from every resting piece at qq.
    bool transit_clear(const double qq[6])
    {
        const auto grown = piece_solids(held, held_pose_world(qq), "held", kHeldTransitGapM + kPenetrationTol);
        for (const auto &kv : pieces) {
            if (kv.first == held) continue;
            for (const auto &w : piece_solids(kv.first, kv.second.pose, "piece"))
                for (const auto &c : grown)
                    if (overlap(c, w) > kPenetrationTol) return false;
        }
        return true;
    }

    bool run_joint_path(const double *from, const double *to, int seg)
    {
        double dmax = 0;
        for (int i = 0; i < 6; i++) dmax = std::max(dmax, std::fabs(to[i] - from[i]));
        int n = std::max(1, (int)std::ceil(dmax / step_rad));
        // a second bound: 1 rad of any joint moves no point of the arm more
        // than ~1.2 m, so also keep TCP-scale motion per step below step_m * 20
        n = std::max(n, (int)std::ceil(dmax * 1.2 / (20 * step_m)));
        double qq[6];
        bool cleared = false;
        for (int s = 1; s <= n; s++) {
            double t = (double)s / n;
            for (int i = 0; i < 6; i++) qq[i] = from[i] + t * (to[i] - from[i]);
            // A transit may begin and end touching (lift top, pre-target of an insertion); once the
            // held piece is clear of the pieces it must stay clear until the end.
            in_transit = held && cleared && s < n;
            const bool free = check_config(qq, seg);
            in_transit = false;
            if (!free) return false;
            if (held && !cleared) cleared = transit_clear(qq);
        }
        return true;
    }

    // Joint segment sg through its waypoints from qs, which follows it
    // (up to the first waypoint that is not free).
    bool run_joint_segment(const wpf_segment_t &sg, int seg, double qs[6])
    {
        for (int w = 0; w < sg.num_waypoints; w++) {
            const double *to = plan.waypoints_rad[sg.first_waypoint + w];
            if (!run_joint_path(qs, to, seg)) return false;
            std::copy(to, to + 6, qs);
        }
        return true;
    }

    // Joint segment sg with the fingers at each width from sweep_from to
    // the grip's (kSweepStepM apart; the final width is the ordinary pass).
    bool run_sweep(const wpf_segment_t &sg, int seg)
    {
        const double w_end = width;
        const int n = (int)std::ceil(std::fabs(w_end - sweep_from) / kSweepStepM);
        bool ok = true;
        for (int k = 0; k < n && ok; k++) {
            width = sweep_from + (w_end - sweep_from) * k / n;
            double qa[6];
            std::copy(q, q + 6, qa);
            ok = run_joint_segment(sg, seg, qa);
            if (!ok) fail(where(seg) + ": the grip before it runs during this joint segment, and at opening " +
                          std::to_string(width).substr(0, 6) + " m the hand collides (above)");
        }
        width = w_end;
        return ok;
    }

    bool run_line(const wpf_segment_t &sg, int seg)
    {
        const Isometry3d A = tcp_world(q);
        double Tt[16];
        wpf_line_target(&sg, Tt);
        const Isometry3d B = T_world_base * kin::iso_from_rowmajor(Tt);
        double dp, dr;
        pose_err(A, B, &dp, &dr);
        int n = std::max(1, (int)std::ceil(std::max(dp / step_m, dr / step_rad)));
        const Eigen::Quaterniond qa(A.linear()), qb(B.linear());
        double qq[6];
        std::copy(q, q + 6, qq);
        for (int s = 1; s <= n; s++) {
            double t = (double)s / n;
            Isometry3d X = Isometry3d::Identity();
            X.linear() = qa.slerp(t, qb).toRotationMatrix();
            X.translation() = (1 - t) * A.translation() + t * B.translation();
            Isometry3d F = T_world_base.inverse() * X * T_flange_tcp.inverse();
            double TF[16], qn[6];
            kin::rowmajor_from_iso(F, TF);
            if (ur_ik_nearest(arm, TF, qq, qn) != 0) {
                fail(where(seg) + ": straight line leaves the reachable workspace");
                return false;
            }
            double jump = 0;
            for (int i = 0; i < 6; i++) jump = std::max(jump, std::fabs(qn[i] - qq[i]));
            if (jump > 0.2) {
                char b[160];
                snprintf(b, sizeof b, "%s: IK branch jump of %.3f rad along the line (singularity?)", where(seg).c_str(), jump);
                fail(b);
                return false;
            }
            std::copy(qn, qn + 6, qq);
            if (!check_config(qq, seg)) return false;
        }
        double jd = 0;
        for (int i = 0; i < 6; i++) jd = std::max(jd, std::fabs(qq[i] - sg.q_target_rad[i]));
        if (jd > 1e-3) {
            char b[160];
            snprintf(b, sizeof b, "%s: line ends %.4f rad away from its declared q", where(seg).c_str(), jd);
            fail(b);
            return false;
        }
        std::copy(sg.q_target_rad, sg.q_target_rad + 6, q);
        return true;
    }

    // A valid parallel grasp (paper 3.1) of piece `name` with the pad frame
    // at T_piece_tcp: TCP axes along cell axes; the fingers' footprint (the
    // finger box projected on the plane orthogonal to the closing axis)
    // covers part of the piece; the pads rest on the outermost faces of the
    // cells inside that footprint (s2, s3), each with a real contact patch;
    // the TCP is midway between them. Returns the opening the pads close to,
    // or a negative value with why set. That the palm clears the piece (s1
    // exposed) is checked by the collision replay.
    double grasp_width(char name, const Isometry3d &T_piece_tcp, std::string *why) const
    {
        const part_t *p = &sc.part(name);
        const Matrix3d R = T_piece_tcp.linear();
        auto axis_of = [&](const Vector3d &v, int *idx, int *sign) {
            for (int i = 0; i < 3; i++)
                if (std::fabs(std::fabs(v(i)) - 1.0) < 1e-6) { *idx = i; *sign = v(i) > 0 ? 1 : -1; return true; }
            return false;
        };
        int za, zs, ya, ys;
        if (!axis_of(R.col(2), &za, &zs) || !axis_of(R.col(1), &ya, &ys)) {
            *why = "TCP axes are not along the piece's cell axes";
            return -1;
        }
        (void)ys;
        const int xa = 3 - za - ya;
        const Vector3d t = T_piece_tcp.translation();
        const double h = 0.5 * sc.cube;
        // finger footprint in piece coordinates along xa and za
        const double fx_lo = t(xa) - 0.5 * grip.finger_width_m, fx_hi = t(xa) + 0.5 * grip.finger_width_m;
        const double z_a = t(za) + zs * (grip.tip_beyond_tcp_m - grip.finger_length_m);
        const double z_b = t(za) + zs * grip.tip_beyond_tcp_m;
        const double fz_lo = std::min(z_a, z_b), fz_hi = std::max(z_a, z_b);
        const double min_patch = (0.2 * sc.cube) * (0.2 * sc.cube);   // [m^2]
        double lo = 1e9, hi = -1e9;
        std::vector<std::pair<double, double>> cells;   // (ya centre, patch area)
        for (int i = 0; i < p->num_cells; i++) {
            const double cx = p->cells[i][xa] * sc.cube, cz = p->cells[i][za] * sc.cube;
            const double ox = std::min(cx + h, fx_hi) - std::max(cx - h, fx_lo);
            const double oz = std::min(cz + h, fz_hi) - std::max(cz - h, fz_lo);
            if (ox <= 1e-9 || oz <= 1e-9) continue;
            const double cy = p->cells[i][ya] * sc.cube;
            lo = std::min(lo, cy - h);
            hi = std::max(hi, cy + h);
            cells.emplace_back(cy, ox * oz);
        }
        if (cells.empty()) { *why = "the fingers' footprint does not cover the piece"; return -1; }
        double patch_lo = 0, patch_hi = 0;
        for (const auto &c : cells) {
            if (std::fabs(c.first - h - lo) < 1e-9) patch_lo += c.second;
            if (std::fabs(c.first + h - hi) < 1e-9) patch_hi += c.second;
        }
        if (patch_lo < min_patch || patch_hi < min_patch) {
            *why = "a pad has no real contact patch on its face";
            return -1;
        }
        if (std::fabs(t(ya) - 0.5 * (lo + hi)) > 1e-6) { *why = "grasp centre is not midway between the pads"; return -1; }
        return hi - lo;
    }

    bool stable_on_table(char name, const Isometry3d &pose, std::string *why) const
    {
        const Matrix3d R = pose.linear();
        // a face down: one piece axis vertical (the yaw about it is free)
        int vertical = 0;
        for (int j = 0; j < 3; j++) {
            double v = std::fabs(R(2, j));
            if (std::fabs(v - 1) < 1e-6) vertical++;
            else if (v > 1e-6) { *why = "no face of the piece is down (no piece axis is vertical)"; return false; }
        }
        if (vertical != 1) { *why = "no face of the piece is down"; return false; }
        Vector3d horiz[2];
        for (int j = 0, n = 0; j < 3; j++)
            if (std::fabs(R(2, j)) < 1e-6) horiz[n++] = R.col(j);
        auto cells = scene::cell_centres(sc.part(name), pose, sc.cube);
        double zmin = 1e9;
        for (auto &c : cells) zmin = std::min(zmin, c.z());
        const double top = sc.table_top_z();
        if (std::fabs(zmin - 0.5 * sc.cube - top) > 1e-4) { *why = "lowest face is not on the table top"; return false; }
        // support polygon: convex hull of the bottom cells' footprints
        std::vector<Eigen::Vector2d> pts;
        for (auto &c : cells)
            if (std::fabs(c.z() - zmin) < 1e-6)
                for (int sx = -1; sx <= 1; sx += 2)
                    for (int sy = -1; sy <= 1; sy += 2) {
                        // corners of the (yawed) bottom face
                        Vector3d corner = c + 0.5 * sc.cube * (sx * horiz[0] + sy * horiz[1]);
                        pts.emplace_back(corner.x(), corner.y());
                    }
        std::sort(pts.begin(), pts.end(), [](auto &a, auto &b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
        std::vector<Eigen::Vector2d> hull;
        auto cross = [](const Eigen::Vector2d &o, const Eigen::Vector2d &a, const Eigen::Vector2d &b) {
            return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
        };
        for (int pass = 0; pass < 2; pass++) {
            size_t base = hull.size();
            for (size_t i = 0; i < pts.size(); i++) {
                const auto &pt = pass == 0 ? pts[i] : pts[pts.size() - 1 - i];
                while (hull.size() >= base + 2 && cross(hull[hull.size() - 2], hull.back(), pt) <= 1e-12) hull.pop_back();
                hull.push_back(pt);
            }
            hull.pop_back();
        }
        Vector3d com = Vector3d::Zero();
        for (auto &c : cells) com += c;
        com /= (double)cells.size();
        const Eigen::Vector2d m(com.x(), com.y());
        for (size_t i = 0; i < hull.size(); i++) {
            const auto &a = hull[i], &b = hull[(i + 1) % hull.size()];
            if (cross(a, b, m) <= 1e-4 * sc.cube * (b - a).norm()) { *why = "centre of mass not strictly inside the support polygon"; return false; }
        }
        return true;
    }

    void run()
    {
        // declared poses
        for (int i = 0; i < plan.num_parts; i++) {
            const wpf_part_pose_t &pp = plan.parts[i];
            Isometry3d W = T_world_base * pose_pq(pp.p_m, pp.q_wxyz);
            declared[{pp.piece, pp.k}] = W;
            last_k[pp.piece] = std::max(last_k.count(pp.piece) ? last_k[pp.piece] : 0, pp.k);
        }
        for (const auto &ps : sc.pieces) {
            double dp, dr;
            auto it0 = declared.find({ps.piece, 0});
            if (it0 == declared.end()) { fail(std::string("piece ") + ps.piece + ": no `part` line for its start (k = 0)"); continue; }
            pose_err(it0->second, ps.start, &dp, &dr);
            if (dp > kPoseTolM || dr > kPoseTolRad) fail(std::string("piece ") + ps.piece + ": declared start differs from the scene's");
            auto itg = declared.find({ps.piece, last_k[ps.piece]});
            pose_err(itg->second, ps.goal, &dp, &dr);
            if (dp > kPoseTolM || dr > kPoseTolRad) fail(std::string("piece ") + ps.piece + ": declared final pose differs from the scene's goal");
            for (int k = 1; k < last_k[ps.piece]; k++) {
                auto itk = declared.find({ps.piece, k});
                if (itk == declared.end()) { fail(std::string("piece ") + ps.piece + ": pose index gap"); continue; }
                std::string why;
                if (!stable_on_table(ps.piece, itk->second, &why))
                    fail(std::string("piece ") + ps.piece + " intermediate pose " + std::to_string(k) + ": " + why);
            }
            pieces[ps.piece] = PieceState{ps.piece, ps.start, 0};
        }
        size_t static_fail = failures.size();
        if (!quiet) printf("# declared poses: %d part lines, %s\n", plan.num_parts, static_fail ? "BAD" : "fine");

        if (!check_config(q, -1)) fail("home configuration is not free");
        for (int si = 0; si < plan.num_segments; si++) {
            const wpf_segment_t &sg = plan.segments[si];
            bool ok = true;
            switch (sg.kind) {
            case WPF_SEG_JOINT:
                if (sweep_from >= 0.0) ok = run_sweep(sg, si);
                sweep_from = -1.0;
                ok = ok && run_joint_segment(sg, si, q);
                break;
            case WPF_SEG_LINE:
                ok = run_line(sg, si);
                break;
            case WPF_SEG_GRIP:
                if (sg.width_m > grip.width_max_m + 1e-9) { fail(where(si) + ": opening beyond the gripper's width_max"); ok = false; break; }
                if (std::fabs(sg.rotation_rad) > grip.rot_limit_rad + 1e-9) { fail(where(si) + ": pad rotation beyond its limit"); ok = false; break; }
                if (held && sg.width_m > held_width + 0.0005) { fail(where(si) + ": gripper opens while holding a piece without a place event"); ok = false; break; }
                {
                    // Closing only moves the fingers inwards, onto the piece
                    // between them (which they squeeze when the command is
                    // below its width): check at the wider of the two openings.
                    const double old_width = width;
                    width = std::max(old_width, sg.width_m);
                    rot = sg.rotation_rad;
                    ok = check_config(q, si);
                    width = sg.width_m;
                    // The executive runs this grip during the next joint
                    // segment (wpf_grip_overlaps): that one is checked at
                    // every width the fingers pass.
                    if (wpf_grip_overlaps(&plan, si, held != 0) && old_width != sg.width_m) sweep_from = old_width;
                }
                break;
            case WPF_SEG_PICK: {
                if (held) { fail(where(si) + ": pick while already holding a piece"); ok = false; break; }
                auto it = pieces.find(sg.piece);
                if (it == pieces.end() || it->second.k != sg.k) { fail(where(si) + ": piece is not at the pose the pick names"); ok = false; break; }
                const Isometry3d T_tcp = tcp_world(q);
                double dp, dr;
                pose_err(it->second.pose, declared[{sg.piece, sg.k}], &dp, &dr);
                const Isometry3d T_piece_tcp = it->second.pose.inverse() * T_tcp *
                                               Eigen::AngleAxisd(rot, Vector3d::UnitY());
                std::string why;
                // at pick the pads' rotation is the current one; the piece is
                // fixed in the pad frame from here on
                double w = grasp_width(sg.piece, T_piece_tcp, &why);
                if (w < 0) { fail(where(si) + ": TCP does not hold the piece by a valid grasp: " + why); ok = false; break; }
                // The close command must lie below the grasp width so the
                // fingers stall on the piece and squeeze it (a command equal
                // to the width builds no grip force), but not absurdly far.
                if (width > w - kSqueezeMinM || width < w - kSqueezeMaxM) {
                    char b[200];
                    snprintf(b, sizeof b, "%s: grip command %.4f m does not close on the %.4f m grasp (must be %.0f to %.0f mm below it)",
                             where(si).c_str(), width, w, kSqueezeMinM * 1e3, kSqueezeMaxM * 1e3);
                    fail(b); ok = false; break;
                }
                held = sg.piece;
                held_width = w;
                T_tcp_piece_at_rot0 = Eigen::AngleAxisd(-rot, Vector3d::UnitY()) * T_tcp.inverse() * it->second.pose;
                it->second.k = -1;
                break;
            }
            case WPF_SEG_PLACE: {
                if (held != sg.piece) { fail(where(si) + ": place of a piece that is not held"); ok = false; break; }
                auto dk = declared.find({sg.piece, sg.k});
                Isometry3d now = held_pose_world(q);
                // The hand opens the plan's release height above the pose;
                // the piece drops onto it (FORMAT.md `release`).
                const Isometry3d drop_from = Eigen::Translation3d(0, 0, plan.release_m) * dk->second;
                double dp, dr;
                pose_err(now, drop_from, &dp, &dr);
                if (dp > kPoseTolM * 10 || dr > kPoseTolRad * 10) {
                    char b[200];
                    snprintf(b, sizeof b, "%s: carried piece is %.3f mm / %.4f rad away from pose %d", where(si).c_str(), dp * 1e3, dr, sg.k);
                    fail(b); ok = false; break;
                }
                pieces[sg.piece].pose = dk->second;
                pieces[sg.piece].k = sg.k;
                held = 0;
                break;
            }
            }
            if (!ok) break;
        }
        if (held) fail(std::string("plan ends holding piece ") + held);
        for (const auto &ps : sc.pieces) {
            const auto &st = pieces[ps.piece];
            double dp, dr;
            pose_err(st.pose, ps.goal, &dp, &dr);
            if (st.k != last_k[ps.piece] || dp > kPoseTolM || dr > kPoseTolRad)
                fail(std::string("piece ") + ps.piece + " does not end at its goal");
        }
    }

    double held_width = 0.0;
};

}  // namespace

int main(int argc, char **argv)
{
    const char *scene_path = nullptr, *plan_path = nullptr;
    double step_rad = M_PI / 180.0, step_m = 0.001;
    bool quiet = false;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--step-rad") && i + 1 < argc) step_rad = atof(argv[++i]);
        else if (!strcmp(argv[i], "--step-m") && i + 1 < argc) step_m = atof(argv[++i]);
        else if (!strcmp(argv[i], "--quiet")) quiet = true;
        else if (!scene_path) scene_path = argv[i];
        else if (!plan_path) plan_path = argv[i];
        else { fprintf(stderr, "usage: plan_check SCENE PLAN [--step-rad R] [--step-m M] [--quiet]\n"); return 2; }
    }
    if (!scene_path || !plan_path || !(step_rad > 0) || !(step_m > 0)) {
        fprintf(stderr, "usage: plan_check SCENE PLAN [--step-rad R] [--step-m M] [--quiet]\n");
        return 2;
    }
    scene::Scene sc;
    try {
        sc = scene::load(scene_path);
    } catch (const std::exception &e) {
        fprintf(stderr, "%s\n", e.what());
        return 2;
    }
    static wpf_plan_t plan;   // large: keep it off the stack
    wpf_error_t err;
    if (wpf_parse_file(plan_path, &plan, &err) != WPF_OK) {
        fprintf(stderr, "%s:%d:%d: %s\n", plan_path, err.line, err.col, err.msg);
        return 2;
    }
    if (wpf_check_kinematics(&plan, &err) != WPF_OK) {
        printf("not ok - %s: %d:%d: %s\n", plan_path, err.line, err.col, err.msg);
        return 1;
    }
    auto ck = std::make_unique<Checker>(sc, plan, step_rad, step_m, quiet);
    ck->run();
    if (ck->failures.empty()) {
        printf("ok - %s: %d segments, %ld configurations, %ld pair tests\n", plan_path, plan.num_segments,
               ck->samples, ck->pair_tests);
        return 0;
    }
    printf("not ok - %s: %s\n", plan_path, ck->failures[0].c_str());
    for (size_t i = 1; i < ck->failures.size(); i++) fprintf(stderr, "  also: %s\n", ck->failures[i].c_str());
    return 1;
}
