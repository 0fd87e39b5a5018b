#pragma once
// Glider dynamics and energy accounting (SPEC section 2).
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

#include <cmath>
#include <numbers>

#include "soaring/core/errors.hpp"
#include "soaring/core/scales.hpp"
#include "soaring/core/vec.hpp"

namespace soaring {

// Runtime parameters, SI units and degrees; validated by Glider.
struct GliderParams {
  double lift_coefficient = 1.0;         // c_L (the printed "15" is the glide ratio)
  double drag_coefficient = 1.0 / 15.0;  // c_D: glide ratio c_L / c_D = 15
  double bank_step_deg = 10.0;           // one control move changes the bank by this
  double bank_limit_deg = 40.0;          // |bank| <= limit; a multiple of the step
  double decision_interval = 0.5;        // s between decisions (reference code: 1 s)
  double dt = 0.05;                      // s, integration step; divides the interval
  Scales scales = Scales::paper();

  static GliderParams paper() { return {}; }
  static GliderParams reference() {
    GliderParams p;
    p.decision_interval = 1.0;
    return p;
  }

  [[nodiscard]] int steps_per_decision() const noexcept {
    return static_cast<int>(std::lround(decision_interval / dt));
  }
  // Bank levels -limit, ..., +limit: 9 for the defaults.
  [[nodiscard]] int bank_levels() const noexcept {
    return 2 * static_cast<int>(std::lround(bank_limit_deg / bank_step_deg)) + 1;
  }
  [[nodiscard]] double bank_step() const noexcept {
    return bank_step_deg * std::numbers::pi / 180.0;
  }
  [[nodiscard]] double bank_limit() const noexcept {
    return bank_limit_deg * std::numbers::pi / 180.0;
  }

  void validate() const {
    detail::require_positive(lift_coefficient, "GliderParams.lift_coefficient");
    detail::require_positive(drag_coefficient, "GliderParams.drag_coefficient");
    detail::require(std::isfinite(bank_step_deg) && bank_step_deg > 0.0 && bank_step_deg <= 90.0,
                    "GliderParams.bank_step_deg", bank_step_deg, "a number in (0, 90] [deg]");
    detail::require(std::isfinite(bank_limit_deg) && bank_limit_deg >= 0.0 &&
                        bank_limit_deg < 90.0,
                    "GliderParams.bank_limit_deg", bank_limit_deg, "a number in [0, 90) [deg]");
    const double levels = bank_limit_deg / bank_step_deg;
    detail::require(std::abs(levels - std::round(levels)) < 1e-9, "GliderParams.bank_limit_deg",
                    bank_limit_deg, "a multiple of bank_step_deg");
    detail::require_positive(dt, "GliderParams.dt");
    detail::require_positive(decision_interval, "GliderParams.decision_interval");
    const double steps = decision_interval / dt;
    detail::require(steps >= 1.0 - 1e-9 && std::abs(steps - std::round(steps)) < 1e-9,
                    "GliderParams.decision_interval", decision_interval,
                    "a positive integer multiple of dt");
    scales.validate();
  }
};

// Non-dimensional state: position, ground velocity, bank angle [rad].
struct GliderState {
  Vec3 position;
  Vec3 velocity;
  double bank = 0.0;
};

// The wind and its derivative along the path at one point, for energy
// accounting: `along` = dw/dt + (u . grad) w.
struct WindSample {
  Vec3 wind;
  Vec3 along;
};

// Integrated energy components (non-dimensional energy per unit mass, v_c^2).
struct EnergyBudget {
  double drag = 0.0;     // integral of -c_D V^3
  double updraft = 0.0;  // integral of w_z
  double gust = 0.0;     // integral of -v . Dw/Dt
  [[nodiscard]] double total() const noexcept { return drag + updraft + gust; }
};

class Glider {
 public:
  explicit Glider(const GliderParams& params = {}) : params_((params.validate(), params)) {
    cl_ = params_.lift_coefficient;
    cd_ = params_.drag_coefficient;
  }

  [[nodiscard]] const GliderParams& params() const noexcept { return params_; }

  // du/dt at ground velocity u in wind w with bank mu (SPEC 2).
  [[nodiscard]] Vec3 acceleration(const Vec3& u, const Vec3& w, double bank) const noexcept {
    return acceleration(u, w, std::cos(bank), std::sin(bank));
  }
  // The same with cos(bank) and sin(bank) given (the planner tabulates them;
  // forced inline: it is the planner's inner loop, four calls per segment).
#if defined(__GNUC__)
  [[gnu::always_inline]]
#endif
  [[nodiscard]] inline Vec3 acceleration(const Vec3& u, const Vec3& w, double cos_bank,
                                  double sin_bank) const noexcept {
    const Vec3 v = u - w;
    const double vh2 = v.x * v.x + v.y * v.y;
    const double speed2 = vh2 + v.z * v.z;
    const double speed = std::sqrt(speed2);
    // A purely vertical airspeed has no vertical plane through v; it never
    // occurs in flight, and the tiny floor only keeps the formula finite.
    const double vh = std::sqrt(std::max(vh2, 1e-300));
    // c_L V^2 L_hat with the factors of n_up (1 / (v_h V)) and n_side (1 / v_h)
    // folded into one division (the planner's inner loop).
    const double a = cl_ * speed / vh;
    const double up = a * cos_bank;            // c_L V^2 cos(mu) / (v_h V)
    const double side = a * speed * sin_bank;  // c_L V^2 sin(mu) / v_h
    const Vec3 lift{-v.x * v.z * up - v.y * side, -v.y * v.z * up + v.x * side, vh2 * up};
    return lift - v * (cd_ * speed) - Vec3{0.0, 0.0, 1.0};
  }

