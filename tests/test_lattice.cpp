// The FFT lattice (docs/wind.md): lattice values equal the direct mode sum;
// interpolation errors on the lattice against the direct sum and against
// their expectation from the field's modes.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "support.hpp"

using namespace soaring;
using soaring::test::make_wind;

namespace {

double rms_of(const std::vector<Vec3>& v) {
  double s = 0.0;
  for (const Vec3& x : v) s += norm_squared(x);
  return std::sqrt(s / (3.0 * static_cast<double>(v.size())));
}

}  // namespace

TEST_CASE("FFT lattice values equal the direct sum to 1e-12 relative") {
  struct Case {
    int n, oversample;
    int stride;  // check every stride-th lattice point along each axis
  };
  for (const Case cs : {Case{8, 1, 1}, Case{16, 1, 1}, Case{16, 2, 1}, Case{24, 1, 3},
                        Case{64, 1, 13}, Case{64, 2, 29}}) {
    CAPTURE(cs.n);
    CAPTURE(cs.oversample);
    auto w = make_wind(cs.n, 31, 16.0);
    w.advance(3.0);  // a state that is not the initial draw
    LatticeTransform fft(cs.n, cs.oversample);
    const GridField g = fft.transform(w);
    REQUIRE(g.m() == cs.n * cs.oversample);
    std::vector<Vec3> pts, lattice;
    for (int i = 0; i < g.m(); i += cs.stride)
      for (int j = 0; j < g.m(); j += cs.stride)
        for (int l = 0; l < g.m(); l += cs.stride) {
          pts.push_back(Vec3{i * g.spacing(), j * g.spacing(), l * g.spacing()});
          lattice.push_back(g.at(i, j, l));
        }
    std::vector<Vec3> direct(pts.size());
    w.velocities(pts, direct);
    const double scale = rms_of(direct);
    double worst = 0.0;
    for (std::size_t p = 0; p < pts.size(); ++p)
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(direct[p][c] - lattice[p][c]));
    CAPTURE(worst / scale);
    // Both are sums of ~N^3 terms in double precision: rounding ~1e-15 relative.
    CHECK(worst < 1e-12 * scale);
  }
}

TEST_CASE("a transform object is reusable and shares its plan") {
  auto w = make_wind(16, 2);
  LatticeTransform a(16), b(16);
  const GridField g1 = a.transform(w);
  w.advance(1.0);
  GridField g2(a.grid_size(), w.box_length());
  a.transform(w, g2);
  const GridField g3 = b.transform(w);
  CHECK(g2.at(1, 2, 3) == g3.at(1, 2, 3));
  CHECK_FALSE(g1.at(1, 2, 3) == g2.at(1, 2, 3));
  CHECK_THROWS_AS(LatticeTransform(8).transform(w), soaring::invalid_argument);
  CHECK_THROWS_AS(LatticeTransform(16, 0), soaring::invalid_argument);
}

namespace {

// The expected squared interpolation error of this field at a uniformly
// random point, per component, from its modes. The interpolants are tensor
// products of 1-D weights w_m(u) on nodes m (trilinear: m = 0, 1;
// Catmull-Rom: m = -1..2), so a stored mode c e^(i k.x) with theta_j =
// k_j h is interpolated as c e^(i k.x0) prod_j A_j(u_j), A(u) = sum_m w_m(u)
// e^(i m theta), against the exact c e^(i k.x0) prod_j e^(i u_j theta_j).
// With u_j independent and uniform on [0, 1),
//   E|prod A_j - prod B_j|^2 = prod E|A_j|^2 - 2 Re prod E[A_j conj B_j] + 1,
// and different modes do not interfere on average over the box (their
// wavevectors differ by less than a grid's reciprocal vector), so
//   E err^2 = sum_stored 2 |c_n|^2 e_n   (w = 2 Re sum_stored c_n e^(i k.x)).
double expected_interpolation_mse(const FourierWind& w, int grid, Interpolation how) {
  const ModeLattice& lat = w.lattice();
  const int k = lat.kmax();
  // Per axis and index n_j: E|A|^2 and E[A conj B], by Simpson's rule on
  // 4000 intervals (smooth integrands: error ~1e-15).
  std::vector<double> a2(2 * k + 1);
  std::vector<std::complex<double>> ab(2 * k + 1);
  for (int n = -k; n <= k; ++n) {
    const double theta = 2.0 * std::numbers::pi * n / grid;
    const int steps = 4000;
    double s2 = 0.0;
    std::complex<double> sab = 0.0;
    for (int q = 0; q <= steps; ++q) {
      const double u = static_cast<double>(q) / steps;
      const double weight = (q == 0 || q == steps) ? 1.0 : (q % 2 ? 4.0 : 2.0);
      std::complex<double> a = 0.0;
      if (how == Interpolation::trilinear) {
        a = (1.0 - u) + u * std::polar(1.0, theta);
      } else {
        double cr[4];
        detail::catmull_rom(u, cr);
        for (int m = 0; m < 4; ++m) a += cr[m] * std::polar(1.0, (m - 1) * theta);
      }
      s2 += weight * std::norm(a);
      sab += weight * a * std::polar(1.0, -u * theta);
    }
    a2[n + k] = s2 / (3.0 * steps);
    ab[n + k] = sab / (3.0 * steps);
  }
  double sum = 0.0;
  for (int c = 0; c < 3; ++c)
    for (int nz = 0; nz <= k; ++nz)
      for (int ny = -k; ny <= k; ++ny)
        for (int nx = -k; nx <= k; ++nx) {
          if (!lat.live(nx, ny, nz)) continue;
          const std::size_t i = lat.index(nx, ny, nz);
          const double power = w.real_part(c)[i] * w.real_part(c)[i] +
                               w.imag_part(c)[i] * w.imag_part(c)[i];
          const double e = a2[nx + k] * a2[ny + k] * a2[nz + k] -
                           2.0 * (ab[nx + k] * ab[ny + k] * ab[nz + k]).real() + 1.0;
          sum += 2.0 * power * e;
        }
  return sum / 3.0;  // per component
}

}  // namespace

