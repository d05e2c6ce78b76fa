#include "sim_report.hpp"

#include "io/atomic_file.h"
#include "kin/eigen_rowmajor.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include <unistd.h>

extern "C" {
#include "kin/ur5e_kin.h"
#include "soma/part.h"
}

namespace sim {

using kin::rowmajor_from_iso;

PieceError piece_error(const part_t &part, const Eigen::Isometry3d &final_pose, const Eigen::Isometry3d &goal, double cube)
{
    PieceError e{};
    double A[16], B[16];
    rowmajor_from_iso(final_pose, A);
    rowmajor_from_iso(goal, B);
    kin_pose_error(A, B, &e.position_m, &e.orientation_rad);
    const std::vector<Eigen::Vector3d> cf = scene::cell_centres(part, final_pose, cube);
    const std::vector<Eigen::Vector3d> cg = scene::cell_centres(part, goal, cube);
    e.cells_m = 0;
    for (const auto &a : cf) {
        double best = std::numeric_limits<double>::infinity();
        for (const auto &b : cg) best = std::min(best, (a - b).norm());
        e.cells_m = std::max(e.cells_m, best);
    }
    return e;
}

static std::string esc(const std::string &s)
{
    std::string o;
    for (char c : s) {
        if (c == '"' || c == '\\') {
            o += '\\';
            o += c;
        } else if ((unsigned char)c < 0x20) {
            char b[8];
            snprintf(b, sizeof b, "\\u%04x", (unsigned)(unsigned char)c);
            o += b;
        } else {
            o += c;
        }
    }
    return o;
}

static std::string num(double v)
{
    if (!std::isfinite(v)) return "null";
    char b[40];
    snprintf(b, sizeof b, "%.9g", v);
    return b;
}

static std::string pose_json(const Eigen::Isometry3d &T)
{
    double M[16], q[4];
    rowmajor_from_iso(T, M);
    kin_quat_from_pose(M, q);
    const Eigen::Vector3d p = T.translation();
    return "{\"xyz\": [" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) + "], \"quat_wxyz\": [" + num(q[0]) +
           ", " + num(q[1]) + ", " + num(q[2]) + ", " + num(q[3]) + "]}";
}

