// Benchmarks of the wind field's hot paths (issue: foundation and wind field).
// Run: build/dev/bench/soaring_bench --benchmark_filter=Wind
// (BM_FourierWindJets: --benchmark_filter=Jet)
// Thread count: set OMP_NUM_THREADS (1 for the single-thread figures).

#include <benchmark/benchmark.h>

#include <soaring/soaring.hpp>
#include <vector>

namespace {

soaring::FourierWind make_wind(int n) {
  soaring::WindParams p;
  p.n = n;
  p.seed = 42;
  return soaring::FourierWind(p);
}

std::vector<soaring::Vec3> random_points(std::size_t count, double box, std::uint64_t seed) {
  const soaring::CounterRng rng(seed, soaring::RngDomain::user);
  std::vector<soaring::Vec3> pts(count);
  for (std::size_t i = 0; i < count; ++i) {
    const auto b = rng.bits(i);
    pts[i] = {box * soaring::detail::u01_closed_open(b[0]),
              box * soaring::detail::u01_closed_open(b[1]),
              box * soaring::detail::u01_closed_open(b[2])};
  }
  return pts;
}

// Microseconds per point of a batch of `count` points (per iteration, so
// iteration-invariant: kIsRate alone would divide by the total of all iterations).
benchmark::Counter us_per_point(std::size_t count) {
  return benchmark::Counter(static_cast<double>(count) * 1e-6,
                            benchmark::Counter::kIsIterationInvariantRate |
                                benchmark::Counter::kInvert);
}

void BM_WindPoint(benchmark::State& state) {
  const auto wind = make_wind(static_cast<int>(state.range(0)));
  const auto pts = random_points(64, wind.box_length(), 1);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(wind.velocity(pts[i++ & 63]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WindPoint)->Arg(64)->Unit(benchmark::kMicrosecond);

void BM_WindBatch(benchmark::State& state) {
  const auto wind = make_wind(64);
  const auto count = static_cast<std::size_t>(state.range(0));
  const auto pts = random_points(count, wind.box_length(), 2);
  std::vector<soaring::Vec3> out(count);
  for (auto _ : state) {
    wind.velocities(pts, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(count));
  state.counters["us_per_point"] = us_per_point(count);
}
BENCHMARK(BM_WindBatch)->Arg(20)->Arg(80)->Arg(256)->Unit(benchmark::kMicrosecond);

// Wind and spatial Jacobian (WindJet) at N = 64: each point is four
// pseudo-points of the velocity kernel. Compare with BM_WindPoint (batch 1)
// and BM_WindBatch (20, 80).
void BM_FourierWindJets(benchmark::State& state) {
  const auto wind = make_wind(64);
  const auto count = static_cast<std::size_t>(state.range(0));
  const auto pts = random_points(count, wind.box_length(), 2);
  std::vector<soaring::WindJet> out(count);
  for (auto _ : state) {
    wind.jets(pts, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(count));
  state.counters["us_per_point"] = us_per_point(count);
}
BENCHMARK(BM_FourierWindJets)->Arg(1)->Arg(20)->Arg(80)->Unit(benchmark::kMicrosecond);

void BM_WindAdvance(benchmark::State& state) {
  auto wind = make_wind(64);
  for (auto _ : state) {
    wind.advance(0.05);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_WindAdvance)->Unit(benchmark::kMillisecond);

void BM_WindLatticeFft(benchmark::State& state) {
  const auto wind = make_wind(64);
  soaring::LatticeTransform fft(64, static_cast<int>(state.range(0)));
  soaring::GridField grid(fft.grid_size(), wind.box_length());
  for (auto _ : state) {
    fft.transform(wind, grid);
    benchmark::ClobberMemory();
  }
  state.SetLabel(std::to_string(fft.grid_size()) + "^3");
}
BENCHMARK(BM_WindLatticeFft)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

template <soaring::Interpolation How>
void BM_WindInterpolate(benchmark::State& state) {
  const auto wind = make_wind(64);
  soaring::LatticeTransform fft(64, static_cast<int>(state.range(0)));
  const auto grid = fft.transform(wind);
  const auto pts = random_points(4096, wind.box_length(), 3);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(grid.velocity(pts[i++ & 4095], How));
  }
  state.SetLabel(std::to_string(fft.grid_size()) + "^3");
}
BENCHMARK(BM_WindInterpolate<soaring::Interpolation::trilinear>)->Arg(1)->Arg(2);
BENCHMARK(BM_WindInterpolate<soaring::Interpolation::tricubic>)->Arg(1)->Arg(2);

void BM_WindConstruct(benchmark::State& state) {
  for (auto _ : state) {
    benchmark::DoNotOptimize(make_wind(static_cast<int>(state.range(0))));
  }
}
BENCHMARK(BM_WindConstruct)->Arg(64)->Unit(benchmark::kMillisecond);

}  // namespace
