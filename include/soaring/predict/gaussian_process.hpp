#pragma once
// Partial-information predictor (docs/gaussian_process.md): Gaussian-process regression
// on a sliding window of the glider's last M wind measurements.
//
// Model. Each wind component is an independent zero-mean Gaussian process
// with covariance sigma^2 K(r, t) (docs/kernels.md; K(0,0) = 1, sigma^2 = variance()).
// With samples (t_i, x_i, w_i), i < n <= M, and
//   A_ij = K(|x_i - x_j|, |t_i - t_j|) + nugget delta_ij,
// the posterior mean at (t*, x*) is k*^T A^{-1} W (W: n x 3, one matrix shared
// by the three components) and the posterior variance per component is
//   sigma^2 (K(0,0) - k*^T A^{-1} k*),   k*_i = K(|x* - x_i|, |t* - t_i|).
//
// Updates (docs/gaussian_process.md has the algebra):
//   - while the window fills, A^{-1} grows by bordering (block inversion with
//     the Schur complement of the new sample), O(n^2);
//   - once full, the new sample replaces the OLDEST one (ring slot j), A
//     changes in row and column j only, and A^{-1} follows by the symmetric
//     rank-2 Woodbury update with U = [e_j | d], d = new column - old column
//     (d_j halved), C = [[0, 1], [1, 0]], using the 2x2 inverse
//     (C^{-1} + U^T A^{-1} U)^{-1} that the printed formula omits, O(M^2);
//   - drift guard: A itself is stored, and A^{-1} is recomputed from scratch
//     (Eigen LLT, LDLT as fall-back) every `refactor_every` updates, whenever
//     the 2x2 system (or the bordering pivot) is ill-conditioned, and whenever
//     the residual ||A A^{-1} v - v|| of a fixed probe v exceeds
//     `max_residual` after an update (explicit-inverse updates amplify old
//     rounding by up to cond(A), so this a-posteriori check is what keeps
//     smooth, ill-conditioned windows accurate).
// alpha = A^{-1} W is recomputed after every update, with one step of
// iterative refinement against the stored A (three passes over M x M
// matrices, O(M^2)): the mean is then as accurate as a fresh solve even while
// A^{-1} carries update drift. predict() is O(M): n kernel evaluations and
// three dot products.
//
// Positions are unwrapped: no periodic images of the box are added. The
// window spans at most M * 0.5 s of flight (~250 m at M = 50) inside a 500 m
// box, so the nearest image of any sample is >= 250 m from a query near the
// glider, where K(r, 0) < 0.011 (K = 0.0108 at 200 m, docs/kernels.md) - below the
// kernel's own model error. Feed the positions the glider actually flew (not
// reduced modulo the box).
//
// Units: everything is non-dimensional (times in t_c, positions in l_c, winds
// in v_c; docs/model.md#units-and-scales), matching the kernel's arguments.
//
// Thread safety and allocation: const member functions touch no mutable
// state, so any number of threads may call predict()/variance() at once
// (while no thread calls observe()); the kernel's operator() must be safe to
// call concurrently too (it is const). Scratch lives in fixed-size stack
// buffers (the memory is capped at GpParams::max_memory), so predictions
// allocate nothing. observe() allocates nothing once the window is full, for
// M <= 128 (checked with EIGEN_RUNTIME_NO_MALLOC); above that Eigen's blocked
// LLT allocates its workspace during the (rare) refactorisations, and the
// LDLT fall-back (an indefinite A: a kernel that is not positive definite)
// always allocates.

// GCC 12 reports false -W(maybe-)uninitialized warnings inside its own
// AVX-512 intrinsics when Eigen is compiled with -march=native (GCC bug
// 105593). The diagnostic state that counts is the one where <immintrin.h> is
// first included, so this only helps when Eigen is first included here.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#pragma GCC diagnostic ignored "-Wuninitialized"
#endif
#include <Eigen/Cholesky>
#include <Eigen/Core>
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <cstdint>
#include <deque>
#include <limits>
#include <span>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/kernel/concepts.hpp"
#include "soaring/predict/planning.hpp"

