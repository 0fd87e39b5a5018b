// The FFT lattice (docs/wind.md): lattice values equal the direct mode sum;
// interpolation errors on the lattice are measured against the direct sum.

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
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

TEST_CASE("interpolation reproduces lattice values and its error is as documented") {
  // N = 64 field (the default), 600 random points, RMS error relative to the
  // field RMS. The bounds are the measured values (docs/wind.md) plus ~15%
  // margin for a different field; they fail if an interpolant loses an order.
  const auto w = make_wind(64, 8);
  const auto pts = test::random_points(600, w.box_length(), 17);
  std::vector<Vec3> exact(pts.size());
  w.velocities(pts, exact);
  const double scale = rms_of(exact);
  struct Case {
    int oversample;
    Interpolation how;
    double low, high;  // accepted range of the relative RMS error
  };
  for (const Case cs : {Case{1, Interpolation::trilinear, 0.08, 0.16},
                        Case{1, Interpolation::tricubic, 0.03, 0.10},
                        Case{2, Interpolation::trilinear, 0.025, 0.05},
                        Case{2, Interpolation::tricubic, 0.004, 0.013}}) {
    LatticeTransform fft(64, cs.oversample);
    const GridField g = fft.transform(w);
    // At grid points both interpolants return the grid value exactly.
    const Vec3 node{5 * g.spacing(), 7 * g.spacing(), 11 * g.spacing()};
    CHECK(norm(g.velocity(node, cs.how) - g.at(5, 7, 11)) < 1e-15 * scale * 10);
    std::vector<Vec3> err(pts.size());
    for (std::size_t i = 0; i < pts.size(); ++i) err[i] = g.velocity(pts[i], cs.how) - exact[i];
    const double rel = rms_of(err) / scale;
    CAPTURE(cs.oversample);
    CAPTURE(static_cast<int>(cs.how));
    CAPTURE(rel);
    const std::string name = cs.how == Interpolation::tricubic ? "tricubic" : "trilinear";
    MESSAGE("grid " << g.m() << "^3 " << name << ": relative RMS error " << rel);
    CHECK(rel > cs.low);
    CHECK(rel < cs.high);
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
