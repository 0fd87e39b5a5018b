// Shell energy spectrum of the kinematic turbulence (docs/wind.md, study figure 1):
// E(k) at t = 0 and after `--time` seconds of Ornstein-Uhlenbeck evolution,
// for several mode counts N. Writes a CSV (one row per shell); render it with
//   python3 examples/plots/energy_spectrum.py <csv> docs/figures/energy_spectrum.png
//
//   wind_spectrum --n 16,32,64,128,256 --time 100 --output results/energy_spectrum.csv

#include <CLI/CLI.hpp>
#include <soaring/soaring.hpp>
#include <soaring/io/csv.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
  CLI::App app{"Shell energy spectrum E(k) of the Fourier-mode wind at t = 0 and t = T"};
  std::vector<int> ns = {16, 32, 64, 128, 256};
  double duration = 100.0;
  double step = 1.0;
  soaring::WindParams wind;
  std::string output = "results/energy_spectrum.csv";
  app.add_option("--n", ns, "mode counts N per axis (even, 4..512)")->delimiter(',');
  app.add_option("--time", duration, "evolution time T [s] of the second spectrum")
      ->check(CLI::PositiveNumber);
  app.add_option("--dt", step, "Ornstein-Uhlenbeck step [s] (exact for any step)")
      ->check(CLI::PositiveNumber);
  app.add_option("--tau-c", wind.tau_c, "correlation time tau_c [s] (inf: frozen)");
  app.add_option("--sigma", wind.sigma, "per-component RMS wind [m/s]");
  app.add_option("--box", wind.box_size, "box edge B [m]");
  app.add_option("--seed", wind.seed, "random seed");
  app.add_option("--output,-o", output, "CSV file to write");
  app.set_config("--config", "", "read options from a TOML file");
  CLI11_PARSE(app, argc, argv);

  try {
    for (int n : ns) {  // validate everything before any work starts
      soaring::WindParams p = wind;
      p.n = n;
      p.validate();
    }
    soaring::CsvWriter csv(output,
                           "n,time_s,shell,k_rad_per_m,energy_m3_per_s2,modes_in_shell");
    const auto start = std::chrono::steady_clock::now();
    for (int n : ns) {
      soaring::WindParams p = wind;
      p.n = n;
      soaring::FourierWind field(p);
      const auto write = [&](double t) {
        const soaring::ShellSpectrum s = soaring::shell_spectrum(field);
        for (std::size_t i = 0; i < s.k.size(); ++i) {
          const double shell = s.k[i] * p.box_size / (2.0 * 3.141592653589793);
          csv.row(n, t, std::lround(shell), s.k[i], s.energy[i], s.modes[i]);
        }
      };
      write(0.0);
      const double dt = p.scales.time_to_nd(step);
      const auto steps = static_cast<long>(std::llround(duration / step));
      for (long i = 0; i < steps; ++i) field.advance(dt);
      write(p.scales.time_to_si(field.time()));
      csv.flush();
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::fprintf(stderr, "wind_spectrum: N = %d done (%ld steps), %.1f s elapsed\n", n, steps,
                   elapsed);
    }
    csv.commit();
    std::fprintf(stderr, "wind_spectrum: wrote %s\n", output.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wind_spectrum: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