namespace soaring {

namespace detail {
// For i < n (a multiple of 8): c = int(u_i < last ? u_i : last) (NaN takes
// `last`), off_i = 4 c, u_i -= c; eight lanes at a time (GCC/Clang vector
// dx^2 + dy^2 + dz^2 with one rounding pattern wherever it is inlined and
// however the loop around it is vectorised (explicit FMAs where the target
// has them, plain operations otherwise), so that the predictor and its
// fixed-time slices compute bit-identical distances.
inline double gp_norm2(double dx, double dy, double dz) noexcept {
#if defined(__FMA__)
  return std::fma(dz, dz, std::fma(dy, dy, dx * dx));
#else
  return dx * dx + dy * dy + dz * dz;
#endif
}

// extensions: one AVX-512 register, or narrower ones on other targets).
inline void gp_cells(double* u, int* off, int n, double last) noexcept {
  using d8 = double __attribute__((vector_size(64)));
  using l8 = long long __attribute__((vector_size(64)));
  using i8 = int __attribute__((vector_size(32)));
  const d8 lv = {last, last, last, last, last, last, last, last};
  for (int i = 0; i < n; i += 8) {
    d8 ui;
    std::memcpy(&ui, u + i, sizeof ui);
    const l8 below = ui < lv;  // all ones where u < last (false for NaN)
    const d8 uc = reinterpret_cast<d8>((reinterpret_cast<l8>(ui) & below) |
                                       (reinterpret_cast<l8>(lv) & ~below));
    const i8 cell = __builtin_convertvector(uc, i8);
    const i8 o = cell * 4;
    const d8 frac = ui - __builtin_convertvector(cell, d8);
    std::memcpy(off + i, &o, sizeof o);
    std::memcpy(u + i, &frac, sizeof frac);
  }
}


// y = B x for the leading n x n block of a column-major B with leading
// dimension ld: column axpys (vectorise without reassociating sums, so the
// result is the same on every run).
inline void gp_gemv(const double* b, std::ptrdiff_t ld, std::ptrdiff_t n, const double* x,
                    double* y) noexcept {
  for (std::ptrdiff_t i = 0; i < n; ++i)
    y[i] = 0.0;
  for (std::ptrdiff_t j = 0; j < n; ++j) {
    const double xj = x[j];
    const double* c = b + j * ld;
    for (std::ptrdiff_t i = 0; i < n; ++i)
      y[i] += c[i] * xj;
  }
}

// Dot product with four partial sums added in a fixed order.
inline double gp_dot(const double* a, const double* b, std::ptrdiff_t n) noexcept {
  double s[4] = {0.0, 0.0, 0.0, 0.0};
  std::ptrdiff_t i = 0;
  for (; i + 4 <= n; i += 4)
    for (int l = 0; l < 4; ++l)
      s[l] += a[i + l] * b[i + l];
  for (; i < n; ++i)
    s[0] += a[i] * b[i];
  return (s[0] + s[1]) + (s[2] + s[3]);
}

// Kernels with fixed-lag 1-D slices (Tabulated<K>): k.time_slice(t) returns a
// callable s with s(r) == K(r, t) to rounding, and k.t_max() bounds the lags
// the table covers (beyond it the kernel itself is exact, the slice is not).
template <class K>
concept gp_sliceable_kernel = requires(const K k, double t) {
  { k.time_slice(t)(t) } -> std::convertible_to<double>;
  { k.t_max() } -> std::convertible_to<double>;
};

// Slices that expose their cubics (Tabulated<K>::Slice): evaluated with SIMD
// over the samples instead of one operator() call per sample.
template <class S>
concept gp_raw_slice = requires(const S s) {
  { s.coefficients().data() } -> std::convertible_to<const double*>;
  { s.r_max() } -> std::convertible_to<double>;
  { s.r_scale() } -> std::convertible_to<double>;
  { s.cells() } -> std::convertible_to<int>;
};

template <class K>
struct gp_slice_type {
  struct type {};  // generic kernels: no slices
};
template <gp_sliceable_kernel K>
struct gp_slice_type<K> {
  using type = std::remove_cvref_t<decltype(std::declval<const K&>().time_slice(0.0))>;
};

}  // namespace detail

// Runtime parameters of GaussianProcess (non-dimensional; docs/gaussian_process.md).
struct GpParams {
  // Largest window the predictor accepts: bounds the stack scratch of
  // variance() (8 * max_memory bytes) and the 3 M^2 doubles of storage
  // (A, A^{-1}, factorisation scratch: 400 MB at M = 4096).
  static constexpr int max_memory = 4096;

