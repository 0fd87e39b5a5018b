// Covariance kernels (docs/kernels.md): KolmogorovKernel, LatticeKernel,
// Tabulated<K>, SquaredExponentialKernel.

#include <doctest/doctest.h>

#include <boost/math/tools/toms748_solve.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "support.hpp"

using namespace soaring;

namespace {

WindParams wind_params(double tau_c = 32.0, int n = 64) {
  WindParams p;
  p.tau_c = tau_c;
  p.n = n;
  return p;
}

// Paper scales (docs/model.md#units-and-scales): l_c = 10 m, t_c = 1 s.
constexpr double metres(double m) {
  return m / 10.0;
}

// r in metres where f(r) = 1/2, by TOMS 748 on [lo, hi] metres.
template <class F>
double half_point_m(const F& f, double lo, double hi) {
  std::uintmax_t iterations = 100;
  const auto g = [&](double r_m) {
    return f(metres(r_m)) - 0.5;
  };
  const auto [a, b] = boost::math::tools::toms748_solve(
      g, lo, hi, boost::math::tools::eps_tolerance<double>(40), iterations);
  return 0.5 * (a + b);
}

// Unit vector uniform on the sphere from three normals of a counter stream.
Vec3 random_direction(const CounterRng& rng, std::uint64_t i) {
  double z[3];
  rng.normals(3 * i, std::span<double>(z, 3), 1);
  const Vec3 v{z[0], z[1], z[2]};
  return v / norm(v);
}

}  // namespace

static_assert(Kernel<KolmogorovKernel> && Kernel<LatticeKernel> &&
              Kernel<SquaredExponentialKernel> && Kernel<Tabulated<KolmogorovKernel>> &&
              Kernel<Tabulated<SquaredExponentialKernel, float>>);
static_assert(GridKernel<KolmogorovKernel> && GridKernel<LatticeKernel> &&
              !GridKernel<SquaredExponentialKernel>);
static_assert(!Kernel<int> && !Kernel<FourierWind>);

TEST_CASE("Kolmogorov kernel: normalisation and the published check values in r") {
  const KolmogorovKernel k(wind_params());
  CHECK(k(0.0, 0.0) == 1.0);  // closed form at t = 0 is exactly 1
  // The quadrature normalises with 2 / (3 C) computed separately: rounding only.
  CHECK(std::abs(k.quadrature(0.0, 0.0) - 1.0) < 1e-14);
  CHECK(k.kmin() == doctest::Approx(std::numbers::sqrt3 * std::numbers::pi / 50.0));
  CHECK(k.kmax() == doctest::Approx(64.0 * k.kmin()));
  CHECK(k.variance() == doctest::Approx(0.01));  // (1 m/s / v_c)^2
  // The published values have four decimals: the exact values are within half a unit of
  // the last printed digit (5e-5), far inside the 1e-3 the check asks for.
  const std::pair<double, double> spec[] = {
      {10.0, 0.8715}, {25.0, 0.7133}, {50.0, 0.5215}, {100.0, 0.2625}, {200.0, 0.0108}};
  for (const auto& [r_m, value] : spec) {
    CAPTURE(r_m);
    const double v = k(metres(r_m), 0.0);
    MESSAGE("K(" << r_m << " m, 0) = " << v);
    CHECK(std::abs(v - value) < 5e-5);
  }
  // K = 1/2 at 53.3 m (docs/model.md#check-values); the root is 53.316 m, the
  // published figure is rounded to 0.1 m; 0.5 m is allowed for it.
  const double half = half_point_m([&](double r) { return k(r, 0.0); }, 40.0, 70.0);
  MESSAGE("continuum K(r, 0) = 1/2 at r = " << half << " m");
  CHECK(std::abs(half - 53.3) < 0.5);
  CHECK(std::abs(half - 53.3163) < 1e-3);  // the exact root, 4 digits
}

