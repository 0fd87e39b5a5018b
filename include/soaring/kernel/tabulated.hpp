#pragma once
// A kernel tabulated on a stretched (r, t) grid with bicubic interpolation
// and a measured error bound (docs/kernels.md): the planner's fast lookup, with the exact kernel
// kept as the reference the table is checked against.
//
// Grid: nodes r_i = r_max (i / n_r)^2, t_j = t_max (j / n_t)^2, i.e. uniform
// in u = sqrt(r / r_max), v = sqrt(t / t_max). The map resolves small r and t
// (where the Kolmogorov kernel bends fastest) with a square root per lookup,
// and K(r_max u^2, .) is even in u (K depends on r^2 near 0; the same holds in
// v because K is a function of |t|), so the table is smooth through u = 0.
// Each cell stores the 16 coefficients of a bicubic Hermite patch in the
// local cell coordinates (a, b) in [0, 1]^2; node derivatives come from
// fourth-order central differences of exact values, with two ghost nodes on
// each side (mirror images at 0, exact values beyond r_max / t_max), so the
// interpolant is C1 and O(h^4) everywhere.
//
// The constructor measures the maximum absolute error against the exact
// kernel on the doubled grid (every node, edge midpoint and cell centre) and
// at random points (half uniform in (r, t), half uniform in (u, v)); see
// max_error(). Outside [0, r_max] x [0, t_max] lookups fall back to the exact
// kernel and are counted (fallbacks(), relaxed atomic: safe from any number
// of threads).
//
// Copies share the table and the fallback counter (cheap to copy; const
// members are safe to call concurrently). Storage `Real` is double by default
// (128 bytes per cell, the faster lookup) or float (64 bytes, one cache line
// per cell, half the memory; rounding ~1e-7, far below the interpolation
// error).
//
// time_slice(t) collapses the table at a fixed lag into a 1-D cubic in r per
// cell (4 doubles), so that a predictor whose time offsets are known once per
// decision does K(r, t_fixed) lookups as a 1-D interpolation.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/core/random.hpp"
#include "soaring/kernel/concepts.hpp"

namespace soaring {

struct TableOptions {
  // Cells along u = sqrt(r / r_max) and v = sqrt(t / t_max). The defaults
  // (256 KB in double, 128 KB in float) give a measured maximum error of 3.7e-6 for the
  // Kolmogorov kernel over r <= 500 m, t <= 30 s, tau_c = 16..128 s or frozen
  // (1.6e-6 for LatticeKernel); the error falls as h^4 (docs/kernels.md).
  int r_cells = 128;
  int t_cells = 16;
  // Random points at which the error is measured besides the doubled grid.
  int random_checks = 2048;
  // Seed of the random check points.
  std::uint64_t seed = 1;

  void validate() const {
    detail::require(r_cells >= 2 && r_cells <= 8192, "TableOptions.r_cells", r_cells,
                    "an integer in [2, 8192]");
    detail::require(t_cells >= 1 && t_cells <= 8192, "TableOptions.t_cells", t_cells,
                    "an integer in [1, 8192]");
    detail::require(random_checks >= 0 && random_checks <= 100'000'000,
                    "TableOptions.random_checks", random_checks, "an integer in [0, 1e8]");
  }
};

template <Kernel K, class Real = double>
class Tabulated {
  static_assert(std::is_same_v<Real, float> || std::is_same_v<Real, double>,
                "Tabulated<K, Real>: Real must be float or double");

  struct Shared {
    explicit Shared(K k) : kernel(std::move(k)) {}
    K kernel;
    std::vector<Real> coeff;  // [i * n_t + j][n * 4 + m]: p = sum_mn c_mn a^m b^n
    mutable std::atomic<std::uint64_t> fallbacks{0};
  };

 public:
  using kernel_type = K;
  using value_type = Real;

