#pragma once
// Shared helpers for the test suite.

#include <soaring/soaring.hpp>

#include <atomic>
#include <chrono>
#include <cmath>
#include <complex>
#include <filesystem>
#include <string>
#include <numbers>
#include <vector>

namespace soaring::test {

// A fresh directory under the system's temporary directory, removed at the end.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    static std::atomic<int> counter{0};
    const auto stamp = std::chrono::steady_clock::now().time_since_epoch().count();
    path = std::filesystem::temp_directory_path() /
           ("soaring_test_" + std::to_string(stamp) + "_" + std::to_string(counter++));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
};

inline soaring::FourierWind make_wind(int n, std::uint64_t seed, double tau_c = 32.0,
                                      double sigma = 1.0) {
  soaring::WindParams p;
  p.n = n;
  p.seed = seed;
  p.tau_c = tau_c;
  p.sigma = sigma;
  return soaring::FourierWind(p);
}

// Points uniform in [0, box)^3 from a counter-based stream.
inline std::vector<soaring::Vec3> random_points(std::size_t count, double box,
                                                std::uint64_t seed) {
  const soaring::CounterRng rng(seed, soaring::RngDomain::user);
  std::vector<soaring::Vec3> pts(count);
  for (std::size_t i = 0; i < count; ++i) {
    const auto b = rng.bits(i);
    pts[i] = {box * soaring::detail::u01_closed_open(b[0]),
              box * soaring::detail::u01_closed_open(b[1]),
              box * soaring::detail::u01_closed_open(b[2])};
  }
  return pts;
}

// The full complex Fourier sum sum_n c_n exp(i k_n . x) over every lattice
// vector (both halves, via the Hermitian partner), written independently of
// the library's half-spectrum kernel: the oracle for velocity().
inline std::complex<double> full_sum(const soaring::FourierWind& w, int component,
                                     const soaring::Vec3& x) {
  const int k = w.lattice().kmax();
  const double base = 2.0 * std::numbers::pi / w.box_length();
  std::complex<double> s = 0.0;
  for (int nx = -k; nx <= k; ++nx)
    for (int ny = -k; ny <= k; ++ny)
      for (int nz = -k; nz <= k; ++nz) {
        const double phase = base * (nx * x.x + ny * x.y + nz * x.z);
        s += w.coefficient(component, nx, ny, nz) * std::polar(1.0, phase);
      }
  return s;
}

// One degree in radians.
inline constexpr double deg = std::numbers::pi / 180.0;

// Still air, as a wind function of (position, time).
inline constexpr auto still_air = [](const soaring::Vec3&, double) { return soaring::Vec3{}; };

// Level flight at (5, 5, 10) m, heading +x at unit airspeed, with the given bank.
inline soaring::GliderState level_flight(double bank = 0.0) {
  return soaring::GliderState{{5.0, 5.0, 10.0}, {1.0, 0.0, 0.0}, bank};
}

struct MeanSe {
  double mean = 0.0;
  double se = 0.0;  // standard error of the mean
};

inline MeanSe mean_se(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  double var = 0.0;
  for (double x : v) var += (x - m) * (x - m);
  var /= static_cast<double>(v.size() - 1);
  return {m, std::sqrt(var / static_cast<double>(v.size()))};
}

// Least-squares slope of y against x.
inline double slope(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= static_cast<double>(x.size());
  my /= static_cast<double>(x.size());
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  return sxy / sxx;
}

}  // namespace soaring::test
