#pragma once
// GaussianProcess, the partial-information predictor (docs/gaussian_process.md):
// Gaussian-process regression on a sliding window of the glider's last M wind
// measurements, with its runtime parameters (GpParams) and samples (GpSample).
//
// Model. Each wind component is an independent zero-mean Gaussian process
// with covariance sigma^2 K(r, t) (docs/kernels.md; K(0,0) = 1, sigma^2 = variance()).
// With samples (t_i, x_i, w_i), i < n <= M, and
//   A_ij = K(|x_i - x_j|, |t_i - t_j|) + nugget delta_ij,
// the posterior mean at (t*, x*) is k*^T A^{-1} W (W: n x 3, one matrix shared
// by the three components) and the posterior variance per component is
//   sigma^2 (K(0,0) - k*^T A^{-1} k*),   k*_i = K(|x* - x_i|, |t* - t_i|).
//
// Updates: A^{-1} is a SlidingInverse (gaussian_process/sliding_inverse.hpp:
// bordering while the window fills, then the rank-2 Woodbury update when a
// sample replaces the oldest one, and the drift guards).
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
// buffers (the window is capped at GpParams::max_memory_samples), so predictions
// allocate nothing. observe() allocates nothing once the window is full, for
// M <= 128 (checked with EIGEN_RUNTIME_NO_MALLOC); above that Eigen's blocked
// LLT allocates its workspace during the (rare) refactorisations, and the
// LDLT fall-back (an indefinite A: a kernel that is not positive definite)
// always allocates.

#include "soaring/predict/gaussian_process/sliding_inverse.hpp"  // first: includes Eigen

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "soaring/core/errors.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/kernel/concepts.hpp"
#include "soaring/predict/gaussian_process/kernel_slices.hpp"
#include "soaring/predict/planning.hpp"

namespace soaring {

// Runtime parameters of GaussianProcess (non-dimensional; docs/gaussian_process.md).
struct GpParams {
  // Largest window the predictor accepts: bounds the stack scratch of
  // variance() (8 * max_memory_samples bytes) and the 3 M^2 doubles of storage
  // (A, A^{-1}, factorisation scratch: 400 MB at M = 4096).
  static constexpr int max_memory_samples = 4096;

  // M: samples kept (memory t_m = M * sample interval; the study uses
  // M in {4, 10, 20, 30, 40, 50} with 0.5 s sampling). 1 <= M <= 4096.
  int memory_samples = 50;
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
    detail::require(memory_samples >= 1 && memory_samples <= max_memory_samples,
                    "GpParams.memory_samples", memory_samples,
                    "an integer in [1, " + detail::to_text(max_memory_samples) + "]");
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
  using Matrix = SlidingInverse::Matrix;  // column-major: column j of A^{-1} is contiguous

  explicit GaussianProcess(K kernel, const GpParams& params = {})
      : kernel_(std::move(kernel)), params_((params.validate(), params)) {
    // A kernel with its own checks (an aggregate such as
    // SquaredExponentialKernel cannot check itself on construction).
    if constexpr (requires(const K& k) { k.validate(); }) kernel_.validate();
    sigma2_ = static_cast<double>(kernel_.variance());
    detail::require(std::isfinite(sigma2_) && sigma2_ > 0.0, "GaussianProcess kernel.variance()",
                    sigma2_, "a finite number > 0");
    k00_ = static_cast<double>(kernel_(0.0, 0.0));
    // The mean does not care about the normalisation, but variance() and the
    // meaning of the nugget do (a normalised kernel: K(0,0) = 1).
    detail::require(std::abs(k00_ - 1.0) <= 1e-6, "GaussianProcess kernel(0, 0)", k00_,
                    "1 within 1e-6 (a normalised correlation)");
    const auto mm = static_cast<std::size_t>(params_.memory_samples);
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
    window_ = SlidingInverse(params_.memory_samples, k00_ + params_.nugget,
                             {params_.refactor_every, params_.min_pivot, params_.max_residual});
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
    const int j = window_.next_slot();  // slot that receives the sample
    const int n = std::min(window_.size() + 1, window_.capacity());  // active size afterwards
    // New column of A first (the kernel may throw: nothing is modified yet).
    // Slot j still holds the old (or no) sample: the window puts the
    // diagonal there.
    double* col = window_.column().data();
    for (int i0 = 0; i0 < n; i0 += chunk)
      kernel_chunk(t, x, i0, std::min(chunk, n - i0), col + i0);
    // Commit: store the sample, then row/column j of A and A^{-1}.
    t_[j] = t;
    px_[j] = x.x;
    py_[j] = x.y;
    pz_[j] = x.z;
    w_[0][j] = w.x;
    w_[1][j] = w.y;
    w_[2][j] = w.z;
    const bool updated = window_.push();  // false: refactorised
    ++updates_;
    ++generation_;
    if (!updated)
      ++generation_;  // as refactor()
    update_alpha();
  }

