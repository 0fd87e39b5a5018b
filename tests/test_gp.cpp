// The partial-information predictor (docs/gaussian_process.md): GaussianProcess.
//
// Numerical oracles: the O(M^2) bordering and Woodbury updates of A^{-1}
// against a fresh Eigen LLT factorisation of an independently built A; exact
// identities at observed points; the prior far from all samples; prediction
// skill in a frozen FourierWind field.

// First, so that Eigen (and <immintrin.h>) is first included under the
// header's suppression of GCC 12's false AVX-512 warnings (see the header).
#include "soaring/predict/gaussian_process.hpp"

#include <doctest/doctest.h>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "soaring/kernel/kernel.hpp"
#include "soaring/predict/concepts.hpp"
#include "support.hpp"

using namespace soaring;

namespace {

// Squared exponential in space times exponential in time: positive definite
// (a product of two positive-definite kernels), cheap, and with a tunable
// smoothness, so both well- and ill-conditioned windows can be built.
struct SeExpKernel {
  double length = 1.0;                                    // l_c
  double time = std::numeric_limits<double>::infinity();  // t_c (infinity: frozen)
  double sigma2 = 0.01;                                   // (1 m/s)^2 in v_c^2
  double operator()(double r, double t) const noexcept {
    return std::exp(-0.5 * r * r / (length * length) - std::abs(t) / time);
  }
  double variance() const noexcept { return sigma2; }
};

// A top-hat correlation: NOT positive definite in 3-D (for the LDLT fall-back).
struct TopHatKernel {
  double operator()(double r, double /*t*/) const noexcept { return r < 1.5 ? 1.0 : 0.0; }
  double variance() const noexcept { return 1.0; }
};

static_assert(Predictor<GaussianProcess<SeExpKernel>>, "GaussianProcess must model Predictor");
static_assert(Predictor<GaussianProcess<KolmogorovKernel>>,
              "GaussianProcess<KolmogorovKernel> must model Predictor");
static_assert(Predictor<GaussianProcess<Tabulated<KolmogorovKernel>>>,
              "GaussianProcess<Tabulated<KolmogorovKernel>> must model Predictor");
static_assert(!Predictor<int>);

// A glider's track sampled every 0.5 s at ground speed 1 (10 m/s), heading
// doing a random walk, slowly sinking.
struct GlidePath {
  CounterRng rng;
  Vec3 x{};
  double heading = 0.0;
  double t = 0.0;
  std::uint64_t step = 0;
  double turn = 0.3;  // rad per step (standard deviation)

  explicit GlidePath(std::uint64_t seed, Vec3 start = {}) : rng(seed, RngDomain::user), x(start) {
    heading = 2.0 * std::numbers::pi * rng.uniform(0, 99);
  }
  [[nodiscard]] Vec3 velocity() const { return {std::cos(heading), std::sin(heading), -0.1}; }
  void advance() {
    x += 0.5 * velocity();
    t += 0.5;
    heading += turn * rng.normal(step++, 1);
  }
  [[nodiscard]] Vec3 random_wind(double sigma) const {
    return {sigma * rng.normal(step, 2), sigma * rng.normal(step, 3), sigma * rng.normal(step, 4)};
  }
};

// The independent oracle: A built from the stored samples and the kernel,
// factorised afresh by Eigen's LLT.
template <class K>
struct Fresh {
  Eigen::MatrixXd a, inverse, alpha;
  const GaussianProcess<K>* gp;

