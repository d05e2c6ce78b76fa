// The sim's physics world: ODE 0.16 (double precision) model of the UR5e,
// the two-DOF gripper, the table, the obstacles and the Soma pieces of one
// scene. No bus in here: the CAN node and the LCM publisher (sim_can.hpp,
// sim_lcm.hpp) and the tests drive a World through its setpoints and read its
// state, so the physics can be built and stepped on its own.
//
// Per step (1 kHz): servo laws -> collide (contacts merged, then joints
// created) -> dWorldStep(h) -> contact group emptied -> state read back and the
// unplanned-contact monitor updated. See sim/README.md for the model and the
// reasons behind every number in WorldParams.
#pragma once

#include <ode/ode.h>

#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

#include "scene/scene.hpp"
#include "sim_monitor.hpp"

extern "C" {
#include "kin/gripper.h"
#include "kin/ur5e_dyn.h"
#include "kin/ur5e_geom.h"
#include "kin/ur5e_kin.h"
#include "soma/soma.h"
}

namespace sim {

// Every tunable of the model, with its unit. The defaults are the values the
// notes in /work/shared/notes/ode-grasp.md measured to hold friction grasps.
struct WorldParams {
    // --- world ---
    double step_s = 1e-3;              // physics step h [s] (1 kHz)
    double world_erp = 0.2;            // world error reduction parameter [-]
    double world_cfm = 1e-8;           // world constraint force mixing [-]; 1e-10 gave LCP failures
    double gravity_m_s2 = UR5E_GRAVITY_M_S2;  // magnitude, along world -z [m/s^2]
    // --- contacts ---
    double contact_mu = 1.0;           // Coulomb friction coefficient (dContactApprox1) [-]
    double contact_soft_erp = 0.2;     // contact ERP [-]
    double contact_soft_cfm = 1e-5;    // contact CFM [-]
    // Finger pad contacts are softer (a rubber pad): with the stiff CFM a piece
    // held off its centre of mass crept ~2 deg/s about the approach axis while
    // the base and the wrist turned together (contact points coming and going
    // each step); 1e-4 holds it to 0.001 deg. About 10 um of pad compression
    // at the nominal squeeze. [-]
    double pad_contact_soft_cfm = 1e-4;
    // Static friction at the position level in the grip ("friction anchors",
    // as in PhysX or Bullet): while a piece is held, each pad contact's
    // friction rows ask for a small relative surface velocity (ODE's
    // dContactMotion1) that takes the piece back to where it sat on that pad
    // when the grip closed. ODE's friction acts on velocities only, and
    // first-order integration of two bodies turning together lets the piece
    // walk in the grip (0.3 deg over a 2 rad swing of the arm, 1.3 deg in
    // formation 4's carry of P, proportional to the step). The forces are
    // still the contacts' and bounded by mu times the normal force: a grip
    // that is overloaded slips, and beyond grip_anchor_slip_m the anchor
    // moves to the new place (counted in WorldStats::grip_anchor_slips).
    bool grip_anchor = true;
    double grip_anchor_rate_1_s = 50.0;      // correction rate: relative speed = rate x offset [1/s]
    double grip_anchor_vel_max_m_s = 0.01;   // ... at most this [m/s]
    double grip_anchor_slip_m = 0.5e-3;      // offsets beyond this are a slip: re-anchor [m]
    int contacts_per_pair = 4;         // contact points per geom pair (2 lets parts rock)
    double merge_dist_m = 1e-5;        // contacts of one body pair closer than this ... [m]
    double merge_cos = 0.9999;         // ... with normals this parallel are one contact [-]
    // Contact reduction, as in Bullet's persistent manifolds: of one body
    // pair's contacts with (nearly) one normal, keep the four that span the
    // contact patch (deepest, farthest from it, largest triangle, largest
    // quadrilateral). A piece lying on the table on four cells touches it at
    // 16 points; the LCP's cost grows with the cube of its rows, and four
    // points hold it the same (same total normal force and friction bound).
    bool reduce_contacts = true;
    double reduce_cos = 0.999;         // normals this parallel belong to one patch [-]
    double max_correcting_vel_m_s = 0.1; // dWorldSetContactMaxCorrectingVel; 0 = ODE default (unbounded)
    // A blow-up (non-physical speed, a body thrown out of the cell, a NaN)
    // ends the run as an error, never as a result (World::blowup()).
    double blowup_speed_m_s = 10.0;    // piece speed no real cell reaches (TCP <= ~3 m/s) [m/s]
    double blowup_spin_rad_s = 200.0;  // piece angular speed [rad/s]
    double blowup_distance_m = 5.0;    // piece farther than this from the world origin [m]
    double blowup_through_table_m = 0.05;  // piece this far below the table's top, over the table [m]
    double surface_layer_m = 0.0;      // dWorldSetContactSurfaceLayer [m] (0 as in the notes)
    // --- pieces ---
    double piece_density_kg_m3 = SOMA_DENSITY_KG_M3;  // wood (common/soma)
    // Cell geoms are piece_shrink_m shorter than the cell edge sideways, so
    // that neighbours touch without interpenetrating (a gap of
    // piece_shrink_m), and full height along the piece axis that is vertical
    // at its goal, so that stacks at the goal keep their nominal heights.
    // The table's collision box is piece_shrink_m / 2 higher than the
    // scene's, and a piece resting on it on a full-height axis gets that
    // much contact surface layer: every piece rests on the table at its
    // nominal height in any orientation. (Uniformly shrunk cells sat 0.25
    // mm low on the table and 0.5 mm low per layer: a side grasp turned the
    // 0.25 mm into a sideways error at the goal, a piece resting on the
    // table and on another piece tilted ~1 deg, and either closed the gap to
    // a neighbour and pushed it.) [m]
    double piece_shrink_m = 0.5e-3;
    // Model error (issue 15; sim --perturb-cells/-friction/-mass/-grip-force,
    // sim_perturb.hpp), per piece in scene order; empty: nominal. Cells grown
    // on every edge by [m]; mass x [-]; the Coulomb coefficient of every
    // contact the piece makes (the lower of two pieces') [-].
    std::vector<double> piece_cell_delta_m, piece_mass_scale, piece_mu;
    // Resting pieces are put to sleep (ODE auto-disable) so that they cost
    // nothing; a contact from any awake body wakes them in the same step.
    bool piece_auto_disable = true;
    double sleep_lin_m_s = 0.5e-3;     // COM speed below which a piece may sleep [m/s]
    double sleep_ang_rad_s = 0.005;    // angular speed below which it may sleep [rad/s]
    int sleep_steps = 100;             // ... for this many consecutive steps [steps]
    int sleep_average_samples = 20;    // speeds averaged over this many steps [steps]: a piece
                                       // standing on two cells bobs ~10 um with a 10-step period,
                                       // which averages out over 20
    // --- arm servo (velocity motor with position feedback, per joint) ---
    double joint_kp_1_s = 50.0;        // motor rate = qd_ff + kp * (q_sp - q) [1/s]
    // Rate, deceleration and torque of each joint come from the scene's arm
    // table (common/kin/ur_model.h, robot.model), times these factors [-].
    double joint_servo_vel_factor = 1.25;  // motor rate clamp: this times the joint's speed limit
    double joint_servo_acc_factor = 2.0;   // feedback decelerates within this times its acceleration limit
    double joint_torque_factor = 1.0;      // motor FMax: this times the joint's torque limit
    double setpoint_extrapolate_max_s = 0.01;  // q_sp + qd_ff * age, age clamped to this [s]
    // --- gripper ---
    // The palm and the finger sliders sit on a kinematic "wrist" body that
    // follows link 6 each step (the notes' kinematic palm): the gripper and a
    // held piece form their own island, so the LCP of the arm does not grow
    // with the grasp. The gripper's masses are lumped into link 6 (the arm
    // does not feel a held piece's ~1 N). false: palm geoms on link 6 and the
    // sliders jointed to it (one island).
    bool kinematic_wrist = true;
    // With a kinematic wrist, what the gripper's bodies and the palm's
    // contacts exert on it (a held piece's weight, a push on a neighbour, an
    // obstacle) is applied to link 6 one step later, less the finger and pad
    // weights already lumped into link 6: the joint torques then feel the
    // hand's contacts as a real arm's would (contact detection, issue 14).
    bool hand_wrench_to_arm = true;
    int palm_contact_feedback_capacity = 64;  // palm contacts whose force is read per step [count]
    double palm_mass_kg = GRIPPER_PALM_MASS_KG;     // palm + actuators, added to link 6 [kg] (common/kin/ur5e_dyn.h)
    double finger_mass_kg = GRIPPER_FINGER_MASS_KG; // each finger body [kg]
    double pad_mass_kg = GRIPPER_PAD_MASS_KG;       // each pad body [kg]
    double pad_thickness_m = 0.004;    // pad layer at the finger's inner face, along TCP y [m]
    double finger_speed_m_s = 0.05;    // finger motor rate clamp [m/s]
    double finger_kp_1_s = 50.0;       // finger rate = kp * (target - pos) [1/s]
    double finger_force_n = 20.0;      // nominal squeeze force per finger (motor FMax) [N]
    double finger_force_max_n = 40.0;  // FMax after the centring bias, upper clamp [N]
    double grip_force_scale = 1.0;     // the squeeze applied per newton commanded (model error) [-]
    double centring_k_n_m = 2e4;       // centring bias on grip-centre offset [N/m]
    double centring_d_n_s_m = 100.0;   // centring bias on its rate [N s/m]
    // A finger's FMax never drops below this fraction of the squeeze force:
    // a finger with no force is free, and the arm's own accelerations (2.8
    // rad/s about the base) would slide it shut while the hand is open.
    double centring_force_floor_fraction = 0.5;
    double pad_kp_1_s = 50.0;          // pad rate = r_rate_cmd + kp * (r_cmd - r) [1/s]
    double pad_torque_max_n_m = 2.0;   // pad motor FMax [N m]
    double pad_rate_max_rad_s = 3.0;   // pad motor rate clamp [rad/s]
    double pad_stop_margin_rad = 0.05; // pad hinge stops this far beyond +-rot_limit [rad]
    // --- capacities (memory taken at create time) ---
    int contact_capacity = 4096;       // contacts per step; more are dropped and counted
    // --- unplanned-contact monitor ---
    MonitorParams monitor;
};

// Arm state read back after each step.
struct ArmState {
    std::array<double, UR5E_DOF> q_rad{};        // joint angles (unwrapped) [rad]
    std::array<double, UR5E_DOF> qd_rad_s{};     // joint rates [rad/s]
    std::array<double, UR5E_DOF> torque_n_m{};   // motor torque about each axis last step [N m]
    // Its time integral since the start: a drive reports the mean torque
    // over its sample period, not the last 1 ms step (the velocity motor
    // accelerates in the first step of a tick and coasts in the next).
    std::array<double, UR5E_DOF> torque_int_n_m_s{};  // [N m s]
};

// Gripper state read back after each step.
struct GripperState {
    double width_m = 0;          // opening between the pad faces [m]
    double width_rate_m_s = 0;   // d(width)/dt [m/s]
    double rot_rad = 0;          // pad rotation about TCP y (mean of the two pads) [rad]
    double rot_rate_rad_s = 0;   // [rad/s]
    double centre_offset_m = 0;  // grip centre minus palm centre along TCP y [m]
    double force_n = 0;          // mean finger motor force last step [N]
    bool stalled = false;        // closing on something: commanded narrower, fingers not moving
    int held_piece = -1;         // index of the piece the fingers are closed on, or -1
};

// One release of a held piece: the press of the piece on its support (the
// vertical force from the table or the pieces under it, not the pads) while
// the hand held it. A set-down that pushes the piece into its support shows
// in press_n; the pick (the piece still resting) is kept apart.
struct SetDown {
    int piece = -1;              // pieces_ index
    double t_s = 0;              // sim time of the release (last held step) [s]
    double press_n = 0;          // largest upward support force on the piece from lift-off to release [N]
    double pick_press_n = 0;     // the same before lift-off, at the pick [N]
    bool airborne = false;       // the piece has been off every support during the hold
    // The drop: the piece's height when the grip stopped squeezing (the
    // release command) above the height it came to rest at after it [m];
    // NaN until it has come to rest. Release height minus tracking error and sag.
    double z_release_m = NAN;
    double drop_m = NAN;
};

// Counters of the physics itself, for the report.
struct WorldStats {
    long steps = 0;              // physics steps taken
    long contacts_made = 0;      // contact joints created, all steps
    long contacts_merged = 0;    // duplicate contacts removed by merging, all steps
    long contacts_reduced = 0;   // contacts left out by the four-point reduction, all steps
    long contacts_dropped = 0;   // contacts beyond contact_capacity, all steps
    long grip_anchor_slips = 0;  // held piece slipped beyond grip_anchor_slip_m on a pad (re-anchored)
    long ode_messages = 0;       // ODE dMessage/dDebug calls (e.g. "LCP internal error")
    bool blown_up = false;       // a piece left the physical: see blowup_text
    double blowup_time_s = 0;    // sim time of the first such step [s]
    std::string blowup_text;     // "piece B speed 412 m/s (bound 10 m/s)" 
    double step_wall_s = 0;      // wall-clock time spent inside step() [s]
    double step_cpu_s = 0;       // CPU time of the calling thread inside step() [s]
};

class World {
public:
    // Builds the whole world for the scene with the arm at scene.home and the
    // gripper open at width_m (<= gripper.width_max_m). Throws std::runtime_error
    // on a model inconsistency (e.g. an unknown piece).
    World(const scene::Scene &scene, const WorldParams &params, double gripper_width_m);
    ~World();
    World(const World &) = delete;
    World &operator=(const World &) = delete;

