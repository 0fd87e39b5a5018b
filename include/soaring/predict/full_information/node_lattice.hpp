#pragma once
// The lattice path of FullInformation (docs/full_information.md): the
// field's values on the (oversample N)^3 FFT lattice at J time nodes (one
// lattice for ScalarDecay and frozen fields), stored in float, and their
// tricubic (Catmull-Rom) or trilinear interpolation with the time weights of
// a lead.
//
// Storage: every grid point holds its J nodes x 3 components contiguously
// (floats [point][node][component]), on a grid with three ghost planes per
// axis (periodic copies, (M + 3)^3 points), so a lookup is one cell
// location, one 64-point stencil pass over the window of contiguous floats
// per point (4 nodes x 3 components: 12 floats in a 16-lane float vector;
// one lattice: 3 in a 4-lane vector) and the time weights folded in at the
// end. The lattices come from LatticePairs (float transforms, two real
// fields per complex transform) or LatticePlanes (double), plane by plane.
//
// Threads: build() runs its FFTs and copies in parallel with OpenMP unless
// already inside a parallel region; every value is computed by the same
// operations whatever the thread count. lookup() may be called from any
// number of threads at once and allocates nothing.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>
#include <span>
#include <vector>

#include "soaring/core/vec.hpp"
#include "soaring/predict/full_information/params.hpp"
#include "soaring/wind/interpolation.hpp"
#include "soaring/wind/lattice.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

namespace soaring::detail {

// Float vectors of the stencil (GCC/Clang vector extension; split into
// narrower registers on machines without AVX-512).
using fi_f16 = float __attribute__((vector_size(64)));
using fi_f4 = float __attribute__((vector_size(16)));
template <class V>
inline void fi_load(V& v, const float* p) noexcept {
  std::memcpy(&v, p, sizeof v);
}

[[nodiscard]] inline bool fi_parallel_ok() noexcept {
#if defined(_OPENMP)
  return omp_get_max_threads() > 1 && !omp_in_parallel();
#else
  return false;
#endif
}

// Weights in s: nodes first .. first + 3 with weights w (one node: w[0]).
struct FiTimeWeights {
  int first = 0;
  double w[4] = {1.0, 0.0, 0.0, 0.0};
};

class FiNodeLattice {
 public:
  FiNodeLattice() = default;
  // The lattice of an N-mode field on a box of edge `box_length` (non-
  // dimensional) with `nodes` time nodes, computed by `fft` and read with
  // `interpolation`.
  FiNodeLattice(int n, double box_length, int oversample, int nodes, LatticeFft fft,
                Interpolation interpolation)
      : fft_(fft), interpolation_(interpolation), nodes_(nodes) {
    m_ = n * oversample;
    g_ = m_ + 3;
    stride_ = 3 * nodes_;
    inv_h_ = m_ / box_length;
    inv_m_ = 1.0 / m_;
    if (fft_ == LatticeFft::planes_double)
      planes_ = LatticePlanes(n, oversample, nodes_);
    else
      pairs_ = LatticePairs(n, oversample, (stride_ + 1) / 2);
    // +16: the stencil reads 16 floats from a 12-float window.
    store_.assign(static_cast<std::size_t>(g_) * g_ * g_ * stride_ + 16, 0.0f);
  }

  // Fills the lattices from the field's modes, node j scaled by factors[j]
  // (per |n|^2; empty: one unscaled node).
  template <class Field>
  void build(const Field& field, const std::vector<std::vector<double>>& factors) {
    if (fft_ == LatticeFft::paired_float)
      build_pairs(field, factors);
    else
      build_planes(field, factors);
  }

  // The interpolated wind at x (non-dimensional), the nodes combined with
  // the weights tw; NaN for a non-finite x.
  [[nodiscard]] Vec3 lookup(const Vec3& x, const FiTimeWeights& tw) const noexcept {
    if (nodes_ == 1) return lookup_window<fi_f4, 4>(x, tw);
    return lookup_window<fi_f16, 16>(x, tw);
  }

