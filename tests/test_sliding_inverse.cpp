// SlidingInverse on its own (predict/gaussian_process/sliding_inverse.hpp):
// hundreds of bordering and Woodbury updates of A^{-1} against a fresh Eigen
// factorisation of the same matrix, which the test builds from its own copy
// of the samples (not from the window's stored A); and the guards that
// replace an update by a refactorisation.

// First, so that Eigen (and <immintrin.h>) is first included under the
// header's suppression of GCC 12's false AVX-512 warnings (see the header).
#include "soaring/predict/gaussian_process/sliding_inverse.hpp"

#include <doctest/doctest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include "soaring/core/random.hpp"
#include "soaring/core/vec.hpp"
#include "soaring/kernel/kolmogorov.hpp"
#include "soaring/kernel/squared_exponential.hpp"
#include "soaring/kernel/tabulated.hpp"
#include "soaring/wind/params.hpp"

using namespace soaring;

namespace {

constexpr double unit_roundoff = 0x1p-53;  // u: half the distance from 1 to the next double

// Guards that never refactorise a well-conditioned window on their own: no
// periodic refactorisation, GaussianProcess's default pivot and residual
// thresholds.
constexpr SlidingInverse::Guard updates_only{1 << 30, 1e-9, 1e-9};

// Samples (t_i, x_i) along a glide with random turns (one sample per 0.5 t_c,
// `step` apart), pushed into a SlidingInverse as GaussianProcess::observe
// pushes them: slots filled in order, then the oldest replaced, the new
// column of A from the kernel. The test keeps its own copy of A (`truth`,
// the columns it handed over, in the same slots) and tracks the largest
// condition number of A since the last refactorisation.
template <class K>
struct Window {
  K kernel;
  double diagonal;  // K(0,0) + nugget, as GaussianProcess
  SlidingInverse inverse;
  std::vector<double> t;
  std::vector<Vec3> x;
  CounterRng rng;
  double step;
  Vec3 position{};
  double heading = 0.0;
  double time = 0.0;
  Eigen::MatrixXd truth;
  std::uint64_t pushes = 0;
  std::uint64_t since_refactor = 0;  // updates since the last refactorisation
  double max_condition = 1.0;        // of A over those updates

  Window(K k, int memory_samples, double step_length, const SlidingInverse::Guard& guard,
         std::uint64_t seed, double nugget = 1e-6)
      : kernel(std::move(k)),
        diagonal(static_cast<double>(kernel(0.0, 0.0)) + nugget),
        inverse(memory_samples, diagonal, guard),
        t(static_cast<std::size_t>(memory_samples), 0.0),
        x(static_cast<std::size_t>(memory_samples)),
        rng(seed, RngDomain::user),
        step(step_length),
        truth(Eigen::MatrixXd::Zero(memory_samples, memory_samples)) {}

  // Pushes the next sample of the path (or the sample (ts, xs)); entry
  // `perturbed` of the new column, if >= 0, is put off by `delta`.
  bool push(double ts, const Vec3& xs, int perturbed = -1, double delta = 0.0) {
    const int j = inverse.next_slot();
    const int n = std::min(inverse.size() + 1, inverse.capacity());
    t[static_cast<std::size_t>(j)] = ts;
    x[static_cast<std::size_t>(j)] = xs;
    const std::span<double> col = inverse.column();
    for (int i = 0; i < n; ++i) {
      const auto si = static_cast<std::size_t>(i);
      col[si] = i == j ? diagonal
                       : static_cast<double>(kernel(norm(x[si] - xs), std::abs(t[si] - ts)));
      truth(i, j) = col[si];
      truth(j, i) = col[si];
    }
    if (perturbed >= 0)
      col[static_cast<std::size_t>(perturbed)] += delta;
    const bool updated = inverse.push();
    ++pushes;
    const double kappa = condition(matrix());
    since_refactor = updated ? since_refactor + 1 : 0;
    max_condition = updated ? std::max(max_condition, kappa) : kappa;
    return updated;
  }
  bool push_next() {
    const bool updated = push(time, position);
    position += Vec3{std::cos(heading), std::sin(heading), -0.1} * step;
    time += 0.5;
    heading += 0.3 * rng.normal(pushes, 1);
    return updated;
  }

  // A over the active slots, as handed to the window.
  [[nodiscard]] Eigen::MatrixXd matrix() const {
    const int n = inverse.size();
    return truth.topLeftCorner(n, n);
  }

  static double condition(const Eigen::MatrixXd& a) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(a, Eigen::EigenvaluesOnly);
    return eigen.eigenvalues().maxCoeff() / eigen.eigenvalues().minCoeff();
  }
};

