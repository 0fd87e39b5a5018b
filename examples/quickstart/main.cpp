// Quickstart: gliders in kinematic turbulence.
//
// One N = 64 Fourier-mode wind field (500 m box, 1 m/s per component,
// tau_c = 32 s) and three kinds of glider flying in it for 100 s:
//   random   picks its bank moves at random (the lower bound),
//   full     plans by MCTS knowing the whole current field (the upper bound),
//   partial  plans by MCTS on a Gaussian process over its own last M samples.
// Prints each glider's climb rate (slope of altitude) and energy gain (slope
// of the energy height V^2 / 2g + z), in m/s, fitted after the first fifth
// of the flight; the study's statistics use 200-500 s (apps/study).
//
// The kinds, the aircraft and the partial glider's prior are the
// catalogue's (docs/concepts.md#the-catalogue): any registered kind
// (--kinds), model (--dynamics sailplane flies the Sailplane, bank and c_L
// control, docs/dynamics.md) or kernel (--kernel). Glider g of every kind
// starts from the same state and plans with the same random streams, as in
// the study, so the kinds are compared fairly.
//
//   quickstart [--n 64] [--tau-c 32] [--sigma 1] [--seed 1] [--time 100]
//              [--gliders 2] [--kinds random,full,partial] [--memory-samples 40]
//              [--playouts 10000] [--depth 20] [--csv tracks.csv]
//              [--dynamics glider|sailplane|...] [--kernel kolmogorov|...]
//              [--sailplane-cd0 0.00947] [--sailplane-k 0.0165] [--wing-loading 35]

#include <CLI/CLI.hpp>
#include <soaring/io/csv.hpp>
#include <soaring/soaring.hpp>
#include <soaring/study/catalogue.hpp>

#include <algorithm>
#include <any>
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

struct Options {
  soaring::WindParams wind;
  double duration = 100.0;
  int per_kind = 2;
  std::vector<std::string> kinds{"random", "full", "partial"};
  int memory_samples = 40;
  soaring::MctsParams planner;  // depth 20, 10^4 playouts, C = 0.5
  std::string dynamics = "glider", kernel = "kolmogorov";
  soaring::SailplaneParams sailplane;
  std::string csv;
};

// Gliders of the kinds `o.kinds`, all flying the model `o.dynamics`.
void fly(const Options& o) {
  using namespace soaring;
  using namespace soaring::study;
  GpParams gp_params;
  gp_params.memory_samples = o.memory_samples;
  gp_params.validate();
  o.planner.validate();
  const DynamicsModel& model = find_dynamics(o.dynamics);
  StudyConfig settings = StudyConfig::paper();  // the model's settings: the paper's
  settings.sailplane = o.sailplane;
  FourierWind wind(o.wind);
  const auto flight = model.flight(wind, model.make(settings), FlightParams{});
  std::vector<std::string> label;
  for (int g = 0; g < o.per_kind; ++g)
    for (const std::string& kind : o.kinds) {
      GliderSpec spec;  // glider g of field seed `seed`: its start and its planner's streams
      spec.glider = static_cast<std::uint64_t>(g);
      spec.field_seed = spec.planner_seed = o.wind.seed;
      spec.planner = o.planner;
      spec.memory_samples = o.memory_samples;
      spec.kernel = find_kernel(o.kernel).name;
      const GliderKind& k = find_glider_kind(kind);
      flight->add(k, spec, std::any{}, InitialCondition::paper);
      label.push_back(k.uses_memory ? kind + " M=" + std::to_string(o.memory_samples) : kind);
    }

  std::fprintf(stderr, "quickstart: N = %d, tau_c = %g s, %d gliders (%s), %g s of flight\n",
               o.wind.n, o.wind.tau_c, static_cast<int>(flight->size()), o.dynamics.c_str(),
               o.duration);
  const double chunk = 10.0;
  for (double t = 0.0; t < o.duration - 1e-9;) {
    const double step = std::min(chunk, o.duration - t);
    flight->run(step);
    t += step;
    std::fprintf(stderr, "\r  t = %5.0f / %.0f s", t, o.duration);
  }
  std::fprintf(stderr, "\n");

  const double t0 = o.duration / 5.0;
  std::printf("%-8s %-20s %14s %16s %12s\n", "glider", "kind", "climb [m/s]",
              "energy gain [m/s]", "final z [m]");
  for (std::size_t i = 0; i < flight->size(); ++i) {
    const auto rows = flight->track(i);
    std::printf("%-8zu %-20s %14.3f %16.3f %12.1f\n", i, label[i].c_str(),
                slope(rows, t0, o.duration, false), slope(rows, t0, o.duration, true),
                rows.back().z);
  }
  if (!o.csv.empty()) {
    CsvWriter out(o.csv,
                  "glider,kind,t_s,x_m,y_m,z_m,bank_deg,energy_m,drag_m,updraft_m,gust_m,"
                  "wx_mps,wy_mps,wz_mps,lift_coefficient");
    for (std::size_t i = 0; i < flight->size(); ++i)
      for (const auto& r : flight->track(i))
        out.row(i, label[i], r.t, r.x, r.y, r.z, r.bank, r.energy, r.drag, r.updraft, r.gust,
                r.wx, r.wy, r.wz, r.lift);
    out.commit();
    std::fprintf(stderr, "wrote %s\n", o.csv.c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"soaring quickstart: random, full- and partial-information gliders in turbulence"};
  Options o;
  o.wind.seed = 1;
  app.add_option("--n", o.wind.n, "Fourier modes per axis (even, 4..512)");
  app.add_option("--tau-c", o.wind.tau_c, "correlation time tau_c [s] (inf: frozen)");
  app.add_option("--sigma", o.wind.sigma, "per-component RMS wind [m/s]");
  app.add_option("--seed", o.wind.seed, "random seed (field, starts, planners)");
  app.add_option("--time", o.duration, "flight time [s]")->check(CLI::PositiveNumber);
  app.add_option("--gliders", o.per_kind, "gliders of each kind")->check(CLI::Range(1, 100));
  app.add_option("--kinds", o.kinds, "glider kinds, comma-separated (the catalogue's; below)")
      ->delimiter(',');
  app.add_option("--memory-samples", o.memory_samples,
                 "partial-information memory M (samples, 0.5 s apart)");
  app.add_option("--playouts", o.planner.playouts, "MCTS playouts per decision");
  app.add_option("--depth", o.planner.depth, "MCTS depth (decisions of 0.5 s)");
  app.add_option("--csv", o.csv, "write every glider's track (t, x, y, z, ...) to this CSV");
  app.add_option("--dynamics", o.dynamics, "the aircraft model: glider, sailplane, ... (below)");
  app.add_option("--kernel", o.kernel, "the partial glider's prior: kolmogorov, ... (below)");
  app.add_option("--sailplane-cd0", o.sailplane.zero_lift_drag,
                 "sailplane zero-lift drag coefficient c_D0");
  app.add_option("--sailplane-k", o.sailplane.induced_drag_factor,
                 "sailplane induced-drag factor k (c_D = c_D0 + k c_L^2)");
  app.add_option("--wing-loading", o.sailplane.wing_loading, "sailplane wing loading [kg/m^2]");
  app.footer(soaring::study::catalogue_text());
  CLI11_PARSE(app, argc, argv);

  try {
    fly(o);
  } catch (const soaring::invalid_argument& e) {
    std::fprintf(stderr, "quickstart: %s\n", e.what());
    return 2;
  }
  return 0;
}
