// The full-information predictor (docs/full_information.md): FullInformation<Field, Decay>.
//
// Numerical oracles: the field's own direct mode sum (velocity()) at lead 0;
// a naive per-mode decayed sum (full complex lattice, written independently
// of the library's half-spectrum kernel); the FFT lattice of an exactly
// decayed copy of the field (isolates the error of the interpolation in
// time); the closed-form K(0, s); naive sums over the modes for the
// variance; LatticeTransform for the streamed planes.

#include "soaring/predict/full_information.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#if defined(_OPENMP)
#include <omp.h>
#endif

#include "soaring/predict/concepts.hpp"
#include "support.hpp"

using namespace soaring;

namespace {

static_assert(Predictor<FullInformation<>>);
static_assert(Predictor<FullInformation<FourierWind, ScalarDecay>>);

using ModeFi = FullInformation<FourierWind, ModeDecay>;
using ScalarFi = FullInformation<FourierWind, ScalarDecay>;

FullInformationParams direct_params() {
  FullInformationParams p;
  p.lookup = SpatialLookup::direct;
  return p;
}

// RMS of |a - b| over RMS of |b| (all three components).
double relative_rms(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double e = 0.0, r = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    e += norm_squared(a[i] - b[i]);
    r += norm_squared(b[i]);
  }
  return std::sqrt(e / r);
}

template <class P>
std::vector<Vec3> predictions(const P& p, double t, const std::vector<Vec3>& xs) {
  std::vector<Vec3> out;
  out.reserve(xs.size());
  for (const Vec3& x : xs) out.push_back(p.predict(t, x));
  return out;
}

std::vector<Vec3> exact(const FourierWind& w, const std::vector<Vec3>& xs) {
  std::vector<Vec3> out(xs.size());
  w.velocities(xs, out);
  return out;
}

// Naive conditional mean s ahead: sum over the full lattice of
// c_n e^(-s / tau_n) e^(i k_n . x), real part.
Vec3 naive_decayed(const FourierWind& w, double s, const Vec3& x) {
  const int k = w.lattice().kmax();
  const double base = 2.0 * std::numbers::pi / w.box_length();
  Vec3 out;
  for (int c = 0; c < 3; ++c) {
    std::complex<double> sum = 0.0;
    for (int nx = -k; nx <= k; ++nx)
      for (int ny = -k; ny <= k; ++ny)
        for (int nz = -k; nz <= k; ++nz) {
          const double decay = std::exp(-s / w.mode_time_scale(nx, ny, nz));
          sum += decay * w.coefficient(c, nx, ny, nz) *
                 std::polar(1.0, base * (nx * x.x + ny * x.y + nz * x.z));
        }
    out[c] = sum.real();
  }
  return out;
}

// Naive ModeDecay variance: sum over the full lattice of P_n (1 - e^(-2 s / tau_n)).
double naive_variance(const FourierWind& w, double s) {
  const int k = w.lattice().kmax();
  double v = 0.0;
  for (int nx = -k; nx <= k; ++nx)
    for (int ny = -k; ny <= k; ++ny)
      for (int nz = -k; nz <= k; ++nz) {
        if (nx == 0 && ny == 0 && nz == 0) continue;
        v += w.mode_variance(nx, ny, nz) * -std::expm1(-2.0 * s / w.mode_time_scale(nx, ny, nz));
      }
  return v;
}

// Expected relative RMS error (over fields and points, relative to sigma) of
// interpolating e^(-s / tau_n) in s from nodes j h: 4-point Lagrange as
// FullInformation does it (nodes j0 .. j0 + 3, j0 = clamp(floor(s / h) - 1,
// 0, J - 4)) and, for comparison, cubic Hermite from values and derivatives
// at the two nodes around s. Exact per mode: the error field is
// sum_n c_n (I[e^(-s/tau_n)] - e^(-s/tau_n)) e^(i k.x).
struct TimeError {
  double lagrange = 0.0, hermite = 0.0;
};
TimeError expected_time_error(const FourierWind& w, double h, int nodes, double s) {
  const KolmogorovSpectrum& sp = w.spectrum();
  double el = 0.0, eh = 0.0, total = 0.0;
  const int j0 = std::clamp(static_cast<int>(std::floor(s / h)) - 1, 0, nodes - 4);
  const double u = s / h - j0;
  const int i = std::min(static_cast<int>(std::floor(s / h)), nodes - 2);
  const double t = s / h - i;
  for (int q = 1; q <= sp.max_n2(); ++q) {
    if (sp.multiplicity(q) == 0) continue;
    const double p = 2.0 * sp.multiplicity(q) * sp.variance(q), tau = sp.time_scale(q);
    total += p;
    const double e = std::exp(-s / tau);
    double lag = 0.0;
    for (int a = 0; a < 4; ++a) {
      double wa = 1.0;
      for (int b = 0; b < 4; ++b)
        if (b != a) wa *= (u - b) / (a - b);
      lag += wa * std::exp(-(j0 + a) * h / tau);
    }
    const double f0 = std::exp(-i * h / tau), f1 = std::exp(-(i + 1) * h / tau);
    const double d0 = -f0 * h / tau, d1 = -f1 * h / tau;
    const double t2 = t * t, t3 = t2 * t;
    const double her = (2 * t3 - 3 * t2 + 1) * f0 + (t3 - 2 * t2 + t) * d0 + (3 * t2 - 2 * t3) * f1 +
                       (t3 - t2) * d1;
    el += p * (lag - e) * (lag - e);
    eh += p * (her - e) * (her - e);
  }
  return {std::sqrt(el / total), std::sqrt(eh / total)};
}

}  // namespace

