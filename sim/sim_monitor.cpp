#include "sim_monitor.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace sim {

static bool is_robot(BodyKind k) { return k == BODY_LINK || k == BODY_PALM || k == BODY_FINGER || k == BODY_PAD; }

void Monitor::init(const MonitorParams &p, const std::vector<BodyKind> &kinds, const std::vector<int> &sides,
                   const std::vector<std::string> &names, const std::vector<int> &piece_ids)
{
    p_ = p;
    n_ = (int)kinds.size();
    kinds_ = kinds;
    sides_ = sides;
    names_ = names;
    piece_ids_ = piece_ids;
    piece_of_body_.assign((size_t)n_, -1);
    for (size_t i = 0; i < piece_ids.size(); i++) piece_of_body_[(size_t)piece_ids[i]] = (int)i;
    touch_.assign((size_t)n_ * (size_t)n_, 0);
    depth_.assign((size_t)n_ * (size_t)n_, 0.0);
    pairs_.assign((size_t)n_ * (size_t)n_, PairState());
    last_held_t_.assign(piece_ids.size(), -std::numeric_limits<double>::infinity());
    rest_.assign(piece_ids.size(), PieceRest());
    episodes_.clear();
    episodes_.reserve((size_t)std::max(0, p.episode_capacity));
    held_piece_ = -1;
    n_robot_contacts_ = n_piece_moves_ = n_grip_centring_ = 0;
}

void Monitor::begin_step(double t_s)
{
    t_ = t_s;
    std::fill(touch_.begin(), touch_.end(), 0);
    std::fill(depth_.begin(), depth_.end(), 0.0);
}

void Monitor::touch(int a, int b, double depth_m)
{
    if (a < 0 || b < 0 || a >= n_ || b >= n_ || a == b) return;
    touch_[idx(a, b)] = touch_[idx(b, a)] = 1;
    depth_[idx(a, b)] = depth_[idx(b, a)] = std::max(depth_[idx(a, b)], depth_m);
}

void Monitor::record(const Episode &e)
{
    if (e.kind == Episode::ROBOT_CONTACT)
        n_robot_contacts_++;
    else
        n_piece_moves_++;
    if ((int)episodes_.size() < p_.episode_capacity) episodes_.push_back(e);
}

void Monitor::close_pair(int a, int b, PairState &s)
{
    s.active = s.pending = false;
    if (s.planned) return;
    Episode e{};
    e.kind = Episode::ROBOT_CONTACT;
    e.t_start_s = s.t_start;
    e.t_end_s = s.t_last;
    e.body_a = a;
    e.body_b = b;
    e.max_depth_m = s.max_depth;
    e.moved_m = e.moved_rad = 0;
    record(e);
}