TEST_CASE("interpolation reproduces lattice values; its error is the expectation from the modes") {
  // N = 64 field (the default), 600 random points x 3 components. The
  // measured mean squared error is compared with its expectation over
  // uniform points for this field (expected_interpolation_mse) within 4
  // standard errors of the sample mean (the SE from the sample's own spread;
  // the errors at random points in a 500 m box are nearly independent).
  // The relative RMS errors printed are those of docs/wind.md.
  const auto w = make_wind(64, 8);
  const auto pts = test::random_points(600, w.box_length(), 17);
  std::vector<Vec3> exact(pts.size());
  w.velocities(pts, exact);
  const double scale = rms_of(exact);
  for (const int oversample : {1, 2})
    for (const Interpolation how : {Interpolation::trilinear, Interpolation::tricubic}) {
      LatticeTransform fft(64, oversample);
      const GridField g = fft.transform(w);
      // At grid points both interpolants return the grid value exactly.
      const Vec3 node{5 * g.spacing(), 7 * g.spacing(), 11 * g.spacing()};
      CHECK(norm(g.velocity(node, how) - g.at(5, 7, 11)) < 1e-15 * scale * 10);
      double sum = 0.0, sum2 = 0.0;
      for (std::size_t i = 0; i < pts.size(); ++i) {
        const Vec3 e = g.velocity(pts[i], how) - exact[i];
        for (int c = 0; c < 3; ++c) {
          sum += e[c] * e[c];
          sum2 += e[c] * e[c] * e[c] * e[c];
        }
      }
      const double n = 3.0 * static_cast<double>(pts.size());
      const double mse = sum / n;
      const double se = std::sqrt((sum2 / n - mse * mse) / (n - 1.0));
      const double expected = expected_interpolation_mse(w, g.m(), how);
      const std::string name = how == Interpolation::tricubic ? "tricubic" : "trilinear";
      CAPTURE(g.m());
      CAPTURE(name);
      MESSAGE("grid " << g.m() << "^3 " << name << ": relative RMS error "
                      << std::sqrt(mse) / scale << " (expected " << std::sqrt(expected) / scale
                      << "), mean squared error " << mse << " +- " << se << ", expected "
                      << expected);
      CHECK(std::abs(mse - expected) < 4.0 * se);
      // The band is narrow enough to tell an interpolant from the next:
      // 4 SE is below a third of the expected error.
      CHECK(4.0 * se < expected / 3.0);
    }
}

TEST_CASE("interpolation is periodic") {
  const auto w = make_wind(16, 3);
  const GridField g = LatticeTransform(16, 2).transform(w);
  const double L = g.box_length();
  const Vec3 x{0.3 * L, 0.99 * L, 0.001 * L};
  for (Interpolation how : {Interpolation::trilinear, Interpolation::tricubic}) {
    CHECK(norm(g.velocity(x, how) - g.velocity(x + Vec3{L, -L, 2 * L}, how)) < 1e-12);
  }
}

TEST_CASE("the pruned transform equals FFTW's full 3-D plan") {
  // Same 1-D transforms of the same nonzero lines, in double: measured
  // bit-identical for N = 64 (oversample 1 and 2); asserted to rounding of
  // the FFT, 1e-14 of the largest value (N = 6, 10: N / 2 odd).
  for (int n : {6, 8, 10, 16}) {
    for (int os : {1, 2, 3}) {
      auto w = make_wind(n, 23, 16.0);
      w.advance(1.5);
      LatticeTransform pruned(n, os), full(n, os, LatticeMethod::full_plan);
      CHECK(pruned.method() == LatticeMethod::pruned);
      const GridField a = pruned.transform(w), b = full.transform(w);
      double err = 0.0, largest = 0.0;
      for (int c = 0; c < 3; ++c)
        for (std::size_t i = 0; i < a.component(c).size(); ++i) {
          err = std::max(err, std::abs(a.component(c)[i] - b.component(c)[i]));
          largest = std::max(largest, std::abs(b.component(c)[i]));
        }
      CAPTURE(n);
      CAPTURE(os);
      CHECK(err <= 1e-14 * largest);
      // Reusing the buffers (their zero padding must survive a transform).
      w.advance(0.5);
      GridField a2(pruned.grid_size(), w.box_length());
      pruned.transform(w, a2);
      const GridField b2 = full.transform(w);
      double err2 = 0.0;
      for (int c = 0; c < 3; ++c)
        for (std::size_t i = 0; i < a2.component(c).size(); ++i)
          err2 = std::max(err2, std::abs(a2.component(c)[i] - b2.component(c)[i]));
      CHECK(err2 <= 1e-14 * largest);
    }
  }
  CHECK_THROWS_AS(LatticeTransform(8, 1, static_cast<LatticeMethod>(5)), soaring::invalid_argument);
}