TEST_CASE("Kolmogorov kernel: quadrature against 30-digit reference values") {
  // Computed independently with mpmath (30 significant digits, the integral in
  // k split at every zero of the sinc and on a 16-point log grid). The double
  // quadrature is accurate to ~1e-15 (rounding of ~100 pieces); 1e-13 leaves
  // a margin and is still 10x tighter than the ~1e-12 the kernel promises.
  struct Case {
    double r, t, tau_c, value;
  };
  const double frozen = WindParams::frozen;
  const Case cases[] = {
      {1.0, 0.0, frozen, 0.87152885172835620349},     {5.0, 0.0, frozen, 0.52149322059672357383},
      {20.0, 0.0, frozen, 0.010782696418142040861},   {50.0, 0.0, frozen, 0.0066534293695760653913},
      {5.0, 10.0, 16.0, 0.42505026469496045217},      {0.3, 100.0, 32.0, 0.24544170485787565354},
      {30.0, 300.0, 128.0, -0.024793420717164692858}, {50.0, 30.0, 16.0, 0.0037577135228634981995},
      {0.0, 10.0, 16.0, 0.69397738379094445832},      {0.05, 2.0, 16.0, 0.9212456728958201112}};
  for (const Case& c : cases) {
    CAPTURE(c.r);
    CAPTURE(c.t);
    CAPTURE(c.tau_c);
    const KolmogorovKernel k(wind_params(c.tau_c));
    CHECK(std::abs(k.quadrature(c.r, c.t) - c.value) < 1e-13);
    CHECK(std::abs(k(c.r, c.t) - c.value) < 1e-13);
    CHECK(std::abs(k(c.r, -c.t) - c.value) < 1e-13);  // |t| is used
    const SpectralSum rule = k.spectral_rule(50.0);
    CHECK(std::abs(rule(c.r, c.t) - c.value) < 1e-13);
  }
}

TEST_CASE("Kolmogorov kernel: K(0, t) closed form, check values, limits, monotonic") {
  // The published values have four decimals; the exact values are 0.69397738, 0.82306589,
  // 0.90388167, 0.94974876, within 5e-5 of the printed ones (so 1e-4 holds).
  const std::pair<double, double> spec[] = {
      {16.0, 0.6940}, {32.0, 0.8231}, {64.0, 0.9039}, {128.0, 0.9497}};
  for (const auto& [tau_c, value] : spec) {
    CAPTURE(tau_c);
    const KolmogorovKernel k(wind_params(tau_c));
    const double v = k.time_decay(10.0);
    MESSAGE("tau_c = " << tau_c << " s: K(0, 10 s) = " << v);
    CHECK(std::abs(v - value) < 1e-4);
    CHECK(k(0.0, 10.0) == v);

    // Closed form against the quadrature over t in [0, 500 s]: both are
    // accurate to ~1e-15; 1e-10 is required.
    double worst = 0.0, previous = 2.0;
    for (double t = 0.0; t <= 500.0; t += 0.5) {
      const double closed = k.time_decay(t);
      worst = std::max(worst, std::abs(closed - k.quadrature(0.0, t)));
      CHECK(closed < previous);  // strictly decreasing: a mean of decreasing exponentials
      CHECK(closed > 0.0);
      previous = closed;
    }
    MESSAGE("tau_c = " << tau_c
                       << " s: max |closed form - quadrature| over t <= 500 s = " << worst);
    CHECK(worst < 1e-10);
    // t -> 0: the series branch (t < 1e-12 s2) and the gamma-function branch
    // meet continuously. K(0, t) = 1 - t <1/s> + t^2 <1/s^2> / 2 - ..., with
    // <1/s> = ln(s1/s2)/(s1 - s2) and <1/s^2> = 1/(s1 s2); for t <= 1e-6 the
    // cubic term is < 1e-19, so only the rounding of K near 1 (a few 1e-16)
    // separates the two.
    const double s1 = k.time_scale(k.kmin()), s2 = k.time_scale(k.kmax());
    const double m1 = std::log(s1 / s2) / (s1 - s2), m2 = 1.0 / (s1 * s2);
    for (double t : {1e-300, 1e-20, 1e-13, 1e-11, 1e-8, 1e-6}) {
      CAPTURE(t);
      CHECK(std::abs(k.time_decay(t) - (1.0 - m1 * t + 0.5 * m2 * t * t)) <= 4e-16);
    }
    CHECK(k.time_decay(std::numeric_limits<double>::infinity()) == 0.0);
    CHECK(std::isnan(k.time_decay(std::numeric_limits<double>::quiet_NaN())));
  }
  // Gamma(-1, x) on both sides of its branch point x = 1 against the series
  // e^(-x)/x - E1(x) evaluated independently (here without cancellation).
  CHECK(detail::gamma_minus_one(1.0) == doctest::Approx(0.148495506775922).epsilon(1e-13));
  CHECK(detail::gamma_minus_one(1.0 + 1e-12) ==
        doctest::Approx(detail::gamma_minus_one(1.0)).epsilon(1e-11));
  // Gamma(-1, 10) = 3.830240465631609e-7 (mpmath), relative 1e-13.
  CHECK(detail::gamma_minus_one(10.0) == doctest::Approx(3.830240465631609e-7).epsilon(1e-13));

  const KolmogorovKernel frozen(wind_params(WindParams::frozen));
  CHECK(frozen.is_frozen());
  CHECK(frozen.time_decay(100.0) == 1.0);
  CHECK(frozen(3.0, 50.0) == frozen(3.0, 0.0));  // tau = infinity: K(r, t) = K(r, 0)
}