  explicit Fresh(const GaussianProcess<K>& g) : gp(&g) {
    const int n = g.size();
    a.resize(n, n);
    Eigen::MatrixXd w(n, 3);
    for (int i = 0; i < n; ++i) {
      const GpSample si = g.sample(i);
      for (int j = 0; j < n; ++j) {
        const GpSample sj = g.sample(j);
        a(i, j) = g.kernel()(norm(si.x - sj.x), std::abs(si.t - sj.t)) +
                  (i == j ? g.params().nugget : 0.0);
      }
      w.row(i) << si.w.x, si.w.y, si.w.z;
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(a);
    REQUIRE(llt.info() == Eigen::Success);
    inverse = llt.solve(Eigen::MatrixXd::Identity(n, n));
    alpha = llt.solve(w);
  }
  [[nodiscard]] Vec3 predict(double t, const Vec3& x) const {
    Vec3 m;
    for (int i = 0; i < gp->size(); ++i) {
      const GpSample s = gp->sample(i);
      const double k = gp->kernel()(norm(x - s.x), std::abs(t - s.t));
      for (int c = 0; c < 3; ++c)
        m[c] += k * alpha(i, c);
    }
    return m;
  }
  [[nodiscard]] double inverse_error() const {
    return (Eigen::MatrixXd(gp->inverse()) - inverse).norm() / inverse.norm();
  }
  [[nodiscard]] double condition() const {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(a, Eigen::EigenvaluesOnly);
    return es.eigenvalues().maxCoeff() / es.eigenvalues().minCoeff();
  }
};

// Largest |gp mean - fresh mean| over query points scattered around the
// newest sample, at the current time and a little ahead.
template <class K>
double max_prediction_error(const GaussianProcess<K>& gp, const Fresh<K>& fresh, const Vec3& centre,
                            double t, std::uint64_t seed) {
  const CounterRng rng(seed, RngDomain::user);
  double worst = 0.0;
  for (std::uint64_t q = 0; q < 40; ++q) {
    const Vec3 x = centre + 3.0 * Vec3{rng.normal(q, 1), rng.normal(q, 2), rng.normal(q, 3)};
    const double tq = t + 5.0 * rng.uniform(q, 4);
    worst = std::max(worst, norm(gp.predict(tq, x) - fresh.predict(tq, x)));
  }
  return worst;
}

bool same(const Vec3& a, const Vec3& b) {
  return a == b;
}

}  // namespace

TEST_CASE("GpParams: bad values throw soaring::invalid_argument naming the parameter") {
  const auto throws = [](GpParams p, const std::string& name) {
    CAPTURE(name);
    try {
      const GaussianProcess<SeExpKernel> gp(SeExpKernel{}, p);
      FAIL("no exception");
    } catch (const soaring::invalid_argument& e) {
      CHECK(e.parameter() == name);
      CHECK(std::string(e.what()).find("allowed") != std::string::npos);
    }
  };
  GpParams p;
  CHECK_NOTHROW(p.validate());
  p.memory_samples = 0;
  throws(p, "GpParams.memory_samples");
  p.memory_samples = -5;
  throws(p, "GpParams.memory_samples");
  p.memory_samples = GpParams::max_memory_samples + 1;
  throws(p, "GpParams.memory_samples");
  p = {};
  for (double bad : {0.0, -1e-6, 2.0, std::nan("")}) {
    p.nugget = bad;
    throws(p, "GpParams.nugget");
  }
  p = {};
  p.refactor_every = 0;
  throws(p, "GpParams.refactor_every");
  p = {};
  p.min_pivot = 0.0;
  throws(p, "GpParams.min_pivot");
  p.min_pivot = 1.0;
  throws(p, "GpParams.min_pivot");
  p = {};
  p.max_residual = std::numeric_limits<double>::infinity();
  throws(p, "GpParams.max_residual");

  // The kernel must be normalised and have a positive variance.
  SeExpKernel zero_variance;
  zero_variance.sigma2 = 0.0;
  CHECK_THROWS_AS(GaussianProcess<SeExpKernel>{zero_variance}, soaring::invalid_argument);
  struct Unnormalised {
    double operator()(double, double) const { return 2.0; }
    double variance() const { return 1.0; }
  };
  CHECK_THROWS_AS(GaussianProcess<Unnormalised>{Unnormalised{}}, soaring::invalid_argument);

  // A kernel with a validate() is checked by the GP: SquaredExponentialKernel
  // is an aggregate, and a negative or NaN length would otherwise give a
  // kernel that is 1 at r = 0 and looks normalised.
  const auto kernel_throws = [](SquaredExponentialKernel k, const std::string& name) {
    CAPTURE(name);
    try {
      const GaussianProcess<SquaredExponentialKernel> gp(k);
      FAIL("no exception");
    } catch (const soaring::invalid_argument& e) {
      CHECK(e.parameter() == name);
    }
  };
  kernel_throws({-1.0, 1.0, 1.0}, "SquaredExponentialKernel.length");
  kernel_throws({std::numeric_limits<double>::quiet_NaN(), 1.0, 1.0},
                "SquaredExponentialKernel.length");
  kernel_throws({1.0, 0.0, 1.0}, "SquaredExponentialKernel.time");
  kernel_throws({1.0, 1.0, -2.0}, "SquaredExponentialKernel.sigma2");
  CHECK_NOTHROW(GaussianProcess<SquaredExponentialKernel>(
      SquaredExponentialKernel{1.0, std::numeric_limits<double>::infinity(), 1.0}));
}

TEST_CASE("bordering phase: A^{-1} and predictions equal a fresh factorisation at every size") {
  GpParams p;  // M = 50; R = 200 > 50, so no scheduled refactorisation here
  GaussianProcess<SeExpKernel> gp(SeExpKernel{1.0, 20.0}, p);
  GlidePath path(11);
  double worst_inverse = 0.0, worst_mean = 0.0;
  for (int n = 1; n <= p.memory_samples; ++n) {
    gp.observe(path.t, path.x, path.random_wind(0.1));
    const Fresh<SeExpKernel> fresh(gp);
    CAPTURE(n);
    REQUIRE(gp.size() == n);
    // A itself is stored exactly as the oracle builds it (same kernel calls).
    CHECK((Eigen::MatrixXd(gp.covariance()) - fresh.a).norm() <= 1e-15 * fresh.a.norm());
    // cond(A) stays ~3e2 on this path (checked below); a fresh LLT inverse is
    // good to ~eps cond ~ 1e-13, and the residual guard bounds the update's
    // relative error by ~1e-9: 1e-8 leaves a margin for the probe estimate.
    const double inverse_error = fresh.inverse_error();
    CHECK(inverse_error < 1e-8);
    // Wind scale sigma = 0.1: alpha is refined once against A, so the means
    // agree to rounding (~1e-14 sigma measured); 1e-10 sigma is the target.
    const double mean_error = max_prediction_error(gp, fresh, path.x, path.t, 100 + n);
    CHECK(mean_error < 1e-10 * 0.1);
    worst_inverse = std::max(worst_inverse, inverse_error);
    worst_mean = std::max(worst_mean, mean_error);
    path.advance();
  }
  MESSAGE("bordering: max relative |A^-1 - fresh| = " << worst_inverse << ", max |mean - fresh| = "
                                                      << worst_mean << " v_c");
  const Fresh<SeExpKernel> fresh(gp);
  CHECK(fresh.condition() < 1e3);
  CHECK(gp.refactorizations() == 0);  // every step was a bordering update
}

TEST_CASE("10^4 window slides: the Woodbury inverse stays equal to a fresh factorisation") {
  GpParams p;  // M = 50, refactor_every = 200
  GaussianProcess<SeExpKernel> gp(SeExpKernel{1.0, 20.0}, p);
  GlidePath path(7);
  for (int i = 0; i < p.memory_samples; ++i, path.advance())
    gp.observe(path.t, path.x, path.random_wind(0.1));
  const std::uint64_t before = gp.refactorizations();
  constexpr int slides = 10000;
  double worst_inverse = 0.0, worst_mean = 0.0;
  for (int s = 1; s <= slides; ++s, path.advance()) {
    gp.observe(path.t, path.x, path.random_wind(0.1));
    // Scheduled refactorisations fall on updates 200 k (slides 150 + 200 k):
    // also check at slides 149 + 200 k, where the drift is largest.
    if (s % 1000 == 0 || s % 200 == 149) {
      const Fresh<SeExpKernel> fresh(gp);
      // The stored A is what the oracle builds (up to FMA contraction).
      CHECK((Eigen::MatrixXd(gp.covariance()) - fresh.a).norm() <= 1e-15 * fresh.a.norm());
      worst_inverse = std::max(worst_inverse, fresh.inverse_error());
      worst_mean = std::max(worst_mean, max_prediction_error(gp, fresh, path.x, path.t, s));
    }
  }
  MESSAGE("max relative |A^-1 - fresh| = " << worst_inverse
                                           << ", max |mean - fresh| = " << worst_mean << " v_c");
  // Same justification as the bordering phase (cond(A) ~ 3e2 on this path).
  CHECK(worst_inverse < 1e-8);
  CHECK(worst_mean < 1e-10 * 0.1);
  // The updates really were Woodbury slides: only the scheduled refactorisations
  // (every 200 updates) and at most a handful of guard-triggered ones.
  const std::uint64_t refactors = gp.refactorizations() - before;
  CHECK(refactors >= slides / p.refactor_every - 1);
  CHECK(refactors <= slides / p.refactor_every + 5);
}

TEST_CASE("10^4 slides without periodic refactorisation: the residual guard bounds the drift") {
  GpParams q;
  q.refactor_every = 1 << 30;
  GaussianProcess<SeExpKernel> g(SeExpKernel{1.0, 20.0}, q);
  GlidePath path(8);
  for (int s = 0; s < 10000 + q.memory_samples; ++s, path.advance())
    g.observe(path.t, path.x, path.random_wind(0.1));
  const Fresh<SeExpKernel> fresh(g);
  const double inverse_error = fresh.inverse_error();
  const double mean_error = max_prediction_error(g, fresh, path.x, path.t, 5);
  MESSAGE("no periodic refactorisation: relative |A^-1 - fresh| = "
          << inverse_error << ", max |mean - fresh| = " << mean_error << " v_c after "
          << g.refactorizations() << " guard refactorisations");
  // Pure Woodbury drift grows with the number of slides (measured 2e-9 after
  // 10^4 without any guard); the probe-residual guard (1e-9) caps it.
  CHECK(inverse_error < 1e-8);
  // Without the refinement step of alpha the mean would inherit the
  // inverse's drift (measured 2e-10 sigma); with it, rounding (~2e-14 sigma).
  CHECK(mean_error < 1e-10 * 0.1);
}

TEST_CASE("an ill-conditioned window (smooth kernel, dense path) is kept accurate by the guards") {
  // SE with length 5 l_c along a path sampled every 0.5 l_c: cond(A) ~ 3e7,
  // close to the bound 1 + M / nugget. Single Woodbury updates of such an
  // inverse can lose everything (measured: 1e-7 after one, 1e-1 after two),
  // so the residual guard must refactorise nearly every slide.
  GpParams p;
  const SquaredExponentialKernel kernel{5.0, std::numeric_limits<double>::infinity(), 0.01};
  GaussianProcess<SquaredExponentialKernel> gp(kernel, p);
  GlidePath path(3);
  for (int s = 0; s < 2000; ++s, path.advance())
    gp.observe(path.t, path.x, path.random_wind(0.1));
  const Fresh<SquaredExponentialKernel> fresh(gp);
  const double cond = fresh.condition();
  MESSAGE("cond(A) = " << cond << ", refactorisations: " << gp.refactorizations() << " / 2000");
  CHECK(cond > 1e6);
  // Both inverses now come from the same LLT algorithm on the same A, and the
  // guard rejected every update whose probe residual exceeded 1e-9.
  CHECK(fresh.inverse_error() < 1e-8);
  // The oracle's alpha is a backward-stable LLT solve, the library's A^{-1} W
  // refined once against A; each is accurate only to ~ eps cond(A) |k*| |W|
  // with |k*| <= sqrt(M) = 7 and |W| ~ sqrt(3 M) sigma = 12 sigma, i.e.
  // ~ 2e-14 cond(A) sigma = 5e-7 sigma here.
  const double mean_error = max_prediction_error(gp, fresh, path.x, path.t, 9);
  MESSAGE("ill-conditioned window: max |mean - fresh| = " << mean_error << " v_c");
  CHECK(mean_error < 2e-14 * cond * 0.1);
  CHECK(gp.refactorizations() > 1000);
}

TEST_CASE("at an observed point the mean is the observation up to the nugget, variance ~ 0") {
  // Exact identities with K the kernel matrix and A = K + nu I:
  //   K A^{-1} = I - nu A^{-1}  =>  mean(x_i) = w_i - nu alpha_i,
  //   K A^{-1} K = A - 2 nu I + nu^2 A^{-1}  =>  var(x_i) = sigma^2 nu (1 - nu (A^{-1})_ii).
  // So the mean is off by nu |alpha_i| (~1e-6 sigma here) and 0 <= var <= sigma^2 nu.
  // With the computed alpha, mean_i - (w_i - nu alpha_i) = (A alpha - W)_i, the
  // residual of the solve; it and the rounding of the sums k*^T alpha (here and
  // in the check) are each <= n eps sum_j |A_ij alpha_j|.
  GpParams p;
  p.memory_samples = 20;
  const SeExpKernel kernel{1.0, 20.0};
  GaussianProcess<SeExpKernel> gp(kernel, p);
  GlidePath path(5);
  for (int i = 0; i < 35; ++i, path.advance())
    gp.observe(path.t, path.x, path.random_wind(0.1));
  const double nu = p.nugget;
  const int n = gp.size();
  const Eigen::MatrixXd a = gp.covariance();
  const double eps = std::numeric_limits<double>::epsilon();
  for (int i = 0; i < n; ++i) {
    CAPTURE(i);
    const GpSample s = gp.sample(i);
    const Vec3 m = gp.predict(s.t, s.x);
    for (int c = 0; c < 3; ++c) {
      double a_alpha = 0.0, terms = 0.0;
      for (int j = 0; j < n; ++j) {
        const double t = a(i, j) * gp.weights(c)[static_cast<std::size_t>(j)];
        a_alpha += t;
        terms += std::abs(t);
      }
      const double bound = std::abs(a_alpha - s.w[c]) + 3.0 * n * eps * terms;
      const double alpha = gp.weights(c)[static_cast<std::size_t>(i)];
      CHECK(std::abs(m[c] - (s.w[c] - nu * alpha)) <= bound);
      CHECK(std::abs(m[c] - s.w[c]) <= nu * std::abs(alpha) + bound);
      CHECK(std::abs(m[c] - s.w[c]) < 1e-4 * 0.1);  // nu |alpha| ~ 1e-6 sigma: invisible
    }
    const double var = gp.variance(s.t, s.x);
    const double expected = kernel.sigma2 * nu * (1.0 - nu * gp.inverse()(i, i));
    CHECK(var >= 0.0);
    // 1 - k*^T A^{-1} k* cancels to ~nu = 1e-6: the quadratic form's rounding
    // (n terms of size <= |k_i (A^{-1} k)_i| ~ 10, so ~ 1e-13) and the
    // inverse's residual (~1e-13 here) are absolute: 1e-12 sigma^2, i.e. 1e-6
    // of the variance itself.
    CHECK(var <= kernel.sigma2 * nu + 1e-12 * kernel.sigma2);
    CHECK(std::abs(var - expected) < 1e-12 * kernel.sigma2);
  }
}

TEST_CASE("far from all samples the mean tends to 0 and the variance to the prior") {
  const SeExpKernel kernel{1.0, 20.0};
  GaussianProcess<SeExpKernel> gp(kernel);
  CHECK(gp.variance(0.0, {}) == kernel.sigma2);  // empty window: the prior
  CHECK(same(gp.predict(0.0, {}), Vec3{}));
  GlidePath path(9);
  for (int i = 0; i < 60; ++i) {
    if (i > 0)
      path.advance();
    gp.observe(path.t, path.x, path.random_wind(0.1));
  }
  const Vec3 x = path.x;  // the newest sample
  double previous_var = 0.0;
  for (double d : {1.0, 2.0, 4.0, 8.0}) {
    const Vec3 far = x + Vec3{0.0, 0.0, d * 10.0};  // 10 d l_c above the newest sample
    const double var = gp.variance(path.t, far);
    // K(10 d, 0) <= exp(-50): k* ~ 1e-22 at d = 1, so mean and variance are
    // the prior to rounding.
    CHECK(norm(gp.predict(path.t, far)) < 1e-15);
    CHECK(var == doctest::Approx(kernel.sigma2).epsilon(1e-12));
    CHECK(var >= previous_var);
    previous_var = var;
  }
  // Far in time (exp(-t/20) at t = 2e3: e^-100): the same.
  CHECK(norm(gp.predict(path.t + 2000.0, x)) < 1e-15);
  CHECK(gp.variance(path.t + 2000.0, x) == doctest::Approx(kernel.sigma2).epsilon(1e-12));
  // Close by (0.1 l_c and 0.1 t_c after the newest sample, correlation 0.99)
  // the variance is far below the prior: ~ sigma^2 (1 - 0.99^2) at most.
  CHECK(gp.variance(path.t + 0.1, x + 0.1 * path.velocity()) < 0.03 * kernel.sigma2);
}

TEST_CASE("frozen FourierWind: the mean predicts the wind ahead, error grows with lead time") {
  // N = 32 frozen field, sigma = 1 m/s (0.1 v_c). The GP's prior is the
  // field's own covariance (LatticeKernel, docs/kernels.md); 25 s of samples every
  // 0.5 s (M = 50) along random glide paths, then the wind s = 0.1, 1, 5 s
  // ahead on the current heading is predicted.
  WindParams wp;
  wp.n = 32;
  wp.tau_c = WindParams::frozen;
  wp.seed = 21;
  const FourierWind wind(wp);
  const LatticeKernel kernel(wp);
  const double sigma = std::sqrt(kernel.variance());
  const double leads[3] = {0.1, 1.0, 5.0};
  double squared[3] = {0.0, 0.0, 0.0};
  constexpr int trials = 16;
  const CounterRng rng(4, RngDomain::user);
  for (int tr = 0; tr < trials; ++tr) {
    const double box = wind.box_length();
    GlidePath path(1000 + static_cast<std::uint64_t>(tr),
                   {box * rng.uniform(tr, 1), box * rng.uniform(tr, 2), box * rng.uniform(tr, 3)});
    // The path does not depend on the wind: lay it out, then evaluate the
    // truth in one batch (one pass over the modes).
    std::vector<double> ts;
    std::vector<Vec3> xs;
    for (int i = 0; i < 50; ++i) {
      if (i > 0)
        path.advance();
      ts.push_back(path.t);
      xs.push_back(path.x);
    }
    for (double lead : leads)
      xs.push_back(path.x + lead * path.velocity());
    std::vector<Vec3> truth(xs.size());
    wind.velocities(xs, truth);
    GaussianProcess<LatticeKernel> gp(kernel);
    for (int i = 0; i < 50; ++i)
      gp.observe(ts[i], xs[i], truth[i]);
    REQUIRE(gp.size() == 50);
    for (int l = 0; l < 3; ++l)
      squared[l] += norm_squared(gp.predict(path.t + leads[l], xs[50 + l]) - truth[50 + l]);
  }
  double ratio[3];
  for (int l = 0; l < 3; ++l)
    ratio[l] = std::sqrt(squared[l] / (3.0 * trials)) / sigma;
  MESSAGE("RMS error / sigma at lead 0.1, 1, 5 s: " << ratio[0] << ", " << ratio[1] << ", "
                                                    << ratio[2]);
  // Measured 0.0065, 0.17, 0.83 (16 paths x 3 components): 0.1 s ahead is 1 m from the
  // last sample, far inside the correlation length (K = 1/2 at ~60 m), so the
  // error is tiny; 5 s ahead (50 m) the memory says little. The thresholds
  // leave factors >= 4 of margin against the scatter of 48 samples.
  CHECK(ratio[0] < 0.05);
  CHECK(ratio[0] < ratio[1]);
  CHECK(ratio[1] < ratio[2]);
  CHECK(ratio[1] < 0.5);
  CHECK(ratio[2] < 1.5);
}

TEST_CASE("bad observations throw and leave the window unchanged") {
  GpParams p;
  p.memory_samples = 8;
  for (int filled : {3, 8}) {  // while filling, and once full (Woodbury slides)
    CAPTURE(filled);
    GaussianProcess<SeExpKernel> gp(SeExpKernel{1.0, 20.0}, p);
    GlidePath path(13);
    for (int i = 0; i < filled + (filled == 8 ? 5 : 0); ++i, path.advance())
      gp.observe(path.t, path.x, path.random_wind(0.1));
    const int size = gp.size();
    const std::uint64_t updates = gp.updates(), refactors = gp.refactorizations();
    const Eigen::MatrixXd inverse = gp.inverse();
    const Vec3 probe = path.x + Vec3{0.3, -0.2, 0.1};
    const Vec3 mean = gp.predict(path.t, probe);
    const double var = gp.variance(path.t, probe);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    const Vec3 w{0.01, 0.02, 0.03};
    CHECK_THROWS_AS(gp.observe(path.t, path.x, {nan, 0.0, 0.0}), soaring::invalid_argument);
    CHECK_THROWS_AS(gp.observe(path.t, path.x, {0.0, inf, 0.0}), soaring::invalid_argument);
    CHECK_THROWS_AS(gp.observe(path.t, {0.0, 0.0, nan}, w), soaring::invalid_argument);
    CHECK_THROWS_AS(gp.observe(path.t, {-inf, 0.0, 0.0}, w), soaring::invalid_argument);
    CHECK_THROWS_AS(gp.observe(nan, path.x, w), soaring::invalid_argument);
    CHECK_THROWS_AS(gp.observe(inf, path.x, w), soaring::invalid_argument);
    try {
      gp.observe(path.t, path.x, {nan, 0.0, 0.0});
    } catch (const soaring::invalid_argument& e) {
      CHECK(e.parameter() == "GaussianProcess::observe w");
    }
    CHECK(gp.size() == size);
    CHECK(gp.updates() == updates);
    CHECK(gp.refactorizations() == refactors);
    CHECK(Eigen::MatrixXd(gp.inverse()) == inverse);
    CHECK(same(gp.predict(path.t, probe), mean));
    CHECK(gp.variance(path.t, probe) == var);
    // ... and the predictor still works afterwards.
    gp.observe(path.t + 0.5, path.x, w);
    const Fresh<SeExpKernel> fresh(gp);
    CHECK(fresh.inverse_error() < 1e-8);
  }
}

TEST_CASE("clear() empties the window; sample() checks its index") {
  GpParams p;
  p.memory_samples = 6;
  const SeExpKernel kernel{1.0, 20.0};
  GaussianProcess<SeExpKernel> gp(kernel, p);
  GlidePath path(23);
  for (int i = 0; i < 9; ++i, path.advance())
    gp.observe(path.t, path.x, path.random_wind(0.1));
  CHECK_THROWS_AS((void)gp.sample(-1), soaring::invalid_argument);
  CHECK_THROWS_AS((void)gp.sample(6), soaring::invalid_argument);
  gp.clear();
  CHECK(gp.size() == 0);
  CHECK(same(gp.predict(path.t, path.x), Vec3{}));
  CHECK(gp.variance(path.t, path.x) == kernel.sigma2);
  CHECK_THROWS_AS((void)gp.sample(0), soaring::invalid_argument);
  for (int i = 0; i < 4; ++i, path.advance())
    gp.observe(path.t, path.x, path.random_wind(0.1));
  CHECK(gp.size() == 4);
  const Fresh<SeExpKernel> fresh(gp);
  CHECK(fresh.inverse_error() < 1e-8);  // as in the bordering test
  CHECK(max_prediction_error(gp, fresh, path.x, path.t, 3) < 1e-10 * 0.1);
}

TEST_CASE("refactorisations: every R updates, and when an update is ill-conditioned") {
  SUBCASE("scheduled: the counter increments every R updates") {
    GpParams p;
    p.memory_samples = 10;
    p.refactor_every = 7;
    GaussianProcess<SeExpKernel> gp(SeExpKernel{1.0, 20.0}, p);
    // Samples 5 l_c apart: K <= e^-12.5, A ~ I, so no guard ever fires and
    // the count is exactly floor(updates / R), through filling and slides.
    for (int i = 0; i < 100; ++i) {
      gp.observe(0.5 * i, {5.0 * i, 0.0, 0.0}, {0.1, 0.0, 0.0});
      CHECK(gp.refactorizations() == static_cast<std::uint64_t>((i + 1) / 7));
    }
    CHECK(gp.updates() == 100);
  }
  SUBCASE("pivot guard: a repeated sample with a tiny nugget") {
    GpParams p;
    p.memory_samples = 3;
    p.nugget = 1e-12;      // the Schur complement of a repeat is ~2 nugget = 2e-12 < min_pivot
    p.max_residual = 0.5;  // switch the residual guard off: only the pivot guards act
    const SeExpKernel kernel{1.0};
    // Bordering: s = K(0,0) + nu - k^T A^{-1} k ~ 2e-12.
    GaussianProcess<SeExpKernel> filling(kernel, p);
    filling.observe(0.0, {0.0, 0.0, 0.0}, {0.1, 0.0, 0.0});
    CHECK(filling.refactorizations() == 0);
    filling.observe(0.5, {0.0, 0.0, 0.0}, {0.1, 0.0, 0.0});
    CHECK(filling.refactorizations() == 1);
    // Woodbury: three independent samples (K <= e^-60), then the oldest (slot
    // 0) is replaced by a repeat of slot 2. S = [[1, 1], [1, 1]] / (1 + nu)
    // up to O(nu): det S = -s_new / s_old ~ -2e-12 against entries ~1.
    GaussianProcess<SeExpKernel> full(kernel, p);
    full.observe(0.0, {0.0, 0.0, 0.0}, {0.1, 0.0, 0.0});
    full.observe(0.5, {11.0, 0.0, 0.0}, {0.0, 0.1, 0.0});
    full.observe(1.0, {22.0, 0.0, 0.0}, {0.0, 0.0, 0.1});
    CHECK(full.oldest_slot() == 0);
    full.observe(1.5, {-11.0, 0.0, 0.0}, {0.1, 0.1, 0.0});  // a well-posed slide first
    CHECK(full.refactorizations() == 0);
    CHECK(full.oldest_slot() == 1);
    CHECK(full.sample(0).t == 1.5);
    full.observe(2.0, {22.0, 0.0, 0.0}, {0.0, 0.0, 0.1});  // slot 1 <- repeat of slot 2
    CHECK(full.refactorizations() == 1);
    const Fresh<SeExpKernel> fresh(full);
    // cond(A) ~ 1 / nu = 1e12 now: the fresh inverse itself is good to ~1e-4.
    CHECK(fresh.inverse_error() < 1e-3);
  }
  SUBCASE("residual guard: a nearly singular window refactorises on every update") {
    GpParams p;
    p.memory_samples = 4;
    p.nugget = 1e-12;  // a pair 1e-7 apart: eigenvalue ~1e-12, cond(A) ~ 2e12
    GaussianProcess<SeExpKernel> gp(SeExpKernel{1.0}, p);
    gp.observe(0.0, {0.0, 0.0, 0.0}, {0.1, 0.0, 0.0});
    gp.observe(0.5, {1e-7, 0.0, 0.0}, {0.1, 0.0, 0.0});
    const std::uint64_t before = gp.refactorizations();
    // While the pair is in the window even a fresh inverse has a probe
    // residual ~ eps cond(A) ~ 1e-4 >> max_residual = 1e-9, so every update
    // (two borderings, then the slide that replaces slot 0) refactorises.
    gp.observe(1.0, {10.0, 0.0, 0.0}, {});
    gp.observe(1.5, {20.0, 0.0, 0.0}, {});
    gp.observe(2.0, {30.0, 0.0, 0.0}, {});  // replaces slot 0 (half of the pair)
    CHECK(gp.refactorizations() == before + 3);
    gp.observe(2.5, {40.0, 0.0, 0.0}, {});  // replaces slot 1: the pair is gone
    const std::uint64_t after = gp.refactorizations();
    // Well-conditioned again (A ~ I): the next slides are plain Woodbury updates.
    gp.observe(3.0, {50.0, 0.0, 0.0}, {});
    gp.observe(3.5, {60.0, 0.0, 0.0}, {});
    CHECK(gp.refactorizations() == after);
    const Fresh<SeExpKernel> fresh(gp);
    CHECK(fresh.inverse_error() < 1e-8);
  }
}

TEST_CASE("a kernel that is not positive definite still gets an inverse (LDLT fall-back)") {
  // Unit-spaced samples on a line with a top-hat kernel: A = (1 + nu) I + T,
  // T the 0/1 nearest-neighbour matrix, eigenvalues 1 + nu + 2 cos(k pi / 11)
  // in [-0.92, 2.92]: indefinite but safely invertible (M = 10).
  GpParams p;
  p.memory_samples = 10;
  p.refactor_every = 1;  // factorise every time, so LLT meets the indefinite A
  GaussianProcess<TopHatKernel> gp(TopHatKernel{}, p);
  for (int i = 0; i < 10; ++i)
    gp.observe(0.5 * i, {1.0 * i, 0.0, 0.0}, {0.1, 0.0, 0.0});
  const Eigen::MatrixXd a = gp.covariance();
  const Eigen::MatrixXd b = gp.inverse();
  // cond(A) = 2.92 / 0.17 = 17, but Eigen's LDLT pivots on the diagonal only
  // (no 2x2 Bunch-Kaufman pivots), so on an indefinite matrix element growth is
  // not bounded by cond(A): measured residual 2e-10. 1e-8 catches a failure
  // (an LLT of an indefinite matrix would give NaN or O(1) garbage).
  CHECK((a * b - Eigen::MatrixXd::Identity(10, 10)).norm() < 1e-8);
  CHECK(gp.variance(2.0, {3.0, 0.0, 0.0}) >= 0.0);  // clamped, never negative
}

TEST_CASE("batch predict equals point predictions; const queries are thread-safe") {
  GaussianProcess<SeExpKernel> gp(SeExpKernel{1.0, 20.0});
  GlidePath path(17);
  for (int i = 0; i < 70; ++i, path.advance())
    gp.observe(path.t, path.x, path.random_wind(0.1));
  const std::size_t count = 257;
  std::vector<double> ts(count);
  std::vector<Vec3> xs(count), out(count);
  const CounterRng rng(2, RngDomain::user);
  for (std::size_t i = 0; i < count; ++i) {
    ts[i] = path.t + 3.0 * rng.uniform(i, 1);
    xs[i] = path.x + 2.0 * Vec3{rng.normal(i, 2), rng.normal(i, 3), rng.normal(i, 4)};
  }
  gp.predict(ts, xs, out);
  for (std::size_t i = 0; i < count; ++i)
    CHECK(same(out[i], gp.predict(ts[i], xs[i])));
  std::vector<Vec3> wrong(3);
  CHECK_THROWS_AS(gp.predict(ts, xs, wrong), soaring::invalid_argument);
  CHECK_THROWS_AS(gp.predict(std::span<const double>(ts).first(5), xs, out),
                  soaring::invalid_argument);

  // Four threads query the same const predictor; every result is bit-identical
  // to the serial one (no shared mutable state, fixed-order sums).
  std::vector<double> serial_var(count);
  for (std::size_t i = 0; i < count; ++i)
    serial_var[i] = gp.variance(ts[i], xs[i]);
  constexpr int threads = 4;
  std::vector<std::vector<Vec3>> means(threads, std::vector<Vec3>(count));
  std::vector<std::vector<double>> vars(threads, std::vector<double>(count));
  {
    std::vector<std::thread> pool;
    const GaussianProcess<SeExpKernel>& cgp = gp;
    for (int th = 0; th < threads; ++th)
      pool.emplace_back([&, th] {
        for (int rep = 0; rep < 20; ++rep)
          for (std::size_t i = 0; i < count; ++i) {
            means[th][i] = cgp.predict(ts[i], xs[i]);
            vars[th][i] = cgp.variance(ts[i], xs[i]);
          }
      });
    for (auto& t : pool)
      t.join();
  }
  for (int th = 0; th < threads; ++th)
    for (std::size_t i = 0; i < count; ++i) {
      CHECK(same(means[th][i], out[i]));
      CHECK(vars[th][i] == serial_var[i]);
    }
}

// ---- at_time: the predictor frozen at one prediction time ----

namespace {

template <class GP>
using TimeSliceOf = typename GP::TimeSlice;

// The newest sample's time.
template <class K>
double centre_time(const GaussianProcess<K>& gp) {
  double t = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < gp.size(); ++i)
    t = std::max(t, gp.sample(i).t);
  return t;
}

// Compares gp.at_time(t_star) with gp.predict(t_star, x) / gp.variance(t_star, x)
// at 40 random points around the newest sample. Tolerances:
//   - kernel values: a table slice uses the 2-D lookup's own cell and weight
//     along t, only the order of the 16 multiply-adds differs, so
//     |dK| <= 1e-14 (a few ulp of the O(1) cubic's terms); generic kernels
//     (and lags beyond t_max) run the parent's arithmetic: dK = 0;
//   - mean: |d mean_c| <= sum_i |alpha_ic| max |dK|, plus 1e-16 rounding;
//   - variance: |d var| <= sigma^2 (2 |A^{-1} k|_1 max|dK| + 8 eps |k|^T |A^{-1}| |k|):
//     the first-order change of k^T A^{-1} k, plus the rounding of that sum
//     (the same arithmetic on inputs that differ by an ulp rounds
//     differently; A^{-1} has entries up to ~1e3 here, so the terms cancel).
// Returns the largest |dK| seen.
template <class K>
double check_at_time(const GaussianProcess<K>& gp, double t_star, const Vec3& centre,
                     std::uint64_t seed) {
  CAPTURE(t_star);
  const auto slice = gp.at_time(t_star);
  REQUIRE(slice.valid());
  REQUIRE(slice.size() == gp.size());
  CHECK(slice.time() == t_star);
  const int n = gp.size();
  const CounterRng rng(seed, RngDomain::user);
  const Eigen::MatrixXd inv = gp.inverse();
  double sum_alpha[3] = {0.0, 0.0, 0.0};
  for (int c = 0; c < 3; ++c)
    for (double a : gp.weights(c))
      sum_alpha[c] += std::abs(a);
  double worst_k = 0.0, worst_mean = 0.0, worst_var = 0.0;
  for (std::uint64_t q = 0; q < 40; ++q) {
    const Vec3 x = centre + 3.0 * Vec3{rng.normal(q, 1), rng.normal(q, 2), rng.normal(q, 3)};
    std::vector<double> k2(static_cast<std::size_t>(n)), k1(static_cast<std::size_t>(n));
    gp.kernel_vector(t_star, x, k2);
    slice.kernel_vector(x, k1);
    double dk = 0.0;
    for (int i = 0; i < n; ++i)
      dk = std::max(dk, std::abs(k1[i] - k2[i]));
    worst_k = std::max(worst_k, dk);
    CHECK(dk <= 1e-14);
    const Vec3 m2 = gp.predict(t_star, x), m1 = slice.predict(x);
    for (int c = 0; c < 3; ++c) {
      worst_mean = std::max(worst_mean, std::abs(m1[c] - m2[c]));
      CHECK(std::abs(m1[c] - m2[c]) <= sum_alpha[c] * dk + 1e-16);
    }
    // |A^{-1} k|_1 and |k|^T |A^{-1}| |k| by plain loops (Eigen products of
    // temporaries trip GCC 12's false -Wuse-after-free without -march).
    double bk = 0.0, kbk = 0.0;
    for (int i = 0; i < n; ++i) {
      double yi = 0.0, zi = 0.0;
      for (int j = 0; j < n; ++j) {
        yi += inv(i, j) * k2[j];
        zi += std::abs(inv(i, j) * k2[j]);
      }
      bk += std::abs(yi);
      kbk += std::abs(k2[i]) * zi;
    }
    const double eps = std::numeric_limits<double>::epsilon();
    const double v2 = gp.variance(t_star, x), v1 = slice.variance(x);
    worst_var = std::max(worst_var, std::abs(v1 - v2));
    CHECK(std::abs(v1 - v2) <= gp.kernel().variance() * (2.0 * bk * dk + 8.0 * eps * kbk));
  }
  MESSAGE("t* - t_newest = " << t_star - centre_time(gp) << ": max |dK| " << worst_k
                             << ", max |d mean| " << worst_mean << " v_c, max |d var| "
                             << worst_var << ", sliced " << slice.sliced() << "/" << n);
  return worst_k;
}

}  // namespace

