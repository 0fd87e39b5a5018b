#pragma once
// The options of the Mcts planner (docs/planning.md): MctsChoice,
// MctsParams, the tree node MctsNode and copy_subtree. The tree policy is a
// type (plan/mcts/selection.hpp); a decision returns a Decision
// (plan/concepts.hpp).

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/dynamics/concepts.hpp"
#include "soaring/dynamics/glider.hpp"
#include "soaring/plan/concepts.hpp"
#include "soaring/plan/segment_map.hpp"
#include "soaring/plan/wind_grid.hpp"

namespace soaring {

enum class MctsChoice { best_mean, most_visited };

struct MctsParams {
  static constexpr int max_batch = 64;
  static constexpr int max_depth = 200;
  // A tree holds about (moves per node) nodes per playout, ~100 bytes each:
  // 10^6 playouts are ~1 GB per planner.
  static constexpr int max_playouts = 1'000'000;
  int depth = 20;             // decisions per planned path (10 s at 0.5 s)
  int playouts = 10000;       // per decision
  double exploration = 0.5;   // C of the UCT bonus, >= 0
  MctsChoice choice = MctsChoice::best_mean;
  bool reuse_subtree = false;
  // The segment integrators' parameters (plan/mcts/segments.hpp): steps of
  // the dynamics' integrator per planned segment (IntegratedFlow, PerStage),
  // the flow map's grid (MappedFlow) and the wind grid (GridLookup).
  int segment_steps = 1;
  SegmentMapParams map{};
  WindGridParams wind_grid{};
  // Playouts in flight for the Batched schedule (plan/mcts/playouts.hpp,
  // docs/planning.md#batched-playouts); the default Sequential schedule
  // requires 1.
  int batch = 1;

  void validate() const {
    detail::require(depth >= 1 && depth <= 200, "MctsParams.depth", depth,
                    "an integer in [1, 200]");
    detail::require(playouts >= 1 && playouts <= max_playouts, "MctsParams.playouts", playouts,
                    "an integer in [1, 10^6]");
    detail::require(std::isfinite(exploration) && exploration >= 0.0, "MctsParams.exploration",
                    exploration, "a finite number >= 0");
    detail::require(choice == MctsChoice::best_mean || choice == MctsChoice::most_visited,
                    "MctsParams.choice", static_cast<int>(choice),
                    "MctsChoice::best_mean or MctsChoice::most_visited");
    detail::require(segment_steps >= 1 && segment_steps <= 1000, "MctsParams.segment_steps",
                    segment_steps, "an integer in [1, 1000]");
    detail::require(batch >= 1 && batch <= max_batch, "MctsParams.batch", batch,
                    "an integer in [1, 64]");
    map.validate();
    wind_grid.validate();
  }
};

// The planning horizon [s]: how far ahead of a decision the planner's
// predictions reach, its depth of decision intervals plus one interval of
// margin. Kernel tables and full-information predictors are sized by it.
[[nodiscard]] inline double planning_horizon(const MctsParams& p, double decision_interval) noexcept {
  return (p.depth + 1) * decision_interval;
}

// One tree node: the segment flown after the parent's segment with the
// controls of `state` (the parent's state changed by `move`). States are
// non-dimensional.
template <class State = GliderState>
struct MctsNode {
  State state;                // at the end of the segment
  double end_energy = 0.0;    // eps at the end (with the segment's wind)
  double value = 0.0;         // running mean of the scores of playouts through it
  int visits = 0;
  int parent = -1;
  int first_child = -1;       // children are contiguous; -1: not expanded
  std::int8_t child_count = 0;
  std::int8_t move = 0;       // the move from the parent (a Dynamics move code)
  std::uint8_t depth = 0;     // 0 for the root
  std::uint32_t stamp = 0;    // decision whose state is cached
};

// The subtree of nodes[root] copied breadth first into `out` (its root at
// 0, depths relative to it, children contiguous): subtree reuse's new tree.
template <class State>
void copy_subtree(const std::vector<MctsNode<State>>& nodes, int root,
                  std::vector<MctsNode<State>>& out) {
  out.clear();
  out.push_back(nodes[static_cast<std::size_t>(root)]);
  out[0].parent = -1;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int old_first = out[i].first_child;
    if (old_first < 0) continue;
    const int count = out[i].child_count;
    out[i].first_child = static_cast<int>(out.size());
    for (int c = 0; c < count; ++c) {
      MctsNode<State> n = nodes[static_cast<std::size_t>(old_first + c)];
      n.parent = static_cast<int>(i);
      n.depth = static_cast<std::uint8_t>(out[i].depth + 1);
      out.push_back(n);
    }
  }
  const int base = out[0].depth;
  for (auto& n : out) n.depth = static_cast<std::uint8_t>(n.depth - base);
  out[0].depth = 0;
}

}  // namespace soaring
