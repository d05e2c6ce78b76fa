// sim --perturb-starts (sim_perturb.cpp): the same seed moves the starts the
// same way, another seed differently; every move stays within its bounds on
// the table (distance <= max, |turn| <= max, height and tilt unchanged), and
// the bounds are reached (the draws are not stuck near zero).
#include <cmath>
#include <cstdio>

#include "sim/sim_perturb.hpp"
#include "sim_test_scene.hpp"
#include "tap.h"

int main()
{
    const scene::Scene base = simtest::make_scene(simtest::seven_pieces_yaml(0.3, -0.3));
    tap_begin("perturb_starts: deterministic in the seed, bounded on the table");
    sim::StartPerturbation a, b, c;
    a.max_m = b.max_m = c.max_m = 2e-3;
    a.max_rad = b.max_rad = c.max_rad = 2.0 * M_PI / 180.0;
    a.seed = b.seed = 11;
    c.seed = 12;
    scene::Scene sa = base, sb = base, scn = base;
    sim::perturb_starts(sa, a);
    sim::perturb_starts(sb, b);
    sim::perturb_starts(scn, c);
    CHECK(a.applied.size() == base.pieces.size(), "%zu offsets for %zu pieces", a.applied.size(), base.pieces.size());
    bool same = true, differs = false;
    for (size_t i = 0; i < a.applied.size(); i++) {
        same &= a.applied[i].dx_m == b.applied[i].dx_m && a.applied[i].dyaw_rad == b.applied[i].dyaw_rad;
        differs |= a.applied[i].dx_m != c.applied[i].dx_m;
    }
    CHECK(same && sim::perturbation_json(a) == sim::perturbation_json(b), "seed 11 twice gave different offsets");
    CHECK(differs, "seeds 11 and 12 gave the same offsets");
    double max_d = 0, max_yaw = 0, worst_z = 0, worst_tilt = 0;
    for (uint64_t seed = 1; seed <= 200; seed++) {
        sim::StartPerturbation p;
        p.max_m = 2e-3;
        p.max_rad = 2.0 * M_PI / 180.0;
        p.seed = seed;
        scene::Scene s = base;
        sim::perturb_starts(s, p);
        for (size_t i = 0; i < s.pieces.size(); i++) {
            const Eigen::Isometry3d &T0 = base.pieces[i].start, &T1 = s.pieces[i].start;
            const Eigen::Vector3d d = T1.translation() - T0.translation();
            max_d = std::max(max_d, std::hypot(d.x(), d.y()));
            worst_z = std::max(worst_z, std::fabs(d.z()));
            // The turn about the world vertical, measured from the rotation itself.
            const Eigen::Matrix3d R = T1.linear() * T0.linear().transpose();
            max_yaw = std::max(max_yaw, std::fabs(std::atan2(R(1, 0), R(0, 0))));
            worst_tilt = std::max(worst_tilt, std::fabs(R(2, 2) - 1.0));
        }
    }
    CHECK(max_d <= 2e-3 + 1e-12 && max_d > 1.9e-3, "largest move %.6f mm (bound 2, reached within 5 %%)", max_d * 1e3);
    CHECK(max_yaw <= a.max_rad + 1e-12 && max_yaw > 0.95 * a.max_rad, "largest turn %.6f deg", max_yaw * 180 / M_PI);
    CHECK(worst_z < 1e-15 && worst_tilt < 1e-12, "height moved %.3g m, tilt %.3g", worst_z, worst_tilt);
    tap_end();
    return tap_done();
}
