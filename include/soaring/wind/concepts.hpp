#pragma once
// The WindField concept (docs/concepts.md): anything a glider can fly in, and
// WindFieldWithJets: a field that also gives its spatial Jacobian.

#include <concepts>
#include <cstddef>
#include <span>

#include "soaring/core/vec.hpp"

namespace soaring {

// Required expressions (non-dimensional units throughout):
//   cf.velocity(x)          -> Vec3   wind at point x at the current time
//   cf.velocities(xs, out)            batch evaluation, out.size() == xs.size()
//   f.advance(dt)                     move the field forward by dt > 0
//   cf.time()               -> double current time
template <class F>
concept WindField = requires(F f, const F cf, const Vec3& x, std::span<const Vec3> xs,
                             std::span<Vec3> out, double dt) {
  { cf.velocity(x) } -> std::same_as<Vec3>;
  cf.velocities(xs, out);
  f.advance(dt);
  { cf.time() } -> std::convertible_to<double>;
};

// The wind at a point and its spatial Jacobian: dx = d w / d x (all three
// components of w), dy = d w / d y, dz = d w / d z. along(u) is the advective
// part (u . grad) w of the derivative along a path, Dw/Dt = dw/dt + (u . grad) w.
struct WindJet {
  Vec3 wind;
  Vec3 dx, dy, dz;

  [[nodiscard]] constexpr Vec3 along(const Vec3& u) const noexcept {
    return dx * u.x + dy * u.y + dz * u.z;
  }
  friend constexpr bool operator==(const WindJet&, const WindJet&) = default;
};

// Required expressions, in addition to WindField's (non-dimensional units):
//   cf.jet(x)               -> WindJet  wind and Jacobian at x; jet(x).wind
//                                       equals velocity(x)
//   cf.jets(xs, jout)                   batch, jout.size() == xs.size()
template <class F>
concept WindFieldWithJets =
    WindField<F> && requires(const F cf, const Vec3& x, std::span<const Vec3> xs,
                             std::span<WindJet> jout) {
      { cf.jet(x) } -> std::same_as<WindJet>;
      cf.jets(xs, jout);
    };

// A uniform, steady wind: the simplest WindField, for tests and examples.
class UniformWind {
 public:
  constexpr UniformWind() = default;
  constexpr explicit UniformWind(const Vec3& w) : w_(w) {}
  [[nodiscard]] constexpr Vec3 velocity(const Vec3& /*x*/) const noexcept { return w_; }
  void velocities(std::span<const Vec3> xs, std::span<Vec3> out) const noexcept {
    for (std::size_t i = 0; i < xs.size() && i < out.size(); ++i) out[i] = w_;
  }
  // Zero gradient everywhere.
  [[nodiscard]] constexpr WindJet jet(const Vec3& /*x*/) const noexcept {
    return WindJet{w_, {}, {}, {}};
  }
  void jets(std::span<const Vec3> xs, std::span<WindJet> out) const noexcept {
    for (std::size_t i = 0; i < xs.size() && i < out.size(); ++i) out[i] = jet(xs[i]);
  }
  constexpr void advance(double dt) noexcept { t_ += dt; }
  [[nodiscard]] constexpr double time() const noexcept { return t_; }

 private:
  Vec3 w_{};
  double t_ = 0.0;
};

static_assert(WindFieldWithJets<UniformWind>, "UniformWind must model WindFieldWithJets");

}  // namespace soaring
