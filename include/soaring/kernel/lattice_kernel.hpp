#pragma once
// The simulated lattice field's own covariance (docs/kernels.md): the better
// prior for gliders flying in FourierWind.
//
// For separation vector r and lag t, E[w_i(x, t) w_i(x + r, 0)] =
// sum_n P_n cos(k_n . r) exp(-t / tau_n); averaged over the directions of r,
// cos(k_n . r) becomes sinc(|k_n| r). Every quantity depends on n through
// q = |n|^2 only, so the sum runs over the distinct shells q:
//
//   K(r, t) = sum_q  2 m_q P_q sinc(k_q r) exp(-|t| / tau_q) / sigma^2,
//
// m_q the live stored modes of the half lattice with |n|^2 = q (each stands
// for itself and its conjugate partner: 2 m_q modes of the full lattice),
// P_q, tau_q from KolmogorovSpectrum. Normalised numerically so K(0, 0) = 1.
// It is more correlated than the continuum kernel (K = 1/2 at 61.8 m instead
// of 53.3 m for N = 64, B = 500 m; largest difference 0.054 at r = 83 m).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/kernel/concepts.hpp"
#include "soaring/kernel/kolmogorov.hpp"  // SpectralSum
#include "soaring/wind/params.hpp"
#include "soaring/wind/spectrum.hpp"

namespace soaring {

class LatticeKernel {
 public:
  explicit LatticeKernel(const WindParams& params) : params_((params.validate(), params)) {
    // The shape of the spectrum does not depend on sigma; take it from a unit
    // field so that sigma = 0 (a calm field) still gives a normalised kernel.
    WindParams unit = params_;
    unit.sigma = 1.0;
    const ModeLattice lattice(params_.n);
    const KolmogorovSpectrum spectrum(lattice, unit);
    std::vector<double> k, w, a;
    double total = 0.0;
    for (int q = 1; q <= spectrum.max_n2(); ++q) {
      const std::uint32_t m = spectrum.multiplicity(q);
      if (m == 0)
        continue;
      k.push_back(spectrum.wavenumber_of(q));
      w.push_back(2.0 * m * spectrum.variance(q));
      a.push_back(params_.is_frozen() ? 0.0 : 1.0 / spectrum.time_scale(q));
      total += w.back();
    }
    for (double& x : w)
      x /= total;
    sum_ = SpectralSum(std::move(k), std::move(w), std::move(a));
    const double sigma = params_.scales.velocity_to_nd(params_.sigma);
    variance_ = sigma * sigma;
  }

  // ---- Kernel interface ----

  // Tight loop over the shells: one sine (and one exponential for t != 0) per shell.
  [[nodiscard]] double operator()(double r, double t) const noexcept { return sum_(r, t); }
  [[nodiscard]] double variance() const noexcept { return variance_; }

  // GridKernel: out[i * ts.size() + l] = K(rs[i], ts[l]).
  void evaluate_grid(std::span<const double> rs, std::span<const double> ts,
                     std::span<double> out) const {
    sum_.evaluate_grid(rs, ts, out);
  }

  // K(0, t) = sum_q weight_q exp(-|t| / tau_q).
  [[nodiscard]] double time_decay(double t) const noexcept { return sum_(0.0, t); }

  // Distinct shells q and the per-shell arrays (k_q, weight_q, 1/tau_q).
  [[nodiscard]] std::size_t shells() const noexcept { return sum_.size(); }
  [[nodiscard]] const SpectralSum& spectral_sum() const noexcept { return sum_; }
  [[nodiscard]] const WindParams& params() const noexcept { return params_; }
  [[nodiscard]] bool is_frozen() const noexcept { return params_.is_frozen(); }

 private:
  WindParams params_;
  SpectralSum sum_;
  double variance_ = 0.0;
};

}  // namespace soaring
