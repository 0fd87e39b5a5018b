#pragma once
// The per-step transition of FourierWind's modes (docs/wind.md#field-updates).
//
// Every real and imaginary part of a mode with |n|^2 = q is advanced over dt
// by the same linear rule
//   x <- decay[q] x + kick[q] xi,   xi ~ N(0, 1),
// with v = P_q / 2 the per-part stationary variance and a = dt / tau_q:
//   FieldUpdate::exact           decay = e^(-a),  kick = sqrt(v (1 - e^(-2a)))
//                                (the exact Ornstein-Uhlenbeck transition);
//   FieldUpdate::euler_maruyama  decay = 1 - a,   kick = sqrt(2 v a)
//                                (stationary variance v / (1 - a/2)).
// Both read the same normal numbers (normal 6 m + 2 i + part of step s feeds
// mode m, component i), so for one seed they differ only in the coefficients.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/core/random.hpp"
#include "soaring/wind/params.hpp"
#include "soaring/wind/spectrum.hpp"

namespace soaring::detail {

// decay[q], kick[q] for one dt, tabulated by |n|^2.
class ModeTransition {
 public:
  // The step the table was built for (0: none yet).
  [[nodiscard]] double dt() const noexcept { return dt_; }
  [[nodiscard]] const double* decay() const noexcept { return decay_.data(); }
  [[nodiscard]] const double* kick() const noexcept { return kick_.data(); }

  // Tabulates the coefficients of `update` for step dt (non-dimensional).
  // Euler-Maruyama needs dt < tau_min, the shortest mode time scale: at
  // dt / tau >= 1 the decay 1 - dt / tau is no longer in (0, 1] (at >= 2 the
  // step is unstable) and the stationary variance at least doubles. Such a dt
  // throws naming "FourierWind::advance dt" and leaves the table unchanged.
  void build(const KolmogorovSpectrum& spectrum, double dt, FieldUpdate update) {
    const int qmax = spectrum.max_n2();
    if (update == FieldUpdate::euler_maruyama) {
      // tau_q decreases with q: the corner mode |n|^2 = max_n2 is the fastest.
      const double tau_min = spectrum.time_scale(qmax);
      if (!(dt < tau_min))
        throw_invalid("FourierWind::advance dt", dt,
                      "dt < tau_min = " + to_text(tau_min) +
                          " (the shortest mode time scale, non-dimensional; dt / tau_min = " +
                          to_text(dt / tau_min) +
                          ") with WindParams.update = FieldUpdate::euler_maruyama");
    }
    decay_.assign(static_cast<std::size_t>(qmax) + 1, 1.0);
    kick_.assign(static_cast<std::size_t>(qmax) + 1, 0.0);
    for (int q = 1; q <= qmax; ++q) {
      if (spectrum.multiplicity(q) == 0) continue;
      const double x = dt / spectrum.time_scale(q);
      if (update == FieldUpdate::euler_maruyama) {
        decay_[q] = 1.0 - x;
        // 2 v x with v = P / 2.
        kick_[q] = std::sqrt(spectrum.variance(q) * x);
      } else {
        decay_[q] = std::exp(-x);
        // 1 - exp(-2x) via expm1 keeps precision for dt << tau.
        kick_[q] = std::sqrt(0.5 * spectrum.variance(q) * -std::expm1(-2.0 * x));
      }
    }
    dt_ = dt;
  }

  // Advances stored modes [first, last) of the three components by one step
  // (step number `step` keys the noise).
  void apply(const CounterRng& rng, std::uint64_t step, std::span<const std::uint32_t> n2,
             std::array<std::vector<double>, 3>& re, std::array<std::vector<double>, 3>& im,
             std::size_t first, std::size_t last) const {
    constexpr std::size_t chunk = 128;
    alignas(64) std::array<double, 6 * chunk> xi;
    alignas(64) std::array<double, chunk> a, b;
    for (std::size_t m0 = first; m0 < last; m0 += chunk) {
      const std::size_t len = std::min(last - m0, chunk);
      rng.normals(6 * m0, std::span<double>(xi.data(), 6 * len), step);
      for (std::size_t j = 0; j < len; ++j) {
        a[j] = decay_[n2[m0 + j]];
        b[j] = kick_[n2[m0 + j]];
      }
      for (int c = 0; c < 3; ++c) {
        double* r = re[c].data() + m0;
        double* i = im[c].data() + m0;
        for (std::size_t j = 0; j < len; ++j) {
          r[j] = r[j] * a[j] + b[j] * xi[6 * j + 2 * c];
          i[j] = i[j] * a[j] + b[j] * xi[6 * j + 2 * c + 1];
        }
      }
    }
  }

 private:
  double dt_ = 0.0;
  std::vector<double> decay_, kick_;
};

}  // namespace soaring::detail
