// The gripper node's GRIP_FB status bits (msgs/CAN_PROTOCOL.md section 4):
// MOVING, REACHED, STALLED, from the fingers' state once per tick. STALLED
// has two ways in: fingers still (the classic stall), or fingers held at the
// force limit with the width settled within a band over a window, for a
// piece that turns into alignment between the pads and keeps the width
// creeping and snapping back (issue 15: that grip never stalled before and
// the executive timed out). No ODE: tests feed it states directly.
#pragma once

#include <array>
#include <cstdint>

#include "sim_world.hpp"
#include "can/ur5e_can.h"

namespace sim {

struct GripStatusParams {
    double reached_width_m = 5e-4;   // REACHED: |width - command| below this [m] ...
    double reached_rot_rad = UR5E_CAN_GRIP_ROT_AT_SETPOINT_RAD;  // ... and |rotation - command| below this [rad]
    double moving_width_m_s = 1e-3;  // MOVING: finger rate above this [m/s] ...
    double moving_rot_rad_s = 1e-2;  // ... or pad rate above this [rad/s]
    double stall_time_s = 0.02;      // STALLED (still): closing, not moving, force near the limit this long [s]
    double stall_force_frac = 0.8;   // "near the limit": force above this fraction of it
    // STALLED (settled): over the last settle_window_s every sample closing
    // (commanded narrower by reached_width_m), force near the limit, and the
    // width's spread (max - min) at most settle_band_m; so its mean rate over
    // the window is at most band / window (4 mm/s).
    double settle_window_s = 0.05;   // [s]
    double settle_band_m = 2e-4;     // [m]
};

class GripStatus {
public:
    static constexpr int MAX_SAMPLES = 256;  // settle window in ticks, at most
    // sample_period_s: the time between update calls (one tick). Throws
    // std::runtime_error when the window needs more than MAX_SAMPLES ticks.
    void configure(const GripStatusParams &p, double sample_period_s);
    // The status bits for the state g under the command (width, rotation
    // clamped to the gripper's range by the caller; force limit) at sim time t_s.
    uint8_t update(const GripperState &g, double width_cmd_m, double rot_cmd_rad, double force_cmd_n, double t_s,
                   bool fault);
    bool settled() const { return settled_; }  // the last update stalled by the settle criterion

private:
    GripStatusParams p_;
    int window_n_ = 25;                  // samples in the settle window
    double stall_since_s_ = -1;          // sim time the still-stall condition began, -1 when not
    std::array<double, MAX_SAMPLES> width_{};  // ring of widths [m]
    int squeeze_run_ = 0;                // consecutive samples closing at the force limit
    int head_ = 0;
    bool settled_ = false;
};

}  // namespace sim