  // M: samples kept (memory t_m = M * sample interval; the study uses
  // M in {4, 10, 20, 30, 40, 50} with 0.5 s sampling). 1 <= M <= 4096.
  int memory = 50;
  // Added to the diagonal of A, relative to K(0,0) = 1. The sensors are exact
  // in the model, so this is a regulariser, not measurement noise: it keeps A
  // positive definite when samples nearly repeat (a slow glider, a circling
  // path, a very smooth kernel) and bounds cond(A) <= 1 + M / nugget. 1e-6 of
  // sigma^2 is a noise of 1e-3 sigma (1 mm/s at sigma = 1 m/s): it moves the
  // mean at an observed point by ~1e-6 relative to the wind, invisible to the
  // planner, while keeping cond(A) <= 5e7 at M = 50, so A^{-1} is accurate to
  // ~1e-8 in double precision. 0 < nugget <= 1.
  double nugget = 1e-6;
  // R: A^{-1} is recomputed from scratch (LLT) after every R updates, so the
  // rounding of the O(M^2) updates cannot accumulate without bound. At
  // M = 50 one LLT inverse costs about as much as five Woodbury slides
  // (docs/benchmarks.md), so R = 200 adds a few percent to the updates.
  // 1 <= R (use a huge R to disable periodic refactorisation).
  int refactor_every = 200;
  // Conditioning threshold of the update pivots: the Woodbury update is
  // replaced by a refactorisation when |det S| < min_pivot (|S11 S22| + S12^2)
  // for the 2x2 system S (cancellation would lose more than -log10(min_pivot)
  // digits of det S, and the update would carry that error into A^{-1}), and
  // the bordering update when its Schur complement s < min_pivot (K(0,0) +
  // nugget). 0 < min_pivot < 1.
  double min_pivot = 1e-9;
  // A-posteriori drift guard: after each O(M^2) update the residual
  // ||A (A^{-1} v) - v|| / ||v|| of a fixed probe vector v (an estimate of
  // ||I - A A^{-1}||, which bounds the relative error of A^{-1}) is checked,
  // and A^{-1} is refactorised when it exceeds max_residual. Updating an
  // explicit inverse amplifies earlier rounding by up to cond(A), so for
  // smooth kernels (cond(A) ~ M / nugget) single updates can go wrong while
  // the 2x2 system looks harmless. 0 < max_residual < 1.
  double max_residual = 1e-9;

  void validate() const {
    detail::require(memory >= 1 && memory <= max_memory, "GpParams.memory", memory,
                    "an integer in [1, " + detail::to_text(max_memory) + "]");
    detail::require(std::isfinite(nugget) && nugget > 0.0 && nugget <= 1.0, "GpParams.nugget",
                    nugget, "a number in (0, 1] (relative to K(0,0) = 1)");
    detail::require(refactor_every >= 1, "GpParams.refactor_every", refactor_every,
                    "an integer >= 1");
    detail::require(std::isfinite(min_pivot) && min_pivot > 0.0 && min_pivot < 1.0,
                    "GpParams.min_pivot", min_pivot, "a number in (0, 1)");
    detail::require(std::isfinite(max_residual) && max_residual > 0.0 && max_residual < 1.0,
                    "GpParams.max_residual", max_residual, "a number in (0, 1)");
  }
};

// One stored measurement (non-dimensional).
struct GpSample {
  double t = 0.0;
  Vec3 x{};
  Vec3 w{};
};

template <class K>
class GaussianProcess {
  static_assert(Kernel<K>,
                "GaussianProcess<K>: K must model soaring::Kernel: for const K k, k(r, t) -> "
                "double (normalised, K(0,0) = 1) and k.variance() -> double");

 public:
  using kernel_type = K;
  using Matrix = Eigen::MatrixXd;  // column-major: column j of A^{-1} is contiguous