  // eps = V^2 / 2 + z in wind w.
  [[nodiscard]] static double energy(const GliderState& s, const Vec3& w) noexcept {
    return 0.5 * norm_squared(s.velocity - w) + s.position.z;
  }

  // One classical RK4 step of length h from time t; wind(x, t) -> Vec3 gives
  // the wind at each stage (a field's current value, a predictor's mean, ...).
  template <class WindAt>
  [[nodiscard]] GliderState step(const GliderState& s, double t, double h, WindAt&& wind) const {
    const auto f = [&](const Vec3& r, const Vec3& u, double tt, Vec3& dr, Vec3& du) {
      dr = u;
      du = acceleration(u, wind(r, tt), s.bank);
    };
    Vec3 k1r, k1u, k2r, k2u, k3r, k3u, k4r, k4u;
    f(s.position, s.velocity, t, k1r, k1u);
    f(s.position + k1r * (0.5 * h), s.velocity + k1u * (0.5 * h), t + 0.5 * h, k2r, k2u);
    f(s.position + k2r * (0.5 * h), s.velocity + k2u * (0.5 * h), t + 0.5 * h, k3r, k3u);
    f(s.position + k3r * h, s.velocity + k3u * h, t + h, k4r, k4u);
    GliderState out = s;
    out.position += (k1r + 2.0 * k2r + 2.0 * k3r + k4r) * (h / 6.0);
    out.velocity += (k1u + 2.0 * k2u + 2.0 * k3u + k4u) * (h / 6.0);
    return out;
  }

  // Explicit Euler, for comparison only: biased in turns (SPEC 2).
  template <class WindAt>
  [[nodiscard]] GliderState euler_step(const GliderState& s, double t, double h,
                                       WindAt&& wind) const {
    GliderState out = s;
    out.position += s.velocity * h;
    out.velocity += acceleration(s.velocity, wind(s.position, t), s.bank) * h;
    return out;
  }

  // RK4 step that also integrates the three energy components with the same
  // stages; sample(x, u, t) -> WindSample supplies the wind and Dw/Dt.
  template <class Sampler>
  [[nodiscard]] GliderState step(const GliderState& s, double t, double h, Sampler&& sample,
                                 EnergyBudget& budget) const {
    struct D {
      Vec3 r, u;
      double drag, up, gust;
    };
    const auto f = [&](const Vec3& r, const Vec3& u, double tt) {
      const WindSample ws = sample(r, u, tt);
      const Vec3 v = u - ws.wind;
      const double speed = norm(v);
      return D{u, acceleration(u, ws.wind, s.bank), -cd_ * speed * speed * speed, ws.wind.z,
               -dot(v, ws.along)};
    };
    const D k1 = f(s.position, s.velocity, t);
    const D k2 = f(s.position + k1.r * (0.5 * h), s.velocity + k1.u * (0.5 * h), t + 0.5 * h);
    const D k3 = f(s.position + k2.r * (0.5 * h), s.velocity + k2.u * (0.5 * h), t + 0.5 * h);
    const D k4 = f(s.position + k3.r * h, s.velocity + k3.u * h, t + h);
    GliderState out = s;
    out.position += (k1.r + 2.0 * k2.r + 2.0 * k3.r + k4.r) * (h / 6.0);
    out.velocity += (k1.u + 2.0 * k2.u + 2.0 * k3.u + k4.u) * (h / 6.0);
    budget.drag += (k1.drag + 2.0 * k2.drag + 2.0 * k3.drag + k4.drag) * (h / 6.0);
    budget.updraft += (k1.up + 2.0 * k2.up + 2.0 * k3.up + k4.up) * (h / 6.0);
    budget.gust += (k1.gust + 2.0 * k2.gust + 2.0 * k3.gust + k4.gust) * (h / 6.0);
    return out;
  }

  // Sets the bank, checking the limit (a state with |bank| beyond it is invalid).
  void set_bank(GliderState& s, double bank) const {
    detail::require(std::isfinite(bank) && std::abs(bank) <= params_.bank_limit() + 1e-12,
                    "GliderState.bank", bank, "|bank| <= GliderParams.bank_limit_deg (in rad)");
    s.bank = bank;
  }

  // Rejects a non-finite state.
  static void validate(const GliderState& s) {
    detail::require(is_finite(s.position), "GliderState.position", s.position.x,
                    "finite coordinates");
    detail::require(is_finite(s.velocity), "GliderState.velocity", s.velocity.x,
                    "finite components");
    detail::require(std::isfinite(s.bank), "GliderState.bank", s.bank, "a finite angle [rad]");
  }

 private:
  GliderParams params_;
  double cl_ = 1.0, cd_ = 1.0 / 15.0;
};

}  // namespace soaring
