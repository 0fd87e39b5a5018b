#pragma once
// The bank control shared by the point-mass models (docs/dynamics.md): the
// bank is a whole number of steps ("levels", 10 deg by default) within
// +-limit, changed by one step at a decision and held in between; decisions
// every decision_interval, RK4 steps of dt.

#include <cmath>
#include <cstdlib>
#include <numbers>
#include <string>
#include <string_view>

#include "soaring/core/errors.hpp"
#include "soaring/core/scales.hpp"
#include "soaring/dynamics/concepts.hpp"

namespace soaring {

// Runtime parameters of the bank control and the timing, SI units and degrees.
struct BankControlParams {
  double bank_step_deg = 10.0;      // one control move changes the bank by this
  double bank_limit_deg = 40.0;     // |bank| <= limit; a multiple of the step
  double decision_interval = 0.5;   // s between decisions (reference code: 1 s)
  double dt = 0.05;                 // s, integration step; divides the interval
  Scales scales = Scales::paper();

  [[nodiscard]] int steps_per_decision() const noexcept {
    return static_cast<int>(std::lround(decision_interval / dt));
  }
  // Bank levels -limit, ..., +limit: 9 for the defaults.
  [[nodiscard]] int bank_levels() const noexcept { return 2 * max_bank_level() + 1; }
  [[nodiscard]] int max_bank_level() const noexcept {
    return static_cast<int>(std::lround(bank_limit_deg / bank_step_deg));
  }
  [[nodiscard]] double bank_step() const noexcept {
    return bank_step_deg * std::numbers::pi / 180.0;
  }
  [[nodiscard]] double bank_limit() const noexcept {
    return bank_limit_deg * std::numbers::pi / 180.0;
  }

  // `owner` names the struct in messages (e.g. "GliderParams").
  void validate(std::string_view owner) const {
    const std::string o(owner);
    detail::require(std::isfinite(bank_step_deg) && bank_step_deg > 0.0 && bank_step_deg <= 90.0,
                    o + ".bank_step_deg", bank_step_deg, "a number in (0, 90] [deg]");
    detail::require(std::isfinite(bank_limit_deg) && bank_limit_deg >= 0.0 &&
                        bank_limit_deg < 90.0,
                    o + ".bank_limit_deg", bank_limit_deg, "a number in [0, 90) [deg]");
    const double levels = bank_limit_deg / bank_step_deg;
    detail::require(std::abs(levels - std::round(levels)) < 1e-9, o + ".bank_limit_deg",
                    bank_limit_deg, "a multiple of bank_step_deg");
    detail::require_positive(dt, o + ".dt");
    detail::require_positive(decision_interval, o + ".decision_interval");
    const double steps = decision_interval / dt;
    detail::require(steps >= 1.0 - 1e-9 && std::abs(steps - std::round(steps)) < 1e-9,
                    o + ".decision_interval", decision_interval,
                    "a positive integer multiple of dt");
    scales.validate();
  }
};

// The moves d in {-1, 0, +1} with |level + d| <= max_level, in that order.
inline Moves allowed_moves(int level, int max_level) noexcept {
  Moves m;
  for (int d = -1; d <= 1; ++d)
    if (std::abs(level + d) <= max_level) m.add(d);
  return m;
}

// Bank level (in steps) of a bank angle [rad] on a step [rad], rounded to
// the nearest (floor(x + 1/2) compiles to one rounding instruction, where
// lround is a library call; the planner asks at every segment).
inline int bank_level(double bank, double step) noexcept {
  return static_cast<int>(std::floor(bank / step + 0.5));
}
template <class S>
  requires requires(const S& s) { s.bank; }
inline int bank_level(const S& s, const BankControlParams& p) noexcept {
  return bank_level(s.bank, p.bank_step());
}
inline int max_bank_level(const BankControlParams& p) noexcept { return p.max_bank_level(); }

// Checks that `bank` is finite, within the limit and a whole number of steps.
inline void require_bank(double bank, const BankControlParams& p, std::string_view name) {
  detail::require(std::isfinite(bank) && std::abs(bank) <= p.bank_limit() + 1e-12, name, bank,
                  "|bank| <= bank_limit_deg (in rad)");
  const double level = bank / p.bank_step();
  detail::require(std::abs(level - std::round(level)) < 1e-9, name, bank,
                  "a whole number of bank_step_deg (in rad)");
}

}  // namespace soaring
