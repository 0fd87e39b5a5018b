#pragma once
// The Planner concept (docs/concepts.md#planner-soaringplanconceptshpp):
// what chooses a glider's move at a decision, given its state and what it
// believes about the wind.
//
// Required expressions, for `Pl p`, `const Pl::dynamics_type::State s`,
// `const Pl::predictor_type w`, double t (non-dimensional) and
// std::uint64_t k:
//
//   | expression              | type     | meaning                                        |
//   | ----------------------- | -------- | ---------------------------------------------- |
//   | typename Pl::dynamics_type  |      | the Dynamics model it steers                   |
//   | typename Pl::predictor_type |      | the Predictor it reads                         |
//   | p.decide(s, w, t, k)    | Decision | the move of decision k from s at time t        |
//
// `k` numbers the decisions of one glider; a planner's randomness is keyed
// by it (and by its seed and glider index), so a decision is the same on
// any thread count. Models: Mcts<P, D, Tree> (plan/mcts.hpp) and
// RandomPlanner<D> (plan/random_planner.hpp). PlannerPilot
// (sim/pilots.hpp) flies any of them.

#include <array>
#include <concepts>
#include <cstdint>

#include "soaring/dynamics/concepts.hpp"
#include "soaring/predict/concepts.hpp"

namespace soaring {

// What a planner decided. A planner that searches fills the root
// statistics; the others leave them at zero.
struct Decision {
  int move = 0;               // the move taken (a Dynamics move code)
  double expected_gain = 0.0; // mean predicted energy gain of that move (v_c^2)
  int children = 0;           // root children (allowed moves)
  std::array<int, Moves::max_moves> moves{};
  std::array<int, Moves::max_moves> visits{};
  std::array<double, Moves::max_moves> values{};
  int nodes = 0;              // tree size after the decision
};

template <class Pl>
concept Planner =
    Dynamics<typename Pl::dynamics_type> && Predictor<typename Pl::predictor_type> &&
    requires(Pl p, const typename Pl::dynamics_type::State& s,
             const typename Pl::predictor_type& w, double t, std::uint64_t k) {
      { p.decide(s, w, t, k) } -> std::same_as<Decision>;
    };

}  // namespace soaring
