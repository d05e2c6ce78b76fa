// Eigen <-> the row-major arrays of the C kinematics (common/kin: 4x4
// transforms as double[16]) and of ODE (dMatrix3: a 3x4 rotation, the 4th
// column unused). The one copy for the planner, the sim and the checker.
#pragma once

#include <Eigen/Geometry>

namespace kin {

// 4x4 row-major transform -> isometry (the bottom row is taken as 0 0 0 1).
inline Eigen::Isometry3d iso_from_rowmajor(const double T[16])
{
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) X.linear()(r, c) = T[4 * r + c];
        X.translation()(r) = T[4 * r + 3];
    }
    return X;
}

// Isometry -> 4x4 row-major transform, bottom row 0 0 0 1.
inline void rowmajor_from_iso(const Eigen::Isometry3d &X, double T[16])
{
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) T[4 * r + c] = X.linear()(r, c);
        T[4 * r + 3] = X.translation()(r);
    }
    T[12] = T[13] = T[14] = 0.0;
    T[15] = 1.0;
}

// Rotation -> 3x4 row-major with a zero 4th column (ODE's dMatrix3 layout).
inline void rowmajor34_from_rot(const Eigen::Matrix3d &R, double out[12])
{
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) out[4 * r + c] = R(r, c);
        out[4 * r + 3] = 0;
    }
}

// 3x4 row-major rotation (ODE's dMatrix3 layout) and a position -> isometry.
inline Eigen::Isometry3d iso_from_rot34(const double R[12], const double p[3])
{
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) X.linear()(r, c) = R[4 * r + c];
        X.translation()(r) = p[r];
    }
    return X;
}

}  // namespace kin
