#include "assembly_planner.hpp"
#include "profile_nn.hpp"

#include <ompl/base/PlannerData.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/datastructures/NearestNeighborsGNATNoThreadSafety.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/util/Time.h>

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <cmath>
#include <limits>

namespace ob = ompl::base;

namespace plan {

namespace {
double now_s() {
    return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
// Iterations of growth spent on one place direction before the next is tried.
constexpr long kDirectionBudget = 4000;
// Steps of one connect attempt (joint space, range each).
constexpr int kConnectSteps = 60;
}  // namespace

// ---- sampler ---------------------------------------------------------------

JointBoxSampler::JointBoxSampler(const ob::StateSpace *space, const Q &lo, const Q &hi)
    : ob::StateSampler(space), lo_(lo), hi_(hi) {}

void JointBoxSampler::sampleUniform(ob::State *state) {
    double *v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int j = 0; j < UR5E_DOF; ++j) v[j] = rng_.uniformReal(lo_[j], hi_[j]);
}

void JointBoxSampler::sampleUniformNear(ob::State *state, const ob::State *near, double distance) {
    double *v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const double *c = near->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int j = 0; j < UR5E_DOF; ++j)
        v[j] = rng_.uniformReal(std::max(lo_[j], c[j] - distance), std::min(hi_[j], c[j] + distance));
}

void JointBoxSampler::sampleGaussian(ob::State *state, const ob::State *mean, double stdDev) {
    double *v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    const double *c = mean->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int j = 0; j < UR5E_DOF; ++j)
        v[j] = std::min(hi_[j], std::max(lo_[j], rng_.gaussian(c[j], stdDev)));
}

// ---- planner ---------------------------------------------------------------

AssemblyPlanner::AssemblyPlanner(const ob::SpaceInformationPtr &si, MotionKit &kit)
    : ob::Planner(si, "AssemblyRRT"), kit_(kit) {
    specs_.approximateSolutions = false;
    specs_.directed = false;
    specs_.multithreaded = false;
    declareParam<double>("pr", this, &AssemblyPlanner::setPr, &AssemblyPlanner::getPr, "0.:0.05:1.");
    declareParam<double>("d_safe", this, &AssemblyPlanner::setDSafe, &AssemblyPlanner::getDSafe, "0.:0.005:0.2");
    declareParam<double>("d_preasm", this, &AssemblyPlanner::setDPreasm, &AssemblyPlanner::getDPreasm,
                         "0.01:0.005:0.3");
    declareParam<double>("w_alpha", this, &AssemblyPlanner::setWAlpha, &AssemblyPlanner::getWAlpha, "0.:0.1:1.");
    declareParam<double>("w_beta", this, &AssemblyPlanner::setWBeta, &AssemblyPlanner::getWBeta, "0.:0.1:1.");
    declareParam<double>("range", this, &AssemblyPlanner::setRange, &AssemblyPlanner::getRange, "0.05:0.05:3.");
    declareParam<double>("goal_bias", this, &AssemblyPlanner::setGoalBias, &AssemblyPlanner::getGoalBias,
                         "0.:0.05:1.");
    declareParam<double>("approach_step", this, &AssemblyPlanner::setApproachStep,
                         &AssemblyPlanner::getApproachStep, "0.001:0.001:0.05");
}

AssemblyPlanner::~AssemblyPlanner() { freeMemory(); }

void AssemblyPlanner::setup() {
    ob::Planner::setup();
    if (!nn_) {
        nn_ = std::make_shared<prof::TimedGNAT<Node *>>();
        nn_->setDistanceFunction([](const Node *a, const Node *b) { return q_dist(a->q, b->q); });
    }
    if (!fr_nn_) {
        fr_nn_ = std::make_shared<prof::TimedLinear<Node *>>();
        fr_nn_->setDistanceFunction([](const Node *a, const Node *b) { return q_dist(a->q, b->q); });
    }
    if (!sampler_) sampler_ = si_->allocStateSampler();
}

void AssemblyPlanner::freeMemory() {
    for (Node &n : nodes_)
        if (n.state) si_->freeState(n.state);
    nodes_.clear();
    if (nn_) nn_->clear();
    if (fr_nn_) fr_nn_->clear();
    root_ = home_ = nullptr;
    asc_.clear();
    fg_axes_.clear();
    fg_rot_.clear();
}