void Monitor::end_step(bool grip_closing, const std::vector<Eigen::Isometry3d> &piece_pose,
                       const std::vector<Eigen::Vector3d> &piece_lin_vel,
                       const std::vector<Eigen::Vector3d> &piece_ang_vel)
{
    const int np = (int)piece_ids_.size();
    // 1. Which piece the fingers are closed on: touched from both sides while
    //    the gripper squeezes.
    held_piece_ = -1;
    if (grip_closing) {
        for (int pi = 0; pi < np && held_piece_ < 0; pi++) {
            bool side[2] = {false, false};
            for (int r = 0; r < n_; r++)
                if ((kinds_[r] == BODY_FINGER || kinds_[r] == BODY_PAD) && touch_[idx(r, piece_ids_[pi])])
                    side[sides_[r] & 1] = true;
            if (side[0] && side[1]) held_piece_ = pi;
        }
    }
    if (held_piece_ >= 0) last_held_t_[held_piece_] = t_;

    // 2. Robot-body contact episodes.
    for (int a = 0; a < n_; a++) {
        if (!is_robot(kinds_[a])) continue;
        for (int b = 0; b < n_; b++) {
            if (is_robot(kinds_[b])) continue;
            PairState &s = pairs_[idx(a, b)];
            const int pb = piece_of_body_[b];
            const bool held_now = pb >= 0 && pb == held_piece_;
            if (touch_[idx(a, b)]) {
                if (!s.active && !s.pending) {
                    s = PairState();
                    s.t_start = t_;
                    s.planned = pb >= 0 && last_held_t_[pb] >= t_ - p_.hold_grace_s;
                }
                s.active = true;
                s.pending = false;
                s.t_last = t_;
                s.max_depth = std::max(s.max_depth, depth_[idx(a, b)]);
                if (held_now) s.planned = true;
            } else if (s.active || s.pending) {
                if (held_now) s.planned = true;
                if (s.active && t_ - s.t_last > p_.episode_gap_s) {
                    s.active = false;
                    s.pending = true;
                }
                if (s.pending && (pb < 0 || s.planned || t_ - s.t_last > p_.hold_grace_s))
                    close_pair(a, b, s);
            }
        }
    }

    // 3. Pieces at rest that move without being held.
    for (int pi = 0; pi < np; pi++) {
        PieceRest &r = rest_[pi];
        if (r.has_pending && pi == held_piece_) {  // the fingers moved it on their way to holding it
            r.has_pending = false;
            n_grip_centring_++;
        } else if (r.has_pending && t_ - r.pending.t_start_s > p_.hold_grace_s) {
            r.has_pending = false;
            record(r.pending);
        }
        if (pi == held_piece_) {
            r.state = HELD;
            r.window_t = -1;
            continue;
        }
        if (r.state == HELD) r.state = MOVING;  // just released: let it settle
        (void)piece_lin_vel;
        (void)piece_ang_vel;
        if (r.state == MOVING) {
            // At rest once its pose has stayed within the mean-speed bounds
            // over a whole window.
            if (r.window_t < 0) {
                r.window_t = t_;
                r.window_pose = piece_pose[pi];
                continue;
            }
            const double dp = (piece_pose[pi].translation() - r.window_pose.translation()).norm();
            const double dr = Eigen::AngleAxisd(r.window_pose.linear().transpose() * piece_pose[pi].linear()).angle();
            if (dp > p_.rest_lin_m_s * p_.rest_time_s || dr > p_.rest_ang_rad_s * p_.rest_time_s) {
                r.window_t = t_;
                r.window_pose = piece_pose[pi];
            } else if (t_ - r.window_t >= p_.rest_time_s - 1e-9) {
                r.state = REST;
                r.rest_pose = piece_pose[pi];
            }
            continue;
        }
        // REST: measure the displacement from the rest pose.
        const Eigen::Isometry3d &T0 = r.rest_pose, &T1 = piece_pose[pi];
        const double dp = (T1.translation() - T0.translation()).norm();
        const double dr = Eigen::AngleAxisd(T0.linear().transpose() * T1.linear()).angle();
        if (dp > p_.moved_pos_m || dr > p_.moved_rot_rad) {
            Episode e{};
            e.kind = Episode::PIECE_MOVED;
            e.t_start_s = e.t_end_s = t_;
            e.body_a = piece_ids_[pi];
            e.body_b = -1;
            e.max_depth_m = 0;
            e.moved_m = dp;
            e.moved_rad = dr;
            bool by_fingers = false, by_other = false;
            for (int b = 0; b < n_; b++)
                if (touch_[idx(piece_ids_[pi], b)]) {
                    e.touching.push_back(b);
                    const BodyKind k = kinds_[(size_t)b];
                    if (k == BODY_FINGER || k == BODY_PAD)
                        by_fingers = true;
                    else if (is_robot(k) || piece_of_body_[(size_t)b] >= 0)
                        by_other = true;
                }
            // Pushed by the fingers alone while the grip closes on it: the
            // grip centring a piece that lay off (issue 15). Unplanned unless
            // the piece is held within hold_grace_s.
            if (by_fingers && !by_other) {
                if (r.has_pending) record(r.pending);
                r.pending = e;
                r.has_pending = true;
            } else {
                record(e);
            }
            r.state = MOVING;
            r.window_t = -1;
        }
    }
}

void Monitor::finish()
{
    for (PieceRest &r : rest_)
        if (r.has_pending) {
            r.has_pending = false;
            record(r.pending);
        }
    for (int a = 0; a < n_; a++)
        for (int b = 0; b < n_; b++) {
            PairState &s = pairs_[idx(a, b)];
            if (s.active || s.pending) close_pair(a, b, s);
        }
}

}  // namespace sim
