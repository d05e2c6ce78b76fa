// The world's construction (ODE world, static boxes, arm, gripper, pieces),
// its teardown, the commands and the state accessors (see sim_world.hpp).
// Stepping is in sim_step.cpp, contact handling in sim_contacts.cpp.
#include "sim_world.hpp"
#include "sim_world_internal.hpp"

#include "kin/eigen_rowmajor.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <stdexcept>
#include <type_traits>

extern "C" {
#include "soma/part.h"
}

namespace sim {

// ---------------------------------------------------------------- ODE messages
static std::atomic<long> g_ode_messages{0};
static const long ODE_MESSAGES_PRINTED_MAX = 10;  // the rest are only counted

static void ode_message_handler(int errnum, const char *msg, va_list ap)
{
    long n = ++g_ode_messages;
    if (n <= ODE_MESSAGES_PRINTED_MAX) {
        fprintf(stderr, "sim: ODE message %d: ", errnum);
        vfprintf(stderr, msg, ap);
        fputc('\n', stderr);
        if (n == ODE_MESSAGES_PRINTED_MAX) fprintf(stderr, "sim: (further ODE messages only counted)\n");
    }
}

long ode_message_count() { return g_ode_messages.load(); }

// ---------------------------------------------------------------- helpers
using kin::iso_from_rowmajor;

// Debian's ODE is built with dDOUBLE: a dMatrix3 is a double[12], the layout
// of kin::rowmajor34_from_rot.
static_assert(std::is_same<dReal, double>::value, "ODE with dDOUBLE expected");

// ---------------------------------------------------------------- build
World::World(const scene::Scene &scene, const WorldParams &params, double gripper_width_m)
    : scene_(scene), params_(params), gp_(scene.gripper)
{
    if (!(params_.step_s > 0) || params_.contacts_per_pair < 1 || params_.contact_capacity < params_.contacts_per_pair)
        throw std::runtime_error("sim: bad WorldParams (step_s, contacts_per_pair, contact_capacity)");
    if (!(gripper_width_m >= 0 && gripper_width_m <= gp_.width_max_m))
        throw std::runtime_error("sim: initial gripper width outside [0, width_max]");
    dInitODE2(0);
    dAllocateODEDataForThread(dAllocateMaskAll);
    dSetMessageHandler(ode_message_handler);

    const size_t geom_capacity = (size_t)UR5E_MAX_SHAPES + 5 /* palm, fingers, pads */ + 1 /* table */ +
                                 scene_.obstacles.size() + PART_MAX_CELLS * scene_.pieces.size();
    tags_.reserve(geom_capacity);
    geoms_.reserve(geom_capacity);
    palm_fb_.assign((size_t)std::max(0, params_.palm_contact_feedback_capacity), dJointFeedback{});
    palm_fb_is_b1_.assign(palm_fb_.size(), 0);
    raw_.resize((size_t)params_.contact_capacity);
    order_.resize((size_t)params_.contact_capacity);
    patch_.resize((size_t)params_.contact_capacity);
    made_.resize((size_t)params_.contact_capacity);
    support_fb_.resize((size_t)params_.contact_capacity);
    support_held_is_1_.resize((size_t)params_.contact_capacity);
    set_downs_.reserve(256);

    build_world();
    build_static();
    build_arm();
    build_gripper(gripper_width_m);
    build_pieces();
    scratch_pose_.resize(pieces_.size());
    scratch_lv_.resize(pieces_.size());
    scratch_av_.resize(pieces_.size());

    // Monitor bodies.
    std::vector<BodyKind> kinds;
    std::vector<int> sides;
    std::vector<int> piece_ids;
    for (int i = 0; i < (int)body_names_.size(); i++) {
        BodyKind k = BODY_PIECE;
        int side = -1;
        if (i <= ID_LINK1 + 5) k = BODY_LINK;
        else if (i == ID_PALM) k = BODY_PALM;
        else if (i == ID_FINGER0 || i == ID_FINGER1) { k = BODY_FINGER; side = i - ID_FINGER0; }
        else if (i == ID_PAD0 || i == ID_PAD1) { k = BODY_PAD; side = i - ID_PAD0; }
        else if (i == ID_TABLE) k = BODY_TABLE;
        else if (i < body_first_piece_) k = BODY_OBSTACLE;
        else piece_ids.push_back(i);
        kinds.push_back(k);
        sides.push_back(side);
    }
    monitor_.init(params_.monitor, kinds, sides, body_names_, piece_ids);

    q_sp_ = q_home_;
    qd_sp_.fill(0.0);
    grip_width_cmd_m_ = gripper_width_m;
    grip_force_cmd_n_ = params_.finger_force_n;
    read_state();
}

World::~World()
{
    // Reverse order of creation: contacts, joints, geoms, bodies, space, world.
    dJointGroupEmpty(contact_group_);
    dJointGroupDestroy(contact_group_);
    for (int i = 1; i >= 0; i--) {
        dJointDestroy(pad_hinge_[i]);
        dJointDestroy(slider_[i]);
    }
    for (int i = UR5E_DOF - 1; i >= 0; i--) dJointDestroy(hinges_[i]);
    for (auto it = geoms_.rbegin(); it != geoms_.rend(); ++it) dGeomDestroy(*it);
    if (table_plane_) dGeomDestroy(table_plane_);
    for (auto it = pieces_.rbegin(); it != pieces_.rend(); ++it) dBodyDestroy(it->body);
    for (int i = 1; i >= 0; i--) {
        dBodyDestroy(pad_body_[i]);
        dBodyDestroy(finger_body_[i]);
    }
    if (wrist_) dBodyDestroy(wrist_);
    for (int i = UR5E_DOF; i >= 1; i--) dBodyDestroy(links_[i].body);
    dSpaceDestroy(space_);
    dWorldDestroy(world_);
    dCloseODE();
}

void World::build_world()
{
    world_ = dWorldCreate();
    dWorldSetGravity(world_, 0, 0, -params_.gravity_m_s2);
    dWorldSetERP(world_, params_.world_erp);
    dWorldSetCFM(world_, params_.world_cfm);
    dWorldSetAutoDisableFlag(world_, 0);
    if (params_.max_correcting_vel_m_s > 0) dWorldSetContactMaxCorrectingVel(world_, params_.max_correcting_vel_m_s);
    dWorldSetContactSurfaceLayer(world_, params_.surface_layer_m);
    space_ = dHashSpaceCreate(nullptr);
    contact_group_ = dJointGroupCreate(0);
}

// Tag a new geom, attach it to body at T (or place it in the world when body
// is 0) and keep it for teardown.
dGeomID World::place_geom(dGeomID g, dBodyID body, const Eigen::Isometry3d &T, int body_id, int robot)
{
    tags_.push_back(GeomTag{body_id, robot});
    dGeomSetData(g, &tags_.back());
    dMatrix3 R;
    kin::rowmajor34_from_rot(T.linear(), R);
    if (body) {
        dGeomSetBody(g, body);
        dGeomSetOffsetPosition(g, T.translation().x(), T.translation().y(), T.translation().z());
        dGeomSetOffsetRotation(g, R);
    } else {
        dGeomSetPosition(g, T.translation().x(), T.translation().y(), T.translation().z());
        dGeomSetRotation(g, R);
    }
    geoms_.push_back(g);
    return g;
}

dGeomID World::add_box(dBodyID body, const Eigen::Isometry3d &T, const Eigen::Vector3d &size, int body_id, int robot)
{
    if (tags_.size() >= tags_.capacity()) throw std::runtime_error("sim: geom capacity exceeded");
    dGeomID g = dCreateBox(space_, size.x(), size.y(), size.z());
    return place_geom(g, body, T, body_id, robot);
}

dGeomID World::add_capsule(dBodyID body, const Eigen::Isometry3d &T, double radius, double length, int body_id,
                           int robot)
{
    if (tags_.size() >= tags_.capacity()) throw std::runtime_error("sim: geom capacity exceeded");
    dGeomID g = dCreateCapsule(space_, radius, length);
    return place_geom(g, body, T, body_id, robot);
}

void World::build_static()
{
    // Names of the fixed robot bodies (ids in the enum above).
    body_names_ = {"base", "link1", "link2", "link3", "link4", "link5", "link6",
                   "palm", "finger_neg_y", "finger_pos_y", "pad_neg_y", "pad_pos_y", "table"};
    Eigen::Isometry3d T_table = scene_.table.pose;
    T_table.translation().z() += 0.5 * params_.piece_shrink_m;   // see WorldParams::piece_shrink_m
    table_geom_ = add_box(nullptr, T_table, scene_.table.size, ID_TABLE, 0);
    const Eigen::Vector3d n = T_table.linear().col(2);
    const Eigen::Vector3d top = T_table.translation() + 0.5 * scene_.table.size.z() * n;
    table_plane_ = dCreatePlane(nullptr, n.x(), n.y(), n.z(), n.dot(top));
    for (size_t i = 0; i < scene_.obstacles.size(); i++) {
        body_names_.push_back("obstacle:" + scene_.obstacles[i].name);
        add_box(nullptr, scene_.obstacles[i].pose, scene_.obstacles[i].size, ID_FIRST_OBSTACLE + (int)i, 0);
    }
}

void World::set_body_pose(dBodyID b, const Eigen::Isometry3d &T)
{
    dMatrix3 R;
    kin::rowmajor34_from_rot(T.linear(), R);
    dBodySetPosition(b, T.translation().x(), T.translation().y(), T.translation().z());
    dBodySetRotation(b, R);
}

Eigen::Isometry3d World::body_pose(dBodyID b) const
{
    return kin::iso_from_rot34(dBodyGetRotation(b), dBodyGetPosition(b));
}

void World::build_arm()
{
    for (int i = 0; i < UR5E_DOF; i++) q_home_[i] = scene_.home[i];
    arm_.q_rad = q_home_;
    double frames[UR5E_DOF + 1][16];
    ur_fk_frames(scene_.arm, q_home_.data(), frames);
    std::array<Eigen::Isometry3d, UR5E_DOF + 1> W;  // link frames in the world at home
    for (int i = 0; i <= UR5E_DOF; i++) W[i] = scene_.robot_base * iso_from_rowmajor(frames[i]);

    double T_ft[16];
    gripper_tcp_in_flange(&gp_, T_ft);
    T_flange_tcp_ = iso_from_rowmajor(T_ft);

    ur5e_shape_t shapes[UR5E_MAX_SHAPES];
    const int nshapes = ur_shapes(scene_.arm, shapes);

    // Mass of every link in its DH frame; link 6 also carries the palm.
    for (int i = 1; i <= UR5E_DOF; i++) {
        ur5e_inertial_t in;
        if (ur_link_inertial(scene_.arm, i, &in) != 0) throw std::runtime_error("sim: ur_link_inertial failed");
        const double *I = in.inertia_kg_m2;
        dMass m;
        // Inertia about the COM, then moved so that the link frame is the
        // reference point (dMassTranslate keeps I about the reference point).
        dMassSetParameters(&m, in.mass_kg, 0, 0, 0, I[0], I[4], I[8], I[1], I[2], I[5]);
        dMassTranslate(&m, in.com_m[0], in.com_m[1], in.com_m[2]);
        if (i == UR5E_DOF) {
            gripper_box_t boxes[GRIPPER_NUM_BOXES];
            gripper_boxes(&gp_, gp_.width_max_m, boxes);
            const Eigen::Isometry3d T6_palm = T_flange_tcp_ * iso_from_rowmajor(boxes[0].T);
            dMass mp;
            // With a kinematic wrist, link 6 also carries the fingers and pads.
            const double hand_kg = params_.palm_mass_kg +
                                   (params_.kinematic_wrist ? 2.0 * (params_.finger_mass_kg + params_.pad_mass_kg) : 0.0);
            dMassSetBoxTotal(&mp, hand_kg, boxes[0].size_m[0], boxes[0].size_m[1], boxes[0].size_m[2]);
            dMatrix3 R;
            kin::rowmajor34_from_rot(T6_palm.linear(), R);
            dMassRotate(&mp, R);
            dMassTranslate(&mp, T6_palm.translation().x(), T6_palm.translation().y(), T6_palm.translation().z());
            dMassAdd(&m, &mp);
        }
        // ODE wants the COM at the body origin: the body frame is the link
        // frame shifted to the COM.
        const Eigen::Vector3d c(m.c[0], m.c[1], m.c[2]);
        dMassTranslate(&m, -c.x(), -c.y(), -c.z());
        links_[i].T_link_body = Eigen::Isometry3d::Identity();
        links_[i].T_link_body.translation() = c;
        links_[i].body = dBodyCreate(world_);
        dBodySetMass(links_[i].body, &m);
        set_body_pose(links_[i].body, W[i] * links_[i].T_link_body);
    }

    // Collision shapes.
    for (int k = 0; k < nshapes; k++) {
        const ur5e_shape_t &s = shapes[k];
        const Eigen::Isometry3d T_ls = iso_from_rowmajor(s.T_link_shape);
        dBodyID body = s.link == 0 ? nullptr : links_[s.link].body;
        const Eigen::Isometry3d T = s.link == 0 ? Eigen::Isometry3d(W[0] * T_ls)
                                                : Eigen::Isometry3d(links_[s.link].T_link_body.inverse() * T_ls);
        const int id = s.link == 0 ? ID_BASE : ID_LINK1 + s.link - 1;
        if (s.kind == UR5E_SHAPE_CAPSULE)
            add_capsule(body, T, s.radius_m, s.length_m, id, 1);
        else
            add_box(body, T, Eigen::Vector3d(s.size_m[0], s.size_m[1], s.size_m[2]), id, 1);
    }

    // Joint i+1 turns link i+1 about z of frame i.
    for (int i = 0; i < UR5E_DOF; i++) {
        dJointID j = dJointCreateHinge(world_, nullptr);
        dJointAttach(j, links_[i + 1].body, i == 0 ? nullptr : links_[i].body);
        const Eigen::Vector3d o = W[i].translation(), z = W[i].linear().col(2);
        dJointSetHingeAnchor(j, o.x(), o.y(), o.z());
        dJointSetHingeAxis(j, z.x(), z.y(), z.z());
        dJointSetHingeParam(j, dParamFMax, params_.joint_torque_factor * scene_.arm->torque_max_n_m[i]);
        dJointSetHingeParam(j, dParamVel, 0.0);
        dJointSetFeedback(j, &hinge_fb_[i]);
        hinges_[i] = j;
        hinge_raw_prev_[i] = dJointGetHingeAngle(j);
    }
}


void World::build_gripper(double width_m)
{
    width0_m_ = width_m;
    const Eigen::Isometry3d W_tcp = link_frame(UR5E_DOF) * T_flange_tcp_;
    const Eigen::Isometry3d T_body6_tcp = links_[UR5E_DOF].T_link_body.inverse() * T_flange_tcp_;
    gripper_box_t boxes[GRIPPER_NUM_BOXES];
    gripper_boxes(&gp_, width_m, boxes);

    // The hand: link 6 itself, or a kinematic body in the same frame as the
    // link 6 body that follows it (update_wrist).
    dBodyID hand = links_[UR5E_DOF].body;
    if (params_.kinematic_wrist) {
        wrist_ = dBodyCreate(world_);
        dBodySetKinematic(wrist_);
        set_body_pose(wrist_, body_pose(links_[UR5E_DOF].body));
        hand = wrist_;
    }
    // Palm: geoms on the hand (its mass was added to link 6 in build_arm).
    add_box(hand, T_body6_tcp * iso_from_rowmajor(boxes[0].T),
            Eigen::Vector3d(boxes[0].size_m[0], boxes[0].size_m[1], boxes[0].size_m[2]), ID_PALM, 1);

    // The pad is a square plate at the finger's inner face whose corners stay
    // inside the finger's x and z extent at every rotation.
    const double pad_t = params_.pad_thickness_m;
    for (int side = 0; side < 2; side++) {
        const Eigen::Isometry3d Tb = iso_from_rowmajor(boxes[1 + side].T);
        if (!Tb.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-9))
            throw std::runtime_error("sim: gripper_boxes finger not aligned with the TCP frame");
        const Eigen::Vector3d size(boxes[1 + side].size_m[0], boxes[1 + side].size_m[1], boxes[1 + side].size_m[2]);
        if (!(size.y() > pad_t)) throw std::runtime_error("sim: finger thinner than its pad");
        const double inward = side == 0 ? 1.0 : -1.0;  // closing direction along TCP y
        // Finger body: the finger box without its pad layer.
        Eigen::Isometry3d T_tcp_f = Tb;
        T_tcp_f.translation().y() -= inward * 0.5 * pad_t;
        const Eigen::Vector3d fsize(size.x(), size.y() - pad_t, size.z());
        finger_body_[side] = dBodyCreate(world_);
        dMass m;
        dMassSetBoxTotal(&m, params_.finger_mass_kg, fsize.x(), fsize.y(), fsize.z());
        dBodySetMass(finger_body_[side], &m);
        set_body_pose(finger_body_[side], W_tcp * T_tcp_f);
        add_box(finger_body_[side], Eigen::Isometry3d::Identity(), fsize, ID_FINGER0 + side, 1);

        // Pad body, centred on the TCP's z and x, its face at y = -+width/2.
        const double fz_lo = Tb.translation().z() - 0.5 * size.z(), fz_hi = Tb.translation().z() + 0.5 * size.z();
        const double half_z = std::min(-fz_lo, fz_hi);  // room around the TCP height along z
        const double pad_side = std::min(size.x(), 2.0 * half_z) / std::sqrt(2.0);
        if (!(pad_side > 0)) throw std::runtime_error("sim: fingers do not reach the TCP height");
        Eigen::Isometry3d T_tcp_p = Eigen::Isometry3d::Identity();
        T_tcp_p.translation() = Eigen::Vector3d(Tb.translation().x(), -inward * (0.5 * width_m + 0.5 * pad_t), 0.0);
        const Eigen::Vector3d psize(pad_side, pad_t, pad_side);
        pad_body_[side] = dBodyCreate(world_);
        dMassSetBoxTotal(&m, params_.pad_mass_kg, psize.x(), psize.y(), psize.z());
        dBodySetMass(pad_body_[side], &m);
        set_body_pose(pad_body_[side], W_tcp * T_tcp_p);
        add_box(pad_body_[side], Eigen::Isometry3d::Identity(), psize, ID_PAD0 + side, 1);

        // Slider along the closing direction: position grows as the finger closes.
        const Eigen::Vector3d ax = W_tcp.linear() * Eigen::Vector3d(0, inward, 0);
        dJointID s = dJointCreateSlider(world_, nullptr);
        dJointAttach(s, finger_body_[side], hand);
        dJointSetSliderAxis(s, ax.x(), ax.y(), ax.z());
        dJointSetSliderParam(s, dParamLoStop, 0.5 * (width_m - gp_.width_max_m));
        dJointSetSliderParam(s, dParamHiStop, 0.5 * width_m);
        dJointSetSliderParam(s, dParamFMax, params_.finger_force_n);
        dJointSetSliderParam(s, dParamVel, 0.0);
        dJointSetFeedback(s, &slider_fb_[side]);
        slider_[side] = s;

        // Pad hinge about TCP y (same sense for both pads: rotation r of the gripper).
        const Eigen::Vector3d y = W_tcp.linear().col(1);
        const Eigen::Vector3d a = (W_tcp * T_tcp_p).translation();
        dJointID h = dJointCreateHinge(world_, nullptr);
        dJointAttach(h, pad_body_[side], finger_body_[side]);
        dJointSetHingeAnchor(h, a.x(), a.y(), a.z());
        dJointSetHingeAxis(h, y.x(), y.y(), y.z());
        // Mechanical stops a little beyond the commandable range (commands are
        // clamped to +-rot_limit), so the servo never fights a stop.
        dJointSetHingeParam(h, dParamLoStop, -gp_.rot_limit_rad - params_.pad_stop_margin_rad);
        dJointSetHingeParam(h, dParamHiStop, gp_.rot_limit_rad + params_.pad_stop_margin_rad);
        dJointSetHingeParam(h, dParamFMax, params_.pad_torque_max_n_m);
        dJointSetHingeParam(h, dParamVel, 0.0);
        pad_hinge_[side] = h;
    }
}

