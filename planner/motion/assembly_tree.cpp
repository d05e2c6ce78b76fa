// AssemblyPlanner's tree (paper Algorithms 1 and 2, Find_Path): nodes and
// their grasp association, cuts into the forest FR and re-joins, re-rooting,
// the two-stage extend, the checked path to a node and growing until a node
// is reached. Grasp_Part, Move_Part and solve() are in assembly_planner.cpp.
#include "assembly_planner.hpp"
#include "profile_nn.hpp"

#include <ompl/base/spaces/RealVectorStateSpace.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace ob = ompl::base;

namespace plan {

namespace {
// Steps of one connect attempt (joint space, range each).
constexpr int kConnectSteps = 60;
}  // namespace

AssemblyPlanner::Node *AssemblyPlanner::new_node(const Q &q) {
    nodes_.emplace_back();
    Node *n = &nodes_.back();
    n->id = (uint32_t)(nodes_.size() - 1);
    n->q = q;
    n->state = si_->allocState();
    double *v = n->state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int j = 0; j < UR5E_DOF; ++j) v[j] = q[j];
    const Eigen::Isometry3d T = kit_.arm().tcp_world(q);
    n->gcp = T.translation();
    n->R = T.linear();
    n->z = T.linear().col(2);
    ++kit_.stats().tree_nodes;
    return n;
}

AssemblyPlanner::Node *AssemblyPlanner::add_node(const Q &q, Node *parent, bool assoc) {
    Node *n = new_node(q);
    n->parent = parent;
    if (parent) parent->children.push_back(n);
    n->in_main = true;
    nn_->add(n);
    if (assoc) associate(n);
    return n;
}

// Algorithm 2, lines 7-15: for every stage still to come (piece m, pose o),
// the feasible grasp of highest m = w_alpha alpha + w_beta beta with d > d_safe
// (+ w_centre times how much of the pick's pose error its grip corrects).
// Only grasps that pass the reachability prefilter (MotionKit::usable) take
// part: a node given to a grasp the arm cannot use would be lost to the others.
void AssemblyPlanner::associate(Node *n) {
    const MotionParams &p = kit_.params();
    static const double kMinTrace = 1.0 + 2.0 * std::cos(kLineMaxRotation);
    for (int s = asc_from_; s < kit_.num_stages(); ++s) {
        const auto &ax = fg_axes_[s];
        int best = -1;
        double best_m = -std::numeric_limits<double>::infinity(), best_dist = 0.0;
        const std::vector<char> &usable = kit_.usable(s);
        for (int fg = 0; fg < (int)ax.size(); ++fg) {
            if (!usable[fg]) continue;
            const Eigen::Vector3d v = n->gcp - ax[fg].first;  // fg.gcp -> gcp_new
            const Eigen::Vector3d &fz = ax[fg].second;
            const double d = -fz.dot(v);
            if (d <= p.d_safe) continue;
            // The approach from the node is one straight TCP line (Algorithm
            // 3): a node turned further from the grasp than a line can turn
            // (kLineMaxRotation) is no candidate, and counted for the grasp it
            // would make the grasp with the most associated nodes one whose
            // candidates all fail (measured: trees grown to 4000 nodes). The
            // rotation angle from the trace: tr(Rg^T Rn) = 1 + 2 cos(angle).
            if ((fg_rot_[s][fg].cwiseProduct(n->R)).sum() < kMinTrace) continue;
            const double len = v.norm();
            const double alpha = fz.dot(n->z);
            const double beta = -fz.dot(v) / len;
            const double m = p.w_alpha * alpha + p.w_beta * beta + p.w_centre * fg_centre_[s][fg];
            if (m > best_m) {
                best_m = m;
                best = fg;
                best_dist = len;
            }
        }
        if (best >= 0) asc_[s][best].push_back({n, best_dist});
    }
}

void AssemblyPlanner::set_main(Node *sub, bool in_main) {
    std::vector<Node *> stack{sub}, changed;
    while (!stack.empty()) {
        Node *x = stack.back();
        stack.pop_back();
        if (x->in_main != in_main) {
            x->in_main = in_main;
            changed.push_back(x);
        }
        for (Node *c : x->children) stack.push_back(c);
    }
    // GNAT removes one element by a search and rebuilds when a pivot goes;
    // a large cut-off subtree is cheaper as one rebuild of the main tree.
    constexpr size_t kRebuildAbove = 32;
    if (!in_main && changed.size() > kRebuildAbove) {
        rebuild_main_nn();
        return;
    }
    bool stale = false;
    for (Node *x : changed) {
        if (in_main)
            nn_->add(x);
        else if (!nn_->remove(x))
            stale = true;  // not found (an equidistant twin was): rebuild
    }
    if (stale) rebuild_main_nn();
}

