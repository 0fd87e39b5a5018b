// The kinematic turbulence model (docs/wind.md): FourierWind.

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "support.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

using namespace soaring;
using soaring::test::make_wind;

namespace {

// Spatial mean of w_i^2 over the box, by Parseval: sum over the full lattice of |c|^2.
double spatial_variance(const FourierWind& w, int c) {
  const auto re = w.real_part(c);
  const auto im = w.imag_part(c);
  double s = 0.0;
  for (std::size_t i = 0; i < re.size(); ++i) s += 2.0 * (re[i] * re[i] + im[i] * im[i]);
  return s;
}

double field_rms(const FourierWind& w) {
  return std::sqrt((spatial_variance(w, 0) + spatial_variance(w, 1) + spatial_variance(w, 2)) /
                   3.0);
}

}  // namespace

TEST_CASE("the field is real and velocity() equals the full complex Fourier sum") {
  for (int n : {8, 16, 64}) {
    CAPTURE(n);
    const auto w = make_wind(n, 11);
    const double rms = field_rms(w);
    const auto pts = test::random_points(n == 64 ? 3 : 20, w.box_length(), 5);
    for (const Vec3& x : pts) {
      const Vec3 v = w.velocity(x);
      for (int c = 0; c < 3; ++c) {
        const std::complex<double> full = test::full_sum(w, c, x);
        // Rounding of a sum of ~n^3 unit-phase terms: a few 1e-16 times sqrt(n^3)
        // in units of the field's RMS; 1e-12 leaves a wide margin.
        CHECK(std::abs(full.imag()) < 1e-12 * rms);
        CHECK(std::abs(full.real() - v[c]) < 1e-12 * rms);
      }
    }
  }
}

TEST_CASE("batch evaluation equals point evaluation; the field is periodic") {
  const auto w = make_wind(32, 3);
  const double rms = field_rms(w);
  const double box = w.box_length();
  // 37 points: full tiles of 8 plus a ragged tail exercise every kernel width.
  const auto pts = test::random_points(37, box, 9);
  std::vector<Vec3> out(pts.size());
  w.velocities(pts, out);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Vec3 v = w.velocity(pts[i]);
    // Same arithmetic per point; only FMA contraction may differ between kernels.
    CHECK(norm(out[i] - v) < 1e-14 * rms);
    const Vec3 shifted = pts[i] + Vec3{box, -2.0 * box, 3.0 * box};
    // The shifted point is reduced back into the box with a rounding of ~box * eps.
    CHECK(norm(w.velocity(shifted) - v) < 1e-12 * rms);
  }
  std::vector<Vec3> wrong(3);
  CHECK_THROWS_AS(w.velocities(pts, wrong), soaring::invalid_argument);
}

TEST_CASE("ensemble per-component variance is sigma^2") {
  // One field's spatial variance scatters by ~20% (the lowest shell holds 28% of
  // the variance), so the ensemble needs many fields: 400 fields of N = 32 give a
  // standard error of ~1% of sigma^2.
  for (double sigma : {1.0, 0.5}) {
    CAPTURE(sigma);
    std::vector<double> v[3];
    for (std::uint64_t seed = 0; seed < 400; ++seed) {
      const auto w = make_wind(32, 1000 + seed, 32.0, sigma);
      for (int c = 0; c < 3; ++c) v[c].push_back(spatial_variance(w, c));
    }
    const double s2 = std::pow(sigma / 10.0, 2);  // non-dimensional (v_c = 10 m/s)
    for (int c = 0; c < 3; ++c) {
      const auto [mean, se] = test::mean_se(v[c]);
      MESSAGE("sigma " << sigma << " component " << c << ": ensemble variance / sigma^2 = "
                       << mean / s2 << " +- " << se / s2);
      CHECK(se < 0.02 * s2);                 // sharp enough to mean something
      CHECK(std::abs(mean - s2) < 3.0 * se);  // unbiased
    }
  }
}