TEST_CASE("at_time: Tabulated<KolmogorovKernel> slices equal the 2-D table to rounding") {
  WindParams wp;  // N = 64, tau_c = 32 s
  const Tabulated<KolmogorovKernel> table(KolmogorovKernel(wp), 50.0, 30.0);
  GaussianProcess<Tabulated<KolmogorovKernel>> gp(table);  // M = 50
  GlidePath path(31);
  for (int i = 0; i < 137; ++i, path.advance())  // 87 slides of a full window
    gp.observe(path.t, path.x, path.random_wind(0.1));
  REQUIRE(gp.size() == 50);
  const double t_new = path.t - 0.5;  // the newest sample's time
  REQUIRE(centre_time(gp) == t_new);
  const Vec3 centre = gp.sample((gp.oldest_slot() + 49) % 50).x;
  const std::uint64_t fallbacks = table.fallbacks();
  // At a sample time (lag 0 for the newest, and a mid-window one), between
  // samples, and beyond the last sample (at +10 the oldest lags exceed
  // t_max = 30: those samples use the kernel's exact fall-back, as predict()).
  const double stars[] = {t_new, t_new - 12.0, t_new + 0.3, t_new + 2.0, t_new + 5.0, t_new + 10.0};
  for (double ts : stars)
    CHECK(check_at_time(gp, ts, centre, 5) <= 1e-14);
  CHECK(gp.at_time(t_new + 2.0).sliced() == 50);
  CHECK(gp.at_time(t_new + 10.0).sliced() == 50 - 9);  // lags 30.5 .. 34.5 > 30
  CHECK(table.fallbacks() > fallbacks);                 // the predict() side, the same way
}