  explicit GaussianProcess(K kernel, const GpParams& params = {})
      : kernel_(std::move(kernel)), params_((params.validate(), params)) {
    sigma2_ = static_cast<double>(kernel_.variance());
    detail::require(std::isfinite(sigma2_) && sigma2_ > 0.0, "GaussianProcess kernel.variance()",
                    sigma2_, "a finite number > 0");
    k00_ = static_cast<double>(kernel_(0.0, 0.0));
    // The mean does not care about the normalisation, but variance() and the
    // meaning of the nugget do (a normalised kernel: K(0,0) = 1).
    detail::require(std::abs(k00_ - 1.0) <= 1e-6, "GaussianProcess kernel(0, 0)", k00_,
                    "1 within 1e-6 (a normalised correlation)");
    diag_ = k00_ + params_.nugget;
    const auto m = static_cast<Eigen::Index>(params_.memory);
    const auto mm = static_cast<std::size_t>(params_.memory);
    t_.assign(mm, 0.0);
    px_.assign(mm, 0.0);
    py_.assign(mm, 0.0);
    pz_.assign(mm, 0.0);
    // alpha is padded to a multiple of 8 (zeros) for predict()'s 8-lane sums.
    const std::size_t padded = (mm + 7) / 8 * 8;
    for (int c = 0; c < 3; ++c) {
      w_[c].assign(mm, 0.0);
      alpha_[c].assign(padded, 0.0);
    }
    for (auto& r : res_)
      r.assign(mm, 0.0);
    a_ = Matrix::Zero(m, m);
    inv_ = Matrix::Zero(m, m);
    work_ = Matrix::Zero(m, m);
    col_ = Eigen::VectorXd::Zero(m);
    d_ = Eigen::VectorXd::Zero(m);
    p_ = Eigen::VectorXd::Zero(m);
    q_ = Eigen::VectorXd::Zero(m);
    // Probe: a fixed, irrational-looking pattern in (-1, 1) (Weyl sequence of
    // the golden ratio), reproducible, and - unlike a +-1 pattern - never
    // exactly orthogonal to a structured direction such as e_i - e_j (the
    // null direction of a repeated sample).
    probe_ = Eigen::VectorXd::Zero(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      const double u = static_cast<double>(i + 1) * 0.6180339887498949;
      probe_[i] = 2.0 * (u - std::floor(u)) - 1.0;
    }
  }

  // ---- Predictor interface ----

  // Adds a measurement: wind w at position x and time t. Fills the window,
  // then replaces the oldest sample. Non-finite input throws
  // soaring::invalid_argument and leaves the predictor unchanged.
  void observe(double t, const Vec3& x, const Vec3& w) {
    // Checked before any message is built: detail::require would construct
    // its strings (and allocate) on every call.
    if (!std::isfinite(t))
      detail::throw_invalid("GaussianProcess::observe t", t, "a finite number");
    if (!is_finite(x))
      detail::throw_invalid("GaussianProcess::observe x", text(x), "finite components");
    if (!is_finite(w))
      detail::throw_invalid("GaussianProcess::observe w", text(w), "finite components");
    const int m = params_.memory;
    const bool full = size_ == m;
    const int j = full ? head_ : size_;  // slot that receives the sample
    const int n = full ? m : size_ + 1;  // active size afterwards
    // New column of A first (the kernel may throw: nothing is modified yet).
    // Slot j still holds the old (or no) sample: its entry is the diagonal.
    for (int i0 = 0; i0 < n; i0 += chunk)
      kernel_chunk(t, x, i0, std::min(chunk, n - i0), col_.data() + i0);
    col_[j] = diag_;
    const bool scheduled = since_refactor_ + 1 >= params_.refactor_every;
    bool updated = false;
    if (!scheduled)
      updated = full ? woodbury_update(j) : border_update(j);
    // Commit: store the sample, row/column j of A.
    t_[j] = t;
    px_[j] = x.x;
    py_[j] = x.y;
    pz_[j] = x.z;
    w_[0][j] = w.x;
    w_[1][j] = w.y;
    w_[2][j] = w.z;
    for (int i = 0; i < n; ++i) {
      a_(i, j) = col_[i];
      a_(j, i) = col_[i];
    }
    if (full)
      head_ = (head_ + 1) % m;
    else
      ++size_;
    ++updates_;
    ++generation_;
    if (updated) {
      last_residual_ = probe_residual();
      updated = last_residual_ <= params_.max_residual;
    }
    if (updated) {
      ++since_refactor_;
      update_alpha();
    } else {
      refactor();  // scheduled, or the update was ill-conditioned
    }
  }

  // Posterior mean of the three wind components at (t, x): O(size()).
  // Per chunk of samples: k*_i (kernel_chunk), then the three dot products
  // with alpha, each kept as eight partial sums (vectorisable, and added in a
  // fixed order, so the result is the same on every run and thread).
  [[nodiscard]] Vec3 predict(double t, const Vec3& x) const noexcept(nothrow_kernel) {
    const int n = size_;
    const double* a0 = alpha_[0].data();
    const double* a1 = alpha_[1].data();
    const double* a2 = alpha_[2].data();
    return weighted_sums(
        n, [&](int i0, int len, double* k) { kernel_chunk(t, x, i0, len, k); }, a0, a1, a2);
  }

  // Posterior variance of each wind component at (t, x), in v_c^2:
  // sigma^2 (K(0,0) - k*^T A^{-1} k*), clamped at 0 against rounding. This is
  // the variance of the wind itself (the nugget is a regulariser, not sensor
  // noise, so it is not added back). O(size()^2).
  [[nodiscard]] double variance(double t, const Vec3& x) const noexcept(nothrow_kernel) {
    const int n = size_;
    if (n == 0)
      return sigma2_ * k00_;
    // k* in a stack buffer (32 KB at most).
    std::array<double, GpParams::max_memory> kbuf;
    kernel_vector(t, x, std::span<double>(kbuf.data(), static_cast<std::size_t>(n)));
    return variance_from(kbuf.data());
  }

