// Development aid: print the task layer's result for a scene file.
//   task_dump SCENE [SEED] [norot]
#include "planner/task/task_detail.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>

using namespace plan;

int main(int argc, char **argv)
{
    if (argc < 2) {
        std::fprintf(stderr, "usage: %s SCENE [SEED] [norot]\n", argv[0]);
        return 2;
    }
    try {
        scene::Scene sc = scene::load(argv[1]);
        TaskOptions opt;
        if (argc > 2) opt.seed = std::strtoull(argv[2], nullptr, 10);
        if (argc > 3 && !std::strcmp(argv[3], "norot")) opt.allow_pad_rotation = false;
        auto t0 = std::chrono::steady_clock::now();
        CollisionStats c0 = collision_stats();
        AssemblyTask t = build_task(sc, opt);
        double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
        std::printf("sequence (%s):", t.sequence_source.c_str());
        for (auto &p : t.pieces) std::printf(" %c", p.piece);
        std::printf("\n");
        for (auto &p : t.pieces) {
            std::printf("piece %c: |G| = %zu, poses %zu, regrasps %d\n", p.piece, p.grasps.size(), p.poses.size(), p.regrasps());
            for (size_t k = 0; k < p.poses.size(); k++) {
                auto x = p.poses[k].translation();
                std::printf("  pose %zu: (%.3f %.3f %.3f) down %d\n", k, x.x(), x.y(), x.z(), task_detail::down_dir_of(p.poses[k]));
            }
            for (auto &s : p.stages) {
                int rot = 0;
                for (auto &g : s.feasible) rot += g.pad_rotation_rad != 0;
                std::printf("  stage %d->%d: |FG| = %zu (%d with pad rotation), dirs %zu%s\n", s.k_from, s.k_to, s.feasible.size(), rot,
                            s.place_directions.size(), s.to_intermediate ? " (intermediate)" : "");
                if (getenv("DUMP_FG"))
                    for (auto &g : s.feasible) {
                        const Grasp &gr = p.grasps[g.grasp];
                        Eigen::Vector3d c = gr.T_piece_tcp.translation() / sc.cube, z = gr.T_piece_tcp.linear().col(2);
                        Eigen::Vector3d zp = g.T_world_tcp_pick.linear().col(2), zq = g.T_world_tcp_place.linear().col(2);
                        std::printf("    g%d at (%.1f %.1f %.1f) z (%g %g %g) w %.3f rot %.2f: pick z (%.2f %.2f %.2f) place z (%.2f %.2f %.2f) tcp (%.3f %.3f %.3f) mask %x\n",
                                    gr.id, c.x(), c.y(), c.z(), z.x(), z.y(), z.z(), gr.width_m, g.pad_rotation_rad, zp.x(), zp.y(), zp.z(), zq.x(), zq.y(), zq.z(),
                                    g.T_world_tcp_place.translation().x(), g.T_world_tcp_place.translation().y(), g.T_world_tcp_place.translation().z(), g.place_dir_mask);
                    }
            }
        }
        CollisionStats c1 = collision_stats();
        std::printf("build_task: %.2f ms, %llu broad, %llu narrow tests\n", ms,
                    (unsigned long long)(c1.broad_tests - c0.broad_tests), (unsigned long long)(c1.narrow_tests - c0.narrow_tests));
    } catch (const std::exception &e) {
        std::fprintf(stderr, "error: %s\n", e.what());
        return 1;
    }
    return 0;
}
