// Writes the hand-made plan of the HIL slice: one piece of a scene, lying
// flat at its start and at its goal, taken with one grasp from above at one
// cell (closing across the piece's y), carried and set down. Joint values
// from ur5e_ik_nearest along the way, line targets = FK of their q (the
// executive checks that), the grasp closes below the piece's width so the
// fingers stall on it and squeeze.
// usage: make_one_piece_plan SCENE OUT.wpf [CELL_X]
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "kin/eigen_rowmajor.hpp"
#include "scene/scene.hpp"
#include "wpf/wpf_writer.hpp"

extern "C" {
#include "kin/gripper.h"
#include "kin/ur5e_kin.h"
}

using kin::iso_from_rowmajor;
using kin::rowmajor_from_iso;

struct Ctx {
    Eigen::Isometry3d base, base_inv, T_tcp_flange;
    wpf::Joints q;  // last configuration
    bool ok = true;
};

static const Eigen::Isometry3d &sc_base(const Ctx &c) { return c.base; }

// IK nearest to the last configuration for a TCP pose in the world.
static wpf::Joints ik(Ctx &c, const Eigen::Isometry3d &T_world_tcp, const char *what)
{
    double T[16], q[6];
    rowmajor_from_iso(c.base_inv * T_world_tcp * c.T_tcp_flange, T);
    if (ur5e_ik_nearest(T, c.q.data(), q) != 0) {
        fprintf(stderr, "make_one_piece_plan: no IK solution for %s\n", what);
        c.ok = false;
        return c.q;
    }
    wpf::Joints out;
    for (int i = 0; i < 6; i++) out[i] = q[i];
    c.q = out;
    return out;
}

// For the start of a joint move: among all IK solutions the elbow-up ones
// whose link frames all stay above the table top + margin, nearest (each
// joint unwrapped by 2 pi towards it) to the last configuration.
static wpf::Joints ik_elbow_up(Ctx &c, const Eigen::Isometry3d &T_world_tcp, double table_z, const char *what)
{
    double T[16], sols[UR5E_MAX_IK_SOLUTIONS][6];
    rowmajor_from_iso(c.base_inv * T_world_tcp * c.T_tcp_flange, T);
    const int n = ur5e_ik(T, c.q[0], c.q[5], sols);
    int best = -1;
    double best_d = 1e9;
    wpf::Joints best_q{};
    for (int k = 0; k < n; k++) {
        wpf::Joints q;
        for (int i = 0; i < 6; i++) {
            q[i] = sols[k][i] + 2 * M_PI * std::round((c.q[i] - sols[k][i]) / (2 * M_PI));
            if (q[i] > UR5E_JOINT_MAX_RAD[i]) q[i] -= 2 * M_PI;
            if (q[i] < UR5E_JOINT_MIN_RAD[i]) q[i] += 2 * M_PI;
        }
        if (!ur5e_within_limits(q.data())) continue;
        double f[UR5E_DOF + 1][16];
        ur5e_fk_frames(q.data(), f);
        bool clear = f[2][11] > f[1][11] + 0.1;  // elbow above the shoulder
        for (int i = 1; i <= UR5E_DOF; i++) {
            const Eigen::Vector3d p = (sc_base(c) * Eigen::Vector3d(f[i][3], f[i][7], f[i][11]));
            if (p.z() < table_z + 0.05) clear = false;
        }
        if (!clear) continue;
        double d = 0;
        for (int i = 0; i < 6; i++) d = std::max(d, std::fabs(q[i] - c.q[i]));
        if (d < best_d) {
            best_d = d;
            best = k;
            best_q = q;
        }
    }
    if (best < 0) {
        fprintf(stderr, "make_one_piece_plan: no elbow-up IK solution clear of the table for %s\n", what);
        c.ok = false;
        return c.q;
    }
    c.q = best_q;
    return best_q;
}

static wpf::Segment joint(std::initializer_list<wpf::Joints> qs)
{
    wpf::Segment s;
    s.kind = wpf::Segment::Joint;
    s.q.assign(qs.begin(), qs.end());
    return s;
}

static wpf::Segment line(Ctx &c, const Eigen::Isometry3d &T_world_tcp, double v, const char *what)
{
    wpf::Segment s;
    s.kind = wpf::Segment::Line;
    s.speed_m_s = v;
    const wpf::Joints q = ik(c, T_world_tcp, what);
    s.q.push_back(q);
    // The target as FK of q: consistent to 1e-9 whatever the IK's rounding.
    double F[16];
    ur5e_fk(q.data(), F);
    s.to = iso_from_rowmajor(F) * c.T_tcp_flange.inverse();
    return s;
}

