// The motion layer's view of the scene at one moment of the assembly and the
// two collision questions it asks (paper 3.3.1, semi-lazy checking):
//   static_ok : self-collision and the static environment (table, obstacles),
//               plus the held piece when one is held -- asked for every new node;
//   full_ok   : everything as it is at that moment (pieces placed so far,
//               pieces still at their start, the piece being handled, the held
//               piece with the hand) -- asked for paths about to be used.
#pragma once

#include "arm.hpp"

#include <cstdint>
#include <string>

namespace plan {

// Which part of a stage (one pick-and-place of one piece) the robot is in.
enum class Phase : uint8_t {
    Reach,  // going to the pick: the stage's piece rests at pose k_from, hand open
    Carry,  // the piece is held (from the pick to the place)
    Leave,  // after the release: the piece rests at pose k_to, hand open
};

struct Moment {
    int stage = 0;              // global stage index (0 .. S-1); S = everything placed
    Phase phase = Phase::Reach;
    int grasp = -1;             // Carry: index into the stage's feasible grasps (Stage::feasible)
    double width_m = 0.0;       // gripper opening [m]
    double pad_rot_rad = 0.0;   // pad rotation [rad]; in Carry it turns the held piece about TCP y
    // Carry through free space (joint transit, pad turn in the air): the held
    // piece keeps kHeldTransitClearance_m from resting pieces; false on the lift and insertion
    // lines, where face contact is the point.
    bool transit = false;
};

// Collision questions for the motion layer. Implementations count nothing;
// the planner counts its own calls.
class World {
public:
    virtual ~World() = default;
    virtual bool static_ok(const Q &q, const Moment &m) = 0;
    virtual bool full_ok(const Q &q, const Moment &m) = 0;
    // Why q is not free at m (diagnostics); "" when free.
    virtual std::string explain(const Q &q, const Moment &m) = 0;
};

}  // namespace plan
