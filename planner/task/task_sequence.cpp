// build_task: the assembly sequence by disassembly (issue 4 item 10a) when
// the scene gives none.
#include "task_builder.hpp"

#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace plan {
namespace task_detail {

namespace {

// Removal sweep length for assembly-by-disassembly [m]: far enough to leave
// any formation of seven pieces.
constexpr double kRemovalSweep_m = 0.3;
// Contact tolerance [m].
constexpr double kContact_m = 1e-6;

}  // namespace

bool Builder::placeable(int i, uint32_t placed, bool need_removal)
{
    std::vector<bool> pl(n_);
    for (int j = 0; j < n_; j++) pl[j] = placed >> j & 1u;
    if (!goal_supported(sc_, i, pl)) return false;
    const auto &p = sc_.pieces[i];
    const std::vector<Shape> cells = piece_shapes(p.piece, p.goal, sc_.cube);
    ShapeSet sub, waiting;
    for (int j = 0; j < n_; j++) {
        if (j == i) continue;
        const auto &q = sc_.pieces[j];
        if (placed >> j & 1u) sub.add_piece(q.piece, q.goal, sc_.cube);
        else waiting.add_piece(q.piece, q.start, sc_.cube);
    }
    if (waiting.intersects_any(cells, kContact_m)) return false;
    if (!need_removal) return true;
    // Removable from the sub-assembly it completes: the placement in reverse.
    return !free_place_directions(p.piece, p.goal, sc_.cube, sub, kRemovalSweep_m, 0.0).empty();
}

int Builder::placement_score(int i, uint32_t placed)
{
    const auto &p = sc_.pieces[i];
    const ShapeSet env = env_without(i, placed);
    Stage direct = make_stage(i, p.start, p.goal, false, env, 0, true);
    if (!direct.feasible.empty()) return 3;
    // Some grasp at least fits at the goal.
    PieceData &d = data(p.piece);
    PoseCheck pc = check(p.piece);
    if (direct.place_directions.empty()) return 0;
    for (const Grasp &g : d.G)
        if (place_mask(pc, g, 0.0, p.goal, env, direct.place_directions, opt_.place_lift_m)) return 1;
    return 0;
}

// Assembly by disassembly (10a): the order that maximises the summed
// placement scores over all orders in which every piece is supported by
// those before it, clear of the starts still waiting and removable from
// the sub-assembly it completes (a free translation out, +z or along its
// horizontal cell axes). Dynamic programming over the placed sets; ties go
// to the scene's piece order. Without any removable order, removability is
// dropped (the scene loader's conditions only).
std::vector<int> Builder::choose_sequence()
{
    for (int strict = 1; strict >= 0; strict--) {
        std::vector<int> order;
        if (solve_sequence(strict != 0, order)) return order;
    }
    std::string stuck;
    for (int i = 0; i < n_; i++)
        if (!placeable(i, 0, false)) stuck += std::string(stuck.empty() ? "" : " ") + sc_.pieces[i].piece;
    throw TaskError("no assembly sequence: no order places every piece supported and clear of the waiting starts"
                    " (first placements impossible for: " + stuck + ")");
}

bool Builder::solve_sequence(bool need_removal, std::vector<int> &order)
{
    const uint32_t full = (1u << n_) - 1;
    const int NEG = std::numeric_limits<int>::min() / 2;
    std::vector<int> best(full + 1, NEG), pick(full + 1, -1);
    std::vector<char> done(full + 1, 0);
    // best[m]: the highest total score for placing the pieces not in m,
    // given those in m are placed.
    std::function<int(uint32_t)> solve = [&](uint32_t m) -> int {
        if (m == full) return 0;
        if (done[m]) return best[m];
        done[m] = 1;
        for (int i = 0; i < n_; i++) {
            if (m >> i & 1u) continue;
            if (!placeable(i, m, need_removal)) continue;
            const int rest = solve(m | 1u << i);
            if (rest <= NEG) continue;
            const int s = placement_score(i, m) + rest;
            if (s > best[m]) {
                best[m] = s;
                pick[m] = i;
            }
        }
        return best[m];
    };
    if (solve(0) <= NEG) return false;
    order.clear();
    for (uint32_t m = 0; m != full; m |= 1u << pick[m]) order.push_back(pick[m]);
    return true;
}

}  // namespace task_detail
}  // namespace plan
