// The world's contact handling: the broad-phase callback (raw contacts per
// body pair), merging of duplicates, reduction of large patches to four
// points, the contact joints, and the grip anchors that steer the pads'
// friction (see sim_world.hpp). The world's construction and stepping are in
// sim_world.cpp.
#include "sim_world.hpp"
#include "sim_world_internal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace sim {

static bool is_pad(int body_id) { return body_id == ID_PAD0 || body_id == ID_PAD1; }

double World::body_mu(int body_id) const
{
    const int i = body_id - body_first_piece_;
    return i >= 0 && i < (int)pieces_.size() ? pieces_[(size_t)i].mu : params_.contact_mu;
}

// ---------------------------------------------------------------- contacts
void World::near_callback(void *data, dGeomID g1, dGeomID g2) { static_cast<World *>(data)->near(g1, g2); }

void World::near(dGeomID g1, dGeomID g2)
{
    dBodyID b1 = dGeomGetBody(g1), b2 = dGeomGetBody(g2);
    if (!b1 && !b2) return;  // static vs static
    if (b1 == b2) return;
    // Nothing to solve between sleeping pieces and the static world.
    if ((!b1 || !dBodyIsEnabled(b1)) && (!b2 || !dBodyIsEnabled(b2))) return;
    const GeomTag *t1 = static_cast<const GeomTag *>(dGeomGetData(g1));
    const GeomTag *t2 = static_cast<const GeomTag *>(dGeomGetData(g2));
    if (t1->robot && t2->robot) return;  // the arm and gripper do not collide with themselves
    const int per_pair = params_.contacts_per_pair;
    if (num_raw_ + per_pair > params_.contact_capacity) {
        stats_.contacts_dropped += per_pair;
        return;
    }
    // A piece's cell over the table collides with the table's top plane:
    // ODE's box-box test returned no contact at all for some yaws of a cell
    // resting on the large, thin table box (a P on one cell, yaw 2.67 rad,
    // fell through the table from rest). Near an edge the box is kept.
    dGeomID c1 = g1, c2 = g2;
    if ((t1->body_id == ID_TABLE) != (t2->body_id == ID_TABLE) && table_plane_) {
        const bool first = t1->body_id == ID_TABLE;
        const int other = first ? t2->body_id : t1->body_id;
        dReal a[6], t[6];
        dGeomGetAABB(first ? g2 : g1, a);
        dGeomGetAABB(table_geom_, t);
        if (other >= body_first_piece_ && a[0] >= t[0] && a[1] <= t[1] && a[2] >= t[2] && a[3] <= t[3])
            (first ? c1 : c2) = table_plane_;
    }
    const int n = dCollide(c1, c2, per_pair, &raw_[(size_t)num_raw_].geom, (int)sizeof(RawContact));
    // A piece on the (raised) table along its full-height axis sinks half the
    // shrink into it: its nominal height (WorldParams::piece_shrink_m).
    double table_layer_m = 0;
    if (t1->body_id == ID_TABLE || t2->body_id == ID_TABLE) {
        const int other = t1->body_id == ID_TABLE ? t2->body_id : t1->body_id;
        if (other >= body_first_piece_) {
            const Piece &pc = pieces_[(size_t)(other - body_first_piece_)];
            const dReal *R = dBodyGetRotation(pc.body);   // 3x4 row-major: row 2 at R[8..10]
            const double r2[3] = {R[8], R[9], R[10]};
            if (vertical_axis(r2) == pc.full_axis) table_layer_m = 0.5 * params_.piece_shrink_m;
        }
    }
    for (int k = 0; k < n; k++) {
        RawContact &c = raw_[(size_t)(num_raw_ + k)];
        c.geom.g1 = g1;   // the table's box, where the plane stood in
        c.geom.g2 = g2;
        c.b1 = b1;
        c.b2 = b2;
        c.keep = 1;
        // One orientation per body pair so duplicates can be compared.
        if ((uintptr_t)c.b1 > (uintptr_t)c.b2) {
            std::swap(c.b1, c.b2);
            std::swap(c.geom.g1, c.geom.g2);
            for (int a = 0; a < 3; a++) c.geom.normal[a] = -c.geom.normal[a];
        }
        if (table_layer_m > 0) {
            c.geom.depth -= table_layer_m;
            if (c.geom.depth <= 0) c.keep = 0;
        }
    }
    num_raw_ += n;
}

