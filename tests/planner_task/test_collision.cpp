// Collision module against analytic answers and against an independent
// separating-axis test (boxes) and brute-force segment distance (capsules).
#include "planner/task/collision.hpp"

#include <cmath>
#include <cstdio>
#include <random>

#include "tap.h"

using namespace plan;
using Eigen::AngleAxisd;
using Eigen::Isometry3d;
using Eigen::Vector3d;

static Isometry3d at(double x, double y, double z)
{
    Isometry3d T = Isometry3d::Identity();
    T.translation() = Vector3d(x, y, z);
    return T;
}

static Isometry3d at_rot(const Vector3d &p, const Eigen::Matrix3d &R)
{
    Isometry3d T = Isometry3d::Identity();
    T.linear() = R;
    T.translation() = p;
    return T;
}

// Independent box-box test: the minimum overlap over the 15 SAT axes
// (positive: overlapping by that much along the best axis; negative:
// separated). For boxes this is the penetration depth / a separation bound.
static double sat_overlap(const Shape &a, const Shape &b)
{
    const Eigen::Matrix3d Ra = a.T.linear(), Rb = b.T.linear();
    const Vector3d d = b.T.translation() - a.T.translation();
    Vector3d axes[15];
    int n = 0;
    for (int i = 0; i < 3; i++) axes[n++] = Ra.col(i);
    for (int i = 0; i < 3; i++) axes[n++] = Rb.col(i);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            Vector3d c = Ra.col(i).cross(Rb.col(j));
            if (c.norm() > 1e-9) axes[n++] = c.normalized();
        }
    double best = INFINITY;
    for (int k = 0; k < n; k++) {
        const Vector3d &u = axes[k];
        double ra = 0, rb = 0;
        for (int i = 0; i < 3; i++) {
            ra += a.half[i] * std::fabs(Ra.col(i).dot(u));
            rb += b.half[i] * std::fabs(Rb.col(i).dot(u));
        }
        best = std::min(best, ra + rb - std::fabs(d.dot(u)));
    }
    return best;
}

// Brute-force distance between the two capsule segments (dense sampling
// refined around the best pair).
static double seg_dist_brute(const Shape &a, const Shape &b)
{
    const Vector3d a0 = a.T * Vector3d(0, 0, -a.half_length), a1 = a.T * Vector3d(0, 0, a.half_length);
    const Vector3d b0 = b.T * Vector3d(0, 0, -b.half_length), b1 = b.T * Vector3d(0, 0, b.half_length);
    double best = INFINITY, bs = 0, bt = 0;
    const int N = 200;
    for (int i = 0; i <= N; i++)
        for (int j = 0; j <= N; j++) {
            double s = (double)i / N, t = (double)j / N;
            double dd = ((a0 + s * (a1 - a0)) - (b0 + t * (b1 - b0))).norm();
            if (dd < best) { best = dd; bs = s; bt = t; }
        }
    // refine locally
    double h = 1.0 / N;
    for (int it = 0; it < 30; it++) {
        for (int i = -2; i <= 2; i++)
            for (int j = -2; j <= 2; j++) {
                double s = std::clamp(bs + i * h, 0.0, 1.0), t = std::clamp(bt + j * h, 0.0, 1.0);
                double dd = ((a0 + s * (a1 - a0)) - (b0 + t * (b1 - b0))).norm();
                if (dd < best) { best = dd; bs = s; bt = t; }
            }
        h *= 0.5;
    }
    return best;
}

