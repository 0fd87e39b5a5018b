#pragma once
// The phases of FourierWind's mode sums (docs/wind.md): for a batch of
// points, the rows exp(i 2 pi n_a x_a / L), n_a in [-K, K], one per axis
// and point, so that a mode's phase factor is a product of three table
// entries; for jets also the rows of the derivatives d/dx_a (the row of axis
// a times i 2 pi n_a / L).

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <span>
#include <vector>

#include "soaring/core/vec.hpp"
#include "soaring/wind/spectrum.hpp"

namespace soaring::detail {

// Fills e[m + k] = exp(i m theta) for m in [-k, k] (split into re / im). The
// powers are built by repeated multiplication, re-seeded from sin/cos every
// 16 steps so the error stays at a few ulp.
inline void phase_row(double theta, int k, double* re, double* im) noexcept {
  re[k] = 1.0;
  im[k] = 0.0;
  const double c1 = std::cos(theta), s1 = std::sin(theta);
  double cr = 1.0, ci = 0.0;
  for (int m = 1; m <= k; ++m) {
    if ((m & 15) == 0) {
      cr = std::cos(m * theta);
      ci = std::sin(m * theta);
    } else {
      const double nr = cr * c1 - ci * s1;
      ci = cr * s1 + ci * c1;
      cr = nr;
    }
    re[k + m] = cr;
    im[k + m] = ci;
    re[k - m] = cr;
    im[k - m] = -ci;
  }
}

// Phase rows of a batch of pseudo-points ("slots") of a field on `lattice`
// in a box of edge `box` (non-dimensional): x rows of lattice.row() entries
// (the padding stays 0: dead modes), y rows of lattice.rows(), z rows of
// 2K + 1, each split into real and imaginary parts.
struct TilePhases {
  // A jet is four pseudo-points (wind, d/dx, d/dy, d/dz) of one point.
  static constexpr int jet_slots = 4;

  std::vector<double> xr, xi, yr, yi, zr, zi;  // [slot][row] etc.

  // `slots` slots from pts, slot g holding point g (tail slots repeat the
  // last point; their sums are discarded).
  void points(const ModeLattice& lattice, double box, std::span<const Vec3> pts,
              std::size_t slots) {
    clear(lattice, slots);
    for (std::size_t g = 0; g < slots; ++g) {
      point(lattice, box, pts[std::min(g, pts.size() - 1)], g);
    }
  }

  // Jet phases of pts: slot 4p holds point p's phases, slots 4p + 1 + a the
  // same with axis a's row multiplied by i 2 pi n_a / L (d/dx_a of exp(i k.x)).
  void jets(const ModeLattice& lattice, double box, std::span<const Vec3> pts) {
    const int row = lattice.row(), rows = lattice.rows();
    const int k = lattice.kmax(), zstride = 2 * k + 1;
    const double base = 2.0 * std::numbers::pi / box;
    clear(lattice, pts.size() * jet_slots);
    // Row of `len` = 2K + 1 entries at slot `from` copied to slot `to`, or
    // multiplied by i base n (n = m - K) when `derive`.
    const auto row_to = [k, base](std::vector<double>& re, std::vector<double>& im,
                                  std::size_t stride, std::size_t from, std::size_t to,
                                  bool derive) {
      const double* fr = &re[from * stride];
      const double* fi = &im[from * stride];
      double* tr = &re[to * stride];
      double* ti = &im[to * stride];
      for (int m = 0; m <= 2 * k; ++m) {
        if (derive) {
          const double wgt = base * (m - k);
          tr[m] = -wgt * fi[m];
          ti[m] = wgt * fr[m];
        } else {
          tr[m] = fr[m];
          ti[m] = fi[m];
        }
      }
    };
    for (std::size_t p = 0; p < pts.size(); ++p) {
      const std::size_t g = p * jet_slots;
      point(lattice, box, pts[p], g);
      for (std::size_t a = 0; a < 3; ++a) {
        row_to(xr, xi, row, g, g + 1 + a, a == 0);
        row_to(yr, yi, rows, g, g + 1 + a, a == 1);
        row_to(zr, zi, zstride, g, g + 1 + a, a == 2);
      }
    }
  }

 private:
  // Zeroed phase rows for `slots` pseudo-points; padding entries stay 0 (dead modes).
  void clear(const ModeLattice& lattice, std::size_t slots) {
    const int row = lattice.row(), rows = lattice.rows(), zstride = 2 * lattice.kmax() + 1;
    xr.assign(slots * row, 0.0);
    xi.assign(slots * row, 0.0);
    yr.assign(slots * rows, 0.0);
    yi.assign(slots * rows, 0.0);
    zr.assign(slots * zstride, 0.0);
    zi.assign(slots * zstride, 0.0);
  }

  // Phase rows exp(i 2 pi n_a x_a / L), n_a in [-K, K], of point x into slot g.
  void point(const ModeLattice& lattice, double box, const Vec3& x, std::size_t g) {
    const int row = lattice.row(), rows = lattice.rows();
    const int k = lattice.kmax();
    const double base = 2.0 * std::numbers::pi / box;
    const auto reduce = [box](double v) { return v - box * std::floor(v / box); };
    phase_row(base * reduce(x.x), k, &xr[g * row], &xi[g * row]);
    phase_row(base * reduce(x.y), k, &yr[g * rows], &yi[g * rows]);
    phase_row(base * reduce(x.z), k, &zr[g * (2 * k + 1)], &zi[g * (2 * k + 1)]);
  }
};

}  // namespace soaring::detail
