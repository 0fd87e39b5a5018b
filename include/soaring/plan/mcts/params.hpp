#pragma once
// The options and results of the Mcts planner (docs/planning.md): MctsChoice,
// TreePolicy, WindSampling, MctsParams, the tree node MctsNode and the
// MctsDecision a decision returns.

#include <array>
#include <cmath>
#include <cstdint>

#include "soaring/core/errors.hpp"
#include "soaring/dynamics/concepts.hpp"
#include "soaring/dynamics/glider.hpp"
#include "soaring/plan/segment_map.hpp"
#include "soaring/plan/wind_grid.hpp"

namespace soaring {

enum class MctsChoice { best_mean, most_visited };
// How a playout picks among a node's children once all have been visited
// (plan/mcts/selection.hpp, docs/planning.md#tree-policies).
enum class TreePolicy {
  uct,                  // the largest V + 2 C sqrt(2 ln N_parent / N_child) (the default)
  proportional,         // drawn with weight (V - V_min) / (V_max - V_min) + 1 / sqrt(N)
  proportional_flt_min  // drawn with weight max(0, V / max(FLT_MIN, V_max)) + 1 / sqrt(N)
};
enum class WindSampling {
  segment_midpoint,  // one predicted wind per segment, held (fast; the default)
  per_stage          // the predictor at every RK4 stage (reference)
};

struct MctsParams {
  static constexpr int max_batch = 64;
  int depth = 20;             // decisions per planned path (10 s at 0.5 s)
  int playouts = 10000;       // per decision
  double exploration = 0.5;   // C of the UCT bonus, >= 0
  MctsChoice choice = MctsChoice::best_mean;
  // The selection rule below the root and at it. The proportional rules
  // draw a child at random (keyed like the completions, so as reproducible)
  // and ignore `exploration`; every rule tries unvisited children first.
  TreePolicy tree_policy = TreePolicy::uct;
  bool reuse_subtree = false;
  int segment_steps = 1;      // RK4 steps per planned segment
  WindSampling wind_sampling = WindSampling::segment_midpoint;
  // Segments with the held wind from the tabulated flow map
  // (plan/segment_map.hpp) instead of segment_steps RK4 steps, for
  // AirRelativeDynamics; starts off its grid are integrated. Needs
  // segment_midpoint sampling.
  bool segment_map = false;
  SegmentMapParams map{};
  // Segment winds from a lazily filled local grid of the plan's winds
  // (plan/wind_grid.hpp; spacing 0: the plan at every query). Needs
  // segment_midpoint sampling.
  WindGridParams wind_grid{};
  // Playouts in flight (docs/planning.md#batched-playouts): 1 is plain
  // sequential UCT. With batch > 1 the planner selects `batch` leaves one
  // after another, each descent counting the earlier ones of the batch as
  // visits without a value (virtual visits), then flies their random
  // completions interleaved (independent dependency chains for the CPU to
  // overlap) and backs them up in order. Deterministic for any value.
  int batch = 1;

  static MctsParams paper() { return {}; }
  // The authors' code: depth 12 (at 1 s decisions), 1000 playouts.
  static MctsParams reference() {
    MctsParams p;
    p.depth = 12;
    p.playouts = 1000;
    return p;
  }

  void validate() const {
    detail::require(depth >= 1 && depth <= 200, "MctsParams.depth", depth,
                    "an integer in [1, 200]");
    detail::require(playouts >= 1, "MctsParams.playouts", playouts, "an integer >= 1");
    detail::require(std::isfinite(exploration) && exploration >= 0.0, "MctsParams.exploration",
                    exploration, "a finite number >= 0");
    detail::require(choice == MctsChoice::best_mean || choice == MctsChoice::most_visited,
                    "MctsParams.choice", static_cast<int>(choice),
                    "MctsChoice::best_mean or MctsChoice::most_visited");
    detail::require(tree_policy == TreePolicy::uct || tree_policy == TreePolicy::proportional ||
                        tree_policy == TreePolicy::proportional_flt_min,
                    "MctsParams.tree_policy", static_cast<int>(tree_policy),
                    "TreePolicy::uct, TreePolicy::proportional or "
                    "TreePolicy::proportional_flt_min");
    detail::require(wind_sampling == WindSampling::segment_midpoint ||
                        wind_sampling == WindSampling::per_stage,
                    "MctsParams.wind_sampling", static_cast<int>(wind_sampling),
                    "WindSampling::segment_midpoint or WindSampling::per_stage");
    detail::require(segment_steps >= 1 && segment_steps <= 1000, "MctsParams.segment_steps",
                    segment_steps, "an integer in [1, 1000]");
    detail::require(batch >= 1 && batch <= max_batch, "MctsParams.batch", batch,
                    "an integer in [1, 64]");
    detail::require(!segment_map || wind_sampling == WindSampling::segment_midpoint,
                    "MctsParams.segment_map", segment_map,
                    "false unless wind_sampling is segment_midpoint");
    map.validate();
    wind_grid.validate();
    detail::require(wind_grid.spacing == 0.0 || wind_sampling == WindSampling::segment_midpoint,
                    "MctsParams.wind_grid.spacing", wind_grid.spacing,
                    "0 unless wind_sampling is segment_midpoint");
  }
};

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

struct MctsDecision {
  int move = 0;               // the move taken (a Dynamics move code)
  double expected_gain = 0.0; // mean predicted energy gain of that move (v_c^2)
  int children = 0;           // root children (allowed moves)
  std::array<int, Moves::max_moves> moves{};
  std::array<int, Moves::max_moves> visits{};
  std::array<double, Moves::max_moves> values{};
  int nodes = 0;              // tree size after the decision
};

}  // namespace soaring