  // Batch mean: out[i] = predict(t[i], x[i]).
  void predict(std::span<const double> t, std::span<const Vec3> x, std::span<Vec3> out) const {
    if (x.size() != t.size())
      detail::throw_invalid("GaussianProcess::predict x.size()", x.size(),
                            "equal to t.size() = " + detail::to_text(t.size()));
    if (out.size() != t.size())
      detail::throw_invalid("GaussianProcess::predict out.size()", out.size(),
                            "equal to t.size() = " + detail::to_text(t.size()));
    for (std::size_t i = 0; i < t.size(); ++i)
      out[i] = predict(t[i], x[i]);
  }

  // ---- fixed-time fast path (at_time) ----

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
  class LagCache {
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

  class TimeSlice {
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
      std::array<double, GpParams::max_memory> kbuf;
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
      const int n = gp.size_;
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

  // The predictor at the fixed time t_star (see TimeSlice): for repeated
  // predictions at a few known times. Non-finite t_star throws
  // soaring::invalid_argument. The second form refills `out`.
  [[nodiscard]] TimeSlice at_time(double t_star) const {
    TimeSlice s;
    s.assign(*this, t_star);
    return s;
  }
  void at_time(double t_star, TimeSlice& out) const { out.assign(*this, t_star); }
  // The same with the table slices shared through `cache` (see LagCache).
  void at_time(double t_star, TimeSlice& out, LagCache& cache) const {
    out.assign(*this, t_star, &cache);
  }

  // ---- planning interface (predict/planning.hpp) ----

  // One TimeSlice per planned time, their table slices shared per lag by a
  // LagCache that lives in the plan: a planner's times and the sample times
  // lie on one grid, so the lags recur from decision to decision and the
  // cache stays small; it is emptied when it holds more than max_plan_lags
  // (irregular sample times), which only bounds its memory.
  using Plan = SlicePlan<TimeSlice, LagCache>;
  static constexpr std::size_t max_plan_lags = 2048;
  void plan(std::span<const double> times, Plan& out) const {
    if (out.shared().size() > max_plan_lags) out.shared().clear();
    out.resize(times.size());
    for (std::size_t k = 0; k < times.size(); ++k) at_time(times[k], out.slot(k), out.shared());
  }

  // ---- window and diagnostics ----

  // Samples held (n) and the window length M.
  [[nodiscard]] int size() const noexcept { return size_; }
  [[nodiscard]] int capacity() const noexcept { return params_.memory; }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  // Sample in slot i < size(): row/column i of inverse(). Slots are filled in
  // order, then reused oldest first; oldest_slot() is the next one replaced.
  [[nodiscard]] GpSample sample(int i) const {
    if (i < 0 || i >= size_)
      detail::throw_invalid("GaussianProcess::sample i", i,
                            "an integer in [0, size() = " + detail::to_text(size_) + ")");
    const auto s = static_cast<std::size_t>(i);
    return {t_[s], {px_[s], py_[s], pz_[s]}, {w_[0][s], w_[1][s], w_[2][s]}};
  }
  [[nodiscard]] int oldest_slot() const noexcept { return size_ == params_.memory ? head_ : 0; }

  // A^{-1} and A over the active slots (size() x size()), for tests.
  [[nodiscard]] auto inverse() const { return inv_.topLeftCorner(size_, size_); }
  [[nodiscard]] auto covariance() const { return a_.topLeftCorner(size_, size_); }
  // k*_i = K(|x - x_i|, |t - t_i|) for the slots i < min(size(), out.size()).
  void kernel_vector(double t, const Vec3& x, std::span<double> out) const
      noexcept(nothrow_kernel) {
    const int n = std::min<int>(size_, static_cast<int>(out.size()));
    for (int i0 = 0; i0 < n; i0 += chunk)
      kernel_chunk(t, x, i0, std::min(chunk, n - i0), &out[i0]);
  }
  // alpha = A^{-1} W, component c (size() entries).
  [[nodiscard]] std::span<const double> weights(int c) const noexcept {
    return {alpha_[c].data(), static_cast<std::size_t>(size_)};
  }

