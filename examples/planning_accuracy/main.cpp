// Planning accuracy: the planner's coarse integration (one RK4 step per
// 0.5 s segment, the predicted wind held at the segment's midpoint) against
// fine integration (10 RK4 steps per segment, the predictor at every stage).
//
// Situations: gliders flown at random for 25 s in an N = 64 field, each
// with a GP over its last M samples (a custom Pilot: random moves that also
// fill a GP). In each situation:
//   paths      the predicted energy gain of 20 random 10 s move sequences,
//              coarse vs fine (Mcts::evaluate): the integration error alone;
//   decisions  a full MCTS decision each way: is the move the same, and how
//              far apart are the expected gains.
// Prints a summary (docs/planning.md).
//
//   planning_accuracy [--situations 40] [--playouts 2000] [--memory 40] [--tau-c 32] [--seed 1]

#include <CLI/CLI.hpp>
#include <soaring/soaring.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

namespace {

// Random moves, and a GP that observes every sample: a Pilot of our own.
struct SamplingRandomPilot {
  using dynamics_type = soaring::Glider;
  soaring::RandomPilot<soaring::Glider> random;
  soaring::PartialPredictor gp;
  void observe(double t, const soaring::Vec3& x, const soaring::Vec3& w) { gp.observe(t, x, w); }
  int decide(double t, const soaring::GliderState& s, std::uint64_t k) const {
    return random.decide(t, s, k);
  }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"soaring planning_accuracy: coarse vs fine planning integration"};
  int situations = 40, memory = 40;
  soaring::MctsParams coarse;
  coarse.playouts = 2000;
  soaring::WindParams wind_params;
  wind_params.seed = 1;
  app.add_option("--situations", situations, "glider situations")->check(CLI::Range(1, 100000));
  app.add_option("--playouts", coarse.playouts, "MCTS playouts per decision");
  app.add_option("--memory", memory, "GP memory M");
  app.add_option("--tau-c", wind_params.tau_c, "correlation time [s]");
  app.add_option("--seed", wind_params.seed, "random seed");
  CLI11_PARSE(app, argc, argv);

  try {
    using namespace soaring;
    using Clock = std::chrono::steady_clock;
    const Glider glider;
    coarse.validate();
    MctsParams fine = coarse;
    fine.segment_steps = glider.params().steps_per_decision();
    fine.wind_sampling = WindSampling::per_stage;
    GpParams gp;
    gp.memory = memory;
    FourierWind wind(wind_params);
    const PartialKernel table = partial_kernel_table(wind_params, glider.params(), coarse, memory);
    Flight<FourierWind, Glider, SamplingRandomPilot> flight(wind, glider);
    for (int i = 0; i < situations; ++i) {
      const auto id = static_cast<std::uint64_t>(i);
      flight.add(SamplingRandomPilot{RandomPilot(glider, wind_params.seed, id),
                                     PartialPredictor(table, gp)},
                 initial_state(glider, wind.box_length(), wind_params.seed, id));
    }
    flight.run(25.0);  // the next instant (25 s) samples, then the pilots would decide
    const double l = glider.params().scales.length();
    const double t = glider.params().scales.time_to_nd(25.0);

    double path_sq = 0.0, path_max = 0.0, spread_sq = 0.0;
    int path_count = 0, same = 0;
    double gain_diff = 0.0, coarse_s = 0.0, fine_s = 0.0;
    const CounterRng rng(wind_params.seed, RngDomain::user);
    for (int i = 0; i < situations; ++i) {
      // The sample of 25 s, as the flight would take it next.
      auto& pilot = std::get<SamplingRandomPilot>(flight.pilot(static_cast<std::size_t>(i)));
      const GliderState& s = flight.state(static_cast<std::size_t>(i));
      pilot.gp.observe(t, s.position, wind.velocity(s.position));
      Mcts<PartialPredictor> mc(glider, coarse, wind_params.seed, static_cast<std::uint64_t>(i));
      Mcts<PartialPredictor> mf(glider, fine, wind_params.seed, static_cast<std::uint64_t>(i));
      // Paths.
      std::vector<double> gains;
      for (int p = 0; p < 20; ++p) {
        std::vector<int> moves;
        int level = bank_level(s, glider.params());
        for (int k = 0; k < coarse.depth; ++k) {
          const Moves m = allowed_moves(level, max_bank_level(glider.params()));
          const double u = rng.uniform(static_cast<std::uint64_t>(i), static_cast<std::uint64_t>(p),
                                       static_cast<std::uint64_t>(k));
          const int move = m.move[std::min(m.count - 1, static_cast<int>(u * m.count))];
          level += move;
          moves.push_back(move);
        }
        const double gc = mc.evaluate(s, pilot.gp, t, moves);
        const double gf = mf.evaluate(s, pilot.gp, t, moves);
        path_sq += (gc - gf) * (gc - gf);
        path_max = std::max(path_max, std::abs(gc - gf));
        ++path_count;
        gains.push_back(gf);
      }
      double mean = 0.0;
      for (double g : gains) mean += g / gains.size();
      for (double g : gains) spread_sq += (g - mean) * (g - mean) / gains.size();
      // Decisions.
      const auto c0 = Clock::now();
      const MctsDecision dc = mc.decide(s, pilot.gp, t, 0);
      const auto c1 = Clock::now();
      const MctsDecision df = mf.decide(s, pilot.gp, t, 0);
      const auto c2 = Clock::now();
      coarse_s += std::chrono::duration<double>(c1 - c0).count();
      fine_s += std::chrono::duration<double>(c2 - c1).count();
      same += dc.move == df.move ? 1 : 0;
      gain_diff += std::abs(dc.expected_gain - df.expected_gain);
      std::fprintf(stderr, "\r  situation %d / %d", i + 1, situations);
    }
    std::fprintf(stderr, "\n");
    std::printf("situations: %d (N = %d, tau_c = %g s, M = %d, %d playouts)\n", situations,
                wind_params.n, wind_params.tau_c, memory, coarse.playouts);
    std::printf("paths: RMS |coarse - fine| predicted gain %.4f m (max %.4f m) over %d paths;\n"
                "       spread of the gains between paths (RMS) %.3f m\n",
                l * std::sqrt(path_sq / path_count), l * path_max, path_count,
                l * std::sqrt(spread_sq / situations));
    std::printf("decisions: same move in %d / %d; mean |coarse - fine| expected gain %.4f m\n",
                same, situations, l * gain_diff / situations);
    std::printf("time per decision: coarse %.1f ms, fine %.1f ms\n", 1e3 * coarse_s / situations,
                1e3 * fine_s / situations);
  } catch (const soaring::invalid_argument& e) {
    std::fprintf(stderr, "planning_accuracy: %s\n", e.what());
    return 2;
  }
  return 0;
}
