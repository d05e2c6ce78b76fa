// The scene as it is at each moment of the assembly, for the motion layer's
// collision questions (World), built on the task layer's RobotModel.
//
// At stage s (piece i moving from pose k_from to k_to): pieces before i in
// the assembly order are at their goals, pieces after i at their starts;
// piece i rests at k_from (Reach), is held (Carry) or rests at k_to (Leave).
//
// Margins (collision.hpp convention): the arm keeps 1 mm and the hand 0.5 mm
// of clearance from everything outside the robot, so that a plan checked
// here at fine resolution is also free for a checker that samples other
// points; the held piece may touch (face contact with the table and with
// neighbours in the formation is the point of an insertion) but not
// penetrate by more than 10 um.
#pragma once

#include "moment.hpp"
#include "task/robot_model.hpp"
#include "task/task.hpp"

#include <vector>

namespace plan {

constexpr double kArmMargin = -0.001;   // arm links: clearance demanded [m]
constexpr double kHandMargin = -0.0005; // palm and fingers: clearance demanded [m]
constexpr double kHeldMargin = 1e-5;    // held piece on lift and insertion lines: tolerated penetration [m]
// Held piece in transit (Moment::transit): clearance from the resting pieces
// [m] (table and obstacles: kHeldMargin, they cannot be pushed). Issue 14
// (vr_moved_3006): a transit that carried B with its bottom face level with
// the structure's top (gap 0) dragged V, T and P 25 mm. Below
// TaskOptions::place_lift_m (1 mm), so that a slide-in's pre-target keeps it.
constexpr double kHeldTransitClearance_m = 0.0005;

class StageWorld : public World {
public:
    StageWorld(const scene::Scene &sc, const AssemblyTask &task);

    // Pose tolerance (issue 15): with the hand open (reaching a piece,
    // leaving one) palm, fingers and pads keep clearance_m (> the default
    // -kHandMargin; task.hpp tolerance_clearance_m) from every resting piece.
    void set_open_hand_clearance(double clearance_m) { open_hand_margin_ = -clearance_m; }

    bool static_ok(const Q &q, const Moment &m) override;
    bool full_ok(const Q &q, const Moment &m) override;

    // Why a configuration is not free (for messages and tests); "" when free.
    std::string explain(const Q &q, const Moment &m) override;

    // The piece in the hand at moment m (piece 0 when nothing is held).
    HeldPiece held(const Moment &m) const;
    // The pieces resting in the scene at moment m.
    const ShapeSet &pieces(const Moment &m) const;
    const ShapeSet &statics() const { return static_; }
    const RobotModel &robot() const { return robot_; }

private:
    bool collides(const RobotPose &rp, const ShapeSet &set, double hand_margin, double held_margin, std::string *why);
    static double held_margin(const Moment &m) { return m.transit ? -kHeldTransitClearance_m : kHeldMargin; }
    double hand_margin(const Moment &m) const { return m.phase == Phase::Carry ? kHandMargin : open_hand_margin_; }

    const AssemblyTask &task_;
    RobotModel robot_;
    ShapeSet static_;
    struct StageInfo {
        const PieceTask *piece;
        const Stage *stage;
        const part_t *part;             // its cells (the scene's part set)
        ShapeSet reach, carry, leave;   // resting pieces in each phase
    };
    std::vector<StageInfo> stages_;
    ShapeSet done_;                     // every piece at its goal
    RobotPose rp_;                      // scratch, reused
    double open_hand_margin_ = kHandMargin;  // hand vs resting pieces, Reach and Leave [m]
};

}  // namespace plan
