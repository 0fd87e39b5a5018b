#pragma once
// Bank moves and the random policy (SPEC 2 and 5).
//
// A move changes the bank by -1, 0 or +1 steps (10 deg); at the bank limit
// only the moves that stay inside are offered (allowed_moves, used by the
// planner). RandomPolicy draws one of the three moves uniformly and holds
// the bank when the draw would leave the limit: the bank then performs a
// random walk whose stationary distribution is uniform over the levels, as
// SPEC 2 states (in still air it sinks 0.80 m/s, tests/test_random_glider.cpp).
// Drawing uniformly among the allowed moves only would weight the two limit
// levels by 2/3 (detailed balance: 1/3 out of the neighbour against 1/2 back)
// and sink 0.78 m/s. Its choice for decision k of glider g depends only on
// (seed, g, k): the same on any thread count.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <span>

#include "soaring/core/random.hpp"
#include "soaring/dynamics/glider.hpp"

namespace soaring {

// The allowed moves at bank level `level` (in steps, |level| <= max_level).
struct Moves {
  std::array<int, 3> move{};
  int count = 0;
  [[nodiscard]] std::span<const int> view() const noexcept { return {move.data(), static_cast<std::size_t>(count)}; }
};

inline Moves allowed_moves(int level, int max_level) noexcept {
  Moves m;
  for (int d = -1; d <= 1; ++d)
    if (std::abs(level + d) <= max_level) m.move[m.count++] = d;
  return m;
}

// Bank level (in steps) of a state; the bank is always a whole number of steps.
inline int bank_level(const GliderState& s, const GliderParams& p) noexcept {
  return static_cast<int>(std::lround(s.bank / p.bank_step()));
}
inline int max_bank_level(const GliderParams& p) noexcept { return (p.bank_levels() - 1) / 2; }

class RandomPolicy {
 public:
  RandomPolicy(const GliderParams& params, std::uint64_t seed, std::uint64_t glider)
      : rng_(seed, RngDomain::policy), glider_(glider), params_((params.validate(), params)) {}

  // The move (-1, 0 or +1 bank steps) for decision number `decision`.
  [[nodiscard]] int decide(const GliderState& s, std::uint64_t decision) const noexcept {
    const double u = rng_.uniform(glider_, decision);
    const int move = std::min(2, static_cast<int>(3.0 * u)) - 1;
    return std::abs(bank_level(s, params_) + move) <= max_bank_level(params_) ? move : 0;
  }

  // Applies a move to the state's bank.
  void apply(GliderState& s, int move) const noexcept {
    s.bank = (bank_level(s, params_) + move) * params_.bank_step();
  }

 private:
  CounterRng rng_;
  std::uint64_t glider_;
  GliderParams params_;
};

}  // namespace soaring
