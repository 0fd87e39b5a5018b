#pragma once
// The Dynamics concept (docs/concepts.md#dynamics-soaringdynamicsconceptshpp):
// a point-mass aircraft model that Flight, the planners and the pilots
// integrate and steer.
//
// A model's State carries the ground kinematics as public Vec3 members
// `position` r and `velocity` u (non-dimensional, l_c and v_c) and whatever
// discrete controls it has (bank, lift coefficient, ...). The controls are
// piecewise constant: a move changes them instantaneously at a decision and
// they are held until the next one. Between decisions the state obeys
//     dr/dt = u,    du/dt = acceleration(u, w, control(s)),
// with w the wind at r; control(s) is the model's precomputed form of the
// held controls (e.g. cos and sin of the bank), so an integrator evaluates
// it once per step. Every model is integrated by the one RK4 of
// dynamics/rk4.hpp.
//
// Required expressions, for `const D d`, `const D::State s`, `D::State m`,
// `Vec3 u, w, x`, `D::Control c`, `int move`, `double heading, r01`:
//
//   | expression                      | type           | meaning                                          |
//   | ------------------------------- | -------------- | ------------------------------------------------ |
//   | typename D::State               |                | copyable, with Vec3 members position, velocity   |
//   | typename D::Control             |                | the held controls in the form the rates use      |
//   | d.control(s)                    | D::Control     | the controls held by s                           |
//   | d.acceleration(u, w, c)         | Vec3           | du/dt at ground velocity u in wind w             |
//   | d.drag_power(u, w, c)           | double         | the drag part of d eps/dt (<= 0), for budgets    |
//   | d.energy(s, w)                  | double         | eps = V^2 / 2 + z in wind w (point_mass_energy)  |
//   | d.moves(s)                      | Moves          | the moves allowed from s (planners branch on)    |
//   | d.all_moves()                   | Moves          | every move ignoring the limits (random pilots)   |
//   | d.hold(s, move)                 | int            | the move with each control that would leave its  |
//   |                                 |                | range held instead (the random walk's rule)      |
//   | d.allowed(s, move)              | bool           | whether move is one of d.moves(s)                |
//   | d.apply(m, move)                | -              | changes m's controls by an allowed move          |
//   | d.validate(s)                   | -              | throws soaring::invalid_argument for a bad state |
//   | d.start(x, heading, kind, r01)  | D::State       | an initial state at x (InitialCondition kind;    |
//   |                                 |                | r01 in [0, 1) draws its random control)          |
//   | d.control_index(s)              | int            | the held controls as an index in                 |
//   |                                 |                | [0, d.control_count()) (tables, tree reuse)      |
//   | d.bank(s), d.lift_coefficient(s)| double         | for records (rad; c_L)                           |
//   | d.decision_interval(), d.dt()   | double         | seconds between decisions, integration step (SI) |
//   | d.scales()                      | const Scales&  | the units of the non-dimensional state           |
//
// Moves are small integers; 0 always means "hold everything". A model with
// one control uses -1, 0, +1 (one step of it); Sailplane codes a bank move b
// and a lift move l as b + 3 l. const members must be safe to call from many
// threads at once and must not allocate.
//
// Models: Glider (dynamics/glider.hpp), Sailplane (dynamics/sailplane.hpp).

#include <array>
#include <concepts>
#include <cstddef>
#include <span>

#include "soaring/core/scales.hpp"
#include "soaring/core/vec.hpp"

namespace soaring {

// Initial states of a flight (docs/flight.md#initial-states-initial_state).
// paper: bank 0, horizontal ground velocity at the model's cruise speed with
// the given heading. reference (the authors' code): the steady straight
// glide in still air, the bank drawn uniformly over its levels.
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

template <class D>
concept Dynamics =
    PointMassState<typename D::State> && std::copyable<typename D::Control> &&
    requires(const D d, const typename D::State s, typename D::State m, const Vec3& u,
             const Vec3& w, const typename D::Control c, int move, double heading, double r01,
             InitialCondition kind) {
      { d.control(s) } -> std::same_as<typename D::Control>;
      { d.acceleration(u, w, c) } -> std::same_as<Vec3>;
      { d.drag_power(u, w, c) } -> std::convertible_to<double>;
      { d.energy(s, w) } -> std::convertible_to<double>;
      { d.moves(s) } -> std::same_as<Moves>;
      { d.all_moves() } -> std::same_as<Moves>;
      { d.hold(s, move) } -> std::convertible_to<int>;
      { d.allowed(s, move) } -> std::convertible_to<bool>;
      d.apply(m, move);
      d.validate(s);
      { d.start(u, heading, kind, r01) } -> std::same_as<typename D::State>;
      { d.control_index(s) } -> std::convertible_to<int>;
      { d.control_count() } -> std::convertible_to<int>;
      { d.bank(s) } -> std::convertible_to<double>;
      { d.lift_coefficient(s) } -> std::convertible_to<double>;
      { d.decision_interval() } -> std::convertible_to<double>;
      { d.dt() } -> std::convertible_to<double>;
      { d.scales() } -> std::convertible_to<const Scales&>;
    };

}  // namespace soaring