    // --- commands (hold until replaced) ---
    // Joint position setpoint [rad] with velocity feedforward [rad/s]; clamped
    // to the joint limits. The servo extrapolates q_sp + qd_ff * (t - t_set).
    void set_arm_setpoint(const double q_rad[UR5E_DOF], const double qd_rad_s[UR5E_DOF]);
    // Gripper: target opening [m] (anything narrower than a piece squeezes it
    // with finger_force_n), pad rotation [rad] (clamped to +-rot_limit) and its
    // rate feedforward [rad/s]. force_n <= 0 keeps the nominal force.
    void set_gripper_setpoint(double width_m, double rot_rad, double rot_rate_rad_s, double force_n);

    // One physics step of params().step_s.
    void step();
    // n steps.
    void step_n(long n);

    // --- state ---
    double time_s() const { return time_s_; }
    const ArmState &arm() const { return arm_; }
    const GripperState &gripper() const { return grip_; }
    const WorldStats &stats() const { return stats_; }
    // The first non-physical state seen after a step (WorldParams blowup_*), or nullptr.
    const char *blowup() const { return stats_.blown_up ? stats_.blowup_text.c_str() : nullptr; }
    const WorldParams &params() const { return params_; }
    const scene::Scene &scene() const { return scene_; }
    const Monitor &monitor() const { return monitor_; }
    const std::vector<SetDown> &set_downs() const { return set_downs_; }
    Monitor &monitor() { return monitor_; }