  // Refactorisations so far (scheduled ones and drift-guard ones), and
  // observe() calls so far.
  [[nodiscard]] std::uint64_t refactorizations() const noexcept { return refactorizations_; }
  [[nodiscard]] std::uint64_t updates() const noexcept { return updates_; }
  // Probe residual ||A (A^{-1} v) - v|| / ||v|| after the last update or
  // refactorisation (see GpParams::max_residual).
  [[nodiscard]] double last_residual() const noexcept { return last_residual_; }

  [[nodiscard]] const K& kernel() const noexcept { return kernel_; }
  [[nodiscard]] const GpParams& params() const noexcept { return params_; }
  // Prior variance sigma^2 K(0,0) of one component (v_c^2).
  [[nodiscard]] double prior_variance() const noexcept { return sigma2_ * k00_; }

  // Empties the window (keeps the storage).
  void clear() noexcept {
    size_ = 0;
    head_ = 0;
    since_refactor_ = 0;
    ++generation_;
    update_alpha();
  }

  // Recomputes A^{-1} and alpha from the stored A (LLT; LDLT if A is not
  // numerically positive definite).
  void refactor() {
    const Eigen::Index n = size_;
    ++generation_;
    ++refactorizations_;
    since_refactor_ = 0;
    if (n == 0)
      return;
    Eigen::Ref<Matrix> l = work_.topLeftCorner(n, n);
    l = a_.topLeftCorner(n, n);
    Eigen::Ref<Matrix> b = inv_.topLeftCorner(n, n);
    b.setIdentity();
    const Eigen::LLT<Eigen::Ref<Matrix>> llt(l);  // in place: no allocation
    if (llt.info() == Eigen::Success) {
      llt.solveInPlace(b);
    } else {
      const Eigen::LDLT<Matrix> ldlt(a_.topLeftCorner(n, n));
      ldlt.solveInPlace(b);
    }
    for (Eigen::Index c = 0; c < n; ++c)
      for (Eigen::Index r = c + 1; r < n; ++r) {
        const double s = 0.5 * (b(r, c) + b(c, r));
        b(r, c) = s;
        b(c, r) = s;
      }
    last_residual_ = probe_residual();
    update_alpha();
  }

 private:
  static constexpr int chunk = 64;  // samples per pass of predict() (a multiple of 8)
  static constexpr bool nothrow_kernel = noexcept(std::declval<const K&>()(0.0, 0.0));

  // out[i] = K(|x - x_{i0+i}|, |t - t_{i0+i}|) for i < len <= chunk: the
  // geometry first (distances through Eigen's vectorised sqrt; std::sqrt
  // cannot vectorise because of errno), then the kernel in a tight loop.
  void kernel_chunk(double t, const Vec3& x, int i0, int len, double* out) const
      noexcept(nothrow_kernel) {
    const double* ts = t_.data() + i0;
    const double* xs = px_.data() + i0;
    const double* ys = py_.data() + i0;
    const double* zs = pz_.data() + i0;
    alignas(64) std::array<double, chunk> r, dt;
    for (int i = 0; i < len; ++i) {
      const double dx = x.x - xs[i], dy = x.y - ys[i], dz = x.z - zs[i];
      r[i] = detail::gp_norm2(dx, dy, dz);
      dt[i] = std::abs(t - ts[i]);
    }
    Eigen::Map<Eigen::ArrayXd> rm(r.data(), len);
    rm = rm.sqrt();
    for (int i = 0; i < len; ++i)
      out[i] = static_cast<double>(kernel_(r[i], dt[i]));
  }

  // sigma^2 (K(0,0) - k^T A^{-1} k), clamped at 0, for a k* of size() entries
  // (variance() and TimeSlice::variance): y = A^{-1} k* by blocks of 64 rows
  // (column axpys, vectorised), each block dotted with k* at once.
  [[nodiscard]] double variance_from(const double* kbuf) const noexcept {
    const int n = size_;
    const std::ptrdiff_t ld = inv_.outerStride();
    double quad = 0.0;
    for (int r0 = 0; r0 < n; r0 += chunk) {
      const int len = std::min(chunk, n - r0);
      alignas(64) std::array<double, chunk> y{};
      for (int j = 0; j < n; ++j) {
        const double kj = kbuf[j];
        const double* c = inv_.data() + j * ld + r0;
        for (int i = 0; i < len; ++i)
          y[i] += c[i] * kj;
      }
      quad += detail::gp_dot(y.data(), kbuf + r0, len);
    }
    const double v = k00_ - quad;
    return v > 0.0 ? sigma2_ * v : 0.0;
  }

