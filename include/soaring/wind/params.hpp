#pragma once
// Parameters of the kinematic turbulence model (docs/wind.md), in SI units.

#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

#include "soaring/core/errors.hpp"
#include "soaring/core/scales.hpp"

namespace soaring {

// How FourierWind::advance(dt) moves each real and imaginary part x of a mode
// with time scale tau and stationary variance v (docs/wind.md#field-updates).
enum class FieldUpdate {
  // x <- x e^(-dt/tau) + sqrt(v (1 - e^(-2 dt/tau))) xi: the exact
  // Ornstein-Uhlenbeck transition, stationary for any dt (the default).
  exact,
  // x <- x (1 - dt/tau) + sqrt(2 v dt/tau) xi, with the same xi: the
  // Euler-Maruyama step of the reference code. Its stationary variance is
  // v / (1 - dt / (2 tau)); advance() refuses dt >= the shortest tau_n.
  euler_maruyama,
};

struct WindParams {
  // Fourier modes per axis: the lattice holds wavevectors n in [-N/2+1, N/2-1]^3
  // (the Nyquist planes |n_i| = N/2 are dropped, docs/wind.md). Even, 4 <= N <= 512.
  int n = 64;
  // Edge of the periodic box B [m].
  double box_size = 500.0;
  // Per-component RMS wind sigma [m/s]: each component's expected variance is
  // exactly sigma^2. The reference code's value is the default; the published
  // text's 0.5 m/s is `sigma = 0.5`.
  double sigma = 1.0;
  // Correlation time tau_c [s] of modes at |k| = 1/l_c; mode n decorrelates on
  // tau(k) = tau_c (l_c k)^(-2/3). `frozen` (infinity) gives a frozen field.
  double tau_c = 32.0;
  // Seed of the field's random streams (initial draw and OU noise).
  std::uint64_t seed = 0;
  // Unit system used to non-dimensionalise (docs/model.md#units-and-scales).
  Scales scales = Scales::paper();
  // The update of the modes over a time step (FieldUpdate above).
  FieldUpdate update = FieldUpdate::exact;

  static constexpr double frozen = std::numeric_limits<double>::infinity();

  [[nodiscard]] bool is_frozen() const noexcept { return std::isinf(tau_c) && tau_c > 0.0; }

  // The shortest mode time scale [s], tau_c (l_c |k|)^(-2/3) at the lattice's
  // corner |n| = sqrt(3) (N/2 - 1); infinite for a frozen field. Euler-Maruyama
  // steps must be shorter.
  [[nodiscard]] double shortest_time_scale() const noexcept {
    const double k = 2.0 * std::numbers::pi * std::sqrt(3.0) * (n / 2 - 1) / box_size;
    return tau_c * std::pow(k * scales.length(), -2.0 / 3.0);
  }

  void validate() const {
    detail::require(n >= 4 && n <= 512 && n % 2 == 0, "WindParams.n", n,
                    "an even integer in [4, 512]");
    detail::require_positive(box_size, "WindParams.box_size");
    detail::require(std::isfinite(sigma) && sigma >= 0.0, "WindParams.sigma", sigma,
                    "a finite number >= 0 [m/s]");
    detail::require(!std::isnan(tau_c) && tau_c > 0.0, "WindParams.tau_c", tau_c,
                    "a number > 0 [s], or WindParams::frozen (infinity) for a frozen field");
    detail::require(update == FieldUpdate::exact || update == FieldUpdate::euler_maruyama,
                    "WindParams.update", static_cast<int>(update),
                    "FieldUpdate::exact or FieldUpdate::euler_maruyama");
    scales.validate();
  }
};

}  // namespace soaring