  // K(r, t_fixed) as a function of r: one cubic per r-cell.
  class Slice {
   public:
    Slice() = default;
    [[nodiscard]] double operator()(double r) const {
      r = std::abs(r);
      if (!(r <= r_max_)) [[unlikely]]
        return exact(r);
      const double u = std::sqrt(r * r_scale_);
      const int i = std::min(static_cast<int>(u), n_ - 1);
      const double a = u - i;
      const double* c = c_.data() + 4 * static_cast<std::size_t>(i);
      return ((c[3] * a + c[2]) * a + c[1]) * a + c[0];
    }
    // out[i] = K(r[i], time()).
    void evaluate(std::span<const double> r, std::span<double> out) const {
      if (out.size() != r.size())
        detail::throw_invalid("Tabulated::Slice::evaluate out.size()", out.size(),
                              "equal to r.size() = " + detail::to_text(r.size()));
      for (std::size_t i = 0; i < r.size(); ++i)
        out[i] = (*this)(r[i]);
    }
    // The fixed lag |t| of this slice.
    [[nodiscard]] double time() const noexcept { return t_; }
    // The raw cubics, for callers that evaluate many slices at once (SIMD over
    // slices): for 0 <= r <= r_max(), u = sqrt(r * r_scale()),
    // i = min(int(u), cells() - 1), a = u - i, c = coefficients().data() + 4 i,
    // operator()(r) = ((c[3] a + c[2]) a + c[1]) a + c[0]; for r > r_max()
    // call operator() (the exact kernel, counted as a fallback).
    [[nodiscard]] std::span<const double> coefficients() const noexcept { return c_; }
    [[nodiscard]] double r_max() const noexcept { return r_max_; }
    [[nodiscard]] double r_scale() const noexcept { return r_scale_; }
    [[nodiscard]] int cells() const noexcept { return n_; }

   private:
    friend class Tabulated;
    [[gnu::noinline]] double exact(double r) const {
      shared_->fallbacks.fetch_add(1, std::memory_order_relaxed);
      return static_cast<double>(shared_->kernel(r, t_));
    }
    std::vector<double> c_;  // [i][m]
    std::shared_ptr<const Shared> shared_;
    double r_max_ = 0.0, r_scale_ = 0.0, t_ = 0.0;
    int n_ = 0;
  };

  // Tabulates `kernel` over 0 <= r <= r_max (l_c), 0 <= |t| <= t_max (t_c).
  Tabulated(K kernel, double r_max, double t_max, TableOptions opts = {})
      : opts_((opts.validate(), opts)) {
    detail::require(std::isfinite(r_max) && r_max > 0.0, "Tabulated r_max", r_max,
                    "a finite number > 0 (l_c)");
    detail::require(std::isfinite(t_max) && t_max >= 0.0, "Tabulated t_max", t_max,
                    "a finite number >= 0 (t_c)");
    nr_ = opts_.r_cells;
    nt_ = t_max > 0.0 ? opts_.t_cells : 1;  // t_max = 0: one cell, constant in t
    r_max_ = r_max;
    t_max_ = t_max;
    r_scale_ = static_cast<double>(nr_) * nr_ / r_max;
    t_scale_ = t_max > 0.0 ? static_cast<double>(nt_) * nt_ / t_max : 0.0;
    auto shared = std::make_shared<Shared>(std::move(kernel));
    build(*shared);
    shared_ = std::move(shared);
    c_ = shared_->coeff.data();
    measure_error();
  }

  // ---- Kernel interface ----

  [[nodiscard]] double operator()(double r, double t) const {
    r = std::abs(r);
    t = std::abs(t);
    if (!(r <= r_max_ && t <= t_max_)) [[unlikely]]
      return exact(r, t);
    return interpolate(r, t);
  }
  [[nodiscard]] double variance() const { return static_cast<double>(shared_->kernel.variance()); }

  // ---- fixed-lag slices ----