void AssemblyPlanner::rebuild_main_nn() {
    std::vector<Node *> all;
    all.reserve(nodes_.size());
    for (Node &n : nodes_)
        if (n.in_main) all.push_back(&n);
    nn_->clear();
    nn_->add(all);
}

void AssemblyPlanner::detach_from_parent(Node *n) {
    if (!n->parent) return;
    auto &ch = n->parent->children;
    ch.erase(std::find(ch.begin(), ch.end(), n));
    n->parent = nullptr;
    n->edge_key = -1;
}

void AssemblyPlanner::cut(Node *b) {
    detach_from_parent(b);
    set_main(b, false);
    b->is_root_of_forest = true;
    fr_nn_->add(b);
    ++kit_.stats().forest_roots_created;
}

void AssemblyPlanner::kill(Node *n) {
    detach_from_parent(n);
    if (n->in_main) {
        n->in_main = false;
        if (!nn_->remove(n)) rebuild_main_nn();
    }
    if (n->is_root_of_forest) {
        fr_nn_->remove(n);
        n->is_root_of_forest = false;
    }
    n->dead = true;
    ++kit_.stats().nodes_killed;
    const std::vector<Node *> ch = n->children;
    for (Node *c : ch) cut(c);
}

void AssemblyPlanner::reverse_to(Node *n) {
    Node *cur = n;
    Node *p = cur->parent;
    int e = cur->edge_key;
    cur->parent = nullptr;
    cur->edge_key = -1;
    while (p) {
        auto &ch = p->children;
        ch.erase(std::find(ch.begin(), ch.end(), cur));
        cur->children.push_back(p);
        Node *pp = p->parent;
        const int pe = p->edge_key;
        p->parent = cur;
        p->edge_key = e;
        cur = p;
        p = pp;
        e = pe;
    }
}

void AssemblyPlanner::reroot(Node *n) {
    reverse_to(n);
    root_ = n;
}

void AssemblyPlanner::attach(Node *t, Node *via) {
    // The root of t's component leaves FR; the component is re-rooted at t.
    Node *cr = t;
    while (cr->parent) cr = cr->parent;
    if (cr->is_root_of_forest) {
        fr_nn_->remove(cr);
        cr->is_root_of_forest = false;
        ++kit_.stats().forest_roots_reconnected;
    }
    reverse_to(t);
    t->parent = via;
    via->children.push_back(t);
    set_main(t, true);
}

AssemblyPlanner::Node *AssemblyPlanner::nearest_main(const Q &q) {
    Node tmp;
    tmp.q = q;
    ++kit_.stats().nn_queries;
    Node *n = nn_->nearest(&tmp);
    if (!n->in_main) {  // never expected; a stale entry would corrupt the tree
        rebuild_main_nn();
        n = nn_->nearest(&tmp);
    }
    return n;
}

void AssemblyPlanner::sample(Q &q) {
    if (rng_.uniform01() < kit_.params().goal_bias) {
        if (bias_node_) {
            q = bias_node_->q;
            return;
        }
        if (bias_goals_ && !bias_goals_->empty()) {
            q = (*bias_goals_)[rng_.uniformInt(0, (int)bias_goals_->size() - 1)].second;
            return;
        }
    }
    ob::State *st = si_->allocState();
    sampler_->sampleUniform(st);
    const double *v = st->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int j = 0; j < UR5E_DOF; ++j) q[j] = v[j];
    si_->freeState(st);
}

Q AssemblyPlanner::steer(const Q &from, const Q &to) const {
    const double d = q_dist(from, to);
    const double r = kit_.params().range;
    if (d <= r) return to;
    Q q;
    for (int j = 0; j < UR5E_DOF; ++j) q[j] = from[j] + (to[j] - from[j]) * (r / d);
    return q;
}

// A new edge is not checked (semi-lazy), except at three interior points
// against the static scene (self-collision, table, obstacles): a static
// collision is a collision at every stage, and a tree that keeps extending
// from a node beside the self-collision boundary loses every such edge on
// its first use (measured: whole stages spent re-cutting them).
bool AssemblyPlanner::edge_static_probe(const Q &a, const Q &b, const Moment &m) {
    Q q;
    for (const double t : {0.5, 0.25, 0.75}) {
        for (int j = 0; j < UR5E_DOF; ++j) q[j] = a[j] + t * (b[j] - a[j]);
        if (!kit_.node_static(q, m)) return false;
    }
    return true;
}