void AssemblyPlanner::clear() {
    ob::Planner::clear();
    freeMemory();
    keys_.clear();
    skip_edges_.clear();
    steps_.clear();
    failure_.clear();
}

size_t AssemblyPlanner::tree_size() const { return nn_ ? nn_->size() : 0; }
size_t AssemblyPlanner::forest_roots() const { return fr_nn_ ? fr_nn_->size() : 0; }

void AssemblyPlanner::getPlannerData(ob::PlannerData &data) const {
    ob::Planner::getPlannerData(data);
    for (const Node &n : nodes_) {
        if (n.dead || !n.in_main) continue;
        if (!n.parent)
            data.addStartVertex(ob::PlannerDataVertex(n.state));
        else
            data.addEdge(ob::PlannerDataVertex(n.parent->state), ob::PlannerDataVertex(n.state));
    }
    // Forest roots are tagged 1 (their subtrees are left out).
    for (const Node &n : nodes_)
        if (!n.dead && n.is_root_of_forest) data.addVertex(ob::PlannerDataVertex(n.state, 1));
}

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
// the feasible grasp of highest m = w_alpha alpha + w_beta beta with d > d_safe.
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
            const double m = p.w_alpha * alpha + p.w_beta * beta;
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

std::string AssemblyPlanner::stage_name(int s) const {
    const Stage &st = kit_.stage(s);
    return std::string("piece ") + st.piece + " stage " + std::to_string(s) + " (pose " +
           std::to_string(st.k_from) + " -> " + std::to_string(st.k_to) + ")";
}

// Goal-bias targets of the grasp phase of stage s (sampling only, not part of
// the paper's algorithms): per usable grasp up to two IK configurations of
// its standoff pose behind d_safe (else of its pre-grasp), free at the reach
// moment and able to start the approach line. Unlike the baseline's goals
// (MotionKit::pregrasp_goals) their approach lines and lift are not planned
// here: Grasp_Part checks those for the candidate it picks, and planning
// them for every target cost the paper algorithm as much as its whole search
// (measured, callgrind: a third of the instructions on formation5).
const std::vector<std::pair<int, Q>> &AssemblyPlanner::bias_targets(int s) {
    bias_store_.clear();
    const uint64_t c0 = kit_.stats().node_checks;
    const std::vector<char> &u = kit_.usable(s);
    std::vector<Q> sols;
    for (int fg = 0; fg < (int)u.size(); ++fg) {
        if (!u[fg]) continue;
        const Moment m = kit_.reach(s, fg);
        for (const double extra : {0.03, -1.0}) {
            const Eigen::Isometry3d T = extra > 0.0 ? kit_.standoff_pose(s, fg, extra) : kit_.pregrasp_pose(s, fg);
            kit_.arm().ik_all(T, root_->q, sols);
            int kept = 0;
            for (const Q &q : sols) {
                if (!kit_.line_can_start(q, kit_.pregrasp_pose(s, fg)) || !kit_.node_full(q, m)) continue;
                bias_store_.emplace_back(fg, q);
                if (++kept >= 2) break;
            }
            if (kept > 0) break;
        }
    }
    kit_.stats().prefilter_checks += kit_.stats().node_checks - c0;
    return bias_store_;
}

