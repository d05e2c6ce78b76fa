// Collision geometry for the planner (and the plan checker): convex shapes,
// exact narrow phase by libccd (GJK/MPR), an AABB broad phase in front of it.
// Owned by the planner's task layer; the motion layer and tests use it.
#pragma once

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

namespace plan {

// One convex primitive in the world (or any common) frame.
struct Shape {
    enum Kind : uint8_t { Box, Capsule };
    Kind kind = Box;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // centre pose
    Eigen::Vector3d half = Eigen::Vector3d::Zero();       // Box: half edges [m]
    double radius = 0.0;                                  // Capsule: radius [m]
    double half_length = 0.0;                             // Capsule: half segment length along local z [m]
    // Minkowski sum with the segment [0, sweep] (world frame): the volume the
    // shape covers while translated by sweep. Zero for a plain shape [m].
    Eigen::Vector3d sweep = Eigen::Vector3d::Zero();
    // Axis-aligned bounds, filled by update_aabb() (broad phase).
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
    void update_aabb();
};

Shape make_box(const Eigen::Isometry3d &T, const Eigen::Vector3d &size);  // full edges
Shape make_capsule(const Eigen::Isometry3d &T, double radius, double length);  // segment length
// The volume s covers while translated by v (world frame), AABB updated.
Shape swept(const Shape &s, const Eigen::Vector3d &v);

// Counters for benchmarks: every call of the narrow phase and of the broad phase.
struct CollisionStats {
    uint64_t broad_tests = 0;     // AABB pair tests
    uint64_t narrow_tests = 0;    // pairs handed to libccd
};
CollisionStats &collision_stats();  // process-wide counters (single-threaded planner)

// true when a and b intersect by more than margin (margin > 0 tolerates
// touching contact; margin < 0 demands clearance). AABB test first.
// Exactly: margin >= 0: both shapes eroded by margin/2 (box half edges and
// capsule radius reduced) still intersect -- for face contacts this is
// "penetration depth > margin"; margin < 0: the shapes grown by |margin|/2
// each (Minkowski sum with a ball) intersect, i.e. distance < |margin|.
// The AABBs must be current (update_aabb / make_* / swept do that).
bool intersects(const Shape &a, const Shape &b, double margin = 1e-6);

// true when any shape of A intersects any shape of B.
bool any_intersects(const std::vector<Shape> &A, const std::vector<Shape> &B, double margin = 1e-6);

// Bounds of a set of shapes (empty set: lo > hi). For group-level culling.
void bounds_of(const std::vector<Shape> &S, Eigen::Vector3d &lo, Eigen::Vector3d &hi);
// AABB overlap with the same margin convention as intersects().
inline bool aabb_overlap(const Eigen::Vector3d &alo, const Eigen::Vector3d &ahi,
                         const Eigen::Vector3d &blo, const Eigen::Vector3d &bhi, double margin)
{
    for (int k = 0; k < 3; k++)
        if (std::min(ahi[k], bhi[k]) - std::max(alo[k], blo[k]) <= margin) return false;
    return true;
}

}  // namespace plan
