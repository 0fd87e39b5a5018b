// The wind's spatial Jacobian (jets): FourierWind::jet / jets, UniformWind,
// the WindFieldWithJets concept.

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

static_assert(WindFieldWithJets<FourierWind>, "FourierWind must model WindFieldWithJets");
static_assert(WindFieldWithJets<UniformWind>, "UniformWind must model WindFieldWithJets");
static_assert(!WindFieldWithJets<int>);

namespace {

constexpr double eps = std::numeric_limits<double>::epsilon();

Vec3 column(const WindJet& j, int axis) { return axis == 0 ? j.dx : (axis == 1 ? j.dy : j.dz); }

// Spatial RMS over the box of the p-th derivative along one axis of one
// component, averaged over the 3 x 3 (component, axis) pairs, by Parseval:
// sqrt(mean_{i,a} sum_n k_a^(2p) |c_{i,n}|^2) over the full lattice.
// p = 0 is the field's RMS, p = 1 the RMS Jacobian entry.
double derivative_rms(const FourierWind& w, int p) {
  const int k = w.lattice().kmax();
  const double base = 2.0 * std::numbers::pi / w.box_length();
  double s = 0.0;
  for (int nx = -k; nx <= k; ++nx)
    for (int ny = -k; ny <= k; ++ny)
      for (int nz = -k; nz <= k; ++nz) {
        double c2 = 0.0;
        for (int c = 0; c < 3; ++c) c2 += std::norm(w.coefficient(c, nx, ny, nz));
        const std::array<double, 3> ka = {base * nx, base * ny, base * nz};
        for (double kk : ka) s += std::pow(kk, 2 * p) * c2;
      }
  return std::sqrt(s / 9.0);
}

// Naive oracle: d/dx_a of the full complex sum, sum_n i k_{n,a} c_n exp(i k_n . x),
// over every lattice vector (both halves), independent of the half-spectrum kernel.
std::array<std::array<std::complex<double>, 3>, 3> full_gradient(const FourierWind& w,
                                                                 const Vec3& x) {
  const int k = w.lattice().kmax();
  const double base = 2.0 * std::numbers::pi / w.box_length();
  std::array<std::array<std::complex<double>, 3>, 3> g{};  // [axis][component]
  const std::complex<double> i1(0.0, 1.0);
  for (int nx = -k; nx <= k; ++nx)
    for (int ny = -k; ny <= k; ++ny)
      for (int nz = -k; nz <= k; ++nz) {
        const std::complex<double> e =
            std::polar(1.0, base * (nx * x.x + ny * x.y + nz * x.z));
        const std::array<int, 3> n = {nx, ny, nz};
        for (int c = 0; c < 3; ++c) {
          const std::complex<double> term = w.coefficient(c, nx, ny, nz) * e;
          for (int a = 0; a < 3; ++a) g[a][c] += i1 * (base * n[a]) * term;
        }
      }
  return g;
}

}  // namespace

TEST_CASE("jet() equals the analytic gradient of the full complex Fourier sum") {
  for (int n : {8, 16}) {
    CAPTURE(n);
    const auto w = make_wind(n, 17);
    const double g = derivative_rms(w, 1);
    REQUIRE(g > 0.0);
    const auto pts = test::random_points(20, w.box_length(), 23);
    for (const Vec3& x : pts) {
      const WindJet j = w.jet(x);
      const auto full = full_gradient(w, x);
      for (int a = 0; a < 3; ++a)
        for (int c = 0; c < 3; ++c) {
          CAPTURE(a);
          CAPTURE(c);
          // Both sides add <= n^3 = 4096 terms with relative rounding of a few
          // eps (phases, products): ~1e-16 * sqrt(n^3) ~ 1e-14 of the RMS
          // Jacobian entry; 1e-12 leaves a wide margin yet catches any wrong
          // weight (a missing 2 pi, sign or axis is an O(1) error).
          CHECK(std::abs(full[a][c].imag()) < 1e-12 * g);
          CHECK(std::abs(full[a][c].real() - column(j, a)[c]) < 1e-12 * g);
        }
    }
  }
}

