#pragma once
// GaussianProcess<K>::TimeSlice and GaussianProcess<K>::LagCache, the
// predictor at one fixed prediction time and the kernel-table slices that
// many such predictors share (docs/gaussian_process.md); declared in
// gaussian_process/predictor.hpp, defined here.

#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <span>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/predict/gaussian_process/kernel_slices.hpp"
#include "soaring/predict/gaussian_process/predictor.hpp"

namespace soaring {

// Table slices by lag, shared by many TimeSlices. A slice of the kernel
// table at lag s depends on the kernel and s only, not on the samples, and
// a planner's prediction times and the sample times lie on one 0.5 s grid:
// the 20 slices of a decision at M = 50 need 69 distinct lags instead of
// 1000 per-sample slices (276 KB instead of 4 MB: they stay in L2).
// Use: at_time(t, slice, cache). The cache may be kept across observe()
// and across decisions (the lags recur); clear() it before it grows too
// large, which invalidates the TimeSlices built with it. Only the raw-slice
// path (Tabulated kernels) uses it; other kernels ignore it. Not
// thread-safe: one cache per planner.
template <class K>
class GaussianProcess<K>::LagCache {
 public:
  [[nodiscard]] std::size_t size() const noexcept { return used_; }
  void clear() noexcept { used_ = 0; }

 private:
  friend class GaussianProcess;
  using slice_type = typename detail::gp_slice_type<K>::type;
  template <class Kern>
  const slice_type* find_or_make(const Kern& kernel, double lag) {
    for (std::size_t i = 0; i < used_; ++i)
      if (lags_[i] == lag) return &slices_[i];
    if (used_ == slices_.size()) {
      slices_.emplace_back();  // a deque: earlier entries stay in place
      lags_.push_back(0.0);
    }
    lags_[used_] = lag;
    if constexpr (requires(slice_type& sl) { kernel.time_slice(lag, sl); })
      kernel.time_slice(lag, slices_[used_]);
    else
      slices_[used_] = kernel.time_slice(lag);
    return &slices_[used_++];
  }
  std::deque<slice_type> slices_;
  std::vector<double> lags_;
  std::size_t used_ = 0;
};

// The predictor frozen at one prediction time t*: for every sample i the
// kernel K(r, t* - t_i) is precomputed as a function of r alone, so a
// prediction costs one distance and one 1-D lookup per sample.
//   - Tabulated kernels (anything with time_slice(t) and t_max()): sample i
//     gets the table's own fixed-lag slice time_slice(|t* - t_i|), one cubic
//     in u = sqrt(r / r_max) per r-cell. The slice uses the same cell and
//     the same weight b along t as the 2-D lookup, so s_i(r) equals
//     K(r, |t* - t_i|) of the table to rounding (|dK| <= ~1e-16; the test
//     checks <= 1e-14), and predict(x) equals GaussianProcess::predict(t*, x)
//     within sum_i |alpha_i| * 1e-14. Samples whose lag is beyond the
//     table's t_max call the kernel (its exact fall-back), like the parent.
//   - any other Kernel: the lags |t* - t_i| are stored and k(r, lag) is
//     called; the arithmetic is the parent's, so the results are the same.
// The positions and alpha of the window are copied (SoA, padded with
// alpha = 0 to a multiple of 8), so predict() is a snapshot of the
// posterior mean at construction; variance() reads the parent's A^{-1}
// and the kernel, so the parent must outlive the slice.
// Invalidation: observe(), clear() and refactor() change the posterior and
// make the slice stale (valid() turns false; variance() asserts validity in
// debug builds, predict() keeps returning the old snapshot). Rebuild it
// with at_time() - at_time(t, slice) reuses its storage (no allocation once
// sized for the window, except the table slices' first fill).
// Threads: all const members are safe to call concurrently; predict() and
// variance() allocate nothing. Construction at M = 50 with a 128-cell
// table: M slices of 4 x 128 doubles (~200 KB).
template <class K>
class GaussianProcess<K>::TimeSlice {
 public:
  using slice_type = typename detail::gp_slice_type<K>::type;
  static constexpr bool tabulated = detail::gp_sliceable_kernel<K>;
  static constexpr bool raw = tabulated && detail::gp_raw_slice<slice_type>;

  TimeSlice() = default;

  // Posterior mean at (t*, x): three components, one pass over the samples.
  [[nodiscard]] Vec3 predict(const Vec3& x) const {
    const int n = n_;
    const double* a0 = soa_.data() + 3 * padded_;
    const double* a1 = a0 + padded_;
    const double* a2 = a1 + padded_;
    return weighted_sums(
        n, [&](int i0, int len, double* k) { kernel_chunk(x, i0, len, k); }, a0, a1, a2);
  }