TEST_CASE("the expected variance is exactly sigma^2 by construction") {
  // sum over the full lattice of P_n equals sigma^2 (numerical normalisation).
  const auto w = make_wind(64, 1);
  const int k = w.lattice().kmax();
  double sum = 0.0;
  for (int nx = -k; nx <= k; ++nx)
    for (int ny = -k; ny <= k; ++ny)
      for (int nz = -k; nz <= k; ++nz) sum += w.mode_variance(nx, ny, nz);
  CHECK(sum == doctest::Approx(0.01).epsilon(1e-12));
  CHECK(w.mode_variance(0, 0, 0) == 0.0);
  // Kolmogorov scaling between two modes: P ratio (|n1|/|n2|)^(-11/3).
  CHECK(w.mode_variance(2, 0, 0) / w.mode_variance(1, 0, 0) ==
        doctest::Approx(std::pow(2.0, -11.0 / 3.0)).epsilon(1e-12));
  // tau(k) = tau_c (l_c k)^(-2/3) with k = 2 pi |n| / B.
  const double kk = 2.0 * std::numbers::pi * 3.0 / 500.0 * 10.0;
  CHECK(w.mode_time_scale(3, 0, 0) == doctest::Approx(32.0 * std::pow(kk, -2.0 / 3.0)));
}

TEST_CASE("shell energy spectrum follows k^(-5/3), at t = 0 and after 100 s") {
  // Inertial range: shells 4 to 24 of N = 64 (below 4 the shells hold few
  // modes; above 24 the cube's corners truncate the shells before N/2 - 1 = 31).
  auto w = make_wind(64, 21, 16.0);
  const auto check_slope = [&](const std::string& when) {
    const ShellSpectrum s = shell_spectrum(w);
    std::vector<double> lk, le;
    for (std::size_t i = 0; i < s.k.size(); ++i) {
      const double shell = s.k[i] * 500.0 / (2.0 * std::numbers::pi);
      if (shell >= 3.5 && shell <= 24.5) {
        lk.push_back(std::log(s.k[i]));
        le.push_back(std::log(s.energy[i]));
      }
    }
    REQUIRE(lk.size() == 21);
    const double slope = test::slope(lk, le);
    MESSAGE("shell spectrum slope over shells 4-24 at " << when << ": " << slope);
    CHECK(slope >= -1.75);
    CHECK(slope <= -1.58);
  };
  check_slope("t = 0");
  for (int i = 0; i < 100; ++i) w.advance(1.0);  // 100 s at t_c = 1 s
  CHECK(w.time() == doctest::Approx(100.0));
  check_slope("t = 100 s");
}

TEST_CASE("mode autocorrelation is exp(-t / tau(k)) for any step size") {
  // Estimator over the live modes of one field with |n|^2 = q:
  //   rho = mean Re(c(t) conj c(0)) / P,  E rho = exp(-t / tau_q),
  // each term having variance <= 1, so the standard error is <= 1/sqrt(count).
  const double tau_c = 16.0;
  auto w = make_wind(32, 77, tau_c);
  const auto copy_modes = [](const FourierWind& f) {
    std::vector<std::complex<double>> c;
    for (int comp = 0; comp < 3; ++comp)
      for (std::size_t i = 0; i < f.real_part(comp).size(); ++i)
        c.emplace_back(f.real_part(comp)[i], f.imag_part(comp)[i]);
    return c;
  };
  const auto c0 = copy_modes(w);
  const auto n2 = w.squared_index();
  const std::size_t size = n2.size();
  const auto check_lag = [&](double lag) {
    const auto ct = copy_modes(w);
    for (int q : {1, 4, 25, 100, 200}) {
      double sum = 0.0;
      std::size_t count = 0;
      const double p = w.spectrum().variance(q);
      for (int comp = 0; comp < 3; ++comp)
        for (std::size_t i = 0; i < size; ++i)
          if (static_cast<int>(n2[i]) == q) {
            const std::size_t j = comp * size + i;
            sum += (ct[j] * std::conj(c0[j])).real() / p;
            ++count;
          }
      REQUIRE(count > 0);
      const double rho = sum / count;
      const double expected = std::exp(-lag / w.spectrum().time_scale(q));
      CAPTURE(q);
      CAPTURE(lag);
      CAPTURE(count);
      CHECK(std::abs(rho - expected) < 4.0 / std::sqrt(static_cast<double>(count)));
    }
  };
  for (int i = 0; i < 10; ++i) w.advance(0.5);  // ten small steps: 5 s
  check_lag(5.0);
  w.advance(15.0);  // one large step: 20 s in all
  check_lag(20.0);

  // Pooled over all shells the estimator is sharp: the mean of
  // (rho_n - exp(-t/tau_n)) over ~50k live modes has SE ~ 0.005.
  const auto ct = copy_modes(w);
  double resid = 0.0;
  std::size_t count = 0;
  for (int comp = 0; comp < 3; ++comp)
    for (std::size_t i = 0; i < size; ++i) {
      const int q = static_cast<int>(n2[i]);
      if (q == 0 || w.spectrum().variance(q) == 0.0) continue;
      const std::size_t j = comp * size + i;
      resid += (ct[j] * std::conj(c0[j])).real() / w.spectrum().variance(q) -
               std::exp(-20.0 / w.spectrum().time_scale(q));
      ++count;
    }
  CHECK(std::abs(resid / count) < 4.0 / std::sqrt(static_cast<double>(count)));
}

