// Convex collision queries: AABB broad phase, libccd MPR narrow phase.
//
// The margin is applied by changing the shapes themselves before the exact
// test (erode for margin >= 0, grow by a ball for margin < 0), so that exact
// face contact (pieces on the table, pieces side by side in a formation,
// pads on a piece) is decided by a clear separation of margin rather than by
// libccd's tolerances at a degenerate touching configuration.
#include "collision.hpp"

#include <ccd/ccd.h>

#include <cmath>

namespace plan {

void Shape::update_aabb()
{
    const Eigen::Matrix3d &R = T.linear();
    const Eigen::Vector3d c = T.translation();
    Eigen::Vector3d ext;
    if (kind == Box) {
        ext = R.cwiseAbs() * half;
    } else {
        ext = (R.col(2) * half_length).cwiseAbs() + Eigen::Vector3d::Constant(radius);
    }
    lo = c - ext;
    hi = c + ext;
    lo += sweep.cwiseMin(0.0);
    hi += sweep.cwiseMax(0.0);
}

Shape make_box(const Eigen::Isometry3d &T, const Eigen::Vector3d &size)
{
    Shape s;
    s.kind = Shape::Box;
    s.T = T;
    s.half = 0.5 * size;
    s.update_aabb();
    return s;
}

Shape make_capsule(const Eigen::Isometry3d &T, double radius, double length)
{
    Shape s;
    s.kind = Shape::Capsule;
    s.T = T;
    s.radius = radius;
    s.half_length = 0.5 * length;
    s.update_aabb();
    return s;
}

Shape swept(const Shape &s, const Eigen::Vector3d &v)
{
    Shape o = s;
    o.sweep += v;
    o.update_aabb();
    return o;
}

CollisionStats &collision_stats()
{
    static CollisionStats stats;
    return stats;
}

namespace {

// What libccd sees: the shape with the margin already applied.
struct CcdShape {
    Shape::Kind kind;
    Eigen::Matrix3d R;        // orientation (world)
    Eigen::Vector3d c;        // centre (world)
    Eigen::Vector3d half;     // box half edges after erosion [m]
    double radius;            // capsule radius after erosion/growth [m]
    double half_length;       // capsule half segment [m]
    double ball;              // extra ball radius (box growth) [m]
    Eigen::Vector3d sweep;    // Minkowski segment [m]
};

CcdShape prepare(const Shape &s, double margin)
{
    CcdShape o;
    o.kind = s.kind;
    o.R = s.T.linear();
    o.c = s.T.translation();
    o.half = s.half;
    o.radius = s.radius;
    o.half_length = s.half_length;
    o.ball = 0.0;
    o.sweep = s.sweep;
    const double r = 0.5 * std::fabs(margin);
    if (margin >= 0.0) {
        if (s.kind == Shape::Box)
            o.half = (s.half.array() - r).cwiseMax(0.0).matrix();
        else
            o.radius = std::max(0.0, s.radius - r);
    } else {
        if (s.kind == Shape::Box)
            o.ball = r;
        else
            o.radius = s.radius + r;
    }
    return o;
}

void support(const void *obj, const ccd_vec3_t *dir, ccd_vec3_t *out)
{
    const CcdShape &s = *static_cast<const CcdShape *>(obj);
    const Eigen::Vector3d d(dir->v[0], dir->v[1], dir->v[2]);
    const Eigen::Vector3d dl = s.R.transpose() * d;  // direction in the shape frame
    Eigen::Vector3d p;
    if (s.kind == Shape::Box) {
        Eigen::Vector3d local(dl.x() >= 0 ? s.half.x() : -s.half.x(),
                              dl.y() >= 0 ? s.half.y() : -s.half.y(),
                              dl.z() >= 0 ? s.half.z() : -s.half.z());
        p = s.c + s.R * local;
        if (s.ball > 0.0) {
            const double n = d.norm();
            if (n > 0.0) p += d * (s.ball / n);
        }
    } else {
        p = s.c + s.R.col(2) * (dl.z() >= 0 ? s.half_length : -s.half_length);
        const double n = d.norm();
        if (n > 0.0) p += d * (s.radius / n);
    }
    if (d.dot(s.sweep) > 0.0) p += s.sweep;
    out->v[0] = p.x();
    out->v[1] = p.y();
    out->v[2] = p.z();
}

void centre(const void *obj, ccd_vec3_t *out)
{
    const CcdShape &s = *static_cast<const CcdShape *>(obj);
    const Eigen::Vector3d p = s.c + 0.5 * s.sweep;
    out->v[0] = p.x();
    out->v[1] = p.y();
    out->v[2] = p.z();
}

const ccd_t &ccd_config()
{
    static const ccd_t cfg = [] {
        ccd_t c;
        CCD_INIT(&c);
        c.support1 = support;
        c.support2 = support;
        c.center1 = centre;
        c.center2 = centre;
        // Shapes here are centimetres across; margins are micrometres to
        // millimetres. A tolerance well below any margin keeps MPR exact
        // at the scale that matters.
        c.mpr_tolerance = 1e-10;
        c.max_iterations = 200;
        return c;
    }();
    return cfg;
}

}  // namespace

bool intersects(const Shape &a, const Shape &b, double margin)
{
    CollisionStats &st = collision_stats();
    st.broad_tests++;
    if (!aabb_overlap(a.lo, a.hi, b.lo, b.hi, margin)) return false;
    st.narrow_tests++;
    const CcdShape ca = prepare(a, margin);
    const CcdShape cb = prepare(b, margin);
    return ccdMPRIntersect(&ca, &cb, &ccd_config()) != 0;
}

void bounds_of(const std::vector<Shape> &S, Eigen::Vector3d &lo, Eigen::Vector3d &hi)
{
    lo = Eigen::Vector3d::Constant(INFINITY);
    hi = Eigen::Vector3d::Constant(-INFINITY);
    for (const Shape &s : S) {
        lo = lo.cwiseMin(s.lo);
        hi = hi.cwiseMax(s.hi);
    }
}

bool any_intersects(const std::vector<Shape> &A, const std::vector<Shape> &B, double margin)
{
    if (A.empty() || B.empty()) return false;
    Eigen::Vector3d alo, ahi, blo, bhi;
    bounds_of(A, alo, ahi);
    bounds_of(B, blo, bhi);
    if (!aabb_overlap(alo, ahi, blo, bhi, margin)) return false;
    for (const Shape &a : A) {
        if (!aabb_overlap(a.lo, a.hi, blo, bhi, margin)) continue;
        for (const Shape &b : B)
            if (intersects(a, b, margin)) return true;
    }
    return false;
}

}  // namespace plan
