// Plan format v1: C++ writer -> C parser round trip, writer file handling,
// parser capacities, file vs buffer parsing, truncation robustness.
#include "kin/eigen_rowmajor.hpp"
#include "wpf/wpf.h"
#include "wpf/wpf_writer.hpp"

extern "C" {
#include "../tap.h"
}

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#ifndef N_RANDOM_PLANS
#define N_RANDOM_PLANS 300
#endif

namespace {

wpf_plan_t g_plan, g_plan2;   // large: static storage
std::mt19937_64 rng(20261214);

double uni(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); }
int uni_int(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng); }

wpf::Joints random_q()
{
    wpf::Joints q;
    for (int j = 0; j < 6; j++) q[j] = uni(UR5E_JOINT_MIN_RAD[j], UR5E_JOINT_MAX_RAD[j]);
    return q;
}

Eigen::Isometry3d random_pose(double scale)
{
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    Eigen::Quaterniond q(uni(-1, 1), uni(-1, 1), uni(-1, 1), uni(-1, 1));
    if (uni(0, 1) < 0.2) q = Eigen::Quaterniond(0, uni(-1, 1), uni(-1, 1), 0);   // qw = 0 edge case
    if (q.norm() < 1e-3) q = Eigen::Quaterniond::Identity();
    T.linear() = q.normalized().toRotationMatrix();
    if (uni(0, 1) < 0.3) {   // multiples of 90 degrees: tied components such as (0.7071, 0, 0, 0.7071)
        T.linear() = (Eigen::AngleAxisd(M_PI / 2 * uni_int(-2, 2), Eigen::Vector3d::UnitZ()) *
                      Eigen::AngleAxisd(M_PI / 2 * uni_int(-2, 2), Eigen::Vector3d::UnitY()) *
                      Eigen::AngleAxisd(M_PI / 2 * uni_int(-2, 2), Eigen::Vector3d::UnitX()))
                         .toRotationMatrix();
    }
    T.translation() = Eigen::Vector3d(uni(-scale, scale), uni(-scale, scale), uni(-scale, scale));
    return T;
}

Eigen::Isometry3d iso_from(const double p[3], const double q[4]) { return wpf::pose_from(p, q); }

Eigen::Isometry3d fk_tcp(const wpf::Joints &q, const Eigen::Isometry3d &tcp)
{
    double T[16];
    ur5e_fk(q.data(), T);
    return kin::iso_from_rowmajor(T) * tcp;
}

wpf::Plan random_plan()
{
    wpf::Plan p;
    p.scene = uni(0, 1) < 0.5 ? "formation" + std::to_string(uni_int(1, 5)) : "";
    p.tcp = random_pose(0.2);
    p.home = random_q();
    const char pieces[] = "VLTZABP";
    std::vector<std::pair<char, int>> poses;   // (piece, count)
    int npieces = uni_int(1, 4);
    for (int i = 0; i < npieces; i++) {
        char piece = pieces[(i * 3 + uni_int(0, 0)) % 7];
        int n = uni_int(1, 3);
        poses.push_back({piece, n});
        for (int k = 0; k < n; k++) {
            wpf::PartPose pp;
            pp.piece = piece;
            pp.k = k;
            pp.pose = random_pose(0.8);
            p.parts.push_back(pp);
        }
    }
    char held = 0;
    int nseg = uni_int(0, 25);
    for (int i = 0; i < nseg; i++) {
        wpf::Segment s;
        int kind = uni_int(0, 3);
        if (kind == 0) {
            s.kind = wpf::Segment::Joint;
            int n = uni_int(1, 6);
            for (int k = 0; k < n; k++) s.q.push_back(random_q());
        } else if (kind == 1) {
            s.kind = wpf::Segment::Line;
            s.speed_m_s = uni(1e-3, WPF_LINE_SPEED_MAX_M_S);
            s.q.push_back(random_q());
            s.to = fk_tcp(s.q[0], p.tcp);
        } else if (kind == 2) {
            s.kind = wpf::Segment::Grip;
            s.width_m = uni(0, WPF_GRIP_WIDTH_MAX_M);
            s.rotation_rad = uni(-WPF_GRIP_ROT_MAX_RAD, WPF_GRIP_ROT_MAX_RAD);
        } else {
            const auto &pc = poses[uni_int(0, (int)poses.size() - 1)];
            if (held == 0) {
                s.kind = wpf::Segment::Pick;
                s.piece = pc.first;
                s.k = uni_int(0, pc.second - 1);
                held = pc.first;
            } else {
                s.kind = wpf::Segment::Place;
                s.piece = held;
                int n = 0;
                for (const auto &x : poses)
                    if (x.first == held) n = x.second;
                s.k = uni_int(0, n - 1);
                held = 0;
            }
        }
        p.segments.push_back(s);
    }
    return p;
}

