// The two updates of FourierWind's modes (docs/wind.md#field-updates):
// the exact Ornstein-Uhlenbeck transition and the Euler-Maruyama step.

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "support.hpp"

using namespace soaring;

namespace {

// A field with the paper's scales (t_c = 1 s: non-dimensional time is seconds).
FourierWind wind(int n, std::uint64_t seed, double tau_c, FieldUpdate update) {
  WindParams p;
  p.n = n;
  p.seed = seed;
  p.tau_c = tau_c;
  p.update = update;
  return FourierWind(p);
}

// Every stored part (re and im of the three components), in one vector.
std::vector<double> parts(const FourierWind& w) {
  std::vector<double> out;
  for (int c = 0; c < 3; ++c) {
    out.insert(out.end(), w.real_part(c).begin(), w.real_part(c).end());
    out.insert(out.end(), w.imag_part(c).begin(), w.imag_part(c).end());
  }
  return out;
}

// Per-part stationary variance v = P_q / 2 and a = dt / tau_q of each entry of parts().
struct PartInfo {
  std::vector<double> v, a;
};
PartInfo part_info(const FourierWind& w, double dt) {
  PartInfo info;
  for (int c = 0; c < 3; ++c)
    for (int half = 0; half < 2; ++half)
      for (const std::uint32_t q : w.squared_index()) {
        info.v.push_back(0.5 * w.spectrum().variance(static_cast<int>(q)));
        info.a.push_back(dt / w.spectrum().time_scale(static_cast<int>(q)));
      }
  return info;
}

// The normal numbers step `step` feeds the stored parts, in the order of parts().
std::vector<double> step_noise(const FourierWind& w, std::uint64_t step) {
  const std::size_t size = w.squared_index().size();
  std::vector<double> xi(6 * size);
  const CounterRng rng(w.params().seed, RngDomain::wind_update);
  rng.normals(0, xi, step);
  std::vector<double> out;
  for (int c = 0; c < 3; ++c)
    for (int part = 0; part < 2; ++part)
      for (std::size_t m = 0; m < size; ++m) out.push_back(xi[6 * m + 2 * c + part]);
  return out;
}

}  // namespace

TEST_CASE("field update: one step is the documented formula with the exact update's noise") {
  // From the same initial draw, one step of either update is x a + b xi with
  // the same xi (the wind_update stream of step 1): exact a = e^(-dt/tau),
  // b = sqrt(v (1 - e^(-2 dt/tau))); Euler-Maruyama a = 1 - dt/tau,
  // b = sqrt(2 v dt/tau). Tolerance 1e-14 sqrt(v): the test's and the
  // library's arithmetic may differ by a few roundings (FMA contraction) on
  // numbers of size sqrt(v); swapping the two formulas changes the result
  // by ~ (dt/tau)^2 / 2 ~ 1e-4 sqrt(v) or more at dt = 0.5 s, tau_c = 4 s.
  const double dt = 0.5;
  for (const FieldUpdate update : {FieldUpdate::exact, FieldUpdate::euler_maruyama}) {
    CAPTURE(static_cast<int>(update));
    FourierWind w = wind(8, 11, 4.0, update);
    const std::vector<double> x0 = parts(w);
    const PartInfo info = part_info(w, dt);
    const std::vector<double> xi = step_noise(w, 1);
    w.advance(dt);
    const std::vector<double> x1 = parts(w);
    std::size_t live = 0;
    for (std::size_t i = 0; i < x0.size(); ++i) {
      if (info.v[i] == 0.0) {
        CHECK(x1[i] == 0.0);  // dead entries stay exactly zero
        continue;
      }
      ++live;
      const double a = info.a[i], v = info.v[i];
      const double expected =
          update == FieldUpdate::exact
              ? x0[i] * std::exp(-a) + std::sqrt(v * -std::expm1(-2.0 * a)) * xi[i]
              : x0[i] * (1.0 - a) + std::sqrt(2.0 * v * a) * xi[i];
      if (std::abs(x1[i] - expected) > 1e-14 * std::sqrt(v)) {
        CAPTURE(i);
        CHECK(x1[i] == doctest::Approx(expected));
      }
    }
    CHECK(live == 6 * 171);  // (7^3 - 1) / 2 live modes at N = 8, six parts each
  }
}