TEST_CASE("Kolmogorov kernel: quadrature and the fixed spectral rule agree everywhere") {
  // Two different quadratures (adaptive Gauss-Kronrod split at the sinc zeros;
  // fixed 10-point Gauss-Legendre panels) over r up to the box (500 m) and t
  // up to 300 s. Each is accurate to ~1e-15; ~1e-12 is required.
  for (double tau_c : {16.0, 128.0, WindParams::frozen}) {
    CAPTURE(tau_c);
    const KolmogorovKernel k(wind_params(tau_c));
    std::vector<double> rs, ts;
    for (double r = 0.0; r <= 50.0; r += 2.7)
      rs.push_back(r);
    rs.push_back(50.0);
    for (double t : {0.0, 0.3, 3.0, 30.0, 300.0})
      ts.push_back(t);
    std::vector<double> grid(rs.size() * ts.size());
    k.evaluate_grid(rs, ts, grid);
    const SpectralSum rule = k.spectral_rule(50.0);
    double worst = 0.0;
    for (std::size_t i = 0; i < rs.size(); ++i)
      for (std::size_t j = 0; j < ts.size(); ++j) {
        const double q = k.quadrature(rs[i], ts[j]);
        worst = std::max(worst, std::abs(q - grid[i * ts.size() + j]));
        worst = std::max(worst, std::abs(q - rule(rs[i], ts[j])));
      }
    MESSAGE("tau_c = " << tau_c << ": max |quadrature - spectral rule| = " << worst);
    CHECK(worst < 1e-12);
  }
}

TEST_CASE("Lattice kernel: normalisation and the direct sum over the lattice") {
  for (int n : {8, 16}) {
    CAPTURE(n);
    const WindParams p = wind_params(16.0, n);
    const LatticeKernel k(p);
    CHECK(std::abs(k(0.0, 0.0) - 1.0) < 1e-15);  // weights normalised numerically
    CHECK(k.variance() == doctest::Approx(0.01));
    // Oracle: the direction-averaged sum over every vector of the full lattice,
    // sum_n P_n sinc(|k_n| r) exp(-t / tau_n) / sigma^2, from FourierWind's
    // per-mode variance and time scale (no shell grouping, no multiplicities).
    const FourierWind w(p);
    const int kk = w.lattice().kmax();
    const double base = 2.0 * std::numbers::pi / w.box_length();
    for (const auto& [r, t] : {std::pair{0.0, 0.0}, {0.7, 0.0}, {5.0, 3.0}, {23.0, 40.0}}) {
      double sum = 0.0;
      for (int nx = -kk; nx <= kk; ++nx)
        for (int ny = -kk; ny <= kk; ++ny)
          for (int nz = -kk; nz <= kk; ++nz) {
            const double pn = w.mode_variance(nx, ny, nz);
            if (pn == 0.0)
              continue;
            const double kr = base * std::sqrt(double(nx * nx + ny * ny + nz * nz)) * r;
            sum += pn * (kr == 0.0 ? 1.0 : std::sin(kr) / kr) *
                   std::exp(-t / w.mode_time_scale(nx, ny, nz));
          }
      CAPTURE(r);
      CAPTURE(t);
      // Sums of ~n^3 terms of size <= 1 in a different order: rounding ~1e-15.
      CHECK(std::abs(k(r, t) - sum / 0.01) < 1e-13);
    }
  }
  // sigma = 0 (a calm field) still gives a normalised kernel, with variance 0.
  WindParams calm = wind_params();
  calm.sigma = 0.0;
  const LatticeKernel c(calm);
  CHECK(std::abs(c(0.0, 0.0) - 1.0) < 1e-13);  // a sum of 1783 shell weights
  CHECK(c.variance() == 0.0);
  const LatticeKernel frozen(wind_params(WindParams::frozen));
  CHECK(frozen(2.0, 100.0) == frozen(2.0, 0.0));
}