// Algorithm 3.
bool AssemblyPlanner::grasp_part(int s, StagePlan &sp, const ob::PlannerTerminationCondition &ptc) {
    std::vector<char> usable = kit_.usable(s);
    if (std::find(usable.begin(), usable.end(), 1) == usable.end()) {
        failure_ = stage_name(s) + ": no feasible grasp is reachable by the arm at both the pick and the place";
        return false;
    }
    asc_from_ = s;
    bad_edges_.clear();
    bias_goals_ = &bias_targets(s);
    bias_node_ = nullptr;
    if (kit_.params().verbose) {
        std::string u;
        for (size_t g = 0; g < usable.size(); ++g) u += usable[g] ? '1' : '0';
        std::fprintf(stderr, "  %s: usable grasps %s, %zu standoff configurations\n", stage_name(s).c_str(), u.c_str(),
                     bias_goals_->size());
    }
    const Moment grow = kit_.reach(s, -1);
    std::vector<Node *> path;
    std::vector<Q> to_pre, to_grasp, lift;
    while (!ptc) {
        two_stage_extend(grow);
        if (rng_.uniform01() >= kit_.params().pr) continue;
        // The feasible grasp with the most associated nodes (in the main
        // tree), among those with a candidate within approach_radius: a task-
        // space approach from across the workspace almost always fails, so
        // the tree grows on until it is near (goal bias towards the standoff).
        int fg = -1;
        size_t most = 0, ci = 0;
        double cd = 0.0;
        const double rmax = kit_.params().approach_radius;
        for (int g = 0; g < (int)usable.size(); ++g) {
            if (!usable[g]) continue;
            auto &lst = asc_[s][g];
            lst.erase(std::remove_if(lst.begin(), lst.end(), [](const Asc &a) { return a.n->dead; }), lst.end());
            size_t cnt = 0, best_i = 0;
            double best_d = std::numeric_limits<double>::infinity();
            for (size_t i = 0; i < lst.size(); ++i) {
                if (!lst[i].n->in_main) continue;
                ++cnt;
                if (lst[i].dist < best_d) {
                    best_d = lst[i].dist;
                    best_i = i;
                }
            }
            if (best_d <= rmax && cnt > most) {
                most = cnt;
                fg = g;
                ci = best_i;
                cd = best_d;
            }
        }
        if (fg < 0) continue;
        auto &lst = asc_[s][fg];
        Node *cand = lst[ci].n;
        ++kit_.stats().grasp_attempts;
        const Moment m = kit_.reach(s, fg);
        auto drop = [&]() {
            auto &l = asc_[s][fg];
            l.erase(std::remove_if(l.begin(), l.end(), [&](const Asc &a) { return a.n == cand; }), l.end());
        };
        // What line() would refuse before its first step costs no collision
        // check: test it before the path to the candidate is checked.
        std::string why;
        if (!kit_.line_can_start(cand->q, kit_.pregrasp_pose(s, fg), &why)) {
            if (kit_.params().verbose)
                std::fprintf(stderr, "  grasp %d: approach to the pre-grasp from %u (%.3f m): %s\n", fg, cand->id,
                             cd, why.c_str());
            drop();
            continue;
        }
        if (!find_path(cand, m, path)) {
            if (kit_.params().verbose) std::fprintf(stderr, "  grasp %d: path to candidate %u collides\n", fg, cand->id);
            drop();
            continue;
        }
        // Approach the pre-grasp, then the grasp, in task space; the steps
        // become tree nodes as they are verified.
        const bool pre_ok = kit_.line(cand->q, kit_.pregrasp_pose(s, fg), m, to_pre, &why);
        if (!pre_ok) {
            if (kit_.params().verbose)
                std::fprintf(stderr, "  grasp %d: approach to the pre-grasp from %u (%.3f m): %s\n", fg, cand->id,
                             cd, why.c_str());
            drop();
            continue;
        }
        const bool grasp_ok = kit_.line(to_pre.back(), kit_.stage(s).feasible[fg].T_world_tcp_pick, m, to_grasp, &why);
        if (!grasp_ok) {
            if (kit_.params().verbose) std::fprintf(stderr, "  grasp %d: approach to the grasp: %s\n", fg, why.c_str());
            drop();
            continue;
        }
        // Close_fingers, then the lift (a property of the grasp, not of the node).
        Eigen::Isometry3d T_lift;
        if (!kit_.plan_lift(s, fg, to_grasp.back(), lift, T_lift, &why)) {
            if (kit_.params().verbose) std::fprintf(stderr, "  grasp %d: lift: %s\n", fg, why.c_str());
            usable[fg] = 0;
            if (std::find(usable.begin(), usable.end(), 1) == usable.end()) {
                failure_ = stage_name(s) + ": no grasp can lift the piece";
                return false;
            }
            continue;
        }
        sp.fg = fg;
        sp.to_pick.clear();
        for (size_t i = 1; i < path.size(); ++i) sp.to_pick.push_back(path[i]->q);
        sp.to_pre = to_pre;
        sp.to_grasp = to_grasp;
        sp.lift = lift;
        sp.T_lift = T_lift;
        // The pre-grasp joins the tree below the candidate, the lifted
        // configuration below its nearest tree node; both edges are joint-space
        // edges like any other, checked when a path uses them.
        add_node(to_pre.back(), cand, false);
        Node *top = add_node(lift.back(), nearest_main(lift.back()), false);
        reroot(top);
        return true;
    }
    failure_ = stage_name(s) + ": time limit reached while grasping";
    return false;
}