TEST_CASE("field update: Euler-Maruyama converges to the exact update like O(dt)") {
  // Both updates from the same initial draw, with the same noise draw by draw,
  // over T = 8 s with steps h = 0.5 s / 2^j. The coupled pair (exact x, EM y)
  // of a part is Gaussian, so E(x - y)^2 follows exactly from the recursion
  //   C <- D C D + k k^T,  D = diag(e^(-a), 1 - a),  k = (b_exact, b_em),
  // from C = v [[1, 1], [1, 1]]; the strong error decays like h (per step the
  // coefficients differ by O(a^2) and O(a^(3/2)), over T / h steps O(h)).
  // Measured: the mean over the 10k live parts of (x - y)^2 / v against its
  // expectation (SE from Var (d^2) = 2 (E d^2)^2 for a normal d, the parts
  // independent), and the ratio of successive RMS errors.
  const double T = 8.0, tau_c = 4.0;
  const int n = 16;
  std::vector<double> rms;
  for (int j = 0; j < 5; ++j) {
    const double h = 0.5 / std::pow(2.0, j);
    const auto steps = static_cast<int>(std::llround(T / h));
    FourierWind exact = wind(n, 21, tau_c, FieldUpdate::exact);
    FourierWind em = wind(n, 21, tau_c, FieldUpdate::euler_maruyama);
    REQUIRE(parts(exact) == parts(em));  // the same stationary initial draw
    for (int s = 0; s < steps; ++s) {
      exact.advance(h);
      em.advance(h);
    }
    const std::vector<double> x = parts(exact), y = parts(em);
    const PartInfo info = part_info(exact, h);
    double sum = 0.0, expect = 0.0, var = 0.0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (info.v[i] == 0.0) continue;
      const double a = info.a[i], v = info.v[i];
      const double d1 = std::exp(-a), d2 = 1.0 - a;
      const double k1 = std::sqrt(v * -std::expm1(-2.0 * a)), k2 = std::sqrt(2.0 * v * a);
      double c11 = v, c12 = v, c22 = v;
      for (int s = 0; s < steps; ++s) {
        c11 = d1 * d1 * c11 + k1 * k1;
        c12 = d1 * d2 * c12 + k1 * k2;
        c22 = d2 * d2 * c22 + k2 * k2;
      }
      const double e = (c11 + c22 - 2.0 * c12) / v;  // E (x - y)^2 / v
      const double d = x[i] - y[i];
      sum += d * d / v;
      expect += e;
      var += 2.0 * e * e;
      ++count;
    }
    const double se = std::sqrt(var);
    rms.push_back(std::sqrt(sum / count));
    MESSAGE("h = " << h << " s: RMS (x_exact - x_em) / sqrt(v) = " << rms.back()
                   << " (expected " << std::sqrt(expect / count) << ")");
    CAPTURE(h);
    CAPTURE(sum / count);
    CAPTURE(expect / count);
    // 4 SE: a two-sided false alarm of 6e-5 per step size.
    CHECK(std::abs(sum - expect) < 4.0 * se);
  }
  for (std::size_t j = 1; j < rms.size(); ++j) {
    const double ratio = rms[j - 1] / rms[j];
    MESSAGE("error ratio RMS(h) / RMS(h/2) = " << ratio);
    CAPTURE(j);
    CAPTURE(ratio);
    // O(h) gives 2, O(sqrt h) 1.41, O(h^2) 4. The band [1.8, 2.2] allows the
    // higher-order terms (dt / tau_min = 0.17 at h = 0.5 s: the expected
    // ratios are 2.055, 2.027, 2.013, 2.007) and the sampling noise of two
    // RMS over 10k parts (a relative SE of ~1% each; measured within 1% of
    // the expected ratios).
    CHECK(ratio > 1.8);
    CHECK(ratio < 2.2);
  }
  CHECK(rms.back() < 0.01);  // at h = 1/32 s the two paths agree to 1% of sqrt(v)
}