// A per-piece model error value, or the nominal one when none is given.
static double per_piece(const std::vector<double> &v, size_t i, double nominal)
{
    if (v.empty()) return nominal;
    if (i >= v.size()) throw std::runtime_error("sim: model error given for fewer pieces than the scene has");
    return v[i];
}

void World::build_pieces()
{
    body_first_piece_ = (int)body_names_.size();
    const double cube = scene_.cube;
    const double edge = cube - params_.piece_shrink_m;
    if (!(edge > 0)) throw std::runtime_error("sim: piece_shrink_m >= cube edge");
    for (size_t i = 0; i < scene_.pieces.size(); i++) {
        const scene::PieceSpec &spec = scene_.pieces[i];
        const part_t *sp = &scene_.part(spec.piece);
        Piece pc;
        pc.name = spec.piece;
        // Composite mass of nominal cells, reference point = piece frame.
        dMass m;
        dMassSetZero(&m);
        for (int c = 0; c < sp->num_cells; c++) {
            dMass mc;
            dMassSetBox(&mc, params_.piece_density_kg_m3 * per_piece(params_.piece_mass_scale, i, 1.0), cube, cube, cube);
            dMassTranslate(&mc, cube * sp->cells[c][0], cube * sp->cells[c][1], cube * sp->cells[c][2]);
            dMassAdd(&m, &mc);
        }
        pc.com_in_piece = Eigen::Vector3d(m.c[0], m.c[1], m.c[2]);
        pc.mass_kg = m.mass;
        dMassTranslate(&m, -m.c[0], -m.c[1], -m.c[2]);
        pc.body = dBodyCreate(world_);
        dBodySetMass(pc.body, &m);
        Eigen::Isometry3d T_piece_body = Eigen::Isometry3d::Identity();
        T_piece_body.translation() = pc.com_in_piece;
        set_body_pose(pc.body, spec.start * T_piece_body);
        if (params_.piece_auto_disable) {
            dBodySetAutoDisableFlag(pc.body, 1);
            dBodySetAutoDisableLinearThreshold(pc.body, params_.sleep_lin_m_s);
            dBodySetAutoDisableAngularThreshold(pc.body, params_.sleep_ang_rad_s);
            dBodySetAutoDisableSteps(pc.body, params_.sleep_steps);
            dBodySetAutoDisableTime(pc.body, 0);
            dBodySetAutoDisableAverageSamplesCount(pc.body, (unsigned)params_.sleep_average_samples);
        } else {
            dBodySetAutoDisableFlag(pc.body, 0);
        }
        const int id = (int)body_names_.size();
        body_names_.push_back(std::string("piece:") + spec.piece);
        const Eigen::Vector3d goal_r2 = spec.goal.linear().row(2).transpose();
        pc.full_axis = vertical_axis(goal_r2.data());
        Eigen::Vector3d size(edge, edge, edge);
        size[pc.full_axis] = cube;
        size += Eigen::Vector3d::Constant(per_piece(params_.piece_cell_delta_m, i, 0.0));
        pc.mu = per_piece(params_.piece_mu, i, params_.contact_mu);
        for (int c = 0; c < sp->num_cells; c++) {
            Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
            T.translation() = cube * Eigen::Vector3d(sp->cells[c][0], sp->cells[c][1], sp->cells[c][2]) - pc.com_in_piece;
            add_box(pc.body, T, size, id, 0);
        }
        pieces_.push_back(pc);
    }
}