TEST_CASE("Lattice kernel differs from the continuum kernel as published") {
  const KolmogorovKernel cont(wind_params(WindParams::frozen));
  const LatticeKernel lat(wind_params(WindParams::frozen));
  CHECK(lat.shells() == 1783);  // distinct |n|^2 on the N = 64 lattice without Nyquist planes
  double worst = 0.0, where = 0.0;
  bool lattice_above = true;
  for (double r_m = 1.0; r_m <= 200.0; r_m += 1.0) {
    const double d = lat(metres(r_m), 0.0) - cont(metres(r_m), 0.0);
    lattice_above = lattice_above && d > 0.0;
    if (std::abs(d) > worst) {
      worst = std::abs(d);
      where = r_m;
    }
  }
  const double half = half_point_m([&](double r) { return lat(r, 0.0); }, 40.0, 80.0);
  MESSAGE("max |K_lattice - K_continuum| over r <= 200 m = " << worst << " at r = " << where
                                                             << " m");
  MESSAGE("lattice K(r, 0) = 1/2 at r = " << half << " m");
  // "The lattice field is more correlated": above the continuum kernel over
  // the whole range where the kernel matters (they cross at 254 m).
  CHECK(lattice_above);
  // Published: "differs by up to 0.05". Both kernels are computed to ~1e-13, so
  // the window only allows for the published rounding (0.0536 rounds to 0.05)
  // and the 1 m sampling of r (the peak is flat: 1 m moves it by < 1e-5).
  CHECK(worst > 0.050);
  CHECK(worst < 0.056);
  CHECK(where > 70.0);
  CHECK(where < 95.0);
  // Published: "K = 1/2 at 62 m" (61.83 m exactly): 62 rounded to the metre.
  CHECK(std::abs(half - 62.0) < 0.5);
  // The time decay of the lattice field: its shells decay with their own tau_q.
  const LatticeKernel lat16(wind_params(16.0));
  const KolmogorovKernel cont16(wind_params(16.0));
  MESSAGE("tau_c = 16 s: K(0, 10 s) lattice " << lat16.time_decay(10.0) << ", continuum "
                                              << cont16.time_decay(10.0));
  // The lattice puts more weight on the low (slow) shells: slower decay.
  CHECK(lat16.time_decay(10.0) > cont16.time_decay(10.0));
}

TEST_CASE("the lowest shell holds 28% of the variance; the Nyquist planes 0.08%") {
  // Published figures (docs/model.md#check-values), rounded to 1% and 0.01%:
  // the tolerances are half a unit of the last printed digit.
  // The lattice kernel's shell weights are 2 m_q P_q / sigma^2, summing to 1,
  // so the first (q = |n|^2 = 1, six modes) is that shell's share.
  const LatticeKernel lat(wind_params(WindParams::frozen));
  const SpectralSum& shells = lat.spectral_sum();
  const double lowest = shells.weights()[0] / shells.total_weight();
  MESSAGE("lowest shell: " << 100.0 * lowest << "% of the variance");
  CHECK(std::abs(lowest - 0.28) < 0.005);
  // The variance the dropped planes n_i = -N/2 of an N = 64 FFT lattice would
  // carry, relative to the whole lattice's, with P_n ~ |n|^(-11/3).
  const int h = 32;
  double all = 0.0, nyquist = 0.0;
  for (int x = -h; x < h; ++x) {
    for (int y = -h; y < h; ++y) {
      for (int z = -h; z < h; ++z) {
        const int n2 = x * x + y * y + z * z;
        if (n2 == 0) continue;
        const double p = std::pow(static_cast<double>(n2), -11.0 / 6.0);
        all += p;
        if (x == -h || y == -h || z == -h) nyquist += p;
      }
    }
  }
  MESSAGE("Nyquist planes: " << 100.0 * nyquist / all << "% of the variance");
  CHECK(std::abs(nyquist / all - 0.0008) < 0.00005);
}