static wpf::Segment grip(double w, double r)
{
    wpf::Segment s;
    s.kind = wpf::Segment::Grip;
    s.width_m = w;
    s.rotation_rad = r;
    return s;
}

static wpf::Segment event(wpf::Segment::Kind k, char piece, int idx)
{
    wpf::Segment s;
    s.kind = k;
    s.piece = piece;
    s.k = idx;
    return s;
}

int main(int argc, char **argv)
{
    if (argc < 3 || argc > 4) {
        fprintf(stderr, "usage: make_one_piece_plan SCENE OUT.wpf [CELL_X]\n");
        return 2;
    }
    scene::Scene sc;
    try {
        sc = scene::load(argv[1]);
    } catch (const std::exception &e) {
        fprintf(stderr, "make_one_piece_plan: %s\n", e.what());
        return 2;
    }
    if (sc.pieces.size() != 1) {
        fprintf(stderr, "make_one_piece_plan: %s: expected exactly one piece, found %zu\n", argv[1], sc.pieces.size());
        return 2;
    }
    const scene::PieceSpec &ps = sc.pieces[0];
    const double cell_x = argc == 4 ? atof(argv[3]) : 1.0;  // grasp cell (cell_x, 0, 0)
    const double approach = 0.05, via_up = 0.15;             // heights above the grasp [m]
    const double squeeze_below = 0.015;                      // close this far below the piece width [m]
    const double open_width = 2 * sc.cube;                   // open to two cells [m]

    double T_ft[16];
    gripper_tcp_in_flange(&sc.gripper, T_ft);
    Ctx c;
    c.base = sc.robot_base;
    c.base_inv = sc.robot_base.inverse();
    c.T_tcp_flange = iso_from_rowmajor(T_ft).inverse();
    for (int i = 0; i < 6; i++) c.q[i] = sc.home[i];

    // Grasp in the piece frame: at the cell centre, TCP z down (piece -z),
    // closing along the piece's y.
    Eigen::Isometry3d G = Eigen::Isometry3d::Identity();
    G.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
    G.translation() = Eigen::Vector3d(cell_x * sc.cube, 0, 0);
    const Eigen::Isometry3d grasp = ps.start * G, place = ps.goal * G;
    const Eigen::Vector3d up(0, 0, 1);
    auto lifted = [&](const Eigen::Isometry3d &T, double h) {
        Eigen::Isometry3d o = T;
        o.translation() += h * up;
        return o;
    };

    wpf::Plan plan;
    plan.scene = sc.name;
    plan.tcp = iso_from_rowmajor(T_ft);
    for (int i = 0; i < 6; i++) plan.home[i] = sc.home[i];
    plan.header_comments = {"hand-made one-piece plan (tests/hil/make_one_piece_plan)",
                            std::string("scene ") + argv[1]};
    wpf::PartPose p0, p1;
    p0.piece = p1.piece = ps.piece;
    p0.k = 0;
    p1.k = 1;
    p0.pose = c.base_inv * ps.start;
    p1.pose = c.base_inv * ps.goal;
    plan.parts = {p0, p1};

    auto &S = plan.segments;
    S.push_back(grip(open_width, 0));
    const double table_z = sc.table_top_z();
    const wpf::Joints q_via1 = ik_elbow_up(c, lifted(grasp, via_up), table_z, "above the start");
    const wpf::Joints q_pre1 = ik(c, lifted(grasp, approach), "pre-grasp");
    S.push_back(joint({q_via1, q_pre1}));
    S.push_back(line(c, grasp, 0.05, "grasp"));
    S.push_back(grip(std::max(0.0, sc.cube - squeeze_below), 0));
    S.push_back(event(wpf::Segment::Pick, ps.piece, 0));
    S.push_back(line(c, lifted(grasp, approach), 0.1, "lift"));
    const wpf::Joints q_via2 = ik_elbow_up(c, lifted(place, via_up), table_z, "above the goal");
    const wpf::Joints q_pre2 = ik(c, lifted(place, approach), "pre-place");
    S.push_back(joint({q_via2, q_pre2}));
    S.push_back(line(c, place, 0.05, "place"));
    S.push_back(event(wpf::Segment::Place, ps.piece, 1));
    S.push_back(grip(open_width, 0));
    S.push_back(line(c, lifted(place, approach), 0.1, "retreat"));
    wpf::Joints home;
    for (int i = 0; i < 6; i++) home[i] = sc.home[i];
    S.push_back(joint({home}));
    if (!c.ok) return 3;
    try {
        wpf::write_plan(argv[2], plan);
    } catch (const std::exception &e) {
        fprintf(stderr, "make_one_piece_plan: %s\n", e.what());
        return 1;
    }
    return 0;
}