TEST_CASE("LatticePlanes equals LatticeTransform") {
  // The streamed, pruned transform does the same 1-D passes as FFTW's 3-D
  // plan (measured: bit-identical for N = 8, 16, 64 and oversample 1-3);
  // asserted to rounding of the FFT, 1e-14 of the largest value.
  for (int n : {8, 16}) {
    for (int os : {1, 2, 3}) {
      const FourierWind w = test::make_wind(n, 5);
      LatticeTransform lt(n, os);
      const GridField g = lt.transform(w);
      LatticePlanes planes(n, os, 2);
      std::vector<double> factor(static_cast<std::size_t>(w.lattice().max_n2()) + 1, 0.5);
      for (int c = 0; c < 3; ++c) {
        planes.load(0, c, w);
        planes.load(1, c, w, factor);
      }
      auto scratch = planes.make_scratch();
      const int m = n * os;
      std::vector<double> out(static_cast<std::size_t>(m) * m), half(out.size());
      double err = 0.0, err_half = 0.0, largest = 0.0;
      for (int c = 0; c < 3; ++c)
        for (int i = 0; i < m; ++i) {
          planes.plane(0, c, i, scratch, out);
          planes.plane(1, c, i, scratch, half);
          const auto gc = g.component(c);
          for (std::size_t j = 0; j < out.size(); ++j) {
            const double ref = gc[static_cast<std::size_t>(i) * out.size() + j];
            err = std::max(err, std::abs(out[j] - ref));
            err_half = std::max(err_half, std::abs(half[j] - 0.5 * ref));
            largest = std::max(largest, std::abs(ref));
          }
        }
      CAPTURE(n);
      CAPTURE(os);
      CHECK(err <= 1e-14 * largest);
      CHECK(err_half <= 1e-14 * largest);
    }
  }
}

TEST_CASE("LatticePairs equals LatticeTransform to float rounding") {
  // Pair 0 = (u, v), pair 1 = (0.5 w, nothing): float passes of the pruned
  // complex transform against the double 3-D transform. Float rounding of
  // the inputs and of ~log2(M^3) passes: measured <= 2.3e-7 of the largest
  // value for these cases; bound 2e-6.
  for (int n : {6, 8, 16}) {
    for (int os : {1, 2, 3}) {
      const FourierWind w = test::make_wind(n, 5);
      LatticeTransform lt(n, os, LatticeMethod::full_plan);
      const GridField g = lt.transform(w);
      LatticePairs pairs(n, os, 2);
      std::vector<double> factor(static_cast<std::size_t>(w.lattice().max_n2()) + 1, 0.5);
      auto scratch = pairs.make_scratch();
      pairs.load(0, w, {0, {}}, {1, {}}, scratch);
      pairs.load(1, w, {2, factor}, {}, scratch);
      const int m = n * os;
      const std::size_t mm = static_cast<std::size_t>(m) * m;
      auto buf = detail::fftw_floats(2 * mm);
      double err = 0.0, largest = 0.0, imag_zero = 0.0;
      for (int i = 0; i < m; ++i) {
        pairs.plane(0, i, scratch, buf.get());
        for (std::size_t j = 0; j < mm; ++j) {
          const double u = g.component(0)[i * mm + j], v = g.component(1)[i * mm + j];
          err = std::max({err, std::abs(buf[2 * j] - u), std::abs(buf[2 * j + 1] - v)});
          largest = std::max({largest, std::abs(u), std::abs(v)});
        }
        pairs.plane(1, i, scratch, buf.get());
        for (std::size_t j = 0; j < mm; ++j) {
          const double ww = g.component(2)[i * mm + j];
          err = std::max(err, std::abs(buf[2 * j] - 0.5 * ww));
          imag_zero = std::max(imag_zero, static_cast<double>(std::abs(buf[2 * j + 1])));
        }
      }
      CAPTURE(n);
      CAPTURE(os);
      CAPTURE(err / largest);
      CHECK(err <= 2e-6 * largest);
      CHECK(imag_zero <= 2e-6 * largest);  // the missing part is zero to rounding
    }
  }
}