void World::reduce_patches(int s, int e)
{
    // order_[s, e) are one body pair's contacts, keep 0 or 1. Each pass takes
    // the first kept, not yet visited one as a patch's seed, gathers the kept
    // contacts whose normals are within reduce_cos of it, and keeps four of
    // them. While this runs, bit 1 of keep marks a visited contact (3: kept,
    // 2: left out); the last loop clears it. Deterministic: ties go to the
    // earlier contact in order_.
    for (int seed = s; seed < e; seed++) {
        RawContact &S = raw_[(size_t)order_[(size_t)seed]];
        if (S.keep != 1) continue;
        const Eigen::Vector3d n(S.geom.normal[0], S.geom.normal[1], S.geom.normal[2]);
        int m = 0;
        for (int i = seed; i < e; i++) {
            RawContact &C = raw_[(size_t)order_[(size_t)i]];
            if (C.keep != 1) continue;
            const double dot = n.dot(Eigen::Vector3d(C.geom.normal[0], C.geom.normal[1], C.geom.normal[2]));
            if (dot < params_.reduce_cos) continue;
            C.keep = 3;   // kept, visited
            patch_[(size_t)m++] = order_[(size_t)i];
        }
        if (m <= 4) continue;
        auto P = [this](int k) {
            const dReal *p = raw_[(size_t)patch_[(size_t)k]].geom.pos;
            return Eigen::Vector3d(p[0], p[1], p[2]);
        };
        int pick[4] = {0, -1, -1, -1};
        for (int k = 1; k < m; k++)
            if (raw_[(size_t)patch_[(size_t)k]].geom.depth > raw_[(size_t)patch_[(size_t)pick[0]]].geom.depth) pick[0] = k;
        const Eigen::Vector3d a = P(pick[0]);
        double best = -1;
        for (int k = 0; k < m; k++) {
            const double d2 = (P(k) - a).squaredNorm();
            if (k != pick[0] && d2 > best) { best = d2; pick[1] = k; }
        }
        const Eigen::Vector3d b = P(pick[1]);
        best = -1;
        for (int k = 0; k < m; k++) {
            const double t = (b - a).cross(P(k) - a).squaredNorm();
            if (k != pick[0] && k != pick[1] && t > best) { best = t; pick[2] = k; }
        }
        const Eigen::Vector3d c = P(pick[2]);
        // Area of the convex hull of a, b, c and q in the patch plane: the
        // largest of the triangle and the three quadrilateral orderings.
        auto area2 = [&n](const Eigen::Vector3d &p0, const Eigen::Vector3d &p1, const Eigen::Vector3d &p2,
                          const Eigen::Vector3d &p3) {
            return std::fabs(n.dot(p0.cross(p1) + p1.cross(p2) + p2.cross(p3) + p3.cross(p0)));
        };
        best = -1;
        for (int k = 0; k < m; k++) {
            if (k == pick[0] || k == pick[1] || k == pick[2]) continue;
            const Eigen::Vector3d q = P(k);
            const double t = std::max({std::fabs(n.dot((b - a).cross(c - a))), area2(a, b, c, q), area2(a, b, q, c),
                                       area2(a, q, b, c)});
            if (t > best) { best = t; pick[3] = k; }
        }
        for (int k = 0; k < m; k++) {
            if (k == pick[0] || k == pick[1] || k == pick[2] || k == pick[3]) continue;
            raw_[(size_t)patch_[(size_t)k]].keep = 2;   // left out, visited
            stats_.contacts_reduced++;
        }
    }
    for (int i = s; i < e; i++) raw_[(size_t)order_[(size_t)i]].keep &= 1;
}