TEST_CASE("jet() agrees with central finite differences of velocity() (N = 64)") {
  const auto w = make_wind(64, 29);
  const double box = w.box_length();
  const double g = derivative_rms(w, 1);
  const double t = derivative_rms(w, 3);  // RMS third derivative along an axis
  // Truncation: for each mode the central difference multiplies i k_a by
  // sin(k_a h) / (k_a h) = 1 - (k_a h)^2 / 6 + ..., so the error field is
  // (h^2 / 6) d^3 w / dx_a^3 up to O(h^4): spatial RMS h^2 t / 6, at most
  // (k_max h)^2 / 6 of the gradient's RMS. Rounding: velocity() carries an
  // absolute error ~ eps |x| g (the rounding of the position and of the phase
  // arguments base * x, |x| < L) plus a few eps of its RMS, independently at
  // x + h and x - h, so the difference quotient is off by ~ eps L g / h.
  // h = 2e-5 l_c (0.2 mm) about balances the two (measured: the error falls as
  // h^2 down to h ~ 2e-5 and levels off at ~3e-10 of g below 1e-5);
  // (k_max h)^2 / 6 = 1e-9.
  const double h = 2e-5;
  const double truncation = h * h * t / 6.0;
  const double rounding = eps * box * g / h;
  // 6 times the truncation RMS (a pointwise value of this smooth random field
  // rarely exceeds 4 RMS) plus 10 times the rounding estimate.
  const double tol = 6.0 * truncation + 10.0 * rounding;
  MESSAGE("N = 64: RMS Jacobian entry " << g << ", truncation RMS " << truncation
                                        << ", rounding ~" << rounding << ", tolerance "
                                        << tol / g << " of it");
  REQUIRE(tol < 1e-6 * g);  // the check is sharp: relative 1e-6 or better
  const auto pts = test::random_points(12, box, 31);
  double worst = 0.0;
  for (const Vec3& x : pts) {
    const WindJet j = w.jet(x);
    for (int a = 0; a < 3; ++a) {
      Vec3 e{};
      e[a] = h;
      const Vec3 fd = (w.velocity(x + e) - w.velocity(x - e)) / (2.0 * h);
      for (int c = 0; c < 3; ++c) {
        CAPTURE(a);
        CAPTURE(c);
        const double err = std::abs(fd[c] - column(j, a)[c]);
        worst = std::max(worst, err);
        CHECK(err < tol);
      }
    }
  }
  MESSAGE("largest |finite difference - jet| = " << worst / g << " of the RMS entry");
}

TEST_CASE("jets().wind is bit-identical to velocities() and velocity()") {
  for (int n : {8, 32, 64}) {
    CAPTURE(n);
    const auto w = make_wind(n, 37);
    // 37 points: full passes plus a ragged tail, and every kernel width of velocities().
    const auto pts = test::random_points(37, w.box_length(), 41);
    std::vector<Vec3> v(pts.size());
    std::vector<WindJet> j(pts.size());
    w.velocities(pts, v);
    w.jets(pts, j);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      CAPTURE(i);
      CHECK(j[i].wind == v[i]);
      CHECK(j[i].wind == w.velocity(pts[i]));
      CHECK(w.jet(pts[i]).wind == v[i]);
    }
  }
}

TEST_CASE("jets are identical on 1 and 2 OpenMP threads and inside a parallel region") {
  // N = 64 with 20 points: passes of 8 points are 4.1e6 mode-point products, above
  // the 2^20 fork threshold, so with 2 threads the slices really run in parallel.
  const auto w = make_wind(64, 43);
  const auto pts = test::random_points(20, w.box_length(), 47);
  const auto run = [&] {
    std::vector<WindJet> out(pts.size());
    w.jets(pts, out);
    return out;
  };
#if defined(_OPENMP)
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
#endif
  const auto one = run();
  const WindJet single = w.jet(pts[5]);
#if defined(_OPENMP)
  omp_set_num_threads(2);
#endif
  const auto two = run();
  CHECK(one == two);
  CHECK(w.jet(pts[5]) == single);
  // One point per thread inside an enclosing region (the one-glider-per-thread
  // pattern): evaluation runs serially on each thread with its own scratch.
  std::vector<WindJet> nested(pts.size());
#if defined(_OPENMP)
#pragma omp parallel for schedule(dynamic) num_threads(2)
#endif
  for (int i = 0; i < static_cast<int>(pts.size()); ++i) nested[i] = w.jet(pts[i]);
#if defined(_OPENMP)
  omp_set_num_threads(saved);
#endif
  CHECK(nested == one);
}

