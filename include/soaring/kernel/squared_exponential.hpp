#pragma once
// A squared-exponential (Gaussian) kernel for tests and examples: smooth,
// separable and cheap, with known closed-form values.
//
//   K(r, t) = exp(-r^2 / (2 l^2) - t^2 / (2 T^2)),   covariance = variance() K.
//
// Non-dimensional like every Kernel (l in l_c, T in t_c, sigma2 in v_c^2).
// An aggregate: SquaredExponentialKernel{length, time, sigma2}; time may be
// infinite (a frozen field).

#include <cmath>
#include <limits>

#include "soaring/core/errors.hpp"

namespace soaring {

struct SquaredExponentialKernel {
  double length = 1.0;  // l > 0
  double time = 1.0;    // T > 0, or infinity
  double sigma2 = 1.0;  // variance >= 0

  [[nodiscard]] double operator()(double r, double t) const noexcept {
    const double x = r / length;
    const double y = std::isinf(time) ? 0.0 : t / time;
    return std::exp(-0.5 * (x * x + y * y));
  }
  [[nodiscard]] double variance() const noexcept { return sigma2; }

  void validate() const {
    detail::require_positive(length, "SquaredExponentialKernel.length");
    detail::require(!std::isnan(time) && time > 0.0, "SquaredExponentialKernel.time", time,
                    "a number > 0, or infinity");
    detail::require(std::isfinite(sigma2) && sigma2 >= 0.0, "SquaredExponentialKernel.sigma2",
                    sigma2, "a finite number >= 0");
  }
};

}  // namespace soaring