TEST_CASE("FullInformation paired-float lattice equals the double-precision one to float rounding") {
  // Same interpolant and storage, lattices from float (LatticePairs) and
  // double (LatticePlanes) transforms: the difference is the float FFT's
  // rounding, measured <= 1.3e-7 (ModeDecay) and 1.2e-7 (ScalarDecay) of
  // the field RMS at N = 32; bound 1e-6, as for the float storage.
  FourierWind w = test::make_wind(32, 13, 16.0);
  w.advance(2.0);
  FullInformationParams ref;
  ref.lattice_fft = LatticeFft::planes_double;
  const ModeFi fast(w), slow(w, ref);
  const ScalarFi sfast(w), sslow(w, ref);
  const auto xs = test::random_points(400, w.box_length(), 19);
  for (double s : {0.0, 2.3, 7.0, 10.5}) {
    const double e = relative_rms(predictions(fast, fast.time() + s, xs),
                                  predictions(slow, slow.time() + s, xs));
    const double es = relative_rms(predictions(sfast, sfast.time() + s, xs),
                                   predictions(sslow, sslow.time() + s, xs));
    CAPTURE(s);
    MESSAGE("paired float vs double lattice at lead " << s << ": " << e << " (scalar " << es
                                                      << ")");
    CHECK(e <= 1e-6);
    CHECK(es <= 1e-6);
  }
  CHECK_THROWS_AS(ModeFi(w, [] {
                    FullInformationParams p;
                    p.lattice_fft = static_cast<LatticeFft>(7);
                    return p;
                  }()),
                  soaring::invalid_argument);
}

TEST_CASE("FullInformation lattice at lead 0 equals the field to the interpolation error") {
  // Measured RMS error relative to the field's RMS (600 random points,
  // tau_c = 32 s, oversample 2): N = 16 (32^3 points): tricubic 1.34%,
  // trilinear 6.2%; N = 64 (128^3): tricubic 0.94%, trilinear 3.9%
  // (docs/wind.md: 0.92% and 3.7% for GridField in double, another field).
  // Small N has relatively more variance near the lattice's cut-off, hence
  // the larger error. Bounds ~25% above: another field or point set moves
  // these by a few percent of themselves; losing an order of the
  // interpolant would multiply them.
  struct Case {
    int n;
    Interpolation how;
    double bound;
  };
  for (const Case& cs : {Case{16, Interpolation::tricubic, 0.017},
                         Case{16, Interpolation::trilinear, 0.078},
                         Case{64, Interpolation::tricubic, 0.0115},
                         Case{64, Interpolation::trilinear, 0.049}}) {
    const FourierWind w = test::make_wind(cs.n, 11);
    FullInformationParams p;
    p.interpolation = cs.how;
    const ModeFi fi(w, p);
    const auto xs = test::random_points(600, w.box_length(), 21);
    const double err = relative_rms(predictions(fi, fi.time(), xs), exact(w, xs));
    CAPTURE(cs.n);
    CAPTURE(static_cast<int>(cs.how));
    const std::string name = cs.how == Interpolation::tricubic ? "tricubic" : "trilinear";
    MESSAGE("lead-0 lattice error N = " << cs.n << " " << name << ": " << err);
    CHECK(err <= cs.bound);
    CHECK(err >= 0.5 * cs.bound);  // sanity: the interpolant is not secretly exact
  }
}

TEST_CASE("FullInformation lattice float storage costs only float rounding") {
  // Against GridField (the same 32^3 lattice in double, same Catmull-Rom
  // interpolant): the difference is float rounding of the stored values and
  // weights, of the 64-term sum and of the float FFT (LatticePairs):
  // measured 1.1e-7 of the field RMS (9.1e-8 with the double LatticePlanes).
  // Bound 1e-6: far below the 0.9% interpolation error it accompanies.
  const FourierWind w = test::make_wind(16, 2);
  const ModeFi fi(w);
  LatticeTransform lt(16, 2);
  const GridField g = lt.transform(w);
  const auto xs = test::random_points(500, w.box_length(), 4);
  std::vector<Vec3> ref;
  for (const Vec3& x : xs) ref.push_back(g.tricubic(x));
  const double err = relative_rms(predictions(fi, fi.time(), xs), ref);
  MESSAGE("float storage error: " << err);
  CHECK(err <= 1e-6);
}

TEST_CASE("FullInformation direct path at lead 0 is the field itself") {
  // The direct path evaluates a copy of the field with FourierWind::velocity
  // (modes scaled by e^0 = 1 exactly, or not at all): identical bits.
  const FourierWind w = test::make_wind(16, 3);
  const ModeFi md(w, direct_params());
  const ScalarFi sd(w, direct_params());
  for (const Vec3& x : test::random_points(20, w.box_length(), 5)) {
    CHECK(md.predict(md.time(), x) == w.velocity(x));
    CHECK(sd.predict(sd.time(), x) == w.velocity(x));
  }
}

TEST_CASE("FullInformation ModeDecay direct path equals the naive decayed mode sum") {
  // N = 8, tau_c = 16 s: the library's half-spectrum sum of a scaled copy
  // against the full complex sum with e^(-s/tau_n) per mode. Both are sums
  // of ~700 terms of size ~0.01: rounding ~1e-15; bound 1e-13 absolute
  // (v_c; the winds are ~0.1).
  FourierWind w = test::make_wind(8, 7, 16.0);
  w.advance(3.0);
  const ModeFi fi(w, direct_params());
  for (double s : {0.0, 0.7, 2.5, 6.0, 10.5}) {
    for (const Vec3& x : test::random_points(5, w.box_length(), 9)) {
      const Vec3 a = fi.predict(fi.time() + s, x);
      const Vec3 b = naive_decayed(w, s, x);
      CAPTURE(s);
      CHECK(norm(a - b) <= 1e-13);
    }
  }
}

