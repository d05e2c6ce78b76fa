// A dropped piece comes to rest on the table and stays put, with and without
// the sleeping of resting pieces (ODE auto-disable); duplicate contacts are
// merged; the four-point contact reduction keeps rest and sliding unchanged.
#include <cmath>
#include <cstdio>

#include "sim/sim_world.hpp"
#include "sim_test_scene.hpp"

#include "tap.h"

static void drop_case(const char *name, bool auto_disable)
{
    tap_begin(name);
    const scene::Scene sc = simtest::make_scene(simtest::piece_yaml('L', 0.4, 0.3, 0.015, 0.3, 0.4, 0.3, 0.015, 0.3));
    sim::WorldParams p;
    p.piece_auto_disable = auto_disable;
    sim::World w(sc, p, 0.06);
    // Lift it 50 mm and tilt it 0.3 rad about its x axis, then let go.
    Eigen::Isometry3d T0 = sc.pieces[0].start;
    T0.translation().z() += 0.05;
    T0.rotate(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
    w.set_piece_pose(0, T0);

    const double v_rest = 1e-3, w_rest = 1e-2;  // [m/s], [rad/s]
    const double t_max = 1.5;                   // must be at rest by then [s]
    double t_rest = -1;
    while (w.time_s() < t_max) {
        w.step();
        const bool slow = w.piece_lin_vel(0).norm() < v_rest && w.piece_ang_vel(0).norm() < w_rest;
        if (slow && t_rest < 0) t_rest = w.time_s();
        if (!slow) t_rest = -1;
    }
    CHECK(t_rest > 0, "piece still moving after %.1f s: |v| %.4g m/s |w| %.4g rad/s", t_max,
          w.piece_lin_vel(0).norm(), w.piece_ang_vel(0).norm());
    const Eigen::Isometry3d T1 = w.piece_pose(0);
    // Then it stays put for 3 s.
    double max_dev = 0, max_rot = 0, max_v = 0;
    while (w.time_s() < t_max + 3.0) {
        w.step();
        const Eigen::Isometry3d T = w.piece_pose(0);
        max_dev = std::max(max_dev, (T.translation() - T1.translation()).norm());
        max_rot = std::max(max_rot, Eigen::AngleAxisd(T1.linear().transpose() * T.linear()).angle());
        max_v = std::max(max_v, w.piece_lin_vel(0).norm());
    }
    CHECK(max_dev < 1e-5, "rest pose drifted by %.3g m over 3 s", max_dev);
    CHECK(max_rot < 1e-4, "rest pose rotated by %.3g rad over 3 s", max_rot);
    CHECK(max_v < v_rest, "speed %.3g m/s while at rest", max_v);
    // Hand-derived rest pose: lying flat (its z axis vertical, as at its
    // goal), at its nominal height: the frame half a cell edge above the
    // table top. (The cells are full height along z, the goal's vertical
    // axis, and the table contact takes the shrink's half back.)
    const double z_expect = simtest::TABLE_TOP_Z + 0.5 * sc.cube;
    const double tilt = std::acos(std::min(1.0, std::fabs(T1.linear()(2, 2))));
    CHECK(std::fabs(T1.translation().z() - z_expect) < 2e-5, "rests at z %.6f, expected %.6f", T1.translation().z(),
          z_expect);
    CHECK(tilt < 1e-3, "rests tilted by %.4g rad", tilt);
    CHECK(w.stats().ode_messages == 0, "%ld ODE messages", w.stats().ode_messages);
    printf("# %s: at rest after %.3f s; drift %.2g m, %.2g rad; max speed %.2g m/s at rest\n", name, t_rest, max_dev,
           max_rot, max_v);
    tap_end();
}

// Full-size cell geoms: adjacent cells of one piece meet the table at
// coincident corner points; those duplicates are merged (and the piece still
// rests without solver complaints), while the default 0.5 mm smaller cells
// never produce any.
static void merge_case()
{
    tap_begin("coincident contacts of full-size cells are merged");
    const scene::Scene sc = simtest::make_scene(simtest::piece_yaml('L', 0.4, 0.3, 0.015, 0.0, 0.4, 0.3, 0.015, 0.0));
    long merged[2] = {0, 0}, made[2] = {0, 0}, msgs[2] = {0, 0};
    double drift[2] = {0, 0};
    for (int k = 0; k < 2; k++) {
        sim::WorldParams p;
        p.piece_shrink_m = k == 0 ? 0.0 : 0.5e-3;
        p.piece_auto_disable = false;  // keep it colliding every step
        sim::World w(sc, p, 0.06);
        w.step_n(500);
        const Eigen::Vector3d p0 = w.piece_pose(0).translation();
        w.step_n(500);
        drift[k] = (w.piece_pose(0).translation() - p0).norm();
        merged[k] = w.stats().contacts_merged;
        made[k] = w.stats().contacts_made;
        msgs[k] = w.stats().ode_messages;
    }
    // The L's cells (0,0) (1,0) (2,0) (0,1) share 3 edges on the table, each
    // with 2 corner points that both boxes report: 6 duplicates per step.
    CHECK(merged[0] >= 6 * 1000 - 10, "full-size cells: %ld merged in 1000 steps, expected about 6 per step", merged[0]);
    CHECK(merged[1] == 0, "shrunk cells: %ld merged, expected none", merged[1]);
    CHECK(made[0] > 0 && made[1] > 0, "no contacts made");
    CHECK(drift[0] < 1e-6 && drift[1] < 1e-6, "resting piece drifted %.3g / %.3g m", drift[0], drift[1]);
    CHECK(msgs[0] == 0 && msgs[1] == 0, "ODE messages %ld / %ld", msgs[0], msgs[1]);
    printf("# full-size cells: %ld of %ld contacts merged away; shrunk: %ld of %ld\n", merged[0], made[0] + merged[0],
           merged[1], made[1] + merged[1]);
    tap_end();
}

// Contact reduction: the L lying flat touches the table with 4 cells x 4
// corners = 16 points; the reduction keeps 4. It must not change how the
// piece rests, nor how it slides: a piece launched at v0 stops after
// v0^2 / (2 mu g) (Coulomb friction, the table's normal force being m g
// however it is spread over the contacts).
static void reduce_case()
{
    tap_begin("a piece lying on four cells: four contacts, same rest and the same slide");
    const scene::Scene sc = simtest::make_scene(simtest::piece_yaml('L', 0.4, 0.3, 0.015, 0.0, 0.4, 0.3, 0.015, 0.0));
    const double v0 = 0.2;   // launch speed along x [m/s]
    double per_step[2] = {0, 0}, z_rest[2] = {0, 0}, slide[2] = {0, 0}, cpu[2] = {0, 0};
    long reduced[2] = {0, 0};
    double mu = 0;
    for (int k = 0; k < 2; k++) {
        sim::WorldParams p;
        p.reduce_contacts = k == 1;
        p.piece_auto_disable = false;  // keep it colliding every step
        mu = p.contact_mu;
        sim::World w(sc, p, 0.06);
        w.step_n(200);
        const long made0 = w.stats().contacts_made;
        const double cpu0 = w.stats().step_cpu_s;
        w.step_n(500);
        per_step[k] = (double)(w.stats().contacts_made - made0) / 500.0;
        cpu[k] = w.stats().step_cpu_s - cpu0;
        z_rest[k] = w.piece_pose(0).translation().z();
        reduced[k] = w.stats().contacts_reduced;
        const Eigen::Vector3d x0 = w.piece_pose(0).translation();
        w.set_piece_velocity(0, Eigen::Vector3d(v0, 0, 0), Eigen::Vector3d::Zero());
        w.step_n(1000);
        slide[k] = (w.piece_pose(0).translation() - x0).x();
        CHECK(w.piece_lin_vel(0).norm() < 1e-3, "%s: still sliding after 1 s at %.3g m/s", k ? "reduced" : "all",
              w.piece_lin_vel(0).norm());
        CHECK(w.stats().ode_messages == 0, "%ld ODE messages", w.stats().ode_messages);
    }
    const double slide_expect = v0 * v0 / (2.0 * mu * 9.81);
    CHECK(std::fabs(per_step[0] - 16.0) < 1e-9, "without reduction %.2f contacts per step, expected 16", per_step[0]);
    CHECK(std::fabs(per_step[1] - 4.0) < 1e-9, "with reduction %.2f contacts per step, expected 4", per_step[1]);
    CHECK(reduced[0] == 0 && reduced[1] > 0, "contacts_reduced %ld / %ld", reduced[0], reduced[1]);
    CHECK(std::fabs(z_rest[1] - z_rest[0]) < 1e-6, "rest height %.7f with reduction, %.7f without", z_rest[1],
          z_rest[0]);
    for (int k = 0; k < 2; k++)
        CHECK(std::fabs(slide[k] - slide_expect) < 0.1 * slide_expect, "%s: slid %.4f mm, expected %.4f mm",
              k ? "reduced" : "all", slide[k] * 1e3, slide_expect * 1e3);
    printf("# contacts per step %.0f -> %.0f; rest z %.7f / %.7f m; slide %.4f / %.4f mm (v0^2/(2 mu g) = %.4f mm); "
           "physics cpu %.1f -> %.1f us/step\n",
           per_step[0], per_step[1], z_rest[0], z_rest[1], slide[0] * 1e3, slide[1] * 1e3, slide_expect * 1e3,
           cpu[0] / 500 * 1e6, cpu[1] / 500 * 1e6);
    tap_end();
}

int main()
{
    drop_case("dropped piece comes to rest (resting pieces sleep)", true);
    drop_case("dropped piece comes to rest (no sleeping)", false);
    merge_case();
    reduce_case();
    return tap_done();
}
