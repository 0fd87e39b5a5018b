#pragma once
// The random planner (docs/dynamics.md#the-random-glider): the lower bound
// of the study.
//
// RandomPlanner draws one of the dynamics' moves uniformly, ignoring the
// limits (Dynamics::all_moves), and holds each control whose move would
// leave its range (held_move). For the Glider the bank then performs a
// random walk whose stationary distribution is uniform over the levels.
// Drawing uniformly among the allowed moves only would weight the two limit
// levels by 2/3 (detailed balance: 1/3 out of the neighbour against 1/2
// back). For the Sailplane each of its two controls performs such a walk,
// uniform over its levels. Its choice for decision k of glider g depends
// only on (seed, g, k): the same on any thread count. It reads no wind: its
// predictor is NoInformation.

#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "soaring/core/random.hpp"
#include "soaring/dynamics/concepts.hpp"
#include "soaring/dynamics/glider.hpp"
#include "soaring/plan/concepts.hpp"
#include "soaring/predict/no_information.hpp"

namespace soaring {

template <Dynamics D = Glider>
class RandomPlanner {
 public:
  using dynamics_type = D;
  using predictor_type = NoInformation;

  RandomPlanner(const D& dynamics, std::uint64_t seed, std::uint64_t glider)
      : rng_(seed, RngDomain::policy), glider_(glider), dynamics_(dynamics) {}

  // The move of decision number `decision` (the predictor and time are not read).
  [[nodiscard]] Decision decide(const typename D::State& s, const NoInformation& /*wind*/,
                                double /*t*/, std::uint64_t decision) const noexcept {
    const double u = rng_.uniform(glider_, decision);
    const Moves all = dynamics_.all_moves();
    const int pick = std::min(all.count - 1, static_cast<int>(all.count * u));
    Decision out;
    out.move = held_move(dynamics_, s, all.move[static_cast<std::size_t>(pick)]);
    return out;
  }

  [[nodiscard]] const D& dynamics() const noexcept { return dynamics_; }

 private:
  CounterRng rng_;
  std::uint64_t glider_;
  D dynamics_;
};

}  // namespace soaring
