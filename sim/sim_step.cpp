// The world's stepping: the servo laws of the arm, fingers and pads, one
// physics step (contacts from sim_contacts.cpp), the kinematic wrist, and the
// state read back after each step (see sim_world.hpp). Construction is in
// sim_world.cpp.
#include "sim_world.hpp"
#include "sim_world_internal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <time.h>

namespace sim {

static double wrap_pi(double a)
{
    return std::remainder(a, 2.0 * M_PI);
}

// ---------------------------------------------------------------- step
void World::apply_controls()
{
    // Arm: velocity motors (solved implicitly by dWorldStep, so the servo is
    // stiff without a stability limit) at the feedforward rate plus position
    // feedback, force-limited at each joint's torque limit.
    const double age = clampd(time_s_ - t_sp_, 0.0, params_.setpoint_extrapolate_max_s);
    for (int i = 0; i < UR5E_DOF; i++) {
        const double q_des = q_sp_[i] + qd_sp_[i] * age;
        const double e = q_des - arm_.q_rad[i];
        // Feedback rate: linear near the setpoint, and never faster than a
        // stop at servo_acc_max can absorb (no overshoot after large steps).
        const double fb = std::copysign(std::min(params_.joint_kp_1_s * std::fabs(e),
                                                 std::sqrt(2.0 * params_.joint_servo_acc_factor *
                                                           scene_.arm->qdd_max_rad_s2[i] * std::fabs(e))),
                                        e);
        const double v = qd_sp_[i] + fb;
        const double v_max = params_.joint_servo_vel_factor * scene_.arm->qd_max_rad_s[i];
        dJointSetHingeParam(hinges_[i], dParamVel, clampd(v, -v_max, v_max));
        // The joint feedback of this step refers to the configuration before it.
        dVector3 anchor, axis;
        dJointGetHingeAnchor(hinges_[i], anchor);
        dJointGetHingeAxis(hinges_[i], axis);
        const dReal *com = dBodyGetPosition(links_[i + 1].body);
        for (int k = 0; k < 3; k++) {
            hinge_arm_pre_[i][k] = com[k] - anchor[k];
            hinge_axis_pre_[i][k] = axis[k];
        }
    }

    // Fingers: each on its own position loop (rate-limited), force-limited at
    // the squeeze force; the centring bias moves force from one finger to the
    // other so the pair cannot walk sideways to a stop under a sideways load.
    const double target = 0.5 * (width0_m_ - grip_width_cmd_m_);  // slider position of each finger
    // Its rate by difference over the step: dJointGetSliderPositionRate takes
    // only the bodies' linear velocities, so a turning wrist (2.8 rad/s)
    // adds omega x r of each finger, which cancelled the bias (measured: the
    // pair walked 1.2 mm with a V in the hand, formation 1).
    const double e = grip_.centre_offset_m;
    const double ed = centre_offset_prev_valid_ ? (e - centre_offset_prev_m_) / params_.step_s : 0.0;
    centre_offset_prev_m_ = e;
    centre_offset_prev_valid_ = true;
    // Only a squeeze (commanded narrower than the opening) is centred: an
    // open hand holds each finger on its own position loop at full force.
    const bool squeezing = grip_width_cmd_m_ < grip_.width_m - 1e-4;
    const double bias = squeezing ? params_.centring_k_n_m * e + params_.centring_d_n_s_m * ed : 0.0;
    const double force_floor_n = params_.centring_force_floor_fraction * grip_force_cmd_n_ * params_.grip_force_scale;
    for (int s = 0; s < 2; s++) {
        const double pos = dJointGetSliderPosition(slider_[s]);
        const double v = clampd(params_.finger_kp_1_s * (target - pos), -params_.finger_speed_m_s, params_.finger_speed_m_s);
        // Finger 0 pushes towards +y: a grip centre offset to +y (e > 0) takes force from it.
        const double f = grip_force_cmd_n_ * params_.grip_force_scale + (s == 0 ? -bias : bias);
        dJointSetSliderParam(slider_[s], dParamVel, v);
        dJointSetSliderParam(slider_[s], dParamFMax, clampd(f, force_floor_n, params_.finger_force_max_n));
    }

    // Pads: rate feedforward plus angle feedback.
    for (int s = 0; s < 2; s++) {
        const double r = dJointGetHingeAngle(pad_hinge_[s]);
        const double v = grip_rot_rate_cmd_ + params_.pad_kp_1_s * (grip_rot_cmd_rad_ - r);
        dJointSetHingeParam(pad_hinge_[s], dParamVel, clampd(v, -params_.pad_rate_max_rad_s, params_.pad_rate_max_rad_s));
    }
}

void World::step()
{
    // Once blown up the world is frozen (it has no result to give). A state
    // set from outside (or the initial one) is judged before ODE's collision
    // sees it (a NaN there aborts in collide()); after a step, read_state does.
    if (stats_.blown_up) return;
    if (set_from_outside_) {
        set_from_outside_ = false;
        read_piece_state();
        if (check_blowup(scratch_pose_, scratch_lv_, scratch_av_)) return;
    }
    struct timespec t0, t1, c0, c1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
    apply_controls();
    if (wrist_) update_wrist();
    apply_hand_wrench();
    monitor_.begin_step(time_s_ + params_.step_s);
    update_anchors();
    collide();
    dWorldStep(world_, params_.step_s);
    read_hand_wrench();
    dJointGroupEmpty(contact_group_);
    time_s_ += params_.step_s;
    stats_.steps++;
    read_state();
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    stats_.step_wall_s += (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    stats_.step_cpu_s += (double)(c1.tv_sec - c0.tv_sec) + 1e-9 * (double)(c1.tv_nsec - c0.tv_nsec);
}

void World::update_wrist()
{
    // Velocity that takes the wrist from where it is to where link 6 will be
    // after this step, predicted from link 6's velocity and its change over
    // the last step (the kinematic palm of the notes: (target(t+h) - x) / h).
    const double h = params_.step_s;
    const dBodyID l6 = links_[UR5E_DOF].body;
    const dReal *pv = dBodyGetLinearVel(l6), *pw = dBodyGetAngularVel(l6);
    const Eigen::Vector3d v(pv[0], pv[1], pv[2]), w(pw[0], pw[1], pw[2]);
    const Eigen::Vector3d v_mid = v + 0.5 * (v - link6_v_prev_), w_mid = w + 0.5 * (w - link6_w_prev_);
    link6_v_prev_ = v;
    link6_w_prev_ = w;
    const Eigen::Isometry3d L = body_pose(l6), W = body_pose(wrist_);
    const Eigen::Vector3d p_next = L.translation() + v_mid * h;
    const Eigen::Matrix3d R_next =
        (w_mid.norm() > 0 ? Eigen::AngleAxisd(w_mid.norm() * h, w_mid.normalized()).toRotationMatrix()
                          : Eigen::Matrix3d::Identity()) * L.linear();
    const Eigen::Vector3d lin = (p_next - W.translation()) / h;
    const Eigen::AngleAxisd dR(R_next * W.linear().transpose());
    const Eigen::Vector3d ang = dR.axis() * (dR.angle() / h);
    dBodySetLinearVel(wrist_, lin.x(), lin.y(), lin.z());
    dBodySetAngularVel(wrist_, ang.x(), ang.y(), ang.z());
}

void World::step_n(long n)
{
    for (long i = 0; i < n; i++) step();
}

void World::read_state()
{
    for (int i = 0; i < UR5E_DOF; i++) {
        const double raw = dJointGetHingeAngle(hinges_[i]);
        arm_.q_rad[i] += wrap_pi(raw - hinge_raw_prev_[i]);
        hinge_raw_prev_[i] = raw;
        arm_.qd_rad_s[i] = dJointGetHingeAngleRate(hinges_[i]);
        // Motor torque: the joint's wrench on link i+1 taken about the anchor,
        // along the axis (the hinge's other rows act only across it).
        // (Geometry taken before the step, where ODE computed the wrench.)
        const dJointFeedback &fb = hinge_fb_[i];
        const Eigen::Vector3d f(fb.f1[0], fb.f1[1], fb.f1[2]), t(fb.t1[0], fb.t1[1], fb.t1[2]);
        arm_.torque_n_m[i] = (t + hinge_arm_pre_[i].cross(f)).dot(hinge_axis_pre_[i]);
    }
    if (stats_.steps == 0) arm_.torque_n_m.fill(0.0);  // no step has applied any yet
    for (int i = 0; i < UR5E_DOF; i++) arm_.torque_int_n_m_s[i] += arm_.torque_n_m[i] * params_.step_s;

    const double p0 = dJointGetSliderPosition(slider_[0]), p1 = dJointGetSliderPosition(slider_[1]);
    const double r0 = dJointGetSliderPositionRate(slider_[0]), r1 = dJointGetSliderPositionRate(slider_[1]);
    grip_.width_m = width0_m_ - p0 - p1;
    grip_.width_rate_m_s = -(r0 + r1);
    grip_.centre_offset_m = 0.5 * (p0 - p1);
    grip_.rot_rad = 0.5 * (dJointGetHingeAngle(pad_hinge_[0]) + dJointGetHingeAngle(pad_hinge_[1]));
    grip_.rot_rate_rad_s = 0.5 * (dJointGetHingeAngleRate(pad_hinge_[0]) + dJointGetHingeAngleRate(pad_hinge_[1]));
    double force = 0;
    for (int s = 0; s < 2; s++) {
        dVector3 ax;
        dJointGetSliderAxis(slider_[s], ax);
        const dJointFeedback &fb = slider_fb_[s];
        force += std::fabs(fb.f1[0] * ax[0] + fb.f1[1] * ax[1] + fb.f1[2] * ax[2]);
    }
    grip_.force_n = stats_.steps == 0 ? 0.0 : 0.5 * force;
    const bool closing = grip_width_cmd_m_ < grip_.width_m - 1e-4;
    grip_.stalled = closing && std::fabs(grip_.width_rate_m_s) < 1e-3;

    stats_.ode_messages = ode_message_count();
    if (stats_.steps == 0) return;  // nothing has touched yet

    // A piece ODE put to sleep keeps the small velocity it had: it is at rest.
    for (const Piece &pc : pieces_)
        if (!dBodyIsEnabled(pc.body)) {
            dBodySetLinearVel(pc.body, 0, 0, 0);
            dBodySetAngularVel(pc.body, 0, 0, 0);
        }
    read_piece_state();
    monitor_.end_step(closing, scratch_pose_, scratch_lv_, scratch_av_);
    measure_press(closing);
    grip_.held_piece = monitor_.held_piece();
    check_blowup(scratch_pose_, scratch_lv_, scratch_av_);
}

void World::read_piece_state()
{
    for (size_t i = 0; i < pieces_.size(); i++) {
        scratch_pose_[i] = piece_pose((int)i);
        scratch_lv_[i] = piece_lin_vel((int)i);
        scratch_av_[i] = piece_ang_vel((int)i);
    }
}

// Below the table's top by blowup_through_table_m, and over the table (a
// piece pushed off its edge falls legitimately).
bool World::through_table(const Eigen::Vector3d &p) const
{
    const Eigen::Vector3d c = scene_.table.pose.translation(), h = 0.5 * scene_.table.size;
    return std::fabs(p.x() - c.x()) < h.x() && std::fabs(p.y() - c.y()) < h.y() &&
           p.z() < scene_.table_top_z() - params_.blowup_through_table_m;
}

bool World::check_blowup(const std::vector<Eigen::Isometry3d> &pose, const std::vector<Eigen::Vector3d> &lv,
                         const std::vector<Eigen::Vector3d> &av)
{
    char why[160] = "";
    for (size_t i = 0; i < pieces_.size() && !why[0]; i++) {
        const char name = pieces_[i].name;
        const Eigen::Vector3d p = pose[i].translation();
        const double v = lv[i].norm(), w = av[i].norm(), d = p.norm();
        // written so that a NaN anywhere is caught too
        if (!(v <= params_.blowup_speed_m_s))
            snprintf(why, sizeof why, "piece %c speed %.3g m/s (bound %g m/s)", name, v, params_.blowup_speed_m_s);
        else if (!(w <= params_.blowup_spin_rad_s))
            snprintf(why, sizeof why, "piece %c angular speed %.3g rad/s (bound %g rad/s)", name, w,
                     params_.blowup_spin_rad_s);
        else if (!(d <= params_.blowup_distance_m))
            snprintf(why, sizeof why, "piece %c %.3g m from the world origin (bound %g m)", name, d,
                     params_.blowup_distance_m);
        else if (through_table(p))
            snprintf(why, sizeof why, "piece %c went through the table (%.3g m below its top)", name,
                     scene_.table_top_z() - p.z());
    }
    for (int j = 0; j < UR5E_DOF && !why[0]; j++)
        if (!std::isfinite(arm_.q_rad[j]) || !std::isfinite(arm_.qd_rad_s[j]))
            snprintf(why, sizeof why, "arm joint %d not finite (q %g, qd %g)", j + 1, arm_.q_rad[j], arm_.qd_rad_s[j]);
    if (!why[0]) return false;
    stats_.blown_up = true;
    stats_.blowup_time_s = time_s_;
    stats_.blowup_text = why;
    return true;
}

}  // namespace sim