TEST_CASE("any batch size gives the same jets as single jet() calls") {
  const auto w = make_wind(64, 53);
  const double box = w.box_length();
  const double g = derivative_rms(w, 1);
  const auto pts = test::random_points(33, box, 59);
  std::vector<WindJet> single(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) single[i] = w.jet(pts[i]);
  for (std::size_t size : {1, 3, 4, 5, 33}) {
    CAPTURE(size);
    std::vector<WindJet> out(size);
    w.jets(std::span<const Vec3>(pts.data(), size), out);
    for (std::size_t i = 0; i < size; ++i) {
      CAPTURE(i);
      // Each point's four pseudo-points are summed by the same kernel whatever
      // its position in the batch: exactly equal.
      CHECK(out[i] == single[i]);
    }
  }
  std::vector<WindJet> none;
  CHECK_NOTHROW(w.jets({}, none));
  // Periodicity: a shifted point is reduced into the box with a rounding of
  // ~box * eps in position, i.e. ~k_max * box * eps ~ 1e-13 of the gradient.
  const Vec3 shifted = pts[0] + Vec3{-box, 2.0 * box, 3.0 * box};
  const WindJet js = w.jet(shifted);
  for (int a = 0; a < 3; ++a) CHECK(norm(column(js, a) - column(single[0], a)) < 1e-11 * g);
}

TEST_CASE("jets() size mismatch throws soaring::invalid_argument naming the parameter") {
  const auto w = make_wind(8, 1);
  const auto pts = test::random_points(4, w.box_length(), 1);
  std::vector<WindJet> wrong(3);
  try {
    w.jets(pts, wrong);
    FAIL("no exception");
  } catch (const soaring::invalid_argument& e) {
    CHECK(e.parameter() == "FourierWind::jets out.size()");
    CHECK(std::string(e.what()).find("FourierWind::jets out.size()") != std::string::npos);
    CHECK(std::string(e.what()).find("allowed") != std::string::npos);
  }
  CHECK(wrong == std::vector<WindJet>(3));  // nothing written
}

TEST_CASE("UniformWind jets have zero gradient; WindJet::along is (u . grad) w") {
  const UniformWind u(Vec3{0.3, -0.1, 0.2});
  const WindJet j = u.jet({1.0, 2.0, 3.0});
  CHECK(j.wind == Vec3{0.3, -0.1, 0.2});
  CHECK(j.dx == Vec3{});
  CHECK(j.dy == Vec3{});
  CHECK(j.dz == Vec3{});
  const auto pts = test::random_points(5, 10.0, 3);
  std::vector<WindJet> out(pts.size());
  u.jets(pts, out);
  for (const WindJet& o : out) CHECK(o == j);
  CHECK(j.along({4.0, 5.0, 6.0}) == Vec3{});
  // along(u) = u_x dw/dx + u_y dw/dy + u_z dw/dz (small integers: exact).
  constexpr WindJet k{{}, {1.0, 2.0, 3.0}, {10.0, 20.0, 30.0}, {100.0, 200.0, 300.0}};
  static_assert(k.along({1.0, 0.0, 0.0}) == Vec3{1.0, 2.0, 3.0});
  static_assert(k.along({2.0, -1.0, 1.0}) == Vec3{92.0, 184.0, 276.0});
  // The advective derivative of a real field along a path, by finite
  // differences of velocity() along x + s u: d/ds w(x + s u) = (u . grad) w.
  const auto w = make_wind(16, 61);
  const Vec3 x{3.0, 7.0, 11.0}, dir{0.6, -0.8, 0.3};
  const double s = 1e-4;
  const Vec3 fd = (w.velocity(x + s * dir) - w.velocity(x - s * dir)) / (2.0 * s);
  // Same error budget as the N = 64 finite-difference test (N = 16 has k_max
  // 4.5 times smaller): 1e-6 of the RMS gradient is generous.
  CHECK(norm(fd - w.jet(x).along(dir)) < 1e-6 * derivative_rms(w, 1));
}