AssemblyPlanner::Node *AssemblyPlanner::connect_towards(Node *from, const Q &target, const Moment &m,
                                                        bool &reached) {
    reached = false;
    Node *cur = from;
    for (int k = 0; k < kConnectSteps; ++k) {
        if (q_dist(cur->q, target) <= kit_.params().range) {
            reached = true;
            return cur;
        }
        const Q qn = steer(cur->q, target);
        if (!kit_.node_static(qn, m) || !edge_static_probe(cur->q, qn, m)) return cur;
        cur = add_node(qn, cur);
    }
    return cur;
}

// Algorithm 2. Stage 1: extend the main tree to q_new (node checked for
// self-collision and the static environment only, the edge not at all).
// Stage 2: from q_new towards the nearest forest root; when it is reached
// that subtree is joined back and its root leaves FR.
void AssemblyPlanner::two_stage_extend(const Moment &m) {
    Q qr;
    sample(qr);
    Node *near = nearest_main(qr);
    const Q qn = steer(near->q, qr);
    if (q_dist(qn, near->q) < 1e-9) return;  // the sample is a node already
    if (!kit_.node_static(qn, m) || !edge_static_probe(near->q, qn, m)) return;
    Node *qnew = add_node(qn, near);
    if (fr_nn_->size() == 0) return;
    Node tmp;
    tmp.q = qnew->q;
    ++kit_.stats().nn_queries;
    Node *r = fr_nn_->nearest(&tmp);
    bool reached = false;
    Node *last = connect_towards(qnew, r->q, m, reached);
    // The joining edge is checked against the scene as it is now before the
    // subtree is re-joined: a forest root sits where a path failed, and an
    // unchecked way back into it fails again on the next path, again and again.
    if (!reached || bad_edges_.count(edge_id(last, r))) return;
    if (!kit_.edge_full(last->q, r->q, m)) {
        bad_edges_.insert(edge_id(last, r));
        return;
    }
    attach(r, last);
}

int AssemblyPlanner::key_of(const Moment &m) {
    const auto k = std::make_tuple(m.stage, (int)m.phase, m.grasp, std::lround(m.pad_rot_rad * 1e6));
    auto it = keys_.find(k);
    if (it != keys_.end()) return it->second;
    const int id = (int)keys_.size();
    keys_.emplace(k, id);
    return id;
}

// Find_Path from the current configuration (the root) to target, checked
// against the scene of moment m: nodes, then edges at fine resolution. A
// node in collision is dropped (its children become forest roots); a
// colliding edge (a, b) is deleted and b joins FR.
//
// The path through the tree is often far round (it runs through the node
// where the tree happened to branch; the paper names this its main
// inefficiency), and the shortcutting of the final motion (10b) replaces it
// by straighter edges whenever they are free. So the check is spent on the
// path that will be used: after the nodes, the straight edge root -> target;
// when that collides, the path is walked from the root, at each node trying
// the edge to one of the furthest later nodes of the path first (at most
// kSkipTries, each checked at fine resolution against the same moment) and
// taking the tree edge only when none is free. A tree edge found in
// collision is cut, as the paper says. Whatever is returned is checked
// nodes and edges; the tree, its lazy edges and FR are the paper's. Results
// of such non-tree edges are kept per (from, to, moment): a target retried
// while the tree grows does not pay for the same edge again.
bool AssemblyPlanner::find_path(Node *target, const Moment &m, std::vector<Node *> &path) {
    constexpr int kSkipTries = 3;
    path.clear();
    for (Node *x = target; x; x = x->parent) path.push_back(x);
    std::reverse(path.begin(), path.end());
    if (path.front() != root_) return false;
    const int key = key_of(m);
    for (Node *x : path) {
        if (x->node_key == key) continue;
        if (!kit_.node_full(x->q, m)) {
            if (kit_.params().verbose)
                std::fprintf(stderr, "  path: node %u%s: %s\n", x->id, x == root_ ? " (root)" : "",
                             kit_.explain(x->q, m).c_str());
            if (x == root_) return false;
            kill(x);
            return false;
        }
        x->node_key = key;
    }
    auto skip_free = [&](Node *a, Node *b) {
        const auto k = std::make_tuple(a->id, b->id, key);
        auto it = skip_edges_.find(k);
        if (it == skip_edges_.end()) it = skip_edges_.emplace(k, kit_.edge_full(a->q, b->q, m)).first;
        return it->second;
    };
    const size_t n = path.size();
    std::vector<Node *> used{path[0]};
    size_t i = 0;
    while (i + 1 < n) {
        // Every remaining tree edge already checked at this moment: take them.
        bool all_known = true;
        for (size_t k = i + 1; k < n && all_known; ++k) all_known = path[k]->edge_key == key;
        if (all_known) {
            used.insert(used.end(), path.begin() + i + 1, path.end());
            break;
        }
        size_t next = i + 1;
        int tries = 0;
        for (size_t j = n - 1; j > i + 1 && tries < kSkipTries; --j, ++tries)
            if (skip_free(path[i], path[j])) {
                next = j;
                break;
            }
        if (next == i + 1) {
            Node *b = path[i + 1];
            if (b->edge_key != key) {
                Q hit;
                if (!kit_.edge_full(path[i]->q, b->q, m, &hit)) {
                    if (kit_.params().verbose)
                        std::fprintf(stderr, "  path: edge %u -> %u (%zu of %zu): %s\n", path[i]->id, b->id, i + 1,
                                     n - 1, kit_.explain(hit, m).c_str());
                    bad_edges_.insert(edge_id(path[i], b));
                    cut(b);
                    return false;
                }
                b->edge_key = key;
            }
        }
        used.push_back(path[next]);
        i = next;
    }
    path.swap(used);
    return true;
}