  // Posterior mean of the three wind components at (t, x): O(size()).
  // Per chunk of samples: k*_i (kernel_chunk), then the three dot products
  // with alpha, each kept as eight partial sums (vectorisable, and added in a
  // fixed order, so the result is the same on every run and thread).
  [[nodiscard]] Vec3 predict(double t, const Vec3& x) const noexcept(nothrow_kernel) {
    const int n = window_.size();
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
    const int n = window_.size();
    if (n == 0)
      return sigma2_ * k00_;
    // k* in a stack buffer (32 KB at most).
    std::array<double, GpParams::max_memory_samples> kbuf;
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

  // The predictor frozen at one prediction time t* (TimeSlice), and table
  // slices by lag shared by many of them (LagCache); both are defined in
  // gaussian_process/time_slice.hpp.
  class LagCache;
  class TimeSlice;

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
  [[nodiscard]] int size() const noexcept { return window_.size(); }
  [[nodiscard]] int capacity() const noexcept { return params_.memory_samples; }
  [[nodiscard]] bool empty() const noexcept { return window_.size() == 0; }
  // Sample in slot i < size(): row/column i of inverse(). Slots are filled in
  // order, then reused oldest first; oldest_slot() is the next one replaced.
  [[nodiscard]] GpSample sample(int i) const {
    if (i < 0 || i >= window_.size())
      detail::throw_invalid("GaussianProcess::sample i", i,
                            "an integer in [0, size() = " + detail::to_text(size()) + ")");
    const auto s = static_cast<std::size_t>(i);
    return {t_[s], {px_[s], py_[s], pz_[s]}, {w_[0][s], w_[1][s], w_[2][s]}};
  }
  [[nodiscard]] int oldest_slot() const noexcept { return window_.oldest_slot(); }

  // A^{-1} and A over the active slots (size() x size()), for tests, and the
  // window that keeps them.
  [[nodiscard]] auto inverse() const { return window_.inverse(); }
  [[nodiscard]] auto covariance() const { return window_.matrix(); }
  [[nodiscard]] const SlidingInverse& window() const noexcept { return window_; }

  // k*_i = K(|x - x_i|, |t - t_i|) for the slots i < min(size(), out.size()).
  void kernel_vector(double t, const Vec3& x, std::span<double> out) const
      noexcept(nothrow_kernel) {
    const int n = std::min<int>(window_.size(), static_cast<int>(out.size()));
    for (int i0 = 0; i0 < n; i0 += chunk)
      kernel_chunk(t, x, i0, std::min(chunk, n - i0), &out[i0]);
  }
  // alpha = A^{-1} W, component c (size() entries).
  [[nodiscard]] std::span<const double> weights(int c) const noexcept {
    return {alpha_[c].data(), static_cast<std::size_t>(window_.size())};
  }

  // Refactorisations so far (scheduled ones and drift-guard ones), and
  // observe() calls so far.
  [[nodiscard]] std::uint64_t refactorizations() const noexcept {
    return window_.refactorizations();
  }
  [[nodiscard]] std::uint64_t updates() const noexcept { return updates_; }
  // Probe residual ||A (A^{-1} v) - v|| / ||v|| after the last update or
  // refactorisation (see GpParams::max_residual).
  [[nodiscard]] double last_residual() const noexcept { return window_.last_residual(); }

  [[nodiscard]] const K& kernel() const noexcept { return kernel_; }
  [[nodiscard]] const GpParams& params() const noexcept { return params_; }
  // Prior variance sigma^2 K(0,0) of one component (v_c^2).
  [[nodiscard]] double prior_variance() const noexcept { return sigma2_ * k00_; }

  // Empties the window (keeps the storage).
  void clear() noexcept {
    window_.clear();
    ++generation_;
    update_alpha();
  }

  // Recomputes A^{-1} and alpha from the stored A (LLT; LDLT if A is not
  // numerically positive definite).
  void refactor() {
    ++generation_;
    window_.refactor();
    if (window_.size() > 0)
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
    const int n = window_.size();
    const Matrix& inv = window_.inverse_storage();
    const std::ptrdiff_t ld = inv.outerStride();
    double quad = 0.0;
    for (int r0 = 0; r0 < n; r0 += chunk) {
      const int len = std::min(chunk, n - r0);
      alignas(64) std::array<double, chunk> y{};
      for (int j = 0; j < n; ++j) {
        const double kj = kbuf[j];
        const double* c = inv.data() + j * ld + r0;
        for (int i = 0; i < len; ++i)
          y[i] += c[i] * kj;
      }
      quad += detail::gp_dot(y.data(), kbuf + r0, len);
    }
    const double v = k00_ - quad;
    return v > 0.0 ? sigma2_ * v : 0.0;
  }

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

  // Fixed-order sum of eight partial sums.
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
    const Eigen::Index n = window_.size();
    // Zero everything, also the padding predict() reads beyond size().
    for (int c = 0; c < 3; ++c)
      std::fill(alpha_[c].begin(), alpha_[c].end(), 0.0);
    const double* const w[3] = {w_[0].data(), w_[1].data(), w_[2].data()};
    double* const alpha[3] = {alpha_[0].data(), alpha_[1].data(), alpha_[2].data()};
    double* const r[3] = {res_[0].data(), res_[1].data(), res_[2].data()};
    double* const dr[3] = {res_[3].data(), res_[4].data(), res_[5].data()};
    gemv3(window_.inverse_storage(), n, w, alpha);
    const double* const calpha[3] = {alpha[0], alpha[1], alpha[2]};
    gemv3(window_.matrix_storage(), n, calpha, r);
    for (int c = 0; c < 3; ++c)
      for (Eigen::Index i = 0; i < n; ++i)
        r[c][i] = w[c][i] - r[c][i];
    const double* const cr[3] = {r[0], r[1], r[2]};
    gemv3(window_.inverse_storage(), n, cr, dr);
    for (int c = 0; c < 3; ++c)
      for (Eigen::Index i = 0; i < n; ++i)
        alpha[c][i] += dr[c][i];
  }

  K kernel_;
  GpParams params_;
  double sigma2_ = 1.0;
  double k00_ = 1.0;
  std::uint64_t updates_ = 0;
  std::uint64_t generation_ = 0;  // changes with every observe(), clear(), refactor()
  // Samples as contiguous arrays (SoA) and alpha per component.
  std::vector<double> t_, px_, py_, pz_;
  std::array<std::vector<double>, 3> w_, alpha_;
  std::array<std::vector<double>, 6> res_;  // scratch of update_alpha()
  SlidingInverse window_;  // A and A^{-1} over the same slots
};

}  // namespace soaring