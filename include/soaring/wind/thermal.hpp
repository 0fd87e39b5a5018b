#pragma once
// A steady Gaussian thermal: an analytic WindField for tests and examples.
//
//   w = (0, 0, W exp(-rho^2 / R^2)),  rho the horizontal distance to the axis
// through (x_0, y_0), W the core updraft, R the e-folding radius. Not
// periodic, not solenoidal: a test bed for the planner (a full-information
// glider should find it, circle and climb), not a model of the atmosphere.

#include <cmath>
#include <cstddef>
#include <span>

#include "soaring/core/errors.hpp"
#include "soaring/core/scales.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/wind/concepts.hpp"

namespace soaring {

struct ThermalParams {
  double x = 0.0, y = 0.0;  // axis position, m
  double strength = 3.0;    // core updraft W, m/s (may be negative: a downdraft)
  double radius = 40.0;     // e-folding radius R, m
  Scales scales = Scales::paper();

  void validate() const {
    detail::require_finite(x, "ThermalParams.x");
    detail::require_finite(y, "ThermalParams.y");
    detail::require_finite(strength, "ThermalParams.strength");
    detail::require_positive(radius, "ThermalParams.radius");
    scales.validate();
  }
};

class Thermal {
 public:
  explicit Thermal(const ThermalParams& p = {}) : params_((p.validate(), p)) {
    x0_ = p.scales.length_to_nd(p.x);
    y0_ = p.scales.length_to_nd(p.y);
    w_ = p.scales.velocity_to_nd(p.strength);
    const double r = p.scales.length_to_nd(p.radius);
    inv_r2_ = 1.0 / (r * r);
  }

  [[nodiscard]] Vec3 velocity(const Vec3& x) const noexcept { return {0.0, 0.0, updraft(x)}; }
  void velocities(std::span<const Vec3> xs, std::span<Vec3> out) const {
    if (out.size() != xs.size())
      detail::throw_invalid("Thermal::velocities out.size()", out.size(),
                            "equal to points.size() = " + detail::to_text(xs.size()));
    for (std::size_t i = 0; i < xs.size(); ++i) out[i] = velocity(xs[i]);
  }
  [[nodiscard]] WindJet jet(const Vec3& x) const noexcept {
    const double wz = updraft(x);
    const double g = -2.0 * inv_r2_ * wz;
    return WindJet{{0.0, 0.0, wz}, {0.0, 0.0, g * (x.x - x0_)}, {0.0, 0.0, g * (x.y - y0_)}, {}};
  }
  void jets(std::span<const Vec3> xs, std::span<WindJet> out) const {
    if (out.size() != xs.size())
      detail::throw_invalid("Thermal::jets out.size()", out.size(),
                            "equal to points.size() = " + detail::to_text(xs.size()));
    for (std::size_t i = 0; i < xs.size(); ++i) out[i] = jet(xs[i]);
  }
  void advance(double dt) {
    detail::require_positive(dt, "Thermal::advance dt");
    t_ += dt;
  }
  [[nodiscard]] double time() const noexcept { return t_; }
  [[nodiscard]] const ThermalParams& params() const noexcept { return params_; }

 private:
  [[nodiscard]] double updraft(const Vec3& x) const noexcept {
    const double dx = x.x - x0_, dy = x.y - y0_;
    return w_ * std::exp(-(dx * dx + dy * dy) * inv_r2_);
  }

  ThermalParams params_;
  double x0_ = 0.0, y0_ = 0.0, w_ = 0.0, inv_r2_ = 1.0, t_ = 0.0;
};

}  // namespace soaring