TEST_CASE("FullInformation ModeDecay lattice matches the direct path at several leads") {
  // Spatial interpolation (lead 0: 0.9%, above) plus the Lagrange
  // interpolation in s (<= 3.6e-4 at tau_c = 16 s, next test) plus float
  // rounding. Measured at N = 64, tau_c = 16 s, 100 points: 0.90% at s = 0
  // falling to 0.23% at s = 10.5 s (the decay damps the small scales that
  // carry the interpolation error). Bound 1.15% at every lead, as at lead 0.
  FourierWind w = test::make_wind(64, 13, 16.0);
  const ModeFi lat(w);
  const ModeFi dir(w, direct_params());
  const auto xs = test::random_points(100, w.box_length(), 17);
  const double h = lat.node_spacing();
  for (double s : {0.0, 0.4 * h, h, 1.37 * h, 2.5 * h, 10.5}) {
    const auto slice = dir.at_time(dir.time() + s);
    std::vector<Vec3> ref;
    for (const Vec3& x : xs) ref.push_back(slice.predict(x));
    const double err = relative_rms(predictions(lat, lat.time() + s, xs), ref);
    MESSAGE("ModeDecay lattice vs direct, s = " << s << ": " << err);
    CAPTURE(s);
    CHECK(err <= 0.0115);
  }
}

TEST_CASE("FullInformation time interpolation error matches its spectral estimate") {
  // At lattice points the spatial interpolant returns the stored values, so
  // the difference to the FFT lattice of an exactly decayed copy of the field
  // is the Lagrange error in s (plus float rounding, ~1e-7). Its expected
  // value (relative to sigma) is exact per mode (expected_time_error).
  // N = 64, tau_c = 16 s (the fastest mode has tau = 4.5 s: the worst case of
  // the study), default h = 3.5 s, 64^3 points (every second x and y plane).
  // Expected maximum over s: 3.6e-4 (Lagrange) and 3.4e-5 (Hermite from value
  // and derivative lattices, which needs twice the FFTs). The error lives in
  // the many high-k modes, so one field is close to the expectation
  // (measured within 5%); bound 1.3 x expected + 1e-6 (float rounding). At
  // the nodes only float rounding remains.
  FourierWind w = test::make_wind(64, 19, 16.0);
  FullInformationParams p;
  p.oversample = 1;
  const ModeFi fi(w, p);
  const double h = fi.node_spacing();
  const int m = fi.grid_size();
  LatticeTransform lt(64, 1);
  const double sigma = w.scales().velocity_to_nd(w.params().sigma);
  double worst_lagrange = 0.0, worst_hermite = 0.0;
  for (double s : {0.35 * h, 0.5 * h, h, 1.5 * h, 2.0 * h, 2.7 * h, fi.horizon()}) {
    FourierWind decayed = w;
    std::vector<double> factor(static_cast<std::size_t>(w.lattice().max_n2()) + 1, 1.0);
    for (std::size_t q = 1; q < factor.size(); ++q)
      factor[q] = std::exp(-s / w.spectrum().time_scale(static_cast<int>(q)));
    decayed.scale_modes(factor);
    const GridField gs = lt.transform(decayed);
    const auto slice = fi.at_time(fi.time() + s);
    double e2 = 0.0;
    const double spacing = w.box_length() / m;
    for (int i = 0; i < m; i += 2)
      for (int j = 0; j < m; j += 2)
        for (int l = 0; l < m; ++l) {
          const Vec3 x{i * spacing, j * spacing, l * spacing};
          e2 += norm_squared(slice.predict(x) - gs.at(i, j, l));
        }
    const double measured = std::sqrt(e2 / (3.0 * m * m * m / 4)) / sigma;
    const TimeError expected = expected_time_error(w, h, fi.nodes(), s);
    MESSAGE("time interpolation s = " << s << ": measured " << measured << ", expected Lagrange "
                                      << expected.lagrange << ", Hermite " << expected.hermite);
    worst_lagrange = std::max(worst_lagrange, expected.lagrange);
    worst_hermite = std::max(worst_hermite, expected.hermite);
    CAPTURE(s);
    CHECK(measured <= 1.3 * expected.lagrange + 1e-6);
    if (std::abs(s / h - std::round(s / h)) < 1e-12) CHECK(measured <= 1e-6);
  }
  CHECK(worst_lagrange <= 3.7e-4);
  CHECK(worst_hermite <= 3.5e-5);
}

