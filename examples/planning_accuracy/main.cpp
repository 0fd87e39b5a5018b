// Planning accuracy: the fast planner (segment flow map, batched playouts,
// optionally the wind grid) and the
// default coarse planner against the reference planner (fine integration: 10
// RK4 steps per segment with the predictor at every stage, no grid), in
// situations taken from real flights.
//
// For each tau_c (32 s and frozen) and each predictor (the Gaussian process
// over the glider's last M samples, and full information), `situations`
// gliders fly at random for 25 s in an N = 64 field; in each situation one
// decision is planned by
//   reference A   the reference planner, playout seed s;
//   reference B   the reference planner, another playout seed: how often the
//                 reference agrees with itself (the noise floor);
//   coarse        the default planner (one RK4 step per segment);
//   fast          the planner with the approximations (--map, --batch,
//                 --grid spacing).
// Reported per cell: how often B, coarse and fast choose A's move, and the
// error of each one's expected gain for its chosen move against A's value of
// that move, relative to the spread (max - min) of A's root values (the mean
// of these ratios, and pooled: their numerators' sum over the spreads' sum,
// which tiny-spread situations do not dominate). Prints a
// Markdown table (docs/planning.md); --csv writes one row per situation.
//
//   planning_accuracy [--situations 50] [--playouts 10000] [--memory-samples 40]
//                     [--map true] [--batch 8] [--grid 0] [--predictors both] [--seed 1]

#include <CLI/CLI.hpp>
#include <soaring/presets/gliders.hpp>
#include <soaring/soaring.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace {

using namespace soaring;

// Random moves, and a GP that observes every sample: a Pilot of our own.
struct SamplingRandomPilot {
  using dynamics_type = Glider;
  RandomPilot<Glider> random;
  PartialPredictor gp;
  void observe(double t, const Vec3& x, const Vec3& w) { gp.observe(t, x, w); }
  int decide(const GliderState& s, double t, std::uint64_t k) {
    return random.decide(s, t, k);
  }
};

struct Outcome {
  Decision d;
  double seconds = 0.0;
};

// One decision of Mcts with the segment integrator Seg and the playout
// schedule Play.
template <class Seg, class Play = Sequential, class P>
Outcome plan(const Glider& glider, const MctsParams& mp, std::uint64_t seed, std::uint64_t id,
             const GliderState& s, const P& predictor, double t) {
  Mcts<P, Glider, Uct, Seg, Play> m(glider, mp, seed, id);
  const auto c0 = std::chrono::steady_clock::now();
  Outcome o{m.decide(s, predictor, t, 0), 0.0};
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - c0).count();
  return o;
}

// The planners compared: the reference (the predictor at every stage of
// 10 RK4 steps), the coarse default (one RK4 step, the midpoint wind held)
// and the fast one (the segment map and/or the wind grid).
struct Planners {
  MctsParams reference, coarse, fast;
  bool map = true;

  template <class P>
  Outcome reference_plan(const Glider& g, std::uint64_t seed, std::uint64_t id,
                         const GliderState& s, const P& w, double t) const {
    return plan<PerStage>(g, reference, seed, id, s, w, t);
  }
  template <class P>
  Outcome coarse_plan(const Glider& g, std::uint64_t seed, std::uint64_t id, const GliderState& s,
                      const P& w, double t) const {
    return plan<HeldWind<>>(g, coarse, seed, id, s, w, t);
  }
  template <class P>
  Outcome fast_plan(const Glider& g, std::uint64_t seed, std::uint64_t id, const GliderState& s,
                    const P& w, double t) const {
    const auto with = [&]<class Seg>() {
      if (fast.batch > 1) return plan<Seg, Batched>(g, fast, seed, id, s, w, t);
      return plan<Seg>(g, fast, seed, id, s, w, t);
    };
    const bool grid = fast.wind_grid.spacing > 0.0;
    if (map && grid) return with.template operator()<HeldWind<MappedFlow, GridLookup>>();
    if (map) return with.template operator()<HeldWind<MappedFlow>>();
    if (grid) return with.template operator()<HeldWind<IntegratedFlow, GridLookup>>();
    return with.template operator()<HeldWind<>>();
  }
};

