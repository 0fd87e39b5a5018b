#pragma once
// Integrators of the point-mass models (docs/dynamics.md#integrators): the
// one-step methods that the Flight, the planners and the models' own step()
// use, as policy types in the style of Odeint's steppers.
//
// An integrator policy I offers a stage-by-stage step for a state type S,
// `typename I::template Step<S>`, constructed from (start state, h). The
// step presents each stage's point (position, velocity, time offset from the
// start of the step), takes du/dt there (`supply`), and moves on; after the
// last stage `result()` is the state at the end (controls as at the start)
// and `integral()` the integral of an optional integrand q (e.g. the three
// energy rates) with the same stages and weights. So a caller that advances
// many states at once (Flight) evaluates the wind at all of their stage
// points in one batch between stages. With the controls held over the step
// the rates are k_r = u, k_u = acceleration(u, w(r, t), control).
//
//   | expression                 | type          | meaning                                 |
//   | -------------------------- | ------------- | --------------------------------------- |
//   | I::order                   | int constexpr | the global order of accuracy            |
//   | I::stages                  | int constexpr | stages per step (supply calls)          |
//   | I::Step<S> step(s, h)      |               | a step of length h from state s         |
//   | step.position(), velocity()| const Vec3&   | the current stage's point               |
//   | step.offset()              | double        | its time offset from the step's start   |
//   | step.supply(du[, q])       | -             | du/dt (and q) at that point; next stage |
//   | step.result()              | S             | the end state, after the last stage     |
//   | step.integral()            | Vec3          | the integral of q over the step         |
//
// Policies: Rk4 (classical fourth order, the default of every model), Heun
// (improved Euler, second order; the authors' code integrates with it) and
// Euler (explicit, first order; biased in turns, for comparison only). A
// model chooses its integrator by a member type `integrator`; without one it
// is Rk4 (integrator_t<D>). WithIntegrator<D, I> is the model D integrated
// by I, e.g. WithIntegrator<Glider, Heun>.

#include <array>
#include <concepts>
#include <cstddef>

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

// The classical fourth-order Runge-Kutta step: stages at offsets 0, h/2,
// h/2, h and
//   u += h/6 (k_u1 + 2 k_u2 + 2 k_u3 + k_u4), the same for q,
//   r += h/6 (k_r1 + 2 k_r2 + 2 k_r3 + k_r4) = u h + h^2/6 (k_u1 + k_u2 + k_u3),
// the last form because the stage velocities are u + c_i h k_u(i-1): it
// needs no sum of the stage velocities.
template <class State>
class Rk4Step {
 public:
  static constexpr int stages = 4;
  static constexpr std::array<double, 4> offsets{0.0, 0.5, 0.5, 1.0};  // of the stages, in h

  Rk4Step(const State& s, double h) noexcept
      : start_(s), h_(h), r_(s.position), u_(s.velocity) {}

  [[nodiscard]] bool done() const noexcept { return stage_ == 4; }
  [[nodiscard]] const Vec3& position() const noexcept { return r_; }
  [[nodiscard]] const Vec3& velocity() const noexcept { return u_; }
  [[nodiscard]] double offset() const noexcept {
    return offsets[static_cast<std::size_t>(stage_)] * h_;
  }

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
  void supply(const Vec3& du, const Vec3& q) noexcept {
    sum_q_ += q * (stage_ == 1 || stage_ == 2 ? 2.0 : 1.0);
    supply(du);
  }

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

// Heun's method (improved Euler, the explicit trapezoidal rule): an Euler
// predictor to the end of the step, then the mean of the two slopes,
//   k_u1 = a(u, w(r, t)),  k_u2 = a(u + h k_u1, w(r + h u, t + h)),
//   u += h/2 (k_u1 + k_u2),  r += h/2 (u + (u + h k_u1)) = u h + h^2/2 k_u1,
// q with the same weights. Second order.
template <class State>
class HeunStep {
 public:
  static constexpr int stages = 2;

  HeunStep(const State& s, double h) noexcept
      : start_(s), h_(h), r_(s.position), u_(s.velocity) {}

  [[nodiscard]] bool done() const noexcept { return stage_ == 2; }
  [[nodiscard]] const Vec3& position() const noexcept { return r_; }
  [[nodiscard]] const Vec3& velocity() const noexcept { return u_; }
  [[nodiscard]] double offset() const noexcept { return stage_ == 0 ? 0.0 : h_; }

  void supply(const Vec3& du) noexcept {
    if (stage_ == 0) {
      k1_ = du;
      r_ = start_.position + start_.velocity * h_;
      u_ = start_.velocity + du * h_;
    }
    sum_u_ += du;
    ++stage_;
  }
  void supply(const Vec3& du, const Vec3& q) noexcept {
    sum_q_ += q;
    supply(du);
  }

  [[nodiscard]] State result() const noexcept {
    State out = start_;
    out.position += start_.velocity * h_ + k1_ * (0.5 * h_ * h_);
    out.velocity += sum_u_ * (0.5 * h_);
    return out;
  }
  [[nodiscard]] Vec3 integral() const noexcept { return sum_q_ * (0.5 * h_); }