TEST_CASE("FullInformation ScalarDecay is K(0, s) times the present field") {
  // Direct path: the same product of the kernel's closed form and the
  // field's own sum (identical bits). Lattice path: K(0, s) from the Hermite
  // table (<= 1e-11 from the closed form, next tests) times the lattice
  // values: against the direct path it shows only the spatial error (N = 16:
  // 1.34% at lead 0, above; bound 1.7%).
  FourierWind w = test::make_wind(16, 23, 16.0);
  const KolmogorovKernel kernel(w.params());
  const ScalarFi dir(w, direct_params());
  const ScalarFi lat(w);
  CHECK(lat.nodes() == 1);
  const auto xs = test::random_points(300, w.box_length(), 29);
  for (double s : {0.0, 0.3, 2.0, 7.7, 10.5}) {
    const double k = kernel.time_decay(s);
    for (int i = 0; i < 10; ++i) CHECK(dir.predict(dir.time() + s, xs[i]) == k * w.velocity(xs[i]));
    std::vector<Vec3> ref;
    for (const Vec3& x : xs) ref.push_back(dir.predict(dir.time() + s, x));
    const auto got = predictions(lat, lat.time() + s, xs);
    CAPTURE(s);
    CHECK(relative_rms(got, ref) <= 0.017);
    // The lattice at lead s is exactly K times the lattice at lead 0 (up to
    // the table): ratio test on the same points.
    const auto at0 = predictions(lat, lat.time(), xs);
    for (int i = 0; i < 10; ++i) CHECK(norm(got[i] - k * at0[i]) <= 1e-12);
  }
}

TEST_CASE("FullInformation Slice::predict equals predict(t, x)") {
  // Same weights, same stencil, same order of operations: identical bits.
  FourierWind w = test::make_wind(16, 31, 16.0);
  w.advance(1.5);
  const ModeFi mode(w);
  const ScalarFi scalar(w);
  const ModeFi direct(w, direct_params());
  const auto xs = test::random_points(50, w.box_length(), 37);
  for (double s : {-1.0, 0.0, 1.1, 3.5, 4.2, 9.99, 10.5, 20.0}) {
    const double t = mode.time() + s;
    const auto ms = mode.at_time(t);
    const auto ss = scalar.at_time(t);
    const auto ds = direct.at_time(t);
    CHECK(ms.valid());
    CHECK(ms.time() == t);
    for (int i = 0; i < 50; ++i) {
      CHECK(ms.predict(xs[i]) == mode.predict(t, xs[i]));
      CHECK(ss.predict(xs[i]) == scalar.predict(t, xs[i]));
      if (i < 5) CHECK(ds.predict(xs[i]) == direct.predict(t, xs[i]));
    }
    CHECK(ms.variance(xs[0]) == mode.variance(t, xs[0]));
    CHECK(ss.variance(xs[0]) == scalar.variance(t, xs[0]));
    CHECK(ds.variance(xs[0]) == direct.variance(t, xs[0]));
  }
  // Refilling a slice in place gives the same slice.
  auto slice = mode.at_time(mode.time());
  mode.at_time(mode.time() + 2.2, slice);
  CHECK(slice.predict(xs[3]) == mode.at_time(mode.time() + 2.2).predict(xs[3]));
  CHECK_THROWS_AS((void)mode.at_time(std::nan("")), soaring::invalid_argument);
}

TEST_CASE("FullInformation clamps leads to [0, H]") {
  FourierWind w = test::make_wind(16, 41, 16.0);
  w.advance(2.0);
  const ModeFi fi(w);
  const double t0 = fi.time(), hz = fi.horizon();
  CHECK(t0 == w.time());
  CHECK(hz == doctest::Approx(10.5));  // Scales::paper(): t_c = 1 s
  const auto xs = test::random_points(10, w.box_length(), 43);
  for (const Vec3& x : xs) {
    CHECK(fi.predict(t0 - 3.0, x) == fi.predict(t0, x));
    CHECK(fi.predict(t0 + hz + 5.0, x) == fi.predict(t0 + hz, x));
    CHECK(fi.predict(std::nan(""), x) == fi.predict(t0, x));
    CHECK(fi.variance(t0 - 3.0, x) == 0.0);
    CHECK(fi.variance(t0 + hz + 5.0, x) == fi.variance(t0 + hz, x));
  }
  CHECK(fi.at_time(t0 - 1.0).lead() == 0.0);
  CHECK(fi.at_time(t0 + 100.0).lead() == hz);
  CHECK(fi.lead(t0 + 1.25) == 1.25);
}

