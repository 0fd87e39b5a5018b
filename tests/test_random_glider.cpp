// The random glider: bank moves, RandomPlanner, NoInformation, and the
// climb-rate statistic (docs/dynamics.md#the-random-glider).

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "support.hpp"

using namespace soaring;

TEST_CASE("climb_rate is the least-squares slope inside the window") {
  // A linear series inside the window is reproduced to rounding; samples
  // outside the window (here a jump before t = 200) are ignored.
  std::vector<double> t, z;
  for (int i = 0; i <= 1000; ++i) {
    t.push_back(0.5 * i);
    z.push_back(i * 0.5 < 200.0 ? 100.0 : 3.0 - 0.7 * (0.5 * i));  // jump before the window
  }
  CHECK(climb_rate(t, z, 200.0, 500.0) == doctest::Approx(-0.7).epsilon(1e-12));
  // Oracle: on a grid symmetric about its mean m, the least-squares slope of
  // t^2 is exactly 2 m (the odd central moment vanishes); m = 0.5 here.
  std::vector<double> tt, yy;
  for (int i = 0; i <= 10; ++i) {
    tt.push_back(0.1 * i);
    yy.push_back(0.01 * i * i);
  }
  CHECK(climb_rate(tt, yy, 0.0, 1.0) == doctest::Approx(1.0).epsilon(1e-12));
  CHECK_THROWS_AS(climb_rate(t, z, 600.0, 700.0), soaring::invalid_argument);
  std::vector<double> short_z(3);
  CHECK_THROWS_AS(climb_rate(t, short_z, 0.0, 1.0), soaring::invalid_argument);
}

TEST_CASE("climb_rate rounds as written on every build: one FMA per product") {
  // The bits of a fitted climb rate are compared across builds and machines
  // (committed task files continued elsewhere), so the fit does not leave
  // the fusing of its products to the compiler (core/arithmetic.hpp). The
  // oracle is the same sums written with std::fma, on 16 series (a sinking,
  // wobbling glider). Fused and unfused sums give different slopes in the
  // last bits for about a third of them, which the last check confirms: a fit
  // that rounded its products first would fail the first check there.
  int differ = 0;
  for (int k = 1; k <= 16; ++k) {
    std::vector<double> t, z;
    for (int i = 0; i <= 1000; ++i) {
      t.push_back(0.5 * i);
      z.push_back(300.0 - 0.83 * (0.5 * i) + 7.1 * std::sin((1.0 + 0.01 * k) * i));
    }
    double n = 0.0, mt = 0.0, mz = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= 200.0 && t[i] <= 500.0) {
        n += 1.0;
        mt += t[i];
        mz += z[i];
      }
    mt /= n;
    mz /= n;
    double stz = 0.0, stt = 0.0, stz2 = 0.0, stt2 = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i)
      if (t[i] >= 200.0 && t[i] <= 500.0) {
        const double dt = t[i] - mt;
        stz = std::fma(dt, z[i] - mz, stz);
        stt = std::fma(dt, dt, stt);
        stz2 += detail::rounded_product(dt, z[i] - mz);
        stt2 += detail::rounded_product(dt, dt);
      }
    CAPTURE(k);
    CHECK(climb_rate(t, z, 200.0, 500.0) == stz / stt);
    differ += stz2 / stt2 != stz / stt ? 1 : 0;
  }
  CHECK(differ > 0);
}

TEST_CASE("rounded_product is never fused into the addition it feeds") {
  // (1 + 2^-30)^2 = 1 + 2^-29 + 2^-60: rounded to double it is 1 + 2^-29,
  // so adding -1 gives exactly 2^-29; one FMA would keep the 2^-60.
  const double a = 1.0 + std::ldexp(1.0, -30);
  CHECK(detail::rounded_product(a, a) + -1.0 == std::ldexp(1.0, -29));
  CHECK(std::fma(a, a, -1.0) == std::ldexp(1.0, -29) + std::ldexp(1.0, -60));
}