// ---------------------------------------------------------------- commands
void World::set_arm_setpoint(const double q_rad[UR5E_DOF], const double qd_rad_s[UR5E_DOF])
{
    for (int i = 0; i < UR5E_DOF; i++) {
        q_sp_[i] = clampd(q_rad[i], scene_.arm->q_min_rad[i], scene_.arm->q_max_rad[i]);
        qd_sp_[i] = qd_rad_s ? qd_rad_s[i] : 0.0;
    }
    t_sp_ = time_s_;
}

void World::set_gripper_setpoint(double width_m, double rot_rad, double rot_rate_rad_s, double force_n)
{
    grip_width_cmd_m_ = clampd(width_m, 0.0, gp_.width_max_m);
    grip_rot_cmd_rad_ = clampd(rot_rad, -gp_.rot_limit_rad, gp_.rot_limit_rad);
    grip_rot_rate_cmd_ = rot_rate_rad_s;
    grip_force_cmd_n_ = force_n > 0 ? std::min(force_n, params_.finger_force_max_n) : params_.finger_force_n;
}

void World::set_piece_pose(int i, const Eigen::Isometry3d &T_world_piece)
{
    Eigen::Isometry3d T_piece_body = Eigen::Isometry3d::Identity();
    T_piece_body.translation() = pieces_[i].com_in_piece;
    set_body_pose(pieces_[i].body, T_world_piece * T_piece_body);
    dBodySetLinearVel(pieces_[i].body, 0, 0, 0);
    dBodySetAngularVel(pieces_[i].body, 0, 0, 0);
    dBodyEnable(pieces_[i].body);
    set_from_outside_ = true;
}