TEST_CASE("FullInformation variance") {
  // 0 at s = 0, increasing, -> sigma^2 = 0.01 v_c^2 (1 m/s per component);
  // ModeDecay equals the naive sum over every mode of the lattice (direct:
  // exact formula, ~1e-16 relative; lattice: Hermite table with steps of
  // tau_min / 256, error <= h^4 max|f''''| / 384 ~ 2e-11 sigma^2, bound
  // 1e-10 sigma^2); ScalarDecay equals
  // sigma^2 (1 - K(0, s)^2). A long horizon (2000 s, 40 s node spacing on
  // N = 8) reaches s >> tau_max = 70 s.
  FourierWind w = test::make_wind(8, 47, 16.0);
  FullInformationParams p;
  p.horizon = 2000.0;
  p.node_spacing = 40.0;
  FullInformationParams pd = p;
  pd.lookup = SpatialLookup::direct;
  const ModeFi lat(w, p);
  const ModeFi dir(w, pd);
  const ScalarFi slat(w, p);
  const ScalarFi sdir(w, pd);
  const KolmogorovKernel kernel(w.params());
  const double sigma2 = 0.01;
  const Vec3 x{1.0, 2.0, 3.0};
  for (const auto* fi : {&lat, &dir}) CHECK(fi->variance(fi->time(), x) == 0.0);
  CHECK(slat.variance(0.0, x) == 0.0);
  CHECK(sdir.variance(0.0, x) == 0.0);
  double prev = 0.0, sprev = 0.0;
  for (double s : {0.01, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 300.0, 1000.0, 2000.0}) {
    const double naive = naive_variance(w, s);
    CAPTURE(s);
    CHECK(dir.variance(s, x) == doctest::Approx(naive).epsilon(1e-13));
    CHECK(std::abs(lat.variance(s, x) - naive) <= 1e-10 * sigma2);
    CHECK(dir.variance(s, x) > prev);
    prev = dir.variance(s, x);
    const double k = kernel.time_decay(s);
    CHECK(sdir.variance(s, x) == doctest::Approx(sigma2 * (1.0 - k * k)).epsilon(1e-14));
    CHECK(std::abs(slat.variance(s, x) - sigma2 * (1.0 - k * k)) <= 1e-10 * sigma2);
    CHECK(sdir.variance(s, x) > sprev);
    sprev = sdir.variance(s, x);
  }
  // s = 2000 s >> 70 s: e^(-2 s / tau) < 1e-24 for every mode.
  CHECK(dir.variance(2000.0, x) == doctest::Approx(sigma2).epsilon(1e-12));
  CHECK(sdir.variance(2000.0, x) == doctest::Approx(sigma2).epsilon(1e-12));
  CHECK(lat.prior_variance() == doctest::Approx(sigma2));
}

TEST_CASE("FullInformation ScalarDecay table equals the closed form K(0, s)") {
  // Hermite table with the exact derivative -(E1(s/s1) - E1(s/s2)) / (s1 - s2):
  // error ~ h^4 max|K''''| / 384 = (10.5 / 512)^4 / s2^4 / 384 ~ 1e-12 at
  // tau_c = 16 s (s2 = 4.4 s); bound 1e-11.
  FourierWind w = test::make_wind(8, 51, 16.0);
  const ScalarFi fi(w);
  const KolmogorovKernel kernel(w.params());
  const Vec3 x{3.0, 1.0, 4.0};
  const Vec3 w0 = fi.predict(0.0, x);
  for (int i = 0; i <= 1000; ++i) {
    const double s = 10.5 * i / 1000.0;
    const Vec3 ws = fi.predict(s, x);
    CAPTURE(s);
    CHECK(std::abs(ws.x / w0.x - kernel.time_decay(s)) <= 1e-11);
  }
}

TEST_CASE("FullInformation frozen field: one lattice, predictions independent of s") {
  FourierWind w = test::make_wind(16, 53, WindParams::frozen);
  const ModeFi mode(w);
  const ScalarFi scalar(w);
  const ModeFi direct(w, direct_params());
  CHECK(mode.nodes() == 1);
  CHECK(scalar.nodes() == 1);
  for (const Vec3& x : test::random_points(20, w.box_length(), 59)) {
    const Vec3 m0 = mode.predict(0.0, x);
    for (double s : {0.5, 3.0, 10.5}) {
      CHECK(mode.predict(s, x) == m0);
      CHECK(scalar.predict(s, x) == m0);
      CHECK(mode.variance(s, x) == 0.0);
      CHECK(scalar.variance(s, x) == 0.0);
      CHECK(direct.variance(s, x) == 0.0);
    }
  }
  const Vec3 x{5.0, 6.0, 7.0};
  CHECK(direct.predict(4.0, x) == w.velocity(x));
}

#if defined(_OPENMP)
TEST_CASE("FullInformation results do not depend on the thread count") {
  FourierWind w = test::make_wind(32, 61, 16.0);
  const int saved = omp_get_max_threads();
  const auto xs = test::random_points(200, w.box_length(), 67);
  omp_set_num_threads(1);
  const ModeFi one(w);
  const ScalarFi sone(w);
  omp_set_num_threads(2);
  const ModeFi two(w);
  const ScalarFi stwo(w);
  omp_set_num_threads(saved);
  for (double s : {0.0, 1.3, 6.1}) {
    CHECK(predictions(one, s, xs) == predictions(two, s, xs));
    CHECK(predictions(sone, s, xs) == predictions(stwo, s, xs));
  }
  // Built inside a parallel region (serial there): the same bits again.
  std::vector<Vec3> inner;
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    {
      const ModeFi nested(w);
      inner = predictions(nested, 1.3, xs);
    }
  }
  CHECK(inner == predictions(one, 1.3, xs));
}
#endif

