#pragma once
// The Fourier-mode lattice and its Kolmogorov spectrum (docs/wind.md).
//
// Storage layout (half spectrum, Hermitian symmetry c_{-n} = conj(c_n) stored
// once): wavevectors n = (nx, ny, nz) with nx, ny in [-K, K], nz in [0, K],
// K = N/2 - 1. Modes are stored in rows along x, padded to a multiple of 8 so
// the inner loops vectorise; index = (z * rows + y) * row + x with
// nx = x - K, ny = y - K, nz = z. In the plane nz = 0 only the half
// ny > 0 or (ny = 0, nx > 0) is live; the other half, the origin and the
// padding are "dead" entries with zero variance that stay exactly zero.
// Every live stored mode stands for itself and its conjugate partner, so
// w(x) = 2 Re sum_{stored} c_n exp(i k_n . x).

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

#include "soaring/wind/params.hpp"

namespace soaring {

class ModeLattice {
 public:
  ModeLattice() = default;
  explicit ModeLattice(int n)
      : n_(n),
        k_(n / 2 - 1),
        row_(((n - 1) + 7) / 8 * 8),
        rows_(n - 1),
        planes_(n / 2) {}

  [[nodiscard]] int n() const noexcept { return n_; }
  // Largest |n_i| kept: N/2 - 1.
  [[nodiscard]] int kmax() const noexcept { return k_; }
  // Stored entries per x-row (padded), rows per plane, planes.
  [[nodiscard]] int row() const noexcept { return row_; }
  [[nodiscard]] int rows() const noexcept { return rows_; }
  [[nodiscard]] int planes() const noexcept { return planes_; }
  [[nodiscard]] std::size_t size() const noexcept {
    return static_cast<std::size_t>(row_) * rows_ * planes_;
  }
  [[nodiscard]] std::size_t index(int nx, int ny, int nz) const noexcept {
    return (static_cast<std::size_t>(nz) * rows_ + static_cast<std::size_t>(ny + k_)) * row_ +
           static_cast<std::size_t>(nx + k_);
  }
  // True when (nx, ny, nz), with nz >= 0, is a live stored mode.
  [[nodiscard]] bool live(int nx, int ny, int nz) const noexcept {
    if (nx < -k_ || nx > k_ || ny < -k_ || ny > k_ || nz < 0 || nz > k_) return false;
    if (nz > 0) return true;
    return ny > 0 || (ny == 0 && nx > 0);
  }
  // First row y of plane z holding live modes (plane 0 starts at ny = 0).
  [[nodiscard]] int first_live_row(int z) const noexcept { return z == 0 ? k_ : 0; }
  // Largest |n|^2 on the lattice.
  [[nodiscard]] int max_n2() const noexcept { return 3 * k_ * k_; }

 private:
  int n_ = 0, k_ = 0, row_ = 0, rows_ = 0, planes_ = 0;
};

// Kolmogorov spectrum on the lattice, tabulated by |n|^2 (every quantity of a
// mode depends on its wavevector only through |n|^2). Non-dimensional.
class KolmogorovSpectrum {
 public:
  KolmogorovSpectrum() = default;
  KolmogorovSpectrum(const ModeLattice& lattice, const WindParams& p) {
    const Scales& s = p.scales;
    box_ = s.length_to_nd(p.box_size);
    const double sigma = s.velocity_to_nd(p.sigma);
    const double tau_c = p.is_frozen() ? p.tau_c : s.time_to_nd(p.tau_c);
    const int n2max = lattice.max_n2();
    std::vector<std::uint32_t> multiplicity(static_cast<std::size_t>(n2max) + 1, 0);
    const int k = lattice.kmax();
    for (int nz = 0; nz <= k; ++nz)
      for (int ny = -k; ny <= k; ++ny)
        for (int nx = -k; nx <= k; ++nx)
          if (lattice.live(nx, ny, nz)) ++multiplicity[nx * nx + ny * ny + nz * nz];
    // Sum of S_n = |k_n|^(-11/3) over the full lattice (both halves).
    double sum = 0.0;
    for (int q = 1; q <= n2max; ++q)
      if (multiplicity[q] != 0)
        sum += 2.0 * multiplicity[q] * std::pow(wavenumber_of(q), -11.0 / 3.0);
    variance_.assign(static_cast<std::size_t>(n2max) + 1, 0.0);
    tau_.assign(static_cast<std::size_t>(n2max) + 1, tau_c);
    for (int q = 1; q <= n2max; ++q) {
      const double kq = wavenumber_of(q);
      variance_[q] = sigma * sigma * std::pow(kq, -11.0 / 3.0) / sum;
      tau_[q] = tau_c * std::pow(kq, -2.0 / 3.0);  // tau(k) = tau_c (l_c k)^(-2/3)
    }
    multiplicity_ = std::move(multiplicity);
  }

  // |k| [1/l_c] of a mode with |n|^2 = n2.
  [[nodiscard]] double wavenumber_of(int n2) const noexcept {
    return 2.0 * std::numbers::pi / box_ * std::sqrt(static_cast<double>(n2));
  }
  // E|c_n|^2 = P_n (non-dimensional velocity^2); 0 for n = 0.
  [[nodiscard]] double variance(int n2) const noexcept { return variance_[n2]; }
  // tau_n (non-dimensional time); infinite for a frozen field.
  [[nodiscard]] double time_scale(int n2) const noexcept { return tau_[n2]; }
  // Number of live stored modes (half lattice) with |n|^2 = n2.
  [[nodiscard]] std::uint32_t multiplicity(int n2) const noexcept { return multiplicity_[n2]; }
  [[nodiscard]] int max_n2() const noexcept { return static_cast<int>(variance_.size()) - 1; }

 private:
  double box_ = 1.0;
  std::vector<double> variance_, tau_;
  std::vector<std::uint32_t> multiplicity_;
};

}  // namespace soaring
