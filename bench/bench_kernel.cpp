// Benchmarks of the covariance kernels (docs/kernels.md): the tabulated lookup that
// sits in the planner's inner loop, its fixed-lag 1-D slice, and the exact
// evaluators it replaces.
// Run: build/dev/bench/soaring_bench --benchmark_filter=Kernel
// (the lookup figures are single-thread; the table build may use OpenMP).

#include <benchmark/benchmark.h>

#include <soaring/soaring.hpp>

#include <cstdint>
#include <vector>

namespace {

soaring::WindParams params(double tau_c = 32.0) {
  soaring::WindParams p;
  p.tau_c = tau_c;
  return p;
}

// 4096 (r, t) pairs uniform over [0, r_max] x [0, t_max] (non-dimensional).
struct Points {
  std::vector<double> r, t;
};
Points random_points(double r_max, double t_max, std::uint64_t seed) {
  constexpr std::size_t count = 4096;
  const soaring::CounterRng rng(seed, soaring::RngDomain::user);
  Points p;
  p.r.resize(count);
  p.t.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    const auto b = rng.bits(i);
    p.r[i] = r_max * soaring::detail::u01_closed_open(b[0]);
    p.t[i] = t_max * soaring::detail::u01_closed_open(b[1]);
  }
  return p;
}

const soaring::Tabulated<soaring::KolmogorovKernel>& table() {
  static const soaring::Tabulated<soaring::KolmogorovKernel> t(soaring::KolmogorovKernel(params()),
                                                               50.0, 30.0);
  return t;
}

// Independent lookups (throughput, as in a GP's kernel vector over M samples).
void BM_KernelTabulatedLookup(benchmark::State& state) {
  const auto& tab = table();
  const Points p = random_points(50.0, 30.0, 1);
  std::size_t i = 0;
  double sum = 0.0;
  for (auto _ : state) {
    for (int k = 0; k < 64; ++k, ++i)
      sum += tab(p.r[i & 4095], p.t[i & 4095]);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * 64);
  state.counters["ns_per_lookup"] = benchmark::Counter(
      64.0 * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_KernelTabulatedLookup);

// Same with float storage (one cache line per cell, half the memory).
void BM_KernelTabulatedLookupFloat(benchmark::State& state) {
  static const soaring::Tabulated<soaring::KolmogorovKernel, float> tab(
      soaring::KolmogorovKernel(params()), 50.0, 30.0);
  const Points p = random_points(50.0, 30.0, 1);
  std::size_t i = 0;
  double sum = 0.0;
  for (auto _ : state) {
    for (int k = 0; k < 64; ++k, ++i)
      sum += tab(p.r[i & 4095], p.t[i & 4095]);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * 64);
  state.counters["ns_per_lookup"] = benchmark::Counter(
      64.0 * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_KernelTabulatedLookupFloat);

// Dependent lookups (latency: each r depends on the previous result).
void BM_KernelTabulatedLatency(benchmark::State& state) {
  const auto& tab = table();
  const Points p = random_points(50.0, 30.0, 2);
  std::size_t i = 0;
  double carry = 0.0;
  for (auto _ : state) {
    for (int k = 0; k < 64; ++k, ++i)
      carry = tab(p.r[i & 4095] + 1e-30 * carry, p.t[i & 4095]);
    benchmark::DoNotOptimize(carry);
  }
  state.SetItemsProcessed(state.iterations() * 64);
  state.counters["ns_per_lookup"] = benchmark::Counter(
      64.0 * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_KernelTabulatedLatency);

// The fixed-lag slice: K(r, t_fixed) as a 1-D interpolation.
void BM_KernelSliceLookup(benchmark::State& state) {
  const auto slice = table().time_slice(5.0);
  const Points p = random_points(50.0, 30.0, 3);
  std::size_t i = 0;
  double sum = 0.0;
  for (auto _ : state) {
    for (int k = 0; k < 64; ++k, ++i)
      sum += slice(p.r[i & 4095]);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * 64);
  state.counters["ns_per_lookup"] = benchmark::Counter(
      64.0 * 1e-9, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_KernelSliceLookup);

// Building a slice (once per lag per decision), reusing its storage.
void BM_KernelSliceBuild(benchmark::State& state) {
  const auto& tab = table();
  auto slice = tab.time_slice(0.0);
  double t = 0.0;
  for (auto _ : state) {
    tab.time_slice(t, slice);
    t = t < 29.0 ? t + 0.5 : 0.0;
    benchmark::DoNotOptimize(slice);
  }
}
BENCHMARK(BM_KernelSliceBuild);

// The reference: adaptive Gauss-Kronrod quadrature, r up to the box.
void BM_KernelKolmogorovQuadrature(benchmark::State& state) {
  const soaring::KolmogorovKernel k(params());
  const Points p = random_points(50.0, 30.0, 4);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(k.quadrature(p.r[i & 4095], p.t[i & 4095]));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_KernelKolmogorovQuadrature)->Unit(benchmark::kMicrosecond);

// K(0, t) in closed form (incomplete gamma functions).
void BM_KernelKolmogorovTimeDecay(benchmark::State& state) {
  const soaring::KolmogorovKernel k(params());
  const Points p = random_points(50.0, 30.0, 5);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(k.time_decay(p.t[i & 4095]));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_KernelKolmogorovTimeDecay);

// The lattice's own covariance: a loop over the 1783 shells of N = 64.
void BM_KernelLattice(benchmark::State& state) {
  const soaring::LatticeKernel k(params());
  const Points p = random_points(50.0, 30.0, 6);
  std::size_t i = 0;
  const bool static_field = state.range(0) == 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(k(p.r[i & 4095], static_field ? 0.0 : p.t[i & 4095]));
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(static_field ? "t = 0" : "t > 0");
}
BENCHMARK(BM_KernelLattice)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Building the default table (quadrature-free: the spectral rule fills the
// grid) including the error measurement at 2048 random points.
void BM_KernelTabulatedBuild(benchmark::State& state) {
  const soaring::KolmogorovKernel k(params());
  for (auto _ : state) {
    const soaring::Tabulated<soaring::KolmogorovKernel> t(k, 50.0, 30.0);
    benchmark::DoNotOptimize(t.max_error());
  }
}
BENCHMARK(BM_KernelTabulatedBuild)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
