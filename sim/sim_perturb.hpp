// The sim's truth apart from the scene the planner saw (issue 15): every
// piece's start moved on the table by at most max_m and turned about the
// vertical by at most max_rad, seeded (sim --perturb-starts MM DEG --seed N).
// The applied offsets go into the report.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scene/scene.hpp"

namespace sim {

struct StartPerturbation {
    double max_m = 0;          // largest move on the table [m]
    double max_rad = 0;        // largest turn about the vertical [rad]
    uint64_t seed = 1;         // the RNG's seed
    struct Applied {
        char piece;
        double dx_m, dy_m, dyaw_rad;   // world x, y [m]; about world z through the piece origin [rad]
    };
    std::vector<Applied> applied;      // filled by perturb_starts, in scene order
};

// Moves every start of sc (uniform direction, distance uniform in [0, max_m],
// turn uniform in [-max_rad, max_rad]); deterministic in the seed.
void perturb_starts(scene::Scene &sc, StartPerturbation &p);

// The report's "perturbation" member value (JSON object).
std::string perturbation_json(const StartPerturbation &p);

}  // namespace sim