  // Lattice points per axis M (0 for a default-constructed lattice).
  [[nodiscard]] int grid_size() const noexcept { return m_; }
  // Bytes held: the float storage and the FFT spectra.
  [[nodiscard]] std::size_t bytes() const noexcept {
    return store_.size() * sizeof(float) + planes_.bytes() + pairs_.bytes();
  }

 private:
  // Storage index of grid point (i, j, l) in stored coordinates (grid index + 1).
  [[nodiscard]] std::size_t point(int gx, int gy, int gz) const noexcept {
    return ((static_cast<std::size_t>(gx) * g_ + gy) * g_ + gz) * stride_;
  }

  template <class Field>
  void build_planes(const Field& field, const std::vector<std::vector<double>>& factors) {
    const bool par = fi_parallel_ok();
    int threads = 1;
#if defined(_OPENMP)
    if (par) threads = omp_get_max_threads();
#endif
    if (static_cast<int>(scratch_.size()) < threads) scratch_.resize(static_cast<std::size_t>(threads));
    for (auto& s : scratch_)
      if (s.values.empty()) {
        s.plane = planes_.make_scratch();
        s.values.assign(static_cast<std::size_t>(stride_) * m_ * m_, 0.0);
      }
    const int items = 3 * nodes_;
    (void)par;
#if defined(_OPENMP)
#pragma omp parallel if (par)
#endif
    {
#if defined(_OPENMP)
      const int tid = omp_get_thread_num();
#pragma omp for schedule(static)
#else
      const int tid = 0;
#endif
      for (int it = 0; it < items; ++it) {
        const int j = it / 3;
        planes_.load(j, it % 3, field,
                     factors.empty() ? std::span<const double>{}
                                      : std::span<const double>(factors[j]));
      }
#if defined(_OPENMP)
#pragma omp for schedule(static)
#endif
      for (int i = 0; i < m_; ++i) fill_plane(i, scratch_[tid]);
    }
  }

  struct ThreadScratch {
    LatticePlanes::PlaneScratch plane;
    std::vector<double> values;  // [node][component][y][z] of one plane
  };

  // The paired-float path: item k = 3 j + c (node j, component c) is the
  // real part of pair k / 2 if k is even, else its imaginary part, so a
  // pair's two values land side by side in the stored [node][component]
  // floats.
  template <class Field>
  void build_pairs(const Field& field, const std::vector<std::vector<double>>& factors) {
    const bool par = fi_parallel_ok();
    int threads = 1;
#if defined(_OPENMP)
    if (par) threads = omp_get_max_threads();
#endif
    const int pairs = pairs_.pairs();
    const std::size_t plane = 2 * static_cast<std::size_t>(m_) * m_;
    if (static_cast<int>(pair_scratch_.size()) < threads)
      pair_scratch_.resize(static_cast<std::size_t>(threads));
    for (auto& s : pair_scratch_)
      if (!s.values) {
        s.fft = pairs_.make_scratch();
        s.values = fftw_floats(plane * pairs);
      }
    const auto part = [&](int item) {
      LatticePairs::Part p;
      if (item >= stride_) return p;
      p.component = item % 3;
      if (!factors.empty()) p.factor = factors[static_cast<std::size_t>(item / 3)];
      return p;
    };
    (void)par;
#if defined(_OPENMP)
#pragma omp parallel if (par)
#endif
    {
#if defined(_OPENMP)
      const int tid = omp_get_thread_num();
#pragma omp for schedule(static)
#else
      const int tid = 0;
#endif
      for (int p = 0; p < pairs; ++p)
        pairs_.load(p, field, part(2 * p), part(2 * p + 1), pair_scratch_[tid].fft);
#if defined(_OPENMP)
#pragma omp for schedule(static)
#endif
      for (int i = 0; i < m_; ++i) {
        PairScratch& s = pair_scratch_[tid];
        for (int p = 0; p < pairs; ++p) pairs_.plane(p, i, s.fft, s.values.get() + p * plane);
        store_plane(i, s.values.get());
      }
    }
  }

  struct PairScratch {
    LatticePairs::Scratch fft;
    FftwFloatBuffer values;  // [pair][y][z][re, im] of one plane
  };

