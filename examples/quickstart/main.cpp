// Quickstart: gliders in kinematic turbulence.
//
// One N = 64 Fourier-mode wind field (500 m box, 1 m/s per component,
// tau_c = 32 s) and three kinds of glider flying in it for 100 s:
//   random   picks its bank moves at random (the lower bound),
//   full     plans by MCTS knowing the whole current field (the upper bound),
//   partial  plans by MCTS on a Gaussian process over its own last M samples.
// Prints each glider's climb rate (slope of altitude) and energy gain (slope
// of the energy height V^2 / 2g + z), in m/s, fitted after the first fifth
// of the flight; the study's statistics use 200-500 s (examples/study).
//
//   quickstart [--n 64] [--tau-c 32] [--sigma 1] [--seed 1] [--time 100]
//              [--gliders 2] [--memory 40] [--playouts 10000] [--csv tracks.csv]

#include <CLI/CLI.hpp>
#include <soaring/soaring.hpp>

#include <cstdio>
#include <string>
#include <vector>

namespace {

double slope(std::span<const soaring::FlightRow> rows, double t0, double t1, bool energy) {
  std::vector<double> t, y;
  for (const auto& r : rows) {
    t.push_back(r.t);
    y.push_back(energy ? r.energy : r.z);
  }
  return soaring::climb_rate(t, y, t0, t1);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"soaring quickstart: random, full- and partial-information gliders in turbulence"};
  soaring::WindParams wind_params;
  wind_params.seed = 1;
  double duration = 100.0;
  int per_kind = 2;
  int memory = 40;
  soaring::MctsParams planner;  // depth 20, 10^4 playouts, C = 0.5
  std::string csv;
  app.add_option("--n", wind_params.n, "Fourier modes per axis (even, 4..512)");
  app.add_option("--tau-c", wind_params.tau_c, "correlation time tau_c [s] (inf: frozen)");
  app.add_option("--sigma", wind_params.sigma, "per-component RMS wind [m/s]");
  app.add_option("--seed", wind_params.seed, "random seed (field, starts, planners)");
  app.add_option("--time", duration, "flight time [s]")->check(CLI::PositiveNumber);
  app.add_option("--gliders", per_kind, "gliders of each kind")->check(CLI::Range(1, 100));
  app.add_option("--memory", memory, "partial-information memory M (samples, 0.5 s apart)");
  app.add_option("--playouts", planner.playouts, "MCTS playouts per decision");
  app.add_option("--depth", planner.depth, "MCTS depth (decisions of 0.5 s)");
  app.add_option("--csv", csv, "write every glider's track (t, x, y, z, ...) to this CSV");
  CLI11_PARSE(app, argc, argv);

  try {
    using namespace soaring;
    FourierWind wind(wind_params);
    const Glider glider;
    GpParams gp;
    gp.memory = memory;
    gp.validate();
    planner.validate();

    FullPredictor full(wind, full_information_params(glider.params(), planner));
    const PartialKernel table =
        partial_kernel_table(wind_params, glider.params(), planner, memory);
    StudyFlight flight(wind, glider);
    flight.on_decision([&](const FourierWind& f) { full.update(f); });
    std::vector<std::string> kind;
    std::uint64_t id = 0;
    for (int g = 0; g < per_kind; ++g) {
      // Each trio starts from the same state, so the kinds are compared fairly.
      const GliderState start = initial_state(glider, wind.box_length(), wind_params.seed, g);
      flight.add(RandomPilot(glider, wind_params.seed, id++), start);
      kind.push_back("random");
      flight.add(FullPilot(full, glider, planner, wind_params.seed, id++), start);
      kind.push_back("full");
      flight.add(PartialPilot(PartialPredictor(table, gp), glider, planner, wind_params.seed, id++),
                 start);
      kind.push_back("partial M=" + std::to_string(memory));
    }

    std::fprintf(stderr, "quickstart: N = %d, tau_c = %g s, %d gliders, %g s of flight\n",
                 wind_params.n, wind_params.tau_c, static_cast<int>(flight.size()), duration);
    const double chunk = 10.0;
    for (double t = 0.0; t < duration - 1e-9;) {
      const double step = std::min(chunk, duration - t);
      flight.run(step);
      t += step;
      std::fprintf(stderr, "\r  t = %5.0f / %.0f s", t, duration);
    }
    std::fprintf(stderr, "\n");

    const double t0 = duration / 5.0;
    std::printf("%-8s %-12s %14s %16s %12s\n", "glider", "kind", "climb [m/s]",
                "energy gain [m/s]", "final z [m]");
    for (std::size_t i = 0; i < flight.size(); ++i) {
      const auto rows = flight.track(i);
      std::printf("%-8zu %-12s %14.3f %16.3f %12.1f\n", i, kind[i].c_str(),
                  slope(rows, t0, duration, false), slope(rows, t0, duration, true),
                  rows.back().z);
    }
    if (!csv.empty()) {
      CsvWriter out(csv,
                    "glider,kind,t_s,x_m,y_m,z_m,bank_deg,energy_m,drag_m,updraft_m,gust_m,"
                    "wx_mps,wy_mps,wz_mps");
      for (std::size_t i = 0; i < flight.size(); ++i)
        for (const auto& r : flight.track(i))
          out.row(i, kind[i], r.t, r.x, r.y, r.z, r.bank, r.energy, r.drag, r.updraft, r.gust,
                  r.wx, r.wy, r.wz);
      out.commit();
      std::fprintf(stderr, "wrote %s\n", csv.c_str());
    }
  } catch (const soaring::invalid_argument& e) {
    std::fprintf(stderr, "quickstart: %s\n", e.what());
    return 2;
  }
  return 0;
}