    // Pose of the piece frame (scene convention: origin at the centre of cell
    // (0,0,0)) in the world, from the rigid body's pose.
    int num_pieces() const { return (int)pieces_.size(); }
    char piece_name(int i) const { return pieces_[i].name; }
    Eigen::Isometry3d piece_pose(int i) const;
    Eigen::Vector3d piece_lin_vel(int i) const;   // of its COM [m/s]
    Eigen::Vector3d piece_ang_vel(int i) const;   // [rad/s]
    double piece_mass_kg(int i) const { return pieces_[i].mass_kg; }
    // Place piece i at a pose with zero velocity (tests).
    void set_piece_pose(int i, const Eigen::Isometry3d &T_world_piece);
    // Sets piece i's COM velocity [m/s] and angular velocity [rad/s] (world frame) and wakes it.
    void set_piece_velocity(int i, const Eigen::Vector3d &v_m_s, const Eigen::Vector3d &w_rad_s);

    // Link frame i (0 = base .. 6 = flange) in the world, from the bodies.
    Eigen::Isometry3d link_frame(int i) const;
    // TCP frame in the world (flange body pose times the gripper's TCP offset).
    Eigen::Isometry3d tcp_pose() const;
    // Pad body pose in the world, side 0 at TCP -y, 1 at +y (tests: slip in the grip).
    Eigen::Isometry3d pad_pose(int side) const { return body_pose(pad_body_[side & 1]); }
    // Robot base in the world (scene.robot_base).
    const Eigen::Isometry3d &base_pose() const { return scene_.robot_base; }