// Grows the tree until t is connected to it by a path that is free at moment
// m (Algorithm 4 lines 5-10). With probability pr an RRT-Connect attempt:
// as in RRT-Connect proper, a second tree rooted at t grows one step towards
// a random sample and the main tree then connects towards that new node; on
// success the second tree joins the main tree (re-rooted at the meeting node).
bool AssemblyPlanner::reach_node(Node *t, const Moment &m, const ob::PlannerTerminationCondition &ptc,
                                 long budget) {
    std::vector<Node *> path;
    auto goal_nn = std::make_shared<prof::TimedGNAT<Node *>>();
    goal_nn->setDistanceFunction([](const Node *a, const Node *b) { return q_dist(a->q, b->q); });
    if (!t->in_main) goal_nn->add(t);
    long connects = 0, reached_n = 0, path_fail = 0;
    for (long it = 0; it < budget && !ptc; ++it) {
        if (t->in_main) {
            if (find_path(t, m, path)) return true;
            ++path_fail;
            if (t->dead) return false;
        }
        two_stage_extend(m);
        if (!t->in_main && rng_.uniform01() < kit_.params().pr) {
            ++connects;
            Node *target = t;
            if (goal_nn->size() > 0) {
                Q qr;
                sample(qr);
                Node tmp;
                tmp.q = qr;
                ++kit_.stats().nn_queries;
                Node *gnear = goal_nn->nearest(&tmp);
                if (gnear->in_main) {
                    // Part of the second tree joined the main tree and was cut
                    // off again: the second tree is t's component now.
                    Node *cr = t;
                    while (cr->parent) cr = cr->parent;
                    std::vector<Node *> comp, stack{cr};
                    while (!stack.empty()) {
                        Node *x = stack.back();
                        stack.pop_back();
                        comp.push_back(x);
                        for (Node *c : x->children) stack.push_back(c);
                    }
                    goal_nn->clear();
                    goal_nn->add(comp);
                    gnear = goal_nn->nearest(&tmp);
                }
                target = gnear;
                const Q qn = steer(gnear->q, qr);
                if (kit_.node_static(qn, m) && edge_static_probe(gnear->q, qn, m)) {
                    Node *g = new_node(qn);
                    g->parent = gnear;
                    gnear->children.push_back(g);
                    goal_nn->add(g);
                    target = g;
                }
            }
            if (target->in_main) continue;
            bool reached = false;
            Node *last = connect_towards(nearest_main(target->q), target->q, m, reached);
            if (reached && !bad_edges_.count(edge_id(last, target))) {
                ++reached_n;
                attach(target, last);
            }
        }
    }
    if (kit_.params().verbose)
        std::fprintf(stderr,
                     "  reach: %ld connect attempts, %ld reached, %ld paths failed; main tree %zu, FR %zu, second "
                     "tree %zu, nearest main node %.3f rad from the target; target q %.2f %.2f %.2f %.2f %.2f %.2f\n",
                     connects, reached_n, path_fail, nn_->size(), fr_nn_->size(), goal_nn->size(),
                     q_dist(nearest_main(t->q)->q, t->q), t->q[0], t->q[1], t->q[2], t->q[3], t->q[4], t->q[5]);
    return false;
}

}  // namespace plan
