#pragma once
// Monte Carlo tree search over the dynamics' moves (docs/planning.md).
//
// The parts (soaring/plan/mcts/):
//   params.hpp     MctsChoice, MctsParams, MctsNode;
//   selection.hpp  the tree policies: Uct, Proportional, ProportionalFltMin;
//   segments.hpp   the segment integrators: HeldWind<Flow, Lookup>, PerStage;
//   playouts.hpp   the playout schedules: Sequential, Batched;
//   planner.hpp    the planner Mcts<P, D, Tree, Seg, Play>.
// Include this header (not the parts) to get all of them.

#include "soaring/plan/mcts/params.hpp"
#include "soaring/plan/mcts/selection.hpp"
#include "soaring/plan/mcts/segments.hpp"
#include "soaring/plan/mcts/playouts.hpp"
#include "soaring/plan/mcts/planner.hpp"