  // Fixed-order sum of eight partial sums.
  // sum_i k_i alpha_{c,i} for the three components, the kernel values
  // produced chunk by chunk by fill(i0, len, k); alpha is zero-padded to a
  // multiple of 8, and eight lanes per component are added in a fixed order.
  template <class Fill>
  static Vec3 weighted_sums(int n, Fill&& fill, const double* a0, const double* a1,
                            const double* a2) {
    double s0[8] = {}, s1[8] = {}, s2[8] = {};
    alignas(64) std::array<double, chunk> k;
    for (int i0 = 0; i0 < n; i0 += chunk) {
      const int len = std::min(chunk, n - i0);
      fill(i0, len, k.data());
      const int padded = (len + 7) & ~7;  // pad with k = 0
      for (int i = len; i < padded; ++i)
        k[i] = 0.0;
      for (int i = 0; i < padded; i += 8)
        for (int l = 0; l < 8; ++l) {
          const double ki = k[i + l];
          s0[l] += ki * a0[i0 + i + l];
          s1[l] += ki * a1[i0 + i + l];
          s2[l] += ki * a2[i0 + i + l];
        }
    }
    return {sum8(s0), sum8(s1), sum8(s2)};
  }

  static double sum8(const double (&s)[8]) noexcept {
    return ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]));
  }

  // "(x, y, z)" for error messages (appends only: GCC 12 -O3 warns falsely
  // about "literal" + std::string).
  static std::string text(const Vec3& v) {
    std::string s = "(";
    s += detail::to_text(v.x);
    s += ", ";
    s += detail::to_text(v.y);
    s += ", ";
    s += detail::to_text(v.z);
    s += ")";
    return s;
  }

  // Bordering: A_{n+1} = [[A, b], [b^T, c]], s = c - b^T A^{-1} b,
  // A_{n+1}^{-1} = [[A^{-1} + u u^T / s, -u / s], [-u^T / s, 1 / s]], u = A^{-1} b.
  // Slot j == size_. Returns false (leaving inv_ alone) if s is too small.
  bool border_update(int j) {
    const Eigen::Index n = j;
    if (n == 0) {
      inv_(0, 0) = 1.0 / diag_;
      return true;
    }
    double* u = p_.data();
    detail::gp_gemv(inv_.data(), inv_.outerStride(), n, col_.data(), u);
    const double s = diag_ - detail::gp_dot(col_.data(), u, n);
    if (!(s > params_.min_pivot * diag_))
      return false;
    const double inv_s = 1.0 / s;
    for (Eigen::Index c = 0; c < n; ++c) {
      const double f = u[c] * inv_s;
      double* bc = inv_.data() + c * inv_.outerStride();
      for (Eigen::Index r = 0; r < n; ++r)
        bc[r] += u[r] * f;
      inv_(n, c) = -f;
      inv_(c, n) = -f;
    }
    inv_(n, n) = inv_s;
    return true;
  }

  // Rank-2 Woodbury update for slot j of a full window (B = A^{-1}):
  //   A' = A + U C U^T,  U = [e_j | d],  C = [[0, 1], [1, 0]] (C^{-1} = C),
  //   d = new column - old column with d_j halved,
  //   A'^{-1} = B - [p q] S^{-1} [p q]^T,  p = B e_j,  q = B d,
  //   S = C^{-1} + U^T B U = [[p_j, 1 + q_j], [1 + q_j, d^T q]].
  // det S = -s_new / s_old < 0 (ratio of the Schur complements of slot j).
  // Returns false (leaving inv_ alone) if S is ill-conditioned.
  bool woodbury_update(int j) {
    const Eigen::Index n = params_.memory;
    double* d = d_.data();  // kept apart from col_: (c - a) + a != c in rounding
    for (Eigen::Index i = 0; i < n; ++i)
      d[i] = col_[i] - a_(i, j);
    d[j] *= 0.5;
    p_.head(n) = inv_.col(j).head(n);
    detail::gp_gemv(inv_.data(), inv_.outerStride(), n, d, q_.data());
    const double s11 = p_[j];
    const double s12 = 1.0 + q_[j];
    const double s22 = detail::gp_dot(d, q_.data(), n);
    const double det = s11 * s22 - s12 * s12;
    const double scale = std::abs(s11 * s22) + s12 * s12;
    const bool ok = std::isfinite(det) && det < 0.0 && -det >= params_.min_pivot * scale;
    if (ok) {
      // B -= p (g11 p + g12 q)^T + q (g12 p + g22 q)^T with G = S^{-1}.
      const double g11 = s22 / det, g12 = -s12 / det, g22 = s11 / det;
      for (Eigen::Index c = 0; c < n; ++c) {
        const double uc = g11 * p_[c] + g12 * q_[c];
        const double vc = g12 * p_[c] + g22 * q_[c];
        double* bc = inv_.data() + c * inv_.outerStride();
        const double* pp = p_.data();
        const double* qq = q_.data();
        for (Eigen::Index r = 0; r < n; ++r)
          bc[r] -= pp[r] * uc + qq[r] * vc;
      }
    }
    return ok;
  }

