#pragma once
// The random policy (docs/dynamics.md#the-random-glider): the lower bound of
// the study.
//
// RandomPolicy draws one of the dynamics' moves uniformly, ignoring the
// limits (Dynamics::all_moves), and holds each control whose move would
// leave its range (Dynamics::hold). For the Glider the bank then performs a
// random walk whose stationary distribution is uniform over the levels (in
// still air it sinks 0.80 m/s, tests/test_random_glider.cpp). Drawing
// uniformly among the allowed moves only would weight the two limit levels
// by 2/3 (detailed balance: 1/3 out of the neighbour against 1/2 back) and
// sink 0.78 m/s. For the Sailplane each of its two controls performs such a
// walk, uniform over its levels (tests/test_sailplane.cpp). Its choice for decision k of glider g depends only on
// (seed, g, k): the same on any thread count.

#include <algorithm>
#include <cstdint>

#include "soaring/core/random.hpp"
#include "soaring/dynamics/bank.hpp"
#include "soaring/dynamics/concepts.hpp"
#include "soaring/dynamics/glider.hpp"

namespace soaring {

template <Dynamics D = Glider>
class RandomPolicy {
 public:
  RandomPolicy(const D& dynamics, std::uint64_t seed, std::uint64_t glider)
      : rng_(seed, RngDomain::policy), glider_(glider), dynamics_(dynamics) {}

  // The move for decision number `decision`.
  [[nodiscard]] int decide(const typename D::State& s, std::uint64_t decision) const noexcept {
    const double u = rng_.uniform(glider_, decision);
    const Moves all = dynamics_.all_moves();
    const int pick = std::min(all.count - 1, static_cast<int>(all.count * u));
    return dynamics_.hold(s, all.move[static_cast<std::size_t>(pick)]);
  }

  // Applies a move to the state's controls.
  void apply(typename D::State& s, int move) const { dynamics_.apply(s, move); }

  [[nodiscard]] const D& dynamics() const noexcept { return dynamics_; }

 private:
  CounterRng rng_;
  std::uint64_t glider_;
  D dynamics_;
};

}  // namespace soaring
