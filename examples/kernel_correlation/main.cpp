// The covariance kernel against the simulated wind (docs/kernels.md, the study's
// kernel figure). Writes three CSVs into --output:
//
//   kernel_map.csv        K(r, t) on a grid, continuum and lattice kernels (tau_c = --tau-c)
//   kernel_empirical.csv  K(r, 0) and K(r, --lag) against the empirical correlation of
//                         --fields simulated fields x --points random points
//                         (kernel_empirical_fields.csv holds the per-field values,
//                         kernel_empirical_curves.csv both kernels on a fine r grid)
//   kernel_time.csv       K(r, --decay-lag) for several tau_c
//
// Render them with
//   /usr/bin/python3 examples/plots/kernel_correlation.py results/kernel_correlation docs/figures
//
//   kernel_correlation --output results/kernel_correlation          (the figure's run)
//   kernel_correlation --fields 16 --points 256 --output /tmp/kc     (a quick look)
//
// Empirical correlation at separation r and lag t: for every field and
// random point x_p (uniform in the box) with a random direction e_p (uniform
// on the sphere), w_i(x_p, t) w_i(x_p + r e_p, 0), averaged over the three
// components and the points, divided by sigma^2; the error bar is the
// standard error over fields.

#include <CLI/CLI.hpp>
#include <soaring/io/csv.hpp>
#include <soaring/soaring.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

using soaring::Vec3;

struct MeanSe {
  double mean = 0.0, se = 0.0;
};
MeanSe mean_se(const std::vector<double>& v) {
  MeanSe m;
  for (double x : v)
    m.mean += x;
  m.mean /= static_cast<double>(v.size());
  double var = 0.0;
  for (double x : v)
    var += (x - m.mean) * (x - m.mean);
  if (v.size() > 1)
    m.se = std::sqrt(var / static_cast<double>(v.size() - 1) / v.size());
  return m;
}