wpf::Plan from_parsed(const wpf_plan_t &pl)
{
    wpf::Plan p;
    p.robot = pl.robot;
    p.scene = pl.scene;
    p.tcp = iso_from(pl.tcp_p_m, pl.tcp_q_wxyz);
    for (int j = 0; j < 6; j++) p.home[j] = pl.home_rad[j];
    for (int i = 0; i < pl.num_parts; i++) {
        wpf::PartPose pp;
        pp.piece = pl.parts[i].piece;
        pp.k = pl.parts[i].k;
        pp.pose = iso_from(pl.parts[i].p_m, pl.parts[i].q_wxyz);
        p.parts.push_back(pp);
    }
    for (int i = 0; i < pl.num_segments; i++) {
        const wpf_segment_t &s = pl.segments[i];
        wpf::Segment o;
        switch (s.kind) {
        case WPF_SEG_JOINT:
            o.kind = wpf::Segment::Joint;
            for (int w = 0; w < s.num_waypoints; w++) {
                wpf::Joints q;
                for (int j = 0; j < 6; j++) q[j] = pl.waypoints_rad[s.first_waypoint + w][j];
                o.q.push_back(q);
            }
            break;
        case WPF_SEG_LINE: {
            o.kind = wpf::Segment::Line;
            o.speed_m_s = s.speed_m_s;
            o.to = iso_from(s.to_p_m, s.to_q_wxyz);
            wpf::Joints q;
            for (int j = 0; j < 6; j++) q[j] = s.q_target_rad[j];
            o.q.push_back(q);
            break;
        }
        case WPF_SEG_GRIP:
            o.kind = wpf::Segment::Grip;
            o.width_m = s.width_m;
            o.rotation_rad = s.rotation_rad;
            break;
        case WPF_SEG_PICK:
        case WPF_SEG_PLACE:
            o.kind = s.kind == WPF_SEG_PICK ? wpf::Segment::Pick : wpf::Segment::Place;
            o.piece = s.piece;
            o.k = s.k;
            break;
        }
        p.segments.push_back(o);
    }
    return p;
}

// Relative formatting precision of %.12g, with the writer's 1e-12 zero snap.
bool close_num(double a, double b) { return std::fabs(a - b) <= 1e-12 + 1e-11 * std::fabs(b); }

bool close_pose(const Eigen::Isometry3d &a, const Eigen::Isometry3d &b, std::string *why)
{
    double dp = (a.translation() - b.translation()).norm();
    double dr = Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle();
    if (dp > 1e-11 || dr > 1e-10) {
        std::ostringstream os;
        os << "pose differs by " << dp << " m, " << dr << " rad";
        *why = os.str();
        return false;
    }
    return true;
}