  // Posterior variance of each component at (t*, x), as
  // GaussianProcess::variance(t*, x). Needs a valid() slice.
  [[nodiscard]] double variance(const Vec3& x) const {
    assert(valid() && "GaussianProcess::TimeSlice used after observe()/clear()/refactor()");
    if (n_ == 0)
      return gp_ ? gp_->prior_variance() : 0.0;
    std::array<double, GpParams::max_memory_samples> kbuf;
    kernel_vector(x, std::span<double>(kbuf.data(), static_cast<std::size_t>(n_)));
    return gp_->variance_from(kbuf.data());
  }

  // k*_i = K(|x - x_i|, |t* - t_i|) for the slots i < min(size(), out.size())
  // (slot order as GaussianProcess::kernel_vector).
  void kernel_vector(const Vec3& x, std::span<double> out) const {
    const int n = std::min<int>(n_, static_cast<int>(out.size()));
    for (int i0 = 0; i0 < n; i0 += chunk)
      kernel_chunk(x, i0, std::min(chunk, n - i0), &out[i0]);
  }

  // The prediction time t*, the samples held, and how many of them use a
  // table slice (the others call the kernel: generic kernels, lags > t_max).
  [[nodiscard]] double time() const noexcept { return t_; }
  [[nodiscard]] int size() const noexcept { return n_; }
  [[nodiscard]] int sliced() const noexcept {
    int c = 0;
    for (int i = 0; i < n_; ++i)
      c += use_slice_[i] ? 1 : 0;
    return c;
  }
  // False once the parent has changed (observe, clear, refactor) or for a
  // default-constructed slice.
  [[nodiscard]] bool valid() const noexcept {
    return gp_ != nullptr && gp_->generation_ == generation_;
  }

 private:
  friend class GaussianProcess;

  void assign(const GaussianProcess& gp, double t, LagCache* cache = nullptr) {
    if (!std::isfinite(t))
      detail::throw_invalid("GaussianProcess::at_time t_star", t, "a finite number");
    const int n = gp.size();
    const int padded = (n + 7) & ~7;
    gp_ = &gp;
    generation_ = gp.generation_;
    t_ = t;
    n_ = n;
    padded_ = padded;
    const auto p = static_cast<std::size_t>(padded);
    soa_.assign(7 * p, 0.0);
    double* px = soa_.data();
    double* py = px + p;
    double* pz = py + p;
    double* a0 = pz + p;
    double* a1 = a0 + p;
    double* a2 = a1 + p;
    double* lag = a2 + p;
    for (int i = 0; i < n; ++i) {
      px[i] = gp.px_[i];
      py[i] = gp.py_[i];
      pz[i] = gp.pz_[i];
      a0[i] = gp.alpha_[0][i];
      a1[i] = gp.alpha_[1][i];
      a2[i] = gp.alpha_[2][i];
      lag[i] = std::abs(t - gp.t_[i]);  // as kernel_chunk: |t - t_i|
    }
    use_slice_.assign(static_cast<std::size_t>(n), 0);
    unsliced_ = n;
    if constexpr (raw) {
      if (cache != nullptr) {
        assign_cached(gp, *cache);
        return;
      }
    }
    if constexpr (tabulated) {
      const double t_max = static_cast<double>(gp.kernel_.t_max());
      if (slices_.size() < static_cast<std::size_t>(n))
        slices_.resize(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) {
        if (!(lag[i] <= t_max))
          continue;  // the table would fall back to the kernel: so do we
        use_slice_[i] = 1;
        --unsliced_;
        if constexpr (requires(slice_type& s) { gp.kernel_.time_slice(lag[i], s); })
          gp.kernel_.time_slice(lag[i], slices_[i]);  // reuses the slice's storage
        else
          slices_[i] = gp.kernel_.time_slice(lag[i]);
      }
    }
    if constexpr (raw) {
      // One table: every slice has the same r-grid; samples without a
      // slice point at zeros (their value is replaced by the kernel's).
      base_.assign(static_cast<std::size_t>(n), nullptr);
      cells_ = 1;
      for (int i = 0; i < n; ++i)
        if (use_slice_[i]) {
          const slice_type& sl = slices_[i];
          r_max_ = static_cast<double>(sl.r_max());
          r_scale_ = static_cast<double>(sl.r_scale());
          cells_ = static_cast<int>(sl.cells());
        }
      if (unsliced_ > 0)
        zeros_.assign(4 * static_cast<std::size_t>(cells_), 0.0);
      for (int i = 0; i < n; ++i)
        base_[i] = use_slice_[i] ? slices_[i].coefficients().data() : zeros_.data();
      if (unsliced_ == n)
        r_max_ = -1.0;  // every lookup takes the kernel path
    }
  }

