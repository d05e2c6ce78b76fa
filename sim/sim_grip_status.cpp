#include "sim_grip_status.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

extern "C" {
#include "can/ur5e_can.h"
}

namespace sim {

void GripStatus::configure(const GripStatusParams &p, double sample_period_s)
{
    p_ = p;
    window_n_ = (int)std::ceil(p.settle_window_s / sample_period_s - 1e-9);
    if (window_n_ < 2 || window_n_ > MAX_SAMPLES)
        throw std::runtime_error("sim: grip settle window " + std::to_string(p.settle_window_s) + " s is " +
                                 std::to_string(window_n_) + " ticks (2.." + std::to_string(MAX_SAMPLES) + ")");
    stall_since_s_ = -1;
    squeeze_run_ = head_ = 0;
    settled_ = false;
}

uint8_t GripStatus::update(const GripperState &g, double width_cmd_m, double rot_cmd_rad, double force_cmd_n,
                           double t_s, bool fault)
{
    const bool moving = std::fabs(g.width_rate_m_s) > p_.moving_width_m_s || std::fabs(g.rot_rate_rad_s) > p_.moving_rot_rad_s;
    const bool reached = !moving && std::fabs(g.width_m - width_cmd_m) < p_.reached_width_m &&
                         std::fabs(g.rot_rad - rot_cmd_rad) < p_.reached_rot_rad;
    const bool squeezing = width_cmd_m < g.width_m - p_.reached_width_m && g.force_n >= p_.stall_force_frac * force_cmd_n;
    const bool still_now = squeezing && std::fabs(g.width_rate_m_s) < p_.moving_width_m_s;
    if (!still_now)
        stall_since_s_ = -1;
    else if (stall_since_s_ < 0)
        stall_since_s_ = t_s;
    const bool still = still_now && t_s - stall_since_s_ >= p_.stall_time_s - 1e-9;

    // Settled: the last window_n_ samples all squeezing, their widths within the band.
    width_[(size_t)head_] = g.width_m;
    head_ = (head_ + 1) % MAX_SAMPLES;
    squeeze_run_ = squeezing ? std::min(squeeze_run_ + 1, MAX_SAMPLES) : 0;
    settled_ = false;
    if (squeeze_run_ >= window_n_) {
        double lo = 1e300, hi = -1e300;
        for (int k = 1; k <= window_n_; k++) {
            const double w = width_[(size_t)((head_ - k + MAX_SAMPLES) % MAX_SAMPLES)];
            lo = std::min(lo, w);
            hi = std::max(hi, w);
        }
        settled_ = hi - lo <= p_.settle_band_m;
    }
    uint8_t s = 0;
    if (moving) s |= UR5E_CAN_GRIP_STATUS_MOVING;
    if (reached) s |= UR5E_CAN_GRIP_STATUS_REACHED;
    if (still || settled_) s |= UR5E_CAN_GRIP_STATUS_STALLED;
    if (fault) s |= UR5E_CAN_GRIP_STATUS_FAULT;
    return s;
}

}  // namespace sim