  [[nodiscard]] Slice time_slice(double t) const {
    Slice s;
    time_slice(t, s);
    return s;
  }
  // Refills `out` (reusing its storage: no allocation once sized). For
  // |t| > t_max the slice is built from exact kernel values (one fallback).
  void time_slice(double t, Slice& out) const {
    t = std::abs(t);
    out.shared_ = shared_;
    out.n_ = nr_;
    out.r_max_ = r_max_;
    out.r_scale_ = r_scale_;
    out.t_ = t;
    out.c_.resize(4 * static_cast<std::size_t>(nr_));
    if (t <= t_max_) {
      const double v = std::sqrt(t * t_scale_);
      const int j = std::min(static_cast<int>(v), nt_ - 1);
      const double b = v - j;
      for (int i = 0; i < nr_; ++i) {
        const Real* c = c_ + (static_cast<std::size_t>(i) * nt_ + j) * 16;
        for (int m = 0; m < 4; ++m)
          out.c_[4 * i + m] =
              ((double(c[12 + m]) * b + double(c[8 + m])) * b + double(c[4 + m])) * b +
              double(c[m]);
      }
      return;
    }
    shared_->fallbacks.fetch_add(1, std::memory_order_relaxed);
    const std::vector<double> rn = nodes(nr_, r_max_);
    std::vector<double> f(rn.size());
    const double ts[1] = {t};
    evaluate(shared_->kernel, rn, ts, f);
    for (int i = 0; i < nr_; ++i) {
      const double f0 = f[i + 2], f1 = f[i + 3];
      const double d0 = derivative(f, i + 2, 1), d1 = derivative(f, i + 3, 1);
      out.c_[4 * i] = f0;
      out.c_[4 * i + 1] = d0;
      out.c_[4 * i + 2] = -3.0 * f0 + 3.0 * f1 - 2.0 * d0 - d1;
      out.c_[4 * i + 3] = 2.0 * f0 - 2.0 * f1 + d0 + d1;
    }
  }

  // ---- the measured error and the fallbacks ----

  // Largest |table - kernel| over all check points (grid and random).
  [[nodiscard]] double max_error() const noexcept { return std::max(error_grid_, error_random_); }
  // ... on the doubled grid (nodes, edge midpoints, cell centres) only.
  [[nodiscard]] double max_error_grid() const noexcept { return error_grid_; }
  // ... at the random check points only (0 if there are none).
  [[nodiscard]] double max_error_random() const noexcept { return error_random_; }
  // Where the largest error was found (r in l_c, t in t_c).
  [[nodiscard]] std::pair<double, double> worst_point() const noexcept { return worst_; }
  // Lookups outside the table answered by the exact kernel, summed over all
  // copies of this table and its slices.
  [[nodiscard]] std::uint64_t fallbacks() const noexcept {
    return shared_->fallbacks.load(std::memory_order_relaxed);
  }

  // ---- the table ----

  [[nodiscard]] const K& kernel() const noexcept { return shared_->kernel; }
  [[nodiscard]] double r_max() const noexcept { return r_max_; }
  [[nodiscard]] double t_max() const noexcept { return t_max_; }
  [[nodiscard]] int r_cells() const noexcept { return nr_; }
  [[nodiscard]] int t_cells() const noexcept { return nt_; }
  [[nodiscard]] const TableOptions& options() const noexcept { return opts_; }
  [[nodiscard]] std::size_t memory_bytes() const noexcept {
    return shared_->coeff.size() * sizeof(Real);
  }

