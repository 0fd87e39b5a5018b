// Counter-based random numbers: the transcendental kernels used by the
// Box-Muller transform and the stream's independence of how it is split.

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "support.hpp"

using namespace soaring;

TEST_CASE("log_positive matches std::log to a few ulp on (0, 1]") {
  const CounterRng rng(1, RngDomain::user);
  double worst = 0.0;
  for (std::uint64_t i = 0; i < 100000; ++i) {
    const double u = detail::u01_open_closed(rng.bits(i)[0]);
    const double ref = std::log(u);
    const double err = std::abs(detail::log_positive(u) - ref);
    // absolute error relative to max(|log u|, 1): the series is accurate to ~1e-16
    worst = std::max(worst, err / std::max(1.0, std::abs(ref)));
  }
  CHECK(worst < 1e-14);
  CHECK(detail::log_positive(1.0) == doctest::Approx(0.0).epsilon(1e-300));
  CHECK(detail::log_positive(0x1.0p-53) == doctest::Approx(-53.0 * std::numbers::ln2));
}

TEST_CASE("sincos_turns matches std::sin and std::cos of 2 pi v") {
  double worst = 0.0;
  for (int i = 0; i <= 100000; ++i) {
    const double v = i / 100001.0;
    const detail::SinCos sc = detail::sincos_turns(v);
    worst = std::max(worst, std::abs(sc.sin - std::sin(2.0 * std::numbers::pi * v)));
    worst = std::max(worst, std::abs(sc.cos - std::cos(2.0 * std::numbers::pi * v)));
  }
  // std::sin(2 pi v) itself carries the rounding of 2 pi v (~4e-16 near v = 1).
  CHECK(worst < 2e-15);
}

TEST_CASE("sqrt_nonnegative matches std::sqrt") {
  const CounterRng rng(2, RngDomain::user);
  double worst = 0.0;
  for (std::uint64_t i = 0; i < 100000; ++i) {
    const double x = 40.0 * detail::u01_open_closed(rng.bits(i)[0]);  // -2 log u spans [0, 74]
    worst = std::max(worst, std::abs(detail::sqrt_nonnegative(x) / std::sqrt(x) - 1.0));
  }
  CHECK(worst < 4e-16);  // ~1 ulp after the Heron correction
  CHECK(detail::sqrt_nonnegative(0.0) < 1e-149);
}

TEST_CASE("normals: moments, and the same numbers however the range is split") {
  const CounterRng rng(7, RngDomain::user);
  const std::size_t n = 200000;
  std::vector<double> all(n);
  rng.normals(0, all, 3, 4);
  double m1 = 0.0, m2 = 0.0, m4 = 0.0;
  for (double z : all) {
    m1 += z;
    m2 += z * z;
    m4 += z * z * z * z;
  }
  m1 /= n;
  m2 /= n;
  m4 /= n;
  // Standard errors for n = 2e5: mean 1/sqrt(n) = 2.2e-3, variance sqrt(2/n) = 3.2e-3,
  // fourth moment sqrt(96/n) = 2.2e-2. Bounds are ~4.5 standard errors.
  CHECK(std::abs(m1) < 0.01);
  CHECK(std::abs(m2 - 1.0) < 0.015);
  CHECK(std::abs(m4 - 3.0) < 0.1);

  // Pieces starting anywhere (not only at multiples of 4) give identical numbers.
  std::vector<double> piece(1001);
  rng.normals(12345, piece, 3, 4);
  for (std::size_t i = 0; i < piece.size(); ++i) REQUIRE(piece[i] == all[12345 + i]);
  for (std::uint64_t j : {0ULL, 1ULL, 2ULL, 3ULL, 99999ULL}) CHECK(rng.normal(j, 3, 4) == all[j]);

  // Another counter line or seed gives other numbers.
  std::vector<double> other(16);
  rng.normals(0, other, 3, 5);
  CHECK(other[0] != all[0]);
  CounterRng(8, RngDomain::user).normals(0, other, 3, 4);
  CHECK(other[0] != all[0]);
}