TEST_CASE("Lattice kernel matches the empirical covariance of simulated fields") {
  // Estimator for separation r and lag t: per field, the mean over 256 random
  // points x_p and random directions e_p of w_i(x_p, t) w_i(x_p + r e_p, 0),
  // averaged over the three components, divided by sigma^2. Its expectation
  // over fields is exactly the LatticeKernel value (direction-averaged OU
  // modes). The standard error comes from the scatter between 200 fields of
  // N = 16 (the lowest shell's random power dominates it).
  const int n = 16;
  const double tau_c = 16.0;
  const int fields = 200, points = 256;
  const double rs[] = {0.0, 2.0, 5.0, 10.0};  // 0, 20, 50, 100 m
  const double lags[] = {0.0, 4.0, 16.0};     // s
  const LatticeKernel lat(wind_params(tau_c, n));
  const KolmogorovKernel cont(wind_params(tau_c, n));
  std::vector<std::vector<double>> samples(std::size(rs) * std::size(lags));
  std::vector<Vec3> xs(points), shifted(points), w0(points), wr(points), wt(points);
  for (int f = 0; f < fields; ++f) {
    auto wind = test::make_wind(n, 7000 + f, tau_c);
    const double box = wind.box_length();
    xs = test::random_points(points, box, 100 + f);
    const CounterRng rng(100 + f, RngDomain::user);
    std::vector<std::vector<Vec3>> at_r(std::size(rs), std::vector<Vec3>(points));
    for (std::size_t ir = 0; ir < std::size(rs); ++ir) {
      for (int p = 0; p < points; ++p)
        shifted[p] = xs[p] + rs[ir] * random_direction(rng, ir * points + p);
      wind.velocities(shifted, at_r[ir]);
    }
    double elapsed = 0.0;
    for (std::size_t it = 0; it < std::size(lags); ++it) {
      if (lags[it] > elapsed) {
        wind.advance(lags[it] - elapsed);  // exact OU transition for any step
        elapsed = lags[it];
      }
      wind.velocities(xs, wt);
      for (std::size_t ir = 0; ir < std::size(rs); ++ir) {
        double acc = 0.0;
        for (int p = 0; p < points; ++p)
          acc += dot(wt[p], at_r[ir][p]) / 3.0;
        samples[it * std::size(rs) + ir].push_back(acc / points / 0.01);
      }
    }
  }
  double largest_gap = 0.0;
  for (std::size_t it = 0; it < std::size(lags); ++it)
    for (std::size_t ir = 0; ir < std::size(rs); ++ir) {
      const auto [mean, se] = test::mean_se(samples[it * std::size(rs) + ir]);
      const double expected = lat(rs[ir], lags[it]);
      MESSAGE("r = " << 10.0 * rs[ir] << " m, t = " << lags[it] << " s: empirical " << mean
                     << " +- " << se << ", lattice " << expected << ", continuum "
                     << cont(rs[ir], lags[it]));
      CHECK(se < 0.02);  // sharp enough to mean something
      // 12 comparisons at 4 standard errors: false-alarm rate ~1e-3.
      CHECK(std::abs(mean - expected) < 4.0 * se);
      largest_gap = std::max(largest_gap, std::abs(lat(rs[ir], lags[it]) - cont(rs[ir], lags[it])));
    }
  MESSAGE("largest lattice - continuum gap at these points (N = 16): " << largest_gap);
}