// The window's A^{-1} against a fresh LLT inverse of `a`.
//
// Tolerance, from the condition number kappa = cond_2(A) (u the unit
// roundoff, n <= M the window size): every entry an update or the fresh
// inverse computes is a sum of ~n products, accurate to gamma_n ~ n u
// relative, and the conditioning of the A being inverted amplifies that to
// ~n kappa u in A^{-1}. The fresh inverse carries one such error; each of the
// k O(M^2) updates since the last refactorisation adds one, and nothing damps
// the earlier ones. Together, to first order: (k + 1) n max kappa u, the
// maximum over the windows since the last refactorisation. Measured on the
// paths below (400 slides, M = 2 .. 100, with and without FMA): at most 0.21
// of it (M = 5; 0.5 at M = 1, where the two differ by one ulp).
struct Comparison {
  double error = 0.0;      // ||B - A^{-1}||_F / ||A^{-1}||_F
  double tolerance = 0.0;  // (k + 1) n max kappa u
};
template <class K>
Comparison compare(const Window<K>& w, const Eigen::MatrixXd& a) {
  const auto n = a.rows();
  const Eigen::LLT<Eigen::MatrixXd> llt(a);
  REQUIRE(llt.info() == Eigen::Success);
  const Eigen::MatrixXd fresh = llt.solve(Eigen::MatrixXd::Identity(n, n));
  Comparison c;
  c.error = (Eigen::MatrixXd(w.inverse.inverse()) - fresh).norm() / fresh.norm();
  const double kappa = std::max(w.max_condition, Window<K>::condition(a));
  c.tolerance = static_cast<double>(w.since_refactor + 1) * static_cast<double>(n) * kappa *
                unit_roundoff;
  return c;
}

// 400 slides of windows of M = 1 .. 100 samples: the stored A is the one
// handed over, bit for bit; A^{-1} equals the fresh inverse within the
// tolerance; and every update was accepted (refactorizations() == 0: a
// wrong update would fail the residual guard, and the refactorisation would
// hide it from the comparison).
template <class K>
void slide_and_compare(const K& kernel, double step) {
  for (const int memory_samples : {1, 2, 5, 20, 50, 100}) {
    CAPTURE(memory_samples);
    Window<K> w(kernel, memory_samples, step, updates_only, 7);
    int rejected = 0;
    double worst = 0.0, worst_share = 0.0;
    constexpr int slides = 400;
    for (int s = 0; s < memory_samples + slides; ++s) {
      rejected += w.push_next() ? 0 : 1;
      if (s < memory_samples - 1 || (s - memory_samples + 1) % 25 != 0)
        continue;
      const Eigen::MatrixXd a = w.matrix();
      CHECK(Eigen::MatrixXd(w.inverse.matrix()) == a);
      const Comparison c = compare(w, a);
      CHECK(c.error <= c.tolerance);
      worst = std::max(worst, c.error);
      worst_share = std::max(worst_share, c.error / c.tolerance);
    }
    MESSAGE("M = " << memory_samples << ": max relative |A^-1 - fresh| = " << worst << " ("
                   << worst_share << " of the tolerance), max kappa = " << w.max_condition);
    CHECK(w.inverse.size() == memory_samples);
    CHECK(rejected == 0);
    CHECK(w.inverse.refactorizations() == 0);
    CHECK(w.inverse.last_residual() <= updates_only.max_residual);
  }
}

}  // namespace

TEST_CASE("SlidingInverse: after 400 slides A^{-1} equals a fresh factorisation of A") {
  SUBCASE("squared exponential, samples one length apart (kappa <= 60)") {
    slide_and_compare(SquaredExponentialKernel{1.0, 20.0, 1.0}, 1.0);
  }
  SUBCASE("Tabulated<KolmogorovKernel>, samples 0.5 l_c apart (kappa <= 2.3e3)") {
    const WindParams wp;  // N = 64, tau_c = 32 s
    slide_and_compare(Tabulated<KolmogorovKernel>(KolmogorovKernel(wp), 60.0, 40.0), 0.5);
  }
}

TEST_CASE("SlidingInverse: the comparison detects a perturbed column") {
  // Slide 101 hands the window a column with one entry off by 1e-6: the
  // window inverts what it was given, which is no longer the true A, and the
  // comparison against the true A sees the difference.
  const SquaredExponentialKernel kernel{1.0, 20.0, 1.0};
  constexpr int memory_samples = 20;
  Window<SquaredExponentialKernel> w(kernel, memory_samples, 1.0, updates_only, 11);
  for (int s = 0; s < memory_samples + 100; ++s)
    w.push_next();
  const Comparison before = compare(w, w.matrix());
  CHECK(before.error <= before.tolerance);

  const int j = w.inverse.next_slot();
  const int i = (j + 3) % memory_samples;
  CHECK(w.push(w.time, w.position, i, 1e-6));  // a Woodbury update, accepted
  const Eigen::MatrixXd truth = w.matrix();
  const Eigen::MatrixXd stored = w.inverse.matrix();
  CHECK(((stored - truth).array() != 0.0).count() == 2);  // entries (i, j) and (j, i)
  CHECK(stored(i, j) - truth(i, j) == doctest::Approx(1e-6).epsilon(1e-8));
  CHECK(stored(j, i) == stored(i, j));
  // Against the A it was given the window is as accurate as before ...
  const Comparison own = compare(w, stored);
  CHECK(own.error <= own.tolerance);
  // ... against the true A its error is ~1e-6 |A^{-1}|, far above the tolerance.
  const Comparison off = compare(w, truth);
  MESSAGE("perturbed column: relative |A^-1 - fresh| = " << off.error << " against the true A ("
                                                         << off.error / off.tolerance
                                                         << " times the tolerance), " << own.error
                                                         << " against the A given");
  CHECK(off.error > 1e3 * off.tolerance);
  CHECK(off.error > 1e-7);
}