std::string report_json(World &w, const ReportInfo &info)
{
    w.monitor().finish();
    const Monitor &m = w.monitor();
    const scene::Scene &sc = w.scene();
    std::string o = "{\n";
    o += "  \"scene\": \"" + esc(sc.path) + "\",\n";
    o += "  \"scene_name\": \"" + esc(sc.name) + "\",\n";
    o += "  \"end_reason\": \"" + esc(info.end_reason) + "\",\n";
    o += "  \"mode\": \"" + esc(info.mode) + "\",\n";
    o += "  \"sim_time_s\": " + num(w.time_s()) + ",\n";
    o += "  \"steps\": " + std::to_string(w.stats().steps) + ",\n";
    o += "  \"step_s\": " + num(w.params().step_s) + ",\n";
    o += "  \"wall_time_s\": " + num(info.wall_time_s) + ",\n";
    o += "  \"real_time_factor\": " + num(info.wall_time_s > 0 ? w.time_s() / info.wall_time_s : 0.0) + ",\n";
    o += "  \"physics_real_time_factor\": " +
         num(info.physics_time_s > 0 ? w.time_s() / info.physics_time_s : 0.0) + ",\n";
    o += "  \"physics_cpu_real_time_factor\": " +
         num(w.stats().step_cpu_s > 0 ? w.time_s() / w.stats().step_cpu_s : 0.0) + ",\n";

    double max_pos = 0, max_rot = 0;
    std::string pieces;
    for (int i = 0; i < w.num_pieces(); i++) {
        const scene::PieceSpec &spec = sc.pieces[(size_t)i];
        const Eigen::Isometry3d T = w.piece_pose(i);
        const PieceError e = piece_error(sc.part(spec.piece), T, spec.goal, sc.cube);
        max_pos = std::max(max_pos, e.position_m);
        max_rot = std::max(max_rot, e.orientation_rad);
        pieces += std::string(i ? ",\n" : "") + "    {\"piece\": \"" + spec.piece + "\", \"final\": " + pose_json(T) +
                  ", \"goal\": " + pose_json(spec.goal) + ", \"position_error_m\": " + num(e.position_m) +
                  ", \"orientation_error_rad\": " + num(e.orientation_rad) +
                  ", \"orientation_error_deg\": " + num(e.orientation_rad * 180.0 / M_PI) +
                  ", \"cells_error_m\": " + num(e.cells_m) + ", \"held_at_end\": " +
                  (m.held_piece() == i ? "true" : "false") + ", \"at_rest\": " + (m.at_rest(i) ? "true" : "false") +
                  "}";
    }
    o += "  \"pieces\": [\n" + pieces + "\n  ],\n";
    o += "  \"max_position_error_m\": " + num(max_pos) + ",\n";
    o += "  \"max_orientation_error_deg\": " + num(max_rot * 180.0 / M_PI) + ",\n";
    o += "  \"unplanned_contacts\": " + std::to_string(m.unplanned_total()) + ",\n";
    o += "  \"unplanned_robot_contacts\": " + std::to_string(m.robot_contacts()) + ",\n";
    o += "  \"unplanned_piece_motions\": " + std::to_string(m.piece_moves()) + ",\n";
    o += "  \"grip_centring_moves\": " + std::to_string(m.grip_centring_moves()) + ",\n";
    // Each release: how hard the held piece pressed on its support (set-down press).
    std::string sds;
    double max_press = 0;
    for (size_t k = 0; k < w.set_downs().size(); k++) {
        const SetDown &d = w.set_downs()[k];
        max_press = std::max(max_press, d.press_n);
        sds += std::string(k ? ",\n" : "") + "    {\"piece\": \"" + sc.pieces[(size_t)d.piece].piece + "\", \"t_s\": " +
               num(d.t_s) + ", \"press_n\": " + num(d.press_n) + ", \"pick_press_n\": " + num(d.pick_press_n) +
               ", \"drop_m\": " + num(d.drop_m) + "}";
    }
    o += "  \"set_downs\": [\n" + sds + (sds.empty() ? "" : "\n") + "  ],\n";
    o += "  \"max_set_down_press_n\": " + num(max_press) + ",\n";
    std::string eps;
    for (size_t k = 0; k < m.episodes().size(); k++) {
        const Episode &e = m.episodes()[k];
        eps += k ? ",\n" : "";
        if (e.kind == Episode::ROBOT_CONTACT) {
            eps += "    {\"kind\": \"robot_contact\", \"t_start_s\": " + num(e.t_start_s) + ", \"t_end_s\": " +
                   num(e.t_end_s) + ", \"bodies\": [\"" + esc(m.name(e.body_a)) + "\", \"" + esc(m.name(e.body_b)) +
                   "\"], \"max_depth_m\": " + num(e.max_depth_m) + "}";
        } else {
            std::string touching;
            for (size_t j = 0; j < e.touching.size(); j++)
                touching += std::string(j ? ", " : "") + "\"" + esc(m.name(e.touching[j])) + "\"";
            eps += "    {\"kind\": \"piece_moved\", \"t_s\": " + num(e.t_start_s) + ", \"bodies\": [\"" +
                   esc(m.name(e.body_a)) + "\"], \"moved_m\": " + num(e.moved_m) + ", \"moved_deg\": " +
                   num(e.moved_rad * 180.0 / M_PI) + ", \"touching\": [" + touching + "]}";
        }
    }
    o += "  \"episodes\": [\n" + eps + (eps.empty() ? "" : "\n") + "  ],\n";
    o += "  \"episodes_not_listed\": " + std::to_string(m.unplanned_total() - (long)m.episodes().size()) + ",\n";
    const WorldStats &st = w.stats();
    o += "  \"physics\": {\"contacts_made\": " + std::to_string(st.contacts_made) +
         ", \"contacts_merged\": " + std::to_string(st.contacts_merged) +
         ", \"contacts_reduced\": " + std::to_string(st.contacts_reduced) +
         ", \"contacts_dropped\": " + std::to_string(st.contacts_dropped) +
         ", \"grip_anchor_slips\": " + std::to_string(st.grip_anchor_slips) +
         ", \"ode_messages\": " + std::to_string(st.ode_messages) + "},\n";
    // A blow-up makes the rest of the report meaningless; it says so first-hand.
    o += "  \"blowup\": " + (st.blown_up ? "{\"t_s\": " + num(st.blowup_time_s) + ", \"what\": \"" +
                                               esc(st.blowup_text) + "\"}"
                                         : std::string("null")) + ",\n";
    std::string ctr;
    for (size_t k = 0; k < info.counters.size(); k++)
        ctr += std::string(k ? ", " : "") + "\"" + esc(info.counters[k].first) +
               "\": " + std::to_string(info.counters[k].second);
    o += "  \"perturbation\": " + (info.perturbation_json.empty() ? std::string("null") : info.perturbation_json) +
         ",\n";
    o += "  \"observation_noise\": " +
         (info.observation_noise_json.empty() ? std::string("null") : info.observation_noise_json) + ",\n";
    o += "  \"counters\": {" + ctr + "}\n";
    o += "}\n";
    return o;
}

std::string write_file_atomic(const std::string &path, const std::string &text)
{
    char msg[ATOMIC_FILE_MSG_LEN];
    if (atomic_file_write_all(path.c_str(), text.data(), text.size(), 0, msg, sizeof msg) != 0) return msg;
    return "";
}

std::string write_report(World &world, const ReportInfo &info, const std::string &path)
{
    return write_file_atomic(path, report_json(world, info));
}

}  // namespace sim