 private:
  // Lookup inside the table: two square roots, one cell of 16 coefficients,
  // R_m = sum_n c_mn b^n for the four m at once (the cell stores the columns
  // n contiguously), then sum_m R_m a^m. With AVX2 the columns are vector
  // registers (GCC/Clang vector extensions) instead of four scalar sums.
  [[nodiscard]] double interpolate(double r, double t) const noexcept {
    const double u = std::sqrt(r * r_scale_);
    const double v = std::sqrt(t * t_scale_);
    const int i = std::min(static_cast<int>(u), nr_ - 1);
    const int j = std::min(static_cast<int>(v), nt_ - 1);
    const double a = u - i, b = v - j;
    const Real* c = c_ + (static_cast<std::size_t>(i) * nt_ + j) * 16;
    const double a2 = a * a, b2 = b * b;
#if defined(__AVX2__) && (defined(__GNUC__) || defined(__clang__))
    using d4 = double __attribute__((vector_size(32)));
    d4 col[4];
    if constexpr (std::is_same_v<Real, double>) {
      std::memcpy(col, c, sizeof col);
    } else {
      using f16 = float __attribute__((vector_size(64)));
      using d16 = double __attribute__((vector_size(128)));
      f16 cf;
      std::memcpy(&cf, c, sizeof cf);
      const d16 cd = __builtin_convertvector(cf, d16);
      std::memcpy(col, &cd, sizeof col);
    }
    const d4 rm = (col[0] + col[1] * b) + b2 * (col[2] + col[3] * b);
    return (rm[0] + a * rm[1]) + a2 * (rm[2] + a * rm[3]);
#else
    double rm[4];
    for (int m = 0; m < 4; ++m)
      rm[m] =
          (double(c[m]) + double(c[4 + m]) * b) + b2 * (double(c[8 + m]) + double(c[12 + m]) * b);
    return (rm[0] + a * rm[1]) + a2 * (rm[2] + a * rm[3]);
#endif
  }

  [[gnu::noinline]] double exact(double r, double t) const {
    shared_->fallbacks.fetch_add(1, std::memory_order_relaxed);
    return static_cast<double>(shared_->kernel(r, t));
  }

  // Node coordinates x_max (i / n)^2 for i = -2 .. n + 2 (two ghosts each side).
  static std::vector<double> nodes(int n, double x_max) {
    std::vector<double> x(static_cast<std::size_t>(n) + 5);
    for (int i = -2; i <= n + 2; ++i) {
      const double u = static_cast<double>(i) / n;
      x[i + 2] = x_max * u * u;
    }
    return x;
  }

  // Fourth-order central difference (in index units) at position p of f with
  // the given stride.
  static double derivative(const std::vector<double>& f, std::size_t p, std::size_t stride) {
    return (f[p - 2 * stride] - 8.0 * f[p - stride] + 8.0 * f[p + stride] - f[p + 2 * stride]) /
           12.0;
  }

  // out[i * ts.size() + l] = k(rs[i], ts[l]) (evaluate_on_grid).
  static void evaluate(const K& k, std::span<const double> rs, std::span<const double> ts,
                       std::span<double> out) {
    evaluate_on_grid(k, rs, ts, out);
  }

  void build(Shared& s) {
    const std::vector<double> rn = nodes(nr_, r_max_), tn = nodes(nt_, t_max_);
    const std::size_t w = tn.size();  // row length of the node arrays
    std::vector<double> f(rn.size() * w);
    evaluate(s.kernel, rn, tn, f);
    // Derivatives at the nodes i in [0, n_r], j in [0, n_t] (index units);
    // fu also on the ghost columns, for the cross derivative.
    std::vector<double> fu(f.size(), 0.0), fv(f.size(), 0.0), fuv(f.size(), 0.0);
    for (std::size_t i = 2; i + 2 < rn.size(); ++i)
      for (std::size_t j = 0; j < w; ++j)
        fu[i * w + j] = derivative(f, i * w + j, w);
    for (std::size_t i = 2; i + 2 < rn.size(); ++i)
      for (std::size_t j = 2; j + 2 < w; ++j) {
        fv[i * w + j] = derivative(f, i * w + j, 1);
        fuv[i * w + j] = derivative(fu, i * w + j, 1);
      }
    // Hermite patch per cell: alpha = M G M^T with
    //   G = [[f00, f01, fv00, fv01], [f10, f11, fv10, fv11],
    //        [fu00, fu01, fuv00, fuv01], [fu10, fu11, fuv10, fuv11]],
    //   M = [[1, 0, 0, 0], [0, 0, 1, 0], [-3, 3, -2, -1], [2, -2, 1, 1]].
    static constexpr double m[4][4] = {{1, 0, 0, 0}, {0, 0, 1, 0}, {-3, 3, -2, -1}, {2, -2, 1, 1}};
    s.coeff.assign(static_cast<std::size_t>(nr_) * nt_ * 16, Real(0));
    for (int i = 0; i < nr_; ++i)
      for (int j = 0; j < nt_; ++j) {
        const std::size_t p00 = (i + 2) * w + (j + 2), p10 = p00 + w, p01 = p00 + 1,
                          p11 = p00 + w + 1;
        const double g[4][4] = {{f[p00], f[p01], fv[p00], fv[p01]},
                                {f[p10], f[p11], fv[p10], fv[p11]},
                                {fu[p00], fu[p01], fuv[p00], fuv[p01]},
                                {fu[p10], fu[p11], fuv[p10], fuv[p11]}};
        double mg[4][4] = {};
        for (int x = 0; x < 4; ++x)
          for (int y = 0; y < 4; ++y)
            for (int z = 0; z < 4; ++z)
              mg[x][y] += m[x][z] * g[z][y];
        Real* c = s.coeff.data() + (static_cast<std::size_t>(i) * nt_ + j) * 16;
        for (int x = 0; x < 4; ++x)
          for (int y = 0; y < 4; ++y) {
            double sum = 0.0;  // ((M G) M^T)[x][y]
            for (int z = 0; z < 4; ++z)
              sum += mg[x][z] * m[y][z];
            c[4 * y + x] = static_cast<Real>(sum);  // x: power of a, y: power of b
          }
      }
  }

