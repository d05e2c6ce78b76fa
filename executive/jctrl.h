/* Line segments: the Cartesian reference along a straight TCP line and the
 * damped-least-squares inverse-Jacobian controller that tracks it on the
 * MEASURED joint state. Pure functions on fixed-size arrays; no allocation. */
#ifndef EXEC_JCTRL_H
#define EXEC_JCTRL_H

#include "kin/ur5e_kin.h"
#include "traj.h"

typedef struct {
    double gain_pos_1_s;          /* position error feedback gain [1/s] */
    double gain_rot_1_s;          /* orientation error feedback gain [1/s] */
    double sigma_damp;            /* smallest singular value [m/rad] below which damping starts */
    double lambda_max;            /* damping at sigma_min = 0 [m/rad] */
    double sigma_singular;        /* sigma_min [m/rad] below which the state counts as singular */
    double qd_max_rad_s[UR5E_DOF];    /* joint velocity limit of the output [rad/s] */
    double qdd_max_rad_s2[UR5E_DOF];  /* joint acceleration limit of the output [rad/s^2] */
    double T_flange_tcp[16];      /* the plan's TCP in the flange frame */
    const ur_model_t *model;      /* the arm's kinematics (the plan's robot) */
} jctrl_params_t;

typedef struct {
    double pos_err_m;       /* |p_ref - p(q_meas)| [m] */
    double rot_err_rad;     /* rotation angle of R_ref R(q_meas)^T [rad] */
    double sigma_min;       /* smallest singular value of J(q_meas) [m/rad] */
    double lambda;          /* damping used [m/rad] */
    int limited;            /* 1 when the output was scaled by the velocity/acceleration limits */
} jctrl_info_t;

#define JCTRL_OK        0
#define JCTRL_SINGULAR  1   /* sigma_min < sigma_singular: output is zero velocity change (hold), report it */
#define JCTRL_EINVAL   -1   /* non-finite input */

/* Fill the parameters with the executive's defaults (exec_limits.h), for the UR5e. */
void jctrl_params_default(jctrl_params_t *p, const double T_flange_tcp[16]);
/* The arm model and its joint limits (times EXEC_PLAN_LIMIT_FRACTION). */
void jctrl_params_set_model(jctrl_params_t *p, const ur_model_t *model);

/* One controller step: joint velocity qd_out [rad/s] that drives the TCP of
 * q_meas towards T_ref (base frame) with feed-forward twist twist_ref
 * ([vx vy vz wx wy wz], base frame, m/s and rad/s). qd_prev is the previous
 * output (acceleration limiting over dt [s]). */
int jctrl_step(const jctrl_params_t *p, const double q_meas[UR5E_DOF], const double T_ref[16],
               const double twist_ref[6], const double qd_prev[UR5E_DOF], double dt, double qd_out[UR5E_DOF],
               jctrl_info_t *info);

/* TCP pose of a configuration: FK(q) T_flange_tcp. */
void jctrl_tcp_pose(const jctrl_params_t *p, const double q[UR5E_DOF], double T_base_tcp[16]);

/* Smallest singular value of the 6x6 TCP Jacobian at q [m/rad]. */
double jctrl_sigma_min(const jctrl_params_t *p, const double q[UR5E_DOF]);

/* A straight TCP line from T0 to T1: position linear, orientation along the
 * geodesic, one path parameter s with a trapezoidal profile limited by the
 * segment's speed, EXEC_LINE_ACC_M_S2 and the rotation limits. */
typedef struct {
    double T0[16], T1[16];      /* start and target TCP poses, base frame */
    double dp_m[3];             /* p1 - p0 [m] */
    double w_body_rad[3];       /* log(R0^T R1) as a rotation vector in the start frame [rad] */
    double length_m;            /* |dp| [m] */
    double angle_rad;           /* |w_body| [rad] */
    double s_vel_max;           /* path-parameter limits [1/s], [1/s^2] */
    double s_acc_max;
} line_ref_t;

/* Returns 0, or -1 for a non-finite pose or speed. */
int line_ref_init(line_ref_t *lr, const double T0[16], const double T1[16], double speed_m_s);
/* Reference pose and twist at path parameter s with ds/dt. s == 1 gives T1 exactly. */
void line_ref_eval(const line_ref_t *lr, double s, double ds_dt, double T_ref[16], double twist_ref[6]);

/* Rotation helpers (row-major 3x3 inside the 4x4 poses). */
void rot_log(const double T_a[16], const double T_b[16], double w[3]);  /* w = log(R_a^T R_b) */
void rot_error_world(const double T_ref[16], const double T_meas[16], double e[3]); /* log(R_ref R_meas^T) */

#endif
