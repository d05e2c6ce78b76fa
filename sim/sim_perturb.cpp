#include "sim_perturb.hpp"

#include <cmath>
#include <cstdio>

namespace sim {

// splitmix64: the same numbers on every platform for a seed (std::
// distributions are not specified bit for bit).
static uint64_t next_u64(uint64_t &s)
{
    uint64_t z = (s += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

static double uniform01(uint64_t &s) { return (double)(next_u64(s) >> 11) * (1.0 / 9007199254740992.0); }

void perturb_starts(scene::Scene &sc, StartPerturbation &p)
{
    uint64_t s = p.seed;
    p.applied.clear();
    for (auto &pc : sc.pieces) {
        const double dir = 2.0 * M_PI * uniform01(s), r = p.max_m * uniform01(s);
        const double yaw = p.max_rad * (2.0 * uniform01(s) - 1.0);
        const double dx = r * std::cos(dir), dy = r * std::sin(dir);
        Eigen::Isometry3d T = pc.start;
        T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * T.linear();
        T.translation() += Eigen::Vector3d(dx, dy, 0.0);
        pc.start = T;
        p.applied.push_back({pc.piece, dx, dy, yaw});
    }
}

std::string perturbation_json(const StartPerturbation &p)
{
    char b[256];
    std::snprintf(b, sizeof b, "{\"seed\": %llu, \"max_mm\": %.9g, \"max_deg\": %.9g, \"pieces\": [",
                  (unsigned long long)p.seed, p.max_m * 1e3, p.max_rad * 180.0 / M_PI);
    std::string o = b;
    for (size_t i = 0; i < p.applied.size(); i++) {
        const auto &a = p.applied[i];
        std::snprintf(b, sizeof b, "%s{\"piece\": \"%c\", \"dx_mm\": %.6f, \"dy_mm\": %.6f, \"dyaw_deg\": %.6f}",
                      i ? ", " : "", a.piece, a.dx_m * 1e3, a.dy_m * 1e3, a.dyaw_rad * 180.0 / M_PI);
        o += b;
    }
    return o + "]}";
}

}  // namespace sim
