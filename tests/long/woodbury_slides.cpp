// Long tests (ctest label "long", excluded from the presets' test runs and
// from CI; run them with `ctest --test-dir build/release -L long`).
// docs/gaussian_process.md#measured-accuracy-teststest_gpcpp.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "soaring/core/random.hpp"
#include "soaring/kernel/kolmogorov.hpp"
#include "soaring/kernel/tabulated.hpp"
#include "soaring/predict/gaussian_process.hpp"
#include "soaring/wind/params.hpp"

using namespace soaring;

namespace {

// 10^6 slides of an M = 50 window along a random glide (0.5 s, ~10 m per
// sample, random turns, so that A changes in every row), with a smooth
// synthetic wind as the samples' values. Every 10^5 slides (the last after
// 10^6 + 137),
// the window's mean and variance at off-sample points are compared with a
// copy refactorised from scratch (LLT of A): A^{-1} is accurate to
// ~cond(A) eps ~ 1e-8 by the nugget's bound (docs/gaussian_process.md), so
// 1e-8 relative to the wind scale (1) and to the prior variance (sigma^2 = 1)
// is the promise; drift in the updates would break it.
template <class Gp>
void slide(Gp& gp, std::uint64_t slides) {
  const CounterRng rng(17, RngDomain::user);
  Vec3 x{0.0, 0.0, 0.0};
  double heading = 0.0, t = 0.0;
  double worst_mean = 0.0, worst_var = 0.0;
  const auto wind = [](const Vec3& p, double tt) {
    return Vec3{std::sin(0.7 * p.x + 0.1 * tt), std::cos(0.5 * p.y), std::sin(0.3 * (p.x + p.z))};
  };
  for (std::uint64_t i = 0; i < slides; ++i) {
    gp.observe(t, x, wind(x, t));
    heading += 0.6 * (rng.uniform(i, 0) - 0.5);
    x += Vec3{std::cos(heading), std::sin(heading), 0.1 * (rng.uniform(i, 1) - 0.5)} * 0.5;
    t += 0.5;
    // 137 updates after a multiple of 100000 (and of refactor_every = 200):
    // the default window is then 137 updates away from its last periodic
    // refactorisation, not just refactorised.
    if ((i + 1) % 100000 != 137) continue;
    Gp fresh = gp;
    fresh.refactor();
    for (std::uint64_t q = 0; q < 16; ++q) {
      const Vec3 p = x + Vec3{rng.uniform(i, 10 + q) - 0.5, rng.uniform(i, 30 + q) - 0.5,
                              0.2 * (rng.uniform(i, 50 + q) - 0.5)} * 4.0;
      const double tq = t + 2.0 * rng.uniform(i, 70 + q);
      worst_mean = std::max(worst_mean, norm(gp.predict(tq, p) - fresh.predict(tq, p)));
      worst_var = std::max(worst_var, std::abs(gp.variance(tq, p) - fresh.variance(tq, p)));
    }
  }
  MESSAGE("after " << slides << " slides: max |d mean| = " << worst_mean
                   << ", max |d variance| = " << worst_var);
  CHECK(worst_mean < 1e-8);
  CHECK(worst_var < 1e-8);
}

}  // namespace

TEST_CASE("the Woodbury window after 10^6 slides matches a fresh factorisation to 1e-8") {
  WindParams wp;  // N = 64, tau_c = 32 s
  const Tabulated<KolmogorovKernel> table(KolmogorovKernel(wp), 60.0, 40.0);
  SUBCASE("default guards (periodic refactorisation every 200 updates)") {
    GaussianProcess<Tabulated<KolmogorovKernel>> gp(table, GpParams{});
    slide(gp, 1000137);
  }
  SUBCASE("no periodic refactorisation: the drift guard alone") {
    GpParams p;
    p.refactor_every = 1 << 30;
    GaussianProcess<Tabulated<KolmogorovKernel>> gp(table, p);
    slide(gp, 1000137);
  }
}