    // Names of the monitored bodies (index = Monitor body id), for reports.
    const std::vector<std::string> &body_names() const { return body_names_; }

private:
    // What a geom belongs to; stored in dGeomSetData.
    struct GeomTag {
        int body_id;       // Monitor body id (see sim_monitor.hpp)
        int robot;         // 1 for arm / gripper geoms (never collided with each other)
    };
    struct Link {
        dBodyID body = nullptr;
        Eigen::Isometry3d T_link_body = Eigen::Isometry3d::Identity();  // body (COM) frame in the link frame
    };
    struct Piece {
        char name = '?';
        dBodyID body = nullptr;
        Eigen::Vector3d com_in_piece = Eigen::Vector3d::Zero();  // COM in the piece frame [m]
        double mass_kg = 0;
        int full_axis = 2;   // piece-frame axis the cells are full height along (vertical at the goal)
        double mu = 1.0;     // Coulomb coefficient of its contacts (WorldParams::piece_mu) [-]
    };
    struct RawContact {
        dContactGeom geom;  // as returned by dCollide
        dBodyID b1, b2;     // bodies of geom.g1, geom.g2 (0 for static)
        int keep;           // 1 unless merged into another
    };

    void reduce_patches(int s, int e);
    double body_mu(int body_id) const;  // friction coefficient of a monitor body's contacts
    void build_world();
    void build_static();
    void build_arm();
    void build_gripper(double width_m);
    void build_pieces();
    dGeomID place_geom(dGeomID g, dBodyID body, const Eigen::Isometry3d &T, int body_id, int robot);
    dGeomID add_box(dBodyID body, const Eigen::Isometry3d &T_body_geom, const Eigen::Vector3d &size,
                    int body_id, int robot);
    dGeomID add_capsule(dBodyID body, const Eigen::Isometry3d &T_body_geom, double radius, double length,
                        int body_id, int robot);
    void apply_controls();
    void collide();
    static void near_callback(void *data, dGeomID g1, dGeomID g2);
    void near(dGeomID g1, dGeomID g2);
    void merge_and_create_contacts();
    void read_state();
    // True (and stats_ set) on the first non-physical state in the pieces'
    // poses and speeds pose/lv/av (read_state's) and the arm's state.
    bool check_blowup(const std::vector<Eigen::Isometry3d> &pose, const std::vector<Eigen::Vector3d> &lv,
                      const std::vector<Eigen::Vector3d> &av);
    void read_piece_state();   // scratch_pose_, scratch_lv_, scratch_av_ from the bodies
    bool through_table(const Eigen::Vector3d &p) const;