TEST_CASE("the lowest shells' autocorrelation over 2000 fields is exp(-t / tau_q) within 4 SE") {
  // The lowest shells hold few modes per field (|n|^2 = 1: 3 stored modes per
  // component), so one field cannot test their time scales; 1000 fields of
  // N = 8 can (tau_q depends on |k| alone, not on N). Per live mode,
  //   r = Re(c(t) conj c(0)) / P,   E r = rho = exp(-t / tau_q),
  // and with c(t) = rho c(0) + sqrt(1 - rho^2) xi (the exact OU transition),
  // Var r = rho^2 Var(|c0|^2 / P) + (1 - rho^2) E|c0|^2 E|xi|^2 / (2 P^2)
  //       = rho^2 + (1 - rho^2) / 2 = (1 + rho^2) / 2:
  // the standard error of the mean of `count` terms is sqrt((1 + rho^2) / (2 count)).
  const double tau_c = 16.0;
  const int fields = 2000;
  const int shells[] = {1, 2, 3, 4, 5, 6};
  struct Sum {
    double lag5 = 0.0, lag20 = 0.0;
    std::size_t count = 0;
  };
  std::vector<Sum> sums(std::size(shells));
  auto probe = make_wind(8, 1, tau_c);
  const auto n2 = probe.squared_index();
  for (int f = 0; f < fields; ++f) {
    auto w = make_wind(8, 1000 + static_cast<std::uint64_t>(f), tau_c);
    std::vector<std::complex<double>> c0;
    for (int comp = 0; comp < 3; ++comp)
      for (std::size_t i = 0; i < n2.size(); ++i)
        c0.emplace_back(w.real_part(comp)[i], w.imag_part(comp)[i]);
    const auto accumulate = [&](double Sum::*lag) {
      for (std::size_t s = 0; s < std::size(shells); ++s) {
        const double p = w.spectrum().variance(shells[s]);
        for (int comp = 0; comp < 3; ++comp)
          for (std::size_t i = 0; i < n2.size(); ++i)
            if (static_cast<int>(n2[i]) == shells[s]) {
              const std::complex<double> ct(w.real_part(comp)[i], w.imag_part(comp)[i]);
              sums[s].*lag += (ct * std::conj(c0[comp * n2.size() + i])).real() / p;
              if (lag == &Sum::lag5) ++sums[s].count;
            }
      }
    };
    for (int i = 0; i < 10; ++i) w.advance(0.5);  // ten small steps: 5 s
    accumulate(&Sum::lag5);
    w.advance(15.0);  // one large step: 20 s
    accumulate(&Sum::lag20);
  }
  for (std::size_t s = 0; s < std::size(shells); ++s) {
    const int q = shells[s];
    const double tau = probe.spectrum().time_scale(q);
    const auto n = static_cast<double>(sums[s].count);
    CAPTURE(q);
    CAPTURE(sums[s].count);
    REQUIRE(sums[s].count >= 3 * 3 * static_cast<std::size_t>(fields));
    for (const auto& [lag, sum] : {std::pair{5.0, sums[s].lag5}, std::pair{20.0, sums[s].lag20}}) {
      const double rho = std::exp(-lag / tau);
      const double se = std::sqrt((1.0 + rho * rho) / (2.0 * n));
      CAPTURE(lag);
      CHECK(std::abs(sum / n - rho) < 4.0 * se);
      // The test can fail: at 20 s, for the three lowest shells, 4 SE is below
      // the gap to the next shell's expectation (tau_q ~ q^(-1/3)): a time
      // scale off by one shell would fail.
      if (lag == 20.0 && q <= 3) {
        const double next = std::exp(-lag / probe.spectrum().time_scale(q + 1));
        CHECK(4.0 * se < rho - next);
      }
    }
  }
}

