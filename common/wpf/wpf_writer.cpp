// C++ writer of the plan (waypoint) file format v1 (see FORMAT.md).
// Output is deterministic: numbers as "%.12g" (magnitudes below 1e-12 and
// -0 written as 0), quaternions normalised with qw >= 0 (see quat_text), so
// that write -> parse -> write reproduces the file byte for byte.
#include "wpf/wpf_writer.hpp"

#include <cerrno>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "io/atomic_file.h"
#include "wpf/wpf.h"

namespace wpf {
namespace {

// Below this magnitude a value is noise from rotation round trips; writing it
// as 0 keeps the output stable under write -> parse -> write.
constexpr double kZeroSnap = 1e-12;
// Grid of the written quaternion components (see quat_text).
constexpr double kQuatGrid = 1e-12;

void need_finite(double v, const char *what)
{
    if (!std::isfinite(v)) throw std::invalid_argument(std::string("wpf writer: non-finite ") + what);
}

void num(std::string &out, double v, const char *what)
{
    need_finite(v, what);
    if (std::fabs(v) < kZeroSnap) v = 0.0;   // also turns -0 into 0
    char buf[40];
    std::snprintf(buf, sizeof buf, " %.12g", v);
    out += buf;
}

void joints(std::string &out, const Joints &q)
{
    for (double v : q) num(out, v, "joint value");
}

// Canonical quaternion of a rotation: normalised, qw >= 0 (when qw is 0 the
// first non-zero component is made positive: q and -q are the same rotation).
void canonical_quat(const Eigen::Matrix3d &R, double c[4])
{
    Eigen::Quaterniond q(R);
    double n = q.norm();
    need_finite(n, "quaternion");
    if (n < 1e-9) throw std::invalid_argument("wpf writer: rotation is not a rotation (zero quaternion)");
    double raw[4] = {q.w() / n, q.x() / n, q.y() / n, q.z() / n};
    double sign = 1.0;
    for (int i = 0; i < 4; i++) {
        if (std::fabs(raw[i]) >= 0.5 * kQuatGrid) {
            sign = raw[i] < 0.0 ? -1.0 : 1.0;
            break;
        }
    }
    for (int i = 0; i < 4; i++) c[i] = sign * raw[i];
}

// Written quaternions must survive text -> pose_from -> canonical_quat ->
// text unchanged. A rounded quaternion is not exactly unit, and normalising
// it when read back moves every component by its norm error. So the three
// smaller components are rounded to a grid of 1e-12 and the largest one
// (lowest index among near-ties) is computed from unit norm: the norm error
// is then below 0.5e-12 * |c_big|, it moves a grid-rounded component by less
// than half a grid step, and the big component is recomputed from the same
// rounded values on every write, so write -> parse -> write is byte-identical.
std::string quat_text(const Eigen::Matrix3d &R)
{
    double c[4];
    canonical_quat(R, c);
    int big = 0;
    double cmax = 0.0;
    for (int i = 0; i < 4; i++) cmax = std::max(cmax, std::fabs(c[i]));
    for (int i = 0; i < 4; i++) {
        if (std::fabs(c[i]) >= cmax - 1e-9) {
            big = i;
            break;
        }
    }
    double out[4];
    double sum_sq = 0.0;
    for (int i = 0; i < 4; i++) {
        if (i == big) continue;
        out[i] = (double)std::llround(c[i] / kQuatGrid) * kQuatGrid;
        sum_sq += out[i] * out[i];
    }
    double rest = 1.0 - sum_sq;
    out[big] = std::copysign(std::sqrt(rest > 0.0 ? rest : 0.0), c[big]);
    std::string s;
    for (int i = 0; i < 4; i++) num(s, out[i], "quaternion component");
    return s;
}

// Position [m], then the quaternion w x y z.
void pose(std::string &out, const Eigen::Isometry3d &T)
{
    const Eigen::Vector3d p = T.translation();
    for (int i = 0; i < 3; i++) num(out, p[i], "position");
    out += quat_text(T.linear());
}

void check_word(const std::string &s, const char *what)
{
    if (s.empty()) throw std::invalid_argument(std::string("wpf writer: empty ") + what);
    for (char ch : s) {
        unsigned char c = static_cast<unsigned char>(ch);
        if (c <= 0x20 || c == '#' || c == 0x7f)
            throw std::invalid_argument(std::string("wpf writer: ") + what + " '" + s +
                                        "' contains blanks, '#' or control characters");
    }
}

void piece_index(std::string &out, char piece, int k)
{
    if (!wpf_piece_name_ok(piece))
        throw std::invalid_argument(std::string("wpf writer: unknown piece '") + piece + "'");
    if (k < 0) throw std::invalid_argument("wpf writer: negative pose index");
    out += ' ';
    out += piece;
    out += ' ';
    out += std::to_string(k);
}

}  // namespace

Eigen::Isometry3d pose_from(const double p_m[3], const double q_wxyz[4])
{
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = Eigen::Quaterniond(q_wxyz[0], q_wxyz[1], q_wxyz[2], q_wxyz[3]).normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(p_m[0], p_m[1], p_m[2]);
    return T;
}

std::string format_plan(const Plan &plan)
{
    std::string out;
    for (const std::string &c : plan.header_comments) {
        if (c.find('\n') != std::string::npos || c.find('\r') != std::string::npos)
            throw std::invalid_argument("wpf writer: header comment contains a newline");
        out += c.empty() ? "#\n" : "# " + c + "\n";
    }
    out += "wpf 1\n";
    check_word(plan.robot, "robot");
    out += "robot " + plan.robot + "\n";
    if (!plan.scene.empty()) {
        check_word(plan.scene, "scene name");
        out += "scene " + plan.scene + "\n";
    }
    out += "tcp";
    pose(out, plan.tcp);
    out += "\nhome";
    joints(out, plan.home);
    out += "\n";
    if (plan.tolerance_m >= 0.0 && plan.tolerance_rad >= 0.0) {
        out += "tolerance";
        num(out, plan.tolerance_m, "tolerance");
        num(out, plan.tolerance_rad, "tolerance");
        out += "\n";
    }
    if (plan.release_m >= 0.0) {
        out += "release";
        num(out, plan.release_m, "release");
        out += "\n";
    }
    for (const PartPose &pp : plan.parts) {
        out += "part";
        piece_index(out, pp.piece, pp.k);
        pose(out, pp.pose);
        out += "\n";
    }
    for (const Segment &s : plan.segments) {
        switch (s.kind) {
        case Segment::Joint:
            if (s.q.empty()) throw std::invalid_argument("wpf writer: joint segment without waypoints");
            out += "joint\n";
            for (const Joints &q : s.q) {
                out += "q";
                joints(out, q);
                out += "\n";
            }
            out += "end\n";
            break;
        case Segment::Line:
            if (s.q.size() != 1)
                throw std::invalid_argument("wpf writer: line segment needs exactly one q");
            out += "line";
            num(out, s.speed_m_s, "line speed");
            if (s.contact != Segment::kContactUnset) {
                static const char *const words[4] = {"none", "start", "end", "both"};
                if (s.contact < 0 || s.contact > 3) throw std::invalid_argument("wpf writer: line contact out of range");
                out += "\ncontact ";
                out += words[s.contact];
            }
            out += "\nto";
            pose(out, s.to);
            out += "\nq";
            joints(out, s.q[0]);
            out += "\nend\n";
            break;
        case Segment::Grip:
            out += "grip";
            num(out, s.width_m, "grip width");
            num(out, s.rotation_rad, "grip rotation");
            out += "\n";
            break;
        case Segment::Pick:
        case Segment::Place:
            out += s.kind == Segment::Pick ? "event pick" : "event place";
            piece_index(out, s.piece, s.k);
            out += "\n";
            break;
        default:
            throw std::invalid_argument("wpf writer: unknown segment kind");
        }
    }
    return out;
}

void write_plan(const std::string &path, const Plan &plan)
{
    const std::string text = format_plan(plan);   // throws before any file is touched

    // Durable: the plan is what the executive will run, so the rename is
    // fsync'ed in its directory as well.
    char msg[ATOMIC_FILE_MSG_LEN];
    if (atomic_file_write_all(path.c_str(), text.data(), text.size(), ATOMIC_FILE_SYNC_DIR, msg, sizeof msg) != 0)
        throw std::runtime_error(msg);
}

}  // namespace wpf