bool same_values(const wpf::Plan &a, const wpf::Plan &b, std::string *why)
{
    auto joints_close = [&](const wpf::Joints &x, const wpf::Joints &y) {
        for (int j = 0; j < 6; j++)
            if (!close_num(x[j], y[j])) {
                *why = "joint value " + std::to_string(x[j]) + " vs " + std::to_string(y[j]);
                return false;
            }
        return true;
    };
    if (a.scene != b.scene || a.robot != b.robot) return *why = "scene/robot", false;
    if (!close_pose(a.tcp, b.tcp, why) || !joints_close(a.home, b.home)) return false;
    if (a.parts.size() != b.parts.size()) return *why = "part count", false;
    for (size_t i = 0; i < a.parts.size(); i++) {
        if (a.parts[i].piece != b.parts[i].piece || a.parts[i].k != b.parts[i].k) return *why = "part id", false;
        if (!close_pose(a.parts[i].pose, b.parts[i].pose, why)) return false;
    }
    if (a.segments.size() != b.segments.size()) return *why = "segment count", false;
    for (size_t i = 0; i < a.segments.size(); i++) {
        const wpf::Segment &x = a.segments[i], &y = b.segments[i];
        if (x.kind != y.kind) return *why = "segment kind", false;
        if (x.q.size() != y.q.size()) return *why = "waypoint count", false;
        for (size_t k = 0; k < x.q.size(); k++)
            if (!joints_close(x.q[k], y.q[k])) return false;
        if (x.kind == wpf::Segment::Line &&
            (!close_num(x.speed_m_s, y.speed_m_s) || !close_pose(x.to, y.to, why)))
            return *why = "line values: " + *why, false;
        if (x.kind == wpf::Segment::Grip &&
            (!close_num(x.width_m, y.width_m) || !close_num(x.rotation_rad, y.rotation_rad)))
            return *why = "grip values", false;
        if ((x.kind == wpf::Segment::Pick || x.kind == wpf::Segment::Place) && (x.piece != y.piece || x.k != y.k))
            return *why = "event", false;
    }
    return true;
}

std::string read_all(const std::string &path)
{
    std::ifstream f(path, std::ios::binary);
    std::stringstream ss;
    ss << f.rdbuf();
    return ss.str();
}

std::vector<std::string> list_dir(const std::string &dir, const std::string &suffix = "")
{
    std::vector<std::string> out;
    DIR *d = opendir(dir.c_str());
    if (!d) return out;
    while (struct dirent *e = readdir(d)) {
        std::string n = e->d_name;
        if (n == "." || n == "..") continue;
        if (!suffix.empty() && (n.size() < suffix.size() || n.compare(n.size() - suffix.size(), suffix.size(), suffix) != 0))
            continue;
        out.push_back(n);
    }
    closedir(d);
    std::sort(out.begin(), out.end());
    return out;
}

std::string header()
{
    return "wpf 1\nrobot ur5e\ntcp 0 0 0.16 1 0 0 0\nhome 0 -1.5708 1.5708 -1.5708 -1.5708 0\n";
}

}  // namespace

