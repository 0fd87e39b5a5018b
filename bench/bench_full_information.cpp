// Benchmarks of the full-information predictor (docs/full_information.md): FullInformation.
// Run: build/release/bench/soaring_bench --benchmark_filter=FullInfo
//
// Field: N = 64, tau_c = 32 s, sigma = 1 m/s; lattice oversample 2 (128^3
// points), tricubic unless named, default horizon 10.5 s and node spacing
// 3.5 s (ModeDecay: 4 time nodes). Queries:
//   random  uniform in the box (every lookup misses the caches: 108 MB of
//           float storage);
//   path    the planner's pattern: 256 playout paths of 20 segments from one
//           glider position, 5 m per segment (0.5 s at 10 m/s), heading a
//           random walk, so all points lie within 100 m of the glider and
//           successive ones share most of their stencil's cache lines.
// update() is the per-decision cost per field (OMP_NUM_THREADS=1 and 2);
// *Reference: the same with FullInformationParams::lattice_fft =
// LatticeFft::planes_double (the earlier path), for ratios in one run.

#include <soaring/predict/full_information.hpp>

#include <benchmark/benchmark.h>

#include <soaring/soaring.hpp>

#include <cmath>
#include <numbers>
#include <vector>

namespace {

using ModeFi = soaring::FullInformation<soaring::FourierWind, soaring::ModeDecay>;
using ScalarFi = soaring::FullInformation<soaring::FourierWind, soaring::ScalarDecay>;

soaring::WindParams wind_params() {
  soaring::WindParams p;  // N = 64, tau_c = 32 s, sigma = 1 m/s
  p.seed = 5;
  return p;
}

const soaring::FourierWind& field() {
  static const soaring::FourierWind w(wind_params());
  return w;
}

template <class Fi>
const Fi& predictor(soaring::Interpolation how = soaring::Interpolation::tricubic) {
  static const Fi cubic(field());
  static const Fi linear(field(), [] {
    soaring::FullInformationParams p;
    p.interpolation = soaring::Interpolation::trilinear;
    return p;
  }());
  return how == soaring::Interpolation::tricubic ? cubic : linear;
}

constexpr std::size_t query_count = 256 * 20;

std::vector<soaring::Vec3> random_points() {
  const soaring::CounterRng rng(7, soaring::RngDomain::user);
  const double box = field().box_length();
  std::vector<soaring::Vec3> pts(query_count);
  for (std::size_t i = 0; i < pts.size(); ++i)
    pts[i] = {box * rng.uniform(i, 0), box * rng.uniform(i, 1), box * rng.uniform(i, 2)};
  return pts;
}

std::vector<soaring::Vec3> path_points() {
  const soaring::CounterRng rng(8, soaring::RngDomain::user);
  const soaring::Vec3 start{21.0, 33.0, 17.0};  // l_c
  std::vector<soaring::Vec3> pts;
  pts.reserve(query_count);
  for (std::size_t path = 0; pts.size() < query_count; ++path) {
    soaring::Vec3 x = start;
    double heading = 2.0 * std::numbers::pi * rng.uniform(path, 0);
    for (std::uint64_t seg = 0; seg < 20; ++seg) {
      heading += 0.35 * rng.normal(path * 64 + seg, 1);
      x += 0.5 * soaring::Vec3{std::cos(heading), std::sin(heading), -0.07};
      pts.push_back(x);
    }
  }
  return pts;
}

const std::vector<soaring::Vec3>& points(bool path) {
  static const std::vector<soaring::Vec3> r = random_points();
  static const std::vector<soaring::Vec3> p = path_points();
  return path ? p : r;
}

template <class Fi>
void update_loop(benchmark::State& state,
                 soaring::LatticeFft fft = soaring::LatticeFft::paired_float) {
  soaring::FourierWind w = field();
  soaring::FullInformationParams p;
  p.lattice_fft = fft;
  Fi fi(w, p);
  for (auto _ : state) {
    fi.update(w);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["nodes"] = fi.nodes();
  state.counters["MB"] = static_cast<double>(fi.bytes()) / 1e6;
}

void BM_FullInfoUpdateMode(benchmark::State& state) {
  update_loop<ModeFi>(state);
}
BENCHMARK(BM_FullInfoUpdateMode)->Unit(benchmark::kMillisecond)->UseRealTime();

// The earlier path (double LatticePlanes), the reference of the two above.
void BM_FullInfoUpdateModeReference(benchmark::State& state) {
  update_loop<ModeFi>(state, soaring::LatticeFft::planes_double);
}
BENCHMARK(BM_FullInfoUpdateModeReference)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FullInfoUpdateScalar(benchmark::State& state) {
  update_loop<ScalarFi>(state);
}
BENCHMARK(BM_FullInfoUpdateScalar)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_FullInfoUpdateScalarReference(benchmark::State& state) {
  update_loop<ScalarFi>(state, soaring::LatticeFft::planes_double);
}
BENCHMARK(BM_FullInfoUpdateScalarReference)->Unit(benchmark::kMillisecond)->UseRealTime();

// Slice::predict at one lead (2.3 s: between nodes), arg 0 random, 1 path.
template <class Fi>
void slice_loop(benchmark::State& state, soaring::Interpolation how) {
  const Fi& fi = predictor<Fi>(how);
  const auto slice = fi.at_time(fi.time() + 2.3);
  const auto& q = points(state.range(0) != 0);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(slice.predict(q[i]));
    i = i + 1 == q.size() ? 0 : i + 1;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_FullInfoSlicePredictMode(benchmark::State& state) {
  slice_loop<ModeFi>(state, soaring::Interpolation::tricubic);
}
BENCHMARK(BM_FullInfoSlicePredictMode)->Arg(0)->Arg(1);

void BM_FullInfoSlicePredictScalar(benchmark::State& state) {
  slice_loop<ScalarFi>(state, soaring::Interpolation::tricubic);
}
BENCHMARK(BM_FullInfoSlicePredictScalar)->Arg(0)->Arg(1);

void BM_FullInfoSlicePredictModeTrilinear(benchmark::State& state) {
  slice_loop<ModeFi>(state, soaring::Interpolation::trilinear);
}
BENCHMARK(BM_FullInfoSlicePredictModeTrilinear)->Arg(0)->Arg(1);

// predict(t, x): the s-weights per call; leads cycle through 0 .. 9.75 s.
void BM_FullInfoPredictMode(benchmark::State& state) {
  const ModeFi& fi = predictor<ModeFi>();
  const auto& q = points(state.range(0) != 0);
  std::size_t i = 0;
  for (auto _ : state) {
    const double t = fi.time() + 0.25 + 0.5 * static_cast<double>(i % 20);
    benchmark::DoNotOptimize(fi.predict(t, q[i]));
    i = i + 1 == q.size() ? 0 : i + 1;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FullInfoPredictMode)->Arg(0)->Arg(1);

// Refilling a slice (the planner: ~20 per decision).
void BM_FullInfoAtTime(benchmark::State& state) {
  const ModeFi& fi = predictor<ModeFi>();
  auto slice = fi.at_time(fi.time());
  double s = 0.0;
  for (auto _ : state) {
    s = s < 10.0 ? s + 0.5 : 0.0;
    fi.at_time(fi.time() + s, slice);
    benchmark::DoNotOptimize(&slice);
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FullInfoAtTime);

// The direct path (reference): one point at lead 0 (a full mode sum).
void BM_FullInfoDirectPredict(benchmark::State& state) {
  soaring::FullInformationParams p;
  p.lookup = soaring::SpatialLookup::direct;
  const ScalarFi fi(field(), p);
  const auto slice = fi.at_time(fi.time() + 1.0);
  const auto& q = points(false);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(slice.predict(q[i]));
    i = i + 1 == q.size() ? 0 : i + 1;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FullInfoDirectPredict)->Unit(benchmark::kMicrosecond);

}  // namespace