TEST_CASE("field update: Euler-Maruyama's stationary variance is v / (1 - dt / (2 tau)) per shell") {
  // 1000 fields of N = 8 from the stationary draw (variance v), 24 steps of
  // dt = 0.5 s at tau_c = 1 s: a = dt / tau_q in [0.125, 0.38]. After k steps
  // the EM variance is V + (1 - a)^(2k) (v - V), V = v / (1 - a/2) (the exact
  // update keeps v). Per shell the mean of x^2 / V_k over its parts has
  // SE sqrt(2 / count) (x normal, the parts independent); 4 SE: a two-sided
  // false alarm of 6e-5 per check.
  const double dt = 0.5, tau_c = 1.0;
  const int fields = 1000, steps = 24;
  const FourierWind probe = wind(8, 0, tau_c, FieldUpdate::euler_maruyama);
  const int qmax = probe.spectrum().max_n2();
  struct Sum {
    double em = 0.0, exact = 0.0;
    std::size_t count = 0;
  };
  std::vector<Sum> sums(static_cast<std::size_t>(qmax) + 1);
  const auto n2 = probe.squared_index();
  for (int f = 0; f < fields; ++f) {
    const auto seed = 5000 + static_cast<std::uint64_t>(f);
    FourierWind em = wind(8, seed, tau_c, FieldUpdate::euler_maruyama);
    FourierWind exact = wind(8, seed, tau_c, FieldUpdate::exact);
    for (int s = 0; s < steps; ++s) {
      em.advance(dt);
      exact.advance(dt);
    }
    for (int c = 0; c < 3; ++c)
      for (std::size_t i = 0; i < n2.size(); ++i) {
        const int q = static_cast<int>(n2[i]);
        if (probe.spectrum().variance(q) == 0.0) continue;
        Sum& s = sums[static_cast<std::size_t>(q)];
        for (const auto& [w, acc] : {std::pair{&em, &Sum::em}, std::pair{&exact, &Sum::exact}}) {
          const double re = w->real_part(c)[i], im = w->imag_part(c)[i];
          s.*acc += re * re + im * im;
        }
        s.count += 2;
      }
  }
  int shells = 0, discriminating = 0;
  double pooled_em = 0.0, pooled_exact = 0.0;
  std::size_t pooled_count = 0;
  for (int q = 1; q <= qmax; ++q) {
    const Sum& s = sums[static_cast<std::size_t>(q)];
    if (s.count == 0) continue;
    ++shells;
    const double v = 0.5 * probe.spectrum().variance(q);
    const double a = dt / probe.spectrum().time_scale(q);
    const double stationary = v / (1.0 - 0.5 * a);
    const double vk = stationary + std::pow(1.0 - a, 2 * steps) * (v - stationary);
    const auto count = static_cast<double>(s.count);
    const double se = std::sqrt(2.0 / count);  // of the mean of x^2 / (its variance)
    CAPTURE(q);
    CAPTURE(a);
    CAPTURE(s.count);
    CAPTURE(s.em / count / v);
    CHECK(std::abs(s.em / count / vk - 1.0) < 4.0 * se);
    CHECK(std::abs(s.exact / count / v - 1.0) < 4.0 * se);
    // Where the bias a/2 / (1 - a/2) exceeds 8 SE, the exact variance is
    // rejected for EM (and EM's for the exact update) at 4 SE.
    if (vk / v - 1.0 > 8.0 * se) {
      ++discriminating;
      CHECK(s.em / count / v - 1.0 > 4.0 * se);
      CHECK(vk - s.exact / count > 4.0 * se * vk);
    }
    pooled_em += s.em / vk;
    pooled_exact += s.exact / v;
    pooled_count += s.count;
  }
  // |n|^2 = 1, 2, 3, 4, 5, 6, 8, 9, 10, 11, 12, 13, 14, 17, 18, 19, 22, 27:
  // the sums of three squares of 0 ... 3 (N = 8).
  CHECK(shells == 18);
  CHECK(discriminating >= shells / 2);
  // Pooled over all parts (~1e6): the relative SE is 0.0014.
  const double pooled_se = std::sqrt(2.0 / static_cast<double>(pooled_count));
  CHECK(std::abs(pooled_em / static_cast<double>(pooled_count) - 1.0) < 4.0 * pooled_se);
  CHECK(std::abs(pooled_exact / static_cast<double>(pooled_count) - 1.0) < 4.0 * pooled_se);
  MESSAGE("shells " << shells << ", discriminating " << discriminating
                    << ", pooled EM mean x^2 / V_k = "
                    << pooled_em / static_cast<double>(pooled_count) << " +- " << pooled_se);
}

