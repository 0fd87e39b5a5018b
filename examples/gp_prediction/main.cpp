// Gaussian-process wind prediction (docs/model.md#the-predictors; the study's reconstruction and
// prediction-error figures).
//
// Part 1 (slice): w_z on a 128 x 128 xz-slice of a frozen N = 64 field, and its
// GP reconstruction from (a) a coarse 24 x 24 grid of samples on the slice and
// (b) 4 horizontal lines of 24 samples. Writes slice.csv and slice_samples.csv.
//
// Part 2 (lead): gliders fly randomly for 25 s in frozen fields, sampling the
// wind every 0.5 s into a window of M = 50 samples; then the wind 0.1, 1, 5 and
// 10 s ahead along their continued path is predicted and compared with the
// truth, for the continuum (Kolmogorov) and the lattice kernel. Writes
// lead_errors.csv (one row per glider, kernel and lead time).
//
// Random flight here is kinematic: 10 m/s airspeed, turn rate g tan(mu) / V,
// sink rate 0.6645 m/s / cos(mu)^1.5 (the steady values of docs/dynamics.md), the bank
// mu a random walk over the nine levels -40..40 deg changed every 0.5 s. The
// wind is sampled by the glider but does not move it (it only enters the
// prediction problem, which is what this figure is about).
//
//   gp_prediction --output results/gp_prediction
//   /usr/bin/python3 examples/plots/gp_prediction.py results/gp_prediction docs/figures

#include <CLI/CLI.hpp>
#include <soaring/soaring.hpp>
#include <soaring/io/csv.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

namespace {

using soaring::Vec3;

struct Path {
  std::vector<double> t;  // non-dimensional
  std::vector<Vec3> x;
};

// A random glide of `duration` (non-dimensional) sampled every `dt`.
Path random_glide(const soaring::Scales& s, double box, double duration, double dt,
                  std::uint64_t seed, std::uint64_t glider) {
  const soaring::CounterRng rng(seed, soaring::RngDomain::glider_initial);
  const auto b = rng.bits(glider);
  Vec3 x{box * soaring::detail::u01_closed_open(b[0]), box * soaring::detail::u01_closed_open(b[1]),
         box * soaring::detail::u01_closed_open(b[2])};
  double heading = 2.0 * std::numbers::pi * soaring::detail::u01_closed_open(b[3]);
  int level = 0;  // bank index in -4..4 (10 deg steps)
  const soaring::CounterRng moves(seed, soaring::RngDomain::policy);
  const double v = s.velocity_to_nd(10.0);  // airspeed ~ ground speed
  const double g = 1.0;                     // non-dimensional gravity
  Path p;
  const auto steps = static_cast<long>(std::llround(duration / dt));
  for (long i = 0; i <= steps; ++i) {
    p.t.push_back(i * dt);
    p.x.push_back(x);
    // Allowed moves stay inside |mu| <= 40 deg; pick one uniformly.
    const double u = moves.uniform(glider, static_cast<std::uint64_t>(i));
    int lo = level > -4 ? -1 : 0, hi = level < 4 ? 1 : 0;
    const int choices = hi - lo + 1;
    level += lo + std::min(choices - 1, static_cast<int>(u * choices));
    const double mu = level * 10.0 * std::numbers::pi / 180.0;
    // Integrate the kinematics over dt in 10 sub-steps.
    const double sink = s.velocity_to_nd(0.6645) / std::pow(std::cos(mu), 1.5);
    for (int k = 0; k < 10; ++k) {
      heading += g * std::tan(mu) / v * dt / 10.0;
      x += Vec3{v * std::cos(heading), v * std::sin(heading), -sink} * (dt / 10.0);
    }
  }
  return p;
}

template <class Kernel>
soaring::GaussianProcess<Kernel> make_gp(const Kernel& k, int memory_samples) {
  soaring::GpParams gp_params;
  gp_params.memory_samples = memory_samples;
  return soaring::GaussianProcess<Kernel>(k, gp_params);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"GP reconstruction of a wind slice and prediction errors along random glides"};
  std::string output = "results/gp_prediction";
  int fields = 10, gliders = 20, memory_samples = 50;
  double fly = 25.0;
  soaring::WindParams wind;
  wind.tau_c = soaring::WindParams::frozen;
  app.add_option("--output,-o", output, "output directory");
  app.add_option("--fields", fields, "frozen fields for the lead-time errors")->check(CLI::PositiveNumber);
  app.add_option("--gliders", gliders, "gliders per field")->check(CLI::PositiveNumber);
  app.add_option("--memory-samples", memory_samples, "GP window M (samples every 0.5 s)")
      ->check(CLI::PositiveNumber);
  app.add_option("--fly", fly, "random flight before predicting [s]")->check(CLI::PositiveNumber);
  app.add_option("--n", wind.n, "Fourier modes per axis");
  app.add_option("--sigma", wind.sigma, "per-component RMS wind [m/s]");
  app.add_option("--seed", wind.seed, "random seed");
  app.set_config("--config", "", "read options from a TOML file");
  CLI11_PARSE(app, argc, argv);

