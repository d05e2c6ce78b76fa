// Where the planner's wall time goes (issue 5: the share of time in collision
// checking, IK, nearest neighbours, shortcutting and the rest), measured with
// steady_clock around those calls. Off unless enabled (--stats-json), so that
// a plain run pays one predictable branch per scope.
//
// The categories partition the run: a scope opened while another category is
// running is charged to the outer one (a collision check inside shortcutting
// is shortcutting; IK inside the task layer is task), so the times add up to
// the wall time. Collision checks inside shortcutting are timed a second time
// on their own (collision_in_shortcut_s) to give the whole collision cost.
//
// Timing is never read by the planner: it must not influence a choice (the
// plan file is byte-identical for a seed, with or without --stats-json).
#pragma once

#include <chrono>
#include <cstdint>

namespace plan {
namespace prof {

enum Cat : int {
    Rest = 0,          // everything not below (tree bookkeeping, sampling, steering, FK of new nodes, output)
    Collision,         // configuration / edge checks: link poses (FK), broad and narrow phase
    Kinematics,        // analytic IK, DLS stepping, Jacobian conditioning (sigma_min)
    NearestNeighbour,  // NN queries and NN structure updates (add, remove, rebuild)
    Shortcut,          // path shortcutting, its collision checks included
    Task,              // task layer: grasps, orientation graph, sequence, reach check (before planning)
    kCats
};
const char *name(Cat c);

using Clock = std::chrono::steady_clock;

struct Profile {
    bool enabled = false;
    double s[kCats] = {};                // wall time per category [s]
    uint64_t scopes[kCats] = {};         // scopes charged to each category (outermost only)
    double collision_in_shortcut_s = 0;  // collision checks inside shortcutting [s] (part of s[Shortcut])
    Cat cur = Rest;                      // category running now
    Clock::time_point since{};           // when cur started
};
Profile &profile();  // process-wide (the planner is single-threaded)

// Starts the accounting (everything until the next switch is Rest).
void start();
// Charges the time since the last switch to the running category; the
// totals are then current (call before reading profile()).
void flush();

class Scope {
public:
    explicit Scope(Cat c) {
        Profile &p = profile();
        if (!p.enabled) return;
        if (p.cur == Rest) {
            const Clock::time_point t = Clock::now();
            p.s[Rest] += std::chrono::duration<double>(t - p.since).count();
            p.cur = c;
            p.since = t;
            ++p.scopes[c];
            mode_ = Owner;
        } else if (p.cur == Shortcut && c == Collision) {
            t0_ = Clock::now();
            mode_ = NestedCollision;
        }
    }
    ~Scope() {
        if (mode_ == None) return;
        Profile &p = profile();
        const Clock::time_point t = Clock::now();
        if (mode_ == Owner) {
            p.s[p.cur] += std::chrono::duration<double>(t - p.since).count();
            p.cur = Rest;
            p.since = t;
        } else {
            p.collision_in_shortcut_s += std::chrono::duration<double>(t - t0_).count();
        }
    }
    Scope(const Scope &) = delete;
    Scope &operator=(const Scope &) = delete;

private:
    enum Mode { None, Owner, NestedCollision } mode_ = None;
    Clock::time_point t0_{};
};

}  // namespace prof
}  // namespace plan