// Algorithm 4.
bool AssemblyPlanner::move_part(int s, StagePlan &sp, const ob::PlannerTerminationCondition &ptc) {
    const int fg = sp.fg;
    const StageGrasp &g = kit_.stage(s).feasible[fg];
    const Moment mc = kit_.carry(s, fg, g.pad_rotation_rad);
    const int key = key_of(mc);
    asc_from_ = s + 1;
    bad_edges_.clear();
    bias_goals_ = nullptr;
    std::vector<Eigen::Vector3d> w = kit_.directions(s, fg), parked;
    std::vector<Q> insertion, lower, retreat;
    std::vector<Node *> path;
    while (!ptc) {
        if (w.empty()) {
            if (parked.empty()) break;
            w.swap(parked);  // directions that only ran out of budget get another turn
        }
        const int ai = MotionKit::pick_direction(w, rng_);
        const Eigen::Vector3d a = w[ai];
        ++kit_.stats().place_attempts;
        Q q_pre;
        Eigen::Isometry3d T_retreat;
        if (!kit_.plan_insertion(s, fg, a, root_->q, q_pre, insertion, lower)) {
            if (kit_.params().verbose)
                std::fprintf(stderr, "  place dir (%.2f %.2f %.2f): no pre-target / insertion\n", a.x(), a.y(), a.z());
            w.erase(w.begin() + ai);
            continue;
        }
        std::string why;
        if (!kit_.plan_retreat(s, fg, a, lower.empty() ? insertion.back() : lower.back(), retreat, T_retreat, &why)) {
            if (kit_.params().verbose)
                std::fprintf(stderr, "  place dir (%.2f %.2f %.2f): retreat: %s\n", a.x(), a.y(), a.z(), why.c_str());
            w.erase(w.begin() + ai);
            continue;
        }
        Node *t = new_node(q_pre);
        t->node_key = key;
        bias_node_ = t;
        const bool ok = reach_node(t, mc, ptc, kDirectionBudget);
        bias_node_ = nullptr;
        if (!ok) {
            if (kit_.params().verbose)
                std::fprintf(stderr, "  place dir (%.2f %.2f %.2f): pre-target not connected (%s)\n", a.x(), a.y(),
                             a.z(), t->dead ? "dropped" : "budget");
            if (!t->dead && !ptc) parked.push_back(a);
            w.erase(w.begin() + ai);
            continue;
        }
        if (!find_path(t, mc, path)) continue;  // cannot happen: reach_node just checked it
        sp.a = a;
        sp.to_place.clear();
        for (size_t i = 1; i < path.size(); ++i) sp.to_place.push_back(path[i]->q);
        sp.insertion = insertion;
        sp.lower = lower;
        sp.T_insert = kit_.insert_pose(s, fg, a);
        sp.retreat = retreat;
        sp.T_retreat = T_retreat;
        // The retreated configuration joins the tree below its nearest node
        // (usually the pre-target), a lazy edge like any other.
        Node *back = add_node(retreat.back(), nearest_main(retreat.back()), false);
        reroot(back);
        return true;
    }
    failure_ = stage_name(s) + (ptc ? ": time limit reached while moving the piece to its target"
                                    : ": no place direction can be approached");
    return false;
}

void AssemblyPlanner::report(int s, double t0) {
    if (!on_stage) return;
    StageReport r;
    const Stage &st = kit_.stage(s);
    r.piece = st.piece;
    r.k_from = st.k_from;
    r.k_to = st.k_to;
    r.tree_size = tree_size();
    r.forest_roots = forest_roots();
    r.checks = kit_.stats().node_checks + kit_.stats().edge_checks;
    r.elapsed_s = now_s() - t0;
    on_stage(r);
}