 private:
  State start_;
  double h_;
  Vec3 r_, u_;
  Vec3 k1_{}, sum_u_{}, sum_q_{};
  int stage_ = 0;
};

// Explicit Euler: one stage at the start, r += h u, u += h k_u1. First
// order; in a steady turn it overestimates the sink (18% at dt = 0.05 s,
// docs/dynamics.md#integrators). For comparison only.
template <class State>
class EulerStep {
 public:
  static constexpr int stages = 1;

  EulerStep(const State& s, double h) noexcept : start_(s), h_(h) {}

  [[nodiscard]] bool done() const noexcept { return done_; }
  [[nodiscard]] const Vec3& position() const noexcept { return start_.position; }
  [[nodiscard]] const Vec3& velocity() const noexcept { return start_.velocity; }
  [[nodiscard]] double offset() const noexcept { return 0.0; }

  void supply(const Vec3& du) noexcept {
    du_ = du;
    done_ = true;
  }
  void supply(const Vec3& du, const Vec3& q) noexcept {
    q_ = q;
    supply(du);
  }

  [[nodiscard]] State result() const noexcept {
    State out = start_;
    out.position += start_.velocity * h_;
    out.velocity += du_ * h_;
    return out;
  }
  [[nodiscard]] Vec3 integral() const noexcept { return q_ * h_; }

 private:
  State start_;
  double h_;
  Vec3 du_{}, q_{};
  bool done_ = false;
};

struct Rk4 {
  static constexpr int order = 4;
  static constexpr int stages = 4;
  template <class State>
  using Step = Rk4Step<State>;
};
struct Heun {
  static constexpr int order = 2;
  static constexpr int stages = 2;
  template <class State>
  using Step = HeunStep<State>;
};
struct Euler {
  static constexpr int order = 1;
  static constexpr int stages = 1;
  template <class State>
  using Step = EulerStep<State>;
};

// An integrator policy for point-mass states S (the table above).
template <class I, class S = PointMassProbe>
concept Integrator =
    requires { requires I::order >= 1 && I::stages >= 1; } &&
    std::constructible_from<typename I::template Step<S>, const S&, double> &&
    requires(typename I::template Step<S> step, const typename I::template Step<S> cstep,
             const Vec3& du) {
      { cstep.position() } -> std::convertible_to<const Vec3&>;
      { cstep.velocity() } -> std::convertible_to<const Vec3&>;
      { cstep.offset() } -> std::convertible_to<double>;
      step.supply(du);
      step.supply(du, du);
      { cstep.result() } -> std::same_as<S>;
      { cstep.integral() } -> std::same_as<Vec3>;
    };

namespace detail {
template <class D>
struct integrator_of {
  using type = Rk4;
};
template <class D>
  requires requires { typename D::integrator; }
struct integrator_of<D> {
  using type = typename D::integrator;
};
}  // namespace detail

// The integrator of model D: D::integrator if it declares one, else Rk4.
template <class D>
using integrator_t = typename detail::integrator_of<D>::type;

// The model D integrated by I (every other member is D's).
template <Dynamics D, Integrator I>
struct WithIntegrator : D {
  using integrator = I;
  using D::D;
  WithIntegrator() = default;
  explicit WithIntegrator(const D& d) : D(d) {}
};

// One step of length h from time t with the integrator I; wind(x, t) ->
// Vec3 is the wind at each stage (a field's current value, a predictor's
// mean, a held value).
template <Integrator I, Dynamics D, class WindAt>
[[nodiscard]] typename D::State integrate_step_with(const D& d, const typename D::State& s,
                                                    double t, double h, WindAt&& wind) {
  const typename D::Control c = d.control(s);
  typename I::template Step<typename D::State> step(s, h);
  for (int i = 0; i < I::stages; ++i)
    step.supply(d.acceleration(step.velocity(), wind(step.position(), t + step.offset()), c));
  return step.result();
}

// The same, also integrating the three energy components with the stages;
// sample(x, u, t) -> WindSample supplies the wind and Dw/Dt.
template <Integrator I, Dynamics D, class Sampler>
[[nodiscard]] typename D::State integrate_step_with(const D& d, const typename D::State& s,
                                                    double t, double h, Sampler&& sample,
                                                    EnergyBudget& budget) {
  const typename D::Control c = d.control(s);
  typename I::template Step<typename D::State> step(s, h);
  for (int i = 0; i < I::stages; ++i) {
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

// One step with the model's own integrator (integrator_t<D>).
template <Dynamics D, class... Args>
[[nodiscard]] typename D::State integrate_step(const D& d, const typename D::State& s, double t,
                                               double h, Args&&... args) {
  return integrate_step_with<integrator_t<D>>(d, s, t, h, static_cast<Args&&>(args)...);
}

// One classical RK4 step, whatever the model's integrator.
template <Dynamics D, class... Args>
[[nodiscard]] typename D::State rk4_step(const D& d, const typename D::State& s, double t,
                                         double h, Args&&... args) {
  return integrate_step_with<Rk4>(d, s, t, h, static_cast<Args&&>(args)...);
}

}  // namespace soaring
