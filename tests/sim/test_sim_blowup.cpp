// The blow-up detector (WorldParams blowup_*, World::blowup()): a piece in
// free fall trips a lowered speed bound with its real speed, a piece put
// 20 m away, one below the table and a NaN pose trip the default bounds,
// and an ordinary drop onto the table with the default bounds trips
// nothing. Regression: a P resting on one cell at a yaw where ODE's box-box
// test gave no contact with the table's box fell through it (issue 14,
// validate-random scene vr_random_structure_2024).
#include <cmath>
#include <cstdio>
#include <cstring>

#include "sim/sim_world.hpp"
#include "sim_test_scene.hpp"

#include "tap.h"

static scene::Scene one_piece()
{
    return simtest::make_scene(simtest::piece_yaml('L', 0.4, 0.3, 0.015, 0.3, 0.4, 0.3, 0.015, 0.3));
}

static void drop(sim::World &w, double height_m, double t_s)
{
    Eigen::Isometry3d T = w.piece_pose(0);
    T.translation().z() += height_m;
    w.set_piece_pose(0, T);
    while (w.time_s() < t_s && !w.blowup()) w.step();
}

int main()
{
    {
        tap_begin("default bounds: a piece dropped 50 mm onto the table is no blow-up");
        const scene::Scene sc = one_piece();
        sim::WorldParams p;
        sim::World w(sc, p, 0.06);
        drop(w, 0.05, 1.0);
        CHECK(!w.blowup(), "tripped: %s", w.blowup());
        tap_end();
    }
    {
        tap_begin("speed bound: a free fall past 0.5 m/s trips it, at the speed g t reaches it");
        const scene::Scene sc = one_piece();
        sim::WorldParams p;
        p.blowup_speed_m_s = 0.5;
        sim::World w(sc, p, 0.06);
        drop(w, 0.3, 1.0);   // 0.3 m of fall: 2.4 m/s at the table, 0.5 m/s after ~51 ms
        CHECK(w.blowup() && std::strstr(w.blowup(), "piece L speed") && std::strstr(w.blowup(), "bound 0.5 m/s"),
              "%s", w.blowup() ? w.blowup() : "(none)");
        const double t_expect = 0.5 / 9.81;   // free fall from rest, ODE's gravity
        CHECK(std::fabs(w.stats().blowup_time_s - t_expect) < 0.005, "tripped at %.4f s, free fall says %.4f s",
              w.stats().blowup_time_s, t_expect);
        tap_end();
    }
    {
        tap_begin("distance bound: a piece 20 m from the origin trips the default bound");
        const scene::Scene sc = one_piece();
        sim::WorldParams p;
        sim::World w(sc, p, 0.06);
        Eigen::Isometry3d T = w.piece_pose(0);
        T.translation() << 20.0, 0.0, 0.1;
        w.set_piece_pose(0, T);
        w.step();
        CHECK(w.blowup() && std::strstr(w.blowup(), "from the world origin (bound 5 m)"), "%s",
              w.blowup() ? w.blowup() : "(none)");
        tap_end();
    }
    {
        tap_begin("through the table: a piece put 0.1 m under the table's top trips the default bound");
        const scene::Scene sc = one_piece();
        sim::WorldParams p;
        sim::World w(sc, p, 0.06);
        Eigen::Isometry3d T = w.piece_pose(0);
        T.translation().z() -= 0.1;
        w.set_piece_pose(0, T);
        w.step();
        CHECK(w.blowup() && std::strstr(w.blowup(), "piece L went through the table"), "%s",
              w.blowup() ? w.blowup() : "(none)");
        tap_end();
    }
    {
        tap_begin("regression: a P resting on one cell at yaw 2.6725 rad stays on the table");
        // The generated scene as it was (its table, 0.9 x 1.2 x 0.02 m, matters: on
        // the test scenes' table the box-box test found the contacts).
        const scene::Scene sc = scene::load_string(
            "scene: 1\nname: vr_random_structure_2024\ncube: 0.03\nrobot:\n  model: ur5e\n"
            "  home: [0, -1.5708, 1.5708, -1.5708, -1.5708, 0]\n"
            "table: {xyz: [0.45, 0, -0.01], size: [0.9, 1.2, 0.02]}\npieces:\n"
            "  - piece: P\n"
            "    start: {xyz: [0.170435392, -0.288213091, 0.045], rpy: [-1.5707963267948966, 0.0, 2.6724596535897933]}\n"
            "    goal:  {xyz: [0.444757371, 0.141942016, 0.015], rpy: [0.0, 0.0, 2.099982653589793]}\n",
            "vr_random_structure_2024.yaml");
        sim::WorldParams p;
        sim::World w(sc, p, 0.06);
        const double z0 = w.piece_pose(0).translation().z();
        while (w.time_s() < 1.0 && !w.blowup()) w.step();
        const double dz = w.piece_pose(0).translation().z() - z0;
        CHECK(!w.blowup() && std::fabs(dz) < 1e-4, "moved %.6f m in z after 1 s; %s", dz,
              w.blowup() ? w.blowup() : "no blow-up");
        tap_end();
    }
    {
        tap_begin("a NaN pose is a blow-up, never a result");
        const scene::Scene sc = one_piece();
        sim::WorldParams p;
        sim::World w(sc, p, 0.06);
        Eigen::Isometry3d T = w.piece_pose(0);
        T.translation().x() = NAN;
        w.set_piece_pose(0, T);
        w.step();
        CHECK(w.blowup() != nullptr, "not tripped");
        tap_end();
    }
    return tap_done();
}