TEST_CASE("allowed moves stay inside the bank limit") {
  CHECK(allowed_moves(0, 4).count == 3);
  CHECK(allowed_moves(4, 4).count == 2);
  CHECK(allowed_moves(4, 4).move[1] == 0);
  CHECK(allowed_moves(-4, 4).move[0] == 0);
  CHECK(allowed_moves(0, 0).count == 1);
}

TEST_CASE("the random policy's bank walk is uniform over the nine levels") {
  // 4e5 decisions of one glider. The walk mixes in ~40 decisions, so there are
  // ~1e4 effectively independent samples: the SD of a level's frequency is
  // ~sqrt(p (1 - p) / 1e4) = 0.003 against p = 1/9 = 0.111; bound 0.012 (4 SD).
  const GliderParams params;
  const Glider glider(params);
  const RandomPlanner policy(glider, 5, 0);
  const NoInformation none;
  GliderState s;
  std::vector<double> count(9, 0.0);
  const int n = 400000;
  for (int k = 0; k < n; ++k) {
    const int move = policy.decide(s, none, 0.0, static_cast<std::uint64_t>(k)).move;
    glider.apply(s, move);
    const int level = bank_level(s, params);
    REQUIRE(std::abs(level) <= 4);
    count[level + 4] += 1.0;
  }
  for (double c : count) CHECK(std::abs(c / n - 1.0 / 9.0) < 0.012);
  // Same seed, glider and decision: same move; another glider: another sequence.
  const RandomPlanner again(glider, 5, 0), other(glider, 5, 1);
  int same = 0, differ = 0;
  const auto move = [&](const RandomPlanner<Glider>& p, std::uint64_t k) {
    return p.decide(GliderState{}, none, 0.0, k).move;
  };
  for (std::uint64_t k = 0; k < 200; ++k) {
    same += move(policy, k) == move(again, k);
    differ += move(policy, k) != move(other, k);
  }
  CHECK(same == 200);
  CHECK(differ > 50);
}

TEST_CASE("in still air the random glider sinks 0.80 +- 0.02 m/s") {
  // docs/model.md#check-values: the bank random walk's uniform distribution over the levels sinks
  // about 0.80 m/s. 100 gliders x 500 s, climb rate from 200 to 500 s; the
  // spread between gliders is ~0.04 m/s, so the mean's SE is ~0.004 m/s.
  const GliderParams params;
  const Glider glider(params);
  const NoInformation none;
  std::vector<double> sinks;
  for (std::uint64_t g = 0; g < 100; ++g) {
    const RandomPlanner policy(glider, 17, g);
    const CounterRng init(17, RngDomain::glider_initial);
    const double heading = 2.0 * std::numbers::pi * init.uniform(g);
    GliderState s;  // paper start: horizontal 10 m/s, uniform heading, bank 0
    s.velocity = {std::cos(heading), std::sin(heading), 0.0};
    std::vector<double> t, z;
    double time = 0.0;
    for (std::uint64_t k = 0; k < 1000; ++k) {  // 1000 decisions of 0.5 s
      t.push_back(time);
      z.push_back(s.position.z);
      glider.apply(s, policy.decide(s, none, time, k).move);
      for (int i = 0; i < params.steps_per_decision(); ++i) {
        s = glider.step(s, time, 0.05, test::still_air);
        time += 0.05;
      }
    }
    t.push_back(time);
    z.push_back(s.position.z);
    sinks.push_back(-10.0 * climb_rate(t, z, 200.0, 500.0));  // m/s
  }
  const auto [mean, se] = test::mean_se(sinks);
  MESSAGE("random glider in still air: sink " << mean << " +- " << se << " m/s (100 gliders)");
  CHECK(se < 0.007);
  CHECK(std::abs(mean - 0.80) <= 0.02);
}
