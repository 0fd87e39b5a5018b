#pragma once
// The Dynamics concepts (docs/concepts.md#dynamics-soaringdynamicsconceptshpp):
// a point-mass aircraft model that Flight, the planners and the pilots
// integrate and steer, composed of two small concepts and a few
// customisation points.
//
// A model's State carries the ground kinematics as public Vec3 members
// `position` r and `velocity` u (non-dimensional, l_c and v_c) and whatever
// discrete controls it has (bank, lift coefficient, ...). The controls are
// piecewise constant: a move changes them instantaneously at a decision and
// they are held until the next one. Between decisions the state obeys
//     dr/dt = u,    du/dt = acceleration(u, w, control(s)),
// with w the wind at r; control(s) is the model's precomputed form of the
// held controls (e.g. cos and sin of the bank), so an integrator evaluates
// it once per step. The integrator is a policy of the model
// (dynamics/integrators.hpp: Rk4 unless the model names another).
//
// PhysicsCore<D>, for `const D d`, `const D::State s`, `Vec3 u, w`,
// `D::Control c`:
//
//   | expression                | type          | meaning                                         |
//   | ------------------------- | ------------- | ----------------------------------------------- |
//   | typename D::State         |               | copyable, with Vec3 members position, velocity  |
//   | typename D::Control       |               | the held controls in the form the rates use     |
//   | d.control(s)              | D::Control    | the controls held by s                          |
//   | d.acceleration(u, w, c)   | Vec3          | du/dt at ground velocity u in wind w            |
//   | d.drag_power(u, w, c)     | double        | the drag part of d eps/dt (<= 0), for budgets   |
//   | d.energy(s, w)            | double        | eps = V^2 / 2 + z in wind w (point_mass_energy) |
//   | d.decision_interval()     | double        | seconds between decisions (SI)                  |
//   | d.dt()                    | double        | the integration step, s; divides the interval   |
//   | d.scales()                | const Scales& | the units of the non-dimensional state          |
//
// ControlSpace<D>, for `D::State m` and `int move`:
//
//   | expression                | type          | meaning                                         |
//   | ------------------------- | ------------- | ----------------------------------------------- |
//   | d.moves(s)                | Moves         | the moves allowed from s (planners branch on)   |
//   | d.all_moves()             | Moves         | every move ignoring the limits (random pilots)  |
//   | d.apply(m, move)          | -             | changes m's controls by an allowed move         |
//   | d.control_index(s)        | int           | the held controls as an index in                |
//   |                           |               | [0, d.control_count()) (tables, tree reuse)     |
//   | d.control_count()         | int           |                                                 |
//
// Dynamics<D> = PhysicsCore<D> && ControlSpace<D>. Moves are small
// integers; 0 always means "hold everything". A model with one control uses
// -1, 0, +1 (one step of it); Sailplane codes a bank move b and a lift move
// l as b + 3 l. const members must be safe to call from many threads at once
// and must not allocate.
//
// Customisation points: free functions that call the model's member of the
// same name if it has one, else a default.
//
//   | call                               | member used if present  | default                         |
//   | ---------------------------------- | ----------------------- | ------------------------------- |
//   | is_allowed(d, s, move)             | d.allowed(s, move)      | d.moves(s) contains move        |
//   | held_move(d, s, move)              | d.hold(s, move)         | move if allowed, else 0         |
//   | validate_state(d, s)               | d.validate(s)           | finite position and velocity    |
//   | start_state(d, x, heading, k, r01) | d.start(x, heading,     | at x, horizontal ground velocity|
//   |                                    |   k, r01)               | 1 (v_c) along heading, controls |
//   |                                    |                         | as State{} holds them           |
//   | record_bank(d, s)                  | d.bank(s)               | s.bank if State has it, else 0  |
//   | record_lift_coefficient(d, s)      | d.lift_coefficient(s)   | s.lift_coefficient, else NaN    |
//
// (held_move is the random walk's rule: each control whose move would leave
// its range is held; start_state's InitialCondition k and r01 in [0, 1) let
// a model draw a random control.)
//
// Models: Glider (dynamics/glider.hpp), Sailplane (dynamics/sailplane.hpp).

#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <limits>
#include <span>

#include "soaring/core/errors.hpp"
#include "soaring/core/scales.hpp"
#include "soaring/core/vec.hpp"

namespace soaring {

// Initial states of a flight (docs/flight.md#initial-states-initial_state). paper: bank 0,
// horizontal ground velocity at the model's cruise speed with the given
// heading. reference (the authors' code): the steady straight glide in still
// air, the bank drawn uniformly over its levels.
enum class InitialCondition { paper, reference };

// A set of at most max_moves move codes.
struct Moves {
  static constexpr int max_moves = 9;
  std::array<int, max_moves> move{};
  int count = 0;

