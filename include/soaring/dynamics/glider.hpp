#pragma once
// Glider dynamics and energy accounting (docs/dynamics.md).
//
// Non-dimensional vector form (v_c, t_c, l_c of Scales; gravity = 1):
//   du/dt = c_L V^2 L_hat - c_D V v - z_hat,   dr/dt = u,
// with v = u - w the air velocity, V = |v| and L_hat the unit lift direction,
// perpendicular to v and rotated by the bank mu about v from the vertical
// plane through v:
//   n_up   = (-v_x v_z, -v_y v_z, v_h^2) / (v_h V),  n_side = (-v_y, v_x, 0) / v_h,
//   L_hat  = cos(mu) n_up + sin(mu) n_side       (positive bank turns left).
// Energy eps = V^2 / 2 + z changes at
//   d eps/dt = -c_D V^3 + w_z - v . Dw/Dt,
// the drag, updraft and gust terms, Dw/Dt the wind's derivative along the path.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/core/scales.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/dynamics/bank.hpp"
#include "soaring/dynamics/concepts.hpp"
#include "soaring/dynamics/integrators.hpp"

namespace soaring {

// Runtime parameters, SI units and degrees; validated by Glider. The bank
// control and timing (bank_step_deg, bank_limit_deg, decision_interval, dt,
// scales) are the BankControlParams members.
struct GliderParams : BankControlParams {
  double lift_coefficient = 1.0;         // c_L (the printed "15" is the glide ratio)
  double drag_coefficient = 1.0 / 15.0;  // c_D: glide ratio c_L / c_D = 15

  void validate() const {
    detail::require_positive(lift_coefficient, "GliderParams.lift_coefficient");
    detail::require_positive(drag_coefficient, "GliderParams.drag_coefficient");
    BankControlParams::validate("GliderParams");
  }
};

// Non-dimensional state: position, ground velocity, bank angle [rad].
struct GliderState {
  Vec3 position;
  Vec3 velocity;
  double bank = 0.0;
};

// The paper's glider: fixed c_L and c_D, bank control (a Dynamics model).
class Glider {
 public:
  using Params = GliderParams;
  using State = GliderState;
  // The acceleration depends on u - w only and commutes with rotations about
  // the vertical (plan/segment_map.hpp tabulates segments on that basis).
  static constexpr bool air_relative = true;
  // The held bank in the form the rates use.
  using Control = BankTrig;

  explicit Glider(const GliderParams& params = {})
      : params_((params.validate(), params)), trig_(params_) {
    cl_ = params_.lift_coefficient;
    cd_ = params_.drag_coefficient;
    max_level_ = params_.max_bank_level();
  }

  [[nodiscard]] const GliderParams& params() const noexcept { return params_; }

  // cos and sin of the state's bank (tabulated for the whole levels).
  [[nodiscard]] Control control(const GliderState& s) const noexcept { return trig_(s.bank); }

  // du/dt at ground velocity u in wind w with bank mu (vector form above).
  [[nodiscard]] Vec3 acceleration(const Vec3& u, const Vec3& w, double bank) const noexcept {
    return acceleration(u, w, Control{std::cos(bank), std::sin(bank)});
  }
  [[nodiscard]] Vec3 acceleration(const Vec3& u, const Vec3& w, const Control& c) const noexcept {
    return lift_drag_acceleration(u, w, c, cl_, cd_);
  }

  // The drag term of d eps/dt: -c_D V^3.
  [[nodiscard]] double drag_power(const Vec3& u, const Vec3& w, const Control&) const noexcept {
    const double speed = norm(u - w);
    return -cd_ * speed * speed * speed;
  }

  // eps = V^2 / 2 + z in wind w.
  [[nodiscard]] static double energy(const GliderState& s, const Vec3& w) noexcept {
    return point_mass_energy(s.position, s.velocity, w);
  }

  // One RK4 step of length h from time t (dynamics/integrators.hpp; other
  // integrators: integrate_step_with<I>); wind(x, t) -> Vec3 gives the wind
  // at each stage.
  template <class WindAt>
  [[nodiscard]] GliderState step(const GliderState& s, double t, double h, WindAt&& wind) const {
    return rk4_step(*this, s, t, h, wind);
  }
  // The same, integrating the three energy components with the stages;
  // sample(x, u, t) -> WindSample supplies the wind and Dw/Dt.
  template <class Sampler>
  [[nodiscard]] GliderState step(const GliderState& s, double t, double h, Sampler&& sample,
                                 EnergyBudget& budget) const {
    return rk4_step(*this, s, t, h, sample, budget);
  }

