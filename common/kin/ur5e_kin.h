/* UR5e kinematics: the one source of truth for the planner, the executive
 * and the sim. C99, no allocation, no global state.
 *
 * Conventions
 *  - Standard DH (Table 1 of the paper / Universal Robots' published values):
 *      i  alpha_i   a_i [m]    d_i [m]
 *      1  +pi/2     0          0.1625
 *      2   0       -0.425      0
 *      3   0       -0.3922     0
 *      4  +pi/2     0          0.1333
 *      5  -pi/2     0          0.0997
 *      6   0        0          0.0996
 *    T_{i-1,i} = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
 *  - Poses are 4x4 homogeneous transforms stored row-major in double[16]
 *    (T[4*r + c]); they place the flange frame (frame 6) in the robot base
 *    frame (frame 0) unless stated otherwise.
 *  - Joint angles in rad; lengths in m.
 */
#ifndef UR5E_KIN_H
#define UR5E_KIN_H

#ifdef __cplusplus
extern "C" {
#endif

#include "kin/ur_model.h"

/* The UR5e instance of ur_model.h: its table is UR_MODEL_UR5E (ur_models.c). */
#define UR5E_DOF UR_DOF
#define UR5E_MAX_IK_SOLUTIONS UR_MAX_IK_SOLUTIONS

/* DH parameters [m], [rad]. */
#define UR5E_DH_D     (UR_MODEL_UR5E.dh_d_m)
#define UR5E_DH_A     (UR_MODEL_UR5E.dh_a_m)
#define UR5E_DH_ALPHA (UR_MODEL_UR5E.dh_alpha_rad)

/* Joint position limits [rad]: +-2 pi for all joints except the elbow (joint 3, +-pi). */
#define UR5E_JOINT_MIN_RAD (UR_MODEL_UR5E.q_min_rad)
#define UR5E_JOINT_MAX_RAD (UR_MODEL_UR5E.q_max_rad)
/* Joint velocity limit [rad/s], every joint (pi). */
#define UR5E_JOINT_VEL_LIMIT_RAD_S (UR_MODEL_UR5E.qd_max_rad_s[0])
/* Joint acceleration limit [rad/s^2] used for time parameterisation (8). */
#define UR5E_JOINT_ACC_LIMIT_RAD_S2 (UR_MODEL_UR5E.qdd_max_rad_s2[0])
/* Joint jerk limit [rad/s^3] of time parameterisation and the executive's limit layer (400). */
#define UR5E_JOINT_JERK_LIMIT_RAD_S3 (UR_MODEL_UR5E.qddd_max_rad_s3[0])

/* Forward kinematics: flange pose in the base frame. */
void ur5e_fk(const double q[UR5E_DOF], double T_base_flange[16]);

/* All link frames: frames[0] = base (identity), frames[i] = frame i in base
 * (i = 1..6, frames[6] = flange). Used for link collision geometry. */
void ur5e_fk_frames(const double q[UR5E_DOF], double frames[UR5E_DOF + 1][16]);

/* Geometric Jacobian (6x6, row-major J[6*r + c]) of a point fixed to the
 * flange, expressed in the base frame: rows 0..2 linear velocity [m/s per
 * rad/s], rows 3..5 angular velocity. tool_in_flange is that point's frame in
 * the flange frame (only its translation matters); NULL means the flange. */
void ur5e_jacobian(const double q[UR5E_DOF], const double tool_in_flange[16], double J[36]);

/* Smallest singular value of a 6x6 Jacobian (row-major), from the smallest
 * eigenvalue of J^T J by cyclic Jacobi sweeps (no allocation). Invariant
 * under a rotation of the frame J is expressed in. Mixed units: rows 0..2
 * are m/rad, rows 3..5 rad/rad; called sigma_min [m/rad] below. */
double ur5e_sigma_min(const double J[36]);
/* 1 when ur5e_sigma_min(J) > s (s >= 0), else 0; by one Cholesky
 * factorisation of J^T J - s^2 I, several times cheaper (the planner's lines). */
int ur5e_sigma_min_above(const double J[36], double s);

/* How close to a singularity each program lets a line segment come, one set
 * of thresholds for all of them (sigma_min of the tool-point Jacobian):
 *  - the executive's controller treats a state as singular below
 *    UR5E_SIGMA_SINGULAR_M and holds instead of passing through;
 *  - the executive rejects a plan whose line segment comes below
 *    UR5E_SIGMA_LINE_ACCEPT_M anywhere (checked at load);
 *  - the planner keeps its lines above UR5E_SIGMA_LINE_PLAN_M, a margin over
 *    the executive's acceptance so that a plan is never refused for it. */
#define UR5E_SIGMA_SINGULAR_M    0.01
#define UR5E_SIGMA_LINE_ACCEPT_M 0.02
#define UR5E_SIGMA_LINE_PLAN_M   0.03

/* Analytic inverse kinematics for the flange pose. Writes every distinct
 * solution with each joint in (-pi, pi] to sols and returns their count
 * (0 when unreachable, at most 8).
 * Singular cases are defined, never NaN:
 *  - wrist (sin q5 = 0, to 1e-10): axes 4 and 6 are parallel and q6 is
 *    not determined; q6 = q6_hint (wrapped into (-pi, pi]) and q2, q3, q4
 *    absorb the rest (q5 is reported as exactly 0 or pi, once). When the
 *    arm cannot reach the pose with q6 = q6_hint, the q6 nearest to the
 *    hint with which it can is used (elbow then stretched or folded);
 *  - shoulder: the wrist point P05 (frame 5 origin) always lies at distance
 *    d4 from the plane of the arm, so it is at least d4 from the base z
 *    axis. When it is d4 away (to a relative 1e-12: the planar wrist
 *    position on the base z axis), the two shoulder branches coincide and
 *    are reported once.
 *    q1 would be undetermined only with P05 on the base z axis itself,
 *    which the d4 offset makes unreachable (ur5e_ik returns 0 there).
 *    q1_hint is accepted for API stability but cannot affect a UR5e
 *    result;
 *  - elbow (arm stretched, q3 = 0, or folded, q3 = pi; cos q3 within 1e-12
 *    of +-1): the two elbow branches coincide and are reported once.
 * Solutions closer than 1e-6 rad (max-norm, modulo 2 pi) count as one.
 * Within those tolerances of a singularity the pose is ill-conditioned: the
 * merged solution reproduces T, but may lie up to ~1e-4 rad (max-norm) from
 * each of the two exact nearby branches it stands for.
 * Returned solutions reproduce T through ur5e_fk to 1e-9 m / 1e-9 rad. */
int ur5e_ik(const double T_base_flange[16], double q1_hint, double q6_hint,
            double sols[UR5E_MAX_IK_SOLUTIONS][UR5E_DOF]);

/* The IK solution (including +-2 pi equivalents inside the joint limits)
 * nearest to q_ref in max-norm. Returns 0 and writes q_out, or -1 when no
 * solution lies within the limits. */
int ur5e_ik_nearest(const double T_base_flange[16], const double q_ref[UR5E_DOF],
                    double q_out[UR5E_DOF]);

/* 1 when every joint is within its position limit, else 0. */
int ur5e_within_limits(const double q[UR5E_DOF]);

/* Small pose helpers shared by all programs. */
void kin_mat_mul(const double A[16], const double B[16], double C[16]);  /* C = A B */
void kin_mat_inv(const double T[16], double Tinv[16]);                 /* rigid inverse */
void kin_pose_from_quat(const double p[3], const double q_wxyz[4], double T[16]);
void kin_quat_from_pose(const double T[16], double q_wxyz[4]);         /* qw >= 0 */
void kin_pose_from_rpy(const double xyz[3], const double rpy[3], double T[16]); /* URDF: Rz Ry Rx */
/* Position error [m] and rotation-angle error [rad] between two poses. */
void kin_pose_error(const double A[16], const double B[16], double *pos_err_m, double *rot_err_rad);

#ifdef __cplusplus
}
#endif
#endif