TEST_CASE("at_time: Tabulated<LatticeKernel> and a generic kernel (SquaredExponentialKernel)") {
  WindParams wp;
  wp.n = 32;
  const Tabulated<LatticeKernel> table(LatticeKernel(wp), 50.0, 30.0);
  GaussianProcess<Tabulated<LatticeKernel>> gl(table);
  const SquaredExponentialKernel se{3.0, 20.0, 0.01};
  GaussianProcess<SquaredExponentialKernel> gs(se);
  GlidePath path(32);
  for (int i = 0; i < 120; ++i, path.advance()) {
    const Vec3 w = path.random_wind(0.1);
    gl.observe(path.t, path.x, w);
    gs.observe(path.t, path.x, w);
  }
  const double t_new = centre_time(gl);
  const Vec3 centre = gl.sample((gl.oldest_slot() + 49) % 50).x;
  const double stars[] = {t_new, t_new - 7.5, t_new + 0.3, t_new + 5.0, t_new + 10.0};
  for (double ts : stars) {
    CHECK(check_at_time(gl, ts, centre, 6) <= 1e-14);
    // Generic kernel: the parent's arithmetic, bit-identical results.
    CHECK(check_at_time(gs, ts, centre, 7) == 0.0);
    const auto s = gs.at_time(ts);
    CHECK(s.sliced() == 0);
    const CounterRng rng(8, RngDomain::user);
    for (std::uint64_t q = 0; q < 20; ++q) {
      const Vec3 x = centre + 3.0 * Vec3{rng.normal(q, 1), rng.normal(q, 2), rng.normal(q, 3)};
      CHECK(same(s.predict(x), gs.predict(ts, x)));
      CHECK(s.variance(x) == gs.variance(ts, x));
    }
  }
}

