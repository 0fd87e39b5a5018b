#pragma once
// Sailplane dynamics (docs/dynamics.md#the-sailplane): a point-mass glider
// with a parabolic drag polar and two controls, the bank and the lift
// coefficient (speed to fly).
//
// Non-dimensional vector form (v_c, t_c, l_c of Scales; gravity = 1):
//   du/dt = kappa c_L V^2 L_hat - kappa c_D V v - z_hat,   dr/dt = u,
//   c_D = c_D0 + k c_L^2,   kappa = rho v_c^2 / (2 (m/S) g),
// with v = u - w, V = |v| and L_hat the unit lift direction of Glider
// (glider.hpp). kappa is the wing-loading factor: the dimensional lift per
// unit mass is rho V^2 S c_L / (2 m), which in units of g at airspeeds in
// units of v_c is kappa c_L V^2. Glider's equations are the case kappa = 1
// (a wing loading of rho v_c^2 / (2 g), 6.1 kg/m^2: a paraglider's, not a
// sailplane's), which is why it flies at 10 m/s. Energy eps = V^2 / 2 + z
// changes at
//   d eps/dt = -kappa c_D V^3 + w_z - v . Dw/Dt.
//
// Controls: the bank is a whole number of bank steps within the limit
// (bank.hpp, as the Glider); c_L is a whole number of lift steps within
// [c_L_min, c_L_max] (its "lift levels" 0 .. lift_levels - 1). A move is a
// bank move b and a lift move l, each in {-1, 0, +1} step, coded b + 3 l:
//   -4 -3 -2 | -1 0 +1 | +2 +3 +4      (l = -1 | 0 | +1, b = -1, 0, +1 within)
// so 0 holds both and -1, 0, +1 are the Glider's bank-only moves.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <string>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/core/scales.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/dynamics/bank.hpp"
#include "soaring/dynamics/concepts.hpp"
#include "soaring/dynamics/integrators.hpp"

namespace soaring {

// Runtime parameters, SI units and degrees; validated by Sailplane. The
// bank control and timing are the BankControlParams members. Defaults: a
// 15 m standard-class sailplane (docs/dynamics.md#the-sailplane): best
// glide 40 at c_L 0.76 (27.5 m/s), minimum sink 0.60 m/s at c_L 1.31
// (20.9 m/s).
struct SailplaneParams : BankControlParams {
  // k = 1 / (pi e AR): lifting-line induced drag, AR ~ 21.4, e ~ 0.9.
  double induced_drag_factor = 0.0165;
  // c_D0 = 1 / (4 k E^2) with best glide ratio E = 40.
  double zero_lift_drag = 1.0 / (6400.0 * 0.0165);
  double wing_loading = 35.0;       // m/S [kg/m^2]
  double air_density = 1.225;       // rho [kg/m^3], sea level
  double lift_coefficient_min = 0.3;
  double lift_coefficient_max = 1.4;
  double lift_coefficient_step = 0.1;

  // Lift levels c_L_min + i step, i = 0 .. lift_levels() - 1: 12 for the defaults.
  [[nodiscard]] int lift_levels() const noexcept {
    return static_cast<int>(
               std::lround((lift_coefficient_max - lift_coefficient_min) / lift_coefficient_step)) +
           1;
  }
  [[nodiscard]] double lift_coefficient_of(int level) const noexcept {
    return lift_coefficient_min + level * lift_coefficient_step;
  }
  // kappa = rho v_c^2 / (2 (m/S) g), g = v_c / t_c of the scales.
  [[nodiscard]] double wing_loading_factor() const noexcept {
    return air_density * scales.velocity * scales.velocity /
           (2.0 * wing_loading * scales.gravity());
  }