int main()
{
    const double s = 0.030, eps = 1e-4;
    const Vector3d cube(s, s, s);

    tap_begin("box-box axis-aligned separations and overlaps");
    {
        Shape A = make_box(at(0, 0, 0), cube);
        for (double gap : {-5e-3, -eps, -2e-6, 0.0, 2e-6, eps, 5e-3}) {
            Shape B = make_box(at(s + gap, 0.004, -0.002), cube);
            bool expect = gap < -1e-6;  // default margin 1e-6 tolerates touching contact
            CHECK(intersects(A, B) == expect, "gap %g: got %d", gap, !expect);
            CHECK(intersects(B, A) == expect, "gap %g swapped", gap);
        }
        // margin > 0 tolerates overlap up to the margin
        Shape B = make_box(at(s - 1e-3, 0, 0), cube);
        CHECK(intersects(A, B, 0.5e-3), "1 mm overlap, 0.5 mm margin");
        CHECK(!intersects(A, B, 1.5e-3), "1 mm overlap, 1.5 mm margin");
        // margin < 0 demands clearance
        Shape C = make_box(at(s + 2e-3, 0, 0), cube);
        CHECK(intersects(A, C, -3e-3), "2 mm gap, 3 mm clearance demanded");
        CHECK(!intersects(A, C, -1e-3), "2 mm gap, 1 mm clearance demanded");
        // face contact of a stack (piece on the table)
        Shape table = make_box(at(0, 0, -0.5 * s - 0.01), Vector3d(1.0, 1.0, 0.02));
        CHECK(!intersects(A, table), "resting contact is not a collision");
        CHECK(intersects(A, table, -1e-4), "resting contact violates a clearance");
    }
    tap_end();

    tap_begin("box-box rotated (45 deg edge against a face)");
    {
        Shape A = make_box(at(0, 0, 0), cube);
        Eigen::Matrix3d R = AngleAxisd(M_PI / 4, Vector3d::UnitZ()).toRotationMatrix();
        const double touch = 0.5 * s + s / std::sqrt(2.0);  // B's edge reaches A's face
        for (double dx : {-eps, eps}) {
            Shape B = make_box(at_rot(Vector3d(touch + dx, 0, 0.01), R), cube);
            CHECK(intersects(A, B) == (dx < 0), "dx %g", dx);
        }
        // corner first: rotated about z then about the new horizontal diagonal
        Eigen::Matrix3d R2 = (AngleAxisd(std::atan(1 / std::sqrt(2.0)), Vector3d::UnitY()) *
                              AngleAxisd(M_PI / 4, Vector3d::UnitZ())).toRotationMatrix();
        Shape probe = make_box(at_rot(Vector3d::Zero(), R2), cube);
        double reach = probe.hi.x();  // half extent of the rotated cube along x
        for (double dx : {-eps, eps}) {
            Shape B = make_box(at_rot(Vector3d(0.5 * s + reach + dx, 0, 0), R2), cube);
            CHECK(intersects(A, B) == (dx < 0), "corner dx %g", dx);
        }
    }
    tap_end();

    tap_begin("box-box random poses agree with an independent SAT test");
    {
        std::mt19937_64 rng(7);
        std::uniform_real_distribution<double> U(-1, 1);
        int compared = 0, hits = 0;
        for (int i = 0; i < 3000; i++) {
            Eigen::Quaterniond qa(U(rng), U(rng), U(rng), U(rng)), qb(U(rng), U(rng), U(rng), U(rng));
            qa.normalize(); qb.normalize();
            Shape A = make_box(at_rot(Vector3d(0, 0, 0), qa.toRotationMatrix()),
                               Vector3d(0.01 + 0.05 * std::fabs(U(rng)), 0.01 + 0.05 * std::fabs(U(rng)), 0.01 + 0.05 * std::fabs(U(rng))));
            Shape B = make_box(at_rot(0.06 * Vector3d(U(rng), U(rng), U(rng)), qb.toRotationMatrix()),
                               Vector3d(0.01 + 0.05 * std::fabs(U(rng)), 0.01 + 0.05 * std::fabs(U(rng)), 0.01 + 0.05 * std::fabs(U(rng))));
            double ov = sat_overlap(A, B);
            if (std::fabs(ov) < 1e-5) continue;  // too close to call for either test
            compared++;
            hits += ov > 0;
            CHECK(intersects(A, B, 0.0) == (ov > 0), "pair %d: SAT overlap %g", i, ov);
        }
        CHECK(compared > 2500 && hits > 300 && hits < compared - 300, "coverage: %d compared, %d hits", compared, hits);
    }
    tap_end();

    tap_begin("capsule-box analytic");
    {
        Shape A = make_box(at(0, 0, 0), cube);
        const double r = 0.01, L = 0.05;
        for (double dx : {-eps, eps}) {
            // side: vertical capsule beside the +x face
            Shape C = make_capsule(at(0.5 * s + r + dx, 0.005, 0), r, L);
            CHECK(intersects(A, C) == (dx < 0), "side dx %g", dx);
            // end cap above the top face
            Shape D = make_capsule(at(0.003, -0.004, 0.5 * s + 0.5 * L + r + dx), r, L);
            CHECK(intersects(A, D) == (dx < 0), "cap dx %g", dx);
            // against the vertical edge at (+h, +h): axis parallel to it
            double a = (r + dx) / std::sqrt(2.0);
            Shape E = make_capsule(at(0.5 * s + a, 0.5 * s + a, 0), r, L);
            CHECK(intersects(A, E) == (dx < 0), "edge dx %g", dx);
        }
        // clearance semantics on a capsule
        Shape C = make_capsule(at(0.5 * s + r + 2e-3, 0, 0), r, L);
        CHECK(intersects(A, C, -3e-3) && !intersects(A, C, -1e-3), "clearance 2 mm");
    }
    tap_end();

    tap_begin("capsule-capsule analytic and brute-force segment distance");
    {
        const double r1 = 0.01, r2 = 0.02;
        Shape A = make_capsule(at(0, 0, 0), r1, 0.1);
        for (double dx : {-eps, eps}) {
            Shape P = make_capsule(at(r1 + r2 + dx, 0, 0.02), r2, 0.08);  // parallel
            CHECK(intersects(A, P) == (dx < 0), "parallel dx %g", dx);
            Isometry3d T = at(0, r1 + r2 + dx, 0.01);
            T.linear() = AngleAxisd(M_PI / 2, Vector3d::UnitY()).toRotationMatrix();
            Shape X = make_capsule(T, r2, 0.2);  // crossing along x
            CHECK(intersects(A, X) == (dx < 0), "crossing dx %g", dx);
            Shape E = make_capsule(at(0, 0, 0.05 + 0.04 + r1 + r2 + dx), r2, 0.08);  // end to end
            CHECK(intersects(A, E) == (dx < 0), "collinear dx %g", dx);
        }
        std::mt19937_64 rng(11);
        std::uniform_real_distribution<double> U(-1, 1);
        int compared = 0, hits = 0;
        for (int i = 0; i < 300; i++) {
            Eigen::Quaterniond qa(U(rng), U(rng), U(rng), U(rng)), qb(U(rng), U(rng), U(rng), U(rng));
            qa.normalize(); qb.normalize();
            Shape C1 = make_capsule(at_rot(Vector3d::Zero(), qa.toRotationMatrix()), 0.01 + 0.02 * std::fabs(U(rng)), 0.1 * std::fabs(U(rng)));
            Shape C2 = make_capsule(at_rot(0.08 * Vector3d(U(rng), U(rng), U(rng)), qb.toRotationMatrix()), 0.01 + 0.02 * std::fabs(U(rng)), 0.1 * std::fabs(U(rng)));
            double d = seg_dist_brute(C1, C2) - C1.radius - C2.radius;
            if (std::fabs(d) < 1e-5) continue;
            compared++;
            hits += d < 0;
            CHECK(intersects(C1, C2, 0.0) == (d < 0), "pair %d: distance %g", i, d);
        }
        CHECK(compared > 250 && hits > 30 && hits < compared - 30, "coverage: %d compared, %d hits", compared, hits);
    }
    tap_end();

    tap_begin("swept box is the exact hull, not its AABB");
    {
        Shape A = make_box(at(0, 0, 0), Vector3d(0.02, 0.02, 0.02));
        Shape S = swept(A, Vector3d(0.1, 0.1, 0));
        Shape beside = make_box(at(0.08, 0.0, 0), Vector3d(0.02, 0.02, 0.02));  // inside the AABB, off the path
        Shape onpath = make_box(at(0.05, 0.05, 0), Vector3d(0.02, 0.02, 0.02));
        Shape beyond = make_box(at(0.14, 0.14, 0), Vector3d(0.02, 0.02, 0.02));
        CHECK(aabb_overlap(S.lo, S.hi, beside.lo, beside.hi, 0.0), "test premise: AABBs overlap");
        CHECK(!intersects(S, beside), "box beside the diagonal path");
        CHECK(intersects(S, onpath), "box on the path");
        CHECK(!intersects(S, beyond), "box beyond the end");
        // distance from the path line to beside's centre: 0.08/sqrt(2); minus
        // both half diagonals (0.01 sqrt 2 each) leaves this clearance
        double clear = 0.08 / std::sqrt(2.0) - 2 * 0.01 * std::sqrt(2.0);
        CHECK(intersects(S, beside, -(clear + 1e-4)) && !intersects(S, beside, -(clear - 1e-4)),
              "clearance to the swept hull %g", clear);
        Shape Sc = swept(make_capsule(at(0, 0, 0), 0.01, 0.02), Vector3d(0, 0.2, 0));
        CHECK(intersects(Sc, make_box(at(0, 0.1, 0.0), cube)), "swept capsule hits a box on the path");
    }
    tap_end();

    tap_begin("broad phase rejects far pairs before the narrow phase");
    {
        CollisionStats before = collision_stats();
        std::vector<Shape> A, B;
        for (int i = 0; i < 10; i++) A.push_back(make_box(at(0.05 * i, 0, 0), cube));
        for (int i = 0; i < 10; i++) B.push_back(make_box(at(0.05 * i, 1.0, 0), cube));
        CHECK(!any_intersects(A, B), "far sets do not intersect");
        B.push_back(make_box(at(0.2, 0.01, 0), cube));
        CHECK(any_intersects(A, B), "one close box intersects");
        CollisionStats after = collision_stats();
        uint64_t narrow = after.narrow_tests - before.narrow_tests;
        CHECK(narrow >= 1 && narrow <= 3, "narrow tests %llu", (unsigned long long)narrow);
        CHECK(after.broad_tests > before.broad_tests, "broad tests counted");
    }
    tap_end();

    return tap_done();
}
