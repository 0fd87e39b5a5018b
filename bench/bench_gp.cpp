// Benchmarks of the Gaussian-process predictor's hot paths (docs/gaussian_process.md).
// Run: build/dev/bench/soaring_bench --benchmark_filter=Gp
//
// Kernels:
//   Tabulated<KolmogorovKernel>  the planner's kernel (bicubic table, float
//                                storage, N = 64, tau_c = 32 s, r <= 50 l_c,
//                                t <= 30 t_c): two scalar sqrt + 16 FMAs per call;
//   SquaredExponentialKernel     one glibc exp per call (50 of them are most of
//                                a prediction);
//   RationalKernel (below)       a plain closed-form functor without
//                                transcendentals: what the GP itself costs.
// Samples lie on a glide path (ground speed 1, one sample per 0.5 t_c),
// queries a few l_c around its end, as in a planner's playouts.

// First, so that Eigen (and <immintrin.h>) is first included under the
// header's suppression of GCC 12's false AVX-512 warnings (see the header).
#include <soaring/predict/gaussian_process.hpp>

#include <benchmark/benchmark.h>

#include <soaring/soaring.hpp>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cmath>
#include <limits>
#include <vector>

namespace {

using TabKolmogorov = soaring::Tabulated<soaring::KolmogorovKernel>;

const TabKolmogorov& tabulated_kernel() {
  static const TabKolmogorov table = [] {
    soaring::WindParams p;  // N = 64, tau_c = 32 s, sigma = 1 m/s
    return TabKolmogorov(soaring::KolmogorovKernel(p), 50.0, 30.0);
  }();
  return table;
}

soaring::SquaredExponentialKernel se_kernel() {
  return {5.0, 20.0, 0.01};
}

// K = 1 / ((1 + r^2 / (2 l^2)) (1 + |t| / T)): a rational-quadratic kernel in
// space times a completely monotone one in time, both positive definite.
struct RationalKernel {
  double inv_2l2 = 1.0 / 50.0;  // l = 5 l_c
  double inv_t = 1.0 / 20.0;    // T = 20 t_c
  double operator()(double r, double t) const noexcept {
    return 1.0 / ((1.0 + r * r * inv_2l2) * (1.0 + t * inv_t));
  }
  double variance() const noexcept { return 0.01; }
};

struct Path {
  std::vector<double> t;
  std::vector<soaring::Vec3> x, w;
};

// count samples along a heading random walk, winds ~ N(0, 0.1^2).
Path glide_path(std::size_t count, std::uint64_t seed) {
  const soaring::CounterRng rng(seed, soaring::RngDomain::user);
  Path p;
  soaring::Vec3 x{25.0, 25.0, 25.0};
  double heading = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    p.t.push_back(0.5 * static_cast<double>(i));
    p.x.push_back(x);
    p.w.push_back({0.1 * rng.normal(i, 1), 0.1 * rng.normal(i, 2), 0.1 * rng.normal(i, 3)});
    heading += 0.3 * rng.normal(i, 4);
    x += 0.5 * soaring::Vec3{std::cos(heading), std::sin(heading), -0.1};
  }
  return p;
}

template <class K>
soaring::GaussianProcess<K> filled(const K& kernel, int memory_samples,
                                   soaring::GpParams params = {}) {
  params.memory_samples = memory_samples;
  soaring::GaussianProcess<K> gp(kernel, params);
  const Path p = glide_path(static_cast<std::size_t>(memory_samples) + 7, 1);
  for (std::size_t i = 0; i < p.t.size(); ++i)
    gp.observe(p.t[i], p.x[i], p.w[i]);
  return gp;
}

// Query points around the newest sample, up to 5 t_c ahead.
struct Queries {
  std::vector<double> t;
  std::vector<soaring::Vec3> x;
};
template <class K>
Queries queries(const soaring::GaussianProcess<K>& gp, std::size_t count) {
  const soaring::CounterRng rng(9, soaring::RngDomain::user);
  double t_new = -std::numeric_limits<double>::infinity();
  soaring::Vec3 x_new;
  for (int i = 0; i < gp.size(); ++i)
    if (gp.sample(i).t > t_new) {
      t_new = gp.sample(i).t;
      x_new = gp.sample(i).x;
    }
  Queries q;
  for (std::size_t i = 0; i < count; ++i) {
    q.t.push_back(t_new + 5.0 * rng.uniform(i, 1));
    q.x.push_back(x_new +
                  3.0 * soaring::Vec3{rng.normal(i, 2), rng.normal(i, 3), rng.normal(i, 4)});
  }
  return q;
}