void World::set_piece_velocity(int i, const Eigen::Vector3d &v_m_s, const Eigen::Vector3d &w_rad_s)
{
    dBodySetLinearVel(pieces_[i].body, v_m_s.x(), v_m_s.y(), v_m_s.z());
    dBodySetAngularVel(pieces_[i].body, w_rad_s.x(), w_rad_s.y(), w_rad_s.z());
    dBodyEnable(pieces_[i].body);
    set_from_outside_ = true;
}

// ---------------------------------------------------------------- state access
Eigen::Isometry3d World::piece_pose(int i) const
{
    Eigen::Isometry3d T_piece_body = Eigen::Isometry3d::Identity();
    T_piece_body.translation() = pieces_[i].com_in_piece;
    return body_pose(pieces_[i].body) * T_piece_body.inverse();
}

Eigen::Vector3d World::piece_lin_vel(int i) const
{
    const dReal *v = dBodyGetLinearVel(pieces_[i].body);
    return Eigen::Vector3d(v[0], v[1], v[2]);
}

Eigen::Vector3d World::piece_ang_vel(int i) const
{
    const dReal *w = dBodyGetAngularVel(pieces_[i].body);
    return Eigen::Vector3d(w[0], w[1], w[2]);
}

Eigen::Isometry3d World::link_frame(int i) const
{
    if (i <= 0) return scene_.robot_base;
    return body_pose(links_[i].body) * links_[i].T_link_body.inverse();
}

Eigen::Isometry3d World::tcp_pose() const { return link_frame(UR5E_DOF) * T_flange_tcp_; }

}  // namespace sim