  void validate() const {
    using detail::require;
    require(std::isfinite(zero_lift_drag) && zero_lift_drag > 0.0,
            "SailplaneParams.zero_lift_drag", zero_lift_drag, "a finite number > 0 (c_D0)");
    require(std::isfinite(induced_drag_factor) && induced_drag_factor >= 0.0,
            "SailplaneParams.induced_drag_factor", induced_drag_factor,
            "a finite number >= 0 (k of c_D = c_D0 + k c_L^2)");
    require(std::isfinite(wing_loading) && wing_loading > 0.0, "SailplaneParams.wing_loading",
            wing_loading, "a finite number > 0 [kg/m^2]");
    require(std::isfinite(air_density) && air_density > 0.0, "SailplaneParams.air_density",
            air_density, "a finite number > 0 [kg/m^3]");
    require(std::isfinite(lift_coefficient_min) && lift_coefficient_min > 0.0,
            "SailplaneParams.lift_coefficient_min", lift_coefficient_min, "a finite number > 0");
    require(std::isfinite(lift_coefficient_max) && lift_coefficient_max >= lift_coefficient_min,
            "SailplaneParams.lift_coefficient_max", lift_coefficient_max,
            "a finite number >= lift_coefficient_min = " + detail::to_text(lift_coefficient_min));
    require(std::isfinite(lift_coefficient_step) && lift_coefficient_step > 0.0,
            "SailplaneParams.lift_coefficient_step", lift_coefficient_step,
            "a finite number > 0");
    const double steps = (lift_coefficient_max - lift_coefficient_min) / lift_coefficient_step;
    if (!(std::abs(steps - std::round(steps)) < 1e-9 && steps <= 1000.0))
      detail::throw_invalid("SailplaneParams.lift_coefficient_max", lift_coefficient_max,
                            "lift_coefficient_min + a whole number (<= 1000) of "
                            "lift_coefficient_step = " +
                                detail::to_text(lift_coefficient_step));
    BankControlParams::validate("SailplaneParams");
  }
};

// Non-dimensional state: position, ground velocity, bank angle [rad] and the
// lift coefficient held (one of the lift levels; kept as the value, not the
// level, so records and the user read c_L directly).
struct SailplaneState {
  Vec3 position;
  Vec3 velocity;
  double bank = 0.0;
  double lift_coefficient = 0.8;
};

// A sailplane with a parabolic polar, bank and c_L control (a Dynamics model).
class Sailplane {
 public:
  using Params = SailplaneParams;
  using State = SailplaneState;
  // The acceleration depends on u - w only and commutes with rotations about
  // the vertical (plan/segment_map.hpp tabulates segments on that basis).
  static constexpr bool air_relative = true;
  // The held controls in the form the rates use: cos and sin of the bank,
  // kappa c_L and kappa c_D.
  struct Control {
    BankTrig bank;
    double lift = 0.0, drag = 0.0;
  };

  static constexpr int bank_move(int move) noexcept { return move - 3 * lift_move(move); }
  static constexpr int lift_move(int move) noexcept { return (move + 4) / 3 - 1; }
  static constexpr int move_code(int bank, int lift) noexcept { return bank + 3 * lift; }

  explicit Sailplane(const SailplaneParams& params = {})
      : params_((params.validate(), params)), bank_trig_(params_) {
    kappa_ = params_.wing_loading_factor();
    // The start level: nearest best L/D, c_L* = sqrt(c_D0 / k) (the top
    // level when k = 0: the glide ratio c_L / c_D0 grows with c_L).
    const int top = params_.lift_levels() - 1;
    int start = top;
    if (params_.induced_drag_factor > 0.0) {
      const double best = std::sqrt(params_.zero_lift_drag / params_.induced_drag_factor);
      const double x = (best - params_.lift_coefficient_min) / params_.lift_coefficient_step;
      start = static_cast<int>(std::clamp(std::lround(x), 0L, static_cast<long>(top)));
    }
    start_level_ = start;
  }

  [[nodiscard]] const SailplaneParams& params() const noexcept { return params_; }
  // kappa = rho v_c^2 / (2 (m/S) g).
  [[nodiscard]] double wing_loading_factor() const noexcept { return kappa_; }
  // c_D of the polar at c_L.
  [[nodiscard]] double drag_coefficient(double cl) const noexcept {
    return params_.zero_lift_drag + params_.induced_drag_factor * cl * cl;
  }
  // The lift level the paper and reference starts hold, and its c_L.
  [[nodiscard]] int start_lift_level() const noexcept { return start_level_; }
  [[nodiscard]] double start_lift_coefficient() const noexcept {
    return params_.lift_coefficient_of(start_level_);
  }