    Eigen::Isometry3d body_pose(dBodyID b) const;
    void set_body_pose(dBodyID b, const Eigen::Isometry3d &T);

    scene::Scene scene_;
    WorldParams params_;
    gripper_params_t gp_{};

    dWorldID world_ = nullptr;
    dSpaceID space_ = nullptr;
    dJointGroupID contact_group_ = nullptr;

    std::vector<GeomTag> tags_;      // reserved at create time; geoms point into it
    std::vector<dGeomID> geoms_;     // every geom, in creation order (destroyed in reverse)
    std::vector<std::string> body_names_;

    std::array<Link, UR5E_DOF + 1> links_{};                 // [0] unused (base is static)
    std::array<dJointID, UR5E_DOF> hinges_{};                // joint i+1
    std::array<dJointFeedback, UR5E_DOF> hinge_fb_{};
    std::array<Eigen::Vector3d, UR5E_DOF> hinge_arm_pre_{};  // link COM - anchor before the step [m]
    std::array<Eigen::Vector3d, UR5E_DOF> hinge_axis_pre_{}; // joint axis before the step
    std::array<double, UR5E_DOF> q_home_{};                  // q at build [rad]
    std::array<double, UR5E_DOF> hinge_raw_prev_{};          // last dJointGetHingeAngle [rad]
    std::array<double, UR5E_DOF> q_sp_{}, qd_sp_{};          // setpoint [rad], [rad/s]
    double t_sp_ = 0;                                        // time the setpoint arrived [s]