  // Plane x = i of every item (values: the pairs' planes) into the stored
  // planes (i + 1 and its periodic ghost copies); each stored point's
  // stride_ floats are written together.
  void store_plane(int i, const float* values) {
    int targets[4];
    int count = 0;
    targets[count++] = i + 1;
    if (i == m_ - 1) targets[count++] = 0;
    if (i == 0) targets[count++] = m_ + 1;
    if (i == 1) targets[count++] = m_ + 2;
    for (int t = 0; t < count; ++t)
      for (int gy = 0; gy < g_; ++gy) {
        const int y = gy == 0 ? m_ - 1 : (gy > m_ ? gy - m_ - 1 : gy - 1);
        const float* src = values + 2 * static_cast<std::size_t>(y) * m_;
        float* dst = store_.data() + point(targets[t], gy, 0);
        if (stride_ == 12)
          store_row<12>(src, dst);
        else if (stride_ == 3)
          store_row<3>(src, dst);
        else
          store_row<0>(src, dst);
      }
  }

  // One stored z-row: dst[gz * S + k] = item k at z(gz) = gz - 1 wrapped
  // (S = stride_; S_fixed > 0 unrolls it).
  template <int S_fixed>
  void store_row(const float* src, float* dst) const noexcept {
    const int s = S_fixed > 0 ? S_fixed : stride_;
    const std::size_t plane = 2 * static_cast<std::size_t>(m_) * m_;
    const auto put = [&](int gz, int z) {
      float* d = dst + static_cast<std::size_t>(gz) * s;
      const float* v = src + 2 * z;
      for (int k = 0; k < s; ++k) d[k] = v[(k >> 1) * plane + (k & 1)];
    };
    put(0, m_ - 1);
    for (int gz = 1; gz <= m_; ++gz) put(gz, gz - 1);
    put(m_ + 1, 0);
    put(m_ + 2, 1);
  }

  // Grid plane x = i of every node into the stored planes (i + 1 and its
  // periodic ghost copies): all 3 J values of the plane first, then each
  // stored point's 3 J floats written together (one pass over the stored
  // plane, contiguous stores).
  void fill_plane(int i, ThreadScratch& scratch) {
    const std::size_t mm = static_cast<std::size_t>(m_) * m_;
    for (int k = 0; k < 3 * nodes_; ++k)
      planes_.plane(k / 3, k % 3, i, scratch.plane,
                    std::span<double>(scratch.values.data() + k * mm, mm));
    int targets[4];
    int count = 0;
    targets[count++] = i + 1;
    if (i == m_ - 1) targets[count++] = 0;
    if (i == 0) targets[count++] = m_ + 1;
    if (i == 1) targets[count++] = m_ + 2;
    for (int t = 0; t < count; ++t)
      for (int gy = 0; gy < g_; ++gy) {
        const int y = gy == 0 ? m_ - 1 : (gy > m_ ? gy - m_ - 1 : gy - 1);
        const double* src = scratch.values.data() + static_cast<std::size_t>(y) * m_;
        float* dst = store_.data() + point(targets[t], gy, 0);
        if (stride_ == 12)
          write_row<12>(src, mm, dst);
        else if (stride_ == 3)
          write_row<3>(src, mm, dst);
        else
          write_row<0>(src, mm, dst);
      }
  }

  // One stored z-row: dst[gz * S + k] = src[k * mm + z(gz)], z(gz) = gz - 1
  // wrapped (S = stride_; S_fixed > 0 unrolls it).
  template <int S_fixed>
  void write_row(const double* src, std::size_t mm, float* dst) const noexcept {
    const int s = S_fixed > 0 ? S_fixed : stride_;
    const auto put = [&](int gz, int z) {
      float* d = dst + static_cast<std::size_t>(gz) * s;
      for (int k = 0; k < s; ++k) d[k] = static_cast<float>(src[k * mm + z]);
    };
    put(0, m_ - 1);
    for (int gz = 1; gz <= m_; ++gz) put(gz, gz - 1);
    put(m_ + 1, 0);
    put(m_ + 2, 1);
  }

