/* Rotation log / exp and the 6x6 solve (see so3.h). */
#include "kin/so3.h"

#include <math.h>
#include <string.h>

#define SO3_PI 3.14159265358979323846

void kin_rot_log(const double R[9], double w[3])
{
    /* The IK polish depends on this branch bit for bit (plans are compared
     * byte for byte): keep the expressions and their order. */
    const double vx = 0.5 * (R[7] - R[5]), vy = 0.5 * (R[2] - R[6]), vz = 0.5 * (R[3] - R[1]);
    const double s = sqrt(vx * vx + vy * vy + vz * vz);   /* sin(angle) */
    const double c = 0.5 * (R[0] + R[4] + R[8] - 1.0);    /* cos(angle) */
    const double th = atan2(s, c);
    double B[9], a[3], n;
    int i, j, imax;
    if (th < SO3_PI - KIN_ROT_LOG_NEAR_PI_RAD) {
        const double k = (s > 1e-300) ? th / s : 1.0;
        w[0] = k * vx; w[1] = k * vy; w[2] = k * vz;
        return;
    }
    /* Near pi: (R + R^T)/2 - cos I = (1 - cos) a a^T; its column with the
     * largest diagonal is a times a_imax (>= 1/sqrt 3 in size), and the sign
     * of the axis is that of sin(angle) a = (vx, vy, vz). */
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++) B[3 * i + j] = 0.5 * (R[3 * i + j] + R[3 * j + i]) - (i == j ? c : 0.0);
    imax = 0;
    for (i = 1; i < 3; i++)
        if (B[4 * i] > B[4 * imax]) imax = i;
    for (i = 0; i < 3; i++) a[i] = B[3 * i + imax];
    n = sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
    if (!(n > 0.0)) { /* not a rotation matrix (e.g. NaN): the antisymmetric part as it is */
        w[0] = vx; w[1] = vy; w[2] = vz;
        return;
    }
    if (a[0] * vx + a[1] * vy + a[2] * vz < 0.0) n = -n;
    for (i = 0; i < 3; i++) w[i] = th * a[i] / n;
}

void kin_rot_exp(const double w[3], double R[9])
{
    const double th = sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
    double a, b, K2[9];
    const double K[9] = {0, -w[2], w[1], w[2], 0, -w[0], -w[1], w[0], 0};
    int r, c, k;
    if (th < 1e-8) {
        a = 1.0 - th * th / 6.0;
        b = 0.5 - th * th / 24.0;
    } else {
        a = sin(th) / th;
        b = (1.0 - cos(th)) / (th * th);
    }
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++) {
            double s = 0;
            for (k = 0; k < 3; k++) s += K[3 * r + k] * K[3 * k + c];
            K2[3 * r + c] = s;
        }
    for (r = 0; r < 9; r++) R[r] = (r % 4 == 0 ? 1.0 : 0.0) + a * K[r] + b * K2[r];
}

void kin_rot_of_pose(const double T[16], double R[9])
{
    int r, c;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++) R[3 * r + c] = T[4 * r + c];
}

int kin_solve6(const double A_in[36], const double b_in[6], double x[6])
{
    double A[6][7];
    int r, c, k;
    for (r = 0; r < 6; r++) {
        for (c = 0; c < 6; c++) A[r][c] = A_in[6 * r + c];
        A[r][6] = b_in[r];
    }
    for (c = 0; c < 6; c++) {
        int piv = c;
        for (r = c + 1; r < 6; r++)
            if (fabs(A[r][c]) > fabs(A[piv][c])) piv = r;
        if (!(fabs(A[piv][c]) > 1e-300)) return -1;
        if (piv != c)
            for (k = 0; k < 7; k++) { double t = A[c][k]; A[c][k] = A[piv][k]; A[piv][k] = t; }
        for (r = c + 1; r < 6; r++) {
            double f = A[r][c] / A[c][c];
            for (k = c; k < 7; k++) A[r][k] -= f * A[c][k];
        }
    }
    for (r = 5; r >= 0; r--) {
        double s = A[r][6];
        for (k = r + 1; k < 6; k++) s -= A[r][k] * x[k];
        x[r] = s / A[r][r];
    }
    return 0;
}