void World::merge_and_create_contacts()
{
    // Duplicate contacts (coincident points, parallel normals, same two bodies;
    // from adjacent cell geoms) make the LCP singular: keep the deepest one.
    const int n = num_raw_;
    for (int i = 0; i < n; i++) order_[(size_t)i] = i;
    std::sort(order_.begin(), order_.begin() + n, [this](int a, int b) {
        const RawContact &A = raw_[(size_t)a], &B = raw_[(size_t)b];
        if (A.b1 != B.b1) return (uintptr_t)A.b1 < (uintptr_t)B.b1;
        if (A.b2 != B.b2) return (uintptr_t)A.b2 < (uintptr_t)B.b2;
        return a < b;
    });
    const double d2max = params_.merge_dist_m * params_.merge_dist_m;
    for (int s = 0; s < n;) {
        int e = s + 1;
        const RawContact &S = raw_[(size_t)order_[(size_t)s]];
        while (e < n && raw_[(size_t)order_[(size_t)e]].b1 == S.b1 && raw_[(size_t)order_[(size_t)e]].b2 == S.b2) e++;
        for (int i = s; i < e; i++) {
            RawContact &A = raw_[(size_t)order_[(size_t)i]];
            if (!A.keep) continue;
            for (int j = i + 1; j < e; j++) {
                RawContact &B = raw_[(size_t)order_[(size_t)j]];
                if (!B.keep) continue;
                double d2 = 0, dot = 0;
                for (int a = 0; a < 3; a++) {
                    const double d = A.geom.pos[a] - B.geom.pos[a];
                    d2 += d * d;
                    dot += A.geom.normal[a] * B.geom.normal[a];
                }
                if (d2 <= d2max && dot >= params_.merge_cos) {
                    if (B.geom.depth > A.geom.depth) A.geom = B.geom;
                    B.keep = 0;
                    stats_.contacts_merged++;
                }
            }
        }
        if (params_.reduce_contacts && e - s > 4) reduce_patches(s, e);
        s = e;
    }
    for (int i = 0; i < n; i++) {
        const RawContact &c = raw_[(size_t)i];
        if (!c.keep) continue;
        dContact ct;
        std::memset(&ct, 0, sizeof ct);
        ct.surface.mode = dContactSoftERP | dContactSoftCFM | dContactApprox1;
        ct.surface.soft_erp = params_.contact_soft_erp;
        const GeomTag *t1 = static_cast<const GeomTag *>(dGeomGetData(c.geom.g1));
        const GeomTag *t2 = static_cast<const GeomTag *>(dGeomGetData(c.geom.g2));
        ct.surface.mu = std::min(body_mu(t1->body_id), body_mu(t2->body_id));
        const bool pad = is_pad(t1->body_id) || is_pad(t2->body_id);
        ct.surface.soft_cfm = pad ? params_.pad_contact_soft_cfm : params_.contact_soft_cfm;
        ct.surface.bounce = 0;
        ct.geom = c.geom;
        if (pad && anchor_.piece >= 0) {
            const bool pad_is_1 = is_pad(t1->body_id);
            const int side = (pad_is_1 ? t1->body_id : t2->body_id) - ID_PAD0;
            const int other = pad_is_1 ? t2->body_id : t1->body_id;
            if (other == body_first_piece_ + anchor_.piece && anchor_.valid[(size_t)side]) {
                const Eigen::Vector3d p(c.geom.pos[0], c.geom.pos[1], c.geom.pos[2]);
                const Eigen::Vector3d n(c.geom.normal[0], c.geom.normal[1], c.geom.normal[2]);
                Eigen::Vector3d e = anchor_.M_anchor[(size_t)side] * p - p;   // where the piece point should go
                e -= e.dot(n) * n;                                             // friction acts tangentially
                const double en = e.norm();
                if (en > params_.grip_anchor_slip_m) {
                    anchor_.slipped[(size_t)side] = true;
                } else if (en > 1e-12) {
                    const double v = std::min(params_.grip_anchor_rate_1_s * en, params_.grip_anchor_vel_max_m_s);
                    ct.surface.mode |= dContactFDir1 | dContactMotion1;
                    for (int a = 0; a < 3; a++) ct.fdir1[a] = e[a] / en;
                    // motion1 is body 1's surface velocity relative to body 2's along fdir1.
                    ct.surface.motion1 = pad_is_1 ? -v : v;
                }
            }
        }
        dJointID j = dJointCreateContact(world_, contact_group_, &ct);
        dJointAttach(j, c.b1, c.b2);
        if (wrist_ && (c.b1 == wrist_ || c.b2 == wrist_)) palm_contact_feedback(j, c.b1);
        // The held piece on its support (table, obstacle, piece): the press.
        const int held_body = grip_.held_piece >= 0 ? body_first_piece_ + grip_.held_piece : -1;
        const bool robot = t1->robot || t2->robot;
        if (held_body >= 0 && !robot && (t1->body_id == held_body || t2->body_id == held_body)) {
            dJointSetFeedback(j, &support_fb_[(size_t)num_support_]);
            // ODE's f1 is on the first non-null body (dJointAttach swaps a null body 1).
            const dBodyID hb = pieces_[(size_t)grip_.held_piece].body;
            support_held_is_1_[(size_t)num_support_] = c.b1 == hb || !c.b1;
            num_support_++;
        }
        stats_.contacts_made++;
        monitor_.touch(t1->body_id, t2->body_id, c.geom.depth);
    }
}

