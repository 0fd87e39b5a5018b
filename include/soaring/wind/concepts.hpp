#pragma once
// The WindField concept (docs/concepts.md): anything a glider can fly in.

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

// A uniform, steady wind: the simplest WindField, for tests and examples.
class UniformWind {
 public:
  constexpr UniformWind() = default;
  constexpr explicit UniformWind(const Vec3& w) : w_(w) {}
  [[nodiscard]] constexpr Vec3 velocity(const Vec3& /*x*/) const noexcept { return w_; }
  void velocities(std::span<const Vec3> xs, std::span<Vec3> out) const noexcept {
    for (std::size_t i = 0; i < xs.size() && i < out.size(); ++i) out[i] = w_;
  }
  constexpr void advance(double dt) noexcept { t_ += dt; }
  [[nodiscard]] constexpr double time() const noexcept { return t_; }

 private:
  Vec3 w_{};
  double t_ = 0.0;
};

}  // namespace soaring
