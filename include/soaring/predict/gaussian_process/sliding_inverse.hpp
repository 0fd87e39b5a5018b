#pragma once
// SlidingInverse: the inverse of the kernel matrix of GaussianProcess's
// sliding window (docs/gaussian_process.md), kept up to date in O(M^2) per
// sample while the samples come and go.
//
// The window holds at most M samples in slots 0 .. M - 1, filled in order and
// then reused oldest first. A is the symmetric M x M matrix of their kernel
// values with a constant diagonal (K(0,0) + nugget). push() takes the new
// sample's column of A and updates A^{-1} (docs/gaussian_process.md has the
// algebra):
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
// GpParams documents the thresholds the predictor uses.
//
// Allocation: push() allocates nothing, for M <= 128; above that Eigen's
// blocked LLT allocates its workspace during the (rare) refactorisations,
// and the LDLT fall-back (an indefinite A: a kernel that is not positive
// definite) always allocates. Storage: 3 M^2 doubles (A, A^{-1} and the
// factorisation's scratch) and five vectors of M.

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

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "soaring/core/errors.hpp"

namespace soaring {

namespace detail {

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

}  // namespace detail

class SlidingInverse {
 public:
  using Matrix = Eigen::MatrixXd;  // column-major: column j of A^{-1} is contiguous

  // When A^{-1} is recomputed from A instead of updated (the meaning of each
  // threshold: GpParams::refactor_every, min_pivot and max_residual).
  struct Guard {
    int refactor_every;   // >= 1: after this many updates
    double min_pivot;     // in (0, 1): the pivots of the updates
    double max_residual;  // in (0, 1): the probe residual after an update
  };

  SlidingInverse() = default;
  // An empty window of `capacity` slots whose A has `diagonal` on its
  // diagonal. Bad values throw soaring::invalid_argument.
  SlidingInverse(int capacity, double diagonal, const Guard& guard)
      : capacity_(capacity), diag_(diagonal), guard_(guard) {
    detail::require(capacity >= 1, "SlidingInverse capacity", capacity, "an integer >= 1");
    detail::require(std::isfinite(diagonal) && diagonal > 0.0, "SlidingInverse diagonal",
                    diagonal, "a finite number > 0");
    detail::require(guard.refactor_every >= 1, "SlidingInverse refactor_every",
                    guard.refactor_every, "an integer >= 1");
    detail::require(std::isfinite(guard.min_pivot) && guard.min_pivot > 0.0 &&
                        guard.min_pivot < 1.0,
                    "SlidingInverse min_pivot", guard.min_pivot, "a number in (0, 1)");
    detail::require(std::isfinite(guard.max_residual) && guard.max_residual > 0.0 &&
                        guard.max_residual < 1.0,
                    "SlidingInverse max_residual", guard.max_residual, "a number in (0, 1)");
    const auto m = static_cast<Eigen::Index>(capacity);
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

  // ---- the window ----

  // Active slots n, the capacity M, and the diagonal of A.
  [[nodiscard]] int size() const noexcept { return size_; }
  [[nodiscard]] int capacity() const noexcept { return capacity_; }
  [[nodiscard]] bool full() const noexcept { return size_ == capacity_; }
  [[nodiscard]] double diagonal() const noexcept { return diag_; }
  // The slot the next push() writes (size() while filling, then the oldest),
  // and the oldest slot (0 while filling).
  [[nodiscard]] int next_slot() const noexcept { return full() ? head_ : size_; }
  [[nodiscard]] int oldest_slot() const noexcept { return full() ? head_ : 0; }

  // The new column of A, to be filled before push(): entry i = A(i, j) of
  // the next slot j for the slots i < min(size() + 1, capacity()) (entry j
  // itself is set to diagonal() by push()). capacity() entries.
  [[nodiscard]] std::span<double> column() noexcept {
    return {col_.data(), static_cast<std::size_t>(capacity_)};
  }

  // Puts column() into row and column next_slot() of A and updates A^{-1}:
  // bordering while the window fills, the Woodbury update once it is full,
  // a refactorisation when one is scheduled or a guard rejects the update.
  // Returns true if A^{-1} was updated, false if it was refactorised.
  bool push() {
    const int m = capacity_;
    const bool was_full = full();
    const int j = was_full ? head_ : size_;  // slot that receives the sample
    const int n = was_full ? m : size_ + 1;  // active size afterwards
    // Slot j still holds the old (or no) sample: its entry is the diagonal.
    col_[j] = diag_;
    const bool scheduled = since_refactor_ + 1 >= guard_.refactor_every;
    bool updated = false;
    if (!scheduled)
      updated = was_full ? woodbury_update(j) : border_update(j);
    // Commit row/column j of A.
    for (int i = 0; i < n; ++i) {
      a_(i, j) = col_[i];
      a_(j, i) = col_[i];
    }
    if (was_full)
      head_ = (head_ + 1) % m;
    else
      ++size_;
    if (updated) {
      last_residual_ = probe_residual();
      updated = last_residual_ <= guard_.max_residual;
    }
    if (updated)
      ++since_refactor_;
    else
      refactor();  // scheduled, or the update was ill-conditioned
    return updated;
  }

  // Recomputes A^{-1} from the stored A (LLT; LDLT if A is not numerically
  // positive definite).
  void refactor() {
    const Eigen::Index n = size_;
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
  }

  // Empties the window (keeps the storage).
  void clear() noexcept {
    size_ = 0;
    head_ = 0;
    since_refactor_ = 0;
  }

  // ---- the matrices ----

  // A^{-1} and A over the active slots (size() x size()).
  [[nodiscard]] auto inverse() const { return inv_.topLeftCorner(size_, size_); }
  [[nodiscard]] auto matrix() const { return a_.topLeftCorner(size_, size_); }
  // Their storage, capacity() x capacity(): the leading size() x size()
  // block is the active one, the rest is stale.
  [[nodiscard]] const Matrix& inverse_storage() const noexcept { return inv_; }
  [[nodiscard]] const Matrix& matrix_storage() const noexcept { return a_; }

  // ---- diagnostics ----

  // Refactorisations so far (scheduled ones and guard ones).
  [[nodiscard]] std::uint64_t refactorizations() const noexcept { return refactorizations_; }
  // Probe residual ||A (A^{-1} v) - v|| / ||v|| after the last update or
  // refactorisation (see GpParams::max_residual).
  [[nodiscard]] double last_residual() const noexcept { return last_residual_; }
  [[nodiscard]] const Guard& guard() const noexcept { return guard_; }

 private:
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
    if (!(s > guard_.min_pivot * diag_))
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
    const Eigen::Index n = capacity_;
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
    const bool ok = std::isfinite(det) && det < 0.0 && -det >= guard_.min_pivot * scale;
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

  int capacity_ = 0;
  double diag_ = 1.0;
  Guard guard_{};
  int size_ = 0;
  int head_ = 0;  // oldest slot once full
  int since_refactor_ = 0;
  std::uint64_t refactorizations_ = 0;
  double last_residual_ = 0.0;
  Matrix a_, inv_, work_;
  Eigen::VectorXd col_, d_, p_, q_, probe_;
};

}  // namespace soaring