template <class K>
void predict_loop(benchmark::State& state, const K& kernel) {
  const auto gp = filled(kernel, static_cast<int>(state.range(0)));
  const Queries q = queries(gp, 64);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t j = i++ & 63;
    benchmark::DoNotOptimize(gp.predict(q.t[j], q.x[j]));
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_GpPredictTabulated(benchmark::State& state) {
  predict_loop(state, tabulated_kernel());
}
BENCHMARK(BM_GpPredictTabulated)->Arg(20)->Arg(50);

void BM_GpPredictSquaredExp(benchmark::State& state) {
  predict_loop(state, se_kernel());
}
BENCHMARK(BM_GpPredictSquaredExp)->Arg(20)->Arg(50);

void BM_GpPredictRational(benchmark::State& state) {
  predict_loop(state, RationalKernel{});
}
BENCHMARK(BM_GpPredictRational)->Arg(20)->Arg(50);

void BM_GpVarianceTabulated(benchmark::State& state) {
  const auto gp = filled(tabulated_kernel(), static_cast<int>(state.range(0)));
  const Queries q = queries(gp, 64);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t j = i++ & 63;
    benchmark::DoNotOptimize(gp.variance(q.t[j], q.x[j]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_GpVarianceTabulated)->Arg(50);

void BM_GpBatchPredictTabulated(benchmark::State& state) {
  const auto gp = filled(tabulated_kernel(), 50);
  const auto count = static_cast<std::size_t>(state.range(0));
  const Queries q = queries(gp, count);
  std::vector<soaring::Vec3> out(count);
  for (auto _ : state) {
    gp.predict(q.t, q.x, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(count));
}
BENCHMARK(BM_GpBatchPredictTabulated)->Arg(256);

// One observe() on a full window: the new kernel column (M kernel calls), the
// rank-2 Woodbury update, the probe-residual guard and alpha = A^{-1} W
// (plus the path generation). refactor_every = 2^30 isolates the slide;
// with the default R = 200 the amortised cost includes one LLT
// refactorisation per 200 slides.
template <class K>
void slide_loop(benchmark::State& state, const K& kernel, int refactor_every) {
  soaring::GpParams params;
  params.refactor_every = refactor_every;
  const int m = static_cast<int>(state.range(0));
  auto gp = filled(kernel, m, params);
  // Continue the glide path the window was filled from, so every kernel
  // argument stays inside the table (|dx| <= M / 2 l_c, |dt| <= M / 2 t_c).
  const Path start = glide_path(static_cast<std::size_t>(m) + 7, 1);
  const soaring::CounterRng rng(3, soaring::RngDomain::user);
  soaring::Vec3 x = start.x.back();
  double t = start.t.back(), heading = 0.0;
  std::uint64_t i = 0;
  for (auto _ : state) {
    heading += 0.3 * rng.normal(i++, 4);
    x += 0.5 * soaring::Vec3{std::cos(heading), std::sin(heading), 0.0};
    t += 0.5;
    gp.observe(t, x, start.w[i % start.w.size()]);
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["refactor_fraction"] =
      static_cast<double>(gp.refactorizations()) / static_cast<double>(gp.updates());
}

void BM_GpSlideTabulated(benchmark::State& state) {
  slide_loop(state, tabulated_kernel(), 1 << 30);
}
BENCHMARK(BM_GpSlideTabulated)->Arg(50)->Unit(benchmark::kMicrosecond);

void BM_GpSlideRational(benchmark::State& state) {
  slide_loop(state, RationalKernel{}, 1 << 30);
}
BENCHMARK(BM_GpSlideRational)->Arg(50)->Unit(benchmark::kMicrosecond);

void BM_GpSlideTabulatedDefaultR(benchmark::State& state) {
  slide_loop(state, tabulated_kernel(), soaring::GpParams{}.refactor_every);
}
BENCHMARK(BM_GpSlideTabulatedDefaultR)->Arg(50)->Unit(benchmark::kMicrosecond);

// The alternative to a slide: a fresh Eigen LLT factorisation and explicit
// inverse of the same 50 x 50 A (plus the GP's own refactor(), which also
// symmetrises, checks the probe residual and recomputes alpha).
void BM_FreshLltInverse(benchmark::State& state) {
  const auto gp = filled(tabulated_kernel(), static_cast<int>(state.range(0)));
  const Eigen::MatrixXd a = gp.covariance();
  const Eigen::Index n = a.rows();
  Eigen::MatrixXd inverse(n, n);
  Eigen::LLT<Eigen::MatrixXd> llt(n);
  for (auto _ : state) {
    llt.compute(a);
    inverse.setIdentity();
    llt.solveInPlace(inverse);
    benchmark::DoNotOptimize(inverse.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_FreshLltInverse)->Arg(50)->Unit(benchmark::kMicrosecond);

void BM_GpRefactor(benchmark::State& state) {
  auto gp = filled(tabulated_kernel(), static_cast<int>(state.range(0)));
  for (auto _ : state) {
    gp.refactor();
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_GpRefactor)->Arg(50)->Unit(benchmark::kMicrosecond);

// ---- at_time: the predictor frozen at one prediction time ----

// Building the slice: M table time slices (4 x 128 doubles each) plus the
// SoA copy of positions and alpha. Refilled in place (the planner's use: one
// per decision time), so no allocation after the first iteration.
void BM_GpAtTimeBuildTabulated(benchmark::State& state) {
  const auto gp = filled(tabulated_kernel(), static_cast<int>(state.range(0)));
  const double t_star = gp.sample((gp.oldest_slot() + gp.size() - 1) % gp.size()).t + 2.0;
  auto slice = gp.at_time(t_star);
  double dt = 0.0;
  for (auto _ : state) {
    dt = dt < 2.0 ? dt + 0.01 : 0.0;
    gp.at_time(t_star + dt, slice);
    benchmark::DoNotOptimize(&slice);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_GpAtTimeBuildTabulated)->Arg(50)->Unit(benchmark::kMicrosecond);

// The same, allocating a new slice each time.
void BM_GpAtTimeBuildNewTabulated(benchmark::State& state) {
  const auto gp = filled(tabulated_kernel(), static_cast<int>(state.range(0)));
  const double t_star = gp.sample((gp.oldest_slot() + gp.size() - 1) % gp.size()).t + 2.0;
  for (auto _ : state) {
    auto slice = gp.at_time(t_star);
    benchmark::DoNotOptimize(&slice);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_GpAtTimeBuildNewTabulated)->Arg(50)->Unit(benchmark::kMicrosecond);

// 3-component mean through the slice, at the same query points as
// BM_GpPredictTabulated but all at one t* (2 t_c after the newest sample).
template <class K>
void at_time_predict_loop(benchmark::State& state, const K& kernel) {
  const auto gp = filled(kernel, static_cast<int>(state.range(0)));
  const Queries q = queries(gp, 64);
  const auto slice = gp.at_time(q.t[0]);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t j = i++ & 63;
    benchmark::DoNotOptimize(slice.predict(q.x[j]));
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_GpAtTimePredictTabulated(benchmark::State& state) {
  at_time_predict_loop(state, tabulated_kernel());
}
BENCHMARK(BM_GpAtTimePredictTabulated)->Arg(20)->Arg(50);

void BM_GpAtTimePredictRational(benchmark::State& state) {
  at_time_predict_loop(state, RationalKernel{});
}
BENCHMARK(BM_GpAtTimePredictRational)->Arg(50);

void BM_GpAtTimeVarianceTabulated(benchmark::State& state) {
  const auto gp = filled(tabulated_kernel(), static_cast<int>(state.range(0)));
  const Queries q = queries(gp, 64);
  const auto slice = gp.at_time(q.t[0]);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t j = i++ & 63;
    benchmark::DoNotOptimize(slice.variance(q.x[j]));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_GpAtTimeVarianceTabulated)->Arg(50);

}  // namespace