  // ---- controls (Dynamics) ----

  // Bank moves -1, 0, +1 steps; at the limit only the ones that stay inside.
  [[nodiscard]] Moves moves(const GliderState& s) const noexcept {
    return allowed_moves(level(s), max_level_);
  }
  [[nodiscard]] Moves all_moves() const noexcept { return allowed_moves(0, 1); }
  [[nodiscard]] bool allowed(const GliderState& s, int move) const noexcept {
    return move >= -1 && move <= 1 && std::abs(level(s) + move) <= max_level_;
  }
  // A move that would leave the limit holds the bank.
  [[nodiscard]] int hold(const GliderState& s, int move) const noexcept {
    return allowed(s, move) ? move : 0;
  }
  void apply(GliderState& s, int move) const {
    detail::require(allowed(s, move), "Glider move", move,
                    "-1, 0 or +1 bank steps, staying inside the bank limit");
    s.bank = (level(s) + move) * params_.bank_step();
  }

  // Sets the bank, checking the limit (a state with |bank| beyond it is invalid).
  void set_bank(GliderState& s, double bank) const {
    detail::require(std::isfinite(bank) && std::abs(bank) <= params_.bank_limit() + 1e-12,
                    "GliderState.bank", bank, "|bank| <= GliderParams.bank_limit_deg (in rad)");
    s.bank = bank;
  }

  // Rejects a non-finite state or a bank that is not a whole level within
  // the limit.
  void validate(const GliderState& s) const {
    detail::require(is_finite(s.position), "GliderState.position", s.position.x,
                    "finite coordinates");
    detail::require(is_finite(s.velocity), "GliderState.velocity", s.velocity.x,
                    "finite components");
    require_bank(s.bank, params_, "GliderState.bank");
  }

  // Initial state at x (docs/flight.md#initial-states-initial_state): paper:
  // horizontal ground velocity 1 (10 m/s) along `heading`, bank 0;
  // reference: the steady straight glide in still air (airspeed 9.99 m/s,
  // sink 0.6645 m/s), the bank level drawn uniformly by r01 in [0, 1).
  [[nodiscard]] GliderState start(const Vec3& x, double heading, InitialCondition kind,
                                  double r01) const {
    GliderState s;
    s.position = x;
    const double ch = std::cos(heading), sh = std::sin(heading);
    if (kind == InitialCondition::paper) {
      s.velocity = Vec3{ch, sh, 0.0};
      return s;
    }
    // Steady straight glide: lift c_L V^2 = g cos(gamma), tan(gamma) = c_D / c_L.
    const double gamma = std::atan(cd_ / cl_);
    const double speed = std::sqrt(std::cos(gamma) / cl_);
    s.velocity = Vec3{speed * std::cos(gamma) * ch, speed * std::cos(gamma) * sh,
                      -speed * std::sin(gamma)};
    const int levels = params_.bank_levels();
    const int l = std::min(levels - 1, static_cast<int>(levels * r01)) - (levels - 1) / 2;
    s.bank = l * params_.bank_step();
    return s;
  }

  // Bank level + max level: 0 .. bank_levels() - 1.
  [[nodiscard]] int control_index(const GliderState& s) const noexcept {
    return level(s) + max_level_;
  }
  [[nodiscard]] int control_count() const noexcept { return params_.bank_levels(); }
  [[nodiscard]] double bank(const GliderState& s) const noexcept { return s.bank; }
  [[nodiscard]] double lift_coefficient(const GliderState&) const noexcept { return cl_; }
  [[nodiscard]] double decision_interval() const noexcept { return params_.decision_interval; }
  [[nodiscard]] double dt() const noexcept { return params_.dt; }
  [[nodiscard]] const Scales& scales() const noexcept { return params_.scales; }

 private:
  [[nodiscard]] int level(const GliderState& s) const noexcept { return trig_.level(s.bank); }

  GliderParams params_;
  BankTrigTable trig_;
  double cl_ = 1.0, cd_ = 1.0 / 15.0;
  int max_level_ = 4;
};

static_assert(Dynamics<Glider>, "Glider must model Dynamics");

}  // namespace soaring