  constexpr void add(int m) noexcept { move[static_cast<std::size_t>(count++)] = m; }
  [[nodiscard]] constexpr bool contains(int m) const noexcept {
    for (int i = 0; i < count; ++i)
      if (move[static_cast<std::size_t>(i)] == m) return true;
    return false;
  }
  [[nodiscard]] std::span<const int> view() const noexcept {
    return {move.data(), static_cast<std::size_t>(count)};
  }
};

// The specific mechanical energy eps = V^2 / 2 + z (non-dimensional, v_c^2)
// of a point mass at height z with ground velocity u in wind w, V = |u - w|.
[[nodiscard]] constexpr double point_mass_energy(const Vec3& position, const Vec3& velocity,
                                                 const Vec3& wind) noexcept {
  return 0.5 * norm_squared(velocity - wind) + position.z;
}

template <class S>
concept PointMassState = std::copyable<S> && requires(S s) {
  { s.position } -> std::convertible_to<Vec3>;
  { s.velocity } -> std::convertible_to<Vec3>;
  requires std::same_as<decltype(S::position), Vec3>;
  requires std::same_as<decltype(S::velocity), Vec3>;
};

// A stand-in point-mass state, for concepts that take a state type.
struct PointMassProbe {
  Vec3 position;
  Vec3 velocity;
};

template <class D>
concept PhysicsCore =
    PointMassState<typename D::State> && std::copyable<typename D::Control> &&
    requires(const D d, const typename D::State s, const Vec3& u, const Vec3& w,
             const typename D::Control c) {
      { d.control(s) } -> std::same_as<typename D::Control>;
      { d.acceleration(u, w, c) } -> std::same_as<Vec3>;
      { d.drag_power(u, w, c) } -> std::convertible_to<double>;
      { d.energy(s, w) } -> std::convertible_to<double>;
      { d.decision_interval() } -> std::convertible_to<double>;
      { d.dt() } -> std::convertible_to<double>;
      { d.scales() } -> std::convertible_to<const Scales&>;
    };

template <class D>
concept ControlSpace = requires(const D d, const typename D::State s, typename D::State m,
                                int move) {
  { d.moves(s) } -> std::same_as<Moves>;
  { d.all_moves() } -> std::same_as<Moves>;
  d.apply(m, move);
  { d.control_index(s) } -> std::convertible_to<int>;
  { d.control_count() } -> std::convertible_to<int>;
};

template <class D>
concept Dynamics = PhysicsCore<D> && ControlSpace<D>;

// ---- customisation points (the table above) ----

template <Dynamics D>
[[nodiscard]] bool is_allowed(const D& d, const typename D::State& s, int move) noexcept {
  if constexpr (requires { { d.allowed(s, move) } -> std::convertible_to<bool>; })
    return d.allowed(s, move);
  else
    return d.moves(s).contains(move);
}

template <Dynamics D>
[[nodiscard]] int held_move(const D& d, const typename D::State& s, int move) noexcept {
  if constexpr (requires { { d.hold(s, move) } -> std::convertible_to<int>; })
    return d.hold(s, move);
  else
    return is_allowed(d, s, move) ? move : 0;
}

template <Dynamics D>
void validate_state(const D& d, const typename D::State& s) {
  if constexpr (requires { d.validate(s); }) {
    d.validate(s);
  } else {
    detail::require(is_finite(s.position), "State.position", s.position.x, "finite coordinates");
    detail::require(is_finite(s.velocity), "State.velocity", s.velocity.x, "finite components");
  }
}

template <Dynamics D>
[[nodiscard]] typename D::State start_state(const D& d, const Vec3& x, double heading,
                                            InitialCondition kind, double r01) {
  if constexpr (requires {
                  { d.start(x, heading, kind, r01) } -> std::same_as<typename D::State>;
                }) {
    return d.start(x, heading, kind, r01);
  } else {
    typename D::State s{};
    s.position = x;
    s.velocity = Vec3{std::cos(heading), std::sin(heading), 0.0};
    return s;
  }
}

template <Dynamics D>
[[nodiscard]] double record_bank(const D& d, const typename D::State& s) noexcept {
  if constexpr (requires { { d.bank(s) } -> std::convertible_to<double>; })
    return d.bank(s);
  else if constexpr (requires { { s.bank } -> std::convertible_to<double>; })
    return s.bank;
  else
    return 0.0;
}

template <Dynamics D>
[[nodiscard]] double record_lift_coefficient(const D& d, const typename D::State& s) noexcept {
  if constexpr (requires { { d.lift_coefficient(s) } -> std::convertible_to<double>; })
    return d.lift_coefficient(s);
  else if constexpr (requires { { s.lift_coefficient } -> std::convertible_to<double>; })
    return s.lift_coefficient;
  else
    return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace soaring