ob::PlannerStatus AssemblyPlanner::solve(const ob::PlannerTerminationCondition &ptc) {
    checkValidity();
    const double t0 = now_s();
    freeMemory();
    steps_.clear();
    failure_.clear();
    const ob::State *start = pis_.nextStart();
    if (!start) {
        failure_ = "no start configuration";
        return ob::PlannerStatus::INVALID_START;
    }
    Q home;
    for (int j = 0; j < UR5E_DOF; ++j) home[j] = start->as<ob::RealVectorStateSpace::StateType>()->values[j];

    const int S = kit_.num_stages();
    asc_.assign(S, {});
    fg_axes_.assign(S, {});
    fg_rot_.assign(S, {});
    for (int s = 0; s < S; ++s) {
        const Stage &st = kit_.stage(s);
        asc_[s].assign(st.feasible.size(), {});
        for (const StageGrasp &g : st.feasible) {
            fg_axes_[s].emplace_back(g.T_world_tcp_pick.translation(), g.T_world_tcp_pick.linear().col(2));
            fg_rot_[s].push_back(g.T_world_tcp_pick.linear());
        }
    }
    asc_from_ = 0;
    root_ = home_ = add_node(home, nullptr);
    if (S > 0 && !kit_.node_full(home, kit_.reach(0, -1))) {
        failure_ = "the home configuration is in collision";
        return ob::PlannerStatus::INVALID_START;
    }

    std::vector<StagePlan> plans;
    for (int s = 0; s < S; ++s) {
        StagePlan sp;
        sp.stage = s;
        sp.start = root_->q;
        if (!grasp_part(s, sp, ptc) || !move_part(s, sp, ptc)) {
            OMPL_INFORM("%s: %s", getName().c_str(), failure_.c_str());
            return ptc ? ob::PlannerStatus::TIMEOUT : ob::PlannerStatus::ABORT;
        }
        plans.push_back(sp);
        report(s, t0);
    }
    std::vector<Q> home_path;
    const Moment fin = kit_.done();
    if (kit_.params().return_home) {
        asc_from_ = S;
        bad_edges_.clear();
        Node *h = home_;
        if (h->dead) h = new_node(home);
        bias_node_ = h;
        std::vector<Node *> path;
        const bool ok = reach_node(h, fin, ptc, std::numeric_limits<long>::max()) && find_path(h, fin, path);
        bias_node_ = nullptr;
        if (!ok) {
            failure_ = "return to home: time limit reached";
            return ob::PlannerStatus::TIMEOUT;
        }
        for (size_t i = 1; i < path.size(); ++i) home_path.push_back(path[i]->q);
    }

    // Shortcutting (10b): every joint path against the scene of its own stage.
    for (StagePlan &sp : plans) {
        kit_.shortcut_stage(sp, rng_);
    }
    for (const StagePlan &sp : plans) kit_.emit_stage(sp, steps_);
    if (!home_path.empty()) {
        std::vector<Q> p{plans.empty() ? home : plans.back().retreat.back()};
        p.insert(p.end(), home_path.begin(), home_path.end());
        kit_.shortcut(p, fin, rng_);
        Step st;
        st.kind = Step::Joint;
        st.q.assign(p.begin() + 1, p.end());
        st.moment = fin;
        st.what = "home";
        steps_.push_back(st);
    }

    // The whole motion as an OMPL path (joint waypoints and line steps).
    auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
    path->append(start);
    ob::State *tmp = si_->allocState();
    for (const Step &st : steps_) {
        if (st.kind != Step::Joint && st.kind != Step::Line) continue;
        for (const Q &q : st.q) {
            double *v = tmp->as<ob::RealVectorStateSpace::StateType>()->values;
            for (int j = 0; j < UR5E_DOF; ++j) v[j] = q[j];
            path->append(tmp);
        }
    }
    si_->freeState(tmp);
    pdef_->addSolutionPath(path, false, 0.0, getName());
    return ob::PlannerStatus::EXACT_SOLUTION;
}

}  // namespace plan