TEST_CASE("FullInformation update() follows the field") {
  FourierWind w = test::make_wind(16, 71, 16.0);
  ModeFi fi(w);
  const auto xs = test::random_points(300, w.box_length(), 73);
  const auto before = predictions(fi, fi.time(), xs);
  const auto stale = fi.at_time(fi.time() + 1.0);
  const std::uint64_t gen = fi.generation();
  w.advance(0.5);
  w.advance(0.5);
  fi.update(w);
  CHECK(fi.time() == w.time());
  CHECK(fi.generation() != gen);
  CHECK_FALSE(stale.valid());
  CHECK(fi.at_time(fi.time()).valid());
  // Lead 0 now is the advanced field, to the interpolation error (1.34% at
  // N = 16, above; bound 1.7%); the old state is 1 s old (every mode moved
  // by ~sqrt(2 dt / tau) >= 18%; bound 5%).
  const auto now = exact(w, xs);
  CHECK(relative_rms(predictions(fi, fi.time(), xs), now) <= 0.017);
  CHECK(relative_rms(before, now) >= 0.05);
  // A field with other parameters is refused.
  const FourierWind other = test::make_wind(16, 71, 32.0);
  CHECK_THROWS_AS(fi.update(other), soaring::invalid_argument);
  // The direct path follows too.
  ModeFi dir(w, direct_params());
  w.advance(0.5);
  dir.update(w);
  CHECK(dir.predict(dir.time(), xs[0]) == w.velocity(xs[0]));
}

