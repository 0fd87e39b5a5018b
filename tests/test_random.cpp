// Counter-based random numbers: the transcendental kernels used by the
// Box-Muller transform, the stream's independence of how it is split, the
// raw Philox against its published known answers and recorded outputs.

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <type_traits>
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

TEST_CASE("the raw Philox4x64-10 matches Random123's published known-answer vectors") {
  // Random123's kat_vectors file (examples/kat_vectors of the Random123
  // distribution; Debian's librandom123-dev ships the headers only), the
  // three philox4x64 10 lines: counter, key -> output. CounterRng::Engine is
  // r123::Philox4x64 (= Philox4x64_R<10>).
  struct Kat {
    r123::Philox4x64::ctr_type ctr;
    r123::Philox4x64::key_type key;
    std::array<std::uint64_t, 4> out;
  };
  const std::uint64_t ones = ~0ULL;
  const Kat kats[] = {
      {{{0, 0, 0, 0}},
       {{0, 0}},
       {0x16554d9eca36314cULL, 0xdb20fe9d672d0fdcULL, 0xd7e772cee186176bULL, 0x7e68b68aec7ba23bULL}},
      {{{ones, ones, ones, ones}},
       {{ones, ones}},
       {0x87b092c3013fe90bULL, 0x438c3c67be8d0224ULL, 0x9cc7d7c69cd777b6ULL, 0xa09caebf594f0ba0ULL}},
      {{{0x243f6a8885a308d3ULL, 0x13198a2e03707344ULL, 0xa4093822299f31d0ULL, 0x082efa98ec4e6c89ULL}},
       {{0x452821e638d01377ULL, 0xbe5466cf34e90c6cULL}},
       {0xa528f45403e61d95ULL, 0x38c72dbd566e9788ULL, 0xa5a1610e72fd18b5ULL, 0x57bd43b5e52b7fe6ULL}},
  };
  static_assert(std::is_same_v<CounterRng::Engine, r123::Philox4x64_R<10>>);
  for (const Kat& k : kats) {
    CounterRng::Engine engine;
    const auto r = engine(k.ctr, k.key);
    CAPTURE(k.out[0]);
    for (std::size_t i = 0; i < 4; ++i) CHECK(r.v[i] == k.out[i]);
  }
  // CounterRng is that engine keyed by (seed, domain) at counter (c0..c3).
  const CounterRng zero(0, std::uint64_t{0});
  CHECK(zero.bits(0, 0, 0, 0) == kats[0].out);
  const CounterRng pi(0x452821e638d01377ULL, 0xbe5466cf34e90c6cULL);
  CHECK(pi.bits(0x243f6a8885a308d3ULL, 0x13198a2e03707344ULL, 0xa4093822299f31d0ULL,
                0x082efa98ec4e6c89ULL) == kats[2].out);
}

TEST_CASE("CounterRng's streams are pinned: recorded outputs of this implementation") {
  // Recorded values of this implementation (Philox4x64-10 keyed by
  // (seed, domain constant); not an external reference): any change
  // of the key layout, the domain constants, the counter order or the
  // uniform's bit extraction changes every study's fields, starts and
  // playouts, and fails here. bits() and uniform() are exact (integer
  // operations and a scaling by 2^-53), so they are compared exactly;
  // normal() goes through the log / sqrt / sincos kernels, whose last bits
  // depend on floating-point contraction (FMA) in the build: tolerance 1e-14
  // (the kernels are accurate to a few ulp, tests above).
  struct Pin {
    std::uint64_t seed;
    RngDomain domain;
    std::array<std::uint64_t, 4> counter;
    std::array<std::uint64_t, 4> bits;
    double uniform;  // uniform(counter[0], counter[1], counter[2]) (counter[3] = 0)
    double normal;   // normal(counter[0], counter[1], counter[2])
  };
  const Pin pins[] = {
      {0, RngDomain::user, {0, 0, 0, 0},
       {0x0d723c5aadb7ba27ULL, 0xffa039c8bc3d8bb7ULL, 0xd2cb3b02536de170ULL, 0xab7a2c94259d28bfULL},
       0x1.ae478b55b6f7p-5, 0x1.36b6520a214ccp+1},
      {1, RngDomain::planner, {0, 5, 17, 2},
       {0x350011c7d323c3d0ULL, 0xbc8572bed631c67cULL, 0x78f3556a73266603ULL, 0x8248762566bbf6d8ULL},
       0x1.fc04993398b7cp-2, -0x1.2ed0237f31374p+0},
      {42, RngDomain::wind_initial, {123456789, 3, 0, 0},
       {0x2971157b3aa3cdd3ULL, 0xb84e34e102a8932dULL, 0xb0ac5de168d1135cULL, 0x811eb565091fe5d9ULL},
       0x1.4b88abd9d51e4p-3, -0x1.35844f1ac583ap+1},
      {0xdeadbeefULL, RngDomain::policy, {~0ULL, 1, 2, 3},
       {0xf4cc1bf4645a189aULL, 0x42d7a6b55065381eULL, 0x86c28d1d54c14a62ULL, 0xcc6aaed7236c2c7dULL},
       0x1.9ccbad9b9fe4ep-2, -0x1.574ac573268fap-4},
  };
  for (const Pin& p : pins) {
    CAPTURE(p.seed);
    const CounterRng rng(p.seed, p.domain);
    const auto& c = p.counter;
    CHECK(rng.bits(c[0], c[1], c[2], c[3]) == p.bits);
    CHECK(rng.uniform(c[0], c[1], c[2]) == p.uniform);
    CHECK(rng.normal(c[0], c[1], c[2]) == doctest::Approx(p.normal).epsilon(1e-14));
  }
}
