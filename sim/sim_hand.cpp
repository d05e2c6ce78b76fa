// The hand's wrench on the arm (WorldParams::hand_wrench_to_arm): with a
// kinematic wrist the gripper and a held piece are their own island, so what
// they push against never reaches the arm's joints. Here the wrench the
// finger sliders and the palm's contacts put on the wrist in one step is read
// back and added to link 6 in the next, so the joint torques the arm node
// reports carry a held piece's weight and every contact of the hand.
#include "sim_world.hpp"
#include "sim_world_internal.hpp"

namespace sim {

void World::palm_contact_feedback(dJointID j, dBodyID b1)
{
    if (!params_.hand_wrench_to_arm || num_palm_fb_ >= palm_fb_.size()) return;
    dJointSetFeedback(j, &palm_fb_[num_palm_fb_]);
    palm_fb_is_b1_[num_palm_fb_] = b1 == wrist_;
    num_palm_fb_++;
}

void World::read_hand_wrench()
{
    hand_f_.setZero();
    hand_t_.setZero();
    if (!wrist_ || !params_.hand_wrench_to_arm) return;
    const dReal *pw = dBodyGetPosition(wrist_);
    const Eigen::Vector3d p_w(pw[0], pw[1], pw[2]);
    // ODE's feedback torques are about each body's centre: the wrist's.
    auto add = [&](const dReal *f, const dReal *t) {
        hand_f_ += Eigen::Vector3d(f[0], f[1], f[2]);
        hand_t_ += Eigen::Vector3d(t[0], t[1], t[2]);
    };
    for (int s = 0; s < 2; s++) add(slider_fb_[(size_t)s].f2, slider_fb_[(size_t)s].t2);
    for (size_t k = 0; k < num_palm_fb_; k++) {
        const dJointFeedback &fb = palm_fb_[k];
        if (palm_fb_is_b1_[k]) add(fb.f1, fb.t1);
        else add(fb.f2, fb.t2);
    }
    // The fingers' and pads' weight and inertia are part of link 6's mass
    // already: what moves them is not passed on (their accelerations by
    // difference over the step).
    const Eigen::Vector3d g(0, 0, -params_.gravity_m_s2);
    for (int s = 0; s < 2; s++) {
        const dBodyID bodies[2] = {finger_body_[(size_t)s], pad_body_[(size_t)s]};
        const double masses[2] = {params_.finger_mass_kg, params_.pad_mass_kg};
        for (int k = 0; k < 2; k++) {
            const dReal *pb = dBodyGetPosition(bodies[k]), *vb = dBodyGetLinearVel(bodies[k]);
            const Eigen::Vector3d v(vb[0], vb[1], vb[2]);
            Eigen::Vector3d &v_prev = hand_body_v_prev_[(size_t)(2 * s + k)];
            const Eigen::Vector3d acc = hand_v_prev_valid_ ? Eigen::Vector3d((v - v_prev) / params_.step_s)
                                                           : Eigen::Vector3d::Zero();
            v_prev = v;
            const Eigen::Vector3d f = masses[k] * (acc - g);   // what the hand applies to move it
            hand_f_ += f;
            hand_t_ += (Eigen::Vector3d(pb[0], pb[1], pb[2]) - p_w).cross(f);
        }
    }
    hand_v_prev_valid_ = true;
}

void World::apply_hand_wrench()
{
    if (!wrist_ || !params_.hand_wrench_to_arm) return;
    const dBodyID l6 = links_[UR5E_DOF].body;
    const dReal *pw = dBodyGetPosition(wrist_), *pl = dBodyGetPosition(l6);
    const Eigen::Vector3d d(pw[0] - pl[0], pw[1] - pl[1], pw[2] - pl[2]);
    const Eigen::Vector3d t = hand_t_ + d.cross(hand_f_);
    dBodyAddForce(l6, hand_f_.x(), hand_f_.y(), hand_f_.z());
    dBodyAddTorque(l6, t.x(), t.y(), t.z());
}

}  // namespace sim