  // ||A (A^{-1} v) - v|| / ||v|| for the probe v over the active slots.
  double probe_residual() {
    const Eigen::Index n = size_;
    double* y = p_.data();
    double* z = q_.data();
    const double* v = probe_.data();
    detail::gp_gemv(inv_.data(), inv_.outerStride(), n, v, y);
    detail::gp_gemv(a_.data(), a_.outerStride(), n, y, z);
    for (Eigen::Index i = 0; i < n; ++i)
      z[i] -= v[i];
    const double r = std::sqrt(detail::gp_dot(z, z, n) / detail::gp_dot(v, v, n));
    return std::isfinite(r) ? r : std::numeric_limits<double>::infinity();
  }

  // y_c = M x_c for the three components in one pass over the leading n x n
  // block of the column-major M (column axpys: vectorised, fixed order).
  static void gemv3(const Matrix& m, Eigen::Index n, const double* const (&x)[3],
                    double* const (&y)[3]) noexcept {
    for (int c = 0; c < 3; ++c)
      for (Eigen::Index i = 0; i < n; ++i)
        y[c][i] = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      const double x0 = x[0][j], x1 = x[1][j], x2 = x[2][j];
      const double* col = m.data() + j * m.outerStride();
      for (Eigen::Index i = 0; i < n; ++i) {
        y[0][i] += col[i] * x0;
        y[1][i] += col[i] * x1;
        y[2][i] += col[i] * x2;
      }
    }
  }

  // alpha = A^{-1} W with one step of iterative refinement,
  //   alpha <- alpha + A^{-1} (W - A alpha),
  // which uses the stored A: if A^{-1} carries a relative error delta (the
  // drift of the updates, bounded by the residual guard), alpha's error drops
  // from ~delta to ~delta^2 cond(A), so the mean is as accurate as a fresh
  // solve between refactorisations. Three passes over M x M matrices.
  void update_alpha() noexcept {
    const Eigen::Index n = size_;
    // Zero everything, also the padding predict() reads beyond size().
    for (int c = 0; c < 3; ++c)
      std::fill(alpha_[c].begin(), alpha_[c].end(), 0.0);
    const double* const w[3] = {w_[0].data(), w_[1].data(), w_[2].data()};
    double* const alpha[3] = {alpha_[0].data(), alpha_[1].data(), alpha_[2].data()};
    double* const r[3] = {res_[0].data(), res_[1].data(), res_[2].data()};
    double* const dr[3] = {res_[3].data(), res_[4].data(), res_[5].data()};
    gemv3(inv_, n, w, alpha);
    const double* const calpha[3] = {alpha[0], alpha[1], alpha[2]};
    gemv3(a_, n, calpha, r);
    for (int c = 0; c < 3; ++c)
      for (Eigen::Index i = 0; i < n; ++i)
        r[c][i] = w[c][i] - r[c][i];
    const double* const cr[3] = {r[0], r[1], r[2]};
    gemv3(inv_, n, cr, dr);
    for (int c = 0; c < 3; ++c)
      for (Eigen::Index i = 0; i < n; ++i)
        alpha[c][i] += dr[c][i];
  }

  K kernel_;
  GpParams params_;
  double sigma2_ = 1.0;
  double k00_ = 1.0;
  double diag_ = 1.0;
  int size_ = 0;
  int head_ = 0;  // oldest slot once full
  int since_refactor_ = 0;
  std::uint64_t refactorizations_ = 0;
  std::uint64_t updates_ = 0;
  std::uint64_t generation_ = 0;  // changes with every observe(), clear(), refactor()
  double last_residual_ = 0.0;
  // Samples as contiguous arrays (SoA) and alpha per component.
  std::vector<double> t_, px_, py_, pz_;
  std::array<std::vector<double>, 3> w_, alpha_;
  std::array<std::vector<double>, 6> res_;  // scratch of update_alpha()
  Matrix a_, inv_, work_;
  Eigen::VectorXd col_, d_, p_, q_, probe_;
};

}  // namespace soaring
