#pragma once
// A three-component field sampled on a periodic M^3 grid, with periodic
// trilinear and tricubic (Catmull-Rom, C1) interpolation.
//
// Grid point (i, j, l) sits at x = (i h, j h, l h), h = L / M; storage is
// [component][i][j][l] with l fastest. Measured errors against the exact mode
// sum for the default field (N = 64, RMS over random points, relative to the
// field's RMS) are in docs/wind.md and asserted in tests/test_lattice.cpp.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <span>

#include <fftw3.h>

#include "soaring/core/errors.hpp"
#include "soaring/core/vec.hpp"

namespace soaring {

enum class Interpolation { trilinear, tricubic };

namespace detail {
struct FftwDeleter {
  void operator()(double* p) const noexcept { fftw_free(p); }
};
using FftwDoubleBuffer = std::unique_ptr<double[], FftwDeleter>;

inline FftwDoubleBuffer fftw_doubles(std::size_t count) {
  auto* p = static_cast<double*>(fftw_malloc(sizeof(double) * (count == 0 ? 1 : count)));
  if (p == nullptr) throw std::bad_alloc();
  return FftwDoubleBuffer(p);
}

// Catmull-Rom weights for offsets -1, 0, 1, 2 at fraction t in [0, 1).
inline void catmull_rom(double t, double (&w)[4]) noexcept {
  const double t2 = t * t, t3 = t2 * t;
  w[0] = 0.5 * (-t3 + 2.0 * t2 - t);
  w[1] = 0.5 * (3.0 * t3 - 5.0 * t2 + 2.0);
  w[2] = 0.5 * (-3.0 * t3 + 4.0 * t2 + t);
  w[3] = 0.5 * (t3 - t2);
}
}  // namespace detail

class GridField {
 public:
  GridField() = default;
  // An M^3 grid on a periodic box of edge `box_length` (non-dimensional).
  GridField(int m, double box_length) : m_(m), box_(box_length) {
    detail::require(m >= 2, "GridField m", m, "an integer >= 2");
    detail::require_positive(box_length, "GridField box_length");
    h_ = box_ / m_;
    data_ = detail::fftw_doubles(3 * cells());
    std::fill(data_.get(), data_.get() + 3 * cells(), 0.0);
  }
  GridField(GridField&&) noexcept = default;
  GridField& operator=(GridField&&) noexcept = default;

  [[nodiscard]] int m() const noexcept { return m_; }
  [[nodiscard]] double spacing() const noexcept { return h_; }
  [[nodiscard]] double box_length() const noexcept { return box_; }
  [[nodiscard]] std::size_t cells() const noexcept {
    return static_cast<std::size_t>(m_) * m_ * m_;
  }

  [[nodiscard]] std::span<double> component(int c) noexcept {
    return {data_.get() + c * cells(), cells()};
  }
  [[nodiscard]] std::span<const double> component(int c) const noexcept {
    return {data_.get() + c * cells(), cells()};
  }
  [[nodiscard]] double* data() noexcept { return data_.get(); }

  // Grid value at integer indices (taken periodically).
  [[nodiscard]] Vec3 at(int i, int j, int l) const noexcept {
    const std::size_t o = offset(wrap(i), wrap(j), wrap(l));
    const double* d = data_.get();
    return {d[o], d[cells() + o], d[2 * cells() + o]};
  }

  [[nodiscard]] Vec3 velocity(const Vec3& x, Interpolation how = Interpolation::tricubic) const {
    return how == Interpolation::tricubic ? tricubic(x) : trilinear(x);
  }

  [[nodiscard]] Vec3 trilinear(const Vec3& x) const noexcept {
    int i[3];
    double f[3];
    locate(x, i, f);
    const int i1[3] = {next(i[0]), next(i[1]), next(i[2])};
    const double* d = data_.get();
    Vec3 out;
    for (int c = 0; c < 3; ++c) {
      const double* g = d + c * cells();
      double s = 0.0;
      for (int a = 0; a < 2; ++a) {
        const double wa = a ? f[0] : 1.0 - f[0];
        const int ia = a ? i1[0] : i[0];
        for (int b = 0; b < 2; ++b) {
          const double wb = b ? f[1] : 1.0 - f[1];
          const int ib = b ? i1[1] : i[1];
          const std::size_t o = offset(ia, ib, 0);
          s += wa * wb * ((1.0 - f[2]) * g[o + i[2]] + f[2] * g[o + i1[2]]);
        }
      }
      out[c] = s;
    }
    return out;
  }

  [[nodiscard]] Vec3 tricubic(const Vec3& x) const noexcept {
    int i[3];
    double f[3];
    locate(x, i, f);
    double w[3][4];
    int idx[3][4];
    for (int a = 0; a < 3; ++a) {
      detail::catmull_rom(f[a], w[a]);
      for (int q = 0; q < 4; ++q) idx[a][q] = wrap(i[a] + q - 1);
    }
    const double* d = data_.get();
    Vec3 out;
    for (int c = 0; c < 3; ++c) {
      const double* g = d + c * cells();
      double s = 0.0;
      for (int a = 0; a < 4; ++a) {
        double sa = 0.0;
        for (int b = 0; b < 4; ++b) {
          const double* line = g + offset(idx[0][a], idx[1][b], 0);
          const double sb = w[2][0] * line[idx[2][0]] + w[2][1] * line[idx[2][1]] +
                            w[2][2] * line[idx[2][2]] + w[2][3] * line[idx[2][3]];
          sa += w[1][b] * sb;
        }
        s += w[0][a] * sa;
      }
      out[c] = s;
    }
    return out;
  }

 private:
  [[nodiscard]] int wrap(int i) const noexcept {
    const int r = i % m_;
    return r < 0 ? r + m_ : r;
  }
  [[nodiscard]] int next(int i) const noexcept { return i + 1 == m_ ? 0 : i + 1; }
  [[nodiscard]] std::size_t offset(int i, int j, int l) const noexcept {
    return (static_cast<std::size_t>(i) * m_ + j) * m_ + l;
  }
  // Cell index and fraction per axis for a point taken periodically.
  void locate(const Vec3& x, int (&i)[3], double (&f)[3]) const noexcept {
    for (int a = 0; a < 3; ++a) {
      const double u = x[a] / h_;
      const double fl = std::floor(u);
      f[a] = u - fl;
      const double r = std::fmod(fl, static_cast<double>(m_));
      i[a] = static_cast<int>(r < 0 ? r + m_ : r);
      if (i[a] >= m_) i[a] -= m_;  // guard rounding at the top edge
    }
  }

  int m_ = 0;
  double box_ = 1.0, h_ = 1.0;
  detail::FftwDoubleBuffer data_;
};

}  // namespace soaring
