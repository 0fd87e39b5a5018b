#pragma once
// Monte Carlo tree search over the dynamics' moves (docs/planning.md).
//
// The parts (soaring/plan/mcts/):
//   params.hpp     MctsChoice, TreePolicy, WindSampling, MctsParams, MctsNode,
//                  MctsDecision;
//   selection.hpp  the tree policies: UCT and the proportional draws;
//   planner.hpp    the planner Mcts<P, D>.
// Include this header (not the parts) to get all of them.

#include "soaring/plan/mcts/params.hpp"
#include "soaring/plan/mcts/selection.hpp"
#include "soaring/plan/mcts/planner.hpp"