// The mean and variance of a time slice at x, in one compiled copy.
template <class Slice>
[[gnu::noinline]] std::pair<Vec3, double> slice_at(const Slice& s, const Vec3& x) {
  return {s.predict(x), s.variance(x)};
}

TEST_CASE("at_time: staleness, refill, empty window, bad time, threads") {
  WindParams wp;
  const Tabulated<KolmogorovKernel> table(KolmogorovKernel(wp), 50.0, 30.0);
  GaussianProcess<Tabulated<KolmogorovKernel>> gp(table, GpParams{.memory_samples = 20});
  // Empty window: the prior.
  const auto empty = gp.at_time(1.0);
  CHECK(empty.valid());
  CHECK(same(empty.predict({1.0, 2.0, 3.0}), Vec3{}));
  CHECK(empty.variance({1.0, 2.0, 3.0}) == gp.prior_variance());
  CHECK_THROWS_AS((void)gp.at_time(std::nan("")), soaring::invalid_argument);
  CHECK_THROWS_AS((void)gp.at_time(std::numeric_limits<double>::infinity()),
                  soaring::invalid_argument);
  GlidePath path(33);
  for (int i = 0; i < 45; ++i, path.advance())
    gp.observe(path.t, path.x, path.random_wind(0.1));
  auto slice = gp.at_time(path.t + 1.0);
  CHECK(slice.valid());
  const Vec3 x = path.x + Vec3{0.5, -0.3, 0.1};
  const Vec3 before = slice.predict(x);
  gp.observe(path.t, path.x, path.random_wind(0.1));
  CHECK_FALSE(slice.valid());                // observe() invalidates
  CHECK(same(slice.predict(x), before));     // ... the mean is a snapshot
  gp.at_time(path.t + 1.0, slice);           // refill in place
  CHECK(slice.valid());
  CHECK(slice.size() == 20);
  CHECK(norm(slice.predict(x) - gp.predict(path.t + 1.0, x)) <= 1e-14);
  gp.refactor();
  CHECK_FALSE(slice.valid());
  gp.at_time(path.t + 1.0, slice);
  CHECK(slice.valid());
  CHECK_FALSE(TimeSliceOf<decltype(gp)>{}.valid());

  // Four threads share one const slice: bit-identical to the serial results.
  // Both go through one non-inlined function (slice_at): GCC contracts
  // a * b + c into FMAs per inlined copy, so the same source arithmetic
  // inlined at two call sites may round differently in the last bit; what
  // is tested is that concurrent calls on a shared slice give the serial
  // results of the same code.
  const auto& cs = slice;
  std::vector<Vec3> xs(101), serial(101);
  std::vector<double> serial_var(101);
  const CounterRng rng(9, RngDomain::user);
  for (std::size_t i = 0; i < xs.size(); ++i) {
    xs[i] = path.x + 2.0 * Vec3{rng.normal(i, 1), rng.normal(i, 2), rng.normal(i, 3)};
    std::tie(serial[i], serial_var[i]) = slice_at(cs, xs[i]);
  }
  std::vector<int> mismatches(4, 0);
  {
    std::vector<std::thread> pool;
    for (int th = 0; th < 4; ++th)
      pool.emplace_back([&, th] {
        for (int rep = 0; rep < 20; ++rep)
          for (std::size_t i = 0; i < xs.size(); ++i)
            if (const auto [m, v] = slice_at(cs, xs[i]); !same(m, serial[i]) || v != serial_var[i])
              ++mismatches[th];
      });
    for (auto& t : pool)
      t.join();
  }
  for (int th = 0; th < 4; ++th)
    CHECK(mismatches[th] == 0);
}