TEST_CASE("Tabulated Kolmogorov kernel: measured error <= 1e-4 and independent check") {
  // Default grid over r <= 500 m (50 l_c), t <= 30 s for tau_c = 16..128 s.
  const CounterRng rng(2024, RngDomain::user);
  for (double tau_c : {16.0, 32.0, 64.0, 128.0}) {
    CAPTURE(tau_c);
    const Tabulated<KolmogorovKernel> table(KolmogorovKernel(wind_params(tau_c)), 50.0, 30.0);
    MESSAGE("tau_c = " << tau_c << " s: table " << table.r_cells() << " x " << table.t_cells()
                       << " cells (" << table.memory_bytes() / 1024 << " KB), measured max error "
                       << table.max_error() << " (grid " << table.max_error_grid() << ", random "
                       << table.max_error_random() << ") at r = " << table.worst_point().first
                       << ", t = " << table.worst_point().second);
    CHECK(table.max_error() <= 1e-4);
    CHECK(table.max_error() > 0.0);  // a real measurement, not an unfilled zero
    // Independent check: 2500 points per tau_c (10^4 in all) from another
    // stream, half uniform in (r, t) and half crowded towards r, t = 0 (where
    // the kernel bends fastest), against the adaptive quadrature.
    double worst = 0.0;
    for (std::uint64_t p = 0; p < 2500; ++p) {
      const auto b = rng.bits(p, static_cast<std::uint64_t>(tau_c));
      double x = detail::u01_closed_open(b[0]), y = detail::u01_closed_open(b[1]);
      if (p % 2 == 1) {
        x = x * x * x;
        y = y * y * y;
      }
      const double r = 50.0 * x, t = 30.0 * y;
      worst = std::max(worst, std::abs(table(r, t) - table.kernel().quadrature(r, t)));
    }
    MESSAGE("tau_c = " << tau_c << " s: max error at 2500 independent points " << worst);
    CHECK(worst <= 1e-4);
    // The measured bound is itself a sample maximum (it includes every cell
    // centre and edge midpoint, where a Hermite patch's error peaks); other
    // points may come slightly closer to a peak: allow 1.5x.
    CHECK(worst <= 1.5 * table.max_error());
    CHECK(table.fallbacks() == 0);  // every point was inside the table
  }
}

TEST_CASE("Tabulated: time slices are the table at a fixed lag") {
  const Tabulated<KolmogorovKernel> table(KolmogorovKernel(wind_params(16.0)), 50.0, 30.0);
  for (double t : {0.0, 0.01, 2.5, 17.0, 30.0}) {
    CAPTURE(t);
    const auto slice = table.time_slice(t);
    CHECK(slice.time() == t);
    double worst = 0.0;
    for (double r = 0.0; r <= 50.0; r += 0.173)
      worst = std::max(worst, std::abs(slice(r) - table(r, t)));
    // The same bicubic patch, contracted in b first: rounding only (the
    // float coefficients are widened to double in both paths).
    CHECK(worst < 1e-12);
  }
  // Beyond t_max the slice is built from exact values: one fallback, and its
  // 1-D Hermite interpolant is as accurate as the table's r direction.
  const std::uint64_t before = table.fallbacks();
  auto far = table.time_slice(-100.0);  // |t| is used
  CHECK(far.time() == 100.0);
  CHECK(table.fallbacks() == before + 1);
  double worst = 0.0;
  for (double r = 0.05; r <= 50.0; r += 1.37)
    worst = std::max(worst, std::abs(far(r) - table.kernel().quadrature(r, 100.0)));
  CHECK(worst < 1e-4);
  // Reusing a slice object; r outside [0, r_max] falls back to the kernel.
  table.time_slice(3.0, far);
  CHECK(far.time() == 3.0);
  const std::uint64_t f0 = table.fallbacks();
  CHECK(far(60.0) == doctest::Approx(table.kernel()(60.0, 3.0)).epsilon(1e-14));
  CHECK(table.fallbacks() == f0 + 1);
  std::vector<double> r = {0.0, 1.0, 10.0}, out(3);
  far.evaluate(r, out);
  CHECK(out[1] == far(1.0));
  std::vector<double> wrong(2);
  CHECK_THROWS_AS(far.evaluate(r, wrong), soaring::invalid_argument);
}

