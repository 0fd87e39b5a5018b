// Benchmarks of one planning decision (docs/planning.md): the wall time of one
// decision at depth 20 with 10^4 playouts on one thread, with the GP at
// M = 50, the full-information predictor and a zero-wind predictor (the
// planner alone), by default and with the approximations; figures in
// docs/benchmarks.md#planner. Run:
//   OMP_NUM_THREADS=1 build/release/bench/soaring_bench --benchmark_filter=Mcts
//
// The GP holds 50 samples of the true N = 64 wind taken every 0.5 s along a
// 25 s glide; the decision is planned from the glide's end, as in flight.
// Counters: playouts per second, predictions per decision (new segments).

// First, so that Eigen is first included under the GP header's suppression
// of GCC 12's false AVX-512 warnings (see the header).
#include <soaring/predict/gaussian_process.hpp>

#include <benchmark/benchmark.h>

#include <soaring/presets/gliders.hpp>
#include <soaring/soaring.hpp>

#include <cstdint>

namespace {

using Table = soaring::Tabulated<soaring::KolmogorovKernel>;
using Gp = soaring::GaussianProcess<Table>;
// The catalogue's predictor (the study's partial glider): the same table
// behind AnyKernel.
using AnyTable = soaring::Tabulated<soaring::AnyKernel>;
using AnyGp = soaring::GaussianProcess<AnyTable>;

struct Scene {
  soaring::FourierWind wind;
  Table table;
  Gp gp;
  AnyTable any_table;
  AnyGp any_gp;
  soaring::GliderState state;
  double t = 0.0;
};

const Scene& scene() {
  static const Scene s = [] {
    soaring::WindParams p;  // N = 64, tau_c = 32 s, sigma = 1 m/s
    p.seed = 11;
    soaring::FourierWind wind(p);
    Table table(soaring::KolmogorovKernel(p), 60.0, 40.0);
    AnyTable any_table(soaring::AnyKernel(soaring::KolmogorovKernel(p)), 60.0, 40.0);
    soaring::GpParams gp_params;  // M = 50
    Gp gp(table, gp_params);
    AnyGp any_gp(any_table, gp_params);
    soaring::GliderState s{{10.0, 20.0, 25.0}, {1.0, 0.0, 0.0}, 0.0};
    double t = 0.0;
    for (int k = 0; k < 50; ++k) {
      gp.observe(t, s.position, wind.velocity(s.position));
      any_gp.observe(t, s.position, wind.velocity(s.position));
      s.position += s.velocity * 0.5;
      t += 0.5;
    }
    s.position -= s.velocity * 0.5;  // the glider is where it took the last sample
    t -= 0.5;
    return Scene{std::move(wind), std::move(table), std::move(gp), std::move(any_table),
                 std::move(any_gp), s, t};
  }();
  return s;
}

template <class Seg = soaring::HeldWind<>, class Play = soaring::Sequential, class P>
void run_decisions(benchmark::State& state, const P& predictor, soaring::MctsParams params) {
  const Scene& sc = scene();
  const soaring::Glider glider;
  soaring::Mcts<P, soaring::Glider, soaring::Uct, Seg, Play> mcts(glider, params, 1, 0);
  std::uint64_t k = 0;
  soaring::Decision d{};
  for (auto _ : state) {
    d = mcts.decide(sc.state, predictor, sc.t, k++);
    benchmark::DoNotOptimize(d);
  }
  state.counters["playouts_per_s"] = benchmark::Counter(
      static_cast<double>(params.playouts) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
  state.counters["nodes"] = d.nodes;
}

void BM_MctsDecisionGp(benchmark::State& state) {
  soaring::MctsParams p;  // depth 20, 10^4 playouts, C = 0.5
  p.playouts = static_cast<int>(state.range(0));
  run_decisions(state, scene().gp, p);
}
BENCHMARK(BM_MctsDecisionGp)->Arg(10000)->Unit(benchmark::kMillisecond);

// The same decision with the catalogue's GaussianProcess<Tabulated<AnyKernel>>
// (the study's partial glider since the catalogue): the erased kernel is
// called only outside the table, so this should time as BM_MctsDecisionGp.
void BM_MctsDecisionGpAnyKernel(benchmark::State& state) {
  soaring::MctsParams p;
  p.playouts = static_cast<int>(state.range(0));
  run_decisions(state, scene().any_gp, p);
}
BENCHMARK(BM_MctsDecisionGpAnyKernel)->Arg(10000)->Unit(benchmark::kMillisecond);

// Fine planning (10 RK4 steps per segment, the GP at every stage), the
// reference the coarse default is measured against (docs/planning.md).
void BM_MctsDecisionGpFine(benchmark::State& state) {
  soaring::MctsParams p;
  p.playouts = static_cast<int>(state.range(0));
  p.segment_steps = 10;
  run_decisions<soaring::PerStage>(state, scene().gp, p);
}
BENCHMARK(BM_MctsDecisionGpFine)->Arg(1000)->Unit(benchmark::kMillisecond);

// The full-information predictor of the same field (per-mode decay, 128^3
// tricubic lattice with 4 time nodes; update() is not timed here, see
// bench_full_information.cpp).
void BM_MctsDecisionFull(benchmark::State& state) {
  static const soaring::FullPredictor full(scene().wind);
  soaring::MctsParams p;
  p.playouts = static_cast<int>(state.range(0));
  run_decisions(state, full, p);
}
BENCHMARK(BM_MctsDecisionFull)->Arg(10000)->Unit(benchmark::kMillisecond);

// The planner alone: a zero-wind predictor.
void BM_MctsDecisionNoInformation(benchmark::State& state) {
  soaring::MctsParams p;
  p.playouts = static_cast<int>(state.range(0));
  run_decisions(state, soaring::NoInformation{}, p);
}
BENCHMARK(BM_MctsDecisionNoInformation)->Arg(10000)->Unit(benchmark::kMillisecond);

}  // namespace

namespace {

// The same decisions with the planner's approximations: the segment flow map
// (plan/segment_map.hpp) alone, and with the 10 m wind grid
// (plan/wind_grid.hpp) as well.
// The mapped segments, with the plan or the grid (wind_grid.spacing > 0).
using Mapped = soaring::HeldWind<soaring::MappedFlow>;
using MappedGrid = soaring::HeldWind<soaring::MappedFlow, soaring::GridLookup>;
soaring::MctsParams mapped(int playouts, double grid = 0.0, int batch = 1) {
  soaring::MctsParams p;
  p.playouts = playouts;
  p.wind_grid.spacing = grid;
  p.batch = batch;
  return p;
}

void BM_MctsDecisionGpMap(benchmark::State& state) {
  run_decisions<Mapped>(state, scene().gp, mapped(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_MctsDecisionGpMap)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_MctsDecisionGpFast(benchmark::State& state) {
  run_decisions<MappedGrid>(state, scene().gp, mapped(static_cast<int>(state.range(0)), 10.0));
}
BENCHMARK(BM_MctsDecisionGpFast)->Arg(10000)->Unit(benchmark::kMillisecond);

const soaring::FullPredictor& full_predictor() {
  static const soaring::FullPredictor full(scene().wind);
  return full;
}

void BM_MctsDecisionFullMap(benchmark::State& state) {
  run_decisions<Mapped>(state, full_predictor(), mapped(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_MctsDecisionFullMap)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_MctsDecisionFullFast(benchmark::State& state) {
  run_decisions<MappedGrid>(state, full_predictor(), mapped(static_cast<int>(state.range(0)), 10.0));
}
BENCHMARK(BM_MctsDecisionFullFast)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_MctsDecisionNoInformationMap(benchmark::State& state) {
  run_decisions<Mapped>(state, soaring::NoInformation{}, mapped(static_cast<int>(state.range(0))));
}
BENCHMARK(BM_MctsDecisionNoInformationMap)->Arg(10000)->Unit(benchmark::kMillisecond);

// Batched playouts (the Batched schedule, MctsParams::batch): the argument
// is the batch, with the segment map, 10^4 playouts.
void BM_MctsDecisionNoInformationBatch(benchmark::State& state) {
  run_decisions<Mapped, soaring::Batched>(state, soaring::NoInformation{}, mapped(10000, 0.0, static_cast<int>(state.range(0))));
}
BENCHMARK(BM_MctsDecisionNoInformationBatch)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond);

void BM_MctsDecisionFullBatch(benchmark::State& state) {
  run_decisions<Mapped, soaring::Batched>(state, full_predictor(), mapped(10000, 0.0, static_cast<int>(state.range(0))));
}
BENCHMARK(BM_MctsDecisionFullBatch)->Arg(8)->Unit(benchmark::kMillisecond);

void BM_MctsDecisionGpBatch(benchmark::State& state) {
  run_decisions<Mapped, soaring::Batched>(state, scene().gp, mapped(10000, 0.0, static_cast<int>(state.range(0))));
}
BENCHMARK(BM_MctsDecisionGpBatch)->Arg(8)->Unit(benchmark::kMillisecond);

}  // namespace
