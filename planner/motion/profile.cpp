#include "profile.hpp"

namespace plan {
namespace prof {

const char *name(Cat c) {
    switch (c) {
    case Rest: return "rest";
    case Collision: return "collision";
    case Kinematics: return "ik";
    case NearestNeighbour: return "nn";
    case Shortcut: return "shortcut";
    case Task: return "task";
    case kCats: break;
    }
    return "?";
}

Profile &profile() {
    static Profile p;
    return p;
}

void start() {
    Profile &p = profile();
    p = Profile{};
    p.enabled = true;
    p.since = Clock::now();
}

void flush() {
    Profile &p = profile();
    if (!p.enabled) return;
    const Clock::time_point t = Clock::now();
    p.s[p.cur] += std::chrono::duration<double>(t - p.since).count();
    p.since = t;
}

}  // namespace prof
}  // namespace plan
