#pragma once
// The classical fourth-order Runge-Kutta step of every point-mass model
// (docs/dynamics.md#integration): the dynamics' own steps, the Flight and
// the planners all integrate through Rk4Step, so there is one RK4.
//
// Rk4Step runs one step stage by stage: it presents the stage's point
// (position, velocity, time offset), takes du/dt there, and moves on. A
// caller that advances many states at once (Flight) evaluates the wind at
// all of their stage points in one batch between the stages; rk4_step()
// drives a single state with a wind function. An optional integrand q
// (e.g. the three energy rates) is integrated with the same stages and
// weights.
//
// With the controls held over the step, the rates are
//   k_r = u,  k_u = acceleration(u, w(r, t), control),
// stages at offsets 0, h/2, h/2, h, and
//   u += h/6 (k_u1 + 2 k_u2 + 2 k_u3 + k_u4), the same for q,
//   r += h/6 (k_r1 + 2 k_r2 + 2 k_r3 + k_r4) = u h + h^2/6 (k_u1 + k_u2 + k_u3),
// the last form because the stage velocities are u + c_i h k_u(i-1): it
// needs no sum of the stage velocities.

#include <array>

#include "soaring/core/vec.hpp"
#include "soaring/dynamics/concepts.hpp"

namespace soaring {

// The wind and its derivative along the path at one point, for energy
// accounting: `along` = dw/dt + (u . grad) w.
struct WindSample {
  Vec3 wind;
  Vec3 along;
};

// Integrated energy components (non-dimensional energy per unit mass, v_c^2).
struct EnergyBudget {
  double drag = 0.0;     // integral of the drag power (-c_D V^3 for Glider)
  double updraft = 0.0;  // integral of w_z
  double gust = 0.0;     // integral of -v . Dw/Dt
  [[nodiscard]] double total() const noexcept { return drag + updraft + gust; }
};

// The three terms of d eps/dt = drag + w_z - v . Dw/Dt at ground velocity u
// (as a Vec3: drag, updraft, gust); `along` = Dw/Dt.
template <Dynamics D>
[[nodiscard]] Vec3 energy_rates(const D& d, const Vec3& u, const Vec3& w, const Vec3& along,
                                const typename D::Control& c) noexcept {
  return {d.drag_power(u, w, c), w.z, -dot(u - w, along)};
}

template <class State>
class Rk4Step {
 public:
  static constexpr std::array<double, 4> offsets{0.0, 0.5, 0.5, 1.0};  // of the stages, in h

  Rk4Step(const State& s, double h) noexcept
      : start_(s), h_(h), r_(s.position), u_(s.velocity) {}

  [[nodiscard]] bool done() const noexcept { return stage_ == 4; }
  // The current stage's point and its time offset from the start of the step.
  [[nodiscard]] const Vec3& position() const noexcept { return r_; }
  [[nodiscard]] const Vec3& velocity() const noexcept { return u_; }
  [[nodiscard]] double offset() const noexcept {
    return offsets[static_cast<std::size_t>(stage_)] * h_;
  }

  // du/dt at the current stage point; moves on.
  void supply(const Vec3& du) noexcept {
    const double w = stage_ == 1 || stage_ == 2 ? 2.0 : 1.0;
    if (stage_ < 3) sum_a_ += du;
    sum_u_ += du * w;
    ++stage_;
    if (stage_ < 4) {
      const double f = offsets[static_cast<std::size_t>(stage_)] * h_;
      r_ = start_.position + u_ * f;
      u_ = start_.velocity + du * f;
    }
  }
  // The same with an integrand q at the stage point (integral()).
  void supply(const Vec3& du, const Vec3& q) noexcept {
    sum_q_ += q * (stage_ == 1 || stage_ == 2 ? 2.0 : 1.0);
    supply(du);
  }

  // After the fourth stage: the state at the end of the step (controls as
  // at the start) and the integral of q over the step.
  [[nodiscard]] State result() const noexcept {
    State out = start_;
    out.position += start_.velocity * h_ + sum_a_ * (h_ * h_ / 6.0);
    out.velocity += sum_u_ * (h_ / 6.0);
    return out;
  }
  [[nodiscard]] Vec3 integral() const noexcept { return sum_q_ * (h_ / 6.0); }

 private:
  State start_;
  double h_;
  Vec3 r_, u_;
  Vec3 sum_a_{}, sum_u_{}, sum_q_{};  // k_u1 + k_u2 + k_u3; weighted sums of k_u, q
  int stage_ = 0;
};

// One RK4 step of length h from time t; wind(x, t) -> Vec3 is the wind at
// each stage (a field's current value, a predictor's mean, a held value).
template <Dynamics D, class WindAt>
[[nodiscard]] typename D::State rk4_step(const D& d, const typename D::State& s, double t,
                                         double h, WindAt&& wind) {
  const typename D::Control c = d.control(s);
  Rk4Step<typename D::State> step(s, h);
  for (int i = 0; i < 4; ++i)
    step.supply(d.acceleration(step.velocity(), wind(step.position(), t + step.offset()), c));
  return step.result();
}

// The same, also integrating the three energy components with the stages;
// sample(x, u, t) -> WindSample supplies the wind and Dw/Dt.
template <Dynamics D, class Sampler>
[[nodiscard]] typename D::State rk4_step(const D& d, const typename D::State& s, double t,
                                         double h, Sampler&& sample, EnergyBudget& budget) {
  const typename D::Control c = d.control(s);
  Rk4Step<typename D::State> step(s, h);
  for (int i = 0; i < 4; ++i) {
    const Vec3& u = step.velocity();
    const WindSample ws = sample(step.position(), u, t + step.offset());
    step.supply(d.acceleration(u, ws.wind, c), energy_rates(d, u, ws.wind, ws.along, c));
  }
  const Vec3 e = step.integral();
  budget.drag += e.x;
  budget.updraft += e.y;
  budget.gust += e.z;
  return step.result();
}

}  // namespace soaring