  // The raw-slice setup with the slices taken from (or added to) a cache.
  void assign_cached(const GaussianProcess& gp, LagCache& cache) {
    const int n = n_;
    const double t_max = static_cast<double>(gp.kernel_.t_max());
    const double* lag = soa_.data() + 6 * static_cast<std::size_t>(padded_);
    base_.assign(static_cast<std::size_t>(n), nullptr);
    cells_ = 1;
    const slice_type* any = nullptr;
    for (int i = 0; i < n; ++i) {
      if (!(lag[i] <= t_max)) continue;
      use_slice_[i] = 1;
      --unsliced_;
      const slice_type* sl = cache.find_or_make(gp.kernel_, lag[i]);
      base_[i] = sl->coefficients().data();
      any = sl;
    }
    if (any != nullptr) {
      r_max_ = static_cast<double>(any->r_max());
      r_scale_ = static_cast<double>(any->r_scale());
      cells_ = static_cast<int>(any->cells());
    }
    if (unsliced_ > 0) zeros_.assign(4 * static_cast<std::size_t>(cells_), 0.0);
    for (int i = 0; i < n; ++i)
      if (!use_slice_[i]) base_[i] = zeros_.data();
    if (unsliced_ == n) r_max_ = -1.0;  // every lookup takes the kernel path
  }

  // out[i] = K(|x - x_{i0+i}|, lag_{i0+i}) for i < len <= chunk.
  void kernel_chunk(const Vec3& x, int i0, int len, double* out) const {
    const auto p = static_cast<std::size_t>(padded_);
    const double* xs = soa_.data() + i0;
    const double* ys = xs + p;
    const double* zs = ys + p;
    // The distances as GaussianProcess::kernel_chunk computes them
    // (gp_norm2: bit-identical), and zeros up to whole 8-lane blocks for
    // the vector code below.
    const int lenp = (len + 7) & ~7;
    alignas(64) std::array<double, chunk> r;
    for (int i = 0; i < len; ++i) {
      const double dx = x.x - xs[i], dy = x.y - ys[i], dz = x.z - zs[i];
      r[i] = detail::gp_norm2(dx, dy, dz);
    }
    // Eigen's vectorised sqrt is not correctly rounded (it refines an
    // approximate reciprocal square root) and its tail is scalar: the same
    // length as the parent's keeps the same lanes on each path.
    Eigen::Map<Eigen::ArrayXd> rm(r.data(), len);
    rm = rm.sqrt();
    for (int i = len; i < lenp; ++i) r[i] = 0.0;
    const double* lag = soa_.data() + 6 * p + i0;
    const K& kernel = gp_->kernel_;
    if constexpr (raw) {
      // u = sqrt(r / r_max) n_r, the cell and the cubic, as Slice::operator()
      // (to the rounding of Eigen's sqrt); the clamp before the conversion keeps the index
      // in range for any r (also NaN), those lookups are redone below.
      alignas(64) std::array<double, chunk> u;
      const double rs = r_scale_, rmax = r_max_, last = static_cast<double>(cells_ - 1);
      int far = 0;
      for (int i = 0; i < len; ++i) far |= !(r[i] <= rmax) ? 1 : 0;
      for (int i = 0; i < lenp; ++i) u[i] = r[i] * rs;
      Eigen::Map<Eigen::ArrayXd> um(u.data(), len);
      um = um.sqrt();
      // Cell offsets and local coordinates in 8-lane vectors (written
      // out: with the default -ftrapping-math GCC does not vectorise the
      // clamp's comparison); then per sample four scalar loads from its
      // own slice (no hardware gather) and the cubic.
      alignas(64) std::array<int, chunk> off;
      detail::gp_cells(u.data(), off.data(), lenp, last);
      const double* const* base = base_.data() + i0;
      for (int i = 0; i < len; ++i) {
        const double a = u[i];
        const double* c = base[i] + off[i];
        out[i] = ((c[3] * a + c[2]) * a + c[1]) * a + c[0];
      }
      if (far || unsliced_ > 0) [[unlikely]] {
        const unsigned char* use = use_slice_.data() + i0;
        for (int i = 0; i < len; ++i)
          if (!use[i] || !(r[i] <= rmax))
            out[i] = static_cast<double>(kernel(r[i], lag[i]));
      }
    } else if constexpr (tabulated) {
      const slice_type* s = slices_.data() + i0;
      const unsigned char* use = use_slice_.data() + i0;
      for (int i = 0; i < len; ++i)
        out[i] = use[i] ? static_cast<double>(s[i](r[i]))
                        : static_cast<double>(kernel(r[i], lag[i]));
    } else {
      for (int i = 0; i < len; ++i)
        out[i] = static_cast<double>(kernel(r[i], lag[i]));
    }
  }

  const GaussianProcess* gp_ = nullptr;
  std::uint64_t generation_ = 0;
  double t_ = 0.0;
  int n_ = 0;
  int padded_ = 0;
  std::vector<double> soa_;  // x | y | z | alpha_0 | alpha_1 | alpha_2 | lag, padded_ each
  std::vector<unsigned char> use_slice_;
  int unsliced_ = 0;                // samples without a slice
  std::vector<slice_type> slices_;  // empty for generic kernels
  // Raw-slice path: per-sample cubics and the (shared) r-grid of the table.
  std::vector<const double*> base_;
  std::vector<double> zeros_;
  double r_max_ = -1.0, r_scale_ = 0.0;
  int cells_ = 1;
};

}  // namespace soaring