TEST_CASE("the divergence is not zero: its box RMS is sqrt(sum_n |k_n . c_n|^2)") {
  // The model's components are independent scalar fields (docs/wind.md), not a
  // solenoidal field, so div w = sum_a d w_a / d x_a does not vanish. On the N^3
  // lattice points the grid mean of div^2 equals sum_n |k_n . c_n|^2 over the
  // full lattice exactly (discrete Parseval: div^2 has wavenumbers |n_a| <= N - 2
  // < N, so no aliasing); its expectation is sum_n P_n |k_n|^2 > 0.
  const int n = 16;
  const auto w = make_wind(n, 67);
  const double box = w.box_length();
  const int k = w.lattice().kmax();
  const double base = 2.0 * std::numbers::pi / box;
  double exact = 0.0, expected = 0.0, var = 0.0, cross_var = 0.0;
  for (int nx = -k; nx <= k; ++nx)
    for (int ny = -k; ny <= k; ++ny)
      for (int nz = -k; nz <= k; ++nz) {
        const std::complex<double> kc =
            base * (double(nx) * w.coefficient(0, nx, ny, nz) +
                    double(ny) * w.coefficient(1, nx, ny, nz) +
                    double(nz) * w.coefficient(2, nx, ny, nz));
        exact += std::norm(kc);
        const double a = w.mode_variance(nx, ny, nz) * base * base * (nx * nx + ny * ny + nz * nz);
        expected += a;
        // |k.c_n|^2 is exponential with mean a (k.c_n is a complex Gaussian of
        // variance a) and each term appears twice (n and -n): variance 2 a^2 per n.
        var += 2.0 * a * a;
        // The cross terms 2 sum_{a<b} (d_a w_a)(d_b w_b) average over the grid to
        // 2 sum_{a<b} sum_n Re(k_a c_{a,n} conj(k_b c_{b,n})), mean 0; per n the
        // product of two independent complex Gaussians has Re-variance
        // k_a^2 k_b^2 P^2 / 2, and n, -n give equal terms: 4 k_a^2 k_b^2 P^2 per n.
        const double p = w.mode_variance(nx, ny, nz), b2 = base * base;
        const double kx2 = b2 * nx * nx, ky2 = b2 * ny * ny, kz2 = b2 * nz * nz;
        cross_var += 4.0 * p * p * (kx2 * ky2 + kx2 * kz2 + ky2 * kz2);
      }
  std::vector<Vec3> grid;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int l = 0; l < n; ++l) grid.push_back(Vec3{i * box / n, j * box / n, l * box / n});
  std::vector<WindJet> jets(grid.size());
  w.jets(grid, jets);
  double mean_div2 = 0.0, mean_diag2 = 0.0;
  for (const WindJet& j : jets) {
    const double div = j.dx.x + j.dy.y + j.dz.z;
    mean_div2 += div * div;
    mean_diag2 += j.dx.x * j.dx.x + j.dy.y * j.dy.y + j.dz.z * j.dz.z;
  }
  mean_div2 /= static_cast<double>(grid.size());
  mean_diag2 /= static_cast<double>(grid.size());
  MESSAGE("N = 16: grid mean div^2 = " << mean_div2 << ", sum |k.c|^2 = " << exact
                                       << ", expectation " << expected << " +- "
                                       << std::sqrt(var));
  // Rounding of 4096 squared jets (each good to ~1e-14): 1e-12 relative.
  CHECK(mean_div2 == doctest::Approx(exact).epsilon(1e-12));
  // This field's value is within 4 standard deviations of its expectation
  // (the relative SD is ~3%: thousands of modes), which is far from zero.
  CHECK(std::abs(exact - expected) < 4.0 * std::sqrt(var));
  CHECK(expected > 10.0 * std::sqrt(var));
  // Independent components: E div^2 = sum_a E (d w_a / d x_a)^2, so the
  // divergence is as large as the diagonal of the Jacobian (a solenoidal field
  // would give 0); the difference is the cross terms, within 4 of their SDs.
  MESSAGE("grid mean of the squared diagonal " << mean_diag2 << ", cross terms "
                                               << mean_div2 - mean_diag2 << " +- "
                                               << std::sqrt(cross_var));
  CHECK(std::abs(mean_div2 - mean_diag2) < 4.0 * std::sqrt(cross_var));
  CHECK(mean_diag2 > 10.0 * std::sqrt(cross_var));
}