  try {
    wind.validate();
    const soaring::Scales& s = wind.scales;
    const double box = s.length_to_nd(wind.box_size);
    const double r_max = 1.5 * box;  // covers the slice diagonal (1.41 B)
    // Frozen field: the kernels do not depend on t; a t-range of 1 keeps the table small.
    const soaring::Tabulated<soaring::KolmogorovKernel> continuum(soaring::KolmogorovKernel(wind),
                                                                   r_max, 1.0);
    const soaring::Tabulated<soaring::LatticeKernel> lattice(soaring::LatticeKernel(wind), r_max,
                                                             1.0);
    std::fprintf(stderr, "gp_prediction: kernel tables, max error %.2e (continuum), %.2e (lattice)\n",
                 continuum.max_error(), lattice.max_error());
    std::filesystem::create_directories(output);

    // ---- Part 1: the xz-slice at y = 0 ----
    {
      soaring::FourierWind field(wind);
      const int m = 128, coarse = 24, lines = 4;
      const soaring::GridField grid = soaring::LatticeTransform(wind.n, 2).transform(field);
      // The 2x lattice has exactly 128 points per axis for N = 64; otherwise use the direct sum.
      const bool on_lattice = grid.m() == m;
      const double h = box / m;
      auto gp_grid = make_gp(lattice, coarse * coarse);
      auto gp_lines = make_gp(lattice, lines * coarse);
      soaring::CsvWriter samples(output + "/slice_samples.csv", "set,x_m,z_m,wz_m_per_s");
      for (int i = 0; i < coarse; ++i)
        for (int j = 0; j < coarse; ++j) {
          const Vec3 x{(i + 0.5) * box / coarse, 0.0, (j + 0.5) * box / coarse};
          const Vec3 w = field.velocity(x);
          gp_grid.observe(0.0, x, w);
          samples.row("grid", s.length_to_si(x.x), s.length_to_si(x.z), s.velocity_to_si(w.z));
        }
      for (int l = 0; l < lines; ++l)
        for (int i = 0; i < coarse; ++i) {
          const Vec3 x{(i + 0.5) * box / coarse, 0.0, (l + 0.5) * box / lines};
          const Vec3 w = field.velocity(x);
          gp_lines.observe(0.0, x, w);
          samples.row("lines", s.length_to_si(x.x), s.length_to_si(x.z), s.velocity_to_si(w.z));
        }
      samples.commit();
      soaring::CsvWriter csv(output + "/slice.csv",
                             "x_m,z_m,wz_true_m_per_s,wz_grid_m_per_s,wz_lines_m_per_s,"
                             "sd_grid_m_per_s,sd_lines_m_per_s");
      double e_grid = 0.0, e_lines = 0.0, e_norm = 0.0;
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j) {
          const Vec3 x{i * h, 0.0, j * h};
          const Vec3 truth = on_lattice ? grid.at(i, 0, j) : field.velocity(x);
          const Vec3 a = gp_grid.predict(0.0, x), b = gp_lines.predict(0.0, x);
          e_grid += (a.z - truth.z) * (a.z - truth.z);
          e_lines += (b.z - truth.z) * (b.z - truth.z);
          e_norm += truth.z * truth.z;
          csv.row(s.length_to_si(x.x), s.length_to_si(x.z), s.velocity_to_si(truth.z),
                  s.velocity_to_si(a.z), s.velocity_to_si(b.z),
                  s.velocity_to_si(std::sqrt(std::max(0.0, gp_grid.variance(0.0, x)))),
                  s.velocity_to_si(std::sqrt(std::max(0.0, gp_lines.variance(0.0, x)))));
        }
      csv.commit();
      std::fprintf(stderr,
                   "gp_prediction: slice relative RMS error of w_z: grid %.3f, lines %.3f\n",
                   std::sqrt(e_grid / e_norm), std::sqrt(e_lines / e_norm));
    }

    // ---- Part 2: lead-time errors after random flight ----
    const std::array<double, 4> leads = {0.1, 1.0, 5.0, 10.0};
    const double dt = s.time_to_nd(0.5);
    const double fly_nd = s.time_to_nd(fly);
    soaring::CsvWriter csv(output + "/lead_errors.csv",
                           "field,glider,kernel,lead_s,error_m_per_s,truth_m_per_s,"
                           "relative_error,predicted_sd_m_per_s");
    for (int f = 0; f < fields; ++f) {
      soaring::WindParams p = wind;
      p.seed = wind.seed * 1000003ULL + static_cast<std::uint64_t>(f);
      const soaring::FourierWind field(p);
      for (int g = 0; g < gliders; ++g) {
        // Path sampled every 0.05 s so every lead lands on a path point.
        const Path path = random_glide(s, box, fly_nd + s.time_to_nd(leads.back()),
                                       s.time_to_nd(0.05), p.seed, static_cast<std::uint64_t>(g));
        auto gp_c = make_gp(continuum, memory_samples);
        auto gp_l = make_gp(lattice, memory_samples);
        const long every = std::lround(dt / s.time_to_nd(0.05));
        const long now = std::lround(fly_nd / s.time_to_nd(0.05));
        for (long i = 0; i <= now; i += every) {
          const Vec3 w = field.velocity(path.x[i]);
          gp_c.observe(path.t[i], path.x[i], w);
          gp_l.observe(path.t[i], path.x[i], w);
        }
        for (double lead : leads) {
          const long i = now + std::lround(s.time_to_nd(lead) / s.time_to_nd(0.05));
          const Vec3 truth = field.velocity(path.x[i]);
          const auto write = [&](const char* name, const Vec3& pred, double var) {
            const double err = soaring::norm(pred - truth);
            csv.row(f, g, name, lead, s.velocity_to_si(err), s.velocity_to_si(soaring::norm(truth)),
                    err / soaring::norm(truth), s.velocity_to_si(std::sqrt(std::max(0.0, var))));
          };
          write("continuum", gp_c.predict(path.t[i], path.x[i]), gp_c.variance(path.t[i], path.x[i]));
          write("lattice", gp_l.predict(path.t[i], path.x[i]), gp_l.variance(path.t[i], path.x[i]));
        }
      }
      csv.flush();
      std::fprintf(stderr, "gp_prediction: field %d/%d done\n", f + 1, fields);
    }
    csv.commit();
    std::fprintf(stderr, "gp_prediction: wrote %s/{slice,slice_samples,lead_errors}.csv\n",
                 output.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gp_prediction: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
