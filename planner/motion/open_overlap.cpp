// The opening the executive runs during a transit (issue 15, formation 2
// seed 16): after a retreat, the grip to the next stage's opening is
// overlapped with the joint path to the pick (executive/README.md, "a grip
// followed by a joint transit, with the hand clear"). The path is planned at
// the final opening, but the fingers pass every width between the release
// width and it on the way: there a finger pushed the piece just placed.
// The widths on the way are checked along the whole path; where one touches,
// the opening is waited for where the stage starts instead. The retreat ends
// where that opening is free in place (next_start_ok), and a stage refuses a
// grasp whose opening collides where it starts (AssemblyPlanner::grasp_part).
#include "motion_kit.hpp"

#include <cmath>
#include <cstdio>

namespace plan {

void MotionKit::check_open_overlap(StagePlan &sp, const StagePlan *prev) {
    sp.open_waits = false;
    // A pad turn back ("pads back", a grip) comes before the opening: the
    // executive overlaps only a grip that follows a line, and waits here.
    if (prev && stage(prev->stage).feasible[prev->fg].pad_rotation_rad != 0.0) return;
    sp.open_from_m = prev ? open_width(prev->stage, prev->fg) : gripper_.width_max_m;
    if (sp.to_pick.empty()) return;
    const Moment m_open = reach(sp.stage, sp.fg);
    const double w0 = sp.open_from_m, w1 = m_open.width_m;
    // Widths a finger thickness apart: each finger then moves half its
    // thickness per step, so the boxes checked cover every position between.
    const int n = (int)std::ceil(std::fabs(w1 - w0) / gripper_.finger_thickness_m);
    std::vector<Q> path{sp.start};
    path.insert(path.end(), sp.to_pick.begin(), sp.to_pick.end());
    // k = n is the final opening, which the path was planned and shortcut at.
    for (int k = 0; k < n; ++k) {
        Moment m = m_open;
        m.width_m = w0 + (w1 - w0) * k / n;
        for (size_t i = 1; i < path.size(); ++i) {
            if (!edge_full(path[i - 1], path[i], m)) {
                sp.open_waits = true;
                stats_.openings_waited++;
                if (p_.verbose)
                    std::fprintf(stderr, "  stage %d: the opening from %.4f m waits: at %.4f m edge %zu touches\n",
                                 sp.stage, w0, m.width_m, i);
                return;
            }
        }
    }
}

}  // namespace plan
