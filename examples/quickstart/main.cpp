// Quickstart: the kinematic turbulence that the gliders fly in.
//
// Builds one N = 64 Fourier-mode wind field (500 m box, 1 m/s per component,
// tau_c = 32 s), samples it along a straight 10 m/s glide for 100 s, and
// prints what a glider would feel, in SI units.
//
//   quickstart [--n 64] [--tau-c 32] [--sigma 1] [--seed 1] [--time 100]

#include <CLI/CLI.hpp>
#include <soaring/soaring.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

int main(int argc, char** argv) {
  CLI::App app{"soaring quickstart: sample a turbulent wind field along a glide path"};
  soaring::WindParams params;
  params.seed = 1;
  double duration = 100.0;
  app.add_option("--n", params.n, "Fourier modes per axis (even, 4..512)");
  app.add_option("--tau-c", params.tau_c, "correlation time tau_c [s] (inf: frozen)");
  app.add_option("--sigma", params.sigma, "per-component RMS wind [m/s]");
  app.add_option("--seed", params.seed, "random seed");
  app.add_option("--time", duration, "flight time [s]")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);

  try {
    soaring::FourierWind wind(params);
    const soaring::Scales& s = wind.scales();
    std::printf("wind field: N = %d, box %.0f m, sigma %.2f m/s, tau_c %g s, %zu stored modes\n",
                params.n, params.box_size, params.sigma, params.tau_c, wind.lattice().size());

    // A straight glide at 10 m/s heading north-east from the box centre, the wind
    // sampled every 0.5 s while the field evolves (exact OU steps).
    const double dt = 0.5;
    const soaring::Vec3 start = s.length_to_nd(soaring::Vec3{250.0, 250.0, 250.0});
    const soaring::Vec3 velocity = s.velocity_to_nd(soaring::Vec3{7.071, 7.071, 0.0});
    double sum_wz = 0.0, sum_w2 = 0.0, max_up = -1e9;
    int samples = 0;
    for (double t = 0.0; t <= duration + 1e-9; t += dt) {
      const soaring::Vec3 x = start + velocity * s.time_to_nd(t);
      const soaring::Vec3 w = s.velocity_to_si(wind.velocity(x));
      sum_wz += w.z;
      sum_w2 += soaring::norm_squared(w);
      max_up = std::max(max_up, w.z);
      ++samples;
      if (std::fmod(t, 20.0) < 1e-9)
        std::printf("  t = %5.1f s  x = (%6.1f, %6.1f) m  wind = (%+.3f, %+.3f, %+.3f) m/s\n", t,
                    s.length_to_si(x.x), s.length_to_si(x.y), w.x, w.y, w.z);
      wind.advance(s.time_to_nd(dt));
    }
    std::printf("along %.0f s of glide: mean updraft %+.3f m/s, strongest %+.3f m/s, "
                "RMS per component %.3f m/s\n",
                duration, sum_wz / samples, max_up, std::sqrt(sum_w2 / (3.0 * samples)));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quickstart: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