  [[nodiscard]] Control control(const SailplaneState& s) const noexcept {
    Control c;
    c.bank = bank_trig_(s.bank);
    c.lift = kappa_ * s.lift_coefficient;
    c.drag = kappa_ * drag_coefficient(s.lift_coefficient);
    return c;
  }

  // du/dt at ground velocity u in wind w with the held controls c (the
  // vector form above; the same function as Glider's, so that with
  // kappa = 1, k = 0 and c_L = 1 both give the same numbers).
#if defined(__GNUC__)
  [[gnu::always_inline]]
#endif
  [[nodiscard]] inline Vec3 acceleration(const Vec3& u, const Vec3& w,
                                         const Control& c) const noexcept {
    return lift_drag_acceleration(u, w, c.bank, c.lift, c.drag);
  }

  // The drag term of d eps/dt: -kappa c_D V^3.
  [[nodiscard]] double drag_power(const Vec3& u, const Vec3& w, const Control& c) const noexcept {
    const double speed = norm(u - w);
    return -c.drag * speed * speed * speed;
  }

  [[nodiscard]] static double energy(const SailplaneState& s, const Vec3& w) noexcept {
    return point_mass_energy(s.position, s.velocity, w);
  }

  // One RK4 step of length h from time t (dynamics/integrators.hpp).
  template <class WindAt>
  [[nodiscard]] SailplaneState step(const SailplaneState& s, double t, double h,
                                    WindAt&& wind) const {
    return rk4_step(*this, s, t, h, wind);
  }
  template <class Sampler>
  [[nodiscard]] SailplaneState step(const SailplaneState& s, double t, double h, Sampler&& sample,
                                    EnergyBudget& budget) const {
    return rk4_step(*this, s, t, h, sample, budget);
  }

  // ---- controls (Dynamics) ----

  // The allowed moves b + 3 l in ascending code order (l outer, b inner).
  [[nodiscard]] Moves moves(const SailplaneState& s) const noexcept {
    const int bl = bank_trig_.level(s.bank), ll = lift_level(s);
    const int bmax = bank_trig_.max_level(), ltop = params_.lift_levels() - 1;
    Moves m;
    for (int l = -1; l <= 1; ++l) {
      if (ll + l < 0 || ll + l > ltop) continue;
      for (int b = -1; b <= 1; ++b)
        if (std::abs(bl + b) <= bmax) m.add(move_code(b, l));
    }
    return m;
  }
  [[nodiscard]] Moves all_moves() const noexcept {
    Moves m;
    for (int code = -4; code <= 4; ++code) m.add(code);
    return m;
  }
  [[nodiscard]] bool allowed(const SailplaneState& s, int move) const noexcept {
    if (move < -4 || move > 4) return false;
    const int b = bank_move(move), l = lift_move(move);
    const int ll = lift_level(s) + l;
    return std::abs(bank_trig_.level(s.bank) + b) <= bank_trig_.max_level() &&
           ll >= 0 && ll <= params_.lift_levels() - 1;
  }
  // Each axis whose move would leave its range is held (so the random
  // pilot's walk is uniform over the levels of each axis); a code outside
  // -4..4 holds both.
  [[nodiscard]] int hold(const SailplaneState& s, int move) const noexcept {
    if (move < -4 || move > 4) return 0;
    int b = bank_move(move), l = lift_move(move);
    if (std::abs(bank_trig_.level(s.bank) + b) > bank_trig_.max_level()) b = 0;
    const int ll = lift_level(s) + l;
    if (ll < 0 || ll > params_.lift_levels() - 1) l = 0;
    return move_code(b, l);
  }
  void apply(SailplaneState& s, int move) const {
    detail::require(allowed(s, move), "Sailplane move", move,
                    "b + 3 l with b, l in {-1, 0, +1}, staying inside the bank limit and the "
                    "lift coefficient range");
    s.bank = (bank_trig_.level(s.bank) + bank_move(move)) * params_.bank_step();
    s.lift_coefficient = params_.lift_coefficient_of(lift_level(s) + lift_move(move));
  }