// Uniform points in the box and uniform directions, from a counter stream.
void draw_points(const soaring::CounterRng& rng, double box, std::vector<Vec3>& x,
                 std::vector<Vec3>& e) {
  std::vector<double> z(3 * x.size());
  rng.normals(0, z, 1);
  for (std::size_t p = 0; p < x.size(); ++p) {
    const auto b = rng.bits(p);
    x[p] = {box * soaring::detail::u01_closed_open(b[0]),
            box * soaring::detail::u01_closed_open(b[1]),
            box * soaring::detail::u01_closed_open(b[2])};
    const Vec3 d{z[3 * p], z[3 * p + 1], z[3 * p + 2]};
    e[p] = d / soaring::norm(d);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Covariance kernel K(r, t) of the Fourier-mode wind against simulated fields"};
  soaring::WindParams wind;
  wind.tau_c = 1.0;
  int fields = 128;
  int points = 1024;
  double lag = 1.0;
  double decay_lag = 10.0;
  double map_r_max = 250.0, map_t_max = 10.0;
  std::vector<double> separations = {20, 40, 60, 80, 100, 130, 160, 200, 250};
  std::vector<double> taus = {1, 16, 32, 64, 128};
  std::string output = "results/kernel_correlation";
  app.add_option("--n", wind.n, "Fourier modes per axis N (even, 4..512)");
  app.add_option("--box", wind.box_size, "box edge B [m]");
  app.add_option("--sigma", wind.sigma, "per-component RMS wind [m/s]");
  app.add_option("--tau-c", wind.tau_c,
                 "correlation time tau_c [s] of the map and the empirical panel");
  app.add_option("--seed", wind.seed, "random seed (fields use seed, seed+1, ...)");
  app.add_option("--fields", fields, "simulated fields of the empirical panel")
      ->check(CLI::PositiveNumber);
  app.add_option("--points", points, "random points per field")->check(CLI::PositiveNumber);
  app.add_option("--separations", separations, "separations r > 0 [m] (r = 0 is always added)")
      ->delimiter(',');
  app.add_option("--lag", lag, "time lag [s] of the second empirical curve")
      ->check(CLI::PositiveNumber);
  app.add_option("--decay-lag", decay_lag, "time lag [s] of the tau_c panel")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--taus", taus, "tau_c values [s] of the tau_c panel")->delimiter(',');
  app.add_option("--map-r-max", map_r_max, "largest separation of the map [m]")
      ->check(CLI::PositiveNumber);
  app.add_option("--map-t-max", map_t_max, "largest time lag of the map [s]")
      ->check(CLI::PositiveNumber);
  app.add_option("--output,-o", output, "directory for the CSV files");
  app.set_config("--config", "", "read options from a TOML file");
  CLI11_PARSE(app, argc, argv);

  try {
    wind.validate();
    for (double r : separations)
      soaring::detail::require(std::isfinite(r) && r > 0.0, "--separations", r,
                               "finite separations > 0 [m]");
    for (double tau : taus) {
      soaring::WindParams p = wind;
      p.tau_c = tau;
      p.validate();
    }
    const soaring::Scales& s = wind.scales;
    const std::filesystem::path dir(output);
    const auto start = std::chrono::steady_clock::now();
    const auto elapsed = [&] {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    };

    const soaring::KolmogorovKernel continuum(wind);
    const soaring::LatticeKernel lattice(wind);

    // (1) K(r, t) map: both kernels on a 126 x 101 grid (grid evaluators).
    {
      std::vector<double> rs, ts;
      for (int i = 0; i <= 125; ++i)
        rs.push_back(s.length_to_nd(map_r_max * i / 125.0));
      for (int j = 0; j <= 100; ++j)
        ts.push_back(s.time_to_nd(map_t_max * j / 100.0));
      std::vector<double> kc(rs.size() * ts.size()), kl(kc.size());
      continuum.evaluate_grid(rs, ts, kc);
      lattice.evaluate_grid(rs, ts, kl);
      soaring::CsvWriter csv(dir / "kernel_map.csv", "tau_c_s,r_m,t_s,k_continuum,k_lattice");
      for (std::size_t i = 0; i < rs.size(); ++i)
        for (std::size_t j = 0; j < ts.size(); ++j)
          csv.row(wind.tau_c, s.length_to_si(rs[i]), s.time_to_si(ts[j]), kc[i * ts.size() + j],
                  kl[i * ts.size() + j]);
      csv.commit();
      std::fprintf(stderr, "kernel_correlation: wrote %s\n", csv.path().c_str());
    }

    // (3) K(r, decay_lag) for several tau_c.
    {
      soaring::CsvWriter csv(dir / "kernel_time.csv", "tau_c_s,t_s,r_m,k_continuum,k_lattice");
      std::vector<double> rs;
      for (int i = 0; i <= 250; ++i)
        rs.push_back(s.length_to_nd(map_r_max * i / 250.0));
      const std::vector<double> ts = {s.time_to_nd(decay_lag)};
      for (double tau : taus) {
        soaring::WindParams p = wind;
        p.tau_c = tau;
        std::vector<double> kc(rs.size()), kl(rs.size());
        soaring::KolmogorovKernel(p).evaluate_grid(rs, ts, kc);
        soaring::LatticeKernel(p).evaluate_grid(rs, ts, kl);
        for (std::size_t i = 0; i < rs.size(); ++i)
          csv.row(tau, decay_lag, s.length_to_si(rs[i]), kc[i], kl[i]);
      }
      csv.commit();
      std::fprintf(stderr, "kernel_correlation: wrote %s\n", csv.path().c_str());
    }

    // (2) Kernel curves at lags 0 and `lag` (fine r grid) ...
    {
      soaring::CsvWriter csv(dir / "kernel_empirical_curves.csv",
                             "tau_c_s,lag_s,r_m,k_continuum,k_lattice");
      std::vector<double> rs;
      double r_top = map_r_max;
      for (double r : separations)
        r_top = std::max(r_top, r);
      for (int i = 0; i <= 250; ++i)
        rs.push_back(s.length_to_nd(r_top * i / 250.0));
      for (double t : {0.0, lag}) {
        const std::vector<double> ts = {s.time_to_nd(t)};
        std::vector<double> kc(rs.size()), kl(rs.size());
        continuum.evaluate_grid(rs, ts, kc);
        lattice.evaluate_grid(rs, ts, kl);
        for (std::size_t i = 0; i < rs.size(); ++i)
          csv.row(wind.tau_c, t, s.length_to_si(rs[i]), kc[i], kl[i]);
      }
      csv.commit();
    }

    // ... and the empirical correlation of simulated fields at those lags.
    std::vector<double> r_m = {0.0};
    r_m.insert(r_m.end(), separations.begin(), separations.end());
    std::sort(r_m.begin(), r_m.end());
    r_m.erase(std::unique(r_m.begin(), r_m.end()), r_m.end());
    const double lags[2] = {0.0, lag};
    std::vector<std::vector<double>> samples(2 * r_m.size());  // [lag][r] per field
    const double s2 = std::pow(s.velocity_to_nd(wind.sigma), 2);
    soaring::detail::require(s2 > 0.0, "--sigma", wind.sigma, "> 0 for the empirical panel");
    soaring::CsvWriter raw(dir / "kernel_empirical_fields.csv", "field,seed,r_m,lag_s,correlation");
    const auto count = static_cast<std::size_t>(points);
    std::vector<Vec3> x(count), e(count), shifted(count), w_base(count), w_lag(count);
    std::vector<std::vector<Vec3>> w_shift(r_m.size(), std::vector<Vec3>(count));
    for (int f = 0; f < fields; ++f) {
      soaring::WindParams p = wind;
      p.seed = wind.seed + static_cast<std::uint64_t>(f);
      soaring::FourierWind field(p);
      draw_points(soaring::CounterRng(p.seed, soaring::RngDomain::user), field.box_length(), x, e);
      for (std::size_t ir = 0; ir < r_m.size(); ++ir) {
        if (r_m[ir] == 0.0)
          continue;  // the partner of x_p is x_p itself
        const double r = s.length_to_nd(r_m[ir]);
        for (std::size_t q = 0; q < count; ++q)
          shifted[q] = x[q] + r * e[q];
        field.velocities(shifted, w_shift[ir]);
      }
      field.velocities(x, w_base);
      field.advance(s.time_to_nd(lag));  // exact OU transition
      field.velocities(x, w_lag);
      for (int il = 0; il < 2; ++il) {
        const std::vector<Vec3>& a = il == 0 ? w_base : w_lag;
        for (std::size_t ir = 0; ir < r_m.size(); ++ir) {
          const std::vector<Vec3>& b = r_m[ir] == 0.0 ? w_base : w_shift[ir];
          double acc = 0.0;
          for (std::size_t q = 0; q < count; ++q)
            acc += soaring::dot(a[q], b[q]) / 3.0;
          const double c = acc / static_cast<double>(count) / s2;
          samples[il * r_m.size() + ir].push_back(c);
          raw.row(f, p.seed, r_m[ir], lags[il], c);
        }
      }
      raw.flush();  // a finished field is never lost
      if ((f + 1) % 8 == 0 || f + 1 == fields)
        std::fprintf(stderr, "kernel_correlation: field %d / %d, %.1f s elapsed\n", f + 1, fields,
                     elapsed());
    }
    raw.commit();
    soaring::CsvWriter csv(dir / "kernel_empirical.csv",
                           "tau_c_s,r_m,lag_s,empirical,standard_error,k_continuum,k_lattice,"
                           "fields,points");
    for (int il = 0; il < 2; ++il)
      for (std::size_t ir = 0; ir < r_m.size(); ++ir) {
        const MeanSe m = mean_se(samples[il * r_m.size() + ir]);
        const double r = s.length_to_nd(r_m[ir]), t = s.time_to_nd(lags[il]);
        csv.row(wind.tau_c, r_m[ir], lags[il], m.mean, m.se, continuum(r, t), lattice(r, t), fields,
                points);
      }
    csv.commit();
    std::fprintf(stderr, "kernel_correlation: wrote %s (%.1f s)\n", csv.path().c_str(), elapsed());
  } catch (const std::exception& ex) {
    std::fprintf(stderr, "kernel_correlation: error: %s\n", ex.what());
    return 1;
  }
  return 0;
}
