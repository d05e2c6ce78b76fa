// Unplanned-contact monitor: pure bookkeeping, no ODE. The World tells it,
// once per step, which bodies touch and how the pieces move; it decides which
// piece the fingers hold and records two kinds of unplanned events:
//
//  ROBOT_CONTACT  a robot body (base, link 1..6, palm, a finger or a pad)
//                 touching the table, an obstacle, or a piece that is not
//                 held. A contact with a piece counts as planned when that
//                 piece is held at some time within hold_grace_s of the
//                 contact episode (fingers reach a piece a few ms before the
//                 grip closes, and leave it just after it opens).
//  PIECE_MOVED    a piece nobody holds moving away from where it had come to
//                 rest (more than moved_pos_m or moved_rot_rad).
//
// One episode per (robot body, other body) pair from first touch until the
// pair has been apart for episode_gap_s. Memory is taken in init().
#pragma once

#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace sim {

enum BodyKind {
    BODY_LINK = 0,   // base (static) and links 1..6
    BODY_PALM,       // gripper palm (geoms on the link 6 body)
    BODY_FINGER,     // finger body (side 0 at TCP -y, side 1 at +y)
    BODY_PAD,        // pad body (side as its finger)
    BODY_TABLE,
    BODY_OBSTACLE,
    BODY_PIECE
};

struct MonitorParams {
    double episode_gap_s = 0.02;        // apart this long ends a contact episode [s]
    double hold_grace_s = 0.2;          // a piece contact within this of a hold is planned [s]
    double rest_lin_m_s = 0.002;        // mean speed below this ... [m/s]
    double rest_ang_rad_s = 0.02;       // ... and mean angular speed below this ... [rad/s]
    double rest_time_s = 0.1;           // ... over this long: the piece has come to rest [s]
                                        // (means over a window, not instantaneous speeds, so
                                        // the solver's um-scale bobbing of a resting piece
                                        // does not hide its rest)
    double moved_pos_m = 0.001;         // a resting piece displaced this far has moved [m]
    double moved_rot_rad = 0.0174533;   // or rotated this far (1 deg) [rad]
    int episode_capacity = 1024;        // episodes stored for the report; more are only counted
};

struct Episode {
    enum Kind { ROBOT_CONTACT, PIECE_MOVED } kind;
    double t_start_s;       // first touch / time the motion was detected [s]
    double t_end_s;         // last touch (ROBOT_CONTACT); = t_start_s for PIECE_MOVED [s]
    int body_a;             // robot body (ROBOT_CONTACT) or the piece (PIECE_MOVED)
    int body_b;             // the other body (ROBOT_CONTACT); -1 for PIECE_MOVED
    double max_depth_m;     // deepest contact of the episode (ROBOT_CONTACT) [m]
    double moved_m;         // displacement from its rest pose (PIECE_MOVED) [m]
    double moved_rad;       // rotation from its rest pose (PIECE_MOVED) [rad]
    std::vector<int> touching;  // bodies touching the piece when detected (PIECE_MOVED)
};

class Monitor {
public:
    Monitor() = default;
    // kinds[i], sides[i] (0/1 for fingers and pads, else -1) and names[i] of
    // every body id; piece_ids lists the piece bodies in scene order.
    void init(const MonitorParams &p, const std::vector<BodyKind> &kinds, const std::vector<int> &sides,
              const std::vector<std::string> &names, const std::vector<int> &piece_ids);

    // Per step: begin, then touch() for each contact, then end_step().
    void begin_step(double t_s);
    void touch(int body_a, int body_b, double depth_m);
    // grip_closing: the gripper is commanded narrower than its width (it squeezes).
    // pose/vel of each piece (index into piece_ids).
    void end_step(bool grip_closing, const std::vector<Eigen::Isometry3d> &piece_pose,
                  const std::vector<Eigen::Vector3d> &piece_lin_vel,
                  const std::vector<Eigen::Vector3d> &piece_ang_vel);
    // Closes every open episode (end of run).
    void finish();

    int held_piece() const { return held_piece_; }          // piece index or -1
    bool touching(int a, int b) const { return touch_[idx(a, b)] != 0; }
    long robot_contacts() const { return n_robot_contacts_; }
    long piece_moves() const { return n_piece_moves_; }
    // Resting pieces the fingers moved while closing on them (the grip centring
    // a piece that lay off; not unplanned, see end_step).
    long grip_centring_moves() const { return n_grip_centring_; }
    long unplanned_total() const { return n_robot_contacts_ + n_piece_moves_; }
    const std::vector<Episode> &episodes() const { return episodes_; }
    const std::string &name(int body) const { return names_[body]; }
    int num_bodies() const { return n_; }
    bool at_rest(int piece) const { return rest_[piece].state == REST; }

private:
    struct PairState {
        bool active = false;   // touching (or apart for less than episode_gap_s)
        bool pending = false;  // ended, waiting hold_grace_s for a hold that would excuse it
        bool planned = false;  // excused by a hold of the piece
        double t_start = 0, t_last = 0, max_depth = 0;
    };
    enum RestState { MOVING, REST, HELD };
    struct PieceRest {
        RestState state = MOVING;
        double window_t = -1;        // start of the current quiet window, -1 when none [s]
        Eigen::Isometry3d window_pose = Eigen::Isometry3d::Identity();  // pose then
        Eigen::Isometry3d rest_pose = Eigen::Isometry3d::Identity();
        bool has_pending = false;    // a move by the fingers alone, waiting hold_grace_s for the hold
        Episode pending{};
    };
    size_t idx(int a, int b) const { return (size_t)a * (size_t)n_ + (size_t)b; }
    void record(const Episode &e);
    void close_pair(int a, int b, PairState &s);

    MonitorParams p_;
    int n_ = 0;
    std::vector<BodyKind> kinds_;
    std::vector<int> sides_;
    std::vector<std::string> names_;
    std::vector<int> piece_ids_;
    std::vector<int> piece_of_body_;      // body id -> piece index or -1
    std::vector<unsigned char> touch_;    // n x n, this step
    std::vector<double> depth_;           // n x n, deepest contact this step [m]
    std::vector<PairState> pairs_;        // n x n, used for robot x non-robot
    std::vector<double> last_held_t_;     // per piece, -inf when never [s]
    std::vector<PieceRest> rest_;
    std::vector<Episode> episodes_;
    int held_piece_ = -1;
    double t_ = 0;
    long n_robot_contacts_ = 0, n_piece_moves_ = 0, n_grip_centring_ = 0;
};

}  // namespace sim