struct Cell {
  int n = 0, agree_b = 0, agree_coarse = 0, agree_fast = 0;
  double err_b = 0.0, err_coarse = 0.0, err_fast = 0.0, max_fast = 0.0;
  // Pooled: sum of |gain error| over sum of spreads (robust where a
  // situation's spread is tiny and its relative error large).
  double abs_b = 0.0, abs_coarse = 0.0, abs_fast = 0.0, spread = 0.0;
  double t_ref = 0.0, t_coarse = 0.0, t_fast = 0.0;
};

// |o's expected gain - A's value of o's move| / spread of A's root values.
double relative_error(const Decision& a, const Decision& o) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo, va = 0.0;
  for (int c = 0; c < a.children; ++c) {
    lo = std::min(lo, a.values[c]);
    hi = std::max(hi, a.values[c]);
    if (a.moves[c] == o.move) va = a.values[c];
  }
  return hi > lo ? std::abs(o.expected_gain - va) / (hi - lo) : 0.0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"soaring planning_accuracy: fast and coarse planners against the reference"};
  int situations = 50, memory_samples = 40, playouts = 10000;
  double grid = 0.0;
  bool map = true;
  int batch = 8;
  std::uint64_t seed = 1;
  std::string csv;
  app.add_option("--situations", situations, "situations per tau_c and predictor")
      ->check(CLI::Range(1, 100000));
  app.add_option("--playouts", playouts, "MCTS playouts per decision")->check(CLI::Range(1, 10000000));
  app.add_option("--memory-samples", memory_samples, "GP memory M")->check(CLI::Range(1, 200));
  app.add_option("--grid", grid, "wind grid spacing of the fast planner [m] (0: none)")
      ->check(CLI::Range(0.0, 100.0));
  app.add_option("--map", map, "segment flow map in the fast planner (default true)");
  app.add_option("--batch", batch, "playouts in flight in the fast planner (default 8)")
      ->check(CLI::Range(1, MctsParams::max_batch));
  std::string predictors = "both";
  app.add_option("--predictors", predictors, "gp, full or both (default both)")
      ->check(CLI::IsMember({"gp", "full", "both"}));
  app.add_option("--seed", seed, "random seed");
  app.add_option("--csv", csv, "write one row per situation to this CSV");
  CLI11_PARSE(app, argc, argv);

  try {
    const Glider glider;
    MctsParams coarse;
    coarse.playouts = playouts;
    MctsParams reference = coarse;
    reference.segment_steps = glider.params().steps_per_decision();
    MctsParams fast = coarse;
    fast.batch = batch;
    fast.wind_grid.spacing = grid;
    fast.validate();
    reference.validate();
    const Planners planners{reference, coarse, fast, map};
    GpParams gp_params;
    gp_params.memory_samples = memory_samples;
    gp_params.validate();
    const double l = glider.params().scales.length();
    const double t = glider.params().scales.time_to_nd(25.0);

    std::FILE* rows = csv.empty() ? nullptr : std::fopen(csv.c_str(), "w");
    if (!csv.empty() && rows == nullptr) {
      std::fprintf(stderr, "planning_accuracy: cannot write %s\n", csv.c_str());
      return 2;
    }
    if (rows)
      std::fprintf(rows,
                   "tau_c_s,predictor,situation,move_a,move_b,move_coarse,move_fast,"
                   "gain_a_m,gain_fast_m,spread_m,err_b,err_coarse,err_fast\n");

    std::printf("| tau_c | predictor | situations | B agrees with A | coarse agrees | fast agrees "
                "| mean error B / coarse / fast (of the spread) | pooled error B / coarse / fast "
                "| max error fast | ms per decision reference / coarse / fast |\n"
                "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
    for (const double tau : {32.0, WindParams::frozen}) {
      WindParams wp;
      wp.seed = seed;
      wp.tau_c = tau;
      FourierWind wind(wp);
      const PartialKernel table = partial_kernel_table(
          wp, planning_horizon(coarse, glider.decision_interval()), memory_samples);
      Flight<FourierWind, Glider, SamplingRandomPilot> flight(wind, glider);
      for (int i = 0; i < situations; ++i) {
        const auto id = static_cast<std::uint64_t>(i);
        flight.add(
            SamplingRandomPilot{RandomPilot<Glider>(glider, seed, id), PartialPredictor(table, gp_params)},
            initial_state(glider, wind.box_length(), seed, id));
      }
      flight.run(25.0);  // the next instant (25 s) samples, then the pilots would decide
      FullPredictor full(wind,
                         full_information_params(planning_horizon(coarse, glider.decision_interval())));
      for (int which = 0; which < 2; ++which) {
        if ((which == 0 && predictors == "full") || (which == 1 && predictors == "gp")) continue;
        Cell cell;
        for (int i = 0; i < situations; ++i) {
          const auto id = static_cast<std::uint64_t>(i);
          auto& pilot = std::get<SamplingRandomPilot>(flight.pilot(id));
          const GliderState& s = flight.state(id);
          if (which == 0) pilot.gp.observe(t, s.position, wind.velocity(s.position));
          Outcome a, b, c, f;
          if (which == 0) {
            a = planners.reference_plan(glider, seed, id, s, pilot.gp, t);
            b = planners.reference_plan(glider, seed + 1000003, id, s, pilot.gp, t);
            c = planners.coarse_plan(glider, seed, id, s, pilot.gp, t);
            f = planners.fast_plan(glider, seed, id, s, pilot.gp, t);
          } else {
            a = planners.reference_plan(glider, seed, id, s, full, t);
            b = planners.reference_plan(glider, seed + 1000003, id, s, full, t);
            c = planners.coarse_plan(glider, seed, id, s, full, t);
            f = planners.fast_plan(glider, seed, id, s, full, t);
          }
          const double eb = relative_error(a.d, b.d), ec = relative_error(a.d, c.d),
                       ef = relative_error(a.d, f.d);
          ++cell.n;
          cell.agree_b += b.d.move == a.d.move;
          cell.agree_coarse += c.d.move == a.d.move;
          cell.agree_fast += f.d.move == a.d.move;
          cell.err_b += eb;
          cell.err_coarse += ec;
          cell.err_fast += ef;
          cell.max_fast = std::max(cell.max_fast, ef);
          cell.t_ref += a.seconds + b.seconds;
          cell.t_coarse += c.seconds;
          cell.t_fast += f.seconds;
          double lo = 1e300, hi = -1e300;
          for (int k = 0; k < a.d.children; ++k) {
            lo = std::min(lo, a.d.values[k]);
            hi = std::max(hi, a.d.values[k]);
          }
          cell.abs_b += eb * (hi - lo);
          cell.abs_coarse += ec * (hi - lo);
          cell.abs_fast += ef * (hi - lo);
          cell.spread += hi - lo;
          if (rows)
            std::fprintf(rows, "%g,%s,%d,%d,%d,%d,%d,%.6g,%.6g,%.6g,%.4g,%.4g,%.4g\n", tau,
                         which == 0 ? "gp" : "full", i, a.d.move, b.d.move, c.d.move, f.d.move,
                         l * a.d.expected_gain, l * f.d.expected_gain, l * (hi - lo), eb, ec, ef);
          std::fprintf(stderr, "\r  tau_c %g s, %s: situation %d / %d", tau,
                       which == 0 ? "GP" : "full", i + 1, situations);
        }
        std::fprintf(stderr, "\n");
        const double n = cell.n;
        const double sp = cell.spread > 0.0 ? cell.spread : 1.0;
        std::printf("| %s | %s | %d | %.1f%% | %.1f%% | %.1f%% | %.2f%% / %.2f%% / %.2f%% "
                    "| %.2f%% / %.2f%% / %.2f%% | %.1f%% | %.0f / %.1f / %.1f |\n",
                    std::isinf(tau) ? "frozen" : (std::to_string(static_cast<int>(tau)) + " s").c_str(),
                    which == 0 ? "GP" : "full", cell.n, 100.0 * cell.agree_b / n,
                    100.0 * cell.agree_coarse / n, 100.0 * cell.agree_fast / n,
                    100.0 * cell.err_b / n, 100.0 * cell.err_coarse / n, 100.0 * cell.err_fast / n,
                    100.0 * cell.abs_b / sp, 100.0 * cell.abs_coarse / sp, 100.0 * cell.abs_fast / sp,
                    100.0 * cell.max_fast, 1e3 * cell.t_ref / (2.0 * n), 1e3 * cell.t_coarse / n,
                    1e3 * cell.t_fast / n);
        std::fflush(stdout);
      }
    }
    if (rows) std::fclose(rows);
  } catch (const soaring::invalid_argument& e) {
    std::fprintf(stderr, "planning_accuracy: %s\n", e.what());
    return 2;
  }
  return 0;
}