int main()
{
    // 1. Random plans: write -> parse -> values equal; write -> parse -> write identical bytes.
    tap_begin("round trip: random plans, values within %.12g precision, bytes identical");
    int n_lines = 0, n_segments = 0;
    for (int it = 0; it < N_RANDOM_PLANS; it++) {
        wpf::Plan p = random_plan();
        std::string text = wpf::format_plan(p);
        wpf_error_t err;
        int rc = wpf_parse_buffer(text.data(), text.size(), &g_plan, &err);
        if (!CHECK(rc == WPF_OK, "plan %d does not parse: %d:%d: %s", it, err.line, err.col, err.msg)) break;
        rc = wpf_check_kinematics(&g_plan, &err);
        CHECK(rc == WPF_OK, "plan %d kinematics: %d:%d: %s", it, err.line, err.col, err.msg);
        wpf::Plan back = from_parsed(g_plan);
        std::string why;
        CHECK(same_values(p, back, &why), "plan %d values differ: %s", it, why.c_str());
        std::string text2 = wpf::format_plan(back);
        CHECK(text2 == text, "plan %d: write -> parse -> write not byte-identical", it);
        n_segments += g_plan.num_segments;
        n_lines += g_plan.num_lines;
    }
    CHECK(n_segments > 1000, "too few segments exercised (%d)", n_segments);
    tap_end();

    // 2. Quaternion sign convention: a rotation given with qw < 0 is written with qw >= 0.
    tap_begin("writer normalises quaternions with qw >= 0");
    {
        wpf::Plan p;
        Eigen::Quaterniond q(-0.5, 0.5, -0.5, 0.5);   // qw < 0; same rotation as (0.5, -0.5, 0.5, -0.5)
        p.tcp.linear() = q.toRotationMatrix();
        std::string text = wpf::format_plan(p);
        CHECK(text.find("\ntcp 0 0 0 0.5 -0.5 0.5 -0.5\n") != std::string::npos, "got: %s", text.c_str());
        p.tcp.linear() = Eigen::Quaterniond(0, 0, -1, 0).toRotationMatrix();   // qw = 0: first non-zero positive
        text = wpf::format_plan(p);
        CHECK(text.find("\ntcp 0 0 0 0 0 1 0\n") != std::string::npos, "got: %s", text.c_str());
        p.header_comments = {"planner test", ""};
        text = wpf::format_plan(p);
        CHECK(text.rfind("# planner test\n#\nwpf 1\n", 0) == 0, "header comments: %s", text.c_str());
    }
    tap_end();

    // 3. write_plan: atomic file, content equal to format_plan, no temporary left behind.
    char dir_tmpl[] = "/tmp/wpf_test_XXXXXX";
    const char *dir = mkdtemp(dir_tmpl);
    tap_begin("write_plan writes atomically and leaves no temporary file");
    if (CHECK(dir != nullptr, "mkdtemp failed")) {
        std::string path = std::string(dir) + "/plan.wpf";
        wpf::Plan p = random_plan();
        p.header_comments = {"written by test_wpf_roundtrip"};
        try {
            wpf::write_plan(path, p);
        } catch (const std::exception &e) {
            CHECK(false, "write_plan threw: %s", e.what());
        }
        CHECK(read_all(path) == wpf::format_plan(p), "file content differs from format_plan");
        wpf_error_t err;
        CHECK(wpf_parse_file(path.c_str(), &g_plan, &err) == WPF_OK, "parse_file: %d:%d: %s", err.line, err.col,
              err.msg);
        p.header_comments.clear();
        CHECK(wpf::format_plan(from_parsed(g_plan)) == wpf::format_plan(p), "parse_file round trip differs");
        CHECK(list_dir(dir) == std::vector<std::string>{"plan.wpf"}, "unexpected files in %s", dir);

        // A plan the writer refuses (NaN) leaves the existing file untouched.
        std::string before = read_all(path);
        wpf::Plan badp = p;
        badp.home[2] = std::nan("");
        bool threw = false;
        try {
            wpf::write_plan(path, badp);
        } catch (const std::invalid_argument &) {
            threw = true;
        }
        CHECK(threw, "NaN joint not rejected by the writer");
        CHECK(read_all(path) == before, "existing plan changed by a failed write");
        CHECK(list_dir(dir) == std::vector<std::string>{"plan.wpf"}, "temporary left after a failed write");

        // An unwritable location gives a runtime_error naming the path.
        threw = false;
        std::string nodir = std::string(dir) + "/no/such/dir/plan.wpf";
        try {
            wpf::write_plan(nodir, p);
        } catch (const std::runtime_error &e) {
            threw = std::string(e.what()).find("no/such/dir/plan.wpf") != std::string::npos;
        }
        CHECK(threw, "missing directory not reported with its path");
        unlink(path.c_str());
        rmdir(dir);
    }
    tap_end();

    // 4. Capacities: exactly at capacity parses; one more is an error naming the constant.
    struct Cap {
        const char *name;
        int cap;
        std::string (*line)(int i);
        const char *prefix;
        const char *suffix;
    };
    const Cap caps[] = {
        {"WPF_MAX_SEGMENTS", WPF_MAX_SEGMENTS, [](int) { return std::string("grip 0.05 0\n"); }, "", ""},
        {"WPF_MAX_WAYPOINTS", WPF_MAX_WAYPOINTS, [](int) { return std::string("q 0 0 0 0 0 0\n"); }, "joint\n", "end\n"},
        {"WPF_MAX_PART_POSES", WPF_MAX_PART_POSES,
         [](int i) {
             return std::string("part ") + "VLTZABP"[i % 7] + " " + std::to_string(i / 7) + " 0 0 0 1 0 0 0\n";
         },
         "", ""},
    };
    for (const Cap &c : caps) {
        std::string name = std::string("capacity ") + c.name + " enforced with its name";
        tap_begin(name.c_str());
        for (int extra = 0; extra <= 1; extra++) {
            std::string text = header() + c.prefix;
            for (int i = 0; i < c.cap + extra; i++) text += c.line(i);
            text += c.suffix;
            wpf_error_t err;
            int rc = wpf_parse_buffer(text.data(), text.size(), &g_plan, &err);
            if (extra == 0) {
                CHECK(rc == WPF_OK, "at capacity: %d:%d: %s", err.line, err.col, err.msg);
            } else {
                // The failing line is the (cap+1)-th generated one: 4 header lines, the prefix, cap lines before.
                int want_line = 4 + (c.prefix[0] ? 1 : 0) + c.cap + 1;
                CHECK(rc == WPF_ESYNTAX && std::strstr(err.msg, c.name) != nullptr && err.line == want_line &&
                          err.col == 1,
                      "over capacity: rc %d at %d:%d (want %d:1): %s", rc, err.line, err.col, want_line, err.msg);
            }
        }
        tap_end();
    }

    // 5. The bad corpus: file and buffer parsing agree (line, column, message); every file fails.
    tap_begin("bad corpus: parse_file and parse_buffer agree");
    {
        std::vector<std::string> files = list_dir("tests/wpf/bad", ".wpf");
        CHECK(files.size() >= 40, "bad corpus not found (run from the repository root)");
        for (const std::string &f : files) {
            std::string path = "tests/wpf/bad/" + f;
            std::string text = read_all(path);
            wpf_error_t e1, e2;
            int r1 = wpf_parse_file(path.c_str(), &g_plan, &e1);
            if (r1 == WPF_OK) r1 = wpf_check_kinematics(&g_plan, &e1);
            int r2 = wpf_parse_buffer(text.data(), text.size(), &g_plan2, &e2);
            if (r2 == WPF_OK) r2 = wpf_check_kinematics(&g_plan2, &e2);
            CHECK(r1 == r2 && e1.line == e2.line && e1.col == e2.col && std::strcmp(e1.msg, e2.msg) == 0,
                  "%s: file %d:%d '%s' vs buffer %d:%d '%s'", f.c_str(), e1.line, e1.col, e1.msg, e2.line, e2.col,
                  e2.msg);
        }
    }
    tap_end();

    // 6. Every truncation of a good plan either parses or fails with a position inside the text.
    tap_begin("truncated good plan: every prefix parses or errors at a valid position");
    {
        std::string text = read_all("tests/wpf/good/one_piece.wpf");
        CHECK(text.size() > 500, "good plan not found");
        int lines = 1;
        int n_ok = 0;
        for (size_t n = 0; n <= text.size(); n++) {
            if (n > 0 && text[n - 1] == '\n') lines++;
            wpf_error_t err;
            int rc = wpf_parse_buffer(text.data(), n, &g_plan, &err);
            if (rc == WPF_OK) {
                n_ok++;
                continue;
            }
            CHECK(rc == WPF_ESYNTAX && err.line >= 1 && err.line <= lines + 1 && err.col >= 1 && err.msg[0] != '\0',
                  "prefix %zu: rc %d at %d:%d '%s'", n, rc, err.line, err.col, err.msg);
        }
        // Complete plans appear only where a segment has just ended: far fewer than the prefixes.
        CHECK(n_ok >= 1 && n_ok < (int)text.size() / 4, "implausible count of valid prefixes: %d", n_ok);
        wpf_error_t err;
        CHECK(wpf_parse_buffer(text.data(), text.size(), &g_plan, &err) == WPF_OK, "whole plan: %s", err.msg);
    }
    tap_end();

    return tap_done();
}