TEST_CASE("the OU update keeps the stationary variance") {
  // After 50 steps of dt = 2 s (several tau for small scales) the mode power
  // normalised by P_n still averages 1: E(|c|^2 / P) = 1 with SD 1 per mode.
  auto w = make_wind(32, 5, 16.0);
  for (int i = 0; i < 50; ++i) w.advance(2.0);
  const auto n2 = w.squared_index();
  double s = 0.0;
  std::size_t count = 0;
  for (int c = 0; c < 3; ++c)
    for (std::size_t i = 0; i < n2.size(); ++i) {
      const double p = w.spectrum().variance(static_cast<int>(n2[i]));
      if (p == 0.0) continue;
      const double re = w.real_part(c)[i], im = w.imag_part(c)[i];
      s += (re * re + im * im) / p;
      ++count;
    }
  CHECK(std::abs(s / count - 1.0) < 4.0 / std::sqrt(static_cast<double>(count)));
}

TEST_CASE("a frozen field does not change") {
  auto w = make_wind(16, 4, WindParams::frozen);
  CHECK(w.params().is_frozen());
  const std::vector<double> before(w.real_part(2).begin(), w.real_part(2).end());
  const Vec3 v0 = w.velocity({1.0, 2.0, 3.0});
  for (int i = 0; i < 20; ++i) w.advance(10.0);
  CHECK(w.time() == doctest::Approx(200.0));
  CHECK(w.steps() == 20);
  const std::vector<double> after(w.real_part(2).begin(), w.real_part(2).end());
  CHECK(before == after);
  CHECK(w.velocity({1.0, 2.0, 3.0}) == v0);
}

TEST_CASE("empirical spatial correlation matches the lattice covariance") {
  // For separation r, E[w_i(x) w_i(x + r)] = sum_n P_n cos(k_n . r). Each field's
  // average over all lattice points equals sum_n |c_n|^2 cos(k_n . r) (Parseval);
  // the ensemble over 300 fields of N = 16 has a standard error estimated from
  // the scatter between fields. r includes half-lattice offsets (2x grid).
  const int n = 16, os = 2, m = n * os;
  LatticeTransform fft(n, os);
  const std::vector<std::array<int, 3>> shifts = {
      {1, 0, 0}, {3, 0, 0}, {0, 5, 0}, {2, 2, 1}, {8, 0, 0}, {4, 7, 3}, {16, 0, 0}};
  std::vector<std::vector<double>> samples(shifts.size());
  const auto w0 = make_wind(n, 0);
  const double s2 = 0.01;  // sigma^2 (non-dimensional)
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    const auto w = make_wind(n, 500 + seed);
    const GridField g = fft.transform(w);
    for (std::size_t r = 0; r < shifts.size(); ++r) {
      double acc = 0.0;
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j)
          for (int l = 0; l < m; ++l) {
            const Vec3 a = g.at(i, j, l);
            const Vec3 b = g.at(i + shifts[r][0], j + shifts[r][1], l + shifts[r][2]);
            acc += dot(a, b) / 3.0;
          }
      samples[r].push_back(acc / (double(m) * m * m) / s2);
    }
  }
  const int k = w0.lattice().kmax();
  const double base = 2.0 * std::numbers::pi / m;
  for (std::size_t r = 0; r < shifts.size(); ++r) {
    double theory = 0.0;
    for (int nx = -k; nx <= k; ++nx)
      for (int ny = -k; ny <= k; ++ny)
        for (int nz = -k; nz <= k; ++nz)
          theory += w0.mode_variance(nx, ny, nz) / s2 *
                    std::cos(base * (nx * shifts[r][0] + ny * shifts[r][1] + nz * shifts[r][2]));
    const auto [mean, se] = test::mean_se(samples[r]);
    CAPTURE(r);
    CAPTURE(theory);
    CAPTURE(mean);
    CAPTURE(se);
    CHECK(se < 0.03);
    CHECK(std::abs(mean - theory) < 4.0 * se);
  }
}

