#pragma once
// The bank control shared by the point-mass models (docs/dynamics.md): the
// bank is a whole number of steps ("levels", 10 deg by default) within
// +-limit, changed by one step at a decision and held in between; decisions
// every decision_interval, RK4 steps of dt.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <numbers>
#include <string>
#include <string_view>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/core/scales.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/dynamics/concepts.hpp"

namespace soaring {

// Runtime parameters of the bank control and the timing, SI units and degrees.
struct BankControlParams {
  static constexpr double max_levels = 1000;                // bank_limit_deg / bank_step_deg
  static constexpr double max_steps_per_decision = 1e6;     // decision_interval / dt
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
    // The level and step counts are ints (max_bank_level, steps_per_decision):
    // bounded, or a huge ratio (every double above 2^53 is "whole") would pass
    // and overflow.
    const double levels = bank_limit_deg / bank_step_deg;
    detail::require(std::abs(levels - std::round(levels)) < 1e-9 && levels <= max_levels,
                    o + ".bank_limit_deg", bank_limit_deg,
                    "a multiple of bank_step_deg, at most 1000 steps");
    detail::require_positive(dt, o + ".dt");
    detail::require_positive(decision_interval, o + ".decision_interval");
    const double steps = decision_interval / dt;
    detail::require(steps >= 1.0 - 1e-9 && std::abs(steps - std::round(steps)) < 1e-9 &&
                        steps <= max_steps_per_decision,
                    o + ".decision_interval", decision_interval,
                    "a positive integer multiple of dt, at most 10^6 steps");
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

// floor(x) as an int, x clamped to +-10^9 first (NaN: -10^9), so a bank or
// a lift coefficient far outside its range (a state given from Python) is a
// level far outside the range rather than an undefined conversion.
inline int clamped_floor(double x) noexcept {
  double y = std::floor(x);
  y = y > -1e9 ? y : -1e9;  // NaN too
  y = y < 1e9 ? y : 1e9;
  return static_cast<int>(y);
}

// Bank level (in steps) of a bank angle [rad] on a step [rad], rounded to
// the nearest (floor(x + 1/2) compiles to one rounding instruction, where
// lround is a library call; the planner asks at every segment).
inline int bank_level(double bank, double step) noexcept {
  return clamped_floor(bank / step + 0.5);
}
template <class S>
  requires requires(const S& s) { s.bank; }
inline int bank_level(const S& s, const BankControlParams& p) noexcept {
  return bank_level(s.bank, p.bank_step());
}
inline int max_bank_level(const BankControlParams& p) noexcept { return p.max_bank_level(); }

// cos and sin of a bank angle, tabulated for the whole levels (a model's
// control(s) asks at every planned segment).
struct BankTrig {
  double cos_bank = 1.0, sin_bank = 0.0;
};
class BankTrigTable {
 public:
  BankTrigTable() = default;
  explicit BankTrigTable(const BankControlParams& p)
      : step_(p.bank_step()), inv_step_(1.0 / p.bank_step()), max_(p.max_bank_level()) {
    for (int l = -max_; l <= max_; ++l) {
      const double b = l * step_;
      table_.push_back({std::cos(b), std::sin(b)});
    }
  }
  // floor(bank / step + 1/2) with the division done once.
  [[nodiscard]] int level(double bank) const noexcept {
    return clamped_floor(bank * inv_step_ + 0.5);
  }
  [[nodiscard]] int max_level() const noexcept { return max_; }
  [[nodiscard]] BankTrig operator()(double bank) const noexcept {
    const int l = level(bank);
    if (l >= -max_ && l <= max_ && l * step_ == bank)
      return table_[static_cast<std::size_t>(l + max_)];
    return {std::cos(bank), std::sin(bank)};
  }

 private:
  double step_ = 1.0, inv_step_ = 1.0;
  int max_ = 0;
  std::vector<BankTrig> table_;
};

// du/dt = lift V^2 L_hat - drag V v - z_hat of a point mass at ground
// velocity u in wind w (v = u - w, V = |v|), with L_hat the unit lift
// direction rotated by the bank about v from the vertical plane through v
// (docs/dynamics.md); `lift` and `drag` are the coefficients times the
// model's wing-loading factor (1 for the Glider). Forced inline: the
// planner's inner loop.
#if defined(__GNUC__)
[[gnu::always_inline]]
#endif
inline Vec3 lift_drag_acceleration(const Vec3& u, const Vec3& w, const BankTrig& bank, double lift,
                                   double drag) noexcept {
  const Vec3 v = u - w;
  const double vh2 = v.x * v.x + v.y * v.y;
  const double speed2 = vh2 + v.z * v.z;
  const double speed = std::sqrt(speed2);
  // A purely vertical airspeed has no vertical plane through v; it never
  // occurs in flight, and the tiny floor only keeps the formula finite.
  const double vh = std::sqrt(std::max(vh2, 1e-300));
  // lift V^2 L_hat with the factors of n_up (1 / (v_h V)) and n_side (1 / v_h)
  // folded into one division.
  const double a = lift * speed / vh;
  const double up = a * bank.cos_bank;            // lift V^2 cos(mu) / (v_h V)
  const double side = a * speed * bank.sin_bank;  // lift V^2 sin(mu) / v_h
  const Vec3 l{-v.x * v.z * up - v.y * side, -v.y * v.z * up + v.x * side, vh2 * up};
  return l - v * (drag * speed) - Vec3{0.0, 0.0, 1.0};
}

// Checks that `bank` is finite, within the limit and a whole number of steps.
inline void require_bank(double bank, const BankControlParams& p, std::string_view name) {
  detail::require(std::isfinite(bank) && std::abs(bank) <= p.bank_limit() + 1e-12, name, bank,
                  "|bank| <= bank_limit_deg (in rad)");
  const double level = bank / p.bank_step();
  detail::require(std::abs(level - std::round(level)) < 1e-9, name, bank,
                  "a whole number of bank_step_deg (in rad)");
}

}  // namespace soaring
