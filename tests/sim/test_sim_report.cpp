// The exit report: pieces that stay at their starts are reported with the
// errors to their goals computed here independently (quaternion dot product,
// hand-derived settling of the shrunk cells); nothing unplanned happens on
// its own; a link driven into the table and a finger swept into a resting
// piece are counted and listed.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <dirent.h>
#include <unistd.h>

#include "mini_json.hpp"
#include "sim/sim_report.hpp"
#include "sim/sim_world.hpp"
#include "sim_test_drive.hpp"
#include "sim_test_scene.hpp"
#include "tap.h"

static std::string read_all(const std::string &path)
{
    std::ifstream f(path);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

static std::string tmp_dir()
{
    char buf[] = "/tmp/test_sim_report.XXXXXX";
    const char *d = mkdtemp(buf);
    return d ? d : "/tmp";
}

static int count_files(const std::string &dir)
{
    int n = 0;
    if (DIR *d = opendir(dir.c_str())) {
        while (struct dirent *e = readdir(d))
            if (e->d_name[0] != '.') n++;
        closedir(d);
    }
    return n;
}

// Rotation angle between two rotations from unit quaternions: 2 acos |<qa, qb>|.
static double quat_angle(const Eigen::Matrix3d &A, const Eigen::Matrix3d &B)
{
    const Eigen::Quaterniond qa(A), qb(B);
    const double d = std::min(1.0, std::fabs(qa.w() * qb.w() + qa.x() * qb.x() + qa.y() * qb.y() + qa.z() * qb.z()));
    return 2.0 * std::acos(d);
}

static void errors_case()
{
    tap_begin("report: pieces left at their starts, errors to their goals");
    // Starts and goals differ by known translations and rotations.
    const double s1[3] = {0.35, 0.30, 0.015}, r1[3] = {0, 0, 0.4};
    const double g1[3] = {0.45, 0.25, 0.015}, q1[3] = {0, 0, -0.3};        // 0.7 rad about z
    const double s2[3] = {0.55, 0.30, 0.015}, r2[3] = {1.5707963267948966, 0, 0};
    const double g2[3] = {0.60, 0.10, 0.015}, q2[3] = {0, 0, 0};           // 90 deg about x
    const double s3[3] = {0.35, -0.30, 0.015}, r3[3] = {0, 0, 0};
    const double g3[3] = {0.35, -0.30, 0.045}, q3[3] = {3.141592653589793, 0, 0};  // 180 deg
    const std::string pieces = simtest::piece_yaml_rpy('L', s1, r1, g1, q1) + simtest::piece_yaml_rpy('V', s2, r2, g2, q2) +
                               simtest::piece_yaml_rpy('P', s3, r3, g3, q3);
    const scene::Scene sc = simtest::make_scene(pieces);
    sim::WorldParams wp;
    sim::World w(sc, wp, 0.06);
    w.step_n(1000);
    const std::string dir = tmp_dir();
    const std::string path = dir + "/report.json";
    sim::ReportInfo info;
    info.end_reason = "duration";
    info.mode = "none";
    info.wall_time_s = 1.0;
    const std::string err = sim::write_report(w, info, path);
    CHECK(err.empty(), "write_report: %s", err.c_str());
    CHECK(count_files(dir) == 1, "%d files in %s (temp file left behind?)", count_files(dir), dir.c_str());
    minijson::Value r;
    try {
        r = minijson::parse(read_all(path));
    } catch (const std::exception &e) {
        CHECK(false, "report is not JSON: %s", e.what());
        tap_end();
        return;
    }
    const double *starts[3] = {s1, s2, s3}, *srpy[3] = {r1, r2, r3}, *goals[3] = {g1, g2, g3}, *grpy[3] = {q1, q2, q3};
    // Independent expectation: the piece rests where it started (a piece on
    // the table rests at its nominal height, WorldParams::piece_shrink_m).
    const double drop = 0.0;
    double worst_pos = 0, worst_rot = 0;
    CHECK(r["pieces"].arr.size() == 3, "%zu pieces in the report", r["pieces"].arr.size());
    for (size_t i = 0; i < 3 && i < r["pieces"].arr.size(); i++) {
        const minijson::Value &p = r["pieces"][i];
        const Eigen::Vector3d ps(starts[i][0], starts[i][1], starts[i][2] - drop);
        const Eigen::Vector3d pg(goals[i][0], goals[i][1], goals[i][2]);
        const Eigen::Matrix3d Rs = scene::pose_from_xyz_rpy(Eigen::Vector3d::Zero(), Eigen::Vector3d(srpy[i][0], srpy[i][1], srpy[i][2])).linear();
        const Eigen::Matrix3d Rg = scene::pose_from_xyz_rpy(Eigen::Vector3d::Zero(), Eigen::Vector3d(grpy[i][0], grpy[i][1], grpy[i][2])).linear();
        const double pos_expect = (ps - pg).norm();
        const double rot_expect = quat_angle(Rs, Rg);
        const double pos = p["position_error_m"].num, rot = p["orientation_error_rad"].num;
        CHECK(std::fabs(pos - pos_expect) < 2e-5, "piece %zu: position error %.6f, expected %.6f", i, pos, pos_expect);
        CHECK(std::fabs(rot - rot_expect) < 1e-4, "piece %zu: orientation error %.6f, expected %.6f", i, rot, rot_expect);
        CHECK(std::fabs(p["orientation_error_deg"].num - rot * 180 / M_PI) < 1e-6, "piece %zu: deg != rad", i);
        CHECK(p["piece"].str == std::string(1, sc.pieces[i].piece), "piece %zu named %s", i, p["piece"].str.c_str());
        for (int k = 0; k < 3; k++)
            CHECK(std::fabs(p["final"]["xyz"][k].num - ps[k]) < 2e-5, "piece %zu final xyz[%d] %.6f vs %.6f", i, k,
                  p["final"]["xyz"][k].num, ps[k]);
        CHECK(p["at_rest"].b, "piece %zu not at rest", i);
        worst_pos = std::max(worst_pos, std::fabs(pos - pos_expect));
        worst_rot = std::max(worst_rot, std::fabs(rot - rot_expect));
    }
    // The 180 deg case: P turned over about x (P is not symmetric about that axis).
    CHECK(std::fabs(r["pieces"][2]["orientation_error_deg"].num - 180.0) < 0.01, "P: %.4f deg, expected 180",
          r["pieces"][2]["orientation_error_deg"].num);
    CHECK(r["unplanned_contacts"].num == 0, "%g unplanned contacts with nothing moving", r["unplanned_contacts"].num);
    CHECK(r["episodes"].arr.empty(), "%zu episodes listed", r["episodes"].arr.size());
    CHECK(r["end_reason"].str == "duration", "end_reason %s", r["end_reason"].str.c_str());
    CHECK(std::fabs(r["sim_time_s"].num - 1.0) < 1e-9, "sim_time_s %g", r["sim_time_s"].num);
    printf("# report errors match the independent computation to %.2g m and %.2g rad\n", worst_pos, worst_rot);
    unlink(path.c_str());
    rmdir(dir.c_str());
    tap_end();
}

static void link_into_table_case()
{
    tap_begin("report: a link driven into the table is an unplanned contact");
    const scene::Scene sc = simtest::make_scene(simtest::piece_yaml('V', 0.4, 0.4, 0.015, 0, 0.4, 0.4, 0.015, 0));
    sim::World w(sc, sim::WorldParams(), 0.06);
    w.step_n(300);
    CHECK(w.monitor().unplanned_total() == 0, "contacts before the move");
    // Gripper turned up (wrist 1 by pi), then the shoulder forward: the
    // upper arm goes down towards horizontal and the wrist links into the table.
    double q[UR5E_DOF];
    for (int i = 0; i < UR5E_DOF; i++) q[i] = sc.home[i];
    q[3] += M_PI;
    w.set_arm_setpoint(q, nullptr);
    w.step_n(1500);
    CHECK(w.monitor().unplanned_total() == 0, "contacts while turning the wrist");
    q[1] = -0.2;
    const double t_cmd = w.time_s();
    w.set_arm_setpoint(q, nullptr);
    w.step_n(2000);
    const std::string json = sim::report_json(w, sim::ReportInfo());
    minijson::Value r = minijson::parse(json);
    CHECK(r["unplanned_robot_contacts"].num >= 1, "no unplanned robot contact counted");
    CHECK(r["unplanned_contacts"].num == r["unplanned_robot_contacts"].num + r["unplanned_piece_motions"].num,
          "total %g != robot %g + piece %g", r["unplanned_contacts"].num, r["unplanned_robot_contacts"].num,
          r["unplanned_piece_motions"].num);
    CHECK(r["episodes"].arr.size() == (size_t)r["unplanned_contacts"].num, "listed %zu of %g episodes",
          r["episodes"].arr.size(), r["unplanned_contacts"].num);
    int link_table = 0;
    std::string all;
    for (const minijson::Value &e : r["episodes"].arr) {
        if (e["kind"].str != "robot_contact") continue;
        CHECK(e["t_start_s"].num >= t_cmd, "episode at %.3f s before the command", e["t_start_s"].num);
        if (e["bodies"][1].str == "table" && e["bodies"][0].str.compare(0, 4, "link") == 0) link_table++;
        all += " " + e["bodies"][0].str + "/" + e["bodies"][1].str;
    }
    CHECK(link_table >= 1, "no episode of a link with the table:%s", all.c_str());
    printf("# %g unplanned contacts:%s\n", r["unplanned_contacts"].num, all.c_str());
    tap_end();
}

static void sweep_case()
{
    tap_begin("report: a finger swept into a resting piece: contact and piece motion");
    // Open gripper, TCP beside the piece at low height, then a 0.1 m sweep
    // along +y: the finger at +y pushes the piece.
    const Eigen::Vector3d start(-0.18, -0.45, 0.015);
    const Eigen::Vector3d cell = start + Eigen::Vector3d(0.03, 0, 0);
    const Eigen::Vector3d beside = cell + Eigen::Vector3d(0, -0.08, 0.018);
    scene::Scene sc = simtest::scene_with_home('L', start, beside);
    sim::World w(sc, sim::WorldParams(), 0.06);
    simtest::Driver d(w);
    d.hold(0.5);
    CHECK(w.monitor().at_rest(0), "piece not at rest before the sweep");
    const double t0 = w.time_s();
    d.line(simtest::grasp_pose(beside), beside + Eigen::Vector3d(0, 0.1, 0), 1.5);
    d.hold(0.5);
    CHECK(!d.ik_failed, "IK failed");
    const minijson::Value r = minijson::parse(sim::report_json(w, sim::ReportInfo()));
    bool finger_piece = false, moved = false;
    for (const minijson::Value &e : r["episodes"].arr) {
        if (e["kind"].str == "robot_contact" && e["bodies"][1].str == "piece:L" && e["t_start_s"].num > t0)
            finger_piece = true;
        if (e["kind"].str == "piece_moved" && e["bodies"][0].str == "piece:L" && e["t_s"].num > t0) moved = true;
    }
    CHECK(finger_piece, "no robot contact with piece L listed");
    CHECK(moved, "no piece_moved episode for L");
    const double shift = (w.piece_pose(0).translation() - sc.pieces[0].start.translation()).norm();
    CHECK(shift > 1e-3, "the piece moved only %.4f m", shift);
    printf("# sweep: %g unplanned (%g robot, %g piece motions); piece pushed %.4f m\n", r["unplanned_contacts"].num,
           r["unplanned_robot_contacts"].num, r["unplanned_piece_motions"].num, shift);
    tap_end();
}

int main()
{
    errors_case();
    link_into_table_case();
    sweep_case();
    return tap_done();
}