  void measure_error() {
    // Doubled grid: u = i / (2 n_r), v = j / (2 n_t).
    std::vector<double> rc(2 * static_cast<std::size_t>(nr_) + 1);
    std::vector<double> tc(t_max_ > 0.0 ? 2 * static_cast<std::size_t>(nt_) + 1 : 1, 0.0);
    for (std::size_t i = 0; i < rc.size(); ++i) {
      const double u = static_cast<double>(i) / (2.0 * nr_);
      rc[i] = std::min(r_max_, r_max_ * u * u);
    }
    for (std::size_t j = 0; j < tc.size() && t_max_ > 0.0; ++j) {
      const double v = static_cast<double>(j) / (2.0 * nt_);
      tc[j] = std::min(t_max_, t_max_ * v * v);
    }
    std::vector<double> exact_values(rc.size() * tc.size());
    evaluate(shared_->kernel, rc, tc, exact_values);
    for (std::size_t i = 0; i < rc.size(); ++i)
      for (std::size_t j = 0; j < tc.size(); ++j) {
        const double e = std::abs(interpolate(rc[i], tc[j]) - exact_values[i * tc.size() + j]);
        if (!(e <= error_grid_)) {  // also records a NaN
          error_grid_ = e;
          worst_ = {rc[i], tc[j]};
        }
      }
    // Random points: even ones uniform in (r, t), odd ones uniform in (u, v).
    const CounterRng rng(opts_.seed, RngDomain::user);
    double worst_random = 0.0;
    std::pair<double, double> where{0.0, 0.0};
    for (int p = 0; p < opts_.random_checks; ++p) {
      const auto bits = rng.bits(static_cast<std::uint64_t>(p), 0x7ab1e);
      double x = detail::u01_closed_open(bits[0]), y = detail::u01_closed_open(bits[1]);
      if (p % 2 == 1) {
        x *= x;
        y *= y;
      }
      const double r = r_max_ * x, t = t_max_ * y;
      const double e = std::abs(interpolate(r, t) - static_cast<double>(shared_->kernel(r, t)));
      if (!(e <= worst_random)) {
        worst_random = e;
        where = {r, t};
      }
    }
    error_random_ = worst_random;
    if (!(error_random_ <= error_grid_))
      worst_ = where;
  }

  TableOptions opts_;
  std::shared_ptr<const Shared> shared_;
  const Real* c_ = nullptr;
  double r_max_ = 0.0, t_max_ = 0.0, r_scale_ = 0.0, t_scale_ = 0.0;
  int nr_ = 0, nt_ = 0;
  double error_grid_ = 0.0, error_random_ = 0.0;
  std::pair<double, double> worst_{0.0, 0.0};
};

}  // namespace soaring
