#pragma once
// Diagnostics of a Fourier wind field: the shell energy spectrum.

#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

#include "soaring/wind/fourier_wind.hpp"

namespace soaring {

// Shell energy spectrum in SI units. Shell s holds the lattice vectors with
// s - 1/2 <= |n| < s + 1/2; its wavenumber is k_s = 2 pi s / B [rad/m] and
// its energy density E(k_s) = (1/2) sum_{n in shell} sum_i |c_{i,n}|^2 / dk
// [m^3/s^2] with dk = 2 pi / B, so sum_s E(k_s) dk is the kinetic energy per
// unit mass (3 sigma^2 / 2 in expectation). `modes[s]` counts the lattice
// vectors of shell s (both halves of the spectrum).
struct ShellSpectrum {
  std::vector<double> k;       // [rad/m]
  std::vector<double> energy;  // [m^3/s^2]
  std::vector<std::size_t> modes;
};

inline ShellSpectrum shell_spectrum(const FourierWind& wind) {
  const ModeLattice& lat = wind.lattice();
  const int k = lat.kmax();
  const auto shells = static_cast<std::size_t>(std::ceil(std::sqrt(3.0) * k + 0.5)) + 1;
  std::vector<double> sum(shells, 0.0);
  std::vector<std::size_t> count(shells, 0);
  for (int c = 0; c < 3; ++c) {
    const auto re = wind.real_part(c);
    const auto im = wind.imag_part(c);
    for (int nz = 0; nz <= k; ++nz)
      for (int ny = -k; ny <= k; ++ny)
        for (int nx = -k; nx <= k; ++nx) {
          if (!lat.live(nx, ny, nz)) continue;
          const std::size_t i = lat.index(nx, ny, nz);
          const auto s = static_cast<std::size_t>(
              std::floor(std::sqrt(double(nx * nx + ny * ny + nz * nz)) + 0.5));
          sum[s] += 2.0 * (re[i] * re[i] + im[i] * im[i]);  // stored mode + conjugate
          if (c == 0) count[s] += 2;
        }
  }
  const Scales& sc = wind.scales();
  const double box = wind.params().box_size;
  const double dk = 2.0 * std::numbers::pi / box;
  const double v2 = sc.velocity * sc.velocity;
  ShellSpectrum out;
  for (std::size_t s = 1; s < shells; ++s) {
    if (count[s] == 0) continue;
    out.k.push_back(dk * static_cast<double>(s));
    out.energy.push_back(0.5 * sum[s] * v2 / dk);
    out.modes.push_back(count[s]);
  }
  return out;
}

}  // namespace soaring
