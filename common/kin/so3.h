/* Rotation log / exp and a small dense solve: the one copy used by the IK
 * polish (ur5e_kin.c) and the executive's line controller (executive/jctrl.c).
 * Rotations are 3x3 row-major double[9]. C99, no allocation. */
#ifndef KIN_SO3_H
#define KIN_SO3_H

#ifdef __cplusplus
extern "C" {
#endif

/* Rotation vector w = axis * angle of R, angle in [0, pi] [rad]. The angle
 * comes from atan2 (accurate near 0, where acos of the trace is not); within
 * KIN_ROT_LOG_NEAR_PI_RAD of pi the axis comes from the symmetric part of R,
 * because the antisymmetric part (sin(angle) * axis) vanishes there. */
void kin_rot_log(const double R[9], double w[3]);
#define KIN_ROT_LOG_NEAR_PI_RAD 0.5   /* axis from R + R^T above pi - this, where it is the better conditioned [rad] */

/* R = exp([w]x) (Rodrigues; series below an angle of 1e-8 rad). */
void kin_rot_exp(const double w[3], double R[9]);

/* The rotation part of a row-major 4x4 pose. */
void kin_rot_of_pose(const double T[16], double R[9]);

/* Solves A x = b (A 6x6 row-major) by Gaussian elimination with partial
 * pivoting. Returns 0, or -1 when a pivot is zero or not a number (x then
 * unspecified). */
int kin_solve6(const double A[36], const double b[6], double x[6]);

#ifdef __cplusplus
}
#endif

#endif
