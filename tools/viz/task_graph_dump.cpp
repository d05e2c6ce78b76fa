// task_graph_dump: the planner task layer's orientation graphs as JSON, for
// tools/viz/orientation_graph.py. Uses the planner's own code (build_task,
// orientation_graph); nothing is recomputed here.
//   task_graph_dump SCENE [--seed N] [--no-pad-rotation] -o FILE.json
// Per piece: the stable orientation families (piece-frame down direction,
// index 0..5 = +x -x +y -y +z -z), the family-to-family edges (kind 0 plain,
// 1 needs a pad rotation) of the graph on a bare table (paper 3.2), the
// poses build_task chose (start, intermediates, goal) with their families,
// and the stages with their feasible grasp counts.
// Exit 0, 2 bad input (scene error on stderr), 3 the task layer found no way.
// Written atomically (common/io/atomic_file.h).
#include "planner/task_detail.hpp"

#include "io/atomic_file.h"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

using namespace plan;

namespace {

void usage() { std::fprintf(stderr, "usage: task_graph_dump SCENE [--seed N] [--no-pad-rotation] -o FILE.json\n"); }

const char *kDirName[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};

std::string num(double v)
{
    char b[40];
    std::snprintf(b, sizeof b, "%.9g", std::abs(v) < 1e-12 ? 0.0 : v);
    return b;
}

std::string pose_json(const Eigen::Isometry3d &T)
{
    Eigen::Quaterniond q(T.linear());
    if (q.w() < 0) q.coeffs() = -q.coeffs();
    const Eigen::Vector3d p = T.translation();
    return "{\"xyz\": [" + num(p.x()) + ", " + num(p.y()) + ", " + num(p.z()) + "], \"quat_wxyz\": [" + num(q.w()) + ", " +
           num(q.x()) + ", " + num(q.y()) + ", " + num(q.z()) + "], \"down\": " +
           std::to_string(task_detail::down_dir_of(T)) + "}";
}

}  // namespace

int main(int argc, char **argv)
{
    const char *scene_path = nullptr, *out_path = nullptr;
    TaskOptions opt;
    for (int i = 1; i < argc; i++) {
        if (!std::strcmp(argv[i], "-o") && i + 1 < argc) out_path = argv[++i];
        else if (!std::strcmp(argv[i], "--seed") && i + 1 < argc) {
            char *end = nullptr;
            errno = 0;
            opt.seed = std::strtoull(argv[++i], &end, 10);
            if (errno || !end || *end || argv[i][0] == '-') {
                std::fprintf(stderr, "task_graph_dump: --seed %s: expected an unsigned integer\n", argv[i]);
                return 2;
            }
        } else if (!std::strcmp(argv[i], "--no-pad-rotation")) opt.allow_pad_rotation = false;
        else if (argv[i][0] != '-' && !scene_path) scene_path = argv[i];
        else {
            std::fprintf(stderr, "task_graph_dump: unexpected argument '%s'\n", argv[i]);
            usage();
            return 2;
        }
    }
    if (!scene_path || !out_path) {
        usage();
        return 2;
    }
    scene::Scene sc;
    try {
        sc = scene::load(scene_path);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
    }
    AssemblyTask task;
    try {
        task = build_task(sc, opt);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "task_graph_dump: %s: %s\n", scene_path, e.what());
        return 3;
    }

    const RobotModel rm(sc);
    const std::vector<Shape> wrist = rm.tcp_rigid_arm_shapes();
    std::string js = "{\n  \"scene\": \"" + sc.name + "\",\n  \"cube\": " + num(sc.cube) + ",\n  \"seed\": " +
                     std::to_string(opt.seed) + ",\n  \"allow_pad_rotation\": " + (opt.allow_pad_rotation ? "true" : "false") +
                     ",\n  \"sequence_source\": \"" + task.sequence_source + "\",\n  \"direction_names\": [";
    for (int d = 0; d < 6; d++) js += std::string(d ? ", " : "") + "\"" + kDirName[d] + "\"";
    js += "],\n  \"pieces\": [";
    for (size_t i = 0; i < task.pieces.size(); i++) {
        const PieceTask &pt = task.pieces[i];
        const char c = pt.piece;
        // The same check and rot_ok table the task layer builds (planner/task.cpp
        // Builder::check, rot_ok): hand plus, when enabled, the arm shapes rigid with the TCP.
        task_detail::PoseCheck pc{c, sc.cube, &sc.gripper, &opt, opt.wrist_in_hand_checks ? &wrist : nullptr};
        std::vector<std::array<char, 3>> ro(pt.grasps.size());
        for (size_t k = 0; k < pt.grasps.size(); k++)
            for (int ri = 0; ri < 3; ri++)
                ro[k][ri] = (ri == 0) ? 1
                                      : (opt.allow_pad_rotation && task_detail::rotation_ok(pc, pt.grasps[k], task_detail::kPadRot[ri]));
        const task_detail::OrientationGraph og = task_detail::orientation_graph(pc, pt.grasps, ro);
        js += std::string(i ? "," : "") + "\n    {\"piece\": \"" + std::string(1, c) + "\", \"grasps\": " +
              std::to_string(pt.grasps.size()) + ",\n     \"families\": [";
        for (size_t f = 0; f < og.families.size(); f++) js += std::string(f ? ", " : "") + std::to_string(og.families[f]);
        js += "],\n     \"edges\": [";
        bool first = true;
        for (size_t a = 0; a < og.families.size(); a++)
            for (size_t b = 0; b < og.families.size(); b++)
                if (og.edge[a][b] >= 0) {
                    js += std::string(first ? "" : ", ") + "[" + std::to_string(og.families[a]) + ", " +
                          std::to_string(og.families[b]) + ", " + std::to_string(og.edge[a][b]) + "]";
                    first = false;
                }
        js += "],\n     \"poses\": [";
        for (size_t k = 0; k < pt.poses.size(); k++) js += std::string(k ? ",\n       " : "\n       ") + pose_json(pt.poses[k]);
        js += "],\n     \"stages\": [";
        for (size_t s = 0; s < pt.stages.size(); s++) {
            const Stage &st = pt.stages[s];
            int rot = 0;
            for (const auto &g : st.feasible) rot += g.pad_rotation_rad != 0.0;
            js += std::string(s ? ", " : "") + "{\"k_from\": " + std::to_string(st.k_from) + ", \"k_to\": " +
                  std::to_string(st.k_to) + ", \"feasible\": " + std::to_string(st.feasible.size()) +
                  ", \"feasible_with_pad_rotation\": " + std::to_string(rot) +
                  ", \"to_intermediate\": " + (st.to_intermediate ? "true" : "false") + "}";
        }
        js += "]}";
    }
    js += "\n  ]\n}\n";

    char msg[ATOMIC_FILE_MSG_LEN];
    if (atomic_file_write_all(out_path, js.data(), js.size(), 0, msg, sizeof msg) != 0) {
        std::fprintf(stderr, "task_graph_dump: cannot write %s: %s\n", out_path, msg);
        return 2;
    }
    return 0;
}