TEST_CASE("Tabulated: fallbacks outside the range are exact and counted from many threads") {
  const SquaredExponentialKernel se{3.0, 5.0, 0.25};
  const Tabulated<SquaredExponentialKernel> table(se, 10.0, 8.0);
  CHECK(table.variance() == 0.25);
  // Hermite bound h^4 max|f''''| / 384: along v, f = exp(-(t_max v^2)^2 / (2 T^2))
  // has max|f''''| = 119 and h = 1/16 (16 cells): 4.7e-6 (measured 6.2e-6: the
  // finite-difference node derivatives add an error of the same order);
  // along u it is 7e-9. 2e-5 bounds both.
  constexpr double tol = 2e-5;
  CHECK(table.max_error() < tol);
  CHECK(std::abs(table(2.0, 3.0) - se(2.0, 3.0)) < tol);
  CHECK(std::abs(table(-2.0, -3.0) - se(2.0, 3.0)) < tol);  // magnitudes are used
  CHECK(table.fallbacks() == 0);
  CHECK(table(10.0, 8.0) == doctest::Approx(se(10.0, 8.0)).epsilon(1e-5));  // the corner is inside
  CHECK(table.fallbacks() == 0);
  CHECK(table(10.5, 1.0) == se(10.5, 1.0));  // exact kernel outside
  CHECK(table(1.0, 9.0) == se(1.0, 9.0));
  CHECK(table(1.0, -9.0) == se(1.0, 9.0));
  CHECK(std::isnan(table(std::numeric_limits<double>::quiet_NaN(), 1.0)));
  CHECK(table.fallbacks() == 4);
  // Copies share the table and the counter.
  const auto copy = table;
  CHECK(copy(20.0, 0.0) == se(20.0, 0.0));
  CHECK(table.fallbacks() == 5);
  // Relaxed atomic increments: no lost counts from concurrent lookups.
  constexpr int per_thread = 5000;
  std::vector<std::thread> threads;
  std::atomic<int> inside_errors{0};
  for (int th = 0; th < 4; ++th)
    threads.emplace_back([&copy, &se, &inside_errors, th] {
      for (int i = 0; i < per_thread; ++i) {
        (void)copy(11.0 + th, 0.5);
        if (std::abs(copy(1.0, 1.0) - se(1.0, 1.0)) > tol)
          ++inside_errors;
      }
    });
  for (auto& t : threads)
    t.join();
  CHECK(inside_errors.load() == 0);
  CHECK(table.fallbacks() == 5 + 4 * per_thread);
}

TEST_CASE("Tabulated: float storage, t_max = 0, the lattice kernel and small grids") {
  const LatticeKernel lat(wind_params(32.0));
  const Tabulated<LatticeKernel, float> table(lat, 50.0, 30.0);
  const Tabulated<LatticeKernel> exact_storage(lat, 50.0, 30.0);
  MESSAGE("Tabulated<LatticeKernel, float>: measured max error "
          << table.max_error() << " (double storage " << exact_storage.max_error() << ")");
  CHECK(table.max_error() <= 1e-4);
  CHECK(table.memory_bytes() * 2 == exact_storage.memory_bytes());
  // Float coefficients (~1e-7 relative) add at most ~1e-6 to the error.
  CHECK(std::abs(table.max_error() - exact_storage.max_error()) < 1e-6);
  CHECK(std::abs(table(3.3, 4.4) - exact_storage(3.3, 4.4)) < 1e-6);
  // A static table (t_max = 0): one cell in t, any t > 0 falls back.
  const Tabulated<KolmogorovKernel> still(KolmogorovKernel(wind_params(WindParams::frozen)), 50.0,
                                          0.0);
  CHECK(still.t_cells() == 1);
  CHECK(still.max_error() <= 1e-4);
  CHECK(std::abs(still(5.0, 0.0) - 0.5214932205967236) < 1e-4);
  CHECK(still.fallbacks() == 0);
  (void)still(5.0, 1.0);
  CHECK(still.fallbacks() == 1);
  // A coarse grid reports its larger error honestly (the error scales as h^4:
  // 16 cells in r give ~1e-2 .. 1e-3 for this kernel).
  TableOptions coarse;
  coarse.r_cells = 16;
  coarse.t_cells = 4;
  const Tabulated<KolmogorovKernel> rough(KolmogorovKernel(wind_params(16.0)), 50.0, 30.0, coarse);
  MESSAGE("16 x 4 cells: measured max error " << rough.max_error());
  CHECK(rough.max_error() > 1e-4);
  CHECK(rough.max_error() < 0.05);
}

