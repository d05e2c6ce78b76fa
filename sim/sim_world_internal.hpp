// What the world's construction (sim_world.cpp), its stepping (sim_step.cpp)
// and its contact handling (sim_contacts.cpp) share beyond sim_world.hpp: the
// monitor body ids of the fixed bodies, the vertical-axis rule, a clamp.
// Private to the sim library.
#pragma once

#include <cmath>

namespace sim {

// Monitor body ids of the fixed robot bodies; the table, the obstacles and the
// pieces follow.
enum {
    ID_BASE = 0,       // link 0, static geoms
    ID_LINK1 = 1,      // .. ID_LINK1 + 5 = link 6
    ID_PALM = 7,
    ID_FINGER0 = 8,    // finger at TCP -y
    ID_FINGER1 = 9,
    ID_PAD0 = 10,
    ID_PAD1 = 11,
    ID_TABLE = 12,
    ID_FIRST_OBSTACLE = 13
};

// The body-frame axis (0, 1, 2) closest to world z, from the third row of
// the body's rotation (world z in body coordinates).
inline int vertical_axis(const double r2[3])
{
    int k = 0;
    for (int a = 1; a < 3; a++)
        if (std::fabs(r2[a]) > std::fabs(r2[k])) k = a;
    return k;
}

inline double clampd(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

}  // namespace sim