TEST_CASE("at_time with a LagCache: the same slices, shared by lag") {
  // A slice of the table at lag s depends on s only, so slices built through
  // a cache must give bit-identical predictions to per-sample slices, while
  // the 20 prediction times of a planner decision (t + (k + 1/2) 0.5 s) on
  // the 0.5 s sample grid need only M + 19 = 69 distinct lags.
  WindParams wp;
  const Tabulated<KolmogorovKernel> table(KolmogorovKernel(wp), 50.0, 40.0);
  using Gp = GaussianProcess<Tabulated<KolmogorovKernel>>;
  Gp gp(table);  // M = 50
  GlidePath path(17);
  for (int i = 0; i < 80; ++i, path.advance())
    gp.observe(path.t, path.x, path.random_wind(0.1));
  const double t0 = path.t - 0.5;
  Gp::LagCache cache;
  std::vector<Gp::TimeSlice> cached(20);
  for (int k = 0; k < 20; ++k) gp.at_time(t0 + (k + 0.5) * 0.5, cached[k], cache);
  CHECK(cache.size() == 69);
  const CounterRng rng(8, RngDomain::user);
  bool same = true;
  for (int k = 0; k < 20; ++k) {
    const auto plain = gp.at_time(t0 + (k + 0.5) * 0.5);
    for (std::uint64_t q = 0; q < 20; ++q) {
      const Vec3 x = path.x + 4.0 * Vec3{rng.normal(q, 1), rng.normal(q, 2), rng.normal(q, 3)};
      same = same && plain.predict(x) == cached[k].predict(x);
    }
  }
  CHECK(same);
  // The lags recur at the next decision: the cache does not grow.
  gp.observe(path.t, path.x, path.random_wind(0.1));
  for (int k = 0; k < 20; ++k) gp.at_time(path.t + (k + 0.5) * 0.5, cached[k], cache);
  CHECK(cache.size() == 69);
  cache.clear();
  CHECK(cache.size() == 0);
}