TEST_CASE("field update: the default is exact, bit for bit; a bad value names WindParams.update") {
  CHECK(WindParams{}.update == FieldUpdate::exact);
  // The default field and one with update = exact given explicitly agree bit
  // for bit through steps of two sizes (the table is rebuilt on a new dt),
  // and differ from Euler-Maruyama's numbers after one step.
  WindParams p;
  p.n = 16;
  p.seed = 9;
  p.tau_c = 16.0;
  FourierWind plain(p);
  p.update = FieldUpdate::exact;
  FourierWind exact(p);
  p.update = FieldUpdate::euler_maruyama;
  FourierWind em(p);
  CHECK(parts(plain) == parts(em));  // the same initial draw
  for (const double dt : {0.5, 0.5, 0.5, 2.0, 0.5}) {
    plain.advance(dt);
    exact.advance(dt);
    em.advance(dt);
    CHECK(parts(plain) == parts(exact));
    CHECK(parts(plain) != parts(em));
    const Vec3 x{1.0, 2.0, 3.0};
    CHECK(plain.velocity(x) == exact.velocity(x));
  }

  const auto expect_error = [](const WindParams& bad) {
    try {
      FourierWind w(bad);
      FAIL("no exception");
    } catch (const soaring::invalid_argument& e) {
      CHECK(e.parameter() == "WindParams.update");
      const std::string what = e.what();
      CHECK(what.find("WindParams.update") != std::string::npos);
      CHECK(what.find("FieldUpdate::exact or FieldUpdate::euler_maruyama") != std::string::npos);
    }
  };
  for (const int bad : {2, -1, 255}) {
    WindParams q;
    q.update = static_cast<FieldUpdate>(bad);
    CAPTURE(bad);
    expect_error(q);
    CHECK_THROWS_AS(q.validate(), soaring::invalid_argument);
  }
}

TEST_CASE("field update: Euler-Maruyama refuses dt >= the shortest tau_n; frozen fields never change") {
  // The rule: dt / tau_min < 1 (beyond, the decay 1 - dt/tau is <= 0 and at 2
  // the step is unstable). A refused step changes nothing.
  FourierWind em = wind(8, 3, 4.0, FieldUpdate::euler_maruyama);
  const double tau_min = em.spectrum().time_scale(em.spectrum().max_n2());
  // The shortest scale from the parameters equals the tabulated corner mode's.
  CHECK(em.params().scales.time_to_nd(em.params().shortest_time_scale()) ==
        doctest::Approx(tau_min).epsilon(1e-12));
  for (int q = 1; q <= em.spectrum().max_n2(); ++q)
    if (em.spectrum().multiplicity(q) != 0) CHECK(em.spectrum().time_scale(q) >= tau_min);
  const std::vector<double> before = parts(em);
  for (const double dt : {tau_min, 1.5 * tau_min, 2.0 * tau_min, 100.0}) {
    CAPTURE(dt);
    try {
      em.advance(dt);
      FAIL("no exception");
    } catch (const soaring::invalid_argument& e) {
      CHECK(e.parameter() == "FourierWind::advance dt");
      const std::string what = e.what();
      CHECK(what.find("tau_min") != std::string::npos);
      CHECK(what.find("euler_maruyama") != std::string::npos);
    }
    CHECK(em.steps() == 0);
    CHECK(em.time() == 0.0);
    CHECK(parts(em) == before);
  }
  CHECK_NOTHROW(em.advance(0.999 * tau_min));
  CHECK(em.steps() == 1);
  // The exact update takes any step.
  FourierWind exact = wind(8, 3, 4.0, FieldUpdate::exact);
  CHECK_NOTHROW(exact.advance(100.0));

  // The study's settings: dt = 0.5 s against tau_min for N = 32, 64, 128 and
  // tau_c = 16 s (the shortest), with both presets' scales; the smallest
  // ratio dt / tau_min (N = 128) is ~0.18, far inside the rule.
  for (const Scales s : {Scales::paper(), Scales::reference()})
    for (const int n : {32, 64, 128}) {
      WindParams p;
      p.n = n;
      p.tau_c = 16.0;
      p.scales = s;
      const KolmogorovSpectrum spectrum(ModeLattice(n), p);
      const double shortest = s.time_to_si(spectrum.time_scale(spectrum.max_n2()));
      CHECK(p.shortest_time_scale() == doctest::Approx(shortest).epsilon(1e-12));
      CAPTURE(n);
      CHECK(0.5 / shortest < 0.2);
      if (n == 64 && s.time == 1.0) CHECK(shortest == doctest::Approx(4.48).epsilon(0.01));
    }

  // A frozen field: neither update changes the modes, for any dt.
  for (const FieldUpdate update : {FieldUpdate::exact, FieldUpdate::euler_maruyama}) {
    FourierWind f = wind(8, 4, WindParams::frozen, update);
    CHECK(std::isinf(f.params().shortest_time_scale()));
    const std::vector<double> modes = parts(f);
    for (const double dt : {0.5, 1e6}) f.advance(dt);
    CHECK(f.steps() == 2);
    CHECK(parts(f) == modes);
  }
}