TEST_CASE("SlidingInverse: the guards refactorise, and the result is a fresh inverse") {
  const SquaredExponentialKernel kernel{1.0, 20.0, 1.0};
  SUBCASE("scheduled: every refactor_every-th update is a refactorisation") {
    Window<SquaredExponentialKernel> w(kernel, 5, 1.0, {7, 1e-9, 1e-9}, 3);
    for (int s = 1; s <= 60; ++s) {
      CAPTURE(s);
      CHECK(w.push_next() == (s % 7 != 0));
      CHECK(w.inverse.refactorizations() == static_cast<std::uint64_t>(s / 7));
    }
    const Comparison c = compare(w, w.matrix());
    CHECK(c.error <= c.tolerance);
  }
  SUBCASE("pivot guard: a repeated sample with a tiny nugget (bordering and Woodbury)") {
    // The same sample twice: the Schur complement of the second is ~1e-12
    // (the nugget) < min_pivot (K(0,0) + nugget) = 1e-9, and for a full
    // window det S = -s_new / s_old is as small.
    Window<SquaredExponentialKernel> filling(kernel, 4, 1.0, updates_only, 5, 1e-12);
    CHECK(filling.push(0.0, {1.0, 2.0, 3.0}));
    CHECK(filling.push(1.0, {2.0, 2.0, 3.0}));
    CHECK(filling.inverse.refactorizations() == 0);
    CHECK_FALSE(filling.push(1.0, {2.0, 2.0, 3.0}));
    CHECK(filling.inverse.refactorizations() == 1);
    CHECK(filling.inverse.size() == 3);

    Window<SquaredExponentialKernel> full(kernel, 3, 1.0, updates_only, 5, 1e-12);
    for (int s = 0; s < 5; ++s)
      CHECK(full.push_next());
    CHECK(full.inverse.full());
    const auto newest = static_cast<std::size_t>((full.inverse.next_slot() + 2) % 3);
    CHECK_FALSE(full.push(full.t[newest], full.x[newest]));  // the oldest replaced by the newest
    CHECK(full.inverse.refactorizations() == 1);
  }
  SUBCASE("residual guard: with max_residual = 1e-300 no update is kept") {
    // Every update's probe residual is rounding (~1e-16 or more) except the
    // first sample's 1 x 1 inverse, which may be exact.
    Window<SquaredExponentialKernel> w(kernel, 10, 1.0, {1 << 30, 1e-9, 1e-300}, 9);
    w.push_next();
    const std::uint64_t first = w.inverse.refactorizations();
    CHECK(first <= 1);
    for (int s = 2; s <= 40; ++s) {
      CAPTURE(s);
      CHECK_FALSE(w.push_next());
      CHECK(w.inverse.refactorizations() == first + static_cast<std::uint64_t>(s - 1));
    }
    // A^{-1} now is the fresh LLT inverse of the stored A.
    const Comparison c = compare(w, w.matrix());
    CHECK(w.since_refactor == 0);
    CHECK(c.error <= c.tolerance);
  }
}

TEST_CASE("SlidingInverse: bad arguments throw soaring::invalid_argument") {
  CHECK_THROWS_AS(SlidingInverse(0, 1.0, updates_only), soaring::invalid_argument);
  CHECK_THROWS_AS(SlidingInverse(4, 0.0, updates_only), soaring::invalid_argument);
  CHECK_THROWS_AS(SlidingInverse(4, 1.0, {0, 1e-9, 1e-9}), soaring::invalid_argument);
  CHECK_THROWS_AS(SlidingInverse(4, 1.0, {1, 0.0, 1e-9}), soaring::invalid_argument);
  CHECK_THROWS_AS(SlidingInverse(4, 1.0, {1, 1e-9, 1.0}), soaring::invalid_argument);
  const SlidingInverse ok(4, 1.0, updates_only);
  CHECK(ok.capacity() == 4);
  CHECK(ok.size() == 0);
  CHECK(ok.next_slot() == 0);
}