void World::update_anchors()
{
    const int held = params_.grip_anchor ? grip_.held_piece : -1;
    if (held != anchor_.piece) {
        anchor_.piece = held;
        anchor_.valid = {{false, false}};
        anchor_.slipped = {{false, false}};
    }
    if (held < 0) return;
    const Eigen::Isometry3d T_piece = body_pose(pieces_[(size_t)held].body);
    const Eigen::Isometry3d T_piece_inv = T_piece.inverse();
    for (size_t s = 0; s < 2; s++) {
        const Eigen::Isometry3d T_pad = body_pose(pad_body_[s]);
        if (!anchor_.valid[s] || anchor_.slipped[s]) {
            if (anchor_.slipped[s]) stats_.grip_anchor_slips++;
            anchor_.T_pad_piece[s] = T_pad.inverse() * T_piece;
            anchor_.valid[s] = true;
            anchor_.slipped[s] = false;
        }
        anchor_.M_anchor[s] = T_pad * anchor_.T_pad_piece[s] * T_piece_inv;
    }
}

void World::measure_press(bool grip_closing)
{
    // After the step: the support's upward force on the piece the hand held
    // (the one the contacts were made for); a change of hold closes a set-down.
    const int held = grip_.held_piece;
    double fz = 0;
    for (int k = 0; k < num_support_; k++) {
        const dJointFeedback &fb = support_fb_[(size_t)k];
        fz += support_held_is_1_[(size_t)k] ? fb.f1[2] : fb.f2[2];
    }
    const int now = monitor_.held_piece();
    if (held >= 0 && held == press_piece_) {
        if (num_support_ == 0) press_now_.airborne = true;
        double &peak = press_now_.airborne ? press_now_.press_n : press_now_.pick_press_n;
        peak = std::max(peak, fz);
        press_now_.t_s = time_s_;
        if (!grip_closing && std::isnan(press_now_.z_release_m))
            press_now_.z_release_m = scratch_pose_[(size_t)held].translation().z();
    }
    // A released piece that has come to rest lands: its drop.
    for (SetDown &d : set_downs_)
        if (std::isnan(d.drop_m) && !std::isnan(d.z_release_m) && d.piece != now && monitor_.at_rest(d.piece))
            d.drop_m = d.z_release_m - scratch_pose_[(size_t)d.piece].translation().z();
    if (now != press_piece_) {
        if (press_piece_ >= 0) set_downs_.push_back(press_now_);
        press_piece_ = now;
        press_now_ = SetDown{};
        press_now_.piece = now;
    }
}

void World::collide()
{
    num_raw_ = 0;
    num_palm_fb_ = 0;
    num_support_ = 0;
    dSpaceCollide(space_, this, &World::near_callback);
    merge_and_create_contacts();
}

}  // namespace sim