TEST_CASE("same seed gives bit-identical modes on 1 and 2 threads") {
  const auto run = [](std::uint64_t seed) {
    auto w = make_wind(32, seed, 16.0);
    for (int i = 0; i < 100; ++i) w.advance(0.5);
    return w;
  };
#if defined(_OPENMP)
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
#endif
  const auto a = run(99);
  const auto pts = test::random_points(9, a.box_length(), 1);
  std::vector<Vec3> va(pts.size());
  a.velocities(pts, va);
#if defined(_OPENMP)
  omp_set_num_threads(2);
#endif
  const auto b = run(99);
  std::vector<Vec3> vb(pts.size());
  b.velocities(pts, vb);
#if defined(_OPENMP)
  omp_set_num_threads(saved);
#endif
  for (int c = 0; c < 3; ++c) {
    CHECK(std::equal(a.real_part(c).begin(), a.real_part(c).end(), b.real_part(c).begin()));
    CHECK(std::equal(a.imag_part(c).begin(), a.imag_part(c).end(), b.imag_part(c).begin()));
  }
  CHECK(va == vb);
  const auto d = run(100);
  CHECK_FALSE(std::equal(a.real_part(0).begin(), a.real_part(0).end(), d.real_part(0).begin()));
}

TEST_CASE("bad wind parameters throw soaring::invalid_argument naming the parameter") {
  const auto expect_error = [](WindParams p, const std::string& name) {
    try {
      FourierWind w(p);
      FAIL("no exception for " << name);
    } catch (const soaring::invalid_argument& e) {
      CHECK(e.parameter() == name);
      CHECK(std::string(e.what()).find(name) != std::string::npos);
      CHECK(std::string(e.what()).find("allowed") != std::string::npos);
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int n : {-2, 0, 2, 3, 17, 514, 1024}) {
    WindParams p;
    p.n = n;
    expect_error(p, "WindParams.n");
  }
  for (double b : {0.0, -500.0, nan, inf}) {
    WindParams p;
    p.box_size = b;
    expect_error(p, "WindParams.box_size");
  }
  for (double s : {-1.0, nan, inf}) {
    WindParams p;
    p.sigma = s;
    expect_error(p, "WindParams.sigma");
  }
  for (double t : {0.0, -16.0, nan, -inf}) {
    WindParams p;
    p.tau_c = t;
    expect_error(p, "WindParams.tau_c");
  }
  {
    WindParams p;
    p.scales.time = 0.0;
    expect_error(p, "Scales.time");
  }
  auto w = make_wind(8, 1);
  for (double dt : {0.0, -0.1, nan, inf}) {
    CHECK_THROWS_AS(w.advance(dt), soaring::invalid_argument);
  }
  CHECK(w.steps() == 0);  // a rejected step changes nothing
  CHECK(w.time() == 0.0);
  CHECK_THROWS_AS((void)w.coefficient(3, 1, 0, 0), soaring::invalid_argument);
  // Lattice vectors of any ints: |n|^2 in 64 bits (46341^2 overflowed an int
  // to a negative shell index, read before the spectrum's table), and no
  // negation of INT_MIN.
  constexpr int big = std::numeric_limits<int>::max(), small = std::numeric_limits<int>::min();
  const double top = w.mode_time_scale(4, 4, 4);  // beyond k = 3: the largest shell's
  for (const std::array<int, 3>& n : {std::array<int, 3>{46341, 0, 0}, {big, big, big},
                                      {small, small, small}, {small, 0, 0}, {0, 0, big}}) {
    CHECK(w.mode_variance(n[0], n[1], n[2]) == 0.0);
    CHECK(w.mode_time_scale(n[0], n[1], n[2]) == top);
    CHECK(w.coefficient(0, n[0], n[1], n[2]) == std::complex<double>{});
  }
  // Limits that are allowed: N = 4 and N = 512 validate; sigma = 0 gives a calm field.
  WindParams p;
  p.n = 4;
  CHECK_NOTHROW(p.validate());
  p.n = 512;
  CHECK_NOTHROW(p.validate());
  const auto calm = make_wind(8, 1, 32.0, 0.0);
  CHECK(calm.velocity({0.3, 0.2, 0.1}) == Vec3{});
}

TEST_CASE("Scales presets") {
  CHECK(Scales::paper().length() == 10.0);
  CHECK(Scales::paper().gravity() == 10.0);
  const Scales s = Scales::standard();
  CHECK(s.time == doctest::Approx(1.019).epsilon(1e-3));
  CHECK(s.length() == doctest::Approx(10.19).epsilon(1e-3));
  const Scales r = Scales::reference();
  CHECK(r.length() == doctest::Approx(10.0));
  CHECK(r.gravity() == doctest::Approx(9.80665));
  CHECK(s.length_to_si(s.length_to_nd(123.0)) == doctest::Approx(123.0));
  CHECK_THROWS_AS(Scales::from_gravity(-1.0), soaring::invalid_argument);
}