  // Rejects a non-finite state, a bank that is not a whole level within the
  // limit, or a c_L that is not one of the lift levels.
  void validate(const SailplaneState& s) const {
    detail::require(is_finite(s.position), "SailplaneState.position", s.position.x,
                    "finite coordinates");
    detail::require(is_finite(s.velocity), "SailplaneState.velocity", s.velocity.x,
                    "finite components");
    require_bank(s.bank, params_, "SailplaneState.bank");
    const double lo = params_.lift_coefficient_min, hi = params_.lift_coefficient_max;
    const double tol = 1e-9 * params_.lift_coefficient_step;
    if (!(std::isfinite(s.lift_coefficient) && s.lift_coefficient >= lo - tol &&
          s.lift_coefficient <= hi + tol))
      detail::throw_invalid("SailplaneState.lift_coefficient", s.lift_coefficient,
                            "[" + detail::to_text(lo) + ", " + detail::to_text(hi) +
                                "] (SailplaneParams.lift_coefficient_min, _max)");
    const double x = (s.lift_coefficient - lo) / params_.lift_coefficient_step;
    detail::require(std::abs(x - std::round(x)) < 1e-9, "SailplaneState.lift_coefficient",
                    s.lift_coefficient,
                    "lift_coefficient_min + a whole number of lift_coefficient_step");
  }

  // The steady straight glide in still air at c_L: kappa c_L V^2 = cos(gamma),
  // tan(gamma) = c_D / c_L; returns the ground velocity along `heading`.
  [[nodiscard]] Vec3 steady_glide_velocity(double cl, double heading) const noexcept {
    const double gamma = std::atan(drag_coefficient(cl) / cl);
    const double speed = std::sqrt(std::cos(gamma) / (kappa_ * cl));
    return {speed * std::cos(gamma) * std::cos(heading), speed * std::cos(gamma) * std::sin(heading),
            -speed * std::sin(gamma)};
  }

  // Initial state at x (docs/flight.md#initial-states-initial_state), c_L at
  // the start level (nearest best L/D): paper: horizontal ground velocity at
  // that c_L's steady straight-glide airspeed (26.7 m/s at the default start
  // level, c_L 0.8) along `heading`, bank 0; reference: the steady straight
  // glide in still air, the bank level drawn uniformly by r01 in [0, 1) as
  // the Glider's.
  [[nodiscard]] SailplaneState start(const Vec3& x, double heading, InitialCondition kind,
                                     double r01) const {
    SailplaneState s;
    s.position = x;
    s.lift_coefficient = start_lift_coefficient();
    const Vec3 glide = steady_glide_velocity(s.lift_coefficient, heading);
    if (kind == InitialCondition::paper) {
      const double speed = norm(glide);
      s.velocity = Vec3{speed * std::cos(heading), speed * std::sin(heading), 0.0};
      return s;
    }
    s.velocity = glide;
    const int levels = params_.bank_levels();
    const int l = std::min(levels - 1, static_cast<int>(levels * r01)) - (levels - 1) / 2;
    s.bank = l * params_.bank_step();
    return s;
  }

  // (bank level + max) + bank_levels * lift level.
  [[nodiscard]] int control_index(const SailplaneState& s) const noexcept {
    return bank_trig_.level(s.bank) + bank_trig_.max_level() +
           params_.bank_levels() * lift_level(s);
  }
  [[nodiscard]] int control_count() const noexcept {
    return params_.bank_levels() * params_.lift_levels();
  }
  // The lift level 0 .. lift_levels - 1 of the state's c_L.
  [[nodiscard]] int lift_level(const SailplaneState& s) const noexcept {
    return clamped_floor(
        (s.lift_coefficient - params_.lift_coefficient_min) / params_.lift_coefficient_step + 0.5);
  }
  [[nodiscard]] double bank(const SailplaneState& s) const noexcept { return s.bank; }
  [[nodiscard]] double lift_coefficient(const SailplaneState& s) const noexcept {
    return s.lift_coefficient;
  }
  [[nodiscard]] double decision_interval() const noexcept { return params_.decision_interval; }
  [[nodiscard]] double dt() const noexcept { return params_.dt; }
  [[nodiscard]] const Scales& scales() const noexcept { return params_.scales; }

 private:
  SailplaneParams params_;
  double kappa_ = 1.0;
  int start_level_ = 0;
  BankTrigTable bank_trig_;
};

static_assert(Dynamics<Sailplane>, "Sailplane must model Dynamics");

}  // namespace soaring