    // Gripper: index 0 the finger at -y (closes towards +y), 1 the one at +y.
    dBodyID wrist_ = nullptr;        // kinematic wrist (kinematic_wrist), else null
    // The table's top as a plane, outside the space: pieces over the table
    // collide with it instead of the table's box (see World::near).
    dGeomID table_geom_ = nullptr, table_plane_ = nullptr;
    Eigen::Vector3d link6_v_prev_ = Eigen::Vector3d::Zero(), link6_w_prev_ = Eigen::Vector3d::Zero();
    void update_wrist();
    void read_hand_wrench();     // sim_hand.cpp: hand_f_, hand_t_ from this step's joint feedback
    void apply_hand_wrench();    // ... added to link 6 before the next step
    void palm_contact_feedback(dJointID j, dBodyID b1);  // contact j touches the wrist body: read its force
    std::vector<dJointFeedback> palm_fb_;     // capacity palm_contact_feedback_capacity, reserved at create
    std::vector<char> palm_fb_is_b1_;         // the wrist is body 1 of that contact
    size_t num_palm_fb_ = 0;                  // used this step
    std::array<Eigen::Vector3d, 4> hand_body_v_prev_{};  // fingers' and pads' velocities last step [m/s]
    bool hand_v_prev_valid_ = false;
    Eigen::Vector3d hand_f_ = Eigen::Vector3d::Zero(), hand_t_ = Eigen::Vector3d::Zero();  // on the wrist, about its origin [N], [N m]
    std::array<dBodyID, 2> finger_body_{};
    std::array<dBodyID, 2> pad_body_{};
    std::array<dJointID, 2> slider_{};
    std::array<dJointID, 2> pad_hinge_{};
    std::array<dJointFeedback, 2> slider_fb_{};
    double width0_m_ = 0;            // opening at build (slider position 0) [m]
    double centre_offset_prev_m_ = 0;     // grip centre offset at the previous step [m]
    bool centre_offset_prev_valid_ = false;  // false until one step has set it
    Eigen::Isometry3d T_flange_tcp_ = Eigen::Isometry3d::Identity();
    double grip_width_cmd_m_ = 0, grip_rot_cmd_rad_ = 0, grip_rot_rate_cmd_ = 0, grip_force_cmd_n_ = 0;

    // Friction anchors of the held piece on each pad (WorldParams::grip_anchor).
    struct GripAnchor {
        int piece = -1;                                 // pieces_ index anchored, -1 = none
        std::array<bool, 2> valid{{false, false}};      // per pad side
        std::array<bool, 2> slipped{{false, false}};    // an offset beyond grip_anchor_slip_m last step
        std::array<Eigen::Isometry3d, 2> T_pad_piece;   // piece body in the pad body frame when anchored
        std::array<Eigen::Isometry3d, 2> M_anchor;      // this step: maps a piece point to where the anchor wants it
    };
    GripAnchor anchor_;
    void update_anchors();

    std::vector<Piece> pieces_;
    int body_first_piece_ = 0;       // monitor body id of pieces_[0]

    std::vector<RawContact> raw_;    // capacity contact_capacity
    std::vector<int> order_;         // scratch for merging, same capacity
    std::vector<int> patch_;         // scratch for the reduction, same capacity
    std::vector<dContact> made_;     // scratch, same capacity
    // Contact joints between the held piece and a non-robot body this step,
    // with their feedback (capacity contact_capacity; set-down press).
    std::vector<dJointFeedback> support_fb_;
    std::vector<char> support_held_is_1_;   // the held piece is the joint's body 1
    int num_support_ = 0;
    int press_piece_ = -1;           // piece of the hold being measured, -1 none
    SetDown press_now_;              // that hold so far
    std::vector<SetDown> set_downs_; // every release so far
    void measure_press(bool grip_closing);
    int num_raw_ = 0;
    std::vector<Eigen::Isometry3d> scratch_pose_;  // per piece, for the monitor
    std::vector<Eigen::Vector3d> scratch_lv_, scratch_av_;
    bool set_from_outside_ = true;   // a state set by set_piece_*: judged before the next collision

    Monitor monitor_;
    ArmState arm_;
    GripperState grip_;
    WorldStats stats_;
    double time_s_ = 0;
};

// Installs ODE message/debug/error handlers that count messages into a
// process-wide counter and print the first few to stderr. Called by World.
long ode_message_count();

}  // namespace sim