TEST_CASE("FullInformationParams: bad values throw naming the parameter") {
  const FourierWind w = test::make_wind(8, 79);
  const auto expect = [&](FullInformationParams p, const std::string& name) {
    try {
      const ModeFi fi(w, p);
      FAIL("no exception for " << name);
    } catch (const soaring::invalid_argument& e) {
      CHECK(e.parameter() == name);
      CHECK(std::string(e.what()).find(name) != std::string::npos);
    }
  };
  FullInformationParams p;
  p.oversample = 0;
  expect(p, "FullInformationParams.oversample");
  p.oversample = 5;
  expect(p, "FullInformationParams.oversample");
  p = {};
  for (double h : {0.0, -1.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
    p.horizon = h;
    expect(p, "FullInformationParams.horizon");
  }
  p = {};
  for (double h : {0.0, -2.0, std::nan("")}) {
    p.node_spacing = h;
    expect(p, "FullInformationParams.node_spacing");
  }
  p = {};
  p.node_spacing = 0.1;  // 106 nodes for 10.5 s
  expect(p, "FullInformationParams.node_spacing");
  p = {};
  p.lookup = static_cast<SpatialLookup>(7);
  expect(p, "FullInformationParams.lookup");
  p = {};
  p.interpolation = static_cast<Interpolation>(9);
  expect(p, "FullInformationParams.interpolation");
  FullInformationParams ok;
  CHECK_NOTHROW(ok.validate());
}

TEST_CASE("FullInformation end to end: ModeDecay's squared error is variance(s), below ScalarDecay's") {
  // N = 16, tau_c = 16 s, sigma = 1 m/s, default lattice path (32^3,
  // tricubic). Per field (its own seed): the predictors are updated at t0,
  // a copy of the field is advanced by the exact OU transition (advance(s):
  // the truth), and the squared error at 128 random points x 3 components is
  // divided by ModeDecay's variance(s). The error of the exact conditional
  // mean is the innovation sum_n (c_n(t0 + s) - c_n(t0) e^(-s / tau_n))
  // e^(i k_n . x), whose variance per component is exactly
  // sum_n P_n (1 - e^(-2 s / tau_n)); the lattice adds its interpolation
  // error (1.34% of sigma at lead 0, less at s > 0: ~1e-4 sigma^2, 0.1% of
  // variance(2 s)), far below the standard error. Points of one field share
  // its innovation field, so they are averaged per field and the standard
  // errors come from the independent per-field means (thresholds: 4 SE).
  // ScalarDecay predicts K_c(s) w(x, t0) with the continuum K_c(s) =
  // KolmogorovKernel::time_decay(s); its expected squared error in this
  // field is sigma^2 (1 - 2 K_c K_l + K_c^2), K_l(s) = sum_n P_n e^(-s/tau_n)
  // / sigma^2 the lattice's own decay (LatticeKernel::time_decay), and its
  // excess over ModeDecay's is sum_n P_n (e^(-s/tau_n) - K_c)^2 > 0: 0.67%
  // of variance(s) at 2 s, 2.1% at 8 s. Measured with 512 fields: 0.66% +-
  // 0.06% and 2.10% +- 0.11% on the direct path, 0.40% +- 0.06% and 1.89% +-
  // 0.11% on the lattice (the interpolation error lives in the high modes,
  // where the two means differ, and is correlated with their difference).
  // At 2 s that is ~3 SE of this test's 128 fields: only the 8 s excess is
  // asserted (>= 5 SE; measured 7.4 SE); at 2 s it is printed. (ScalarDecay's
  // own variance(s), sigma^2 (1 - K_c^2), is the continuum's: in this field
  // it overstates the measured error, 0.116 vs 0.101 sigma^2 at 2 s; printed.)
  WindParams wp;
  wp.n = 16;
  wp.tau_c = 16.0;
  const double leads[2] = {wp.scales.time_to_nd(2.0), wp.scales.time_to_nd(8.0)};
  constexpr int fields = 128, points = 128;
  const double sigma2 = KolmogorovKernel(wp).variance();
  const double kc[2] = {KolmogorovKernel(wp).time_decay(leads[0]),
                        KolmogorovKernel(wp).time_decay(leads[1])};
  const double kl[2] = {LatticeKernel(wp).time_decay(leads[0]),
                        LatticeKernel(wp).time_decay(leads[1])};
  // Per field and lead: ModeDecay error^2 / variance(s), ScalarDecay
  // error^2 / its expected value, and the paired excess (ScalarDecay minus
  // ModeDecay squared error) / ModeDecay's variance(s).
  std::vector<double> mode_ratio[2], scalar_ratio[2], excess[2];
  for (int l = 0; l < 2; ++l) {
    mode_ratio[l].assign(fields, 0.0);
    scalar_ratio[l].assign(fields, 0.0);
    excess[l].assign(fields, 0.0);
  }
  double mode_variance[2] = {0.0, 0.0}, scalar_variance[2] = {0.0, 0.0};
  std::vector<int> bad(fields, 0);
  // One field per iteration, in parallel (independent fields, results in
  // their own slots, no doctest assertion inside the region; update() and
  // advance() then run serially, much faster than their own parallel
  // regions at N = 16). Each thread keeps one pair of predictors and
  // update()s it with every field.
#if defined(_OPENMP)
#pragma omp parallel
#endif
  {
    const FourierWind first(wp);
    ModeFi mode(first);
    ScalarFi scalar(first);
#if defined(_OPENMP)
#pragma omp single
#endif
    for (int l = 0; l < 2; ++l) {
      mode_variance[l] = mode.variance(mode.time() + leads[l], {});
      scalar_variance[l] = scalar.variance(scalar.time() + leads[l], {});
    }
#if defined(_OPENMP)
#pragma omp for schedule(dynamic)
#endif
    for (int f = 0; f < fields; ++f) {
      WindParams fp = wp;
      fp.seed = 700 + static_cast<std::uint64_t>(f);
      const FourierWind wind(fp);
      mode.update(wind);
      scalar.update(wind);
      const auto xs = test::random_points(points, wind.box_length(), 800 + f);
      FourierWind future = wind;
      std::vector<Vec3> truth(points);
      double advanced = 0.0;
      for (int l = 0; l < 2; ++l) {
        future.advance(leads[l] - advanced);  // exact OU transition: any step
        advanced = leads[l];
        future.velocities(xs, truth);
        const double t = mode.time() + leads[l];
        const auto ms = mode.at_time(t);
        const auto ss = scalar.at_time(t);
        if (ms.variance({}) != mode_variance[l] || std::abs(future.time() - t) > 1e-12) bad[f] = 1;
        double em = 0.0, es = 0.0;
        for (int i = 0; i < points; ++i) {
          em += norm_squared(ms.predict(xs[i]) - truth[i]);
          es += norm_squared(ss.predict(xs[i]) - truth[i]);
        }
        em /= 3.0 * points;
        es /= 3.0 * points;
        mode_ratio[l][f] = em / mode_variance[l];
        scalar_ratio[l][f] = es / (sigma2 * (1.0 - 2.0 * kc[l] * kl[l] + kc[l] * kc[l]));
        excess[l][f] = (es - em) / mode_variance[l];
      }
    }
  }
  CHECK(std::count(bad.begin(), bad.end(), 1) == 0);
  for (int l = 0; l < 2; ++l) {
    CAPTURE(leads[l]);
    const test::MeanSe m = test::mean_se(mode_ratio[l]);
    const test::MeanSe s = test::mean_se(scalar_ratio[l]);
    const test::MeanSe d = test::mean_se(excess[l]);
    MESSAGE("lead " << leads[l] << " t_c: ModeDecay variance(s) = " << mode_variance[l] / sigma2
                    << " sigma^2, E[error^2] / variance(s) = " << m.mean << " +- " << m.se
                    << "; ScalarDecay variance(s) = " << scalar_variance[l] / sigma2
                    << " sigma^2, expected error^2 " << 1.0 - 2.0 * kc[l] * kl[l] + kc[l] * kc[l]
                    << " sigma^2, measured / expected " << s.mean << " +- " << s.se
                    << "; paired excess (ScalarDecay - ModeDecay) / variance(s) " << d.mean
                    << " +- " << d.se);
    CHECK(std::abs(m.mean - 1.0) <= 4.0 * m.se);
    CHECK(std::abs(s.mean - 1.0) <= 4.0 * s.se);
    if (l == 1) CHECK(d.mean >= 5.0 * d.se);
  }
}