  // Cell (grid index) and fraction per axis; false for a non-finite point.
  bool locate(const Vec3& x, int (&i)[3], double (&f)[3]) const noexcept {
    const double m = m_;
    for (int a = 0; a < 3; ++a) {
      const double u = x[a] * inv_h_;
      double r = u - m * std::floor(u * inv_m_);
      if (r < 0.0) r += m;  // rounding of u / M near a multiple of M
      if (r >= m) r -= m;
      if (!(r >= 0.0 && r < m)) return false;  // NaN or infinite input
      const int k = std::min(static_cast<int>(r), m_ - 1);
      f[a] = r - k;
      i[a] = k;
    }
    return true;
  }

  // One stencil pass over the window of L floats (3 per node used) at each
  // stencil point, then the s-weights.
  template <class V, int L>
  [[nodiscard]] Vec3 lookup_window(const Vec3& x, const FiTimeWeights& tw) const noexcept {
    int i[3];
    double f[3];
    if (!locate(x, i, f)) {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      return {nan, nan, nan};
    }
    const std::ptrdiff_t sz = stride_;
    const std::ptrdiff_t sy = sz * g_;
    const std::ptrdiff_t sx = sy * g_;
    const float* base = store_.data() + 3 * tw.first;
    V acc{};
    if (interpolation_ == Interpolation::tricubic) {
      float w[3][4];
      for (int a = 0; a < 3; ++a) {
        double wd[4];
        catmull_rom(f[a], wd);
        for (int q = 0; q < 4; ++q) w[a][q] = static_cast<float>(wd[q]);
      }
      // Stored index g = grid index + 1: the stencil i - 1 .. i + 2 starts at
      // g = i. Separable sums (z, then y, then x) keep the dependency chains
      // 4 deep.
      const float* p0 = base + point(i[0], i[1], i[2]);
      V col[4];
      for (int a = 0; a < 4; ++a) {
        V row[4];
        for (int b = 0; b < 4; ++b) {
          const float* p = p0 + a * sx + b * sy;
          V v0, v1, v2, v3;
          fi_load(v0, p);
          fi_load(v1, p + sz);
          fi_load(v2, p + 2 * sz);
          fi_load(v3, p + 3 * sz);
          row[b] = (v0 * w[2][0] + v1 * w[2][1]) + (v2 * w[2][2] + v3 * w[2][3]);
        }
        col[a] = (row[0] * w[1][0] + row[1] * w[1][1]) + (row[2] * w[1][2] + row[3] * w[1][3]);
      }
      acc = (col[0] * w[0][0] + col[1] * w[0][1]) + (col[2] * w[0][2] + col[3] * w[0][3]);
    } else {
      const float fx = static_cast<float>(f[0]), fy = static_cast<float>(f[1]),
                  fz = static_cast<float>(f[2]);
      const float wx[2] = {1.0f - fx, fx}, wy[2] = {1.0f - fy, fy};
      const float* p0 = base + point(i[0] + 1, i[1] + 1, i[2] + 1);
      for (int a = 0; a < 2; ++a)
        for (int b = 0; b < 2; ++b) {
          const float* p = p0 + a * sx + b * sy;
          V v0, v1;
          fi_load(v0, p);
          fi_load(v1, p + sz);
          acc += (v0 * (1.0f - fz) + v1 * fz) * (wx[a] * wy[b]);
        }
    }
    float r[L];
    std::memcpy(r, &acc, sizeof r);
    if constexpr (L == 4) {
      const double k = tw.w[0];
      return {k * r[0], k * r[1], k * r[2]};
    } else {
      Vec3 out;
      for (int c = 0; c < 3; ++c)
        out[c] = ((tw.w[0] * r[c] + tw.w[1] * r[3 + c]) + tw.w[2] * r[6 + c]) + tw.w[3] * r[9 + c];
      return out;
    }
  }

  LatticeFft fft_ = LatticeFft::paired_float;
  Interpolation interpolation_ = Interpolation::tricubic;
  int nodes_ = 1;
  int m_ = 0, g_ = 0, stride_ = 0;
  double inv_h_ = 1.0, inv_m_ = 1.0;
  LatticePlanes planes_;
  LatticePairs pairs_;
  std::vector<float> store_;
  std::vector<ThreadScratch> scratch_;
  std::vector<PairScratch> pair_scratch_;
};

}  // namespace soaring::detail
