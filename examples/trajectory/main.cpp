// Trajectory: one partial-information glider in a frozen field, its path
// with the wind it met, and the tree of MCTS paths it considered at one
// decision (a figure of the study: the trajectory with the MCTS paths
// considered at one decision). Writes two CSVs; examples/plots/trajectory.py draws them
// (docs/figures/trajectory.png).
//
//   trajectory [--out trajectory_out] [--time 60] [--tree-at 30] [--memory-samples 40]
//              [--playouts 10000] [--seed 3] [--n 64] [--sigma 1]
//
// <out>/path.csv  t_s,x_m,y_m,z_m,bank_deg,energy_m,wx_mps,wy_mps,wz_mps
// <out>/tree.csv  node,parent,depth,visits,value_m,x_m,y_m,z_m (nodes visited
//                 at the decision at --tree-at; value as an energy height)

#include <CLI/CLI.hpp>
#include <soaring/io/csv.hpp>
#include <soaring/presets/gliders.hpp>
#include <soaring/soaring.hpp>

#include <cstdio>
#include <filesystem>
#include <string>

int main(int argc, char** argv) {
  CLI::App app{"soaring trajectory: a partial-information glider and its MCTS tree"};
  soaring::WindParams wind_params;
  wind_params.tau_c = soaring::WindParams::frozen;
  wind_params.seed = 3;
  std::string out = "trajectory_out";
  double duration = 60.0, tree_at = 30.0;
  int memory_samples = 40;
  soaring::MctsParams planner;
  app.add_option("--out", out, "output directory");
  app.add_option("--time", duration, "flight time [s]")->check(CLI::PositiveNumber);
  app.add_option("--tree-at", tree_at, "time of the decision whose tree is written [s]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--memory-samples", memory_samples, "GP memory M (samples, 0.5 s apart)");
  app.add_option("--playouts", planner.playouts, "MCTS playouts per decision");
  app.add_option("--seed", wind_params.seed, "random seed");
  app.add_option("--n", wind_params.n, "Fourier modes per axis");
  app.add_option("--sigma", wind_params.sigma, "per-component RMS wind [m/s]");
  app.add_option("--tau-c", wind_params.tau_c, "correlation time [s] (default: frozen)");
  CLI11_PARSE(app, argc, argv);

  try {
    using namespace soaring;
    const Glider glider;
    const double interval = glider.params().decision_interval;
    // The tree is read after the decision at tree_at, i.e. from a run that
    // stops half an interval later (before the next decision).
    const double first = std::round(tree_at / interval) * interval + 0.5 * interval;
    detail::require(first + 0.5 * interval <= duration, "--tree-at", tree_at,
                    "a time before the end of the flight (--time)");
    GpParams gp_params;
    gp_params.memory_samples = memory_samples;
    planner.validate();
    FourierWind wind(wind_params);
    const PartialKernel table =
        partial_kernel_table(wind_params, planning_horizon(planner, glider.decision_interval()),
                             memory_samples);
    Flight<FourierWind, Glider, PartialPilot> flight(wind, glider);
    flight.add(
        PartialPilot(PartialPredictor(table, gp_params), glider, planner, wind_params.seed, 0),
        initial_state(glider, wind.box_length(), wind_params.seed, 0));

    std::filesystem::create_directories(out);
    std::fprintf(stderr, "trajectory: flying to %.2f s\n", first);
    flight.run(first);
    const double l = glider.params().scales.length();
    {
      const auto& pilot = std::get<PartialPilot>(flight.pilot(0));
      const auto nodes = pilot.planner().nodes();
      CsvWriter tree(std::filesystem::path(out) / "tree.csv",
                     "node,parent,depth,visits,value_m,x_m,y_m,z_m");
      for (std::size_t i = 0; i < nodes.size(); ++i) {
        const auto& n = nodes[i];
        if (n.visits == 0) continue;
        tree.row(i, n.parent, static_cast<int>(n.depth), n.visits, n.value * l,
                 n.state.position.x * l, n.state.position.y * l, n.state.position.z * l);
      }
      tree.commit();
      const Decision& d = pilot.last_decision();
      std::fprintf(stderr, "  decision at %.1f s: move %+d, expected gain %.3f m, %d nodes\n",
                   first - 0.5 * interval, d.move, d.expected_gain * l, d.nodes);
    }
    std::fprintf(stderr, "trajectory: flying to %.1f s\n", duration);
    flight.run(duration - first);
    CsvWriter path(std::filesystem::path(out) / "path.csv",
                   "t_s,x_m,y_m,z_m,bank_deg,energy_m,wx_mps,wy_mps,wz_mps");
    for (const FlightRow& r : flight.track(0))
      path.row(r.t, r.x, r.y, r.z, r.bank, r.energy, r.wx, r.wy, r.wz);
    path.commit();
    std::fprintf(stderr, "wrote %s/path.csv and %s/tree.csv\n", out.c_str(), out.c_str());
  } catch (const soaring::invalid_argument& e) {
    std::fprintf(stderr, "trajectory: %s\n", e.what());
    return 2;
  }
  return 0;
}