TEST_CASE("Kernels reject bad parameters with soaring::invalid_argument") {
  const auto expect_error = [](auto make, const std::string& name) {
    try {
      make();
      FAIL("no exception for " << name);
    } catch (const soaring::invalid_argument& e) {
      CHECK(e.parameter() == name);
      CHECK(std::string(e.what()).find("allowed") != std::string::npos);
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const SquaredExponentialKernel se{1.0, 1.0, 1.0};
  for (double r_max : {0.0, -1.0, nan, inf})
    expect_error([&] { Tabulated<SquaredExponentialKernel> t(se, r_max, 1.0); }, "Tabulated r_max");
  for (double t_max : {-1e-9, -1.0, nan, inf})
    expect_error([&] { Tabulated<SquaredExponentialKernel> t(se, 1.0, t_max); }, "Tabulated t_max");
  for (int cells : {-1, 0, 1, 10000}) {
    TableOptions o;
    o.r_cells = cells;
    expect_error([&] { Tabulated<SquaredExponentialKernel> t(se, 1.0, 1.0, o); },
                 "TableOptions.r_cells");
  }
  for (int cells : {0, -5}) {
    TableOptions o;
    o.t_cells = cells;
    expect_error([&] { Tabulated<SquaredExponentialKernel> t(se, 1.0, 1.0, o); },
                 "TableOptions.t_cells");
  }
  {
    TableOptions o;
    o.random_checks = -1;
    expect_error([&] { Tabulated<SquaredExponentialKernel> t(se, 1.0, 1.0, o); },
                 "TableOptions.random_checks");
  }
  WindParams bad = wind_params();
  bad.n = 3;
  expect_error([&] { KolmogorovKernel k(bad); }, "WindParams.n");
  expect_error([&] { LatticeKernel k(bad); }, "WindParams.n");
  bad = wind_params();
  bad.tau_c = -1.0;
  expect_error([&] { KolmogorovKernel k(bad); }, "WindParams.tau_c");
  const KolmogorovKernel k(wind_params());
  expect_error([&] { (void)k.spectral_rule(-1.0); }, "KolmogorovKernel::spectral_rule r_limit");
  std::vector<double> rs = {1.0}, ts = {1.0, 2.0}, out(1);
  CHECK_THROWS_AS(k.evaluate_grid(rs, ts, out), soaring::invalid_argument);
  expect_error(
      [] {
        SquaredExponentialKernel{0.0, 1.0, 1.0}.validate();
      },
      "SquaredExponentialKernel.length");
  // Non-finite separations in the exact kernel are not errors: NaN in, NaN out.
  CHECK(std::isnan(k.quadrature(nan, 1.0)));
  CHECK(k.quadrature(inf, 0.0) == 0.0);
  // Finite separations beyond max_separation() (10^5 half periods of
  // sin(k_max r)) are: the quadrature's pieces and the rule's panels would
  // take hours (at 1e300 neither loop ended).
  CHECK(k.max_separation() == doctest::Approx(1e5 * std::numbers::pi / k.kmax()));
  for (double r : {2.0 * k.max_separation(), 1e300, -1e300}) {
    expect_error([&] { (void)k.quadrature(r, 0.0); }, "KolmogorovKernel::quadrature r");
    expect_error([&] { (void)k(r, 1.0); }, "KolmogorovKernel::quadrature r");
    expect_error([&] { (void)k.spectral_rule(std::abs(r)); },
                 "KolmogorovKernel::spectral_rule r_limit");
  }
  std::vector<double> far = {1e300}, one = {0.0}, cell(1);
  expect_error([&] { k.evaluate_grid(far, one, cell); },
               "KolmogorovKernel::spectral_rule r_limit");
}

TEST_CASE("Squared-exponential kernel") {
  const SquaredExponentialKernel k{2.0, 4.0, 0.3};
  CHECK(k(0.0, 0.0) == 1.0);
  CHECK(k(2.0, 0.0) == doctest::Approx(std::exp(-0.5)));
  CHECK(k(2.0, 4.0) == doctest::Approx(std::exp(-1.0)));
  CHECK(k.variance() == 0.3);
  const SquaredExponentialKernel frozen{2.0, WindParams::frozen, 1.0};
  CHECK(frozen(2.0, 1e6) == doctest::Approx(std::exp(-0.5)));
  CHECK_NOTHROW(frozen.validate());
}
