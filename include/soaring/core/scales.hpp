#pragma once
// Units (docs/model.md#units-and-scales).
//
// The core works non-dimensionally with a velocity scale v_c, a time scale t_c
// and a length scale l_c = v_c t_c; gravity is g = v_c / t_c, so that the
// non-dimensional gravitational acceleration is exactly 1. Every input or
// output a person reads (parameter structs, CSV files, printed results) is in
// SI units; `Scales` converts between the two.
//
// Presets:
//   Scales::paper()      v_c = 10 m/s, t_c = 1 s,      l_c = 10 m     (g = 10 m/s^2)
//   Scales::standard()   g = 9.81 m/s^2, v_c = 10 m/s: t_c = 1.019 s,  l_c = 10.19 m
//   Scales::reference()  l_c = 10 m, g = 9.80665 m/s^2: v_c = sqrt(g l_c), t_c = sqrt(l_c / g)

#include <cmath>

#include "soaring/core/errors.hpp"
#include "soaring/core/vec.hpp"

namespace soaring {

struct Scales {
  double velocity = 10.0;  // v_c [m/s]
  double time = 1.0;       // t_c [s]

  [[nodiscard]] constexpr double length() const noexcept { return velocity * time; }  // l_c [m]
  [[nodiscard]] constexpr double gravity() const noexcept { return velocity / time; }  // g [m/s^2]

  static constexpr Scales paper() noexcept { return {10.0, 1.0}; }
  // Gravity g with velocity scale v_c: t_c = v_c / g, l_c = v_c^2 / g.
  static Scales from_gravity(double g, double v_c = 10.0) {
    detail::require_positive(g, "Scales.gravity");
    detail::require_positive(v_c, "Scales.velocity");
    return {v_c, v_c / g};
  }
  // Length scale l_c and gravity g: v_c = sqrt(g l_c), t_c = sqrt(l_c / g).
  static Scales from_length_and_gravity(double l_c, double g) {
    detail::require_positive(l_c, "Scales.length");
    detail::require_positive(g, "Scales.gravity");
    return {std::sqrt(g * l_c), std::sqrt(l_c / g)};
  }
  static Scales standard() { return from_gravity(9.81); }
  static Scales reference() { return from_length_and_gravity(10.0, 9.80665); }

  void validate() const {
    detail::require_positive(velocity, "Scales.velocity");
    detail::require_positive(time, "Scales.time");
  }

  // SI -> non-dimensional
  [[nodiscard]] constexpr double length_to_nd(double metres) const noexcept {
    return metres / length();
  }
  [[nodiscard]] constexpr double time_to_nd(double seconds) const noexcept {
    return seconds / time;
  }
  [[nodiscard]] constexpr double velocity_to_nd(double mps) const noexcept {
    return mps / velocity;
  }
  [[nodiscard]] constexpr Vec3 length_to_nd(const Vec3& metres) const noexcept {
    return metres / length();
  }
  [[nodiscard]] constexpr Vec3 velocity_to_nd(const Vec3& mps) const noexcept {
    return mps / velocity;
  }
  // non-dimensional -> SI
  [[nodiscard]] constexpr double length_to_si(double nd) const noexcept { return nd * length(); }
  [[nodiscard]] constexpr double time_to_si(double nd) const noexcept { return nd * time; }
  [[nodiscard]] constexpr double velocity_to_si(double nd) const noexcept {
    return nd * velocity;
  }
  [[nodiscard]] constexpr Vec3 length_to_si(const Vec3& nd) const noexcept {
    return nd * length();
  }
  [[nodiscard]] constexpr Vec3 velocity_to_si(const Vec3& nd) const noexcept {
    return nd * velocity;
  }
  // Wavenumbers [rad/m] <-> [rad/l_c]
  [[nodiscard]] constexpr double wavenumber_to_si(double nd) const noexcept {
    return nd / length();
  }
};

}  // namespace soaring