// ---- variance against a fresh solve; calibration in a FourierWind ----

namespace {

// The oracle of variance(t, x): A built from the test's own record of the last
// M observations (not from the predictor's storage) and the kernel, with the
// nugget on the diagonal as the GP adds it (A_ii = K(0, 0) + nugget),
// factorised afresh by Eigen's LLT; var = sigma^2 (K(0,0) - |L^{-1} k*|^2).
template <class K>
struct FreshVariance {
  const K* kernel;
  std::vector<GpSample> samples;
  Eigen::LLT<Eigen::MatrixXd> llt;
  double cond = 0.0, lambda_min = 0.0;

  FreshVariance(const K& k, const std::deque<GpSample>& record, double nugget)
      : kernel(&k), samples(record.begin(), record.end()) {
    const int n = static_cast<int>(samples.size());
    Eigen::MatrixXd a(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        a(i, j) = k(norm(samples[i].x - samples[j].x), std::abs(samples[i].t - samples[j].t)) +
                  (i == j ? nugget : 0.0);
    llt.compute(a);
    REQUIRE(llt.info() == Eigen::Success);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(a, Eigen::EigenvaluesOnly);
    lambda_min = es.eigenvalues().minCoeff();
    cond = es.eigenvalues().maxCoeff() / lambda_min;
  }
  [[nodiscard]] double operator()(double t, const Vec3& x) const {
    const int n = static_cast<int>(samples.size());
    Eigen::VectorXd k(n);
    for (int i = 0; i < n; ++i)
      k[i] = (*kernel)(norm(x - samples[i].x), std::abs(t - samples[i].t));
    const Eigen::VectorXd v = llt.matrixL().solve(k);
    return kernel->variance() * ((*kernel)(0.0, 0.0) - v.squaredNorm());
  }
};

// Feeds `total` observations along a glide path to a GP with window M and,
// after each count in `checks`, compares variance(t, x) and
// at_time(t).variance(x) with FreshVariance at 40 random query points: near
// the samples (a random sample's position plus a normal offset of 1.5 l_c per
// axis, so never on a sample), at times uniform from 2 t_c before the oldest
// sample to `ahead` t_c after the newest one. Returns the largest relative
// difference seen; `tolerance` is the relative bound checked.
template <class K>
double check_variance_fresh(const K& kernel, int memory_samples, std::span<const int> checks,
                            double ahead, double tolerance, std::uint64_t seed) {
  GpParams p;
  p.memory_samples = memory_samples;
  GaussianProcess<K> gp(kernel, p);
  GlidePath path(seed);
  std::deque<GpSample> record;
  const CounterRng rng(seed + 1000, RngDomain::user);
  double worst = 0.0;
  int observed = 0;
  std::uint64_t q = 0;
  for (int target : checks) {
    for (; observed < target; ++observed, path.advance()) {
      const Vec3 w = path.random_wind(0.1);
      gp.observe(path.t, path.x, w);
      record.push_back({path.t, path.x, w});
      if (static_cast<int>(record.size()) > memory_samples) record.pop_front();
    }
    REQUIRE(gp.size() == static_cast<int>(record.size()));
    const FreshVariance<K> fresh(kernel, record, p.nugget);
    REQUIRE(fresh.cond < 1e4);  // the premise of the tolerance
    const double t_old = record.front().t, t_new = record.back().t;
    double worst_here = 0.0, smallest = std::numeric_limits<double>::infinity(), max_lag = 0.0;
    for (int k = 0; k < 40; ++k, ++q) {
      const double t = t_old - 2.0 + (t_new + ahead - t_old + 2.0) * rng.uniform(q, 1);
      const std::size_t at = std::min<std::size_t>(
          record.size() - 1, static_cast<std::size_t>(rng.uniform(q, 2) * record.size()));
      const Vec3 x =
          record[at].x + 1.5 * Vec3{rng.normal(q, 3), rng.normal(q, 4), rng.normal(q, 5)};
      max_lag = std::max({max_lag, t_new - t, t - t_old});
      const double expected = fresh(t, x);
      REQUIRE(expected > 0.0);
      smallest = std::min(smallest, expected / kernel.variance());
      const double v = gp.variance(t, x);
      const double vs = gp.at_time(t).variance(x);
      CAPTURE(target);
      CAPTURE(t);
      CHECK(std::abs(v - expected) <= tolerance * expected);
      CHECK(std::abs(vs - expected) <= tolerance * expected);
      worst_here = std::max({worst_here, std::abs(v - expected) / expected,
                             std::abs(vs - expected) / expected});
    }
    MESSAGE("after " << target << " observations (n = " << record.size() << "): cond(A) = "
                     << fresh.cond << ", max lag " << max_lag << ", smallest var / sigma^2 "
                     << smallest << ", max relative |var - fresh| = " << worst_here);
    worst = std::max(worst, worst_here);
  }
  return worst;
}

}  // namespace

TEST_CASE("variance(t, x) and at_time(t).variance(x) equal a fresh solve off the samples") {
  // Tolerance, relative to the variance: 1e-9. Both sides compute
  // q = k*^T A^{-1} k* (q <= 1) from A with cond(A) <= 1.7e3 on these paths
  // (printed: 3e2 .. 1.6e3 for both kernels, the SE one with l = 0.7 l_c;
  // REQUIREd below 1e4). A backward-stable Cholesky gets q to
  // ~n eps cond(A) q <= 2e-11 (n = 50); the GP's A^{-1} is a fresh inverse
  // updated at most 199 times, its drift held near the 1e-11 the slide tests
  // measure. The variance at these points is >= 0.12 sigma^2 (printed), so
  // the expected relative error is <~ 2e-10 (measured <= 2.4e-12). A
  // nugget in A that is off by 0.1% is caught (measured 1e-9 .. 4e-8); one
  // left out of A, or added back to the variance, is off by >= 1e-6.
  const int checks[] = {7, 50, 120, 199};
  SUBCASE("SquaredExponentialKernel") {
    const SquaredExponentialKernel kernel{0.7, 10.0, 0.01};
    const double worst = check_variance_fresh(kernel, 50, checks, 5.0, 1e-9, 41);
    MESSAGE("SE: max relative |var - fresh| = " << worst);
  }
  SUBCASE("Tabulated<KolmogorovKernel>") {
    WindParams wp;  // N = 64, tau_c = 32 s
    const Scales& s = wp.scales;
    const Tabulated<KolmogorovKernel> kernel(KolmogorovKernel(wp), s.length_to_nd(500.0),
                                             s.time_to_nd(30.0));
    // Lags up to 24.5 + 5 = 29.5 t_c: inside the table's t_max = 30.
    const double worst = check_variance_fresh(kernel, 50, checks, 5.0, 1e-9, 42);
    MESSAGE("Tabulated<KolmogorovKernel>: max relative |var - fresh| = " << worst);
  }
}

TEST_CASE("calibration in FourierWind: with the LatticeKernel prior E[error^2 / variance] = 1") {
  // N = 16, tau_c = 32 s, sigma = 1 m/s. In each field (its own seed) four
  // gliders, started 35 l_c apart (minimal periodic distance; each flies
  // 10 l_c), sample the wind every 0.5 s for 10 s (M = 20 samples, exact mode
  // sums, the field advancing by its exact OU transition between samples);
  // then the wind 2 s after the last sample is predicted (a) 2 s further
  // along each path and (b) at a random point ~2 l_c per axis off its last
  // position. If the prior is the field's covariance, error / sqrt(variance)
  // is N(0, 1) whatever the geometry, so E[error^2 / variance] = 1.
  // LatticeKernel is that covariance averaged over directions (the lattice's
  // own shells); the continuum KolmogorovKernel is not. The 4 gliders x 2
  // points x 3 components of one field share the field (and per glider the
  // geometry), so they are averaged per field and the standard error comes
  // from the independent per-field means.
  WindParams wp;
  wp.n = 16;
  wp.tau_c = 32.0;
  const LatticeKernel lattice(wp);
  const Tabulated<KolmogorovKernel> continuum(KolmogorovKernel(wp), 50.0, 30.0);
  GpParams gp_params;
  gp_params.memory_samples = 20;
  constexpr int fields = 128, gliders = 4;
  constexpr double lead = 2.0;
  const CounterRng rng(77, RngDomain::user);
  std::vector<double> ratio_lattice(fields), ratio_continuum(fields), difference(fields);
  std::vector<int> time_mismatch(fields, 0);
  // One field per iteration, in parallel: every field is independent and its
  // results land in its own slots (no doctest assertion inside the region).
  // Inside the region FourierWind::advance runs serially, which for N = 16
  // is much faster than one parallel region per 0.5 s step.
#if defined(_OPENMP)
#pragma omp parallel for schedule(dynamic)
#endif
  for (int f = 0; f < fields; ++f) {
    const auto uf = static_cast<std::uint64_t>(f);
    WindParams fp = wp;
    fp.seed = 9000 + uf;
    FourierWind wind(fp);
    const double box = wind.box_length();
    const Vec3 shift{box * rng.uniform(uf, 1), box * rng.uniform(uf, 2), box * rng.uniform(uf, 3)};
    const Vec3 corners[gliders] = {{0.0, 0.0, 0.0}, {0.5, 0.5, 0.0}, {0.5, 0.0, 0.5}, {0.0, 0.5, 0.5}};
    std::vector<GlidePath> paths;
    std::vector<GaussianProcess<LatticeKernel>> gl;
    std::vector<GaussianProcess<Tabulated<KolmogorovKernel>>> gc;
    for (int g = 0; g < gliders; ++g) {
      paths.emplace_back(5000 + gliders * uf + static_cast<std::uint64_t>(g),
                         shift + box * corners[g]);
      gl.emplace_back(lattice, gp_params);
      gc.emplace_back(continuum, gp_params);
    }
    std::vector<Vec3> xs(gliders), ws(gliders);
    for (int i = 0; i < gp_params.memory_samples; ++i) {
      if (i > 0) {
        for (auto& p : paths) p.advance();
        wind.advance(0.5);
      }
      if (std::abs(wind.time() - paths[0].t) > 1e-12) time_mismatch[f] = 1;
      for (int g = 0; g < gliders; ++g) xs[g] = paths[g].x;
      wind.velocities(xs, ws);
      for (int g = 0; g < gliders; ++g) {
        gl[g].observe(paths[g].t, xs[g], ws[g]);
        gc[g].observe(paths[g].t, xs[g], ws[g]);
      }
    }
    wind.advance(lead);
    const double t = paths[0].t + lead;
    std::vector<Vec3> targets, truth(2 * gliders);
    for (int g = 0; g < gliders; ++g) {
      const std::uint64_t q = gliders * uf + static_cast<std::uint64_t>(g);
      targets.push_back(paths[g].x + lead * paths[g].velocity());
      targets.push_back(paths[g].x +
                        2.0 * Vec3{rng.normal(q, 4), rng.normal(q, 5), rng.normal(q, 6)});
    }
    wind.velocities(targets, truth);
    double rl = 0.0, rc = 0.0;
    for (int j = 0; j < 2 * gliders; ++j) {
      const auto& l = gl[static_cast<std::size_t>(j / 2)];
      const auto& c = gc[static_cast<std::size_t>(j / 2)];
      rl += norm_squared(l.predict(t, targets[j]) - truth[j]) / l.variance(t, targets[j]);
      rc += norm_squared(c.predict(t, targets[j]) - truth[j]) / c.variance(t, targets[j]);
    }
    rl /= 6.0 * gliders;
    rc /= 6.0 * gliders;
    ratio_lattice[f] = rl;
    ratio_continuum[f] = rc;
    difference[f] = rc - rl;
  }
  CHECK(std::count(time_mismatch.begin(), time_mismatch.end(), 1) == 0);
  const test::MeanSe l = test::mean_se(ratio_lattice);
  const test::MeanSe c = test::mean_se(ratio_continuum);
  const test::MeanSe d = test::mean_se(difference);
  MESSAGE("E[error^2 / variance], " << fields << " fields x " << gliders
                                    << " gliders: LatticeKernel " << l.mean << " +- " << l.se
                                    << ", KolmogorovKernel " << c.mean << " +- " << c.se
                                    << ", paired difference " << d.mean << " +- " << d.se);
  // Measured 1.062 +- 0.028 here (1024 fields: 1.015 +- 0.010).
  CHECK(std::abs(l.mean - 1.0) <= 4.0 * l.se);
  // The continuum prior (less correlated than the lattice's: K = 1/2 at a
  // shorter distance) over-states the variance: measured 0.785 +- 0.021,
  // paired difference -0.277 +- 0.010 (1024 fields: 0.739 +- 0.008 and
  // -0.276 +- 0.004), i.e. ~27 SE; asserted at 5 SE.
  CHECK(c.mean <= 1.0 - 5.0 * c.se);
  CHECK(d.mean <= -5.0 * d.se);
}
